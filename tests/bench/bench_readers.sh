#!/usr/bin/env bash
# tests/bench/bench_readers.sh [CSV_MB]  - the rig-log reader benchmark (run by hand, not
# by ctest). MB are 10^6 bytes.
#
# Generates a CSV log of CSV_MB MB (default 1024: about 17 million samples of 8 channels
# at 5 kHz, tests/bench/gen_log.c) and the same data as .amb (ambkit convert), then takes
# the median of 3 runs of each of (wall and CPU times by tests/bench/timeit.py, which
# spawns the command itself and times nothing else; the same for every row, so the
# ratios to cat are those of the commands):
#   cat FILE > /dev/null                the floor: the bytes moved and nothing else
#   ambkit info FILE                    one streaming pass: parse or decode, check, ranges,
#                                       keyphasor edges; the whole program, start-up too
#   ambkit --version                    the start-up alone
#   numpy: np.loadtxt (CSV, on a subset of 500000 rows, extrapolated: it is slow) and
#          np.fromfile + a block walk (.amb), each with per-channel min/max
# with the files in the page cache ("hot") and, for cat and ambkit, evicted from it
# before each run with posix_fadvise(DONTNEED) ("cold", read from disk). Prints MB/s,
# ambkit's time over cat's, ambkit's speed over numpy's, peak RSS, and the targets of
# issue 17 (CSV >= 800 MB/s and >= 10x numpy loadtxt on one core; .amb within 3x of cat;
# peak RSS < 64 MB), then one line "RESULT key=value ..." for tests/bench/run-all.sh.
# Last, 2 GB of CSV go through a pipe into `ambkit info -` to show the memory stays flat.
#   QUICK=1: hot cache only (no cold runs) and no pipe case (run-all.sh's sizes).
# Generated files live in tests/bench/work/ (gitignored) and are deleted at the end.
#
# It also prints where info's CPU time goes: the reader, the ranges, the key fit, the glitch scan
# (tests/bench/info_phases.c, linked against the acquisition stage of $AMBKIT's build).
#   AMBKIT=path/to/ambkit (default build/src/ambkit)   PYTHON=python with numpy
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
MB=${1:-1024}
AMBKIT=${AMBKIT:-$root/build/src/ambkit}
QUICK=${QUICK:-0}
PY=${PYTHON:-/usr/bin/python3}
W=$here/work
[ -x "$AMBKIT" ] || { echo "no ambkit at $AMBKIT (set AMBKIT=...)" >&2; exit 1; }
"$PY" -c 'import numpy' 2>/dev/null || { echo "$PY has no numpy (apt install python3-numpy)" >&2; exit 1; }
mkdir -p "$W"
trap 'rm -rf "$W"' EXIT
cc -O2 -o "$W/gen_log" "$here/gen_log.c" -lm
B=$(cd "$(dirname "$AMBKIT")/.." && pwd)   # the build tree of $AMBKIT: info_phases links its stage
cc -O2 -std=c11 -D_DEFAULT_SOURCE -I"$root/acquisition" -I"$root/acquisition/base" \
   -o "$W/info_phases" "$here/info_phases.c" "$B/acquisition/libamb_acq.a" \
   "$B/acquisition/base/libamb_base.a" $(pkg-config --libs libisal zlib matio fftw3) -lm

