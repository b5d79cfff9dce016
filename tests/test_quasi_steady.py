"""Quasi-steady pitch-rate terms and the two structural-coupling models (issue 11).

References (derived by hand in docs/theory.md §5 and §7.4, restated in each test):
- quasi-steady thin-airfoil theory (C(k) = 1, elastic axis at the quarter chord) has the
  quarter-chord pitch damping M_φ = −(γ/6)(2π/a)(b²/2) x φ̇ on the undeformed blade, so the
  torsion block of C is (γ/6)(2π/a)(b²/2) ∫ x Θ_i Θ_j dx with Θ_j = √2 sin(γ_j x);
- the rigid blade (w = xβ) spins about its flapped span at ω₁ = β, so the quasi-steady
  three-quarter-chord lift (γ/6) x (−xβ̇ + bβ) gives flap damping γ/24 and stiffness
  ω_β²/3 − γb/18, with no apparent mass;
- coupling_model "axes" puts the bending principal axes at R̄θ + φ, "compliance" blends the
  compliance (1 − R̄) D(0)⁻¹ + R̄ D(θ + φ)⁻¹; they coincide at R̄ = 1.
"""

import numpy as np
import pytest

import hingeless as h
from hingeless.errors import ParameterError
from hingeless.model.parameters import BUILTIN_CASES, Options

GAMMA, CHORD, SLOPE = 5.0, 0.07854, 2 * np.pi
B = CHORD / 2


def torsion_damping_integral(i, j):
    """∫₀¹ x · 2 sin(γ_i x) sin(γ_j x) dx, γ_k = π(k − ½), in closed form.

    2 sin a sin b = cos(a − b) − cos(a + b) and ∫₀¹ x cos(kx) dx = (cos k − 1)/k² + sin k/k
    (k ≠ 0), ½ for k = 0.
    """
    gi, gj = np.pi * (i - 0.5), np.pi * (j - 0.5)

    def x_cos(k):
        return 0.5 if k == 0 else (np.cos(k) - 1) / k**2 + np.sin(k) / k

    return x_cos(gi - gj) - x_cos(gi + gj)


@pytest.mark.parametrize("name", sorted(BUILTIN_CASES))
def test_every_root_is_stable_at_zero_pitch_with_quasi_steady_aerodynamics(name):
    # All built-in cases, the preconed seed-fig2 (β_pc = 0.05) included: the least damped
    # root is the highest lag mode (about 95/rev, σ ≈ −6.7e-4/rev, drag damping), and no
    # torsion root is unstable (the pitch damping, about −0.22 to −0.28/rev on them).
    # A regression check of the package's own roots (bounds, not values): no independent
    # value exists for the N = 6 blades; the pitch damping's value is guarded by
    # test_pitch_damping_equals_its_closed_form and test_reference_air.
    st = h.stability_at(name, 0.0, aero="quasi-steady")
    assert st.stable and st.least_stable.real < -5e-4
    torsion = [r.real for r in st.roots if r.label == "torsion"]
    assert max(torsion) < -0.1


def test_the_steady_model_has_unstable_torsion_roots_at_zero_pitch():
    # Without the pitch damping the torsion roots have no aerodynamic damping: the reason for
    # the quasi-steady pitch-rate terms. Four torsion roots at 11-25/rev are weakly unstable.
    # A regression check (signs only): the growth rates (≤ 2e-4/rev) have no independent
    # value; the absence of pitch damping is guarded by test_steady_model_has_no_pitch_damping.
    st = h.stability_at("seed-eq15", 0.0, aero="steady")
    unstable = [r for r in st.roots if r.real > 0]
    assert len(unstable) >= 3
    assert all(r.label == "torsion" and r.imag > 10 for r in unstable)


@pytest.mark.parametrize("aero", ["quasi-steady", "greenberg"])
def test_pitch_damping_equals_its_closed_form(aero):
    # θ = 0, no drag, no precone: the equilibrium is the undeformed blade (no load at all), so
    # the torsion-torsion block of C is exactly the pitch damping of the quarter chord.
    st = h.stability_at("seed-eq15", 0.0, aero=aero, drag_coefficient=0.0, modes=4)
    assert np.max(np.abs(st.equilibrium.coordinates)) < 1e-14
    n = 4
    torsion = slice(2 * n, 3 * n)
    factor = GAMMA / 6 * (2 * np.pi / SLOPE) * B**2 / 2
    expected = np.array([[factor * torsion_damping_integral(i, j) for j in range(1, n + 1)]
                         for i in range(1, n + 1)])
    np.testing.assert_allclose(st.damping[torsion, torsion], expected, rtol=1e-12, atol=1e-17)
    # first diagonal entry (γ/6)(b²/2)(1/2 + 2/π²) = 9.05e-4 for the seed's blade
    assert st.damping[2 * n, 2 * n] == pytest.approx(factor * (0.5 + 2 / np.pi**2), rel=1e-12)


def test_steady_model_has_no_pitch_damping():
    st = h.stability_at("seed-eq15", 0.0, aero="steady", drag_coefficient=0.0, modes=4)
    torsion = slice(8, 12)
    assert np.max(np.abs(st.damping[torsion, torsion])) < 1e-16


