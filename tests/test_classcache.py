"""pnc.classcache: the dataclass methods compiled once per install, kept across processes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

#: after the imports of `pnc check`: how many methods this process compiled, and the classes' behaviour
PROBE = ("import pnc.frontend.validate, pnc.classcache as c; from pnc.model import Type; "
         "print(len(c._new), Type('enum', 'E') == Type('enum', 'E'), hash(Type('int')) == hash(Type('int')), "
         "repr(Type('int')))")


def run(code: str, cache: Path) -> str:
    env = dict(os.environ, XDG_CACHE_HOME=str(cache), PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True,
                          check=True).stdout.split()


def cache_file(cache: Path) -> Path:
    (path,) = (cache / "pnc").glob("dataclass-methods.*.marshal")
    return path


def test_a_second_process_compiles_no_method_and_its_classes_behave_the_same(tmp_path):
    first = run(PROBE, tmp_path)
    second = run(PROBE, tmp_path)
    assert int(first[0]) > 100 and int(second[0]) == 0
    assert first[1:] == second[1:] == ["True", "True", "Type(kind='int',", "name=None)"]


def test_a_damaged_cache_file_is_compiled_afresh_and_written_again(tmp_path):
    run("import pnc.model", tmp_path)
    cache_file(tmp_path).write_bytes(b"\x00 not marshal")
    assert int(run("import pnc.model, pnc.classcache as c; print(len(c._new))", tmp_path)[0]) > 50
    assert int(run("import pnc.model, pnc.classcache as c; print(len(c._new))", tmp_path)[0]) == 0


def test_the_dataclasses_of_other_modules_are_neither_cached_nor_changed(tmp_path):
    code = ("import pnc, pnc.classcache as c, dataclasses\n"
            "@dataclasses.dataclass(frozen=True)\nclass Other:\n    a: int\n"
            "print(len(c._new), Other(1) == Other(1), repr(Other(2)))")
    assert run(code, tmp_path) == ["0", "True", "Other(a=2)"]
