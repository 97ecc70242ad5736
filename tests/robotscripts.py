"""Random command scripts for the humanoid, as a person or a planner would
write them: any of the 22 joints, goto a target inside its range or add a
step, a start time and a duration (tests/test_robot.py, bench/robot.py).

Commands for one joint may overlap in time: the net queues them, and the
later one starts when the joint is free (docs/humanoid.md, Decisions).
"""

from __future__ import annotations

import random
from pathlib import Path

from pnc.simulation.robot import Robot

HEADER = "module,axis,action,degrees,start_at,duration"


def random_script(robot: Robot, seed: int, commands: int = 12, span: float = 100.0) -> str:
    """A command CSV: `commands` commands starting within `span` TU, each
    lasting 2 to 60 TU, targets anywhere in the joint's range (add: a step of
    up to 40 degrees either way, which the net clamps to the range)."""
    rng = random.Random(seed)
    lines = [HEADER]
    for _ in range(commands):
        joint = rng.choice(robot.joints)
        link, axis = joint.name.split(".")
        if rng.random() < 0.75:
            action, degrees = "goto", rng.uniform(joint.low, joint.high)
        else:
            action, degrees = "add", rng.uniform(-40, 40)
        start, duration = rng.uniform(0, span), rng.uniform(2, 60)
        lines.append(f"{link},{axis},{action},{degrees:.1f},{start:.1f},{duration:.1f}")
    return "\n".join(lines) + "\n"


def write_script(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path
