"""What a generated C header costs on the embedded targets: flash and RAM of
the controller object alone and the size of one state, measured with each
target's cross compiler when it is installed (`pnc compile` prints them).
The targets are the registry's (`pnc.backends.targets.TARGETS`)."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from pnc.backends.targets import TARGETS, Target
#: the options measured: everything, and the lean build
OPTIONS = (("trace", ()), ("lean", ("-DPNC_TRACE=0", "-DPNC_CALLBACKS=0")))


@dataclass(frozen=True)
class Footprint:
    target: str
    options: str       # "trace" (the defaults) or "lean" (-DPNC_TRACE=0 -DPNC_CALLBACKS=0)
    flash: int         # text + data of the controller object
    state: int         # sizeof(<base>_state) on the target
    queues: int = 0    # the part of the state that is the token queues (<BASE>_QUEUE_BYTES)


def footprints(header: Path, base: str) -> list[Footprint]:
    """Every installed target, with and without the trace."""
    found = []
    for target in TARGETS:
        if not shutil.which(target.compiler) or not shutil.which(target.size):
            continue
        for options, defines in OPTIONS:
            measured = _measure(target, header, base, defines)
            if measured is not None:
                found.append(Footprint(target.name, options, *measured))
    return found


def _measure(target: Target, header: Path, base: str, defines: tuple[str, ...]) -> tuple[int, int, int] | None:
    with tempfile.TemporaryDirectory() as tmp:
        source = Path(tmp) / "controller.c"
        source.write_text(f'#define {base.upper()}_IMPLEMENTATION\n#include "{header.resolve()}"\n', encoding="utf-8")
        probe = Path(tmp) / "state.c"
        # sizeof as the size of an array (read from the object's symbol table): no target run needed
        probe.write_text(f'#include "{header.resolve()}"\nchar {base}_state_size[sizeof({base}_state)];\n',
                         encoding="utf-8")
        queues = Path(tmp) / "queues.c"
        queues.write_text(f'#include "{header.resolve()}"\nchar {base}_queue_size[{base.upper()}_QUEUE_BYTES + 1u];\n',
                          encoding="utf-8")
        sizes = []
        for path in (source, probe, queues):
            obj = path.with_suffix(".o")
            built = subprocess.run([target.compiler, *target.flags, "-std=c99", "-fno-common", *defines, "-c",
                                    str(path), "-o", str(obj)], capture_output=True, text=True)
            if built.returncode != 0:
                return None
            out = subprocess.run([target.size, str(obj)], capture_output=True, text=True, check=True).stdout
            text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
            sizes.append((text + data, data + bss))
    return sizes[0][0], sizes[1][1], sizes[2][1] - 1


def describe(found: list[Footprint], header_name: str) -> list[str]:
    lines = []
    for target in dict.fromkeys(f.target for f in found):
        parts = {f.options: f for f in found if f.target == target}
        text = ", ".join(f"{'with the trace' if name == 'trace' else 'lean (-DPNC_TRACE=0 -DPNC_CALLBACKS=0)'}: "
                         f"flash {f.flash} B, state {f.state} B" + (f" ({f.queues} B of it the token queues)"
                                                                     if f.queues else "")
                         for name, f in parts.items())
        lines.append(f"{target} controller object ({header_name}, -Os): {text}")
    return lines
