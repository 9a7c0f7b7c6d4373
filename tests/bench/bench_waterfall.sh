#!/usr/bin/env bash
# bench_waterfall.sh - the waterfall of a long log in bounded memory (run by hand; not
# part of ctest).
#
#   tests/bench/bench_waterfall.sh [SECONDS]      (default 3600: one hour)
#
# Needs a built tree (BUILD, default build-plots or build) and GNU time (/usr/bin/time).
# 1. builds tests/bench/bench_waterfall.c against the tree's libraries;
# 2. writes tests/bench/work/wf-SECONDS.amb once (8 channels at 5 kHz, 576 MB an hour)
#    and a 60 s log for comparison;
# 3. runs `ambkit plot waterfall` on both (colour map and cascade; the default --pad 4
#    and --pad 1) REPS times (default 3) and prints the medians of the wall and CPU time
#    and the peak resident memory of each, and the CPU time's ratio to --pad 1: the
#    memory must not grow with the length of the log (the spectra are folded into the
#    picture as they come).
#
#   REPS=5 tests/bench/bench_waterfall.sh 3600
#
# MASSIF=1: then also the colour map of the 60 s log under valgrind's massif: the heap's
# peak and the allocations holding it (docs/plots.md, 'Where the memory goes').
#
#   REPS=1 MASSIF=1 tests/bench/bench_waterfall.sh 60
set -euo pipefail
cd "$(dirname "$0")/../.."
SECS=${1:-3600}
LOGS=$(printf "60\n%s\n" "$SECS" | sort -un)   # the 60 s log for comparison, and SECS (once if 60)
BUILD=${BUILD:-$( [ -d build-plots ] && echo build-plots || echo build )}
W=tests/bench/work
mkdir -p "$W"
[ -x /usr/bin/time ] || { echo "bench_waterfall: needs GNU time (apt-get install time)" >&2; exit 1; }

echo "== build bench_waterfall against $BUILD"
cc -O2 -std=c11 -D_DEFAULT_SOURCE -D_XOPEN_SOURCE=700 -Iacquisition -Iacquisition/internal -Iacquisition/base \
   tests/bench/bench_waterfall.c "$BUILD/acquisition/libamb_acq.a" "$BUILD/acquisition/base/libamb_base.a" \
   $(pkg-config --libs fftw3 matio libisal) -lm -o "$W/bench_waterfall"
for s in $LOGS; do
  if [ ! -f "$W/wf-$s.amb" ]; then
    echo "== generate $W/wf-$s.amb ($s s)"
    "$W/bench_waterfall" "$W/wf-$s.amb" "$s"
  fi
done
ls -l "$W/wf-60.amb" "$W/wf-$SECS.amb"
RIG=samples/bath-rig.yaml
AMBKIT=${AMBKIT:-$BUILD/src/ambkit}   # AMBKIT=copy: a binary a rebuild cannot replace mid-run
REPS=${REPS:-3}
# median of the numbers on stdin
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# The machine may be shared: each case runs REPS times, interleaved with the others, and
# the medians are printed; CPU time (user + system) is less disturbed by other load than
# wall time. Each case runs with the picture's default zero padding (--pad 4) and with
# --pad 1 in the same run, so their ratio is measured under the same load.
echo "== $REPS runs of each case (BUILD=$BUILD)"
for rep in $(seq "$REPS"); do
  for s in $LOGS; do
    for style in map cascade; do
      for pad in 4 1; do
        extra=""
        [ "$style" = cascade ] && extra="--cascade"
        /usr/bin/time -f "%e %U %S %M" -o "$W/time.txt" "$AMBKIT" plot waterfall "$RIG" "$W/wf-$s.amb" \
            --channel xA $extra --pad "$pad" -o "$W/wf-$s-$style-pad$pad.png" --force --json > "$W/wf.json"
        read -r e u sy m < "$W/time.txt"
        n=$(sed -n 's/.*"spectra": *\([0-9]*\).*/\1/p' "$W/wf.json")
        echo "$s $style $pad $e $(echo "$u + $sy" | bc) $m $n" >> "$W/runs.$$"
      done
    done
  done
done
printf "\n%-8s %-8s %4s %10s %10s %12s %9s %12s\n" "log [s]" "style" "pad" "wall [s]" "cpu [s]" "peak RSS" "spectra" "cpu / pad 1"
for s in $LOGS; do
  for style in map cascade; do
    c1=$(awk -v s="$s" -v st="$style" '$1 == s && $2 == st && $3 == 1 { print $5 }' "$W/runs.$$" | median)
    for pad in 4 1; do
      sel() { awk -v s="$s" -v st="$style" -v p="$pad" -v k="$1" '$1 == s && $2 == st && $3 == p { print $k }' "$W/runs.$$"; }
      e=$(sel 4 | median); c=$(sel 5 | median); m=$(sel 6 | median); n=$(sel 7 | median)
      printf "%-8s %-8s %4s %10.2f %10.2f %9.1f MB %9s %12.2f\n" "$s" "$style" "$pad" "$e" "$c" \
          "$(echo "$m / 1024" | bc -l)" "$n" "$(echo "$c / $c1" | bc -l)"
    done
  done
done
rm -f "$W/runs.$$"
echo
echo "medians of $REPS runs; pictures: $W/wf-$SECS-map-pad4.png, $W/wf-$SECS-cascade-pad4.png"
if [ "${MASSIF:-0}" = 1 ]; then
  command -v valgrind > /dev/null || { echo "bench_waterfall: MASSIF=1 needs valgrind" >&2; exit 1; }
  echo
  echo "== heap of the colour map (60 s log) under massif"
  valgrind --tool=massif --massif-out-file="$W/massif.out" "$AMBKIT" plot waterfall "$RIG" "$W/wf-60.amb" \
      --channel xA -o "$W/wf-massif.png" --force > /dev/null 2> "$W/massif.err"
  # the peak snapshot's first-level entries: bytes, share, function (file:line)
  ms_print "$W/massif.out" | awk '
    /Detailed snapshots:/ { if (match($0, /[0-9]+ \(peak\)/)) peak = substr($0, RSTART, RLENGTH - 7) + 0 }
    peak != "" && $1 == peak && $3 ~ /^[0-9,]+$/ { gsub(",", "", $3); printf "peak heap %.2f MB\n", $3 / 1e6; on = 1; next }
    on && /^-----/ { exit }
    on && /^->/ { sub(/^->/, "  "); print }'
fi
