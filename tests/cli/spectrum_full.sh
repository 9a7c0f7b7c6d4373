#!/usr/bin/env bash
# ambkit spectrum --full STATION: the two-sided spectrum of z = x + i y.
# Expected values are computed here from the signals' definitions, not by ambkit:
# x = Re{X e^{i theta}}, y = Re{Y e^{i theta}} is z = F e^{i theta} + B e^{-i theta} with
# |F| = |X + iY|/2 (forward, +1X) and |B| = |X - iY|/2 (backward, -1X).
# 1. The generated log of tests/cli/siglog.awk (mode=flat, ideal: no noise, exact key):
#    station B is a forward circle of 40 um (x = 40 cos(th + 120 deg), y = 40 cos(th +
#    30 deg) = 40 sin(th + 120 deg)): +1X 40, -1X 0. Station A: X = 50 um at 36.8699 deg,
#    Y = 30 um at -63 deg. Flat top window: its scalloping < 0.02 dB; 0.5 % allowed.
# 2. A simulated recording (samples/balance-ref-*.amb, noise and offsets as the rig
#    records; the AMB's anisotropic r/s bearings whirl elliptically, so the backward
#    line is measurable): forward and backward amplitudes against the 1X vectors of
#    'ambkit sync' of the same log, |X +- iY|/2, within 2 % of the forward amplitude
#    (sync averages 20 revolutions, the spectrum's frame 0.82 s: not the same samples).
set -u
. "$(dirname "$0")/lib.bash"
R=$AMBKIT_SAMPLES/bath-rig.yaml
L=$TMP/run.csv
awk -v mode=flat -v fs=2000 -f "$(dirname "$0")/siglog.awk" > "$L"

expect_status 0 "$AMBKIT" spectrum "$R" "$L" --full B --window flattop --nfft 1024 --orders 1 --json
if jq -e '.spectrum == "full" and .bins == 1024 and (.f0_Hz + 1000 | fabs) < 1e-9
          and all(.frames[] | select(.t_s < 0.75);
                  (.orders[0].forward_amp / 40 - 1 | fabs) < 5e-3
                  and .orders[0].backward_amp < 0.02
                  and (.peak_Hz - 15.9155 | fabs) < 1.96)' "$TMP/out" >/dev/null
then ok; else fail "spectrum --full B: not the forward circle of 40 um"; head -60 "$TMP/out" >&2; fi

# station A by one of its channels (xA): expected |X +- iY|/2 computed with awk
read -r fa ba < <(awk 'BEGIN { d = atan2(0, -1) / 180;
  xr = 50 * cos(36.8699 * d); xi = 50 * sin(36.8699 * d); yr = 30 * cos(-63 * d); yi = 30 * sin(-63 * d);
  printf "%.9g %.9g\n", sqrt((xr - yi)^2 + (xi + yr)^2) / 2, sqrt((xr + yi)^2 + (xi - yr)^2) / 2 }')
expect_status 0 "$AMBKIT" spectrum "$R" "$L" --full xA --window flattop --nfft 1024 --json
if jq -e --argjson fa "$fa" --argjson ba "$ba" '
          (.channel | test("^A \\(xA \\+ i yA\\)$"))
          and all(.frames[] | select(.t_s < 0.75);
                  (.orders[0].forward_amp / $fa - 1 | fabs) < 5e-3
                  and (.orders[0].backward_amp / $ba - 1 | fabs) < 5e-3)' "$TMP/out" >/dev/null
then ok; else fail "spectrum --full xA: expected forward $fa, backward $ba um"; head -60 "$TMP/out" >&2; fi

# the table and the CSV: signed frequencies, +1X and -1X columns
expect_status 0 "$AMBKIT" spectrum "$R" "$L" --full A --nfft 1024 --pad 4 --fmax 50 --csv "$TMP/full.csv"
expect_grep '^station +A \(xA \+ i yA\), amplitude in um zero-to-peak$' "$TMP/out"
expect_grep '^full +two-sided' "$TMP/out"
expect_grep ' \+1X +\+1X +-1X ' "$TMP/out"
expect_grep 'zero padding x4, 0\.488281 Hz per bin' "$TMP/out"
if awk -F, 'NR > 1 { if ($3 < lo) lo = $3; if ($3 > hi) hi = $3 } END { exit !(lo >= -50 && lo < -49.5 && hi <= 50 && hi > 49.5) }' "$TMP/full.csv"
then ok; else fail "full.csv: frequencies not from -50 to 50 Hz"; fi

# bad input: exit 2 (a station the rig lacks), usage errors 1, with a clear message
expect_status 2 "$AMBKIT" spectrum "$R" "$L" --full Q
expect_grep "no sensor station or station channel" "$TMP/err"
expect_status 1 "$AMBKIT" spectrum "$R" "$L" --full A --channels xA
expect_grep "expected one of them" "$TMP/err"
expect_status 1 "$AMBKIT" spectrum "$R" "$L" --full A --pad 3
expect_grep "expected 1, 2, 4, 8 or 16" "$TMP/err"

