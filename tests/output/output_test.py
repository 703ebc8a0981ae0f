#!/usr/bin/env python3
"""output_test.py - `aerolin gen` writes a model's files all together or not at all, recovers what an interrupted run left, and its messages name the right thing.

Usage: output_test.py AEROLIN SOURCE_DIR WORK_DIR TEST
WORK_DIR is emptied first. The interruption is simulated with the writer's test hook
AEROLIN_TEST_FAIL_AFTER_RENAMES=N (exit status 86 right after the N-th rename, nothing cleaned up,
as a kill would leave it).
"""
import os
import shutil
import subprocess
import sys

failures = []
HOOK = "AEROLIN_TEST_FAIL_AFTER_RENAMES"
NAVION_FILES = ("navion.h", "navion.c", "aerolin_model.h")


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(*args, env_extra=None, cwd=None):
    env = dict(os.environ)
    env.pop(HOOK, None)
    if env_extra:
        env.update(env_extra)
    p = subprocess.run([AEROLIN] + list(args), cwd=cwd or SRC, capture_output=True, text=True,
                       timeout=240, env=env)
    return p.returncode, p.stdout, p.stderr


def gen(model, out, expect=0, env_extra=None):
    rc, _, err = run("gen", model, "-o", out, env_extra=env_extra)
    if not check(rc == expect, "aerolin gen %s -o %s exits %d (got %d)" % (model, out, expect, rc)):
        sys.stdout.write(err[-3000:])
    return err


def snapshot(d):
    """name -> (bytes, mtime_ns) of every regular file directly in d; directories as None."""
    res = {}
    for n in sorted(os.listdir(d)):
        p = os.path.join(d, n)
        if os.path.isfile(p) and not os.path.islink(p):
            with open(p, "rb") as f:
                res[n] = (f.read(), os.stat(p).st_mtime_ns)
        else:
            res[n] = None
    return res


def temporaries(d):
    """Every name in d that looks like a temporary of aerolin (either version)."""
    return [n for n in os.listdir(d) if n.startswith(".aerolin-gen.") or ".tmp" in n]


def read(p):
    with open(p, "rb") as f:
        return f.read()


def make_v2(dirname):
    """A Navion whose wing area differs: its navion.h (banner hash) and navion.c (defaults) differ
    from the bundled model's, aerolin_model.h does not. Returns the model path (relative to SRC is
    not needed: every generation of it below names it the same way)."""
    os.makedirs(dirname, exist_ok=True)
    text = read(os.path.join(SRC, "models/navion.aero")).decode()
    assert "param S = 184 [ft^2]" in text
    path = os.path.join(dirname, "navion.aero")
    with open(path, "w") as f:
        f.write(text.replace("param S = 184 [ft^2]", "param S = 185 [ft^2]"))
    return path


def fresh(model, name):
    """A fresh generation of model in its own directory: the reference set."""
    d = os.path.join(WORK, "fresh_" + name)
    os.makedirs(d)
    gen(model, d)
    return {n: read(os.path.join(d, n)) for n in os.listdir(d)}


def same_set(d, ref, what, names=NAVION_FILES):
    for n in names:
        p = os.path.join(d, n)
        check(os.path.isfile(p) and read(p) == ref[n], "%s: %s is the one of a fresh generation" % (what, n))


# ---- the tests -------------------------------------------------------------------------------------

def t_conflict():
    """out/navion.c is a directory: nothing is written, navion.h keeps its content and mtime."""
    out = os.path.join(WORK, "out")
    os.makedirs(os.path.join(out, "navion.c"))
    with open(os.path.join(out, "navion.h"), "w") as f:
        f.write("/* an old navion.h */\n")
    os.utime(os.path.join(out, "navion.h"), ns=(1_000_000_000_000_000_000, 1_000_000_000_000_000_000))
    before = snapshot(out)
    err = gen("models/navion.aero", out, expect=1)
    check("navion.c" in err and "directory" in err, "the message names navion.c as a directory: " + err.strip())
    check(snapshot(out) == before, "the directory is as before (navion.h same content and mtime, "
          "no aerolin_model.h): %s" % sorted(os.listdir(out)))
    check(not temporaries(out), "no temporaries left: %s" % temporaries(out))


