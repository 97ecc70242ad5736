"""The kinds of arc and their untimed firing rule, declared once.

An arc joins a place p and a transition t and carries a weight w >= 1.  What
it does is its *kind*:

    kind        written    enables t at marking M      when t fires, p loses
    normal      p -> t     M[p] >= w                   w
    inhibitor   p -o t     M[p] <  w                   nothing
    reset       p ->> t    always                      every token it still holds
    (an output arc t -> p is always normal: when t fires, p gains w)

A reset arc has no weight (it is 1).  Firing takes what the input arcs say
kind by kind, in the order of `ARC_RULES` (so a transition with a normal and
a reset arc on p takes w and then the rest: p is empty before the outputs
give theirs), and then every output arc gives its weight.

`ArcKind.READ` (t needs w tokens on p and takes none) is reserved: the
language does not accept it yet.  An engine that meets a kind it does not
implement refuses the net by name (`unsupported_kinds`).

Several arcs of one kind between the same place and transition act as one
arc: normal weights add up, two inhibitor arcs hold only below the smaller
weight, two reset arcs are one (`ArcRule.merge`).

This table is the one statement of the rule.  The engines each derive their
own form of it (numpy batches in `pnc.model.net`, the compiled kernels, the
decision diagrams, the omega arithmetic of coverability, the tables of the
generated controllers), and the tests hold them to `enabled` and `fire`
below on random nets.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence


class ArcKind(enum.Enum):
    """What an arc does; its rule is `ARC_RULES[kind]`."""

    NORMAL = "normal"
    INHIBITOR = "inhibitor"
    RESET = "reset"
    READ = "read"    # reserved


@dataclass(frozen=True)
class ArcRule:
    """The untimed rule of one kind of input arc p -> t of weight w, and what
    follows from it for the code that asks about a kind rather than firing it."""

    kind: ArcKind
    arrow: str                           # how the DSL writes it
    enables: Callable[[int, int], bool]  # (tokens on p before, w) -> does this arc let t fire?
    takes: Callable[[int, int], int]     # (tokens p still holds, w) -> tokens t takes from p when it fires
    merge: Callable[[int, int], int]     # (w of the arcs so far, w of one more) -> the weight of both
    # (enables and takes are also applied to whole numpy rows, so they use only comparisons and arithmetic)
    weighted: bool = True     # False: the arc has no weight (its cell in a matrix is 1)
    takes_tokens: bool = True  # may a firing take tokens from p through this arc?
    linear: bool = True       # what it takes is fixed by the arc (0 or w): then post - pre is the whole change
    picture: tuple[tuple[str, str], ...] = ()  # how the pictures draw it (Graphviz edge attributes)


ARC_RULES: dict[ArcKind, ArcRule] = {
    ArcKind.NORMAL: ArcRule(ArcKind.NORMAL, "->", lambda tokens, w: tokens >= w, lambda tokens, w: w,
                            lambda w, more: w + more),
    ArcKind.INHIBITOR: ArcRule(ArcKind.INHIBITOR, "-o", lambda tokens, w: tokens < w, lambda tokens, w: 0 * w,
                               lambda w, more: min(w, more), takes_tokens=False,
                               picture=(("arrowhead", "odot"), ("style", "dashed"))),
    ArcKind.RESET: ArcRule(ArcKind.RESET, "->>", lambda tokens, w: tokens >= 0,  # always (no marking is negative)
                           lambda tokens, w: tokens,
                           lambda w, more: 1, weighted=False, linear=False,
                           picture=(("arrowhead", "normalnormal"),)),  # a double arrowhead
}

#: the kind of an input arc by its DSL arrow
ARC_KIND_OF_ARROW = {rule.arrow: kind for kind, rule in ARC_RULES.items()}

#: the kinds the front ends accept and every engine of today implements
SUPPORTED_KINDS = frozenset(ARC_RULES)

#: (kind, place index, weight): one input arc of a transition
InputArc = tuple[ArcKind, int, int]


def enabled(marking: Sequence[int], inputs: Iterable[InputArc]) -> bool:
    """Is a transition with these (merged) input arcs enabled at `marking`?"""
    return all(ARC_RULES[kind].enables(marking[place], weight) for kind, place, weight in inputs)


def fire(marking: Sequence[int], inputs: Iterable[InputArc], outputs: Iterable[tuple[int, int]]) -> list[int]:
    """The marking after an enabled transition fires atomically: the input
    arcs take what their rules say, kind by kind in the order of `ARC_RULES`
    (each from what the arcs before it left), then every output arc (place,
    weight) gives its weight."""
    after = list(marking)
    order = list(ARC_RULES)
    for kind, place, weight in sorted(inputs, key=lambda arc: order.index(arc[0])):
        after[place] -= ARC_RULES[kind].takes(after[place], weight)
    for place, weight in outputs:
        after[place] += weight
    return after


def unsupported_kinds(kinds: Iterable[ArcKind], supported: Iterable[ArcKind] = SUPPORTED_KINDS) -> list[str]:
    """The names of the kinds among `kinds` outside `supported`, sorted: what
    an engine names when it refuses a net."""
    return sorted({kind.value for kind in kinds} - {kind.value for kind in supported})
