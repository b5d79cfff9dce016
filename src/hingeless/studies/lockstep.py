"""Lockstep continuation: many grid points carried along one θ path together.

The grid points of a sweep chunk that share the structure of their equations (model, modes,
torsion, aerodynamic and coupling models, in vacuo or not) differ only in constants, so
their equations stack into one :class:`~hingeless.model.equations.BladeEquations` whose constants
are per-point columns (:func:`stack_equations`). Along the common θ path, for all points at
once:

* predictor: the cubic Hermite extrapolation through the last two solutions and their exact
  tangents dz/dθ (:func:`hingeless.analyses.equilibrium.predict`), the static Jacobian extrapolated
  linearly in θ;
* Newton: chord steps with per-point convergence masks, the exact Jacobian (a jet pass of
  the points concerned) where a step fails to halve the residual or convergence is slow,
  backtracking on the exact direction, the same rules as :func:`hingeless.analyses.equilibrium._newton`;
* linearization: one jet pass for R, K, ∂R/∂λ, ∂R/∂θ, C and M of every point;
* eigen-analysis: a stacked state matrix and one :func:`numpy.linalg.eig` on the stack,
  kinetic-energy fractions vectorized (:func:`stacked_eigen_analysis`).

A point whose batched Newton fails leaves the batch and goes on alone by the single-point
continuation (with its step halving) from its own solutions, so failures end a point exactly
as in :func:`hingeless.studies.sweeps.eigen_point`. The results agree with the single-point pipeline
to rounding (batched matrix products round differently): relative 1e-10 on eigenvalues,
measured ~1e-13.
"""

from __future__ import annotations

import copy

import numpy as np

from ..model.aerodynamics import SectionCoefficients
from ..model.equations import DIRECTIONS, BladeEquations
from ..analyses.equilibrium import (
    MAX_ITERATIONS,
    RESIDUAL_TOLERANCE,
    STEP_TOLERANCE,
    Equilibrium,
    predict,
)
from ..analyses.stability import LightAnalysis, root_order

__all__ = ["structure_key", "stack_equations", "stacked_eigen_analysis", "stacked_eigenvalues",
           "LockstepPath", "critical_points"]


def structure_key(equations: BladeEquations) -> tuple:
    """What must agree for equations to stack: everything but the constants."""
    return (equations.rigid, equations.size, equations.nb, equations.nt,
            equations.options.modes, equations.options.torsion, equations.aero.chordwise,
            equations.aero.apparent_mass, equations._axes, equations.has_aero,
            equations._damping_T is not None,
            # A section table or a root cutout: per-node constants and its own basis, which
            # the stacking does not carry; such equations stack with none (run alone).
            id(equations) if equations.sectioned or equations.blade.root_cutout > 0.0
            else None)


_POINT_COLUMNS = ("cos_precone", "sin_precone", "coupling", "stiff_flap", "stiff_lag",
                  "_inv_flap", "_inv_lag")
"""Per-point constants stacked as (P, 1) columns."""
_POINT_VECTORS = ("thrust_factor", "solidity", "lift_slope")
"""Per-point constants stacked as (P,) vectors."""
_POINT_ARRAYS = ("tension_base", "structural_mass")
"""Per-point arrays stacked along a new first axis."""
_ELASTIC_POINT = ("polar_inertia", "propeller", "torsion_stiffness")
"""Per-point constants of an elastic blade (torsion)."""


def stack_equations(equations) -> BladeEquations:
    """One BladeEquations for P points of one structure, constants as per-point columns.

    Parameters
    ----------
    equations : sequence of BladeEquations
        Equations with equal :func:`structure_key`.

    Returns
    -------
    BladeEquations
        Its residual and linearization take a batch of exactly P rows, row p the point p.
    """
    first = equations[0]
    if any(structure_key(e) != structure_key(first) for e in equations):
        raise ValueError("internal: only equations of one structure stack")
    out = copy.copy(first)

    def column(name):
        return np.array([[float(getattr(e, name))] for e in equations])

    for name in _POINT_COLUMNS:
        setattr(out, name, column(name))
    for name in _POINT_VECTORS:
        setattr(out, name, np.array([float(getattr(e, name)) for e in equations]))
    for name in _POINT_ARRAYS:
        setattr(out, name, np.stack([getattr(e, name) for e in equations]))
    out.aero = SectionCoefficients(
        lift_factor=np.array([[e.aero.lift_factor] for e in equations]),
        drag_ratio=np.array([[e.aero.drag_ratio] for e in equations]),
        semichord=np.array([[e.aero.semichord] for e in equations]),
        potential_ratio=np.array([[e.aero.potential_ratio] for e in equations]),
        chordwise=first.aero.chordwise, apparent_mass=first.aero.apparent_mass,
    )
    if not first.rigid:
        for name in _ELASTIC_POINT[:2]:
            setattr(out, name, column(name))
        out.torsion_stiffness = np.stack([np.broadcast_to(e.torsion_stiffness,
                                                          first.tension_base.shape)
                                          for e in equations])
    if first._damping_T is not None:  # structural damping: one C_s per point
        out._damping_T = np.stack([e._damping_T for e in equations])
        out.structural_damping = np.stack([e.structural_damping for e in equations])
    return out


