"""The MATLAB functions the import-time interpreter knows.

Each takes the evaluated arguments and the call's span and returns a value.
`RANDOM` functions raise EvalError (pnc runs a model deterministically, so a
random number is not a constant); `OUTPUT` functions (printing, plotting,
GPenSIM's report printers) do nothing: they cannot change the model.
"""

from __future__ import annotations

import math
import re

from pnc.errors import Span
from pnc.frontend.matlab import arrays
from pnc.frontend.matlab.values import (
    Cell, EvalError, MapValue, NumArray, Struct, Unknown, Value, describe, elements, format_number, is_numeric, numel,
    scalar, check_elements,
)

RANDOM = frozenset({"rand", "randi", "randn", "randperm", "unifrnd", "normrnd", "exprnd", "poissrnd", "binornd",
                    "randomgen", "random", "rng", "randsample", "datasample"})

OUTPUT = frozenset({
    "disp", "display", "fprintf", "printf", "clc", "close", "figure", "plot", "hold", "grid", "xlabel", "ylabel",
    "zlabel", "title", "legend", "axis", "subplot", "drawnow", "pause", "format", "warning", "beep", "more",
    "diary", "tic", "toc", "gpensim_ver", "plotp", "plotGC", "prnss", "prnstate", "prnschedule", "prnfinalcolors",
    "prncolormap", "prnsys", "prnerrormsg", "print_statespace", "cotree", "plotTime", "dispBoxText", "box",
    "set", "bar", "stairs", "scatter", "histogram", "hist", "pie", "text", "annotation", "colorbar", "view",
    "colormap", "xlim", "ylim", "clf", "savefig", "saveas", "print", "movegui", "shg", "commandwindow",
    "assert", "keyboard", "dbstop", "profile", "occupancy", "extractp", "extractt", "plot_gpensim",
    "waitbar", "msgbox", "uiwait",
})


def _num(value: Value, span: Span, what: str = "the argument") -> float:
    return scalar(value, what, span)


def _map_numbers(function, value: Value, span: Span) -> Value:
    if isinstance(value, NumArray):
        return NumArray(value.rows, value.cols, tuple(function(v) for v in value.data))
    return function(_num(value, span))


def _round_half_away(x: float) -> float:
    return float(math.floor(abs(x) + 0.5)) * (1.0 if x >= 0 else -1.0)


def _mod(a: float, b: float) -> float:
    return a if b == 0 else a - math.floor(a / b) * b


def _rem(a: float, b: float) -> float:
    return a if b == 0 else a - math.trunc(a / b) * b


def _min_max(pick, args: list[Value], span: Span) -> Value:
    if len(args) == 1:
        values = [_num(v, span) for v in elements(args[0])]
        if not values:
            return NumArray(0, 0, ())
        return pick(values)
    if len(args) >= 2:
        return pick(_num(args[0], span), _num(args[1], span))
    raise EvalError("min/max need an argument", span)


def _size(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, (NumArray, Cell)):
        shape = (value.rows, value.cols)
    elif isinstance(value, str):
        shape = (1 if value else 0, len(value))
    else:
        shape = (1, 1)
    if len(args) > 1:
        return float(shape[int(_num(args[1], span)) - 1]) if _num(args[1], span) <= 2 else 1.0
    return NumArray(1, 2, tuple(float(s) for s in shape))


def _filled(fill: float, args: list[Value], span: Span) -> Value:
    dims = [_num(a, span) for a in args] or [1.0]
    check_elements(dims[0] * (dims[0] if len(dims) == 1 else dims[1]), span)
    dims = [max(0, int(d)) for d in dims]
    rows, cols = (dims[0], dims[0]) if len(dims) == 1 else (dims[0], dims[1])
    if rows * cols == 1:
        return fill
    return NumArray(rows, cols, (fill,) * (rows * cols))


def _text(value: Value, span: Span) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, Unknown):
        raise EvalError(value.reason, value.span)
    raise EvalError(f"expected a string, not {describe(value)}", span)


def _num2str(args: list[Value], span: Span) -> str:
    value = args[0]
    if isinstance(value, str):
        return value
    if len(args) > 1 and isinstance(args[1], str):
        return _sprintf([args[1], value], span)
    number = _num(value, span)
    if number == int(number):
        return str(int(number))
    return f"{number:.4f}".rstrip("0").rstrip(".") if abs(number) < 1e5 else f"{number:.5g}"


def _sprintf(args: list[Value], span: Span) -> str:
    template = _text(args[0], span)
    values = [v for a in args[1:] for v in (elements(a) if not isinstance(a, str) else [a])]
    position = 0

    def one(match: re.Match) -> str:
        nonlocal position
        spec = match.group(0)
        if spec == "%%":
            return "%"
        if position >= len(values):
            return ""
        value = values[position]
        position += 1
        kind = spec[-1]
        if kind == "s":
            return value if isinstance(value, str) else format_number(_num(value, span))
        number = _num(value, span)
        if kind in "di":
            return ("%" + spec[1:-1] + "d") % int(number) if number == int(number) else repr(number)
        return ("%" + spec[1:]) % number

    text = re.sub(r"%%|%[-+ 0#]*\d*(?:\.\d+)?[dixXfeEgGsc]", one, template)
    return text.replace("\\n", "\n").replace("\\t", "\t")


