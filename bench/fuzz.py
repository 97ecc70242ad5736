"""Grammar-aware mutation fuzzing of pnc's four readers (issue 20).

    python bench/fuzz.py --count 100000 [--seed 1] [--readers dsl,gpensim,pnml,mcc] [--save DIR]
    python bench/fuzz.py --sum chunk-*.txt      # one table for the tables of several runs

Each mutant is a seed input (the example models, the GPenSIM oracle models, MCC nets and
formula files) changed at the level of its tokens: a token deleted, repeated or swapped, a
keyword or punctuation of the reader's language inserted, a number replaced by an edge value
(0, -1, 2^63, 10^400, Inf, NaN, a 5,000-digit literal), a bracketed fragment nested 300 deep,
a line duplicated, a control character or a UTF-8 BOM added.  Every mutant is read in-process
by the reader's own entry point; the outcome is one of

- accepted: it loads;
- rejected: a PncError, counted as located when its first diagnostic has a file and a line
  (a rejection without one is a failure too: its message and input are kept);
- crash: any other exception (its type and innermost pnc frame are the signature);
- hang: more than --timeout seconds (SIGALRM).

The table at the end counts them per reader; the exit status is 1 when there is a crash, a
hang or a rejection without a location, and `--save DIR` keeps each such input.  tests/test_fuzz.py runs a short run with
hypothesis choosing the seeds; a crash found here becomes a case in tests/test_hostile.py.
"""

from __future__ import annotations

import argparse
import random
import re
import signal
import sys
import tempfile
import traceback
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pnc.errors import PncError  # noqa: E402

EDGE_NUMBERS = ["0", "-1", "1e309", "9223372036854775808", "9" * 5000, "1e-300", "0.0000001", "inf", "Inf",
                "NaN", "nan", "-0", "1e400", "00000000000000000000001", "2147483648", "1.5"]
CONTROL = ["\x00", "\x1b[2J", "\r", "\t", "\u202e", "\ufeff", "\n\n", "'", '"', "\\", "$^$", "`|`"]
VOCABULARY = {
    "dsl": ["module", "places", "transitions", "arcs", "inhibitors", "ports", "in", "out", "logic", "guard",
            "on", "start", "complete", "if", "else", "then", "var", "const", "int", "fixed", "bool", "enum",
            "token", "select", "from", "where", "dynamics", "m0", "ft", "ip", "stop_at", "model", "import",
            "template", "property", "AG", "EF", "tokens", "bound", "{", "}", "(", ")", ";", ",", "->", "-o", "*",
            "+", "-", "/", "==", "=", "<", "not", "and", "or", "..", ":", "'x/../y'", "\"s\""],
    "gpensim": ["function", "end", "if", "else", "elseif", "for", "while", "switch", "case", "otherwise",
                "global", "global_info", "pnstruct", "initialdynamics", "gpensim", "addpath", "genpath",
                "dlmread", "textread", "exist", "cd", "..", "'/etc/passwd'", "{", "}", "(", ")", "[", "]", ";",
                ",", "=", "==", "~", "'", ".", ":", "+", "-", "*", "^", "/", "zeros", "cell", "ones", "repmat",
                "eval", "system", "set_of_Ps", "set_of_Ts", "set_of_As", "STOP_AT", "MAX_LOOP", "m0", "ft"],
    "pnml": ["<place id=\"x\">", "</place>", "<transition id=\"y\">", "</transition>", "<arc id=\"a\" "
             "source=\"x\" target=\"y\">", "</arc>", "<name><text>", "</text></name>", "<inscription><text>",
             "<initialMarking><text>", "</text></initialMarking>", "<page id=\"g\">", "</page>", "<!--", "-->",
             "<![CDATA[", "]]>", "&amp;", "&lt;", "<", ">", "/>", "\"", "="],
    "mcc": ["<negation>", "</negation>", "<conjunction>", "</conjunction>", "<disjunction>", "</disjunction>",
            "<equivalence>", "</equivalence>", "<implication>", "</implication>", "<integer-le>",
            "</integer-le>", "<tokens-count>", "</tokens-count>", "<integer-constant>", "</integer-constant>",
            "<integer-product>", "</integer-product>", "<place>", "</place>", "<is-fireable>",
            "</is-fireable>", "<transition>", "</transition>", "<true/>", "<false/>", "<deadlock/>",
            "<exists-path>", "<finally>", "<all-paths>", "<globally>", "<place-bound>"],
}
TOKEN = re.compile(r"<[^<>]{0,200}>|\w+|\s+|\S")
NESTABLE = {"dsl": [("(", ")"), ("if x == 0 { ", " }"), ("-", ""), ("not ", "")],
            "gpensim": [("(", ")"), ("[", "]"), ("{", "}"), ("if 1\n", "\nend\n"), ("-", "")],
            "pnml": [("<page id=\"g\">", "</page>")],
            "mcc": [("<negation>", "</negation>"), ("<conjunction>", "</conjunction>")]}


