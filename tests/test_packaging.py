"""The wheel holds all of pnc: every folder of pnc/ is a package in
pyproject.toml, and every data file beside the code has a package-data
pattern.  (An editable install hides a missing entry; a user's
`pip install .` would fail with ModuleNotFoundError.)"""

from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SETUPTOOLS = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]


def source_folder(package: str) -> Path:
    mapped = SETUPTOOLS.get("package-dir", {})
    if package in mapped:
        return REPO / mapped[package]
    return REPO / package.replace(".", "/")


def pnc_folders() -> set[str]:
    return {".".join(d.relative_to(REPO).parts) for d in (REPO / "pnc").rglob("*")
            if d.is_dir() and d.name != "__pycache__" and any(d.glob("*.py"))} | {"pnc"}


def test_every_folder_of_pnc_is_a_package_of_the_wheel():
    assert pnc_folders() - set(SETUPTOOLS["packages"]) == set()


def test_every_data_file_has_a_package_data_pattern():
    patterns = SETUPTOOLS.get("package-data", {})
    unshipped = []
    for package in SETUPTOOLS["packages"]:
        for file in source_folder(package).iterdir():
            if file.is_file() and file.suffix not in (".py", ".pyc") and not file.name.startswith("."):
                if not any(fnmatch.fnmatch(file.name, p) for p in patterns.get(package, [])):
                    unshipped.append(f"{package}: {file.name}")
    assert unshipped == []
