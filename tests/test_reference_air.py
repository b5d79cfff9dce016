"""The elastic blade in air against an independent reference (``tests/reference_air.py``).

The reference is a separate implementation of theory.md §1-11 and of the issue-11 physics
(quasi-steady with pitch-rate terms, ``steady``, ``coupling_model``): nested Gauss rules
instead of the package's spectral running-integral matrices, textbook mode formulas, 2×2
matrix algebra for the bending models, ``scipy.optimize.root`` for the equilibrium and a
complex step for M, C, K. Both sides use the same Galerkin truncation (N = 1 or 2 modes
per direction), so they must agree to rounding, not to a discretization error.

Mutation check (issue 10, item 3): each physics error below was applied by hand to a copy
of the package source (after the issue-11 merge) and this file re-run; the tests that
failed are listed, with the size of the change in one case (N = 1, θ = 0.3, R̄ = 0.5,
coupling_model "axes", Greenberg), against tolerances of 1e-9 to 1e-10.

* inflow station 0.75 → 0.7 R (``modes.py`` twist_75; λ 4e-3, K 1e-4 relative):
  every case of ``test_one_mode_equilibrium_and_linearization`` and
  ``test_two_mode_equilibrium_and_linearization`` (the inflow balance at the reference
  equilibrium, λ and q). The residual tests cannot see it (λ is an input there).
* Greenberg moment's apparent inertia ½b instead of ¾b (M 3e-6, C 1e-5):
  ``test_greenberg_torsion_inertia_and_pitch_damping``,
  ``test_aerodynamic_matrices_and_roots_at_zero_pitch[greenberg]``,
  ``test_residual_at_a_deflected_moving_state[greenberg-*]`` and the Greenberg cases of
  the one- and two-mode comparisons (21 tests).
* sign of the kinematic pitch ∫w″v′ (q 1e-2, K 4e-2): ``test_residual_at_a_deflected_
  moving_state`` (all six models) and every one- and two-mode comparison (52 tests).
* propeller moment sin ϑ instead of sin ϑ cos ϑ (q 4e-2, C 2e-3): the same 52 tests.
* sign of the pitching moment's work through the bending rotations, moment to tip
  (q 1.5e-4, K 1.2e-4): ``test_residual_at_a_deflected_moving_state`` and the one- and
  two-mode comparisons for the models with a moment, Greenberg and quasi-steady (38 tests).
* precone factor cos instead of cos² in the tension (q 1e-3, K 1e-3): the residual test
  (all models) and every one- and two-mode comparison, β_pc = 0.05 (52 tests).

Before the issue-11 physics landed the same six mutations were caught in the same way by
the Greenberg/compliance and the (then) quasi-steady = steady cases.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from hingeless.analyses import analysis
from hingeless.model.parameters import Blade, Case, Options

from reference_air import AirReference, bending_shape, cantilever_beta, torsion_shape
from roots import assert_roots_close


def _package_options(modes, aero, coupling_model, **more):
    """The package's Options for the named models."""
    return Options(modes=modes, aero=aero, coupling_model=coupling_model, **more)


def _package(blade, modes, aero, coupling_model, **more):
    """The package's BladeEquations (built through the public ``analysis`` API)."""
    case = Case(blade=blade, options=_package_options(modes, aero, coupling_model, **more))
    return analysis.build_equations(case)


def _rel(a, b):
    """max|a − b| / max|b|."""
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300)


AEROS = ("greenberg", "quasi-steady", "steady")
COUPLINGS = ("compliance", "axes")


# --------------------------------------------------------------------------- residual


def test_reference_quadrature_is_converged():
    """The reference's nested Gauss rules (24 nodes per level) against 36 nodes per level.

    Reference: itself at 1.5 times the nodes, N = 2, Greenberg, a random state with rates.
    Tolerance 1e-13 relative: every integrand is analytic on [0, 1], so the Gauss error is
    far below this; the bound is what the comparison tolerances below lean on.
    """
    blade = Blade(precone=0.05, coupling=0.5)
    rng = np.random.default_rng(7)
    q, qd, qdd = (0.1 * rng.standard_normal(6) for _ in range(3))
    for model in COUPLINGS:
        a = AirReference(blade, 2, "greenberg", model).residual(q, qd, qdd, theta=0.3,
                                                                inflow=0.08)
        b = AirReference(blade, 2, "greenberg", model, nodes=36).residual(
            q, qd, qdd, theta=0.3, inflow=0.08)
        assert _rel(a, b) < 1e-13


