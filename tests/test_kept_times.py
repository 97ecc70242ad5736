"""The times the C state keeps (docs/firmware.md, "Times in the state"): completions and wake-ups in
32 bits after the clock's epoch (<N>_TIME_BITS 32) or as 64-bit ticks, with the same trace as the
reference simulator, where the clock runs past 2^31 and 2^32 ticks, a wake-up lies beyond 2^31 - 1
ticks (brought forward, no event), a dead controller's clock jumps ahead, and a firing time that 32
bits cannot keep ends the run with its status."""

from __future__ import annotations

import pytest

from pnc.frontend.load import load_text
from pnc.pipeline import render_files
from randomnets import batch_driver, compile_c, have_gcc, reference_trace, run_program
from tools import require

#: 2^31 ticks is 2 147 483.648 TU at precision 3: the clock crosses two epochs, a wake-up is due
#: 2 200 000 TU after the clock (beyond 2^31 - 1 ticks), and pIn's token arrives after 5.5e9 ticks
#: of a dead controller
LONG_RUN = """
module m {
    places pA, pB, pG, pIn, pDone;
    transitions tA, tB, tG, tIn;
    arcs { pA -> tA -> pB; pB -> tB -> pA; pG -> tG -> pDone; pIn -> tIn; }
    ports in pIn;
}
logic tG { guard now >= 2200000.125; }
dynamics { m0 = { pA: 1, pG: 1 }; ft = { tA: 1000000.5, tB: 600000, tG: 1, tIn: 1500000 }; stop_at = 9000000; }
"""

#: a firing time of 2 147 483.648 TU is 2^31 ticks: beyond what a 32-bit kept completion holds
LONG_FIRING = """
module m { places pA, pB; transitions tShort, tLong; arcs { pA -> tShort -> pB; pB -> tLong; } }
dynamics { m0 = { pA: 1 }; ft = { tShort: 1, tLong: 2147483.648 }; stop_at = 5000000; }
"""

ARRIVALS = {"LONG_RUN": [(5_500_000_000, "pIn", 1)], "LONG_FIRING": []}


def _programs(tmp_path, sources: dict[str, str]):
    """Each model's header, and the trace driver built with each way of keeping times, run_until and
    a tickless tick loop of one unit of work per call."""
    require("gcc", have_gcc())
    models = {}
    for base, source in sources.items():
        model = load_text(source).model
        for name, content in render_files(model, base).items():
            (tmp_path / name).write_text(content, encoding="utf-8")
        models[base] = model
    bases = list(sources)
    index = {base: {p.name: i for i, p in enumerate(models[base].places)} for base in bases}
    arrivals = {base: [(tick, index[base][place], count) for tick, place, count in ARRIVALS[base.upper()]]
                for base in bases}
    programs = {}
    for bits in (32, 64):
        for kind, work in (("run_until", None), ("tick", 1)):
            driver = tmp_path / f"driver_{kind}_{bits}.c"
            driver.write_text(batch_driver(bases, arrivals, tick_work=work), encoding="utf-8")
            programs[bits, kind] = tmp_path / f"driver_{kind}_{bits}"
            compile_c([driver], programs[bits, kind],
                      ["-I", str(tmp_path), *(f"-D{base.upper()}_TIME_BITS={bits}" for base in bases)])
    return models, programs


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    return _programs(tmp_path_factory.mktemp("kept"), {"long_run": LONG_RUN, "long_firing": LONG_FIRING})


@pytest.mark.parametrize("bits", [32, 64])
@pytest.mark.parametrize("kind", ["run_until", "tick"])
def test_times_past_2_to_the_31_keep_the_reference_trace(built, bits, kind):
    models, programs = built
    model = models["long_run"]
    expected = reference_trace(model, arrivals=ARRIVALS["LONG_RUN"])
    assert "2200000.125 start tG" in expected and "5500000.000 start tIn" in expected
    assert run_program([str(programs[bits, kind]), "0", str(model.dynamics.stop_at)]) == expected


def test_the_generator_proves_short_firing_times_and_says_so(tmp_path):
    files = render_files(load_text(LONG_RUN).model, "brief")
    assert "Default 32: the intervals prove every firing time" in files["brief.h"]
    assert "#define PNC_LONG_FT 0" in files["brief.h"]  # no check of the firing time compiled in
    files = render_files(load_text(LONG_FIRING).model, "lengthy")
    assert "#define PNC_LONG_FT 1" in files["lengthy.h"]
    assert "#if defined(__AVR_ATmega328P__) || defined(__AVR_ATmega2560__)" in files["lengthy.h"]


@pytest.mark.parametrize("kind", ["run_until", "tick"])
def test_a_firing_time_32_bits_cannot_keep_is_the_runs_error(built, kind):
    models, programs = built
    model = models["long_firing"]
    until = str(model.dynamics.stop_at)
    expected = reference_trace(model)
    assert "1.000 start tLong" in expected
    assert run_program([str(programs[64, kind]), "1", until]) == expected
    kept32 = run_program([str(programs[32, kind]), "1", until]).splitlines()
    assert kept32[:2] == expected.splitlines()[:2]  # up to the start whose completion cannot be kept
    assert kept32[2] == "1.000 end error: firing time beyond 2^31 - 1 ticks (TIME_BITS 32) in tLong"


def test_tick_returns_the_status_of_a_firing_time_too_long(tmp_path):
    require("gcc", have_gcc())
    for name, content in render_files(load_text(LONG_FIRING).model, "lf").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    main = tmp_path / "main.c"
    main.write_text("""#include <stdio.h>
#define LF_TIME_BITS 32
#define LF_IMPLEMENTATION
#include "lf.h"
int main(void) {
    static lf_state s;
    int64_t now;
    int result = 0;
    lf_init(&s);
    for (now = 1; now <= 2000 && result >= 0; now++) {
        result = lf_tick(&s, now);
    }
    printf("%d %d %lld\\n", result, lf_error(&s), (long long)lf_tick(&s, now + 1));
    return 0;
}
""", encoding="utf-8")
    compile_c([main], tmp_path / "main", ["-I", str(tmp_path)])
    assert run_program([str(tmp_path / "main")]) == "-17 -17 -17\n"  # LF_ERR_LONG_FT, and every call after it
