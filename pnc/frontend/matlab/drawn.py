"""Random arrays of a main file: what pnc can draw again when the run starts.

A main file that draws an array before the simulation (`sort(normrnd(mu, sd, [1, n]), 'descend')`,
`colours(randperm(numel(colours)))`) gives GPenSIM numbers pnc cannot reproduce: MATLAB's generator
is not pnc's.  What pnc can keep is the *distribution*: the same kind of draws, as many, sorted or
shuffled alike, made from pnc's seeded stream when the run starts (pnc.model.draws.array_values).
So these functions return a `Drawn` (an Unknown that knows how it was drawn) where the arguments are
known constants, and None where they are not (the caller then says why the value is unknown).
"""

from __future__ import annotations

from pnc.errors import Span
from pnc.frontend.matlab.values import Cell, Drawn, NumArray, Value, is_whole

#: MATLAB's array draws -> (pnc's distribution, the number of parameters before the size)
DISTRIBUTIONS = {"normrnd": ("normrnd", 2), "unifrnd": ("unifrnd", 2), "exprnd": ("exprnd", 1),
                 "rand": ("rand", 0), "randn": ("randn", 0), "randi": ("randi", 1)}
REASON = ("'{name}' draws random numbers before the run: pnc makes them when the run starts only for a "
          "global_info array the processors read")


def _number(value: Value) -> float | None:
    if isinstance(value, NumArray) and len(value.data) == 1:
        value = value.data[0]
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def _size(args: list[Value]) -> int | None:
    """`[1, n]`, `[n, 1]`, `1, n` or `n, 1` (a row or a column): n; None for anything else."""
    dims = [d for a in args for d in (a.data if isinstance(a, NumArray) else (a,))]
    numbers = [_number(d) for d in dims]
    if len(numbers) != 2 or any(n is None or not is_whole(n) or n < 1 for n in numbers) or min(numbers) != 1:
        return None
    return int(max(numbers))


def drawn_array(name: str, args: list[Value], span: Span) -> Drawn | None:
    """`normrnd(mu, sd, [1, n])`, `rand(1, n)`, `randi([lo hi], 1, n)`, `randperm(n)` ... as a Drawn."""
    reason = REASON.format(name=name)
    if name == "randperm" and len(args) == 1:
        n = _number(args[0])
        if n is None or not is_whole(n) or n < 1:
            return None
        return Drawn(reason, span, int(n), (("list", tuple(float(k) for k in range(1, int(n) + 1))), ("shuffle",)))
    if name not in DISTRIBUTIONS:
        return None
    kind, count = DISTRIBUTIONS[name]
    params, size = args[:count], _size(args[count:])
    if size is None or len(params) != count:
        return None
    if name == "randi":
        bounds = params[0].data if isinstance(params[0], NumArray) else (1.0, params[0])
        values = [_number(b) for b in (bounds if len(bounds) == 2 else (1.0, bounds[0]))]
    else:
        values = [_number(p) for p in params]
    if any(v is None for v in values):
        return None
    return Drawn(reason, span, size, (("draw", kind, tuple(values)),))


def drawn_step(name: str, args: list[Value], span: Span) -> Drawn | None:
    """`sort(X)`, `sort(X, 'descend')`, `fliplr(X)` of a drawn X."""
    array = args[0]
    if name == "sort" and len(args) in (1, 2):
        order = str(args[1]).lower() if len(args) == 2 else "ascend"
        if order not in ("ascend", "descend"):
            return None
        steps = (("sort",),) + ((("reverse",),) if order == "descend" else ())
    elif name in ("fliplr", "flipud", "flip") and len(args) == 1:
        steps = (("reverse",),)
    else:
        return None
    return Drawn(array.reason, array.span, array.length, array.stages + steps)


def drawn_selection(base: Value, indices: list[Value], span: Span) -> Drawn | None:
    """`C(randperm(n))`: the n elements of a row C (numbers or strings) in a random order."""
    if len(indices) != 1 or not isinstance(indices[0], Drawn):
        return None
    order = indices[0]
    if order.stages[1:] != (("shuffle",),) or order.stages[0] != ("list", tuple(float(k) for k in
                                                                           range(1, order.length + 1))):
        return None
    if isinstance(base, NumArray):
        items = tuple(float(v) for v in base.data)
    elif isinstance(base, Cell) and all(isinstance(v, str) for v in base.data):
        items = tuple(str(v) for v in base.data)   # plain strings: a Text keeps its span, which copies ill
    else:
        return None
    if len(items) != order.length:
        return None
    return Drawn(order.reason, span, order.length, (("list", tuple(items)), ("shuffle",)))
