#!/usr/bin/env bash
# Bad rig logs: each gives exit 2 and "file:line:column:" (or "file: block N:") with
# what is wrong, never a crash; the positions are counted by hand from the text below.
# Damaged .amb files give every intact block before the damage. A 200 MB CSV streams
# through a pipe in bounded memory (the 2 GB check is in tests/bench/bench_readers.sh).
set -u
. "$(dirname "$0")/lib.bash"

H='# fs_hz: 10'
# bad NAME 'TEXT' 'EXPECTED STDERR (extended regex)'
bad() {
  printf '%b' "$2" > "$TMP/$1"
  expect_status 2 "$AMBKIT" info "$TMP/$1"
  expect_grep "^ambkit: $TMP/$1$3" "$TMP/err"
  expect_status 2 "$AMBKIT" convert "$TMP/$1" -o "$TMP/$1.amb"
  [ -e "$TMP/$1.amb" ] && fail "$1: convert wrote output" || ok
}
bad empty.csv      ''                                        ': empty file; expected'
bad header.csv     "$H\nt[s],x[V]\n"                          ':3: no data rows after the header \(line 2\)'
bad few.csv        "$H\nt[s],x[V],y[V]\n0,1,2\n0.1,1\n"       ':4:6: 2 fields; expected 3'
bad many.csv       "$H\nt[s],x[V]\n0,1\n0.1,1,2\n"            ':4:6: 3 fields; expected 2'
bad text.csv       "$H\nt[s],x[V]\n0,1\n0.1,one\n"            ":4:5: 'one' in column 2 \('x'\) is not a number"
bad nan.csv        "$H\nt[s],x[V]\n0,1\n0.1,NaN\n"            ':4:5: NaN or Inf in column 2'
bad inf.csv        "$H\nt[s],x[V]\n0,1\n0.1,-Inf\n"           ':4:5: NaN or Inf in column 2'
bad back.csv       "$H\nt[s],x[V]\n0,1\n0.1,1\n0.05,1\n"      ':5:1: time 0\.05 s is before the previous sample'
bad repeat.csv     "$H\nt[s],x[V]\n0,1\n0.1,1\n0.1,1\n"       ':5:1: time 0\.1 s repeats'
bad norate.csv     "x[V],y[V]\n0,1\n1,2\n"                    ':1: sample rate missing: no .# fs_hz: \.\.\.. metadata line and no time column'
bad unit.csv       "$H\nt[s],x[furlong]\n0,1\n"               ":2:8: unknown unit '\[furlong\]' of column 'x'; expected s, ms, us, m, mm, um"
# a ';' file takes its decimal separator from its first row; a row that changes it is
# an error (a ';' file with a decimal comma throughout is read: tests/cli/lablogs.sh)
bad comma.csv      "$H\nt[s];x[V]\n0;1.5\n0.1;1,5\n"           ':4:6: decimal comma in column 2; expected .\.. as decimal point'
bad point.csv      "$H\nt[s];x[V]\n0;1,5\n0,1;1.5\n"           ':4:6: decimal point in column 2; expected .,. as decimal separator'
bad kind.csv       "$H\nt[s],x (rad/m)\n0,1\n"                ":2:9: unknown unit .\(rad/m\). of column 'x'"
# the errors after good rows come after the good rows: info says how far it got
printf "$H\nt[s],x[V]\n0,1\n0.1,2\n0.2,x\n" > "$TMP/late.csv"
expect_status 2 "$AMBKIT" info "$TMP/late.csv"
expect_grep '^samples +2$' "$TMP/out"
expect_grep 'INCOMPLETE' "$TMP/out"

# a .mat without channel variables (a hand-made MAT 5 file holding only note = 'hi')
{ printf 'MATLAB 5.0 MAT-file, written by hand for the ambkit tests%*s' 59 ''
  printf '\0\0\0\0\0\0\0\0\0\001IM\016\0\0\0\060\0\0\0'
  printf '\006\0\0\0\010\0\0\0\004\0\0\0\0\0\0\0\005\0\0\0\010\0\0\0\001\0\0\0\002\0\0\0'
  printf '\001\0\004\0note\004\0\004\0h\0i\0'; } > "$TMP/note.mat"
expect_status 2 "$AMBKIT" info "$TMP/note.mat"
expect_grep 'note.mat: no channel variables; expected a dSPACE recording' "$TMP/err"
printf 'not a mat file\n' > "$TMP/text.mat"
expect_status 2 "$AMBKIT" info "$TMP/text.mat"
expect_grep 'text.mat: not a MATLAB .mat file' "$TMP/err"

