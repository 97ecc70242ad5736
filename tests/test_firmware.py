"""The humanoid controller as Cortex-M3 firmware under QEMU.

The firmware (firmware/main.c + the committed generated/humanoid.h) pushes
the figure-5 commands and prints its trace by semihosting.  Its trace must be
byte-identical to the same main.c built for the host, to the generated host
trace program (generated/humanoid_trace.c) and to `pnc simulate`.

Needs arm-none-eabi-gcc, qemu-system-arm, gcc and make.  Without them these
tests skip locally with the reason, and FAIL under CI=true (.ci/run installs
the tools), so a CI machine can never pass them by not running them.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.backends.targets import target
import tools as tools_needed

REPO = Path(__file__).resolve().parents[1]
FIRMWARE = REPO / "firmware"
GENERATED = REPO / "generated"
MODEL = REPO / "models" / "humanoid"
COMMANDS = MODEL / "commands" / "figure5.csv"
UNTIL = "440"
CORTEX_M3 = target("cortex-m3")
CROSS_TOOLS = (*CORTEX_M3.tools, "make")
HOST_TOOLS = ("gcc", "make")
QEMU_TIMEOUT = 60
# Sanity limits for the controller object: half the LM3S6965's 256 KiB of
# flash (the humanoid's 231 transitions take about 60 KB at -Os), and no RAM
# of its own beyond a little constant data, since the state is the caller's.
FLASH_LIMIT = CORTEX_M3.flash // 2
RAM_LIMIT = 4 * 1024


def require_tools(*tools: str) -> None:
    """Skip (locally) or fail (CI=true) when a tool is not on PATH."""
    tools_needed.require_tools(*tools, hint="Debian: gcc make gcc-arm-none-eabi libnewlib-arm-none-eabi "
                               "qemu-system-arm; .ci/run installs them")


def run(command: list, timeout: float = 120, **kwargs) -> subprocess.CompletedProcess:
    """Run a command; on failure show its output in the test report."""
    # No stdin: QEMU's stdio chardev must never wait on (or grab) a terminal.
    result = subprocess.run([str(part) for part in command], capture_output=True, text=True,
                            timeout=timeout, stdin=subprocess.DEVNULL, **kwargs)
    assert result.returncode == 0, (
        f"{' '.join(map(str, command))} exited {result.returncode}\n"
        f"stdout:\n{result.stdout[-3000:]}\nstderr:\n{result.stderr[-3000:]}")
    return result


def make(directory: Path, build: Path, *targets: str, timeout: float = 180,
         **variables: str) -> subprocess.CompletedProcess:
    assigns = [f"{key}={value}" for key, value in {"BUILD": build, "GEN": GENERATED,
                                                   "PYTHON": sys.executable, **variables}.items()]
    return run(["make", "-s", "-C", directory, *assigns, *targets], timeout=timeout)


def simulator_trace() -> str:
    return run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", COMMANDS,
                "--until", UNTIL], cwd=REPO).stdout


def compile_generated_trace_program(directory: Path) -> Path:
    executable = directory / "humanoid_trace"
    run(["gcc", "-std=c99", "-O2", "-I", GENERATED, GENERATED / "humanoid_trace.c", "-o", executable])
    return executable


def command_place_argument() -> str:
    from pnc.frontend.load import load
    from pnc.model.interface import command_place

    return command_place(load(MODEL).model)


@pytest.fixture(scope="module")
def firmware_build(tmp_path_factory) -> Path:
    """firmware/ built once for both targets, in a scratch directory."""
    require_tools(*CROSS_TOOLS, *HOST_TOOLS)
    build = tmp_path_factory.mktemp("firmware")
    make(FIRMWARE, build, "cortex-m", "host")
    return build


def test_firmware_trace_under_qemu_equals_host_and_simulator(firmware_build, tmp_path):
    qemu = make(FIRMWARE, firmware_build, "run", timeout=QEMU_TIMEOUT + 10).stdout
    host = run([firmware_build / "host" / "fw"]).stdout
    reference = simulator_trace()
    generated_trace = compile_generated_trace_program(tmp_path)
    generated = run([generated_trace, UNTIL, command_place_argument(), COMMANDS]).stdout

    # The run really moved the robot (so equality is not of two empty traces).
    assert "HN.gamma=5.000" in reference and "TR.beta=-40.000" in reference
    assert re.search(r"^\d+\.000 end (stop|quiescent)$", reference, re.MULTILINE), reference[-500:]
    assert qemu == reference
    assert host == reference
    assert generated == reference


# Several links at once, a remainder step (20.25 is not a multiple of 0.5),
# a clamped target, steps run back to back, two overlapping commands for one
# axis, a start time between ticks of the step grid: exercises the header's
# 64-bit fixed-point arithmetic and warnings on the 32-bit core.
BUSY_SCRIPT = """\
# every kind of command the model handles, on several links at once
module,axis,action,degrees,start_at,duration
LA,alpha,add,20.25,0,30
RA,beta,goto,-200,5,20
LL,gamma,add,10,10,1
LL,gamma,add,-5,10,10
TR,gamma,goto,15,0,15
RL,gamma,goto,-12.5,50,25
HN,beta,add,3,100,6
RT,alpha,goto,-7.5,20.125,3.3
"""


def test_firmware_trace_equals_simulator_for_a_busy_script(tmp_path):
    require_tools(*CROSS_TOOLS)
    script = tmp_path / "busy.csv"
    script.write_text(BUSY_SCRIPT)
    until = "200"
    qemu = make(FIRMWARE, tmp_path, "run", COMMANDS=str(script), UNTIL=until,
                timeout=QEMU_TIMEOUT + 120).stdout
    reference = run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", script,
                     "--until", until], cwd=REPO).stdout
    assert " warn " in reference and "clamped" in reference
    assert len(reference.splitlines()) > 1000
    assert qemu == reference


# Command times past the old cap of start_at (10^6 TU, 11.6 days at 1 ms a tick) and past the wrap of a 32-bit
# tick count (2^32 ticks = 4 294 967.296 TU): a chain of commands for one axis, each taken when the one before
# ends, within 24.8 days of its time (the horizon of a time in a token, docs/language.md); the fourth moves
# across the wrap, the fifth's start is past it (its low 32 bits wrapped).  The loop skips idle stretches
# (humanoid_next_event), so five million TU are a few hundred calls.
WRAP_SCRIPT = """\
module,axis,action,degrees,start_at,duration
HN,gamma,add,1,0,100000
HN,gamma,add,1,2000000,100000
HN,gamma,add,1,4000000,100000
HN,gamma,add,2,4294966,2
HN,gamma,goto,0,5000000,10
"""
WRAP_UNTIL = "5000100"


def wrap_reference(script: Path) -> str:
    """The reference simulator's trace of WRAP_SCRIPT; the generated Python controller's is the same."""
    reference = run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", script,
                     "--until", WRAP_UNTIL], cwd=REPO).stdout
    python = run([sys.executable, GENERATED / "humanoid.py", "--commands", script, "--until", WRAP_UNTIL]).stdout
    assert python == reference
    assert "4294967.500 complete tHNg+ HN.gamma=4.500" in reference  # a step after the wrap (4 294 967.296)
    assert "5000000.000 start tHNg-Pause" in reference and "5000010.000 end quiescent" in reference
    return reference


def test_command_times_past_the_old_cap_and_a_32_bit_wrap(tmp_path):
    require_tools(*CROSS_TOOLS, *HOST_TOOLS)
    script = tmp_path / "wrap.csv"
    script.write_text(WRAP_SCRIPT)
    reference = wrap_reference(script)
    qemu = make(FIRMWARE, tmp_path, "run", COMMANDS=str(script), UNTIL=WRAP_UNTIL,
                timeout=QEMU_TIMEOUT + 60).stdout
    host = make(FIRMWARE, tmp_path, "run-host", COMMANDS=str(script), UNTIL=WRAP_UNTIL).stdout
    generated = run([compile_generated_trace_program(tmp_path), WRAP_UNTIL, command_place_argument(),
                     script]).stdout
    assert qemu == reference
    assert host == reference
    assert generated == reference


def test_firmware_refuses_what_the_queue_has_no_room_for_like_the_simulator(tmp_path):
    """More commands than the command queue holds: the surplus is refused, on
    the target as in pnc simulate, and the run goes on with the others.  Same
    trace; pnc simulate warns, the firmware exits with status 2."""
    require_tools(*CROSS_TOOLS)
    script = tmp_path / "too_many.csv"
    script.write_text("module,axis,action,degrees,start_at,duration\n"
                      + "".join(f"HN,gamma,add,0.5,{i},1\n" for i in range(1, 71)))
    make(FIRMWARE, tmp_path, "cortex-m", COMMANDS=str(script))
    qemu = subprocess.run(["make", "-s", "-C", FIRMWARE, f"BUILD={tmp_path}", f"GEN={GENERATED}",
                           f"PYTHON={sys.executable}", f"COMMANDS={script}", "run"],
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=QEMU_TIMEOUT + 10)
    simulator = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", script,
                                "--until", UNTIL], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert "warning: pCommandsBuffer was full: 6 of the 70 tokens pushed into it refused" in simulator.stderr
    assert "end error" not in simulator.stdout and simulator.returncode == 0
    assert qemu.stdout == simulator.stdout
    assert qemu.returncode != 0 and "Error 2" in qemu.stderr


def test_the_inbox_survives_random_interrupts(tmp_path):
    """firmware/inbox_stress.c on the Cortex-M3: 10 000 posts from SysTick at random intervals while the main
    loop ticks and checks the queues after every tick (a push straight from the interrupt fails that check).
    Every post is taken or refused with a status, both refusals happen, and every command taken is
    consumed once."""
    require_tools(*CROSS_TOOLS)
    output = make(FIRMWARE, tmp_path, "run-stress", timeout=QEMU_TIMEOUT + 60).stdout
    assert output.endswith("ok\n"), output
    counts = {key: int(value) for key, value in re.findall(r"(\w+)=(\d+)", output)}
    assert counts["posted"] == 10000
    assert counts["taken"] + counts["refused_full"] + counts["refused_range"] == 10000
    assert counts["refused_full"] > 0 and counts["refused_range"] > 0 and counts["taken"] > 1000
    assert counts["consumed"] == counts["taken"]


def test_controller_footprint(firmware_build, capsys):
    """`arm-none-eabi-size` of the controller object alone (firmware/controller.c
    holds nothing but the header's implementation)."""
    text, data, bss = section_sizes(make(FIRMWARE, firmware_build, "size").stdout)
    # The whole firmware: its .bss is mostly the (static) controller state.
    fw_text, fw_data, fw_bss = section_sizes(
        run([CORTEX_M3.size, firmware_build / "cortex-m" / "fw.elf"]).stdout)
    with capsys.disabled():
        print(f"\ncontroller object (Cortex-M3, -Os): flash {text + data} B (text {text} + data {data}), "
              f"RAM {data + bss} B (data {data} + bss {bss}); "
              f"whole firmware: flash {fw_text + fw_data} B, RAM {fw_data + fw_bss} B incl. the state")
    assert 0 < text + data < FLASH_LIMIT
    assert data + bss < RAM_LIMIT


def test_firmware_links_no_c_library(firmware_build):
    """Bare metal: no newlib, no heap, no stdio in the image; only libgcc's
    64-bit division helpers besides our own code."""
    symbols = run([CORTEX_M3.nm, firmware_build / "cortex-m" / "fw.elf"]).stdout
    defined = {line.split()[-1] for line in symbols.splitlines() if len(line.split()) == 3}
    assert {"reset_handler", "main", "humanoid_tick", "semihost_write0"} <= defined
    assert not defined & {"malloc", "free", "_sbrk", "printf", "puts", "_write", "_exit", "__libc_init_array"}


# The stack the linker script keeps free (lm3s6965.ld, __stack_size), and
# what is left of it for what the call graph cannot size: libgcc's division
# helpers and the caller's callbacks.
STACK_RESERVE = 8 * 1024
UNSIZED_ALLOWANCE = 1024


def test_controller_stack_is_bounded_and_has_no_recursion(firmware_build, capsys):
    output = make(FIRMWARE, firmware_build, "stack").stdout
    depths = {m.group(1): int(m.group(2))
              for m in re.finditer(r"^(\w+): worst-case stack (\d+) bytes, no recursion", output, re.MULTILINE)}
    with capsys.disabled():
        print("\n" + output.strip())
    assert set(depths) == {"humanoid_tick", "humanoid_run_until", "humanoid_finish", "humanoid_push_pCommandsBuffer"}
    assert 0 < depths["humanoid_tick"] <= STACK_RESERVE - UNSIZED_ALLOWANCE
    assert 0 < depths["humanoid_run_until"] <= STACK_RESERVE - UNSIZED_ALLOWANCE


def test_stack_usage_reports_recursion(tmp_path):
    """The no-recursion verdict can fail: a two-function cycle is an error."""
    graph = tmp_path / "cycle.ci"
    graph.write_text("\n".join([
        'node: { title: "x.c:ping" label: "ping\\nx.c:1:1\\n16 bytes (static)" }',
        'node: { title: "x.c:pong" label: "pong\\nx.c:2:1\\n8 bytes (static)" }',
        'edge: { sourcename: "x.c:ping" targetname: "x.c:pong" }',
        'edge: { sourcename: "x.c:pong" targetname: "x.c:ping" }',
    ]) + "\n")
    result = subprocess.run([sys.executable, FIRMWARE / "stack_usage.py", graph, "ping"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert "recursion: ping calls itself through ping -> pong" in result.stderr


def section_sizes(size_output: str) -> tuple[int, int, int]:
    """text, data, bss from `arm-none-eabi-size` (Berkeley format)."""
    text, data, bss = (int(n) for n in size_output.splitlines()[1].split()[:3])
    return text, data, bss


PROBE_EXIT = r"""
#include "console.h"
int main(void) { console_write("bytes: a\nb\r\n\t"); return 3; }
"""
PROBE_FAULT = "int main(void) { __builtin_trap(); }\n"


@pytest.mark.parametrize("name, source, status, output", [
    ("probe_exit", PROBE_EXIT, 3, "bytes: a\nb\r\n\t"),
    ("probe_fault", PROBE_FAULT, 70, "firmware: fault"),
])
def test_qemu_reports_exit_status_and_exact_bytes(tmp_path, name, source, status, output):
    """The harness cannot pass by accident: main's return value becomes
    QEMU's exit status, a fault ends the run with status 70 and a message,
    and semihosting output arrives byte for byte."""
    require_tools(*CROSS_TOOLS)
    sources = tmp_path / "src"
    sources.mkdir()
    (sources / f"{name}.c").write_text(source)
    elf = tmp_path / "cortex-m" / f"{name}.elf"
    make(FIRMWARE, tmp_path, str(elf), SOURCES=str(sources))
    qemu = subprocess.run(["make", "-s", "-C", FIRMWARE, f"BUILD={tmp_path}", f"SOURCES={sources}",
                           "run", f"ELF={elf}"], capture_output=True, stdin=subprocess.DEVNULL,
                          timeout=QEMU_TIMEOUT + 10)
    assert qemu.returncode != 0
    assert f"Error {status}" in qemu.stderr.decode()
    assert qemu.stdout.decode().startswith(output)


def test_a_missing_tool_fails_under_ci_and_skips_locally(monkeypatch):
    """The policy every test here relies on: CI=true turns a skip into a failure."""
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true but no-such-tool-pnc not installed"):
        require_tools("no-such-tool-pnc")
    monkeypatch.delenv("CI")
    with pytest.raises(pytest.skip.Exception, match="no-such-tool-pnc not installed"):
        require_tools("no-such-tool-pnc")


def test_csv2c_reports_a_bad_command_at_its_line_and_writes_nothing(tmp_path):
    """csv2c reads the CSV with pnc's own token reader: the same located
    error as `pnc simulate --commands`, exit status 2, no output file."""
    script = tmp_path / "bad.csv"
    script.write_text("module,axis,action,degrees,start_at,duration\nHM,gamma,add,5,0,60\n")
    output = tmp_path / "commands.inc"
    result = subprocess.run([sys.executable, FIRMWARE / "csv2c.py", MODEL, script, "--until", UNTIL,
                             "-o", output], capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert f"{script}:2:1: error: 'HM' is not a member of Link" in result.stderr
    assert "Traceback" not in result.stderr
    assert not output.exists()


def test_csv2c_writes_one_initialiser_per_command(tmp_path):
    output = tmp_path / "commands.inc"
    run([sys.executable, FIRMWARE / "csv2c.py", MODEL, COMMANDS, "--until", "60.5", "-o", output])
    text = output.read_text()
    assert "#define RUN_UNTIL_TICKS INT64_C(60500)" in text
    assert "#define COMMAND_COUNT 4" in text
    rows = [line for line in text.splitlines() if line.startswith("    {HUMANOID_Link_")]
    assert len(rows) == 4
    assert rows[1].startswith("    {HUMANOID_Link_TR, HUMANOID_Axis_beta,") \
        and re.search(r"-\s*INT64_C\(40000\)|INT64_C\(-40000\)", rows[1])
