"""Chordwise offsets: the centre of mass and the aerodynamic centre ahead of the elastic
axis (issue 8 item 2; docs/theory.md §16.4–16.5).

References: closed forms in limits, with every modal integral computed independently here
by adaptive quadrature of the textbook cantilever shape cosh βx − cos βx − α(sinh βx − sin βx)
and of √2 sin γx — the two-mode flap–torsion system in vacuo at θ = 0 (inertial coupling
m x_I ∫ψϑ, centrifugal coupling m x_I ∫xψ′ϑ), the aerodynamic stiffness and damping of the
lift acting x_A ahead of the elastic axis with the three-quarter-chord point moving with it;
the potential and gyroscopic structure of the in-vacuo equations; zero offsets → today.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options, load_case

from test_nonuniform import tapered_sections, uniform_sections

BETA1 = 1.875104068711961
GAMMA1 = math.pi / 2


def bending(x, beta=BETA1):
    alpha = (math.sinh(beta) - math.sin(beta)) / (math.cosh(beta) + math.cos(beta))
    return (math.cosh(beta * x) - math.cos(beta * x)
            - alpha * (math.sinh(beta * x) - math.sin(beta * x)))


def bending_slope(x, beta=BETA1):
    alpha = (math.sinh(beta) - math.sin(beta)) / (math.cosh(beta) + math.cos(beta))
    return beta * (math.sinh(beta * x) + math.sin(beta * x)
                   - alpha * (math.cosh(beta * x) - math.cos(beta * x)))


def torsion(x, gamma=GAMMA1):
    return math.sqrt(2.0) * math.sin(gamma * x)


def quad(f):
    return scipy.integrate.quad(f, 0.0, 1.0, epsabs=1e-14, epsrel=1e-13, limit=200)[0]


NORM = math.sqrt(quad(lambda x: bending(x) ** 2))  # ∫ψ² = 1 after division


def offset_sections(cg=0.0, aero=0.0, base=None):
    base = uniform_sections() if base is None else base
    n = len(base.r)
    return dataclasses.replace(base, cg_offset=(cg,) * n, aero_offset=(aero,) * n)


def test_zero_offsets_are_today():
    blade = Blade(precone=0.05, sections=uniform_sections())
    with_zeros = dataclasses.replace(blade, sections=offset_sections(0.0, 0.0))
    a = BladeEquations(blade, Options(modes=3))
    b = BladeEquations(with_zeros, Options(modes=3))
    q = 0.02 * np.random.default_rng(5).normal(size=a.size)
    la, lb = a.linearization(q[None], 0.2, 0.05), b.linearization(q[None], 0.2, 0.05)
    for name in ("residual", "stiffness", "damping", "mass"):
        np.testing.assert_array_equal(getattr(lb, name), getattr(la, name), err_msg=name)


def test_two_mode_flap_torsion_in_vacuo_closed_form():
    # N = 1, θ = 0, no precone, in vacuo: lag decouples and (W1, Φ1) obey
    #   [1, x_I J; x_I J, μ²] s² + [Λ1β⁴ + S_w, x_I P; x_I P, κγ² + μ²((k_A/k_m)² S_φ + p)] = 0
    # with J = ∫ψϑ, P = ∫xψ′ϑ, S_w = ∫(1−x²)/2 ψ′², S_φ = ∫(1−x²)/2 ϑ′², p = 1 − 2k_m1².
    xi = 0.004
    k1 = 0.3  # k_m1/k_m
    table = dataclasses.replace(offset_sections(cg=xi), mass_radius_flap=(k1, k1),
                                mass_radius_lag=(math.sqrt(1 - k1**2),) * 2)
    blade = Blade(lock_number=0.0, sections=table)
    eqs = BladeEquations(blade, Options(modes=1))
    mass, damping, stiffness = eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)
    J = quad(lambda x: bending(x) * torsion(x)) / NORM
    P = quad(lambda x: x * bending_slope(x) * torsion(x)) / NORM
    S_w = quad(lambda x: 0.5 * (1 - x * x) * bending_slope(x) ** 2) / NORM**2
    S_phi = quad(lambda x: 0.5 * (1 - x * x) * 2 * GAMMA1**2 * math.cos(GAMMA1 * x) ** 2)
    mu2 = blade.gyration_radius**2
    M = np.array([[1.0, xi * J], [xi * J, mu2]])
    K = np.array([[blade.lambda_flap * BETA1**4 + S_w, xi * P],
                  [xi * P, blade.kappa * GAMMA1**2
                   + mu2 * (blade.trapeze_ratio * S_phi + (1 - 2 * k1**2))]])
    flap_torsion = [1, 2]  # V1, W1, PHI1
    np.testing.assert_allclose(mass[np.ix_(flap_torsion, flap_torsion)], M, rtol=1e-12,
                               atol=1e-16)
    np.testing.assert_allclose(stiffness[np.ix_(flap_torsion, flap_torsion)], K, rtol=1e-10)
    assert mass[0, 2] == 0.0 and abs(stiffness[0, 2]) < 1e-16
    ours = np.sort(np.sqrt(scipy.linalg.eigvals(stiffness, mass).real))
    lag = math.sqrt(stiffness[0, 0] / mass[0, 0])
    theirs = np.sort(np.append(np.sqrt(scipy.linalg.eigvals(K, M).real), lag))
    np.testing.assert_allclose(ours, theirs, rtol=1e-10)
    # The coupling spreads the two: flap lower, torsion higher than uncoupled.
    coupled = np.sort(np.sqrt(scipy.linalg.eigvals(K, M).real))
    uncoupled = np.sqrt(np.diag(K) / np.diag(M))
    assert coupled[0] < uncoupled[0] and coupled[1] > uncoupled[1]


@pytest.mark.parametrize("precone", [0.0, 0.06])
def test_offset_in_vacuo_is_potential_and_gyroscopic(precone):
    # About the undeformed state at θ = 0.3 (not an equilibrium) every kept term is the
    # exact linearization: K symmetric, C skew, M symmetric; without precone also at a
    # deflected state (the dropped terms are O(β_pc x_I ε²)).
    blade = Blade(lock_number=0.0, precone=precone,
                  sections=offset_sections(cg=0.01, base=tapered_sections()),
                  root_cutout=0.1)
    eqs = BladeEquations(blade, Options(modes=4))
    states = [np.zeros(eqs.size)]
    if precone == 0.0:
        states.append(0.01 * np.random.default_rng(2).normal(size=eqs.size))
    for q in states:
        mass, damping, stiffness = eqs.linearize(q, 0.3, 0.0)
        assert np.max(np.abs(stiffness - stiffness.T)) < 1e-13 * np.max(np.abs(stiffness))
        assert np.max(np.abs(damping + damping.T)) < 1e-13 * np.max(np.abs(damping))
        np.testing.assert_allclose(mass, mass.T, atol=1e-16)
        assert np.max(np.abs(damping)) > 0.1  # the offset's Coriolis terms are there


def _aero_difference(aero, xa, theta=0.0, inflow=0.0):
    """K and C of the undeformed blade at θ, λ (default 0) with x_A minus those without."""
    big = dict(lambda_flap=1.0, lambda_lag=1.0, kappa=0.01, drag_coefficient=0.0)
    out = []
    for offset in (0.0, xa):
        blade = Blade(**big, sections=offset_sections(aero=offset))
        eqs = BladeEquations(blade, Options(modes=3, aero=aero))
        _, damping, stiffness = eqs.linearize(np.zeros(eqs.size), theta, inflow)
        out.append((stiffness, damping))
    return out[1][0] - out[0][0], out[1][1] - out[0][1], eqs, blade


def test_lift_ahead_of_the_elastic_axis_closed_form():
    # Steady strip theory, undeformed, θ = λ = 0: the lift (γ/6)x²φ acts x_A ahead, so the
    # torsion stiffness drops by x_A(γ/6)∫x²ϑ_iϑ_j; and the a.c.'s normal velocity x_A w′
    # adds the flap stiffness (γ/6)x_A∫xψ_iψ_j′ (lift of the a.c.'s incidence −x_A w′/x).
    xa = 0.006
    dK, dC, eqs, blade = _aero_difference("steady", xa)
    g = blade.lock_number / 6
    gammas = math.pi * (np.arange(1, 4) - 0.5)
    expected = np.array([[quad(lambda x: x * x * 2 * math.sin(a * x) * math.sin(b * x))
                          for b in gammas] for a in gammas])
    nb = eqs.nb
    np.testing.assert_allclose(dK[2 * nb:, 2 * nb:], -xa * g * expected, rtol=1e-10,
                               atol=1e-15)
    shapes = eqs.basis
    flap_expected = g * xa * (shapes.shape * (shapes.x * shapes.weights)) @ shapes.slope.T
    np.testing.assert_allclose(dK[nb:2 * nb, nb:2 * nb], flap_expected, rtol=1e-10,
                               atol=1e-15)
    first = quad(lambda x: x * bending(x) * bending_slope(x)) / NORM**2
    assert dK[nb, nb] == pytest.approx(g * xa * first, rel=1e-9)
    # One torsion mode and stiff bending: divergence at x_A = K_φφ/((γ/6)∫x²ϑ₁²).
    k_phi = eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)[2][2 * nb, 2 * nb] + xa * g * \
        expected[0, 0]
    assert k_phi / (g * expected[0, 0]) == pytest.approx(
        (blade.kappa * GAMMA1**2 + blade.gyration_radius**2
         * (blade.trapeze_ratio * quad(lambda x: (1 - x * x) * GAMMA1**2
                                       * math.cos(GAMMA1 * x) ** 2) + 1.0))
        / (g * (1 / 3 + 2 / math.pi**2)), rel=1e-9)


@pytest.mark.parametrize("theta, lam", [(0.3, 0.08), (0.5, 0.1)])
def test_lift_ahead_of_the_elastic_axis_at_pitch(theta, lam):
    """Steady strip theory, undeformed, β_pc = 0, at θ > 0 and λ > 0 (the linearization at
    q = 0, not an equilibrium): the normal force F₃ − θ₁F₂ acts x_A ahead of the elastic
    axis, with F₃ = (γ/6)U_T(U_Tθ₁ − U_P), F₂ = −(γ/6)U_P(U_Tθ₁ − U_P), U_T = x and
    U_P = λ + x_A c_p w′ (the a.c.'s normal velocity). Its moment is
    M = x_A(γ/6)(U_Tθ₁ − U_P)(U_T + θ₁U_P), so
    ∂M/∂φ = x_A(γ/6)(x² + 2θλx − λ²) and ∂M/∂w′ = −x_A²(γ/6)(x(1 − θ²) + 2θλ):
    the torsion row's stiffness changes by −∫∂M/∂φ ϑ_iϑ_j and −∫∂M/∂w′ ϑ_iψ_j′ (ψ′ of
    the package's modes, checked in test_modes; ϑ = √2 sin γx by quad). At θ = λ = 0 this is
    the test above; here the θ₁F₂ share and the λ terms are 5 % and 11 % of the φ block (a
    wrong sign of θ₁F₂ changes it by 4θλx − 2λ²). Tolerance 1e-10 (quad and rounding)."""
    xa = 0.006
    dK, _, eqs, blade = _aero_difference("steady", xa, theta, lam)
    g = blade.lock_number / 6
    gammas = math.pi * (np.arange(1, 4) - 0.5)
    torsion_block = np.array([[quad(lambda x: (x * x + 2 * theta * lam * x - lam * lam)
                                    * 2 * math.sin(a * x) * math.sin(b * x))
                               for b in gammas] for a in gammas])
    nb = eqs.nb
    np.testing.assert_allclose(dK[2 * nb:, 2 * nb:], -xa * g * torsion_block, rtol=1e-10,
                               atol=1e-15)
    shapes = eqs.basis
    slope_weight = (-xa * xa * g) * (shapes.x * (1 - theta**2) + 2 * theta * lam) \
        * shapes.weights
    expected = -(shapes.twist * slope_weight) @ shapes.slope.T
    np.testing.assert_allclose(dK[2 * nb:, nb:2 * nb], expected, rtol=1e-10,
                               atol=1e-12 * np.max(np.abs(expected)))
    plain = -xa * g * np.array([[quad(lambda x: x * x * 2 * math.sin(a * x) * math.sin(b * x))
                                 for b in gammas] for a in gammas])
    share = np.max(np.abs(-xa * g * torsion_block - plain)) / np.max(np.abs(plain))
    assert share > 0.04  # 5.1 % and 11 %: the terms that vanish at θ = λ = 0


def test_apparent_mass_of_the_lift_ahead_of_the_elastic_axis():
    """Greenberg, undeformed, θ = λ = 0, β_pc = 0: the a.c., x_A ahead, accelerates normally
    by x_A ω̇₁ = x_A φ̈, so the pivot's normal acceleration in L_NC and in the quarter-chord
    moment loses x_A φ̈. With P = (γ/6)(2π/a): L_NC = P(b/2)[−x_Aφ̈ + (b/2)φ̈ + …] acting
    x_A ahead, and M_G = −P(b²/4)[−x_Aφ̈ + (3/4)bφ̈ + …], so the x_A part of ∂M/∂φ̈ is
    P[x_Ab²/4 + x_A(b/2)(b/2 − x_A)] = P x_A b(b − x_A)/2: the torsion mass block changes
    by −P x_A b(b − x_A)/2 ∫ϑ_iϑ_j = −P x_A b(b − x_A)/2 δ_ij (chord uniform, ∫ϑ_iϑ_j = δ_ij).
    Tolerance 1e-10 of the change (rounding). A wrong sign of x_A ω̇₁ gives P x_A²b/2
    instead, 18 % of it here (b = 0.0393)."""
    xa = 0.006
    big = dict(lambda_flap=1.0, lambda_lag=1.0, kappa=0.01, drag_coefficient=0.0)
    masses = []
    for offset in (0.0, xa):
        blade = Blade(**big, sections=offset_sections(aero=offset))
        eqs = BladeEquations(blade, Options(modes=3, aero="greenberg"))
        masses.append(eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)[0])
    nb = eqs.nb
    dM = (masses[1] - masses[0])[2 * nb:, 2 * nb:]
    p = blade.lock_number / 6 * 2 * math.pi / blade.lift_slope
    b = blade.chord / 2
    expected = -p * xa * b * (b - xa) / 2 * np.eye(3)
    np.testing.assert_allclose(dM, expected, rtol=0, atol=1e-10 * abs(expected[0, 0]))


def test_three_quarter_chord_moves_with_the_aerodynamic_centre():
    # Quasi-steady, undeformed, θ = λ = 0, β_pc = 0: the pitch rate's lift at the 3/4 chord,
    # now b − x_A behind the elastic axis, and the non-circulatory lift (π/a)b U_T φ̇, both
    # acting x_A ahead: the torsion damping changes by −x_A(γ/6)[(b − x_A) + (π/a)b]∫xϑ_iϑ_j.
    xa = 0.006
    dK, dC, eqs, blade = _aero_difference("quasi-steady", xa)
    g, b = blade.lock_number / 6, blade.chord / 2
    gammas = math.pi * (np.arange(1, 4) - 0.5)
    integral = np.array([[quad(lambda x: x * 2 * math.sin(p * x) * math.sin(q * x))
                          for q in gammas] for p in gammas])
    nb = eqs.nb
    factor = -xa * g * ((b - xa) + math.pi / blade.lift_slope * b)
    np.testing.assert_allclose(dC[2 * nb:, 2 * nb:], factor * integral, rtol=1e-10,
                               atol=1e-16)


def test_offsets_in_a_dimensional_table(tmp_path):
    R = 5.0
    ref = 9.0 * 40.0**2 * R**4
    text = f"""
[rotor]
radius = {R}
rotor_speed = 40.0
blades = 4
air_density = 1.225

[sections]
r = [0.0, 5.0]
mass = [10.0, 8.0]
flap_stiffness = [{0.01 * ref}, {0.01 * ref}]
lag_stiffness = [{0.2 * ref}, {0.2 * ref}]
torsion_stiffness = [{0.002 * ref}, {0.002 * ref}]
chord = [0.4, 0.4]
mass_radius = [0.1, 0.1]
mass_radius_flap = [0.06, 0.06]
mass_radius_lag = [0.08, 0.08]
tension_radius = [0.12, 0.12]
cg_offset = [0.02, -0.01]
aero_offset = [0.01, 0.01]
twist = [0.1, -0.1]
"""
    path = tmp_path / "offsets.toml"
    path.write_text(text)
    case = load_case(path)
    np.testing.assert_allclose(case.blade.sections.cg_offset, [0.004, -0.002], rtol=1e-14)
    np.testing.assert_allclose(case.blade.sections.aero_offset, [0.002, 0.002], rtol=1e-14)
    assert case.blade.sections.twist == (0.1, -0.1)
    assert case.options.modes == "auto"  # a table's default; the tables here take any N
    eqs = BladeEquations(case.blade, case.replace(modes=6).options)
    np.testing.assert_allclose(eqs.constants.offset,
                               eqs.properties.mass * np.interp(eqs.basis.x, [0, 1],
                                                               [0.004, -0.002]), rtol=1e-13)


def test_static_divergence_of_the_one_mode_blade_closed_form():
    # Steady strip theory, no drag, θ = λ = 0 (the undeformed blade is the equilibrium),
    # N = 1: lag decouples and the (W1, Φ1) stiffness is
    #   [Λ1β⁴ + S_w + g x_A Q,  −g A;  g x_A² Q′,  K_φ − g x_A B]
    # with g = γ/6, Q = ∫xψψ′, A = ∫x²ψϑ, Q′ = ∫xϑψ′, B = ∫x²ϑ². Divergence where its
    # determinant vanishes: the model's real root crosses zero there.
    from scipy.optimize import brentq
    base = Blade(drag_coefficient=0.0)
    g = base.lock_number / 6
    Q = quad(lambda x: x * bending(x) * bending_slope(x)) / NORM**2
    A = quad(lambda x: x * x * bending(x) * torsion(x)) / NORM
    Qp = quad(lambda x: x * torsion(x) * bending_slope(x)) / NORM
    B = quad(lambda x: x * x * torsion(x) ** 2)
    S_w = quad(lambda x: 0.5 * (1 - x * x) * bending_slope(x) ** 2) / NORM**2
    S_phi = quad(lambda x: 0.5 * (1 - x * x) * 2 * GAMMA1**2 * math.cos(GAMMA1 * x) ** 2)
    mu2 = base.gyration_radius**2
    k_phi = base.kappa * GAMMA1**2 + mu2 * (base.trapeze_ratio * S_phi + 1.0)
    k_w = base.lambda_flap * BETA1**4 + S_w

    def closed(xa):
        return (k_w + g * xa * Q) * (k_phi - g * xa * B) + g * A * g * xa * xa * Qp

    def model(xa):
        blade = dataclasses.replace(base, sections=offset_sections(aero=xa))
        eqs = BladeEquations(blade, Options(modes=1, aero="steady"))
        stiffness = eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)[2]
        return np.linalg.det(stiffness[1:, 1:])

    expected = brentq(closed, 0.001, 0.05, xtol=1e-12)
    ours = brentq(model, 0.001, 0.05, xtol=1e-12)
    assert ours == pytest.approx(expected, rel=1e-9)
    # The torsion-only estimate k_φ/(gB) = 0.009175; the flap's bending relief adds 0.9 %.
    assert k_phi / (g * B) == pytest.approx(0.009175, rel=1e-4)
    assert 1.0 < expected / (k_phi / (g * B)) < 1.02
    # Beyond it the blade has a real positive root (static divergence).
    blade = dataclasses.replace(base, sections=offset_sections(aero=1.05 * expected))
    eqs = BladeEquations(blade, Options(modes=1, aero="steady"))
    mass, damping, stiffness = eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)
    from hingeless.analyses.stability import state_matrix
    roots = np.linalg.eigvals(state_matrix(mass, damping, stiffness))
    assert np.max(roots[np.abs(roots.imag) < 1e-12].real) > 0


@pytest.mark.parametrize("aero", ["greenberg", "quasi-steady", "steady"])
def test_jets_equal_the_complex_step_of_the_plain_residual(aero):
    # One residual for plain arrays and jets: with every new term on (nonuniform table,
    # cutout, both offsets, pretwist, precone), at a deflected moving state, the jet M, C, K
    # equal the complex-step derivatives of the plain residual in q, q̇, q̈.
    from hingeless.model.equations import COMPLEX_STEP
    table = dataclasses.replace(tapered_sections(), cg_offset=(0.003, -0.002),
                                aero_offset=(0.002, 0.001), twist=(0.1, -0.05))
    blade = Blade(precone=0.05, root_cutout=0.1, sections=table)
    eqs = BladeEquations(blade, Options(modes=3, aero=aero))
    rng = np.random.default_rng(11)
    q = 0.02 * rng.normal(size=eqs.size)
    n, step = eqs.size, COMPLEX_STEP
    zero = np.zeros((n, n))
    lin = eqs.linearization(q[None], 0.25, 0.04)
    K = eqs.residual(q + 1j * step * np.eye(n), zero, zero, theta=0.25, inflow=0.04).imag.T / step
    C = eqs.residual(np.broadcast_to(q, (n, n)), 1j * step * np.eye(n), zero, theta=0.25,
                     inflow=0.04).imag.T / step
    M = eqs.residual(np.broadcast_to(q, (n, n)), zero, 1j * step * np.eye(n), theta=0.25,
                     inflow=0.04).imag.T / step
    for name, exact in (("stiffness", K), ("damping", C), ("mass", M)):
        np.testing.assert_allclose(getattr(lin, name)[0], exact, rtol=0,
                                   atol=1e-12 * np.max(np.abs(exact)), err_msg=name)