def interrupted(follow_model, follow_files):
    out = os.path.join(WORK, "out")
    os.makedirs(out)
    gen("models/navion.aero", out)
    v2 = make_v2(os.path.join(WORK, "v2"))
    ref = fresh(v2, "v2")
    v1h = read(os.path.join(out, "navion.h"))
    check(ref["navion.h"] != v1h and ref["navion.c"] != read(os.path.join(out, "navion.c")),
          "the two generations differ in navion.h and navion.c (else the test shows nothing)")
    gen(v2, out, expect=86, env_extra={HOOK: "1"})
    # The hook stopped after the first rename: a mixed set and the temporary directory are left.
    check(read(os.path.join(out, "navion.h")) == ref["navion.h"] and
          read(os.path.join(out, "navion.c")) != ref["navion.c"],
          "after the interruption navion.h is new and navion.c old (the hook worked)")
    check(any(n.startswith(".aerolin-gen.") for n in os.listdir(out)),
          "after the interruption its temporary directory is there")
    model = v2 if follow_model is None else follow_model
    gen(model, out)
    same_set(out, ref, "after the next run")
    for n in follow_files:
        check(os.path.isfile(os.path.join(out, n)), "the next run wrote %s" % n)
    check(not temporaries(out), "no temporaries left: %s" % temporaries(out))


def t_interrupted():
    """Interrupted after the first rename, then the same model again: one consistent set."""
    interrupted(None, ())


def t_interrupted_other_model():
    """Interrupted, then another model into the same directory: the interrupted set is completed
    first (navion.h and navion.c both of the interrupted generation), the other model written."""
    interrupted("models/b747_fc2.aero", ("b747_fc2.h", "b747_fc2.c"))


def t_stale():
    """Temporaries of a crashed run (new and old style) are removed; nothing else is touched."""
    out = os.path.join(WORK, "out")
    os.makedirs(out)
    gen("models/navion.aero", out)
    ref = snapshot(out)
    # A run killed before its journal: a temporary directory with half-written files.
    stale = os.path.join(out, ".aerolin-gen.Ab12Cd")
    os.makedirs(stale)
    for n in ("new.navion.h", "new.navion.c", "old.navion.h", "journal.part"):
        with open(os.path.join(stale, n), "w") as f:
            f.write("half written")
    # A stale temporary of an older aerolin version.
    with open(os.path.join(out, ".navion.c.tmp4242.0"), "w") as f:
        f.write("half written")
    # Unrelated things that look a little alike: all must stay as they are.
    unrelated = {"notes.txt": "mine", ".navion.c.tmp": "mine", ".aerolin-genX": "mine",
                 "navion.c.tmp1.0": "mine", ".navion.c.tmpabc.0": "mine"}
    for n, text in unrelated.items():
        with open(os.path.join(out, n), "w") as f:
            f.write(text)
    other = os.path.join(out, ".aerolin-gen.Zz99Yy")   # ours by name, holding a file not ours
    os.makedirs(other)
    with open(os.path.join(other, "precious"), "w") as f:
        f.write("mine")
    keep = {n: snapshot(out)[n] for n in unrelated}
    err = gen("models/navion.aero", out)
    after = snapshot(out)
    check(not os.path.exists(stale), "the stale temporary directory is removed")
    check(not os.path.exists(os.path.join(out, ".navion.c.tmp4242.0")),
          "the old-style stale temporary is removed")
    for n in unrelated:
        check(after.get(n) == keep[n], "unrelated %s untouched (content and mtime)" % n)
    check(read(os.path.join(other, "precious")) == b"mine",
          "a file not aerolin's inside a temporary directory is left (and its directory)")
    for n in NAVION_FILES:
        check(after[n] == ref[n], "%s unchanged (same content and mtime)" % n)
    check("error" not in err, "no error: " + err.strip())


