#!/usr/bin/env python3
"""Size targets of issue 15, measured with SymPy on what `acumen-cli derive --json` prints.

For each model: SymPy's count_ops summed over every entry of the mass matrix M and the
forcing vector f (written out in full, as --json gives them), against the target.

Evaluation cost: operations per right-hand-side evaluation of the derived double pendulum
(every entry of M and f as the engine evaluates it: each entry on its own, its repeated
subexpressions once, plus the Gaussian elimination of the 2x2 system) against the paper's
hand-derived explicit form (the two right sides of class double_pendulum in the same file,
each with its repeated subexpressions once).

Run: python3 bench/derive_size.py [--cli build/app/cli/acumen-cli]
Needs python3-sympy (Debian package). Exit status 1 when a target is missed.
"""
import argparse
import json
import os
import re
import subprocess
import sys

import sympy
from sympy.parsing.sympy_parser import parse_expr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = [
    ("double pendulum", "examples/lagrange_double_pendulum.acm", "LagrangeDoublePendulum", 56),
    ("RiceWrist-S", "examples/lagrange_ricewrist.acm", "RiceWrist", 63),
    ("3D rod", "examples/lagrange_rod.acm", "Rod", 40),
]
FUNCTIONS = {
    "sin": sympy.sin, "cos": sympy.cos, "tan": sympy.tan, "asin": sympy.asin,
    "acos": sympy.acos, "atan": sympy.atan, "atan2": sympy.atan2, "sinh": sympy.sinh,
    "cosh": sympy.cosh, "tanh": sympy.tanh, "exp": sympy.exp, "log": sympy.log,
    "sqrt": sympy.sqrt, "cbrt": sympy.cbrt, "abs": sympy.Abs, "signum": sympy.sign,
}
# Gaussian elimination with partial pivoting of an n x n system: per pivot column one
# division per row below it and n-k+1 multiply-subtract pairs; back substitution.
def elimination_ops(n):
    ops = 0
    for k in range(n):
        rows = n - k - 1
        ops += rows * (1 + 2 * (n - k))  # factor, and the row update including b
    for k in range(n):
        ops += 2 * (n - k - 1) + 1  # back substitution
    return ops


def to_sympy(text):
    """An Acumen expression as SymPy: x'' -> x_dd, ^ -> **, every other name a Symbol."""
    text = re.sub(r"([A-Za-z_][A-Za-z0-9_]*)('+)", lambda m: m.group(1) + "_" + "d" * len(m.group(2)), text)
    text = text.replace("^", "**")
    names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", text)) - set(FUNCTIONS)
    local = {n: sympy.Symbol(n) for n in names}
    local.update(FUNCTIONS)
    return parse_expr(text, local_dict=local, evaluate=True)


def ops_with_cse(expr):
    repl, reduced = sympy.cse(expr)
    return sum(sympy.count_ops(r) for _, r in repl) + sum(sympy.count_ops(e) for e in reduced)


def derive(cli, path):
    out = subprocess.run([cli, "derive", "--json", os.path.join(ROOT, path)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["systems"]


def explicit_rhs(path, cls, targets):
    """Right sides of `target = ...;` in class `cls` of an Acumen file (the paper's form)."""
    src = open(os.path.join(ROOT, path)).read()
    body = src[src.index("class " + cls):]
    body = re.sub(r"//[^\n]*", "", body)
    out = []
    for t in targets:
        m = re.search(re.escape(t) + r"\s*=(?!=)(.*?);", body, re.S)
        out.append(to_sympy(" ".join(m.group(1).split())))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "app", "cli", "acumen-cli"))
    args = ap.parse_args()
    ok = True
    print(f"{'model':18} {'M ops':>6} {'f ops':>6} {'total':>6} {'target':>7}")
    for name, path, cls, target in MODELS:
        system = next(s for s in derive(args.cli, path) if s["class"] == cls)
        M = [to_sympy(e) for row in system["M"] for e in row]
        f = [to_sympy(e) for e in system["f"]]
        m_ops = sum(sympy.count_ops(e) for e in M)
        f_ops = sum(sympy.count_ops(e) for e in f)
        total = m_ops + f_ops
        ok = ok and total <= target
        print(f"{name:18} {m_ops:6} {f_ops:6} {total:6} {'<= ' + str(target):>7}"
              f"  {'ok' if total <= target else 'MISSED'}")

    path = "examples/lagrange_double_pendulum.acm"
    system = next(s for s in derive(args.cli, path) if s["class"] == "LagrangeDoublePendulum")
    n = len(system["unknowns"])
    entries = [to_sympy(e) for row in system["M"] for e in row] + [to_sympy(e) for e in system["f"]]
    derived = sum(ops_with_cse(e) for e in entries) + elimination_ops(n)
    explicit = sum(ops_with_cse(e) for e in explicit_rhs(path, "double_pendulum", ["t_1''", "t_2''"]))
    ratio = derived / explicit
    ok = ok and ratio <= 1.5
    print(f"double pendulum RHS: derived {derived} operations per evaluation "
          f"({derived - elimination_ops(n)} in M and f, {elimination_ops(n)} in the elimination), "
          f"hand-derived explicit form {explicit}: ratio {ratio:.2f} (target <= 1.5)"
          f"  {'ok' if ratio <= 1.5 else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
