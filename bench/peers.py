"""pnc side by side with TAPAAL's verifypn (issue 19's table), in one run, in CPU time.

    python bench/peers.py [--verifypn PATH] [--mcc DIR] [--timeout 120] [--rows NAME,...]

Each row is one piece of work on one MCC net: a formula file (16 formulas of
ReachabilityCardinality, ReachabilityFireability or UpperBounds) or the whole
state space.  pnc runs what a user runs,

    pnc analyse NET.pnml --properties FILE.xml --properties-only --no-progress     (formulas)
    pnc analyse NET.pnml --no-progress                                            (state space)

and verifypn, where it is installed (`verifypn-linux64` on PATH or
`--verifypn`; ../shared/peers/verifypn.md builds it), runs
`verifypn-linux64 -n -x 1,...,16 NET.pnml FILE.xml` and `verifypn-linux64 -e NET.pnml`,
as the issue's table did.  Each process is measured by its own rusage (user
+ system CPU, peak memory), so the load of other processes on the machine
counts little.  The nets come from tests/data/mcc (= ../shared/conformance/mcc)
and, for the rows whose net is not there, from `--mcc DIR`, a folder of the
MCC's `INPUTS/<name>.tgz` unpacked (`<name>/model.pnml` and the formula files;
`fetch` github:yanntm/pnmcc-models-2021); rows with no net are listed as such.
Also printed: the answers pnc gave for each formula file and how many
methods answered (structural, state equation, explicit, symbolic, ...),
and with `--against TREE` the same pnc run from another source tree (e.g.
an export of the main branch before a change).  Each tree runs once on a
net of 59,049 states before the table, so the kernels' caches are warm.

`--files`: instead of the table's rows, every formula file (RC, RF, UB) of
every net in tests/data/mcc (issue 19's second target: the sum of CPU times
against verifypn's), each answer compared with the published one
(tests/data/mcc/oracles; "wrong" must stay 0 in every column), with the
sums per column at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MCC = REPO / "tests" / "data" / "mcc"

#: (net, work) of issue 19's table: RC / RF / UB a formula file, SS the state space
ROWS = [("Philosophers-PT-000010", "RC"), ("Dekker-PT-015", "RC"), ("NeoElection-PT-3", "RC"),
        ("NeoElection-PT-3", "UB"), ("HouseConstruction-PT-00005", "RC"), ("SharedMemory-PT-000010", "UB"),
        ("Kanban-PT-00005", "RF"), ("SharedMemory-PT-000010", "RF"), ("Kanban-PT-00005", "UB"),
        ("CSRepetitions-PT-02", "SS"), ("NeoElection-PT-3", "SS"), ("Kanban-PT-00005", "SS")]
FILES = {"RC": "ReachabilityCardinality", "RF": "ReachabilityFireability", "UB": "UpperBounds"}


def locate(name: str, mcc: Path | None) -> tuple[Path, Path] | None:
    """(model.pnml, folder of its formula files), or None when the net is nowhere."""
    if (MCC / f"{name}.pnml").exists():
        return MCC / f"{name}.pnml", MCC / "properties" / name
    if mcc is not None and (mcc / name / "model.pnml").exists():
        return mcc / name / "model.pnml", mcc / name
    return None


def measure(argv: list[str], timeout: float, tree: Path = REPO) -> dict:
    """CPU seconds (None when killed at `timeout` wall seconds), peak MiB,
    exit status and stdout of one process, from its own rusage (wait4; never
    Popen.wait, which would reap the child and lose it)."""
    with tempfile.TemporaryFile() as out:
        env = dict(os.environ, PYTHONPATH=str(tree))
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # an installed pnc has its bytecode
        child = subprocess.Popen(argv, cwd=tree, stdout=out, stderr=subprocess.DEVNULL, env=env)
        timer = threading.Timer(timeout, lambda: os.kill(child.pid, signal.SIGKILL))
        timer.start()
        _, status, usage = os.wait4(child.pid, 0)
        timer.cancel()
        child.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        text = out.read().decode(errors="replace")
    killed = child.returncode < 0
    return {"cpu": None if killed else usage.ru_utime + usage.ru_stime, "mib": usage.ru_maxrss / 1024,
            "status": child.returncode, "stdout": text}


def published(name: str, work: str) -> dict:
    """Formula id -> the published answer (True/False or an int); {} when none is here."""
    oracle = MCC / "oracles" / f"{name}-{work}.out"
    answers = {}
    for line in oracle.read_text().splitlines() if oracle.exists() else ():
        if line.startswith("FORMULA "):
            _, ident, value, *_ = line.split()
            answers[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return answers


def wrong(got: dict, name: str, work: str) -> int:
    """How many of pnc's answers differ from the published ones."""
    expected = published(name, work)
    return sum(ident in expected and value is not None and value != expected[ident]
               for ident, value in got.get("values", {}).items())


def run_pnc(pnml: Path, folder: Path, work: str, timeout: float, tree: Path = REPO) -> dict:
    argv = [sys.executable, "-m", "pnc", "analyse", str(pnml), "--no-progress"]
    if work != "SS":
        argv += ["--properties", str(folder / f"{FILES[work]}.xml"), "--properties-only", "--format", "json"]
    got = measure(argv, timeout, tree)
    if work != "SS" and got["cpu"] is not None and got["status"] in (0, 1):
        properties = json.loads(got["stdout"])["results"][0]["properties"]
        got["answered"] = sum(p["value"] is not None for p in properties)
        got["asked"] = len(properties)
        got["values"] = {p["id"]: p["value"] for p in properties}
        methods: dict[str, int] = {}
        for p in properties:
            if p["value"] is not None:
                methods[p["method"]] = methods.get(p["method"], 0) + 1
        got["methods"] = methods
    return got


