"""From parsed files to a validated `Model`: compose, resolve, check.

`build_model` runs the named phases of PHASES in their order, each a
function from the typed result of the one before to its own (`Sources` ->
`Typed` -> `Composed` -> `Declared` -> `Checked` -> the Model and its
warnings); a phase derives the scope it hands on (`dataclasses.replace`)
rather than changing the one it was given.  The order matters and is this:
1. collect declarations from all files (precision first: it scales every
   decimal and time), each name once;
2. instantiate templates (text substitution of `{P}` in names, parameters
   as values);
3. compose the modules of the `model` block (or all, in the order read):
   places merge by name, a second transition of the same name is an error;
4. resolve and check arcs and ports against the composed net;
5. type the constants, variables and logic (pnc.frontend.typecheck);
6. convert the dynamics to ticks and check them against the net;
7. warnings (unconnected elements, transitions that can never fire, unused
   variables).
The first error stops validation (a `PncError` with its span and hint),
except in step 4, where the bad arcs and ports of every module are reported
together (most mistakes in a hand-written or imported net are misspelt
names), and in step 5, where each logic block reports its first error.
"""

from __future__ import annotations

import re
from contextlib import contextmanager
from dataclasses import dataclass, field, fields, is_dataclass, replace

from pnc.errors import NO_SPAN, Diagnostic, PncError, Span, did_you_mean, error
from pnc.model import (
    BOOL, FIXED, INT, Arc, Array, Constant, EnumDecl, Expr, FieldDecl, Literal, Logic, Model, Module, Name, Place,
    Port, RecordDecl, Select, SourceFile, Transition, Type, Variable,
)
from pnc.model.arcs import ARC_RULES, ArcKind
from pnc.frontend.arrays import resolve_arrays
from pnc.frontend.syntax import (
    ArrayDecl, ConstDecl, DecimalLiteral, DynamicsDecl, ImportDecl, InstanceDecl, ModelDecl, ModuleDecl, ParsedFile,
    PrecisionDecl, PropertyDecl, VarDecl,
)
from pnc.frontend.typecheck import MAX_TOKEN_COUNT, ExprChecker, Scope, evaluate_constant, is_numeric

DEFAULT_PRECISION = 3
MAX_PRECISION = 9
MAX_REPORTED = 20  # errors shown at once before pnc stops looking


@dataclass
class Declarations:
    precision: int = DEFAULT_PRECISION
    enums: dict[str, EnumDecl] = field(default_factory=dict)
    records: dict[str, RecordDecl] = field(default_factory=dict)
    constants: list[ConstDecl] = field(default_factory=list)
    modules: list[ModuleDecl | InstanceDecl] = field(default_factory=list)
    templates: dict[str, ModuleDecl] = field(default_factory=dict)
    model: ModelDecl | None = None
    dynamics: DynamicsDecl | None = None
    # top-level variables and logic, interleaved with module names, in reading order
    sequence: list[object] = field(default_factory=list)
    properties: list[PropertyDecl] = field(default_factory=list)  # the top level's
    arrays: list[ArrayDecl] = field(default_factory=list)


@dataclass(frozen=True)
class Sources:
    """The front end's input: the parsed files, the model's name when no
    `model` block names it, and the source files' hashes for the model."""

    files: list[ParsedFile]
    default_name: str = "model"
    sources: tuple[SourceFile, ...] = ()


@dataclass(frozen=True)
class Typed:
    """After `type_declarations`: every declaration collected, the records
    with their field ranges, the constants folded, and the scope that
    types an expression over them (no places or variables yet)."""

    source: Sources
    decls: Declarations
    records: dict[str, RecordDecl]
    constants: tuple[Constant, ...]
    scope: Scope


@dataclass(frozen=True)
class Composed:
    """After `compose_modules`: the model's modules (templates instantiated)
    composed into one net, its arcs and ports resolved per module."""

    typed: Typed
    chosen: list[ModuleDecl]
    places: dict[str, Place]
    transitions: dict[str, Transition]
    arcs_of: dict[str, tuple[Arc, ...]]
    ports_of: dict[str, tuple[Port, ...]]
    scope: Scope


@dataclass(frozen=True)
class Declared:
    """After `declare_variables`: the variables, the module of each, and the
    scope that types the logic (places, variables, their ranges, the inputs)."""

    composed: Composed
    variables: tuple[Variable, ...]
    var_module: dict[str, str]
    scope: Scope
    arrays: tuple[Array, ...] = ()


@dataclass(frozen=True)
class Checked:
    """After `check_behaviour`: the logic typed per module, the dynamics in
    ticks, and the properties resolved per module."""

    declared: Declared
    logic_of: dict[str, tuple[Logic, ...]]
    logic: tuple[Logic, ...]
    dynamics: object
    properties_of: dict[str, tuple]


