"""The steady equilibrium against independent solutions.

- Inflow: the closed form of momentum theory (theory.md §5: λ = 0.043059, 0.070339,
  0.092070 at θ = 0.1, 0.2, 0.3 for σ = 0.1, a = 2π) and the seed's Eq. 9 factor.
- Rigid blade: the static equations written out by hand and solved with scipy (fsolve on
  integrals by adaptive quadrature), a separate implementation of the same kinematics.
- Elastic blade, linear part: the static flap beam Λ1 w'''' − ((1−x²)/2 w')' = (γ/6)(θx² − λx)
  solved with scipy's solve_bvp.
"""

import numpy as np
import pytest
from scipy.integrate import quad, solve_bvp
from scipy.optimize import fsolve

import hingeless as h
from hingeless.model.inflow import uniform_inflow


@pytest.mark.parametrize("theta,expected", [(0.1, 0.043059), (0.2, 0.070339), (0.3, 0.092070)])
def test_inflow_of_torsion_rigid_blade(theta, expected):
    eq = h.equilibrium_at("seed-eq15", theta, torsion="rigid")
    assert eq.inflow == pytest.approx(expected, abs=5e-7)


def test_seed_inflow_factor():
    sigma = 0.1
    eq = h.equilibrium_at("seed-eq15", 0.2, torsion="rigid", inflow="seed")
    seed = np.pi * sigma / 8 * (np.sqrt(1 + 12 / (np.pi * sigma) * 0.2) - 1)
    assert eq.inflow == pytest.approx(seed, rel=1e-12)


def momentum_inflow(theta_75, sigma=0.1, a=2 * np.pi):
    """theory.md §8 written out here: 2λ² + (σa/4)λ − (σa/6)θ75 = 0, root of θ75's sign."""
    root = (-sigma * a / 4 + np.sqrt((sigma * a / 4) ** 2 + 8 * sigma * a / 6 * abs(theta_75))) / 4
    return np.sign(theta_75) * root


def test_inflow_uses_the_twist_at_three_quarters():
    # φ(0.75) from the coordinates Φ_j with the torsion modes written here, √2 sin(γ_j x),
    # γ_j = π(j − ½) (theory.md §10), not from the package's basis; the inflow from the
    # momentum quadratic solved here. The twist is large enough that θ alone, or the tip
    # twist, or a sign flip of φ, would miss the closed form by > 1e-4 relative.
    eqs = h.build_equations("seed-eq15")
    eq = h.equilibria(eqs, [0.25])[0]
    phi = eq.coordinates[2 * eqs.nb:]
    gammas = np.pi * (np.arange(1, phi.size + 1) - 0.5)
    twist_75 = float(phi @ (np.sqrt(2) * np.sin(gammas * 0.75)))
    assert abs(twist_75) > 1e-3
    for wrong in (0.0, -twist_75, eq.tip_twist):
        assert abs(momentum_inflow(0.25 + wrong) / eq.inflow - 1) > 1e-4
    assert eq.inflow == pytest.approx(momentum_inflow(0.25 + twist_75), rel=1e-12)


def test_negative_pitch_gives_upward_inflow():
    eq = h.equilibrium_at("seed-eq15", -0.1, torsion="rigid")
    assert eq.inflow == pytest.approx(-0.043059, abs=5e-7)
    assert eq.tip_flap < 0


