"""Inflow that responds (issue 9): the strip-theory thrust, the quasi-static and dynamic
inflow perturbation of the linear analysis, and their limits (docs/theory.md §8.4)."""

import json
from dataclasses import replace

import numpy as np
import pytest

from hingeless.model.equations import BladeEquations
from hingeless.analyses.equilibrium import continuation_path, solve_equilibria
from hingeless.errors import ParameterError
from hingeless.model.parameters import Options, builtin_case
from hingeless.analyses import state_space as stability_module
from hingeless.analyses.stability import analyze, label_roots
from hingeless.analyses.analysis import build_equations, equilibria
from hingeless.analyses.response import (_InflowMotion, disturbance_state,
                                         fit_damped_sinusoids, simulate_equations)

from roots import assert_roots_close, matched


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
    return values


@pytest.mark.parametrize("scale, limit, aero", [(1e-7, "quasi-static", "quasi-steady"),
                                               (1e7, "frozen", "greenberg")])
def test_dynamic_tends_to_its_limits(monkeypatch, scale, limit, aero):
    """Dynamic inflow → quasi-static as the apparent mass → 0, → frozen as it → ∞.

    The quasi-static limit with the quasi-steady loads: Greenberg's apparent mass adds the
    blades' own inertia of the inflow, −T_λ̇ = σπb/2 = 0.006 (theory.md §8.4), which stays
    as m_a → 0 (test_greenberg_inflow_rate_roots_are_the_roots_of_the_cubic checks it)."""
    theta = 0.25
    _, reference = _seed(inflow_dynamics=limit, aero=aero)
    expected = _structural_values(reference, theta)
    _, other = _seed(inflow_dynamics="frozen" if limit == "quasi-static" else "quasi-static",
                     aero=aero)
    distinct = _structural_values(other, theta)
    monkeypatch.setattr(stability_module, "INFLOW_APPARENT_MASS",
                        stability_module.INFLOW_APPARENT_MASS * scale)
    _, dynamic = _seed(inflow_dynamics="dynamic", aero=aero)
    values = _structural_values(dynamic, theta)
    assert np.max(np.abs(matched(distinct, expected) - expected)) > 1e-3  # the limits differ
    assert_roots_close(values, expected, rtol=0, atol=1e-5)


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


# --------------------------------------------------------------------------- time response


@pytest.fixture(scope="module")
def uncoupled():
    """seed-eq15, N = 2, R̄ = 0 (compliance), θ = 0.2: the least stable root is the first
    lag mode, whose damping the inflow changes by a quarter (frozen −6.7e-4/rev)."""
    out = {}
    for mode in ("frozen", "quasi-static", "dynamic"):
        eqs = BladeEquations(*_uncoupled_case(inflow_dynamics=mode))
        out[mode] = (eqs, _equilibrium(eqs, 0.2))
    return out


def _uncoupled_case(**options):
    case = builtin_case("seed-eq15")
    blade = replace(case.blade, coupling=0.0)
    return blade, replace(case.options, modes=2, coupling_model="compliance", **options)


def _nearest(values, target):
    values = np.asarray(values)
    return complex(values[np.argmin(np.abs(values - target))])


