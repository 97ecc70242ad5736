"""Structured tokens from CSV: `read_tokens_csv(model, place, path)`.

The format a person writes a command script in:

    # figure 5 of the paper
    module, axis, action, degrees, start_at, duration
    HN, gamma, add, 5, 0, 60

- the first non-comment row names the record's fields, in any order; every
  field must be there, and no other column;
- `#` starts a comment (whole line or the rest of a line); blank lines are skipped;
- enum members are matched case-insensitively; bools are true/false;
- numbers are exact: at most `precision` decimals for fixed fields, none for int.
Every problem is a PncError pointing at file:line:column.
"""

from __future__ import annotations

from pathlib import Path

from pnc.errors import Span, did_you_mean, error
from pnc.model import EnumValue, Model, TokenValue, Value


def parse_fixed(text: str, precision: int) -> int | None:
    """'-1.25' -> -1250 at precision 3, exactly; None unless a plain decimal
    number with at most `precision` decimals."""
    body = text[1:] if text[:1] in "+-" else text
    whole, dot, frac = body.partition(".")
    if not (whole or frac) or (dot and not frac and not whole):
        return None
    if not all(part == "" or (part.isascii() and part.isdigit()) for part in (whole, frac)):
        return None
    if len(frac) > precision:
        return None
    value = int(whole or "0") * 10 ** precision + int((frac + "0" * precision)[:precision] or "0")
    return -value if text.startswith("-") else value


def read_tokens_csv(model: Model, place: str, path: str | Path) -> list[TokenValue]:
    typed = {p.name: p.token_type for p in model.places if p.token_type}
    if place not in typed:
        raise error(f"'{place}' is not a typed place of {model.name}", hint=did_you_mean(place, typed))
    record = model.record(typed[place])
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as problem:
        raise error(f"cannot read token file {path}: {problem}") from None
    header: list[tuple[str, int]] | None = None
    tokens = []
    for number, line in enumerate(text.splitlines(), 1):
        cells = _cells(line)
        if not cells:
            continue
        if header is None:
            header = _header(record, cells, str(path), number)
            continue
        tokens.append(_token(model, record, header, cells, str(path), number))
    if header is None:  # an empty file is a mistake, not "no tokens": say what belongs in it
        raise error(f"missing header row (expected {', '.join(record.field_names())})", Span(str(path), 1, 1))
    return tokens


def _cells(line: str) -> list[tuple[str, int]]:
    """(text, column) per cell, stripped; [] for a blank or comment line."""
    content = line.split("#", 1)[0]
    if not content.strip():
        return []
    cells, start = [], 0
    for part in content.split(","):
        stripped = part.strip()
        column = start + (len(part) - len(part.lstrip())) + 1
        cells.append((stripped, column))
        start += len(part) + 1
    return cells


def _header(record, cells, path: str, number: int) -> list[tuple[str, int]]:
    fields = record.field_names()
    seen = set()
    for name, column in cells:
        if name not in fields:
            raise error(f"unknown column '{name}': {record.name} has fields {', '.join(fields)}",
                        Span(path, number, column, number, column + len(name)), did_you_mean(name, fields))
        if name in seen:
            raise error(f"column '{name}' appears twice", Span(path, number, column, number, column + len(name)))
        seen.add(name)
    missing = [f for f in fields if f not in seen]
    if missing:
        raise error(f"missing column(s) {', '.join(missing)} for {record.name}", Span(path, number, 1),
                    f"the header must name every field: {', '.join(fields)}")
    return cells


def _token(model: Model, record, header, cells, path: str, number: int) -> TokenValue:
    if len(cells) != len(header):
        raise error(f"expected {len(header)} cells (as in the header), got {len(cells)}", Span(path, number, 1))
    by_name = {name: cell for (name, _), cell in zip(header, cells)}
    values = tuple(_field_value(model, f, by_name[f.name], path, number) for f in record.fields)
    return TokenValue(record.name, values)


