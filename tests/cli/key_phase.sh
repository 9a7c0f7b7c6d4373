#!/usr/bin/env bash
# The step key's 1X phase bias (issue 11), on the three sample rigs at their own sample
# rates. Each rig is simulated at constant speed twice with the same seed (the same 1 um
# noise on every sample, the same start angle): once with the sampled step key (the
# default, a probe over a notch as the A/D records it) and once with the ideal key, so
# that the difference of the two logs' 50-revolution 1X vectors from `ambkit sync` is
# the step key's error alone.
#   - 2450 rpm (24.49 samples a revolution at the heavy rig's 1 kHz, 122.4 at 5 kHz):
#     every vector within a twentieth of a sample (0.74 deg on the heavy rig, 0.15 deg
#     on the others; a mid-point estimate of the edges can be half a sample off) and
#     0.1 % of the ideal key's, no revolution flagged commensurate (measured: 0.034
#     sample, 0.50 deg, on the heavy rig, 0.014 sample, 0.04 deg, on the others; before
#     the censored key fit 0.5-1.2 deg).
#   - 2500 rpm, exactly 24 (heavy) or 120 (bath, overhung) samples a revolution, the
#     edge on the same sample phase every revolution: quantisation cannot average out
#     and the information is lost (the edge may be anywhere within its sample). The key
#     fit must say so: 90 % of the revolutions flagged (`commensurate_revs`; the first
#     and last of a run are fitted on few edges), the angle's reported uncertainty
#     `angle_sd_us` (rms over the run) at least 0.15 sample (a uniform error over the
#     sample: 0.29), and the error within one sample and within 2.5 of that uncertainty
#     (measured: 0.31 deg at 2.84 deg reported on the heavy rig, 1.29 at 0.58 deg on the
#     others; a uniform error over a sample is at most 1.73 of its sd; before: 7.2 deg on
#     the heavy rig at 2500 rpm and nothing said).
set -u
. "$(dirname "$0")/lib.bash"
A="$AMBKIT"; S="$AMBKIT_SAMPLES"
while IFS='|' read -r rig unb fs opts; do
  for rpm in 2450 2500; do
    for key in step ideal; do
      # shellcheck disable=SC2086
      expect_status 0 "$A" simulate "$S/$rig" --speed "${rpm}rpm" --duration 3 --unbalance "$unb" \
        --noise-um 1 --seed 7 --key "$key" -o "$TMP/$rig-$rpm-$key.amb" $opts
      expect_status 0 "$A" sync "$S/$rig" "$TMP/$rig-$rpm-$key.amb" --revs 50 --json
      cp "$TMP/out" "$TMP/$key.json"
    done
    python3 - "$TMP/step.json" "$TMP/ideal.json" "$rig" "$rpm" "$fs" <<'PY' && ok || fail "$rig at $rpm rpm: step key phase"
import cmath, json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
rig, rpm, fs = sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
kf = a["key_faults"]
nsamp = fs * 60 / rpm                       # samples a revolution
sample_deg = 360 / nsamp
w = rpm * math.pi / 30
sd_deg = kf["angle_sd_us"] * 1e-6 * w * 180 / math.pi
revs = len(a["vectors"]) * 50
worst_p = worst_a = 0
assert len(a["vectors"]) == len(b["vectors"]) >= 2, (len(a["vectors"]), len(b["vectors"]))
for va, vb in zip(a["vectors"], b["vectors"]):
    for c in va["vectors"]:
        x, y = va["vectors"][c][0], vb["vectors"][c][0]
        za, zb = complex(x["re_si"], x["im_si"]), complex(y["re_si"], y["im_si"])
        worst_p = max(worst_p, abs(math.degrees(cmath.phase(za / zb))))
        worst_a = max(worst_a, abs(abs(za) / abs(zb) - 1))
print("%s %g rpm (%.2f samples/rev): worst %.3f deg %.4f %%, reported %.3f deg, %d flagged"
      % (rig, rpm, nsamp, worst_p, 100 * worst_a, sd_deg, kf["commensurate_revs"]))
if abs(nsamp - round(nsamp)) > 0.01:
    assert worst_p <= 0.05 * sample_deg and worst_a <= 1e-3, (worst_p, sample_deg, worst_a)
    assert kf["commensurate_revs"] == 0, kf
else:
    assert kf["commensurate_revs"] >= 0.9 * revs, (kf["commensurate_revs"], revs)
    assert sd_deg >= 0.15 * sample_deg, (sd_deg, sample_deg)
    assert worst_p <= sample_deg and worst_p <= 2.5 * sd_deg, (worst_p, sample_deg, sd_deg)
PY
  done
done <<'RIGS'
bath-rig.yaml|disk1:7g@0|5000|
heavy-rig.yaml|disk1:10g@30|1000|--kp 12000
overhung-rig.yaml|disk:5g@60|5000|
RIGS
# the text report says so too
expect_status 0 "$A" sync "$S/overhung-rig.yaml" "$TMP/overhung-rig.yaml-2500-step.amb"
expect_grep '^key +timing scatter .* angle [0-9.]+ us rms left by its sampling \([0-9]+ revolutions whose key edges all sit at one place' "$TMP/out"
finish
