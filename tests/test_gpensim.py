"""GPenSIM import: the seed paper's HNa_pdf unchanged, a model folder, warnings."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load

FIXTURES = Path(__file__).parent / "fixtures" / "gpensim"
HNA = FIXTURES / "hn_seed" / "HNa_pdf.m"
FACTORY = FIXTURES / "factory"

HNA_ARCS = [
    ("pHNa+", "tHNa+"), ("tHNa+", "pHNa+"), ("tHNa+", "pHNa+Counter"),
    ("pHNa+", "tHNa+ON"), ("tHNa+ON", "pHNa+"), ("pHNa+", "tHNa+Off"), ("tHNa+Off", "pHNa+Off"),
    ("pHNa-", "tHNa-"), ("tHNa-", "pHNa-"), ("tHNa-", "pHNa-Counter"),
    ("pHNa", "tHNa-ON"), ("tHNa-ON", "pHNa-"), ("pHNa-", "tHNa-Off"), ("tHNa-Off", "pHNa-Off"),
    ("pHNa", "tHNa0"), ("tHNa0", "pHNa0"), ("tHNaDispatcher", "pHNa"),
]


#: sha256 of the HNa_pdf listing as printed in section VII of the seed paper
HNA_SHA256 = "5808fb1f2cbb2107466cbd24d7a7a077aef8c76035af18796c6ef305ad0f62e2"


def test_hna_fixture_is_the_seed_text_verbatim():
    import hashlib

    assert hashlib.sha256(HNA.read_bytes()).hexdigest() == HNA_SHA256
    repo = Path(__file__).resolve().parents[1]
    seed = repo.parent / "shared" / "seeds" / "000_861a7571b0def900.txt"  # beside the clone, where there is one
    if seed.exists():
        assert HNA.read_text() in seed.read_text()


def test_hna_imports_with_its_places_transitions_and_arcs():
    result = load(HNA)
    model = result.model
    assert model.name == "HNa" and model.modules[0].title == "Head & Neck, Alpha angle on the X-axis"
    assert [p.name for p in model.places] == ["pHNa+", "pHNa+Off", "pHNa+Counter", "pHNa-", "pHNa-Off",
                                              "pHNa-Counter", "pHNa", "pHNa0"]
    assert [t.name for t in model.transitions] == ["tHNa+", "tHNa+ON", "tHNa+Off", "tHNa-", "tHNa-ON",
                                                   "tHNa-Off", "tHNa0", "tHNaDispatcher", "tHNaPause"]
    assert [(a.source, a.target) for a in model.arcs] == HNA_ARCS
    assert all(a.weight == 1 and not a.inhibitor for a in model.arcs)
    assert model.ports == ()


def test_hna_warns_about_the_missing_continuation(capsys):
    assert main(["check", str(HNA)]) == 0
    err = capsys.readouterr().err
    assert f"{HNA}:17:47: warning: not valid MATLAB: missing '...' continuation" in err
    assert "    hint: end the line with '...'" in err
    assert "transition 'tHNaPause' is not connected to any place" in err


def test_folder_with_main_file_is_one_model():
    result = load(FACTORY)
    model = result.model
    assert model.name == "factory"
    assert [m.name for m in model.modules] == ["producer", "consumer"]
    assert [p.name for p in model.places] == ["pIdle", "pBuffer", "pFree", "pDone"]
    assert [(a.source, a.target, a.weight, a.inhibitor) for a in model.arcs][-2:] == [
        ("pDone", "tShip", 2, False), ("pDone", "tConsume", 4, True)]
    dyn = model.dynamics
    assert dyn.m0 == (("pIdle", 1), ("pFree", 3))
    assert dyn.firing_times == (("tProduce", 1500), ("tConsume", 2000))
    assert dyn.default_firing_time == 500 and dyn.priorities == (("tConsume", 1),) and dyn.stop_at == 20000


def test_folder_warnings_name_processor_files_and_aliothers():
    messages = [(w.span.file, w.message, w.hint) for w in load(FACTORY).warnings]
    pre = next(m for m in messages if "COMMON_PRE.m" in m[1])
    assert "cannot run" in pre[1] and "guard" in pre[2]
    post = next(m for m in messages if "tShip_post.m" in m[1])
    assert "logic tShip { on complete" in post[2]
    alio = next(m for m in messages if "aliothers" in m[1])
    assert "read as 'allothers'" in alio[1] and "did you mean 'allothers'?" in alio[2]


def test_main_file_alone_reads_its_defs():
    model = load(FACTORY / "msf_factory.m").model
    assert model.name == "msf_factory" and len(model.transitions) == 3


def test_missing_def_file_is_a_located_error(tmp_path):
    shutil.copy(FACTORY / "msf_factory.m", tmp_path)
    shutil.copy(FACTORY / "producer_pdf.m", tmp_path)
    with pytest.raises(PncError) as problem:
        load(tmp_path)
    diagnostic = problem.value.diagnostics[0]
    assert "'consumer_pdf.m' named in pnstruct" in diagnostic.message and diagnostic.span.line == 6


def test_bad_def_gives_located_errors(tmp_path):
    bad = tmp_path / "bad_pdf.m"
    bad.write_text("function [png] = bad_pdf()\npng.set_of_Ps = {'p1'};\npng.set_of_Ts = {'t1'};\n"
                   "png.set_of_As = {'p1', 't1', 1, 't1', 'p11', 1};\n")
    with pytest.raises(PncError) as problem:
        load(bad)
    diagnostic = problem.value.diagnostics[0]
    assert (diagnostic.span.line, diagnostic.span.column) == (4, 39)
    assert diagnostic.hint == "did you mean 'p1'?"
    bad.write_text("function [png] = bad_pdf()\npng.set_of_Ps = {'p1'};\npng.set_of_As = {'p1', 't1'};\n")
    with pytest.raises(PncError, match="not a multiple of 3"):
        load(bad)


def test_msf_value_computed_by_matlab_is_a_warning(tmp_path):
    shutil.copy(FACTORY / "producer_pdf.m", tmp_path)
    shutil.copy(FACTORY / "consumer_pdf.m", tmp_path)
    (tmp_path / "main.m").write_text("n = length(x);\npng = pnstruct({'producer_pdf', 'consumer_pdf'});\n"
                                     "dyn.m0 = {'pIdle', n};\n")
    result = load(tmp_path)
    assert result.model.dynamics.m0 == (("pIdle", 0),)
    assert any("computed by MATLAB code" in w.message for w in result.warnings)


def test_convert_folder_through_the_cli(tmp_path):
    out = tmp_path / "factory.pn"
    run = subprocess.run([sys.executable, "-m", "pnc.cli", "convert", str(FACTORY), "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    assert "# " in text and "processor file 'COMMON_PRE.m'" in text
    assert "pDone -o tConsume * 4;" in text and "allothers: 0.500" in text
    check = subprocess.run([sys.executable, "-m", "pnc.cli", "check", str(out)], capture_output=True, text=True)
    assert check.returncode == 0 and "factory: 2 modules, 4 places, 3 transitions, 8 arcs, 1 inhibitor" in check.stdout


SEED_MSF = FIXTURES / "hn_seed" / "msf_hn.m"


def test_seed_msf_verbatim_has_a_case_typo_pnc_reports(capsys):
    """The paper's MSF writes 'tHNdispatcher' in dyn.ft but 'tHNDispatcher' in
    dyn.ip; MATLAB's names are case-sensitive, so one of them is wrong."""
    assert main(["check", str(FIXTURES / "hn_seed")]) == 2
    err = capsys.readouterr().err
    assert f"{SEED_MSF}:20:34: error: unknown transition 'tHNdispatcher' in ft" in err
    assert "hint: did you mean 'tHNDispatcher'?" in err and "Traceback" not in err


