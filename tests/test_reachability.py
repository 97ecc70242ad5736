"""The explorer against an independent naive BFS, and its parts against the
definitions: the enabling rule of pnc.model.net, invariants, Karp–Miller, terminal
SCCs (networkx)."""

from __future__ import annotations

from collections import deque

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pnc.analysis.coverability import karp_miller
from pnc.analysis.invariants import invariant_bounds, p_invariants, t_invariants
from pnc.analysis.liveness import terminal_components, terminal_components_networkx
from pnc.model.net import Net, enabled_batch
from pnc.analysis.reachability import enabling_matrix, explore


@st.composite
def nets(draw, max_places=5, max_transitions=5, max_weight=2):
    n_p = draw(st.integers(1, max_places))
    n_t = draw(st.integers(1, max_transitions))
    matrix = st.lists(st.lists(st.integers(0, max_weight), min_size=n_p, max_size=n_p), min_size=n_t, max_size=n_t)
    pre, post = np.array(draw(matrix)), np.array(draw(matrix))
    inhibit = np.array(draw(matrix)) * np.array(draw(st.lists(st.lists(st.booleans(), min_size=n_p, max_size=n_p),
                                                              min_size=n_t, max_size=n_t)))
    inhibit = np.where(draw(st.booleans()), inhibit, 0)
    priority = np.array(draw(st.lists(st.integers(0, 2), min_size=n_t, max_size=n_t))) \
        if draw(st.booleans()) else np.zeros(n_t, np.int64)
    m0 = np.array(draw(st.lists(st.integers(0, 3), min_size=n_p, max_size=n_p)))
    return Net.build("random", [f"p{i}" for i in range(n_p)], [f"t{i}" for i in range(n_t)],
                     pre, post, inhibit, priority, m0)


def naive_bfs(net: Net, limit: int):
    """Written for the test: Python sets, the one firing rule of pnc.model.net."""
    start = tuple(int(v) for v in net.m0)
    seen, queue, edges, dead = {start}, deque([start]), 0, set()
    while queue:
        marking = queue.popleft()
        fireable = np.flatnonzero(net.fireable(np.array(marking)))
        if not len(fireable):
            dead.add(marking)
        for t in fireable:
            edges += 1
            successor = tuple(int(v) for v in net.fire(np.array(marking), t))
            if successor not in seen:
                if len(seen) >= limit:
                    return None
                seen.add(successor)
                queue.append(successor)
    return seen, edges, dead


@settings(max_examples=80, deadline=None)
@given(nets())
def test_state_count_edges_and_deadlocks_equal_a_naive_bfs(net):
    reference = naive_bfs(net, 3000)
    space = explore(net, max_states=4_000)
    if reference is None:  # the naive search gave up: pnc must not claim less
        assert not space.complete or space.n_states > 3000
        return
    states, edges, dead = reference
    if space.stop_reason == "unbounded":
        raise AssertionError("a bounded net was reported unbounded")
    assert space.complete
    assert (space.n_states, space.n_edges) == (len(states), edges)
    assert {tuple(int(v) for v in space.marking(s)) for s in range(space.n_states)} == states
    assert {tuple(int(v) for v in space.marking(int(s))) for s in space.dead_states} == dead
    for s in space.dead_states:  # every witness replays to its dead marking
        marking = net.m0.copy()
        for t in space.path(int(s)):
            assert net.fireable(marking)[t]
            marking = net.fire(marking, t)
        assert (marking == space.marking(int(s))).all() and not net.fireable(marking).any()


@settings(max_examples=40, deadline=None)
@given(nets())
def test_an_observer_sees_every_state_once_in_bfs_order_with_its_fireable_pairs(net):
    seen, pairs = [], 0

    def observer(first, marking_t, fireable):
        rows, ts = fireable
        assert first == len(seen)
        for row in range(marking_t.shape[1]):
            marking = marking_t[:, row].astype(np.int64)
            seen.append(tuple(int(v) for v in marking))
            assert ts[rows == row].tolist() == np.flatnonzero(net.fireable(marking)).tolist()
        nonlocal pairs
        pairs += len(ts)
        return False

    space = explore(net, max_states=4_000, observer=observer)
    assert len(seen) == space.n_states if space.complete else len(seen) <= space.n_states
    assert seen == [tuple(int(v) for v in space.marking(s)) for s in range(len(seen))]
    if space.complete:
        assert pairs == space.n_edges


