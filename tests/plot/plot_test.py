#!/usr/bin/env python3
"""plot_test.py - `aerolin plot` and the --plot options (tests/plot), with Python's standard library only.

  plot_test.py AEROLIN SRC WORK kinds     every picture of the fixtures (tests/plot/*.csv, *.json)
                                          to PNG and SVG: each PNG valid (signature, every chunk's
                                          CRC, IHDR size = --size, the inflated IDAT exactly
                                          height * (1 + width * bytes per pixel), many colours),
                                          each SVG XML of that size naming what it draws; the
                                          gnuplot script (--script) holds the data of the spec
  plot_test.py AEROLIN SRC WORK errors    bad input exits non-zero with a clear message and leaves
                                          no file (nor a temporary; an old target unchanged):
                                          gnuplot missing from PATH, gnuplot failing (its stderr
                                          shown), not an aerolin file, missing columns, bad --what,
                                          --size, extension, a target that is no regular file
  plot_test.py AEROLIN SRC WORK commands  `aerolin modes --plot` and `aerolin simulate --plot` on
                                          the Navion, through a temporary CSV (removed) or -o's
  plot_test.py AEROLIN SRC WORK sweep     a real `aerolin sweep` of the Navion (V = 100:250:10):
                                          the root locus, wn and zeta of its CSV, the same picture
                                          from its JSON, and sweep --plot

The fixtures are input data in the documents' formats: simulate_navion.csv and modes_navion.csv
as the commands wrote them, sweep_navion.csv and sweep_grid2.csv written by hand in the sweep CSV
format of the plan (notes/issue12.md), shape_nd.json a hand-written JSON document with the
nondimensional mode-shape tables. Exit 77 (skipped) when gnuplot is not installed, except for
`errors`, which needs no gnuplot.
"""
import binascii
import csv
import math
import os
import shutil
import stat
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL: " + what)
    return cond


