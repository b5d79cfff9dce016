"""The θ_crit map search (issue 22, target 2): the points of a chunk in a checkerboard, each
odd one after its solved neighbours, its scan landing on their brackets
(:mod:`hingeless.analyses.critical_map`, :class:`hingeless.analyses.scan.MapScan`).

The references are independent of the map search: closed-form synthetic roots, the scan
over every grid point, and the one-point :func:`search_critical_pitch` of each point.
"""

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from hingeless.analyses import continuation, lockstep, requests
from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.analyses.continuation import (LIGHT_JACOBIAN_ORDER, light_step,
                                             reference_start)
from hingeless.analyses.critical import CriticalOutcome, landings_of, search_critical_pitch
from hingeless.analyses.linear import UNSTABLE_TOLERANCE
from hingeless.analyses.scan import (MAP_PASSED, MAP_REACH, MAP_STRIDE, MapScan,
                                     _map_stride, _map_strides, references_at,
                                     scan_crossing)
from hingeless.analyses.critical_map import _check_steps, _missed_landings
from hingeless.analyses.requests import EigenvaluesStep, drive
from hingeless.errors import ConvergenceError, ParameterError
from hingeless.studies import sweeps
from hingeless.studies.points import map_seeds

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_critical import _kink, _swap  # noqa: E402  (the same synthetic roots)

TOLERANCE = 1e-8  # the refinement tolerance of critical_pitch [rad]
GRID = np.round(np.linspace(0.0, 0.3, 31), 12)


class _Point:
    def __init__(self, theta, values):
        self.theta = theta
        self.eigenvalues = values


def _scan(roots, thetas=GRID, map_scan=None, max_stride=1, shuffle=False):
    rng = np.random.default_rng(7)

    def evaluate(theta, index):
        values = roots(theta)
        return _Point(theta, values[rng.permutation(len(values))] if shuffle else values)
    return scan_crossing(thetas, evaluate, max_stride=max_stride, map_scan=map_scan)


# The bubble of tests/test_critical.py: flat to θ = 0.04, unstable only on
# (0.0835, 0.0925), which only the grid point 0.09 sees:
#   Re a(θ) = 1e-4 − 5 (max(θ, 0.04) − 0.088)²
def _bubble(theta):
    return np.array([1e-4 - 5.0 * (max(theta, 0.04) - 0.088) ** 2 + 1.1j, -0.2 + 2.3j,
                     -0.05 - 0.1 * theta + 0.4j])


@pytest.mark.parametrize("cap", [5, 1])
def test_a_capped_stride_finds_the_bubble_alone(cap):
    """``--scan-stride 5`` (the one-point scan's cap) and 1 find what the default steps
    over, at the grid point every scan of every grid point finds it."""
    capped = _scan(_bubble, map_scan=MapScan(max_stride=cap))
    assert [p.theta for p in capped.bracket[:2]] == pytest.approx([0.08, 0.09])


def test_a_neighbours_bracket_is_where_the_map_scan_finds_a_bubble_it_would_step_over():
    alone = _scan(_bubble, map_scan=MapScan())
    assert alone.bracket is None  # flat, then up and down within one stride of 10: missed
    # A neighbour that crossed there (the bubble's own scan over every grid point):
    neighbour = CriticalOutcome(_scan(_bubble), 0)
    assert landings_of(neighbour, GRID) == (8, 9)
    seeded = _scan(_bubble, map_scan=MapScan(landings=(8, 9)))
    low, high, _, s_high = seeded.bracket
    assert (low.theta, high.theta) == pytest.approx((0.08, 0.09))
    assert s_high == pytest.approx(_bubble(0.09)[0])
    assert seeded.evaluations < len(GRID[GRID <= 0.09])


# Swap and kink (tests/test_critical.py): a crosses Re s = 0 at θ = 0.125 while b falls
# through its frequency (swap) or is kinked next to it (kink), inside the bracketing step;
# imported from there.

# A root flat at Re s = −0.02, then rising linearly from θ = 0.1 to cross at 0.1333:
# a long stride overshoots it and must go back.
def _ramp(theta):
    return np.array([-0.02 + 0.6 * max(theta - 0.1, 0.0) + 0.9j,
                     -0.001 - 0.002 * theta + 1.7j, -0.3 + 3.1j])


@pytest.mark.parametrize("roots", [_swap, _kink, _ramp], ids=["swap", "kink", "ramp"])
def test_the_map_scan_brackets_as_the_scan_of_every_grid_point(roots):
    fast = _scan(roots, map_scan=MapScan(), shuffle=True)
    every = _scan(roots, shuffle=True)
    assert [p.theta for p in fast.bracket[:2]] == [p.theta for p in every.bracket[:2]]
    np.testing.assert_allclose(fast.bracket[2:], [roots(every.bracket[0].theta)[0],
                                                  roots(every.bracket[1].theta)[0]])
    end = fast.bracket[1].theta
    skipped = [t for t in GRID if t <= end and not np.isclose(fast.visited, t).any()]
    assert skipped and all((roots(t).real < -UNSTABLE_TOLERANCE).all() for t in skipped)
    assert fast.evaluations < every.evaluations


