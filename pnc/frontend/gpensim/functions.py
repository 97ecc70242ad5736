"""The functions a processor file may call, as the symbolic executor runs them.

GPenSIM's (`ntokens`, `current_time`, `timesfired`, `get_trans`, `tokenAny`,
`requestSR`, `release`) and MATLAB's (`strcmp`, `ismember`, `and`/`or`/`not`,
`abs`/`min`/`max`/`mod`).  Each takes the executor (pnc.frontend.gpensim.
symbolic), the evaluated arguments, the call's span and the path, and returns
a `Const` or a `Sym`.
"""

from __future__ import annotations

from pnc.errors import Span
from pnc.frontend.gpensim.paths import (
    TEXT, ArrayView, ColourItem, Const, NumberText, Omission, Path, Selection, Sym, TokenColours, TokenIds,
    Untranslatable, array_length, numeric_type,
)
from pnc.frontend.matlab.builtins import FUNCTIONS, OUTPUT
from pnc.frontend.matlab.values import Cell, EvalError, NumArray, describe, format_number, is_whole
from pnc.model import INT, Binary, Call, Conditional, Expr, Literal, Name, Now, TokenCount

FUNCTION_OPERATORS = {"ge": ">=", "gt": ">", "le": "<=", "lt": "<", "eq": "==", "ne": "!=",
                      "plus": "+", "minus": "-", "times": "*", "mtimes": "*"}
RESOURCE_FUNCTIONS = ("requestAR", "requestGR", "requestWR", "requestWA")
COLOUR_FUNCTIONS = ("tokenAnyColor", "tokenAllColor", "tokenEXColor", "tokenColorless", "tokenWOAnyColor",
                    "tokenWOAllColor", "tokenWOEXColor", "get_color", "tokenArrivedBetween", "tokenCheap",
                    "tokenExpensive", "tokenCostBetween")
OUTPUT_FUNCTIONS = OUTPUT | {"markings_string", "sprintf", "num2str", "int2str", "disp", "fprintf"}


def place_argument(executor, args: list, span: Span, what: str) -> str:
    if not args or not isinstance(args[0], Const) or not isinstance(args[0].value, str):
        raise Untranslatable(f"{what} needs a place name", span)
    place = str(args[0].value)
    if place not in executor.c.places:
        raise Untranslatable(f"'{place}' is not a place of the model", span)
    return place


def ntokens(executor, args: list, span: Span, path: Path):
    place = place_argument(executor, args, span, "ntokens")
    count = TokenCount(place, span=span)
    weight = executor.c.inputs.get(place, 0) if executor.phase == "pre" else 0
    after = Binary("+", count, Literal(weight, span=span, type=INT), span=span) if weight else count
    return Sym("int", count, after, after)


def current_time(executor, args: list, span: Span, path: Path):
    return Sym.same("fixed", Now(span=span))


def timesfired(executor, args: list, span: Span, path: Path):
    if not args or not isinstance(args[0], Const) or not isinstance(args[0].value, str):
        raise Untranslatable("timesfired needs a transition name", span)
    return Sym.same("int", Name(executor.counter(str(args[0].value), span), span=span))


def get_trans(executor, args: list, span: Span, path: Path):
    if not args or not isinstance(args[0], Const) or not isinstance(args[0].value, str):
        raise Untranslatable("get_trans needs a transition name", span)
    return Const(("transition", str(args[0].value)))


def get_place(executor, args: list, span: Span, path: Path):
    """`get_place('p')`: GPenSIM's place record; pnc reads its `.tokens` (ntokens)."""
    return Const(("place", place_argument(executor, args, span, "get_place")))


#: the largest count a GPenSIM function may ask for: pnc's token counts are 64-bit
MAX_COUNT = 2 ** 62


