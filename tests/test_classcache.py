"""pnc.classcache: the dataclass methods that the `pnc` command compiles once per install and keeps."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

#: every dataclass of the modules `pnc check` imports, as a process makes it: each generated method's code (not
#: the object: its addresses differ), the class's signature and docstring; then how a made class behaves
DESCRIBE = '''
import dataclasses, inspect, json, re, sys
import pnc.classcache as cache
if sys.argv[1] == "install":
    cache.install()
import pnc.frontend.validate, pnc.frontend.load, pnc.frontend.lint
from pnc.model import Type

def code(c):
    return [c.co_code.hex(), c.co_names, c.co_varnames, c.co_freevars, c.co_flags, c.co_argcount,
            [code(k) if inspect.iscode(k) else repr(k) for k in c.co_consts]]

classes = {}
for name, module in sorted(sys.modules.items()):
    for cls in vars(module).values():
        if inspect.isclass(cls) and dataclasses.is_dataclass(cls) and cls.__module__ == name:
            methods = {m: code(vars(cls)[m].__code__) for m in ("__init__", "__repr__", "__eq__", "__hash__",
                       "__setattr__", "__delattr__") if inspect.isfunction(vars(cls).get(m))}
            signature = re.sub(" at 0x[0-9a-f]+", "", str(inspect.signature(cls)))  # a default lambda's address
            classes[f"{name}.{cls.__qualname__}"] = [methods, signature, cls.__doc__]
try:
    Type("int").kind = "fixed"
    frozen = "assigned"
except dataclasses.FrozenInstanceError as problem:
    frozen = str(problem)
behaviour = [Type("enum", "E") == Type("enum", "E"), Type("int") != Type("fixed"),
             hash(Type("int")) == hash(Type("int")), repr(Type("int")), frozen]
print(json.dumps({"new": len(cache._new), "classes": classes, "behaviour": behaviour}))
'''


def run(code: str, cache: Path, *args: str, **env: str) -> str:
    environment = {k: v for k, v in os.environ.items() if k != "PNC_NO_CLASS_CACHE"}
    environment.update(XDG_CACHE_HOME=str(cache), PYTHONPATH=str(REPO), **env)
    return subprocess.run([sys.executable, "-c", code, *args], cwd=REPO, env=environment, capture_output=True,
                          text=True, check=True).stdout


def describe(cache: Path, how: str, **env: str) -> dict:
    return json.loads(run(DESCRIBE, cache, how, **env))


def cache_file(cache: Path) -> Path:
    (path,) = (cache / "pnc").glob("dataclass-methods-*.marshal")
    return path


def test_classes_from_the_cache_equal_the_classes_made_without_it(tmp_path):
    plain = describe(tmp_path / "plain", "plain")
    cold, warm = describe(tmp_path, "install"), describe(tmp_path, "install")
    assert (plain["new"], warm["new"]) == (0, 0) and cold["new"] > 100
    assert len(plain["classes"]) > 50
    assert plain["classes"] == cold["classes"] == warm["classes"]
    assert plain["behaviour"] == warm["behaviour"] == [True, True, True, "Type(kind='int', name=None)",
                                                        "cannot assign to field 'kind'"]
    assert not (tmp_path / "plain" / "pnc").exists()  # without install() nothing is written


def test_a_damaged_or_foreign_cache_only_costs_the_compile(tmp_path):
    count = "import pnc.classcache as c; c.install(); import pnc.model; print(len(c._new))"
    run(count, tmp_path)
    path = cache_file(tmp_path)
    for damage in (b"\x00 not marshal", None):
        if damage is None:  # every entry's bytes replaced by garbage, under the right keys
            run("import marshal, sys; p = sys.argv[1]; t = marshal.loads(open(p, 'rb').read()); "
                "open(p, 'wb').write(marshal.dumps({k: b'garbage' for k in t}))", tmp_path, str(path))
        else:
            path.write_bytes(damage)
        assert int(run(count, tmp_path)) > 50
        assert int(run(count, tmp_path)) == 0  # written again
    run("import marshal, sys; open(sys.argv[1], 'wb').write(marshal.dumps([1, 2]))", tmp_path, str(path))
    assert int(run(count, tmp_path)) > 50


def test_the_dataclasses_of_other_modules_are_neither_cached_nor_changed(tmp_path):
    code = ("import pnc.classcache as c, dataclasses; c.install()\n"
            "@dataclasses.dataclass(frozen=True)\nclass Other:\n    a: int\n"
            "print(len(c._new), Other(1) == Other(1), repr(Other(2)))")
    assert run(code, tmp_path).split() == ["0", "True", "Other(a=2)"]


def test_importing_pnc_leaves_the_dataclasses_module_alone_and_the_command_may_opt_out(tmp_path):
    untouched = "import pnc, pnc.cli, pnc.model, dataclasses; print('exec' in vars(dataclasses))"
    assert run(untouched, tmp_path).split() == ["False"]
    opted_out = "import pnc.classcache as c, dataclasses; c.install(); print('exec' in vars(dataclasses))"
    assert run(opted_out, tmp_path, PNC_NO_CLASS_CACHE="1").split() == ["False"]
    assert run(opted_out, tmp_path, PNC_NO_CLASS_CACHE="0").split() == ["True"]


def test_the_pnc_command_uses_the_cache(tmp_path):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path), PYTHONPATH=str(REPO))
    env.pop("PNC_NO_CLASS_CACHE", None)
    for _ in range(2):
        out = subprocess.run([sys.executable, "-m", "pnc", "check", "models/examples/mutex.pn"], cwd=REPO, env=env,
                             capture_output=True, text=True, check=True).stdout
        assert out.startswith("mutex: 3 modules, 7 places")
    assert cache_file(tmp_path).stat().st_size > 10_000
