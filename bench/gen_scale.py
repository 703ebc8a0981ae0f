#!/usr/bin/env python3
"""gen_scale.py - how the generator's CPU time grows with the model: synthetic models of 32..256 states and 200..1600 lets, and peer-model sizes.

Run by hand (not by ctest), from the source tree, after building aerolin:

    python3 bench/gen_scale.py [--aerolin build/aerolin] [--timeout 300] [--repeat 3] [--sizes 32,64,128,256]
                               [--no-peer] [--no-deep] [--mixed 32,64] [--keep DIR] [--json FILE]
                               [--instructions]

For each model it runs `aerolin gen MODEL -o DIR --stats` once (the model files are written to a
temporary directory first) and reports the child's CPU time (user + sys, from wait4, i.e. the
process alone), its peak RSS, the phase split that --stats prints (ms of wall time inside the
process), and the CPU ratio to the model of half the size. A model that runs longer than --timeout
seconds of wall time is killed and reported as a timeout, so a run cannot hang.

--instructions also runs each model once under valgrind's callgrind and reports the instructions
it executed (Ir): unlike CPU time on a shared machine, that count is the same on every run, so its
ratios per doubling are the ones to compare between two builds (valgrind must be installed; the
runs take about 50 times as long).

The models (deterministic, no randomness between runs):
- scale_N: N/8 coupled rigid bodies of 8 states (u v w p q r phi theta) and 2 inputs each, 6.25 lets
  per state (200 lets at 32 states, 1600 at 256): air data, a chain of coefficient lets, mixes of
  earlier lets of the body and of its neighbours, forces and moments, a spring-damper coupling to
  the neighbouring bodies, 13 parameters per body, one output per body.
- deep_N: the same, but a quarter of the lets form one chain through all bodies (200 links at 256
  states; each link scaled by parameters only, so the Jacobian stays sparse) that every body's
  pitching moment reads: cost that grows with the depth of the let graph shows here.
- mixed_N (only with --mixed): every mix also reads a let of any earlier body, so the Jacobian
  fills in: its rows get longer as N grows (compare the eval ops column: the output's own growth).
- peer_L0 / peer_L4: the size of the peer benchmark model (../shared/PERFORMANCE.md): one 8-state,
  4-input body-axis 6-DOF aircraft with polynomial aerodynamics in alpha, beta, Mach (Prandtl-Glauert),
  rates and controls, every coefficient a parameter: 35 and 424 parameters.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BODY_STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta")


# ---- the synthetic coupled model ---------------------------------------------------------------

class Lcg:
    """A fixed pseudo-random sequence (the same models on every run and machine)."""

    def __init__(self, seed):
        self.s = seed

    def next(self, n):
        self.s = (self.s * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        return (self.s >> 33) % n


def scale_model(nstates, nlets, deep=False, mixed=False):
    """deep: a quarter of the lets form one chain through all bodies (links scaled by parameters
    only, so its derivatives stay sparse), which every body's pitching moment reads. mixed: every
    mix also reads a let of any earlier body, so the Jacobian fills in (rows grow with N)."""
    nb = nstates // 8
    seg = nlets // 4 // nb if deep else 0
    per = nlets // nb            # lets per body; the first bodies take the remainder
    extra = nlets - per * nb
    rnd = Lcg(nstates * 7919 + nlets)
    tag = "deep" if deep else "mixed" if mixed else "scale"
    gpool = [] if mixed else None
    out = ["# %s_%d: %d coupled rigid bodies, %d lets (bench/gen_scale.py)" % (tag, nstates, nb, nlets),
           'model %s_%d "synthetic: %d states, %d lets"' % (tag, nstates, nstates, nlets)]
    out.append("states " + "  ".join("%s%d" % (s, k) for k in range(nb) for s in BODY_STATES))
    out.append("inputs " + "  ".join("de%d da%d" % (k, k) for k in range(nb)))
    out.append("param g = 32.174")
    out.append("param rho = 0.002378")
    for k in range(nb):
        for name, val in (("S", 180 + k), ("m", 85 + 0.1 * k), ("Ix", 1048), ("Iy", 3000), ("Iz", 3530),
                          ("CL0", 0.41), ("CLa", 4.44), ("CD0", 0.05), ("CDk", 0.07), ("Cma", -0.683),
                          ("Cmq", -9.96), ("ks", 2.0 + 0.01 * k), ("cs", 0.3)):
            out.append("param %s%d = %s" % (name, k, val))
    nlet_total = 0
    for k in range(nb):
        n = per + (1 if k < extra else 0)
        lets = body_lets(k, nb, n - seg, rnd, gpool)
        if seg:
            lets = deep_links(k, seg) + lets
            lets[-2] = lets[-2][:-1] + " + 0.001*g_%d)" % ((k + 1) * seg - 1)
        nlet_total += len(lets)
        out.extend(lets)
        out.extend(body_equations(k))
        out.append("output alpha_out%d = atan2(w%d, u%d)" % (k, k, k))
    assert nlet_total == nlets, (nlet_total, nlets)
    point = ", ".join("u%d = %d" % (k, 170 + k) for k in range(nb))
    out.append("point reference { %s }" % point)
    return "\n".join(out) + "\n"


def deep_links(k, seg):
    """Links k*seg .. (k+1)*seg-1 of the global chain g_i (g_0 starts from body 0's alpha)."""
    out = []
    for i in range(k * seg, (k + 1) * seg):
        before = "g_%d" % (i - 1) if i else "atan2(w0, u0)"
        out.append("let g_%d = %s*(1 + 0.001*cs%d) + 0.0001*CD0%d" % (i, before, k, k))
    return out


def body_lets(k, nb, n, rnd, gpool=None):
    """n lets of body k (n >= 20): fixed air data and forces, the rest a chain and mixes."""
    prev, nxt = (k - 1) % nb, (k + 1) % nb
    fixed_head = [
        "let V%d = sqrt(u%d^2 + v%d^2 + w%d^2)" % (k, k, k, k),
        "let al%d = atan2(w%d, u%d)" % (k, k, k),
        "let be%d = asin(v%d/V%d)" % (k, k, k),
        "let qb%d = rho*V%d^2/2" % (k, k),
        "let du%d = u%d - u%d" % (k, prev, k),
        "let dw%d = w%d - w%d" % (k, nxt, k),
        "let dq%d = q%d - q%d" % (k, prev, k),
        "let Fc%d = ks%d*(du%d + dw%d) + cs%d*dq%d" % (k, k, k, k, k, k),
    ]
    nvar = n - len(fixed_head) - 8 - 1   # the tail below, and m_last
    nchain = max(1, nvar // 2)
    nmix = nvar - nchain
    # A chain: each let uses the one before, so its depth grows with the model.
    chain = ["c%d_%d" % (k, j) for j in range(nchain)]
    lets = list(fixed_head)
    for j in range(nchain):
        before = chain[j - 1] if j else "al%d" % k
        lets.append("let %s = %s*(1 + 0.01*al%d) + 0.001*%s%d" % (chain[j], before, k,
                                                                 BODY_STATES[j % 8], k))
    # Mixes of earlier lets of the body and of the neighbours' air data.
    pool = ["V%d" % k, "al%d" % k, "be%d" % k, "qb%d" % k, "Fc%d" % k, "V%d" % prev,
            "al%d" % nxt] + chain
    for j in range(nmix):
        a, b, c = (pool[rnd.next(len(pool))] for _ in range(3))
        if gpool:
            b = gpool[rnd.next(len(gpool))]
        form = rnd.next(4)
        if form == 0:
            e = "%s*%s - 0.5*%s" % (a, b, c)
        elif form == 1:
            e = "(%s + %s)/(2 + %s^2)" % (a, b, c)
        elif form == 2:
            e = "sin(%s)*%s + cos(%s)" % (a, b, c)
        else:
            e = "%s^2*0.01 + %s*%s" % (a, b, c)
        lets.append("let m%d_%d = %s" % (k, j, e))
        pool.append("m%d_%d" % (k, j))
    lets.append("let m%d_last = %s*0.001" % (k, pool[-1]))
    if gpool is not None:
        gpool.extend("m%d_%d" % (k, j) for j in range(nmix))
    lets += [
        "let CL%d = CL0%d + CLa%d*al%d + %s" % (k, k, k, k, chain[-1]),
        "let CD%d = CD0%d + CDk%d*CL%d^2" % (k, k, k, k),
        "let X%d = qb%d*S%d*(CL%d*sin(al%d) - CD%d*cos(al%d)) + Fc%d" % (k, k, k, k, k, k, k, k),
        "let Z%d = -qb%d*S%d*(CL%d*cos(al%d) + CD%d*sin(al%d)) - Fc%d" % (k, k, k, k, k, k, k, k),
        "let Y%d = -qb%d*S%d*0.5*be%d + 0.1*Fc%d" % (k, k, k, k, k),
        "let Lm%d = qb%d*S%d*(-0.07*be%d - 0.4*p%d/V%d + 0.13*da%d)" % (k, k, k, k, k, k, k),
        "let Mm%d = qb%d*S%d*(Cma%d*al%d + Cmq%d*q%d/V%d - 0.87*de%d + m%d_last)" % (
            k, k, k, k, k, k, k, k, k, k),
        "let Nm%d = qb%d*S%d*(0.07*be%d - 0.12*r%d/V%d) + 0.01*Fc%d" % (k, k, k, k, k, k, k),
    ]
    assert len(lets) == n, (len(lets), n)
    return lets


def body_equations(k):
    s = {n: "%s%d" % (n, k) for n in BODY_STATES}
    f = dict(s, k=k)
    return [
        "der({u}) = X{k}/m{k} - g*sin({theta}) + {r}*{v} - {q}*{w}".format(**f),
        "der({v}) = Y{k}/m{k} + g*cos({theta})*sin({phi}) + {p}*{w} - {r}*{u}".format(**f),
        "der({w}) = Z{k}/m{k} + g*cos({theta})*cos({phi}) + {q}*{u} - {p}*{v}".format(**f),
        "der({p}) = (Lm{k} + (Iy{k} - Iz{k})*{q}*{r})/Ix{k}".format(**f),
        "der({q}) = (Mm{k} + (Iz{k} - Ix{k})*{p}*{r})/Iy{k}".format(**f),
        "der({r}) = (Nm{k} + (Ix{k} - Iy{k})*{p}*{q})/Iz{k}".format(**f),
        "der({phi}) = {p} + ({q}*sin({phi}) + {r}*cos({phi}))*tan({theta})".format(**f),
        "der({theta}) = {q}*cos({phi}) - {r}*sin({phi})".format(**f),
    ]


# ---- the peer-sized model ------------------------------------------------------------------------

# Monomials of the aerodynamic coefficients, in the order they are taken: static (alpha, beta) up to
# degree 5, Mach (Prandtl-Glauert) cross terms, rate terms polynomial in alpha (and beta), control
# terms with Mach and polynomial in (alpha, beta).
def peer_monomials():
    mons = [("1", "")]
    for deg in range(1, 6):
        for i in range(deg, -1, -1):
            j = deg - i
            mons.append(("a%d_b%d" % (i, j), "*".join(["al"] * i + ["be"] * j)))
    for deg in range(0, 4):
        for i in range(deg, -1, -1):
            j = deg - i
            mons.append(("M_a%d_b%d" % (i, j), "*".join(["pgM"] + ["al"] * i + ["be"] * j)))
    for rate in ("ph", "qh", "rh"):
        for i in range(4):
            mons.append(("%s_a%d" % (rate, i), "*".join([rate] + ["al"] * i)))
    for rate in ("ph", "qh", "rh"):
        mons.append(("%s_b1" % rate, rate + "*be"))
        mons.append(("%s_a1_b1" % rate, rate + "*al*be"))
    for ctl in ("de", "da", "dr"):
        mons.append(("%s_M" % ctl, ctl + "*pgM"))
        for deg in range(0, 3):
            for i in range(deg, -1, -1):
                j = deg - i
                mons.append(("%s_a%d_b%d" % (ctl, i, j), "*".join([ctl] + ["al"] * i + ["be"] * j)))
    return mons


def peer_model(nparams, level):
    base = [("S", 16.2), ("b", 10.9), ("cbar", 1.49), ("m", 1043), ("Ix", 1285), ("Iy", 1825),
            ("Iz", 2667), ("Ixz", 0), ("rho", 1.225), ("g", 9.81), ("a_sound", 340.3)]
    coeffs = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")
    mons = peer_monomials()
    naero = nparams - len(base)
    per = [naero // 6 + (1 if c < naero % 6 else 0) for c in range(6)]
    assert max(per) <= len(mons), "not enough monomials for %d parameters" % nparams
    out = ["# peer_L%d: the size of the peer benchmark model, %d parameters (bench/gen_scale.py)" % (
        level, nparams), 'model peer_L%d "6-DOF, polynomial aerodynamics, %d parameters"' % (level, nparams),
        "states u [m/s]  v [m/s]  w [m/s]  p [rad/s]  q [rad/s]  r [rad/s]  phi [rad]  theta [rad]",
        "inputs T [N]  de [rad]  da [rad]  dr [rad]"]
    for n, v in base:
        out.append("param %s = %s" % (n, v))
    for c, name in enumerate(coeffs):
        for mname, _ in mons[:per[c]]:
            out.append("param %s_%s = %s" % (name, mname, "0.0%d" % (1 + (c + len(mname)) % 9)))
    out += ["let V = sqrt(u^2 + v^2 + w^2)", "let al = atan2(w, u)", "let be = asin(v/V)",
            "let qbar = rho*V^2/2", "let Mach = V/a_sound", "let pgM = 1/sqrt(1 - Mach^2)",
            "let ph = p*b/(2*V)", "let qh = q*cbar/(2*V)", "let rh = r*b/(2*V)"]
    for c, name in enumerate(coeffs):
        terms = []
        for mname, expr in mons[:per[c]]:
            terms.append("%s_%s" % (name, mname) + ("*" + expr if expr else ""))
        out.append("let %s = %s" % (name, " + ".join(terms)))
    out += ["let X = qbar*S*CX + T", "let Y = qbar*S*CY", "let Z = qbar*S*CZ",
            "let L = qbar*S*b*Cl", "let M = qbar*S*cbar*Cm", "let N = qbar*S*b*Cn",
            "der(u) = X/m - g*sin(theta) + r*v - q*w",
            "der(v) = Y/m + g*cos(theta)*sin(phi) + p*w - r*u",
            "der(w) = Z/m + g*cos(theta)*cos(phi) + q*u - p*v",
            "der(p) = (L + (Iy - Iz)*q*r)/Ix",
            "der(q) = (M + (Iz - Ix)*p*r)/Iy",
            "der(r) = (N + (Ix - Iy)*p*q)/Iz",
            "der(phi) = p + (q*sin(phi) + r*cos(phi))*tan(theta)",
            "der(theta) = q*cos(phi) - r*sin(phi)",
            "output alpha = al [rad]",
            "point bench { u = 50, v = 0.5, w = 2, p = 0.01, q = 0.02, r = -0.01, phi = 0.03, "
            "theta = 0.04, T = 1500, de = -0.05, da = 0.01, dr = -0.005 }"]
    return "\n".join(out) + "\n"


# ---- running -------------------------------------------------------------------------------------

def run_gen(aerolin, model, outdir, timeout):
    """Runs aerolin gen --stats; returns dict(status, cpu_s, wall_s, maxrss_mb, phases, err)."""
    errf = tempfile.TemporaryFile()
    t0 = time.monotonic()
    proc = subprocess.Popen([aerolin, "gen", model, "-o", outdir, "--stats", "--eval"],
                            stdout=subprocess.DEVNULL, stderr=errf)
    timed_out = False
    while True:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() - t0 > timeout:
            proc.send_signal(signal.SIGKILL)
            pid, status, ru = os.wait4(proc.pid, 0)
            timed_out = True
            break
        time.sleep(0.02)
    proc.returncode = 0  # reaped here, not by subprocess
    wall = time.monotonic() - t0
    errf.seek(0)
    err = errf.read().decode(errors="replace")
    phases = {}
    m = re.search(r"phases: (.*)", err)
    if m:
        for name, ms in re.findall(r"(\w[\w ]*?) ([0-9.]+) ms", m.group(1)):
            phases[name.strip()] = float(ms)
    m = re.search(r"(\d+) DAG nodes", err)
    nodes = int(m.group(1)) if m else None
    m = re.search(r"eval +\d+ -> +(\d+) ops", err)
    evalops = int(m.group(1)) if m else None
    if timed_out:
        st = "timeout"
    elif os.WIFSIGNALED(status):
        st = "signal %d" % os.WTERMSIG(status)
    else:
        st = "ok" if os.WEXITSTATUS(status) == 0 else "exit %d" % os.WEXITSTATUS(status)
    return {"status": st, "cpu_s": ru.ru_utime + ru.ru_stime, "wall_s": wall,
            "maxrss_mb": ru.ru_maxrss / 1024.0, "phases": phases, "dag_nodes": nodes,
            "eval_ops": evalops,
            "err": "" if st == "ok" else err[-1500:]}


def count_instructions(aerolin, model, outdir, timeout):
    """Instructions (callgrind's Ir) of one aerolin gen run of model, summed over the processes it
    starts (aerolin may run the generator in a child), or None if it failed."""
    logs = tempfile.mkdtemp(prefix="gen-scale-vg-")
    try:
        proc = subprocess.run(["valgrind", "--tool=callgrind", "--trace-children=yes",
                               "--callgrind-out-file=" + os.path.join(logs, "out.%p"),
                               "--log-file=" + os.path.join(logs, "log.%p"),
                               aerolin, "gen", model, "-o", outdir, "--eval"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              timeout=timeout * 60)
        total = 0
        for name in os.listdir(logs):
            if name.startswith("log."):
                with open(os.path.join(logs, name)) as f:
                    m = re.search(r"Collected : (\d+)", f.read())
                total += int(m.group(1)) if m else 0
        return total if proc.returncode == 0 and total else None
    except subprocess.TimeoutExpired:
        return None
    finally:
        shutil.rmtree(logs, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--aerolin", default="build/aerolin")
    ap.add_argument("--timeout", type=float, default=300, help="seconds of wall time per model run")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs per model; the one with the least CPU time is reported")
    ap.add_argument("--sizes", default="32,64,128,256", help="state counts (multiples of 8)")
    ap.add_argument("--no-peer", action="store_true", help="skip the peer-sized models")
    ap.add_argument("--no-deep", action="store_true", help="skip the deep_N models")
    ap.add_argument("--mixed", default="", metavar="SIZES",
                    help="also the mixed_N models of these state counts (Jacobian filling in), e.g. 32,64")
    ap.add_argument("--keep", help="write the models into this directory and keep them")
    ap.add_argument("--json", help="also write the results as JSON to this file")
    ap.add_argument("--instructions", action="store_true",
                    help="also count each model's instructions once under valgrind (callgrind): "
                         "deterministic, for ratios")
    args = ap.parse_args()
    if args.instructions and not shutil.which("valgrind"):
        sys.exit("gen_scale.py: --instructions needs valgrind (apt-get install valgrind)")
    aerolin = os.path.abspath(args.aerolin)
    if not os.access(aerolin, os.X_OK):
        sys.exit("gen_scale.py: %s is not an executable (build it, or pass --aerolin)" % aerolin)
    models = [("startup", "1 state", 'model startup "start-up cost"\nstates x\nder(x) = -x\n')]
    for n in (int(s) for s in args.sizes.split(",")):
        models.append(("scale_%d" % n, "%d states, %d lets" % (n, n * 25 // 4),
                       scale_model(n, n * 25 // 4)))
    if not args.no_deep:
        for n in (int(s) for s in args.sizes.split(",")):
            models.append(("deep_%d" % n, "%d states, %d lets" % (n, n * 25 // 4),
                           scale_model(n, n * 25 // 4, deep=True)))
    if args.mixed:
        for n in (int(s) for s in args.mixed.split(",")):
            models.append(("mixed_%d" % n, "%d states, %d lets" % (n, n * 25 // 4),
                           scale_model(n, n * 25 // 4, mixed=True)))
    if not args.no_peer:
        models.append(("peer_L0", "8 states, 35 params", peer_model(35, 0)))
        models.append(("peer_L4", "8 states, 424 params", peer_model(424, 4)))
    work = tempfile.mkdtemp(prefix="aerolin-gen-scale-")
    mdir = args.keep or work
    os.makedirs(mdir, exist_ok=True)
    results = []
    try:
        for name, what, text in models:
            path = os.path.join(mdir, name + ".aero")
            with open(path, "w") as f:
                f.write(text)
            out = os.path.join(work, "out_" + name)
            os.makedirs(out, exist_ok=True)
            r = None
            for _ in range(max(1, args.repeat)):
                one = run_gen(aerolin, path, out, args.timeout)
                shutil.rmtree(out)  # every run writes all files (none unchanged)
                os.makedirs(out)
                if r is None or (one["status"] == "ok" and
                                 (r["status"] != "ok" or one["cpu_s"] < r["cpu_s"])):
                    r = one
                if one["status"] != "ok":
                    break  # a timeout or a crash is not retried
            r.update(name=name, what=what, instr=None)
            if args.instructions and r["status"] == "ok":
                r["instr"] = count_instructions(aerolin, path, out, args.timeout)
                shutil.rmtree(out)
                os.makedirs(out)
            results.append(r)
            print("%-9s %-22s %-8s cpu %8.2f s  wall %8.2f s  rss %7.1f MB" % (
                name, what, r["status"], r["cpu_s"], r["wall_s"], r["maxrss_mb"]), flush=True)
            if r["err"]:
                print("    " + r["err"].strip().replace("\n", "\n    "))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    report(results, args.timeout)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


# Phases that wait for the disk (fsync) more than they compute: shown in ms, left out of the shares.
IO_PHASES = ("total", "write")


def family(r):
    return r["name"].split("_")[0] if r["name"].split("_")[0] in ("scale", "deep", "mixed") else None


def phase_cpu(r, n):
    """The CPU seconds of phase n, estimated: the process's CPU split as --stats splits its wall
    time (on a loaded machine the wall times are stretched, roughly evenly)."""
    total = sum(v for k, v in r["phases"].items() if k not in IO_PHASES)
    return r["cpu_s"] * r["phases"][n] / total if total > 0 and n in r["phases"] else None


def report(results, timeout):
    names = []
    for r in results:
        for k in r["phases"]:
            if k not in names and k not in IO_PHASES:
                names.append(k)
    base = next((r for r in results if r["name"] == "startup" and r["status"] == "ok"), None)
    start = base["cpu_s"] if base else 0.0
    print("\n| model | size | DAG nodes | eval ops | CPU s | × per doubling | CPU − start-up | × | peak RSS MB | " +
          " | ".join("%s %%" % n for n in names) + " | write ms |")
    print("|---|---|---|---|---|---|---|---|---|" + "---|" * (len(names) + 1))
    prev = None
    for r in results:
        if prev and family(prev) != family(r):
            prev = None
        if r["status"] == "ok":
            cpu = "%.2f" % r["cpu_s"]
        elif r["status"] == "timeout":
            cpu = "timeout (killed after %.0f s wall, %.1f s CPU)" % (r["wall_s"], r["cpu_s"])
        else:
            cpu = "%s after %.2f" % (r["status"], r["cpu_s"])
        ratio = nratio = ""
        if family(r) and prev and prev["status"] == "ok":
            ratio = ("×%.1f" % (r["cpu_s"] / prev["cpu_s"]) if r["status"] == "ok"
                     else "> ×%.1f" % (r["cpu_s"] / prev["cpu_s"]))
            if r["status"] == "ok" and prev["cpu_s"] - start > 0:
                nratio = "×%.1f" % ((r["cpu_s"] - start) / (prev["cpu_s"] - start))
        total = sum(v for k, v in r["phases"].items() if k not in IO_PHASES)
        top = max((k for k in r["phases"] if k not in IO_PHASES), key=lambda k: r["phases"][k],
                  default="")
        cells = []
        for n in names:
            if n not in r["phases"] or total <= 0:
                cells.append("–")
            else:
                c = "%.0f" % (100 * r["phases"][n] / total)
                cells.append("**%s**" % c if n == top else c)
        wr = "%.1f" % r["phases"]["write"] if "write" in r["phases"] else "–"
        print("| %s | %s | %s | %s | %s | %s | %.2f | %s | %.0f | %s | %s |" % (
            r["name"], r["what"], r["dag_nodes"] or "–", r["eval_ops"] or "–", cpu, ratio, max(0.0, r["cpu_s"] - start), nratio, r["maxrss_mb"],
            " | ".join(cells), wr))
        prev = r if family(r) else prev
    counted = any(r.get("instr") for r in results)
    print("\nGrowth per doubling: the output (eval ops), CPU, CPU per eval op%s, and per phase (ratio "
          "of the phase's estimated CPU time):\n" % (", instructions (callgrind Ir, deterministic)"
                                                      " and instructions per eval op" if counted else ""))
    extra = " Ir | Ir per eval op |" if counted else ""
    print("| doubling | eval ops | CPU | CPU per eval op |%s " % extra + " | ".join(names) + " |")
    print("|---|---|---|---|" + ("---|---|" if counted else "") + "---|" * len(names))
    ok = [r for r in results if family(r) and r["status"] == "ok"]

    def ratio_of(x, y):
        return "×%.2f" % (y / x) if x and y else "–"
    for a, b in zip(ok, ok[1:]):
        if family(a) != family(b):
            continue
        cells = []
        for n in names:
            pa, pb = phase_cpu(a, n), phase_cpu(b, n)
            cells.append("×%.1f" % (pb / pa) if pa and pb and pa > 0.002 else "–")
        ops = a["eval_ops"] and b["eval_ops"]
        row = [ratio_of(a["eval_ops"], b["eval_ops"]), "×%.2f" % (b["cpu_s"] / a["cpu_s"]),
               ratio_of(a["cpu_s"] / a["eval_ops"], b["cpu_s"] / b["eval_ops"]) if ops else "–"]
        if counted:
            ia, ib = a.get("instr"), b.get("instr")
            row += [ratio_of(ia, ib),
                    ratio_of(ia / a["eval_ops"], ib / b["eval_ops"]) if ops and ia and ib else "–"]
        print("| %s → %s | %s | %s |" % (a["name"], b["name"].split("_")[1], " | ".join(row),
                                         " | ".join(cells)))
    if counted:
        print("\nInstructions (callgrind Ir, millions): " + ", ".join(
            "%s %.0f" % (r["name"], r["instr"] / 1e6) for r in results if r.get("instr")) + ".")
    print("\nTarget (issue 8): ≤ ×2.5 per doubling; scale_128 under 2 s of CPU. Timeout: %.0f s of "
          "wall time per run. CPU: user+sys of the process, least of the runs; start-up: the CPU "
          "of a 1-state model (%.3f s). Phase %%: the shares of the wall time --stats prints, "
          "without write (mostly fsync: waiting, not computing); bold: the largest." % (timeout, start))


if __name__ == "__main__":
    main()
