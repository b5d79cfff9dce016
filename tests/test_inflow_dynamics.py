"""Inflow that responds (issue 9): the strip-theory thrust, the quasi-static and dynamic
inflow perturbation of the linear analysis, and their limits (docs/theory.md §8.4)."""

from dataclasses import replace

import numpy as np
import pytest

from hingeless.model.equations import BladeEquations
from hingeless.analyses.equilibrium import continuation_path, solve_equilibria
from hingeless.errors import ParameterError
from hingeless.model.parameters import Options, builtin_case
from hingeless.analyses import stability as stability_module
from hingeless.analyses.stability import analyze, label_roots


def _seed(**options):
    case = builtin_case("seed-eq15")
    return case, BladeEquations(case.blade, replace(case.options, modes=3, **options))


def _equilibrium(equations, theta):
    return solve_equilibria(equations, continuation_path([theta])[0])[-1]


def _rigid_blade():
    return replace(builtin_case("seed-eq15").blade, precone=0.0, drag_coefficient=0.0,
                   flap_frequency=1.15, lag_frequency=3.0)


def test_option_is_validated():
    assert Options().inflow_dynamics == "frozen"
    with pytest.raises(ParameterError, match="inflow_dynamics"):
        Options(inflow_dynamics="instant")


@pytest.mark.parametrize("options", [dict(aero="steady"), dict(aero="greenberg"),
                                     dict(model="rigid", aero="steady")])
def test_thrust_of_the_undeformed_blade(options):
    """Undeformed, β_pc = 0, no drag: C_T = (σa/2)(θ/3 − λ/2) (theory.md §8)."""
    blade = _rigid_blade()
    eqs = BladeEquations(blade, Options(**options))
    sa = blade.solidity * blade.lift_slope
    for theta, lam in ((0.0, 0.0), (0.2, 0.05), (-0.1, 0.03)):
        thrust = eqs.thrust_coefficient(np.zeros(eqs.size), theta=theta, inflow=lam)
        assert thrust == pytest.approx(0.5 * sa * (theta / 3 - lam / 2), rel=1e-12, abs=1e-15)


def test_thrust_derivatives_match_differences():
    """T_q, T_q̇, T_q̈, T_λ of the jet pass against central differences of C_T."""
    _, eqs = _seed()
    q = np.random.default_rng(1).normal(size=eqs.size) * 0.01
    theta, lam, h = 0.2, 0.05, 1e-6
    thrust = eqs.thrust_linearization(q, theta, lam)[1]
    zero = np.zeros(eqs.size)

    def ct(*args, inflow=lam):
        return eqs.thrust_coefficient(*args, theta=theta, inflow=inflow)

    eye = np.eye(eqs.size)
    assert thrust.value[0] == pytest.approx(ct(q), rel=1e-13)
    np.testing.assert_allclose([(ct(q + h * e) - ct(q - h * e)) / (2 * h) for e in eye],
                               thrust.coordinates[0], atol=1e-7)
    np.testing.assert_allclose([(ct(q, h * e) - ct(q, -h * e)) / (2 * h) for e in eye],
                               thrust.rates[0], atol=1e-8)
    np.testing.assert_allclose([(ct(q, zero, h * e) - ct(q, zero, -h * e)) / (2 * h)
                                for e in eye], thrust.accelerations[0], atol=1e-8)
    assert thrust.inflow[0] == pytest.approx(
        (ct(q, inflow=lam + h) - ct(q, inflow=lam - h)) / (2 * h), rel=1e-7)


@pytest.mark.parametrize("theta", [0.0, 0.2])
def test_rigid_collective_flap_damping_quasi_static(theta):
    """Rigid blade, steady strip theory, no drag, quasi-static inflow.

    f_Z = (γ/6)(x²θ − x(λ + xβ̇)) to first order, so δC_T = (σa/2)(−δλ/2 − β̇/3) at any θ
    (θ enters only through λ₀), T_λ = −σa/4, and with V = 4λ₀ the quasi-static
    δλ = −(σa/6)β̇/(4λ₀ + σa/4). The flap equation β̈ + (γ/8)(β̇ + (4/3)δλ) + ω_β²β = 0
    then has the damping (γ/8)(u + 1/9)/(u + 1), u = 16λ₀/(σa), λ₀ the equilibrium's.
    At θ = 0 (λ₀ = 0, β₀ = 0) this is exact: Re s = −(γ/16)/9. At θ ≠ 0 the coning and the
    flap-lag coupling change the frozen root too, so the ratio of the quasi-static to the
    frozen flap real part is checked against (u + 1/9)/(u + 1).
    """
    blade = _rigid_blade()
    gamma, sa = blade.lock_number, blade.solidity * blade.lift_slope
    real = {}
    for mode in ("frozen", "quasi-static"):
        eqs = BladeEquations(blade, Options(model="rigid", aero="steady",
                                            inflow_dynamics=mode))
        state = _equilibrium(eqs, theta)
        flap = [r for r in analyze(eqs, state).roots if r.label == "flap"]
        real[mode] = flap[0].real
    u = 16.0 * state.inflow / sa
    factor = (u + 1.0 / 9.0) / (u + 1.0)
    if theta == 0.0:
        assert real["frozen"] == pytest.approx(-gamma / 16, rel=1e-12)
        assert real["quasi-static"] == pytest.approx(-gamma / 16 / 9, rel=1e-10)
    else:
        assert 0.5 < factor < 0.9
        assert real["quasi-static"] / real["frozen"] == pytest.approx(factor, rel=1e-3)


