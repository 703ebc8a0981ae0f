#!/usr/bin/env python3
"""f16_test.py - the bundled F-16 (models/f16.aero) end to end: atmosphere, level trims across speed and altitude, the derivative check on and off breakpoints, modes.

Usage: f16_test.py AEROLIN SOURCE_DIR TEST

Expected values come from published data (the 1976 US Standard Atmosphere tables, NASA's DAVE-ML
atmosphere check cases, Stevens & Lewis's F-16 trim tables) or are worked here by hand: the force and
moment balance of a trim is recomputed from the NASA DAVE-ML files themselves (read below with the
Python standard library, independently of aerolin's importer), never taken from aerolin's output.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

F16 = "models/f16.aero"
DML_DIR = "tests/data/daveml"
DEG = math.pi / 180
FT = 0.3048                # m, exact
LBF = 4.4482216152605      # N, exact
SLUG = LBF / FT            # kg

passed = 0
failures = []


def check(ok, what):
    global passed
    print(("ok   " if ok else "FAIL ") + what)
    if ok:
        passed += 1
    else:
        failures.append(what)
    return ok


def run(*args):
    # The timeout is a hang guard, not a speed target.
    p = subprocess.run([AEROLIN] + list(args), cwd=SRC, capture_output=True, text=True, timeout=1500)
    return p.returncode, p.stdout, p.stderr


def run_json(*args):
    status, out, err = run(*args)
    try:
        return status, json.loads(out)
    except ValueError as e:
        check(False, "JSON of aerolin %s parses (%s)\n%s" % (" ".join(args[:2]), e, err[-2000:]))
        return status, None


# ---- the NASA files, read independently of aerolin ------------------------------------------

DAVE = "{http://daveml.org/2010/DAVEML}"


def numbers(el):
    """The numbers of an element's text (comments inside it dropped)."""
    return [float(x) for x in re.split(r"[,\s]+", "".join(el.itertext()).strip()) if x]


