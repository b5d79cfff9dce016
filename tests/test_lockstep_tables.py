"""Lockstep batches of blades with a section table (issue 8: a nonuniform blade costs no
more per point than the uniform one).

Points whose equations share a mode basis (the same object: modes, torsion, root cutout,
nodes) and a kind of blade (a section table with the same optional terms: offsets, pretwist,
damping) stack (:func:`hingeless.analyses.lockstep.stack_equations`): every per-point node
array (mass, compliances, inertias, chord-scaled load constants, pretwist, offsets, tension)
is a (P, G) row, the inflow row's constants (P,) vectors. Each point of such a batch must be
the point analysed alone to the tolerances of the uniform blade's lockstep tests
(``tests/test_sweeps.py``: 1e-10 of the largest value, equal Newton iterations and labels;
``tests/test_critical_lockstep.py``: θ_crit to the refinement tolerance 1e-8 rad, the same
names). Points of other bases (another cutout, other nodes) must not stack: stacking them
with the first point's basis once gave silently wrong numbers.
"""

import copy
import dataclasses

import numpy as np
import pytest

from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.analyses.stability import eigen_analysis, search_critical_pitch
from hingeless.model.equations import BladeEquations
from hingeless.model.sections import Sections
from hingeless.analyses import lockstep, rigid_frequencies, stacked_eigen
from hingeless.studies import sweeps

TOLERANCE = 1e-8  # the refinement tolerance of critical_pitch [rad]


def tapered(chord=(1.2, 0.8), mass=(1.7, 0.5), r=(0.1, 1.0), **extra):
    """A linearly tapered table from r[0] (the cutout 0.1) to the tip (smooth: no kinks)."""
    k1, km = np.array([0.3, 0.1]), np.array([1.3, 0.8])
    return Sections(r=r, mass=mass, flap_stiffness=(3.0, 0.4),
                    lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7), chord=chord,
                    mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                    mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)), tension_radius=(1.2, 0.9),
                    **extra)


FULL = dict(cg_offset=(0.002, -0.001), aero_offset=(0.001, 0.002), twist=(0.1, -0.1))
KINDS = {
    "tapered, cutout": dict(sections=tapered(), root_cutout=0.1),
    "offsets, pretwist, cutout": dict(sections=tapered(**FULL), root_cutout=0.1),
    # no cutout: the default basis of the uniform blade, shared with it
    "offsets, pretwist, damping": dict(sections=tapered(r=(0.0, 1.0), **FULL),
                                       damping_lag=0.01, damping_flap=0.005),
}


def base(kind, **settings):
    return resolve_case("seed-eq15", modes=3, **{**KINDS[kind], **settings})


@pytest.fixture
def batches(monkeypatch):
    """The sizes of the lockstep stacks made (stack_equations calls)."""
    sizes = []
    original = lockstep.stack_equations
    for module in (lockstep, rigid_frequencies):  # the rotating frequencies' stacks too
        monkeypatch.setattr(module, "stack_equations",
                            lambda eqs: sizes.append(len(eqs)) or original(eqs))
    return sizes


def _close(a, b, name):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, name
    assert np.array_equal(np.isnan(a), np.isnan(b)), name
    scale = np.nanmax(np.abs(b)) if b.size else 0.0
    assert np.nanmax(np.abs(a - b), initial=0.0) <= 1e-10 * scale, name


def _same_eigen_records(together, alone):
    for a, b in zip(together, alone):
        assert a["point"] == b["point"]
        assert a["message"] == b["message"]
        for name in ("frequency", "decay_rate", "damping_ratio", "fractions", "confidence",
                     "tip_flap", "tip_lag", "tip_twist", "inflow"):
            _close(a[name], b[name], name)
        assert np.array_equal(a["iterations"], b["iterations"])
        assert np.array_equal(a["label"], b["label"])


