"""The closed loop on the physics-simulated humanoid: does every joint arrive?

    python bench/robot.py [--scripts N] [--commands K] [--video-frames]

Runs the generated controller with the MuJoCo plant (pnc simulate --plant
mujoco) on figure 5 and on N random command scripts (tests/robotscripts.py,
seeds 1..N), each until 10 TU after the net is idle, and prints, side by side
with the ideal plant (measured = commanded: the loop as it was before the
physics), how far each command's joint is from its target at its deadline:
the end of its duration plus a settling time of max(10 % of the duration,
2 TU).  The target (issue 16) is every checked command within 1°.  A command
superseded by its joint's next command before its deadline is counted apart
(measured when the next one starts; it has no time to settle).  Also: the
worst distance between commanded and measured of any joint at any sample, and
the wall time of the physics.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO))

from robotscripts import random_script, write_script  # noqa: E402

from pnc.frontend.tokens import read_tokens_csv  # noqa: E402
from pnc.model.interface import command_place  # noqa: E402
from pnc.pipeline import load, python_controller, simulate  # noqa: E402
from pnc.simulation.plant import ARRIVAL_TOLERANCE, IdealPlant, arrivals, run_with_plant  # noqa: E402
from pnc.simulation.robot import load_robot  # noqa: E402

HUMANOID = REPO / "models" / "humanoid"
AFTER_IDLE_TU = 10


def measure(model, robot, script: Path, plant_kind: str) -> dict:
    from pnc.simulation.mujoco_plant import MujocoPlant

    place = command_place(model)
    tokens = {place: read_tokens_csv(model, place, str(script))}
    scale = model.tick_scale()
    idle = simulate(model, tokens=tokens, until=2000 * scale)  # ends quiescent when the last command is done
    until = idle.end_time + AFTER_IDLE_TU * scale
    program, controller = python_controller(model)
    plant = MujocoPlant(robot, scale) if plant_kind == "mujoco" else IdealPlant(robot.names, 20)
    started = time.perf_counter()
    plant_run = run_with_plant(program, controller, plant, until, tokens)
    seconds = time.perf_counter() - started
    found = arrivals(plant_run, {j.name: j.module for j in robot.joints}, scale)
    checked = [a for a in found if not a.superseded]
    errors = [a.error for a in checked]
    stray = max(abs(c - m) for s in plant_run.samples for c, m in zip(s.commanded, s.measured))
    return {"commands": len(found), "checked": len(checked), "arrived": sum(a.arrived for a in checked),
            "superseded": len(found) - len(checked), "worst": max(errors, default=0.0),
            "mean": sum(errors) / len(errors) if errors else 0.0, "stray": stray, "until": until / scale,
            "seconds": seconds}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scripts", type=int, default=5, help="how many random scripts (seeds 1..N)")
    parser.add_argument("--commands", type=int, default=12, help="commands per random script")
    args = parser.parse_args(argv)
    model = load(HUMANOID).model
    robot = load_robot(HUMANOID / "robot" / "joints.toml")
    scripts = [("figure 5", HUMANOID / "commands" / "figure5.csv")]
    scratch = Path(tempfile.mkdtemp(prefix="pnc-robot-bench-"))
    for seed in range(1, args.scripts + 1):
        text = random_script(robot, seed, args.commands)
        scripts.append((f"random seed {seed}", write_script(scratch / f"random{seed}.csv", text)))
    print(f"closed loop, MuJoCo plant vs ideal plant; target: every checked command within "
          f"{ARRIVAL_TOLERANCE:g}° at end + max(10 %, 2 TU)\n")
    print("| script | TU | commands | checked | superseded | arrived (ideal) | arrived (MuJoCo) | worst error (ideal) "
          "| worst error (MuJoCo) | mean error (MuJoCo) | worst stray, any joint, any time (MuJoCo) | physics wall time |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    all_met = True
    for name, path in scripts:
        ideal, physics = measure(model, robot, path, "ideal"), measure(model, robot, path, "mujoco")
        all_met &= physics["arrived"] == physics["checked"]
        print(f"| {name} | {physics['until']:g} | {physics['commands']} | {physics['checked']} | "
              f"{physics['superseded']} | {ideal['arrived']}/{ideal['checked']} | "
              f"{physics['arrived']}/{physics['checked']} | {ideal['worst']:.3f}° | {physics['worst']:.3f}° | "
              f"{physics['mean']:.3f}° | {physics['stray']:.2f}° | {physics['seconds']:.1f} s |")
    print(f"\ntarget met: {'yes' if all_met else 'NO'}")
    return 0 if all_met else 1


if __name__ == "__main__":
    sys.exit(main())
