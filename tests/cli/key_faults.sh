#!/usr/bin/env bash
# Key faults are data (issue 11): a run-up simulated with the realistic (sampled step) key,
# then a spurious pulse (4 samples high between two pulses) and a missed pulse (one pulse
# zeroed) injected into its key column. `info`, `sync` and `identify` on the faulty log
# finish (exit 0), list both faults with their times (the spurious edge at its sample,
# the missed one within 2 samples of where the clean log has it), and give the same 1X
# vectors as the clean log: every 20-revolution vector within 0.1 % and 0.1 deg (the
# repaired revolution's mark comes from the fit, whose error is ~0.05 sample; the 1X
# noise here is ~0.3 %, so this is "to noise"; measured 0.002 % and 0.044 deg), and
# identify's ki, ks within 0.5 % of the clean log's (measured 0.02 % and 0.12 %: the
# marks next to the missed pulse come from a fit with one edge fewer, which moves them by
# their own noise, ~0.05 sample; one run's identification is off the truth by percents).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; R="$AMBKIT_SAMPLES/bath-rig.yaml"
expect_status 0 "$A" simulate "$R" --runup 250:650 --duration 6 --fs 2500 --kp 15900 \
  --unbalance disk1:7g@0 --noise-um 0.5 --seed 5 -o "$TMP/clean.csv"
# spurious: from sample 5000 on, 10 samples into a low stretch, 4 samples at 5 V;
# missed: from sample 9000 on, the next whole pulse set to 0 V
awk -F, 'BEGIN { OFS = "," } /^#/ || /^t/ { print; next }
  { n++
    if (n >= 5000 && s < 3) { if ($7 == 0) { z++; if (z > 10) { $7 = 5; s++; if (s == 1) ts = $1 } } }
    if (n >= 9000 && m < 3) { if (m == 0 && $7 == 0) m = 1; else if (m >= 1 && $7 == 5) { $7 = 0; m = 2 }
                              else if (m == 2) m = 3 }
    print }
  END { printf "%s\n", ts > "/dev/stderr" }' "$TMP/clean.csv" > "$TMP/faulty.csv" 2> "$TMP/ts"
TS=$(cat "$TMP/ts")

expect_status 0 "$A" info "$R" "$TMP/clean.csv" --json
cp "$TMP/out" "$TMP/ic.json"
expect_status 0 "$A" info "$R" "$TMP/faulty.csv" --json
cp "$TMP/out" "$TMP/if.json"
expect_status 0 "$A" info "$R" "$TMP/faulty.csv"
expect_grep '^  key +timing scatter [0-9.]+ us rms about the smooth fit, angle [0-9.]+ us rms left by its sampling.*; 2 faults \(1 spurious, 0 double, 1 missed, 0 jump\)' "$TMP/out"
expect_grep 'fault +t = [0-9.]+ s +spurious pulse \(dropped\)' "$TMP/out"
expect_grep 'fault +t = [0-9.]+ s +missed pulse \(re-inserted from the fit\)' "$TMP/out"
python3 - "$TMP/ic.json" "$TMP/if.json" "$TS" <<'PY' || fail "info: faults or revolutions"
import json, sys
c, f, ts = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), float(sys.argv[3])
kc, kf = c["key"], f["key"]
assert kc["faults"]["list"] == [], kc
assert kf["revolutions"] == kc["revolutions"], (kc["revolutions"], kf["revolutions"])
# a step key sampled at 2.5 kHz: 1/(fs sqrt 12) = 115.5 us
assert abs(kc["faults"]["scatter_us"] / 115.47 - 1) < 0.1, kc["faults"]
l = kf["faults"]["list"]
assert [x["kind"] for x in l] == ["spurious", "missed"], l
assert abs(l[0]["t_s"] - (ts - 0.5 / 2500)) < 1e-9, (l[0], ts)   # interpolated crossing
assert 3.6 < l[1]["t_s"] < 4.0, l[1]                           # after sample 9000
PY
ok

expect_status 0 "$A" sync "$R" "$TMP/clean.csv" --json
cp "$TMP/out" "$TMP/sc.json"
expect_status 0 "$A" sync "$R" "$TMP/faulty.csv" --json
cp "$TMP/out" "$TMP/sf.json"
expect_status 0 "$A" sync "$R" "$TMP/faulty.csv"
expect_grep '^key +timing scatter [0-9.]+ us rms .*2 faults' "$TMP/out"
python3 - "$TMP/sc.json" "$TMP/sf.json" "$TMP/if.json" <<'PY' || fail "sync: vectors or faults"
import cmath, json, math, sys
c, f, i = (json.load(open(p)) for p in sys.argv[1:4])
assert [x["kind"] for x in f["key_faults"]["list"]] == ["spurious", "missed"]
assert f["key_faults"]["list"] == i["key"]["faults"]["list"]
vc, vf = c["vectors"], f["vectors"]
assert len(vc) == len(vf) and len(vc) >= 10, (len(vc), len(vf))
worst_a = worst_p = 0
for a, b in zip(vc, vf):
    assert abs(a["t_s"] - b["t_s"]) < 1e-3
    for ch in a["vectors"]:
        za = complex(a["vectors"][ch][0]["re_si"], a["vectors"][ch][0]["im_si"])
        zb = complex(b["vectors"][ch][0]["re_si"], b["vectors"][ch][0]["im_si"])
        worst_a = max(worst_a, abs(abs(zb) / abs(za) - 1))
        worst_p = max(worst_p, abs(math.degrees(cmath.phase(zb / za))))
print("sync: worst 1X difference %.4f %% and %.4f deg" % (100 * worst_a, worst_p))
assert worst_a < 1e-3 and worst_p < 0.1, (worst_a, worst_p)
PY
ok

expect_status 0 "$A" identify "$R" "$TMP/clean.csv" --json
cp "$TMP/out" "$TMP/dc.json"
expect_status 0 "$A" identify "$R" "$TMP/faulty.csv" --json
cp "$TMP/out" "$TMP/df.json"
expect_status 0 "$A" identify "$R" "$TMP/faulty.csv"
expect_grep '^  run 1 key +timing scatter [0-9.]+ us rms .*2 faults' "$TMP/out"
expect_grep '^  run 1   fault +t = [0-9.]+ s +missed pulse' "$TMP/out"
python3 - "$TMP/dc.json" "$TMP/df.json" <<'PY' || fail "identify: values or faults"
import json, sys
c, f = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert [x["kind"] for x in f["runs"][0]["key_faults"]["list"]] == ["spurious", "missed"]
assert f["runs"][0]["key_faults"]["missed"] == 1
for ax in ("r", "s"):
    for q in ("ki_N_per_A", "ks_N_per_m"):
        a, b = c["fit"][ax][q], f["fit"][ax][q]
        assert abs(b / a - 1) < 5e-3, (ax, q, a, b)
PY
ok
finish
