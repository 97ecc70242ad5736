"""Reading models: .pn files and directories, GPenSIM .m files, PNML.

`load(path)` is the front door of pnc: it reads the input (following
`import`s), parses each file (pnc.frontend.parse for the DSL,
pnc.frontend.gpensim for MATLAB, pnc.frontend.pnml for PNML), and hands the
parsed files to pnc.frontend.validate, which composes, resolves and checks
them into a `pnc.model.Model`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

from typing import TYPE_CHECKING

from pnc.errors import Diagnostic, Span, error
from pnc.frontend.sandbox import Roots
from pnc.frontend.sources import file_sha256, source_name, text_sha256
from pnc.model import Model, SourceFile

if TYPE_CHECKING:
    from pnc.frontend.syntax import ParsedFile

# The DSL's parser (Lark and its tables) and the model builder are imported by the readers that
# need them: a PNML net is read without them.


@dataclass(frozen=True)
class LoadResult:
    model: Model
    warnings: list[Diagnostic] = field(default_factory=list)
    migration: object = None   # GPenSIM models: how much processor logic came along (processors.MigrationScore)


# --------------------------------------------------------------------------
# Entry points


def load(path: str | os.PathLike, allow_roots=()) -> LoadResult:
    """Read a model from a .pn file, a directory, GPenSIM .m files or PNML.

    The model reads files (imports, data files) only inside its own folder
    and the `allow_roots` (pnc.frontend.sandbox)."""
    path = Path(path)
    if not path.exists():
        raise error(f"no such file or directory: '{path}'", hint="give a .pn file, a directory of .pn "
                    "files, a GPenSIM .m file or folder, or a .pnml file")
    roots = Roots.of(path if path.is_dir() else path.parent, allow_roots)
    if path.is_dir():
        return _load_directory(path, roots)
    suffix = path.suffix.lower()
    if suffix == ".m":
        return _load_gpensim(path, roots)
    if suffix == ".pnml" or (suffix == ".xml" and looks_like_pnml(path)):
        return _load_pnml(path)
    return _load_pn_files([path], default_name=path.stem, root=path.parent, roots=roots)


def load_text(text: str, filename: str = "<string>") -> LoadResult:
    """Parse and validate one model given as text (imports are not followed
    unless `filename` is a real path)."""
    from pnc.frontend.parse import parse_text
    from pnc.frontend.validate import build_model

    parsed = [parse_text(text, filename)]
    sources = [SourceFile(filename, text_sha256(text))]
    model, warnings = build_model(parsed, default_name=Path(filename).stem.strip("<>") or "model",
                                  sources=sources)
    return LoadResult(model, warnings)


# --------------------------------------------------------------------------
# Files, directories, imports


def _load_directory(directory: Path, roots: Roots) -> LoadResult:
    pn_files = sorted(directory.glob("*.pn"))
    if pn_files:
        return _load_pn_files(pn_files, default_name=directory.resolve().name, root=directory, roots=roots)
    if any(directory.glob("*.m")):
        return _load_gpensim(directory, roots)
    pnml = sorted(directory.glob("*.pnml"))
    if len(pnml) == 1:
        return _load_pnml(pnml[0])
    raise error(f"'{directory}' holds no .pn files (nor GPenSIM .m files)",
                Span(str(directory), 0, 0), "a model directory holds *.pn files; subdirectories are not read")


def _load_pn_files(paths: list[Path], default_name: str, root: Path, roots: Roots) -> LoadResult:
    from pnc.frontend.validate import build_model

    parsed: list[ParsedFile] = []
    files: list[tuple[Path, str]] = []
    seen: set[Path] = set()
    for path in paths:
        _read_with_imports(path, parsed, files, seen, roots)
    sources = [SourceFile(source_name(path, root), text_sha256(text)) for path, text in files]
    model, warnings = build_model(parsed, default_name=default_name, sources=sources)
    return LoadResult(model, warnings)


def _read_with_imports(path: Path, parsed: list[ParsedFile], files: list[tuple[Path, str]],
                       seen: set[Path], roots: Roots, imported_at: Span | None = None) -> None:
    """Read `path` and, after it, each file it imports (pre-order, once each:
    import cycles are fine); only inside the allowed roots."""
    from pnc.frontend.parse import parse_text
    from pnc.frontend.syntax import ImportDecl

    identity = path.resolve()
    if identity in seen:
        return
    seen.add(identity)
    if imported_at is not None:
        roots.check(path, imported_at, "the imported file")
    text = _read_text(path, imported_at)
    file = parse_text(text, str(path))
    parsed.append(file)
    files.append((path, text))
    for item in file.items:
        if isinstance(item, ImportDecl):
            target = Path(os.path.normpath(path.parent / item.path))
            _read_with_imports(target, parsed, files, seen, roots, item.span)


def _read_text(path: Path, imported_at: Span | None) -> str:
    try:
        return path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise error(f"cannot find the imported file '{path}'" if imported_at else f"no such file '{path}'",
                    imported_at or Span(str(path), 0, 0),
                    "import paths are relative to the importing file") from None
    except UnicodeDecodeError as problem:
        raise error(f"'{path}' is not UTF-8 text ({problem.reason} at byte {problem.start})",
                    imported_at or Span(str(path), 0, 0)) from None
    except OSError as problem:
        raise error(f"cannot read '{path}': {problem.strerror}", imported_at or Span(str(path), 0, 0)) from None


def _load_gpensim(path: Path, roots: Roots) -> LoadResult:
    """A GPenSIM DEF file, main simulation file, or a folder of them."""
    # imported here: the MATLAB interpreter costs a DSL user's start-up
    from decimal import InvalidOperation

    from pnc.frontend.gpensim import read_gpensim
    from pnc.frontend.gpensim.paths import Untranslatable
    from pnc.frontend.matlab.values import EvalError
    from pnc.frontend.validate import build_model

    try:
        files, warnings, sources, name, score = read_gpensim(path, roots)
    except (EvalError, Untranslatable) as problem:  # a safety net, as below, with the place it happened
        raise error(f"pnc cannot read this GPenSIM model here: {problem.reason}", problem.span) from None
    except (ArithmeticError, ValueError, InvalidOperation) as problem:
        # a safety net: a number of the model (Inf, NaN, 1e308) that reached a converter which
        # did not expect it; the readers check their values, so this names the file at least
        raise error(f"pnc cannot use a number of this GPenSIM model ({type(problem).__name__}: "
                    f"{str(problem)[:80]})", Span(str(path), 0, 0),
                    "a time, count or weight is Inf, NaN or too large; run with --debug and report it") from None
    model, more = build_model(files, default_name=name, sources=sources)
    return LoadResult(model, warnings + more, score if score is not None and score.total else None)


def _load_pnml(path: Path) -> LoadResult:
    from pnc.frontend.pnml import read_pnml  # here: only PNML users pay for the XML reader

    model = read_pnml(path)
    if not model.places and not model.transitions:
        raise error("the PNML net has no places and no transitions: expected at least one <place>",
                    Span(str(path), 1, 1), "is this the right file? pnc reads the first <net> of a PNML document")
    source = SourceFile(path.name, file_sha256(path))
    return LoadResult(replace(model, sources=(source,)), [])


def looks_like_pnml(path: Path) -> bool:
    try:
        with path.open("rb") as handle:
            return b"<pnml" in handle.read(4096)
    except OSError:
        return False
