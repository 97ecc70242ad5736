"""The files of a GPenSIM model: which folder, which main file, which DEFs.

GPenSIM finds files the way MATLAB does: by name, on the path (the main
file's folder, and what `addpath` adds).  `Project` does the same, parses each
file once, and remembers which ones the model used (for `Model.sources`).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from pnc.errors import Span, did_you_mean, error, register_source
from pnc.frontend.matlab.parser import parse_matlab
from pnc.frontend.matlab.syntax import Assign, Field, MFile, calls, walk

#: the processor files GPenSIM looks for (v10: set_pre_post_files_register, by exact name)
PROCESSOR = re.compile(r"^(COMMON_PRE|COMMON_POST|MOD_.+_PRE|MOD_.+_POST|.+_pre|.+_post)$")


def is_processor_name(stem: str) -> bool:
    return bool(PROCESSOR.match(stem))


class Project:
    def __init__(self, root: Path):
        self.root = root                  # as the user gave it: diagnostics show paths under it so
        self.resolved_root = root.resolve()
        self.folders: list[Path] = [root]
        self.parsed: dict[Path, MFile] = {}
        self.used: list[Path] = []

    # ---- reading
    def parse(self, file: Path) -> MFile:
        file = file.resolve()
        if file not in self.parsed:
            text = _read(file)
            register_source(str(self.display(file)), text)
            self.parsed[file] = parse_matlab(text, str(self.display(file)))
        if file not in self.used:
            self.used.append(file)
        return self.parsed[file]

    def display(self, file: Path) -> Path:
        """The path as diagnostics show it: under the folder as the user named it, when inside it."""
        try:
            return self.root / file.resolve().relative_to(self.resolved_root)
        except ValueError:
            return file

    # ---- the MATLAB path
    def add_folder(self, text: str, span: Span) -> str | None:
        """`addpath(text)`: the folders it names, relative to the main file's folder.  Returns a
        warning message when one does not exist."""
        missing = []
        for part in text.split(os.pathsep) if os.pathsep in text else [text]:
            part = part.strip()
            if not part:
                continue
            folder = Path(part.replace("\\", "/"))
            folder = folder if folder.is_absolute() else self.root / folder
            if folder.is_dir():
                if all(folder.resolve() != f.resolve() for f in self.folders):
                    self.folders.append(folder)
            else:
                missing.append(part)
        return f"addpath: no folder {', '.join(missing)}" if missing else None

    def genpath(self, text: str) -> str:
        folder = Path(text.replace("\\", "/"))
        folder = folder if folder.is_absolute() else self.root / folder
        if not folder.is_dir():
            return text
        found = [folder] + sorted(p for p in folder.rglob("*") if p.is_dir() and not p.name.startswith((".", "@", "+")))
        return os.pathsep.join(str(p.resolve()) for p in found)

    def find(self, name: str) -> Path | None:
        for folder in self.folders:
            candidate = folder / f"{name}.m"
            if candidate.is_file():
                return candidate
        return None

    def find_parsed(self, name: str) -> MFile | None:
        file = self.find(name)
        return self.parse(file) if file is not None else None

    def known_names(self) -> list[str]:
        return sorted({p.stem for folder in self.folders for p in folder.glob("*.m")})

    def missing_file(self, name: str, span: Span, what: str = "the file"):
        return error(f"{what} '{name}.m' is not on GPenSIM's path (pnc looked in {self.folder_list()})", span,
                     did_you_mean(name, self.known_names()) or "a folder of DEF files is added with addpath(...)")

    def folder_list(self) -> str:
        return ", ".join(f"'{self.display(f)}'" for f in self.folders)

    # ---- what kind of file
    def main_candidates(self) -> list[Path]:
        """Scripts in the root folder that call pnstruct: the main simulation files."""
        found = []
        for file in sorted(self.root.glob("*.m")):
            mfile = self.peek(file)
            if mfile is not None and mfile.script and calls(mfile.script, "pnstruct"):
                found.append(file)
        return found

    def def_candidates(self) -> list[Path]:
        return [f for f in sorted(self.root.glob("*.m")) if not is_processor_name(f.stem)
                and (m := self.peek(f)) is not None and is_def(m)]

    def peek(self, file: Path) -> MFile | None:
        """Parse without counting the file as used; a file with syntax errors is skipped here
        (it is reported if the model needs it)."""
        resolved = file.resolve()
        if resolved in self.parsed:
            return self.parsed[resolved]
        try:
            text = _read(resolved)
            register_source(str(self.display(resolved)), text)
            self.parsed[resolved] = parse_matlab(text, str(self.display(resolved)))
        except Exception:  # noqa: BLE001 - any unreadable file is simply not a candidate
            return None
        return self.parsed[resolved]

    def processor_files(self) -> list[Path]:
        seen, found = set(), []
        for folder in self.folders:
            for file in sorted(folder.glob("*.m")):
                if is_processor_name(file.stem) and file.stem not in seen:
                    seen.add(file.stem)
                    found.append(file)
        return found


def is_def(mfile: MFile) -> bool:
    """A function file that sets `X.set_of_Ps` or `X.set_of_Ts` (whatever X is called)."""
    if not mfile.is_function_file:
        return False
    return any(isinstance(n, Assign) and any(isinstance(t, Field) and t.name.startswith("set_of_")
                                               for t in n.targets)
               for n in walk(mfile.functions[0].body))


def _read(file: Path) -> str:
    try:
        return file.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return file.read_text(encoding="latin-1")
    except OSError as problem:
        raise error(f"cannot read '{file}': {problem.strerror}", Span(str(file), 0, 0)) from None
