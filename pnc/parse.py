"""Reading models: .pn files and directories, GPenSIM .m files, PNML.

`load(path)` is the front door of pnc: it reads the input (following
`import`s), parses it with the Lark grammar in grammar/pnc.lark, and hands
the parsed files to `pnc.validate`, which composes, resolves and checks them
into a `pnc.model.Model`.  Syntax errors become `PncError`s with a readable
"expected ..." list and, for the typical mistakes in `MISTAKES`, a message
written for people.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

from lark import Lark, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.exceptions import VisitError

from pnc.errors import Diagnostic, PncError, Span, error, register_source
from pnc.model import Model, SourceFile
from pnc.resources import data_dir
from pnc.syntax import ImportDecl, ParsedFile, TreeBuilder


@dataclass(frozen=True)
class LoadResult:
    model: Model
    warnings: list[Diagnostic] = field(default_factory=list)


@lru_cache(maxsize=1)
def grammar() -> Lark:
    text = (data_dir("grammar") / "pnc.lark").read_text(encoding="utf-8")
    return Lark(text, parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=True)


# --------------------------------------------------------------------------
# Entry points


def load(path: str | os.PathLike) -> LoadResult:
    """Read a model from a .pn file, a directory, GPenSIM .m files or PNML."""
    path = Path(path)
    if not path.exists():
        raise error(f"no such file or directory: '{path}'", hint="give a .pn file, a directory of .pn "
                    "files, a GPenSIM .m file or folder, or a .pnml file")
    if path.is_dir():
        return _load_directory(path)
    suffix = path.suffix.lower()
    if suffix == ".m":
        from pnc.gpensim import load_gpensim

        return load_gpensim(path)
    if suffix == ".pnml" or (suffix == ".xml" and _looks_like_pnml(path)):
        return _load_pnml(path)
    return _load_pn_files([path], default_name=path.stem, root=path.parent)


def load_text(text: str, filename: str = "<string>") -> LoadResult:
    """Parse and validate one model given as text (imports are not followed
    unless `filename` is a real path)."""
    from pnc.validate import build_model

    parsed = [parse_text(text, filename)]
    sources = [SourceFile(filename, _sha256(text))]
    model, warnings = build_model(parsed, default_name=Path(filename).stem.strip("<>") or "model",
                                  sources=sources)
    return LoadResult(model, warnings)


def parse_text(text: str, filename: str) -> ParsedFile:
    """One file's text -> its syntax objects (raises PncError on a syntax error)."""
    register_source(filename, text)
    try:
        tree = grammar().parse(text)
    except UnexpectedInput as problem:
        raise PncError(syntax_diagnostic(problem, text, filename)) from None
    try:
        return ParsedFile(filename, TreeBuilder(filename).transform(tree))
    except VisitError as problem:  # a PncError raised by a builder rule
        if isinstance(problem.orig_exc, PncError):
            raise problem.orig_exc from None
        raise


# --------------------------------------------------------------------------
# Files, directories, imports


def _load_directory(directory: Path) -> LoadResult:
    pn_files = sorted(directory.glob("*.pn"))
    if pn_files:
        return _load_pn_files(pn_files, default_name=directory.resolve().name, root=directory)
    if any(directory.glob("*.m")):
        from pnc.gpensim import load_gpensim

        return load_gpensim(directory)
    pnml = sorted(directory.glob("*.pnml"))
    if len(pnml) == 1:
        return _load_pnml(pnml[0])
    raise error(f"'{directory}' holds no .pn files (nor GPenSIM .m files)",
                Span(str(directory), 0, 0), "a model directory holds *.pn files; subdirectories are not read")


def source_name(path: Path, root: Path) -> str:
    """How a source file is named in `Model.sources` (and so in generated
    code): POSIX-style, relative to the folder the model was loaded from, so
    the output does not depend on the working directory or the absolute path."""
    return Path(os.path.relpath(path.resolve(), root.resolve())).as_posix()


def _load_pn_files(paths: list[Path], default_name: str, root: Path) -> LoadResult:
    from pnc.validate import build_model

    parsed: list[ParsedFile] = []
    files: list[tuple[Path, str]] = []
    seen: set[Path] = set()
    for path in paths:
        _read_with_imports(path, parsed, files, seen)
    sources = [SourceFile(source_name(path, root), _sha256(text)) for path, text in files]
    model, warnings = build_model(parsed, default_name=default_name, sources=sources)
    return LoadResult(model, warnings)


def _read_with_imports(path: Path, parsed: list[ParsedFile], files: list[tuple[Path, str]],
                       seen: set[Path], imported_at: Span | None = None) -> None:
    """Read `path` and, after it, each file it imports (pre-order, once each:
    import cycles are fine)."""
    identity = path.resolve()
    if identity in seen:
        return
    seen.add(identity)
    text = _read_text(path, imported_at)
    file = parse_text(text, str(path))
    parsed.append(file)
    files.append((path, text))
    for item in file.items:
        if isinstance(item, ImportDecl):
            target = Path(os.path.normpath(path.parent / item.path))
            _read_with_imports(target, parsed, files, seen, item.span)


