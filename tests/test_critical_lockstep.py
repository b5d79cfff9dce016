"""θ_crit in lockstep (issue 12): many grid points scan θ and refine their brackets
together (:func:`hingeless.analyses.lockstep.critical_points`), with the semantics of the
single-point :func:`hingeless.analyses.critical.search_critical_pitch`.

The scan, the stride, the root matching and the refinement's iterations (Newton's by
default, Brent's with ``refinement="brent"``) are the same code for both
(:func:`hingeless.analyses.critical.critical_steps`); only the arithmetic of the batched
steps rounds differently, so θ_crit is compared at the refinement tolerance, 1e-8 rad
(measured ~1e-12), and the labels, names, counts and scan points must be equal.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from hingeless.analyses import equilibrium, linear, requests
from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.errors import ConvergenceError
from hingeless.analyses.continuation import light_step, predict_jacobian
from hingeless.analyses.critical import _brent_steps, search_critical_pitch
from hingeless.analyses.linear import root_order
from hingeless.analyses.requests import drive
from hingeless.analyses import lockstep, stacked_eigen
from hingeless.model.equations import DIRECTIONS
from hingeless.studies import sweeps

TOLERANCE = 1e-8  # the refinement tolerance of critical_pitch [rad]


def _same(lock, single):
    if single.theta_crit is None:
        assert lock.theta_crit is None
    else:
        assert lock.theta_crit == pytest.approx(single.theta_crit, abs=TOLERANCE)
        assert lock.frequency == pytest.approx(single.frequency, abs=1e-6)
    assert (lock.label, lock.name) == (single.label, single.name)
    assert [r.name for r in lock.unstable_at_start] == \
        [r.name for r in single.unstable_at_start]
    assert [(t, r.name) for t, r in lock.excluded] == \
        [(pytest.approx(t, abs=TOLERANCE), r.name) for t, r in single.excluded]
    # The scan's analyses are the same; the refinement may stop one iteration apart when
    # the margins differ in the last digits.
    assert abs(lock.evaluations - single.evaluations) <= 1


# Crossing points (lag 2, lag 3 ...), points stable over the whole range, one unstable at
# the start (precone 0.05, lambda_lag 0.05, kappa 0.001), at N = 2 for speed.
POINTS = [dict(lambda_lag=lag, kappa=kappa, precone=pc) for lag, kappa, pc in [
    (0.05, 0.001, 0.05), (0.03, 0.001, 0.05), (0.1, 0.001, 0.05), (0.15, 0.002, 0.1),
    (0.2, 0.004, 0.0), (0.02, 0.002, 0.0), (0.1, 0.006, 0.1)]]


@pytest.fixture(scope="module")
def equations():
    return [build_equations("seed-eq15", modes=2, **p) for p in POINTS]


@pytest.mark.parametrize("filters", [{}, {"band": (0.5, 2.0)}, {"min_growth": 2e-3}])
def test_lockstep_theta_crit_equals_critical_pitch(equations, filters):
    together = lockstep.critical_points(equations, 0.0, 0.6, **filters)
    kinds = set()
    for eqs, lock in zip(equations, together):
        single = search_critical_pitch(eqs, 0.0, 0.6, **filters)
        _same(lock, single)
        kinds.add("start" if single.at_start else "none" if single.theta_crit is None
                  else "crossing")
    if not filters:  # the grid holds every kind of outcome
        assert kinds == {"start", "none", "crossing"}


def test_a_range_that_starts_above_zero(equations):
    together = lockstep.critical_points(equations[:4], 0.05, 0.4)
    for eqs, lock in zip(equations[:4], together):
        _same(lock, search_critical_pitch(eqs, 0.05, 0.4))


def test_a_window_carries_a_few_points_at_once_with_the_same_outcomes(equations, monkeypatch):
    """With a window of 3 the 7 points are carried at most 3 at a time, a finished point
    making room for the next; every outcome is the one of critical_pitch."""
    original = lockstep.answer_steps
    sizes = []
    monkeypatch.setattr(lockstep, "answer_steps", lambda requests, *engine: sizes.append(
        len(requests)) or original(requests, *engine))
    together = lockstep.critical_points(equations, 0.0, 0.6, window=3)
    assert max(sizes) == 3 and sizes.count(3) > len(sizes) // 2
    for eqs, lock in zip(equations, together):
        _same(lock, search_critical_pitch(eqs, 0.0, 0.6))


def test_a_point_whose_batched_newton_fails_goes_on_alone(equations, monkeypatch):
    # The batched Newton "fails" for point 2 from the 4th round on: that point takes its
    # steps by the single-point path from there, with the same outcome.
    original = lockstep.LockstepPath.newton
    calls = {"rounds": 0}

    def flaky(self, index, z, theta, jacobian, **rules):
        z, norm, its, ok = original(self, index, z, theta, jacobian, **rules)
        calls["rounds"] += 1
        if calls["rounds"] >= 4:
            ok = ok & (np.asarray(index) != 2)
        return z, norm, its, ok

    monkeypatch.setattr(lockstep.LockstepPath, "newton", flaky)
    alone = []
    original_step = requests.light_step
    monkeypatch.setattr(requests, "light_step",
                        lambda eqs, *request: alone.append(eqs) or original_step(eqs, *request))
    together = lockstep.critical_points(equations, 0.0, 0.6)
    assert sum(eqs is equations[2] for eqs in alone) >= 2  # its last light steps
    for eqs, lock in zip(equations, together):
        _same(lock, search_critical_pitch(eqs, 0.0, 0.6))


def test_a_point_that_fails_alone_is_returned_as_its_failure(equations, monkeypatch):
    last = len(equations) - 1
    original = lockstep.LockstepPath.newton
    monkeypatch.setattr(lockstep.LockstepPath, "newton", lambda self, index, *a, **rules: (
        lambda out: out[:3] + (out[3] & (np.asarray(index) != last),))(
            original(self, index, *a, **rules)))
    original_step = requests.light_step

    def failing(eqs, theta, history, references=()):
        if eqs is equations[last] and theta > 0.005:
            raise ConvergenceError("equilibrium did not converge at theta = ...")
        return original_step(eqs, theta, history, references)

    monkeypatch.setattr(requests, "light_step", failing)
    together = lockstep.critical_points(equations, 0.0, 0.6, failures=(ConvergenceError,))
    assert isinstance(together[last], ConvergenceError)
    for eqs, lock in zip(equations[:last], together[:last]):
        _same(lock, search_critical_pitch(eqs, 0.0, 0.6))


def test_critical_sweep_in_lockstep_chunks_serial_and_workers_agree():
    grid = {"lambda_lag": [0.04, 0.1, 0.15], "precone": [0.05, 0.1]}
    spec = sweeps.make_spec(resolve_case("seed-eq15", modes=2), sweeps.axes_of(grid),
                            critical=True, theta_range=(0.0, 0.3), chunk_points=3)
    serial = sweeps.run_sweep(spec)
    parallel = sweeps.run_sweep(spec, workers=2)
    for name in serial.data_vars:
        assert np.array_equal(serial[name].values, parallel[name].values), name
    for lag in grid["lambda_lag"]:
        for pc in grid["precone"]:
            case = resolve_case("seed-eq15", modes=2, lambda_lag=lag, precone=pc)
            single = sweeps.critical_point(case, (0.0, 0.3))
            point = serial.sel(lambda_lag=lag, precone=pc)
            assert np.isfinite(single["theta_crit"])
            assert point.theta_crit.item() == pytest.approx(single["theta_crit"],
                                                            abs=TOLERANCE)
            assert point["name"].item() == single["name"]
            assert point.unstable_at_start.item() == single["unstable_at_start"]
            assert abs(point.evaluations.item() - single["evaluations"]) <= 1
            # The in-vacuo rotating frequencies come from one stacked linearization.
            for name in ("lag_frequency", "flap_frequency"):
                assert point[f"rotating_{name}"].item() == pytest.approx(single[name],
                                                                         rel=1e-12)


def _light_steps(engine, equations, thetas, histories):
    """The eigenvalues-only steps of the points ``equations`` made together, as a map's
    round makes them (:meth:`lockstep.LockstepEngine.answer` of their requests)."""
    return engine.answer([requests.EigenvaluesStep(e, float(t), tuple(h))
                          for e, t, h in zip(equations, thetas, histories)])


def test_batched_light_steps_equal_single_steps_to_rounding(equations):
    # The batched steps take Broyden's update (LockstepPath.newton): the same equilibria
    # and eigenvalues as the single-point chord steps to rounding, each point's iterations
    # its own (the same in the batch as alone); without the update the chord's rule and
    # iterations are the single-point ones.
    engine = lockstep.LockstepEngine(equations)
    runner = engine.main
    points = range(len(equations))
    first = _light_steps(engine, equations, [0.0] * len(equations), [()] * len(equations))
    thetas = np.linspace(0.02, 0.14, len(equations))  # each point its own θ
    made = _light_steps(engine, equations, thetas, [(f,) for f in first])
    starts = [runner._start(p, theta, (f,), lockstep.LIGHT_JACOBIAN_ORDER)
              for p, theta, f in zip(points, thetas, first)]
    chord = runner.solve(points, thetas, starts, broyden=False)
    for p, (eqs, theta, step) in enumerate(zip(equations, thetas, made)):
        alone = light_step(eqs, theta, (light_step(eqs, 0.0, ()),))
        assert step.theta == theta
        alone_in_batch = runner._steps([p], [theta], [starts[p]], requests.EigenvaluesStep)[0]
        assert step.equilibrium.iterations == alone_in_batch.equilibrium.iterations
        assert chord[2][p] == alone.equilibrium.iterations
        assert np.allclose(step.eigenvalues, alone.eigenvalues, rtol=0, atol=1e-10)
        assert np.allclose(chord[0][p, :-1], alone.equilibrium.coordinates, rtol=0,
                           atol=1e-12)
        # Two solutions of R(z) = 0 each to its residual: |Δz| ≤ ‖J⁻¹‖ (|R₁| + |R₂|) to
        # first order (a quarter more for the Jacobian's own change over Δz).
        bound = 1.25 * np.linalg.norm(np.linalg.inv(alone.static_jacobian), np.inf) * (
            step.equilibrium.residual + alone.equilibrium.residual)
        difference = np.append(step.equilibrium.coordinates - alone.equilibrium.coordinates,
                               step.equilibrium.inflow - alone.equilibrium.inflow)
        assert np.max(np.abs(difference)) <= bound


def test_brent_generator_takes_scipys_iterates():
    rng = np.random.default_rng(3)
    functions = [lambda x: x ** 3 - 2 * x - 5, lambda x: np.tanh(20 * (x - 0.3)) + 0.1 * x,
                 lambda x: (x - 0.123456789) * (1 + x * x), lambda x: np.sin(7 * x) - 0.2]
    brackets = [(2.0, 3.0), (0.0, 1.0), (0.0, 1.0), (0.3, 0.6)]
    for f, (a, b) in zip(functions, brackets):
        for _ in range(20):
            lo, hi = a + rng.uniform(0, 0.03), b - rng.uniform(0, 0.03)
            xtol = 10 ** rng.uniform(-12, -3)
            ours, theirs = [], []
            root = drive(_brent_steps(lo, hi, xtol, 4 * np.finfo(float).eps, 100),
                         lambda x: ours.append(x) or float(f(x)))
            expected = brentq(lambda x: theirs.append(x) or float(f(x)), lo, hi, xtol=xtol,
                              rtol=4 * np.finfo(float).eps, maxiter=100)
            assert root == expected and ours == theirs
    with pytest.raises(ValueError, match="different signs"):
        drive(_brent_steps(0.0, 1.0, 1e-8, 1e-15, 100), lambda x: 1.0 + x)


def test_root_order_of_a_stack_is_that_of_each_row():
    rng = np.random.default_rng(5)
    values = rng.normal(size=(6, 10)) + 1j * rng.normal(size=(6, 10))
    values.imag[:, 2:] = np.abs(values.imag[:, 2:])
    values[:, 1] = values[:, 0].conj()  # a pair: one member kept
    values[:, 3] = values[:, 2].real  # a real root, and a tie in the real part
    keep, order = root_order(values)
    for row, k, o in zip(values, keep, order):
        k1, o1 = root_order(row)
        assert np.array_equal(k, k1) and np.array_equal(o, o1)
        kept = row[k1]
        assert np.array_equal(o1, np.lexsort((kept.imag, -kept.real)))


def _double_root_eig(flap_last_bits, lag_last_bits, real_signs):
    """What eig may give for a blade whose uncoupled lag (coordinate 0) and flap
    (coordinate 1) frequencies are both 1.15/rev: the double root's two members with last
    bits and ±1e-17 real parts that rounding decides, in either column order."""
    values, vectors = [], []
    for k, (imag, sign) in enumerate(zip((lag_last_bits, flap_last_bits), real_signs)):
        for conj in (1, -1):
            values.append(sign * 1e-17 + conj * 1j * imag)
            shape = np.zeros(4, dtype=complex)
            shape[k], shape[2 + k] = 1.0, conj * 1j * imag
            vectors.append(shape / np.linalg.norm(shape))
    return np.array(values), np.array(vectors).T


@pytest.mark.parametrize("lag, flap, signs, swap", [
    (1.1499999999999995, 1.1499999999999997, (1, -1), False),
    (1.1499999999999997, 1.1499999999999995, (-1, 1), False),
    (1.1499999999999997, 1.1499999999999995, (1, 1), True),
    (1.15, 1.15, (0, 0), True),
])
def test_a_double_root_is_ordered_by_direction_not_by_rounding(lag, flap, signs, swap):
    # Before: lag or flap first as the last bits fell (the rigid blade in vacuo with equal
    # flap and lag frequencies did so on one BLAS and the other way round on another).
    values, vectors = _double_root_eig(flap, lag, signs)
    if swap:
        values, vectors = values[[2, 3, 0, 1]], vectors[:, [2, 3, 0, 1]]
    directions = np.array(["lag", "flap"])
    got, _, fractions = linear.eigen_parts(values, vectors, 2, np.ones(2), directions)
    assert [DIRECTIONS[j] for j in np.argmax(fractions, axis=1)] == ["lag", "flap"]
    np.testing.assert_allclose(got, [1.15j, 1.15j], atol=1e-15)
    # No tie, no change: the order of distinct roots is root_order's.
    apart = values.copy()
    apart[[0, 1] if not swap else [2, 3]] *= 1.01  # lag 1 % higher
    got, _, fractions = linear.eigen_parts(apart, vectors, 2, np.ones(2), directions)
    assert [DIRECTIONS[j] for j in np.argmax(fractions, axis=1)] == ["flap", "lag"]


def test_the_stacked_eigen_analysis_orders_a_double_root_as_one_point():
    # The rigid blade's uncoupled lag and flap at 1.15/rev, and a point where lag is lower.
    stiffness = np.array([np.diag([1.3225, 1.3225]), np.diag([1.0, 1.3225])])
    mass, damping = np.broadcast_to(np.eye(2), (2, 2, 2)), np.zeros((2, 2, 2))
    directions = np.array(["lag", "flap"])
    stacked = stacked_eigen.stacked_eigen_analysis(mass, damping, stiffness, np.ones((2, 2)),
                                              directions)
    for p, (values, modes, fractions) in enumerate(stacked):
        alone = linear.eigen_analysis(mass[p], damping[p], stiffness[p], np.ones(2),
                                         directions)
        assert np.array_equal(values, alone[0]) and np.array_equal(fractions, alone[2])
        assert [DIRECTIONS[j] for j in np.argmax(fractions, axis=1)] == ["lag", "flap"]
    np.testing.assert_allclose(stacked[0][0].imag, [1.15, 1.15], rtol=1e-15)


def test_predict_jacobian_is_exact_on_polynomials_of_its_order():
    from types import SimpleNamespace

    rng = np.random.default_rng(7)
    a, b, c = (rng.normal(size=(4, 4)) for _ in range(3))
    thetas = [0.1, 0.13, 0.18]  # uneven steps, as the strided scan makes them
    quadratic = [SimpleNamespace(theta=t, static_jacobian=a + b * t + c * t * t)
                 for t in thetas]
    linear = [SimpleNamespace(theta=t, static_jacobian=a + b * t) for t in thetas]
    target = 0.23
    np.testing.assert_allclose(predict_jacobian(target, quadratic, 2),
                               a + b * target + c * target ** 2, atol=1e-13)
    np.testing.assert_allclose(predict_jacobian(target, linear, 1),
                               a + b * target, atol=1e-13)
    # Order 1 is the extrapolation the eigenvalue sweeps always made, bit for bit.
    last, before = linear[-1], linear[-2]
    ratio = (target - last.theta) / (last.theta - before.theta)
    expected = last.static_jacobian + ratio * (last.static_jacobian - before.static_jacobian)
    assert np.array_equal(predict_jacobian(target, linear, 1), expected)
    # Fewer neighbours than the order asks for: the lower order.
    assert np.array_equal(predict_jacobian(target, quadratic[:2], 2),
                          predict_jacobian(target, quadratic[:2], 1))
    assert predict_jacobian(target, [], 2) is None


def test_the_hermite_and_lagrange_predictors_are_exact_on_their_polynomials_per_point():
    # The cubic Hermite polynomial through two values and slopes reproduces a cubic, the
    # Lagrange one through three values a quadratic (closed forms); P points each at its
    # own pitches in one call give each point's one-point call to the byte.
    rng = np.random.default_rng(11)
    size = 5
    a, b, c, d = rng.normal(size=(4, 3, size))  # three points' cubics, one per component
    theta = np.array([0.23, 0.31, 0.12])
    pitches = np.array([[0.10, 0.13, 0.18], [0.20, 0.24, 0.27], [0.02, 0.05, 0.09]])

    def cubic(t):
        t = t[:, None]
        return a + b * t + c * t ** 2 + d * t ** 3

    def slope(t):
        t = t[:, None]
        return b + 2.0 * c * t + 3.0 * d * t ** 2

    start, end = pitches[:, 1], pitches[:, 2]
    batch = equilibrium.hermite_extrapolation(theta, start, end, cubic(start), slope(start),
                                              cubic(end), slope(end))
    np.testing.assert_allclose(batch, cubic(theta), rtol=0, atol=1e-13)
    values = [a + b * t[:, None] + c * t[:, None] ** 2 for t in pitches.T]
    quadratic = equilibrium.lagrange_extrapolation(theta, list(pitches.T), values)
    np.testing.assert_allclose(quadratic, a + b * theta[:, None] + c * theta[:, None] ** 2,
                               rtol=0, atol=1e-13)
    for p in range(3):
        one = equilibrium.hermite_extrapolation(
            float(theta[p]), float(start[p]), float(end[p]), cubic(start)[p], slope(start)[p],
            cubic(end)[p], slope(end)[p])
        assert one.tobytes() == batch[p].tobytes()
        one = equilibrium.lagrange_extrapolation(
            float(theta[p]), [float(t) for t in pitches[p]], [v[p] for v in values])
        assert one.tobytes() == quadratic[p].tobytes()


def test_points_of_other_mode_bases_do_not_stack():
    # A root cutout gives each point its own mode basis (and thrust integrals): such
    # points never share a batch, so their results are those of the points alone.
    grid = {"root_cutout": [0.0, 0.1], "lambda_lag": [0.05, 0.1]}
    case = resolve_case("seed-eq15", modes=2, precone=0.05)
    one = build_equations(case.replace(root_cutout=0.1))
    assert lockstep.structure_key(one) != lockstep.structure_key(build_equations(case))
    spec = sweeps.make_spec(case, sweeps.axes_of(grid), critical=True,
                            theta_range=(0.0, 0.3), chunk_points=4)
    ds = sweeps.run_sweep(spec)
    eigen = sweeps.run_sweep(sweeps.make_spec(case, sweeps.axes_of(grid), [0.0, 0.1],
                                              chunk_points=4))
    for cutout in grid["root_cutout"]:
        for lag in grid["lambda_lag"]:
            point = case.replace(root_cutout=cutout, lambda_lag=lag)
            single = sweeps.critical_point(point, (0.0, 0.3))
            got = ds.sel(root_cutout=cutout, lambda_lag=lag)
            if np.isnan(single["theta_crit"]):
                assert np.isnan(got.theta_crit.item())
            else:
                assert got.theta_crit.item() == pytest.approx(single["theta_crit"],
                                                              abs=TOLERANCE)
            assert got["name"].item() == single["name"]
            alone = sweeps.eigen_point(point, [0.0, 0.1])
            values = eigen.sel(root_cutout=cutout, lambda_lag=lag).frequency.values
            expected = np.sort(alone["frequency"], axis=1)
            np.testing.assert_allclose(np.sort(values[:, :expected.shape[1]], axis=1),
                                       expected, rtol=1e-10, atol=1e-12)


def test_the_naming_of_a_result_ends_at_its_own_analysis_with_the_same_names(equations):
    """label_roots_steps(on_path=True): the result's analysis is the naming continuation's
    last step (one continuation step fewer), every root named as by label_roots, whose
    continuation solves that step again."""
    from hingeless.analyses.naming import _ZERO_NAMES, label_roots, label_roots_steps

    checked = 0
    for eqs in equations:
        result = search_critical_pitch(eqs, 0.0, 0.6)
        if result.stability is None:
            continue
        analysis = linear.analyze(eqs, result.stability.equilibrium)
        plain_steps = None  # the steps without on_path (its first pass)
        for on_path in (False, True):
            _ZERO_NAMES.clear()
            stats = {}
            named = requests.run([label_roots_steps(eqs, analysis, on_path=on_path)],
                                 stats=stats)[0]
            # θ = 0 a full step, the steps after it without root records
            steps = stats.get("single_step", 0) + stats.get("single_track", 0)
            if on_path:
                assert steps == plain_steps - (result.stability.theta > 0)
            else:
                plain_steps = steps
                assert steps == len(sweeps.theta_path([analysis.theta])[0])
        _ZERO_NAMES.clear()
        reference = label_roots(eqs, analysis)
        assert [(r.name, r.label, r.dominant, r.vacuum_frequency) for r in named.roots] == \
            [(r.name, r.label, r.dominant, r.vacuum_frequency) for r in reference.roots]
        assert [r.name for r in named.roots] == [r.name for r in result.stability.roots]
        checked += result.stability.theta > 0
    assert checked >= 2


def test_the_naming_of_a_result_takes_the_scans_equilibrium_at_zero(equations):
    """critical_result_steps: the naming's analysis at θ = 0 is made at the scan's first
    point (one full analysis there, no continuation step solving θ = 0 again; at a point
    unstable at the start the result's own analysis is it), which on the one-point path
    is the naming's own θ = 0 equilibrium bit for bit (the same Newton from the undeformed
    blade): every root's name, label, dominant direction and in-vacuo frequency those of
    label_roots, which solves θ = 0 again."""
    from hingeless.analyses.critical import critical_result_steps, critical_steps
    from hingeless.analyses.naming import _ZERO_NAMES, label_roots
    from hingeless.analyses.requests import ContinuationStep

    kinds = set()
    for eqs in equations:
        _ZERO_NAMES.clear()
        outcome = requests.solve(critical_steps(eqs, 0.0, 0.6))
        first = outcome.scan.first
        assert first.theta == 0.0
        again = ContinuationStep(eqs, 0.0, ()).solve().equilibrium
        np.testing.assert_array_equal(first.equilibrium.coordinates, again.coordinates)
        assert first.equilibrium.inflow == again.inflow
        stats = {}
        result = requests.run([critical_result_steps(eqs, outcome, 0.0, 0.6)], stats=stats)[0]
        if result.stability is None:
            assert not stats
            continue
        kinds.add("start" if result.at_start else "crossing")
        assert "single_step" not in stats
        assert stats["single_analyze"] == (1 if result.at_start else 2)
        _ZERO_NAMES.clear()
        reference = label_roots(eqs, linear.analyze(eqs, result.stability.equilibrium))
        assert [(r.name, r.label, r.dominant, r.vacuum_frequency, r.real, r.imag)
                for r in result.stability.roots] == \
            [(r.name, r.label, r.dominant, r.vacuum_frequency, r.real, r.imag)
             for r in reference.roots]
    assert kinds == {"start", "crossing"}


class _Rounds:
    """An engine that leaves every request to its one-point answer and keeps the requests
    of each round."""

    def __init__(self):
        self.rounds = []

    def answer(self, asked):
        self.rounds.append(list(asked))
        return [None] * len(asked)


def test_continuation_steps_start_between_anchors_and_reach_the_same_points(equations):
    """continuation_steps(anchors=...): a step between two solved points of the path starts
    from them (the naming of a θ_crit result from its scan's points), so the steps between
    anchors are asked in one round; a step beyond the anchors comes after them, from its
    own last steps; the steps reach the same equilibria as from the last steps, to Newton's
    convergence."""
    from hingeless.analyses.path import continuation_steps

    eqs = equations[4]
    anchors, history = [], []
    for theta in np.linspace(0.0, 0.24, 9):  # light steps every 0.03 rad
        history = (history + [light_step(eqs, float(theta), tuple(history))])[-3:]
        anchors.append(history[-1])
    thetas = [0.05, 0.1, 0.14, 0.2, 0.3]  # the last one beyond the anchors
    zero = linear.analyze(eqs, anchors[0].equilibrium)
    engine = _Rounds()
    anchored = requests.run([continuation_steps(eqs, thetas, [zero], anchors=anchors[1:])],
                            engine)[0]
    assert [[r.theta for r in asked] for asked in engine.rounds] == [thetas[:-1], thetas[-1:]]
    for request in engine.rounds[0]:
        low, high = request.history
        assert low.light and high.light and low.theta < request.theta < high.theta
        assert high.theta - low.theta == pytest.approx(0.03)
    last = engine.rounds[1][0].history  # beyond the anchors: from its own last steps
    assert [st.theta for st in last] == thetas[1:4] and not last[-1].light
    assert all(a is b for a, b in zip(last, anchored.records[1:4]))
    plain = requests.solve(continuation_steps(eqs, thetas, [zero]))
    assert [a.theta for a in anchored.records] == [b.theta for b in plain.records] == thetas
    for a, b in zip(anchored.records, plain.records):
        assert np.max(np.abs(a.equilibrium.coordinates - b.equilibrium.coordinates)) < 1e-9
        assert np.max(np.abs(a.eigenvalues - b.eigenvalues)) < 1e-8


def test_the_steps_between_sparse_anchors_are_asked_at_once_from_them(equations):
    """continuation_steps(anchors=...) with anchors 0.15 rad apart (the map scan's long
    strides): every step between them starts from the nearest anchor on either side (0.05
    and 0.1 from those at 0 and 0.15, 0.2 and 0.25 from those at 0.15 and 0.3), none from
    another step, all asked in one round; in lockstep they are one batch and the
    equilibria those of the plain continuation to Newton's convergence."""
    from hingeless.analyses.path import continuation_steps

    eqs = equations[4]
    anchors, history = [], []
    for theta in np.linspace(0.0, 0.3, 21):  # light steps every 0.015 rad, three kept
        history = (history + [light_step(eqs, float(theta), tuple(history))])[-3:]
        if np.isclose(theta, [0.0, 0.15, 0.3]).any():
            anchors.append(history[-1])
    thetas = [0.05, 0.1, 0.2, 0.25]
    zero = linear.analyze(eqs, anchors[0].equilibrium)
    engine = _Rounds()
    requests.run([continuation_steps(eqs, thetas, [zero], anchors=anchors)], engine)
    (asked,) = engine.rounds
    assert [r.theta for r in asked] == thetas
    assert [tuple(r.history) for r in asked] == [(anchors[0], anchors[1])] * 2 + [
        (anchors[1], anchors[2])] * 2
    stats = {}
    lock = requests.run([continuation_steps(eqs, thetas, [zero], anchors=anchors)],
                        lockstep.LockstepEngine([eqs]), stats=stats)[0]
    assert stats["rounds"] == 1 and stats["batched_step"] == 4
    plain = requests.solve(continuation_steps(eqs, thetas, [zero]))
    for a, b in zip(lock.records, plain.records):
        assert a.theta == b.theta
        assert np.max(np.abs(a.equilibrium.coordinates - b.equilibrium.coordinates)) < 1e-9
        assert np.max(np.abs(a.eigenvalues - b.eigenvalues)) < 1e-8


def test_a_failed_step_of_a_round_asked_at_once_ends_the_path_before_that_round(equations,
                                                                               monkeypatch):
    """A step of a round asked at once (requests.Together) whose answer raises a
    ConvergenceError: the continuation ends there, with the steps before that round, and
    the first failure in the round's order is the path's."""
    from hingeless.analyses.path import continuation_steps

    eqs = equations[4]
    anchors = [light_step(eqs, 0.0, ())]
    anchors.append(light_step(eqs, 0.1, (anchors[0],)))
    zero = linear.analyze(eqs, anchors[0].equilibrium)

    original = requests.ContinuationStep.solve

    def solve(request):
        if request.theta > 0.06:
            raise ConvergenceError(f"step at {request.theta:g} failed")
        return original(request)

    monkeypatch.setattr(requests.ContinuationStep, "solve", solve)
    result = requests.run([continuation_steps(eqs, [0.03, 0.05, 0.07, 0.08, 0.2], [zero],
                                              anchors=anchors)], _Rounds())[0]
    assert not result.success and str(result.failure) == "step at 0.07 failed"
    assert result.records == []  # the round of 0.03 to 0.08 failed as a whole


def test_a_singular_static_jacobian_loses_that_points_tangent_alone(equations, monkeypatch):
    """Where one point of a stack has a singular static Jacobian, that point has no path
    tangent (None, as :func:`~hingeless.analyses.linear.path_tangent` gives it alone) and
    the others keep theirs, bit for bit: in the sweep's analyses
    (:meth:`LockstepPath.analyze`) as in the θ_crit steps (:meth:`LockstepPath.linear`)."""
    runner = lockstep.LockstepPath(equations)
    P = len(equations)
    steps = _light_steps(lockstep.LockstepEngine(equations), equations, [0.1] * P, [()] * P)
    z = np.array([np.append(s.equilibrium.coordinates, s.equilibrium.inflow) for s in steps])
    index = np.arange(P)
    plain = runner.analyze(index, z.copy(), 0.1)[1]
    linear_plain = runner.linear(index, np.full(P, 0.1), z.copy(), vectors=False)[1]
    original = type(runner.stacked).static_jacobians

    def singular_first(self, lin, inflow):
        jac, dtheta = original(self, lin, inflow)
        jac[0] = 0.0
        return jac, dtheta

    monkeypatch.setattr(type(runner.stacked), "static_jacobians", singular_first)
    for made, reference in ((runner.analyze(index, z.copy(), 0.1)[1], plain),
                            (runner.linear(index, np.full(P, 0.1), z.copy(),
                                           vectors=False)[1], linear_plain)):
        assert made[0] is None
        assert all(np.array_equal(a, b) for a, b in zip(made[1:], reference[1:]))
        assert all(np.isfinite(t).all() for t in made[1:])
