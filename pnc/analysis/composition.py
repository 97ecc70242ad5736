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
    touched = ((net.pre[own] > 0) | (net.post[own] > 0) | (net.inhibit[own] > 0) | (net.reset[own] > 0)).any(axis=0)
    changed_outside = ((net.incidence[~own] != 0) | (net.reset[~own] > 0)).any(axis=0)
    keep = touched & ~changed_outside
    places = [p for p, k in zip(net.places, keep) if k]
    names = [t for t, o in zip(net.transitions, own) if o]
    return Net.build(f"{net.name}|{'+'.join(sorted(transitions))[:40]}", places, names,
                     net.pre[own][:, keep], net.post[own][:, keep], net.inhibit[own][:, keep], None,
                     net.m0[keep], [s for s, k in zip(net.place_spans, keep) if k],
                     [s for s, o in zip(net.transition_spans, own) if o], net.reset[own][:, keep])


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
