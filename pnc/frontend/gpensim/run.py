"""Running a GPenSIM model's MATLAB up to the simulation, as GPenSIM would.

The main simulation file (MSF) runs statement by statement; `pnstruct`
runs each DEF file it names (with `global_info` as the MSF set it so far, so
an `if` on a `global_info` field in a DEF takes the branch GPenSIM takes);
`initialdynamics` records the initial dynamics struct, whatever its name
(`dyn`, `dynamic`, `d`); `gpensim(...)` ends the run: what follows it reads
simulation results.  `addpath`/`genpath` add folders to where files are
looked for.  A DEF file given alone runs with an empty `global_info`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from pnc.errors import Diagnostic, Span, error
from pnc.frontend.gpensim.project import Project
from pnc.frontend.sandbox import MAX_DATA_FILE_BYTES, MAX_NAME_LENGTH
from pnc.frontend.matlab.interpret import Interpreter, StopScript
from pnc.frontend.matlab.syntax import MFile
from pnc.frontend.matlab.values import Cell, EvalError, NumArray, Opaque, Struct, Unknown, Value, describe, span_of


@dataclass
class DefFile:
    """One DEF file as GPenSIM ran it: the struct it returned, and where each field was set."""

    name: str
    path: Path
    struct: Struct
    fields_at: dict[str, Span]
    header: Span


@dataclass
class Evaluated:
    project: Project
    main: Path | None = None
    defs: list[DefFile] = field(default_factory=list)
    pnstruct_at: Span | None = None
    dynamics: Struct | None = None
    dynamics_at: dict[str, Span] = field(default_factory=dict)
    dynamics_call: Span | None = None
    global_info: Struct = Struct()
    global_info_at: dict[str, Span] = field(default_factory=dict)
    warnings: list[Diagnostic] = field(default_factory=list)


class _GPenSIMHooks:
    """GPenSIM's functions, recorded instead of run."""

    def __init__(self, project: Project, result: Evaluated):
        self.project, self.result = project, result

    def table(self) -> dict:
        return {"pnstruct": self.pnstruct, "initialdynamics": self.initialdynamics, "gpensim": self.gpensim,
                "addpath": self.addpath, "genpath": self.genpath, "rmpath": lambda i, a, s: NumArray(0, 0, ()),
                "exist": self.exist, "cd": self.cd, "dlmread": self.read_numbers, "csvread": self.read_numbers,
                "readmatrix": self.read_numbers, "load": self.read_numbers, "textread": self.read_columns}

    def pnstruct(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        if self.result.pnstruct_at is not None:
            interp.warn("pnstruct is called a second time; pnc reads the net of the last call", span)
            self.result.defs = []
        self.result.pnstruct_at = span
        names = args[0] if args else Cell(0, 0, ())
        names = names.data if isinstance(names, Cell) else (names,)
        for name in names:
            self.result.defs.append(self.run_def(interp, name, span))
        return Opaque("net", list(self.result.defs))

    def run_def(self, interp: Interpreter, name: Value, call: Span) -> DefFile:
        if not isinstance(name, str):
            raise error(f"pnstruct takes the names of DEF files, not {describe(name)}", span_of(name, call))
        stem = name[:-2] if name.endswith(".m") else name
        path = self.project.find(stem)
        if path is None:
            raise self.project.missing_file(stem, span_of(name, call), "the DEF file named in pnstruct,")
        mfile = self.project.parse(path)
        if not mfile.is_function_file:
            raise error(f"the DEF file '{path.name}' is a script; a DEF is a function returning the net struct",
                        span_of(name, call), f"begin it with: function [png] = {stem}()")
        return run_def_function(interp, mfile, path, span_of(name, call))

    def initialdynamics(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        self.result.dynamics_call = span
        dynamics = args[1] if len(args) > 1 else Struct()
        if isinstance(dynamics, Unknown):
            raise error(f"pnc cannot compute the initial dynamics: {dynamics.reason}", dynamics.span)
        if not isinstance(dynamics, Struct):
            raise error(f"initialdynamics takes a struct of initial dynamics, not {describe(dynamics)}", span)
        self.result.dynamics = dynamics
        self.result.dynamics_at = _fields_assigned(interp, dynamics)
        self.snapshot(interp)
        return Opaque("dynamics")

    def gpensim(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        if not args:
            return NumArray(0, 0, ())  # `gpensim` alone prints the version
        self.snapshot(interp)
        raise StopScript()

    def snapshot(self, interp: Interpreter) -> None:
        info = interp.globals.get("global_info")
        self.result.global_info = info if isinstance(info, Struct) else Struct()
        self.result.global_info_at = {path[1]: s for path, s in interp.assigned_at.items()
                                      if len(path) == 2 and path[0] == "global_info"}

    def addpath(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        for arg in args:
            if isinstance(arg, str) and not arg.startswith("-"):
                problem = self.project.add_folder(arg, span_of(arg, span))
                if problem:
                    interp.warn(problem, span_of(arg, span), "GPenSIM would not find files there either")
        return NumArray(0, 0, ())

    def genpath(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        if not args or not isinstance(args[0], str):
            raise EvalError("genpath takes a folder name", span)
        return self.project.genpath(args[0])

    def exist(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        if not args or not isinstance(args[0], str):
            raise EvalError("exist takes a name", span)
        return 2.0 if self.project.find(args[0]) is not None else 0.0

    def read_numbers(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        """`dlmread('jobs.txt')`, `csvread(...)`, `load('x.txt')`: a numeric text file next to the model.
        `dlmread(file, delimiter, R1, C1)` / `csvread(file, R1, C1)`: the numbers from row R1 and
        column C1 on (0-based, as MATLAB counts them there), so a first column of names is skipped."""
        if not args or not isinstance(args[0], str):
            raise EvalError("reading a data file needs its name", span)
        text = self.data_file(args[0], span)
        rest = list(args[1:])
        delimiter = _delimiter(rest.pop(0), span) if rest and isinstance(rest[0], str) else None
        if len(rest) not in (0, 2) or not all(isinstance(v, float) and v == int(v) and v >= 0 for v in rest):
            raise EvalError("pnc reads a data file whole or from a row and a column (R1, C1)", span)
        first_row, first_column = (int(rest[0]), int(rest[1])) if rest else (0, 0)
        rows = []
        for line in text.splitlines()[first_row:]:
            line = line.split("%")[0].strip()
            if not line:
                continue
            fields = line.split(delimiter) if delimiter else line.replace(",", " ").replace(";", " ").split()
            try:
                rows.append([float(x) if x.strip() else 0.0 for x in fields[first_column:]])
            except ValueError:
                raise EvalError(f"'{args[0]}' is not a file of numbers (line: {line[:40]!r})", span) from None
        width = max((len(r) for r in rows), default=0)
        data = tuple(v for r in rows for v in r + [0.0] * (width - len(r)))
        if len(data) == 1:
            return data[0]
        return NumArray(len(rows), width, data)

    def read_columns(self, interp: Interpreter, args: list[Value], span: Span) -> list[Value]:
        """`[names, a, b] = textread('stations.txt', '%s %d %d')`: one column per conversion of the
        format (%s a cell of strings, %d %f %u %n numbers, %*... skipped), whitespace between fields;
        options 'headerlines', n and 'delimiter', d."""
        if len(args) < 2 or not isinstance(args[0], str) or not isinstance(args[1], str):
            raise EvalError("textread takes a file name and a format", span)
        options = dict(zip(args[2::2], args[3::2], strict=False))
        if len(args) % 2 or any(k not in ("headerlines", "delimiter") for k in options):
            raise EvalError("pnc reads textread's 'headerlines' and 'delimiter' options only", span)
        conversions = re.findall(r"%(\*?)\d*(?:\.\d+)?([sdfunq])", args[1])
        if not conversions:
            raise EvalError(f"textread's format {args[1]!r} has no conversion pnc reads", span)
        delimiter = _delimiter(str(options["delimiter"]), span) if "delimiter" in options else None
        lines = self.data_file(args[0], span).splitlines()[int(options.get("headerlines", 0)):]
        fields = [f for line in lines for f in (line.split(delimiter) if delimiter else line.split())]
        columns: list[list] = [[] for _ in conversions]
        for k, text in enumerate(fields):
            _, kind = conversions[k % len(conversions)]
            if kind in "sq" and not (text.isprintable() and len(text) <= MAX_NAME_LENGTH):
                # a string from a data file may become a place name, a trace line, a file name
                raise EvalError(f"textread: a field of '{args[0]}' is not a name pnc accepts "
                                f"({text[:40]!r}: printable text of at most {MAX_NAME_LENGTH} characters)", span)
            try:
                columns[k % len(conversions)].append(text if kind in "sq" else float(text))
            except ValueError:
                raise EvalError(f"textread: {text!r} in '{args[0]}' is not a number", span) from None
        out: list[Value] = []
        for (skip, kind), values in zip(conversions, columns, strict=True):
            if not skip:
                out.append(Cell(len(values), 1, tuple(values)) if kind in "sq" else
                           NumArray(len(values), 1, tuple(values)))
        return out

    def data_file(self, name: str, span: Span) -> str:
        """The text of a data file the model names: inside the allowed roots (else a located error
        naming --allow-root), a regular file, at most MAX_DATA_FILE_BYTES."""
        path = self.project.root / name.replace("\\", "/")
        self.project.roots.check(path, span_of(name, span), "the data file")
        if not path.is_file():
            raise EvalError(f"there is no data file '{name}' in the model's folder", span)
        if path.stat().st_size > MAX_DATA_FILE_BYTES:
            raise EvalError(f"the data file '{name}' is larger than {MAX_DATA_FILE_BYTES >> 20} MiB", span)
        try:
            return path.read_text(encoding="utf-8-sig", errors="replace")
        except OSError:
            raise EvalError(f"there is no data file '{name}' in the model's folder", span) from None

    def cd(self, interp: Interpreter, args: list[Value], span: Span) -> Value:
        interp.warn("cd: pnc reads files relative to the main file's folder and ignores cd", span)
        return NumArray(0, 0, ())


def _delimiter(text: str, span: Span) -> str | None:
    """dlmread's delimiter: MATLAB's escapes (`'\\t'`) mean what they say; whitespace splits on runs."""
    value = text.replace("\\t", "\t").replace("\\n", "\n")
    if not value:
        raise EvalError("an empty delimiter", span)
    return None if value.isspace() and value != "\t" else value


def run_def_function(interp: Interpreter, mfile: MFile, path: Path, called_at: Span) -> DefFile:
    function = mfile.functions[0]
    outer, interp.assigned_at = interp.assigned_at, {}
    try:
        values = interp.call_function(function, mfile, [], called_at, 1)
    except EvalError as problem:
        raise error(f"pnc cannot run the DEF file: {problem.reason}", problem.span) from None
    finally:
        inner, interp.assigned_at = interp.assigned_at, outer
    struct = values[0] if values else Struct()
    if not isinstance(struct, Struct):
        raise error(f"the DEF file returns {describe(struct)}, not the net struct", function.span)
    output = function.outputs[0] if function.outputs else ""
    fields_at = {p[1]: s for p, s in inner.items() if len(p) == 2 and p[0] == output}
    return DefFile(function.name, path, struct, fields_at, function.span)


def _fields_assigned(interp: Interpreter, struct: Struct) -> dict[str, Span]:
    """Where the fields of the dynamics struct were set, whatever the variable is called."""
    spans: dict[str, Span] = {}
    for path, span in interp.assigned_at.items():
        if len(path) == 2 and struct.has(path[1]):
            spans[path[1]] = span
    return spans


def evaluate_main(project: Project, main: Path) -> Evaluated:
    result = Evaluated(project, main)
    hooks = _GPenSIMHooks(project, result)
    interp = Interpreter(project.find_parsed, hooks.table())
    mfile = project.parse(main)
    try:
        if mfile.script:
            interp.run_script(mfile)
        else:  # `function main() ... end`: GPenSIM users run it by its name, with no arguments
            function = mfile.functions[0]
            interp.call_function(function, mfile, [], function.span, 0)
    except StopScript:
        pass
    except EvalError as problem:  # a safety net: statements turn these into warnings or located errors
        raise error(f"pnc cannot run the main simulation file: {problem.reason}", problem.span) from None
    if result.pnstruct_at is None:
        raise error("the main simulation file never calls pnstruct({...}) to name its DEF files",
                    Span(str(project.display(main)), 1, 1))
    if result.dynamics is None:
        hooks.snapshot(interp)
    result.warnings = interp.warnings
    return result


def evaluate_defs(project: Project, files: list[Path]) -> Evaluated:
    """DEF files without a main file: each runs with an empty global_info."""
    result = Evaluated(project)
    interp = Interpreter(project.find_parsed, _GPenSIMHooks(project, result).table())
    for file in files:
        mfile = project.parse(file)
        result.defs.append(run_def_function(interp, mfile, file, mfile.functions[0].span))
    result.warnings = interp.warnings
    return result
