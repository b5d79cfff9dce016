"""The eigenvalues' exact derivatives along the equilibrium path, ds/dθ (docs/theory.md §20):
against central differences of converged equilibria (Richardson), on seed-eq15 and a blade
with a section table, frozen, quasi-static and dynamic inflow; against the closed form of the
rigid blade in vacuo, whose state matrix turns with the pitch; the batch against the one
point.
"""

import numpy as np
import pytest

from hingeless.analyses.analysis import build_equations
from hingeless.analyses.equilibrium import continuation_path, solve_equilibria, solve_equilibrium
from hingeless.analyses.linear import analyze, light_analysis
from hingeless.model.stacking import stack_equations
from hingeless.analyses.slopes import eigenvalue_slopes, stacked_slopes
from roots import assert_roots_close, match

NONUNIFORM = "examples/hingeless-nonuniform.toml"


def _analysis(equations, theta):
    return analyze(equations, solve_equilibria(equations, continuation_path([theta])[0])[-1])


def _central(equations, analysis, step):
    """(s(θ + h) − s(θ − h))/2h, each root followed by optimal assignment (Newton converged
    at θ ± h from the analysis' equilibrium)."""
    eq = analysis.equilibrium
    out = []
    for sign in (1.0, -1.0):
        state = solve_equilibrium(equations, eq.theta + sign * step,
                                  coordinates=eq.coordinates, inflow=eq.inflow)
        values = light_analysis(equations, state).eigenvalues
        out.append(values[match(values, analysis.eigenvalues)])
    return (out[0] - out[1]) / (2.0 * step)


@pytest.mark.parametrize("case", ["seed-eq15", NONUNIFORM])
@pytest.mark.parametrize("inflow", ["frozen", "quasi-static", "dynamic"])
def test_slopes_against_richardson_central_differences(case, inflow):
    """The FD's own precision: Richardson's (4D(h/2) − D(h))/3 with h = 2e-3 rad has a
    truncation error ~h⁴ and the equilibria's convergence (residual 1e-12) spread over 2h,
    ~1e-9 per rev per rad; measured agreement 1e-9–2e-8 (the largest slopes ~1.8)."""
    equations = build_equations(case, inflow_dynamics=inflow)
    analysis = _analysis(equations, 0.2)
    slopes = eigenvalue_slopes(equations, analysis)
    coarse, fine = _central(equations, analysis, 2e-3), _central(equations, analysis, 1e-3)
    richardson = (4.0 * fine - coarse) / 3.0
    assert np.abs(slopes).max() > 0.5  # roots that move
    np.testing.assert_allclose(slopes, richardson, rtol=0, atol=1e-7)
    # Without the path term ∂A/∂z · dz/dθ (a zero tangent) it is wrong by far more.
    eq = analysis.equilibrium
    partial = stacked_slopes(equations, np.append(eq.coordinates, eq.inflow)[None],
                             np.array([eq.theta]), np.zeros((1, equations.size + 1)),
                             analysis.eigenvalues[None])[0]
    assert np.abs(partial - richardson).max() > 1e-2


def test_slopes_of_the_rigid_blade_in_vacuo_against_the_closed_form():
    """The rigid flap-lag blade in vacuo with R̄ = 1: its equilibrium stays at β = ζ = 0 and
    its springs turn with the pitch, K(θ) = diag(0, I) + T(θ) S T(θ)ᵀ (S the springs, I the
    flap inertia whose centrifugal stiffness I Ω² does not turn), M = I·1: ω² the
    eigenvalues of M⁻¹K(θ), and ds/dθ = i (dω²/dθ)/(2ω) in closed form."""
    equations = build_equations("seed-eq15", model="rigid", lock_number=0.0, precone=0.0,
                                coupling=1.0)
    at_zero = _analysis(equations, 0.0)
    inertia = at_zero.mass[1, 1]
    springs = np.diag(np.diag(at_zero.stiffness) - [0.0, inertia])  # (lag, flap)
    theta = 0.3
    analysis = _analysis(equations, theta)
    np.testing.assert_array_equal(analysis.tangent, 0.0)  # the path does not move
    s1, s2 = springs[0, 0], springs[1, 1]
    c, s = np.cos(theta), np.sin(theta)
    a, d, b = s1 * c * c + s2 * s * s, inertia + s1 * s * s + s2 * c * c, (s2 - s1) * s * c
    da, db = (s2 - s1) * np.sin(2 * theta), (s2 - s1) * np.cos(2 * theta)
    root = np.hypot(0.5 * (a - d), b)
    expected = []
    for sign in (1.0, -1.0):
        lam = 0.5 * (a + d) + sign * root
        dlam = sign * (0.5 * (a - d) * da + b * db) / root  # (a + d)' = 0
        omega = np.sqrt(lam / inertia)
        expected.append((1j * omega, 1j * dlam / inertia / (2.0 * omega)))
    values = np.array([v for v, _ in expected])
    assert_roots_close(analysis.eigenvalues, values, rtol=0, atol=1e-13)
    slopes = eigenvalue_slopes(equations, analysis)[match(analysis.eigenvalues, values)]
    np.testing.assert_allclose(slopes, [ds for _, ds in expected], rtol=0, atol=1e-13)
    assert np.abs(slopes).min() > 0.3


