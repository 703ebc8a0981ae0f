#!/usr/bin/env python3
"""cli_warnings_test.py - the warnings, labels and noise floor of `aerolin linearize`, `trim`, `modes`, `explain` and `gen` (issue 9).

Usage: cli_warnings_test.py AEROLIN SOURCE_DIR TEST
Expected values come from the models' equations worked by hand (models/navion.aero,
tests/cli_warnings/spring.aero) or from the documented rules (docs/json.md), never from aerolin's
own output: where the program's JSON is used, it is the input of a hand computation or of the rule.
"""
import json
import math
import re
import subprocess
import sys

NAVION = "models/navion.aero"
SPRING = "tests/cli_warnings/spring.aero"
EQ_TOL = 1e-6        # docs/json.md: the trim's default tolerance of der(s), "equilibrium"
NOISE_FLOOR = 1e-12  # docs/json.md / aerolin.h: text prints |v| < 1e-12 max|column| as 0
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(*args, expect=0):
    # The timeout is a hang guard, not a speed target.
    p = subprocess.run([AEROLIN] + list(args), cwd=SRC, capture_output=True, text=True, timeout=600)
    label = "aerolin " + " ".join(args)
    if expect is not None and not check(p.returncode == expect, "%s exits %d (got %d)"
                                        % (label, expect, p.returncode)):
        sys.stdout.write(p.stdout[-2000:] + p.stderr[-2000:])
    return p.returncode, p.stdout, p.stderr


def run_json(*args, expect=0):
    status, out, err = run(*args, "--format", "json", expect=expect)
    try:
        return json.loads(out)
    except ValueError as e:
        check(False, "JSON of aerolin %s parses (%s)\n%s" % (" ".join(args), e, err))
        return None


def warnings_of(doc, code):
    return [w for w in doc["warnings"] if w["code"] == code]


def navion_wdot(pt):
    """der(w) of models/navion.aero with v = p = q = r = phi = theta = 0 and w = 0 (alpha = 0):
    der(w) = Z/m + g cos(theta) cos(phi) + q u - p v, Z = -Lift cos(alpha) - Drag sin(alpha)
    = -Lift, Lift = qbar S CL with CL = CL0 + CL_alpha alpha + CL_de de + CL_M (V/a - Mach0)."""
    V = pt["u"]
    qbar = 0.5 * pt["rho"] * V * V
    CL = pt["CL0"] + pt["CL_de"] * pt["de"] + pt["CL_M"] * (V / pt["a_sound"] - pt["Mach0"])
    return -qbar * pt["S"] * CL / pt["m"] + pt["g"]


# ---- 1. a linearisation point that is not an equilibrium -------------------------------------

def test_not_equilibrium():
    for cmd in ("linearize", "modes"):
        doc = run_json(cmd, NAVION, "--point", "reference")
        if not doc:
            continue
        pt = doc["point"]
        check(pt["w"] == 0 and pt["theta"] == 0 and pt["q"] == 0 and pt["v"] == 0,
              "the reference point is wings-level at alpha = 0 (premise of the hand value)")
        want = navion_wdot(pt)
        ws = warnings_of(doc, "not_equilibrium")
        ok = len(ws) == 1 and ws[0]["subject"] == "w"
        check(ok, "%s --point reference: one not_equilibrium warning about w" % cmd)
        if ok:
            got = ws[0]["values"]["der(w)"]
            check(abs(got - want) < 1e-9 * abs(want) and abs(want) > 0.3,
                  "%s: der(w) = %.6g ft/s^2, by hand g - qbar S CL0/m = %.6g" % (cmd, got, want))
            check(ws[0]["values"]["tolerance"] == EQ_TOL and "ft/s^2" in ws[0]["message"],
                  "%s: the tolerance is the trim's 1e-6, the message gives the unit" % cmd)
    status, out, err = run("linearize", NAVION, "--point", "reference")
    first = out.splitlines()[0] if out else ""
    check(re.match(r"warning: point reference is not an equilibrium: largest \|der\(w\)\| = "
                   r"0\.36\d* ft/s\^2", first) is not None,
          "text: the first line names the state, value and unit: %r" % first[:100])
    # A trimmed point is an equilibrium: no such warning (but the key is there, [] or others).
    doc = run_json("linearize", NAVION, "--trim", "level", "--set", "V=176")
    if doc:
        check(warnings_of(doc, "not_equilibrium") == [] and isinstance(doc["warnings"], list),
              "after a trim: no not_equilibrium warning")
    # spring: at point start der(v) = (F - k x - c v)/m = (0 - 2*1 - 0)/2 = -1 m/s^2; at point
    # rest (x = 0) every derivative is 0: an equilibrium, no warning.
    doc = run_json("linearize", SPRING, "--point", "start")
    if doc:
        ws = warnings_of(doc, "not_equilibrium")
        check(len(ws) == 1 and ws[0]["subject"] == "v" and ws[0]["values"]["der(v)"] == -1.0
              and "m/s^2" in ws[0]["message"], "spring at start: der(v) = -1 m/s^2 by hand")
    doc = run_json("linearize", SPRING, "--point", "rest")
    if doc:
        check(warnings_of(doc, "not_equilibrium") == [], "spring at rest: an equilibrium")
    # --set moves the point: x = 1e-7 gives der(v) = -2e-7, below the 1e-6 tolerance.
    doc = run_json("linearize", SPRING, "--point", "rest", "--set", "x=1e-7")
    if doc:
        check(warnings_of(doc, "not_equilibrium") == [], "|der(v)| = 2e-7 is within 1e-6")
    doc = run_json("linearize", SPRING, "--point", "rest", "--set", "x=1e-5")
    if doc:
        ws = warnings_of(doc, "not_equilibrium")
        check(len(ws) == 1 and "--set" in ws[0]["message"] and
              abs(ws[0]["values"]["der(v)"] + 2e-5) < 1e-15,
              "|der(v)| = 2e-5 is not, and the message says the --set values are in the point")


