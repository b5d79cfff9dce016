"""Time response: consistency with the eigen-analysis and the Newton equilibrium, energy
conservation in vacuo, the linearized option, the amplitude bound, files and the command.

The references are independent of the integrator: the eigenvalues of the linearization
(``hingeless.analyses.stability.analyze``, a different code path: complex-step M, C, K and
``numpy.linalg.eig``), the Newton equilibrium (``hingeless.analyses.equilibrium``), the exact
conservation law of the in-vacuo equations (a gyroscopic system with a potential,
docs/theory.md §3) and the modal solution of the linear equations (``numpy.linalg.eig``).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

from hingeless.analyses.analysis import build_equations, equilibria
from hingeless.interfaces.cli import app
from hingeless.errors import ParameterError
from hingeless.analyses.response import (
    TIP_DISTURBANCES,
    Response,
    _Motion,
    disturbance_names,
    disturbance_state,
    fit_damped_sinusoids,
    jacobi_integral,
    simulate,
    simulate_equations,
)
from hingeless.analyses.stability import analyze

TWO_PI = 2.0 * math.pi


def lag_fit(response: Response):
    """Dominant oscillation of the tip-lag deviation (uniform samples only)."""
    time, lag = response.time, response.tip_deviation()["v"]
    if response.reached_bound:
        time, lag = time[:-1], lag[:-1]
    return fit_damped_sinusoids(time, lag).dominant(0.3)


@pytest.fixture(scope="module")
def uncoupled():
    """seed-eq15 with R̄ = 0: the least stable root is the first lag mode (1.19/rev)."""
    return build_equations("seed-eq15", coupling=0.0, coupling_model="compliance")


# --------------------------------------------------------------------------- consistency


def test_fitted_lag_decay_equals_least_stable_eigenvalue(uncoupled):
    """σ and ω fitted from a simulated tip-lag history equal the least stable root.

    θ = 0.2, R̄ = 0, Greenberg: σ = -6.70e-4/rev, ω = 1.1902/rev (a lag root). 10 revs at
    rtol 1e-6; measured: σ within 1e-4 relative, ω within 1e-8. The issue asks for 2 %; we
    hold the tighter 0.2 % (integration error ~1e-5 per rev of the 1.19/rev mode, and the
    amplitude 1e-3 makes the nonlinear change of the root O(1e-6)).
    """
    state = equilibria(uncoupled, [0.2])[0]
    least = analyze(uncoupled, state).least_stable
    assert least.label == "lag" and least.real < 0
    response = simulate_equations(uncoupled, state, {"tip_lag": 1e-3}, duration=10)
    assert response.success and not response.reached_bound
    s = lag_fit(response)
    assert abs(s.real - least.real) <= 0.002 * abs(least.real)  # the issue asks for 2 %
    assert abs(s.imag - least.imag) <= 1e-6 * least.imag
    # The simulated history pinned on its own, without the eigen-analysis: a model change
    # that moves both the integration and the eigenvalue (e.g. the drag) fails here.
    assert s.real == pytest.approx(-6.70e-4, abs=1.5e-6)
    assert s.imag == pytest.approx(1.1902, abs=5e-5)


def test_growth_is_detected_and_the_bound_stops_the_run(uncoupled):
    """Unstable lag mode (R̄ = 0, θ = 0.4, σ = +1.18e-3/rev): the fitted growth equals σ and
    the run stops at the stated bound as a success, keeping its samples."""
    state = equilibria(uncoupled, [0.4])[0]
    least = analyze(uncoupled, state).least_stable
    # The sign is the premise; σ itself has no independent value for this N = 2 blade (the
    # test checks the time response against the eigen-analysis, two separate computations).
    assert least.label == "lag" and least.real > 0
    bound = 1.05e-3  # above the initial 1e-3 (the lag mode holds ~0.97 of it)
    response = simulate_equations(uncoupled, state, {"tip_lag": 1e-3}, duration=40,
                                  amplitude_bound=bound)
    assert response.success and response.reached_bound
    assert "amplitude bound" in response.message and "growing" in response.message
    assert 1.0 < response.end / TWO_PI < 40.0
    deviation = response.tip_deviation()
    largest = max(np.abs(deviation[k][-1]) for k in ("w", "v", "phi"))
    assert largest == pytest.approx(bound, rel=1e-9)
    assert all(np.max(np.abs(deviation[k][:-1])) < bound for k in ("w", "v", "phi"))
    s = lag_fit(response)
    assert s.real > 0
    assert abs(s.real - least.real) <= 0.02 * least.real
    assert abs(s.imag - least.imag) <= 1e-5 * least.imag
    # The linearized response reaches the same bound at the same peak or a neighbouring one
    # (the peaks grow by only 0.6 % a cycle, so an O(amplitude) difference can move it by one).
    linear = simulate_equations(uncoupled, state, {"tip_lag": 1e-3}, duration=40,
                                amplitude_bound=bound, linearized=True)
    assert linear.reached_bound and linear.success
    assert abs(linear.end - response.end) <= TWO_PI / least.imag + 0.1


def test_released_blade_settles_on_the_newton_equilibrium():
    """Released from the undeformed blade (q = 0) at θ = 0.2 (R̄ = 1, all low roots damped
    at σ ≤ -0.12/rev), the motion ends at the Newton equilibrium: after 20 revs the
    remaining deviation is below 1e-6 (from 0.05 at the tip)."""
    equations = build_equations("seed-eq15")
    state = equilibria(equations, [0.2])[0]
    release = {name: -float(value) for name, value in
               zip(equations.coordinate_names, state.coordinates)}
    response = simulate_equations(equations, state, release, duration=20, rtol=1e-4,
                                  amplitude_bound=1.0)
    assert response.success
    assert np.max(np.abs(response.coordinates[0])) < 1e-15  # started undeformed
    assert np.max(np.abs(response.coordinates[-1] - state.coordinates)) < 1e-6
    for key, value in state.tip().items():
        assert response.tip()[key][-1] == pytest.approx(value, abs=1e-6)
    assert abs(response.tip_flap[0] - state.tip_flap) > 0.01


def test_equilibrium_is_a_rest_point(uncoupled):
    """No disturbance: the blade stays at the Newton equilibrium (R(q_eq, 0, 0) = 0)."""
    state = equilibria(uncoupled, [0.3])[0]
    response = simulate_equations(uncoupled, state, {}, duration=2)
    assert np.max(np.abs(response.coordinates - state.coordinates)) < 1e-12


def test_jacobi_integral_is_conserved_in_vacuo():
    """In vacuo the equations are gyroscopic with a potential: H = ½q̇ᵀMq̇ + V(q) is
    constant. θ = 0.3 with precone 0.05 (deflected equilibrium, Coriolis terms active),
    a large multi-direction disturbance (tip 0.04: the cubic terms matter). Measured drift
    4e-7 of H at rtol 1e-6 and 1.5e-9 at 1e-8 (it follows the tolerance)."""
    response = simulate("seed-eq15", 0.3, {"tip_flap": 0.04, "tip_lag_velocity": 0.04,
                                           "tip_twist": 0.01},
                        duration=3, vacuum=True, precone=0.05, modes=3, amplitude_bound=1.0)
    assert response.success
    equations = build_equations(response.case)
    energy = jacobi_integral(equations, response.equilibrium, response.coordinates,
                             response.velocities)
    assert energy[0] > 0
    assert np.max(np.abs(energy - energy[0])) < 2e-6 * energy[0]
    # The motion exchanges energy between kinetic and potential parts.
    kinetic = 0.5 * np.einsum("ki,ij,kj->k", response.velocities, np.eye(equations.size)
                              * equations.structural_mass, response.velocities)
    assert np.ptp(kinetic) > 0.5 * energy[0]


def test_potential_of_the_jacobi_integral():
    """V(q) by Gauss quadrature of the static residual: converged in the nodes, and
    ½ΔqᵀKΔq (K from the complex-step linearization, symmetric in vacuo) for small Δq."""
    equations = build_equations("seed-eq15", modes=3, lock_number=0.0, precone=0.05)
    state = equilibria(equations, [0.3])[0]
    mass, _, stiffness = equations.linearize(state.coordinates, 0.3, state.inflow)
    rng = np.random.default_rng(3)
    delta = rng.normal(size=equations.size)
    delta /= np.max(np.abs(delta))
    zero = np.zeros(equations.size)
    for size in (1e-2, 1e-3):
        q = state.coordinates + size * delta
        quadratic = 0.5 * size**2 * delta @ stiffness @ delta
        potential = jacobi_integral(equations, state, q, zero)
        assert abs(potential - quadratic) < 20 * size * abs(quadratic)  # O(Δq³)
        assert jacobi_integral(equations, state, q, zero, nodes=16) == pytest.approx(
            potential, rel=1e-13)
    velocity = rng.normal(size=equations.size)
    assert jacobi_integral(equations, state, state.coordinates, velocity) == pytest.approx(
        0.5 * velocity @ mass @ velocity, rel=1e-13)


def test_energy_is_not_conserved_with_aerodynamics():
    """The energy test can fail: with air the disturbance energy decays, at the rate of the
    closed form. Rigid blade, θ = 0, steady strip theory, no drag, β_pc = 0: the flap
    motion from β(0) = 10⁻³ is β = β₀e^{σt}(cos ω_d t − (σ/ω_d) sin ω_d t), σ = −γ/16,
    ω_d = √(ω_β² − σ²) (lag decoupled to first order), and the Jacobi integral is
    H = ½(β̇²/3 + ω_β²β²/3) (I_b = 1/3; the static residual is linear to first order).
    H(t) along the run within 10⁻⁵ of H(0) (the second-order terms and rtol 10⁻⁷;
    measured 2e-7); after two revs H has fallen to 4.955e-4 of H(0)."""
    flap, beta0 = 1.15, 1e-3
    response = simulate("seed-eq15", 0.0, {"tip_flap": beta0}, duration=2, model="rigid",
                        flap_frequency=flap, lag_frequency=0.7, aero="steady",
                        drag_coefficient=0.0, precone=0.0, rtol=1e-7)
    equations = build_equations(response.case)
    energy = jacobi_integral(equations, response.equilibrium, response.coordinates,
                             response.velocities)
    t = response.time
    sigma = -response.case.blade.lock_number / 16
    omega = math.sqrt(flap**2 - sigma**2)
    decay = beta0 * np.exp(sigma * t)
    beta = decay * (np.cos(omega * t) - sigma / omega * np.sin(omega * t))
    rate = -decay * (sigma**2 / omega + omega) * np.sin(omega * t)
    expected = 0.5 * (rate**2 / 3 + flap**2 * beta**2 / 3)
    assert np.max(np.abs(energy - expected)) < 1e-5 * expected[0]
    assert energy[-1] / energy[0] == pytest.approx(4.955e-4, rel=1e-3)


# --------------------------------------------------------------------------- linearized


def test_linearized_and_nonlinear_responses_differ_at_second_order(uncoupled):
    """The difference of the two responses is quadratic in the amplitude: relative to the
    response it halves when the disturbance halves (measured 2.1e-5 at 1e-3)."""
    state = equilibria(uncoupled, [0.2])[0]
    relative = []
    for amplitude in (1e-3, 5e-4):
        nonlinear = simulate_equations(uncoupled, state, {"tip_lag": amplitude}, duration=3)
        linear = simulate_equations(uncoupled, state, {"tip_lag": amplitude}, duration=3,
                                    linearized=True)
        assert linear.method == "expm" and linear.success
        dn, dl = nonlinear.tip_deviation()["v"], linear.tip_deviation()["v"]
        relative.append(np.max(np.abs(dn - dl)) / np.max(np.abs(dl)))
    assert relative[0] < 5e-5
    assert relative[1] / relative[0] == pytest.approx(0.5, abs=0.05)


def test_linearized_response_equals_the_modal_solution():
    """exp(Aψ)y₀ sampled by repeated propagation equals Σ c_k e^{s_k ψ} φ_k (numpy.eig)."""
    equations = build_equations("seed-eq15", modes=2)
    state = equilibria(equations, [0.25])[0]
    response = simulate_equations(equations, state, {"tip_flap": 1e-3, "V2_velocity": 1e-4},
                                  duration=5, linearized=True)
    result = analyze(equations, state)
    values, vectors = np.linalg.eig(result.state_matrix())
    y0 = disturbance_state(equations, state, {"tip_flap": 1e-3, "V2_velocity": 1e-4})
    coefficients = np.linalg.solve(vectors, y0)
    modal = (vectors @ (coefficients[:, None] * np.exp(np.outer(values, response.time)))).real
    n = equations.size
    expected = state.coordinates[:, None] + modal[:n]
    assert np.max(np.abs(response.coordinates.T - expected)) < 1e-12
    assert np.max(np.abs(response.velocities.T - modal[n:])) < 1e-12


# --------------------------------------------------------------------------- the system


def test_jacobian_is_exact():
    """The Jacobian of the first-order system equals central differences of its right-hand
    side at a disturbed state (Greenberg: M depends on q), and the state matrix of the
    linearization at the equilibrium."""
    equations = build_equations("seed-fig2", modes=2)
    state = equilibria(equations, [0.2])[0]
    motion = _Motion(equations, state)
    y = disturbance_state(equations, state, {"tip_flap": 0.02, "tip_lag_velocity": 0.01})
    jacobian = motion.jacobian(0.0, y)
    step = 1e-6
    columns = [(motion.rhs(0.0, y + step * e) - motion.rhs(0.0, y - step * e)) / (2 * step)
               for e in np.eye(y.size)]
    difference = np.array(columns).T
    assert np.max(np.abs(jacobian - difference)) < 1e-6 * np.max(np.abs(jacobian))
    at_rest = motion.jacobian(0.0, np.zeros_like(y))
    assert np.max(np.abs(at_rest - analyze(equations, state).state_matrix())) < 1e-9


@pytest.mark.parametrize("settings, constant", [
    ({"aero": "quasi-steady"}, True), ({"lock_number": 0.0}, True),
    ({"aero": "greenberg"}, False)])
def test_mass_matrix_dependence_on_the_state(settings, constant):
    """The integrator skips M(q) when it is constant (quasi-steady, in vacuo): check that
    the residual's q̈ coefficient is indeed state-independent there, and not for Greenberg."""
    equations = build_equations("seed-eq15", modes=2, **settings)
    state = equilibria(equations, [0.2])[0]
    motion = _Motion(equations, state)
    assert motion.constant_mass is constant
    q = state.coordinates + 0.05
    qd = np.full(equations.size, 0.1)
    mass = equations.mass_and_force(q, qd, theta=state.theta, inflow=state.inflow)[0]
    change = np.max(np.abs(mass - motion.mass))
    assert bool(change < 1e-13) is constant


