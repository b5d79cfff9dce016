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
from reference import WRIGHT_FLAP, torsion_frequencies_fd

import hingeless as h


def nontorsion_roots(st, count=4):
    roots = sorted((r for r in st.roots if r.label != "torsion"), key=lambda r: r.imag)
    return np.array([complex(r.real, r.imag) for r in roots[:count]])


@pytest.mark.parametrize("kappa,tol", [(1e2, 1e-5), (1e4, 1e-7)])
def test_infinite_torsional_stiffness_is_the_torsion_rigid_blade(kappa, tol):
    soft = h.stability_at("seed-eq15", 0.25, kappa=kappa, precone=0.05)
    rigid = h.stability_at("seed-eq15", 0.25, torsion="rigid", precone=0.05)
    np.testing.assert_allclose(nontorsion_roots(soft), nontorsion_roots(rigid), atol=tol)
    assert soft.equilibrium.tip_flap == pytest.approx(rigid.equilibrium.tip_flap, abs=tol)
    assert abs(soft.equilibrium.tip_twist) < 100 * tol


def test_error_of_the_torsion_rigid_limit_falls_like_one_over_kappa():
    ref = nontorsion_roots(h.stability_at("seed-eq15", 0.25, torsion="rigid"))
    errors = [np.abs(nontorsion_roots(h.stability_at("seed-eq15", 0.25, kappa=k)) - ref).max()
              for k in (1e2, 1e3)]
    assert errors[0] / errors[1] == pytest.approx(10, rel=0.05)


def test_no_structural_coupling_means_frequencies_independent_of_pitch():
    """R̄ = 0 (coupling_model "compliance") with elastic torsion, in vacuo, β_pc = 0.05.

    θ enters through the propeller moment, which twists the blade (|φ_tip| > 0.05 at
    θ = 0.4), and through ϑ = θ + φ in the bending energy. With R̄ = 0 neither may reach the
    bending modes (D_eff = D(0), ∂U_b/∂ϑ = 0): bending frequencies at θ = 0.4 and π/2 equal
    those at θ = 0 to 1e-12. At θ = π/2 the propeller moment vanishes (φ₀ = 0) and its
    stiffness μ²p c_p² cos 2θ changes sign: the torsion frequencies equal the finite-volume
    solution (tests/reference.py) with the propeller term −μ²p c_p² and the tension–torsion
    coefficient (k_A/k_m)² c_p², to 2e-6 (N = 12, as in test_structure).
    """
    precone = 0.05
    cp2 = np.cos(precone) ** 2
    runs = {theta: h.stability_at("seed-eq15", theta, vacuum=True, coupling=0.0, modes=12,
                               precone=precone, coupling_model="compliance")
            for theta in (0.0, 0.4, np.pi / 2)}
    assert abs(runs[0.4].equilibrium.tip_twist) > 0.05
    bending = {theta: sorted(r.imag for r in st.roots if r.label != "torsion")[:6]
               for theta, st in runs.items()}
    for theta in (0.4, np.pi / 2):
        np.testing.assert_allclose(bending[theta], bending[0.0], rtol=1e-12)
    mu2 = 0.025**2
    torsion = sorted(r.imag for r in runs[np.pi / 2].roots if r.label == "torsion")[:3]
    ref = torsion_frequencies_fd(0.001, mu2, 1.5 * cp2, -mu2 * cp2)
    np.testing.assert_allclose(torsion, ref, rtol=2e-6)
    assert torsion[0] < 0.9 * sorted(r.imag for r in runs[0.0].roots
                                     if r.label == "torsion")[0]


@pytest.mark.parametrize("coupling,lam_flap,lam_lag", [(1.0, 1 / 144, 1 / 100),
                                                      (0.5, 1 / 160, 1 / 40)])
def test_structural_coupling_at_ninety_degrees(coupling, lam_flap, lam_lag):
    """At θ = 90° the principal axes have turned a quarter: in the pitched part the blade's
    flap direction has the lag stiffness and vice versa. Springs in series (compliances
    add, theory.md §5): flap compliance (1 − R̄)/Λ1 + R̄/Λ2, lag (1 − R̄)/Λ2 + R̄/Λ1.

    The blades are chosen so that these come out as table entries of Wright et al.:
    R̄ = 1, Λ1 = 1/144, Λ2 = 1/100 gives flap 1/100 (ν = 10) and lag 1/144 (ν = 12);
    R̄ = 0.5, Λ1 = 1/160, Λ2 = 1/40 gives 0.5·160 + 0.5·40 = 100 for both (ν = 10; a
    blend of stiffnesses instead of compliances would give ν = 8.9). Flap frequencies
    against the table, lag through ω_lag² = ω_flap² − 1 of its ν; to 2e-5 (N = 16, the
    Rayleigh-Ritz error of test_full_coupling_at_ninety_degrees_matches_wright).
    """
    nu_flap, nu_lag = {1.0: (10, 12), 0.5: (10, 10)}[coupling]
    st = h.stability_at("seed-eq15", np.pi / 2, vacuum=True, lambda_flap=lam_flap,
                     lambda_lag=lam_lag, coupling=coupling, torsion="rigid", modes=16,
                     coupling_model="compliance")
    flap = np.array(sorted(r.imag for r in st.roots if r.dominant == "flap")[:3])
    lag = np.array(sorted(r.imag for r in st.roots if r.dominant == "lag")[:3])
    np.testing.assert_allclose(flap * nu_flap, WRIGHT_FLAP[nu_flap], rtol=2e-5)
    lag_ref = np.sqrt((np.array(WRIGHT_FLAP[nu_lag]) / nu_lag) ** 2 - 1)
    np.testing.assert_allclose(lag, lag_ref, rtol=2e-5)


def test_full_coupling_at_ninety_degrees_matches_wright():
    nu = 8.0
    st = h.stability_at("seed-eq15", np.pi / 2, vacuum=True, lambda_flap=1.0,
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
    from hingeless.model.equations import COMPLEX_STEP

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
    flat = h.stability_at("seed-eq15", 0.0, drag_coefficient=0.0).mass
    np.testing.assert_allclose(flat, flat.T, atol=1e-15)
    pitched = h.stability_at("seed-eq15", 0.3, drag_coefficient=0.0).mass
    off_diagonal = np.abs(pitched - np.diag(np.diag(pitched))).max()
    assert off_diagonal > 3e-3
    assert np.abs(pitched - pitched.T).max() < 2e-4
