#!/usr/bin/env python3
"""simulate_test.py - `aerolin simulate` end to end (tests/sim).

  simulate_test.py AEROLIN SRC WORK bad      bad specs and options: exit 2, the message names the
                                             spec, nothing on stdout, no -o file
  simulate_test.py AEROLIN SRC WORK table_domain   a clamped table argument leaving its data
  simulate_test.py AEROLIN SRC WORK domain   a right-hand side leaving its domain: exit 1, the
                                             message names f[y] and t = 1, the rows before it kept
  simulate_test.py AEROLIN SRC WORK navion   the Navion trimmed level: small and large elevator
                                             doublets, nonlinear vs the --linear columns, CSV and JSON
  simulate_test.py AEROLIN SRC WORK scipy    the same doublets against scipy.signal.lsim of the
                                             linearize JSON (Debian's python3 with numpy and scipy;
                                             exit 77 = skipped without them)
  simulate_test.py AEROLIN SRC WORK octave   --format mat and m read by octave-cli: the table, its
                                             column names and the doublet's nonlinear vs linear
                                             pitch rate (exit 77 = skipped without octave-cli)
Every run has its own compiled-model cache in WORK.
"""
import csv
import io
import json
import math
import os
import subprocess
import sys

failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL: " + what)


def run(aerolin, work, args):
    env = dict(os.environ)
    env["AEROLIN_CACHE_DIR"] = os.path.join(work, "cache")
    p = subprocess.run([aerolin, "simulate"] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout, p.stderr


def read_csv_table(text):
    """The first table of an aerolin CSV document: names, units, rows (floats)."""
    lines = [l for l in text.splitlines()]
    start = next(i for i, l in enumerate(lines) if l and not l.startswith("#"))
    header = next(csv.reader([lines[start]]))
    names, units = [], []
    for h in header:
        if h.endswith("]") and " [" in h:
            n, u = h[:-1].split(" [", 1)
        else:
            n, u = h, ""
        names.append(n)
        units.append(u)
    rows = []
    for l in lines[start + 1:]:
        if not l.strip():
            break
        rows.append([float(v) for v in next(csv.reader([l]))])
    return names, units, rows


def test_bad(aerolin, src, work):
    navion = os.path.join(src, "models", "navion.aero")
    out = os.path.join(work, "bad.csv")
    cases = [
        (["--input", "de=doublet:amp=1deg,width=0"], "input spec 'de=doublet:amp=1deg,width=0': width must be > 0"),
        (["--input", "elevator=step:amp=1"], "input spec 'elevator=step:amp=1': 'elevator' is not an input of model navion"),
        (["--input", "de=ramp:amp=1"], "input spec 'de=ramp:amp=1': unknown signal 'ramp'"),
        (["--input", "thrust=step:amp=1deg"], "input thrust is in lbf, not an angle"),
        (["--input", "de=csv:file=/nonexistent.csv"], "input spec 'de=csv:file=/nonexistent.csv': cannot open"),
        (["--input", "de=step:amp=1deg", "--limit", "alpha"], "bad --limit 'alpha'"),
        (["--input", "de=step:amp=1deg", "--limit", "nosuch=0,1"], "'nosuch' is not a state, output or input"),
        (["--input", "de=step:amp=1deg", "--rtol", "2"], "bad --rtol '2'"),
        (["--input", "de=step:amp=1deg", "--dt", "0"], "bad --dt '0'"),
    ]
    for extra, message in cases:
        if os.path.exists(out):
            os.remove(out)
        rc, so, se = run(aerolin, work, [navion, "--trim", "level", "--set", "V=176", "--duration", "1",
                                          "-o", out] + extra)
        check(rc == 2, "%s: exit %d (expected 2): %s" % (extra, rc, se))
        check(message in se, "%s: stderr names the problem (%r): %s" % (extra, message, se))
        check(so == "" and not os.path.exists(out), "%s: no output" % extra)
    rc, so, se = run(aerolin, work, [navion, "--input", "de=step:amp=1deg"])
    check(rc == 2 and "--duration" in se and so == "", "missing --duration: %d %s" % (rc, se))
    rc, so, se = run(aerolin, work, [navion, "--duration", "1", "--input", "de=step:amp=1deg",
                                     "--format", "mat"])
    check(rc == 2 and "mat needs -o" in se, "mat to stdout: %d %s" % (rc, se))


def test_domain(aerolin, src, work):
    model = os.path.join(src, "tests", "sim", "domain.aero")
    out = os.path.join(work, "domain.csv")
    rc, so, se = run(aerolin, work, [model, "--point", "start", "--duration", "3", "--dt", "0.1", "-o", out])
    check(rc == 1, "domain: exit %d (expected 1): %s" % (rc, se))
    check("f[y] is NaN" in se or "fx[y][s] is Inf" in se, "domain: names the element: " + se)
    check("at t = 1 s" in se or "at t = 0.9999" in se or "at t = 1.0000" in se, "domain: names the time: " + se)
    with open(out) as f:
        names, units, rows = read_csv_table(f.read())
    check(names[:3] == ["t", "s", "y"] and units[0] == "s", "domain: columns %s" % names)
    check(10 <= len(rows) <= 11 and abs(rows[-1][0] - (len(rows) - 1) * 0.1) < 1e-9,
          "domain: %d rows before the stop" % len(rows))
    check(all(math.isfinite(v) for r in rows for v in r), "domain: only finite rows")


def test_table_domain(aerolin, src, work):
    """A clamped table's argument beyond its breakpoints by more than the margin stops the run
    (ABI 5 table_args), naming the table and the argument; a wider margin stops later, a negative
    one never. s = t, breakpoints [0, 1]: the stop is the first sample past 1 + margin."""
    model = os.path.join(src, "tests", "sim", "table_domain.aero")
    for margin, stop in ((None, 1.5), ("2", 3.0), ("-1", None)):
        out = os.path.join(work, "table_domain_%s.csv" % margin)
        args = [model, "--point", "start", "--duration", "4", "--dt", "0.1", "-o", out]
        if margin is not None:
            args += ["--table-margin", margin]
        rc, so, se = run(aerolin, work, args)
        with open(out) as f:
            names, units, rows = read_csv_table(f.read())
        if stop is None:
            check(rc == 0 and abs(rows[-1][0] - 4) < 1e-12, "margin -1: no check, the whole run")
            continue
        check(rc == 1 and "table C argument 1 (S)" in se and "outside its breakpoints [0, 1]" in se,
              "margin %s: exit %d, names the table and argument: %s" % (margin, rc, se))
        t_end = rows[-1][0]
        check(stop < t_end <= stop + 0.1 + 1e-9, "margin %s: stops at the first sample past "
              "s = %g (t = %g)" % (margin, stop, t_end))
        s_col = names.index("s")
        check(all(abs(r[s_col] - r[0]) < 1e-6 for r in rows), "s = t in every row")


def doublet(aerolin, src, work, amp_deg, fmt="csv"):
    navion = os.path.join(src, "models", "navion.aero")
    rc, so, se = run(aerolin, work, [navion, "--trim", "level", "--set", "V=176", "--input",
                                     "de=doublet:amp=%gdeg,start=1,width=1" % amp_deg,
                                     "--duration", "10", "--dt", "0.02", "--linear", "--format", fmt])
    check(rc == 0, "navion %g deg: exit %d: %s" % (amp_deg, rc, se))
    return so


def errors(names, rows, states):
    """Per state: the largest |nonlinear - linear| and the largest |linear - trim| (the response)."""
    out = {}
    for s in states:
        i, j = names.index(s), names.index(s + "_linear")
        x0 = rows[0][i]
        err = max(abs(r[i] - r[j]) for r in rows)
        peak = max(abs(r[j] - x0) for r in rows)
        out[s] = (err, peak)
    return out


def test_navion(aerolin, src, work):
    small = read_csv_table(doublet(aerolin, src, work, 0.5))
    large = read_csv_table(doublet(aerolin, src, work, 5.0))
    names, units = small[0], small[1]
    check("q_linear" in names and "alpha_linear" in names and "de" in names, "columns: %s" % names)
    check(units[names.index("q_linear")] == "rad/s", "q_linear unit")
    check(len(small[2]) == 501, "501 samples: %d" % len(small[2]))
    de = names.index("de")
    trim_de = small[2][0][de]
    at = {round(r[0], 6): r[de] - trim_de for r in small[2]}
    check(abs(at[1.5] - math.radians(0.5)) < 1e-15 and abs(at[2.5] + math.radians(0.5)) < 1e-15
          and at[3.5] == 0, "the doublet in the de column")
    states = ["u", "w", "q", "theta", "alpha"]
    es, el = errors(names, small[2], states), errors(large[0], large[2], states)
    for s in states:
        (e1, p1), (e2, p2) = es[s], el[s]
        print("%-6s 0.5 deg: |nl - lin| %.3e of %.3e (%.2f%%); 5 deg: %.3e of %.3e (%.2f%%); ratio %.1f"
              % (s, e1, p1, 100 * e1 / p1, e2, p2, 100 * e2 / p2, e2 / e1))
        check(e1 <= 0.03 * p1, "%s: 0.5 deg doublet within 3%% of the response" % s)
        check(50 < e2 / e1 < 200, "%s: error ratio %.1f (amplitude ratio squared: 100)" % (s, e2 / e1))
    doc = json.loads(doublet(aerolin, src, work, 0.5, "json"))
    sim, solver = doc["tables"]["simulation"], doc["tables"]["solver"]
    check(doc["kind"] == "simulate" and "theta_linear" in sim["col_names"], "json document")
    stats = dict(zip(solver["col_names"], solver["data"][0]))
    check(stats["steps"] > 0 and stats["rhs_evals"] >= stats["steps"] and stats["jac_evals"] > 0
          and stats["restarts"] == 3 and stats["t_end"] == 10, "solver table: %s" % stats)


def test_scipy(aerolin, src, work):
    try:
        import numpy as np
        from scipy import signal
    except ImportError:
        print("skipped: numpy/scipy not available to %s" % sys.executable)
        sys.exit(77)
    navion = os.path.join(src, "models", "navion.aero")
    env = dict(os.environ, AEROLIN_CACHE_DIR=os.path.join(work, "cache"))
    lin = json.loads(subprocess.run([aerolin, "linearize", navion, "--trim", "level", "--set", "V=176",
                                     "--format", "json"], capture_output=True, text=True, env=env,
                                    check=True).stdout)
    A, B = np.array(lin["A"]), np.array(lin["B"])
    check(A.shape == (8, 8) and B.shape == (8, 4), "A, B shapes")
    sys_ = signal.StateSpace(A, B, np.eye(8), np.zeros((8, 4)))
    de = lin["inputs"].index("de")
    err = {}
    for amp in (0.5, 5.0):
        names, units, rows = read_csv_table(doublet(aerolin, src, work, amp))
        t = np.array([r[0] for r in rows])
        du = np.zeros((len(t), 4))
        a = math.radians(amp)
        du[:, de] = np.where((t >= 1) & (t < 2), a, np.where((t >= 2) & (t < 3), -a, 0.0))
        # scipy's lsim interpolates u linearly between samples; hold it (zero order) as the doublet
        # is, by sampling finely
        tf = np.linspace(0, 10, 20001)
        uf = np.zeros((len(tf), 4))
        uf[:, de] = np.where((tf >= 1) & (tf < 2), a, np.where((tf >= 2) & (tf < 3), -a, 0.0))
        _, _, xf = signal.lsim(sys_, uf, tf)
        x_lin = np.array([np.interp(t, tf, xf[:, j]) for j in range(8)]).T
        x_nl = np.array([[r[names.index(s)] for s in lin["states"]] for r in rows])
        dx = x_nl - x_nl[0]
        q = lin["states"].index("q")
        err[amp] = (np.max(np.abs(dx[:, q] - x_lin[:, q])), np.max(np.abs(x_lin[:, q])))
        # aerolin's own linear columns agree with scipy's lsim (to its fine-sampling error)
        q_lin = np.array([r[names.index("q_linear")] for r in rows]) - x_nl[0, q]
        check(np.max(np.abs(q_lin - x_lin[:, q])) < 2e-3 * err[amp][1],
              "%g deg: q_linear vs scipy lsim %.3g" % (amp, np.max(np.abs(q_lin - x_lin[:, q]))))
    (e1, p1), (e2, p2) = err[0.5], err[5.0]
    print("q vs scipy lsim: 0.5 deg %.3e of %.3e, 5 deg %.3e of %.3e, ratio %.1f" % (e1, p1, e2, p2, e2 / e1))
    check(e1 <= 0.03 * p1, "0.5 deg: nonlinear q within 3%% of scipy's linear response")
    check(50 < e2 / e1 < 200, "error ratio %.1f (100 expected)" % (e2 / e1))


def test_octave(aerolin, src, work):
    import shutil
    octave = shutil.which("octave-cli")
    if not octave:
        print("skipped: no octave-cli")
        sys.exit(77)
    navion = os.path.join(src, "models", "navion.aero")
    files = {}
    for fmt in ("mat", "m"):
        files[fmt] = os.path.join(work, "doublet." + fmt)
        rc, so, se = run(aerolin, work, [navion, "--trim", "level", "--set", "V=176", "--input",
                                         "de=doublet:amp=0.5deg,start=1,width=1", "--duration", "10",
                                         "--dt", "0.02", "--linear", "--format", fmt, "-o", files[fmt]])
        check(rc == 0 and os.path.exists(files[fmt]), "--format %s: %d %s" % (fmt, rc, se))
    script = """
function check_table(simulation, names, solver)
  q = find(strcmp(names, 'q')); ql = find(strcmp(names, 'q_linear'));
  assert(isequal(size(simulation), [501, 41]));
  assert(strcmp(names{1}, 't') && numel(q) == 1 && numel(ql) == 1);
  err = max(abs(simulation(:, q) - simulation(:, ql)));
  peak = max(abs(simulation(:, ql) - simulation(1, ql)));
  assert(err <= 0.03 * peak, 'q: %g of %g', err, peak);
  assert(solver(2) > 0 && solver(1) == 10);
  printf('ok %d rows, q error %.3g of %.3g\\n', rows(simulation), err, peak);
end
load('@MAT@');
check_table(simulation, simulation_col_names, solver);
clear simulation simulation_col_names solver;
run('@M@');
check_table(simulation, simulation_col_names, solver);
""".replace("@MAT@", files["mat"]).replace("@M@", files["m"])
    path = os.path.join(work, "check_sim.m")
    with open(path, "w") as f:
        f.write("1;\n" + script)
    p = subprocess.run([octave, "--no-gui", "--norc", "--quiet", path], capture_output=True, text=True,
                       timeout=300)
    print(p.stdout.strip())
    check(p.stdout.count("ok 501 rows") == 2, "octave read both: %s %s" % (p.stdout, p.stderr))


def main():
    aerolin, src, work, what = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    {"bad": test_bad, "domain": test_domain, "table_domain": test_table_domain,
     "navion": test_navion, "scipy": test_scipy, "octave": test_octave}[what](aerolin, src, work)
    print("%s: %s" % (what, "ok" if failures == 0 else "%d failures" % failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
