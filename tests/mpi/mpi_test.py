#!/usr/bin/env python3
"""mpi_test.py - `aerolin sweep` under mpirun (tests/mpi).

  mpi_test.py AEROLIN MPIRUN SRC WORK identical   the Navion over V x rho (a grid whose lines do not
                                                  split evenly across 2 or 3 ranks, with failing
                                                  points): CSV and JSON from 1, 2 and 3 ranks equal
                                                  the single-process files byte for byte; the
                                                  summary counts the ranks
  mpi_test.py AEROLIN MPIRUN SRC WORK errors      a bad grid and a missing model under 2 ranks:
                                                  exit 2 / 1 within the time limit (no rank left
                                                  waiting), the message printed once, no output;
                                                  and an aerolin without aerolin-mpi refuses a
                                                  2-rank start (exit 1) but runs as 1 rank
Every run has its own compiled-model cache in WORK (filled once, before the MPI runs, as the
cluster guide advises).
"""
import csv
import os
import shutil
import subprocess
import sys

failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL: " + what)


def env_for(work):
    env = dict(os.environ)
    env["AEROLIN_CACHE_DIR"] = os.path.join(work, "cache")
    env["OMP_NUM_THREADS"] = "1"
    # Open MPI refuses root without this (CI runs as root); harmless otherwise.
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def mpirun(mpirun_path, ranks):
    return [mpirun_path, "--oversubscribe", "-n", str(ranks)]


def run(cmd, work, timeout=300):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env_for(work), timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return p


def sweep_args(src, out, fmt):
    model = os.path.join(src, "models", "navion.aero")
    # V from 0 ft/s: V = 0 cannot be trimmed (failed rows must travel too); 3 lines
    # along V (the longest axis), one per density: 2 ranks get unequal shares.
    return ["sweep", model, "--trim", "level", "--grid", "rho=0.002378,0.0020482,0.0017556",
            "--grid", "V=0:240:30", "--outputs", "X_u,M_q", "--format", fmt, "-o", out]


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def test_identical(aerolin, mpirun_path, src, work):
    ref = {}
    for fmt in ("csv", "json"):
        out = os.path.join(work, "single." + fmt)
        p = run([aerolin] + sweep_args(src, out, fmt), work)
        check(p is not None and p.returncode == 0,
              "single-process sweep (%s) exits 0: %s" % (fmt, p and p.stderr))
        ref[fmt] = read(out)
        check(ref[fmt], "single-process %s output written" % fmt)
    rows = list(csv.reader(l for l in (ref["csv"] or b"").decode().splitlines()
                           if l and not l.startswith("#")))
    status = rows[0].index("status") if rows and "status" in rows[0] else None
    failed = [r for r in rows[1:] if status is not None and r[status] != "0"]
    check(len(failed) >= 2, "the grid has failing points to carry (%d rows not ok)" % len(failed))
    for ranks in (1, 2, 3):
        for fmt in ("csv", "json"):
            out = os.path.join(work, "mpi%d.%s" % (ranks, fmt))
            p = run(mpirun(mpirun_path, ranks) + [aerolin] + sweep_args(src, out, fmt), work)
            check(p is not None, "mpirun -n %d finished within the time limit" % ranks)
            if p is None:
                continue
            check(p.returncode == 0, "mpirun -n %d (%s) exits 0: %s" % (ranks, fmt, p.stderr))
            got = read(out)
            check(got is not None and got == ref[fmt],
                  "mpirun -n %d %s output equals the single-process one byte for byte" % (ranks, fmt))
            summaries = [l for l in p.stderr.splitlines() if l.startswith("aerolin sweep:")]
            check(len(summaries) == 1, "one summary line from %d ranks: %r" % (ranks, summaries))
            if ranks > 1:
                check(any("%d ranks" % ranks in l for l in summaries),
                      "the summary names the %d ranks: %r" % (ranks, summaries))


def test_errors(aerolin, mpirun_path, src, work):
    model = os.path.join(src, "models", "navion.aero")
    out = os.path.join(work, "bad.csv")
    cases = [
        (["sweep", model, "--trim", "level", "--grid", "V=100:50:-:", "-o", out], 2, "V=100:50:-:"),
        (["sweep", os.path.join(work, "no_such.aero"), "--trim", "level", "--grid", "V=100:200:50",
          "-o", out], 1, "no_such.aero"),
    ]
    for args, code, needle in cases:
        p = run(mpirun(mpirun_path, 2) + [aerolin] + args, work, timeout=120)
        check(p is not None, "mpirun with %s ends (no rank left waiting)" % needle)
        if p is None:
            continue
        check(p.returncode == code or (code != 0 and p.returncode != 0),
              "%s: exit %d (got %d)" % (needle, code, p.returncode))
        lines = [l for l in p.stderr.splitlines() if needle in l]
        check(len(lines) == 1, "%s: the message is printed once: %r" % (needle, p.stderr))
        check(not os.path.exists(out), "%s: no output file" % needle)


def test_without_mpi_helper(aerolin, src, work):
    """An aerolin without aerolin-mpi, started as one of 2 ranks, refuses (exit 1) instead of
    running the whole sweep on every rank; as a single rank it runs the sweep itself."""
    real = os.path.realpath(aerolin)
    tree = os.path.join(work, "nompi")
    os.makedirs(os.path.join(tree, "bin"), exist_ok=True)
    os.makedirs(os.path.join(tree, "libexec", "aerolin"), exist_ok=True)
    shutil.copy(real, os.path.join(tree, "bin", "aerolin"))
    helper = os.path.join(tree, "libexec", "aerolin", "aerolin-run")
    if not os.path.lexists(helper):
        os.symlink(os.path.join(os.path.dirname(real), "..", "libexec", "aerolin", "aerolin-run"),
                   helper)
    model = os.path.join(src, "models", "navion.aero")
    args = [os.path.join(tree, "bin", "aerolin"), "sweep", model, "--trim", "level", "--grid",
            "V=100:200:50"]
    for size, code in (("2", 1), ("1", 0)):
        env = env_for(work)
        env["OMPI_COMM_WORLD_SIZE"] = size
        p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=120)
        check(p.returncode == code, "without aerolin-mpi, world size %s: exit %d (got %d: %s)"
              % (size, code, p.returncode, p.stderr))
        if code:
            check("built without MPI" in p.stderr and p.stdout == "",
                  "without aerolin-mpi the refusal says why and prints no table: %r" % p.stderr)
        else:
            check(p.stdout.startswith("# aerolin sweep"), "a single rank runs the sweep itself")


def main():
    aerolin, mpirun_path, src, work, which = sys.argv[1:6]
    os.makedirs(work, exist_ok=True)
    for f in os.listdir(work):
        if not os.path.isdir(os.path.join(work, f)):
            os.remove(os.path.join(work, f))
    # Fill the cache once (as docs/cluster.md advises before a job).
    p = run([aerolin, "compile", os.path.join(src, "models", "navion.aero"), "-o",
             os.path.join(work, "navion.so")], work)
    check(p is not None and p.returncode == 0, "aerolin compile fills the cache")
    {"identical": test_identical, "errors": test_errors}[which](aerolin, mpirun_path, src, work)
    if which == "errors":
        test_without_mpi_helper(aerolin, src, work)
    print("%s: %s" % (which, "FAILED (%d)" % failures if failures else "ok"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