def _whole(value, span: Span, what: str, least: int = 0) -> int:
    """A count a function was given (`requestSR({'R', n})`, `tokenAny('p', n)`), checked: Inf,
    NaN, 2.5 or a string is a located error, not a crash in `int()`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not is_whole(value) \
            or not least <= value <= MAX_COUNT:
        raise Untranslatable(f"{what} is {describe(value)}: expected a whole number from {least} to 2^62", span)
    return int(value)


def strncmp(executor, args: list, span: Span, path: Path, fold: bool = False):
    """`strncmp(a, b, n)`: the first n characters equal.  On a string-valued variable (an enum of
    the strings it takes): true for each member that begins so."""
    if len(args) != 3:
        raise Untranslatable("strncmp takes two strings and a length", span)
    a, b, n = args
    length = _whole(executor.constant(n, span, "strncmp's length"), span, "strncmp's length")

    def head(text: str) -> str:
        return (text.lower() if fold else text)[:length]

    if isinstance(a, Const) and isinstance(b, Const):
        return Const(isinstance(a.value, str) and isinstance(b.value, str) and len(a.value) >= length and
                     len(b.value) >= length and head(a.value) == head(b.value))
    if isinstance(b, (Sym, ColourItem)):
        a, b = b, a
    a = _as_text(executor, a, span)
    if not (isinstance(a, Sym) and a.type.startswith("enum:") and isinstance(b, Const) and isinstance(b.value, str)):
        raise Untranslatable("strncmp on run-time values pnc does not hold as strings", span)
    if len(b.value) < length:
        return Const(False)
    members = [m for m in executor.c.enums.get(a.type[5:], ()) if len(m) >= length and head(m) == head(b.value)]
    return executor.any_of([executor.equals(a, Const(m), span) for m in members], span)


def _as_text(executor, value, span: Span):
    """A token's colour read back (colors{k}) as the string it holds, where pnc holds strings there."""
    if isinstance(value, ColourItem):
        if executor.c.slot_types.get(value.index, TEXT) != TEXT:
            raise Untranslatable(f"colour {value.index} compared as a string where pnc holds numbers", span)
        return executor.slot_sym(value, TEXT)
    return value


def token_any(executor, args: list, span: Span, path: Path, name: str = "tokenAny"):
    """`tokenAny('p', n)` (and the oldest/newest selections `tokenArrivedEarly/Late`, which on
    uncoloured tokens pick as many): token ids, non-zero when p holds n tokens.  As a number: 1 if
    so, else 0 (the ids themselves matter only with colours); a start that fired had them."""
    place = place_argument(executor, args, span, "tokenAny")
    wanted = _whole(executor.constant(args[1], span, "the number of tokens"), span, "the number of tokens") \
        if len(args) > 1 else 1
    path.picks[place] = name if wanted == 1 else "several"
    available = Binary(">=", TokenCount(place, span=span), Literal(wanted, span=span, type=INT), span=span)
    one = Literal(1, span=span, type=INT)
    return Sym("int", Conditional(available, one, Literal(0, span=span, type=INT), span=span), one, one)


def tokens_available(executor, args: list, span: Span, path: Path):
    """The second output of `[ids, n] = tokenAny('p', k)` (and tokenArrivedEarly/Late): how many
    of the k tokens wanted p holds, min(ntokens('p'), k)."""
    wanted = _whole(executor.constant(args[1], span, "the number of tokens"), span, "the number of tokens") \
        if len(args) > 1 else 1
    count = ntokens(executor, args[:1], span, path)
    k = Literal(wanted, span=span, type=INT)
    return count.map("int", lambda x: Conditional(Binary(">=", x, k, span=span), k, x, span=span))


#: functions whose second output pnc translates: [first, second] = f(...)
SECOND_OUTPUTS = {"tokenAny": tokens_available, "tokenArrivedEarly": tokens_available,
                  "tokenArrivedLate": tokens_available}


def token_ids(executor, args: list, span: Span, path: Path):
    """`tokIDs('p')`: the ids of p's tokens; pnc knows their number (`isempty`, `length`, `numel`)."""
    return TokenIds(place_argument(executor, args, span, "tokIDs"), span)


COLOUR_SELECTORS = ("tokenAnyColor", "tokenAllColor", "tokenEXColor", "tokenWOAnyColor", "tokenWOAllColor",
                    "tokenWOEXColor", "tokenColorless")