@pytest.mark.parametrize("theta,coupling", [(0.2, 0.0), (0.35, 0.0), (0.3, 1.0)])
def test_rigid_blade_equilibrium_against_hand_written_equations(theta, coupling):
    gamma, cd0, a, flap, lag = 5.0, 0.01, 2 * np.pi, 1.15, 0.9
    lam = float(uniform_inflow(theta, 0.1, a))
    kb, kz = (flap**2 - 1) / 3, lag**2 / 3
    c, s = np.cos(theta), np.sin(theta)
    # (flapwise, chordwise) = rot @ (β, ζ): flapwise β cosθ − ζ sinθ (nose-up pitch)
    rot = np.array([[c, -s], [s, c]])
    hub = np.diag([1 / kb, 1 / kz])
    springs = np.linalg.inv((1 - coupling) * hub + coupling * rot.T @ hub @ rot)

    def equations(z):
        beta, zeta = z
        # Section speeds: the flapped blade's radius x(1 − β²/2); lag does not change U_T.
        ut = lambda x: x * (1 - 0.5 * beta**2)
        up = lambda x: lam + x * zeta * beta  # λ + v w'
        f3 = lambda x: gamma / 6 * (ut(x) * (ut(x) * theta - up(x)) - cd0 / a * ut(x) * up(x))
        f2 = lambda x: -gamma / 6 * (up(x) * (ut(x) * theta - up(x)) + cd0 / a * ut(x) ** 2)
        # Follower load on e2' = (−ζ, 1 − ζ²/2, −ζβ), e3' = (−β, 0, 1 − β²/2); generalized
        # forces F·∂r/∂β, F·∂r/∂ζ with r = x(1 − (ζ² + β²)/2, ζ, β).
        fx = lambda x: -f2(x) * zeta - f3(x) * beta
        fy = lambda x: f2(x) * (1 - 0.5 * zeta**2)
        fz = lambda x: f3(x) * (1 - 0.5 * beta**2) - f2(x) * zeta * beta
        integral = lambda f: quad(f, 0, 1, epsabs=1e-14)[0]
        q_flap = integral(lambda x: x * (fz(x) - beta * fx(x)))
        q_lag = integral(lambda x: x * (fy(x) - zeta * fx(x)))
        moment = springs @ np.array([beta, zeta])
        return [beta / 3 + moment[0] - q_flap, moment[1] - q_lag]

    (beta, zeta), _, status, message = fsolve(equations, [0.05, -0.01], xtol=1e-13,
                                              full_output=True)
    assert status == 1, message
    eq = h.equilibrium_at("seed-eq15", theta, model="rigid", flap_frequency=flap,
                       lag_frequency=lag, coupling=coupling, aero="steady")
    assert eq.tip_flap == pytest.approx(beta, abs=1e-10)
    assert eq.tip_lag == pytest.approx(zeta, abs=1e-10)


def test_linear_static_flap_deflection_against_a_beam_solution():
    lam_flap, gamma, theta = 0.0105, 5.0, 1e-3

    # Linear beam: Λ w'''' − (T w')' = (γ/6)(θ x² − λ x), clamped-free, loaded with the
    # solver's own inflow λ (odd in θ), so that only the structure is compared.
    def deflection(theta):
        eq = h.equilibrium_at("seed-eq15", theta, torsion="rigid", coupling=0.0,
                           aero="steady", drag_coefficient=0.0, modes=10)
        return eq

    eq = deflection(theta)
    lam = eq.inflow

    def rhs(x, y):
        w, w1, m, m1 = y  # m = Λ w''
        tension = 0.5 * (1 - x**2)
        load = gamma / 6 * (theta * x**2 - lam * x)
        # (Λ w'')'' − T w'' + x w' = load   (since (T w')' = T w'' − x w')
        w2 = m / lam_flap
        return np.vstack([w1, w2, m1, load + tension * w2 - x * w1])

    def bc(ya, yb):
        return np.array([ya[0], ya[1], yb[2], yb[3]])

    x = np.linspace(0, 1, 201)
    sol = solve_bvp(rhs, bc, x, np.zeros((4, x.size)), tol=1e-12, max_nodes=100000)
    assert sol.success
    tip = sol.sol(1.0)[0]
    # The nonlinear terms are O(θ) relative: 1e-3 here; Galerkin with 10 modes ~1e-6.
    assert eq.tip_flap == pytest.approx(tip, rel=2e-3)
    # The odd part removes the quadratic terms: agreement to O(θ²).
    eq_minus = deflection(-theta)
    odd = 0.5 * (eq.tip_flap - eq_minus.tip_flap)
    assert odd == pytest.approx(tip, rel=2e-5)


