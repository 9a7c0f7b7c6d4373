#!/usr/bin/env bash
# Glitches as a rig's A/D records them (docs/signals.md, "Glitches"), on the three sample
# rigs: logs by `ambkit simulate` with the step key, 1.5 um noise, gravity (the rig's),
# sensor offsets, and isolated single-sample spikes of 100 um and 1 mm at about one per
# thousand revolutions per channel (--glitch-rate = speed / 1000 revolutions per s; the
# seed is fixed and the test checks the spikes are there: with --despike off they move
# the 1X by more than the noise does).
#  - With the despiker (the default) every 20-revolution 1X vector of the glitched log is
#    within the noise's own effect of the same log without glitches: sigma sqrt(2 / N),
#    the rms a white noise of sigma (the simulator's --noise-um) leaves in a vector's
#    real or imaginary part when N samples are averaged (N = 20 revolutions x fs / f).
#  - Clean logs (the same, no glitches; and the heavy rotor at kd 8 A s/m swept 40 -> 140
#    rad/s in 5 s at 1 kHz, its sharp resonances crossed at about one peak width per
#    revolution): not one sample replaced, and the vectors equal bit for bit to those of
#    --despike off.
#  - info counts the glitches sync replaces; sync's text names them, --despike off says they were not looked for, a bad
#    --despike value is a usage error (exit 1).
# Cost: about 10 s CPU (under AddressSanitizer the thesis rig only).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"

# vectors_json FILE: the 1X of every vector and channel as [re, im] in m, one line
cmpvec() {   # cmpvec A.json B.json LIMIT_UM MODE(below|above|equal) WHAT
  python3 - "$@" <<'PY'
import json, sys
a, b, lim, mode, what = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], sys.argv[5]
def vecs(p):
    d = json.load(open(p))
    return [(ch, complex(e[0]["re_si"], e[0]["im_si"])) for v in d["vectors"]
            for ch, e in sorted(v["vectors"].items())]
va, vb = vecs(a), vecs(b)
if len(va) != len(vb) or not va:
    sys.exit(f"{what}: {len(va)} against {len(vb)} vectors")
if mode == "equal":
    bad = [i for i, (x, y) in enumerate(zip(va, vb)) if x != y]
    print(f"  {what}: {len(va)} vectors, {len(bad)} differ")
    sys.exit(1 if bad else 0)
# the larger of the real and imaginary parts' differences: each has the noise's sigma
d = max(max(abs((x[1] - y[1]).real), abs((x[1] - y[1]).imag)) for x, y in zip(va, vb)) * 1e6
print(f"  {what}: largest 1X change {d:.4f} um, noise effect {lim:.4f} um")
sys.exit(0 if (d < lim if mode == "below" else d > lim) else 1)
PY
}
replaced() { jq -r '.glitches.replaced' "$1"; }

# rig_case NAME RIG FS RPM "SIM ARGS"
rig_case() {
  local name=$1 rig=$2 fs=$3 rpm=$4 extra=$5 noise=1.5 seed=2 g
  local rate ref
  rate=$(awk -v r="$rpm" 'BEGIN { printf "%.6g", r / 60 / 1000 }')
  ref=$(awk -v s="$noise" -v fs="$fs" -v r="$rpm" 'BEGIN { printf "%.6g", s * sqrt(2 / (20 * fs / (r / 60))) }')
  sim() { "$A" simulate "$rig" --speed "${rpm}rpm" --duration 25 --fs "$fs" $extra \
            --noise-um $noise --offset-um 200,-150,100,50 --seed $seed --force -o "$@" \
            >/dev/null 2>"$TMP/err" || fail "$name: simulate: $(head -3 "$TMP/err")"; }
  sim "$TMP/$name-clean.amb"
  "$A" sync "$rig" "$TMP/$name-clean.amb" --json > "$TMP/$name-clean.json" || fail "$name: sync clean"
  "$A" sync "$rig" "$TMP/$name-clean.amb" --json --despike off > "$TMP/$name-clean-off.json" ||
    fail "$name: sync clean off"
  [ "$(replaced "$TMP/$name-clean.json")" = 0 ] && ok || fail "$name: clean log: $(replaced "$TMP/$name-clean.json") samples replaced"
  cmpvec "$TMP/$name-clean.json" "$TMP/$name-clean-off.json" 0 equal "$name clean, on vs off" &&
    ok || fail "$name: clean log's vectors changed by the despiker"
  for g in 100 1000; do
    sim "$TMP/$name-g$g.amb" --glitch-um $g --glitch-rate "$rate"
    "$A" sync "$rig" "$TMP/$name-g$g.amb" --json > "$TMP/$name-g$g.json" || fail "$name: sync g$g"
    "$A" sync "$rig" "$TMP/$name-g$g.amb" --json --despike off > "$TMP/$name-g$g-off.json" ||
      fail "$name: sync g$g off"
    local n; n=$(replaced "$TMP/$name-g$g.json")
    echo "  $name $g um glitches at $rate per s: $n replaced"
    [ "$n" -ge 1 ] && ok || fail "$name $g um: no glitch found"
    cmpvec "$TMP/$name-clean.json" "$TMP/$name-g$g.json" "$ref" below "$name $g um, despiked" &&
      ok || fail "$name $g um: the 1X moved by more than the noise's effect"
  done
  cmpvec "$TMP/$name-clean.json" "$TMP/$name-g1000-off.json" "$ref" above "$name 1 mm, not despiked" &&
    ok || fail "$name: the 1 mm glitches do not show without the despiker (no glitch in the log?)"
}

