#!/usr/bin/python3
"""exports_test.py - the exports read by their real clients: Python (json, csv, numpy, scipy) and Octave (run, load, dlmread, ss, step).

Usage: exports_test.py TEST ARGS...   (run by Debian's /usr/bin/python3, which has numpy and scipy)
  sample_python DIR         the writer's sample document (export_sample.h) from DIR/sample.{json,csv}
  sample_octave DIR         Octave runs check_sample.m on DIR
  cli AEROLIN SRC WORK NAME the aerolin command's --format csv|m|mat|json on the Navion (NAME below)
Exit 77 (CTest SKIP_RETURN_CODE) when a client is not installed: numpy/scipy, or octave-cli.
Expected values come from the sample's definition (written again below) or from aerolin's JSON
modes, which tests/cli3 checks against NASA CR-96008; never from the file being checked.
"""
import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SKIP = 77
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def need_numpy():
    try:
        import numpy  # noqa: F401
        import scipy.linalg  # noqa: F401
        import scipy.signal  # noqa: F401
    except ImportError as e:
        print("skipped: %s has no numpy/scipy (%s); install python3-numpy python3-scipy"
              % (sys.executable, e))
        sys.exit(SKIP)


def octave():
    exe = shutil.which("octave-cli") or shutil.which("octave")
    if not exe:
        print("skipped: octave is not installed (apt-get install octave octave-control)")
        sys.exit(SKIP)
    return exe