def test_a_stride_that_went_back_visits_every_grid_point_it_skipped():
    # The ramp, by hand: at 0.11 Re s = −0.014, its rate over 0.01 → 0.11 is 0.06 and its
    # curvature (0.06 − 0) / 0.055 = 1.09, so the bound −0.014 + 0.12 Δθ + 1.09 Δθ² < 0
    # allows 7 grid steps: 0.18, unstable (+0.028). Back to 0.11, then every grid point:
    # 0.12, 0.13 (−0.002), 0.14 (+0.004).
    fast = _scan(_ramp, map_scan=MapScan())
    assert fast.visited == pytest.approx([0.0, 0.01, 0.11, 0.18, 0.12, 0.13, 0.14])
    assert [p.theta for p in fast.bracket[:2]] == pytest.approx([0.13, 0.14])


# A ramp crossing at 0.15, and a second root unstable only at the grid point 0.12:
#   Re b(θ) = 1e-4 − 50 (max(θ, 0.11) − 0.12)²
def _ramp_and_bubble(theta):
    return np.array([-0.02 + 0.4 * max(theta - 0.1, 0.0) + 0.9j,
                     1e-4 - 50.0 * (max(theta, 0.11) - 0.12) ** 2 + 1.7j, -0.3 + 3.1j])


@pytest.mark.parametrize("max_stride", [MAP_STRIDE, 5])
def test_inside_a_stride_that_went_back_the_first_unstable_grid_point_is_found(max_stride):
    """A stride whose end is unstable proves its bound wrong over the grid points it
    skipped, so they are visited one by one: halving the stride there (the map scan
    before) stepped from 0.11 over the bubble at 0.12 and bracketed the ramp at
    [0.15, 0.16], a critical pitch 0.04 rad too high."""
    fast = _scan(_ramp_and_bubble, map_scan=MapScan(max_stride=max_stride))
    every = _scan(_ramp_and_bubble)
    assert [p.theta for p in every.bracket[:2]] == pytest.approx([0.11, 0.12])
    assert [p.theta for p in fast.bracket[:2]] == pytest.approx([0.11, 0.12])
    assert fast.bracket[3] == pytest.approx(_ramp_and_bubble(0.12)[1])


def test_the_stride_bound_takes_a_roots_curvature():
    thetas = np.round(np.arange(0.0, 0.61, 0.01), 12)
    values = np.array([-0.01 + 1j, -0.2 + 2j])
    rates = np.array([0.01, 0.0])
    flat = _map_stride(thetas, 0, values, rates, np.array([0.0, 0.0]), MAP_STRIDE)
    bent = _map_stride(thetas, 0, values, rates, np.array([5.0, 0.0]), MAP_STRIDE)
    # Re s + 2 ρ Δθ + κ Δθ² < 0: Δθ < 0.5 without κ (the cap); with κ = 5, Δθ < 0.0429
    assert (flat, bent) == (MAP_STRIDE, 4)
    assert _map_stride(thetas, 0, values, np.array([np.nan, 0.0]), np.zeros(2), 10) == 1


def _stride_by_the_rule(thetas, position, values, rates, bends, cap):
    """The stride rule written out stride by stride, longest first (the reference)."""
    values = np.asarray(values)
    if cap <= 1 or not values.size or not np.isfinite(rates).all():
        return 1
    if values.real.max() >= -UNSTABLE_TOLERANCE:
        return 1
    for stride in range(min(cap, len(thetas) - 1 - position), 1, -1):
        distance = thetas[position + stride] - thetas[position]
        bound = values.real + distance * (2.0 * np.maximum(rates, 0.0))
        if bends is not None:
            bound = bound + distance * distance * np.where(
                np.isfinite(bends), np.maximum(bends, 0.0), 0.0)
        if bound.max() < -UNSTABLE_TOLERANCE:
            return stride
    return 1


