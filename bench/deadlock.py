"""ReachabilityDeadlock on the MCC nets: EF deadlock with and without the siphon-trap argument.

    python bench/deadlock.py [--nets NAME,...] [--max-states N]

For each of the 43 MCC nets in tests/data/mcc, the formula `EF deadlock`
(the examination ReachabilityDeadlock) goes through what a user runs with
`--properties-only` and `--engine auto`, twice side by side in one process:
as it is, and with the siphon-trap argument (pnc.analysis.siphons) switched
off, the state equation's deadlock programme and the search left.  Each
answer is compared with the published one (tests/data/mcc/oracles/*-RD.out):
a wrong answer fails the run.  The table gives per net the answer, the method
that gave it and the CPU seconds of each column (each net is run once,
untimed, on a small budget first, so that no column pays its one-time
costs); the last rows the totals.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from collections import Counter
from dataclasses import replace
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pnc.analysis import siphons  # noqa: E402
from pnc.analysis.analyse import analyse_model  # noqa: E402
from pnc.frontend.pnml import read_pnml  # noqa: E402
from pnc.model.properties import Deadlock, Property  # noqa: E402

MCC = REPO / "tests" / "data" / "mcc"
WARM_UP = "NeoElection-PT-2"


def published(name: str) -> bool:
    """Whether a dead marking is reachable (the oracle's answer)."""
    return (MCC / "oracles" / f"{name}-RD.out").read_text().split()[-3] == "TRUE"


def run(name: str, with_siphons: bool, max_states: int):
    """The answer and method of EF deadlock on `name`, and the CPU seconds."""
    proof = siphons.deadlock_free
    if not with_siphons:
        siphons.deadlock_free = lambda net: False
    try:
        start = time.process_time()  # CPU: the machine is shared
        model = read_pnml(MCC / f"{name}.pnml")
        model = replace(model, properties=(Property("ReachabilityDeadlock", "EF", Deadlock(), semantics="untimed"),))
        (result,) = analyse_model(model, properties_only=True, max_states=max_states).results
        (answer,) = result.properties
        return answer, time.process_time() - start
    finally:
        siphons.deadlock_free = proof


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nets", default="", help="comma-separated model names (default: all 43)")
    parser.add_argument("--max-states", type=int, default=5_000_000)
    args = parser.parse_args(argv)
    names = [r["model_name"] for r in csv.DictReader((MCC / "EXPECTED.tsv").open(), delimiter="\t")]
    if args.nets:
        names = [n for n in names if n in set(args.nets.split(","))]
    columns = {"with siphons and traps": True, "without": False}
    totals = {label: Counter() for label in columns}
    run(WARM_UP, True, args.max_states)  # the one-time imports (scipy, the cached kernels), untimed
    print(f"{'net':<36} {'published':>9} | " + " | ".join(f"{label:^40}" for label in columns))
    failed = False
    for name in names:
        expected, cells = published(name), []
        run(name, False, min(args.max_states, 10_000))  # this net's one-time costs (kernels for its layout), untimed
        for label, with_siphons in columns.items():
            answer, seconds = run(name, with_siphons, args.max_states)
            wrong = answer.value is not None and answer.value != expected
            failed |= wrong
            totals[label].update(answered=answer.value is not None, wrong=wrong, seconds=seconds,
                                 **{f"by {(answer.method or '?').split(',')[0]}": 1})
            value = {True: "true", False: "false", None: "unknown"}[answer.value]
            cells.append(f"{value + (' WRONG' if wrong else ''):<8} {seconds:>6.2f} s  {answer.method or '':<20}")
        print(f"{name:<36} {str(expected).lower():>9} | " + " | ".join(cells), flush=True)
    print()
    for label, total in totals.items():
        methods = ", ".join(f"{k[3:]} {v}" for k, v in sorted(total.items()) if k.startswith("by "))
        print(f"{label}: {total['answered']}/{len(names)} answered, {total['wrong']} wrong, "
              f"{total['seconds']:.1f} s CPU; answered by {methods}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