def type_declarations(source: Sources) -> Typed:
    """Collect every file's declarations, then type the records' fields and
    fold the constants (in order: a constant may name the ones before it)."""
    decls = collect(source.files)
    records = {name: resolve_record(r, decls) for name, r in decls.records.items()}
    scope = Scope(decls.precision, decls.enums, {n: {f.name: f.type for f in r.fields} for n, r in records.items()},
                  {})
    constants = resolve_constants(decls, scope)
    scope = replace(scope, constants={c.name: Literal(c.value, span=c.span, type=c.type) for c in constants})
    records = {name: resolve_field_ranges(r, scope) for name, r in records.items()}
    scope = replace(scope, field_ranges={(r.name, f.name): (f.low, f.high) for r in records.values()
                                         for f in r.fields if f.low is not None})
    return Typed(source, decls, records, tuple(constants), scope)


def compose_modules(typed: Typed) -> Composed:
    """Instantiate the templates, compose the chosen modules into one net and
    resolve each module's arcs and ports against it."""
    modules = [instantiate(m, typed.decls) if isinstance(m, InstanceDecl) else m for m in typed.decls.modules]
    _check_no_parameters_left(modules)
    chosen = choose_modules(modules, typed.decls.model)
    places, transitions = compose(chosen, typed.records)
    scope = replace(typed.scope, places=frozenset(places))
    arcs_of, ports_of = resolve_structure(chosen, places, transitions, scope)
    return Composed(typed, chosen, places, transitions, arcs_of, ports_of, scope)


def declare_variables(composed: Composed) -> Declared:
    """Type the variables (top level and per module) against the net."""
    variables, var_module = resolve_variables(composed.typed.decls, composed.chosen, composed.scope)
    scope = replace(composed.scope, variables={v.name: v.type for v in variables},
                    ranges={v.name: (v.low, v.high) for v in variables if v.low is not None},
                    inputs=frozenset(v.name for v in variables if v.is_input))
    decls = composed.typed.decls
    arrays = resolve_arrays(decls.arrays, scope, lambda name, span: resolve_type(name, span, decls))
    scope = replace(scope, arrays={a.name: (a.type, a.length) for a in arrays})
    return Declared(composed, tuple(variables), var_module, scope, arrays)


def check_behaviour(declared: Declared) -> Checked:
    """Type the logic, convert the dynamics to ticks and resolve the
    properties; a model with no place and no transition is refused here,
    after the more specific errors of the phases before."""
    from pnc.frontend.dynamics import build_dynamics
    from pnc.frontend.lint import check_inhibitor_repeats

    c, scope = declared.composed, declared.scope
    decls = c.typed.decls
    logic_of, all_logic = resolve_logic(decls, c.chosen, c.places, c.transitions, c.arcs_of, scope)
    check_inhibitor_repeats(tuple(a for m in c.chosen for a in c.arcs_of[m.name]))
    dynamics = build_dynamics(decls.dynamics, c.places, c.transitions, scope)
    _check_not_empty(c.places, c.transitions, c.typed.source.files, decls)
    properties_of = resolve_properties(decls, c.chosen, c.places, c.transitions, c.arcs_of, scope)
    return Checked(declared, logic_of, tuple(all_logic), dynamics, properties_of)


def assemble(checked: Checked) -> tuple[Model, list[Diagnostic]]:
    """The Model of the checked parts, and the warnings on it."""
    from pnc.frontend.lint import model_warnings

    declared = checked.declared
    c = declared.composed
    decls, source = c.typed.decls, c.typed.source
    built_modules = tuple(
        Module(m.name, m.title, tuple(c.places[p.name] for p in m.places),
               tuple(c.transitions[t.name] for t in m.transitions), c.arcs_of[m.name], c.ports_of[m.name],
               tuple(v for v in declared.variables if declared.var_module.get(v.name) == m.name),
               checked.logic_of[m.name], m.span, properties=checked.properties_of[m.name],
               instance_of=m.instance_of, arguments=m.arguments)
        for m in c.chosen
    )
    model = Model(
        name=decls.model.name if decls.model else source.default_name,
        modules=built_modules,
        places=tuple(c.places.values()),
        transitions=tuple(c.transitions.values()),
        arcs=tuple(a for m in c.chosen for a in c.arcs_of[m.name]),
        ports=tuple(p for m in built_modules for p in m.ports),
        enums=tuple(decls.enums.values()),
        records=tuple(c.typed.records.values()),
        constants=c.typed.constants,
        variables=declared.variables,
        logic=checked.logic,
        arrays=declared.arrays,
        dynamics=checked.dynamics,
        precision=decls.precision,
        sources=source.sources,
        span=decls.model.span if decls.model else NO_SPAN,
        properties=tuple(p for props in checked.properties_of.values() for p in props),
    )
    return model, model_warnings(model, declared.scope.used_variables) + _unused_templates(decls)


#: the front end's phases after parsing, in their order: each takes the result of the one before
#: (which carries the results before it) and returns its own, typed; none changes what it was given
PHASES = (type_declarations, compose_modules, declare_variables, check_behaviour, assemble)


