"""Reading GPenSIM models: DEF files, the main simulation file, model folders.

pnc reads the *declarative* part of GPenSIM (docs/gpensim.md):
- a DEF file `function [png] = X_pdf()` with `png.PN_name`/`png.FN_name`,
  `png.set_of_Ps`, `set_of_Ts`, `set_of_As` (from, to, weight triples),
  `set_of_Is` (inhibitor triples) and `set_of_Ports`/`set_of_IOPorts`;
- a main simulation file (MSF) with `pnstruct({...})`, `dyn.m0`, `dyn.ft`
  (with `'allothers'`), `dyn.ip` and `global_info.STOP_AT`.
Processor files (COMMON_PRE.m, tX_pre.m, ...) are MATLAB code pnc cannot run:
each gets a warning naming the DSL construct that replaces it.

The files become the same syntax objects as .pn files (pnc.frontend.syntax) and go
through the same validation, so errors point at the .m lines.  What GPenSIM
users write but MATLAB would reject (a line break inside `{...}` without
`...`) is accepted with a warning.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from pnc.frontend.sources import file_sha256, source_name
from pnc.errors import Diagnostic, Span, did_you_mean, error, register_source
from pnc.model import INT, Arc, Expr, Literal, Place, Port, SourceFile, Transition, Unary
from pnc.frontend.syntax import (
    DecimalLiteral, DynamicsDecl, DynamicsItem, MapEntry, ModelDecl, ModuleDecl, ParsedFile,
)

_TOKEN = re.compile(r"""
    (?P<continuation>\.\.\.[^\n]*)
  | (?P<comment>%[^\n]*)
  | (?P<newline>\n)
  | (?P<space>[ \t\r]+)
  | (?P<string>'(?:[^'\n]|'')*'|"(?:[^"\n]|"")*")
  | (?P<number>\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)
  | (?P<symbol>[{}()\[\]=,;\-+*/])
  | (?P<other>.)