def test_the_strides_of_several_caps_at_once_are_the_rules_stride_by_stride():
    """The bound made once for the scan's own cap and the reach (the rows of all strides
    together) gives each cap the stride the rule's loop gives, on roots that allow the
    longest stride, none, or one in between, with unknown and infinite curvatures, near
    the grid's end, and with caps of 0, 1 and 2."""
    thetas = np.linspace(0.0, 0.6, 61)
    rng = np.random.default_rng(22)
    strides = set()
    for trial in range(400):
        roots = int(rng.integers(1, 12))
        values = -rng.uniform(1e-9, 0.05, roots) * rng.choice([1.0, 1e-3], roots) \
            + 1j * rng.uniform(0.0, 5.0, roots)
        rates = rng.normal(0.0, 0.05, roots) * rng.choice([0.0, 1.0, 10.0], roots)
        bends = rng.normal(0.0, 2.0, roots)
        bends[rng.random(roots) < 0.2] = rng.choice([np.nan, np.inf, -np.inf])
        position = int(rng.integers(0, 60))
        for caps in ((MAP_STRIDE, MAP_REACH * MAP_STRIDE), (MAP_STRIDE, 0), (2, 1), (7, 30)):
            for curved in (bends, None):
                got = _map_strides(thetas, position, values, rates, curved, caps)
                want = tuple(_stride_by_the_rule(thetas, position, values, rates, curved,
                                                 cap) for cap in caps)
                assert got == want, (trial, caps)
                strides.update(got)
    assert {1, 2, MAP_STRIDE, MAP_REACH * MAP_STRIDE} <= strides and len(strides) > 20


def test_map_seeds_are_a_checkerboard_within_the_chunk():
    shape = (3, 4)
    seeds = map_seeds(list(range(12)), shape)
    for flat, row in enumerate(seeds):
        i, j = divmod(flat, 4)
        if (i + j) % 2 == 0:
            assert row == ()
        else:
            near = {(i + di) * 4 + j + dj for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1))
                    if 0 <= i + di < 3 and 0 <= j + dj < 4}
            assert set(row) == near
    chunk = list(range(5, 9))  # a chunk of the middle: neighbours outside it are not seeds
    assert map_seeds(chunk, shape) == [(), (0, 2), (), ()]  # 6 after 5 and 7


def test_a_point_is_checked_at_a_later_neighbours_bracket_it_passed_over():
    first = _scan(_bubble, map_scan=MapScan())  # ran first: stepped over the bubble
    later = CriticalOutcome(_scan(_bubble), 0)  # its neighbour, after it: crossed at 0.09
    outcomes = [CriticalOutcome(first, first.evaluations), later]
    missed = _missed_landings(outcomes, [(), (0,)], GRID)
    assert missed == {0: ((8, 9), (8, 9))}
    asked = []
    unstable = drive(_check_steps(None, outcomes[0], missed[0][0], GRID),
                     lambda r: asked.append((r.theta, len(r.history))) or _Point(
                         r.theta, _bubble(r.theta)))
    # 0.08 stable, 0.09 not: searched again (by map_outcomes), landing there.
    assert unstable is True and [t for t, _ in asked] == pytest.approx([0.08, 0.09])
    assert all(depth >= 1 for _, depth in asked)
    assert outcomes[0].evaluations == first.evaluations + 2


def test_a_landing_checked_in_an_earlier_round_is_not_missed_again():
    # map_outcomes checks in rounds until no landing is left; a grid point checked once
    # (stable there) is not asked again, so the rounds end.
    first = _scan(_bubble, map_scan=MapScan())
    later = CriticalOutcome(_scan(_bubble), 0)
    outcomes = [CriticalOutcome(first, first.evaluations), later]
    assert _missed_landings(outcomes, [(), (0,)], GRID, [{8, 9}, set()]) == {}
    assert _missed_landings(outcomes, [(), (0,)], GRID, [{8}, set()]) == {0: ((9,), (8, 9))}


# ------------------------------------------------------------------- on the blade (N = 6)
# seed-eq15 over lambda_lag × kappa, values of the 12 × 12 map of benchmarks/speed.py:
# lag 2 crosses at lambda_lag = 0.036, lag 3 at 0.053 and 0.069, one point does not cross.
LAGS = np.linspace(0.02, 0.2, 12)
KAPPAS = np.linspace(0.001, 0.006, 12)


def _same_as_one_point(equations, result, **filters):
    single = search_critical_pitch(equations, 0.0, 0.6, **filters)
    if single.theta_crit is None:
        assert result.theta_crit is None
    else:
        assert result.theta_crit == pytest.approx(single.theta_crit, abs=TOLERANCE)
        assert result.frequency == pytest.approx(single.frequency, abs=1e-8)
    assert (result.name, result.label) == (single.name, single.label)
    assert [r.name for r in result.unstable_at_start] == \
        [r.name for r in single.unstable_at_start]
    assert [(t, r.name) for t, r in result.excluded] == \
        [(pytest.approx(t, abs=1e-12), r.name) for t, r in single.excluded]
    return single


def test_a_map_whose_critical_root_changes_across_the_plane():
    grid = {"lambda_lag": LAGS[1:4], "kappa": KAPPAS[5:8]}
    ds = sweeps.sweep("seed-eq15", grid, critical=True, theta_range=(0.0, 0.6))
    names = set()
    for lag in grid["lambda_lag"]:
        for kappa in grid["kappa"]:
            point = ds.sel(lambda_lag=lag, kappa=kappa)
            single = search_critical_pitch(
                build_equations("seed-eq15", lambda_lag=lag, kappa=kappa), 0.0, 0.6)
            if single.theta_crit is None:
                assert np.isnan(point.theta_crit)
                continue
            assert float(point.theta_crit) == pytest.approx(single.theta_crit, abs=TOLERANCE)
            assert float(point.frequency) == pytest.approx(single.frequency, abs=1e-8)
            assert str(point["name"].values) == single.name
            names.add(single.name)
    assert names == {"lag 2", "lag 3"} and np.isnan(ds.theta_crit.values).sum() == 1


