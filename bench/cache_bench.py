#!/usr/bin/env python3
"""cache_bench.py - what the compiled-model cache saves: first and repeated one-point CLI calls, and start-up.

Usage: bench/cache_bench.py [AEROLIN] [-n N] [--first N]   (default build/aerolin, 20 and 3)
Run from the source tree. For each command it prints the least, over the runs, of the process's
CPU time (user+sys of the command and its children, from wait4) and of its wall time:
  first   every run with its own new, empty AEROLIN_CACHE_DIR (generate, compile, store)
  repeat  every run on a cache that already holds the model (generate, hash, load)
  nocache --no-cache (what every call cost before the cache)
and repeat/first. The runs never touch ~/.cache. Results: bench/README.md, "The compiled-model cache".
"""
import argparse
import os
import shutil
import tempfile
import time

CASES = [
    ("navion modes", ["modes", "models/navion.aero", "--trim", "level", "--set", "V=176"]),
    ("f16 modes", ["modes", "models/f16.aero", "--trim-problem", "level_sl"]),
]


def measure(argv, env):
    """(cpu seconds, wall seconds, exit status) of one run, output discarded."""
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
        os.execve(argv[0], argv, env)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    return ru.ru_utime + ru.ru_stime, wall, os.waitstatus_to_exitcode(status)


def least(runs, argv, env_for_run):
    cpu = wall = float("inf")
    for i in range(runs):
        c, w, st = measure(argv, env_for_run(i))
        if st != 0:
            raise SystemExit("%s: exit status %d" % (" ".join(argv), st))
        cpu, wall = min(cpu, c), min(wall, w)
    return cpu, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aerolin", nargs="?", default="build/aerolin")
    ap.add_argument("-n", type=int, default=20, help="runs of the cheap measurements")
    ap.add_argument("--first", type=int, default=3, help="runs of each first (compiling) call")
    a = ap.parse_args()
    exe = os.path.abspath(a.aerolin)
    work = tempfile.mkdtemp(prefix="aerolin-cache-bench-")
    base = dict(os.environ)
    base.pop("AEROLIN_CACHE_DEBUG", None)

    def env(cache):
        e = dict(base)
        e["AEROLIN_CACHE_DIR"] = cache
        return e

    try:
        print("%-14s %-8s %10s %10s" % ("command", "call", "CPU ms", "wall ms"))
        cpu, wall = least(a.n, [exe, "--help"], lambda i: env(os.path.join(work, "unused")))
        print("%-14s %-8s %10.1f %10.1f" % ("--help", "", cpu * 1e3, wall * 1e3))
        for label, args in CASES:
            argv = [exe] + args
            first = least(a.first, argv, lambda i: env(os.path.join(work, "first-%s-%d" % (label, i))))
            warm = os.path.join(work, "warm-" + label.replace(" ", "-"))
            least(1, argv, lambda i: env(warm))  # fills it
            repeat = least(a.n, argv, lambda i: env(warm))
            nocache = least(a.first, argv + ["--no-cache"], lambda i: env(warm))
            for call, (cpu, wall) in (("first", first), ("repeat", repeat), ("nocache", nocache)):
                print("%-14s %-8s %10.1f %10.1f" % (label, call, cpu * 1e3, wall * 1e3))
            print("%-14s %-8s %9.1f%% %9.1f%%" % (label, "rep/1st", 100 * repeat[0] / first[0],
                                                  100 * repeat[1] / first[1]))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
