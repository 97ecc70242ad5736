"""The table of typical mistakes: every tests/errors/*.pn fails `pnc check`
with exit 2, no traceback, and exactly the message pinned in its .stderr."""

from __future__ import annotations

from pathlib import Path

import pytest

from pnc.cli import main
from pnc.frontend.parse import MISTAKES, TEXT_MISTAKES, grammar, syntax_diagnostic

ERRORS = Path(__file__).parent / "errors"
CASES = sorted(ERRORS.glob("*.pn"))


def test_there_is_a_case_for_each_required_mistake():
    required = {"syntax_missing_semicolon", "unknown_arc_element", "unknown_port", "unknown_m0", "unknown_ft",
                "unknown_ip", "duplicate_transition", "arc_place_to_place", "arc_transition_to_transition",
                "weight_zero", "weight_negative", "weight_non_integer", "inhibitor_from_transition",
                "negative_firing_time", "unknown_variable", "unknown_field", "unknown_enum_value",
                "type_mismatch", "too_many_decimals",
                # what a new user tripped over (issue 11)
                "syntax_transition_singular", "syntax_slash_comment", "syntax_non_ascii_name",
                "syntax_power_operator", "syntax_missing_brace_at_end",
                # and again (issue 21)
                "duplicate_place_in_module", "duplicate_transition_in_module", "syntax_missing_semicolon_after_arcs",
                "syntax_equals_in_if", "syntax_unit_after_number", "syntax_unit_tu", "syntax_quoted_time",
                "syntax_curly_quotes"}
    assert required <= {c.stem for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_mistake_gives_its_golden_message(case, repo_root, capsys, golden):
    status = main(["check", str(case.relative_to(repo_root))])
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    assert "Traceback" not in captured.err
    assert captured.err.startswith(f"tests/errors/{case.name}:")
    golden(case.with_suffix(".stderr"), captured.err)


@pytest.mark.parametrize("label", list(MISTAKES) + list(TEXT_MISTAKES))
def test_each_typical_mistake_example_is_recognised(label):
    for example in MISTAKES.get(label) or TEXT_MISTAKES[label]:
        try:
            grammar().parse(example)
        except Exception as problem:  # noqa: BLE001 - we inspect what the parser raised
            diagnostic = syntax_diagnostic(problem, example, "<example>")
            assert diagnostic.message.startswith(label), (example, diagnostic.message)
        else:
            pytest.fail(f"{example!r} parses")


WARNINGS = sorted((ERRORS / "warnings").glob("*.pn"))


@pytest.mark.parametrize("case", WARNINGS, ids=[c.stem for c in WARNINGS])
def test_warnings_give_their_golden_message_and_exit_0(case, repo_root, capsys, golden):
    status = main(["check", str(case.relative_to(repo_root))])
    captured = capsys.readouterr()
    assert status == 0
    assert captured.out.startswith(f"{case.stem}: ")
    assert ": error:" not in captured.err and "Traceback" not in captured.err
    golden(case.with_suffix(".stderr"), captured.err)
