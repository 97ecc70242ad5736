"""Inputs and outputs (docs/language.md, "Inputs and outputs") in every execution.

The reference simulator, the generated Python controller and the compiled C header
must print the same trace for a model with inputs and outputs: without a plant (the
ideal plant: an input that follows an output reads it) and with recorded sensor
values written at given times.  A model that declares neither runs as before.
"""

from __future__ import annotations

import pytest

from pnc.frontend.load import load_text
from pnc.pipeline import render_files
from randomnets import compile_c, have_gcc, load_python_controller, reference_trace, run_program
from tools import require

# Two joints: each commands a set-point in steps and waits until its encoder arrives within a
# tolerance; a limit switch (an input nothing follows) stops joint B; an int input is read by logic.
JOINTS = """
precision 2;
module Joint(J, TARGET) {
    places 'p{J}Idle', 'p{J}Moving', 'p{J}Done', 'p{J}Fault';
    transitions 't{J}Move', 't{J}Arrived', 't{J}Timeout';
    arcs {
        'p{J}Idle' -> 't{J}Move' -> 'p{J}Moving' -> 't{J}Arrived' -> 'p{J}Done';
        'p{J}Moving' -> 't{J}Timeout' -> 'p{J}Fault';
    }
    output {J}.set: fixed = 0 in -90 .. 90 unit "°";
    input {J}.measured: fixed = 0 in -100 .. 100 unit "°" follows {J}.set;
    var {J}.deadline: fixed = 0;
    var {J}.seen: int = 0;
    logic 't{J}Move' { on start { {J}.set = TARGET; {J}.deadline = now + 5; } firing_time = 1; }
    logic 't{J}Arrived' {
        guard abs({J}.measured - {J}.set) <= 0.5 and not limit;
        on start { lamp = true; }
        on complete { {J}.seen = load; }
    }
    logic 't{J}Timeout' { guard now >= {J}.deadline; }
}
module A = Joint(A, 30);
module B = Joint(B, -45.5);
input limit: bool = false;
input load: int = 0 in 0 .. 1000;
output lamp: bool = false;
dynamics { m0 = { pAIdle: 1, pBIdle: 1 }; stop_at = 20; }
"""


def _model():
    return load_text(JOINTS, "joints.pn").model


def _python_trace(module, until: int, writes) -> str:
    lines: list[str] = []
    c = module.CONTROLLER()
    c.trace = lines.append
    for tick, name, value in writes:
        c.advance_to_ticks(tick)
        k = c.program.input(name)
        assert c.set_input_raw(k, int(value))
    c.run_until_ticks(until)
    c.finish_ticks(until)
    return "".join(line + "\n" for line in lines)


def _c_driver(base: str, until: int, writes, inputs) -> str:
    index = {v.name: k for k, v in enumerate(inputs)}
    lines = ["#include <stdio.h>", f"#define {base.upper()}_IMPLEMENTATION", f'#include "{base}.h"',
             "static void print_trace(void *ctx, const char *text, uint32_t length) "
             "{ (void)ctx; fwrite(text, 1, length, stdout); }",
             "int main(void) {", f"    static {base}_state s;", f"    {base}_init(&s);",
             f"    {base}_set_trace(&s, print_trace, NULL);"]
    for tick, name, value in writes:
        lines += [f"    (void){base}_advance_to(&s, INT64_C({tick}));",
                  f"    if ({base}_set_input(&s, {index[name]}, INT64_C({int(value)})) != 0) return 3;"]
    lines += [f"    (void){base}_run_until(&s, INT64_C({until}));", f"    {base}_finish(&s, INT64_C({until}));",
              "    return 0;", "}"]
    return "\n".join(lines) + "\n"


#: sensor recordings: (tick, input, raw value); precision 2, so 100 ticks = 1 TU
RECORDINGS = {
    "ideal plant": [],
    "A lags, then arrives": [(0, "A.measured", 0), (150, "A.measured", 1000), (300, "A.measured", 2980)],
    "B is blocked (its timeout)": [(0, "B.measured", 0), (50, "load", 7)],
    "the limit switch trips and clears": [(50, "limit", 1), (420, "limit", 0), (430, "load", 1000)],
}


@pytest.mark.parametrize("name", list(RECORDINGS))
def test_reference_python_and_c_agree_with_and_without_a_plant(tmp_path, name):
    require("gcc", have_gcc())
    model = _model()
    _agree_in_all_three(tmp_path, model, RECORDINGS[name])


def test_the_ideal_plant_arrives_and_a_blocked_joint_times_out():
    model = _model()
    ideal = reference_trace(model)
    assert "1.00 complete tAArrived A.seen=0" not in ideal  # `seen` stays 0: no change, no listing
    assert "1.00 start tAArrived" in ideal and "1.00 start tBArrived" in ideal
    assert "measured" not in ideal  # inputs are not printed: the trace is what the net did
    blocked = reference_trace(model, inputs=RECORDINGS["B is blocked (its timeout)"])
    assert "1.00 start tAArrived" in blocked and "5.00 start tBTimeout" in blocked
    tripped = reference_trace(model, inputs=RECORDINGS["the limit switch trips and clears"])
    assert "4.20 start tAArrived" in tripped and "4.30 complete" not in tripped


