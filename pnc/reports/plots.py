"""Pictures of a run: the angles against time, and the robot's pose.

`plot_angles` draws each angle that moved as a step plot (a value holds until
the next change, like GPenSIM's `plotp`), one subplot per angle, with its
range of motion as dashed lines.  `plot_pose` draws the ten links as a stick
figure, by forward kinematics (section III of the seed paper), seen from the
front and from the side at chosen times.

matplotlib is an optional extra (`pip install 'pnc[plot]'`): it is imported
only here, only when a picture is asked for, and its absence is a PncError.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pnc.errors import error
from pnc.model import Model
from pnc.output import write_atomically
from pnc.simulation.trajectory import (Trajectory, default_pose_ticks, format_decimal, moved, movement_ends, to_units,
                            trajectories)


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise error("plotting needs matplotlib, which is not installed",
                    hint="pip install 'pnc[plot]'  (or: pip install matplotlib)") from None
    matplotlib.use("Agg")  # files only, never a window
    import matplotlib.pyplot as plt

    return plt


def _save(figure, path: str | Path) -> None:
    buffer = io.BytesIO()
    # no timestamp in the file, so the same run gives the same bytes
    figure.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    write_atomically(path, buffer.getvalue())


def _end_tick(run) -> int:
    """Where the plot ends: the run's end (stop time), else its last event."""
    return getattr(run, "end_time", None) or max((event.time for event in run.events), default=0)


# --------------------------------------------------------------------------
# Angles against time


def plot_angles(model: Model, run, path: str | Path) -> None:
    """One step-plot subplot per angle that moved, ROM limits dashed."""
    plt = _pyplot()
    angles = moved(trajectories(model, run))
    end = _end_tick(run)
    rows = max(1, len(angles))
    figure, axes = plt.subplots(rows, 1, sharex=True, figsize=(8, 1.9 * rows + 0.9), squeeze=False)
    if not angles:
        axes[0][0].text(0.5, 0.5, f"no angle moved before t = {format_decimal(end, model.precision)}",
                        ha="center", va="center", transform=axes[0][0].transAxes)
    for axis, trajectory in zip(axes[:, 0], angles):
        _draw_trajectory(axis, trajectory, model, end)
    axes[-1][0].set_xlabel("time (TU)")
    figure.suptitle(f"{model.name}: joint angles that moved (steps of the simulation)")
    figure.tight_layout()
    _save(figure, path)
    plt.close(figure)


def _draw_trajectory(axis, trajectory: Trajectory, model: Model, end: int) -> None:
    times = [to_units(t, model) for t, _ in trajectory.points] + [to_units(end, model)]
    values = [to_units(v, model) for _, v in trajectory.points]
    values.append(values[-1])
    axis.step(times, values, where="post", color="tab:blue", linewidth=1.6, label=trajectory.name)
    low, high = to_units(trajectory.variable.low, model), to_units(trajectory.variable.high, model)
    axis.axhline(low, color="tab:red", linestyle="--", linewidth=1, label=f"ROM {low:g} .. {high:g}")
    axis.axhline(high, color="tab:red", linestyle="--", linewidth=1)
    _mark_movement_ends(axis, trajectory, model, end)
    axis.set_ylabel(f"{trajectory.name} (°)")
    axis.set_ylim(low - 0.08 * (high - low), high + 0.08 * (high - low))
    axis.grid(True, alpha=0.3)
    axis.legend(loc="upper left", fontsize="small", framealpha=0.9)


