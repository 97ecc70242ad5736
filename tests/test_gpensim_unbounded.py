"""`pnc simulate` never stops on a capacity the user did not choose (GPenSIM's places are
unbounded); the controllers keep their declared or proven capacities, and `pnc compile` names
the queues whose capacity is a guess."""

from __future__ import annotations

from pathlib import Path

from pnc.cli import main


def coloured_source(tmp_path: Path) -> Path:
    (tmp_path / "net_pdf.m").write_text(
        "function [png] = net_pdf()\npng.PN_name = 'net';\npng.set_of_Ps = {'pQ'};\npng.set_of_Ts = {'tGen'};\n"
        "png.set_of_As = {'tGen', 'pQ', 1};\n")
    (tmp_path / "main.m").write_text("global global_info\nglobal_info.STOP_AT = 30;\npns = pnstruct('net_pdf');\n"
                                     "dyn.ft = {'tGen', 1};\npni = initialdynamics(pns, dyn);\nsim = gpensim(pni);\n")
    (tmp_path / "tGen_pre.m").write_text("function [fire, transition] = tGen_pre(transition)\n"
                                         "transition.new_color = 'job';\nfire = 1;\n")
    return tmp_path


def test_a_coloured_place_grows_past_the_default_capacity_in_simulation(tmp_path, capsys):
    path = coloured_source(tmp_path)
    assert main(["simulate", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-2] == "30.000 end stop" and "pQ=29" in lines[-1]   # beyond the controllers' 16


def test_a_dsl_queue_without_a_capacity_grows_and_a_declared_one_is_kept(tmp_path, capsys):
    text = ("token Tok {{ done: bool; }}\nmodule m {{ places pQ: Tok{cap}; transitions t; arcs {{ t -> pQ; }} }}\n"
            "logic t {{ output o; }}\ndynamics {{ ft = {{ t: 1 }}; stop_at = 20; }}\n")
    (tmp_path / "free.pn").write_text(text.format(cap=""))
    (tmp_path / "capped.pn").write_text(text.format(cap="[5]"))
    assert main(["simulate", str(tmp_path / "free.pn")]) == 0
    assert capsys.readouterr().out.splitlines()[-2] == "20.000 end stop"
    assert main(["simulate", str(tmp_path / "capped.pn")]) == 1
    assert "end error: queue overflow in pQ" in capsys.readouterr().out


def test_compile_names_the_capacities_that_are_a_guess(tmp_path, capsys):
    (tmp_path / "model").mkdir()
    path = coloured_source(tmp_path / "model")
    assert main(["compile", str(path), "-o", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    assert "the queue capacity of 'pQ' is a guess (16 tokens: no declared [N] and no proven bound)" in err
