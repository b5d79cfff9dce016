"""Mode tracking: MAC, optimal assignment and confidence; crossing against veering on the
rigid blade in vacuo; a real θ sweep whose frequency order swaps while tracking keeps
each branch's identity.

The rigid blade in vacuo with R̄ = 0 has no flap-lag coupling at all: its flap frequency is
exactly ``flap_frequency`` and its lag frequency exactly ``lag_frequency`` at any θ, so
sweeping the lag frequency through the flap frequency makes the two branches cross. With
R̄ = 1 the pitched principal axes couple them (∝ sin 2θ): the branches veer instead, the
lower one stays lower and changes character from lag to flap.
"""

import numpy as np
import pytest

from hingeless.studies import sweeps
from hingeless.analyses.tracking import (
    LOW_CONFIDENCE,
    assign,
    embed_modes,
    mac_matrix,
    track_branches,
    track_grid,
)

RIGID = dict(model="rigid", flap_frequency=1.15, vacuum=True)
LAG_GRID = {"lag_frequency": np.linspace(0.8, 1.5, 16)}  # does not hit 1.15 exactly


def test_mac_is_one_for_the_same_shape_and_zero_for_orthogonal_ones():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(5, 3)) + 1j * rng.normal(size=(5, 3))
    scaled = a * np.array([2.0, -1j, 0.5 + 0.5j])  # any complex scale is the same mode
    mac = mac_matrix(a, scaled)
    assert np.allclose(np.diag(mac), 1.0)
    assert mac_matrix(np.eye(4)[:, :2], np.eye(4)[:, 2:]) == pytest.approx(np.zeros((2, 2)))
    assert np.all((mac >= 0) & (mac <= 1))


def test_mac_weights_count_kinetic_energy():
    a = np.array([[1.0], [1.0]])
    b = np.array([[1.0], [0.0]])
    assert mac_matrix(a, b)[0, 0] == pytest.approx(0.5)
    # With a large weight on the first coordinate the two shapes carry the same energy.
    assert mac_matrix(a, b, weights=[1e6, 1.0])[0, 0] == pytest.approx(1.0, abs=1e-5)


def test_assignment_recovers_a_permutation_with_full_confidence():
    rng = np.random.default_rng(2)
    vectors = np.linalg.qr(rng.normal(size=(6, 6)))[0]
    values = 1j * np.arange(1.0, 7.0)
    order = np.array([3, 0, 5, 1, 4, 2])
    result = assign(vectors, values[order], vectors[:, order], predicted=values)
    assert np.array_equal(order[result.index], np.arange(6))
    assert np.allclose(result.confidence, 1.0)
    assert not result.low.any()
    assert result.new.size == 0


def test_two_equally_good_candidates_are_flagged_not_trusted():
    # Previous branches e1, e2; the current roots are both (e1 + e2)/√2-like and have the
    # same eigenvalue: the pairing is a coin toss and must say so.
    previous = np.eye(2)
    current = np.array([[1.0, 1.0], [1.0, -1.0]]) / np.sqrt(2)
    result = assign(previous, np.array([1j, 1j]), current, predicted=np.array([1j, 1j]))
    assert np.all(result.confidence < LOW_CONFIDENCE)
    assert result.low.all()


def test_extra_and_missing_roots():
    previous = np.eye(3)[:, :2]
    result = assign(previous, np.array([1j, 2j, 3j]), np.eye(3))
    assert list(result.index) == [0, 1] and list(result.new) == [2]
    fewer = assign(np.eye(3), np.array([1j]), np.eye(3)[:, :1])
    assert list(fewer.index) == [0, -1, -1]
    assert fewer.confidence[1] == 0.0


def test_track_branches_follows_a_synthetic_crossing():
    # Two fixed shapes whose eigenvalues cross at t = 0.5: sorted by frequency they swap,
    # tracked they do not.
    t = np.linspace(0.0, 1.0, 11)
    shapes = np.array([[1.0, 0.2], [0.1, 1.0]])
    values = [np.array([1j * (1 + s), 1j * (2 - s)]) for s in t]
    vectors = [shapes] * len(t)
    tracked = track_branches(values, vectors, t)
    assert np.array_equal(tracked.index, np.tile([0, 1], (len(t), 1)))
    assert tracked.confidence.min() > 0.9


