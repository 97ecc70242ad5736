"""pnc.backends.targets: the one registry of MCU targets, and the makefile
variables firmware/ reads from it (firmware/targets.mk)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pnc.backends import footprint
from pnc.backends.targets import TARGETS, Target, makefile, target

FIRMWARE = Path(__file__).resolve().parents[1] / "firmware"


def test_the_committed_targets_mk_is_the_registrys():
    committed = (FIRMWARE / "targets.mk").read_text(encoding="utf-8")
    assert committed == makefile(), "run: python -m pnc.backends.targets --mk > firmware/targets.mk"


def test_the_makefiles_read_only_variables_the_registry_writes():
    written = set(re.findall(r"^(\w+) [?:]=", makefile(), re.MULTILINE))
    prefixes = tuple(f"{t.make_prefix}_" for t in TARGETS)
    for mk in sorted(FIRMWARE.glob("*.mk")) + [FIRMWARE / "Makefile"]:
        read = {name for name in re.findall(r"\$\((\w+)\)", mk.read_text(encoding="utf-8"))
                if name.startswith(prefixes)}
        assert sorted(read - written) == [], mk.name


def test_the_linker_script_and_the_registry_agree_on_the_cortex_m3s_memory():
    script = (FIRMWARE / "lm3s6965.ld").read_text(encoding="utf-8")
    lengths = {name: int(k) * 1024 for name, k in re.findall(r"^\s*(FLASH|SRAM)\s.*LENGTH = (\d+)K", script, re.M)}
    cortex = target("cortex-m3")
    assert lengths == {"FLASH": cortex.flash, "SRAM": cortex.ram}


def test_every_target_is_named_once_and_the_footprint_measures_each():
    assert len({t.name for t in TARGETS}) == len({t.make_prefix for t in TARGETS}) == len(TARGETS)
    assert footprint.TARGETS is TARGETS
    names = ", ".join(t.name for t in TARGETS)  # a new entry must not break this test (walk-through 2)
    with pytest.raises(KeyError, match=re.escape(f"no target 'pdp-11'; the targets are {names}")):
        target("pdp-11")


def test_a_target_nothing_emulates_is_built_and_measured_only():
    """An RP2040 or an ESP32 has no emulator in the registry: its make variables leave the emulator out."""
    pico = Target("rp2040", "RP2040", "arm-none-eabi-gcc", "arm-none-eabi-size", "arm-none-eabi-nm",
                  ("-mcpu=cortex-m0plus", "-mthumb", "-Os"), (), flash=2 << 20, ram=264 << 10,
                  cpu_hz=125_000_000, board="pico")
    written = re.findall(r"^(RP2040_\w+) [?:]= (.*)$", makefile((pico,)), re.MULTILINE)
    assert written == [("RP2040_NAME", "rp2040"), ("RP2040_CC", "arm-none-eabi-gcc"), ("RP2040_SIZE", "arm-none-eabi-size"),
                       ("RP2040_NM", "arm-none-eabi-nm"), ("RP2040_FLAGS", "-mcpu=cortex-m0plus -mthumb -Os"),
                       ("RP2040_BOARD", "pico"), ("RP2040_CPU_HZ", "125000000"), ("RP2040_FLASH", "2097152"),
                       ("RP2040_RAM", "270336"), ("RP2040_RAM_START", "0x0")]
    assert pico.tools == ("arm-none-eabi-gcc", "arm-none-eabi-size", "arm-none-eabi-nm")
