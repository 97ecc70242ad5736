"""Random draws: the seeded, counter-based stream and its distributions.

This is the reference for docs/semantics.md, "Random draws"; the Python
runtime (pnc/runtime/engine.py) and the C engine (pnc/runtime/pnc_engine.c)
implement the same integer arithmetic and must agree with it bit for bit.

A draw is not the next number of a sequential generator: it is a pure
function of the run's seed, the transition drawing (its index, the stream),
how many times that transition has started (the counter: the firing the draw
belongs to), the draw's site in the transition's logic (its number in the
order written) and, for a distribution that needs several words, the word's
number.  So the value drawn does not depend on the order in which any
execution evaluates anything, only on which firing draws it.

Every distribution is computed from 64-bit words with integers only (no
floating point: the same values on an AVR as on a PC), on raw values (ints
as they are, fixed-point values scaled by 10**precision):

- randi(lo, hi): lo + w mod (hi - lo + 1), an int in [lo, hi];
- unifrnd(a, b): the same on the raw fixed values: a grid point of [a, b],
  both ends included (one tick apart);
- rand(): w mod scale: [0, 1) on the grid of the precision (P(rand() < p) is p exactly);
- normrnd(mu, sigma), randn() = normrnd(0, 1): Irwin-Hall, twelve 16-bit
  uniforms u_i (the four quarters of three words): mu + trunc(sigma * (sum
  u_i - 393210) / 65535), which has mean mu and standard deviation 1.000015 sigma,
  and lies within mu +- 6 sigma;
- exprnd(mu): -mu ln(U), U = (w >> 11 + 1) / 2**53 in (0, 1], with ln from an
  integer log2 (32 fraction bits by repeated squaring) times ln 2 in Q32:
  floor(mu * E / 2**32), E = floor(L * LN2_Q32 / 2**32), L = -log2(U) in Q32;
  at most 36.74 mu.
"""

from __future__ import annotations

from typing import Callable

from pnc.model import EnumValue
from pnc.model.evaluate import RunError, checked, trunc_div

MASK = 2 ** 64 - 1
GOLDEN = 0x9E3779B97F4A7C15
LN2_Q32 = 2977044471          # floor(ln 2 * 2**32)
IRWIN_HALL_CENTRE = 6 * 65535  # the sum of twelve 16-bit uniforms has mean 12 * 65535 / 2
BAD_PARAMETER = "bad random parameter"

#: distribution -> (number of arguments, result kind: "int" or "fixed")
DISTRIBUTIONS = {"randi": (2, "int"), "unifrnd": (2, "fixed"), "rand": (0, "fixed"),
                 "randn": (0, "fixed"), "normrnd": (2, "fixed"), "exprnd": (1, "fixed")}


def mix64(z: int) -> int:
    """SplitMix64's finaliser: a bijection of 64-bit words."""
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def word(seed: int, stream: int, counter: int, moment: int, site: int, j: int) -> int:
    """The j-th 64-bit word of draw `site` of firing `counter` of transition `stream`; `moment`: 0 in a
    firing, 1 + the instant (pnc's rules, in ticks) or the loop (GPenSIM's) in a guard."""
    z = seed & MASK
    for w in (stream, counter, moment, site, j):
        z = mix64((z + GOLDEN * (w + 1)) & MASK)
    return z


def mul_q32(a: int, b: int) -> int:
    """floor(a * b / 2**32) of two non-negative values; outside int64 is an overflow."""
    return checked((a * b) >> 32)


def neg_log2_q32(u: int) -> int:
    """-log2(u / 2**53) in Q32 (32 fraction bits, truncated) for u in [1, 2**53]."""
    k = u.bit_length() - 1
    x = u << (31 - k) if k <= 31 else u >> (k - 31)   # u / 2**k in Q31: [2**31, 2**32)
    fraction = 0
    for _ in range(32):
        x = (x * x) >> 31
        fraction <<= 1
        if x >= 2 ** 32:
            x >>= 1
            fraction |= 1
    return (53 << 32) - ((k << 32) + fraction)


