"""The jet linearization against complex-step and exact-difference oracles.

The oracle uses only :meth:`BladeEquations.residual` on plain (complex) arrays:
complex-step derivatives in q, λ and θ, the central difference with a unit step in q̇
(exact: R is quadratic in the rates) and the difference in q̈ (exact: R is linear in it).
Agreement is asked to 1e-12 of each matrix's largest entry.
"""

import numpy as np
import pytest

from hingeless import build_equations, resolve_case, solve_equilibrium

H = 1e-30


def oracle(eqs, q, theta, lam):
    n = eqs.size
    eye = np.eye(n) * (1j * H)
    stiffness = eqs.residual(q + eye, theta=theta, inflow=lam).imag.T / H
    inflow_column = eqs.residual(q + 0j, theta=theta, inflow=lam + 1j * H).imag / H
    theta_column = eqs.residual(q + 0j, theta=theta + 1j * H, inflow=lam).imag / H
    unit = np.eye(n)
    rows = eqs.residual(q, np.vstack([unit, -unit]), theta=theta, inflow=lam)
    damping = 0.5 * (rows[:n] - rows[n:]).T
    rows = eqs.residual(q, None, np.vstack([unit, np.zeros(n)]), theta=theta, inflow=lam)
    mass = (rows[:n] - rows[n]).T
    return stiffness, inflow_column, theta_column, damping, mass


CASES = [
    dict(),
    dict(aero="quasi-steady"),
    dict(aero="steady"),
    dict(torsion="rigid"),
    dict(model="rigid"),
    dict(lock_number=0.0),
    dict(coupling_model="axes"),
    dict(coupling_model="compliance"),
    dict(precone=0.1, coupling=0.5),
    dict(inflow="seed"),
    dict(model="rigid", lock_number=0.0),
    dict(precone=0.1, coupling=0.5, coupling_model="compliance", aero="quasi-steady"),
]


@pytest.mark.parametrize("settings", CASES, ids=lambda s: ",".join(f"{k}={v}" for k, v in
                                                                     s.items()) or "default")
def test_jet_linearization_matches_the_oracles(settings):
    case = resolve_case("seed-eq15", modes=3, **settings)
    eqs = build_equations(case)
    eq = solve_equilibrium(eqs, 0.25)
    # A deformed state with nonzero twist and lag, off the equilibrium too.
    q = eq.coordinates + 0.01 * np.sin(np.arange(eqs.size) + 1.0)
    lam = eq.inflow
    lin = eqs.linearization(q, eq.theta, lam, with_theta=True)
    want = oracle(eqs, q, eq.theta, lam)
    got = (lin.stiffness[0], lin.inflow_column[0], lin.theta_column[0], lin.damping[0],
           lin.mass[0])
    for name, a, b in zip(("K", "dR/dlambda", "dR/dtheta", "C", "M"), got, want):
        scale = max(np.max(np.abs(b)), 1e-300)
        assert np.max(np.abs(a - b)) <= 1e-12 * scale, name
    np.testing.assert_allclose(lin.residual[0], eqs.residual(q, theta=eq.theta, inflow=lam),
                               rtol=0, atol=1e-15 * np.max(np.abs(lin.residual)))
    # The static Jacobian's inflow row against the complex step.
    n = eqs.size
    z = np.concatenate([q, [lam]]) + np.eye(n + 1) * (1j * H)
    row = eqs._inflow_row(z[:, :n], eq.theta, z[:, n]).imag / H
    _, jac = eqs.static_jacobian(q, eq.theta, lam)
    np.testing.assert_allclose(jac[n], row, rtol=0, atol=1e-14)
    np.testing.assert_allclose(jac[:n, :n], lin.stiffness[0], rtol=0, atol=0)


def test_mass_and_force_with_rates():
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    eq = solve_equilibrium(eqs, 0.2)
    n = eqs.size
    q = eq.coordinates
    qd = 0.05 * np.cos(np.arange(n))
    mass, force = eqs.mass_and_force(q, qd, theta=eq.theta, inflow=eq.inflow)
    rows = eqs.residual(q, qd, np.vstack([np.eye(n), np.zeros(n)]), theta=eq.theta,
                        inflow=eq.inflow)
    np.testing.assert_allclose(mass, (rows[:n] - rows[n]).T, rtol=0,
                               atol=1e-13 * np.max(np.abs(mass)))
    np.testing.assert_allclose(force, rows[n], rtol=0, atol=1e-15 * np.max(np.abs(force)))


