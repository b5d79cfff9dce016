"""The rigid-blade model: classical closed forms and the Ormiston-Hodges flap-lag results.

The rigid blade (v = xζ, w = xβ, root springs) runs through the same residual as the
elastic blade. Closed forms derived by hand (docs/theory.md, "Rigid-blade limits"):
- steady strip theory, θ = 0, no drag: flap s² + (γ/8)s + ω_β² = 0, so Re s = −γ/16 exactly;
- with drag: flap Re s = −(γ/16)(1 + cd0/a), lag Re s = −(γ/8)(cd0/a) (drag damping);
- Greenberg adds the apparent mass: (1/3)(1 + γπb/(6a)) β̈ in the flap equation;
- in vacuo with R̄ the root stiffness is the inverse of the blended compliance.
"""

import numpy as np
import pytest

import hingeless as h


def rigid(theta=0.0, **settings):
    base = dict(model="rigid", flap_frequency=1.15, lag_frequency=0.7)
    base.update(settings)
    return h.stability_at("seed-eq15", theta, **base)


def root(st, label):
    (r,) = [r for r in st.roots if r.label == label]
    return complex(r.real, r.imag)


@pytest.mark.parametrize("gamma", [2.0, 5.0, 10.0])
def test_flap_damping_is_gamma_over_eight(gamma):
    st = rigid(aero="steady", drag_coefficient=0.0, lock_number=gamma)
    s = root(st, "flap")
    assert s.real == pytest.approx(-gamma / 16, rel=1e-12)
    assert s.imag == pytest.approx(np.sqrt(1.15**2 - (gamma / 16) ** 2), rel=1e-12)
    assert root(st, "lag") == pytest.approx(0.7j, abs=1e-12)


def test_drag_damps_lag_and_adds_to_flap_damping():
    gamma, cd0, a = 5.0, 0.01, 2 * np.pi
    st = rigid(aero="steady")
    # The steady drag lag angle (ζ0 ≈ −0.002) couples flap and lag at second order
    # (relative 1e-5); the drag terms themselves are first order.
    assert root(st, "flap").real == pytest.approx(-gamma / 16 * (1 + cd0 / a), rel=2e-5)
    assert root(st, "lag").real == pytest.approx(-gamma / 8 * cd0 / a, rel=2e-5)
    assert -root(st, "lag").real < 0.01 * -root(st, "flap").real  # lightly damped lag


@pytest.mark.parametrize("lift_slope", [2 * np.pi, 5.7])
def test_greenberg_terms_of_the_rigid_blade(lift_slope):
    # Greenberg at θ = 0 for w = xβ: the plate spins about its span at ω₁ = β̇·0 + Ω·t = β
    # (the rotor's rotation seen along the flapped span), so
    #   circulatory lift (γ/6) x (−xβ̇ + bβ)           → damping γ/24, stiffness −γb/18;
    #   apparent mass (γ/6)(2π/a)(b/2)(−xβ̈ + (b/2)β̇) → mass (γ/6)(2π/a) b/6, damping
    #                                                    −(γ/6)(2π/a) b²/8.
    gamma, chord = 5.0, 0.07854
    st = rigid(drag_coefficient=0.0, lift_slope=lift_slope)
    b = chord / 2
    potential = gamma / 6 * 2 * np.pi / lift_slope
    mass = 1 / 3 + potential * b / 6
    damping = gamma / 24 - potential * b**2 / 8
    stiffness = 1.15**2 / 3 - gamma * b / 18
    expected = np.roots([mass, damping, stiffness])
    expected = expected[expected.imag > 0][0]
    assert root(st, "flap") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("coupling", [0.0, 0.4, 1.0])
@pytest.mark.parametrize("theta", [0.0, 0.3, np.pi / 2])
def test_in_vacuo_root_springs_with_structural_coupling(coupling, theta):
    flap, lag = 1.15, 0.7
    st = rigid(theta, lock_number=0.0, coupling=coupling)
    kb, kz = (flap**2 - 1) / 3, lag**2 / 3
    c, s = np.cos(theta), np.sin(theta)
    # (flapwise, chordwise) = rot @ (β, ζ): flapwise β cosθ − ζ sinθ (nose-up pitch)
    rot = np.array([[c, -s], [s, c]])
    hub = np.diag([1 / kb, 1 / kz])
    compliance = (1 - coupling) * hub + coupling * rot.T @ hub @ rot
    stiff = np.linalg.inv(compliance) + np.diag([1 / 3, 0.0])  # (β, ζ): centrifugal on β
    omega = np.sqrt(np.sort(np.linalg.eigvalsh(stiff * 3)))
    got = np.sort([r.imag for r in st.roots])
    np.testing.assert_allclose(got, omega, rtol=1e-12)


