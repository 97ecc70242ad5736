"""Processor files translated into pnc's logic, and what is outside the subset.

GPenSIM's own traces for translated processors are in test_gpensim_oracle.py
(tests/data/gpensim/processors, modules, resources, and the factory fixture);
these tests pin the translation of each construct and the located reports.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from pnc.backends.printer import print_model
from pnc.frontend.load import load

DEF = ("function [png] = line_pdf()\npng.PN_name = 'Line';\n"
       "png.set_of_Ps = {'pIn', 'pMid', 'pOut'};\npng.set_of_Ts = {'tA', 'tB'};\n"
       "png.set_of_As = {'pIn', 'tA', 1, 'tA', 'pMid', 1, 'pMid', 'tB', 1, 'tB', 'pOut', 1};\n")
MAIN = ("global global_info\nglobal_info.count = 0;\nglobal_info.mode = 'idle';\nglobal_info.LIMIT = 3;\n"
        "pns = pnstruct('line_pdf');\ndyn.m0 = {'pIn', 5};\ndyn.ft = {'allothers', 1};\n"
        "dyn.ip = {'tA', 1};\npni = initialdynamics(pns, dyn);\n")


def model_with(tmp_path: Path, main: str = MAIN, **processors: str):
    (tmp_path / "line_pdf.m").write_text(DEF)
    (tmp_path / "main.m").write_text(main)
    for name, text in processors.items():
        (tmp_path / f"{name}.m").write_text(text)
    return load(tmp_path)


def logic(result, transition: str):
    return result.model.logic_of(transition)


def reports(result) -> list:
    return [w for w in result.warnings if "cannot translate" in w.message or "this statement of the processor logic" in w.message]


def test_common_pre_dispatches_on_the_transition_name(tmp_path):
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "global global_info\nswitch transition.name\n  case 'tA'\n"
                        "    fire = global_info.count < global_info.LIMIT;\n"
                        "    if fire, global_info.count = global_info.count + 1; end\n"
                        "  otherwise\n    fire = ntokens('pOut') < 2;\nend\n")
    text = print_model(result.model)
    assert "guard (count < 3);" in text and "count = (count + 1);" in text
    assert "guard (tokens(pOut) < 2);" in text and reports(result) == []


def test_string_pigeon_holes_become_enums(tmp_path):
    result = model_with(tmp_path, tB_post="function [] = tB_post(transition)\nglobal global_info\n"
                        "if strcmp(global_info.mode, 'idle')\n  global_info.mode = 'busy';\n"
                        "else\n  global_info.mode = 'idle';\nend\n")
    model = result.model
    assert [e.members for e in model.enums] == [("idle", "busy")]
    assert [v.name for v in model.variables] == ["mode"]
    assert logic(result, "tB").on_complete


def test_a_number_that_becomes_fractional_is_a_fixed_variable(tmp_path):
    result = model_with(tmp_path, tA_post="function [] = tA_post(transition)\nglobal global_info\n"
                        "global_info.count = global_info.count + 0.5;\n")
    assert [(v.name, v.type.kind) for v in result.model.variables] == [("count", "fixed")]


def test_timesfired_is_a_counter_the_transition_keeps(tmp_path):
    result = model_with(tmp_path, tB_pre="function [fire, transition] = tB_pre(transition)\n"
                        "fire = timesfired('tA') > timesfired('tB');\n")
    model = result.model
    assert {v.name for v in model.variables} == {"timesfired_tA", "timesfired_tB"}
    assert logic(result, "tA").on_complete and logic(result, "tB").guard is not None


def test_an_assignment_on_an_attempt_that_does_not_fire_is_reported(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nglobal global_info\n"
                        "global_info.count = global_info.count + 1;   % counts the attempts\n"
                        "fire = global_info.count > 2;\n")
    (report,) = reports(result)
    assert "'tA'" in report.message and "at every attempt" in report.message and "approximately" in report.message
    assert (report.span.file.endswith("tA_pre.m"), report.span.line, report.span.column) == (True, 3, 1)
    assert logic(result, "tA").guard is not None   # kept, with the assignment made when a firing starts


def test_random_numbers_and_gpensims_internals_are_reported(tmp_path):
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "global PN\nif strcmp(transition.name, 'tA')\n  fire = randperm(3) < 2;\n"
                        "else\n  fire = PN.X(1) > 0;\nend\n")
    found = {w.message.split("'")[1]: w for w in reports(result)}
    assert "'randperm' draws random numbers pnc does not draw" in found["tA"].message and found["tA"].span.line == 4
    assert "GPenSIM's internal state PN" in found["tB"].message and found["tB"].span.line == 6


def test_random_numbers_in_processors_are_drawn_from_pncs_stream(tmp_path):
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "if strcmp(transition.name, 'tA')\n  v = randi([1, 4]);\n  if v == 1\n    fire = 1;\n"
                        "  else\n    fire = 0;\n  end\nelse\n  fire = rand(1) < 0.5;\nend\n")
    assert reports(result) == []
    guard = logic(result, "tA").guard
    from pnc.model.visit import walk

    draws = [n for n in walk(guard) if getattr(n, "site", None) is not None]
    assert [d.func for d in draws] == ["randi"] and draws[0].moment  # drawn again at every loop, as GPenSIM
    assert [n.func for n in walk(logic(result, "tB").guard) if getattr(n, "site", None) is not None] == ["rand"]


def test_a_drawn_number_read_twice_is_not_drawn_twice(tmp_path):
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "global global_info\nr = rand();\nif r < 0.3\n  fire = 1;\nelseif r < 0.6\n  fire = 1;\n"
                        "else\n  fire = 0;\nend\n")
    found = [w.message for w in reports(result) if "'tA'" in w.message]
    assert "read in more than one place" in found[0] and "guard dropped" in found[-1]  # left out, as GPenSIM's
    assert all("cannot translate" not in m for m in found)  # only that statement and what reads it


def test_conditional_resources_are_reported(tmp_path):
    main = MAIN.replace("pni =", "dyn.re = {'Robot', 1, inf};\npni =")
    result = model_with(tmp_path, main, tA_pre="function [fire, transition] = tA_pre(transition)\n"
                        "if ntokens('pMid') > 1\n  fire = requestSR({'Robot', 1});\nelse\n  fire = 1;\nend\n")
    (report,) = reports(result)
    assert "the resources it requests differ from one run to the next" in report.message
    assert report.span.line == 3


def test_a_processor_with_a_syntax_error_is_a_warning(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nfire = (1;\n")
    warning = next(w for w in result.warnings if "cannot read the processor file 'tA_pre.m'" in w.message)
    assert warning.span.line == 2 and logic(result, "tA") is None


def test_a_translated_model_checks_simulates_and_compiles_without_edits(tmp_path):
    source = tmp_path / "gpensim"
    source.mkdir()
    model_with(source, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\nglobal global_info\n"
               "fire = 1;\nif strcmp(transition.name, 'tA')\n  fire = global_info.count < 3;\nend\n",
               COMMON_POST="function [] = COMMON_POST(transition)\nglobal global_info\n"
               "if strcmp(transition.name, 'tA')\n  global_info.count = global_info.count + 1;\nend\n")
    converted = tmp_path / "line.pn"

    def pnc(*args):
        run = subprocess.run([sys.executable, "-m", "pnc.cli", *args], capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        return run
    pnc("convert", str(source), "-o", str(converted))
    assert pnc("check", str(converted)).stderr == ""
    original = pnc("simulate", str(source)).stdout
    assert pnc("simulate", str(converted)).stdout == original
    assert original.count("complete tA") == 3
    pnc("compile", str(converted), "--semantics", "pnc", "-o", str(tmp_path / "out"))


# --------------------------------------------------------------------------
# Broken MATLAB never gives a traceback: the main file and a processor file, mutated

import io  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402
from contextlib import redirect_stderr, redirect_stdout  # noqa: E402

from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

from pnc.cli import main  # noqa: E402
from test_mutation import _one_mutation  # noqa: E402

FACTORY = Path(__file__).parent / "fixtures" / "gpensim" / "factory"


@st.composite
def mutated_file(draw):
    name = draw(st.sampled_from(["msf_factory.m", "COMMON_PRE.m", "tProduce_post.m"]))
    text = (FACTORY / name).read_text(encoding="utf-8")
    for _ in range(draw(st.integers(1, 3))):
        text = draw(_one_mutation(text))
    return name, text


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_file())
def test_a_mutated_gpensim_folder_is_read_or_a_located_error(mutant):
    name, text = mutant
    with tempfile.TemporaryDirectory() as folder:
        for file in FACTORY.glob("*.m"):
            shutil.copy(file, folder)
        (Path(folder) / name).write_text(text, encoding="utf-8")
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            status = main(["check", folder])
    assert status in (0, 2) and "Traceback" not in err.getvalue()
    if status == 2:
        assert ": error: " in err.getvalue()


def test_new_colours_make_a_colour_set_on_the_places_that_hold_them(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\n"
                        "if ntokens('pIn') > 2\n  transition.new_color = 'red';\nelse\n"
                        "  transition.new_color = {'blue', 'rush hour'};\nend\nfire = 1;\n")
    model = result.model
    assert [(r.name, r.field_names()) for r in model.records] == [("Colors", ("red", "blue", "rush_hour"))]
    assert {p.name for p in model.places if p.token_type} == {"pMid", "pOut"}  # tB inherits: pOut too
    text = print_model(model)
    assert "o.red = true;" in text and "o.rush_hour = true;" in text and "o.blue = false" not in text
    assert logic(result, "tB").output == "o" and reports(result) == []
    assert not [w for w in result.warnings if "colour" in w.message]


def test_override_clears_the_colours_it_does_not_name(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\n"
                        "transition.new_color = 'red';\nfire = 1;\n",
                        tB_pre="function [fire, transition] = tB_pre(transition)\n"
                        "transition.new_color = {'green'};\ntransition.override = 1;\nfire = 1;\n")
    text = print_model(result.model)
    assert "o.red = false;" in text and "o.green = true;" in text and reports(result) == []


def painted_then(folder: Path, colours: str, tb_pre: str):
    """The line with tA painting `colours` (a MATLAB value) and tB_pre's body `tb_pre`, in a new `folder`."""
    folder.mkdir()
    return model_with(folder, tA_pre=f"function [fire, transition] = tA_pre(transition)\n"
                      f"transition.new_color = {colours};\nfire = 1;\n",
                      tB_pre="function [fire, transition] = tB_pre(transition)\n" + tb_pre)


