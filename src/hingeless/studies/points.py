"""What one grid point, or one chunk of them, computes: plain records of arrays.

An eigenvalue point is continued from θ = 0 along the θ axis with every branch tracked
(:func:`eigen_point`); a critical point is a θ_crit search (:func:`critical_point`). The
points of a chunk that share a structure go in lockstep (:func:`eigen_points`,
:func:`critical_points`; :mod:`hingeless.analyses.lockstep`). :func:`run_chunk` is the task
an executor runs (:mod:`hingeless.studies.execution`); the records are what the store keeps
and the Dataset is assembled from (:mod:`hingeless.studies.dataset`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..analyses.analysis import build_equations, equivalent_rigid_frequencies
from ..analyses.equilibrium import CONTINUATION_STEP, continuation_path
from ..analyses.continuation import continue_equilibrium
from ..analyses.critical import search_critical_pitch
from ..analyses.linear import MIXED_THRESHOLD, linear_analysis
from ..analyses.tracking import (embed_modes, grid_parent, track_branches,
                                 track_branches_stacked, track_grid)
from ..errors import ConvergenceError, ParameterError
from ..model.equations import DIRECTIONS
from ..model.parameters import Case
from .grid import NAMED_OPTIONS, SWITCH_OPTIONS, SweepSpec

__all__ = ["LABELS", "eigen_point", "eigen_points", "critical_point", "critical_points",
           "map_seeds", "run_chunk"]

LABELS = DIRECTIONS + ("inflow",)
"""Root labels of the datasets, indexed by the integer label codes (−1: none); ``"inflow"``
is the inflow root of ``inflow_dynamics="dynamic"``."""


def theta_path(thetas):
    """Continuation path from θ = 0 through the ascending targets
    (:func:`hingeless.analyses.equilibrium.continuation_path`).

    Returns the path, the index in it where the tracked part starts (the first target) and
    the path index of each target.
    """
    path, targets = continuation_path(thetas, CONTINUATION_STEP)
    return path, targets[0], targets


def one_line(exc: BaseException) -> str:
    """An error's message on one line (its type's name if it has none): a record's
    ``message``."""
    return " ".join(str(exc).split()) or type(exc).__name__


@dataclass(frozen=True)
class _Solved:
    """What a sweep keeps of one :class:`hingeless.analyses.stability.Stability` (no Root records)."""

    theta: float
    equilibrium: Any
    eigenvalues: np.ndarray
    modes: np.ndarray
    fractions: np.ndarray
    static_jacobian: np.ndarray
    tangent: np.ndarray | None = None


def _analyze(equations, equilibrium) -> _Solved:
    """:func:`hingeless.analyses.stability.analyze` without its Root records: the same calls in the
    same order, so the same numbers bit for bit."""
    linear = linear_analysis(equations, equilibrium, tangent=True)
    return _Solved(float(equilibrium.theta), equilibrium, linear.eigenvalues, linear.modes,
                   linear.fractions, linear.static_jacobian, linear.tangent)


def _continue(equations, theta, history):
    """One continuation step, as :func:`hingeless.analyses.stability.sweep` makes it point
    after point (``segments=1``)."""
    return _analyze(equations, continue_equilibrium(equations, theta, history))


POINT_FAILURES = (ConvergenceError, np.linalg.LinAlgError, FloatingPointError, ParameterError)
"""What ends a grid point without ending the sweep: its record keeps the message."""


def eigen_point(case: Case, thetas) -> dict:
    """Equilibrium and tracked eigenvalues of one case at the ascending ``thetas``.

    The equilibria are continued from θ = 0 exactly as
    :func:`hingeless.analyses.stability.sweep` does point after point (``segments=1``)
    along :func:`theta_path`; the roots are tracked along the whole path
    (:func:`hingeless.analyses.tracking.track_branches`, first θ in ascending frequency). A failed
    continuation step ends the point: the θ values reached keep their results.

    Parameters
    ----------
    case : Case
        The grid point's case.
    thetas : sequence of float
        Ascending pitch angles [rad].

    Returns
    -------
    dict
        Plain arrays (the chunk files' names, not the Dataset's): ``frequency``,
        ``decay_rate`` (−Re s), ``damping_ratio``, ``label`` (index
        into ``("lag", "flap", "torsion")``, −1 for none), ``mixed``, ``confidence`` of
        shape (T, branches); ``fractions`` (T, branches, 3); ``tip_flap``, ``tip_lag``,
        ``tip_twist``, ``inflow``, ``residual``, ``iterations``, ``converged`` of shape
        (T,); ``modes`` (n, branches) at the first θ and ``layout`` (bending, torsion
        coordinates per direction); ``message`` (empty when every θ converged).
    """
    thetas = [float(t) for t in thetas]
    message = ""
    solved = []  # Stability along the tracked part of the path
    try:
        equations = build_equations(case)
        path, start, targets = theta_path(thetas)
        history = []
        for step, theta in enumerate(path):
            try:
                result = _continue(equations, theta, history)
            except POINT_FAILURES as exc:
                message = one_line(exc)
                break
            history = (history + [result])[-3:]
            if step >= start:
                solved.append(result)
    except ParameterError as exc:  # e.g. a rigid blade whose flap frequency is <= 1
        message = one_line(exc)
        equations, start, targets = None, 0, []
    return _eigen_record(equations, thetas, solved, message, start, targets)


def _eigen_record(equations, thetas, solved, message, start, targets, tracked=None) -> dict:
    """The record of :func:`eigen_point` from the solved tracked part of the path
    (``tracked``: its branches, if tracked already with its lockstep stack)."""
    count = len(thetas)
    record = {
        "tip_flap": np.full(count, np.nan), "tip_lag": np.full(count, np.nan),
        "tip_twist": np.full(count, np.nan), "inflow": np.full(count, np.nan),
        "residual": np.full(count, np.nan), "iterations": np.full(count, -1, dtype=np.int64),
        "converged": np.zeros(count, dtype=bool), "message": "",
    }
    record["message"] = message
    reached = [t for t, index in enumerate(targets) if index - start < len(solved)]
    if not reached:
        empty = np.zeros((count, 0))
        record.update(
            frequency=empty, decay_rate=empty, damping_ratio=empty,
            label=np.zeros((count, 0), dtype=np.int8), mixed=np.zeros((count, 0), dtype=bool),
            confidence=empty, fractions=np.zeros((count, 0, 3)),
            modes=np.zeros((0 if equations is None else equations.size, 0), dtype=complex),
            layout=np.array([0, 0] if equations is None else [equations.nb, equations.nt]),
            weights=np.zeros(0) if equations is None else equations.structural_mass.copy(),
        )
        return record
    if tracked is None:
        tracked = track_branches(
            [st.eigenvalues for st in solved], [st.modes for st in solved],
            [st.theta for st in solved], weights=equations.structural_mass,
        )
    branches = tracked.branches
    shape = (count, branches)
    values = np.full(shape, np.nan + 1j * np.nan)
    fractions = np.full(shape + (3,), np.nan)
    confidence = np.full(shape, np.nan)
    previous_step = 0
    for t in reached:
        step = targets[t] - start
        st = solved[step]
        index = tracked.index[step]
        have = index >= 0
        values[t, have] = st.eigenvalues[index[have]]
        fractions[t, have] = st.fractions[index[have]]
        # Confidence of reaching θ_t: the weakest step since the previous target.
        window = tracked.confidence[previous_step + 1:step + 1] if step > 0 else \
            tracked.confidence[:1]
        confidence[t] = window.min(axis=0) if len(window) else 1.0
        confidence[t, ~have] = np.nan
        previous_step = step
        eq = st.equilibrium
        record["tip_flap"][t], record["tip_lag"][t] = eq.tip_flap, eq.tip_lag
        record["tip_twist"][t], record["inflow"][t] = eq.tip_twist, eq.inflow
        record["residual"][t], record["iterations"][t] = eq.residual, eq.iterations
        record["converged"][t] = True
    real, imag = values.real, np.maximum(values.imag, 0.0)
    modulus = np.hypot(real, imag)
    with np.errstate(invalid="ignore", divide="ignore"):
        damping = np.where(modulus > 0, -real / modulus, 0.0)
    damping[np.isnan(real)] = np.nan
    top = np.argmax(np.nan_to_num(fractions, nan=-1.0), axis=2)
    present = ~np.isnan(real)
    label = np.where(present, top, -1).astype(np.int8)
    mixed = present & (np.max(np.nan_to_num(fractions, nan=0.0), axis=2) < MIXED_THRESHOLD)
    first = solved[0]
    modes = np.zeros((equations.size, branches), dtype=complex)
    index0 = tracked.index[0]
    # The branch of the inflow root (the last root of each analysis with the inflow state).
    inflow_branch = -1
    if equations.options.inflow_dynamics == "dynamic":
        found = np.flatnonzero(index0 == len(first.eigenvalues) - 1)
        inflow_branch = int(found[0]) if found.size else -1
    modes[:, index0 >= 0] = first.modes[:, index0[index0 >= 0]]
    record.update(
        frequency=imag, decay_rate=-real, damping_ratio=damping, label=label, mixed=mixed,
        confidence=confidence, fractions=fractions, modes=modes,
        layout=np.array([equations.nb, equations.nt]),
        weights=equations.structural_mass.copy(), inflow_branch=inflow_branch,
    )
    return record


def critical_point(case: Case, theta_range, band=None, min_growth: float = 0.0,
                   max_stride: int | None = None) -> dict:
    """θ_crit of one case by :func:`hingeless.analyses.critical.search_critical_pitch`, as
    plain values.

    Parameters
    ----------
    case : Case
        The grid point's case.
    theta_range : (float, float)
        Search range (start, stop) [rad].
    band, min_growth : optional
        The filters of :func:`hingeless.analyses.critical.search_critical_pitch`.
    max_stride : int, optional
        Its scan's most grid steps in one step (None: its default).

    Returns
    -------
    dict
        ``theta_crit`` [rad] (NaN when no root crosses in the range), ``label`` (index into
        ``("lag", "flap", "torsion")``, −1 for none), ``frequency`` at the crossing
        [per rev], ``unstable_at_start`` (counted roots already unstable at the start;
        θ_crit is then the start), ``excluded`` (unstable roots the filters left out),
        ``name`` (the unstable root's in-vacuo mode, e.g. ``"torsion 1"``),
        ``evaluations``, ``lag_frequency`` and ``flap_frequency`` (rotating, in vacuo,
        θ = 0 [per rev]) and ``message`` (empty unless the point failed).
    """
    record = _critical_blank()
    try:
        equations = _critical_start(case, record)
        strides = {} if max_stride is None else {"max_stride": max_stride}
        result = search_critical_pitch(equations, *theta_range, band=band,
                                       min_growth=min_growth, **strides)
    except POINT_FAILURES as exc:
        record["message"] = one_line(exc)
        return record
    return _critical_record(record, result)


def _critical_blank() -> dict:
    """:func:`critical_point`'s record of a point without results."""
    return {"theta_crit": np.nan, "label": np.int8(-1), "frequency": np.nan,
            "unstable_at_start": np.int64(0), "evaluations": np.int64(0),
            "lag_frequency": np.nan, "flap_frequency": np.nan, "message": "",
            "excluded": np.int64(0), "name": ""}


def _critical_start(case: Case, record: dict):
    """The case's equations, with the rotating frequencies of :func:`critical_point` set
    in ``record``."""
    equations = build_equations(case)
    if case.options.model == "rigid":
        flap, lag = equations.rigid_frequencies
    else:
        flap, lag = equivalent_rigid_frequencies(case.blade, case.options.modes)
    record["flap_frequency"], record["lag_frequency"] = float(flap), float(lag)
    return equations


def _critical_record(record, result):
    """:func:`critical_point`'s record filled from a CriticalPitch."""
    record["unstable_at_start"] = np.int64(len(result.unstable_at_start))
    record["excluded"] = np.int64(len(result.excluded))
    record["evaluations"] = np.int64(result.evaluations)
    if result.theta_crit is not None:
        record["theta_crit"] = float(result.theta_crit)
        record["label"] = np.int8(LABELS.index(result.label))
        record["frequency"] = float(result.frequency)
        record["name"] = str(result.name or "")
    return record


def run_chunk(spec: SweepSpec, index: int) -> list:
    """Compute the grid points of chunk ``index`` (the task a worker runs).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    index : int
        Chunk number, 0 to ``spec.chunks - 1``.

    Returns
    -------
    list of dict
        One record per grid point (``eigen_point`` or ``critical_point``) with its flat
        index under ``"point"``.
    """
    if not spec.critical:
        out = eigen_points([(flat, spec.point_case(flat)) for flat in spec.chunk_range(index)],
                           spec.thetas)
    else:
        out = critical_points([(flat, spec.point_case(flat)) for flat in spec.chunk_range(index)],
                              spec.theta_range, spec.band, spec.min_growth, shape=spec.shape,
                              scan_stride=spec.scan_stride)
    for record in out:
        _per_nominal_rev(record, spec.point_speed(record["point"]))
    name_chunk_origins(spec, out)  # eigenvalue sweeps: the names, here and not in the caller
    return out


def map_seeds(flats, shape) -> list:
    """The seeds of a chunk's map search (:func:`hingeless.analyses.lockstep.critical_points`):
    the grid points in a checkerboard, those whose indices sum to an even number first,
    each of the others after its neighbours along every axis (one index up or down) that
    are in ``flats``.

    Parameters
    ----------
    flats : sequence of int
        Flat indices (C order) of the points, in the order of the call.
    shape : tuple of int
        The grid's shape.

    Returns
    -------
    list of tuple of int
        Per point, the positions in ``flats`` of its seeds (empty for the even ones).
    """
    shape = tuple(int(n) for n in shape)
    where = {int(f): k for k, f in enumerate(flats)}
    out = []
    for flat in flats:
        index = np.unravel_index(int(flat), shape)
        if sum(int(i) for i in index) % 2 == 0:
            out.append(())
            continue
        near = []
        for axis, n in enumerate(shape):
            for move in (-1, 1):
                i = int(index[axis]) + move
                if 0 <= i < n:
                    other = list(index)
                    other[axis] = i
                    k = where.get(int(np.ravel_multi_index(other, shape)))
                    if k is not None:
                        near.append(k)
        out.append(tuple(near))
    return out


def critical_points(points, theta_range, band=None, min_growth: float = 0.0, *,
                    lockstep: bool = True, shape=None, scan_stride: int | None = None) -> list:
    """:func:`critical_point` of several cases, their θ_crit scans in lockstep.

    Points whose equations share a structure (:func:`hingeless.analyses.lockstep.structure_key`,
    the inflow perturbation ``inflow_dynamics`` included) scan θ and refine their brackets
    together (:func:`hingeless.analyses.lockstep.critical_points`); a point alone in its
    structure, or one that cannot be built, goes through
    :func:`critical_point`. Without ``shape``, θ_crit equals :func:`critical_point`'s to
    the refinement tolerance, 1e-8 rad (measured ~1e-13), and the labels, names, counts and
    ``evaluations`` are the same; with it, the map search (below).

    Parameters
    ----------
    points : sequence of (int, Case)
        Flat index and case of each grid point.
    theta_range : (float, float)
        Search range (start, stop) [rad].
    band, min_growth : optional
        The filters of :func:`hingeless.analyses.critical.search_critical_pitch`.
    lockstep : bool
        False: every point by :func:`critical_point` on its own.
    shape : tuple of int, optional
        The grid's shape, of which the flat indices are (C order): the map search
        (:func:`map_seeds`), each point of a chunk after its solved neighbours; θ_crit
        equals the one-point search's to the refinement tolerance wherever the map's scan
        steps over nothing the one-point scan sees (measured on 12 × 12, 40 × 40 and
        100 × 100 maps: the same points cross, with the same names, θ_crit within
        3.6e-11 rad), ``evaluations`` are the map search's. None: the one-point search in
        lockstep.
    scan_stride : int, optional
        Most grid steps in one step of the map's scan (None: its default,
        :data:`hingeless.analyses.scan.MAP_STRIDE`; a seeded point's onto a grid point
        its neighbours solved up to :data:`~hingeless.analyses.scan.MAP_REACH` times
        that); the one-point scans (without
        ``shape``, and of a point alone in its structure) take at most this many too
        (their default :data:`~hingeless.analyses.scan.MAX_STRIDE` when it is more).
        1: every grid point, the reference.

    Returns
    -------
    list of dict
        The records, in the order of ``points``, with ``"point"`` set.
    """
    from ..analyses import lockstep as _lockstep
    from ..analyses.scan import MAP_STRIDE, MAX_STRIDE

    map_stride = MAP_STRIDE if scan_stride is None else int(scan_stride)
    one_point = None if scan_stride is None else min(MAX_STRIDE, map_stride)
    records = {}
    groups: dict = {}
    for flat, case in points:
        if not lockstep:
            records[flat] = critical_point(case, theta_range, band, min_growth, one_point)
            continue
        record = _critical_blank()
        try:
            equations = build_equations(case)
        except POINT_FAILURES as exc:
            record["message"] = one_line(exc)
            records[flat] = record
            continue
        groups.setdefault(_lockstep.structure_key(equations), []).append(
            (flat, case, equations, record))
    for members in groups.values():
        if len(members) == 1:
            flat, case, _, _ = members[0]
            records[flat] = critical_point(case, theta_range, band, min_growth, one_point)
            continue
        if members[0][1].options.model == "rigid":
            frequencies = [m[2].rigid_frequencies for m in members]
        else:  # equivalent_rigid_frequencies of every member, in one batch
            frequencies = _lockstep.rotating_frequencies([m[1].blade for m in members],
                                                         members[0][1].options.modes)
        for (_, _, _, record), (flap, lag) in zip(members, frequencies):
            record["flap_frequency"], record["lag_frequency"] = float(flap), float(lag)
        seeds = None if shape is None else map_seeds([m[0] for m in members], shape)
        results = _lockstep.critical_points(
            [m[2] for m in members], *theta_range, band=band, min_growth=min_growth,
            failures=POINT_FAILURES, seeds=seeds, max_stride=one_point, map_stride=map_stride)
        for (flat, _, _, record), result in zip(members, results):
            if isinstance(result, BaseException):
                record["message"] = one_line(result)
                records[flat] = record
            else:
                records[flat] = _critical_record(record, result)
    return _in_point_order(points, records)


def _in_point_order(points, records: dict) -> list:
    """The records of ``points`` ((flat index, case) pairs) in their order, each with its
    flat index as ``"point"``."""
    out = []
    for flat, _ in points:
        record = records[flat]
        record["point"] = flat
        out.append(record)
    return out


_RATES = ("frequency", "decay_rate", "lag_frequency", "flap_frequency")


def _per_nominal_rev(record: dict, speed: float) -> None:
    """Frequencies and decay rates of a point at Ω = s Ω₀, computed per rev of Ω, made per
    rev of Ω₀ (times s, :func:`hingeless.analyses.campbell_diagram.at_speed`); damping ratios
    and θ_crit do not change."""
    if speed == 1.0:
        return
    for key in _RATES:
        if key in record:
            record[key] = record[key] * speed


def eigen_points(points, thetas, *, lockstep: bool = True) -> list:
    """:func:`eigen_point` of several cases, carried along the θ path in lockstep.

    Points whose equations share a structure (:func:`hingeless.analyses.lockstep.structure_key`)
    are continued together (:class:`hingeless.analyses.lockstep.LockstepPath`); a point alone in
    its structure, or one that cannot be built, goes through :func:`eigen_point`. The
    results equal :func:`eigen_point`'s to rounding (batched matrix products round
    differently; eigenvalues within 1e-10 relative).

    Parameters
    ----------
    points : sequence of (int, Case)
        Flat index and case of each grid point.
    thetas : sequence of float
        Ascending pitch angles [rad].
    lockstep : bool
        False: every point by :func:`eigen_point` on its own.

    Returns
    -------
    list of dict
        The records, in the order of ``points``, with ``"point"`` set.
    """
    from ..analyses.lockstep import LockstepPath, structure_key

    thetas = [float(t) for t in thetas]
    records = {}
    groups: dict = {}
    for flat, case in points:
        try:
            equations = build_equations(case) if lockstep else None
        except ParameterError:
            equations = None
        if equations is None:
            records[flat] = eigen_point(case, thetas)
            continue
        groups.setdefault(structure_key(equations), []).append((flat, case, equations))
    path, start, targets = theta_path(thetas)
    for members in groups.values():
        if len(members) == 1:
            flat, case, _ = members[0]
            records[flat] = eigen_point(case, thetas)
            continue
        equations = [m[2] for m in members]
        runner = LockstepPath(equations)

        def fallback(p, theta, history):
            return _continue(equations[p], theta, history)

        solved, errors = runner.run(path, _Solved, fallback, POINT_FAILURES)
        tracked = _tracked_in_lockstep(equations, [points_solved[start:]
                                                   for points_solved in solved])
        for (flat, _, eqs), points_solved, error, branches in zip(members, solved, errors,
                                                                  tracked):
            message = "" if error is None else one_line(error)
            records[flat] = _eigen_record(eqs, thetas, points_solved[start:], message, start,
                                          targets, tracked=branches)
    return _in_point_order(points, records)


# ------------------------------------------------ what the Dataset needs, made in the worker


def first_theta_keys(records) -> dict:
    """The cross-grid tracking keys of records: flat index → (eigenvalues at the first θ,
    modes and structural mass in the layout common to these records,
    :func:`hingeless.analyses.tracking.embed_modes`); a point without branches or failed
    at its first θ is left out."""
    if not records:
        return {}
    layout_max = (max(int(r["layout"][0]) for r in records),
                  max(int(r["layout"][1]) for r in records))
    keys = {}
    for record in records:
        if record["frequency"].shape[1] == 0 or not record["converged"][0]:
            continue
        first = -record["decay_rate"][0] + 1j * record["frequency"][0]
        bending, torsion = (int(v) for v in record["layout"])
        modes, weights = embed_modes(record["modes"], bending, torsion,
                                     size_bending=layout_max[0], size_torsion=layout_max[1],
                                     weights=record["weights"])
        keys[record["point"]] = (first, modes, weights)
    return keys


def categorical_axes(spec: SweepSpec) -> set:
    """The grid axes whose values are names or switches (tracked from the axis' first
    value)."""
    return {k for k, axis in enumerate(spec.axes)
            if axis.name in NAMED_OPTIONS or axis.name in SWITCH_OPTIONS}


def first_theta_names(case: Case, first_theta: float, record: dict, speed: float = 1.0):
    """The in-vacuo names of a record's branches at its first θ.

    At θ = 0 the roots are followed from the blade in vacuo (Lock number 0) to the
    point's Lock number, then along the continuation to the first θ with the mode tracker
    (:func:`hingeless.analyses.stability.carry_names`); each branch present at the first θ
    is one of those roots (the same continuation), paired with it by its eigenvalue.

    Parameters
    ----------
    case : Case
        The grid point's case.
    first_theta : float
        The first θ of the sweep's axis [rad].
    record : dict
        The point's record (:func:`eigen_point`), frequencies per rev of the nominal speed.
    speed : float
        The point's rotor speed over the nominal one, s = Ω/Ω₀: the record's roots are
        paired with the analysis' at the point's own speed (per rev of Ω, the record's
        divided by s) [-].

    Returns
    -------
    names : ndarray of str
        Each branch's name ("" for a branch without a root at the first θ).
    codes : ndarray of int8
        Index into ``LABELS`` of its in-vacuo direction (−1: none).
    vacuum : ndarray
        Its in-vacuo frequency at θ = 0 [per rev] (NaN: none).

    Raises
    ------
    ConvergenceError, ParameterError, ...
        One of :data:`POINT_FAILURES` if the continuation from vacuum fails.
    """
    from ..analyses.stability import carry_names, match_roots
    from ..analyses.stability import sweep as stability_sweep

    branches = record["frequency"].shape[1]
    names = np.full(branches, "", dtype=object)
    codes = np.full(branches, -1, dtype=np.int8)
    vacuum = np.full(branches, np.nan)
    equations = build_equations(case)
    path = continuation_path([first_theta])[0]
    first = carry_names(equations, stability_sweep(equations, path))[-1]
    found = [r.name for r in first.roots]
    labels = [r.label for r in first.roots]
    frequencies = [np.nan if r.vacuum_frequency is None else r.vacuum_frequency
                   for r in first.roots]
    values = (-record["decay_rate"][0] + 1j * record["frequency"][0]) / speed
    have = np.flatnonzero(np.isfinite(values))
    roots = first.eigenvalues.real + 1j * np.maximum(first.eigenvalues.imag, 0.0)
    # Each branch present there is one of the roots (no more branches than roots).
    for j, k in zip(have, match_roots(values[have], roots)):
        names[j], codes[j], vacuum[j] = found[k], LABELS.index(labels[k]), frequencies[k]
    return names.astype(str), codes, vacuum


_LAYOUT_OPTIONS = ("model", "modes", "torsion", "inflow_dynamics")
"""The options that set how many roots a point has and how its coordinates are laid out."""


def name_chunk_origins(spec: SweepSpec, records: list) -> None:
    """Name, in the worker, the branches that may start in this chunk (set in the records).

    The chunk's points are tracked across the grid among themselves
    (:func:`hingeless.analyses.tracking.track_grid`, as the caller tracks all of them);
    the points where a branch starts are named by :func:`first_theta_names`, except the
    chunk's first point when its grid parent (in an earlier chunk) has the same layout of
    roots (:data:`_LAYOUT_OPTIONS`), whose branches then continue that parent's. The
    caller names any branch start this leaves out (a point whose roots outnumber its
    parent's, e.g. a pair split into two real roots), so the names never depend on the
    chunking. A record named here carries ``branch_names``, ``branch_codes``,
    ``branch_vacuum`` (per branch) and ``naming_error`` (empty, or the failure's type and
    message when the naming raised something other than :data:`POINT_FAILURES`; a point
    failure leaves its names empty, its branches keep their largest-share names).
    """
    if not records or spec.critical:
        return
    categorical = categorical_axes(spec)
    tracked = track_grid(spec.shape, first_theta_keys(records), categorical=categorical)
    starts = sorted({flat for flat, _ in tracked.origin})
    first = records[0]["point"]
    if first in starts and first != 0 and spec.axes:
        index = tuple(int(i) for i in np.unravel_index(first, spec.shape))
        parent = grid_parent(index, categorical)
        try:
            mine = spec.point_case(first).options
            theirs = (None if parent is None else
                      spec.point_case(int(np.ravel_multi_index(parent, spec.shape))).options)
        except POINT_FAILURES:  # named here, to be safe
            theirs = None
        if theirs is not None and all(getattr(mine, k) == getattr(theirs, k)
                                      for k in _LAYOUT_OPTIONS):
            starts.remove(first)
    by_point = {r["point"]: r for r in records}
    for flat in starts:
        record = by_point[flat]
        branches = record["frequency"].shape[1]
        names, codes = np.full(branches, "", dtype=str), np.full(branches, -1, dtype=np.int8)
        vacuum, error = np.full(branches, np.nan), ""
        try:
            names, codes, vacuum = first_theta_names(spec.point_case(flat), spec.thetas[0],
                                                     record, spec.point_speed(flat))
        except POINT_FAILURES:  # its branches keep their largest-share names
            pass
        except Exception as exc:  # noqa: BLE001 - reported in the Dataset's mode_naming
            error = f"{type(exc).__name__}: {one_line(exc)}"
        record.update(branch_names=names, branch_codes=codes, branch_vacuum=vacuum,
                      naming_error=error)


def _tracked_in_lockstep(equations, solved) -> list:
    """The branches of a lockstep stack's points along the path, tracked together
    (:func:`hingeless.analyses.tracking.track_branches_stacked`) where every point reached
    the whole path with the same number of roots at every step; else None for each (each
    tracked on its own by :func:`_eigen_record`)."""
    none = [None] * len(solved)
    lengths = {len(points_solved) for points_solved in solved}
    if len(lengths) != 1 or 0 in lengths:
        return none
    counts = {len(st.eigenvalues) for points_solved in solved for st in points_solved}
    sizes = {st.modes.shape[0] for points_solved in solved for st in points_solved}
    if len(counts) != 1 or len(sizes) != 1:
        return none
    values = np.array([[st.eigenvalues for st in points_solved] for points_solved in solved])
    # Each step's vectors laid out as the eigen-analysis gives them (columns contiguous),
    # so that the stacked sums and products take track_branches' order of operations.
    vectors = np.swapaxes(np.array([[st.modes.T for st in points_solved]
                                    for points_solved in solved]), 2, 3)
    thetas = [st.theta for st in solved[0]]
    weights = np.array([eqs.structural_mass for eqs in equations])
    tracked = track_branches_stacked(values, vectors, thetas, weights=weights)
    return none if tracked is None else tracked
