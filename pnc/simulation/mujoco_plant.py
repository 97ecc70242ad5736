"""The physics-simulated humanoid: a MuJoCo plant, and its video.

`MujocoPlant` loads the robot's MJCF model (robot/humanoid.xml beside the
model) and steps it one physics step per control period: the commanded
angles become the set-points of the joints' position servos, each moved
towards its command no faster than the joint's speed limit (joints.toml, the
NAO's velocities), as a servo's velocity limit does.  The control period is
the physics time step (2 ms), so the controller and the physics advance in
lock step, at the robot's `seconds_per_tu` (0.1 s per TU: one period is
20 ticks of the model's 0.001 TU).

`block(joint, tick)` jams a joint from `tick` on: its range shrinks to the
angle it has then, a mechanical stop its servo pushes against in vain.

mujoco (and imageio for the video) are an optional extra,
`pip install 'pnc[robot]'`; they are imported only here, only when a run
asks for them, and their absence is a PncError.  Rendering is headless:
MUJOCO_GL defaults to egl (Mesa without a GPU; osmesa works too).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

from pnc.errors import error
from pnc.output import write_atomically
from pnc.simulation.plant import Sample
from pnc.simulation.robot import Robot


def _mujoco():
    os.environ.setdefault("MUJOCO_GL", "egl")  # read when mujoco creates a GL context
    try:
        import mujoco
    except ImportError:
        raise error("--plant mujoco needs MuJoCo, which is not installed",
                    hint="pip install 'pnc[robot]'  (or: pip install 'mujoco>=3,<5')") from None
    return mujoco


class MujocoPlant:
    """The robot's MJCF model as a plant of pnc.simulation.plant."""

    def __init__(self, robot: Robot, ticks_per_tu: int, initial: Sequence[float] | None = None):
        mujoco = self.mujoco = _mujoco()
        try:
            self.model = mujoco.MjModel.from_xml_path(str(robot.mjcf))
        except (ValueError, OSError) as problem:
            raise error(f"cannot load the robot's MuJoCo model {robot.mjcf}: {problem}") from None
        self.data = mujoco.MjData(self.model)
        self.joints = robot.names
        self.ticks_per_tu = ticks_per_tu
        self.seconds_per_tick = robot.seconds_per_tu / ticks_per_tu
        self.period_ticks = self._period_ticks(robot)
        self._joint_ids = [self._id(mujoco.mjtObj.mjOBJ_JOINT, name, "joint", robot) for name in self.joints]
        self._actuators = [self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, name, "actuator", robot) for name in self.joints]
        self._qpos = [int(self.model.jnt_qposadr[j]) for j in self._joint_ids]
        self._max_step = [j.speed * self.model.opt.timestep for j in robot.joints]  # rad per physics step
        for address, angle in zip(self._qpos, initial or [0.0] * len(self.joints)):
            self.data.qpos[address] = math.radians(angle)
        self._setpoints = [float(self.data.qpos[a]) for a in self._qpos]
        self._blocks: list[tuple[int, int]] = []  # (tick, joint index)
        self.blocked: dict[str, int] = {}         # joint -> tick it was jammed at
        mujoco.mj_forward(self.model, self.data)

    def _period_ticks(self, robot: Robot) -> int:
        exact = self.model.opt.timestep / self.seconds_per_tick
        if exact < 1 or abs(exact - round(exact)) > 1e-9:
            raise error(f"{robot.mjcf}: the time step of {self.model.opt.timestep:g} s is not a whole number of "
                        f"the model's ticks ({self.seconds_per_tick:g} s each at seconds_per_tu = "
                        f"{robot.seconds_per_tu:g})", hint="choose a timestep that is a multiple of one tick")
        return round(exact)

    def _id(self, kind, name: str, what: str, robot: Robot) -> int:
        found = self.mujoco.mj_name2id(self.model, kind, name)
        if found < 0:
            raise error(f"{robot.mjcf} has no {what} named '{name}' (joints.toml names it)")
        return found

    def block(self, joint: str, tick: int) -> None:
        """Jam `joint` from `tick` on."""
        self._blocks.append((tick, self.joints.index(joint)))

    def step(self, tick: int, commanded: Sequence[float]) -> None:
        self._apply_blocks(tick)
        for i, angle in enumerate(commanded):
            target, now, limit = math.radians(angle), self._setpoints[i], self._max_step[i]
            self._setpoints[i] = min(max(target, now - limit), now + limit)
            self.data.ctrl[self._actuators[i]] = self._setpoints[i]
        self.mujoco.mj_step(self.model, self.data)

    def _apply_blocks(self, tick: int) -> None:
        for at, i in [b for b in self._blocks if b[0] <= tick]:
            angle = float(self.data.qpos[self._qpos[i]])
            self.model.jnt_range[self._joint_ids[i]] = (angle, angle)
            self.blocked[self.joints[i]] = at
            self._blocks.remove((at, i))

    def measure(self, tick: int, commanded: Sequence[float]) -> tuple[float, ...]:
        return tuple(math.degrees(self.data.qpos[a]) for a in self._qpos)


