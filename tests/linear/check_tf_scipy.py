"""check_tf_scipy.py - aerolin's full-order transfer-function polynomials of pseudo-random systems (written by linear_tf) against scipy.signal.ss2tf."""
import sys

try:
    import numpy as np
    import scipy.signal
except ImportError:
    print("skipped: numpy/scipy not available to", sys.executable)
    sys.exit(77)

worst = 0.0
count = 0
with open(sys.argv[1]) as f:
    for line in f:
        v = [float(t) for t in line.split()]
        n = int(v[0])
        pos = 1
        a = np.array(v[pos:pos + n * n]).reshape((n, n), order="F"); pos += n * n
        b = np.array(v[pos:pos + n]).reshape((n, 1)); pos += n
        c = np.array(v[pos:pos + n]).reshape((1, n)); pos += n
        d = np.array([[v[pos]]]); pos += 1
        num = np.array(v[pos:pos + n + 1]); pos += n + 1
        den = np.array(v[pos:pos + n + 1])
        ref_num, ref_den = scipy.signal.ss2tf(a, b, c, d)
        ref_num = ref_num[0]
        e_den = np.max(np.abs(den - ref_den)) / np.max(np.abs(ref_den))
        e_num = np.max(np.abs(num - ref_num)) / np.max(np.abs(ref_num))
        worst = max(worst, e_den, e_num)
        count += 1
        if not (e_den <= 1e-10 and e_num <= 1e-10):
            print(f"FAIL n={n}: den error {e_den:.3g}, num error {e_num:.3g}")
            print("  aerolin num", num, "den", den)
            print("  scipy   num", ref_num, "den", ref_den)
            sys.exit(1)
if count < 10:
    print("FAIL: only", count, "systems")
    sys.exit(1)
print(f"ok   {count} transfer functions agree with scipy.signal.ss2tf: worst relative error {worst:.3g}")
