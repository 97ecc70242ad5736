"""`pnc draw`: nets and reachability graphs with Graphviz, on the humanoid,
the example models and MCC nets; the notation, the big-model fallback,
templates drawn once, deterministic bytes, clear errors."""

from __future__ import annotations

import re
import shutil
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from conftest import MCC
from pnc.cli import main
from pnc.frontend.load import load, load_text
from pnc.reports import drawing
from tools import require

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = sorted(p for p in (REPO / "models" / "examples").iterdir() if p.suffix == ".pn" or p.is_dir())



@pytest.fixture(autouse=True)
def graphviz_dot():
    """Skip locally, fail under CI=true (.ci/run installs Debian's graphviz)."""
    require("Graphviz's dot", shutil.which("dot"), "Debian: apt install graphviz")


def draw(capsys, *args: str) -> tuple[int, str, str]:
    status = main(["draw", *args])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def svg_texts(path: Path) -> list[str]:
    root = ElementTree.parse(path).getroot()  # also proves the SVG is well-formed
    return [t.text for t in root.iter("{http://www.w3.org/2000/svg}text") if t.text]


INHIBITED = """
module cell {
    places pRaw, pBuffer, pDone;
    transitions tLoad, tPack;
    arcs { pRaw -> tLoad -> pBuffer; pBuffer -> tPack * 2 -> pDone; }
    inhibitors { pBuffer -o tLoad * 3; }
    ports in pRaw, out pDone;
}
dynamics { m0 = { pRaw: 7 }; ft = { tPack: 1.5 }; }
"""


def test_the_notation_places_tokens_bars_weights_inhibitors_ports():
    model = load_text(INHIBITED, "cell.pn").model
    (picture,), note = drawing.pictures(model, marking=drawing.initial_marking(model))
    dot = picture.graph.source
    assert note is None
    assert dot.count("shape=circle") == 3 and dot.count("shape=rect") == 2
    assert 'label=7' in dot  # seven tokens are written as a number
    assert re.search(r"label=tLoad\b[^}]*fillcolor=black", dot)  # immediate: a black bar
    assert re.search(r"label=\"tPack\n1.5 TU\"[^}]*fillcolor=white", dot)  # timed: white, with its time
    assert re.search(r"label=2\]", dot)  # the weight of pBuffer -> tPack
    assert "arrowhead=odot" in dot  # the inhibitor arc
    assert dot.count("peripheries=2") == 2 and "pRaw (in port)" in dot and "pDone (out port)" in dot


def test_tokens_are_dots_up_to_four():
    assert [drawing.tokens_label(n) for n in range(6)] == ["", "●", "●●", "●●\n●", "●●\n●●", "5"]


def test_without_marking_no_token_is_drawn(tmp_path, capsys):
    status, out, _ = draw(capsys, str(REPO / "models/examples/mutex.pn"), "-o", str(tmp_path / "m.dot"))
    assert status == 0 and "●" not in (tmp_path / "m.dot").read_text()
    draw(capsys, str(REPO / "models/examples/mutex.pn"), "-o", str(tmp_path / "m.dot"), "--marking")
    assert "●" in (tmp_path / "m.dot").read_text()


def test_a_given_marking_is_drawn_and_a_wrong_place_named(tmp_path, capsys):
    model = REPO / "models/examples/mutex.pn"
    status, _, _ = draw(capsys, str(model), "-o", str(tmp_path / "m.dot"), "--marking", "pCrit1,pSem=0")
    assert status == 0
    status, _, err = draw(capsys, str(model), "-o", str(tmp_path / "m.dot"), "--marking", "pCrit9")
    assert status == 2 and "'pCrit9' is not a place" in err and "did you mean 'pCrit" in err


def test_modules_are_clusters_and_shared_places_sit_between_them():
    model = load(REPO / "models/examples/traffic_light.pn").model
    (picture,), _ = drawing.pictures(model)
    body = picture.graph.source
    # Main, Side and junction (pedestrians has no transition)
    assert len(re.findall(r"subgraph cluster_\d+ ", body)) == 3
    assert "module Main = Road(Main, Side)" in body  # an instance names its template and arguments
    clusters = re.findall(r"subgraph cluster_\d+ \{(.*?)\n\t\}", body, re.S)
    assert not any("pClear" in c for c in clusters)  # shared by both roads and the junction


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_every_example_model_draws_as_svg(example, tmp_path, capsys):
    status, out, err = draw(capsys, str(example), "-o", str(tmp_path / "net.svg"), "--marking")
    assert status == 0, err
    texts = svg_texts(tmp_path / "net.svg")
    model = load(example).model
    assert {p.name for p in model.places} <= {t.split(" (")[0].split(":")[0] for t in texts}


