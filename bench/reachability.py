"""Side-by-side benchmark: pnc's reachability graph against pm4py and SNAKES.

    python bench/reachability.py [--timeout 60] [--quick] [--no-peers]
    python bench/reachability.py --rates     # pnc's exploration rate on the million-state MCC nets
    python bench/reachability.py --targets   # issue 10's targets, side by side with the naive BFS
    python bench/reachability.py --instructions [--against TREE]   # the kernels' work, counted

--instructions counts the machine instructions of fixed workloads (the
explicit explorer's and the partial-order engine's compiled kernels, see
`COUNTED`) under valgrind's callgrind, in this tree and in the checkout TREE,
side by side: a count does not depend on the load of the machine, where a
time varies by 15 % and more on a shared one.  Each workload runs once
uncounted (numba loads its machine code), then once counted; callgrind is
started with instrumentation off and switched on around the counted run
only, by client requests from a small C helper compiled here with `cc`.

The naive baseline (`naive_bfs`) is what anyone would write first: a dict of
markings and a deque, every transition tested in every state, in pure
Python.  It runs in this process under a time cap; where it does not finish,
its rate (states per second) is measured on the part it explored, and the
ratios compare rates.

The peers are installed by this script into its own virtualenv,
bench/.venv-peers (gitignored), never as pnc dependencies.  pnc runs in this
process; each peer runs in a subprocess of that venv with a timeout, gets the
net as JSON on stdin and answers with its state count, seconds and peak RSS.
All three must agree on the state count wherever they finish.

Nets: dining philosophers (the MCC structure: 3**n states), independent
cycles, chains of bounded buffers, and MCC models from the conformance folder.
Within a family, a peer that timed out is not run on the larger sizes.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
import tracemalloc
import venv
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pnc.model.net import Net, net_of  # noqa: E402
from pnc.frontend.pnml import read_pnml  # noqa: E402
from pnc.analysis.reachability import explore  # noqa: E402

VENV = REPO / "bench" / ".venv-peers"
PEERS = {"pm4py": "pm4py==2.7.23.11", "snakes": "snakes==0.9.33"}
MCC = REPO / "tests" / "data" / "mcc"  # the MCC nets, copied with their provenance

# --------------------------------------------------------------------------
# Nets, as plain descriptions: places, transitions, arcs (source, target, weight), m0


def philosophers(n: int) -> dict:
    """As Philosophers-PT in the MCC: take either fork first."""
    places, transitions, arcs, m0 = [], [], [], {}
    for i in range(n):
        j = (i + 1) % n
        places += [f"think{i}", f"fork{i}", f"left{i}", f"right{i}", f"eat{i}"]
        m0[f"think{i}"] = m0[f"fork{i}"] = 1
        transitions += [f"takeL{i}", f"takeR{i}", f"thenR{i}", f"thenL{i}", f"end{i}"]
        arcs += [(f"think{i}", f"takeL{i}", 1), (f"fork{i}", f"takeL{i}", 1), (f"takeL{i}", f"left{i}", 1),
                 (f"think{i}", f"takeR{i}", 1), (f"fork{j}", f"takeR{i}", 1), (f"takeR{i}", f"right{i}", 1),
                 (f"left{i}", f"thenR{i}", 1), (f"fork{j}", f"thenR{i}", 1), (f"thenR{i}", f"eat{i}", 1),
                 (f"right{i}", f"thenL{i}", 1), (f"fork{i}", f"thenL{i}", 1), (f"thenL{i}", f"eat{i}", 1),
                 (f"eat{i}", f"end{i}", 1), (f"end{i}", f"think{i}", 1), (f"end{i}", f"fork{i}", 1),
                 (f"end{i}", f"fork{j}", 1)]
    return dict(places=places, transitions=transitions, arcs=arcs, m0=m0)


def cycles(k: int, length: int = 3) -> dict:
    """k independent cycles of `length` places with one token each: length**k states."""
    places = [f"c{i}_{s}" for i in range(k) for s in range(length)]
    transitions = [f"t{i}_{s}" for i in range(k) for s in range(length)]
    arcs = []
    for i in range(k):
        for s in range(length):
            arcs += [(f"c{i}_{s}", f"t{i}_{s}", 1), (f"t{i}_{s}", f"c{i}_{(s + 1) % length}", 1)]
    return dict(places=places, transitions=transitions, arcs=arcs, m0={f"c{i}_0": 1 for i in range(k)})


def buffers(stages: int, capacity: int = 3) -> dict:
    """A producer, `stages` bounded buffers in a row (capacity each), a consumer."""
    places = [p for s in range(stages) for p in (f"full{s}", f"free{s}")]
    transitions = ["produce"] + [f"move{s}" for s in range(stages - 1)] + ["consume"]
    arcs = [("free0", "produce", 1), ("produce", "full0", 1),
            (f"full{stages - 1}", "consume", 1), ("consume", f"free{stages - 1}", 1)]
    for s in range(stages - 1):
        arcs += [(f"full{s}", f"move{s}", 1), (f"move{s}", f"free{s}", 1),
                 (f"free{s + 1}", f"move{s}", 1), (f"move{s}", f"full{s + 1}", 1)]
    return dict(places=places, transitions=transitions, arcs=arcs, m0={f"free{s}": capacity for s in range(stages)})


def from_pnml(name: str) -> dict:
    model = read_pnml(MCC / f"{name}.pnml")
    m0 = {p: (v if isinstance(v, int) else len(v)) for p, v in model.dynamics.m0}
    return dict(places=[p.name for p in model.places], transitions=[t.name for t in model.transitions],
                arcs=[(a.source, a.target, a.weight) for a in model.arcs], m0=m0)


def to_net(name: str, desc: dict) -> Net:
    p_index = {p: i for i, p in enumerate(desc["places"])}
    t_index = {t: i for i, t in enumerate(desc["transitions"])}
    pre = np.zeros((len(t_index), len(p_index)), np.int64)
    post = np.zeros_like(pre)
    for source, target, weight in desc["arcs"]:
        if source in p_index:
            pre[t_index[target], p_index[source]] += weight
        else:
            post[t_index[source], p_index[target]] += weight
    m0 = np.zeros(len(p_index), np.int64)
    for place, tokens in desc["m0"].items():
        m0[p_index[place]] = tokens
    return Net.build(name, desc["places"], desc["transitions"], pre, post, m0=m0)


def naive_bfs(net: Net, seconds: float = 1e9) -> dict:
    """The baseline: states, edges and rate of a plain Python BFS (stops after `seconds`)."""
    from collections import deque

    inputs = [[(int(p), int(net.pre[t, p])) for p in np.flatnonzero(net.pre[t])] for t in range(len(net.transitions))]
    change = [[(int(p), int(net.post[t, p] - net.pre[t, p])) for p in np.flatnonzero(net.post[t] - net.pre[t])]
              for t in range(len(net.transitions))]
    start = tuple(int(v) for v in net.m0)
    seen, queue, edges = {start}, deque([start]), 0
    began = time.perf_counter()
    while queue:
        marking = queue.popleft()
        for t, arcs in enumerate(inputs):
            if all(marking[p] >= w for p, w in arcs):
                edges += 1
                successor = list(marking)
                for p, c in change[t]:
                    successor[p] += c
                successor = tuple(successor)
                if successor not in seen:
                    seen.add(successor)
                    queue.append(successor)
        if len(seen) % 4096 == 0 and time.perf_counter() - began > seconds:
            break
    elapsed = time.perf_counter() - began
    return {"states": len(seen), "edges": edges, "seconds": elapsed, "complete": not queue,
            "rate": len(seen) / max(elapsed, 1e-9)}


def producer_consumer(n: int) -> str:
    """The quadratic case of issue 10: a buffer of capacity n between a producer and a consumer."""
    return ("module pc { places pProdIdle, pFree, pBuf, pConsIdle; transitions tProduce, tConsume;\n"
            "  arcs { pProdIdle -> tProduce -> pProdIdle; pFree -> tProduce -> pBuf;\n"
            "         pConsIdle -> tConsume -> pConsIdle; pBuf -> tConsume -> pFree; } }\n"
            f"dynamics {{ m0 = {{ pFree: {n}, pProdIdle: 1, pConsIdle: 1 }}; }}\n")


def chain(tokens: int) -> str:
    """A deep chain: tokens / 3 + 1 states in as many BFS levels."""
    return ("module chain { places pA, pB; transitions tMove; arcs { pA -> tMove * 3 -> pB * 3; } }\n"
            f"dynamics {{ m0 = {{ pA: {tokens} }}; }}\n")


def whole_analyse(path: Path, *extra: str) -> float:
    """Seconds of the whole `pnc analyse` command in a fresh interpreter (imports included)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pnc", "analyse", str(path), "--no-progress", "--format", "json",
                    *extra], check=True, capture_output=True, cwd=REPO)
    return time.perf_counter() - start


