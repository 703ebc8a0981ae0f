#!/usr/bin/env python3
"""cli3_test.py - end-to-end tests of `aerolin trim` (also of named trim problems), `aerolin modes`, `aerolin linearize --trim/--axes` and `aerolin explain` on the bundled Navion.

Usage: cli3_test.py AEROLIN SOURCE_DIR TEST
Expected values are derived by hand from the model's equations (models/navion.aero) or taken from
NASA CR-96008 (tests/data/cr96008_navion.tsv); never from aerolin's own output.
"""
import json
import math
import os
import subprocess
import sys

NAVION = "models/navion.aero"
DEG = math.pi / 180

# NASA CR-96008 Section X (G. L. Teper, Aircraft Stability and Control Data, 1969), the Navion's
# roots as recomputed from Tables X-D/X-E; the same numbers Nelson quotes. Rows eig_* of
# tests/data/cr96008_navion.tsv (checked against the file below).
PUBLISHED_ROOTS = {
    "short period": ("eig_short_period", -2.5105, 2.5919),
    "phugoid": ("eig_phugoid", -0.0171, 0.2130),
    "roll subsidence": ("eig_roll", -8.4345, 0.0),
    "spiral": ("eig_spiral", -0.0088, 0.0),
    "Dutch roll": ("eig_dutch_roll", -0.4868, 2.3348),
}

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(*args, expect=0):
    """Runs aerolin with args in the source tree; returns (status, stdout, stderr)."""
    # The timeout is a hang guard, not a speed target.
    p = subprocess.run([AEROLIN] + list(args), cwd=SRC, capture_output=True, text=True, timeout=1200)
    label = "aerolin " + " ".join(args)
    if expect == "nonzero":
        check(p.returncode != 0, "%s fails (status %d)" % (label, p.returncode))
    elif expect is not None:
        if not check(p.returncode == expect, "%s exits %d (got %d)" % (label, expect, p.returncode)):
            sys.stdout.write(p.stdout[-2000:] + p.stderr[-2000:])
    return p.returncode, p.stdout, p.stderr


def run_json(*args):
    status, out, err = run(*args)
    try:
        return json.loads(out)
    except ValueError as e:
        check(False, "JSON of aerolin %s parses (%s)\n%s" % (" ".join(args), e, err))
        return None


def rel(a, b):
    return abs(a - b) / abs(b)


# ---- trim ----------------------------------------------------------------------------------

def level_flight_balance(pt, gamma=0.0):
    """Residuals of the Navion's steady-flight balance written in wind axes by hand from the
    model's force and moment definitions (Fx = T - D cos a + L sin a, Fz = -D sin a - L cos a,
    thrust along body x; q = 0, no alpha-dot): along the velocity T cos a - D - W sin g = 0,
    normal to it L + T sin a - W cos g = 0, and Cm = 0. Returned relative to the weight."""
    a = math.atan2(pt["w"], pt["u"])
    V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
    qS = 0.5 * pt["rho"] * V * V * pt["S"]
    dmach = V / pt["a_sound"] - pt["Mach0"]
    CL = pt["CL0"] + pt["CL_alpha"] * a + pt["CL_de"] * pt["de"] + pt["CL_M"] * dmach
    CD = pt["CD0"] + pt["CD_alpha"] * a + pt["CD_de"] * pt["de"] + pt["CD_M"] * dmach
    Cm = pt["Cm0"] + pt["Cm_alpha"] * a + pt["Cm_de"] * pt["de"] + pt["Cm_M"] * dmach
    W = pt["m"] * pt["g"]
    T = pt["thrust"]
    return ((T * math.cos(a) - qS * CD - W * math.sin(gamma)) / W,
            (qS * CL + T * math.sin(a) - W * math.cos(gamma)) / W, Cm)


