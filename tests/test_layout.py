"""`pnc fmt` (pnc.frontend.layout): the canonical layout is idempotent, keeps
every comment, never changes what a model says, and does not depend on how
the input was spaced."""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pnc.cli import main
from pnc.frontend.layout import format_source, layout
from pnc.frontend.parse import grammar

REPO = Path(__file__).resolve().parents[1]
MODELS = sorted((REPO / "models").rglob("*.pn")) + sorted((REPO / "tests" / "errors" / "warnings").glob("*.pn"))
DOC_BLOCK = re.compile(r"^```pn\n(.*?)^```", re.S | re.M)
DOCS = [m.group(1) for doc in [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
        for m in DOC_BLOCK.finditer(doc.read_text(encoding="utf-8"))]
COMMENT = re.compile(r"[#%][^\n]*")


def comments(text: str) -> list[str]:
    """The comments, from a lexer's view: strings and quoted names hide '#'."""
    stripped = re.sub(r'"(?:[^"\\\n]|\\.)*"|\'[^\'\n]+\'', "", text)
    return [c.rstrip() for c in COMMENT.findall(stripped)]


@pytest.mark.parametrize("source", [m.read_text(encoding="utf-8") for m in MODELS] + DOCS,
                         ids=[str(m.relative_to(REPO)) for m in MODELS] + [f"doc{n}" for n in range(len(DOCS))])
def test_every_model_formats_idempotently_keeping_its_comments_and_meaning(source):
    formatted = format_source(source)  # raises if the syntax tree differs or a second pass changes it
    assert grammar().parse(formatted) == grammar().parse(source)
    assert layout(formatted) == formatted
    assert comments(formatted) == comments(source)
    assert all(len(line) <= 100 or any(c in line for c in "#'\"") or "->" in line for line in formatted.splitlines())


def test_the_canonical_layout():
    source = ("# a cell\nmodule m{places p,q;transitions t;arcs{p->t*2->q;}\n"
              "inhibitors { q -o t * 3; }   # full\nvar x : int=0 in 0..9 ;}\n"
              "logic t{guard x<3 and tokens( p )>=- 1;on complete{if x==1{x=x+1;}else{x=0;}}}\n"
              "dynamics{m0={p:2,};ft={t:0.5};}\n")
    assert layout(source) == """\
# a cell
module m {
    places p, q;
    transitions t;
    arcs { p -> t * 2 -> q; }
    inhibitors { q -o t * 3; }  # full
    var x: int = 0 in 0 .. 9;
}

logic t {
    guard x < 3 and tokens(p) >= -1;
    on complete {
        if x == 1 {
            x = x + 1;
        } else {
            x = 0;
        }
    }
}

dynamics {
    m0 = { p: 2, };
    ft = { t: 0.5 };
}
"""


def test_comments_stay_at_the_end_of_their_line_or_on_their_own_and_line_up():
    source = ("module m {\n    # the places\n    places p;   # one\n    transitions tLong;  # two\n\n\n"
              "    arcs { p -> tLong; }\n}\n# the end\n")
    assert layout(source) == """\
module m {
    # the places
    places p;           # one
    transitions tLong;  # two

    arcs { p -> tLong; }
}

# the end
"""


def test_properties_read_like_calls():
    source = ("module m { places p, q; transitions t; arcs { p -> t -> q; } }\n"
              "property safe \"one token\" : AG not (tokens ( p ) >= 1 and fireable ( t ));\n"
              "property most:bound( p , q );\n")
    assert layout(source).splitlines()[-2:] == [
        'property safe "one token": AG not (tokens(p) >= 1 and fireable(t));', "property most: bound(p, q);"]


def test_a_long_list_is_wrapped_after_a_comma():
    names = ", ".join(f"pPlace{n}" for n in range(20))
    formatted = layout(f"module m {{ places {names}; }}")
    lines = formatted.splitlines()
    assert lines[1].startswith("    places pPlace0, ") and lines[1].endswith(",") and len(lines[1]) <= 100
    assert lines[2].startswith("        pPlace") and lines[-2].endswith("pPlace19;")


def _respaced(source: str, seed: int) -> str:
    """The same tokens with other spacing: a run of spaces becomes other
    spaces, or a line break where no comment follows on that line; a line
    break stays a line break (blank lines and comments keep their place)."""
    chance = random.Random(seed)
    out, i = [], 0
    for match in re.finditer(r"\s+", source):
        out.append(source[i:match.start()])
        run, rest = match.group(0), source[match.end():]
        line_rest = rest.split("\n", 1)[0]
        line_before = source[source.rfind("\n", 0, match.start()) + 1:match.start()]
        quoted = line_before.count('"') % 2 or line_before.count("'") % 2 or "#" in line_before \
            or "%" in line_before
        if "\n" in run:
            out.append("\n" * run.count("\n") + " " * chance.randint(0, 6))
        elif quoted or "#" in line_rest or "%" in line_rest:  # inside a string or a comment, or before one
            out.append(run)
        else:
            out.append(chance.choice([" ", "  ", "\t", "\n", " \n   "]))
        i = match.end()
    out.append(source[i:])
    return "".join(out)


SAMPLES = [(REPO / "models" / "examples" / name).read_text(encoding="utf-8")
           for name in ("mutex.pn", "philosophers.pn", "conveyor.pn")]


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(SAMPLES), st.integers(0, 2**32))
def test_the_layout_does_not_depend_on_the_spacing(source, seed):
    respaced = _respaced(source, seed)
    assume(grammar().parse(respaced) == grammar().parse(source))  # a space that joined two tokens: not a respacing
    assert layout(respaced) == layout(source)


