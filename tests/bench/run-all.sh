#!/usr/bin/env bash
# tests/bench/run-all.sh [--full] - the speed benchmarks of issue 17 in one go (run by
# hand, not by ctest), medians of 3 runs each, then one table of figures, baselines
# measured in the same run, ratios and targets.
#
#   readers  tests/bench/bench_readers.sh (QUICK=1: hot cache, no pipe case): `ambkit
#            info` on a CSV log against numpy.loadtxt, on its .amb copy against `cat`
#   modes    the first 10 free-free modes of the thesis rig refined to 1e4 elements
#            (1e5 with --full), assembly included, against the same benchmark built
#            from BASE (today's code path before issue 17)
#   response the 1X unbalance response at 500 speeds on the exact sparse path, 994
#            elements (300 without --full): KLU on 2 workers and on one against UMFPACK
#            in the same build (the former path, kept behind
#            unbalance_resp_opts.sparse_umfpack) and against KLU built from BASE
# A few minutes on an idle 2-core machine without --full; --full takes the sizes of the
# issue (256 MB of CSV, 1e5 elements, 994 elements).
#
#   BUILD=build dir (default build)   BASE=git revision of the baseline (default dc8f542,
#   the main issue 17 was measured on; BASE= empty skips it)   PYTHON=python with numpy
#   SKIP_READERS=1 leaves the readers out (the model rows only)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${BUILD:-$root/build}
FULL=0
[ "${1:-}" = --full ] && FULL=1
BASE=${BASE-dc8f542}
W=$(mktemp -d)   # (bench_readers.sh clears tests/bench/work when it ends)
trap 'rm -rf "$W"' EXIT
export OPENBLAS_NUM_THREADS=1 CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
[ -x "$build/src/ambkit" ] || { echo "no $build/src/ambkit: build first" >&2; exit 1; }

if [ $FULL = 1 ]; then csv_mb=256 kmodes=7143 kresp=71; else csv_mb=64 kmodes=714 kresp=21; fi

# the model benchmark program of build dir $1, from source tree $2, to $3: the CMake
# target bench_model where the tree has one (its include paths and libraries from the
# targets); an older tree (BASE) by hand with the include directories of either layout
compile_model() {
  local b=$1 src=$2 out=$3 ss inc lib
  if grep -q 'bench_model' "$src/tests/CMakeLists.txt" 2>/dev/null; then
    cmake --build "$b" -j2 --target bench_model > /dev/null && cp "$b/tests/bench_model" "$out"
    return
  fi
  ss=$(pkg-config --cflags-only-I cholmod 2>/dev/null || echo -I/usr/include/suitesparse)
  inc=(-I "$src/ident" -I "$src/ident/internal" -I "$src/acquisition" -I "$src/acquisition/internal" -I "$src/tests/unit")
  lib=("$b/ident/libamb_ident.a" "$b/acquisition/libamb_acq.a")
  [ -d "$src/acquisition/base" ] && inc+=(-I "$src/acquisition/base") && lib+=("$b/acquisition/base/libamb_base.a")
  cc -O2 -std=c11 -D_DEFAULT_SOURCE "${inc[@]}" -I /usr/include/suitesparse $ss \
     "$src/tests/bench/bench_model.c" -o "$out" "${lib[@]}" \
     -lmatio -lz -lisal -lfftw3 -lklu -lumfpack -lcholmod -lsuitesparseconfig -larpack \
     -llapacke -llapack -lopenblas -lm -lpthread
}
# med3 PROG ARGS...: median of 3 runs of bench_model's own seconds, with that run's peak
# RSS (MB) and CPU seconds (user + sys of the whole process: on a loaded machine the
# steadier figure)
med3() {
  for i in 1 2 3; do
    /usr/bin/time -f "%M %U %S" -o "$W/mem" "$@" > "$W/out"
    echo "$(awk '{ print $2 }' "$W/out") $(awk '{ printf "%.0f %.2f", $1 / 1024, $2 + $3 }' "$W/mem")"
  done | sort -n | sed -n 2p
}

if [ "${SKIP_READERS:-0}" = 1 ]; then
  res=""
else
  echo "== readers (${csv_mb} MB of CSV)"
  QUICK=1 AMBKIT="$build/src/ambkit" bash "$here/bench_readers.sh" "$csv_mb" | tee "$W/readers.out"
  res=$(grep '^RESULT' "$W/readers.out" | cut -d' ' -f2-)
fi
get() { echo "$res" | tr ' ' '\n' | sed -n "s/^$1=//p"; }

echo "== model benchmarks (this build)"
compile_model "$build" "$root" "$W/bench_now"
have_base=0
if [ -n "$BASE" ] && git -C "$root" rev-parse -q --verify "$BASE^{commit}" >/dev/null; then
  echo "== baseline: the model libraries of $BASE (git archive, its own build)"
  mkdir -p "$W/base"
  git -C "$root" archive "$BASE" | tar -x -C "$W/base"
  cmake -S "$W/base" -B "$W/base/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache > /dev/null
  cmake --build "$W/base/build" -j2 --target amb_ident amb_acq > /dev/null
  if [ -d "$W/base/acquisition/base" ]; then cmake --build "$W/base/build" -j2 --target amb_base > /dev/null; fi
  compile_model "$W/base/build" "$W/base" "$W/bench_base" && have_base=1
