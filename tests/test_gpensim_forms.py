"""The DEF and main-file forms GPenSIM accepts, each from a minimal input.

The oracle models (tests/data/gpensim, test_gpensim_oracle.py) show GPenSIM's
own counts and times for the same forms; these tests pin pnc's reading of each
form, and the warnings for what pnc cannot use.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pnc.errors import PncError
from pnc.frontend.load import load

DEF = ("function [png] = net_pdf()\n"
       "png.set_of_Ps = {'p1', 'p2'};\npng.set_of_Ts = {'t1', 't2'};\n"
       "png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1, 'p2', 't2', 1, 't2', 'p1', 1};\n")


def model_of(tmp_path: Path, main: str, def_text: str = DEF, **files: str):
    (tmp_path / "net_pdf.m").write_text(def_text)
    (tmp_path / "main.m").write_text(main)
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return load(tmp_path)


def messages(result) -> list[str]:
    return [w.message for w in result.warnings]


def test_any_struct_name_in_the_def_and_the_main_file(tmp_path):
    def_text = DEF.replace("[png]", "[pns]").replace("png.", "pns.")
    result = model_of(tmp_path, "pns = pnstruct('net_pdf');\nd.m0 = {'p1', 2};\nd.ft = {'t1', 1, 't2', 2};\n"
                                "d.ip = {'t2', 1};\npni = initialdynamics(pns, d);\n", def_text)
    dyn = result.model.dynamics
    assert len(result.model.arcs) == 4
    assert dyn.m0 == (("p1", 2),) and dict(dyn.firing_times) == {"t1": 1000, "t2": 2000}
    assert dyn.priorities == (("t2", 1),)


def test_matlab_values_are_evaluated(tmp_path):
    main = ("global global_info\nglobal_info.W = 3;\nglobal_info.T = 30 * 2^3;\nglobal_info.STOP_AT = [0 2 0];\n"
            "N = 3;\npns = pnstruct('net_pdf');\n"
            "dyn.m0 = {'p1', N * 2, 'p2', 1.};\n"
            "dyn.ft = {'t1', 1/2, 't2', global_info.T, 'allothers', 2.0};\n"
            "pni = initialdynamics(pns, dyn);\n")
    result = model_of(tmp_path, main, DEF.replace("'t1', 'p2', 1", "'t1', 'p2', global_info.W")
                      .replace("function [png] = net_pdf()\n", "function [png] = net_pdf()\nglobal global_info\n"))
    model = result.model
    assert [a.weight for a in model.arcs] == [1, 3, 1, 1]
    assert model.dynamics.m0 == (("p1", 6), ("p2", 1))
    assert dict(model.dynamics.firing_times) == {"t1": 500, "t2": 240_000}
    assert model.dynamics.stop_at == 120_000 and model.precision == 3


def test_hours_minutes_seconds_and_fine_decimals_choose_the_precision(tmp_path):
    main = ("global global_info\nglobal_info.STOP_AT = [1 0 30];\npns = pnstruct('net_pdf');\n"
            "dyn.ft = {'t1', [0 1 0.5], 't2', 0.0004};\npni = initialdynamics(pns, dyn);\n")
    model = model_of(tmp_path, main).model
    assert model.precision == 4  # 0.0004, and GPenSIM's clock step 0.0001
    assert dict(model.dynamics.firing_times) == {"t1": 605_000, "t2": 4}
    assert model.dynamics.stop_at == 3630 * 10_000


def test_what_is_not_a_constant_is_reported_where_it_is_used(tmp_path):
    main = ("pns = pnstruct('net_pdf');\nk = unifrnd(1, 3);\ndyn.m0 = {'p1', 1};\n"
            "dyn.ft = {'t1', k, 't2', 'unifrnd(2, 4)', 'allothers', '1.5 + 0.5*randn(1)'};\n"
            "pni = initialdynamics(pns, dyn);\n")
    result = model_of(tmp_path, main)
    found = messages(result)
    assert any(m.startswith("the firing time of 't1' is not a constant ('unifrnd' draws a random number") for m in found)
    drawn = next(w for w in result.warnings if "'unifrnd(2, 4)'" in w.message)
    assert "pnc draws it at every firing too" in drawn.message and "in distribution" in drawn.message
    assert (drawn.span.line, drawn.span.column) == (4, 26)
    assert sum("Mersenne" in m for m in found) == 1  # said once
    # the clock step takes the means (GPenSIM's one sample of them cannot be matched); each firing draws
    assert dict(result.model.dynamics.firing_times) == {"t2": 3000}
    assert result.model.dynamics.default_firing_time == 1500  # randn's mean is 0
    assert str(result.model.logic_of("t2").firing_time.func) == "unifrnd"
    assert result.model.logic_of("t1").firing_time.type.kind == "fixed"  # allothers: 1.5 + 0.5 * randn()


def test_a_weight_that_is_not_a_constant_is_an_error(tmp_path):
    with pytest.raises(PncError) as problem:
        model_of(tmp_path, "pns = pnstruct('net_pdf');\n", DEF.replace("'t1', 'p2', 1", "'t1', 'p2', rand()"))
    diagnostic = problem.value.diagnostics[0]
    assert "pnc cannot compute this weight in set_of_As: 'rand' draws a random number" in diagnostic.message
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 45)


def test_control_flow_in_a_def_takes_gpensims_branch(tmp_path):
    def_text = ("function [png] = net_pdf()\nglobal global_info\npng.set_of_Ps = {'p1', 'p2'};\n"
                "if global_info.BIG\n    png.set_of_Ts = {'t1', 't2'};\nelse\n    png.set_of_Ts = {'t1'};\nend\n"
                "png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1};\n"
                "switch global_info.KIND\n  case 'loop'\n    png.set_of_As = [png.set_of_As, {'p2', 't2', 1}];\n"
                "  otherwise\nend\n")
    main = "global global_info\nglobal_info.BIG = {big};\nglobal_info.KIND = '{kind}';\npns = pnstruct('net_pdf');\n"
    big = model_of(tmp_path, main.format(big="true", kind="loop"), def_text).model
    assert [t.name for t in big.transitions] == ["t1", "t2"] and len(big.arcs) == 3
    small = model_of(tmp_path, main.format(big="1 > 2", kind="line"), def_text).model
    assert [t.name for t in small.transitions] == ["t1"] and len(small.arcs) == 2


def test_a_condition_pnc_cannot_decide_is_an_error(tmp_path):
    def_text = DEF.replace("png.set_of_Ps", "if rand() > 0.5\n  x = 1;\nend\npng.set_of_Ps")
    with pytest.raises(PncError, match="pnc cannot decide this if: 'rand' draws a random number"):
        model_of(tmp_path, "pns = pnstruct('net_pdf');\n", def_text)


def test_defs_in_folders_added_with_addpath_and_genpath(tmp_path):
    main = "addpath('parts');\naddpath(genpath('lib'));\naddpath('nowhere');\npns = pnstruct({'a_pdf', 'b_pdf'});\n"
    a_def = "function [png] = a_pdf()\npng.set_of_Ps = {'p1', 'p2'};\npng.set_of_Ts = {'ta'};\n" \
            "png.set_of_As = {'p1', 'ta', 1, 'ta', 'p2', 1};\n"
    b_def = "function [png] = b_pdf()\npng.set_of_Ps = {'p2'};\npng.set_of_Ts = {'tb'};\n" \
            "png.set_of_As = {'p2', 'tb', 1};\n"
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "a_pdf.m").write_text(a_def)
    (tmp_path / "lib" / "deep").mkdir(parents=True)
    (tmp_path / "lib" / "deep" / "b_pdf.m").write_text(b_def)
    (tmp_path / "main.m").write_text(main)
    result = load(tmp_path)
    assert [m.name for m in result.model.modules] == ["a", "b"]
    assert any(m == "addpath: no folder nowhere" for m in messages(result))
    assert len(result.model.sources) == 3


def test_gpensims_options_are_read(tmp_path):
    main = ("global global_info\nglobal_info.DELTA_TIME = 0.5;\nglobal_info.MAX_LOOP = 40;\n"
            "global_info.PRINT_LOOP_NUMBER = 1;\npns = pnstruct('net_pdf');\ndyn.m0 = {'p1', 1};\n"
            "dyn.ft = {'allOthers', 1};\npni = initialdynamics(pns, dyn);\n")
    result = model_of(tmp_path, main)
    dyn = result.model.dynamics
    assert (dyn.delta_time, dyn.max_loop, dyn.semantics, dyn.default_firing_time) == (500, 40, "gpensim", 1000)
    assert result.warnings == []


def test_every_field_pnc_cannot_use_is_named(tmp_path):
    main = ("global global_info\nglobal_info.REAL_TIME = 1;\npns = pnstruct('net_pdf');\ndyn.m0 = {'p1', 1};\n"
            "dyn.fc_fixed = {'t1', 5};\ndyn.mo = {'p2', 1};\npni = initialdynamics(pns, dyn);\n")
    result = model_of(tmp_path, main, DEF + "png.set_of_Place = {'p3'};\npng.set_of_IOPorts = {'t1'};\n")
    found = messages(result)
    assert "'set_of_Place' is not a field GPenSIM reads from a DEF; ignored" in found
    assert any(m.startswith("'set_of_IOPorts' is not a GPenSIM v10 field") for m in found)
    assert "'fc_fixed' gives firing costs; pnc does not compute costs, and ignores it" in found
    assert "'mo' is not a field GPenSIM's initialdynamics reads; ignored" in found
    assert any(m.startswith("global_info.REAL_TIME is GPenSIM's real-time mode") for m in found)
    mo = next(w for w in result.warnings if "'mo'" in w.message)
    assert mo.span.line == 6


def test_m0_as_a_vector_in_gpensims_place_order(tmp_path):
    result = model_of(tmp_path, "pns = pnstruct('net_pdf');\ndyn.m0 = [0 3];\npni = initialdynamics(pns, dyn);\n",
                      DEF.replace("{'p1', 'p2'}", "{'pB', 'pA'}").replace("'p1'", "'pB'").replace("'p2'", "'pA'"))
    assert result.model.dynamics.m0 == (("pB", 3),)  # sorted: pA then pB


def test_an_arc_given_twice_keeps_the_last_weight(tmp_path):
    result = model_of(tmp_path, "pns = pnstruct('net_pdf');\n",
                      DEF.replace("'t2', 'p1', 1}", "'t2', 'p1', 1, 't1', 'p2', 4}"))
    assert [(a.source, a.target, a.weight) for a in result.model.arcs if a.source == "t1"] == [("t1", "p2", 4)]
    assert any("is given twice in set_of_As; GPenSIM keeps the last weight" in m for m in messages(result))


def test_mixed_zero_firing_times_are_what_gpensim_refuses(tmp_path):
    result = model_of(tmp_path, "pns = pnstruct('net_pdf');\ndyn.ft = {'t1', 2};\npni = initialdynamics(pns, dyn);\n")
    assert any(m.startswith("GPenSIM v10 stops this model with 'Some firing times are zero'") and m.endswith("t2")
               for m in messages(result))


def test_allothers_overrides_an_explicit_zero(tmp_path):
    model = model_of(tmp_path, "pns = pnstruct('net_pdf');\ndyn.ft = {'t1', 0, 'allothers', 2};\n"
                               "pni = initialdynamics(pns, dyn);\n").model
    assert model.firing_time("t1") == model.firing_time("t2") == 2000


def test_several_main_files_are_an_error_naming_them(tmp_path):
    (tmp_path / "other.m").write_text("pns = pnstruct('net_pdf');\n")
    with pytest.raises(PncError, match="several main simulation files .*: main.m, other.m"):
        model_of(tmp_path, "pns = pnstruct('net_pdf');\n")


def test_a_processor_for_no_transition_is_named(tmp_path):
    result = model_of(tmp_path, "pns = pnstruct('net_pdf');\n", DEF, **{"tX_pre.m": "function [fire, t] = "
                                                                                       "tX_pre(t)\nfire = 1;\n"})
    assert any(m == "'tX_pre.m' names no transition of the model ('tX'); GPenSIM does not run it"
               for m in messages(result))


def test_a_loop_over_what_pnc_cannot_compute_is_a_located_error(tmp_path):
    main = "pns = pnstruct('net_pdf');\nfor i = 1:numel(webread('x'))\n  y = i;\nend\n"
    with pytest.raises(PncError) as problem:
        model_of(tmp_path, main)
    diagnostic = problem.value.diagnostics[0]
    assert diagnostic.message.startswith("pnc cannot compute the loop's range: 'webread' is neither")
    assert (diagnostic.span.line, diagnostic.span.column) == (2, 9)


def test_data_files_next_to_the_model_are_read(tmp_path):
    (tmp_path / "jobs.txt").write_text("3 1\n% a comment\n2 5\n")
    main = ("global global_info\njobs = dlmread('jobs.txt');\nn = 0;\nfor i = 1:size(jobs)\n  n = n + jobs(i, 1);\nend\n"
            "pns = pnstruct('net_pdf');\ndyn.m0 = {'p1', n};\npni = initialdynamics(pns, dyn);\n")
    assert model_of(tmp_path, main).model.dynamics.m0 == (("p1", 5),)


def test_tables_with_names_are_read_from_a_row_and_a_column_and_by_format(tmp_path):
    """dlmread(file, '\\t', R1, C1) skips a column of names; textread reads it by a format."""
    (tmp_path / "times.txt").write_text("Egersund\t0457\t-1\nHellvik\t0503\t12\n")
    (tmp_path / "stations.txt").write_text("Egersund 2 30\nHellvik 1 45\n")
    main = ("global global_info\ntimes = dlmread('times.txt', '\\t', 0, 1);\n"
            "[names, tracks, ft] = textread('stations.txt', '%s %d %d');\n"
            "pns = pnstruct('net_pdf');\n"
            "dyn.m0 = {'p1', times(2, 1) - 500 + tracks(1), strjoin([names(2), {'2'}], ''), times(2, 2) + ft(2) - 45};\n"
            "pni = initialdynamics(pns, dyn);\n")
    defs = DEF.replace("{'p1', 'p2'}", "{'p1', 'Hellvik2'}").replace("'t1', 'p2'", "'t1', 'Hellvik2'") \
        .replace("'p2', 't2'", "'Hellvik2', 't2'")
    assert dict(model_of(tmp_path, main, defs).model.dynamics.m0) == {"p1": 5, "Hellvik2": 12}