@pytest.mark.parametrize("coupling_model", COUPLINGS)
def test_reference_is_conservative_in_vacuo(coupling_model):
    """Self-check of the reference (no package involved): in vacuo about the deflected
    equilibrium at θ = 0.3 (β_pc = 0.05, R̄ = 0.5, N = 2) the static terms derive from one
    potential and the Coriolis terms are gyroscopic (theory.md §3), so K = Kᵀ, C = −Cᵀ and
    M = diag(1, 1, μ²). Tolerance 1e-12 of the largest entry: complex-step derivatives of a
    converged quadrature, exact to rounding; M to 1e-13 (the textbook shapes' cosh − α sinh
    cancellation leaves their orthonormality at ~2e-15).
    """
    blade = Blade(precone=0.05, coupling=0.5, lock_number=0.0)
    ref = AirReference(blade, 2, "steady", coupling_model)
    q, lam = ref.equilibrium(0.3)
    assert lam == 0.0 and np.max(np.abs(q)) > 1e-3  # precone deflects the blade
    M, C, K = ref.linearize(q, 0.3, lam)
    assert np.max(np.abs(K - K.T)) < 1e-12 * np.max(np.abs(K))
    assert np.max(np.abs(C + C.T)) < 1e-12 * np.max(np.abs(C))
    assert np.max(np.abs(C)) > 1e-3  # the Coriolis coupling is there
    expected = np.diag([1.0, 1.0, 1.0, 1.0, blade.gyration_radius**2, blade.gyration_radius**2])
    assert np.max(np.abs(M - expected)) < 1e-13  # orthonormal shapes (textbook formula)


@pytest.mark.parametrize("coupling_model", COUPLINGS)
@pytest.mark.parametrize("aero", AEROS)
def test_residual_at_a_deflected_moving_state(aero, coupling_model):
    """Package residual R(q, q̇, q̈; θ, λ) equals the reference's at an arbitrary state.

    Reference: ``AirReference.residual`` (N = 2, θ = 0.3, λ = 0.08, β_pc = 0.05, R̄ = 0.5,
    a random state of size 0.1 in q, q̇, q̈, so every nonlinear term is exercised).
    Tolerance 1e-12 of max|R|: both quadratures are converged to ~1e-15 (previous test;
    the package's to rounding, theory.md §10); what is left is rounding.
    """
    blade = Blade(precone=0.05, coupling=0.5)
    eqs = _package(blade, 2, aero, coupling_model)
    ref = AirReference(blade, 2, aero, coupling_model)
    rng = np.random.default_rng(11)
    for _ in range(2):
        q, qd, qdd = (0.1 * rng.standard_normal(6) for _ in range(3))
        mine = ref.residual(q, qd, qdd, theta=0.3, inflow=0.08)[0]
        theirs = eqs.residual(q, qd, qdd, theta=0.3, inflow=0.08)
        assert _rel(theirs, mine) < 1e-12


# --------------------------------------------------------------------------- equilibrium, M C K

_REF_CACHE: dict = {}


def _reference_solution(blade, modes, aero, coupling_model, theta):
    """Reference (q, λ, M, C, K), computed once per case."""
    key = (blade, modes, aero, coupling_model, theta)
    if key not in _REF_CACHE:
        ref = AirReference(blade, modes, aero, coupling_model)
        q, lam = ref.equilibrium(theta)
        _REF_CACHE[key] = (q, lam) + ref.linearize(q, theta, lam)
    return _REF_CACHE[key]


def _compare_case(modes, aero, coupling_model, theta, coupling):
    """Assertions shared by the one- and two-mode comparisons (tolerances: see there)."""
    blade = Blade(precone=0.05, coupling=coupling)
    eqs = _package(blade, modes, aero, coupling_model)
    q, lam, Mr, Cr, Kr = _reference_solution(blade, modes, aero, coupling_model, theta)
    # the reference equilibrium solves the package's static equations to rounding
    assert np.max(np.abs(eqs.static_residual(q, theta, lam))) < 1e-15
    assert abs(eqs.inflow_residual(q, theta, lam)) < 1e-15
    # and the package's own solve (Newton to |R| < 1e-12) lands on it
    eq = analysis.equilibria(eqs, [theta])[0]
    assert abs(eq.inflow - lam) < 1e-9 * abs(lam)
    assert np.max(np.abs(eq.coordinates - q)) < 1e-9 * np.max(np.abs(q))
    M, C, K = eqs.linearize(eq.coordinates, theta, eq.inflow)
    assert _rel(M, Mr) < 1e-10
    assert _rel(C, Cr) < 1e-9
    assert _rel(K, Kr) < 1e-9