def test_full_coupling_swaps_stiffnesses_at_ninety_degrees():
    st = rigid(np.pi / 2, lock_number=0.0, coupling=1.0)
    # Flap now has the lag spring and vice versa: ω_β² = 1 + ω_ζ0², ω_ζ² = ω_β0² − 1.
    got = np.sort([r.imag for r in st.roots])
    np.testing.assert_allclose(got, np.sort([np.sqrt(1 + 0.49), np.sqrt(1.15**2 - 1)]),
                               rtol=1e-12)


GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(12)
GAUSS_X, GAUSS_W = 0.5 * (GAUSS_X + 1.0), 0.5 * GAUSS_W  # on [0, 1]; exact to degree 23


def hand_rigid_roots(theta, lag_frequency, coupling, flap_frequency=1.15, gamma=5.0,
                     cd0=0.01, a=2 * np.pi, sigma=0.1):
    """Roots of the rigid blade (steady strip theory, frozen inflow, β_pc = 0) from the
    second-order equations of theory.md §12 written out here, independently of the package.

    r = x(1 − (ζ² + β²)/2, ζ, β); U_T = x(1 − β²/2 + ζ̇), U_P = λ + x(β̇ + ζβ);
    F₃ = (γ/6)(U_T(U_Tθ − U_P) − (c_d0/a)U_TU_P), F₂ = −(γ/6)(U_P(U_Tθ − U_P) + (c_d0/a)U_T²);
    the follower load (F_x, F_y, F_z) = (−(F₂ζ + F₃β), F₂(1 − ζ²/2), F₃(1 − β²/2) − F₂ζβ);
    the inertia per I_b = 1/3: flap β̈ + β + 2βζ̇, lag ζ̈ − 2ββ̇ (the centrifugal lag terms
    cancel at β_pc = 0); the root springs (1 − R̄) hub + R̄ pitched compliance, inverted.
    λ is the momentum closed form of theory.md §8 at θ. The equilibrium by Newton, the
    linearization by complex step on Gauss–Legendre quadrature (exact: the integrands are
    polynomials in x), the roots of the 4×4 state matrix, one per conjugate pair."""
    sa = sigma * a
    lam = np.sign(theta) * sa / 16 * (np.sqrt(1 + 64 * abs(theta) / (3 * sa)) - 1)
    g, d = gamma / 6, cd0 / a
    kb, kz = (flap_frequency**2 - 1) / 3, lag_frequency**2 / 3
    c, s = np.cos(theta), np.sin(theta)
    rot = np.array([[c, -s], [s, c]])
    hub = np.diag([1 / kb, 1 / kz])
    springs = np.linalg.inv((1 - coupling) * hub + coupling * rot.T @ hub @ rot)
    x, w = GAUSS_X, GAUSS_W

    def residual(z):
        beta, zeta, beta_d, zeta_d, beta_dd, zeta_dd = z
        ut = x * (1 - 0.5 * beta**2 + zeta_d)
        up = lam + x * (beta_d + zeta * beta)
        f3 = g * (ut * (ut * theta - up) - d * ut * up)
        f2 = -g * (up * (ut * theta - up) + d * ut * ut)
        fx = -(f2 * zeta + f3 * beta)
        fy = f2 * (1 - 0.5 * zeta**2)
        fz = f3 * (1 - 0.5 * beta**2) - f2 * zeta * beta
        q_flap = np.sum(w * x * (fz - beta * fx))
        q_lag = np.sum(w * x * (fy - zeta * fx))
        moment = springs @ np.array([beta, zeta])
        return np.array([(beta_dd + beta + 2 * beta * zeta_d) / 3 + moment[0] - q_flap,
                         (zeta_dd - 2 * beta * beta_d) / 3 + moment[1] - q_lag])

    h_step = 1e-30

    def jacobian(z):
        z = np.asarray(z, dtype=complex)
        return np.array([residual(z + 1j * h_step * e).imag / h_step for e in np.eye(6)]).T

    z0 = np.zeros(6, dtype=complex)
    for _ in range(30):  # Newton on (β, ζ) with the complex-step Jacobian
        step = np.linalg.solve(jacobian(z0)[:, :2], residual(z0).real)
        z0[:2] -= step
        if np.max(np.abs(step)) < 1e-15:
            break
    assert np.max(np.abs(residual(z0).real)) < 1e-15
    jac = jacobian(z0)
    K, C, M = jac[:, :2], jac[:, 2:4], jac[:, 4:]
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    values = np.linalg.eigvals(A)
    return values[values.imag >= 0]


