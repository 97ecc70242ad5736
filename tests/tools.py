"""What a test needs from the machine, checked one way: a missing tool skips
the test locally and fails it under CI=true (.ci/run installs every tool),
so a CI run never passes by skipping."""

from __future__ import annotations

import os
import shutil

import pytest


def under_ci() -> bool:
    return os.environ.get("CI") == "true"


def require(what: str, found, hint: str = "CI installs it") -> None:
    """Skip (locally) or fail (CI=true) unless `found`; `what` names the missing thing."""
    if found:
        return
    reason = f"{what} not installed ({hint})"
    if under_ci():
        pytest.fail(f"CI=true but {reason}")
    pytest.skip(reason)


def require_tools(*tools: str, hint: str = "CI installs them") -> None:
    """`require` for programs on PATH: every missing one is named."""
    missing = [tool for tool in tools if shutil.which(tool) is None]
    require(", ".join(missing), not missing, hint)