def colour_selector(name: str):
    """`tokenAnyColor('p', 1, {'red', ...})` and its kin: the oldest token of p with any / all /
    exactly / none of ... the colours, as pnc's `select` (FIFO: the oldest first).  A select that
    finds nothing keeps the transition from starting, so the ids read as found (1): the processor
    must fire only with the token it asked for, and hand it to transition.selected_tokens."""
    def handler(executor, args, span, path):
        place = place_argument(executor, args, span, name)
        if place not in executor.c.inputs:
            raise Untranslatable(f"{name} on '{place}', which is not an input place of "
                                 f"'{executor.c.transition}'", span)
        if executor.phase != "pre":
            raise Untranslatable(f"{name} outside a pre-processor", span)
        wanted = executor.constant(args[1], span, "the number of tokens") if len(args) > 1 else 1.0
        if wanted != 1:  # a cell or a string too (found by bench/fuzz.py: {'x'} crashed the message)
            count = format_number(wanted) if isinstance(wanted, (int, float)) else describe(wanted)
            raise Untranslatable(f"{name} for {count} tokens (pnc translates a selection of one token)", span)
        colours: tuple[str, ...] = ()
        if name != "tokenColorless":
            value = executor.constant(args[2], span, "the colours") if len(args) > 2 else None
            items = list(value.data) if isinstance(value, Cell) else [value]
            if not items or not all(isinstance(c, str) for c in items):
                raise Untranslatable(f"{name} needs its colours as strings", span)
            colours = tuple(str(c) for c in items)
        if any(s.place == place for s in path.selections):
            raise Untranslatable(f"a second selection from '{place}'", span)
        path.selections.append(Selection(f"tok{len(path.selections) + 1}", place, name, colours, span))
        return Const(1.0)
    return handler


#: the token picks whose token is the oldest of the place: pnc's `select` without `where`
OLDEST_PICKS = ("tokenAny", "tokenArrivedEarly")


def get_color(executor, args: list, span: Span, path: Path):
    """`get_color('p', tokID)`: the colours of the token a selection found in p (a colour selector's,
    or the oldest token `tokenAny`/`tokenArrivedEarly('p', 1)` picked, which becomes a `select`
    without `where`).  What pnc translates of it: handing the colours on (`new_color = colors`)."""
    place = place_argument(executor, args, span, "get_color")
    found = next((s for s in path.selections if s.place == place), None)
    if found is None:
        if path.picks.get(place) not in OLDEST_PICKS or executor.phase != "pre":
            raise Untranslatable("'get_color' of a token no selection of one token found in "
                                 f"'{place}' (pnc reads the colours of a colour selector's token, or of the "
                                 "oldest token tokenAny/tokenArrivedEarly picks)", span)
        if place not in executor.c.inputs:
            raise Untranslatable(f"'get_color' on '{place}', which is not an input place of "
                                 f"'{executor.c.transition}'", span)
        found = Selection(f"tok{len(path.selections) + 1}", place, "tokenAny", (), span)
        path.selections.append(found)
    return TokenColours(found.var, place, span)


def size_of(name: str):
    def handler(executor, args, span, path):
        if len(args) == 1 and isinstance(args[0], ArrayView):   # a global_info array processors shorten
            length = array_length(args[0], span)
            if name == "isempty":
                return length.map("bool", lambda n: Binary("<=", n, Literal(0, span=span, type=INT), span=span))
            return length
        if args and isinstance(args[0], TokenIds):
            count = TokenCount(args[0].place, span=span)
            if name == "isempty":
                return Sym.same("bool", Binary("==", count, Literal(0, span=span, type=INT), span=span))
            return Sym.same("int", count)
        if all(isinstance(a, Const) for a in args):
            return Const(FUNCTIONS[name]([a.value for a in args], span))
        raise Untranslatable(f"'{name}' of a run-time value", span)
    return handler


def request_sr(executor, args: list, span: Span, path: Path):
    if executor.phase != "pre":
        raise Untranslatable("requestSR outside a pre-processor", span)
    wanted = executor.constant(args[0] if args else Const(Cell(0, 0, ())), span, "requestSR's resources")
    items = list(wanted.data) if isinstance(wanted, Cell) else []
    if len(items) % 2 or not items:
        raise Untranslatable("requestSR takes {'resource', instances, ...}", span)
    for i in range(0, len(items), 2):
        resource, count = items[i], items[i + 1]
        if not isinstance(resource, str) or resource not in executor.c.resources:
            raise Untranslatable(f"'{resource}' is not a resource of dyn.re", span)
        path.acquired.append((str(resource), _whole(count, span, f"requestSR's instances of '{resource}'", 1), span))
    # granted: the start takes the instances from the resource's place, so whenever the
    # transition can start, they are there (checked by the caller on every path that fires)
    return Const(True)