def test_equilibrium_reports_its_convergence():
    eq = h.equilibrium_at("seed-eq15", 0.2)
    assert eq.converged
    assert eq.residual < 1e-10
    assert 1 <= eq.iterations <= 10
    assert set(eq.tip()) == {"w", "v", "phi"}
    # The blade cones up, lags back (drag), twists nose down (propeller moment).
    assert eq.tip_flap > 0 and eq.tip_lag < 0 and eq.tip_twist < 0


def test_non_convergence_raises():
    eqs = h.build_equations("seed-eq15")
    with pytest.raises(h.ConvergenceError, match="theta = 0.4"):
        h.solve_equilibrium(eqs, 0.4, max_iterations=1)


def test_a_singular_or_unfinished_start_jacobian():
    """An exactly singular Jacobian passed in is refreshed at the start (the same solve,
    bit for bit, as from no Jacobian: the exact one at the same point); a non-finite one
    ends the solve unconverged with a ConvergenceError, not numpy's error."""
    eqs = h.build_equations("seed-eq15")
    size = eqs.size + 1
    plain = h.solve_equilibrium(eqs, 0.2)
    singular = h.solve_equilibrium(eqs, 0.2, jacobian=np.zeros((size, size)))
    np.testing.assert_array_equal(singular.coordinates, plain.coordinates)
    assert singular.inflow == plain.inflow and singular.iterations == plain.iterations
    with pytest.raises(h.ConvergenceError, match="theta = 0.2"):
        h.solve_equilibrium(eqs, 0.2, jacobian=np.full((size, size), np.nan))


def test_the_newton_step_is_scipys_lu_to_rounding():
    """The one-point Newton's step is numpy's gesv (getrf, getrs), scipy's lu_factor and
    lu_solve before: the same LAPACK algorithm, on the blade's Jacobians at N = 2 to 40 (up
    to 121 unknowns) and θ = 0 to 0.4 the two agree within the forward error of a
    backward-stable solve, 100 ε κ(J) |step| (bit for bit on this machine's pinned wheels on
    one BLAS thread, measured; numpy and scipy ship their own OpenBLAS builds, whose kernels
    another CPU may pick otherwise, so the test does not ask for the bits), and the step
    solves J step = −R to that bound."""
    from scipy.linalg import lu_factor, lu_solve
    from threadpoolctl import threadpool_limits

    from hingeless.analyses.equilibrium import _newton_step, _Steps

    eps = np.finfo(float).eps
    with threadpool_limits(limits=1, user_api="blas"):
        for modes in (2, 6, 12, 34, 40):
            eqs = h.build_equations("seed-eq15", modes=modes)
            for theta in (0.0, 0.2, 0.4):
                q = np.linspace(-0.01, 0.02, eqs.size)
                residual, jacobian = eqs.static_jacobian(q, theta, 0.05)
                step = _newton_step(jacobian, residual)
                bound = 100 * eps * np.linalg.cond(jacobian) * np.linalg.norm(step)
                assert np.linalg.norm(step - lu_solve(lu_factor(jacobian), -residual)) <= bound
                assert np.linalg.norm(jacobian @ step + residual) <= \
                    100 * eps * np.linalg.norm(jacobian) * np.linalg.norm(step)
                # The steps with one Jacobian (its LU factors from FACTORED_ROWS rows on):
                # the same step to that bound, twice from the same factors.
                steps = _Steps(jacobian)
                for _ in range(2):
                    assert np.linalg.norm(steps(residual) - step) <= bound


