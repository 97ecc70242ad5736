"""A `Model` printed back as pnc DSL text: canonical and deterministic.

Round trip: `load_text(print_model(m)).model` equals `m` except for spans
and sources (tests/test_convert.py checks it).  Templates are printed
expanded (a model only knows their instances), enum members are always
qualified (`Axis.alpha`), fixed-point values are written with exactly
`precision` decimals, and every binary expression is parenthesised.
"""

from __future__ import annotations

import re

from pnc.errors import error

from pnc.model import (
    FIXED, INT, Array, ArraySource, Assign, Binary, Call, Conditional, Element, EnumValue, Expr, Fail, Field, If,
    Literal, Logic, Model, Module, Now, SetField, Stmt, TokenCount, TokenValue, Type, Unary, Variable, VarRef, Warn,
)
from pnc.model.arcs import ARC_RULES
from pnc.model.properties import Property

_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
KEYWORDS = frozenset("""
    module model modules dynamics logic enum token const var import precision places transitions arcs
    inhibitors ports in out inout select peek from where guard on start complete firing_time if then else warn
    fail and or not mod true false now tokens property fireable output
""".split())
INDENT = "    "


def element(name: str) -> str:
    """A place/transition/module name, quoted when it is not a plain name."""
    if _PLAIN.match(name) and name not in KEYWORDS:
        return name
    if not name or "'" in name or "\n" in name:
        raise error(f"the name {name!r} cannot be written in pnc's DSL (a quoted name holds no ' and no line "
                    "break)", hint="rename it in the source model")
    return f"'{name}'"


def string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def fixed_text(value: int, precision: int) -> str:
    if precision == 0:
        return str(value)
    scale = 10 ** precision
    sign = "-" if value < 0 else ""
    return f"{sign}{abs(value) // scale}.{abs(value) % scale:0{precision}d}"


