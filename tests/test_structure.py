"""In-vacuo structural dynamics against independent references, and the symmetries.

References: Wright et al. (1982) rotating-cantilever flap frequencies (6 significant
digits); the inextensional lag relation ω_lag² = ω_flap² − ν² (exact); an independent
finite-volume solution of the torsion equation (tests/reference.py).
"""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq
from reference import WRIGHT_FLAP, rotating_beam_frequencies, torsion_frequencies_fd

import hingeless as h
from hingeless.analyses.stability import state_matrix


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


def test_polynomial_reference_reproduces_wright():
    # The independent rotating-beam solver of tests/reference.py (Rayleigh-Ritz in shifted
    # Legendre polynomials) against the 6-digit table: within its rounding (5e-7 relative
    # of the smallest entry, 4.1e-7 measured).
    for nu, ref in WRIGHT_FLAP.items():
        if nu:
            got = rotating_beam_frequencies(1.0 / nu**2) * nu
            np.testing.assert_allclose(got, ref, rtol=6e-7)


# docs/validation.md §1: the seed blade (Λ1 = 0.0105, Λ2 = 0.1, κ = 0.001; in vacuo, θ = 0,
# where flap, lag and torsion are uncoupled), with the numbers the document states.
SEED_BLADE = [
    # (settings, direction, value stated in validation.md, its last digit)
    ({}, "flap", 1.12372, 1e-5),
    ({}, "lag", 1.19111, 1e-5),
    ({"lambda_lag": 0.024}, "lag", 0.67419, 1e-5),
    ({"lambda_lag": 0.166}, "lag", 1.49624, 1e-5),
]


@pytest.mark.parametrize("settings,direction,stated,digit", SEED_BLADE)
def test_seed_blade_bending_frequencies(settings, direction, stated, digit):
    """Against the polynomial Rayleigh-Ritz reference (converged to 1e-9 at 16 terms).

    The package's non-rotating cantilever modes converge slowly in the centrifugal term:
    N = 12 is within 5e-6 relative (measured 4.7e-6, flap), N = 6 within 2e-4 (1.1e-4);
    both above the reference (Rayleigh-Ritz upper bounds).
    """
    lam = settings.get("lambda_lag", 0.1) if direction == "lag" else 0.0105
    ref = rotating_beam_frequencies(lam, count=1, in_plane=direction == "lag")[0]
    assert ref == pytest.approx(stated, abs=digit / 2)  # the document's number
    for modes, rtol in ((12, 1e-5), (6, 2e-4)):
        st = h.stability_at("seed-eq15", 0.0, vacuum=True, modes=modes, **settings)
        got = roots_by_label(st, direction)[0]
        assert got == pytest.approx(ref, rel=rtol)
        assert got >= ref * (1 - 1e-9)


@pytest.mark.parametrize("kappa,stated,digit", [(0.001, 2.55696, 1e-5), (0.0058, 5.04998, 1e-5)])
def test_seed_blade_torsion_frequency(kappa, stated, digit):
    # Finite-volume reference (tests/reference.py; its Richardson error is < 1e-8 here);
    # the package with N = 6 and 12 against it to 2e-6 (the check of the next test).
    mu2 = 0.025**2
    ref = torsion_frequencies_fd(kappa, mu2, 1.5, mu2, count=1)[0]
    assert ref == pytest.approx(stated, abs=digit / 2)
    for modes in (6, 12):
        st = h.stability_at("seed-eq15", 0.0, vacuum=True, kappa=kappa, modes=modes)
        assert roots_by_label(st, "torsion")[0] == pytest.approx(ref, rel=2e-6)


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


def first_cantilever_mode():
    """ψ₁ and ψ₁′ from the textbook formula, β₁ from cos β cosh β = −1 (not the package's)."""
    beta = brentq(lambda b: np.cos(b) * np.cosh(b) + 1, 1.5, 2.5)
    alpha = (np.sinh(beta) - np.sin(beta)) / (np.cosh(beta) + np.cos(beta))
    psi = lambda x: (np.cosh(beta * x) - np.cos(beta * x)
                     - alpha * (np.sinh(beta * x) - np.sin(beta * x)))
    slope = lambda x: beta * (np.sinh(beta * x) + np.sin(beta * x)
                              - alpha * (np.cosh(beta * x) - np.cos(beta * x)))
    return beta, psi, slope


def test_coriolis_pair_signs_against_the_one_mode_closed_form():
    """Pins the sign of each Coriolis term, which the skew-symmetry check cannot.

    One mode (v = Vψ, w = Wψ), β_pc = 0.1, θ = 0, in vacuo, static flap W₀ (no lag). From
    theory.md §3, with a lead velocity V̇ the flap row gets +2s_p ∫ψψ (precone Coriolis of
    the lag velocity) plus the Coriolis tension 2c_p∫_x¹v̇ acting on w₀′: 2c_p W₀ I with
    I = ∫₀¹ψ ∫₀ˣψ′² (adjoint form); the lag row gets −2s_p (flap velocity) and the
    foreshortening −2c_p∫₀ˣw₀′ẇ′: −2c_p W₀ I. W₀ < 0 (the centrifugal force pulls the coned
    blade back), and the two parts nearly cancel (−0.1997 + 0.1824), so flipping either sign
    moves C by > 0.3. Integrals by adaptive quadrature of the mode written here.
    """
    precone = 0.1
    sp, cp = np.sin(precone), np.cos(precone)
    eqs = h.build_equations("seed-eq15", vacuum=True, precone=precone, modes=1)
    eq = h.equilibria(eqs, [0.0])[0]
    C = h.analyze(eqs, eq).damping
    lag = int(np.flatnonzero(eqs.directions == "lag")[0])
    flap = int(np.flatnonzero(eqs.directions == "flap")[0])
    beta, psi, slope = first_cantilever_mode()
    assert quad(lambda x: psi(x) ** 2, 0, 1)[0] == pytest.approx(1, abs=1e-12)
    inner = lambda x: quad(lambda t: slope(t) ** 2, 0, x, epsabs=1e-14)[0]
    integral = quad(lambda x: psi(x) * inner(x), 0, 1, epsabs=1e-14)[0]
    # The static flap coordinate, checked against the linear one-mode statics
    # (β⁴Λ1 + c_p²·Southwell − s_p²) W₀ = −s_p c_p ∫xψ (second-order terms: ~1 %).
    w0 = eq.coordinates[flap]
    southwell = quad(lambda x: (1 - x * x) / 2 * slope(x) ** 2, 0, 1)[0]
    linear = -sp * cp * quad(lambda x: x * psi(x), 0, 1)[0] / (
        beta**4 * 0.0105 + cp**2 * southwell - sp**2)
    assert w0 < 0 and w0 == pytest.approx(linear, rel=2e-2)
    expected = 2 * sp + 2 * cp * w0 * integral
    assert C[flap, lag] == pytest.approx(expected, abs=1e-10)
    assert C[lag, flap] == pytest.approx(-expected, abs=1e-10)
    assert abs(expected) > 1e-2 and abs(2 * cp * w0 * integral) > 0.1