def _strcat(args: list[Value], span: Span) -> Value:
    if any(isinstance(a, Cell) for a in args):
        cells = [a for a in args if isinstance(a, Cell)]
        length = max(len(c) for c in cells)
        return Cell.row("".join(_text(a.data[i] if isinstance(a, Cell) else a, span) for a in args)
                        for i in range(length))
    return "".join(_text(a, span).rstrip(" \t") for a in args)


def _append(args: list[Value], span: Span) -> Value:
    """MATLAB's `append`: strcat that keeps trailing white space (a cell among the arguments: one
    string per element)."""
    if any(isinstance(a, Cell) for a in args):
        return _strcat(args, span)
    return "".join(_text(a, span) for a in args)


def _compare_strings(fold):
    def compare(args: list[Value], span: Span) -> Value:
        if len(args) != 2:
            raise EvalError("strcmp takes two arguments", span)
        a, b = args
        if isinstance(a, Cell) or isinstance(b, Cell):
            cell, other = (a, b) if isinstance(a, Cell) else (b, a)
            return NumArray(cell.rows, cell.cols, tuple(float(_same(x, other, fold)) for x in cell.data)) \
                if len(cell) != 1 else _same(cell.data[0], other, fold)
        return _same(a, b, fold)
    return compare


def _same(a: Value, b: Value, fold: bool) -> bool:
    if isinstance(a, Unknown) or isinstance(b, Unknown):
        unknown = a if isinstance(a, Unknown) else b
        raise EvalError(unknown.reason, unknown.span)
    if not isinstance(a, str) or not isinstance(b, str):
        return False
    return a.lower() == b.lower() if fold else a == b


def _prefix_equal(args: list[Value], span: Span, fold: bool) -> Value:
    """`strncmp(a, b, n)`: both strings have n characters and the first n are equal."""
    if len(args) != 3:
        raise EvalError("strncmp takes two strings and a length", span)
    n = int(_num(args[2], span))
    a, b = args[0], args[1]
    if not (isinstance(a, str) and isinstance(b, str)):
        return False
    if fold:
        a, b = a.lower(), b.lower()
    return len(a) >= n and len(b) >= n and a[:n] == b[:n]


def _struct(args: list[Value], span: Span) -> Value:
    if len(args) % 2:
        raise EvalError("struct takes name, value pairs", span)
    result = Struct()
    for i in range(0, len(args), 2):
        result = result.with_field(_text(args[i], span), args[i + 1])
    return result


def _isfield(args: list[Value], span: Span) -> Value:
    value, name = args
    if not isinstance(value, Struct):
        return False
    if isinstance(name, Cell):
        return NumArray.row(float(value.has(_text(n, span))) for n in name.data)
    return value.has(_text(name, span))


def _fieldnames(args: list[Value], span: Span) -> Value:
    value = args[0]
    if not isinstance(value, Struct):
        raise EvalError(f"fieldnames needs a struct, not {describe(value)}", span)
    return Cell(len(value.fields), 1, tuple(value.names()))


def _sum(args: list[Value], span: Span) -> Value:
    return float(sum(_num(v, span) for v in elements(args[0])))


def _prod(args: list[Value], span: Span) -> Value:
    return float(math.prod(_num(v, span) for v in elements(args[0])))


def _length(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, (NumArray, Cell)):
        return float(max(value.rows, value.cols) if value.data else 0)
    return float(numel(value))


def _isempty(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, Unknown):
        raise EvalError(value.reason, value.span)
    return numel(value) == 0 if isinstance(value, (NumArray, Cell, str)) else False


def _upper_lower(function):
    return lambda args, span: function(_text(args[0], span))


def _ismember(args: list[Value], span: Span) -> Value:
    item, collection = args
    if isinstance(item, str):
        pool = collection.data if isinstance(collection, Cell) else [collection]
        return any(isinstance(p, str) and p == item for p in pool)
    pool = [_num(v, span) for v in elements(collection)]
    return _num(item, span) in pool


def _logical(args: list[Value], span: Span) -> Value:
    return _num(args[0], span) != 0


def _char(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, str):
        return value
    if isinstance(value, Cell) and len(value) == 1 and isinstance(value.data[0], str):
        return value.data[0]
    if isinstance(value, (float, int)) and not isinstance(value, bool):
        return chr(int(value))
    raise EvalError(f"char of {describe(value)}", span)


def _strsplit(args: list[Value], span: Span) -> Value:
    text = _text(args[0], span)
    separator = _text(args[1], span) if len(args) > 1 else " "
    return Cell.row(text.split(separator))


def _strjoin(args: list[Value], span: Span) -> Value:
    """`strjoin({'a', 'b'}, '-')`: the strings of a cell joined (a space between by default)."""
    if not args or not isinstance(args[0], Cell):
        raise EvalError("strjoin takes a cell of strings", span)
    separator = _text(args[1], span) if len(args) > 1 else " "
    return separator.join(_text(v, span) for v in args[0].data)