@pytest.mark.parametrize("inflow", ["frozen", "quasi-static"])
def test_the_batch_is_the_one_point_slopes(inflow):
    cases = [build_equations("seed-eq15", inflow_dynamics=inflow, lambda_lag=v)
             for v in (0.05, 0.1, 0.15)]
    analyses = [_analysis(e, t) for e, t in zip(cases, (0.1, 0.2, 0.3))]
    one = [eigenvalue_slopes(e, a, roots=[0, 2]) for e, a in zip(cases, analyses)]
    states = np.array([np.append(a.equilibrium.coordinates, a.equilibrium.inflow)
                       for a in analyses])
    batch = stacked_slopes(stack_equations(cases), states,
                           np.array([a.theta for a in analyses]),
                           np.array([a.tangent for a in analyses]),
                           np.array([a.eigenvalues[[0, 2]] for a in analyses]))
    np.testing.assert_allclose(batch, np.array(one), rtol=1e-10, atol=1e-13)


def test_the_newton_refinement_in_lockstep_is_the_one_point_one():
    """critical_steps with refinement="newton" of several points driven by the lockstep
    engine (their slope requests batched, the bracket's two ends in one) and one by one:
    the same crossings, roots and counts; θ_crit to the batched arithmetic's rounding."""
    from hingeless.analyses.critical import critical_steps
    from hingeless.analyses.lockstep import LockstepEngine
    from hingeless.analyses.requests import run, solve

    equations = [build_equations("seed-eq15", lambda_lag=lag, kappa=kappa)
                 for lag, kappa in ((0.05, 0.003), (0.06, 0.003), (0.05, 0.0032),
                                    (0.02, 0.0025))]
    stats = {}
    together = run([critical_steps(e, 0.0, 0.6, refinement="newton") for e in equations],
                   LockstepEngine(equations), stats=stats)
    assert stats.get("batched_slope", 0) >= 2
    for eqs, lock in zip(equations, together):
        alone = solve(critical_steps(eqs, 0.0, 0.6, refinement="newton"))
        assert lock.crossing is not None and alone.crossing is not None
        assert lock.crossing[0] == pytest.approx(alone.crossing[0], abs=1e-10)
        assert lock.crossing[2] == alone.crossing[2]
        assert (lock.evaluations, lock.slopes) == (alone.evaluations, alone.slopes)
        assert lock.slopes >= 2


def _stencil(equations, analysis, step):
    """The five-point central difference (−s(θ+2h) + 8s(θ+h) − 8s(θ−h) + s(θ−2h))/12h of
    converged eigenvalues (truncation ~h⁴/30 s⁽⁵⁾), each root paired by optimal assignment."""
    eq = analysis.equilibrium
    out = {}
    for k in (-2, -1, 1, 2):
        state = solve_equilibrium(equations, eq.theta + k * step,
                                  coordinates=eq.coordinates, inflow=eq.inflow)
        values = light_analysis(equations, state).eigenvalues
        out[k] = values[match(values, analysis.eigenvalues)]
    return (-out[2] + 8.0 * out[1] - 8.0 * out[-1] + out[-2]) / (12.0 * step)


