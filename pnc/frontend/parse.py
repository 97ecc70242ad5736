"""Parsing pnc's DSL: one file's text -> its syntax objects (pnc.frontend.syntax).

The Lark grammar is grammar/pnc.lark.  Syntax errors become `PncError`s with
a readable "expected ..." list and, for the typical mistakes in `MISTAKES`, a
message written for people.  Reading files, following `import`s and the
other input formats are pnc.frontend.load's.
"""

from __future__ import annotations

import difflib
import re
from functools import lru_cache

from lark import Lark, Token, Tree, UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from pnc.errors import Diagnostic, PncError, Span, register_source
from pnc.resources import cache_dir, data_dir
from pnc.frontend.syntax import ParsedFile, TreeBuilder


@lru_cache(maxsize=1)
def grammar() -> Lark:
    """The LALR parser.  Building its tables costs more CPU than the rest of
    `pnc check` together, so they are pickled into pnc's cache folder; Lark
    keys the file by the grammar's and options' digest and rebuilds when they
    change (or when the file is unreadable, as while another process writes it)."""
    import lark

    text = (data_dir("grammar") / "pnc.lark").read_text(encoding="utf-8")
    folder = cache_dir()  # None: no folder pnc may trust with a pickle, so the tables are built afresh
    cache = False if folder is None else str(folder / f"grammar-lark{lark.__version__}.pickle")
    return Lark(text, parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=True, cache=cache, transformer=_NamesAsTokens())


class _NamesAsTokens:
    """Run by Lark as it parses: an `element_name` (a place, a transition, a module...) becomes its
    one token, retyped ELEMENT_NAME, instead of a Tree, and so does a place declared without a type
    or a capacity.  A big net is mostly names, and a Tree costs Lark a node and a position
    propagation, and `build_syntax` a visit, for what the token already says; `build_syntax` turns
    these tokens into `Named`s."""

    @staticmethod
    def element_name(children):
        token = children[0]
        token.type = ELEMENT_NAME  # in place: the lexer made it for this parse alone (a copy costs as much as the Tree)
        return token

    @staticmethod
    def place_decl(children):
        name, type_name, _capacity = children
        return name if type_name is None else Tree("place_decl", children)


#: the type of the tokens `_NamesAsTokens` leaves in Lark's tree
ELEMENT_NAME = "ELEMENT_NAME"


def parse_text(text: str, filename: str) -> ParsedFile:
    """One file's text -> its syntax objects (raises PncError on a syntax error)."""
    register_source(filename, text)
    try:
        tree = grammar().parse(text)
    except UnexpectedInput as problem:
        raise PncError([syntax_diagnostic(problem, text, filename), *unclosed_block_notes(problem, text, filename)]
                       ) from None
    return ParsedFile(filename, build_syntax(tree, TreeBuilder(filename)))


# --------------------------------------------------------------------------
# Limits: what the later phases (recursive over the tree) can take

#: levels of the parse tree (blocks, operators, terms of a sum: about two per nested `if`).  The
#: tree builder, the type checker, the constant folder and the code generators walk the tree
#: recursively, about three Python frames a level, so this keeps them inside Python's default
#: recursion limit with room to spare.
MAX_NESTING = 200
#: int64 has 19 digits; a literal longer than this is out of range whatever its digits
MAX_INT_DIGITS = 19
MAX_DECIMAL_CHARS = 40


def build_syntax(tree: Tree, builder: TreeBuilder):
    """Lark's tree -> syntax objects, bottom up with an explicit stack, so no tree is too deep for
    this walk; on the way down it gives a located error for nesting deeper than MAX_NESTING (the
    later phases recurse) and for a number no int64 can hold (rather than Python's 4300-digit
    limit), before the rule that reads the number runs.

    One dict look-up and one call per node: Lark's own Transformer builds a `v_args` wrapper per
    node and recurses through generators, which cost more than the rules themselves on a big file
    (bench/unconnected.py)."""
    rules: dict[str, object] = {}
    values: list = []  # the built subtrees, in order, of the nodes being built
    # (node, depth, None) to build; (node, -k, its children) once its k subtrees are pushed
    stack: list[tuple[Tree, int, list | None]] = [(tree, 1, None)]
    while stack:
        node, depth, built = stack.pop()
        if depth > 0:
            if depth > MAX_NESTING:
                raise PncError(Diagnostic("error", f"nesting deeper than {MAX_NESTING} levels (blocks, operators "
                                          "or terms of one expression)", _node_span(node, builder.file),
                                          "split the expression or the blocks (a const, a second logic block)"))
            built, subtrees = _leaves_built(node.children, builder)
            if subtrees:  # build them first, then come back to this node
                stack.append((node, -len(subtrees), built))
                stack.extend([(child, depth + 1, None) for child in reversed(subtrees)])
                continue
        else:
            done = values[depth:]
            del values[depth:]
            if len(done) == len(built):
                built = done
            else:  # the subtrees' places among the tokens (and Nones)
                subtree = iter(done)
                built = [next(subtree) if isinstance(child, Tree) else child for child in built]
        rule = rules.get(node.data) or rules.setdefault(node.data, _rule(builder, node.data))
        values.append(rule(node.meta, built))
    return values[0]


