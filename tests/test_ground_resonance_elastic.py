"""Ground resonance of hingeless blades (issue 20): the elastic blade on the moving hub.

Against independent values (docs/validation.md §2, "Ground resonance"): the general assembly
with a rigid lag blade against the first-moment formulas of docs/theory.md §18.2–18.3 (the
matrices before the seam was generalized, rebuilt here); the package's rigid-blade model and a
one-mode elastic blade against the rigid lag blade rotor with the equivalent hinge's I, S, m_b
(from the blade's mode shapes and masses, not from the residual); the Coleman–Feingold band
edges from the closed-form quartic; a very stiff support against the isolated blade's roots
(collective and differential at s, cyclic at s ± i per rev, the error falling as 1/K_h);
Floquet against multiblade on an isotropic elastic case (characteristic multipliers, so the
frequencies modulo Ω); a conservative undamped case with zero real parts, and the coupling
adding nothing to the isolated blade's own floor; the root shear's inertial rows against
Newton's law on the first moment; the case files and the command line.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize
from typer.testing import CliRunner

from hingeless.analyses.analysis import build_equations, stability_at
from hingeless.analyses.elastic_hub import inertial_shear_rows
from hingeless.analyses.ground_resonance import (_PeriodicSystem,
                                                 floquet_modes,
                                                 multiblade_matrices, multiblade_stability,
                                                 rotating_matrices, rotor_stability)
from hingeless.analyses.rotor_roots import blade_matrices
from hingeless.analyses.rotor_sweep import rotor_sweep
from hingeless.errors import CaseFileError, ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.hub import hub_coupling
from hingeless.model.parameters import Blade, Case, Options
from hingeless.model.rotor import (NONDIMENSIONAL_ROTOR_SPEED, ElasticBlade, LagBlade,
                                   RotorCase, Support, load_rotor_case)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from roots import match  # noqa: E402
from test_ground_resonance import _quartic_discriminant  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
W0 = NONDIMENSIONAL_ROTOR_SPEED  # Ω₀ of a nondimensional case [rad/s]
runner = CliRunner()


def _support(mass, stiffness, damping=0.0, *, mass_y=None, stiffness_y=None):
    """A support given nondimensionally (per m₀R, m₀Ω₀²R, m₀Ω₀R) in the computing units."""
    return Support(mass_x=mass, mass_y=mass if mass_y is None else mass_y,
                   stiffness_x=stiffness * W0**2,
                   stiffness_y=(stiffness if stiffness_y is None else stiffness_y) * W0**2,
                   damping_x=damping * W0, damping_y=damping * W0)


def _rotor(blade, options, support, *, theta=0.0, blades=4, dampers=()):
    return RotorCase(blade=ElasticBlade(Case(name="elastic", blade=blade, options=options),
                                        theta=theta),
                     support=support, blades=blades, rpm=1.0, inoperative_dampers=dampers)


def _per_rev(roots, speed=1.0):
    """The roots λ [1/s] of a nondimensional case per rev of its speed Ω = speed Ω₀."""
    return np.array([r.eigenvalue for r in roots]) / (speed * W0)


# ----------------------------------------------------------------------------- the seam


def _old_multiblade(case, rpm):
    """The rigid lag blade's multiblade M, C, K as docs/theory.md §18.3 writes them with the
    first moment b (the assembly before the seam took the general root-shear rows)."""
    omega = rpm * math.pi / 30.0
    blade = case.blade
    I, c = blade.inertia, blade.lag_damping
    k = blade.lag_stiffness + blade.first_moment * blade.hinge_offset * omega**2
    b, N = blade.first_moment, case.blades
    carried = case.support.mass_x + N * blade.mass
    size = 2 + (1 if N % 2 else 2) + 2 * ((N - 1) // 2)
    M, C, K = (np.zeros((size, size)) for _ in range(3))
    M[0, 0] = M[1, 1] = carried
    C[0, 0] = C[1, 1] = case.support.damping_x
    K[0, 0] = K[1, 1] = case.support.stiffness_x
    at = 2
    M[at, at], C[at, at], K[at, at] = N * I, N * c, N * k
    at += 1
    for n in range(1, (N - 1) // 2 + 1):
        cc, ss, half, w = at, at + 1, N / 2.0, n * omega
        for rows, other, sign in ((cc, ss, 1.0), (ss, cc, -1.0)):
            M[rows, rows] = half * I
            C[rows, rows] = half * c
            C[rows, other] = sign * half * 2 * w * I
            K[rows, rows] = half * (k - w**2 * I)
            K[rows, other] = sign * half * w * c
        if n == 1:
            M[1, cc] = M[cc, 1] = half * b
            M[0, ss] = M[ss, 0] = -half * b
        at += 2
    if N % 2 == 0:
        M[at, at], C[at, at], K[at, at] = N * I, N * c, N * k
    return M, C, K


def _old_rotating(case, rpm, azimuth):
    """M(ψ), C(ψ), K(ψ) of docs/theory.md §18.2 with the first moment b."""
    omega = rpm * math.pi / 30.0
    blade, N = case.blade, case.blades
    k = blade.lag_stiffness + blade.first_moment * blade.hinge_offset * omega**2
    size = 2 + N
    M, C, K = (np.zeros((size, size)) for _ in range(3))
    M[0, 0], M[1, 1] = case.support.mass_x + N * blade.mass, case.support.mass_y + N * blade.mass
    C[0, 0], C[1, 1] = case.support.damping_x, case.support.damping_y
    K[0, 0], K[1, 1] = case.support.stiffness_x, case.support.stiffness_y
    for j in range(N):
        q = 2 + j
        psi = azimuth + 2 * math.pi * j / N
        damping = 0.0 if j + 1 in case.inoperative_dampers else blade.lag_damping
        M[q, q], C[q, q], K[q, q] = blade.inertia, damping, k
        s, c = blade.first_moment * math.sin(psi), blade.first_moment * math.cos(psi)
        M[0, q] = M[q, 0] = -s
        M[1, q] = M[q, 1] = c
        C[0, q], C[1, q] = -2 * omega * c, -2 * omega * s
        K[0, q], K[1, q] = omega**2 * s, -omega**2 * c
    return M, C, K


def _lag_rotor(blades=4, dampers=(), ky=3e5):
    return RotorCase(blade=LagBlade(mass=60.0, first_moment=110.0, inertia=300.0,
                                    hinge_offset=0.3, lag_damping=2500.0,
                                    lag_stiffness=4e4),
                     support=Support(mass_x=2000.0, mass_y=2300.0, stiffness_x=3e5,
                                     stiffness_y=ky, damping_x=4000.0, damping_y=3000.0)
                     if ky != 3e5 else Support(mass_x=2000.0, mass_y=2000.0,
                                               stiffness_x=3e5, stiffness_y=3e5,
                                               damping_x=4000.0, damping_y=4000.0),
                     blades=blades, rpm=250.0, inoperative_dampers=dampers)


@pytest.mark.parametrize("blades", [3, 4, 5, 6])
def test_the_general_multiblade_assembly_with_a_lag_blade_is_the_old_one_bit_for_bit(blades):
    case = _lag_rotor(blades)
    for rpm in (137.0, 250.0, 311.3):
        new = multiblade_matrices(case, rpm)[:3]
        for a, b in zip(new, _old_multiblade(case, rpm)):
            assert np.array_equal(a, b)


def test_the_general_periodic_assembly_with_a_lag_blade_is_the_old_one():
    """The general rows (the lag blade's matrices without their first-moment mark) give
    the old M(ψ), C(ψ), K(ψ) to rounding; the marked ones, the rigid lag blade's own
    arithmetic, bit for bit."""
    for case in (_lag_rotor(4, dampers=(2,), ky=2e5), _lag_rotor(2, ky=2e5), _lag_rotor(3)):
        system = _PeriodicSystem(case, 250.0)
        for azimuth in (0.0, 0.7, 2.9, 5.1):
            old = _old_rotating(case, 250.0, azimuth)
            for a, b in zip(rotating_matrices(case, 250.0, azimuth), old):
                assert np.array_equal(a, b)
            marked, system.coupling = system.coupling, None  # the general rows
            for a, b in zip(system.matrices(azimuth), old):
                assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))
            system.coupling = marked


def test_the_lag_blades_rows_are_newtons_law_on_its_first_moment():
    """The rigid lag blade's special case of the seam is the general first-moment rows with
    P = (0, S): F = −(P q̈ + 2Ω J P q̇ − Ω² P q) (docs/theory.md §18.6)."""
    omega = 26.0
    m = LagBlade(mass=60.0, first_moment=110.0, inertia=300.0).hub_matrices(omega)
    rows = inertial_shear_rows(m.input)
    for got, general, power in zip((m.shear_coordinates, m.shear_rates,
                                    m.shear_accelerations), rows, (2, 1, 0)):
        np.testing.assert_allclose(got, omega**power * general, rtol=1e-15, atol=0.0)


# ---------------------------------------------------- the elastic blade: its pieces


def test_the_inertial_root_shear_agrees_with_the_residuals_on_an_undeflected_blade():
    """At q = 0 (no precone, θ = 0, in vacuo) the section loads of §17.2 and Newton's law on
    the first moment P = Bᵀ are the same rows: the residual's B and its root shear agree."""
    for options in (Options(modes=3, torsion="elastic"), Options(model="rigid")):
        blade = (Blade(lock_number=0.0, lambda_lag=0.05) if options.model == "elastic" else
                 Blade(lock_number=0.0, flap_frequency=1.1, lag_frequency=0.7))
        eq = build_equations(Case(blade=blade, options=options))
        coupling = hub_coupling(eq, np.zeros(eq.size), 0.0, 0.0)
        rows = inertial_shear_rows(coupling.input)
        for got, general in zip((coupling.shear_coordinates, coupling.shear_rates,
                                 coupling.shear_accelerations), rows):
            np.testing.assert_allclose(got, general, rtol=0.0, atol=1e-13)


def test_the_coupled_mass_matrix_is_symmetric_at_a_deflected_equilibrium():
    """Precone and pitch deflect the blade (in vacuo); the coupling rows from P = Bᵀ keep
    the hub–blade mass coupling symmetric (Lagrange: both are ∫ m ∂r/∂q), to rounding. (In
    air the apparent mass of the air makes the blade's own M unsymmetric.)"""
    rotor = _rotor(Blade(precone=0.05, lambda_lag=0.05, lock_number=0.0),
                   Options(modes=2, torsion="elastic"), _support(3.0, 0.4), theta=0.12)
    M, _, _, _ = multiblade_matrices(rotor, 1.0)
    assert np.max(np.abs(M - M.T)) <= 1e-13 * np.max(np.abs(M))


# -------------------------------------------- the rigid-blade model and the equivalent hinge


def _equivalent_lag_rotor(rotor, inertia, first_moment, mass, stiffness):
    """The LagBlade rotor with the same support, in the same computing units."""
    return RotorCase(blade=LagBlade(mass=mass, first_moment=first_moment, inertia=inertia,
                                    lag_stiffness=stiffness),
                     support=rotor.support, blades=rotor.blades, rpm=rotor.rpm)


def _lag_roots(roots):
    return np.array([r.eigenvalue for r in roots])


def _among(ours, theirs):
    """The roots of ``ours`` (a superset) paired with each of ``theirs`` by an optimal
    assignment on their distances (any order, no ties decided by rounding)."""
    rows, columns = scipy.optimize.linear_sum_assignment(
        np.abs(np.asarray(theirs)[:, None] - np.asarray(ours)[None, :]))
    return np.asarray(ours)[columns[np.argsort(rows)]]


@pytest.mark.parametrize("blades", [3, 4])
def test_the_rigid_blade_model_on_the_support_is_the_lag_blade_rotor(blades):
    """The package's rigid blade (v = xζ, w = xβ, hinges at the axis, root springs for the
    rotating frequencies) in vacuo at θ = 0 without precone: its lag is the rigid lag blade
    with I = 1/3, S = 1/2, m_b = 1 (per m₀R³, m₀R², m₀R) and the spring ν² I Ω², and its
    flap does not couple; every lag root of the LagBlade rotor is a root of the elastic
    assembly."""
    nu = 0.62
    rotor = _rotor(Blade(lock_number=0.0, flap_frequency=1.08, lag_frequency=nu),
                   Options(model="rigid"), _support(2.5, 0.35, 0.02), blades=blades)
    lag = _equivalent_lag_rotor(rotor, 1.0 / 3.0, 0.5, 1.0, nu**2 / 3.0 * W0**2)
    for speed in (0.8, 1.0, 1.3):
        ours = _lag_roots(multiblade_stability(rotor, speed).roots)
        theirs = _lag_roots(multiblade_stability(lag, speed).roots)
        np.testing.assert_allclose(_among(ours, theirs), theirs, rtol=1e-10, atol=1e-13 * W0)


def test_a_one_mode_elastic_blade_is_its_equivalent_hinge_lag_blade():
    """One lag mode φ of the elastic blade (stiff flap and torsion, in vacuo, θ = 0, no
    precone) on the support is the rigid lag blade with the modal I = ∫mφ², S = ∫mφ and the
    modal stiffness: I and S from the basis' shapes and span weights, not from the
    residual."""
    blade = Blade(lock_number=0.0, lambda_lag=0.02, lambda_flap=0.5, kappa=5.0)
    rotor = _rotor(blade, Options(modes=1, torsion="elastic"), _support(2.0, 0.05))
    eq = build_equations(rotor.blade.case)
    phi = eq.basis.shape[0]
    weights = eq.basis.weights
    inertia, first_moment = float(np.sum(phi**2 * weights)), float(np.sum(phi * weights))
    matrices = blade_matrices(rotor.blade, W0)
    stiffness = matrices.stiffness[0, 0]
    np.testing.assert_allclose(matrices.mass[0, 0], inertia, rtol=1e-12)
    lag = _equivalent_lag_rotor(rotor, inertia, first_moment, 1.0, stiffness)
    ours = _lag_roots(multiblade_stability(rotor, 1.0).roots)
    theirs = _lag_roots(multiblade_stability(lag, 1.0).roots)
    np.testing.assert_allclose(_among(ours, theirs), theirs, rtol=1e-9, atol=1e-12 * W0)
    # The lag mode's frequency: ν Ω with ν² = K / I (per rev).
    nu = math.sqrt(stiffness / inertia) / W0
    assert 0.3 < nu < 1.0


def test_more_modes_move_the_band_by_the_flexibilitys_order():
    """The same soft in-plane blade (ν = 0.66) with 1 and 3 modes: the ground-resonance band's
    peak moves by the higher modes' share, a few per cent, not more (the one-mode rotor is
    the equivalent-hinge blade above). Near the coalescence the branch holds the lag and the
    hub in like shares, so its one name can be either."""
    peaks = []
    for modes in (1, 3):
        rotor = _rotor(Blade(lock_number=0.0, lambda_lag=0.02, lambda_flap=0.5, kappa=5.0),
                       Options(modes=modes, torsion="elastic"), _support(2.0, 0.6))
        sweep = rotor_sweep(rotor, np.linspace(0.6, 1.6, 21))
        (band,) = sweep.bands  # the regressing lag with the hub's forward whirl
        assert band.name in ("regressing lag", "hub forward whirl")
        peaks.append((band.peak_rpm, band.peak_real))
    assert peaks[1][0] == pytest.approx(peaks[0][0], rel=0.05)
    assert peaks[1][1] == pytest.approx(peaks[0][1], rel=0.1)


def test_coleman_feingold_band_edges_with_the_rigid_blade_model():
    """The rigid-blade model in vacuo on an isotropic undamped support: the band edges from
    the closed-form quartic (K − Mω²)(K' − I(ω − Ω)²) − (N/2)S²ω⁴ (docs/theory.md §18.3)
    with I = 1/3, S = 1/2, m_b = 1 and the spring K' = ν₀² I Ω₀² of the rotating frequency ν₀
    given at the nominal speed."""
    nu = 0.6
    rotor = _rotor(Blade(lock_number=0.0, flap_frequency=1.05, lag_frequency=nu),
                   Options(model="rigid"), _support(3.0, 0.3), blades=4)
    sweep = rotor_sweep(rotor, np.linspace(0.5, 2.0, 31))
    (band,) = [b for b in sweep.bands]
    assert band.name == "regressing lag"

    def discriminant(speed):
        omega = speed * W0
        hub = np.polynomial.Polynomial([0.3 * W0**2, 0.0, -(3.0 + 4 * 1.0)])
        lag = np.polynomial.Polynomial([nu**2 / 3 * W0**2 - omega**2 / 3, 2 * omega / 3,
                                        -1.0 / 3])
        p = hub * lag - np.polynomial.Polynomial([0, 0, 0, 0, 4 * 0.25 / 2])
        e, d, c, b, a = p.coef
        return _quartic_discriminant(a, b, c, d, e)

    for edge in (band.start_rpm, band.stop_rpm):
        exact = scipy.optimize.brentq(discriminant, edge - 0.02, edge + 0.02, xtol=1e-14,
                                      rtol=1e-15)
        assert edge == pytest.approx(exact, rel=1e-8)


# --------------------------------------------------------------------- limits and Floquet


def test_a_very_stiff_support_recovers_the_isolated_blades_roots():
    """The elastic blade in air at θ = 0.1 on a support K_h → ∞: every isolated root s
    [per rev] is a collective and a differential root, and s ± i a cyclic one (the fixed
    frame's ω >= 0 kept); the distance falls as 1/K_h."""
    case = Case(blade=Blade(lambda_lag=0.05, precone=0.03),
                options=Options(modes=2, torsion="elastic"))
    isolated = np.asarray(stability_at(case, 0.1).eigenvalues)
    isolated = np.concatenate([isolated, np.conj(isolated)])
    expected = np.concatenate([isolated, isolated + 1j, isolated - 1j])
    expected = np.where(expected.imag < 0, np.conj(expected), expected)

    def error(stiffness):
        rotor = RotorCase(blade=ElasticBlade(case, theta=0.1), support=_support(2.0, stiffness),
                          blades=4, rpm=1.0)
        roots = _per_rev(multiblade_stability(rotor, 1.0).roots)
        return max(np.min(np.abs(roots - s)) / abs(s) for s in expected)

    assert error(1e7) <= 1e-6
    assert 80.0 <= error(1e5) / error(1e7) <= 120.0


@pytest.mark.parametrize("speed", [0.9, 1.15])
def test_floquet_of_an_isotropic_elastic_case_equals_multiblade(speed):
    """Three identical elastic blades (in air, θ = 0.08, lag damping) on an isotropic damped
    support near its ground resonance: the monodromy matrix's multipliers are e^{λT} of the
    multiblade roots λ (both of each pair), so the real parts agree and the frequencies
    modulo Ω."""
    rotor = _rotor(Blade(lambda_lag=0.04, damping_lag=0.01, precone=0.02),
                   Options(modes=1, torsion="elastic"), _support(2.0, 0.06, 0.05),
                   theta=0.08, blades=3)
    roots = _per_rev(multiblade_stability(rotor, speed).roots, speed)
    roots = np.concatenate([roots, np.conj(roots[roots.imag > 0])])
    modes = floquet_modes(rotor, speed)
    exponents = modes.principal / (speed * W0)  # per rev of Ω, frequency modulo 1
    assert len(exponents) == len(roots)
    reference = np.exp(2 * math.pi * roots)
    paired = exponents[match(np.exp(2 * math.pi * exponents), reference)]
    np.testing.assert_allclose(paired.real, roots.real, rtol=0.0, atol=1e-8)
    turns = paired.imag - roots.imag
    np.testing.assert_allclose(turns - np.round(turns), 0.0, atol=1e-8)
    assert rotor_stability(rotor, speed).method == "multiblade"


def test_a_dissimilar_elastic_rotors_time_response_grows_at_the_floquet_exponent():
    """Four one-mode elastic blades, blade 1's lag damping removed, on an anisotropic
    damped support inside its band: Floquet (one revolution's monodromy) against the
    coupled periodic system integrated over 48 revolutions from a hub displacement, the
    envelope of the hub's excursion growing at the largest exponent's rate (the envelope
    sampled per 4-revolution window: 1 %)."""
    rotor = _rotor(Blade(lock_number=0.0, lambda_lag=0.02, lambda_flap=0.05, kappa=0.02,
                         damping_lag=0.01), Options(modes=1, torsion="elastic"),
                   _support(2.0, 0.6, 0.02, stiffness_y=0.75), dampers=(1,))
    assert rotor_stability(rotor, 1.0).method == "floquet"
    growth = max(float(v.real) for v in floquet_modes(rotor, 1.0).principal)
    assert growth / W0 > 0.02  # per rev: inside the band
    n = rotating_matrices(rotor, 1.0, 0.0)[0].shape[0]

    def rhs(t, z):
        M, C, K = rotating_matrices(rotor, 1.0, W0 * t)
        return np.concatenate([z[n:], np.linalg.solve(M, -K @ z[:n] - C @ z[n:])])

    period = 2 * math.pi / W0
    window, windows, per_rev = 4, 12, 24
    times = np.arange(window * windows * per_rev + 1) * period / per_rev
    start = np.zeros(2 * n)
    start[0] = start[1] = 1e-3
    solution = scipy.integrate.solve_ivp(rhs, (0, times[-1]), start, method="DOP853",
                                         t_eval=times, rtol=1e-10, atol=1e-15)
    hub = np.hypot(solution.y[0], solution.y[1])[:-1].reshape(windows, window * per_rev)
    envelope = np.log(hub.max(axis=1))
    late = (envelope[-1] - envelope[4]) / ((windows - 5) * window * period)
    assert late == pytest.approx(growth, rel=1e-2)


def test_a_conservative_rotor_outside_resonance_has_zero_real_parts():
    """In vacuo, θ = 0, no precone, no damping anywhere: the undeflected blade is
    conservative, and the rotor on its support too (the hub and the lag far apart)."""
    rotor = _rotor(Blade(lock_number=0.0, lambda_lag=0.05),
                   Options(modes=2, torsion="elastic"), _support(2.0, 2.0))
    for speed in (0.8, 1.2):
        roots = _per_rev(multiblade_stability(rotor, speed).roots, speed)
        assert np.max(np.abs(roots.real)) <= 1e-10 * np.max(np.abs(roots))


# ---------------------------------------------------------------- case files, command line

SECTIONS = ROOT / "examples" / "hingeless-soft-inplane-sections.csv"

SI_CASE = f"""name = "soft in-plane rotor"
sections = "{SECTIONS.as_posix()}"
modes = 2
[rotor]
radius = 5.5
rotor_speed = 40.0
blades = 4
air_density = 0.0
precone = 0.04
root_cutout = 0.55
{{rotor_extra}}
[support]
mass_x = 2500.0
mass_y = 2500.0
stiffness_x = 1.8e5
stiffness_y = 1.8e5
damping_x = 2000.0
damping_y = 2000.0
"""

ND_CASE = """name = "nondimensional rotor"
blades = 3
theta = 0.05
lambda_lag = 0.04
lock_number = 0.0
modes = 1
[support]
mass_x = 2.0
mass_y = 2.0
stiffness_x = 0.06
stiffness_y = 0.06
damping_x = 0.05
damping_y = 0.05
"""


def _write(tmp_path, text, name="rotor.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_an_si_hingeless_rotor_case_file(tmp_path):
    rotor = load_rotor_case(_write(tmp_path, SI_CASE.format(rotor_extra="theta = 0.05")))
    assert isinstance(rotor.blade, ElasticBlade)
    assert rotor.blades == 4 and rotor.rpm == pytest.approx(40.0 * 30 / math.pi)
    assert rotor.blade.theta == 0.05 and not rotor.nondimensional
    assert rotor.support.stiffness_x == 1.8e5  # SI as given
    m0, radius, speed = rotor.blade.scales
    assert (radius, speed) == (5.5, 40.0)
    blade = blade_matrices(rotor.blade, speed)
    # the blade's mass m₀R ∫m dx is the table's: ∫ mass dr over 0.55 ... 5.5 m [kg]
    rows = [line.split(",") for line in SECTIONS.read_text().splitlines()
            if line and not line.startswith("#")]
    r, mass = (np.array([float(row[rows[0].index(k)]) for row in rows[1:]])
               for k in ("r", "mass"))
    assert blade.total_mass == pytest.approx(np.trapezoid(mass, r), rel=2e-3)
    assert blade.labels == ("lag 1", "lag 2", "flap 1", "flap 2", "torsion 1", "torsion 2")


def test_a_nondimensional_rotor_case_file_and_its_units(tmp_path):
    rotor = load_rotor_case(_write(tmp_path, ND_CASE))
    assert rotor.nondimensional and rotor.rpm == 1.0 and rotor.blades == 3
    assert rotor.support.stiffness_x == pytest.approx(0.06 * W0**2, rel=1e-15)
    assert rotor.support.damping_x == pytest.approx(0.05 * W0, rel=1e-15)
    same = _rotor(Blade(lambda_lag=0.04, lock_number=0.0), Options(modes=1),
                  _support(2.0, 0.06, 0.05), theta=0.05, blades=3)
    a = _per_rev(multiblade_stability(rotor, 1.0).roots)
    b = _per_rev(multiblade_stability(same, 1.0).roots)
    np.testing.assert_allclose(a[match(a, b)], b, rtol=1e-12)
    result = runner.invoke(app, ["rotor", "--case", str(tmp_path / "rotor.toml"), "--rpm",
                                 "0.9:1.1:3", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["units"] == "nondimensional" and data["rpm"] == [0.9, 1.0, 1.1]
    first = data["roots"][1][0]
    assert first["frequency_hz"] is None
    ours = max(b.real for b in (multiblade_stability(rotor, 1.0).roots[0],))
    assert first["real"] == pytest.approx(ours / W0, rel=1e-9)
    text = runner.invoke(app, ["rotor", "--case", str(tmp_path / "rotor.toml")])
    assert text.exit_code == 0, text.output
    assert "speeds are Ω/Ω₀, real parts per rev of Ω₀" in text.stdout
    assert "real [per rev]" in text.stdout


@pytest.mark.parametrize("text, message", [
    (SI_CASE.format(rotor_extra="inoperative_dampers = [2]"),
     "no structural lag damping to remove"),
    (SI_CASE.format(rotor_extra="theta = 0.9"), "theta (the rotor's collective pitch)"),
    (SI_CASE.format(rotor_extra="") + "[blade]\nmass = 60.0\nfirst_moment = 110.0\n"
     "inertia = 300.0\n", "cannot be mixed with the hingeless blade's"),
    (SI_CASE.format(rotor_extra="").replace("blades = 4", "blades = 1"),
     "[rotor] blades must be an integer from 2"),
    (ND_CASE.replace("blades = 3\n", ""), "needs 'blades'"),
    ("theta = 0.1\n" + SI_CASE.format(rotor_extra=""), "goes in its [rotor] table"),
    (ND_CASE.replace("mass_y = 2.0\n", ""), "[support] needs the y axis"),
    (ND_CASE + "[sweep]\nparameter = 'theta'\n", "takes no [sweep] table"),
    ("[rotor]\nblades = 4\nrpm = 300.0\n[support]\nmass_x = 1.0\nmass_y = 1.0\n"
     "stiffness_x = 1.0\nstiffness_y = 1.0\n", "needs a [blade] table"),
])
def test_bad_rotor_case_files_get_one_line(tmp_path, text, message):
    path = _write(tmp_path, text)
    with pytest.raises((ParameterError, CaseFileError), match=None) as info:
        load_rotor_case(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
    result = runner.invoke(app, ["rotor", "--case", str(path)])
    assert result.exit_code == 2
    assert message in result.output and len(result.output.strip().splitlines()) == 1


def test_the_coupling_adds_nothing_to_a_deflected_blades_own_floor(tmp_path):
    """The sectioned soft in-plane blade in vacuo (centre of mass aft, pretwist, precone) is
    not exactly conservative at its deflected equilibrium in the model's ordering (its K is
    unsymmetric by ~3e-7 of its size): the rotor's real parts stay at the isolated blade's
    own level, the coupling rows (P = Bᵀ) adding none. The section-load shear of §17.2,
    whose tension is first order, gave real parts near 1e-3 1/s here."""
    text = SI_CASE.format(rotor_extra="").replace("damping_x = 2000.0", "damping_x = 0.0")
    text = text.replace("damping_y = 2000.0", "damping_y = 0.0").replace("1.8e5", "3.0e6")
    rotor = load_rotor_case(_write(tmp_path, text))  # undamped, the hub far from the lag
    matrices = blade_matrices(rotor.blade, rotor.rotor_speed)
    n = matrices.mass.shape[0]
    state = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.linalg.solve(matrices.mass, matrices.stiffness),
                       -np.linalg.solve(matrices.mass, matrices.damping)]])
    own = np.max(np.abs(scipy.linalg.eigvals(state).real))
    assert 1e-9 < own < 1e-5  # the floor is there, and small
    roots = multiblade_stability(rotor, rotor.rpm).roots
    assert np.max(np.abs([r.real for r in roots])) <= 1.5 * own


def test_theta_from_the_command_line_and_the_inoperative_damper(tmp_path):
    path = _write(tmp_path, SI_CASE.format(rotor_extra="") + "[damping]\nlag = 0.01\n")
    rotor = load_rotor_case(path)
    assert rotor.blade.has_damper and rotor.time_invariant
    dissimilar = dataclasses.replace(rotor, inoperative_dampers=(1,))
    assert not dissimilar.time_invariant
    on, off = (blade_matrices(rotor.blade, 40.0, damper=d) for d in (True, False))
    np.testing.assert_array_equal(on.mass, off.mass)
    assert np.max(np.abs(off.damping - on.damping)) > 0.0
    result = runner.invoke(app, ["rotor", "--case", str(path), "--theta", "0.06", "--json"])
    assert result.exit_code == 0, result.output
    at = json.loads(result.stdout)["roots"][0]
    pitched = rotor.replace(blade_theta=0.06)
    expected = multiblade_stability(pitched, pitched.rpm).roots
    assert sorted(r["real"] for r in at) == pytest.approx(sorted(r.real for r in expected),
                                                          rel=1e-9, abs=1e-12)
    bad = runner.invoke(app, ["rotor", "--case", str(path), "--theta", "0.7"])
    assert bad.exit_code == 2 and "theta" in bad.output
    rigid = runner.invoke(app, ["rotor", "--case",
                                str(ROOT / "examples" / "ground-resonance-articulated.toml"),
                                "--theta", "0.1"])
    assert rigid.exit_code == 2 and "rigid lag blade" in rigid.output


def test_growth_below_the_elastic_floor_is_reported_neutral_alike_by_rotor_and_map(tmp_path):
    """The undamped sectioned blade in vacuo grows at its model floor (~1e-8 Ω, below
    τ = 1e-6 Ω): ``hingeless rotor`` and the rotor map both count it neutral (the map used
    the rigid blades' round-off floor and called it unstable) and both flag it, with the
    isolated blade's own floor as the reference for the size of the growth."""
    from hingeless.analyses.rotor_sweep import ELASTIC_GROWTH_THRESHOLD
    from hingeless.studies.rotor_map import RotorAxis, rotor_map

    text = SI_CASE.format(rotor_extra="").replace("damping_x = 2000.0", "damping_x = 0.0")
    text = text.replace("damping_y = 2000.0", "damping_y = 0.0").replace("1.8e5", "3.0e6")
    path = _write(tmp_path, text)
    rotor = load_rotor_case(path)
    rpms = [rotor.rpm - 20.0, rotor.rpm]
    sweep = rotor_sweep(rotor, rpms)
    assert sweep.bands == ()
    slow = sweep.slow_growth
    omega = slow.rpm * math.pi / 30.0
    assert slow.threshold == pytest.approx(ELASTIC_GROWTH_THRESHOLD * omega, rel=1e-12)
    largest = max(root.real for point in sweep.points for root in point.roots)
    assert slow.real == largest and 1e-10 * omega < slow.real <= slow.threshold
    matrices = blade_matrices(rotor.blade, slow.rpm * math.pi / 30.0)
    n = matrices.mass.shape[0]
    state = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-np.linalg.solve(matrices.mass, matrices.stiffness),
                       -np.linalg.solve(matrices.mass, matrices.damping)]])
    own = np.max(scipy.linalg.eigvals(state).real)
    assert slow.real <= 1.5 * own  # the blade's own floor, the coupling adding none
    ds = rotor_map(rotor, [RotorAxis("support_damping", (0.0,))], rpms)
    assert not ds["unstable"].values.any() and ds["slow_growth"].values.all()
    assert json.loads(ds.attrs["growth_threshold"]) == {"multiblade": ELASTIC_GROWTH_THRESHOLD}
    runner = CliRunner()
    result = runner.invoke(app, ["rotor", "--case", str(path), "--rpm",
                                 f"{rpms[0]}:{rpms[1]}:2", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["slow_growth"]["name"] == slow.name
    result = runner.invoke(app, ["rotor", "--case", str(path), "--rpm",
                                 f"{rpms[0]}:{rpms[1]}:2"])
    assert "no unstable band" in result.stdout and "counted neutral" in result.stdout
    result = runner.invoke(app, ["rotor", "--case", str(path), "--rpm",
                                 f"{rpms[0]}:{rpms[1]}:2", "--grid", "support_damping=0"])
    assert result.exit_code == 0, result.output
    assert "0 of 1 grid points unstable" in result.stdout
    assert "neutral (below τ)" in result.stdout and "counted neutral" in result.stdout
    from matplotlib.figure import Figure

    from hingeless.plots.rotor_map import plot_rotor_map

    drawn = plot_rotor_map(ds, Figure().subplots())
    assert drawn["unstable"] == 0 and drawn["slow_growth"] == 1
