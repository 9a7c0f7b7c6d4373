#!/usr/bin/env bash
# Method 2 at a sharp resonance swept fast (issue 18): the heavy two-disk rotor with its
# derivative gain lowered to kd 8 A s/m, kp 9000/10000/11000 A/m, amplification factors
# AF = 1/(2 zeta) of its first two modes 21-32 as `campbell` computes them from the
# closed-loop poles (checked below, not assumed), swept 40 -> 140 rad/s in 5 s
# (20 rad/s^2: the speed moves by about one peak width per revolution). Run-ups by
# `ambkit simulate` as the rig records them: the sampled step key (the heavy rig's
# default keyphasor), 2 um noise and the heavy samples' sensor offsets. Truth: the
# simulator's input. Acceptance: ki within 0.5 %, ks within 2 %, 95 % intervals holding
# the truth, every run modelled as a run-up, and the residual at most 1.1 x the noise.
# The noise reference is not the fit's own estimate but computed from the simulator's
# noise: a 1X vector of one revolution of N samples has 2 sigma^2 / N per real component,
# N = 2 pi fs / w, averaged over the revolutions of a linear 40 -> 140 rad/s ramp (mean w
# over revolutions = int w^2 dt / int w dt). The fit's own model-free estimate (noise_m,
# ident_noise.h) must agree with it within 15 % (its own standard error here is about 4 %:
# 72 revolutions per run, differences of order 16; the second differences it used before
# read 2.6 times the noise on these runs, because the response changes so fast from one
# revolution to the next).
# Measured (this build): ki -0.20 / +0.32 %, ks -1.27 / +1.16 % (r / s); residual 0.994 x
# noise_m, noise_m 1.02 x the reference.
# Cost: about 10 s. Under AddressSanitizer it is left out (the same code runs under it in
# tests/unit/test_ident_sweep.c, with fault injection).
set -u
. "$(dirname "$0")/lib.bash"
. "$(dirname "$0")/noise_ref.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
if ldd "$A" 2>/dev/null | grep -q libasan; then
  echo "AddressSanitizer build: left out (tests/unit/test_ident_sweep.c runs the code)"; finish; exit
fi
RIG=$S/heavy-rig.yaml
TRUE="--ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6"
# the amplification factors at kd 8 from the closed-loop poles at the 1X crossings
for kp in 9000 10000 11000; do
  expect_status 0 "$A" campbell "$RIG" --speeds 40:140:10 --kd 8 --kp $kp $TRUE --json
  cp "$TMP/out" "$TMP/c$kp.json"
done
python3 - "$TMP"/c9000.json "$TMP"/c10000.json "$TMP"/c11000.json <<'PY' || fail "amplification factors"
import json, sys
af = [1 / (2 * c["damping_ratio"]) for f in sys.argv[1:]
      for c in json.load(open(f))["critical_speeds"]]
print(f"  AF of the first modes at kd 8, kp 9000-11000 A/m: {min(af):.1f}-{max(af):.1f}")
assert len(af) >= 6 and 19 < min(af) and 29 < max(af) < 35, af
PY
seed=81
for kp in 9000 10000 11000; do
  "$A" simulate "$RIG" --runup 40:140 --duration 5 --fs 1000 --kp $kp --kd 8 $TRUE \
     --unbalance disk1:10g@30 --unbalance disk2:8g@200 --noise-um 2 --seed $seed \
     --offset-um -22,14,30,-8 --force -o "$TMP/h$kp.amb" >/dev/null 2>"$TMP/err" ||
    fail "simulate kp $kp: $(head -3 "$TMP/err")"
  seed=$((seed + 1))
done
expect_status 0 "$A" identify "$RIG" "$TMP"/h9000.amb "$TMP"/h10000.amb "$TMP"/h11000.amb \
  --method fit --json
cp "$TMP/out" "$TMP/fit.json"
python3 - "$TMP/fit.json" <<'PY' || fail "AF 30, 20 rad/s^2: Method 2"
import json, math, sys
f = json.load(open(sys.argv[1]))["fit"]
for ax, ki, ks in (("r", 95.0, 0.22e6), ("s", 105.0, 0.18e6)):
    v = f[ax]
    eki, eks = v["ki_N_per_A"] / ki - 1, v["ks_N_per_m"] / ks - 1
    print(f"  Method 2 {ax}: ki {100 * eki:+.3f} %, ks {100 * eks:+.3f} %, "
          f"95% ki {v['ci_ki_N_per_A']}, ks {v['ci_ks_N_per_m']}")
    assert abs(eki) < 0.005 and abs(eks) < 0.02, (ax, eki, eks)
    assert v["ci_ki_N_per_A"][0] <= ki <= v["ci_ki_N_per_A"][1], (ax, v["ci_ki_N_per_A"])
    assert v["ci_ks_N_per_m"][0] <= ks <= v["ci_ks_N_per_m"][1], (ax, v["ci_ks_N_per_m"])
models = [r["sweep_model"] for r in f["runs"]]
assert all(m == "run-up" for m in models), models
w0, w1, fs, noise = 40.0, 140.0, 1000.0, 2e-6
wmean = (w1 ** 3 - w0 ** 3) / 3 / ((w1 ** 2 - w0 ** 2) / 2)
expect = math.sqrt(2 * noise ** 2 * wmean / (2 * math.pi * fs))
ratio = f["sigma_m"] / expect
print(f"  residual {1e6 * f['sigma_m']:.4f} um, noise of a 1X vector {1e6 * expect:.4f} um: "
      f"{ratio:.3f} (the fit's own noise estimate {1e6 * f['noise_m']:.3f} um)")
assert ratio <= 1.1, ratio
print(f"  its residual / its own noise estimate {f['sigma_m'] / f['noise_m']:.3f}")
PY
check_noise "$TMP/fit.json" 40 140 1000 2 0.15 || fail "AF 30, 20 rad/s^2: the noise estimate"
finish
