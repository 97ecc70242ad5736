"""The MATLAB reader on its own: lexing rules, precedence, and what the
import-time interpreter computes (each expected value is MATLAB's)."""

from __future__ import annotations

import math

import pytest

from pnc.errors import PncError
from pnc.frontend.matlab.interpret import Interpreter
from pnc.frontend.matlab.lexer import tokenize
from pnc.frontend.matlab.parser import parse_matlab
from pnc.frontend.matlab.values import Cell, NumArray, Struct, Unknown


def tokens(text: str) -> list[str]:
    return ["<,>" if t.implied else t.text for t in tokenize(text, "t.m") if t.kind != "eof"]


def run(text: str) -> dict:
    interpreter = Interpreter(lambda name: None, {})
    workspace = interpreter.run_script(parse_matlab(text, "t.m"))
    return {**workspace.variables, **interpreter.globals}


def test_a_quote_after_a_value_is_a_transpose_else_a_string():
    assert tokens("y = x';") == ["y", "=", "x", "'", ";"]
    assert tokens("y = {'a' 'b'}';") == ["y", "=", "{", "a", "<,>", "b", "}", "'", ";"]
    assert tokens("disp 'hi'") == ["disp", "hi"]


def test_spaces_separate_elements_inside_brackets_only():
    assert tokens("[1 -2 3]") == ["[", "1", "<,>", "-", "2", "<,>", "3", "]"]
    assert tokens("[a - b]") == ["[", "a", "-", "b", "]"]
    assert tokens("f(a -b)") == ["f", "(", "a", "-", "b", ")"]


def test_continuations_and_comments():
    assert tokens("x = {'p', ... a comment\n 'q'}; % done") == ["x", "=", "{", "p", ",", "q", "}", ";"]
    assert tokens("%{\nnot code\n%}\nx = 1") == ["x", "=", "1"]
    with pytest.raises(PncError, match="never closed"):
        tokenize("x = 'open", "t.m")


def test_precedence_is_matlabs():
    values = run("a = -2^2; b = 2^3^2; c = 1 + 2 * 3 > 6 && 0 || 1; d = ~0 + 1; e = 1:2:7; f = 7 - 1 - 1;")
    assert (values["a"], values["b"], values["c"], values["d"], values["f"]) == (-4.0, 64.0, True, 2.0, 5.0)
    assert values["e"] == NumArray(1, 4, (1.0, 3.0, 5.0, 7.0))


def test_indexing_end_and_growth():
    values = run("x = [10 20 30]; a = x(end); b = x(end-1:end); x(5) = 1;\n"
                 "c = {}; c{end+1} = 'p1'; c{end+1} = 'p2'; n = numel(c); s = c{2};\n"
                 "m = [1 2; 3 4]; k = m(2, 1); l = m(3);")
    assert (values["a"], values["b"], values["n"], values["s"]) == (30.0, NumArray.row([20, 30]), 2.0, "p2")
    assert values["x"] == NumArray.row([10, 20, 30, 0, 1])
    assert (values["k"], values["l"]) == (3.0, 2.0)   # m(3) is column-major: the 2 in row 1, column 2


def test_structs_are_values_copied_on_assignment():
    values = run("a.b = 1; c = a; c.b = 2; a.d.e = 'x';")
    assert values["a"] == Struct((("b", 1.0), ("d", Struct((("e", "x"),)))))
    assert values["c"].get("b") == 2.0


def test_strings_and_cells_concatenate():
    values = run("n = 3; p = ['p' int2str(n) '_' num2str(2.5)]; c = [{'a'}, {'b', 'c'}]; "
                 "t = strcat('x', 'y '); q = sprintf('%s=%d', 'k', 4); a = append('Tech', 'Lead ', 'Dev');")
    assert (values["p"], values["t"], values["q"]) == ("p3_2.5", "xy", "k=4")
    assert values["a"] == "TechLead Dev"   # append keeps the blank strcat drops
    assert values["c"] == Cell.row(["a", "b", "c"])


def test_control_flow_switch_for_while():
    values = run("s = 0; for i = 1:4, if mod(i, 2), continue, end, s = s + i; end\n"
                 "switch 'b', case {'a', 'b'}, w = 1; otherwise, w = 2; end\n"
                 "k = 0; while true, k = k + 1; if k >= 3, break, end, end")
    assert (values["s"], values["w"], values["k"]) == (6.0, 1.0, 3.0)


def test_what_cannot_be_computed_is_unknown_with_its_place():
    values = run("r = rand();\ns = r + 1;\nc = {'p', randi(3)};")
    assert isinstance(values["s"], Unknown) and "random number" in values["s"].reason
    assert values["s"].span.line == 1
    assert isinstance(values["c"].data[1], Unknown) and values["c"].data[0] == "p"


def test_a_condition_that_cannot_be_decided_is_an_error():
    with pytest.raises(PncError, match="pnc cannot decide this if: 'rand' draws a random number"):
        run("if rand() > 0.5\n  x = 1;\nend")


def test_numbers_are_doubles():
    values = run("a = 0.1 + 0.2; b = 1/3; c = 1/0; d = 1e-3;")
    assert values["a"] == 0.1 + 0.2 and values["b"] == 1 / 3 and values["c"] == math.inf and values["d"] == 0.001


def test_function_files_and_local_functions():
    files = {"twice": parse_matlab("function y = twice(x)\ny = helper(x) * 2;\nend\n"
                                   "function z = helper(x)\nz = x + nargin;\nend\n", "twice.m")}
    interpreter = Interpreter(files.get, {})
    workspace = interpreter.run_script(parse_matlab("v = twice(3);", "main.m"))
    assert workspace.variables["v"] == 8.0


def test_containers_map_holds_lookup_tables():
    values = run("global global_info\nm = containers.Map({'a', 'b'}, {1, 2});\nx = m('b');\nm('c') = 5;\n"
                 "global_info.T = containers.Map('KeyType', 'char', 'ValueType', 'double');\n"
                 "global_info.T('t1') = 3;\ny = global_info.T('t1') + m.Count;\nk = keys(m);\nh = isKey(m, 'z');")
    assert (values["x"], values["y"], values["h"]) == (2.0, 6.0, False)
    assert values["k"] == Cell.row(["a", "b", "c"])


def test_clear_with_a_semicolon_clears_the_workspace():
    """`clear;` at the top of a main file (Romssa Arena's) is MATLAB's command form: the variables
    before it are gone, nothing is reported."""
    interpreter = Interpreter(lambda name: None, {})
    workspace = interpreter.run_script(parse_matlab("a = 1;\nclear;\nb = 2;\n", "t.m"))
    assert workspace.variables == {"b": 2.0} and not interpreter.warnings
