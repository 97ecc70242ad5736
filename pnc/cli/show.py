"""What every command prints the same way: warnings on stderr."""

from __future__ import annotations

import sys

from pnc.errors import Diagnostic


def print_warnings(warnings: list[Diagnostic]) -> None:
    """All of them in one write: stderr is unbuffered, and a model may earn 20,000 of them."""
    if warnings:
        sys.stderr.write("".join(warning.render() + "\n" for warning in warnings))