# --------------------------------------------------------------------------
# The video

#: frames per second of the film, and its size
VIDEO_FPS, VIDEO_SIZE = 25, (640, 480)


class VideoRecorder:
    """An observer of run_with_plant that films the plant: one frame every
    `speed / fps` seconds of robot time (speed 2: twice as fast as real
    time), with the clock written on it; `save()` writes the MP4."""

    def __init__(self, plant: MujocoPlant, path: str | Path, speed: float = 1.0, camera: str = "front"):
        if Path(path).suffix.lower() != ".mp4":
            raise error(f"cannot film into '{path}': the file name must end in .mp4")
        try:
            import imageio.v2 as imageio  # noqa: F401 - checked now, used in save()
        except ImportError:
            raise error("--video needs imageio, which is not installed",
                        hint="pip install 'pnc[robot]'  (or: pip install imageio imageio-ffmpeg)") from None
        self.plant, self.path, self.camera = plant, Path(path), camera
        self.frame_ticks = max(1, round(speed / VIDEO_FPS / plant.seconds_per_tick))
        self.frames: list = []
        try:
            width, height = VIDEO_SIZE
            self.renderer = plant.mujoco.Renderer(plant.model, height, width)
        except Exception as problem:  # noqa: BLE001 - the GL stack fails in many ways; name it
            raise error(f"cannot render the robot headless (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): {problem}",
                        hint="Debian: apt-get install libegl1 libgl1-mesa-dri (egl), or libosmesa6 and "
                             "MUJOCO_GL=osmesa") from None

    def __call__(self, sample: Sample) -> None:
        if sample.tick % self.frame_ticks == 0:
            self.renderer.update_scene(self.plant.data, camera=self.camera)
            self.frames.append(self._labelled(self.renderer.render(), sample.tick))

    def _labelled(self, pixels, tick: int):
        from PIL import Image, ImageDraw, ImageFont

        image = Image.fromarray(pixels)
        draw = ImageDraw.Draw(image)
        text = f"t = {tick / self.plant.ticks_per_tu:.1f} TU ({tick * self.plant.seconds_per_tick:.1f} s)"
        jammed = [f"{name} blocked" for name, at in self.plant.blocked.items() if at <= tick]
        try:
            font = ImageFont.load_default(size=20)
        except TypeError:  # Pillow < 10.1: one size only
            font = ImageFont.load_default()
        for row, line in enumerate([text, *jammed]):
            draw.text((12, 10 + 26 * row), line, fill=(20, 20, 30) if row == 0 else (190, 20, 20), font=font)
        import numpy as np

        return np.asarray(image)

    def save(self) -> None:
        import imageio.v2 as imageio

        scratch = self.path.with_name(f".{self.path.name}.frames.mp4")
        try:
            with imageio.get_writer(scratch, fps=VIDEO_FPS, codec="libx264", quality=7,
                                    macro_block_size=16, ffmpeg_log_level="error") as writer:
                for frame in self.frames:
                    writer.append_data(frame)
            write_atomically(self.path, scratch.read_bytes())
        finally:
            scratch.unlink(missing_ok=True)
        self.renderer.close()