def _leaves_built(children: list, builder: TreeBuilder) -> tuple[list, list[Tree]]:
    """A node's children with its names made `Named` and its numbers checked, and its subtrees."""
    built, subtrees = [], []
    for child in children:
        if isinstance(child, Tree):
            subtrees.append(child)
        elif child is not None:
            if child.type == ELEMENT_NAME:
                child = builder.element_name(child)
            elif child.type in _NUMBERS:
                _check_number(child, builder.file)
        built.append(child)
    return built, subtrees


def _rule(builder: TreeBuilder, name: str):
    method = getattr(builder, name, None)
    return method or (lambda meta, children: builder.__default__(name, children, meta))


_NUMBERS = frozenset({"INT", "DECIMAL"})


def _check_number(token: Token, filename: str) -> None:
    digits = token.lstrip("+-").lstrip("0")
    if token.type == "INT" and len(digits) > MAX_INT_DIGITS or token.type == "DECIMAL" and len(token) > MAX_DECIMAL_CHARS:
        shown = token if len(token) <= 30 else f"{token[:12]}...{token[-6:]} ({len(token)} characters)"
        raise PncError(Diagnostic("error", f"the number {shown} is outside the 64-bit range of pnc numbers",
                                  Span(filename, token.line, token.column, token.end_line, token.end_column),
                                  f"ints and fixed-point values (scaled by 10^precision) are int64: at most "
                                  f"{INT64_MAX:,}"))


def _node_span(node: Tree, filename: str) -> Span:
    meta = node.meta
    if getattr(meta, "empty", True):
        return Span(filename, 1, 1)
    return Span(filename, meta.line, meta.column, meta.line, meta.column + 1)


# --------------------------------------------------------------------------
# Syntax errors

#: terminals that are not a fixed string, in words
TERMINAL_WORDS = {
    "NAME": "a name",
    "QUOTED_NAME": "a quoted name",
    "STRING": 'a string "..."',
    "INT": "an integer",
    "DECIMAL": "a decimal number",
    "COMPARE": "a comparison",
    "ADD_OP": "'+' or '-'",
    "MUL_OP": "'*', '/' or 'mod'",
    "$END": "end of file",
}

END_INSIDE_BLOCK = "the file ends inside a block: a '}' is missing"

