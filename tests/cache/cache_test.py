#!/usr/bin/env python3
"""cache_test.py - the compiled-model cache of the CLI (cli/cache.c, docs/cli.md): one test per run.

Usage: cache_test.py AEROLIN SOURCE_DIR WORK_DIR TEST
Every run gets AEROLIN_CACHE_DIR inside WORK_DIR (emptied first), so the tests never touch ~/.cache,
and AEROLIN_CACHE_DEBUG=1, whose stderr lines ("model cache hit KEY", "miss KEY", "stored KEY",
"evicted KEY") say what the cache did. Expected outputs are those of the same command with
--no-cache, i.e. compiled as before the cache existed.
"""
import os
import re
import shutil
import stat
import subprocess
import sys

AEROLIN, SRC, WORK, TEST = sys.argv[1:5]
NAVION = os.path.join(SRC, "models", "navion.aero")
LINEARIZE = ["linearize", NAVION, "--point", "reference"]
MODES = ["modes", NAVION, "--trim", "level", "--set", "V=176"]
CACHE = os.path.join(WORK, "cache")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def env_for(cache=CACHE, **extra):
    env = dict(os.environ)
    env.pop("AEROLIN_CACHE_DIR", None)
    if cache is not None:
        env["AEROLIN_CACHE_DIR"] = cache
    env["AEROLIN_CACHE_DEBUG"] = "1"
    env.update(extra)
    return env


def run(args, env=None, expect=0):
    p = subprocess.run([AEROLIN] + args, capture_output=True, text=True, cwd=SRC,
                       env=env if env is not None else env_for(), timeout=600)
    if p.returncode != expect:
        check(False, "%s: exit %d, expected %d; stderr:\n%s" % (" ".join(args), p.returncode, expect,
                                                                 p.stderr))
    return p


def events(stderr, kind):
    return re.findall(r"^aerolin: model cache %s ([0-9a-f]{64})$" % kind, stderr, re.M)


def entries(d=CACHE):
    return sorted(f for f in os.listdir(d) if re.fullmatch(r"[0-9a-f]{64}\.so", f)) if os.path.isdir(d) else []


def reference(args):
    """The command's stdout compiled without the cache."""
    return run(args + ["--no-cache"], env=env_for()).stdout


def model_variant(name, area):
    """A copy of the Navion whose wing area default differs: other generated C, so another key."""
    text = open(NAVION).read()
    changed = re.sub(r"(param\s+S\s*=\s*)184\b", r"\g<1>%s" % area, text, count=1)
    assert changed != text, "navion.aero has no 'param S = 184'"
    path = os.path.join(WORK, name + ".aero")
    with open(path, "w") as f:
        f.write(changed)
    return path


def test_hit():
    want = reference(LINEARIZE)
    first = run(LINEARIZE)
    miss = events(first.stderr, "miss")
    check(len(miss) == 1 and events(first.stderr, "stored") == miss, "first run: a miss, then stored")
    check(first.stdout == want, "first run prints what the uncached command prints")
    check(stat.S_IMODE(os.stat(CACHE).st_mode) == 0o700, "the cache directory is created 0700")
    check(entries() == [miss[0] + ".so"] if miss else False, "one entry, named by its key")
    second = run(LINEARIZE)
    check(events(second.stderr, "hit") == miss and not events(second.stderr, "miss"),
          "second run: a hit on the same key")
    check(second.stdout == want, "the cached model gives the same output")
    # The entry is the shared object and a trailer naming its key and the SHA-256 of its bytes.
    data = open(os.path.join(CACHE, entries()[0]), "rb").read()
    check(data.startswith(b"\x7fELF") and (b"AEROLIN-CACHE-1 " + miss[0].encode()) in data[-200:],
          "entry = ELF object + trailer with the key")


def test_location():
    """$AEROLIN_CACHE_DIR, else $XDG_CACHE_HOME/aerolin, else $HOME/.cache/aerolin."""
    xdg = os.path.join(WORK, "xdg")
    run(LINEARIZE, env=env_for(cache=None, XDG_CACHE_HOME=xdg))
    check(len(entries(os.path.join(xdg, "aerolin"))) == 1, "XDG_CACHE_HOME/aerolin is used")
    home = os.path.join(WORK, "home")
    env = env_for(cache=None, HOME=home)
    env.pop("XDG_CACHE_HOME", None)
    run(LINEARIZE, env=env)
    check(len(entries(os.path.join(home, ".cache", "aerolin"))) == 1, "HOME/.cache/aerolin is used")