def _structural_values(equations, theta):
    result = analyze(equations, _equilibrium(equations, theta))
    values = result.eigenvalues
    if equations.options.inflow_dynamics == "dynamic":
        values = values[:-1]
    return np.sort_complex(values)


@pytest.mark.parametrize("scale, limit", [(1e-7, "quasi-static"), (1e7, "frozen")])
def test_dynamic_tends_to_its_limits(monkeypatch, scale, limit):
    """Dynamic inflow → quasi-static as the apparent mass → 0, → frozen as it → ∞."""
    theta = 0.25
    _, reference = _seed(inflow_dynamics=limit)
    expected = _structural_values(reference, theta)
    _, other = _seed(inflow_dynamics="frozen" if limit == "quasi-static" else "quasi-static")
    distinct = _structural_values(other, theta)
    monkeypatch.setattr(stability_module, "INFLOW_APPARENT_MASS",
                        stability_module.INFLOW_APPARENT_MASS * scale)
    _, dynamic = _seed(inflow_dynamics="dynamic")
    values = _structural_values(dynamic, theta)
    assert np.max(np.abs(expected - distinct)) > 1e-3  # the limits differ
    np.testing.assert_allclose(values, expected, atol=1e-5)


def test_dynamic_adds_one_state_and_an_inflow_root():
    _, frozen = _seed()
    _, dynamic = _seed(inflow_dynamics="dynamic")
    theta = 0.2
    a = analyze(frozen, _equilibrium(frozen, theta))
    b = label_roots(dynamic, analyze(dynamic, _equilibrium(dynamic, theta)))
    assert b.state_matrix().shape == (2 * dynamic.size + 1,) * 2
    assert len(b.roots) == len(a.roots) + 1
    inflow = [r for r in b.roots if r.name == "inflow"]
    assert len(inflow) == 1 and inflow[0].label == "inflow" and b.roots[-1] is inflow[0]
    assert inflow[0].real < 0.0 and inflow[0].imag == 0.0
    assert inflow[0].dominant in ("lag", "flap", "torsion")
    assert sum(inflow[0].fractions.values()) == pytest.approx(1.0)
    names = sorted(r.name for r in b.roots[:-1])
    assert names == sorted(r.name for r in label_roots(frozen, a).roots)


def test_frozen_is_unchanged_by_the_thrust_pass():
    _, eqs = _seed()
    state = _equilibrium(eqs, 0.2)
    lin = eqs.linearization(state.coordinates, 0.2, state.inflow)
    with_thrust, _ = eqs.thrust_linearization(state.coordinates, 0.2, state.inflow)
    for name in ("residual", "stiffness", "inflow_column", "damping", "mass"):
        assert np.array_equal(getattr(lin, name), getattr(with_thrust, name))


def test_time_response_refuses_responding_inflow():
    from hingeless.analyses.response import simulate

    with pytest.raises(ParameterError, match="inflow_dynamics"):
        simulate("seed-eq15", 0.1, duration=0.1, inflow_dynamics="dynamic")


def test_dynamic_inflow_sweep_keeps_the_mode_names():
    """A sweep with the inflow state names its branches as a single-point analysis does,
    the inflow root included (its label is not one of the structural directions)."""
    import hingeless as h
    from hingeless.studies import sweeps

    ds = sweeps.sweep("seed-eq15", {"inflow_dynamics": ["frozen", "dynamic"]},
                      theta=[0.0, 0.1, 0.2], modes=2)
    names = [str(n) for n in ds.mode_name.values]
    assert "inflow" in names and "lag 1" in names and "flap 1" in names
    single = {r.name for r in h.stability_at("seed-eq15", 0.2, modes=2,
                                             inflow_dynamics="dynamic").roots}
    assert single <= set(names)
