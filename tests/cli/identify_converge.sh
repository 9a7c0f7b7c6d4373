#!/usr/bin/env bash
# Method 1's outer passes converge, and its intervals hold the truth, on a shorter copy of
# tests/bench/bench_ident.sh's set: three run-ups of the thesis rig made by `ambkit
# simulate` as the rig records them (the default step keyphasor sampled at 5 kHz, 0.1 um
# of sensor noise; 10 s instead of 25 s, 200 -> 600 rad/s), ki, ks different on r and s;
# the truth is the simulator's input (ki_r 95, ki_s 99 N/A, ks_r 0.29, ks_s 0.32 MN/m),
# the rig's design values (97.95 N/A, 0.306 MN/m) are where Method 1 starts.
# Each run's matched ke depends on the ki it is matched with (the damping ki kd): the
# passes solve the fixed point ki = fitted ki by Newton steps (ident_match_fixed.c), and
# the intervals are those of that fixed point (kefit.h). Before, the passes were an
# under-relaxed plain iteration with a Jacobian kept from the first pass: on the 25 s set
# 15 passes without converging, and ks_s's interval missed the truth.
# Asserted: converged within 8 passes (measured: 5), ki within 0.5 % and ks within 3 %
# (measured: ki +0.17 / +0.14 %, ks +1.6 / +1.2 %: the noise of the peak speeds, u(Nc)
# 0.03-0.1 rad/s, amplified about 13 times into ks), every 95 % interval holding the truth.
# Under AddressSanitizer this is left out (three simulated run-ups; the same code runs in
# the other identify tests).
set -u
. "$(dirname "$0")/lib.bash"
skip_under_asan "simulated run-ups"
A="$AMBKIT"; R="$AMBKIT_SAMPLES/bath-rig.yaml"
for kp in 12400 15900 18400; do
  "$A" simulate "$R" --runup 200:600 --duration 10 --fs 5000 --kp "$kp" --ki-r 95 --ki-s 99 \
    --ks-r 2.9e5 --ks-s 3.2e5 --unbalance disk1:0.3g@0 --unbalance disk2:0.2g@70 \
    --unbalance disk3:0.25g@140 --noise-um 0.1 --seed "$kp" -o "$TMP/c$kp.amb" --force \
    >/dev/null 2>"$TMP/err" || fail "simulate kp $kp: $(head -3 "$TMP/err")"
done
expect_status 0 "$A" identify "$R" "$TMP"/c12400.amb "$TMP"/c15900.amb "$TMP"/c18400.amb \
  --method match --json
cp "$TMP/out" "$TMP/m1.json"
python3 - "$TMP/m1.json" <<'PY' && ok || fail "Method 1 on the thesis rig's 10 s run-ups"
import json, sys
m = json.load(open(sys.argv[1]))["match"]
print(f"  Method 1: {m['passes']} passes, converged {m['converged']}, "
      f"{m['model_evaluations']} model evaluations")
assert m["converged"] and m["passes"] <= 8, (m["passes"], m["converged"])
for ax, ki, ks in (("r", 95.0, 2.9e5), ("s", 99.0, 3.2e5)):
    v = m[ax]
    eki, eks = v["ki_N_per_A"] / ki - 1, v["ks_N_per_m"] / ks - 1
    print(f"  {ax}: ki {100 * eki:+.3f} % {v['ci_ki_N_per_A']}, ks {100 * eks:+.2f} % "
          f"{v['ci_ks_N_per_m']}")
    assert v["separable"] and abs(eki) < 0.005 and abs(eks) < 0.03, (ax, eki, eks)
    assert v["ci_ki_N_per_A"][0] <= ki <= v["ci_ki_N_per_A"][1], (ax, v["ci_ki_N_per_A"])
    assert v["ci_ks_N_per_m"][0] <= ks <= v["ci_ks_N_per_m"][1], (ax, v["ci_ks_N_per_m"])
PY
finish
