"""check_expm_scipy.py - aerolin_expm's exponentials of pseudo-random matrices (written by linear_expm) against scipy.linalg.expm."""
import sys

try:
    import numpy as np
    import scipy.linalg
except ImportError:
    print("skipped: numpy/scipy not available to", sys.executable)
    sys.exit(77)

worst = 0.0
count = 0
with open(sys.argv[1]) as f:
    for line in f:
        v = line.split()
        n = int(v[0])
        a = np.array([float(t) for t in v[1:1 + n * n]]).reshape((n, n), order="F")
        e = np.array([float(t) for t in v[1 + n * n:1 + 2 * n * n]]).reshape((n, n), order="F")
        ref = scipy.linalg.expm(a)
        err = np.max(np.abs(e - ref)) / max(1e-300, np.max(np.abs(ref)))
        worst = max(worst, err)
        count += 1
        if not err <= 1e-12:
            print(f"FAIL n={n} norm1={np.linalg.norm(a, 1):.3g}: relative error {err:.3g}")
            sys.exit(1)
if count < 10:
    print("FAIL: only", count, "matrices")
    sys.exit(1)
print(f"ok   {count} exponentials agree with scipy.linalg.expm: worst relative error {worst:.3g}")