class DaveTables:
    """The gridded tables of a DAVE-ML file, looked up as the file prescribes: multilinear, each
    argument limited to its independentVarRef min/max (every F-16 table has
    extrapolate="neither"), data with the last breakpoint set varying fastest."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        bps = {b.get("bpID"): numbers(b.find(DAVE + "bpVals")) for b in root.iter(DAVE + "breakpointDef")}
        grids = {}
        for g in root.iter(DAVE + "griddedTableDef"):
            refs = [r.get("bpID") for r in g.find(DAVE + "breakpointRefs")]
            grids[g.get("gtID")] = ([bps[r] for r in refs], numbers(g.find(DAVE + "dataTable")))
        self.functions = {}
        for f in root.iter(DAVE + "function"):
            args = [(r.get("varID"), float(r.get("min")), float(r.get("max")), r.get("extrapolate"))
                    for r in f.findall(DAVE + "independentVarRef")]
            defn = f.find(DAVE + "functionDefn")
            table = defn.find(DAVE + "griddedTableDef")
            gtid = table.get("gtID") if table is not None else defn.find(DAVE + "griddedTableRef").get("gtID")
            self.functions[f.find(DAVE + "dependentVarRef").get("varID")] = (args, grids[gtid])

    def __call__(self, name, **values):
        args, (axes, data) = self.functions[name]
        cells = []
        for (var, lo, hi, extrap), bp in zip(args, axes):
            assert extrap == "neither", "the F-16 tables clamp"
            x = min(max(values[var], lo, bp[0]), hi, bp[-1])
            i = max(k for k in range(len(bp) - 1) if bp[k] <= x)
            cells.append((i, (x - bp[i]) / (bp[i + 1] - bp[i])))
        total = 0.0
        for corner in range(1 << len(axes)):
            weight, index = 1.0, 0
            for k, (i, t) in enumerate(cells):
                up = (corner >> k) & 1
                weight *= t if up else 1 - t
                index = index * len(axes[k]) + i + up
            total += weight * data[index]
        return total


def aero_tables():
    return DaveTables(os.path.join(SRC, DML_DIR, "nesc-f16/F16_aero.dml"))


def prop_tables():
    return DaveTables(os.path.join(SRC, DML_DIR, "nesc-f16/F16_prop.dml"))


# F16_inertia.dml initialValues; F16_aero.dml referenceWingArea, referenceWingChord.
MASS = 637.1595      # slug
SREF = 300.0         # ft^2
CBAR = 11.32         # ft
G0 = 9.80665 / FT    # ft/s^2


def atmosphere(alt_ft):
    """1976 US Standard Atmosphere below 32 km geopotential (NOAA-S/T 76-1562: sea level 288.15 K,
    101 325 Pa; R* 8314.32 J/(kmol K), M0 28.9644 kg/kmol; gradients -6.5, 0, +1 K/km at 0, 11,
    20 km; r0 6 356 766 m), in SI, converted at the end: (T K, p lbf/ft^2, rho slug/ft^3, a ft/s)."""
    R, g0, r0 = 8314.32 / 28.9644, 9.80665, 6356766.0
    z = alt_ft * FT
    H = r0 * z / (r0 + z)
    T, p = 288.15, 101325.0
    layers = ((0.0, 11000.0, -0.0065), (11000.0, 20000.0, 0.0), (20000.0, 32000.0, 0.001))
    for k, (base, top, lapse) in enumerate(layers):
        end = H if H <= top or k == len(layers) - 1 else top
        dH = end - base
        if lapse == 0.0:
            p *= math.exp(-g0 * dH / (R * T))
        else:
            p *= ((T + lapse * dH) / T) ** (-g0 / (R * lapse))
        T += lapse * dH
        if end == H:
            break
    rho = p / (R * T)
    return T, p * FT ** 2 / LBF, rho * FT ** 3 / SLUG, math.sqrt(1.4 * R * T) / FT


# ---- atmosphere ------------------------------------------------------------------------------

# U.S. Standard Atmosphere, 1976, Table I (geometric altitude, metric units): z m -> T K, p Pa,
# rho kg/m^3, speed of sound m/s.
USSA76_TABLE_I = [
    (0, 288.150, 101325.0, 1.2250, 340.294),
    (5000, 255.676, 54048.0, 0.73643, 320.545),
    (10000, 223.252, 26500.0, 0.41351, 299.532),
    (15000, 216.650, 12111.0, 0.19476, 295.070),
    (20000, 216.650, 5529.3, 0.088910, 295.070),
    (25000, 221.552, 2549.2, 0.040084, 298.389),
    (30000, 226.509, 1197.0, 0.018410, 301.709),
]


def model_air(alt_ft):
    """rho, a_sound, T_air, p_air of the generated model at altitude alt (feet)."""
    status, doc = run_json("linearize", F16, "--set", "alt=%.17g" % alt_ft, "--format", "json")
    if not doc:
        return None
    return doc["y"]


def test_atmosphere():
    worst = 0.0
    for z, T, p, rho, a in USSA76_TABLE_I:
        y = model_air(z / FT)
        if not y:
            return
        got = (y["T_air"], y["p_air"] * LBF / FT ** 2, y["rho"] * SLUG / FT ** 3, y["a_sound"] * FT)
        # Table I prints 5 or 6 significant digits: 1e-4 relative covers its rounding.
        errs = [abs(g - w) / w for g, w in zip(got, (T, p, rho, a))]
        worst = max(worst, max(errs))
        check(max(errs) < 1e-4, "1976 standard at %5d m: T %.3f K, p %.1f Pa, rho %.5g kg/m^3, "
              "a %.3f m/s (Table I: %.3f, %.1f, %.5g, %.3f)" % ((z,) + got + (T, p, rho, a)))
        mine = atmosphere(z / FT)
        check(all(abs(m - g) <= 1e-12 * abs(g) for m, g in
                  zip(mine, (y["T_air"], y["p_air"], y["rho"], y["a_sound"]))),
              "the test's own 1976 atmosphere agrees with the model at %d m" % z)
    # NASA's DAVE-ML 1976 atmosphere check cases (examples/atmos_76.dml, from Table I in English
    # units): temperature deg F, pressure lbf/ft^2, density ratio, at their own tolerances.
    root = ET.parse(os.path.join(SRC, DML_DIR, "examples/atmos_76.dml")).getroot()
    shots = 0
    rho0 = atmosphere(0.0)[2]
    for shot in root.iter(DAVE + "staticShot"):
        sig = {}
        for s in shot.iter(DAVE + "signal"):
            tol = s.find(DAVE + "tol")
            sig[s.find(DAVE + "signalName").text.strip()] = (
                float(s.find(DAVE + "signalValue").text), float(tol.text) if tol is not None else None)
        alt = sig["GeometricAltitude"][0]
        if 6356766.0 * alt * FT / (6356766.0 + alt * FT) > 32000.0:
            continue  # above the three modelled layers (32 km geopotential)
        shots += 1
        y = model_air(alt)
        if not y:
            return
        T_F = y["T_air"] * 1.8 - 459.67
        want = {"AmbientTemperature": T_F, "AmbientPressure": y["p_air"],
                "RatioOfDensityToSeaLevel": y["rho"] / rho0}
        bad = ["%s %.6g vs %.6g (tol %g)" % (k, want[k], v, tol) for k, (v, tol) in sig.items()
               if k in want and abs(want[k] - v) > tol]
        check(not bad, "atmos_76.dml shot '%s': %s" % (shot.get("name"), "; ".join(bad) or "T, p, sigma within tolerance"))
    check(shots >= 10, "%d atmos_76.dml shots below 32 km compared" % shots)


# ---- trims -----------------------------------------------------------------------------------

# Steady wings-level flight, written out (the built-in `--kind level` wants an input named thrust;
# this model's is the power lever angle `throttle`): every force and moment balanced, V given,
# gamma = 0, beta = 0. Elevator, aileron, rudder within Stevens & Lewis's limits (25, 21.5, 30 deg).
def level_trim_args(V, alt, extra=()):
    args = ["trim", F16,
            "--free", "u", "--free", "w", "--free", "theta", "--free", "throttle[0,100]",
            "--free", "de[%.17g,%.17g]" % (-25 * DEG, 25 * DEG),
            "--free", "v", "--free", "phi",
            "--free", "da[%.17g,%.17g]" % (-21.5 * DEG, 21.5 * DEG),
            "--free", "dr[%.17g,%.17g]" % (-30 * DEG, 30 * DEG),
            "--xdot", "u", "--xdot", "w", "--xdot", "q", "--xdot", "v", "--xdot", "p", "--xdot", "r",
            "--target", "V=%.17g" % V, "--target", "gamma=0", "--target", "beta=0",
            "--set", "alt=%.17g" % alt]
    return args + list(extra) + ["--format", "json"]


def hand_balance(pt, aero, prop):
    """Residuals, relative to the weight, of steady level flight recomputed from the DAVE-ML files
    at the trim point: along and normal to the velocity (T cos a - D = 0, L + T sin a - W = 0) and
    the pitching moment about the CG (Cm + CZ dx/cbar = 0, the file's moment transfer for
    DXCG = (35 - xcg) cbar/100 forward of the MRC). Symmetric flight, q = 0: the file's CX, CZ, Cm
    reduce to cxt(el, alpha), czt(alpha) - 0.19 el/25 and cmt(el, alpha) (its MathML)."""
    u, v, w = pt["u"], pt["v"], pt["w"]
    V = math.sqrt(u * u + v * v + w * w)
    a = math.atan2(w, u)
    el, adeg = pt["de"] / DEG, a / DEG
    T_air, p_air, rho, a_sound = atmosphere(pt["alt"])
    qS = 0.5 * rho * V * V * SREF
    CX = aero("cxt", el=el, alpha=adeg)
    CZ = aero("czt", alpha=adeg) - 0.19 * el / 25.0
    Cm = aero("cmt", el=el, alpha=adeg)
    mach, pwr = V / a_sound, pt["throttle"]
    idle, mil, mx = (prop(n, RMACH=mach, ALT=pt["alt"]) for n in ("T_IDLE", "T_MIL", "T_MAX"))
    T = idle + pwr * (mil - idle) / 50 if pwr < 50 else mil + (pwr - 50) * (mx - mil) / 50
    L = qS * (CX * math.sin(a) - CZ * math.cos(a))
    D = -qS * (CX * math.cos(a) + CZ * math.sin(a))
    W = MASS * G0
    dx = 0.01 * CBAR * (35 - pt["xcg"])
    return (T * math.cos(a) - D) / W, (L + T * math.sin(a) - W) / W, Cm + CZ * dx / CBAR


def trim_ok(doc, V, label, aero, prop):
    """Checks one trim document; returns the point or None."""
    t, pt = doc["trim"], doc["point"]
    if not check(t["status"] == 0, "%s: converged (%s %s)" % (label, t["status_name"], t["message"])):
        return None
    worst = max(abs(r) for r in t["residuals"].values())
    check(worst < 1e-8 and t["max_scaled_residual"] <= 1e-10,
          "%s: %d residuals below 1e-8 (worst %.2g)" % (label, len(t["residuals"]), worst))
    Vt = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
    a = math.atan2(pt["w"], pt["u"])
    check(abs(Vt - V) < 1e-9 * V and abs(a - pt["theta"]) < 1e-10,
          "%s: V = %.12g ft/s, alpha = theta = %.4f deg (level)" % (label, Vt, a / DEG))
    check(all(abs(pt[k]) < 1e-9 for k in ("v", "p", "q", "r", "phi", "da", "dr")),
          "%s: symmetric: v p q r phi da dr are 0" % label)
    # beta = 0 is a breakpoint of the lateral tables (of |beta| for the basic Cl, Cn), and every
    # altitude of the tests is one of the thrust tables' (0, 10 000, 30 000 ft): the report says so.
    warnings = t.get("warnings") or []
    want = ["argument 1 of table aero_Cl0_table_def lies on breakpoint 0 ",
            "argument 1 of table aero_dlda_table_def lies on breakpoint 0 ",
            "argument 2 of table prop_T_MIL_table lies on breakpoint %.17g " % pt["alt"]]
    check(all(any(w.startswith(x) for w in warnings) for x in want),
          "%s: the trim report warns about the beta and altitude breakpoints (%d warnings)"
          % (label, len(warnings)))
    res = hand_balance(pt, aero, prop)
    check(max(map(abs, res)) < 1e-9,
          "%s: by hand from the NASA files: thrust = drag, lift + T sin(alpha) = weight, Cm_cg = 0 "
          "(residuals %.1e %.1e %.1e)" % ((label,) + res))
    return pt


# Stevens, Lewis & Johnson, "Aircraft Control and Simulation", 3rd ed. (Wiley, 2016), Table 3.6-2:
# steady level flight of this F-16 model at sea level, xcg = 0.35 cbar: V ft/s -> throttle (0-1),
# alpha deg, elevator deg (transcribed in the test suite of the Julia package
# FlightMechanicsSimulator). Their throttle is the power command of their engine model,
# PWR = 64.94 throttle up to throttle 0.77 and 217.38 throttle - 117.38 above (TGEAR); the DAVE-ML
# thrust tables and their interpolation are the book's. Below 170 ft/s alpha exceeds 30 deg, where the
# book's weight (20 490 lbf against the file's 20 500) and lift curve's flattening move alpha by more
# than the printed digits; at 130 ft/s alpha passes the tables' 45 deg, where the DAVE-ML file clamps
# and the book's lookup extrapolates. Those speeds are left out.
SL_TABLE_3_6_2 = [
    (170, 0.464, 27.2, 0.621), (200, 0.287, 19.7, 0.723), (260, 0.148, 11.6, -0.09),
    (300, 0.122, 8.49, -0.591), (350, 0.107, 5.87, -0.539), (400, 0.108, 4.16, -0.591),
    (440, 0.113, 3.19, -0.671), (500, 0.137, 2.14, -0.756), (540, 0.160, 1.63, -0.798),
    (600, 0.200, 1.04, -0.846), (640, 0.230, 0.742, -0.871), (700, 0.282, 0.382, -0.900),
    (800, 0.378, -0.045, -0.943),
]
# Table 3.6-3, 502 ft/s at sea level, three CG positions: xcg -> alpha rad, throttle, elevator deg.
SL_TABLE_3_6_3 = [(35, 0.03691, 0.1385, -0.7588), (30, 0.03936, 0.1485, -1.931),
                  (38, 0.03544, 0.1325, -0.05590)]


def sl_throttle(pwr):
    """Stevens & Lewis's throttle for a power lever angle (inverse of their TGEAR)."""
    return pwr / 64.94 if pwr <= 0.77 * 64.94 else (pwr + 117.38) / 217.38


