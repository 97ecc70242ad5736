"""GPenSIM import: the seed paper's HNa_pdf unchanged, a model folder, warnings."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.model.arcs import ArcKind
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
    assert all(a.weight == 1 and a.kind is ArcKind.NORMAL for a in model.arcs)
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
    assert [(a.source, a.target, a.weight, a.kind is ArcKind.INHIBITOR) for a in model.arcs][-2:] == [
        ("pDone", "tShip", 2, False), ("pDone", "tConsume", 4, True)]
    dyn = model.dynamics
    assert dyn.m0 == (("pIdle", 1), ("pFree", 3))
    assert dyn.firing_times == (("tProduce", 1500), ("tConsume", 2000))
    assert dyn.default_firing_time == 500 and dyn.priorities == (("tConsume", 1),) and dyn.stop_at == 20000
    assert dyn.semantics == "gpensim"


def test_transition_ports_become_the_shared_places(tmp_path):
    """GPenSIM's ports are transitions; pnc's modules get the places they share as ports."""
    producer, consumer = load(FACTORY).model.modules
    assert [(p.place, p.direction) for p in producer.ports] == [("pBuffer", "out"), ("pFree", "in")]
    assert [(p.place, p.direction) for p in consumer.ports] == [("pBuffer", "in"), ("pFree", "out")]
    (tmp_path / "one_pdf.m").write_text("function [png] = one_pdf()\npng.set_of_Ps = {'p1', 'p2'};\n"
                                        "png.set_of_Ts = {'t1'};\npng.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1};\n"
                                        "png.set_of_Ports = {'t1'};\n")
    assert load(tmp_path / "one_pdf.m").model.transitions[0].name == "t1"


def test_a_place_in_set_of_ports_is_gpensims_error(tmp_path):
    (tmp_path / "one_pdf.m").write_text("function [png] = one_pdf()\npng.set_of_Ps = {'p1'};\n"
                                        "png.set_of_Ts = {'t1'};\npng.set_of_As = {'p1', 't1', 1};\n"
                                        "png.set_of_Ports = {'p1'};\n")
    with pytest.raises(PncError) as problem:
        load(tmp_path / "one_pdf.m")
    diagnostic = problem.value.diagnostics[0]
    assert "GPenSIM's ports are transitions" in diagnostic.message and "Wrong transition name" in diagnostic.message
    assert (diagnostic.span.line, diagnostic.span.column) == (5, 21)


def test_the_folders_processor_files_are_translated():
    result = load(FACTORY)
    model = result.model
    assert [v.name for v in model.variables] == ["made"]
    produce = model.logic_of("tProduce")
    assert produce.guard is not None and produce.on_complete
    (printing,) = [w for w in result.warnings if "tShip_post.m" in w.span.file]
    assert printing.message.startswith("a printing statement is not translated (line 2)")


def test_a_misspelt_allothers_is_read_with_a_warning_any_case_is_silent(tmp_path):
    shutil.copy(FACTORY / "producer_pdf.m", tmp_path)
    shutil.copy(FACTORY / "consumer_pdf.m", tmp_path)
    main_file = tmp_path / "main.m"
    main_file.write_text("pns = pnstruct({'producer_pdf', 'consumer_pdf'});\n"
                         "dyn.ft = {'tProduce', 1.5, 'aliothers', 0.5};\npni = initialdynamics(pns, dyn);\n")
    result = load(tmp_path)
    assert result.model.dynamics.default_firing_time == 500
    alio = next(w for w in result.warnings if "aliothers" in w.message)
    assert "read as 'allothers'" in alio.message and "GPenSIM would not recognise 'aliothers'" in alio.hint
    main_file.write_text(main_file.read_text().replace("aliothers", "AllOthers"))
    result = load(tmp_path)
    assert result.model.dynamics.default_firing_time == 500
    assert not any("llothers" in w.message.lower() for w in result.warnings)


def test_main_file_alone_reads_its_defs():
    model = load(FACTORY / "msf_factory.m").model
    assert model.name == "msf_factory" and len(model.transitions) == 3


def test_missing_def_file_is_a_located_error(tmp_path):
    shutil.copy(FACTORY / "msf_factory.m", tmp_path)
    shutil.copy(FACTORY / "producer_pdf.m", tmp_path)
    with pytest.raises(PncError) as problem:
        load(tmp_path)
    diagnostic = problem.value.diagnostics[0]
    assert "the DEF file named in pnstruct, 'consumer_pdf.m' is not on GPenSIM's path" in diagnostic.message
    assert (diagnostic.span.line, diagnostic.span.column) == (7, 33)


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
    (tmp_path / "main.m").write_text("n = randi(4);\npng = pnstruct({'producer_pdf', 'consumer_pdf'});\n"
                                     "dyn.m0 = {'pIdle', n, 'pFree', 2};\npni = initialdynamics(png, dyn);\n")
    result = load(tmp_path)
    assert result.model.dynamics.m0 == (("pFree", 2),)
    warning = next(w for w in result.warnings if "initial marking of 'pIdle'" in w.message)
    assert "not a constant ('randi' draws a random number" in warning.message
    assert (warning.span.line, warning.span.column) == (3, 11) and warning.hint.startswith(f"the value comes from "
                                                                                         f"{tmp_path}/main.m:1:5")


def test_convert_folder_through_the_cli(tmp_path):
    out = tmp_path / "factory.pn"
    run = subprocess.run([sys.executable, "-m", "pnc.cli", "convert", str(FACTORY), "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    assert "# " in text and "a printing statement is not translated" in text
    assert "var made: int = 0;" in text and "guard (made < 10);" in text and "made = (made + 1);" in text
    assert "pDone -o tConsume * 4;" in text and "allothers: 0.500" in text and "semantics = gpensim;" in text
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
    assert dyn.stop_at == 440_000 and dyn.default_firing_time == 100 and dyn.m0 == ()
    assert dict(dyn.priorities) == {"tGlobalDispatcher": 3, "tHNDispatcher": 2, "tHNaDispatcher": 1}
    messages = [w.message for w in result.warnings]
    assert any("'globalStaticConstants' is neither a MATLAB function pnc knows nor a file" in m for m in messages)
    assert any("the initial marking of 'pStart' is not a constant ('global_info.CENTRAL_COMMAND_Q' is not set)"
               in m for m in messages)
    assert any("'aliothers' in ft is not a transition; read as 'allothers'" in m for m in messages)
    assert any("missing '...' continuation" in m for m in messages)


def test_stray_symbols_inside_a_cell_are_errors_not_hangs(tmp_path):
    bad = tmp_path / "x_pdf.m"
    bad.write_text("function [png] = x_pdf()\npng.set_of_Ps = {'a', ) = -};\n")
    with pytest.raises(PncError, match="expected a value, found '\\)'"):
        load(bad)


def test_double_quoted_strings_and_space_separated_cells(tmp_path):
    file = tmp_path / "dq_pdf.m"
    file.write_text('function [png] = dq_pdf()\npng.PN_name = "say ""hi""";\npng.set_of_Ps = {"p1" \'p2\'};\n'
                    'png.set_of_Ts = {"t1"};\npng.set_of_As = {"p1", "t1", 1, "t1", "p2", 1};\n')
    model = load(file).model
    assert model.modules[0].title == 'say "hi"'
    assert [p.name for p in model.places] == ["p1", "p2"]
    assert [(a.source, a.target) for a in model.arcs] == [("p1", "t1"), ("t1", "p2")]