# ---- 2. unused parameters ---------------------------------------------------------------------

def declaration(path, name):
    """line:col of NAME in its `param NAME = ...` line (1-based), read from the model file."""
    with open(SRC + "/" + path) as f:
        for n, line in enumerate(f, 1):
            m = re.match(r"param\s+(%s)\b" % re.escape(name), line)
            if m:
                return "%d:%d" % (n, m.start(1) + 1)
    return None


def test_unused_parameter():
    status, out, err = run("gen", SPRING, "-o", BIN + "/gen_out")
    where = declaration(SPRING, "spare")
    check("%s:%s: warning: parameter 'spare' is not used" % (SPRING, where) in err,
          "gen warns at spare's declaration %s" % where)
    for used in ("k", "m", "c", "gain"):  # gain only through let look = T(gain*x), an output
        check("'%s'" % used not in err, "no warning for %s (used)" % used)
    for model in ("models/navion.aero", "models/f16.aero"):
        status, out, err = run("gen", model, "-o", BIN + "/gen_out")
        check("warning" not in err, "%s: no parameter is unused" % model)
    status, out, err = run("linearize", SPRING, "--set", "spare=3", expect=2)
    check("parameter 'spare' is not used by any equation; --allow-unused to set it anyway" in err
          and out == "", "--set of an unused parameter is an error (exit 2, nothing printed)")
    run("trim", SPRING, "--free", "F", "--xdot", "v", "--set", "spare=3", expect=2)
    doc = run_json("linearize", SPRING, "--set", "spare=3", "--allow-unused")
    if doc:
        ws = warnings_of(doc, "unused_parameter")
        check(doc["point"]["spare"] == 3 and [w["subject"] for w in ws] == ["spare"],
              "--allow-unused sets it; the JSON warns")
    run("linearize", SPRING, "--set", "k=3")  # a used parameter is fine


# ---- 3. settings carried from the first named point into a trim ---------------------------------

def test_carried_point():
    # spring: --free F --xdot v. Point start (the first) sets x = 1 and m = 2; neither is free,
    # so both stay fixed: the equilibrium is F = k x + c v = 2*1 + 0 = 2.
    doc = run_json("trim", SPRING, "--free", "F", "--xdot", "v")
    if doc:
        ws = warnings_of(doc, "carried_point")
        check(len(ws) == 1 and ws[0]["subject"] == "start" and ws[0]["values"] == {"x": 1, "m": 2},
              "trim from the first point: x = 1 and m = 2 carried (%s)" % ws)
        check(abs(doc["trim"]["free"]["F"] - 2.0) < 1e-9, "and F = k x = 2 by hand")
    doc = run_json("trim", SPRING, "--free", "F", "--xdot", "v", "--set", "m=5")
    if doc:
        ws = warnings_of(doc, "carried_point")
        check(len(ws) == 1 and ws[0]["values"] == {"x": 1}, "--set m=5 overrides m: only x carried")
    doc = run_json("trim", SPRING, "--free", "F", "--xdot", "v", "--point", "start")
    if doc:
        check(warnings_of(doc, "carried_point") == [], "--point start chosen: nothing to warn")
    status, out, err = run("trim", SPRING, "--free", "F", "--xdot", "v")
    check("warning: the trim started from point start" in out and "x = 1, m = 2" in out,
          "text: the warning names the point and the values")
    doc = run_json("linearize", SPRING, "--free", "F", "--xdot", "v")
    if doc:
        check(len(warnings_of(doc, "carried_point")) == 1, "linearize --trim: the same warning")
    # Navion level trim: its first point sets u, w, theta, thrust, all free in `level` (initial
    # guesses only), so nothing is carried.
    doc = run_json("modes", NAVION, "--trim", "level", "--set", "V=176")
    if doc:
        check(warnings_of(doc, "carried_point") == [], "Navion level trim: nothing carried")


# ---- 5. explain does not claim an equilibrium ---------------------------------------------------

