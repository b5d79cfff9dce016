"""The elastic blade on a moving hub (issue 20, docs/theory.md §17).

The hub's in-plane acceleration a = (a_X, a_Y) in the rotating hub frame [Ω²R] is an input of
the one residual beside θ and λ; the root shear (the force the blade applies on the hub) comes
from the same pass. Checked here against independent values: the rigid-hub limit bit for bit,
the input matrix ∂R/∂a and the root shear's derivatives against complex steps, the input
matrix against the modes' participations ∫mψ, the static lag response to a uniform body force
in closed form, the root shear of a rigid blade (Newton's third law with the rotating frame's
centrifugal and Coriolis parts), a lockstep stack with hub inputs, and the multiblade pieces of
:func:`hingeless.model.hub.hub_coupling` (an immovable hub gives the isolated blade's roots; a
stiff rotor on a spring moves as one mass).
"""

import dataclasses

import numpy as np
import pytest
import scipy.linalg

from hingeless.analyses.equilibrium import solve_equilibrium
from hingeless.model.equations import BladeEquations
from hingeless.model.hub import (hub_coupling, hub_linearization, root_shear,
                                 root_shear_linearization)
from hingeless.model.parameters import Blade, Options
from hingeless.model.sections import Sections
from hingeless.model.stacking import stack_equations

STEP = 1e-30  # complex step
THETA, INFLOW = 0.1, 0.03


def tapered(**extra):
    k1, km = np.array([0.3, 0.1]), np.array([1.3, 0.8])
    return Sections(r=(0.1, 1.0), mass=(1.7, 0.5), flap_stiffness=(3.0, 0.4),
                    lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7), chord=(1.2, 0.8),
                    mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                    mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)), tension_radius=(1.2, 0.9),
                    **extra)


BLADES = {
    "uniform, precone": (Blade(precone=0.05), Options(torsion="elastic")),
    "uniform, Greenberg, damping": (Blade(precone=0.03, damping_lag=0.02),
                                    Options(torsion="elastic", aero="greenberg")),
    "table, offsets, pretwist, precone": (
        Blade(sections=tapered(cg_offset=(0.002, -0.001), aero_offset=(0.001, 0.002),
                               twist=(0.1, -0.1)), root_cutout=0.1, precone=0.04),
        Options(modes=3, torsion="elastic")),
    "rigid": (Blade(flap_frequency=1.1, lag_frequency=0.7, precone=0.02),
              Options(model="rigid")),
}


@pytest.fixture(params=list(BLADES), scope="module")
def equations(request):
    return BladeEquations(*BLADES[request.param])


def _state(eq, seed=0):
    rng = np.random.default_rng(seed)
    return [0.01 * rng.standard_normal(eq.size) for _ in range(3)]


def test_a_hub_at_rest_is_bit_for_bit_the_rigid_hub(equations):
    q, qd, qdd = _state(equations)
    for args in ((q,), (q, qd), (q, qd, qdd)):
        alone = equations.residual(*args, theta=THETA, inflow=INFLOW)
        at_rest = equations.residual(*args, theta=THETA, inflow=INFLOW, hub=np.zeros(2))
        assert np.array_equal(alone, at_rest)
    old = equations.linearization(q[None], THETA, INFLOW, with_theta=True)
    new, columns = hub_linearization(equations, q[None], THETA, INFLOW, with_theta=True)
    for name in ("residual", "stiffness", "inflow_column", "theta_column", "damping", "mass"):
        assert np.array_equal(getattr(old, name), getattr(new, name)), name
    assert columns.shape == (1, equations.size, 2)


def test_input_matrix_against_complex_steps(equations):
    q, qd, _ = _state(equations, 1)
    hub = np.array([0.03, -0.02])
    lin, columns = hub_linearization(equations, q[None], THETA, INFLOW, hub=hub)
    plain = equations.residual(q, theta=THETA, inflow=INFLOW, hub=hub)
    assert np.allclose(lin.residual[0], plain, rtol=0.0, atol=1e-14)
    for j in range(2):
        step = np.zeros(2, complex)
        step[j] = 1j * STEP
        column = equations.residual(q, theta=THETA, inflow=INFLOW, hub=hub + step).imag / STEP
        assert np.max(np.abs(column - columns[0, :, j])) <= 1e-12 * max(
            1.0, np.max(np.abs(column)))


