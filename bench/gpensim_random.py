"""pnc's random draws against GPenSIM's, in distribution: mean firing counts over replications.

A GPenSIM model with random numbers (random firing times, a random guard) cannot match GPenSIM
firing by firing: GPenSIM draws from Octave's (or MATLAB's) Mersenne Twister, pnc from its own
seeded stream (docs/semantics.md, "Random draws").  What must match is the distribution: this
script runs the model R times under GPenSIM 10 in GNU Octave (each run its own Octave stream) and
S times under `pnc simulate --seed 0..S-1`, and prints, per transition, the mean number of
completed firings of each with its standard error, and their difference in standard errors.

    python bench/gpensim_random.py --gpensim DIR [--runs 40] [--seeds 400] [MODEL]
    python bench/gpensim_random.py --counts FILE ...   # GPenSIM's counts recorded before

DIR is a GPenSIM 10 folder (fetched, never committed: e.g. the copy inside the fastfood coursework
repository of bench/gpensim_score.py).  Octave without its statistics package lacks unifrnd,
exprnd and normrnd; bench/octave/ has stand-ins with MATLAB's meaning, from rand and randn.
"""

from __future__ import annotations

import argparse
import math
import re
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DEFAULT_MODEL = REPO / "tests" / "data" / "gpensim_random" / "random_times"
MSF = "msf_random"


def gpensim_counts(gpensim: Path, model: Path, runs: int) -> list[dict[str, int]]:
    script = (f"addpath(genpath('{gpensim}')); addpath('{HERE / 'octave'}'); cd('{model}'); "
              f"count_firings('{MSF}', {runs})")
    run = subprocess.run(["octave-cli", "--no-gui", "--norc", "-q", "--eval", script], capture_output=True,
                         text=True, timeout=60 * runs + 120)
    return parse_counts(run.stdout)


def parse_counts(text: str) -> list[dict[str, int]]:
    rows = []
    for line in text.splitlines():
        pairs = re.findall(r"(\w+)=(\d+)", line)
        if pairs:
            rows.append({name: int(n) for name, n in pairs})
    return rows


def pnc_counts(model: Path, seeds: int) -> list[dict[str, int]]:
    sys.path.insert(0, str(REPO))
    import pnc
    from pnc.pipeline import simulate

    loaded = pnc.load(str(model)).model
    rows = []
    for seed in range(seeds):
        counts = {t.name: 0 for t in loaded.transitions}
        for event in simulate(loaded, seed=seed).events:
            if event.kind == "complete":
                counts[event.transition] += 1
        rows.append(counts)
    return rows


def mean_and_error(values: list[int]) -> tuple[float, float]:
    mean = statistics.fmean(values)
    error = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return mean, error


def table(gpensim: list[dict[str, int]], ours: list[dict[str, int]]) -> str:
    lines = [f"| transition | GPenSIM 10 (Octave), {len(gpensim)} runs | pnc, {len(ours)} seeds | difference |",
             "|---|---:|---:|---:|"]
    for name in sorted(ours[0]):
        g_mean, g_error = mean_and_error([row.get(name, 0) for row in gpensim])
        p_mean, p_error = mean_and_error([row[name] for row in ours])
        spread = math.hypot(g_error, p_error)
        lines.append(f"| {name} | {g_mean:.2f} ± {g_error:.2f} | {p_mean:.2f} ± {p_error:.2f} | "
                     f"{(p_mean - g_mean) / spread if spread else 0:+.1f} se |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", type=Path, default=DEFAULT_MODEL)
    parser.add_argument("--gpensim", type=Path, help="a GPenSIM 10 folder (run under octave-cli)")
    parser.add_argument("--counts", type=Path, help="GPenSIM's counts, as count_firings.m prints them")
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--seeds", type=int, default=400)
    args = parser.parse_args(argv)
    if args.counts is not None:
        theirs = parse_counts(args.counts.read_text(encoding="utf-8"))
    elif args.gpensim is not None:
        theirs = gpensim_counts(args.gpensim.resolve(), args.model.resolve(), args.runs)
    else:
        parser.error("give --gpensim DIR or --counts FILE")
    if not theirs:
        print("GPenSIM printed no counts", file=sys.stderr)
        return 1
    print(table(theirs, pnc_counts(args.model, args.seeds)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
