"""Lockstep with the responding inflow (``inflow_dynamics`` = ``"quasi-static"``,
``"dynamic"``): such grid points stack like the frozen ones
(:mod:`hingeless.analyses.lockstep`), their linearization the one jet pass that also carries
the thrust and its derivatives, with the inflow perturbation of each point
(:func:`hingeless.analyses.state_space.inflow_perturbation`: M, C, K folded, or the
(2n + 1)-state matrix with the inflow state).

A stack must give each point's single-point results to rounding, the tolerances of the
frozen lockstep tests (``tests/test_sweeps.py``, ``tests/test_critical_lockstep.py``):
eigenvalues, fractions, tip deflections and inflow to 1e-10 of the point's largest value
(measured: the largest |s_lockstep − s_alone| over the point's largest |s|, 2.0e-15 on
the records of the eigen-sweep test, ≤ 1.5e-13 for any of these quantities), the same
Newton iterations, root counts, labels, names and inflow branch; θ_crit to the refinement
tolerance 1e-8 rad (measured ≤ 8.2e-15 rad), the same names, labels and counts, and the
full analyses (the roots at θ_crit, the inflow root named ``inflow`` and its ``mixed``
flag) the single-point ones (eigenvalues ≤ 3.3e-15 relative). Points of other inflow
options never stack together.
"""

import numpy as np
import pytest

from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.analyses.critical import search_critical_pitch
from hingeless.analyses.linear import root_order
from hingeless.analyses.state_space import (
    inflow_perturbation,
    quasi_static_matrices,
    state_matrix,
)
from hingeless.model.sections import Sections
from hingeless.analyses import lockstep
from hingeless.studies import sweeps
from test_critical_lockstep import _same as same_critical

TOLERANCE = 1e-8  # the refinement tolerance of critical_pitch [rad]
RESPONDING = ("quasi-static", "dynamic")
LAGS = [0.05, 0.1, 0.15, 0.2]


@pytest.fixture
def stacks(monkeypatch):
    """The inflow options of the points of every lockstep stack made."""
    made = []
    original = lockstep.stack_equations
    monkeypatch.setattr(lockstep, "stack_equations", lambda eqs: made.append(
        [e.options.inflow_dynamics for e in eqs]) or original(eqs))
    return made


def _close(a, b, name):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, name
    assert np.array_equal(np.isnan(a), np.isnan(b)), name
    scale = np.nanmax(np.abs(b)) if b.size else 0.0
    assert np.nanmax(np.abs(a - b), initial=0.0) <= 1e-10 * scale, name


def _same_eigen_records(together, alone):
    for a, b in zip(together, alone, strict=True):
        assert a["point"] == b["point"] and a["message"] == b["message"]
        values_a = -a["decay_rate"] + 1j * a["frequency"]
        values_b = -b["decay_rate"] + 1j * b["frequency"]
        _close(values_a, values_b, "eigenvalues")  # the same root count: the same shape
        for name in ("damping_ratio", "fractions", "confidence", "tip_flap", "tip_lag",
                     "tip_twist", "inflow"):
            _close(a[name], b[name], name)
        for name in ("iterations", "label", "mixed"):
            assert np.array_equal(a[name], b[name]), name
        assert a["inflow_branch"] == b["inflow_branch"]


# --------------------------------------------------------------------------- the pieces


def test_stacked_inflow_perturbation_is_each_points():
    """The stacked coupling, folded matrices and state matrices are each point's, and
    root_order of a stack with the inflow components orders each row as alone."""
    single = [build_equations("seed-eq15", modes=3, lambda_lag=lag, inflow_dynamics="dynamic")
              for lag in LAGS[:3]]
    stacked = lockstep.stack_equations(single)
    P, n = len(single), stacked.size
    rng = np.random.default_rng(5)
    q = 1e-3 * rng.standard_normal((P, n))
    theta = np.array([0.1, 0.15, 0.2])
    lam = np.array([e.initial_inflow(t) for e, t in zip(single, theta)])
    lin, thrust = stacked.thrust_linearization(q, theta, lam, with_theta=True)
    mass, damping, stiffness, coupling = inflow_perturbation(stacked, lin, thrust, lam,
                                                             point=None)
    matrices = state_matrix(mass, damping, stiffness, coupling)
    assert matrices.shape == (P, 2 * n + 1, 2 * n + 1)
    values, vectors = np.linalg.eig(matrices)
    keep, order = root_order(values, vectors[:, 2 * n])
    for p, eqs in enumerate(single):
        lin_p, thrust_p = eqs.thrust_linearization(q[p], theta[p], lam[p], with_theta=True)
        m, c, k, coupling_p = inflow_perturbation(eqs, lin_p, thrust_p, lam[p])
        for got, expected in ((mass[p], m), (damping[p], c), (stiffness[p], k)):
            _close(got, expected, "M, C, K")
        one = coupling.point(p)
        for name in ("column", "coordinates", "rates", "accelerations", "stiffness"):
            _close(getattr(one, name), getattr(coupling_p, name), name)
        _close(matrices[p], state_matrix(m, c, k, coupling_p), "state matrix")
        # The folded (quasi-static) matrices of the stack are each point's.
        folded = quasi_static_matrices(mass, damping, stiffness, coupling)
        for got, expected in zip(folded, quasi_static_matrices(m, c, k, coupling_p)):
            _close(got[p], expected, "quasi-static")
        keep_p, order_p = root_order(values[p], vectors[p, 2 * n])
        assert np.array_equal(keep[p], keep_p) and np.array_equal(order[p], order_p)