@pytest.mark.parametrize("case, settings, theta", [
    # precone 0.04, a CSV section table with pretwist, c.g. offset and root cutout
    ("examples/hingeless-soft-inplane.toml", {"inflow_dynamics": "dynamic"}, 0.15),
    (NONUNIFORM, {"inflow_dynamics": "dynamic", "aero": "steady"}, 0.2),
    (NONUNIFORM, {"inflow_dynamics": "quasi-static", "aero": "quasi-steady", "modes": 3}, 0.2),
    ("seed-eq15", {"inflow_dynamics": "quasi-static", "modes": 8}, 0.25),
    ("seed-eq15", {"inflow_dynamics": "dynamic", "damping_flap": 0.02, "damping_lag": 0.01,
                   "damping_torsion": 0.01}, 0.2),
    ("seed-eq15", {"inflow_dynamics": "dynamic", "model": "rigid"}, 0.2),
    # λ₀ < 0 (sign(λ₀) = −1 in D's path derivative), the seed's k = 3/8
    ("seed-eq15", {"inflow_dynamics": "dynamic", "aero": "quasi-steady", "inflow": "seed",
                   "rotary_inertia": True}, -0.1),
])
def test_slopes_against_five_point_differences_on_other_models(case, settings, theta):
    """The options the Richardson test above leaves out (precone with a CSV table, the
    steady and quasi-steady air, N = 3 and 8, structural damping, the rigid blade in air,
    a negative inflow) against the five-point differences at h = 2e-3 and 1e-3 rad
    extrapolated, (16 D(h/2) − D(h))/15: truncation ~h⁶, and the equilibria converged to a
    residual of 1e-12 (not to rounding) differenced over 12h, ~1e-9 per rev per rad;
    measured 5e-11–1.9e-9 (the two differences themselves 2e-9–1.7e-7 apart; without the
    path term the slopes are off by more than 1e-2)."""
    equations = build_equations(case, **settings)
    analysis = _analysis(equations, theta)
    slopes = eigenvalue_slopes(equations, analysis)
    coarse, fine = _stencil(equations, analysis, 2e-3), _stencil(equations, analysis, 1e-3)
    assert np.abs(slopes).max() > 0.4
    np.testing.assert_allclose(slopes, (16.0 * fine - coarse) / 15.0, rtol=0, atol=1e-8)


@pytest.mark.parametrize("inflow", ["quasi-static", "dynamic"])
def test_at_zero_inflow_the_slope_is_the_one_from_above(inflow):
    """θ = 0 of the untwisted seed blade: λ₀ = 0, where D = 4|λ₀| − T_λ has a kink and the
    roots move as |θ| (the flap root's damping by ∓3.9 per rev per rad either side). The
    slope is the derivative from above (θ increasing, as the scan and the refinement go):
    against the one-sided difference (4s(h) − s(2h) − 3s(0))/2h, h = 1e-5 rad (truncation
    ~h² s‴, rounding 1e-13/h: ≲ 1e-7), and far from the one from below."""
    equations = build_equations("seed-eq15", inflow_dynamics=inflow)
    analysis = _analysis(equations, 0.0)
    assert analysis.equilibrium.inflow == 0.0
    slopes = eigenvalue_slopes(equations, analysis)
    eq, base = analysis.equilibrium, analysis.eigenvalues
    sides = {}
    for sign in (1.0, -1.0):
        found = []
        for step in (1e-5, 2e-5):
            state = solve_equilibrium(equations, sign * step, coordinates=eq.coordinates,
                                      inflow=eq.inflow)
            values = light_analysis(equations, state).eigenvalues
            found.append(values[match(values, base)])
        sides[sign] = sign * (4.0 * found[0] - found[1] - 3.0 * base) / 2e-5
    np.testing.assert_allclose(slopes, sides[1.0], rtol=0, atol=1e-6)
    assert np.abs(sides[1.0] - sides[-1.0]).max() > 5.0


def test_a_value_that_is_not_a_root_has_no_slope():
    """NaN, not a number that looks like a slope: the values 1e-3 off the roots (the null
    vectors' estimated distance to a root 1e-3, above ROOT_DISTANCE); the roots themselves
    all have theirs."""
    equations = build_equations("seed-eq15", inflow_dynamics="dynamic")
    analysis = _analysis(equations, 0.2)
    eq = analysis.equilibrium
    arguments = (np.append(eq.coordinates, eq.inflow)[None], np.array([eq.theta]),
                 analysis.tangent[None])
    assert np.isfinite(stacked_slopes(equations, *arguments, analysis.eigenvalues[None])).all()
    off = stacked_slopes(equations, *arguments, (analysis.eigenvalues + 1e-3)[None])
    assert np.isnan(off).all()


