"""`pnc convert`: GPenSIM or PNML into pnc's DSL, or a model into PNML.

The input is read by `pnc.pipeline.load` like every other command (so it is
validated first); the output is pnc.backends.printer text or
pnc.backends.pnml.  Warnings of the import (processor files pnc cannot run,
MATLAB that is not valid) are printed and also kept as comments at the top of
the .pn file, so the migrating user sees what is left to port.
"""

from __future__ import annotations

import sys
from pathlib import Path

from pnc.errors import Diagnostic, Span, error
from pnc.ir.names import file_stem
from pnc.model import Model
from pnc.output import write_atomically


def run_convert_command(args) -> int:
    from pnc.backends.pnml import write_pnml
    from pnc.cli.show import print_warnings
    from pnc.pipeline import load

    result = load(args.path, args.allow_root)
    print_warnings(result.warnings)
    if args.to == "pnml":
        text, suffix = write_pnml(result.model), ".pnml"
        _warn_about_pnml_losses(result.model, args.path)
    else:
        text, suffix = convert_to_pn(result.model, result.warnings), ".pn"
    if not args.output:
        sys.stdout.write(text)
        return 0
    target = Path(args.output)
    if target.is_dir() or args.output.endswith(("/", "\\")):
        target = target / (file_stem(result.model.name) + suffix)
    try:
        write_atomically(target, text)
    except OSError as problem:
        raise error(f"cannot write '{target}': {problem.strerror or problem}", Span(str(target), 0, 0),
                    "-o needs a writable file or an existing directory") from None
    print(f"wrote {target}", file=sys.stderr)
    return 0


def convert_to_pn(model: Model, warnings: list[Diagnostic]) -> str:
    from pnc.backends.printer import print_model

    header = [f"# converted by pnc from {', '.join(s.path for s in model.sources) or 'a model'}"]
    for warning in warnings:
        where = f"{warning.span}: " if warning.span.line else f"{warning.span.file}: "
        header.append(f"# {where}{warning.message}")
        if warning.hint:
            header.append(f"#     {warning.hint}")
    return _canonical("\n".join(header) + "\n" + print_model(model))


#: above this many lines (a PNML net of thousands of transitions) convert keeps the printer's layout:
#: pnc fmt's proof (two parses, two layouts) would take ten times as long as the conversion
CANONICAL_MAX_LINES = 2000


def _canonical(text: str) -> str:
    """The converted model in `pnc fmt`'s layout, so that `pnc fmt --check`
    passes on what convert wrote (issue 21); the printer's own text if the
    layout cannot prove it says the same (a bug of pnc fmt, never a lost line)."""
    from pnc.errors import PncError
    from pnc.frontend.layout import format_source

    if text.count("\n") > CANONICAL_MAX_LINES:
        return text
    try:
        return format_source(text, "<converted>")
    except PncError:
        return text


def _warn_about_pnml_losses(model: Model, path: str) -> None:
    from pnc.backends.pnml import pnml_losses

    lost = pnml_losses(model)
    if lost:
        print(Diagnostic("warning", "PNML holds the P/T net and its initial marking only; dropped: "
                         + "; ".join(lost), Span(str(path), 0, 0)).render(), file=sys.stderr)