# --------------------------------------------------------------------------
# Seeds: one input per entry, with the files it needs beside it


@dataclass(frozen=True)
class Seed:
    reader: str
    files: dict[str, str]   # name -> text; the first is the one mutated
    target: str             # the name to load (a file, or "." for the folder)
    net: str | None = None  # an MCC formula file's PNML net (its text)


def seeds() -> list[Seed]:
    found: list[Seed] = []
    for path in sorted((REPO / "models" / "examples").glob("*.pn")):
        found.append(Seed("dsl", {path.name: path.read_text(encoding="utf-8")}, path.name))
    for folder in sorted(p for p in (REPO / "tests" / "data" / "gpensim").iterdir() if p.is_dir()):
        files = {p.name: p.read_text(encoding="utf-8", errors="replace") for p in sorted(folder.glob("*.m"))}
        for name in sorted(files, key=lambda n: (not n.startswith("msf"), n)):
            found.append(Seed("gpensim", {name: files[name], **{k: v for k, v in files.items() if k != name}}, "."))
    small = sorted((REPO / "tests" / "data" / "mcc").glob("*.pnml"), key=lambda p: p.stat().st_size)[:8]
    for path in small:
        found.append(Seed("pnml", {path.name: path.read_text(encoding="utf-8")}, path.name))
        for formulas in sorted((REPO / "tests" / "data" / "mcc" / "properties" / path.stem).glob("*.xml")):
            found.append(Seed("mcc", {formulas.name: formulas.read_text(encoding="utf-8")}, formulas.name,
                              path.read_text(encoding="utf-8")))
    return found


# --------------------------------------------------------------------------
# Mutations


def mutate(text: str, reader: str, rng: random.Random) -> str:
    """One to three token-level changes that keep most of the input's structure."""
    tokens = TOKEN.findall(text) or [""]
    for _ in range(rng.randint(1, 3)):
        tokens = rng.choice(MUTATIONS)(tokens, reader, rng)
    return "".join(tokens)


def _delete(tokens, reader, rng):
    i = rng.randrange(len(tokens))
    return tokens[:i] + tokens[i + rng.randint(1, 3):]


def _repeat(tokens, reader, rng):
    i = rng.randrange(len(tokens))
    return tokens[:i] + [tokens[i]] * rng.choice([2, 3, 50]) + tokens[i + 1:]


def _swap(tokens, reader, rng):
    i, j = rng.randrange(len(tokens)), rng.randrange(len(tokens))
    tokens = list(tokens)
    tokens[i], tokens[j] = tokens[j], tokens[i]
    return tokens


def _insert_word(tokens, reader, rng):
    i = rng.randrange(len(tokens) + 1)
    return tokens[:i] + [" ", rng.choice(VOCABULARY[reader]), " "] + tokens[i:]


