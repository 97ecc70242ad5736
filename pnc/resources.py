"""Where pnc's data folders (grammar/, templates/) are.

Installed, they are the packages `pnc.grammar` and `pnc.templates` (pyproject
maps the top-level folders into the wheel).  Run from a source tree without an
install (or with `python -m` from the repo root, which puts the source tree
first on sys.path), those packages do not exist and the folders sit beside
`pnc/`.  Both ways end here, so no caller has to know.
"""

from __future__ import annotations

import os
import tempfile
from importlib import resources
from pathlib import Path


def data_dir(folder: str):
    """The `grammar` or `templates` folder, as a Traversable (has `/` and `read_text`)."""
    try:
        return resources.files(f"pnc.{folder}")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent.parent / folder


def cache_dir() -> Path:
    """A folder for what pnc computes once per install and reuses across
    processes (the parser tables): $XDG_CACHE_HOME/pnc or ~/.cache/pnc, else
    the temporary folder where the home is not writable.  Never in the
    package itself, which an install may keep read-only."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    for folder in (Path(base) / "pnc", Path(tempfile.gettempdir()) / f"pnc-{os.getuid()}"):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return folder
    return Path(tempfile.gettempdir())