def test_the_humanoid_is_drawn_as_its_composition_and_each_module_templates_once(tmp_path, capsys):
    status, out, err = draw(capsys, str(REPO / "models/humanoid"), "-o", str(tmp_path / "humanoid.svg"))
    assert status == 0
    assert "too many to read in one picture" in err and "each template once: Link3, AngleAxis, Link1" in err
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["humanoid.AngleAxis.svg", "humanoid.Commands.svg", "humanoid.Link1.svg",
                       "humanoid.Link3.svg", "humanoid.svg"]
    overview = " ".join(svg_texts(tmp_path / "humanoid.svg"))
    assert "33 modules and the places they share" in overview and "AngleAxis(HN, a, alpha, -70, 70)" in overview
    axis = " ".join(svg_texts(tmp_path / "humanoid.AngleAxis.svg"))
    assert "template AngleAxis(L, S, A, LO, HI), drawn for its instance HNa" in axis
    assert "22 instances: HNa, HNb" in axis and "RLg" in axis


def test_one_module_or_one_template_on_request(tmp_path, capsys):
    status, out, _ = draw(capsys, str(REPO / "models/humanoid"), "--module", "LAb", "-o", str(tmp_path / "x.dot"))
    assert status == 0 and out == f"wrote {tmp_path / 'x.dot'}\n"  # -o names the one picture asked for
    assert "module LAb = AngleAxis(LA, b, beta, -40, 170)" in (tmp_path / "x.dot").read_text()
    status, _, _ = draw(capsys, str(REPO / "models/humanoid"), "--module", "Link1", "-o", str(tmp_path / "y.dot"))
    assert status == 0 and "4 instances: LF, RF, LL, RL" in (tmp_path / "y.dot").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.dot", "y.dot"]
    status, _, err = draw(capsys, str(REPO / "models/humanoid"), "--module", "HNx", "-o", str(tmp_path / "x.dot"))
    assert status == 2 and "no module or template 'HNx'" in err and "did you mean" in err


def test_the_same_model_gives_the_same_bytes(tmp_path, capsys):
    for name in ("a", "b"):
        draw(capsys, str(REPO / "models/examples/cell"), "--marking", "-o", str(tmp_path / f"{name}.png"))
        draw(capsys, str(REPO / "models/examples/philosophers.pn"), "--reachability",
             "-o", str(tmp_path / f"{name}-r.svg"))
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert (tmp_path / "a-r.svg").read_bytes() == (tmp_path / "b-r.svg").read_bytes()


def test_the_reachability_graph_shows_the_deadlock_and_the_trace_analyse_reports(tmp_path, capsys):
    from pnc.analysis.analyse import analyse_model

    path = REPO / "models/examples/philosophers.pn"
    status, _, _ = draw(capsys, str(path), "--reachability", "-o", str(tmp_path / "r.dot"))
    assert status == 0
    dot = (tmp_path / "r.dot").read_text()
    assert "14 markings, 27 firings, 1 deadlock (red)" in dot
    red_edges = re.findall(r"(s\d+) -> (s\d+) \[label=(\w+) color=\"#c0392b\"", dot)
    (result,) = [r for r in analyse_model(load(path).model, progress=False).results if r.scope == "model"]
    (dead,) = result.deadlocks
    assert [label for _, _, label in red_edges] == list(dead.trace)
    assert re.search(r'label="deadlock\npLeft0\npLeft1\npLeft2" [^\]]*fillcolor="#f6c6c6"', dot)


def test_a_module_reachability_graph_is_closed_like_analyse(tmp_path, capsys):
    status, _, err = draw(capsys, str(REPO / "models/humanoid"), "--reachability", "--module", "HNa",
                          "-o", str(tmp_path / "r.dot"))
    assert status == 0, err
    dot = (tmp_path / "r.dot").read_text()
    from pnc.analysis.analyse import analyse_model

    (result,) = analyse_model(load(REPO / "models/humanoid").model, module="HNa", progress=False).results
    assert f"{result.states} markings, {result.edges} firings, no deadlock" in dot and "env>pHNbuffer" in dot