# --------------------------------------------------------------------------- disturbances


def test_tip_disturbances_move_only_their_tip():
    equations = build_equations("seed-eq15", modes=4)
    state = equilibria(equations, [0.1])[0]
    n = equations.size
    for name, (direction, kind) in TIP_DISTURBANCES.items():
        y = disturbance_state(equations, state, {name: 2e-3})
        part = y[n:] if kind == "velocity" else y[:n]
        assert not np.any(y[:n] if kind == "velocity" else y[n:])
        w, v, phi = equations.tip(part)
        tip = {"flap": w, "lag": v, "torsion": phi}
        for key, value in tip.items():
            assert value == pytest.approx(2e-3 if key == direction else 0.0, abs=1e-15)
        # First-mode shape of the direction: mostly its first coordinate.
        index = np.flatnonzero(equations.directions == direction)
        assert abs(part[index[0]]) > 10 * np.max(np.abs(part[index[1:]]))
    y = disturbance_state(equations, state, {"W2": 1e-3, "PHI1_velocity": -2e-3,
                                             "tip_lag": 0.0})
    assert y[equations.coordinate_names.index("W2")] == 1e-3
    assert y[n + equations.coordinate_names.index("PHI1")] == -2e-3
    assert np.count_nonzero(y) == 2


def test_bad_disturbances_name_the_allowed_ones():
    equations = build_equations("seed-eq15", modes=2, torsion="rigid")
    state = equilibria(equations, [0.0])[0]
    with pytest.raises(ParameterError, match="unknown disturbance 'tip_twist'.*tip_lag"):
        disturbance_state(equations, state, {"tip_twist": 1e-3})
    with pytest.raises(ParameterError, match="finite number"):
        disturbance_state(equations, state, {"tip_lag": float("nan")})
    assert "tip_twist" not in disturbance_names(equations)
    assert "PHI1" not in disturbance_names(equations)


