"""Name resolution and type checking of the run-time logic, and constant folding.

`ExprChecker.check(expr)` returns the same expression tree resolved: every
`Name` replaced by a `VarRef`, a `Literal` (constant or enum member) or a
`Field`, every decimal scaled to an int, every `type` set, and every int
operand that meets a fixed one wrapped in `fixed(...)` (so back ends never
infer promotions).  `evaluate_constant` folds a checked constant expression
to a value with exactly the arithmetic of docs/language.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from pnc.errors import Span, did_you_mean, error
from pnc.model import (
    BOOL, FIXED, INT, Assign, Binary, Call, Conditional, Element, EnumDecl, EnumValue, Expr, Fail, Field, If, Literal,
    Name, Now, SetField, Stmt, TokenCount, Type, Unary, VarRef, Warn,
)
from pnc.frontend.syntax import DecimalLiteral, FireableRef, ListLiteral
from pnc.model.draws import DISTRIBUTIONS

ARITHMETIC = {"+", "-", "*", "/", "mod"}
ORDERING = {"<", "<=", ">", ">="}
EQUALITY = {"==", "!="}
LOGICAL = {"and", "or"}
BUILTINS = {"abs": 1, "min": 2, "max": 2, "clamp": 3, "int": 1, "fixed": 1,
            **{name: arity for name, (arity, _) in DISTRIBUTIONS.items()}}


def is_numeric(t: Type | None) -> bool:
    return t in (INT, FIXED)


def scale_decimal(text: str, precision: int, span: Span) -> int:
    """'0.25' -> 250 at precision 3, exactly; too many decimals is an error."""
    whole, _, fraction = text.partition(".")
    if len(fraction) > precision:
        raise error(f"too many decimals in {text}: at most {precision} (the model's precision)", span,
                    f"round it to {precision} decimals, or declare 'precision {len(fraction)};'")
    return int(whole) * 10 ** precision + int(fraction.ljust(precision, "0") or "0")


@dataclass
class Scope:
    """What names mean where an expression is checked."""

    precision: int
    enums: dict[str, EnumDecl]
    records: dict[str, dict[str, Type]]          # record -> field -> type
    constants: dict[str, Literal]
    variables: dict[str, Type] = field(default_factory=dict)
    selects: dict[str, str] = field(default_factory=dict)  # token var -> record name
    places: frozenset[str] = frozenset()
    constant_only: bool = False                  # no variables, now, tokens(), fields
    ranges: dict[str, tuple[int, int]] = field(default_factory=dict)  # variable -> declared range
    field_ranges: dict[tuple[str, str], tuple[int, int]] = field(default_factory=dict)  # (record, field) -> range
    used_variables: set[str] = field(default_factory=set)
    output: str | None = None                    # the logic's output token (`output o;`)
    output_writable: bool = False                # its fields may be assigned (in `on start`)
    inputs: frozenset[str] = frozenset()         # variables the environment writes (`input`): read-only here
    draws: list[int] | None = None               # the logic's random draws so far ([count]); None: none allowed
    no_draw: str = "here"                        # where a draw is not allowed, for the error
    draw_moment: bool = False                    # draws here are re-drawn at every moment (a guard's)
    arrays: dict[str, tuple[Type, int]] = field(default_factory=dict)  # array -> (element type, length)


    def members(self, member: str) -> list[str]:
        return [e.name for e in self.enums.values() if member in e.members]


class ExprChecker:
    def __init__(self, scope: Scope):
        self.scope = scope

    # ---- expressions
    def check(self, expr: Expr) -> Expr:
        method = getattr(self, "_" + type(expr).__name__)
        return method(expr)

    def expect(self, expr: Expr, wanted: Type, what: str) -> Expr:
        """Check `expr` and make it of type `wanted` (an int may become fixed)."""
        checked = self.check_hinted(expr, wanted)
        if checked.type == wanted:
            return checked
        if wanted == FIXED and checked.type == INT:
            return to_fixed(checked, self.scope.precision)
        hint = "use int(...) to drop the decimals" if wanted == INT and checked.type == FIXED else None
        raise error(f"type mismatch: {what} must be {wanted}, but this is {checked.type}", expr.span, hint)

    def check_hinted(self, expr: Expr, hint: Type | None) -> Expr:
        """Check `expr`; a bare enum member that several enums share means the
        member of `hint` (`cmd.axis == beta` when beta is in two enums)."""
        if isinstance(expr, Name) and hint is not None and hint.kind == "enum":
            enum = self.scope.enums[hint.name]
            if expr.name in enum.members and len(self.scope.members(expr.name)) > 1 and \
                    expr.name not in self.scope.variables and expr.name not in self.scope.constants:
                return Literal(EnumValue(enum.name, expr.name), span=expr.span, type=hint)
        return self.check(expr)

    def _Literal(self, expr: Literal) -> Expr:
        check_int64(expr.value, expr.span, "this number")
        return expr

    def _DecimalLiteral(self, expr: DecimalLiteral) -> Expr:
        scaled = check_int64(scale_decimal(expr.text, self.scope.precision, expr.span), expr.span, "this number")
        return Literal(scaled, span=expr.span, type=FIXED)

    def _FireableRef(self, expr: FireableRef) -> Expr:
        raise error("fireable(...) is only for property formulas", expr.span,
                    "in a guard, test the tokens the transition needs: tokens(p) >= 1")

    def _Now(self, expr: Now) -> Expr:
        self._not_in_constant(expr, "'now'")
        return replace(expr, type=FIXED)

    def _TokenCount(self, expr: TokenCount) -> Expr:
        self._not_in_constant(expr, "'tokens(...)'")
        if expr.place not in self.scope.places:
            raise error(f"unknown place '{expr.place}' in tokens(...)", expr.span,
                        did_you_mean(expr.place, self.scope.places))
        return replace(expr, type=INT)

    def _Name(self, expr: Name) -> Expr:
        scope, name = self.scope, expr.name
        head, _, rest = name.partition(".")
        if head in scope.selects and not scope.constant_only:
            return self._field(expr, head, rest)
        if name in scope.variables and not scope.constant_only:
            scope.used_variables.add(name)
            return VarRef(name, span=expr.span, type=scope.variables[name])
        if name in scope.constants:
            return replace(scope.constants[name], span=expr.span)
        if rest and head in scope.enums:
            enum = scope.enums[head]
            if rest not in enum.members:
                raise error(f"'{rest}' is not a member of enum {head}", expr.span,
                            did_you_mean(rest, enum.members) or f"its members: {', '.join(enum.members)}")
            return Literal(EnumValue(head, rest), span=expr.span, type=Type("enum", head))
        owners = scope.members(name)
        if len(owners) == 1:
            return Literal(EnumValue(owners[0], name), span=expr.span, type=Type("enum", owners[0]))
        if len(owners) > 1:
            raise error(f"'{name}' is a member of several enums ({', '.join(owners)})", expr.span,
                        f"write {owners[0]}.{name}")
        raise self._unknown(expr)

    def _field(self, expr: Name, token: str, field_name: str) -> Expr:
        record = self.scope.selects[token]
        fields = self.scope.records[record]
        if not field_name:
            raise error(f"'{token}' is a token of {record}; use one of its fields", expr.span,
                        "fields: " + ", ".join(f"{token}.{f}" for f in fields))
        if field_name not in fields:
            raise error(f"unknown field '{field_name}' of token '{token}' ({record})", expr.span,
                        did_you_mean(field_name, fields) or f"fields of {record}: {', '.join(fields)}")
        return Field(token, field_name, span=expr.span, type=fields[field_name])

    def _unknown(self, expr: Name):
        scope = self.scope
        known = list(scope.constants) + [m for e in scope.enums.values() for m in e.members]
        if not scope.constant_only:
            known += list(scope.variables) + list(scope.selects)
        if scope.constant_only and expr.name in scope.variables:
            return error(f"'{expr.name}' is a variable; a constant value is needed here", expr.span)
        if expr.name in scope.arrays:
            return error(f"'{expr.name}' is an array; logic reads one element at a time", expr.span,
                         f"write {expr.name}[i], i from 1 to {scope.arrays[expr.name][1]}")
        return error(f"unknown name '{expr.name}'", expr.span,
                     did_you_mean(expr.name, known) or "declare it with 'var' or 'const'")

    def _not_in_constant(self, expr: Expr, what: str) -> None:
        if self.scope.constant_only:
            raise error(f"{what} is not a constant; a constant value is needed here", expr.span)

    def _Unary(self, expr: Unary) -> Expr:
        operand = self.check(expr.operand)
        if expr.op == "not":
            operand = self._need(operand, BOOL, "the operand of 'not'")
            return replace(expr, operand=operand, type=BOOL)
        if not is_numeric(operand.type):
            raise error(f"type mismatch: '-' needs a number, but this is {operand.type}", expr.operand.span)
        if isinstance(operand, Literal):  # fold -70 into one literal
            return Literal(-operand.value, span=expr.span, type=operand.type)
        return replace(expr, operand=operand, type=operand.type)

    def _Binary(self, expr: Binary) -> Expr:
        if expr.op in EQUALITY and isinstance(expr.left, Name) and not isinstance(expr.right, Name):
            right = self.check(expr.right)
            left = self.check_hinted(expr.left, right.type)
        else:
            left = self.check(expr.left)
            right = self.check_hinted(expr.right, left.type) if expr.op in EQUALITY else self.check(expr.right)
        if expr.op in LOGICAL:
            left = self._need(left, BOOL, f"the left side of '{expr.op}'")
            right = self._need(right, BOOL, f"the right side of '{expr.op}'")
            return replace(expr, left=left, right=right, type=BOOL)
        if expr.op in ARITHMETIC or expr.op in ORDERING or (is_numeric(left.type) and is_numeric(right.type)):
            left, right, common = self._numeric_pair(expr, left, right)
            result = common if expr.op in ARITHMETIC else BOOL
            return replace(expr, left=left, right=right, type=result)
        if left.type != right.type:
            raise error(f"type mismatch: cannot compare {left.type} with {right.type}", expr.span)
        if left.type is not None and left.type.kind == "record":
            raise error("tokens cannot be compared; compare their fields", expr.span)
        return replace(expr, left=left, right=right, type=BOOL)

    def _numeric_pair(self, expr: Binary, left: Expr, right: Expr):
        for side, original in ((left, expr.left), (right, expr.right)):
            if not is_numeric(side.type):
                raise error(f"type mismatch: '{expr.op}' needs numbers, but this is {side.type}", original.span)
        if left.type == right.type:
            return left, right, left.type
        precision = self.scope.precision
        return to_fixed(left, precision), to_fixed(right, precision), FIXED

    def _need(self, checked: Expr, wanted: Type, what: str) -> Expr:
        if checked.type != wanted:
            raise error(f"type mismatch: {what} must be {wanted}, but this is {checked.type}", checked.span)
        return checked

    def _Call(self, expr: Call) -> Expr:
        if expr.func not in BUILTINS:
            raise error(f"unknown function '{expr.func}'", expr.span,
                        did_you_mean(expr.func, BUILTINS) or f"built-ins: {', '.join(sorted(BUILTINS))}")
        if len(expr.args) != BUILTINS[expr.func]:
            raise error(f"{expr.func}() takes {BUILTINS[expr.func]} argument(s), not {len(expr.args)}", expr.span)
        args = [self.check(a) for a in expr.args]
        for arg, original in zip(args, expr.args):
            if not is_numeric(arg.type):
                raise error(f"type mismatch: {expr.func}() needs numbers, but this is {arg.type}", original.span)
        if expr.func in DISTRIBUTIONS:
            return self._draw(expr, args)
        if expr.func in ("int", "fixed"):
            return replace(expr, args=tuple(args), type=INT if expr.func == "int" else FIXED)
        common = INT if all(a.type == INT for a in args) else FIXED
        if common == FIXED:
            args = [to_fixed(a, self.scope.precision) for a in args]
        return replace(expr, args=tuple(args), type=common)

    def _draw(self, expr: Call, args: list[Expr]) -> Expr:
        """A random draw: numbered in its logic block (its key in the run's stream), only where
        it is evaluated once per firing (on start, the firing time, on complete)."""
        scope = self.scope
        if scope.constant_only:
            raise error(f"{expr.func}() draws a random number; a constant value is needed here", expr.span,
                        "write the number, or draw it in `on start` into a variable")
        if scope.draws is None:
            raise error(f"{expr.func}() draws a random number, which is not allowed {scope.no_draw}", expr.span,
                        "draw it in the guard (or in `on start`, `firing_time`, `on complete`): a where clause is "
                        "evaluated for every token it is tried on")
        kind = DISTRIBUTIONS[expr.func][1]
        if kind == "int":
            for arg, original in zip(args, expr.args):
                if arg.type != INT:
                    raise error(f"type mismatch: {expr.func}() draws ints, so its bounds must be int, "
                                f"but this is {arg.type}", original.span, "use unifrnd(a, b) for a fixed value")
        else:
            args = [to_fixed(a, self.scope.precision) for a in args]
        site = scope.draws[0]
        scope.draws[0] += 1
        return replace(expr, args=tuple(args), type=INT if kind == "int" else FIXED, site=site,
                       moment=scope.draw_moment)

    def _Element(self, expr: Element) -> Expr:
        self._not_in_constant(expr, f"'{expr.array}[...]'")
        if expr.array not in self.scope.arrays:
            raise error(f"'{expr.array}' is not an array", expr.span,
                        did_you_mean(expr.array, self.scope.arrays) or "declare it: array X: int[3] = [1, 2, 3];")
        element, _ = self.scope.arrays[expr.array]
        index = self._need(self.check(expr.index), INT, f"the index of '{expr.array}'")
        return Element(expr.array, index, span=expr.span, type=element)

    def _ListLiteral(self, expr: ListLiteral) -> Expr:
        raise error("a list [...] is only the values of an array", expr.span,
                    "declare it: array X: int[3] = [1, 2, 3]; and read X[i]")

    def _Conditional(self, expr: Conditional) -> Expr:
        condition = self._need(self.check(expr.condition), BOOL, "the condition of 'if'")
        then, otherwise = self.check(expr.then), self.check(expr.otherwise)
        if is_numeric(then.type) and is_numeric(otherwise.type) and then.type != otherwise.type:
            then, otherwise = to_fixed(then, self.scope.precision), to_fixed(otherwise, self.scope.precision)
        if then.type != otherwise.type:
            raise error(f"type mismatch: the branches of 'if' are {then.type} and {otherwise.type}", expr.span)
        return replace(expr, condition=condition, then=then, otherwise=otherwise, type=then.type)

    def _TokenLiteral(self, expr):
        raise error("a token literal is only allowed in m0", expr.span)

    # ---- statements
    def statements(self, stmts: tuple[Stmt, ...]) -> tuple[Stmt, ...]:
        return tuple(self.statement(s) for s in stmts)

    def statement(self, stmt: Stmt) -> Stmt:
        if isinstance(stmt, Assign):
            return self._assign(stmt)
        if isinstance(stmt, If):
            condition = self._need(self.check(stmt.condition), BOOL, "the condition of 'if'")
            return replace(stmt, condition=condition, then=self.statements(stmt.then),
                           otherwise=self.statements(stmt.otherwise))
        assert isinstance(stmt, (Warn, Fail))
        return stmt

    def _assign(self, stmt: Assign) -> Stmt:
        scope = self.scope
        head, _, rest = stmt.var.partition(".")
        if head == scope.output and scope.output_writable:
            target = self._field(Name(stmt.var, span=stmt.span), head, rest)
            value = self.expect(stmt.value, target.type, f"the value assigned to '{stmt.var}'")
            return SetField(head, rest, value, span=stmt.span)
        if stmt.var not in scope.variables:
            if stmt.var in scope.constants:
                raise error(f"cannot assign to the constant '{stmt.var}'", stmt.span,
                            "declare it with 'var' to change it at run time")
            if head in scope.selects:
                if head == scope.output:
                    raise error(f"cannot assign to '{stmt.var}' here: the output token is made at the start",
                                stmt.span, "assign its fields in 'on start'")
                raise error(f"cannot assign to '{stmt.var}': selected tokens are read-only", stmt.span,
                            "declare `output o;` and assign the fields of o, the token the transition puts out")
            raise error(f"unknown variable '{stmt.var}'", stmt.span,
                        did_you_mean(stmt.var, scope.variables) or "declare it with 'var'")
        if stmt.var in scope.inputs:
            raise error(f"cannot assign to the input '{stmt.var}': the environment writes it", stmt.span,
                        "the net only reads an input; declare what the net commands as an `output` (an input may "
                        "`follows` it)")
        scope.used_variables.add(stmt.var)
        value = self.expect(stmt.value, scope.variables[stmt.var], f"the value assigned to '{stmt.var}'")
        if isinstance(value, Literal) and stmt.var in scope.ranges:
            low, high = scope.ranges[stmt.var]
            if not low <= value.value <= high:
                raise error(f"this value is outside the range of '{stmt.var}'", stmt.value.span,
                            "every assignment must stay within the variable's 'in LO .. HI'")
        return replace(stmt, value=value)


def to_fixed(expr: Expr, precision: int) -> Expr:
    """An int expression as fixed: a literal is scaled now, anything else is
    wrapped in fixed(...)."""
    if expr.type == FIXED:
        return expr
    if isinstance(expr, Literal):
        return Literal(expr.value * 10 ** precision, span=expr.span, type=FIXED)
    return Call("fixed", (expr,), span=expr.span, type=FIXED)


# --------------------------------------------------------------------------
# Constant folding (the language's exact integer arithmetic)


def truncating_div(a: int, b: int) -> int:
    quotient = abs(a) // abs(b)
    return quotient if (a >= 0) == (b >= 0) else -quotient


INT64_MIN, INT64_MAX = -(2 ** 63), 2 ** 63 - 1
MAX_TOKEN_COUNT = 2 ** 32 - 1  # the widest token counter of the generated code (semantics.md, Limits)


def check_int64(value, span, what: str = "this value"):
    """Every int and scaled fixed value is an int64 in all back ends: one
    outside that range is a model error here, not a wrapped number in C."""
    if isinstance(value, int) and not isinstance(value, bool) and not INT64_MIN <= value <= INT64_MAX:
        raise error(f"{what} is outside the 64-bit range of pnc numbers", span,
                    "ints and fixed-point values (scaled by 10^precision) are int64")
    return value


def evaluate_constant(expr: Expr, precision: int):
    """The value of a checked constant expression (ints, scaled fixed, bools, enums)."""
    return check_int64(_evaluate_constant(expr, precision), expr.span, "this constant")


def _evaluate_constant(expr: Expr, precision: int):
    scale = 10 ** precision
    if isinstance(expr, Literal):
        return expr.value
    if isinstance(expr, Unary):
        value = evaluate_constant(expr.operand, precision)
        return (not value) if expr.op == "not" else -value
    if isinstance(expr, Conditional):
        branch = expr.then if evaluate_constant(expr.condition, precision) else expr.otherwise
        return evaluate_constant(branch, precision)
    if isinstance(expr, Call):
        args = [evaluate_constant(a, precision) for a in expr.args]
        source_type = expr.args[0].type
        if expr.func == "int":
            return truncating_div(args[0], scale) if source_type == FIXED else args[0]
        if expr.func == "fixed":
            return args[0] if source_type == FIXED else args[0] * scale
        return {"abs": lambda x: abs(x), "min": min, "max": max,
                "clamp": lambda x, lo, hi: max(lo, min(x, hi))}[expr.func](*args)
    if isinstance(expr, Binary):
        return _evaluate_binary(expr, precision)
    raise error("a constant value is needed here", expr.span)


def _evaluate_binary(expr: Binary, precision: int):
    scale = 10 ** precision
    if expr.op in LOGICAL:
        left = evaluate_constant(expr.left, precision)
        if (expr.op == "and") != bool(left):
            return bool(left)
        return bool(evaluate_constant(expr.right, precision))
    a, b = evaluate_constant(expr.left, precision), evaluate_constant(expr.right, precision)
    fixed = expr.left.type == FIXED
    if expr.op in ("/", "mod") and b == 0:
        raise error("division by zero in a constant", expr.span)
    operations = {
        "+": lambda: a + b, "-": lambda: a - b,
        "*": lambda: truncating_div(a * b, scale) if fixed else a * b,
        "/": lambda: truncating_div(a * scale, b) if fixed else truncating_div(a, b),
        "mod": lambda: a - b * truncating_div(a, b),
        "==": lambda: a == b, "!=": lambda: a != b, "<": lambda: a < b, "<=": lambda: a <= b,
        ">": lambda: a > b, ">=": lambda: a >= b,
    }
    return operations[expr.op]()
