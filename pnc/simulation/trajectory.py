"""Trajectories of a simulation run: variables (`pnc simulate --variables`,
`--angles`) and token counts (`--plot --places`).

A *trajectory* is the history of one variable (for the humanoid: the 22
angles, `HN.alpha` ...): its initial value at time 0 and every value it took
afterwards, read from the `changes` of the run's events.  A place's token
count is replayed from the starts (inputs leave) and completions (outputs
arrive).  Times are in ticks and fixed-point values are scaled ints, as
everywhere in pnc (pnc/model); only the CSV and the plots turn them into
decimals.

The CSV has a `time` column and one column per variable, named as declared
(`--variables`: every variable; `--angles`: the ranged ones).  Its first row
holds the initial values at time 0; after that there is one row per instant
at which some of them changed, holding every value after that instant.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from pnc.model import FIXED, EnumValue, Model, Value, Variable
from pnc.model.arcs import ArcKind
from pnc.output import write_atomically


@dataclass(frozen=True)
class Trajectory:
    """One variable over time: `points` are (tick, value) pairs in time order,
    the first being the initial value at tick 0."""

    name: str
    variable: Variable
    points: tuple[tuple[int, Value], ...]

    @property
    def moved(self) -> bool:
        return len(self.points) > 1

    def value_at(self, tick: int) -> Value:
        """The value after everything that happened up to and including `tick`."""
        value = self.points[0][1]
        for when, new in self.points:
            if when > tick:
                break
            value = new
        return value


def ranged_variables(model: Model) -> tuple[Variable, ...]:
    """The variables with a declared range that the net writes, in declaration order (the angles); an input is
    the environment's (the trace does not list it: with a plant, --angles shows it as `<joint>_measured`)."""
    return tuple(v for v in model.variables if v.low is not None and v.high is not None and not v.is_input)


def trajectories(model: Model, run, variables: tuple[Variable, ...] | None = None) -> dict[str, Trajectory]:
    """The trajectory of each of `variables` (default: the ranged ones),
    keyed by name, in declaration order.

    `run` is anything with `events` whose items have `time` (ticks) and
    `changes` ((name, value) pairs), as `pnc.simulation.run.Run` has.
    """
    variables = ranged_variables(model) if variables is None else variables
    points: dict[str, list[tuple[int, Value]]] = {v.name: [(0, v.initial)] for v in variables}
    for event in run.events:
        if event.kind == "marking":  # (place, tokens), not variables
            continue
        for name, value in event.changes:
            if name in points:
                points[name].append((event.time, value))
    return {v.name: Trajectory(v.name, v, tuple(points[v.name])) for v in variables}


def angle_rows(model: Model, run, variables: tuple[Variable, ...] | None = None
               ) -> list[tuple[int, tuple[Value, ...]]]:
    """The CSV rows as data: (tick, values in declaration order), the initial
    row first, then one row per instant at which one of `variables` (default:
    the ranged ones) changed."""
    variables = ranged_variables(model) if variables is None else variables
    index = {v.name: i for i, v in enumerate(variables)}
    current = [v.initial for v in variables]
    rows: list[tuple[int, tuple[Value, ...]]] = [(0, tuple(current))]
    changed_at: int | None = None
    for event in run.events:
        if event.kind == "marking":
            continue
        touched = [(index[name], value) for name, value in event.changes if name in index]
        if not touched:
            continue
        if changed_at is not None and event.time != changed_at:
            rows.append((changed_at, tuple(current)))
        for i, value in touched:
            current[i] = value
        changed_at = event.time
    if changed_at is not None:
        rows.append((changed_at, tuple(current)))
    return rows


def format_decimal(value: int, precision: int) -> str:
    """A scaled int as a decimal with exactly `precision` decimals (-0.500)."""
    if precision == 0:
        return str(value)
    sign = "-" if value < 0 else ""
    whole, fraction = divmod(abs(value), 10 ** precision)
    return f"{sign}{whole}.{fraction:0{precision}d}"


def format_value(variable: Variable, value: Value, precision: int) -> str:
    if variable.type == FIXED:
        return format_decimal(int(value), precision)
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def angles_csv(model: Model, run, variables: tuple[Variable, ...] | None = None) -> str:
    variables = ranged_variables(model) if variables is None else variables
    lines = [",".join(["time", *(v.name for v in variables)])]
    for tick, values in angle_rows(model, run, variables):
        cells = [format_value(v, value, model.precision) for v, value in zip(variables, values)]
        lines.append(",".join([format_decimal(tick, model.precision), *cells]))
    return "\n".join(lines) + "\n"


