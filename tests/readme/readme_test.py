#!/usr/bin/env python3
"""readme_test.py - every shell command of README.md, pasted in order into a fresh clone of the repository, succeeds (issue 9).

Usage: readme_test.py SOURCE_DIR WORK_DIR [--copy]
       readme_test.py --self-test
The commands are the lines of README.md's ```sh blocks, in order, each run by bash in the clone's
top directory. Skipped: `scripts/run-tests.sh` (the suite that runs this very test: running it
here would recurse) and any line whose comment starts with `# readme-test: skip` (documented in the
README). The clone is `git clone SOURCE_DIR` when SOURCE_DIR is a git work tree, i.e. its committed
state, which is what CI checks and what a newcomer gets; --copy (for development, to test
uncommitted changes) copies the working tree's tracked and untracked-but-not-ignored files instead,
and is what happens without git. So `scripts/run-main.sh` builds the clone's own build/ from
scratch, as a newcomer's first command does (minutes on two cores; hence the `readme` label).
Each command must exit 0; a command whose output the README promises must produce it: stdout not
empty, or, for `> FILE`, a non-empty FILE, or, for `gen MODEL -o DIR`, DIR/NAME.c.
WORK_DIR is emptied first; the clone is removed after a pass and kept after a failure.
"""
import os
import re
import shutil
import subprocess
import sys

SKIP_MARK = re.compile(r"#\s*readme-test:\s*skip")
RECURSIVE = "scripts/run-tests.sh"  # runs ctest, which runs this test
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def commands(readme_text):
    """(line number, command) of every line of the ```sh blocks, minus the skipped ones."""
    out, in_sh = [], False
    for n, line in enumerate(readme_text.splitlines(), 1):
        fence = line.strip()
        if fence.startswith("```"):
            in_sh = not in_sh and fence[3:].strip() == "sh"
            continue
        if not in_sh or not fence or fence.startswith("#"):
            continue
        if SKIP_MARK.search(line) or fence.split()[0] == RECURSIVE:
            continue
        out.append((n, fence))
    return out


def expected_product(cmd, cwd):
    """What must exist after cmd, beyond exit status 0: a predicate on (stdout, cwd) and its name."""
    shell = cmd.split(" #")[0]
    redirect = re.search(r"(?<![0-9&])>\s*(\S+)", shell)
    if redirect and redirect.group(1) != "/dev/null":
        path = os.path.join(cwd, redirect.group(1))
        return (lambda out: os.path.isfile(path) and os.path.getsize(path) > 0,
                "%s is written" % redirect.group(1))
    gen = re.search(r"aerolin gen (\S+)\.aero .*-o (\S+)", shell)
    if gen:
        path = os.path.join(cwd, gen.group(2), os.path.basename(gen.group(1)) + ".c")
        return (lambda out: os.path.isfile(path), "%s exists" % os.path.relpath(path, cwd))
    output = re.search(r"\s-o\s+(\S+)", shell)  # an export's -o FILE (gen's -o DIR is above)
    if output and output.group(1) != "-":
        path = os.path.join(cwd, output.group(1))
        return (lambda out: os.path.isfile(path) and os.path.getsize(path) > 0,
                "%s is written" % output.group(1))
    return (lambda out: out.strip() != "", "prints a report on stdout")


def main_job_output(out, err, clone):
    """What the README says of the main job: one progress line per step on stderr naming the
    log, the full output in build/setup.log, and on stdout only the report, whose first line
    says that the reference point is not an equilibrium."""
    steps = [l for l in err.splitlines() if l.startswith("aerolin: ")]
    check(any(l.startswith("aerolin: configuring build/ (log: build/setup.log)") for l in steps)
          and any(l.startswith("aerolin: building build/") for l in steps)
          and any(l.startswith("aerolin: built build/") for l in steps),
          "run-main.sh: a progress line per step, naming build/setup.log: %s" % steps)
    check("Building C object" not in err + out and "-- Configuring" not in err + out,
          "run-main.sh: the build's own output stays in the log")
    log = os.path.join(clone, "build", "setup.log")
    check(os.path.isfile(log) and "Building C object" in open(log).read(),
          "run-main.sh: build/setup.log holds the build's output")
    first = out.splitlines()[0] if out else ""
    check(first.startswith("warning: point reference is not an equilibrium: largest |der(w)|")
          and "model navion" in out, "run-main.sh: stdout is the report, the warning first")


