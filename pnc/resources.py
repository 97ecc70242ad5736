"""Where pnc's data folders (grammar/, templates/) are.

Installed, they are the packages `pnc.grammar` and `pnc.templates` (pyproject
maps the top-level folders into the wheel).  Run from a source tree without an
install (or with `python -m` from the repo root, which puts the source tree
first on sys.path), those packages do not exist and the folders sit beside
`pnc/`.  Both ways end here, so no caller has to know.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


def data_dir(folder: str):
    """The `grammar` or `templates` folder, as a Traversable (has `/` and `read_text`).

    A package on disk is its folder, as a Path; only one inside an archive
    (a zipped install) goes through importlib.resources, whose import and
    `files()` cost `pnc check` some 10 ms of CPU."""
    import importlib

    try:
        package = importlib.import_module(f"pnc.{folder}")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent.parent / folder
    on_disk = [Path(entry) for entry in getattr(package, "__path__", ()) if Path(entry).is_dir()]
    if on_disk:
        return on_disk[0]
    from importlib import resources

    return resources.files(package)


def cache_dir() -> Path | None:
    """A folder for what pnc computes once per install and reuses across
    processes (the parser tables, the dataclass methods): $XDG_CACHE_HOME/pnc
    or ~/.cache/pnc, else `pnc-<uid>` in the temporary folder where the home
    is not writable.  Never in the package itself, which an install may keep
    read-only.

    What pnc keeps there is pickled or marshalled code that it loads, so a
    folder is used only if it is this user's own and nobody else can write
    to it (`_private`); otherwise None, and the callers compute afresh and
    keep nothing.  The temporary folder is shared: another user could make
    `pnc-<uid>` first, or a link by that name, and plant a file in it."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if _private(Path(base) / "pnc"):
        return Path(base) / "pnc"
    import tempfile  # only here: tempfile (shutil, random...) costs every command some 5 ms

    fallback = Path(tempfile.gettempdir()) / f"pnc-{os.getuid()}"
    return fallback if _private(fallback) else None


def _private(folder: Path) -> bool:
    """`folder` exists (made 0700 if it did not), is a real folder and not a
    link to one, belongs to this user, and no group or other may write to it."""
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        status = os.lstat(folder)
    except OSError:
        return False
    return (stat.S_ISDIR(status.st_mode) and status.st_uid == os.getuid()
            and status.st_mode & (stat.S_IWGRP | stat.S_IWOTH) == 0 and os.access(folder, os.W_OK))
