"""pnc side by side with TAPAAL's verifypn (issue 19's table), in one run, in CPU time.

    python bench/peers.py [--verifypn PATH] [--mcc DIR] [--timeout 120] [--rows NAME,...]

Each row is one piece of work on one MCC net: a formula file (16 formulas of
ReachabilityCardinality, ReachabilityFireability or UpperBounds) or the whole
state space.  pnc runs what a user runs,

    pnc analyse NET.pnml --properties FILE.xml --properties-only --no-progress     (formulas)
    pnc analyse NET.pnml --no-progress                                            (state space)

(with `--format json`, to read its answers) and verifypn, where it is
installed (`verifypn-linux64` on PATH or `--verifypn`; bench/README.md says how
to build it), runs `verifypn-linux64 -n -x 1,...,16 NET.pnml FILE.xml` and
`verifypn-linux64 -e NET.pnml`, as the issue's table did.  Each process is
measured by its own rusage (user + system CPU), so the load of other
processes on the machine counts little, and by GNU time's peak memory where
/usr/bin/time is installed.  Both tools' answers are read
(verifypn's `FORMULA id TRUE|FALSE|N` and `STATE_SPACE STATES N` lines, pnc's
JSON) and compared with each other ("agree": equal answers among the formulas
both answered) and with the published ones ("wrong", which must stay 0).

The nets come from tests/data/mcc (= ../shared/conformance/mcc) and, for the
rows whose net is not there, from `--mcc DIR`: either a folder of the MCC's
`INPUTS/<name>.tgz` unpacked (`<name>/model.pnml` and the formula files), or
the git directory that `fetch` github:yanntm/pnmcc-models-2021 gives (no work
tree), from which the nets (branch gh-pages, `INPUTS/<name>.tgz`) and their
published answers (`oracle.tar.gz`) are unpacked into a temporary folder for
the run; rows with no net are listed as such.  Also printed: how many
formulas each method of pnc answered (structural, state equation, explicit,
symbolic, ...), and with `--against TREE` the same pnc run from another source
tree (e.g. an export of the main branch before a change).  Each tree runs once
on a net of 59,049 states before the table, so the kernels' caches are warm.

`--files`: instead of the table's rows, every formula file (RC, RF, UB) of
every net in tests/data/mcc (issue 19's second target: the sum of CPU times
against verifypn's), each answer compared with the published one
(tests/data/mcc/oracles; "wrong" must stay 0 in every column) and pnc's with
verifypn's, with the sums per column at the end.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import threading
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MCC = REPO / "tests" / "data" / "mcc"

#: (net, work) of issue 19's table: RC / RF / UB a formula file, SS the state space
ROWS = [("Philosophers-PT-000010", "RC"), ("Dekker-PT-015", "RC"), ("NeoElection-PT-3", "RC"),
        ("NeoElection-PT-3", "UB"), ("HouseConstruction-PT-00005", "RC"), ("SharedMemory-PT-000010", "UB"),
        ("Kanban-PT-00005", "RF"), ("SharedMemory-PT-000010", "RF"), ("Kanban-PT-00005", "UB"),
        ("CSRepetitions-PT-02", "SS"), ("NeoElection-PT-3", "SS"), ("Kanban-PT-00005", "SS"),
        ("ResAllocation-PT-R020C002", "SS"), ("CSRepetitions-PT-03", "SS")]
FILES = {"RC": "ReachabilityCardinality", "RF": "ReachabilityFireability", "UB": "UpperBounds"}
#: the branch of yanntm/pnmcc-models-2021 that holds INPUTS/ and oracle.tar.gz
SNAPSHOT_BRANCH = "gh-pages"


def is_git_dir(path: Path) -> bool:
    """A git directory without a work tree (what the `fetch` tool gives)."""
    return (path / "objects").is_dir() and (path / "HEAD").is_file()


def _blob(gitdir: Path, path: str) -> bytes | None:
    """The bytes of `path` on the snapshot's branch, or None when it holds no such file."""
    run = subprocess.run(["git", "--git-dir", str(gitdir), "cat-file", "blob", f"{SNAPSHOT_BRANCH}:{path}"],
                         check=False, capture_output=True)
    return run.stdout if run.returncode == 0 else None


def unpack_snapshot(gitdir: Path, names: list[str], into: Path) -> list[str]:
    """Unpack `<name>/` (model.pnml, formula files) of each net the snapshot holds
    into `into`, with its published answers as `<name>/oracles/<name>-<work>.out`;
    the names it does not hold are returned."""
    missing = []
    for name in names:
        archive = _blob(gitdir, f"INPUTS/{name}.tgz")
        if archive is None:
            missing.append(name)
            continue
        with tarfile.open(fileobj=io.BytesIO(archive)) as tgz:
            tgz.extractall(into, filter="data")
    oracles = _blob(gitdir, "oracle.tar.gz")
    if oracles is not None:
        _unpack_oracles(oracles, names, into)
    return missing


