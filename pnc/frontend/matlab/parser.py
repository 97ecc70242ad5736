"""MATLAB statements and expressions -> pnc.frontend.matlab.syntax nodes.

A recursive-descent parser over `lexer.tokenize`'s tokens, with MATLAB's
operator precedence (lowest first): `||`, `&&`, `|`, `&`, comparisons, `:`,
`+ -`, `* / .* ./ \\`, unary `- + ~`, `^ .^` (left-associative), postfix
indexing, fields and transposes.  Functions may or may not close with `end`
(a file is consistent either way); `end` inside an index is `EndIndex`.
Errors say what was expected, at the token that is wrong.
"""

from __future__ import annotations

from pnc.errors import PncError, Span, error
from pnc.frontend.matlab.lexer import Token, tokenize
from pnc.frontend.matlab.syntax import (
    Apply, Assign, BinOp, Brackets, CellIndex, Colon, Command, DynamicField, EndIndex, ExprStmt, Field, For,
    Function, FunctionHandle, Global, Ident, If, Jump, MFile, Node, Number, Range, String, Switch, Transpose, Try,
    UnOp, While,
)

#: levels of nesting (blocks, brackets, unary operators) a file may use: the parser, the
#: interpreter and the processor translator recurse over them, a few Python frames a level, so
#: this keeps every one of them far inside Python's recursion limit (no real model nests 50 deep)
MAX_NESTING = 50

_COMPARISONS = ("==", "~=", "!=", "<", "<=", ">", ">=")
_BLOCK_ENDS = ("end", "else", "elseif", "case", "otherwise", "catch", "function")


def parse_matlab(text: str, file: str) -> MFile:
    """Parse one .m file; syntax errors are PncErrors at the offending token."""
    tokens = tokenize(text, file)
    try:
        return _Parser(tokens, file).file()
    except RecursionError:
        raise error("this file nests brackets or blocks too deeply for pnc to read", Span(file, 1, 1)) from None


def _join(first: Span, last: Span) -> Span:
    return Span(first.file, first.line, first.column, last.end_line, last.end_column)