def targets(naive_seconds: float) -> str:
    """Issue 10's targets measured in one run, as ratios."""
    import tempfile

    from pnc.analysis.engines import Budget, explore as explore_with

    lines = ["| target | pnc | baseline | ratio | goal |", "| --- | --- | --- | ---: | --- |"]
    naive_rates = {}
    for name in ("ResAllocation-PT-R003C010", "Kanban-PT-00005", "NeoElection-PT-3"):
        net = net_of(read_pnml(MCC / f"{name}.pnml"))
        best = None
        for _ in range(2):
            start = time.perf_counter()
            space = explore(net, record_graph=False)
            best = min(best or 1e9, time.perf_counter() - start)
        ours = space.n_states / best
        naive = naive_bfs(net, naive_seconds)
        naive_rates[name] = naive["rate"]
        done = "complete" if naive["complete"] else f"{naive['states']:,} states in {naive['seconds']:.0f} s"
        lines.append(f"| exploration, {name} | {best:.2f} s, {ours / 1e6:.2f} M states/s, "
                     f"{space.bytes_per_state():.1f} B/state beyond the marking | naive BFS {naive['rate']:,.0f} "
                     f"states/s ({done}) | {ours / naive['rate']:.0f}x | >= 60x, <= 32 B/state |")
    net = net_of(read_pnml(MCC / "NeoElection-PT-3.pnml"))
    explore_with(net, Budget(max_states=1000), "por")  # the compiled search is loaded outside the timing
    reduced = explore_with(net, Budget(max_states=100_000, seconds=120), "por", max_deadlocks=1)
    rate = reduced.explored / reduced.seconds
    lines.append(f"| partial-order reduction (stubborn sets), NeoElection-PT-3, first {reduced.explored:,} states "
                 f"of the reduced graph | {reduced.seconds:.2f} s, {rate:,.0f} states/s | naive BFS "
                 f"{naive_rates['NeoElection-PT-3']:,.0f} states/s (full graph) | "
                 f"{rate / naive_rates['NeoElection-PT-3']:.1f}x | none |")
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        res = MCC / "ResAllocation-PT-R003C010.pnml"
        net = net_of(read_pnml(res))
        whole = whole_analyse(res)
        naive = naive_bfs(net)
        lines.append(f"| whole `pnc analyse` ResAllocation-PT-R003C010 | {whole:.2f} s | naive BFS {naive['seconds']:.2f} s "
                     f"| {naive['seconds'] / whole:.1f}x | >= 30x |")
        times = {}
        for n in (1000, 4000):
            (folder / f"pc{n}.pn").write_text(producer_consumer(n))
            times[n] = whole_analyse(folder / f"pc{n}.pn")
        lines.append(f"| buffer of capacity 4,000 vs 1,000, whole `pnc analyse` | {times[4000]:.2f} s | "
                     f"{times[1000]:.2f} s | {times[4000] / times[1000]:.1f}x | <= 6x |")
        (folder / "chain.pn").write_text(chain(30000))
        seconds = whole_analyse(folder / "chain.pn")
        lines.append(f"| chain of 10,001 states, whole `pnc analyse` | {seconds:.2f} s | | | <= 2 s |")
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "pnc", "analyse", "models/humanoid", "--no-progress",
                               "--format", "json"], capture_output=True, text=True, cwd=REPO)
        seconds = time.perf_counter() - start
        composed = json.loads(done.stdout)["results"][-1]
        verdicts = {k: composed[k] for k in ("deadlock_free", "live", "reversible", "bounded")}
        lines.append(f"| composed humanoid, whole `pnc analyse` | {seconds:.1f} s, engine {composed['engine']}, "
                     f"{composed['states']:,} markings, {verdicts} | | | every verdict answered |")
    return "\n".join(lines)