def request(executor, args: list, span: Span, path: Path):
    """GPenSIM v10's `request({'R', n, ...})` reserves like requestSR (resource_request_one_res)."""
    if len(args) != 1:
        raise Untranslatable("request with other than one argument: GPenSIM 10 stops here ('request: function "
                             "called with too many inputs'); its request takes only the {'resource', instances} "
                             "list (request(transition.name, {...}) is an older GPenSIM's form)", span)
    return request_sr(executor, args, span, path)


def release(executor, args: list, span: Span, path: Path):
    """`release()` / `release('tY')`: the resources this transition (or tY) took go back.  In a
    post-processor: an arc back, at the completion.  In a pre-processor GPenSIM gives them back when
    the pre-processor runs; pnc's arcs give tokens at a completion, so they come back when this
    transition completes, one firing time later than in GPenSIM (named, as an approximation)."""
    owner = executor.c.transition
    if args:
        if not isinstance(args[0], Const) or not isinstance(args[0].value, str):
            raise Untranslatable("release takes a transition name", span)
        owner = str(args[0].value)
        if owner not in executor.c.transitions:
            raise Untranslatable(f"release('{owner}'): '{owner}' is not a transition", span)
    if executor.phase == "pre":
        transition = executor.c.transition
        key = (transition, span.file, span.line, span.column)
        executor.c.omitted.setdefault(key, Omission(
            transition, span, "release in a pre-processor",
            f"pnc gives the resources back when '{transition}' completes, GPenSIM as soon as its pre-processor "
            "runs: another transition waiting for them starts up to one firing time later than in GPenSIM",
            kept=True))
    path.released.append((owner, span))
    return Const(NumArray(0, 0, ()))


def strcmp(executor, args: list, span: Span, path: Path, fold: bool = False):
    if len(args) != 2:
        raise Untranslatable("strcmp takes two arguments", span)
    a, b = args
    if isinstance(a, Const) and isinstance(b, Const):
        if isinstance(a.value, Cell) or isinstance(b.value, Cell):
            return Const(FUNCTIONS["strcmpi" if fold else "strcmp"]([a.value, b.value], span))
        same = isinstance(a.value, str) and isinstance(b.value, str) and \
            (a.value.lower() == b.value.lower() if fold else a.value == b.value)
        return Const(same)
    if fold:   # strcmpi on a string held at run time: each of its strings that equals, case folded
        if isinstance(b, (Sym, ColourItem)):
            a, b = b, a
        a = _as_text(executor, a, span)
        if isinstance(a, Sym) and a.type.startswith("enum:") and isinstance(b, Const) and isinstance(b.value, str):
            members = [m for m in executor.c.enums.get(a.type[5:], ()) if m.lower() == str(b.value).lower()]
            return executor.any_of([executor.equals(a, Const(m), span) for m in members], span)
    return executor.equals(a, b, span)


def ismember(executor, args: list, span: Span, path: Path):
    if len(args) != 2:
        raise Untranslatable("ismember takes two arguments", span)
    item, pool = args
    pool_value = executor.constant(pool, span, "ismember's set")
    options = pool_value.data if isinstance(pool_value, (Cell, NumArray)) else (pool_value,)
    return executor.any_of([executor.equals(item, Const(o), span) for o in options], span)


def floored_mod(executor, a: Sym, b: Sym, span: Span) -> Sym:
    """MATLAB's mod takes the divisor's sign; pnc's `mod` the dividend's: ((a mod b) + b) mod b."""
    kind = numeric_type(a.type, b.type)

    def build(x: Expr, y: Expr) -> Expr:
        inner = Binary("+", Binary("mod", x, y, span=span), y, span=span)
        return Binary("mod", inner, y, span=span)
    return a.join(b, kind, build)