def _unpack_oracles(archive: bytes, names: list[str], into: Path) -> None:
    """`oracle/<name>-<work>.out` of the MCC's oracle archive, for the nets unpacked into `into`."""
    wanted = {f"oracle/{name}-{work}.out": name for name in names for work in [*FILES, "SS"]}
    with tarfile.open(fileobj=io.BytesIO(archive), mode="r:gz") as tgz:
        for member in tgz:
            if member.name in wanted and (into / wanted[member.name]).is_dir():
                target = into / wanted[member.name] / "oracles" / Path(member.name).name
                target.parent.mkdir(exist_ok=True)
                target.write_bytes(tgz.extractfile(member).read())


def locate(name: str, mcc: Path | None) -> tuple[Path, Path] | None:
    """(model.pnml, folder of its formula files), or None when the net is nowhere."""
    if (MCC / f"{name}.pnml").exists():
        return MCC / f"{name}.pnml", MCC / "properties" / name
    if mcc is not None and (mcc / name / "model.pnml").exists():
        return mcc / name / "model.pnml", mcc / name
    return None


#: GNU time, for each process's own peak memory: a child of this Python starts with this process's
#: resident set as its high-water mark (Linux keeps it across exec), so rusage alone would put a
#: floor of some 30 MiB under every peak; GNU time's child is forked from a small process
GNU_TIME = Path("/usr/bin/time")


def measure(argv: list[str], timeout: float, tree: Path = REPO) -> dict:
    """CPU seconds (None when killed at `timeout` wall seconds), peak MiB
    (None when killed and GNU time is there), exit status and stdout of one
    process, from its own rusage (wait4; never Popen.wait, which would reap
    the child and lose it) and GNU time's %M where it is installed."""
    with tempfile.TemporaryFile() as out, tempfile.NamedTemporaryFile("r") as peak:
        env = dict(os.environ, PYTHONPATH=str(tree))
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # an installed pnc has its bytecode
        timed = GNU_TIME.exists()
        wrapped = [str(GNU_TIME), "-f", "%M", "-o", peak.name, *argv] if timed else argv
        child = subprocess.Popen(wrapped, cwd=tree, stdout=out, stderr=subprocess.DEVNULL, env=env,
                                 start_new_session=True)
        timer = threading.Timer(timeout, _kill_group, [child.pid])
        timer.start()
        _, status, usage = os.wait4(child.pid, 0)
        timer.cancel()
        child.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        text = out.read().decode(errors="replace")
        kib = peak.read().split()[-1:] if timed else [str(usage.ru_maxrss)]
    killed = child.returncode < 0
    return {"cpu": None if killed else usage.ru_utime + usage.ru_stime,
            "mib": int(kib[0]) / 1024 if kib and kib[0].isdigit() else None,
            "status": child.returncode, "stdout": text}


def _kill_group(pid: int) -> None:
    """SIGKILL the process and what it started (GNU time's child); it may have just ended."""
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


#: verifypn's (and the MCC oracles') answer lines: `FORMULA id TRUE|FALSE|N ...`, `STATE_SPACE STATES N ...`
ANSWER = re.compile(r"^(?:FORMULA (\S+) (TRUE|FALSE|\d+)|STATE_SPACE (STATES) (\d+))\b", re.MULTILINE)


