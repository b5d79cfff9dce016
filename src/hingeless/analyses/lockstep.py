"""Lockstep continuation: many operating points carried along θ together.

The grid points of a sweep chunk that share the structure of their equations (model, modes,
torsion, aerodynamic and coupling models, in vacuo or not, the mode basis itself, the
kind of blade: uniform, or a section table with the same optional terms, and the inflow
perturbation ``inflow_dynamics``) differ only in constants, so their equations stack into one
:class:`~hingeless.model.equations.BladeEquations` whose constants are per-point columns and
whose node arrays (a section table's mass, compliances, inertias, offsets, pretwist,
chord-scaled load constants, the tension) are per-point rows (:func:`stack_equations`).
Along the common θ path, for all points at once:

* predictor: the cubic Hermite extrapolation through the last two solutions and their exact
  tangents dz/dθ (:func:`hingeless.analyses.equilibrium.predict`), the static Jacobian extrapolated
  linearly in θ;
* Newton: chord steps with per-point convergence masks, the exact Jacobian (a jet pass of
  the points concerned) where a step fails to halve the residual or convergence is slow,
  backtracking on the exact direction, the same rules as
  :func:`hingeless.analyses.equilibrium._newton` (slow: ``chord_too_slow``); the θ_crit
  searches' steps with Broyden's update instead of most slow-step refreshes
  (docs/theory.md §21);
* linearization: one jet pass for R, K, ∂R/∂λ, ∂R/∂θ, C and M of every point; with the
  responding inflow (``"quasi-static"``, ``"dynamic"``) the same pass carries the thrust and
  its derivatives T_q, T_q̇, T_q̈, T_λ
  (:meth:`~hingeless.model.equations.BladeEquations.thrust_linearization`), and
  :func:`hingeless.analyses.state_space.inflow_perturbation` builds for all points at once
  what it builds for one (:meth:`LockstepPath.linearize`): the rank-one folded M, C, K
  (quasi-static) or the stacked inflow coupling of the (2n + 1)-state matrix (dynamic);
* eigen-analysis: a stacked state matrix (:func:`hingeless.analyses.state_space.state_matrix`
  with a batch axis) and one :func:`numpy.linalg.eig` on the stack, kinetic-energy fractions
  vectorized (:func:`hingeless.analyses.stacked_eigen.stacked_eigen_analysis`); with the
  dynamic inflow state each point's inflow root is put last by
  :func:`hingeless.analyses.linear.root_order` on the eigenvectors' inflow components and
  its fractions are made by :func:`hingeless.analyses.linear.eigen_parts`, as for a single
  point.

A point whose batched Newton fails leaves the batch and goes on alone by the single-point
continuation (with its step halving) from its own solutions, so failures end a point exactly
as in :func:`hingeless.studies.sweeps.eigen_point`. The results agree with the single-point pipeline
to rounding (batched matrix products round differently): relative 1e-10 on eigenvalues,
measured ~1e-13 (frozen) and ~2e-15 (quasi-static, dynamic;
``tests/test_lockstep_inflow.py``). A chunk's quasi-static or dynamic point costs what a
frozen one does (1.01 ×, 1.05 × frozen in lockstep in ``benchmarks/inflow.py``; one by one,
as before this stacking, about 2 ×).

θ_crit maps (:func:`critical_points`): each point of a chunk runs its own θ_crit search, the
request generator :func:`hingeless.analyses.critical.critical_steps` (scan, stride, root
matching, refinement) and then the naming of what it reports
(:func:`hingeless.analyses.critical.critical_result_steps`); the analyses all unfinished
points ask for, each at its own θ from its own neighbours, are made at once
(:func:`answer_steps`: batched Newton with per-point masks, one jet pass, one stacked
``eigvals`` or ``eig``; with the dynamic inflow state the eigenvalues-only analyses take
``eig`` too, the inflow components ordering the roots, as
:func:`hingeless.analyses.linear.light_analysis` does). The search is the single-point
one, so θ_crit equals :func:`hingeless.analyses.critical.search_critical_pitch`'s to its
refinement tolerance. With ``seeds`` it is the map search instead
(:mod:`hingeless.analyses.critical_map`: the points after their solved neighbours, a
longer stride landing on the neighbours' brackets).

One case's θ sweep (:func:`hingeless.analyses.segments.segment_path`, the default of
:func:`hingeless.analyses.segments.sweep`): its path cut into segments, the segments are
the points of one stack, each continued along its own θ, and each seam checked to continue
the branch of the segment before it.
"""