def run(aerolin, work, args, env_extra=None, command="plot"):
    env = dict(os.environ)
    env["AEROLIN_CACHE_DIR"] = os.path.join(work, "cache")
    env["TMPDIR"] = os.path.join(work, "tmp")
    os.makedirs(env["TMPDIR"], exist_ok=True)
    if env_extra:
        env.update(env_extra)
    p = subprocess.run([aerolin, command] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout, p.stderr


# ---- the picture checks ------------------------------------------------------------------------

def unfilter(raw, height, stride, bpp):
    """The PNG scanlines with their filters undone (RFC 2083, 6)."""
    prev, rows = bytearray(stride), []
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        elif f != 0:
            raise ValueError("filter type %d" % f)
        rows.append(line)
        prev = line
    return rows


def check_png(path, width, height, what):
    """A valid PNG of width x height that is not blank."""
    if not check(os.path.isfile(path), "%s: %s was written" % (what, path)):
        return
    data = open(path, "rb").read()
    if not check(data[:8] == b"\x89PNG\r\n\x1a\n", "%s: PNG signature" % what):
        return
    pos, chunks = 8, []
    while pos + 12 <= len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        crc, = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        check(binascii.crc32(kind + body) & 0xffffffff == crc, "%s: CRC of chunk %r" % (what, kind))
        chunks.append((kind, body))
        pos += 12 + n
    check(pos == len(data), "%s: the chunks fill the file" % what)
    if not check(chunks and chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND",
                 "%s: IHDR first, IEND last" % what):
        return
    w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    check((w, h) == (width, height), "%s: IHDR %dx%d, expected %dx%d" % (what, w, h, width, height))
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(ctype)
    if not check(channels and interlace == 0, "%s: colour type %d, interlace %d" % (what, ctype, interlace)):
        return
    bpp = max(1, channels * depth // 8)
    stride = (w * channels * depth + 7) // 8
    try:
        raw = zlib.decompress(b"".join(b for k, b in chunks if k == b"IDAT"))
    except zlib.error as e:
        check(False, "%s: the image data inflates (%s)" % (what, e))
        return
    if not check(len(raw) == h * (1 + stride), "%s: %d bytes of image data, expected %d x (1 + %d)"
                 % (what, len(raw), h, stride)):
        return
    colours = set()
    for line in unfilter(raw, h, stride, bpp):
        if len(colours) > 50:
            break
        colours.update(bytes(line[x:x + bpp]) for x in range(0, stride - bpp + 1, bpp))
    check(len(colours) > 20, "%s: %d distinct colours (a blank picture?)" % (what, len(colours)))


def svg_text(path, width, height, what):
    """The SVG's text (every <text>), after checking it is XML of width x height."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        check(False, "%s: %s is XML (%s)" % (what, path, e))
        return ""
    check(root.tag.endswith("svg"), "%s: the root element is svg" % what)
    check((root.get("width"), root.get("height")) == (str(width), str(height)),
          "%s: svg width/height %s x %s, expected %d x %d" % (what, root.get("width"), root.get("height"),
                                                               width, height))
    return "\n".join("".join(e.itertext()) for e in root.iter() if e.tag.endswith("text"))


# ---- the sweep CSV, read by the spec (not by the program) --------------------------------------

def read_sweep(path):
    comments, rows, header = [], [], None
    with open(path, newline="") as f:
        lines = [l for l in f]
    body = []
    for l in lines:
        if l.startswith("#") and header is None and not body:
            comments.append(l[1:].strip())
        else:
            body.append(l)
    reader = csv.reader(body)
    header = next(reader)
    for r in reader:
        rows.append(r)
    names = [h.split(" [")[0] for h in header]
    return comments, names, rows


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def datablocks(script):
    """The script's datablocks: name -> list of segments (lists of float tuples)."""
    blocks, name, lines = {}, None, script.split("\n")
    for l in lines:
        if name is None and l.endswith(" << EOD"):
            name, segs = l.split()[0], [[]]
        elif name is not None and l == "EOD":
            blocks[name] = [s for s in segs if s]
            name = None
        elif name is not None:
            if l.strip():
                segs[-1].append(tuple(float(v) for v in l.split()))
            else:
                segs.append([])
    return blocks


def expected_curves(names, rows, x, other, cols, conj_of=None):
    """The curves the spec asks for: the values of cols per row, rows grouped by the other axes,
    sorted by x, broken at a missing value; conj_of (an im column): the conjugate, im negated,
    of the rows whose im > 0 only."""
    xi, ci = names.index(x), [names.index(c) for c in cols]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(number(r[names.index(o)]) for o in other), []).append(r)
    curves = []
    for key in sorted(groups):
        seg = []
        for r in sorted(groups[key], key=lambda r: number(r[xi])):
            point = tuple(number(r[c]) for c in ci)
            ok = all(math.isfinite(v) for v in point) and math.isfinite(number(r[xi]))
            if conj_of:
                ok = ok and number(r[names.index(conj_of)]) > 0
                point = tuple(-v if c == conj_of else v for c, v in zip(cols, point))
            if not ok:
                if seg:
                    curves.append(seg)
                seg = []
                continue
            seg.append(point)
        if seg:
            curves.append(seg)
    return curves


def close(a, b, tol=1e-12):
    return all(len(s) == len(t) and all(len(p) == len(q) and all(abs(u - v) <= tol * max(1, abs(u))
                                                                  for u, v in zip(p, q))
                                        for p, q in zip(s, t)) for s, t in zip(a, b)) and len(a) == len(b)


def check_rootlocus_script(script, path, x, what):
    """Every branch's block and its conjugate's hold the spec's curves; labels name the branches."""
    comments, names, rows = read_sweep(path)
    axes = [c.split(" [")[0].split(":")[0][5:] for c in comments if c.startswith("axis ")]
    other = [a for a in axes if a != x]
    blocks = datablocks(script)
    branches = sorted(int(n[1:-3]) for n in names if n.startswith("b") and n.endswith("_re"))
    for k, b in enumerate(branches):
        re_, im = "b%d_re" % b, "b%d_im" % b
        want = expected_curves(names, rows, x, other, [re_, im, x])
        check(close(blocks.get("$b%d" % k, []), want),
              "%s: branch %d's block holds its (re, im, %s) curves" % (what, b, x))
        want = expected_curves(names, rows, x, other, [re_, im, x], conj_of=im)
        check(close(blocks.get("$c%d" % k, []), want),
              "%s: branch %d's conjugate block (im < 0) holds its curves" % (what, b))
        labels = [r[names.index("b%d_name" % b)] for r in rows if r[names.index("b%d_name" % b)]]
        if labels:
            name = max(set(labels), key=labels.count).replace("'", "''")
            check("'%s' at " % name in script, "%s: branch %d labelled %r" % (what, b, name))


# ---- the tests -----------------------------------------------------------------------------------

def fixture(src, name):
    return os.path.join(src, "tests", "plot", name)


def render(aerolin, work, args, out, what):
    rc, _, err = run(aerolin, work, args + ["-o", out])
    check(rc == 0, "%s: exit %d: %s" % (what, rc, err))
    return rc == 0


def test_kinds(aerolin, src, work):
    sweep, grid2 = fixture(src, "sweep_navion.csv"), fixture(src, "sweep_grid2.csv")
    sim, modes, nd = fixture(src, "simulate_navion.csv"), fixture(src, "modes_navion.csv"), fixture(src, "shape_nd.json")
    cases = [
        # name, file, args, texts the SVG must show (at a size that fits every panel's labels)
        ("rootlocus", sweep, [], ["short period", "phugoid", "Dutch roll", "spiral", "roll subsidence", "V [ft/s]", "Re [1/s]"]),
        ("rootlocus_grid2", grid2, ["--what", "rootlocus", "--x", "xcg"], ['short period, "quoted"', "phugoid", "heave", "xcg"]),
        ("wn", sweep, ["--what", "wn"], ["short period", "wn [rad/s]", "V [ft/s]"]),
        ("zeta", grid2, ["--what", "zeta", "--x", "V [ft/s]"], ["phugoid", "zeta", "V [ft/s]"]),
        ("time", sim, ["--what", "time"], ["u [ft/s]", "theta [rad]", "alpha [rad]", "nonlinear", "linear", "t [s]"]),
        ("time_chosen", sim, ["--y", "q,theta", "--title", "it's a \"title\""], ["q [rad/s]", "theta [rad]", "it's a \"title\""]),
        ("shape", modes, [], ["short period", "phugoid", "Dutch roll", "theta", "u", "dimensional"]),
        ("shape_nd", nd, ["--what", "shape"], ["pitch 'one'", "heave, two", "q", "nondimensional"]),
    ]
    for name, path, args, texts in cases:
        png, svg = os.path.join(work, name + ".png"), os.path.join(work, name + ".svg")
        w, h = (1200, 1000) if name == "time" else (700, 500)
        if render(aerolin, work, [path] + args + ["--size", "640x480"], png, name + " png"):
            check_png(png, 640, 480, name + " png")
        if render(aerolin, work, [path] + args + ["--size", "%dx%d" % (w, h)], svg, name + " svg"):
            text = svg_text(svg, w, h, name + " svg")
            for t in texts:
                check(t in text, "%s svg: shows %r" % (name, t))
    # the default size: by the panels (time: 18 columns with a linear partner, 3 x 6 panels)
    out = os.path.join(work, "default_size.png")
    if render(aerolin, work, [sim], out, "time, default size"):
        check_png(out, 3 * 520, 6 * 230, "time, default size")
    # the data the scripts hold, against the spec read here
    for name, path, x, args in [("rl", sweep, "V", []), ("rl_grid2", grid2, "V", []),
                                ("rl_grid2_xcg", grid2, "xcg", ["--x", "xcg"])]:
        gp = os.path.join(work, name + ".gp")
        if render(aerolin, work, [path, "--script", gp] + args, os.path.join(work, name + ".png"), name):
            script = open(gp).read()
            check_rootlocus_script(script, path, x, name)
            check("set output '%s'" % os.path.join(work, name + ".png") in script,
                  "%s: the kept script draws into the picture's own name" % name)
    # wn against xcg in the two-axis fixture: a curve per V, the failed point a gap
    gp = os.path.join(work, "wn_xcg.gp")
    if render(aerolin, work, [grid2, "--what", "wn", "--x", "xcg", "--script", gp], os.path.join(work, "wn_xcg.svg"), "wn_xcg"):
        _, names, rows = read_sweep(grid2)
        blocks = datablocks(open(gp).read())
        for k, b in enumerate([1, 2, 3, 4]):
            want = expected_curves(names, rows, "xcg", ["V"], ["xcg", "b%d_wn" % b])
            check(close(blocks.get("$b%d" % k, []), want), "wn_xcg: branch %d's curves against xcg" % b)
    # time: each panel's column and its linear partner, in the script's one datablock
    gp = os.path.join(work, "time.gp")
    if render(aerolin, work, [sim, "--y", "w,q", "--script", gp], os.path.join(work, "time_wq.png"), "time w,q"):
        block = datablocks(open(gp).read())["$sim"][0]
        text = open(sim).read()
        first = text[:text.index("\n\n")]  # the table simulation (the solver's follows)
        table = list(csv.reader([l for l in first.split("\n") if not l.startswith("#")]))
        head = [h.split(" [")[0] for h in table[0]]
        cols = [head.index(c) for c in ["t", "w", "w_linear", "q", "q_linear"]]
        want = [tuple(float(r[c]) for c in cols) for r in table[1:]]
        check(close([block], [want]), "time: the datablock is t, w, w_linear, q, q_linear")
    # shape: the arrows' tips are magnitude / largest at the phase, per mode
    gp = os.path.join(work, "shape.gp")
    if render(aerolin, work, [nd, "--script", gp], os.path.join(work, "shape_nd2.png"), "shape script"):
        blocks = datablocks(open(gp).read())
        check(close(blocks.get("$m0", []), [[(0.0, 0.0), (30.0, 1.0), (-90.0, 0.5)]]),
              "shape: mode 1's tips (phase, magnitude / largest) after the origin, the zero "
              "component left out")
        check(close(blocks.get("$m1", []), [[(0.0, 0.0), (180.0, 1.0), (0.0, 0.25), (90.0, 0.125)]]),
              "shape: mode 2's tips")
        arrows = [l for l in open(gp).read().split("\n") if l.startswith("set arrow")]
        tips = [tuple(float(v) for v in l.split(" to ")[1].split()[0].split(",")) for l in arrows]
        want = [(math.cos(math.radians(a)) * r, math.sin(math.radians(a)) * r)
                for a, r in [(30, 1), (-90, 0.5), (180, 1), (0, 0.25), (90, 0.125)]]
        check(close([tips], [want]), "shape: an arrow from the origin to each tip")
    # JSON report of `aerolin modes --format json` is in the commands test (it needs the model)


def no_leftovers(directory, keep, what):
    extra = sorted(set(os.listdir(directory)) - set(keep))
    check(not extra, "%s: nothing left in %s (found %s)" % (what, directory, extra))


def test_errors(aerolin, src, work):
    sweep, sim = fixture(src, "sweep_navion.csv"), fixture(src, "simulate_navion.csv")
    out_dir = os.path.join(work, "out")
    os.makedirs(out_dir, exist_ok=True)
    out = os.path.join(out_dir, "picture.png")
    bad_text = os.path.join(work, "not_aerolin.csv")
    open(bad_text, "w").write("a,b\n1,2\n")
    no_im = os.path.join(work, "no_im.csv")
    _, names, _ = read_sweep(sweep)
    lines = open(sweep).read().split("\n")
    hdr = next(i for i, l in enumerate(lines) if l.startswith("point,"))
    lines[hdr] = lines[hdr].replace("b1_im [rad/s]", "b1_imag [rad/s]")
    open(no_im, "w").write("\n".join(lines))
    trim_doc = os.path.join(work, "trim.csv")
    open(trim_doc, "w").write("# aerolin trim, model navion\n# table x0: 1 rows x 1 columns; x\nx0,value\nu [ft/s],176\n")
    bad_json = os.path.join(work, "bad.json")
    open(bad_json, "w").write('{"document": 1, "model": "m", "tables": {"A": {"rows": 2, "cols": 1, "data": [[1]]}}}')
    broken_json = os.path.join(work, "broken.json")
    open(broken_json, "w").write('{"document": 1, "model": ')
    cases = [
        # args, exit status, message
        ([os.path.join(work, "nonexistent.csv")], 1, "cannot open"),
        ([bad_text], 1, "not an aerolin document"),
        ([no_im, "--what", "rootlocus"], 1, "branch 1 has b1_re but no b1_im column"),
        ([trim_doc], 1, "a trim document, nothing to draw"),
        ([sim, "--what", "rootlocus"], 1, "no sweep table"),
        ([sweep, "--what", "time"], 1, "no time table"),
        ([sweep, "--what", "shape"], 1, "no mode-shape tables"),
        ([sweep, "--x", "nosuch"], 1, "--x 'nosuch': no such column"),
        ([sim, "--y", "u,nosuch"], 1, "'nosuch' is no column"),
        ([bad_json], 1, "table 'A' is not"),
        ([broken_json], 1, "not valid JSON"),
        ([sweep, "--what", "bode"], 2, "unknown --what 'bode'"),
        ([sweep, "--size", "800"], 2, "bad --size '800'"),
        ([sweep, "--size", "5x5"], 2, "bad --size '5x5'"),
        ([sweep, "--bogus"], 2, "unknown option '--bogus'"),
    ]
    for args, status, message in cases:
        rc, stdout, err = run(aerolin, work, args + ["-o", out])
        what = "plot %s" % " ".join(os.path.basename(a) for a in args)
        check(rc == status, "%s: exit %d, expected %d (%s)" % (what, rc, status, err.strip()))
        check(message in err, "%s: message %r in %r" % (what, message, err))
        check(err.startswith("aerolin plot: "), "%s: the message names the command" % what)
        check(stdout == "", "%s: nothing on stdout" % what)
        no_leftovers(out_dir, [], what)
    rc, _, err = run(aerolin, work, [sweep, "-o", os.path.join(out_dir, "picture.jpg")])
    check(rc == 2 and "ends in .png or .svg" in err, "a .jpg target: exit 2 (%d: %s)" % (rc, err))
    rc, _, err = run(aerolin, work, [sweep])
    check(rc == 2 and "give -o" in err, "no -o: exit 2 (%d: %s)" % (rc, err))
    # gnuplot missing: a PATH without it
    empty = os.path.join(work, "empty_path")
    os.makedirs(empty, exist_ok=True)
    rc, _, err = run(aerolin, work, [sweep, "-o", out], {"PATH": empty})
    check(rc == 1 and "gnuplot is not installed" in err and "gnuplot-nox" in err,
          "no gnuplot on PATH: exit 1 and the message (%d: %s)" % (rc, err))
    no_leftovers(out_dir, [], "no gnuplot")
    # gnuplot failing, after writing part of the picture: its stderr shown, nothing left, an old
    # target unchanged
    fake = os.path.join(work, "fake_path")
    os.makedirs(fake, exist_ok=True)
    with open(os.path.join(fake, "gnuplot"), "w") as f:
        f.write("#!/bin/sh\n"
                "out=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$2\")\n"
                "printf 'PNG half' > \"$out\"\n"
                "echo \"line 12: fake gnuplot: it broke\" >&2\n"
                "exit 1\n")
    os.chmod(os.path.join(fake, "gnuplot"), 0o755)
    open(out, "w").write("old picture")
    for target in [out, os.path.join(out_dir, "new.svg")]:
        rc, _, err = run(aerolin, work, [sweep, "-o", target], {"PATH": fake + ":" + os.environ.get("PATH", "")})
        check(rc == 1 and "gnuplot failed (exit status 1)" in err and "fake gnuplot: it broke" in err,
              "failing gnuplot: exit 1 with its stderr (%d: %s)" % (rc, err))
    check(open(out).read() == "old picture", "failing gnuplot: the old target unchanged")
    no_leftovers(out_dir, ["picture.png"], "failing gnuplot")
    no_leftovers(os.path.join(work, "tmp"), [], "failing gnuplot: no temporary script left")
    os.remove(out)
    # targets that are no regular file: refused, left as they are
    os.mkdir(out)
    rc, _, err = run(aerolin, work, [sweep, "-o", out])
    check(rc == 1 and "not a regular file" in err and os.path.isdir(out),
          "a directory as the target: exit 1, kept (%d: %s)" % (rc, err))
    os.rmdir(out)
    fifo = os.path.join(out_dir, "fifo.svg")
    os.mkfifo(fifo)
    rc, _, err = run(aerolin, work, [sweep, "-o", fifo])
    check(rc == 1 and "not a regular file" in err and stat.S_ISFIFO(os.lstat(fifo).st_mode),
          "a FIFO as the target: exit 1, kept (%d: %s)" % (rc, err))
    os.remove(fifo)
    rc, _, err = run(aerolin, work, [sweep, "-o", os.path.join(work, "no", "such", "dir.png")])
    check(rc == 1 and "cannot create a file next to" in err, "a missing directory: exit 1 (%d: %s)" % (rc, err))
    no_leftovers(out_dir, [], "the error cases")


def test_commands(aerolin, src, work):
    navion = os.path.join(src, "models", "navion.aero")
    tmp = os.path.join(work, "tmp")
    point = ["--trim", "level", "--set", "V=176"]
    # modes in text with --plot: the CSV document through a temporary, removed afterwards
    png = os.path.join(work, "modes.png")
    rc, out, err = run(aerolin, work, [navion] + point + ["--plot", png, "--no-cache"], command="modes")
    check(rc == 0 and "short period" in out, "modes --plot: exit 0 and the table (%d: %s)" % (rc, err))
    if rc == 0:
        check_png(png, 3 * 380, 2 * 400 + 40, "modes --plot")
    no_leftovers(tmp, [], "modes --plot: its temporary CSV removed")
    # modes -o FILE.csv --plot: the picture drawn from that file; JSON report drawn by plot
    csvf, svg = os.path.join(work, "modes.csv"), os.path.join(work, "modes.svg")
    rc, out, err = run(aerolin, work, [navion] + point + ["--format", "csv", "-o", csvf, "--plot", svg], command="modes")
    check(rc == 0 and os.path.isfile(csvf), "modes -o csv --plot svg: exit 0 (%d: %s)" % (rc, err))
    if rc == 0:
        text = svg_text(svg, 3 * 380, 2 * 400 + 40, "modes --plot svg")
        for name in ["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral", "theta"]:
            check(name in text, "modes --plot svg: shows %r" % name)
    rc, out, err = run(aerolin, work, [navion] + point + ["--format", "json"], command="modes")
    jsonf = os.path.join(work, "modes.json")
    open(jsonf, "w").write(out)
    if render(aerolin, work, [jsonf, "--size", "600x400"], os.path.join(work, "modes_json.png"), "plot of the modes JSON report"):
        check_png(os.path.join(work, "modes_json.png"), 600, 400, "plot of the modes JSON report")
    # a bad --plot name is refused before any work: nothing on stdout
    rc, out, err = run(aerolin, work, [navion] + point + ["--plot", os.path.join(work, "m.jpg")], command="modes")
    check(rc == 2 and out == "" and "--plot" in err, "modes --plot m.jpg: exit 2, no output (%d: %s)" % (rc, err))
    # simulate --linear --plot: the states against their linear model, CSV on stdout
    sim = point + ["--input", "de=doublet:amp=1deg,start=0.5,width=0.5", "--duration", "3", "--dt", "0.05", "--linear"]
    png = os.path.join(work, "simulate.png")
    rc, out, err = run(aerolin, work, [navion] + sim + ["--plot", png], command="simulate")
    check(rc == 0 and out.startswith("# aerolin simulate"), "simulate --plot: exit 0, the CSV on stdout (%d: %s)" % (rc, err))
    if rc == 0:
        check_png(png, 2 * 520, 4 * 230, "simulate --plot (8 states: 2 x 4 panels)")
    no_leftovers(tmp, [], "simulate --plot: its temporary CSV removed")
    svg = os.path.join(work, "simulate.svg")
    rc, out, err = run(aerolin, work, [navion] + sim + ["--format", "json", "--plot", svg], command="simulate")
    check(rc == 0 and out.lstrip().startswith("{"), "simulate --format json --plot: exit 0 (%d: %s)" % (rc, err))
    if rc == 0:
        text = svg_text(svg, 2 * 520, 4 * 230, "simulate --plot svg")
        for name in ["u [ft/s]", "w [ft/s]", "q [rad/s]", "theta [rad]", "linear"]:
            check(name in text, "simulate --plot svg: shows %r" % name)
        check("alpha [rad]" not in text, "simulate --plot: the states only (no output panel alpha)")
    csvf, png = os.path.join(work, "simulate.csv"), os.path.join(work, "simulate2.png")
    rc, out, err = run(aerolin, work, [navion] + sim + ["-o", csvf, "--plot", png], command="simulate")
    check(rc == 0 and out == "" and os.path.isfile(csvf) and os.path.isfile(png),
          "simulate -o csv --plot: both files (%d: %s)" % (rc, err))
    no_leftovers(tmp, [], "simulate -o --plot: no temporary")


def test_sweep(aerolin, src, work):
    rc, _, _ = run(aerolin, work, ["--help"], command="sweep")
    if rc != 0:
        print("aerolin sweep is not there yet: skipped")
        sys.exit(77)
    navion = os.path.join(src, "models", "navion.aero")
    csvf = os.path.join(work, "sweep.csv")
    rc, _, err = run(aerolin, work, [navion, "--trim", "level", "--grid", "V=100:250:10", "-o", csvf], command="sweep")
    if not check(rc == 0, "sweep of the Navion: exit %d (%s)" % (rc, err)):
        return
    gp = os.path.join(work, "sweep.gp")
    if render(aerolin, work, [csvf, "--script", gp, "--size", "800x600"], os.path.join(work, "sweep_rl.png"), "sweep rootlocus"):
        check_png(os.path.join(work, "sweep_rl.png"), 800, 600, "sweep rootlocus")
        check_rootlocus_script(open(gp).read(), csvf, "V", "sweep rootlocus")
    for what in ["rootlocus", "wn", "zeta"]:
        svg = os.path.join(work, "sweep_%s.svg" % what)
        if render(aerolin, work, [csvf, "--what", what, "--size", "800x600"], svg, "sweep " + what):
            text = svg_text(svg, 800, 600, "sweep " + what)
            for name in ["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral", "V [ft/s]"]:
                check(name in text, "sweep %s: shows %r" % (what, name))
    # the sweep's JSON draws the same picture: the same datablocks and labels
    jsonf, gpj = os.path.join(work, "sweep.json"), os.path.join(work, "sweep_json.gp")
    rc, _, err = run(aerolin, work, [navion, "--trim", "level", "--grid", "V=100:250:10", "--format", "json",
                                     "-o", jsonf], command="sweep")
    if check(rc == 0, "sweep --format json: exit %d (%s)" % (rc, err)) and \
            render(aerolin, work, [jsonf, "--script", gpj, "--size", "800x600"], os.path.join(work, "sweep_json.png"), "sweep JSON"):
        a, b = open(gp).read(), open(gpj).read()
        ba, bb = datablocks(a), datablocks(b)
        check(sorted(ba) == sorted(bb) and all(close(ba[k], bb[k], 1e-9) for k in ba),
              "sweep JSON: the datablocks of the CSV's picture")
        labels = lambda t: [l.split(" at ")[0] for l in t.split("\n") if l.startswith("set label")]
        check(labels(a) == labels(b), "sweep JSON: the labels of the CSV's picture")
    png = os.path.join(work, "sweep_plot.png")
    rc, _, err = run(aerolin, work, [navion, "--trim", "level", "--grid", "V=100:250:10", "--plot", png], command="sweep")
    check(rc == 0, "sweep --plot: exit %d (%s)" % (rc, err))
    if rc == 0:
        check_png(png, 900, 650, "sweep --plot (the root locus at its default size)")


def main():
    aerolin, src, work, mode = sys.argv[1:5]
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(os.path.join(work, "tmp"))
    if mode != "errors" and not shutil.which("gnuplot"):
        print("gnuplot is not installed: skipped")
        return 77
    {"kinds": test_kinds, "errors": test_errors, "commands": test_commands, "sweep": test_sweep}[mode](
        aerolin, src, work)
    if failures:
        print("%d failure(s)" % failures)
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