@pytest.mark.parametrize("changes, word", [
    ({"duration": 0.0}, "duration"), ({"samples_per_revolution": 10}, "samples_per_revolution"),
    ({"amplitude_bound": -1.0}, "amplitude_bound"), ({"method": "RK45"}, "method"),
    ({"rtol": 1e-20}, "rtol must be a number from 2.3e-14"),
    ({"rtol": 2.29e-14}, "rtol must be a number from 2.3e-14")])
def test_bad_run_settings(changes, word):
    with pytest.raises(ParameterError, match=word):
        simulate("seed-eq15", 0.0, modes=1, **changes)


def test_the_least_rtol_the_message_gives_is_accepted():
    """The bound the message prints is the bound: typed back, it passes (once printed to
    three digits, 2.22e-14, below 100 eps, and refused by the message that named it); and it
    is not below scipy's own floor of 100 eps (2.2e-14 was, and scipy's solvers warned and
    raised it)."""
    from hingeless.analyses.response import MIN_RTOL, check_run

    with pytest.raises(ParameterError) as refused:
        check_run(1.0, rtol=0.0)
    printed = float(str(refused.value).split("from ")[1].split(" ")[0])
    floor = 100.0 * np.finfo(float).eps
    assert printed == MIN_RTOL and floor <= MIN_RTOL < 1.05 * floor
    check_run(1.0, rtol=printed)


