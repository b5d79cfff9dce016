"""The hub's velocity in the air loads (issue 20, docs/theory.md §17.5).

The hub's in-plane velocity v = (v_X, v_Y) in the rotating hub frame [ΩR] is the residual's
second hub input (``hub_velocity=``), seen by the air only. Checked against independent
values: complex steps of the residual and the root shear against the jets' B_v = ∂R/∂v and
∂F/∂v; closed forms from blade-element theory (steady strip theory, uniform blade) of ∂F/∂v
on an undeflected preconed blade and of the rigid blade's B_v, and of ∂F/∂v of the coned and
lagged rigid blade at its own equilibrium; the rotor's hub damping, −N times the isotropic part
of ∂F/∂v, against the hover H-force derivative H_μ of blade-element theory; Floquet against
multiblade with the velocity terms; the periodic assembly's hub rows against the multiblade
ones at every azimuth; the absent input bit for bit, nothing changed in vacuo; the case key
and the command line's ``--hub-air``.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hingeless.analyses.analysis import equilibrium_at
from hingeless.analyses.elastic_hub import elastic_hub_matrices
from hingeless.analyses.ground_resonance import (_PeriodicSystem, floquet_modes,
                                                 isotropic_part, multiblade_matrices,
                                                 multiblade_stability)
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.equations import BladeEquations
from hingeless.model.hub import hub_coupling, hub_linearization, root_shear, \
    root_shear_linearization
from hingeless.model.parameters import Blade, Case, Options
from hingeless.model.rotor import (NONDIMENSIONAL_ROTOR_SPEED, ElasticBlade, RotorCase,
                                   Support, load_rotor_case)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from roots import match  # noqa: E402
from test_hub import BLADES  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
W0 = NONDIMENSIONAL_ROTOR_SPEED
STEP = 1e-30
THETA, INFLOW = 0.1, 0.03
GAUSS = np.polynomial.legendre.leggauss(8)
runner = CliRunner()


def _span_integral(values):
    """∫₀¹ f(x) dx by 8-point Gauss–Legendre of f given as a function (exact for the
    polynomials of the closed forms)."""
    nodes, weights = GAUSS
    x = 0.5 * (nodes + 1.0)
    return 0.5 * float(np.sum(weights * values(x)))


# ------------------------------------------------------------- derivatives: complex steps


@pytest.mark.parametrize("name", list(BLADES))
def test_the_velocity_input_matrices_against_complex_steps(name):
    """B_v = ∂R/∂v and ∂F/∂v of the jets against complex steps of the plain residual and
    root shear, at a deflected state, every blade of test_hub (precone, Greenberg, a section
    table with offsets and pretwist, the rigid model)."""
    eq = BladeEquations(*BLADES[name])
    q = 0.05 * np.random.default_rng(3).standard_normal(eq.size)
    _, _, velocity = hub_linearization(eq, q[None], THETA, INFLOW, with_velocity=True)
    shear = root_shear_linearization(eq, q[None], THETA, INFLOW).velocity[0]
    for j in range(2):
        step = np.zeros(2, dtype=complex)
        step[j] = 1j * STEP
        rows = eq.residual(q.astype(complex), theta=THETA, inflow=INFLOW,
                           hub_velocity=step).imag / STEP
        force = root_shear(eq, q.astype(complex), theta=THETA, inflow=INFLOW,
                           hub_velocity=step).imag / STEP
        assert np.max(np.abs(rows)) > 1e-4  # the air sees the hub's velocity
        np.testing.assert_allclose(velocity[0][:, j], rows, rtol=0.0,
                                   atol=1e-10 * np.max(np.abs(rows)))
        np.testing.assert_allclose(shear[:, j], force, rtol=0.0,
                                   atol=1e-10 * np.max(np.abs(force)))


@pytest.mark.parametrize("name", list(BLADES))
def test_no_velocity_is_the_residual_without_it_bit_for_bit(name):
    """v = 0 given adds exact zeros: the residual and the root shear are those without the
    input, bit for bit, with rates and accelerations; in vacuo B_v and ∂F/∂v are zero."""
    eq = BladeEquations(*BLADES[name])
    rng = np.random.default_rng(4)
    q, qd, qdd = (0.05 * rng.standard_normal(eq.size) for _ in range(3))
    kwargs = dict(theta=THETA, inflow=INFLOW, hub=(0.01, -0.02))
    assert np.array_equal(eq.residual(q, qd, qdd, **kwargs),
                          eq.residual(q, qd, qdd, hub_velocity=np.zeros(2), **kwargs))
    assert np.array_equal(root_shear(eq, q, qd, qdd, **kwargs),
                          root_shear(eq, q, qd, qdd, hub_velocity=np.zeros(2), **kwargs))
    blade, options = BLADES[name]
    vacuum = BladeEquations(dataclasses.replace(blade, lock_number=0.0), options)
    coupling = hub_coupling(vacuum, q, THETA, 0.0)
    assert not np.any(coupling.velocity_input) and not np.any(coupling.shear_velocity)


# ---------------------------------------------------------------------- closed forms


def _undeflected_closed_form(lock, drag_ratio, precone, theta, inflow):
    """Steady strip theory on a uniform undeflected blade with precone β_p, the hub moving
    at (v_X, v_Y): U_T = c x + v_Y, U_P = λ c − s v_X (docs/theory.md §17.5), f_lag =
    −g(U_P(U_T θ − U_P) + δU_T²), f_flap = g(U_T(U_T θ − U_P) − δ U_T U_P), g = γ/6, δ =
    c_d/a. Returns ∂F/∂v (F_X = −s ∫f_flap, F_Y = ∫f_lag) and the rigid blade's B_v (rows
    −∫x f_lag, −∫x f_flap, hinges at the axis) in closed form."""
    g, d, c, s = lock / 6.0, drag_ratio, math.cos(precone), math.sin(precone)
    lam = inflow
    shear = np.array([[-s * s * g * (1 + d) * c / 2, -s * g * (c * theta - lam * c * (1 + d))],
                      [s * g * (c * theta / 2 - 2 * lam * c), -g * (lam * c * theta + d * c)]])
    rows = np.array([[-s * g * (c * theta / 3 - lam * c),
                      g * (lam * c * theta / 2 + 2 * d * c / 3)],
                     [-s * g * (1 + d) * c / 3,
                      -g * (2 * c * theta / 3 - lam * c * (1 + d) / 2)]])
    return shear, rows


@pytest.mark.parametrize("model", ["elastic", "rigid"])
def test_the_air_shear_of_an_undeflected_preconed_blade_in_closed_form(model):
    """q = 0, precone 0.05, steady strip theory, uniform blade: ∂F/∂v from blade-element
    theory (radial: the lift's precone share; tangential: the induced and profile drag),
    and for the rigid blade its B_v rows, to 1e-12."""
    blade = Blade(lock_number=7.0, precone=0.05, drag_coefficient=0.012, lift_slope=5.8,
                  flap_frequency=1.1, lag_frequency=0.7)
    options = (Options(model="rigid", aero="steady") if model == "rigid"
               else Options(modes=3, aero="steady", torsion="rigid"))
    eq = BladeEquations(blade, options)
    shear, rows = _undeflected_closed_form(7.0, 0.012 / 5.8, 0.05, THETA, INFLOW)
    q = np.zeros(eq.size)
    np.testing.assert_allclose(root_shear_linearization(eq, q[None], THETA, INFLOW)
                               .velocity[0], shear, rtol=0.0, atol=1e-12)
    # The hover H-force derivative of blade-element theory (no precone, flapping held):
    # the hub damping N/2 g(λθ + δ), i.e. C_H/(σaμ) = (λθ + c_d/a)/4.
    flat, _ = _undeflected_closed_form(7.0, 0.012 / 5.8, 0.0, THETA, INFLOW)
    level = BladeEquations(dataclasses.replace(blade, precone=0.0), options)
    F_v = root_shear_linearization(level, q[None], THETA, INFLOW).velocity[0]
    damping = -4 * isotropic_part(F_v)  # four blades, per m₀ΩR
    g, d = 7.0 / 6.0, 0.012 / 5.8
    np.testing.assert_allclose(damping, 2.0 * g * (INFLOW * THETA + d) * np.eye(2),
                               rtol=1e-12)
    np.testing.assert_allclose(F_v, flat, rtol=0.0, atol=1e-12)
    if model == "rigid":
        _, _, velocity = hub_linearization(eq, q[None], THETA, INFLOW, with_velocity=True)
        np.testing.assert_allclose(velocity[0], rows, rtol=0.0, atol=1e-12)


def _rigid_rotor(hub_air=True, *, lock=6.0, theta=0.12, flap=1.15, lag=0.75, blades=4):
    case = Case(name="rigid", blade=Blade(lock_number=lock, flap_frequency=flap,
                                          lag_frequency=lag, drag_coefficient=0.01),
                options=Options(model="rigid", aero="steady"))
    support = Support(mass_x=3.0, mass_y=3.0, stiffness_x=0.5 * W0**2,
                      stiffness_y=0.5 * W0**2, damping_x=0.05 * W0, damping_y=0.05 * W0)
    return RotorCase(blade=ElasticBlade(case, theta=theta, hub_air=hub_air),
                     support=support, blades=blades, rpm=1.0)


def test_the_coned_lagged_rigid_blades_air_shear_and_the_rotors_hub_damping():
    """The rigid blade at its own equilibrium (β₀, ζ₀, λ from the package's solver): ∂F/∂v
    from blade-element theory with U_T = x(1 − β₀²/2) + v_Y − ζ₀v_X, U_P = λ + xζ₀β₀ − β₀v_X,
    F_X = −∫(ζ₀f_lag + β₀f_flap), F_Y = (1 − ζ₀²/2)∫f_lag (1e-12); and the rotor's hub
    damping with the air on the hub less that without it, −N times the isotropic part of
    ∂F/∂v in m₀ΩR (the multiblade assembly, 1e-12 relative), positive."""
    rotor = _rigid_rotor()
    case = rotor.blade.case
    state = equilibrium_at(case, rotor.blade.theta)
    lag, flap = state.coordinates
    lam, theta = state.inflow, rotor.blade.theta
    g, d = case.blade.lock_number / 6.0, case.blade.drag_coefficient / case.blade.lift_slope
    a = 1.0 - 0.5 * flap**2

    def U_T(x):
        return a * x

    def U_P(x):
        return lam + x * lag * flap

    def L_T(x):
        return -g * (U_P(x) * theta + 2 * d * U_T(x))

    def L_P(x):
        return -g * (U_T(x) * theta - 2 * U_P(x))

    def F_T(x):
        return g * (2 * U_T(x) * theta - U_P(x) - d * U_P(x))

    def F_P(x):
        return -g * (1 + d) * U_T(x)

    # dU_T/dv = (−ζ₀, 1), dU_P/dv = (−β₀, 0)
    lag_load = [_span_integral(lambda x: -lag * L_T(x) - flap * L_P(x)), _span_integral(L_T)]
    flap_load = [_span_integral(lambda x: -lag * F_T(x) - flap * F_P(x)), _span_integral(F_T)]
    expected = np.array([[-(lag * lag_load[j] + flap * flap_load[j]) for j in range(2)],
                         [(1 - 0.5 * lag**2) * lag_load[j] for j in range(2)]])
    equations = BladeEquations(case.blade, case.options)
    shear = root_shear_linearization(equations, state.coordinates[None], theta, lam)
    np.testing.assert_allclose(shear.velocity[0], expected, rtol=0.0, atol=1e-12)

    on = multiblade_matrices(rotor, 1.0)[1][:2, :2]
    off = multiblade_matrices(dataclasses.replace(
        rotor, blade=dataclasses.replace(rotor.blade, hub_air=False)), 1.0)[1][:2, :2]
    hub_damping = -rotor.blades * isotropic_part(expected) * W0  # m₀ΩR, m₀ = R = 1
    np.testing.assert_allclose(on - off, hub_damping, rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(hub_damping)))
    assert hub_damping[0, 0] > 0.0  # the hovering rotor damps the hub's translation


# ------------------------------------------------------------------- the assemblies


def _elastic_rotor(hub_air=True, blades=3):
    case = Case(name="elastic", blade=Blade(lambda_lag=0.04, damping_lag=0.01, precone=0.02,
                                            lock_number=8.0),
                options=Options(modes=1, torsion="elastic"))
    support = Support(mass_x=0.3, mass_y=0.3, stiffness_x=0.06 * W0**2,
                      stiffness_y=0.06 * W0**2, damping_x=0.005 * W0, damping_y=0.005 * W0)
    return RotorCase(blade=ElasticBlade(case, theta=0.08, hub_air=hub_air), support=support,
                     blades=blades, rpm=1.0)


@pytest.mark.parametrize("speed", [0.9, 1.15])
def test_floquet_equals_multiblade_with_the_air_on_the_hub(speed):
    """Three identical elastic blades in air (θ = 0.08, Greenberg, lag damping) on a light
    isotropic damped support, the hub's velocity in the air loads: the monodromy matrix's
    multipliers are e^{λT} of the multiblade roots (real parts and frequencies modulo Ω to
    1e-8 per rev), and the velocity terms move the roots by far more than that."""
    rotor = _elastic_rotor()
    roots = np.array([r.eigenvalue for r in multiblade_stability(rotor, speed).roots])
    without = np.array([r.eigenvalue for r in multiblade_stability(
        _elastic_rotor(hub_air=False), speed).roots])
    roots, without = roots / (speed * W0), without / (speed * W0)
    assert np.max(np.abs(roots - without[match(without, roots)])) > 1e-4
    roots = np.concatenate([roots, np.conj(roots[roots.imag > 0])])
    exponents = floquet_modes(rotor, speed).principal / (speed * W0)
    assert len(exponents) == len(roots)
    paired = exponents[match(np.exp(2 * math.pi * exponents), np.exp(2 * math.pi * roots))]
    np.testing.assert_allclose(paired.real, roots.real, rtol=0.0, atol=1e-8)
    turns = paired.imag - roots.imag
    np.testing.assert_allclose(turns - np.round(turns), 0.0, atol=1e-8)


@pytest.mark.parametrize("blades", [3, 4, 5])
def test_the_periodic_hub_rows_are_the_multiblade_ones_at_every_azimuth(blades):
    """With N >= 3 equally spaced blades the hub's velocity rows Σ_k R(ψ_k) F_v R(ψ_k)ᵀ of
    the periodic assembly are constant, the multiblade assembly's (1e-12); the blade's rows
    are B_v rotated by its azimuth."""
    rotor = _elastic_rotor(blades=blades)
    multiblade = multiblade_matrices(rotor, 1.0)[1][:2, :2]
    system = _PeriodicSystem(rotor, 1.0)
    blade = elastic_hub_matrices(rotor.blade, W0)
    for azimuth in np.linspace(0.0, 2 * math.pi, 7):
        C = system.matrices(azimuth)[1]
        np.testing.assert_allclose(C[:2, :2], multiblade, rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(multiblade)))
        c, s = math.cos(azimuth), math.sin(azimuth)
        n = blade.mass.shape[0]
        np.testing.assert_allclose(C[2:2 + n, :2],
                                   blade.velocity_input @ np.array([[c, s], [-s, c]]),
                                   rtol=0.0, atol=1e-14)


def test_in_vacuo_nothing_changes():
    """Lock number 0: the blade's matrices and the rotor's with and without the air on
    the hub are identical, bit for bit."""
    rotor = _elastic_rotor()
    vacuum = rotor.replace(blade_case=rotor.blade.case.replace(lock_number=0.0))
    off = vacuum.replace(blade_hub_air=False)
    assert elastic_hub_matrices(vacuum.blade, W0).velocity_input is None
    for a, b in zip(multiblade_matrices(vacuum, 1.0)[:3], multiblade_matrices(off, 1.0)[:3]):
        assert np.array_equal(a, b)


# -------------------------------------------------------------- case file, command line


def test_the_case_key_and_the_command_line(tmp_path):
    example = ROOT / "examples" / "ground-resonance-hingeless.toml"
    assert load_rotor_case(example).blade.hub_air is True
    text = example.read_text().replace("theta = 0.1 ", "theta = 0.1\nhub_air = false ")
    path = tmp_path / "off.toml"
    path.write_text(text.replace('"hingeless-soft', f'"{ROOT / "examples"}/hingeless-soft'))
    assert load_rotor_case(path).blade.hub_air is False
    result = runner.invoke(app, ["rotor", "--case", str(example), "--rpm", "380",
                                 "--hub-air", "off"])
    assert result.exit_code == 0, result.output
    assert "hub_air off" in result.output.splitlines()[0]
    from_file = runner.invoke(app, ["rotor", "--case", str(path), "--rpm", "380"])
    assert from_file.output == result.output
    bad = runner.invoke(app, ["rotor", "--case", str(example), "--rpm", "380",
                              "--hub-air", "maybe"])
    assert bad.exit_code == 2 and "--hub-air must be on or off" in bad.output
    assert len(bad.output.strip().splitlines()) == 1
    rigid = runner.invoke(app, ["rotor", "--case",
                                str(ROOT / "examples" / "ground-resonance-isotropic.toml"),
                                "--rpm", "200", "--hub-air", "on"])
    assert rigid.exit_code == 2 and "--hub-air" in rigid.output
    with pytest.raises(ParameterError, match="hub_air"):
        ElasticBlade(Case(), hub_air="yes")


def test_the_periodic_velocity_rows_are_the_residuals_in_the_fixed_frame():
    """Each blade's velocity columns and the hub's velocity rows of the periodic assembly
    against complex steps of the one residual and its root shear at the blade's
    equilibrium, the hub's fixed-frame velocity (ẋ, ẏ) turned into the blade's rotating
    frame by v_X + i v_Y = e^{-iψ_k}(ẋ + iẏ) and the root shears summed back as
    Σ_k R(ψ_k) F_k (units m₀ = R = 1, Ω = Ω₀; 1e-10 relative)."""
    from hingeless.analyses.analysis import build_equations

    rotor = _elastic_rotor(blades=4)
    case, theta = rotor.blade.case, rotor.blade.theta
    state = equilibrium_at(case, theta)
    eq = build_equations(case)
    q = state.coordinates.astype(complex)
    system = _PeriodicSystem(rotor, 1.0)
    azimuth, n, omega = 0.7, eq.size, W0
    C = system.matrices(azimuth)[1]
    hub_rows = np.zeros((2, 2))
    for k in range(rotor.blades):
        psi = azimuth + 2 * math.pi * k / rotor.blades
        turn = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
        for j in range(2):
            fixed = np.zeros(2, dtype=complex)
            fixed[j] = 1j * STEP
            velocity = turn.T @ fixed / omega  # [ΩR], R = 1
            rows = eq.residual(q, theta=theta, inflow=state.inflow,
                               hub_velocity=velocity).imag / STEP * omega**2
            force = turn @ root_shear(eq, q, theta=theta, inflow=state.inflow,
                                      hub_velocity=velocity).imag / STEP * omega**2
            column = C[2 + k * n:2 + (k + 1) * n, j]
            assert np.max(np.abs(rows)) > 1e-6
            np.testing.assert_allclose(column, rows, rtol=0.0,
                                       atol=1e-10 * np.max(np.abs(rows)))
            hub_rows[:, j] += force
    support = np.diag([rotor.support.damping_x, rotor.support.damping_y])
    assert np.max(np.abs(hub_rows)) > 1e-3 * np.max(support)
    np.testing.assert_allclose(support - C[:2, :2], hub_rows, rtol=0.0,
                               atol=1e-10 * np.max(np.abs(hub_rows)))


def test_a_lockstep_stack_takes_one_hub_velocity_per_point():
    """Two blades of different precone and Lock number stacked: each row of the stack's
    residual and B_v is that blade's own with its own (v_X, v_Y)."""
    from hingeless.model.stacking import stack_equations

    points = [BladeEquations(Blade(precone=p, lock_number=g), Options(torsion="elastic"))
              for p, g in ((0.0, 5.0), (0.05, 8.0))]
    stacked = stack_equations(points)
    q = 0.03 * np.random.default_rng(5).standard_normal((2, stacked.size))
    velocity = np.array([[0.01, -0.02], [-0.03, 0.015]])
    rows = stacked.residual(q, theta=[0.1, 0.12], inflow=[0.03, 0.04], hub_velocity=velocity)
    _, _, inputs = hub_linearization(stacked, q, [0.1, 0.12], [0.03, 0.04],
                                     with_velocity=True)
    for k, (theta, inflow) in enumerate(((0.1, 0.03), (0.12, 0.04))):
        own = points[k].residual(q[k], theta=theta, inflow=inflow, hub_velocity=velocity[k])
        np.testing.assert_allclose(rows[k], own, rtol=1e-13, atol=1e-13)
        alone = hub_linearization(points[k], q[k][None], theta, inflow, with_velocity=True)[2]
        np.testing.assert_allclose(inputs[k], alone[0], rtol=1e-13, atol=1e-13)
