#!/usr/bin/env bash
# Benchmark of the rotor model (by hand, not part of ctest):
#   tests/bench/bench_model.sh [BUILD_DIR] [--full]
# The thesis rig (14 elements) refined to about 1e2, 1e3, 1e4 and 1e5 elements:
#   - the first 10 free-free modes (above 600 DOF: ARPACK shift-invert on one bending
#     plane with LAPACK's banded Cholesky, ident/eig_plane.c),
#   - the 1X unbalance response at 500 speeds, 2..1000 rad/s, with the PID bearings and
#     the modal damping: the modal path (automatic for large models: 40 free-free modes
#     from ARPACK, then dense 40 x 40 solves) and, up to 1e3 elements (1e4 with --full,
#     a few minutes), the exact sparse KLU path (2 workers; AMBKIT_THREADS=N sets them);
#   - one 20 s run-up (200 -> 600 rad/s) of the 14-element rig at 5 kHz.
# Each measurement runs in its own process: wall time and peak resident memory
# (/usr/bin/time). The growth exponent is the least-squares slope of log(time) and
# log(memory) against log(elements) from 1e3 elements up (1 = linear).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
full=0
for a in "$@"; do [ "$a" = --full ] && full=1; done
[ "${build#--}" != "$build" ] && build=$root/build
[ -f "$build/CMakeCache.txt" ] || { echo "no $build/CMakeCache.txt: configure and build first (cmake -S . -B $build && cmake --build $build)" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# the benchmark program is a CMake target outside `all` (tests/CMakeLists.txt): its
# include paths and libraries come from the targets
cmake --build "$build" -j2 --target bench_model > /dev/null
cp "$build/tests/bench_model" "$tmp/bench_model"
export OPENBLAS_NUM_THREADS=1

run() {   # run TASK K [SOLVER]: prints "elements seconds peak_MB detail"
  /usr/bin/time -f "%M" -o "$tmp/mem" "$tmp/bench_model" "$@" > "$tmp/out"
  read -r el t detail < "$tmp/out"
  printf '%s %s %.1f %s\n' "$el" "$t" "$(awk '{ print $1 / 1024 }' "$tmp/mem")" "$detail"
}

printf '%-26s %9s %9s %11s %11s\n' "task" "elements" "DOF" "time [s]" "peak [MB]"
declare -A res
for task in "modes" "resp modal" "resp sparse"; do
  ks="7 71 714 7143"
  if [ "$task" = "resp sparse" ]; then ks="7 71"; [ $full = 1 ] && ks="7 71 714"; fi
  for k in $ks; do
    set -- $task
    out=$(run "$1" "$k" ${2:-})
    read -r el t mem detail <<< "$out"
    printf '%-26s %9d %9d %11.3f %11.1f   %s\n' "$task" "$el" $((4 * (el + 1))) "$t" "$mem" "$detail"
    res["$task"]+="$el $t $mem"$'\n'
  done
done
echo
for task in "modes" "resp modal" "resp sparse"; do
  printf '%s\n' "${res[$task]}" | awk -v name="$task" '
    NF == 3 && $1 >= 900 { n++; x = log($1); sx += x; sxx += x * x;
                           yt = log($2); st += yt; sxt += x * yt;
                           ym = log($3); sm += ym; sxm += x * ym }
    END { if (n < 2) { printf "%-26s growth exponent: too few points\n", name; exit }
          d = n * sxx - sx * sx
          printf "%-26s growth exponent: time %.2f, memory %.2f (%d sizes from 1e3 elements)\n",
                 name, (n * sxt - sx * st) / d, (n * sxm - sx * sm) / d, n }'
done
echo
out=$(run sim 1)
read -r el t mem detail <<< "$out"
printf 'run-up 20 s at 5 kHz, %d elements: %.3f s, peak %.1f MB (%s); target < 2 s\n' "$el" "$t" "$mem" "$detail"
