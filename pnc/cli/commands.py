"""The subcommands: each reads its arguments, runs the pipeline
(pnc.pipeline) and prints.  No phase of the pipeline knows about argparse.

Exit status: 0 fine, 1 a `--require`d property fails (analyse) or the run
ended in a run-time error or stopped at --max-events/--max-memory
(simulate); bad input is a `PncError`, which pnc.cli prints with status 2.
"""

from __future__ import annotations

import sys

from pnc.cli.show import print_warnings
from pnc.errors import PncError, did_you_mean, error
from pnc.model import Model, TokenValue
from pnc.model.arcs import ARC_RULES, ArcKind

EXIT_OK, EXIT_FAILED = 0, 1


def _arc_counts(model: Model) -> list[tuple[int, str]]:
    """(count, word) of the arcs of each kind: the normal and inhibitor ones always, another kind where used."""
    counts = [(sum(1 for a in model.arcs if a.kind is kind), "arc" if kind is ArcKind.NORMAL else f"{kind.value} arc")
              for kind in ARC_RULES]
    return [(n, word) for kind, (n, word) in zip(ARC_RULES, counts)
            if n or kind in (ArcKind.NORMAL, ArcKind.INHIBITOR)]


def check(args) -> int:
    from pnc.pipeline import load
    from pnc.reports.numbers import counted

    result = load(args.path, args.allow_root)
    print_warnings(result.warnings)
    model = result.model
    counts = [(len(model.modules), "module"), (len(model.places), "place"), (len(model.transitions), "transition"),
              *_arc_counts(model), (len(model.variables), "variable"),
              (len(model.logic), "logic block"), (len(model.properties), "property")]
    print(f"{model.name}: " + ", ".join(counted(n, word) for n, word in counts))
    if result.migration is not None:
        print(result.migration.line())
    if args.verbose:
        for module in model.modules:
            print(f"  module {module.name}: {counted(len(module.places), 'place')}, "
                  f"{counted(len(module.transitions), 'transition')}, {counted(len(module.arcs), 'arc')}")
    return EXIT_OK




# --------------------------------------------------------------------------
# pnc analyse


def analyse(args) -> int:
    from pnc.analysis.analyse import analyse_model
    from pnc.analysis.requirements import failed_requirements, parse_requirements
    from pnc.output import write_atomically
    from pnc.pipeline import load
    from pnc.reports.verdicts import render

    loaded = load(args.path, args.allow_root)
    print_warnings(loaded.warnings)
    model = loaded.model
    if getattr(args, "properties", None):
        from pnc.frontend.mcc import attach_properties

        model = attach_properties(model, args.path, args.properties)
    wanted = parse_requirements(args.require or "", model)
    with AnswerStream(getattr(args, "stream", None), terminal=not args.no_progress) as stream:
        report = analyse_model(model, module=args.module, max_states=args.max_states,
                               max_memory_mib=args.max_memory, max_deadlocks=args.max_deadlocks,
                               progress=not args.no_progress,
                               priorities=getattr(args, "priorities", None) or "ignored",
                               properties_only=getattr(args, "properties_only", False),
                               engine=getattr(args, "engine", None) or "auto",
                               on_answer=stream if stream.listened else None,
                               reductions=not getattr(args, "no_reductions", False))
    if args.format == "html":
        from pnc.reports.html import analysis_html

        text = analysis_html(report, loaded.model, migration=loaded.migration, warnings=loaded.warnings)
    else:
        text = render(report, args.format)
    if args.output:
        write_atomically(args.output, text)
        print(f"wrote {args.output} ({args.format}: {_scopes_word(report)})")
    else:
        sys.stdout.write(text)
    problems = failed_requirements(report, wanted)
    for problem in problems:
        print(f"pnc analyse: requirement not met: {problem}", file=sys.stderr)
    return EXIT_FAILED if problems else EXIT_OK


