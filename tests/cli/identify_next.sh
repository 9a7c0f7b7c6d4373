#!/usr/bin/env bash
# Method 1 joint's next run (docs/identify.md, "The next run"): on the three sample rigs,
# three run-ups whose kp the ke line cannot separate are identified; the report suggests
# one more run from the joint fit's covariance (JSON match.next_run, suggest_from
# "joint") with the standard errors it predicts; that run is then simulated at the
# suggested kp_r, kp_s and added. Checked: every standard error of the joint (ki, ks,
# both axes) shrinks, by the predicted factor within a factor of 3 (the prediction gives
# the new run the information of the measured run nearest in kp, scaled with ke for a
# rigid mode: measured on these sets, the actual factor is 0.48-0.50 times the
# predicted one on the thesis rig, 1.1-2.5 times on the heavy rotor and 0.70-1.03 times
# on the overhung rotor; shrink factors 0.14-0.20, 0.075-0.12 and 0.50-0.68), and
# the four-run joint's 95 % intervals hold the truth (the simulator's input). Both
# documents validate against docs/json/identify.schema.json (next_run not null).
# The run-ups are made as the rig records them: the step keyphasor (the default),
# sensor noise and sensor offsets. Under AddressSanitizer this is left out (eight
# simulated run-ups and six Method 1 solves; the same code runs in identify_rigs.sh).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
: "${AMBKIT_SRC:?AMBKIT_SRC must name the source tree}"
skip_under_asan "eight simulated run-ups and six Method 1 solves"

# check_next FIRST.json SECOND.json KI_R KS_R KI_S KS_S: the suggestion in FIRST, its
# prediction against SECOND (the same runs and the suggested one)
check_next() {
  python3 - "$@" <<'PY'
import json, sys
import jsonschema
docs = [json.load(open(f)) for f in sys.argv[1:3]]
schema = json.load(open(sys.argv[7]))
for d in docs:
    jsonschema.Draft202012Validator(schema).validate(d)
first, second = (d["match"] for d in docs)
truth = dict(zip(("ki_r", "ks_r", "ki_s", "ks_s"), map(float, sys.argv[3:7])))
assert first["suggest_from"] == "joint", first["suggest_from"]
assert not (first["r"]["separable"] and first["s"]["separable"])
nx = first["next_run"]
j = second["joint"]
assert second["suggest_from"] in ("joint", "none", "line")
for ax in "rs":
    lo, hi = nx["kp_range_A_per_m"][ax]
    assert lo <= nx["kp_A_per_m"][ax] <= hi, (ax, nx["kp_A_per_m"][ax], lo, hi)
    for p, unit in (("ki", "N_per_A"), ("ks", "N_per_m")):
        now = nx[f"se_{p}_{unit}"][ax]
        pred = nx[f"se_{p}_predicted_{unit}"][ax] / now
        got = j[f"se_{p}_{unit}"][ax] / now
        lo_ci, hi_ci = j[f"ci_{p}_{unit}"][ax]
        t = truth[f"{p}_{ax}"]
        print(f"  {p}_{ax}: se {now:.4g} -> {j[f'se_{p}_{unit}'][ax]:.4g}, factor {got:.3f} "
              f"(predicted {pred:.3f}, ratio {got / pred:.2f}); four runs "
              f"{100 * (j[f'{p}_{unit}'][ax] / t - 1):+.2f} %, 95% [{lo_ci:.6g}, {hi_ci:.6g}]"
              f" truth {t:.6g}")
        assert got < 1, (p, ax, "did not shrink")
        assert 1 / 3 <= got / pred <= 3, (p, ax, got, pred)
        assert lo_ci <= t <= hi_ci, (p, ax, "interval misses the truth")
PY
}

# next_run FIRST.json RIG OUT SIMULATE-ARGS...: simulate the suggested run
next_run() {
  local first=$1 rig=$2 out=$3; shift 3
  local kr ks
  kr=$(jq '.match.next_run.kp_A_per_m.r | round' "$first")
  ks=$(jq '.match.next_run.kp_A_per_m.s | round' "$first")
  echo "  suggested next run: kp_r $kr, kp_s $ks A/m"
  "$A" simulate "$rig" --kp-r "$kr" --kp-s "$ks" "$@" --force -o "$out" >/dev/null \
    2>"$TMP/err" || fail "simulate $out: $(head -3 "$TMP/err")"
}

# one_rig NAME RIG "KP..." SEED0 TRUTH(4) -- SIMULATE-ARGS...
one_rig() {
  local name=$1 rig=$2 kps=$3 seed=$4 t1=$5 t2=$6 t3=$7 t4=$8; shift 9
  local files=()
  for kp in $kps; do
    "$A" simulate "$rig" --kp "$kp" "$@" --seed "$seed" --force -o "$TMP/$name$kp.amb" \
      >/dev/null 2>"$TMP/err" || fail "simulate $name $kp: $(head -3 "$TMP/err")"
    files+=("$TMP/$name$kp.amb")
    seed=$((seed + 1))
  done
  expect_status 0 "$A" identify "$rig" "${files[@]}" --method match --json
  cp "$TMP/out" "$TMP/$name-1.json"
  next_run "$TMP/$name-1.json" "$rig" "$TMP/${name}next.amb" "$@" --seed "$seed"
  expect_status 0 "$A" identify "$rig" "${files[@]}" "$TMP/${name}next.amb" --method match \
    --json
  cp "$TMP/out" "$TMP/$name-2.json"
  echo "$name:"
  check_next "$TMP/$name-1.json" "$TMP/$name-2.json" "$t1" "$t2" "$t3" "$t4" \
    "$AMBKIT_SRC/docs/json/identify.schema.json" && ok ||
    fail "$name: the next run's prediction"
}

# the thesis rig, kp 15500-16300 A/m (the line cannot separate axis r), 10 s run-ups
one_rig bath "$S/bath-rig.yaml" "15500 15900 16300" 91 92 0.29e6 101 0.33e6 -- \
  --runup 200:600 --duration 10 --fs 2500 --ki-r 92 --ki-s 101 --ks-r 0.29e6 --ks-s 0.33e6 \
  --unbalance disk1:4g@60 --unbalance disk2:3g@200 --unbalance disk3:5g@300 --noise-um 1.5 \
  --offset-um 12,-8,20,5
# the heavy two-disk rotor (AF 13-20), kp 10800-11200 A/m (identify_suggest.sh's set)
one_rig heavy "$S/heavy-rig.yaml" "10800 11000 11200" 54 95 0.22e6 105 0.18e6 -- \
  --runup 40:140 --duration 30 --fs 1000 --ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6 \
  --unbalance disk1:10g@30 --unbalance disk2:8g@200 --noise-um 2 --offset-um -22,14,30,-8
# the overhung rotor (AF 2-6), kp 12000-18600 A/m (identify_rigs.sh's set: the line
# separates neither axis, the joint does)
one_rig overhung "$S/overhung-rig.yaml" "12000 15300 18600" 71 93 0.28e6 102 0.32e6 -- \
  --runup 200:850 --duration 10 --fs 2500 --ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6 \
  --unbalance disk:2g@45 --unbalance mid:3g@250 --noise-um 1.5 --offset-um 15,-10,8,-20
finish