def fresh_tree(src, dest, copy):
    if not copy and subprocess.run(["git", "-C", src, "rev-parse", "--is-inside-work-tree"],
                                   capture_output=True).returncode == 0:
        subprocess.run(["git", "-c", "safe.directory=*", "clone", "--quiet", src, dest], check=True)
        return "git clone of the committed state"
    try:
        listed = subprocess.run(["git", "-C", src, "ls-files", "-z", "--cached", "--others",
                                 "--exclude-standard"], capture_output=True, check=True).stdout
        files = [f for f in listed.decode().split("\0") if f and os.path.exists(os.path.join(src, f))]
    except (OSError, subprocess.CalledProcessError):  # no git: everything but builds and .git
        files = []
        for root, dirs, names in os.walk(src):
            dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build") and
                       d != "__pycache__"]
            files += [os.path.relpath(os.path.join(root, n), src) for n in names]
    for f in files:
        os.makedirs(os.path.dirname(os.path.join(dest, f)), exist_ok=True)
        shutil.copy2(os.path.join(src, f), os.path.join(dest, f))
    return "copy of the working tree (%d files)" % len(files)


def self_test():
    sample = "\n".join(["text", "```sh", "scripts/run-main.sh   # main", "scripts/run-tests.sh",
                        "# a comment", "", "build/x --y > f.txt  # readme-test: skip (why)",
                        "```", "```cmake", "not_a_shell_command()", "```", "```sh",
                        "build/aerolin gen models/m.aero -o out/", "```"])
    got = [c for _, c in commands(sample)]
    check(got == ["scripts/run-main.sh   # main", "build/aerolin gen models/m.aero -o out/"],
          "extraction keeps sh lines in order, skips run-tests.sh, the marker, comments: %s" % got)
    pred, what = expected_product("build/aerolin gen models/m.aero -o out/", "/nonexistent")
    check(what == "out/m.c exists" and not pred(""), "gen -o DIR: DIR/NAME.c is the product")
    pred, what = expected_product("a > navion.md  # x", "/nonexistent")
    check(what == "navion.md is written", "> FILE: the file is the product")
    pred, what = expected_product("build/aerolin check m --samples 2", "/")
    check(not pred("  \n") and pred("PASS"), "otherwise stdout must not be empty")


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return
    src, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    copy = "--copy" in sys.argv[3:]
    with open(os.path.join(src, "README.md")) as f:
        cmds = commands(f.read())
    check(any(c.startswith("scripts/run-main.sh") for _, c in cmds) and len(cmds) >= 5,
          "README.md has the main job and the usage commands (%d commands)" % len(cmds))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    clone = os.path.join(work, "aerolin")
    print("tree: %s" % fresh_tree(src, clone, copy), flush=True)
    env = dict(os.environ)
    for var in ("AEROLIN_TEMPLATES", "AEROLIN_VERBOSE", "CC"):  # a newcomer has none of these
        env.pop(var, None)
    for line, cmd in cmds:
        # The timeout is a hang guard (the first command builds everything), not a speed target.
        p = subprocess.run(["bash", "-c", "set -o pipefail; " + cmd], cwd=clone, env=env,
                           capture_output=True, text=True, timeout=5400)
        if not check(p.returncode == 0, "README.md:%d `%s` exits 0 (got %d)"
                     % (line, cmd, p.returncode)):
            sys.stdout.write(p.stdout[-1500:] + p.stderr[-3000:])
            continue
        pred, what = expected_product(cmd, clone)
        check(pred(p.stdout), "README.md:%d `%s` %s" % (line, cmd.split(" #")[0].strip(), what))
        if cmd.startswith("scripts/run-main.sh"):
            main_job_output(p.stdout, p.stderr, clone)
    if not failures:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
