"""What a generated C header costs on a Cortex-M3: flash and RAM of the
controller object alone, measured with the cross compiler when it is there."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def footprint(header: Path, base: str) -> tuple[int, int] | None:
    """(flash, RAM) bytes of the controller object alone for a Cortex-M3, if
    arm-none-eabi-gcc and arm-none-eabi-size are installed."""
    gcc, size = shutil.which("arm-none-eabi-gcc"), shutil.which("arm-none-eabi-size")
    if not gcc or not size:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        source = Path(tmp) / "controller.c"
        # one state instance, so RAM counts what a firmware really needs
        source.write_text(f'#define {base.upper()}_IMPLEMENTATION\n#include "{header.resolve()}"\n'
                          f'{base}_state {base}_footprint_state;\n', encoding="utf-8")
        obj = Path(tmp) / "controller.o"
        built = subprocess.run([gcc, "-mcpu=cortex-m3", "-mthumb", "-Os", "-std=c99", "-ffreestanding",
                                "-c", str(source), "-o", str(obj)], capture_output=True, text=True)
        if built.returncode != 0:
            print(built.stderr, file=sys.stderr)
            return None
        out = subprocess.run([size, str(obj)], capture_output=True, text=True, check=True).stdout
    text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
    return text + data, data + bss