class AnswerStream:
    """Where `pnc analyse` tells each property's answer as it is decided: one
    JSON line per answer to --stream's file (flushed at once), and on a
    terminal one line above the progress bar."""

    def __init__(self, path: str | None, terminal: bool):
        self.path, self.file = path, None
        self.terminal = terminal and sys.stderr.isatty()

    def __enter__(self):
        if self.path == "-":
            self.file = sys.stderr
        elif self.path:
            try:
                self.file = open(self.path, "w", encoding="utf-8")
            except OSError as problem:
                raise error(f"cannot write the answer stream '{self.path}': {problem.strerror}") from None
        return self

    @property
    def listened(self) -> bool:
        """Whether anyone hears the answers (else the analysis need not tell them as it goes)."""
        return self.file is not None or self.terminal

    def __exit__(self, *_) -> None:
        if self.file is not None and self.file is not sys.stderr:
            self.file.close()

    def __call__(self, scope: str, result) -> None:
        import json

        if self.file is not None:
            self.file.write(json.dumps({"scope": scope, **result.to_json()}) + "\n")
            self.file.flush()
        if self.terminal and self.file is not sys.stderr:
            from tqdm import tqdm

            value = {True: "true", False: "false"}.get(result.value, result.value)
            tqdm.write(f"pnc: {result.id}: {value} ({result.method})", file=sys.stderr)


def _scopes_word(report) -> str:
    n = len(report.results)
    return f"{n} scope" + ("" if n == 1 else "s") + " analysed"


# --------------------------------------------------------------------------
# pnc simulate


def simulate(args) -> int:
    from pnc.frontend.tokens import parse_time
    from pnc.model.interface import DEFAULT_HORIZON_TU
    from pnc.output import write_atomically
    from pnc.pipeline import load, simulate as run_model
    from pnc.simulation.run import Watch, format_trace, refusal_note

    from pnc.model.gpensim import with_semantics

    loaded = load(args.path, args.allow_root)
    print_warnings(loaded.warnings)
    model = with_semantics(loaded.model, args.semantics)
    until = parse_time(args.until, model.precision) if args.until else None
    if until is None and model.dynamics.stop_at is None:
        if model.dynamics.semantics == "gpensim":
            from pnc.model.gpensim import max_loop

            print(f"pnc: note: no --until and no stop_at; stopping after {max_loop(model)} loops, as GPenSIM "
                  "does (MAX_LOOP)", file=sys.stderr)
        else:
            print(f"pnc: note: no --until and no stop_at; stopping at {DEFAULT_HORIZON_TU} TU", file=sys.stderr)
    pushes, arrivals = tokens_from_args(model, args)
    inputs = _inputs_from_args(model, args)
    _check_extras(model, args)
    if getattr(args, "plant", "ideal") == "mujoco":
        from pnc.cli.robot import simulate_with_plant

        if model.dynamics.semantics == "gpensim":
            raise error("--plant mujoco runs under pnc's rules only", hint="add --semantics pnc")
        stop = until if until is not None else python_program(model).default_until
        if inputs:
            raise error("--inputs and --plant mujoco both write the inputs", hint="choose one")
        run = simulate_with_plant(model, args, stop, pushes, arrivals)
    else:
        with _SimulationProgress(not args.no_progress and sys.stderr.isatty(), model.precision) as progress:
            watch = Watch(args.max_events, args.max_memory, progress)
            run = run_model(model, until=until, tokens=pushes, arrivals=arrivals, grow=True, watch=watch,
                            inputs=inputs, seed=args.seed)
    if run.reason.startswith("limit"):
        print(f"pnc simulate: the run stopped early ({run.reason}); the trace ends there", file=sys.stderr)
    for place in dict.fromkeys(place for place, _ in run.refused):
        print("pnc: " + refusal_note(place, len(pushes[place]), [i for p, i in run.refused if p == place]),
              file=sys.stderr)
    trace = format_trace(model, run)
    if args.trace:
        write_atomically(args.trace, trace)
    else:
        sys.stdout.write(trace)
    if getattr(args, "plant", "ideal") != "mujoco":
        added = [(0, place, len(tokens)) for place, tokens in pushes.items()] + arrivals
        _write_extras(model, run, args, added)
    return EXIT_FAILED if run.reason.startswith(("error", "limit")) else EXIT_OK