#: typical mistakes: message -> example inputs that fail in the same parser
#: state.  tests/test_errors.py loops over this table.
MISTAKES: dict[str, list[str]] = {
    "missing ';' at the end of the list": [
        "module m { places a transitions t; }",
        "module m { transitions t places a; }",
        "module m { places a, b }",
        "module m { places a arcs { } }",
        "module m { places a inhibitors { } }",
        "module m { places a ports a; }",
        "module m { places a var x: int = 0; }",
        "module m { places a logic t { } }",
        "module m { transitions t arcs { } }",
        "module m { transitions t }",
        "module m { ports in a }",
        "model x { modules m }",
    ],
    "missing ';' at the end of the arc chain": [
        "module m { arcs { p -> t -> q q -> t; } }",
        "module m { arcs { p -> t q -> t; } }",
        "module m { arcs { p -> t * 2 q -> t; } }",
        "module m { arcs { p -> t -> q } }",
        "module m { inhibitors { p -o t q -o t; } }",
    ],
    "missing ';' at the end of the statement": [
        "dynamics { stop_at = 1 }",
        "dynamics { m0 = { p: 1 } ft = { t: 1 }; }",
        "var x: int = 0 }",
        "var x: int = 0 var y: int = 0;",
        "var x: int = 0 module m { }",
        "logic t { guard true }",
        "logic t { guard true on start { } }",
        "logic t { on start { x = 1 } }",
        "logic t { on start { x = 1 y = 2; } }",
    ],
    "names with '+', '-' or other signs must be quoted: 'pHNa+'": [
        "module m { places p+; }",
        "module m { places p, p+; }",
        "module m { transitions t-ON; }",
        "module m { places p-; }",
    ],
    "arcs are written in a block: arcs { p -> t; }": [
        "module m { arcs p -> t; }",
    ],
    "an arc needs '->' (or '-o' for an inhibitor) between a place and a transition": [
        "module m { arcs { p t; } }",
        "module m { arcs { p => t; } }",
    ],
    "an inhibitor arc is written 'p -o t'": [
        "module m { inhibitors { p -> t; } }",
    ],
    "a weight is written after '*', like p -> t * 2": [
        "module m { arcs { p -> t 2; } }",
        "module m { inhibitors { p -o t 2; } }",
    ],
    "map entries are written name: value (GPenSIM's 'p', 1 pairs become p: 1)": [
        "dynamics { m0 = { 'pStart', 1 }; }",
        "dynamics { m0 = { pStart = 1 }; }",
        "dynamics { ft = { tA: 1, 'tB', 2 }; }",
    ],
    "a block ends with '}'; no ';' after it": [
        "module m { arcs { p -> t; }; }",
        "module m { places p; };",
        "logic t { on start { x = 1; }; }",
    ],
    "a range is written LO .. HI": [
        "var x: fixed = 0 in 0 to 5;",
        "var x: fixed = 0 in 0, 5;",
    ],
    "m0, ft and ip take a map in braces, like m0 = { pStart: 1 };": [
        "dynamics { m0 = pStart: 1; }",
        "dynamics { ft = tA: 1; }",
    ],
    "'==' compares; '=' only assigns a variable in 'on start' or 'on complete'": [
        "logic t { guard x = 1; }",
        "logic t { select c from p where c.a = 1; }",
    ],
    "a statement assigns with '=' (x = 1;); '==' only compares": [
        "logic t { on start { x == 1; } }",
        "logic t { on complete { if a { x == 1; } } }",
    ],
    "a property is AG <condition>, EF <condition> or bound(place, ...); other temporal operators are not "
    "supported": [
        "property q: AF tokens(p) >= 1;",
        "property q: tokens(p) <= 1;",
        "property q: A G tokens(p) <= 1;",
    ],
    "a declaration is expected here (module, model, dynamics, logic, enum, token, const, var, import, precision "
    "or property)": [
        "places a;",
        "transitions t;",
        "arcs { }",
    ],
    END_INSIDE_BLOCK: [
        "module m { places a;",
        "module m { places a; transitions t;",
        "module m {",
        "dynamics { stop_at = 1;",
        "logic t { on start { x = 1; }",
    ],
}


#: mistakes seen in the text at the error rather than in the parser state:
#: message (its start) -> example inputs.  `_text_mistake` recognises them;
#: tests/test_errors.py loops over this table too.
TEXT_MISTAKES: dict[str, list[str]] = {
    "pn comments start with '#'": [
        "// the head\nmodule m { places p; }",
        "module m { places p; // the place\n}",
        "module m { /* the place */ places p; }",
    ],
    "unknown keyword": [
        "module m { transition t; }",
        "module m { place p; }",
        "module m { places p; inhibitor { p -o t; } }",
        "dynamic { stop_at = 1; }",
        "modul m { }",
    ],
    "pn has no power operator": [
        "dynamics { m0 = { p: 10**30 }; }",
        "const N = 2 ** 8;",
        "const N = 2^8;",
    ],
    "an unquoted name is ASCII letters, digits and '_'": [
        "module m { places pÉtat; }",
        "module m { transitions tÜber, t2; }",
        "module m { places État; }",
    ],
    "'==' compares; '=' only assigns": [
        "logic t { guard x + 1 = 2; }",
        "logic t { guard tokens(p) = 2; }",
        "logic t { guard (x = 1); }",
        "logic t { on start { if x = 1 { x = 2; } } }",
        "logic t { on start { if x > 0 and y = 1 { x = 2; } } }",
    ],
    "a time or number takes no unit": [
        "dynamics { ft = { t: 2s }; }",
        "dynamics { ft = { t: 2 TU }; }",
        "dynamics { stop_at = 10s; }",
        "logic t { firing_time = 2 ms; }",
        "dynamics { ft = { t: 0.5 sec }; }",
    ],
    "a time or number is written without quotes": [
        'dynamics { ft = { t: "2 ms" }; }',
        'dynamics { ft = { t: "2" }; }',
        'dynamics { stop_at = "10 s"; }',
    ],
    "an enum member is written without quotes": [
        'logic t { guard x == "red"; }',
        'logic t { select c from p where c.kind == "cola"; }',
        'logic t { on start { x = "red"; } }',
    ],
    "curly quotes": [
        "module m \u201ccell\u201d { places p; }",
        "module m { places \u2018p\u2019; }",
    ],
}