def answers(text: str) -> dict:
    """Formula id (or "STATES") -> True/False or an int, from MCC answer lines
    (a CANNOT_COMPUTE line is no answer)."""
    found = {}
    for ident, value, states, count in ANSWER.findall(text):
        if states:
            found[states] = int(count)
        else:
            found[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return found


def published(name: str, work: str, folder: Path | None = None) -> dict:
    """The published answers of one piece of work ({} when none is here):
    tests/data/mcc/oracles, else the `oracles/` folder beside the net's formula files."""
    for oracle in [MCC / "oracles" / f"{name}-{work}.out",
                   *([folder / "oracles" / f"{name}-{work}.out"] if folder else [])]:
        if oracle.exists():
            return answers(oracle.read_text())
    return {}


def wrong(got: dict, expected: dict) -> int:
    """How many answers differ from the expected ones."""
    return sum(ident in expected and value is not None and value != expected[ident]
               for ident, value in got.get("values", {}).items())


def agreement(mine: dict, theirs: dict) -> tuple[int, int]:
    """(equal answers, formulas both answered) of two runs."""
    ours, peer = mine.get("values", {}), theirs.get("values", {})
    both = [i for i, value in ours.items() if value is not None and peer.get(i) is not None]
    return sum(ours[i] == peer[i] for i in both), len(both)


def formula_count(xml: Path) -> int:
    """How many formulas an MCC formula file holds (verifypn's -x takes their indices)."""
    return len(re.findall(r"<property>", xml.read_text(errors="replace")))


def run_pnc(pnml: Path, folder: Path, work: str, timeout: float, tree: Path = REPO) -> dict:
    argv = [sys.executable, "-m", "pnc", "analyse", str(pnml), "--no-progress", "--format", "json"]
    if work != "SS":
        argv += ["--properties", str(folder / f"{FILES[work]}.xml"), "--properties-only"]
    got = measure(argv, timeout, tree)
    got["asked"] = 1 if work == "SS" else formula_count(folder / f"{FILES[work]}.xml")
    got["answered"], got["values"] = 0, {}
    if got["cpu"] is None or got["status"] not in (0, 1):
        return got
    result = json.loads(got["stdout"])["results"][0]
    if work == "SS":
        got["values"] = {"STATES": result["states"] if result["complete"] else None}
        got["engine"] = result["engine"]
    else:
        got["values"] = {p["id"]: p["value"] for p in result["properties"]}
        methods: dict[str, int] = {}
        for p in result["properties"]:
            if p["value"] is not None:
                methods[p["method"]] = methods.get(p["method"], 0) + 1
        got["methods"] = methods
    got["answered"] = sum(v is not None for v in got["values"].values())
    return got


def run_verifypn(binary: str, pnml: Path, folder: Path, work: str, timeout: float) -> dict:
    if work == "SS":
        argv, asked = [binary, "-e", str(pnml)], 1
    else:
        xml = folder / f"{FILES[work]}.xml"
        asked = formula_count(xml)
        argv = [binary, "-n", "-x", ",".join(str(i) for i in range(1, asked + 1)), str(pnml), str(xml)]
    got = measure(argv, timeout)
    found = answers(got["stdout"])  # a killed run keeps what it printed before
    got["values"] = {k: v for k, v in found.items() if (k == "STATES") == (work == "SS")}
    got["asked"], got["answered"] = asked, len(got["values"])
    return got


def _seconds(got: dict | None) -> str:
    if got is None:
        return "—"
    return "timeout" if got["cpu"] is None else f"{got['cpu']:.2f}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--verifypn", default=shutil.which("verifypn-linux64"),
                        help="the verifypn binary (default: verifypn-linux64 on PATH)")
    parser.add_argument("--mcc", type=Path, help="the nets not in tests/data/mcc: unpacked MCC INPUTS, "
                        "or the git directory of a fetched yanntm/pnmcc-models-2021")
    parser.add_argument("--timeout", type=float, default=120.0, help="wall seconds per process")
    parser.add_argument("--rows", default="", help="only these nets (comma-separated)")
    parser.add_argument("--against", type=Path, metavar="TREE",
                        help="also run pnc from another source tree (e.g. the main branch): a 'before' column")
    parser.add_argument("--files", action="store_true",
                        help="every formula file of the nets in tests/data/mcc, answers checked, with sums")
    args = parser.parse_args(argv)
    for tree in [REPO] + ([args.against.resolve()] if args.against else []):  # compile/load the kernels once
        measure([sys.executable, "-m", "pnc", "analyse", str(MCC / "Philosophers-PT-000010.pnml"), "--no-progress"],
                args.timeout * 4, tree)
    with tempfile.TemporaryDirectory(prefix="peers-mcc-") as scratch:
        if args.mcc is not None and is_git_dir(args.mcc):
            args.mcc = _from_snapshot(args.mcc, Path(scratch))
        return files_table(args) if args.files else rows_table(args)


def _from_snapshot(gitdir: Path, scratch: Path) -> Path:
    """The folder the table's nets that are not in tests/data/mcc were unpacked into."""
    names = sorted({name for name, _ in ROWS if locate(name, None) is None})
    for name in unpack_snapshot(gitdir, names, scratch):
        print(f"(the snapshot {gitdir} has no INPUTS/{name}.tgz on {SNAPSHOT_BRANCH})")
    return scratch


