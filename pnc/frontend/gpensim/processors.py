"""Processor files -> pnc logic: guards, `on start`, `on complete`, variables.

Which processors GPenSIM v10 runs for a transition t (firing_preconditions,
firing_postactions), in this order:
- `t_pre` / `t_post`;
- `MOD_<module>_PRE` / `_POST` when t is in a module (a DEF with set_of_Ports,
  named by its PN_name);
- `COMMON_PRE` / `COMMON_POST` when t is in no module, or is one of its ports.
All pre-processors run, each on the state the previous ones left, and t fires
only if every one says `fire`.  pnc.frontend.gpensim.symbolic runs them for
each transition; here the result becomes
- the guard: the condition under which they all say fire;
- `on start`: the `global_info` assignments they make (pnc runs them once,
  when the firing starts; a pre-processor that assigns on an attempt that
  does not fire is outside the subset: GPenSIM would assign at every attempt);
- `on complete`: the post-processors' assignments;
- resources (`dyn.re`): each becomes a place holding its free instances;
  `requestSR({'R', n})` an arc R -> t of weight n, `release()` in t's
  post-processor an arc t -> R (`release('tX')`: the instances tX took);
- `global_info` fields the processors assign: variables (a string-valued one
  an enum); fields they only read: constants; `timesfired('tX')`: a counter.
A statement outside the subset costs only itself (symbolic.Executor.leave_out
names it with file:line:col, the reason and its effect on the run); what
still cannot be translated as a whole (resources taken on some paths only, a
selection not handed to the transition ...) costs the transition its logic,
reported at the construct.  `MigrationScore` counts the transitions by how
much of their logic came along, for `pnc check`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from pnc.errors import NO_SPAN, Diagnostic, PncError, Span
from pnc.frontend.gpensim.net import GpensimModule
from pnc.frontend.gpensim.numbers import number_expr
from pnc.frontend.gpensim.project import Project, is_main
from pnc.frontend.gpensim.draws import (draws_in, drawn_declaration, hoist, repeated_draw, site_of,
                                        text_array_declaration)
from pnc.frontend.gpensim.colours import OUTPUT, ColourPlan, painting, plan_colours, select_of, selections_of
from pnc.frontend.gpensim.functions import CALLS
from pnc.frontend.gpensim.paths import (
    TEXT, ArrayField, Const, Context, Leaf, Omission, Processor, Untranslatable, Variable, enum_member, identifier,
)
from pnc.frontend.gpensim.symbolic import COLOUR_TEXT, DRAWN, Executor
from pnc.frontend.matlab.syntax import Apply, Assign, Field, Ident, MFile, String, walk
from pnc.frontend.matlab.builtins import FUNCTIONS
from pnc.frontend.matlab.values import Cell, Drawn, NumArray, Struct, Value, format_number, is_whole
from pnc.frontend.syntax import ConstDecl, ModuleDecl, VarDecl, unresolved_type
from pnc.model.arcs import ArcKind
from pnc.model.visit import walk as walk_expr
from pnc.model import BOOL, INT, Arc, Assign as PncAssign, Binary, Call, Conditional, EnumDecl, Expr, If, Literal, \
    Logic, Name, Place, Port, Unary

RESOURCE_MODULE = "resources"
#: translations of one pre-processor, each without one more draw that its guard reads twice
MAX_REDRAWS = 8


@dataclass
class ProcessorFiles:
    common_pre: Processor | None = None
    common_post: Processor | None = None
    module_pre: dict[str, Processor] = field(default_factory=dict)
    module_post: dict[str, Processor] = field(default_factory=dict)
    pre: dict[str, Processor] = field(default_factory=dict)
    post: dict[str, Processor] = field(default_factory=dict)

    def all(self) -> list[Processor]:
        found = [p for p in (self.common_pre, self.common_post) if p]
        for table in (self.module_pre, self.module_post, self.pre, self.post):
            found += list(table.values())
        return found


@dataclass
class Translation:
    items: list = field(default_factory=list)          # VarDecl, ConstDecl, EnumDecl, Logic, the resource module
    arcs: dict[str, list] = field(default_factory=dict)  # module -> extra arcs (resource arcs of its transitions)
    warnings: list[Diagnostic] = field(default_factory=list)
    numbers: list[float] = field(default_factory=list)   # decimals the logic writes (for the precision)
    m0: list[tuple[str, int]] = field(default_factory=list)
    colours: ColourPlan | None = None                    # the colour set, when the processors use colours
    score: MigrationScore | None = None                  # how much of the processor logic came along
    priorities: dict[str, str] = field(default_factory=dict)  # transition -> its priority variable (priorset)
    int_copies: list[str] = field(default_factory=list)  # an int variable's value read before it changed


@dataclass
class MigrationScore:
    """The transitions that have processor files, by how much of their logic pnc translated: all of
    it, all but some statements (each named in a warning), or none (the reason named)."""

    fully: list[str] = field(default_factory=list)
    partly: list[str] = field(default_factory=list)
    not_at_all: list[str] = field(default_factory=list)

    def drop(self, transition: str) -> None:
        """A transition whose translated logic did not pass pnc's checks after all."""
        for group in (self.fully, self.partly):
            if transition in group:
                group.remove(transition)
        if transition not in self.not_at_all:
            self.not_at_all.append(transition)

    @property
    def total(self) -> int:
        return len(self.fully) + len(self.partly) + len(self.not_at_all)

    def line(self) -> str:
        """The one-line score `pnc check` prints."""
        share = f" ({100 * len(self.fully) / self.total:.0f} %)" if self.total else ""
        return (f"migration: {len(self.fully)} of {self.total} transitions with processor files translated fully"
                f"{share}, {len(self.partly)} partly, {len(self.not_at_all)} not at all")


