"""What a command costs before it does anything: CPU time and peak memory of
`pnc check` and `pnc analyse` on a small net, against a bare `python -c pass`.

    python bench/startup.py [--runs 5] [--net models/examples/mutex.pn] [--python PATH] [--against TREE] [--naive]

Each command runs `--runs` times as a fresh process (the kernels' caches warm
from the first run on, which is the "warm install" of the targets); the table
gives the least CPU time (user + system, from the children's rusage: the load
of the other processes on the machine inflates wall time, not this) and the
peak resident memory, and the ratio to the bare interpreter.  With --against,
the two trees' runs alternate, so a drift of the load weighs on both alike.  Targets
(issue 19): check <= 2x, analyse <= 3x, memory <= 100 MiB.  Two anchors are
measured: the interpreter itself (`--python`, the strict one the ratios use),
and `python3 -c pass` as the shell finds `python3` on PATH, which under pyenv
is a shim script that starts a shell and costs several times the interpreter
(the issue's "0.13 s CPU here" is that one); the last lines say which target
is met against which anchor.  The first-ever run's cost is not measured
here; `pnc analyse` says when it compiles kernels for the first time.

`--naive` adds issue 19's whole-process target: `pnc analyse` on the MCC net
ResAllocation-PT-R003C010 (823,552 markings), CPU time as above, against the
naive Python BFS of bench/reachability.py run once in this process (its CPU
time: some 30 s), target >= 30x.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGETS = {"check": 2.0, "analyse": 3.0}
MEMORY_TARGET_MIB = 100
WHOLE_NET = Path("tests/data/mcc/ResAllocation-PT-R003C010.pnml")
WHOLE_TARGET = 30.0


def measure(argv: list[str], runs: int, tree: Path = REPO) -> tuple[float, float]:
    """Least CPU seconds and largest peak memory (MiB) over `runs` fresh processes
    (each child's own rusage, from wait4)."""
    return measure_side_by_side(argv, runs, [tree])[0]


def measure_side_by_side(argv: list[str], runs: int, trees: list[Path]) -> list[tuple[float, float]]:
    """`measure` for each tree, their runs taken in turn (one of each tree, `runs` times), so that a
    change of the machine's load in the meantime weighs on every tree alike."""
    best, peak = [float("inf")] * len(trees), [0.0] * len(trees)
    for _ in range(runs):
        for i, tree in enumerate(trees):
            cpu, memory = run_once(argv, tree)
            best[i], peak[i] = min(best[i], cpu), max(peak[i], memory)
    return list(zip(best, peak))


def run_once(argv: list[str], tree: Path) -> tuple[float, float]:
    env = dict(os.environ, PYTHONPATH=str(tree))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # a warm install has its bytecode
    child = subprocess.Popen(argv, cwd=tree, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} failed ({child.returncode}):\n{child.stderr.read().decode()}")
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024  # KiB on Linux


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--net", default="models/examples/mutex.pn")
    parser.add_argument("--python", default=sys.executable)
    parser.add_argument("--against", type=Path, metavar="TREE",
                        help="another source tree (e.g. the main branch) measured side by side")
    parser.add_argument("--naive", action="store_true",
                        help=f"also the whole `pnc analyse` of {WHOLE_NET.stem} against a naive Python BFS")
    args = parser.parse_args()
    rows = [("python -c pass", [args.python, "-c", "pass"]),
            ("pnc check", [args.python, "-m", "pnc", "check", args.net]),
            ("pnc analyse", [args.python, "-m", "pnc", "analyse", args.net])]
    on_path = shutil.which("python3")
    trees = [REPO] + ([args.against.resolve()] if args.against else [])
    for tree in trees:
        measure(rows[2][1], 1, tree)  # warm the kernels' and the parser's caches (not counted)
    print(f"{'command':<16} " + " ".join(f"{'CPU s':>7} {'ratio':>6} {'MiB':>6}" for _ in trees)
          + f" {'target':>7}" + ("   (columns: this tree, then --against)" if args.against else ""))
    cpu_of: dict[str, list[float]] = {}
    for label, argv in rows:
        cells = []
        for cpu, peak in measure_side_by_side(argv, args.runs, trees):
            cpu_of.setdefault(label, []).append(cpu)
            cells.append(f"{cpu:7.3f} {cpu / cpu_of['python -c pass'][0]:6.1f} {peak:6.1f}")
        target = TARGETS.get(label.split()[-1])
        print(f"{label:<16} " + " ".join(cells) + f" {f'<= {target:.0f}x' if target else '':>7}")
    shim = measure([on_path, "-c", "pass"], args.runs)[0] if on_path else None
    print(f"(net: {args.net}; least of {args.runs} runs; memory target <= {MEMORY_TARGET_MIB} MiB; "
          f"ratios to the interpreter {args.python})")
    print_anchors(cpu_of, shim, on_path)
    if args.naive:
        whole_against_naive(args.python, trees, args.runs)


def print_anchors(cpu_of: dict[str, list[float]], shim: float | None, on_path: str | None) -> None:
    """This tree's check and analyse against each anchor: the interpreter, and `python3` as PATH finds it."""
    anchors = [("the interpreter (python -c pass)", cpu_of["python -c pass"][0])]
    if shim is not None:
        anchors.append((f"`python3 -c pass` on PATH ({on_path})", shim))
    for name, anchor in anchors:
        verdicts = [f"pnc {command} {cpu_of[f'pnc {command}'][0] / anchor:.1f}x "
                    f"({'met' if cpu_of[f'pnc {command}'][0] <= target * anchor else 'missed'}: <= {target:.0f}x)"
                    for command, target in TARGETS.items()]
        print(f"against {name}, {anchor:.3f} s CPU: " + "; ".join(verdicts))


def whole_against_naive(python: str, trees: list[Path], runs: int) -> None:
    """The whole `pnc analyse` of WHOLE_NET in each tree (least CPU of `runs`) against the naive BFS."""
    import time

    sys.path.insert(0, str(REPO / "bench"))
    sys.path.insert(0, str(REPO))
    from reachability import naive_bfs

    from pnc.frontend.pnml import read_pnml
    from pnc.model.net import net_of

    argv = [python, "-m", "pnc", "analyse", str(REPO / WHOLE_NET), "--no-progress", "--format", "json"]
    for tree in trees:
        measure(argv, 1, tree)  # the kernels' caches, as above
    cells = measure_side_by_side(argv, runs, trees)
    started = time.process_time()
    naive = naive_bfs(net_of(read_pnml(REPO / WHOLE_NET)))
    naive_cpu = time.process_time() - started
    print(f"\nwhole `pnc analyse` {WHOLE_NET.stem} ({naive['states']:,} markings), against a naive Python BFS "
          f"({naive_cpu:.2f} s CPU):")
    print(f"{'':<16} " + " ".join(f"{'CPU s':>7} {'ratio':>6} {'MiB':>6}" for _ in trees) + f" {'target':>7}")
    print(f"{'pnc analyse':<16} " + " ".join(f"{cpu:7.3f} {naive_cpu / cpu:5.1f}x {peak:6.1f}" for cpu, peak in cells)
          + f" {f'>= {WHOLE_TARGET:.0f}x':>7}")


if __name__ == "__main__":
    main()
