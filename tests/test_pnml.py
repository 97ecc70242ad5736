"""PNML in and out: names, weights, markings, inhibitors, pages, spans, errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pnc.cli import main
from pnc.errors import PncError
from pnc.model.net import net_of
from pnc.backends.pnml import write_pnml
from pnc.frontend.pnml import read_pnml

from conftest import MCC

NS = 'xmlns="http://www.pnml.org/version-2009/grammar/pnml"'
NET = f"""<?xml version="1.0"?>
<pnml {NS}>
  <net id="demo" type="http://www.pnml.org/version-2009/grammar/ptnet">
    <name><text>Demo</text></name>
    <page id="p1">
      <place id="P0"><name><text>start</text></name><initialMarking><text>3</text></initialMarking></place>
      <place id="P1"/>
      <transition id="T0"><name><text>go</text></name></transition>
      <arc id="a" source="P0" target="T0"><inscription><text>2</text></inscription></arc>
      <arc id="b" source="T0" target="P1"/>
      <page id="inner">
        <place id="P2"/>
        <arc id="c" source="P2" target="T0"><type value="inhibitor"/></arc>
      </page>
    </page>
  </net>
</pnml>
"""


def write(tmp_path: Path, text: str, name: str = "net.pnml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_reads_names_weights_markings_inhibitors_and_nested_pages(tmp_path):
    path = write(tmp_path, NET)
    model = read_pnml(path)
    assert model.name == "Demo"
    assert [p.name for p in model.places] == ["start", "P1", "P2"]  # name, else id
    assert [t.name for t in model.transitions] == ["go"]
    net = net_of(model)
    assert net.m0.tolist() == [3, 0, 0]
    assert net.pre.tolist() == [[2, 0, 0]] and net.post.tolist() == [[0, 1, 0]]
    assert net.inhibit.tolist() == [[0, 0, 1]]
    assert model.dynamics.default_firing_time == 10 ** model.precision and not model.dynamics.priorities
    assert model.places[0].span.file == str(path) and model.places[0].span.line == 6


def test_a_file_rewritten_at_once_with_as_many_bytes_is_read_anew(tmp_path):
    """The parse is kept per content, so a rewrite within the clock's resolution is seen."""
    from pnc.frontend.pnml import pnml_names

    path = write(tmp_path, NET)
    assert dict(read_pnml(path).dynamics.m0) == {"start": 3}
    write(tmp_path, NET.replace("<text>3</text>", "<text>5</text>"))
    assert dict(read_pnml(path).dynamics.m0) == {"start": 5}
    assert pnml_names(path)["P0"] == "start"


def test_round_trip_through_write_pnml(tmp_path):
    model = read_pnml(write(tmp_path, NET))
    again = read_pnml(write(tmp_path, write_pnml(model), "again.pnml"))
    first, second = net_of(model), net_of(again)
    assert first.places == second.places and first.transitions == second.transitions
    for field in ("pre", "post", "inhibit", "m0"):
        assert np.array_equal(getattr(first, field), getattr(second, field))


def test_round_trip_of_an_mcc_net(tmp_path):
    model = read_pnml(MCC / "BridgeAndVehicles-PT-V04P05N02.pnml")  # weighted arcs
    again = read_pnml(write(tmp_path, write_pnml(model)))
    assert np.array_equal(net_of(model).pre, net_of(again).pre)
    assert np.array_equal(net_of(model).post, net_of(again).post)


@pytest.mark.parametrize("text, message", [
    (f"<pnml {NS}><net id='n'><page id='p'><place id='a'></page></net></pnml>", "not well-formed PNML"),
    (f"<pnml {NS}><net id='n'><page id='p'><place id='a'/><arc id='x' source='a' target='zz'/></page></net></pnml>",
     "arc 'x' refers to 'zz', which is no place or transition"),
    (f"<pnml {NS}><net id='n'><page id='p'><place id='a'><initialMarking><text>lots</text></initialMarking>"
     "</place></page></net></pnml>", "expected a non-negative integer in <initialMarking>"),
    (f"<pnml {NS}><net id='n'><page id='p'><place id='a'/><place id='b'/><arc id='y' source='a' target='b'/>"
     "</page></net></pnml>", "arc 'y' must join a place and a transition"),
])
def test_bad_pnml_is_a_pnc_error_with_a_location(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(PncError) as caught:
        read_pnml(path)
    assert message in str(caught.value)
    assert caught.value.diagnostics[0].span.file == str(path)


def test_bad_pnml_through_the_cli_exits_2_without_traceback(tmp_path, capsys):
    path = write(tmp_path, f"<pnml {NS}><net id='n'><page id='p'><place id='a'></page></net></pnml>")
    assert main(["analyse", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:1:" in err and "error: not well-formed PNML" in err and "Traceback" not in err
