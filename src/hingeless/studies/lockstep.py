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

__all__ = ["structure_key", "stack_equations", "stacked_eigen_analysis", "LockstepPath"]


def structure_key(equations: BladeEquations) -> tuple:
    """What must agree for equations to stack: everything but the constants."""
    return (equations.rigid, equations.size, equations.nb, equations.nt,
            equations.options.modes, equations.options.torsion, equations.aero.chordwise,
            equations.aero.apparent_mass, equations._axes, equations.has_aero,
            equations._damping_T is not None)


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

    for name in ("cos_precone", "sin_precone", "coupling", "stiff_flap", "stiff_lag",
                 "_inv_flap", "_inv_lag"):
        setattr(out, name, column(name))
    for name in ("thrust_factor", "solidity", "lift_slope"):
        setattr(out, name, np.array([float(getattr(e, name)) for e in equations]))
    out.tension_base = np.stack([e.tension_base for e in equations])
    out.structural_mass = np.stack([e.structural_mass for e in equations])
    out.aero = SectionCoefficients(
        lift_factor=np.array([[e.aero.lift_factor] for e in equations]),
        drag_ratio=np.array([[e.aero.drag_ratio] for e in equations]),
        semichord=np.array([[e.aero.semichord] for e in equations]),
        potential_ratio=np.array([[e.aero.potential_ratio] for e in equations]),
        chordwise=first.aero.chordwise, apparent_mass=first.aero.apparent_mass,
    )
    if not first.rigid:
        for name in ("polar_inertia", "propeller"):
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
    for name in ("cos_precone", "sin_precone", "coupling", "stiff_flap", "stiff_lag",
                 "_inv_flap", "_inv_lag", "thrust_factor", "solidity", "lift_slope",
                 "tension_base", "structural_mass"):
        setattr(out, name, getattr(stacked, name)[index])
    a = stacked.aero
    out.aero = SectionCoefficients(a.lift_factor[index], a.drag_ratio[index],
                                   a.semichord[index], a.potential_ratio[index], a.chordwise,
                                   a.apparent_mass)
    if not stacked.rigid:
        for name in ("polar_inertia", "propeller", "torsion_stiffness"):
            setattr(out, name, getattr(stacked, name)[index])
    if stacked._damping_T is not None:
        out._damping_T = stacked._damping_T[index]
        out.structural_damping = stacked.structural_damping[index]
    return out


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
        Per point, as :func:`~hingeless.analyses.stability.eigen_analysis` returns them.
    """
    P, n, _ = mass.shape
    lower = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=2))
    A = np.zeros((P, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :] = lower
    values, vectors = np.linalg.eig(A)
    scale = np.maximum(np.abs(values), 1.0)
    keep = values.imag >= -1e-10 * scale
    masks = [directions == d for d in DIRECTIONS]
    out = []
    counts = keep.sum(axis=1)
    if np.all(counts == counts[0]):
        k = int(counts[0])
        order0 = np.argsort(~keep, axis=1, kind="stable")[:, :k]  # kept, in eig's order
        v = np.take_along_axis(values, order0, axis=1)
        x = np.take_along_axis(vectors[:, :n, :], order0[:, None, :], axis=2)
        energy = structural_mass[:, :, None] * np.abs(x) ** 2
        fractions = np.stack([energy[:, m, :].sum(axis=1) for m in masks], axis=2)
        total = fractions.sum(axis=2, keepdims=True)
        fractions = fractions / total
        x = x / np.sqrt(total[:, None, :, 0])
        for p in range(P):
            order = np.lexsort((v[p].imag, -v[p].real))
            out.append((v[p, order], x[p][:, order], fractions[p, order]))
        return out
    for p in range(P):  # rare: a pair turned real somewhere; point by point
        vp, xp = values[p, keep[p]], vectors[p, :n, keep[p]]
        energy = structural_mass[p][:, None] * np.abs(xp) ** 2
        fr = np.stack([energy[m].sum(axis=0) for m in masks], axis=1)
        total = fr.sum(axis=1, keepdims=True)
        fr = fr / total
        xp = xp / np.sqrt(total[:, 0])
        order = np.lexsort((vp.imag, -vp.real))
        out.append((vp[order], xp[:, order], fr[order]))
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
        """Batched Newton for the points ``index`` from z (P', n + 1) with the predicted
        Jacobians (None: exact at z); returns (z, norms, iterations, ok)."""
        eqs = _subset(self.stacked, index)
        P = z.shape[0]
        theta = np.full(P, float(theta))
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
            new = self.static_residual(_subset(eqs, act), trial, theta[act])
            new_norm = np.max(np.abs(new), axis=1)
            good = np.isfinite(new_norm) & ((new_norm <= 0.5 * norm[act])
                                            | (new_norm < RESIDUAL_TOLERANCE))
            bad = act[~good]
            stale = bad[~current[bad]]
            if stale.size:  # refresh the Jacobian at z and retry the full step
                jacobian[stale] = self.jacobians(_subset(eqs, stale), z[stale], theta[stale])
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
                    jacobian[slow] = self.jacobians(_subset(eqs, slow), z[slow],
                                                    theta[slow])
                    self.refreshes += 1
                    current[slow] = True
                out_of = going[its[going] >= MAX_ITERATIONS]
                ok[out_of], need[out_of] = False, False
        self.newton_iterations += int(its.sum())
        return z, norm, its, ok

    def analyze(self, index, z, theta):
        """Jet linearization, static Jacobians, tangents and stacked eigen-analysis."""
        eqs = _subset(self.stacked, index)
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
