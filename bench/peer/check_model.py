#!/usr/bin/env python3
"""check_model.py - checks that peer_LN.aero is the specification's model: aerolin's generated f and jac against reference.py's equations at a second point, and how much each aerodynamic term weighs at the bench point.

Usage: python3 bench/peer/check_model.py --aerolin build/aerolin [--levels 0,1,2,3,4] [--cc cc]

Per level: generates the model, builds it as a shared object (cc -O2 -shared -fPIC) and calls
NAME_f and NAME_jac through ctypes at a point with larger angles than the bench point (POINT2
below), with the specification's parameter values; prints the largest relative error of f and of
the jac entries (fx, fu) against reference.dynamics at 30 digits (an entry whose reference is 0
must be 0). Then, with the reference alone, the least relative change of f at the bench point when
one aerodynamic parameter is set to 0: a term missing from or wrong in the .aero file would move f
by about that much, so f agreeing far closer than it (peer_bench.py) shows the terms are all there.
Exits 1 if an error exceeds 1e-12 (rounding is far below; a wrong term far above).
"""
import argparse
import ctypes
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import reference  # noqa: E402
from mpmath import mp, mpf  # noqa: E402
from peer_spec import BODY, INPUTS, POINT, STATES, param_names, param_values  # noqa: E402

POINT2 = [42.0, 4.0, 7.5, 0.2, -0.15, 0.1, 0.3, 0.12, 900.0, 0.03, -0.02, 0.04]


def generated_values(args, level, work):
    name = "peer_L%d" % level
    out = os.path.join(work, name)
    subprocess.run([args.aerolin, "gen", os.path.join(HERE, name + ".aero"), "-o", out],
                   check=True, stdout=subprocess.DEVNULL)
    so = os.path.join(out, name + ".so")
    subprocess.run([args.cc, "-O2", "-shared", "-fPIC", "-o", so, os.path.join(out, name + ".c"),
                    "-lm"], check=True)
    lib, D = ctypes.CDLL(so), ctypes.c_double
    nx, nu, pv = len(STATES), len(INPUTS), param_values(level)
    x, u = (D * nx)(*POINT2[:nx]), (D * nu)(*POINT2[nx:])
    xd, p, f = (D * nx)(), (D * len(pv))(*pv), (D * nx)()
    fx, fxd, fu = (D * (nx * nx))(), (D * (nx * nx))(), (D * (nx * nu))()
    if lib[name + "_f"](x, xd, u, p, f) or lib[name + "_jac"](x, xd, u, p, fx, fxd, fu):
        sys.exit("check_model.py: %s_f or _jac returned non-zero" % name)
    jac = [[fx[i + nx * j] if j < nx else fu[i + nx * (j - nx)] for j in range(nx + nu)]
           for i in range(nx)]
    return list(f), jac


def rel(value, ref):
    if ref == 0:
        return 0.0 if value == 0 else float("inf")
    return float(abs((mpf(value) - ref) / ref))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--aerolin", required=True)
    ap.add_argument("--levels", default="0,1,2,3,4")
    ap.add_argument("--cc", default="cc")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="peer-check-")
    failed = False
    try:
        for level in [int(s) for s in args.levels.split(",")]:
            f, jac = generated_values(args, level, work)
            mp.dps = 30
            names = param_names(level)
            P = {n: mpf(float(v)) for n, v in zip(names, param_values(level))}
            nx = len(STATES)
            pt = [mpf(v) for v in POINT2]
            seeds = [reference.Dual(v, [mpf(int(k == j)) for k in range(len(pt))])
                     for j, v in enumerate(pt)]
            ref = reference.dynamics(level, P, seeds[:nx], seeds[nx:])
            err_f = max(rel(f[i], r.v) for i, r in enumerate(ref))
            err_j = max(rel(jac[i][j], ref[i].d[j]) for i in range(nx) for j in range(len(pt)))
            bench = [mpf(POINT[n]) for n in STATES + INPUTS]
            f0 = reference.dynamics(level, P, bench[:nx], bench[nx:])
            least = None
            for n in names:
                if n in BODY or n == "a_snd":
                    continue
                Q = dict(P)
                Q[n] = mpf(0)
                f1 = reference.dynamics(level, Q, bench[:nx], bench[nx:])
                change = float(max(abs((a - b) / b) for a, b in zip(f1, f0)))
                if least is None or change < least[0]:
                    least = (change, n)
            print("L%d: second point: max rel. error f %.1e, jac %.1e; bench point: dropping one "
                  "aerodynamic term changes f by at least %.1e (%s)" % (
                      level, err_f, err_j, least[0], least[1]))
            failed |= max(err_f, err_j) > 1e-12
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