def test_an_observer_that_has_decided_stops_the_search():
    net = Net.build("grow", ["p0", "p1"], ["t0"], [[1, 0]], [[0, 1]], m0=np.array([3000, 0]))
    space = explore(net, observer=lambda first, marking_t, fireable: bool((marking_t[1] >= 10).any()))
    assert not space.complete and space.stop_reason == "decided" and space.n_states < 3001


def test_keys_of_several_words_are_told_apart():
    # two tokens going round a ring of 120 places: 120 * 121 / 2 markings, keys of several words
    n = 120
    pre, post = np.eye(n, dtype=np.int64), np.roll(np.eye(n, dtype=np.int64), 1, axis=1)
    m0 = np.zeros(n, np.int64)
    m0[0] = m0[n // 2] = 1
    net = Net.build("ring", [f"p{i}" for i in range(n)], [f"t{i}" for i in range(n)], pre, post, m0=m0)
    space = explore(net)
    states, edges, _ = naive_bfs(net, 10_000)
    assert space.layout.n_words >= 2
    assert space.complete and (space.n_states, space.n_edges) == (len(states), edges) == (n * (n + 1) // 2, n * n)
    assert {tuple(int(v) for v in space.marking(s)) for s in range(space.n_states)} == states


@settings(max_examples=100, deadline=None)
@given(nets(max_places=6, max_transitions=6, max_weight=3), st.integers(0, 2**32 - 1))
def test_sparse_enabling_rule_equals_enabled_batch(net, seed):
    markings = np.random.default_rng(seed).integers(0, 5, (40, len(net.places)))
    assert (enabling_matrix(net, markings) == enabled_batch(net, markings)).all()


def test_many_transition_path_of_the_enabling_rule_equals_enabled_batch():
    rng = np.random.default_rng(7)
    for _ in range(5):
        n_p, n_t = 30, 90  # >= 64 transitions with several arcs: the indexed path
        pre = rng.integers(0, 3, (n_t, n_p)) * (rng.random((n_t, n_p)) < 0.12)
        pre[:, 0] = np.maximum(pre[:, 0], 1)
        inhibit = (rng.random((n_t, n_p)) < 0.03) * rng.integers(1, 3, (n_t, n_p))
        net = Net.build("big", [f"p{i}" for i in range(n_p)], [f"t{i}" for i in range(n_t)],
                        pre, pre[::-1], inhibit)
        markings = rng.integers(0, 3, (200, n_p)) * (rng.random((200, n_p)) < 0.5)
        assert (enabling_matrix(net, markings) == enabled_batch(net, markings)).all()


def test_fields_widen_when_counts_grow():
    # t0 moves one token at a time from p0 (300 tokens) to p1: p1 outgrows its first field
    net = Net.build("grow", ["p0", "p1"], ["t0"], [[1, 0]], [[0, 1]], m0=np.array([300, 0]))
    space = explore(net)
    assert space.complete and space.n_states == 301 and space.place_max.tolist() == [300, 300]
    assert space.layout.bits[1] >= 9


def test_max_states_stops_honestly():
    net = Net.build("grow", ["p0", "p1"], ["t0"], [[1, 0]], [[0, 1]], m0=np.array([300, 0]))
    space = explore(net, max_states=50)
    assert not space.complete and space.stop_reason == "max-states" and space.n_states >= 50


def test_an_unbounded_net_is_detected_and_karp_miller_pumps_it():
    # t0: p0 -> p0 + p1 (p1 grows forever); t1: p1 -> p2
    net = Net.build("pump", ["p0", "p1", "p2"], ["t0", "t1"], [[1, 0, 0], [0, 1, 0]],
                    [[1, 1, 0], [0, 0, 1]], m0=np.array([1, 0, 0]))
    space = explore(net)
    assert not space.complete and space.stop_reason == "unbounded"
    cover = karp_miller(net)
    assert cover.complete and cover.bounds == (1, None, None)
    for p, pump in cover.pumps.items():  # the loop adds tokens to p and takes none elsewhere
        effect = sum(net.incidence[t] for t in pump.loop)
        assert effect[p] > 0
        assert all(effect[q] >= 0 for q in range(3) if q not in pump.needs)
        if not pump.needs:  # a pump of its own: it replays from m0
            marking = net.m0.copy()
            for t in pump.prefix:
                marking = net.fire(marking, t)
            for _ in range(3):
                for t in pump.loop:
                    assert net.fireable(marking)[t]
                    marking = net.fire(marking, t)
    # the explorer's own witness is a real firing sequence that strictly grows
    ancestor, state = space.covering
    assert (space.marking(state) >= space.marking(ancestor)).all()
    assert (space.marking(state) != space.marking(ancestor)).any()


def test_karp_miller_on_a_bounded_net_gives_exact_bounds():
    net = Net.build("cycle", ["a", "b"], ["t", "u"], [[1, 0], [0, 1]], [[0, 1], [1, 0]], m0=np.array([2, 0]))
    assert karp_miller(net).bounds == (2, 2)


@settings(max_examples=60, deadline=None)
@given(nets(max_places=6, max_transitions=6, max_weight=2))
def test_invariants_are_invariants_and_bound_the_reachable_markings(net):
    p_inv, t_inv = p_invariants(net), t_invariants(net)
    for y in p_inv.vectors:
        assert min(y) >= 0 and max(y) > 0 and not (net.incidence @ np.array(y)).any()
    for x in t_inv.vectors:
        assert min(x) >= 0 and max(x) > 0 and not (np.array(x) @ net.incidence).any()
    bounds = invariant_bounds(net, p_inv)
    space = explore(net, max_states=2_000)
    for p, bound in enumerate(bounds):
        if bound is not None:
            assert space.place_max[p] <= bound


def test_farkas_finds_the_textbook_invariants():
    # a mutex: idle/critical for two processes and one lock
    pre = [[1, 0, 0, 0, 1], [0, 1, 0, 0, 0], [0, 0, 1, 0, 1], [0, 0, 0, 1, 0]]
    post = [[0, 1, 0, 0, 0], [1, 0, 0, 0, 1], [0, 0, 0, 1, 0], [0, 0, 1, 0, 1]]
    net = Net.build("mutex", ["i1", "c1", "i2", "c2", "lock"], ["e1", "x1", "e2", "x2"], pre, post,
                    m0=np.array([1, 0, 1, 0, 1]))
    assert set(p_invariants(net).vectors) == {(1, 1, 0, 0, 0), (0, 0, 1, 1, 0), (0, 1, 0, 1, 1)}
    assert set(t_invariants(net).vectors) == {(1, 1, 0, 0), (0, 0, 1, 1)}


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 40), st.integers(0, 2**32 - 1))
def test_terminal_components_equal_networkx(n, seed):
    rng = np.random.default_rng(seed)
    degree = rng.integers(0, 3, n)
    indptr = np.concatenate([[0], np.cumsum(degree)])
    successors = rng.integers(0, n, int(degree.sum())).astype(np.int32)
    mine = {tuple(c.tolist()) for c in terminal_components(indptr, successors)}
    theirs = {tuple(c.tolist()) for c in terminal_components_networkx(indptr, successors)}
    assert mine == theirs


