"""The memory ceiling of `--max-memory`: the process's resident set (RSS).

An exploration or a simulation asks `Ceiling.reached()` between two kernel
calls (or every few thousand events) and, before it grows a big array,
`Ceiling.would_pass(extra)`: so it stops itself, with what it has found,
before the machine swaps or Python raises MemoryError.  The RSS is what the
operating system counts against a process, so the ceiling holds whatever
allocates (numpy, numba, oxidd, Python objects), not only the state store.

The probe is `resident_bytes`; tests swap it with `probed_by` to see a
tiny or huge RSS without depending on the machine they run on.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager

MIB = 1 << 20

_PAGE = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096


def resident_bytes() -> int:
    """The process's resident set now (Linux: /proc/self/statm), else its peak (getrusage)."""
    try:
        with open("/proc/self/statm", "rb") as statm:
            return int(statm.read().split()[1]) * _PAGE
    except (OSError, ValueError, IndexError):
        import resource
        import sys

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return peak if sys.platform == "darwin" else peak * 1024  # bytes on macOS, KiB elsewhere


_probe: Callable[[], int] = resident_bytes


@contextmanager
def probed_by(probe: Callable[[], int]) -> Iterator[None]:
    """Measure the RSS with `probe` (bytes) inside the block: what tests use."""
    global _probe
    before, _probe = _probe, probe
    try:
        yield
    finally:
        _probe = before


class Ceiling:
    """At most `mib` MiB resident (None: no ceiling)."""

    def __init__(self, mib: int | None):
        self.mib = mib
        self.limit = None if mib is None else mib * MIB

    def reached(self) -> bool:
        return self.limit is not None and _probe() >= self.limit

    def would_pass(self, extra: int) -> bool:
        """Whether allocating `extra` more bytes now would pass the ceiling."""
        return self.limit is not None and _probe() + extra >= self.limit

    def reason(self) -> str:
        return f"the process reached --max-memory {self.mib} MiB"
