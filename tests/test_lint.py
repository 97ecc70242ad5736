"""pnc.frontend.lint: the zero-time warnings (every way a model can fire
without end at one instant), and no noise on models that cannot."""

from __future__ import annotations

from pathlib import Path

import pytest

from pnc.frontend.load import load, load_text

REPO = Path(__file__).resolve().parents[1]


def zero_time(source: str) -> list[str]:
    warnings = load_text(source, "m.pn").warnings
    return [w.message for w in warnings if "without end" in w.message]


def test_an_input_less_transition_with_firing_time_0_is_named():
    found = zero_time("module m { places p; transitions tSource; arcs { tSource -> p; } }")
    assert found == ["transition 'tSource' has no input place and firing time 0: it can fire without end at one "
                     "instant (a run then stops with 'zeno')"]


def test_a_zero_time_self_loop_is_named_as_one_not_as_input_less():
    found = zero_time("module m { places p, q; transitions t; arcs { p -> t -> p; t -> q; } } "
                      "dynamics { m0 = { p: 1 }; }")
    assert found == ["transition 't' has firing time 0 and gives back every token it takes (from 'p'): it can fire "
                     "without end at one instant (a run then stops with 'zeno')"]


def test_a_firing_time_or_an_inhibitor_it_fills_stops_the_source():
    assert zero_time("module m { places p; transitions t; arcs { t -> p; } } dynamics { ft = { t: 1 }; }") == []
    assert zero_time("module m { places p; transitions t; arcs { t -> p; } inhibitors { p -o t * 3; } }") == []


def test_a_constant_firing_time_expression_counts_and_a_computed_one_is_not_guessed():
    base = "module m { places p; transitions t; arcs { t -> p; } var n: int = 1; }\n"
    assert len(zero_time(base + "logic t { firing_time = 0; }")) == 1
    assert zero_time(base + "logic t { firing_time = 2; }") == []
    assert zero_time(base + "logic t { firing_time = fixed(n); }") == []


def test_a_zero_time_cycle_names_its_transitions_once():
    found = zero_time("module m { places a, b; transitions tGo, tBack; arcs { a -> tGo -> b -> tBack -> a; } }")
    assert found == ["zero-time cycle: 'tGo', 'tBack' have firing time 0 and give back every token they take, "
                     "so they can fire without end at one instant (a run then stops with 'zeno')"]
    assert len(zero_time("module m { places a; transitions t; arcs { a -> t -> a; } }")) == 1


def test_a_cycle_that_uses_up_a_token_or_doubles_its_input_is_not_reported():
    uses_up = "module m { places a, b, jobs; transitions t1, t2; arcs { a -> t1 -> b -> t2 -> a; jobs -> t1; } }"
    assert zero_time(uses_up) == []
    shrinking = "module m { places a, b; transitions t1, t2; arcs { a -> t1 * 2 -> b -> t2 -> a; } }"
    assert zero_time(shrinking) == []


def test_a_timed_step_breaks_the_cycle():
    timed = ("module m { places a, b; transitions tGo, tBack; arcs { a -> tGo -> b -> tBack -> a; } }\n"
             "dynamics { ft = { tBack: 0.5 }; }")
    assert zero_time(timed) == []


def test_downstream_transitions_are_not_blamed():
    found = zero_time("module m { places p, q; transitions tSource, tSink; arcs { tSource -> p -> tSink -> q; } }")
    assert len(found) == 1 and "'tSource'" in found[0]


@pytest.mark.parametrize("path", ["models/humanoid", "models/examples/traffic_light.pn", "models/examples/cell",
                                  "models/examples/conveyor.pn", "models/examples/mutex.pn",
                                  "models/examples/philosophers.pn", "models/examples/producer_unbounded.pn"])
def test_the_shipped_models_fire_finitely_often_per_instant(path):
    warnings = load(REPO / path).warnings
    assert [w.message for w in warnings if "without end" in w.message] == []


PORTS = """
module m {
    places pIn, pOut, pBoth, pLeft;
    transitions t;
    arcs { pIn -> t -> pOut; pBoth -> t -> pBoth; pLeft -> t; }
    ports in pIn, pLeft, %s pOut, pBoth;
}
"""


def test_a_port_without_direction_that_is_used_one_way_is_named():
    """`ports in pIn, pLeft;` gives `in` to pIn only (issue 21: a newcomer's
    module was analysed with pLeft fed and drained)."""
    warned = [w for w in load_text(PORTS % "", "m.pn").warnings if "has no direction" in w.message]
    assert [w.message.split("'")[1] for w in warned] == ["pLeft", "pOut"]
    assert "write in pLeft" in warned[0].hint and "write out pOut" in warned[1].hint
    stated = [w for w in load_text(PORTS.replace("pLeft,", "inout pLeft,") % "out", "m.pn").warnings
              if "has no direction" in w.message]
    assert stated == []  # written inout, or a port used both ways (pBoth): nothing to say


def test_the_shipped_models_have_no_one_way_inout_port():
    for path in [*sorted((REPO / "models" / "examples").iterdir()), REPO / "models" / "humanoid"]:
        if path.suffix == ".pn" or path.is_dir():
            assert not [w for w in load(path).warnings if "has no direction" in w.message], path
