"""Warnings about a valid model: things that are allowed but probably wrong."""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING

from pnc.errors import Diagnostic, PncError
from pnc.model import Literal, Model
from pnc.model.arcs import ARC_RULES, ArcKind
from pnc.model.interface import input_places

if TYPE_CHECKING:
    from fractions import Fraction


def model_warnings(model: Model, used_variables: set[str]) -> list[Diagnostic]:
    warnings = _unconnected(model) + _never_enabled(model) + _repeated_arcs(model) + zero_time_warnings(model)
    warnings += _one_way_inout_ports(model)
    for variable in model.variables:
        if variable.name not in used_variables:
            warnings.append(Diagnostic("warning", f"variable '{variable.name}' is never used", variable.span))
    return warnings


def _one_way_inout_ports(model: Model) -> list[Diagnostic]:
    """A port written without a direction is inout; when the module only
    takes from it (or only puts into it) the writer most likely meant `in`
    (`out`): `ports in a, b;` gives `in` to a only (issue 21)."""
    found = []
    for module in model.modules:
        own = {t.name for t in module.transitions}
        for port in (p for p in module.ports if p.unstated):  # GPenSIM's ports have no direction to write
            normal = [a for a in module.arcs if a.kind is ArcKind.NORMAL]
            takes = any(a.source == port.place and a.target in own for a in normal)
            gives = any(a.target == port.place and a.source in own for a in normal)
            if takes != gives:
                meant = "in" if takes else "out"
                found.append(Diagnostic(
                    "warning", f"port '{port.place}' of module {module.name} has no direction, so it is inout, "
                    f"but the module only {'takes from' if takes else 'puts into'} it", port.span,
                    f"write {meant} {port.place} (a direction applies to the one name after it: "
                    f"ports in a, in b;), or inout {port.place} to keep it both ways"))
    return found


def _unconnected(model: Model) -> list[Diagnostic]:
    touched = {a.source for a in model.arcs} | {a.target for a in model.arcs}
    found = [Diagnostic("warning", f"place '{p.name}' is not connected to any transition", p.span)
             for p in model.places if p.name not in touched]
    found += [Diagnostic("warning", f"transition '{t.name}' is not connected to any place", t.span)
              for t in model.transitions if t.name not in touched]
    return found


def _never_enabled(model: Model) -> list[Diagnostic]:
    """A transition with an (untyped) input place that starts empty and that
    no transition ever fills can never fire.  Typed places and `in` ports
    are skipped: their tokens come from outside (pushed commands, a button)."""
    produced = {a.target for a in model.arcs if a.kind is ArcKind.NORMAL}
    initial = {place for place, tokens in model.dynamics.m0 if tokens}
    typed = {p.name for p in model.places if p.token_type} | set(input_places(model))
    places = {p.name for p in model.places}
    warnings, reported = [], set()
    for arc in model.arcs:
        if arc.kind is not ArcKind.NORMAL or arc.target in reported or arc.source not in places:
            continue
        if arc.source in produced or arc.source in initial or arc.source in typed:
            continue
        reported.add(arc.target)
        warnings.append(Diagnostic(
            "warning", f"transition '{arc.target}' can never fire: its input place '{arc.source}' has no "
            "initial tokens and no transition puts tokens into it", arc.span))
    return warnings


def _repeated_arcs(model: Model) -> list[Diagnostic]:
    """The same arc written twice (easy in long GPenSIM triple lists) is
    allowed, but the net then adds the weights (or, for inhibitors, the
    weights must agree, see `check_inhibitor_repeats`): say so, at the second one."""
    first: dict[tuple[str, str, ArcKind], list] = {}
    for arc in model.arcs:
        first.setdefault((arc.source, arc.target, arc.kind), []).append(arc)
    warnings = []
    for (source, target, kind), arcs in first.items():
        if len(arcs) < 2:
            continue
        if kind is ArcKind.INHIBITOR:
            effect = "one applies"  # validate rejects repeated inhibitors whose weights differ
        else:
            effect = f"the weights add up to {sum(a.weight for a in arcs)}"
        name = "inhibitor arc" if kind is ArcKind.INHIBITOR else "arc"
        warnings.append(Diagnostic("warning", f"{name} {source} {ARC_RULES[kind].arrow} {target} is written "
                                   f"{len(arcs)} times; {effect}", arcs[1].span))
    return warnings


def check_inhibitor_repeats(arcs) -> None:
    """Two inhibitor arcs p -o t with different weights: "fewer than 2" and
    "fewer than 3" at once is surely a slip, and which one the author meant
    is not ours to guess."""
    weights: dict[tuple[str, str], object] = {}
    for arc in arcs:
        if arc.kind is not ArcKind.INHIBITOR:
            continue
        earlier = weights.setdefault((arc.source, arc.target), arc)
        if earlier.weight != arc.weight:
            raise PncError([
                Diagnostic("error", f"inhibitor arc {arc.source} -o {arc.target} is written twice with different "
                           f"weights ({earlier.weight} and {arc.weight})", arc.span,
                           "keep one: the transition is enabled while the place holds fewer than w tokens"),
                Diagnostic("note", "first written here", earlier.span)])


