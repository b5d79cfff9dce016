"""Limits of the elastic blade: κ → ∞, R̄ = 0 and 1, convergence in N, derivatives.

- κ → ∞ must give the torsion-rigid elastic flap-lag blade (φ is the integral of the
  torsional curvature, so the rigid limit is φ ≡ 0; docs/theory.md, "Elastic twist").
- R̄ = 0: the principal axes do not pitch, so in vacuo the frequencies do not depend on θ;
  R̄ = 1: they pitch with θ, so at θ = 90° flap feels the lag stiffness; intermediate R̄
  at 90°: series springs, flap stiffness 1/((1−R̄)/Λ1 + R̄/Λ2).
- Convergence of θ_crit in N (the seed's conclusion 2).
- M, C, K equal central finite differences of the residual.
"""

import numpy as np
import pytest
from reference import WRIGHT_FLAP

import hingeless as h


def nontorsion_roots(st, count=4):
    roots = sorted((r for r in st.roots if r.label != "torsion"), key=lambda r: r.imag)
    return np.array([complex(r.real, r.imag) for r in roots[:count]])


@pytest.mark.parametrize("kappa,tol", [(1e2, 1e-5), (1e4, 1e-7)])
def test_infinite_torsional_stiffness_is_the_torsion_rigid_blade(kappa, tol):
    soft = h.stability("seed-eq15", 0.25, kappa=kappa, precone=0.05)
    rigid = h.stability("seed-eq15", 0.25, torsion="rigid", precone=0.05)
    np.testing.assert_allclose(nontorsion_roots(soft), nontorsion_roots(rigid), atol=tol)
    assert soft.equilibrium.tip_flap == pytest.approx(rigid.equilibrium.tip_flap, abs=tol)
    assert abs(soft.equilibrium.tip_twist) < 100 * tol


def test_error_of_the_torsion_rigid_limit_falls_like_one_over_kappa():
    ref = nontorsion_roots(h.stability("seed-eq15", 0.25, torsion="rigid"))
    errors = [np.abs(nontorsion_roots(h.stability("seed-eq15", 0.25, kappa=k)) - ref).max()
              for k in (1e2, 1e3)]
    assert errors[0] / errors[1] == pytest.approx(10, rel=0.05)


def test_no_structural_coupling_means_frequencies_independent_of_pitch():
    # Torsion rigid: the propeller moment twists an elastic blade with θ even when R̄ = 0.
    freq = lambda theta: [r.imag for r in h.frequencies(
        "seed-eq15", theta, vacuum=True, coupling=0.0, torsion="rigid")]
    np.testing.assert_allclose(freq(0.4), freq(0.0), rtol=1e-12)


@pytest.mark.parametrize("coupling", [1.0, 0.5])
def test_structural_coupling_at_ninety_degrees(coupling):
    nu = 10.0
    lam_flap, lam_lag = 1 / nu**2, 4 / nu**2
    st = h.stability("seed-eq15", np.pi / 2, vacuum=True, lambda_flap=lam_flap,
                     lambda_lag=lam_lag, coupling=coupling, torsion="rigid", modes=12)
    # At 90° the blended compliance is diagonal: flap sees the series stiffness below.
    # Compare with the unpitched blade that has it as its flap stiffness.
    flap_stiffness = 1 / ((1 - coupling) / lam_flap + coupling / lam_lag)
    ref = h.stability("seed-eq15", 0.0, vacuum=True, lambda_flap=flap_stiffness,
                      lambda_lag=lam_lag, coupling=coupling, torsion="rigid", modes=12)
    # The out-of-plane (flap-dominated) roots; names follow the modes from θ = 0, where
    # the pitched principal axes exchange the roles at 90°.
    got = sorted(r.imag for r in st.roots if r.dominant == "flap")[:3]
    want = sorted(r.imag for r in ref.roots if r.dominant == "flap")[:3]
    np.testing.assert_allclose(got, want, rtol=1e-10)


def test_full_coupling_at_ninety_degrees_matches_wright():
    nu = 8.0
    st = h.stability("seed-eq15", np.pi / 2, vacuum=True, lambda_flap=1.0,
                     lambda_lag=1 / nu**2, coupling=1.0, torsion="rigid", modes=16)
    flap = np.array(sorted(r.imag for r in st.roots if r.dominant == "flap")[:3]) * nu
    np.testing.assert_allclose(flap, WRIGHT_FLAP[8], rtol=2e-5)