def test_root_shear_derivatives_against_complex_steps(equations):
    q, _, _ = _state(equations, 2)
    n, hub = equations.size, np.array([-0.01, 0.04])
    jets = root_shear_linearization(equations, q, THETA, INFLOW, hub=hub)
    zero = np.zeros(n)
    assert np.allclose(jets.value[0], root_shear(equations, q, theta=THETA, inflow=INFLOW,
                                                 hub=hub), rtol=0.0, atol=1e-14)
    for j in range(n):
        step = np.zeros(n, complex)
        step[j] = 1j * STEP
        for derivative, args in ((jets.coordinates, (q + step,)), (jets.rates, (q, step)),
                                 (jets.accelerations, (q, zero, step))):
            column = root_shear(equations, *args, theta=THETA, inflow=INFLOW,
                                hub=hub).imag / STEP
            assert np.max(np.abs(column - derivative[0, :, j])) <= 1e-12
    for j in range(2):
        step = np.zeros(2, complex)
        step[j] = 1j * STEP
        column = root_shear(equations, q, theta=THETA, inflow=INFLOW,
                            hub=hub + step).imag / STEP
        assert np.max(np.abs(column - jets.hub[0, :, j])) <= 1e-12


def _masses(eq):
    """m at the nodes and the span weights, independent of the residual."""
    mass = eq.properties.mass if eq.properties is not None else np.ones_like(eq.basis.x)
    return mass, eq.basis.weights


def test_input_matrix_is_the_modes_participation():
    """At q = 0 a uniform in-plane body force −m a works on the shapes alone:
    ∂R_lag/∂a_Y = ∫mψ_i, ∂R_flap/∂a_X = −s_p ∫mψ_i, the rest zero (in vacuo; a centre of
    mass off the elastic axis adds its moments, checked by the complex steps above)."""
    for blade, options in BLADES.values():
        if blade.sections is not None:
            blade = dataclasses.replace(blade, sections=tapered())
        eq = BladeEquations(dataclasses.replace(blade, lock_number=0.0), options)
        mass, weights = _masses(eq)
        participation = eq.basis.shape @ (mass * weights)
        nb = eq.nb
        b = hub_linearization(eq, np.zeros((1, eq.size)), 0.0, 0.0)[1][0]
        sp = np.sin(blade.precone)
        expected = np.zeros((eq.size, 2))
        expected[:nb, 1] = participation
        expected[nb:2 * nb, 0] = -sp * participation
        assert np.allclose(b, expected, rtol=0.0, atol=1e-14)


def test_static_lag_response_to_a_uniform_body_force():
    """A constant a_Y on the in-vacuo blade at θ = 0 is the distributed lag load −m a_Y: to
    first order in a the static lag response is V = −a_Y K_vv⁻¹ P with the modes'
    participations P_i = ∫mψ_i dx and K_vv the lag block of the rotating blade's stiffness at
    q = 0 (one mode: V₁ = −a_Y ∫ψ₁ / K₁₁); the flap does not move."""
    for modes in (1, 3):
        eq = BladeEquations(Blade(lock_number=0.0), Options(modes=modes))
        nb = eq.nb
        participation = eq.basis.shape @ eq.basis.weights
        lag_block = eq.linearize(np.zeros(eq.size), 0.0, 0.0)[2][:nb, :nb]
        for a in (1e-4, -2e-4):
            hub = np.array([0.0, a])
            q = np.zeros(eq.size)
            for _ in range(20):  # Newton on R(q; a) = 0 with the exact K
                lin = eq.linearization(q[None], 0.0, 0.0, hub=hub)
                q = q - np.linalg.solve(lin.stiffness[0], lin.residual[0])
            closed = -a * np.linalg.solve(lag_block, participation)
            assert np.max(np.abs(q[:nb] - closed)) <= 1e-6 * np.max(np.abs(closed))
            assert np.max(np.abs(q[nb:])) <= 1e-12


