"""The flat place/transition net and its firing rule over whole markings.

The rule of each kind of arc is declared once, in `pnc.model.arcs`; here it
takes the matrix form every execution of a model (the untimed analyser, the
reference simulator, the tables of the generated controllers) reads: one
(T, P) matrix per kind of input arc, `inputs[kind]` (`pre` is the normal
arcs', `inhibit` the inhibitor arcs'), and the outputs `post`.

    t is enabled at marking M  iff  every arc of every kind enables it
        (ArcRule.enables: M[p] >= pre[t, p]; M[p] < inhibit[t, p] where
        there is an inhibitor arc; ...)

Firing t takes what each kind's arcs take (ArcRule.takes, kind by kind in
the order of ARC_RULES) and adds post[t].  `incidence` (post - pre) is the
change of marking where t has no arc of a kind that is not `linear` (one
whose take depends on the marking); the questions about the structure that
do not fire (which places a transition touches, moves or may change) are
`touched`, `moves` and `may_change`, asked of every kind by its
declaration.  The simulator splits a firing into its start (take what the
input arcs take) and its completion (add post); the analyser fires
atomically.  Priorities: `priority[t]`, higher first.  The simulator starts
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
    inputs: dict[ArcKind, np.ndarray]  # (T, P) per kind of ARC_RULES, in its order: the weight, 0 = no arc
    post: np.ndarray      # (T, P) tokens given
    priority: np.ndarray  # (T,)
    m0: np.ndarray        # (P,)
    place_spans: tuple[Span, ...] = ()
    transition_spans: tuple[Span, ...] = ()

    @staticmethod
    def build(name, places, transitions, pre, post, inhibit=None, priority=None, m0=None,
              place_spans=(), transition_spans=(), **other_kinds) -> "Net":
        """A net from its normal and inhibitor matrices; `other_kinds` gives
        the matrix of any other kind of input arc by its name (`reset=...`)."""
        inputs = {ArcKind.NORMAL: pre, ArcKind.INHIBITOR: inhibit}
        inputs.update((ArcKind(kind), matrix) for kind, matrix in other_kinds.items())
        return Net.of_arcs(name, places, transitions, inputs, post, priority, m0, place_spans, transition_spans)

    @staticmethod
    def of_arcs(name, places, transitions, inputs, post, priority=None, m0=None,
                place_spans=(), transition_spans=()) -> "Net":
        """A net from one (T, P) matrix per kind of input arc (`inputs`: a
        kind left out, or None, has no arc)."""
        n_t, n_p = len(transitions), len(places)
        shape = (n_t, n_p)

        def matrix(kind):
            given = inputs.get(kind)
            cells = np.zeros(shape, np.int64) if given is None else np.reshape(given, shape)
            return _frozen(cells if ARC_RULES[kind].weighted else cells != 0)

        priority = np.zeros(n_t, np.int64) if priority is None else priority
        m0 = np.zeros(n_p, np.int64) if m0 is None else m0
        return Net(
            name, tuple(places), tuple(transitions), {kind: matrix(kind) for kind in ARC_RULES},
            _frozen(np.reshape(post, shape)), _frozen(priority), _frozen(m0),
            tuple(place_spans) or (NO_SPAN,) * n_p,
            tuple(transition_spans) or (NO_SPAN,) * n_t,
        )

    def derived(self, name=None, places=None, transitions=None, inputs=None, post=None, priority=None, m0=None,
                place_spans=None, transition_spans=None) -> "Net":
        """This net with the parts given replaced (priority=False: none)."""
        return Net.of_arcs(self.name if name is None else name, self.places if places is None else places,
                           self.transitions if transitions is None else transitions,
                           self.inputs if inputs is None else inputs, self.post if post is None else post,
                           None if priority is False else self.priority if priority is None else priority,
                           self.m0 if m0 is None else m0, self.place_spans if place_spans is None else place_spans,
                           self.transition_spans if transition_spans is None else transition_spans)

    def restricted(self, name: str, own: np.ndarray, keep: np.ndarray) -> "Net":
        """The transitions `own` (a bool mask) on the places `keep` (a mask or
        indices), every kind of arc kept, no priorities."""
        kept = np.flatnonzero(keep) if np.asarray(keep).dtype == bool else np.asarray(keep, np.int64)
        return Net.of_arcs(name, [self.places[p] for p in kept], [t for t, o in zip(self.transitions, own) if o],
                           {kind: matrix[own][:, kept] for kind, matrix in self.inputs.items()},
                           self.post[own][:, kept], None, self.m0[kept], [self.place_spans[p] for p in kept],
                           [s for s, o in zip(self.transition_spans, own) if o])

    @property
    def pre(self) -> np.ndarray:
        """(T, P) the weights of the normal input arcs: tokens taken."""
        return self.inputs[ArcKind.NORMAL]

    @property
    def inhibit(self) -> np.ndarray:
        """(T, P) inhibitor weights, 0 = no inhibitor arc."""
        return self.inputs[ArcKind.INHIBITOR]

    # ---- the firing rule -------------------------------------------------
    def enabled(self, marking: np.ndarray) -> np.ndarray:
        """Bool vector over transitions: enabled by tokens and inhibitors."""
        return enabled_batch(self, np.asarray(marking)[None, :])[0]

    def fireable(self, marking: np.ndarray) -> np.ndarray:
        """Enabled transitions of the highest priority present (untimed rule)."""
        return priority_filter(self, self.enabled(marking)[None, :])[0]

    def fire(self, marking: np.ndarray, t: int) -> np.ndarray:
        """The marking after t fires: each kind's arcs take what its rule
        says, in the order of ARC_RULES, then the outputs give theirs."""
        after = np.asarray(marking)
        for kind in self.compiled.kinds_in_order:
            weights = self.inputs[kind][t]
            after = after - np.where(weights != 0, ARC_RULES[kind].takes(after, weights), 0)
        return after + self.post[t]

    @property
    def incidence(self) -> np.ndarray:
        """C[t, p] = post - pre: the change of marking when t fires (where t
        has no arc of a kind that is not `linear`: there the change depends
        on the marking)."""
        return self.post - self.pre

    @cached_property
    def linear(self) -> bool:
        """Is `incidence` the whole effect of every firing (no arc of a kind
        whose take depends on the marking)?  What the invariants need."""
        return all(ARC_RULES[kind].linear for kind in self.compiled.kinds)

    @cached_property
    def touched(self) -> np.ndarray:
        """(T, P) bool: t has an arc of some kind to or from p."""
        return (self.post > 0) | np.logical_or.reduce([m != 0 for m in self.inputs.values()])

    @cached_property
    def moves(self) -> np.ndarray:
        """(T, P) bool: a firing of t may take tokens from p or give some to
        it (an output arc, or an input arc of a kind that takes tokens)."""
        return (self.post > 0) | np.logical_or.reduce(
            [m != 0 for kind, m in self.inputs.items() if ARC_RULES[kind].takes_tokens])

    @cached_property
    def may_change(self) -> np.ndarray:
        """(T, P) bool: a firing of t may leave p with other tokens than it
        found (the incidence, or an arc of a kind whose take is not linear)."""
        return (self.incidence != 0) | np.logical_or.reduce(
            [m != 0 for kind, m in self.inputs.items() if not ARC_RULES[kind].linear])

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
        inputs = {kind: Csr.of(matrix) for kind, matrix in net.inputs.items()}
        kinds = frozenset(kind for kind, matrix in inputs.items() if len(matrix.place))
        return CompiledNet(inputs, Csr.of(net.post), Csr.of(net.post - net.pre), kinds)

    @property
    def kinds_in_order(self) -> list[ArcKind]:
        """The kinds the net uses, in the order of ARC_RULES (the order firing takes them in)."""
        return [kind for kind in self.inputs if kind in self.kinds]

    def input_arcs(self, t: int) -> list[InputArc]:
        """Transition t's input arcs in the declared form (`pnc.model.arcs.enabled`, `fire`)."""
        return [(kind, place, weight) for kind, matrix in self.inputs.items() for place, weight in matrix.row(t)]


def enabled_batch(net: Net, markings: np.ndarray) -> np.ndarray:
    """(N, P) markings -> (N, T) bool: the enabling rule for many markings at
    once, each kind of arc the net uses by its rule."""
    m = markings[:, None, :]
    ok = np.ones((markings.shape[0], len(net.transitions)), bool)
    for kind in net.compiled.kinds_in_order:
        weights = net.inputs[kind][None, :, :]
        ok &= ((weights == 0) | ARC_RULES[kind].enables(m, weights)).all(axis=2)
    return ok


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
    inputs = {kind: np.zeros(shape, np.int64) for kind in ARC_RULES}  # each kind's matrix
    post = np.zeros(shape, np.int64)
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
    return Net.of_arcs(model.name, places, transitions, inputs, post, priority, m0,
                       [p.span for p in model.places], [t.span for t in model.transitions])