fi

echo "   free-free modes, k = $kmodes"
modes_now=$(med3 "$W/bench_now" modes "$kmodes")
el_modes=$(awk '{ print $1 }' "$W/out")
modes_base="- - -"
[ $have_base = 1 ] && modes_base=$(med3 "$W/bench_base" modes "$kmodes")
echo "   unbalance response, k = $kresp"
resp_klu=$(med3 "$W/bench_now" resp "$kresp" sparse)
el_resp=$(awk '{ print $1 }' "$W/out")
xa_klu=$(sed 's/.*420 rad\/s \([^ ]*\) m.*/\1/' "$W/out")
resp_klu1=$(med3 "$W/bench_now" resp "$kresp" sparse1)
resp_umf=$(med3 "$W/bench_now" resp "$kresp" sparse-umfpack)
xa_umf=$(sed 's/.*420 rad\/s \([^ ]*\) m.*/\1/' "$W/out")
resp_base="- - -"
[ $have_base = 1 ] && resp_base=$(med3 "$W/bench_base" resp "$kresp" sparse)

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 > 0) printf "%.2f", a / b; else print "-" }'; }
ok() { if awk -v a="$1" -v op="$2" -v b="$3" 'BEGIN { exit !(op == ">=" ? a >= b : a <= b) }'; then echo PASS; else echo FAIL; fi; }
m() { echo "$1" | cut -d' ' -f"$2"; }

echo
echo "issue 17 speed benchmarks: medians of 3 runs; $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'); load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "work" "now" "baseline" "ratio" "target" ""
if [ -n "$res" ]; then
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "ambkit info, CSV ${csv_mb} MB (hot)" "$(get csv_mbps) MB/s" \
  "numpy $(get numpy_mbps) MB/s" "$(get csv_x_numpy)x" ">= 10x numpy" "$(ok "$(get csv_x_numpy)" ">=" 10)"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  the same, MB/s on one core" "$(get csv_mbps) MB/s" \
  "(net of start-up $(get csv_net_mbps))" "" ">= 800 MB/s" "$(ok "$(get csv_mbps)" ">=" 800)"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  the same, by CPU time (user + sys)" "$(get csv_cpu_mbps) MB/s" \
  "numpy $(get numpy_cpu_mbps) MB/s" "$(get csv_x_numpy_cpu)x" "" ""
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  .amb by CPU time" "$(get amb_cpu_s) s" \
  "cat $(get cat_amb_cpu_s) s" "" "(start-up $(get startup_cpu_s) s)" ""
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "ambkit info, .amb $(get amb_mb) MB (hot)" "$(get amb_mbps) MB/s" \
  "cat" "$(get amb_x_cat)x cat" "<= 3x cat" "$(ok "$(get amb_x_cat)" "<=" 3)"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  the same, net of ambkit's start-up" "" \
  "start-up $(get startup_s) s" "$(get amb_x_cat_net)x cat" "" ""
fi
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "free-free modes, $el_modes elements" \
  "$(m "$modes_now" 1) s, $(m "$modes_now" 2) MB" "$BASE: $(m "$modes_base" 1) s, $(m "$modes_base" 2) MB" \
  "$(ratio "$(m "$modes_now" 1)" "$(m "$modes_base" 1)")" "< 3 s (1e5 elements)" \
  "$( [ "$el_modes" -ge 99000 ] && ok "$(m "$modes_now" 1)" "<=" 3 || echo "(size)")"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  the same, CPU s" "$(m "$modes_now" 3) s" \
  "$(m "$modes_base" 3) s" "$(ratio "$(m "$modes_now" 3)" "$(m "$modes_base" 3)")" "" ""
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "unbalance response, 500 speeds, $el_resp el." \
  "KLU (2 workers) $(m "$resp_klu" 1) s" "UMFPACK $(m "$resp_umf" 1) s" \
  "$(ratio "$(m "$resp_klu" 1)" "$(m "$resp_umf" 1)")" "< 1 s (994 elements)" \
  "$( [ "$el_resp" -ge 990 ] && ok "$(m "$resp_klu" 1)" "<=" 1 || echo "(size)")"
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  the same, CPU s" "$(m "$resp_klu" 3) s" \
  "$(m "$resp_umf" 3) s" "$(ratio "$(m "$resp_klu" 3)" "$(m "$resp_umf" 3)")" "" ""
printf '%-44s %-22s %-24s %-9s %-26s %s\n' "  KLU, one worker (s; CPU s)" \
  "$(m "$resp_klu1" 1) s; $(m "$resp_klu1" 3) s" "$BASE: $(m "$resp_base" 1) s; $(m "$resp_base" 3) s" \
  "$(ratio "$(m "$resp_klu1" 3)" "$(m "$resp_base" 3)")" "(ratio by CPU)" ""
echo "  |xA| at 420 rad/s: KLU $xa_klu m, UMFPACK $xa_umf m (relative difference $(awk -v a="$xa_klu" -v b="$xa_umf" 'BEGIN { d = a - b; if (d < 0) d = -d; printf "%.1e", d / b }'))"
echo "  (identification under 1 s: tests/bench/bench_ident.sh; the 2 GB pipe case: bench_readers.sh without QUICK)"
