"""Events per second: reference simulator vs generated Python vs compiled C (gcc -O2), trace on and off.

    python bench/controller.py [--repeat-c N] [--before REV] [--only-waiting]

Two workloads: the humanoid with the figure-5 commands (until 440 TU), and a
large random P/T net (300 places, 300 transitions, priorities, inhibitors,
firing times).  An event is one trace line of kind start/complete.  Each
back end produces its full trace (the C one through the emit callback, into
a counter); the three traces are checked to be equal before timing counts.

Then the generated Python humanoid with N commands waiting in pCommandsBuffer (for the head, whose
link buffer is full) while a command for the torso is dispatched past them once per TU: the time of
one such dispatch, the committed generated/humanoid.py against REV's (default main), side by side.
"""

from __future__ import annotations

import argparse
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "tests"))

from pnc.backends.c import c_token_spelling  # noqa: E402
from pnc.model import Arc, Dynamics, Model, Place, Transition  # noqa: E402
from pnc.model.arcs import ArcKind  # noqa: E402
from pnc.pipeline import lowered, reference_simulate, render_files  # noqa: E402
from pnc.simulation.run import format_trace  # noqa: E402
from randomnets import load_python_controller, python_trace  # noqa: E402


def large_random_net(seed: int = 7, size: int = 300) -> Model:
    """A ring of `size` places with shared resources (semaphores) and
    inhibitors: tokens are conserved, so it is bounded, and it stays busy."""
    rng = random.Random(seed)
    resources = 10
    places = tuple(Place(f"p{i}") for i in range(size)) + tuple(Place(f"r{k}") for k in range(resources))
    transitions = tuple(Transition(f"t{i}") for i in range(size))
    arcs = []
    for i in range(size):
        arcs.append(Arc(f"p{i}", f"t{i}"))
        arcs.append(Arc(f"t{i}", f"p{(i + 1) % size}"))
        if rng.random() < 0.3:  # a shared resource (semaphore of 2): taken at start, given back at completion
            k = rng.randrange(resources)
            arcs.append(Arc(f"r{k}", f"t{i}"))
            arcs.append(Arc(f"t{i}", f"r{k}"))
        if rng.random() < 0.2:
            arcs.append(Arc(f"p{rng.randrange(size)}", f"t{i}", rng.randint(6, 9), kind=ArcKind.INHIBITOR))
    m0 = tuple((f"p{i}", rng.randint(1, 3)) for i in range(0, size, 3)) + tuple((f"r{k}", 2) for k in range(resources))
    firing = tuple((f"t{i}", rng.randint(1, 8) * 125) for i in range(size))
    priorities = tuple((f"t{i}", rng.randint(0, 3)) for i in range(size) if rng.random() < 0.3)
    return Model(name="bignet", modules=(), places=places, transitions=transitions, arcs=tuple(arcs),
                 dynamics=Dynamics(m0=m0, firing_times=firing, default_firing_time=1000, priorities=priorities,
                                   stop_at=200_000))


def humanoid():
    from pnc.frontend.load import load
    from pnc.model.interface import command_place
    from pnc.frontend.tokens import read_tokens_csv

    path = REPO / "models" / "humanoid"
    model = load(str(path)).model
    place = command_place(model)
    tokens = read_tokens_csv(model, place, path / "commands" / "figure5.csv")
    return model, 440_000, {place: tokens}


def count_events(trace: str) -> int:
    return sum(1 for line in trace.splitlines() if " start " in line or " complete " in line)


def time_reference(model, until, tokens):
    from pnc.pipeline import limits

    limits(model)  # the analyser's bounds, cached: the generated code has them built in
    start = time.perf_counter()
    trace = format_trace(model, reference_simulate(model, until=until, tokens=tokens))
    return trace, time.perf_counter() - start


def time_python(model, until, tokens, directory: Path):
    (directory / "ctl.py").write_text(render_files(model, "ctl")["ctl.py"], encoding="utf-8")
    module = load_python_controller(directory / "ctl.py")
    raw = _raw_pushes(model, tokens)
    start = time.perf_counter()
    trace = python_trace(module, until, raw)
    return trace, time.perf_counter() - start


def _raw_pushes(model, tokens):
    from pnc.ir.lower import raw_token

    enums = {(e.name, m): i for e in model.enums for i, m in enumerate(e.members)}
    return [(place, raw_token(enums, t)) for place, values in tokens.items() for t in values]


