#!/usr/bin/env bash
# ambkit simulate as the rig records: gravity (the sag of a rotor without integral
# action, zero mean with it), sensor offsets (1X ignores them: sync and balance give
# the same vectors and corrections), A/D glitches in the log, bad input.
set -u
. "$(dirname "$0")/lib.bash"
RIG="$AMBKIT_SAMPLES/bath-rig.yaml"
HRIG="$AMBKIT_SAMPLES/heavy-rig.yaml"
near() { awk -v x="$1" -v y="$2" -v r="$3" 'BEGIN { d = x - y; if (d < 0) d = -d; exit !(d <= r) }'; }

# Gravity, heavy rotor horizontally (--gravity: the file says vertical): the log's mean
# y is the static sag the summary reports, -549.2 um at A and -618.0 um at B (the
# independent static solve of tests/unit/test_sim_gravity.c gives the same to 1e-16 m);
# no unbalance, no noise (the ideal case on purpose: the sag alone).
expect_status 0 "$AMBKIT" simulate "$HRIG" --speed 100 --duration 0.2 --gravity -90deg \
  --json -o "$TMP/h.csv"
cp "$TMP/out" "$TMP/h.json"
sy=$(jq '.stations[0].static_y_m' "$TMP/h.json")
near "$sy" -5.492e-4 2e-7 && ok || fail "heavy rotor sag at A $sy m, expected -549.2 um"
my=$(awk -F, '!/^#/ && NR > 1 && $1 != "t[s]" { s += $3; n++ } END { printf "%.9g", s / n * 1e-3 }' "$TMP/h.csv")
near "$my" "$sy" 1e-9 && ok || fail "heavy rotor: mean logged yA $my m, static $sy m"
expect_status 0 "$AMBKIT" simulate "$HRIG" --speed 100 --duration 0.2 --gravity -90deg -o "$TMP/h2.amb"
expect_grep 'touch down' "$TMP/out"
# the file's own setting: vertical, no sag
expect_status 0 "$AMBKIT" simulate "$HRIG" --speed 100 --duration 0.2 --json -o "$TMP/hv.amb"
near "$(jq '.weight_N' "$TMP/out")" 0 0 && ok || fail "heavy rig file: expected gravity off"

# The thesis rig (integral action), gravity on by default: the sensors read zero mean,
# the currents hold the weight (99 N, about 0.35 A on each axis).
expect_status 0 "$AMBKIT" simulate "$RIG" --speed 2400rpm --duration 0.2 --json -o "$TMP/b.amb"
w=$(jq '.weight_N' "$TMP/out")
near "$w" 98.99 0.01 && ok || fail "thesis rig weight $w N"
near "$(jq '.stations[0].static_y_m' "$TMP/out")" 0 1e-12 && ok || fail "integral action: sensor not zero"
near "$(jq '.bearings[0].static_current_A.r' "$TMP/out")" 0.3508 0.001 && ok || fail "static current"

# Offsets: the same run (same seed: the same noise) with 200-300 um offsets; the 1X
# vectors of `sync` agree to 1e-10 m (measured 6e-13 m, the float32 rounding of the
# offset in the .amb log), far below the 1.5 um noise's 0.06 um on a 20-revolution vector.
B=(--speed 2400rpm --duration 1 --kp-r 12400 --kp-s 13500 --unbalance disk1:4g@60 \
   --unbalance disk2:3g@200 --noise-um 1.5 --seed 14)
T=(--unbalance disk1:7g@0)
for v in 0 1; do
  off=(); [ "$v" = 1 ] && off=(--offset-um 200,-300,150,250)
  expect_status 0 "$AMBKIT" simulate "$RIG" "${B[@]}" "${off[@]}" -o "$TMP/r$v.amb"
  expect_status 0 "$AMBKIT" simulate "$RIG" "${B[@]}" "${T[@]}" "${off[@]}" -o "$TMP/t$v.amb"
  expect_status 0 "$AMBKIT" sync "$RIG" "$TMP/r$v.amb" --revs 20 --json
  cp "$TMP/out" "$TMP/s$v.json"
  expect_status 0 "$AMBKIT" balance "$RIG" --ref "$TMP/r$v.amb" --trial "disk1=7g@0:$TMP/t$v.amb" \
    --speeds 2400rpm --json
  cp "$TMP/out" "$TMP/bal$v.json"
