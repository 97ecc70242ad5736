"""Pictures of a run: tokens and variables against time, and the robot's pose.

`plot_run` draws, as GPenSIM's `plotp` does, the tokens of chosen places over
time as steps (a count holds until the next event) in one panel, and each
chosen variable in a panel of its own, with its range dashed and its unit
from the model (`var x: fixed = 0 in 0 .. 10 unit "mm";`).  `plot_pose`
draws the humanoid's ten links as a stick figure, by forward kinematics
(section III of the seed paper), seen from the front and from the side at
chosen times; `animate_pose` makes the same figure move over the whole run.

matplotlib is an optional extra (`pip install 'pnc[plot]'`): it is imported
only here, only when a picture is asked for, and its absence is a PncError.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pnc.errors import did_you_mean, error
from pnc.model import BOOL, Model, Variable
from pnc.output import write_atomically
from pnc.simulation.trajectory import (Trajectory, default_pose_ticks, format_decimal, movement_ends,
                                       plotted_value, ranged_variables, to_units, token_trajectories,
                                       trajectories)

#: a default plot shows at most this many places and variables
DEFAULT_MAX_PANELS = 12
#: a variable's range is drawn to scale while it is at most this many times
#: wider than the values the run took
RANGE_ZOOM = 25
#: up to this many places asked for by name share one tokens panel, as in
#: GPenSIM's plotp; otherwise each gets its own, since equal counts would
#: hide each other
SHARED_TOKEN_PANEL = 3


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise error("plotting needs matplotlib, which is not installed",
                    hint="pip install 'pnc[plot]'  (or: pip install matplotlib)") from None
    matplotlib.use("Agg")  # files only, never a window
    matplotlib.rcParams["svg.hashsalt"] = "pnc"  # the SVG's ids are the same on every run
    # names from the model are text, never mathtext: 'p$^$' would otherwise stop the plot
    matplotlib.rcParams["text.parse_math"] = False
    import matplotlib.pyplot as plt

    return plt


def _save(figure, path: str | Path, fmt: str | None = None) -> None:
    write_atomically(path, figure_bytes(figure, fmt or _format_of(path)))


def figure_bytes(figure, fmt: str = "png", close: bool = False) -> bytes:
    """The figure as PNG or SVG bytes, with no date or version in it, so the
    same run gives the same bytes."""
    buffer = io.BytesIO()
    metadata = {"Software": None} if fmt == "png" else {"Date": None, "Creator": None}
    figure.savefig(buffer, format=fmt, dpi=100, metadata=metadata)
    if close:
        _pyplot().close(figure)
    return buffer.getvalue()


def _format_of(path: str | Path) -> str:
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in ("png", "svg", "pdf"):
        raise error(f"cannot plot into '{path}': the file name must end in .png, .svg or .pdf")
    return suffix


def _end_tick(run) -> int:
    """Where the plot ends: the run's end (stop time), else its last event."""
    return getattr(run, "end_time", None) or max((event.time for event in run.events), default=0)


# --------------------------------------------------------------------------
# Tokens and variables against time


@dataclass(frozen=True)
class Selection:
    """What a plot shows: places (their tokens) and variables, in model order."""

    places: tuple[str, ...]
    variables: tuple[Variable, ...]
    together: bool = False  # the places asked for share one panel, as in plotp
    transitions: tuple[str, ...] = ()  # drawn as bars while they fire
    left_out: str = ""  # what a default choice did not show, for the title