def _mark_movement_ends(axis, trajectory: Trajectory, model: Model, end: int) -> None:
    """A dot and "value at t" where each movement ends: what a command achieved."""
    value_at = dict(trajectory.points)
    for tick in movement_ends(trajectory)[:8]:
        t, v = to_units(tick, model), to_units(value_at[tick], model)
        near_right = tick > 0.85 * end  # keep the label inside the axes
        axis.plot(t, v, "o", color="tab:blue", markersize=4)
        axis.annotate(f"{v:g}° at t={t:g}", (t, v), textcoords="offset points",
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
    that Table I's mirror-image ranges give mirror-image motions."""

    link: str
    parent: str | None
    attach: tuple[float, float, float]
    rest: tuple[float, float, float]
    length: float
    mirror: bool = False


# x: to the robot's right side, y: forward, z: up (figure 2); pelvis at 0.
BODY = (
    Segment("TR", None, (0.0, 0.0, 0.0), (0, 0, 1), 0.55),
    Segment("HN", "TR", (0.0, 0.0, 0.55), (0, 0, 1), 0.25),
    Segment("LA", "TR", (-0.2, 0.0, 0.5), (0, 0, -1), 0.3),
    Segment("RA", "TR", (0.2, 0.0, 0.5), (0, 0, -1), 0.3, mirror=True),
    Segment("LF", "LA", (0.0, 0.0, 0.0), (0, 0, -1), 0.27),
    Segment("RF", "RA", (0.0, 0.0, 0.0), (0, 0, -1), 0.27, mirror=True),
    Segment("LT", None, (-0.1, 0.0, 0.0), (0, 0, -1), 0.45),
    Segment("RT", None, (0.1, 0.0, 0.0), (0, 0, -1), 0.45, mirror=True),
    Segment("LL", "LT", (0.0, 0.0, 0.0), (0, 0, -1), 0.45),
    Segment("RL", "RT", (0.0, 0.0, 0.0), (0, 0, -1), 0.45, mirror=True),
)
ONE_DOF = {"LF", "RF", "LL", "RL"}  # gamma only: elbow and knee flexion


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
    if segment.link in ONE_DOF:
        return rotation(angles.get(f"{segment.link}.gamma", 0.0), 0.0, 0.0)
    alpha = angles.get(f"{segment.link}.alpha", 0.0)
    beta = angles.get(f"{segment.link}.beta", 0.0)
    gamma = angles.get(f"{segment.link}.gamma", 0.0)
    return rotation(-alpha if segment.mirror else alpha, beta, gamma)


def forward_kinematics(angles: dict[str, float]) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Each link's (start point, end point, rotation) for angles in degrees.
    A child's joint sits at its parent's end (or at `attach` in the parent's
    frame when the parent is the torso); rotations compose down the chain."""
    placed: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    for segment in BODY:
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


def plot_pose(model: Model, run, path: str | Path, times=()) -> None:
    """The stick figure at each of `times` (in ticks, as every time in pnc;
    default: 0 and the ends of the movements), front view above, side view
    below."""
    known = {f"{s.link}.{axis}" for s in BODY for axis in ("alpha", "beta", "gamma")}
    if not known & {v.name for v in model.variables}:
        raise error(f"--pose draws a humanoid, but {model.name} has none of its joint angles",
                    hint="name the angles as models/humanoid does: HN.alpha, TR.beta, LF.gamma, ...")
    plt = _pyplot()
    ticks = [int(t) for t in times] or default_pose_ticks(model, run)
    if any(t < 0 for t in ticks):
        raise error("pose times must not be negative", hint="times start at 0")
    figure, axes = plt.subplots(2, len(ticks), figsize=(2.3 * len(ticks) + 0.6, 6.4), squeeze=False)
    for column, tick in enumerate(ticks):
        angles = _angles_at(model, run, tick)
        links = forward_kinematics(angles)
        _draw_view(axes[0][column], links, FRONT)
        _draw_view(axes[1][column], links, SIDE)
        axes[0][column].set_title(f"t = {format_decimal(tick, model.precision)}", fontsize="medium")
        axes[1][column].set_xlabel(_moved_label(angles), fontsize="x-small")
    axes[0][0].set_ylabel("front view\nz (up)")
    axes[1][0].set_ylabel("side view\nz (up)")
    figure.suptitle(f"{model.name}: pose by forward kinematics (left side blue, right side red)")
    figure.tight_layout()
    _save(figure, path)
    plt.close(figure)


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
    _, head, head_turn = links["HN"]
    line(head, head + head_turn @ np.array([0.0, 0.1, -0.04]), color="black", linewidth=1.5)  # the nose
    axis.plot(sign * head[horizontal], head[2], "o", color="black", markersize=9, markerfacecolor="white")
    for left, right in (("LA", "RA"), ("LT", "RT")):  # shoulder and hip girdles
        line(links[left][0], links[right][0], color="grey", linewidth=2)
    axis.set_xlim(-0.85, 0.85)
    axis.set_ylim(-1.0, 1.0)
    axis.set_aspect("equal")
    axis.set_xticks([])
    axis.set_yticks([])
