#!/usr/bin/env bash
# ambkit identify on the shipped run-ups (samples/runup-kp*.amb, made by ambkit simulate;
# the truth in samples/README.md: ki 92 / 101 N/A and ks 0.29 / 0.33 MN/m on r / s, the
# residual unbalance 4 g @ 60, 3 g @ 200, 5 g @ 300 deg at 35 mm; step key, 1.5 um
# noise, as the rig records). The acceptance: ki within 1%, ks within 3%, the 95%
# intervals containing them, with either method; Method 2's unbalance per plane: the
# 95% intervals of amplitude and angle contain the truth, and are informative (half-
# widths under 3% and 3 deg: an interval of any width would always hold it).
set -u
. "$(dirname "$0")/lib.bash"
. "$(dirname "$0")/noise_ref.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
[ -f "$S/runup-kp18400.amb" ] || { echo "no run-up samples"; fail "samples missing"; finish; exit; }
expect_status 0 "$A" identify "$S/bath-rig.yaml" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  "$S/runup-kp18400.amb" --json
python3 - "$TMP/out" <<'PY' || fail "samples: identified values off"
import json, sys
d = json.load(open(sys.argv[1]))
true = {"r": (92.0, 0.29e6), "s": (101.0, 0.33e6)}
for m in ("fit", "match"):
    for ax, (ki, ks) in true.items():
        v = d[m][ax]
        assert abs(v["ki_N_per_A"] / ki - 1) < 0.01, (m, ax, v["ki_N_per_A"])
        assert abs(v["ks_N_per_m"] / ks - 1) < 0.03, (m, ax, v["ks_N_per_m"])
        assert v["ci_ki_N_per_A"][0] <= ki <= v["ci_ki_N_per_A"][1], (m, ax, v["ci_ki_N_per_A"])
        assert v["ci_ks_N_per_m"][0] <= ks <= v["ci_ks_N_per_m"][1], (m, ax, v["ci_ks_N_per_m"])
u = {x["plane"]: x for x in d["fit"]["unbalance"]}
import math
for p, gmm, deg in (("disk1", 140, 60), ("disk2", 105, 200), ("disk3", 175, 300)):
    lo, hi = u[p]["ci_kg_m"]
    assert lo <= gmm * 1e-6 <= hi, u[p]
    assert hi - lo < 0.06 * gmm * 1e-6, u[p]
    alo, ahi = u[p]["ci_angle_rad"]
    off = abs(math.remainder(math.radians(deg) - u[p]["angle_rad"], 2 * math.pi))
    assert off <= 0.5 * (ahi - alo), u[p]
    assert ahi - alo < math.radians(6), u[p]
# the model's critical speeds with the identified values match the measured ones
for pk in d["peaks"]:
    if pk["used"]:
        assert abs(pk["model_m2_rad_per_s"] - pk["speed_rad_per_s"]) < 4 * pk["u_rad_per_s"] + 0.3, pk
PY
ok
# the fit's own noise estimate against the simulator's 1.5 um at 5 kHz, 200 -> 600 rad/s
# (noise_ref.bash; measured 0.986: the extractor's kernel correlates neighbouring
# revolutions' noise a little)
check_noise "$TMP/out" 200 600 5000 1.5 0.05 && ok || fail "samples: noise estimate"
finish
