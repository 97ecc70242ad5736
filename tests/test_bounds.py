"""Proven bounds must hold in the timed semantics too: the C counters and
queues are sized from them."""

from __future__ import annotations

from pnc.analysis.analyse import proven_bounds
from pnc.analysis.invariants import inhibitor_bounds
from pnc.model.net import net_of
from pnc.frontend.load import load_text
from pnc.pipeline import simulate

# Two producers, each allowed to start only while p is empty: both start at 0,
# and both deposits land at 1, so p reaches 2 although each checked p < 1.
TWO_PRODUCERS = """
module m {
    places a1, a2, p, done;
    transitions t1, t2, drain;
    arcs { a1 -> t1 -> p; a2 -> t2 -> p; p -> drain * 2 -> done; }
    inhibitors { p -o t1; p -o t2; }
}
dynamics { m0 = { a1: 1, a2: 1 }; ft = { allothers: 1 }; stop_at = 10; }
"""


def test_the_inhibitor_bound_counts_every_producer_in_flight():
    model = load_text(TWO_PRODUCERS, "two.pn").model
    net = net_of(model)
    bound = inhibitor_bounds(net)[net.index_of_place("p")]
    peak = max(_tokens_over_time(model, "p"))
    assert peak == 2
    assert bound is not None and bound >= peak
    assert proven_bounds(model)["p"] >= peak


def _tokens_over_time(model, place):
    """Replay the trace's token changes of one place (completions add, starts take)."""
    net = net_of(model)
    p = net.index_of_place(place)
    count, seen = int(net.m0[p]), [int(net.m0[p])]
    for event in simulate(model).events:
        if event.kind in ("start", "complete"):
            t = net.index_of_transition(event.transition)
            count += int(net.post[t, p]) if event.kind == "complete" else -int(net.pre[t, p])
            seen.append(count)
    return seen