def test_track_grid_undoes_any_order_of_the_roots_at_each_point():
    # A 3 x 4 grid whose points list the same three shapes in shuffled orders; the
    # eigenvalues drift smoothly over the grid. Every point must map each shape to the
    # branch it had at the reference point, and the result must not depend on the order
    # the points are given in.
    rng = np.random.default_rng(3)
    shapes = np.linalg.qr(rng.normal(size=(5, 3)))[0]
    base = np.array([1.0j, 2.0j, 3.0j])
    points, truth = {}, {}
    for flat in range(12):
        i, j = divmod(flat, 4)
        order = rng.permutation(3)
        values = (base + 0.01 * i + 0.02j * j)[order]
        points[flat] = (values, shapes[:, order], np.ones(5))
        truth[flat] = order
    tracked = track_grid((3, 4), dict(reversed(list(points.items()))))
    first = truth[0]
    for flat, mapping in tracked.maps.items():
        # local root j is shape truth[flat][j]; at the reference it was at first.index(...)
        expected = [int(np.flatnonzero(first == shape)[0]) for shape in truth[flat]]
        assert mapping.tolist() == expected
        assert tracked.confidence[flat].min() > 0.9
    assert len(tracked.origin) == 3


def test_track_grid_matches_extra_roots_to_other_neighbours():
    # Column 1 of a 2 x 2 grid has a fourth root (e.g. more modes); point (1, 1) finds
    # its fourth branch at (0, 1), not in its parent (1, 0).
    shapes = np.eye(4)
    three = (1j * np.arange(1.0, 4.0), shapes[:, :3], np.ones(4))
    four = (1j * np.arange(1.0, 5.0), shapes, np.ones(4))
    tracked = track_grid((2, 2), {0: three, 1: four, 2: three, 3: four})
    assert tracked.maps[1].tolist() == [0, 1, 2, 3]
    assert tracked.maps[3].tolist() == [0, 1, 2, 3]  # branch 3 from (0, 1)
    assert len(tracked.origin) == 4


def test_embed_modes_puts_coordinates_in_common_slots():
    modes = np.arange(1.0, 6.0)[:, None]  # 2 bending + 1 torsion
    laid, weights = embed_modes(modes, 2, 1, size_bending=3, size_torsion=2,
                                weights=np.ones(5))
    assert laid[:, 0].tolist() == [1, 2, 0, 3, 4, 0, 5, 0]
    assert weights.tolist() == [1, 1, 0, 1, 1, 0, 1, 0]


def test_rigid_blade_without_coupling_crosses():
    ds = sweeps.sweep("seed-eq15", LAG_GRID, theta=0.3, coupling=0.0, **RIGID)
    names = list(ds["name"].values)
    flap = ds.isel(mode=names.index("flap 1"), theta=0)
    lag = ds.isel(mode=names.index("lag 1"), theta=0)
    # Each branch keeps its own frequency and character through the crossing.
    assert np.allclose(flap.frequency, 1.15, rtol=1e-12)
    assert np.allclose(lag.frequency, ds.lag_frequency, rtol=1e-12)
    assert set(flap.label.values) == {"flap"} and set(lag.label.values) == {"lag"}
    # Ordering by frequency would have swapped them.
    lower = np.argmin(ds.frequency.isel(theta=0).values, axis=1)
    assert len(set(lower)) == 2
    assert not ds.low_confidence.any()


def test_rigid_blade_with_coupling_veers():
    ds = sweeps.sweep("seed-eq15", LAG_GRID, theta=0.3, coupling=1.0, **RIGID)
    freq = ds.frequency.isel(theta=0).values
    # The first branch (lag at the start) stays the lower one everywhere ...
    assert np.all(freq[:, 0] < freq[:, 1])
    # ... and exchanges its character with the other branch across the veering.
    labels = ds.dominant.isel(theta=0, mode=0).values
    assert labels[0] == "lag" and labels[-1] == "flap"
    # ... while it keeps the name of the in-vacuo mode it continues from.
    assert set(ds.label.isel(theta=0, mode=0).values) == {"lag"}
    assert not ds.low_confidence.any()


