"""Every ```pn block of README.md and docs/*.md is a complete model that
`pnc check` accepts without a zero-time warning, and that simulates without
firing endlessly at one instant; and what the docs say it prints is true:
each `<!-- expect: ARGS => LINE -->` after a block runs `pnc ARGS` on it,
and LINE must be one of the lines it prints. Every other example is checked
too: DSL fragments parse, shell commands are options pnc has (the cheap ones
run), shown outputs (`<!-- output-of: ARGS -->`) are printed, usage blocks
list the options the command has."""

from __future__ import annotations

import re
import shutil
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


# --------------------------------------------------------------------------
# Every other example: DSL fragments parse, shell commands are commands pnc
# takes (and the cheap ones run), and a block that quotes a model quotes it.

FENCE = re.compile(r"^```([\w-]*)\n(.*?)^```", re.S | re.M)
DSL_START = re.compile(r"^(module|enum|token|const|var|dynamics|logic|property|precision|import|model)\b")
REPO = DOCS.parent
#: commands too slow for a test (the humanoid's full analyses and runs, a plant, a long fuzz run,
#: the tests themselves), checked as commands but not run; CI runs them (.ci/run)
NOT_RUN = ("models/humanoid", "--plant", "bench/fuzz.py", "pytest", "pip install", "gcc ", "cmp ",
           "examples/python", "generated/humanoid.py")


def fenced(tag: str | None = None):
    """(doc:line, tag, body) of every fenced block."""
    for doc in [REPO / "README.md", *sorted(DOCS.glob("*.md"))]:
        text = doc.read_text(encoding="utf-8")
        for match in FENCE.finditer(text):
            if tag is None or match.group(1) == tag:
                line = text[:match.start()].count("\n") + 1
                yield f"{doc.name}:{line}", match.group(1), match.group(2), text[:match.start()]