def _nearest_pairs(values, targets):
    """The package's root nearest each target (an assignment, never an ordering)."""
    from scipy.optimize import linear_sum_assignment

    values, targets = np.asarray(values), np.asarray(targets)
    rows, cols = linear_sum_assignment(np.abs(targets[:, None] - values[None, :]))
    return values[cols[np.argsort(rows)]]


def _check_against_hand(st, theta, lag_frequency, coupling):
    """The package's two roots equal the hand-written model's, to 1e-10 of their size (the
    package's Newton tolerance on the equilibrium; measured 6e-15); return the latter."""
    expected = hand_rigid_roots(theta, lag_frequency, coupling)
    ours = _nearest_pairs(st.eigenvalues, expected)
    np.testing.assert_allclose(ours, expected, rtol=0, atol=1e-10 * np.max(np.abs(expected)))
    return expected


@pytest.mark.parametrize("lag_frequency", [1.15, 1.25])
def test_flap_lag_instability_near_equal_frequencies(lag_frequency):
    # Ormiston & Hodges (1972): without structural coupling (R̄ = 0) the rigid hingeless
    # blade has a flap-lag instability at high pitch when the lag frequency is near the
    # flap frequency; full coupling (R̄ = 1) removes it. The roots against the hand-written
    # second-order equations (hand_rigid_roots), whose least stable root is the reference:
    # σ = +0.00366 (ω_ζ = 1.15), +0.00414 (1.25) per rev uncoupled (the lag root);
    # −0.08995, −0.06461 coupled.
    expected_real = {1.15: (0.00366, -0.08995), 1.25: (0.00414, -0.06461)}[lag_frequency]
    for coupling, reference in zip((0.0, 1.0), expected_real):
        st = rigid(0.4, lag_frequency=lag_frequency, coupling=coupling, aero="steady")
        hand = _check_against_hand(st, 0.4, lag_frequency, coupling)
        assert st.least_stable.real == pytest.approx(np.max(hand.real), abs=1e-9)
        assert st.least_stable.real == pytest.approx(reference, abs=1e-5)


@pytest.mark.parametrize("lag_frequency", [0.6, 1.8])
def test_flap_lag_stable_away_from_the_band(lag_frequency):
    for theta in (0.1, 0.4):
        st = rigid(theta, lag_frequency=lag_frequency, coupling=0.0, aero="steady")
        hand = _check_against_hand(st, theta, lag_frequency, 0.0)
        assert np.max(hand.real) < 0 and st.least_stable.real < 0


def test_low_pitch_is_stable_for_all_lag_frequencies():
    for lag in np.arange(0.5, 1.81, 0.1):
        st = rigid(0.05, lag_frequency=lag, coupling=0.0, aero="steady")
        hand = _check_against_hand(st, 0.05, lag, 0.0)
        assert np.max(hand.real) < 0 and st.least_stable.real < 0


def test_rigid_defaults_to_the_elastic_blade_frequencies():
    st = h.stability_at("seed-eq15", 0.0, model="rigid", vacuum=True)
    elastic = h.stability_at("seed-eq15", 0.0, vacuum=True)
    for label in ("flap", "lag"):
        first = min(r.imag for r in elastic.roots if r.label == label)
        assert root(st, label).imag == pytest.approx(first, rel=1e-12)


def test_flap_frequency_below_one_is_rejected():
    with pytest.raises(h.ParameterError, match="flap_frequency"):
        rigid(flap_frequency=0.9)


@pytest.mark.parametrize("lag_bits, flap_bits", [(1.1499999999999995, 1.1499999999999997),
                                                 (1.1499999999999997, 1.1499999999999995),
                                                 (1.15, 1.15)])
def test_a_double_root_lists_lag_before_flap_whatever_its_last_bits(lag_bits, flap_bits):
    # Equal flap and lag frequencies, in vacuo: a double root at 1.15/rev whose two members
    # eig returns with last bits (and order) that the machine's BLAS decides. Both the
    # root order and the frequency order (the frequencies command) put lag first.
    import dataclasses

    st = rigid(lag_frequency=1.15, vacuum=True)
    assert sorted(r.label for r in st.roots) == ["flap", "lag"]
    assert [r.label for r in st.roots] == ["lag", "flap"]
    assert [r.imag for r in st.roots] == pytest.approx([1.15, 1.15], rel=1e-15)
    bits = {"lag": lag_bits, "flap": flap_bits}
    for roots in (st.roots, st.roots[::-1]):
        other = dataclasses.replace(st, roots=tuple(dataclasses.replace(r, imag=bits[r.label])
                                                    for r in roots))
        assert [r.label for r in other.by_frequency()] == ["lag", "flap"]
    assert [r.label for r in h.frequencies(h.load_case("seed-eq15").replace(
        model="rigid", flap_frequency=1.15, lag_frequency=1.15), vacuum=True)] == ["lag", "flap"]