#: words written after a number as if it had a unit (`2s`, `2 TU`, `0.5 sec`)
UNITS = {"s", "sec", "secs", "second", "seconds", "ms", "msec", "us", "µs", "ns", "min", "mins", "minute",
         "minutes", "h", "hr", "hrs", "hour", "hours", "tu", "tus", "tick", "ticks"}
_UNIT_TEXT = re.compile(r"^\s*-?\d+(\.\d+)?\s*([A-Za-zµ]+)?\s*$")
CURLY_QUOTES = {"\u201c": '"', "\u201d": '"', "\u201e": '"', "\u2018": "'", "\u2019": "'", "\u201a": "'"}

#: the first characters of a name, and of a whole word, for the hints
_WORD = re.compile(r"[^\W]+")
_NUMBER_BEFORE = re.compile(r"(\d+)\s*$")
_NUMBER_AFTER = re.compile(r"^\s*(\d+)")
INT64_MAX = 2**63 - 1


def _text_mistake(problem: UnexpectedInput, text: str, span: Span) -> Diagnostic | None:
    """A typical mistake recognised from the characters at the error."""
    position = _error_position(problem)
    if position is None:
        return None
    at = text[position:position + 2]
    if at in ("//", "/*"):
        where = Span(span.file, span.line, span.column, span.line, span.column + 2)
        return Diagnostic("error", f"pn comments start with '#', not '{at}'", where,
                          "write # a comment  (GPenSIM's MATLAB '%' works too)")
    if at[:1] == "^" or (at[:1] == "*" and text[position - 1:position] == "*"):
        return _power_operator(text, position, span)
    if at[:1] in CURLY_QUOTES:
        return _curly_quote(at[:1], span)
    if at[:1] and not at[:1].isascii() and at[:1].isalpha():
        return _non_ascii_name(text, position, span)
    if isinstance(problem, UnexpectedToken):
        return _token_mistake(problem, text, position, span)
    return None


def _token_mistake(problem: UnexpectedToken, text: str, position: int, span: Span) -> Diagnostic | None:
    """`=` where a comparison fits, a unit after a number, a quoted time, a misspelt keyword."""
    token, accepts = problem.token, set(problem.accepts)
    if token.type == "EQUAL" and "COMPARE" in accepts:
        return Diagnostic("error", "'==' compares; '=' only assigns a variable in 'on start' or 'on complete' "
                          "(found '=')", span, "write == to compare: x == 1")
    if token.type == "NAME" and str(token).lower() in UNITS and _NUMBER_END.search(text[:position]):
        number = _NUMBER_END.search(text[:position]).group(1)
        return Diagnostic("error", f"a time or number takes no unit: '{token}' after {number}", span,
                          f"write {number}: firing times and stop_at are in TU, the model's one unit of time "
                          "(a TU is whatever the model means by it; `precision` sets its decimals)")
    if token.type == "STRING" and {"INT", "DECIMAL"} & accepts:
        match = _UNIT_TEXT.match(str(token)[1:-1])
        if match:
            number = str(token)[1:-1].strip().split()[0].rstrip("abcdefghijklmnopqrstuvwxyzµABCDEFGHIJKLMNOPQRSTUVWXYZ")
            return Diagnostic("error", f"a time or number is written without quotes (found {token})", span,
                              f"write {number}" + (" (in TU, the model's one unit of time: no unit is written)"
                                                   if match.group(2) else ""))
    if token.type == "STRING" and "NAME" in accepts and re.fullmatch(r"[A-Za-z_]\w*", str(token)[1:-1]):
        member = str(token)[1:-1]
        return Diagnostic("error", f"an enum member is written without quotes (found {token})", span,
                          f"write {member}: a string is only a title or a warn/fail message")
    if token.type == "NAME":
        return _misspelt_keyword(problem, span)
    return None


