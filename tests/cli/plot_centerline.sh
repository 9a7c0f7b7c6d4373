#!/usr/bin/env bash
# ambkit plot centerline on the shipped run-up: one mean position per vector set and
# station; the simulated controller has integral action, so the sensors are held on
# zero mean under the rotor's weight at every speed, and the mean position is each
# probe's DC offset, read from the log's metadata (sensor_offset_um: within 1 um,
# against 100 um orbits); errors.
set -u
. "$(dirname "$0")/lib.bash"
R=${AMBKIT_SRC:?}/samples/bath-rig.yaml
RUN=${AMBKIT_SRC:?}/samples/runup-kp15900.amb
expect_status 0 "$AMBKIT" plot centerline "$R" "$RUN" -o "$TMP/c.png" --csv "$TMP/c.csv" --json
n=$(jq '.vector_sets' "$TMP/out")
expect_grep '^station,speed\[rpm\],x\[um\],y\[um\]$' "$TMP/c.csv"
rows=$(($(wc -l < "$TMP/c.csv") - 1))
[ "$rows" -eq $((2 * n)) ] && ok || fail "$rows CSV rows, expected 2 x $n"
expect_status 0 "$AMBKIT" info "$RUN"
off=$(awk '$1 == "sensor_offset_um" { $1 = ""; gsub(/,/, ""); print }' "$TMP/out")
[ -n "$off" ] && ok || fail "no sensor_offset_um in the log's metadata"
if awk -F, -v off="$off" 'BEGIN { n = split(off, a, " "); for (i = 1; i < n; i += 2) o[a[i]] = a[i + 1] }
     NR > 1 { dx = $3 - o["x" $1]; dy = $4 - o["y" $1]
              if (!(dx > -1 && dx < 1 && dy > -1 && dy < 1)) bad = 1 } END { exit bad }' "$TMP/c.csv"
then ok; else fail "a mean position off the probe's offset ($off)"; fi
expect_status 1 "$AMBKIT" plot centerline "$R" "$RUN" --revs 0 -o "$TMP/e.png"
expect_status 1 "$AMBKIT" plot centerline "$R" -o "$TMP/e.png"
finish