def t_unchanged():
    """A second run leaves every file untouched (same mtime) and creates no temporary."""
    out = os.path.join(WORK, "out")
    os.makedirs(out)
    gen("models/navion.aero", out)
    first = snapshot(out)
    rc, _, err = run("gen", "models/navion.aero", "-o", out, "--stats")
    check(rc == 0, "second run exits 0")
    check("0 files written, 3 unchanged" in err, "--stats says 0 written, 3 unchanged")
    check(snapshot(out) == first, "every file keeps its content and mtime")
    check(sorted(os.listdir(out)) == sorted(NAVION_FILES), "nothing else in the directory: %s" % os.listdir(out))


def t_rollback():
    """A run that died while undoing a failed rename (rollback marker): the next run finishes the
    undoing, back to the old files."""
    out = os.path.join(WORK, "out")
    os.makedirs(out)
    gen("models/navion.aero", out)
    v1 = {n: read(os.path.join(out, n)) for n in NAVION_FILES}
    v2 = make_v2(os.path.join(WORK, "v2"))
    ref = fresh(v2, "v2")
    # As a run of v2 leaves it after moving navion.h in, failing on navion.c, and dying after the
    # rollback marker: navion.h new in place, the old one linked as old.navion.h.
    t = os.path.join(out, ".aerolin-gen.Rb00Rb")
    os.makedirs(t)
    os.link(os.path.join(out, "navion.h"), os.path.join(t, "old.navion.h"))
    os.link(os.path.join(out, "navion.c"), os.path.join(t, "old.navion.c"))
    with open(os.path.join(t, "new.navion.c"), "wb") as f:
        f.write(ref["navion.c"])
    with open(os.path.join(out, "navion.h.new"), "wb") as f:
        f.write(ref["navion.h"])
    os.rename(os.path.join(out, "navion.h.new"), os.path.join(out, "navion.h"))
    with open(os.path.join(t, "journal"), "w") as f:
        f.write("aerolin gen journal 1\n=navion.h\n=navion.c\n")
    open(os.path.join(t, "rollback"), "w").close()
    # The next run into the directory, of another model, finishes the undoing first.
    gen("models/b747_fc2.aero", out)
    for n in NAVION_FILES:
        check(read(os.path.join(out, n)) == v1[n], "%s is the old one again" % n)
    check(not temporaries(out), "no temporaries left: %s" % temporaries(out))


def t_messages():
    """-o naming a regular file, or nothing."""
    f = os.path.join(WORK, "plain_file")
    with open(f, "w") as fh:
        fh.write("x")
    rc, _, err = run("gen", "models/navion.aero", "-o", f)
    check(rc == 1 and "is not a directory" in err and "does not exist" not in err,
          "-o FILE says 'is not a directory': " + err.strip())
    # A missing -o DIR is created with its parents; one that cannot be (under a file) is named.
    missing = os.path.join(WORK, "missing", "deeper")
    rc, _, err = run("gen", "models/navion.aero", "-o", missing)
    check(rc == 0 and os.path.isfile(os.path.join(missing, "navion.c")),
          "-o MISSING/DEEPER is created: " + err.strip())
    rc, _, err = run("gen", "models/navion.aero", "-o", os.path.join(f, "sub"))
    check(rc == 1 and "cannot create the output directory" in err,
          "-o FILE/SUB says it cannot create it: " + err.strip())
    check(read(f) == b"x", "the regular file is untouched")