def _subset(stacked: BladeEquations, index) -> BladeEquations:
    """The stacked equations of the points ``index`` only."""
    out = copy.copy(stacked)
    for name in _POINT_COLUMNS + _POINT_VECTORS + _POINT_ARRAYS:
        setattr(out, name, getattr(stacked, name)[index])
    a = stacked.aero
    out.aero = SectionCoefficients(a.lift_factor[index], a.drag_ratio[index],
                                   a.semichord[index], a.potential_ratio[index], a.chordwise,
                                   a.apparent_mass)
    if not stacked.rigid:
        for name in _ELASTIC_POINT:
            setattr(out, name, getattr(stacked, name)[index])
    if stacked._damping_T is not None:
        out._damping_T = stacked._damping_T[index]
        out.structural_damping = stacked.structural_damping[index]
    return out


def stacked_state_matrices(mass, damping, stiffness):
    """:func:`hingeless.analyses.stability.state_matrix` of P points (frozen inflow):
    (P, 2n, 2n)."""
    P, n, _ = mass.shape
    lower = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=2))
    A = np.zeros((P, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :] = lower
    return A


def stacked_eigen_analysis(mass, damping, stiffness, structural_mass, directions):
    """:func:`hingeless.analyses.stability.eigen_analysis` of P points at once.

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (P, n, n)
    structural_mass : ndarray, shape (P, n)
    directions : ndarray of str, shape (n,)

    Returns
    -------
    list of (eigenvalues, modes, fractions)
        Per point, as :func:`~hingeless.analyses.stability.eigen_analysis` returns them
        (kept and ordered by :func:`~hingeless.analyses.stability.root_order`).
    """
    P, n, _ = mass.shape
    values, vectors = np.linalg.eig(stacked_state_matrices(mass, damping, stiffness))
    counts = (values.imag >= -1e-10 * np.maximum(np.abs(values), 1.0)).sum(axis=1)
    masks = [directions == d for d in DIRECTIONS]
    out = []
    if np.all(counts == counts[0]):
        keep, order = root_order(values)
        k = int(counts[0])
        v = values[keep].reshape(P, k)
        x = vectors[:, :n, :].transpose(0, 2, 1)[keep].reshape(P, k, n).transpose(0, 2, 1)
        energy = structural_mass[:, :, None] * np.abs(x) ** 2
        fractions = np.stack([energy[:, m, :].sum(axis=1) for m in masks], axis=2)
        total = fractions.sum(axis=2, keepdims=True)
        fractions = fractions / total
        x = x / np.sqrt(total[:, None, :, 0])
        for p in range(P):
            out.append((v[p, order[p]], x[p][:, order[p]], fractions[p, order[p]]))
        return out
    for p in range(P):  # rare: a pair turned real somewhere; point by point
        keep, order = root_order(values[p])
        vp, xp = values[p, keep], vectors[p, :n, keep]
        energy = structural_mass[p][:, None] * np.abs(xp) ** 2
        fr = np.stack([energy[m].sum(axis=0) for m in masks], axis=1)
        total = fr.sum(axis=1, keepdims=True)
        fr = fr / total
        xp = xp / np.sqrt(total[:, 0])
        out.append((vp[order], xp[:, order], fr[order]))
    return out


def stacked_eigenvalues(mass, damping, stiffness):
    """Eigenvalues only of P points' state matrices (:func:`numpy.linalg.eigvals` on the
    stack), each kept and ordered by :func:`~hingeless.analyses.stability.root_order`.

    Returns
    -------
    list of ndarray
        Per point, as :func:`hingeless.analyses.stability._light_analysis` gives them.
    """
    values = np.linalg.eigvals(stacked_state_matrices(mass, damping, stiffness))
    counts = (values.imag >= -1e-10 * np.maximum(np.abs(values), 1.0)).sum(axis=1)
    if np.all(counts == counts[0]):
        keep, order = root_order(values)
        kept = values[keep].reshape(values.shape[0], int(counts[0]))
        return list(np.take_along_axis(kept, order, axis=1))
    out = []
    for row in values:  # rare: a pair turned real somewhere
        keep, order = root_order(row)
        out.append(row[keep][order])
    return out


class LockstepPath:
    """Continuation of P stacked points along one θ path.

    Parameters
    ----------
    equations : sequence of BladeEquations
        One per point, of one structure (:func:`structure_key`).
    """

    def __init__(self, equations):
        self.single = list(equations)
        self.stacked = stack_equations(self.single)
        self.size = self.stacked.size
        self.newton_iterations = 0  # accepted Newton steps, all points
        self.refreshes = 0  # exact-Jacobian refreshes (jet passes of some points)
        self.rounds = 0  # batched steps taken (critical_points)
        self._subsets = {}

    def points(self, index) -> BladeEquations:
        """The stacked equations of the points ``index`` (kept for reuse: Newton asks for
        the same subsets again and again)."""
        index = np.asarray(index, dtype=np.intp)
        key = index.tobytes()
        hit = self._subsets.get(key)
        if hit is None:
            if len(self._subsets) >= 256:
                self._subsets.clear()
            hit = self._subsets[key] = _subset(self.stacked, index)
        return hit

    # ------------------------------------------------------------------ pieces
    def static_residual(self, eqs, z, theta):
        n = self.size
        rows = eqs.residual(z[:, :n], theta=theta, inflow=z[:, n])
        last = eqs._inflow_row(z[:, :n], theta, z[:, n])
        return np.concatenate([rows, last[:, None]], axis=1)

    def jacobians(self, eqs, z, theta):
        """Exact static Jacobians (P, n + 1, n + 1) at z (one jet pass)."""
        n = self.size
        coordinate = ("qv", "qw", "qf") if eqs.nt else ("qv", "qw")
        rows = eqs.jet_rows(z[:, :n], theta, z[:, n], blocks=set(coordinate + ("lam",)))
        P = z.shape[0]
        jac = np.empty((P, n + 1, n + 1))
        jac[:, :n] = eqs._jet_matrix(rows, coordinate + ("lam",), P)
        jac[:, n] = eqs._inflow_row_derivatives(z[:, n])[0]
        return jac

    def newton(self, index, z, theta, jacobian):
        """Batched Newton for the points ``index`` from z (P', n + 1) at θ (one for all or
        one per point) with the predicted Jacobians (None: exact at z); returns (z, norms,
        iterations, ok)."""
        index = np.asarray(index, dtype=np.intp)
        eqs = self.points(index)
        P = z.shape[0]
        theta = np.array(np.broadcast_to(np.asarray(theta, dtype=float), (P,)))
        residual = self.static_residual(eqs, z, theta)
        norm = np.max(np.abs(residual), axis=1)
        its = np.zeros(P, dtype=int)
        ok = np.isfinite(norm)
        done = ~ok | (norm < RESIDUAL_TOLERANCE)
        current = np.zeros(P, dtype=bool)
        if jacobian is None:
            jacobian = self.jacobians(eqs, z, theta)
            current[:] = True
        scale = np.ones(P)
        step = np.zeros_like(z)
        need = ~done
        fresh = np.zeros(P, dtype=bool)  # the step must be (re)computed
        fresh[need] = True
        while need.any():
            live = np.flatnonzero(need & fresh)
            if live.size:
                try:
                    step[live] = np.linalg.solve(jacobian[live],
                                                 -residual[live][..., None])[..., 0]
                except np.linalg.LinAlgError:  # left to the single-point path
                    ok[live], need[live] = False, False
                    continue
                fresh[live] = False
            act = np.flatnonzero(need)
            trial = z[act] + scale[act, None] * step[act]
            new = self.static_residual(self.points(index[act]), trial, theta[act])
            new_norm = np.max(np.abs(new), axis=1)
            good = np.isfinite(new_norm) & ((new_norm <= 0.5 * norm[act])
                                            | (new_norm < RESIDUAL_TOLERANCE))
            bad = act[~good]
            stale = bad[~current[bad]]
            if stale.size:  # refresh the Jacobian at z and retry the full step
                jacobian[stale] = self.jacobians(self.points(index[stale]), z[stale],
                                                 theta[stale])
                self.refreshes += 1
                current[stale], scale[stale], fresh[stale] = True, 1.0, True
            halve = bad[current[bad] & ~np.isin(bad, stale)]
            scale[halve] *= 0.5
            lost = halve[scale[halve] < 1e-4]
            ok[lost], need[lost] = False, False
            acc = act[good]
            if acc.size:
                its[acc] += 1
                size = scale[acc] * np.max(np.abs(step[acc]), axis=1)
                rate = new_norm[good] / np.maximum(norm[acc], 1e-300)
                z[acc], residual[acc], norm[acc] = trial[good], new[good], new_norm[good]
                conv = (norm[acc] < RESIDUAL_TOLERANCE) | (
                    size < STEP_TOLERANCE * np.maximum(1.0, np.max(np.abs(z[acc]), axis=1)))
                need[acc[conv]] = False
                going = acc[~conv]
                current[going], scale[going], fresh[going] = False, 1.0, True
                slow = going[rate[~conv] > 0.1]
                if slow.size:
                    jacobian[slow] = self.jacobians(self.points(index[slow]), z[slow],
                                                    theta[slow])
                    self.refreshes += 1
                    current[slow] = True
                out_of = going[its[going] >= MAX_ITERATIONS]
                ok[out_of], need[out_of] = False, False
        self.newton_iterations += int(its.sum())
        return z, norm, its, ok

    def analyze(self, index, z, theta):
        """Jet linearization, static Jacobians, tangents and stacked eigen-analysis."""
        eqs = self.points(index)
        n = self.size
        P = z.shape[0]
        lin = eqs.linearization(z[:, :n], np.full(P, float(theta)), z[:, n], with_theta=True)
        jac, dtheta = eqs.static_jacobians(lin, z[:, n])
        try:
            tangents = -np.linalg.solve(jac, dtheta[..., None])[..., 0]
        except np.linalg.LinAlgError:
            tangents = [None] * P
        eig = stacked_eigen_analysis(lin.mass, lin.damping, lin.stiffness,
                                     eqs.structural_mass, eqs.directions)
        return jac, tangents, eig

    def package(self, p, theta, z, norm, its) -> Equilibrium:
        eqs = self.single[p]
        n = self.size
        q = z[:n].copy()
        q.setflags(write=False)
        w, v, phi = eqs.tip(q)
        return Equilibrium(
            theta=float(theta), coordinates=q, inflow=float(z[n]), tip_flap=float(w),
            tip_lag=float(v), tip_twist=float(phi), residual=float(norm),
            iterations=int(its), coordinate_names=tuple(eqs.coordinate_names),
        )

    # ------------------------------------------------------------------ the path
    def run(self, path, make, fallback, failures):
        """Continue every point along ``path`` (from θ = 0).

        Parameters
        ----------
        path : sequence of float
            The θ path [rad], starting at 0.
        make : callable
            ``make(theta, equilibrium, eigenvalues, modes, fractions, jacobian, tangent)``
            builds a solved record (``hingeless.studies.sweeps._Solved``).
        fallback : callable
            ``fallback(p, theta, history)``: the single-point continuation step of point p
            (raises one of ``failures`` when it fails).
        failures : tuple of exception types

        Returns
        -------
        solved : list of list
            Per point, the records along the path (shorter where the point failed).
        messages : list of BaseException or None
            Per point, the failure that ended it.
        """
        P, n = len(self.single), self.size
        solved = [[] for _ in range(P)]
        errors = [None] * P
        batch = list(range(P))
        alone = []
        for theta in path:
            theta = float(theta)
            for p in list(alone):
                try:
                    solved[p].append(fallback(p, theta, solved[p][-3:]))
                except failures as exc:
                    errors[p] = exc
                    alone.remove(p)
            if not batch:
                continue
            index = np.array(batch)
            history = [solved[p][-3:] for p in batch]
            if not history[0]:
                z = np.zeros((len(batch), n + 1))
                z[:, n] = [self.single[p].initial_inflow(theta) for p in batch]
                jacobian = None
            else:
                z, jacobian = self._predict(theta, history)
            z, norm, its, ok = self.newton(index, z, theta, jacobian)
            leaving = [p for p, good in zip(batch, ok) if not good]
            keep = np.flatnonzero(ok)
            if keep.size:
                try:
                    jac, tangents, eig = self.analyze(index[keep], z[keep], theta)
                except np.linalg.LinAlgError:
                    leaving, keep = batch, keep[:0]
                for k, (j, t, (values, modes, fractions)) in zip(
                        keep, zip(jac, tangents, eig)):
                    p = batch[k]
                    eq = self.package(p, theta, z[k], norm[k], its[k])
                    solved[p].append(make(theta, eq, values, modes, fractions, j, t))
            for p in leaving:  # alone from here, by the single-point path
                batch.remove(p)
                try:
                    solved[p].append(fallback(p, theta, solved[p][-3:]))
                    alone.append(p)
                except failures as exc:
                    errors[p] = exc
        return solved, errors

    def _predict(self, theta, history):
        """Stacked predictor: :func:`hingeless.analyses.equilibrium.predict` and the Jacobian
        extrapolated linearly in θ, as :func:`hingeless.analyses.stability.continue_equilibrium`."""
        depth = len(history[0])
        thetas = [st.theta for st in history[0]]
        states = [np.stack([np.append(h[k].equilibrium.coordinates, h[k].equilibrium.inflow)
                            for h in history]) for k in range(depth)]
        have = [all(h[k].tangent is not None for h in history) for k in range(depth)]
        tangents = [np.stack([h[k].tangent for h in history]) if have[k] else None
                    for k in range(depth)]
        z = predict(theta, thetas, states, tangents)
        jacobian = np.stack([h[-1].static_jacobian for h in history])
        if depth > 1 and thetas[-1] != thetas[-2]:
            ratio = (theta - thetas[-1]) / (thetas[-1] - thetas[-2])
            jacobian = jacobian + ratio * (jacobian - np.stack([h[-2].static_jacobian
                                                                for h in history]))
        return np.array(z, dtype=float), jacobian

    # ------------------------------------------------------------------ θ_crit
    def light_steps(self, points, thetas, histories):
        """Eigenvalues-only continuation steps of several points at once, each at its own
        θ from its own solved neighbours: the batched form of
        :func:`hingeless.analyses.stability.light_step`.

        Parameters
        ----------
        points : sequence of int
            The points (indices into the equations of the path).
        thetas : sequence of float
            The pitch of each point's step [rad].
        histories : sequence of sequences
            Each point's solved neighbours, oldest first (up to three; empty: from the
            undeformed blade).

        Returns
        -------
        list of LightAnalysis or None
            Per point; None where the batched Newton failed (the caller takes the
            single-point step, with its step halving).
        """
        n = self.size
        P = len(points)
        index = np.asarray(points, dtype=np.intp)
        thetas = np.asarray(thetas, dtype=float)
        z = np.empty((P, n + 1))
        jacobian = np.empty((P, n + 1, n + 1))
        fresh = np.zeros(P, dtype=bool)
        for k, (theta, history) in enumerate(zip(thetas, histories)):
            if not history:  # from the undeformed blade, exact Jacobian
                fresh[k] = True
                z[k, :n] = 0.0
                z[k, n] = self.single[index[k]].initial_inflow(float(theta))
                continue
            # As continue_equilibrium: the predictor and the extrapolated Jacobian.
            z[k] = predict(theta, [h.theta for h in history],
                           [np.append(h.equilibrium.coordinates, h.equilibrium.inflow)
                            for h in history],
                           [getattr(h, "tangent", None) for h in history])
            jac = history[-1].static_jacobian
            if len(history) > 1 and history[-1].theta != history[-2].theta:
                ratio = (theta - history[-1].theta) / (history[-1].theta - history[-2].theta)
                jac = jac + ratio * (jac - history[-2].static_jacobian)
            jacobian[k] = jac
        norm = np.zeros(P)
        its = np.zeros(P, dtype=int)
        ok = np.zeros(P, dtype=bool)
        for group, exact in ((np.flatnonzero(fresh), True), (np.flatnonzero(~fresh), False)):
            if group.size:
                z[group], norm[group], its[group], ok[group] = self.newton(
                    index[group], z[group], thetas[group],
                    None if exact else jacobian[group])
        out = [None] * P
        good = np.flatnonzero(ok)
        if not good.size:
            return out
        eqs = self.points(index[good])
        zg, tg = z[good], thetas[good]
        try:
            lin = eqs.linearization(zg[:, :n], tg, zg[:, n], with_theta=True)
            jac, dtheta = eqs.static_jacobians(lin, zg[:, n])
            values = stacked_eigenvalues(lin.mass, lin.damping, lin.stiffness)
        except np.linalg.LinAlgError:  # a singular mass somewhere: point by point
            return out
        try:
            tangents = list(-np.linalg.solve(jac, dtheta[..., None])[..., 0])
        except np.linalg.LinAlgError:
            from ..analyses.stability import path_tangent

            tangents = [path_tangent(j, d) for j, d in zip(jac, dtheta)]
        for g, k in enumerate(good):
            eq = self.package(index[k], tg[g], zg[g], norm[k], its[k])
            out[k] = LightAnalysis(float(tg[g]), eq, values[g], jac[g], tangents[g])
        return out


def critical_points(equations, start: float = 0.0, stop: float = 0.6, *, step: float = 0.01,
                    tolerance: float = 1e-8, band=None, min_growth: float = 0.0,
                    max_stride: int | None = None, failures=()) -> list:
    """:func:`hingeless.analyses.stability.critical_pitch` of P points of one structure,
    their scans and refinements in lockstep.

    Every point runs its own :func:`hingeless.analyses.stability.critical_steps` (the same
    scan, stride, root matching and Brent iterations as ``critical_pitch``); at each
    round the steps all live points ask for (each at its own θ, from its own neighbours)
    are made together by :meth:`LockstepPath.light_steps`: one batched Newton with
    per-point masks, one jet pass, one stacked ``eigvals``. A point whose finished
    refinement leaves the batch; a point whose batched Newton fails takes that step by
    the single-point path (:func:`hingeless.analyses.stability.light_step`, with its step
    halving) and its later steps too. The full analyses with the names (at θ_crit, at the
    start, at excluded roots) are made per point
    (:func:`hingeless.analyses.stability.critical_result`). θ_crit equals
    ``critical_pitch``'s to the refinement tolerance (the batched arithmetic rounds
    differently; measured ~1e-13 rad).

    Parameters
    ----------
    equations : sequence of BladeEquations
        One per point, of one structure (:func:`structure_key`), frozen inflow.
    start, stop, step, tolerance, band, min_growth, max_stride
        As :func:`hingeless.analyses.stability.critical_pitch` (``max_stride`` None: its
        default).
    failures : tuple of exception types
        Exceptions that end a point (returned in its place) rather than the call.

    Returns
    -------
    list
        Per point, its :class:`~hingeless.analyses.stability.CriticalPitch` or the
        exception (one of ``failures``) that ended it.
    """
    from ..analyses.stability import (MAX_STRIDE, check_critical, critical_result,
                                      critical_steps, light_step)

    max_stride = MAX_STRIDE if max_stride is None else max_stride
    band, min_growth = check_critical(start, stop, band, min_growth, max_stride)
    runner = LockstepPath(equations)
    P = len(runner.single)
    steps = [critical_steps(start, stop, step=step, tolerance=tolerance, band=band,
                            min_growth=min_growth, max_stride=max_stride) for _ in range(P)]
    results = [None] * P
    outcomes = [None] * P
    pending = {p: next(steps[p]) for p in range(P)}
    alone = set()
    while pending:
        batch = sorted(p for p in pending if p not in alone)
        answers = dict.fromkeys(pending)
        if batch:
            runner.rounds += 1
            made = runner.light_steps(batch, [pending[p][0] for p in batch],
                                      [pending[p][1] for p in batch])
            answers.update(zip(batch, made))
        for p in sorted(pending):
            answer = answers[p]
            if answer is None:  # by the single-point path from here
                alone.add(p)
                try:
                    answer = light_step(runner.single[p], *pending[p])
                except failures as exc:
                    results[p] = exc
                    steps[p].close()
                    del pending[p]
                    continue
            try:
                pending[p] = steps[p].send(answer)
            except StopIteration as done:
                outcomes[p] = done.value
                del pending[p]
    for p in range(P):
        if outcomes[p] is None:
            continue
        try:
            results[p] = critical_result(runner.single[p], outcomes[p], start, stop,
                                         band=band, min_growth=min_growth)
        except failures as exc:
            results[p] = exc
    return results
