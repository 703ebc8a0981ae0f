#!/usr/bin/env python3
"""make_peer.py - writes bench/peer/peer_L0.aero ... peer_L4.aero, the peers' benchmark model in aerolin's language.

Usage: python3 bench/peer/make_peer.py [--out DIR] [--check]
  --out DIR  write there instead of next to this script
  --check    write nothing; exit 1 if a committed .aero file differs from what would be written

The model is the specification of the peers' benchmark (README.md here): an 8-state body-axis 6-DOF
aircraft, every aerodynamic, mass, inertia and atmosphere quantity a parameter, in the
specification's parameter order and with its values (peer_spec.py). The expressions are the
specification's, written with its named intermediates (V, alpha, beta, qbar, the hats, Mach, PG, the
six coefficients, X Y Z, Lm Mm Nm, Gam) as `let` definitions. Output is deterministic, so the
committed files can be checked with --check.
"""
import argparse
import os
import sys

from peer_spec import (COEFFICIENTS, DERIVATIVES, INPUTS, INPUT_UNITS, POINT_TEXT, STATES,
                       STATE_UNITS, UNITS, derivative_degree, monomials, param_names, param_values,
                       static_degree, term_name)

HERE = os.path.dirname(os.path.abspath(__file__))
LEVELS = range(5)
DESCRIPTION = {0: "linear aerodynamics", 1: "bivariate cubic static aerodynamics",
               2: "cubic static aerodynamics with Mach terms and Prandtl-Glauert",
               3: "cubic+Mach static, quadratic rate and control derivatives",
               4: "quintic+Mach static, cubic rate and control derivatives"}
# The variable each rate/control derivative multiplies.
VARIABLE = {"p": "phat", "q": "qhat", "r": "rhat", "de": "de", "da": "da", "dr": "dr"}


def monomial(i, j):
    """alpha^i*beta^j as model text ('' for 1)."""
    factors = [("alpha" if i == 1 else "alpha^%d" % i)] if i else []
    factors += [("beta" if j == 1 else "beta^%d" % j)] if j else []
    return "*".join(factors)


def times(coefficient, mono):
    return coefficient + ("*" + mono if mono else "")


def wrapped_sum(terms, indent="    ", per_line=4):
    """terms joined by ' + ', broken after a '+' every per_line terms (the statement continues)."""
    lines = [" + ".join(terms[k:k + per_line]) for k in range(0, len(terms), per_line)]
    return (" +\n" + indent).join(lines)


def static_part(c, level):
    """The (alpha, beta) polynomial of coefficient c (times PG with the Mach terms at level >= 2)."""
    terms = []
    for i, j in monomials(static_degree(level)):
        if level >= 2:
            factor = "(%s + %s*Mach)" % (term_name(c, i, j), term_name(c + "M", i, j))
        else:
            factor = term_name(c, i, j)
        terms.append(times(factor, monomial(i, j)))
    body = wrapped_sum(terms)
    return "PG*(%s)" % body if level >= 2 else body


def derivative_terms(c, level):
    """The rate and control terms: derivative (a parameter, or an (alpha, beta) polynomial) * variable."""
    out = []
    for d in DERIVATIVES[c]:
        if level >= 3:
            poly = wrapped_sum([times(term_name(c + d, i, j), monomial(i, j))
                                for i, j in monomials(derivative_degree(level))], "        ", 5)
            out.append("(%s)*%s" % (poly, VARIABLE[d]))
        else:
            out.append("%s%s*%s" % (c, d, VARIABLE[d]))
    return out


def coefficients(level):
    if level == 0:
        return ["let CL = CL0 + CLa*alpha + CLq*qhat + CLde*de",
                "let CD = CD0 + k*CL^2",
                "let CY = CYb*beta + CYp*phat + CYr*rhat + CYda*da + CYdr*dr",
                "let Cl = Clb*beta + Clp*phat + Clr*rhat + Clda*da + Cldr*dr",
                "let Cm = Cm0 + Cma*alpha + Cmq*qhat + Cmde*de",
                "let Cn = Cnb*beta + Cnp*phat + Cnr*rhat + Cnda*da + Cndr*dr"]
    lines = []
    for c in COEFFICIENTS:
        parts = [static_part(c, level)] + derivative_terms(c, level)
        if c == "CD":
            parts.append("k*CL^2")
        lines.append("let %s = %s" % (c, " +\n    ".join(parts)))
    return lines