def read_processor_files(project: Project, infos: list[GpensimModule], warnings: list[Diagnostic]) -> ProcessorFiles:
    transitions = {t for m in infos for t in m.transitions}
    modules = {m.gpensim_name for m in infos if m.is_module}
    files = ProcessorFiles()
    for path in project.processor_files():
        processor = _load(project, path, warnings)
        if processor is None:
            continue
        stem = path.stem
        if stem in ("COMMON_PRE", "COMMON_POST"):
            setattr(files, stem.lower(), processor)
        elif stem.startswith("MOD_") and stem.endswith(("_PRE", "_POST")):
            name = stem[4:stem.rindex("_")]
            if name not in modules:
                warnings.append(Diagnostic("warning", f"'{path.name}' names no module of the model ('{name}': a "
                                           "module is a DEF with set_of_Ports, named by its PN_name); GPenSIM "
                                           "does not run it", processor.function.span))
                continue
            (files.module_pre if stem.endswith("_PRE") else files.module_post)[name] = processor
        else:
            name = stem[:stem.rindex("_")]
            if name not in transitions:
                warnings.append(Diagnostic("warning", f"'{path.name}' names no transition of the model "
                                           f"('{name}'); GPenSIM does not run it", processor.function.span))
                continue
            (files.pre if stem.endswith("_pre") else files.post)[name] = processor
    return files


def _load(project: Project, path: Path, warnings: list[Diagnostic]) -> Processor | None:
    try:
        mfile: MFile = project.parse(path)
    except PncError as problem:
        first = problem.diagnostics[0]
        warnings.append(Diagnostic("warning", f"pnc cannot read the processor file '{path.name}': {first.message}; "
                                   "it is not translated", first.span))
        return None
    if is_main(mfile):
        return None   # a main simulation file named like a processor (msf_pre.m): GPenSIM runs no such transition
    if not mfile.is_function_file:
        warnings.append(Diagnostic("warning", f"'{path.name}' is a script; GPenSIM calls processor files as "
                                   "functions, and pnc does not translate it", Span(mfile.path, 1, 1)))
        return None
    kind = "pre" if path.stem.upper().endswith("_PRE") else "post"
    return Processor(mfile.functions[0], mfile.path, kind)


def chains(files: ProcessorFiles, infos: list[GpensimModule], transition: str):
    """(pre-processors, post-processors) GPenSIM runs for `transition`, in its order."""
    module = next((m for m in infos if m.is_module and transition in m.transitions), None)
    common = module is None or transition in module.ports
    pre = [files.pre.get(transition), files.module_pre.get(module.gpensim_name) if module else None,
           files.common_pre if common else None]
    post = [files.post.get(transition), files.module_post.get(module.gpensim_name) if module else None,
            files.common_post if common else None]
    return [p for p in pre if p], [p for p in post if p]


# --------------------------------------------------------------------------
# The translation


