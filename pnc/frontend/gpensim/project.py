"""The files of a GPenSIM model: which folder, which main file, which DEFs.

GPenSIM finds files the way MATLAB does: by name, on the path (the main
file's folder, and what `addpath` adds).  `Project` does the same, parses each
file once, and remembers which ones the model used (for `Model.sources`).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from pnc.errors import Diagnostic, PncError, Span, did_you_mean, error, register_source
from pnc.frontend.matlab.parser import parse_matlab
from pnc.frontend.sandbox import ALLOW_ROOT_HINT, Roots
from pnc.frontend.matlab.syntax import Assign, Command, Field, Ident, MFile, calls, walk

#: a name `exist` and the MATLAB path look up: a function or script name, never a path
MATLAB_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,62}$")

#: the processor files GPenSIM looks for (v10: set_pre_post_files_register, by exact name)
PROCESSOR = re.compile(r"^(COMMON_PRE|COMMON_POST|MOD_.+_PRE|MOD_.+_POST|.+_pre|.+_post)$")


def is_processor_name(stem: str) -> bool:
    return bool(PROCESSOR.match(stem))


class Project:
    def __init__(self, root: Path, roots: Roots | None = None):
        self.root = root                  # as the user gave it: diagnostics show paths under it so
        self.resolved_root = root.resolve()
        self.roots = roots or Roots.of(root)  # where the model may read files (pnc.frontend.sandbox)
        self.folders: list[Path] = [root]
        self.parsed: dict[Path, MFile] = {}
        self.used: list[Path] = []
        self.warnings: list[Diagnostic] = []   # files skipped on the way (a broken file the model does not use)
        self.broken: set[Path] = set()

    # ---- reading
    def parse(self, file: Path) -> MFile:
        file = file.resolve()
        if not self.roots.contains(file):
            raise error(f"'{file}' is outside the model's folder '{self.resolved_root}'",
                        Span(str(file), 0, 0), ALLOW_ROOT_HINT)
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
        warning message when one does not exist.  A folder outside the allowed roots is an error
        (pnc.frontend.sandbox), except GPenSIM's own toolbox, which is ignored."""
        missing = []
        for part in _path_parts(text):
            part = part.strip()
            if not part:
                continue
            if _unnamable(part):
                missing.append(part.encode("unicode_escape").decode())
                continue
            folder = self._folder(part)
            if is_toolbox(folder):
                continue  # GPenSIM itself: pnc has its functions built in, and must not run its code
            if not self.roots.contains(folder):
                raise error(f"addpath('{part}'): the folder is outside the model's folder "
                            f"'{self.resolved_root}'", span, ALLOW_ROOT_HINT)
            if _is_dir(folder):
                if all(folder.resolve() != f.resolve() for f in self.folders):
                    self.folders.append(folder)
            else:
                missing.append(part)
        return f"addpath: no folder {', '.join(missing)}" if missing else None

    def _folder(self, text: str) -> Path:
        folder = Path(text.replace("\\", "/"))
        return folder if folder.is_absolute() else self.root / folder

    def genpath(self, text: str) -> str:
        """`genpath(text)`: the folder and its subfolders.  A folder outside the roots is not
        walked (`genpath('/')` would walk the whole disk); addpath then refuses or ignores it."""
        if _unnamable(text):
            return text
        folder = self._folder(text)
        if not self.roots.contains(folder) or not _is_dir(folder) or is_toolbox(folder):
            return text
        found = [folder] + sorted(p for p in folder.rglob("*") if p.is_dir() and not p.name.startswith((".", "@", "+")))
        return os.pathsep.join(str(p.resolve()) for p in found)

    def find(self, name: str) -> Path | None:
        """The file `name.m` on the path: `name` is a MATLAB name, never a path of its own."""
        if not MATLAB_NAME.match(name):
            return None
        for folder in self.folders:
            candidate = folder / f"{name}.m"
            if candidate.is_file() and self.roots.contains(candidate):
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
        """The main simulation files in the root folder: the files that reach pnstruct (a script, or a
        function file such as `function main() ... end`, which GPenSIM users run by its name; directly
        or through other files of the folder) and that no other such file runs.  A file that names
        pnstruct but does not parse is the model's main file gone wrong: its syntax error stops the
        import, at its line and column, rather than the model being read without it."""
        files = {}
        for file in self._own_files(self.root):   # a main file may be named like a processor (msf_pre.m)
            mfile = self.peek(file, strict=_names_pnstruct(file))
            if mfile is not None:
                files[file.stem] = (file, mfile, names_used(mfile))
        reaching = {stem for stem, (_, mfile, _) in files.items() if is_main(mfile)}
        grew = True
        while grew:
            more = {stem for stem, (_, _, used) in files.items() if stem not in reaching and used & reaching}
            reaching |= more
            grew = bool(more)
        called = {name for stem in reaching for name in files[stem][2] if name != stem}
        return [files[stem][0] for stem in sorted(reaching) if stem not in called]

    def pnstruct_span(self, file: Path) -> Span:
        """Where a main file names pnstruct (what makes it one), else its first line."""
        mfile = self.peek(file)
        for node in walk((mfile.script, tuple(f.body for f in mfile.functions))) if mfile is not None else ():
            if isinstance(node, (Ident, Command)) and node.name == "pnstruct":
                return node.span
        return Span(str(self.display(file)), 1, 1)

    def scripts(self) -> list[Path]:
        """The scripts (not function files) of the root folder that parse."""
        return [f for f in self._own_files(self.root) if (m := self.peek(f)) is not None and m.script]

    def def_candidates(self) -> list[Path]:
        return [f for f in self._own_files(self.root) if not is_processor_name(f.stem)
                and (m := self.peek(f, strict=_looks_like_def(f))) is not None and is_def(m)]

    def peek(self, file: Path, strict: bool = False) -> MFile | None:
        """Parse without counting the file as used.  A file with syntax errors raises when `strict`
        (the model needs it); otherwise it is skipped with a warning, once (the model may need it
        later, and is then stopped at the error)."""
        resolved = file.resolve()
        if resolved in self.parsed:
            return self.parsed[resolved]
        try:
            text = _read(resolved)
            register_source(str(self.display(resolved)), text)
            self.parsed[resolved] = parse_matlab(text, str(self.display(resolved)))
        except PncError as problem:
            if strict:
                raise
            if resolved not in self.broken:
                self.broken.add(resolved)
                first = problem.diagnostics[0]
                self.warnings.append(Diagnostic(
                    "warning", f"'{file.name}' does not parse ({first.message}); pnc skips it, as a file "
                    "the model does not use", first.span, "GPenSIM stops on it if the model calls it"))
            return None
        return self.parsed[resolved]

    def _own_files(self, folder: Path) -> list[Path]:
        """The .m files of `folder`, without links that lead outside the roots."""
        return [f for f in sorted(folder.glob("*.m")) if self.roots.contains(f)]

    def processor_files(self) -> list[Path]:
        seen, found = set(), []
        for folder in self.folders:
            for file in self._own_files(folder):
                if is_processor_name(file.stem) and file.stem not in seen:
                    seen.add(file.stem)
                    found.append(file)
        return found


