"""How a model's source files are named and fingerprinted in `Model.sources`
(and so in the header comment of every generated file)."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def source_name(path: Path, root: Path) -> str:
    """POSIX-style, relative to the folder the model was loaded from, so the
    output does not depend on the working directory or the absolute path."""
    return Path(os.path.relpath(path.resolve(), root.resolve())).as_posix()


def text_sha256(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()