def test_key_model():
    run(LINEARIZE)
    other = model_variant("navion_s185", 185)
    p = run(["linearize", other, "--point", "reference"])
    check(len(events(p.stderr, "miss")) == 1, "a changed model is a miss")
    check(len(entries()) == 2, "and a second entry")
    p = run(["linearize", other, "--point", "reference"])
    check(len(events(p.stderr, "hit")) == 1, "the changed model hits its own entry next time")


def test_key_compiler():
    first = run(LINEARIZE)
    wrapper = os.path.join(WORK, "cc-wrapper")
    with open(wrapper, "w") as f:
        f.write("#!/bin/sh\nexec cc \"$@\"\n")
    os.chmod(wrapper, 0o755)
    p = run(LINEARIZE, env=env_for(CC=wrapper))
    miss = events(p.stderr, "miss")
    check(len(miss) == 1 and miss != events(first.stderr, "miss"), "another compiler is another key")
    check(p.stdout == first.stdout, "same output with the other compiler")
    # The same compiler changed in place (new size and mtime) is another key too.
    with open(wrapper, "a") as f:
        f.write("# changed\n")
    p = run(LINEARIZE, env=env_for(CC=wrapper))
    check(len(events(p.stderr, "miss")) == 1 and events(p.stderr, "miss") != miss,
          "a changed compiler binary is another key")
    check(len(entries()) == 3, "three entries for three compilers")


def test_no_cache():
    p = run(LINEARIZE + ["--no-cache"])
    check(not re.search("model cache", p.stderr), "--no-cache: the cache is not consulted")
    check(not os.path.exists(CACHE), "--no-cache: the cache directory is not even created")
    run(LINEARIZE)
    p = run(LINEARIZE + ["--no-cache"])
    check(not events(p.stderr, "hit"), "--no-cache compiles although an entry exists")
    p = run(["trim", NAVION, "--kind", "level", "--set", "V=176", "--no-cache"])
    check(not re.search("model cache", p.stderr), "trim takes --no-cache")
    p = run(["check", NAVION, "--samples", "2", "--no-cache"])
    check(not re.search("model cache", p.stderr), "check takes --no-cache")
    for cmd in ("linearize", "trim", "modes", "check"):
        p = run([cmd, "--help"])
        check("--no-cache" in p.stdout, cmd + " --help lists --no-cache")


def only_entry():
    e = entries()
    return os.path.join(CACHE, e[0]) if len(e) == 1 else None