def test_critical_pitch_converges_in_modes():
    values = [h.critical_pitch("seed-eq15", modes=n, coupling=0.0).theta_crit
              for n in (2, 4, 6, 10)]
    diffs = np.abs(np.diff(values))
    assert np.all(diffs[1:] < diffs[:-1])
    # Six modes are within 5e-4 rad of ten (the seed's conclusion 2).
    assert abs(values[2] - values[3]) < 5e-4


@pytest.mark.parametrize("settings", [{}, {"aero": "quasi-steady"}, {"torsion": "rigid"},
                                      {"coupling": 0.3, "precone": 0.08}])
def test_linearization_equals_finite_differences(settings):
    eqs = h.build_equations("seed-eq15", **settings)
    eq = h.equilibria(eqs, [0.3])[0]
    M, C, K = eqs.linearize(eq.coordinates, eq.theta, eq.inflow)
    n, q, step = eqs.size, eq.coordinates, 1e-6
    R = lambda a=None, b=None, c=None: eqs.residual(q if a is None else a, b, c,
                                                    theta=eq.theta, inflow=eq.inflow)
    K_fd = np.array([(R(q + step * e) - R(q - step * e)) / (2 * step) for e in np.eye(n)]).T
    C_fd = np.array([(R(None, step * e) - R(None, -step * e)) / (2 * step)
                     for e in np.eye(n)]).T
    M_fd = np.array([(R(None, None, step * e) - R(None, None, -step * e)) / (2 * step)
                     for e in np.eye(n)]).T
    # Central differences: truncation ~1e-12, rounding ~1e-16·|R|/step with |R| ~ 1e2.
    for exact, fd in ((K, K_fd), (C, C_fd), (M, M_fd)):
        assert np.abs(exact - fd).max() <= 1e-7 * max(1.0, np.abs(exact).max())


@pytest.mark.parametrize("settings", [{}, {"aero": "quasi-steady"}, {"precone": 0.1, "coupling": 0.4},
                                      {"model": "rigid"}])
def test_residual_is_quadratic_in_the_rates(settings):
    # linearize() takes C as a central difference with a unit step, exact only if R is a
    # quadratic polynomial in q̇; a cubic term would make steps 1 and 3 disagree with the
    # complex-step derivative.
    from hingeless.equations import COMPLEX_STEP

    eqs = h.build_equations("seed-eq15", **settings)
    eq = h.equilibria(eqs, [0.4])[0]
    q, n = eq.coordinates, eqs.size
    exact = eqs.residual(q, np.eye(n) * 1j * COMPLEX_STEP, theta=eq.theta,
                         inflow=eq.inflow).imag.T / COMPLEX_STEP
    _, damping, _ = eqs.linearize(q, eq.theta, eq.inflow)
    rows = eqs.residual(q, np.vstack([3 * np.eye(n), -3 * np.eye(n)]), theta=eq.theta,
                        inflow=eq.inflow)
    for candidate in (damping, (rows[:n] - rows[n:]).T / 6):
        assert np.abs(candidate - exact).max() <= 1e-13 * np.abs(exact).max()


def test_greenberg_added_mass_is_symmetric_to_the_ordering():
    # The apparent-mass force acts normal to the plate, (−θ₁, 1) in the section frame, so the
    # added mass is symmetric at first order (docs/theory.md §7.4). Undeformed (θ = 0, no
    # drag) it is exactly symmetric; at θ = 0.3 the off-diagonal added mass is ~4e-3 and the
    # asymmetry (third-order terms the model drops, ∝ deflection²) stays below 2e-4. Resolving
    # it along the disk normal instead would leave an O(θ b) asymmetry of ~4e-3.
    flat = h.stability("seed-eq15", 0.0, drag_coefficient=0.0).mass
    np.testing.assert_allclose(flat, flat.T, atol=1e-15)
    pitched = h.stability("seed-eq15", 0.3, drag_coefficient=0.0).mass
    off_diagonal = np.abs(pitched - np.diag(np.diag(pitched))).max()
    assert off_diagonal > 3e-3
    assert np.abs(pitched - pitched.T).max() < 2e-4