def test_the_inflow_option_is_in_the_structure():
    keys = {lockstep.structure_key(build_equations("seed-eq15", modes=2, inflow_dynamics=o))
            for o in ("frozen",) + RESPONDING}
    assert len(keys) == 3


# --------------------------------------------------------------------------- eigen sweeps


@pytest.mark.parametrize("option", RESPONDING)
def test_eigen_sweep_in_lockstep_equals_one_by_one(option, stacks):
    case = resolve_case("seed-eq15", modes=3, inflow_dynamics=option)
    thetas = [0.0, 0.1, 0.2, 0.3]
    points = [(k, case.replace(lambda_lag=lag)) for k, lag in enumerate(LAGS)]
    together = sweeps.eigen_points(points, thetas)
    assert stacks == [[option] * 4]  # one stack of the four points
    alone = sweeps.eigen_points(points, thetas, lockstep=False)
    _same_eigen_records(together, alone)
    count = 3 * 3 + (option == "dynamic")  # one root per pair of 2N·3 states (+ inflow)
    assert all(r["frequency"].shape == (len(thetas), count) for r in together)
    if option == "dynamic":
        assert all(r["inflow_branch"] >= 0 for r in together)


@pytest.mark.parametrize("option", RESPONDING)
def test_eigen_sweep_dataset_names_in_lockstep(option):
    """The sweep's dataset (names from vacuum, labels, root counts) of a chunk in lockstep
    against chunks of one point (each point by the single-point path)."""
    case = resolve_case("seed-eq15", modes=2, inflow_dynamics=option)
    grid = {"lambda_lag": LAGS[:3], "kappa": [0.001, 0.004]}
    thetas = [0.0, 0.15, 0.3]
    ds = sweeps.sweep(case, grid, theta=thetas, chunk_points=6)
    single = sweeps.sweep(case, grid, theta=thetas, chunk_points=1)
    assert ds["name"].values.tolist() == single["name"].values.tolist()
    if option == "dynamic":
        assert "inflow" in ds["name"].values.tolist()
    for name in ("label", "dominant", "mixed", "iterations", "converged"):
        assert np.array_equal(ds[name].values, single[name].values), name
    for name in ("frequency", "real", "fractions", "induced_inflow"):
        _close(ds[name].values, single[name].values, name)
    assert np.array_equal(np.isfinite(ds.frequency.values).sum(axis=-1),
                          np.isfinite(single.frequency.values).sum(axis=-1))


def test_a_section_table_with_the_dynamic_inflow_in_lockstep(stacks):
    """The thrust of a stack of tables (its per-point lift reference)."""
    sections = Sections(r=(0.0, 1.0), mass=(1.7, 0.5), flap_stiffness=(3.0, 0.4),
                        lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7),
                        chord=(1.2, 0.8), mass_radius=(1.3, 0.8),
                        mass_radius_flap=(0.3, 0.1),
                        mass_radius_lag=tuple(np.sqrt([1.3**2 - 0.3**2, 0.8**2 - 0.1**2])),
                        tension_radius=(1.2, 0.9), cg_offset=(0.002, -0.001),
                        aero_offset=(0.001, 0.002), twist=(0.1, -0.1))
    case = resolve_case("seed-eq15", modes=3, sections=sections, inflow_dynamics="dynamic")
    points = [(k, case.replace(lambda_lag=lag)) for k, lag in enumerate(LAGS[:3])]
    thetas = [0.0, 0.1, 0.2]
    together = sweeps.eigen_points(points, thetas)
    assert stacks == [["dynamic"] * 3]
    _same_eigen_records(together, sweeps.eigen_points(points, thetas, lockstep=False))


