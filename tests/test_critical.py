"""The critical pitch: a blade unstable at the start of the range is unstable (issue 7.2);
the band and minimum-growth filters; the root matching of the scan against a known answer
(issue 10.3), on synthetic eigenvalues given in closed form.
"""

import numpy as np
import pytest

from hingeless.plots import maps

from hingeless.studies import sweeps
from hingeless.analyses.analysis import build_equations
from hingeless.errors import ParameterError
from hingeless.analyses.stability import (
    MAX_STRIDE,
    UNSTABLE_TOLERANCE,
    search_critical_pitch,
    match_roots,
    scan_crossing,
)
from hingeless.analyses.tracking import track_branches

UNSTABLE_START = dict(precone=0.05, lambda_lag=0.05)  # Greenberg; lag 1 unstable from 0


def test_a_blade_unstable_at_the_start_has_theta_crit_at_the_start():
    result = search_critical_pitch(build_equations("seed-eq15", **UNSTABLE_START), 0.0, 0.6)
    assert result.theta_crit == 0.0 and result.at_start
    assert result.label == "lag" and result.name == "lag 1"
    assert result.frequency == pytest.approx(0.885, abs=1e-3)
    (root,) = result.unstable_at_start
    assert root.real > 0 and root.name == "lag 1"
    record = result.to_dict()
    assert record["theta_crit"] == 0.0 and "range" not in record
    assert record["unstable_at_start"][0]["frequency"] == pytest.approx(0.885, abs=1e-3)
    # The neighbouring blade crosses just above the start.
    near = search_critical_pitch(build_equations("seed-eq15", precone=0.05, lambda_lag=0.04))
    assert near.theta_crit == pytest.approx(0.00135, abs=2e-5) and not near.at_start


def test_the_start_of_any_range_counts():
    # Started inside the unstable interval the blade is unstable at that start.
    result = search_critical_pitch(build_equations("seed-eq15", **UNSTABLE_START), 0.05, 0.6)
    assert result.theta_crit == 0.05 and result.unstable_at_start


def test_min_growth_moves_the_threshold_and_reports_the_excluded_root():
    equations = build_equations("seed-eq15", **UNSTABLE_START)
    result = search_critical_pitch(equations, 0.0, 0.6, min_growth=1e-3)
    assert 0.0 < result.theta_crit < 0.1 and not result.unstable_at_start
    assert result.stability.roots  # the crossing root's real part is min_growth there
    real = [r.real for r in result.stability.roots if r.frequency == result.frequency][0]
    assert real == pytest.approx(1e-3, abs=1e-9)
    assert [(theta, root.name) for theta, root in result.excluded] == [(0.0, "lag 1")]


def test_a_band_leaves_roots_out_but_reports_them():
    equations = build_equations("seed-eq15", **UNSTABLE_START)
    result = search_critical_pitch(equations, 0.0, 0.3, band=(2.0, 10.0))
    assert result.theta_crit is None
    assert [root.name for _, root in result.excluded] == ["lag 1"]
    same = search_critical_pitch(equations, 0.0, 0.3, band=(0.0, 10.0))
    assert same.theta_crit == 0.0
    with pytest.raises(ParameterError, match="band"):
        search_critical_pitch(equations, band=(3.0, 1.0))
    with pytest.raises(ParameterError, match="min_growth"):
        search_critical_pitch(equations, min_growth=-1.0)


def test_critical_sweep_and_map_mark_points_unstable_at_the_start():
    import matplotlib

    matplotlib.use("Agg")
    ds = sweeps.sweep("seed-eq15", {"lambda_lag": [0.04, 0.05], "kappa": [0.001, 0.0011]},
                      critical=True, precone=0.05, modes=3, theta_range=(0.0, 0.1))
    assert ds.starts_unstable.sel(lambda_lag=0.05).all()
    assert not ds.starts_unstable.sel(lambda_lag=0.04).any()
    assert (ds.theta_crit.sel(lambda_lag=0.05) == 0.0).all()
    assert set(ds["name"].values.ravel()) == {"lag 1"}
    drawn = maps.critical_map(ds)
    marks = [m for m in drawn["markers"] if m.get_label().startswith("unstable at the start")]
    assert len(marks) == 1 and len(marks[0].get_xdata()) == 2
    lines = maps.boundary_curves(ds, "lambda_lag", "kappa")
    assert any(line.get_label() == "unstable at start" for line in lines)
    filtered = sweeps.sweep("seed-eq15", {"lambda_lag": [0.05]}, critical=True,
                            precone=0.05, modes=3, theta_range=(0.0, 0.1), band=(2.0, 10.0))
    assert not filtered.starts_unstable.any() and filtered.excluded.item() == 1
    assert filtered.attrs["band"] == "2:10"
    with pytest.raises(ParameterError, match="--critical"):
        sweeps.sweep("seed-eq15", {"lambda_lag": [0.05]}, band=(2.0, 10.0))


