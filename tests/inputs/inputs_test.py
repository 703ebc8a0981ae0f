#!/usr/bin/env python3
"""inputs_test.py - hostile input files through `aerolin gen` and `aerolin verify` (tests/inputs).

Usage: inputs_test.py AEROLIN SOURCE_DIR WORK_DIR CASE [--sanitized]

Each CASE runs aerolin on files that are devices, directories, FIFOs, sparse files over the size
limit, files with a byte-order mark, XML entities or a 10 MB name, and asserts the exit status, every
line of the messages (location included) and that no output file was written. Files that cannot live
in the tree (FIFOs, 300 MB sparse files, the long name) are made in WORK_DIR at run time.
"""
import os
import resource
import shutil
import subprocess
import sys

AEROLIN, SRC, WORK, CASE = sys.argv[1:5]
SANITIZED = "--sanitized" in sys.argv[5:]
failures = []


def limit_memory():
    # Without the fix aerolin reads /dev/zero until memory runs out: bound it so that the test
    # fails instead of the machine swapping (AddressSanitizer reserves far more address space).
    if not SANITIZED:
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


def fresh_dir(name):
    path = os.path.join(WORK, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def run(args, cwd):
    try:
        p = subprocess.run([AEROLIN] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=120, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return None, b"", b"(timed out: a FIFO was waited on, or a file read without end)"
    return p.returncode, p.stdout, p.stderr


def check(what, cond, detail=""):
    if not cond:
        failures.append("%s%s" % (what, ("\n    " + detail) if detail else ""))


def expect_error(args, cwd, lines, out=None, status=1):
    """aerolin ARGS fails with exactly LINES on stderr (then 'N error(s) generated.'), writing nothing."""
    out = out or fresh_dir("out_" + CASE)
    rc, _, err = run(args + (["-o", out] if args[0] == "gen" else []), cwd)
    text = err.decode("utf-8", "replace")
    n = sum(1 for line in lines if ": error: " in line)
    want = "".join(line + "\n" for line in lines) + "%d error%s generated.\n" % (n, "" if n == 1 else "s")
    check("%s: exit status %s, expected %d" % (" ".join(args), rc, status), rc == status, text[:2000])
    check("%s: messages" % " ".join(args), text == want,
          "expected:\n" + want + "    got:\n" + text[:2000])
    check("%s: output written to %s" % (" ".join(args), out), not os.listdir(out), str(os.listdir(out)))


def expect_success(args, cwd, files=(), stdout_has=None):
    out = fresh_dir("out_" + CASE)
    rc, so, err = run(args + (["-o", out] if args[0] == "gen" else []), cwd)
    text = err.decode("utf-8", "replace")
    check("%s: exit status %s, expected 0" % (" ".join(args), rc), rc == 0, text[:2000])
    for f in files:
        check("%s: %s not written" % (" ".join(args), f), os.path.isfile(os.path.join(out, f)))
    if stdout_has:
        check("%s: output lacks %r" % (" ".join(args), stdout_has), stdout_has in so.decode(), so.decode())


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def case_dev_zero():
    expect_error(["gen", "/dev/zero"], SRC, ["aerolin: error: /dev/zero: is not a regular file"])
    expect_error(["gen", "zero_csv.aero"], SRC,
                 ["zero_csv.aero:5:18: error: the CSV file '/dev/zero' is not a regular file"])
    expect_error(["gen", "zero_daveml.aero"], SRC,
                 ["zero_daveml.aero:4:12: error: the DAVE-ML file '/dev/zero' is not a regular file"])
    expect_error(["verify", "/dev/zero"], SRC, ["aerolin: error: /dev/zero: is not a regular file"])


def case_directory():
    expect_error(["gen", "fixtures"], SRC, ["aerolin: error: fixtures: is a directory"])
    expect_error(["gen", "dir_inputs.aero"], SRC,
                 ["dir_inputs.aero:6:12: error: the DAVE-ML file '.' is a directory",
                  "dir_inputs.aero:5:18: error: the CSV file 'fixtures' is a directory"])
    expect_error(["verify", "fixtures"], SRC, ["aerolin: error: fixtures: is a directory"])


def case_fifo():
    work = fresh_dir("fifo")
    for name in ("fifo.aero", "fifo.csv", "fifo.dml"):
        os.mkfifo(os.path.join(work, name))
    write(os.path.join(work, "fifo_inputs.aero"),
          'model fifo_inputs "FIFOs as input files"\nstates x\nbreakpoints A = [0, 1]\n'
          'table T(A) = csv("fifo.csv")\ndaveml a = "fifo.dml"\nder(x) = -x + T(x)\n')
    expect_error(["gen", "fifo.aero"], work, ["aerolin: error: fifo.aero: is not a regular file"])
    expect_error(["gen", "fifo_inputs.aero"], work,
                 ["fifo_inputs.aero:5:12: error: the DAVE-ML file 'fifo.dml' is not a regular file",
                  "fifo_inputs.aero:4:18: error: the CSV file 'fifo.csv' is not a regular file"])


def case_too_large():
    # Sparse: 300 MB that cost no disk and are refused before a byte is read.
    work = fresh_dir("large")
    for name in ("big.aero", "big.csv", "big.dml"):
        with open(os.path.join(work, name), "wb") as f:
            f.truncate(300 << 20)
    write(os.path.join(work, "big_inputs.aero"),
          'model big_inputs "large input files"\nstates x\nbreakpoints A = [0, 1]\n'
          'table T(A) = csv("big.csv")\ndaveml a = "big.dml"\nder(x) = -x + T(x)\n')
    expect_error(["gen", "big.aero"], work, ["aerolin: error: big.aero: is larger than 256 MiB"])
    expect_error(["gen", "big_inputs.aero"], work,
                 ["big_inputs.aero:5:12: error: the DAVE-ML file 'big.dml' is larger than 256 MiB",
                  "big_inputs.aero:4:18: error: the CSV file 'big.csv' is larger than 256 MiB"])
    expect_error(["verify", "big.dml"], work, ["aerolin: error: big.dml: is larger than 256 MiB"])


def case_bom():
    # bom.aero and bom.csv start with a byte-order mark and are otherwise plain.
    expect_success(["gen", "bom.aero"], SRC, ["bom.c", "bom.h"])
    # Columns count as if the mark were not there.
    expect_error(["gen", "bom_error.aero"], SRC,
                 ["bom_error.aero:1:35: error: unexpected 'extra' after the description"])
    expect_error(["gen", "bom_csv_error.aero"], SRC,
                 ["bom_error.csv:1:4: error: value '2x' is not a number"])


def case_entities():
    # Internal entities are substituted (in a <cn>, an attribute and as an element); the check
    # cases (y = 2 x + 3) pass through the generated C.
    expect_success(["gen", "entity_internal.aero"], SRC, ["entity_internal.c"])
    expect_success(["verify", "entity_internal.dml"], SRC, stdout_has="2 passed, 0 failed")
    # External entities (general and parameter) are refused, never read (fixtures/secret.txt exists).
    expect_error(["gen", "entity_external.aero"], SRC,
                 ["entity_external.dml:10: error: external entity 'fixtures/secret.txt' is not read: "
                  "a DAVE-ML file must be self-contained (internal entities are substituted)",
                  "entity_external.aero:5:12: note: in the DAVE-ML file imported here"])
    expect_error(["gen", "entity_parameter.aero"], SRC,
                 ["entity_parameter.dml:5: error: external entity 'fixtures/secret.txt' is not read: "
                  "a DAVE-ML file must be self-contained (internal entities are substituted)",
                  "entity_parameter.aero:5:12: note: in the DAVE-ML file imported here"])
    # Substitution keeps libxml2's expansion limit: the billion laughs are one error, at the use.
    expect_error(["gen", "entity_laughs.aero"], SRC,
                 ["entity_laughs.dml:17:73: error: Detected an entity reference loop",
                  "entity_laughs.aero:5:12: note: in the DAVE-ML file imported here"])
    # An entity no DTD declares (an HTML &nbsp; pasted into a file that names an external DTD,
    # which is never loaded) is an error at each use: the attribute (libxml2 points past its closing
    # quote, column 66) and the <cn> (past the ';', column 63) - never an empty number read as ''.
    expect_error(["gen", "entity_undeclared.aero"], SRC,
                 ["entity_undeclared.dml:7:66: error: Entity 'nbsp' not defined",
                  "entity_undeclared.dml:9:63: error: Entity 'nbsp' not defined",
                  "entity_undeclared.aero:5:12: note: in the DAVE-ML file imported here"])


def case_long_name():
    work = fresh_dir("long")
    n = 10_000_000
    write(os.path.join(work, "long.aero"), 'model long "a 10 MB name"\nstates x\nder(x) = -x + %s\n' % ("a" * n))
    expect_error(["gen", "long.aero"], work,
                 ["long.aero:3:15: error: a name of %d bytes: names are at most 255 bytes long" % n])
    # A name the model language never sees (a DAVE-ML varID) is shortened where it is printed
    # (1 MB: libxml2 refuses attributes over 10 MB).
    n = 1_000_000
    vid = "v" * n
    write(os.path.join(work, "long.dml"),
          '<?xml version="1.0"?>\n<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">\n'
          '<variableDef name="a" varID="%s" units="" initialValue="1"/>\n'
          '<variableDef name="b" varID="%s" units="" initialValue="2"/>\n</DAVEfunc>\n' % (vid, vid))
    write(os.path.join(work, "long_dml.aero"), 'model long_dml "a 10 MB varID"\nstates x\n'
          'daveml d = "long.dml"\nder(x) = -x\n')
    expect_error(["gen", "long_dml.aero"], work,
                 ["long.dml:4: error: a second variableDef with varID '%s...' (%d bytes) (the first "
                  "is at line 3)" % ("v" * 64, n),
                  "long_dml.aero:3:12: note: in the DAVE-ML file imported here"])


CASES = {"dev_zero": case_dev_zero, "directory": case_directory, "fifo": case_fifo,
         "too_large": case_too_large, "bom": case_bom, "entities": case_entities,
         "long_name": case_long_name}
CASES[CASE]()
for f in failures:
    print("FAIL", f)
print("%s: %s" % (CASE, "%d failure(s)" % len(failures) if failures else "ok"))
sys.exit(1 if failures else 0)
