#!/usr/bin/env bash
# Identification on the two other sample rigs (issue 18), from run-ups made by
# `ambkit simulate` with known ki, ks (the truth is the simulator's input):
# - the heavy two-disk rotor's shipped run-ups (samples/heavy-runup-kp*.amb, made by
#   samples/make-samples.sh with the default step keyphasor and 2 um noise; 30 s sweeps
#   through peaks with amplification factors 13-20): Method 2 ki within 0.5 %, ks within
#   2 %, residual at most 1.1 x the noise, 95 % intervals holding the truth, every run
#   modelled by the run-up itself (sweep_model "run-up");
# - Method 1 on kp 9000/11000/13000: ki within 2 % (its verdict on close kp and its
#   suggestion followed: tests/cli/identify_suggest.sh);
# - the overhung rotor: Method 2 ki within 1 %, ks within 3 %, intervals holding the
#   truth; Method 1 joint ki within 2 %, ks within 5 %, intervals holding the truth
#   (ideal key, and again on run-ups with the default step key).
# The heavy rotor's run-ups here carry the default step keyphasor (1 kHz), as the shipped
# heavy samples do. The overhung rotor's use the ideal keyphasor (--key ideal) on purpose:
# at its 2.5 kHz the step key's angle still leaves Method 2 a residual of 1.22 x the noise
# (measured with the censored key fit), against the 1.1 this test asserts (issue 11).
# On both, the fit's own noise estimate within 5 % of the simulator's (noise_ref.bash;
# measured 0.99-1.00).
# Under AddressSanitizer only the shipped-sample part runs (the rest is the same code).
set -u
. "$(dirname "$0")/lib.bash"
. "$(dirname "$0")/noise_ref.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
asan=0; ldd "$A" 2>/dev/null | grep -q libasan && asan=1

check_fit() {   # check_fit JSON kir ksr kis kss tol_ki tol_ks [noci]
  python3 - "$@" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
kir, ksr, kis, kss, tki, tks = map(float, sys.argv[2:8])
need_ci = len(sys.argv) < 9
f = d["fit"]
for ax, ki, ks in (("r", kir, ksr), ("s", kis, kss)):
    v = f[ax]
    eki, eks = v["ki_N_per_A"] / ki - 1, v["ks_N_per_m"] / ks - 1
    print(f"  Method 2 {ax}: ki {100 * eki:+.3f} %, ks {100 * eks:+.3f} %, "
          f"95% ki {v['ci_ki_N_per_A']}, ks {v['ci_ks_N_per_m']}")
    assert abs(eki) < tki and abs(eks) < tks, (ax, eki, eks)
    if need_ci:
        assert v["ci_ki_N_per_A"][0] <= ki <= v["ci_ki_N_per_A"][1], (ax, v["ci_ki_N_per_A"])
        assert v["ci_ks_N_per_m"][0] <= ks <= v["ci_ks_N_per_m"][1], (ax, v["ci_ks_N_per_m"])
ratio = f["sigma_m"] / f["noise_m"]
print(f"  residual / noise {ratio:.3f}; sweep models {[r['sweep_model'] for r in f['runs']]}")
assert ratio <= 1.1, ratio
PY
}

# --- heavy rotor, shipped samples (step key)
HRIG=$S/heavy-rig.yaml
expect_status 0 "$A" identify "$HRIG" "$S"/heavy-runup-kp9000.amb "$S"/heavy-runup-kp11000.amb \
  "$S"/heavy-runup-kp13000.amb --method fit --json
cp "$TMP/out" "$TMP/heavy.json"
check_fit "$TMP/heavy.json" 95 0.22e6 105 0.18e6 0.005 0.02 || fail "heavy samples: Method 2"
check_noise "$TMP/heavy.json" 40 140 1000 2 0.05 || fail "heavy samples: noise estimate"
jq -e '[.fit.runs[].sweep_model] | all(. == "run-up")' "$TMP/heavy.json" >/dev/null && ok ||
  fail "heavy samples: not modelled as run-ups"
if [ $asan = 1 ]; then echo "AddressSanitizer build: the simulated part is left out"; finish; exit; fi

# --- heavy rotor, Method 1's verdict and suggestion (make-samples.sh's parameters)
HTRUE="--ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6"
HUNB="--unbalance disk1:10g@30 --unbalance disk2:8g@200"
sim_heavy() {   # sim_heavy OUT SEED KP-ARGS...
  local out=$1 seed=$2; shift 2
  "$A" simulate "$HRIG" --runup 40:140 --duration 30 --fs 1000 "$@" $HTRUE $HUNB \
     --noise-um 2 --seed "$seed" --force -o "$out" >/dev/null 2>"$TMP/err" ||
    fail "simulate $out: $(head -3 "$TMP/err")"
}
seed=51
for kp in 9000 11000 13000; do sim_heavy "$TMP/h$kp.amb" $seed --kp $kp; seed=$((seed + 1)); done
expect_status 0 "$A" identify "$HRIG" "$TMP"/h9000.amb "$TMP"/h11000.amb "$TMP"/h13000.amb \
  --method match --json