def test_explain():
    status, out, err = run("explain", NAVION, "--only", "X_u")
    check("(equilibrium)" not in out and "assumption" in out,
          "explain: der(x) = 0 is stated as the report's assumption, not as an equilibrium")


# ---- 6. the modes header names the axes' rotation and the angle of attack apart -----------------

def test_modes_header():
    # V = 120 ft/s needs a few degrees of alpha: body axes have rotation 0 at any alpha.
    doc = run_json("linearize", NAVION, "--trim", "level", "--set", "V=120")
    if not doc:
        return
    aoa = math.degrees(math.atan2(doc["point"]["w"], doc["point"]["u"]))
    check(abs(aoa) > 3, "premise: trimmed alpha %.3f deg is not small" % aoa)
    check(doc["axes_rotation"] == 0 and doc["alpha0"] == 0, "JSON, body axes: axes_rotation 0")
    stab = run_json("linearize", NAVION, "--trim", "level", "--set", "V=120", "--axes", "stability")
    if stab:
        check(abs(math.degrees(stab["axes_rotation"]) - aoa) < 1e-9 and
              stab["axes_rotation"] == stab["alpha0"], "JSON, stability: rotation = alpha")
    for axes, rot in (("body", 0.0), ("stability", aoa)):
        status, out, err = run("modes", NAVION, "--trim", "level", "--set", "V=120", "--axes", axes)
        m = re.search(r"^%s axes \(axes rotation from body axes (\S+) deg\); angle of attack "
                      r"atan2\(w, u\) = (\S+) deg$" % axes, out, re.M)
        check(m is not None and "alpha0" not in out, "modes text (%s): the header names both" % axes)
        if m:
            check(abs(float(m.group(1)) - rot) < 1e-5 * max(1, abs(rot)) and
                  abs(float(m.group(2)) - aoa) < 1e-5 * abs(aoa),
                  "%s: rotation %s deg (want %.6g), alpha %s deg (want %.6g)"
                  % (axes, m.group(1), rot, m.group(2), aoa))


# ---- 7. the text noise floor -----------------------------------------------------------------

def text_block(out, title):
    """The rows of a text matrix: {row name: [numbers]} and the column names."""
    lines = out.splitlines()
    start = lines.index(title)
    cols = lines[start + 1].split()
    rows = {}
    for line in lines[start + 2:]:
        if not line.strip():
            break
        parts = line.split()
        rows[parts[0]] = [float(v) for v in parts[1:]]
    return cols, rows


def shown(v, column):
    """What the documented rule prints: 0 below the floor, else v to 6 significant digits."""
    big = max(abs(c) for c in column)
    return 0.0 if abs(v) < NOISE_FLOOR * big else v


def test_noise_floor():
    doc = run_json("linearize", NAVION, "--point", "reference")
    status, out, err = run("linearize", NAVION, "--point", "reference")
    if not doc:
        return
    d = doc["derivatives"]
    big = max(abs(v) for v in d.values())
    noise = [k for k, v in d.items() if v != 0 and abs(v) < NOISE_FLOOR * big]
    check("M_u" in noise, "premise: JSON keeps M_u exact and below the floor (%.3g)" % d["M_u"])
    for name, v in d.items():
        m = re.search(r"^    %s\s+= (\S+)" % re.escape(name), out, re.M)
        if not m:
            check(False, "text lists %s" % name)
            continue
        t, want = float(m.group(1)), shown(v, d.values())
        if not check(abs(t - want) <= 1e-11 * abs(want) if want else t == 0.0,
                     "named derivative %s: text %s, rule gives %.12g" % (name, m.group(1), want)):
            break
    cols, rows = text_block(out, "A = (I - df/dxdot)^-1 df/dx")
    A, states = doc["A"], doc["states"]
    zeroed = bad = 0
    for j in range(len(states)):
        column = [A[i][j] for i in range(len(states))]
        for i, s in enumerate(states):
            want = shown(A[i][j], column)
            zeroed += want == 0 and A[i][j] != 0
            t = rows[s][j]
            bad += not (abs(t - want) <= 5e-6 * abs(want) if want else t == 0.0)
    check(bad == 0, "A in text follows the rule entry by entry (%d mismatches, %d zeroed)"
          % (bad, zeroed))
    check("-0 " not in out and " -0\n" not in out, "no -0 in the text report")
    status, out, err = run("linearize", NAVION, "--point", "reference")
    m = re.search(r"^    M_u\s+(\S+)\s+fx\[q\]\[u\]", out, re.M)
    check(m is not None and float(m.group(1)) == 0.0, "flight-derivative table: M_u printed as 0")


TESTS = {
    "not_equilibrium": test_not_equilibrium,
    "unused_parameter": test_unused_parameter,
    "carried_point": test_carried_point,
    "explain": test_explain,
    "modes_header": test_modes_header,
    "noise_floor": test_noise_floor,
}

if __name__ == "__main__":
    AEROLIN, SRC, BIN, name = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
    TESTS[name]()
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
