"""Where pnc's data folders (grammar/, templates/) are.

Installed, they are the packages `pnc.grammar` and `pnc.templates` (pyproject
maps the top-level folders into the wheel).  Run from a source tree without an
install (or with `python -m` from the repo root, which puts the source tree
first on sys.path), those packages do not exist and the folders sit beside
`pnc/`.  Both ways end here, so no caller has to know.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def data_dir(folder: str):
    """The `grammar` or `templates` folder, as a Traversable (has `/` and `read_text`)."""
    try:
        return resources.files(f"pnc.{folder}")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent.parent / folder