def test_colour_selectors_become_selects(tmp_path):
    selectors = {"tokenAnyColor('pMid', 1, {'red', 'blue'})": "(tok1.red or tok1.blue)",
                 "tokenAllColor('pMid', 1, {'red', 'blue'})": "(tok1.red and tok1.blue)",
                 "tokenEXColor('pMid', 1, {'red'})": "((tok1.red and not (tok1.blue)) and not (tok1.green))",
                 "tokenWOAnyColor('pMid', 1, {'red'})": "not (tok1.red)",
                 "tokenColorless('pMid', 1)": "((not (tok1.red) and not (tok1.blue)) and not (tok1.green))"}
    for k, (call, where) in enumerate(selectors.items()):
        result = painted_then(tmp_path / str(k), "{'red', 'blue', 'green'}",
                              f"tokID = {call};\ntransition.selected_tokens = tokID;\nfire = tokID;\n")
        assert f"select tok1 from pMid where {where};" in print_model(result.model), call
        assert reports(result) == []


def test_get_color_hands_a_tokens_colours_on(tmp_path):
    """`new_color = get_color(...)`: the colours of the token found (a colour selector's, or the
    oldest that tokenArrivedEarly picks), only those under override (tests/data/gpensim/colour_copy
    has GPenSIM's trace)."""
    picks = {"tokID = tokenArrivedEarly('pMid', 1);\ncolors = get_color('pMid', tokID);\n":
             ("select tok1 from pMid;", "o.red = tok1.red;"),
             "tokID = tokenAnyColor('pMid', 1, {'red'});\nif (tokID)\n  colors = get_color('pMid', tokID);\n"
             "  transition.new_color = colors;\nend\n":
             ("select tok1 from pMid where tok1.red;", "o.red = (o.red or tok1.red);")}
    for k, (pick, (select, copy)) in enumerate(picks.items()):
        override = "transition.override = 1;\n" if k == 0 else ""
        body = pick + ("transition.new_color = colors;\n" if k == 0 else "") + override + \
            "transition.selected_tokens = tokID;\nfire = tokID;\n"
        result = painted_then(tmp_path / str(k), "{'red', 'blue'}", body)
        text = print_model(result.model)
        assert select in text and copy in text and reports(result) == [], text
        assert ("o.blue = tok1.blue;" if k == 0 else "o.blue = (o.blue or tok1.blue);") in text, text
    late = painted_then(tmp_path / "late", "'red'", "tokID = tokenArrivedLate('pMid', 1);\n"
                        "transition.new_color = get_color('pMid', tokID);\ntransition.selected_tokens = tokID;\n"
                        "fire = tokID;\n")
    assert "no selection of one token found" in reports(late)[0].message   # the newest: not a select


