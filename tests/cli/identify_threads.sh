#!/usr/bin/env bash
# identify's results do not depend on its number of threads (docs/performance.md): the
# runs are read on worker threads and Method 1's passes solve them on workers, each run
# in a context of its own; with AMBKIT_THREADS=1, 2 and 3 every number of the JSON report
# but the wall and CPU times must be the same (the report prints 10 digits). On the
# shipped run-ups of the thesis rig, both methods (under the sanitizers: Method 1 and two
# runs, to stay within seconds).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"
S="$AMBKIT_SAMPLES"
runs=("$S/runup-kp12400.amb" "$S/runup-kp15900.amb" "$S/runup-kp18400.amb")
method=both
if ldd "$A" 2>/dev/null | grep -q libasan; then runs=("${runs[@]:0:2}"); method=match; fi
for t in 1 2 3; do
  AMBKIT_THREADS=$t "$A" identify "$S/bath-rig.yaml" "${runs[@]}" --method $method --json \
    > "$TMP/t$t.json" 2> "$TMP/err" || fail "identify with $t threads failed: $(head -3 "$TMP/err")"
done
ok
for t in 2 3; do
  python3 - "$TMP/t1.json" "$TMP/t$t.json" <<'PY' || fail "$t threads: the report differs from one thread's"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
def walk(x, y, p):
    if isinstance(x, dict):
        assert isinstance(y, dict) and set(x) == set(y), p
        for k in x:
            if not k.startswith(("time_", "cpu_")):
                walk(x[k], y[k], p + "/" + k)
    elif isinstance(x, list):
        assert isinstance(y, list) and len(x) == len(y), p
        for i, (u, v) in enumerate(zip(x, y)):
            walk(u, v, "%s[%d]" % (p, i))
    else:
        assert x == y, "%s: %r != %r" % (p, x, y)
walk(a, b, "")
assert a["match"]["r"]["ki_N_per_A"] > 0, "Method 1 gave no ki"
PY
  ok
done
# a run that cannot be read: the same error (file, what) as read one by one
printf 'not a log\n' > "$TMP/bad.csv"
for t in 1 2; do
  AMBKIT_THREADS=$t "$A" identify "$S/bath-rig.yaml" "${runs[0]}" "$TMP/bad.csv" "$TMP/bad2.csv" \
    > /dev/null 2> "$TMP/e$t"
  [ $? = 2 ] && ok || fail "$t threads: a bad log did not exit 2"
done
cmp -s "$TMP/e1" "$TMP/e2" && ok || fail "the error differs with 2 threads: $(cat "$TMP/e1") / $(cat "$TMP/e2")"
expect_grep 'bad.csv' "$TMP/e2"
finish
