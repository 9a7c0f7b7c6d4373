#!/usr/bin/env bash
# Balancing on the two other sample rigs (issue 18), end to end from simulated logs: a
# reference run and one trial run per plane at two constant speeds (`ambkit simulate`,
# step keyphasor, sensor noise), `ambkit balance`, then the printed hole masses added to
# a new simulated run: the 1X at every sensor must fall by at least 90 % at both speeds.
# The residual unbalance is the simulator's input (known), the check is on the effect.
# Heavy two-disk rotor: below and above its first critical speeds (85 rad/s at kp 11000),
# 600 and 1100 rpm; overhung rotor: 2500 and 4000 rpm around its first mode (310 rad/s).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"

# balance_rig NAME RIG "FS DURATION NOISE" "BEARINGS" "RESIDUAL" "PLANE=TRIAL ..." "RPM1 RPM2"
balance_rig() {
  local name=$1 rig=$2 fs dur noise; read -r fs dur noise <<<"$3"
  local brg=$4 resid=$5 trials=$6 speeds=$7 seed=1 rpm t p m
  local sp=${speeds// /rpm,}rpm
  sim() {   # sim OUT RPM EXTRA...
    local out=$1 r=$2; shift 2
    "$A" simulate "$rig" --speed "${r}rpm" --duration "$dur" --fs "$fs" $brg $resid "$@" \
       --noise-um "$noise" --seed $seed --force -o "$out" >/dev/null 2>"$TMP/err" ||
      fail "$name: simulate $out: $(head -3 "$TMP/err")"
    seed=$((seed + 1))
  }
  local refs="" args=()
  balance_logs "$TMP/$name" "$speeds" "$trials"
  "$A" balance "$rig" --ref "$refs" "${args[@]}" --speeds "$sp" --revs 20 --json \
     > "$TMP/$name-bal.json" 2>"$TMP/err" || { fail "$name: balance: $(head -3 "$TMP/err")"; return; }
  local corr
  corr=$(jq -r '.planes[] | select(.kept) | .name as $p | .split.masses[] |
               "--unbalance \($p):\(.mass_g)g@\(.angle_deg)"' "$TMP/$name-bal.json")
  [ -n "$corr" ] && ok || { fail "$name: no correction"; return; }
  for rpm in $speeds; do
    for run in before after; do
      local extra=""; [ $run = after ] && extra=$corr
      seed=99; sim "$TMP/$name-$run-$rpm.amb" "$rpm" $extra
      "$A" sync "$rig" "$TMP/$name-$run-$rpm.amb" --revs 20 --json > "$TMP/$name-$run-$rpm.json" \
        2>"$TMP/err" || fail "$name: sync $run $rpm: $(head -3 "$TMP/err")"
    done
    for ch in xA yA xB yB; do
      local b a red
      b=$(jq ".vectors[0].vectors.$ch[0].amp" "$TMP/$name-before-$rpm.json")
      a=$(jq ".vectors[0].vectors.$ch[0].amp" "$TMP/$name-after-$rpm.json")
      red=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.1f", 100 * (1 - a / b) }')
      echo "  $name $rpm rpm $ch: before $b um, after $a um, reduction $red %"
      if awk -v r="$red" 'BEGIN { exit !(r >= 90) }'; then ok; else
        fail "$name $rpm rpm $ch: 1X fell by $red %, expected at least 90 %"; fi
    done
  done
}

balance_rig heavy "$S/heavy-rig.yaml" "1000 4 2" \
  "--kp 11000 --ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6" \
  "--unbalance disk1:10g@30 --unbalance disk2:8g@200" "disk1=20g@0 disk2=20g@0" "600 1100"
balance_rig overhung "$S/overhung-rig.yaml" "5000 1 1.5" \
  "--ki-r 93 --ks-r 0.28e6 --ki-s 102 --ks-s 0.32e6" \
  "--unbalance disk:2g@45 --unbalance mid:3g@250" "mid=3g@0 disk=3g@0" "2500 4000"
finish
