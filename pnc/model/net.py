"""The flat place/transition net and its firing rule over whole markings.

The rule of each kind of arc is declared once, in `pnc.model.arcs`; here it
takes the matrix form every execution of a model (the untimed analyser, the
reference simulator, the tables of the generated controllers) reads:

    t is enabled at marking M  iff  for every place p:
        M[p] >= pre[t, p]                      (enough tokens on every input arc)
        and (inhibit[t, p] == 0 or M[p] < inhibit[t, p])   (inhibitor arcs)

Firing t takes pre[t] from M, empties the places p with reset[t, p] (reset
arcs: whatever is left there), and adds post[t].  `incidence` (post - pre)
is the change of marking only where no reset arc is.  The simulator splits
a firing into its start (take pre, empty the reset places) and its
completion (add post); the analyser fires atomically.  Priorities: `priority[t]`, higher first.  The simulator starts
enabled transitions in priority order within an instant; since a busy
higher-priority transition lets lower ones start, the untimed analysis by
default ignores priorities (an over-approximation, like dropping guards) and
applies the classical filter (`fireable`, `priority_filter`: only the enabled
transitions of the highest priority present fire) only when asked to.

Markings are numpy int64 rows indexed by place id (the model's composition
order); transitions are indexed in the same way.  Arrays are read-only.

`Net.compiled` is the same net in the sparse form the engines read
(`CompiledNet`): one CSR matrix per kind of input arc, the outputs and the
change of marking; each engine derives its own form from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from pnc.errors import NO_SPAN, Span
from pnc.model import Model
from pnc.model.arcs import ARC_RULES, ArcKind, InputArc


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=np.int64)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Net:
    name: str
    places: tuple[str, ...]
    transitions: tuple[str, ...]
    pre: np.ndarray       # (T, P) tokens taken
    post: np.ndarray      # (T, P) tokens given
    inhibit: np.ndarray   # (T, P) inhibitor weight, 0 = no inhibitor arc
    priority: np.ndarray  # (T,)
    m0: np.ndarray        # (P,)
    place_spans: tuple[Span, ...] = ()
    transition_spans: tuple[Span, ...] = ()
    reset: np.ndarray | None = None  # (T, P) 1 = a reset arc (Net.build gives zeros for none)

    @staticmethod
    def build(name, places, transitions, pre, post, inhibit=None, priority=None, m0=None,
              place_spans=(), transition_spans=(), reset=None) -> "Net":
        n_t, n_p = len(transitions), len(places)
        shape = (n_t, n_p)
        inhibit = np.zeros(shape, np.int64) if inhibit is None else inhibit
        reset = np.zeros(shape, np.int64) if reset is None else (np.reshape(reset, shape) != 0)
        priority = np.zeros(n_t, np.int64) if priority is None else priority
        m0 = np.zeros(n_p, np.int64) if m0 is None else m0
        return Net(
            name, tuple(places), tuple(transitions),
            _frozen(np.reshape(pre, shape)), _frozen(np.reshape(post, shape)),
            _frozen(np.reshape(inhibit, shape)), _frozen(priority), _frozen(m0),
            tuple(place_spans) or (NO_SPAN,) * n_p,
            tuple(transition_spans) or (NO_SPAN,) * n_t,
            _frozen(np.reshape(reset, shape)),
        )

    # ---- the firing rule -------------------------------------------------
    def enabled(self, marking: np.ndarray) -> np.ndarray:
        """Bool vector over transitions: enabled by tokens and inhibitors."""
        return enabled_batch(self, np.asarray(marking)[None, :])[0]

    def fireable(self, marking: np.ndarray) -> np.ndarray:
        """Enabled transitions of the highest priority present (untimed rule)."""
        return priority_filter(self, self.enabled(marking)[None, :])[0]

    def fire(self, marking: np.ndarray, t: int) -> np.ndarray:
        after = np.asarray(marking) - self.pre[t]
        return np.where(self.reset[t] != 0, 0, after) + self.post[t]

    @property
    def incidence(self) -> np.ndarray:
        """C[t, p] = post - pre: the change of marking when t fires (where t
        has no reset arc: there the change depends on the marking)."""
        return self.post - self.pre

    @property
    def has_resets(self) -> bool:
        """Does some transition empty a place (reset arcs: `incidence` is not the whole effect)?"""
        return bool(self.reset.any())

    @cached_property
    def compiled(self) -> "CompiledNet":
        """The sparse form the engines read (computed once per net)."""
        return CompiledNet.of(self)

    def index_of_place(self, name: str) -> int:
        return self.places.index(name)

    def index_of_transition(self, name: str) -> int:
        return self.transitions.index(name)


class Csr(NamedTuple):
    """A sparse (T, P) matrix by rows: transition t's cells are the places
    `place[ptr[t]:ptr[t + 1]]` (ascending) with their values `weight[...]`;
    int64 arrays, as the compiled kernels take them."""

    ptr: np.ndarray
    place: np.ndarray
    weight: np.ndarray

    @staticmethod
    def of(matrix: np.ndarray) -> "Csr":
        """The nonzero cells of a dense (T, P) matrix."""
        return csr_of(matrix != 0, matrix)

    def row(self, t: int) -> list[tuple[int, int]]:
        """(place, value) of transition t's cells, as Python ints."""
        a, b = int(self.ptr[t]), int(self.ptr[t + 1])
        return list(zip(self.place[a:b].tolist(), self.weight[a:b].tolist()))