def test_trim_published():
    aero, prop = aero_tables(), prop_tables()
    for V, thtl, alpha, de in SL_TABLE_3_6_2:
        status, doc = run_json(*level_trim_args(V, 0.0))
        if not doc:
            continue
        pt = trim_ok(doc, V, "sea level %d ft/s" % V, aero, prop)
        if not pt:
            continue
        a = math.atan2(pt["w"], pt["u"]) / DEG
        got = (sl_throttle(pt["throttle"]), a, pt["de"] / DEG)
        # printed to 3 digits (1e-3 in throttle, 0.005 deg in alpha at most); the small differences
        # of the two models (weight 0.05 %, speed of sound 0.02 %) add less than that.
        ok = abs(got[0] - thtl) <= 1e-3 and abs(got[1] - alpha) <= 0.01 + 1e-3 * abs(alpha) and \
            abs(got[2] - de) <= 0.005 + 5e-3 * abs(de)
        check(ok, "Stevens & Lewis Table 3.6-2 at %d ft/s: throttle %.4f (%.3f), alpha %.4f deg (%s), "
              "de %.4f deg (%s)" % (V, got[0], thtl, got[1], alpha, got[2], de))
    for xcg, alpha, thtl, de in SL_TABLE_3_6_3:
        status, doc = run_json(*level_trim_args(502, 0.0, ("--set", "xcg=%d" % xcg)))
        if not doc:
            continue
        pt = trim_ok(doc, 502, "502 ft/s, CG at %d %% MAC" % xcg, aero, prop)
        if not pt:
            continue
        a = math.atan2(pt["w"], pt["u"])
        got = (a, sl_throttle(pt["throttle"]), pt["de"] / DEG)
        # alpha printed to 1e-5 rad: the 0.05 % heavier aircraft here flies 3e-5 rad higher.
        ok = abs(got[0] - alpha) <= 6e-5 and abs(got[1] - thtl) <= 2e-4 and abs(got[2] - de) <= 2e-3
        check(ok, "Stevens & Lewis Table 3.6-3, xcg %d %%: alpha %.5f rad (%.5f), throttle %.5f (%.4f), "
              "de %.4f deg (%s): the moment transfer to the CG" % (xcg, got[0], alpha, got[1], thtl,
                                                                  got[2], de))


