"""Processors translated statement by statement: a construct outside the subset
costs only its statement, which is named with file:line:col, the reason and
what leaving it out changes in the run; `pnc check` prints the migration score."""

from __future__ import annotations

from pathlib import Path

from pnc.backends.printer import print_model
from pnc.cli import main
from pnc.frontend.load import load

DEF = ("function [png] = line_pdf()\npng.PN_name = 'Line';\n"
       "png.set_of_Ps = {'pIn', 'pOut'};\npng.set_of_Ts = {'t1', 't2'};\n"
       "png.set_of_As = {'pIn', 't1', 1, 't1', 'pOut', 1, 'pIn', 't2', 1, 't2', 'pOut', 1};\n")
MAIN = ("global global_info\nglobal_info.count = 0;\nglobal_info.STOP_AT = 20;\n"
        "pns = pnstruct('line_pdf');\ndyn.m0 = {'pIn', 4};\ndyn.ft = {'t1', 2, 't2', 2};\n"
        "dyn.re = {'R', 1, inf};\npni = initialdynamics(pns, dyn);\n")


def model_with(tmp_path: Path, **processors: str):
    (tmp_path / "line_pdf.m").write_text(DEF)
    (tmp_path / "main.m").write_text(MAIN)
    for name, text in processors.items():
        (tmp_path / f"{name}.m").write_text(text)
    return load(tmp_path)


def left_out(result) -> list:
    return [w for w in result.warnings if "this statement of the processor logic" in w.message]


def test_an_untranslatable_statement_costs_only_itself(tmp_path):
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nglobal global_info\n"
                        "h = weird_call(3);\nfire = global_info.count < 3;\n"
                        "if fire, global_info.count = global_info.count + 1; end\n")
    text = print_model(result.model)
    assert "guard (count < 3);" in text and "count = (count + 1);" in text
    (warning,) = left_out(result)
    assert warning.span.line == 3 and warning.span.column == 1 and warning.span.file.endswith("t1_pre.m")
    assert "'weird_call'" in warning.message and "nothing reads 'h' afterwards" in warning.message
    assert result.migration.fully == ["t1"]


def test_an_assignment_on_attempts_that_do_not_fire_is_kept_and_named(tmp_path):
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nglobal global_info\n"
                        "global_info.count = global_info.count + 1;\nfire = global_info.count < 3;\n")
    text = print_model(result.model)
    assert "guard ((count + 1) < 3);" in text and "count = (count + 1);" in text
    (warning,) = left_out(result)
    assert warning.span.line == 3 and "at every attempt" in warning.message
    assert result.migration.partly == ["t1"]


def test_a_dropped_guard_is_named_with_its_effect_and_the_rest_is_kept(tmp_path):
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\n"
                        "granted = requestSR({'R', 1});\nc = get_color('pIn', 1);\n"
                        "fire = granted && strcmp(c{1}, 'b');\n",
                        t1_post="function [transition] = t1_post(transition)\nrelease();\n")
    warnings = left_out(result)
    assert [w.span.line for w in warnings] == [3, 4]
    assert "'c' is not known after it" in warnings[0].message
    assert "guard dropped: the transition may fire when GPenSIM would not" in warnings[1].message
    arcs = {(a.source, a.target) for a in result.model.arcs}
    assert ("R", "t1") in arcs and ("t1", "R") in arcs   # the requestSR and release are kept
    assert result.migration.partly == ["t1"] and result.migration.not_at_all == []


def test_the_shared_resource_is_kept_beside_what_is_left_out(tmp_path, capsys):
    """The issue's case: with one shared resource GPenSIM runs t1@2 t1@4 t2@6 t2@8 (one at a time);
    an `error(...)` on a branch no longer costs the resource."""
    pre = ("function [fire, transition] = COMMON_PRE(transition)\n"
           "if ntokens('pIn') < 0, error('impossible'); end\n"
           "fire = requestSR({'R', 1});\n")
    post = "function [transition] = COMMON_POST(transition)\nrelease();\n"
    result = model_with(tmp_path, COMMON_PRE=pre, COMMON_POST=post)
    arcs = {(a.source, a.target) for a in result.model.arcs}
    assert {("R", "t1"), ("R", "t2"), ("t1", "R"), ("t2", "R")} <= arcs
    assert main(["simulate", str(tmp_path)]) == 0
    starts = [line.split()[0] for line in capsys.readouterr().out.splitlines() if " start " in line]
    assert len(starts) == len(set(starts))   # never two firings at once


