"""The symbolic engine's saturation side by side with its chaining and the explicit engine, in CPU time.

    python bench/saturation.py --mirror GITDIR [--timeout 60] [--rows NAME,...] [--methods ...]
    python bench/saturation.py --mcc DIR ...          # DIR/<name>/model.pnml, the MCC INPUTS unpacked
    python bench/saturation.py --conformance ...      # the 43 nets of tests/data/mcc instead
    python bench/saturation.py --rows A,B ...         # these nets (tests/data/mcc, its large/, or the mirror)

Issue 19's target: held-out MCC nets with more than 2 M reachable markings,
the StateSpace examination (states, firings, max tokens in a place, max
token sum; and the deadlock verdict) within 60 s each, for at least 8 of 12.
The twelve (HELD_OUT) are not in tests/data/mcc: the four families the issue
names (HouseConstruction, SwimmingPool, ERK, TokenRing; their smallest
instance above 2 M markings), then every net docs/analysis.md recorded the
symbolic engine as not finishing before saturation (HouseConstruction-PT-00050,
SwimmingPool-PT-04, FMS-PT-00020, and the five of the wider run of
tests/data/mcc/large/README.md).  They come from the MCC models,
yanntm/pnmcc-models-2021 (`fetch` it; `--mirror` is its git directory, read
with `git show gh-pages:INPUTS/<name>.tgz`, nothing is written to the repo),
and their published values from tests/data/mcc/ORACLE_INDEX_PT.tsv.

Each (net, method) is one process (`--worker`), measured by its own rusage
(bench/peers.py's `measure`); it is killed after `--wall` seconds (default
4x --timeout, for a loaded machine) and counts as within the target when its
CPU time is at most --timeout and every value is the published one.  Methods:
`saturation` and `chaining` (pnc.analysis.engines.symbolic.explore's two
searches), `explicit` (the compiled BFS, up to 200 M states), `auto` (the
portfolio `pnc analyse` runs); each with at most 2 GiB.  Liveness is not asked (not part of the
examination), nor deadlock witnesses.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "bench"))

MCC = REPO / "tests" / "data" / "mcc"
HELD_OUT = ("HouseConstruction-PT-00010", "SwimmingPool-PT-02", "ERK-PT-000100", "TokenRing-PT-015",
            "HouseConstruction-PT-00050", "SwimmingPool-PT-04", "FMS-PT-00020", "Solitaire-PT-SqrNC5x5",
            "ShieldPPPs-PT-002A", "ShieldPPPt-PT-001B", "DES-PT-01a", "Sudoku-PT-AN04")
METHODS = ("saturation", "chaining", "explicit", "auto")
FACTS = ("states", "firings", "max_tokens_in_place", "max_token_sum", "deadlock")


def published() -> dict[str, dict]:
    rows = csv.DictReader((MCC / "ORACLE_INDEX_PT.tsv").open(), delimiter="\t")
    return {row["model_name"]: {fact: row[fact] for fact in FACTS} for row in rows}


def worker(method: str, pnml: str, seconds: float) -> None:
    """One exploration; its facts as JSON on stdout."""
    from pnc.analysis.engines import Budget, explore, symbolic
    from pnc.frontend.pnml import read_pnml
    from pnc.model.net import net_of

    net = net_of(read_pnml(Path(pnml)))
    options = dict(liveness=False, max_deadlocks=0)
    if method in ("saturation", "chaining"):
        found = symbolic.explore(net, Budget(max_memory_mib=2048, seconds=seconds), method=method, **options)
    else:
        found = explore(net, Budget(max_states=200_000_000, max_memory_mib=2048, seconds=seconds), method, **options)
    facts = None
    if found.complete:
        facts = dict(states=str(found.states), firings=str(found.edges),
                     max_tokens_in_place=str(max(found.bounds.values(), default=0)),
                     max_token_sum=str(found.max_token_sum), deadlock="TRUE" if found.n_deadlocks else "FALSE")
    print(json.dumps(dict(facts=facts, engine=found.engine, stop=found.stop_reason, notes=list(found.notes))))


def unpack(mirror: Path, name: str, into: Path) -> Path | None:
    """<name>'s model.pnml from the MCC models' git directory, or None."""
    blob = subprocess.run(["git", "--git-dir", str(mirror), "show", f"gh-pages:INPUTS/{name}.tgz"],
                          capture_output=True)
    if blob.returncode:
        return None
    with tarfile.open(fileobj=io.BytesIO(blob.stdout)) as archive:
        data = archive.extractfile(f"{name}/model.pnml").read()
    target = into / f"{name}.pnml"
    target.write_bytes(data)
    return target


def locate(args, name: str, scratch: Path) -> Path | None:
    for folder in (MCC, MCC / "large"):
        if (folder / f"{name}.pnml").exists():
            return folder / f"{name}.pnml"
    if args.mcc and (args.mcc / name / "model.pnml").exists():
        return args.mcc / name / "model.pnml"
    return unpack(args.mirror, name, scratch) if args.mirror else None


def cell(got: dict, want: dict, timeout: float) -> tuple[str, bool]:
    """The column's text and whether it is within the target."""
    if got["cpu"] is None:
        return "killed", False
    try:
        answer = json.loads(got["stdout"].strip().splitlines()[-1])
    except (ValueError, IndexError):
        return f"exit {got['status']}", False
    if answer["facts"] is None:
        return f"{got['cpu']:.1f} {answer['stop']}", False
    if answer["facts"] != want:
        return f"{got['cpu']:.1f} WRONG", False
    return f"{got['cpu']:.1f}", got["cpu"] <= timeout