class _SimulationProgress:
    """`pnc simulate`'s line on a terminal: the model time reached and the events so far, at most
    twice a second (a display only: nothing of the run depends on the clock)."""

    def __init__(self, shown: bool, precision: int):
        self.shown, self.precision, self.last = shown, precision, 0.0

    def __enter__(self):
        return self if self.shown else None

    def __call__(self, now: int, events: int) -> None:
        import time

        from pnc.ir.text import ticks_to_text

        if time.monotonic() - self.last >= 0.5:
            self.last = time.monotonic()
            sys.stderr.write(f"\rpnc simulate: {ticks_to_text(now, self.precision)} TU, {events:,} events ")
            sys.stderr.flush()

    @property
    def listened(self) -> bool:
        """Whether anyone hears the answers (else the analysis need not tell them as it goes)."""
        return self.file is not None or self.terminal

    def __exit__(self, *_) -> None:
        if self.shown and self.last:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()


def python_program(model: Model):
    from pnc.pipeline import python_controller

    return python_controller(model)[0]


def tokens_from_args(model: Model, args):
    """(pushes, arrivals): the records `--commands CSV` and `--tokens PLACE=CSV`
    push at time 0 (place -> tokens), and the plain tokens of
    `--tokens PLACE@T1,T2` or `--tokens PLACE=CSV` (time, count) on an
    untyped place, as (tick, place, count) in time order."""
    from pnc.frontend.tokens import arrival_times, read_arrivals_csv, read_tokens_csv
    from pnc.model.interface import command_place

    pushes: dict[str, list[TokenValue]] = {}
    arrivals = []
    if getattr(args, "commands", None):
        place = command_place(model)
        pushes.setdefault(place, []).extend(read_tokens_csv(model, place, args.commands))
    typed = {p.name for p in model.places if p.token_type}
    for item in getattr(args, "tokens", None) or []:
        at, equals = item.find("@"), item.find("=")
        if at > 0 and (equals < 0 or at < equals):
            arrivals += arrival_times(model, item[:at], item[at + 1:])
            continue
        place, sep, path = item.partition("=")
        if not sep or not path:
            raise error(f"--tokens expects PLACE=CSV or PLACE@T1,T2,..., got {item!r}")
        if place in typed:
            pushes.setdefault(place, []).extend(read_tokens_csv(model, place, path))
        else:
            arrivals += read_arrivals_csv(model, place, path)
    return pushes, sorted(arrivals)


def _inputs_from_args(model: Model, args) -> list:
    """`--inputs CSV`: the recorded sensor values, (tick, input, value) in time order."""
    if not getattr(args, "inputs", None):
        return []
    from pnc.frontend.tokens import read_inputs_csv

    if model.dynamics.semantics == "gpensim":
        raise error("recorded inputs (--inputs) run under pnc's rules only", hint="add --semantics pnc")
    return read_inputs_csv(model, args.inputs)


def _names(text: str | None) -> list[str]:
    return [name.strip() for name in (text or "").split(",") if name.strip()]


def _check_extras(model: Model, args) -> None:
    """Bad names or file names of the pictures fail before the run, so nothing is half written."""
    from pnc.cli.robot import plant_options_used
    from pnc.reports.plots import check_options

    if getattr(args, "plant", "ideal") != "mujoco":
        if plant_options_used(args):
            raise error(f"{plant_options_used(args)[0]} needs a physics plant", hint="add --plant mujoco")
    else:
        unsupported = [o for o, name in (("--variables", "variables"), ("--report", "report"), ("--pose", "pose"),
                                         ("--pose-animation", "pose_animation"), ("--places", "places"),
                                         ("--plot-variables", "plot_variables"), ("--transitions", "transitions"))
                       if getattr(args, name, None)]
        if unsupported:
            raise error(f"{unsupported[0]} draws the net's own run; with --plant mujoco, --angles, --plot and "
                        "--video show the commanded and the measured angles", hint="run it without --plant")

    if not any(getattr(args, name, None) for name in ("plot", "report", "pose_animation")) and any(
            getattr(args, name, None) for name in ("places", "plot_variables", "transitions")):
        raise error("--places, --plot-variables and --transitions choose what --plot (or --report) draws",
                    hint="add --plot FILE.png")
    check_options(model, getattr(args, "plot", None), _names(getattr(args, "places", None)),
                  _names(getattr(args, "plot_variables", None)), _names(getattr(args, "transitions", None)),
                  getattr(args, "pose_animation", None))


