"""The migration score of real GPenSIM models: how much of their processor logic pnc translates.

Each model is a main simulation file in a public coursework repository, at a
pinned commit.  The repositories are fetched when the bench runs (never
committed): from `--mirrors DIR` (bare git directories `DIR/<owner>+<name>/repo`,
as a local mirror keeps them) or else cloned from GitHub into `--cache`.  For
each main file the script extracts the repository's tree at the commit, runs
`pnc check`'s reading of it, and prints one row: the transitions that have
processor files, translated fully, partly, not at all (docs/gpensim.md, "The
migration score"), and the total; then the main files counted apart (APART: GPenSIM itself does
not run them), each with why, and the total with them.

    python bench/gpensim_score.py --mirrors /path/to/mirrors
    python bench/gpensim_score.py --cache ~/.cache/pnc-gpensim     # clones from GitHub
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

#: (repository, commit, main file inside it): the models docs/gpensim.md's table lists
MODELS = [
    ("EvgeneDudkin/dat530", "c486117482782f9a8729dd8109c7c6ba39a70102", "main.m"),
    ("Od1nB/DiscreteProject_Dat530", "39dd41e74cc5b8af9a3bb401be7f0d8771072068", "MATLAB/main.m"),
    ("nafis4139/Discrete-Simulation-Project-in-FastFood-Optimization-using-GPenSIM",
     "74e2c8726af04f608ea3501c65997b4821eca2c9",
     "GPenSim Projects/Project 01 FastFood Modeling Using GPenSim/fastfood_case01/ff.m"),
    ("nafis4139/Discrete-Simulation-Project-in-FastFood-Optimization-using-GPenSIM",
     "74e2c8726af04f608ea3501c65997b4821eca2c9",
     "GPenSim Projects/Project 01 FastFood Modeling Using GPenSim/fastfood_case02/ff.m"),
    ("sbthepotato/DAT530-Project-22H", "2d1dc44d4e850c6ce5b1d43eea582b68a416520c", "simulation/block/block.m"),
    ("sbthepotato/DAT530-Project-22H", "2d1dc44d4e850c6ce5b1d43eea582b68a416520c",
     "simulation/wilma-block/wilmablock.m"),
    ("sbthepotato/DAT530-Project-22H", "2d1dc44d4e850c6ce5b1d43eea582b68a416520c", "simulation/wilma/wilma.m"),
    ("Carlme96/DAT530-RomssaArena", "fd1eaaf80e7e21dfa1b9463807eb212366c4d2bb", "EastStand/romssa_east_msf.m"),
    ("Carlme96/DAT530-RomssaArena", "fd1eaaf80e7e21dfa1b9463807eb212366c4d2bb", "SouthStand/romssa_south_msf.m"),
    ("Carlme96/DAT530-RomssaArena", "fd1eaaf80e7e21dfa1b9463807eb212366c4d2bb", "WestStand/romssa_west_msf.m"),
    ("rehanawan/dat530-gpensim-project", "6150aa420e06f912c0dfa937aa702151aa2b20f9", "football_MSF.m"),
    ("rehanawan/dat530-gpensim-project", "6150aa420e06f912c0dfa937aa702151aa2b20f9",
     "proposed_model/football_MSF.m"),
]

#: main files counted apart (not in the total), with why: GPenSIM 10 itself does not run them as they
#: stand, so no translation of their logic can be checked against GPenSIM (issue 17's "13th model")
APART = [
    ("rbrage/RailwayCapacityAnalysis", "d9fc3c06eb7920dfae883db7fd5c94696f040335", "RailwaySim.m",
     "GPenSIM 10 does not run it: its helpers/ folder is on no path (init_results_files, RailwaySim.m:8), "
     "and COMMON_PRE calls the two-argument request GPenSIM 10 refuses"),
]


@dataclass
class Row:
    model: str
    repo: str
    commit: str
    fully: int = 0
    partly: int = 0
    not_at_all: int = 0
    problem: str = ""

    @property
    def total(self) -> int:
        return self.fully + self.partly + self.not_at_all


def git_dir(repo: str, mirrors: Path | None, cache: Path) -> Path:
    """A git directory holding `repo`: the local mirror, or a clone made now."""
    if mirrors is not None:
        mirror = mirrors / repo.replace("/", "+") / "repo"
        if mirror.is_dir():
            return mirror
    target = cache / repo.replace("/", "+")
    if not target.is_dir():
        subprocess.run(["git", "clone", "--quiet", "--bare", f"https://github.com/{repo}.git", str(target)],
                       check=True)
    return target


#: the files a GPenSIM model reads (a mirror may leave a repository's largest files out)
MODEL_FILES = (".m", ".txt", ".csv", ".dat", ".xlsx")


def extract(git: Path, commit: str, into: Path) -> None:
    """The model files of the tree at `commit`, written under `into`."""
    listing = subprocess.run(["git", "-C", str(git), "ls-tree", "-r", "-z", commit], check=True,
                             capture_output=True).stdout.decode("utf-8", "replace")
    for entry in filter(None, listing.split("\0")):
        meta, name = entry.split("\t", 1)
        _, kind, blob = meta.split()
        if kind != "blob" or not name.lower().endswith(MODEL_FILES):
            continue
        content = subprocess.run(["git", "-C", str(git), "cat-file", "blob", blob], capture_output=True)
        if content.returncode == 0:
            target = into / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(content.stdout)


def score(main_file: Path) -> tuple[int, int, int, str]:
    from pnc.errors import PncError
    from pnc.frontend.load import load

    try:
        result = load(main_file)
    except PncError as problem:
        first = problem.diagnostics[0]
        return 0, 0, 0, f"does not import: {first.message[:70]}"
    migration = result.migration
    if migration is None:
        return 0, 0, 0, ""
    return len(migration.fully), len(migration.partly), len(migration.not_at_all), ""


def run(mirrors: Path | None, cache: Path, models=MODELS) -> list[Row]:
    rows = []
    trees: dict[tuple[str, str], Path] = {}
    with tempfile.TemporaryDirectory() as scratch:
        for repo, commit, main, *_ in models:
            if (repo, commit) not in trees:
                tree = Path(scratch) / f"{len(trees)}"
                tree.mkdir()
                extract(git_dir(repo, mirrors, cache), commit, tree)
                trees[repo, commit] = tree
            row = Row(main, repo, commit[:7])
            row.fully, row.partly, row.not_at_all, row.problem = score(trees[repo, commit] / main)
            rows.append(row)
    return rows


def _row(r: Row) -> str:
    shown = "/".join(Path(r.model).parts[-2:]) if len(r.model) > 40 else r.model
    return (f"| `{shown}` | {r.repo} @ {r.commit} | {r.total} | "
            f"{r.fully} | {r.partly} | {r.not_at_all} | {_share(r.fully, r.total)} |"
            + (f" {r.problem}" if r.problem else ""))


def _share(part: int, whole: int) -> str:
    """A percentage with one decimal: 314 of 350 is 89.7, not a rounded 90."""
    return f"{100 * part / whole:.1f}" if whole else "-"


def table(rows: list[Row], apart: list[Row] = (), reasons=()) -> str:
    lines = ["| model | repository @ commit | with processors | fully | partly | not at all | fully % |",
             "|---|---|---:|---:|---:|---:|---:|"]
    lines += [_row(r) for r in rows]
    total = [sum(getattr(r, f) for r in rows) for f in ("fully", "partly", "not_at_all")]
    n = sum(total)
    lines.append(f"| **all {len(rows)}** | | {n} | {total[0]} | {total[1]} | {total[2]} | {_share(total[0], n)} |")
    for r, why in zip(apart, reasons):
        lines.append(_row(r) + f" counted apart: {why}")
    if apart:
        whole = n + sum(r.total for r in apart)
        fully = total[0] + sum(r.fully for r in apart)
        lines.append(f"| all {len(rows) + len(apart)}, with those apart | | {whole} | {fully} | | | "
                     f"{_share(fully, whole)} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mirrors", type=Path, help="folder of bare git mirrors <owner>+<name>/repo")
    parser.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "pnc-gpensim-repos",
                        help="where repositories are cloned when no mirror holds them")
    args = parser.parse_args(argv)
    args.cache.mkdir(parents=True, exist_ok=True)
    print(table(run(args.mirrors, args.cache), run(args.mirrors, args.cache, APART), [a[3] for a in APART]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