def test_seed_msf_with_the_typo_fixed_runs_unchanged_otherwise(tmp_path):
    for file in (FIXTURES / "hn_seed").glob("*.m"):
        shutil.copy(file, tmp_path)
    msf = tmp_path / "msf_hn.m"
    msf.write_text(msf.read_text().replace("'tHNdispatcher'", "'tHNDispatcher'"))
    result = load(tmp_path)
    model = result.model
    assert [m.name for m in model.modules] == ["HNa", "HNb", "test_HN"]
    assert len(model.places) == 8 + 4 + 4 and len(model.transitions) == 9 + 6 + 2
    dyn = model.dynamics
    assert dyn.stop_at == 440_000 and dyn.default_firing_time == 100 and dyn.m0 == (("pStart", 0),)
    assert dict(dyn.priorities) == {"tGlobalDispatcher": 3, "tHNDispatcher": 2, "tHNaDispatcher": 1}
    messages = [w.message for w in result.warnings]
    assert any("'startTokens', computed by MATLAB code" in m for m in messages)
    assert any("'aliothers' in dyn.ft is not a transition; read as 'allothers'" in m for m in messages)
    assert any("missing '...' continuation" in m for m in messages)


def test_stray_symbols_inside_a_cell_are_errors_not_hangs(tmp_path):
    bad = tmp_path / "x_pdf.m"
    bad.write_text("function [png] = x_pdf()\npng.set_of_Ps = {'a', ) = -};\n")
    with pytest.raises(PncError, match="expected a quoted name in png.set_of_Ps, found '\\)'"):
        load(bad)


def test_double_quoted_strings_and_space_separated_cells(tmp_path):
    file = tmp_path / "dq_pdf.m"
    file.write_text('function [png] = dq_pdf()\npng.PN_name = "say ""hi""";\npng.set_of_Ps = {"p1" \'p2\'};\n'
                    'png.set_of_Ts = {"t1"};\npng.set_of_As = {"p1", "t1", 1, "t1", "p2", 1};\n')
    model = load(file).model
    assert model.modules[0].title == 'say "hi"'
    assert [p.name for p in model.places] == ["p1", "p2"]
    assert [(a.source, a.target) for a in model.arcs] == [("p1", "t1"), ("t1", "p2")]