_NUMBER_END = re.compile(r"(-?\d+(?:\.\d+)?)\s*$")


def _curly_quote(char: str, span: Span) -> Diagnostic:
    straight = CURLY_QUOTES[char]
    what = "a string" if straight == '"' else "a quoted name"
    where = Span(span.file, span.line, span.column, span.line, span.column + 1)
    return Diagnostic("error", f"curly quotes ({char}) are not pn quotes", where,
                      f"{what} is written with straight quotes: {straight}...{straight} (an editor's 'smart "
                      "quotes' turn them curly)")


def _error_position(problem: UnexpectedInput) -> int | None:
    if isinstance(problem, UnexpectedCharacters):
        return problem.pos_in_stream
    token = getattr(problem, "token", None)
    if token is None or token.type == "$END" or token.start_pos is None:
        return None
    return token.start_pos


def _power_operator(text: str, position: int, span: Span) -> Diagnostic:
    operator = "^" if text[position] == "^" else "**"
    start = position if operator == "^" else position - 1
    base = _NUMBER_BEFORE.search(text[:start])
    exponent = _NUMBER_AFTER.match(text[start + len(operator):])
    hint = "write the value as a number, e.g. 1000 for 10**3"
    if base and exponent and len(exponent.group(1)) < 4 and len(base.group(1)) <= MAX_INT_DIGITS:
        value = int(base.group(1)) ** int(exponent.group(1))
        written = f"{base.group(1)}{operator}{exponent.group(1)}"
        hint = (f"write {written} as {value}" if value <= INT64_MAX else
                f"{written} is outside pnc's numbers, which are 64-bit integers (at most {INT64_MAX:,})")
    column = span.column - (position - start)
    where = Span(span.file, span.line, column, span.line, column + len(operator))
    return Diagnostic("error", f"pn has no power operator '{operator}'", where, hint)


def _non_ascii_name(text: str, position: int, span: Span) -> Diagnostic:
    start = position
    while start > 0 and (text[start - 1].isalnum() or text[start - 1] == "_"):
        start -= 1
    name = _WORD.match(text, start).group(0)
    line_start = text.rfind("\n", 0, start) + 1
    where = Span(span.file, span.line, start - line_start + 1, span.line, start - line_start + 1 + len(name))
    return Diagnostic("error", f"an unquoted name is ASCII letters, digits and '_'; '{name}' must be quoted", where,
                      f"write '{name}' (a quoted name may hold any character but ' and a line break)")


def _misspelt_keyword(problem: UnexpectedToken, span: Span) -> Diagnostic | None:
    """A name where only keywords fit, close to one of them: `transition t;`."""
    if "NAME" in problem.accepts or "QUOTED_NAME" in problem.accepts:
        return None
    keywords = [word.strip("'") for word in map(_terminal_word, problem.accepts) if word.startswith("'")]
    keywords = [k for k in keywords if k.isidentifier()]
    close = difflib.get_close_matches(str(problem.token), keywords, n=1, cutoff=0.75)
    if not close:
        return None
    return Diagnostic("error", f"unknown keyword '{problem.token}'; did you mean '{close[0]}'?", span,
                      f"expected {expected_words(problem.accepts)}")


def _ends_inside_a_block(problem: UnexpectedInput) -> bool:
    return (isinstance(problem, UnexpectedToken) and problem.token.type == "$END"
            and "RBRACE" in problem.accepts)


def unclosed_block_notes(problem: UnexpectedInput, text: str, filename: str) -> list[Diagnostic]:
    """Where the block that the end of the file leaves open began."""
    if not _ends_inside_a_block(problem):
        return []
    opened = _open_braces(text)
    if not opened:
        return []
    line, column = opened[-1]
    return [Diagnostic("note", "this '{' has no matching '}'", Span(filename, line, column, line, column + 1))]


def _open_braces(text: str) -> list[tuple[int, int]]:
    """The (line, column) of each '{' still open at the end of `text`,
    skipping comments, strings and quoted names."""
    opened: list[tuple[int, int]] = []
    for number, line in enumerate(text.splitlines(), 1):
        quote = None
        for column, char in enumerate(line, 1):
            if quote:
                quote = None if char == quote else quote
            elif char in "\"'":
                quote = char
            elif char in "#%":
                break
            elif char == "{":
                opened.append((number, column))
            elif char == "}" and opened:
                opened.pop()
    return opened


