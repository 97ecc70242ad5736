"""A robot's description: its joints, their ranges, speed limits and NAO
mapping, read from `robot/joints.toml` beside a model (for the humanoid:
models/humanoid/robot/joints.toml; docs/humanoid.md, "The simulated robot").

The file is data, so that the same script can drive the MuJoCo model beside
it (pnc.simulation.mujoco_plant), a NAO or a ROS 2 `JointTrajectory`: each
joint names the model variable it follows (`HN.alpha`), its range in degrees
(Table I), its speed limit in rad/s and the NAO V5 joint it drives, if any.
`seconds_per_tu` is the scale between the model's time unit and the robot's
seconds.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from pnc.errors import Span, did_you_mean, error
from pnc.model import FIXED, Model

#: where a model keeps its robot, relative to the model's folder
ROBOT_FOLDER = "robot"
JOINTS_FILE = "joints.toml"


@dataclass(frozen=True)
class Joint:
    """One joint: `name` is the model's variable (and the MJCF joint's and
    actuator's name), `low`/`high` its range in degrees, `speed` its limit in
    rad/s, `module` the model's axis module that moves it.  `nao` is the NAO joint it drives ("" for none), whose angle is
    nao_offset + nao_sign * angle, clamped to `nao_range` (degrees)."""

    name: str
    low: float
    high: float
    speed: float
    module: str = ""
    nao: str = ""
    nao_sign: int = 1
    nao_offset: float = 0.0
    nao_range: tuple[float, float] = (-180.0, 180.0)

    def speed_deg_per_tu(self, seconds_per_tu: float) -> float:
        """The speed limit in the model's units: degrees per TU."""
        return math.degrees(self.speed) * seconds_per_tu


@dataclass(frozen=True)
class Link:
    """One link of the stick figure pnc draws (--pose): it hangs from
    `parent`'s frame ("" for the pelvis) at `attach` (all 0: the parent's
    end), points along `rest` with every angle 0, and is `length` long;
    `mirror` negates its alpha (the right side)."""

    name: str
    parent: str
    attach: tuple[float, float, float]
    rest: tuple[float, float, float]
    length: float
    mirror: bool = False


