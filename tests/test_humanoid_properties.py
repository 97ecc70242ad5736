"""Random command scripts against the humanoid, checked by an independent model.

For any script (any link, axis, action, degrees, start_at and duration) the
simulator must: never stop with an error (so no angle ever leaves its range
of motion: ranges are checked on every assignment), execute the commands for
each angle one after another in script order, clamp targets to Table I, and
time every step as docs/humanoid.md says.  The expectation below is written
from those rules in integer ticks, not from the model's logic blocks.
"""

from __future__ import annotations

from functools import lru_cache

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pnc.model import EnumValue, TokenValue
from pnc.frontend.load import load
from pnc.pipeline import simulate
from pnc.simulation.trajectory import trajectories
from test_humanoid import MODEL, TABLE_I

SCALE = 1000                      # precision 3
DELTA, STEP = 500, 250            # 0.5 degree, 0.25 TU, scaled
AXES = ("alpha", "beta", "gamma")
ONE_DOF = {"LF", "RF", "LL", "RL"}


@lru_cache(maxsize=1)
def humanoid():
    return load(MODEL).model


def rom(link: str, axis: str) -> tuple[int, int] | None:
    limits = TABLE_I[link][AXES.index(axis)]
    return None if limits is None else (limits[0] * SCALE, limits[1] * SCALE)


def ceil_div(a: int, b: int) -> int:
    return -(-a // b)


def expected(commands) -> tuple[dict[str, list[tuple[int, int]]], int]:
    """Per angle its (tick, value) changes, and the number of warnings."""
    value: dict[str, int] = {}
    free_at: dict[str, int] = {}
    changes: dict[str, list[tuple[int, int]]] = {}
    warnings = 0
    for link, axis, action, degrees, start_at, duration in commands:
        limits = rom(link, axis)
        if link in ONE_DOF and axis != "gamma":
            warnings += 1                          # dropped by tRejectCommand
            continue
        name = f"{link}.{axis}"
        current = value.get(name, 0)
        goal = degrees if action == "goto" else current + degrees
        if not limits[0] <= goal <= limits[1]:
            warnings += 1                          # clamped
            goal = min(max(goal, limits[0]), limits[1])
        n = ceil_div(abs(goal - current), DELTA)
        start = max(start_at, free_at.get(name, 0))
        duration = max(0, duration)
        if n and duration < n * STEP:
            warnings += 1                          # back to back
        done = start
        for k in range(1, n + 1):
            done = max(start + k * duration // n, done + STEP)   # pause until due, then a 0.25 TU move
            step = min(k * DELTA, abs(goal - current))
            changes.setdefault(name, []).append((done, current + (step if goal > current else -step)))
        value[name], free_at[name] = goal, done
    return changes, warnings


def token(link, axis, action, degrees, start_at, duration) -> TokenValue:
    return TokenValue("Command", (EnumValue("Link", link), EnumValue("Axis", axis), EnumValue("Action", action),
                                  degrees, start_at, duration))


# Commands for a few links only and at most 6 of them, so that no link buffer
# (8 commands) ever fills and holds a command back.
commands_strategy = st.lists(
    st.tuples(
        st.sampled_from(["HN", "TR", "LF", "RL", "RA"]),
        st.sampled_from(AXES),
        st.sampled_from(["add", "goto"]),
        st.integers(-90_000, 90_000).map(lambda v: v - v % 5),   # degrees, to 0.005
        st.integers(0, 40_000),                                  # start_at, in ticks
        st.integers(-1_000, 30_000),                             # duration, in ticks
    ),
    max_size=6,
)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(commands_strategy)
def test_random_scripts_follow_the_rules(commands):
    model = humanoid()
    run = simulate(model, until=600 * SCALE, tokens={"pCommandsBuffer": [token(*c) for c in commands]})
    assert run.reason in ("quiescent", "stop"), run.reason      # never a run-time error, never stuck
    assert run.reason == "quiescent"                            # everything done: idle, waiting for commands
    changes, warnings = expected(commands)
    got = {name: list(t.points[1:]) for name, t in trajectories(model, run).items() if t.moved}
    assert got == {name: points for name, points in changes.items() if points}
    assert sum(1 for e in run.events if e.kind == "warn") == warnings
    for name, t in trajectories(model, run).items():             # inside Table I at every step
        low, high = t.variable.low, t.variable.high
        assert all(low <= v <= high for _, v in t.points), name
