#!/usr/bin/env bash
# Method 1 (critical-speed matching) on the heavy two-disk rotor (issue 18), from run-ups
# made by `ambkit simulate` as the rig records them: the default step keyphasor (the key
# edge sampled at 1 kHz) and 2 um of sensor noise; the truth is the simulator's input
# (ki_r 95 N/A, ks_r 0.22 MN/m, ki_s 105 N/A, ks_s 0.18 MN/m), the rig file's design
# values are ki 100 N/A, ks 0.2 MN/m on both axes.
# - the shipped heavy samples (kp 9000/11000/13000, step key): the report's design
#   values are the heavy rig's, not the thesis rig's; Method 1 separates ki from ks and
#   gets ki within 2 %;
# - kp 10800/11000/11200 (too close): Method 1 says it cannot separate ki from ks and
#   suggests kp values derived from the runs (the smallest spread about their kp that
#   gives ki a relative standard error of 0.5 %, inside the model's stable range: not
#   its ends); new run-ups at the suggested kp then give Method 1 ki within 2 % on both
#   axes (the issue's acceptance), with 95 % intervals holding the truth; Method 2 on
#   them ki within 0.5 %, ks within 2 %, and its table prints the rig's design values.
# Under AddressSanitizer this is left out: the same code runs in the other identify tests.
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
if ldd "$A" 2>/dev/null | grep -q libasan; then
  echo "AddressSanitizer build: left out (simulated run-ups and three Method 1 solves)"
  finish; exit
fi
HRIG=$S/heavy-rig.yaml

m1_within() {   # m1_within JSON TOL: Method 1 separable on both axes, ki within TOL
  python3 - "$@" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["match"]
tol = float(sys.argv[2])
for ax, ki, ks in (("r", 95.0, 0.22e6), ("s", 105.0, 0.18e6)):
    v = m[ax]
    print(f"  Method 1 {ax}: separable {v['separable']}, ki {v['ki_N_per_A']} "
          f"({100 * (v['ki_N_per_A'] / ki - 1):+.2f} %), ks {v['ks_N_per_m']}, "
          f"95% ki {v['ci_ki_N_per_A']}")
    assert v["separable"] and abs(v["ki_N_per_A"] / ki - 1) < tol, (ax, v["ki_N_per_A"])
    assert v["design"] == {"ki_N_per_A": 100.0, "ks_N_per_m": 2e5, "source": "rig"}, v["design"]
PY
}

# --- the shipped heavy samples: design values from the rig, Method 1 within 2 %
expect_status 0 "$A" identify "$HRIG" "$S"/heavy-runup-kp9000.amb "$S"/heavy-runup-kp11000.amb \
  "$S"/heavy-runup-kp13000.amb --method match --json
cp "$TMP/out" "$TMP/ship.json"
m1_within "$TMP/ship.json" 0.02 && ok || fail "heavy samples: Method 1"

# --- kp 10800-11200 A/m: cannot separate; the suggestion
HTRUE="--ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6"
HUNB="--unbalance disk1:10g@30 --unbalance disk2:8g@200"
sim_heavy() {   # sim_heavy OUT SEED KP-ARGS... (step key, 2 um noise)
  local out=$1 seed=$2; shift 2
  "$A" simulate "$HRIG" --runup 40:140 --duration 30 --fs 1000 "$@" $HTRUE $HUNB \
     --noise-um 2 --seed "$seed" --force -o "$out" >/dev/null 2>"$TMP/err" ||
    fail "simulate $out: $(head -3 "$TMP/err")"
}
sim_heavy "$TMP/h10800.amb" 54 --kp 10800
sim_heavy "$TMP/h11000.amb" 52 --kp 11000
sim_heavy "$TMP/h11200.amb" 55 --kp 11200
expect_status 0 "$A" identify "$HRIG" "$TMP"/h10800.amb "$TMP"/h11000.amb "$TMP"/h11200.amb \
  --method match --json