def test_a_second_root_crossing_below_the_neighbours_theta_crit_is_found():
    case = resolve_case("seed-eq15")
    neighbour, point = (build_equations(case.replace(lambda_lag=LAGS[4], kappa=k))
                        for k in KAPPAS[7:9])
    stats = {}
    first, second = lockstep.critical_points([neighbour, point], 0.0, 0.6, seeds=[(), (0,)],
                                             stats=stats)
    one = _same_as_one_point(neighbour, first)
    two = _same_as_one_point(point, second)
    # The neighbour's lag 4 crosses at 0.286; the point's lag 3, at 0.272, below it.
    assert (one.name, two.name) == ("lag 4", "lag 3")
    assert two.theta_crit < one.theta_crit - 0.01
    assert second.evaluations < two.evaluations  # the map scan's strides are longer
    # The other order: the point first, the neighbour after it, landing on its bracket.
    again = lockstep.critical_points([point, neighbour], 0.0, 0.6, seeds=[(), (0,)])
    assert [r.name for r in again] == ["lag 3", "lag 4"]
    assert again[1].theta_crit == pytest.approx(one.theta_crit, abs=TOLERANCE)


def _light_path(equations, thetas):
    out = []
    for theta in thetas:
        out.append(light_step(equations, theta, tuple(out[-3:])))
    return out


def _neighbours_paths():
    """Two neighbours of the 12 x 12 map's lambda_lag axis and their light paths: the
    point's to 0.11, the neighbour's on to 0.26 (a stride of 15 grid steps)."""
    case = resolve_case("seed-eq15", modes=2)
    eqs, near = (build_equations(case.replace(lambda_lag=lag, kappa=0.003))
                 for lag in (0.1, 0.1 + 0.18 / 11))
    thetas = (0.0, 0.01, 0.11, 0.26)
    return eqs, near, _light_path(eqs, thetas[:3]), _light_path(near, thetas)


def test_a_point_that_is_its_own_reference_starts_newton_at_its_solution():
    # The limit of reference_start: a reference with the point's own parameters misses
    # its prediction by exactly the point's own error, so the start is the solution.
    eqs = build_equations("seed-eq15", modes=2, lambda_lag=0.1, kappa=0.003)
    history = _light_path(eqs, (0.0, 0.01, 0.11))
    plain = light_step(eqs, 0.26, tuple(history))
    z, jacobian = reference_start(0.26, history, [(plain, *history)])
    assert np.allclose(z, np.append(plain.equilibrium.coordinates, plain.equilibrium.inflow),
                       rtol=0, atol=1e-15)
    assert np.allclose(jacobian, plain.static_jacobian, rtol=0, atol=1e-15)
    again = light_step(eqs, 0.26, tuple(history), [(plain, *history)])
    assert again.equilibrium.iterations == 0


def test_a_neighbours_reference_reaches_the_same_equilibrium_one_point_and_batched():
    # Two neighbours of the 12 x 12 map's lambda_lag axis: a stride of 15 grid steps from
    # (0, 0.01, 0.11), the start corrected by the neighbour's own path.
    eqs, near, history, other = _neighbours_paths()
    references = ((other[3], *other[:3]),)
    plain = light_step(eqs, 0.26, tuple(history))  # the continuation along θ alone
    request = EigenvaluesStep(eqs, 0.26, tuple(history), references)
    alone = request.solve()
    engine = lockstep.LockstepEngine([eqs, near])
    batched = engine.answer([request, EigenvaluesStep(near, 0.26, tuple(other[:3]))])[0]
    for step in (alone, batched):
        assert np.allclose(step.equilibrium.coordinates, plain.equilibrium.coordinates,
                           rtol=0, atol=1e-12)
        assert np.allclose(step.eigenvalues, plain.eigenvalues, rtol=0, atol=1e-10)
        assert step.equilibrium.iterations < plain.equilibrium.iterations
    # The batch's Newton takes Broyden's update (LockstepPath.newton): from the same
    # start, without it, the one-point chord's iterations; with it, those of the batch.
    start = engine.main._starts([0], [request], lockstep.LIGHT_JACOBIAN_ORDER)
    for broyden, step in ((False, alone), (True, batched)):
        its = engine.main.solve([0], [0.26], start, broyden=broyden)[2][0]
        assert its == step.equilibrium.iterations