def choose(model: Model, run, places: list[str] | None = None, variables: list[str] | None = None,
           added=(), transitions: list[str] | None = None) -> Selection:
    """The names asked for (checked, with "did you mean"), or by default:
    the ranged variables that moved, when some did (what a model declares a
    range for is what it is about: a robot's angles, not its counters);
    else what changed: up to DEFAULT_MAX_PANELS places whose tokens changed
    and as many variables that moved (the title says what was left out)."""
    if places or variables or transitions:
        chosen = _known(places or [], [p.name for p in model.places], "place", model, "--places")
        return Selection(chosen, tuple(_variable(model, name) for name in variables or []),
                         together=len(chosen) <= SHARED_TOKEN_PANEL,
                         transitions=_known(transitions or [], [t.name for t in model.transitions], "transition",
                                            model, "--transitions"))
    moved = [t.variable for t in trajectories(model, run, model.variables).values() if t.moved]
    ranged = [v for v in moved if v in ranged_variables(model)]
    if ranged:
        return Selection((), tuple(ranged[:DEFAULT_MAX_PANELS]))
    counts = token_trajectories(model, run, added)
    changed = [p.name for p in model.places if any(n != counts[p.name][0][1] for _, n in counts[p.name])]
    left_out = [f"{len(found) - DEFAULT_MAX_PANELS} more {what} changed"
                for found, what in ((changed, "places"), (moved, "variables")) if len(found) > DEFAULT_MAX_PANELS]
    return Selection(tuple(changed[:DEFAULT_MAX_PANELS]), tuple(moved[:DEFAULT_MAX_PANELS]),
                     left_out="; ".join(left_out) + (" (choose with --places, --plot-variables)" if left_out else ""))


def check_options(model: Model, plot: str | None = None, places=(), variables=(), transitions=(),
                  animation: str | None = None) -> None:
    """What `pnc simulate` checks before it runs: the names and the file
    names of what it will draw, so a mistake costs no run and no output."""
    if plot:
        _format_of(plot)
    if animation and Path(animation).suffix.lower() != ".gif":
        raise error(f"cannot animate into '{animation}': the file name must end in .gif")
    _known(list(places), [p.name for p in model.places], "place", model, "--places")
    _known(list(transitions), [t.name for t in model.transitions], "transition", model, "--transitions")
    for name in variables:
        _variable(model, name)


def _known(names: list[str], known: list[str], what: str, model: Model, option: str) -> tuple[str, ...]:
    for name in names:
        if name not in known:
            raise error(f"{option}: '{name}' is not a {what} of {model.name}", hint=did_you_mean(name, known))
    return tuple(n for n in known if n in names)


def _variable(model: Model, name: str) -> Variable:
    for variable in model.variables:
        if variable.name == name:
            return variable
    raise error(f"--plot-variables: '{name}' is not a variable of {model.name}",
                hint=did_you_mean(name, [v.name for v in model.variables]))


def run_figure(model: Model, run, selection: Selection, added=()):
    """A matplotlib figure: the tokens of the selected places in one panel
    (GPenSIM's plotp), then a panel per selected variable."""
    plt = _pyplot()
    end = _end_tick(run)
    places = selection.places
    groups = [places] if places and selection.together else [(p,) for p in places]
    lanes = selection.transitions
    heights = ([0.5 + 0.32 * len(lanes)] if lanes else []) + [2.4 if len(g) > 1 else 1.25 for g in groups] \
        + [1.9] * len(selection.variables)
    figure, axes = plt.subplots(max(1, len(heights)), 1, sharex=True, squeeze=False,
                                figsize=(8, sum(heights or [1.9]) + 0.9),
                                gridspec_kw={"height_ratios": heights or [1]})
    column = list(axes[:, 0])
    if not heights:
        column[0].text(0.5, 0.5, f"nothing changed before t = {format_decimal(end, model.precision)}",
                       ha="center", va="center", transform=column[0].transAxes)
    if lanes:
        _draw_firings(column.pop(0), model, run, lanes, end)
    counts = token_trajectories(model, run, added) if places else {}
    for group in groups:
        _draw_tokens(column.pop(0), model, counts, group, end)
    chosen = trajectories(model, run, selection.variables)
    for axis, variable in zip(column, selection.variables):
        _draw_variable(axis, chosen[variable.name], model, end)
    axes[-1][0].set_xlabel("time (TU)")
    what = " and ".join(w for w in ("firings" if lanes else "", "tokens" if selection.places else "",
                                    "variables" if selection.variables else "") if w)
    what = what.replace(" and ", ", ", what.count(" and ") - 1)
    figure.suptitle(f"{model.name}: {what or 'the run'} over time"
                    + (f"\n{selection.left_out}" if selection.left_out else ""), fontsize="medium")
    figure.tight_layout()
    return figure