# --------------------------------------------------------------------------
# Firing without end at one instant


def zero_time_warnings(model: Model) -> list[Diagnostic]:
    """Every way the model can fire unboundedly often at one instant (the
    run then stops with `end zeno`): a transition with firing time 0 and no
    input place, and a cycle of firing-time-0 transitions that gives back
    every token it takes.

    Structurally, a set of zero-time transitions can repeat without end when
    firing each of them in turn leaves no place with fewer tokens (and no
    inhibiting place with more).  `_repeatable` keeps the largest set whose
    every consumed place is refilled inside it; the warnings name the
    sources of the repetition: each input-less transition, and each cycle.
    Guards are not looked at, so a guard may still stop the firing: the
    warning says "can", not "will"."""
    repeatable = _repeatable(model, {t.name for t in model.transitions if _zero_time(model, t.name)})
    effect = _effects(model)
    feeds = _feeds(model, repeatable, effect)
    warnings = []
    for group in _cycles_and_sources(model, repeatable, feeds, effect):
        warnings.append(_zero_time_warning(model, group, effect))
    return warnings


def _zero_time(model: Model, transition: str) -> bool:
    logic = model.logic_of(transition)
    if logic is not None and logic.firing_time is not None:
        return isinstance(logic.firing_time, Literal) and logic.firing_time.value == 0
    return model.firing_time(transition) == 0


def _effects(model: Model) -> dict[str, dict[str, int]]:
    """transition -> place -> net change of tokens when it fires once."""
    effect: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    transitions = {t.name for t in model.transitions}
    for arc in model.arcs:
        if arc.kind is not ArcKind.NORMAL:
            continue
        if arc.target in transitions:
            effect[arc.target][arc.source] -= arc.weight
        else:
            effect[arc.source][arc.target] += arc.weight
    return effect


def _repeatable(model: Model, candidates: set[str]) -> set[str]:
    """Drop, until nothing changes, every transition that takes tokens from
    a place no remaining transition puts tokens into, or adds tokens to a
    place that inhibits a remaining transition and that none of them drains."""
    effect = _effects(model)
    inhibiting = defaultdict(set)
    for arc in model.arcs:
        if arc.kind is ArcKind.INHIBITOR:
            inhibiting[arc.source].add(arc.target)
    kept = set(candidates)
    while True:
        filled = {p for t in kept for p, n in effect[t].items() if n > 0}
        drained = {p for t in kept for p, n in effect[t].items() if n < 0}
        blocked = {p for p, ts in inhibiting.items() if ts & kept}
        dropped = {t for t in kept if any(n < 0 and p not in filled or n > 0 and p in blocked and p not in drained
                                          for p, n in effect[t].items())}
        if not dropped:
            return kept
        kept -= dropped


def _feeds(model: Model, kept: set[str], effect) -> dict[str, set[str]]:
    """t -> the kept transitions that take from a place t fills."""
    consumers = defaultdict(set)
    for t in kept:
        for place, n in effect[t].items():
            if n < 0:
                consumers[place].add(t)
    return {t: {u for p, n in effect[t].items() if n > 0 for u in consumers[p]} for t in kept}


def _cycles_and_sources(model: Model, kept: set[str], feeds, effect) -> list[list[str]]:
    """The input-less transitions, then each strongly connected set of kept
    transitions that holds a cycle and can repeat, in composition order."""
    order = [t.name for t in model.transitions if t.name in kept]
    position = {t: i for i, t in enumerate(order)}
    groups = [[t] for t in order if not any(n < 0 for n in effect[t].values())]
    for component in _strong_components(order, feeds):
        if len(component) > 1 or component[0] in feeds[component[0]]:
            repeating = _repeating_part(model, component, effect)
            if repeating:
                groups.append(sorted(repeating, key=position.__getitem__))
    return sorted(groups, key=lambda g: position[g[0]])


def _strong_components(nodes: list[str], edges: dict[str, set[str]]) -> list[list[str]]:
    """Kosaraju's two depth-first passes, without recursion (a zero-time
    cycle of a big imported net can be long)."""
    finished, seen = [], set()
    for root in nodes:
        if root in seen:
            continue
        seen.add(root)
        stack = [(root, iter(sorted(edges[root])))]
        while stack:
            node, successors = stack[-1]
            step = next((u for u in successors if u not in seen), None)
            if step is None:
                finished.append(node)
                stack.pop()
            else:
                seen.add(step)
                stack.append((step, iter(sorted(edges[step]))))
    reverse: dict[str, set[str]] = {t: set() for t in nodes}
    for t in nodes:
        for u in edges[t]:
            reverse[u].add(t)
    components, assigned = [], set()
    for root in reversed(finished):
        if root in assigned:
            continue
        component, todo = [], [root]
        assigned.add(root)
        while todo:
            node = todo.pop()
            component.append(node)
            for u in reverse[node] - assigned:
                assigned.add(u)
                todo.append(u)
        components.append(component)
    return components