from __future__ import annotations

import numpy as np

from ..model.energy import kinetic_energy_metric
from ..model.equations import BladeEquations
from ..model.stacking import select_points as _subset
from ..model.stacking import stack_equations, structure_key
from .equilibrium import (
    MAX_ITERATIONS,
    RESIDUAL_TOLERANCE,
    STEP_TOLERANCE,
    Equilibrium,
    _package,
    chord_too_slow,
    predict,
)
from .broyden import broyden_inverse
from .continuation import (LIGHT_JACOBIAN_ORDER, common_starts, predict_jacobian,
                           reference_errors, reference_start, start_kind, states_of)
from .critical import check_critical, critical_result_steps, critical_steps
from .critical_map import map_outcomes
from .linear import LinearAnalysis, Stability, path_tangent, stability_record
from .rigid_frequencies import rotating_frequencies
from .requests import (BranchTracking, ContinuationStep, EigenvaluesStep, EigenvalueSlopes,
                       FullAnalysis, LockNumberAnswer, LockNumberStep, TrackingStep, run)
from .scan import MAP_STRIDE, MAX_STRIDE
from .stacked_eigen import stacked_eigen_analysis, stacked_eigenvalues
from .state_space import inflow_perturbation

__all__ = ["structure_key", "stack_equations",
           "answer_steps", "LockstepEngine",
           "LockstepPath", "critical_points", "rotating_frequencies"]