def build_model(files: list[ParsedFile], default_name: str = "model",
                sources: list[SourceFile] | None = None) -> tuple[Model, list[Diagnostic]]:
    """The validated Model of parsed files and its warnings: PHASES in order."""
    result = Sources(files, default_name, tuple(sources or ()))
    for phase in PHASES:
        result = phase(result)
    return result


def _check_not_empty(places, transitions, files: list[ParsedFile], decls: Declarations) -> None:
    """A model with no place and no transition is almost always the wrong
    file (an empty file, a directory of stubs): say so instead of silently
    compiling a controller that does nothing."""
    if places or transitions:
        return
    where = decls.model.span if decls.model else Span(files[0].path if files else "<string>", 1, 1)
    raise error("the model has no places and no transitions: expected at least one module with places",
                where, "declare `module NAME { places ...; transitions ...; arcs { ... } }`")


# --------------------------------------------------------------------------
# 1. collect


def collect(files: list[ParsedFile]) -> Declarations:
    decls = Declarations()
    precision_seen: PrecisionDecl | None = None
    for file in files:
        for item in file.items:
            if isinstance(item, PrecisionDecl):
                if precision_seen:
                    raise _twice("precision", item.span, precision_seen.span)
                if item.value > MAX_PRECISION:
                    raise error(f"precision {item.value} is too large: at most {MAX_PRECISION} decimals",
                                item.span, "int64 ticks must still cover long runs")
                precision_seen, decls.precision = item, item.value
    seen: dict[str, Span] = {}
    for file in files:
        for item in file.items:
            _collect_item(item, decls, seen)
    return decls


def _collect_item(item, decls: Declarations, seen: dict[str, Span]) -> None:
    def claim(kind: str, name: str, span: Span) -> None:
        key = f"{kind}:{name}"
        if key in seen:
            raise _twice(f"{kind} '{name}'", span, seen[key])
        seen[key] = span

    if isinstance(item, ModuleDecl):
        claim("module", item.name, item.span)
        if item.params is None:
            decls.modules.append(item)
            decls.sequence.append(("module", item.name))
        else:
            decls.templates[item.name] = item
    elif isinstance(item, InstanceDecl):
        claim("module", item.name, item.span)
        decls.modules.append(item)
        decls.sequence.append(("module", item.name))
    elif isinstance(item, ModelDecl):
        if decls.model:
            raise _twice("model block", item.span, decls.model.span)
        decls.model = item
    elif isinstance(item, DynamicsDecl):
        if decls.dynamics:
            raise _twice("dynamics block", item.span, decls.dynamics.span)
        decls.dynamics = item
    elif isinstance(item, EnumDecl):
        claim("type", item.name, item.span)
        if len(set(item.members)) != len(item.members):
            raise error(f"enum {item.name} lists a member twice", item.span)
        decls.enums[item.name] = item
    elif isinstance(item, RecordDecl):
        claim("type", item.name, item.span)
        decls.records[item.name] = item
    elif isinstance(item, ConstDecl):
        claim("name", item.name, item.span)
        decls.constants.append(item)
    elif isinstance(item, VarDecl):
        decls.sequence.append(("var", item))
    elif isinstance(item, ArrayDecl):
        decls.arrays.append(item)
    elif isinstance(item, Logic):
        decls.sequence.append(("logic", item))
    elif isinstance(item, PropertyDecl):
        decls.properties.append(item)
    else:
        assert isinstance(item, (ImportDecl, PrecisionDecl)), item


def _twice(what: str, span: Span, first: Span) -> PncError:
    return PncError([Diagnostic("error", f"{what} is declared twice", span),
                     Diagnostic("note", "first declared here", first)])


def resolve_type(name: str, span: Span, decls: Declarations, allow_records: bool = False) -> Type:
    if name in ("int", "fixed", "bool"):
        return {"int": INT, "fixed": FIXED, "bool": BOOL}[name]
    if name in decls.enums:
        return Type("enum", name)
    if name in decls.records:
        if allow_records:
            return Type("record", name)
        raise error(f"{name} is a token type; it can only be the type of a place", span)
    known = ["int", "fixed", "bool", *decls.enums] + (list(decls.records) if allow_records else [])
    raise error(f"unknown type '{name}'", span, did_you_mean(name, known) or f"types: {', '.join(known)}")


def resolve_record(record: RecordDecl, decls: Declarations) -> RecordDecl:
    names = [f.name for f in record.fields]
    for i, f in enumerate(record.fields):
        if f.name in names[:i]:
            raise error(f"field '{f.name}' appears twice in token {record.name}", f.span)
    return replace(record, fields=tuple(_resolve_field(f, decls) for f in record.fields))


# a time field's raw values: from 0 to the largest tick count
TIME_RANGE = (0, 2 ** 63 - 1)


def _resolve_field(f: FieldDecl, decls: Declarations) -> FieldDecl:
    """A field's type; `time` is a fixed >= 0 that the C controller keeps in 32 bits (FieldDecl.clock)."""
    if f.type.name == "time" and "time" not in decls.enums:
        if f.low is not None:
            raise error(f"a time field has no range: '{f.name}' holds any time from 0 on", f.low.span,
                        "the C controller reads it relative to its clock (docs/language.md, \"Times in tokens\")")
        return FieldDecl(f.name, FIXED, f.span, clock=True)
    return FieldDecl(f.name, resolve_type(f.type.name, f.span, decls), f.span, f.low, f.high)


