"""peer_spec.py - the peers' benchmark model's facts (names, parameter order and values, the bench point), shared by make_peer.py and reference.py.

Translated from the specification in the peers' ../shared/peer-model/ (see README.md here for the
provenance); nothing in the repository reads that directory. The equations themselves are written
twice, independently: as aerolin model text by make_peer.py and as mpmath code by reference.py.
"""

STATES = ["ub", "vb", "wb", "pb", "qb", "rb", "phi", "theta"]
INPUTS = ["T", "de", "da", "dr"]
COEFFICIENTS = ["CL", "CD", "CY", "Cl", "Cm", "Cn"]
# The rate and control terms of each coefficient (levels 1-4); the names of their variables.
DERIVATIVES = {"CL": ["q", "de"], "CD": [], "CY": ["p", "r", "da", "dr"],
               "Cl": ["p", "r", "da", "dr"], "Cm": ["q", "de"], "Cn": ["p", "r", "da", "dr"]}
BODY = ["rho", "g", "m", "S", "b", "cbar", "Ixx", "Iyy", "Izz", "Ixz"]
LEVEL0_AERO = ["CL0", "CLa", "CLq", "CLde", "CD0", "k",
               "CYb", "CYp", "CYr", "CYda", "CYdr",
               "Clb", "Clp", "Clr", "Clda", "Cldr",
               "Cm0", "Cma", "Cmq", "Cmde",
               "Cnb", "Cnp", "Cnr", "Cnda", "Cndr"]

# The benchmark point (trim-like), states then inputs.
POINT = {"ub": 50.0, "vb": 0.5, "wb": 2.0, "pb": 0.01, "qb": 0.02, "rb": -0.01, "phi": 0.03,
         "theta": 0.04, "T": 1500.0, "de": -0.05, "da": 0.01, "dr": -0.005}
# Text of the point values as the .aero files write them (the same doubles).
POINT_TEXT = {"ub": "50", "vb": "0.5", "wb": "2", "pb": "0.01", "qb": "0.02", "rb": "-0.01",
              "phi": "0.03", "theta": "0.04", "T": "1500", "de": "-0.05", "da": "0.01",
              "dr": "-0.005"}

# Cessna-172-like values of the named parameters.
NAMED_VALUES = {
    "rho": 1.225, "g": 9.81, "m": 1043.0, "S": 16.2, "b": 10.9, "cbar": 1.49,
    "Ixx": 1285.0, "Iyy": 1825.0, "Izz": 2667.0, "Ixz": 45.0,
    "CL0": 0.31, "CLa": 5.143, "CLq": 3.9, "CLde": 0.43, "CD0": 0.031, "k": 0.054,
    "CYb": -0.31, "CYp": -0.037, "CYr": 0.21, "CYda": 0.01, "CYdr": 0.187,
    "Clb": -0.089, "Clp": -0.47, "Clr": 0.096, "Clda": -0.178, "Cldr": 0.0147,
    "Cm0": -0.015, "Cma": -0.89, "Cmq": -12.4, "Cmde": -1.28,
    "Cnb": 0.065, "Cnp": -0.03, "Cnr": -0.099, "Cnda": -0.053, "Cndr": -0.0657,
    "a_snd": 340.0}
# At levels >= 1 these static monomials (coefficient, i, j) keep the level-0 value of a name.
LINEAR_TERMS = {("CL", 0, 0): "CL0", ("CL", 1, 0): "CLa", ("CD", 0, 0): "CD0",
                ("CY", 0, 1): "CYb", ("Cl", 0, 1): "Clb", ("Cm", 0, 0): "Cm0",
                ("Cm", 1, 0): "Cma", ("Cn", 0, 1): "Cnb"}
UNITS = {"rho": "kg/m^3", "g": "m/s^2", "m": "kg", "S": "m^2", "b": "m", "cbar": "m",
         "Ixx": "kg*m^2", "Iyy": "kg*m^2", "Izz": "kg*m^2", "Ixz": "kg*m^2", "a_snd": "m/s"}
STATE_UNITS = ["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad"]
INPUT_UNITS = ["N", "rad", "rad", "rad"]


def monomials(degree):
    """Exponents (i of alpha, j of beta) of a full bivariate polynomial, i + j <= degree, i-major."""
    return [(i, j) for i in range(degree + 1) for j in range(degree + 1 - i)]


def static_degree(level):
    return 5 if level >= 4 else 3


def derivative_degree(level):
    """Degree of the rate/control derivative polynomials (0: a single parameter)."""
    return 3 if level >= 4 else 2 if level == 3 else 0


def term_name(head, i, j):
    return "%s_a%db%d" % (head, i, j)


def param_names(level):
    if level == 0:
        return BODY + LEVEL0_AERO
    names = BODY + ["k"] + (["a_snd"] if level >= 2 else [])
    for c in COEFFICIENTS:
        names += [term_name(c, i, j) for i, j in monomials(static_degree(level))]
        if level >= 2:
            names += [term_name(c + "M", i, j) for i, j in monomials(static_degree(level))]
        for d in DERIVATIVES[c]:
            if level >= 3:
                names += [term_name(c + d, i, j) for i, j in monomials(derivative_degree(level))]
            else:
                names.append(c + d)
    return names


def _uniform():
    """The specification's LCG: s <- (1103515245 s + 12345) mod 2^31 from s = 12345, mapped to [-1, 1)."""
    s = 12345
    while True:
        s = (1103515245 * s + 12345) % 2 ** 31
        yield s / 2 ** 31 * 2.0 - 1.0


def param_values(level):
    """Parameter values (doubles) in param_names order. A named value is taken as it is; every other
    parameter draws the next number r of the LCG: static term 0.05 r (or the named linear value),
    Mach slope 0.02 r, derivative polynomial: its named value at (0, 0), else 0.1 * value * r."""
    draws = _uniform()
    values = []
    for name in param_names(level):
        if name in NAMED_VALUES:
            values.append(NAMED_VALUES[name])
            continue
        r = next(draws)
        head, exps = name.split("_a")
        i, j = int(exps[0]), int(exps[2])
        if head in COEFFICIENTS:
            linear = LINEAR_TERMS.get((head, i, j))
            values.append(NAMED_VALUES[linear] if linear else 0.05 * r)
        elif head[-1] == "M" and head[:-1] in COEFFICIENTS:
            values.append(0.02 * r)
        elif (i, j) == (0, 0):
            values.append(NAMED_VALUES[head])
        else:
            values.append(0.1 * NAMED_VALUES[head] * r)
    return values
