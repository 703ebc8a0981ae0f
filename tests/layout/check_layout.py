#!/usr/bin/env python3
"""check_layout.py - the architecture as a test: file and function sizes, include cycles, and which
stage may use which (by #include and by the symbols each object file takes from the others).

  check_layout.py sizes    ROOT                 files <= 1000 lines (800 soft), functions <= 150
  check_layout.py includes ROOT                 no #include cycle; includes follow the stage order
  check_layout.py calls    ROOT OBJ...          no cycle of calls between files; calls follow it too
  check_layout.py docs     ROOT                 README.md and docs/architecture.md list every source
                                                folder, and every folder they list exists
"""
import collections
import os
import re
import subprocess
import sys

FILE_LIMIT, FILE_SOFT, FUNC_LIMIT = 1000, 800, 150
SOURCE_DIRS = ("generator", "runtime", "cli")
EXEMPT = {"runtime/include/aerolin.h"}  # the one public header is the manual
SUFFIXES = (".c", ".cpp", ".h")

# Each unit may use itself and what it lists: the data path top to bottom. A unit is a folder of
# generator/ (driver.c is the unit "driver"), cli/, or a runtime file group named below.
ALLOWED = {
    "generator/ginac": set(),
    "generator/base": {"generator/ginac"},
    "generator/front": {"generator/base", "generator/ginac"},
    "generator/core": {"generator/base", "generator/ginac"},
    "generator/back": {"generator/core", "generator/base", "generator/ginac"},
    "generator/explain": {"generator/front", "generator/core", "generator/base", "generator/ginac"},
    "generator/driver": {"generator/front", "generator/core", "generator/back", "generator/base",
                         "generator/ginac"},
    "cli": {"generator/driver", "generator/explain", "generator/front", "generator/back",
            "generator/core", "generator/base", "generator/ginac", "runtime", "templates"},
    "runtime": {"templates"},
    "templates": set(),
}


def sources(root):
    for top in SOURCE_DIRS:
        for d, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if f.endswith(SUFFIXES):
                    yield os.path.relpath(os.path.join(d, f), root)


def unit_of(rel):
    parts = rel.split("/")
    if parts[0] == "generator":
        return "generator/driver" if len(parts) == 2 else "generator/" + parts[1]
    return parts[0]


def function_lengths(text):
    """(name, first line, length) of every function body that opens with '{' alone in column 0."""
    lines = text.split("\n")
    out, start = [], None
    for i, line in enumerate(lines):
        if line == "{" and i > 0:
            j = i - 1  # back up over the signature's continuation lines
            while j > 0 and lines[j - 1].strip() and not lines[j - 1].startswith(("}", "#", "/*", " *")) \
                    and not lines[j - 1].rstrip().endswith((";", "*/", "}")):
                j -= 1
            m = re.search(r"(\w+)\s*\(", " ".join(lines[j:i]))
            start = (m.group(1) if m else "?", j + 1)
        elif line.startswith("}") and start:
            out.append((start[0], start[1], i + 2 - start[1]))
            start = None
    return out


def check_sizes(root):
    bad = 0
    for rel in sources(root):
        text = open(os.path.join(root, rel), encoding="utf-8").read()
        n = text.count("\n")
        if rel not in EXEMPT:
            if n > FILE_LIMIT:
                print(f"{rel}: {n} lines, over the limit of {FILE_LIMIT}")
                bad += 1
            elif n > FILE_SOFT:
                print(f"{rel}: note: {n} lines, over the soft target of {FILE_SOFT}")
        for name, line, length in function_lengths(text):
            if length > FUNC_LIMIT:
                print(f"{rel}:{line}: function {name} is {length} lines, over the limit of {FUNC_LIMIT}")
                bad += 1
    return bad


def cycles(graph):
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    index, low, on, stack, out = {}, {}, set(), [], []
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(set(graph) | {w for ws in graph.values() for w in ws}):
        if v not in index:
            visit(v)
    return sorted(out)


