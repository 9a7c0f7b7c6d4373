#!/usr/bin/env bash
# The CSV reader parses on two threads where there are two processors (a worker takes
# the rows after a cut in the reader's buffer, acquisition/acq_csv_par.h); with
# AMBKIT_THREADS=1 it parses on one. Whatever it parses on, `info` (table and JSON) and
# `convert` to .amb must give the same bytes, and a bad row the same message and exit
# status 2, from a file and from a pipe: on a simulated run-up of 70000 rows (two
# blocks, several cuts) as the rig records it (noise, sampled step key), its CRLF copy,
# a copy with blanks before a number in the middle (the rest read on one thread), and
# copies with a bad number or a '#' line near the end (rows before it delivered first,
# and kept by convert --keep-partial).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
expect_status 0 "$A" simulate "$S/bath-rig.yaml" --runup 250:650 --duration 14 --fs 5000 \
  --noise-um 0.5 --seed 9 -o "$TMP/run.csv"
sed 's/$/\r/' "$TMP/run.csv" > "$TMP/crlf.csv"
awk -F, 'BEGIN { OFS = "," } !/^#/ && !/^t/ { n++ } n == 30000 { $2 = " " $2 } { print }' \
  "$TMP/run.csv" > "$TMP/blank.csv"
awk -F, 'BEGIN { OFS = "," } !/^#/ && !/^t/ { n++ } n == 61234 { $3 = "1.2.3" } { print }' \
  "$TMP/run.csv" > "$TMP/badnum.csv"
awk '!/^#/ && !/^t/ { n++ } n == 45678 && !done { print "# a note"; done = 1 } { print }' \
  "$TMP/run.csv" > "$TMP/comment.csv"
# run NAME ARGS...: the command on 1 and 2 threads from a file and from a pipe; the
# same output, messages and status on all four
run() {
  local name=$1; shift
  for t in 1 2; do
    AMBKIT_THREADS=$t "$A" "$@" > "$TMP/f$t.out" 2> "$TMP/f$t.err"; echo $? >> "$TMP/f$t.out"
  done
  cmp -s "$TMP/f1.out" "$TMP/f2.out" && cmp -s "$TMP/f1.err" "$TMP/f2.err" && ok ||
    fail "$name: two threads changed the output: $(diff "$TMP/f1.out" "$TMP/f2.out" | head -4) $(diff "$TMP/f1.err" "$TMP/f2.err" | head -2)"
}
for log in run crlf blank badnum comment; do
  f="$TMP/$log.csv"
  run "info $log" info "$f"
  run "info $log --json" info "$f" --json
  for t in 1 2; do
    AMBKIT_THREADS=$t "$A" info - < "$f" > "$TMP/p$t.out" 2> "$TMP/p$t.err"; echo $? >> "$TMP/p$t.out"
  done
  cmp -s "$TMP/p1.out" "$TMP/p2.out" && cmp -s "$TMP/p1.err" "$TMP/p2.err" && ok ||
    fail "info - < $log: two threads changed the output: $(diff "$TMP/p1.out" "$TMP/p2.out" | head -4)"
  if [ "$log" = run ] || [ "$log" = crlf ] || [ "$log" = blank ]; then
    for t in 1 2; do
      AMBKIT_THREADS=$t "$A" convert "$f" -o "$TMP/c$t.amb" -f > /dev/null 2>&1 ||
        fail "convert $log with AMBKIT_THREADS=$t failed"
    done
    cmp -s "$TMP/c1.amb" "$TMP/c2.amb" && ok || fail "convert $log: two threads changed the .amb"
  fi
done
# convert --keep-partial keeps the rows before the bad one: the same on 1 and 2 threads
for log in badnum comment; do
  for t in 1 2; do
    AMBKIT_THREADS=$t "$A" convert "$TMP/$log.csv" -o "$TMP/k$t.amb" -f --keep-partial \
      > /dev/null 2>&1; echo $? > "$TMP/k$t.rc"
  done
  cmp -s "$TMP/k1.rc" "$TMP/k2.rc" && cmp -s "$TMP/k1.amb" "$TMP/k2.amb" && ok ||
    fail "convert --keep-partial $log: two threads changed the .amb or the status"
  expect_grep '^2$' "$TMP/k2.rc"
done
# the errors themselves: line and column of the bad row, exit status 2
expect_status 2 "$A" info "$TMP/badnum.csv"
expect_grep 'badnum.csv:[0-9]+:[0-9]+' "$TMP/err"
line=$(grep -n '1\.2\.3' "$TMP/badnum.csv" | cut -d: -f1)
expect_grep ":$line:" "$TMP/err"
expect_status 2 "$A" info - < "$TMP/comment.csv"
line=$(grep -n '^# a note' "$TMP/comment.csv" | cut -d: -f1)
expect_grep ":$line:1" "$TMP/err"
finish