def test_a_batch_is_its_points():
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    qs = [solve_equilibrium(eqs, t) for t in (0.1, 0.2, 0.3)]
    q = np.stack([e.coordinates for e in qs])
    lin = eqs.linearization(q, [e.theta for e in qs], [e.inflow for e in qs], with_theta=True)
    for p, e in enumerate(qs):
        one = eqs.linearization(e.coordinates, e.theta, e.inflow, with_theta=True)
        for a, b in zip(lin, one):
            if b is None:  # a field not asked for (inflow_rate_column: with the thrust)
                assert a is None
                continue
            # Equal to rounding: the matrix products of a batch may round differently.
            np.testing.assert_allclose(a[p], b[0], rtol=0, atol=1e-14 * max(np.max(np.abs(b)), 1.0))


def test_mass_and_stiffness_are_the_linearizations_to_the_bit():
    """The pass with the coordinate and acceleration blocks only gives the full pass's M
    and K bit for bit (each block its own arithmetic), and M and K are the oracle's."""
    eqs = build_equations(resolve_case("seed-eq15", modes=3))
    qs = [solve_equilibrium(eqs, t) for t in (0.0, 0.15, 0.3)]
    q = np.stack([e.coordinates for e in qs])
    thetas, inflows = [e.theta for e in qs], [e.inflow for e in qs]
    mass, stiffness = eqs.mass_and_stiffness(q, thetas, inflows)
    lin = eqs.linearization(q, thetas, inflows)
    assert np.array_equal(mass, lin.mass) and np.array_equal(stiffness, lin.stiffness)
    want_k, _, _, _, want_m = oracle(eqs, q[2], thetas[2], inflows[2])
    for got, want in ((stiffness[2], want_k), (mass[2], want_m)):
        assert np.max(np.abs(got - want)) <= 1e-12 * np.max(np.abs(want))


@pytest.mark.parametrize("settings", CASES + [
    dict(inflow_dynamics="dynamic"), dict(root_cutout=0.1, damping_flap=0.01, modes=3)])
def test_mass_and_stiffness_are_the_linearizations_at_any_state(settings):
    """Every model variant, at a deflected state that is no equilibrium (random q, a pitch
    and inflow of each point's own): M and K of the pass with those blocks only are the
    full linearization's bit for bit."""
    eqs = build_equations(resolve_case("seed-eq15", **settings))
    rng = np.random.default_rng(11)
    q = 0.03 * rng.standard_normal((4, eqs.size))
    thetas, inflows = np.array([0.0, 0.1, 0.2, 0.35]), np.array([0.0, 0.02, 0.04, 0.06])
    mass, stiffness = eqs.mass_and_stiffness(q, thetas, inflows)
    lin = eqs.linearization(q, thetas, inflows)
    assert mass.shape == stiffness.shape == (4, eqs.size, eqs.size)
    assert np.array_equal(mass, lin.mass) and np.array_equal(stiffness, lin.stiffness)


# ---------------------------------------------------------------------------------------
# The jets' arithmetic against its plain formulas, bit for bit. The reference writes each
# block's rule with numpy's broadcasting and nothing else (no factor repeated over the
# directions, none kept on a jet, no block updated in place): the arithmetic of
# hingeless.model.jets must give the same numbers to the last bit, block by block.

from hingeless.model.jets import ZERO, Jet, integrals, sin_cos  # noqa: E402


def _wide(value):
    return value[:, None, :] if isinstance(value, np.ndarray) and value.ndim == 2 else value


def _reference_mul(x, y):
    """(x y)' = x' y + x y' with the blocks of both (absent: exact zero)."""
    blocks = {}
    if y.value is not None:
        blocks = {key: a * _wide(y.value) for key, a in x.blocks.items()}
    if x.value is not None:
        for key, b in y.blocks.items():
            term = _wide(x.value) * b
            blocks[key] = term if key not in blocks else blocks[key] + term
    value = None if x.value is None or y.value is None else x.value * y.value
    return value, blocks


def _reference_div(x, y):
    """(x / y)' = x' / y − (x / y) y' / y."""
    blocks = {key: a / _wide(y.value) for key, a in x.blocks.items()}
    if x.value is None:
        return None, blocks
    value = x.value / y.value
    for key, b in y.blocks.items():
        term = (_wide(value) * b) / _wide(y.value)
        blocks[key] = -term if key not in blocks else blocks[key] - term
    return value, blocks


def _same(jet, value, blocks):
    assert (jet.value is None) == (value is None)
    if value is not None:
        assert np.array_equal(jet.value, value) and jet.value.dtype == np.asarray(value).dtype
    assert set(jet.blocks) == set(blocks)
    for key, b in blocks.items():
        a = jet.blocks[key]
        assert a.shape == np.shape(b) and a.dtype == b.dtype and np.array_equal(a, b), key


