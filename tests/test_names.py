"""pnc.ir.names: safe identifiers and escaped text for generated code."""

from __future__ import annotations

import ast
import keyword
import subprocess

import pytest
from hypothesis import given, strategies as st

from pnc.ir.names import (C_KEYWORDS, PYTHON_RESERVED, Namer, c_comment, c_identifier, c_string, python_comment,
                       python_identifier, python_string)
from tools import require_tools

HOSTILE = ["pHNa+", "pHNa-", "x*/y", "__init__", "int", "while", '"; DROP', "p x", "p_x", "p__x", "9lives",
           "a??/b", "t*/", "/*c", "self", "None", "main", "é", "", "_", "__", "HN.alpha", "HN_dot_alpha"]


@pytest.mark.parametrize("name", HOSTILE)
def test_c_identifier_is_a_valid_non_reserved_c_name(name):
    ident = c_identifier(name)
    assert ident.isascii() and ident.replace("_", "a").isalnum() and not ident[0].isdigit()
    assert ident not in C_KEYWORDS
    assert not ident.startswith("_") and "__" not in ident


@pytest.mark.parametrize("name", HOSTILE)
def test_python_identifier_is_never_a_keyword_builtin_or_dunder(name):
    ident = python_identifier(name)
    assert ident.isidentifier() and not keyword.iskeyword(ident)
    assert ident not in PYTHON_RESERVED
    assert not (ident.startswith("__") and ident.endswith("__"))


def test_punctuation_is_spelt_out():
    assert c_identifier("pHNa+") == "pHNa_plus"
    assert c_identifier("pHNa-") == "pHNa_minus"
    assert c_identifier("x*/y") == "x_star_slash_y"
    assert c_identifier("int") == "x_int"
    assert python_identifier("while") == "while_"


@given(st.lists(st.text(min_size=0, max_size=6), max_size=30))
def test_a_namer_is_collision_free_and_deterministic(names):
    first, second = Namer(), Namer(python_identifier)
    c_names = [first(n) for n in names]
    again = Namer()
    assert [again(n) for n in names] == c_names
    distinct = list(dict.fromkeys(names))
    assert len({first(n) for n in distinct}) == len(distinct)
    assert len({second(n) for n in distinct}) == len(distinct)


def test_names_that_differ_only_by_punctuation_stay_apart():
    namer = Namer()
    assert len({namer(n) for n in ["p x", "p_x", "p__x", "p-x", "p+x", "p.x"]}) == 6


def test_reserved_spellings_are_never_handed_out():
    namer = Namer(reserved={"state", "init"})
    assert namer("state") == "state_2"
    assert namer("init") == "init_2"


@given(st.text(max_size=40))
def test_python_strings_round_trip_and_comments_stay_one_line(text):
    assert ast.literal_eval(python_string(text)) == text
    assert python_string(text).isascii()
    assert "\n" not in python_comment(text) and "\r" not in python_comment(text)


@given(st.text(max_size=40))
def test_c_comments_cannot_end_early(text):
    clean = c_comment(text)
    assert "*/" not in clean and "/*" not in clean and "??" not in clean
    assert clean.isascii() and "\n" not in clean


def test_c_strings_compile_to_the_same_bytes(tmp_path):
    require_tools("gcc")
    texts = ['"; DROP', "x*/y", "a??/b", "tab\there", "back\\slash", "é ü", "new\nline", "?? ??= ??/"]
    program = tmp_path / "s.c"
    body = "\n".join(f"    puts({c_string(t)});" for t in texts)
    program.write_text(f"#include <stdio.h>\nint main(void) {{\n{body}\n    return 0;\n}}\n", encoding="utf-8")
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", str(tmp_path / "s"),
                    str(program)], check=True, capture_output=True)
    out = subprocess.run([str(tmp_path / "s")], capture_output=True, check=True).stdout
    assert out == "".join(t + "\n" for t in texts).encode("utf-8")