# The grid of the issue: 300 to 900 ft/s at sea level, 10 000 and 30 000 ft. Every point trims within
# the throttle's 0-100 % (300 ft/s at 30 000 ft needs the afterburner, alpha 23.5 deg). The NASA
# aerodynamics have no Mach terms, so the Mach 0.9 points are the model's equilibria, without the
# transonic drag rise a real F-16 meets there.
GRID = [(V, alt) for alt in (0.0, 10000.0, 30000.0) for V in (300.0, 500.0, 700.0, 900.0)]


def perturbed(V):
    """A guess far from the trim: u 20 % low, alpha 14 deg, theta 17 deg, throttle 60 %, elevator
    +5.7 deg, sideslip 1.7 deg, bank 11 deg, aileron and rudder 2.9 deg (p q r stay 0: they are
    not free in level flight)."""
    return ("--set", "u=%.17g" % (0.8 * V), "--set", "w=%.17g" % (0.2 * V), "--set", "theta=0.3",
            "--set", "throttle=60", "--set", "de=0.1", "--set", "v=%.17g" % (0.03 * V),
            "--set", "phi=0.2", "--set", "da=0.05", "--set", "dr=-0.05")


def test_trim_grid():
    aero, prop = aero_tables(), prop_tables()
    rows = []
    for V, alt in GRID:
        label = "%g ft/s at %g ft" % (V, alt)
        status, base = run_json(*level_trim_args(V, alt))
        status, far = run_json(*level_trim_args(V, alt, perturbed(V)))
        if not base or not far:
            continue
        pt = trim_ok(base, V, label + " (default guess)", aero, prop)
        pf = trim_ok(far, V, label + " (perturbed guess)", aero, prop)
        if not pt or not pf:
            continue
        check(0 < pt["throttle"] < 100 and abs(pt["de"]) < 25 * DEG,
              "%s: throttle %.2f %% and elevator %.3f deg inside their ranges" % (label, pt["throttle"],
                                                                               pt["de"] / DEG))
        diff = max(abs(pf[k] - pt[k]) / max(abs(pt[k]), 1.0) for k in base["trim"]["free"])
        check(diff < 1e-8, "%s: both guesses reach the same trim (largest difference %.2g)" % (label, diff))
        rows.append((V, alt, math.atan2(pt["w"], pt["u"]) / DEG, pt["de"] / DEG, pt["throttle"],
                     hand_thrust(pt, prop)))
    print("\n     V ft/s    alt ft   alpha deg   de deg  throttle %   thrust lbf")
    for r in rows:
        print("  %9.0f %9.0f %11.4f %8.4f %11.3f %12.1f" % r)
    check(len(rows) == len(GRID), "%d of %d grid points trimmed" % (len(rows), len(GRID)))