def test_root_shear_of_the_undeflected_blade_is_the_rotating_frames_and_minus_m_a():
    """At q = 0 in vacuo: F_X = c_p ∫m x − M a_X (the centrifugal pull less the blade's
    inertia), F_Y = −M a_Y: Newton's third law with M = ∫m, the blade's mass (the centre of
    mass on the elastic axis: an offset x_I adds its in-plane centrifugal ∫m x_I ...)."""
    for blade, options in BLADES.values():
        if blade.sections is not None:
            blade = dataclasses.replace(blade, sections=tapered())
        eq = BladeEquations(dataclasses.replace(blade, lock_number=0.0), options)
        mass, weights = _masses(eq)
        total, first = np.sum(mass * weights), np.sum(mass * weights * eq.basis.x)
        for a in ((0.0, 0.0), (0.03, -0.02), (-0.1, 0.05)):
            shear = root_shear(eq, np.zeros(eq.size), theta=0.0, inflow=0.0, hub=a)
            expected = [np.cos(blade.precone) * first - total * a[0], -total * a[1]]
            assert np.allclose(shear, expected, rtol=0.0, atol=1e-14)
    # The tapered table's mass and first moment in closed form (linear m from 1.7 to 0.5).
    eq = BladeEquations(*BLADES["table, offsets, pretwist, precone"])
    mass, weights = _masses(eq)
    assert np.isclose(np.sum(mass * weights), 0.99, rtol=1e-13)


def test_rigid_blade_root_shear_in_closed_form():
    """The rigid blade v = xζ (no precone, in vacuo): the hub feels
    F_X = S(1 + 2ζ̇) − M a_X (centrifugal pull and the radial Coriolis force of the lag rate),
    F_Y = −S(ζ̈ − ζ) + 2S(ζζ̇ + ββ̇) − M a_Y (the lag inertia, the centrifugal in-plane
    component of a lagged blade, the Coriolis force of the foreshortening rate
    u̇ = −x(ζζ̇ + ββ̇)), S = ∫mx = 1/2, M = 1."""
    eq = BladeEquations(Blade(flap_frequency=1.1, lag_frequency=0.7, lock_number=0.0),
                        Options(model="rigid"))
    rng = np.random.default_rng(3)
    for _ in range(5):
        (z, b), (zd, bd), (zdd, bdd) = 0.1 * rng.standard_normal((3, 2))
        a = 0.1 * rng.standard_normal(2)
        shear = root_shear(eq, [z, b], [zd, bd], [zdd, bdd], theta=0.0, inflow=0.0, hub=a)
        expected = [0.5 * (1.0 + 2.0 * zd) - a[0], -0.5 * (zdd - z) + (z * zd + b * bd) - a[1]]
        assert np.allclose(shear, expected, rtol=0.0, atol=1e-14)


def test_a_stiff_blade_at_equilibrium_under_hub_acceleration():
    """A very stiff elastic blade in equilibrium under a (Newton): the root shear tends to the
    rigid blade's c_p/2 − a_X, −a_Y as the stiffness grows."""
    blade = Blade(lock_number=0.0, precone=0.05, lambda_lag=1e6, lambda_flap=1e6)
    eq = BladeEquations(blade, Options())
    hub = np.array([0.2, -0.3])
    q = np.zeros(eq.size)
    for _ in range(10):
        lin = eq.linearization(q[None], 0.0, 0.0, hub=hub)
        q = q - np.linalg.solve(lin.stiffness[0], lin.residual[0])
    shear = root_shear(eq, q, theta=0.0, inflow=0.0, hub=hub)
    assert np.allclose(shear, [0.5 * np.cos(0.05) - 0.2, 0.3], rtol=0.0, atol=1e-6)


def test_a_lockstep_stack_takes_hub_inputs_with_no_stacking_edit():
    """stack_equations knows nothing of the hub: the acceleration is an operating-point
    input, one (a_X, a_Y) per row, like θ and λ."""
    points = [BladeEquations(Blade(lambda_lag=lag, precone=0.04), Options(torsion="elastic"))
              for lag in (0.08, 0.15, 0.3)]
    stacked = stack_equations(points)
    n = stacked.size
    rng = np.random.default_rng(4)
    q = 0.01 * rng.standard_normal((3, n))
    theta, inflow = np.array([0.05, 0.1, 0.15]), np.array([0.02, 0.03, 0.04])
    hub = 0.05 * rng.standard_normal((3, 2))
    together = stacked.residual(q, theta=theta, inflow=inflow, hub=hub)
    lin, columns = hub_linearization(stacked, q, theta, inflow, hub=hub)
    shears = root_shear(stacked, q, theta=theta, inflow=inflow, hub=hub)
    def close(a, b):  # the lockstep tests' measure, tighter: of the largest value
        assert np.max(np.abs(a - b)) <= 1e-13 * max(1.0, np.max(np.abs(b)))

    for p, eq in enumerate(points):
        close(together[p], eq.residual(q[p], theta=theta[p], inflow=inflow[p], hub=hub[p]))
        one, one_columns = hub_linearization(eq, q[p][None], theta[p], inflow[p], hub=hub[p])
        close(columns[p], one_columns[0])
        close(lin.stiffness[p], one.stiffness[0])
        close(shears[p], root_shear(eq, q[p], theta=theta[p], inflow=inflow[p], hub=hub[p]))