def test_a_state_graph_too_big_to_draw_is_refused_clearly(tmp_path, capsys):
    status, _, err = draw(capsys, str(REPO / "models/humanoid"), "--reachability", "-o", str(tmp_path / "r.svg"))
    assert status == 2 and "more than 200 markings: too many to draw legibly" in err
    assert "Traceback" not in err and not (tmp_path / "r.svg").exists()
    status, _, err = draw(capsys, str(REPO / "models/examples/producer_unbounded.pn"), "--reachability",
                          "-o", str(tmp_path / "r.svg"))
    assert status == 2 and "too many to draw" in err


MCC_NETS = sorted(MCC.glob("*.pnml")) + sorted((MCC / "large").glob("*.pnml"))

#: nets up to this size are laid out by Graphviz in the test; bigger ones (up to 2,480 nodes and 18,190 arcs)
#: take seconds each, so for them the test stops at the DOT text `pnc draw -o net.dot` writes
LAID_OUT = 300


@pytest.mark.parametrize("pnml", MCC_NETS, ids=[p.stem for p in MCC_NETS])
def test_every_mcc_net_draws(pnml, tmp_path):
    """The 54 MCC nets, as `pnc draw` does it: every place and transition is a node, the uniform firing time
    is said once, in the title, and a net too dense to read in one picture gets a force-directed layout."""
    model = load(pnml).model
    drawn, note = drawing.pictures(model, marking=drawing.initial_marking(model))
    (picture,) = drawn  # a PNML net is one module: one picture
    nodes = len(model.places) + len(model.transitions)
    dense = nodes > drawing.MAX_LEGIBLE_NODES or len(model.arcs) > drawing.MAX_LEGIBLE_ARCS
    assert (picture.engine == "sfdp") == dense and (note is not None) == dense
    wanted = {drawing._id("p", p.name) for p in model.places} | {drawing._id("t", t.name) for t in model.transitions}
    if nodes > LAID_OUT:
        text = drawing.rendered(picture, None).decode()
        assert all(f"\t{node} [" in text for node in wanted)
        return
    (tmp_path / "net.svg").write_bytes(drawing.rendered(picture, "svg"))
    root = ElementTree.parse(tmp_path / "net.svg").getroot()
    titles = {t.text for t in root.iter("{http://www.w3.org/2000/svg}title")}
    assert wanted <= titles
    texts = svg_texts(tmp_path / "net.svg")
    assert sum("every transition takes 1 TU" in t for t in texts) == 1
    assert not any(t.endswith(" TU") and "every" not in t for t in texts)


def test_an_mcc_net_through_the_command_line(tmp_path, capsys):
    (pnml,) = MCC.glob("CSRepetitions-PT-02.pnml")
    status, out, err = draw(capsys, str(pnml), "-o", str(tmp_path / "net.svg"))
    assert status == 0 and err == "" and "wrote" in out
    assert any("every transition takes 1 TU" in t for t in svg_texts(tmp_path / "net.svg"))


def test_a_wrong_file_name_is_refused_before_any_work(tmp_path, capsys):
    status, _, err = draw(capsys, str(REPO / "models/examples/mutex.pn"), "-o", str(tmp_path / "net.jpeg"))
    assert status == 2 and "must end in .svg, .png, .pdf or .dot" in err
    assert list(tmp_path.iterdir()) == []


HOSTILE_MODULES = """
module 'x/../../../ESCAPED' { places p1, p2; transitions t1; arcs { p1 -> t1 -> p2; } }
module 'x/../../ESCAPED' { places q1, q2; transitions t2; arcs { q1 -> t2 -> q2; } }
module 'line\\nbreak' { places r1; transitions t3; arcs { r1 -> t3; } }
module '.hidden' { places s1; transitions t4; arcs { s1 -> t4; } }
"""


