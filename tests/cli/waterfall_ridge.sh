#!/usr/bin/env bash
# The waterfall's 1X ridge along speed. On an ideal generated run-up (tests/cli/siglog.awk
# mode=flat, no noise: the claim is about the window, not the recording) xA's 1X is 50 um
# at every speed while 1X sweeps 15.9 to 46 Hz. Plain Hann bins (--pad 1) read it up to
# 1.42 dB low (the window's scalloping loss half a bin off, docs/plots.md), one dip per
# bin 1X crosses: that is the ripple. With the default zero padding (x4) the ridge is the
# peak of the interpolated spectrum: within 0.15 dB of 50 um everywhere (0.09 dB is the
# padded scalloping bound; the rest is the frame's speed sweep).
set -u
. "$(dirname "$0")/lib.bash"
R=$AMBKIT_SAMPLES/bath-rig.yaml
L=$TMP/run.csv
awk -v mode=flat -v fs=2000 -v dur=20 -f "$(dirname "$0")/siglog.awk" > "$L"
A=$(dirname "$0")/waterfall_ridge.awk

expect_status 0 "$AMBKIT" plot waterfall "$R" "$L" --channels xA --linear --pad 1 -o "$TMP/p1.png" --csv "$TMP/p1.csv"
expect_grep 'zero padding x1\), 3\.90625 Hz per bin' "$TMP/out"
read -r lo hi dips cross < <(awk -v w=8 -v ref=50 -v df=3.90625 -f "$A" "$TMP/p1.csv")
echo "pad 1: ridge $lo to $hi dB re 50 um, $dips dips below -1 dB, $cross bins crossed"
if awk -v lo="$lo" -v hi="$hi" -v d="$dips" -v c="$cross" 'BEGIN { exit !(lo < -1.3 && lo > -1.45 && hi < 0.05 && (d - c) ^ 2 <= 1.01) }'
then ok; else fail "pad 1: expected the Hann scalloping ripple (-1.42 dB, one dip per bin)"; fi

expect_status 0 "$AMBKIT" plot waterfall "$R" "$L" --channels xA --linear -o "$TMP/p4.png" --csv "$TMP/p4.csv"
expect_grep 'zero padding x4\), 0\.976562 Hz per bin' "$TMP/out"
read -r lo hi dips cross < <(awk -v w=8 -v ref=50 -v df=3.90625 -f "$A" "$TMP/p4.csv")
echo "pad 4: ridge $lo to $hi dB re 50 um"
if awk -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(lo > -0.15 && hi < 0.15) }'
then ok; else fail "pad 4: ridge ripple $lo to $hi dB, expected within 0.15 dB"; fi
expect_status 1 "$AMBKIT" plot waterfall "$R" "$L" --channels xA --pad 3
expect_grep "expected 1, 2, 4, 8 or 16" "$TMP/err"
finish