def test_colour_selections_outside_the_subset_are_reported(tmp_path):
    cases = {"tokID = tokenAnyColor('pMid', 1, {'red'});\nif ntokens('pOut') > 0\n  transition.selected_tokens = tokID;"
             "\nend\nfire = tokID;\n": "not given to transition.selected_tokens",   # on some paths only
             "tokID = tokenAnyColor('pMid', 2, {'red'});\ntransition.selected_tokens = tokID;\nfire = tokID;\n":
                 "for 2 tokens",
             "tokID = tokenAnyColor('pIn', 1, {'red'});\ntransition.selected_tokens = tokID;\nfire = tokID;\n":
                 "not an input place",
             "c = get_color('pMid', 1);\nfire = 1;\n": "no selection of one token found"}
    for k, (body, reason) in enumerate(cases.items()):
        result = painted_then(tmp_path / str(k), "'red'", body)
        report = reports(result)[0]   # the statement itself; what uses its value is named after it
        assert reason in report.message and report.span.file.endswith("tB_pre.m"), report.message


def test_helper_functions_called_by_a_processor_are_inlined(tmp_path):
    (tmp_path / "allow.m").write_text("function [fire, transition] = allow(transition, limit)\nglobal global_info\n"
                                      "fire = global_info.count < limit;\nif fire\n"
                                      "    global_info.count = bump(global_info.count);\nend\n")
    (tmp_path / "bump.m").write_text("function y = bump(x)\ny = x + 1;\n")
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "fire = 1;\nif strcmp(transition.name, 'tA')\n  [fire, transition] = allow(transition, 2);\n"
                        "  return\nend\nfire = ntokens('pMid') > 0;\n")
    text = print_model(result.model)
    assert "guard (count < 2);" in text and "count = (count + 1);" in text and reports(result) == []
    assert "guard (tokens(pMid) > 0);" in text


