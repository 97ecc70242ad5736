"""`pnc convert`: GPenSIM or PNML into pnc's DSL, or a model into PNML.

The input is read by `pnc.parse.load` like every other command (so it is
validated first); the output is `pnc.printer` text or `pnc.pnml.write_pnml`.
Warnings of the import (processor files pnc cannot run, MATLAB that is not
valid) are printed and also kept as comments at the top of the .pn file, so
the migrating user sees what is left to port.
"""

from __future__ import annotations

import sys
from pathlib import Path

from pnc.errors import Diagnostic, Span, error
from pnc.model import Model
from pnc.output import write_atomically


def run_convert_command(args) -> int:
    from pnc.cli import print_warnings
    from pnc.parse import load

    result = load(args.path)
    print_warnings(result.warnings)
    if args.to == "pnml":
        text, suffix = _pnml(result.model), ".pnml"
    else:
        text, suffix = convert_to_pn(result.model, result.warnings), ".pn"
    if not args.output:
        sys.stdout.write(text)
        return 0
    target = Path(args.output)
    if target.is_dir() or args.output.endswith(("/", "\\")):
        target = target / (_file_stem(result.model) + suffix)
    write_atomically(target, text)
    print(f"wrote {target}", file=sys.stderr)
    return 0


def convert_to_pn(model: Model, warnings: list[Diagnostic]) -> str:
    from pnc.printer import print_model

    header = [f"# converted by pnc from {', '.join(s.path for s in model.sources) or 'a model'}"]
    for warning in warnings:
        where = f"{warning.span}: " if warning.span.line else f"{warning.span.file}: "
        header.append(f"# {where}{warning.message}")
        if warning.hint:
            header.append(f"#     {warning.hint}")
    return "\n".join(header) + "\n" + print_model(model)


def _pnml(model: Model) -> str:
    try:
        from pnc.pnml import write_pnml
    except ImportError:
        raise error("PNML output is not available in this build (pnc.pnml.write_pnml is missing)",
                    Span("<convert>", 0, 0)) from None
    return write_pnml(model)


def _file_stem(model: Model) -> str:
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in model.name)
    return safe or "model"
