"""pnc.frontend.tokens: structured tokens from a CSV a person writes."""

from __future__ import annotations

import pytest

from pnc.errors import PncError
from pnc.model import EnumValue, TokenValue
from pnc.frontend.load import load_text
from pnc.frontend.tokens import parse_fixed, read_tokens_csv

MODEL = load_text("""
    enum Link { HN, TR }
    enum Axis { alpha, beta, gamma }
    enum Action { add, goto }
    token Command { module: Link; axis: Axis; action: Action; degrees: fixed; start_at: fixed; count: int; urgent: bool; }
    module m { places pCommands: Command; transitions t; arcs { pCommands -> t; } ports in pCommands; }
""").model


def write(tmp_path, text: str):
    path = tmp_path / "commands.csv"
    path.write_text(text, encoding="utf-8")
    return path


def test_header_in_any_order_comments_and_case_insensitive_enums(tmp_path):
    path = write(tmp_path, "# the paper's figure 5\n\n"
                           "start_at, module, axis, action, degrees, count, urgent\n"
                           "0, hn, GAMMA, add, 5, 1, true   # first\n"
                           "60.25, TR, beta, Goto, -40.5, -2, False\n")
    tokens = read_tokens_csv(MODEL, "pCommands", path)
    assert tokens == [
        TokenValue("Command", (EnumValue("Link", "HN"), EnumValue("Axis", "gamma"), EnumValue("Action", "add"),
                               5000, 0, 1, True)),
        TokenValue("Command", (EnumValue("Link", "TR"), EnumValue("Axis", "beta"), EnumValue("Action", "goto"),
                               -40500, 60250, -2, False)),
    ]


@pytest.mark.parametrize("text, message, where", [
    ("module,axis,action,degrees,start_at,count,urgnt\n", "unknown column 'urgnt'", "2:43"),
    ("module,axis,action,degrees,start_at,count\n", "missing column(s) urgent", "2:1"),
    ("module,axis,action,degrees,start_at,count,urgent\nHN,gama,add,5,0,1,true\n", "'gama' is not a member of Axis", "3:4"),
    ("module,axis,action,degrees,start_at,count,urgent\nHN,gamma,add,5.0001,0,1,true\n",
     "field degrees expects a number with at most 3 decimals", "3:14"),
    ("module,axis,action,degrees,start_at,count,urgent\nHN,gamma,add,5,0,1.5,true\n", "field count expects an integer", "3:18"),
    ("module,axis,action,degrees,start_at,count,urgent\nHN,gamma,add,5,0,1\n", "expected 7 cells", "3:1"),
    ("module,axis,action,degrees,start_at,count,urgent\nHN,gamma,add,5,0,1,yes\n", "expects true or false", "3:20"),
    ("", "missing header row (expected module, axis, action, degrees, start_at, count, urgent)", "1:1"),
])
def test_mistakes_point_at_file_line_and_column(tmp_path, text, message, where):
    path = write(tmp_path, "# header follows\n" + text)
    with pytest.raises(PncError) as raised:
        read_tokens_csv(MODEL, "pCommands", path)
    rendered = raised.value.render()
    assert message in rendered
    assert f"{path}:{where}:" in rendered


def test_did_you_mean_for_columns_and_members(tmp_path):
    path = write(tmp_path, "module,axis,action,degrees,start_at,count,urgnt\n")
    with pytest.raises(PncError) as raised:
        read_tokens_csv(MODEL, "pCommands", path)
    assert "did you mean 'urgent'?" in raised.value.render()


def test_only_typed_places_take_tokens(tmp_path):
    with pytest.raises(PncError, match="not a typed place"):
        read_tokens_csv(MODEL, "pCommand", write(tmp_path, ""))


def test_a_missing_file_is_a_pnc_error(tmp_path):
    with pytest.raises(PncError, match="cannot read token file"):
        read_tokens_csv(MODEL, "pCommands", tmp_path / "nope.csv")


@pytest.mark.parametrize("text, precision, value", [
    ("5", 3, 5000), ("-0.25", 3, -250), ("+1.5", 1, 15), (".5", 3, 500), ("7.", 0, 7), ("1e3", 3, None),
    ("", 3, None), ("-", 3, None), ("1.2345", 3, None), ("٣", 3, None),
])
def test_parse_fixed_is_exact(text, precision, value):
    assert parse_fixed(text, precision) == value