def draw(kind: str, args: list[int], scale: int, word_of: Callable[[int], int]) -> int:
    """The raw value of distribution `kind` on raw `args`; `word_of(j)` is the draw's j-th word."""
    if kind in ("randi", "unifrnd"):
        lo, hi = args
        if lo > hi:
            raise RunError(BAD_PARAMETER)
        return lo + word_of(0) % (checked(hi - lo) + 1)
    if kind == "rand":
        return word_of(0) % scale
    if kind in ("normrnd", "randn"):
        mu, sigma = args if kind == "normrnd" else (0, scale)
        if sigma < 0:
            raise RunError(BAD_PARAMETER)
        total = sum((word_of(j) >> (16 * q)) & 0xFFFF for j in range(3) for q in range(4))
        return checked(mu + trunc_div(checked(sigma * (total - IRWIN_HALL_CENTRE)), 65535))
    if kind == "exprnd":
        (mu,) = args
        if mu < 0:
            raise RunError(BAD_PARAMETER)
        e = mul_q32(neg_log2_q32((word_of(0) >> 11) + 1), LN2_Q32)
        return mul_q32(mu, e)
    raise AssertionError(f"unknown distribution {kind!r}")


def draw_interval(kind: str, args: list[tuple[int, int]], scale: int) -> tuple[int, int]:
    """Every raw value `draw` can return for arguments within `args` (intervals); what an
    analysis takes as the free choice of a draw."""
    if kind in ("randi", "unifrnd"):
        return args[0][0], args[1][1]
    if kind == "rand":
        return 0, scale - 1
    if kind in ("normrnd", "randn"):
        (mu_lo, mu_hi), (_, sigma_hi) = args if kind == "normrnd" else ((0, 0), (scale, scale))
        spread = 6 * max(sigma_hi, 0)
        return mu_lo - spread, mu_hi + spread
    (_, mu_hi), = args
    return 0, mul_q32(max(mu_hi, 0), mul_q32(53 << 32, LN2_Q32)) if mu_hi < 2 ** 56 else 2 ** 63 - 1


# ---- arrays made when the run starts (docs/semantics.md, "Random draws") ----
#: the stream of the arrays' draws: no transition has this index
ARRAY_STREAM = 2 ** 32 - 1


def array_word(seed: int, array: int, element: int, stage: int, j: int) -> int:
    """The j-th word of the draw of `element` (0-based) at `stage` (0: the elements' own draws, k: the
    k-th sort/reverse/shuffle) of array number `array` (its place in the model's arrays)."""
    return word(seed, ARRAY_STREAM, array, element, stage, j)


def array_values(stages: tuple[tuple, ...], length: int, scale: int,
                 word_of: Callable[[int, int, int], int]) -> list[int]:
    """The raw values of an array: `stages` from the innermost out, ("list", values) or ("draw", kind,
    args) first, then ("sort",), ("reverse",), ("shuffle",); `word_of(element, stage, j)` its words.
    A shuffle is Fisher-Yates from the end: element i swaps with w mod (i + 1), w its word."""
    base = stages[0]
    if base[0] == "list":
        values = list(base[1])
    else:
        values = [draw(base[1], list(base[2]), scale, lambda j, i=i: word_of(i, 0, j)) for i in range(length)]
    for stage, (op, *_) in enumerate(stages[1:], start=1):
        if op == "sort":
            values.sort()
        elif op == "reverse":
            values.reverse()
        else:
            for i in range(length - 1, 0, -1):
                j = word_of(i, stage, 0) % (i + 1)
                values[i], values[j] = values[j], values[i]
    return values


def array_interval(stages: tuple[tuple, ...], scale: int) -> tuple[int, int]:
    """Every raw value an array made by `stages` can hold (sorting and shuffling keep the values)."""
    base = stages[0]
    if base[0] == "list":
        return (min(base[1]), max(base[1])) if base[1] else (0, 0)
    return draw_interval(base[1], [(a, a) for a in base[2]], scale)


def model_arrays(model, seed: int) -> dict[str, tuple]:
    """Every array of `model` (a pnc.model.Model) as the run with `seed` makes it: name -> its values
    (ints, scaled fixed values, bools, EnumValues)."""
    scale = model.tick_scale()
    made = {}
    for number, array in enumerate(model.arrays):
        raw = array_values(array.source.stages(), array.length, scale,
                           lambda i, stage, j, n=number: array_word(seed, n, i, stage, j))
        if array.type.kind == "enum":
            members = model.enum(array.type.name).members
            made[array.name] = tuple(EnumValue(array.type.name, members[v]) for v in raw)
        elif array.type.kind == "bool":
            made[array.name] = tuple(bool(v) for v in raw)
        else:
            made[array.name] = tuple(raw)
    return made