def resolve_field_ranges(record: RecordDecl, scope: Scope) -> RecordDecl:
    """`field: fixed in LO .. HI;`: the range's ends as raw constants (checked like a variable's)."""
    checker = ExprChecker(replace(scope, constant_only=True))
    fields = []
    for f in record.fields:
        if f.clock:
            fields.append(FieldDecl(f.name, f.type, f.span, *TIME_RANGE, clock=True))
            continue
        low = high = None
        if f.low is not None:
            if not is_numeric(f.type):
                raise error(f"only int and fixed fields have a range; '{f.name}' is {f.type}", f.low.span)
            low = evaluate_constant(checker.expect(f.low, f.type, "the range's low end"), scope.precision)
            high = evaluate_constant(checker.expect(f.high, f.type, "the range's high end"), scope.precision)
            if low > high:
                raise error(f"empty range for field '{f.name}': the low end is above the high end", f.low.span)
        fields.append(FieldDecl(f.name, f.type, f.span, low, high))
    return replace(record, fields=tuple(fields))


def resolve_constants(decls: Declarations, scope: Scope) -> list[Constant]:
    """The constants, folded in order (each may name the ones before it), in a scope of their own."""
    resolved = []
    scope = replace(scope, constant_only=True, constants=dict(scope.constants))
    checker = ExprChecker(scope)
    for const in decls.constants:
        if const.type is not None:
            wanted = resolve_type(const.type.name, const.span, decls)
            value = checker.expect(const.value, wanted, f"the value of '{const.name}'")
        else:
            value = checker.check(const.value)
        folded = evaluate_constant(value, scope.precision)
        resolved.append(Constant(const.name, value.type, folded, const.span))
        scope.constants[const.name] = Literal(folded, span=const.span, type=value.type)
    return resolved


# --------------------------------------------------------------------------
# 2. templates

_PARAMETER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")


def instantiate(instance: InstanceDecl, decls: Declarations) -> ModuleDecl:
    template = decls.templates.get(instance.template)
    if template is None:
        known = list(decls.templates)
        raise error(f"unknown module template '{instance.template}'", instance.template_span,
                    did_you_mean(instance.template, known) or
                    ("templates: " + ", ".join(known) if known else "declare it: module NAME(P, ...) { ... }"))
    if len(instance.args) != len(template.params):
        raise error(f"template {template.name} takes {len(template.params)} arguments "
                    f"({', '.join(template.params)}), not {len(instance.args)}", instance.span)
    texts = {p: text for p, (text, _) in zip(template.params, instance.args)}
    values = {p: value for p, (_, value) in zip(template.params, instance.args)}
    body = _substitute(template, texts, values)
    return replace(body, name=instance.name, params=None, instance_of=template.name, span=instance.span,
                   arguments=tuple(texts.items()))


def _substitute(obj, texts: dict[str, str], values: dict[str, Expr]):
    if isinstance(obj, str):
        return _PARAMETER.sub(lambda m: texts.get(m[1], m[0]), obj)
    if isinstance(obj, Name) and obj.name in values:
        return replace(values[obj.name], span=obj.span)
    if isinstance(obj, tuple):
        return tuple(_substitute(x, texts, values) for x in obj)
    if isinstance(obj, Span) or not is_dataclass(obj):
        return obj
    changes = {f.name: _substitute(getattr(obj, f.name), texts, values) for f in fields(obj)}
    return replace(obj, **changes)


@contextmanager
def within(module: ModuleDecl | None):
    """Errors inside a template instance get a note naming the instance (their
    spans point into the template's text)."""
    try:
        yield
    except PncError as problem:
        if module is not None and module.instance_of:
            problem.diagnostics.append(Diagnostic(
                "note", f"in module {module.name}, an instance of the template {module.instance_of}", module.span))
        raise


def _check_braces(name: str, span: Span, what: str) -> None:
    match = _PARAMETER.search(name)
    if match:
        raise error(f"{what} '{name}' uses the template parameter {{{match[1]}}} outside a template "
                    "(or a parameter the template does not declare)", span)


def _unused_templates(decls: Declarations) -> list[Diagnostic]:
    """A template's body is only checked through its instances, so say when there are none."""
    used = {m.template for m in decls.modules if isinstance(m, InstanceDecl)}
    return [Diagnostic("warning", f"template '{name}' is never instantiated, so its body is not checked",
                       template.span, f"instantiate it: module X = {name}(...);")
            for name, template in decls.templates.items() if name not in used]


# --------------------------------------------------------------------------
# 3. composition


def _check_no_parameters_left(modules: list[ModuleDecl]) -> None:
    for module in modules:
        _check_printable(module.name, module.span, "the module name")
        for element in (*module.places, *module.transitions):
            _check_braces(element.name, element.span, "the name")
            _check_printable(element.name, element.span, "the name")