def test_sparse_enabling_looks_up_a_marked_place_that_no_transition_reads():
    """Regression (MCC QuasiCertifProtocol-PT-06, UpperBounds, --properties-only:
    IndexError in all_pairs): the index of transitions by input place was sized
    by the highest place read, so a marked output-only place of higher index
    fell off its end.  64 transitions with 3 inputs each take the sparse path."""
    n_t, n_p = 64, 10
    pre, post = np.zeros((n_t, n_p), np.int64), np.zeros((n_t, n_p), np.int64)
    for t in range(n_t):
        pre[t, [(t + k) % (n_p - 1) for k in range(3)]] = 1
        post[t, n_p - 1] = 1  # the sink: marked, never read
    m0 = np.ones(n_p, np.int64)
    net = Net.build("sink", [f"p{i}" for i in range(n_p)], [f"t{i}" for i in range(n_t)], pre, post, None, None, m0)
    markings = np.array([m0, np.eye(n_p, dtype=np.int64)[n_p - 1], np.zeros(n_p, np.int64)])
    assert (enabling_matrix(net, markings) == enabled_batch(net, markings)).all()
    assert enabling_matrix(net, markings)[0].all() and not enabling_matrix(net, markings)[1:].any()


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 60), st.integers(0, 2**32 - 1))
def test_small_graph_components_equal_scipys(n, seed):
    """The Python Tarjan of small graphs and SciPy's SCCs: the same partition."""
    from pnc.analysis import liveness

    rng = np.random.default_rng(seed)
    degree = rng.integers(0, 3, n)
    indptr = np.concatenate([[0], np.cumsum(degree)])
    successors = rng.integers(0, n, int(degree.sum())).astype(np.int32)
    count, labels = liveness._tarjan(indptr.tolist(), successors.tolist())
    small, liveness.SMALL_GRAPH = liveness.SMALL_GRAPH, 0
    try:
        their_count, theirs = liveness.strong_components(indptr, successors)
    finally:
        liveness.SMALL_GRAPH = small
    assert count == their_count
    assert len({(a, b) for a, b in zip(labels.tolist(), theirs.tolist())}) == count  # a bijection of labels