def rows_table(args) -> int:
    """The issue's table: one row per (net, work), verifypn and pnc side by side."""
    rows = [r for r in ROWS if not args.rows or r[0] in args.rows.split(",")]
    print(f"{'work':<32} {'vpn s':>8} {'pnc s':>8} {'pnc/vpn':>8} {'vpn MiB':>7} {'pnc MiB':>7} {'answered':>11} "
          f"{'agree':>6} {'wrong':>5} " + (f"{'before s':>9} {'MiB':>5} " if args.against else "") + " by (pnc)")
    for name, work in rows:
        where = locate(name, args.mcc)
        label = f"{work} {name}"
        if where is None:
            print(f"{label:<32} {'(net not here: --mcc DIR)':>40}")
            continue
        pnml, folder = where
        theirs = run_verifypn(args.verifypn, pnml, folder, work, args.timeout) if args.verifypn else None
        mine = run_pnc(pnml, folder, work, args.timeout)
        before = ""
        if args.against:
            old = run_pnc(pnml, folder, work, args.timeout, args.against.resolve())
            before = f"{_seconds(old):>9} {_mib(old):>5} "
        print(f"{label:<32} {_row_cells(mine, theirs, published(name, work, folder))} {before} {_by(mine)}",
              flush=True)
    if not args.verifypn:
        print("(verifypn not installed: pass --verifypn PATH or put verifypn-linux64 on PATH; "
              "bench/README.md says how to build it)")
    return 0


def _row_cells(mine: dict, theirs: dict | None, expected: dict) -> str:
    """Seconds, ratio, memory, answered (verifypn/pnc of asked), agreement and wrong answers (verifypn/pnc)."""
    ratio, agree, answered, bad = "—", "", f"{mine['answered']}/{mine['asked']}", f"{wrong(mine, expected)}"
    if theirs is not None:
        if theirs["cpu"] and mine["cpu"] is not None:
            quotient = mine["cpu"] / theirs["cpu"]
            ratio = f"{quotient:.2f}x" if quotient < 0.1 else f"{quotient:.1f}x"
        same, both = agreement(mine, theirs)
        agree, answered = f"{same}/{both}", f"{theirs['answered']}/{answered}"
        bad = f"{wrong(theirs, expected)}/{bad}"
    return (f"{_seconds(theirs):>8} {_seconds(mine):>8} {ratio:>8} {_mib(theirs):>7} {_mib(mine):>7} "
            f"{answered:>11} {agree:>6} {bad:>5}")


def _mib(got: dict | None) -> str:
    return "—" if got is None or got["mib"] is None else f"{got['mib']:.0f}"


def _by(mine: dict) -> str:
    """What answered pnc's formulas (method: count), or the state space's engine and size."""
    if "engine" in mine:
        states = mine["values"].get("STATES")
        return f"{mine['engine']}, " + (f"{states:,} states" if states is not None else "incomplete")
    return ", ".join(f"({m}) {n}" if ", " in m else f"{m} {n}" for m, n in sorted(mine.get("methods", {}).items()))


def files_table(args) -> int:
    """--files: one row per net and formula file, then the sums of each column."""
    trees = {"pnc": REPO} | ({"before": args.against.resolve()} if args.against else {})
    names = sorted(p.stem for p in MCC.glob("*.pnml") if not args.rows or p.stem in args.rows.split(","))
    totals = {column: [0.0, 0, 0, 0] for column in [*(["verifypn"] if args.verifypn else []), *trees]}
    agreed = [0, 0]
    print(f"{'work':<44} " + " ".join(f"{c + ' s':>10} {'wrong':>5}" for c in totals)
          + (f" {'agree':>6}" if args.verifypn else "") + "  by (pnc)")
    for name in names:
        for work in FILES:
            pnml, folder = locate(name, None)
            got = {c: run_pnc(pnml, folder, work, args.timeout, tree) for c, tree in trees.items()}
            if args.verifypn:
                got = {"verifypn": run_verifypn(args.verifypn, pnml, folder, work, args.timeout)} | got
            cells = []
            for column, found in got.items():
                bad = wrong(found, published(name, work))
                for n, value in enumerate([found["cpu"] or 0.0, found["cpu"] is None, bad, found["answered"]]):
                    totals[column][n] += value
                cells.append(f"{_seconds(found):>10} {bad:>5}")
            if args.verifypn:
                same, both = agreement(got["pnc"], got["verifypn"])
                agreed[0], agreed[1] = agreed[0] + same, agreed[1] + both
                cells.append(f"{same:>3}/{both:<2}")
            print(f"{work + ' ' + name:<44} " + " ".join(cells) + f"  {_by(got['pnc'])}", flush=True)
    for column, (cpu, killed, bad, answered) in totals.items():
        print(f"sum {column}: {cpu:.1f} s CPU, {answered} answered, {bad} wrong, {killed} killed at the timeout")
    if args.verifypn:
        print(f"pnc and verifypn: {agreed[0]} equal answers of {agreed[1]} formulas both answered")
    return 0


if __name__ == "__main__":
    sys.exit(main())