def _path_parts(text: str) -> list[str]:
    """The folders of a MATLAB path string: `;` separates them on Windows (where `C:\\...` holds a
    colon), the system's separator elsewhere (genpath's own result)."""
    if ";" in text or re.match(r"^[A-Za-z]:[\\/]", text):
        return text.split(";")
    return text.split(os.pathsep)


#: files only GPenSIM's own folder holds (v10 and earlier)
TOOLBOX_FILES = ("pnstruct.m", "gpensim.m", "initialdynamics.m")


def is_toolbox(folder: Path) -> bool:
    """A folder of GPenSIM itself: one holding its functions, or, when it does not exist here (the
    author's machine), one named after it (`C:\\toolbox\\GPenSIM_v10`, `../gpensim`)."""
    if _is_dir(folder):
        return any((folder / name).is_file() for name in TOOLBOX_FILES)
    return "gpensim" in folder.name.lower()


def _unnamable(text: str) -> bool:
    """A folder name with a control character (a NUL byte): no file system has it."""
    return any(ord(c) < 32 for c in text)


def _is_dir(folder: Path) -> bool:
    """A folder that exists; a name the system cannot take (longer than NAME_MAX, a NUL byte:
    a model's addpath text) is none, not an OSError (found by bench/fuzz.py)."""
    try:
        return folder.is_dir()
    except (OSError, ValueError):
        return False


def is_main(mfile: MFile) -> bool:
    """A script that calls pnstruct, or a function file whose own function (or a local function
    it has) does: GPenSIM runs either by its name."""
    if mfile.script:
        return _reaches_pnstruct(mfile.script)
    return bool(mfile.functions) and any(_reaches_pnstruct(f.body) for f in mfile.functions)


def _reaches_pnstruct(body) -> bool:
    """`pnstruct(...)`, and `pns = pnstruct` or `pnstruct` alone: MATLAB calls a function named
    bare, with no arguments (then pnstruct's own error says what it takes, at its line)."""
    return bool(calls(body, "pnstruct")) or any(isinstance(n, (Ident, Command)) and n.name == "pnstruct"
                                                for n in walk(body))


def names_used(mfile: MFile) -> set[str]:
    """The names a file uses (identifiers and command words): the files it may run."""
    found = {n.name for n in walk((mfile.script, tuple(f.body for f in mfile.functions)))
             if isinstance(n, (Ident, Command))}
    return found - {f.name for f in mfile.functions[1:]}


def _names_pnstruct(file: Path) -> bool:
    """The file's text names pnstruct outside comments (read before parsing, for a file that fails
    to): `pnstruct(...)`, or pnstruct named bare, which MATLAB calls too."""
    return bool(re.search(r"^[^%\n]*\bpnstruct\b", _read(file), re.MULTILINE))


def _looks_like_def(file: Path) -> bool:
    return bool(re.search(r"^[^%\n]*\.set_of_(Ps|Ts)\b", _read(file), re.MULTILINE))


def is_def(mfile: MFile) -> bool:
    """A function file that sets `X.set_of_Ps` or `X.set_of_Ts` (whatever X is called)."""
    if not mfile.is_function_file:
        return False
    return any(isinstance(n, Assign) and any(isinstance(t, Field) and t.name.startswith("set_of_")
                                               for t in n.targets)
               for n in walk(mfile.functions[0].body))


def _read(file: Path) -> str:
    try:
        return file.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        return file.read_text(encoding="latin-1")
    except OSError as problem:
        raise error(f"cannot read '{file}': {problem.strerror}", Span(str(file), 0, 0)) from None