cp "$TMP/out" "$TMP/m1w.json"
# kp 9000-13000 A/m: Method 1 separates ki from ks, ki within 2 % (the issue's acceptance
# for Method 1 on the heavy rotor)
python3 - "$TMP/m1w.json" <<'PY' || fail "heavy, kp 9000-13000: Method 1"
import json, sys
m = json.load(open(sys.argv[1]))["match"]
for ax, ki in (("r", 95.0), ("s", 105.0)):
    v = m[ax]
    print(f"  Method 1 {ax}: separable {v['separable']}, ki {100 * (v['ki_N_per_A'] / ki - 1):+.2f} %")
    assert v["separable"] and abs(v["ki_N_per_A"] / ki - 1) < 0.02, (ax, v["ki_N_per_A"])
PY
# kp 10800-11200 A/m (too close): Method 1's verdict, its kp suggestion, and the
# suggestion followed in new run-ups: tests/cli/identify_suggest.sh (step key).

# --- overhung rotor
ORIG=$S/overhung-rig.yaml
seed=71
for kp in 12000 15300 18600; do
  "$A" simulate "$ORIG" --runup 200:850 --duration 10 --fs 2500 --kp $kp \
     --ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6 \
     --unbalance disk:2g@45 --unbalance mid:3g@250 --noise-um 1.5 --seed $seed --key ideal \
     --force -o "$TMP/o$kp.amb" >/dev/null 2>"$TMP/err" || fail "simulate overhung: $(head -3 "$TMP/err")"
  seed=$((seed + 1))
done
expect_status 0 "$A" identify "$ORIG" "$TMP"/o12000.amb "$TMP"/o15300.amb "$TMP"/o18600.amb \
  --method both --json
cp "$TMP/out" "$TMP/over.json"
check_fit "$TMP/over.json" 93 0.28e6 102 0.32e6 0.01 0.03 || fail "overhung: Method 2"
check_noise "$TMP/over.json" 200 850 2500 1.5 0.05 || fail "overhung: noise estimate"
# Method 1 on the overhung rotor: its peaks are well damped (AF 2-6), each run's u(ke)
# is about 1 % of ke and the ke line alone cannot separate ki from ks on these kp (its
# verdict, asserted); Method 1 joint (both axes' ki, ks from every run's peaks at once,
# the damping ki kd and ke = kp ki - ks in one model: docs/identify.md) gets ki within
# 2 % and ks within 5 % (measured: ki +0.36 / +0.04 %, ks +1.1 / +1.5 %), its 95 %
# intervals holding the truth. Before, Method 1 had only the line, and following its
# suggestion it got ki_r -12 %, ki_s -26 %.
# The same with the default step keyphasor (as the rig records; Method 1 matches peak
# speeds of |X|, which the key's angle does not move): measured ki +0.41 / +0.04 %,
# ks +2.9 / -0.27 %.
seed=71
for kp in 12000 15300 18600; do
  "$A" simulate "$ORIG" --runup 200:850 --duration 10 --fs 2500 --kp $kp \
     --ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6 \
     --unbalance disk:2g@45 --unbalance mid:3g@250 --noise-um 1.5 --seed $seed \
     --force -o "$TMP/ok$kp.amb" >/dev/null 2>"$TMP/err" || fail "simulate overhung: $(head -3 "$TMP/err")"
  seed=$((seed + 1))
done
expect_status 0 "$A" identify "$ORIG" "$TMP"/ok12000.amb "$TMP"/ok15300.amb "$TMP"/ok18600.amb \
  --method match --json
cp "$TMP/out" "$TMP/overk.json"
for f in "$TMP/over.json" "$TMP/overk.json"; do
python3 - "$f" <<'PY' && ok || fail "overhung: Method 1 joint ($f)"
import json, sys
m = json.load(open(sys.argv[1]))["match"]
j = m["joint"]
print(f"  Method 1 joint: {j['passes']} passes, converged {j['converged']}, chi2 {j['chi2']:.2f} "
      f"on {j['dof']} dof")
for ax, ki, ks in (("r", 93.0, 0.28e6), ("s", 102.0, 0.32e6)):
    assert not m[ax]["separable"], (ax, "the line separated")
    eki, eks = j["ki_N_per_A"][ax] / ki - 1, j["ks_N_per_m"][ax] / ks - 1
    print(f"  {ax}: ki {100 * eki:+.2f} % {j['ci_ki_N_per_A'][ax]}, ks {100 * eks:+.2f} % "
          f"{j['ci_ks_N_per_m'][ax]}")
    assert abs(eki) < 0.02 and abs(eks) < 0.05, (ax, eki, eks)
    assert j["ci_ki_N_per_A"][ax][0] <= ki <= j["ci_ki_N_per_A"][ax][1], ax
    assert j["ci_ks_N_per_m"][ax][0] <= ks <= j["ci_ks_N_per_m"][ax][1], ax
PY
done
finish