def families(quick: bool) -> list[tuple[str, list[tuple[str, dict]]]]:
    top = 7 if quick else 10
    mcc = ["Philosophers-PT-000005", "SharedMemory-PT-000005", "Dekker-PT-010", "Philosophers-PT-000010",
           "RobotManipulation-PT-00005", "ResAllocation-PT-R003C010", "Kanban-PT-00005"]
    return [
        ("philosophers", [(f"philosophers n={n}", philosophers(n)) for n in range(2, top + 1)]),
        ("cycles", [(f"cycles k={k} (3 places)", cycles(k)) for k in range(2, top + 2)]),
        ("buffers", [(f"buffers {s}x3", buffers(s)) for s in range(2, top)]),
        ("mcc", [(name, from_pnml(name)) for name in (mcc[:3] if quick else mcc)]),
    ]


# --------------------------------------------------------------------------
# Running pnc and the peers

WORKER = r'''
import json, resource, sys, time
job = json.load(sys.stdin)
desc, tool = job["net"], job["tool"]
if tool == "pm4py":
    from pm4py.objects.petri_net.obj import PetriNet, Marking
    from pm4py.objects.petri_net.utils import petri_utils, reachability_graph
    net, nodes = PetriNet("bench"), {}
    for p in desc["places"]:
        nodes[p] = PetriNet.Place(p); net.places.add(nodes[p])
    for t in desc["transitions"]:
        nodes[t] = PetriNet.Transition(t, t); net.transitions.add(nodes[t])
    for s, d, w in desc["arcs"]:
        petri_utils.add_arc_from_to(nodes[s], nodes[d], net, weight=w)
    m0 = Marking({nodes[p]: k for p, k in desc["m0"].items()})
    start = time.perf_counter()
    graph = reachability_graph.construct_reachability_graph(net, m0)
    states = len(graph.states)
else:
    from snakes.nets import PetriNet, Place, Transition, Value, MultiArc, StateGraph, dot
    net, places = PetriNet("bench"), set(desc["places"])
    for p in desc["places"]:
        net.add_place(Place(p, [dot] * desc["m0"].get(p, 0)))
    for t in desc["transitions"]:
        net.add_transition(Transition(t))
    for s, d, w in desc["arcs"]:
        label = Value(dot) if w == 1 else MultiArc([Value(dot)] * w)
        if s in places:
            net.add_input(s, d, label)
        else:
            net.add_output(d, s, label)
    start = time.perf_counter()
    graph = StateGraph(net)
    graph.build()
    states = len(graph)
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"states": states, "seconds": seconds, "peak_mib": peak}))
'''