def run_verifypn(binary: str, pnml: Path, folder: Path, work: str, timeout: float) -> dict:
    if work == "SS":
        argv = [binary, "-e", str(pnml)]
    else:
        argv = [binary, "-n", "-x", ",".join(str(i) for i in range(1, 17)), str(pnml),
                str(folder / f"{FILES[work]}.xml")]
    got = measure(argv, timeout)
    got["answered"] = got["stdout"].count("FORMULA ")
    return got


def _seconds(got: dict | None) -> str:
    if got is None:
        return "—"
    return "timeout" if got["cpu"] is None else f"{got['cpu']:.2f}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--verifypn", default=shutil.which("verifypn-linux64"),
                        help="the verifypn binary (default: verifypn-linux64 on PATH)")
    parser.add_argument("--mcc", type=Path, help="unpacked MCC INPUTS for the nets not in tests/data/mcc")
    parser.add_argument("--timeout", type=float, default=120.0, help="wall seconds per process")
    parser.add_argument("--rows", default="", help="only these nets (comma-separated)")
    parser.add_argument("--against", type=Path, metavar="TREE",
                        help="also run pnc from another source tree (e.g. the main branch): a 'before' column")
    parser.add_argument("--files", action="store_true",
                        help="every formula file of the nets in tests/data/mcc, answers checked, with sums")
    args = parser.parse_args(argv)
    rows = [r for r in ROWS if not args.rows or r[0] in args.rows.split(",")]
    for tree in [REPO] + ([args.against.resolve()] if args.against else []):  # compile/load the kernels once
        measure([sys.executable, "-m", "pnc", "analyse", str(MCC / "Philosophers-PT-000010.pnml"), "--no-progress"],
                args.timeout * 4, tree)
    if args.files:
        return files_table(args)
    print(f"{'work':<32} {'verifypn s':>10} {'pnc s':>8} {'pnc/vpn':>8} {'pnc MiB':>8} {'answered':>9} "
          + (f"{'before s':>9} {'MiB':>5} " if args.against else "") + " by")
    for name, work in rows:
        where = locate(name, args.mcc)
        label = f"{work} {name}"
        if where is None:
            print(f"{label:<32} {'(net not here: --mcc DIR)':>40}")
            continue
        pnml, folder = where
        theirs = run_verifypn(args.verifypn, pnml, folder, work, args.timeout) if args.verifypn else None
        mine = run_pnc(pnml, folder, work, args.timeout)
        ratio = "—"
        if theirs is not None and theirs["cpu"] and mine["cpu"] is not None:
            ratio = f"{mine['cpu'] / theirs['cpu']:.1f}x"
        answered = f"{mine['answered']}/{mine['asked']}" if "asked" in mine else ""
        by = ", ".join(f"{m} {n}" for m, n in sorted(mine.get("methods", {}).items()))
        before = ""
        if args.against:
            old = run_pnc(pnml, folder, work, args.timeout, args.against.resolve())
            before = f"{_seconds(old):>9} {old['mib']:>5.0f} "
        print(f"{label:<32} {_seconds(theirs):>10} {_seconds(mine):>8} {ratio:>8} {mine['mib']:>8.0f} "
              f"{answered:>9} {before} {by}", flush=True)
    if not args.verifypn:
        print("(verifypn not installed: pass --verifypn PATH or put verifypn-linux64 on PATH; "
              "../shared/peers/verifypn.md builds it)")
    return 0


def files_table(args) -> int:
    """--files: one row per net and formula file, then the sums of each column."""
    trees = {"pnc": REPO} | ({"before": args.against.resolve()} if args.against else {})
    names = sorted(p.stem for p in MCC.glob("*.pnml") if not args.rows or p.stem in args.rows.split(","))
    totals = {column: [0.0, 0, 0, 0] for column in [*(["verifypn"] if args.verifypn else []), *trees]}
    print(f"{'work':<44} " + " ".join(f"{c + ' s':>10} {'wrong':>5}" for c in totals) + "  by (pnc)")
    for name in names:
        for work in FILES:
            pnml, folder = locate(name, None)
            got = {c: run_pnc(pnml, folder, work, args.timeout, tree) for c, tree in trees.items()}
            if args.verifypn:
                got = {"verifypn": run_verifypn(args.verifypn, pnml, folder, work, args.timeout)} | got
            cells = []
            for column, found in got.items():
                bad = 0 if column == "verifypn" else wrong(found, name, work)
                total = totals[column]
                total[0] += found["cpu"] or 0.0
                total[1] += found["cpu"] is None
                total[2] += bad
                total[3] += found.get("answered", 0)
                cells.append(f"{_seconds(found):>10} {bad:>5}")
            by = ", ".join(f"{m} {n}" for m, n in sorted(got["pnc"].get("methods", {}).items()))
            print(f"{work + ' ' + name:<44} " + " ".join(cells) + f"  {by}", flush=True)
    for column, (cpu, killed, bad, answered) in totals.items():
        print(f"sum {column}: {cpu:.1f} s CPU, {answered} answered, {bad} wrong, {killed} killed at the timeout")
    return 0


if __name__ == "__main__":
    sys.exit(main())