def _check_printable(name: str, span: Span, what: str) -> None:
    """A name holds no newline or other control character: names reach traces, CSV headers, reports
    and logs, where a newline would forge a line (a PNML name, a string a GPenSIM model read)."""
    if not name.isprintable():
        bad = next(ch for ch in name if not ch.isprintable())
        raise error(f"{what} {name!r} holds the control character {bad!r}", span,
                    "names are printable text: no newline, tab or other control character")


def choose_modules(modules: list[ModuleDecl], model: ModelDecl | None) -> list[ModuleDecl]:
    if model is None:
        return modules
    by_name = {m.name: m for m in modules}
    chosen, listed = [], {}
    for name, span in model.modules:
        if name not in by_name:
            raise error(f"unknown module '{name}' in model {model.name}", span,
                        did_you_mean(name, by_name) or (f"modules: {', '.join(by_name)}" if by_name else None))
        if name in listed:
            raise error(f"module '{name}' is listed twice in model {model.name}", span)
        listed[name] = span
        chosen.append(by_name[name])
    return chosen


def compose(modules: list[ModuleDecl], records: dict[str, RecordDecl]):
    """Places merge by name (first declaration wins); a transition is declared once."""
    places: dict[str, Place] = {}
    transitions: dict[str, Transition] = {}
    for module in modules:
        _check_declared_once(module)
        for place in module.places:
            _add_place(places, transitions, replace(place, module=module.name), records)
        for transition in module.transitions:
            if transition.name in transitions:
                first = transitions[transition.name]
                raise PncError([
                    Diagnostic("error", f"transition '{transition.name}' is declared in module {module.name} "
                               f"at {_line_column(transition.span)} and in module {first.module} at "
                               f"{_line_column(first.span, transition.span)}", transition.span,
                               "a transition belongs to one module; places may be shared, transitions not"),
                    Diagnostic("note", "first declared here", first.span)])
            if transition.name in places:
                raise error(f"'{transition.name}' is already a place (module {places[transition.name].module})",
                            transition.span)
            transitions[transition.name] = replace(transition, module=module.name)
    return places, transitions


def _line_column(span, other=None) -> str:
    """line:column, with the file when `other` is in another one."""
    where = f"{span.line}:{span.column}"
    return where if other is None or other.file == span.file else f"{span.file}:{where}"


def _check_declared_once(module: ModuleDecl) -> None:
    """A place or transition named twice in one module is a slip (modules
    share places by declaring them each; one module declares a name once)."""
    for kind, elements in (("place", module.places), ("transition", module.transitions)):
        seen = {}
        for element in elements:
            first = seen.setdefault(element.name, element)
            if first is not element:
                raise PncError([
                    Diagnostic("error", f"{kind} '{element.name}' is declared twice in module {module.name}, at "
                               f"{_line_column(first.span)} and at {_line_column(element.span)}", element.span,
                               f"remove one of them (a module declares each {kind} once)"),
                    Diagnostic("note", "first declared here", first.span)])


def _add_place(places, transitions, place: Place, records) -> None:
    if place.token_type is not None and place.token_type not in records:
        raise error(f"unknown token type '{place.token_type}' of place '{place.name}'", place.span,
                    did_you_mean(place.token_type, records) or "declare it: token NAME { field: type; }")
    if place.capacity is not None and place.capacity < 1:
        raise error(f"the queue capacity of '{place.name}' must be at least 1", place.span)
    if place.name in transitions:
        raise error(f"'{place.name}' is already a transition", place.span)
    first = places.get(place.name)
    if first is None:
        places[place.name] = place
        return
    if first.token_type != place.token_type:
        raise PncError([
            Diagnostic("error", f"place '{place.name}' holds {place.token_type or 'plain tokens'} here but "
                       f"{first.token_type or 'plain tokens'} in module {first.module}", place.span),
            Diagnostic("note", "first declared here", first.span)])
    if first.capacity is None and place.capacity is not None:
        places[place.name] = replace(first, capacity=place.capacity)


# --------------------------------------------------------------------------
# 4. arcs and ports


def resolve_structure(chosen: list[ModuleDecl], places, transitions, scope: Scope):
    """Arcs and ports of every module; all bad ones are reported at once (up to a limit)."""
    arcs_of, ports_of = {}, {}
    problems: list[Diagnostic] = []
    for m in chosen:
        for resolve in (_resolve_module_arcs, _resolve_module_ports):
            try:
                with within(m):
                    resolve(m, places, transitions, scope, arcs_of, ports_of)
            except PncError as problem:  # once each: a name in a chain `p -> tX -> q` is in two arcs
                problems += [d for d in dict.fromkeys(problem.diagnostics) if d not in problems]
        if len(problems) >= MAX_REPORTED:
            break
    if problems:
        raise PncError(problems[:MAX_REPORTED])
    return arcs_of, ports_of