def write_angles(model: Model, run, path: str | Path) -> None:
    """Write the angles CSV (see the module docstring) atomically."""
    write_atomically(path, angles_csv(model, run))


def write_variables(model: Model, run, path: str | Path) -> None:
    """Write every variable's values over time as CSV, atomically."""
    write_atomically(path, angles_csv(model, run, model.variables))


def to_units(value: int, model: Model) -> float:
    """A tick count or a scaled fixed value as a float, for plotting only."""
    return value / model.tick_scale()


def plotted_value(variable: Variable, value: Value, model: Model) -> float:
    """A variable's value as a number on a plot's axis: a fixed value in its
    units, an int as it is, a bool 0/1, an enum by its member's index."""
    if variable.type == FIXED:
        return to_units(int(value), model)
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, EnumValue):
        return float(model.enum(value.enum).members.index(value.member))
    return float(value)


def token_trajectories(model: Model, run, added=()) -> dict[str, tuple]:
    """place -> ((tick, tokens), ...): the initial marking, then a point
    after every instant at which the count changed: tokens `added` from
    outside ((tick, place, count), at the beginning of their instant), inputs
    leaving when a firing starts, outputs arriving when it completes.  Its
    last points agree with the run's final marking line."""
    counts = {p.name: 0 for p in model.places}
    for place, tokens in model.dynamics.m0:
        counts[place] += tokens if isinstance(tokens, int) else len(tokens)
    outside = sorted(added)
    while outside and outside[0][0] == 0:
        counts[outside[0][1]] += outside.pop(0)[2]
    taken: dict[str, list[tuple[str, int]]] = {t.name: [] for t in model.transitions}
    given: dict[str, list[tuple[str, int]]] = {t.name: [] for t in model.transitions}
    for arc in model.arcs:
        if arc.kind is ArcKind.NORMAL:
            (taken[arc.target] if arc.target in taken else given[arc.source]).append(
                (arc.source if arc.target in taken else arc.target, arc.weight))
    points = {place: [(0, n)] for place, n in counts.items()}

    def change(place: str, tick: int, delta: int) -> None:
        counts[place] += delta
        series = points[place]
        if series[-1][0] == tick:
            series[-1] = (tick, counts[place])
        else:
            series.append((tick, counts[place]))

    for event in run.events:
        while outside and event.kind in ("start", "complete", "end") and (
                outside[0][0] <= event.time if event.kind != "end" else outside[0][0] < event.time):
            tick, place, count = outside.pop(0)
            change(place, tick, count)
        moves = taken if event.kind == "start" else given if event.kind == "complete" else None
        if moves is None:
            continue
        sign = -1 if event.kind == "start" else 1
        for place, weight in moves.get(event.transition, ()):
            change(place, event.time, sign * weight)
    return {place: tuple(series) for place, series in points.items()}


def movement_ends(trajectory: Trajectory) -> list[int]:
    """Ticks at which a movement of this angle ends: its last change, and every
    change after which it reverses direction or rests at least three times as
    long as it took for its previous step (used to pick default pose times)."""
    points = trajectory.points
    ends = []
    for i in range(1, len(points)):
        if i == len(points) - 1:
            ends.append(points[i][0])
            continue
        before, here, after = points[i - 1], points[i], points[i + 1]
        reverses = (here[1] - before[1]) * (after[1] - here[1]) < 0
        rests = (after[0] - here[0]) > 3 * max(1, here[0] - before[0])
        if reverses or rests:
            ends.append(here[0])
    return ends


def default_pose_ticks(model: Model, run, limit: int = 6) -> list[int]:
    """Time 0 and the ends of movements, at most `limit` of them, evenly thinned."""
    ends: set[int] = {0}
    for trajectory in trajectories(model, run).values():
        ends.update(movement_ends(trajectory))
    ticks = sorted(ends)
    if len(ticks) <= limit:
        return ticks
    step = (len(ticks) - 1) / (limit - 1)
    return sorted({ticks[round(i * step)] for i in range(limit)})


def moved(trajectory_map: dict[str, Trajectory]) -> list[Trajectory]:
    return [t for t in trajectory_map.values() if t.moved]
