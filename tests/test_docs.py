"""Every ```pn block of README.md and docs/*.md is a complete model that
`pnc check` accepts without a zero-time warning, and that simulates without
firing endlessly at one instant; and what the docs say it prints is true:
each `<!-- expect: ARGS => LINE -->` after a block runs `pnc ARGS` on it,
and LINE must be one of the lines it prints."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"
BLOCK = re.compile(r"^```pn\n(.*?)^```", re.S | re.M)


def blocks():
    for doc in [DOCS.parent / "README.md", *sorted(DOCS.glob("*.md"))]:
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
    assert "without end" not in run.stderr
    simulated = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(path), "--until", "50"],
                               capture_output=True, text=True)
    assert "Traceback" not in simulated.stderr
    assert " end zeno" not in simulated.stdout and "zeno:" not in simulated.stdout


EXPECT = re.compile(r"^<!-- expect: (.*?) => (.*?) -->$", re.M)


def claims():
    """(doc:line, the pn block before it, pnc arguments, a line it prints) per `expect` comment."""
    for doc in [DOCS.parent / "README.md", *sorted(DOCS.glob("*.md"))]:
        text = doc.read_text(encoding="utf-8")
        for match in EXPECT.finditer(text):
            before = list(BLOCK.finditer(text[:match.start()]))
            line = text[:match.start()].count("\n") + 1
            yield pytest.param(before[-1].group(1), match.group(1).split(), match.group(2), id=f"{doc.name}:{line}")


def test_the_docs_claim_what_their_first_example_prints():
    assert len([c for c in claims() if c.id.startswith("language.md")]) >= 3


@pytest.mark.parametrize("source, args, line", list(claims()))
def test_what_the_docs_say_an_example_prints_it_prints(source, args, line, tmp_path):
    path = tmp_path / "example.pn"
    path.write_text(source, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "pnc.cli", args[0], str(path), *args[1:]], capture_output=True,
                         text=True)
    assert "Traceback" not in run.stderr
    assert line in [printed.strip() for printed in run.stdout.splitlines()], run.stdout


def test_the_readme_language_example_prints_the_trace_it_shows(tmp_path):
    readme = (DOCS.parent / "README.md").read_text(encoding="utf-8")
    section = readme[readme.index("## The language in brief"):]
    model = BLOCK.search(section).group(1)
    shown = re.search(r"^```\n(.*?)^```", section[section.index("pnc simulate"):], re.S | re.M).group(1).splitlines()
    (tmp_path / "hna.pn").write_text(model, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(tmp_path / "hna.pn")],
                         capture_output=True, text=True, check=True)
    printed = run.stdout.splitlines()
    cut = shown.index("...")
    assert printed[:cut] == shown[:cut] and printed[-(len(shown) - cut - 1):] == shown[cut + 1:]
    assert run.stderr == ""


def test_every_picture_the_docs_show_is_there():
    """docs/ shows the humanoid's modules, a reachability graph with a witness,
    the pose animation and a tokens-over-time plot (issue 11), and every
    picture a page links to exists."""
    linked = set()
    for doc in [DOCS.parent / "README.md", *DOCS.glob("*.md")]:
        for target in re.findall(r"\]\((img/[^)\s]+)\)", doc.read_text(encoding="utf-8")):
            assert (DOCS / target).is_file(), f"{doc.name} links to a missing {target}"
            linked.add(target)
    assert {"img/humanoid.svg", "img/humanoid.AngleAxis.svg", "img/philosophers_reachability.svg",
            "img/humanoid_figure5_pose.gif", "img/traffic_light_phases.png", "img/timed_phase.png"} <= linked


def test_make_firmware_uses_the_quick_starts_venv(tmp_path):
    """README's `make -C firmware run` right after the quick start: csv2c.py
    imports pnc, which only the quick start's .venv has (issue 11)."""
    import shutil

    if shutil.which("make") is None:
        pytest.skip("no make")
    repo = DOCS.parent
    build = tmp_path / "build"
    run = subprocess.run(["make", "-n", "-B", "-C", str(repo / "firmware"), f"BUILD={build}",
                          f"{build}/commands.inc"], capture_output=True, text=True, check=True)
    expected = "../.venv/bin/python csv2c.py" if (repo / ".venv" / "bin" / "python").exists() else "python3 csv2c.py"
    assert expected in run.stdout


def test_ci_runs_every_command_the_readme_offers_after_quick_start_command_1():
    readme = (DOCS.parent / "README.md").read_text(encoding="utf-8")
    paragraph = readme[readme.index("More to try, after quick-start command 1:"):readme.index("After command 2 too:")]
    commands = [c for c in re.findall(r"`([^`]+)`", " ".join(paragraph.split())) if c.startswith((".venv/", "make "))]
    assert len(commands) >= 6
    ci = (DOCS.parent / ".ci" / "run").read_text(encoding="utf-8")
    stage = ci[ci.index("stage \"README 'More to try'"):ci.index("stage \"the HTML reports")]
    assert [c for c in commands if c not in stage] == []