def test_trim_level():
    doc = run_json("trim", NAVION, "--kind", "level", "--set", "V=176", "--format", "json")
    if not doc:
        return
    t, pt = doc["trim"], doc["point"]
    check(doc["schema"] == 4 and doc["model"] == "navion", "trim document schema 4 of navion")
    check(list(doc) == ["schema", "model", "point_name", "point", "trim", "warnings"],
          "trim document keys (docs/json.md): %s" % list(doc))
    check(t["status"] == 0 and t["status_name"] == "AEROLIN_OK" and t["kind"] == "level",
          "trim status ok (%s, %s)" % (t["status_name"], t["message"]))
    worst = max(abs(r) for r in t["residuals"].values())
    check(len(t["residuals"]) == len(t["free"]) and worst < 1e-8,
          "%d residuals, all below 1e-8 (worst %.3g)" % (len(t["residuals"]), worst))
    check(set(t["free"]) >= {"u", "w", "theta", "thrust", "de"}, "u w theta thrust de are free")
    check(t["iterations"] >= 1 and t["condition_number"] is not None and
          math.isfinite(t["condition_number"]), "iterations and a finite condition number")
    alpha = math.atan2(pt["w"], pt["u"])
    check(abs(alpha - pt["theta"]) < 1e-9,
          "wings level, gamma = 0: alpha %.6g deg = theta %.6g deg" % (alpha / DEG, pt["theta"] / DEG))
    V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
    check(abs(V - 176) < 1e-9, "V = 176 ft/s at the trim (%.12g)" % V)
    check(all(abs(pt[s]) < 1e-12 for s in ("v", "p", "q", "r", "phi")) and abs(pt["da"]) < 1e-12,
          "symmetric flight: v p q r phi da are 0")
    for name, r in zip(("drag = thrust", "lift = weight", "Cm = 0"), level_flight_balance(pt)):
        check(abs(r) < 1e-9, "hand balance %s (residual %.3g)" % (name, r))
    for k, v in t["free"].items():
        if not check(v == pt[k], "point holds the solved %s" % k):
            break

    # The same trim from a perturbed guess reaches the same point.
    far = run_json("trim", NAVION, "--kind", "level", "--set", "V=176", "--set", "u=140",
                   "--set", "w=15", "--set", "theta=0.2", "--set", "thrust=800", "--set", "de=-0.1",
                   "--format", "json")
    if far:
        check(far["trim"]["status"] == 0 and far["trim"]["initial"]["u"] == 140,
              "perturbed guess (u 140, w 15, theta 0.2, thrust 800, de -0.1) converges")
        diff = max(abs(far["point"][k] - pt[k]) / max(abs(pt[k]), 1.0) for k in t["free"])
        check(diff < 1e-9, "perturbed guess: same trim point (largest difference %.3g)" % diff)

    # Text form and a climb at 5 deg (a condition in degrees).
    status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=176")
    check("success" in out and "der(q)" in out, "text report names status and equations")
    climb = run_json("trim", NAVION, "--kind", "climb", "--set", "V=150", "--set", "gamma=5deg",
                     "--format", "json")
    if climb:
        cp = climb["point"]
        a = math.atan2(cp["w"], cp["u"])
        check(climb["trim"]["status"] == 0 and abs(cp["theta"] - a - 5 * DEG) < 1e-9,
              "climb: theta - alpha = gamma = 5 deg (%.9g deg)" % ((cp["theta"] - a) / DEG))
        res = level_flight_balance(cp, 5 * DEG)
        check(max(abs(r) for r in res) < 1e-9, "climb: hand balance (worst %.3g)" % max(map(abs, res)))


def test_trim_turn_pullup():
    turn = run_json("trim", NAVION, "--kind", "turn", "--set", "V=176", "--set", "bank=30deg",
                    "--format", "json")
    if turn:
        pt = turn["point"]
        check(turn["trim"]["status"] == 0 and abs(pt["phi"] - 30 * DEG) < 1e-12,
              "turn: converged with phi fixed at 30 deg")
        # psi dot from the body rates (3-2-1 Euler kinematics).
        psidot = (pt["q"] * math.sin(pt["phi"]) + pt["r"] * math.cos(pt["phi"])) / math.cos(pt["theta"])
        # The level coordinated turn by hand, in wind axes (beta = 0, gamma = 0): the force normal
        # to the path in the plane of symmetry N = L + T sin(a) and the side force Y, banked by the
        # wind-axis bank mu (sin mu = sin phi cos theta at beta = gamma = 0), carry the weight and
        # the centripetal force: N cos mu - Y sin mu = W, N sin mu + Y cos mu = m V psidot.
        # Coefficients as models/navion.aero defines them (rates in stability axes).
        a = math.atan2(pt["w"], pt["u"])
        V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
        qS = 0.5 * pt["rho"] * V * V * pt["S"]
        dmach = V / pt["a_sound"] - pt["Mach0"]
        phat = (pt["p"] * math.cos(a) + pt["r"] * math.sin(a)) * pt["b"] / (2 * V)
        rhat = (pt["r"] * math.cos(a) - pt["p"] * math.sin(a)) * pt["b"] / (2 * V)
        CL = (pt["CL0"] + pt["CL_alpha"] * a + pt["CL_de"] * pt["de"] +
              pt["CL_q"] * pt["q"] * pt["cbar"] / (2 * V) + pt["CL_M"] * dmach)
        CY = (pt["CY_beta"] * math.asin(pt["v"] / V) + pt["CY_p"] * phat + pt["CY_r"] * rhat +
              pt["CY_da"] * pt["da"] + pt["CY_dr"] * pt["dr"])
        N, Y = qS * CL + pt["thrust"] * math.sin(a), qS * CY
        mu = math.asin(math.sin(pt["phi"]) * math.cos(pt["theta"]))
        W = pt["m"] * pt["g"]
        check(abs(N * math.cos(mu) - Y * math.sin(mu) - W) < 1e-9 * W,
              "turn: the banked lift and side force carry the weight")
        want = (N * math.sin(mu) + Y * math.cos(mu)) / (pt["m"] * V)
        check(rel(psidot, want) < 1e-9, "turn rate %.9g rad/s = centripetal force / (m V) = %.9g"
              % (psidot, want))
        # The textbook g tan(phi) / V leaves out the side force of the rudder that coordinates it.
        check(rel(psidot, pt["g"] * math.tan(30 * DEG) / 176) < 0.02, "turn rate near g tan(phi)/V")
        check(abs(turn["trim"]["residuals"]["beta"]) < 1e-9, "turn: coordinated (beta = 0)")
    pull = run_json("trim", NAVION, "--kind", "pullup", "--set", "V=176", "--set", "n=2",
                    "--format", "json")
    if pull:
        pt = pull["point"]
        # n = cos(gamma) + V q / g at gamma = 0: q = g (n - 1) / V.
        q = pt["g"] * (2 - 1) / 176
        check(pull["trim"]["status"] == 0 and abs(pt["q"] - q) < 1e-12,
              "pull-up at n = 2: q = g (n - 1)/V = %.9g (%.9g)" % (q, pt["q"]))