def ensure_peers() -> Path:
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"creating {VENV} and installing {', '.join(PEERS.values())} ...", file=sys.stderr)
        venv.create(VENV, with_pip=True)
    missing = [spec for tool, spec in PEERS.items()
               if subprocess.run([str(python), "-c", f"import {tool}"], capture_output=True).returncode]
    if missing:
        subprocess.run([str(python), "-m", "pip", "install", "-q", *missing], check=True)
    return python


def run_pnc(name: str, desc: dict) -> dict:
    net = to_net(name, desc)
    tracemalloc.start()
    start = time.perf_counter()
    space = explore(net, max_states=10_000_000)
    seconds = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    assert space.complete, name
    return {"states": space.n_states, "seconds": seconds, "peak_mib": peak}


def run_peer(python: Path, tool: str, desc: dict, timeout: float) -> dict | None:
    try:
        done = subprocess.run([str(python), "-c", WORKER], input=json.dumps({"tool": tool, "net": desc}),
                              capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "failed"}
    return json.loads(done.stdout)


def cell(result: dict | None, timeout: float) -> str:
    if result is None:
        return f"timeout (> {timeout:.0f} s)"
    if result.get("skipped"):
        return "not run (timed out on a smaller size)"
    if "error" in result:
        return f"error: {result['error'][:60]}"
    rate = result["states"] / max(result["seconds"], 1e-9)
    return f"{result['seconds']:.3f} s, {rate:,.0f}/s, {result['peak_mib']:.0f} MiB"


