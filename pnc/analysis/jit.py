"""Kernels written once, run interpreted or compiled (numba), compiled only
when the work pays for it.

Importing numba (and the scipy it pulls in) and loading even cached
machine code costs about 1.5 s of CPU, twenty times a bare interpreter's
start: a net of a few hundred states is explored interpreted long before
that.  So a kernel module (pnc.analysis.kernel, pnc.analysis.engines.stubborn)
defines plain Python functions over numpy arrays, in numba's subset, and
`compiled(module, names)` gives numba versions of them on first use, each
with `cache=True` (machine code kept on disk across processes, beside the
source or, for a read-only install, in numba's per-user cache folder).  The
compiled copies share one globals dict in which the kernels' names are bound
to the compiled versions, so a compiled kernel calls compiled helpers, and
the plain functions keep calling plain ones.  Both run the same code, so they
give the same answers; pnc.analysis.reachability switches from one to the
other between two kernel calls.

Interpreted, numpy's fixed-width integers wrap as the compiled code does;
`interpreted()` silences the warnings numpy gives for that wrap-around (the
packed keys and the hash rely on it).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
import types

import numpy as np

_COMPILED: dict[str, types.SimpleNamespace] = {}


def compiled(module: types.ModuleType, names: tuple[str, ...]) -> types.SimpleNamespace:
    """numba versions of `module`'s functions `names` (helpers first), made once per process."""
    if module.__name__ not in _COMPILED:
        cold = not _cache_present(module)
        if cold:
            _say(f"compiling the {module.__name__.rsplit('.', 1)[-1]} kernels (numba, once per install; "
                 "a minute or so)")
        from numba import njit

        namespace = dict(vars(module))
        for name in names:
            plain = getattr(module, name)
            copy = types.FunctionType(plain.__code__, namespace, plain.__name__, plain.__defaults__,
                                      plain.__closure__)
            copy.__module__, copy.__qualname__, copy.__doc__ = module.__name__, plain.__qualname__, plain.__doc__
            namespace[name] = njit(cache=True)(copy)
        _COMPILED[module.__name__] = types.SimpleNamespace(**{name: namespace[name] for name in names})
    return _COMPILED[module.__name__]


def is_compiled(module: types.ModuleType) -> bool:
    return module.__name__ in _COMPILED


@contextlib.contextmanager
def interpreted():
    """Around plain calls of the kernels: fixed-width integer wrap-around is meant."""
    with np.errstate(over="ignore"):
        yield


def _cache_present(module: types.ModuleType) -> bool:
    """Whether numba's cache has index files for this module: beside the
    source (__pycache__) or in the per-user cache folder numba falls back to."""
    source = module.__file__ or ""
    stem = os.path.splitext(os.path.basename(source))[0] + "."
    parent = os.path.abspath(os.path.dirname(source))
    folders = [os.path.join(parent, "__pycache__"),  # numba's per-user fallback for a read-only install:
               os.path.join(os.path.expanduser("~"), ".cache", "numba",
                            f"{os.path.basename(parent)}_{hashlib.sha1(parent.encode()).hexdigest()}")]
    if os.environ.get("NUMBA_CACHE_DIR"):
        folders.append(os.environ["NUMBA_CACHE_DIR"])
    for folder in folders:
        try:
            if any(name.startswith(stem) and name.endswith(".nbi") for name in os.listdir(folder)):
                return True
        except OSError:
            continue
    return False


def _say(message: str) -> None:
    if sys.stderr.isatty():
        print(f"pnc: {message}", file=sys.stderr, flush=True)
