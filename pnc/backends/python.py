"""Emit the Python controller: context for templates/controller.py.j2.

The template lays out what pnc.ir.lower computed; the small formatting
helpers here turn tables into literal text (ASCII only, escaped,
deterministic).
"""

from __future__ import annotations

import jinja2

from pnc.version import __version__
from pnc.ir.limits import MAX_EVENTS_PER_INSTANT
from pnc.ir.rows import Lowered
from pnc.ir.names import python_comment, python_string


def _tuple(items) -> str:
    """A Python tuple literal body: `1, 2,` (a trailing comma keeps 1-tuples tuples)."""
    return "".join(f"{item}, " for item in items).rstrip()


def _line_note(line: int) -> str:
    return f" (line {line})" if line else ""


# --------------------------------------------------------------------------
# Python


def python_context(low: Lowered) -> dict:
    typed = [p for p in low.places if p.record]
    records = {r.name: r for r in low.records}
    logic_index = {t.index for t in low.transitions}
    return dict(
        version=__version__, model_title=_docstring_text(low.model.name),
        sources=[(_docstring_text(path), sha) for path, sha in low.sources],
        class_name=low.python_class, base=low.base, precision=low.precision, scale=low.scale,
        max_events=MAX_EVENTS_PER_INSTANT, counter_max=low.limits.counter_max, default_until=low.default_until,
        command_place=python_string(low.command_place) if low.command_place else "None",
        example_place=python_string(typed[0].name) if typed else "'<typed place>'",
        places=[dict(index=p.index, name_literal=python_string(p.name), note=_place_note(p)) for p in low.places],
        transitions=[_python_transition(t) for t in low.transitions],
        m0=_tuple(p.m0 for p in low.places),
        capacity=", ".join(f"{p.index}: {p.capacity}" for p in typed),
        queues0=", ".join(f"{p.index}: [{', '.join(repr(tok) for tok in p.m0_tokens)}]" for p in typed),
        priority=_tuple(t.priority for t in low.transitions),
        firing_time=_tuple(t.firing_time for t in low.transitions),
        scan_order=_tuple(low.scan_order),
        clock=_tuple(t.clock for t in low.transitions),
        variables=[dict(name_literal=python_string(v.name), kind=v.kind, note=_line_note(v.line)) for v in low.variables],
        var_kinds=_tuple(python_string(v.kind) for v in low.variables),
        var_enums=_tuple(v.enum for v in low.variables),
        var_init=_tuple(v.initial for v in low.variables),
        enums=[_tuple(python_string(m) for m, _ in e.members) for e in low.enums],
        record_fields=", ".join(
            f"{p.index}: ({_tuple('(' + _tuple([python_string(f[0]), python_string(f[2]), f[3]]) + ')' for f in records[p.record].fields)})"
            for p in typed),
        slot_count=len(low.slot_records),
        warn_messages=_tuple(python_string(m) for m in low.warn_messages),
        fail_messages=_tuple(python_string(m) for m in low.fail_messages),
        python_logic=list(low.python_logic),
        try_table=", ".join(f"{t.index}: _try_{t.index}" for t in low.transitions if t.has_try and t.index in logic_index),
        start_table=", ".join(f"{t.index}: _start_{t.index}" for t in low.transitions if t.has_start or t.has_ft),
        complete_table=", ".join(f"{t.index}: _complete_{t.index}" for t in low.transitions if t.has_complete),
        wake_table=", ".join(f"{t.index}: _wake_{t.index}" for t in low.transitions if t.clock),
    )


def _docstring_text(text: str) -> str:
    """Text safe inside a (non-raw) docstring: one line, backslashes doubled, no closing quotes."""
    return python_comment(text).replace("\\", "\\\\").replace(3 * '"', 3 * "'")


def _place_note(p) -> str:
    kind = f" {python_comment(p.record)}[{p.capacity}]" if p.record else ""
    return f"{kind}{_line_note(p.line)}, {p.bound_note()}"


def _python_transition(t) -> dict:
    return dict(
        index=t.index, name_literal=python_string(t.name), note=_line_note(t.line),
        comment=f"{t.index} {python_comment(t.name)}",
        pre=_tuple(f"({i.place}, {i.weight}, {i.select}, {i.keep})" for i in t.inputs),
        post=_tuple(f"({o.place}, {o.weight}, {o.slot})" for o in t.outputs),
        inhibit=_tuple(f"({p}, {w})" for p, w in t.inhibitors))


def render_python(low: Lowered, env: jinja2.Environment) -> str:
    return env.get_template("controller.py.j2").render(**python_context(low))
