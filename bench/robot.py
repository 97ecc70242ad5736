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
worst distance between commanded and measured of any joint at any sample, the
faults the net reported (an axis whose joint did not arrive by its deadline),
and the wall time of the physics.  Then figure 5 with a jammed joint
(`--block JOINT@T`, default HN.alpha@150): when the net reported the fault
against the joint's deadline, the commands it refused, and whether the other
joints arrived.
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


def measure(model, robot, script: Path, plant_kind: str, blocks=()) -> dict:
    from pnc.simulation.mujoco_plant import MujocoPlant

    place = command_place(model)
    tokens = {place: read_tokens_csv(model, place, str(script))}
    scale = model.tick_scale()
    idle = simulate(model, tokens=tokens, until=2000 * scale)  # ends quiescent when the last command is done
    until = idle.end_time + AFTER_IDLE_TU * scale
    program, controller = python_controller(model)
    plant = MujocoPlant(robot, scale) if plant_kind == "mujoco" else IdealPlant(robot.names, 20)
    for joint, tick in blocks:
        plant.block(joint, tick)
    started = time.perf_counter()
    plant_run = run_with_plant(program, controller, plant, until, tokens)
    seconds = time.perf_counter() - started
    found = arrivals(plant_run, {j.name: j.module for j in robot.joints}, scale)
    checked = [a for a in found if not a.superseded]
    errors = [a.error for a in checked]
    stray = max(abs(c - m) for s in plant_run.samples for c, m in zip(s.commanded, s.measured))
    faults = [e for e in plant_run.run.events if e.kind == "start" and e.transition.endswith("Timeout")]
    return {"commands": len(found), "checked": len(checked), "arrived": sum(a.arrived for a in checked),
            "faults": len(faults), "run": plant_run, "found": found,
            "superseded": len(found) - len(checked), "worst": max(errors, default=0.0),
            "mean": sum(errors) / len(errors) if errors else 0.0, "stray": stray, "until": until / scale,
            "seconds": seconds}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scripts", type=int, default=5, help="how many random scripts (seeds 1..N)")
    parser.add_argument("--commands", type=int, default=12, help="commands per random script")
    parser.add_argument("--block", default="HN.alpha@150", metavar="JOINT@T",
                        help="the joint jammed in the fault run, and from when (TU)")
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
          "| worst error (MuJoCo) | mean error (MuJoCo) | worst stray, any joint, any time (MuJoCo) | faults (MuJoCo) "
          "| physics wall time |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    all_met = True
    for name, path in scripts:
        ideal, physics = measure(model, robot, path, "ideal"), measure(model, robot, path, "mujoco")
        all_met &= physics["arrived"] == physics["checked"]
        print(f"| {name} | {physics['until']:g} | {physics['commands']} | {physics['checked']} | "
              f"{physics['superseded']} | {ideal['arrived']}/{ideal['checked']} | "
              f"{physics['arrived']}/{physics['checked']} | {ideal['worst']:.3f}° | {physics['worst']:.3f}° | "
              f"{physics['mean']:.3f}° | {physics['stray']:.2f}° | {physics['faults']} | {physics['seconds']:.1f} s |")
        all_met &= physics["faults"] == 0
    print(f"\ntarget met: {'yes' if all_met else 'NO'}")
    fault_met = fault_run(model, robot, scripts[0][1], args.block)
    return 0 if all_met and fault_met else 1


def fault_run(model, robot, script: Path, block: str) -> bool:
    """Figure 5 with one joint jammed: the net must fault that axis by its deadline, the others must arrive."""
    joint, _, when = block.partition("@")
    scale = model.tick_scale()
    module = next(j.module for j in robot.joints if j.name == joint)
    physics = measure(model, robot, script, "mujoco", [(joint, round(float(when) * scale))])
    events = physics["run"].run.events
    faults = [e for e in events if e.kind == "start" and e.transition == f"t{module}Timeout"]
    refused = [e for e in events if e.kind == "start" and e.transition == f"t{module}Refuse"]
    deadlines = [a.deadline for a in physics["found"] if a.joint == joint and not a.arrived]
    others = [a for a in physics["found"] if a.joint != joint and not a.superseded]
    print(f"\n{joint} jammed at {when} TU (figure 5, MuJoCo):")
    for e in faults:
        print(f"- the net faulted {module} at {e.time / scale:.3f} TU (its command's deadline: "
              f"{', '.join(f'{d / scale:.3f}' for d in deadlines) or 'none checked'} TU)")
    print(f"- commands refused for {module} afterwards: {len(refused)}")
    print(f"- the other joints: {sum(a.arrived for a in others)}/{len(others)} checked commands arrived")
    met = len(faults) == 1 and all(a.arrived for a in others) and all(f.time <= max(deadlines, default=0)
                                                                          for f in faults)
    print(f"fault target met (reported by the net within its timeout, the others finish): {'yes' if met else 'NO'}")
    return met


if __name__ == "__main__":
    sys.exit(main())