@pytest.mark.parametrize("coupling", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("theta", [0.1, 0.3])
@pytest.mark.parametrize("coupling_model", COUPLINGS)
@pytest.mark.parametrize("aero", AEROS)
def test_one_mode_equilibrium_and_linearization(aero, coupling_model, theta, coupling):
    """N = 1: equilibrium (q, λ) and M, C, K about it equal the reference's.

    Reference: ``AirReference.equilibrium`` (scipy ``root`` on the nested-quadrature
    residual with the inflow balance at θ + φ(0.75), polished by one exact Newton step)
    and ``linearize`` (complex step); β_pc = 0.05, seed data otherwise.

    Tolerances. (i) The package's static residual and inflow balance at the *reference*
    (q, λ) are below 1e-15 (measured ≤ 1e-17: both models have the same root to rounding).
    (ii) The package's own equilibrium: λ to 1e-9 relative, q to 1e-9 of max|q|. Its Newton
    stops at |R| < 1e-12 (theory.md §11), which leaves q and λ off by up to 1.3e-10 and
    8e-11 relative (measured, θ = 0.1, where q is small); margin ≥ 8. (iii) M to 1e-10,
    C and K to 1e-9 of their largest entry (measured ≤ 8e-14, 5e-12, 2e-12: the
    package's q error propagated; quadrature and complex step contribute ~1e-15). Each
    issue-10 mutation changes some of these numbers by 3e-6 or more (module docstring).
    """
    _compare_case(1, aero, coupling_model, theta, coupling)


@pytest.mark.parametrize("coupling_model, coupling", [
    ("compliance", 0.0), ("compliance", 0.5), ("compliance", 1.0), ("axes", 0.0), ("axes", 0.5),
])  # the two models coincide at R̄ = 1 (spec C), which the one-mode test covers
@pytest.mark.parametrize("aero", ["greenberg", "quasi-steady"])
def test_two_mode_equilibrium_and_linearization(aero, coupling_model, coupling):
    """N = 2 at θ = 0.3: as the one-mode test (same reference, same tolerances), with the
    second modes' cross terms (nested integrals of products of different modes)."""
    _compare_case(2, aero, coupling_model, 0.3, coupling)


# --------------------------------------------------------------------------- θ = 0 closed forms


def _modal_integrals():
    """One-mode integrals by ``scipy.integrate.quad`` (the textbook shapes)."""
    psi = lambda x: bending_shape(1, x)[0]  # noqa: E731
    dpsi = lambda x: bending_shape(1, x)[1]  # noqa: E731
    th = lambda x: torsion_shape(1, x)[0]  # noqa: E731
    dth = lambda x: torsion_shape(1, x)[1]  # noqa: E731
    q = lambda f: quad(f, 0, 1, epsabs=0.0, epsrel=1e-13, limit=200)[0]  # noqa: E731
    return dict(
        A=q(lambda x: x * psi(x) ** 2),          # ∫ x ψ²
        B=q(lambda x: x * psi(x) * dpsi(x)),     # ∫ x ψ ψ'
        P=q(lambda x: psi(x) * dpsi(x)),         # ∫ ψ ψ'  (= ψ(1)²/2 = 2)
        S=q(lambda x: 0.5 * (1 - x * x) * dpsi(x) ** 2),  # Southwell
        X0=q(lambda x: psi(x) * th(x)),          # ∫ ψ ϑ
        X1=q(lambda x: x * psi(x) * th(x)),      # ∫ x ψ ϑ
        X2=q(lambda x: x * x * psi(x) * th(x)),  # ∫ x² ψ ϑ
        Y0=q(lambda x: dpsi(x) * th(x)),         # ∫ ψ' ϑ
        Y1=q(lambda x: x * dpsi(x) * th(x)),     # ∫ x ψ' ϑ
        T=q(lambda x: 0.5 * (1 - x * x) * dth(x) ** 2),   # tension-torsion
    )


def _closed_form_matrices(blade, aero):
    """Hand-linearized one-mode M, C, K at θ = 0, β_pc = 0, c_d0 = 0 (undeformed, λ = 0).

    With g = γ/6, n = 2π/a, b the semichord, ψ = ψ_1, ϑ = ϑ_1 and the integrals of
    :func:`_modal_integrals`. At θ = 0 the linear section loads are (theory.md §7.4 with
    U_T = x, U_P = ẇ, θ₁ = φ, θ̇₁ = φ̇, ω₁ = φ̇ + w', ω̇₁ = φ̈ + ẇ')

    * Greenberg: F₃ = g x (xφ − ẇ + bφ̇ + bw') + g n (b/2)(xφ̇ − ẅ + (b/2)(φ̈ + ẇ')),
      M_φ = −g n (b²/4)(2xφ̇ − ẅ + xw' + ¾b(φ̈ + ẇ'));
    * quasi-steady: F₃ = g x (xφ − ẇ + bφ̇ + bw') + g n (b/2) x φ̇,
      M_φ = −g n (b²/4)(2xφ̇ + xw');
    * steady: F₃ = g x (xφ − ẇ), M_φ = 0;

    F₂ is quadratic (c_d0 = 0, λ = 0), so lag decouples with M = 1, C = 0,
    K = Λ₂β⁴ + S − 1 (centrifugal softening). Flap row ∫(ẅ − F₃)ψ + T₀w'ψ' + Λ₁w''ψ'',
    torsion row ∫(μ²φ̈ + μ²pφ − M_φ)ϑ + (κ + μ²(k_A/k_m)²T₀)φ'ϑ'. In particular the
    Greenberg torsion entries are the apparent inertia M_ΦΦ = μ² + g n (3/16) b³ (∫ϑ² = 1)
    and the pitch damping C_ΦΦ = g n (b²/2) ∫xϑ² = g n (b²/2)(½ + 2/π²)
    (∫₀¹ 2x sin²(πx/2) dx = ½ + 2/π²), the latter also for quasi-steady.
    """
    I = _modal_integrals()
    g, n, b = blade.lock_number / 6, 2 * math.pi / blade.lift_slope, blade.chord / 2
    beta4 = cantilever_beta(1) ** 4
    mu2 = blade.gyration_radius**2
    r2 = blade.gyration_ratio**2
    p = (1 - r2) / (1 + r2)
    zx = 0.5 + 2 / math.pi**2
    M, C, K = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    V, W, F = 0, 1, 2
    M[V, V], K[V, V] = 1.0, blade.lambda_lag * beta4 + I["S"] - 1.0
    M[W, W], M[F, F] = 1.0, mu2
    C[W, W] = g * I["A"]
    K[W, W] = blade.lambda_flap * beta4 + I["S"]
    K[W, F] = -g * I["X2"]
    K[F, F] = (blade.kappa * (math.pi / 2) ** 2 + mu2 * blade.trapeze_ratio * I["T"]
               + mu2 * p)
    if aero in ("greenberg", "quasi-steady"):
        K[W, W] -= g * b * I["B"]
        C[W, F] = -g * b * (1 + n / 2) * I["X1"]
        C[F, F] = g * n * b**2 / 2 * zx
        K[F, W] = g * n * b**2 / 4 * I["Y1"]
    if aero == "greenberg":
        M[W, W] += g * n * b / 2
        M[W, F] = M[F, W] = -g * n * b**2 / 4 * I["X0"]
        M[F, F] += g * n * 3 / 16 * b**3
        C[W, W] -= g * n * b**2 / 4 * I["P"]
        C[F, W] = g * n * 3 / 16 * b**3 * I["Y0"]
    return M, C, K


def _state_roots(M, C, K):
    """Roots with Im s > 0 of det(s²M + sC + K) = 0 (in the eigen-solver's order)."""
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    s = np.linalg.eigvals(A)
    return s[s.imag > 0]


@pytest.mark.parametrize("aero", AEROS)
def test_aerodynamic_matrices_and_roots_at_zero_pitch(aero):
    """One mode per direction at θ = 0 (β_pc = 0, c_d0 = 0): the package's M, C, K and its
    roots against the hand-linearized closed forms of :func:`_closed_form_matrices`.

    Reference: the modal integrals by adaptive ``quad`` (to 1e-14) assembled by hand; the
    roots are the eigenvalues of that 3-DOF system. Tolerance 1e-10 of the largest entry
    (quad's accuracy, the rest is rounding), and 1e-10 relative on each root (all roots are
    simple and well separated).
    """
    blade = Blade(drag_coefficient=0.0)
    eqs = _package(blade, 1, aero, "compliance")
    eq = analysis.equilibria(eqs, [0.0])[0]
    assert np.max(np.abs(eq.coordinates)) < 1e-14 and abs(eq.inflow) < 1e-14
    M, C, K = eqs.linearize(eq.coordinates, 0.0, eq.inflow)
    Mr, Cr, Kr = _closed_form_matrices(blade, aero)
    assert _rel(M, Mr) < 1e-10
    assert np.max(np.abs(C - Cr)) < 1e-10 * np.max(np.abs(Cr))
    assert _rel(K, Kr) < 1e-10
    roots = analysis.stability(Case(blade=blade, options=eqs.options), 0.0).eigenvalues
    expected = _state_roots(Mr, Cr, Kr)
    # paired by nearest: two of the roots are undamped, their real parts ±1e-16 by rounding
    assert_roots_close(roots[roots.imag > 0], expected, rtol=1e-10, atol=0)


def test_greenberg_torsion_inertia_and_pitch_damping():
    """Greenberg at θ = 0, one torsion mode: apparent torsional inertia and pitch damping.

    Closed forms (derivation in :func:`_closed_form_matrices`): M_ΦΦ = μ² + (γ/6)(2π/a)
    (3/16) b³ and C_ΦΦ = (γ/6)(2π/a)(b²/2)(½ + 2/π²), for two Lock numbers and lift
    slopes (the 2π/a factor). Quasi-steady: the same C_ΦΦ, no apparent inertia (M_ΦΦ = μ²).
    Tolerance 1e-12 relative: the package integrates a smooth integrand with 20 Gauss
    nodes (exact to rounding).
    """
    for gamma, a in ((5.0, 2 * math.pi), (8.0, 5.7)):
        blade = Blade(drag_coefficient=0.0, lock_number=gamma, lift_slope=a)
        g, n, b, mu2 = gamma / 6, 2 * math.pi / a, blade.chord / 2, blade.gyration_radius**2
        damping = g * n * b**2 / 2 * (0.5 + 2 / math.pi**2)
        for aero, inertia in (("greenberg", mu2 + g * n * 3 / 16 * b**3),
                              ("quasi-steady", mu2)):
            eqs = _package(blade, 1, aero, "compliance")
            M, C, _ = eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)
            k = int(np.flatnonzero(eqs.directions == "torsion")[0])
            assert M[k, k] == pytest.approx(inertia, rel=1e-12)
            assert C[k, k] == pytest.approx(damping, rel=1e-12)


