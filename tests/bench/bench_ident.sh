#!/usr/bin/env bash
# bench_ident.sh - the whole identification of three 25 s run-ups (run by hand; not part
# of ctest).
#
#   tests/bench/bench_ident.sh [REPEATS]       (default 5)
#   BASE=main tests/bench/bench_ident.sh 3     (and the same against a baseline)
#
# Needs a built tree (BUILD, default build-ident or build). Writes three run-ups of the
# thesis rig with `ambkit simulate` once (25 s at 5 kHz, 200 -> 600 rad/s, kp 12400,
# 15900, 18400 A/m, ki/ks different on r and s, 0.1 um noise; .amb logs in
# tests/bench/work), then runs `ambkit identify RIG RUN1 RUN2 RUN3 --json` REPEATS times
# for each of --method match, fit and both, and prints the medians of the wall time,
# the CPU time (user + sys) and the split the command reports: reading + synchronous
# extraction vs model solves, wall and (where the binary reports it) CPU.
#
# BASE: a git revision (e.g. main) whose ambkit is built once in tests/bench/work/base-REV
# (git archive, its own build tree; kept for the next run), or the path of an ambkit
# binary. Its runs are interleaved with this build's (now, base, now, base, ...) so that
# both see the same load, and the table gets each median's ratio now / base; the JSON
# numbers of both are compared (every one but the times must agree to the printed
# digits). The target: `--method both` under 1 s wall on an idle 2-core machine.
# AMBKIT_THREADS is passed through (e.g. 1 for the one-worker figures).
set -euo pipefail
cd "$(dirname "$0")/../.."
N=${1:-5}
BUILD=${BUILD:-$( [ -d build-ident ] && echo build-ident || echo build )}
A=$BUILD/src/ambkit
R=samples/bath-rig.yaml
W=tests/bench/work
mkdir -p "$W"
B=
if [ -n "${BASE:-}" ]; then
  if [ -x "$BASE" ] && [ -f "$BASE" ]; then
    B=$BASE
  else
    rev=$(git rev-parse --short "$BASE^{commit}")
    bd=$W/base-$rev
    if [ ! -x "$bd/build/src/ambkit" ]; then
      echo "== baseline: ambkit of $BASE ($rev) built in $bd"
      rm -rf "$bd" && mkdir -p "$bd"
      git archive "$rev" | tar -x -C "$bd"
      export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
      { cmake -S "$bd" -B "$bd/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache &&
        cmake --build "$bd/build" -j2 --target ambkit; } > "$bd/build.log" 2>&1 ||
        { tail -20 "$bd/build.log"; echo "baseline build failed ($bd/build.log)"; exit 1; }
    fi
    B=$bd/build/src/ambkit
  fi
fi
for kp in 12400 15900 18400; do
  f=$W/ident-kp$kp.amb
  if [ ! -f "$f" ]; then
    echo "== simulate $f"
    "$A" simulate "$R" --runup 200:600 --duration 25 --fs 5000 --kp "$kp" --ki-r 95 --ki-s 99 \
      --ks-r 2.9e5 --ks-s 3.2e5 --unbalance disk1:0.3g@0 --unbalance disk2:0.2g@70 \
      --unbalance disk3:0.25g@140 --noise-um 0.1 --seed "$kp" -o "$f" --force >/dev/null
  fi
done
RUNS="$W/ident-kp12400.amb $W/ident-kp15900.amb $W/ident-kp18400.amb"
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
# one run of binary $1 (tag $2) with --method $3: a line "wall cpu read model cpu_read cpu_model"
one() {
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e %U %S" -o "$W/time" "$1" identify "$R" $RUNS --method "$3" --json > "$W/out-$2-$3.json"
  read -r wall usr sys < "$W/time"
  python3 - "$W/out-$2-$3.json" "$wall" "$usr" "$sys" >> "$W/t-$2-$3" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
g = lambda k: d[k] if d.get(k) is not None else float("nan")
wall, usr, sys_ = map(float, sys.argv[2:5])
print(wall, usr + sys_, g("time_read_s"), g("time_model_s"), g("cpu_read_s"), g("cpu_model_s"))
PY
}
col() { awk -v c="$2" '{print $c}' "$1" | median; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for m in match fit both; do
  rm -f "$W/t-now-$m" "$W/t-base-$m"
  for i in $(seq "$N"); do
    one "$A" now "$m"
    [ -n "$B" ] && one "$B" base "$m"
  done
  for tag in now ${B:+base}; do
    f=$W/t-$tag-$m
    printf '%-5s %-4s wall %6.3f s  cpu %6.3f s | reading+sync %6.3f s (cpu %6.3f)  model %6.3f s (cpu %6.3f)\n' \
      "$m" "$tag" "$(col "$f" 1)" "$(col "$f" 2)" "$(col "$f" 3)" "$(col "$f" 5)" "$(col "$f" 4)" "$(col "$f" 6)"
  done
  if [ -n "$B" ]; then
    r() { awk -v a="$(col "$W/t-now-$m" "$1")" -v b="$(col "$W/t-base-$m" "$1")" 'BEGIN { printf "%.2f", a / b }'; }
    printf '%-5s now/base: wall %s  cpu %s | reading+sync wall %s  model wall %s\n' "$m" "$(r 1)" "$(r 2)" "$(r 3)" "$(r 4)"
    python3 - "$W/out-base-$m.json" "$W/out-now-$m.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
n = [0, 0]
def walk(x, y, p):
    if isinstance(x, dict):
        for k in x:
            if not k.startswith(("time_", "cpu_")) and k != "file":
                walk(x[k], y.get(k) if isinstance(y, dict) else None, p + "/" + k)
    elif isinstance(x, list):
        for i, u in enumerate(x):
            walk(u, y[i] if isinstance(y, list) and i < len(y) else None, "%s[%d]" % (p, i))
    else:
        n[0] += 1
        if x != y:
            n[1] += 1
            if n[1] <= 5:
                print("      differs:", p, x, y)
walk(a, b, "")
print("      results: %d of %d JSON values differ from the baseline's" % (n[1], n[0]))
PY
  fi
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$W/out-now-both.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for ax, (ki, ks) in {"r": (95.0, 2.9e5), "s": (99.0, 3.2e5)}.items():
    for m in ("match", "fit"):
        v = d[m][ax]
        print(f"{m:5s} {ax}: ki {v['ki_N_per_A']:.4f} N/A ({100*(v['ki_N_per_A']/ki-1):+.3f}%), "
              f"ks {v['ks_N_per_m']:.5g} N/m ({100*(v['ks_N_per_m']/ks-1):+.2f}%)")
PY
