"""check_response_scipy.py - aerolin_response's step response of a 4-state system with D (written by linear_response) against scipy.signal.step."""
import sys

try:
    import numpy as np
    import scipy.signal
except ImportError:
    print("skipped: numpy/scipy not available to", sys.executable)
    sys.exit(77)

v = [float(t) for t in open(sys.argv[1]).read().split()]
n = int(v[0])
pos = 1
a = np.array(v[pos:pos + n * n]).reshape((n, n), order="F"); pos += n * n
b = np.array(v[pos:pos + n]).reshape((n, 1)); pos += n
c = np.array(v[pos:pos + n]).reshape((1, n)); pos += n
d = np.array([[v[pos]]]); pos += 1
rows = int(v[pos]); pos += 1
data = np.array(v[pos:pos + 2 * rows]).reshape((rows, 2))
t, y = data[:, 0], data[:, 1]
_, ref = scipy.signal.step(scipy.signal.StateSpace(a, b, c, d), T=t)
err = np.max(np.abs(y - ref)) / np.max(np.abs(ref))
if not err <= 1e-9:
    print(f"FAIL step response differs from scipy.signal.step by {err:.3g} (relative)")
    sys.exit(1)
print(f"ok   {rows}-sample step response agrees with scipy.signal.step within {err:.3g}")
