#!/usr/bin/env python3
"""check_json.py - read `aerolin linearize --format json` output independently and check it."""
import json
import math
import sys

def load(path):
    with open(path) as f:
        return json.load(f)

def main():
    ref, heavy = load(sys.argv[1]), load(sys.argv[2])
    errors = []
    for key in ("model", "states", "inputs", "outputs", "point", "A", "B", "C", "D", "derivatives"):
        if key not in ref:
            errors.append("missing key " + key)
    nx, nu, ny = len(ref["states"]), len(ref["inputs"]), len(ref["outputs"])
    if ref["states"] != ["u", "v", "w", "p", "q", "r", "phi", "theta"]:
        errors.append("states are %s" % ref["states"])
    shapes = {"A": (nx, nx), "B": (nx, nu), "C": (ny, nx), "D": (ny, nu)}
    for key, (rows, cols) in shapes.items():
        m = ref[key]
        if len(m) != rows or any(len(r) != cols for r in m):
            errors.append("%s is not %dx%d" % (key, rows, cols))
        if any(not math.isfinite(v) for r in m for v in r):
            errors.append(key + " has a non-finite entry")
    # Published CR-96008 Table X-D value; X_u is the (u,u) entry of A at w0 = 0.
    xu = ref["derivatives"]["X_u"]
    if abs(xu - (-0.0451)) > 0.005 * 0.0451:
        errors.append("X_u = %g, published -0.0451" % xu)
    # The Navion has no X_wdot, so row u of A = (I - df/dxdot)^-1 df/dx is row u of df/dx.
    iu = ref["states"].index("u")
    if abs(ref["A"][iu][iu] - xu) > 1e-12 * abs(xu):
        errors.append("A[u][u] = %g differs from X_u = %g" % (ref["A"][iu][iu], xu))
    if ref["point"]["u"] != 176:
        errors.append("point u = %s, expected 176" % ref["point"]["u"])
    # Every aerodynamic force derivative scales as 1/m: --set m=95 must scale X_u by 85.4/95.
    if heavy["point"]["m"] != 95:
        errors.append("--set m=95 not applied")
    ratio = heavy["derivatives"]["X_u"] / xu
    if abs(ratio - ref["point"]["m"] / 95.0) > 1e-12:
        errors.append("X_u(m=95)/X_u(m=%g) = %.15g, expected %.15g" %
                      (ref["point"]["m"], ratio, ref["point"]["m"] / 95.0))
    for e in errors:
        print("check_json: " + e)
    print("%d passed, %d failed" % (1 if not errors else 0, 1 if errors else 0))
    return 1 if errors else 0

if __name__ == "__main__":
    sys.exit(main())
