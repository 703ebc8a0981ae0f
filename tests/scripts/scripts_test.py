#!/usr/bin/env python3
"""scripts_test.py - scripts/setup.sh reports one line per step on stderr, keeps the full output in BUILD/setup.log and shows its tail when a step fails (issue 9).

Usage: scripts_test.py SOURCE_DIR WORK_DIR
The success path (packages, configure, build, then the report on stdout) is tests/readme's: it runs
scripts/run-main.sh in a fresh clone. Here the configure step is made to fail at once (a C compiler
that does not exist), so nothing is built. AEROLIN_SKIP_PACKAGES keeps apt out of the test.
"""
import os
import shutil
import subprocess
import sys

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def main():
    src, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    build = os.path.join(work, "b")
    env = dict(os.environ, AEROLIN_SKIP_PACKAGES="1")
    env.pop("AEROLIN_VERBOSE", None)
    p = subprocess.run([os.path.join(src, "scripts", "setup.sh"), build,
                        "-DCMAKE_C_COMPILER=/nonexistent/cc"], cwd=work, env=env,
                       capture_output=True, text=True, timeout=600)
    lines = p.stderr.splitlines()
    check(p.returncode == 1, "a failing configure step exits 1 (got %d)" % p.returncode)
    check(p.stdout == "", "nothing on stdout")
    check(lines[:1] == ["aerolin: configuring b/ (log: b/setup.log)"],
          "one line for the step, naming the log relative to the current directory: %s" % lines[:1])
    check(len(lines) > 2 and lines[1] == "aerolin: configuring b/ failed; the last 40 lines of "
          "b/setup.log:", "the failure names the step and the log")
    tail = "\n".join(lines[2:])
    check("CMake Error" in tail and "/nonexistent/cc" in tail and len(lines) - 2 <= 40,
          "then the log's tail, with cmake's own error (%d lines)" % (len(lines) - 2))
    log = os.path.join(build, "setup.log")
    check(os.path.isfile(log) and "/nonexistent/cc" in open(log).read(),
          "the log holds cmake's output")
    check(not any(l.startswith("aerolin: building") for l in lines), "no build after a failed step")


if __name__ == "__main__":
    main()
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