class Printer:
    def __init__(self, model: Model):
        self.model = model
        self.precision = model.precision

    # ---- values and expressions
    def value(self, value, type_: Type | None) -> str:
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, EnumValue):
            return f"{value.enum}.{value.member}"
        if isinstance(value, TokenValue):
            record = self.model.record(value.record)
            fields = ", ".join(f"{f.name}: {self.value(v, f.type)}" for f, v in zip(record.fields, value.values))
            return f"{value.record}{{{fields}}}"
        return fixed_text(value, self.precision) if type_ == FIXED else str(value)

    def expr(self, e: Expr) -> str:
        if isinstance(e, Literal):
            return self.value(e.value, e.type)
        if isinstance(e, VarRef):
            return e.name
        if isinstance(e, Field):
            return f"{e.token}.{e.field}"
        if isinstance(e, Now):
            return "now"
        if isinstance(e, TokenCount):
            return f"tokens({element(e.place)})"
        if isinstance(e, Unary):
            return f"not ({self.expr(e.operand)})" if e.op == "not" else f"-({self.expr(e.operand)})"
        if isinstance(e, Binary):
            return f"({self.expr(e.left)} {e.op} {self.expr(e.right)})"
        if isinstance(e, Call):
            return f"{e.func}({', '.join(self.expr(a) for a in e.args)})"
        if isinstance(e, Conditional):
            return f"(if {self.expr(e.condition)} then {self.expr(e.then)} else {self.expr(e.otherwise)})"
        if isinstance(e, Element):
            return f"{e.array}[{self.expr(e.index)}]"
        raise TypeError(f"cannot print {type(e).__name__}")

    def statements(self, stmts: tuple[Stmt, ...], depth: int) -> list[str]:
        lines = []
        pad = INDENT * depth
        for s in stmts:
            if isinstance(s, Assign):
                lines.append(f"{pad}{s.var} = {self.expr(s.value)};")
            elif isinstance(s, SetField):
                lines.append(f"{pad}{s.token}.{s.field} = {self.expr(s.value)};")
            elif isinstance(s, If):
                lines.append(f"{pad}if {self.expr(s.condition)} {{")
                lines += self.statements(s.then, depth + 1)
                if s.otherwise:
                    lines.append(f"{pad}}} else {{")
                    lines += self.statements(s.otherwise, depth + 1)
                lines.append(f"{pad}}}")
            elif isinstance(s, Warn):
                lines.append(f"{pad}warn {string(s.message)};")
            elif isinstance(s, Fail):
                lines.append(f"{pad}fail {string(s.message)};")
        return lines

    # ---- declarations
    def field_text(self, f) -> str:
        if f.clock:
            return f"{f.name}: time;"
        text = f"{f.name}: {f.type}"
        if f.low is not None:
            text += f" in {self.value(f.low, f.type)} .. {self.value(f.high, f.type)}"
        return text + ";"

    def variable(self, v: Variable) -> str:
        text = f"{v.direction} {v.name}: {v.type} = {self.value(v.initial, v.type)}"
        if v.low is not None:
            text += f" in {self.value(v.low, v.type)} .. {self.value(v.high, v.type)}"
        if v.unit is not None:
            text += f" unit {string(v.unit)}"
        if v.follows is not None:
            text += f" follows {v.follows}"
        return text + ";"

    def array(self, a: Array) -> str:
        return f"array {a.name}: {a.type}[{a.length}] = {self.array_source(a.source, a.type)};"

    def array_source(self, source: ArraySource, type_: Type) -> str:
        if source.inner is not None:
            return f"{source.op}({self.array_source(source.inner, type_)})"
        if source.op == "draw":
            kind = INT if source.draw == "randi" else FIXED
            return f"{source.draw}({', '.join(self.value(v, kind) for v in source.args)})"
        return f"[{', '.join(self.raw_value(v, type_) for v in source.values)}]"

    def raw_value(self, raw: int, type_: Type) -> str:
        if type_.kind == "enum":
            return f"{type_.name}.{self.model.enum(type_.name).members[raw]}"
        return self.value(bool(raw), type_) if type_.kind == "bool" else self.value(raw, type_)

    def logic(self, lg: Logic, depth: int) -> list[str]:
        pad, inner = INDENT * depth, INDENT * (depth + 1)
        lines = [f"{pad}logic {element(lg.transition)} {{"]
        for s in lg.selects:
            where = f" where {self.expr(s.where)}" if s.where is not None else ""
            lines.append(f"{inner}{'select' if s.takes else 'peek'} {s.var} from {element(s.place)}{where};")
        if lg.guard is not None:
            lines.append(f"{inner}guard {self.expr(lg.guard)};")
        if lg.output is not None:
            lines.append(f"{inner}output {lg.output};")
        if lg.on_start:
            lines += [f"{inner}on start {{", *self.statements(lg.on_start, depth + 2), f"{inner}}}"]
        if lg.firing_time is not None:
            lines.append(f"{inner}firing_time = {self.expr(lg.firing_time)};")
        if lg.on_complete:
            lines += [f"{inner}on complete {{", *self.statements(lg.on_complete, depth + 2), f"{inner}}}"]
        return lines + [f"{pad}}}"]

    def module(self, m: Module) -> list[str]:
        title = f" {string(m.title)}" if m.title else ""
        lines = [f"module {element(m.name)}{title} {{"]
        if m.places:
            lines.append(INDENT + "places " + ", ".join(self._place(p) for p in m.places) + ";")
        if m.transitions:
            lines.append(INDENT + "transitions " + ", ".join(element(t.name) for t in m.transitions) + ";")
        if m.arcs:
            lines.append(INDENT + "arcs {")
            for a in m.arcs:
                weight = f" * {a.weight}" if a.weight != 1 else ""
                lines.append(f"{INDENT * 2}{element(a.source)} {ARC_RULES[a.kind].arrow} "
                             f"{element(a.target)}{weight};")
            lines.append(INDENT + "}")
        if m.ports:
            ports = ", ".join((f"{p.direction} " if p.direction != "inout" else "") + element(p.place)
                              for p in m.ports)
            lines.append(f"{INDENT}ports {ports};")
        lines += [INDENT + self.variable(v) for v in m.variables]
        for lg in m.logic:
            lines += self.logic(lg, 1)
        lines += [INDENT + self.property(prop) for prop in m.properties]
        return lines + ["}"]

    @staticmethod
    def property(prop: Property) -> str:
        title = f" {string(prop.description)}" if prop.description else ""
        return f"property {element(prop.name)}{title}: {prop.text(element)};"

    def _place(self, p) -> str:
        text = element(p.name)
        if p.token_type:
            text += f": {p.token_type}" + (f"[{p.capacity}]" if p.capacity is not None else "")
        return text

    def dynamics(self) -> list[str]:
        d = self.model.dynamics
        entries = []
        if d.m0:
            items = [f"{element(p)}: " + (str(t) if isinstance(t, int) else
                                            "[" + ", ".join(self.value(v, None) for v in t) + "]")
                     for p, t in d.m0]
            entries.append(f"m0 = {{ {', '.join(items)} }};")
        if d.firing_times or d.default_firing_time:
            items = [f"{element(t)}: {fixed_text(v, self.precision)}" for t, v in d.firing_times]
            if d.default_firing_time:
                items.append(f"allothers: {fixed_text(d.default_firing_time, self.precision)}")
            entries.append(f"ft = {{ {', '.join(items)} }};")
        if d.priorities or d.priority_vars:
            entries.append("ip = { " + ", ".join([f"{element(t)}: {v}" for t, v in d.priorities] +
                                                 [f"{element(t)}: {v}" for t, v in d.priority_vars]) + " };")
        if d.stop_at is not None:
            entries.append(f"stop_at = {fixed_text(d.stop_at, self.precision)};")
        if d.semantics != "pnc":
            entries.append(f"semantics = {d.semantics};")
        if d.delta_time is not None:
            entries.append(f"delta_time = {fixed_text(d.delta_time, self.precision)};")
        if d.max_loop is not None:
            entries.append(f"max_loop = {d.max_loop};")
        if d.start_at:
            entries.append(f"start_at = {fixed_text(d.start_at, self.precision)};")
        if not entries:
            return []
        return ["dynamics {", *(INDENT + e for e in entries), "}"]

    # ---- the whole model
    def model_text(self) -> str:
        m = self.model
        out = [f"# {m.name}: printed by pnc", f"precision {m.precision};", ""]
        for e in m.enums:
            out.append(f"enum {e.name} {{ {', '.join(e.members)} }}")
        for r in m.records:
            out.append(f"token {r.name} {{ " + " ".join(self.field_text(f) for f in r.fields) + " }")
        for c in m.constants:
            out.append(f"const {c.name}: {c.type} = {self.value(c.value, c.type)};")
        out += [self.array(a) for a in m.arrays]
        if len(out) > 3:
            out.append("")
        for kind, item in self._top_level_order():
            if kind == "module":
                out += self.module(item) + [""]
            elif kind == "var":
                out.append(self.variable(item))
            else:
                out += self.logic(item, 0)
        out.append(f"model {element(m.name)} {{ modules {', '.join(element(x.name) for x in m.modules)}; }}")
        out += self.dynamics()
        out += [self.property(prop) for prop in m.properties if prop.module is None]
        return "\n".join(out) + "\n"

    def _top_level_order(self) -> list[tuple[str, object]]:
        """Modules, top-level variables and top-level logic in an order that
        reproduces the model's variable order and logic order when read."""
        module_of_logic = {lg.transition: mod for mod in self.model.modules for lg in mod.logic}
        by_name = {mod.name: mod for mod in self.model.modules}
        var_sequence = _dedupe([("module", v.module) if v.module else ("var", v.name) for v in self.model.variables])
        logic_sequence = _dedupe([("module", module_of_logic[lg.transition].name)
                                  if lg.transition in module_of_logic else ("logic", lg.transition)
                                  for lg in self.model.logic])
        merged = _merge(var_sequence, logic_sequence)
        merged += [("module", mod.name) for mod in self.model.modules if ("module", mod.name) not in merged]
        variables = {v.name: v for v in self.model.variables}
        logic = {lg.transition: lg for lg in self.model.logic}
        lookup = {"module": by_name, "var": variables, "logic": logic}
        return [(kind, lookup[kind][name]) for kind, name in merged]


def _dedupe(sequence: list) -> list:
    out = []
    for item in sequence:
        if item not in out:
            out.append(item)
    return out


def _merge(a: list, b: list) -> list:
    """Merge two orders that share some elements into one consistent with both."""
    out, i, j = [], 0, 0
    while i < len(a) or j < len(b):
        if i < len(a) and j < len(b) and a[i] == b[j]:
            out.append(a[i])
            i, j = i + 1, j + 1
        elif i < len(a) and (j >= len(b) or a[i] not in b[j:]):
            out.append(a[i])
            i += 1
        else:
            out.append(b[j])
            j += 1
    return _dedupe(out)


def print_model(model: Model) -> str:
    return Printer(model).model_text()
