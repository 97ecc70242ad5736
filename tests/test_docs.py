"""Every ```pn block of docs/*.md is a complete model that `pnc check` accepts."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"
BLOCK = re.compile(r"^```pn\n(.*?)^```", re.S | re.M)


def blocks():
    for doc in sorted(DOCS.glob("*.md")):
        text = doc.read_text(encoding="utf-8")
        for number, match in enumerate(BLOCK.finditer(text), 1):
            line = text[:match.start()].count("\n") + 2
            yield pytest.param(match.group(1), id=f"{doc.name}:{line}")


def test_the_language_doc_has_examples():
    assert len(BLOCK.findall((DOCS / "language.md").read_text())) >= 3


@pytest.mark.parametrize("source", list(blocks()))
def test_doc_example_checks(source, tmp_path):
    path = tmp_path / "example.pn"
    path.write_text(source, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "pnc.cli", "check", str(path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "error" not in run.stderr