def test_outputs_and_inputs_by_name_in_python(tmp_path):
    model = _model()
    for file, content in render_files(model, "joints").items():
        (tmp_path / file).write_text(content, encoding="utf-8")
    c = load_python_controller(tmp_path / "joints.py").CONTROLLER()
    c.run_until(2)
    assert c.outputs() == {"A.set": 30, "B.set": pytest.approx(-45.5), "lamp": True}
    assert c.variables()["B.measured"] == c.outputs()["B.set"]  # the ideal plant
    assert c.set_input("A.measured", "12.25") is True
    assert c.set_input("A.measured", 150) is False  # outside -100 .. 100: refused
    assert c.variables()["A.measured"] == pytest.approx(12.25)
    with pytest.raises(ValueError, match="did you mean 'A.measured'"):
        c.set_input("A.measurd", 1)


def _random_recording(seed: int) -> list[tuple[int, str, int]]:
    """Sensor values at random times: encoders anywhere in their range, the switch, the load."""
    import random

    r = random.Random(seed)
    writes = []
    for _ in range(r.randint(1, 12)):
        name = r.choice(["A.measured", "B.measured", "limit", "load"])
        value = {"limit": r.randint(0, 1), "load": r.randint(0, 1000)}.get(name, r.choice(
            [r.randint(-10000, 10000), 3000, -4550, 2990]))
        writes.append((r.randint(0, 2000), name, value))
    return sorted(writes, key=lambda w: w[0])


@pytest.mark.parametrize("seed", range(12))
def test_random_recordings_agree_in_all_three(tmp_path, seed):
    require("gcc", have_gcc())
    model = _model()
    _agree_in_all_three(tmp_path, model, _random_recording(seed))


def _agree_in_all_three(tmp_path, model, writes) -> None:
    """The reference simulator's trace with these sensor values, and the generated Python's and C's."""
    until = model.dynamics.stop_at
    expected = reference_trace(model, inputs=writes)
    for file, content in render_files(model, "joints").items():
        (tmp_path / file).write_text(content, encoding="utf-8")
    assert _python_trace(load_python_controller(tmp_path / "joints.py"), until, writes) == expected
    (tmp_path / "driver.c").write_text(_c_driver("joints", until, writes, model.inputs()), encoding="utf-8")
    compile_c([tmp_path / "driver.c"], tmp_path / "driver", ["-I", str(tmp_path)])
    assert run_program([str(tmp_path / "driver")]) == expected


def test_pnc_simulate_plays_a_recording(tmp_path, capsys):
    from pnc.cli import main

    (tmp_path / "joints.pn").write_text(JOINTS, encoding="utf-8")
    (tmp_path / "rec.csv").write_text("time,input,value\n0,B.measured,0\n0.5,load,7\n", encoding="utf-8")
    assert main(["simulate", str(tmp_path / "joints.pn"), "--inputs", str(tmp_path / "rec.csv")]) == 0
    assert capsys.readouterr().out == reference_trace(_model(), inputs=RECORDINGS["B is blocked (its timeout)"])
    (tmp_path / "rec.csv").write_text("time,input,value\n0,B.measurd,0\n", encoding="utf-8")
    assert main(["simulate", str(tmp_path / "joints.pn"), "--inputs", str(tmp_path / "rec.csv")]) == 2
    assert "did you mean 'B.measured'?" in capsys.readouterr().err


def test_a_model_without_inputs_or_outputs_has_no_io_code():
    model = load_text("module m { places p; transitions t; arcs { p -> t; } } dynamics { m0 = { p: 1 }; }",
                      "m.pn").model
    files = render_files(model, "m")
    assert "set_input" not in files["m.h"] and "    io_inputs=(" not in files["m.py"]


# --------------------------------------------------------------------------
# A plant closes the loop: pnc.simulation.plant.run_with_plant writes what it measures into the
# inputs that follow the joints' outputs


class LaggingPlant:
    """Each joint reaches its set-point `lag` ticks late; a blocked joint never leaves 0."""

    measures = True

    def __init__(self, joints, lag: int, blocked=()):
        self.joints, self.period_ticks, self.lag, self.blocked = tuple(joints), 10, lag, set(blocked)
        self.history: list[tuple[int, tuple[float, ...]]] = []

    def measure(self, tick, commanded):
        seen = [c for t, c in self.history if t <= tick - self.lag]
        late = seen[-1] if seen else (0.0,) * len(self.joints)
        return tuple(0.0 if j in self.blocked else v for j, v in zip(self.joints, late))

    def step(self, tick, commanded):
        self.history.append((tick, tuple(commanded)))


def _plant_trace(plant) -> str:
    from pnc.pipeline import python_controller
    from pnc.simulation.plant import run_with_plant
    from pnc.simulation.run import format_trace

    model = _model()
    program, controller = python_controller(model)
    return format_trace(model, run_with_plant(program, controller, plant, model.dynamics.stop_at).run)


def test_a_lagging_plant_delays_the_arrival_and_a_blocked_joint_faults_by_the_net():
    trace = _plant_trace(LaggingPlant(["A.set", "B.set"], lag=250, blocked=["B.set"]))
    assert "2.50 start tAArrived lamp=true" in trace  # the encoder says 30 only 2.5 TU after the command
    assert "1.00 start tAArrived" not in trace
    assert "5.00 start tBTimeout" in trace and "tBArrived" not in trace  # the net's own timeout, at its deadline


def test_an_ideal_plant_leaves_the_run_as_it_was():
    from pnc.simulation.plant import IdealPlant

    assert _plant_trace(IdealPlant(["A.set", "B.set"], period_ticks=10)) == reference_trace(_model())
