# noise_ref.bash - sourced by the identify tests: the fit's own model-free noise estimate
# (JSON fit.noise_m, ident/ident_noise.h) against a reference computed from the
# simulator's sensor noise, not from the data. A 1X vector of one revolution of N samples
# of white noise sigma has 2 sigma^2 / N per real component, N = 2 pi fs / w; over the
# revolutions of a linear ramp w0 -> w1 the mean of w is int w^2 dt / int w dt.
#   check_noise JSON W0 W1 FS_HZ SIGMA_UM TOL    (TOL: relative, e.g. 0.05)
check_noise() {
  python3 - "$@" <<'PY'
import json, math, sys
f = json.load(open(sys.argv[1]))["fit"]
w0, w1, fs, sig, tol = map(float, sys.argv[2:7])
wmean = (w1 ** 3 - w0 ** 3) / 3 / ((w1 ** 2 - w0 ** 2) / 2)
ref = math.sqrt(2 * (sig * 1e-6) ** 2 * wmean / (2 * math.pi * fs))
q = f["noise_m"] / ref
print(f"  noise_m {1e6 * f['noise_m']:.4f} um, reference {1e6 * ref:.4f} um: {q:.3f}")
assert abs(q - 1) <= tol, q
PY
}