def test_trim_general():
    # Longitudinal equilibrium written out: free u w theta thrust de; der(u w q) = 0, V = 160,
    # flight-path angle 0 through the output gamma.
    doc = run_json("trim", NAVION, "--free", "u", "--free", "w", "--free", "theta", "--free",
                   "thrust[0,]", "--free", "de[-0.5,0.5]", "--xdot", "u", "--xdot", "w=0",
                   "--xdot", "q", "--target", "V=160", "--target", "gamma=0", "--format", "json")
    if doc:
        pt = doc["point"]
        check(doc["trim"]["kind"] == "general" and doc["trim"]["status"] == 0,
              "general form converges (%s)" % doc["trim"]["message"])
        res = level_flight_balance(pt)
        check(abs(math.hypot(pt["u"], pt["w"]) - 160) < 1e-9 and max(map(abs, res)) < 1e-9,
              "general form: V = 160 and the hand balance holds")


# ---- modes ---------------------------------------------------------------------------------

def published_from_tsv():
    rows = {}
    with open(os.path.join(SRC, "tests/data/cr96008_navion.tsv")) as f:
        for line in f:
            if line.startswith("#"):
                continue
            cols = line.rstrip("\n").split("\t")
            if len(cols) > 2 and cols[1].startswith("eig_"):
                rows[cols[1]] = cols[2]
    return rows


def check_published(modes, label):
    rows = published_from_tsv()
    names = [m["name"] for m in modes]
    check(len(modes) == 5 and sorted(names) == sorted(PUBLISHED_ROOTS) and
          all(m["named"] for m in modes), "%s: the five classical modes, once each (%s)" % (label, names))
    for name, (row, re, im) in PUBLISHED_ROOTS.items():
        text = "%.4f +/- %.4fi" % (re, im) if im else "%.4f" % re
        check(rows.get(row) == text, "carried %s root %s is the TSV's (%s)" % (name, text, rows.get(row)))
        got = [m for m in modes if m["name"] == name]
        if not got:
            continue
        m = got[0]
        if im:
            wn, zeta = math.hypot(re, im), -re / math.hypot(re, im)
            check(rel(m["wn"], wn) <= 0.02 and rel(m["zeta"], zeta) <= 0.02 and
                  m["period"] is not None and abs(m["period"] - 2 * math.pi / m["im"]) < 1e-12,
                  "%s: %s %.4f+-%.4fi wn %.4f (published %.4f) zeta %.4f (%.4f)"
                  % (label, name, m["re"], m["im"], m["wn"], wn, m["zeta"], zeta))
        else:
            check(m["im"] == 0 and rel(-m["re"], -re) <= 0.02 and m["period"] is None,
                  "%s: %s 1/T %.5f (published %.5f)" % (label, name, -m["re"], -re))
        if m["re"] < 0:
            check(abs(m["t_half"] - math.log(2) / -m["re"]) < 1e-9 * m["t_half"] and
                  m["t_double"] is None and abs(m["tau"] * -m["re"] - 1) < 1e-12,
                  "%s: %s t_half = ln2/|re|, tau = 1/|re|" % (label, name))
        ev = m["eigenvector"]
        ref = "theta" if name in ("short period", "phugoid") else "phi"
        check(m["reference"] == ref and abs(ev[ref]["magnitude"] - 1) < 1e-12 and
              abs(ev[ref]["phase_deg"]) < 1e-9,
              "%s: %s eigenvector normalised to %s" % (label, name, ref))


def test_modes():
    doc = run_json("modes", NAVION, "--trim", "level", "--set", "V=176", "--format", "json")
    if doc:
        check(doc["schema"] == 4 and doc["trim"]["status"] == 0 and doc["modes_system"] == "full",
              "modes JSON: schema 4, trimmed, full system")
        check_published(doc["modes"], "trim V=176, full 8x8")
    status, out, err = run("modes", NAVION, "--trim", "level", "--set", "V=176")
    check(all(n in out for n in PUBLISHED_ROOTS) and "Damping" in out and "Frequency" in out,
          "text: a damp-style table with the five names")
    status, out, err = run("modes", NAVION, "--trim", "level", "--set", "V=176", "--vectors",
                           "--subsystem", "longitudinal")
    check("short period" in out and "phugoid" in out and "Dutch roll" not in out and
          "eigenvector relative to theta" in out, "--subsystem longitudinal --vectors")
    lat = run_json("modes", NAVION, "--trim", "level", "--set", "V=176", "--subsystem", "lateral",
                   "--format", "json")
    if lat:
        check(lat["modes_system"] == "lateral" and
              sorted(m["name"] for m in lat["modes"]) == ["Dutch roll", "roll subsidence", "spiral"],
              "lateral 4x4: Dutch roll, roll subsidence, spiral")


# ---- axes ----------------------------------------------------------------------------------

