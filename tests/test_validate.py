"""Validation: structure and type errors beyond the golden table, and warnings."""

from __future__ import annotations

import pytest

from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load_text


def check_error(text: str, message: str, line: int | None = None, hint: str | None = None):
    with pytest.raises(PncError) as problem:
        load_text(text, "v.pn")
    diagnostic = problem.value.diagnostics[0]
    assert message in diagnostic.message
    if line is not None:
        assert diagnostic.span.line == line
    if hint is not None:
        assert hint in (diagnostic.hint or "")
    return diagnostic


TYPED = "token C { n: int; }\nmodule m { places pQ: C, pOut: C, p; transitions t; arcs { %s } }\n"


@pytest.mark.parametrize("arcs, message", [
    ("pQ -> t -> pOut;", "selects no C token"),
    ("p -> t -> p; p -> t;", None),
])
def test_typed_places(arcs, message):
    text = TYPED % arcs
    if message is None:
        assert load_text(text, "v.pn").model.arcs
    else:
        check_error(text, message, line=2)


def test_select_rules():
    base = TYPED % "pQ -> t -> pOut;"
    check_error(base + "logic t { select c from p; }", "holds plain tokens")
    check_error(base + "logic t { select c from pOut; }", "not an input place of 't'")
    check_error(base + "logic t { select c from pQ where c.n; }", "where clause must be bool")
    check_error(base + "logic t { select c from pQ; select c from pQ; }", "already a name")
    ok = load_text(base + "logic t { select c from pQ where c.n > 1; }", "v.pn").model
    assert ok.logic[0].selects[0].place == "pQ"


def test_place_declared_with_two_types():
    check_error("token C { n: int; }\nmodule a { places p: C; }\nmodule b { places p; }", "holds plain tokens here")


def test_name_clashes_and_duplicates():
    check_error("module a { places x; transitions x; }", "already a place")
    check_error("module a { places p; }\nmodule a { places q; }", "module 'a' is declared twice", line=2)
    check_error("var x: int = 0;\nvar x: int = 1;", "variable 'x' is declared twice", line=2)
    check_error("module a { places p; transitions t; }\nlogic t { }\nlogic t { }", "declared twice", line=3)
    check_error("module a { places p; transitions t; }\nlogic tt { }", "unknown transition 'tt'", hint="'t'")
    check_error("precision 2;\nprecision 3;", "declared twice", line=2)


def test_logic_errors():
    base = "module a { places p, q; transitions t; arcs { p -> t -> q; } }\nconst K = 3;\nvar b: bool = false;\n"
    check_error(base + "logic t { on start { K = 4; } }", "cannot assign to the constant 'K'")
    check_error(base + "logic t { guard b + 1 > 0; }", "'+' needs numbers")
    check_error(base + "logic t { guard tokens(pp) > 0; }", "unknown place 'pp'", hint="did you mean")
    check_error(base + "logic t { guard mx(1, 2) > 0; }", "unknown function 'mx'", hint="'max'")
    check_error(base + "logic t { guard min(1) > 0; }", "takes 2 argument(s)")
    check_error(base + "logic t { guard b; guard b; }", "a second 'guard'")
    check_error(base + "logic t { firing_time = b; }", "firing time must be fixed")
    check_error(base + "logic t { guard (if b then 1 else false) == 1; }", "branches of 'if'")
    check_error(base + "logic t { guard K == b; }", "cannot compare int with bool")
    check_error("const A: int = 1 / 0;", "division by zero")
    check_error("var x: int = y;", "unknown name 'y'")


def test_constant_folding_follows_c_semantics():
    model = load_text("const A = -7 / 2;\nconst B = -7 mod 2;\nconst C: fixed = 1.5 * -0.333;\n"
                      "const D: fixed = 1 / 3.0;\nconst E = int(-2.7);\nmodule m { places p; }", "v.pn").model
    assert [c.value for c in model.constants] == [-3, -1, -499, 333, -2]


