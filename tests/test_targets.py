"""pnc.backends.targets: the one registry of MCU targets, and the makefile
variables firmware/ reads from it (firmware/targets.mk)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pnc.backends import footprint
from pnc.backends.targets import TARGETS, makefile, target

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
    with pytest.raises(KeyError, match="no target 'rp2040'; the targets are cortex-m3, atmega328p"):
        target("rp2040")
