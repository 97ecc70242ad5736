"""Reading GPenSIM models: the main simulation file, DEF files, processor files.

GPenSIM models are MATLAB programs, so pnc reads them by running the part
that runs before the simulation (pnc.frontend.matlab.interpret): the main
simulation file (MSF) with its variables and `global_info`, and the DEF files
`pnstruct` names, found on the MATLAB path (the MSF's folder and what
`addpath`/`genpath` add).  What they compute becomes the same syntax objects
as .pn files (pnc.frontend.syntax), so validation and errors are shared:

    run.py        the MSF / DEF files, run on constants, with GPenSIM's functions recorded
    net.py        DEF structs -> modules (GPenSIM's transition ports -> pnc's place ports)
    dynamics.py   the initial dynamics and GPenSIM's options -> the dynamics block
    numbers.py    doubles -> exact decimals; the model's precision
    processors.py the processor files -> guards, on start / on complete, variables, resources
    symbolic.py   runs a transition's processors symbolically (MATLAB -> pnc expressions)
    project.py    the files: which folder, which main file, which DEFs

A model read from GPenSIM files runs under GPenSIM's own run-time rules
(`semantics = gpensim`, docs/gpensim.md).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from pnc.errors import Diagnostic, PncError, Span, error
from pnc.frontend.gpensim.colours import RECORD
from pnc.frontend.gpensim.paths import TEXT
from pnc.frontend.gpensim.symbolic import COLOUR_TEXT, NO_COLOUR, colour_member
from pnc.frontend.gpensim.dynamics import dynamics_decl, model_precision, random_firing_times, read_dynamics
from pnc.frontend.gpensim.net import check_ports, module_name, read_def, with_place_ports
from pnc.frontend.gpensim.processors import read_processor_files, translate_processors
from pnc.frontend.gpensim.project import Project, is_def, is_main, is_processor_name
from pnc.frontend.gpensim.run import Evaluated, evaluate_defs, evaluate_main
from pnc.frontend.sources import file_sha256, source_name
from pnc.frontend.syntax import ModelDecl, ModuleDecl, ParsedFile, PrecisionDecl, VarDecl, unresolved_type
from pnc.frontend.gpensim.numbers import DEFAULT_PRECISION
from pnc.frontend.validate import build_model
from pnc.model import INT, EnumDecl, Literal, Logic, SourceFile


def read_gpensim(path: Path, roots=None):
    """-> (parsed files, warnings, sources, model name, migration score of the processor logic).  The
    model reads files inside `roots` only (pnc.frontend.sandbox; default: its own folder)."""
    folder = path if path.is_dir() else path.parent
    project = Project(folder, roots)
    evaluated, name = _evaluate(project, path)
    warnings: list[Diagnostic] = list(project.warnings) + list(evaluated.warnings)
    decls, infos = [], []
    for d in evaluated.defs:
        decl, info = read_def(d, warnings)
        decls.append(decl)
        infos.append(info)
    check_ports(infos)
    decls = with_place_ports(decls)
    places = [p.name for m in decls for p in m.places]
    transitions = [t.name for m in decls for t in m.transitions]
    raw, more = read_dynamics(evaluated, places, transitions)
    warnings += more
    files = read_processor_files(project, infos, warnings)
    logic = translate_processors(files, infos, decls, evaluated.global_info, raw.resources, raw.resources_at,
                                 project, evaluated.global_info_at)
    warnings += logic.warnings
    decls = [_with_arcs(m, logic.arcs.get(m.name, [])) for m in decls]
    plan = logic.colours
    if plan is not None:
        decls = [replace(m, places=tuple(replace(p, token_type=RECORD) if p.name in plan.places else p
                                         for p in m.places)) for m in decls]
    raw.m0 += [(place, n, evaluated.dynamics_call or decls[0].span, evaluated.dynamics_call or decls[0].span)
               for place, n in logic.m0]
    precision = model_precision(raw, transitions, logic.numbers)
    logic.items = _with_random_times(logic.items, random_firing_times(raw, transitions))
    modules = [*decls, *(i for i in logic.items if isinstance(i, ModuleDecl))]
    items: list[object] = list(modules) + [i for i in logic.items if not isinstance(i, ModuleDecl)]
    anchor = evaluated.pnstruct_at or decls[0].span
    if plan is not None:
        items.insert(0, plan.record(anchor))
        if TEXT in plan.slots.values():   # the strings the colours hold by position
            items.insert(0, EnumDecl(COLOUR_TEXT, (NO_COLOUR, *(colour_member(t) for t in plan.texts)), anchor))
    if precision != DEFAULT_PRECISION:
        items.append(PrecisionDecl(precision, anchor))
    if evaluated.main is not None:
        items.append(ModelDecl(name, "", tuple((m.name, m.span) for m in modules), anchor))
    colourless = None if plan is None else \
        (lambda place, at: plan.colourless(at) if place in plan.places else None)
    items += _priority_variables(raw, logic.priorities, logic.int_copies, evaluated.dynamics_call or anchor)
    items.append(dynamics_decl(raw, precision, transitions, warnings, evaluated.dynamics_call or anchor, colourless,
                               logic.priorities))
    source = project.display(evaluated.main or evaluated.defs[0].path)
    sources = [SourceFile(source_name(f, folder), file_sha256(f)) for f in project.used]
    files = _checked_logic(ParsedFile(str(source), tuple(items)), name, sources, warnings, logic.score)
    return files, warnings, sources, name, logic.score


def _priority_variables(raw, priorities: dict[str, str], copies: list[str], span) -> list:
    """`var priority_tX: int = <dyn.ip's value, else 0>;` for each priority the processors change,
    and the copies that keep a priority read before it changed."""
    given = {t: n for t, n, _, _ in raw.ip}
    return [VarDecl(var, unresolved_type("int"), Literal(given.get(t, 0), span=span, type=INT), span=span)
            for t, var in priorities.items()] + \
        [VarDecl(c, unresolved_type("int"), Literal(0, span=span, type=INT), span=span) for c in copies]


def _with_random_times(items: list, times: dict) -> list:
    """The logic blocks with the firing_time of each random firing-time string (drawn at every firing)."""
    items = [replace(i, firing_time=times[i.transition]) if isinstance(i, Logic) and i.transition in times else i
             for i in items]
    have = {i.transition for i in items if isinstance(i, Logic)}
    return items + [Logic(t, firing_time=expr, span=expr.span) for t, expr in times.items() if t not in have]


def _checked_logic(parsed: ParsedFile, name: str, sources, warnings: list[Diagnostic], score=None) -> list[ParsedFile]:
    """A safety net for the translator: a logic block that pnc's checks reject is left out, with
    the reason, rather than stopping the whole import (errors of the net itself still stop it)."""
    try:
        build_model([parsed], default_name=name, sources=sources)
        return [parsed]
    except PncError:
        pass
    base = [i for i in parsed.items if not isinstance(i, Logic)]
    build_model([ParsedFile(parsed.path, tuple(base))], default_name=name, sources=sources)
    kept: list[Logic] = []
    for block in (i for i in parsed.items if isinstance(i, Logic)):
        try:
            build_model([ParsedFile(parsed.path, tuple(base + kept + [block]))], default_name=name, sources=sources)
            kept.append(block)
        except PncError as problem:
            if score is not None:
                score.drop(block.transition)
            first = problem.diagnostics[0]
            warnings.append(Diagnostic("warning", f"the logic pnc translated for '{block.transition}' does not pass "
                                       f"pnc's checks ({first.message}); '{block.transition}' keeps none of it",
                                       first.span, "write its logic in pnc's DSL (docs/gpensim.md, 'Processor files')"))
    return [ParsedFile(parsed.path, tuple(base + kept))]


def _evaluate(project: Project, path: Path) -> tuple[Evaluated, str]:
    if path.is_dir():
        mains = project.main_candidates()
        if len(mains) > 1:
            listing = ", ".join(m.name for m in mains)
            raise error(f"'{path}' holds several main simulation files (scripts calling pnstruct): {listing}",
                        project.pnstruct_span(mains[1]), f"give the one to read: pnc check {project.display(mains[0])}")
        if mains:
            return evaluate_main(project, mains[0]), path.resolve().name
        defs = project.def_candidates()
        for broken in sorted(project.broken) if not defs else ():  # the main file gone wrong, most likely
            project.peek(broken, strict=True)                       # its syntax error, at its line
        if not defs:
            raise _no_model_in(project, path)
        return evaluate_defs(project, defs), path.resolve().name
    mfile = project.parse(path)
    if mfile.script or is_main(mfile):
        return evaluate_main(project, path), path.stem
    if is_processor_name(path.stem) and not is_def(mfile):
        raise error(f"'{path.name}' is a GPenSIM processor file, not a model", Span(str(path), 0, 0),
                    "give the model's folder or its main simulation file")
    if not is_def(mfile):
        raise error(f"no GPenSIM DEF file (png.set_of_Ps ...) in '{path}'", Span(str(path), 0, 0),
                    "a DEF file is a function that sets set_of_Ps, set_of_Ts and set_of_As")
    evaluated = evaluate_defs(project, [path])
    return evaluated, module_name(evaluated.defs[0].name)


def _no_model_in(project: Project, path: Path) -> PncError:
    """A folder with neither a main file nor a DEF file: located at its first script, which is
    most likely the main file with its pnstruct call gone (a slip, or a mutant of the fuzzer)."""
    message = f"no GPenSIM DEF file (png.set_of_Ps ...) and no main simulation file in '{path}'"
    scripts = project.scripts()
    if not scripts:
        return error(message, Span(str(path), 0, 0))
    return error(message, Span(str(project.display(scripts[0])), 1, 1),
                 f"'{scripts[0].name}' is a script but calls no pnstruct, so it is not a main file: a main file "
                 "builds the net with pns = pnstruct('name_pdf') (or pnstruct({...}))")


def _with_arcs(module: ModuleDecl, arcs: list) -> ModuleDecl:
    if not arcs:
        return module
    return replace(module, arcs=module.arcs + tuple(arcs))