# .amb with 140000 samples of 2 stored channels (t is rebuilt, not stored): the writer
# makes blocks of 8192 frames, so 17 full ones and one of 736, each 32 + 8 n + 4 bytes,
# then a 36-byte end marker
awk 'BEGIN { print "# fs_hz: 2000"; print "t[s],x[V],y[V]"; for (i = 0; i < 140000; i++) printf "%.4f,%d,%d\n", i / 2000, i % 7, i % 11 }' > "$TMP/g.csv"
expect_status 0 "$AMBKIT" convert "$TMP/g.csv" -o "$TMP/g.amb"
size=$(stat -c %s "$TMP/g.amb")
bf=$((32 + 8192 * 8 + 4)); bl=$((32 + 736 * 8 + 4))
hl=$((size - 17 * bf - bl - 36))
[ "$hl" -gt 48 ] && [ "$hl" -lt 200 ] && ok || fail "header length $hl"
# a byte changed in block 2: blocks 0 and 1 (16384 samples) read, then the damage named
cp "$TMP/g.amb" "$TMP/flip.amb"
printf '\377' | dd of="$TMP/flip.amb" bs=1 seek=$((hl + 2 * bf + 1000)) conv=notrunc status=none
expect_status 2 "$AMBKIT" info "$TMP/flip.amb"
expect_grep 'flip.amb: block 2: block damaged \(CRC mismatch\); the 2 blocks before it \(16384 samples\) were read' "$TMP/err"
expect_grep '^samples +16384$' "$TMP/out"
# cut inside block 1: block 0 read
head -c $((hl + bf + 5000)) "$TMP/g.amb" > "$TMP/cut.amb"
expect_status 2 "$AMBKIT" info "$TMP/cut.amb"
expect_grep 'cut.amb: block 1: block cut short .*truncated; the 1 block before it \(8192 samples\) were read' "$TMP/err"
# cut after the last block: every sample is there, the end marker is not
head -c $((size - 36)) "$TMP/g.amb" > "$TMP/noend.amb"
expect_status 2 "$AMBKIT" info "$TMP/noend.amb"
expect_grep 'noend.amb: block 18: file ends without the end marker: truncated .*\(140000 samples\) were read' "$TMP/err"
expect_grep '^samples +140000$' "$TMP/out"
# --keep-partial saves what is intact
expect_status 2 "$AMBKIT" convert --keep-partial "$TMP/flip.amb" -o "$TMP/saved.csv"
expect_grep 'kept the 16384 samples' "$TMP/err"
[ "$(wc -l < "$TMP/saved.csv")" -eq 16386 ] && ok || fail "saved.csv: $(wc -l < "$TMP/saved.csv") lines"
# (test_acq_amb flips every bit and cuts at every length of a multi-block file)
head -c 20 "$TMP/g.amb" > "$TMP/short.amb"
expect_status 2 "$AMBKIT" info "$TMP/short.amb"
expect_grep 'short.amb: header of [0-9]+ bytes but the file has 20: truncated' "$TMP/err"
printf 'hello' > "$TMP/hello.amb"
expect_status 2 "$AMBKIT" info "$TMP/hello.amb"
expect_grep 'hello.amb: file too short for an .amb header' "$TMP/err"

# 200 MB of CSV through a pipe: streams (no size known), peak RSS well under 64 MB.
# Under AddressSanitizer the RSS has a fixed ~180 MB of allocator and shadow overhead
# (the same for 20 MB and 100 MB streams), so there: 50 MB and a bound of 256 MB.
row='0.0123,-0.0040,0.0101,0.0033,240.0,0.0,1.5,2.5'
mb=200; limit=65536
if ldd "$AMBKIT" 2>/dev/null | grep -q libasan; then mb=50; limit=262144; fi
nrows=$((mb * 1000000 / (${#row} + 1)))
{ echo '# fs_hz: 5000'; echo 'xA[mm],yA[mm],xB[mm],yB[mm],speed[rad/s],key[V],a[V],b[V]'
  yes "$row" | head -n "$nrows"; } \
  | ASAN_OPTIONS="${ASAN_OPTIONS:-}:quarantine_size_mb=8" /usr/bin/time -f '%M' -o "$TMP/rss" \
    "$AMBKIT" info - > "$TMP/big" 2> "$TMP/bigerr"
rc=$?
[ $rc -eq 0 ] && ok || { fail "info - on $mb MB exited $rc"; head -3 "$TMP/bigerr" >&2; }
expect_grep "^samples +$nrows\$" "$TMP/big"
rss=$(tail -1 "$TMP/rss")
[ "$rss" -lt "$limit" ] && ok || fail "peak RSS $rss KB on a $mb MB stream; expected < $limit KB"
echo "$mb MB CSV via a pipe: peak RSS $rss KB"
finish