# The parameter counts the specification's README gives.
STATED_COUNTS = {0: 35, 4: 424}


def model_text(level):
    names, values = param_names(level), param_values(level)
    if level in STATED_COUNTS and len(names) != STATED_COUNTS[level]:
        sys.exit("make_peer.py: level %d has %d parameters, the specification says %d" % (
            level, len(names), STATED_COUNTS[level]))
    out = ["# peer_L%d.aero - the peers' benchmark model, level %d (%s), %d parameters." % (
               level, level, DESCRIPTION[level], len(names)),
           "# Written by bench/peer/make_peer.py from the specification (bench/peer/README.md); do not edit.",
           "",
           'model peer_L%d "peer benchmark 6-DOF aircraft, level %d: %s"' % (
               level, level, DESCRIPTION[level]),
           "",
           "states " + "  ".join("%s [%s]" % su for su in zip(STATES, STATE_UNITS)),
           "inputs " + "  ".join("%s [%s]" % su for su in zip(INPUTS, INPUT_UNITS)),
           ""]
    for name, value in zip(names, values):
        unit = " [%s]" % UNITS[name] if name in UNITS else ""
        out.append("param %s = %s%s" % (name, repr(float(value)), unit))
    out += ["",
            "let V = sqrt(ub^2 + vb^2 + wb^2)",
            "let alpha = atan2(wb, ub)",
            "let beta = asin(vb/V)",
            "let qbar = rho*V^2/2",
            "let phat = pb*b/(2*V)",
            "let qhat = qb*cbar/(2*V)",
            "let rhat = rb*b/(2*V)"]
    if level >= 2:
        out += ["let Mach = V/a_snd", "let PG = 1/sqrt(1 - Mach^2)"]
    out += coefficients(level)
    out += ["",
            "# stability to body axes: lift and drag rotated by alpha; side force along body y",
            "let X = qbar*S*(-CD*cos(alpha) + CL*sin(alpha)) + T",
            "let Y = qbar*S*CY",
            "let Z = qbar*S*(-CD*sin(alpha) - CL*cos(alpha))",
            "let Lm = qbar*S*b*Cl",
            "let Mm = qbar*S*cbar*Cm",
            "let Nm = qbar*S*b*Cn",
            "let Gam = Ixx*Izz - Ixz^2",
            "",
            "der(ub) = rb*vb - qb*wb - g*sin(theta) + X/m",
            "der(vb) = pb*wb - rb*ub + g*sin(phi)*cos(theta) + Y/m",
            "der(wb) = qb*ub - pb*vb + g*cos(phi)*cos(theta) + Z/m",
            "der(pb) = (Izz*Lm + Ixz*Nm + Ixz*(Ixx - Iyy + Izz)*pb*qb -",
            "           (Izz*(Izz - Iyy) + Ixz^2)*qb*rb)/Gam",
            "der(qb) = (Mm + (Izz - Ixx)*pb*rb - Ixz*(pb^2 - rb^2))/Iyy",
            "der(rb) = (Ixx*Nm + Ixz*Lm + (Ixx*(Ixx - Iyy) + Ixz^2)*pb*qb -",
            "           Ixz*(Ixx - Iyy + Izz)*qb*rb)/Gam",
            "der(phi) = pb + tan(theta)*(qb*sin(phi) + rb*cos(phi))",
            "der(theta) = qb*cos(phi) - rb*sin(phi)",
            "",
            "point bench { %s }" % ", ".join("%s = %s" % (n, POINT_TEXT[n]) for n in STATES + INPUTS)]
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=HERE)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    stale = []
    for level in LEVELS:
        path = os.path.join(args.out, "peer_L%d.aero" % level)
        text = model_text(level)
        if args.check:
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        stale.append(path)
            except OSError:
                stale.append(path)
            continue
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
    for path in stale:
        print("make_peer.py: %s differs from what make_peer.py writes" % path, file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
