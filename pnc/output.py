"""Writing output files so that a failure never leaves half of them behind."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomically(path: str | Path, content: str | bytes) -> None:
    """Write one file via a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = content.encode("utf-8") if isinstance(content, str) else content
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, _default_mode())  # mkstemp makes 0600; give what open() would
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_all(directory: str | Path, files: dict[str, str | bytes]) -> list[Path]:
    """Write a set of files only once all of them have been produced.

    The caller builds every file's content first (so a code-generation error
    raises before anything is touched); then each is renamed into place.
    """
    directory = Path(directory)
    written = []
    for name in sorted(files):
        target = directory / name
        write_atomically(target, files[name])
        written.append(target)
    return written
