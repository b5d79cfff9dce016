"""The implicit Radau IIA integrator of the time response (hingeless.analyses.integrator).

References: closed-form solutions (a damped oscillator; an ODE with a state-dependent mass
whose solution is known implicitly) and scipy.integrate.Radau, the same method on the
explicit right-hand side ẏ = E⁻¹f (method="scipy-Radau"), whose results the implicit
form must reproduce to the integrator's tolerance in every model the time response takes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hingeless.analyses import response as response_module
from hingeless.analyses.integrator import (BUTCHER, MU_COMPLEX, MU_REAL, NODES, STAGE_RATES,
                                           TRANSFORM, TRANSFORM_INVERSE, UNMEASURED_STEPS,
                                           ImplicitRadau)
from hingeless.analyses.response import simulate
from hingeless.model.equations import BladeEquations


def test_tableau_is_radau_iia():
    """Row sums are the nodes, the last row is the weights (stiffly accurate), the
    quadrature is exact to degree 4 (order 5), and T block-diagonalizes A⁻¹."""
    assert np.allclose(BUTCHER.sum(axis=1), NODES, rtol=0, atol=1e-15)
    for k in range(5):
        assert abs(BUTCHER[-1] @ NODES ** k - 1.0 / (k + 1)) < 1e-15
    block = TRANSFORM_INVERSE @ STAGE_RATES @ TRANSFORM
    expected = np.array([[MU_REAL, 0, 0], [0, MU_COMPLEX.real, -MU_COMPLEX.imag],
                         [0, MU_COMPLEX.imag, MU_COMPLEX.real]])
    assert np.max(np.abs(block - expected)) < 1e-12


class _Oscillator:
    """x'' + 2ζωx' + ω²x = 0 as F = (ẋ − v, m v̇ + c v + k x) with mass m."""

    def __init__(self, mass=2.0, omega=3.0, zeta=0.01):
        self.m, self.c, self.k = mass, 2 * zeta * omega * mass, omega * omega * mass

    def residual(self, y, ydot):
        return np.column_stack([ydot[:, 0] - y[:, 1],
                                self.m * ydot[:, 1] + self.c * y[:, 1] + self.k * y[:, 0]])

    def matrices(self, y):
        return np.diag([1.0, self.m]), np.array([[0.0, -1.0], [self.k, self.c]])

    def rate(self, y):
        return np.array([y[1], -(self.c * y[1] + self.k * y[0]) / self.m])


def _run(system, y0, end, rtol, atol):
    solver = ImplicitRadau(system, 0.0, y0, end, rtol=rtol, atol=atol)
    while solver.status == "running":
        assert solver.step() is None
    return solver


def test_damped_oscillator_matches_the_closed_form():
    """20 periods of a lightly damped oscillator at rtol 1e-8: the end state and the dense
    output at interior times equal x = e^{−ζωt}cos(ω_d t) + ... to 1e-6."""
    system = _Oscillator()
    omega, zeta = 3.0, 0.01
    wd = omega * math.sqrt(1 - zeta * zeta)

    def exact(t):
        a = zeta * omega
        x = np.exp(-a * t) * (np.cos(wd * t) + a / wd * np.sin(wd * t))
        v = -np.exp(-a * t) * (omega * omega / wd) * np.sin(wd * t)
        return x, v

    end = 20 * 2 * math.pi / wd
    solver = _run(system, np.array([1.0, 0.0]), end, 1e-8, 1e-10)
    x, v = exact(end)
    assert abs(solver.y[0] - x) < 1e-6 and abs(solver.y[1] - v) < 1e-6
    dense = solver.dense_output()
    inside = np.linspace(solver.t_old, solver.t, 4)
    assert np.max(np.abs(dense(inside)[0] - exact(inside)[0])) < 1e-6


def test_linear_system_stops_newton_after_one_iteration():
    """A linear system with its exact (constant) E and ∂F/∂y: the simplified Newton iteration
    is Newton's, exact after one iteration (the stage equations are affine in Z), and the
    contraction rate it measures is rounding. So every step but the first and one in
    UNMEASURED_STEPS + 1 (which measure the rate again) takes one residual pass, and the
    response is still the closed form's (to 1e-6 at rtol 1e-8, as above)."""
    omega, zeta = 3.0, 0.01
    wd = omega * math.sqrt(1 - zeta * zeta)
    end = 20 * 2 * math.pi / wd
    solver = ImplicitRadau(_Oscillator(), 0.0, np.array([1.0, 0.0]), end, rtol=1e-8,
                           atol=1e-10)
    steps = 0
    while solver.status == "running":
        assert solver.step() is None
        steps += 1
    measured = steps - solver.single_iteration_steps
    assert steps > 1000
    assert measured <= steps / (UNMEASURED_STEPS + 1) + 5
    assert solver.residual_passes <= steps + measured + 10
    a = zeta * omega
    x = math.exp(-a * end) * (math.cos(wd * end) + a / wd * math.sin(wd * end))
    assert abs(solver.y[0] - x) < 1e-6


