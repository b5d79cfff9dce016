"""The optimal (minimum-cost) assignment, without scipy.optimize (0.1–0.3 s to import).

:func:`optimal_assignment` solves the rectangular linear assignment problem by shortest
augmenting paths (Crouse 2016, the algorithm of
:func:`scipy.optimize.linear_sum_assignment`): one row after the other joins the
assignment along the cheapest alternating path to a free column, found by Dijkstra's
method on the reduced costs, whose dual potentials are then updated. It takes the same
pairs as ``linear_sum_assignment`` on every problem, ties included: the columns are looked
at in that implementation's order and a tie goes to a free column, the same arithmetic in
the same order (tested against it on random problems and on problems full of ties).
:func:`hingeless.analyses.tracking._assignments` calls it for the few problems whose rows'
minima do not already give the assignment, so that a θ_crit map (whose scan needs it about
once in 70 steps) or a sweep never imports scipy.optimize.

References
----------
D. F. Crouse, "On implementing 2D rectangular assignment algorithms", IEEE Transactions on
Aerospace and Electronic Systems 52(4), 1679–1696, 2016.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError

__all__ = ["optimal_assignment"]


def optimal_assignment(cost):
    """Rows and columns of the minimum-cost assignment of a finite cost matrix.

    Parameters
    ----------
    cost : array_like, shape (k, m)
        Finite costs [any unit].

    Returns
    -------
    rows, cols : ndarray of int, shape (min(k, m),)
        ``cost[rows, cols].sum()`` is least; ``rows`` ascending, as
        :func:`scipy.optimize.linear_sum_assignment` returns them (the same pairs).
    """
    cost = np.asarray(cost, dtype=float)
    if cost.ndim != 2:
        raise ParameterError(f"cost must be a matrix, got shape {cost.shape}")
    if not np.isfinite(cost).all():
        raise ParameterError("cost must be finite (no NaN or infinite entries)")
    transposed = cost.shape[1] < cost.shape[0]
    if transposed:
        cost = cost.T.copy()
    k, m = cost.shape
    col_of_row = _augment_rows(cost) if k else np.zeros(0, dtype=np.intp)
    if not transposed:
        return np.arange(k, dtype=np.intp), col_of_row
    order = np.argsort(col_of_row, kind="stable")
    return col_of_row[order], order.astype(np.intp)


def _augment_rows(cost) -> np.ndarray:
    """Per row its column, for k <= m rows and columns (the shortest augmenting paths)."""
    k, m = cost.shape
    u, v = np.zeros(k), np.zeros(m)
    col_of_row = np.full(k, -1, dtype=np.intp)
    row_of_col = np.full(m, -1, dtype=np.intp)
    backwards = np.arange(m - 1, -1, -1, dtype=np.intp)
    for start in range(k):
        # The first step of Dijkstra's method below, alone: the row's least reduced cost
        # (0 + c − u − v), which mostly is at a free column, and then the path is that
        # column alone (its distance the least: no column's potential changes).
        # (Columns ascending here: the algorithm's order reversed, so that its tie rule,
        # the last free column in its order, is the first free one here.)
        reduced = 0.0 + cost[start] - u[start] - v
        least = reduced.min()
        ties = np.flatnonzero(reduced == least)
        free = ties[row_of_col[ties] < 0]
        if free.size:
            column = int(free[0])
            u[start] += least
            row_of_col[column], col_of_row[start] = start, column
            continue
        # Dijkstra's method from the free row ``start`` over the columns not yet reached
        # (``remaining[:count]``, in the order in which the algorithm keeps them: reversed,
        # each column reached replaced by the last one).
        remaining, count = backwards.copy(), m
        distance = np.full(m, np.inf)
        came_from = np.full(m, -1, dtype=np.intp)
        rows_reached = [start]
        columns_reached = []
        row, least, sink = start, 0.0, -1
        while sink < 0:
            columns = remaining[:count]
            reduced = least + cost[row, columns] - u[row] - v[columns]
            here = distance[columns]
            shorter = reduced < here
            if shorter.any():
                came_from[columns[shorter]] = row
                here = np.where(shorter, reduced, here)
                distance[columns] = here
            least = here.min()
            ties = np.flatnonzero(here == least)
            if ties.size == 1:
                position = int(ties[0])
            else:
                free = ties[row_of_col[columns[ties]] < 0]
                position = int(free[-1] if free.size else ties[0])
            column = int(remaining[position])
            columns_reached.append(column)
            count -= 1
            remaining[position] = remaining[count]
            if row_of_col[column] < 0:
                sink = column
            else:
                row = int(row_of_col[column])
                rows_reached.append(row)
        u[start] += least
        for other in rows_reached[1:]:
            u[other] += least - distance[col_of_row[other]]
        reached = np.array(columns_reached, dtype=np.intp)
        v[reached] -= least - distance[reached]
        column = sink
        while True:  # augment along the path back to the start
            row = int(came_from[column])
            row_of_col[column] = row
            column, col_of_row[row] = col_of_row[row], column
            if row == start:
                break
    return col_of_row
