#!/usr/bin/env python3
"""sweep_test.py - `aerolin sweep` end to end on the bundled Navion: determinism over threads, continuation, failed points, an independent check against `aerolin modes`/`trim` at every point, grid and points-file errors, the progress bar, JSON, .m/.mat in Octave, atomic output, --plot.

Usage: sweep_test.py AEROLIN SOURCE_DIR WORK_DIR TEST
Expected values come from separate runs of other commands (`aerolin modes`, `aerolin trim`: the
independent check) or from the grid's definition; never from the sweep's own output.
Exit 77 (CTest SKIP_RETURN_CODE) when a client (octave, gnuplot, script) is not installed.
"""
import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys

NAVION = "models/navion.aero"
SKIP = 77
failures = []
AEROLIN = SRC = WORK = None


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(*args, env=None):
    """Runs aerolin in the source tree; returns (status, stdout, stderr)."""
    e = dict(os.environ)
    e.pop("OMP_NUM_THREADS", None)
    e.update(env or {})
    p = subprocess.run([AEROLIN] + list(args), cwd=SRC, capture_output=True, text=True,
                       timeout=1200, env=e)
    return p.returncode, p.stdout, p.stderr


def sweep(*args, env=None, expect=0):
    rc, out, err = run("sweep", NAVION, *args, env=env)
    check(rc == expect, "aerolin sweep %s: exit %d (expected %d) %s" % (" ".join(args), rc,
                                                                        expect, err.strip()[-300:]))
    return out, err


def table(text):
    """The sweep CSV: (comment lines, header, rows as dicts of text)."""
    lines = text.splitlines()
    comments = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(body))))
    header = rows[0]
    return comments, header, [dict(zip(header, r)) for r in rows[1:]]


def num(text):
    return float(text)  # "NaN" reads as nan


def close(a, b, rel, floor=1.0):
    return abs(a - b) <= rel * max(abs(a), abs(b), floor)


def work(name):
    os.makedirs(WORK, exist_ok=True)
    return os.path.join(WORK, name)


ENVELOPE = ["--trim", "level", "--grid", "gamma=-0.04:0.04:0.02", "--grid", "V=90:250:10",
            "--outputs", "X_u,M_q,alpha"]


def free_columns(header):
    """The trim's free-variable columns: after iterations, before the outputs and branches."""
    cols = []
    for c in header[header.index("iterations") + 1:]:
        if c in ("X_u", "M_q", "alpha [rad]", "message") or c.startswith("b1_"):
            break
        cols.append(c)
    return cols


# ---- tests ---------------------------------------------------------------------------------


def test_determinism():
    outs = []
    for args, env in (([], {"OMP_NUM_THREADS": "1"}), (["--threads", "2"], None),
                      ([], {"OMP_NUM_THREADS": "2"}), (["--threads", "1"], None)):
        path = work("det_%d.csv" % len(outs))
        _, err = sweep(*ENVELOPE, *args, "-o", path, env=env)
        outs.append(open(path, "rb").read())
        check(err.count("\n") == 1 and "aerolin sweep: 85 points, 0 failed" in err,
              "one summary line: %s" % err.strip())
    check(all(o == outs[0] for o in outs), "CSV byte-identical for 1 and 2 threads and "
          "OMP_NUM_THREADS=1, 2")
    _, header, rows = table(outs[0].decode())
    check(len(rows) == 85 and [r["point"] for r in rows] == [str(k) for k in range(85)],
          "85 rows in point order")
    # row-major: gamma the slow axis, V the fast one
    check([num(rows[k]["V [ft/s]"]) for k in (0, 1, 16, 17)] == [90, 100, 250, 90] and
          num(rows[17]["gamma [rad]"]) == -0.02, "row-major order of the grid")
    j1 = sweep(*ENVELOPE, "--format", "json", "--threads", "1")[0]
    j2 = sweep(*ENVELOPE, "--format", "json", "--threads", "2")[0]
    check(j1 == j2, "JSON identical for 1 and 2 threads")