def _tangents(jacobians, dtheta) -> list:
    """The path tangents dz/dθ of P points (P, n + 1, n + 1), (P, n + 1): one stacked solve;
    where some point's Jacobian is singular, each point's
    :func:`~hingeless.analyses.linear.path_tangent` (None for that point alone)."""
    try:
        return list(-np.linalg.solve(jacobians, dtheta[..., None])[..., 0])
    except np.linalg.LinAlgError:
        return [path_tangent(j, d) for j, d in zip(jacobians, dtheta)]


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
        # The points' coordinate names, one tuple (equal at every point of a stack).
        self._names = tuple(self.stacked.coordinate_names)
        self.newton_iterations = 0  # accepted Newton steps, all points
        self.refreshes = 0  # exact-Jacobian refreshes (jet passes of some points)
        self._subsets = {}
        self._reference_errors = {}  # the map neighbours' errors (reference_start's known)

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
        coordinate = eqs._direction_blocks("q")
        rows = eqs.jet_rows(z[:, :n], theta, z[:, n], blocks=set(coordinate + ("lam",)))
        P = z.shape[0]
        jac = np.empty((P, n + 1, n + 1))
        jac[:, :n] = eqs._jet_matrix(rows, coordinate + ("lam",), P)
        jac[:, n] = eqs._inflow_row_derivatives(z[:, n])[0]
        return jac

    def newton(self, index, z, theta, jacobian, *, broyden=False):
        """Batched Newton for the points ``index`` from z (P', n + 1) at θ (one for all or
        one per point) with the predicted Jacobians (None: exact at z); returns (z, norms,
        iterations, ok).

        With ``broyden`` (the θ_crit searches' eigenvalues-only steps) the chord's Jacobian
        learns from each accepted step that does not end a point: Broyden's rank-one update
        J ← J + (ΔR − J Δz) Δzᵀ / (Δzᵀ Δz), kept as the inverse H = J⁻¹ by
        Sherman–Morrison (:func:`~hingeless.analyses.broyden.broyden_inverse`, docs/theory.md
        §21), the step −H R. The exact Jacobian then comes where a step fails to halve the
        residual, and for a slow step (``chord_too_slow``) only after an exact Jacobian (far
        from the root: Newton proper), not after a learned one; the acceptance, the step
        halving, the tolerances, ``MAX_ITERATIONS`` and the failures are the chord's.
        """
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
        inverse = np.empty_like(jacobian) if broyden else None
        invert = need.copy()  # Broyden: H must be made from J
        while need.any():
            live = np.flatnonzero(need & fresh)
            if live.size:
                try:
                    if broyden:
                        made = live[invert[live]]
                        if made.size:
                            inverse[made] = np.linalg.inv(jacobian[made])
                            invert[made] = False
                        step[live] = -(inverse[live] @ residual[live][:, :, None])[:, :, 0]
                    else:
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
            was_current = current[bad]
            stale = bad[~was_current]
            if stale.size:  # refresh the Jacobian at z and retry the full step
                jacobian[stale] = self.jacobians(self.points(index[stale]), z[stale],
                                                 theta[stale])
                self.refreshes += 1
                current[stale], scale[stale], fresh[stale] = True, 1.0, True
                invert[stale] = True
            halve = bad[was_current]  # exact already: halve the step
            scale[halve] *= 0.5
            lost = halve[scale[halve] < 1e-4]
            ok[lost], need[lost] = False, False
            acc = act[good]
            if acc.size:
                its[acc] += 1
                size = scale[acc] * np.max(np.abs(step[acc]), axis=1)
                rate = new_norm[good] / np.maximum(norm[acc], 1e-300)
                if broyden:
                    moved, change = trial[good] - z[acc], new[good] - residual[acc]
                z[acc], residual[acc], norm[acc] = trial[good], new[good], new_norm[good]
                conv = (norm[acc] < RESIDUAL_TOLERANCE) | (
                    size < STEP_TOLERANCE * np.maximum(1.0, np.max(np.abs(z[acc]), axis=1)))
                need[acc[conv]] = False
                going = acc[~conv]
                too_slow = chord_too_slow(rate[~conv], norm[going])
                if broyden:  # slow after an exact Jacobian: Newton proper, as the chord
                    too_slow &= current[going]
                    learn = ~too_slow
                    inverse[going[learn]] = broyden_inverse(
                        inverse[going[learn]], moved[~conv][learn], change[~conv][learn])
                current[going], scale[going], fresh[going] = False, 1.0, True
                slow = going[too_slow]
                if slow.size:
                    jacobian[slow] = self.jacobians(self.points(index[slow]), z[slow],
                                                    theta[slow])
                    self.refreshes += 1
                    current[slow], invert[slow] = True, True
                out_of = going[its[going] >= MAX_ITERATIONS]
                ok[out_of], need[out_of] = False, False
        self.newton_iterations += int(its.sum())
        return z, norm, its, ok

    def linearize(self, eqs, z, thetas):
        """One jet pass of the stacked points ``eqs`` at z (P', n + 1) and their θ, with the
        inflow perturbation of their option, as
        :func:`hingeless.analyses.linear._linear_parts` makes it for one point:
        (Linearization, M, C, K, coupling). Frozen: the plain linearization (coupling
        None); otherwise the jet pass that also carries the thrust and its derivatives
        (:meth:`~hingeless.model.equations.BladeEquations.thrust_linearization`) and
        :func:`~hingeless.analyses.state_space.inflow_perturbation` of all the points at
        once (quasi-static: M, C, K folded; dynamic: a stacked coupling)."""
        n = self.size
        if eqs.options.inflow_dynamics == "frozen":
            lin = eqs.linearization(z[:, :n], thetas, z[:, n], with_theta=True)
            return lin, lin.mass, lin.damping, lin.stiffness, None
        lin, thrust = eqs.thrust_linearization(z[:, :n], thetas, z[:, n], with_theta=True)
        return (lin,) + inflow_perturbation(eqs, lin, thrust, z[:, n], point=None)

    def analyze(self, index, z, theta):
        """Jet linearization, static Jacobians, tangents and stacked eigen-analysis of the
        points ``index`` at one θ: :meth:`linear`'s (static Jacobians, tangents,
        (eigenvalues, modes, fractions) per point) with every point at θ."""
        return self.linear(index, np.full(z.shape[0], float(theta)), z, vectors=True)[:3]

    def package(self, p, theta, z, norm, its) -> Equilibrium:
        """Point p's solution z = (q, λ) at θ as the single-point solver returns it."""
        return _package(self.single[p], theta, z, norm, its, self._names)

    # ------------------------------------------------------------------ the path
    def run(self, path, make, fallback, failures):
        """Continue every point along ``path`` (from θ = 0).

        Parameters
        ----------
        path : sequence of float
            The θ path [rad], starting at 0.
        make : callable
            ``make(theta, equilibrium, eigenvalues, modes, fractions, jacobian, tangent)``
            builds a solved record (``hingeless.studies.points._Solved``).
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
        extrapolated linearly in θ, as
        :func:`hingeless.analyses.continuation.continue_equilibrium` makes them."""
        depth = len(history[0])
        thetas = [st.theta for st in history[0]]
        states = [states_of([h[k].equilibrium for h in history]) for k in range(depth)]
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
    def _start(self, p, theta, history, jacobian_order=1, references=()):
        """Newton's start of point p at θ from its solved neighbours, as
        :func:`hingeless.analyses.continuation.continue_equilibrium` makes it: (z, Jacobian), the
        Jacobian None (exact at z) from the undeformed blade; with ``references`` as
        :func:`hingeless.analyses.continuation.light_step` makes it from those."""
        n = self.size
        start = None
        if references and history:
            start = reference_start(theta, history, references, self._known_errors())
        if start is not None:
            return start
        if not history:
            z = np.zeros(n + 1)
            z[n] = self.single[p].initial_inflow(float(theta))
            return z, None
        z = predict(theta, [h.theta for h in history],
                    list(states_of([h.equilibrium for h in history])),
                    [getattr(h, "tangent", None) for h in history])
        return z, predict_jacobian(theta, history, jacobian_order)

    def _known_errors(self) -> dict:
        """The map neighbours' errors kept for ``reference_start`` (at most 4,096)."""
        if len(self._reference_errors) >= 4096:
            self._reference_errors.clear()
        return self._reference_errors

    def _starts(self, points, requests, jacobian_order=1) -> list:
        """:meth:`_start` of each request (a continuation step of the point ``points[k]``),
        the common cases (:func:`start_kind`: three solved steps, two, one; the scan's and
        the refinement's steps) made for all of them at once by :func:`common_starts`,
        bit for bit :meth:`_start`'s; with references,
        :func:`~hingeless.analyses.continuation.reference_start` corrects them."""
        kinds: dict = {}
        for k, r in enumerate(requests):
            kind = start_kind(r.history, jacobian_order)
            if kind is not None:
                kinds.setdefault(kind, []).append(k)
        chosen = {k for members in kinds.values() if len(members) > 1 for k in members}
        starts = [None if k in chosen else self._start(
            points[k], r.theta, r.history, jacobian_order, getattr(r, "references", ()))
            for k, r in enumerate(requests)]
        reference_errors([requests[k] for k in chosen], self._known_errors())
        for kind, common in kinds.items():
            if len(common) < 2:
                continue
            mine = [requests[k] for k in common]
            z, jacobian = common_starts(kind, mine)
            for g, (k, request) in enumerate(zip(common, mine)):
                starts[k] = (z[g], jacobian[g])
                if getattr(request, "references", ()):
                    corrected = reference_start(request.theta, request.history,
                                                request.references, self._known_errors(),
                                                starts[k])
                    if corrected is not None:
                        starts[k] = corrected
        return starts

    def solve(self, points, thetas, starts, *, broyden=False):
        """Batched Newton of the points ``points`` at their own θ from ``starts`` (z,
        Jacobian or None), with Broyden's update if ``broyden`` (:meth:`newton`); returns
        (z, norms, iterations, ok)."""
        n = self.size
        P = len(points)
        index = np.asarray(points, dtype=np.intp)
        thetas = np.asarray(thetas, dtype=float)
        z = np.stack([start[0] for start in starts]) if P else np.zeros((0, n + 1))
        exact = np.array([start[1] is None for start in starts], dtype=bool)
        norm, its, ok = np.zeros(P), np.zeros(P, dtype=int), np.zeros(P, dtype=bool)
        for group, fresh in ((np.flatnonzero(exact), True), (np.flatnonzero(~exact), False)):
            if group.size:
                jacobian = None if fresh else np.stack([starts[k][1] for k in group])
                z[group], norm[group], its[group], ok[group] = self.newton(
                    index[group], z[group], thetas[group], jacobian, broyden=broyden)
        return z, norm, its, ok

    def linear(self, points, thetas, z, *, vectors, split=False):
        """One jet pass and the stacked eigen-analysis of the points ``points`` at their own
        θ: (static Jacobians, tangents, per point eigenvalues, or (eigenvalues, modes,
        fractions) with ``vectors``, and a function of the point g (0 to P' − 1) giving its
        :class:`~hingeless.analyses.linear.LinearAnalysis` as
        :func:`hingeless.analyses.linear.linear_analysis` makes it, with ``vectors``: for
        :func:`~hingeless.analyses.linear.stability_record`; ``split``: the lag block apart
        where it is uncoupled, as :func:`~hingeless.analyses.stacked_eigen.stacked_eigen_analysis`
        and, eigenvalues only, :func:`~hingeless.analyses.stacked_eigen.stacked_eigenvalues`
        do)."""
        n = self.size
        eqs = self.points(points)
        lin, mass, damping, stiffness, coupling = self.linearize(eqs, z, thetas)
        jac, dtheta = eqs.static_jacobians(lin, z[:, n])
        if vectors:
            eig = stacked_eigen_analysis(
                mass, damping, stiffness, kinetic_energy_metric(eqs, thetas, z[:, :n]),
                eqs.directions, coupling, split=split)
        else:
            eig = stacked_eigenvalues(mass, damping, stiffness, coupling,
                                      directions=eqs.directions if split else None)

        tangents = _tangents(jac, dtheta)

        def analysis_of(g):
            return LinearAnalysis(mass[g], damping[g], stiffness[g], *eig[g], jac[g],
                                  tangents[g], None if coupling is None else coupling.point(g))
        return jac, tangents, eig, analysis_of

    def _steps(self, points, thetas, starts, kind):
        """Newton from ``starts`` and the analyses that answer the request type ``kind``
        (:class:`~hingeless.analyses.requests.EigenvaluesStep`: eigenvalues only;
        :class:`~hingeless.analyses.requests.ContinuationStep`: full analyses;
        :class:`~hingeless.analyses.requests.TrackingStep`: full ones without root records;
        :class:`~hingeless.analyses.requests.LockNumberStep`: the naming's answers)."""
        points = list(points)
        thetas = np.asarray(thetas, dtype=float)
        z, norm, its, ok = self.solve(points, thetas, starts,
                                      broyden=kind is EigenvaluesStep)
        out = [None] * len(points)
        good = np.flatnonzero(ok)
        if not good.size:
            return out
        index = np.asarray(points, dtype=np.intp)[good]
        try:
            # The Lock-number steps (at θ = 0 in the naming) and the eigenvalues-only
            # steps at θ = 0 (the scan's first) take the eig of the lag block and of the
            # others apart where nothing couples them.
            jac, tangents, eig, analysis_of = self.linear(
                index, thetas[good], z[good], vectors=kind is not EigenvaluesStep,
                split=kind is LockNumberStep
                or (kind is EigenvaluesStep and not thetas[good].any()))
        except np.linalg.LinAlgError:  # a singular mass somewhere: point by point
            return out
        for g, k in enumerate(good):
            p = points[k]
            eq = self.package(p, thetas[k], z[k], norm[k], its[k])
            if kind is EigenvaluesStep:
                out[k] = Stability(eq, eigenvalues=eig[g], static_jacobian=jac[g],
                                   tangent=tangents[g])
            elif kind is LockNumberStep:
                out[k] = LockNumberAnswer(eq, *eig[g], jac[g])
            else:
                out[k] = stability_record(self.single[p], eq, analysis_of(g),
                                          records=kind is not TrackingStep)
        return out

    def analyses(self, points, equilibria):
        """:func:`hingeless.analyses.linear.analyze` of the points ``points`` at their
        equilibria, batched (no Newton)."""
        index = np.asarray(points, dtype=np.intp)
        z = states_of(equilibria)
        thetas = np.array([e.theta for e in equilibria], dtype=float)
        try:
            _, _, _, analysis_of = self.linear(index, thetas, z, vectors=True)
        except np.linalg.LinAlgError:
            return [None] * len(equilibria)
        return [stability_record(self.single[p], e, analysis_of(g))
                for g, (p, e) in enumerate(zip(points, equilibria))]