# --------------------------------------------------------------------------- results


@pytest.fixture(scope="module")
def short():
    return simulate("seed-eq15", 0.1, {"tip_flap": 1e-3}, duration=2, modes=2)


def test_samples_and_json_record(short):
    assert short.time.size == 2 * 36 + 1
    assert np.allclose(np.diff(short.time), TWO_PI / 36)
    record = short.to_dict()
    tips = {"tip_flap", "tip_lag", "tip_twist"}
    assert set(record) == {"time", *tips, "equilibrium", "success", "message",
                           "outside_validity"}
    assert set(record["equilibrium"]) == tips | {"induced_inflow"}
    assert record["tip_flap"][0] == pytest.approx(short.equilibrium.tip_flap + 1e-3)
    assert record["equilibrium"]["induced_inflow"] == short.equilibrium.inflow
    json.dumps(record, allow_nan=False)


def test_netcdf_and_csv_round_trip(short, tmp_path):
    path = tmp_path / "r.nc"
    short.to_netcdf(path)
    with xr.open_dataset(path, engine="h5netcdf") as data:
        assert data.tip_lag.attrs["units"] == "R" and data.tip_twist.attrs["units"] == "rad"
        assert data.time.attrs["units"] == "rad"
        np.testing.assert_array_equal(data.tip_flap.values, short.tip_flap)
        np.testing.assert_array_equal(data.q.values, short.coordinates)
        assert list(data.coordinate.values) == list(short.coordinate_names)
        assert data.attrs["success"] == 1 and data.attrs["theta"] == 0.1
        assert 'name = "seed-eq15"' in data.attrs["case_toml"]
    csv = tmp_path / "r.csv"
    short.to_csv(csv)
    frame = pd.read_csv(csv, index_col="time")
    np.testing.assert_allclose(frame["tip_lag"].values, short.tip_lag, rtol=1e-11, atol=1e-16)
    assert list(frame.columns[:3]) == ["tip_flap", "tip_lag", "tip_twist"]


