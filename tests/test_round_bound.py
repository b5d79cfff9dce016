"""A round of requests asked at once (requests.Together) is given to the engine with at most
the window's count of one kind and structure in one call: the batches stay bounded however
many steps a generator asks at once, no request of a batch is left alone to the one-point
path by the cut, the answers come back in order, and a θ_crit map whose naming rounds are
cut ends identical to one whose rounds are not."""

from dataclasses import dataclass

import numpy as np
import pytest

from hingeless.analyses import requests
from hingeless.analyses.requests import Request, Together
from hingeless.studies import sweeps


@dataclass(frozen=True, eq=False)
class Step(Request):
    kind = "step"
    equations: object
    value: int

    def solve(self):
        return ("one point", self.value)


@dataclass(frozen=True, eq=False)
class Other(Step):
    kind = "other"


class Recording:
    """An engine that answers every request with its value (batched) and records its
    calls; ``key_of``: the equations stand for the structure."""

    def __init__(self):
        self.calls = []

    def key_of(self, equations):
        return equations

    def answer(self, asked):
        self.calls.append([(type(r).__name__, r.equations, r.value) for r in asked])
        return [("batched", r.value) for r in asked]


def _asking(values, kind=Step, structure="a"):
    made = yield Together(tuple(kind(structure, v) for v in values))
    return list(made)


def test_a_round_within_the_window_is_one_call_as_before():
    engine = Recording()
    results = requests.run([_asking(range(3 * g, 3 * g + 3)) for g in range(4)], engine,
                           window=12)
    assert len(engine.calls) == 1 and len(engine.calls[0]) == 12
    assert results == [[("batched", v) for v in range(3 * g, 3 * g + 3)] for g in range(4)]


def test_a_larger_round_is_cut_into_nearly_equal_parts_in_order():
    """Two generators of 12 steps each and two of 2 (another kind, another structure) at
    window 4: every call holds at most 4 of the large group (24), at least 2 (none alone),
    in the round's order; the small groups come whole in the first call; each generator
    gets its answers in its order."""
    engine = Recording()
    generators = [_asking(range(12 * g, 12 * g + 12)) for g in range(2)]
    generators += [_asking([100, 101], Other), _asking([200, 201], Step, "b")]
    results = requests.run(generators, engine, window=4)
    steps = [[item for item in call if item[:2] == ("Step", "a")] for call in engine.calls]
    assert all(2 <= len(part) <= 4 for part in steps)
    assert [item[2] for part in steps for item in part] == list(range(24))
    first = engine.calls[0]
    assert [item for item in first if item[:2] != ("Step", "a")] == [
        ("Other", "a", 100), ("Other", "a", 101), ("Step", "b", 200), ("Step", "b", 201)]
    assert all(item[:2] == ("Step", "a") for call in engine.calls[1:] for item in call)
    assert results[0] == [("batched", v) for v in range(12)]
    assert results[1] == [("batched", v) for v in range(12, 24)]
    assert results[2] == [("batched", 100), ("batched", 101)]
    assert results[3] == [("batched", 200), ("batched", 201)]


@pytest.mark.parametrize("count, limit", [(5, 4), (9, 4), (7, 3), (1000, 256), (257, 256)])
def test_every_part_is_at_most_the_limit_and_at_least_half_of_it(count, limit):
    engine = Recording()
    answers = requests._bounded_answers(engine, [Step("a", v) for v in range(count)], limit)
    sizes = [len(call) for call in engine.calls]
    assert sum(sizes) == count and max(sizes) <= limit and min(sizes) >= limit // 2
    assert answers == [("batched", v) for v in range(count)]


def test_without_a_window_a_round_is_one_call_and_a_small_window_is_raised():
    """No window, no bound (one generator's steps asked at once stay one batch); a window
    under MIN_BOUND bounds at MIN_BOUND, so that no part is a request alone."""
    engine = Recording()
    requests.run([_asking(range(6))], engine)
    assert [len(call) for call in engine.calls] == [6]
    engine = Recording()
    requests.run([_asking(range(6))], engine, window=1)
    assert [len(call) for call in engine.calls] == [3, 3]
    for count in range(requests.MIN_BOUND + 1, 40):
        engine = Recording()
        requests._bounded_answers(engine, [Step("a", v) for v in range(count)],
                                  requests.MIN_BOUND)
        assert min(len(call) for call in engine.calls) >= 2


def _same(a, b) -> bool:
    if a.keys() != b.keys():
        return False
    for key, x in a.items():
        x, y = np.asarray(x), np.asarray(b[key])
        if x.dtype != y.dtype or x.shape != y.shape or not np.array_equal(
                x, y, equal_nan=x.dtype.kind in "fc"):
            return False
    return True


def test_a_map_chunk_with_its_naming_rounds_cut_is_identical():
    """Chunk 1 of the command line's 40 × 40 θ_crit map (256 points; its naming asks rounds
    of up to 493 steps of 256 generators): its records with the rounds cut at the window,
    as the sweep runs, are those of the rounds given whole, bit for bit (the naming steps'
    last bits move, ~1e-15; the names, θ_crit and every other output do not)."""
    from hingeless.interfaces.cli_sweep import _spec

    spec = _spec("seed-eq15", None, None, None, ["lambda_lag=0.02:0.2:40",
                                                 "kappa=0.001:0.006:40"], True, None,
                 False)[0]
    assert spec.chunk_points == 256
    bounded = requests._bounded_answers
    rounds = []

    def whole(engine, asked, limit):
        rounds.append((len(asked), limit))
        return bounded(engine, asked, 10 ** 9)

    cut = sweeps.run_chunk(spec, 1)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(requests, "_bounded_answers", whole)
        given_whole = sweeps.run_chunk(spec, 1)
    assert max(size for size, _ in rounds) > 256 == max(limit for _, limit in rounds)
    assert len(cut) == len(given_whole) == 256
    assert all(_same(a, b) for a, b in zip(cut, given_whole))