def test_an_interpreted_only_search_stops_where_the_compiled_kernels_would_take_over():
    """The same search as far as it goes (the auto portfolio asks the symbolic engine there)."""
    from pnc.analysis import kernel
    from pnc.analysis.reachability import INTERPRETED

    k = 10  # toggles of two places and two transitions: 1,024 markings, a few more than run interpreted
    pre = np.kron(np.eye(k, dtype=np.int64), np.eye(2, dtype=np.int64))
    post = np.kron(np.eye(k, dtype=np.int64), np.array([[0, 1], [1, 0]]))
    net = Net.build("toggles", [f"p{i}" for i in range(2 * k)], [f"t{i}" for i in range(2 * k)], pre, post,
                    m0=np.array([1, 0] * k))
    limit = kernel.interpreted_states(2 * k, 2 * k)
    full, early = explore(net), explore(net, interpreted_only=True)
    assert full.complete and full.n_states == 2 ** k > limit
    assert (early.complete, early.stop_reason) == (False, INTERPRETED) and limit <= early.n_states < full.n_states
    for s in range(early.n_states):
        assert (early.marking(s) == full.marking(s)).all() and early.path(s) == full.path(s)


def test_the_first_round_without_numba_stops_where_its_budget_of_work_runs_out(monkeypatch):
    """levels.first_round, the search without numba, as far as its budget of work goes: the same
    markings at the same BFS depths as the compiled search (the auto portfolio asks the symbolic
    engine there); within the budget, the whole state space."""
    from pnc.analysis import levels
    from pnc.analysis.reachability import INTERPRETED

    k = 10  # toggles of two places and two transitions: 1,024 markings
    pre = np.kron(np.eye(k, dtype=np.int64), np.eye(2, dtype=np.int64))
    post = np.kron(np.eye(k, dtype=np.int64), np.array([[0, 1], [1, 0]]))
    net = Net.build("toggles", [f"p{i}" for i in range(2 * k)], [f"t{i}" for i in range(2 * k)], pre, post,
                    m0=np.array([1, 0] * k))
    options = {"max_states": 10_000, "max_memory_mib": 4096, "record_graph": True,
               "bounds": np.ones(2 * k, np.int64), "bounded": np.ones(2 * k, bool)}  # (P-invariants: 1 each)
    full, whole = explore(net), levels.first_round(net, **options)
    assert full.complete and whole.complete and whole.n_states == full.n_states == 2 ** k
    assert whole.n_edges == full.n_edges and whole.extra["explorer"] == "levels"
    monkeypatch.setattr(levels, "LEVEL_WORK", 2_000)
    early = levels.first_round(net, **options)
    assert (early.complete, early.stop_reason) == (False, INTERPRETED) and 0 < early.n_states < full.n_states
    depth = {tuple(full.marking(s)): len(full.path(s)) for s in range(full.n_states)}
    for s in range(early.n_states):
        assert depth[tuple(early.marking(s))] == len(early.path(s))
    unproven = levels.first_round(net, **{**options, "bounded": np.zeros(2 * k, bool)})
    assert "explorer" not in unproven.extra  # not proven bounded: the interpreted kernels, which find pumping