def csr_of(where: np.ndarray, values: np.ndarray) -> Csr:
    """Row pointers, columns and values of the True cells of a (T, P) mask."""
    t, p = np.nonzero(where)
    ptr = np.zeros(where.shape[0] + 1, np.int64)
    ptr[1:] = np.cumsum(np.bincount(t, minlength=where.shape[0]))
    return Csr(ptr, p.astype(np.int64), values[t, p].astype(np.int64))


@dataclass(frozen=True, eq=False)
class CompiledNet:
    """A net as the engines read it.  `inputs[kind]` holds the (merged) input
    arcs of each kind in `pnc.model.arcs.ARC_RULES` (a kind with no arc in the
    net has an empty matrix); `post` the output arcs; `change` the nonzero
    cells of post - pre (what firing does to the marking); `kinds` the kinds
    of input arc the net uses, which an engine checks against the kinds it
    implements."""

    inputs: dict[ArcKind, Csr]
    post: Csr
    change: Csr
    kinds: frozenset[ArcKind]

    @staticmethod
    def of(net: Net) -> "CompiledNet":
        inputs = {ArcKind.NORMAL: Csr.of(net.pre), ArcKind.INHIBITOR: Csr.of(net.inhibit),
                  ArcKind.RESET: Csr.of(net.reset)}
        kinds = frozenset(kind for kind, matrix in inputs.items() if len(matrix.place))
        return CompiledNet(inputs, Csr.of(net.post), Csr.of(net.post - net.pre), kinds)

    def input_arcs(self, t: int) -> list[InputArc]:
        """Transition t's input arcs in the declared form (`pnc.model.arcs.enabled`, `fire`)."""
        return [(kind, place, weight) for kind, matrix in self.inputs.items() for place, weight in matrix.row(t)]


def enabled_batch(net: Net, markings: np.ndarray) -> np.ndarray:
    """(N, P) markings -> (N, T) bool: the enabling rule for many markings at once."""
    m = markings[:, None, :]
    ok = (m >= net.pre[None, :, :]).all(axis=2)
    inhibited = ((net.inhibit[None, :, :] > 0) & (m >= net.inhibit[None, :, :])).any(axis=2)
    return ok & ~inhibited


def priority_filter(net: Net, enabled: np.ndarray) -> np.ndarray:
    """Keep, per row, only the enabled transitions of the highest priority present."""
    if not net.priority.any():
        return enabled
    low = np.iinfo(np.int64).min
    levels = np.where(enabled, net.priority[None, :], low)
    return enabled & (levels == levels.max(axis=1, keepdims=True))


def net_of(model: Model) -> Net:
    """The P/T skeleton of a model: run-time logic dropped, typed places
    counted by their number of tokens."""
    places = [p.name for p in model.places]
    transitions = [t.name for t in model.transitions]
    p_index = {name: i for i, name in enumerate(places)}
    t_index = {name: i for i, name in enumerate(transitions)}
    shape = (len(transitions), len(places))
    pre, post, inhibit, reset = (np.zeros(shape, np.int64) for _ in range(4))
    inputs = {ArcKind.NORMAL: pre, ArcKind.INHIBITOR: inhibit, ArcKind.RESET: reset}  # each kind's matrix
    for arc in model.arcs:
        if arc.source in p_index:  # repeated arcs of one kind act as one (ArcRule.merge)
            matrix, t, p = inputs[arc.kind], t_index[arc.target], p_index[arc.source]
            matrix[t, p] = ARC_RULES[arc.kind].merge(int(matrix[t, p]), arc.weight) if matrix[t, p] else arc.weight
        else:
            post[t_index[arc.source], p_index[arc.target]] += arc.weight
    m0 = np.zeros(len(places), np.int64)
    for place, tokens in model.dynamics.m0:
        m0[p_index[place]] = tokens if isinstance(tokens, int) else len(tokens)
    priority = np.array([model.priority(t) for t in transitions], np.int64)
    return Net.build(model.name, places, transitions, pre, post, inhibit, priority, m0,
                     [p.span for p in model.places], [t.span for t in model.transitions], reset)