def test_a_references_error_kept_for_the_next_point_is_the_same_bit_for_bit():
    # reference_start's ``known``: a neighbour's error made once, by θ and the identity of
    # its results, gives the start it gives made afresh; another result with the same
    # numbers in another object is made afresh, not taken from the dict.
    eqs, near, history, other = _neighbours_paths()
    references = ((other[3], *other[:3]),)
    plain = reference_start(0.26, history, references)
    known = {}
    first = reference_start(0.26, history, references, known)
    assert len(known) == 1
    (key, (held, made)), = known.items()
    assert all(a is b for a, b in zip(held, references[0]))
    assert np.array_equal(made[0], np.append(other[3].equilibrium.coordinates,
                                             other[3].equilibrium.inflow)
                          - continuation._prediction(0.26, other[:3]))
    second = reference_start(0.26, history, references, known)
    for z, jacobian in (first, second):
        assert np.array_equal(z, plain[0]) and np.array_equal(jacobian, plain[1])
    twin = dataclasses.replace(other[3])  # equal numbers, another object
    known[(0.26,) + tuple(id(r) for r in (twin, *other[:3]))] = (held, tuple(
        np.zeros_like(m) for m in made))  # a stale entry under the twin's id
    z, jacobian = reference_start(0.26, history, ((twin, *other[:3]),), known)
    assert np.array_equal(z, plain[0]) and np.array_equal(jacobian, plain[1])


def test_the_starts_made_for_a_round_at_once_are_each_points_own_bit_for_bit():
    # LockstepPath._starts: the common cases (three solved steps with tangents, two, one)
    # stacked, with and without references (one refused; the references' errors of each
    # kind made at once too, continuation.reference_errors), the others (no step) point by
    # point; every start the one-point _start's, to the byte.
    eqs, near, history, other = _neighbours_paths()
    path = lockstep.LockstepPath([eqs, near])
    jumped = dataclasses.replace(other[3], equilibrium=dataclasses.replace(
        other[3].equilibrium, coordinates=other[3].equilibrium.coordinates + 1.0))
    requests_ = [EigenvaluesStep(eqs, 0.26, tuple(history)),
                 EigenvaluesStep(near, 0.26, tuple(other[:3])),
                 EigenvaluesStep(eqs, 0.26, tuple(history), ((other[3], *other[:3]),)),
                 EigenvaluesStep(eqs, 0.26, tuple(history), ((jumped, *other[:3]),)),
                 EigenvaluesStep(eqs, 0.21, tuple(history[1:])),
                 EigenvaluesStep(near, 0.41, tuple(other[1:])),
                 EigenvaluesStep(eqs, 0.26, tuple(history[1:])),
                 EigenvaluesStep(eqs, 0.26, tuple(history[1:]), ((other[3], *other[1:3]),)),
                 EigenvaluesStep(eqs, 0.23, tuple(history[2:])),
                 EigenvaluesStep(near, 0.25, tuple(other[2:3])),
                 EigenvaluesStep(eqs, 0.26, tuple(history[2:]), ((other[3], other[2]),)),
                 EigenvaluesStep(eqs, 0.26, tuple(history[2:])),
                 EigenvaluesStep(eqs, 0.0, ()),
                 EigenvaluesStep(near, 0.11, tuple(other[:2]), ((history[2], *history[:2]),)),
                 EigenvaluesStep(near, 0.11, tuple(other[1:2]), ((history[2], history[1]),))]
    points = [0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1]
    got = path._starts(points, requests_, LIGHT_JACOBIAN_ORDER)
    path._reference_errors.clear()  # the one-point starts make their own errors
    for p, request, (z, jacobian) in zip(points, requests_, got):
        want_z, want_jacobian = path._start(p, request.theta, request.history,
                                            LIGHT_JACOBIAN_ORDER, request.references)
        assert z.tobytes() == want_z.tobytes()
        assert (jacobian is None) == (want_jacobian is None)
        assert jacobian is None or jacobian.tobytes() == want_jacobian.tobytes()
    assert not np.array_equal(got[2][0], got[0][0])  # the reference corrects the start
    assert np.array_equal(got[3][0], got[0][0])  # refused: the prediction alone
    assert not np.array_equal(got[7][0], got[6][0])  # corrected from two steps
    assert not np.array_equal(got[10][0], got[11][0])  # and from one
    assert got[12][1] is None  # from the undeformed blade: the exact Jacobian


