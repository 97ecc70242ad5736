"""Hostile input (issue 20): exit statuses CI can read, files only inside the
allowed roots, explicit limits instead of crashes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.cli import EXIT_INTERNAL_ERROR, main

REPO = Path(__file__).resolve().parents[1]
MUTEX = str(REPO / "models" / "examples" / "mutex.pn")


def _crash(args):
    raise ZeroDivisionError("a bug")


@pytest.mark.parametrize("debug", [[], ["--debug"]])
def test_a_bug_in_pnc_exits_70_with_one_line_and_the_traceback_only_under_debug(monkeypatch, capsys, debug):
    from pnc.cli import commands

    monkeypatch.setattr(commands, "check", _crash)
    assert main(["check", MUTEX, *debug]) == EXIT_INTERNAL_ERROR == 70
    err = capsys.readouterr().err
    assert err.splitlines()[-1].startswith("pnc: internal error, please report (ZeroDivisionError")
    assert ("Traceback" in err) == bool(debug)
    if not debug:
        assert err.count("\n") == 1


def test_exit_statuses_0_1_2_from_the_real_command_line(tmp_path):
    def status(*args):
        return subprocess.run([sys.executable, "-m", "pnc", *args], capture_output=True, text=True,
                              cwd=REPO, check=False).returncode

    bad = tmp_path / "bad.pn"
    bad.write_text("module m { places p; transitions t; arcs { p -> q; } }\n")
    assert status("check", MUTEX) == 0
    dead = tmp_path / "dead.pn"
    dead.write_text("module m { places p; transitions t; arcs { p -> t; } }\ndynamics { m0 = { p: 1 }; }\n")
    assert status("analyse", MUTEX, "--no-progress", "--require", "bounded") == 0
    assert status("analyse", str(dead), "--no-progress", "--require", "deadlock-free") == 1
    assert status("analyse", MUTEX, "--no-progress", "--require", "no_such_verdict") == 2
    assert status("check", str(bad)) == 2


# --------------------------------------------------------------------------
# The sandbox: a model reads files only inside its folder and the --allow-root folders


class FileWatch:
    """Every file opened and every folder listed while pnc runs, seen through Python's audit
    hooks (`open`, `os.listdir`, `os.scandir`), so a test sees reads no code path can hide."""

    active: FileWatch | None = None
    installed = False

    def __init__(self):
        self.opened: list[tuple[str, str]] = []
        self.listed: list[str] = []

    def __enter__(self):
        if not FileWatch.installed:
            sys.addaudithook(FileWatch._hook)  # cannot be removed: it only records while a watch is active
            FileWatch.installed = True
        FileWatch.active = self
        return self

    def __exit__(self, *exc):
        FileWatch.active = None

    @staticmethod
    def _hook(event, args):
        watch = FileWatch.active
        if watch is None:
            return
        if event == "open" and isinstance(args[0], (str, bytes, Path)):
            mode = args[1] if isinstance(args[1], str) else "r"
            watch.opened.append((str(Path(str(args[0])).resolve()), mode or "r"))
        elif event in ("os.listdir", "os.scandir") and args and args[0] is not None:
            watch.listed.append(str(Path(str(args[0])).resolve()))
        elif event == "os.rename":  # os.replace too: a staged file renamed onto its target
            watch.opened.append((str(Path(str(args[1])).resolve()), "w"))

    def touched_under(self, folder: Path) -> list[str]:
        root = str(folder.resolve())
        return sorted({p for p, _ in self.opened if p.startswith(root)} | {p for p in self.listed if p.startswith(root)})

    def written(self) -> list[str]:
        return sorted({p for p, mode in self.opened if any(c in mode for c in "wax+")})


def _layout(tmp_path: Path) -> tuple[Path, Path, Path]:
    """model/ (the model), outside/ (a secret beside it, and a folder with a DEF), out/ (outputs)."""
    model, outside, out = tmp_path / "model", tmp_path / "outside", tmp_path / "out"
    for folder in (model, outside, out):
        folder.mkdir()
    (outside / "secret.txt").write_text("1 2 3\n")
    (outside / "names.txt").write_text("root x 0\n")
    (outside / "lib_pdf.m").write_text(GPENSIM_DEF.replace("net_pdf", "lib_pdf"))
    return model, outside, out


GPENSIM_DEF = ("function [png] = net_pdf()\n"
               "png.set_of_Ps = {'p1', 'p2'};\npng.set_of_Ts = {'t1'};\n"
               "png.set_of_As = {'p1', 't1', 1, 't1', 'p2', 1};\n")
GPENSIM_MAIN = "global global_info\n%s\npns = pnstruct('net_pdf');\ndyn.m0 = {'p1', 1};\npni = initialdynamics(pns, dyn);\n"


def _gpensim_folder(tmp_path: Path, statement: str = "", *, dynamics: str = "",
                    definition: str = GPENSIM_DEF) -> tuple[Path, Path]:
    """`_layout`'s model/ as a GPenSIM folder: `definition` as net_pdf.m and a main file that runs
    `statement` on its line 2 and `dynamics` just before initialdynamics; (model, outside)."""
    model, outside, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(definition)
    main_file = GPENSIM_MAIN % statement
    (model / "main.m").write_text(main_file.replace("pni =", f"{dynamics}\npni =") if dynamics else main_file)
    return model, outside


def _fixture_with(tmp_path: Path, fixture: str, file: str, old: str, new: str) -> tuple[Path, Path]:
    """A copy of the GPenSIM test model tests/data/gpensim/`fixture` in which the first `old` of its
    `file` is made `new` (the mutant a fuzz finding came from): (the model folder, that file)."""
    import shutil

    model = tmp_path / fixture
    shutil.copytree(REPO / "tests" / "data" / "gpensim" / fixture, model)
    changed = model / file
    text = changed.read_text()
    assert old in text, f"{fixture}/{file} no longer holds {old!r}"
    changed.write_text(text.replace(old, new, 1))
    return model, changed


def _watched(*args: str) -> tuple[int, FileWatch]:
    """`pnc ARGS` under a FileWatch: (exit status, what it opened and listed)."""
    with FileWatch() as watch:
        status = main(list(args))
    return status, watch

#: every MATLAB function that takes a path, each aimed outside the model's folder
READS_OUTSIDE = [
    "x = dlmread('../outside/secret.txt');",
    "x = csvread('%(outside)s/secret.txt');",
    "x = readmatrix('../outside/secret.txt');",
    "x = load('../outside/secret.txt');",
    "[a, b, c] = textread('%(outside)s/names.txt', '%%s %%s %%d');",
    "addpath('../outside');",
    "addpath(genpath('%(outside)s'));",
    "addpath(genpath('/'));",
]


@pytest.mark.parametrize("statement", READS_OUTSIDE)
def test_a_gpensim_model_reads_nothing_outside_its_folder(tmp_path, capsys, statement):
    model, outside = _gpensim_folder(tmp_path, statement % {"outside": tmp_path / "outside"})
    status, watch = _watched("check", str(model))
    err = capsys.readouterr().err
    assert status == 2 and "Traceback" not in err
    assert f"{model}/main.m:2:" in err and "--allow-root" in err, err
    assert watch.touched_under(outside) == [] and not any(p == "/" for p in watch.listed)


def test_allow_root_lets_the_model_read_there(tmp_path, capsys):
    model, outside = _gpensim_folder(tmp_path, "addpath('../outside');\nx = dlmread('../outside/secret.txt');")
    assert main(["check", str(model), "--allow-root", str(outside)]) == 0, capsys.readouterr().err


def test_the_gpensim_toolbox_folder_is_ignored_and_exist_takes_names_only(tmp_path, capsys):
    probes = ("addpath(genpath('C:\\GPenSIM\\v10'));\naddpath('/opt/gpensim-10');\n"
              "if exist('../outside/lib_pdf') > 0 || exist('/etc/passwd') > 0\n  error('probed');\nend")
    model, outside = _gpensim_folder(tmp_path, probes)
    status, watch = _watched("check", str(model))
    assert status == 0, capsys.readouterr().err
    assert watch.touched_under(outside) == []


def test_a_link_inside_the_folder_that_leads_outside_is_outside(tmp_path, capsys):
    model, outside = _gpensim_folder(tmp_path, "x = dlmread('data.txt');")
    (model / "data.txt").symlink_to(outside / "secret.txt")
    assert main(["check", str(model)]) == 2
    assert "outside the model's folder" in capsys.readouterr().err


def test_a_dsl_import_outside_the_folder_is_a_located_error_naming_the_flag(tmp_path, capsys):
    model, outside, _ = _layout(tmp_path)
    (outside / "lib.pn").write_text("module lib { places q; transitions u; arcs { q -> u; } }\n")
    (model / "m.pn").write_text('import "../outside/lib.pn";\nmodule m { places p; transitions t; arcs { p -> t; } }\n')
    with FileWatch() as watch:
        assert main(["check", str(model / "m.pn")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{model / 'm.pn'}:1:1: error: the imported file") and f"--allow-root {outside}" in err
    assert watch.touched_under(outside) == []
    assert main(["check", str(model / "m.pn"), "--allow-root", str(outside)]) == 0


def test_a_string_read_from_a_data_file_becomes_a_name_only_when_it_is_printable(tmp_path, capsys):
    model, _, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(GPENSIM_DEF)
    (model / "names.txt").write_text("p\x1b[2Jx 1\n")
    (model / "main.m").write_text((GPENSIM_MAIN % "[n, k] = textread('names.txt', '%s %d');")
                                  .replace("{'p1', 1}", "{n{1}, 1}"))
    assert main(["check", str(model)]) == 2  # the value is unknown, so it never becomes a place name
    err = capsys.readouterr().err
    assert "main.m:2:10: error:" in err and "\x1b" not in err


# --------------------------------------------------------------------------
# PNML numbers and names are checked at load


def _pnml(place_name="p", marking="1", weight="1") -> str:
    return ('<?xml version="1.0"?>\n<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">'
            '<net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">\n'
            f'<place id="p1"><name><text>{place_name}</text></name>'
            f'<initialMarking><text>{marking}</text></initialMarking></place>\n'
            '<transition id="t1"><name><text>t</text></name></transition>\n'
            f'<arc id="a1" source="p1" target="t1"><inscription><text>{weight}</text></inscription></arc>\n'
            '</page></net></pnml>\n')


@pytest.mark.parametrize(("fields", "message"), [
    ({"marking": str(2 ** 63)}, "out of range: 9223372036854775808 is more than 9223372036854775807"),
    ({"weight": str(2 ** 64)}, "out of range"),
    ({"weight": "9" * 5000}, "expected a non-negative integer in <inscription>, found '999"),
    ({"weight": "0"}, "an arc weight of 0"),
    ({"marking": "-1"}, "expected a non-negative integer"),
    ({"place_name": "a\n0.000 fire forged"}, "holds the control character '\\n'"),
])
def test_pnml_numbers_and_names_are_checked_at_load(tmp_path, capsys, fields, message):
    net = tmp_path / "net.pnml"
    net.write_text(_pnml(**fields))
    assert main(["check", str(net)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{net}:") and message in err and "Traceback" not in err


def test_the_largest_int64_marking_loads(tmp_path, capsys):
    net = tmp_path / "net.pnml"
    net.write_text(_pnml(marking=str(2 ** 63 - 1)))
    assert main(["check", str(net)]) == 0, capsys.readouterr().err


def test_a_utf8_bom_is_accepted(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_bytes(b"\xef\xbb\xbfmodule m { places p; transitions t; arcs { p -> t; } }\n")
    assert main(["check", str(model)]) == 0, capsys.readouterr().err
    gpensim = tmp_path / "g"
    gpensim.mkdir()
    (gpensim / "net_pdf.m").write_bytes(b"\xef\xbb\xbf" + GPENSIM_DEF.encode())
    (gpensim / "main.m").write_bytes(b"\xef\xbb\xbf" + (GPENSIM_MAIN % "").encode())
    assert main(["check", str(gpensim)]) == 0, capsys.readouterr().err


# --------------------------------------------------------------------------
# Every output lands where its option says


def test_every_output_lands_where_its_option_says(tmp_path, capsys):
    model, _, out = _layout(tmp_path)
    source = REPO / "models" / "examples" / "mutex.pn"
    (model / "m.pn").write_text(source.read_text())
    path = str(model / "m.pn")
    runs = [["analyse", path, "--no-progress", "-o", f"{out}/a/report.txt"],
            ["analyse", path, "--no-progress", "--format", "html", "-o", f"{out}/report.html"],
            ["compile", path, "-o", f"{out}/gen"],
            ["convert", path, "-o", f"{out}/conv/"],
            ["convert", path, "--to", "pnml", "-o", f"{out}/m.pnml"],
            ["draw", path, "-o", f"{out}/net.svg"],
            ["simulate", path, "--until", "20", "--trace", f"{out}/trace.txt", "--angles", f"{out}/angles.csv",
             "--variables", f"{out}/vars.csv", "--report", f"{out}/run.html", "--plot", f"{out}/plot.svg"]]
    with FileWatch() as watch:
        for args in runs:
            assert main(args) == 0, (args, capsys.readouterr().err)
    # scratch files (the footprint's object files in the system's temporary folder) are gone again
    # and the compiled kernels' cache (__pycache__ in pnc's own package) is no output of the model
    lasting = [p for p in watch.written() if Path(p).exists() and not p.startswith(("/dev/", "/proc/"))
               and "__pycache__" not in Path(p).parts]
    assert lasting and all(p.startswith(str(out.resolve()) + "/") for p in lasting), lasting
    assert watch.touched_under(model) == [str((model / "m.pn").resolve())]
    leftovers = [p.name for p in out.rglob(".*")]
    assert leftovers == []  # no .tmp or .bak staging file stays behind


def test_the_pose_pictures_land_where_their_options_say(tmp_path, capsys):
    import shutil

    model, _, out = _layout(tmp_path)
    shutil.copytree(REPO / "models" / "humanoid", model / "humanoid")
    with FileWatch() as watch:
        status = main(["simulate", str(model / "humanoid"), "--until", "2", "--trace", f"{out}/t.txt",
                       "--pose", f"{out}/pose.png", "--pose-times", "1", "--pose-animation", f"{out}/pose.gif"])
    assert status == 0, capsys.readouterr().err
    lasting = [p for p in watch.written() if Path(p).exists() and not p.startswith(("/dev/", "/proc/"))
               and "__pycache__" not in Path(p).parts]
    assert sorted(Path(p).name for p in lasting) == ["pose.gif", "pose.png", "t.txt"]
    assert all(p.startswith(str(out.resolve()) + "/") for p in lasting) and list(out.rglob(".*")) == []


@pytest.mark.parametrize("broken", ["x = (1 + ;", "if true\n  x = 1;\n"])
def test_a_main_file_that_does_not_parse_is_a_located_error_not_dropped(tmp_path, capsys, broken):
    """Issue 20 item 3 (main-file detection is the GPenSIM issue's): m0, ft and STOP_AT must not
    silently vanish because the main file has a syntax error."""
    model, _, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(GPENSIM_DEF)
    (model / "main.m").write_text(GPENSIM_MAIN % broken)
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{model / 'main.m'}:") and "Traceback" not in err


# --------------------------------------------------------------------------
# Readers with explicit limits: a located error, never a RecursionError


DSL_BASE = "module m { places p; transitions t; arcs { p -> t -> p; } var x: int = 0; }\n"


def _nested(kind: str, n: int) -> str:
    if kind == "if":
        return DSL_BASE + "logic t { on complete { " + "if x == 0 { " * n + "x = 1; " + "} " * n + "} }\n"
    if kind == "unary":
        return DSL_BASE + "logic t { on complete { x = " + "-" * n + "1; } }\n"
    if kind == "not":
        return DSL_BASE + "logic t { guard " + "not " * n + "true; }\n"
    if kind == "sum":
        return "const K: int = " + " + ".join(["1"] * n) + ";\n" + DSL_BASE
    if kind == "ifexpr":
        return DSL_BASE + "logic t { firing_time = " + "if x == 0 then 1 else " * n + "2; }\n"
    raise ValueError(kind)


@pytest.mark.parametrize(("kind", "deep", "fine"), [("if", 244, 90), ("unary", 490, 190), ("not", 600, 190),
                                                    ("sum", 331, 190), ("ifexpr", 400, 190)])
def test_dsl_nesting_has_a_located_limit(tmp_path, capsys, kind, deep, fine):
    model = tmp_path / "m.pn"
    model.write_text(_nested(kind, deep))
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{model}:") and "nesting deeper than 200 levels" in err
    model.write_text(_nested(kind, fine) + "dynamics { stop_at = 2; }\n")
    assert main(["check", str(model)]) == 0, capsys.readouterr().err
    assert main(["compile", str(model), "-o", str(tmp_path / "out")]) == 0, capsys.readouterr().err
    assert main(["convert", str(model)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("digits", [20, 4301, 100_000])
def test_an_integer_literal_of_any_length_is_a_located_range_error(tmp_path, capsys, digits):
    model = tmp_path / "m.pn"
    model.write_text(DSL_BASE + "logic t { on complete { x = " + "9" * digits + "; } }\n")
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{model}:2:29: error: the number ") and "is outside the 64-bit range of pnc numbers" in err
    assert "int64" in err
    assert len(err) < 1000


def _mcc(formula: str) -> str:
    return ('<?xml version="1.0"?>\n<property-set xmlns="http://mcc.lip6.fr/">\n<property><id>P</id>'
            f'<formula><exists-path><finally>{formula}</finally></exists-path></formula></property>\n'
            '</property-set>\n')


COMPARE = "<integer-le><tokens-count><place>p</place></tokens-count><integer-constant>1</integer-constant></integer-le>"


@pytest.mark.parametrize(("formula", "message"), [
    ("<negation>" * 400 + COMPARE + "</negation>" * 400, "nesting deeper than 100 levels in a formula"),
    ("<equivalence>" * 18 + COMPARE + COMPARE + ("</equivalence>" + COMPARE) * 17 + "</equivalence>",
     "more than 10,000 terms once its implications, equivalences"),
    ("<integer-le><integer-product>" + "<integer-constant>1000000000</integer-constant>" * 50
     + "</integer-product><integer-constant>1</integer-constant></integer-le>", "is out of range"),
    ("<integer-le><integer-constant>" + "9" * 5000 + "</integer-constant><integer-constant>1</integer-constant>"
     "</integer-le>", "expected an integer in <integer-constant>"),
])
def test_mcc_formulas_have_located_limits(tmp_path, capsys, formula, message):
    model = tmp_path / "m.pn"
    model.write_text("module m { places p; transitions t; arcs { p -> t -> p; } }\ndynamics { m0 = { p: 1 }; }\n")
    properties = tmp_path / "f.xml"
    properties.write_text(_mcc(formula))
    assert main(["analyse", str(model), "--no-progress", "--properties", str(properties)]) == 2
    err = capsys.readouterr().err
    assert f"\n{properties}:" in err and message in err and "Traceback" not in err


# --------------------------------------------------------------------------
# The MATLAB interpreter: MATLAB's edge values and budgets give located diagnostics

EDGE_VALUES = ["x = sqrt(-1);", "x = log(0);", "x = 10^400;", "x = 1:inf;", "x = floor(inf);", "x = 2^1024;",
               "x = exp(1000);", "x = [1 2 3](inf);", "x = zeros(1,3); x(nan) = 1;", "x = sprintf('%d', inf);",
               "x = char(1e10);", "x = char(-1);", "x = ceil(nan);", "x = zeros(nan);", "x = cell(inf);",
               "x = 'abc'; y = x(inf);", "x = int2str(1e400);", "x = num2str(nan);",
               "global_info.STOP_AT = inf;", "global_info.STOP_AT = nan;", "global_info.MAX_LOOP = inf;",
               "global_info.DELTA_TIME = nan;"]
BUDGETS = ["x = zeros(1e6,1e6);", "x = cell(1e9);", "x(1e9) = 1;", "x = ones(1e5,1e5);",
           "x = linspace(0, 1, 1e9);", "x = repmat([1 2], 1e5, 1e5);", "x = 'a'; for i = 1:40, x = [x x]; end",
           "x = {1}; for i = 1:40, x = [x x]; end", "for i = 1:1e10, end",
           "x = 1; for i = 1:1e5, for j = 1:1e5, x = x + 1; end, end"]


def _check_main_with(tmp_path, capsys, statement: str) -> tuple[Path, int, str]:
    """`pnc check` on a GPenSIM folder whose main file runs `statement` on its line 2: (folder, status, stderr)."""
    model, _ = _gpensim_folder(tmp_path, statement)
    status = main(["check", str(model)])
    return model, status, capsys.readouterr().err


@pytest.mark.parametrize("statement", EDGE_VALUES + BUDGETS)
def test_matlab_edge_values_and_budgets_are_located(tmp_path, capsys, statement):
    model, status, err = _check_main_with(tmp_path, capsys, statement)
    assert status in (0, 2) and "Traceback" not in err and "internal error" not in err, err
    assert status == 0 or f"{model / 'main.m'}:2:" in err, err


def test_a_nan_arc_weight_in_a_def_is_a_located_error(tmp_path, capsys):
    model, _ = _gpensim_folder(tmp_path, definition=GPENSIM_DEF.replace("'t1', 1, 't1'", "'t1', nan, 't1'"))
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert "net_pdf.m:4:" in err and "NaN" in err


# Crashes bench/fuzz.py found (each was a traceback before)
@pytest.mark.parametrize("statement", ["dyn.re = {'r', inf, inf};", "dyn.ft = {'t1', 1e308};",
                                       "dyn.ft = {'allOthers', 1e300};"])
def test_fuzz_found_inf_and_huge_numbers_in_the_dynamics(tmp_path, capsys, statement):
    model, _ = _gpensim_folder(tmp_path, dynamics=statement)
    status = main(["check", str(model)])
    err = capsys.readouterr().err
    assert status in (0, 2) and "internal error" not in err and "Traceback" not in err, err


# --------------------------------------------------------------------------
# Names in reports: text, never markup


MARKUP = ("module m { places 'p$^$', 'a`|b'; transitions 't$x$'; arcs { 'p$^$' -> 't$x$' -> 'a`|b'; } }\n"
          "dynamics { m0 = { 'p$^$': 2 }; ft = { 't$x$': 1 }; }\n")


def test_a_mathtext_name_does_not_stop_simulate_plot(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    model = tmp_path / "m.pn"
    model.write_text(MARKUP)
    status = main(["simulate", str(model), "--until", "5", "--plot", str(tmp_path / "p.svg"),
                   "--places", "p$^$,a`|b", "--transitions", "t$x$"])
    assert status == 0, capsys.readouterr().err
    assert "p$^$" in (tmp_path / "p.svg").read_text()


def test_backticks_and_bars_in_names_cannot_forge_markdown_table_cells(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text(MARKUP + "model 'x`|y' { modules m; }\n")
    assert main(["analyse", str(model), "--no-progress", "--format", "markdown"]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("| model"))
    header = next(line for line in out.splitlines() if line.startswith("| scope"))
    assert row.replace("\\|", "").count("|") == header.count("|")
    assert "| `` x`\\|y `` |" in row
    dead = next(line for line in out.splitlines() if "after" in line and line.startswith("- "))
    assert dead.startswith("- `` a`\\|b=2 `` after ")


# --------------------------------------------------------------------------
# Outputs after a killed run


def _dead_pid() -> int:
    child = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                           text=True, check=True)
    return int(child.stdout)


def test_the_next_run_cleans_what_a_killed_run_left(tmp_path):
    from pnc.output import write_all

    dead = _dead_pid()
    (tmp_path / f".a.txt.{dead}.x1y2.tmp").write_text("half")
    (tmp_path / f".b.txt.{dead}.bak").write_text("old b")  # killed between its two renames: b.txt is gone
    (tmp_path / f".c.txt.{dead}.bak").write_text("older c")
    (tmp_path / "c.txt").write_text("c")
    (tmp_path / f".a.txt.{os.getpid()}.live.tmp").write_text("ours")  # a running process's file stays
    write_all(tmp_path, {"a.txt": "new a", "b.txt": "new b", "c.txt": "new c"})
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([f".a.txt.{os.getpid()}.live.tmp", "a.txt", "b.txt",
                                                                 "c.txt"])
    assert [(tmp_path / n).read_text() for n in ("a.txt", "b.txt", "c.txt")] == ["new a", "new b", "new c"]


@pytest.mark.parametrize("call", ["and(1)", "or()", "not()", "repmat()", "zeros(1) + strrep()", "max()"])
def test_fuzz_found_a_logical_function_with_too_few_operands_in_a_processor(tmp_path, capsys, call):
    model, _ = _gpensim_folder(tmp_path)
    (model / "COMMON_PRE.m").write_text(f"function [fire, transition] = COMMON_PRE(transition)\nfire = {call};\n")
    status = main(["check", str(model)])
    err = capsys.readouterr().err
    assert status in (0, 2) and "internal error" not in err and "Traceback" not in err, err


def test_two_pnml_elements_with_one_id_are_a_located_error(tmp_path, capsys):
    net = tmp_path / "net.pnml"
    net.write_text(_pnml(place_name="t").replace('<transition id="t1">', '<transition id="t">'))
    assert main(["check", str(net)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{net}:4:1: error: two PNML elements are both called 't'")


def test_fuzz_found_nested_brackets_in_a_processor_are_evaluated_once_each(tmp_path, capsys, monkeypatch):
    """`{{{...}}}` 20 deep in a processor file took 2^20 evaluations (each item twice per level)."""
    from pnc.frontend.gpensim import symbolic

    model, _ = _fixture_with(tmp_path, "resources", "tLoad_pre.m", "(transition)\n",
                             "(transition)" + "{" * 20 + "\n" + "}" * 20)
    calls = []
    original = symbolic.Executor.eval
    monkeypatch.setattr(symbolic.Executor, "eval", lambda self, node, path: calls.append(1) or original(self, node, path))
    assert main(["check", str(model)]) in (0, 2)
    assert "internal error" not in capsys.readouterr().err
    assert len(calls) < 10_000


# The two rejections bench/fuzz.py found with no location (a safety net's message, the file at line 0)
@pytest.mark.parametrize("time, shown", [("[0 0 nan]", "NaN"), ("[0 -1 14]", "-46"), ("[0 0 inf]", "Inf")])
def test_fuzz_found_a_nan_in_an_h_m_s_firing_time_is_located(tmp_path, capsys, time, shown):
    model, _ = _gpensim_folder(tmp_path, dynamics=f"dyn.ft = {{'t1', {time}}};")
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{model / 'main.m'}:5:") and "must be a non-negative number or [h m s]" in err, err
    assert shown in err


@pytest.mark.parametrize("count, shown", [("Inf", "Inf"), ("NaN", "NaN"), ("2.5", "2.5"), ("0", "0"),
                                          ("1e300", "1e+300")])
def test_fuzz_found_requestsr_of_inf_instances_is_a_located_warning(tmp_path, capsys, count, shown):
    model, pre = _fixture_with(tmp_path, "resources", "tLoad_pre.m",
                               "requestSR({'Robot', 1})", f"requestSR({{'Robot', {count}}})")
    assert main(["check", str(model)]) == 0  # the statement is left out of the translation, with a warning
    err = capsys.readouterr().err
    assert err.startswith(f"{pre}:3:1: warning: pnc leaves out this statement"), err
    assert f"requestSR's instances of 'Robot' is the number {shown}: expected a whole number from 1 to 2^62" in err


# --------------------------------------------------------------------------
# The rest of the path-taking functions and outputs (the target: 0 files outside the allowed roots)

#: the MATLAB functions READS_OUTSIDE does not try, each aimed outside: ignored, unknown or refused
OTHER_PATH_FUNCTIONS = [
    "cd('../outside');", "cd ../outside", "cd('%(outside)s');",
    "pns2 = pnstruct('../outside/lib_pdf');", "pns2 = pnstruct('%(outside)s/lib_pdf.m');",
    "x = exist('%(outside)s/secret.txt');", "x = exist('../outside/lib_pdf', 'file');",
    "run('../outside/lib_pdf.m');", "x = fileread('../outside/secret.txt');",
    "x = importdata('../outside/secret.txt');", "x = xlsread('../outside/secret.txt');",
    "x = readtable('../outside/secret.txt');", "type('../outside/secret.txt');", "x = dir('../outside');",
    "x = ls('../outside');", "x = what('../outside');", "x = which('lib_pdf');",
    "fid = fopen('../outside/secret.txt'); x = fgetl(fid);", "rmpath('../outside');",
    "x = textscan('../outside/names.txt', '%%s');", "x = dlmread('/proc/self/environ');",
]


def _files(folder: Path) -> dict[str, int]:
    return {str(p): p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize("statement", OTHER_PATH_FUNCTIONS)
def test_no_other_matlab_function_reads_outside_the_folder(tmp_path, capsys, statement):
    model, outside = _gpensim_folder(tmp_path, statement % {"outside": tmp_path / "outside"})
    status, watch = _watched("check", str(model))
    captured = capsys.readouterr()
    assert status in (0, 2) and "Traceback" not in captured.err and "internal error" not in captured.err
    assert watch.touched_under(outside) == [] and not any(p.startswith("/proc/self") for p, _ in watch.opened)
    assert "root x 0" not in captured.err + captured.out and "1 2 3" not in captured.err + captured.out


def test_the_other_outputs_land_where_their_options_say(tmp_path, capsys):
    """`analyse --stream`, a big model's `draw -o` (one picture per module beside it, drawn by
    Graphviz's own process, so the folder is compared before and after as well), `fmt PATH`."""
    import shutil

    model, outside, out = _layout(tmp_path)
    shutil.copytree(REPO / "models" / "humanoid", model / "humanoid")
    (model / "m.pn").write_text((REPO / "models" / "examples" / "mutex.pn").read_text())
    before = {**_files(model), **_files(outside)}
    runs = [["analyse", str(model / "m.pn"), "--no-progress", "--stream", f"{out}/answers.jsonl", "--format",
             "json", "-o", f"{out}/report.json"],
            ["draw", str(model / "humanoid"), "-o", f"{out}/draw/h.svg"]]
    with FileWatch() as watch:
        for args in runs:
            assert main(args) == 0, (args, capsys.readouterr().err)
    lasting = [p for p in watch.written() if Path(p).exists() and not p.startswith(("/dev/", "/proc/"))
               and "__pycache__" not in Path(p).parts]
    assert all(p.startswith(str(out.resolve()) + "/") for p in lasting), lasting
    assert {**_files(model), **_files(outside)} == before  # nothing beside the model changed
    assert len(list((out / "draw").glob("h.*.svg"))) > 1 and (out / "answers.jsonl").exists()
    assert list(out.rglob(".*")) == []
    (model / "m.pn").write_text((model / "m.pn").read_text().replace("\n    ", "\n  "))  # fmt has work to do
    with FileWatch() as watch:
        assert main(["fmt", str(model / "m.pn")]) == 0
    assert [p for p in watch.written() if Path(p).exists()] == [str((model / "m.pn").resolve())]


def test_simulate_video_lands_where_its_option_says(tmp_path):
    """The film is written by ffmpeg's own process: the folders are compared before and after."""
    pytest.importorskip("mujoco")
    pytest.importorskip("imageio_ffmpeg")
    import shutil

    model, _, out = _layout(tmp_path)
    shutil.copytree(REPO / "models" / "humanoid", model / "humanoid")
    before = _files(model)
    run = subprocess.run([sys.executable, "-m", "pnc", "simulate", str(model / "humanoid"), "--plant", "mujoco",
                          "--until", "0.5", "--video", f"{out}/run.mp4", "--trace", f"{out}/t.txt"],
                         capture_output=True, text=True, cwd=tmp_path, check=False,
                         env=os.environ | {"MUJOCO_GL": "egl"})
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in out.rglob("*")) == ["run.mp4", "t.txt"]
    assert _files(model) == before and sorted(p.name for p in tmp_path.iterdir()) == ["model", "out", "outside"]


