"""Broyden's update of the batched Newton of the θ_crit searches (docs/theory.md §21).

:func:`hingeless.analyses.broyden.broyden_inverse` against its definition (the inverse of
the rank-one corrected Jacobian, made by ``numpy.linalg.inv``), the secant condition and
the directions it leaves alone; Broyden's method on a linear residual against Gay's
theorem (the exact root in at most 2m steps from any nonsingular start, Gay 1979,
SIAM J. Numer. Anal. 16, 623–630); and ``LockstepPath.newton(..., broyden=True)`` on the
blade against the one-point Newton with exact Jacobians.
"""

import numpy as np
import pytest

from hingeless.analyses import lockstep
from hingeless.analyses.analysis import build_equations
from hingeless.analyses.equilibrium import RESIDUAL_TOLERANCE, solve_equilibrium
from hingeless.analyses.broyden import broyden_inverse
from hingeless.analyses.lockstep import LockstepPath


def _problem(seed, m=7, P=5):
    rng = np.random.default_rng(seed)
    jacobian = rng.standard_normal((P, m, m)) + 4 * np.eye(m)  # well conditioned
    return rng, jacobian, rng.standard_normal((P, m)), rng.standard_normal((P, m))


@pytest.mark.parametrize("seed", range(5))
def test_the_update_is_the_inverse_of_broydens_rank_one_jacobian(seed):
    rng, jacobian, moved, change = _problem(seed)
    updated = broyden_inverse(np.linalg.inv(jacobian), moved, change)
    miss = change - (jacobian @ moved[:, :, None])[:, :, 0]
    broyden = jacobian + miss[:, :, None] * moved[:, None, :] / np.sum(
        moved * moved, axis=1)[:, None, None]
    want = np.linalg.inv(broyden)
    # Sherman–Morrison against an LU inverse: both backward stable, so they agree to
    # about cond(J₊) times the rounding of the entries.
    scale = np.linalg.cond(broyden)[:, None, None] * np.abs(want).max(axis=(1, 2))[:, None,
                                                                                None]
    assert np.all(np.abs(updated - want) <= 100 * np.finfo(float).eps * scale)
    # The secant condition H₊ΔR = Δz, and J₊w = Jw for every w orthogonal to Δz.
    assert np.allclose((updated @ change[:, :, None])[:, :, 0], moved, rtol=0, atol=1e-11)
    w = rng.standard_normal(moved.shape)
    w -= np.sum(w * moved, axis=1)[:, None] / np.sum(moved * moved, axis=1)[:, None] * moved
    new_jacobian = np.linalg.inv(updated)
    assert np.allclose((new_jacobian @ w[:, :, None])[:, :, 0],
                       (jacobian @ w[:, :, None])[:, :, 0], rtol=0, atol=1e-10)


def test_a_singular_update_is_nan_and_leaves_the_other_points():
    # ΔzᵀHΔR = 0: the corrected Jacobian is singular, its "inverse" all NaN (no
    # infinities: their products with the residual warn), so the next step fails to halve
    # the residual and Newton takes the exact Jacobian. The batch's other point is updated.
    inverse = np.stack([np.eye(3), np.eye(3)])
    moved = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    change = np.array([[0.0, 1.0, 0.0], [2.0, 0.0, 0.0]])
    updated = broyden_inverse(inverse, moved, change)
    assert np.all(np.isnan(updated[0]))
    # J = I, Δz = e₁, ΔR = 2e₁: J₊ = I + e₁e₁ᵀ, H₊ = I − e₁e₁ᵀ/2.
    assert np.array_equal(updated[1], np.diag([0.5, 1.0, 1.0]))


def test_batched_newton_recovers_from_updates_that_are_not_finite(monkeypatch):
    # Every update singular (all NaN): each learned step fails, the exact Jacobian is
    # taken at the iterate and its step accepted, so the batch still converges (Newton
    # proper), without a RuntimeWarning (an error here: pyproject's filterwarnings).
    equations = [build_equations("seed-eq15", modes=3, lambda_lag=lag, kappa=kappa)
                 for lag, kappa in ((0.04, 0.002), (0.16, 0.005))]
    path = LockstepPath(equations)
    P = len(equations)
    start = np.stack([np.append(e.coordinates, e.inflow) for e in
                      (solve_equilibrium(eqs, 0.0) for eqs in equations)])
    chord = path.jacobians(path.points(np.arange(P)), start, np.zeros(P))
    singular = broyden_inverse(np.eye(3)[None], np.array([[1.0, 0.0, 0.0]]),
                               np.array([[0.0, 1.0, 0.0]]))
    monkeypatch.setattr(lockstep, "broyden_inverse",
                        lambda inverse, moved, change: np.full_like(inverse, singular[0, 0, 0]))
    path.refreshes = 0
    z, norm, its, ok = path.newton(np.arange(P), start, 0.12, chord, broyden=True)
    assert ok.all() and np.all(norm < RESIDUAL_TOLERANCE)
    assert path.refreshes >= int(its.max()) - 1  # an exact Jacobian after each update