def _read_text(path: Path, imported_at: Span | None) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"cannot find the imported file '{path}'" if imported_at else f"no such file '{path}'",
                    imported_at or Span(str(path), 0, 0),
                    "import paths are relative to the importing file") from None
    except UnicodeDecodeError as problem:
        raise error(f"'{path}' is not UTF-8 text ({problem.reason} at byte {problem.start})",
                    imported_at or Span(str(path), 0, 0)) from None
    except OSError as problem:
        raise error(f"cannot read '{path}': {problem.strerror}", imported_at or Span(str(path), 0, 0)) from None


def _load_pnml(path: Path) -> LoadResult:
    try:
        from pnc.pnml import read_pnml
    except ImportError:
        raise error("PNML input is not available in this build (pnc.pnml.read_pnml is missing)",
                    Span(str(path), 0, 0)) from None
    model = read_pnml(path)
    if not model.places and not model.transitions:
        raise error("the PNML net has no places and no transitions: expected at least one <place>",
                    Span(str(path), 1, 1), "is this the right file? pnc reads the first <net> of a PNML document")
    source = SourceFile(path.name, hashlib.sha256(path.read_bytes()).hexdigest())
    return LoadResult(replace(model, sources=(source,)), [])


def _looks_like_pnml(path: Path) -> bool:
    try:
        with path.open("rb") as handle:
            return b"<pnml" in handle.read(4096)
    except OSError:
        return False


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# --------------------------------------------------------------------------
# Syntax errors

#: terminals that are not a fixed string, in words
TERMINAL_WORDS = {
    "NAME": "a name",
    "QUOTED_NAME": "a quoted name",
    "STRING": 'a string "..."',
    "INT": "an integer",
    "DECIMAL": "a decimal number",
    "COMPARE": "a comparison",
    "ADD_OP": "'+' or '-'",
    "MUL_OP": "'*', '/' or 'mod'",
    "$END": "end of file",
}

#: typical mistakes: message -> example inputs that fail in the same parser
#: state.  tests/test_parse.py loops over this table.
MISTAKES: dict[str, list[str]] = {
    "missing ';' at the end of the list": [
        "module m { places a transitions t; }",
        "module m { transitions t places a; }",
        "module m { places a, b }",
        "module m { places a arcs { } }",
        "module m { places a inhibitors { } }",
        "module m { places a ports a; }",
        "module m { places a var x: int = 0; }",
        "module m { places a logic t { } }",
        "module m { transitions t arcs { } }",
        "module m { transitions t }",
        "module m { ports in a }",
        "model x { modules m }",
    ],
    "missing ';' at the end of the statement": [
        "dynamics { stop_at = 1 }",
        "dynamics { m0 = { p: 1 } ft = { t: 1 }; }",
        "var x: int = 0 }",
        "var x: int = 0 var y: int = 0;",
        "var x: int = 0 module m { }",
        "logic t { guard true }",
        "logic t { guard true on start { } }",
        "logic t { on start { x = 1 } }",
        "logic t { on start { x = 1 y = 2; } }",
    ],
    "names with '+', '-' or other signs must be quoted: 'pHNa+'": [
        "module m { places p+; }",
        "module m { places p, p+; }",
        "module m { transitions t-ON; }",
        "module m { places p-; }",
    ],
    "arcs are written in a block: arcs { p -> t; }": [
        "module m { arcs p -> t; }",
    ],
    "an arc needs '->' (or '-o' for an inhibitor) between a place and a transition": [
        "module m { arcs { p t; } }",
        "module m { arcs { p => t; } }",
    ],
    "an inhibitor arc is written 'p -o t'": [
        "module m { inhibitors { p -> t; } }",
    ],
    "a weight is written after '*', like p -> t * 2": [
        "module m { arcs { p -> t 2; } }",
        "module m { inhibitors { p -o t 2; } }",
    ],
    "map entries are written name: value (GPenSIM's 'p', 1 pairs become p: 1)": [
        "dynamics { m0 = { 'pStart', 1 }; }",
        "dynamics { m0 = { pStart = 1 }; }",
        "dynamics { ft = { tA: 1, 'tB', 2 }; }",
    ],
    "a block ends with '}'; no ';' after it": [
        "module m { arcs { p -> t; }; }",
        "module m { places p; };",
        "logic t { on start { x = 1; }; }",
    ],
    "a range is written LO .. HI": [
        "var x: fixed = 0 in 0 to 5;",
        "var x: fixed = 0 in 0, 5;",
    ],
    "m0, ft and ip take a map in braces, like m0 = { pStart: 1 };": [
        "dynamics { m0 = pStart: 1; }",
        "dynamics { ft = tA: 1; }",
    ],
    "'==' compares; '=' only assigns a variable in 'on start' or 'on complete'": [
        "logic t { guard x = 1; }",
        "logic t { select c from p where c.a = 1; }",
    ],
    "a statement assigns with '=' (x = 1;); '==' only compares": [
        "logic t { on start { x == 1; } }",
        "logic t { on complete { if a { x == 1; } } }",
    ],
    "a declaration is expected here (module, model, dynamics, logic, enum, token, const, var, import or precision)": [
        "places a;",
        "transitions t;",
        "arcs { }",
        "modul m { }",
    ],
    "the file ends inside a block: a '}' is missing": [
        "module m { places a;",
        "module m { places a; transitions t;",
        "module m {",
        "dynamics { stop_at = 1;",
        "logic t { on start { x = 1; }",
    ],
}