def test_if_with_an_untranslatable_condition_is_left_out_as_one_statement(tmp_path):
    result = model_with(tmp_path, t1_post="function [transition] = t1_post(transition)\nglobal global_info\n"
                        "if weird_call('pOut') > 2\n  global_info.count = 5;\nend\n"
                        "global_info.count = global_info.count + 1;\n")
    (warning,) = left_out(result)
    assert warning.span.line == 3 and "global_info.count keeps its value here" in warning.message
    assert "count = (count + 1);" in print_model(result.model)


def test_pnc_check_prints_the_migration_score(tmp_path, capsys):
    model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nfire = weird_call('pIn') < 2;\n",
               t2_pre="function [fire, transition] = t2_pre(transition)\nfire = ntokens('pIn') > 1;\n")
    assert main(["check", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "migration: 1 of 2 transitions with processor files translated fully (50 %), 1 partly, 0 not at all" \
        in out


CHAIN = ("function [png] = chain_pdf()\npng.PN_name = 'chain';\npng.set_of_Ps = {'p1', 'p2', 'p3'};\n"
         "png.set_of_Ts = {'t1', 't2'};\n"
         "png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1, 'p2', 't2', 1, 't2', 'p3', 1};\n")


def chain(tmp_path: Path, **processors: str):
    (tmp_path / "chain_pdf.m").write_text(CHAIN)
    (tmp_path / "main.m").write_text("global global_info\nglobal_info.STOP_AT = 10;\npns = pnstruct('chain_pdf');\n"
                                     "dyn.m0 = {'p1', 3};\ndyn.ft = {'t1', 1, 't2', 1};\ndyn.re = {'R', 1, inf};\n"
                                     "pni = initialdynamics(pns, dyn);\nsim = gpensim(pni);\n")
    for name, text in processors.items():
        (tmp_path / f"{name}.m").write_text(text)
    return tmp_path


def starts(capsys, path: Path) -> list[str]:
    assert main(["simulate", str(path)]) == 0
    return [f"{line.split()[2]}@{float(line.split()[0]):g}" for line in capsys.readouterr().out.splitlines()
            if " start " in line]


def test_release_in_a_pre_processor_gives_the_resource_back(tmp_path, capsys):
    """The issue's case: t2_pre releases what t1 took.  GPenSIM (the issue's trace, by completion):
    t1@1 t2@2 t1@2.25 t2@3.25 t1@3.5 t2@4.5; pnc deadlocked after t2@2.  pnc now returns the
    resource when t2 completes (named: GPenSIM returns it when t2's pre-processor runs), so all
    three parts go through, in GPenSIM's order."""
    path = chain(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nfire = requestSR({'R', 1});\n",
                 t2_pre="function [fire, transition] = t2_pre(transition)\nrelease('t1'); fire = 1;\n")
    result = load(path)
    (warning,) = left_out(result)
    assert "approximately: release in a pre-processor" in warning.message and warning.span.line == 2
    assert ("t2", "R") in {(a.source, a.target) for a in result.model.arcs}
    assert [s.split("@")[0] for s in starts(capsys, path)] == ["t1", "t2", "t1", "t2", "t1", "t2"]


def test_fire_on_a_colour_selection_alone_keeps_the_colour_guard(tmp_path, capsys):
    """The issue's case: `fire = tokID` without selected_tokens.  GPenSIM: tA@1 tA@2 (tB never, no
    token is 'b'); pnc fired tB too, the guard lost with the whole logic.  Now exact: pnc's `peek`."""
    (tmp_path / "net_pdf.m").write_text(
        "function [png] = net_pdf()\npng.PN_name = 'net';\npng.set_of_Ps = {'pStart', 'pQ', 'pA', 'pB'};\n"
        "png.set_of_Ts = {'tGen', 'tA', 'tB'};\npng.set_of_As = {'pStart', 'tGen', 1, 'tGen', 'pQ', 1, "
        "'pQ', 'tA', 1, 'tA', 'pA', 1, 'pQ', 'tB', 1, 'tB', 'pB', 1};\n")
    (tmp_path / "main.m").write_text("global global_info\nglobal_info.STOP_AT = 10;\npns = pnstruct('net_pdf');\n"
                                     "dyn.m0 = {'pStart', 2};\ndyn.ft = {'tGen', 1, 'tA', 1, 'tB', 1};\n"
                                     "pni = initialdynamics(pns, dyn);\nsim = gpensim(pni);\n")
    (tmp_path / "tGen_pre.m").write_text("function [fire, transition] = tGen_pre(transition)\n"
                                         "transition.new_color = 'a';\nfire = 1;\n")
    for name, colour in (("tA", "a"), ("tB", "b")):
        (tmp_path / f"{name}_pre.m").write_text(f"function [fire, transition] = {name}_pre(transition)\n"
                                                f"tokID = tokenAnyColor('pQ', 1, {{'{colour}'}});\nfire = tokID;\n")
    assert [s for s in starts(capsys, tmp_path) if not s.startswith("tGen")] == ["tA@1", "tA@2"]
    loaded = load(tmp_path)
    assert loaded.migration.fully == ["tGen", "tA", "tB"]   # a peek: the guard, and the newest token taken
    assert [lg.selects[0].takes for lg in loaded.model.logic if lg.transition in ("tA", "tB")] == [False, False]


def test_resource_max_cap_limits_the_uses(tmp_path, capsys):
    """The issue's case: with dyn.re = {'R', 1, 2} GPenSIM fires t1 twice (pnc fired it five times)."""
    path = chain(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nfire = requestSR({'R', 1});\n",
                 t1_post="function [transition] = t1_post(transition)\nrelease();\n")
    main_file = path / "main.m"
    main_file.write_text(main_file.read_text().replace("{'R', 1, inf}", "{'R', 1, 2}")
                         .replace("{'p1', 3}", "{'p1', 5}"))
    result = load(path)
    assert ("R_uses", 2) in result.model.dynamics.m0 and not result.warnings
    assert [s.split("@")[0] for s in starts(capsys, path)].count("t1") == 2


def test_max_cap_of_several_instances_is_counted_together_and_said(tmp_path):
    path = chain(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nfire = requestSR({'R', 1});\n")
    main_file = path / "main.m"
    main_file.write_text(main_file.read_text().replace("{'R', 1, inf}", "{'R', 2, 3}"))
    result = load(path)
    assert ("R_uses", 6) in result.model.dynamics.m0
    assert any("MAX_CAP 3 is a limit per instance" in w.message for w in result.warnings)


def test_error_in_a_processor_stops_the_run_as_gpensim_does(tmp_path, capsys):
    path = chain(tmp_path, t1_post="function [transition] = t1_post(transition)\n"
                 "if ntokens('p1') <= 1\n    error('the buffer is full');\nend\n")
    result = load(path)
    assert not left_out(result) and result.migration.fully == ["t1"]
    assert 'fail "the buffer is full";' in print_model(result.model)
    assert main(["simulate", str(path)]) == 1
    assert "end error: fail in t1: the buffer is full" in capsys.readouterr().out


def test_get_place_tokens_and_strncmp(tmp_path):
    main_file = chain(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nglobal global_info\n"
                      "fire = get_place('p2').tokens < 2 && strncmp(global_info.mode, 'run', 3);\n",
                      t2_post="function [transition] = t2_post(transition)\nglobal global_info\n"
                      "global_info.mode = 'stopped';\n") / "main.m"
    main_file.write_text(main_file.read_text().replace("global_info.STOP_AT = 10;",
                                                       "global_info.STOP_AT = 10;\nglobal_info.mode = 'running';"))
    result = load(tmp_path)
    assert not left_out(result)
    assert "guard ((tokens(p2) < 2) and (mode == ModeValue.running));" in print_model(result.model)


def test_the_html_report_shows_the_migration_score_and_what_was_left_out(tmp_path):
    model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nfire = weird_call('pIn') < 2;\n")
    out = tmp_path / "report.html"
    assert main(["analyse", str(tmp_path), "--format", "html", "-o", str(out), "--no-progress"]) == 0
    page = out.read_text()
    assert "Migrated from GPenSIM" in page and "migration: 0 of 1 transitions with processor files" in page
    assert "t1_pre.m:2:1: pnc leaves out this statement" in page


def test_release_in_a_pre_processor_against_gpensims_recorded_trace():
    """GPenSIM 10's own trace of the issue's model (tests/data/gpensim_approximate: kept out of the
    oracle models, whose every firing time must match).  pnc fires the same transitions in the same
    order; the resource comes back at t2's completion instead of its start, so t1 restarts up to one
    firing time later, as its warning says."""
    from gpensim_oracle import read_trace

    from pnc.pipeline import simulate

    folder = Path(__file__).parent / "data" / "gpensim_approximate" / "release_in_pre"
    recorded = read_trace(folder / "gpensim_v10.trace")
    assert [(s, c, t) for s, c, t in recorded.fires] == [
        (0, 1, "t1"), (1, 2, "t2"), (1.25, 2.25, "t1"), (2.25, 3.25, "t2"), (2.5, 3.5, "t1"), (3.5, 4.5, "t2")]
    run = simulate(load(folder).model)
    completed = [e.transition for e in run.events if e.kind == "complete"]
    assert completed == [t for _, _, t in recorded.fires]


def test_the_two_output_form_of_token_arrived_early(tmp_path):
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\n"
                        "[tok, ~] = tokenArrivedEarly('pIn', 1);\n[ids, n] = tokenArrivedLate('pIn', 3);\n"
                        "fire = tok && n >= 2;\n")
    assert not left_out(result)
    text = print_model(result.model)
    assert "tokens(pIn) >= 1" in text and "tokens(pIn) >= 3" in text


def test_a_helper_call_on_a_left_out_value_costs_only_the_call(tmp_path):
    (tmp_path / "check_it.m").write_text("function ok = check_it(c)\nok = c > 1;\n")
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\n"
                        "c = weird_call();\nok = check_it(c);\nfire = ntokens('pIn') > 1;\n")
    assert [w.span.line for w in left_out(result)] == [2, 3]
    assert "guard (tokens(pIn) > 1);" in print_model(result.model)


def test_a_run_time_priority_change_becomes_a_priority_variable(tmp_path):
    """GPenSIM's priorset/priorinc/priordec change who wins a conflict: each priority they change
    becomes an int variable the dynamics name (Romssa Arena's queue choice); a value read before it
    changes keeps what it read."""
    result = model_with(tmp_path, t1_post="function [] = t1_post(transition)\np = get_priority('t2');\n"
                        "priorset('t2', p + 1);\npriorinc('t1');\npriordec('t1', p);\n")
    assert not left_out(result)
    assert result.migration.fully == ["t1"]
    model = result.model
    assert (model.priority_var("t1"), model.priority_var("t2")) == ("priority_t1", "priority_t2")
    text = print_model(model)
    assert ("priority_t2_read = priority_t2;\n        priority_t2 = (priority_t2 + 1);\n"
            "        priority_t1 = (priority_t1 + 1);\n        priority_t1 = (priority_t1 - priority_t2_read);") in text


def test_a_priority_change_pnc_cannot_translate_is_named_with_its_effect(tmp_path):
    result = model_with(tmp_path, t1_post="function [] = t1_post(transition)\npriorset('t2', 0.5);\n")
    messages = {w.span.line: w.message for w in left_out(result)}
    assert "not a whole number" in messages[2] and "the priority change is lost" in messages[2]
    assert result.migration.partly == ["t1"]


def test_a_priority_read_before_it_changes_is_copied_only_where_read_again(tmp_path):
    """get_priority's value read after a priorset (here in a branch) reads a copy made before the
    change; a value not read again costs no copy."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    unread = model_with(tmp_path / "a", t1_post="function [] = t1_post(transition)\np = get_priority('t2');\n"
                        "priorset('t2', p + 1);\n")
    assert "_read" not in print_model(unread.model)
    result = model_with(tmp_path / "b", t1_post="function [] = t1_post(transition)\np = get_priority('t2');\n"
                        "priorset('t2', p + 1);\nif ntokens('pOut') > 1\n    priorset('t1', p);\nend\n")
    assert not left_out(result)
    text = print_model(result.model)
    assert "priority_t2_read = priority_t2;\n        priority_t2 = (priority_t2 + 1);" in text
    assert "priority_t1 = priority_t2_read;" in text


def test_a_global_info_array_processors_shorten_is_two_cursors(tmp_path):
    """`X(1)`, `X(end)`, `X = X(2:end)`, `X(end) = []`, `X = []`, isempty and length on an array of
    numbers the main file gives (EvgeneDudkin's sprint_firing_times): pnc keeps the positions of its
    first and last elements left (tests/data/gpensim/array_schedule runs it against GPenSIM 10)."""
    (tmp_path / "main.m").write_text(MAIN.replace("global_info.count = 0;", "global_info.times = [1 4 6.5];"))
    (tmp_path / "line_pdf.m").write_text(DEF)
    (tmp_path / "t1_pre.m").write_text(
        "function [fire, transition] = t1_pre(transition)\nglobal global_info\n"
        "if isempty(global_info.times) || current_time() < global_info.times(1)\n    fire = 0;\n    return\nend\n"
        "if length(global_info.times) > 1\n    global_info.times = global_info.times(2:end);\n"
        "else\n    global_info.times = [];\nend\nfire = 1;\n")
    (tmp_path / "t2_pre.m").write_text(
        "function [fire, transition] = t2_pre(transition)\nglobal global_info\n"
        "if numel(global_info.times) >= 2 && current_time() >= global_info.times(end) - 3\n"
        "    global_info.times(end) = [];\n    fire = 1;\nelse\n    fire = 0;\nend\n")
    result = load(tmp_path)
    assert not left_out(result) and result.migration.fully == ["t1", "t2"]
    text = print_model(result.model)
    assert "var times_first: int = 1;" in text and "var times_last: int = 3;" in text
    assert "times_first = (times_first + 1);" in text and "times_first = (times_last + 1);" in text
    assert "times_last = (times_last - 1);" in text
    assert "(if (times_first == 1) then 1.000 else (if (times_first == 2) then 4.000 else 6.500))" in text


def test_an_array_given_another_value_is_named(tmp_path):
    (tmp_path / "main.m").write_text(MAIN.replace("global_info.count = 0;", "global_info.times = [1 4];"))
    (tmp_path / "line_pdf.m").write_text(DEF)
    (tmp_path / "t1_post.m").write_text("function [] = t1_post(transition)\nglobal global_info\n"
                                        "global_info.times = [global_info.times 9];\n")
    messages = {w.span.line: w.message for w in left_out(load(tmp_path))}
    assert "global_info.times" in messages[3] and "keeps its value here" in messages[3]


def test_an_assignment_under_if_fire_runs_only_when_it_fires(tmp_path):
    """`fire = ...; if fire && n > 1, global_info.x = ...; end`: the branch decides fire, so the
    assignment runs only on attempts that fire: exact, not named as an approximation."""
    result = model_with(tmp_path, t1_pre="function [fire, transition] = t1_pre(transition)\nglobal global_info\n"
                        "fire = ntokens('pIn') >= 2;\nif fire && global_info.count < 3\n"
                        "    global_info.count = global_info.count + 1;\nelseif ~fire\n    return\nend\n")
    assert not left_out(result) and result.migration.fully == ["t1"]
    assert "count = (count + 1);" in print_model(result.model)
