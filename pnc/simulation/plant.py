"""The plant: what a controller's joint angles drive, and what it measures.

A `Plant` takes the commanded angles (the model's variables, in degrees)
once per control period and says where the joints really are.  The
`IdealPlant` is the default of every run: measured = commanded, so a run
without a plant is today's run.  The MuJoCo plant (pnc.simulation.
mujoco_plant) steps a physics model instead.

`run_with_plant` steps the generated Python controller and a plant in lock
step: at each control tick t the controller runs every instant before t, the
plant's measured angles are written into the inputs that follow the joints'
angles (`input HN.alpha_measured ... follows HN.alpha`: the encoders), the
controller runs the instant t, its angles become the plant's set-points, and
the plant advances one period.  So a model that reads its encoders sees the
robot (a move can complete when the joint arrives, a jammed joint can time
out); a model without such inputs runs as without a plant.  The ideal plant
writes nothing (its inputs follow their outputs exactly, as without a plant),
so its run is the run without a plant, event for event.  Times are ticks, as
everywhere in pnc; a plant converts them with the robot's `seconds_per_tu`.

`arrivals` measures the loop: for each command a joint executed, the
measured angle against the command's target at the end of its duration plus
a settling time of max(10 % of the duration, 2 TU).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from pnc.ir.program import Program
from pnc.ir.text import ticks_to_text
from pnc.model import TokenValue
from pnc.simulation.run import Run, Watch, finished_run, started_controller

#: angles are sampled for --angles and the plot every this many TU
SAMPLE_TU = "0.1"
#: the settling time after a command's duration: this share of the duration, at least SETTLE_MIN_TU
SETTLE_SHARE, SETTLE_MIN_TU = 0.1, 2
#: a joint has arrived when it is this close to its target (degrees)
ARRIVAL_TOLERANCE = 1.0


class Plant(Protocol):
    """A robot (or its simulation) driven in control periods of `period_ticks`."""

    joints: tuple[str, ...]
    period_ticks: int

    def measure(self, tick: int, commanded: Sequence[float]) -> tuple[float, ...]:
        """Where the joints are at `tick` (degrees, in `joints` order), when
        `commanded` are the set-points from `tick` on (a real plant has not
        moved on them yet)."""

    def step(self, tick: int, commanded: Sequence[float]) -> None:
        """Take the set-points at `tick` and advance one period."""


class IdealPlant:
    """Measured = commanded: the joints are where the net says they are."""

    measures = False  # nothing to write into the inputs: they follow their outputs exactly

    def __init__(self, joints: Sequence[str], period_ticks: int = 1):
        self.joints = tuple(joints)
        self.period_ticks = period_ticks

    def measure(self, tick: int, commanded: Sequence[float]) -> tuple[float, ...]:
        return tuple(commanded)

    def step(self, tick: int, commanded: Sequence[float]) -> None:
        pass


@dataclass(frozen=True)
class Sample:
    """The commanded and the measured angles (degrees, in the plant's joint order) at `tick`."""

    tick: int
    commanded: tuple[float, ...]
    measured: tuple[float, ...]


@dataclass(frozen=True)
class PlantRun:
    """A run with a plant: the controller's run (its events are those of
    the run without a plant), the samples, and the initial values of the
    model's variables (raw, by name), from which the events' changes start."""

    run: Run
    joints: tuple[str, ...]
    samples: tuple[Sample, ...]
    initial: tuple[tuple[str, int], ...] = ()


#: observer(sample) is called at every control tick (a video recorder is one)
Observer = Callable[[Sample], None]


def run_with_plant(program: Program, controller_class, plant: Plant, until: int,
                   tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=(),
                   sample_ticks: int | None = None, observers: Sequence[Observer] = (),
                   watch: Watch | None = None) -> PlantRun:
    """Run the controller and `plant` in lock step from 0 to `until` ticks;
    keep a sample every `sample_ticks` (default SAMPLE_TU) and at the end.
    `watch` stops both at its limits (pnc.simulation.run.Watch)."""
    watch = watch or Watch()
    scale = 10 ** program.precision
    sample_ticks = sample_ticks or round(float(SAMPLE_TU) * scale)
    index = _variable_index(program, plant.joints)
    encoders = _encoders(program, index) if getattr(plant, "measures", True) else []
    controller, refused = started_controller(program, controller_class, tokens)
    pending = sorted(arrivals)
    samples, tick = [], 0
    while True:
        while pending and pending[0][0] <= min(tick, until - 1):
            at, place, count = pending.pop(0)
            controller.advance_to_ticks(at)
            controller.add_tokens(place, count)
        before = tuple(controller.vars[i] / scale for i in index)
        measured = tuple(plant.measure(tick, before))
        if encoders and tick < until:
            if not watch.run(controller, tick):
                break
            controller.advance_to_ticks(tick)  # the encoders are read at the beginning of the instant
            _write_encoders(controller, encoders, measured, scale)
        if not watch.run(controller, min(tick + 1, until)):  # every instant up to and including tick
            break
        commanded = tuple(controller.vars[i] / scale for i in index)
        sample = Sample(tick, commanded, measured if encoders else tuple(plant.measure(tick, commanded)))
        for observer in observers:
            observer(sample)
        if tick % sample_ticks == 0 or tick >= until:
            samples.append(sample)
        if tick >= until:
            break
        plant.step(tick, commanded)
        tick = min(tick + plant.period_ticks, until)
    watch.run(controller, until)
    initial = tuple((row.name, row.initial) for row in program.variables)
    return PlantRun(finished_run(program, controller, until, refused, watch), plant.joints, tuple(samples), initial)


def _encoders(program: Program, joints: Sequence[int]) -> list[tuple[int, int, int, int]]:
    """(joint column, input number, low, high) of each input that follows a joint's angle."""
    found = []
    for k, row in enumerate(program.inputs):
        if row.follows in joints:
            found.append((joints.index(row.follows), k, row.low, row.high))
    return found


def _write_encoders(controller, encoders, measured: Sequence[float], scale: int) -> None:
    """The measured angles into the inputs (raw, clamped to what the encoder can say)."""
    for column, k, low, high in encoders:
        controller.set_input_raw(k, min(max(round(measured[column] * scale), low), high))


def _variable_index(program: Program, names: Sequence[str]) -> list[int]:
    position = {row.name: i for i, row in enumerate(program.variables)}
    return [position[name] for name in names]


# --------------------------------------------------------------------------
# Did each joint arrive?


@dataclass(frozen=True)
class Arrival:
    """One command on one joint: it started at `start`, should be at `target`
    by `deadline` (ticks); `error` is |measured - target| there (degrees).
    `superseded`: the joint's next command started before the deadline, so
    the joint is measured when that one starts, and the 1° target does not
    apply (there is no time left to settle)."""

    joint: str
    start: int
    deadline: int
    target: float
    measured: float
    superseded: bool = False

    @property
    def error(self) -> float:
        return abs(self.measured - self.target)

    @property
    def arrived(self) -> bool:
        return self.error <= ARRIVAL_TOLERANCE


def command_targets(plant_run: PlantRun, modules: Mapping[str, str], scale: int) -> list[tuple[str, int, int, float]]:
    """(joint, start tick, deadline tick, target) of every command a joint
    executed, from the axis dispatchers' start events: when a command starts
    the dispatcher of axis module M sets M_goal, M_n, M_t0 and M_dur
    (`modules`: joint -> M).  The action ends at t0 + max(dur, n * 0.25 TU)
    and the deadline adds the settling time."""
    found, values = [], dict(plant_run.initial)
    for event in plant_run.run.events:
        if event.kind not in ("start", "complete"):
            continue
        values.update(event.changes)
        changed = {name for name, _ in event.changes}
        for joint, module in modules.items():
            if event.kind != "start" or f"{module}_t0" not in values or not {f"{module}_goal", f"{module}_n",
                                                                               f"{module}_t0"} & changed:
                continue
            t0, duration = values[f"{module}_t0"], max(0, values[f"{module}_dur"])
            lasts = max(duration, values[f"{module}_n"] * scale // 4)
            settle = max(round(SETTLE_SHARE * lasts), SETTLE_MIN_TU * scale)
            found.append((joint, t0, t0 + lasts + settle, values[f"{module}_goal"] / scale))
    return found


def arrivals(plant_run: PlantRun, modules: Mapping[str, str], scale: int) -> list[Arrival]:
    """Each command's arrival, measured at its deadline (the sample nearest
    it, at most half a sample period later); deadlines after the run's end
    are not checked."""
    targets = command_targets(plant_run, modules, scale)
    samples = plant_run.samples
    column = {name: i for i, name in enumerate(plant_run.joints)}
    out = []
    for joint, start, deadline, target in targets:
        if deadline > samples[-1].tick:
            continue
        following = [s for j, s, _, _ in targets if j == joint and start < s <= deadline]
        if following:
            deadline = min(following)
        sample = next(s for s in samples if s.tick >= deadline)
        out.append(Arrival(joint, start, deadline, target, sample.measured[column[joint]], bool(following)))
    return out


# --------------------------------------------------------------------------
# The angles CSV of a run with a plant


def samples_csv(plant_run: PlantRun, precision: int) -> str:
    """`time`, then for each joint its commanded angle (named as the variable)
    and `<name>_measured`, one row per sample."""
    header = ["time"] + [c for name in plant_run.joints for c in (name, f"{name}_measured")]
    lines = [",".join(header)]
    for sample in plant_run.samples:
        cells = [f"{_rounded(c, precision)},{_rounded(m, precision)}" for c, m in zip(sample.commanded, sample.measured)]
        lines.append(",".join([ticks_to_text(sample.tick, precision), *cells]))
    return "\n".join(lines) + "\n"


def _rounded(value: float, precision: int) -> str:
    """A float with `precision` decimals, never `-0.000`."""
    return f"{round(value, precision) + 0.0:.{precision}f}"