def answer_steps(requests, runner_of, key_of=structure_key) -> list:
    """Answer many analysis requests of the naming and θ_crit generators together (the
    batched answers of :class:`LockstepEngine`; the one-point answers are the requests' own,
    :meth:`hingeless.analyses.requests.Request.solve`).

    The requests of one kind whose equations share a structure are made as one batch: the
    continuation steps (:class:`~hingeless.analyses.requests.EigenvaluesStep`,
    :class:`~hingeless.analyses.requests.ContinuationStep`,
    :class:`~hingeless.analyses.requests.TrackingStep`) with the predictor of
    :func:`hingeless.analyses.continuation.continue_equilibrium`, the Lock-number steps
    (:class:`~hingeless.analyses.requests.LockNumberStep`) by Newton from their guess with
    their Jacobian, then one jet pass and one stacked eigen-analysis (eigenvalues only for
    the eigenvalues steps); the namings' mode trackings
    (:class:`~hingeless.analyses.requests.BranchTracking`) by the stacked tracker; the
    roots' path derivatives (:class:`~hingeless.analyses.requests.EigenvalueSlopes`) by
    one batch of :func:`hingeless.analyses.slopes.stacked_slopes`.

    Parameters
    ----------
    requests : sequence of Request
        Typed requests (:mod:`hingeless.analyses.requests`).
    runner_of : callable
        ``runner_of(equations_list)`` → (LockstepPath, point indices) of those equations.
    key_of : callable
        ``key_of(equations)`` → its structure (default :func:`structure_key`; an engine
        passes its own, which knows its chunk's).

    Returns
    -------
    list
        Per request its answer, or None where the batch could not make it (a failed
        Newton, a request alone in its kind): the caller answers it by the single-point
        path.
    """
    groups: dict = {}
    for k, request in enumerate(requests):
        groups.setdefault((type(request), key_of(request.equations)), []).append(k)
    out = [None] * len(requests)
    for (kind, _), members in groups.items():
        if len(members) < 2:
            continue
        if kind is BranchTracking:  # no analysis: the stacked tracker
            for k, answer in zip(members, BranchTracking.together([requests[k]
                                                                    for k in members])):
                out[k] = answer
            continue
        runner, points = runner_of([requests[k].equations for k in members])
        mine = [requests[k] for k in members]
        if kind in (EigenvaluesStep, ContinuationStep, TrackingStep):
            order = LIGHT_JACOBIAN_ORDER if kind is EigenvaluesStep else 1
            made = runner._steps(points, [r.theta for r in mine],
                                 runner._starts(points, mine, order), kind)
        elif kind is LockNumberStep:
            starts = [(np.append(r.guess.coordinates, r.guess.inflow), r.jacobian)
                      for r in mine]
            made = runner._steps(points, [r.theta for r in mine], starts, kind)
        elif kind is FullAnalysis:
            made = runner.analyses(points, [r.equilibrium for r in mine])
        elif kind is EigenvalueSlopes:
            made = EigenvalueSlopes.together(runner.points(np.repeat(
                np.asarray(points, dtype=np.intp), [len(r.analyses) for r in mine])), mine)
        else:
            continue
        for k, answer in zip(members, made):
            out[k] = answer
    return out


