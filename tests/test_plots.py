"""Plots and CSVs of a run for any model (pnc.reports.plots,
pnc.simulation.trajectory): tokens over time as GPenSIM's plotp draws them,
any variable in its own units, firings as bars; labels from the model."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from pnc.cli import main
from pnc.frontend.load import load, load_text
from pnc.pipeline import simulate
from pnc.simulation.robot import load_robot
from pnc.simulation.trajectory import token_trajectories

pytest.importorskip("matplotlib", reason="matplotlib is in the test extra; install pnc[test]")

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = sorted(p for p in (REPO / "models" / "examples").iterdir() if p.suffix == ".pn" or p.is_dir())

COUNTER = """
enum Mode { idle, busy }
module m {
    places pIn, pOut;
    transitions tWork;
    arcs { pIn -> tWork -> pOut; }
    var b: int = 0 in 0 .. 10;
    var n: int = 0;
    var on: bool = false;
    var mode: Mode = idle;
    var depth: fixed = 0 in 0 .. 8 unit "mm";
}
logic tWork { on complete { b = 4; n = n + 3; on = true; mode = busy; depth = depth + 2.5; } }
dynamics { m0 = { pIn: 2 }; ft = { tWork: 1 }; stop_at = 5; }
"""


def figure_of(source: str, **choice):
    from pnc.reports.plots import choose, run_figure

    model = load_text(source, "m.pn").model
    run = simulate(model)
    return model, run, run_figure(model, run, choose(model, run, **choice))


def lines_of(axis) -> list[tuple[list[float], list[float]]]:
    return [([float(x) for x in line.get_xdata()], [float(y) for y in line.get_ydata()])
            for line in axis.get_lines() if len(line.get_xdata())]


def test_an_int_is_drawn_as_its_value_with_its_range():
    _, _, figure = figure_of(COUNTER, variables=["b"])
    (axis,) = figure.axes
    xs, ys = lines_of(axis)[0]
    assert ys[-1] == 4  # not 0.004: ints are not fixed-point
    assert [t.get_text() for t in axis.get_legend().get_texts()] == ["b", "range 0 .. 10"]
    assert axis.get_ylabel() == "b"


def test_units_come_from_the_model_and_bools_and_enums_are_named():
    _, _, figure = figure_of(COUNTER, variables=["depth", "on", "mode"])
    depth, on, mode = figure.axes
    assert depth.get_ylabel() == "depth (mm)" and lines_of(depth)[0][1][-1] == 5.0
    assert "range 0 .. 8 mm" in [t.get_text() for t in depth.get_legend().get_texts()]
    assert [t.get_text() for t in on.get_yticklabels()] == ["false", "true"]
    assert [t.get_text() for t in mode.get_yticklabels()] == ["idle", "busy"]
    assert "°" not in figure.texts[0].get_text() and "joint" not in figure.texts[0].get_text()


def test_tokens_over_time_and_firings_as_bars():
    model, run, figure = figure_of(COUNTER, places=["pIn", "pOut"], transitions=["tWork"])
    firings, tokens = figure.axes
    assert [t.get_text() for t in firings.get_yticklabels()] == ["tWork"]
    assert firings.collections[0].get_paths()  # the bars of the two firings
    (p_in, p_out) = lines_of(tokens)
    # each start takes a token (2 -> 1 at 0, 0 at 1), each completion gives one; the run is dead at 2
    assert p_in == ([0.0, 1.0, 2.0], [1.0, 0.0, 0.0])
    assert p_out == ([0.0, 1.0, 2.0, 2.0], [0.0, 1.0, 2.0, 2.0])
    assert figure.texts[0].get_text() == "m: firings and tokens over time"


@pytest.mark.parametrize("path", [REPO / "models/humanoid", *EXAMPLES], ids=lambda p: p.name)
def test_token_counts_end_in_the_final_marking(path):
    model = load(path).model
    run = simulate(model)
    final = dict(run.marking)
    counts = token_trajectories(model, run)
    assert {place: series[-1][1] for place, series in counts.items() if series[-1][1]} == final


def test_the_variables_csv_has_every_variable(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text(COUNTER)
    assert main(["simulate", str(model), "--variables", str(tmp_path / "v.csv"),
                 "--angles", str(tmp_path / "a.csv")]) == 0
    rows = list(csv.reader((tmp_path / "v.csv").open()))
    assert rows[0] == ["time", "b", "n", "on", "mode", "depth"]
    assert rows[1] == ["0.000", "0", "0", "false", "idle", "0.000"]
    assert rows[-1] == ["2.000", "4", "6", "true", "busy", "5.000"]
    assert next(csv.reader((tmp_path / "a.csv").open())) == ["time", "b", "depth"]  # ranged only


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_every_example_model_plots(example, tmp_path, capsys):
    assert main(["simulate", str(example), "--until", "30", "--plot", str(tmp_path / "run.png")]) == 0
    assert (tmp_path / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_same_run_gives_the_same_picture(tmp_path, capsys):
    for name in ("a.png", "b.png", "a.svg", "b.svg"):
        main(["simulate", str(REPO / "models/examples/traffic_light.pn"), "--plot", str(tmp_path / name),
              "--transitions", "tMainGo,tMainCaution"])
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()


def test_unknown_names_are_clear_errors(tmp_path, capsys):
    traffic = str(REPO / "models/examples/traffic_light.pn")
    assert main(["simulate", traffic, "--plot", str(tmp_path / "x.png"), "--places", "pMainGren"]) == 2
    err = capsys.readouterr().err
    assert "--places: 'pMainGren' is not a place of traffic" in err and "did you mean 'pMainGreen'?" in err
    assert main(["simulate", traffic, "--places", "pMainGreen"]) == 2
    assert "add --plot FILE.png" in capsys.readouterr().err
    assert main(["simulate", traffic, "--plot", str(tmp_path / "x.jpg")]) == 2
    assert "must end in .png, .svg or .pdf" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_the_pose_animation_is_a_gif_of_the_whole_run(tmp_path):
    from PIL import Image

    from pnc.reports.plots import animate_pose, animation_ticks

    source = """
    module arm { places p, q; transitions tUp; arcs { p -> tUp -> q; }
                 var HN.alpha: fixed = 0 in -70 .. 70 unit "°"; var TR.beta: fixed = 0 in -40 .. 40 unit "°"; }
    logic tUp { on complete { HN.alpha = 30; TR.beta = -20; } }
    dynamics { m0 = { p: 1 }; ft = { tUp: 4 }; stop_at = 10; }
    """
    model = load_text(source, "arm.pn").model
    run = simulate(model)
    ticks = animation_ticks(model, run, frames=5)
    assert ticks[0] == 0 and 4000 in ticks and ticks == sorted(set(ticks))  # the movement's end is a frame
    robot = load_robot(REPO / "models/humanoid/robot/joints.toml")  # its stick figure
    for name in ("a.gif", "b.gif"):
        animate_pose(model, run, tmp_path / name, frames=5, robot=robot)
    assert (tmp_path / "a.gif").read_bytes() == (tmp_path / "b.gif").read_bytes()
    with Image.open(tmp_path / "a.gif") as film:
        assert film.n_frames == len(ticks)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif", "b.gif"]  # no scratch file left


def test_an_animation_needs_a_humanoid_and_a_gif(tmp_path):
    from pnc.errors import PncError
    from pnc.reports.plots import animate_pose

    model = load_text(COUNTER, "m.pn").model
    robot = load_robot(REPO / "models/humanoid/robot/joints.toml")
    with pytest.raises(PncError, match="has none of its joint angles"):
        animate_pose(model, simulate(model), tmp_path / "x.gif", robot=robot)
    with pytest.raises(PncError, match=r"draws the robot described beside the model \(robot/joints.toml"):
        animate_pose(model, simulate(model), tmp_path / "x.gif")


def test_a_wrong_name_fails_before_the_run_and_writes_nothing(tmp_path, capsys):
    traffic = str(REPO / "models/examples/traffic_light.pn")
    trace = tmp_path / "trace.txt"
    assert main(["simulate", traffic, "--trace", str(trace), "--plot", str(tmp_path / "x.png"),
                 "--transitions", "tMainGoo"]) == 2
    assert "did you mean 'tMainGo'?" in capsys.readouterr().err
    assert main(["simulate", traffic, "--trace", str(trace), "--pose-animation", str(tmp_path / "x.mp4")]) == 2
    assert "must end in .gif" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_a_legend_never_covers_the_curves():
    _, _, figure = figure_of(COUNTER, places=["pIn", "pOut"], variables=["depth", "b"])
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    for axis in figure.axes:
        legend = axis.get_legend()
        assert legend is not None
        inside, beside = axis.get_window_extent(renderer), legend.get_window_extent(renderer)
        assert beside.x0 >= inside.x1  # right of the panel, whatever the data
        assert beside.x1 <= figure.get_window_extent(renderer).x1 + 1  # and not cut off