# ----------------------------------------------------- root matching (issue 10, item 3)
#
# Synthetic roots with known eigenvalues, fed through the scan of critical_pitch
# (scan_crossing) in a shuffled order at every step, as an eigensolver returns them.
#
# Swap: linear in θ,
#   a(θ) = 0.8 (θ - 0.125) + i (1.00 + 8 (θ - 0.12))   crosses Re s = 0 at θ = 0.125
#   b(θ) = -0.05            + i (1.06 - 6 (θ - 0.12))   falls through a's frequency
#   c(θ) = -0.30            + i (1.40 - 3 (θ - 0.12))   a stable bystander
# a and b swap frequencies inside the bracketing step 0.12 → 0.13. Matched on their last
# values, a(0.12) is nearer to b(0.13) (and b(0.12) to a(0.13)): the scan would take b as
# the crossing root's lower end. Matched on the values predicted from the last two steps,
# each keeps its identity.


def _swap(theta):
    d = theta - 0.12
    return np.array([0.8 * (theta - 0.125) + 1j * (1.00 + 8 * d),
                     -0.05 + 1j * (1.06 - 6 * d),
                     -0.30 + 1j * (1.40 - 3 * d)])


# Shared nearest root: b is kinked at θ = 0.12 (it rose with a, then turns down), so its
# prediction for 0.13 lands next to a(0.13), as a's own does. Nearest-neighbour matching
# sends both to a(0.13) and the crossing root's lower end is ambiguous (the nearest raw
# value, b(0.12), is taken); the optimal assignment gives b its own root.
def _kink(theta):
    d = theta - 0.12
    rise = 3.0 * d if d <= 0 else -15.0 * d
    return np.array([0.8 * (theta - 0.125) + 1j * (1.00 + 8 * d),
                     -0.006 - (0.0 if d <= 0 else 4.4 * d) + 1j * (1.05 + rise),
                     -0.30 + 1j * (1.40 - 3 * d)])


class _Point:
    def __init__(self, theta, values):
        self.theta = theta
        self.eigenvalues = values


def _scan(roots):
    thetas = np.round(np.arange(0.08, 0.1501, 0.01), 12)
    rng = np.random.default_rng(7)
    return scan_crossing(thetas, lambda t, i: _Point(t, roots(t)[rng.permutation(3)]))


@pytest.mark.parametrize("roots", [_swap, _kink], ids=["swap", "shared-nearest"])
def test_the_scan_follows_the_crossing_root_through_the_bracketing_step(roots):
    low, high, s_low, s_high = _scan(roots).bracket
    assert (low.theta, high.theta) == pytest.approx((0.12, 0.13))
    assert s_low == pytest.approx(roots(0.12)[0])  # a itself, not b
    assert s_high == pytest.approx(roots(0.13)[0])


def test_brent_on_the_synthetic_bracket_finds_the_closed_form_crossing():
    # Refined as critical_pitch refines it (the root nearest the interpolated prediction);
    # a's real part is linear, so the zero is exactly 0.125.
    from scipy.optimize import brentq

    low, high, s_low, s_high = _scan(_swap).bracket

    def tracked(theta):
        fraction = (theta - low.theta) / (high.theta - low.theta)
        values = _swap(theta)
        return values[np.argmin(np.abs(values - (s_low + fraction * (s_high - s_low))))].real

    assert brentq(tracked, low.theta, high.theta, xtol=1e-13) == pytest.approx(0.125, abs=1e-10)


def test_optimal_assignment_is_needed_where_two_predictions_share_a_nearest_root():
    # Predicted p0, p1 both nearest to q0: nearest-neighbour matching maps both to q0 and
    # loses q1; the optimal assignment gives each its own root.
    predicted = np.array([1.00j, 1.03j, 2.0j])
    current = np.array([1.01j, 1.10j, 2.0j])
    assert match_roots(predicted, current).tolist() == [0, 1, 2]
    nearest = np.argmin(np.abs(predicted[:, None] - current[None, :]), axis=1)
    assert nearest.tolist() == [0, 0, 2]  # what plain nearest neighbour would do