def test_dynamic_response_decays_at_its_eigenvalues(uncoupled):
    """The nonlinear response with the inflow state against the (2n + 1)-state eigenvalues.

    Lag: the tip-lag history of a 10⁻³ R disturbance, fitted by the matrix pencil, has the
    least stable root σ = −8.55e-4/rev, ω = 1.1919/rev to 0.2 % and 10⁻⁶ (the integration
    error at rtol 10⁻⁶ and the O(10⁻³) nonlinear shift; measured 2e-5 and 5e-9), and σ is
    not the frozen root's (−6.7e-4). Inflow: after δλ₀ = 10⁻³ the λ history holds the
    inflow root (real, −0.5144/rev) and the first flap root, each to 10⁻³ relative
    (measured 1e-5 and 3e-4; the flap amplitude is a tenth of the inflow's)."""
    equations, state = uncoupled["dynamic"]
    roots = {r.name: complex(r.real, r.imag) for r in
             label_roots(equations, analyze(equations, state)).roots}
    frozen_equations, frozen_state = uncoupled["frozen"]
    frozen = analyze(frozen_equations, frozen_state).least_stable
    lag = roots["lag 1"]
    assert abs(lag.real - frozen.real) > 0.2 * abs(frozen.real)
    response = simulate_equations(equations, state, {"tip_lag": 1e-3}, duration=6)
    assert response.success and response.inflow_history is not None
    fitted = fit_damped_sinusoids(response.time, response.tip_deviation()["v"]).dominant(0.3)
    assert abs(fitted.real - lag.real) <= 0.002 * abs(lag.real)
    assert abs(fitted.imag - lag.imag) <= 1e-6 * lag.imag

    response = simulate_equations(equations, state, {"inflow": 1e-3}, duration=3,
                                  samples_per_revolution=72)
    fit = fit_damped_sinusoids(response.time, response.inflow_history - state.inflow)
    inflow = roots["inflow"]
    assert inflow.imag == 0.0 and fit.exponents[0].imag == pytest.approx(0.0, abs=1e-9)
    assert fit.exponents[0].real == pytest.approx(inflow.real, rel=1e-3)
    flap = roots["flap 1"]
    assert abs(_nearest(fit.exponents, flap) - flap) <= 1e-3 * abs(flap)


def test_rigid_blade_response_has_the_closed_form_flap_damping():
    """Rigid blade, steady strip theory, no drag, θ = 0.2, quasi-static inflow: the flap decay
    fitted from the time response over the frozen one's is (u + 1/9)/(u + 1) = 0.6815, the
    closed form of theory.md §8.4, to 2·10⁻³ (the eigenvalue ratio holds it to 10⁻⁴; the
    pencil fits of 3 revs add ~10⁻⁴). (θ = 0 is not used: λ₀ = 0 makes 2λ|λ| non-smooth
    and the response nonlinear at any amplitude.)"""
    blade = _rigid_blade()
    sa = blade.solidity * blade.lift_slope
    decay = {}
    for mode in ("frozen", "quasi-static"):
        eqs = BladeEquations(blade, Options(model="rigid", aero="steady",
                                            inflow_dynamics=mode))
        state = _equilibrium(eqs, 0.2)
        response = simulate_equations(eqs, state, {"tip_flap": 1e-3}, duration=3)
        decay[mode] = fit_damped_sinusoids(response.time,
                                           response.tip_deviation()["w"]).dominant(0.3).real
    assert np.max(np.abs(response.inflow_history - state.inflow)) > 1e-5  # it responds
    u = 16.0 * state.inflow / sa
    assert decay["quasi-static"] / decay["frozen"] == pytest.approx(
        (u + 1.0 / 9.0) / (u + 1.0), rel=2e-3)


@pytest.mark.parametrize("scale, limit", [(1e-6, "quasi-static"), (1e6, "frozen")])
def test_dynamic_response_tends_to_its_limits(monkeypatch, scale, limit):
    """Rigid blade, steady strip theory, θ = 0.2: the response with m_a scaled by
    10⁻⁶ is the quasi-static one, by 10⁶ the frozen one: tip flap and λ within 10⁻⁸ (the
    O(m_a) or O(1/m_a) gap is ~10⁻⁹; the integrators' own error at rtol 10⁻⁶ of a 10⁻³
    motion is ~10⁻⁹), while the two limits differ by more than 10⁻⁴ in the tip flap."""
    blade = _rigid_blade()

    def run(mode):
        eqs = BladeEquations(blade, Options(model="rigid", aero="steady",
                                            inflow_dynamics=mode))
        return simulate_equations(eqs, _equilibrium(eqs, 0.2), {"tip_flap": 1e-3},
                                  duration=1)

    expected, other = run(limit), run("frozen" if limit == "quasi-static" else "quasi-static")
    monkeypatch.setattr(stability_module, "INFLOW_APPARENT_MASS",
                        stability_module.INFLOW_APPARENT_MASS * scale)
    dynamic = run("dynamic")
    w = dynamic.tip_deviation()["w"]
    assert np.max(np.abs(expected.tip_deviation()["w"] - other.tip_deviation()["w"])) > 1e-4
    assert np.max(np.abs(w[1:] - expected.tip_deviation()["w"][1:])) < 1e-8
    reference = expected.inflow_history if expected.inflow_history is not None \
        else np.full(w.size, expected.inflow)
    # After the initial layer of the stiff state (the first sample is at 10°).
    assert np.max(np.abs(dynamic.inflow_history[1:] - reference[1:])) < 1e-8