# --------------------------------------------------------------------------- command line

runner = CliRunner()


def test_cli_simulate_json_contract():
    result = runner.invoke(app, ["simulate", "--theta", "0.2", "--set", "modes=2",
                                 "--disturb", "tip_lag=0.001", "--duration", "1.5", "--json"])
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""
    data = json.loads(result.stdout)
    assert set(data) == {"time", "tip_flap", "tip_lag", "tip_twist", "equilibrium",
                         "success", "message", "outside_validity", "model"}
    assert data["model"]["case"] == "seed-eq15" and data["model"]["modes"] == 2
    assert data["success"] is True and isinstance(data["message"], str)
    time = np.array(data["time"])
    assert time[-1] == pytest.approx(1.5 * TWO_PI)
    assert np.all(np.diff(time) <= TWO_PI / 20 + 1e-12)  # at least 20 per revolution
    assert len(data["tip_lag"]) == time.size
    assert data["tip_lag"][0] == pytest.approx(data["equilibrium"]["tip_lag"] + 1e-3)


def test_cli_simulate_text_and_files(tmp_path):
    nc, csv, png = tmp_path / "a.nc", tmp_path / "a.csv", tmp_path / "a.png"
    result = runner.invoke(app, ["simulate", "--set", "modes=2", "--duration", "2",
                                 "--disturb", "tip_flap=0.003", "--disturb", "tip_lag=0.001",
                                 "--output", str(nc), "--output", str(csv), "--plot",
                                 str(png)])
    assert result.exit_code == 0, result.stderr
    assert "tip_flap=0.003" in result.stdout and "tip_lag=0.001" in result.stdout
    assert "integrated to psi" in result.stdout
    assert nc.stat().st_size > 0 and csv.stat().st_size > 0 and png.stat().st_size > 1000


