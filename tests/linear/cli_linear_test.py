"""cli_linear_test.py - `aerolin tf` and `aerolin response` end to end on the trimmed Navion, against numpy/scipy computed from `aerolin linearize --format json` (an independent route to the same A, B, C, D), and their bad-input handling.

Usage: cli_linear_test.py AEROLIN SOURCE_DIR WORK_DIR TEST   (TEST: tf, response or errors)
"""
import json
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import scipy.linalg
    import scipy.signal
except ImportError:
    print("skipped: numpy/scipy not available to", sys.executable)
    sys.exit(77)

AEROLIN, SOURCE, WORK, TEST = sys.argv[1:5]
MODEL = os.path.join(SOURCE, "models", "navion.aero")
TRIM = ["--trim", "level", "--set", "V=176"]
failures = 0


def check(ok, message):
    global failures
    print(("ok   " if ok else "FAIL ") + message)
    if not ok:
        failures += 1


def run(*args, expect=0):
    p = subprocess.run([AEROLIN, *args], capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout[-2000:], p.stderr[-2000:])
        raise SystemExit(f"FAIL aerolin {' '.join(args)}: exit {p.returncode}, expected {expect}")
    return p


def linear_model():
    d = json.loads(run("linearize", MODEL, *TRIM, "--format", "json").stdout)
    arr = lambda k: np.array(d[k], dtype=float)
    return d, arr("A"), arr("B"), arr("C"), arr("D")


def direct(A, b, c, d, s):
    return (c @ np.linalg.solve(s * np.eye(A.shape[0]) - A, b) + d).item()


def test_tf():
    lin, A, B, C, D = linear_model()
    states, inputs, outputs = lin["states"], lin["inputs"], lin["outputs"]
    pairs = [("de", "theta"), ("de", "q"), ("de", "alpha"), ("de", "V"), ("da", "p"), ("dr", "beta")]
    args = []
    for i in sorted({p[0] for p in pairs}):
        args += ["--input", i]
    for o in sorted({p[1] for p in pairs}):
        args += ["--output", o]
    doc = json.loads(run("tf", MODEL, *TRIM, *args, "--format", "json").stdout)
    tables = doc["tables"]
    eig = scipy.linalg.eigvals(A)
    for u, y in pairs:
        iu = inputs.index(u)
        if y in states:
            c, d = np.eye(len(states))[states.index(y)], 0.0
        else:
            c, d = C[outputs.index(y)], D[outputs.index(y), iu]
        b = B[:, iu]
        t = tables[f"{y}_{u}"]
        num, den = np.array(t["data"][0]), np.array(t["data"][1])
        worst = 0.0
        for w in (0.02, 0.1, 0.5, 2.0, 8.0, 30.0):
            g = direct(A, b, c, d, 1j * w)
            worst = max(worst, abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w) - g) / abs(g))
        check(worst <= 1e-8, f"{y}/{u}: num/den reproduce C (jwI - A)^-1 b + d of linearize's model within {worst:.2g}")
        poles = np.array(tables[f"{y}_{u}_poles"]["data"]).reshape(-1, 4)
        # every pole of the minimal realisation is an eigenvalue of the full A
        far = max(min(abs(eig - complex(p[0], p[1]))) for p in poles)
        check(far <= 1e-8, f"{y}/{u}: each of its {len(poles)} poles is an eigenvalue of A (within {far:.2g})")
        # the full-order scipy numerator agrees in G at s = 1 + 1j (a point off every axis)
        sn, sd = scipy.signal.ss2tf(A, b.reshape(-1, 1), c.reshape(1, -1), np.array([[d]]))
        s = 1.0 + 1.0j
        ref = np.polyval(sn[0], s) / np.polyval(sd, s)
        got = np.polyval(num, s) / np.polyval(den, s)
        check(abs(got - ref) <= 1e-8 * abs(ref), f"{y}/{u}: G(1+1j) = scipy.signal.ss2tf's full-order {ref:.6g}")
    # the longitudinal pairs are 4th order, the lateral ones too: the other axis is removed
    for u, y in pairs:
        order = len(tables[f"{y}_{u}"]["data"][1]) - 1
        check(order == 4, f"{y}/{u}: minimal order {order} = 4 (the other axis's modes removed)")
    # q/de has the zero at the origin of q = d(theta)/dt, theta/de not
    zq = np.array(tables["q_de_zeros"]["data"]).reshape(-1, 4)
    check(any(abs(complex(z[0], z[1])) < 1e-9 for z in zq), "q/de has a zero at s = 0 (q = s theta)")
    # text: the CR-2144 line of every pair
    text = run("tf", MODEL, *TRIM, "--input", "de", "--output", "theta").stdout
    check("G(s) = " in text and "[s^2 + 2(" in text and "minimal realisation: 4 of 8" in text,
          "text report: the factored line, second-order factors, the minimal order")
    full = run("tf", MODEL, *TRIM, "--input", "de", "--output", "theta", "--full").stdout
    check("(s^8 first)" in full and "note:" in full,
          "--full: 8th order, and the coinciding pole-zero pairs are noted")


