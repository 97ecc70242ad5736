"""Writing output files so that a failure never leaves half of them behind.

Every file is first written in full to a temporary file beside its target;
only when all of them are on disk are they renamed into place.  A problem
with the destination (missing folder that cannot be made, no permission,
full disk) is a `PncError` naming the path, never a traceback.  What a run
that was killed left behind (its `.tmp` files, a `.bak` of a target it was
replacing) is cleaned up by the next write of the same file.
"""

from __future__ import annotations

import glob
import os
import tempfile
from pathlib import Path

from pnc.errors import Span, error


def write_atomically(path: str | Path, content: str | bytes) -> None:
    """Write one file via a temporary file in the same folder and a rename."""
    write_all(Path(path).parent, {Path(path).name: content})


def write_all(directory: str | Path, files: dict[str, str | bytes]) -> list[Path]:
    """Write a set of files only once all of them have been produced.

    The caller builds every file's content first (so a code-generation error
    raises before anything is touched); then all are staged as temporary
    files and only then renamed into place.
    """
    directory = Path(directory)
    staged: list[tuple[Path, Path]] = []
    target = directory
    special = [name for name in sorted(files) if _is_special(directory / name)]
    try:
        for name in sorted(files):
            target = directory / name
            if directory.is_dir():
                _clean_stale(directory, name)
            if name not in special:
                staged.append((_stage(target, files[name]), target))
        _replace_all(staged)
        for name in special:  # /dev/null, /dev/stdout, a pipe: written into, never replaced
            target = directory / name
            data = files[name].encode("utf-8") if isinstance(files[name], str) else files[name]
            with open(target, "wb") as handle:
                handle.write(data)
    except OSError as problem:
        where = problem.filename2 or target  # a failed rename names its target there
        raise error(f"cannot write '{where}': {problem.strerror or problem}", Span(str(where), 0, 0)) from None
    finally:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
    return [target for _, target in staged]


def _clean_stale(directory: Path, name: str) -> None:
    """Remove what a run that was killed (kill -9, power loss) left of `name`: its staged
    `.name.<pid>.*.tmp` files, and its `.name.<pid>.bak` backup, which is put back when the
    target itself is missing (the run died between its two renames).  Only files of a process
    that no longer runs are touched."""
    for leftover in directory.glob(f".{glob.escape(name)}.*"):
        pid = leftover.name[len(name) + 2:].split(".", 1)[0]
        if leftover.suffix not in (".tmp", ".bak") or not pid.isdigit() or _running(int(pid)):
            continue
        target = directory / name
        try:
            if leftover.suffix == ".bak" and not target.exists():
                os.replace(leftover, target)
            else:
                leftover.unlink()
        except OSError:
            pass  # not ours to remove (permissions): the next write still works


def _running(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # it exists, under another user
    return True


def _is_special(target: Path) -> bool:
    """A device, a pipe or a socket: renaming a file onto it would replace
    it (as root, /dev/null itself), so it is written into instead."""
    return target.exists() and not target.is_file() and not target.is_dir()


def _replace_all(staged: list[tuple[Path, Path]]) -> None:
    """Rename every staged file onto its target; on a failure, put back the
    targets already replaced, so the set of files changes all or not at all."""
    done: list[tuple[Path, Path | None]] = []  # (target, its old content) once replaced
    try:
        for tmp, target in staged:
            backup = None
            if target.is_file():
                backup = target.with_name(f".{target.name}.{os.getpid()}.bak")
                os.replace(target, backup)
            try:
                os.replace(tmp, target)
            except OSError:
                if backup is not None:
                    os.replace(backup, target)
                raise
            done.append((target, backup))
    except OSError:
        for target, backup in reversed(done):
            if backup is not None:
                os.replace(backup, target)
            else:
                target.unlink(missing_ok=True)
        raise
    for _, backup in done:
        if backup is not None:
            backup.unlink(missing_ok=True)


def _stage(target: Path, content: str | bytes) -> Path:
    data = content.encode("utf-8") if isinstance(content, str) else content
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, _default_mode())  # mkstemp makes 0600; give what open() would
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return Path(tmp)


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
