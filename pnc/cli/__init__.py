"""The `pnc` command line: the argument parser and `main`.

Each subcommand is a function of pnc.cli.commands that runs the pipeline.
Exit statuses CI can tell apart:

- 0: fine;
- 1: a verdict failed (a `--require`d property of `pnc analyse`, a run of
  `pnc simulate` that ended in an error, `pnc fmt --check`);
- 2: bad input: every user-facing problem is a `PncError`, printed here with
  its location, never a traceback;
- 70 (EX_SOFTWARE): a bug in pnc.  One line, "internal error, please
  report"; the traceback only under `--debug`.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback

from pnc.version import __version__
from pnc.errors import PncError

#: `pnc simulate --max-events`: about 1 GiB of events in memory, hours of a humanoid's run
DEFAULT_MAX_EVENTS = 5_000_000

EXIT_OK, EXIT_REQUIREMENT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL_ERROR = 0, 1, 2, 70


def _seed(text: str) -> int:
    """--seed: an int in 0 .. 2**64 - 1 (argparse reports anything else, exit status 2)."""
    try:
        value = int(text, 10)
    except ValueError:
        value = -1
    if not 0 <= value < 2 ** 64:
        raise argparse.ArgumentTypeError(f"expected an int in 0 .. 2**64 - 1, not {text!r}")
    return value


def _command(name: str):
    """The handler `pnc.cli.commands.<name>`, imported only when it runs, so
    `pnc --version` and `pnc check` do not pay for numpy or the analyser."""
    def handler(args) -> int:
        from pnc.cli import commands

        return getattr(commands, name)(args)
    return handler


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pnc",
        description="pnc compiles modular Petri-net models (GPenSIM style) into verified "
                    "Python and C controllers.",
    )
    parser.add_argument("--version", action="version", version=f"pnc {__version__}")
    parser.add_argument("--debug", action="store_true", help=DEBUG_HELP)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Subcommand)

    check = sub.add_parser("check", help="parse and validate a model (file or directory) and summarise it")
    check.add_argument("path", help="a .pn file, a directory of them, a GPenSIM .m file or folder, or a .pnml net")
    check.add_argument("-v", "--verbose", action="store_true", help="also list the modules")
    _sandbox_option(check)
    check.set_defaults(handler=_command("check"))

    analyse = sub.add_parser("analyse", aliases=["analyze"],
                             help="verify a model: reachability, bounds, deadlocks, liveness, invariants")
    analyse.add_argument("path")
    analyse.add_argument("--module", help="analyse only this module (closed by its ports)")
    analyse.add_argument("--max-states", type=int, default=5_000_000,
                         help="stop exploring after this many states (the report says complete: false)")
    analyse.add_argument("--max-memory", type=int, default=4096, metavar="MIB",
                         help="stop exploring when pnc's resident memory (RSS) would pass this many MiB, with the "
                              "partial report (stop reason 'memory')")
    analyse.add_argument("--max-deadlocks", type=int, default=10, help="how many dead markings to report")
    analyse.add_argument("--format", choices=["text", "json", "markdown", "html"], default="text",
                         help="html: one self-contained page with pictures, witnesses and their source lines "
                              "(write it with -o report.html)")
    analyse.add_argument("--require", default="", metavar="[SCOPE:]PROP,...",
                         help="comma-separated verdicts that must hold (deadlock-free, bounded, safe, live, "
                              "reversible, no-dead-transitions, home-marking, conservative, properties, or a "
                              "property's name), each optionally for one scope: model: (the composed model), "
                              "modules:, or a module's name (default: every scope); exit 1 if one fails or is "
                              "unknown")
    analyse.add_argument("-o", "--output", help="write the report to this file instead of stdout")
    analyse.add_argument("--priorities", choices=["ignored", "filter"], default="ignored",
                         help="'ignored' (default): any enabled transition may fire, an over-approximation of the "
                              "timed model; 'filter': the classical rule, only the highest enabled priority fires")
    analyse.add_argument("--properties", action="append", default=[], metavar="FILE.xml",
                         help="also check the formulas of this Model Checking Contest XML file "
                              "(ReachabilityCardinality, ReachabilityFireability, UpperBounds; repeatable)")
    analyse.add_argument("--properties-only", action="store_true",
                         help="check only the properties, and stop exploring once they are all decided")
    analyse.add_argument("--no-reductions", action="store_true",
                         help="--properties-only: explore the net as it is, without first shrinking it by the "
                              "structural reductions that keep the properties' answers (docs/analysis.md)")
    analyse.add_argument("--engine", choices=["auto", "explicit", "por", "symbolic"], default="auto",
                         help="'auto' (default): the explicit state space, then decision diagrams where it does not "
                              "fit, then partial-order reduction for the deadlock verdict; or one engine "
                              "(docs/analysis.md)")
    analyse.add_argument("--no-progress", action="store_true", help="never draw a progress bar")
    _sandbox_option(analyse)
    analyse.add_argument("--stream", metavar="FILE",
                         help="write each property's answer to FILE as one JSON line the moment it is decided "
                              "('-': stderr), so a run stopped by a time limit keeps what it answered")
    analyse.set_defaults(handler=_command("analyse"))

    simulate = sub.add_parser("simulate", help="run the model (timed semantics) and print the trace")
    simulate.add_argument("path")
    simulate.add_argument("--until", help="stop at this time in TU (default: the model's stop_at)")
    simulate.add_argument("--trace", help="write the trace to this file instead of stdout")
    simulate.add_argument("--seed", type=_seed, default=0, metavar="N",
                          help="the seed of the model's random draws (randi, rand, normrnd ...; default 0): the same "
                               "seed gives the same run in pnc simulate, the Python and the C controller")
    simulate.add_argument("--commands", help="CSV of tokens to push into the model's command input place")
    simulate.add_argument("--tokens", action="append", default=[], metavar="PLACE=CSV|PLACE@T1,T2",
                          help="tokens from outside (repeatable): a CSV of records pushed into a typed place at "
                               "time 0; for a plain place, a CSV with columns time[,count], or PLACE@T1,T2,... (one "
                               "token at each time in TU: a button press)")
    simulate.add_argument("--inputs", metavar="CSV",
                          help="recorded sensor values written into the model's inputs: a CSV with the columns time "
                               "(TU), input, value (an input not written reads the ideal plant: its output)")
    simulate.add_argument("--variables", metavar="CSV",
                          help="write every variable's values over time as CSV (one row per instant with a change)")
    simulate.add_argument("--angles", metavar="CSV", help="the same for the ranged variables only (the angles)")
    simulate.add_argument("--plot", metavar="FILE",
                          help="plot to FILE.png/.svg/.pdf (needs matplotlib): the tokens of --places and the "
                               "--plot-variables over time; by default the ranged variables that moved, else the "
                               "places whose tokens changed and the variables that moved")
    simulate.add_argument("--places", metavar="P,...", help="places whose tokens --plot draws (as GPenSIM's plotp)")
    simulate.add_argument("--plot-variables", metavar="V,...", help="variables --plot draws, one panel each")
    simulate.add_argument("--transitions", metavar="T,...", help="transitions --plot draws as bars while they fire")
    simulate.add_argument("--report", metavar="HTML",
                          help="write one self-contained HTML page: the plots of the run, its end, the trace")
    simulate.add_argument("--pose", help="draw the pose (stick figure) at chosen times to this PNG")
    simulate.add_argument("--pose-times", default="", help="comma-separated times for --pose")
    simulate.add_argument("--pose-animation", metavar="GIF", help="the pose moving through the whole run, as a GIF")
    simulate.add_argument("--plant", choices=["ideal", "mujoco"], default="ideal",
                          help="what the joint angles drive: 'ideal' (default: measured = commanded) or 'mujoco', "
                               "the physics-simulated robot beside the model (robot/, needs pip install "
                               "'pnc[robot]'); --angles then has <joint> and <joint>_measured columns, --plot draws "
                               "commanded against measured")
    simulate.add_argument("--robot", metavar="DIR", help="the robot's folder or joints.toml (default: robot/ beside "
                                                         "the model)")
    simulate.add_argument("--plant-block", action="append", default=[], metavar="JOINT@T",
                          help="jam this joint of the plant from time T in TU (repeatable)")
    simulate.add_argument("--video", metavar="MP4", help="film the simulated robot (with --plant mujoco)")
    simulate.add_argument("--video-speed", metavar="X",
                          help="the film runs X times as fast as the robot (default 1: real time)")
    simulate.add_argument("--max-events", type=int, default=DEFAULT_MAX_EVENTS, metavar="N",
                          help="stop the run after the instant of its N-th event, with the trace so far and 'end limit: ...' "
                               f"(exit status 1; default {DEFAULT_MAX_EVENTS:,})")
    simulate.add_argument("--max-memory", type=int, default=4096, metavar="MIB",
                          help="stop the run when pnc's resident memory reaches this many MiB, with the trace so "
                               "far and 'end limit: memory' (exit status 1)")
    simulate.add_argument("--no-progress", action="store_true",
                          help="never show the run's time and event count on a terminal")
    _semantics_options(simulate)
    _sandbox_option(simulate)
    simulate.set_defaults(handler=_command("simulate"))

    draw = sub.add_parser("draw", help="draw the net (or its reachability graph) with Graphviz")
    draw.add_argument("path")
    draw.add_argument("-o", "--output", metavar="FILE",
                      help="FILE.svg, .png, .pdf or .dot (default: <model>.svg); a big model's module pictures "
                           "go beside it as FILE-stem.<module>.svg, the module's name mangled to letters, "
                           "digits and _")
    draw.add_argument("--module", help="draw only this module, or a template once")
    draw.add_argument("--marking", nargs="?", const="m0", metavar="PLACE=N,...",
                      help="draw tokens: the initial marking, or the one given")
    draw.add_argument("--reachability", action="store_true",
                      help="draw the reachability graph of a small net (at most 200 markings), deadlocks and "
                           "the shortest trace to each in red")
    draw.add_argument("--priorities", choices=["ignored", "filter"], default="ignored",
                      help="for --reachability, as for pnc analyse")
    _sandbox_option(draw)
    draw.set_defaults(handler=_command("draw"))

    fmt = sub.add_parser("fmt", help="rewrite .pn files in pnc's canonical layout (comments kept)")
    fmt.add_argument("paths", nargs="+", metavar="PATH", help=".pn files, or folders of them")
    fmt.add_argument("--check", action="store_true",
                     help="change nothing; exit 1 and name the files that are not in the canonical layout")
    fmt.add_argument("--diff", action="store_true", help="change nothing; print what would change")
    fmt.set_defaults(handler=_command("fmt"))

    compile_ = sub.add_parser("compile", help="generate the Python controller and the C header")
    compile_.add_argument("path")
    compile_.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    compile_.add_argument("--name", help="base name of the generated files (default: the model name)")
    _semantics_options(compile_)
    _sandbox_option(compile_)
    compile_.set_defaults(handler=_command("compile_"))

    convert = sub.add_parser("convert", help="convert GPenSIM files or PNML into pnc's DSL (or a model to PNML)")
    convert.add_argument("path", help="a GPenSIM DEF/main .m file or folder, a .pnml net, or a pnc model")
    convert.add_argument("-o", "--output", help="output file or directory (default: stdout)")
    convert.add_argument("--to", choices=["pn", "pnml"], default="pn", help="target format")
    _sandbox_option(convert)
    convert.set_defaults(handler=_command("convert"))
    return parser


def _sandbox_option(command: argparse.ArgumentParser) -> None:
    command.add_argument("--allow-root", action="append", default=[], metavar="DIR",
                         help="let the model read files (imports, GPenSIM addpath and data files) in DIR too; "
                              "by default only inside its own folder (repeatable; docs/security.md)")


DEBUG_HELP = "on an internal error (exit 70), print Python's traceback too"


class _Subcommand(argparse.ArgumentParser):
    """Every subcommand also takes `--debug`, so it may follow the command
    (`pnc analyse m.pn --debug`); SUPPRESS keeps the top level's value."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=DEBUG_HELP)