def test_string_tests_on_the_transition_name_fold_away(tmp_path):
    result = model_with(tmp_path, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "fire = 1;\nif ~isempty(strfind(transition.name, 'B')) && strcmp(transition.name(1:end-1), 't')\n"
                        "  fire = isempty(tokIDs('pOut')) || tokenArrivedEarly('pMid', 2) == 0;\nend\n")
    assert logic(result, "tA") is None
    assert print_model(result.model).count("guard ((tokens(pOut) == 0) or") == 1 and reports(result) == []


def test_fine_decimals_in_the_logic_raise_the_precision(tmp_path):
    result = model_with(tmp_path, tA_post="function [] = tA_post(transition)\nglobal global_info\n"
                        "global_info.count = global_info.count + 0.0005;\n")
    assert result.model.precision == 4 and reports(result) == []


def test_translated_logic_that_fails_pnc_checks_is_left_out_not_fatal(tmp_path):
    from pnc.frontend.gpensim import _checked_logic
    from pnc.frontend.syntax import ParsedFile
    from pnc.model import Logic, Name

    model_with(tmp_path)
    good = load(tmp_path)
    parsed = ParsedFile(str(tmp_path / "main.m"), (*(i for i in _items(tmp_path)),
                                                   Logic("tA", (), Name("no_such_variable"))))
    warnings = []
    (kept,) = _checked_logic(parsed, "line", good.model.sources, warnings)
    assert not any(isinstance(i, Logic) for i in kept.items)
    assert "the logic pnc translated for 'tA' does not pass pnc's checks" in warnings[0].message


def _items(folder):
    from pnc.frontend.gpensim import read_gpensim
    files, _, _, _, _ = read_gpensim(folder)
    return files[0].items