def test_tracking_prediction_keeps_identity_through_a_swap_within_one_step():
    # Two roots with nearly parallel vectors (MAC ≈ 1 between them, so only the predicted
    # eigenvalues can tell them apart) whose frequencies cross between two steps.
    t = np.array([0.0, 0.1, 0.2, 0.3])
    va = np.array([1.0, 0.01]) / np.hypot(1.0, 0.01)
    vb = np.array([1.0, -0.01]) / np.hypot(1.0, 0.01)
    values, vectors = [], []
    for k, theta in enumerate(t):
        a, b = -0.1 + 1j * (1.0 + 2.0 * theta), -0.1 + 1j * (1.5 - 2.0 * theta)
        order = [1, 0] if k % 2 else [0, 1]
        values.append(np.array([a, b])[order])
        vectors.append(np.stack([va, vb], axis=1)[:, order])
    tracked = track_branches(values, vectors, t)
    got = np.array([values[k][tracked.index[k]] for k in range(len(t))])
    np.testing.assert_allclose(got[:, 0].imag, 1.0 + 2.0 * t)  # branch 0 stays root a
    np.testing.assert_allclose(got[:, 1].imag, 1.5 - 2.0 * t)


# ------------------------------------------- the adaptive stride of the scan (the fast path)
#
# Bubble: a root that turns unstable only on (0.0835, 0.0925), around θ ≈ 0.088, narrower
# than two grid steps of 0.01: only the grid point 0.09 sees it. Flat up to θ = 0.04 (so
# the scan strides there), then rising to the bubble:
#   Re a(θ) = 1e-4 − 5 (max(θ, 0.04) − 0.088)²,  b = −0.2 + 2.3 i,  c = −0.05 + 0.4 i − 0.1 θ


def _bubble(theta):
    return np.array([1e-4 - 5.0 * (max(theta, 0.04) - 0.088) ** 2 + 1.1j, -0.2 + 2.3j,
                     -0.05 - 0.1 * theta + 0.4j])


GRID = np.round(np.linspace(0.0, 0.3, 31), 12)


def _scan_points(roots, thetas, max_stride):
    return scan_crossing(thetas, lambda t, i: _Point(t, roots(t)), max_stride=max_stride)


def _all_stable(values):
    return bool(np.all(np.asarray(values).real < -UNSTABLE_TOLERANCE))


def test_the_adaptive_scan_finds_a_bubble_a_coarse_stride_skips():
    coarse = _scan_points(_bubble, GRID[::2], 1)  # every other grid point: 0.08, 0.10
    assert coarse.bracket is None
    fast = _scan_points(_bubble, GRID, MAX_STRIDE)
    low, high, s_low, s_high = fast.bracket
    assert (low.theta, high.theta) == pytest.approx((0.08, 0.09))
    assert s_high == pytest.approx(_bubble(0.09)[0])
    # It strode where the root was flat and visited every grid point as it rose.
    assert fast.evaluations < len(GRID[GRID <= 0.09])
    assert fast.visited[-3:] == pytest.approx([0.07, 0.08, 0.09])


@pytest.mark.parametrize("roots", [_bubble, _swap, _kink], ids=["bubble", "swap", "kink"])
def test_skipped_grid_points_all_have_every_root_stable(roots):
    thetas = GRID if roots is _bubble else np.round(np.arange(0.0, 0.1501, 0.01), 12)
    fast = _scan_points(roots, thetas, MAX_STRIDE)
    every = _scan_points(roots, thetas, 1)
    end = fast.bracket[1].theta if fast.bracket else thetas[-1]
    skipped = [t for t in thetas if t <= end and not np.isclose(fast.visited, t).any()]
    assert all(_all_stable(roots(t)) for t in skipped)
    assert [p.theta for p in fast.bracket[:2]] == [p.theta for p in every.bracket[:2]]
    np.testing.assert_allclose(fast.bracket[2:], every.bracket[2:])


def test_the_real_scan_skips_only_where_every_root_is_stable():
    """On the blade: the grid points the stride skipped, analysed in full, have every root
    stable; the bracket and θ_crit are those of the scan over every grid point (to the
    refinement tolerance, 1e-8 rad: another sequence of Newton starts)."""
    from hingeless.analyses.stability import sweep as theta_sweep

    equations = build_equations("seed-eq15", lambda_lag=0.02, kappa=0.002)  # θ_crit 0.240
    fast = search_critical_pitch(equations, 0.0, 0.3)
    every = search_critical_pitch(equations, 0.0, 0.3, max_stride=1)
    assert fast.theta_crit is not None
    assert abs(fast.theta_crit - every.theta_crit) <= 1e-8
    assert fast.name == every.name and fast.label == every.label
    assert fast.evaluations < every.evaluations
    thetas = np.linspace(0.0, 0.3, 31)
    visited = []
    scan_crossing(thetas, lambda t, i: visited.append(t) or theta_sweep(
        equations, [0.0] if i == 0 else [t], history=None)[0], max_stride=MAX_STRIDE)
    skipped = [t for t in thetas if t < fast.theta_crit and t not in visited]
    assert skipped  # the stride did skip
    for point in theta_sweep(equations, skipped):
        assert _all_stable(point.eigenvalues)
    with pytest.raises(ParameterError, match="max_stride"):
        search_critical_pitch(equations, max_stride=0)