def test_the_factored_steps_see_an_exactly_singular_jacobian():
    """From FACTORED_ROWS rows the chord's steps solve with J's LU factors made once: an
    exactly singular J (a zero column) gives no step (None), as gesv's below."""
    from hingeless.analyses.equilibrium import FACTORED_ROWS, _newton_step, _Steps

    for rows in (FACTORED_ROWS - 1, FACTORED_ROWS, 2 * FACTORED_ROWS):
        jacobian = np.eye(rows) + np.triu(np.ones((rows, rows)), 1)
        residual = np.arange(1.0, rows + 1)
        expected = np.linalg.solve(jacobian, -residual)
        assert np.allclose(_Steps(jacobian)(residual), expected, rtol=0, atol=1e-12 * rows)
        jacobian[:, 3] = 0.0
        assert _Steps(jacobian)(residual) is None and _newton_step(jacobian, residual) is None


def test_continuation_matches_a_direct_solve():
    eqs = h.build_equations("seed-eq15")
    path = h.equilibria(eqs, [0.1, 0.3, 0.2])
    direct = h.solve_equilibrium(eqs, 0.3)
    assert path[1].theta == 0.3
    np.testing.assert_allclose(path[1].coordinates, direct.coordinates, atol=1e-12)


def test_continuation_path():
    from hingeless.analyses.equilibrium import continuation_path

    path, indices = continuation_path([0.2, 0.2, 0.23, 0.1])
    assert path[0] == 0.0
    assert [path[i] for i in indices] == [0.2, 0.2, 0.23, 0.1]
    steps = np.abs(np.diff(path))
    assert steps.max() <= 0.05 + 1e-15 and steps.min() > 0  # no repeated points
    assert len(path) == 1 + 4 + 1 + 3  # 0.2/0.05 is 4 steps despite rounding


def test_a_chord_step_is_kept_only_while_it_reaches_the_tolerance_in_three_more_steps():
    from hingeless.analyses.equilibrium import RESIDUAL_TOLERANCE, chord_too_slow

    # Tenfold per step or slower: too slow anywhere.
    assert chord_too_slow(0.2, 1e-3) and chord_too_slow(0.2, 2 * RESIDUAL_TOLERANCE)
    # The θ_crit scan's first long stride: 4.8e-5 left at 0.085 a step is 7 more steps.
    assert chord_too_slow(0.085, 4.8e-5)
    # A good continuation step: 2e-8 left at 2e-3 a step is 2 more.
    assert not chord_too_slow(2e-3, 2e-8)
    # The rule holds point by point on arrays (the batched Newton).
    np.testing.assert_array_equal(chord_too_slow(np.array([0.085, 2e-3, 0.05]),
                                                 np.array([4.8e-5, 2e-8, 1e-11])),
                                  [True, False, False])


def test_the_long_first_stride_of_the_scan_converges_in_few_steps():
    # From θ = 0 and 0.01 to 0.06 (the scan's first stride of five grid steps): the chord
    # Jacobian extrapolated over five spacings converged at 0.085 a step (9 iterations);
    # with the exact Jacobian once the chord is seen to be slow, at most 5.
    from hingeless.analyses.continuation import light_step

    eqs = h.build_equations("seed-eq15", lambda_lag=0.1, kappa=0.003)
    start = light_step(eqs, 0.0, ())
    first = light_step(eqs, 0.01, (start,))
    far = light_step(eqs, 0.06, (start, first))
    assert far.equilibrium.converged and far.equilibrium.iterations <= 5
    # The same equilibrium as the continuation in steps of 0.01 (|J⁻¹| ~ 100: 1e-10).
    from hingeless.analyses.equilibrium import continuation_path, solve_equilibria

    steps = solve_equilibria(eqs, continuation_path([0.06], step=0.01)[0])
    np.testing.assert_allclose(far.equilibrium.coordinates, steps[-1].coordinates, atol=1e-10)
    assert far.equilibrium.inflow == pytest.approx(steps[-1].inflow, abs=1e-10)