def test_pnc_fmt_rewrites_checks_and_diffs(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text("module m{places p;transitions t;arcs{p->t;}}  # tidy me\n")
    assert main(["fmt", str(model), "--check"]) == 1
    assert f"{model}: not in the canonical layout" in capsys.readouterr().err
    assert main(["fmt", str(tmp_path), "--diff"]) == 1
    assert "+    places p;" in capsys.readouterr().out
    assert model.read_text().startswith("module m{")  # --check and --diff change nothing
    assert main(["fmt", str(tmp_path)]) == 0
    assert model.read_text().endswith("}  # tidy me\n") and "    arcs { p -> t; }\n" in model.read_text()


SHIPPED = sorted(p for p in REPO.rglob("*.pn") if not {".venv", "tests", ".git"} & set(p.relative_to(REPO).parts))


def test_the_project_models_are_in_the_canonical_layout(capsys):
    """A user who runs `pnc fmt --check` on the shipped examples sees them pass."""
    assert len(SHIPPED) >= 14 and any("humanoid" in str(p) for p in SHIPPED)
    assert main(["fmt", "--check", *map(str, SHIPPED)]) == 0, capsys.readouterr().err


def test_a_short_block_stays_on_one_line_a_long_or_commented_one_opens():
    source = ("logic t { guard x < 3; }\nlogic u { guard x < 3; firing_time = 1; }\n"
              "logic v { on start { if x == 1 { x = 0; } else { x = 1; } } }\n"
              "logic w { # why\n guard x > 1; }\n"
              f"logic long {{ guard {' + '.join(['x'] * 40)} > 1; }}\n")
    formatted = layout(source)
    assert formatted.startswith("logic t { guard x < 3; }\n\nlogic u {\n    guard x < 3;\n")
    assert "    on start {\n        if x == 1 {\n            x = 0;\n        } else {" in formatted  # else: open
    assert "logic w {  # why\n    guard x > 1;\n}" in formatted
    assert all(len(line) <= 100 for line in formatted.splitlines())


def test_a_long_line_breaks_where_the_text_binds_loosest():
    operand = " + ".join(["tokens(pPlace)"] * 4) + " >= 1"
    source = ("module m { places pPlace; transitions t; arcs { pPlace -> t; } }\n"
              "property one_way \"the axis never runs a + and a - cycle at once, a long description\": "
              f"AG not ({operand} and {operand});\n"
              "dynamics { m0 = { p: [T { a: 1, b: 2, c: 3 }, T { a: 1, b: 2, c: 3 }, T { a: 1, b: 2, c: 3 }, "
              "T { a: 1, b: 2, c: 3 }] }; }\n")
    lines = layout(source).splitlines()
    at = next(n for n, line in enumerate(lines) if line.startswith("property"))
    assert lines[at].endswith('a long description":')  # the body goes whole to the next line...
    assert lines[at + 1:at + 3] == [f"    AG not ({operand}", f"    and {operand});"]  # ...and breaks at its `and`
    literals = [line for line in lines if "T {" in line]
    assert len(literals) == 2 and all(line.rstrip(",;]} ").endswith("c: 3") for line in literals)  # between literals
