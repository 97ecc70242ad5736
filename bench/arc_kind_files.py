"""The files that name one kind of arc: what adding (or removing) that kind touches.

    python bench/arc_kind_files.py            # the reset arc
    python bench/arc_kind_files.py inhibitor  # any kind of pnc.model.arcs.ArcKind, by its name
    python bench/arc_kind_files.py reset --lines

A line names the kind when its code holds the kind's name as a word of its
own or with a suffix (`RESET`, `reset`, `resets`, `reset_ptr`, `reset_hop`)
or, in a string, the kind's DSL arrow (`"->>"`), or when a comment at the end
of a line of code does (the runtimes write a reset arc as a weight of 0, and
that comment is what says so).  A comment or a docstring on lines of its own
does not count: it explains, and the code works without changing it.  So the
count is of the files whose code would change with the kind, not of the
files that mention it.

Searched: pnc/ (Python by its tokens, C with its comments told apart), and,
counted apart, grammar/ and editors/ (the grammar's arrow and the
highlighters'), which hold no code of pnc/.  The issue's target is a count
of pnc/ (docs/where-to-change-what.md).
"""

from __future__ import annotations

import argparse
import io
import re
import sys
import tokenize
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pnc.model.arcs import ARC_RULES, ArcKind  # noqa: E402

_SKIP = {tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENCODING, tokenize.ENDMARKER}


def _pattern(kind: ArcKind) -> re.Pattern:
    return re.compile(rf"\b{kind.value}(s|_\w+)?\b", re.IGNORECASE)


def _python_lines(text: str, names: re.Pattern, arrow: str | None) -> list[int]:
    """The lines of a Python source whose code (or a comment after code) names the kind."""
    found: set[int] = set()
    tokens = [t for t in tokenize.generate_tokens(io.StringIO(text).readline) if t.type not in _SKIP]
    code_lines = {line for t in tokens if t.type != tokenize.COMMENT for line in range(t.start[0], t.end[0] + 1)}
    for i, token in enumerate(tokens):
        line = token.start[0]
        if token.type == tokenize.COMMENT:
            if line in code_lines and names.search(token.string):
                found.add(line)
        elif token.type == tokenize.STRING and _alone(tokens, i):
            continue  # a docstring (or a string statement): it explains
        elif names.search(token.string) or (arrow and token.type == tokenize.STRING and arrow in token.string):
            found.add(line)
    return sorted(found)


def _alone(tokens, i: int) -> bool:
    """Is tokens[i] a string that is a statement of its own (a docstring)?"""
    line = tokens[i].start[0]
    before = [t for t in tokens[max(0, i - 3):i] if t.end[0] == line]
    after = [t for t in tokens[i + 1:i + 3] if t.start[0] == tokens[i].end[0] and t.type != tokenize.COMMENT]
    return not before and not after


def _c_lines(text: str, names: re.Pattern, arrow: str | None) -> list[int]:
    """The lines of a C source whose code, or a comment on a line with code, names the kind."""
    found, in_comment = [], False
    for number, line in enumerate(text.splitlines(), 1):
        code, comment, rest = [], [], line
        while rest:
            if in_comment:
                end = rest.find("*/")
                comment.append(rest if end < 0 else rest[:end])
                rest, in_comment = ("", True) if end < 0 else (rest[end + 2:], False)
            else:
                start, slashes = rest.find("/*"), rest.find("//")
                if slashes >= 0 and (start < 0 or slashes < start):
                    code.append(rest[:slashes]), comment.append(rest[slashes:])
                    rest = ""
                elif start >= 0:
                    code.append(rest[:start])
                    rest, in_comment = rest[start + 2:], True
                else:
                    code.append(rest)
                    rest = ""
        code_text = "".join(code)
        has_code = bool(code_text.strip())
        if names.search(code_text) or (has_code and names.search(" ".join(comment))):
            found.append(number)
    return found


def _plain_lines(text: str, names: re.Pattern, arrow: str | None) -> list[int]:
    return [n for n, line in enumerate(text.splitlines(), 1)
            if names.search(line) or (arrow and arrow in line)]


def files_naming(kind: ArcKind, folder: str) -> dict[str, list[int]]:
    """path -> the lines that name `kind`, for every file under `folder` that has some."""
    names = _pattern(kind)
    arrow = ARC_RULES[kind].arrow if kind in ARC_RULES else None
    found = {}
    for path in sorted((REPO / folder).rglob("*")):
        if not path.is_file() or "__pycache__" in path.parts:
            continue
        reader = {".py": _python_lines, ".c": _c_lines, ".h": _c_lines}.get(path.suffix)
        if folder != "pnc":
            reader = _plain_lines if path.suffix in (".lark", ".json", ".py") else None
        if reader is None:
            continue
        lines = reader(path.read_text(), names, arrow)
        if lines:
            found[str(path.relative_to(REPO))] = lines
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kind", nargs="?", default="reset", choices=[k.value for k in ArcKind])
    parser.add_argument("--lines", action="store_true", help="print the lines too")
    args = parser.parse_args()
    kind = ArcKind(args.kind)
    for folder in ("pnc", "grammar", "editors"):
        found = files_naming(kind, folder)
        print(f"{folder}/: {len(found)} file{'s' * (len(found) != 1)} name the {kind.value} arc")
        for path, lines in found.items():
            print(f"  {path}: {len(lines)} line{'s' * (len(lines) != 1)}")
            if args.lines:
                text = (REPO / path).read_text().splitlines()
                for n in lines:
                    print(f"    {n}: {text[n - 1].strip()[:110]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
