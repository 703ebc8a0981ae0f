#!/usr/bin/env python3
"""count_ops.py - counts the arithmetic operations (+ - * / and libm calls) in one function of a generated C file, the way the peers counted.

Usage: python3 bench/peer/count_ops.py GENERATED.c FUNCTION [--blocks fx,fu] [--json]

The peers (bench/peer/README.md) counted "+ - * / and libm calls in the printed C of the A,B
function". The exact rule used here:
- Only the body of FUNCTION is read (from its definition's opening brace to the matching closing
  one); comments are removed first, so `/* -dMach */` and numbers such as `1e-05` (whose sign is
  part of the number token) count nothing.
- ops = binary `+ - * /` (an operator is binary when the token before it ends an operand: a
  number, a name, `)` or `]`) + function calls (a name followed by `(`: sqrt, pow, sin, cos, tan,
  asin, acos, atan, atan2, exp, log, fabs, ... each one op, whatever it computes; `sizeof` and
  control keywords are not calls) + compound assignments (`+= -= *= /=`, one op each).
- Unary minus is reported apart (`neg`); `ops_with_neg` = ops + neg. PERFORMANCE.md does not
  say how the peers treated it, but its aerolin figures (480 at L0, 2 418 at L4, "same harness")
  match ops_with_neg of today's generated jac (461 + 19 = 480; 2 396 + 23 = 2 419), so
  ops_with_neg is taken as the peers' rule and `ops` (binary operators and calls only) is shown
  beside it. Unary plus counts nothing. Array indexing and the `=` of a store or a declaration
  count nothing.
- A store of a constant (`fxd[3] = 0.0;`) costs no operation; stores of the constant 0 are
  counted apart (`zero_stores`, per output array), other constant stores as `const_stores`.
- --blocks A,B (default: fx,fu when the function writes fx, otherwise every array it writes):
  `ops_blocks` counts the operations of the statements those arrays' stores need, i.e. the stores
  themselves and the transitive closure of the temporaries (`const double tN = ...;`) they read,
  each temporary once (any statement of another form, e.g. `t += ...`, is counted in every
  selection: aerolin does not emit such statements). For aerolin's NAME_jac, which writes fx, fxd and fu, fx,fu is the A,B part
  the peers' A,B functions compute (A = df/dx, B = df/dU); the rest is `ops - ops_blocks`.
"""
import argparse
import json
import re
import sys

TOKEN = re.compile(r"""
    (?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fFlLuU]*)
  | (?P<name>[A-Za-z_]\w*)
  | (?P<op>\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||->|\+\+|--|[-+*/=<>!?:(),\[\]{}&|^%~.;])
  | (?P<space>\s+)
""", re.VERBOSE)
NOT_CALLS = {"sizeof", "if", "for", "while", "switch", "return"}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def function_body(text, function):
    """The text between the braces of FUNCTION's definition (comments already removed)."""
    m = re.search(r"^[A-Za-z_][\w \t\*]*\b%s\s*\([^;{]*\)\s*\{" % re.escape(function), text, re.M)
    if not m:
        raise ValueError("no definition of function '%s'" % function)
    depth, start = 1, m.end()
    for k in range(start, len(text)):
        if text[k] == "{":
            depth += 1
        elif text[k] == "}":
            depth -= 1
            if depth == 0:
                return text[start:k]
    raise ValueError("the body of '%s' does not end" % function)


def tokens(text):
    out, pos = [], 0
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            raise ValueError("cannot read C text at: %r" % text[pos:pos + 40])
        pos = m.end()
        if m.lastgroup != "space":
            out.append((m.lastgroup, m.group()))
    return out


def count(toks):
    """(ops, neg, calls) of a token list."""
    ops = neg = calls = 0
    for k, (kind, text) in enumerate(toks):
        prev = toks[k - 1] if k else None
        operand_before = prev is not None and (prev[0] in ("num", "name") or prev[1] in (")", "]"))
        if kind == "op" and text in "+-*/" and len(text) == 1:
            if operand_before:
                ops += 1
            elif text == "-":
                neg += 1
        elif kind == "op" and text in ("+=", "-=", "*=", "/="):
            ops += 1
        elif kind == "name" and text not in NOT_CALLS and k + 1 < len(toks) and toks[k + 1][1] == "(":
            ops += 1
            calls += 1
    return ops, neg, calls