def test_progress_bars_and_fields_gpensim_never_reads_are_left_out_by_name(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\n"
                        "h = waitbar(0.5, 'running');\ntransition.selected_token = 1;\n"
                        "fire = ntokens('pIn') > 1;\n")
    assert print_model(result.model).count("guard (tokens(pIn) > 1);") == 1 and reports(result) == []
    (field,) = [w.message for w in result.warnings if "selected_token " in w.message]
    assert "GPenSIM never reads it back" in field
    assert any("printing statement" in w.message for w in result.warnings)


def test_a_table_pnc_could_not_compute_is_reported_with_its_reason(tmp_path):
    main = MAIN.replace("global_info.LIMIT = 3;", "global_info.LIMIT = 3;\nglobal_info.limits = dictionary('tA', 3);")
    result = model_with(tmp_path, main, COMMON_PRE="function [fire, transition] = COMMON_PRE(transition)\n"
                        "global global_info\nfire = ntokens('pMid') < global_info.limits(transition.name);\n")
    assert reports(result) and all("'dictionary' is neither a MATLAB function" in r.message for r in reports(result))


def _starts(result, transition: str) -> int:
    from pnc.pipeline import simulate
    return sum(1 for e in simulate(result.model).events if e.kind == "start" and e.transition == transition)


def test_colours_read_back_by_position_are_value_fields(tmp_path):
    """GPenSIM's colours are a list of strings: `colors{k}` is the colour set's value field at<k> (an
    enum of the strings written there, or a number where str2num reads one); tests/data/gpensim/
    colour_values has GPenSIM's trace.  The issue's example: the token's colours are {'a', 'b'}, so
    colour 1 is never 'b' and tB never fires (pnc fired it on every token before)."""
    never = painted_then(tmp_path / "never", "{'a', 'b'};\ntransition.override = 1", "tokID = tokenArrivedEarly('pMid', 1);\n"
                         "fire = strcmp(get_color('pMid', tokID){1}, 'b');\ntransition.selected_tokens = tokID;\n")
    text = print_model(never.model)
    assert "enum ColourText { none, a, b }" in text and "at1: ColourText;" in text, text
    assert "guard (tok1.at1 == ColourText.b);" in text and reports(never) == [], text
    assert _starts(never, "tA") == 5 and _starts(never, "tB") == 0
    counted = painted_then(tmp_path / "counted", "{'job', '7'};\ntransition.override = 1", "tokID = tokenArrivedEarly('pMid', 1);\n"
                           "colors = get_color('pMid', tokID);\nn = str2num(colors{2});\n"
                           "transition.new_color = {colors{1}, num2str(n * 2)};\ntransition.override = 1;\n"
                           "transition.selected_tokens = tokID;\nfire = n > 5;\n")
    text = print_model(counted.model)
    assert "at2: int;" in text and "guard (tok1.at2 > 5);" in text, text
    assert "o.at1 = tok1.at1;" in text and "o.at2 = (tok1.at2 * 2);" in text and reports(counted) == [], text
    assert "o.job = (tok1.at1 == ColourText.job);" in text, text   # the colour flags follow the values


def test_colours_by_position_where_gpensim_sorts_them(tmp_path):
    """new_color from COMMON_PRE is united with the others' (MATLAB's union: sorted, each once): known
    strings are sorted when the model is read; run-time ones are named.  A reader of a place that a
    transition fills without override (GPenSIM sorts the union of its colours) is named too."""
    common = "function [fire, transition] = COMMON_PRE(transition)\nif strcmp(transition.name, 'tA')\n" \
             "  transition.new_color = {'zeta', 'alpha'};\n  transition.override = 1;\nend\nfire = 1;\n"
    reader = "function [fire, transition] = tB_pre(transition)\ntokID = tokenArrivedEarly('pMid', 1);\n" \
             "colors = get_color('pMid', tokID);\nfire = strcmp(colors{1}, 'alpha');\n" \
             "transition.selected_tokens = tokID;\n"
    (tmp_path / "sorted").mkdir()
    sorted_ = model_with(tmp_path / "sorted", COMMON_PRE=common, tB_pre=reader)
    text = print_model(sorted_.model)
    assert "o.at1 = ColourText.alpha;" in text and reports(sorted_) == [], text
    assert _starts(sorted_, "tB") == 5
    (tmp_path / "runtime").mkdir()
    runtime = model_with(tmp_path / "runtime", COMMON_PRE=common.replace(
        "{'zeta', 'alpha'}", "{'zeta', num2str(ntokens('pIn'))}"), tB_pre=reader)
    assert any("GPenSIM sorts them" in w.message for w in reports(runtime)), reports(runtime)
    (tmp_path / "inherited").mkdir()
    inherited = model_with(tmp_path / "inherited", COMMON_PRE=common.replace("  transition.override = 1;\n", ""),
                           tB_pre=reader)
    found = [w for w in reports(inherited) if "by position" in w.message]
    assert found and "approximately" in found[0].message and "without override" in found[0].message
    (tmp_path / "unwritten").mkdir()   # no new_color anywhere: the tokens have no colours to read back
    unwritten = model_with(tmp_path / "unwritten", tB_pre=reader.replace(
        "tokenArrivedEarly('pMid', 1)", "tokenAnyColor('pMid', 1, {'alpha'})").replace("fire = strcmp", "fire = ~strcmp"))
    assert any("no transition.new_color of the model writes" in w.message for w in reports(unwritten))


