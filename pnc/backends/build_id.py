"""One build id for the files of one `pnc compile` (issue 20).

`<name>.py`, `<name>.h` and `<name>_trace.c` are written together; a folder
where one of them comes from another compile (a copy of one file, a run
killed half way in an older pnc) must not build or run as if they matched.
So each carries the same id: the C trace program refuses to build against a
header of another compile (`#error`), and the Python module refuses to
import beside one (ImportError).  Both say what to do: compile again.

The id is derived from the files' content (the first 14 hex digits of a
SHA-256 over them with the id left as zeros), so a compile gives the same
bytes in every folder and on every run.  The files are rendered once, with
a random stand-in where the id goes: no model text can spell the stand-in,
so replacing it touches only the id's places.
"""

from __future__ import annotations

import hashlib
import secrets

#: hex digits of an id: 56 bits, an integer every C preprocessor compares (below INTMAX_MAX)
DIGITS = 14

#: the id of a file rendered alone (the module `pnc simulate` runs in memory, which checks nothing)
ZERO = "0" * DIGITS


def stand_in() -> str:
    """A placeholder for the id, of the id's length, that no model text can contain."""
    return secrets.token_hex(DIGITS // 2)


def stamped(files: dict[str, str], placeholder: str) -> dict[str, str]:
    """The files with `placeholder` replaced by their build id."""
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name].replace(placeholder, ZERO).encode() + b"\0")
    build_id = digest.hexdigest()[:DIGITS]
    return {name: text.replace(placeholder, build_id) for name, text in files.items()}
