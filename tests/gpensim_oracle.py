"""GPenSIM itself as the oracle: models written for pnc's tests, and the traces
GPenSIM v10 recorded for them.

Each folder of tests/data/gpensim/ (and a GPenSIM fixture or example with a
trace) is a GPenSIM model (its main simulation
file is the script that calls pnstruct) with `gpensim_v10.trace`, what
`record_trace.m` printed when GPenSIM ran it.  GPenSIM's code is not in this
repository; to record the traces again, fetch GPenSIM 10 and run

    python tests/gpensim_oracle.py --record /path/to/gpensim [MODEL ...]

(GNU Octave's `octave-cli` must be on the PATH).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

ORACLE = Path(__file__).parent / "data" / "gpensim"
FIXTURES = Path(__file__).parent / "fixtures" / "gpensim"
EXAMPLES = Path(__file__).parent.parent / "models" / "examples"
TRACE = "gpensim_v10.trace"
HEADER = "# recorded by tests/gpensim_oracle.py with GPenSIM {version} under {octave}\n"


@dataclass
class OracleTrace:
    places: int = 0
    transitions: int = 0
    arcs: int = 0
    inhibitors: int = 0
    m0: dict[str, int] = field(default_factory=dict)
    ft: dict[str, float] = field(default_factory=dict)
    ip: dict[str, float] = field(default_factory=dict)
    delta_t: float = 0.0
    fires: list[tuple[float, float, str]] = field(default_factory=list)   # (start, completion, transition)
    end: float = 0.0
    marking: dict[str, int] = field(default_factory=dict)
    globals: dict[str, float] = field(default_factory=dict)
    version: str = ""


def models() -> list[Path]:
    """Every model folder with a recorded trace (the oracle models and the GPenSIM fixtures)."""
    return sorted((p for root in (ORACLE, FIXTURES, EXAMPLES) for p in root.iterdir() if (p / TRACE).exists()),
                  key=lambda p: p.name)


def main_file(model: Path) -> Path:
    scripts = [f for f in sorted(model.glob("*.m"))
               if "pnstruct(" in f.read_text(encoding="utf-8") and not f.read_text(encoding="utf-8")
               .lstrip().startswith(("function", "%%function"))]
    if len(scripts) != 1:
        raise SystemExit(f"{model}: expected one main simulation file, found {[s.name for s in scripts]}")
    return scripts[0]


def read_trace(path: Path) -> OracleTrace:
    trace = OracleTrace()
    for line in path.read_text(encoding="utf-8").splitlines():
        head, _, rest = line.partition(" ")
        words = rest.split()
        if line.startswith("# recorded"):
            trace.version = line
        elif head == "net":
            values = dict(w.split("=") for w in words)
            trace.places, trace.transitions = int(values["places"]), int(values["transitions"])
            trace.arcs, trace.inhibitors = int(values["arcs"]), int(values["inhibitors"])
        elif head == "place":
            trace.m0[words[0]] = int(words[1].split("=")[1])
        elif head == "transition":
            trace.ft[words[0]] = float(words[1].split("=")[1])
            trace.ip[words[0]] = float(words[2].split("=")[1])
        elif head == "delta_T":
            trace.delta_t = float(words[0])
        elif head == "fire":
            trace.fires.append((float(words[0]), float(words[1]), words[2]))
        elif head == "end":
            trace.end = float(words[0])
        elif head == "marking":
            trace.marking = {k: int(v) for k, v in (w.split("=") for w in words)}
        elif head == "global":
            name, value = words[0].split("=")
            trace.globals[name] = float(value)
    return trace


def oracle(model: Path) -> OracleTrace:
    return read_trace(model / TRACE)


# --------------------------------------------------------------------------
# recording (needs GPenSIM and Octave; never run by the tests)


def record(model: Path, gpensim: Path) -> str:
    msf = main_file(model)
    script = (f"warning('off', 'all'); addpath(genpath('{gpensim.resolve()}')); addpath('{ORACLE.resolve()}'); "
              f"record_trace('{model.resolve()}', '{msf.stem}');")
    run = subprocess.run(["octave-cli", "--no-gui", "--norc", "-q", "--eval", script],
                         capture_output=True, text=True, timeout=600)
    lines = run.stdout.splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith("net ")), None)
    if start is None:
        raise SystemExit(f"{model.name}: GPenSIM failed:\n{run.stdout}\n{run.stderr}")
    return HEADER.format(version=_gpensim_version(gpensim), octave=_octave_version()) + \
        "\n".join(lines[start:]) + "\n"


def _gpensim_version(gpensim: Path) -> str:
    source = next(gpensim.rglob("gpensim_ver.m")).read_text(encoding="utf-8", errors="replace")
    match = re.search(r"GPenSIM version ([\d.]+);\s*Lastupdate:\s*([^']+)'", source)
    return f"{match.group(1)} (last update {match.group(2).strip()})" if match else "unknown"


def _octave_version() -> str:
    run = subprocess.run(["octave-cli", "--version"], capture_output=True, text=True)
    return run.stdout.splitlines()[0] if run.stdout else "GNU Octave"


def _main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", metavar="GPENSIM", type=Path, required=True,
                        help="the folder holding GPenSIM 10's .m files")
    parser.add_argument("models", nargs="*", type=Path,
                        help="model folders (default: those with a trace, and every folder of tests/data/gpensim)")
    args = parser.parse_args(argv)
    chosen = args.models or sorted({*models(), *(p for p in ORACLE.iterdir() if p.is_dir())})
    for model in chosen:
        (model / TRACE).write_text(record(model, args.record), encoding="utf-8")
        print(f"recorded {model.name}")
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