def test_corrupt():
    want = run(LINEARIZE).stdout
    path = only_entry()
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.truncate(size // 2)
    p = run(LINEARIZE)
    check("is corrupt; rebuilding it" in p.stderr and not events(p.stderr, "hit"),
          "a truncated entry is rebuilt, not loaded")
    check(p.stdout == want and os.path.getsize(path) == size, "rebuilt: right output, whole entry")
    with open(path, "r+b") as f:  # one byte of the object changed, the size kept
        f.seek(size // 3)
        b = f.read(1)
        f.seek(size // 3)
        f.write(bytes([b[0] ^ 0xFF]))
    p = run(LINEARIZE)
    check("is corrupt; rebuilding it" in p.stderr and p.stdout == want,
          "an entry whose bytes do not hash to the recorded SHA-256 is rebuilt")
    p = run(LINEARIZE)
    check(len(events(p.stderr, "hit")) == 1, "the rebuilt entry is used next time")
    # Another model's valid entry under this key: its trailer names another key.
    other = model_variant("navion_s190", 190)
    q = run(["linearize", other, "--point", "reference"])
    other_entry = os.path.join(CACHE, events(q.stderr, "miss")[0] + ".so")
    shutil.copyfile(other_entry, path)
    p = run(LINEARIZE)
    check("is corrupt; rebuilding it" in p.stderr and p.stdout == want,
          "an entry recording another key is not loaded")


def test_refused_dir():
    want = run(LINEARIZE).stdout
    for mode, what in ((0o770, "group"), (0o707, "world")):
        os.chmod(CACHE, mode)
        p = run(LINEARIZE)
        check("is group- or world-writable; compiling without it" in p.stderr,
              "a %s-writable cache directory: warned" % what)
        check(p.stderr.count("warning") == 1, "warned once")
        check(not events(p.stderr, "hit") and p.stdout == want,
              "%s-writable directory: not loaded, the command still works" % what)
    os.chmod(CACHE, 0o700)
    # A cache that cannot even be made (under a plain file; chmod would not stop root).
    plain = os.path.join(WORK, "plain")
    open(plain, "w").close()
    p = run(LINEARIZE, env=env_for(cache=os.path.join(plain, "cache")))
    check("cannot be created" in p.stderr and p.stderr.count("warning") == 1 and p.stdout == want,
          "an impossible cache directory: warned once, the command works")


def test_refused_entry():
    want = run(LINEARIZE).stdout
    path = only_entry()
    os.chmod(path, 0o720)
    p = run(LINEARIZE)
    check("is group- or world-writable" in p.stderr and not events(p.stderr, "hit"),
          "a group-writable entry is refused")
    check(p.stdout == want, "and the command still works")
    check(stat.S_IMODE(os.stat(path).st_mode) == 0o720, "the refused entry is left alone")
    if os.geteuid() != 0:  # root may chown; everyone else cannot make an entry another user's
        print("(an entry owned by another user cannot be made without root: not tested)")
    else:
        os.chmod(path, 0o700)
        os.chown(path, 1, 1)
        p = run(LINEARIZE)
        check("is owned by another user" in p.stderr and not events(p.stderr, "hit"),
              "an entry owned by another user is refused")


def test_symlink():
    want = run(LINEARIZE).stdout
    path = only_entry()
    real = os.path.join(WORK, "elsewhere.so")
    shutil.move(path, real)  # a valid entry, reached through a symbolic link
    os.symlink(real, path)
    p = run(LINEARIZE)
    check("it is a symbolic link" in p.stderr and not events(p.stderr, "hit"),
          "a symlinked entry is refused")
    check(p.stdout == want and os.path.islink(path), "the command works; the link is left alone")


def test_eviction():
    a = run(LINEARIZE)
    key_a = events(a.stderr, "miss")[0]
    size = os.path.getsize(os.path.join(CACHE, key_a + ".so"))
    # Room for two entries of this size, not three (the variants differ by a few bytes).
    env = env_for(AEROLIN_CACHE_MAX_MB="%.9f" % (2.5 * size / 1048576))
    b_model, c_model = model_variant("navion_b", 185), model_variant("navion_c", 186)
    b = run(["linearize", b_model, "--point", "reference"], env=env)
    key_b = events(b.stderr, "miss")[0]
    check(len(entries()) == 2 and not events(b.stderr, "evicted"), "two entries fit")
    p = run(LINEARIZE, env=env)  # A used again: B is now the least recently used
    check(events(p.stderr, "hit") == [key_a], "A hit")
    c = run(["linearize", c_model, "--point", "reference"], env=env)
    key_c = events(c.stderr, "miss")[0]
    check(events(c.stderr, "evicted") == [key_b], "the third entry evicts the least recently used (B)")
    check(entries() == sorted([key_a + ".so", key_c + ".so"]), "A and C remain")
    tiny = env_for(AEROLIN_CACHE_MAX_MB="0")
    p = run(["linearize", b_model, "--point", "reference"], env=tiny)
    check(entries() == [key_b + ".so"], "bound 0: only the entry just made is kept")
    p = run(LINEARIZE, env=env_for(AEROLIN_CACHE_MAX_MB="lots"), expect=0)
    check("AEROLIN_CACHE_MAX_MB='lots' is not a size" in p.stderr, "a bad bound is reported")


def test_concurrent():
    """Four processes on an empty cache, all compiling the same key: all succeed, same output."""
    want = reference(MODES)
    procs = [subprocess.Popen([AEROLIN] + MODES, cwd=SRC, env=env_for(), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(4)]
    results = [p.communicate(timeout=600) + (p.returncode,) for p in procs]
    check(all(r[2] == 0 for r in results), "all four succeed")
    check(all(r[0] == want for r in results), "all four print the uncached output")
    check(len(entries()) == 1, "one entry")
    check(not [f for f in os.listdir(CACHE) if f.startswith("tmp-")], "no temporary file left")
    p = run(MODES)
    check(len(events(p.stderr, "hit")) == 1 and p.stdout == want, "the entry they left is valid")


def test_test_env():
    """ctest gives every test a cache in the build tree (tests/cache/CMakeLists.txt)."""
    want = os.environ.get("AEROLIN_TEST_CACHE_DIR")
    check(want and os.environ.get("AEROLIN_CACHE_DIR") == want,
          "AEROLIN_CACHE_DIR is the build tree's test cache, not ~/.cache")


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    globals()["test_" + TEST]()
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
