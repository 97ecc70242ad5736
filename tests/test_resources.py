"""pnc.resources.cache_dir: pnc loads pickled and marshalled code from its cache
folder, so it uses only a folder that is the user's own and closed to others."""

from __future__ import annotations

import os

import pytest

from pnc import resources
from pnc.frontend import parse


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    """XDG_CACHE_HOME in a fresh folder, and a temporary folder of its own (the fallback's)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "home"))
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    return tmp_path


def test_the_folder_is_made_private_and_used(cache_home):
    folder = resources.cache_dir()
    assert folder == cache_home / "home" / "pnc"
    assert folder.stat().st_mode & 0o777 == 0o700


@pytest.mark.parametrize("spoil", ["others may write", "a link", "another user's"])
def test_a_folder_others_could_write_into_is_never_used(cache_home, monkeypatch, spoil):
    for folder in (cache_home / "home" / "pnc", cache_home / "tmp" / f"pnc-{os.getuid()}"):
        if spoil == "a link":
            target = cache_home / f"target-{folder.parent.name}"
            target.mkdir(mode=0o700)
            folder.parent.mkdir(exist_ok=True)
            folder.symlink_to(target)
        else:
            folder.mkdir(parents=True)
            folder.chmod(0o777 if spoil == "others may write" else 0o700)
    if spoil == "another user's":
        monkeypatch.setattr(os, "getuid", lambda: os.stat(cache_home).st_uid + 1)
    assert resources.cache_dir() is None


def test_the_fallback_is_the_temporary_folder_under_the_same_rule(cache_home):
    (cache_home / "home").write_text("not a folder: the home's cache cannot be made")
    assert resources.cache_dir() == cache_home / "tmp" / f"pnc-{os.getuid()}"


def test_without_a_trusted_folder_the_grammar_is_built_and_nothing_is_written(cache_home, monkeypatch):
    (cache_home / "home").write_text("no cache here")
    (cache_home / "tmp" / f"pnc-{os.getuid()}").mkdir(mode=0o777)
    os.chmod(cache_home / "tmp" / f"pnc-{os.getuid()}", 0o777)
    parse.grammar.cache_clear()
    try:
        assert parse.parse_text("module m {\n    places p;\n}\n", "m.pn") is not None
    finally:
        parse.grammar.cache_clear()
    assert list((cache_home / "tmp" / f"pnc-{os.getuid()}").iterdir()) == []