def test_colours_read_back_outside_the_subset_are_named(tmp_path):
    """Each is the located warning of a statement left out, never a crash of the translation."""
    cases = ["colors{'a'}", "colors{[1 2]}", "colors{0}", "colors{1} + 1", "num2str(nan)", "colors",
             "num2str(colors{1})", "strcmp(colors{1}, 3)", "{colors{1}, 3}"]
    for k, case in enumerate(cases):
        body = ("tokID = tokenArrivedEarly('pMid', 1);\ncolors = get_color('pMid', tokID);\n"
                f"fire = {case};\ntransition.selected_tokens = tokID;\n")
        found = reports(painted_then(tmp_path / str(k), "{'a', '1'};\ntransition.override = 1", body))
        assert found and found[0].span.file.endswith("tB_pre.m") and found[0].span.line == 4, (case, found)


def test_colours_and_strings_compared_in_part_or_case_folded(tmp_path):
    """strncmp on a colour read back: the strings written there that begin so; strcmpi (on a colour
    or a string-valued global_info field) folds the case, as MATLAB does."""
    result = painted_then(tmp_path / "n", "{'Junior', 'x'};\ntransition.override = 1",
                          "tokID = tokenArrivedEarly('pMid', 1);\ncolors = get_color('pMid', tokID);\n"
                          "fire = strncmp(colors{1}, 'Jun', 3) && strcmpi(colors{2}, 'X');\n"
                          "transition.selected_tokens = tokID;\n")
    text = print_model(result.model)
    assert "guard ((tok1.at1 == ColourText.Junior) and (tok1.at2 == ColourText.x));" in text, text
    assert reports(result) == [] and _starts(result, "tB") == 5
    folded = model_with(tmp_path, tB_pre="function [fire, transition] = tB_pre(transition)\nglobal global_info\n"
                        "fire = strcmpi(global_info.mode, 'IDLE');\nglobal_info.mode = 'busy';\n")
    assert "guard (mode == ModeValue.idle);" in print_model(folded.model), print_model(folded.model)


ONCE = {
    "tA_pre": "function [fire, transition] = tA_pre(transition)\nglobal global_info\nr = rand;\n"
              "if r < 0.5\n  a = 1;\nelse\n  a = 0;\nend\nif r >= 0.5\n  b = 1;\nelse\n  b = 0;\nend\n"
              "global_info.count = global_info.count + a + b;\nfire = 1;\n",
    "tB_post": "function [] = tB_post(transition)\nglobal global_info\nd = normrnd(0, 1);\n"
               "if d < -1\n  d = -1;\nend\nglobal_info.low = min(global_info.low, d);\n",
}