def syntax_diagnostic(problem: UnexpectedInput, text: str, filename: str) -> Diagnostic:
    span = _problem_span(problem, text, filename)
    if isinstance(problem, UnexpectedCharacters):
        char = text[problem.pos_in_stream] if problem.pos_in_stream < len(text) else ""
        if char == '"':
            return Diagnostic("error", "unterminated string", span, 'a string ends with " on the same line')
        return Diagnostic("error", f"unexpected character {char!r}", span,
                          f"expected {expected_words(problem.allowed)}" if problem.allowed else None)
    expected = expected_words(getattr(problem, "accepts", None) or problem.expected)
    label = _typical_mistake(problem)
    found = _describe(problem.token) if isinstance(problem, UnexpectedToken) else "input"
    if label:
        if label.startswith("missing ';'"):
            span = _after_previous_token(problem, span)
        return Diagnostic("error", f"{label} (found {found})", span, f"expected {expected}")
    return Diagnostic("error", f"unexpected {found}; expected {expected}", span)


def _after_previous_token(problem: UnexpectedInput, fallback: Span) -> Span:
    """Where a missing terminator belongs: right after what was parsed last
    (the next token may be lines further down)."""
    stack = getattr(problem.state, "value_stack", None) or []
    last = stack[-1] if stack else None
    meta = getattr(last, "meta", None)
    end_line = getattr(last, "end_line", None) or (getattr(meta, "end_line", None) if meta else None)
    end_column = getattr(last, "end_column", None) or (getattr(meta, "end_column", None) if meta else None)
    if not end_line or not end_column:
        return fallback
    return Span(fallback.file, end_line, end_column)


def _typical_mistake(problem: UnexpectedInput) -> str | None:
    """The MISTAKES label whose example fails in the same parser state, with
    the same expected set, on the same kind of token.

    Like Lark's `match_examples`, but it compares only the state on top of
    the stack: Lark's also compares the stack depth, which differs between
    the first and a later element of any list."""
    if not isinstance(problem, UnexpectedToken) or problem.state is None:
        return None
    for label, position, accepts, token_type in _example_failures():
        if (position, accepts, token_type) == (problem.state.position, frozenset(problem.accepts),
                                               problem.token.type):
            return label
    return None


@lru_cache(maxsize=1)
def _example_failures() -> tuple[tuple[str, int, frozenset, str], ...]:
    failures = []
    for label, examples in MISTAKES.items():
        for example in examples:
            try:
                grammar().parse(example)
            except UnexpectedToken as failure:
                failures.append((label, failure.state.position, frozenset(failure.accepts), failure.token.type))
            else:
                raise AssertionError(f"the MISTAKES example {example!r} parses")
    return tuple(failures)


def _problem_span(problem: UnexpectedInput, text: str, filename: str) -> Span:
    token = getattr(problem, "token", None)
    if token is not None and token.type == "$END" or getattr(problem, "line", -1) in (-1, None):
        lines = text.splitlines() or [""]
        return Span(filename, len(lines), len(lines[-1]) + 1)
    if token is not None and token.end_column and token.end_line == token.line:
        return Span(filename, token.line, token.column, token.line, token.end_column)
    return Span(filename, problem.line, problem.column)


def _describe(token) -> str:
    if token.type == "$END":
        return "end of file"
    if token.type in ("NAME", "QUOTED_NAME"):
        return f"name {str(token)!r}" if token.type == "NAME" else f"name {token}"
    if token.type in ("INT", "DECIMAL"):
        return f"number {token}"
    if token.type == "STRING":
        return f"string {token}"
    return f"'{token}'"


def expected_words(terminals) -> str:
    words = sorted({_terminal_word(t) for t in terminals}, key=lambda w: (w.startswith("'"), w))
    if len(words) > 12:
        words = words[:12] + ["..."]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


@lru_cache(maxsize=None)
def _terminal_word(name: str) -> str:
    if name in TERMINAL_WORDS:
        return TERMINAL_WORDS[name]
    for terminal in grammar().terminals:
        if terminal.name == name and terminal.pattern.type == "str":
            return f"'{terminal.pattern.value}'"
    return name.lower()
