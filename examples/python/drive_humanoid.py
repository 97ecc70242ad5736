"""Drive the generated humanoid controller with the paper's figure-5 commands.

The controller in generated/humanoid.py is what `pnc compile models/humanoid
-o generated/` writes: plain Python, no pnc needed at run time.  This script
pushes the commands into its command buffer, lets a callback stand in for the
servos (one call per completed move), runs the clock to 440 TU and prints the
commanded angles along the way.

    python examples/python/drive_humanoid.py [--generated DIR] [--commands CSV] [--until T]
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generated", type=Path, default=ROOT / "generated", help="folder of humanoid.py")
    parser.add_argument("--commands", type=Path, default=ROOT / "models/humanoid/commands/figure5.csv")
    parser.add_argument("--until", type=Decimal, default=Decimal(440), help="stop time in TU")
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

    one_tick = Decimal(1) / module.SCALE
    for checkpoint in CHECKPOINTS:
        if checkpoint < args.until:
            controller.run_until(Decimal(checkpoint) + one_tick)  # everything up to and including t
            print(angles_line(controller, Decimal(checkpoint), names))
    controller.run_until(args.until)  # as `pnc simulate --until`: every instant before it
    print(angles_line(controller, args.until, names))
    if controller.error is not None:
        print(f"run-time error: {controller.error}", file=sys.stderr)
        return 1
    print("servo moves: " + ", ".join(f"{name} {count}" for name, count in sorted(moves.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