def _edge_number(tokens, reader, rng):
    numbers = [i for i, t in enumerate(tokens) if t[:1].isdigit()]
    i = rng.choice(numbers) if numbers else rng.randrange(len(tokens))
    return tokens[:i] + [rng.choice(EDGE_NUMBERS)] + tokens[i + 1:]


def _nest(tokens, reader, rng):
    i = rng.randrange(len(tokens))
    opening, closing = rng.choice(NESTABLE[reader])
    depth = rng.choice([20, 150, 300, 1000])
    return tokens[:i] + [opening * depth, tokens[i], closing * depth] + tokens[i + 1:]


def _control(tokens, reader, rng):
    i = rng.randrange(len(tokens) + 1)
    return tokens[:i] + [rng.choice(CONTROL)] + tokens[i:]


def _duplicate_line(tokens, reader, rng):
    lines = "".join(tokens).splitlines(keepends=True) or [""]
    i = rng.randrange(len(lines))
    return TOKEN.findall("".join(lines[:i + 1] + lines[i:]))


MUTATIONS = [_delete, _repeat, _swap, _insert_word, _edge_number, _nest, _control, _duplicate_line]


# --------------------------------------------------------------------------
# Running a mutant


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang()


def read(seed: Seed, text: str, folder: Path) -> None:
    """Load the mutant with its reader's entry point (PncError is a rejection)."""
    from pnc.frontend.load import load

    for name, content in seed.files.items():
        (folder / name).write_text(content, encoding="utf-8")
    first = next(iter(seed.files))
    (folder / first).write_text(text, encoding="utf-8", errors="surrogatepass")
    if seed.reader == "mcc":
        from pnc.frontend.mcc import attach_properties

        (folder / "net.pnml").write_text(seed.net or "", encoding="utf-8")
        model = load(folder / "net.pnml").model
        attach_properties(model, folder / "net.pnml", [str(folder / first)])
        return
    load(folder / seed.target if seed.target != "." else folder)


@dataclass
class Tally:
    mutants: Counter = field(default_factory=Counter)
    accepted: Counter = field(default_factory=Counter)
    located: Counter = field(default_factory=Counter)
    unlocated: Counter = field(default_factory=Counter)
    crashes: dict[str, tuple[str, str]] = field(default_factory=dict)  # signature -> (reader, input)
    hangs: list[tuple[str, str]] = field(default_factory=list)
    tracebacks: dict[str, str] = field(default_factory=dict)
    unlocated_inputs: dict[str, tuple[str, str]] = field(default_factory=dict)  # message -> (reader, input)


def run_mutant(seed: Seed, text: str, tally: Tally, timeout: float) -> str | None:
    """Read one mutant; returns a crash signature, "hang" or "unlocated" (a rejection without a line), else None."""
    tally.mutants[seed.reader] += 1
    with tempfile.TemporaryDirectory() as scratch:
        signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout)
        try:
            read(seed, text, Path(scratch))
            tally.accepted[seed.reader] += 1
        except PncError as problem:
            span = problem.diagnostics[0].span
            if span.file != "<builtin>" and span.line:
                tally.located[seed.reader] += 1
            else:
                tally.unlocated[seed.reader] += 1
                tally.unlocated_inputs.setdefault(problem.diagnostics[0].message, (seed.reader, text))
                return "unlocated"
        except Hang:
            tally.hangs.append((seed.reader, text))
            return "hang"
        except Exception as crash:  # noqa: BLE001 - what the fuzzer looks for
            signature = _signature(crash)
            tally.crashes.setdefault(signature, (seed.reader, text))
            tally.tracebacks.setdefault(signature, "".join(traceback.format_exception(crash)[-6:]))
            return signature
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    return None


def _signature(crash: BaseException) -> str:
    frames = [f for f in traceback.extract_tb(crash.__traceback__) if "/pnc/" in f.filename]
    where = f"{Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else "?"
    return f"{type(crash).__name__} at {where}"


