"""Comparing two sets of roots without depending on their order.

Sorting roots before comparing them position by position (``np.sort_complex``, or by real
part, or by frequency) lets rounding decide the result: ``np.sort_complex`` orders by the
real part first, and two undamped roots whose real parts are +1e-16 and −1e-16 on one
machine's BLAS come out the other way round on another's. Here a root of one set is
paired with a root of the other by an optimal assignment on their distances
(``scipy.optimize.linear_sum_assignment`` on |a_i − b_j|): the pairing is that of the
nearest roots whenever the roots are further apart than the two sets differ, whatever
their order or their rounding.
"""

import numpy as np
from scipy.optimize import linear_sum_assignment


def match(actual, reference):
    """Indices ``j`` such that ``actual[j]`` pairs, position by position, with ``reference``.

    Parameters
    ----------
    actual, reference : array_like of complex or float, shape (n,)
        The two sets of roots, in any order (no NaN).

    Returns
    -------
    ndarray of int, shape (n,)
        The permutation of ``actual`` that minimizes Σ |actual[j[i]] − reference[i]|.
    """
    actual = np.asarray(actual).ravel()
    reference = np.asarray(reference).ravel()
    if actual.shape != reference.shape:
        raise AssertionError(f"{actual.size} roots against {reference.size}")
    if np.isnan(actual).any() or np.isnan(reference).any():
        raise AssertionError("NaN among the roots to match")
    rows, columns = linear_sum_assignment(np.abs(reference[:, None] - actual[None, :]))
    return columns[np.argsort(rows)]


def matched(actual, reference):
    """``actual`` reordered to pair with ``reference`` (see :func:`match`)."""
    return np.asarray(actual).ravel()[match(actual, reference)]


def assert_roots_close(actual, reference, rtol=1e-7, atol=0.0):
    """Assert that two sets of roots are equal to tolerance, paired by :func:`match`.

    With ``rtol = atol = 0`` the sets must be equal bit for bit (as multisets).
    """
    reference = np.asarray(reference).ravel()
    np.testing.assert_allclose(matched(actual, reference), reference, rtol=rtol, atol=atol)