def hand_thrust(pt, prop):
    V = math.sqrt(pt["u"] ** 2 + pt["v"] ** 2 + pt["w"] ** 2)
    mach, pwr = V / atmosphere(pt["alt"])[3], pt["throttle"]
    idle, mil, mx = (prop(n, RMACH=mach, ALT=pt["alt"]) for n in ("T_IDLE", "T_MIL", "T_MAX"))
    return idle + pwr * (mil - idle) / 50 if pwr < 50 else mil + (pwr - 50) * (mx - mil) / 50


def test_trim_problems():
    """The model's named trim problems are the level trims written out above."""
    aero, prop = aero_tables(), prop_tables()
    for problem, V, alt, extra in (("level_sl", 500.0, 0.0, ()), ("level_30k", 700.0, 30000.0, ()),
                                   ("level_sl", 500.0, 10000.0, ("--set", "alt=10000", "--set", "xcg=30"))):
        label = "--problem %s %s" % (problem, " ".join(extra))
        status, doc = run_json("trim", F16, "--problem", problem, *(list(extra) + ["--format", "json"]))
        status, ref = run_json(*level_trim_args(V, alt, extra))
        if not doc or not ref:
            continue
        pt = trim_ok(doc, V, label, aero, prop)
        if not pt or ref["trim"]["status"] != 0:
            continue
        diff = max(abs(pt[k] - ref["point"][k]) / max(abs(ref["point"][k]), 1.0) for k in ref["trim"]["free"])
        check(doc["trim"]["problem"] == problem and set(doc["trim"]["free"]) == set(ref["trim"]["free"])
              and pt["alt"] == alt and diff < 1e-9,
              "%s: the level trim at %g ft/s, %g ft (largest difference %.2g)" % (label, V, alt, diff))


