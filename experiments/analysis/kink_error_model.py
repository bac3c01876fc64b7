#!/usr/bin/python3
"""Why DOPRI5's error estimate misses the error of a step that crosses a kink of the field.

The VFSD field is only Lipschitz across the end-cap planes of every boundary segment (docs/method.md §4a/b:
the exact segment distance is C¹ there). Model: one step of size 1 of x' = f(t) with
f(t) = max(0, t − θ), a slope jump of 1 at t = θ. The true local error of the 5th-order solution is
|Σ b_i f(c_i) − (1 − θ)²/2|, the embedded estimate |Σ e_i f(c_i)|. Prints both and their ratio for
kink positions θ in (0, 1). Usage: /usr/bin/python3 experiments/analysis/kink_error_model.py
"""
import numpy as np

c = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1])
b = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
e = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])

theta = np.linspace(0.0005, 0.9995, 1999)
f = np.maximum(0.0, c[None, :] - theta[:, None])
true = np.abs(f @ b - (1 - theta) ** 2 / 2)
estimate = np.abs(f @ e)
ratio = true / estimate
for th in np.arange(0.05, 1.0, 0.1):
    i = np.argmin(np.abs(theta - th))
    print(f"theta {theta[i]:.2f}: true {true[i]:.2e}  estimate {estimate[i]:.2e}  true/estimate {ratio[i]:6.1f}")
print(f"true/estimate over theta in (0, 1): median {np.median(ratio):.1f}, "
      f"10th percentile {np.percentile(ratio, 10):.1f}, 90th percentile {np.percentile(ratio, 90):.1f}")
