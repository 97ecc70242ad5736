"""Verdicts on a composed model from its modules alone, where that is sound.

The rule (docs/analysis.md, "Compositional reasoning") is the free-environment
projection.  Let N be the closed composed net, M one module with transitions
T_M, P_M the places its arcs touch, and S_M the places of P_M that some
transition outside T_M changes (another module's, or the environment's).
N_M is the net of T_M on P_M \\ S_M alone: every arc to, from or inhibiting
a place of S_M is dropped, and so are priorities.  Then, for every reachable
marking m of N, the projection of m on P_M \\ S_M is reachable in N_M, and
every transition of T_M that fires in N fires in N_M from that projection:

- a firing of t in T_M is enabled in N_M (N_M only drops conditions) and
  changes P_M \\ S_M exactly as in N;
- a firing outside T_M changes no place of P_M \\ S_M (that is what S_M
  collects), so the projection does not move.

Hence, by induction on firing sequences, in N:
- every place of P_M \\ S_M holds at most its bound in N_M;
- every transition of T_M that is dead in N_M is dead in N (and N is not live).
Deadlock-freedom, liveness of the others, reversibility and state counts do
not carry over (the rest of the model may starve M or be starved by it).
The rule needs no guard or priority information: dropping them only adds
behaviour to N_M.  Timed runs: the same argument on N's start/complete split
net gives the split net of N_M, whose markings the atomic graph of N_M
covers when N_M has no inhibitor arc (a completion moved earlier only adds
tokens); so only such projections are used (`combined`), and their verdicts
hold for both semantics, as pnc.analysis.analyse reports bounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pnc.analysis import engines
from pnc.model.arcs import ArcKind
from pnc.model.net import Net


@dataclass(frozen=True)
class ModuleProjection:
    module: str
    places: tuple[str, ...]        # P_M \ S_M, the places N_M keeps
    complete: bool                 # N_M's state space was explored completely
    inhibitors: bool               # N_M has inhibitor arcs: its verdicts hold for atomic firing only
    states: int | None
    engine: str
    bounds: dict                   # place -> bound in N_M (an upper bound in N)
    dead_transitions: tuple[str, ...]


def projection_net(net: Net, transitions: frozenset[str]) -> Net:
    """N_M: the transitions `transitions` of `net` on their places that no
    other transition changes."""
    own = np.array([t in transitions for t in net.transitions])
    touched = net.touched[own].any(axis=0)
    changed_outside = net.may_change[~own].any(axis=0)
    keep = touched & ~changed_outside
    return net.restricted(f"{net.name}|{'+'.join(sorted(transitions))[:40]}", own, keep)


def project_modules(net: Net, modules: dict[str, frozenset[str]], budget: engines.Budget,
                    engine: str = "auto") -> list[ModuleProjection]:
    """Explore N_M for each module (name -> its transitions in `net`)."""
    found = []
    for module, transitions in modules.items():
        if not transitions:
            continue
        reduced = projection_net(net, transitions)
        if not reduced.places:
            continue
        result = engines.explore(reduced, budget, engine, liveness=False, max_deadlocks=0)
        bounds = {p: b for p, b in result.bounds.items()} if result.complete else {}
        found.append(ModuleProjection(module, tuple(reduced.places), result.complete,
                                      bool(reduced.inhibit.any()), result.states, result.engine, bounds,
                                      tuple(result.dead_transitions or ()) if result.complete else ()))
    return found


def combined(projections: list[ModuleProjection]) -> tuple[dict, dict, list[str]]:
    """(place -> smallest bound, place -> the module it came from, dead
    transitions) over the completely explored projections without inhibitor
    arcs (whose verdicts hold for timed runs too)."""
    bounds, source, dead = {}, {}, []
    for projection in projections:
        if not projection.complete or projection.inhibitors:
            continue
        for place, bound in projection.bounds.items():
            if bound is not None and (place not in bounds or bound < bounds[place]):
                bounds[place], source[place] = bound, projection.module
        dead += projection.dead_transitions
    return bounds, source, sorted(set(dead))


# --------------------------------------------------------------------------
# Timed answers of a composed model's invariants, module by module

#: the most states a module's free projection (or its split net) may have for a timed proof
TIMED_PROOF_STATES = 200_000


def free_projection(net: Net, transitions: frozenset[str], bounds) -> Net | None:
    """N_T with its shared places free: the transitions `transitions` on every
    place they touch, where each place S that some other transition changes
    (takes from or gives to: a read arc lets a token go while its firing
    lasts) is given to the environment (`env+S` adds a token while S holds fewer
    than its bound, `env-S` takes one).  Unlike `projection_net` the shared
    places stay, with every arc to them: a firing of T acts on them as in
    the composed net N, and a firing outside T changes only them, which the
    environment repeats one token at a time (every value in between lies
    within the bound).  So every run of N, atomic or timed (starts and
    completions of T's firings are the same in both; the others are the
    environment's), is a run of this net on the places it keeps, and
    `fireable(t)` of t in T, which reads only those places, has the same
    value in both.  None when a shared place has no bound (`bounds`: N's
    structural bounds, which hold for timed runs too)."""
    own = np.array([t in transitions for t in net.transitions])
    touched = net.touched[own].any(axis=0)
    # a read arc (pre = post) changes its place too in a timed run: the token is away while the firing lasts
    shared = touched & net.moves[~own].any(axis=0)
    if any(bounds[p] is None for p in np.flatnonzero(shared)):
        return None
    keep = np.flatnonzero(touched)
    free = [int(p) for p in np.flatnonzero(shared)]
    n_env = 2 * len(free)
    inputs = {kind: np.vstack([m[own][:, keep], np.zeros((n_env, len(keep)), np.int64)])
              for kind, m in net.inputs.items()}
    pre, inhibit = inputs[ArcKind.NORMAL], inputs[ArcKind.INHIBITOR]
    post = np.vstack([net.post[own][:, keep], np.zeros((n_env, len(keep)), np.int64)])
    column = {int(p): i for i, p in enumerate(keep)}
    names = [t for t, o in zip(net.transitions, own) if o]
    spans = [s for s, o in zip(net.transition_spans, own) if o]
    for i, p in enumerate(free):
        add, take = len(names), len(names) + 1
        post[add, column[p]], inhibit[add, column[p]], pre[take, column[p]] = 1, int(bounds[p]), 1
        names += [f"env+{net.places[p]}", f"env-{net.places[p]}"]
        spans += [net.place_spans[p]] * 2
    return Net.of_arcs(f"{net.name}|free", [net.places[p] for p in keep], names, inputs, post, None,
                       net.m0[keep], [net.place_spans[p] for p in keep], spans)


def _names_read(net: Net, prop) -> list[str]:
    from pnc.analysis.formulas import compile_formula

    return [net.places[p] for p in compile_formula(prop.formula, net).places]


def modules_read(net: Net, groups: dict[str, frozenset[str]], compiled) -> list[frozenset[str]]:
    """The transitions of the modules a formula reads, smallest first: the
    modules it asks `fireable` of, with, for each place it reads that none
    of them touches, the modules that change it (every other place they
    share stays free); then every module that changes a place it reads."""
    asked = {net.transitions[t] for t in compiled.transitions}
    changers = {int(p): {net.transitions[t] for t in np.flatnonzero(net.moves[:, p])} for p in compiled.places}
    touched = net.touched
    index = {t: i for i, t in enumerate(net.transitions)}

    def of(names) -> frozenset[str]:
        return frozenset().union(*(ts for ts in groups.values() if ts & names))

    small = of(asked)
    for p, changing in changers.items():
        if not any(touched[index[t], p] for t in small):
            small |= of(changing)
    large = small | of(set().union(*changers.values()))
    return [ts for ts in dict.fromkeys((small, large)) if ts]


def timed_invariants(net: Net, groups: dict[str, frozenset[str]], properties, bounds) -> dict:
    """Property name -> its timed answer, for the invariants (AG, and EF read
    as AG not) of `properties` that the modules they read prove alone: the
    start/complete split net (pnc.analysis.timed) of their free projection,
    explored completely, satisfies the invariant, so every timed run of the
    composed net does.  A composed model's invariants are then answered
    without splitting the whole model; the others are left out."""
    from pnc.analysis.formulas import compile_formula
    from pnc.analysis.properties import check_properties
    from pnc.analysis.timed import split_net, timed_split

    answers: dict = {}
    nets: dict = {}
    for prop in properties:
        for transitions in modules_read(net, groups, compile_formula(prop.formula, net)):
            if len(transitions) * 2 > len(net.transitions):
                break  # nothing gained over the composed model itself
            if transitions not in nets:
                nets[transitions] = free_projection(net, transitions, bounds)
            free = nets[transitions]
            if free is None or not set(_names_read(net, prop)) <= set(free.places):
                continue
            timed = split_net(free, timed_split(free, [prop], False) or set()).net
            answer, = check_properties(timed, [prop], max_states=TIMED_PROOF_STATES)
            if answer.value == prop.kind.value(False):
                modules = sorted(m for m, ts in groups.items() if ts and ts <= transitions)
                answers[prop.name] = {"value": answer.value, "source": f"split net of {', '.join(modules)} alone, "
                                      "the places they share free (composition)"}
                break
    return answers