def test_axes():
    body = run_json("linearize", NAVION, "--trim", "level", "--set", "V=120", "--format", "json")
    stab = run_json("linearize", NAVION, "--trim", "level", "--set", "V=120", "--axes",
                    "stability", "--format", "json")
    if not body or not stab:
        return
    a0 = math.atan2(body["point"]["w"], body["point"]["u"])
    check(body["axes"] == "body" and body["alpha0"] == 0 and stab["axes"] == "stability",
          "axes keys")
    check(abs(a0) > 3 * DEG and abs(stab["alpha0"] - a0) < 1e-12,
          "trimmed at V = 120: alpha0 = %.4f deg, reported %.4f" % (a0 / DEG, stab["alpha0"] / DEG))
    check(abs(stab["point"]["u"] - 120) < 1e-9 and abs(stab["point"]["w"]) < 1e-9,
          "stability axes: u_s = V, w_s = 0")
    key = lambda m: (m["re"], m["im"])
    eb, es = sorted(map(key, body["modes"])), sorted(map(key, stab["modes"]))
    worst = max(math.hypot(b[0] - s[0], b[1] - s[1]) / math.hypot(*b) for b, s in zip(eb, es))
    check(len(eb) == len(es) == 5 and worst < 1e-9,
          "the same eigenvalues in both axes (largest relative difference %.3g)" % worst)
    db, ds = body["derivatives"], stab["derivatives"]
    check(rel(ds["X_w"], db["X_w"]) > 0.05, "X_w differs: body %.6g, stability %.6g" % (db["X_w"], ds["X_w"]))
    # u_s = c u + s w, w_s = -s u + c w: X_w(stab) = d(du_s/dt)/dw_s
    #   = -c s X_u + c^2 X_w - s^2 Z_u + c s Z_w   (body-axis derivatives, c = cos a0, s = sin a0)
    c, s = math.cos(a0), math.sin(a0)
    want = -c * s * db["X_u"] + c * c * db["X_w"] - s * s * db["Z_u"] + c * s * db["Z_w"]
    check(rel(ds["X_w"], want) < 1e-9, "stability X_w = rotation of the body derivatives (%.9g, %.9g)"
          % (ds["X_w"], want))
    check(stab["flight_derivatives"]["X_w"] == ds["X_w"] and
          body["flight_derivatives"]["X_w"] == db["X_w"], "flight_derivatives agree with derivatives")
    A = stab["A"]
    iu, iw = stab["states"].index("u"), stab["states"].index("w")
    check(A[iu][iw] == ds["X_w"], "A[u][w] is X_w (no X_wdot in the Navion)")


# ---- linearize JSON --------------------------------------------------------------------------

SCHEMA1 = ["schema", "model", "point_name", "states", "inputs", "outputs", "parameters",
           "state_units", "input_units", "output_units", "parameter_units", "point", "xdot", "y",
           "A", "B", "C", "D", "derivatives", "derivative_units"]
ADDED = ["axes", "alpha0", "flight_derivatives", "trim", "modes_system", "modes"]  # schema 2
ADDED3 = ["axes_rotation", "warnings"]                                             # schema 3
ADDED4 = ["flight_derivative_names"]                                               # schema 4


def test_linearize_json():
    doc = run_json("linearize", NAVION, "--point", "reference", "--format", "json")
    if doc:
        check(list(doc) == SCHEMA1 + ADDED + ADDED3 + ADDED4,
              "schema 4 keys in order: %s" % list(doc)[len(SCHEMA1):])
        # schema 4: identifier keys (Octave's jsondecode keeps them), the names beside them
        fd, names = doc["flight_derivatives"], doc["flight_derivative_names"]
        check(list(names) == list(fd) and names["Lp_beta"] == "L'_beta" and names["X_u"] == "X_u"
              and all(k.replace("_", "").isalnum() and k[0].isalpha() for k in fd)
              and names["Np_dr"] == "N'_dr", "flight derivative keys are identifiers (Lp_beta)")
        check(doc["schema"] == 4 and doc["trim"] is None and doc["point_name"] == "reference" and
              len(doc["modes"]) == 5, "at a point: trim null, five modes")
        check(rel(doc["flight_derivatives"]["X_u"], -0.0451) < 0.005,
              "X_u at the reference is CR-96008's -0.0451 (%.5g)" % doc["flight_derivatives"]["X_u"])
    doc = run_json("linearize", NAVION, "--trim", "level", "--set", "V=176", "--set", "m=95",
                   "--cond", "gamma=0", "--format", "json")
    if doc:
        t = doc["trim"]
        check(t is not None and list(t)[:5] == ["kind", "status", "status_name", "message", "condition"]
              and t["kind"] == "level" and t["status"] == 0, "trim object in the linearize JSON")
        check(t["condition"] == {"V": 176, "gamma": 0}, "conditions V (from --set) and gamma (--cond)")
        check(doc["point"]["m"] == 95, "--set m=95 with --trim sets the parameter m")
        res = level_flight_balance(doc["point"])
        check(max(map(abs, res)) < 1e-9, "trimmed at m = 95: hand balance holds")
        check(all(k in t for k in ("free", "residuals", "iterations", "condition_number")),
              "trim: free, residuals, iterations, condition_number")


# ---- failures and help -------------------------------------------------------------------------