def _same_critical_records(together, alone):
    for a, b in zip(together, alone):
        assert a["point"] == b["point"]
        if np.isnan(b["theta_crit"]):
            assert np.isnan(a["theta_crit"])
        else:
            assert a["theta_crit"] == pytest.approx(b["theta_crit"], abs=TOLERANCE)
            assert a["frequency"] == pytest.approx(b["frequency"], abs=1e-6)
        for name in ("name", "label", "unstable_at_start", "message"):
            assert a[name] == b[name], name
        assert abs(a["evaluations"] - b["evaluations"]) <= 1
        for name in ("flap_frequency", "lag_frequency"):  # one stacked linearization
            assert a[name] == pytest.approx(b[name], rel=1e-12)


# --------------------------------------------------------------------------- the batch


@pytest.mark.parametrize("kind", KINDS)
def test_stacked_residual_and_linearization_are_each_points(kind):
    """Row p of the stacked residual (with rates and accelerations: every term) and of the
    stacked jet linearization is point p's own, to rounding; the energy fractions of the
    stacked eigen-analysis use each point's full structural mass matrix."""
    case = base(kind)
    cases = [case.replace(lambda_lag=0.08, coupling=0.0, precone=0.0),
             case.replace(lambda_lag=0.15, coupling=0.6, precone=0.05, kappa=0.003),
             case.replace(lambda_flap=0.012, drag_coefficient=0.02, lock_number=6.0),
             # another table of the same kind: chord, mass and (with offsets) the offsets
             case.replace(sections=dataclasses.replace(
                 case.blade.sections, chord=(1.0, 0.6), mass=(1.5, 0.7)))]
    single = [build_equations(c) for c in cases]
    assert len({lockstep.structure_key(e) for e in single}) == 1
    assert len({e.inflow_factor for e in single}) > 1  # per point: not in the key
    stacked = lockstep.stack_equations(single)
    P, n = len(single), stacked.size
    rng = np.random.default_rng(11)
    q, qd, qdd = (0.02 * rng.standard_normal((P, n)) for _ in range(3))
    theta, inflow = np.array([0.05, 0.2, 0.3, 0.12]), np.array([0.02, 0.05, 0.06, 0.04])
    rows = stacked.residual(q, qd, qdd, theta=theta, inflow=inflow)
    static = stacked._inflow_row(q, theta, inflow)
    lin = stacked.linearization(q, theta, inflow, with_theta=True)
    jac, dtheta = stacked.static_jacobians(lin, inflow)
    for p, eqs in enumerate(single):
        alone = eqs.residual(q[p], qd[p], qdd[p], theta=theta[p], inflow=inflow[p])
        np.testing.assert_allclose(rows[p], alone, rtol=0, atol=1e-13 * np.abs(alone).max())
        assert static[p] == pytest.approx(eqs._inflow_row(q[p], theta[p], inflow[p]),
                                          rel=1e-14, abs=1e-16)
        one = eqs.linearization(q[p][None], theta[p], inflow[p], with_theta=True)
        jac1, dtheta1 = eqs.static_jacobians(one, inflow[p])
        for name in ("residual", "stiffness", "inflow_column", "theta_column", "damping",
                     "mass"):
            a, b = getattr(lin, name)[p], getattr(one, name)[0]
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-13 * np.abs(b).max(),
                                       err_msg=name)
        np.testing.assert_allclose(jac[p], jac1[0], rtol=0, atol=1e-13 * np.abs(jac1).max())
        np.testing.assert_allclose(dtheta[p], dtheta1[0], rtol=0,
                                   atol=1e-13 * np.abs(dtheta1).max())
    assert stacked.energy_metric.shape == (P, n, n)
    eig = stacked_eigen.stacked_eigen_analysis(lin.mass, lin.damping, lin.stiffness,
                                          stacked.energy_metric, stacked.directions)
    for p, eqs in enumerate(single):
        values, _, fractions = eigen_analysis(lin.mass[p], lin.damping[p], lin.stiffness[p],
                                              eqs.energy_metric, eqs.directions)
        np.testing.assert_allclose(eig[p][0], values, rtol=1e-11)
        np.testing.assert_allclose(eig[p][2], fractions, rtol=0, atol=1e-10)


