"""The flat net and its firing rule (pnc/model/net.py)."""

from __future__ import annotations

import numpy as np

from pnc.model import Arc, Dynamics, Model, Place, Transition
from pnc.model.net import enabled_batch, net_of, priority_filter


def _model(arcs, m0=(), priorities=()):
    places = tuple(Place(n) for n in ("p", "q"))
    transitions = tuple(Transition(n) for n in ("t", "u"))
    return Model("m", (), places, transitions, tuple(arcs), dynamics=Dynamics(m0=m0, priorities=priorities))


def test_enabling_needs_every_input_and_respects_inhibitors():
    net = net_of(_model([Arc("p", "t", 2), Arc("t", "q"), Arc("q", "u", 1, inhibitor=True), Arc("p", "u")]))
    markings = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [1, 1]])
    assert enabled_batch(net, markings).tolist() == [
        [False, False], [False, True], [True, True], [True, False], [False, False]]
    assert net.fire(np.array([2, 0]), 0).tolist() == [0, 1]


def test_two_inhibitor_arcs_from_one_place_hold_below_the_smaller_weight():
    net = net_of(_model([Arc("p", "t", 3, inhibitor=True), Arc("p", "t", 2, inhibitor=True), Arc("t", "q")]))
    assert net.inhibit[0, 0] == 2
    assert enabled_batch(net, np.array([[1, 0], [2, 0]]))[:, 0].tolist() == [True, False]


def test_parallel_arcs_add_up():
    net = net_of(_model([Arc("p", "t"), Arc("p", "t"), Arc("t", "q")]))
    assert net.pre[0, 0] == 2


def test_priority_filter_keeps_only_the_highest_enabled_level():
    net = net_of(_model([Arc("p", "t"), Arc("p", "u")], m0=(("p", 1),), priorities=(("u", 2),)))
    enabled = enabled_batch(net, net.m0[None, :])
    assert enabled.tolist() == [[True, True]]
    assert priority_filter(net, enabled).tolist() == [[False, True]]
    assert net.fireable(net.m0).tolist() == [False, True]