def _resolve_module_arcs(module, places, transitions, scope, arcs_of, ports_of) -> None:
    arcs_of[module.name] = resolve_arcs(module, places, transitions, scope)


def _resolve_module_ports(module, places, transitions, scope, arcs_of, ports_of) -> None:
    ports_of[module.name] = resolve_ports(module, places, transitions)


def resolve_arcs(module: ModuleDecl, places, transitions, scope: Scope) -> tuple[Arc, ...]:
    resolved, problems = [], []
    for arc, weight, source_span, target_span in module.arcs:
        try:
            resolved.append(resolve_arc(arc, weight, source_span, target_span, places, transitions, scope, module))
        except PncError as problem:
            problems += problem.diagnostics
    if problems:
        raise PncError(problems[:MAX_REPORTED])
    return tuple(resolved)


def resolve_arc(arc: Arc, weight: Expr, source_span: Span, target_span: Span, places, transitions, scope: Scope,
                module: ModuleDecl) -> Arc:
    _check_endpoint(arc.source, source_span, places, transitions, module)
    _check_endpoint(arc.target, target_span, places, transitions, module)
    _check_arc_kinds(arc, places, transitions)
    value = arc_weight(weight, scope)
    return replace(arc, weight=value)


def _check_endpoint(name: str, span: Span, places, transitions, module: ModuleDecl) -> None:
    _check_braces(name, span, "the arc end")
    if name not in places and name not in transitions:
        raise error(f"unknown place or transition '{name}' in an arc of module {module.name}", span,
                    did_you_mean(name, [*places, *transitions]))


def _check_arc_kinds(arc: Arc, places, transitions) -> None:
    if arc.kind is not ArcKind.NORMAL and arc.source in transitions:  # every kind but normal starts at a place
        kind = arc.kind.value
        raise error(f"{kind} arc from the transition '{arc.source}': {'an' if kind[0] in 'aeiou' else 'a'} {kind} "
                    "arc goes from a place to a transition", arc.span,
                    f"write it as 'place {ARC_RULES[arc.kind].arrow} {arc.source}'")
    if arc.source in places and arc.target in places:
        raise error(f"arc from place '{arc.source}' to place '{arc.target}': an arc joins a place and a "
                    "transition", arc.span, "put a transition between them")
    if arc.source in transitions and arc.target in transitions:
        raise error(f"arc from transition '{arc.source}' to transition '{arc.target}': an arc joins a place "
                    "and a transition", arc.span, "put a place between them")


def arc_weight(weight: Expr, scope: Scope) -> int:
    if isinstance(weight, DecimalLiteral):
        raise error(f"arc weight {weight.text} is not an integer", weight.span,
                    "weights count tokens: a positive integer")
    checked = ExprChecker(replace(scope, constant_only=True)).check(weight)
    if checked.type != INT:
        raise error(f"arc weight must be a positive integer, but this is {checked.type}", weight.span)
    value = evaluate_constant(checked, scope.precision)
    if value <= 0:
        raise error(f"arc weight {value} is not positive", weight.span,
                    "weights count tokens: a positive integer; to forbid, use an inhibitor arc '-o'")
    if value > MAX_TOKEN_COUNT:
        raise error(f"arc weight {value} is larger than a token counter holds ({MAX_TOKEN_COUNT})", weight.span,
                    "token counters are at most 32 bits in the generated code")
    return value


def resolve_ports(module: ModuleDecl, places, transitions) -> tuple[Port, ...]:
    for port in module.ports:
        if port.place not in places:
            if port.place in transitions:
                raise error(f"port '{port.place}' is a transition; ports are places", port.span)
            raise error(f"unknown place '{port.place}' in the ports of module {module.name}", port.span,
                        did_you_mean(port.place, places))
    return module.ports


# --------------------------------------------------------------------------
# 5. variables and logic


def resolve_variables(decls: Declarations, chosen: list[ModuleDecl], scope: Scope):
    by_name = {m.name: m for m in chosen}
    ordered: list[tuple[VarDecl, str | None]] = []
    for kind, item in decls.sequence:
        if kind == "var":
            ordered.append((item, None))
        elif kind == "module" and item in by_name:
            ordered.extend((v, item) for v in by_name[item].variables)
    variables, owner, spans = [], {}, {}
    for decl, module in ordered:
        with within(by_name.get(module)):
            _add_variable(decl, module, decls, scope, variables, owner, spans)
    by_var = {v.name: v for v in variables}
    for decl, module in ordered:
        if decl.follows is not None:
            with within(by_name.get(module)):
                _check_follows(decl, by_var)
    return variables, owner