def columns(table):
    return {n: np.array(table["data"])[:, k] for k, n in enumerate(table["col_names"])}


def test_response():
    lin, A, B, C, D = linear_model()
    states, inputs, outputs = lin["states"], lin["inputs"], lin["outputs"]
    nx = len(states)
    Cf = np.vstack([np.eye(nx), C])
    iu = inputs.index("de")
    amp = np.pi / 180
    Df = np.vstack([np.zeros((nx, 1)), D[:, [iu]]])
    sys_de = scipy.signal.StateSpace(A, B[:, [iu]], Cf, Df)
    names = states + outputs
    # step: scipy.signal.lsim with a held input (ZOH-exact for a constant)
    doc = json.loads(run("response", MODEL, *TRIM, "--kind", "step", "--input", "de", "--amplitude",
                         "1deg", "--duration", "10", "--dt", "0.05", "--format", "json").stdout)
    col = columns(doc["tables"]["step"])
    t = col["t"]
    check(len(t) == 201 and abs(t[-1] - 10) < 1e-12, f"step: {len(t)} samples from 0 to 10 s")
    _, yref, _ = scipy.signal.lsim(sys_de, amp * np.ones_like(t), t)
    worst = max(np.max(np.abs(col[n] - yref[:, k])) / max(1e-12, np.max(np.abs(yref[:, k])))
                for k, n in enumerate(names) if np.max(np.abs(yref[:, k])) > 1e-9)
    check(worst <= 1e-6, f"step of de = 1 deg: every state and output = scipy.signal.lsim within {worst:.2g} (relative)")
    # impulse: x(0+) = B amp, then free
    doc = json.loads(run("response", MODEL, *TRIM, "--kind", "impulse", "--input", "de",
                         "--duration", "5", "--dt", "0.1", "--format", "json").stdout)
    col = columns(doc["tables"]["impulse"])
    sys_free = scipy.signal.StateSpace(A, B[:, [iu]], Cf, np.zeros((nx + len(outputs), 1)))
    _, yref, _ = scipy.signal.lsim(sys_free, np.zeros_like(col["t"]), col["t"], X0=B[:, iu])
    err = np.max(np.abs(col["q"] - yref[:, states.index("q")])) / np.max(np.abs(yref[:, states.index("q")]))
    check(err <= 1e-6, f"impulse of de: q = the free response from x0 = B e_de within {err:.2g}")
    # initial condition, CSV, absolute values
    out = os.path.join(WORK, "initial.csv")
    run("response", MODEL, *TRIM, "--kind", "initial", "--x0", "w=2", "--x0", "p=0.1", "--duration", "3",
        "--dt", "0.5", "--absolute", "--format", "csv", "-o", out)
    lines = [l for l in open(out) if l.strip() and not l.startswith("#")]
    header = [h.split(" [")[0] for h in lines[0].strip().split(",")]
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:8]])
    x0 = np.zeros(nx)
    x0[states.index("w")], x0[states.index("p")] = 2.0, 0.1
    xs = np.array([scipy.linalg.expm(A * tk) @ x0 for tk in data[:, 0]])
    point = lin["point"]
    trim_x = np.array([point[s] for s in states]) if isinstance(point, dict) else np.array(point[:nx])
    errs = [np.max(np.abs(data[:, header.index(s)] - trim_x[k] - xs[:, k])) for k, s in enumerate(states)]
    check(len(data) == 7 and max(errs) <= 1e-9,
          f"initial w=2, p=0.1, --absolute, CSV: trim + e^(At) x0 (expm) within {max(errs):.2g}")