def test_one_iteration_steps_leave_little_to_a_second(monkeypatch):
    """What a step stopped after one Newton iteration leaves: the correction a second
    iteration would make (computed here after each such step) stays within 20 Newton
    tolerances κ (2 % of the local error tolerance) where the blade's large flap motion in
    vacuo makes the contraction rate grow from step to step (measured 5 κ; 73 κ without the
    check of the last step at the next step's first pass); in the median it is about κ."""
    from hingeless.analyses import integrator

    left = []
    collocation = ImplicitRadau._collocation

    def checked(self, h, z0, scale):
        out = collocation(self, h, z0, scale)
        converged, iterations, z = out[:3]
        if converged and iterations == 1:
            g = TRANSFORM_INVERSE @ self.system.residual(self.y + z, (STAGE_RATES @ z) / h)
            dw = np.empty_like(g)
            dw[0] = integrator._solve(self.lu_real, g[0])
            rest = integrator._solve(self.lu_complex, g[1] + 1j * g[2])
            dw[1], dw[2] = rest.real, rest.imag
            left.append(integrator._norm(dw / scale) / self.newton_tol)
        return out

    monkeypatch.setattr(ImplicitRadau, "_collocation", checked)
    response = simulate("seed-eq15", 0.3, {"tip_flap": 0.01}, vacuum=True, duration=0.5,
                        modes=2)
    assert response.success and len(left) >= 5
    assert max(left) < 20.0 and np.median(left) < 2.0


class _StateMass:
    """(1 + y²) ẏ = 1: the solution satisfies y + y³/3 = t + y₀ + y₀³/3 (a mass that
    depends on the state, as Greenberg's apparent mass does)."""

    def residual(self, y, ydot):
        return (1.0 + y * y) * ydot - 1.0

    def matrices(self, y):
        rate = 1.0 / (1.0 + y[0] ** 2)
        return np.array([[1.0 + y[0] ** 2]]), np.array([[2.0 * y[0] * rate]])

    def rate(self, y):
        return 1.0 / (1.0 + y * y)


def test_state_dependent_mass_matches_the_implicit_solution():
    solver = _run(_StateMass(), np.array([0.5]), 10.0, 1e-9, 1e-12)
    y = solver.y[0]
    assert abs(y + y ** 3 / 3 - (10.0 + 0.5 + 0.5 ** 3 / 3)) < 1e-7


CASES = [
    ("seed-eq15", 0.2, {"tip_lag": 1e-3}, dict(coupling=0.0)),
    ("seed-eq15", 0.4, {"tip_lag": 1e-3}, dict(coupling=0.0)),
    ("seed-eq15", 0.3, {"tip_flap": 0.01}, dict(vacuum=True)),
    ("seed-eq15", 0.2, {"tip_lag": 1e-3}, dict(model="rigid")),
    ("seed-eq15", 0.2, {"tip_lag": 1e-3}, dict(aero="quasi-steady")),
    ("seed-eq15", 0.2, {"tip_lag": 1e-3, "inflow": 1e-3}, dict(inflow_dynamics="dynamic")),
    ("seed-eq15", 0.2, {"tip_lag": 1e-3}, dict(inflow_dynamics="quasi-static")),
]


@pytest.mark.parametrize("case, theta, disturbance, settings", CASES)
def test_implicit_radau_reproduces_scipy_radau(case, theta, disturbance, settings):
    """The same method on the explicit right-hand side: every tip history (and λ) within
    10 rtol of the motion's size at every sample (measured: 1e-8 to 1e-7 of it)."""
    common = dict(duration=0.5, **settings)
    if settings.get("model") != "rigid":
        common["modes"] = 2
    own = simulate(case, theta, disturbance, method="Radau", **common)
    reference = simulate(case, theta, disturbance, method="scipy-Radau", **common)
    assert own.success and reference.success
    assert np.array_equal(own.time, reference.time)
    size = max(np.max(np.abs(d)) for d in reference.tip_deviation().values())
    for key in ("tip_flap", "tip_lag", "tip_twist"):
        assert np.max(np.abs(getattr(own, key) - getattr(reference, key))) < 10 * own.rtol * size
    if reference.inflow_history is not None:
        swing = np.max(np.abs(reference.inflow_history - reference.inflow))
        assert np.max(np.abs(own.inflow_history - reference.inflow_history)) < 10e-6 * swing
    assert abs(own.steps - reference.steps) <= 0.1 * reference.steps


def test_section_table_example_reproduces_scipy_radau():
    own = simulate("examples/hingeless-soft-inplane.toml", 0.1, duration=0.3, modes=2)
    reference = simulate("examples/hingeless-soft-inplane.toml", 0.1, duration=0.3, modes=2,
                         method="scipy-Radau")
    size = max(np.max(np.abs(d)) for d in reference.tip_deviation().values())
    for key in ("tip_flap", "tip_lag", "tip_twist"):
        assert np.max(np.abs(getattr(own, key) - getattr(reference, key))) < 10e-6 * size


def test_no_mass_matrix_per_evaluation(monkeypatch):
    """The implicit form needs no M(q, q̇) jet pass per evaluation: with Greenberg's
    state-dependent mass, M is formed only for the Jacobians (a few per run) and the start,
    and a step costs one or two batched residual passes, one in most steps (scipy's Radau:
    7, each with M)."""
    calls = []
    original = BladeEquations.mass_and_force

    def counted(self, *args, **kwargs):
        calls.append(1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(BladeEquations, "mass_and_force", counted)
    response = simulate("seed-eq15", 0.2, {"tip_lag": 1e-3}, duration=1.0, modes=2)
    assert response.method == "Radau" and response.steps > 100
    assert len(calls) < 0.1 * response.steps
    assert response.evaluations < 1.5 * response.steps


def test_quasi_static_inflow_is_an_algebraic_state():
    """Quasi-static, the implicit Radau carries λ as an index-1 algebraic state (E's λ
    column zero; its accuracy is in the comparison with scipy above): the samples stay
    (Δq, Δq̇), λ(ψ) is reported beside them."""
    response = simulate("seed-eq15", 0.2, duration=0.3, modes=2,
                        inflow_dynamics="quasi-static")
    assert response.method == "Radau" and response_module._integrator("Radau") is ImplicitRadau
    assert response.coordinates.shape == response.velocities.shape
    assert response.inflow_history.shape == response.time.shape
    assert np.ptp(response.inflow_history) > 0.0