@pytest.mark.parametrize("statement, deep", [
    ("x = " + "-" * 300 + "1;", "-"), ("x = " + "~" * 60 + "1;", "~"), ("x = " + "(" * 60 + "1" + ")" * 60 + ";", "("),
    ("x = " + "[" * 60 + "1" + "]" * 60 + ";", "["), ("if 1\n" * 60 + "x = 1;\n" + "end\n" * 60, "if"),
    ("x = " + "-(" * 40 + "1" + ")" * 40 + ";", "-("),
])
def test_fuzz_found_a_long_run_of_unary_minus_in_matlab_is_a_located_nesting_error(tmp_path, capsys, statement, deep):
    """300 `-` in a row passed the parser and overflowed the interpreter's stack (RecursionError)."""
    model, _, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(GPENSIM_DEF)
    (model / "main.m").write_text(GPENSIM_MAIN % statement)
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert f"{model / 'main.m'}:" in err and "nesting deeper than 50 levels" in err, err
    assert "internal error" not in err and "Traceback" not in err


def test_matlab_nesting_of_fifty_levels_still_reads(tmp_path, capsys):
    model, _, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(GPENSIM_DEF)
    (model / "main.m").write_text(GPENSIM_MAIN % ("x = " + "-" * 45 + "1;\ny = " + "(" * 20 + "1" + ")" * 20 + ";"))
    assert main(["check", str(model)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("value, shown", [("NaN", "NaN"), ("nan", "NaN"), ("-Inf", "-Inf")])
def test_fuzz_found_a_nan_global_info_field_the_processors_use_is_located(tmp_path, capsys, value, shown):
    model, main_file = _fixture_with(tmp_path, "modules", "msf_modules.m",
                                     "global_info.pressed = 0;", f"global_info.pressed = {value};")
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{main_file}:7:1: error: global_info.pressed starts as {shown}, which pnc's int and "
                          "fixed-point values cannot hold"), err


def _checked_folders_main(tmp_path, capsys, old: str, new: str) -> tuple[Path, str]:
    """`pnc check` (it must refuse) of the oracle's `folders` model with its main file's first `old`
    made `new`: (the main file, stderr)."""
    import shutil

    model = tmp_path / "folders"
    shutil.copytree(REPO / "tests" / "data" / "gpensim" / "folders", model)
    main_file = next(p for p in model.glob("*.m") if "pnstruct(" in p.read_text())
    main_file.write_text(main_file.read_text().replace(old, new, 1))
    assert main(["check", str(model)]) == 2
    return main_file, capsys.readouterr().err


def test_fuzz_found_pnstruct_named_bare_makes_the_main_file(tmp_path, capsys):
    """`pns = pnstruct` calls pnstruct with no arguments, as MATLAB does: the file is the main file (it was
    not, and the folder was rejected with no line: no DEF file and no main file)."""
    main_file, err = _checked_folders_main(tmp_path, capsys, "pnstruct(", "pnstruct\n(")
    assert err.startswith(f"{main_file}:"), err


def test_fuzz_found_a_main_file_naming_pnstruct_bare_with_a_syntax_error_is_located(tmp_path, capsys):
    main_file, err = _checked_folders_main(tmp_path, capsys, "pnstruct({'source_pdf', 'sink_pdf', 'relay_pdf'})",
                                           ",({'source_pdf', 'sink_pdf' pnstruct 'relay_pdf'})")
    assert err.startswith(f"{main_file}:7:"), err


@pytest.mark.parametrize("value", ["1e-300", "0.0000001"])
def test_fuzz_found_a_global_info_value_pnc_cannot_hold_is_located_at_its_assignment(tmp_path, capsys, value):
    """The variables and constants made of global_info fields had no line (`<global_info>`)."""
    model, main_file = _fixture_with(tmp_path, "processors", "msf_processors.m",
                                     "global_info.heat = 0.5;", f"global_info.heat = {value};")
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{main_file}:10:") and "decimals" in err, err


def test_fuzz_found_several_main_files_is_located_at_a_pnstruct(tmp_path, capsys):
    model, _, _ = _layout(tmp_path)
    (model / "net_pdf.m").write_text(GPENSIM_DEF)
    (model / "main.m").write_text(GPENSIM_MAIN % "")
    (model / "other.m").write_text("x = 1;\npns = pnstruct('net_pdf');\n")
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err
    assert err.startswith((f"{model / 'main.m'}:3:7: error: ", f"{model / 'other.m'}:2:7: error: ")), err
    assert "holds several main simulation files" in err


@pytest.mark.parametrize("call", ["tokenAnyColor('pOut', {'x'})", "tokenAnyColor('pOut', 'x', {'x'})",
                                  "tokenAnyColor('pOut', [1 2], {'x'})"])
def test_fuzz_found_a_colour_selector_given_a_cell_for_its_count_is_a_located_warning(tmp_path, capsys, call):
    model, pre = _fixture_with(tmp_path, "colour_copy", "tAnyX_pre.m", "tokenAnyColor('pOut', 1, {'x'})", call)
    status = main(["check", str(model)])
    err = capsys.readouterr().err
    assert status in (0, 2) and "internal error" not in err, err
    assert f"{pre}:2:" in err and "pnc translates a selection of one token" in err, err


def test_fuzz_found_a_processor_helper_that_calls_itself_is_a_located_warning(tmp_path, capsys):
    """A helper called by its own name ran the translation into Python's recursion limit."""
    model, pre = _fixture_with(tmp_path, "colour_copy", "tMove_pre.m", "colors = get_color('pQ', tokenId);",
                               "colors = helper('pQ', tokenId);")
    pre.write_text(pre.read_text() + "\nfunction c = helper(p, t)\nc = helper(p, t);\n")
    status = main(["check", str(model)])
    err = capsys.readouterr().err
    assert status in (0, 2) and "internal error" not in err, err
    assert f"{pre}:" in err and "helper functions call each other deeper than 16 levels" in err, err


@pytest.mark.parametrize("statement", ["addpath('" + "[" * 300 + "');", "addpath(genpath('" + "x" * 1000 + "'));",
                                       "addpath(['a', char(0), 'b']);"])
def test_fuzz_found_a_folder_name_the_system_cannot_take_is_no_folder(tmp_path, capsys, statement):
    """addpath of a 300-character name raised OSError (File name too long) from Path.is_dir."""
    model, status, err = _check_main_with(tmp_path, capsys, statement)
    assert status in (0, 2) and "internal error" not in err and "Traceback" not in err, err
    assert f"{model / 'main.m'}:2:" in err, err


def test_fuzz_found_a_folder_whose_only_script_does_not_parse_gets_its_syntax_error(tmp_path, capsys):
    main_file, err = _checked_folders_main(tmp_path, capsys, "pnstruct({", "pnstructclc{")
    assert err.startswith(f"{main_file}:7:"), err


@pytest.mark.parametrize("call", ["pns ({", "pns =({"])
def test_fuzz_found_a_folder_whose_script_lost_its_pnstruct_is_located_at_the_script(tmp_path, capsys, call):
    """Its DEF files sit in sub-folders the main file adds: with no pnstruct call, the folder had neither,
    and the error named only the folder (no line)."""
    main_file, err = _checked_folders_main(tmp_path, capsys, "pns = pnstruct({", call)
    assert err.startswith(f"{main_file}:1:1: error: no GPenSIM DEF file") and "calls no pnstruct" in err, err


@pytest.mark.parametrize("cap", ["NaN", "nan", "-inf", "2.5"])
def test_fuzz_found_a_nan_max_cap_of_a_resource_is_a_located_warning(tmp_path, capsys, cap):
    """`dyn.re = {'R', 1, NaN}` reached int(NaN): a safety net's error with no line."""
    model, _ = _fixture_with(tmp_path, "resource_max_cap", "msf_max_cap.m",
                             "dyn.re = {'R', 1, 2};", f"dyn.re = {{'R', 1, {cap}}};")
    assert main(["check", str(model)]) == 0
    err = capsys.readouterr().err
    assert "internal error" not in err and ":0:" not in err and "cannot use a number" not in err, err