def fuzz(count: int, seed_number: int, readers: set[str], timeout: float) -> Tally:
    rng = random.Random(seed_number)
    pools = {}
    for s in seeds():
        if s.reader in readers:
            pools.setdefault(s.reader, []).append(s)
    tally = Tally()
    for _ in range(count):
        seed = rng.choice(pools[rng.choice(sorted(pools))])  # each reader equally often
        run_mutant(seed, mutate(next(iter(seed.files.values())), seed.reader, rng), tally, timeout)
    return tally


def report(tally: Tally) -> str:
    lines = ["| reader | mutants | accepted | rejected, located | rejected, no location | crashes | hangs |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for reader in sorted(tally.mutants):
        crashes = sum(1 for r, _ in tally.crashes.values() if r == reader)
        hangs = sum(1 for r, _ in tally.hangs if r == reader)
        lines.append(f"| {reader} | {tally.mutants[reader]:,} | {tally.accepted[reader]:,} | "
                     f"{tally.located[reader]:,} | {tally.unlocated[reader]:,} | {crashes} | {hangs} |")
    lines += [f"crash: {signature} ({reader})" for signature, (reader, _) in sorted(tally.crashes.items())]
    lines += [f"no location: {message} ({reader})" for message, (reader, _) in sorted(tally.unlocated_inputs.items())]
    return "\n".join(lines)


def summed(reports: list[Path]) -> str:
    """One table for the tables of several runs (the chunks of a long run, `--sum`)."""
    totals: dict[str, list[int]] = {}
    extra: list[str] = []
    for path in reports:
        for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
            cells = [c.strip() for c in line.strip("|").split("|")]
            if len(cells) == 7 and cells[1].replace(",", "").isdigit():
                row = totals.setdefault(cells[0], [0] * 6)
                for i, cell in enumerate(cells[1:]):
                    row[i] += int(cell.replace(",", ""))
            elif line.startswith(("crash:", "no location:")):
                extra.append(f"{line} [{path.name}]")
    lines = ["| reader | mutants | accepted | rejected, located | rejected, no location | crashes | hangs |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for reader, row in sorted(totals.items()):
        lines.append(f"| {reader} | " + " | ".join(f"{n:,}" for n in row) + " |")
    total = [sum(row[i] for row in totals.values()) for i in range(6)]
    lines.append("| all | " + " | ".join(f"{n:,}" for n in total) + f" |  ({len(reports)} runs)")
    return "\n".join(lines + extra)


def main() -> int:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--count", type=int, default=1000)
    options.add_argument("--seed", type=int, default=1)
    options.add_argument("--readers", default="dsl,gpensim,pnml,mcc")
    options.add_argument("--timeout", type=float, default=30.0, help="seconds before a mutant counts as a hang")
    options.add_argument("--save", metavar="DIR", help="keep each crashing or hanging input here")
    options.add_argument("--verbose", action="store_true", help="print the end of each crash's traceback")
    options.add_argument("--sum", nargs="+", metavar="REPORT", help="only add up the tables these runs printed")
    args = options.parse_args()
    if args.sum:
        print(summed([Path(p) for p in args.sum]))
        return 0
    tally = fuzz(args.count, args.seed, set(args.readers.split(",")), args.timeout)
    print(report(tally))
    if args.verbose:
        for signature, text in sorted(tally.tracebacks.items()):
            print(f"\n== {signature}\n{text}")
    if args.save:
        folder = Path(args.save)
        folder.mkdir(parents=True, exist_ok=True)
        found = list(tally.crashes.values()) + tally.hangs + list(tally.unlocated_inputs.values())
        for number, (reader, text) in enumerate(found):
            (folder / f"{number:03d}.{reader}").write_text(text, encoding="utf-8", errors="surrogatepass")
    return 1 if tally.crashes or tally.hangs or tally.unlocated_inputs else 0


if __name__ == "__main__":
    sys.exit(main())
