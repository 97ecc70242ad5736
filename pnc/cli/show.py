"""What every command prints the same way: warnings on stderr."""

from __future__ import annotations

import sys

from pnc.errors import Diagnostic


def print_warnings(warnings: list[Diagnostic]) -> None:
    for warning in warnings:
        print(warning.render(), file=sys.stderr)
