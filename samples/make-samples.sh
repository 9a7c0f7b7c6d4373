#!/usr/bin/env bash
# Remakes the SIMULATED sample logs of this folder with `ambkit simulate` (every
# parameter is listed in samples/README.md; change them here and there together).
#   samples/make-samples.sh [path/to/ambkit]      default: build/src/ambkit
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
A=${1:-$here/../build/src/ambkit}
[ -x "$A" ] || { echo "no ambkit at $A: build first (cmake --build build)" >&2; exit 1; }
RIG=$here/bath-rig.yaml

# The rotor's "true" bearing parameters, per control axis, the same for both bearings
# (different from the design values 97.95 N/A and 0.306 MN/m of the rig file, and
# different between r and s, as an identification should find them):
TRUE="--ki-r 92 --ki-s 101 --ks-r 0.29e6 --ks-s 0.33e6"
# The rotor's residual unbalance (what balancing should find and cancel), 35 mm radius:
RESID="--unbalance disk1:4g@60 --unbalance disk2:3g@200 --unbalance disk3:5g@300"
NOISE="--noise-um 1.5"
# The keyphasor as the rig records it: the 0/5 V step of a probe over a 90 deg notch as
# the A/D samples it (docs/signals.md), with 10 us rms of edge jitter.
KEY="--key step --key-width 90 --key-jitter 10us"
# The recording as the rig makes it: the rotor's weight (the rig file's default,
# horizontal, gravity along -y: with integral action the sensors read zero mean, the
# currents carry it) and the DC offsets of the four displacement channels (xA yA xB yB,
# um: probes not zeroed on the magnetic centre; the same probes in every log).
OFFSETS="--offset-um 18,-27,9,31"
NOISE="$NOISE $KEY $OFFSETS"

# Three run-ups 200 -> 600 rad/s in 20 s at 5 kHz, kp the same on both axes.
seed=11
for kp in 12400 15900 18400; do
  "$A" simulate "$RIG" --runup 200:600 --duration 20 --fs 5000 --kp "$kp" $TRUE $RESID \
       $NOISE --seed $seed --force -o "$here/runup-kp$kp.amb"
  seed=$((seed + 1))
done

# Balancing: a reference run and one trial run per balancing disk (7 g in hole 0 of
# that disk: disk1 0 deg, disk2 15 deg, disk3 30 deg, the rig file's hole-0 angles), each
# at constant 2000, 2400 and 3500 rpm, one log of 1 s per run and speed, with Chapter 5's
# final controller (kp 12400 A/m on r, 13500 A/m on s).
BAL="--kp-r 12400 --kp-s 13500"
for rpm in 2000 2400 3500; do
  "$A" simulate "$RIG" --speed ${rpm}rpm --duration 1 --fs 5000 $BAL $TRUE $RESID $NOISE \
       --seed $seed --force -o "$here/balance-ref-${rpm}rpm.amb"
  seed=$((seed + 1))
  for t in "1 disk1 0" "2 disk2 15" "3 disk3 30"; do
    set -- $t
    "$A" simulate "$RIG" --speed ${rpm}rpm --duration 1 --fs 5000 $BAL $TRUE $RESID \
         --unbalance "$2:7g@$3" $NOISE --seed $seed --force \
         -o "$here/balance-trial$1-${rpm}rpm.amb"
    seed=$((seed + 1))
  done
done

# A short CSV excerpt of the reference run at 2400 rpm, to show the text format.
"$A" simulate "$RIG" --speed 2400rpm --duration 0.2 --fs 5000 $BAL $TRUE $RESID $NOISE \
     --seed 14 --force -o "$here/excerpt-balance-ref-2400rpm.csv"

# ---- The heavy two-disk rotor (heavy-rig.yaml; samples/README.md): three run-ups
# 40 -> 140 rad/s in 30 s (3.3 rad/s^2) through its sharp first modes (amplification
# factors 13-20), at 1 kHz, the rig's keyphasor model (the default), 2 um noise, its
# own probes' offsets; a vertical rotor (heavy-rig.yaml: gravity none), so no sag.
HRIG=$here/heavy-rig.yaml
HTRUE="--ki-r 95 --ks-r 0.22e6 --ki-s 105 --ks-s 0.18e6"
HUNB="--unbalance disk1:10g@30 --unbalance disk2:8g@200"
seed=31
for kp in 9000 11000 13000; do
  "$A" simulate "$HRIG" --runup 40:140 --duration 30 --fs 1000 --kp "$kp" $HTRUE $HUNB \
       --noise-um 2 --offset-um -22,14,30,-8 --seed $seed --force \
       -o "$here/heavy-runup-kp$kp.amb"
  seed=$((seed + 1))
done
