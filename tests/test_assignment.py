"""The optimal assignment without scipy.optimize (:mod:`hingeless.analyses.assignment`).

The reference is :func:`scipy.optimize.linear_sum_assignment` itself: the same pairs on
every problem, ties included (its tie rule taken, so that the tracking's pairs and the
scan's do not depend on which of the two made them), and the least total cost.
"""

import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from hingeless.analyses.assignment import optimal_assignment


def _problems(rng):
    for _ in range(300):  # continuous costs: one optimum
        k, m = rng.integers(1, 41, size=2)
        yield rng.random((k, m))
    for _ in range(300):  # few distinct costs: ties everywhere
        k, m = rng.integers(1, 13, size=2)
        yield rng.integers(0, 3, size=(k, m)).astype(float)
    for _ in range(100):  # degenerate: constant, rank one (sums), signed zeros, huge scales
        k, m = rng.integers(1, 9, size=2)
        yield np.full((k, m), 0.5)
        yield rng.random((k, 1)) + rng.random((1, m))
        yield np.where(rng.random((k, m)) < 0.5, -0.0, 0.0)
        yield (rng.random((k, m)) - 0.5) * 10.0 ** rng.integers(-300, 300)
    for _ in range(100):  # the θ scan's: distances between predicted and new roots
        roots = rng.normal(size=36) + 5j * rng.normal(size=36)
        moved = roots[rng.permutation(36)] + 0.3 * (rng.normal(size=36)
                                                    + 1j * rng.normal(size=36))
        yield np.abs(moved[:, None] - roots[None, :])


def test_the_pairs_are_linear_sum_assignments_ties_included():
    rng = np.random.default_rng(5)
    for cost in _problems(rng):
        rows, cols = optimal_assignment(cost)
        expected_rows, expected_cols = linear_sum_assignment(cost)
        assert np.array_equal(rows, expected_rows) and np.array_equal(cols, expected_cols)
        assert rows.dtype == expected_rows.dtype and cols.dtype == expected_cols.dtype


def test_a_small_problem_by_hand():
    # Both rows are nearest to column 0; of the six assignments, 0.3 + 0.2 is the least
    # (0.1 + 0.5 = 0.6, 0.1 + 0.6 = 0.7, ...).
    cost = np.array([[0.1, 0.3, 0.9], [0.2, 0.5, 0.6]])
    rows, cols = optimal_assignment(cost)
    assert list(rows) == [0, 1] and list(cols) == [1, 0]
    assert cost[rows, cols].sum() == pytest.approx(0.5)
    rows, cols = optimal_assignment(cost.T)  # three rows, two columns
    assert list(rows) == [0, 1] and list(cols) == [1, 0]


def test_empty_and_bad_costs():
    rows, cols = optimal_assignment(np.zeros((0, 4)))
    assert rows.shape == cols.shape == (0,)
    with pytest.raises(ValueError, match="finite"):
        optimal_assignment([[np.nan, 1.0]])
    with pytest.raises(ValueError, match="matrix"):
        optimal_assignment([1.0, 2.0])


def test_a_map_search_does_not_import_scipy_optimize():
    code = ("import sys, numpy as np; from hingeless.analyses.tracking import match_roots;"
            " a = np.array([0.0, 1.0, 2.0]) + 1j;"
            " print(*match_roots(np.array([0.8, 1.1, 5.0]) + 1j, a),"
            " 'scipy.optimize' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    # 0.8 and 1.1 are both nearest to 1: an assignment problem (0.8 + 0.1 + 3 is the
    # least total distance), solved without scipy.optimize.
    assert out == ["0", "1", "2", "False"]


def test_one_problem_is_the_stack_of_one():
    """tracking._assignment's own path for one problem (the rows' minima when they are the
    one optimal assignment) gives the pairs, dtypes included, of the stacked
    _assignments and of linear_sum_assignment: clear minima, ties, a near tie inside
    ASSIGNMENT_GAP, two rows wanting one column, more rows than columns, 1 x 1; a NaN
    refused by both."""
    from hingeless.analyses.tracking import ASSIGNMENT_GAP, _assignment, _assignments

    rng = np.random.default_rng(7)
    clear = np.abs(rng.normal(size=(6, 8))) + 10.0
    clear[np.arange(6), [3, 0, 7, 1, 5, 2]] = 0.1  # each row's own least column
    near = clear.copy()
    near[2, 4] = 0.1 + 0.5 * ASSIGNMENT_GAP  # a second least inside the gap
    shared = clear.copy()
    shared[4, 3] = 0.05  # rows 0 and 4 both least in column 3
    tie = np.ones((3, 3))
    tall = np.abs(rng.normal(size=(5, 3)))
    nan = clear.copy()
    nan[1, 2] = np.nan
    for cost in (clear, near, shared, tie, tall, np.array([[2.0]]),
                 np.abs(rng.normal(size=(36, 36)))):
        rows, cols = _assignment(cost)
        stacked = _assignments(cost[None])
        assert rows.dtype == stacked[0].dtype and cols.dtype == stacked[1].dtype
        assert np.array_equal(rows, stacked[0][0]) and np.array_equal(cols, stacked[1][0])
        if np.isfinite(cost).all():
            reference = linear_sum_assignment(cost)
            assert np.array_equal(rows, reference[0]) and np.array_equal(cols, reference[1])
    for call in (lambda: _assignment(nan), lambda: _assignments(nan[None])):
        with pytest.raises(ValueError, match="invalid numeric entries"):
            call()


def test_match_roots_is_the_assignment_completed_by_the_nearest():
    """match_roots (the rows' minima straight where they settle the problem) equals its
    rule written out: each previous root's nearest new one, then the optimal pairs of
    pair_roots in their place; on clear steps, collisions, more and fewer new roots."""
    from hingeless.analyses.tracking import match_roots, pair_roots

    rng = np.random.default_rng(11)
    roots = rng.normal(size=36) + 1j * rng.normal(size=36)
    moved = roots + 1e-3 * (rng.normal(size=36) + 1j * rng.normal(size=36))
    collide = moved.copy()
    collide[[4, 5]] = roots[4] + 1e-6  # two previous roots nearest one new one
    for previous, current in ((roots, moved), (roots, collide), (roots, moved[:30]),
                              (roots[:30], moved), (roots[:1], moved[:1])):
        rows, cols, cost = pair_roots(previous, current)
        expected = np.argmin(cost, axis=1)
        expected[rows] = cols
        got = match_roots(previous, current)
        assert got.dtype == expected.dtype and np.array_equal(got, expected)
