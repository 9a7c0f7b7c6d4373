#!/usr/bin/env bash
# tests/bench/bench_key.sh [MB]  - the key fit alone (run by hand, not by ctest): its CPU
# cost a mark on the edges of a generated log, and, with BASE_BUILD, how far its marks
# are from another build's on the same edges.
#
# Builds tests/bench/key_marks.c against the acquisition stage of this build tree
# (BUILD, default build/) and, if set, of BASE_BUILD (another build tree, e.g. of main:
# `git worktree add /tmp/base main && cmake -S /tmp/base -B /tmp/base/build && cmake
# --build /tmp/base/build --target amb_acq`). Generates MB (default 32) of CSV with
# tests/bench/gen_log.c (a 200 -> 600 rad/s run-up at 5 kHz with a sampled step key) as
# .amb, then prints the key fit's CPU us a mark (median of 5 passes over the edges) for
# each build, and with BASE_BUILD the largest and rms change of a mark time in samples
# (also on the shipped run-ups in samples/). Generated files go to tests/bench/work/.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
MB=${1:-32}
BUILD=${BUILD:-$root/build}
W=$here/work
mkdir -p "$W"
trap 'rm -rf "$W"' EXIT
libs=$(pkg-config --libs libisal zlib matio fftw3)
mk() {  # mk OUT BUILD_TREE SOURCE_ROOT
  cc -O2 -std=c11 -D_DEFAULT_SOURCE -I"$3/acquisition" -I"$3/acquisition/base" -o "$1" \
     "$here/key_marks.c" "$2/acquisition/libamb_acq.a" "$2/acquisition/base/libamb_base.a" \
     $libs -lm -lpthread
}
mk "$W/km" "$BUILD" "$root"
[ -n "${BASE_BUILD:-}" ] && mk "$W/km_base" "$BASE_BUILD" "$(cd "$BASE_BUILD/.." && pwd)"
cc -O2 -o "$W/gen_log" "$here/gen_log.c" -lm
"$W/gen_log" $((MB * 1000000)) > "$W/log.csv"
"$BUILD/src/ambkit" convert "$W/log.csv" -o "$W/log.amb" > /dev/null
echo "== key fit, $MB MB log (load: $(cut -d' ' -f1-3 /proc/loadavg))"
echo "   this build: $("$W/km" "$W/log.amb" time 5)"
[ -z "${BASE_BUILD:-}" ] && exit 0
echo "   BASE_BUILD: $("$W/km_base" "$W/log.amb" time 5)"
echo "== mark times, this build against BASE_BUILD (samples)"
for f in "$W/log.amb" "$root"/samples/runup-kp*.amb "$root"/samples/heavy-runup-*.amb; do
  "$W/km" "$f" > "$W/a.txt"; "$W/km_base" "$f" > "$W/b.txt"
  fs=$("$BUILD/src/ambkit" info "$f" --json | python3 -c 'import json, sys; print(json.load(sys.stdin)["fs_Hz"])')
  python3 - "$W/a.txt" "$W/b.txt" "$fs" "$(basename "$f")" <<'PY'
import math, sys
rd = lambda p: {l.split()[0]: float(l.split()[1]) for l in open(p) if l[0] != '#'}
a, b, fs = rd(sys.argv[1]), rd(sys.argv[2]), float(sys.argv[3])
d = [(a[k] - b[k]) * fs for k in a if k in b]
print("   %-28s %6d marks (%d and %d), max %.2e, rms %.2e" % (sys.argv[4], len(d), len(a), len(b),
      max(map(abs, d)), math.sqrt(sum(x * x for x in d) / len(d))))
PY
done
