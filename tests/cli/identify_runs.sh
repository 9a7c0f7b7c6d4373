#!/usr/bin/env bash
# ambkit identify on run-ups made by ambkit simulate (the real thesis rig, 10 s at 2.5 kHz,
# r and s different, sensor noise): ki within 1% and ks within 3% of the values the
# simulator was given, 95% intervals containing them (Method 2; Method 1 to the same
# tolerances here, its intervals from 1 degree of freedom); --update-rig; a single run;
# a log without its controller settings.
# The ideal key on purpose: the tolerances are the identification's at 0.1 um noise; with
# the sampled step key at 2.5 kHz (smoothed angle) Method 2's ks is 1.4 % off and its
# interval misses it (measured on these runs), the open part of issue 11 for `interval`.
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; R="$AMBKIT_SAMPLES/bath-rig.yaml"
for kp in 12400 15900 18400; do
  "$A" simulate "$R" --runup 250:650 --duration 10 --fs 2500 --kp "$kp" --ki-r 95 --ki-s 99 \
    --ks-r 2.9e5 --ks-s 3.2e5 --unbalance disk1:0.3g@0 --unbalance disk2:0.2g@70 \
    --unbalance disk3:0.25g@140 --noise-um 0.1 --seed "$kp" -o "$TMP/run$kp.csv" \
    --key ideal >/dev/null \
    || fail "simulate kp=$kp"
done
RUNS="$TMP/run12400.csv $TMP/run15900.csv $TMP/run18400.csv"
# shellcheck disable=SC2086
expect_status 0 "$A" identify "$R" $RUNS --json
cp "$TMP/out" "$TMP/id.json"
python3 - "$TMP/id.json" <<'PY' || fail "identified values off"
import json, sys
d = json.load(open(sys.argv[1]))
true = {"r": (95.0, 2.9e5), "s": (99.0, 3.2e5)}
for ax, (ki, ks) in true.items():
    f = d["fit"][ax]
    assert abs(f["ki_N_per_A"] / ki - 1) < 0.01, (ax, f)
    assert abs(f["ks_N_per_m"] / ks - 1) < 0.03, (ax, f)
    assert f["ci_ki_N_per_A"][0] <= ki <= f["ci_ki_N_per_A"][1], (ax, f)
    assert f["ci_ks_N_per_m"][0] <= ks <= f["ci_ks_N_per_m"][1], (ax, f)
    m = d["match"][ax]
    assert m["separable"]
    assert abs(m["ki_N_per_A"] / ki - 1) < 0.01, (ax, m)
    assert abs(m["ks_N_per_m"] / ks - 1) < 0.03, (ax, m)
    assert m["ci_ki_N_per_A"][0] <= ki <= m["ci_ki_N_per_A"][1], (ax, m)
    assert m["ci_ks_N_per_m"][0] <= ks <= m["ci_ks_N_per_m"][1], (ax, m)
# the unbalance the simulator was given comes back (g mm = 1e-6 kg m): 10.5, 7, 8.75
u = {x["plane"]: x for x in d["fit"]["unbalance"]}
for p, gmm in (("disk1", 10.5), ("disk2", 7.0), ("disk3", 8.75)):
    assert abs(u[p]["kg_m"] * 1e6 / gmm - 1) < 0.02, u[p]
assert len(d["peaks"]) >= 6
PY
ok
# the table: both methods, the design values, the comparison, the split of the time
# shellcheck disable=SC2086
expect_status 0 "$A" identify "$R" $RUNS --axis s
expect_grep 'Method 1: critical-speed matching' "$TMP/out"
expect_grep 'Method 2: whole-response fit' "$TMP/out"
expect_grep 'design \(rig\)' "$TMP/out"
expect_grep 'which method the data support' "$TMP/out"
expect_grep 'reading and synchronous extraction' "$TMP/out"
# --update-rig: writes, keeps comments, reads back; refuses to overwrite without --force
# shellcheck disable=SC2086
expect_status 0 "$A" identify "$R" $RUNS --method fit --update-rig "$TMP/new.yaml"
expect_grep 'identified by ambkit identify' "$TMP/new.yaml"
expect_grep '^# The Bath AMB' "$TMP/new.yaml"
expect_status 0 "$A" rig "$TMP/new.yaml" --json
python3 - "$TMP/out" <<'PY' || fail "updated rig does not read back the identified values"
import json, sys
d = json.load(open(sys.argv[1]))
for b in d["ambs"]:
    axes = {a["axis"]: a for a in b["axes"]}
    assert abs(axes["r"]["ki_N_per_A"] / 95 - 1) < 0.01, axes
    assert abs(axes["s"]["ks_N_per_m"] / 3.2e5 - 1) < 0.03, axes
PY
ok
# shellcheck disable=SC2086
expect_status 2 "$A" identify "$R" $RUNS --method fit --update-rig "$TMP/new.yaml"
expect_grep 'exists' "$TMP/err"
# shellcheck disable=SC2086
expect_status 0 "$A" identify "$R" $RUNS --method fit --update-rig "$TMP/new.yaml" --force
# one run: Method 1 cannot separate ki from ks and says so, with ke and kp to try
expect_status 0 "$A" identify "$R" "$TMP/run15900.csv" --method match
expect_grep 'CANNOT SEPARATE' "$TMP/out"
expect_grep 'one run' "$TMP/out"
# a log without its controller settings: bad input, unless given on the command line
grep -v '^# kp_' "$TMP/run12400.csv" > "$TMP/nokp.csv"
expect_status 2 "$A" identify "$R" "$TMP/nokp.csv" "$TMP/run15900.csv" --method fit
expect_grep 'kp_r' "$TMP/err"
expect_status 0 "$A" identify "$R" "$TMP/nokp.csv" "$TMP/run15900.csv" --method fit \
  --settings 1:kp=12400
finish
