"""Structural reductions: a smaller net that answers the same questions.

Before any engine runs, `for_properties` shrinks the net by rules in the
style of Berthelot's and Murata's (as TAPAAL and ITS-Tools apply them),
chosen for the properties asked: a place or transition a formula mentions
is *visible* and is never removed or fused, and neither is any input or
inhibitor place of a transition a `fireable` mentions.  Every rule keeps
the set of reachable markings as seen on the visible places (and whether a
reachable marking is a deadlock), so each AG / EF / bound answer of the
reduced net is the answer of the original.  The reduced net is kept beside
the original (`Reduction`): each of its transitions stands for a firing
sequence of the original, so a witness found on it maps back
(`Reduction.trace`) and replays on the original, ending in a marking that
agrees with the reduced one on every place the reduced net kept.

The rules, and why each is sound (M ranges over the reachable markings):
- dead transitions: a transition one of whose input places can never be
  marked (a fixpoint from m0 that ignores inhibitor arcs and weights, so it
  over-approximates the marked places) never fires; the places never marked
  stay empty, so their inhibitor arcs always hold and are dropped.  Exact:
  the reachable markings and their number do not change.
- constant places: a place no transition changes holds m0[p] forever; the
  arcs that read it either always hold (dropped) or never do (the
  transition is dead).  Exact.
- parallel places: places p, q with the same input and output arcs and
  m0[p] >= m0[q] keep M[p] - M[q] = m0[p] - m0[q] >= 0 in every run, so p
  disables nothing that q does not (p without inhibitor arcs).  Exact.
- duplicate transitions: two transitions with the same arcs lead to the same
  markings; one is enough.  Exact for markings (not for edge counts).
- sink places: a place no arc reads (no output arc, no inhibitor) enables
  nothing; dropped, it changes no other place's marking.  Merges markings
  that differ only there: a state count is not kept.
- sequence fusion (post-agglomeration): a place p, empty at m0, read by one
  consumer t whose only input is w tokens of p, and filled only by
  producers h that each put w tokens there; no inhibitor arc reads p or
  the outputs of t.  Then firing t right after its producer is always
  possible, and moving it there only gives tokens to t's outputs earlier,
  which (without inhibitor arcs on them) disables nothing: every run of the
  original becomes one of the net where each h is fused with t (h;t), with
  the same marking on every place but p and t's outputs.  So those must be
  invisible, and a deadlock of either net is one of the other (a marking
  with tokens on p enables t), but a formula that asks for deadlocks
  among others is not kept (`not deadlock and a == 0` holds after h, while
  t is enabled, and may hold nowhere after h;t): there the rule is not
  used.  State counts are not kept.
- pre-agglomeration: a transition h whose only output is w tokens on a place
  p, empty at m0 and filled by h alone, each consumer f of p taking w; h's
  input places feed h alone; no inhibitor arc on p, on h's inputs or on h;
  none of them visible.  Then h may always wait until just before the f that
  takes its tokens: h's inputs keep their tokens longer, but nothing else
  reads them, and p gets them later, but only the f's read p.  Every run of
  the original becomes one of the net where each f is h;f and h and p are
  gone, with the same marking on every place but p and h's inputs (the
  firings of h whose tokens no f took are dropped); every run of that net is
  one of the original.  A deadlock of either net leads to one of the other
  (h fired until it is disabled), but as with sequence fusion a formula that
  asks for deadlocks among others is not kept: not used there.  State counts
  are not kept.
- implicit places (pnc.analysis.implicit): a place the state equation proves
  never to be the only reason a transition is disabled (Colom and Silva's
  structurally implicit places) goes, with its arcs: every run stays a run,
  with the same enabled transitions and deadlocks; a place with an inhibitor
  arc on it is never one.  Markings that differ only there merge.  Run after
  the other rules reach their fixpoint (it solves a small problem per place),
  and the others again after it when it removed something.

Each rule declares the arc kinds it handles (pnc.model.arcs); a net with
another kind (reset arcs) is refused by name, and priorities (the classical
filter makes firing depend on what else is enabled) refuse every rule.
Reductions are applied for --properties-only, where no state count is
reported; the full analysis explores the original net.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.net import Net
from pnc.model.properties import (
    Deadlock,
    Property,
    children,
    places_read,
    transitions_read,
)

METHOD = "structural reductions"
#: the arc kinds every rule here handles (each rule's own conditions on inhibitor arcs are in its docstring)
HANDLES = frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR})
#: rounds of all the rules before giving up on a fixpoint (each round removes something or ends)
MAX_ROUNDS = 64
#: CPU seconds the implicit places' linear programmes may take on one net, all rounds together
PROGRAMME_SECONDS = 1.0


@dataclass
class _Transition:
    """One transition of the net being reduced: its arcs by place name, and
    the firing sequence of the original net it stands for."""

    name: str
    pre: dict[str, int]
    post: dict[str, int]
    inhibit: dict[str, int]
    sequence: tuple[str, ...]

    def arcs(self) -> tuple:
        return (tuple(sorted(self.pre.items())), tuple(sorted(self.post.items())),
                tuple(sorted(self.inhibit.items())))


@dataclass
class _Work:
    """The net under reduction, and what must stay as it is."""

    places: dict[str, int]              # place -> m0, in the original order
    transitions: dict[str, _Transition]  # in the original order, fused ones where their producer was
    visible_places: frozenset[str]
    visible_transitions: frozenset[str]
    applied: Counter = field(default_factory=Counter)
    programme_seconds: float = PROGRAMME_SECONDS  # CPU the implicit places' programmes may still take

    def remove_places(self, places) -> None:
        """Drop `places` and every arc that touches them."""
        gone = set(places)
        if not gone:
            return
        for p in gone:
            del self.places[p]
        for t in self.transitions.values():
            for arcs in (t.pre, t.post, t.inhibit):
                for p in gone.intersection(arcs):
                    del arcs[p]

    def readers(self) -> dict[str, list[_Transition]]:
        """place -> the transitions with a normal input arc from it."""
        return self._index("pre")

    def writers(self) -> dict[str, list[_Transition]]:
        return self._index("post")

    def inhibited(self) -> dict[str, list[_Transition]]:
        return self._index("inhibit")

    def _index(self, arcs: str) -> dict[str, list[_Transition]]:
        found: dict[str, list[_Transition]] = {p: [] for p in self.places}
        for t in self.transitions.values():
            for p in getattr(t, arcs):
                found[p].append(t)
        return found


@dataclass(frozen=True)
class Reduction:
    """The reduced `net` of `original`; `sequences[t]`: the firing sequence
    of the original that transition t of the reduced net stands for."""

    original: Net
    net: Net
    sequences: dict[str, tuple[str, ...]]
    applied: dict[str, int]

    @property
    def reduced(self) -> bool:
        return bool(self.applied)

    def trace(self, trace):
        """A firing sequence of the reduced net as one of the original."""
        if trace is None:
            return None
        return tuple(name for t in trace for name in self.sequences[t])

    def summary(self) -> str:
        """What was done, in words (the answers' `reduction`)."""
        rules = ", ".join(f"{rule} {n}" for rule, n in self.applied.items())
        return (f"{METHOD} ({rules}): {len(self.original.places)} places, {len(self.original.transitions)} "
                f"transitions -> {len(self.net.places)}, {len(self.net.transitions)}")


def refusal(net: Net) -> str | None:
    """Why no rule applies to `net` (None: they may)."""
    other = unsupported_kinds(net.compiled.kinds, HANDLES)
    if other:
        return f"the structural reductions do not handle {', '.join(other)} arcs"
    if net.priority.any():
        return "the structural reductions do not handle priorities (the classical filter)"
    return None


def visible(net: Net, properties: list[Property]) -> tuple[frozenset[str], frozenset[str]]:
    """The places and transitions the properties read: those a formula or a
    bound names, and the input and inhibitor places of each transition a
    `fireable` names (its enabling must stay as it is)."""
    places: set[str] = set()
    transitions: set[str] = set()
    for prop in properties:
        if not prop.kind.asks_formula:
            places.update(prop.places)
            continue
        places |= places_read(prop.formula)
        transitions |= transitions_read(prop.formula)
    for name in transitions:
        t = net.index_of_transition(name)
        places.update(net.places[p] for p in np.flatnonzero(net.pre[t] | net.inhibit[t]))
    return frozenset(places), frozenset(transitions)


def for_properties(net: Net, properties: list[Property]) -> Reduction | None:
    """The net reduced for `properties` (None: refused, see `refusal`)."""
    if refusal(net) is not None:
        return None
    work = _work_of(net, *visible(net, properties))
    rules = rules_for(properties)
    for _ in range(MAX_ROUNDS):
        _fixpoint(work, rules)
        if not implicit_places(work):  # the linear programmes last: each pass of them costs a solver call per place
            break
    return _reduction(net, work)


def _fixpoint(work: _Work, rules) -> None:
    """Apply every rule, round after round, until none changes anything."""
    for _ in range(MAX_ROUNDS):
        changed = [rule(work) for rule in rules]  # every rule, each round
        if not any(changed):
            return


def rules_for(properties: list[Property]) -> tuple:
    """The rules that keep the answers of `properties`: all of them, but
    sequence fusion where a formula asks for deadlocks (it turns a marking
    that enables only the consumer t into one after t, which may be dead)."""
    if any(prop.kind.asks_formula and mentions_deadlock(prop.formula) for prop in properties):
        return tuple(rule for rule in RULES if rule not in MERGING_DEADLOCKS)
    return RULES


def _work_of(net: Net, places: frozenset[str], transitions: frozenset[str]) -> _Work:
    def rows(matrix) -> list[dict[str, int]]:
        found: list[dict[str, int]] = [{} for _ in net.transitions]
        ts, ps = np.nonzero(matrix)
        for t, p, w in zip(ts.tolist(), ps.tolist(), matrix[ts, ps].tolist()):
            found[t][net.places[p]] = w
        return found

    pre, post, inhibit = rows(net.pre), rows(net.post), rows(net.inhibit)
    return _Work({p: int(m) for p, m in zip(net.places, net.m0.tolist())},
                 {name: _Transition(name, pre[t], post[t], inhibit[t], (name,))
                  for t, name in enumerate(net.transitions)}, places, transitions)


def _matrices(work: _Work) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (T, P) pre, post and inhibitor matrices of the net under reduction."""
    index = {p: i for i, p in enumerate(work.places)}
    shape = (len(work.transitions), len(work.places))
    pre, post, inhibit = np.zeros(shape, np.int64), np.zeros(shape, np.int64), np.zeros(shape, np.int64)
    for t, transition in enumerate(work.transitions.values()):
        for matrix, arcs in ((pre, transition.pre), (post, transition.post), (inhibit, transition.inhibit)):
            for p, w in arcs.items():
                matrix[t, index[p]] = w
    return pre, post, inhibit


def _reduction(net: Net, work: _Work) -> Reduction:
    places = list(work.places)
    pre, post, inhibit = _matrices(work)
    spans = dict(zip(net.places, net.place_spans))
    t_spans = dict(zip(net.transitions, net.transition_spans))
    reduced = Net.build(net.name, places, list(work.transitions), pre, post, inhibit, None,
                        np.array([work.places[p] for p in places], np.int64),
                        [spans[p] for p in places], [t_spans[t.sequence[0]] for t in work.transitions.values()])
    return Reduction(net, reduced, {t.name: t.sequence for t in work.transitions.values()},
                     {rule: n for rule, n in work.applied.items() if n})


# --------------------------------------------------------------------------
# The rules: each changes `work` and says whether it did


def dead_transitions(work: _Work) -> bool:
    """Remove the transitions that never fire and the places never marked."""
    marked, live = _may_fire(work)
    dead = [name for name in work.transitions if name not in live and name not in work.visible_transitions]
    for name in dead:
        del work.transitions[name]
    readers = work.readers()
    empty = [p for p in work.places if p not in marked and p not in work.visible_places and not readers[p]]
    work.remove_places(empty)  # their inhibitor arcs always hold: they stay empty
    work.applied["dead transitions"] += len(dead)
    work.applied["empty places"] += len(empty)
    return bool(dead or empty)


def may_fire(net: Net) -> tuple[set[str], set[str]]:
    """The places of `net` that may ever be marked and the transitions that
    may ever fire (`_may_fire`); the others never are, never do."""
    return _may_fire(_work_of(net, frozenset(), frozenset()))


def _may_fire(work: _Work) -> tuple[set[str], set[str]]:
    """The places that may ever be marked and the transitions that may ever
    fire: a fixpoint from m0 over the normal input arcs (inhibitor arcs and
    weights ignored: more than the truth, never less)."""
    readers = work.readers()
    missing = {name: len(t.pre) for name, t in work.transitions.items()}
    marked: set[str] = set()
    live: set[str] = set()
    news = [p for p, m in work.places.items() if m > 0]
    live.update(name for name, n in missing.items() if n == 0)
    news.extend(q for name in live for q in work.transitions[name].post)
    while news:
        p = news.pop()
        if p in marked:
            continue
        marked.add(p)
        for t in readers[p]:
            missing[t.name] -= 1
            if missing[t.name] == 0:
                live.add(t.name)
                news.extend(t.post)
    return marked, live


def constant_places(work: _Work) -> bool:
    """Remove the invisible places no transition changes."""
    readers, inhibited = work.readers(), work.inhibited()
    changes = Counter()
    for t in work.transitions.values():
        for p in set(t.pre) | set(t.post):
            changes[p] += t.post.get(p, 0) != t.pre.get(p, 0)
    gone = []
    for p, m in list(work.places.items()):
        if p in work.visible_places or changes[p]:
            continue
        never = [t for t in readers[p] + inhibited[p] if t.name in work.transitions
                 and (t.pre.get(p, 0) > m or (p in t.inhibit and t.inhibit[p] <= m))]
        if any(t.name in work.visible_transitions for t in never):
            continue
        for t in never:
            work.transitions.pop(t.name, None)
        gone.append(p)
    work.remove_places(gone)
    removed = len(gone)
    work.applied["constant places"] += removed
    return bool(removed)


def parallel_places(work: _Work) -> bool:
    """Remove an invisible place whose arcs are another's, with as many tokens or more."""
    inhibited = work.inhibited()
    arcs: dict[str, dict[str, list[int]]] = {p: {} for p in work.places}
    for t in work.transitions.values():
        for p, w in t.pre.items():
            arcs[p].setdefault(t.name, [0, 0])[0] = w
        for p, w in t.post.items():
            arcs[p].setdefault(t.name, [0, 0])[1] = w
    columns: dict[tuple, list[str]] = {}
    for p in work.places:
        column = tuple(sorted((name, *ws) for name, ws in arcs[p].items()))
        if column:
            columns.setdefault(column, []).append(p)
    gone = []
    for group in columns.values():
        keep = min(group, key=lambda p: work.places[p])
        gone.extend(p for p in group if p != keep and p not in work.visible_places and not inhibited[p])
    work.remove_places(gone)
    work.applied["parallel places"] += len(gone)
    return bool(gone)


def duplicate_transitions(work: _Work) -> bool:
    """Remove an invisible transition whose arcs are another's."""
    seen: dict[tuple, str] = {}
    removed = 0
    for name, t in list(work.transitions.items()):
        arcs = t.arcs()
        if arcs in seen and name not in work.visible_transitions:
            del work.transitions[name]
            removed += 1
        else:
            seen.setdefault(arcs, name)
    work.applied["duplicate transitions"] += removed
    return bool(removed)


def sink_places(work: _Work) -> bool:
    """Remove the invisible places that no arc reads."""
    readers, inhibited = work.readers(), work.inhibited()
    sinks = [p for p in work.places if p not in work.visible_places and not readers[p] and not inhibited[p]]
    work.remove_places(sinks)
    work.applied["sink places"] += len(sinks)
    return bool(sinks)


def sequence_fusion(work: _Work) -> bool:
    """Fuse each producer of a place with its one consumer (see the module's
    docstring for the conditions); one place per round of a consumer."""
    readers, writers, inhibited = work.readers(), work.writers(), work.inhibited()
    used: set[str] = set()
    fused = 0
    for p in list(work.places):
        consumer = _lone_consumer(work, p, readers, writers, inhibited)
        if consumer is None or consumer.name in used or any(h.name in used for h in writers[p]):
            continue
        producers = writers[p]
        used.update([consumer.name, *(h.name for h in producers)])
        for h in producers:
            _fuse(work, h, consumer, p, replacing=h)
        del work.transitions[consumer.name]
        del work.places[p]  # no arc left touches it: its producers were fused, its consumer removed
        fused += 1
    work.applied["sequence fusions"] += fused
    return bool(fused)


def _lone_consumer(work: _Work, p: str, readers, writers, inhibited) -> _Transition | None:
    """The consumer t of `p` when p and t meet sequence fusion's conditions."""
    if p in work.visible_places or work.places[p] or inhibited[p] or len(readers[p]) != 1 or not writers[p]:
        return None
    (t,) = readers[p]
    w = t.pre[p]
    if t.name in work.visible_transitions or list(t.pre) != [p] or t.inhibit or p in t.post:
        return None
    if any(q in work.visible_places or inhibited[q] for q in t.post):
        return None
    if any(h.post[p] != w or h.name in work.visible_transitions or h is t for h in writers[p]):
        return None
    return t


def _fuse(work: _Work, first: _Transition, then: _Transition, p: str, replacing: _Transition) -> None:
    """`replacing` (first or then) becomes first;then, where p is the one place
    first fills and then empties (w tokens each way): first's inputs, then's
    other inputs, first's other outputs, then's outputs, and the inhibitor
    arcs of the one of them that has any (neither rule fuses two that both do)."""
    def added(*parts: dict[str, int]) -> dict[str, int]:
        total: dict[str, int] = {}
        for arcs in parts:
            for q, w in arcs.items():
                if q != p:
                    total[q] = total.get(q, 0) + w
        return total

    del work.transitions[replacing.name]
    name = _fresh(f"{first.name}.{then.name}", work.transitions)
    work.transitions[name] = _Transition(name, added(first.pre, then.pre), added(first.post, then.post),
                                         first.inhibit or then.inhibit, first.sequence + then.sequence)


def _fresh(name: str, taken) -> str:
    while name in taken:
        name += "'"
    return name


def pre_agglomeration(work: _Work) -> bool:
    """Fuse a transition h whose only output is a place p with each consumer
    f of p (see the module's docstring for the conditions); h and p go."""
    readers, writers, inhibited = work.readers(), work.writers(), work.inhibited()
    used: set[str] = set()
    fused = 0
    for h in list(work.transitions.values()):
        p = _postponable(work, h, readers, writers, inhibited)
        if p is None or h.name in used or any(f.name in used for f in readers[p]):
            continue
        used.update([h.name, *(f.name for f in readers[p])])
        for f in readers[p]:
            _fuse(work, h, f, p, replacing=f)
        del work.transitions[h.name]
        del work.places[p]  # no arc left touches it: h is gone, its consumers were fused
        fused += 1
    work.applied["pre-agglomerations"] += fused
    return bool(fused)


def _postponable(work: _Work, h: _Transition, readers, writers, inhibited) -> str | None:
    """The place p when h may always wait until just before a consumer of p
    fires: h puts w tokens on p alone, nothing else fills p, empty at m0, each
    consumer takes w; h's inputs feed h alone; no inhibitor arc on any of
    them; none of them visible."""
    if h.name in work.visible_transitions or h.inhibit or len(h.post) != 1:
        return None
    ((p, w),) = h.post.items()
    if p in work.visible_places or p in h.pre or work.places[p] or inhibited[p] or writers[p] != [h]:
        return None
    consumers = readers[p]
    if not consumers or any(f.name in work.visible_transitions or f.pre[p] != w for f in consumers):
        return None
    if any(q in work.visible_places or inhibited[q] or readers[q] != [h] for q in h.pre):
        return None
    return p


def implicit_places(work: _Work) -> bool:
    """Remove the invisible places the state equation proves implicit
    (pnc.analysis.implicit): none is ever the only reason a transition is
    disabled, so every run stays a run.  A place with an inhibitor arc on it
    is never one."""
    from pnc.analysis import implicit

    places = list(work.places)
    inhibited, readers = work.inhibited(), work.readers()
    candidates = [i for i, p in enumerate(places)
                  if p not in work.visible_places and not inhibited[p] and readers[p]]
    if not candidates or work.programme_seconds <= 0:
        return False
    pre, post, _ = _matrices(work)
    m0 = np.array([work.places[p] for p in places], np.int64)
    started = time.process_time()
    gone = [places[i] for i in implicit.implicit_places(pre, post, m0, candidates, seconds=work.programme_seconds)]
    work.programme_seconds -= time.process_time() - started
    work.remove_places(gone)
    work.applied["implicit places"] += len(gone)
    return bool(gone)


#: the exact rules first (they keep the markings), then the ones that merge them;
#: implicit places (a linear programme per place) run apart, after these reach their fixpoint
RULES = (dead_transitions, constant_places, parallel_places, duplicate_transitions, sink_places, sequence_fusion,
         pre_agglomeration)
#: the rules that may turn a marking that enables a transition into a dead one (see `rules_for`)
MERGING_DEADLOCKS = (sequence_fusion, pre_agglomeration)
#: the names (in `Reduction.applied`) of the rules that fuse transitions: a shortest witness on the
#: reduced net counts each fused transition as one firing, so mapped back it need not be a shortest one
FUSING = ("sequence fusions", "pre-agglomerations")


def fuses(summary: str | None) -> bool:
    """Does a reduction's `summary` (the answers' `reduction`) name a rule that fuses transitions?"""
    return summary is not None and summary.startswith(METHOD) and any(rule in summary for rule in FUSING)


def mentions_deadlock(formula) -> bool:
    """Does the formula ask whether a marking is a deadlock?"""
    return isinstance(formula, Deadlock) or any(mentions_deadlock(f) for f in children(formula))