def test_a_veering_too_sharp_for_the_grid_is_flagged():
    # At θ = 0.02 the coupling is weak: the eigenvectors turn within one grid step.
    ds = sweeps.sweep("seed-eq15", LAG_GRID, theta=0.02, coupling=1.0, **RIGID)
    low = ds.low_confidence.isel(theta=0).values
    steps = np.flatnonzero(low.any(axis=1))
    assert len(steps) == 1
    lag = ds.lag_frequency.values
    assert lag[steps[0] - 1] < 1.15 < lag[steps[0]]  # the step across the veering
    assert (ds.confidence.isel(theta=0).values[steps[0]] < LOW_CONFIDENCE).all()


def test_theta_sweep_keeps_identity_where_frequency_order_swaps():
    # The second torsion and second lag modes of this blade cross in frequency near
    # θ = 0.3 (they differ in damping, so they pass each other). (Its first torsion mode,
    # 3.115/rev in vacuo, is flap-dominated in air: named from vacuum, it stays
    # "torsion 1"; the energy label called the 8.7/rev branch "torsion 1".)
    ds = sweeps.sweep("seed-eq15", None, theta=np.linspace(0.0, 0.4, 21), modes=4,
                      lambda_lag=0.15, kappa=0.0018)
    names = list(ds["name"].values)
    torsion, lag = ds.isel(mode=names.index("torsion 2")), ds.isel(mode=names.index("lag 2"))
    assert set(torsion.dominant.values) == {"torsion"} and set(lag.dominant.values) == {"lag"}
    assert ds.vacuum_frequency.values[names.index("torsion 1")] == pytest.approx(3.115,
                                                                                 abs=1e-3)
    below = (torsion.frequency < lag.frequency).values
    assert below[0] and not below[-1]  # frequency order swaps along θ
    assert set(torsion.label.values) == {"torsion"}
    assert set(lag.label.values) == {"lag"}
    assert not (torsion.low_confidence | lag.low_confidence).any()
    # Along θ every branch's frequency moves smoothly (no jumps from swapped roots).
    jumps = np.abs(np.diff(ds.frequency.values, axis=0))
    assert jumps.max() < 0.1


# ------------------------------------------------------------- unequal root sets (issue 7.1)


def test_track_grid_along_an_axis_whose_points_have_more_and_more_roots():
    # A 1 x 3 grid with 3, 4 and 5 roots (e.g. modes = 2, 3, 4): the third point predicts
    # from the first two, which know different numbers of global branches.
    shapes = np.eye(5)
    points = {k: (1j * np.arange(1.0, 4.0 + k) + 0.01 * k, shapes[:, :3 + k], np.ones(5))
              for k in range(3)}
    tracked = track_grid((1, 3), points)
    assert [tracked.maps[k].tolist() for k in range(3)] == [[0, 1, 2], [0, 1, 2, 3],
                                                            [0, 1, 2, 3, 4]]
    assert len(tracked.origin) == 5
    assert min(tracked.confidence[2][:4]) > 0.9


def test_track_grid_with_a_root_missing_at_the_point_before():
    # The middle point has a real root that the others lack (NaN-padded in global order);
    # its neighbour's prediction has NaN there and the MAC alone decides.
    shapes = np.eye(4)
    a = (np.array([1j, 2j, 3j]), shapes[:, :3], np.ones(4))
    b = (np.array([1j, 2j, 3j, -0.5]), shapes, np.ones(4))
    c = (np.array([-0.4, 1j, 2j, 3j]), shapes[:, [3, 0, 1, 2]], np.ones(4))
    tracked = track_grid((3,), {0: a, 1: b, 2: c})
    assert tracked.maps[2].tolist() == [3, 0, 1, 2]


