"""Where pnc's data folders (grammar/, templates/) are.

Installed, they are the packages `pnc.grammar` and `pnc.templates` (pyproject
maps the top-level folders into the wheel).  Run from a source tree without an
install (or with `python -m` from the repo root, which puts the source tree
first on sys.path), those packages do not exist and the folders sit beside
`pnc/`.  Both ways end here, so no caller has to know.
"""

from __future__ import annotations

import os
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


def cache_dir() -> Path:
    """A folder for what pnc computes once per install and reuses across
    processes (the parser tables): $XDG_CACHE_HOME/pnc or ~/.cache/pnc, else
    the temporary folder where the home is not writable.  Never in the
    package itself, which an install may keep read-only."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if _writable(Path(base) / "pnc"):
        return Path(base) / "pnc"
    import tempfile  # only here: tempfile (shutil, random...) costs every command some 5 ms

    fallback = Path(tempfile.gettempdir()) / f"pnc-{os.getuid()}"
    return fallback if _writable(fallback) else Path(tempfile.gettempdir())


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK)