def _field_value(model: Model, field_decl, cell: tuple[str, int], path: str, number: int) -> Value:
    value = _value(model, field_decl.type, cell, field_decl.name, path, number)
    if not isinstance(value, (bool, EnumValue)) and not field_decl.in_range(value):
        text, column = cell
        raise error(f"field {field_decl.name}: {text} is outside its range", Span(path, number, column),
                    "a time is 0 or later" if field_decl.clock else "the token type declares `in LO .. HI` for it")
    return value


def _value(model: Model, type_, cell: tuple[str, int], field: str, path: str, number: int) -> Value:
    text, column = cell
    span = Span(path, number, column, number, column + max(1, len(text)))
    if type_.kind == "enum":
        members = model.enum(type_.name).members
        match = [m for m in members if m.lower() == text.lower()]
        if not match:
            raise error(f"'{text}' is not a member of {type_.name} (field {field}): expected one of "
                        f"{', '.join(members)}", span, did_you_mean(text, members))
        return EnumValue(type_.name, match[0])
    if type_.kind == "bool":
        if text.lower() not in ("true", "false"):
            raise error(f"field {field} expects true or false, got '{text}'", span)
        return text.lower() == "true"
    decimals = model.precision if type_.kind == "fixed" else 0
    value = parse_fixed(text, decimals)
    if value is None:
        kind = f"a number with at most {decimals} decimals" if decimals else "an integer"
        raise error(f"field {field} expects {kind}, got '{text}'", span)
    if not -(2 ** 63) <= value < 2 ** 63:
        raise error(f"field {field}: {text} does not fit in int64", span)
    return value


def parse_time(text: str, precision: int, what: str = "--until") -> int:
    """'60.25' TU -> ticks, exactly (at most `precision` decimals)."""
    value = parse_fixed(text.strip(), precision)
    if value is None or value < 0:
        raise error(f"{what} expects a non-negative time in TU with at most {precision} decimals, got {text!r}")
    return value


# --------------------------------------------------------------------------
# Plain tokens at given times (a button press): `--tokens PLACE@T1,T2` and
# `--tokens PLACE=CSV` for an untyped place, the CSV having a `time` column
# (TU) and an optional `count` column (default 1).

#: (tick, untyped place, count): tokens that arrive at the start of that instant
Arrival = tuple[int, str, int]


def untyped_place(model: Model, place: str, option: str = "--tokens") -> str:
    plain = [p.name for p in model.places if not p.token_type]
    if place not in plain:
        known = [p.name for p in model.places]
        what = "a typed place (its tokens are records: PLACE=CSV of records)" if place in known else "not a place"
        raise error(f"{option}: '{place}' is {what} of {model.name}",
                    hint=did_you_mean(place, plain if place in known else known))
    return place


def arrival_times(model: Model, place: str, times: str) -> list[Arrival]:
    """`PLACE@T1,T2,...`: one token at each time (a time twice: two tokens)."""
    untyped_place(model, place)
    found = [(parse_time(t, model.precision, f"--tokens {place}@"), place, 1) for t in times.split(",") if t.strip()]
    if not found:
        raise error(f"--tokens {place}@ needs at least one time, like {place}@5,12.5")
    return sorted(found)


def read_arrivals_csv(model: Model, place: str, path: str | Path) -> list[Arrival]:
    """An untyped place's CSV: a `time` column (TU) and an optional `count`."""
    untyped_place(model, place)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as problem:
        raise error(f"cannot read token file {path}: {problem}") from None
    rows = _rows(text, str(path), _arrival_header, f"time, and optionally count: {place} holds plain tokens")
    return sorted(_arrival(model, place, header, cells, str(path), number) for header, number, cells in rows)