def test_sweep_over_modes_tracks_unequal_root_sets():
    ds = sweeps.sweep("seed-eq15", {"modes": [1, 2, 3]}, theta=[0.0, 0.1])
    assert ds.attrs["grid_tracking"] == "ok"
    counts = np.isfinite(ds.frequency.isel(theta=0)).sum("mode").values
    assert counts.tolist() == [3, 6, 9]
    # The fundamental flap and lag branches are the same branches at every N.
    first = ds.frequency.isel(theta=0, mode=[0, 1]).values
    assert np.all(np.isfinite(first)) and np.ptp(first, axis=0).max() < 0.02


def test_sweep_over_lock_number_where_a_pair_turns_into_two_real_roots():
    ds = sweeps.sweep("seed-eq15", {"lock_number": [10.0, 20.0, 30.0]}, theta=[0.0, 0.1],
                      modes=2)
    assert ds.attrs["grid_tracking"] == "ok"
    freq = ds.frequency.isel(theta=0).values
    real_roots = (freq == 0.0).sum(axis=1)
    assert real_roots[0] == 0 and real_roots[-1] == 2  # the flap pair split in two
    # The extra real root has a branch of its own, missing (NaN) where there is none.
    assert np.isnan(freq[0]).sum() == 1 and not np.isnan(freq[-1]).any()


def test_a_tracking_failure_never_loses_the_computed_chunks(tmp_path, monkeypatch):
    out = tmp_path / "s.nc"

    def broken(*args, **kwargs):
        raise ValueError("operands could not be broadcast")

    from hingeless.studies import dataset

    monkeypatch.setattr(dataset, "track_grid", broken)
    ds = sweeps.sweep("seed-eq15", {"modes": [1, 2]}, theta=0.0, out=out)
    assert out.exists() and not (tmp_path / "s.nc.parts").exists()
    assert "tracking across the grid failed" in ds.attrs["grid_tracking"]
    assert np.isfinite(ds.frequency.isel(theta=0)).sum("mode").values.tolist() == [3, 6]


def _assignment_problems(rng, count):
    """Cost matrices of every shape up to 7 x 7: random, with ties (small integers), with
    a clear minimum per row, and nearly the identity within 1e-10 (below the gap)."""
    for trial in range(count):
        k, m = rng.integers(1, 8, size=2)
        kind = trial % 4
        if kind == 0:
            yield rng.random((k, m))
        elif kind == 1:
            yield rng.integers(0, 3, (k, m)).astype(float)
        elif kind == 2:
            cost = rng.random((k, m)) + 5.0
            for i in range(min(k, m)):
                cost[i, rng.integers(m)] = 1e-3 * rng.random()
            yield cost
        else:
            yield 1.0 - np.eye(max(k, m))[:k, :m] + 1e-10 * rng.random((k, m))


def test_the_assignment_is_scipys_linear_sum_assignment_whether_or_not_it_calls_it():
    from scipy.optimize import linear_sum_assignment

    from hingeless.analyses.tracking import _assignment, _assignments

    rng = np.random.default_rng(11)
    for cost in _assignment_problems(rng, 4000):
        rows, cols = _assignment(cost)
        expected_rows, expected_cols = linear_sum_assignment(cost)
        assert np.array_equal(rows, expected_rows) and np.array_equal(cols, expected_cols)
        assert rows.dtype == expected_rows.dtype and cols.dtype == expected_cols.dtype
    # A stack mixing clear problems and ties: each problem as linear_sum_assignment solves it.
    stack = rng.random((50, 5, 6))
    stack[::3] = rng.integers(0, 2, (17, 5, 6))
    rows, cols = _assignments(stack)
    for p in range(50):
        expected = linear_sum_assignment(stack[p])
        assert np.array_equal(rows[p], expected[0]) and np.array_equal(cols[p], expected[1])
    empty_rows, empty_cols = _assignment(np.zeros((0, 3)))
    assert empty_rows.shape == empty_cols.shape == (0,)


def test_clear_minima_need_no_scipy_optimize():
    import subprocess
    import sys

    code = ("import sys, numpy as np; from hingeless.analyses.tracking import _assignment;"
            " r, c = _assignment(np.array([[0.1, 0.9, 0.5], [0.8, 0.7, 0.01]]));"
            " print(*map(int, c), 'scipy.optimize' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.split() == ["0", "2", "False"]