@dataclass(frozen=True)
class Robot:
    """The robot beside a model: its joints in the file's order, the MJCF
    file of its physics model, the TU-to-seconds scale and the links of its
    stick figure (parents first)."""

    path: Path
    joints: tuple[Joint, ...]
    mjcf: Path
    seconds_per_tu: float
    links: tuple[Link, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    def joint(self, name: str) -> Joint:
        for joint in self.joints:
            if joint.name == name:
                return joint
        raise error(f"'{name}' is not a joint of the robot in {self.path}", hint=did_you_mean(name, self.names))


def robot_path(model_path: str | Path) -> Path | None:
    """`robot/joints.toml` in the model's folder (the folder given, or the
    folder of the file given), if it is there."""
    folder = Path(model_path)
    candidate = (folder if folder.is_dir() else folder.parent) / ROBOT_FOLDER / JOINTS_FILE
    return candidate if candidate.is_file() else None


def load_robot(path: str | Path) -> Robot:
    """Read a joints file; a broken file is a PncError naming it."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as problem:
        raise error(f"cannot read the robot description {path}: {problem.strerror}") from None
    except tomllib.TOMLDecodeError as problem:
        raise error(f"{path}: not valid TOML: {problem}", Span(str(path), 1, 1)) from None
    rows = data.get("joint")
    if not isinstance(rows, list) or not rows:
        raise error(f"{path}: no [[joint]] tables", hint="each joint is a [[joint]] table with name, range and speed")
    joints = tuple(_joint(path, row, number) for number, row in enumerate(rows, 1))
    names = [j.name for j in joints]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise error(f"{path}: joint {twice[0]} is described twice")
    scale = data.get("seconds_per_tu")
    if not isinstance(scale, (int, float)) or scale <= 0:
        raise error(f"{path}: seconds_per_tu must be a number above 0, got {scale!r}")
    links = tuple(_link(path, row, number) for number, row in enumerate(data.get("link", []), 1))
    drawn = set()
    for link in links:
        if link.parent and link.parent not in drawn:
            raise error(f"{path}: link {link.name} hangs from {link.parent}, which is not listed before it")
        drawn.add(link.name)
    return Robot(path, joints, path.parent / str(data.get("mjcf", "")), float(scale), links)


def _link(path: Path, row: dict, number: int) -> Link:
    try:
        attach, rest = tuple(float(v) for v in row["attach"]), tuple(float(v) for v in row["rest"])
        if len(attach) != 3 or len(rest) != 3:
            raise ValueError
        return Link(str(row["name"]), str(row.get("parent", "")), attach, rest, float(row["length"]),
                    bool(row.get("mirror", False)))
    except (KeyError, TypeError, ValueError):
        raise error(f"{path}: link {number}: needs name, attach = [x, y, z], rest = [x, y, z] and length",
                    hint="parent and mirror are optional") from None


def _joint(path: Path, row: dict, number: int) -> Joint:
    where = f"{path}: joint {number}"
    try:
        name, (low, high), speed = row["name"], row["range"], row["speed"]
    except (KeyError, TypeError, ValueError):
        raise error(f"{where}: needs name, range = [low, high] and speed (rad/s)",
                    hint=f"it has {', '.join(sorted(row)) or 'nothing'}") from None
    if not low < high or speed <= 0:
        raise error(f"{where} ({name}): needs low < high and speed > 0")
    known = {"name", "module", "range", "speed", "speed_of", "nao", "nao_sign", "nao_offset", "nao_range"}
    unknown = sorted(set(row) - known)
    if unknown:
        raise error(f"{where} ({name}): unknown key '{unknown[0]}'", hint=did_you_mean(unknown[0], known))
    nao = row.get("nao", "")
    if nao and "nao_range" not in row:
        raise error(f"{where} ({name}): maps to {nao} but has no nao_range")
    nao_range = tuple(float(v) for v in row.get("nao_range", (-180.0, 180.0)))
    return Joint(name, float(low), float(high), float(speed), str(row.get("module", "")), nao, int(row.get("nao_sign", 1)),
                 float(row.get("nao_offset", 0.0)), nao_range)


def check_against_model(robot: Robot, model: Model) -> None:
    """Every joint follows a fixed variable of the model with the same range:
    the physics and the net must agree on Table I."""
    variables = {v.name: v for v in model.variables}
    scale = model.tick_scale()
    for joint in robot.joints:
        variable = variables.get(joint.name)
        if variable is None or variable.type != FIXED:
            raise error(f"{robot.path}: joint {joint.name} follows no fixed-point variable of {model.name}",
                        hint=did_you_mean(joint.name, list(variables)))
        declared = (int(variable.low) / scale, int(variable.high) / scale) if variable.low is not None else None
        if declared != (joint.low, joint.high):
            raise error(f"{robot.path}: joint {joint.name} has range {joint.low:g} .. {joint.high:g}, "
                        f"but {model.name} declares {declared}")


def nao_angles(robot: Robot, angles: dict[str, float]) -> dict[str, float]:
    """The model's angles (degrees, by joint name) as NAO joint angles in
    radians, as NAOqi and ROS take them.  Joints with no NAO joint (the
    trunk: the NAO's is rigid) are left out; each angle is clamped to the
    NAO joint's range, which is narrower than Table I's for several joints."""
    out = {}
    for joint in robot.joints:
        if joint.nao and joint.name in angles:
            low, high = joint.nao_range
            degrees = joint.nao_offset + joint.nao_sign * angles[joint.name]
            out[joint.nao] = math.radians(min(max(degrees, low), high))
    return out