def _repeating_part(model: Model, group: list[str], effect) -> list[str]:
    """The transitions of `group` that some repetition x >= 0 fires with no
    place losing tokens (C x >= 0) and no inhibiting place gaining any: an
    exact linear program, which the weights need (a -> t * 2 -> b -> u -> a
    is a cycle that halves its tokens each round)."""
    inhibiting = {a.source for a in model.arcs if a.kind is ArcKind.INHIBITOR and a.target in group}
    places = sorted({p for t in group for p in effect[t]})
    if _each_place_feeds_one(group, places, effect, inhibiting):
        return group  # firing each once is a repetition: no LP needed
    if len(group) > MAX_LP_TRANSITIONS:
        return group  # too big to decide exactly here: warn, as "can"
    rows = [[-effect[t].get(p, 0) for t in group] for p in places]
    rows += [[effect[t].get(p, 0) for t in group] for p in places if p in inhibiting]
    rows += [[int(i == j) for j in range(len(group))] for i in range(len(group))]  # x <= 1
    bounds = [0] * (len(rows) - len(group)) + [1] * len(group)
    best = _maximise([1] * len(group), rows, bounds)
    return [t for t, x in zip(group, best) if x > 0]


#: the largest zero-time group decided by the exact linear program
MAX_LP_TRANSITIONS = 40


def _each_place_feeds_one(group: list[str], places: list[str], effect, inhibiting: set[str]) -> bool:
    """Unit weights, and each place is drained by at most one transition of
    the group (a state machine's cycle): then C . (1, ..., 1) >= 0, since
    every drained place has a producer (`_repeatable`)."""
    if inhibiting & set(places):
        return False
    drains: dict[str, int] = defaultdict(int)
    for t in group:
        for place, n in effect[t].items():
            if abs(n) > 1:
                return False
            drains[place] += n < 0
    return all(count <= 1 for count in drains.values())


def _maximise(objective: list[int], rows: list[list[int]], bounds: list[int]) -> list[Fraction]:
    """max objective . x subject to rows . x <= bounds, x >= 0, for bounds >= 0
    (so x = 0 is a vertex to start from): the simplex method over exact
    fractions with Bland's rule, which cannot cycle.  Tiny problems only."""
    from fractions import Fraction  # here: fractions (and decimal) cost every `pnc check` some 3 ms

    n, m = len(objective), len(rows)
    table = [[Fraction(v) for v in row] + [Fraction(int(i == k)) for k in range(m)] + [Fraction(b)]
             for i, (row, b) in enumerate(zip(rows, bounds))]
    cost = [Fraction(-v) for v in objective] + [Fraction(0)] * (m + 1)
    basis = list(range(n, n + m))
    while True:
        entering = next((j for j in range(n + m) if cost[j] < 0), None)
        if entering is None:
            break
        ratios = [(table[i][-1] / table[i][entering], basis[i], i) for i in range(m) if table[i][entering] > 0]
        if not ratios:  # unbounded; cannot happen while x <= 1 caps every column
            break
        _, _, leaving = min(ratios)
        pivot = table[leaving][entering]
        table[leaving] = [v / pivot for v in table[leaving]]
        for i in range(m):
            if i != leaving and table[i][entering]:
                factor = table[i][entering]
                table[i] = [a - factor * b for a, b in zip(table[i], table[leaving])]
        factor = cost[entering]
        cost = [a - factor * b for a, b in zip(cost, table[leaving])]
        basis[leaving] = entering
    solution = [Fraction(0)] * n
    for i, column in enumerate(basis):
        if column < n:
            solution[column] = table[i][-1]
    return solution


def _zero_time_warning(model: Model, group: list[str], effect) -> Diagnostic:
    first = model.transition(group[0])
    if len(group) == 1 and not any(n < 0 for n in effect[group[0]].values()):
        inputs = sorted({a.source for a in model.arcs if a.target == group[0] and a.kind is ArcKind.NORMAL})
        if inputs:  # a self-loop: what it takes, it gives back at once
            return Diagnostic(
                "warning", f"transition '{group[0]}' has firing time 0 and gives back every token it takes (from "
                f"{', '.join(repr(p) for p in inputs)}): it can fire without end at one instant (a run then stops "
                "with 'zeno')", first.span,
                "give it a firing time above 0, or let it use up a token it does not give back")
        return Diagnostic(
            "warning", f"transition '{group[0]}' has no input place and firing time 0: it can fire without end at "
            "one instant (a run then stops with 'zeno')", first.span,
            "give it an input place, or a firing time above 0 (it fires once per firing time)")
    names = ", ".join(f"'{t}'" for t in group[:8]) + (f", ... ({len(group)} in all)" if len(group) > 8 else "")
    return Diagnostic(
        "warning", f"zero-time cycle: {names} have firing time 0 and give back every token they take, so they "
        "can fire without end at one instant (a run then stops with 'zeno')", first.span,
        "give one of them a firing time above 0, or let the cycle use up a token it does not give back")