rig_case bath "$S/bath-rig.yaml" 5000 2400 "--unbalance disk1:1g@0"
# under AddressSanitizer the thesis rig alone (the same code; the suite stays short)
ASAN=0; ldd "$A" 2>/dev/null | grep -q libasan && ASAN=1
[ $ASAN = 0 ] && rig_case heavy "$S/heavy-rig.yaml" 1000 2450 \
  "--kp 11000 --ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6 --unbalance disk1:10g@30"
[ $ASAN = 0 ] && rig_case overhung "$S/overhung-rig.yaml" 5000 2500 \
  "--ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6 --unbalance disk:2g@45"

# the heavy rotor's sharp resonances swept fast, clean: nothing replaced, bit for bit
R=$S/heavy-rig.yaml
"$A" simulate "$R" --runup 40:140 --duration 5 --fs 1000 --kp 11000 --kd 8 --ki-r 95 \
  --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6 --noise-um 2 --seed 81 --force -o "$TMP/sharp.amb" \
  >/dev/null 2>"$TMP/err" || fail "sharp: simulate: $(head -3 "$TMP/err")"
"$A" sync "$R" "$TMP/sharp.amb" --revs 5 --json > "$TMP/sharp.json" || fail "sharp: sync"
"$A" sync "$R" "$TMP/sharp.amb" --revs 5 --json --despike off > "$TMP/sharp-off.json" || fail "sharp: sync off"
[ "$(replaced "$TMP/sharp.json")" = 0 ] && ok || fail "sharp: $(replaced "$TMP/sharp.json") samples replaced"
cmpvec "$TMP/sharp.json" "$TMP/sharp-off.json" 0 equal "heavy kd 8 swept, on vs off" && ok ||
  fail "sharp: the despiker changed clean vectors"

# the words
expect_status 0 "$A" sync "$S/bath-rig.yaml" "$TMP/bath-g1000.amb"
expect_grep '^glitches  [0-9]+ isolated samples? beyond 12 robust sigmas' "$TMP/out"
expect_grep '^  glitch  t = [0-9.]+ s  [xy][AB] +[-+]1[0-9]{3} um' "$TMP/out"
# info counts the same glitches (the same stage over the log's length channels)
expect_status 0 "$A" info "$S/bath-rig.yaml" "$TMP/bath-g1000.amb" --json
[ "$(jq -r .glitches.replaced "$TMP/out")" = "$(replaced "$TMP/bath-g1000.json")" ] && ok ||
  fail "info found $(jq -r .glitches.replaced "$TMP/out") glitches, sync $(replaced "$TMP/bath-g1000.json")"
expect_status 0 "$A" info "$TMP/bath-clean.amb"
expect_grep '^glitches  none found' "$TMP/out"
expect_status 0 "$A" sync "$S/bath-rig.yaml" "$TMP/bath-g1000.amb" --despike off
expect_grep '^glitches  not looked for \(--despike off\)' "$TMP/out"
expect_status 0 "$A" sync "$S/bath-rig.yaml" "$TMP/bath-clean.amb" --despike 20
expect_grep '^glitches  none found \(isolated samples beyond 20 robust sigmas' "$TMP/out"
expect_status 1 "$A" sync "$S/bath-rig.yaml" "$TMP/bath-clean.amb" --despike maybe
expect_grep "despike: 'maybe': expected on, off or a threshold" "$TMP/err"
expect_status 1 "$A" sync "$S/bath-rig.yaml" "$TMP/bath-clean.amb" --despike 1
# identify takes the same switch; the shipped run-ups have no glitch: the same result
expect_status 0 "$A" identify "$S/bath-rig.yaml" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  --method fit --json --quiet
jq -S 'del(.time, .timing)' "$TMP/out" > "$TMP/id-on.json" 2>/dev/null
expect_status 0 "$A" identify "$S/bath-rig.yaml" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  --method fit --json --quiet --despike off
jq -S 'del(.time, .timing)' "$TMP/out" > "$TMP/id-off.json" 2>/dev/null
python3 - "$TMP/id-on.json" "$TMP/id-off.json" <<'PY' && ok || fail "identify: --despike off changed the result on clean run-ups"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
def strip(o):   # the timings are the only numbers allowed to differ
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if "time" not in k and "cpu" not in k}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o
sys.exit(0 if strip(a) == strip(b) else 1)
PY
expect_status 1 "$A" identify "$S/bath-rig.yaml" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" --despike no
finish