C_BENCH = """#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#define CTL_IMPLEMENTATION
#include "ctl.h"

static unsigned long bytes = 0;
static FILE *out = NULL;
static void emit(void *ctx, const char *text, uint32_t length) { (void)ctx; bytes += length; if (out) fwrite(text, 1, length, out); }

int main(int argc, char **argv) {
    static ctl_state s;
    int r, repeat = atoi(argv[1]);
    int64_t until = (int64_t)atoll(argv[2]);
    clock_t start;
    for (r = 0; r <= repeat; r++) {
        out = (r == 0) ? stdout : NULL;   /* run 0 prints the trace; the timed runs only count lines */
        if (r == 1) start = clock();
        ctl_init(&s);
#if PNC_TRACE
        ctl_set_trace(&s, emit, NULL);
#endif
%PUSHES%
        (void)ctl_run_until(&s, until);
#if PNC_TRACE
        ctl_finish(&s, until);
#endif
    }
    fprintf(stderr, "%.6f\\n", (double)(clock() - start) / CLOCKS_PER_SEC / repeat);
    return 0;
}
"""


def time_c(model, until, tokens, directory: Path, repeat: int):
    for name, content in render_files(model, "ctl").items():
        (directory / name).write_text(content, encoding="utf-8")
    pushes = []
    for place, values in tokens.items():
        spelling = c_token_spelling(lowered(model, "ctl"), place)
        for k, token in enumerate(values):
            pushes.append(f"        {{ static const {spelling.record_type} t{k} = {spelling.initialiser(token)}; "
                          f"(void){spelling.push_function}(&s, &t{k}); }}")
    source = directory / "bench.c"
    source.write_text(C_BENCH.replace("%PUSHES%", "\n".join(pushes)), encoding="utf-8")
    runs = []
    for options in ([], ["-DPNC_TRACE=0", "-DPNC_CALLBACKS=0"]):  # trace on (its text is checked), then off
        program = directory / "bench"
        subprocess.run(["gcc", "-std=c99", "-O2", "-Wno-maybe-uninitialized", *options, "-o", str(program),
                        str(source)], check=True, capture_output=True)
        runs.append(subprocess.run([str(program), str(repeat), str(until)], capture_output=True, text=True,
                                   check=True))
    traced, lean = runs
    return traced.stdout, float(traced.stderr.strip()), float(lean.stderr.strip())


WAITING = (0, 8, 16, 32, 48)
HN, TR, ALPHA, BETA, ADD, GOTO = 0, 5, 0, 1, 0, 1  # the humanoid's enum members, raw


def dispatch_past_waiting(module, waiting: int, repeat: int = 5) -> tuple[float, str]:
    """Seconds per dispatch of a torso command past `waiting` head commands, and the run's trace."""
    best, lines = float("inf"), []
    for _ in range(repeat):
        c = module.CONTROLLER()
        lines = []
        c.trace = lines.append
        for i in range(9 + waiting):  # one moving, 8 in the head's buffer, the rest waiting
            c.push("pCommandsBuffer", (HN, ALPHA, GOTO, 30_000 if i % 2 == 0 else -30_000, 0, 100_000))
        c.advance_to_ticks(1000)
        spent = 0.0
        for tu in range(1, 21):
            c.push("pCommandsBuffer", (TR, BETA, ADD, 500, 0, 500))
            start = time.perf_counter()
            c.advance_to_ticks(tu * 1000 + 1)  # the instant of the push, and nothing more
            spent += time.perf_counter() - start
            c.advance_to_ticks((tu + 1) * 1000)
        assert c.tokens("pCommandsBuffer") == waiting, "the head's commands are not waiting"
        best = min(best, spent / 20)
    return best, "".join(line + "\n" for line in lines)


