"""The naming's cheaper requests (issue 22, target 2): the steps of its continuation between
θ = 0 and the point named without root records (:class:`TrackingStep`), and its mode
trackings as requests (:class:`BranchTracking`) that the lockstep engine makes for many
points at once (:func:`hingeless.analyses.tracking.track_branches_stacked`).

Both must leave what the naming reads unchanged to the bit: a tracking step's equilibrium,
eigenvalues, modes, fractions, Jacobian and tangent are the full step's, its records (made
later) the full step's records; the stacked tracker pairs as ``track_branches`` does, with
the same confidences. A closed form (two uncoupled roots whose frequencies cross) checks
that each point's own first order and parameter are followed.
"""

import numpy as np
import pytest

from hingeless.analyses import linear, lockstep, requests
from hingeless.analyses.analysis import build_equations
from hingeless.analyses.naming import _recorded
from hingeless.analyses.requests import BranchTracking, ContinuationStep, TrackingStep
from hingeless.analyses.tracking import track_branches, track_branches_stacked

POINTS = [dict(lambda_lag=0.03, kappa=0.002), dict(lambda_lag=0.1, kappa=0.004),
          dict(lambda_lag=0.2, kappa=0.001, precone=0.05)]


def _same_step(tracked, full):
    """Every field the naming reads, to the bit; the records none, then the full step's."""
    assert tracked.roots == () and full.roots
    assert tracked.theta == full.theta
    for name in ("coordinates", "inflow"):
        np.testing.assert_array_equal(getattr(tracked.equilibrium, name),
                                      getattr(full.equilibrium, name))
    for name in ("eigenvalues", "modes", "fractions", "static_jacobian", "tangent", "mass",
                 "damping", "stiffness"):
        np.testing.assert_array_equal(getattr(tracked, name), getattr(full, name))


@pytest.mark.parametrize("inflow", ["frozen", "dynamic"])
def test_a_tracking_step_is_the_full_step_without_its_records(inflow):
    equations = [build_equations("seed-eq15", modes=2, inflow_dynamics=inflow, **p)
                 for p in POINTS]
    zeros = [ContinuationStep(e, 0.0, ()).solve() for e in equations]
    for theta in (0.04, 0.1):
        full = [ContinuationStep(e, theta, (z,)) for e, z in zip(equations, zeros)]
        light = [TrackingStep(e, theta, (z,)) for e, z in zip(equations, zeros)]
        for eqs, a, b in zip(equations, light, full):  # one point
            tracked, reference = a.solve(), b.solve()
            _same_step(tracked, reference)
            assert _recorded(eqs, tracked).roots == reference.roots
        engine = lockstep.LockstepEngine(equations)  # in lockstep
        for eqs, tracked, reference in zip(equations, engine.answer(light),
                                           engine.answer(full)):
            _same_step(tracked, reference)
            assert _recorded(eqs, tracked).roots == reference.roots
            if inflow == "dynamic":
                assert reference.roots[-1].label == "inflow"


def _continuation(eqs, thetas):
    zero = ContinuationStep(eqs, 0.0, ()).solve()
    steps = [zero]
    for theta in thetas:
        steps.append(TrackingStep(eqs, float(theta), tuple(steps[-3:])).solve())
    return steps


def test_stacked_trackings_with_their_own_order_and_parameter_pair_as_track_branches():
    """Three points, each along its own θ path (other steps, the same count), one with its
    first roots in reverse order: the trackings made together have track_branches'
    branches and confidences, to the bit; a tracking of another shape is left alone."""
    equations = [build_equations("seed-eq15", modes=3, **p) for p in POINTS]
    paths = [np.linspace(0.0, 0.2, 5)[1:], np.linspace(0.0, 0.16, 5)[1:],
             np.linspace(0.0, 0.3, 5)[1:]]
    made = []
    for k, (eqs, thetas) in enumerate(zip(equations, paths)):
        steps = _continuation(eqs, thetas)
        count = len(steps[0].eigenvalues)
        order = np.arange(count)[::-1] if k == 1 else np.arange(count)
        made.append(BranchTracking(eqs, tuple(st.eigenvalues for st in steps),
                                   tuple(st.modes for st in steps),
                                   tuple(st.theta for st in steps), order))
    shorter = BranchTracking(equations[0], made[0].values[:-1], made[0].vectors[:-1],
                             made[0].parameter[:-1], made[0].first_order)
    together = BranchTracking.together(made + [shorter])
    assert together[-1] is None  # alone in its shape: by track_branches
    for request, branches in zip(made, together):
        alone = request.solve()
        assert branches is not None
        np.testing.assert_array_equal(branches.index, alone.index)
        np.testing.assert_array_equal(branches.confidence, alone.confidence)
    assert list(together[1].index[0]) == list(made[1].first_order)
    engine = lockstep.LockstepEngine(equations)  # the engine's answer is this one
    for answer, branches in zip(engine.answer(made), together):
        np.testing.assert_array_equal(answer.index, branches.index)