def plot_run(model: Model, run, path: str | Path, places: list[str] | None = None,
             variables: list[str] | None = None, added=(),
             transitions: list[str] | None = None) -> None:
    """`pnc simulate --plot FILE [--places P,...] [--plot-variables V,...] [--transitions T,...]`."""
    fmt = _format_of(path)
    plt = _pyplot()
    figure = run_figure(model, run, choose(model, run, places, variables, added, transitions), added)
    _save(figure, path, fmt)
    plt.close(figure)


def _steps(points, end: int, model: Model, value=lambda v: v) -> tuple[list[float], list[float]]:
    times = [to_units(t, model) for t, _ in points] + [to_units(end, model)]
    values = [value(v) for _, v in points]
    return times, values + values[-1:]


def firing_intervals(run, transition: str, end: int) -> list[tuple[int, int]]:
    """(start, completion) ticks of each firing; one still in flight at the
    end of the run lasts until the end."""
    intervals, started = [], None
    for event in run.events:
        if event.transition != transition:
            continue
        if event.kind == "start":
            started = event.time
        elif event.kind == "complete" and started is not None:
            intervals.append((started, event.time))
            started = None
    if started is not None:
        intervals.append((started, end))
    return intervals


def _draw_firings(axis, model: Model, run, transitions: tuple[str, ...], end: int) -> None:
    """A lane per transition, a bar while it fires (a firing of time 0 is a tick mark)."""
    for lane, transition in enumerate(reversed(transitions)):
        spans = firing_intervals(run, transition, end)
        bars = [(to_units(a, model), to_units(b - a, model)) for a, b in spans if b > a]
        axis.broken_barh(bars, (lane - 0.35, 0.7), color="tab:green", alpha=0.8)
        instant = [to_units(a, model) for a, b in spans if b == a]
        axis.plot(instant, [lane] * len(instant), "|", color="tab:green", markersize=9)
    axis.set_yticks(range(len(transitions)), list(reversed(transitions)))
    axis.set_ylim(-0.6, len(transitions) - 0.4)
    axis.set_ylabel("firing")
    axis.grid(True, axis="x", alpha=0.3)


def _draw_tokens(axis, model: Model, counts: dict[str, tuple], places: tuple[str, ...], end: int) -> None:
    top = 1
    for place in places:
        times, values = _steps(counts[place], end, model, float)
        axis.step(times, values, where="post", linewidth=1.6, label=place)
        top = max(top, max(values))
    axis.set_ylabel("tokens" if len(places) > 1 else f"{places[0]}\n(tokens)")
    axis.set_ylim(-0.1 * top, 1.15 * top)
    axis.yaxis.get_major_locator().set_params(integer=True)
    axis.grid(True, alpha=0.3)
    if len(places) > 1:
        _legend_beside(axis)


def _draw_variable(axis, trajectory: Trajectory, model: Model, end: int) -> None:
    variable = trajectory.variable
    times, values = _steps(trajectory.points, end, model, lambda v: plotted_value(variable, v, model))
    axis.step(times, values, where="post", color="tab:blue", linewidth=1.6, label=trajectory.name)
    unit = f" ({variable.unit})" if variable.unit else ""
    low_high = [min(values), max(values)]
    if variable.low is not None:
        low, high = plotted_value(variable, variable.low, model), plotted_value(variable, variable.high, model)
        label = f"range {low:g} .. {with_unit(high, variable.unit)}"
        if high - low <= RANGE_ZOOM * max(low_high[1] - low_high[0], 1e-9):
            axis.axhline(low, color="tab:red", linestyle="--", linewidth=1, label=label)
            axis.axhline(high, color="tab:red", linestyle="--", linewidth=1)
            low_high = [low, high]
        else:  # a range far wider than the values would flatten them: name it only
            axis.plot([], [], color="tab:red", linestyle="--", linewidth=1, label=label + " (off the scale)")
    _mark_movement_ends(axis, trajectory, model, end)
    _value_ticks(axis, variable, model)
    axis.set_ylabel(f"{trajectory.name}{unit}")
    span = (low_high[1] - low_high[0]) or 1.0
    axis.set_ylim(low_high[0] - 0.08 * span, low_high[1] + 0.12 * span)
    axis.grid(True, alpha=0.3)
    _legend_beside(axis)