done
expect_status 0 "$AMBKIT" info "$TMP/r1.amb"
expect_grep 'sensor_offset_um +xA 200, yA -300, xB 150, yB 250' "$TMP/out"
for ch in xA yA xB yB; do
  for p in re_si im_si; do
    a=$(jq ".vectors[0].vectors.$ch[0].$p" "$TMP/s0.json")
    b=$(jq ".vectors[0].vectors.$ch[0].$p" "$TMP/s1.json")
    near "$a" "$b" 1e-10 && ok || fail "$ch $p: $a without offsets, $b with them"
  done
done
m0=$(jq '[.. | objects | select(has("mass_g")) | .mass_g]' "$TMP/bal0.json")
m1=$(jq '[.. | objects | select(has("mass_g")) | .mass_g]' "$TMP/bal1.json")
[ "$m0" != "[]" ] && ok || fail "balance --json has no mass_g"
d=$(jq -n --argjson a "$m0" --argjson b "$m1" '[range(0; $a | length) | ($a[.] - $b[.]) | fabs] | max')
near "$d" 0 1e-4 && ok || fail "balance corrections differ by $d g with offsets"

# Glitches: 1 mm spikes at 50 per s on each channel in 0.2 s at 5 kHz: every logged
# value that differs from the same run without them differs by exactly 1 mm (CSV, 9
# digits), on every channel, about 10 a channel (Poisson: 2 to 25).
G=(--speed 2400rpm --duration 0.2 --unbalance disk1:4g@60 --seed 3)
expect_status 0 "$AMBKIT" simulate "$RIG" "${G[@]}" -o "$TMP/g0.csv"
expect_status 0 "$AMBKIT" simulate "$RIG" "${G[@]}" --glitch-um 1000 --glitch-rate 50 -o "$TMP/g1.csv"
paste -d, <(grep -v '^#' "$TMP/g0.csv" | tail -n +2) <(grep -v '^#' "$TMP/g1.csv" | tail -n +2) |
  awk -F, '{ for (c = 2; c <= 5; c++) { d = $(c + 7) - $c; if (d < 0) d = -d;
             if (d > 1e-6) { n[c]++; if (d < 0.999999 || d > 1.000001) bad++ } } }
           END { for (c = 2; c <= 5; c++) if (n[c] < 2 || n[c] > 25) bad++; exit bad > 0 }' &&
  ok || fail "glitches: not 1 mm spikes on every channel"

# Bad input: a bad option is a usage error (status 1), a rig file or offsets that do
# not fit the rig bad input (status 2), each saying what was expected
expect_status 2 "$AMBKIT" simulate "$RIG" --speed 200 --offset-um 1,2,3 -o "$TMP/x.amb"
expect_grep 'offset.*expected one per channel' "$TMP/err"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 200 --gravity sideways -o "$TMP/x.amb"
expect_grep "gravity 'sideways'.*expected an angle" "$TMP/err"
expect_status 1 "$AMBKIT" simulate "$RIG" --speed 200 --gain-error-rms 0.7 -o "$TMP/x.amb"
sed 's/^gravity: none/gravity: sideways/' "$HRIG" > "$TMP/bad.yaml"
expect_status 2 "$AMBKIT" simulate "$TMP/bad.yaml" --speed 100 -o "$TMP/x.amb"
expect_grep 'bad.yaml:[0-9]+:[0-9]+' "$TMP/err"
[ ! -e "$TMP/x.amb" ] && ok || fail "a log was written on bad input"
finish