def _check_follows(decl: VarDecl, by_var: dict[str, Variable]) -> None:
    """`input X ... follows Y;`: Y is an output of X's type whose every value X's range holds (the ideal
    plant copies Y into X, so it must never write a value the input does not accept)."""
    followed = by_var.get(decl.follows)
    if followed is None:
        raise error(f"unknown variable '{decl.follows}' after 'follows'", decl.follows_span,
                    did_you_mean(decl.follows, list(by_var))
                    or "name the output this input measures")
    if not followed.is_output:
        raise error(f"'{decl.follows}' is not an output: an input follows what the net commands", decl.follows_span,
                    f"declare it `output {decl.follows}: ...` instead of `{followed.direction} ...`")
    own = by_var[decl.name]
    if followed.type != own.type:
        raise error(f"the input '{decl.name}' is {own.type} but the output '{decl.follows}' it follows is "
                    f"{followed.type}", decl.follows_span, "an ideal plant copies the value: give them one type")
    if own.low is not None and (followed.low is None or followed.low < own.low or followed.high > own.high):
        raise error(f"the output '{decl.follows}' can hold values outside the range of the input '{decl.name}'",
                    decl.follows_span, f"give '{decl.follows}' a range within the input's `in LO .. HI`, "
                    "so the ideal plant never writes a value the input refuses")


def _add_variable(decl, module, decls, scope, variables, owner, spans) -> None:
    if decl.name in spans or decl.name in scope.constants:
        raise _twice(f"variable '{decl.name}'", decl.span, spans.get(decl.name) or scope.constants[decl.name].span)
    spans[decl.name] = decl.span
    variables.append(resolve_variable(decl, module, decls, scope))
    owner[decl.name] = module


def resolve_variable(decl: VarDecl, module: str | None, decls: Declarations, scope: Scope) -> Variable:
    _check_braces(decl.name, decl.span, "the variable")
    var_type = resolve_type(decl.type.name, decl.span, decls)
    checker = ExprChecker(replace(scope, constant_only=True))

    def constant(expr: Expr, what: str):
        return evaluate_constant(checker.expect(expr, var_type, what), scope.precision)

    initial = constant(decl.initial, f"the initial value of '{decl.name}'")
    low = high = None
    if decl.low is not None:
        if not is_numeric(var_type):
            raise error(f"only int and fixed variables have a range; '{decl.name}' is {var_type}", decl.low.span)
        low, high = constant(decl.low, "the range's low end"), constant(decl.high, "the range's high end")
        if low > high:
            raise error(f"empty range for '{decl.name}': the low end is above the high end", decl.low.span)
        if not low <= initial <= high:
            raise error(f"the initial value of '{decl.name}' is outside its range", decl.initial.span)
    _check_direction(decl, var_type)
    return Variable(decl.name, var_type, initial, low, high, decl.span, module, decl.unit, decl.direction,
                    decl.follows)


def _check_direction(decl: VarDecl, var_type) -> None:
    if decl.follows is not None and decl.direction != "input":
        raise error(f"only an input follows an output; '{decl.name}' is declared with '{decl.direction}'",
                    decl.follows_span, f"write `input {decl.name}: ...` for a value the environment writes")
    if decl.direction == "input" and is_numeric(var_type) and decl.low is None:
        raise error(f"the input '{decl.name}' needs its range: the values the environment may write",
                    decl.span, "write `in LO .. HI` after its initial value (a sensor's span, in its unit)")


def resolve_logic(decls: Declarations, chosen, places, transitions, arcs_of, scope: Scope):
    by_name = {m.name: m for m in chosen}
    ordered: list[tuple[Logic, str | None]] = []
    for kind, item in decls.sequence:
        if kind == "logic":
            ordered.append((item, None))
        elif kind == "module" and item in by_name:
            ordered.extend((lg, item) for lg in by_name[item].logic)
    arcs = [a for m in chosen for a in arcs_of[m.name]]
    logic_of = {m.name: [] for m in chosen}
    seen: dict[str, Span] = {}
    resolved_all, problems = [], []
    for logic, module in ordered:  # one error per logic block, all blocks reported
        try:
            with within(by_name.get(module)):
                resolved = _resolve_logic_block(logic, transitions, seen, places, arcs, scope)
        except PncError as problem:
            problems += problem.diagnostics
            if len(problems) >= MAX_REPORTED:
                break
            continue
        resolved_all.append(resolved)
        if module:
            logic_of[module].append(resolved)
    if problems:
        raise PncError(problems[:MAX_REPORTED])
    _check_typed_outputs(arcs, places, {lg.transition: lg for lg in resolved_all})
    return {k: tuple(v) for k, v in logic_of.items()}, resolved_all


def _resolve_logic_block(logic: Logic, transitions, seen: dict[str, Span], places, arcs, scope: Scope) -> Logic:
    if logic.transition not in transitions:
        raise error(f"logic for unknown transition '{logic.transition}'", logic.span,
                    did_you_mean(logic.transition, transitions))
    if logic.transition in seen:
        raise _twice(f"logic for '{logic.transition}'", logic.span, seen[logic.transition])
    seen[logic.transition] = logic.span
    return resolve_one_logic(logic, places, arcs, scope)