def _rows(text: str, path: str, read_header, expected: str):
    """A CSV file's rows after its header, one at a time: (header, line number, cells), each row as wide as
    the header (`read_header(cells, path, number)` reads the first non-blank line); a file without a
    header row is an error that names what it should hold (`expected`)."""
    header = None
    for number, line in enumerate(text.splitlines(), 1):
        cells = _cells(line)
        if not cells:
            continue
        if header is None:
            header = read_header(cells, path, number)
            continue
        if len(cells) != len(header):
            raise error(f"expected {len(header)} cells (as in the header), got {len(cells)}", Span(path, number, 1))
        yield header, number, cells
    if header is None:
        raise error(f"missing header row (expected {expected})", Span(path, 1, 1))


def _arrival_header(cells, path: str, number: int) -> dict[str, int]:
    names = [name for name, _ in cells]
    for name, column in cells:
        if name not in ("time", "count") or names.count(name) > 1:
            raise error(f"unexpected column '{name}': a file of plain tokens has the columns time and count",
                        Span(path, number, column, number, column + len(name)), did_you_mean(name, ["time", "count"]))
    if "time" not in names:
        raise error("missing column time", Span(path, number, 1), "the header is: time, count")
    return {name: i for i, name in enumerate(names)}


def _arrival(model: Model, place: str, header: dict[str, int], cells, path: str, number: int) -> Arrival:
    text, column = cells[header["time"]]
    ticks = parse_fixed(text, model.precision)
    if ticks is None or ticks < 0:
        raise error(f"time expects a non-negative number of TU with at most {model.precision} decimals, got '{text}'",
                    Span(path, number, column, number, column + max(1, len(text))))
    count = 1
    if "count" in header:
        text, column = cells[header["count"]]
        if not (text.isascii() and text.isdigit()):
            raise error(f"count expects a whole number of tokens, got '{text}'",
                        Span(path, number, column, number, column + max(1, len(text))))
        count = int(text)
    return ticks, place, count


# --------------------------------------------------------------------------
# Recorded sensor values (`pnc simulate --inputs CSV`): the columns time, input, value


def read_inputs_csv(model: Model, path: str | Path) -> list[tuple[int, str, Value]]:
    """(tick, input, value) per row, in time order (rows at one time in file order)."""
    inputs = {v.name: v for v in model.inputs()}
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as problem:
        raise error(f"cannot read the inputs file {path}: {problem}") from None
    found = [(number, _input_row(model, inputs, header, cells, str(path), number))
             for header, number, cells in _rows(text, str(path), _inputs_header, "time, input, value")]
    return [row for _, row in sorted(found, key=lambda f: (f[1][0], f[0]))]


def _inputs_header(cells, path: str, number: int) -> dict[str, int]:
    names = [name for name, _ in cells]
    for name, column in cells:
        if name not in ("time", "input", "value") or names.count(name) > 1:
            raise error(f"unexpected column '{name}': a file of sensor values has the columns time, input, value",
                        Span(path, number, column, number, column + len(name)),
                        did_you_mean(name, ["time", "input", "value"]))
    for name in ("time", "input", "value"):
        if name not in names:
            raise error(f"missing column {name}", Span(path, number, 1), "the header is: time, input, value")
    return {name: i for i, name in enumerate(names)}


def _input_row(model: Model, inputs, header: dict[str, int], cells, path: str, number: int):
    ticks, _, _ = _arrival(model, "", {"time": header["time"]}, cells, path, number)
    name, column = cells[header["input"]]
    if name not in inputs:
        raise error(f"'{name}' is not an input of the model", Span(path, number, column, number, column + len(name)),
                    did_you_mean(name, list(inputs)) or (f"its inputs: {', '.join(inputs)}" if inputs
                                                         else "the model declares no `input`"))
    variable = inputs[name]
    value = _value(model, variable.type, cells[header["value"]], name, path, number)
    if variable.low is not None and not variable.low <= value <= variable.high:
        text, column = cells[header["value"]]
        raise error(f"{name}: {text} is outside the input's range", Span(path, number, column),
                    "the input declares `in LO .. HI`: what the environment may write")
    return ticks, name, value