# ---- the derivative check ----------------------------------------------------------------------

def test_check():
    status, out, err = run("check", F16)
    text = out + err
    check(status == 0 and "PASS" in text, "aerolin check passes at the named points and samples")
    check("warning:" not in text, "no named point lies on a table breakpoint (no warnings)")
    m = re.search(r"(\d+) points checked, (\d+) skipped", text)
    check(m is not None and int(m.group(1)) == 33 and int(m.group(2)) == 0,
          "3 named points, 10 random samples each, none skipped (%s)" % (m.group(0) if m else text[-300:]))

    # A copy with one more point exactly on breakpoints: alpha 5 deg, elevator 0 (v = 1.5 ft/s keeps
    # beta off its breakpoint). The check must warn there, and the central differences straddle the
    # slope change of the alpha and elevator cells, so that point fails while the others pass.
    with open(os.path.join(SRC, F16)) as f:
        text = f.read()
    text = text.replace('"../tests/data/daveml/', '"%s/' % os.path.join(SRC, DML_DIR))
    a = 5 * DEG
    text += ("point on_breakpoints { u = %.17g, v = 1.5, w = %.17g, theta = %.17g, throttle = 12, "
             "de = 0, alt = 5000 }\n" % (500 * math.cos(a), 500 * math.sin(a), a))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "f16.aero")
        with open(path, "w") as f:
            f.write(text)
        status, out, err = run("check", path)
    text = out + err
    warn = [l for l in text.splitlines() if l.startswith("warning: point 'on_breakpoints'")]
    check(all(re.search(r"argument %d of table aero_%s lies on breakpoint %s " % (arg, tab, bp), text)
              for arg, tab, bp in ((1, "CZ0_table_def", 5), (1, "Cm0_table_def", 0),
                                   (2, "Cm0_table_def", 5), (1, "CX_table_def", 0))),
          "point on breakpoints: the check names the tables, arguments and breakpoints (%d warnings)"
          % len(warn))
    check(all("derivative jumps here" in l for l in warn) and
          not any("warning: point '%s'" % p in text for p in ("cruise", "slow", "fast")),
          "warnings say why, and only for that point")
    failed_at = re.findall(r"^\s+point (\S+): \d+ entries, (\d+) failed", text, re.M)
    check(status == 1 and [p for p, n in failed_at if int(n) > 0] == ["on_breakpoints"],
          "the check fails at the breakpoint point only (exit %d, %s)" % (status, failed_at))