class LockstepEngine:
    """The lockstep engine (:class:`hingeless.analyses.requests.Engine`): the requests of a
    round of one kind whose equations share a structure made as one batch
    (:func:`answer_steps`), on the stack of a chunk's equations (its subsets reused) or, for
    the Lock-number steps of the naming (new equations at each step), on a new stack.

    Parameters
    ----------
    equations : sequence of BladeEquations
        The chunk's points, of one structure (:func:`structure_key`).
    """

    def __init__(self, equations):
        self.main = LockstepPath(equations)
        self.position = {id(e): p for p, e in enumerate(self.main.single)}
        self._keys = {id(e): structure_key(e) for e in self.main.single}

    def key_of(self, equations):
        """:func:`structure_key` of ``equations``, known once for the chunk's own (a round
        asks for it for every request)."""
        key = self._keys.get(id(equations))
        return structure_key(equations) if key is None else key

    def path_of(self, equations):
        """(LockstepPath, point indices) of the equations ``equations``."""
        if all(id(e) in self.position for e in equations):
            return self.main, [self.position[id(e)] for e in equations]
        return LockstepPath(equations), list(range(len(equations)))

    def answer(self, requests: list) -> list:
        """Per request its batched answer, None where the batch cannot make it."""
        return answer_steps(requests, self.path_of, self.key_of)


