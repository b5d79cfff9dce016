"""Mode tracking: each eigenvalue branch keeps its identity across a sweep.

Two neighbouring solutions (the next θ of a continuation, or the neighbouring point of a
parameter grid) are paired root by root with an optimal (Hungarian) assignment,
:func:`scipy.optimize.linear_sum_assignment`'s (made without scipy.optimize,
:mod:`hingeless.analyses.assignment`), on the cost

.. math:: c_{ij} = 1 - \\mathrm{MAC}_{ij} + w\\,\\frac{|\\hat s_i - s_j|}{\\max(|\\hat s_i|, 1)},

where
:math:`\\mathrm{MAC}_{ij} = |\\phi_i^H W \\psi_j|^2 / (\\phi_i^H W\\phi_i\\;\\psi_j^H W\\psi_j)`
is the modal assurance criterion of the generalized-coordinate parts of the eigenvectors,
weighted by the structural mass W (so that it measures shared kinetic energy), and
:math:`\\hat s_i` is the eigenvalue of branch i predicted by linear extrapolation along the
sweep (its last value when there is no history) [per rev]. The eigenvector term decides at
a crossing (the eigenvalues meet, the vectors stay apart); the eigenvalue term decides when
the vectors are alike, as in the middle of a veering.

Each pairing gets a **confidence** in [0, 1]: the smaller of its MAC and its relative
margin :math:`(c_1 - c_0)/(c_1 + c_0)`, where :math:`c_0` is the cost of the pair chosen and
:math:`c_1` that of the runner-up (the best other candidate in the same row or column of the
cost matrix). A clean step has confidence ≈ 1; a step where two candidates are equally good
(a degenerate pair, or a veering that is too sharp for the step) has confidence ≈ 0. Steps
below :data:`LOW_CONFIDENCE` are flagged, never silently re-ordered: the assignment stays
the optimal one and the flag tells the user to look.

:func:`track_branches` follows the roots along a continuation (θ); :func:`track_grid`
carries the branches across the axes of a parameter grid, each point from a lower
neighbour. Functions here work on plain arrays and never print.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .assignment import optimal_assignment

__all__ = [
    "LOW_CONFIDENCE",
    "EIGENVALUE_WEIGHT",
    "mac_matrix",
    "Assignment",
    "assign",
    "TrackedBranches",
    "track_branches",
    "GridTracking",
    "track_grid",
    "grid_parent",
    "track_branches_stacked",
    "embed_modes",
    "pair_roots",
    "match_roots",
    "predict_roots",
]

LOW_CONFIDENCE = 0.5
"""A tracking step whose confidence is below this is flagged (``low_confidence``) [-]."""

EIGENVALUE_WEIGHT = 0.5
"""Weight w of the relative eigenvalue distance against 1 − MAC in the cost [-]."""

_UNMATCHED_COST = 1e6


def mac_matrix(previous, current, weights=None) -> np.ndarray:
    """Modal assurance criterion between two sets of mode vectors.

    Parameters
    ----------
    previous : array_like, shape (n, k)
        Mode vectors (columns), real or complex [-].
    current : array_like, shape (n, m)
        Mode vectors (columns) in the same coordinates [-].
    weights : array_like, shape (n,), optional
        Diagonal weight W (e.g. the structural mass); default the identity [-].

    Returns
    -------
    ndarray, shape (k, m)
        :math:`|\\phi_i^H W \\psi_j|^2 / (\\phi_i^H W \\phi_i\\;\\psi_j^H W \\psi_j)`, in
        [0, 1] [-]; 0 for a zero vector.
    """
    a = np.asarray(previous)
    b = np.asarray(current)
    w = np.ones(a.shape[0]) if weights is None else np.asarray(weights, dtype=float)
    return _mac_stack(a[None], b[None], w[None])[0]


def _mac_stack(previous, current, weights) -> np.ndarray:
    """:func:`mac_matrix` of a stack of P pairs of vector sets, (P, n, k) and (P, n, m)
    with weights (P, n): (P, k, m). The one arithmetic of the MAC (a single pair is a stack
    of one, to the bit)."""
    weighted = previous.conj() * weights[:, :, None]
    cross = np.swapaxes(weighted, 1, 2) @ current
    norm_a = (weighted * previous).sum(axis=1).real
    norm_b = (current.conj() * weights[:, :, None] * current).sum(axis=1).real
    denominator = norm_a[:, :, None] * norm_b[:, None, :]
    mac = np.zeros(denominator.shape)
    np.divide(cross.real ** 2 + cross.imag ** 2, denominator, out=mac,
              where=denominator > 0.0)
    return np.clip(mac, 0.0, 1.0, out=mac)


@dataclass(frozen=True)
class Assignment:
    """The pairing of the roots of one step with the branches of the previous one.

    Attributes
    ----------
    index : ndarray of int, shape (k,)
        For each previous branch, the index of the current root that continues it, or −1
        when none is left (fewer current roots than branches).
    mac : ndarray, shape (k,)
        MAC of each chosen pair (NaN when unmatched) [-].
    confidence : ndarray, shape (k,)
        min(MAC, relative margin to the runner-up) of each pair, in [0, 1] (0 when
        unmatched) [-].
    new : ndarray of int
        Current roots that continue no previous branch (more roots than branches).
    """

    index: np.ndarray
    mac: np.ndarray
    confidence: np.ndarray
    new: np.ndarray

    @property
    def low(self) -> np.ndarray:
        """True for each branch whose step confidence is below :data:`LOW_CONFIDENCE`."""
        return self.confidence < LOW_CONFIDENCE


def assign(previous_vectors, current_values, current_vectors, *, predicted=None,
           weights=None, eigenvalue_weight: float = EIGENVALUE_WEIGHT) -> Assignment:
    """Pair the current roots with the previous branches (optimal assignment).

    Parameters
    ----------
    previous_vectors : array_like, shape (n, k)
        Mode vectors of the k previous branches [-].
    current_values : array_like of complex, shape (m,)
        Current eigenvalues [per rev].
    current_vectors : array_like, shape (n, m)
        Current mode vectors [-].
    predicted : array_like of complex, shape (k,), optional
        Predicted eigenvalue of each previous branch [per rev]; without it only the MAC
        is used.
    weights : array_like, shape (n,), optional
        Structural mass of the coordinates, for the MAC [-].
    eigenvalue_weight : float
        Weight of the eigenvalue distance in the cost [-].

    Returns
    -------
    Assignment
    """
    previous_vectors = np.asarray(previous_vectors)
    current_values = np.asarray(current_values)
    current_vectors = np.asarray(current_vectors)
    w = (np.ones(previous_vectors.shape[0]) if weights is None
         else np.asarray(weights, dtype=float))
    index, chosen_mac, confidence = _assign_stack(
        previous_vectors[None], current_values[None], current_vectors[None],
        None if predicted is None else np.asarray(predicted)[None], w[None],
        eigenvalue_weight)
    index, chosen_mac, confidence = index[0], chosen_mac[0], confidence[0]
    taken = np.zeros(len(current_values), dtype=bool)
    taken[index[index >= 0]] = True
    new = np.flatnonzero(~taken)
    return Assignment(index=index, mac=chosen_mac, confidence=confidence, new=new)


def _assign_stack(previous_vectors, current_values, current_vectors, predicted, weights,
                  eigenvalue_weight: float = EIGENVALUE_WEIGHT):
    """:func:`assign` of a stack of P problems of the same sizes (k branches, m roots):
    the arrays of :func:`assign` with a leading axis P (``predicted`` None or (P, k),
    ``weights`` (P, n)). The costs, MAC and confidences are computed for the whole stack at
    once, the optimal assignment point by point; a single problem is a stack of one.

    Returns
    -------
    index : ndarray of int, shape (P, k)
    mac : ndarray, shape (P, k)
    confidence : ndarray, shape (P, k)
        As the fields of :class:`Assignment`.
    """
    mac = _mac_stack(previous_vectors, current_vectors, weights)
    cost = 1.0 - mac
    if predicted is not None:
        known = np.isfinite(predicted)
        distance = np.abs(np.where(known, predicted, 0.0)[:, :, None]
                          - current_values[:, None, :])
        scale = np.maximum(np.abs(np.where(known, predicted, 0.0)), 1.0)[:, :, None]
        cost = cost + np.where(known[:, :, None], eigenvalue_weight * distance / scale, 0.0)
    cost[~np.isfinite(cost)] = _UNMATCHED_COST  # a root without a value
    points, k, m = cost.shape
    index = np.full((points, k), -1, dtype=int)
    chosen_mac = np.full((points, k), np.nan)
    confidence = np.zeros((points, k))
    if k and m:
        rows, cols = _assignments(cost)  # (P, min(k, m)): the same count for all
        take = np.arange(points)[:, None]
        index[take, rows] = cols
        chosen_mac[take, rows] = paired_mac = mac[take, rows, cols]
        chosen = cost[take, rows, cols]
        if k * m > 1:
            others = cost.copy()
            others[take, rows, cols] = np.inf  # the runner-up: best other in the row or column
            runner_up = np.minimum(others.min(axis=2)[take, rows],
                                   others.min(axis=1)[take, cols])
            margin = np.ones(rows.shape)
            finite = np.isfinite(runner_up)
            margin[finite] = ((runner_up[finite] - chosen[finite])
                              / np.maximum(runner_up[finite] + chosen[finite], 1e-300))
        else:
            margin = np.ones(rows.shape)
        confidence[take, rows] = np.minimum(paired_mac, np.maximum(margin, 0.0))
    return index, chosen_mac, confidence


@dataclass(frozen=True)
class TrackedBranches:
    """Roots of a sequence of steps arranged in branches.

    Attributes
    ----------
    index : ndarray of int, shape (steps, branches)
        Index into each step's roots of the root on each branch, −1 where the branch has
        no root at that step.
    confidence : ndarray, shape (steps, branches)
        Confidence of the step that reached each root (1 at the first step; 0 where the
        branch has no root) [-].
    """

    index: np.ndarray
    confidence: np.ndarray

    @property
    def branches(self) -> int:
        """Number of branches."""
        return self.index.shape[1]


def track_branches(values, vectors, parameter=None, *, weights=None,
                   first_order=None) -> TrackedBranches:
    """Follow the roots of a sequence of steps (a continuation) branch by branch.

    Parameters
    ----------
    values : sequence of array_like of complex
        The eigenvalues of each step (the count may change from step to step) [per rev].
    vectors : sequence of array_like, shape (n, m_step)
        The mode vectors of each step [-].
    parameter : array_like, shape (steps,), optional
        The swept parameter at each step (e.g. θ [rad]), for the linear prediction of the
        eigenvalues; default the step number.
    weights : array_like, shape (n,), optional
        Structural mass of the coordinates [-].
    first_order : array_like of int, optional
        Order of the first step's roots on the branches; default ascending frequency.

    Returns
    -------
    TrackedBranches
        The first step's roots fill branches 0, 1, ...; a root that continues no branch
        (a pair that turned into two real roots) starts a new branch.
    """
    steps = len(values)
    parameter = np.arange(steps, dtype=float) if parameter is None else np.asarray(parameter,
                                                                                   float)
    values = [np.asarray(v) for v in values]
    first = values[0]
    if first_order is None:
        first_order = np.lexsort((first.real, first.imag))
    first_order = np.asarray(first_order, dtype=int)
    count = len(first_order)
    index_rows = [first_order.copy()]
    conf_rows = [np.ones(count)]
    # Per branch: its last vector, and (parameter, value) of its last two appearances.
    last_vec = np.asarray(vectors[0])[:, first_order].astype(complex)
    last_value = first[first_order].astype(complex)
    last_at = np.full(count, parameter[0])
    before_value = np.full(count, np.nan + 0j)
    before_at = np.full(count, np.nan)
    for step in range(1, steps):
        current, cur_vec = values[step], np.asarray(vectors[step])
        at = parameter[step]
        with np.errstate(invalid="ignore", divide="ignore"):
            slope = (last_value - before_value) / (last_at - before_at)
        predicted = np.where(np.isfinite(slope), last_value + slope * (at - last_at),
                             last_value)
        result = assign(last_vec, current, cur_vec, predicted=predicted, weights=weights)
        row, conf = result.index, result.confidence
        if result.new.size:  # new branches (e.g. a pair turning into two real roots)
            new = result.new
            row = np.concatenate([row, new])
            conf = np.concatenate([conf, np.zeros(new.size)])
            last_vec = np.concatenate([last_vec, cur_vec[:, new]], axis=1)
            last_value = np.concatenate([last_value, np.full(new.size, np.nan + 0j)])
            last_at = np.concatenate([last_at, np.full(new.size, np.nan)])
            before_value = np.concatenate([before_value, np.full(new.size, np.nan + 0j)])
            before_at = np.concatenate([before_at, np.full(new.size, np.nan)])
        have = row >= 0  # a branch without a root keeps its last vector and values
        moved = np.flatnonzero(have)
        before_value[moved], before_at[moved] = last_value[moved], last_at[moved]
        last_value[moved], last_at[moved] = current[row[moved]], at
        last_vec[:, moved] = cur_vec[:, row[moved]]
        index_rows.append(row)
        conf_rows.append(conf)
    branches = max(len(r) for r in index_rows)
    index = np.full((steps, branches), -1, dtype=int)
    confidence = np.zeros((steps, branches))
    for s, (r, c) in enumerate(zip(index_rows, conf_rows)):
        index[s, :len(r)] = r
        confidence[s, :len(c)] = c
    return TrackedBranches(index=index, confidence=confidence)


def _parent(index: tuple, categorical=()):
    """The grid neighbour a point is tracked from: its last non-zero index minus one (set
    to 0 on a ``categorical`` axis, whose values have no order: each is tracked from the
    first)."""
    for axis in range(len(index) - 1, -1, -1):
        if index[axis] > 0:
            parent = list(index)
            parent[axis] = 0 if axis in categorical else parent[axis] - 1
            return tuple(parent), axis
    return None, None


def track_branches_stacked(values, vectors, parameter, *, weights,
                           first_order=None) -> list | None:
    """:func:`track_branches` of several points at once, or None where it cannot be.

    The points of a lockstep stack (:mod:`hingeless.analyses.lockstep`) are tracked along
    the same path together: each step's MAC matrices, costs and confidences are computed
    for the whole stack in one pass of array operations and only the assignment itself is
    made point by point (:func:`scipy.optimize.linear_sum_assignment`). The arithmetic is
    :func:`assign`'s, which is this stack's with one point (``_assign_stack``); with each
    point's vectors laid out as :func:`track_branches` holds them (columns contiguous) the
    pairings and confidences are the same to the bit. It is done only where every point
    has the same number k of roots at every step (no branch starts on the way); else
    None, and each point is tracked on its own.

    Parameters
    ----------
    values : array_like of complex, shape (P, steps, k)
        The eigenvalues of each point at each step [per rev].
    vectors : array_like, shape (P, steps, n, k)
        Their mode vectors [-].
    parameter : array_like, shape (steps,) or (P, steps)
        The swept parameter at each step (θ [rad]), common or each point's [-].
    weights : array_like, shape (P, n)
        Structural mass of each point's coordinates [-].
    first_order : array_like of int, shape (P, k), optional
        Each point's order of its first step's roots on the branches, as
        :func:`track_branches`'s; default ascending frequency.

    Returns
    -------
    list of TrackedBranches or None
        The first step's roots in ``first_order`` (ascending frequency) on branches 0, 1,
        ..., as :func:`track_branches` orders them.
    """
    values = np.asarray(values)
    if values.ndim != 3 or values.shape[1] == 0 or values.shape[2] == 0:
        return None
    vectors = np.asarray(vectors)
    points, steps, count = values.shape
    parameter = np.asarray(parameter, dtype=float)
    # Per point (a column) where each has its own: the same arithmetic, broadcast.
    parameter = parameter.T[..., None] if parameter.ndim == 2 else parameter
    w = np.asarray(weights, dtype=float)  # (P, n)
    order = (np.stack([np.lexsort((v.real, v.imag)) for v in values[:, 0]])
             if first_order is None else np.asarray(first_order, dtype=int))  # (P, k)
    take = np.arange(points)[:, None]
    index = np.zeros((points, steps, count), dtype=int)
    confidence = np.ones((points, steps, count))
    index[:, 0] = order
    last_vec = _columns(np.take_along_axis(vectors[:, 0], order[:, None, :], axis=2))
    last_value = values[take, 0, order].astype(complex)
    last_at = parameter[0]
    before_value = np.full((points, count), np.nan + 0j)
    before_at = np.nan
    for step in range(1, steps):
        current, cur_vec, at = values[:, step], vectors[:, step], parameter[step]
        with np.errstate(invalid="ignore", divide="ignore"):
            slope = (last_value - before_value) / (last_at - before_at)
        predicted = np.where(np.isfinite(slope), last_value + slope * (at - last_at),
                             last_value)
        cols, _, step_confidence = _assign_stack(last_vec, current, cur_vec, predicted, w)
        if np.any(cols < 0):  # pragma: no cover - k roots for k branches: all paired
            return None
        index[:, step] = cols
        confidence[:, step] = step_confidence
        before_value, before_at = last_value, last_at
        last_value, last_at = current[take, cols], at
        last_vec = _columns(np.take_along_axis(cur_vec, cols[:, None, :], axis=2))
    return [TrackedBranches(index=index[p], confidence=confidence[p]) for p in range(points)]


def _columns(vectors) -> np.ndarray:
    """Complex mode vectors (P, n, k) laid out with each column contiguous, as
    :func:`track_branches` holds its last vectors (its sums then add in the same order)."""
    return np.swapaxes(np.ascontiguousarray(np.swapaxes(vectors, 1, 2), dtype=complex), 1, 2)


def grid_parent(index: tuple, categorical=()):
    """The grid index a point is tracked from by :func:`track_grid` (its last non-zero
    index minus one; 0 on a ``categorical`` axis), or None for the first point."""
    return _parent(index, categorical)[0]


def _neighbours(index: tuple, categorical=()):
    """Direct grid neighbours a point can be tracked from (one index lower, or the first
    value of a ``categorical`` axis), last axis first, each with its axis."""
    out = []
    for axis in range(len(index) - 1, -1, -1):
        if index[axis] > 0:
            neighbour = list(index)
            neighbour[axis] = 0 if axis in categorical else neighbour[axis] - 1
            out.append((tuple(neighbour), axis))
    return out


@dataclass(frozen=True)
class GridTracking:
    """Branches of the points of a grid, tracked across its axes.

    Attributes
    ----------
    maps : dict
        Flat grid index → array giving the global branch of each of the point's branches.
    confidence : dict
        Flat grid index → confidence of the assignment of each of its branches to the grid
        neighbour (1 for the reference point, 0 for a branch that starts there) [-].
    origin : list of (int, int)
        For each global branch, the (flat index, branch) of the point where it starts.
    """

    maps: dict
    confidence: dict
    origin: list


def track_grid(shape, points, *, categorical=()) -> GridTracking:
    """Track the branches of the points of a grid across its axes.

    Each point's branches are assigned (:func:`assign`) to those of its parent, the
    nearest point with data found by lowering its last non-zero index step by step, with
    the eigenvalues predicted by linear extrapolation along that axis. Branches left over
    (a point with more roots, e.g. more modes) are then assigned to the unused branches of
    its other lower neighbours, and only then start new global branches. The result does
    not depend on the order in which the points were computed. Along a ``categorical``
    axis (a model option: its values have no order and no trend) every value is tracked
    from the axis' first value, with the eigenvalues of that point as the prediction.

    Parameters
    ----------
    shape : tuple of int
        The grid's shape (``()`` for a single point).
    points : dict
        Flat index (C order) → ``(values, vectors, weights)``: the point's eigenvalues
        (k,) [per rev], mode vectors (n, k) and structural mass (n,) in a layout common to
        all points (:func:`embed_modes`); points without data are left out.
    categorical : collection of int
        The axes whose values are names (e.g. ``aero``, ``inflow_dynamics``).

    Returns
    -------
    GridTracking
    """
    maps: dict = {}
    confidence: dict = {}
    origin: list = []  # global branch -> (flat, local)
    vectors: dict = {}  # flat -> modes in global order
    values: dict = {}   # flat -> eigenvalues in global order
    masses: dict = {}   # flat -> structural mass

    def ravel(index):
        return int(np.ravel_multi_index(index, shape)) if shape else 0

    def padded(flat, size):
        """Eigenvalues of point ``flat`` in global order, NaN for the global branches it
        does not have (those started after it, or that it has no root on)."""
        value = values[flat]
        if len(value) < size:
            value = np.concatenate([value, np.full(size - len(value), np.nan + 1j * np.nan)])
        return value

    def predicted(at, axis):
        """Eigenvalues of point ``at``, extrapolated one step further along ``axis``.

        Points seen earlier know fewer global branches (a point with more roots, e.g.
        more modes or a pair split into two real roots, started new ones since): both
        are laid out over all current branches, and a branch missing at either point is
        predicted by its last value, or not at all (NaN: MAC alone decides)."""
        size = len(origin)
        value = padded(ravel(at), size)
        before = list(at)
        before[axis] -= 1
        if axis in categorical or before[axis] < 0 or ravel(tuple(before)) not in values:
            return value
        previous = padded(ravel(tuple(before)), size)
        trend = value + (value - previous)
        return np.where(np.isfinite(trend), trend, value)

    for flat in sorted(points):
        first, modes, weights = points[flat]
        first = np.asarray(first)
        local = len(first)
        index = tuple(int(i) for i in np.unravel_index(flat, shape)) if shape else ()
        parent, axis = _parent(index, categorical)
        while parent is not None and ravel(parent) not in vectors:
            parent, axis = _parent(parent, categorical)
        candidates = [] if parent is None else [(parent, axis)]
        candidates += [(n, a) for n, a in _neighbours(index, categorical)
                       if n != parent and ravel(n) in vectors]
        mapping = np.full(local, -1, dtype=int)
        conf = np.zeros(local)
        if parent is None:
            conf[:] = 1.0  # the reference point: its branches define the global ones
        for neighbour, along in candidates:
            left = np.flatnonzero((mapping < 0) & np.isfinite(first))
            nflat = ravel(neighbour)
            used = set(mapping[mapping >= 0].tolist())
            slots = np.array([g for g in np.flatnonzero(np.isfinite(values[nflat]))
                              if g not in used], dtype=int)
            if not left.size or not slots.size:
                continue
            result = assign(vectors[nflat][:, slots], first[left], modes[:, left],
                            predicted=predicted(neighbour, along)[slots],
                            weights=np.sqrt(weights * masses[nflat]))
            for k, j in enumerate(result.index):
                if j >= 0:
                    mapping[left[j]] = slots[k]
                    conf[left[j]] = result.confidence[k]
        for j in np.flatnonzero(mapping < 0):
            mapping[j] = len(origin)
            origin.append((flat, j))
        maps[flat] = mapping
        confidence[flat] = conf
        total = len(origin)
        vec = np.zeros((modes.shape[0], total), dtype=complex)
        val = np.full(total, np.nan + 1j * np.nan)
        vec[:, mapping] = modes
        val[mapping] = first
        vectors[flat], values[flat], masses[flat] = vec, val, np.asarray(weights, float)
    return GridTracking(maps=maps, confidence=confidence, origin=origin)


def embed_modes(modes, bending: int, torsion: int, *, size_bending: int, size_torsion: int,
                weights=None):
    """Mode vectors laid out for a common basis of ``size_bending``/``size_torsion`` modes.

    The elastic blade's coordinates are (lag V_1..V_N, flap W_1..W_N, torsion Φ_1..Φ_N)
    in the same cantilever shapes whatever N, so a vector of N modes is that of a larger
    basis with zeros in the extra slots; the rigid blade's (ζ, β) are put in the V_1 and
    W_1 slots. This makes the MAC meaningful between grid points with different ``modes``
    or ``torsion`` options.

    Parameters
    ----------
    modes : array_like, shape (2 * bending + torsion, k)
        Mode vectors [-].
    bending, torsion : int
        Bending and torsion coordinates per direction of ``modes`` [-].
    size_bending, size_torsion : int
        Those of the common layout (≥ the given ones) [-].
    weights : array_like, shape (2 * bending + torsion,), optional
        Structural mass of the coordinates, laid out the same way (zeros in extra slots).

    Returns
    -------
    vectors : ndarray, shape (2 * size_bending + size_torsion, k)
    weights : ndarray or None
    """
    modes = np.asarray(modes)
    size = 2 * size_bending + size_torsion
    out = np.zeros((size, modes.shape[1]), dtype=modes.dtype)
    slots = np.concatenate([np.arange(bending), size_bending + np.arange(bending),
                            2 * size_bending + np.arange(torsion)]).astype(int)
    out[slots] = modes
    laid = None
    if weights is not None:
        laid = np.zeros(size)
        laid[slots] = np.asarray(weights, dtype=float)
    return out, laid


# ------------------------------------------------------------- by the eigenvalues alone


def pair_roots(previous: np.ndarray, current: np.ndarray):
    """The one pairing of two sets of roots by their values: optimal assignment on the
    distance in the complex plane, :math:`c_{ij} = |s_i - s_j|` (no eigenvectors: the
    critical pitch's scan, the transfer of names between two analyses of one equilibrium).

    Returns
    -------
    rows, cols : ndarray of int
        Pairs: ``previous[rows[k]]`` goes with ``current[cols[k]]`` (min(len) of them).
    cost : ndarray, shape (len(previous), len(current))
    """
    cost = np.abs(previous[:, None] - current[None, :])
    rows, cols = _assignment(cost)
    return rows, cols, cost


def match_roots(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Index into ``current`` of the root that continues each root of ``previous``.

    Optimal assignment on the distance in the complex plane (small pitch steps; pass the
    previous roots extrapolated to the current step, see :func:`predict_roots`); roots
    that appear or vanish (a pair turning real) are matched to the nearest one left.
    """
    cost = np.abs(previous[:, None] - current[None, :])
    best = _row_minima(cost)
    if best is not None:  # each root's nearest: index = argmin, the pairs the same
        return best
    rows, cols = _solved_assignment(cost)  # the rows' minima tested already
    index = np.argmin(cost, axis=1)
    index[rows] = cols
    return index


def predict_roots(last, before, ratio):
    """Roots extrapolated linearly one step on: ``last + ratio * (last - before)``.

    ``before`` holds each root's value one step earlier (NaN where it has none; its last
    value is then the prediction); ``ratio`` is the new step over the old one.
    """
    last = np.asarray(last)
    trend = last + ratio * (last - np.asarray(before))
    return np.where(np.isfinite(trend), trend, last)


ASSIGNMENT_GAP = 1e-9
"""Relative margin [-] by which every row's least cost must beat the row's next one for
:func:`_assignments` to take the rows' minima as the optimal assignment without
:func:`scipy.optimize.linear_sum_assignment`."""


def _assignments(cost):
    """:func:`scipy.optimize.linear_sum_assignment` of each problem of a stack ``cost``
    (P, k, m), as its (rows, cols), each (P, min(k, m)).

    Where k <= m and each row's least cost is in a column of its own and beats the row's
    next cost by more than :data:`ASSIGNMENT_GAP` (relative), the rows' minima are the one
    optimal assignment: any other gives some row more and none less. That is what
    linear_sum_assignment returns (rows 0 to k-1, their columns), found here for the whole
    stack at once; the other problems, one by one, to
    :func:`~hingeless.analyses.assignment.optimal_assignment` (linear_sum_assignment's
    algorithm and pairs, without importing scipy.optimize, 0.1-0.3 s of start-up), or
    where a cost is not finite to linear_sum_assignment itself (its errors and its
    infinite costs).
    """
    points, k, m = cost.shape
    rows = np.tile(np.arange(min(k, m)), (points, 1))
    cols = np.empty((points, min(k, m)), dtype=rows.dtype)
    if not (k and m):
        return rows, cols
    plain = np.zeros(points, dtype=bool)
    if k <= m:
        best = np.argmin(cost, axis=2)
        if m > 1:
            ordered = np.partition(cost, 1, axis=2)
            least, next_least = ordered[:, :, 0], ordered[:, :, 1]
            clear = next_least - least > ASSIGNMENT_GAP * (1.0 + np.abs(least))
        else:
            clear = np.ones((points, k), dtype=bool)
        taken = np.sort(best, axis=1)
        distinct = (np.diff(taken, axis=1) != 0).all(axis=1)
        plain = clear.all(axis=1) & distinct
        cols[plain] = best[plain]
    for p in np.flatnonzero(~plain):
        rows[p], cols[p] = _solved_assignment(cost[p])
    return rows, cols


def _solved_assignment(cost):
    """The optimal assignment of one problem ``cost`` (k, m) by the algorithm:
    :func:`~hingeless.analyses.assignment.optimal_assignment`, or where a cost is not
    finite :func:`scipy.optimize.linear_sum_assignment` itself (its errors and its infinite
    costs)."""
    if np.isfinite(cost).all():
        return optimal_assignment(cost)
    from scipy.optimize import linear_sum_assignment

    return linear_sum_assignment(cost)


def _row_minima(cost):
    """The columns of the rows' minima of one problem ``cost`` (k, m) when they are its one
    optimal assignment by :func:`_assignments`' test (k <= m, each row's least cost in a
    column of its own and beating the row's next cost by more than :data:`ASSIGNMENT_GAP`,
    relative), else None: the test on the 2-D array, without the stack's bookkeeping (a
    θ_crit scan asks for one problem at each of its steps)."""
    k, m = cost.shape
    if not 0 < k <= m:
        return None
    # The arrays' own methods: numpy's functions (np.argmin, np.partition: a copy
    # partitioned) are the same arithmetic, but their dispatch was half of a scan step's
    # match of 18 roots (14 → 7 µs).
    best = cost.argmin(axis=1)
    if m > 1:
        ordered = cost.copy()
        ordered.partition(1, axis=1)
        least = ordered[:, 0]
        if not (ordered[:, 1] - least > ASSIGNMENT_GAP * (1.0 + np.abs(least))).all():
            return None
    if k > 1 and len(set(best.tolist())) < k:  # two rows' minima in one column
        return None
    return best


def _assignment(cost):
    """:func:`scipy.optimize.linear_sum_assignment` of one problem: the rows' minima where
    they settle it (:func:`_row_minima`), else :func:`_solved_assignment`."""
    cost = np.asarray(cost)
    best = _row_minima(cost)
    if best is not None:
        return np.arange(cost.shape[0]), best
    return _solved_assignment(cost)