# 2. simulated recordings against sync's 1X vectors, on the three sample rigs: the
#    thesis rig's shipped balancing logs (anisotropic bearings: backward at least 5 % of
#    forward, asserted), and constant-speed simulations of the heavy and the overhung
#    rotor with noise (their bearings are alike in r and s: the backward line is small,
#    and must still match |X - iY|/2)
H=$AMBKIT_SAMPLES/heavy-rig.yaml
O=$AMBKIT_SAMPLES/overhung-rig.yaml
"$AMBKIT" simulate "$H" --speed 2000rpm --duration 2 --unbalance disk2:20g@30 --noise-um 0.5 -o "$TMP/heavy.amb" >/dev/null
"$AMBKIT" simulate "$O" --speed 3000rpm --duration 2 --unbalance disk:5g@30 --noise-um 0.5 -o "$TMP/overhung.amb" >/dev/null
while read -r rig log nfft need_bwd; do
  expect_status 0 "$AMBKIT" sync "$rig" "$log" --json
  cp "$TMP/out" "$TMP/sync.json"
  for st in A B; do
    expect_status 0 "$AMBKIT" spectrum "$rig" "$log" --full $st --window flattop --nfft "$nfft" --orders 1 --json
    if jq -e --slurpfile s "$TMP/sync.json" --arg st "$st" --argjson nb "$need_bwd" '
        def c(v): [v.amp * ((v.phase_lead_deg * 3.141592653589793 / 180) | cos),
                   v.amp * ((v.phase_lead_deg * 3.141592653589793 / 180) | sin)];
        ($s[0].vectors[0].vectors) as $v | c($v["x" + $st][0]) as $X | c($v["y" + $st][0]) as $Y
        | ((($X[0] - $Y[1]) * ($X[0] - $Y[1]) + ($X[1] + $Y[0]) * ($X[1] + $Y[0])) | sqrt / 2) as $F
        | ((($X[0] + $Y[1]) * ($X[0] + $Y[1]) + ($X[1] - $Y[0]) * ($X[1] - $Y[0])) | sqrt / 2) as $B
        | ($nb == 0 or $B > 0.05 * $F)
          and (.frames | length) > 0
          and all(.frames[]; (.orders[0].forward_amp - $F | fabs) < 0.02 * $F
                             and (.orders[0].backward_amp - $B | fabs) < 0.02 * $F)' "$TMP/out" >/dev/null
    then ok; else fail "spectrum --full $st of $log: not |X +- iY|/2 of sync"; head -40 "$TMP/out" >&2; fi
  done
done <<EOT
$R $AMBKIT_SAMPLES/balance-ref-2000rpm.amb 4096 1
$R $AMBKIT_SAMPLES/balance-ref-3500rpm.amb 4096 1
$H $TMP/heavy.amb 1024 0
$O $TMP/overhung.amb 4096 0
EOT

# the picture: one frame at a speed (its numbers as the command's), the cascade
expect_status 0 "$AMBKIT" plot fullspectrum "$R" "$AMBKIT_SAMPLES/balance-ref-2000rpm.amb" --channels A \
    --window flattop --nfft 4096 --pad 1 --orders 1 -o "$TMP/fs.png" --json
cp "$TMP/out" "$TMP/fs.json"
expect_status 0 "$AMBKIT" spectrum "$R" "$AMBKIT_SAMPLES/balance-ref-2000rpm.amb" --full A --window flattop --nfft 4096 --orders 1 --json
if jq -e --slurpfile p "$TMP/fs.json" '$p[0].kind == "fullspectrum" and
      any(.frames[]; (.t_s - $p[0].t_s | fabs) < 1e-9
          and (.orders[0].forward_amp - $p[0].orders[0].forward_um | fabs) < 1e-6
          and (.orders[0].backward_amp - $p[0].orders[0].backward_um | fabs) < 1e-6)' "$TMP/out" >/dev/null
then ok; else fail "plot fullspectrum's frame is not spectrum --full's"; cat "$TMP/fs.json" >&2; fi
[ -s "$TMP/fs.png" ] && ok || fail "no fullspectrum picture"
expect_status 0 "$AMBKIT" plot fullspectrum "$H" "$AMBKIT_SAMPLES/heavy-runup-kp11000.amb" --channels B --cascade -o "$TMP/fsc.png" --size 640x480
expect_grep 'frequency -[0-9.]+ to [0-9.]+ Hz' "$TMP/out"
expect_status 0 "$AMBKIT" plot fullspectrum "$R" "$AMBKIT_SAMPLES/runup-kp15900.amb" --channels xA --map -o "$TMP/fsm.png" --size 640x480
expect_status 2 "$AMBKIT" plot fullspectrum "$R" "$AMBKIT_SAMPLES/runup-kp15900.amb" --channels Q -o "$TMP/q.png"
expect_grep 'no sensor station' "$TMP/err"
expect_status 2 "$AMBKIT" plot fullspectrum "$R" "$AMBKIT_SAMPLES/runup-kp15900.amb" --channels A --speed 20000rpm -o "$TMP/q.png"
expect_grep 'the log holds other speeds' "$TMP/err"
expect_status 1 "$AMBKIT" plot waterfall "$R" "$AMBKIT_SAMPLES/runup-kp15900.amb" --channels xA --map -o "$TMP/q.png"
finish
