"""Emit: the lowered tables -> the Python controller, the C header, the C trace program.

All content is rendered first; only then is anything written (pnc.output
`write_all`), so a failing compile leaves the previous files untouched.
The templates lay out what pnc.lower computed; the small formatting helpers
here turn tables into literal text (ASCII only, escaped, deterministic).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import jinja2

from pnc import __version__
from pnc.lower import MAX_EVENTS_PER_INSTANT, Lowered, lower
from pnc.model import Model
from pnc.names import python_comment, python_string
from pnc.resources import data_dir


def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(data_dir("templates"))),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False)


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


def render_python(low: Lowered) -> str:
    return _environment().get_template("controller.py.j2").render(**python_context(low))


# --------------------------------------------------------------------------
# C (see pnc.generate_c for the context)


def render_files(model: Model, base: str | None = None) -> dict[str, str]:
    """Every output file's name and content; nothing is written here."""
    from pnc.generate_c import render_header, render_trace_program

    low = lower(model, base)
    env = _environment()
    return {
        f"{low.base}.py": render_python(low),
        f"{low.base}.h": render_header(low, env),
        f"{low.base}_trace.c": render_trace_program(low, env),
    }


def compile_model(model: Model, directory: str | Path, base: str | None = None) -> list[Path]:
    from pnc.output import write_all

    contents = render_files(model, base)
    return write_all(directory, contents)


def footprint(header: Path, base: str) -> tuple[int, int] | None:
    """(flash, RAM) bytes of the controller object alone for a Cortex-M3, if
    arm-none-eabi-gcc and arm-none-eabi-size are installed."""
    gcc, size = shutil.which("arm-none-eabi-gcc"), shutil.which("arm-none-eabi-size")
    if not gcc or not size:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        source = Path(tmp) / "controller.c"
        # one state instance, so RAM counts what a firmware really needs
        source.write_text(f'#define {base.upper()}_IMPLEMENTATION\n#include "{header.resolve()}"\n'
                          f'{base}_state {base}_footprint_state;\n', encoding="utf-8")
        obj = Path(tmp) / "controller.o"
        built = subprocess.run([gcc, "-mcpu=cortex-m3", "-mthumb", "-Os", "-std=c99", "-ffreestanding",
                                "-c", str(source), "-o", str(obj)], capture_output=True, text=True)
        if built.returncode != 0:
            print(built.stderr, file=sys.stderr)
            return None
        out = subprocess.run([size, str(obj)], capture_output=True, text=True, check=True).stdout
    text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
    return text + data, data + bss


def run_compile_command(args) -> int:
    from pnc.parse import load

    loaded = load(args.path)
    for warning in loaded.warnings:
        print(warning.render(), file=sys.stderr)
    written = compile_model(loaded.model, args.output, args.name)
    for path in written:
        print(f"wrote {path}")
    header = next(p for p in written if p.suffix == ".h")
    sizes = footprint(header, header.stem)
    if sizes is not None:
        print(f"cortex-m3 controller object ({header.name}, -Os): flash {sizes[0]} bytes (text+data), "
              f"RAM {sizes[1]} bytes (data+bss, one {header.stem}_state included)")
    return 0