""", re.VERBOSE)

PROCESSOR = re.compile(r"^(COMMON_PRE|COMMON_POST|MOD_COMMON_PRE|MOD_COMMON_POST|.+_pre|.+_post)$", re.IGNORECASE)
ALL_OTHERS = "allothers"


@dataclass(frozen=True)
class Tok:
    kind: str
    text: str
    span: Span


@dataclass(frozen=True)
class Value:
    """A MATLAB right-hand side pnc understands: a string, a number, a name
    (a MATLAB variable pnc cannot evaluate), a cell list, or a call."""

    kind: str  # "string" | "number" | "name" | "cell" | "call"
    text: str
    span: Span
    items: tuple["Value", ...] = ()


class MatlabFile:
    """The assignments of one .m file: target -> (Value, span)."""

    def __init__(self, path: Path, text: str):
        self.path, self.file = path, str(path)
        self.warnings: list[Diagnostic] = []
        self.function: Tok | None = None
        self.assignments: dict[str, tuple[Value, Span]] = {}
        self.tokens = self._lex(text)
        self.position = 0
        self._parse()

    # ---- lexing
    def _lex(self, text: str) -> list[Tok]:
        tokens, line, line_start = [], 1, 0
        for match in _TOKEN.finditer(text):
            kind, value = match.lastgroup, match.group()
            column = match.start() - line_start + 1
            span = Span(self.file, line, column, line, column + len(value))
            if kind == "newline":
                tokens.append(Tok("newline", value, span))
                line, line_start = line + 1, match.end()
            elif kind == "continuation":
                tokens.append(Tok("continuation", value, span))
            elif kind not in ("space", "comment"):
                tokens.append(Tok(kind, value, span))
        tokens.append(Tok("end", "", Span(self.file, line, 1)))
        return tokens

    # ---- statements
    def peek(self) -> Tok:
        return self.tokens[self.position]

    def advance(self) -> Tok:
        token = self.tokens[self.position]
        self.position += 1
        return token

    def _parse(self) -> None:
        while self.peek().kind != "end":
            self._statement()

    def _skip_line(self) -> None:
        while self.peek().kind not in ("newline", "end"):
            self.advance()

    def _statement(self) -> None:
        token = self.peek()
        if token.kind in ("newline", "continuation") or token.text in (";", ","):
            self.advance()
            return
        if token.kind == "name" and token.text == "function":
            self._function_header()
            return
        if token.kind == "name" and self._next_is("="):
            target = self.advance()
            self.advance()  # '='
            self._skip_continuations()
            value = self._value()
            self.assignments[target.text] = (value, target.span)
        self._skip_line()

    def _next_is(self, symbol: str) -> bool:
        return self.tokens[self.position + 1].text == symbol

    def _function_header(self) -> None:
        self.advance()
        names = []
        while self.peek().kind not in ("newline", "end"):
            names.append(self.advance())
        # function [png] = NAME(...)  or  function png = NAME(...)
        if "=" in [t.text for t in names]:
            after = [t for t in names[[t.text for t in names].index("=") + 1:] if t.kind == "name"]
            self.function = after[0] if after else None

    def _skip_continuations(self) -> None:
        while self.peek().kind == "continuation":
            self.advance()
            if self.peek().kind == "newline":
                self.advance()

    def _value(self) -> Value:
        token = self.peek()
        if token.text == "{":
            return self._cell()
        if token.text == "-" and self.tokens[self.position + 1].kind == "number":
            self.advance()
            number = self.advance()
            return Value("number", "-" + number.text, token.span)
        if token.kind in ("string", "number"):
            self.advance()
            quote = token.text[0]
            text = token.text[1:-1].replace(quote * 2, quote) if token.kind == "string" else token.text
            return Value(token.kind, text, token.span)
        if token.kind == "name":
            self.advance()
            if self.peek().text == "(":
                self.advance()
                self._skip_continuations()
                args = [self._value()] if self.peek().text != ")" else []
                return Value("call", token.text, token.span, tuple(args))
            return Value("name", token.text, token.span)
        if token.kind not in ("newline", "end") and token.text not in ("}", ",", ";"):
            self.advance()  # always make progress, whatever the token
        return Value("unknown", token.text, token.span)

    def _cell(self) -> Value:
        opening = self.advance()
        items: list[Value] = []
        warned = False
        while True:
            token = self.peek()
            if token.kind == "end":
                raise error("this '{' is never closed", opening.span, "a cell list ends with '}'")
            if token.text == "}":
                self.advance()
                return Value("cell", "", opening.span, tuple(items))
            if token.kind == "continuation":
                self._skip_continuations()
            elif token.kind == "newline" or token.text == ";":
                self.advance()
                if items and self._more_items_follow() and not warned:
                    warned = True
                    self._warn_row_break(token)
            elif token.text == ",":
                self.advance()
            else:
                items.append(self._value())

    def _more_items_follow(self) -> bool:
        index = self.position
        while self.tokens[index].kind in ("newline", "continuation"):
            index += 1
        return self.tokens[index].text != "}"

    def _warn_row_break(self, token: Tok) -> None:
        if token.kind == "newline":
            self.warnings.append(Diagnostic(
                "warning", "not valid MATLAB: missing '...' continuation (a line break inside {...} starts a "
                "new row); pnc reads the cell as one list, as GPenSIM users mean it", token.span,
                "end the line with '...'"))
        else:
            self.warnings.append(Diagnostic("warning", "';' inside {...} starts a new row in MATLAB; pnc reads "
                                            "the cell as one list", token.span))

    # ---- helpers for readers
    def get(self, *names: str) -> tuple[Value, Span] | None:
        for name in names:
            if name in self.assignments:
                return self.assignments[name]
        return None

    def is_def(self) -> bool:
        return any(name.startswith("png.set_of_") for name in self.assignments)

    def is_main(self) -> bool:
        return any(name.startswith("dyn.") or name == "global_info.STOP_AT" for name in self.assignments) or \
            any(v.kind == "call" and v.text == "pnstruct" for v, _ in self.assignments.values())


# --------------------------------------------------------------------------
# Entry point


def read_gpensim(path: Path):
    """-> (parsed files, warnings, sources, model name)."""
    folder = path if path.is_dir() else path.parent
    warnings: list[Diagnostic] = []
    opened: dict[Path, MatlabFile] = {}

    def open_file(file: Path) -> MatlabFile:
        if file not in opened:
            text = _read(file)
            register_source(str(file), text)
            opened[file] = MatlabFile(file, text)
        return opened[file]

    candidates = sorted(folder.glob("*.m")) if path.is_dir() else [path]
    main = next((open_file(f) for f in candidates if not _is_processor(f) and open_file(f).is_main()), None)
    if path.is_dir() or (main is not None):
        warnings += _processor_warnings(folder)
    if main is not None:
        defs = _defs_of_main(main, folder, open_file)
        name = main.path.stem if not path.is_dir() else folder.resolve().name
    else:
        defs = [open_file(f) for f in candidates if not _is_processor(f) and open_file(f).is_def()]
        if not defs:
            raise error(f"no GPenSIM DEF file (png.set_of_Ps ...) in '{path}'", Span(str(path), 0, 0))
        name = _module_name(defs[0]) if len(defs) == 1 and not path.is_dir() else folder.resolve().name
    modules = [def_module(d) for d in defs]
    items: list[object] = list(modules)
    if main is not None:
        items.append(ModelDecl(name, "", tuple((m.name, m.span) for m in modules), Span(main.file, 1, 1)))
        transitions = {t.name for m in modules for t in m.transitions}
        dynamics, dyn_warnings = main_dynamics(main, transitions)
        warnings += dyn_warnings
        if dynamics:
            items.append(dynamics)
    for file in opened.values():
        warnings += file.warnings
    files = [ParsedFile(str(main.path if main else defs[0].path), tuple(items))]
    sources = [SourceFile(source_name(f.path, folder), file_sha256(f.path)) for f in opened.values()]
    return files, warnings, sources, name


def _read(file: Path) -> str:
    try:
        return file.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return file.read_text(encoding="latin-1")
    except OSError as problem:
        raise error(f"cannot read '{file}': {problem.strerror}", Span(str(file), 0, 0)) from None


def _is_processor(file: Path) -> bool:
    return bool(PROCESSOR.match(file.stem))


def _processor_warnings(folder: Path) -> list[Diagnostic]:
    warnings = []
    for file in sorted(folder.glob("*.m")):
        if not _is_processor(file):
            continue
        stem = file.stem
        if stem.upper().endswith("COMMON_PRE"):
            equivalent = "per transition: logic tX { guard <condition>; on start { ... } }"
        elif stem.upper().endswith("COMMON_POST"):
            equivalent = "per transition: logic tX { on complete { ... } }"
        elif stem.lower().endswith("_pre"):
            equivalent = f"logic {stem[:-4]} {{ guard <condition>; on start {{ ... }} }}"
        else:
            equivalent = f"logic {stem[:-5]} {{ on complete {{ ... }} }}"
        warnings.append(Diagnostic(
            "warning", f"processor file '{file.name}' is MATLAB code that pnc cannot run; it is ignored",
            Span(str(file), 0, 0), f"write its logic in pnc's DSL: {equivalent}"))
    return warnings


# --------------------------------------------------------------------------
# DEF files


def _module_name(file: MatlabFile) -> str:
    name = file.function.text if file.function else file.path.stem
    return re.sub(r"_(pdf|def)$", "", name, flags=re.IGNORECASE)


def _strings(file: MatlabFile, *names: str) -> list[Value]:
    found = file.get(*names)
    if found is None:
        return []
    value, span = found
    if value.kind == "string":
        return [value]
    if value.kind != "cell":
        raise error(f"{names[0]} must be a cell list {{'...', ...}}", value.span)
    for item in value.items:
        if item.kind != "string":
            raise error(f"expected a quoted name in {names[0]}, found {item.text!r}", item.span)
    return list(value.items)


def _triples(file: MatlabFile, name: str, inhibitor: bool):
    found = file.get(name)
    if found is None:
        return []
    value, _ = found
    if value.kind != "cell":
        raise error(f"{name} must be a cell list of 'from', 'to', weight triples", value.span)
    items = value.items
    if len(items) % 3:
        raise error(f"{name} holds {len(items)} items, not a multiple of 3 ('from', 'to', weight)",
                    items[-1].span if items else value.span)
    arcs = []
    for i in range(0, len(items), 3):
        source, target, weight = items[i:i + 3]
        for end in (source, target):
            if end.kind != "string":
                raise error(f"expected a quoted place or transition name in {name}, found {end.text!r}", end.span)
        span = Span(file.file, source.span.line, source.span.column, target.span.end_line, target.span.end_column)
        arcs.append((Arc(source.text, target.text, 1, inhibitor, span), number_expr(weight), source.span,
                     target.span))
    return arcs


def number_expr(value: Value) -> Expr:
    if value.kind != "number":
        raise error(f"expected a number, found {value.text!r}", value.span)
    text, negative = value.text.lstrip("-"), value.text.startswith("-")
    if "e" in text.lower():
        raise error(f"exponent notation {value.text} is not supported; write the number out", value.span)
    expr: Expr = (DecimalLiteral(text, span=value.span) if "." in text
                  else Literal(int(text), span=value.span, type=INT))
    return Unary("-", expr, span=value.span) if negative else expr


def def_module(file: MatlabFile) -> ModuleDecl:
    title = file.get("png.PN_name", "png.FN_name")
    places = tuple(Place(v.text, v.span) for v in _strings(file, "png.set_of_Ps"))
    transitions = tuple(Transition(v.text, v.span) for v in _strings(file, "png.set_of_Ts"))
    arcs = tuple(_triples(file, "png.set_of_As", False) + _triples(file, "png.set_of_Is", True))
    ports = tuple(Port(v.text, "inout", v.span) for v in _strings(file, "png.set_of_Ports", "png.set_of_IOPorts"))
    for target, (value, span) in file.assignments.items():
        if target.startswith("png.") and target not in _DEF_FIELDS:
            file.warnings.append(Diagnostic("warning", f"'{target}' is not a GPenSIM DEF field pnc knows; ignored",
                                            span, did_you_mean(target, _DEF_FIELDS)))
    span = file.function.span if file.function else Span(file.file, 1, 1)
    return ModuleDecl(_module_name(file), title[0].text if title and title[0].kind == "string" else "",
                      places, transitions, arcs, ports, (), (), (), span)


_DEF_FIELDS = ("png.PN_name", "png.FN_name", "png.set_of_Ps", "png.set_of_Ts", "png.set_of_As",
               "png.set_of_Is", "png.set_of_Ports", "png.set_of_IOPorts")


# --------------------------------------------------------------------------
# The main simulation file


def _defs_of_main(main: MatlabFile, folder: Path, open_file) -> list[MatlabFile]:
    call = next(((v, s) for v, s in main.assignments.values() if v.kind == "call" and v.text == "pnstruct"), None)
    if call is None:
        raise error("the main simulation file has no pnstruct({...}) call naming its DEF files",
                    Span(main.file, 1, 1))
    value = call[0].items[0] if call[0].items else None
    names = [value] if value and value.kind == "string" else list(value.items if value else ())
    defs = []
    for name in names:
        if name.kind != "string":
            raise error(f"expected a quoted DEF file name in pnstruct, found {name.text!r}", name.span)
        file = folder / (name.text if name.text.endswith(".m") else name.text + ".m")
        if not file.exists():
            known = [f.stem for f in folder.glob("*.m")]
            raise error(f"the DEF file '{file.name}' named in pnstruct is not in '{folder}'", name.span,
                        did_you_mean(name.text, known))
        defs.append(open_file(file))
    return defs


def main_dynamics(main: MatlabFile, transitions: set[str]):
    warnings: list[Diagnostic] = []
    items = []
    for target, key in (("dyn.m0", "m0"), ("dyn.ft", "ft"), ("dyn.ip", "ip")):
        found = main.get(target)
        if found:
            entries = _pairs(found[0], target, warnings, transitions if key == "ft" else None)
            items.append(DynamicsItem(key, tuple(entries), found[1]))
    stop = main.get("global_info.STOP_AT")
    if stop:
        items.append(DynamicsItem("stop_at", _number_or_warn(stop[0], "global_info.STOP_AT", warnings), stop[1]))
    if not items:
        return None, warnings
    return DynamicsDecl(tuple(items), Span(main.file, 1, 1)), warnings


def _pairs(value: Value, target: str, warnings: list[Diagnostic], transitions: set[str] | None):
    if value.kind != "cell":
        raise error(f"{target} must be a cell list of name, value pairs", value.span)
    if len(value.items) % 2:
        raise error(f"{target} holds {len(value.items)} items, not name, value pairs", value.items[-1].span)
    entries = []
    for i in range(0, len(value.items), 2):
        name, number = value.items[i:i + 2]
        if name.kind != "string":
            raise error(f"expected a quoted name in {target}, found {name.text!r}", name.span)
        key = name.text
        if transitions is not None and key not in transitions and key != ALL_OTHERS and \
                did_you_mean(key, [ALL_OTHERS, *transitions]) == f"did you mean '{ALL_OTHERS}'?":
            warnings.append(Diagnostic(
                "warning", f"'{key}' in {target} is not a transition; read as '{ALL_OTHERS}'", name.span,
                f"did you mean '{ALL_OTHERS}'? (GPenSIM would not recognise '{key}')"))
            key = ALL_OTHERS
        entries.append(MapEntry(key, _number_or_warn(number, f"{target} of '{key}'", warnings), name.span,
                                number.span))
    return entries


def _number_or_warn(value: Value, what: str, warnings: list[Diagnostic]) -> Expr:
    if value.kind == "number":
        return number_expr(value)
    warnings.append(Diagnostic(
        "warning", f"{what} is '{value.text}', computed by MATLAB code pnc cannot run; taken as 0", value.span,
        "convert the model (pnc convert) and write the number into its dynamics block"))
    return Literal(0, span=value.span, type=INT)
