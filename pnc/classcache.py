"""Compiled dataclass methods kept across processes, as Python keeps .pyc files.

`@dataclass` writes the source of each class's `__init__`, `__repr__`,
`__eq__`, `__hash__`, `__setattr__` and `__delattr__` and compiles it with
`exec`, every time the class is created, that is at every import.  pnc has
some 80 frozen dataclasses on the way of `pnc check` and 110 on that of
`pnc analyse`; compiling their ~500 methods was a third of `pnc check`'s CPU
time on a small net (bench/startup.py).  The compiled code depends on nothing
but that source text and the interpreter, so it is cached: keyed by the text,
marshalled in pnc's cache folder under the interpreter's bytecode tag, read
once, and written back only when a class was new (an edited class simply
misses; the file starts over past `MAX_ENTRIES`).

`install()` hooks the name `exec` that the dataclasses module calls: the hook
answers from the cache for the classes of pnc's own modules and hands every
other call (other libraries' dataclasses, which it never stores) to the
builtin unchanged.  Only the `pnc` command installs it (pnc/__main__.py), so a
program that imports pnc keeps the dataclasses module untouched; the command
too when PNC_NO_CLASS_CACHE is set (to anything but "" or "0").  What runs is
byte for byte what `exec` would have compiled; a missing, unreadable or
foreign cache file, or a damaged entry, only costs the compile.
"""

# No `from __future__ import annotations` here: exec and compile called from this module inherit its
# future flags, and the methods' annotations would become strings (inspect.signature would say so).
import builtins
import marshal
import os
import sys
import types

#: set (to anything but "" or "0"), the `pnc` command compiles every dataclass afresh, as Python does
OPT_OUT = "PNC_NO_CLASS_CACHE"
#: a cache file past this many methods is started again (classes edited over many versions)
MAX_ENTRIES = 4096

#: the methods' source -> their marshalled code
_marshalled: dict[str, bytes] = {}
_new: list[str] = []


def install() -> None:
    """Route the dataclasses module's `exec` through the cache (once per process)."""
    import dataclasses

    if getattr(dataclasses, "exec", None) is _cached_exec or os.environ.get(OPT_OUT, "0") not in ("", "0"):
        return
    _marshalled.update(_read(_cache_file()))
    dataclasses.exec = _cached_exec
    import atexit

    atexit.register(_write_new)


def _cached_exec(source, globals=None, locals=None, /):  # the builtin exec's own signature
    if not isinstance(source, str) or not _is_pnc(globals):
        return builtins.exec(source, globals, locals)
    code = _stored_code(source)
    if code is not None:
        return builtins.exec(code, globals, locals)
    code = compile(source, "<string>", "exec", dont_inherit=True)
    _marshalled[source] = marshal.dumps(code)
    _new.append(source)
    return builtins.exec(code, globals, locals)


def _stored_code(source: str):
    """The cached code of `source`, or None where there is none or the entry is damaged."""
    stored = _marshalled.get(source)
    try:
        code = marshal.loads(stored) if isinstance(stored, bytes) else None
    except (EOFError, ValueError, TypeError):
        code = None
    return code if isinstance(code, types.CodeType) else None


def _is_pnc(namespace) -> bool:
    name = namespace.get("__name__", "") if isinstance(namespace, dict) else ""
    return name == "pnc" or name.startswith("pnc.")


def _cache_file() -> str | None:
    """Per interpreter (marshal's format is), and per layout of the table (the "-2": the first one's code
    was compiled with this module's future flags, its annotations strings)."""
    from pnc.resources import cache_dir

    tag, folder = sys.implementation.cache_tag, cache_dir()
    return None if tag is None or folder is None else os.path.join(folder, f"dataclass-methods-2.{tag}.marshal")


def _read(path: str | None) -> dict[str, bytes]:
    try:
        with open(path, "rb") as file:
            table = marshal.loads(file.read())  # load(file) reads in small pieces: 5x slower here
    except (OSError, TypeError, ValueError, EOFError):
        return {}
    return table if isinstance(table, dict) and len(table) <= MAX_ENTRIES else {}


def _write_new() -> None:
    """At exit, if a class was compiled afresh: the table, written beside the file and renamed over it."""
    path = _cache_file() if _new else None
    if path is None:
        return
    table = {**_read(path), **_marshalled}
    if len(table) > MAX_ENTRIES:
        table = dict(_marshalled)
    staged = f"{path}.{os.getpid()}.tmp"
    try:
        with open(staged, "wb") as file:
            marshal.dump(table, file)
        os.replace(staged, path)
    except OSError:
        try:
            os.unlink(staged)
        except OSError:
            pass
    _new.clear()