@pytest.mark.parametrize("mode", ["dynamic", "quasi-static"])
@pytest.mark.parametrize("aero", ["greenberg", "steady"])
def test_response_jacobian_is_exact(mode, aero):
    """The Jacobian of the system with the responding inflow equals central differences of
    its right-hand side at a disturbed state (to 10⁻⁹ of its largest entry), and at rest
    the state matrix of the eigen-analysis (to 10⁻¹²)."""
    equations = build_equations("seed-fig2", modes=2, aero=aero, inflow_dynamics=mode)
    state = equilibria(equations, [0.2])[0]
    motion = _InflowMotion(equations, state)
    disturbance = {"tip_flap": 0.02, "tip_lag_velocity": 0.01}
    if mode == "dynamic":
        disturbance["inflow"] = 0.003
    y = disturbance_state(equations, state, disturbance)
    assert y.size == 2 * equations.size + (mode == "dynamic")
    jacobian = motion.jacobian(0.0, y)
    step = 1e-6
    difference = np.array([(motion.rhs(0.0, y + step * e) - motion.rhs(0.0, y - step * e))
                           / (2 * step) for e in np.eye(y.size)]).T
    assert np.max(np.abs(jacobian - difference)) < 1e-9 * np.max(np.abs(jacobian))
    at_rest = motion.jacobian(0.0, np.zeros_like(y))
    assert np.max(np.abs(motion.rhs(0.0, np.zeros_like(y)))) < 1e-10  # a rest point
    matrix = analyze(equations, state).state_matrix()
    assert np.max(np.abs(at_rest - matrix)) < 1e-12 * np.max(np.abs(matrix))


@pytest.mark.parametrize("mode", ["dynamic", "quasi-static"])
def test_linearized_response_with_the_inflow(uncoupled, mode):
    """The linearized run (matrix exponential of the eigen-analysis' state matrix, λ from
    its row) and the nonlinear run agree to second order in a 10⁻⁴ R disturbance: within
    2 % of the motion in the tip flap and in λ."""
    equations, state = uncoupled[mode]
    runs = [simulate_equations(equations, state, {"tip_flap": 1e-4}, duration=1,
                               linearized=linearized) for linearized in (True, False)]
    for key in ("w",):
        a, b = (r.tip_deviation()[key] for r in runs)
        assert np.max(np.abs(a - b)) < 0.02 * np.max(np.abs(b))
    a, b = (r.inflow_history - state.inflow for r in runs)
    assert np.max(np.abs(b)) > 1e-6
    assert np.max(np.abs(a - b)) < 0.02 * np.max(np.abs(b))
    assert runs[0].method == "expm" and runs[0].inflow_history.size == runs[0].time.size


def test_outputs_grow_by_the_inflow(uncoupled, tmp_path):
    """JSON record, NetCDF and CSV carry λ(ψ) when it responds; frozen runs do not."""
    equations, state = uncoupled["dynamic"]
    response = simulate_equations(equations, state, {"inflow": 1e-3}, duration=0.5)
    record = response.to_dict()
    assert record["induced_inflow"][0] == pytest.approx(state.inflow + 1e-3, rel=1e-12)
    assert record["inflow_dynamics"] == "dynamic"
    assert record["equilibrium"]["induced_inflow"] == state.inflow
    assert len(record["induced_inflow"]) == len(record["time"])
    path = tmp_path / "r.nc"
    response.to_netcdf(path)
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as data:
        np.testing.assert_array_equal(data.induced_inflow.values, response.inflow_history)
        assert data.induced_inflow.attrs["units"] == "Omega R"
        assert data.attrs["inflow_dynamics"] == "dynamic"
    csv = tmp_path / "r.csv"
    response.to_csv(csv)
    assert csv.read_text().splitlines()[0].startswith(
        "time,tip_flap,tip_lag,tip_twist,induced_inflow,")
    frozen_equations, frozen_state = uncoupled["frozen"]
    frozen = simulate_equations(frozen_equations, frozen_state, {"tip_flap": 1e-3},
                                duration=0.2)
    assert frozen.inflow_history is None and "induced_inflow" not in frozen.to_dict()
    with pytest.raises(ParameterError, match="unknown disturbance 'inflow'"):
        simulate_equations(frozen_equations, frozen_state, {"inflow": 1e-3}, duration=0.2)