# ---- modes -------------------------------------------------------------------------------------

def modes_at(pt, v, extra=()):
    args = ["modes", F16]
    for k in ("u", "w", "theta", "throttle", "de", "alt", "xcg"):
        args += ["--set", "%s=%.17g" % (k, pt[k])]
    for k in ("p", "q", "r", "phi", "da", "dr"):
        args += ["--set", "%s=0" % k]
    args += ["--set", "v=%.17g" % v] + list(extra) + ["--format", "json"]
    status, doc = run_json(*args)
    return doc


def eig2(a, b, c, d):
    """Eigenvalues of [[a, b], [c, d]] as (re, |im|)."""
    tr, det = a + d, a * d - b * c
    disc = tr * tr / 4 - det
    if disc >= 0:
        return [(tr / 2 + math.sqrt(disc), 0.0), (tr / 2 - math.sqrt(disc), 0.0)]
    return [(tr / 2, math.sqrt(-disc))]


def test_modes():
    aero, prop = aero_tables(), prop_tables()
    for xcg in (30, 35):
        label = "500 ft/s, sea level, CG %d %% MAC" % xcg
        status, doc = run_json(*level_trim_args(500, 0.0, ("--set", "xcg=%d" % xcg)))
        if not doc or not trim_ok(doc, 500, label, aero, prop):
            continue
        pt = doc["point"]
        # The trim has beta = 0, where the symbolic derivative of the file's |beta| is 0 (see
        # models/f16.aero): linearise a micro-sideslip away, on both sides; the basic Cl and Cn are
        # odd in beta, so their slope is the same from either side.
        plus, minus = modes_at(pt, 1e-6), modes_at(pt, -1e-6)
        if not plus or not minus:
            continue
        key = lambda m: (m["re"], m["im"])
        ep, em = sorted(map(key, plus["modes"])), sorted(map(key, minus["modes"]))
        worst = max(math.hypot(a[0] - b[0], a[1] - b[1]) / math.hypot(*a) for a, b in zip(ep, em))
        check(len(ep) == len(em) and worst < 1e-6,
              "%s: the same modes at beta = +-1e-6 ft/s sideslip (largest difference %.1g)" % (label, worst))
        A, states = plus["A"], plus["states"]
        ix = {s: i for i, s in enumerate(states)}
        el = lambda r, c: A[ix[r]][ix[c]]
        print("  modes, %s:" % label)
        for m in plus["modes"]:
            print("    %-22s %11.5g %+11.5gi  zeta %7.4f  wn %7.4f rad/s" % (m["name"], m["re"], m["im"],
                                                                          m["zeta"], m["wn"]))
        names = [m["name"] for m in plus["modes"]]
        # Short-period approximation (w, q block of A; no speed change): its roots against the
        # full system's.
        sp = eig2(el("w", "w"), el("w", "q"), el("q", "w"), el("q", "q"))
        if xcg == 30:
            got = [m for m in plus["modes"] if m["name"] == "short period"]
            if check(len(got) == 1 and len(sp) == 1, "%s: a short period, as its w-q approximation "
                     "predicts an oscillation (%s)" % (label, names)):
                wn, zeta = math.hypot(*sp[0]), -sp[0][0] / math.hypot(*sp[0])
                check(abs(got[0]["wn"] - wn) < 0.1 * wn and abs(got[0]["zeta"] - zeta) < 0.1,
                      "%s: short period wn %.3f, zeta %.3f; w-q approximation %.3f, %.3f"
                      % (label, got[0]["wn"], got[0]["zeta"], wn, zeta))
            ph = [m for m in plus["modes"] if m["name"] == "phugoid"]
            lanchester = math.sqrt(2) * G0 / 500
            check(len(ph) == 1 and abs(ph[0]["wn"] - lanchester) < 0.3 * lanchester and ph[0]["zeta"] < 0.3,
                  "%s: a lightly damped phugoid near Lanchester's sqrt(2) g/V = %.4f rad/s (%s)"
                  % (label, lanchester, ph and "%.4f, zeta %.3f" % (ph[0]["wn"], ph[0]["zeta"])))
            roll = [m for m in plus["modes"] if m["name"] == "roll subsidence"]
            check(len(roll) == 1 and abs(roll[0]["re"] - el("p", "p")) < 0.15 * abs(el("p", "p")),
                  "%s: roll subsidence near L'_p = %.3f 1/s (%s)" % (label, el("p", "p"),
                                                                    roll and "%.3f" % roll[0]["re"]))
            spiral = [m for m in plus["modes"] if m["name"] == "spiral"]
            check(len(spiral) == 1 and abs(spiral[0]["re"]) < 0.05, "%s: a slow spiral (%s)"
                  % (label, spiral and "%.4g" % spiral[0]["re"]))
            osc = [m for m in plus["modes"] if m["im"] > 0 and m["name"] not in ("short period", "phugoid")]
            check(len(osc) == 1 and osc[0]["re"] < 0 and 1 < osc[0]["wn"] < 10 and
                  osc[0]["eigenvector"]["v"]["magnitude"] > 0,
                  "%s: one stable lateral oscillation, the Dutch roll, reported as '%s' "
                  "(its roll-dominated eigenvector fits no classical name)" % (label, osc and osc[0]["name"]))
        # Static stability by hand from the NASA tables: within the trim's alpha cell (0 to 5 deg)
        # the tables are linear in alpha, so Cm_alpha about the CG is the cell's Cm slope plus the
        # transfer of the CZ slope, dx/cbar dCZ/dalpha (dx = (35 - xcg) cbar/100).
        de_deg = pt["de"] / DEG
        cm_slope = (aero("cmt", el=de_deg, alpha=5.0) - aero("cmt", el=de_deg, alpha=0.0)) / 5
        cz_slope = (aero("czt", alpha=5.0) - aero("czt", alpha=0.0)) / 5
        cm_alpha = cm_slope + 0.01 * (35 - xcg) * cz_slope
        # The constant term of the longitudinal quartic is g (M_w Z_u - M_u Z_w) (level flight):
        # the model's aerodynamics have no Mach terms and the trim has Cm = 0, so M_u ~ 0, and with
        # Z_u < 0 its sign is minus that of M_w. Negative: an odd number of divergent real roots.
        E = G0 * (el("q", "w") * el("w", "u") - el("q", "u") * el("w", "w"))
        up = [m for m in plus["modes"] if m["im"] == 0 and m["re"] > 0]
        if xcg == 30:
            check(cm_alpha < 0 and el("q", "w") < 0 and E > 0 and not up,
                  "%s: Cm_alpha %.5f/deg < 0 by hand (M_w %.3g < 0): statically stable, no divergence"
                  % (label, cm_alpha, el("q", "w")))
        else:
            # At 35 % MAC (the MRC) the relaxed-stability F-16 is statically unstable at this alpha:
            # the short period and phugoid give way to a divergent real root, a real root and a
            # coupled low-frequency oscillation. Reported, not named.
            check(cm_alpha > 0 and el("q", "w") > 0 and E < 0 and len(up) == 1 and
                  "short period" not in names and "phugoid" not in names,
                  "%s: Cm_alpha %.5f/deg > 0 by hand (M_w %.3g > 0, g(M_w Z_u - M_u Z_w) %.3g < 0): "
                  "one divergent real root (%s), no short period or phugoid (%s)"
                  % (label, cm_alpha, el("q", "w"), E, up and "%.4f 1/s" % up[0]["re"], names))


TESTS = {
    "atmosphere": test_atmosphere,
    "trim_published": test_trim_published,
    "trim_grid": test_trim_grid,
    "trim_problems": test_trim_problems,
    "check": test_check,
    "modes": test_modes,
}

if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[3] not in TESTS:
        sys.exit("usage: f16_test.py AEROLIN SOURCE_DIR {%s}" % ",".join(TESTS))
    AEROLIN, SRC = sys.argv[1], sys.argv[2]
    TESTS[sys.argv[3]]()
    print("%d passed, %d failed" % (passed, len(failures)))
    sys.exit(1 if failures else 0)
