"""Drive the generated humanoid controller with the paper's figure-5 commands.

The controller in generated/humanoid.py is what `pnc compile models/humanoid
-o generated/` writes: plain Python, no pnc needed at run time.  This script
pushes the commands into its command buffer, lets a callback stand in for the
servos (one call per completed move), runs the clock to 440 TU and prints the
commanded angles along the way.

With `--plant mujoco` (needs pnc and `pip install 'pnc[robot]'`) the angles
drive the physics-simulated humanoid instead (models/humanoid/robot/), in lock
step: every 2 ms of robot time the controller runs up to that instant and its
angles become the servos' set-points; each line then also shows what the
physics measured.  This is the servo driver of a real robot, ten lines long.

    python examples/python/drive_humanoid.py [--generated DIR] [--commands CSV] [--until T] [--plant mujoco]
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import sys
from collections import Counter
from decimal import Decimal
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CHECKPOINTS = (0, 60, 120, 180, 240)  # TU: where figure 5's commands start and end


def load_controller_module(directory: Path):
    """Import DIR/humanoid.py as a module (the folder need not be a package)."""
    path = directory / "humanoid.py"
    if not path.exists():
        raise SystemExit(f"{path} not found: run `pnc compile models/humanoid -o {directory}` first")
    spec = importlib.util.spec_from_file_location("humanoid_controller", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read_commands(path: Path) -> list[dict[str, str]]:
    """The command script: a CSV with a header row; `#` starts a comment."""
    with open(path, newline="", encoding="utf-8") as handle:
        lines = [line for line in handle if line.strip() and not line.lstrip().startswith("#")]
    return list(csv.DictReader(lines))


def as_token(command: dict[str, str], members: dict[str, str]) -> dict[str, str]:
    """Field values as the controller's `push` takes them: enum members by
    their model spelling (the script may write `hn` or `Gamma`), numbers as text."""
    return {field: members.get(value.strip().lower(), value.strip()) for field, value in command.items()}


def attach_servos(controller, module, moves: Counter) -> None:
    """A completion callback per moving transition (tHNa+, tHNa-, ...): on a
    robot this is where the new angle would be sent to the joint's servo."""
    for name in module.TRANSITIONS:
        if name.endswith(("+", "-")):
            controller.on_complete(name, lambda c, name=name: moves.update([name]))


def angles_line(controller, time: Decimal, names: list[str]) -> str:
    values = controller.variables()
    return f"t={time:.3f} " + " ".join(f"{name}={values[name]:.3f}" for name in names)


class PhysicsServos:
    """The joints of the simulated humanoid, driven by the controller's angles."""

    def __init__(self, controller, scale: int):
        from pnc.simulation.mujoco_plant import MujocoPlant
        from pnc.simulation.robot import load_robot

        robot = load_robot(ROOT / "models/humanoid/robot/joints.toml")
        self.controller, self.scale, self.tick = controller, scale, 0
        self.plant = MujocoPlant(robot, scale)
        self.names = robot.names
        self.index = [controller.program.variables.index(name) for name in robot.names]

    def run_until_ticks(self, until: int) -> None:
        """Controller and physics in lock step, up to (not including) `until`."""
        while self.tick < until:
            self.controller.run_until_ticks(self.tick + 1)  # every instant up to and including this tick
            commanded = [self.controller.vars[i] / self.scale for i in self.index]
            self.plant.step(self.tick, commanded)
            self.tick += self.plant.period_ticks
        self.controller.run_until_ticks(until)

    def measured(self) -> dict[str, float]:
        return dict(zip(self.names, self.plant.measure(self.tick, [])))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generated", type=Path, default=ROOT / "generated", help="folder of humanoid.py")
    parser.add_argument("--commands", type=Path, default=ROOT / "models/humanoid/commands/figure5.csv")
    parser.add_argument("--until", type=Decimal, default=Decimal(440), help="stop time in TU")
    parser.add_argument("--plant", choices=["none", "mujoco"], default="none",
                        help="mujoco: drive the physics-simulated humanoid and print what it measured too")
    args = parser.parse_args(argv)

    module = load_controller_module(args.generated)
    controller = module.HumanoidController()
    members = {m.lower(): m for enum in module.ENUM_MEMBERS for m in enum}
    commands = read_commands(args.commands)
    for command in commands:
        if not controller.push("pCommandsBuffer", as_token(command, members)):
            raise SystemExit(f"the command buffer refused {command}: {controller.error}")
    moves: Counter = Counter()
    attach_servos(controller, module, moves)
    names = sorted({f"{members[c['module'].lower()]}.{members[c['axis'].lower()]}" for c in commands})

    servos = PhysicsServos(controller, module.SCALE) if args.plant == "mujoco" else None
    clock = servos or controller

    def report(time: Decimal) -> None:
        line = angles_line(controller, time, names)
        if servos is not None:
            measured = servos.measured()
            line += " measured " + " ".join(f"{name}={round(measured[name], 3) + 0.0:.3f}" for name in names)
        print(line)

    for checkpoint in CHECKPOINTS:
        if checkpoint < args.until:
            clock.run_until_ticks(checkpoint * module.SCALE + 1)  # everything up to and including t
            report(Decimal(checkpoint))
    clock.run_until_ticks(int(args.until * module.SCALE))  # as `pnc simulate --until`: every instant before it
    report(args.until)
    if controller.error is not None:
        print(f"run-time error: {controller.error}", file=sys.stderr)
        return 1
    print("servo moves: " + ", ".join(f"{name} {count}" for name, count in sorted(moves.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