def test_rigid_blade_quasi_steady_flap_root_has_spin_lift_and_no_apparent_mass():
    flap, lag = 1.15, 0.7
    st = h.stability_at("seed-eq15", 0.0, model="rigid", flap_frequency=flap, lag_frequency=lag,
                     aero="quasi-steady", drag_coefficient=0.0)
    mass, damping, stiffness = 1 / 3, GAMMA / 24, flap**2 / 3 - GAMMA * B / 18
    expected = (-damping + 1j * np.sqrt(4 * mass * stiffness - damping**2)) / (2 * mass)
    (root,) = [r for r in st.roots if r.label == "flap"]
    assert complex(root.real, root.imag) == pytest.approx(expected, rel=1e-12)


# --------------------------------------------------------------------------- coupling models


@pytest.mark.parametrize("aero", ["greenberg", "quasi-steady"])
def test_coupling_models_are_identical_at_full_coupling(aero):
    a = h.stability_at("seed-eq15", 0.25, aero=aero, precone=0.05, coupling_model="axes")
    b = h.stability_at("seed-eq15", 0.25, aero=aero, precone=0.05, coupling_model="compliance")
    np.testing.assert_array_equal(a.equilibrium.coordinates, b.equilibrium.coordinates)
    for m_a, m_b in ((a.mass, b.mass), (a.damping, b.damping), (a.stiffness, b.stiffness)):
        np.testing.assert_allclose(m_a, m_b, rtol=0, atol=1e-15 * np.max(np.abs(m_b)))


def _flap_lag_block(st, n):
    return st.stiffness[:n, n:2 * n]


def test_without_coupling_only_the_axes_model_couples_flap_and_lag_through_twist():
    # In vacuo, no precone: the equilibrium has no bending, only the elastic twist φ(x) that
    # the propeller moment makes. With R̄ = 0, "compliance" keeps the bending stiffness in hub
    # axes (no flap-lag stiffness coupling at all), while "axes" turns the principal axes by
    # φ: K_vw = (Λ2 − Λ1) ∫ sin φ cos φ ψ_i″ψ_j″ dx ≠ 0.
    n = 3
    compliance = h.stability_at("seed-eq15", 0.3, vacuum=True, coupling=0.0,
                             coupling_model="compliance", modes=n)
    axes = h.stability_at("seed-eq15", 0.3, vacuum=True, coupling=0.0, coupling_model="axes",
                       modes=n)
    q = axes.equilibrium.coordinates
    assert np.max(np.abs(q[:2 * n])) < 1e-14  # no bending
    assert np.max(np.abs(_flap_lag_block(compliance, n))) == 0.0
    # the axes model's flap-lag stiffness, by quadrature of the closed form above
    x, w = np.polynomial.legendre.leggauss(80)
    x, w = 0.5 * (x + 1), 0.5 * w
    gammas = np.pi * (np.arange(1, n + 1) - 0.5)
    phi = (np.sqrt(2) * np.sin(np.outer(x, gammas))) @ q[2 * n:]
    curvature = np.array([_cantilever_curvature(j, x) for j in range(1, n + 1)]).T
    weight = (0.1 - 0.0105) * np.sin(phi) * np.cos(phi) * w
    expected = curvature.T @ (curvature * weight[:, None])
    np.testing.assert_allclose(_flap_lag_block(axes, n), expected, rtol=1e-9, atol=1e-14)
    assert np.max(np.abs(expected)) > 1e-4


def _cantilever_curvature(j, x):
    """ψ_j″ of the normalized cantilever shape, from the textbook formula (j ≤ 3)."""
    beta = [1.8751040687, 4.6940911330, 7.8547574382][j - 1]
    alpha = (np.cosh(beta) + np.cos(beta)) / (np.sinh(beta) + np.sin(beta))
    bx = beta * x
    return beta**2 * (np.cosh(bx) + np.cos(bx) - alpha * (np.sinh(bx) + np.sin(bx)))


def test_axes_model_without_coupling_ignores_the_collective():
    # Torsion rigid, in vacuo, R̄ = 0: the axes stay at R̄θ + φ = 0 whatever θ, so the
    # frequencies at θ = 0.4 equal those at θ = 0 (and the stiffness matrices are equal).
    a = h.stability_at("seed-eq15", 0.4, vacuum=True, coupling=0.0, torsion="rigid",
                    coupling_model="axes", modes=4)
    b = h.stability_at("seed-eq15", 0.0, vacuum=True, coupling=0.0, torsion="rigid",
                    coupling_model="axes", modes=4)
    np.testing.assert_allclose(a.stiffness, b.stiffness, rtol=0, atol=1e-14)


def test_axes_model_at_half_coupling_turns_the_axes_by_half_the_pitch():
    # Torsion rigid, in vacuo: "axes" at R̄ = 0.5, θ = 0.6 is the fully coupled blade at
    # θ = 0.3 (the axes angle R̄θ is all that the bending sees).
    half = h.stability_at("seed-eq15", 0.6, vacuum=True, coupling=0.5, torsion="rigid",
                       coupling_model="axes", modes=4)
    full = h.stability_at("seed-eq15", 0.3, vacuum=True, coupling=1.0, torsion="rigid", modes=4)
    np.testing.assert_allclose(half.stiffness, full.stiffness, rtol=0,
                               atol=1e-13 * np.max(np.abs(full.stiffness)))


def test_rigid_model_rejects_the_axes_coupling_model():
    with pytest.raises(ParameterError, match="coupling_model must be 'compliance' for the rigid"):
        Options(model="rigid", coupling_model="axes")
    assert Options(model="rigid", coupling_model="compliance").resolved_coupling_model == \
        "compliance"
    with pytest.raises(ParameterError, match="coupling_model must be one of 'axes', 'compliance'"):
        Options(coupling_model="series")
