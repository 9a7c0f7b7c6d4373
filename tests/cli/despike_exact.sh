#!/usr/bin/env bash
# The despiker's fast scan (acquisition/acq_despike_screen.c, acq_despike.c) against the
# plain algorithm it replaced, bit for bit, on logs of the three sample rigs as the rig
# records them: `ambkit simulate` with the step key, noise, sensor offsets and gain
# errors, gravity (the rig's) and isolated A/D glitches of 30 um; the thesis rig's run-up
# also as CSV (its numbers printed with fixed decimals: quantised samples). The
# comparison is tests/unit/test_acq_despike_exact.c's (its reference implementation),
# run on these logs through AMBKIT_DESPIKE_LOGS: every sample out, every glitch and
# every chunk count the same. Cost: a few seconds (2 s logs under AddressSanitizer).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
: "${AMBKIT_DESPIKE_EXACT:?the test program test_acq_despike_exact}"
dur=6; ldd "$A" 2>/dev/null | grep -q libasan && dur=2

sim() {   # sim RIG OUT SPEEDS...
  local rig=$1 out=$2; shift 2
  "$A" simulate "$S/$rig" "$@" --duration $dur --noise-um 1 --offset-rms-um 50 \
      --gain-error-rms 1% --glitch-um 30 --glitch-rate 4 --seed 5 --force -o "$TMP/$out" \
      >/dev/null 2>"$TMP/err" || fail "$rig: simulate: $(head -3 "$TMP/err")"
}
sim bath-rig.yaml bath.amb --runup 200:600
sim bath-rig.yaml bath.csv --runup 200:600
sim heavy-rig.yaml heavy.amb --runup 40:140
sim overhung-rig.yaml overhung.amb --speed 2400rpm

AMBKIT_DESPIKE_LOGS="$TMP/bath.amb $TMP/bath.csv $TMP/heavy.amb $TMP/overhung.amb" \
  "$AMBKIT_DESPIKE_EXACT" >"$TMP/out" 2>&1
rc=$?
sed -n 's/^.*\/\([a-z]*\.[a-z]*\): /  \1: /p' "$TMP/out"
if [ $rc -eq 0 ] && grep -q "overhung.amb: .* the same" "$TMP/out" &&
   ! grep -q SKIPPED "$TMP/out"; then ok; else
  fail "the fast scan differs from the plain algorithm"; tail -20 "$TMP/out" >&2; fi
n=$(sed -n 's/.* \([0-9]*\) glitches, the same/\1/p' "$TMP/out" | awk '{ s += $1 } END { print s + 0 }')
[ "$n" -ge 4 ] && ok || fail "only $n glitches found in the four logs (were the spikes put in?)"
finish