# --------------------------------------------------------------------------
# Tokens given in Python (`pnc.simulate(m, tokens=...)`): what the CLI's
# --tokens and --commands take, as plain values.

API_TOKENS = "pnc.simulate(tokens=...)"


def api_tokens(model: Model, given) -> tuple[dict[str, list[TokenValue]], list[Arrival]]:
    """(pushes, arrivals) from `{place: ...}`: for a typed place a list of
    records (dicts {field: value}, or TokenValue) or a CSV path; for a plain
    place a count (tokens at time 0), a list of times in TU (one token at
    each; `(time, count)` pairs too) or a CSV path of time,count rows."""
    pushes: dict[str, list[TokenValue]] = {}
    arrivals: list[Arrival] = []
    typed = {p.name: p.token_type for p in model.places if p.token_type}
    known = [p.name for p in model.places]
    for place, value in (given or {}).items():
        if place not in known:
            raise error(f"{API_TOKENS}: '{place}' is not a place of {model.name}", hint=did_you_mean(place, known))
        if isinstance(value, (str, Path)):
            if place in typed:
                pushes.setdefault(place, []).extend(read_tokens_csv(model, place, value))
            else:
                arrivals += read_arrivals_csv(model, place, value)
        elif place in typed:
            record = model.record(typed[place])
            pushes.setdefault(place, []).extend(_api_record(model, record, place, t) for t in _listed(place, value))
        else:
            arrivals += _api_arrivals(model, place, value)
    return pushes, sorted(arrivals)


def _listed(place: str, value) -> list:
    if isinstance(value, (list, tuple)):
        return list(value)
    raise error(f"{API_TOKENS}: '{place}' holds records: give a list of dicts {{field: value}} or a CSV path, "
                f"got {type(value).__name__}")


def _api_record(model: Model, record, place: str, token) -> TokenValue:
    if isinstance(token, TokenValue):
        return token
    if not isinstance(token, dict):
        raise error(f"{API_TOKENS}: a {record.name} token of '{place}' is a dict {{field: value}}, "
                    f"got {token!r}")
    fields = record.field_names()
    unknown = [name for name in token if name not in fields]
    missing = [name for name in fields if name not in token]
    if unknown or missing:
        raise error(f"{API_TOKENS}: a {record.name} token has the fields {', '.join(fields)}"
                    + (f"; unknown: {', '.join(map(str, unknown))}" if unknown else "")
                    + (f"; missing: {', '.join(missing)}" if missing else ""),
                    hint=did_you_mean(str(unknown[0]), fields) if unknown else None)
    cells = {name: (_text(token[name]), 1) for name in fields}
    values = tuple(_field_value(model, f, cells[f.name], API_TOKENS, 1) for f in record.fields)
    return TokenValue(record.name, values)


def _text(value) -> str:
    if isinstance(value, EnumValue):
        return value.member
    return str(value).lower() if isinstance(value, bool) else str(value)


def _api_arrivals(model: Model, place: str, value) -> list[Arrival]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 0:
            raise error(f"{API_TOKENS}: '{place}': a count of tokens is >= 0, got {value}")
        return [(0, place, value)] if value else []
    if not isinstance(value, (list, tuple)):
        raise error(f"{API_TOKENS}: '{place}' holds plain tokens: give a count, a list of times in TU or a CSV "
                    f"path, got {type(value).__name__}")
    found = []
    for item in value:
        time, count = item if isinstance(item, (list, tuple)) and len(item) == 2 else (item, 1)
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise error(f"{API_TOKENS}: '{place}': a count of tokens is an int >= 0, got {count!r}")
        found.append((parse_time(str(time), model.precision, f"{API_TOKENS} '{place}'"), place, count))
    return found
