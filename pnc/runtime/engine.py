"""pnc's Python runtime: the timed semantics of docs/semantics.md over one program's tables.

Standard library only, and no pnc import: the generated Python controllers
contain this file verbatim (so they run anywhere), and `pnc simulate` runs
it as `pnc.runtime.engine` with the same tables and logic.

The engine is event-driven (docs/ir.md, "The engine"):

- a *candidate* bit per transition, in scan order (priority, then index),
  says that its start condition may have changed since it was last found
  false.  An event marks only the transitions whose inputs or read
  variables it changed (the IR's `after_start` / `after_complete` lists);
  the best startable transition is the first candidate that really can start;
- firings in flight wait in a heap ordered by (completion time, start order);
- a transition whose start condition reads the clock and is held back by it
  gets a wake-up time (the first tick at which time alone could let it
  start); the clock jumps to the earliest completion or wake-up, and such
  a transition is re-examined when its wake-up tick has come (the semantics
  re-checks it every tick; wake_time's bound proves the ticks before idle).

Work per event: its arcs, its logic, and the start conditions of the
transitions it marked, plus one heap operation (log of the firings in flight).
"""

import argparse
import difflib
import sys
from decimal import Decimal
from heapq import heappop, heappush

_INT64_MIN, _INT64_MAX = -(2 ** 63), 2 ** 63 - 1


class _RunError(Exception):
    """A run-time error of the model: ends the run with `end error: ...`."""


class _Fail(Exception):
    """`fail "...";` ran (its message index)."""


class _RangeError(Exception):
    """An assignment outside a variable's range (the variable's index)."""


class APIError(ValueError):
    """A wrong call of the controller's API (an unknown place, a bad token, a bad line of a token file, ...)."""


# ---- checked arithmetic (pnc.model.evaluate, bit for bit) ----

def _chk(v):
    if v < _INT64_MIN or v > _INT64_MAX:
        raise _RunError("overflow")
    return v


def _div(a, b):
    if b == 0:
        raise _RunError("division by zero")
    q = abs(a) // abs(b)
    return _chk(q if (a < 0) == (b < 0) else -q)


def _mod(a, b):
    if b == 0:
        raise _RunError("division by zero")
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def _fmul(a, b, scale):
    return _div(_chk(a * b), scale)


def _fdiv(a, b, scale):
    if b == 0:
        raise _RunError("division by zero")
    return _div(_chk(a * scale), b)


def _min(a, b):
    return a if a < b else b


def _max(a, b):
    return a if a > b else b


def _clamp(x, lo, hi):
    return _max(lo, _min(x, hi))


# ---- random draws (pnc.model.draws, bit for bit; docs/semantics.md, "Random draws") ----

_MASK64 = 2 ** 64 - 1