def test_continuation():
    a = table(sweep(*ENVELOPE)[0])
    b = table(sweep(*ENVELOPE, "--no-continuation")[0])
    header = a[1]
    check(header == b[1], "same columns")
    cols = free_columns(header) + ["X_u", "M_q", "alpha [rad]"]
    cols += [c for c in header if c.endswith("_re [1/s]") or c.endswith("_im [rad/s]")]
    worst = 0.0
    for ra, rb in zip(a[2], b[2]):
        check(ra["status"] == "0" and rb["status"] == "0", "point %s converged" % ra["point"])
        for c in cols:
            x, y = num(ra[c]), num(rb[c])
            if math.isnan(x) and math.isnan(y):
                continue
            worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1.0))
    # both trims meet the same tolerances (1e-10 scaled residuals, 1e-6 ft/s^2 and the like)
    check(worst < 1e-8, "continuation and --no-continuation agree: worst relative %.3g" % worst)


def test_failures():
    out, err = sweep("--trim", "level", "--grid", "V=-20,100,0,150")
    comments, header, rows = table(out)
    check(len(rows) == 4, "every point is a row")
    check("4 points, 2 failed" in err and "4 points, 2 failed" in comments[0],
          "the summary and the first comment count the failures: %s" % err.strip())
    for k in (0, 2):
        r = rows[k]
        check(r["status"] == "-5" and "airspeed" in r["message"],
              "point %d failed with its message: %s" % (k, r["message"]))
        check(all(math.isnan(num(r[c])) for c in free_columns(header)),
              "point %d: NaN trim values" % k)
    for k in (1, 3):
        r = rows[k]
        V = num(r["V [ft/s]"])
        check(r["status"] == "0" and r["message"] == "", "point %d fine" % k)
        check(close(math.hypot(num(r["u [ft/s]"]), num(r["w [ft/s]"])), V, 1e-9),
              "point %d: |(u, w)| = V" % k)
    # a trim held at a bound: at 100 ft/s the elevator needs -0.155 rad, at 200 ft/s 0.018
    out, err = sweep("--trim", "level", "--grid", "V=100,200", "--free", "de[-0.02,0.02]")
    rows = table(out)[2]
    check(rows[0]["status"] == "8" and "bound" in rows[0]["message"] and rows[1]["status"] == "0",
          "a trim stopped at a bound fails as a row: %s" % rows[0]["message"][:160])
    # every point failed: the table still, exit 1
    out, err = sweep("--trim", "level", "--grid", "V=-20,0", expect=1)
    check(len(table(out)[2]) == 2 and "every point failed" in err, "all failed: rows and exit 1")


def test_independent():
    out, _ = sweep("--trim", "level", "--grid", "V=100:250:50", "--outputs", "X_u,M_q")
    _, header, rows = table(out)
    nb = len([c for c in header if c.endswith("_name")])
    check(nb == 5 and len(rows) == 4, "4 points, 5 tracked branches")
    for r in rows:
        V = r["V [ft/s]"]
        rc, js, err = run("modes", NAVION, "--trim", "level", "--set", "V=" + V, "--format", "json")
        check(rc == 0, "aerolin modes at V=%s" % V)
        d = json.loads(js)
        want = sorted((m["re"], m["im"], m["name"]) for m in d["modes"])
        got = sorted((num(r["b%d_re [1/s]" % b]), num(r["b%d_im [rad/s]" % b]), r["b%d_name" % b])
                     for b in range(1, nb + 1))
        check(len(want) == len(got) and all(
            close(g[0], w[0], 1e-7, 1e-3) and close(g[1], w[1], 1e-7, 1e-3) and g[2] == w[2]
            for g, w in zip(got, want)), "V=%s: the sweep's modes are `aerolin modes`'s" % V)
        for name in ("X_u", "M_q"):
            check(close(num(r[name]), d["flight_derivatives"][name], 1e-7),
                  "V=%s: %s as `aerolin linearize`" % (V, name))
        rc, js, _ = run("trim", NAVION, "--kind", "level", "--set", "V=" + V, "--format", "json")
        t = json.loads(js)["trim"]["free"]
        check(all(close(num(r[c]), t[c.split(" [")[0]], 1e-8) for c in free_columns(header)),
              "V=%s: the trim values are `aerolin trim`'s" % V)


