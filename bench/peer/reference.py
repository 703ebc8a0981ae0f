#!/usr/bin/env python3
"""reference.py - f, A = df/dx and B = df/dU of the peers' benchmark model at the bench point, with mpmath at 30 digits, independently of aerolin.

Usage: python3 bench/peer/reference.py LEVEL [--dps 30] [--verify] [-o FILE.json]

The equations are written here in Python from the specification (README.md), not read from the
.aero files; only the facts (names, order, parameter values, the point) come from peer_spec.py.
Inputs are the exact binary doubles the generated C receives (each parameter and point value is
converted to mpf from its double), so the reference is the exact function at those doubles and any
difference from aerolin's output is aerolin's rounding. Derivatives are forward-mode dual numbers
carrying all 12 partials (exact to the working precision); --verify also differentiates every
entry numerically with mpmath.diff at twice the precision and fails if they differ by more than
1e-25 relative to the column's largest entry.
Needs mpmath (Debian: python3-mpmath).

JSON: {"level", "dps", "states", "inputs", "params": [[name, value], ...], "x", "u",
"f": [8], "A": [8][8] (A[i][j] = df_i/dx_j), "B": [8][4]}; numbers as decimal strings of dps digits.
"""
import argparse
import json
import sys

import mpmath
from mpmath import mp, mpf

from peer_spec import (COEFFICIENTS, DERIVATIVES, INPUTS, POINT, STATES, derivative_degree,
                       monomials, param_names, param_values, static_degree, term_name)


class Dual:
    """A value and its gradient with respect to the 12 variables (states then inputs)."""
    __slots__ = ("v", "d")

    def __init__(self, v, d):
        self.v, self.d = v, d

    def __add__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v + o.v, [a + b for a, b in zip(self.d, o.d)])
        return Dual(self.v + o, self.d)
    __radd__ = __add__

    def __neg__(self):
        return Dual(-self.v, [-a for a in self.d])

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v * o.v, [self.v * b + o.v * a for a, b in zip(self.d, o.d)])
        return Dual(self.v * o, [a * o for a in self.d])
    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Dual):
            return self * o.reciprocal()
        return Dual(self.v / o, [a / o for a in self.d])

    def __rtruediv__(self, o):
        return self.reciprocal() * o

    def reciprocal(self):
        r = 1 / self.v
        return Dual(r, [-a * r * r for a in self.d])

    def __pow__(self, n):
        if not isinstance(n, int) or n < 1:
            raise ValueError("only positive integer powers are used")
        out = self
        for _ in range(n - 1):
            out = out * self
        return out

    def chain(self, value, slope):
        return Dual(value, [a * slope for a in self.d])


def sqrt(x):
    if isinstance(x, Dual):
        s = mpmath.sqrt(x.v)
        return x.chain(s, 1 / (2 * s))
    return mpmath.sqrt(x)


def sin(x):
    return x.chain(mpmath.sin(x.v), mpmath.cos(x.v)) if isinstance(x, Dual) else mpmath.sin(x)


def cos(x):
    return x.chain(mpmath.cos(x.v), -mpmath.sin(x.v)) if isinstance(x, Dual) else mpmath.cos(x)


def tan(x):
    if isinstance(x, Dual):
        return x.chain(mpmath.tan(x.v), 1 + mpmath.tan(x.v) ** 2)
    return mpmath.tan(x)


def asin(x):
    if isinstance(x, Dual):
        return x.chain(mpmath.asin(x.v), 1 / mpmath.sqrt(1 - x.v ** 2))
    return mpmath.asin(x)


def atan2(y, x):
    """atan2 with d/dy = x/(x^2+y^2), d/dx = -y/(x^2+y^2)."""
    yv = y.v if isinstance(y, Dual) else y
    xv = x.v if isinstance(x, Dual) else x
    value, r2 = mpmath.atan2(yv, xv), xv * xv + yv * yv
    grad = [mpf(0)] * NVARS
    if isinstance(y, Dual):
        grad = [g + a * xv / r2 for g, a in zip(grad, y.d)]
    if isinstance(x, Dual):
        grad = [g - a * yv / r2 for g, a in zip(grad, x.d)]
    return Dual(value, grad) if isinstance(x, Dual) or isinstance(y, Dual) else value


NVARS = len(STATES) + len(INPUTS)


def bivariate(coef, alpha, beta, degree):
    """sum over the monomials of coef(i, j) * alpha^i * beta^j (alpha^0 = beta^0 = 1)."""
    total = 0
    for i, j in monomials(degree):
        term = coef(i, j)
        if i:
            term = term * alpha ** i
        if j:
            term = term * beta ** j
        total = total + term
    return total


