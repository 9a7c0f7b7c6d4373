#!/usr/bin/env bash
# ambkit simulate: the log it writes (docs/logs.md's CSV layout and metadata keys), read
# back by `ambkit info` and `ambkit sync`; the 1X phase convention end to end (a mass
# at 90 deg leads by 90 deg); run-ups; overwrite protection; bad input.
set -u
. "$(dirname "$0")/lib.bash"
RIG="$AMBKIT_SAMPLES/bath-rig.yaml"
near() { awk -v x="$1" -v y="$2" -v r="$3" 'BEGIN { d = x - y; if (d < 0) d = -d; exit !(d <= r) }'; }

# a short constant-speed CSV with per-axis ki, ks and kp
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 2400rpm --duration 0.2 --unbalance disk2:7g@90 \
  --kp-r 12400 --kp-s 13500 --ki-r 92 --ki-s 101 --ks-r 0.29e6 --ks-s '0.33 MN/m' -o "$TMP/c.csv"
expect_grep 'SIMULATED' "$TMP/out"
for kv in 'fs_hz: 5000' 'kp_r: 12400' 'kp_s: 13500' 'kd_r: 13.3' 'kd_s: 13.3' 'kint_r: 1020' \
          'kint_s: 1020' 'fb: 1500' 'ki_r: 92' 'ki_s: 101' 'ks_r: 290000' 'ks_s: 330000' \
          'unbalance: disk2:7g@90:35mm' 'source: SIMULATED'; do
  expect_grep "^# $kv" "$TMP/c.csv"
done
expect_grep '^t\[s\],xA\[mm\],yA\[mm\],xB\[mm\],yB\[mm\],speed\[rad/s\],key\[V\]$' "$TMP/c.csv"
[ "$(grep -vc '^#' "$TMP/c.csv")" = 1001 ] && ok || fail "expected a header and 1000 rows"
expect_status 0 "$AMBKIT" info "$TMP/c.csv"
expect_grep 'edges +[0-9]+' "$TMP/out"

# docs/signals.md's convention through the signal chain: 7 g at 0 deg and at 90 deg on disk 2,
# 1X by `ambkit sync`: the same amplitude, every phase lead 90 deg larger.
for a in 0 90; do
  expect_status 0 "$AMBKIT" simulate "$RIG" --speed 2400rpm --duration 1 --unbalance "disk2:7g@$a" -o "$TMP/p$a.amb"
  expect_status 0 "$AMBKIT" sync "$RIG" "$TMP/p$a.amb" --revs 20 --json
  cp "$TMP/out" "$TMP/p$a.json"
done
for ch in xA yA xB yB; do
  p0=$(jq ".vectors[0].vectors.$ch[0].phase_lead_deg" "$TMP/p0.json")
  p9=$(jq ".vectors[0].vectors.$ch[0].phase_lead_deg" "$TMP/p90.json")
  d=$(awk -v a="$p9" -v b="$p0" 'BEGIN { d = a - b; while (d > 180) d -= 360; while (d <= -180) d += 360; print d }')
  near "$d" 90 0.05 && ok || fail "$ch: 90 deg mass shifts the phase by $d deg"
  a0=$(jq ".vectors[0].vectors.$ch[0].amp" "$TMP/p0.json")
  a9=$(jq ".vectors[0].vectors.$ch[0].amp" "$TMP/p90.json")
  near "$a9" "$a0" 0.001 && ok || fail "$ch: amplitudes $a0, $a9 um"
done

# a run-up as .amb, with noise: the speed channel and the revolutions of 200 -> 600 rad/s
# in 4 s (theta = 1600 rad: 254 revolutions)
expect_status 0 "$AMBKIT" simulate "$RIG" --runup 200:600 --duration 4 --unbalance disk1:7g@0 \
  --unbalance disk3:5g@120 --noise-um 1.5 --seed 3 --json -o "$TMP/r.amb"
[ "$(jq .samples "$TMP/out")" = 20000 ] && ok || fail "run-up samples"
[ "$(jq .simulated "$TMP/out")" = true ] && ok || fail "summary does not say simulated"
expect_status 0 "$AMBKIT" info "$TMP/r.amb"
expect_grep 'edges +25[45] ' "$TMP/out"
expect_grep 'speed +channel .speed.: 200 to 599\.9' "$TMP/out"
# the nonlinear force law runs too
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.2 --unbalance disk1:7g@0 --nonlinear -o "$TMP/n.csv"
expect_grep 'nonlinear' "$TMP/n.csv"

# an existing log is kept unless --force
expect_status 2 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.1 -o "$TMP/c.csv"
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.1 -o "$TMP/c.csv" --force
# an unstable controller is refused (ke = kp ki - ks < 0 for kp = 3000 A/m)
expect_status 2 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.1 --kp 3000 -o "$TMP/u.csv"
[ ! -e "$TMP/u.csv" ] && ok || fail "an unstable run left a log"

# a 5 kHz digital controller destabilises the sample rig's flexural mode 4 (the thesis PID
# has 2e4 A/m of derivative gain at high frequency): refused; `modes --delay` agrees
expect_status 2 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.1 --digital -o "$TMP/d.csv"
expect_grep 'unstable' "$TMP/err"
expect_status 0 "$AMBKIT" modes "$RIG" --delay 3e-4 --count 5
expect_grep '^ +4 +24[0-9][0-9]\.[0-9]+ .*UNSTABLE' "$TMP/out"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 --digital --nonlinear -o "$TMP/x.csv"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 -o "$TMP/x.csv" --unbalance nowhere:7g@0
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 -o "$TMP/x.csv" --unbalance disk1:7@0
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300
expect_status 1 "$AMBKIT" simulate "$RIG" -o "$TMP/x.csv"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 --runup 200:600 -o "$TMP/x.csv"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed -3 -o "$TMP/x.csv"
expect_status 2 "$AMBKIT" simulate "$TMP/none.yaml" --speed 300 -o "$TMP/x.csv"

# the key models: the default step key is 0 or 5 V only, high for the notch's share of the
# samples (--key-width 36: 10 %); the ideal key has flank samples in between
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.5 --key-width 36 \
  --key-jitter 20us -o "$TMP/ks.csv"
expect_grep '^# key_model: step .*notch 36 deg, edge jitter 20 us rms' "$TMP/ks.csv"
awk -F, '!/^#/ && !/^t/ { n++; if ($7 != 0 && $7 != 5) bad++; if ($7 == 5) hi++ }
  END { exit !(bad == 0 && hi / n > 0.09 && hi / n < 0.11) }' "$TMP/ks.csv" \
  && ok || fail "step key: expected only 0/5 V samples, 10 % high"
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 300 --duration 0.5 --key ideal -o "$TMP/ki.csv"
awk -F, '!/^#/ && !/^t/ { if ($7 > 0.01 && $7 < 4.99) mid++ } END { exit !(mid > 10) }' \
  "$TMP/ki.csv" && ok || fail "ideal key: expected flank samples"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 --key ramp -o "$TMP/x.csv"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 --key-width 180 -o "$TMP/x.csv"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 300 --key ideal --key-jitter 1us -o "$TMP/x.csv"
finish