def _strfind(args: list[Value], span: Span) -> Value:
    text, pattern = _text(args[0], span), _text(args[1], span)
    found = [float(i + 1) for i in range(len(text)) if pattern and text.startswith(pattern, i)]
    return NumArray.row(found) if len(found) != 1 else found[0]


def _str2double(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, Cell) and len(value) == 1:
        value = value.data[0]
    try:
        return float(_text(value, span).strip())
    except ValueError:
        return math.nan


def _map_of(args: list[Value], span: Span) -> MapValue:
    if not args or not isinstance(args[0], MapValue):
        raise EvalError("this function takes a containers.Map", span)
    return args[0]


def _is_key(args: list[Value], span: Span) -> Value:
    key = args[1]
    return any(k == (str(key) if isinstance(key, str) else _num(key, span)) for k, _ in _map_of(args, span).entries)


_UNARY_MATH = {
    "abs": abs, "floor": math.floor, "ceil": math.ceil, "round": _round_half_away, "fix": math.trunc,
    "sqrt": math.sqrt, "exp": math.exp, "log": math.log, "log10": math.log10, "log2": math.log2,
    "double": float, "sign": lambda x: float((x > 0) - (x < 0)),
}

FUNCTIONS = {
    **{name: (lambda f: lambda args, span: _map_numbers(lambda x: float(f(x)), args[0], span))(f)
       for name, f in _UNARY_MATH.items()},
    "mod": lambda args, span: _mod(_num(args[0], span), _num(args[1], span)),
    "rem": lambda args, span: _rem(_num(args[0], span), _num(args[1], span)),
    "power": lambda args, span: _num(args[0], span) ** _num(args[1], span),
    "min": lambda args, span: _min_max(min, args, span),
    "max": lambda args, span: _min_max(max, args, span),
    "sum": _sum, "prod": _prod, "length": _length,
    "numel": lambda args, span: float(numel(args[0])),
    "size": _size, "isempty": _isempty,
    "zeros": lambda args, span: _filled(0.0, args, span),
    "ones": lambda args, span: _filled(1.0, args, span),
    "isfield": _isfield, "fieldnames": _fieldnames, "struct": _struct,
    "isnumeric": lambda args, span: is_numeric(args[0]) and not isinstance(args[0], bool),
    "islogical": lambda args, span: isinstance(args[0], bool),
    "ischar": lambda args, span: isinstance(args[0], str),
    "iscell": lambda args, span: isinstance(args[0], Cell),
    "isstruct": lambda args, span: isinstance(args[0], Struct),
    "num2str": _num2str, "int2str": lambda args, span: str(int(_round_half_away(_num(args[0], span)))),
    "sprintf": _sprintf, "strcat": _strcat, "append": _append,
    "strcmp": _compare_strings(False), "strcmpi": _compare_strings(True),
    "strncmp": lambda args, span: _prefix_equal(args, span, False),
    "strncmpi": lambda args, span: _prefix_equal(args, span, True),
    "isequal": lambda args, span: args[0] == args[1],
    "upper": _upper_lower(str.upper), "lower": _upper_lower(str.lower), "strtrim": _upper_lower(str.strip),
    "ismember": _ismember, "logical": _logical, "char": _char, "strsplit": _strsplit, "strjoin": _strjoin,
    "str2double": _str2double, "str2num": _str2double,
    "strfind": _strfind,
    "contains": lambda args, span: _text(args[1], span) in _text(args[0], span),
    "startsWith": lambda args, span: _text(args[0], span).startswith(_text(args[1], span)),
    "endsWith": lambda args, span: _text(args[0], span).endswith(_text(args[1], span)),
    "isKey": _is_key, "keys": lambda args, span: Cell.row(k for k, _ in _map_of(args, span).entries),
    "values": lambda args, span: Cell.row(v for _, v in _map_of(args, span).entries),
    "true": lambda args, span: True, "false": lambda args, span: False,
    "pi": lambda args, span: math.pi, "inf": lambda args, span: math.inf, "Inf": lambda args, span: math.inf,
    "nan": lambda args, span: math.nan, "NaN": lambda args, span: math.nan, "eps": lambda args, span: 2.0 ** -52,
    "cell": lambda args, span: Cell.row([NumArray(0, 0, ())] * check_elements(_num(args[0], span), span, "the cell"))
    if args else Cell(0, 0, ()),
    **arrays.FUNCTIONS,
}


def _guarded(name: str, function):
    """`function` with too few arguments (`repmat()`, `and(1)`) as an EvalError at the call,
    not an IndexError: the import-time interpreter and the processor translator both call these."""
    def run(args, span):
        try:
            return function(args, span)
        except IndexError:
            raise EvalError(f"{name} is called with too few arguments ({len(args)})", span) from None
    return run


FUNCTIONS = {name: _guarded(name, function) for name, function in FUNCTIONS.items()}

#: functions with several outputs (`[sorted, order] = sort(x)`): each returns all of them
MULTI = arrays.MULTI