def test_module_pictures_never_leave_the_output_folder(tmp_path, capsys, monkeypatch):
    """A module's name is mangled into its picture's file name: `/`, `..` and
    a leading dot cannot steer the file out of -o's folder, and two names
    that mangle alike get two files."""
    monkeypatch.setattr(drawing, "MAX_LEGIBLE_NODES", 2)  # force one picture per module
    deep = tmp_path / "a" / "b" / "c"
    deep.mkdir(parents=True)
    model_file = deep / "evil.pn"
    model_file.write_text(HOSTILE_MODULES)
    status, out, err = draw(capsys, str(model_file), "-o", str(deep / "out" / "net.dot"))
    assert status == 0, err
    written = sorted(p.name for p in (deep / "out").iterdir())
    assert written == ["net.dot", "net.dot_hidden.dot", "net.line_bs_nbreak.dot", "net.x_slash_dot_dot_slash_dot_dot_"
                       "slash_ESCAPED.dot", "net.x_slash_dot_dot_slash_dot_dot_slash_dot_dot_slash_ESCAPED.dot"]
    outside = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file())
    assert outside == ["a/b/c/evil.pn"] + [f"a/b/c/out/{name}" for name in written]


def test_a_long_or_strange_name_gives_a_short_safe_file_stem():
    from pnc.ir.names import file_stem

    assert file_stem("humanoid") == "humanoid" and file_stem("") == "model" and file_stem("../..") == "dot_dot_slash_dot_dot"
    long = file_stem("n" * 300)
    assert len(long) == 80 and long != file_stem("n" * 301) and long.startswith("n" * 60)
    assert file_stem("a\nb\x00") .isidentifier()


def test_the_default_output_is_the_mangled_model_name_in_the_current_folder(tmp_path, capsys, monkeypatch):
    model_file = tmp_path / "m.pn"
    model_file.write_text(INHIBITED + "model '../../up' { modules cell; }\n")
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    status, out, err = draw(capsys, str(model_file))
    assert status == 0, err
    assert [p.name for p in work.iterdir()] == ["dot_dot_slash_dot_dot_slash_up.svg"]


def _boxes(picture) -> tuple[tuple[float, ...], dict[str, tuple], dict[str, tuple[tuple, set[str]]]]:
    """dot's layout of a picture: the whole box, each name's caption box,
    each module frame's box with the node ids inside it."""
    import json

    laid = json.loads(drawing.rendered(picture, "json"))
    box = lambda text: tuple(float(v) for v in text.split(","))  # noqa: E731
    names = {n: o["name"] for n, o in enumerate(laid["objects"]) if "nodes" not in o}
    captions, frames = {}, {}
    for thing in laid["objects"]:
        if "bb" not in thing:
            continue
        inside = {names[n] for n in thing.get("nodes", [])}
        if re.fullmatch(r"cluster_[pt][0-9a-f]+", thing["name"]):
            captions[thing["name"][len("cluster_"):]] = box(thing["bb"])
        else:
            frames[thing["name"]] = (box(thing["bb"]), inside)
    return box(laid["bb"]), captions, frames


def _within(inner, outer) -> bool:
    return outer[0] <= inner[0] and outer[1] <= inner[1] and inner[2] <= outer[2] and inner[3] <= outer[3]


def _overlap(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


@pytest.mark.parametrize("path", [*EXAMPLES, REPO / "models" / "humanoid"], ids=lambda p: p.name)
def test_every_name_is_drawn_inside_its_modules_frame_and_the_picture(path):
    """A name sits under its node, inside its module's frame, in no other
    frame, and inside the picture (issue 21: `pRobotIdle` in the cell's
    machine frame, `pCommandsBuffer` cut off at the left edge). Graphviz puts
    an `xlabel` wherever it finds room after the layout; a caption is a
    frameless cluster, so dot lays it out inside its module."""
    model = load(path).model
    drawn, _ = drawing.pictures(model)
    for picture in drawn:
        assert "xlabel" not in picture.graph.source
        whole, captions, frames = _boxes(picture)
        assert captions
        for node, caption in captions.items():
            assert _within(caption, whole), f"{bytes.fromhex(node[1:]).decode()} is cut off"
            for name, (frame, inside) in frames.items():
                if node in inside:
                    assert _within(caption, frame), f"{bytes.fromhex(node[1:]).decode()} sticks out of {name}"
                else:
                    assert not _overlap(caption, frame), f"{bytes.fromhex(node[1:]).decode()} lies in {name}"
