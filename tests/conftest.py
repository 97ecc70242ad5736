"""Shared pytest configuration.

`pytest --update-goldens` rewrites golden files (error messages, reports,
generated code) instead of comparing against them, so a change of output is
reviewed in the diff rather than silently accepted.
"""

from __future__ import annotations

from pathlib import Path

import os

import pytest
from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parent.parent
#: the Model Checking Contest nets, formulas and oracles (provenance in its README.md)
MCC = REPO / "tests" / "data" / "mcc"


def one_transition_net(module: str, source: str, transition: str, target: str, dynamics: str) -> str:
    """The smallest net a test runs: module `module`, whose one transition moves a token from
    `source` to `target`, and the dynamics block holding `dynamics`."""
    return (f"module {module} {{\n    places {source}, {target};\n    transitions {transition};\n"
            f"    arcs {{ {source} -> {transition} -> {target}; }}\n}}\ndynamics {{ {dynamics} }}\n")

# Under CI the property tests draw the same examples every run, so a landing is
# never decided by luck; locally they explore new examples each time.  A busy
# 2-core CI machine must not fail a test for being slow either.
settings.register_profile("ci", derandomize=True, suppress_health_check=[HealthCheck.too_slow])
if os.environ.get("CI"):
    settings.load_profile("ci")


def pytest_addoption(parser):
    parser.addoption("--update-goldens", action="store_true", default=False,
                     help="rewrite golden files with the current output instead of comparing")


@pytest.fixture
def update_goldens(request) -> bool:
    return request.config.getoption("--update-goldens")


@pytest.fixture
def golden(update_goldens):
    """golden(path, actual): compare `actual` with the file, or rewrite it."""

    def check(path: Path, actual: str) -> None:
        if update_goldens or not path.exists():
            if not update_goldens:
                pytest.fail(f"missing golden file {path}; run pytest --update-goldens and review it")
            path.write_text(actual, encoding="utf-8")
            return
        assert actual == path.read_text(encoding="utf-8"), f"output differs from {path}"

    return check


@pytest.fixture
def count_calls(monkeypatch):
    """count_calls(owner, name) wraps owner.name and returns a function that
    tells how often it was called since: a test bounds work by steps, never
    by wall time (which a loaded machine stretches)."""

    def wrap(owner, name: str):
        original, calls = getattr(owner, name), [0]

        def counted(*args, **kwargs):
            calls[0] += 1
            return original(*args, **kwargs)

        monkeypatch.setattr(owner, name, counted)
        return lambda: calls[0]

    return wrap


@pytest.fixture
def repo_root(monkeypatch) -> Path:
    """Run the test from the repository root (golden messages hold relative paths)."""
    monkeypatch.chdir(REPO)
    return REPO