def main(argv=None) -> int:
    if argv is None and len(sys.argv) > 1 and sys.argv[1] == "--worker":
        worker(sys.argv[2], sys.argv[3], float(sys.argv[4]))
        return 0
    from peers import measure

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mirror", type=Path, help="git directory of yanntm/pnmcc-models-2021")
    parser.add_argument("--mcc", type=Path, help="unpacked MCC INPUTS: DIR/<name>/model.pnml")
    parser.add_argument("--conformance", action="store_true", help="the 43 nets of tests/data/mcc")
    parser.add_argument("--timeout", type=float, default=60.0, help="CPU seconds a net may take (the target)")
    parser.add_argument("--wall", type=float, help="wall seconds before a process is killed (default 4x --timeout)")
    parser.add_argument("--rows", default="", help="these nets instead (comma-separated; any of the index)")
    parser.add_argument("--methods", default=",".join(METHODS), help=f"some of {','.join(METHODS)}")
    args = parser.parse_args(argv)
    wall = args.wall or 4 * args.timeout
    methods = [m for m in args.methods.split(",") if m]
    names = sorted(p.stem for p in MCC.glob("*.pnml")) if args.conformance else list(HELD_OUT)
    names = args.rows.split(",") if args.rows else names
    oracle = published()
    within = {m: 0 for m in methods}
    totals = {m: 0.0 for m in methods}
    print(f"{'net':<30} {'states':>22} " + " ".join(f"{m + ' s':>16}" for m in methods))
    with tempfile.TemporaryDirectory() as scratch:
        for name in names:
            pnml = locate(args, name, Path(scratch))
            if pnml is None:
                print(f"{name:<30} (net not here: --mirror GITDIR or --mcc DIR)")
                continue
            cells = []
            for method in methods:
                got = measure([sys.executable, str(Path(__file__).resolve()), "--worker", method, str(pnml),
                               str(wall)], wall)
                text, ok = cell(got, oracle[name], args.timeout)
                within[method] += ok
                totals[method] += got["cpu"] if got["cpu"] is not None else wall
                cells.append(text)
            print(f"{name:<30} {oracle[name]['states']:>22} " + " ".join(f"{c:>16}" for c in cells), flush=True)
    print(f"{'within ' + str(int(args.timeout)) + ' s, exact':<53} "
          + " ".join(f"{str(within[m]) + '/' + str(len(names)):>16}" for m in methods))
    print(f"{'CPU s (a killed run counts --wall)':<53} " + " ".join(f"{totals[m]:>16.1f}" for m in methods))
    return 0


if __name__ == "__main__":
    sys.exit(main())