def test_failures():
    # Level flight at 176 ft/s needs about 336 lbf: capped at 100 lbf the drag cannot be balanced.
    status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=176", "--free",
                           "thrust[0,100]", "--format", "json", expect=1)
    check("did not vanish" in err and "der(" in err and "thrust" in err,
          "unreachable trim: the message names the equation and the variable at its bound")
    try:
        t = json.loads(out)["trim"]
        check(t["status"] != 0 and t["at_bound"] == ["thrust"] and t["free"]["thrust"] == 100,
              "failed trim: JSON report with status %s, thrust at its bound" % t["status_name"])
    except (ValueError, KeyError):
        check(False, "failed trim still prints its JSON report")
    status, out, err = run("trim", NAVION, "--kind", "loop", "--set", "V=176", expect=2)
    check("loop" in err, "unknown --kind is named")
    status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=176", "--free", "nosuch",
                           expect=2)
    check("nosuch" in err, "unknown name in --free is named")
    status, out, err = run("trim", NAVION, "--free", "theta", "--xdot", "u", "--xdot", "q",
                           expect=2)
    check("2 equations" in err, "more equations than free variables")
    run("trim", NAVION, "--kind", "level", expect=2)                       # no V
    run("trim", NAVION, "--set", "V=176", expect=2)                        # nothing to trim
    run("trim", NAVION, "--kind", "general", "--set", "V=176", expect=2)   # condition, no kind
    run("trim", NAVION, "--kind", "level", "--cond", "speed=3", expect=2)  # unknown condition
    run("trim", NAVION, "--kind", "level", "--set", "V=fast", expect=2)    # malformed value
    run("linearize", NAVION, "--axes", "wind", expect=2)
    run("linearize", NAVION, "--cond", "V=176", expect=2)                  # a condition, no trim
    run("modes", NAVION, "--subsystem", "vertical", expect=2)
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--axes", "body", expect=2)


def test_help():
    status, out, err = run("--help")
    check(all(c in out for c in ("trim", "modes", "explain", "linearize")), "main help lists commands")
    for cmd in ("gen", "linearize", "trim", "modes", "check", "explain"):
        status, out, err = run(cmd, "--help")
        check(out.startswith("usage: aerolin " + cmd), "%s --help" % cmd)
    status, out, err = run("linearize", "--help")
    check("--cond" in out and "--axes" in out and "condition" in out, "linearize help explains --set/--cond")


def test_explain():
    status, out, err = run("explain", NAVION, "--only", "X_u,M_q")
    check("X_u" in out and "M_q" in out and "M_w " not in out, "explain --only X_u,M_q")
    status, out, err = run("explain", NAVION, "--only", "X_u", "--format", "markdown")
    check("$$" in out, "explain --format markdown has display math")
    run("explain", NAVION, "--format", "pdf", expect=2)
    run("explain", NAVION, "--only", "X_nosuch", expect="nonzero")



def test_trim_b747():
    """Every bundled model trims from its default guess and from a perturbed one: the 747 at 278 ft/s."""
    b747 = "models/b747_fc2.aero"
    base = run_json("trim", b747, "--kind", "level", "--set", "V=278", "--format", "json")
    far = run_json("trim", b747, "--kind", "level", "--set", "V=278", "--set", "u=240",
                   "--set", "w=0", "--set", "theta=0", "--set", "thrust=0", "--set", "de=0.2",
                   "--format", "json")
    if not base or not far:
        return
    for label, doc in (("default guess", base), ("perturbed guess", far)):
        t, pt = doc["trim"], doc["point"]
        check(t["status"] == 0, "747 %s: trim converges (%s)" % (label, t["message"]))
        worst = max(abs(r) for r in t["residuals"].values())
        check(worst < 1e-8, "747 %s: residuals below 1e-8 (worst %.3g)" % (label, worst))
        V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
        alpha = math.atan2(pt["w"], pt["u"])
        check(abs(V - 278) < 1e-9 and abs(alpha - pt["theta"]) < 1e-9,
              "747 %s: V = 278 ft/s and alpha = theta (%.6g deg)" % (label, alpha / DEG))
    diff = max(abs(far["point"][k] - base["point"][k]) / max(abs(base["point"][k]), 1.0)
               for k in base["trim"]["free"])
    check(diff < 1e-9, "747: both guesses reach the same trim (largest difference %.3g)" % diff)
    # Near the report's condition (alpha0 = 5.7 deg at 278 ft/s) the trimmed alpha is close to it.
    alpha = math.atan2(base["point"]["w"], base["point"]["u"]) / DEG
    check(abs(alpha - 5.7) < 0.5, "747 trimmed alpha %.3f deg is near the report's 5.7 deg" % alpha)
    modes = run_json("modes", b747, "--trim", "level", "--set", "V=278", "--format", "json")
    if modes:
        names = sorted(m["name"] for m in modes["modes"])
        want = ["Dutch roll", "phugoid", "roll subsidence", "short period", "spiral"]
        check(all(n in names for n in want), "747 trimmed: the five modes are named (%s)" % names)

# ---- named trim problems (the model file's `trim NAME { ... }`) --------------------------------

