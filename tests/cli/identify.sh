#!/usr/bin/env bash
# ambkit identify: --pairs (step 3 alone), usage errors, and the table/JSON shape.
# Expected numbers are computed by hand from ke = kp ki - ks (thesis eq. 5.1).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"

# three exact pairs made from ki = 97.95 N/A, ks = 0.306 MN/m (the design values)
expect_status 0 "$A" identify --pairs 12400:908580,15900:1251405,18400:1496280 --json
python3 - "$TMP/out" <<'PY' || fail "exact pairs: ki/ks not recovered"
import json, sys
d = json.load(open(sys.argv[1]))["kefit"]
assert abs(d["ki_N_per_A"] / 97.95 - 1) < 1e-9, d["ki_N_per_A"]
assert abs(d["ks_N_per_m"] / 0.306e6 - 1) < 1e-8, d["ks_N_per_m"]
assert d["separable"] and d["dof"] == 1 and d["interval_from"] == "scatter"
PY
ok
# units and suffixes: the same pairs written three ways
expect_status 0 "$A" identify --pairs 12.4k:908.58k,15900A/m:1.251405MN/m,18400:1496280N/m
expect_grep 'ki +97.95 N/A' "$TMP/out"
expect_grep 'design \(rig\)' "$TMP/out"
# two runs: no interval from scatter, said in words; with sd: propagated
expect_status 0 "$A" identify --pairs 18400:9.19e5,15900:7.2e5 --axis r
expect_grep 'cannot be estimated from the scatter' "$TMP/out"
expect_grep 'ki +79.6 N/A' "$TMP/out"          # 1.99e5 / 2500, by hand
expect_status 0 "$A" identify --pairs 18400:9.19e5:2000,15900:7.2e5:2000 --json
python3 - "$TMP/out" <<'PY' || fail "two runs with sd: propagated interval wrong"
import json, sys, math
d = json.load(open(sys.argv[1]))["kefit"]
assert d["interval_from"] == "propagated"
se = math.sqrt(2) * 2000 / 2500            # Var ki = (u1^2 + u2^2)/dkp^2
assert abs(d["se_ki_N_per_A"] - se) < 1e-9 * se
PY
ok
# one run or kp too close: cannot separate, says so and suggests kp values
expect_status 0 "$A" identify --pairs 15900:1.25e6
expect_grep 'CANNOT SEPARATE' "$TMP/out"
expect_grep 'would give ki to about' "$TMP/out"
expect_status 0 "$A" identify --pairs 15900:1.25e6,15950:1.255e6 --kp-range 9000:20000
expect_grep 'too close' "$TMP/out"
expect_grep 'kp = 9000, 14500 and 20000 A/m' "$TMP/out"   # see below
# the suggestion: three equally spaced kp inside the given range whose ki error, computed
# here from the runs' line (ki 100 N/A, ks 0.34 MN/m; no rig, so no design values) and
# the runs' ke uncertainty (0.5% assumed per run; or 1000 N/m given), is the reported one:
# with 0.5% per run the 0.5% target cannot be reached inside 9000..20000 A/m, so the
# suggestion spans the range (above); with 1000 N/m (0.08%) it is the smallest spread
# about the runs' mean kp that reaches it (1% less misses it)
expect_status 0 "$A" identify --pairs 15900:1.25e6:1000,15950:1.255e6:1000 --kp-range 9000:20000 --json
python3 - "$TMP/out" <<'PY' || fail "kp suggestion inside the range, at the target"
import json, sys, math
d = json.load(open(sys.argv[1]))["kefit"]
lo, mid, hi = d["suggest_kp_A_per_m"]
ki, ks, rel = 100.0, 0.34e6, 1000 / 1.2525e6
def err(kc, dd):
    u = [rel * ((kc + s * dd) * ki - ks) for s in (-1, 1)]
    return math.hypot(*u) / (2 * dd * ki)
assert 9000 <= lo < mid < hi <= 20000 and abs((hi - mid) - (mid - lo)) < 1e-6, (lo, mid, hi)
assert abs(mid - 15925) < 1e-6, mid          # the runs' mean kp: the range allows it
r = err(mid, hi - mid)
assert abs(d["suggest_rel_se_ki"] / r - 1) < 1e-9 and r <= 0.005, (d["suggest_rel_se_ki"], r)
assert err(mid, 0.99 * (hi - mid)) > 0.005
assert d["design"]["source"] == "none" and d["design"]["ki_N_per_A"] is None
PY
ok
# usage errors
expect_status 1 "$A" identify
expect_status 1 "$A" identify --pairs 15900
expect_status 1 "$A" identify --pairs 15900:abc
expect_status 1 "$A" identify --pairs -5:1e6
expect_status 1 "$A" identify --pairs 1:1 extra.yaml
expect_status 1 "$A" identify --method nope a b
expect_status 1 "$A" identify --axis q a b
expect_status 1 "$A" identify --revs 0 a b
expect_status 1 "$A" identify --settings 0:kp_r=1 a b
expect_status 1 "$A" identify --settings 1:kq=1 a b
expect_status 1 "$A" identify --kp-range 5:1 --pairs 1:1
# bad input: a missing rig is exit 2
expect_status 2 "$A" identify "$TMP/no-such-rig.yaml" "$TMP/no-such-run.csv"
finish
