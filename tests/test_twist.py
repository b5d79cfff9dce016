"""Pretwist (issue 8 item 2; docs/theory.md §16.6).

References: a constant pretwist is a collective (exactly, at R̄ = 1); an independent
Rayleigh–Ritz solution of the coupled flap–lag bending of a blade with principal axes along
the span at θ_tw(x) (tests/reference_nonuniform.py); the blade-element thrust with the
twist in the pitch; the tension's untwisting of a pretwisted blade in closed form,
φ(x) = −∫_0^x k_A²T θ_tw′/(κ + k_A²T) dξ.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options

import reference_nonuniform as reference
from test_nonuniform import tapered_sections, uniform_sections


def twisted(base, root, tip):
    return dataclasses.replace(base, twist=tuple(np.interp(base.r, [base.r[0], 1.0],
                                                          [root, tip])))


@pytest.mark.parametrize("aero, cg", [("greenberg", 0.0), ("quasi-steady", 0.004)])
def test_constant_twist_is_a_collective(aero, cg):
    # θ_tw ≡ 0.1 at collective θ is the untwisted blade at θ + 0.1: bending axes, propeller,
    # offsets, aerodynamic pitch and inflow alike (R̄ = 1).
    base = dataclasses.replace(tapered_sections(), cg_offset=(cg, cg))
    untwisted = Blade(precone=0.04, sections=base, root_cutout=0.1)
    with_twist = dataclasses.replace(untwisted, sections=twisted(base, 0.1, 0.1))
    options = Options(modes=3, aero=aero)
    a, b = BladeEquations(untwisted, options), BladeEquations(with_twist, options)
    q = 0.02 * np.random.default_rng(7).normal(size=a.size)
    la = a.linearization(q[None], 0.25, 0.05)
    lb = b.linearization(q[None], 0.15, 0.05)
    for name in ("residual", "stiffness", "damping", "mass", "inflow_column"):
        x, y = getattr(la, name), getattr(lb, name)
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-13 * max(np.max(np.abs(x)), 1.0),
                                   err_msg=name)
    assert b.inflow_residual(q, 0.15, 0.05) == pytest.approx(a.inflow_residual(q, 0.25, 0.05),
                                                             rel=1e-13)
    assert b.initial_inflow(0.15) == pytest.approx(a.initial_inflow(0.25), rel=1e-13)


def test_pretwisted_bending_against_rayleigh_ritz():
    # Linear twist −0.6 rad root to tip, Λ2/Λ1 = 15: flap and lag couple through the
    # twisted principal axes. p = 0 and k_A = 0 keep the undeformed blade an equilibrium.
    half = (math.sqrt(0.5),) * 2
    table = twisted(dataclasses.replace(uniform_sections(), mass_radius_flap=half,
                                        mass_radius_lag=half, tension_radius=(0.0, 0.0)),
                    0.0, -0.6)
    blade = Blade(lock_number=0.0, lambda_flap=0.02, lambda_lag=0.3, sections=table)
    eqs = BladeEquations(blade, Options(modes=14))
    q = np.zeros(eqs.size)
    assert np.max(np.abs(eqs.residual(q, theta=0.0, inflow=0.0))) == 0.0
    mass, _, stiffness = eqs.linearize(q, 0.0, 0.0)
    bending = eqs.directions != "torsion"
    ours = np.sqrt(scipy.linalg.eigh(stiffness[np.ix_(bending, bending)],
                                     mass[np.ix_(bending, bending)], eigvals_only=True)[:4])
    theirs = reference.bending_frequencies(blade, count=4, order=14)
    np.testing.assert_allclose(ours[:3], theirs[:3], rtol=2e-6)
    assert np.all(ours >= theirs * (1 - 1e-12))  # Ritz upper bounds
    # Without the twist the first two frequencies differ from these by 0.3 % and 4 %,
    # a thousand times the agreement above.
    plain = dataclasses.replace(blade, sections=twisted(table, 0.0, 0.0))
    eqs0 = BladeEquations(plain, Options(modes=14))
    m0, _, k0 = eqs0.linearize(q, 0.0, 0.0)
    untwisted = np.sqrt(scipy.linalg.eigh(k0[np.ix_(bending, bending)],
                                          m0[np.ix_(bending, bending)], eigvals_only=True)[:2])
    assert np.all(np.abs(untwisted / ours[:2] - 1) > 2e-3)


def test_thrust_includes_the_twist():
    # Steady strip theory, no drag, undeformed: C_T = (σa/2)∫_e^1 c̄(x²(θ + θ_tw) − xλ).
    e = 0.15
    table = twisted(tapered_sections(), 0.2, -0.1)
    blade = Blade(root_cutout=e, drag_coefficient=0.0, sections=table)
    eqs = BladeEquations(blade, Options(modes=4, aero="steady"))

    def chord(x):
        return 1.2 - 0.4 * (x - 0.1) / 0.9

    def twist(x):
        return 0.2 - 0.3 * (x - 0.1) / 0.9

    theta, lam = 0.15, 0.06
    integrand = lambda x: chord(x) * (x * x * (theta + twist(x)) - x * lam)  # noqa: E731
    expected = 0.5 * blade.solidity * blade.lift_slope * scipy.integrate.quad(
        integrand, e, 1.0)[0]
    value = eqs.thrust_coefficient(np.zeros(eqs.size), theta=theta, inflow=lam)
    assert value == pytest.approx(expected, rel=1e-12)
    # The inflow balance uses the same blade-element thrust.
    residual = eqs.inflow_residual(np.zeros(eqs.size), theta, lam)
    assert residual == pytest.approx(2 * lam * lam - expected, rel=1e-12)


def test_tension_untwists_a_pretwisted_blade():
    # In vacuo, θ = 0, p = 0, no precone: (κ + k_A²T)φ′ = −k_A²Tθ_tw′, φ(0) = 0, with
    # T = (1 − x²)/2 and θ_tw′ = −0.4: the tip twist in closed form.
    half = (math.sqrt(0.5),) * 2
    table = twisted(dataclasses.replace(uniform_sections(), mass_radius_flap=half,
                                        mass_radius_lag=half), 0.0, -0.4)
    blade = Blade(lock_number=0.0, sections=table)
    import hingeless as h
    case = h.builtin_case("seed-eq15").replace(lock_number=0.0, sections=table, modes=12)
    eq = h.equilibrium_at(case, 0.0)
    eqs = BladeEquations(blade, case.options)
    phi_tip = eqs.tip(eq.coordinates)[2]
    k_a2 = blade.gyration_radius**2 * blade.trapeze_ratio
    expected = -scipy.integrate.quad(
        lambda x: k_a2 * 0.5 * (1 - x * x) * (-0.4) / (blade.kappa + k_a2 * 0.5 * (1 - x * x)),
        0.0, 1.0)[0]
    assert expected > 0.01  # the blade untwists (nose up at the tip of a nose-down twist)
    assert phi_tip == pytest.approx(expected, rel=1e-3)


BETAS = (1.875104068711961, 4.694091132974175, 7.854757438237613)


def _cantilever(x, beta):
    """Textbook cantilever mode cosh βx − cos βx − α(sinh βx − sin βx), ∫₀¹ψ² = 1."""
    alpha = (math.sinh(beta) - math.sin(beta)) / (math.cosh(beta) + math.cos(beta))
    return (math.cosh(beta * x) - math.cos(beta * x)
            - alpha * (math.sinh(beta * x) - math.sin(beta * x)))


@pytest.mark.parametrize("theta, lam", [(0.2, 0.06), (0.35, 0.02)])
def test_linear_twist_loads_and_inflow_in_closed_form(theta, lam):
    """A second check of the pretwist in the aerodynamic pitch and in the inflow, on the
    uniform blade (chord 1, no cutout) with the linear twist θ_tw = θ_t x, θ_t = −0.2.

    Loads: steady strip theory, no drag, undeformed, β_pc = 0: U_T = x, U_P = λ, the pitch
    θ + θ_tw(x), so F₃ = (γ/6)x(x(θ + θ_t x) − λ) and F₂ = −(γ/6)λ(x(θ + θ_t x) − λ); the
    flap and lag rows of the residual are −∫F₃ψ_j and −∫F₂ψ_j with the textbook cantilever
    modes (quad, 1e-13). Inflow: the blade-element thrust
    (σa/2)∫(x²(θ + θ_t x) − xλ) = (σa/2)((θ + ¾θ_t)/3 − λ/2) is the untwisted blade's at the
    collective θ + ¾θ_t, the pitch at the 3/4 radius, so with torsion rigid the equilibrium
    inflow is the momentum closed form of theory.md §8 at θ₇₅ = θ + ¾θ_t (written here), to
    Newton's tolerance; it differs from the one at θ by 0.03–0.05, far outside it."""
    tip = -0.2
    table = twisted(uniform_sections(), 0.0, tip)
    blade = Blade(drag_coefficient=0.0, sections=table)
    eqs = BladeEquations(blade, Options(modes=3, aero="steady", torsion="rigid"))
    g = blade.lock_number / 6.0
    rows = eqs.residual(np.zeros(eqs.size), theta=theta, inflow=lam)
    nb = eqs.nb

    def quad(f):
        return scipy.integrate.quad(f, 0.0, 1.0, epsabs=1e-14, epsrel=1e-13, limit=200)[0]

    def pitch(x):
        return theta + tip * x

    flap = [-g * quad(lambda x: x * (x * pitch(x) - lam) * _cantilever(x, beta))
            for beta in BETAS]
    lag = [g * lam * quad(lambda x: (x * pitch(x) - lam) * _cantilever(x, beta))
           for beta in BETAS]
    np.testing.assert_allclose(rows[nb:2 * nb], flap, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(rows[:nb], lag, rtol=1e-10, atol=1e-14)

    import hingeless as h
    from hingeless.model.parameters import Case

    sa = blade.solidity * blade.lift_slope

    def momentum(pitch_75):
        return sa / 16.0 * (math.sqrt(1.0 + 64.0 * pitch_75 / (3.0 * sa)) - 1.0)

    case = Case(blade=blade, options=eqs.options)
    state = h.equilibrium_at(case, theta)
    assert state.inflow == pytest.approx(momentum(theta + 0.75 * tip), rel=1e-9)
    assert abs(momentum(theta) - state.inflow) > 0.03
