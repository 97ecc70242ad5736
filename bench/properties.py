"""The Model Checking Contest's formulas: how many pnc answers, and whether right.

    python bench/properties.py [--quick] [--small-budget 10000] [--nets NAME,...]
    python bench/properties.py --large     # the seven nets of tests/data/mcc/large (1.2e7 to 7.2e23 states)

For each of the 43 MCC nets in tests/data/mcc, its 48 formulas
(ReachabilityCardinality, ReachabilityFireability, UpperBounds: 16 each) go
through what a user runs,

    pnc analyse NET.pnml --properties RC.xml --properties RF.xml --properties UB.xml --properties-only

twice side by side: with the default budget and `--engine auto`, and with
`--engine explicit --max-states N` (the small budget), where the explorer
stops long before the big nets are done and every formula it cannot decide
must say "unknown" instead of guessing. Each answer is compared with the
published one (tests/data/mcc/oracles). The table gives, per net and budget,
the formulas answered, how many of those are wrong (must be 0), the methods
that answered (structural, explicit, symbolic, ...) and the CPU seconds; the last
rows give the totals and the share answered (issue 12's target: every answer
right, >= 95 % answered). `--quick`: only the nets with at most 100,000 states.
`--large`: the nets beyond explicit reach, whose formulas the symbolic engine
answers (their published answers are in tests/data/mcc/large/oracles).
`--without-reductions`: a third column, the default budget on the nets as they
are (no structural reductions, pnc.analysis.reduce), for before/after in one
run, with the ratio of CPU seconds with / without per net and over all nets
(each net is run once untimed first, so that no column pays its one-time costs);
"redu" counts the answers found on a reduced net (besides their method).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pnc.analysis.analyse import analyse_model  # noqa: E402
from pnc.frontend.mcc import attach_properties  # noqa: E402
from pnc.frontend.pnml import read_pnml  # noqa: E402

MCC = REPO / "tests" / "data" / "mcc"
EXAMINATIONS = {"RC": "ReachabilityCardinality", "RF": "ReachabilityFireability", "UB": "UpperBounds"}
QUICK_STATES = 100_000
WARM_UP = "NeoElection-PT-2"


def published(folder: Path, name: str) -> dict:
    """Formula id -> the oracle's answer (True/False or an int)."""
    answers = {}
    for short in EXAMINATIONS:
        for line in (folder / "oracles" / f"{name}-{short}.out").read_text().splitlines():
            if line.startswith("FORMULA "):
                _, ident, value, *_ = line.split()
                answers[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return answers


def run(path: Path, name: str, **options) -> tuple[list, float]:
    """`pnc analyse path --properties ... --properties-only` in this process."""
    files = [str(path.parent / "properties" / name / f"{examination}.xml") for examination in EXAMINATIONS.values()]
    start = time.process_time()  # CPU: the machine is shared
    model = attach_properties(read_pnml(path), path, files)
    (result,) = analyse_model(model, properties_only=True, **options).results
    return list(result.properties), time.process_time() - start


def score(results: list, answers: dict) -> dict:
    answered = [r for r in results if r.value is not None]
    wrong = [r.id for r in answered if r.value != answers[r.id]]
    methods = Counter((r.method or "?").split(",")[0] for r in answered)
    methods.update("reduced" for r in answered if r.reduction)  # how many ran on a reduced net
    return {"asked": len(results), "answered": len(answered), "wrong": wrong, "methods": methods}


def _count(text: str) -> str:
    value = float(text)
    return f"{int(value):,}" if value < 1e9 else f"{value:.1e}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help=f"only nets with at most {QUICK_STATES:,} states")
    parser.add_argument("--small-budget", type=int, default=10_000, metavar="N",
                        help="--max-states of the second column (explicit engine)")
    parser.add_argument("--nets", default="", help="comma-separated model names (default: all 43)")
    parser.add_argument("--large", action="store_true", help="the nets of tests/data/mcc/large instead")
    parser.add_argument("--without-reductions", action="store_true",
                        help="a third column: the default budget without the structural reductions (before/after)")
    args = parser.parse_args(argv)
    folder = MCC / "large" if args.large else MCC
    rows = list(csv.DictReader((MCC / "EXPECTED.tsv").open(), delimiter="\t"))
    if args.large:
        index = {r["model_name"]: r for r in csv.DictReader((MCC / "ORACLE_INDEX_PT.tsv").open(), delimiter="\t")}
        rows = [dict(index[path.stem], file=path.name) for path in sorted(folder.glob("*.pnml"))
                if (folder / "properties" / path.stem).is_dir()]  # the state-space-only nets have no formulas
    if args.quick:
        rows = [r for r in rows if int(r["states"]) <= QUICK_STATES]
    if args.nets:
        chosen = set(args.nets.split(","))
        rows = [r for r in rows if r["model_name"] in chosen]
    budgets = {"default (auto)": {}, f"explicit, {args.small_budget:,} states":
               {"engine": "explicit", "max_states": args.small_budget}}
    if args.without_reductions:
        budgets["auto, no reductions"] = {"reductions": False}
    totals = {label: Counter() for label in budgets}
    print(f"{'net':<36} {'states':>9} | " + " | ".join(f"{label:^43}" for label in budgets))
    print(f"{'':<36} {'':>9} | " + " | ".join(f"{'answered':>8} {'wrong':>5} {'s':>6}  {'by':<20}"
                                                  for _ in budgets))
    failed = False
    # once untimed, a net every phase answers on (simplification, reductions, the state equation, the
    # explicit search), so that no column pays the one-time imports (scipy, the cached kernels)
    run(MCC / f"{WARM_UP}.pnml", WARM_UP)
    for row in rows:
        name, path = row["model_name"], folder / row["file"]
        answers = published(folder, name)
        cells, seconds_of = [], []
        if args.without_reductions:  # this net's one-time costs (kernels compiled for its layout) paid untimed
            run(path, name)
        for label, options in budgets.items():
            results, seconds = run(path, name, **options)
            seconds_of.append(seconds)
            got = score(results, answers)
            failed |= bool(got["wrong"]) or got["asked"] != len(answers)
            totals[label].update(asked=got["asked"], answered=got["answered"], wrong=len(got["wrong"]),
                                 seconds=seconds)
            totals[label].update({f"by {m}": n for m, n in got["methods"].items()})
            by = " ".join(f"{m[:4]}{n}" for m, n in sorted(got["methods"].items()))
            cells.append(f"{got['answered']:>5}/{got['asked']:<2} {len(got['wrong']):>5} {seconds:>6.1f}  {by:<20}")
            for ident in got["wrong"]:
                print(f"  WRONG {ident}: pnc {next(r.value for r in results if r.id == ident)}, "
                      f"published {answers[ident]}", file=sys.stderr)
        if args.without_reductions:  # after / before, CPU, this net
            cells.append(f"{seconds_of[0] / max(seconds_of[-1], 1e-3):>5.2f}x")
        print(f"{name:<36} {_count(row['states']):>9} | " + " | ".join(cells), flush=True)
    print()
    if args.without_reductions:
        after, before = totals["default (auto)"]["seconds"], totals["auto, no reductions"]["seconds"]
        print(f"with reductions / without, CPU over all nets: {after:.1f} s / {before:.1f} s = "
              f"{after / max(before, 1e-3):.2f}x")
    for label, total in totals.items():
        share = total["answered"] / total["asked"] if total["asked"] else 0.0
        methods = ", ".join(f"{k[3:]} {v}" for k, v in sorted(total.items()) if k.startswith("by "))
        print(f"{label}: {total['answered']}/{total['asked']} answered ({share:.1%}), {total['wrong']} wrong, "
              f"{total['seconds']:.0f} s; answered by {methods}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