def test_trim_problem():
    # models/navion.aero declares `trim cruise { kind = level, V = 176 }`: the same problem as
    # the command line's --kind level --set V=176, so the same point.
    named = run_json("trim", NAVION, "--problem", "cruise", "--format", "json")
    direct = run_json("trim", NAVION, "--kind", "level", "--set", "V=176", "--format", "json")
    if named and direct:
        t = named["trim"]
        check(t["status"] == 0 and t["kind"] == "level" and t["problem"] == "cruise" and
              t["condition"] == {"V": 176}, "--problem cruise: level trim at V = 176, named cruise")
        check(direct["trim"]["problem"] is None, "a command-line trim names no problem")
        check(set(t["free"]) == set(direct["trim"]["free"]), "the same free variables")
        diff = max(abs(named["point"][k] - direct["point"][k]) / max(abs(direct["point"][k]), 1.0)
                   for k in direct["point"])
        check(diff < 1e-12, "--problem cruise reaches the --kind level point (largest difference %.3g)"
              % diff)
        res = level_flight_balance(named["point"])
        check(max(map(abs, res)) < 1e-9, "cruise: hand balance holds (worst %.3g)" % max(map(abs, res)))
        check(t["warnings"] == [], "navion has no tables: no warnings")
    # A condition given on the command line overrides the problem's.
    slow = run_json("trim", NAVION, "--problem", "cruise", "--set", "V=150", "--format", "json")
    if slow:
        pt = slow["point"]
        check(slow["trim"]["condition"]["V"] == 150 and
              abs(math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2) - 150) < 1e-9,
              "--problem cruise --set V=150 trims at 150 ft/s")
    status, out, err = run("trim", NAVION, "--problem", "cruise")
    check(out.startswith("trim problem cruise: level (V = 176) of model navion: success"),
          "text report names the problem: " + out.split("\n")[0])
    lin = run_json("linearize", NAVION, "--trim-problem", "cruise", "--format", "json")
    if lin:
        check(lin["trim"]["problem"] == "cruise" and len(lin["modes"]) == 5,
              "linearize --trim-problem cruise: trimmed, five modes")
    status, out, err = run("modes", NAVION, "--trim-problem", "cruise")
    check(out.startswith("trim cruise: level of model navion") and "Dutch roll" in out,
          "modes --trim-problem cruise")
    # models/b747_fc2.aero: `trim approach { kind = level, V = 278 }`.
    b747 = run_json("trim", "models/b747_fc2.aero", "--problem", "approach", "--format", "json")
    if b747:
        pt = b747["point"]
        V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
        check(b747["trim"]["status"] == 0 and abs(V - 278) < 1e-9 and
              abs(math.atan2(pt["w"], pt["u"]) - pt["theta"]) < 1e-9,
              "747 --problem approach: level at V = 278 ft/s")
    status, out, err = run("trim", NAVION, "--problem", "landing", expect=2)
    check("landing" in err and "cruise" in err, "unknown problem: named, with the ones there are")
    run("trim", NAVION, "--problem", "cruise", "--kind", "level", expect=2)
    run("trim", NAVION, "--problem", "cruise", "--cond", "bank=0.3", expect=2)  # not a turn

    # The general form, in a copy of the Navion: the command line's general trim of test_trim_general
    # written in the model file, plus a climb with a parameter value and a pull-up.
    import tempfile
    with open(os.path.join(SRC, NAVION)) as f:
        text = f.read()
    text += ("\ntrim written {\n"
             "    free = [u, w, theta, thrust(0,), de(-0.5, 0.5)],\n"
             "    zero = [der(u), der(w), der(q)],\n"
             "    V = 160, gamma = 0,\n"
             "}\n"
             "trim heavy_climb { kind = climb, V = 150, gamma = 2*pi/180, m = 95 }\n"
             "trim pull { kind = pullup, V = 176, n = 2 }\n")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "navion_trims.aero")
        with open(path, "w") as f:
            f.write(text)
        doc = run_json("trim", path, "--problem", "written", "--format", "json")
        if doc:
            pt, t = doc["point"], doc["trim"]
            check(t["kind"] == "general" and t["status"] == 0 and t["problem"] == "written",
                  "general problem from the model file converges (%s)" % t["message"])
            check(abs(math.hypot(pt["u"], pt["w"]) - 160) < 1e-9 and
                  max(map(abs, level_flight_balance(pt))) < 1e-9,
                  "general problem: V = 160 and the hand balance holds")
            check(set(t["targets"]) == {"der(u)", "der(w)", "der(q)", "V", "gamma"} and
                  t["targets"]["V"] == 160, "general problem: its five equations")
        climb = run_json("trim", path, "--problem", "heavy_climb", "--format", "json")
        if climb:
            cp = climb["point"]
            check(cp["m"] == 95 and abs(cp["theta"] - math.atan2(cp["w"], cp["u"]) - 2 * DEG) < 1e-9
                  and max(map(abs, level_flight_balance(cp, 2 * DEG))) < 1e-9,
                  "climb problem: m = 95 from the problem, gamma = 2 deg, hand balance")
        pull = run_json("trim", path, "--problem", "pull", "--format", "json")
        if pull:
            q = pull["point"]["g"] * (2 - 1) / 176
            check(pull["trim"]["status"] == 0 and abs(pull["point"]["q"] - q) < 1e-12,
                  "pull-up problem at n = 2: q = g (n - 1)/V")