def syntax_diagnostic(problem: UnexpectedInput, text: str, filename: str) -> Diagnostic:
    span = _problem_span(problem, text, filename)
    written = _text_mistake(problem, text, span)
    if written:
        return written
    if isinstance(problem, UnexpectedCharacters):
        char = text[problem.pos_in_stream] if problem.pos_in_stream < len(text) else ""
        if char == '"':
            return Diagnostic("error", "unterminated string", span, 'a string ends with " on the same line')
        return Diagnostic("error", f"unexpected character {char!r}", span,
                          f"expected {expected_words(problem.allowed)}" if problem.allowed else None)
    expected = expected_words(getattr(problem, "accepts", None) or problem.expected)
    label = _typical_mistake(problem)
    if not label and _ends_inside_a_block(problem):
        label = END_INSIDE_BLOCK
    found = _describe(problem.token) if isinstance(problem, UnexpectedToken) else "input"
    if label:
        if label.startswith("missing ';'"):
            span = _after_previous_token(problem, span)
        return Diagnostic("error", f"{label} (found {found})", span, f"expected {expected}")
    return Diagnostic("error", f"unexpected {found}; expected {expected}", span)


def _after_previous_token(problem: UnexpectedInput, fallback: Span) -> Span:
    """Where a missing terminator belongs: right after what was parsed last
    (the next token may be lines further down)."""
    stack = getattr(problem.state, "value_stack", None) or []
    last = stack[-1] if stack else None
    meta = getattr(last, "meta", None)
    end_line = getattr(last, "end_line", None) or (getattr(meta, "end_line", None) if meta else None)
    end_column = getattr(last, "end_column", None) or (getattr(meta, "end_column", None) if meta else None)
    if not end_line or not end_column:
        return fallback
    return Span(fallback.file, end_line, end_column)


def _typical_mistake(problem: UnexpectedInput) -> str | None:
    """The MISTAKES label whose example fails in the same parser state, with
    the same expected set, on the same kind of token.

    Like Lark's `match_examples`, but it compares only the state on top of
    the stack: Lark's also compares the stack depth, which differs between
    the first and a later element of any list."""
    if not isinstance(problem, UnexpectedToken) or problem.state is None:
        return None
    for label, position, accepts, token_type in _example_failures():
        if (position, accepts, token_type) == (problem.state.position, frozenset(problem.accepts),
                                               problem.token.type):
            return label
    return None


@lru_cache(maxsize=1)
def _example_failures() -> tuple[tuple[str, int, frozenset, str], ...]:
    failures = []
    for label, examples in MISTAKES.items():
        for example in examples:
            try:
                grammar().parse(example)
            except UnexpectedToken as failure:
                failures.append((label, failure.state.position, frozenset(failure.accepts), failure.token.type))
            else:
                raise AssertionError(f"the MISTAKES example {example!r} parses")
    return tuple(failures)


def _problem_span(problem: UnexpectedInput, text: str, filename: str) -> Span:
    token = getattr(problem, "token", None)
    if token is not None and token.type == "$END" or getattr(problem, "line", -1) in (-1, None):
        lines = text.splitlines() or [""]
        return Span(filename, len(lines), len(lines[-1]) + 1)
    if token is not None and token.end_column and token.end_line == token.line:
        return Span(filename, token.line, token.column, token.line, token.end_column)
    return Span(filename, problem.line, problem.column)


def _describe(token) -> str:
    if token.type == "$END":
        return "end of file"
    if token.type in ("NAME", "QUOTED_NAME"):
        return f"name {str(token)!r}" if token.type == "NAME" else f"name {token}"
    if token.type in ("INT", "DECIMAL"):
        return f"number {token}"
    if token.type == "STRING":
        return f"string {token}"
    return f"'{token}'"


def expected_words(terminals) -> str:
    words = sorted({_terminal_word(t) for t in terminals}, key=lambda w: (w.startswith("'"), w))
    if len(words) > 12:
        words = words[:12] + ["..."]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


@lru_cache(maxsize=None)
def _terminal_word(name: str) -> str:
    if name in TERMINAL_WORDS:
        return TERMINAL_WORDS[name]
    for terminal in grammar().terminals:
        if terminal.name == name and terminal.pattern.type == "str":
            return f"'{terminal.pattern.value}'"
    return name.lower()