def test_grid_errors():
    cases = [
        (["--grid", "V=1:2"], "bad grid"),
        (["--grid", "V=1:2:0"], "non-zero"),
        (["--grid", "V=250:100:10"], "non-zero"),
        (["--grid", "V=a,b"], "bad grid"),
        (["--grid", "V"], "bad grid"),
        (["--grid", "nosuch=1,2"], "unknown grid name 'nosuch'"),
        (["--grid", "V=100,110", "--grid", "V=120"], "given twice"),
        (["--grid", "m=1deg,2deg"], "bad grid"),
        ([], "nothing to sweep"),
        (["--grid", "V=100", "--points", "x.csv"], "do not mix"),
        (["--grid", "V=100", "--threads", "x"], "bad --threads"),
        (["--grid", "V=100", "--format", "text"], "unknown format"),
        (["--grid", "V=100", "--format", "mat"], "give -o"),
        (["--grid", "V=100", "--outputs", "X_u,,M_q"], "bad --outputs"),
        (["--grid", "V=100", "--outputs", "nosuch"], "unknown output 'nosuch'"),
        (["--grid", "V=100", "--xdot", "q=x"], "bad --xdot"),
        (["--grid", "V=100", "--bogus"], "unknown or incomplete option"),
    ]
    for args, needle in cases:
        rc, out, err = run("sweep", NAVION, "--trim", "level", *args)
        check(rc == 2 and needle in err and out == "",
              "%s: exit 2 naming it ('%s'): %d %s" % (" ".join(args), needle, rc, err.strip()))
    rc, out, err = run("sweep", NAVION, "--grid", "V=100,120")
    check(rc == 2 and "a trim condition needs --trim" in err,
          "V without --trim is no model variable: %s" % err.strip())


def test_points():
    path = work("points.csv")
    with open(path, "w") as f:
        f.write("# Navion points\nV [ft/s], gamma\n110, 0\n\n150,0.02\n# comment\n230,-0.04\n")
    out, err = sweep("--trim", "level", "--points", path)
    comments, header, rows = table(out)
    check([(num(r["V [ft/s]"]), num(r["gamma [rad]"])) for r in rows] ==
          [(110, 0), (150, 0.02), (230, -0.04)], "the file's points in order")
    grid = table(sweep(*ENVELOPE)[0])[2]
    for r in rows:
        g = [x for x in grid if abs(num(x["V [ft/s]"]) - num(r["V [ft/s]"])) < 1e-9 and
             abs(num(x["gamma [rad]"]) - num(r["gamma [rad]"])) < 1e-12][0]
        check(all(close(num(r[c]), num(g[c]), 1e-8) for c in free_columns(header)),
              "point V=%s gamma=%s as in the grid" % (r["V [ft/s]"], r["gamma [rad]"]))
    with open(path, "w") as f:
        f.write("V,gamma\n110,0\n150,zero\n")
    rc, out, err = run("sweep", NAVION, "--trim", "level", "--points", path)
    check(rc == 2 and "line 3, column gamma: 'zero'" in err, "a bad value named: %s" % err.strip())
    with open(path, "w") as f:
        f.write("V,gamma\n110\n")
    rc, out, err = run("sweep", NAVION, "--trim", "level", "--points", path)
    check(rc == 2 and "line 2: 1 values for 2 columns" in err, "a short row: %s" % err.strip())


def test_progress():
    script = shutil.which("script")
    if not script:
        print("skipped: no script(1) (util-linux) to fake a terminal")
        sys.exit(SKIP)
    out = work("progress.csv")
    args = " ".join([AEROLIN, "sweep", NAVION] + ENVELOPE + ["-o", out])
    p = subprocess.run([script, "-qec", args, "/dev/null"], cwd=SRC, capture_output=True,
                       timeout=1200)
    shown = p.stdout.decode(errors="replace")  # bytes: a text stream would turn \r into \n
    check(p.returncode == 0, "under a terminal: exit 0")
    check("\r[" in shown and "points/s ETA" in shown and "85/85" in shown,
          "a progress bar with count, rate and ETA on a terminal: %r" % shown[-200:])
    _, err = sweep(*ENVELOPE, "-o", out)
    check("\r" not in err and "ETA" not in err and err.count("\n") == 1,
          "no bar when stderr is no terminal: %r" % err)