class _Translator:
    def __init__(self, files: ProcessorFiles, infos, decls: list[ModuleDecl], global_info: Struct,
                 resources: Value, resources_at: Span | None, project: Project,
                 global_info_at: dict[str, Span] | None = None):
        self.files, self.infos, self.decls, self.project = files, infos, decls, project
        self.global_info, self.global_info_at = global_info, global_info_at or {}
        self.out = Translation()
        self.places = {p.name for m in decls for p in m.places}
        self.transitions = [t.name for m in decls for t in m.transitions]
        self.inputs = {t: {} for t in self.transitions}
        self.outputs: dict[str, set[str]] = {t: set() for t in self.transitions}
        for m in decls:
            for arc, weight, _, _ in m.arcs:
                if arc.kind is ArcKind.NORMAL and arc.target in self.inputs and arc.source in self.places:
                    self.inputs[arc.target][arc.source] = weight.value
                if arc.kind is ArcKind.NORMAL and arc.source in self.outputs and arc.target in self.places:
                    self.outputs[arc.source].add(arc.target)
        self.plan: ColourPlan | None = None
        self._painting: str | None = None   # the transition whose `on start` paints its output token
        self.caps: dict[str, int] = {}      # resource -> the uses MAX_CAP leaves it (all instances)
        self.resources = self.read_resources(resources, resources_at)
        self._helpers: dict[str, object] = {}
        # names taken, so the variable of a number drawn once gets a name of its own (draws.hoist)
        self._drawn_names = set(self.places) | set(self.transitions) | {n for n, _ in global_info.fields}
        self._redrawn: set = set()   # draws made more than once on one path (Context.redrawn)
        self.assigned_fields = self.fields_assigned()

    # ---- what the processors share
    def read_resources(self, value: Value, span: Span | None) -> dict[str, tuple[int, Span]]:
        if value is None:
            return {}
        items = list(value.data) if isinstance(value, Cell) else []
        if len(items) % 3 or not items:
            self.warn("dyn.re must list 'resource', instances, MAX_CAP triples; ignored", span)
            return {}
        found = {}
        for i in range(0, len(items), 3):
            name, instances, cap = items[i:i + 3]
            if not isinstance(name, str) or not isinstance(instances, (float, int)) or not is_whole(instances):
                self.warn(f"dyn.re: '{name}' needs a whole number of instances; ignored", span)
                continue
            if isinstance(cap, (float, int)) and not isinstance(cap, bool) and not math.isinf(cap):
                self.read_cap(str(name), int(instances), cap, span)
            found[str(name)] = (int(instances), getattr(name, "span", span))
        return found

    def read_cap(self, name: str, instances: int, cap: float, span: Span | None) -> None:
        """MAX_CAP: each instance of the resource may be used `cap` times in all.  pnc counts the uses
        left in a place of their own (`R_uses`, never refilled), taken with the resource: exact for
        one instance; for several, the uses of all instances are counted together."""
        if math.isnan(cap) or cap != int(cap) or cap < 0:  # (int(NaN) raises)
            self.warn(f"resource '{name}': MAX_CAP {cap:g} is not a whole number of uses; ignored", span)
            return
        self.caps[name] = instances * int(cap)
        if instances > 1:
            self.warn(f"resource '{name}': MAX_CAP {cap:g} is a limit per instance; pnc counts the {instances} "
                      f"instances' uses together ({instances * int(cap)} in all), so an instance may be used "
                      "more often than GPenSIM lets it while another is used less", span)

    def bodies(self) -> list:
        """The bodies of the processors and of the helper functions they call (transitively)."""
        found, seen = [], set()
        pending = [p.function for p in self.files.all()]
        while pending:
            function = pending.pop()
            if id(function) in seen:
                continue
            seen.add(id(function))
            found.append(function.body)
            for node in walk(function.body):
                name = node.base.name if isinstance(node, Apply) and isinstance(node.base, Ident) else \
                    node.name if isinstance(node, Ident) else None
                helper = self.find_function(name) if name else None
                if helper is not None:
                    pending.append(helper[0])
        return found

    def fields_assigned(self) -> dict[str, list[Value]]:
        """global_info fields the processors (and their helpers) assign, with the string constants they
        assign to them."""
        fields: dict[str, list[Value]] = {}
        for body in self.bodies():
            for node in walk(body):
                if isinstance(node, Assign):
                    for target in node.targets:
                        if isinstance(target, Apply) and isinstance(target.base, Field):  # X(end) = []
                            target = target.base
                            if not isinstance(self.global_info.get(target.name), (NumArray, Drawn)):
                                continue   # not an array pnc knows: read as before, its reason named
                        if isinstance(target, Field) and isinstance(target.base, Ident) and \
                                target.base.name == "global_info":
                            values = fields.setdefault(target.name, [])
                            if isinstance(node.value, String):
                                values.append(node.value.value)
        return fields

    def array_fields(self) -> dict[str, ArrayField]:
        """The global_info fields processors assign that start as a row or column of numbers: they
        become ArrayFields (processors can only shorten them; anything else is named where it is)."""
        arrays = {}
        for name in self.assigned_fields:
            initial = self.global_info.get(name)
            base = identifier(name)
            if isinstance(initial, NumArray) and min(initial.rows, initial.cols) == 1 and \
                    all(math.isfinite(v) for v in initial.data):
                arrays[name] = ArrayField(name, tuple(initial.data), f"{base}_first", f"{base}_last")
            elif isinstance(initial, Drawn) and all(not isinstance(v, str) for v in initial.stages[0][-1]):
                arrays[name] = ArrayField(name, (), f"{base}_first", f"{base}_last", initial, base)
        return arrays

    def variables(self, types: dict[str, str]) -> tuple[dict[str, Variable], dict[str, tuple[str, ...]]]:
        variables, enums = {}, {}
        arrays = self.array_fields()
        for name, strings in self.assigned_fields.items():
            if name in arrays:
                continue
            initial = self.finite(name, self.global_info.get(name), "starts as")
            if isinstance(initial, str) or strings:
                members = tuple(dict.fromkeys(enum_member(str(s)) for s in [initial, *strings] if isinstance(s, str)))
                enum = identifier(name[:1].upper() + name[1:] + "Value")
                enums[enum] = members
                variables[name] = Variable(identifier(name), f"enum:{enum}")
            elif isinstance(initial, bool):
                variables[name] = Variable(identifier(name), "bool")
            else:
                whole = isinstance(initial, (float, int)) and float(initial) == int(initial) if initial is not None \
                    and not isinstance(initial, (NumArray, Cell, Struct)) else initial is None
                variables[name] = Variable(identifier(name), types.get(name, "int" if whole else "fixed"))
        return variables, enums

    def find_function(self, name: str):
        """A helper function a processor calls: a local function of a processor file, or a file."""
        if name not in self._helpers:
            self._helpers[name] = self._find_function(name)
        return self._helpers[name]

    def _find_function(self, name: str):
        if name in FUNCTIONS or name in CALLS or name in ("global_info", "transition", "fire"):
            return None
        for processor in self.files.all():
            local = self.project.parsed.get(Path(processor.file).resolve())
            if local is not None and local.function(name) is not None and local.functions[0].name != name:
                return local.function(name), processor.file
        mfile = self.project.find_parsed(name)
        if mfile is not None and mfile.is_function_file:
            return mfile.functions[0], mfile.path
        return None

    def warn(self, message: str, span: Span | None, hint: str | None = None) -> None:
        self.out.warnings.append(Diagnostic("warning", message, span or Span("<dyn.re>", 0, 0), hint))

    # ---- one pass over every transition
    def run(self) -> Translation:
        types: dict[str, str] = {}
        slots: tuple[dict, set, bool] = ({}, set(), False)
        for _ in range(5):  # a variable assigned a fixed value is widened from int to fixed, then all again;
            context, results = self.translate_all(types, slots)   # so are the kinds of colour positions
            unwritten = slots[2] or bool(context.slot_reads) and not context.painted
            decided = (_slot_kinds(context.slot_uses) if not unwritten else {}, context.slot_texts, unwritten)
            if not context.widen and decided == slots:
                break
            types.update(context.widen)
            slots = decided
        self.assemble(context, results)
        return self.out

    def translate_all(self, types, slots: tuple[dict, set, bool] = ({}, set(), False)):
        variables, enums = self.variables(types)
        constants = {n: v for n, v in self.global_info.fields if n not in variables}
        if slots[1]:
            enums[COLOUR_TEXT] = tuple(sorted(slots[1]))
        context = Context("", {}, self.places, set(self.transitions), variables, constants, enums,
                          set(self.resources), {}, self.find_function)
        context.arrays = self.array_fields()
        context.slot_types = dict(slots[0])
        context.unwritten = slots[2]
        results = {}
        for transition in self.transitions:
            pre, post = chains(self.files, self.infos, transition)
            if not pre and not post:
                continue
            context.transition, context.inputs = transition, self.inputs[transition]
            try:
                results[transition] = (self.translate_drawing(context, pre), self.translate(context, post))
            except Untranslatable as problem:
                results[transition] = problem
        return context, results

    def translate_drawing(self, context: Context, processors: list[Processor]):
        """`translate`, again without each random draw whose number the guard reads twice (that
        statement is then left out, named, as any statement outside the subset)."""
        for _ in range(MAX_REDRAWS):
            result = self.translate(context, processors)
            repeated = None if result is None else self.read_twice(result)
            if repeated is None:
                return result
            context.undrawn.add((context.transition, repeated.file, repeated.line, repeated.column))
        return result

    def read_twice(self, result) -> Span | None:
        """A draw whose number the guard reads twice, or the guard and what the firing does both read
        (the guard draws at every loop, `on start` once per firing): None if there is none."""
        guard = _fold(self.guard(*result))
        in_guard = {site_of(call) for call in draws_in(guard)}
        effects = tuple(stmt for leaf in _leaves(result[1]) for stmt in leaf.path.effects)
        shared = [call.span for call in draws_in(effects) if site_of(call) in in_guard]
        return repeated_draw(guard) or (shared[0] if shared else None)

    def translate(self, context: Context, processors: list[Processor]):
        if not processors:
            return None
        executor = Executor(context, processors)
        tree = executor.run()
        return executor, tree

    # ---- the pnc syntax
    def assemble(self, context: Context, results) -> None:
        acquired: dict[str, list[tuple[str, int]]] = {}
        logic: dict[str, tuple] = {}
        self.plan = self.out.colours = self.colour_plan(results, context)
        self._redrawn = context.redrawn
        for transition, result in results.items():
            if isinstance(result, Untranslatable):
                self.report(transition, result)
                continue
            try:
                logic[transition] = self.logic_parts(transition, result)
            except Untranslatable as problem:
                self.report(transition, problem)
                continue
            acquired[transition] = logic[transition][3]
        self.out.score = self.omissions(context, results, logic)
        for transition, (guard, on_start, on_complete, takes, releases, span, _) in logic.items():
            self.resource_arcs(transition, takes, releases, acquired, span)
        counters = dict(context.counters)
        outputs = self.plan.outputs if self.plan else set()
        for transition, (guard, on_start, on_complete, _, _, span, selects) in logic.items():
            if transition in counters:
                on_complete = (_increment(counters.pop(transition), span),) + on_complete
            output = OUTPUT if transition in outputs else None
            if guard is not None or on_start or on_complete or selects or output:
                self.out.items.append(Logic(transition, tuple(selects), guard, None, on_start, on_complete, span,
                                            output))
        for transition, counter in counters.items():
            span = Span("<timesfired>", 0, 0)
            self.out.items.append(Logic(transition, (), None, None, (), (_increment(counter, span),), span,
                                        OUTPUT if transition in outputs else None))
        for transition in sorted(outputs - set(logic) - set(counters), key=self.transitions.index):
            self.out.items.append(Logic(transition, output=OUTPUT, span=Span("<colours>", 0, 0)))
        self.declarations(context, _names_in(i for i in self.out.items if isinstance(i, Logic)))
        used = _names_in(i for i in self.out.items if isinstance(i, Logic))
        self.out.priorities = {t: v for t, v in context.priorities.items() if v in used}
        self.out.int_copies = sorted(c for c in context.int_copies if c in used)
        self.out.numbers += context.numbers
        self.dropped(context)

    def omissions(self, context: Context, results, logic) -> MigrationScore:
        """One warning per statement left out of a transition that keeps the rest of its logic, and the
        migration score."""
        score = MigrationScore()
        costly = [o for key, o in context.omitted.items() if o.locals_only is None or key in context.read_left_out]
        partial = {o.transition for o in costly}
        for transition in results:
            group = score.not_at_all if transition not in logic else \
                score.partly if transition in partial else score.fully
            group.append(transition)
        for key, omission in context.omitted.items():
            if omission.transition not in logic:
                continue
            if omission in costly:
                what = "translates this statement of the processor logic of '{}' approximately" if omission.kept \
                    else "leaves out this statement of the processor logic of '{}'"
                self.out.warnings.append(Diagnostic(
                    "warning", f"pnc {what.format(omission.transition)}: {omission.reason}; {omission.effect}",
                    omission.span, "the rest of its logic is translated; write this part in pnc's DSL "
                    "(docs/gpensim.md, 'Processor files')"))
            else:  # it sets local variables nothing reads: leaving it out changes nothing
                names = ", ".join(f"'{n}'" for n in omission.locals_only)
                self.out.warnings.append(Diagnostic(
                    "warning", f"pnc leaves out this statement of the processor logic of '{omission.transition}': "
                    f"{omission.reason}; nothing reads {names} afterwards, so the run is the same", omission.span))
        return score

    def report(self, transition: str, problem: Untranslatable) -> None:
        self.out.warnings.append(Diagnostic(
            "warning", f"pnc cannot translate the processor logic of '{transition}': {problem.reason}; "
            f"'{transition}' keeps none of it", problem.span,
            "write its logic in pnc's DSL (docs/gpensim.md, 'Processor files')"))

    def logic_parts(self, transition: str, result):
        (pre, post) = result
        guard, on_start, takes, span, selects = None, (), [], Span("<processor>", 0, 0), []
        if pre is not None:
            executor, tree = pre
            span = executor.processors[0].function.span
            self.check_leaves(executor, tree, transition)
            guard = _simplify_guard(self.guard(executor, tree))
            if self.plan is not None:
                found, takes = selections_of(self.firing(executor, tree), transition, executor.c.omitted)
                selects = [select_of(s, self.plan, takes) for s in found]
            self._painting = transition if self.plan is not None and transition in self.plan.outputs else None
            on_start = self.statements(tree, executor) or ()
            self._painting = None
            takes = self.acquisitions(executor, tree)
            early = self.releases(tree, executor)
        on_complete, releases = (), []
        if post is not None:
            executor, tree = post
            span = span if pre is not None else executor.processors[0].function.span
            on_complete = self.statements(tree) or ()
            releases = self.releases(tree)
        if pre is not None:
            releases = sorted(set(releases) | set(early))
        on_start, on_complete = self.drawn_once(transition, guard, on_start, on_complete)
        return guard, on_start, on_complete, takes, releases, span, selects

    def drawn_once(self, transition: str, guard, on_start: tuple, on_complete: tuple) -> tuple[tuple, tuple]:
        """`on start` and `on complete` with each number drawn once and read several times drawn
        into a variable of its own (pnc.frontend.gpensim.draws).  A number the guard also reads was
        left out before (read_twice); one that reaches here anyway is not translated."""
        in_guard = {site_of(call) for call in draws_in(guard)}
        shared = [call for call in draws_in((on_start, on_complete)) if site_of(call) in in_guard]
        if shared:
            raise Untranslatable("the random number drawn here is read by the guard and by what the firing does "
                                 "(pnc would draw it again for each; GPenSIM draws it once)", shared[0].span)
        blocks = []
        for block in (on_start, on_complete):
            block, declarations, problem = hoist(block, transition, self._drawn_names, self._redrawn)
            if problem is not None:
                raise Untranslatable("the random number drawn here is read in more than one place, and drawn with "
                                     "other arguments on another path or more than once on one (a loop, a helper "
                                     "called twice): pnc cannot tell whose number each read is", problem)
            self.out.items += declarations
            blocks.append(block)
        return blocks[0], blocks[1]

    def firing(self, executor: Executor, tree) -> list:
        """The paths through a pre-processor tree on which the transition fires."""
        return [leaf.path for leaf in _leaves(tree) if self.fire_of(executor, leaf) != Const(False)]

    def colour_plan(self, results, context: Context) -> ColourPlan | None:
        paths = {t: self.firing(*r[0]) for t, r in results.items()
                 if not isinstance(r, Untranslatable) and r[0] is not None}
        plan = plan_colours(paths, {t: set(i) for t, i in self.inputs.items()}, self.outputs)
        if plan is not None:
            plan.slots = dict(context.slot_types)
            plan.texts = tuple(sorted(context.slot_texts)) if TEXT in plan.slots.values() else ()
            self.positions_read(context, paths)
        return plan

    def positions_read(self, context: Context, paths: dict) -> None:
        """A colour read by position (colors{k}) is GPenSIM's only if every token the place can hold
        has its colours in that order: made under override (GPenSIM sorts a union), with the kind of
        value pnc holds there.  Each reader that may see another token is named, approximately."""
        def named(transition: str, span: Span, why: str) -> None:
            context.omitted.setdefault((transition, span.file, span.line, span.column), Omission(
                transition, span, f"colours read back by position (colors{{k}}) from a place {why}",
                "pnc reads the positions such a token would have under override; GPenSIM's may differ", kept=True))
        for (reader, place), span in context.slot_reads.items():
            for writer in sorted(t for t, out in self.outputs.items() if place in out):
                plain = writer not in paths and not chains(self.files, self.infos, writer)[0]
                firing = paths.get(writer, [])
                if plain or not all(p.override for p in firing):   # GPenSIM's union of colours is sorted
                    named(reader, span, f"that '{writer}' fills without override (GPenSIM sorts the union of "
                          "the colours then)" if not plain else f"that '{writer}' fills with the colours it takes "
                          "(no pre-processor: GPenSIM sorts their union)")
                    break
        for (reader, place, k), span in context.slot_text_reads.items():
            writers = [t for t, out in self.outputs.items() if place in out]
            if any(TEXT in context.slot_writes.get((w, k), ()) for w in writers):
                named(reader, span, f"where colour {k} may be a string, which pnc holds as a number there")
        for (writer, k), kinds in context.slot_writes.items():
            kind = context.slot_types.get(k, TEXT)
            clash = any((w == TEXT) != (kind == TEXT) and w != "numtext" for w in kinds)
            read = any(place in self.outputs.get(writer, ()) for (_, place) in context.slot_reads)
            if clash and read:
                span = next(iter(context.slot_reads.values()))
                named(writer, paths[writer][0].colours[-1] if paths.get(writer) and paths[writer][0].colours
                      else span, f"fed by new_color with colour {k} of the other kind ({'a string' if kind != TEXT else 'a number'}) than pnc holds there")

    def fire_of(self, executor: Executor, leaf: Leaf):
        total = Const(True)
        for value, span in leaf.path.fires:
            total = executor.combine_logic("and", total, leaf.path.known(executor.truth(value, span)), span)
        return total

    def check_leaves(self, executor: Executor, tree, transition: str) -> None:
        for leaf in _leaves(tree):
            fire = self.fire_of(executor, leaf)
            if leaf.path.effects and not (isinstance(fire, Const) and fire.value):
                span = leaf.path.first_effect
                key = (transition, span.file, span.line, span.column)
                executor.c.omitted.setdefault(key, Omission(
                    transition, span, "this assignment also runs on attempts where the pre-processors do not let "
                    f"'{transition}' fire", "pnc makes it when a firing starts (`on start`), where GPenSIM makes "
                    "it at every attempt, every loop", kept=True))

    def guard(self, executor: Executor, tree) -> Expr:
        if isinstance(tree, Leaf):
            fire = self.fire_of(executor, tree)
            return Literal(bool(fire.value), type=BOOL) if isinstance(fire, Const) else fire.g
        return Conditional(tree.condition.g, self.guard(executor, tree.then), self.guard(executor, tree.otherwise),
                           span=tree.span)

    def statements(self, tree, executor: Executor | None = None, start: int = 0) -> tuple | None:
        """The actions of the tree, from its `start`-th assignment on; None for a branch that
        cannot start (every leaf says no fire): `on start` runs only after the guard held, so
        such branches need no `if`.  The assignments made before a fork come first, once, and
        the fork's condition is read where the fork was (its `q` view)."""
        if isinstance(tree, Leaf):
            if executor is not None and self.fire_of(executor, tree) == Const(False):
                return None
            at = (tree.path.colours or [Span("<processor>", 0, 0)])[-1]
            paint = painting(tree.path, self.plan, at) if self._painting else ()
            return tuple(tree.path.effects[start:]) + paint
        head = tuple(next(_leaves(tree)).path.effects[start:tree.effects_before])
        then = self.statements(tree.then, executor, tree.effects_before)
        otherwise = self.statements(tree.otherwise, executor, tree.effects_before)
        if then is None and otherwise is None:
            return None
        if then is None or otherwise is None:
            return head + (otherwise if then is None else then)
        if not then and not otherwise:
            return head
        return head + (If(tree.condition.q, then, otherwise, span=tree.span),)

    def acquisitions(self, executor: Executor, tree) -> list[tuple[str, int]]:
        found = None
        requests = [s for leaf in _leaves(tree) for _, _, s in leaf.path.acquired]
        for leaf in _leaves(tree):
            fire = self.fire_of(executor, leaf)
            if isinstance(fire, Const) and not fire.value or leaf.path.stopped:
                continue   # a path that does not fire, or stops the run (error): it takes nothing
            taken = sorted((r, n) for r, n, _ in leaf.path.acquired)
            if found is not None and taken != found:
                span = requests[0] if requests else executor.processors[0].function.span
                raise Untranslatable("the resources it requests differ from one run to the next; pnc takes "
                                     "resources with arcs, the same on every firing", span)
            found = taken
        return found or []

    def releases(self, tree, executor: Executor | None = None) -> list[str]:
        """The transitions whose resources the tree gives back, the same on every path (of a
        pre-processor: every path on which the transition fires)."""
        found = None
        for leaf in _leaves(tree):
            if executor is not None and self.fire_of(executor, leaf) == Const(False) or leaf.path.stopped:
                continue
            released = sorted({owner for owner, _ in leaf.path.released})
            if found is not None and released != found:
                span = (leaf.path.released or [(None, Span("<post>", 0, 0))])[0][1]
                raise Untranslatable("it releases resources on some runs only; pnc returns resources with arcs, "
                                     "the same on every firing", span)
            found = released
        return found or []

    def resource_arcs(self, transition, takes, releases, acquired, span) -> None:
        module = next(m.name for m in self.decls if any(t.name == transition for t in m.transitions))
        arcs = self.out.arcs.setdefault(module, [])
        for resource, count in takes:
            arcs.append(_arc(self.resource_place(resource), transition, count, span))
            if resource in self.caps:
                arcs.append(_arc(self.uses_place(resource), transition, count, span))
        for owner in releases:
            for resource, count in acquired.get(owner, []):
                arcs.append(_arc(transition, self.resource_place(resource), count, span))

    def uses_place(self, resource: str) -> str:
        names = self.places | set(self.transitions) | set(self.resources)
        name = f"{resource}_uses"
        return name if name not in names else f"{resource}_resource_uses"

    def resource_place(self, resource: str) -> str:
        names = self.places | set(self.transitions)
        return resource if resource not in names else f"{resource}_resource"

    def declarations(self, context: Context, used: set[str]) -> None:
        """The variables, enums and constants the translated logic uses (a field only an
        untranslated processor assigns is not declared: nothing would read it)."""
        variables = {n: v for n, v in context.variables.items() if v.name in used}
        enums = {v.type[5:] for v in variables.values() if v.type.startswith("enum:")}
        for enum, members in context.enums.items():
            if enum in enums:
                self.out.items.append(EnumDecl(enum, members, Span("<global_info>", 0, 0)))
        for name, variable in variables.items():
            initial, span = self.global_info.get(name), self.field_span(name)
            self.out.items.append(VarDecl(variable.name, _type_of(variable),
                                          self.initial(initial, variable, context.enums, span), span=span))
        for name in sorted(context.used_constants):
            value = self.finite(name, context.constants[name], "is")
            if isinstance(value, (float, int)) and not isinstance(value, bool) and value != int(value):
                self.out.numbers.append(float(value))
            self.out.items.append(ConstDecl(name, None, _literal(value, self.field_span(name)), self.field_span(name)))
        for array in context.arrays.values():
            span = self.field_span(array.name)
            for cursor, initial in ((array.first, 1), (array.last, array.length)):
                if cursor in used:  # (popped from the end only: the first element never moves)
                    self.out.items.append(VarDecl(cursor, unresolved_type("int"), Literal(initial, type=INT),
                                                  span=span))
            if array.drawn is not None and (array.first in used or array.last in used):
                self.out.items.append(drawn_declaration(array, span))
        for name, (array, enum, members, drawn) in context.text_arrays.items():  # shuffled rows of strings
            span = self.field_span(name)
            self.out.items.append(EnumDecl(enum, tuple(m for _, m in members), span))
            self.out.items.append(text_array_declaration(array, enum, dict(members), drawn, span))
        for counter in sorted(context.counters.values()):
            self.out.items.append(VarDecl(counter, unresolved_type("int"), Literal(0, type=INT),
                                          span=Span("<timesfired>", 0, 0)))
        if self.resources:
            places = tuple(Place(self.resource_place(r), s) for r, (_, s) in self.resources.items())
            places += tuple(Place(self.uses_place(r), s) for r, (_, s) in self.resources.items() if r in self.caps)
            ports = tuple(Port(p.name, "inout", p.span) for p in places)
            self.out.items.append(ModuleDecl(RESOURCE_MODULE, "GPenSIM's resources (dyn.re)", places, (), (), ports,
                                             (), (), (), places[0].span))
            self.out.m0 = [(self.resource_place(r), n) for r, (n, _) in self.resources.items() if n]
            self.out.m0 += [(self.uses_place(r), self.caps[r]) for r in self.resources if self.caps.get(r)]

    def finite(self, name: str, value: Value, verb: str) -> Value:
        """A global_info number the translated logic holds: Inf and NaN have no int64 or
        fixed-point value, so they are a located error (GPenSIM's doubles take them)."""
        if isinstance(value, float) and not math.isfinite(value):
            raise PncError(Diagnostic("error", f"global_info.{name} {verb} {format_number(value)}, which pnc's int "
                                      "and fixed-point values cannot hold", self.global_info_at.get(name, NO_SPAN),
                                      "give it a finite value (the processors that read or assign it become pnc "
                                      "logic)"))
        return value

    def field_span(self, name: str) -> Span:
        """Where the main file assigns global_info.`name` (what a problem with its value points at)."""
        return self.global_info_at.get(name, Span("<global_info>", 0, 0))

    def initial(self, value: Value, variable: Variable, enums: dict[str, tuple[str, ...]], span: Span) -> Expr:
        if variable.type.startswith("enum:"):
            return Name(enum_member(value) if isinstance(value, str) else enums[variable.type[5:]][0])
        if variable.type == "bool":
            return Literal(bool(value) if isinstance(value, (bool, float, int)) else False, type=BOOL)
        number = float(value) if isinstance(value, (bool, float, int)) else 0.0
        if number != int(number):
            self.out.numbers.append(number)
        return number_expr(number, span) if variable.type == "fixed" or number != int(number) \
            else Literal(int(number), span=span, type=INT)

    def dropped(self, context: Context) -> None:
        by_file: dict[str, list[Span]] = {}
        for what, span in dict.fromkeys(context.dropped):
            if what.startswith("transition."):  # not printing: named one by one
                self.warn(what, span)
                continue
            by_file.setdefault(span.file, []).append(span)
        for file, spans in by_file.items():
            lines = sorted({s.line for s in spans})
            what = "a printing statement is" if len(lines) == 1 else f"{len(lines)} printing statements are"
            listing = ", ".join(str(n) for n in lines[:8]) + (" ..." if len(lines) > 8 else "")
            self.out.warnings.append(Diagnostic(
                "warning", f"{what} not translated (line{'s' if len(lines) > 1 else ''} {listing}): printing "
                "changes nothing in the model", spans[0]))


