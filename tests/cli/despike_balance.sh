#!/usr/bin/env bash
# Balancing from logs with A/D glitches (docs/signals.md, "Glitches"), on the three sample
# rigs: a reference run and one trial run per plane at two constant speeds by `ambkit
# simulate` (step key, sensor noise), three times: set 1 and set 2 clean with different
# noise seeds, set g = set 1's seeds plus 1 mm single-sample spikes at 0.5 per s per
# channel (about one per 70-260 revolutions: more than the sync test's one per thousand,
# so that most logs have some; `sync --despike off` on the glitched reference shows them:
# its 1X moves by more than the noise's effect). At 2 per s two spikes fall on adjacent
# samples now and then, a glitch two samples wide, which the despiker does not catch
# (docs/signals.md): this rate keeps to the single-sample glitches it is meant for. `ambkit balance` despikes, so its corrections from set g must
# agree with set 1's within their 95 % intervals, here the noise's own spread of a
# correction: set 1 and set 2 differ by the noise alone, so |c1 - c2| / sqrt 2 estimates
# the standard deviation of each plane's correction (complex, per component: the
# difference of two draws has sqrt 2 of one's), and the interval is 1.96 times it.
# Check: |c_g - c_1| < 1.96 |c_1 - c_2| / sqrt 2 for every plane (fixed seeds).
# Cost: about 6 s CPU (under AddressSanitizer the thesis rig only).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"

# bal_case NAME RIG "FS DURATION NOISE" "SIM ARGS" "PLANE=TRIAL ..." "RPM1 RPM2"
bal_case() {
  local name=$1 rig=$2 fs dur noise; read -r fs dur noise <<<"$3"
  local extra=$4 trials=$5 speeds=$6 set seed rpm sp=${6// /rpm,}rpm
  for set in 1 2 g; do
    local refs="" args=() g=""
    [ $set = g ] && g="--glitch-um 1000 --glitch-rate 0.5"
    seed=$([ $set = 2 ] && echo 101 || echo 1)
    sim() {   # sim OUT RPM MORE...
      local out=$1 r=$2; shift 2
      "$A" simulate "$rig" --speed "${r}rpm" --duration "$dur" --fs "$fs" $extra $g "$@" \
        --noise-um "$noise" --seed $seed --force -o "$out" >/dev/null 2>"$TMP/err" ||
        fail "$name: simulate $out: $(head -3 "$TMP/err")"
      seed=$((seed + 1))
    }
    balance_logs "$TMP/$name-$set" "$speeds" "$trials"
    "$A" balance "$rig" --ref "$refs" "${args[@]}" --speeds "$sp" --json \
      > "$TMP/$name-$set.json" 2>"$TMP/err" || fail "$name: balance set $set: $(head -3 "$TMP/err")"
  done
  rpm=${speeds%% *}
  "$A" sync "$rig" "$TMP/$name-1-ref-$rpm.amb" --json > "$TMP/$name-c.json" &&
  "$A" sync "$rig" "$TMP/$name-g-ref-$rpm.amb" --json --despike off > "$TMP/$name-off.json" &&
  "$A" sync "$rig" "$TMP/$name-g-ref-$rpm.amb" --json > "$TMP/$name-on.json" ||
    fail "$name: sync of the references"
  python3 - "$name" "$TMP/$name-1.json" "$TMP/$name-2.json" "$TMP/$name-g.json" \
    "$TMP/$name-c.json" "$TMP/$name-off.json" "$TMP/$name-on.json" "$noise" "$fs" "$rpm" <<'PY' ||
import json, math, sys
name, f1, f2, fg, sc, soff, son = sys.argv[1:8]
noise, fs, rpm = float(sys.argv[8]), float(sys.argv[9]), float(sys.argv[10])
def corr(p):
    return {q["name"]: complex(q["correction"]["re_g"], q["correction"]["im_g"])
            for q in json.load(open(p))["planes"] if q["kept"]}
c1, c2, cg = corr(f1), corr(f2), corr(fg)
bad = 0
for p in c1:
    half = 1.96 * abs(c1[p] - c2[p]) / math.sqrt(2)
    d = abs(cg[p] - c1[p])
    print(f"  {name} {p}: correction {abs(c1[p]):.3f} g, with glitches moved {d:.4f} g, "
          f"95 % interval +-{half:.4f} g")
    bad += not d < half
def vec(p):
    return [complex(e[0]["re_si"], e[0]["im_si"]) for v in json.load(open(p))["vectors"]
            for e in v["vectors"].values()]
ref = noise * math.sqrt(2 / (20 * fs / (rpm / 60)))   # the noise's effect on a vector, um
off = max(abs(a - b) for a, b in zip(vec(sc), vec(soff))) * 1e6
n = json.load(open(son))["glitches"]["replaced"]
print(f"  {name} reference at {rpm:g} rpm: {n} glitches; not despiked its 1X moves by "
      f"{off:.3f} um (noise effect {ref:.3f} um)")
bad += not (off > ref and n > 0)
sys.exit(1 if bad else 0)
PY
    fail "$name: corrections with glitches outside the intervals (or no glitches)"
  ok
}

bal_case bath "$S/bath-rig.yaml" "5000 2 1.5" "--unbalance disk1:2g@40 --unbalance disk3:1.5g@200" \
  "disk1=7g@0 disk2=7g@15 disk3=7g@30" "2000 2400"
# under AddressSanitizer the thesis rig alone (the same code; the suite stays short)
ldd "$A" 2>/dev/null | grep -q libasan && { finish; exit; }
bal_case heavy "$S/heavy-rig.yaml" "1000 4 2" \
  "--kp 11000 --ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6 --unbalance disk1:10g@30 --unbalance disk2:8g@200" \
  "disk1=20g@0 disk2=20g@0" "600 1100"
bal_case overhung "$S/overhung-rig.yaml" "5000 1 1.5" \
  "--ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6 --unbalance disk:2g@45 --unbalance mid:3g@250" \
  "mid=3g@0 disk=3g@0" "2500 4000"
finish
