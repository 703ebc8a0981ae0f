#!/usr/bin/env python3
"""check_modes_json.py - validates the modes JSON written by modes_unit --json against the documented schema."""
import json
import sys

KEYS = ["name", "named", "re", "im", "wn", "zeta", "period", "t_half", "t_double", "tau",
        "reference", "eigenvector"]
STATES = ["u", "v", "w", "p", "q", "r", "phi", "theta"]
NAMES = {"short period", "phugoid", "roll subsidence", "spiral", "Dutch roll"}


def main(path):
    with open(path) as f:
        modes = json.load(f)  # raises on invalid JSON
    errors = []
    if not isinstance(modes, list) or len(modes) != 5:
        errors.append("expected a list of 5 modes")
        modes = modes if isinstance(modes, list) else []
    for m in modes:
        if list(m.keys()) != KEYS:
            errors.append("keys %s, expected %s" % (list(m.keys()), KEYS))
            continue
        oscillatory = m["im"] > 0
        if (m["period"] is None) == oscillatory:
            errors.append("%s: period must be null exactly for real modes" % m["name"])
        if (m["t_half"] is None) != (m["re"] >= 0) or (m["t_double"] is None) != (m["re"] <= 0):
            errors.append("%s: t_half/t_double nulls inconsistent with re" % m["name"])
        if list(m["eigenvector"].keys()) != STATES:
            errors.append("%s: eigenvector states %s" % (m["name"], list(m["eigenvector"])))
        ref = m["eigenvector"].get(m["reference"], {})
        if ref.get("magnitude") != 1 or ref.get("phase_deg") != 0:
            errors.append("%s: reference %s is not 1 at 0 deg" % (m["name"], m["reference"]))
    if {m.get("name") for m in modes} != NAMES or not all(m.get("named") for m in modes):
        errors.append("names %s" % sorted(m.get("name") for m in modes))
    for e in errors:
        print("FAIL", e)
    print("%d passed, %d failed" % (0 if errors else 1, len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