def _semantics_options(command: argparse.ArgumentParser) -> None:
    choice = command.add_mutually_exclusive_group()
    choice.add_argument("--semantics", choices=["pnc", "gpensim"],
                        help="the run-time rules: pnc's (docs/semantics.md) or GPenSIM v10's (docs/gpensim.md); "
                             "default: the model's own (GPenSIM files: gpensim, .pn files: pnc unless they say)")
    choice.add_argument("--gpensim", dest="semantics", action="store_const", const="gpensim",
                        help="short for --semantics gpensim")


def main(argv: list[str] | None = None) -> int:
    # numpy's OpenBLAS starts a thread per core when numpy is imported, some 20 ms of CPU (6 % of a
    # small `pnc analyse`, bench/startup.py); pnc's arrays are integers, its linear programmes HiGHS's,
    # and the few float products (POR's dependencies) are small: one thread does them.  Yours if set.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "handler", None):
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return args.handler(args)
    except PncError as problem:
        print(problem.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("pnc: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as bug:  # noqa: BLE001 - the one place a bug in pnc becomes an exit status
        return _internal_error(bug, getattr(args, "debug", False))


def _internal_error(bug: BaseException, debug: bool) -> int:
    if debug:
        traceback.print_exception(bug, file=sys.stderr)
    kind = "out of memory" if isinstance(bug, MemoryError) else type(bug).__name__
    print(f"pnc: internal error, please report ({kind}; run again with --debug for the traceback)"
          if not debug else f"pnc: internal error, please report ({kind})", file=sys.stderr)
    return EXIT_INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