def _mix64(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
    return z ^ (z >> 31)


def _word(c, site, moment, j):
    """Word j of draw `site` of the transition under way: keyed by (seed, transition, its firing count,
    0 or in a guard 1 + the moment, site, j)."""
    z = c.seed
    for w in (c.current, c.started[c.current], c._moment() + 1 if moment else 0, site, j):
        z = _mix64((z + 0x9E3779B97F4A7C15 * (w + 1)) & _MASK64)
    return z


def _neg_log2_q32(u):
    k = u.bit_length() - 1
    x = u << (31 - k) if k <= 31 else u >> (k - 31)
    fraction = 0
    for _ in range(32):
        x = (x * x) >> 31
        fraction <<= 1
        if x >= 2 ** 32:
            x >>= 1
            fraction |= 1
    return (53 << 32) - ((k << 32) + fraction)


def _draw(c, kind, scale, site, moment, *args):
    return _distribution(kind, scale, lambda j: _word(c, site, moment, j), args)


def _distribution(kind, scale, word_of, args):
    """The raw value of distribution `kind` on raw `args`; `word_of(j)` is the draw's j-th word."""
    if kind in ("randi", "unifrnd"):
        lo, hi = args
        if lo > hi:
            raise _RunError("bad random parameter")
        return lo + word_of(0) % (_chk(hi - lo) + 1)
    if kind == "rand":
        return word_of(0) % scale
    if kind in ("normrnd", "randn"):
        mu, sigma = args if kind == "normrnd" else (0, scale)
        if sigma < 0:
            raise _RunError("bad random parameter")
        total = 0
        for j in range(3):
            w = word_of(j)
            total += (w & 0xFFFF) + ((w >> 16) & 0xFFFF) + ((w >> 32) & 0xFFFF) + (w >> 48)
        return _chk(mu + _div(_chk(sigma * (total - 393210)), 65535))
    mu = args[0]  # exprnd
    if mu < 0:
        raise _RunError("bad random parameter")
    e = _chk((_neg_log2_q32((word_of(0) >> 11) + 1) * 2977044471) >> 32)
    return _chk((mu * e) >> 32)


# ---- arrays, made when the run starts (pnc.model.draws.array_values) ----

_ARRAY_STREAM = 2 ** 32 - 1


def _array_word(seed, array, element, stage, j):
    z = seed
    for w in (_ARRAY_STREAM, array, element, stage, j):
        z = _mix64((z + 0x9E3779B97F4A7C15 * (w + 1)) & _MASK64)
    return z


def _array_values(seed, scale, array, length, stages):
    """Array `array`'s raw values: its base stage (a list, or one draw per element), then each sort,
    reverse or shuffle (Fisher-Yates from the end)."""
    base = stages[0]
    if base[0] == "list":
        values = list(base[1])
    else:
        values = [_distribution(base[1], scale, lambda j, i=i: _array_word(seed, array, i, 0, j), base[2])
                  for i in range(length)]
    for stage in range(1, len(stages)):
        op = stages[stage][0]
        if op == "sort":
            values.sort()
        elif op == "reverse":
            values.reverse()
        else:
            for i in range(length - 1, 0, -1):
                j = _array_word(seed, array, i, stage, 0) % (i + 1)
                values[i], values[j] = values[j], values[i]
    return tuple(values)


def _element(c, array, index):
    values = c.arrays[array]
    if not 1 <= index <= len(values):
        raise _RunError("index of %s out of range" % c.program.array_names[array])
    return values[index - 1]


# ---- wake-up times (pnc.model.evaluate.wake_time) ----

def _wtry(part, now):
    """One part of a wake-up computation; an error in it means: poll."""
    try:
        return part()
    except _RunError:
        return now + 1


def _wand(a, b):
    return None if a is None or b is None else (a if a > b else b)


def _wor(a, b):
    return b if a is None else a if b is None else (a if a < b else b)


def _wcmp(op, bound, now):
    """First tick after `now` at which `tick op bound` could hold (None: never)."""
    following = now + 1
    if op == "ge":
        return following if following > bound else bound
    if op == "gt":
        return following if following > bound + 1 else bound + 1
    if op == "eq":
        return bound if bound >= following else None
    if op in ("le", "lt"):
        return following if following <= (bound if op == "le" else bound - 1) else None
    return following


# ---- text ----

def _text(value, precision):
    sign = "-" if value < 0 else ""
    whole, frac = divmod(abs(value), 10 ** precision)
    return "%s%d.%0*d" % (sign, whole, precision, frac) if precision else "%s%d" % (sign, whole)


def refusal_note(place, pushed, refused):
    """The warning for tokens a full queue refused (`pnc simulate`, the generated CLIs, the C trace program)."""
    return ("warning: %s was full: %d of the %d tokens pushed into it refused (the first is token %d): "
            "the run goes on without them" % (place, len(refused), pushed, refused[0] + 1))


def _parse_fixed(text, precision):
    """'-1.25' -> scaled int, exactly; None if not a number with <= precision decimals."""
    text = text.strip()
    sign = -1 if text.startswith("-") else 1
    body = text[1:] if text[:1] in "+-" else text
    whole, _, frac = body.partition(".")
    if not (whole or frac) or not (whole.isdigit() or whole == "") or not (frac.isdigit() or frac == ""):
        return None
    if len(frac) > precision or not whole.isascii() or not frac.isascii():
        return None
    return sign * (int(whole or "0") * 10 ** precision + int((frac + "0" * precision)[:precision] or "0"))


class _IndexedQueue(list):
    """A typed place's queue that counts its tokens by the value (key) of one field, its index field
    (docs/ir.md, "The queue index"): a select whose where clause begins with `token.field == key` tests
    only the tokens of its key, and none when the queue holds none."""

    __slots__ = ("field", "counts")

    def __init__(self, tokens, field, keys):
        super().__init__(tokens)
        self.field = field
        self.counts = [0] * keys
        for token in self:
            self.counts[token[field]] += 1

    def append(self, token):
        super().append(token)
        self.counts[token[self.field]] += 1

    def extend(self, tokens):
        tokens = list(tokens)
        super().extend(tokens)
        for token in tokens:
            self.counts[token[self.field]] += 1

    def pop(self, position=-1):
        token = super().pop(position)
        self.counts[token[self.field]] -= 1
        return token

    def __delitem__(self, where):
        gone = self[where] if isinstance(where, slice) else [self[where]]
        super().__delitem__(where)
        for token in gone:
            self.counts[token[self.field]] -= 1

    def clear(self):
        super().clear()
        self.counts = [0] * len(self.counts)


def _at_keys(queue, field, keys):
    """The positions a select whose where clause begins with `token.field == k` (k one of `keys`) has to
    test, in FIFO order: through the index when the queue is indexed by that field, else every one."""
    if queue.__class__ is not _IndexedQueue or queue.field != field:
        return range(len(queue))
    counts = queue.counts
    wanted = sum(counts[k] for k in set(keys) if 0 <= k < len(counts))
    return _positions_of(queue, field, keys, wanted) if wanted else ()


def _positions_of(queue, field, keys, wanted):
    for i, token in enumerate(queue):
        if token[field] in keys:
            yield i
            wanted -= 1
            if not wanted:
                return


class Program:
    """One model's tables (written by pnc's Python back end) and the logic
    instantiated for each transition.  Shared by all its controllers."""

    io_inputs = ()   # (variable, the output it follows or -1, low, high, readers) per input
    index = {}       # indexed typed place -> (its index field, the field's number of values)
    io_outputs = ()  # the variables of the outputs
    arrays = ()      # per array: (length, stages), made when a run starts (pnc.model.draws.array_values)
    array_names = ()

    def __init__(self, **tables):
        for name, value in tables.items():
            setattr(self, name, value)
        count = len(self.transitions)
        self.rank = [0] * count
        for r, t in enumerate(self.scan_order):
            self.rank[t] = r
        bit = [1 << self.rank[t] for t in range(count)]
        self.bit = bit
        self.all_mask = (1 << count) - 1
        self.after_start_mask = [_mask(bit, ts) for ts in self.after_start]
        self.after_complete_mask = [_mask(bit, ts) for ts in self.after_complete]
        self.readers_mask = [_mask(bit, ts) for ts in self.readers]
        self.enabling = [tuple((p, w) for p, w, _, _ in self.pre[t]) for t in range(count)]
        self.typed = frozenset(self.capacity)
        self.plain_inputs = [not any(p in self.typed for p, _ in self.enabling[t]) for t in range(count)]
        self._io_tables(bit)
        self.try_, self.wake, self.start, self.complete = ([None] * count for _ in range(4))
        for t, instance in enumerate(self.logic_rows):
            if instance is not None:
                body, row = instance
                self.try_[t], self.wake[t], self.start[t], self.complete[t] = self.logic[body](*row)

    def _io_tables(self, bit):
        """Inputs by name, their readers, and per event the (output, input) pairs an ideal plant copies."""
        self.input_of = {self.variables[row[0]]: k for k, row in enumerate(self.io_inputs)}
        self.input_readers_mask = [_mask(bit, row[4]) for row in self.io_inputs]
        followed = {}
        for k, row in enumerate(self.io_inputs):
            if row[1] >= 0:
                followed.setdefault(row[1], []).append(k)

        def follows(written):
            return tuple((v, k) for v in written for k in followed.get(v, ()))

        self.follow_start = [follows(w) for w in self.writes_start]
        self.follow_complete = [follows(w) for w in self.writes_complete]

    def input(self, name):
        if isinstance(name, int) and 0 <= name < len(self.io_inputs):
            return name
        if name in self.input_of:
            return self.input_of[name]
        inputs = list(self.input_of)
        raise APIError("%s has no input %r%s" % (self.name, name, _close(name, inputs) if inputs
                                                 else " (it declares no `input`)"))

    def raw_input(self, k, value):
        """A value for input k as the environment gives it (as in `variables()`: int, str/Decimal TU-like
        decimal for fixed, bool, enum member name) -> its raw value; None when outside the declared range."""
        var, _, low, high, _ = self.io_inputs[k]
        kind = self.var_kinds[var]
        if kind == "bool":
            if not isinstance(value, bool) and value not in (0, 1):
                raise APIError("set_input: %s is a bool, got %r" % (self.variables[var], value))
            raw = int(value)
        elif kind == "enum":
            members = self.enum_members[self.var_enums[var]]
            if value not in members:
                raise APIError("set_input: %s is one of %s, got %r" % (self.variables[var], ", ".join(members), value))
            raw = members.index(value)
        else:
            raw = self._raw_number(var, kind, value)
        return raw if low <= raw <= high else None

    def _raw_number(self, var, kind, value):
        if isinstance(value, bool):
            raise APIError("set_input: %s is %s, got %r" % (self.variables[var], kind, value))
        try:
            exact = Decimal(str(value)) * (self.scale if kind == "fixed" else 1)
        except ArithmeticError:
            raise APIError("set_input: %r is not a number for %s" % (value, self.variables[var])) from None
        if not exact.is_finite() or exact != exact.to_integral_value():
            raise APIError("set_input: %r has more decimals than %s holds" % (value, self.variables[var]))
        return int(exact)

    def place(self, place):
        if isinstance(place, int) and 0 <= place < len(self.places):
            return place
        if place in self.places:
            return self.places.index(place)
        raise APIError("%s has no place %r%s" % (self.name, place, _close(place, self.places)))

    def transition(self, transition):
        if isinstance(transition, int) and 0 <= transition < len(self.transitions):
            return transition
        if transition in self.transitions:
            return self.transitions.index(transition)
        raise APIError("%s has no transition %r%s" % (self.name, transition, _close(transition, self.transitions)))

    def format_var(self, i, value):
        kind = self.var_kinds[i]
        if kind == "fixed":
            return _text(value, self.precision)
        if kind == "bool":
            return "true" if value else "false"
        if kind == "enum":
            return self.enum_members[self.var_enums[i]][value]
        return str(value)

    def raw_token(self, p, token):
        """A token for typed place p: a tuple of raw values, or a dict
        {field: value} (enum members by name, fixed values as int, str or
        Decimal in TU)."""
        fields = self.record_fields[p]
        record = self.place_records[p]
        if isinstance(token, tuple):
            if len(token) != len(fields) or not all(isinstance(v, int) for v in token):
                raise APIError("%s: a raw %s token is a tuple of %d ints" % (self.places[p], record, len(fields)))
            for field, value in zip(fields, token, strict=True):
                self._check_range(record, field, value, value)
            return token
        if not isinstance(token, dict):
            raise APIError("%s: a %s token is a dict {field: value}, got %r" % (self.places[p], record, token))
        names = [field[0] for field in fields]
        unknown = [key for key in token if key not in names]
        if unknown:
            raise APIError("%s has no field %r (its fields: %s)" % (record, unknown[0], ", ".join(names)))
        missing = [name for name in names if name not in token]
        if missing:
            raise APIError("a %s token needs %s (its fields: %s)" % (record, ", ".join(missing), ", ".join(names)))
        return tuple(self._raw_field(record, field, token[field[0]]) for field in fields)

    def _check_range(self, record, field, raw, given):
        name, kind, _, low, high = field
        if low is not None and not low <= raw <= high:
            decimals = self.precision if kind == "fixed" else 0
            raise APIError("%s.%s: %r is outside its range %s .. %s" % (
                record, name, given, _text(low, decimals), _text(high, decimals)))

    def _raw_field(self, record, field, value):
        name, kind, enum, _, _ = field
        raw = self._raw_value(record, name, kind, enum, value)
        self._check_range(record, field, raw, value)
        return raw

    def _raw_value(self, record, name, kind, enum, value):
        where = "%s.%s" % (record, name)
        if kind == "enum":
            members = self.enum_members[enum]
            if isinstance(value, str) and value in members:
                return members.index(value)
            if isinstance(value, int) and not isinstance(value, bool) and 0 <= value < len(members):
                return value
            raise APIError("%s: %r is not one of %s" % (where, value, ", ".join(members)))
        if kind == "bool":
            if isinstance(value, bool):
                return int(value)
            raise APIError("%s: expected True or False, got %r" % (where, value))
        if isinstance(value, bool) or not isinstance(value, (int, str, Decimal)):
            raise APIError("%s: expected a number, got %r" % (where, value))
        if kind == "int":
            if isinstance(value, int):
                return value
            raise APIError("%s: expected an int, got %r" % (where, value))
        if isinstance(value, int):
            return value * self.scale
        try:
            scaled = Decimal(str(value)) * self.scale
        except ArithmeticError:
            raise APIError("%s: %r is not a number" % (where, value)) from None
        if not scaled.is_finite() or scaled != scaled.to_integral_value():
            raise APIError("%s: %r has more than %d decimals" % (where, value, self.precision))
        return int(scaled)

    def read_tokens_csv(self, place, path):
        """The tokens of a CSV file for a typed place (the rules of pnc.frontend.tokens)."""
        p = self.place(place)
        if p not in self.typed:
            raise APIError("%s holds plain tokens, not records" % self.places[p])
        fields = self.record_fields[p]
        tokens = []
        for number, header, row in _csv_rows(path):
            if row is None:
                missing = [field[0] for field in fields if field[0] not in header]
                if missing:
                    raise APIError("%s:%d: missing columns: %s" % (path, number, ", ".join(missing)))
                continue
            tokens.append(tuple(self._cell(row[name], kind, enum, path, number, low, high)
                                for name, kind, enum, low, high in fields))
        return tokens

    def read_arrivals(self, place, times):
        """`PLACE@T1,T2`: (tick, place, 1) per time, for a plain place."""
        self._plain(place)
        found = []
        for text in (t.strip() for t in times.split(",")):
            tick = _parse_fixed(text, self.precision)
            if tick is None or tick < 0:
                raise APIError("--tokens %s@: %r is not a time in TU with at most %d decimals"
                               % (place, text, self.precision))
            found.append((tick, place, 1))
        return found

    def read_arrivals_csv(self, place, path):
        """A plain place's CSV: a `time` column (TU), an optional `count` (the rules of pnc.frontend.tokens)."""
        self._plain(place)
        found = []
        for number, header, row in _csv_rows(path):
            if row is None:
                if "time" not in header or any(c not in ("time", "count") for c in header):
                    raise APIError("%s:%d: the header of plain tokens is: time, count" % (path, number))
                continue
            tick = _parse_fixed(row["time"], self.precision)
            count = row.get("count", "1")
            if tick is None or tick < 0 or not count.isdigit():
                raise APIError("%s:%d: bad time or count" % (path, number))
            found.append((tick, place, int(count)))
        return found

    def _plain(self, place):
        p = self.place(place)
        if p in self.typed:
            raise APIError("--tokens: %s holds %s records, not plain tokens" % (place, self.place_records[p]))

    def _cell(self, text, kind, enum, path, number, low=None, high=None):
        if kind == "enum":
            lowered = [m.lower() for m in self.enum_members[enum]]
            if text.lower() not in lowered:
                raise APIError("%s:%d: unknown value %r" % (path, number, text))
            return lowered.index(text.lower())
        if kind == "bool":
            if text.lower() not in ("true", "false"):
                raise APIError("%s:%d: expected true or false, got %r" % (path, number, text))
            return 1 if text.lower() == "true" else 0
        value = _parse_fixed(text, self.precision if kind == "fixed" else 0)
        if value is None:
            raise APIError("%s:%d: bad number %r" % (path, number, text))
        if low is not None and not low <= value <= high:
            raise APIError("%s:%d: %r is outside the field's range" % (path, number, text))
        return value


def _csv_rows(path):
    """(line number, header, row) for each row of a CSV file, `#` comments and
    blank lines skipped: first (number, header, None), then a dict per row."""
    header = None
    try:
        with open(path, encoding="utf-8") as handle:
            lines = handle.read().split("\n")  # (universal newlines: as iterating the file)
    except (OSError, UnicodeDecodeError) as problem:
        raise APIError("cannot read %s: %s" % (path, problem)) from None
    for number, raw_line in enumerate(lines, 1):
        line = raw_line.split("#", 1)[0].strip()
        if not line:
            continue
        cells = [cell.strip() for cell in line.split(",")]
        if header is None:
            header = cells
            yield number, header, None
            continue
        if len(cells) != len(header):
            raise APIError("%s:%d: expected %d cells, got %d" % (path, number, len(header), len(cells)))
        yield number, header, dict(zip(header, cells, strict=True))
    if header is None:
        raise APIError("%s:1: missing header row" % path)


def _attributed(program, t, problem):
    """A run-time error of transition t's logic, with the transition named (docs/semantics.md)."""
    name = program.transitions[t]
    if isinstance(problem, _Fail):
        return _RunError("fail in %s: %s" % (name, program.fail_messages[problem.args[0]]))
    if isinstance(problem, _RangeError):
        return _RunError("%s out of range in %s" % (program.variables[problem.args[0]], name))
    return _RunError("%s in %s" % (problem, name))


def _mask(bit, transitions):
    mask = 0
    for t in transitions:
        mask |= bit[t]
    return mask


def _close(name, names):
    found = difflib.get_close_matches(str(name), [str(n) for n in names], n=1)
    return "; did you mean %r?" % found[0] if found else ""


class Event:
    """One trace event: `time` (ticks), `kind`, `transition`, `changes`
    ((variable, raw value), ...; (place, count) for the final marking),
    `message`, `in_flight` ((transition index, completion tick), ... in the
    final marking), and its trace `line`."""

    __slots__ = ("time", "kind", "index", "raw_changes", "message", "in_flight", "_program", "_line")

    def __init__(self, program, time, kind, index, raw_changes, message, in_flight=()):
        self._program = program
        self.time, self.kind, self.index, self.raw_changes, self.message = time, kind, index, raw_changes, message
        self.in_flight = in_flight
        self._line = None

    @property
    def transition(self):
        return None if self.index < 0 or self.kind in ("end", "marking") else self._program.transitions[self.index]

    @property
    def changes(self):
        names = self._program.places if self.kind == "marking" else self._program.variables
        return tuple((names[i], v) for i, v in self.raw_changes)

    @property
    def line(self):
        if self._line is None:
            self._line = _format(self._program, self)
        return self._line

    def __repr__(self):
        return "Event(%r)" % self.line


def _format(program, event):
    time = _text(event.time, program.precision)
    kind = event.kind
    if kind in ("start", "complete"):
        values = "".join(" %s=%s" % (program.variables[i], program.format_var(i, v)) for i, v in event.raw_changes)
        return "%s %s %s%s" % (time, kind, program.transitions[event.index], values)
    if kind == "warn":
        return "%s warn %s %s" % (time, program.transitions[event.index], event.message)
    if kind == "end":
        return "%s end %s" % (time, event.message)
    places = "".join(" %s=%d" % (program.places[p], n) for p, n in event.raw_changes)
    firing = "".join(" %s@%s" % (program.transitions[t], _text(c, program.precision)) for t, c in event.in_flight)
    return "%s marking%s%s" % (time, places, " firing" + firing if firing else "")


class Controller:
    """One controller: its marking, queues, variables, clock and firings.

    Times are in TU (an int, a str such as "12.5", or a Decimal) at every
    method whose name does not say `_ticks`:
    `run_until(t)` processes every instant strictly before t; `advance_to(t)`
    also holds the clock at t (tokens added then arrive at its beginning);
    `finish(t)` writes the trace's `end` and `marking` lines for a run
    stopped at t.  `run_until_ticks`, `advance_to_ticks`, `finish_ticks` and
    `step_ticks` (one instant) take ticks (1 TU = SCALE ticks), as the trace's
    events and `now` are.  `trace`, if set, is called with every trace line."""

    def __init__(self, program, seed=0):
        p = program
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed <= _MASK64:
            raise APIError("the seed must be an int in 0 .. 2**64 - 1, not %r" % (seed,))
        self.program = p
        self.seed = seed            # keys the random draws (docs/semantics.md, "Random draws")
        self.started = [0] * len(p.transitions)  # per transition: its firings so far (the draws' counter)
        self.now = 0
        self.marking = list(p.m0)
        index = p.index
        self.queues = {q: _IndexedQueue(tokens, *index[q]) if q in index else list(tokens)
                       for q, tokens in p.queues0.items()}
        self.vars = list(p.var_init)
        self.arrays = [_array_values(seed, p.scale, a, length, stages) for a, (length, stages) in enumerate(p.arrays)]
        self.bound = [None] * p.slot_count
        self.positions = [0] * p.slot_count
        self.completion = [None] * len(p.transitions)
        self.error = None
        self.idle = False
        self._dead_at = None        # when the run went dead (the trace's end: a later advance_to holds the clock)
        self.current = -1
        self.trace = None
        self._candidates = 0
        self._in_flight = []        # heap of (completion, start order, transition)
        self._started = 0
        self._waits = {}            # transition -> wake-up tick (blocked by the clock)
        self._events = []
        self._callbacks = {}
        # per input: still read from the ideal plant (measured = commanded) until the environment writes it
        self.ideal = [row[1] >= 0 for row in p.io_inputs]
        for row in p.io_inputs:
            if row[1] >= 0:
                self.vars[row[0]] = self.vars[row[1]]
        # The all-candidates pass, here and not in the first instant (as the C's init): a transition the
        # initial marking does not enable is no candidate until a place it reads changes, as that instant
        # would have found.  What stays is enabled; its logic is examined by that instant.
        for t in range(len(p.transitions)):
            if self._enabled_by_marking(t):
                self._candidates |= p.bit[t]

    # ---- the environment ------------------------------------------------
    def push(self, place, token):
        """Put a token into a typed place (see Program.raw_token).  Returns
        False when it does not fit (the queue is full, see room): the token is
        refused and the run goes on."""
        p = self.program.place(place)
        if p not in self.program.typed:
            raise APIError("push: %s holds plain tokens, not records; use add_tokens(%r, n)"
                           % (self.program.places[p], self.program.places[p]))
        raw = self.program.raw_token(p, token)
        if self.error is not None:
            return False
        if self.marking[p] + 1 > self.program.capacity[p]:
            return False
        self.queues[p].append(raw)
        self.marking[p] += 1
        self._candidates |= self.program.readers_mask[p]
        self.idle = False
        return True

    def add_tokens(self, place, count):
        """Add `count` plain tokens to an untyped place."""
        p = self.program.place(place)
        if p in self.program.typed:
            raise APIError("add_tokens: %s holds %s records; use push(%r, {...})"
                           % (self.program.places[p], self.program.place_records[p], self.program.places[p]))
        if not isinstance(count, int) or isinstance(count, bool) or count < 0:
            raise APIError("add_tokens: the count is an int >= 0, got %r" % (count,))
        if self.error is not None:
            return False
        if self.marking[p] + count > self.program.counter_max:
            self._fail_now("token count overflow in " + self.program.places[p])
            return False
        self.marking[p] += count
        self._candidates |= self.program.readers_mask[p]
        self.idle = False
        return True

    def set_input(self, name, value):
        """The environment writes input `name` (a sensor's reading), as from now: it is seen from the very
        beginning of the current instant (`advance_to(t)`, then `set_input`).  From its first write the input
        no longer follows its output (no ideal plant).  False when the value is outside the input's declared
        range: it is refused and the input keeps its value."""
        k = self.program.input(name)
        raw = self.program.raw_input(k, value)
        if raw is None:
            return False
        return self.set_input_raw(k, raw)

    def set_input_raw(self, k, raw):
        """`set_input` with input number k (declaration order) and a raw value (fixed scaled, enum index)."""
        p = self.program
        var, _, low, high, _ = p.io_inputs[k]
        if not low <= raw <= high:
            return False
        self.ideal[k] = False
        if self.error is None:
            if self.vars[var] != raw:
                self.vars[var] = raw
                self._candidates |= p.input_readers_mask[k]
            self.idle = False
        return True

    def outputs(self):
        """The outputs' values (what the environment reads: set-points, enable lines), as `variables()` gives them."""
        values = self.variables()
        return {name: values[name] for name in (self.program.variables[v] for v in self.program.io_outputs)}

    def _follow(self, pairs):
        """The ideal plant: every input that still follows an output the event wrote now reads it."""
        values, p = self.vars, self.program
        for out, k in pairs:
            var = p.io_inputs[k][0]
            if self.ideal[k] and values[var] != values[out]:
                values[var] = values[out]
                self._candidates |= p.input_readers_mask[k]

    def on_complete(self, transition, callback):
        """callback(controller) runs after `transition` completes (and its trace line)."""
        if not callable(callback):
            raise APIError("on_complete: the callback must be callable, got %r" % (callback,))
        t = self.program.transition(transition)
        self._callbacks.setdefault(t, []).append(callback)

    # ---- reading it ------------------------------------------------------
    def tokens(self, place):
        return self.marking[self.program.place(place)]

    def marking_dict(self):
        return {name: self.marking[p] for p, name in enumerate(self.program.places)}

    def variables(self):
        """Variable values: fixed as Decimal, enums by member name, bools as bool."""
        p = self.program
        out = {}
        for i, name in enumerate(p.variables):
            value, kind = self.vars[i], p.var_kinds[i]
            if kind == "fixed":
                value = Decimal(value) / p.scale
            elif kind == "enum":
                value = p.enum_members[p.var_enums[i]][value]
            elif kind == "bool":
                value = bool(value)
            out[name] = value
        return out

    def next_event(self):
        """When the next `advance_to_ticks` has work (the C's `<n>_next_event`, docs/firmware.md): the earliest
        tick t whose instant is not done (a token pushed or added, an input written, a completion or a
        wake-up due), so `advance_to_ticks(now)` does nothing for every now <= t and the first call with
        now > t runs it; None when nothing is due until a token is pushed or an input written (or the run
        failed).  A host loop may sleep until its clock passes it.  Conservative: a model whose guards read
        the clock is due at every tick while such a transition has its tokens.  In ticks, as `now`."""
        if self.error is not None:
            return None
        if self._candidates:
            return self.now  # a push, an input, the clock moved under a guard that reads it
        if self.idle:
            return None
        return self._next_instant()

    def in_flight(self):
        """The firings in progress: (transition name, completion tick), in completion order."""
        return [(self.program.transitions[t], c) for t, c in self._flying()]

    def events(self):
        """The events since the last call."""
        events, self._events = self._events, []
        return events

    # ---- running it ------------------------------------------------------
    def ticks(self, time, what="time"):
        """A time in TU (int, str, Decimal; a float by its shortest text) as ticks, exactly."""
        try:
            ticks = Decimal(str(time)) * self.program.scale
        except ArithmeticError:
            raise APIError("%s: %r is not a time in TU" % (what, time)) from None
        if not ticks.is_finite() or ticks != ticks.to_integral_value():
            raise APIError("%s: %r has more than %d decimals" % (what, time, self.program.precision))
        return int(ticks)

    def run_until(self, until):
        """Process every instant strictly before `until` (TU: int, str or Decimal)."""
        return self.run_until_ticks(self.ticks(until, "run_until"))

    def run_until_ticks(self, until):
        while self.step_ticks(until):
            pass
        return self.error is None

    def advance_to(self, time):
        """`advance_to_ticks` at `time` in TU (int, str or Decimal)."""
        return self.advance_to_ticks(self.ticks(time, "advance_to"))

    def advance_to_ticks(self, ticks):
        """Process every instant strictly before `ticks`, then hold the clock
        at `ticks`: tokens pushed or added now arrive at the very beginning
        of that instant (a button pressed at a known time)."""
        self.run_until_ticks(ticks)
        if self.error is None and (self.idle or self.now > ticks):
            self.now = ticks  # nothing was due in between
        return self.error is None

    def step_ticks(self, until):
        """One instant, if it is before `until` ticks.  True if more may follow."""
        if self.error is not None or self.idle or self.now >= until:
            return False
        try:
            self._wakes_due()
            self._instant()
        except _RunError as problem:
            self.error = str(problem)
            return False
        following = self._next_instant()
        if following is None:
            self.idle = True  # dead, until someone pushes a token
            self._dead_at = self.now
            return False
        self.now = following
        return True

    def _wakes_due(self):
        """An instant begins: re-examine what reads the clock and is due, whose wake-up tick has come (the C's
        mark_woken: before it time alone cannot let it start, and whatever else could marks it).  Not where
        the clock is set: advance_to looks at the next instant and holds the clock before it."""
        p, now = self.program, self.now
        for t, wake in self._waits.items():
            if wake <= now:
                self._candidates |= p.bit[t]

    def end_reason(self, until):
        """Why a run that stopped at `until` ends: stop, quiescent, deadlock or error: ..."""
        if self.error is not None:
            return "error: " + self.error
        if not self.idle:
            return "stop"
        inputs = self.program.inputs
        return "quiescent" if inputs and not any(self.marking[p] for p in inputs) else "deadlock"

    def finish(self, until):
        """`finish_ticks` for a run stopped at `until` in TU (int, str or Decimal)."""
        return self.finish_ticks(self.ticks(until, "finish"))

    def finish_ticks(self, until):
        """The trace's last two lines: why the run ended (it was run until
        `until` ticks), and the marking with the firings in flight."""
        reason = self.end_reason(until)
        end = self._stop_time(until) if reason == "stop" else self.now
        if self.error is None and reason != "stop" and self.idle and self._dead_at is not None:
            end = self._dead_at  # as the C's: when it went dead, not where advance_to held the clock since
            # (an error ends the run where it failed: tokens added to a dead run can overflow later)
        self._emit(Event(self.program, end, "end", -1, (), reason))
        marking = tuple((p, n) for p, n in enumerate(self.marking) if n)
        self._emit(Event(self.program, end, "marking", -1, marking, "", self._flying()))

    def _flying(self):
        """(transition, completion tick) of the firings in flight, in completion order."""
        return tuple((t, c) for c, _, t in sorted(self._in_flight))

    def _stop_time(self, until):
        return until

    # ---- the semantics ---------------------------------------------------
    def _fail_now(self, message):
        if self.error is None:
            self.error = message

    def _instant(self):
        limit = self.program.max_events
        heap = self._in_flight
        events = 0
        while True:
            changed = False
            t = self._best_startable()
            while t >= 0:
                self._start(t)
                events += 1
                if events > limit:
                    raise _RunError("zeno: more than %d events at one instant" % limit)
                changed = True
                t = self._best_startable()
            now = self.now
            while heap and heap[0][0] <= now:
                self._complete(heappop(heap)[2])
                events += 1
                if events > limit:
                    raise _RunError("zeno: more than %d events at one instant" % limit)
                changed = True
            if not changed:
                return

    def _enabled_by_marking(self, t):
        """pnc.model.net's firing rule: enough tokens on every input arc, every inhibitor place below its weight."""
        p, marking = self.program, self.marking
        return (all(marking[place] >= weight for place, weight in p.enabling[t])
                and all(marking[place] < weight for place, weight in p.inhibit[t]))

    def _best_startable(self):
        """The first candidate in scan order that can start now, or -1; the
        candidates found unable to start are no longer candidates."""
        candidates = self._candidates
        if not candidates:
            return -1
        p = self.program
        order, enabling, inhibit, checks = p.scan_order, p.enabling, p.inhibit, p.try_
        completion, marking = self.completion, self.marking
        while candidates:
            lowest = candidates & -candidates
            candidates ^= lowest
            t = order[lowest.bit_length() - 1]
            if completion[t] is not None:
                continue  # firing: it cannot start again before it completes
            for place, weight in enabling[t]:
                if marking[place] < weight:
                    break
            else:
                for place, weight in inhibit[t]:
                    if marking[place] >= weight:
                        break
                else:
                    check = checks[t]
                    if check is None or self._logic_allows(t, check):
                        self._candidates = candidates | lowest
                        return t
                    continue
            if p.clock[t]:
                self._waits.pop(t, None)  # structurally disabled: only an event can change that
        self._candidates = 0
        return -1

    def _logic_allows(self, t, check):
        """Its selects and guard; a transition held back by the clock gets its wake-up time."""
        self.current = t
        try:
            if check(self):
                return True
        except _RunError as problem:
            raise _RunError("%s in %s" % (problem, self.program.transitions[t])) from None
        if self.program.clock[t]:
            wake = self._wake_up(t)
            if wake is None:
                self._waits.pop(t, None)
            else:
                self._waits[t] = wake
        return False

    def _wake_up(self, t):
        """When could time alone let t start?  (an error in its selects: poll)"""
        try:
            return self.program.wake[t](self)
        except _RunError:
            return self.now + 1

    def _next_instant(self):
        following = self._in_flight[0][0] if self._in_flight else None
        for wake in self._waits.values():
            if following is None or wake < following:
                following = wake
        return following

    def _start(self, t):
        p = self.program
        self.current = t
        self._candidates &= ~p.bit[t]
        self.started[t] += 1
        if p.clock[t]:
            self._waits.pop(t, None)
        marking = self.marking
        output = p.output[t]
        if p.plain_inputs[t]:
            for place, weight in p.enabling[t]:
                marking[place] -= weight or marking[place]  # weight 0: a reset arc, every token goes
            if output is not None:  # made from nothing: every colour false
                self.bound[output[0]] = (0,) * output[1]
        else:
            self._take(p.pre[t], output)
        written = p.writes_start[t]
        before = [self.vars[i] for i in written] if written else None
        action = p.start[t]
        try:
            duration = None if action is None else action(self)
            completion = _chk(self.now + (p.firing_time[t] if duration is None else duration))
        except (_RunError, _Fail, _RangeError) as problem:
            raise _attributed(p, t, problem) from None
        self.completion[t] = completion
        self._schedule(t, completion)
        self._candidates |= p.after_start_mask[t]
        if p.follow_start[t]:
            self._follow(p.follow_start[t])
        self._event(t, "start", written, before)

    def _schedule(self, t, completion):
        heappush(self._in_flight, (completion, self._started, t))
        self._started += 1

    #: where the tokens no select chose are taken from: the oldest first (GPenSIM: the newest, rule G6)
    _newest_first = False

    def _take(self, inputs, output):
        """Remove the input tokens: from a typed place the selected one (else the head; under
        GPenSIM's rules the newest), then the next ones in that order; those of the output
        token's colour set are OR-ed into it."""
        marking, queues, positions, bound = self.marking, self.queues, self.positions, self.bound
        newest = self._newest_first
        merged = None
        for place, weight, select, keep in inputs:
            if not weight:  # a reset arc: every token left goes, none kept or merged
                marking[place] = 0
                queues.get(place, []).clear()
                continue
            marking[place] -= weight
            if place in queues:
                queue = queues[place]
                token = queue.pop(positions[select] if select >= 0 else -1 if newest else 0)
                if keep >= 0:
                    bound[keep] = token
                rest = len(queue) - (weight - 1) if newest else 0
                if output is not None and place in output[2]:
                    mask = output[3]
                    for taken in [token] + queue[rest:rest + weight - 1]:
                        colours = taken if mask is None else tuple(  # value fields are not merged: they stay 0
                            b if m else 0 for b, m in zip(taken, mask, strict=True))
                        merged = colours if merged is None else tuple(
                            a | b for a, b in zip(merged, colours, strict=True))
                del queue[rest:rest + weight - 1]
        if output is not None:
            bound[output[0]] = merged if merged is not None else (0,) * output[1]

    def _complete(self, t):
        p = self.program
        self.current = t
        self.completion[t] = None
        marking, queues, bound = self.marking, self.queues, self.bound
        for place, weight, slot in p.post[t]:
            if place in queues:
                if marking[place] + weight > p.capacity[place]:
                    raise _RunError("queue overflow in " + p.places[place])
                queues[place].extend([bound[slot]] * weight)
            elif marking[place] + weight > p.counter_max:
                raise _RunError("token count overflow in " + p.places[place])
            marking[place] += weight
        written = p.writes_complete[t]
        before = [self.vars[i] for i in written] if written else None
        action = p.complete[t]
        if action is not None:
            try:
                action(self)
            except (_RunError, _Fail, _RangeError) as problem:
                raise _attributed(p, t, problem) from None
        self._candidates |= p.after_complete_mask[t]
        if p.follow_complete[t]:
            self._follow(p.follow_complete[t])
        self._event(t, "complete", written, before)
        callbacks = self._callbacks.get(t)
        if callbacks:
            for callback in callbacks:
                callback(self)

    def _event(self, t, kind, written, before):
        if written:
            values = self.vars
            changes = tuple((i, values[i]) for i, old in zip(written, before, strict=True) if values[i] != old)
        else:
            changes = ()
        self._emit(Event(self.program, self.now, kind, t, changes, ""))

    def _moment(self):
        """When a guard's draws are drawn again: at every instant (GPenSIM's rules: every loop)."""
        return self.now

    def _warn(self, message):
        self._emit(Event(self.program, self.now, "warn", self.current, (), self.program.warn_messages[message]))

    def _emit(self, event):
        self._events.append(event)
        if self.trace is not None:
            self.trace(event.line)


class GpensimController(Controller):
    """One controller under GPenSIM v10's loop (docs/gpensim.md, "Run-time
    rules"), for programs with `semantics = gpensim`.

    A run is a sequence of loops.  The clock is a double in TU, as GPenSIM's
    is (its sums decide which firings are due, so pnc's sums must be the
    same): it starts at `start_seconds` and grows by `clock_step` after
    every loop in which nothing completed.  One loop: the transitions enabled
    at its start are visited once, in the scan order (priority, then name),
    and each one still enabled, idle and allowed by its logic starts; then
    every firing due completes, in GPenSIM's queue order; the loop's events
    are stamped with the clock in ticks.  `run_until_ticks(until)` makes
    loops while the clock is below `until` (the first loop always runs);
    `until` None makes `max_loop` loops.  GPenSIM visits every transition in
    every loop, so the work per loop is the whole net: GPenSIM's models are
    small, and its rules leave nothing to skip."""

    _newest_first = True  # GPenSIM takes a selected token first, then the newest ones (rule G6)

    def __init__(self, program, seed=0):
        Controller.__init__(self, program, seed)
        self.now = program.start_at
        self.clock = program.start_seconds
        self.loops = 0
        self._due = []          # (completion, a double in TU, transition), in GPenSIM's queue order
        self._at_clock = 0      # events of the loops at this clock value (a zero-time cycle stops the run)

    def run_until(self, until):
        return self.run_until_ticks(None) if until is None else Controller.run_until(self, until)

    def advance_to_ticks(self, ticks):
        raise APIError("tokens at given times run under pnc's rules only (GPenSIM's loop has no such event)")

    def next_event(self):
        raise APIError("next_event is for a real-time loop under pnc's rules (GPenSIM's loop has no such event)")

    def finish(self, until):
        return self.finish_ticks(None) if until is None else Controller.finish(self, until)

    def step_ticks(self, until):
        """One loop, unless the run has reached `until` ticks (None: max_loop loops).  True if more may follow."""
        if self.error is not None or self.idle or self._reached(until):
            return False
        try:
            self._loop(until)
        except _RunError as problem:
            self.error = str(problem)
            return False
        return not (self.idle or self._reached(until))

    def _moment(self):
        return self.loops  # GPenSIM runs a pre-processor once per loop

    def _reached(self, until):
        if self.loops == 0:
            return False
        if until is None:
            return self.loops >= self.program.max_loop
        return self.clock >= until / self.program.scale

    def _loop(self, until):
        p = self.program
        self.loops += 1
        self.now = round(self.clock * p.scale)
        started = self._starts()
        completed = self._completions()
        if completed:  # the clock stays: the loop repeats at the same time
            self._at_clock += started + completed
            if self._at_clock > p.max_events:
                raise _RunError("zeno: more than %d events at one instant" % p.max_events)
            return
        self._at_clock = 0
        if not started and self._dead():
            self.idle = True
        elif p.clock_step == 0 and not started:
            self._frozen_clock(until)
        else:
            self.clock += p.clock_step

    def _frozen_clock(self, until):
        if until is not None:
            raise _RunError("GPenSIM's clock step is 0 (every firing time is 0), so its clock never reaches "
                            "stop_at: GPenSIM would loop forever")
        self.loops = self.program.max_loop

    def _dead(self):
        """Nothing in flight and nothing that time alone could let start: no more events can come."""
        if self._due:
            return False
        clock = self.program.clock
        return not any(clock[t] and self._enabled(t) for t in range(len(clock)))

    def _enabled(self, t):
        marking = self.marking
        for place, weight in self.program.enabling[t]:
            if marking[place] < weight:
                return False
        return all(marking[place] < weight for place, weight in self.program.inhibit[t])

    def _priority(self, t):
        """t's priority now: its priority variable's value (GPenSIM's priorset), else the fixed one."""
        var = self.program.priority_vars[t] if self.program.priority_vars else -1
        return self.program.priority[t] if var < 0 else self.vars[var]

    def _visit_order(self):
        """firing_start's order, from the priorities at the loop's start: a stable sort, highest first,
        of the transitions in name order (the fixed scan order when no priority changes)."""
        p = self.program
        if not p.priority_vars:
            return p.scan_order
        return sorted(p.name_order, key=lambda t: -self._priority(t))

    def _starts(self):
        p = self.program
        started = 0
        for t in [t for t in self._visit_order() if self._enabled(t)]:  # enabled at the loop's start
            if self.completion[t] is None and self._enabled(t):
                check = p.try_[t]
                if check is not None:
                    self.current = t
                    try:
                        if not check(self):
                            continue
                    except _RunError as problem:
                        raise _RunError("%s in %s" % (problem, p.transitions[t])) from None
                self._start(t)
                started += 1
        return started

    def _schedule(self, t, completion):
        """add_to_events_queue: before the first firing that completes later or at the same
        time (last in, first out), but after an equal one of higher priority when priorities exist."""
        p = self.program
        due = self.clock + (completion - self.now) / p.scale
        queue = self._due
        i = 0
        while i < len(queue):
            queued, other = queue[i]
            if due < queued:
                break
            if due == queued:
                if p.prioritised and self._priority(t) < self._priority(other):
                    i += 1
                break
            i += 1
        queue.insert(i, (due, t))

    def _completions(self):
        queue, clock = self._due, self.clock
        completed = 0
        while queue and queue[0][0] <= clock:
            self._complete(queue.pop(0)[1])
            completed += 1
        return completed

    def _flying(self):
        completion = self.completion
        return tuple((t, completion[t]) for _, t in self._due)

    def _stop_time(self, until):
        return round(self.clock * self.program.scale) if until is None else until


def run_main(program, controller_class, argv=None):
    """`python <model>.py --until T [--tokens PLACE=CSV]... [--commands CSV]`: print the trace."""
    parser = argparse.ArgumentParser(description="Run the generated controller and print its trace.")
    parser.add_argument("--until", help="stop time in TU (default: the model's stop_at)")
    parser.add_argument("--tokens", action="append", default=[], metavar="PLACE=CSV|PLACE@T1,T2",
                        help="records for a typed place; for a plain place, a CSV of time[,count] or the times")
    parser.add_argument("--commands", help="CSV of tokens for the command input place")
    parser.add_argument("--seed", type=int, default=0, help="the seed of the random draws (default 0)")
    args = parser.parse_args(argv)
    until = program.default_until if args.until is None else _parse_fixed(args.until, program.precision)
    if until is None or until < 0:
        parser.error("--until expects a time in TU with at most %d decimals" % program.precision)
    try:
        controller = controller_class(seed=args.seed)
    except APIError as problem:
        parser.error(str(problem))
    out = sys.stdout
    controller.trace = lambda line: out.write(line + "\n")
    pushes, arrivals = [], []
    if args.commands:
        if program.command_place is None:
            parser.error("this model has no command input place; use --tokens PLACE=CSV")
        pushes.append((program.command_place, args.commands))
    for item in args.tokens:
        at = item.find("@") if "@" in item and ("=" not in item or item.find("@") < item.find("=")) else -1
        place = item[:at] if at >= 0 else item.partition("=")[0]
        if place not in program.places:
            parser.error("--tokens: %r is not a place%s" % (place, _close(place, program.places)))
        if at >= 0 or program.places.index(place) not in program.typed:
            try:
                arrivals += program.read_arrivals(place, item[at + 1:]) if at >= 0 else \
                    program.read_arrivals_csv(place, item.partition("=")[2])
            except APIError as problem:
                parser.error(str(problem))
        else:
            pushes.append((place, item.partition("=")[2]))
    if arrivals and program.semantics == "gpensim":
        parser.error("--tokens PLACE@T: tokens at given times run under pnc's rules only, not GPenSIM's")
    for place, path in pushes:
        try:
            tokens = program.read_tokens_csv(place, path)
        except APIError as problem:
            parser.error(str(problem))
        refused = [i for i, token in enumerate(tokens) if not controller.push(place, token)]
        if refused:
            sys.stderr.write(refusal_note(place, len(tokens), refused) + "\n")
    for tick, place, count in sorted(arrivals):
        if tick >= until:
            break
        controller.advance_to_ticks(tick)
        controller.add_tokens(place, count)
    controller.run_until_ticks(until)
    controller.finish_ticks(until)
    return 0