@pytest.mark.parametrize("full", [False, True], ids=["diagonal", "full matrix"])
def test_stacked_eigen_analysis_with_a_real_pair_is_each_points(full):
    # One point diverges (a real pair): the points keep different numbers of roots and the
    # stack is analysed point by point; with the diagonal structural mass (the uniform
    # blade) or the full matrix (a table).
    rng = np.random.default_rng(3)
    P, n = 3, 6
    directions = np.array(["lag"] * 2 + ["flap"] * 2 + ["torsion"] * 2)
    a = 0.1 * rng.standard_normal((P, n, n))
    mass = np.eye(n) + 0.5 * (a + a.transpose(0, 2, 1))
    damping = 0.02 * rng.standard_normal((P, n, n))
    stiffness = np.stack([np.diag(rng.uniform(0.5, 4.0, n)) for _ in range(P)])
    stiffness[1, 2, 2] = -0.3
    b = 0.2 * rng.standard_normal((P, n, n))
    metric = np.eye(n) + b @ b.transpose(0, 2, 1) if full else rng.uniform(0.5, 2.0, (P, n))
    stacked = stacked_eigen.stacked_eigen_analysis(mass, damping, stiffness, metric, directions)
    assert len({len(values) for values, _, _ in stacked}) > 1
    for p in range(P):
        values, modes, fractions = eigen_analysis(mass[p], damping[p], stiffness[p],
                                                  metric[p], directions)
        np.testing.assert_allclose(stacked[p][0], values, rtol=1e-12)
        np.testing.assert_allclose(np.abs(stacked[p][1]), np.abs(modes), atol=1e-12)
        np.testing.assert_allclose(stacked[p][2], fractions, atol=1e-12)


def test_an_attribute_that_no_one_stacks_is_refused():
    # A new per-point node array of BladeEquations that stack_equations does not know would
    # take the first point's values for every point: refused, loudly.
    one = build_equations(base("tapered, cutout"))
    two = copy.copy(build_equations(base("tapered, cutout", lambda_lag=0.1)))
    one = copy.copy(one)
    one._new_array, two._new_array = np.ones(4), np.full(4, 2.0)
    with pytest.raises(ValueError, match="'_new_array' differs between points"):
        lockstep.stack_equations([one, two])
    two._new_array = np.ones(4)  # equal at every point: shared, fine
    lockstep.stack_equations([one, two])


def test_what_stacks_and_what_does_not():
    key = lockstep.structure_key
    table = base("tapered, cutout")
    same = [table.replace(lambda_lag=0.1, coupling=0.5, precone=0.04, kappa=0.003),
            table.replace(sections=tapered(chord=(1.4, 0.6))),  # another table, same kind
            table.replace(lock_number=8.0, drag_coefficient=0.02)]
    assert {key(build_equations(c)) for c in same} == {key(build_equations(table))}
    others = [
        table.replace(root_cutout=0.05, sections=tapered(r=(0.05, 1.0))),  # another basis
        table.replace(sections=tapered(cg_offset=(0.001, 0.001))),  # offsets on
        table.replace(sections=tapered(twist=(0.05, -0.05))),  # pretwist on
        table.replace(damping_lag=0.01),  # structural damping on
        table.replace(sections=None),  # the uniform blade with the same cutout
        table.replace(lock_number=0.0),  # in vacuo
    ]
    keys = [key(build_equations(c)) for c in others]
    assert len(set(keys) | {key(build_equations(table))}) == len(others) + 1
    # Other quadrature nodes: another basis, another structure; the same nodes share one.
    options = table.options
    forty, also = (BladeEquations(table.blade, options, nodes=40) for _ in range(2))
    assert key(forty) == key(also)
    assert key(forty) != key(BladeEquations(table.blade, options, nodes=48))
    with pytest.raises(ValueError, match="only equations of one structure stack"):
        lockstep.stack_equations([forty, BladeEquations(table.blade, options, nodes=48)])


# --------------------------------------------------------------------------- sweeps