cp "$TMP/out" "$TMP/close.json"
python3 - "$TMP/close.json" <<'PY' && ok || fail "heavy, kp 10800-11200: verdict or suggestion"
import json, sys
m = json.load(open(sys.argv[1]))["match"]
for ax in "rs":
    v = m[ax]
    lo, mid, hi = v["suggest_kp_A_per_m"]
    slo, shi = v["stable_kp_range_A_per_m"]
    print(f"  axis {ax}: separable {v['separable']} (rel. se of ki {100 * v['rel_se_ki']:.1f} %), "
          f"suggested {lo:.0f} {mid:.0f} {hi:.0f} A/m in {slo:.0f}..{shi:.0f}, "
          f"ki to {100 * v['suggest_rel_se_ki']:.2f} %")
    assert not v["separable"] and v["design"]["ki_N_per_A"] == 100.0
    # derived, not the range's ends: well inside it, about the runs' kp (11000)
    assert slo < lo < mid < hi < shi and abs(mid - 11000) < 1 and hi - lo < 0.5 * (shi - slo)
    assert v["suggest_rel_se_ki"] <= 0.005 + 1e-12
PY
for k in 0 1 2; do
  kr=$(jq ".match.r.suggest_kp_A_per_m[$k] | round" "$TMP/close.json")
  ks=$(jq ".match.s.suggest_kp_A_per_m[$k] | round" "$TMP/close.json")
  echo "  suggested run $((k + 1)): kp_r $kr, kp_s $ks A/m"
  sim_heavy "$TMP/hs$k.amb" $((61 + k)) --kp-r "$kr" --kp-s "$ks"
done

# --- the suggested runs: Method 1 ki within 2 % with intervals holding the truth
expect_status 0 "$A" identify "$HRIG" "$TMP"/hs0.amb "$TMP"/hs1.amb "$TMP"/hs2.amb --json
cp "$TMP/out" "$TMP/sug.json"
m1_within "$TMP/sug.json" 0.02 && ok || fail "heavy, suggested kp: Method 1 not within 2 %"
python3 - "$TMP/sug.json" <<'PY' && ok || fail "heavy, suggested kp: Method 1 intervals or Method 2"
import json, sys
m = json.load(open(sys.argv[1]))["match"]
for ax, ki, ks in (("r", 95.0, 0.22e6), ("s", 105.0, 0.18e6)):
    v = m[ax]
    assert v["ci_ki_N_per_A"][0] <= ki <= v["ci_ki_N_per_A"][1], (ax, v["ci_ki_N_per_A"])
    assert v["ci_ks_N_per_m"][0] <= ks <= v["ci_ks_N_per_m"][1], (ax, v["ci_ks_N_per_m"])
# Method 2 on the same runs (as before the suggestion was derived: ki 0.5 %, ks 2 %)
f = json.load(open(sys.argv[1]))["fit"]
for ax, ki, ks in (("r", 95.0, 0.22e6), ("s", 105.0, 0.18e6)):
    v = f[ax]
    print(f"  Method 2 {ax}: ki {100 * (v['ki_N_per_A'] / ki - 1):+.3f} %, "
          f"ks {100 * (v['ks_N_per_m'] / ks - 1):+.3f} %")
    assert abs(v["ki_N_per_A"] / ki - 1) < 0.005 and abs(v["ks_N_per_m"] / ks - 1) < 0.02, ax
PY
# Method 2's table: the design column holds the heavy rig's values
expect_status 0 "$A" identify "$HRIG" "$TMP"/hs0.amb "$TMP"/hs1.amb "$TMP"/hs2.amb --method fit
expect_grep '^  ki_r .* 100\.00 N/A \([+-][0-9.]+%\)$' "$TMP/out"
expect_grep '^  ks_s .* 0\.200 MN/m \([+-][0-9.]+%\)$' "$TMP/out"
finish