def analyse(path, function, blocks=None):
    with open(path, encoding="utf-8") as f:
        body = function_body(strip_comments(f.read()), function)
    temps = {}      # name -> (ops, neg, calls, names read)
    stores = []     # (array, ops, neg, calls, names read)
    zero_stores, const_stores, other = {}, 0, [0, 0, 0]
    for stmt in body.split(";"):
        toks = tokens(stmt)
        if not toks:
            continue
        names = {t for kind, t in toks if kind == "name"}
        m = re.match(r"\s*const\s+double\s+(\w+)\s*=(.*)$", stmt, re.S)
        if m:
            temps[m.group(1)] = count(tokens(m.group(2))) + (names,)
            continue
        m = re.match(r"\s*(\w+)\s*\[\s*\d+\s*\]\s*=(.*)$", stmt, re.S)
        if m:
            rhs = tokens(m.group(2))
            if len(rhs) == 1 and rhs[0][0] == "num":
                if float(rhs[0][1].rstrip("fFlLuU")) == 0.0:
                    zero_stores[m.group(1)] = zero_stores.get(m.group(1), 0) + 1
                else:
                    const_stores += 1
                continue
            stores.append((m.group(1),) + count(rhs) + (names,))
            continue
        c = count(toks)
        other = [a + b for a, b in zip(other, c)]
    arrays = sorted({s[0] for s in stores} | set(zero_stores))
    if blocks is None:
        blocks = ["fx", "fu"] if "fx" in arrays else arrays

    def total(selected_stores, selected_temps):
        sums = [0, 0, 0]
        for s in selected_stores:
            sums = [a + b for a, b in zip(sums, s[1:4])]
        for t in selected_temps:
            sums = [a + b for a, b in zip(sums, temps[t][:3])]
        return sums

    every = total(stores, temps)
    every = [a + b for a, b in zip(every, other)]
    # the temporaries the selected blocks' stores need, transitively
    needed, todo = set(), [n for s in stores if s[0] in blocks for n in s[4] if n in temps]
    while todo:
        n = todo.pop()
        if n not in needed:
            needed.add(n)
            todo.extend(r for r in temps[n][3] if r in temps and r not in needed)
    sel = total([s for s in stores if s[0] in blocks], needed)
    sel = [a + b for a, b in zip(sel, other)]   # statements of another form: always counted
    return {"file": path, "function": function, "ops": every[0], "neg": every[1],
            "ops_with_neg": every[0] + every[1], "calls": every[2],
            "blocks": blocks, "ops_blocks": sel[0], "neg_blocks": sel[1],
            "ops_blocks_with_neg": sel[0] + sel[1], "calls_blocks": sel[2],
            "temporaries": len(temps), "temporaries_blocks": len(needed),
            "stores": {a: sum(1 for s in stores if s[0] == a) for a in arrays},
            "zero_stores": {a: zero_stores.get(a, 0) for a in arrays},
            "const_stores": const_stores}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("function")
    ap.add_argument("--blocks", help="comma-separated output arrays for ops_blocks (default fx,fu)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    try:
        r = analyse(args.file, args.function, args.blocks.split(",") if args.blocks else None)
    except (OSError, ValueError) as e:
        print("count_ops.py: error: %s" % e, file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(r, indent=1))
        return 0
    print("%s in %s: %d ops with unary minus (%d binary + - * / and calls, of them %d calls; "
          "%d unary minus); %d temporaries" % (
              r["function"], r["file"], r["ops_with_neg"], r["ops"], r["calls"], r["neg"],
              r["temporaries"]))
    print("  blocks %s: %d ops with unary minus (%d without; %d calls), %d temporaries" % (
        ",".join(r["blocks"]), r["ops_blocks_with_neg"], r["ops_blocks"], r["calls_blocks"],
        r["temporaries_blocks"]))
    print("  stores of an expression: %s" % ", ".join("%s %d" % kv for kv in r["stores"].items()))
    print("  stores of 0: %s; other constant stores: %d" % (
        ", ".join("%s %d" % kv for kv in r["zero_stores"].items()), r["const_stores"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