def _jets(rng, batch=5, nodes=7, dtype=float):
    """Jets of the shapes a pass meets: tables (1, D, G) shared by the batch, per-point
    blocks (batch, D, G), one-direction blocks (batch, 1, G), a rate field with no value."""
    def arr(*shape):
        a = rng.standard_normal(shape)
        return a + 1j * rng.standard_normal(shape) * 1e-3 if dtype is complex else a

    value = lambda: arr(batch, nodes) + 3.0  # noqa: E731  (away from zero: divisors)
    return [
        Jet(value(), {"qv": arr(1, 4, nodes)}),
        Jet(value(), {"qv": arr(batch, 4, nodes), "qw": arr(1, 4, nodes),
                      "lam": arr(batch, 1, nodes)}),
        Jet(value(), {"qw": arr(batch, 4, nodes), "th": arr(batch, 1, nodes),
                      "qf": arr(batch, 2, nodes)}),
        Jet(None, {"dv": arr(1, 4, nodes)}),
        Jet(arr(batch, 1) + 2.0, {"lam": arr(batch, 1, 1), "qv": arr(batch, 4, 1)}),
    ]


@pytest.mark.parametrize("dtype", [float, complex])
def test_jet_arithmetic_is_its_plain_formulas_to_the_bit(dtype):
    rng = np.random.default_rng(7)
    jets = _jets(rng, dtype=dtype)
    constants = [2.5, rng.standard_normal((5, 1)), rng.standard_normal((1, 1)),
                 rng.standard_normal((5, 7)), rng.standard_normal(7)]
    for x in jets:
        for y in jets:
            if x.value is not None and y.value is not None and x.value.shape != y.value.shape:
                continue  # (a column times a field: the same rules, covered below)
            _same(x * y, *_reference_mul(x, y))
            # the same jets again: a factor kept on a jet is the one made the first time
            _same(x * y, *_reference_mul(x, y))
            if y.value is not None:
                _same(x / y, *_reference_div(x, y))
            want = {**x.blocks}
            for key, b in y.blocks.items():
                want[key] = b if key not in want else want[key] + b
            _same(x + y, None if x.value is None and y.value is None else
                  (x.value if y.value is None else y.value if x.value is None
                   else x.value + y.value), want)
            want = {**x.blocks}
            for key, b in y.blocks.items():
                want[key] = -b if key not in want else want[key] - b
            if x.value is not None and y.value is not None:
                _same(x - y, x.value - y.value, want)
        for c in constants:
            if x.value is None or np.broadcast_shapes(np.shape(c), x.value.shape) == \
                    x.value.shape:
                _same(x * c, None if x.value is None else x.value * c,
                      {key: a * _wide(c) for key, a in x.blocks.items()})
                _same(c * x, None if x.value is None else x.value * c,
                      {key: a * _wide(c) for key, a in x.blocks.items()})
                _same(x / c, None if x.value is None else x.value / c,
                      {key: a / _wide(c) for key, a in x.blocks.items()})
        if x.value is not None:
            value = 1.5 / x.value
            _same(1.5 / x, value, {key: a * _wide(-value / x.value)
                                   for key, a in x.blocks.items()})
            s, c = sin_cos(x)
            _same(s, np.sin(x.value), {key: a * _wide(np.cos(x.value))
                                       for key, a in x.blocks.items()})
            _same(c, np.cos(x.value), {key: a * _wide(-np.sin(x.value))
                                       for key, a in x.blocks.items()})
    assert x * 0.0 is ZERO and (x * 1.0) is x


def test_jet_products_are_exact_on_polynomials():
    """x³ − 2x² + 5x at small binary numbers in two directions d₁ = 1, d₂ = 2 (a table shared by the
    batch): every product and sum is exact in binary, so the value and the derivative
    3x² − 4x + 5 times each direction are the exact integers."""
    x = np.array([[1.0, 2.0, -3.0], [4.0, 0.5, 7.0]])
    jet = Jet(x, {"qv": np.array([[[1.0, 1.0, 1.0], [2.0, 2.0, 2.0]]])})
    p = jet * jet * jet - 2.0 * (jet * jet) + 5.0 * jet
    assert np.array_equal(p.value, x**3 - 2 * x**2 + 5 * x)
    slope = 3 * x**2 - 4 * x + 5
    assert np.array_equal(p.blocks["qv"], np.stack([slope, 2 * slope], axis=1))
    q = (jet * jet) / jet  # x² / x = x, its derivative 1 per unit direction, exactly
    assert np.array_equal(q.value, x)
    assert np.array_equal(q.blocks["qv"], np.broadcast_to([[[1.0], [2.0]]], (2, 2, 3)))
    (column,) = integrals([jet], np.array([[1.0], [1.0], [1.0]]))
    assert np.array_equal(column.value, x.sum(axis=1, keepdims=True))
    assert np.array_equal(column.blocks["qv"], np.array([[[3.0], [6.0]]]))