def test_frozen_and_responding_points_do_not_stack_together(stacks):
    case = resolve_case("seed-eq15", modes=2)
    options = ["frozen", "dynamic", "quasi-static", "dynamic", "frozen", "quasi-static"]
    points = [(k, case.replace(lambda_lag=LAGS[k % 4], inflow_dynamics=o))
              for k, o in enumerate(options)]
    thetas = [0.0, 0.1, 0.2]
    together = sweeps.eigen_points(points, thetas)
    assert sorted(stacks) == [["dynamic"] * 2, ["frozen"] * 2, ["quasi-static"] * 2]
    _same_eigen_records(together, sweeps.eigen_points(points, thetas, lockstep=False))
    counts = [r["frequency"].shape[1] for r in together]
    assert counts == [6 + (o == "dynamic") for o in options]
    stacks.clear()
    crit = sweeps.critical_points(points[:4], (0.0, 0.3))
    # frozen and quasi-static alone in their structure: by the single-point path; the
    # dynamic pair in lockstep (and the stacks of its naming, and of the in-vacuo rotating
    # frequencies, which are frozen: torsion rigid, no inflow)
    assert ["dynamic"] * 2 in stacks
    assert all(len(set(options)) == 1 for options in stacks)
    alone = sweeps.critical_points(points[:4], (0.0, 0.3), lockstep=False)
    for a, b in zip(crit, alone):
        assert a["name"] == b["name"]
        assert a["theta_crit"] == pytest.approx(b["theta_crit"], abs=TOLERANCE, nan_ok=True)


# --------------------------------------------------------------------------- θ_crit maps

# Crossing points, points stable over the whole range and (dynamic) one unstable at the
# start, at N = 2 (the points of tests/test_critical_lockstep.py).
POINTS = [dict(lambda_lag=lag, kappa=kappa, precone=pc) for lag, kappa, pc in [
    (0.05, 0.001, 0.05), (0.03, 0.001, 0.05), (0.1, 0.001, 0.05), (0.15, 0.002, 0.1),
    (0.2, 0.004, 0.0), (0.1, 0.006, 0.1)]]


def _same_roots(lock, single):
    """The full analyses of two CriticalPitch results: the same roots and names."""
    if single is None:
        assert lock is None
        return
    assert [r.name for r in lock.roots] == [r.name for r in single.roots]
    assert [r.label for r in lock.roots] == [r.label for r in single.roots]
    assert [r.mixed for r in lock.roots] == [r.mixed for r in single.roots]
    _close(lock.eigenvalues, single.eigenvalues, "eigenvalues")
    _close(lock.fractions, single.fractions, "fractions")
    assert (lock.inflow is None) == (single.inflow is None)


@pytest.mark.parametrize("filters", [{}, {"band": (0.5, 2.0)}])
@pytest.mark.parametrize("option", RESPONDING)
def test_theta_crit_in_lockstep_equals_critical_pitch(option, filters):
    equations = [build_equations("seed-eq15", modes=2, inflow_dynamics=option, **p)
                 for p in POINTS]
    stats = {}
    together = lockstep.critical_points(equations, 0.0, 0.6, stats=stats, **filters)
    assert stats["batched_light"] > stats.get("single_light", 0)
    if not filters:  # the namings' full analyses in batches too
        assert sum(stats.get("batched_" + kind, 0) for kind in ("analyze", "step", "lock")) > 0
    kinds = set()
    for eqs, lock in zip(equations, together):
        single = search_critical_pitch(eqs, 0.0, 0.6, **filters)
        same_critical(lock, single)  # θ_crit, names, labels, counts, excluded roots
        _same_roots(lock.stability, single.stability)
        if single.stability is not None and option == "dynamic":
            assert lock.stability.roots[-1].name == "inflow"
        kinds.add("start" if single.at_start else "none" if single.theta_crit is None
                  else "crossing")
    if not filters:
        assert {"none", "crossing"} <= kinds


@pytest.mark.parametrize("option", RESPONDING)
def test_theta_crit_map_records_in_lockstep(option, stacks):
    case = resolve_case("seed-eq15", modes=2, inflow_dynamics=option)
    points = [(k, case.replace(**p)) for k, p in enumerate(POINTS)]
    together = sweeps.critical_points(points, (0.0, 0.6))
    assert [option] * len(POINTS) in stacks  # the map's stack (then the naming's)
    alone = sweeps.critical_points(points, (0.0, 0.6), lockstep=False)
    for a, b in zip(together, alone, strict=True):
        assert a["point"] == b["point"]
        if np.isnan(b["theta_crit"]):
            assert np.isnan(a["theta_crit"])
        else:
            assert a["theta_crit"] == pytest.approx(b["theta_crit"], abs=TOLERANCE)
        for name in ("name", "label", "unstable_at_start", "excluded", "message"):
            assert a[name] == b[name], name
        assert abs(a["evaluations"] - b["evaluations"]) <= 1