def _legend_beside(axis) -> None:
    """The legend right of the panel, never over the curves (tight_layout
    makes room for it)."""
    axis.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small",
                frameon=False)


def with_unit(value: float, unit: str | None) -> str:
    """12.5°, 40 %, 3 mm: a degree sign sits on the number, other units apart."""
    if not unit:
        return f"{value:g}"
    return f"{value:g}{unit}" if unit in ("°", "′", "″") else f"{value:g} {unit}"


def _value_ticks(axis, variable: Variable, model: Model) -> None:
    """Bools and enums are labelled by their values, not by numbers."""
    if variable.type == BOOL:
        axis.set_yticks([0, 1], ["false", "true"])
    elif variable.type.kind == "enum":
        members = model.enum(variable.type.name).members
        axis.set_yticks(range(len(members)), members)
    elif variable.type.kind == "int":
        axis.yaxis.get_major_locator().set_params(integer=True)


def _mark_movement_ends(axis, trajectory: Trajectory, model: Model, end: int) -> None:
    """A dot and "value at t" where each movement ends: what a command achieved."""
    variable = trajectory.variable
    if variable.type.kind != "fixed":  # a counter's every step would be an "end"
        return
    value_at = dict(trajectory.points)
    for tick in movement_ends(trajectory)[:8]:
        t, v = to_units(tick, model), plotted_value(variable, value_at[tick], model)
        near_right = tick > 0.85 * end  # keep the label inside the axes
        axis.plot(t, v, "o", color="tab:blue", markersize=4)
        axis.annotate(f"{with_unit(v, variable.unit)} at t={t:g}", (t, v), textcoords="offset points",
                      xytext=(-4 if near_right else 4, 6), ha="right" if near_right else "left",
                      fontsize="small", color="tab:blue")


# --------------------------------------------------------------------------
# The pose: forward kinematics of the ten links


@dataclass(frozen=True)
class Segment:
    """One link drawn as a segment: where it hangs from and how it points at
    rest.  `parent` is the link whose frame it moves with (None: the pelvis),
    `attach` the joint in the parent's frame, `rest` the unit direction at
    rest, `length` its length.  `mirror` negates alpha for the right side, so
    that Table I's mirror-image ranges give mirror-image motions; `one_dof`:
    the link's only angle is gamma (a forearm or a leg)."""

    link: str
    parent: str | None
    attach: tuple[float, float, float]
    rest: tuple[float, float, float]
    length: float
    mirror: bool = False
    one_dof: bool = False


def body_of(robot) -> tuple[Segment, ...]:
    """The stick figure of the robot described beside the model (the
    [[link]] tables of robot/joints.toml, pnc.simulation.robot): x to the
    robot's right side, y forward, z up (figure 2), the pelvis at 0."""
    names = set(robot.names)
    return tuple(Segment(link.name, link.parent or None, link.attach, link.rest, link.length, link.mirror,
                         one_dof=f"{link.name}.gamma" in names and not {f"{link.name}.alpha", f"{link.name}.beta"}
                         & names) for link in robot.links)


def rotation(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """Rz(gamma) @ Ry(beta) @ Rx(alpha), angles in degrees (x, then y, then z)."""
    a, b, g = np.radians([alpha, beta, gamma])
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(g), -np.sin(g), 0], [np.sin(g), np.cos(g), 0], [0, 0, 1]])
    return rz @ ry @ rx