def test_errors():
    out = os.path.join(WORK, "never.json")
    p = run("response", MODEL, *TRIM, "--kind", "step", "--input", "nosuch", "--duration", "1", "--dt", "0.1",
            "--format", "json", "-o", out, expect=2)
    check("unknown input 'nosuch'" in p.stderr and not os.path.exists(out),
          "response --input nosuch: exit 2, says so, no output file")
    p = run("response", MODEL, "--kind", "ramp", "--input", "de", "--duration", "1", "--dt", "0.1", expect=2)
    check("unknown response kind 'ramp'" in p.stderr, "response --kind ramp: exit 2")
    p = run("response", MODEL, "--kind", "step", "--input", "de", "--dt", "0.1", expect=2)
    check("--duration" in p.stderr, "response without --duration: exit 2")
    p = run("response", MODEL, "--kind", "step", "--input", "de", "--duration", "1", "--dt", "0", expect=2)
    check("bad --dt" in p.stderr, "response --dt 0: exit 2")
    p = run("response", MODEL, "--kind", "initial", "--x0", "de=1", "--duration", "1", "--dt", "0.1", expect=2)
    check("not a state" in p.stderr, "response --x0 of an input: exit 2")
    p = run("response", MODEL, "--kind", "step", "--input", "de", "--duration", "1", "--dt", "0.1",
            "--format", "mat", expect=2)
    check("needs -o" in p.stderr, "response --format mat without -o: exit 2")
    p = run("tf", MODEL, "--input", "de", "--output", "nosuch", expect=2)
    check("unknown output 'nosuch'" in p.stderr and p.stdout.count("G(s)") == 0, "tf --output nosuch: exit 2")
    p = run("tf", MODEL, "--input", "de", expect=2)
    check("--output" in p.stderr, "tf without --output: exit 2")
    p = run("tf", MODEL, "--input", "de", "--output", "q", "-o", out, expect=2)
    check(not os.path.exists(out), "tf text with -o: exit 2, no file")
    p = run("tf", MODEL, "--input", "de", "--output", "q", "--output", "q", expect=2)
    check("given twice" in p.stderr, "tf --output q twice: exit 2")
    p = run("tf", MODEL, "--input", "de", "--output", "q", "--axes", "stability", expect=2)
    check("do not apply" in p.stderr, "tf --axes stability: refused")


def test_octave():
    """The .m and .mat exports of tf and response read by Octave, checked against Octave's own
    linear algebra on linearize's .m (polyval, expm of the augmented matrix)."""
    octave = shutil.which("octave-cli") or shutil.which("octave")
    if not octave:
        print("skipped: no octave")
        sys.exit(77)
    lin, A, B, C, D = linear_model()
    ide, ith = lin["inputs"].index("de") + 1, lin["states"].index("theta") + 1
    w = lambda name: os.path.join(WORK, name)
    run("linearize", MODEL, *TRIM, "--format", "m", "-o", w("lin.m"))
    run("tf", MODEL, *TRIM, "--input", "de", "--output", "theta", "--format", "m", "-o", w("tf.m"))
    run("tf", MODEL, *TRIM, "--input", "de", "--output", "theta", "--format", "mat", "-o", w("tf.mat"))
    run("response", MODEL, *TRIM, "--kind", "step", "--input", "de", "--amplitude", "0.01",
        "--duration", "4", "--dt", "0.1", "--format", "mat", "-o", w("step.mat"))
    script = f"""
run('{w("lin.m")}'); run('{w("tf.m")}');
num = theta_de(1,:); den = theta_de(2,:);
worst = 0;
for om = [0.05 0.3 1 3 10]
  s = 1i*om; g = (s*eye(8) - A) \\ B(:,{ide}); g = g({ith});
  worst = max(worst, abs(polyval(num, s)/polyval(den, s) - g)/abs(g));
end
printf('tf_m_error %.3g\\n', worst);
p = sortrows([real(roots(den)) imag(roots(den))]); q = sortrows(theta_de_poles(:,1:2));
printf('roots_error %.3g\\n', max(abs(p(:) - q(:))));
mat = load('{w("tf.mat")}');
printf('mat_equal %d\\n', isequal(mat.theta_de, theta_de) && isequal(mat.theta_de_zeros, theta_de_zeros));
r = load('{w("step.mat")}'); t = r.step(:,1); th = r.step(:,1+{ith});
M = [A B(:,{ide}); zeros(1,9)]; e = 0;
for k = 1:numel(t)
  z = expm(M*t(k)) * [zeros(8,1); 0.01]; e = max(e, abs(z({ith}) - th(k)));
end
printf('step_error %.3g of %.3g\\n', e, max(abs(th)));
printf('step_cols %d\\n', numel(r.step_col_names));
"""
    p = subprocess.run([octave, "--no-gui", "--quiet", "--no-window-system", "--eval", script],
                       capture_output=True, text=True, timeout=240)
    vals = {}
    for line in p.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2:
            vals[parts[0]] = float(parts[1])
    if "step_cols" not in vals:
        print(p.stdout, p.stderr)
    check(vals.get("tf_m_error", 1) <= 1e-8, f"Octave: tf.m's num/den = (jwI - A) \\ B of lin.m within {vals.get('tf_m_error')}")
    check(vals.get("roots_error", 1) <= 1e-8, f"Octave: roots(den) = the poles table within {vals.get('roots_error')}")
    check(vals.get("mat_equal") == 1, "Octave: tf.mat holds the same tables as tf.m")
    check(vals.get("step_error", 1) <= 1e-10, f"Octave: step.mat's theta = expm([A b; 0 0] t) within {vals.get('step_error')}")
    check(vals.get("step_cols") == 1 + len(lin["states"]) + len(lin["outputs"]), "Octave: step.mat's column names")


os.makedirs(WORK, exist_ok=True)
{"tf": test_tf, "response": test_response, "errors": test_errors, "octave": test_octave}[TEST]()
print(f"{failures} failed")
sys.exit(1 if failures else 0)