@pytest.mark.parametrize("text", ["", "# only a comment\n", "module a { }\n", "const N = 4;\n"])
def test_an_empty_model_is_an_error_not_a_controller_that_does_nothing(tmp_path, capsys, text):
    path = tmp_path / "empty.pn"
    path.write_text(text)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:1:1: error: the model has no places and no transitions" in err
    assert "Traceback" not in err
    assert main(["compile", str(path), "-o", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def test_warnings_through_the_cli(tmp_path, capsys):
    model = tmp_path / "w.pn"
    model.write_text("module m {\n    places pA, pB, pLonely;\n    transitions tGo, tIdle, tStuck;\n"
                     "    arcs { pA -> tGo -> pB; pLonely -> tStuck; }\n}\nvar unused: int = 0;\n"
                     "dynamics { m0 = { pA: 1 }; }\n")
    assert main(["check", str(model)]) == 0
    captured = capsys.readouterr()
    assert "w: 1 module, 3 places, 3 transitions, 3 arcs" in captured.out
    err = captured.err
    assert f"{model}:3:22: warning: transition 'tIdle' is not connected to any place" in err
    assert "transition 'tStuck' can never fire: its input place 'pLonely' has no initial tokens" in err
    assert "variable 'unused' is never used" in err
    assert "error" not in err


def test_never_fire_is_silent_when_the_place_is_fed():
    model = load_text("module m { places p, q; transitions a, b; arcs { p -> a -> q -> b -> p; } }\n"
                      "dynamics { m0 = { p: 1 }; }", "v.pn")
    assert [w for w in model.warnings if "never fire" in w.message] == []  # (it is a zero-time cycle: test_lint)


def test_check_verbose_lists_modules(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text("module a { places p; transitions t; arcs { p -> t -> p; } }\ndynamics { m0 = { p: 1 }; }")
    assert main(["check", "-v", str(model)]) == 0
    assert "  module a: 1 place, 1 transition, 2 arcs" in capsys.readouterr().out


def test_missing_path_is_an_error(capsys):
    assert main(["check", "does/not/exist.pn"]) == 2
    assert "no such file or directory" in capsys.readouterr().err


def test_all_bad_arcs_and_ports_are_reported_at_once():
    text = ("module m {\n places pA, pB;\n transitions t;\n arcs { pX -> t -> pY; pA -> t; }\n ports pZ;\n}\n"
            "module n { places q; transitions u; arcs { q -> q; } }\n")
    with pytest.raises(PncError) as problem:
        load_text(text, "v.pn")
    found = [(d.span.line, d.span.column, d.message.split(":")[0]) for d in problem.value.diagnostics]
    assert found == [(4, 9, "unknown place or transition 'pX' in an arc of module m"),
                     (4, 20, "unknown place or transition 'pY' in an arc of module m"),
                     (5, 8, "unknown place 'pZ' in the ports of module m"),
                     (7, 44, "arc from place 'q' to place 'q'")]


def test_constant_assignment_outside_the_range_is_an_error():
    base = ("module a { places p, q; transitions t; arcs { p -> t -> q; } }\n"
            "var angle: fixed = 0 in -70 .. 70;\nlogic t { on start { angle = %s; } }\n")
    check_error(base % "-70.5", "outside the range of 'angle'", line=3)
    assert load_text(base % "-70", "v.pn").model.logic[0].on_start[0].value.value == -70000


def test_every_expression_of_the_humanoid_is_resolved_and_typed():
    from dataclasses import fields, is_dataclass
    from pathlib import Path

    from pnc.model import Expr, Name
    from pnc.frontend.load import load
    from pnc.frontend.syntax import DecimalLiteral

    model = load(Path(__file__).resolve().parent.parent / "models" / "humanoid").model
    seen = []

    def walk(value):
        if isinstance(value, tuple):
            for item in value:
                walk(item)
        elif is_dataclass(value) and not isinstance(value, type):
            if isinstance(value, Expr):
                assert not isinstance(value, (Name, DecimalLiteral)), value
                assert value.type is not None, value
                seen.append(value)
            for f in fields(value):
                walk(getattr(value, f.name))

    walk(model.logic)
    assert len(seen) > 100


def test_each_logic_block_reports_its_first_error():
    text = ("module a { places p, q; transitions t, u; arcs { p -> t -> q -> u -> p; } }\nvar n: int = 0;\n"
            "logic t { on start { m = 1; nn = 2; } }\nlogic u { guard n; }\nlogic w { }\n")
    with pytest.raises(PncError) as problem:
        load_text(text, "v.pn")
    assert [(d.span.line, d.message) for d in problem.value.diagnostics] == [
        (3, "unknown variable 'm'"),
        (4, "type mismatch: a guard must be bool, but this is int"),
        (5, "logic for unknown transition 'w'")]


def test_an_empty_pnml_net_is_an_error(tmp_path, capsys):
    path = tmp_path / "empty.pnml"
    path.write_text('<pnml><net id="n"><page id="p"/></net></pnml>')
    for command in (["check", str(path)], ["analyse", str(path)], ["simulate", str(path)]):
        assert main(command) == 2, command
        err = capsys.readouterr().err
        assert f"{path}:1:1: error: the PNML net has no places and no transitions" in err
        assert "Traceback" not in err


@pytest.mark.parametrize("text, message, line_col", [
    ("const N = 99999999999999999999;",
         "the number 99999999999999999999 is outside the 64-bit range of pnc numbers", "1:11"),
    ("var x: fixed = 9999999999999999.5;", "this number is outside the 64-bit range", "1:16"),
    ("dynamics { stop_at = 99999999999999999; }", "this constant is outside the 64-bit range", "1:22"),
    ("dynamics { m0 = { pA: 4294967296 }; }", "initial marking 4294967296 for 'pA' is larger than a token counter",
     "1:23"),
    ("module w { transitions u; arcs { pA -> u * 4294967296; } }", "arc weight 4294967296 is larger", "1:44"),
    ("var x: int = 0;\nlogic t { on start { x = 9223372036854775808; } }", "outside the 64-bit range", "2:26"),
])
def test_numbers_beyond_what_the_generated_code_holds_are_rejected(text, message, line_col):
    base = "module m { places pA, pB; transitions t; arcs { pA -> t -> pB; } }\n"
    with pytest.raises(PncError) as problem:
        load_text(text + "\n" + base, "n.pn")
    diagnostic = problem.value.diagnostics[0]
    assert message in diagnostic.message
    assert f"{diagnostic.span.line}:{diagnostic.span.column}" == line_col


def test_the_largest_numbers_that_fit_are_fine():
    model = load_text("var x: int = 9223372036854775807;\nmodule m { places pA; transitions t; arcs { pA -> t * "
                      "4294967295; } }\ndynamics { m0 = { pA: 4294967295 }; }", "n.pn").model
    assert model.variables[0].initial == 9223372036854775807 and model.arcs[0].weight == 4294967295


def test_repeated_arcs_warn_and_inhibitors_with_two_weights_are_an_error():
    text = ("module m { places p, q; transitions t; arcs { p -> t -> q; p -> t * 2; }\n"
            "  inhibitors { q -o t * 2; q -o t * 2; } }\ndynamics { m0 = { p: 3 }; }")
    result = load_text(text, "d.pn")
    messages = [(w.message, w.span.line, w.span.column) for w in result.warnings]
    assert ("arc p -> t is written 2 times; the weights add up to 3", 1, 60) in messages
    assert ("inhibitor arc q -o t is written 2 times; one applies", 2, 28) in messages
    with pytest.raises(PncError) as problem:
        load_text(text.replace("q -o t * 2; q -o t * 2;", "q -o t * 2; q -o t * 3;"), "d.pn")
    first, note = problem.value.diagnostics
    assert first.message == "inhibitor arc q -o t is written twice with different weights (2 and 3)"
    assert (first.span.line, first.span.column, note.span.column) == (2, 28, 16)


def test_a_misspelt_name_in_a_chain_is_reported_once():
    """`p -> tX -> q` puts tX in two arcs; its misspelling was reported twice
    (issue 21's newcomer walk)."""
    import pytest

    from pnc.errors import PncError
    from pnc.frontend.load import load_text

    with pytest.raises(PncError) as raised:
        load_text("module m { places p, q; transitions tLoad; arcs { p -> tload -> q; } }", "m.pn")
    messages = [d.message for d in raised.value.diagnostics]
    assert messages == ["unknown place or transition 'tload' in an arc of module m"]