def joint_rotation(segment: Segment, angles: dict[str, float]) -> np.ndarray:
    """The link's rotation relative to its parent.  A forearm or leg hangs
    along z, where a turn about z would not show: its one angle (gamma in
    Table I) is drawn as what it is on a body, the flexion of the elbow or
    knee about the lateral axis."""
    if segment.one_dof:
        return rotation(angles.get(f"{segment.link}.gamma", 0.0), 0.0, 0.0)
    alpha = angles.get(f"{segment.link}.alpha", 0.0)
    beta = angles.get(f"{segment.link}.beta", 0.0)
    gamma = angles.get(f"{segment.link}.gamma", 0.0)
    return rotation(-alpha if segment.mirror else alpha, beta, gamma)


def forward_kinematics(angles: dict[str, float], body: tuple[Segment, ...]
                       ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Each link's (start point, end point, rotation) for angles in degrees.
    A child's joint sits at its parent's end (or at `attach` in the parent's
    frame when the parent is the torso); rotations compose down the chain."""
    placed: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    for segment in body:
        if segment.parent is None:
            base, parent_rotation = np.array(segment.attach, float), np.eye(3)
        else:
            p_start, p_end, parent_rotation = placed[segment.parent]
            offset = np.array(segment.attach, float)
            base = p_end if not offset.any() else p_start + parent_rotation @ offset
        turn = parent_rotation @ joint_rotation(segment, angles)
        end = base + turn @ (np.array(segment.rest, float) * segment.length)
        placed[segment.link] = (base, end, turn)
    return placed


def _angles_at(model: Model, run, tick: int) -> dict[str, float]:
    return {name: to_units(t.value_at(tick), model) for name, t in trajectories(model, run).items()}


def has_pose(model: Model, robot) -> bool:
    """Whether a robot with a stick figure is described beside the model and
    the model has some of its joint angles (HN.alpha ...)."""
    return bool(robot is not None and robot.links and set(robot.names) & {v.name for v in model.variables})


def _need_pose(model: Model, robot, option: str) -> tuple[Segment, ...]:
    if robot is None or not robot.links:
        raise error(f"{option} draws the robot described beside the model (robot/joints.toml and its [[link]] "
                    f"tables), and {model.name} has none", hint="models/humanoid/robot/joints.toml is one")
    if not has_pose(model, robot):
        raise error(f"{option} draws a humanoid, but {model.name} has none of its joint angles",
                    hint="name the angles as models/humanoid does: HN.alpha, TR.beta, LF.gamma, ...")
    return body_of(robot)


def plot_pose(model: Model, run, path: str | Path, times=(), robot=None) -> None:
    """The stick figure at each of `times` (in ticks, as every time in pnc;
    default: 0 and the ends of the movements), front view above, side view
    below."""
    _need_pose(model, robot, "--pose")
    plt = _pyplot()
    figure = pose_figure(model, run, times, robot)
    _save(figure, path)
    plt.close(figure)


def pose_figure(model: Model, run, times=(), robot=None):
    body = _need_pose(model, robot, "the pose")
    plt = _pyplot()
    ticks = [int(t) for t in times] or default_pose_ticks(model, run)
    if any(t < 0 for t in ticks):
        raise error("pose times must not be negative", hint="times start at 0")
    figure, axes = plt.subplots(2, len(ticks), figsize=(2.3 * len(ticks) + 0.6, 6.4), squeeze=False)
    for column, tick in enumerate(ticks):
        angles = _angles_at(model, run, tick)
        links = forward_kinematics(angles, body)
        _draw_view(axes[0][column], links, FRONT)
        _draw_view(axes[1][column], links, SIDE)
        axes[0][column].set_title(f"t = {format_decimal(tick, model.precision)}", fontsize="medium")
        axes[1][column].set_xlabel(_moved_label(angles), fontsize="x-small")
    axes[0][0].set_ylabel("front view\nz (up)")
    axes[1][0].set_ylabel("side view\nz (up)")
    figure.suptitle(f"{model.name}: pose by forward kinematics (left side blue, right side red)")
    figure.tight_layout()
    return figure


def _moved_label(angles: dict[str, float]) -> str:
    nonzero = [f"{name}={value:g}" for name, value in angles.items() if value != 0]
    return "\n".join(nonzero) if nonzero else "all angles 0"


def _colour(link: str) -> str:
    return {"L": "tab:blue", "R": "tab:red"}.get(link[0], "black") if link not in ("TR", "HN") else "black"


FRONT = (0, -1.0)  # seen from the front: the robot's right side on the viewer's left
SIDE = (1, 1.0)    # seen from the robot's right: forward is to the viewer's right


def _draw_view(axis, links, view: tuple[int, float]) -> None:
    """Project on (-x, z) for the front view or (y, z) for the side view."""
    horizontal, sign = view

    def line(a: np.ndarray, b: np.ndarray, **style) -> None:
        axis.plot([sign * a[horizontal], sign * b[horizontal]], [a[2], b[2]], **style)

    for link, (start, end, _) in links.items():
        line(start, end, color=_colour(link), linewidth=3 if link in ("TR", "HN") else 2.2,
             solid_capstyle="round")
    if "HN" in links:
        _, head, head_turn = links["HN"]
        line(head, head + head_turn @ np.array([0.0, 0.1, -0.04]), color="black", linewidth=1.5)  # the nose
        axis.plot(sign * head[horizontal], head[2], "o", color="black", markersize=9, markerfacecolor="white")
    for left, right in (("LA", "RA"), ("LT", "RT")):  # shoulder and hip girdles
        if left in links and right in links:
            line(links[left][0], links[right][0], color="grey", linewidth=2)
    axis.set_xlim(-0.85, 0.85)
    axis.set_ylim(-1.0, 1.0)
    axis.set_aspect("equal")
    axis.set_xticks([])
    axis.set_yticks([])


# --------------------------------------------------------------------------
# The pose over the whole run: an animated GIF

#: an animation has about this many frames, whatever the run's length
ANIMATION_FRAMES = 120


def animation_ticks(model: Model, run, frames: int = ANIMATION_FRAMES) -> list[int]:
    """Evenly spaced times from 0 to the run's end (its last movement if the
    run ends much later), always including the end of every movement."""
    end = _end_tick(run)
    moves = [t for trajectory in trajectories(model, run).values() for t in movement_ends(trajectory)]
    if moves:
        end = min(end, max(moves) + max(1, end // 20))
    step = _nice_step(end / max(1, frames - 1))
    return sorted(set(range(0, end + 1, step)) | {t for t in moves if t <= end} | {end})


def _nice_step(at_least: float) -> int:
    """The smallest 1, 2 or 5 times a power of ten (ticks) of at least `at_least`."""
    scale = 1
    while True:
        for factor in (1, 2, 5):
            if factor * scale >= at_least:
                return factor * scale
        scale *= 10


def animate_pose(model: Model, run, path: str | Path, frames: int = ANIMATION_FRAMES, robot=None) -> None:
    """`pnc simulate --pose-animation FILE.gif`: the stick figure, front and
    side view, moving through the run (one frame per time step, 10 per
    second of film), with the clock and the angles that are not 0."""
    body = _need_pose(model, robot, "--pose-animation")
    if Path(path).suffix.lower() != ".gif":
        raise error(f"cannot animate into '{path}': the file name must end in .gif")
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter

    angles = trajectories(model, run)
    ticks = animation_ticks(model, run, frames)
    figure, (front, side) = plt.subplots(1, 2, figsize=(5.6, 3.9))

    def draw(tick: int):
        values = {name: to_units(t.value_at(tick), model) for name, t in angles.items()}
        links = forward_kinematics(values, body)
        for axis, view, title in ((front, FRONT, "front"), (side, SIDE, "side (robot's right)")):
            axis.clear()
            _draw_view(axis, links, view)
            axis.set_title(title, fontsize="small")
        side.set_xlabel(_moved_label(values), fontsize="x-small")
        figure.suptitle(f"{model.name}: t = {format_decimal(tick, model.precision)} TU", fontsize="medium")
        figure.subplots_adjust(left=0.03, right=0.97, top=0.86, bottom=0.12, wspace=0.08)
        return []

    film = FuncAnimation(figure, draw, frames=ticks, blit=False)
    with _temporary(Path(path)) as scratch:
        film.save(scratch, writer=PillowWriter(fps=10), dpi=80)
        write_atomically(path, scratch.read_bytes())
    plt.close(figure)


class _temporary:
    """A scratch file beside the target, removed afterwards (PillowWriter
    writes to a path; the target itself is written atomically)."""

    def __init__(self, target: Path):
        self.path = target.with_name(f".{target.name}.frames.gif")

    def __enter__(self) -> Path:
        return self.path

    def __exit__(self, *exc) -> None:
        self.path.unlink(missing_ok=True)


# --------------------------------------------------------------------------
# A run with a physics plant: commanded against measured

#: a joint is drawn when its commanded angle moved, or its measured angle
#: strayed from the commanded one by more than this (degrees): a joint the
#: others' motion disturbs
STRAYED_DEGREES = 0.5


def plot_tracking(model: Model, plant_run, path: str | Path, arrivals=(), blocked=None) -> None:
    """`pnc simulate --plant mujoco --plot FILE`: for every joint that moved
    (or strayed),
    the commanded angle (the net's, a step plot) and the measured one (the
    physics), each command's deadline (end of its duration plus the settling
    time) as a dot with the error there, and where a joint was blocked."""
    fmt = _format_of(path)
    plt = _pyplot()
    blocked = blocked or {}
    columns = {name: i for i, name in enumerate(plant_run.joints)}
    first = plant_run.samples[0]
    moving = [name for name, i in columns.items()
              if any(s.commanded[i] != first.commanded[i] or abs(s.measured[i] - s.commanded[i]) > STRAYED_DEGREES
                     for s in plant_run.samples)]
    figure, axes = plt.subplots(max(1, len(moving)), 1, sharex=True, squeeze=False,
                                figsize=(8, 1.9 * max(1, len(moving)) + 0.9))
    times = [to_units(s.tick, model) for s in plant_run.samples]
    for axis, name in zip(axes[:, 0], moving):
        i = columns[name]
        axis.step(times, [s.commanded[i] for s in plant_run.samples], where="post", color="tab:blue",
                  linewidth=1.4, label="commanded (the net)")
        axis.plot(times, [s.measured[i] for s in plant_run.samples], color="tab:orange", linewidth=1.4,
                  label="measured (physics)")
        _mark_deadlines(axis, model, [a for a in arrivals if a.joint == name])
        if name in blocked:
            axis.axvline(to_units(blocked[name], model), color="tab:red", linestyle=":", linewidth=1.5,
                         label=f"blocked at t={to_units(blocked[name], model):g}")
        axis.set_ylabel(f"{name} (°)")
        axis.grid(True, alpha=0.3)
        axis.legend(loc="best", fontsize="small", framealpha=0.9)
    if not moving:
        axes[0][0].text(0.5, 0.5, "no joint moved", ha="center", va="center", transform=axes[0][0].transAxes)
    axes[-1][0].set_xlabel("time (TU)")
    figure.suptitle(f"{model.name}: commanded against measured joint angles (MuJoCo plant)", fontsize="medium")
    figure.tight_layout()
    _save(figure, path, fmt)
    plt.close(figure)


def _mark_deadlines(axis, model: Model, arrivals) -> None:
    """A dot at each command's deadline, labelled with the error there."""
    for arrival in arrivals:
        t = to_units(arrival.deadline, model)
        colour = "tab:green" if arrival.arrived else "tab:red"
        axis.plot(t, arrival.measured, "o", color=colour, markersize=4)
        note = "next command" if arrival.superseded else f"error {arrival.error:.2f}°"
        axis.annotate(note, (t, arrival.measured), textcoords="offset points", xytext=(4, -12),
                      fontsize="x-small", color=colour)