def resolve_one_logic(logic: Logic, places, arcs, scope: Scope) -> Logic:
    local = replace(scope, selects={}, constant_only=False, draws=None)
    local.used_variables = scope.used_variables
    checker = ExprChecker(local)
    selects = []
    local.no_draw = "in a where clause"
    for select in logic.selects:
        selects.append(_resolve_select(select, logic.transition, places, arcs, local, checker))
    local.draws, local.draw_moment = [0], True  # a guard's draws: drawn again at every moment it is evaluated at
    guard = checker.expect(logic.guard, BOOL, "a guard") if logic.guard is not None else None
    local.draw_moment = False  # from here on each firing evaluates every expression at most once
    if logic.output is not None:  # readable from here on: the start makes it
        local.selects[logic.output] = _output_record(logic, places, arcs, local)
        local.output = logic.output
    local.output_writable = True  # (in the order a firing runs them: its draws are numbered so)
    on_start = checker.statements(logic.on_start)
    local.output_writable = False
    firing_time = (checker.expect(logic.firing_time, FIXED, "a firing time")
                   if logic.firing_time is not None else None)
    return replace(logic, selects=tuple(selects), guard=guard, firing_time=firing_time,
                   on_start=on_start, on_complete=checker.statements(logic.on_complete))


def _output_record(logic: Logic, places, arcs, local: Scope) -> str:
    """The colour set of `output o;`: the one record type of the transition's typed output places."""
    if logic.output in local.selects or logic.output in local.variables:
        raise error(f"'{logic.output}' is already a name in this logic", logic.span)
    records = sorted({places[a.target].token_type for a in arcs if a.source == logic.transition
                      and a.kind is ArcKind.NORMAL and a.target in places and places[a.target].token_type})
    if len(records) != 1:
        raise error(f"`output {logic.output};` needs the typed output places of '{logic.transition}' to have one "
                    f"token type; they have {', '.join(records) if records else 'none'}", logic.span,
                    "give the transition an arc into a place of a colour set, e.g. places pOut: Colors;")
    record = local.records[records[0]]
    if not any(t.kind == "bool" for t in record.values()):
        raise error(f"`output {logic.output};` needs a colour set (a token type with bool fields, its colours), "
                    f"not {records[0]}", logic.span,
                    "declare e.g. token Colors { red: bool; blue: bool; }")
    return records[0]


def _resolve_select(select: Select, transition: str, places, arcs, local: Scope, checker) -> Select:
    if select.var in local.selects or select.var in local.variables:
        raise error(f"'{select.var}' is already a name in this logic", select.span)
    place = places.get(select.place)
    if place is None:
        raise error(f"unknown place '{select.place}' in select", select.span, did_you_mean(select.place, places))
    if place.token_type is None:
        raise error(f"select from '{select.place}', which holds plain tokens", select.span,
                    f"declare a token type for it: places {select.place}: RecordName;")
    if not any(a.source == select.place and a.target == transition and a.kind is ArcKind.NORMAL for a in arcs):
        raise error(f"select from '{select.place}', which is not an input place of '{transition}'", select.span,
                    f"add an arc {select.place} -> {transition}")
    local.selects[select.var] = place.token_type
    where = checker.expect(select.where, BOOL, "a where clause") if select.where is not None else None
    return replace(select, where=where)


def resolve_properties(decls: Declarations, chosen, places, transitions, arcs_of, scope: Scope):
    """Module name (None: the top level) -> its checked properties.  A module's
    property reads the module's own places (those it declares or its arcs
    touch) and transitions, so it can be checked on the module alone too."""
    from pnc.frontend.properties import PropertyScope, resolve_property
    from pnc.model.properties import check_unique

    found: dict[str | None, tuple] = {}
    composed = frozenset(places) | frozenset(transitions)
    for module in chosen:
        touched = {a.source for a in arcs_of[module.name]} | {a.target for a in arcs_of[module.name]}
        own_transitions = frozenset(t.name for t in module.transitions)
        local = PropertyScope(frozenset(p.name for p in module.places) | (touched - own_transitions),
                              own_transitions, scope.constants, frozenset(scope.variables), module.name, composed)
        with within(module):
            found[module.name] = tuple(resolve_property(d, local) for d in module.properties)
    top = PropertyScope(frozenset(places), frozenset(transitions), scope.constants, frozenset(scope.variables))
    found[None] = tuple(resolve_property(d, top) for d in decls.properties)
    check_unique([p for props in found.values() for p in props])
    return found


def _check_typed_outputs(arcs, places, logic_by_transition) -> None:
    for arc in arcs:
        place = places.get(arc.target)
        if arc.kind is not ArcKind.NORMAL or place is None or place.token_type is None:
            continue
        logic = logic_by_transition.get(arc.source)
        if logic is not None and logic.output is not None:
            continue  # its output token (checked with the logic)
        sources = [s for s in (logic.selects if logic else ())
                   if s.takes and places[s.place].token_type == place.token_type]
        if len(sources) != 1:
            raise error(f"transition '{arc.source}' puts a {place.token_type} token into '{place.name}' but "
                        f"{'selects no' if not sources else 'selects more than one'} {place.token_type} token "
                        "to copy", arc.span,
                        f"add to its logic: select cmd from <an input place of type {place.token_type}>;")