def test_a_slope_request_without_a_path_tangent_is_nan_for_that_analysis_only():
    """An analysis whose static Jacobian is singular has no tangent: its slope is NaN (the
    Newton refinement then bisects), the other analysis' of the same request its own."""
    import dataclasses

    from hingeless.analyses.requests import EigenvalueSlopes

    equations = build_equations("seed-eq15")
    first, second = _analysis(equations, 0.1), _analysis(equations, 0.2)
    values = (complex(first.eigenvalues[0]), complex(second.eigenvalues[0]))
    both = EigenvalueSlopes(equations, (first, second), values).solve()
    lost = EigenvalueSlopes(equations, (dataclasses.replace(first, tangent=None), second),
                            values).solve()
    assert np.isnan(lost[0]) and lost[1] == both[1]
    assert both[1] == pytest.approx(eigenvalue_slopes(equations, second, roots=[0])[0],
                                    rel=1e-12)  # a batch of two against one: rounding


def test_a_coalescing_pair_has_no_slope_and_one_nearby_its_exact_one():
    """The rigid blade's flap pair at θ = 0.2 turns real at a Lock number γ* (bisected to
    the last bit): a defective double root, where ds/dθ is unbounded and the two roots the
    eigen-analysis splits by rounding have condition ~1e6 > CONDITION_LIMIT: NaN, on both
    sides of γ*; the lag root's slope stays. At γ* + 1e-3 the pair is real and apart, its
    slopes (±75.8) against five-point differences at h = 2e-6 and 1e-6 extrapolated, whose
    own precision |D(h) − D(h/2)|/15 is 5e-7 (measured agreement 3.9e-7)."""
    def at(lock):
        equations = build_equations("seed-eq15", model="rigid", lock_number=lock)
        return equations, _analysis(equations, 0.2)

    low, high = 15.0, 20.0  # complex pair at 15, two real roots at 20
    assert at(low)[1].eigenvalues.size == 2 and at(high)[1].eigenvalues.size == 3
    while True:
        middle = 0.5 * (low + high)
        if middle in (low, high):
            break
        if at(middle)[1].eigenvalues.size == 3:
            high = middle
        else:
            low = middle
    for lock in (low, high):
        equations, analysis = at(lock)
        slopes = eigenvalue_slopes(equations, analysis)
        lag = int(np.argmax(analysis.eigenvalues.imag))  # ω ≈ 1.21 per rev
        assert np.isfinite(slopes[lag]) and abs(slopes[lag]) > 0.1
        assert np.isnan(np.delete(slopes, lag)).all()
    equations, analysis = at(high + 1e-3)
    slopes = eigenvalue_slopes(equations, analysis)
    coarse, fine = _stencil(equations, analysis, 2e-6), _stencil(equations, analysis, 1e-6)
    assert np.abs(slopes).max() > 50.0
    np.testing.assert_allclose(slopes, (16.0 * fine - coarse) / 15.0, rtol=0, atol=2e-6)


def test_the_null_vectors_of_an_exactly_singular_matrix():
    """_null_vectors where numpy's solve refuses (a matrix exactly singular, as B(s) at a
    root whose pencil rounds to singular): the stack shifted off by rounding gives the
    exact null vectors. Closed form: the rank-one matrix u vᴴ has right null vectors ⊥ v
    and left ⊥ u; on a 2 × 2 stack both are one direction each."""
    from hingeless.analyses.slopes import _null_vectors

    u, v = np.array([1.0, 2.0j]), np.array([3.0, -1.0 + 1.0j])
    singular = np.outer(u, np.conj(v))
    regular = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-9]])  # nearly singular, solvable
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(singular, np.ones(2))
    right, left = _null_vectors(np.stack([singular, regular]))
    for vector, across in ((right[0], v), (left[0], u)):
        assert np.linalg.norm(vector) == pytest.approx(1.0, abs=1e-14)
        assert abs(np.vdot(across, vector)) < 1e-12 * np.linalg.norm(across)
    for vector, matrix in ((right[1], regular), (left[1], regular.T)):
        assert np.linalg.norm(matrix @ vector) < 1e-8