def test_stacked_tracking_follows_each_points_first_order_through_a_crossing():
    """Closed form: roots ω1 = 1 + t and ω2 = 2 − t with vectors e1 and e2 throughout,
    listed by frequency at each step, t = each point's own parameter (other ranges): the
    branch whose first root is given as e2 (ω = 2 at t = 0) keeps e2 through the crossing."""
    values, vectors, parameters = [], [], []
    for span in (1.0, 1.4):
        steps = np.linspace(0.0, span, 12)
        one, two = 1j * (1.0 + steps), 1j * (2.0 - steps)
        swap = one.imag > two.imag
        values.append(np.where(swap[:, None], np.stack([two, one], 1),
                               np.stack([one, two], 1)))
        eye = np.eye(2, dtype=complex)
        vectors.append(np.array([eye[:, ::-1] if s else eye for s in swap]))
        parameters.append(steps)
    tracked = track_branches_stacked(np.array(values), np.array(vectors),
                                     np.array(parameters), weights=np.ones((2, 2)),
                                     first_order=np.array([[1, 0], [1, 0]]))
    for p, branches in enumerate(tracked):
        chosen = vectors[p][np.arange(12), :, branches.index[:, 0]]
        np.testing.assert_array_equal(chosen, np.tile([0.0, 1.0], (12, 1)))
        got = values[p][np.arange(12), branches.index[:, 0]]
        np.testing.assert_allclose(got.imag, 2.0 - parameters[p], rtol=0, atol=1e-15)
        alone = track_branches(list(values[p]), list(vectors[p]), parameters[p],
                               weights=np.ones(2), first_order=[1, 0])
        np.testing.assert_array_equal(branches.index, alone.index)


def test_the_naming_asks_for_tracking_steps_and_names_as_with_full_steps():
    """label_roots' continuation: its full step at θ = 0, tracking steps after it and two
    trackings (the Lock number's and θ's); every root named, labelled and given its
    in-vacuo frequency as when the steps are full analyses named one by one
    (carry_names of the recorded steps, the form before the tracking steps)."""
    from hingeless.analyses.equilibrium import continuation_path
    from hingeless.analyses.naming import _ZERO_NAMES, _transfer, carry_names, \
        label_roots_steps
    from hingeless.analyses.path import continuation_steps

    eqs = build_equations("seed-eq15", modes=2, lambda_lag=0.03, kappa=0.002)
    analysis = linear.analyze(eqs, _continuation(eqs, [0.05, 0.1, 0.13])[-1].equilibrium)
    _ZERO_NAMES.clear()
    stats = {}
    named = requests.run([label_roots_steps(eqs, analysis)], stats=stats)[0]
    assert stats["single_step"] == 1 and stats["single_tracking"] == 2
    assert stats["single_track"] == 3  # 0.13 rad: three steps of at most 0.05 rad
    path = [float(t) for t in continuation_path([analysis.theta])[0]]
    zero = ContinuationStep(eqs, 0.0, ()).solve()
    full = requests.solve(continuation_steps(eqs, path[1:], [zero])).records
    reference = _transfer(carry_names(eqs, [zero] + full)[-1], analysis)
    assert [(r.name, r.label, r.dominant, r.vacuum_frequency) for r in named.roots] == \
        [(r.name, r.label, r.dominant, r.vacuum_frequency) for r in reference.roots]
    assert all(r.name for r in named.roots)