def _cyclic_roots(coupling, blades, hub_mass, hub_damping, hub_stiffness):
    """Eigenvalues of the cyclic (1c, 1s) blade modes coupled with an isotropic hub, in the
    fixed frame: the complex multiblade coordinate Q = (2/N)Σ_k q_k e^{iψ_k} and the hub's
    Z = X + iY (docs/theory.md §17.4), N ≥ 3."""
    c = coupling
    n = c.mass.shape[0]
    b = c.input[:, 0] - 1j * c.input[:, 1]                 # B_X − iB_Y
    rows = [g[0] + 1j * g[1] for g in (c.shear_coordinates, c.shear_rates,
                                       c.shear_accelerations)]
    fa = c.shear_input
    g = 0.5 * ((fa[0, 0] + 1j * fa[1, 0]) - 1j * (fa[0, 1] + 1j * fa[1, 1]))
    half = 0.5 * blades
    mass = np.zeros((n + 1, n + 1), complex)
    damping = np.zeros_like(mass)
    stiffness = np.zeros_like(mass)
    mass[:n, :n], mass[:n, n] = c.mass, b
    damping[:n, :n] = c.damping - 2j * c.mass
    stiffness[:n, :n] = c.stiffness - 1j * c.damping - c.mass
    mass[n, :n] = -half * rows[2]
    damping[n, :n] = -half * (rows[1] - 2j * rows[2])
    stiffness[n, :n] = -half * (rows[0] - 1j * rows[1] - rows[2])
    mass[n, n] = hub_mass - blades * g
    damping[n, n], stiffness[n, n] = hub_damping, hub_stiffness
    size = n + 1
    left = np.block([[np.eye(size), np.zeros((size, size))], [np.zeros((size, size)), mass]])
    right = np.block([[np.zeros((size, size)), np.eye(size)], [-stiffness, -damping]])
    return scipy.linalg.eigvals(right, left)


def test_an_immovable_hub_gives_the_isolated_blades_roots():
    """The cyclic modes on an infinitely stiff support: every isolated root s of the blade
    appears in the fixed frame at s + i (advancing 1 + ω, regressing 1 − ω, per rev)."""
    blade, options = Blade(lambda_lag=0.1), Options(modes=2, torsion="elastic")
    eq = BladeEquations(blade, options)
    state = solve_equilibrium(eq, 0.1)
    coupling = hub_coupling(eq, state.coordinates, 0.1, state.inflow)
    n = eq.size
    left = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), coupling.mass]])
    right = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-coupling.stiffness, -coupling.damping]])
    isolated = scipy.linalg.eigvals(right, left) + 1j

    def error(stiffness):  # the largest relative distance of an isolated root
        coupled = _cyclic_roots(coupling, 3, 1.0, 0.0, stiffness)
        return max(np.min(np.abs(coupled - root)) / abs(root) for root in isolated)

    # The support's stiffness to infinity: the error falls as 1/K (to 1e-7 at K = 1e8).
    assert error(1e8) <= 2e-7
    assert 80.0 <= error(1e6) / error(1e8) <= 120.0


def test_a_stiff_rotor_on_a_spring_moves_as_one_mass():
    """Very stiff blades (in vacuo) on an isotropic spring: the hub's mode is the whole
    rotor's, Z ∝ e^{iωt}, ω² = K/(M_h + N M_b), M_b = ∫m the blade's mass; it checks the
    signs of B, the root-shear rows and ∂F/∂a."""
    blade = Blade(lock_number=0.0, lambda_lag=1e6, lambda_flap=1e6, precone=0.03)
    eq = BladeEquations(blade, Options(modes=2))
    coupling = hub_coupling(eq, np.zeros(eq.size), 0.0, 0.0)
    np.testing.assert_allclose(coupling.shear_input, -np.eye(2), atol=1e-14)
    for blades, hub_mass, spring in ((3, 2.0, 0.3), (4, 1.0, 0.05)):
        roots = _cyclic_roots(coupling, blades, hub_mass, 0.0, spring)
        expected = np.sqrt(spring / (hub_mass + blades * 1.0))
        slow = roots[np.argsort(np.abs(roots))[:2]]
        assert np.allclose(np.sort(slow.imag), [-expected, expected], rtol=1e-4)
        assert np.max(np.abs(slow.real)) <= 1e-10
