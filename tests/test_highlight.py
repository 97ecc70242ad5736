"""Syntax highlighting of .pn: the Pygments lexer (an entry point) and the
TextMate grammar for editors know exactly the grammar's keywords, and colour
every model in the repository without an error token."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from pygments.token import Error, Keyword, Name

from pnc.reports.highlight import CONSTANTS, DECLARATIONS, STATEMENTS, PnLexer

REPO = Path(__file__).resolve().parents[1]
TEXTMATE = REPO / "editors" / "vscode" / "syntaxes" / "pn.tmLanguage.json"
MODELS = sorted((REPO / "models").rglob("*.pn")) + sorted((REPO / "tests" / "errors" / "warnings").glob("*.pn"))


def grammar_keywords() -> set[str]:
    text = (REPO / "grammar" / "pnc.lark").read_text(encoding="utf-8")
    return {word for word in re.findall(r'"([a-z_]+)"', text)}


def textmate_words() -> set[str]:
    grammar = json.loads(TEXTMATE.read_text(encoding="utf-8"))
    words = set()
    for pattern in grammar["repository"]["keyword"]["patterns"]:
        body = re.fullmatch(r"\\b\(\?:(.*)\)\\b", pattern["match"]).group(1)
        words |= set(body.split("|"))
    return words


def test_the_lexer_knows_exactly_the_grammars_keywords():
    assert set(DECLARATIONS) | set(STATEMENTS) | set(CONSTANTS) == grammar_keywords()


def test_the_textmate_grammar_knows_them_too():
    assert grammar_keywords() <= textmate_words()
    grammar = json.loads(TEXTMATE.read_text(encoding="utf-8"))
    assert grammar["scopeName"] == "source.pn" and grammar["fileTypes"] == ["pn"]
    for rule in grammar["repository"].values():  # the regexes are plain enough for Python's re too
        for pattern in rule.get("patterns", [rule]):
            re.compile(pattern["match"])
    package = json.loads((TEXTMATE.parent.parent / "package.json").read_text(encoding="utf-8"))
    assert package["contributes"]["grammars"][0]["path"] == "./syntaxes/pn.tmLanguage.json"


def test_pygments_finds_the_lexer_by_its_entry_point():
    from pygments.lexers import get_lexer_by_name, get_lexer_for_filename

    assert isinstance(get_lexer_by_name("pn"), PnLexer)
    assert isinstance(get_lexer_for_filename("robot.pn"), PnLexer)


@pytest.mark.parametrize("model", MODELS, ids=[str(m.relative_to(REPO)) for m in MODELS])
def test_every_model_lexes_without_an_error_token(model):
    tokens = list(PnLexer().get_tokens(model.read_text(encoding="utf-8")))
    assert [value for kind, value in tokens if kind in Error] == []


def test_what_the_colours_mean():
    tokens = [(kind, value) for kind, value in PnLexer().get_tokens(
        "module m { places 'pHNa+'; arcs { p -o t * 2; } }  # done\nvar {L}.alpha: fixed = 0.5 unit \"°\";")
        if value.strip()]
    kinds = dict((value, kind) for kind, value in tokens)
    assert kinds["module"] in Keyword.Declaration and kinds["unit"] in Keyword
    assert kinds["'pHNa+'"] in Name.Variable and kinds["L"] in Name.Label
    assert kinds["# done"].__str__().startswith("Token.Comment")
    assert str(kinds["0.5"]) == "Token.Literal.Number.Float" and str(kinds["-o"]) == "Token.Operator"
