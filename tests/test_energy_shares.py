"""The kinetic-energy shares with the centre-of-mass offsets' inertia and the bending rotary
inertia (issue 21 item 3, issue 23 item 1; docs/theory.md §11 "Mode labels", §16.1 "Structural
mass", §16.8).

References: the q̈ terms of the residual's own inertial loads in vacuo at q = 0 (the mass
matrix the analysis uses, by an independent route: a jet pass of the equations), with the
chordwise c.g. offset x_I alone, with the flapwise one z_I too, and with the tension-centre
offsets x_T, z_T (which must add no inertia); and hand cases, the uniform blade with N = 1 and
an offset x_I, whose cross inertia x_I J cos θ, J = ∫ψ₁ϑ₁ (scipy quadrature of the
closed-form shapes), and rotary inertia on ∫ψ₁′² are written here, or an offset z_I, whose
cross inertia is −z_I J sin θ (flap) and −z_I J cos θ (lag).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hingeless.analyses.analysis import build_equations, equilibria
from hingeless.analyses.linear import energy_fractions, linear_analysis
from hingeless.model.energy import kinetic_energy_metric
from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options

from test_nonuniform import tapered_sections
from test_offsets import NORM, bending, bending_slope, offset_sections, quad, torsion


def _real_blade(lock_number=0.0, **columns):
    """A tapered blade with a c.g. offset, an aerodynamic offset and a linear pretwist (and
    the given further columns, (root, tip) pairs)."""
    base = tapered_sections()
    table = dataclasses.replace(base, cg_offset=(0.012, 0.006), aero_offset=(0.004, 0.002),
                                twist=(0.05, -0.1), **columns)
    return Blade(lock_number=lock_number, precone=0.03, root_cutout=0.1, sections=table)


FLAPWISE = {"cg_offset_flap": (0.0025, -0.002)}  # |z_I| ≤ k_m1 of the tapered table
TENSION_CENTRE = {"tension_offset": (0.008, 0.004), "tension_offset_flap": (-0.004, 0.003)}
EXTRA_COLUMNS = {"x_I": {}, "x_I+z_I": FLAPWISE,
                 "x_I+z_I+x_T+z_T": {**FLAPWISE, **TENSION_CENTRE}}


@pytest.mark.parametrize("columns", list(EXTRA_COLUMNS))
@pytest.mark.parametrize("rotary", [False, True])
@pytest.mark.parametrize("theta", [0.0, 0.15, 0.4])
def test_metric_is_the_residuals_structural_mass(rotary, theta, columns):
    """M_s(θ) equals ∂R/∂q̈ of the same blade in vacuo at q = 0, to rounding (1e-13 of its
    largest entry): every inertial q̈ term, both c.g. offsets' cross terms and rotary inertia
    included; the tension-centre offsets add no q̈ term to the residual either."""
    eqs = BladeEquations(_real_blade(**EXTRA_COLUMNS[columns]),
                         Options(modes=4, rotary_inertia=rotary))
    mass = eqs.linearize(np.zeros(eqs.size), theta, 0.0)[0]
    metric = kinetic_energy_metric(eqs, theta)
    assert metric.shape == (eqs.size, eqs.size)
    np.testing.assert_allclose(metric, mass, rtol=0, atol=1e-13 * np.max(np.abs(mass)))
    # The cross terms are there (flap–torsion of the offset): not the block-diagonal metric.
    nb = eqs.nb
    assert np.max(np.abs(metric[nb:2 * nb, 2 * nb:])) > 1e-3
    if columns != "x_I":  # z_I's share is there: 1e-4 is ~1e4 times the tolerance above
        plain = BladeEquations(_real_blade(), Options(modes=4, rotary_inertia=rotary))
        change = np.max(np.abs(kinetic_energy_metric(plain, theta) - metric))
        assert change > 1e-4


def test_hand_case_uniform_blade_with_an_offset():
    """Uniform blade, N = 1, x_I = 0.02, k_m1 = 0.3 k_m, with rotary inertia, at θ = 0.3:
    M_s = [[1 + I_vv S, I_vw S, −x_I J sinθ], [I_vw S, 1 + I_ww S, x_I J cosθ],
    [., ., μ²]] with J = ∫ψ₁ϑ₁, S = ∫ψ₁′² (quadrature of the closed-form shapes), I_ww =
    I₁cos²θ + I₂sin²θ, I_vv = I₁sin²θ + I₂cos²θ, I_vw = (I₂ − I₁) sinθ cosθ, I₁ = μ²k₁²,
    I₂ = μ²(1 − k₁²); and the shares of a mixed vector x = (a, b, c) are
    Re(x̄_d (M_s x)_d)/xᴴM_s x: the flap share gets x_I J cosθ Re(b̄c), the torsion share the
    same and −x_I J sinθ Re(c̄a)."""
    x_i, k1, theta = 0.02, 0.3, 0.3
    table = dataclasses.replace(offset_sections(cg=x_i), mass_radius_flap=(k1, k1),
                                mass_radius_lag=(math.sqrt(1 - k1**2),) * 2)
    blade = Blade(lock_number=0.0, sections=table)
    eqs = BladeEquations(blade, Options(modes=1, rotary_inertia=True))
    J = quad(lambda x: bending(x) * torsion(x)) / NORM
    S = quad(lambda x: bending_slope(x) ** 2) / NORM**2
    mu2 = blade.gyration_radius**2
    i1, i2 = mu2 * k1**2, mu2 * (1 - k1**2)
    s, c = math.sin(theta), math.cos(theta)
    i_ww, i_vv, i_vw = i1 * c * c + i2 * s * s, i1 * s * s + i2 * c * c, (i2 - i1) * s * c
    hand = np.array([[1 + i_vv * S, i_vw * S, -x_i * J * s],
                     [i_vw * S, 1 + i_ww * S, x_i * J * c],
                     [-x_i * J * s, x_i * J * c, mu2]])
    metric = kinetic_energy_metric(eqs, theta)
    np.testing.assert_allclose(metric, hand, rtol=1e-10, atol=1e-16)
    a, b, cc = 0.3 + 0.1j, 1.0, 2.0 - 0.5j
    vector = np.array([[a], [b], [cc]])
    total = (np.conj(vector[:, 0]) @ hand @ vector[:, 0]).real
    lag = abs(a) ** 2 * hand[0, 0] + (np.conj(a) * (i_vw * S * b - x_i * J * s * cc)).real
    flap = abs(b) ** 2 * hand[1, 1] + (np.conj(b) * (i_vw * S * a + x_i * J * c * cc)).real
    twist = mu2 * abs(cc) ** 2 + (np.conj(cc) * (x_i * J * (c * b - s * a))).real
    fractions, _ = energy_fractions(vector, metric, eqs.directions)
    np.testing.assert_allclose(fractions[0], np.array([lag, flap, twist]) / total, rtol=1e-10)
    assert lag + flap + twist == pytest.approx(total, rel=1e-12)
    # Without the cross terms the torsion share would be off by 2 %:
    plain = energy_fractions(vector, np.diag(np.diag(hand)), eqs.directions)[0][0]
    assert abs(plain[2] - fractions[0][2]) > 1e-2


def test_hand_case_uniform_blade_with_a_flapwise_offset():
    """Uniform blade, N = 1, z_I = 0.02 (no rotary inertia) at θ = 0.3: e₃ = e₂(ϑ + π/2), so
    the cross inertia of the hand case above turns to M_wφ = −z_I J sinθ, M_vφ = −z_I J cosθ,
    J = ∫ψ₁ϑ₁ (quadrature of the closed-form shapes); and the residual's ∂R/∂q̈ agrees."""
    z_i, theta = 0.02, 0.3
    n = len(offset_sections().r)
    table = dataclasses.replace(offset_sections(), cg_offset_flap=(z_i,) * n)
    eqs = BladeEquations(Blade(lock_number=0.0, sections=table), Options(modes=1))
    J = quad(lambda x: bending(x) * torsion(x)) / NORM
    mu2 = eqs.blade.gyration_radius**2
    s, c = math.sin(theta), math.cos(theta)
    hand = np.array([[1.0, 0.0, -z_i * J * c],
                     [0.0, 1.0, -z_i * J * s],
                     [-z_i * J * c, -z_i * J * s, mu2]])
    metric = kinetic_energy_metric(eqs, theta)
    np.testing.assert_allclose(metric, hand, rtol=1e-10, atol=1e-16)
    np.testing.assert_allclose(eqs.linearize(np.zeros(3), theta, 0.0)[0], hand, rtol=1e-10,
                               atol=1e-16)


def test_the_analysis_reports_the_shares_of_that_metric():
    """The linear analysis' fractions are the row shares of M_s at its pitch and its
    equilibrium's elastic twist (the package's own M partition), with air."""
    eqs = BladeEquations(_real_blade(lock_number=5.0), Options(modes=3, rotary_inertia=True))
    state = equilibria(eqs, [0.2])[0]
    analysis = linear_analysis(eqs, state)
    metric = kinetic_energy_metric(eqs, 0.2, state.coordinates)
    vectors = analysis.modes[:eqs.size]
    energy = (np.conj(vectors) * (metric @ vectors)).real
    shares = np.stack([energy[eqs.directions == d].sum(axis=0)
                       for d in ("lag", "flap", "torsion")], axis=1)
    np.testing.assert_allclose(analysis.fractions, shares / shares.sum(axis=1)[:, None],
                               rtol=1e-12, atol=1e-14)


def test_without_offset_and_rotary_inertia_the_metric_is_unchanged():
    eqs = build_equations("seed-eq15")
    assert kinetic_energy_metric(eqs, 0.3) is eqs.energy_metric