def test_a_number_drawn_once_and_read_twice_is_one_draw_in_every_execution(tmp_path):
    """`r = rand;` read by two conditions (football_MSF's colour choice), a draw clamped and then
    used (Od1nB's bus delay): GPenSIM draws once, so a + b is 1 at every firing and the clamped
    value is never below -1.  pnc draws into a variable first, in the reference, the Python
    runtime, the generated Python and the generated C."""
    from randomnets import compile_c, have_gcc, load_python_controller, run_program
    from randomnets import seeded_python_trace
    from test_draws import _seeded_reference

    import pnc

    main = MAIN.replace("global_info.count = 0;", "global_info.count = 0;\nglobal_info.low = 0;\n"
                        "global_info.STOP_AT = 20;")
    result = model_with(tmp_path, main, **ONCE)
    assert reports(result) == [] and sorted(result.migration.fully) == ["tA", "tB"]
    text = print_model(result.model)
    assert text.count("rand()") == 1 and text.count("normrnd(") == 1, text
    model, out = result.model, tmp_path / "out"
    pnc.compile(model, out)
    module = load_python_controller(out / f"{model.name}.py")
    until = model.dynamics.stop_at
    if have_gcc():
        compile_c([out / f"{model.name}_trace.c"], out / "trace", ["-I", str(out)])
    lows = set()
    for seed in range(6):
        expected = _seeded_reference(model, seed)
        assert [int(c) for c in re.findall(r"count=(\d+)", expected)] == [1, 2, 3, 4, 5], expected  # a + b == 1
        lows |= {float(v) for v in re.findall(r"low=(-?[0-9.]+)", expected)}
        assert seeded_python_trace(module, until, seed) == expected
        if have_gcc():
            assert run_program([str(out / "trace"), "--seed", str(seed), str(until / model.tick_scale())]) == expected
    assert min(lows) == -1.0, lows  # clamped on some seed, never below


def test_break_and_continue_in_a_loop_pnc_unrolls(tmp_path):
    """The loop's range is known when the model is read, so it is unrolled and each path skips what
    a jump skips (GPenSIM 10's trace: tests/data/gpensim/loop_jumps)."""
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nfire = 1;\n"
                        "for k = [3 5]\n  if ntokens('pIn') ~= k\n    continue;\n  end\n  fire = 0;\nend\n",
                        tB_pre="function [fire, transition] = tB_pre(transition)\nn = 0;\nfor k = 1:10\n"
                        "  if k > ntokens('pMid')\n    break;\n  end\n  n = n + 1;\nend\nfire = n == 2;\n")
    assert reports(result) == [] and sorted(result.migration.fully) == ["tA", "tB"]
    text = print_model(result.model)
    assert "guard ((tokens(pIn) != 3) and (tokens(pIn) != 5));" in text
    tb = next(line for line in text.splitlines() if "logic tB" in line or "tokens(pMid)" in line)
    assert "(1 > tokens(pMid))" in text and "(3 > tokens(pMid))" in text and "(4 > tokens(pMid))" not in text, tb


def test_a_jump_outside_a_loop_is_named(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nfire = 1;\nbreak;\n")
    (report,) = [w for w in reports(result) if "'tA'" in w.message]
    assert "'break' outside a loop" in report.message and report.span.line == 3


def test_a_number_the_guard_and_the_firing_both_read_costs_only_its_statement(tmp_path):
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nglobal global_info\n"
                        "r = rand;\nfire = r < 0.5;\nglobal_info.count = global_info.count + r;\n",
                        tB_pre="function [fire, transition] = tB_pre(transition)\nfire = ntokens('pMid') > 1;\n")
    found = [w for w in reports(result) if "'tA'" in w.message]
    assert found and found[0].span.line == 3 and "read in more than one place" in found[0].message
    assert all("cannot translate" not in w.message for w in found) and result.migration.not_at_all == []


def test_a_draw_made_in_a_loop_is_not_merged_into_one_number(tmp_path):
    """`for k = 1:2, x = rand; ...` draws twice in GPenSIM; reading each number twice must not
    become one draw (pnc cannot tell the reads apart), so it is not translated, and named."""
    result = model_with(tmp_path, tA_pre="function [fire, transition] = tA_pre(transition)\nglobal global_info\n"
                        "for k = 1:2\n  x = rand;\n  if x < 0.5\n    a = 1;\n  else\n    a = 0;\n  end\n"
                        "  if x >= 0.5\n    a = a + 1;\n  end\n  global_info.count = global_info.count + a;\nend\n"
                        "fire = 1;\n")
    text = print_model(result.model)
    assert "drawn_tA" not in text
    assert any("more than once on one" in w.message for w in reports(result)), [w.message for w in reports(result)]