def _write_extras(model: Model, run, args, added) -> None:
    from pnc.frontend.tokens import parse_time

    if getattr(args, "angles", None):
        from pnc.simulation.trajectory import write_angles

        write_angles(model, run, args.angles)
    if getattr(args, "variables", None):
        from pnc.simulation.trajectory import write_variables

        write_variables(model, run, args.variables)
    if getattr(args, "plot", None):
        from pnc.reports.plots import plot_run

        plot_run(model, run, args.plot, _names(args.places), _names(args.plot_variables), added,
                 _names(args.transitions))
    if getattr(args, "report", None):
        from pnc.output import write_atomically

        write_atomically(args.report, _run_report(model, run, args, added))
    if getattr(args, "pose", None):
        from pnc.reports.plots import plot_pose

        times = [parse_time(t, model.precision, "--pose-times") for t in args.pose_times.split(",") if t.strip()]
        plot_pose(model, run, args.pose, times, robot=_robot_beside(args))
    if getattr(args, "pose_animation", None):
        from pnc.reports.plots import animate_pose

        animate_pose(model, run, args.pose_animation, robot=_robot_beside(args))


def _robot_beside(args):
    """The robot described beside the model (robot/joints.toml), or None:
    its [[link]] tables are the stick figure --pose draws."""
    from pnc.simulation.robot import load_robot, robot_path

    path = robot_path(args.path)
    return load_robot(path) if path is not None else None


def _run_report(model: Model, run, args, added) -> str:
    """The HTML page of a run: the same plot as --plot (the same choice of
    places and variables), and for a humanoid its pose."""
    from pnc.reports import plots
    from pnc.reports.html import Figure, data_uri, simulation_html
    from pnc.simulation.run import format_trace

    figures = []
    try:
        selection = plots.choose(model, run, _names(args.places), _names(args.plot_variables), added,
                                 _names(args.transitions))
        figures.append(Figure("the run over time",
                              data_uri(plots.figure_bytes(plots.run_figure(model, run, selection, added),
                                                          close=True), "image/png")))
        robot = _robot_beside(args)
        if plots.has_pose(model, robot):
            figures.append(Figure("the pose at the ends of the movements (forward kinematics)",
                                  data_uri(plots.figure_bytes(plots.pose_figure(model, run, robot=robot), close=True),
                                           "image/png")))
    except PncError as problem:  # no matplotlib: the page still has the run and the trace
        figures.append(Figure("plots", missing=problem.diagnostics[0].message))
    return simulation_html(model, run, format_trace(model, run), figures)


# --------------------------------------------------------------------------
# pnc draw


def draw(args) -> int:
    from pnc.ir.names import file_stem
    from pnc.pipeline import load
    from pnc.reports import drawing

    loaded = load(args.path, args.allow_root)
    print_warnings(loaded.warnings)
    model = loaded.model
    output = args.output or f"{file_stem(model.name)}.svg"
    drawing.output_format(output)  # a wrong suffix fails before any work
    if args.reachability:
        drawn, note = [_reachability_picture(model, args)], None
    else:
        drawn, note = drawing.pictures(model, args.module, _marking(model, args.marking))
    if note:
        print(f"pnc draw: note: {note}", file=sys.stderr)
    for path in drawing.write_pictures(drawn, output):
        print(f"wrote {path}")
    return EXIT_OK


def _reachability_picture(model: Model, args):
    """The state graph of the scope `pnc analyse` would check (the model, or
    one module closed by its ports), with the deadlock traces it reports."""
    from pnc.analysis.analyse import analyse_model, close_model, close_module
    from pnc.model.net import net_of
    from pnc.reports import drawing

    if args.module:
        module = next((m for m in model.modules if m.name == args.module), None)
        if module is None:
            raise error(f"{model.name} has no module '{args.module}'",
                        hint=did_you_mean(args.module, [m.name for m in model.modules]))
        closed, title = close_module(model, module)[0], f"module {module.name} of {model.name}"
    else:
        closed, title = close_model(model)[0], f"{model.name}"
    graph = drawing.state_graph(net_of(closed), args.priorities)  # refuses a big graph before analysing it
    report = analyse_model(model, module=args.module, priorities=args.priorities, progress=False,
                           max_deadlocks=len(graph.deadlocks) or 1)
    scope = "module" if args.module else "model"
    result = next(r for r in report.results if r.scope == scope and (not args.module or r.name == args.module))
    return drawing.reachability_picture(graph, f"reachability graph of {title} (priorities {args.priorities})",
                                        [dead.trace for dead in result.deadlocks])


