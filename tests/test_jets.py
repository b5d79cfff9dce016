"""The jet linearization against complex-step and exact-difference oracles.

The oracle uses only :meth:`BladeEquations.residual` on plain (complex) arrays:
complex-step derivatives in q, λ and θ, the central difference with a unit step in q̇
(exact: R is quadratic in the rates) and the difference in q̈ (exact: R is linear in it).
Agreement is asked to 1e-12 of each matrix's largest entry.
"""

import numpy as np
import pytest

from hingeless import build_equations, resolve_case, solve_equilibrium

H = 1e-30


def oracle(eqs, q, theta, lam):
    n = eqs.size
    eye = np.eye(n) * (1j * H)
    stiffness = eqs.residual(q + eye, theta=theta, inflow=lam).imag.T / H
    inflow_column = eqs.residual(q + 0j, theta=theta, inflow=lam + 1j * H).imag / H
    theta_column = eqs.residual(q + 0j, theta=theta + 1j * H, inflow=lam).imag / H
    unit = np.eye(n)
    rows = eqs.residual(q, np.vstack([unit, -unit]), theta=theta, inflow=lam)
    damping = 0.5 * (rows[:n] - rows[n:]).T
    rows = eqs.residual(q, None, np.vstack([unit, np.zeros(n)]), theta=theta, inflow=lam)
    mass = (rows[:n] - rows[n]).T
    return stiffness, inflow_column, theta_column, damping, mass


CASES = [
    dict(),
    dict(aero="quasi-steady"),
    dict(aero="steady"),
    dict(torsion="rigid"),
    dict(model="rigid"),
    dict(lock_number=0.0),
    dict(coupling_model="axes"),
    dict(coupling_model="compliance"),
    dict(precone=0.1, coupling=0.5),
    dict(inflow="seed"),
    dict(model="rigid", lock_number=0.0),
    dict(precone=0.1, coupling=0.5, coupling_model="compliance", aero="quasi-steady"),
]


@pytest.mark.parametrize("settings", CASES, ids=lambda s: ",".join(f"{k}={v}" for k, v in
                                                                     s.items()) or "default")
def test_jet_linearization_matches_the_oracles(settings):
    case = resolve_case("seed-eq15", modes=3, **settings)
    eqs = build_equations(case)
    eq = solve_equilibrium(eqs, 0.25)
    # A deformed state with nonzero twist and lag, off the equilibrium too.
    q = eq.coordinates + 0.01 * np.sin(np.arange(eqs.size) + 1.0)
    lam = eq.inflow
    lin = eqs.linearization(q, eq.theta, lam, with_theta=True)
    want = oracle(eqs, q, eq.theta, lam)
    got = (lin.stiffness[0], lin.inflow_column[0], lin.theta_column[0], lin.damping[0],
           lin.mass[0])
    for name, a, b in zip(("K", "dR/dlambda", "dR/dtheta", "C", "M"), got, want):
        scale = max(np.max(np.abs(b)), 1e-300)
        assert np.max(np.abs(a - b)) <= 1e-12 * scale, name
    np.testing.assert_allclose(lin.residual[0], eqs.residual(q, theta=eq.theta, inflow=lam),
                               rtol=0, atol=1e-15 * np.max(np.abs(lin.residual)))
    # The static Jacobian's inflow row against the complex step.
    n = eqs.size
    z = np.concatenate([q, [lam]]) + np.eye(n + 1) * (1j * H)
    row = eqs._inflow_row(z[:, :n], eq.theta, z[:, n]).imag / H
    _, jac = eqs.static_jacobian(q, eq.theta, lam)
    np.testing.assert_allclose(jac[n], row, rtol=0, atol=1e-14)
    np.testing.assert_allclose(jac[:n, :n], lin.stiffness[0], rtol=0, atol=0)


def test_mass_and_force_with_rates():
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    eq = solve_equilibrium(eqs, 0.2)
    n = eqs.size
    q = eq.coordinates
    qd = 0.05 * np.cos(np.arange(n))
    mass, force = eqs.mass_and_force(q, qd, theta=eq.theta, inflow=eq.inflow)
    rows = eqs.residual(q, qd, np.vstack([np.eye(n), np.zeros(n)]), theta=eq.theta,
                        inflow=eq.inflow)
    np.testing.assert_allclose(mass, (rows[:n] - rows[n]).T, rtol=0,
                               atol=1e-13 * np.max(np.abs(mass)))
    np.testing.assert_allclose(force, rows[n], rtol=0, atol=1e-15 * np.max(np.abs(force)))


def test_a_batch_is_its_points():
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    qs = [solve_equilibrium(eqs, t) for t in (0.1, 0.2, 0.3)]
    q = np.stack([e.coordinates for e in qs])
    lin = eqs.linearization(q, [e.theta for e in qs], [e.inflow for e in qs], with_theta=True)
    for p, e in enumerate(qs):
        one = eqs.linearization(e.coordinates, e.theta, e.inflow, with_theta=True)
        for a, b in zip(lin, one):
            if b is None:  # a field not asked for (inflow_rate_column: with the thrust)
                assert a is None
                continue
            # Equal to rounding: the matrix products of a batch may round differently.
            np.testing.assert_allclose(a[p], b[0], rtol=0, atol=1e-14 * max(np.max(np.abs(b)), 1.0))


def test_mass_and_stiffness_are_the_linearizations_to_the_bit():
    """The pass with the coordinate and acceleration blocks only gives the full pass's M
    and K bit for bit (each block its own arithmetic), and M and K are the oracle's."""
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    qs = [solve_equilibrium(eqs, t) for t in (0.0, 0.15, 0.3)]
    q = np.stack([e.coordinates for e in qs])
    thetas, inflows = [e.theta for e in qs], [e.inflow for e in qs]
    mass, stiffness = eqs.mass_and_stiffness(q, thetas, inflows)
    lin = eqs.linearization(q, thetas, inflows)
    assert np.array_equal(mass, lin.mass) and np.array_equal(stiffness, lin.stiffness)
    want_k, _, _, _, want_m = oracle(eqs, q[2], thetas[2], inflows[2])
    for got, want in ((stiffness[2], want_k), (mass[2], want_m)):
        assert np.max(np.abs(got - want)) <= 1e-12 * np.max(np.abs(want))


@pytest.mark.parametrize("settings", CASES + [
    dict(inflow_dynamics="dynamic"), dict(root_cutout=0.1, damping_flap=0.01, modes=3)])
def test_mass_and_stiffness_are_the_linearizations_at_any_state(settings):
    """Every model variant, at a deflected state that is no equilibrium (random q, a pitch
    and inflow of each point's own): M and K of the pass with those blocks only are the
    full linearization's bit for bit."""
    eqs = build_equations(resolve_case("seed-eq15", **settings))
    rng = np.random.default_rng(11)
    q = 0.03 * rng.standard_normal((4, eqs.size))
    thetas, inflows = np.array([0.0, 0.1, 0.2, 0.35]), np.array([0.0, 0.02, 0.04, 0.06])
    mass, stiffness = eqs.mass_and_stiffness(q, thetas, inflows)
    lin = eqs.linearization(q, thetas, inflows)
    assert mass.shape == stiffness.shape == (4, eqs.size, eqs.size)
    assert np.array_equal(mass, lin.mass) and np.array_equal(stiffness, lin.stiffness)
