"""The symbolic engine's work units against CPU seconds: the rate behind auto's work budgets.

    python bench/work.py [--rows NAME,...] [--methods saturation,chaining] [--liveness] [--work N]

`pnc analyse --engine auto` gives the symbolic engine budgets of *work*
(pnc.analysis.engines.base.Meter: the decision-diagram nodes each image reads,
and every node, union and image the saturation creates), never of time, so
that which engine answers, its witnesses and whether the answer is complete
do not depend on the machine's speed or load.  The budgets are multiples of
`engines.WORK_PER_SECOND`, the work that weighs about one CPU second; this
script measures that rate, net by net, so that the constant can be checked
(and set again on another machine).  Each (net, method) runs in this
process, timed by its own CPU clock (`time.process_time`); nets are the
conformance nets of tests/data/mcc and its large/ by name.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

MCC = REPO / "tests" / "data" / "mcc"
ROWS = ("Kanban-PT-00005", "FMS-PT-00010", "Philosophers-PT-000050", "Dekker-PT-020", "ResAllocation-PT-R003C010",
        "NeoElection-PT-3", "TokenRing-PT-010", "SwimmingPool-PT-01", "ERK-PT-000010", "Referendum-PT-0020",
        "CircularTrains-PT-048", "RwMutex-PT-r0010w0010")


def net_named(name: str):
    from pnc.frontend.pnml import read_pnml
    from pnc.model.net import net_of

    for folder in (MCC, MCC / "large"):
        if (folder / f"{name}.pnml").exists():
            return net_of(read_pnml(folder / f"{name}.pnml"))
    raise SystemExit(f"bench/work.py: no net {name} in tests/data/mcc or its large/")


def main(argv=None) -> int:
    from pnc.analysis.engines import WORK_PER_SECOND, Budget, symbolic

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", default=",".join(ROWS))
    parser.add_argument("--methods", default="saturation,chaining")
    parser.add_argument("--liveness", action="store_true", help="also the liveness search (BDD chaining)")
    parser.add_argument("--work", type=int, default=60 * WORK_PER_SECOND, help="each run's work budget")
    args = parser.parse_args(argv)
    print(f"{'net':<28} {'method':<11} {'done':<5} {'work':>14} {'CPU s':>8} {'work/s':>12}")
    rates = []
    for name in args.rows.split(","):
        net = net_named(name)
        for method in args.methods.split(","):
            started = time.process_time()
            found = symbolic.explore(net, Budget(work=args.work), method=method, liveness=args.liveness,
                                     max_deadlocks=0)
            cpu = time.process_time() - started
            rate = found.work / cpu if cpu > 0 else 0.0
            if found.work and cpu >= 0.05:
                rates.append(rate)
            done = "yes" if found.complete else found.stop_reason
            print(f"{name:<28} {method:<11} {done:<5} {found.work:>14,} {cpu:>8.2f} {rate:>12,.0f}", flush=True)
    if rates:
        rates.sort()
        print(f"work per CPU second: median {rates[len(rates) // 2]:,.0f}, range {rates[0]:,.0f}-{rates[-1]:,.0f} "
              f"over {len(rates)} runs (engines.WORK_PER_SECOND = {WORK_PER_SECOND:,})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