def _replayed(net: Net, path: list[int]) -> np.ndarray:
    marking = np.array(net.m0)
    for t in path:
        assert net.fireable(marking)[t]
        marking = net.fire(marking, t)
    return marking


@settings(max_examples=60, deadline=None)
@given(nets(), st.integers(1, 400))
def test_the_level_explorer_finds_the_compiled_explorers_state_space(net, max_states):
    """pnc.analysis.levels against the kernels: the same markings, edges, dead states and
    depths (BFS both), each path a firing sequence to its marking, the same stop at --max-states."""
    from pnc.analysis import levels

    mine = levels.explore(net, max_states=max_states, record_graph=True, work=10**9)
    if not mine.complete:
        theirs = explore(net, max_states=max_states)
        assert mine.stop_reason == "max-states" and mine.n_states == max_states
        assert not theirs.complete and theirs.stop_reason in ("max-states", "unbounded")
        return
    theirs = explore(net, max_states=10_000)  # (the kernels stop where the store might fill: no room left)
    assert theirs.complete and mine.n_states == theirs.n_states
    assert mine.n_edges == theirs.n_edges and len(mine.dead_states) == len(theirs.dead_states)
    assert (mine.place_max == theirs.place_max).all() and mine.max_token_sum == theirs.max_token_sum
    assert (mine.fired == theirs.fired).all()
    depth = {tuple(theirs.marking(s)): len(theirs.path(s)) for s in range(theirs.n_states)}
    for s in range(mine.n_states):
        assert (_replayed(net, mine.path(s)) == mine.marking(s)).all()
        assert depth[tuple(mine.marking(s))] == len(mine.path(s))
    successors = {tuple(mine.marking(s)): sorted(tuple(mine.marking(int(t))) for t in
                                                  mine.successors[mine.indptr[s]:mine.indptr[s + 1]])
                  for s in range(mine.n_states)}
    for s in range(theirs.n_states):
        assert successors[tuple(theirs.marking(s))] == sorted(
            tuple(theirs.marking(int(t))) for t in theirs.successors[theirs.indptr[s]:theirs.indptr[s + 1]])


@settings(max_examples=25, deadline=None)
@given(nets())
def test_interpreted_kernels_equal_the_compiled_ones(net):
    """The explorer's kernels run interpreted below kernel.INTERPRETED_STATES
    and compiled above (pnc.analysis.jit): one code, the same state space."""
    from pnc.analysis import jit, kernel

    jit.compiled(kernel, kernel.KERNELS)  # from here on every explore runs compiled
    compiled = explore(net, max_states=300)
    saved, limit, work = dict(jit._COMPILED), kernel.INTERPRETED_STATES, kernel.INTERPRETED_WORK
    jit._COMPILED.clear()
    kernel.INTERPRETED_STATES = kernel.INTERPRETED_WORK = 10**9
    try:
        interpreted = explore(net, max_states=300)
    finally:
        jit._COMPILED.update(saved)
        kernel.INTERPRETED_STATES, kernel.INTERPRETED_WORK = limit, work
    assert (interpreted.n_states, interpreted.n_edges, interpreted.stop_reason) == \
        (compiled.n_states, compiled.n_edges, compiled.stop_reason)
    for s in range(interpreted.n_states):
        assert (interpreted.marking(s) == compiled.marking(s)).all()
        assert interpreted.path(s) == compiled.path(s)
    assert (np.asarray(interpreted.dead_states) == np.asarray(compiled.dead_states)).all()