def test_a_reference_on_another_path_is_refused():
    # A neighbour whose solution at θ is off its own prediction by more than this point's
    # whole predicted step (as if its continuation had reached another equilibrium): no
    # reference start, the continuation's own, bit for bit, one point and batched.
    eqs, near, history, other = _neighbours_paths()
    state = continuation._state
    step = np.linalg.norm(continuation._prediction(0.26, history) - state(history[-1]))
    error = state(other[3]) - continuation._prediction(0.26, other[:3])
    assert np.linalg.norm(error) < 0.5 * step  # the true neighbour: taken
    assert reference_start(0.26, history, ((other[3], *other[:3]),)) is not None
    shift = np.zeros(len(error))
    shift[0] = 2.0 * step  # the neighbour's error now more than the step
    jumped = dataclasses.replace(other[3], equilibrium=dataclasses.replace(
        other[3].equilibrium, coordinates=other[3].equilibrium.coordinates + shift[:-1]))
    references = ((jumped, *other[:3]),)
    assert reference_start(0.26, history, references) is None
    plain = light_step(eqs, 0.26, tuple(history))
    alone = light_step(eqs, 0.26, tuple(history), references)
    engine = lockstep.LockstepEngine([eqs, near])
    batched, = engine.answer([EigenvaluesStep(eqs, 0.26, tuple(history), references),
                              EigenvaluesStep(near, 0.26, tuple(other[:3]))])[:1]
    unreferenced = lockstep.LockstepEngine([eqs, near]).answer([
        EigenvaluesStep(eqs, 0.26, tuple(history)),
        EigenvaluesStep(near, 0.26, tuple(other[:3]))])[0]
    assert np.array_equal(alone.equilibrium.coordinates, plain.equilibrium.coordinates)
    assert np.array_equal(alone.eigenvalues, plain.eigenvalues)
    assert np.array_equal(batched.equilibrium.coordinates,
                          unreferenced.equilibrium.coordinates)
    assert np.array_equal(batched.eigenvalues, unreferenced.eigenvalues)


def test_a_reference_start_that_does_not_converge_falls_back_on_the_continuation(
        monkeypatch):
    eqs = build_equations("seed-eq15", modes=2, lambda_lag=0.1, kappa=0.003)
    history = _light_path(eqs, (0.0, 0.01, 0.11))
    plain = light_step(eqs, 0.26, tuple(history))
    original = continuation.solve_equilibrium

    def failing(*args, **kwargs):  # the reference start's Newton (continuation's own)
        raise ConvergenceError("equilibrium did not converge at theta = 0.26 rad")

    monkeypatch.setattr(continuation, "solve_equilibrium", failing)
    again = light_step(eqs, 0.26, tuple(history), [(plain, *history)])
    monkeypatch.setattr(continuation, "solve_equilibrium", original)
    assert np.array_equal(again.equilibrium.coordinates, plain.equilibrium.coordinates)
    assert np.array_equal(again.eigenvalues, plain.eigenvalues)


def test_a_map_point_whose_batched_newton_fails_goes_on_alone_from_its_references(
        monkeypatch):
    # A 3 x 3 map; the middle of its left column (index 3, after its three neighbours)
    # has its batched Newton "fail": its steps are made one at a time, from its
    # neighbours' references, with the same outcome.
    equations = [build_equations("seed-eq15", modes=2, lambda_lag=lag, kappa=kappa)
                 for lag in (0.02, 0.03, 0.04) for kappa in (0.002, 0.0025, 0.003)]
    seeds = map_seeds(range(9), (3, 3))
    assert seeds[3] == (0, 6, 4)
    original = lockstep.LockstepPath.newton

    def flaky(self, index, z, theta, jacobian, **rules):
        z, norm, its, ok = original(self, index, z, theta, jacobian, **rules)
        return z, norm, its, ok & (np.asarray(index) != 3)

    monkeypatch.setattr(lockstep.LockstepPath, "newton", flaky)
    alone = []
    original_step = requests.light_step
    monkeypatch.setattr(requests, "light_step", lambda eqs, *request: alone.append(
        (eqs, len(request))) or original_step(eqs, *request))
    together = lockstep.critical_points(equations, 0.0, 0.6, seeds=seeds)
    # With references where its neighbours solved the same grid points (0.01 and 0.11;
    # its later strides are its own):
    assert sum(eqs is equations[3] and n == 3 for eqs, n in alone) >= 2
    for eqs, result in zip(equations, together):
        _same_as_one_point(eqs, result)


def test_references_are_the_neighbours_that_solved_every_grid_point_of_the_step():
    a, b = {0: "a0", 1: "a1", 11: "a11"}, {0: "b0", 11: "b11"}
    assert references_at((a, b), 11, (0, 1)) == (("a11", "a0", "a1"),)
    assert references_at((a, b), 11, (0,)) == (("a11", "a0"), ("b11", "b0"))
    assert references_at((a, b), 11, (None, 0)) == ()  # off the grid: none
    assert references_at((a, b), 26, (0, 1)) == ()


def test_the_map_search_refuses_bad_seeds():
    equations = [build_equations("seed-eq15", modes=2, lambda_lag=v) for v in (0.05, 0.1)]
    with pytest.raises(ParameterError, match="circle"):
        lockstep.critical_points(equations, 0.0, 0.1, seeds=[(1,), (0,)])
    with pytest.raises(ParameterError, match="seeds"):
        lockstep.critical_points(equations, 0.0, 0.1, seeds=[()])
    with pytest.raises(ParameterError, match="map_stride"):
        lockstep.critical_points(equations, 0.0, 0.1, seeds=[(), (0,)], map_stride=0)