def translate_processors(files: ProcessorFiles, infos, decls, global_info: Struct, resources: Value,
                         resources_at: Span | None, project: Project,
                         global_info_at: dict[str, Span] | None = None) -> Translation:
    """`global_info_at`: where the main file assigns each global_info field (for located errors)."""
    return _Translator(files, infos, decls, global_info, resources, resources_at, project, global_info_at).run()


def _names_in(logic_blocks) -> set[str]:
    """Every variable or constant name the logic reads or assigns."""
    names: set[str] = set()

    def expressions(expr):
        names.update(node.name for node in walk_expr(expr) if isinstance(node, Name))

    def statements(stmts):
        for stmt in stmts:
            if isinstance(stmt, PncAssign):
                names.add(stmt.var)
                expressions(stmt.value)
            elif isinstance(stmt, If):
                expressions(stmt.condition)
                statements(stmt.then)
                statements(stmt.otherwise)

    for logic in logic_blocks:
        expressions(logic.guard)
        statements(logic.on_start)
        statements(logic.on_complete)
    return names


def _leaves(tree):
    if isinstance(tree, Leaf):
        yield tree
    else:
        yield from _leaves(tree.then)
        yield from _leaves(tree.otherwise)


def _simplify_guard(expr: Expr) -> Expr | None:
    expr = _fold(expr)
    if isinstance(expr, Literal) and expr.value is True:
        return None
    return expr