def test_trim_breakpoint():
    # tests/tables/tables_plane.aero with w = 0 and de = 0 held: alpha = 0 and de = 0 lie on
    # breakpoints of the linear tables CL(ALPHA, DE), CM(ALPHA, DE) and CMQ(ALPHA) (CD is cubic).
    # Free u, theta, thrust with der(u) = der(w) = 0 and gamma = 0 (so theta = 0): by hand,
    # lift = weight with CL(0, 0) = 0.3 gives V^2 = 2 m g / (rho S 0.3), and thrust = drag
    # = m g CD(0) / CL(0, 0) with CD(0) = 0.03 (the table's breakpoint value).
    plane = "tests/tables/tables_plane.aero"
    args = ["trim", plane, "--free", "u", "--free", "theta", "--free", "thrust", "--xdot", "u",
            "--xdot", "w", "--target", "gamma=0", "--set", "w=0", "--set", "de=0", "--set", "u=150"]
    doc = run_json(*(args + ["--format", "json"]))
    if not doc:
        return
    pt, t = doc["point"], doc["trim"]
    m, g, rho, S = 85.4, 32.174, 0.002378, 184.0
    check(t["status"] == 0 and rel(pt["u"], math.sqrt(2 * m * g / (rho * S * 0.3))) < 1e-12 and
          rel(pt["thrust"], m * g * 0.03 / 0.3) < 1e-12 and abs(pt["theta"]) < 1e-12,
          "trim on the breakpoints: u = %.12g, thrust = %.12g by hand" % (pt["u"], pt["thrust"]))
    want = ["argument %d of table %s lies on breakpoint 0 (linear table: derivative jumps here)"
            % (arg, table) for table, arg in (("CL", 1), ("CL", 2), ("CM", 1), ("CM", 2), ("CMQ", 1))]
    check(sorted(t["warnings"]) == sorted(want), "JSON warnings name the five arguments: %s"
          % t["warnings"])
    status, out, err = run(*args)
    check(all("  warning: " + w + "\n" in out for w in want), "text report warns likewise")
    off = run_json("trim", plane, "--kind", "level", "--set", "V=176", "--format", "json")
    if off:
        pt = off["point"]
        a = math.atan2(pt["w"], pt["u"]) / DEG
        check(off["trim"]["status"] == 0 and off["trim"]["warnings"] == [] and
              abs(pt["de"] / DEG - round(pt["de"] / DEG / 10) * 10) > 1e-6 and
              abs(a - round(a / 5) * 5) > 1e-6, "level trim off the breakpoints: no warnings")


# ---- trims that never lie (issue 8) ----------------------------------------------------------

def test_trim_domain():
    # A 90 deg bank needs an infinite turn rate: the guess q = g tan(90 deg) / V ~ 3e15 used to make
    # the equation scales so large that a point with der(w) ~ 1.2e4 ft/s^2 passed as trimmed.
    for cmd in ("trim", "modes", "linearize"):
        kind = "--kind" if cmd == "trim" else "--trim"
        status, out, err = run(cmd, NAVION, kind, "turn", "--set", "V=176", "--set", "bank=90deg",
                               expect=2)
        check("bank" in err and "90" in err and out == "",
              "%s: bank = 90 deg refused before any iteration, naming bank (stdout %r)"
              % (cmd, out[:60]))
    for args, name in ((["--kind", "turn", "--set", "bank=-1.5707963267948966"], "bank"),
                       (["--kind", "turn", "--set", "bank=120deg"], "bank"),
                       (["--kind", "level", "--set", "gamma=90deg"], "gamma"),
                       (["--kind", "pullup", "--set", "n=2", "--set", "gamma=-91deg"], "gamma"),
                       (["--kind", "level", "--set", "V=0"], "V"),
                       (["--kind", "level", "--set", "V=-50"], "V"),
                       (["--kind", "turn", "--set", "turn_rate=1e300"], "turn_rate"),
                       (["--kind", "level", "--set", "rho=0"], "rho")):
        if "V=" not in " ".join(args):
            args = args + ["--set", "V=176"]
        status, out, err = run("trim", NAVION, *args, expect=2)
        check((name + " = ") in err, "trim %s: refused naming %s (%s)" % (" ".join(args), name,
                                                                        err.strip()[:160]))
    # Just inside the domain the trim runs; whatever it reports, a success must be an equilibrium.
    doc = run_json("trim", NAVION, "--kind", "turn", "--set", "V=176", "--set", "bank=60deg",
                   "--format", "json")
    if doc:
        t = doc["trim"]
        tols = t.get("tolerances", {})
        check(t["status"] == 0 and set(tols) == set(t["residuals"]) and
              all(abs(t["residuals"][k]) <= tols[k] for k in t["residuals"]),
              "bank 60 deg: converged, every residual within its tolerance")
        units = t.get("units", {})
        check(units.get("der(w)") == "ft/s^2" and units.get("der(q)") == "rad/s^2" and
              tols.get("der(w)") == 1e-6, "JSON: tolerances and units per equation")
    doc = run_json("trim", NAVION, "--kind", "level", "--set", "V=176", "--tolerance",
                   "der(w)=2.5e-3", "--format", "json")
    check(doc is not None and doc["trim"].get("tolerances", {}).get("der(w)") == 2.5e-3,
          "--tolerance der(w)=2.5e-3 sets that equation's tolerance")
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--tolerance", "der(zz)=1", expect=2)
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--tolerance", "der(w)=0x1", expect=2)