# Every timing goes through tests/bench/timeit.py: posix_spawn and wait4 timed with
# time.perf_counter, nothing else in the timed path (timing with `date` around
# /usr/bin/time added about 10 ms to every run: cat's 0.012 s by `perf stat` read 0.022 s).
# median3 [cold FILE] CMD...: "wall_s cpu_s maxrss_kb": the median wall and CPU times of
# 3 runs (FILE evicted from the page cache before each), the peak RSS of one more
timeit() { "$PY" "$here/timeit.py" "$@"; }
median3() {
  if [ "$1" = cold ]; then local f=$2; shift 2; timeit -n 3 --cold "$f" "$@"; else timeit -n 3 "$@"; fi
}
# numpy3 ARGS...: median MB/s of 3 runs of np_bench.py (prints "bytes seconds cpu_s"),
# by wall time; numpy3 cpu ARGS...: by CPU time
numpy3() {
  local f=2; if [ "$1" = cpu ]; then f=3; shift; fi
  for i in 1 2 3; do "$PY" "$here/np_bench.py" "$@"; done \
    | awk -v f=$f '{ print $1 / $f / 1e6 }' | sort -n | sed -n 2p
}
mbps() { awk -v b="$1" -v t="$2" 'BEGIN { printf "%.0f", b / t / 1e6 }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

echo "== generating ${MB} MB of CSV and the same data as .amb in $W"
"$W/gen_log" $((MB * 1000000)) > "$W/log.csv"
conv=$(timeit -n 1 --no-rss "$AMBKIT" convert "$W/log.csv" -o "$W/log.amb")
csvb=$(stat -c %s "$W/log.csv"); ambb=$(stat -c %s "$W/log.amb")
nsamp=$("$AMBKIT" info "$W/log.amb" | awk '/^samples/ { print $2 }')
echo "   CSV $((csvb / 1000000)) MB, .amb $((ambb / 1000000)) MB, $nsamp samples x 8 channels" \
     "(convert: $(echo "$conv" | cut -d' ' -f1) s, $(mbps "$csvb" "$(echo "$conv" | cut -d' ' -f1)") MB/s of CSV)"

echo "== measuring (medians of 3 runs; this machine's load: $(cut -d' ' -f1-3 /proc/loadavg))"
start=$(median3 "$AMBKIT" --version)
cat "$W/log.csv" "$W/log.amb" > /dev/null   # hot
cat_csv=$(median3 cat "$W/log.csv"); info_csv=$(median3 "$AMBKIT" info "$W/log.csv")
cat_amb=$(median3 cat "$W/log.amb"); info_amb=$(median3 "$AMBKIT" info "$W/log.amb")
if [ "$QUICK" = 1 ]; then   # no cold runs: the hot figures stand in
  ccat_csv=$cat_csv; cinfo_csv=$info_csv; ccat_amb=$cat_amb; cinfo_amb=$info_amb
else
  ccat_csv=$(median3 cold "$W/log.csv" cat "$W/log.csv"); cinfo_csv=$(median3 cold "$W/log.csv" "$AMBKIT" info "$W/log.csv")
  ccat_amb=$(median3 cold "$W/log.amb" cat "$W/log.amb"); cinfo_amb=$(median3 cold "$W/log.amb" "$AMBKIT" info "$W/log.amb")
fi
cat "$W/log.csv" "$W/log.amb" > /dev/null
np_csv=$(numpy3 csv "$W/log.csv" 500000)
np_csv_cpu=$(numpy3 cpu csv "$W/log.csv" 500000)
np_amb=$(numpy3 amb "$W/log.amb")

w() { echo "$1" | cut -d' ' -f1; }
c() { echo "$1" | cut -d' ' -f2; }
r() { echo "$1" | cut -d' ' -f3; }
sw=$(w "$start")
printf '\n%-34s %9s %8s %9s %8s %9s %9s\n' "" "wall s" "MB/s" "cpu s" "x cat" "x numpy" "peak RSS"
row() {  # label bytes result cat_result numpy_mbps
  local m; m=$(mbps "$2" "$(w "$3")")
  printf '%-34s %9.3f %8s %9.2f %8s %9s %6d MB\n' "$1" "$(w "$3")" "$m" "$(c "$3")" \
    "${4:+$(ratio "$(w "$3")" "$(w "$4")")}" "${5:+$(ratio "$m" "$5")}" $(( $(r "$3") / 1024 ))
}
row "cat log.csv (hot)"              "$csvb" "$cat_csv"
row "ambkit info log.csv (hot)"      "$csvb" "$info_csv" "$cat_csv" "$np_csv"
row "cat log.csv (cold)"             "$csvb" "$ccat_csv"
row "ambkit info log.csv (cold)"     "$csvb" "$cinfo_csv" "$ccat_csv" "$np_csv"
printf '%-34s %9s %8.0f %9s %8s %9s\n' "numpy loadtxt (500000 rows)" "" "$np_csv" "" "" ""
row "cat log.amb (hot)"              "$ambb" "$cat_amb"
row "ambkit info log.amb (hot)"      "$ambb" "$info_amb" "$cat_amb" "$np_amb"
row "cat log.amb (cold)"             "$ambb" "$ccat_amb"
row "ambkit info log.amb (cold)"     "$ambb" "$cinfo_amb" "$ccat_amb" "$np_amb"
printf '%-34s %9s %8.0f %9s %8s %9s\n' "numpy fromfile + blocks (.amb)" "" "$np_amb" "" "" ""
printf '%-34s %9.3f %8s %9.2f %8s %9s %6d MB\n' "ambkit --version (start-up)" "$sw" "" "$(c "$start")" "" "" $(( $(r "$start") / 1024 ))

# where info's time goes (CPU s, medians of 3, no start-up): reader, + ranges, + key fit;
# and the reader + the glitch scan
phases() { for i in 1 2 3; do "$W/info_phases" "$1"; done | sort -n -k3 | sed -n 2p; }
ph_csv=$(phases "$W/log.csv"); ph_amb=$(phases "$W/log.amb")
phrow() {
  echo "$2" | awk -v l="$1" '{ printf "%-34s read %.3f s, ranges %.3f s, key fit %.3f s (%d revolutions, %.1f us each), glitch scan %.3f s\n",
    l, $1, $2 - $1, $3 - $2, $4, ($3 - $2) / ($4 > 0 ? $4 : 1) * 1e6, $5 - $1 }'
}
echo
echo "where the CPU goes (no start-up; tests/bench/info_phases.c):"
phrow "  ambkit info log.csv" "$ph_csv"
phrow "  ambkit info log.amb" "$ph_amb"

