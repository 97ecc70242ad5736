"""Which file is the main simulation file, and no silent loss in reading it.

A main file written as a function, a main file that does not parse, an
unrelated broken file, `addpath` to GPenSIM itself, and the MATLAB built-ins
real main files use to compute the initial dynamics.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load

DEF = ("function [png] = net_pdf()\n"
       "png.PN_name = 'net';\n"
       "png.set_of_Ps = {'pIn', 'pOut'};\npng.set_of_Ts = {'t1'};\n"
       "png.set_of_As = {'pIn', 't1', 1, 't1', 'pOut', 1};\n")

BODY = ("global global_info\nglobal_info.STOP_AT = 20;\n"
        "pns = pnstruct('net_pdf');\n"
        "dyn.m0 = {'pIn', 3};\ndyn.ft = {'t1', 2};\n"
        "pni = initialdynamics(pns, dyn);\nsim = gpensim(pni);\n")


def folder(tmp_path: Path, **files: str) -> Path:
    (tmp_path / "net_pdf.m").write_text(DEF)
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def read_dynamics(path: Path):
    result = load(path)
    dyn = result.model.dynamics
    return result, dyn


def test_a_main_file_written_as_a_function_is_run_as_gpensim_runs_it(tmp_path):
    path = folder(tmp_path, **{"main.m": "function main()\n" + BODY + "end\n"})
    result, dyn = read_dynamics(path)
    assert dyn.m0 == (("pIn", 3),) and dict(dyn.firing_times) == {"t1": 2000} and dyn.stop_at == 20_000
    assert [w.message for w in result.warnings] == []


def test_a_function_main_file_without_end_and_with_a_local_function(tmp_path):
    text = ("function run_model\nglobal global_info\nglobal_info.STOP_AT = 20;\n"
            "pns = pnstruct('net_pdf');\ndyn.m0 = {'pIn', tokens_at_start()};\ndyn.ft = {'t1', 2};\n"
            "pni = initialdynamics(pns, dyn);\ngpensim(pni);\n"
            "function n = tokens_at_start\nn = 4;\n")
    _, dyn = read_dynamics(folder(tmp_path, **{"run_model.m": text}))
    assert dyn.m0 == (("pIn", 4),)


def test_the_file_given_by_name_may_be_a_function_main_file(tmp_path):
    path = folder(tmp_path, **{"main.m": "function main()\n" + BODY + "end\n"})
    _, dyn = read_dynamics(path / "main.m")
    assert dyn.m0 == (("pIn", 3),)


def test_a_helper_function_that_calls_pnstruct_is_not_a_second_main_file(tmp_path):
    helper = "function pns = build_net()\npns = pnstruct('net_pdf');\n"
    script = BODY.replace("pns = pnstruct('net_pdf');", "pns = build_net();")
    _, dyn = read_dynamics(folder(tmp_path, **{"main.m": script, "build_net.m": helper}))
    assert dyn.m0 == (("pIn", 3),) and dyn.stop_at == 20_000


def test_a_main_file_that_does_not_parse_is_a_located_error(tmp_path, capsys):
    broken = BODY.replace("dyn.m0 = {'pIn', 3};", "dyn.m0 = {'pIn', 3)};")
    path = folder(tmp_path, **{"main.m": broken})
    with pytest.raises(PncError) as caught:
        load(path)
    first = caught.value.diagnostics[0]
    assert first.span.file.endswith("main.m") and first.span.line == 4
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "main.m:4:" in err and "error" in err and "Traceback" not in err


def test_a_function_main_file_that_does_not_parse_is_a_located_error(tmp_path):
    broken = "function main()\n" + BODY.replace("dyn.ft = {'t1', 2};", "dyn.ft = {'t1', 2));") + "end\n"
    with pytest.raises(PncError) as caught:
        load(folder(tmp_path, **{"main.m": broken}))
    assert caught.value.diagnostics[0].span.line == 6


def test_an_unrelated_broken_file_is_a_warning(tmp_path):
    path = folder(tmp_path, **{"main.m": BODY, "scratch.m": "x = [1 2;\n"})
    result, dyn = read_dynamics(path)
    assert dyn.m0 == (("pIn", 3),)
    warned = [w for w in result.warnings if "scratch.m" in w.message]
    assert len(warned) == 1 and "does not parse" in warned[0].message
    assert warned[0].span.file.endswith("scratch.m")


def test_addpath_to_gpensim_itself_is_ignored_and_inside_the_folder_it_works(tmp_path):
    (tmp_path / "nets").mkdir()
    (tmp_path / "nets" / "net_pdf.m").write_text(DEF)
    toolbox = tmp_path / "GPenSIM_v10"
    toolbox.mkdir()
    (toolbox / "pnstruct.m").write_text("function pns = pnstruct(x)\nerror('GPenSIM itself must not run');\n")
    (toolbox / "tokenAny.m").write_text("function t = tokenAny(p, n)\nt = 1;\n")
    script = ("addpath('C:\\Users\\me\\Documents\\MATLAB\\GPenSIM_v10');\naddpath(genpath('GPenSIM_v10'));\n"
              "addpath('nets');\n" + BODY)
    (tmp_path / "main.m").write_text(script)
    result, dyn = read_dynamics(tmp_path)
    assert dyn.m0 == (("pIn", 3),)
    assert not [w for w in result.warnings if "addpath" in w.message], result.warnings
    assert not any("GPenSIM_v10" in s.path for s in result.model.sources)


@pytest.mark.parametrize(("expression", "tokens"), [
    ("length(sort([3 1 2]))", 3),
    ("numel(repmat([1 2], 1, 3))", 6),
    ("numel(linspace(0, 1, 5))", 5),
    ("sum(cumsum([1 2 3]))", 10),
    ("floor(7 / 2)", 3),
    ("max(sort([4 9 1], 'descend'))", 9),
    ("numel(unique([3 1 3 2]))", 3),
    ("numel(find([0 1 0 1 1]))", 3),
    ("sum(fliplr([1 2 3]) .* [1 0 0])", 3),
    ("mean([2 4 6])", 4),
    ("length(repmat('ab', 1, 2))", 4),
    ("numel(repmat({'x'}, 1, 3))", 3),
    ("strncmp('pInput', 'pIn', 3) + strncmpi('ABC', 'abd', 2) + strncmp('ab', 'abc', 3)", 2),
])
def test_matlab_array_builtins_in_the_main_file(tmp_path, expression, tokens):
    _, dyn = read_dynamics(folder(tmp_path, **{"main.m": BODY.replace("{'pIn', 3}", f"{{'pIn', {expression}}}")}))
    assert dyn.m0 == (("pIn", tokens),)


def test_sort_with_two_outputs_and_cells_of_strings(tmp_path):
    text = ("[s, order] = sort([30 10 20]);\nnames = sort({'pOut', 'pIn'});\n"
            + BODY.replace("{'pIn', 3}", "{names{1}, order(1) + s(1)}"))
    _, dyn = read_dynamics(folder(tmp_path, **{"main.m": text}))
    assert dyn.m0 == (("pIn", 12),)


def test_a_main_file_named_like_a_processor_is_still_the_main_file(tmp_path):
    result, dyn = read_dynamics(folder(tmp_path, **{"msf_line_pre.m": BODY}))
    assert dyn.m0 == (("pIn", 3),) and not result.warnings
