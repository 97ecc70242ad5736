"""The functions of pnc/ past the size targets of STYLE.md and issue 18: more
than 60 lines, or more than 12 parameters (self and cls not counted).

    python bench/function_sizes.py [--lines 60] [--parameters 12] [--list]

Prints how many there are, per kind, and with --list each one as
path:line name (lines, parameters), longest first.  A function's lines run
from its `def` (decorators not counted) to its last line, nested functions
included; the argument parser's declaration is excepted by name
(`build_parser`), as the issue allows.
"""

from __future__ import annotations

import argparse
import ast
from pathlib import Path
from typing import NamedTuple

REPO = Path(__file__).resolve().parents[1]
EXCEPTED = {"build_parser"}  # the argument parser's declaration: one long table


class Function(NamedTuple):
    path: str
    line: int
    name: str
    lines: int
    parameters: int


def functions(root: Path) -> list[Function]:
    """Every function and method under `root`, with its length and parameter count."""
    found = []
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name not in EXCEPTED:
                args = node.args
                named = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
                count = len([a for a in named if a not in ("self", "cls")]) + bool(args.vararg) + bool(args.kwarg)
                found.append(Function(str(path.relative_to(REPO)), node.lineno, node.name,
                                      node.end_lineno - node.lineno + 1, count))
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=60)
    parser.add_argument("--parameters", type=int, default=12)
    parser.add_argument("--list", action="store_true", help="name each function past a target")
    args = parser.parse_args()
    every = functions(REPO / "pnc")
    long = sorted((f for f in every if f.lines > args.lines), key=lambda f: -f.lines)
    wide = sorted((f for f in every if f.parameters > args.parameters), key=lambda f: -f.parameters)
    print(f"{len(every)} functions in pnc/: {len(long)} over {args.lines} lines, "
          f"{len(wide)} over {args.parameters} parameters")
    if args.list:
        for title, rows in ((f"over {args.lines} lines", long), (f"over {args.parameters} parameters", wide)):
            print(f"\n{title}:")
            for f in rows:
                print(f"  {f.path}:{f.line} {f.name} ({f.lines} lines, {f.parameters} parameters)")


if __name__ == "__main__":
    main()