def report(graph, what, why):
    """Cycles and stage-order violations of a file graph; returns the count of problems."""
    bad = 0
    for a in sorted(graph):
        for b in sorted(graph[a]):
            ua, ub = unit_of(a), unit_of(b)
            if ua != ub and ub not in ALLOWED.get(ua, set()):
                print(f"{a}: {what} {b} ({why(a, b)}): {ua} may not use {ub}")
                bad += 1
    for comp in cycles(graph):
        edges = [f"{a} -> {b}" for a in comp for b in sorted(graph.get(a, ())) if b in comp]
        print(f"{what} cycle among {len(comp)} files: " + "; ".join(edges))
        bad += 1
    return bad


def check_includes(root):
    graph = collections.defaultdict(set)
    for rel in sources(root):
        for line in open(os.path.join(root, rel), encoding="utf-8"):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            name = m.group(1)
            for base in (os.path.dirname(rel), "generator", "cli", "runtime/include", "runtime/src",
                         "templates"):
                cand = os.path.normpath(os.path.join(base, name))
                if os.path.exists(os.path.join(root, cand)):
                    graph[rel].add(cand)
                    break
            else:
                print(f"{rel}: #include \"{name}\" not found in the tree")
                return 1
    return report(graph, "includes", lambda a, b: "#include")


def check_calls(root, objects):
    defined, wanted = {}, {}
    for obj in objects:
        # CMake names objects after their source: .../aerolin_gen.dir/front/parse.c.o
        rel = None
        for top in ("generator", "cli", "runtime"):
            m = re.search(r"/(%s)\.dir/(.*)\.o$" % ("|".join(["aerolin_gen", "aerolin_cli", "aerolin",
                                                              "aerolin_rt"])), obj)
            if m:
                prefix = {"aerolin_gen": "generator/", "aerolin_cli": "cli/", "aerolin": "cli/",
                          "aerolin_rt": "runtime/"}[m.group(1)]
                rel = prefix + m.group(2)
                break
        if rel is None:
            print(f"{obj}: not an object of aerolin_gen, aerolin_cli, aerolin or aerolin_rt")
            return 1
        out = subprocess.run(["nm", "-P", obj], capture_output=True, text=True, check=True).stdout
        defined[rel], wanted[rel] = set(), set()
        for line in out.splitlines():
            f = line.split()
            if len(f) >= 2:
                (wanted if f[1] == "U" else defined)[rel].add(f[0]) if f[1] in "UTDBRVWC" else None
    owner = {s: rel for rel, syms in defined.items() for s in syms}
    graph, via = collections.defaultdict(set), {}
    for rel, syms in wanted.items():
        for s in sorted(syms):
            o = owner.get(s)
            if o and o != rel:
                graph[rel].add(o)
                via.setdefault((rel, o), s)
    return report(graph, "calls", lambda a, b: via[(a, b)])


def source_folders(root):
    """Every folder under SOURCE_DIRS that holds a source file, as 'generator/front/'."""
    found = set()
    for rel in sources(root):
        found.add(os.path.dirname(rel) + "/")
    return found


def documented_folders(path):
    """Paths in the first cell of the layout table rows of a Markdown file: | `path/` | ... |."""
    listed = set()
    for line in open(path, encoding="utf-8"):
        m = re.match(r"\|\s*`([^`]+)`\s*\|", line)
        if m:
            listed.add(m.group(1))
    return listed


def check_docs(root):
    bad = 0
    folders = source_folders(root)
    for doc in ("README.md", "docs/architecture.md"):
        listed = documented_folders(os.path.join(root, doc))
        for f in sorted(folders - listed):
            print(f"{doc}: the layout table does not list {f}")
            bad += 1
        for f in sorted(listed):
            if "<" in f:  # a pattern such as tests/<area>/
                continue
            if not os.path.exists(os.path.join(root, f)):
                print(f"{doc}: the layout table lists {f}, which does not exist")
                bad += 1
    return bad


def main(argv):
    if len(argv) < 3 or argv[1] not in ("sizes", "includes", "calls", "docs"):
        print(__doc__)
        return 2
    root = argv[2]
    bad = {"sizes": lambda: check_sizes(root), "includes": lambda: check_includes(root),
           "calls": lambda: check_calls(root, argv[3:]), "docs": lambda: check_docs(root)}[argv[1]]()
    print(f"{argv[1]}: {bad} problem(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
