#!/usr/bin/env python3
"""peer_bench.py - aerolin on the peers' benchmark model, levels 0-4: generation and compile CPU, op counts, timing of f / jac / central differences, accuracy against a 30-digit reference.

Usage: python3 bench/peer/peer_bench.py --aerolin build/aerolin [--levels 0,1,2,3,4]
           [--gen-repeat 10] [--compile-repeat 3] [--reps 101] [--cc cc] [--keep DIR] [--json FILE]

Per level, on bench/peer/peer_LN.aero (written by make_peer.py, committed):
- gen CPU: least user+sys CPU (wait4 of the child, all its processes) of --gen-repeat runs of
  `aerolin gen MODEL -o DIR`, each into a new directory; `aerolin --version` is run as often,
  interleaved, as the start-up reference, and `aerolin gen --help` (the dispatcher plus the
  generator helper's start-up: its libraries loaded, no model read).
- compile CPU: least of --compile-repeat runs of `CC -O2 -std=c99 -c NAME.c` (the whole generated
  file, as a user compiles it; the warnings flags and -Werror make a warning an error).
- ops: count_ops.py on NAME_jac (A,B part: fx and fu and what they need) and NAME_f.
- times: peer_time.c built against the object (the descriptor NAME_model), medians of interleaved
  repetitions (see peer_time.c); ratios are medians of the per-repetition ratios.
- accuracy: the descriptor's parameter defaults must be the specification's doubles exactly; f, A
  and B at the bench point against reference.py (mpmath, 30 digits): the largest relative error
  over the entries whose reference is not 0 (an entry whose reference is exactly 0 is a structural
  zero and must be exactly 0 in aerolin's output), the worst entry named; the same for the
  central-difference Jacobian.
Nothing here is run by ctest or CI; no figure is asserted. Needs mpmath (Debian: python3-mpmath).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import count_ops  # noqa: E402
import reference  # noqa: E402
from peer_spec import INPUTS, STATES, param_values  # noqa: E402

CFLAGS = ["-O2", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]


def run_cpu(cmd, cwd=None):
    """(exit status, user+sys CPU seconds of the child and its children, stdout, stderr)."""
    out, err = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=err)
    _, status, ru = os.wait4(proc.pid, 0)
    proc.returncode = 0  # reaped here, not by subprocess
    out.seek(0)
    err.seek(0)
    code = os.waitstatus_to_exitcode(status)
    return code, ru.ru_utime + ru.ru_stime, out.read().decode(), err.read().decode()


def must(result, what):
    if result[0] != 0:
        sys.exit("peer_bench.py: %s failed (exit %d):\n%s%s" % (what, result[0], result[2][-2000:],
                                                               result[3][-2000:]))
    return result


def time_gen(aerolin, model, work, repeat):
    gen, version, gen_help = [], [], []
    for k in range(repeat):
        out = os.path.join(work, "gen%d" % k)
        gen.append(must(run_cpu([aerolin, "gen", model, "-o", out]), "aerolin gen")[1])
        version.append(must(run_cpu([aerolin, "--version"]), "aerolin --version")[1])
        gen_help.append(must(run_cpu([aerolin, "gen", "--help"]), "aerolin gen --help")[1])
        if k:
            shutil.rmtree(out)
    return min(gen), min(version), min(gen_help), os.path.join(work, "gen0")


def parse_peer_time(text):
    rec = {"param": {}, "f": {}, "fx": {}, "fu": {}, "fdx": {}, "fdu": {}, "time": {}, "ratio": {}}
    for line in text.splitlines():
        w = line.split()
        if w[0] == "param" or w[0] == "f":
            rec[w[0]][int(w[1])] = float(w[2])
        elif w[0] in ("fx", "fu", "fdx", "fdu"):
            rec[w[0]][(int(w[1]), int(w[2]))] = float(w[3])
        elif w[0] == "time":
            rec["time"][w[1]] = {"median_ns": float(w[2]), "min_ns": float(w[3]),
                                 "max_ns": float(w[4]), "batch": int(w[5])}
        elif w[0] == "ratio":
            rec["ratio"][w[1]] = {"median": float(w[2]), "of_minima": float(w[3])}
    return rec


def max_rel(values, ref, label):
    """Largest |value - ref|/|ref| over entries with ref != 0 and the worst entry's name; an entry
    whose reference is exactly 0 must be exactly 0 (else it is reported as an infinite error)."""
    worst, where = 0.0, None
    for key, r in ref.items():
        v = values[key]
        if r == 0:
            err = 0.0 if v == 0 else float("inf")
        else:
            err = float(abs((reference.mpf(v) - r) / r))
        if err > worst:
            worst, where = err, label(key)
    return worst, where


def accuracy(level, rec):
    spec = param_values(level)
    bad = [k for k, v in enumerate(spec) if rec["param"].get(k) != float(v)]
    if bad or len(rec["param"]) != len(spec):
        sys.exit("peer_bench.py: L%d parameter defaults differ from the specification at %s" % (
            level, bad[:5]))
    ref = reference.compute(level)
    mpf = reference.mpf
    nx, nu = len(STATES), len(INPUTS)
    rf = {i: mpf(ref["f"][i]) for i in range(nx)}
    rA = {(i, j): mpf(ref["A"][i][j]) for i in range(nx) for j in range(nx)}
    rB = {(i, j): mpf(ref["B"][i][j]) for i in range(nx) for j in range(nu)}

    def name_x(k):
        return "A[%s][%s]" % (STATES[k[0]], STATES[k[1]])

    def name_u(k):
        return "B[%s][%s]" % (STATES[k[0]], INPUTS[k[1]])
    out = {}
    out["f"] = max_rel(rec["f"], rf, lambda i: "f[%s]" % STATES[i])
    a, b = max_rel(rec["fx"], rA, name_x), max_rel(rec["fu"], rB, name_u)
    out["jac"] = max(a, b, key=lambda t: t[0])
    a, b = max_rel(rec["fdx"], rA, name_x), max_rel(rec["fdu"], rB, name_u)
    out["fd"] = max(a, b, key=lambda t: t[0])
    return out


def bench_level(args, level, work):
    model = os.path.join(HERE, "peer_L%d.aero" % level)
    name = "peer_L%d" % level
    lw = os.path.join(work, name)
    os.makedirs(lw)
    gen_s, version_s, gen_help_s, gdir = time_gen(args.aerolin, model, lw, args.gen_repeat)
    src = os.path.join(gdir, name + ".c")
    obj = os.path.join(lw, name + ".o")
    compile_s = min(must(run_cpu([args.cc] + CFLAGS + ["-c", src, "-o", obj]), "compiling " + src)[1]
                    for _ in range(args.compile_repeat))
    exe = os.path.join(lw, "peer_time")
    must(run_cpu([args.cc] + CFLAGS + ["-I", gdir, "-I", os.path.dirname(HERE), '-DPEER_HEADER="%s.h"' % name,
                                       "-DPEER_MODEL=%s_model" % name,
                                       os.path.join(HERE, "peer_time.c"), obj, "-lm", "-o", exe]),
         "building peer_time")
    rec = parse_peer_time(must(run_cpu([exe, str(args.reps)]), "peer_time")[2])
    jac = count_ops.analyse(src, name + "_jac", ["fx", "fu"])
    f = count_ops.analyse(src, name + "_f")
    acc = accuracy(level, rec)
    return {"level": level, "params": len(rec["param"]), "gen_cpu_s": gen_s,
            "version_cpu_s": version_s, "gen_help_cpu_s": gen_help_s, "compile_cpu_s": compile_s, "ops_jac": jac, "ops_f": f,
            "time": rec["time"], "ratio": rec["ratio"],
            "accuracy": {k: {"max_rel": v[0], "worst": v[1]} for k, v in acc.items()}}


def print_table(rows):
    print("| level | params | ops A,B (jac: fx fu) | ops f | zero stores in jac (fx fu / fxd) "
          "| jac ÷ f | FD ÷ jac | max rel. err A,B | max rel. err f | FD max rel. err | gen CPU ms "
          "| `--version` / `gen --help` CPU ms | compile CPU s |")
    print("|" + "---|" * 13)
    for r in rows:
        j, f, a = r["ops_jac"], r["ops_f"], r["accuracy"]
        zs = j["zero_stores"]
        print("| L%d | %d | %d (%d) | %d (%d) | %d / %d | %.2f | %.2f | %.1e | %.1e | %.1e "
              "| %.1f | %.1f / %.1f | %.2f |" % (
                  r["level"], r["params"], j["ops_blocks_with_neg"], j["ops_blocks"],
                  f["ops_with_neg"], f["ops"], zs.get("fx", 0) + zs.get("fu", 0), zs.get("fxd", 0),
                  r["ratio"]["jac/f"]["median"], r["ratio"]["fd/jac"]["median"],
                  a["jac"]["max_rel"], a["f"]["max_rel"], a["fd"]["max_rel"], 1e3 * r["gen_cpu_s"],
                  1e3 * r["version_cpu_s"], 1e3 * r["gen_help_cpu_s"], r["compile_cpu_s"]))
    print()
    print("ops: + - * /, calls and unary minus (in parentheses: without unary minus); see count_ops.py")
    print()
    print("| level | f ns | jac ns | FD ns | jac ÷ f (minima) | FD ÷ jac (minima) | FD ÷ f | calls in jac "
          "| temporaries in jac | worst A,B entry | worst f entry | worst FD entry |")
    print("|" + "---|" * 12)
    for r in rows:
        t, q, a, j = r["time"], r["ratio"], r["accuracy"], r["ops_jac"]
        print("| L%d | %.0f | %.0f | %.0f | %.2f | %.2f | %.1f | %d | %d | %s | %s | %s |" % (
            r["level"], t["f"]["median_ns"], t["jac"]["median_ns"], t["fd"]["median_ns"],
            q["jac/f"]["of_minima"], q["fd/jac"]["of_minima"], q["fd/f"]["median"],
            j["calls_blocks"], j["temporaries_blocks"], a["jac"]["worst"] or "-",
            a["f"]["worst"] or "-", a["fd"]["worst"] or "-"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--aerolin", required=True)
    ap.add_argument("--levels", default="0,1,2,3,4")
    ap.add_argument("--gen-repeat", type=int, default=10)
    ap.add_argument("--compile-repeat", type=int, default=3)
    ap.add_argument("--reps", type=int, default=101, help="interleaved timing repetitions")
    ap.add_argument("--cc", default="cc")
    ap.add_argument("--keep", help="keep the generated files and programs in this new directory")
    ap.add_argument("--json", help="also write every figure to this file")
    args = ap.parse_args()
    try:
        levels = [int(s) for s in args.levels.split(",")]
        if any(lv not in range(5) for lv in levels) or min(args.gen_repeat, args.compile_repeat) < 1:
            raise ValueError
    except ValueError:
        sys.exit("peer_bench.py: --levels takes levels 0..4 separated by commas; repeats must be >= 1")
    if not os.access(args.aerolin, os.X_OK):
        sys.exit("peer_bench.py: --aerolin %s is not an executable file" % args.aerolin)
    if args.keep:
        try:
            os.makedirs(args.keep)
        except OSError as e:
            sys.exit("peer_bench.py: --keep %s: %s (give a new directory)" % (args.keep, e.strerror))
        work = args.keep
    else:
        work = tempfile.mkdtemp(prefix="peer-bench-")
    rows = []
    try:
        started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        load = os.getloadavg()
        for level in levels:
            rows.append(bench_level(args, level, work))
            print("peer_bench.py: L%d done" % level, file=sys.stderr)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    version = subprocess.run([args.aerolin, "--version"], capture_output=True, text=True).stdout.strip()
    print("%s, %s, load average at start %.2f %.2f %.2f, at end %.2f %.2f %.2f" % (
        started, version, *load, *os.getloadavg()))
    print_table(rows)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"started": started, "version": version, "load_start": load,
                       "load_end": os.getloadavg(), "levels": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