def test_trim_failed_analysis():
    # Level flight at 176 ft/s needs about 336 lbf of thrust: capped at 100 lbf no equilibrium
    # exists. The trim fails, and neither linearize nor modes analyses the point (no table,
    # exit 1); the message gives the residual, its unit and the tolerances. In JSON, stdout
    # holds the trim document `aerolin trim --format json` prints (issue 9), never A or modes.
    cap = ["--trim", "level", "--set", "V=176", "--free", "thrust[0,100]"]
    for cmd in ("modes", "linearize"):
        for fmt in ("text", "json"):
            status, out, err = run(cmd, NAVION, *(cap + ["--format", fmt]), expect=1)
            check("did not vanish" in err and "tolerance" in err and "ft/s^2" in err,
                  "%s --trim (%s) after a failed trim: the failure on stderr" % (cmd, fmt))
            if fmt == "text":
                check(out == "", "%s --trim (text) after a failed trim: nothing on stdout" % cmd)
                continue
            try:
                doc = json.loads(out)
                check(list(doc) == ["schema", "model", "point_name", "point", "trim", "warnings"]
                      and doc["trim"]["status"] != 0 and doc["trim"]["at_bound"] == ["thrust"],
                      "%s --trim (json) after a failed trim: the trim document, thrust at its "
                      "bound" % cmd)
            except (ValueError, KeyError) as e:
                check(False, "%s --trim (json) after a failed trim prints the trim document (%s)"
                      % (cmd, e))
    # trim itself still prints the failed report (JSON with the status), exit 1
    status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=176", "--free",
                           "thrust[0,100]", "--format", "json", expect=1)
    try:
        t = json.loads(out)["trim"]
        worst = max(abs(t["residuals"][k]) / t["tolerances"][k] for k in t["residuals"])
        check(t["status"] != 0 and worst > 1, "failed trim's JSON: status %s, a residual %.3g "
              "times its tolerance" % (t["status_name"], worst))
    except (ValueError, KeyError) as e:
        check(False, "failed trim prints its JSON report with tolerances (%s)" % e)


def test_numbers():
    # One strict decimal grammar for every number on the command line.
    for opt, val in (("--set", "m=0x10"), ("--set", "de=0x0"), ("--set", "m=inf"),
                     ("--set", "m=nan"), ("--set", "m=16abc"), ("--set", "V=0x10")):
        status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=176", opt, val,
                               expect=2)
        check("0x10" not in val or "0x10" in err, "%s %s refused: %s" % (opt, val, err.strip()[:120]))
    status, out, err = run("linearize", NAVION, "--set", "m=1e400", expect=2)
    check("out of range" in err, "--set m=1e400 refused as out of range: %s" % err.strip()[:120])
    status, out, err = run("trim", NAVION, "--kind", "level", "--set", "V=1e400", expect=2)
    check("out of range" in err, "--set V=1e400 (a condition) refused as out of range")
    doc = run_json("linearize", NAVION, "--set", "de=1e-400", "--format", "json")
    check(doc is not None and doc["point"]["de"] == 0.0, "--set de=1e-400 is accepted as 0")
    doc = run_json("linearize", NAVION, "--set", "de=1e-310", "--format", "json")
    check(doc is not None and 0 < doc["point"]["de"] < 2.3e-308,
          "--set de=1e-310 is accepted as a denormal")
    doc = run_json("linearize", NAVION, "--set", "m=+95.", "--format", "json")
    check(doc is not None and doc["point"]["m"] == 95, "--set m=+95. is 95")
    # trim conditions, bounds, --xdot and --target values: the same grammar
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--set", "gamma=0x1", expect=2)
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--free", "thrust[0x0,]", expect=2)
    run("trim", NAVION, "--kind", "level", "--set", "V=176", "--free", "thrust[0,1e999]", expect=2)
    run("trim", NAVION, "--free", "theta", "--xdot", "q=0x0", expect=2)
    run("trim", NAVION, "--free", "theta", "--target", "gamma=inf", expect=2)
    # the deg suffix keeps working, also after an exponent
    doc = run_json("trim", NAVION, "--kind", "turn", "--set", "V=176", "--set", "bank=3e1deg",
                   "--format", "json")
    check(doc is not None and doc["trim"]["status"] == 0 and
          abs(doc["trim"]["condition"]["bank"] - 30 * DEG) < 1e-15, "bank=3e1deg is 30 deg")


TESTS = {
    "trim_level": test_trim_level,
    "trim_b747": test_trim_b747,
    "trim_turn_pullup": test_trim_turn_pullup,
    "trim_general": test_trim_general,
    "modes": test_modes,
    "axes": test_axes,
    "linearize_json": test_linearize_json,
    "failures": test_failures,
    "help": test_help,
    "explain": test_explain,
    "trim_problem": test_trim_problem,
    "trim_breakpoint": test_trim_breakpoint,
    "trim_domain": test_trim_domain,
    "trim_failed_analysis": test_trim_failed_analysis,
    "numbers": test_numbers,
}

if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[3] not in TESTS:
        sys.exit("usage: cli3_test.py AEROLIN SOURCE_DIR {%s}" % ",".join(TESTS))
    AEROLIN, SRC = sys.argv[1], sys.argv[2]
    TESTS[sys.argv[3]]()
    print("%s: %d failed" % (sys.argv[3], len(failures)))
    sys.exit(1 if failures else 0)
