"""A short run of bench/fuzz.py (the long one: `python bench/fuzz.py --count 100000`): hypothesis
picks the mutants; every one is accepted or rejected with a located PncError, none crashes or hangs."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))

import fuzz  # noqa: E402

SEEDS = fuzz.seeds()


@pytest.mark.parametrize("reader", ["dsl", "gpensim", "pnml", "mcc"])
def test_there_are_seeds_for_each_reader(reader):
    assert any(s.reader == reader for s in SEEDS)


@pytest.mark.parametrize("reader", ["dsl", "gpensim", "pnml", "mcc"])
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_mutants_never_crash_a_reader(reader, data):
    import random

    seed = data.draw(st.sampled_from([s for s in SEEDS if s.reader == reader]))
    rng = random.Random(data.draw(st.integers(0, 2 ** 32)))
    text = fuzz.mutate(next(iter(seed.files.values())), reader, rng)
    tally = fuzz.Tally()
    outcome = fuzz.run_mutant(seed, text, tally, timeout=60)
    assert outcome is None, (outcome, tally.tracebacks.get(outcome, ""), list(tally.unlocated_inputs), text[:2000])