# net of start-up: what the reader itself does per byte
net() { awk -v a="$(w "$1")" -v s="$sw" 'BEGIN { printf "%.3f", a - s }'; }
csv_mbps=$(mbps "$csvb" "$(w "$info_csv")")
csv_np=$(ratio "$csv_mbps" "$np_csv")
amb_x=$(ratio "$(w "$info_amb")" "$(w "$cat_amb")")
amb_xc=$(ratio "$(w "$cinfo_amb")" "$(w "$ccat_amb")")
amb_xn=$(ratio "$(net "$info_amb")" "$(w "$cat_amb")")
rss=$(( ($(r "$info_csv") > $(r "$info_amb") ? $(r "$info_csv") : $(r "$info_amb")) / 1024 ))
verdict() { if awk -v a="$1" -v op="$2" -v b="$3" 'BEGIN { exit !(op == ">=" ? a >= b : a <= b) }'; then echo PASS; else echo FAIL; fi; }
echo
echo "targets:"
csv_net=$(mbps "$csvb" "$(net "$info_csv")")
echo "  CSV >= 800 MB/s (hot, one core):   $(verdict "$csv_mbps" ">=" 800)  $csv_mbps MB/s ($csv_net MB/s net of start-up)"
echo "  CSV >= 10x numpy loadtxt:          $(verdict "$csv_np" ">=" 10)  ${csv_np}x"
echo "  .amb within 3x of cat (hot):       $(verdict "$amb_x" "<=" 3)  ${amb_x}x (${amb_xn}x net of ambkit's $sw s start-up)"
[ "$QUICK" = 1 ] || echo "  .amb within 3x of cat (cold):      $(verdict "$amb_xc" "<=" 3)  ${amb_xc}x"
echo "  peak RSS < 64 MB:                  $(verdict "$rss" "<=" 63)  $rss MB (of which $(( $(r "$start") / 1024 )) MB are ambkit's start-up: its libraries)"
echo "RESULT csv_mbps=$csv_mbps csv_net_mbps=$csv_net numpy_mbps=$np_csv csv_x_numpy=$csv_np" \
     "amb_mbps=$(mbps "$ambb" "$(w "$info_amb")") amb_x_cat=$amb_x amb_x_cat_net=$amb_xn" \
     "startup_s=$sw csv_mb=$((csvb / 1000000)) amb_mb=$((ambb / 1000000))" \
     "csv_cpu_mbps=$(mbps "$csvb" "$(c "$info_csv")") numpy_cpu_mbps=$np_csv_cpu" \
     "csv_x_numpy_cpu=$(ratio "$(mbps "$csvb" "$(c "$info_csv")")" "$np_csv_cpu")" \
     "amb_cpu_s=$(c "$info_amb") cat_amb_cpu_s=$(c "$cat_amb") startup_cpu_s=$(c "$start")" \
     "csv_read_cpu_s=$(echo "$ph_csv" | cut -d' ' -f1) amb_read_cpu_s=$(echo "$ph_amb" | cut -d' ' -f1)" \
     "key_fit_cpu_s=$(echo "$ph_amb" | awk '{ printf "%.3f", $3 - $2 }')"
[ "$QUICK" = 1 ] && exit 0

echo
echo "== 2 GB of CSV through a pipe (no time column, so no file size is known)"
head -n 9 "$W/log.csv" | grep '^#' > "$W/head"
sed -n '/^t\[s\]/p' "$W/log.csv" | cut -d, -f2- >> "$W/head"
grep -v '^#' "$W/log.csv" | sed -n '2,100001p' | cut -d, -f2- > "$W/chunk"
chunkb=$(stat -c %s "$W/chunk"); n=$(( 2000000000 / chunkb + 1 ))
chunks=()
for ((i = 0; i < n; i++)); do chunks+=("$W/chunk"); done
printf '%s\0' "$W/head" "${chunks[@]}" > "$W/chunks"
# one run, timed by timeit.py (the shell that makes the pipe is in it: a few ms of 2 GB);
# ambkit's own peak RSS by /usr/bin/time inside the pipe
pipe=$(timeit -n 1 --no-rss bash -c 'xargs -0 cat < "$1" | /usr/bin/time -f %M -o "$2" "$3" info - > "$4"' \
       pipe "$W/chunks" "$W/ptime" "$AMBKIT" "$W/pipe.out")
prss=$(( $(tail -1 "$W/ptime") / 1024 ))
pbytes=$(( n * chunkb ))
echo "   $((pbytes / 1000000)) MB, $(awk '/^samples/ { print $2 }' "$W/pipe.out") samples in" \
     "$(w "$pipe") s ($(mbps "$pbytes" "$(w "$pipe")") MB/s), peak RSS $prss MB:" \
     "$(verdict "$prss" "<=" 63)"
