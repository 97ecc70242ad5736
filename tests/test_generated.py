"""generated/ is pnc's own committed output: it must be exactly what
`pnc compile models/humanoid -o generated` writes today."""

from __future__ import annotations

from pathlib import Path

from pnc.cli import main

REPO = Path(__file__).resolve().parents[1]


def test_generated_is_a_fresh_compile_of_the_humanoid(tmp_path, capsys):
    assert main(["compile", str(REPO / "models/humanoid"), "-o", str(tmp_path)]) == 0
    capsys.readouterr()
    fresh = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    committed = {p.name: p.read_bytes() for p in (REPO / "generated").iterdir() if p.is_file()}
    assert sorted(fresh) == sorted(committed)
    stale = [name for name in sorted(fresh) if fresh[name] != committed[name]]
    assert not stale, f"generated/ is stale ({', '.join(stale)}): run `pnc compile models/humanoid -o generated`"
