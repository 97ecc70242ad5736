"""Where a model may read files: its own folder, and the roots the user allows.

A model is untrusted text: a DSL `import`, a GPenSIM `addpath`, `dlmread`,
`textread` or `exist` names a path, and without a rule `'/etc/passwd'` or
`'../../secrets'` would be read and end up in warnings, place names and the
files `pnc convert` writes.  The rule (docs/security.md):

- a model reads files only inside its *root*: the folder given, or the folder
  of the file given;
- `--allow-root DIR` (repeatable) adds another root, for shared libraries;
- anything else is a located error that names the flag.

Paths are compared after resolving symbolic links, so a link inside the root
that points outside it is outside.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from pnc.errors import Span, error

#: the largest data file a model may read (dlmread, textread ...), so a
#: model cannot make pnc read a disk image into memory
MAX_DATA_FILE_BYTES = 16 * 1024 * 1024

#: the longest string read from a data file that may become a name
MAX_NAME_LENGTH = 200

ALLOW_ROOT_HINT = "a model reads files only inside its own folder; --allow-root DIR allows another folder"


@dataclass(frozen=True)
class Roots:
    """The folders a model may read from: `model_root` first, then the allowed ones."""

    model_root: Path
    allowed: tuple[Path, ...] = ()

    @classmethod
    def of(cls, model_root: str | os.PathLike, allowed=()) -> Roots:
        return cls(Path(model_root).resolve(), tuple(Path(a).resolve() for a in allowed or ()))

    def contains(self, path: str | os.PathLike) -> bool:
        """True when `path`, with its links resolved, lies inside one of the roots."""
        target = Path(path).resolve()
        return any(target == root or root in target.parents for root in (self.model_root, *self.allowed))

    def check(self, path: str | os.PathLike, span: Span, what: str) -> Path:
        """`path` itself when it is inside a root, else a located error naming --allow-root."""
        if not self.contains(path):
            raise error(f"{what} '{path}' is outside the model's folder '{self.model_root}'", span,
                        f"a model reads files only inside its own folder; to allow this one, add "
                        f"--allow-root {Path(path).resolve().parent}")
        return Path(path)