CRITICAL_WINDOW = 256
"""Most points of a :func:`critical_points` call whose searches are carried at once: a
point that finishes makes room for the next. It equals
:data:`hingeless.studies.grid.CRITICAL_CHUNK`, so a sweep's chunk is carried whole: a round
costs a fixed part (one batched Newton, jet pass and ``eigvals`` call each, whatever the
batch) besides its points', and a map's passes (the seeds, then their neighbours) fill
their rounds only with every point of the pass at once. At N = 6 the jet pass costs 0.54 ×
eig per point at 22 points, 0.35 at 64, 0.37 at 144 (``benchmarks/analysis_cost.py``,
2026-12-24). On a 256-point chunk of the 100 × 100 map of docs/sweeps.md 256 take 48–57
rounds against 64's 69–77, and 8–13 % less CPU time (2026-12-24, docs/speed-history.md).
The outcomes' last bits depend on it (OpenBLAS rounds a product's odd last row in another
kernel): on that map θ_crit moves by at most 1.9e-11 rad (the refinement's tolerance is
1e-8), Brent's evaluations by one at 13 of 10,000 points, the names and labels not."""


def critical_points(equations, start: float = 0.0, stop: float = 0.6, *, step: float = 0.01,
                    tolerance: float = 1e-8, band=None, min_growth: float = 0.0,
                    max_stride: int | None = None, failures=(), stats=None,
                    window: int | None = CRITICAL_WINDOW, seeds=None,
                    map_stride: int = MAP_STRIDE) -> list:
    """:func:`hingeless.analyses.critical.search_critical_pitch` of P points of one structure,
    their scans, refinements and namings in lockstep.

    Every point runs its own :func:`hingeless.analyses.critical.critical_steps` (the same
    scan, stride, root matching and refinement as ``search_critical_pitch``); when all are
    done, each runs its own :func:`hingeless.analyses.critical.critical_result_steps` (the
    full analyses with the names, at θ_crit, at the start, at excluded roots: the
    continuation from vacuum in Lock number and along θ of
    :func:`hingeless.analyses.naming.label_roots`). At each round the analyses all live
    points ask for (each at its own θ, from its own
    neighbours) are made together (:func:`answer_steps`): one batched Newton with
    per-point masks, one jet pass, one stacked ``eigvals`` or ``eig``. A point that has
    finished leaves the batch; a request the batch cannot make (a failed batched Newton, a
    request alone in its kind) is made by the single-point path
    (:meth:`hingeless.analyses.requests.Request.solve`, with its step halving). θ_crit
    equals ``search_critical_pitch``'s to the refinement tolerance (the batched arithmetic rounds
    differently; measured ≤ 1.1e-12 rad); names, labels and counts are the same.

    Parameters
    ----------
    equations : sequence of BladeEquations
        One per point, of one structure (:func:`structure_key`: one inflow option).
    start, stop, step, tolerance, band, min_growth, max_stride
        As :func:`hingeless.analyses.critical.search_critical_pitch` (``max_stride`` None: its
        default).
    failures : tuple of exception types
        Exceptions that end a point (returned in its place) rather than the call.
    stats : dict, optional
        Filled with counts: ``rounds`` (batched rounds), and per request kind
        (``"light"``: the scan's and the refinement's eigenvalues-only analyses;
        ``"slope"``: the refinement's root derivatives; ``"step"``,
        ``"track"`` (without root records), ``"lock"``, ``"analyze"``: the naming's full
        analyses) the analyses made in batches
        (``batched_KIND``) and one at a time (``single_KIND``); with ``seeds`` also
        ``map_checked`` (points analysed at a later neighbour's bracket) and
        ``map_searched_again`` (points searched again after that check); and the batched
        Newton's ``search_newton_iterations`` and ``search_jacobian_refreshes`` of the
        searches (before the names).
    window : int or None
        Most points carried at once (default :data:`CRITICAL_WINDOW`; None: all); as a
        point finishes, the next one starts. The outcomes do not depend on it (to
        rounding).
    seeds : sequence of sequences of int, optional
        The map search: per point, the indices (into ``equations``) of its neighbours on
        the map whose searches must end before its own starts. Every point then scans by
        the map's rule (:class:`~hingeless.analyses.scan.MapScan`, ``map_stride`` grid
        steps at most), its scan landing on the grid points where those neighbours found
        their crossings (:func:`~hingeless.analyses.critical.landings_of`). The points
        run in passes: those without seeds, then those whose seeds are done, and so on
        (each pass in lockstep). None (default): every point by the one-point scan.
    map_stride : int
        Most grid steps of the map's scan (:data:`~hingeless.analyses.scan.MAP_STRIDE`).

    Returns
    -------
    list
        Per point, its :class:`~hingeless.analyses.critical.CriticalPitch` or the
        exception (one of ``failures``) that ended it.
    """
    max_stride = MAX_STRIDE if max_stride is None else max_stride
    band, min_growth = check_critical(start, stop, band, min_growth, max_stride, step)
    engine = LockstepEngine(equations)
    stats = {} if stats is None else stats
    single = engine.main.single
    # First every point's scan and refinement, then every point's naming: so the points
    # that need names start their continuations from vacuum together, in one batch.
    if seeds is None:
        outcomes = run([critical_steps(
            eqs, start, stop, step=step, tolerance=tolerance, band=band,
            min_growth=min_growth, max_stride=max_stride) for eqs in single], engine,
            failures=failures, window=window, stats=stats)
    else:
        outcomes = map_outcomes(engine, seeds, start, stop, step=step, tolerance=tolerance,
                                band=band, min_growth=min_growth, map_stride=map_stride,
                                failures=failures, window=window, stats=stats)
    for key, count in (("search_newton_iterations", engine.main.newton_iterations),
                       ("search_jacobian_refreshes", engine.main.refreshes)):
        stats[key] = stats.get(key, 0) + count
    live = [p for p, outcome in enumerate(outcomes) if not isinstance(outcome, BaseException)]
    named = run([critical_result_steps(
        single[p], outcomes[p], start, stop, band=band, min_growth=min_growth)
        for p in live], engine, failures=failures, window=window, stats=stats)
    for p, result in zip(live, named):
        outcomes[p] = result
    return outcomes