def dsl_fragments():
    for where, tag, body, _ in fenced(""):
        first = next((ln for ln in body.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
        if DSL_START.match(first) and "NAME" not in body:  # a schema (`module NAME ["title"]`) is no example
            yield pytest.param(body, id=where)


def test_the_docs_have_dsl_fragments():
    assert len(list(dsl_fragments())) >= 5


@pytest.mark.parametrize("body", list(dsl_fragments()))
def test_every_dsl_fragment_of_the_docs_parses(body):
    """A fragment need not be a whole model, but it is pnc's syntax: `...`
    stands for elided lines or block contents, nothing else is loose."""
    from pnc.frontend.parse import grammar

    text = re.sub(r"\{ \.\.\. \}", "{ }", body)
    text = "\n".join(line for line in text.splitlines() if line.strip() != "...")
    grammar().parse(text)


def shell_commands():
    """(doc:line, command, the pn block before it) for each command line of a ```sh block."""
    for where, _, body, before in fenced("sh"):
        joined = re.sub(r"\\\n\s*", " ", body)
        for line in joined.splitlines():
            line = re.sub(r"(^|\s)#.*$", "", line).strip()
            for command in filter(None, (c.strip() for c in re.split(r"&&|\|\|", line))):
                models = list(BLOCK.finditer(before))
                yield pytest.param(command, models[-1].group(1) if models else None, id=f"{where}:{command[:40]}")


def test_the_docs_have_shell_commands():
    assert len([c for c in shell_commands() if "pnc " in c.values[0]]) >= 15


def _pnc_argv(command: str) -> list[str] | None:
    """The arguments of a `pnc ...` command (up to a `> file`), or None for another program."""
    words = command.split()
    words = words[:next((n for n, w in enumerate(words) if w.startswith(">")), len(words))]
    for prefix in (["pnc"], [".venv/bin/pnc"], ["python", "-m", "pnc"]):
        if words[:len(prefix)] == prefix:
            return words[len(prefix):]
    return None


@pytest.mark.parametrize("command, model", list(shell_commands()))
def test_every_shell_command_of_the_docs_is_one_pnc_takes_and_the_cheap_ones_run(command, model, tmp_path):
    from pnc.cli import build_parser

    argv = _pnc_argv(command)
    if argv is None:  # python SCRIPT, make ...: the script or makefile is there
        script = next((w for w in command.split()[1:] if w.endswith(".py")), None)
        assert script is None or (REPO / script).is_file(), f"{script} is not in the repository"
        return
    args = build_parser().parse_args(argv)  # exits 2 on an option pnc does not have
    inputs = [p for p in [getattr(args, "path", None), *(getattr(args, "paths", None) or []),
                          getattr(args, "commands", None)] if isinstance(p, str)]
    for path in inputs:
        if not (REPO / path).exists():
            assert model is not None, f"{path}: neither in the repository nor the doc's example before it"
            (tmp_path / path).write_text(model, encoding="utf-8")
    if any(slow in command for slow in NOT_RUN):
        return
    for path in {*inputs, *(w for w in argv if "/" in w and (REPO / w).exists())}:  # the model, its options' files
        if (REPO / path).exists() and not (tmp_path / path).exists():  # copies: a model reads only in its folder
            (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
            copy = shutil.copytree if (REPO / path).is_dir() else shutil.copy
            copy(REPO / path, tmp_path / path)
    for option in ("-o", "--plot", "--report", "--save"):  # outputs go to the temporary folder
        if option in argv:
            target = tmp_path / argv[argv.index(option) + 1]
            target.parent.mkdir(parents=True, exist_ok=True)
    run = subprocess.run([sys.executable, "-m", "pnc.cli", *argv], capture_output=True, text=True, cwd=tmp_path,
                         timeout=600)
    assert "Traceback" not in run.stderr
    assert run.returncode in (0, 1), run.stderr  # 1: a verdict the command asks about failed, said on stdout


def test_a_block_that_quotes_a_model_quotes_it_as_it_is():
    """analysis.md shows the humanoid's properties; the model's own text, so
    they cannot drift apart (up to the spaces between tokens)."""
    from pnc.frontend.parse import grammar

    quoted = next(body for where, _, body, _ in fenced("") if where.startswith("analysis.md")
                  and body.startswith("property '{L}{S}_one_direction'"))
    models = (REPO / "models" / "humanoid" / "axis.pn").read_text(encoding="utf-8") + \
        (REPO / "models" / "humanoid" / "links.pn").read_text(encoding="utf-8")
    squeeze = lambda text: " ".join(text.split())  # noqa: E731
    for statement in re.findall(r"property .*?;", quoted, re.S):
        assert squeeze(statement) in squeeze(models), statement
    grammar().parse(f"module m {{ places p; }}\n{quoted}")


OUTPUT_OF = re.compile(r"<!-- output-of: (.*?) -->\n+```[\w-]*\n(.*?)^```", re.S | re.M)


def shown_outputs():
    """(doc:line, pnc arguments, the lines shown) per `<!-- output-of: ARGS -->` before a block."""
    for doc in [REPO / "README.md", *sorted(DOCS.glob("*.md"))]:
        text = doc.read_text(encoding="utf-8")
        for match in OUTPUT_OF.finditer(text):
            line = text[:match.start()].count("\n") + 1
            yield pytest.param(match.group(1).split(), match.group(2), id=f"{doc.name}:{line}")


def test_the_docs_pin_the_outputs_they_show():
    assert len(list(shown_outputs())) >= 3


@pytest.mark.parametrize("args, shown", list(shown_outputs()))
def test_an_output_the_docs_show_is_what_pnc_prints(args, shown, tmp_path):
    """Each line shown (but `...`, which elides) is printed, in that order;
    run in the repository, with `-o` into a temporary folder."""
    if "-o" in args:
        args = [*args[:args.index("-o") + 1], str(tmp_path / args[args.index("-o") + 1]), *args[args.index("-o") + 2:]]
    run = subprocess.run([sys.executable, "-m", "pnc.cli", *args], capture_output=True, text=True, cwd=REPO,
                         timeout=600)
    assert "Traceback" not in run.stderr
    printed = [ln.rstrip() for ln in (run.stdout + run.stderr).splitlines()]
    if "-o" in args and Path(args[args.index("-o") + 1]).is_file():
        printed += Path(args[args.index("-o") + 1]).read_text(encoding="utf-8").splitlines()
    remaining = iter(printed)
    for line in shown.splitlines():
        if line.strip() not in ("...", ""):
            assert any(p.rstrip() == line.rstrip() for p in remaining), f"not printed (in this order): {line!r}"


def usage_blocks():
    for where, _, body, _ in fenced(""):
        if re.match(r"pnc \w+ PATH", body):
            yield pytest.param(body, id=where)


@pytest.mark.parametrize("usage", list(usage_blocks()))
def test_a_usage_block_names_the_options_the_command_has(usage):
    from pnc.cli import build_parser

    command = usage.split()[1]
    sub = next(a for a in build_parser()._actions if a.dest == "command").choices[command]
    spellings = [set(a.option_strings) for a in sub._actions if a.option_strings and a.dest not in ("help", "debug")]
    documented = set(re.findall(r"\[(--?[\w-]+)", usage))
    assert documented - set().union(*spellings) == set(), f"documented but not an option of pnc {command}"
    assert [sorted(s) for s in spellings if not s & documented] == [], f"options of pnc {command} its usage omits"


def summaries():
    """`pnc CMD ... [--opt]` spans in the README's and docs' prose and tables."""
    for doc in [REPO / "README.md", *sorted(DOCS.glob("*.md"))]:
        for span in re.findall(r"`(pnc [a-z]+ [^`]*\[--[^`]*)`", doc.read_text(encoding="utf-8")):
            yield pytest.param(span, id=f"{doc.name}:{span[:40]}")


@pytest.mark.parametrize("span", list(summaries()))
def test_every_option_a_summary_names_is_an_option_of_its_command(span):
    from pnc.cli import build_parser

    command = span.split()[1]
    sub = next(a for a in build_parser()._actions if a.dest == "command").choices[command]
    options = {o for a in sub._actions for o in a.option_strings}
    assert set(re.findall(r"(--?[a-z][\w-]*)", span.split(" ", 2)[2])) - options == set()