def _logical(op: str):
    def handler(executor, args, span, path):
        if len(args) < (1 if op == "not" else 2):  # `and` / `or` / `not` called with too few operands
            raise Untranslatable(f"'{op}' needs {'an operand' if op == 'not' else 'two operands'}", span)
        if op == "not":
            return executor.unary("~", args[0], span)
        result = executor.truth(args[0], span)
        for other in args[1:]:
            result = executor.combine_logic(op, result, executor.truth(other, span), span)
        return result
    return handler


def _numeric(name: str):
    def handler(executor, args, span, path):
        if all(isinstance(a, Const) for a in args):
            return Const(FUNCTIONS[name]([a.value for a in args], span))
        syms = [executor.lift(a, span) for a in args]
        if name == "abs" and len(syms) == 1:
            return syms[0].map(syms[0].type, lambda e: Call("abs", (e,), span=span))
        if name in ("min", "max") and len(syms) == 2:
            kind = numeric_type(syms[0].type, syms[1].type)
            return syms[0].join(syms[1], kind, lambda x, y: Call(name, (x, y), span=span))
        if name == "mod" and len(syms) == 2 and isinstance(args[1], Const):
            return floored_mod(executor, syms[0], syms[1], span)
        raise Untranslatable(f"'{name}' of run-time values", span)
    return handler


def num2str(executor, args: list, span: Span, path: Path):
    """`num2str(x)`: a run-time number's text, as a colour holds it (pnc keeps the number)."""
    if args and all(isinstance(a, Const) for a in args):
        return _folded("num2str", args, span)
    if len(args) == 1 and isinstance(args[0], ColourItem):
        return args[0]   # the text of a colour is itself
    if len(args) == 1 and isinstance(args[0], Sym) and args[0].type in ("int", "fixed"):
        return NumberText(args[0])
    raise Untranslatable("'num2str' of a run-time value that is not a number (pnc writes numbers into token "
                         "colours)", span)


def _folded(name: str, args: list, span: Span) -> Const:
    try:
        return Const(FUNCTIONS[name]([a.value for a in args], span))
    except EvalError as problem:
        raise Untranslatable(problem.reason, problem.span) from None
    except (ValueError, OverflowError):   # num2str(NaN), num2str(Inf): MATLAB's texts, no pnc value
        raise Untranslatable(f"'{name}' of {describe(args[0].value)}", span) from None


def str2num(executor, args: list, span: Span, path: Path):
    """`str2num(colors{k})`, `str2double(...)`: the number a token's colour holds."""
    if len(args) == 1 and isinstance(args[0], Const):
        return _folded("str2double", args, span)
    if len(args) == 1 and isinstance(args[0], NumberText):
        return args[0].sym
    if len(args) == 1 and isinstance(args[0], ColourItem):
        return executor.slot_sym(args[0], "number")
    raise Untranslatable("'str2num' of a run-time value that is not a token's colour", span)


CALLS = {
    "num2str": num2str, "str2num": str2num, "str2double": str2num,
    "ntokens": ntokens, "current_time": current_time, "timesfired": timesfired,
    "get_trans": get_trans,
    **{name: (lambda n: lambda executor, args, span, path: token_any(executor, args, span, path, n))(name)
       for name in ("tokenAny", "tokenArrivedEarly", "tokenArrivedLate")},
    "tokIDs": token_ids, "requestSR": request_sr, "request": request,
    **{name: size_of(name) for name in ("isempty", "length", "numel")},
    "release": release, "strcmp": strcmp, "get_color": get_color, "get_place": get_place, "strncmp": strncmp,
    "strncmpi": lambda executor, args, span, path: strncmp(executor, args, span, path, fold=True),
    "strcmpi": lambda executor, args, span, path: strcmp(executor, args, span, path, fold=True),
    "isequal": lambda executor, args, span, path: executor.equals(args[0], args[1], span),
    "ismember": ismember,
    "and": _logical("and"), "or": _logical("or"), "not": _logical("not"),
    "true": lambda executor, args, span, path: Const(True), "false": lambda executor, args, span, path: Const(False),
    **{name: _numeric(name) for name in ("abs", "min", "max", "mod")},
    **{name: colour_selector(name) for name in COLOUR_SELECTORS},
}