def test_json():
    js, _ = sweep(*ENVELOPE, "--format", "json")
    d = json.loads(js)
    keys = ["schema", "kind", "model", "trim", "problem", "npoints", "nfailed", "nrestarted",
            "axes_frame", "modes_system", "axes", "line_axis", "free", "outputs", "branches",
            "points"]
    check(list(d) == keys, "the documented keys in order: %s" % list(d))
    check(d["kind"] == "sweep" and d["model"] == "navion" and d["trim"] == "level" and
          d["npoints"] == 85 and d["line_axis"] == "V", "header values")
    check([a["name"] for a in d["axes"]] == ["gamma", "V"] and d["axes"][1]["spec"] == "90:250:10"
          and d["axes"][1]["unit"] == "ft/s", "axes")
    check([o["name"] for o in d["outputs"]] == ["X_u", "M_q", "alpha"], "outputs")
    b = d["branches"][0]
    check(set(b) == {"id", "name", "oscillatory", "first_point", "last_point", "npoints",
                     "event", "parents"}, "branch keys")
    p = d["points"][17]
    check(set(p) == {"point", "grid", "status", "message", "iterations", "restarted",
                     "predecessor", "free", "outputs", "modes"} and p["point"] == 17 and
          p["grid"] == {"gamma": -0.02, "V": 90}, "point keys and grid")
    check(set(p["modes"][0]) == {"name", "re", "im", "wn", "zeta", "branch"}, "mode keys")
    _, header, rows = table(sweep(*ENVELOPE)[0])
    check(all(p["free"][c.split(" [")[0]] == num(rows[17][c]) for c in free_columns(header)),
          "JSON and CSV hold the same numbers")


def octave():
    exe = shutil.which("octave-cli") or shutil.which("octave")
    if not exe:
        print("skipped: octave is not installed")
        sys.exit(SKIP)
    return exe


def test_octave():
    exe = octave()
    m, mat = work("sweep.m"), work("sweep.mat")
    sweep(*ENVELOPE, "--format", "m", "-o", m)
    sweep(*ENVELOPE, "--format", "mat", "-o", mat)
    _, header, rows = table(sweep(*ENVELOPE)[0])
    code = ("run('%s'); a = trim_free; g = grid; b = mode_wn; load('%s'); "
            "printf('%%d %%d %%d %%d\\n', size(g), size(trim_free)); "
            "printf('%%.17g %%.17g %%.17g\\n', g(18, 1), g(18, 2), a(18, 1)); "
            "printf('%%d %%d\\n', isequal(a, trim_free), isequaln(b, mode_wn)); "
            "printf('%%s\\n', grid_col_names{2});" % (m, mat))
    p = subprocess.run([exe, "--no-gui", "--quiet", "--norc", "--eval", code],
                       capture_output=True, text=True, timeout=600)
    check(p.returncode == 0, "octave ran the .m and loaded the .mat: %s" % p.stderr[-300:])
    lines = p.stdout.split("\n")
    check(lines[0].split() == ["85", "2", "85", "9"], "grid 85 x 2, trim_free 85 x 9: %s" % lines[0])
    vals = [float(x) for x in lines[1].split()]
    check(vals == [-0.02, 90.0, num(rows[17]["u [ft/s]"])], "point 17 in Octave: %s" % vals)
    check(lines[2].split() == ["1", "1"], ".m and .mat hold the same tables")
    check(lines[3] == "V", "column names")


def test_atomic():
    path = work("keep.csv")
    with open(path, "w") as f:
        f.write("old\n")
    rc, _, _ = run("sweep", NAVION, "--trim", "level", "--grid", "V=1:2", "-o", path)
    check(rc == 2 and open(path).read() == "old\n", "a bad command line leaves -o FILE alone")
    new = work("new.csv")
    if os.path.exists(new):
        os.unlink(new)
    rc, _, _ = run("sweep", NAVION, "--trim", "level", "--grid", "V=100", "--outputs", "nosuch",
                   "-o", new)
    check(rc == 2 and not os.path.exists(new), "no file after a failed set-up")
    sweep("--trim", "level", "--grid", "V=100,110", "-o", path)
    check(open(path).read().startswith("# aerolin sweep"), "a run replaces the file")
    check(not [f for f in os.listdir(WORK) if ".tmp." in f], "no temporary left")


def test_plot():
    if not shutil.which("gnuplot"):
        print("skipped: gnuplot is not installed")
        sys.exit(SKIP)
    png = work("locus.png")
    if os.path.exists(png):
        os.unlink(png)
    sweep("--trim", "level", "--grid", "V=100:250:10", "--plot", png, "-o", work("locus.csv"))
    check(open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "--plot draws a PNG")


def main():
    global AEROLIN, SRC, WORK
    AEROLIN, SRC, WORK, name = sys.argv[1:5]
    globals()["test_" + name]()
    if failures:
        print("%d failed" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
