"""Syntax highlighting of `.pn` models: a Pygments lexer.

Registered as the Pygments entry point `pn` (pyproject.toml), so
`pygmentize -l pn model.pn`, Sphinx/MkDocs code blocks written ```pn and pnc's
HTML report all colour models the same way.  The keywords are those of
grammar/pnc.lark (tests/test_highlight.py keeps the two lists equal, and the
TextMate grammar in editors/ too).
"""

from __future__ import annotations

import re

from pygments.lexer import RegexLexer, bygroups, words
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Text

from pnc.model.arcs import ARC_KIND_OF_ARROW

#: declarations and block keywords of the language
DECLARATIONS = ("module", "model", "modules", "dynamics", "logic", "enum", "token", "const", "var", "input",
                "import", "precision", "places", "transitions", "arcs", "inhibitors", "ports", "property", "array")
#: keywords inside logic and expressions
STATEMENTS = ("select", "peek", "from", "where", "guard", "on", "start", "complete", "firing_time", "output", "if",
              "then", "else", "warn", "fail", "in", "out", "inout", "unit", "and", "or", "not", "mod", "tokens", "now",
              "fireable", "bound", "follows")
CONSTANTS = ("true", "false")
#: names with a meaning of their own in `dynamics` and in expressions
BUILTINS = ("m0", "ft", "ip", "stop_at", "allothers", "abs", "min", "max", "clamp", "int", "fixed", "bool", "time",
            "randi", "unifrnd", "rand", "randn", "normrnd", "exprnd", "sort", "reverse", "shuffle", "AG", "EF",
            "deadlock")


#: the arrows of the arcs (pnc.model.arcs), the longest first so that "->>" is not read as "->"
_ARROWS = "(" + "|".join(re.escape(arrow) for arrow in sorted(ARC_KIND_OF_ARROW, key=len, reverse=True)) + ")"


class PnLexer(RegexLexer):
    """pnc's modelling language (docs/language.md)."""

    name = "pn"
    aliases = ["pn", "pnc"]
    filenames = ["*.pn"]
    mimetypes = ["text/x-pn"]

    tokens = {
        "root": [
            (r"\s+", Text),
            (r"[#%].*?$", Comment.Single),
            (r'"(?:[^"\\\n]|\\.)*"', String.Double),
            (r"'[^'\n]+'", Name.Variable),  # a quoted element name: 'pHNa+'
            (_ARROWS, Operator),
            (words(DECLARATIONS, suffix=r"\b"), Keyword.Declaration),
            (words(STATEMENTS, suffix=r"\b"), Keyword),
            (words(CONSTANTS, suffix=r"\b"), Keyword.Constant),
            (words(BUILTINS, suffix=r"\b"), Name.Builtin),
            (r"\d+\.\d+", Number.Float),
            (r"\d+", Number.Integer),
            (r"(\{)([A-Za-z_]\w*)(\})", bygroups(Punctuation, Name.Label, Punctuation)),  # a template parameter
            (r"[A-Za-z_]\w*", Name),
            (r"==|!=|<=|>=|\.\.|[-+*/<>=]", Operator),
            (r"[{}()\[\];,:.]", Punctuation),
        ],
    }


def highlighted(source: str) -> str:
    """The model's text as HTML (spans with Pygments' short class names)."""
    from pygments import highlight
    from pygments.formatters import HtmlFormatter

    return highlight(source, PnLexer(), HtmlFormatter(nowrap=True))


def stylesheet() -> str:
    """The CSS of the colours, scoped to `.highlight`."""
    from pygments.formatters import HtmlFormatter

    return HtmlFormatter(style="default").get_style_defs(".highlight")
