"""One build id across the files of one `pnc compile` (issue 20): the C trace program does not
build against a header of another compile (#error), the Python module does not import beside
one (ImportError), and both say what to do.  The id comes from the content: the same model
gives the same bytes everywhere."""

from __future__ import annotations

import importlib.util
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.pipeline import load, render_files

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "models" / "examples"


def _files(example: str) -> dict[str, str]:
    return render_files(load(EXAMPLES / example).model, "m")


def _ids(files: dict[str, str]) -> set[str]:
    found = set()
    for text in files.values():
        found |= set(re.findall(r"BUILD_ID (?:= \"|0x)([0-9a-f]{14})", text))
        found |= set(re.findall(r"!= 0x([0-9a-f]{14})", text))
    return found


def test_the_files_of_one_compile_carry_one_id_derived_from_their_content():
    mutex, again, traffic = _files("mutex.pn"), _files("mutex.pn"), _files("traffic_light.pn")
    assert mutex == again  # no random part survives: byte-identical runs
    assert len(_ids(mutex)) == 1 and len(_ids(traffic)) == 1 and _ids(mutex) != _ids(traffic)
    assert all(next(iter(_ids(mutex))) in text for text in mutex.values())


def _write(folder: Path, files: dict[str, str], names) -> None:
    folder.mkdir(exist_ok=True)
    for name in names:
        (folder / name).write_text(files[name], encoding="utf-8")


def _import(path: Path):
    spec = importlib.util.spec_from_file_location(f"generated_{path.parent.name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_python_module_refuses_to_import_beside_a_header_of_another_compile(tmp_path):
    mutex, traffic = _files("mutex.pn"), _files("traffic_light.pn")
    _write(tmp_path / "alone", mutex, ["m.py"])
    assert _import(tmp_path / "alone" / "m.py").BUILD_ID == next(iter(_ids(mutex)))  # used alone: fine
    _write(tmp_path / "together", mutex, ["m.py", "m.h"])
    _import(tmp_path / "together" / "m.py")
    _write(tmp_path / "mixed", mutex, ["m.py"])
    _write(tmp_path / "mixed", traffic, ["m.h"])
    with pytest.raises(ImportError, match=r"come from different runs of pnc compile .*compile the model again"):
        _import(tmp_path / "mixed" / "m.py")
    run = subprocess.run([sys.executable, str(tmp_path / "mixed" / "m.py"), "--until", "1"], capture_output=True,
                         text=True, check=False)
    assert run.returncode != 0 and "pnc compile MODEL -o DIR" in run.stderr


def test_the_python_module_refuses_a_header_from_before_build_ids(tmp_path):
    mutex = _files("mutex.pn")
    _write(tmp_path, mutex, ["m.py"])
    (tmp_path / "m.h").write_text(re.sub(r"#define M_BUILD_ID 0x\w+\n", "", mutex["m.h"]))
    with pytest.raises(ImportError, match="build ids [0-9a-f]{14} and none"):
        _import(tmp_path / "m.py")


@pytest.mark.skipif(shutil.which("cc") is None, reason="needs a C compiler")
def test_the_c_trace_program_does_not_build_against_a_header_of_another_compile(tmp_path):
    mutex, traffic = _files("mutex.pn"), _files("traffic_light.pn")

    def builds(folder: Path):
        return subprocess.run(["cc", "-std=c99", "-fsyntax-only", "m_trace.c"], cwd=folder, capture_output=True,
                              text=True, check=False)

    _write(tmp_path / "together", mutex, ["m.h", "m_trace.c"])
    assert builds(tmp_path / "together").returncode == 0
    _write(tmp_path / "mixed", mutex, ["m_trace.c"])
    _write(tmp_path / "mixed", traffic, ["m.h"])
    mixed = builds(tmp_path / "mixed")
    assert mixed.returncode != 0
    assert "m_trace.c and m.h come from different runs of pnc compile: compile the model again" in mixed.stderr