@pytest.mark.parametrize("kind", KINDS)
def test_eigen_grid_of_tables_in_lockstep_equals_each_point_alone(kind, batches):
    case = base(kind)
    grid = {"lambda_lag": [0.05, 0.12], "coupling": [0.0, 0.6], "precone": [0.0, 0.05]}
    thetas = [0.0, 0.1, 0.25]
    spec = sweeps.make_spec(case, sweeps.axes_of(grid), thetas, chunk_points=8)
    points = [(flat, spec.point_case(flat)) for flat in spec.chunk_range(0)]
    assert len(points) == 8
    together = sweeps.eigen_points(points, thetas)
    assert batches == [8]  # one stack of the whole grid
    _same_eigen_records(together, sweeps.eigen_points(points, thetas, lockstep=False))


def test_tables_of_one_kind_stack_and_each_is_its_own(batches):
    # Different tables of one kind (taper, chord, mass, offsets, pretwist): every node array
    # of the stack differs from point to point, and the inflow row's constants too.
    case = base("offsets, pretwist, cutout")
    tables = [tapered(**FULL),
              tapered(chord=(1.0, 1.0), mass=(1.2, 0.9), **FULL),
              tapered(chord=(1.5, 0.5), cg_offset=(-0.002, 0.003), aero_offset=(0.0, 0.001),
                      twist=(0.2, 0.0)),
              tapered(mass=(2.0, 0.3), cg_offset=(0.004, 0.0), aero_offset=(0.002, 0.0),
                      twist=(-0.05, 0.05))]
    points = [(k, case.replace(sections=t, precone=0.02 * k)) for k, t in enumerate(tables)]
    thetas = [0.0, 0.15, 0.3]
    together = sweeps.eigen_points(points, thetas)
    assert batches == [4]
    _same_eigen_records(together, sweeps.eigen_points(points, thetas, lockstep=False))


@pytest.mark.parametrize("kind", ["tapered, cutout", "offsets, pretwist, cutout"])
def test_critical_grid_of_tables_in_lockstep_equals_each_point_alone(kind, batches):
    case = base(kind)
    points = [(k, case.replace(lambda_lag=lag, precone=pc)) for k, (lag, pc) in enumerate(
        [(0.05, 0.0), (0.05, 0.05), (0.1, 0.0), (0.1, 0.05), (0.2, 0.0), (0.2, 0.05)])]
    together = sweeps.critical_points(points, (0.0, 0.4))
    assert batches and batches[0] == 6  # the rotating frequencies: one stack
    assert 6 in batches[1:]  # and the scans
    alone = sweeps.critical_points(points, (0.0, 0.4), lockstep=False)
    _same_critical_records(together, alone)
    assert any(np.isfinite(r["theta_crit"]) and not r["unstable_at_start"] for r in alone)


def test_lockstep_theta_crit_of_tables_equals_critical_pitch():
    case = base("offsets, pretwist, damping")
    equations = [build_equations(case.replace(lambda_lag=lag, kappa=kappa))
                 for lag, kappa in [(0.05, 0.002), (0.1, 0.004), (0.15, 0.006), (0.3, 0.01)]]
    together = lockstep.critical_points(equations, 0.0, 0.4)
    for eqs, lock in zip(equations, together):
        single = search_critical_pitch(eqs, 0.0, 0.4)
        if single.theta_crit is None:
            assert lock.theta_crit is None
        else:
            assert lock.theta_crit == pytest.approx(single.theta_crit, abs=TOLERANCE)
        assert (lock.label, lock.name) == (single.label, single.name)
        assert [r.name for r in lock.unstable_at_start] == \
            [r.name for r in single.unstable_at_start]


def test_a_grid_over_cutouts_is_split_by_basis_not_stacked(batches):
    """Two cutouts: two bases, two stacks, each point its own numbers. (Stacked with the
    first point's basis, the second cutout's points got the first's nodes and integrals:
    silently wrong eigenvalues and θ_crit.)"""
    case = base("offsets, pretwist, cutout", sections=tapered(r=(0.05, 1.0), **FULL))
    grid = {"root_cutout": [0.05, 0.1], "lambda_lag": [0.05, 0.12]}
    thetas = [0.0, 0.1, 0.2]
    spec = sweeps.make_spec(case, sweeps.axes_of(grid), thetas, chunk_points=4)
    points = [(flat, spec.point_case(flat)) for flat in spec.chunk_range(0)]
    assert len({id(build_equations(c).basis) for _, c in points}) == 2
    together = sweeps.eigen_points(points, thetas)
    assert sorted(batches) == [2, 2]
    _same_eigen_records(together, sweeps.eigen_points(points, thetas, lockstep=False))
    batches.clear()
    critical = sweeps.critical_points(points, (0.0, 0.3))
    assert max(batches) == 2  # the rotating frequencies and the scans, by basis
    _same_critical_records(critical, sweeps.critical_points(points, (0.0, 0.3),
                                                            lockstep=False))
    # The cutout moves the numbers far beyond the tolerances: a wrong basis would show.
    a, b = together[0]["tip_flap"], together[2]["tip_flap"]  # cutouts 0.05 and 0.1
    assert np.abs(a - b).max() > 1e-3 * np.abs(b).max()


