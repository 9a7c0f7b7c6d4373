# waterfall_ridge.awk - the 1X ridge of a waterfall CSV (plot waterfall --linear --csv):
# per map column, the largest amplitude within +-w Hz of 1X (speed[rpm] / 60). Prints
# the lowest and highest 20 log10(ridge / ref) dB over the middle 90 % of the speed
# range, the dips below -1 dB (entries into them), and the bins 1X crosses there (df Hz
# per bin). For tests/cli/waterfall_ridge.sh; not a test itself.
BEGIN { FS = "," }
NR == 2 { for (i = 2; i <= NF; i++) { f[i] = $i; sub(/Hz/, "", f[i]); f[i] += 0 }; next }
NR > 2 { n++; sp[n] = $1; m = 0; f1 = $1 / 60
  for (i = 2; i <= NF; i++) if (f[i] >= f1 - w && f[i] <= f1 + w && $i + 0 > m) m = $i + 0
  r[n] = m }
END { lo = 1e9; hi = -1e9; s0 = sp[1]; s1 = sp[n]; a = s0 + 0.05 * (s1 - s0); b = s1 - 0.05 * (s1 - s0)
  dips = 0; in_dip = 0
  for (j = 1; j <= n; j++) { if (sp[j] < a || sp[j] > b) continue
    d = 20 * log(r[j] / ref) / log(10); if (d < lo) lo = d; if (d > hi) hi = d
    if (d < -1 && !in_dip) dips++; in_dip = d < -1 }
  printf "%.4f %.4f %d %.2f\n", lo, hi, dips, (b - a) / 60 / df }