def run_octave(*args, cwd=None):
    """octave-cli on a script file or --eval code; returns (status, stdout, stderr)."""
    p = subprocess.run([octave(), "--no-gui", "--quiet", "--norc"] + list(args), cwd=cwd,
                       capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


# ---- the writer's sample document (tests/exports/export_sample.h) -------------------------------

SAMPLE_M = [[1 / 3, -0.0, 4.9406564584124654e-324], [1e308, -2.5e-300, math.pi]]
SAMPLE_V = [0.1, 0.2, 0.1 + 0.2]


def same(a, b):
    """Exact equality of doubles, NaN equal to NaN and -0 apart from 0."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1, a) == math.copysign(1, b)


def csv_blocks(text):
    """The CSV file's tables: name -> (comment, rows of fields); '#' lines start a block."""
    blocks, name = {}, None
    for line in text.splitlines():
        if line.startswith("# table "):
            name = line[len("# table "):].split(":")[0]
            blocks[name] = (line, [])
        elif line.startswith("#") or not line:
            continue
        else:
            blocks[name][1].append(next(csv.reader([line])))
    return blocks


def test_sample_python(d):
    need_numpy()
    import numpy as np
    doc = json.load(open(os.path.join(d, "sample.json")))
    check(doc["document"] == 1 and doc["model"] == "sample" and doc["kind"] == "test",
          "JSON document 1, model and kind")
    m = doc["tables"]["M"]
    check(m["rows"] == 2 and m["cols"] == 3 and m["row_names"] == ["u", "L'_beta"]
          and m["col_names"] == ["a,b", 'q"x', "#c"] and m["row_units"] == ["ft/s", ""]
          and m["col_units"] == ["1/s", "rad", ""], "JSON M names and units")
    got = np.array(m["data"], dtype=float)
    # json reads "-0" as the integer 0: the values are exact, the sign of zero is not kept
    check(got.shape == (2, 3) and all(float(got[i, j]) == SAMPLE_M[i][j]
                                      for i in range(2) for j in range(3)),
          "JSON M exact as a numpy array")
    check(doc["tables"]["N"]["data"] == [[None, None, 7]], "JSON NaN and -Inf are null")
    check(doc["tables"]["E"]["data"] == [] and doc["tables"]["E"]["rows"] == 0, "JSON empty table")
    check(doc["tables"]["V"]["row_names"] is None and doc["tables"]["V"]["description"] is None,
          "JSON absent names and description are null")

    text = open(os.path.join(d, "sample.csv")).read()
    blocks = csv_blocks(text)
    check(list(blocks) == ["M", "V", "E", "N", "A", "B", "C", "D"], "CSV blocks in order: %s"
          % list(blocks))
    comment, rows = blocks["M"]
    check(rows[0] == ["M", "a,b [1/s]", 'q"x [rad]', "#c"], "CSV M header: %s" % rows[0])
    check([r[0] for r in rows[1:]] == ["u [ft/s]", "L'_beta"], "CSV M row labels")
    check(all(same(float(rows[1 + i][1 + j]), SAMPLE_M[i][j]) for i in range(2) for j in range(3)),
          "CSV M exact (-0 kept)")
    n = blocks["N"][1]
    check(n[0] == ["1", "2", "3"] and math.isnan(float(n[1][0])) and float(n[1][1]) == -math.inf,
          "CSV N: numbered columns, NaN and -Inf")
    # numpy reads a block (here the time column V) with its header as field names; skip_header
    # passes the "# table" line, which names=True would otherwise take for the names
    start = text.index("# table V")
    block = text[start:text.index("\n\n", start)]
    v = np.genfromtxt(io.StringIO(block), delimiter=",", names=True, skip_header=1)
    check(v.dtype.names == ("t_s",) and [float(x) for x in v["t_s"]] == SAMPLE_V,
          "np.genfromtxt reads V exactly (field %s)" % (v.dtype.names,))
    # and a matrix block as numbers: the comment and header lines and the row names skipped
    start = text.index("# table A")
    block = text[start:text.index("\n\n", start)]
    a = np.genfromtxt(io.StringIO(block), delimiter=",", skip_header=2,
                      usecols=(1, 2))
    check(a.tolist() == [[0, 1], [-4, -0.4]], "np.genfromtxt reads A")


def test_sample_octave(d):
    status, out, err = run_octave(os.path.join(HERE, "check_sample.m"), d)
    sys.stdout.write(out)
    check(status == 0 and "all passed" in out, "Octave check_sample.m (status %d)\n%s" % (status, err))


# ---- the aerolin command on the Navion ------------------------------------------------------------

NAVION = "models/navion.aero"
TRIM = ["--trim", "level", "--set", "V=176"]


def aerolin(*args, expect=0):
    """Runs the aerolin command in the source tree; returns (status, stdout, stderr)."""
    p = subprocess.run([AEROLIN] + list(args), cwd=SRC, capture_output=True, text=True, timeout=1200)
    if expect is not None and not check(p.returncode == expect, "aerolin %s exits %d (got %d)"
                                        % (" ".join(args), expect, p.returncode)):
        sys.stdout.write(p.stderr[-2000:])
    return p.returncode, p.stdout, p.stderr


def reference_json(cmd="linearize"):
    """The JSON report of the same linearisation: the eigenvalues (from its modes) and matrices
    every export is compared with (tests/cli3 checks these modes against NASA CR-96008)."""
    status, out, err = aerolin(cmd, NAVION, *TRIM, "--format", "json")
    doc = json.loads(out)
    path = os.path.join(WORK, cmd + ".json")
    with open(path, "w") as f:
        f.write(out)
    return doc, path


def json_eigenvalues(doc):
    """The modes as eigenvalues: re alone for a real mode, re +- i im for a pair."""
    ev = []
    for m in doc["modes"]:
        ev += [complex(m["re"], m["im"]), complex(m["re"], -m["im"])] if m["im"] else [m["re"]]
    return sorted(ev, key=lambda z: (round(z.real, 9), z.imag))


def octave_check(code, what):
    status, out, err = run_octave("--eval", code, cwd=WORK)
    sys.stdout.write(out)
    check(status == 0 and "OCTAVE-OK" in out, "%s (status %d)\n%s" % (what, status, err[-3000:]))


# The comparison both Octave tests make: exact matrices and names against the JSON report, eig(A)
# against its modes, and the ss object (its step response settles, for the Navion's stable modes).
OCTAVE_COMPARE = r"""
j = jsondecode(fileread('@JSON@'));
% Octave's jsondecode (RapidJSON without its full-precision flag) may round a 17-digit number to a
% neighbouring double, the .m and .mat never do: equal to 2 ulp here, exact in the .m = .mat test
near = @(x, y) isequal(size(x), size(y)) && all(abs(x(:) - y(:)) <= 2 * eps(abs(y(:))));
ok = near(s.A, j.A) && near(s.B, j.B) && near(s.C, j.C) && near(s.D, j.D);
if ~ok, error('A B C D differ from the JSON report'); end
if ~isequal(s.A_row_names, j.states) || ~isequal(s.B_col_names, j.inputs) || ...
   ~isequal(s.C_row_names, j.outputs) || ~isequal(s.A_row_units, j.state_units)
  error('names or units differ from the JSON report');
end
ev = [];
for k = 1:numel(j.modes)
  m = j.modes(k); if iscell(j.modes), m = j.modes{k}; end
  if m.im, ev = [ev; m.re + 1i*m.im; m.re - 1i*m.im]; else, ev = [ev; m.re]; end
end
e = eig(s.A);
% each eigenvalue of A has its JSON mode within 1e-9 relative, and the counts agree
d = arrayfun(@(z) min(abs(ev - z)) / abs(z), e);
if numel(e) ~= numel(ev) || max(d) > 1e-9
  error('eig(A) differs from the JSON modes: %g', max(d));
end
if ~isfield(s, 'modes') || size(s.modes, 1) ~= numel(j.modes) || ...
   ~near(s.modes(:, 1), arrayfun(@(k) j.modes(k).re, 1:numel(j.modes))') || ...
   ~isequal(s.modes_row_names, arrayfun(@(k) j.modes(k).name, 1:numel(j.modes), 'UniformOutput', false)')
  error('the modes table differs from the JSON modes');
end
printf('eig(A) matches %d JSON eigenvalues (worst %.2g)\n', numel(e), max(d));
"""


def test_cli_octave_m():
    doc, jpath = reference_json()
    mfile = os.path.join(WORK, "navion_lin.m")
    aerolin("linearize", NAVION, *TRIM, "--format", "m", "-o", mfile)
    code = ("run('%s'); w = who(); s = struct(); for k = 1:numel(w), s.(w{k}) = eval(w{k}); end\n"
            % mfile) + OCTAVE_COMPARE.replace("@JSON@", jpath) + r"""
if ~exist('sys', 'var') || ~isa(sys, 'ss'), error('the .m did not build sys'); end
if ~isequal(sys.stname, j.states) || ~isequal(sys.inname, j.inputs), error('ss names'); end
[y, t] = step(sys(:, 2), 5);   % the elevator: every output over 5 s, finite
if isempty(y) || any(~isfinite(y(:))), error('step(sys) gave no finite response'); end
printf('ss with %d states, step: %d samples\n', size(sys.a, 1), numel(t));
disp('OCTAVE-OK');
"""
    octave_check(code, "Octave runs the linearize .m: matrices, eig(A), ss and step")


def test_cli_octave_mat():
    doc, jpath = reference_json("modes")
    mat = os.path.join(WORK, "navion_modes.mat")
    mfile = os.path.join(WORK, "navion_modes.m")
    aerolin("modes", NAVION, *TRIM, "--format", "mat", "-o", mat)
    aerolin("modes", NAVION, *TRIM, "--format", "m", "-o", mfile)
    code = ("s = load('%s');\n" % mat) + OCTAVE_COMPARE.replace("@JSON@", jpath) + r"""
run('%s'); clear ans;
mv = setdiff(who(), {'s', 'j', 'ok', 'ev', 'k', 'm', 'e', 'd', 'sys', 'near'});
if ~isequal(sort(fieldnames(s)), sort(mv)), error('the .mat and the .m define different variables'); end
for k = 1:numel(mv)
  if ~isequaln(s.(mv{k}), eval(mv{k})), error('%%s differs between the .mat and the .m', mv{k}); end
end
pkg load control
sys2 = ss(s.A, s.B, s.C, s.D, 'StateName', s.A_row_names);
[y, t] = step(sys2(:, 2), 2);
if any(~isfinite(y(:))), error('step of the .mat system'); end
disp('OCTAVE-OK');
""" % mfile
    octave_check(code, "Octave loads the modes .mat: matrices, eig(A), modes table, same variables as the .m")


def test_cli_octave_trim():
    status, out, err = aerolin("trim", NAVION, "--kind", "level", "--set", "V=176", "--format", "json")
    jpath = os.path.join(WORK, "trim.json")
    with open(jpath, "w") as f:
        f.write(out)
    mfile = os.path.join(WORK, "navion_trim.m")
    aerolin("trim", NAVION, "--kind", "level", "--set", "V=176", "--format", "m", "-o", mfile)
    code = r"""
run('%s');
j = jsondecode(fileread('%s'));
for k = 1:numel(x0_row_names)
  if x0(k) ~= j.point.(x0_row_names{k}), error('x0 %%s differs', x0_row_names{k}); end
end
for k = 1:numel(u0_row_names)
  if u0(k) ~= j.point.(u0_row_names{k}), error('u0 %%s differs', u0_row_names{k}); end
end
if ~isequal(trim_free_row_names, fieldnames(j.trim.free)), error('free variables'); end
if ~isequal(trim_free(:, 1), cellfun(@(n) j.trim.free.(n), trim_free_row_names)), error('free values'); end
if any(abs(trim_equations(:, 3)) > trim_equations(:, 4)), error('a residual above its tolerance'); end
disp('OCTAVE-OK');
""" % (mfile, jpath)
    octave_check(code, "Octave runs the trim .m: x0, u0, free variables equal the JSON trim document")


def csv_matrix(blocks, name, row_labels, col_labels):
    """The block's numbers, checking its header and row labels."""
    comment, rows = blocks[name]
    check(rows[0] == [name] + col_labels, "CSV %s header: %s" % (name, rows[0][:4]))
    check([r[0] for r in rows[1:]] == row_labels, "CSV %s row labels" % name)
    return [[float(x) for x in r[1:]] for r in rows[1:]]


def test_cli_python():
    need_numpy()
    import numpy as np
    import scipy.linalg
    import scipy.signal
    doc, jpath = reference_json()
    # JSON: scipy's state space and eigenvalues against the report's own modes
    A, B, C, D = (np.array(doc[k], dtype=float) for k in "ABCD")
    sysj = scipy.signal.StateSpace(A, B, C, D)
    ev = sorted(scipy.linalg.eig(A)[0], key=lambda z: (round(z.real, 9), z.imag))
    want = json_eigenvalues(doc)
    worst = max(min(abs(w - z) for w in want) / abs(z) for z in ev)
    check(len(ev) == len(want) and worst < 1e-9,
          "scipy.linalg.eig(A) of the JSON agrees with its %d modes (worst %.2g)" % (len(want), worst))
    # the StateSpace object carries them: its zero-order-hold discretisation at dt has the
    # eigenvalues exp(lambda dt) of the JSON's modes, and a simulation of it runs
    dt = 0.05
    ad = scipy.signal.StateSpace(A, B, C, D).to_discrete(dt).A
    evd = scipy.linalg.eigvals(ad)
    worst_d = max(min(abs(np.exp(w * dt) - z) for w in want) for z in evd)
    check(worst_d < 1e-9, "StateSpace(JSON).to_discrete: eigenvalues exp(lambda dt) of the JSON "
          "modes (worst %.2g)" % worst_d)
    t = np.linspace(0, 2, 41)
    u = np.zeros((len(t), B.shape[1]))
    u[:, doc["inputs"].index("de")] = 0.01
    tout, y, x = scipy.signal.lsim(sysj, u, t)
    check(y.shape == (len(t), C.shape[0]) and np.all(np.isfinite(y)) and abs(x[-1]).max() > 0,
          "scipy.signal.lsim of an elevator step runs")
    fd, names = doc["flight_derivatives"], doc["flight_derivative_names"]
    check(names["Lp_beta"] == "L'_beta" and "Lp_beta" in fd and "L'_beta" not in fd,
          "JSON flight derivatives keyed by identifiers (Lp_beta), named L'_beta")

    # CSV: the same matrices exactly, labelled with names and units
    status, out, err = aerolin("linearize", NAVION, *TRIM, "--format", "csv")
    blocks = csv_blocks(out)
    lab = lambda names, units: [n + (" [%s]" % u if u else "") for n, u in zip(names, units)]
    xs, us = lab(doc["states"], doc["state_units"]), lab(doc["inputs"], doc["input_units"])
    ys = lab(doc["outputs"], doc["output_units"])
    M = {"A": csv_matrix(blocks, "A", xs, xs), "B": csv_matrix(blocks, "B", xs, us),
         "C": csv_matrix(blocks, "C", ys, xs), "D": csv_matrix(blocks, "D", ys, us)}
    check(all(M[k] == doc[k] for k in "ABCD"), "CSV A, B, C, D equal the JSON's exactly")
    sysc = scipy.signal.StateSpace(*(np.array(M[k]) for k in "ABCD"))
    check(np.array_equal(sysc.A, sysj.A) and np.array_equal(sysc.C, sysj.C),
          "scipy.signal.StateSpace from the CSV = from the JSON")
    x0 = [float(r[1]) for r in blocks["x0"][1][1:]]
    check(x0 == [doc["point"][s] for s in doc["states"]], "CSV x0 is the JSON point's states")
    modes = blocks["modes"][1]
    check([r[0] for r in modes[1:]] == [m["name"] for m in doc["modes"]] and
          [float(r[1]) for r in modes[1:]] == [m["re"] for m in doc["modes"]],
          "CSV modes: names and real parts as in the JSON")
    fdc = {r[0]: float(r[1]) for r in blocks["flight_derivatives"][1][1:]}
    check(fdc == {names[k]: v for k, v in fd.items()}, "CSV flight derivatives (display names)")
    # numpy reads a block by the comment's line range
    start = out.index("# table A")
    a = np.genfromtxt(io.StringIO(out[start:out.index("\n\n", start)]), delimiter=",",
                      skip_header=2, usecols=range(1, len(xs) + 1))
    check(np.array_equal(a, A), "np.genfromtxt reads the CSV's A")
    # the .mat through scipy.io: the same matrices, names as cells of strings
    import scipy.io
    mat = os.path.join(WORK, "navion.mat")
    aerolin("linearize", NAVION, *TRIM, "--format", "mat", "-o", mat)
    m = scipy.io.loadmat(mat)
    check(all(np.array_equal(m[k], np.array(doc[k], dtype=float).reshape(m[k].shape)) for k in "ABCD")
          and [str(c[0]) for c in m["A_row_names"].ravel()] == doc["states"],
          "scipy.io.loadmat of the .mat: A, B, C, D exact, state names")


def listing(d):
    return sorted(os.listdir(d)) if os.path.isdir(d) else []


def test_cli_atomic():
    d = os.path.join(WORK, "atomic")
    os.makedirs(d, exist_ok=True)
    for name in listing(d):
        os.unlink(os.path.join(d, name))
    # -o into a missing directory: failure, no file, nothing on stdout
    status, out, err = aerolin("linearize", NAVION, "--format", "csv", "-o",
                               os.path.join(d, "missing", "x.csv"), expect=1)
    check(out == "" and "No such file" in err and listing(d) == [],
          "-o into a missing directory: a message, no file (%s)" % err.strip())
    # mat needs a file: exit 2 before any work, nothing on stdout
    for cmd in ("linearize", "modes", "trim"):
        extra = ["--kind", "level", "--set", "V=176"] if cmd == "trim" else []
        status, out, err = aerolin(cmd, NAVION, *extra, "--format", "mat", expect=2)
        check(out == "" and "-o FILE" in err, "%s --format mat to stdout: usage error" % cmd)
        status, out, err = aerolin(cmd, NAVION, *extra, "--format", "mat", "-o", "-", expect=2)
        check(out == "" and "-o FILE" in err, "%s --format mat -o -: usage error" % cmd)
        status, out, err = aerolin(cmd, NAVION, *extra, "--format", "xls", expect=2)
        check(out == "" and "unknown format 'xls'" in err, "%s --format xls: exit 2" % cmd)
    status, out, err = aerolin("linearize", NAVION, "--format", "json", "-o",
                               os.path.join(d, "x.json"), expect=2)
    check(listing(d) == [], "-o with json is refused (json goes to stdout), no file")
    # a target that is not a regular file (a device, a FIFO) is never replaced by the rename
    fifo = os.path.join(d, "fifo")
    os.mkfifo(fifo)
    status, out, err = aerolin("linearize", NAVION, "--format", "csv", "-o", fifo, expect=1)
    import stat
    check(stat.S_ISFIFO(os.stat(fifo).st_mode) and "not a regular file" in err and
          sorted(listing(d)) == ["fifo"], "-o onto a FIFO: refused, the FIFO stays (%s)" % err.strip())
    os.unlink(fifo)
    # a failed trim writes nothing, and an existing file stays as it was
    keep = os.path.join(d, "keep.csv")
    with open(keep, "w") as f:
        f.write("old\n")
    cap = ["--kind", "level", "--set", "V=176", "--free", "thrust[0,100]"]
    for fmt in ("csv", "m", "mat"):
        aerolin("trim", NAVION, *cap, "--format", fmt, "-o", keep, expect=1)
        aerolin("linearize", NAVION, "--trim", *cap[1:], "--format", fmt, "-o", keep, expect=1)
    check(open(keep).read() == "old\n" and listing(d) == ["keep.csv"],
          "failed trims leave the existing file as it was, no temporary: %s" % listing(d))
    # a successful write replaces it, and leaves no temporary
    aerolin("linearize", NAVION, "--format", "csv", "-o", keep)
    check(open(keep).read().startswith("# aerolin linearize, model navion\n") and
          listing(d) == ["keep.csv"], "a successful write replaces the file, no temporary")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    test = sys.argv[1]
    if test == "sample_python":
        test_sample_python(sys.argv[2])
    elif test == "sample_octave":
        test_sample_octave(sys.argv[2])
    elif test == "cli" and len(sys.argv) == 6:
        global AEROLIN, SRC, WORK
        AEROLIN, SRC, WORK = sys.argv[2], sys.argv[3], sys.argv[4]
        os.makedirs(WORK, exist_ok=True)
        name = sys.argv[5]
        if name.startswith("octave"):
            octave()
        globals()["test_cli_" + name]()
    else:
        sys.exit("unknown test " + test)
    if failures:
        print("%d failure(s)" % len(failures))
        sys.exit(1)


if __name__ == "__main__":
    main()
