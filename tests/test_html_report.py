"""The HTML reports (`pnc analyse --format html`, `pnc simulate --report`):
one self-contained file per report, with pictures, verdicts, witnesses and
their source lines, shown by headless Chromium without a console error or a
broken image (the screenshot is kept under the pytest tmp folder)."""

from __future__ import annotations

import base64
import re
import shutil
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from browser import chromium, check_page
from pnc.cli import main
from tools import require

REPO = Path(__file__).resolve().parents[1]
HUMANOID = REPO / "models" / "humanoid"


def need(tool: str, found) -> None:
    require(tool, found, ".ci/run installs Graphviz and Chromium")


@pytest.fixture(scope="module")
def philosophers_report(tmp_path_factory) -> str:
    need("Graphviz's dot", shutil.which("dot"))
    path = tmp_path_factory.mktemp("report") / "report.html"
    assert main(["analyse", "models/examples/philosophers.pn", "--format", "html", "-o", str(path),
                 "--no-progress"]) == 0
    return path.read_text(encoding="utf-8")


def data_images(page: str) -> list[bytes]:
    return [base64.b64decode(data) for data in re.findall(r'src="data:image/[a-z+]+;base64,([^"]+)"', page)]


def test_the_report_is_one_file_that_needs_nothing_else(philosophers_report):
    page = philosophers_report
    references = re.findall(r'(?:src|href)="([^"]*)"', page)
    assert references and all(r.startswith(("data:", "#")) for r in references)
    assert "<script" not in page and "<link" not in page and "@import" not in page and "url(" not in page
    for svg in data_images(page):
        ElementTree.fromstring(svg)  # every picture is a whole, well-formed SVG


def test_the_report_has_the_verdicts_the_witness_and_its_source_lines(philosophers_report):
    page = philosophers_report
    assert page.index("model philosophers") < page.index("module P0")  # the composed model first
    assert '<td class="no">no</td>' in page  # deadlock-free: no
    assert "Deadlock 1: <code>pLeft0=1, pLeft1=1, pLeft2=1</code>, after 3 firings" in page
    steps = re.findall(r'<li><code class="transition">(\w+)</code> <span class="where">([^<]+)</span>', page)
    assert [name for name, _ in steps] == ["tTakeLeft0", "tTakeLeft1", "tTakeLeft2"]
    assert all(where.endswith("philosophers.pn:11:17") for _, where in steps)
    assert 'class="highlight"><span class="k' in page  # the source line, highlighted by the pn lexer
    assert "the reachability graph: deadlocks and the shortest trace to each in red" in page
    assert "P-invariant" in page and "= 1</code>" in page


def test_the_humanoid_report_draws_each_template_once(tmp_path, capsys):
    need("Graphviz's dot", shutil.which("dot"))
    path = tmp_path / "humanoid.html"
    assert main(["analyse", str(HUMANOID), "--format", "html", "-o", str(path), "--max-states", "20000",
                 "--no-progress"]) == 0
    page = path.read_text(encoding="utf-8")
    assert page.count('id="template-AngleAxis"') == 1
    # the 22 axes agree: one section tells them all, so none points back at the template's picture
    assert "the same verdicts for all 22 instances of AngleAxis: HNa, HNb" in page
    assert page.count('href="#template-AngleAxis"') == 0 and 'id="module-HNb"' not in page
    assert page.count("<img ") == 1 + 1 + 3  # the composition, Commands, and the templates Link3, AngleAxis, Link1
    assert "the composition: modules and the places they share" in page


def test_a_report_without_graphviz_still_tells_everything(tmp_path, capsys, monkeypatch):
    import graphviz

    def no_dot(*args, **kwargs):
        raise graphviz.ExecutableNotFound(["dot"])

    monkeypatch.setattr(graphviz.Digraph, "pipe", no_dot)
    path = tmp_path / "report.html"
    assert main(["analyse", "models/examples/mutex.pn", "--format", "html", "-o", str(path), "--no-progress"]) == 0
    page = path.read_text(encoding="utf-8")
    assert "No picture: drawing needs Graphviz&#39;s dot program" in page and "deadlock-free" in page
    assert "What is approximated" in page and "because priorities are ignored" in page


def test_a_run_report_has_the_plots_and_the_trace(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    path = tmp_path / "run.html"
    assert main(["simulate", "models/examples/traffic_light.pn", "--report", str(path), "--trace",
                 str(tmp_path / "trace.txt"), "--transitions", "tMainGo,tMainCaution,tMainStop"]) == 0
    page = path.read_text(encoding="utf-8")
    assert "at 80.0 TU: stop: the end time was reached" in page and len(data_images(page)) == 1
    assert (tmp_path / "trace.txt").read_text().splitlines()[0] in page


@pytest.mark.parametrize("kind", ["analysis", "mcc", "simulation"])
def test_chromium_shows_the_reports_without_a_console_error_or_a_broken_image(kind, tmp_path, capsys):
    need("Chromium", chromium())
    need("Graphviz's dot", shutil.which("dot"))
    page = tmp_path / f"{kind}.html"
    if kind == "analysis":
        assert main(["analyse", "models/examples/philosophers.pn", "--format", "html", "-o", str(page),
                     "--no-progress"]) == 0
    elif kind == "mcc":  # a PNML net with the MCC's formulas: the properties table, witnesses without sources
        mcc = REPO / "tests" / "data" / "mcc"
        assert main(["analyse", str(mcc / "Dekker-PT-010.pnml"), "--properties",
                     str(mcc / "properties" / "Dekker-PT-010" / "ReachabilityFireability.xml"),
                     "--format", "html", "-o", str(page), "--no-progress"]) == 0
        assert "Dekker-PT-010-ReachabilityFireability-00" in page.read_text(encoding="utf-8")
    else:
        pytest.importorskip("matplotlib")
        assert main(["simulate", str(HUMANOID), "--commands", str(HUMANOID / "commands" / "figure5.csv"),
                     "--until", "440", "--trace", str(tmp_path / "trace.txt"), "--report", str(page)]) == 0
    screenshot = tmp_path / f"{kind}.png"
    assert check_page(page, screenshot) == []
    assert screenshot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_checker_sees_a_broken_image_and_a_console_error(tmp_path):
    need("Chromium", chromium())
    page = tmp_path / "bad.html"
    page.write_text('<html><body><img alt="lost" src="data:image/png;base64,AAAA">'
                    '<script>console.error("boom")</script></body></html>')
    problems = check_page(page, tmp_path / "bad.png")
    assert "boom" in problems and "broken image: lost" in problems


def test_huge_counts_are_short_in_the_page_and_exact_in_a_note():
    from pnc.reports.numbers import short_count

    assert short_count(29_830_872_746_366_822_928_183_459_840) == "2.98 × 10²⁸"
    assert short_count(123_456_789) == "123,456,789" and short_count(None) == "unknown"