def rates() -> str:
    """Best of two explorations, with and without the successor graph."""
    lines = ["| net | states | exploration only | with the graph | bytes/state beyond the marking |",
             "| --- | ---: | --- | --- | --- |"]
    for name in ("ResAllocation-PT-R003C010", "Kanban-PT-00005", "NeoElection-PT-3"):
        net = net_of(read_pnml(MCC / f"{name}.pnml"))
        cells = []
        for record_graph in (False, True):
            best = None
            for _ in range(2):
                start = time.perf_counter()
                space = explore(net, record_graph=record_graph)
                best = min(best or 1e9, time.perf_counter() - start)
            cells.append((f"{best:.2f} s = {space.n_states / best / 1e6:.2f} M states/s", space.bytes_per_state()))
        lines.append(f"| {name} | {space.n_states:,} | {cells[0][0]} | {cells[1][0]} "
                     f"| {cells[0][1]:.1f} ({cells[1][1]:.1f} with the graph) |")
    return "\n".join(lines)


#: --instructions' workloads: label, MCC net, engine, successor graph kept, state budget (None: all)
COUNTED = (("explicit, one-word keys", "ResAllocation-PT-R003C010", "explicit", False, 200_000),
           ("explicit, graph kept", "Kanban-PT-00005", "explicit", True, 100_000),
           ("explicit, multi-word keys", "NeoElection-PT-3", "explicit", False, 20_000),
           ("POR, deadlock search", "NeoElection-PT-3", "por", False, 10_000),
           ("POR, whole reduced graph", "Philosophers-PT-000010", "por", False, None))

_CLIENT_REQUESTS = r"""
#include <valgrind/callgrind.h>
void counting_on(void) { CALLGRIND_START_INSTRUMENTATION; CALLGRIND_ZERO_STATS; }
void counting_off(const char *label) { CALLGRIND_DUMP_STATS_AT(label); CALLGRIND_STOP_INSTRUMENTATION; }
"""

# run in a fresh interpreter of the tree measured (sys.argv: tree, helper library, COUNTED as JSON, MCC)
_COUNTING_CHILD = r"""
import ctypes, json, sys
from pathlib import Path
sys.path.insert(0, sys.argv[1])
COUNTED, MCC = json.loads(sys.argv[3]), Path(sys.argv[4])
from pnc.analysis.engines import Budget, explore as explore_with
from pnc.analysis.reachability import explore
from pnc.frontend.pnml import read_pnml
from pnc.model.net import net_of

helper = ctypes.CDLL(sys.argv[2])
for label, name, engine, record_graph, states in COUNTED:
    net = net_of(read_pnml(MCC / f"{name}.pnml"))
    if engine == "explicit":
        run = lambda: explore(net, record_graph=record_graph, max_states=states or 5_000_000)
    else:
        run = lambda: explore_with(net, Budget(max_states=states or 5_000_000), engine, max_deadlocks=1)
    run()  # uncounted: numba loads the kernels' machine code
    helper.counting_on()
    run()
    helper.counting_off(label.encode())
"""