def waiting_table(before: str) -> None:
    header = subprocess.run(["git", "-C", str(REPO), "show", f"{before}:generated/humanoid.py"],
                            capture_output=True, text=True, check=True).stdout
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "before.py").write_text(header, encoding="utf-8")
        old = load_python_controller(Path(tmp) / "before.py")
        now = load_python_controller(REPO / "generated" / "humanoid.py")
        print(f"generated Python humanoid: one dispatch past N commands waiting in pCommandsBuffer (us)")
        print(f"{'N waiting':>10} {'before (' + before + ')':>16} {'now':>10} {'before/now':>11}")
        for waiting in WAITING:
            (t_old, trace_old), (t_now, trace_now) = (dispatch_past_waiting(m, waiting) for m in (old, now))
            if trace_old != trace_now:
                raise SystemExit(f"N={waiting}: the traces before and now differ")
            print(f"{waiting:10d} {t_old * 1e6:16.0f} {t_now * 1e6:10.0f} {t_old / t_now:11.1f}")
        print("(the best of 5 runs of 20 dispatches each; the traces before and now are identical)")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat-c", type=int, default=20, help="timed C runs to average (default 20)")
    parser.add_argument("--before", default="main", help="the revision whose generated Python the waiting "
                        "commands are timed against (default main)")
    parser.add_argument("--only-waiting", action="store_true", help="only the table of waiting commands")
    args = parser.parse_args()
    if args.only_waiting:
        waiting_table(args.before)
        return 0
    workloads = [("humanoid (figure 5, 440 TU)", *humanoid()),
                 ("random net 310p/300t (100 TU)", large_random_net(), 100_000, {})]
    rows = []
    for title, model, until, tokens in workloads:
        with tempfile.TemporaryDirectory() as tmp:
            reference, t_ref = time_reference(model, until, tokens)
            python, t_py = time_python(model, until, tokens, Path(tmp))
            c, t_c, t_lean = time_c(model, until, tokens, Path(tmp), args.repeat_c)
        if not (reference == python == c):
            print(f"{title}: TRACES DIFFER", file=sys.stderr)
            return 1
        events = count_events(reference)
        rows.append((title, events, events / t_ref, events / t_py, events / t_c, events / t_lean))
    print(f"{'workload':32} {'events':>8} {'reference ev/s':>15} {'python ev/s':>12} {'C ev/s':>12} "
          f"{'C lean ev/s':>12} {'py/ref':>7} {'C/ref':>7} {'lean/ref':>8} {'C/py':>6}")
    for title, events, ref, py, c, lean in rows:
        print(f"{title:32} {events:8d} {ref:15,.0f} {py:12,.0f} {c:12,.0f} {lean:12,.0f} {py / ref:7.1f} "
              f"{c / ref:7.0f} {lean / ref:8.0f} {c / py:6.0f}")
    print("(all three traces identical; reference = pnc.simulation.reference, the oracle; C = gcc -O2 with the trace\n"
          " formatted into a counter, C lean = -DPNC_TRACE=0 -DPNC_CALLBACKS=0; C times are the mean of --repeat-c runs)")
    print()
    print_targets(rows[0])
    print()
    waiting_table(args.before)
    return 0


def print_targets(humanoid_row) -> None:
    """Issue 8's targets for the humanoid, side by side with the issue's starting point and this run."""
    from pnc.backends.footprint import footprints

    model = humanoid()[0]
    files = render_files(model, "humanoid")
    with tempfile.TemporaryDirectory() as tmp:
        header = Path(tmp) / "humanoid.h"
        header.write_text(files["humanoid.h"], encoding="utf-8")
        found = {(f.target, f.options): f for f in footprints(header, "humanoid")}
    _, _, ref, py, c, lean = humanoid_row
    rows = []
    arm = found.get(("cortex-m3", "lean"))
    if arm:
        rows += [("Cortex-M3 -Os, trace off: flash", "48 KB", "<= 8,192 B", f"{arm.flash:,} B", arm.flash <= 8192),
                 ("Cortex-M3: state beyond the queues", "18,520 B in all", "<= 1,024 B",
                  f"{arm.state - arm.queues:,} B (+ {arm.queues:,} B queues)", arm.state - arm.queues <= 1024)]
    avr = found.get(("atmega328p", "trace"))
    if avr:
        rows.append(("ATmega328P -Os, with the trace: flash", "116 KB", "<= 28,672 B", f"{avr.flash:,} B",
                     avr.flash <= 28 * 1024))
    rows += [("C on the host / reference, trace on", "90-160x", "(report)", f"{c / ref:,.0f}x", True),
             ("C on the host / reference, trace off", "-", ">= 1000x", f"{lean / ref:,.0f}x", lean / ref >= 1000),
             ("generated Python / reference", "2-3x", ">= 10x", f"{py / ref:.1f}x", py / ref >= 10),
             ("generated C: header + runtime files", "310 KB", "<= 65,536 B", f"{len(files['humanoid.h']):,} B",
              len(files["humanoid.h"]) <= 65536)]
    print(f"{'issue 8 target (humanoid)':40} {'at the issue':>16} {'target':>12} {'now':>34}  met")
    for title, before, target, now, met in rows:
        print(f"{title:40} {before:>16} {target:>12} {now:>34}  {'yes' if met else 'NO'}")
    print("(the ATmega328P firmware's own state, with its 16 command cells: make -C firmware size, tests/test_avr.py)")


if __name__ == "__main__":
    sys.exit(main())