def _marking(model: Model, text: str | None) -> dict[str, int] | None:
    """--marking: absent (no tokens), m0, or PLACE=N,..."""
    from pnc.reports.drawing import initial_marking

    if text is None:
        return None
    if text == "m0":
        return initial_marking(model)
    marking, places = {}, [p.name for p in model.places]
    for item in text.split(","):
        place, sep, count = item.strip().partition("=")
        if place not in places:
            raise error(f"--marking: '{place}' is not a place of {model.name}", hint=did_you_mean(place, places))
        if sep and not count.strip().isdigit():
            raise error(f"--marking: '{item.strip()}' needs a whole number of tokens, like {place}=2")
        marking[place] = int(count) if sep else 1
    return marking


# --------------------------------------------------------------------------
# pnc fmt


def fmt(args) -> int:
    """Every file is formatted (and proven to say the same) before any is
    written; a syntax error anywhere writes nothing."""
    from pathlib import Path

    from pnc.frontend.layout import format_source, unified_diff
    from pnc.output import write_all

    files = _pn_files(args.paths)
    changed: dict[Path, str] = {}
    for path in files:
        text = path.read_text(encoding="utf-8")
        formatted = format_source(text, str(path))
        if formatted != text:
            changed[path] = formatted
            if args.diff:
                sys.stdout.write(unified_diff(text, formatted, str(path)))
    if args.check or args.diff:
        for path in changed:
            if args.check:
                print(f"{path}: not in the canonical layout (pnc fmt {path})", file=sys.stderr)
        return EXIT_FAILED if changed else EXIT_OK
    for path, text in changed.items():
        write_all(path.parent, {path.name: text})
        print(f"formatted {path}")
    print(f"pnc fmt: {len(changed)} of {len(files)} file{'s' if len(files) != 1 else ''} changed", file=sys.stderr)
    return EXIT_OK


def _pn_files(paths: list[str]):
    from pathlib import Path

    files = []
    for name in paths:
        path = Path(name)
        if path.is_dir():
            files += sorted(path.rglob("*.pn"))
        elif path.is_file():
            files.append(path)
        else:
            raise error(f"pnc fmt: no such file or folder: {name}")
    if not files:
        raise error(f"pnc fmt: no .pn file in {', '.join(paths)}")
    return files


# --------------------------------------------------------------------------
# pnc compile


def compile_(args) -> int:
    from pnc.backends.footprint import describe, footprints
    from pnc.model.gpensim import with_semantics
    from pnc.pipeline import compile_model, load

    loaded = load(args.path, args.allow_root)
    print_warnings(loaded.warnings)
    model = with_semantics(loaded.model, args.semantics)
    written = compile_model(model, args.output, args.name)
    for path in written:
        print(f"wrote {path}")
    _name_guessed_capacities(model)
    header = next(p for p in written if p.suffix == ".h")
    for line in describe(footprints(header, header.stem), header.name):
        print(line)
    return EXIT_OK


def _name_guessed_capacities(model: Model) -> None:
    """The queues whose capacity in the controllers is a guess (neither declared nor proven): a
    run that needs more ends with a queue overflow there, where `pnc simulate` goes on."""
    from pnc.ir.limits import DEFAULT_QUEUE_CAPACITY
    from pnc.pipeline import limits

    guessed = [p for p, origin in limits(model).capacity_origin.items() if origin == "default"]
    if guessed:
        print(f"pnc: note: the queue capacity of {', '.join(repr(p) for p in guessed)} is a guess "
              f"({DEFAULT_QUEUE_CAPACITY} tokens: no declared [N] and no proven bound); the controllers end with "
              "a queue overflow beyond it, where `pnc simulate` goes on; declare the capacity (`p: T[N]`) "
              "to choose it", file=sys.stderr)


# --------------------------------------------------------------------------
# pnc convert


def convert(args) -> int:
    from pnc.cli.convert import run_convert_command

    return run_convert_command(args)