def dynamics(level, P, xs, us):
    """The 8 state derivatives (works on mpf and on Dual)."""
    ub, vb, wb, pb, qb, rb, phi, theta = xs
    T, de, da, dr = us
    V = sqrt(ub ** 2 + vb ** 2 + wb ** 2)
    alpha = atan2(wb, ub)
    beta = asin(vb / V)
    qbar = P["rho"] * V ** 2 / 2
    phat, qhat, rhat = pb * P["b"] / (2 * V), qb * P["cbar"] / (2 * V), rb * P["b"] / (2 * V)
    if level == 0:
        CL = P["CL0"] + P["CLa"] * alpha + P["CLq"] * qhat + P["CLde"] * de
        CD = P["CD0"] + P["k"] * CL ** 2
        CY = P["CYb"] * beta + P["CYp"] * phat + P["CYr"] * rhat + P["CYda"] * da + P["CYdr"] * dr
        Cl = P["Clb"] * beta + P["Clp"] * phat + P["Clr"] * rhat + P["Clda"] * da + P["Cldr"] * dr
        Cm = P["Cm0"] + P["Cma"] * alpha + P["Cmq"] * qhat + P["Cmde"] * de
        Cn = P["Cnb"] * beta + P["Cnp"] * phat + P["Cnr"] * rhat + P["Cnda"] * da + P["Cndr"] * dr
    else:
        variable = {"p": phat, "q": qhat, "r": rhat, "de": de, "da": da, "dr": dr}
        if level >= 2:
            Mach = V / P["a_snd"]
            PG = 1 / sqrt(1 - Mach ** 2)
        C = {}
        for c in COEFFICIENTS:
            if level >= 2:
                static = PG * bivariate(lambda i, j: P[term_name(c, i, j)] + P[term_name(c + "M", i, j)] * Mach,
                                        alpha, beta, static_degree(level))
            else:
                static = bivariate(lambda i, j: P[term_name(c, i, j)], alpha, beta, static_degree(level))
            rates = 0
            for d in DERIVATIVES[c]:
                if level >= 3:
                    slope = bivariate(lambda i, j: P[term_name(c + d, i, j)], alpha, beta,
                                      derivative_degree(level))
                else:
                    slope = P[c + d]
                rates = rates + slope * variable[d]
            C[c] = static + rates
        CL, CY, Cl, Cm, Cn = C["CL"], C["CY"], C["Cl"], C["Cm"], C["Cn"]
        CD = C["CD"] + P["k"] * CL ** 2
    S, b, cbar, m, g = P["S"], P["b"], P["cbar"], P["m"], P["g"]
    Ixx, Iyy, Izz, Ixz = P["Ixx"], P["Iyy"], P["Izz"], P["Ixz"]
    X = qbar * S * (-CD * cos(alpha) + CL * sin(alpha)) + T
    Y = qbar * S * CY
    Z = qbar * S * (-CD * sin(alpha) - CL * cos(alpha))
    Lm, Mm, Nm = qbar * S * b * Cl, qbar * S * cbar * Cm, qbar * S * b * Cn
    Gam = Ixx * Izz - Ixz ** 2
    return [rb * vb - qb * wb - g * sin(theta) + X / m,
            pb * wb - rb * ub + g * sin(phi) * cos(theta) + Y / m,
            qb * ub - pb * vb + g * cos(phi) * cos(theta) + Z / m,
            (Izz * Lm + Ixz * Nm + Ixz * (Ixx - Iyy + Izz) * pb * qb
             - (Izz * (Izz - Iyy) + Ixz ** 2) * qb * rb) / Gam,
            (Mm + (Izz - Ixx) * pb * rb - Ixz * (pb ** 2 - rb ** 2)) / Iyy,
            (Ixx * Nm + Ixz * Lm + (Ixx * (Ixx - Iyy) + Ixz ** 2) * pb * qb
             - Ixz * (Ixx - Iyy + Izz) * qb * rb) / Gam,
            pb + tan(theta) * (qb * sin(phi) + rb * cos(phi)),
            qb * cos(phi) - rb * sin(phi)]


def compute(level, dps=30, verify=False):
    mp.dps = dps
    names, values = param_names(level), param_values(level)
    P = {n: mpf(float(v)) for n, v in zip(names, values)}   # the exact doubles
    point = [mpf(float(POINT[n])) for n in STATES + INPUTS]
    seeds = [Dual(v, [mpf(int(k == j)) for k in range(NVARS)]) for j, v in enumerate(point)]
    f = dynamics(level, P, seeds[:len(STATES)], seeds[len(STATES):])
    nx = len(STATES)
    A = [[fi.d[j] for j in range(nx)] for fi in f]
    B = [[fi.d[nx + j] for j in range(len(INPUTS))] for fi in f]
    if verify:
        worst = 0
        with mp.workdps(2 * dps):
            for j in range(NVARS):
                def column(t, j=j):
                    v = list(point)
                    v[j] = t
                    return dynamics(level, P, v[:nx], v[nx:])
                numeric = [mpmath.diff(lambda t, i=i: column(t)[i], point[j]) for i in range(nx)]
                exact = [f[i].d[j] for i in range(nx)]
                scale = max(abs(e) for e in exact) or 1
                worst = max(worst, max(abs(a - b) for a, b in zip(numeric, exact)) / scale)
        if worst > mpf("1e-25"):
            raise SystemExit("reference.py: dual numbers and mpmath.diff differ by %s" %
                             mpmath.nstr(worst, 3))
        print("reference.py: L%d dual numbers agree with mpmath.diff to %s (relative to column)" %
              (level, mpmath.nstr(worst, 3)), file=sys.stderr)

    def s(v):
        return mpmath.nstr(v, dps, min_fixed=1, max_fixed=0)
    return {"level": level, "dps": dps, "states": STATES, "inputs": INPUTS,
            "params": [[n, repr(float(v))] for n, v in zip(names, values)],
            "x": [repr(POINT[n]) for n in STATES], "u": [repr(POINT[n]) for n in INPUTS],
            "f": [s(fi.v) for fi in f], "A": [[s(v) for v in row] for row in A],
            "B": [[s(v) for v in row] for row in B]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("level", type=int, choices=range(5))
    ap.add_argument("--dps", type=int, default=30)
    ap.add_argument("--verify", action="store_true")
    ap.add_argument("-o", "--output")
    args = ap.parse_args()
    text = json.dumps(compute(args.level, args.dps, args.verify), indent=1) + "\n"
    if args.output:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
