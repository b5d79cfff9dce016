"""In-vacuo structural dynamics against independent references, and the symmetries.

References: Wright et al. (1982) rotating-cantilever flap frequencies (6 significant
digits); the inextensional lag relation ω_lag² = ω_flap² − ν² (exact); an independent
finite-volume solution of the torsion equation (tests/reference.py).
"""

import numpy as np
import pytest
from reference import WRIGHT_FLAP, torsion_frequencies_fd

import hingeless as h
from hingeless.stability import state_matrix


def roots_by_label(stability, label):
    return sorted(r.imag for r in stability.roots if r.label == label)


@pytest.mark.parametrize("nu", [2, 4, 6, 8, 10, 12])
def test_flap_and_lag_frequencies_match_wright(nu):
    # Λ = EI/(mΩ²R⁴) = 1/ν²; per-rev frequencies are ω̄/ν.
    lam = 1.0 / nu**2
    st = h.stability_at("seed-eq15", 0.0, vacuum=True, lambda_flap=lam, lambda_lag=lam,
                     modes=20, torsion="rigid")
    flap = np.array(roots_by_label(st, "flap")[:3]) * nu
    lag = np.array(roots_by_label(st, "lag")[:3]) * nu
    ref = np.array(WRIGHT_FLAP[nu])
    # Table: 6 significant digits; Galerkin with 20 non-rotating modes is within 3e-6.
    np.testing.assert_allclose(flap, ref, rtol=1e-5)
    assert np.all(flap >= ref * (1 - 1e-6))  # Rayleigh-Ritz: an upper bound
    np.testing.assert_allclose(lag**2, flap**2 - nu**2, rtol=1e-11)


def test_nonrotating_limit_is_the_cantilever():
    # With very stiff bending the rotation is negligible: ω/Ω → β_j² sqrt(Λ).
    lam = 1e6
    st = h.stability_at("seed-eq15", 0.0, vacuum=True, lambda_flap=lam, lambda_lag=lam,
                     modes=8, torsion="rigid")
    flap = np.array(roots_by_label(st, "flap")[:3]) / np.sqrt(lam)
    np.testing.assert_allclose(flap, WRIGHT_FLAP[0], rtol=2e-6)


def test_six_modes_for_the_seed_blade():
    # ν = 1/sqrt(Λ1) = 9.759 for the seed's Λ1 = 0.0105: first flap ≈ 1.124/rev (theory.md).
    st = h.stability_at("seed-eq15", 0.0, vacuum=True)
    assert roots_by_label(st, "flap")[0] == pytest.approx(1.124, abs=1e-3)
    assert roots_by_label(st, "lag")[0] == pytest.approx(1.191, abs=1e-3)


@pytest.mark.parametrize("kappa,trapeze,ratio", [(0.001, 1.5, 0.0), (0.0058, 1.5, 0.0),
                                                 (0.001, 0.0, 0.5)])
def test_torsion_frequencies_match_finite_volumes(kappa, trapeze, ratio):
    mu2 = 0.025**2
    st = h.stability_at("seed-eq15", 0.0, vacuum=True, kappa=kappa, trapeze_ratio=trapeze,
                     gyration_ratio=ratio, modes=12)
    got = np.array(roots_by_label(st, "torsion")[:3])
    propeller = mu2 * (1 - ratio**2) / (1 + ratio**2)
    ref = torsion_frequencies_fd(kappa, mu2, trapeze, propeller)
    np.testing.assert_allclose(got, ref, rtol=2e-6)


def test_torsion_frequency_estimates_of_theory_md():
    st = h.stability_at("seed-eq15", 0.0, vacuum=True)
    assert roots_by_label(st, "torsion")[0] == pytest.approx(2.557, abs=2e-3)
    st = h.stability_at("seed-eq15", 0.0, vacuum=True, trapeze_ratio=0.0)
    assert roots_by_label(st, "torsion")[0] == pytest.approx(2.22, abs=5e-3)


@pytest.mark.parametrize("settings", [
    {},
    {"precone": 0.1},
    {"precone": 0.05, "coupling": 0.5},
    {"lambda_lag": 0.024, "kappa": 0.0058, "precone": -0.05},
])
@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_in_vacuo_symmetries_about_the_equilibrium(settings, theta):
    eqs = h.build_equations("seed-eq15", vacuum=True, **settings)
    eq = h.equilibria(eqs, [theta])[0]
    st = h.analyze(eqs, eq)
    M, C, K = st.mass, st.damping, st.stiffness
    scale = np.abs(K).max()
    # Conservative structure: M symmetric positive definite, K symmetric (Hessian of the
    # potential), C skew (gyroscopic: the flap-lag Coriolis blocks are negative transposes).
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    assert np.linalg.eigvalsh(M).min() > 0
    np.testing.assert_allclose(K, K.T, atol=1e-12 * scale)
    np.testing.assert_allclose(C, -C.T, atol=1e-13)
    # Gyroscopic conservative system with K positive definite: purely imaginary roots.
    values = np.linalg.eigvals(state_matrix(M, C, K))
    assert np.abs(values.real).max() < 1e-9 * np.abs(values).max()


def test_coriolis_coupling_appears_with_deflection():
    eqs = h.build_equations("seed-eq15", vacuum=True, precone=0.1)
    st = h.analyze(eqs, h.equilibria(eqs, [0.0])[0])
    lag = eqs.directions == "lag"
    flap = eqs.directions == "flap"
    block = st.damping[np.ix_(lag, flap)]
    # With the blade coned (precone, static flap deflection) the lag-flap Coriolis block is
    # nonzero, and equals minus the transpose of the flap-lag block.
    assert np.abs(block).max() > 1e-3
    np.testing.assert_allclose(block, -st.damping[np.ix_(flap, lag)].T, atol=1e-14)