class _Parser:
    def __init__(self, tokens: list[Token], file: str):
        self.tokens, self.path, self.pos = tokens, file, 0
        self.index_depth = 0  # inside x(...) or x{...}: `end` is an index
        self.list_depth = 0   # inside [...] or {...}: `f (1)` is two elements
        self.nesting = 0      # blocks, expressions and unary operators open here (MAX_NESTING)

    # ---- tokens
    def peek(self, ahead: int = 0) -> Token:
        return self.tokens[min(self.pos + ahead, len(self.tokens) - 1)]

    def advance(self) -> Token:
        token = self.peek()
        self.pos = min(self.pos + 1, len(self.tokens) - 1)
        return token

    def accept_op(self, *texts: str) -> Token | None:
        return self.advance() if self.peek().is_op(*texts) else None

    def expect_op(self, text: str, what: str) -> Token:
        token = self.peek()
        if not token.is_op(text):
            raise error(f"expected '{text}' {what}, found {_describe(token)}", token.span)
        return self.advance()

    def expect_name(self, what: str) -> Token:
        token = self.peek()
        if token.kind != "name":
            raise error(f"expected {what}, found {_describe(token)}", token.span)
        return self.advance()

    def skip_separators(self) -> None:
        while self.peek().kind == "newline" or self.peek().is_op(",", ";"):
            self.advance()

    # ---- files and functions
    def file(self) -> MFile:
        script: list[Node] = []
        functions: list[Function] = []
        self.skip_separators()
        while self.peek().kind != "eof":
            if self.peek().is_keyword("function"):
                functions.append(self.function())
            elif functions:
                token = self.peek()
                raise error(f"unexpected {_describe(token)} after a function's end", token.span,
                            "statements of a script come before its functions")
            else:
                script.append(self.statement())
            self.skip_separators()
        return MFile(self.path, tuple(script), tuple(functions))

    def function(self) -> Function:
        keyword = self.advance()
        outputs, name = self.function_signature()
        inputs: list[str] = []
        if self.accept_op("("):
            while not self.peek().is_op(")"):
                token = self.advance()
                if token.kind == "name" or token.is_op("~"):
                    inputs.append(token.text)
                elif not token.is_op(","):
                    raise error(f"expected a parameter name, found {_describe(token)}", token.span)
            self.advance()
        body = self.block(("end", "function"))
        if self.peek().is_keyword("end"):
            self.advance()
        return Function(_join(keyword.span, name.span), name.text, tuple(outputs), tuple(inputs), body)

    def function_signature(self) -> tuple[list[str], Token]:
        """`[a, b] = name`, `a = name` or `name`."""
        if self.accept_op("["):
            outputs = []
            while not self.peek().is_op("]"):
                token = self.advance()
                if token.kind == "name":
                    outputs.append(token.text)
                elif not token.is_op(","):
                    raise error(f"expected an output name, found {_describe(token)}", token.span)
            self.advance()
            self.expect_op("=", "after the function's outputs")
            return outputs, self.expect_name("the function's name")
        first = self.expect_name("the function's name")
        if self.accept_op("="):
            return [first.text], self.expect_name("the function's name")
        return [], first

    # ---- statements
    def nest(self) -> None:
        """One level deeper (closed by `self.nesting -= 1`): a located error past MAX_NESTING."""
        self.nesting += 1
        if self.nesting > MAX_NESTING:
            raise error(f"nesting deeper than {MAX_NESTING} levels (blocks, brackets or operators)",
                        self.peek().span, "split the expression or the blocks into several statements")

    def block(self, terminators: tuple[str, ...]) -> tuple[Node, ...]:
        statements: list[Node] = []
        self.nest()
        self.skip_separators()
        while not (self.peek().kind == "eof" or self.peek().is_keyword(*terminators)):
            statements.append(self.statement())
            self.skip_separators()
        self.nesting -= 1
        return tuple(statements)

    def end_of_block(self, opening: Token) -> Token:
        token = self.peek()
        if not token.is_keyword("end"):
            raise error(f"this '{opening.text}' has no 'end'", opening.span,
                        f"found {_describe(token)} where 'end' was expected")
        return self.advance()

    def statement(self) -> Node:
        token = self.peek()
        if token.kind == "keyword":
            handler = _STATEMENTS.get(token.text)
            if handler is None:
                raise error(f"unexpected '{token.text}'", token.span,
                            "is an 'end' or 'else' left over from a block that was closed already?")
            return handler(self)
        if self.is_command():
            return self.command()
        return self.assignment_or_expression()

    def is_command(self) -> bool:
        first, second = self.peek(), self.peek(1)
        return (first.kind == "name" and second.space_before and second.span.line == first.span.line
                and second.kind in ("name", "number", "string") and not self.peek(2).is_op("=", "(")
                and not second.text.startswith(".") and first.text not in ("global", "persistent"))

    def command(self) -> Node:
        name = self.advance()
        words = []
        while self.peek().kind not in ("newline", "eof") and not self.peek().is_op(";", ","):
            words.append(self.advance().text)
        return Command(name.span, name.text, tuple(words))

    def assignment_or_expression(self) -> Node:
        start = self.pos
        targets = self.multiple_targets()
        if targets is not None and self.peek().is_op("="):
            if not targets:
                raise error("'[] = ...' assigns to nothing", self.peek().span, "name the variables: [a, b] = f(...)")
            self.advance()
            value = self.expression()
            return Assign(_join(targets[0].span, value.span), tuple(targets), value)
        self.pos = start
        expr = self.expression()
        if self.peek().is_op("="):
            self.advance()
            value = self.expression()
            return Assign(_join(expr.span, value.span), (expr,), value)
        return ExprStmt(expr.span, expr)

    def multiple_targets(self) -> list[Node] | None:
        """`[a, b] = ...`: the targets, or None (the position is then undefined)."""
        if not self.peek().is_op("["):
            return None
        self.advance()
        targets = []
        try:
            while not self.peek().is_op("]"):
                if self.accept_op(","):
                    continue
                if self.peek().is_op("~"):
                    targets.append(Ident(self.advance().span, "~"))
                    continue
                targets.append(self.postfix())
            self.advance()
        except PncError:  # not a target list after all; parsed again as an expression
            return None
        return targets

    def if_statement(self) -> Node:
        opening = self.advance()
        clauses = [(self.expression(), self.block(("elseif", "else", "end")))]
        otherwise = None
        while self.peek().is_keyword("elseif"):
            self.advance()
            clauses.append((self.expression(), self.block(("elseif", "else", "end"))))
        if self.peek().is_keyword("else"):
            self.advance()
            otherwise = self.block(("end",))
        closing = self.end_of_block(opening)
        return If(_join(opening.span, closing.span), tuple(clauses), otherwise)

    def switch_statement(self) -> Node:
        opening = self.advance()
        subject = self.expression()
        self.skip_separators()
        cases, otherwise = [], None
        while self.peek().is_keyword("case"):
            self.advance()
            value = self.expression()
            cases.append((value, self.block(("case", "otherwise", "end"))))
        if self.peek().is_keyword("otherwise"):
            self.advance()
            otherwise = self.block(("end",))
        closing = self.end_of_block(opening)
        return Switch(_join(opening.span, closing.span), subject, tuple(cases), otherwise)

    def for_statement(self) -> Node:
        opening = self.advance()
        parenthesised = self.accept_op("(") is not None
        var = self.expect_name("the loop variable")
        self.expect_op("=", "after the loop variable")
        iterable = self.expression()
        if parenthesised:
            self.expect_op(")", "to close 'for ('")
        body = self.block(("end",))
        closing = self.end_of_block(opening)
        return For(_join(opening.span, closing.span), var.text, iterable, body)

    def while_statement(self) -> Node:
        opening = self.advance()
        condition = self.expression()
        body = self.block(("end",))
        closing = self.end_of_block(opening)
        return While(_join(opening.span, closing.span), condition, body)

    def try_statement(self) -> Node:
        opening = self.advance()
        body = self.block(("catch", "end"))
        handler: tuple[Node, ...] = ()
        if self.peek().is_keyword("catch"):
            self.advance()
            if self.peek().kind == "name" and self.peek(1).kind == "newline":
                self.advance()  # catch ME
            handler = self.block(("end",))
        closing = self.end_of_block(opening)
        return Try(_join(opening.span, closing.span), body, handler)

    def global_statement(self) -> Node:
        keyword = self.advance()
        names = []
        while self.peek().kind == "name":
            names.append(self.advance().text)
        if not names:
            raise error(f"expected a variable name after '{keyword.text}'", self.peek().span)
        return Global(keyword.span, tuple(names), keyword.text == "persistent")

    def jump_statement(self) -> Node:
        keyword = self.advance()
        return Jump(keyword.span, keyword.text)

    def misplaced_function(self) -> Node:
        token = self.peek()
        raise error("a function inside a block", token.span, "functions are defined at the top level of a file")

    # ---- expressions
    def expression(self) -> Node:
        self.nest()
        node = self.binary(0)
        self.nesting -= 1
        return node

    def binary(self, level: int) -> Node:
        if level == len(_LEVELS):
            return self.range_expression()
        left = self.binary(level + 1)
        while self.peek().is_op(*_LEVELS[level]):
            op = self.advance().text
            right = self.binary(level + 1)
            left = BinOp(_join(left.span, right.span), op, left, right)
        return left

    def range_expression(self) -> Node:
        start = self.additive()
        if not self.peek().is_op(":"):
            return start
        self.advance()
        second = self.additive()
        if self.accept_op(":"):
            stop = self.additive()
            return Range(_join(start.span, stop.span), start, second, stop)
        return Range(_join(start.span, second.span), start, None, second)

    def additive(self) -> Node:
        left = self.multiplicative()
        while self.peek().is_op("+", "-") and not self.peek().implied:
            op = self.advance().text
            right = self.multiplicative()
            left = BinOp(_join(left.span, right.span), op, left, right)
        return left

    def multiplicative(self) -> Node:
        left = self.unary()
        while self.peek().is_op("*", "/", ".*", "./", "\\", ".\\"):
            op = self.advance().text
            right = self.unary()
            left = BinOp(_join(left.span, right.span), op, left, right)
        return left

    def unary(self) -> Node:
        if self.peek().is_op("-", "+", "~", "!"):
            token = self.advance()
            self.nest()
            operand = self.unary()
            self.nesting -= 1
            return UnOp(_join(token.span, operand.span), "~" if token.text == "!" else token.text, operand)
        return self.power()

    def power(self) -> Node:
        left = self.postfix()
        while self.peek().is_op("^", ".^"):
            op = self.advance().text
            if self.peek().is_op("-", "+", "~", "!"):
                sign = self.advance()
                operand = self.postfix()
                right: Node = UnOp(_join(sign.span, operand.span), "~" if sign.text == "!" else sign.text, operand)
            else:
                right = self.postfix()
            left = BinOp(_join(left.span, right.span), op, left, right)
        return left

    def postfix(self) -> Node:
        node = self.primary()
        while True:
            token = self.peek()
            if token.is_op("(") and not (token.space_before and self.in_list()):
                node = self.apply(node, "(", ")", Apply)
            elif token.is_op("{") and not token.space_before:
                node = self.apply(node, "{", "}", CellIndex)
            elif token.is_op(".") and self.peek(1).kind in ("name", "keyword"):
                self.advance()
                name = self.advance()
                node = Field(_join(node.span, name.span), node, name.text)
            elif token.is_op(".") and self.peek(1).is_op("("):
                self.advance()
                self.advance()
                name = self.expression()
                closing = self.expect_op(")", "to close a dynamic field .(...)")
                node = DynamicField(_join(node.span, closing.span), node, name)
            elif token.is_op("'", ".'"):
                self.advance()
                node = Transpose(_join(node.span, token.span), node)
            else:
                return node

    def in_list(self) -> bool:
        return self.list_depth > 0

    def apply(self, base: Node, opening: str, closing: str, kind) -> Node:
        self.advance()
        args: list[Node] = []
        self.index_depth += 1
        saved, self.list_depth = self.list_depth, 0
        try:
            while not self.peek().is_op(closing):
                if self.peek().kind == "newline":
                    self.advance()
                    continue
                if self.peek().is_op(":") and self.peek(1).is_op(",", closing):
                    args.append(Colon(self.advance().span))
                else:
                    args.append(self.expression())
                if not self.peek().is_op(closing):
                    self.expect_op(",", f"between the arguments, or '{closing}'")
        finally:
            self.index_depth -= 1
            self.list_depth = saved
        end = self.advance()
        return kind(_join(base.span, end.span), base, tuple(args))

    def primary(self) -> Node:
        token = self.peek()
        if token.kind == "number":
            self.advance()
            return Number(token.span, float(token.text), token.text)
        if token.kind == "string":
            self.advance()
            return String(token.span, token.text)
        if token.kind == "name":
            self.advance()
            return Ident(token.span, token.text)
        if token.is_keyword("end") and self.index_depth:
            self.advance()
            return EndIndex(token.span)
        if token.is_op("("):
            self.advance()
            saved, self.list_depth = self.list_depth, 0
            inner = self.expression()
            self.list_depth = saved
            self.expect_op(")", "to close '('")
            return inner
        if token.is_op("[", "{"):
            return self.brackets()
        if token.is_op("@"):
            return self.function_handle()
        raise error(f"expected a value, found {_describe(token)}", token.span)

    def brackets(self) -> Node:
        opening = self.advance()
        closing_text = "]" if opening.text == "[" else "}"
        rows: list[tuple[Node, ...]] = []
        row: list[Node] = []
        breaks: list[tuple[Span, str]] = []
        self.list_depth += 1
        try:
            while True:
                token = self.peek()
                if token.kind == "eof":
                    raise error(f"this '{opening.text}' is never closed", opening.span,
                                f"a list ends with '{closing_text}'")
                if token.is_op(closing_text):
                    break
                if token.kind == "newline" or token.is_op(";"):
                    self.advance()
                    if row:
                        rows.append(tuple(row))
                        row = []
                        breaks.append((token.span, token.text if token.kind == "op" else "newline"))
                elif token.is_op(","):
                    self.advance()
                else:
                    row.append(self.expression())
        finally:
            self.list_depth -= 1
        end = self.advance()
        if row:
            rows.append(tuple(row))
        breaks = breaks[:max(0, len(rows) - 1)]  # a break before the closing bracket ends no row
        return Brackets(_join(opening.span, end.span), opening.text, tuple(rows), tuple(breaks))

    def function_handle(self) -> Node:
        at = self.advance()
        if self.peek().kind == "name":
            name = self.advance()
            return FunctionHandle(_join(at.span, name.span), name.text)
        self.expect_op("(", "after '@'")
        params = []
        while not self.peek().is_op(")"):
            token = self.advance()
            if token.kind == "name":
                params.append(token.text)
            elif not token.is_op(","):
                raise error(f"expected a parameter name, found {_describe(token)}", token.span)
        self.advance()
        saved, self.list_depth = self.list_depth, 0
        body = self.expression()
        self.list_depth = saved
        return FunctionHandle(_join(at.span, body.span), None, tuple(params), body)


_LEVELS = (("||",), ("&&",), ("|",), ("&",), _COMPARISONS)

_STATEMENTS = {
    "if": _Parser.if_statement, "switch": _Parser.switch_statement, "for": _Parser.for_statement,
    "parfor": _Parser.for_statement, "while": _Parser.while_statement, "try": _Parser.try_statement,
    "global": _Parser.global_statement, "persistent": _Parser.global_statement,
    "break": _Parser.jump_statement, "continue": _Parser.jump_statement, "return": _Parser.jump_statement,
    "function": _Parser.misplaced_function,
}


def _describe(token: Token) -> str:
    if token.kind == "eof":
        return "the end of the file"
    if token.kind == "newline":
        return "the end of the line"
    if token.kind == "string":
        return f"the string '{token.text}'"
    return f"'{token.text}'"