@pytest.mark.parametrize("aero", ["quasi-steady", "steady"])
def test_quasi_steady_flap_root_of_the_one_mode_blade(aero):
    """Torsionally rigid one-mode blade at θ = 0, c_d0 = 0: the flap root in closed form.

    The flap equation is ẅ + d ẇ + k w = 0 with d = (γ/6)∫xψ² (aerodynamic flap damping)
    and k = Λ₁β⁴ + ∫½(1−x²)ψ'² − (γ/6) b ∫xψψ' (the spin lift −(γ/6)b x w' of ω₁ = w';
    absent in ``steady``), so s = −d/2 ± i√(k − d²/4). The integrals by ``quad``, for
    γ = 2, 5, 10. Tolerance 1e-10 relative (quad).
    """
    I = _modal_integrals()
    beta4 = cantilever_beta(1) ** 4
    for gamma in (2.0, 5.0, 10.0):
        blade = Blade(drag_coefficient=0.0, lock_number=gamma)
        g, b = gamma / 6, blade.chord / 2
        d = g * I["A"]
        k = blade.lambda_flap * beta4 + I["S"] - (g * b * I["B"] if aero == "quasi-steady"
                                                  else 0.0)
        expected = complex(-d / 2, math.sqrt(k - d * d / 4))
        case = Case(blade=blade, options=_package_options(1, aero, "compliance",
                                                          torsion="rigid"))
        roots = analysis.stability(case, 0.0).roots
        flap = [r for r in roots if r.label == "flap"]
        assert len(flap) == 1
        assert complex(flap[0].real, flap[0].imag) == pytest.approx(expected, rel=1e-10)