def _fold(expr: Expr) -> Expr:
    """`if c then true else false` -> c, and the like (the guards read as a person writes them)."""
    if not isinstance(expr, Conditional):
        return expr
    then, otherwise = _fold(expr.then), _fold(expr.otherwise)
    c = expr.condition
    if then == otherwise or any(_is_bool(then, v) and _is_bool(otherwise, v) for v in (True, False)):
        return then
    if _is_bool(then, True) and _is_bool(otherwise, False):
        return c
    if _is_bool(then, False) and _is_bool(otherwise, True):
        return Unary("not", c, span=expr.span)
    if _is_bool(otherwise, False):
        return Binary("and", c, then, span=expr.span)
    if _is_bool(then, True):
        return Binary("or", c, otherwise, span=expr.span)
    if _is_bool(then, False):
        return Binary("and", Unary("not", c, span=expr.span), otherwise, span=expr.span)
    return Conditional(c, then, otherwise, span=expr.span)


def _is_bool(expr: Expr, value: bool) -> bool:
    return isinstance(expr, Literal) and expr.value is value


def _increment(counter: str, span: Span):
    return PncAssign(counter, Binary("+", Name(counter, span=span), Literal(1, type=INT), span=span), span=span)


def _arc(source: str, target: str, weight: int, span: Span):
    return (Arc(source, target, 1, ArcKind.NORMAL, span), Literal(weight, span=span, type=INT), span, span)


def _type_of(variable: Variable):
    return unresolved_type(variable.type[5:] if variable.type.startswith("enum:") else variable.type)


def _literal(value: Value, span: Span) -> Expr:
    if isinstance(value, bool):
        return Literal(value, span=span, type=BOOL)
    if isinstance(value, (float, int)):
        return number_expr(float(value), span)
    raise Untranslatable(f"the constant {value!r}", span)


def _slot_kinds(uses: dict) -> dict:
    """The kind of value each colour position read back holds: a number where a number is read or
    written there (an int, a fixed if one is fixed) and no string is, else text (an enum)."""
    kinds = {}
    for index, used in uses.items():
        if TEXT in used or not used & {"number", "int", "fixed"}:
            kinds[index] = TEXT if "number" not in used else "fixed" if "fixed" in used else "int"
        else:
            kinds[index] = "fixed" if "fixed" in used else "int"
    return kinds
