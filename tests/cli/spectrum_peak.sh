#!/usr/bin/env bash
# ambkit spectrum's peak and DC columns. A sensor's offset is a DC line whose window main
# lobe spans +-K fs/nfft (K the window's cosine terms: rect 1, hann 2, flattop 5); the
# peak is searched outside it and DC is the mean of the frame's samples.
# 1. A generated log (tests/cli/siglog.awk, mode=flat: xA = 20 um DC + 50 um 1X at
#    15.9155 Hz + 8 um 2X): with every window and pad 1 and 4 the peak is the 1X (within
#    one frame bin, fs/nfft), and DC equals the mean of the frame's samples computed here
#    from the CSV with awk (an independent calculation).
# 2. The shipped balance reference at 2400 rpm (samples/README.md: probe offsets xA +18,
#    yA -27 um on a shaft held at the centre by the controller's integral action): the
#    peak of every channel and of the full spectrum of A is the 1X at 40 Hz, and DC reads
#    the offsets within 0.5 um (the controller's residual and the 1X's leftover over a
#    frame of 32.8 revolutions).
set -u
. "$(dirname "$0")/lib.bash"
R=$AMBKIT_SAMPLES/bath-rig.yaml
L=$TMP/run.csv
awk -v mode=flat -v fs=2000 -v dur=2 -f "$(dirname "$0")/siglog.awk" > "$L"
# the mean of xA (um) over the first frame (samples 0..1023) and the fourth (1536..2559)
m0=$(awk -F, '!/^#/ && NR > 2 { i++; if (i <= 1024) s += $2 } END { printf "%.9g", s / 1024 * 1000 }' "$L")
m3=$(awk -F, '!/^#/ && NR > 2 { i++; if (i > 1536 && i <= 2560) s += $2 } END { printf "%.9g", s / 1024 * 1000 }' "$L")
for w in rect hann hamming blackman-harris flattop; do
  for pad in 1 4; do
    expect_status 0 "$AMBKIT" spectrum "$R" "$L" --channels xA --window "$w" --nfft 1024 --pad "$pad" --json
    if jq -e --argjson m0 "$m0" --argjson m3 "$m3" '
          all(.frames[] | select(.t_s < 0.75); (.peak_Hz - 15.9155 | fabs) < 2000 / 1024)
          and (.frames[0].dc - $m0 | fabs) < 1e-6 and (.frames[3].dc - $m3 | fabs) < 1e-6' \
        "$TMP/out" >/dev/null
    then ok; else fail "spectrum --window $w --pad $pad: peak not the 1X or DC not the mean ($m0, $m3 um)"
      jq -c '.frames[0:4][] | {peak_Hz, peak_amp, dc}' "$TMP/out" >&2; fi
  done
done
expect_status 0 "$AMBKIT" spectrum "$R" "$L" --channels xA --nfft 1024 --pad 4
expect_grep '^ +time\[s\] +speed +speed +1X +1X +2X +2X +peak +peak +DC$' "$TMP/out"

B=$AMBKIT_SAMPLES/balance-ref-2400rpm.amb
for pad in 1 4; do
  for ch in xA:18 yA:-27 xB:9 yB:31; do
    expect_status 0 "$AMBKIT" spectrum "$R" "$B" --channels "${ch%:*}" --pad "$pad" --json
    if jq -e --argjson dc "${ch#*:}" '(.fs_Hz / .nfft) as $bin | all(.frames[]; (.peak_Hz - 40 | fabs) < $bin
          and (.dc - $dc | fabs) < 0.5)' "$TMP/out" >/dev/null
    then ok; else fail "balance-ref-2400rpm ${ch%:*} --pad $pad: peak not at 40 Hz or DC not ${ch#*:} um"
      jq -c '.frames[0:3][] | {peak_Hz, peak_amp, dc}' "$TMP/out" >&2; fi
  done
  expect_status 0 "$AMBKIT" spectrum "$R" "$B" --full A --pad "$pad" --json
  if jq -e '(.fs_Hz / .nfft) as $bin | all(.frames[]; (.peak_Hz - 40 | fabs) < $bin
        and (.dc_x - 18 | fabs) < 0.5 and (.dc_y + 27 | fabs) < 0.5)' "$TMP/out" >/dev/null
  then ok; else fail "balance-ref-2400rpm --full A --pad $pad: peak not +40 Hz or DC not (18, -27) um"
    jq -c '.frames[0:3][] | {peak_Hz, peak_amp, dc_x, dc_y}' "$TMP/out" >&2; fi
done
expect_status 0 "$AMBKIT" spectrum "$R" "$B" --full A --pad 4
expect_grep ' +peak +peak +DC x +DC y$' "$TMP/out"
expect_grep '^ +0\.4095 +251\.327 +2400\.0 .* +39\.978 +24\.[0-9]{4} +18\.[0-9]{4} +-26\.[0-9]{4}$' "$TMP/out"
finish