def test_cli_simulate_with_the_inflow_state():
    from typer.testing import CliRunner

    from hingeless.interfaces.cli import app

    runner = CliRunner()
    result = runner.invoke(app, ["simulate", "--theta", "0.2", "--set", "modes=1",
                                 "--set", "inflow_dynamics=dynamic", "--disturb",
                                 "inflow=0.001", "--duration", "0.5", "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["inflow_dynamics"] == "dynamic"
    assert len(data["induced_inflow"]) == len(data["time"])
    assert data["induced_inflow"][0] == pytest.approx(
        data["equilibrium"]["induced_inflow"] + 1e-3)
    result = runner.invoke(app, ["simulate", "--set", "modes=1", "--set",
                                 "inflow_dynamics=quasi-static", "--duration", "0.5"])
    assert result.exit_code == 0, result.stderr
    assert "(quasi-static)" in result.stdout and "|Δλ| [ΩR]" in result.stdout
    result = runner.invoke(app, ["simulate", "--set", "modes=1", "--disturb", "inflow=1e-3"])
    assert result.exit_code == 2 and "inflow is a state only with inflow_dynamics=dynamic" in result.stderr


def test_dynamic_inflow_sweep_keeps_the_mode_names():
    """A sweep with the inflow state names its branches as a single-point analysis does,
    the inflow root included (its label is not one of the structural directions)."""
    import hingeless as h
    from hingeless.studies import sweeps

    ds = sweeps.sweep("seed-eq15", {"inflow_dynamics": ["frozen", "dynamic"]},
                      theta=[0.0, 0.1, 0.2], modes=2)
    names = [str(n) for n in ds["name"].values]
    assert "inflow" in names and "lag 1" in names and "flap 1" in names
    single = {r.name for r in h.stability_at("seed-eq15", 0.2, modes=2,
                                             inflow_dynamics="dynamic").roots}
    assert single <= set(names)


def test_the_option_as_a_sweep_axis():
    """``inflow_dynamics`` as a grid axis: each option's tracked roots are the single-point
    analysis' roots by name (to 1e-9), nothing is hidden (frozen and quasi-static: one root
    per conjugate pair of the 2n-state matrix; dynamic one more, the inflow root, NaN in
    the other options' columns), and the only low-confidence steps are the genuinely
    ambiguous eigenvector matches of the quasi-static point to the frozen one at θ = 0
    (MAC 0.45 for torsion 1: the quasi-static inflow turns the flap–torsion shapes), which
    the per-point naming from vacuum confirms. Along the axis, whose values have no order,
    each option is tracked from the first (no trend extrapolated across options)."""
    import hingeless as h
    from hingeless.studies import sweeps

    thetas = [0.0, 0.1, 0.2]
    options = ["frozen", "quasi-static", "dynamic"]
    ds = sweeps.sweep("seed-eq15", {"inflow_dynamics": options}, theta=thetas, modes=2)
    names = [str(n) for n in ds["name"].values]
    assert names[-1] == "inflow"
    for option in options:
        sub = ds.sel(inflow_dynamics=option)
        for k, theta in enumerate(thetas):
            st = h.stability_at("seed-eq15", theta, modes=2, inflow_dynamics=option)
            present = np.isfinite(sub["real"].values[k])
            assert present.sum() == len(st.roots)
            pairs = np.linalg.eigvals(st.state_matrix())
            assert len(st.roots) == int(np.sum(pairs.imag >= -1e-10))
            for root in st.roots:
                j = names.index(root.name)
                assert sub["real"].values[k, j] == pytest.approx(root.real, abs=1e-9)
                assert sub.frequency.values[k, j] == pytest.approx(root.imag, abs=1e-9)
        low = np.argwhere(sub.low_confidence.values).tolist()
        if option == "quasi-static":
            assert sorted(names[j] for t, j in low if t == 0) == ["flap 1", "torsion 1"]
            assert all(t == 0 for t, _ in low)
        else:
            assert low == []
        assert np.isfinite(sub["real"].values[:, -1]).all() == (option == "dynamic")


def test_inflow_label_confidence_flags_an_ambiguous_inflow_root():
    from hingeless.analyses.linear import inflow_label_confidence

    clear = np.diag([-1.0, -2.0, -3.0])
    assert inflow_label_confidence(clear) == 1.0
    # Two roots sharing the inflow state alike: the label is arbitrary.
    shared = np.array([[-1.0, 1.0], [1.0, -1.0]])
    assert inflow_label_confidence(shared) == pytest.approx(0.0, abs=1e-12)
    _, eqs = _seed(inflow_dynamics="dynamic")
    result = analyze(eqs, _equilibrium(eqs, 0.2))
    assert 0.5 < inflow_label_confidence(result.state_matrix()) <= 1.0
    assert result.roots[-1].mixed is False


def _match_by_nearest(values, targets):
    """Each target's nearest value, one value per target (an assignment, not a sort)."""
    from scipy.optimize import linear_sum_assignment

    values, targets = np.asarray(values), np.asarray(targets)
    rows, cols = linear_sum_assignment(np.abs(targets[:, None] - values[None, :]))
    return values[cols[np.argsort(rows)]]


def _flap_inflow_cubic(gamma, sa, flap_factor, inflow):
    """Coefficients of the coupled flap–inflow characteristic polynomial (theory.md §8.4).

    Rigid blade, steady strip theory, no drag, β_pc = 0. Per flap inertia I_b = 1/3 the
    flap equation is P(s)β + (γ/6)δλ = 0, where P(s) is the frozen-inflow flap polynomial
    (s² + (γ/8)s + ω_β² at θ = 0) and (γ/6)δλ = (γ/8)(4/3)δλ the lift of the inflow change
    (§12: Q_β ∋ −(γ/8)(4/3)λ). The thrust of the same strip theory is
    δC_T = (σa/2)(−δλ/2 − β̇/3) (T_λ = −σa/4, T_β̇ = −σa/6), and Pitt–Peters' collective
    inflow m_a δλ̇ + 4|λ₀|δλ = δC_T with m_a = 8/(3π) (in ψ and ΩR). With D = 4|λ₀| + σa/4:
    (m_a s + D)δλ = −(σa/6)sβ, and eliminating δλ,
    P(s)(m_a s + D) − (γ/6)(σa/6)s = 0, a cubic in s."""
    m_a, D = 8.0 / (3.0 * np.pi), 4.0 * abs(inflow) + sa / 4.0
    return np.polysub(np.polymul(flap_factor, [m_a, D]), [0.0, 0.0, gamma * sa / 36.0, 0.0])


def test_rigid_blade_flap_inflow_roots_are_the_roots_of_the_cubic():
    """Dynamic inflow, rigid blade at θ = 0 (λ₀ = 0, β₀ = 0, lag decoupled: no drag, no
    pitch): the three flap–inflow roots of the package are the roots of
    (s² + (γ/8)s + ω_β²)(m_a s + σa/4) − (γσa/36)s = 0, i.e. of
    m_a s³ + (σa/4 + m_aγ/8)s² + (m_aω_β² + γσa/288)s + ω_β²σa/4 = 0, solved by
    numpy.roots, to 1e-10 relative (the cubic is exact here; measured ~4e-16). The roots
    depend on m_a = 8/(3π) and on T_λ, T_β̇ themselves, not only in the limits: 10 % more
    apparent mass moves the inflow root by 10 %, the flap root by 0.4 %. Two Lock numbers
    and two flap frequencies (coupling weak and strong)."""
    base = _rigid_blade()
    sa = base.solidity * base.lift_slope
    for gamma, flap in ((5.0, 1.15), (10.0, 1.05), (5.0, 1.6)):
        blade = replace(base, lock_number=gamma, flap_frequency=flap)
        eqs = BladeEquations(blade, Options(model="rigid", aero="steady",
                                            inflow_dynamics="dynamic"))
        state = _equilibrium(eqs, 0.0)
        assert state.inflow == 0.0 and np.max(np.abs(state.coordinates)) == 0.0
        roots = np.roots(_flap_inflow_cubic(gamma, sa, [1.0, gamma / 8.0, flap**2], 0.0))
        roots = roots[roots.imag >= 0.0]  # one of the conjugate pair, and the real root
        assert np.sum(roots.imag == 0.0) == 1 and roots.size == 2
        values = analyze(eqs, state).eigenvalues
        ours = _match_by_nearest(values, roots)
        np.testing.assert_allclose(ours, roots, rtol=1e-10)
        # The remaining root is the lag root in vacuo, ±iω_ζ exactly (decoupled at θ = 0).
        rest = [v for v in values if not np.any(np.isclose(v, ours, rtol=1e-10))]
        assert len(rest) == 1 and rest[0] == pytest.approx(3.0j, abs=1e-12)


def test_flap_inflow_roots_at_pitch_follow_the_momentum_slope():
    """Dynamic inflow, rigid blade at θ = 0.2 (λ₀ = 0.0703, so the momentum slope
    V = 4λ₀ = 0.28 is 64 % of D = V + σa/4): the flap–inflow roots against the cubic
    P(s)(m_a s + D) − (γσa/36)s with P(s) = (s − s_f)(s − s̄_f) the frozen flap root's
    polynomial (the coning changes the structural flap root, which the frozen analysis
    holds; the inflow terms are the closed form above) and λ₀ from the momentum closed form
    written here. The cubic leaves out the coning's second-order terms in the thrust and
    the flap–lag coupling (β₀ = 0.051, β₀² = 2.6e-3): 3e-3 relative (measured 8e-4). A
    slope 2λ₀ instead of 4λ₀ moves the inflow root by 32 %, 10 % more apparent mass by
    10 %."""
    blade = replace(_rigid_blade(), lag_frequency=30.0)
    sa, gamma = blade.solidity * blade.lift_slope, blade.lock_number
    theta = 0.2
    lam = sa / 16.0 * (np.sqrt(1.0 + 64.0 * theta / (3.0 * sa)) - 1.0)  # theory.md §8
    values = {}
    for mode in ("frozen", "dynamic"):
        eqs = BladeEquations(blade, Options(model="rigid", aero="steady", inflow_dynamics=mode))
        state = _equilibrium(eqs, theta)
        assert state.inflow == pytest.approx(lam, rel=1e-12)
        values[mode] = analyze(eqs, state).eigenvalues
    flap = _match_by_nearest(values["frozen"], np.array([1.1j]))[0]
    assert abs(flap.imag - 1.05) < 0.05  # the flap root, not the lag root at 30/rev
    cubic = _flap_inflow_cubic(gamma, sa, np.poly([flap, np.conj(flap)]).real, lam)
    roots = np.roots(cubic)
    roots = roots[roots.imag >= 0.0]
    ours = _match_by_nearest(values["dynamic"], roots)
    np.testing.assert_allclose(ours, roots, rtol=3e-3)
    inflow_root = roots[roots.imag == 0.0][0]
    assert inflow_root == pytest.approx(-0.5634, abs=1e-3)  # ≈ −D/m_a, shifted by the flap


def _greenberg_flap_inflow_cubic(gamma, sa, flap, semichord, potential_ratio, with_rate=True):
    """Coefficients (highest power first) of the coupled flap–inflow polynomial of the rigid
    blade with Greenberg's loads at θ = 0, λ₀ = 0, β_pc = 0, no drag (theory.md §8.4,
    "The inflow rate in the apparent mass").

    Per unit g = γ/6, p = 2π/a: the circulatory lift g x(−λ − xβ̇ + bβ) (the spin c_pw′ = β
    in the three-quarter-chord downwash) and the apparent mass g p (b/2)(−xβ̈ − λ̇ + (b/2)β̇)
    (Ṽ_P = xβ̈ + λ̇, ω̇₁ = β̇) give the flap moment about the axis, ∫x(·)dx:
    (1/3 + gpb/6)β̈ + (g/4 − gpb²/8)β̇ + (ω_β²/3 − gb/3)β + (g/3)λ + (gpb/4)λ̇ = 0, and
    the thrust, (σa/2)(6/γ)∫(·)dx: C_T = (σa/2)(−λ/2 − pbλ̇/2 − β̇/3 + bβ/2 − pbβ̈/4
    + pb²β̇/4); with m_a s λ = C_T the determinant is a cubic in s. ``with_rate=False``
    drops the two λ̇ terms (the model before them)."""
    g, p, b, m_a = gamma / 6.0, potential_ratio, semichord, 8.0 / (3.0 * np.pi)
    rate = 1.0 if with_rate else 0.0
    poly = np.polynomial.polynomial  # ascending powers
    flap_row = [flap**2 / 3.0 - g * b / 3.0, g / 4.0 - g * p * b * b / 8.0,
                1.0 / 3.0 + g * p * b / 6.0]
    flap_inflow = [g / 3.0, rate * g * p * b / 4.0]
    thrust_flap = [0.5 * sa * b / 2.0, 0.5 * sa * (-1.0 / 3.0 + p * b * b / 4.0),
                   -0.5 * sa * p * b / 4.0]
    inflow_row = [0.25 * sa, m_a + rate * 0.25 * sa * p * b]  # m_a s − T_λ − T_λ̇ s
    det = poly.polyadd(poly.polymul(flap_row, inflow_row),
                       poly.polymul(flap_inflow, thrust_flap))
    return det[::-1]


def test_greenberg_inflow_rate_roots_are_the_roots_of_the_cubic():
    """Dynamic inflow with Greenberg's apparent mass, rigid blade at θ = 0: the three
    flap–inflow roots are the roots of the closed-form cubic with the inflow rate in the
    apparent mass (r_λ̇ = gpb/4 in the flap moment, T_λ̇ = −σπb/2 in the thrust), to 1e-10
    relative (measured ~1e-15). Without the two λ̇ terms the cubic's roots move by 1e-3 to
    1e-2 (the inflow root by 0.9 % and 1.5 %): the check sees the term's value."""
    base = _rigid_blade()
    sa = base.solidity * base.lift_slope
    b, p = 0.5 * base.chord, 2.0 * np.pi / base.lift_slope
    for gamma, flap in ((5.0, 1.15), (10.0, 1.05), (5.0, 1.6)):
        blade = replace(base, lock_number=gamma, flap_frequency=flap)
        eqs = BladeEquations(blade, Options(model="rigid", aero="greenberg",
                                            inflow_dynamics="dynamic"))
        state = _equilibrium(eqs, 0.0)
        assert state.inflow == 0.0 and np.max(np.abs(state.coordinates)) == 0.0
        roots = np.roots(_greenberg_flap_inflow_cubic(gamma, sa, flap, b, p))
        roots = roots[roots.imag >= 0.0]
        assert np.sum(roots.imag == 0.0) == 1 and roots.size == 2
        ours = _match_by_nearest(analyze(eqs, state).eigenvalues, roots)
        np.testing.assert_allclose(ours, roots, rtol=1e-10)
        without = np.roots(_greenberg_flap_inflow_cubic(gamma, sa, flap, b, p, False))
        without = _match_by_nearest(without[without.imag >= 0.0], roots)
        assert np.min(np.abs(without / roots - 1.0)) > 5e-4


@pytest.mark.parametrize("precone", [0.0, 0.05])
def test_inflow_rate_derivatives_of_the_undeformed_blade(precone):
    """Undeformed elastic blade, Greenberg: the air's acceleration λ̇Z enters U̇_P as
    c_pλ̇, so T_λ̇ = (σa/2)(6/γ)∫c_p L_NC = −(σa/2)(2π/a)(b/2)c_p² = −σπb c_p²/2 exactly
    (any θ: U̇_Tθ₁ holds λ̇ only through v′ = 0); the jets' ∂R/∂λ̇ and T_λ̇ at a deformed
    state against central differences of the plain residual and thrust."""
    case = builtin_case("seed-eq15")
    blade = replace(case.blade, precone=precone)
    eqs = BladeEquations(blade, replace(case.options, modes=3, inflow_dynamics="dynamic"))
    b, c = 0.5 * blade.chord, np.cos(precone)
    lin, thrust = eqs.thrust_linearization(np.zeros(eqs.size), 0.2, 0.05)
    assert thrust.inflow_rate[0] == pytest.approx(
        -0.5 * np.pi * blade.solidity * b * c * c, rel=1e-12)
    q = np.random.default_rng(3).normal(size=eqs.size) * 0.01
    lin, thrust = eqs.thrust_linearization(q, 0.2, 0.05)
    h = 1e-6

    def both(rate):
        return eqs.residual_and_thrust(q, theta=0.2, inflow=0.05, inflow_rate=rate)

    (r_plus, t_plus), (r_minus, t_minus) = both(h), both(-h)
    np.testing.assert_allclose((r_plus - r_minus) / (2 * h), lin.inflow_rate_column[0],
                               rtol=1e-7, atol=1e-10)
    assert thrust.inflow_rate[0] == pytest.approx((t_plus - t_minus) / (2 * h), rel=1e-7)
    # Steady loads have no apparent mass: no λ̇ column at all.
    steady = BladeEquations(blade, replace(case.options, modes=3, aero="quasi-steady"))
    lin, thrust = steady.thrust_linearization(q, 0.2, 0.05)
    assert lin.inflow_rate_column is None and thrust.inflow_rate is None


@pytest.mark.parametrize("points", [(), (3,)])
def test_inflow_rate_elimination_solves_the_bordered_system(points):
    """eliminate_inflow_rate (the one elimination of the state matrix and the time response)
    against numpy's solve of the full (n + 1) bordered system
    [[M, r_λ̇], [−T_q̈, m_a − T_λ̇]] (q̈, λ̇) = (−R₀, g₀), k right-hand sides, one point
    and a stack; agreement to rounding of the conditioned system (1e-12)."""
    rng = np.random.default_rng(7)
    n, k = 5, 4
    root = rng.standard_normal(points + (n, n))
    mass = root @ np.swapaxes(root, -1, -2) + n * np.eye(n)  # symmetric positive definite
    rate_column, thrust_acceleration = rng.standard_normal((2,) + points + (n,))
    rate_thrust = rng.standard_normal(points) * 0.1
    apparent_mass = 8.0 / (3.0 * np.pi)
    force, inflow_force = rng.standard_normal(points + (n, k)), rng.standard_normal(points + (k,))
    free = -np.linalg.solve(mass, force)  # q̈₀ at λ̇ = 0
    balance = inflow_force + (thrust_acceleration[..., None, :] @ free)[..., 0, :]
    acceleration, inflow_rate = stability_module.eliminate_inflow_rate(
        mass, free, balance, rate_column, thrust_acceleration, apparent_mass, rate_thrust)
    bordered = np.zeros(points + (n + 1, n + 1))
    bordered[..., :n, :n] = mass
    bordered[..., :n, n] = rate_column
    bordered[..., n, :n] = -thrust_acceleration
    bordered[..., n, n] = apparent_mass - rate_thrust
    exact = np.linalg.solve(bordered, np.concatenate([-force, inflow_force[..., None, :]],
                                                      axis=-2))
    np.testing.assert_allclose(acceleration, exact[..., :n, :], rtol=0, atol=1e-12)
    np.testing.assert_allclose(inflow_rate, exact[..., n, :], rtol=0, atol=1e-12)
