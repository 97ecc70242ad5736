"""How `pnc check` scales with places no arc touches (issue 20: 20,000 of them took 95 s).

    python bench/unconnected.py [--sizes 5000,10000,20000]

Prints, per size, the CPU seconds (time.process_time, the least of three runs) of
each phase (the parse, the tree builder, validation), of the whole `load`, and of the whole `pnc
check` (the load and its warnings rendered: one per unconnected place), and the ratio to the
smallest size: a linear reader doubles when the size doubles. The target is 20,000 places in at
most 2 s.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pnc.frontend.load import load  # noqa: E402
from pnc.frontend.parse import grammar, parse_text  # noqa: E402
from pnc.frontend.validate import build_model  # noqa: E402


def model_text(places: int) -> str:
    names = ", ".join(f"p{i}" for i in range(places))
    return f"module m {{ places {names}; transitions t; arcs {{ p0 -> t; }} }}\n"


def seconds(function, repeat: int = 3) -> float:
    """CPU seconds of one call, the least of `repeat` (this process's, so other people's jobs count
    only through the caches and cores they share, which the least of three mostly leaves out)."""
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        function()
        best = min(best, time.process_time() - start)
    return best


def check(path: Path) -> None:
    """`pnc check PATH` in this process, its output thrown away."""
    import contextlib
    import io

    from pnc.cli import main as pnc_main

    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert pnc_main(["check", str(path)]) == 0


def measure(places: int, folder: Path) -> tuple[float, float, float, float, float]:
    text = model_text(places)
    path = folder / f"unconnected_{places}.pn"
    path.write_text(text)
    parse = seconds(lambda: grammar().parse(text))
    parsed = parse_text(text, str(path))
    build = seconds(lambda: parse_text(text, str(path)))
    validate = seconds(lambda: build_model([parsed]))
    whole = seconds(lambda: load(path))
    return parse, build - parse, validate, whole, seconds(lambda: check(path))


def main() -> None:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--sizes", default="5000,10000,20000")
    sizes = [int(s) for s in options.parse_args().sizes.split(",")]
    grammar()  # built once, as in a run of pnc
    print("CPU seconds")
    print("| places | lark parse | tree builder | validate | whole load | pnc check | check / smallest | "
          "size / smallest |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    with tempfile.TemporaryDirectory() as scratch:
        base = None
        for size in sizes:
            parse, build, validate, whole, checked = measure(size, Path(scratch))
            base = base or (size, checked)
            print(f"| {size:,} | {parse:.2f} s | {build:.2f} s | {validate:.2f} s | {whole:.2f} s | {checked:.2f} s | "
                  f"{checked / base[1]:.2f} | {size / base[0]:.2f} |")


if __name__ == "__main__":
    main()
