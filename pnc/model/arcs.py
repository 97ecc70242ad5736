"""The kinds of arc and their untimed firing rule, declared once.

An arc joins a place p and a transition t and carries a weight w >= 1.  What
it does is its *kind*:

    kind        written    enables t at marking M      when t fires, p loses
    normal      p -> t     M[p] >= w                   w
    inhibitor   p -o t     M[p] <  w                   nothing
    (an output arc t -> p is always normal: when t fires, p gains w)

`ArcKind.RESET` (t empties p when it fires) and `ArcKind.READ` (t needs w
tokens on p and takes none) are reserved: the language does not accept them
yet, and an engine that meets one refuses it by name (`unsupported_kinds`).

Several arcs of one kind between the same place and transition act as one
arc: normal weights add up, and two inhibitor arcs hold only below the
smaller weight (`ArcRule.merge`).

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
    RESET = "reset"  # reserved
    READ = "read"    # reserved


@dataclass(frozen=True)
class ArcRule:
    """The untimed rule of one kind of input arc p -> t of weight w."""

    kind: ArcKind
    arrow: str                           # how the DSL writes it
    enables: Callable[[int, int], bool]  # (tokens on p, w) -> does this arc let t fire?
    takes: Callable[[int, int], int]     # (tokens on p, w) -> tokens t takes from p when it fires
    merge: Callable[[int, int], int]     # (w of the arcs so far, w of one more) -> the weight of both


ARC_RULES: dict[ArcKind, ArcRule] = {
    ArcKind.NORMAL: ArcRule(ArcKind.NORMAL, "->", lambda tokens, w: tokens >= w, lambda tokens, w: w,
                            lambda w, more: w + more),
    ArcKind.INHIBITOR: ArcRule(ArcKind.INHIBITOR, "-o", lambda tokens, w: tokens < w, lambda tokens, w: 0,
                               lambda w, more: min(w, more)),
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
    """The marking after an enabled transition fires atomically: every input
    arc takes what its rule says (from the marking before the firing), then
    every output arc (place, weight) gives its weight."""
    after = list(marking)
    for kind, place, weight in inputs:
        after[place] -= ARC_RULES[kind].takes(marking[place], weight)
    for place, weight in outputs:
        after[place] += weight
    return after


def unsupported_kinds(kinds: Iterable[ArcKind], supported: Iterable[ArcKind] = SUPPORTED_KINDS) -> list[str]:
    """The names of the kinds among `kinds` outside `supported`, sorted: what
    an engine names when it refuses a net."""
    return sorted({kind.value for kind in kinds} - {kind.value for kind in supported})
