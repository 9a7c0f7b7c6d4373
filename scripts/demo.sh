#!/usr/bin/env bash
# The main job on the shipped samples (samples/README.md: simulated logs of the thesis
# rig): build, then identify ki and ks from the three run-ups, compute a balancing
# correction from the reference and trial runs, and draw the pictures. Everything is
# written into ./out/ (tables as .txt, reports as .json, pictures as .png).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
echo "== building ambkit (build/) =="
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$jobs" >/dev/null
A=build/src/ambkit
S=samples
RIG=$S/bath-rig.yaml
O=out
mkdir -p "$O"

echo "== the rig =="
"$A" rig "$RIG" > "$O/rig.txt"
head -n 3 "$O/rig.txt"

echo "== what each sample log holds (out/info-*.txt) =="
for log in "$S"/*.amb "$S"/*.csv; do
  "$A" info "$RIG" "$log" > "$O/info-$(basename "$log").txt"
done
ls "$O"/info-*.txt | wc -l | sed 's/$/ logs described/'

echo "== identification of ki and ks from the three run-ups (out/identify.txt) =="
RUNS="$S/runup-kp12400.amb $S/runup-kp15900.amb $S/runup-kp18400.amb"
"$A" identify "$RIG" $RUNS --method both | tee "$O/identify.txt"
"$A" identify "$RIG" $RUNS --method both --json > "$O/identify.json"

echo "== balancing at 2000 and 2400 rpm (out/balance.txt) =="
runs() {  # runs NAME 2000,2400: the logs of one run, one per speed, comma separated
  local l="" sp
  for sp in ${2//,/ }; do l="$l${l:+,}$S/balance-$1-${sp}rpm.amb"; done
  echo "$l"
}
bal() {   # bal 2000,2400 [options]: reference and a 7 g trial on each disk's hole 0
  local sp=$1; shift
  "$A" balance "$RIG" --ref "$(runs ref "$sp")" \
      --trial "disk1=7g@0:$(runs trial1 "$sp")" \
      --trial "disk2=7g@15:$(runs trial2 "$sp")" \
      --trial "disk3=7g@30:$(runs trial3 "$sp")" --speeds "${sp//,/rpm,}rpm" "$@"
}
bal 2000,2400 --save-coefficients "$O/influence-2000-2400.json" --force | tee "$O/balance.txt"
bal 2000,2400 --json > "$O/balance.json"
echo "== balancing with 3500 rpm added (out/balance-3500.txt) =="
bal 2000,2400,3500 > "$O/balance-3500.txt"
sed -n '/plane ranking/,/condition number/p' "$O/balance-3500.txt"

echo "== balancing from the model alone, no trial runs, with the ISO 21940-11 G2.5 check (out/balance-model.txt) =="
"$A" balance "$RIG" --model --ref "$(runs ref 2000,2400)" --speeds 2000rpm,2400rpm \
  --grade G2.5 --service-speed 3000rpm > "$O/balance-model.txt"
sed -n '/plane ranking/,/condition number/p' "$O/balance-model.txt"

echo "== ISO 14839-3 stability margin per bearing axis (out/stability.txt, stability.png) =="
"$A" stability "$RIG" --plot "$O/stability.png" --force | tee "$O/stability.txt"

echo "== pictures (out/*.png, each with the numbers behind it as .csv) =="
RUN=$S/runup-kp15900.amb
P() { local name=$1; shift; "$A" plot "$@" -o "$O/$name.png" --csv "$O/$name.csv" --force; echo "  $O/$name.png"; }
P orbit orbit "$RIG" "$RUN"
P waterfall waterfall "$RIG" "$RUN" --channels xB
P waterfall-cascade waterfall "$RIG" "$RUN" --channels xB --cascade
# forward and backward whirl of station A: one frame near the first critical speed, and
# the cascade of full spectra over the run-up
P fullspectrum fullspectrum "$RIG" "$RUN" --channels A --speed 4200rpm
P fullspectrum-cascade fullspectrum "$RIG" "$RUN" --channels A --cascade --fmax 250
"$A" spectrum "$RIG" "$RUN" --full A --nfft 2048 --pad 4 --orders 1 > "$O/spectrum-full-A.txt"
echo "  $O/spectrum-full-A.txt"
P bode bode "$RIG" "$RUN" --channels xA,xB
# the model over it with the log's controller settings and the identified bearing (Method 2)
P bode-model bode "$RIG" "$RUN" --model-unbalance disk1:4g@60:35mm --model-unbalance disk2:3g@200:35mm \
  --model-unbalance disk3:5g@300:35mm --ki-r 92 --ki-s 101 --ks-r 0.29e6 --ks-s 0.33e6
P apht apht "$RIG" "$RUN"
P centerline centerline "$RIG" "$RUN"
P polar polar "$RIG" "$RUN" --channels xB
P campbell campbell "$RIG" --speeds 0:1000:10
P modes modes "$RIG"
P balance balance "$O/balance.json" --rig "$RIG"
# shellcheck disable=SC2086
P ident ident "$RIG" $RUNS

echo "== the model's unbalance response, 7 g on disk1 (out/response.txt, response-*.png) =="
"$A" response "$RIG" --unbalance disk1:7g@0 --speeds 500rpm:6000rpm:25rpm --nodes 8 \
  --csv "$O/response.csv" --bode "$O/response-bode.png" --polar "$O/response-polar.png" \
  --force > "$O/response.txt"
sed -n '/largest 1X/,/^$/p' "$O/response.txt"

echo "== report pages (out/report-identify.html, out/report-balance.html) =="
# shellcheck disable=SC2086
"$A" report identify "$RIG" $RUNS -o "$O/report-identify.html" --force
"$A" report balance "$RIG" --ref "$(runs ref 2000,2400)" \
    --trial "disk1=7g@0:$(runs trial1 2000,2400)" \
    --trial "disk2=7g@15:$(runs trial2 2000,2400)" \
    --trial "disk3=7g@30:$(runs trial3 2000,2400)" --speeds 2000rpm,2400rpm \
    -o "$O/report-balance.html" --force
echo "results are in ./$O/"