def test_cli_simulate_growth_is_not_an_error():
    result = runner.invoke(app, ["simulate", "--theta", "0.4", "--set", "coupling=0",
                                 "--set", "coupling_model=compliance",
                                 "--set", "modes=2", "--bound", "0.00105", "--duration", "40",
                                 "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["success"] is True and "amplitude bound" in data["message"]
    assert data["time"][-1] < 40 * TWO_PI


@pytest.mark.parametrize("args, words", [
    (["--disturb", "tip_lagg=0.001"], ["--disturb", "tip_lagg", "tip_lag", "V1"]),
    (["--disturb", "tip_lag=x"], ["--disturb", "finite number"]),
    (["--disturb", "tip_lag"], ["--disturb", "NAME=VALUE"]),
    # a name given twice was summed silently (issue 18 item 6)
    (["--disturb", "tip_lag=0.002", "--disturb", "tip_lag=0.001"],
     ["--disturb tip_lag is given twice (0.002 and 0.001)"]),
    (["--theta", "0:0.3:4"], ["--theta", "one VALUE"]),
    (["--duration", "-1"], ["duration"]),
    (["--output", "a.txt"], ["--output", ".nc"]),
])
def test_cli_simulate_errors(args, words):
    result = runner.invoke(app, ["simulate", "--set", "modes=1", *args])
    assert result.exit_code == 2, result.stdout
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: ")
    for word in words:
        assert word in lines[0]
