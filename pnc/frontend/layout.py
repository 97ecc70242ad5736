"""The canonical layout of `.pn` source (`pnc fmt`), comments kept.

The text is parsed with pnc's own grammar, keeping every token and every
comment, and written again token by token:

- a block (`module`, `arcs`, `inhibitors`, `logic`, `on start`, `dynamics`,
  `token`, `model`, an `if` body) opens at the end of its line; its contents
  are indented by four spaces, one statement per line, and it closes on a
  line of its own (`} else {` stays together);
- a short block stays on one line: `arcs { p -> t; }`, `on start { k = k + 1; }`
  when it holds one statement, no block, no comment, is not part of an
  `if ... else` and fits (SHORT_BLOCK_RULES; a module and `dynamics` always
  open);
- a map, a token literal and an enum stay on one line: `{ pIdle: 1, pRun: 0 }`
  (an enum is a statement of its own: the next one starts a new line);
- one space around operators, arrows and `=`, after `,` and `:`, none
  inside `(...)` and `[...]`, around `.` or after a unary minus;
- a line longer than MAX_WIDTH is wrapped after a comma, before `and`, `or`,
  a `+` or `-`, or after a property's `:`, the rest indented one more level;
  a break outside brackets wins over one inside them (a list of token
  literals wraps between the literals, not inside one);
- a comment stays where it was: at the end of the line of the token before
  it, or on a line of its own before the token after it; a blank line
  written between two statements stays (one, however many there were), and
  top-level blocks are separated by one.

The result is idempotent, and `format_source` proves before returning that
the new text parses to the very same syntax tree as the old one: formatting
can change how a model looks, never what it says.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from functools import lru_cache

from lark import Lark, Token, Tree, UnexpectedInput

from pnc.errors import PncError, error, register_source
from pnc.frontend.parse import grammar, syntax_diagnostic, unclosed_block_notes
from pnc.resources import data_dir

INDENT = "    "
MAX_WIDTH = 100

#: rules whose braces are blocks: contents on their own lines
BLOCK_RULES = {"module_def", "template_def", "arcs_block", "inhibitors_block", "dynamics_def", "logic_def",
               "block", "record_def", "model_def"}
#: blocks that stay on one line when they are short (see `_short_blocks`)
SHORT_BLOCK_RULES = {"arcs_block", "inhibitors_block", "logic_def", "block", "record_def", "model_def"}
#: no space before these; none after the openers
TIGHT_BEFORE = {",", ";", ":", ")", "]", "."}
TIGHT_AFTER = {"(", "[", "."}
#: rules in which "(" follows its name without a space
CALL_RULES = {"call", "token_count", "fireable", "place_bound", "template_def", "instance_def"}


class _Comments:
    """Collects the comments the lexer skips (Lark's `lexer_callbacks`)."""

    def __init__(self) -> None:
        self.found: list[Token] = []

    def __call__(self, token: Token) -> Token:
        self.found.append(token)
        return token


@lru_cache(maxsize=1)
def _parser() -> tuple[Lark, _Comments]:
    comments = _Comments()
    text = (data_dir("grammar") / "pnc.lark").read_text(encoding="utf-8")
    parser = Lark(text, parser="lalr", lexer="contextual", propagate_positions=True, maybe_placeholders=True,
                  keep_all_tokens=True, lexer_callbacks={"COMMENT": comments})
    return parser, comments


def _tokens(tree: Tree, rule: str = "start"):
    """(token, the rule it belongs to) in source order."""
    for child in tree.children:
        if isinstance(child, Tree):
            yield from _tokens(child, child.data)
        elif isinstance(child, Token):
            yield child, rule


@dataclass
class _Writer:
    lines: list[str] = field(default_factory=list)
    current: str = ""
    depth: int = 0
    continuation: bool = False   # the current line continues a wrapped statement
    blank_pending: bool = False  # a blank line before the next line
    previous: tuple[Token, str] | None = None
    inline_until: int = -1  # index of the `}` that closes the short block being written on one line
    trailing: dict[int, int] = field(default_factory=dict)  # line index -> where its trailing comment starts

    def indent(self) -> str:
        return INDENT * (self.depth + (1 if self.continuation else 0))

    def end_line(self) -> None:
        if self.current:
            self.lines.append(self.current.rstrip())
            self.current = ""

    def start_line(self) -> None:
        """Before the first token of a new line: the blank line, the indent."""
        if self.blank_pending and self.lines and not self.lines[-1].endswith("{"):
            self.lines.append("")
        self.blank_pending = False
        self.current = self.indent()

    def put(self, text: str, space: bool) -> None:
        if not self.current:
            self.start_line()
        elif space:
            self.current += " "
        self.current += text

    def comment(self, token: Token, trailing: bool) -> None:
        text = str(token).rstrip()
        if trailing and (self.current or self.lines):
            if self.current:
                self.trailing[len(self.lines)] = len(self.current.rstrip())
                self.current = self.current.rstrip() + "  " + text
                self.end_line()
                self.continuation = self.continuation or not self._ended_statement()
            else:
                self.trailing[len(self.lines) - 1] = len(self.lines[-1])
                self.lines[-1] += "  " + text
            return
        inside = bool(self.current.strip()) or not self._ended_statement()
        self.end_line()
        self.continuation = self.continuation or inside  # within a statement: indented as its rest
        self.start_line()
        self.current += text
        self.end_line()

    def aligned(self) -> list[str]:
        """The lines, with the trailing comments of consecutive lines in one
        column (as gofmt does), two spaces after the longest code."""
        lines = list(self.lines)
        runs: list[list[int]] = []
        for index in sorted(self.trailing):
            if runs and runs[-1][-1] == index - 1:
                runs[-1].append(index)
            else:
                runs.append([index])
        for run in runs:
            column = max(self.trailing[i] for i in run) + 2
            for i in run:
                code, comment = lines[i][:self.trailing[i]], lines[i][self.trailing[i]:].lstrip()
                lines[i] = code.ljust(column) + comment
        return lines

    def _ended_statement(self) -> bool:
        return self.previous is None or str(self.previous[0]) in (";", "{", "}")


def _space_before(previous: tuple[Token, str] | None, token: Token, rule: str) -> bool:
    if previous is None:
        return False
    before, before_rule = previous
    text, before_text = str(token), str(before)
    if text in TIGHT_BEFORE or before_text in TIGHT_AFTER:
        return False
    if text == "(" and rule in CALL_RULES:
        return False
    if text == "[" and rule in ("place_decl", "array_def", "element"):
        return False
    if before_text == "-" and before_rule in ("negate", "signed_number"):
        return False
    return True


def _blank_between(source_lines: list[str], after_line: int, before_line: int) -> bool:
    """Whether the source has an empty line strictly between two lines (1-based)."""
    return any(not source_lines[n - 1].strip() for n in range(after_line + 1, before_line))


def layout(text: str, filename: str = "<text>") -> str:
    """The canonical layout of one file's text (see the module docstring)."""
    parser, comments = _parser()
    comments.found = []
    register_source(filename, text)
    try:
        tree = parser.parse(text)
    except UnexpectedInput as problem:
        raise PncError([syntax_diagnostic(problem, text, filename),
                        *unclosed_block_notes(problem, text, filename)]) from None
    source_lines = text.splitlines()
    pending = sorted(comments.found, key=lambda c: c.start_pos)
    tokens = list(_tokens(tree))
    chunks = _chunk_lengths(tokens)
    short = _short_blocks(tokens, [c.start_pos for c in pending])
    out = _Writer()
    last_line = 0
    for index, (token, rule) in enumerate(tokens):
        while pending and pending[0].start_pos < token.start_pos:
            comment = pending.pop(0)
            trailing = out.previous is not None and comment.line == out.previous[0].end_line
            if not trailing and (_blank_between(source_lines, last_line, comment.line) and last_line):
                out.blank_pending = True
            out.comment(comment, trailing)
            last_line = comment.end_line or comment.line
        following = tokens[index + 1][0] if index + 1 < len(tokens) else None
        if index in short and len(out.current) + 1 + short[index][1] <= MAX_WIDTH:
            out.inline_until = short[index][0]
        _write_token(out, token, rule, following, source_lines, last_line, chunks.get(index), index)
        last_line = token.end_line or token.line
    for comment in pending:  # after the last token
        trailing = out.previous is not None and comment.line == out.previous[0].end_line
        if not trailing and _blank_between(source_lines, last_line, comment.line):
            out.blank_pending = True
        out.comment(comment, trailing)
        last_line = comment.line
    out.end_line()
    return "\n".join(out.aligned()) + "\n" if out.lines else ""


def _break_rank(tokens, index: int) -> int | None:
    """Whether a wrapped line may start here, and how loosely the text binds
    there (lower: looser): after a comma or a property's `:` (0), at an `or`
    (1), an `and` (2), a binary `+`/`-` (3); None where it may not."""
    if index == 0:
        return None
    (token, rule), (before, before_rule) = tokens[index], tokens[index - 1]
    if str(before) == "," or (str(before) == ":" and before_rule == "property_def"):
        return 0
    if str(token) == "or" and rule == "binary_or":
        return 1
    if str(token) == "and" and rule == "binary_and":
        return 2
    if token.type == "ADD_OP" and rule == "binary":
        return 3
    return None


def _rendered_lengths(tokens) -> list[int]:
    """Each token's width in the layout, with the space before it."""
    return [len(str(token)) + (1 if index and _space_before(tokens[index - 1], token, rule) else 0)
            for index, (token, rule) in enumerate(tokens)]


def _chunk_lengths(tokens) -> dict[int, int]:
    """For each place a line may break: how long the text is from there to
    the next place that binds as loosely or looser (shallower in brackets,
    or as shallow with a lower rank; or the end of the statement), for
    greedy filling. Measuring so keeps a bracketed item, or an operand of an
    `and`, whole: it goes to the next line as one piece."""
    widths = _rendered_lengths(tokens)
    breaks: list[tuple[int, tuple[int, int]]] = []  # (index, (bracket depth, rank)) still open
    lengths: dict[int, int] = {}
    depth = 0
    for index, (token, rule) in enumerate(tokens):
        text = str(token)
        ends = text == ";" or (text in "{}" and rule in BLOCK_RULES)
        rank = _break_rank(tokens, index)
        if rank is not None or ends:
            level = (depth, rank if rank is not None else -1)
            for start, start_level in breaks:
                if ends or level <= start_level:
                    lengths[start] = sum(widths[start:index]) - widths[start] + len(str(tokens[start][0]))
            breaks = [] if ends else [(s, lv) for s, lv in breaks if lv < level] + [(index, level)]
        if text in "([{" and rule not in BLOCK_RULES:
            depth += 1
        elif text in ")]}" and rule not in BLOCK_RULES:
            depth -= 1
    for start, _ in breaks:
        lengths[start] = sum(widths[start:]) - widths[start] + len(str(tokens[start][0]))
    return lengths


def _short_blocks(tokens, comment_positions: list[int]) -> dict[int, tuple[int, int]]:
    """The blocks that may stay on one line: for the index of each one's `{`,
    the index of its `}` and the width of `{ ... }`. Such a block holds
    exactly one statement, no block and no comment, and is not part of an
    `if ... else` (both branches open, so they line up)."""
    found: dict[int, tuple[int, int]] = {}
    widths = _rendered_lengths(tokens)
    opened: list[int] = []
    for index, (token, rule) in enumerate(tokens):
        if rule not in BLOCK_RULES or str(token) not in "{}":
            continue
        if str(token) == "{":
            opened.append(index)
            continue
        start = opened.pop()
        inner = tokens[start + 1:index]
        statements = sum(1 for t, r in inner if str(t) == ";" or (str(t) == "}" and r == "enum_def"))
        nested = any(r in BLOCK_RULES and str(t) in "{}" for t, r in inner)
        commented = any(tokens[start][0].start_pos < c < token.start_pos for c in comment_positions)
        beside_else = str(tokens[start - 1][0]) == "else" or (
            index + 1 < len(tokens) and str(tokens[index + 1][0]) == "else")
        if rule in SHORT_BLOCK_RULES and statements == 1 and str(inner[-1][0]) == ";" and not (
                nested or commented or beside_else):
            found[start] = (index, 2 + sum(widths[start + 1:index]) + 1)
    return found


def _write_token(out: _Writer, token: Token, rule: str, following: Token | None, source_lines: list[str],
                 last_line: int, chunk: int | None, index: int) -> None:
    text = str(token)
    block = rule in BLOCK_RULES
    if not out.current and last_line and _blank_between(source_lines, last_line, token.line):
        out.blank_pending = True
    if out.inline_until >= 0 and block and text in "{}":  # a short block, on one line
        out.put(text, True)
        if index == out.inline_until:
            out.inline_until = -1
            _close_line_after_block(out, following)
    elif text == "}" and block:
        out.end_line()
        out.continuation = False
        out.blank_pending = False  # no blank line before a closing brace
        out.depth -= 1
        out.put("}", False)
        _close_line_after_block(out, following)
    elif text == "{" and block:
        out.put("{", True)
        out.end_line()
        out.continuation = False
        out.depth += 1
    else:
        space = _space_before(out.previous, token, rule) and bool(out.current.strip())
        if chunk is not None and out.current.strip() and len(out.current) + space + chunk + 1 > MAX_WIDTH:
            out.end_line()  # the rest up to the next break would not fit: wrap here
            out.continuation = True
            space = False
        out.put(text, space)
        ends_statement = text == ";" and out.inline_until < 0
        if ends_statement or (text == "}" and rule == "enum_def" and str(following) != ";"):
            out.end_line()  # a statement ends; an enum is one too, with or without its `;`
            out.continuation = False
    out.previous = (token, rule)


def _close_line_after_block(out: _Writer, following: Token | None) -> None:
    if following is None or str(following) not in ("else", ";"):
        out.end_line()
        if out.depth == 0:
            out.blank_pending = True  # top-level blocks are apart


# --------------------------------------------------------------------------
# The safety net and the command's helpers


def _same_tree(before: str, after: str) -> bool:
    """Whether two texts parse to the same syntax tree (tokens by value)."""
    return grammar().parse(before) == grammar().parse(after)


def format_source(text: str, filename: str = "<text>") -> str:
    """`layout`, checked: the result says exactly what `text` says, and
    formatting it again changes nothing."""
    formatted = layout(text, filename)
    if not _same_tree(text, formatted) or layout(formatted, filename) != formatted:
        raise error(f"{filename}: pnc fmt would change what the model says; the file is left as it is",
                    hint="please report this as a bug of pnc fmt, with the file")
    return formatted


def unified_diff(before: str, after: str, filename: str) -> str:
    return "".join(difflib.unified_diff(before.splitlines(keepends=True), after.splitlines(keepends=True),
                                        f"{filename} (as written)", f"{filename} (pnc fmt)"))