@pytest.mark.parametrize("seed", range(4))
def test_broydens_method_solves_a_linear_residual_in_at_most_2m_steps(seed):
    # Gay's theorem: for R(z) = Az − b, Broyden's good method from any nonsingular
    # start reaches the root in at most 2m steps (in exact arithmetic).
    rng = np.random.default_rng(10 + seed)
    m, P = 6, 4
    a = rng.standard_normal((P, m, m)) + 3 * np.eye(m)
    b = rng.standard_normal((P, m))
    root = np.linalg.solve(a, b[:, :, None])[:, :, 0]
    z = np.zeros((P, m))
    inverse = np.linalg.inv(a + 0.5 * rng.standard_normal((P, m, m)))  # a poor chord
    residual = (a @ z[:, :, None])[:, :, 0] - b
    for _ in range(2 * m):
        moved = -(inverse @ residual[:, :, None])[:, :, 0]
        new = (a @ (z + moved)[:, :, None])[:, :, 0] - b
        if np.max(np.abs(new)) < 1e-13:
            z = z + moved
            break
        inverse = broyden_inverse(inverse, moved, new - residual)
        z, residual = z + moved, new
    assert np.allclose(z, root, rtol=0, atol=1e-9)
    assert np.max(np.abs(z - root)) < 1e-3 * np.max(np.abs(root))  # not the start


@pytest.mark.parametrize("theta", [0.02, 0.12])
def test_batched_newton_with_broyden_reaches_the_one_point_equilibria(theta):
    # A poor chord: the exact Jacobian of θ = 0 used at θ. The batch with Broyden's
    # update converges to the equilibria of the one-point Newton (exact Jacobians) to the
    # residuals' bound. At θ = 0.02 every step halves the residual: Broyden's takes no
    # exact Jacobian, the chord one for its slow steps.
    equations = [build_equations("seed-eq15", modes=3, lambda_lag=lag, kappa=kappa)
                 for lag, kappa in ((0.04, 0.002), (0.1, 0.004), (0.16, 0.005))]
    path = LockstepPath(equations)
    P = len(equations)
    start = np.stack([np.append(e.coordinates, e.inflow) for e in
                      (solve_equilibrium(eqs, 0.0) for eqs in equations)])
    chord = path.jacobians(path.points(np.arange(P)), start, np.zeros(P))
    for broyden in (True, False):
        path.refreshes = 0
        z, norm, its, ok = path.newton(np.arange(P), start.copy(), theta, chord.copy(),
                                       broyden=broyden)
        assert ok.all() and np.all(norm < RESIDUAL_TOLERANCE)
        for p, eqs in enumerate(equations):
            alone = solve_equilibrium(eqs, theta)
            exact = path.jacobians(path.points([p]), z[p:p + 1], np.array([theta]))[0]
            bound = 1.25 * np.linalg.norm(np.linalg.inv(exact), np.inf) * (
                norm[p] + alone.residual)
            difference = z[p] - np.append(alone.coordinates, alone.inflow)
            assert np.max(np.abs(difference)) <= bound
        if theta < 0.1:
            assert (path.refreshes == 0) == broyden
    assert lockstep.LockstepPath.newton.__kwdefaults__ == {"broyden": False}


def test_far_from_the_root_a_slow_exact_step_keeps_newton_proper():
    # Starts 0.3 rad away (the equilibria of θ = 0 with their exact Jacobians): the first
    # steps do not halve the residual, the exact Jacobians' steps are slow, and Newton
    # proper must follow them (§21), as the chord's rule does. With Broyden's steps
    # instead, these 15 points took 169 iterations against the chord's 87 (a point of the
    # 12 × 12 map was lost so); a regression check on the rule, with room.
    equations = [build_equations("seed-eq15", lambda_lag=lag, kappa=kappa)
                 for lag in (0.02, 0.06, 0.1, 0.14, 0.2) for kappa in (0.001, 0.0035, 0.006)]
    path = LockstepPath(equations)
    P = len(equations)
    start = np.stack([np.append(e.coordinates, e.inflow) for e in
                      (solve_equilibrium(eqs, 0.0) for eqs in equations)])
    exact = path.jacobians(path.points(np.arange(P)), start, np.zeros(P))
    its = {}
    for broyden in (True, False):
        z, norm, its[broyden], ok = path.newton(np.arange(P), start.copy(), 0.3,
                                                exact.copy(), broyden=broyden)
        assert ok.all() and np.all(norm < RESIDUAL_TOLERANCE)
    assert its[True].sum() <= 1.25 * its[False].sum()
