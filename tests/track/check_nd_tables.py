#!/usr/bin/env python3
"""check_nd_tables.py - the modes document's nondimensional mode shapes (mode_nd_magnitude,
mode_nd_phase_deg) for the Navion trimmed level at 176 ft/s, against hand-computed factors and a
closed form.

Usage: check_nd_tables.py AEROLIN NAVION.aero

Expected values, none of them printed by the program first:
  - row labels u_hat beta alpha p_hat q_hat r_hat phi theta (the states' nondimensional names);
  - each column is the dimensional eigenvector of the same document times the factors
    1/V0, b/(2 V0), cbar/(2 V0) with V0 = 176 ft/s, b = 33.4 ft, cbar = 5.7 ft (models/navion.aero),
    divided by its largest entry: magnitudes in [0, 1], the largest 1 at phase 0;
  - the kinematics der(theta) = q cos(phi) - r sin(phi), linear at phi0 = 0: q = lambda theta for
    every mode, so for the short period and the phugoid |q_hat / theta| = wn cbar / (2 V0) and
    phase(q_hat) - phase(theta) = arg(lambda).
"""
import csv
import math
import subprocess
import sys

V0, B, CBAR = 176.0, 33.4, 5.7
FACTOR = {"u": 1 / V0, "v": 1 / V0, "w": 1 / V0, "p": B / (2 * V0), "q": CBAR / (2 * V0),
          "r": B / (2 * V0), "phi": 1.0, "theta": 1.0}
ND = {"u": "u_hat", "v": "beta", "w": "alpha", "p": "p_hat", "q": "q_hat", "r": "r_hat",
      "phi": "phi", "theta": "theta"}
failed = 0


def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok


def blocks(text):
    """Table name -> (column labels, [(row label, [numbers])])."""
    out = {}
    for block in text.split("\n\n"):
        lines = [l for l in block.splitlines() if l and not l.startswith("#")]
        if not lines:
            continue
        rows = list(csv.reader(lines))
        name, cols = rows[0][0], rows[0][1:]
        out[name] = (cols, [(r[0], [float(v) for v in r[1:]]) for r in rows[1:]])
    return out


def label_name(label):
    return label.split(" [")[0]


def wrap(deg):
    while deg > 180:
        deg -= 360
    while deg <= -180:
        deg += 360
    return deg


def main():
    aerolin, model = sys.argv[1], sys.argv[2]
    p = subprocess.run([aerolin, "modes", model, "--trim", "level", "--set", "V=176", "--format",
                        "csv"], capture_output=True, text=True)
    check(p.returncode == 0, "aerolin modes --format csv exits 0 (%s)" % p.stderr.strip())
    if p.returncode != 0:
        return 1
    t = blocks(p.stdout)
    for name in ("mode_nd_magnitude", "mode_nd_phase_deg"):
        check(name in t, "the document has %s" % name)
    if failed:
        return 1
    mcols, mag = t["mode_magnitude"]
    _, ph = t["mode_phase_deg"]
    ncols, ndm = t["mode_nd_magnitude"]
    _, ndp = t["mode_nd_phase_deg"]
    states = [label_name(r[0]) for r in mag]
    check([r[0] for r in ndm] == [ND[s] for s in states] and [r[0] for r in ndp] == [ND[s] for s in states],
          "rows are the nondimensional names: %s" % [r[0] for r in ndm])
    check(ncols == mcols, "one column per mode, as mode_magnitude: %s" % ncols)
    for j, mode in enumerate(mcols):
        x = [FACTOR[s] * mag[i][1][j] for i, s in enumerate(states)]
        top = max(x)
        big = x.index(top)
        worst = max(abs(ndm[i][1][j] - x[i] / top) for i in range(len(states)))
        check(worst < 1e-12, "%s: magnitudes = factor * |x_i| / max (worst %.3g)" % (mode, worst))
        dph = max(abs(wrap(ndp[i][1][j] - wrap(ph[i][1][j] - ph[big][1][j])))
                  for i in range(len(states)) if ndm[i][1][j] > 1e-300)
        check(dph < 1e-9, "%s: phases relative to the largest component (worst %.3g deg)" % (mode, dph))
        check(abs(ndm[big][1][j] - 1) < 1e-15 and ndp[big][1][j] == 0, "%s: the largest is 1 at 0 deg" % mode)
    modes_cols, modes = t["modes"]
    row = {label_name(r[0]): r[1] for r in modes}
    for mode in ("short period", "phugoid"):
        if not any(label_name(c) == mode for c in mcols):
            check(False, "the mode %s is listed" % mode)
            continue
        j = [label_name(c) for c in mcols].index(mode)
        re, im = row[mode][0], row[mode][1]
        q, th = states.index("q"), states.index("theta")
        ratio = ndm[q][1][j] / ndm[th][1][j]
        want = math.hypot(re, im) * CBAR / (2 * V0)
        check(abs(ratio / want - 1) < 1e-9, "%s: |q_hat/theta| = wn cbar/2V0 (%.12g vs %.12g)" % (mode, ratio, want))
        dphase = wrap(ndp[q][1][j] - ndp[th][1][j] - math.degrees(math.atan2(im, re)))
        check(abs(dphase) < 1e-7, "%s: phase(q_hat) - phase(theta) = arg(lambda) (off %.3g deg)" % (mode, dphase))
    print("%s" % ("FAILED" if failed else "passed"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