# The points of tests/test_critical_lockstep.py (N = 2): unstable at the start, crossing
# just above it, stable throughout; with the filters, roots excluded at their first grid
# point. Seeds across them as a map's would be.
POINTS = [dict(lambda_lag=lag, kappa=kappa, precone=pc) for lag, kappa, pc in [
    (0.05, 0.001, 0.05), (0.03, 0.001, 0.05), (0.1, 0.001, 0.05), (0.15, 0.002, 0.1),
    (0.2, 0.004, 0.0), (0.02, 0.002, 0.0), (0.1, 0.006, 0.1)]]


@pytest.mark.parametrize("filters", [{}, {"band": (0.5, 2.0)}, {"min_growth": 2e-3}])
def test_the_map_search_with_filters_equals_critical_pitch(filters):
    equations = [build_equations("seed-eq15", modes=2, **p) for p in POINTS]
    seeds = [(), (0,), (), (2, 4), (), (4, 6), ()]
    together = lockstep.critical_points(equations, 0.0, 0.6, seeds=seeds, **filters)
    excluded = 0
    for eqs, result in zip(equations, together):
        excluded += len(_same_as_one_point(eqs, result, **filters).excluded)
    assert excluded or "min_growth" not in filters  # min_growth excludes lag 1 somewhere


# ------------------------------------------------ seeded scans: the neighbours' grid points
def _flat(theta):
    return np.array([-0.002 - 0.001 * theta + 1.1j, -0.2 + 2.3j, -0.05 - 0.1 * theta + 0.4j])


def test_a_seeded_scan_strides_onto_its_neighbours_grid_points():
    neighbour = _scan(_flat, map_scan=MapScan())  # 0 → 0.01, then at most 10 times that
    assert [round(t / 0.01) for t in neighbour.visited] == [0, 1, 11, 26, 30]
    seeded = _scan(_flat, map_scan=MapScan(neighbours=(neighbour.solved,)))
    visited = [round(t / 0.01) for t in seeded.visited]
    # Its own first step (its roots' rates), then each stride ends on a grid point the
    # neighbour solved (Newton from its references) and passes over at most MAP_PASSED
    # (2) of them, at most MAP_REACH × MAP_STRIDE grid steps: over 0.11 and 0.26 to 0.3.
    assert visited == [0, 1, 30]
    for low, high in zip(visited[1:], visited[2:]):
        assert high in neighbour.solved and high - low <= MAP_REACH * MAP_STRIDE
        assert sum(low < k < high for k in neighbour.solved) <= MAP_PASSED
    assert seeded.bracket is None and seeded.evaluations < neighbour.evaluations
    capped = _scan(_flat, map_scan=MapScan(max_stride=1, neighbours=(neighbour.solved,)))
    assert len(capped.visited) == len(GRID)  # --scan-stride 1: every grid point


# A map of closed-form roots whose critical root changes across the plane: over (μ, ν) in
# [0, 1]², a = −0.01 + 0.5 max(θ − θa + 0.02, 0) crosses Re s = 0 at θa = 0.1012 + 0.15 μ,
# b = −0.004 + 0.2 max(θ − θb + 0.02, 0) at θb = 0.2837 − 0.15 ν; the first of them is
# critical (a where μ + ν < 1.2215, b beyond), so along that line a point's a crosses
# below its neighbour's θ_crit, which is b's.
def _crossings(mu, nu):
    return 0.1012 + 0.15 * mu, 0.2837 - 0.15 * nu


class _Plane:
    """The "equations" of a point of the closed-form map: its roots at θ."""

    def __init__(self, mu, nu):
        self.theta_a, self.theta_b = _crossings(mu, nu)

    def __call__(self, theta):
        return np.array([-0.01 + 0.5 * max(theta - self.theta_a + 0.02, 0.0) + 1.1j,
                         -0.004 + 0.2 * max(theta - self.theta_b + 0.02, 0.0) + 1.7j,
                         -0.2 + 3.1j])


def _closed_form_slope(roots, theta, value, h=1e-7):
    """ds/dθ of the closed-form root of ``roots`` at θ nearest ``value``: a central
    difference, exact away from a kink for these linear and quadratic roots (at a kink, the
    mean of the two sides, which Newton's safeguard takes as any other slope)."""
    j = int(np.argmin(np.abs(roots(theta) - value)))
    return (roots(theta + h)[j] - roots(theta - h)[j]) / (2.0 * h)