# A stride that lands past a change goes back over the grid points it skipped. Roots: a
# counted one (in the band 0.5-2 per rev) that is flat and then rises steeply, crossing at
# θ = 0.0635 (first unstable grid point 0.07), and an excluded one (3 per rev, outside the
# band) that turns unstable at θ = 0.0325 (first unstable grid point 0.04). Both are flat
# over the first two grid points, so the scan strides from 0.01 straight past both.


def _late(theta):
    return np.array([-0.001 + 0.05 * max(theta - 0.0435, 0.0) + 1.0j,
                     -0.001 + 0.1 * max(theta - 0.0225, 0.0) + 3.0j,
                     -0.2 + 0.5j])


def test_a_stride_past_a_change_goes_back_to_its_first_unstable_grid_point():
    thetas = np.round(np.arange(0.0, 0.1501, 0.01), 12)
    band = (0.5, 2.0)
    fast = scan_crossing(thetas, lambda t, i: _Point(t, _late(t)), band=band,
                         max_stride=MAX_STRIDE)
    every = scan_crossing(thetas, lambda t, i: _Point(t, _late(t)), band=band, max_stride=1)
    assert fast.visited[:3] == pytest.approx([0.0, 0.01, 0.01 + 0.01 * MAX_STRIDE])
    # reported where the scan of every grid point reports them
    assert [(t, j) for t, _, j in fast.excluded] == [(0.04, 1)]
    assert [(t, j) for t, _, j in every.excluded] == [(0.04, 1)]
    assert [p.theta for p in fast.bracket[:2]] == pytest.approx([0.06, 0.07])
    assert [p.theta for p in every.bracket[:2]] == pytest.approx([0.06, 0.07])
    # the stride's end is reused on the way back, not analysed twice
    assert len(fast.visited) == len(set(np.round(fast.visited, 12)))


@pytest.mark.parametrize("value", [-0.01 + 3.0j, -0.01 - 3.0j, 0.02 + 1.01j, 0.02 - 1.01j, 0.02 - 4.99j, 0.02 + 4.99j])
@pytest.mark.parametrize("band", [None, (1.0, 5.0)])
def test_the_margins_slope_is_its_derivative_along_the_root(value, band):
    """The slope Newton's refinement takes for the margin min(Re s − g, |ω| − low,
    high − |ω|) (its active term's) against the central difference of the margin itself
    along s(θ) = s + θ ds, h = 1e-6 (linear in θ: exact to rounding), for roots of either
    sign of ω with each term active."""
    from hingeless.analyses.critical import _margin_slope
    from hingeless.analyses.scan import _margin

    slope, h = 0.7 - 1.3j, 1e-6
    difference = (_margin(value + h * slope, band, 0.005)
                  - _margin(value - h * slope, band, 0.005)) / (2.0 * h)
    assert _margin_slope(value, slope, band, 0.005) == pytest.approx(difference, abs=1e-9)


@pytest.mark.parametrize("band", [None, (0.0, 14.3897), (0.0, 14.38957)])
def test_newton_refinement_finds_brents_crossing(band):
    """Newton on the margin with the exact slope (the default) and Brent's method on the
    margin alone each find the crossing of Brent's method run to 1e-12 rad (a reference that
    takes no slope) within the tolerance 1e-8 rad, the same root; with a band edge just
    above the root's frequency 14.3896/rev the margin is the minimum of two terms with a
    kink near the crossing (the safeguard's case). Newton needs fewer eigenvalues-only
    analyses."""
    equations = build_equations("seed-eq15", lambda_lag=0.05, kappa=0.003)
    reference = search_critical_pitch(equations, band=band, refinement="brent",
                                      tolerance=1e-12)
    brent = search_critical_pitch(equations, band=band, refinement="brent")
    newton = search_critical_pitch(equations, band=band)
    for found in (brent, newton):
        assert found.theta_crit == pytest.approx(reference.theta_crit, abs=1e-8)
    assert 0.2 < newton.theta_crit < 0.3
    assert (newton.name, newton.label) == (brent.name, brent.label) == ("lag 3", "lag")
    assert newton.frequency == pytest.approx(brent.frequency, abs=1e-8)
    assert newton.evaluations < brent.evaluations
    with pytest.raises(ParameterError, match="refinement must be one of brent, newton"):
        search_critical_pitch(equations, refinement="secant")
    # The generator of the lockstep engines refuses it too, before its first request (it
    # ran Brent's method for any other word).
    from hingeless.analyses.critical import critical_steps

    with pytest.raises(ParameterError, match="got 'Newton'"):
        next(critical_steps(equations, 0.0, 0.6, refinement="Newton"))