def instructions(trees: list[Path]) -> str:
    """`COUNTED` under callgrind in each tree, as a table of instruction counts and their ratio."""
    import shutil
    import tempfile

    if not shutil.which("valgrind") or not shutil.which("cc"):
        raise SystemExit("--instructions needs valgrind (with its headers) and a C compiler (cc)")
    counts = []
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        (folder / "requests.c").write_text(_CLIENT_REQUESTS)
        helper = folder / "requests.so"
        subprocess.run(["cc", "-O1", "-shared", "-fPIC", "-o", str(helper), str(folder / "requests.c")], check=True)
        runs = [subprocess.Popen(["valgrind", "--tool=callgrind", "--instr-atstart=no",
                                  f"--callgrind-out-file={folder / f'tree{number}.out'}", sys.executable, "-c",
                                  _COUNTING_CHILD, str(tree), str(helper), json.dumps(COUNTED), str(MCC)],
                                 cwd=tree, env={**os.environ, "PYTHONHASHSEED": "0"}, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
                for number, tree in enumerate(trees)]  # side by side: the counts do not depend on the load
        for number, run in enumerate(runs):
            _, errors = run.communicate()
            if run.returncode:
                raise SystemExit(f"the counted run in {trees[number]} failed:\n{errors[-2000:]}")
            counts.append(_dumped_counts(folder, f"tree{number}.out"))
    head = "| workload | net | " + " | ".join(f"instructions, {tree}" for tree in trees)
    head += " | ratio |" if len(trees) == 2 else " |"
    lines = [head, "|" + " --- |" * (2 + len(trees) + (len(trees) == 2))]
    for label, name, _, _, states in COUNTED:
        row = [label, name + (f", first {states:,} states" if states else "")]
        row += [f"{c[label]:,}" for c in counts]
        if len(trees) == 2:
            row.append(f"{counts[0][label] / counts[1][label]:.4f}")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def _dumped_counts(folder: Path, stem: str) -> dict[str, int]:
    """Each dump's label (its trigger) and its instruction count (callgrind's summary line)."""
    found = {}
    for dump in folder.glob(stem + ".*"):
        text = dump.read_text()
        label = text.split("Client Request: ", 1)[1].split("\n", 1)[0]
        found[label] = int(text.split("\nsummary: ", 1)[1].split()[0])
    return found


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per peer run")
    parser.add_argument("--quick", action="store_true", help="smaller sizes only")
    parser.add_argument("--no-peers", action="store_true", help="pnc alone")
    parser.add_argument("--rates", action="store_true", help="only pnc's rate on the million-state MCC nets")
    parser.add_argument("--targets", action="store_true", help="issue 10's targets against the naive BFS")
    parser.add_argument("--naive-seconds", type=float, default=60.0,
                        help="time cap of the naive BFS on each million-state net (its rate is measured)")
    parser.add_argument("--instructions", action="store_true",
                        help="count the kernels' instructions on fixed workloads (valgrind), see --against")
    parser.add_argument("--against", type=Path, metavar="TREE",
                        help="with --instructions: also in this checkout, side by side (columns: this tree, TREE)")
    args = parser.parse_args(argv)
    if args.instructions:
        print(instructions([REPO] + ([args.against.resolve()] if args.against else [])))
        return 0
    if args.rates:
        print(rates())
        return 0
    if args.targets:
        print(targets(args.naive_seconds))
        return 0
    python = None if args.no_peers else ensure_peers()
    tools = [] if args.no_peers else list(PEERS)
    rows, disagreements = [], []
    for family, instances in families(args.quick):
        gave_up = set()
        for name, desc in instances:
            ours = run_pnc(name, desc)
            row = {"net": name, "states": ours["states"], "pnc": ours}
            for tool in tools:
                if tool in gave_up:
                    row[tool] = {"skipped": True}
                    continue
                result = run_peer(python, tool, desc, args.timeout)
                if result is None:
                    gave_up.add(tool)
                elif "error" not in result and result["states"] != ours["states"]:
                    disagreements.append(f"{name}: pnc {ours['states']} states, {tool} {result['states']}")
                row[tool] = result
            rows.append(row)
            print(f"  done {name}: {ours['states']:,} states", file=sys.stderr, flush=True)
    print(table(rows, tools, args.timeout))
    for line in disagreements:
        print("DISAGREE:", line)
    return 1 if disagreements else 0


def table(rows, tools, timeout) -> str:
    head = "| net | states | pnc | " + " | ".join(tools) + " | " + " | ".join(f"pnc vs {t}" for t in tools) + " |"
    lines = [head, "|" + " --- |" * (3 + 2 * len(tools))]
    for row in rows:
        ours = row["pnc"]
        cells = [row["net"], f"{row['states']:,}", cell(ours, timeout)]
        ratios = []
        for tool in tools:
            result = row.get(tool)
            cells.append(cell(result, timeout))
            if result is None or result.get("skipped"):
                ratios.append(f"> {timeout / max(ours['seconds'], 1e-9):,.0f}x")
            elif "error" in result:
                ratios.append("")
            else:
                ratios.append(f"{result['seconds'] / max(ours['seconds'], 1e-9):,.1f}x")
        lines.append("| " + " | ".join(cells + ratios) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
