#!/usr/bin/env bash
# `ambkit info` runs the key's smoothing fit on a thread of its own beside the reader
# (acquisition/acq_keyworker.h, docs/performance.md); its output must be the same to the
# byte as with one thread (AMBKIT_THREADS=1: the fit in the reader's thread), table and
# JSON, on the shipped run-ups of the thesis and the heavy rig, a balancing log, and a
# step-key run-up with a spurious and a missed pulse injected (as tests/cli/key_faults.sh
# does) read from a pipe (the .amb logs by name: a pipe is read as CSV).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
expect_status 0 "$A" simulate "$S/bath-rig.yaml" --runup 250:650 --duration 6 --fs 2500 \
  --noise-um 0.5 --seed 5 -o "$TMP/clean.csv"
awk -F, 'BEGIN { OFS = "," } /^#/ || /^t/ { print; next }
  { n++
    if (n >= 5000 && s < 3) { if ($7 == 0) { z++; if (z > 10) { $7 = 5; s++ } } }
    if (n >= 9000 && m < 3) { if (m == 0 && $7 == 0) m = 1; else if (m >= 1 && $7 == 5) { $7 = 0; m = 2 }
                              else if (m == 2) m = 3 }
    print }' "$TMP/clean.csv" > "$TMP/faulty.csv"
for log in "$S/runup-kp15900.amb" "$S/heavy-runup-kp9000.amb" "$S/balance-ref-2400rpm.amb" \
           "$TMP/faulty.csv"; do
  for j in "" --json; do
    for t in 1 2; do
      case $log in *.csv) src=- ;; *) src=$log ;; esac
      # shellcheck disable=SC2086
      AMBKIT_THREADS=$t "$A" info "$src" $j < "$log" > "$TMP/t$t.out" 2> "$TMP/err" ||
        fail "info $(basename "$log") $j with AMBKIT_THREADS=$t failed: $(head -3 "$TMP/err")"
    done
    cmp -s "$TMP/t1.out" "$TMP/t2.out" || fail "info $(basename "$log") $j: the key fit's thread changed the output: $(diff "$TMP/t1.out" "$TMP/t2.out" | head -4)"
  done
done
grep -q '2 faults (1 spurious, 0 double, 1 missed, 0 jump)' "$TMP/t1.out" ||
  grep -q '"spurious"' "$TMP/t1.out" || fail "the faulty log's faults are not listed"
ok
finish
