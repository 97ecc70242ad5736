"""The engine interface's data: what a caller gives an engine and what it gets back.

Everything is keyed by place and transition *names* (the engines map them to
indices), counts are Python ints (exact beyond int64, so JSON carries them as
integers), and every answer says which engine and which reduction gave it.
`None` is "unknown": the budget ran out, or the engine cannot tell.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from pnc.errors import error
from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.net import Net, enabled_batch, priority_filter

#: the engines `engine=` accepts; "auto" picks among the others (pnc.analysis.engines.choose)
ENGINES = ("auto", "explicit", "por", "symbolic")

#: the kinds of arc (pnc.model.arcs) each engine implements; it refuses a net with any other, by name.
#: `auto` runs the engines that implement all of a net's kinds (`choose`), in this order of preference.
ARC_KINDS: dict[str, frozenset[ArcKind]] = {
    "explicit": frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR, ArcKind.RESET}),
    "por": frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR}),
    "symbolic": frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR}),
}


#: the questions each engine answers, by the `question` of a property kind (pnc.model.properties):
#: "reachability" (`search`: is a marking satisfying a predicate reachable?) and "bound"
#: (`upper_bound`); a question an engine does not answer has its reason in REFUSED
QUESTIONS: dict[str, frozenset[str]] = {
    "explicit": frozenset({"reachability", "bound"}),
    "por": frozenset({"reachability"}),
    "symbolic": frozenset({"reachability", "bound"}),
}
REFUSED = {("por", "bound"): "partial-order reduction does not preserve bounds"}


def answers(engine: str, kind) -> bool:
    """Whether `engine` ("auto": some engine) answers properties of `kind` (a PropertyKind)."""
    return any(kind.question in QUESTIONS[name] for name in QUESTIONS) if engine == "auto" else \
        kind.question in QUESTIONS[engine]


def refusal(engine: str, kind) -> str | None:
    """Why `engine` does not answer properties of `kind`, or None when it does."""
    if answers(engine, kind):
        return None
    return REFUSED.get((engine, kind.question), f"the {engine} engine does not answer {kind} properties")


def check_arc_kinds(net: Net, engine: str) -> None:
    """Refuse, by name, a net whose arcs `engine` does not implement ("auto": every engine it may run)."""
    for name in [e for e in ENGINES if e != "auto"] if engine == "auto" else [engine]:
        missing = unsupported_kinds(net.compiled.kinds, ARC_KINDS[name])
        if missing:
            raise error(f"the {name} engine does not implement {' and '.join(missing)} arcs",
                        hint=f"it implements {', '.join(sorted(k.value for k in ARC_KINDS[name]))} arcs")


def choose(net: Net, engine: str) -> str:
    """The engine that runs: `engine`, or, for "auto" on a net that some
    engine of the portfolio cannot take, the first in ARC_KINDS that can
    (none: "auto", refused by `check_arc_kinds`)."""
    able = [name for name, kinds in ARC_KINDS.items() if not unsupported_kinds(net.compiled.kinds, kinds)]
    if engine != "auto" or len(able) == len(ARC_KINDS) or not able:
        return engine
    return able[0]


@dataclass(frozen=True)
class Budget:
    """Limits of one engine run: states stored, memory, the symbolic engine's
    work (`Meter`'s units, counted the same on every machine) and wall time
    (None: no limit).  pnc's own limits are states, memory and work, so an
    answer never depends on the machine's speed or load; `seconds` is a
    caller's explicit wall-clock limit."""

    max_states: int = 5_000_000
    max_memory_mib: int = 4096
    seconds: float | None = None
    work: int | None = None


class OutOfWork(Exception):
    """A Meter's limit is spent."""


class Meter:
    """The symbolic engine's work, in units counted from what it builds, never
    from a clock: a decision-diagram node that an image reads (the BDDs) or
    a node, union or image the saturation creates (the MDD).  The units of
    the two weigh about the same CPU time (docs/analysis.md gives the
    measured rates), so one limit serves a whole exploration, its witnesses
    and its liveness search."""

    def __init__(self, limit: int | None):
        self.limit, self.spent = limit, 0

    def spend(self, units: int) -> None:
        self.spent += units
        if self.limit is not None and self.spent > self.limit:
            raise OutOfWork()


@dataclass(frozen=True)
class Witness:
    """A firing sequence of the *full* net from m0 (replayable with
    `Net.fire`, also when a reduction found it) and the marking it ends in
    (places with no token left out)."""

    trace: tuple[str, ...]
    marking: dict[str, int]


@dataclass(frozen=True)
class Exploration:
    """What one engine proved about a net's reachable markings.

    `states`/`edges` are exact when given; a reduced exploration (POR) never
    gives the full counts (`explored` is the size of the reduced graph).
    `bounds[p]` is the exact maximum of tokens in p when `bounds_exact`, else
    None.  `space` is the explicit graph (pnc.analysis.reachability.StateSpace)
    when the engine built one."""

    engine: str
    reduction: str | None
    complete: bool
    stop_reason: str | None
    explored: int
    states: int | None = None
    edges: int | None = None
    bounds: dict[str, int | None] = field(default_factory=dict)
    max_token_sum: int | None = None
    deadlock_free: bool | None = None
    deadlocks: tuple[Witness, ...] = ()
    n_deadlocks: int | None = None
    dead_transitions: tuple[str, ...] | None = None
    live_transitions: tuple[str, ...] | None = None
    reversible: bool | None = None
    home_marking: bool | None = None
    quiescent: int | None = None           # markings where only the environment can move, inputs empty
    quiescent_witness: Witness | None = None
    seconds: float = 0.0
    work: int = 0              # the symbolic engine's work (Meter units) spent on it
    space: Any = None
    graph: Any = None          # the explicit engine's terminal SCCs (pnc.analysis.liveness.Liveness)
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class SearchResult:
    """EF predicate: `found` True (with a witness), False (no reachable
    marking satisfies it: the search was complete), None (budget ran out)."""

    found: bool | None
    witness: Witness | None
    engine: str
    reduction: str | None
    explored: int
    complete: bool
    stop_reason: str | None = None
    seconds: float = 0.0


@dataclass(frozen=True)
class BoundResult:
    """The maximum of sum(w_p * M(p)) over the reachable markings: an int,
    "omega" (unbounded, with a pumping witness when there is one) or None."""

    value: int | str | None
    complete: bool
    engine: str
    witness: Witness | None = None
    explored: int = 0


class MarkingView:
    """A batch of markings as a predicate sees it: token counts and
    fireability by name, computed on demand with the net's enabling rule."""

    def __init__(self, net: Net, markings: np.ndarray, fireable: Callable[[np.ndarray], np.ndarray] | None = None):
        self.net = net
        self.markings = np.asarray(markings, np.int64)  # (n, P)
        self.n = self.markings.shape[0]
        self._fireable_rule = fireable
        self._fireable: np.ndarray | None = None
        self._place = {p: i for i, p in enumerate(net.places)}
        self._transition = {t: i for i, t in enumerate(net.transitions)}

    def tokens(self, place: str) -> np.ndarray:
        return self.markings[:, self._place[place]]

    def fireable(self, transition: str) -> np.ndarray:
        if self._fireable is None:
            if self._fireable_rule is not None:
                self._fireable = self._fireable_rule(self.markings)
            else:
                self._fireable = priority_filter(self.net, enabled_batch(self.net, self.markings))
        return self._fireable[:, self._transition[transition]]


class Predicate(Protocol):
    """What a state formula offers the engines (props' formula objects
    implement it; docs/analysis.md describes the engines)."""

    places: frozenset[str]
    transitions: frozenset[str]

    def evaluate(self, view: MarkingView) -> np.ndarray: ...


def replay(net: Net, trace) -> np.ndarray:
    """The marking a trace of transition names ends in; raises ValueError
    when a step is not fireable (used by the tests and to check witnesses)."""
    index = {t: i for i, t in enumerate(net.transitions)}
    marking = net.m0.copy()
    for name in trace:
        t = index[name]
        if not net.fireable(marking)[t]:
            raise ValueError(f"{name} is not fireable at step {list(trace).index(name)}")
        marking = net.fire(marking, t)
    return marking


def marking_dict(net: Net, marking) -> dict[str, int]:
    return {net.places[p]: int(v) for p, v in enumerate(marking) if v}


def environment_places(net: Net, environment) -> np.ndarray:
    """(bool per transition: environment, bool per place: fed by the environment)."""
    env = np.array([t in environment for t in net.transitions], bool)
    fed = (net.post[env] > 0).any(axis=0) if env.any() else np.zeros(len(net.places), bool)
    return env, fed


def witness(net: Net, trace_ids) -> Witness:
    """The Witness of a firing sequence (transition ids) of the full net."""
    marking = net.m0.copy()
    for t in trace_ids:
        marking = net.fire(marking, int(t))
    return Witness(tuple(net.transitions[int(t)] for t in trace_ids), marking_dict(net, marking))