def test_a_sweep_of_tables_through_run_sweep_matches_chunks_of_one():
    # The Dataset path (tracking, names, the store's layout) of a table grid in lockstep
    # against chunks of one point (each point alone, bit for bit eigen_point).
    case = base("offsets, pretwist, cutout")
    grid = {"lambda_lag": [0.05, 0.12], "coupling": [0.0, 0.6]}
    thetas = [0.0, 0.1, 0.25]
    ds = sweeps.sweep(case, grid, theta=thetas, chunk_points=4)
    single = sweeps.sweep(case, grid, theta=thetas, chunk_points=1)
    for name in ("frequency", "real", "fractions", "tip_flap", "tip_lag", "tip_twist",
                 "induced_inflow"):
        _close(ds[name].values, single[name].values, name)
    assert np.array_equal(ds.iterations.values, single.iterations.values)
    assert np.array_equal(ds.label.values, single.label.values)
    assert np.array_equal(ds["name"].values, single["name"].values)


def test_lowest_block_modes_of_a_stack_are_each_matrix_alone():
    """One stacked solve and eig give each point's lowest block mode bit for bit, and for
    diagonal M and K the closed form min k_i/m_i with a unit vector."""
    from hingeless.analyses.linear import lowest_block_mode, lowest_block_modes

    rng = np.random.default_rng(7)
    a, b = rng.normal(size=(2, 5, 6, 6))
    mass = a @ a.transpose(0, 2, 1) + 6 * np.eye(6)
    stiffness = b @ b.transpose(0, 2, 1) + rng.normal(size=(5, 6, 6))  # some complex roots
    index = np.array([0, 2, 3, 5])
    values, vectors = lowest_block_modes(mass, stiffness, index)
    for p in range(5):
        alone = lowest_block_mode(mass[p], stiffness[p], index)
        assert values[p] == alone[0] and np.array_equal(vectors[p], alone[1])
    m, k = np.diag([2.0, 1.0, 4.0, 3.0]), np.diag([3.0, 5.0, 2.0, 6.0])
    values, vectors = lowest_block_modes(m[None], k[None], np.arange(4))
    assert values[0] == pytest.approx(0.5, rel=1e-15)
    assert np.abs(vectors[0]).tolist() == [0.0, 0.0, 1.0, 0.0]


@pytest.mark.parametrize("kind", KINDS)
def test_rotating_frequencies_of_tables_are_each_blades(kind):
    """The in-vacuo rotating frequencies of a sweep's points from one stack (one M, K pass,
    one stacked solve and eig per direction) are each blade's alone
    (equivalent_rigid_frequencies) to rounding."""
    from hingeless.analyses.analysis import equivalent_rigid_frequencies

    blades = [base(kind, lambda_lag=lag, lock_number=gamma, precone=pc).blade
              for lag, gamma, pc in ((0.02, 5.0, 0.0), (0.2, 8.0, 0.05), (1.0, 0.0, -0.02))]
    got = lockstep.rotating_frequencies(blades, 3)
    for blade, (flap, lag) in zip(blades, got):
        want = equivalent_rigid_frequencies(blade, 3)
        assert flap == pytest.approx(want[0], rel=1e-12)
        assert lag == pytest.approx(want[1], rel=1e-12)
    assert got[0][1] < got[1][1] < got[2][1]  # the lag frequency rises with λ_lag