def t_verify_location():
    """verify names the .dml file and its line, never a FILE.dml.aero that does not exist."""
    dml = os.path.join(SRC, "tests/output/cases/gen_fails.dml")
    rc, out, err = run("verify", dml, cwd=WORK)
    check(rc == 1, "verify of a file whose model does not generate exits 1 (got %d)" % rc)
    check(dml + ":11: error:" in err, "the error is at gen_fails.dml:11 (its variableDef): " + err.strip())
    check(".dml.aero" not in err, "no FILE.dml.aero is named")
    check("--model-out" in err and "verification model" in err,
          "it says the other place is in the verification model, written by --model-out")
    mo = os.path.join(WORK, "vm.aero")
    rc, out, err = run("verify", dml, "--model-out", mo, cwd=WORK)
    check(rc == 1 and dml + ":11: error:" in err, "with --model-out: the .dml line too: " + err.strip())
    check(os.path.isfile(mo) and (mo + ":") in err, "and the place in the written model (%s)" % mo)
    if os.path.isfile(mo):
        # The place given in the written model really holds the translated definition of k.
        import re
        m = re.search(re.escape(mo) + r":(\d+):", err)
        lines = read(mo).decode().split("\n")
        check(m is not None and "dml_k" in lines[int(m.group(1)) - 1],
              "that line of the written model defines dml_k")


def t_concurrent():
    """Runs of two versions of the model into one directory at the same time take turns: the
    result is one whole set, either version's, and no temporaries."""
    out = os.path.join(WORK, "out")
    os.makedirs(out)
    v2 = make_v2(os.path.join(WORK, "v2"))
    refs = [fresh(os.path.join(SRC, "models/navion.aero"), "v1"), fresh(v2, "v2")]
    env = dict(os.environ)
    env.pop(HOOK, None)
    for rnd in range(3):
        procs = [subprocess.Popen([AEROLIN, "gen", m, "-o", out], cwd=SRC, env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                 for m in (os.path.join(SRC, "models/navion.aero"), v2) * 3]
        rcs = [p.wait(timeout=240) for p in procs]
        check(all(rc == 0 for rc in rcs), "round %d: every run exits 0 (%s)" % (rnd, rcs))
        got = {n: read(os.path.join(out, n)) for n in NAVION_FILES}
        check(any(all(got[n] == ref[n] for n in NAVION_FILES) for ref in refs),
              "round %d: the files are one generation's, not a mix" % rnd)
        check(not temporaries(out), "round %d: no temporaries left: %s" % (rnd, temporaries(out)))


def t_eval():
    """NAME_eval is generated only with --eval: without it neither file declares it and the
    descriptor's .eval is NULL; with it both do and the descriptor points at it. Both compile as
    strict C99."""
    plain, full = os.path.join(WORK, "plain"), os.path.join(WORK, "full")
    gen("models/navion.aero", plain)
    rc, _, err = run("gen", "models/navion.aero", "-o", full, "--eval")
    check(rc == 0, "gen --eval exits 0: " + err)
    pc, ph = read(os.path.join(plain, "navion.c")), read(os.path.join(plain, "navion.h"))
    fc, fh = read(os.path.join(full, "navion.c")), read(os.path.join(full, "navion.h"))
    check(b"navion_eval" not in pc and b"navion_eval" not in ph, "no navion_eval without --eval")
    check(b".eval = NULL," in pc, "the descriptor's .eval is NULL without --eval")
    check(b"\nint navion_eval(" in fc and b"\nint navion_eval(" in fh, "--eval defines and declares it")
    check(b".eval = navion_eval," in fc, "the descriptor points at it with --eval")
    check(len(pc) < len(fc), "the file without eval is the smaller")
    for d in (plain, full):
        cc = subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-c",
                             os.path.join(d, "navion.c"), "-o", os.path.join(d, "navion.o")],
                            capture_output=True, text=True)
        check(cc.returncode == 0, "%s compiles as strict C99: %s" % (d, cc.stderr[-500:]))


TESTS = {"conflict": t_conflict, "interrupted": t_interrupted,
         "interrupted_other_model": t_interrupted_other_model, "stale": t_stale,
         "unchanged": t_unchanged, "concurrent": t_concurrent, "rollback": t_rollback, "messages": t_messages,
         "verify_location": t_verify_location, "eval": t_eval}

if __name__ == "__main__":
    if len(sys.argv) != 5 or sys.argv[4] not in TESTS:
        sys.exit("usage: output_test.py AEROLIN SOURCE_DIR WORK_DIR {%s}" % ",".join(TESTS))
    AEROLIN, SRC, WORK = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    TESTS[sys.argv[4]]()
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    print("all checks passed")