class _Engine:
    """A lockstep engine's interface answering every request from closed-form roots: the
    light analyses' roots, and the refinement's root slopes."""

    def __init__(self, points):
        self.main = type("Main", (), {"single": points})()
        self.asked = 0

    def answer(self, asked):
        self.asked += len(asked)
        return [np.array([_closed_form_slope(r.equations, a.theta, v)
                          for a, v in zip(r.analyses, r.values)])
                if r.kind == "slope" else _Point(r.theta, r.equations(r.theta))
                for r in asked]


def test_a_closed_form_map_whose_critical_root_changes_is_searched_as_every_grid_point():
    from hingeless.analyses.critical import critical_steps
    from hingeless.analyses.critical_map import map_outcomes

    shape = (7, 7)
    grid = [(mu, nu) for mu in np.linspace(0.0, 1.0, 7) for nu in np.linspace(0.0, 1.0, 7)]
    points = [_Plane(mu, nu) for mu, nu in grid]
    options = dict(step=0.01, tolerance=TOLERANCE, band=None, min_growth=0.0)
    engine = _Engine(points)
    found = map_outcomes(engine, map_seeds(range(len(points)), shape), 0.0, 0.3,
                         map_stride=MAP_STRIDE, **options)
    every = _Engine(points)
    reference = requests.run([critical_steps(p, 0.0, 0.3, max_stride=1, **options)
                              for p in points], every)
    below = 0
    for flat, (mu, nu) in enumerate(grid):
        outcome, scanned = found[flat], reference[flat]
        exact = min(_crossings(mu, nu))
        critical = 0 if _crossings(mu, nu)[0] < _crossings(mu, nu)[1] else 1
        assert outcome.crossing[0] == pytest.approx(exact, abs=TOLERANCE)
        assert [r.theta for r in outcome.scan.bracket[:2]] == \
            [r.theta for r in scanned.scan.bracket[:2]]
        assert outcome.crossing[1].eigenvalues[outcome.crossing[2]].imag == \
            pytest.approx((1.1, 1.7)[critical])
        i, j = divmod(flat, shape[1])
        for k in [(i + di) * shape[1] + j + dj for di, dj in ((-1, 0), (1, 0), (0, -1), (0, 1))
                  if 0 <= i + di < shape[0] and 0 <= j + dj < shape[1]]:
            if found[k].crossing[0] > exact + 0.01 and \
                    found[k].crossing[2] != outcome.crossing[2]:
                below += 1  # another root, below the neighbour's θ_crit
    assert below >= 5
    assert engine.asked < 0.55 * every.asked  # 470 of the 914 analyses


# A hump above Re s = 0 at a map's corner alone: over the 4 × 4 grid (i, j), the first root
# Re a = −0.03 + w (1.033 θ − 8.61 θ²), w = max(1 − 0.82 (i + 3 − j), 0), is unstable on
# θ = 0.0493 … 0.0707 at the corner (0, 3) (w = 1) and stable elsewhere; at θ = 0 it rises
# at 1.033 w per rad, at the corner's two neighbours (0, 2) and (1, 3) 0.18 of the corner's.
class _Corner:
    def __init__(self, i, j):
        self.weight = max(1.0 - 0.82 * (i + 3 - j), 0.0)

    def __call__(self, theta):
        return np.array([-0.03 + self.weight * (1.033 * theta - 8.61 * theta ** 2) + 1.1j,
                         -0.2 + 2.3j, -0.05 - 0.1 * theta + 0.4j])


def test_a_hump_at_a_corner_alone_is_found_as_by_every_grid_point():
    """A root rising at θ = 0 five times as fast at the corner (0, 3) as at its two
    neighbours, both on one side of it: the corner's scan takes its own first step (its
    rates, not theirs) and finds the crossing that the scan of every grid point finds at
    θ = 0.0493 (the lower root of the hump's parabola), and no other point crosses."""
    from hingeless.analyses.critical import critical_steps
    from hingeless.analyses.critical_map import map_outcomes

    shape = (4, 4)
    points = [_Corner(i, j) for i in range(4) for j in range(4)]
    options = dict(step=0.01, tolerance=TOLERANCE, band=None, min_growth=0.0)
    exact = (1.033 - np.sqrt(1.033 ** 2 - 4 * 8.61 * 0.03)) / (2 * 8.61)  # the lower root
    reference = requests.run([critical_steps(p, 0.0, 0.3, max_stride=1, **options)
                              for p in points], _Engine(points))
    seeds = map_seeds(range(16), shape)
    assert set(seeds[3]) == {2, 7}  # the corner after its neighbours (0, 2) and (1, 3)
    found = map_outcomes(_Engine(points), seeds, 0.0, 0.3, map_stride=MAP_STRIDE, **options)
    for outcomes in (reference, found):
        assert outcomes[3].crossing[0] == pytest.approx(exact, abs=TOLERANCE)
        assert all(o.crossing is None for k, o in enumerate(outcomes) if k != 3)
    assert [round(t, 12) for t in found[3].scan.visited[:2]] == [0.0, 0.01]