def test_the_memory_check_of_a_seeded_pass_bounds_its_peak(monkeypatch):
    """A seeded, complex-stepped pass (the slopes') is checked by its own D directions
    (SEEDED_PASS_BYTES; before, by a linearization's, about ten times too little for every
    root's slopes): the estimate bounds the pass's traced peak, within 50 %, and a pass
    that would not fit stops before it starts."""
    import tracemalloc

    from hingeless import resources
    from hingeless.errors import ResourceError
    from hingeless.model.equations import BladeEquations
    from hingeless.model.linearization import SEEDED_PASS_BYTES
    from hingeless.model.parameters import Blade, Options
    from test_stations import tapered_table

    eqs = BladeEquations(Blade(root_cutout=0.1, sections=tapered_table(
        np.linspace(0.1, 1.0, 300))), Options(modes=6, inflow_dynamics="dynamic"))
    n, rng = eqs.size, np.random.default_rng(3)
    spans = ((0, eqs.nb), (eqs.nb, 2 * eqs.nb), (2 * eqs.nb, n))

    def seeds(points, directions):
        out = {key: rng.normal(size=(points, directions, b - a)) for kind in "qda"
               for key, (a, b) in zip(eqs._direction_blocks(kind), spans)}
        out.update(lam=rng.normal(size=(points, directions, 1)),
                   lamd=rng.normal(size=(points, directions, 1)))
        return out

    def state(points):
        return (np.full((points, n), 1e-3) + 1e-30j, np.full(points, 0.1) + 1e-30j,
                np.full(points, 0.05) + 0j)

    for points, directions in ((1, 2), (2, 38)):
        arguments = state(points) + (seeds(points, directions),)
        eqs.directional_derivatives(*arguments, thrust=True)  # warm
        tracemalloc.start()
        try:
            eqs.directional_derivatives(*arguments, thrust=True)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        estimate = SEEDED_PASS_BYTES * resources.jet_bytes(points, eqs.basis.x.size,
                                                           directions)
        assert peak <= estimate <= 1.5 * peak, (points, directions, peak, estimate)
    # Every root's slopes (D = 2k = 74) of 8 points: about 2.4 GB, where a linearization of
    # 8 points is estimated at 0.23 GB (not even checked: below CHECKED_ABOVE).
    monkeypatch.setattr(resources, "available_memory", lambda: 2_000_000_000)
    assert eqs.jet_bytes(8) < 0.8 * 2e9
    with pytest.raises(ResourceError, match=r"at 8 operating points at once on 2392 "
                       r"quadrature nodes \(N = 6, a 300-station section table\) needs "
                       r"about 2\.\d GB of memory and 2\.0 GB is available"):
        eqs.directional_derivatives(*state(8), seeds(8, 74), thrust=True)


def test_roots_out_of_range_or_not_integers_are_one_line_parameter_errors():
    """``roots`` are indices into the analysis's eigenvalues, -n to n - 1 (a negative one
    from the end, as a list's): one out of range, a float (it was truncated: 1.5 gave root
    1's slope), a bool or a bare integer is a ParameterError (a ValueError) naming roots
    and the range, not a bare IndexError."""
    from hingeless.errors import ParameterError

    equations = build_equations("seed-eq15", modes=2)
    analysis = _analysis(equations, 0.1)
    n = analysis.eigenvalues.size
    every = eigenvalue_slopes(equations, analysis)
    assert np.array_equal(eigenvalue_slopes(equations, analysis, roots=[-1, 0]),
                          every[[n - 1, 0]], equal_nan=True)  # the same numbers, bit for bit
    allowed = f"from {-n} to {n - 1} (the analysis has {n} eigenvalues)"
    for roots, said in (([n], f"roots: index {n} is out of range; give indices {allowed}"),
                        ([0, -n - 1], f"roots: index {-n - 1} is out of range; give indices "
                                      f"{allowed}"),
                        ([1.5], f"roots must be integer indices {allowed}, got 1.5"),
                        ([True], f"roots must be integer indices {allowed}, got True"),
                        (3, f"roots must be a sequence of root indices {allowed}, got 3"),
                        ([[0], [0, 1]], f"roots must be a sequence of root indices {allowed}"
                                        ", got [[0], [0, 1]]")):
        with pytest.raises(ParameterError) as caught:
            eigenvalue_slopes(equations, analysis, roots=roots)
        assert str(caught.value) == said
        assert isinstance(caught.value, ValueError)
    assert eigenvalue_slopes(equations, analysis, roots=[]).shape == (0,)
