"""The naming's Lock-number steps: equations at another Lock number without building them
again, and the eig of uncoupled blocks.

The naming's continuation from vacuum (:mod:`hingeless.analyses.naming`) needs the blade's
equations at each Lock-number step, γ = 0 … γ_blade. The Lock number enters only the
section-load constants (γ/6, chord-scaled with a section table), the thrust's reference γ/6
and the switch "in vacuo" (:func:`hingeless.model.constants.aero_constants`), so
:meth:`~hingeless.model.equations.BladeEquations.with_lock_number` keeps everything else.
The reference is the equations built from scratch for the blade with that Lock number: every
constant must be the same bit for bit, and so must the residual and its jet linearization
at an arbitrary state (an equal constant cannot give another number).

Those steps are at θ = 0, where an untwisted blade without precone deflects only in lag and
its M, C and K have no lag–flap or lag–torsion terms: the state matrix is block diagonal
(exactly), and the lockstep engine takes the eig of its two blocks
(:func:`hingeless.analyses.stacked_eigen.block_eig`). The reference is the whole matrix's
eig: the same roots, modes and fractions to rounding, and the whole matrix's own eig where
anything couples the blocks.
"""

import dataclasses
import re

import numpy as np
import pytest
from roots import match, matched

from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.errors import ParameterError
from hingeless.model.equations import BladeEquations
from hingeless.model.sections import Sections
from hingeless.model.stacking import structure_key


def _tapered():
    k1, km = np.array([0.3, 0.1]), np.array([1.3, 0.8])
    return Sections(r=(0.1, 1.0), mass=(1.7, 0.5), flap_stiffness=(3.0, 0.4),
                    lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7), chord=(1.2, 0.8),
                    mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                    mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)), tension_radius=(1.2, 0.9),
                    cg_offset=(0.002, -0.001), aero_offset=(0.001, 0.002), twist=(0.1, -0.1))


CASES = {
    "uniform": dict(modes=4),
    "precone, damping, quasi-static inflow": dict(modes=3, precone=0.04, damping_lag=0.01,
                                                  inflow_dynamics="quasi-static"),
    "dynamic inflow, quasi-steady": dict(modes=3, inflow_dynamics="dynamic",
                                         aero="quasi-steady"),
    "section table, cutout": dict(modes=3, sections=_tapered(), root_cutout=0.1,
                                  damping_flap=0.005),
    "the blade's own modes, seed inflow, compliance coupling": dict(
        modes=3, basis="blade", inflow="seed", coupling=0.5, coupling_model="compliance",
        precone=0.05, aero="steady"),
    "rigid": dict(model="rigid", flap_frequency=1.15, lag_frequency=0.7),
    "rigid, frequencies from the elastic blade": dict(model="rigid"),
}


def _same(a, b, name):
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), name
        for field in dataclasses.fields(a):
            _same(getattr(a, field.name), getattr(b, field.name), f"{name}.{field.name}")
    elif isinstance(a, tuple) and a and isinstance(a[0], np.ndarray):
        assert len(a) == len(b), name
        for k, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{name}[{k}]")
    elif isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        assert a.shape == b.shape and a.dtype == b.dtype, name
        assert np.array_equal(a, b), name
    else:
        assert type(a) is type(b) and a == b, name


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("gamma", [0.0, 1.25, 4.0])
def test_the_equations_at_another_lock_number_are_those_built_for_it(name, gamma):
    case = resolve_case("seed-eq15", **CASES[name])
    equations = build_equations(case)
    rigid = equations.rigid_frequencies if equations.rigid else None
    built = BladeEquations(dataclasses.replace(case.blade, lock_number=gamma), case.options,
                           rigid_frequencies=rigid)
    made = equations.with_lock_number(gamma)
    assert made.blade == built.blade and made.blade.lock_number == gamma
    assert made.has_aero is (gamma > 0.0)
    _same(made.constants, built.constants, "constants")
    assert vars(made).keys() == vars(built).keys()
    for attribute, value in vars(built).items():
        if attribute not in ("constants", "basis", "_tables"):
            _same(getattr(made, attribute), value, attribute)
    key_made, key_built = list(structure_key(made)), list(structure_key(built))
    position = key_built.index(id(built.basis))  # a basis built again is another object
    key_made[position] = key_built[position] = None
    assert key_made == key_built
    # The residual and the jet linearization at an arbitrary deflected state and pitch.
    rng = np.random.default_rng(7)
    q = 0.02 * rng.standard_normal((3, made.size))
    theta, inflow = np.array([0.0, 0.1, 0.25]), np.array([0.0, 0.03, 0.05])
    qd = 0.1 * rng.standard_normal((3, made.size))
    assert np.array_equal(made.residual(q, qd, theta=theta, inflow=inflow),
                          built.residual(q, qd, theta=theta, inflow=inflow))
    a = made.linearization(q, theta, inflow, with_theta=True)
    b = built.linearization(q, theta, inflow, with_theta=True)
    for field in ("residual", "stiffness", "damping", "mass"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field


@pytest.mark.parametrize("name", CASES)
def test_the_equations_of_another_blade_are_those_built_for_it(name):
    # BladeEquations.with_blade (a θ_crit map's in-vacuo frequencies, one per grid point):
    # every attribute and constant of BladeEquations(other blade, options), bit for bit,
    # the basis and its tables shared where they do not depend on the blade; the same
    # error where that build fails (the rigid blade without its own frequencies).
    case = resolve_case("seed-eq15", **CASES[name])
    equations = build_equations(case)
    other = case.blade.with_values(lambda_lag=0.05, kappa=0.004, lock_number=3.0,
                                   precone=0.0)
    try:
        built = BladeEquations(other, case.options)
    except ParameterError as exc:
        with pytest.raises(ParameterError, match=re.escape(str(exc))):
            equations.with_blade(other)
        return
    made = equations.with_blade(other)
    _same(made.constants, built.constants, "constants")
    assert vars(made).keys() == vars(built).keys()
    for attribute, value in vars(built).items():
        if attribute not in ("constants", "basis", "_tables"):
            _same(getattr(made, attribute), value, attribute)
    if getattr(case.blade, "sections", None) is None and (case.options.basis != "blade"
                                                          or case.options.model == "rigid"):
        assert made.basis is equations.basis and made._tables is equations._tables
        assert structure_key(made) == structure_key(built)
    q = 0.02 * np.random.default_rng(3).standard_normal(made.size)
    assert np.array_equal(made.residual(q, theta=0.2, inflow=0.04),
                          built.residual(q, theta=0.2, inflow=0.04))


def test_equations_made_from_others_share_nothing_that_can_change():
    # with_blade and with_lock_number copy their equations: what they share must be
    # read-only (the basis, its tables); the writable coordinate directions and names are
    # each equations' own, as BladeEquations(...) makes them, so that changing one leaves
    # the other as built.
    case = resolve_case("seed-eq15", modes=3)
    equations = build_equations(case)
    directions, names = equations.directions.copy(), list(equations.coordinate_names)
    for made in (equations.with_blade(case.blade.with_values(kappa=0.004)),
                 equations.with_lock_number(3.0)):
        assert made.basis is equations.basis  # the copy path, not a new build
        made.directions[0] = "flap"
        made.coordinate_names[0] = "X"
        assert np.array_equal(equations.directions, directions)
        assert equations.coordinate_names == names == ["V1", "V2", "V3", "W1", "W2", "W3",
                                                        "PHI1", "PHI2", "PHI3"]
        for value in vars(made).values():  # every other shared array is read-only
            if isinstance(value, np.ndarray) and value is not made.directions:
                assert not value.flags.writeable


def test_the_blades_own_equations_are_left_as_they_are():
    equations = build_equations(resolve_case("seed-eq15", modes=3))
    before = equations.constants
    made = equations.with_lock_number(2.0)
    assert equations.constants is before and equations.blade.lock_number == 5.0
    assert made.basis is equations.basis and made is not equations
    assert made.aero.lift_factor == 2.0 / 6.0 and equations.aero.lift_factor == 5.0 / 6.0


@pytest.mark.parametrize("gamma", [-1.0, float("nan"), 1e9])
def test_a_lock_number_out_of_range_is_refused_as_the_blade_refuses_it(gamma):
    blade = resolve_case("seed-eq15").blade
    with pytest.raises(ParameterError) as direct:
        dataclasses.replace(blade, lock_number=gamma)
    with pytest.raises(ParameterError) as shortcut:
        blade.with_lock_number(gamma)
    assert str(shortcut.value) == str(direct.value)
    assert str(direct.value).startswith("lock_number must be a finite number >= 0 and <= ")


def _theta_zero_parts(count=3, **settings):
    """M, C, K, the energy metric and the directions of ``count`` points at θ = 0."""
    from hingeless.analyses.continuation import continue_equilibrium
    from hingeless.analyses.linear import analyze

    parts = []
    for k in range(count):
        eqs = build_equations(resolve_case("seed-eq15", modes=4, lambda_lag=0.04 + 0.05 * k,
                                           kappa=0.002 + 0.001 * k, **settings))
        st = analyze(eqs, continue_equilibrium(eqs, 0.0, ()))
        parts.append((st.mass, st.damping, st.stiffness, eqs.energy_metric))
    return [np.array(a) for a in zip(*parts)] + [eqs.directions]


def test_at_theta_zero_the_lag_block_is_uncoupled_and_its_eig_is_the_whole_ones():
    from hingeless.analyses.stacked_eigen import stacked_eigen_analysis, uncoupled_lag
    from hingeless.analyses.state_space import state_matrix

    mass, damping, stiffness, metric, directions = _theta_zero_parts()
    blocks = uncoupled_lag(state_matrix(mass, damping, stiffness), directions)
    assert blocks is not None and sorted(np.concatenate(blocks)) == list(range(24))
    whole = stacked_eigen_analysis(mass, damping, stiffness, metric, directions)
    split = stacked_eigen_analysis(mass, damping, stiffness, metric, directions, split=True)
    for (values, modes, fractions), (v, m, f) in zip(whole, split):
        j = match(v, values)  # paired by value, not by position (no order is tested)
        v, m, f = v[j], m[:, j], f[j]
        assert np.max(np.abs(v - values)) <= 1e-13 * np.max(np.abs(values))
        assert np.max(np.abs(f - fractions)) <= 1e-12
        # Modes of unit kinetic energy, each up to the unit factor eig leaves free (what
        # reads them, the tracking's MAC and the fractions, does not see it): the same to
        # rounding.
        phase = np.sum(np.conj(m) * modes, axis=0)
        phase /= np.abs(phase)
        assert np.max(np.abs(m * phase - modes)) <= 1e-10 * np.max(np.abs(modes))
        lag = directions == "lag"
        assert np.all((np.abs(m[lag]) == 0) | (np.abs(m[~lag]).sum(axis=0) == 0))


@pytest.mark.parametrize("settings", [
    dict(precone=0.03), dict(coupling=0.5, theta=0.1),
    # At θ = 0 too: the pretwist (a lift at θ = 0, so flap deflection) and a flapwise
    # centre-of-mass offset (lag–torsion inertia) couple lag; the structure decides.
    dict(root_cutout=0.1, sections=dataclasses.replace(_tapered(), cg_offset=None,
                                                       aero_offset=None)),
    dict(root_cutout=0.1, sections=dataclasses.replace(_tapered(), twist=None, cg_offset=None,
                                                       aero_offset=None,
                                                       cg_offset_flap=(0.001, 0.001)))])
def test_where_anything_couples_lag_the_whole_matrix_is_taken(settings):
    from hingeless.analyses.continuation import continue_equilibrium
    from hingeless.analyses.linear import analyze
    from hingeless.analyses.stacked_eigen import (stacked_eigen_analysis, stacked_eigenvalues,
                                                  uncoupled_lag)
    from hingeless.analyses.state_space import state_matrix

    theta = settings.pop("theta", 0.0)
    eqs = build_equations(resolve_case("seed-eq15", modes=4, **settings))
    st = analyze(eqs, continue_equilibrium(eqs, theta, ()))
    mass, damping, stiffness = (np.array([a]) for a in (st.mass, st.damping, st.stiffness))
    assert uncoupled_lag(state_matrix(mass, damping, stiffness), eqs.directions) is None
    whole = stacked_eigen_analysis(mass, damping, stiffness, np.array([eqs.energy_metric]),
                                   eqs.directions)
    split = stacked_eigen_analysis(mass, damping, stiffness, np.array([eqs.energy_metric]),
                                   eqs.directions, split=True)
    for a, b in zip(whole[0], split[0]):
        assert np.array_equal(a, b)
    # The eigenvalues only (the θ_crit scan's first analyses): the whole matrix's too.
    assert np.array_equal(stacked_eigenvalues(mass, damping, stiffness)[0],
                          stacked_eigenvalues(mass, damping, stiffness,
                                              directions=eqs.directions)[0])


def test_the_lockstep_names_with_the_split_eig_are_the_one_point_names(monkeypatch):
    """The Lock-number steps in lockstep (their eig split at θ = 0) name every root as the
    one-point path does (the whole matrix's eig), the in-vacuo frequencies within 1e-12
    per rev (rounding: measured 2.8e-13 on the 12 × 12 map)."""
    from hingeless.analyses import lockstep, requests, stacked_eigen
    from hingeless.analyses.linear import analyze
    from hingeless.analyses.naming import _ZERO_NAMES, label_roots_steps

    split = []
    block_eig = stacked_eigen.block_eig
    monkeypatch.setattr(stacked_eigen, "block_eig",
                        lambda *args: split.append(len(args[0])) or block_eig(*args))
    from hingeless.analyses.path import sequential_path

    equations = [build_equations(resolve_case("seed-eq15", modes=3, lambda_lag=lag,
                                              kappa=0.002)) for lag in (0.03, 0.08, 0.15)]
    analyses = [analyze(e, sequential_path(e, [0.0, 0.05, 0.1, 0.12]).records[-1]
                        .equilibrium) for e in equations]
    _ZERO_NAMES.clear()
    stats = {}
    together = requests.run([label_roots_steps(e, a) for e, a in zip(equations, analyses)],
                            lockstep.LockstepEngine(equations), stats=stats)
    assert stats["batched_lock"] == 3 * 5  # five Lock-number steps each, in lockstep
    assert split == [3] * 5  # each round's eig split
    _ZERO_NAMES.clear()
    for e, a, named in zip(equations, analyses, together):
        alone = requests.solve(label_roots_steps(e, a))
        assert [(r.name, r.label, r.dominant) for r in named.roots] == \
            [(r.name, r.label, r.dominant) for r in alone.roots]
        assert np.allclose([r.vacuum_frequency for r in named.roots],
                           [r.vacuum_frequency for r in alone.roots], rtol=0, atol=1e-12)


@pytest.mark.parametrize("inflow", ["dynamic", "quasi-static"])
def test_with_a_responding_inflow_the_split_is_the_whole_eig_or_none(inflow, monkeypatch):
    """The Lock-number steps' split (LockstepPath.linear with ``split``) at θ = 0 with the
    inflow that responds: with the dynamic inflow state (whose root eig_parts places last
    by the eigenvectors' inflow components) the whole matrix's eig is taken, the same
    arrays; the quasi-static inflow folded into M, C, K splits only where nothing couples
    lag to the rest (at θ = 0 it does split), the same roots and fractions as the whole
    eig's to rounding."""
    from hingeless.analyses import lockstep, stacked_eigen
    from hingeless.analyses.continuation import continue_equilibrium

    calls = []
    block_eig = stacked_eigen.block_eig
    monkeypatch.setattr(stacked_eigen, "block_eig",
                        lambda *args: calls.append(len(args[0])) or block_eig(*args))
    equations = [build_equations(resolve_case("seed-eq15", modes=3, lambda_lag=lag,
                                              inflow_dynamics=inflow)) for lag in (0.05, 0.12)]
    z = np.array([np.append(e.coordinates, e.inflow) for e in
                  (continue_equilibrium(eqs, 0.0, ()) for eqs in equations)])
    path = lockstep.LockstepPath(equations)
    thetas = np.zeros(2)
    whole = path.linear([0, 1], thetas, z, vectors=True)[2]
    split = path.linear([0, 1], thetas, z, vectors=True, split=True)[2]
    if inflow == "dynamic":
        assert calls == []
        for a, b in zip(whole, split):
            for x, y in zip(a, b):
                assert np.array_equal(x, y)
    else:
        assert calls == [2]  # at θ = 0 the folded thrust terms leave lag uncoupled
        for (values, _, fractions), (v, _, f) in zip(whole, split):
            j = match(v, values)  # paired by value, not by position
            v, f = v[j], f[j]
            assert np.max(np.abs(v - values)) <= 1e-13 * np.max(np.abs(values))
            assert np.max(np.abs(f - fractions)) <= 1e-12


def test_at_theta_zero_the_eigenvalues_only_split_is_the_whole_ones():
    """The θ_crit scan's eigenvalues-only analyses at θ = 0 take the two blocks' eigvals
    (:func:`~hingeless.analyses.stacked_eigen.stacked_eigenvalues` with the directions):
    the whole matrix's kept and ordered roots to rounding (measured 1.5e-14 relative on
    72 points at N = 6); a NaN anywhere between the blocks counts as coupling (the whole
    matrix's eigvals)."""
    from hingeless.analyses.stacked_eigen import stacked_eigenvalues

    mass, damping, stiffness, _, directions = _theta_zero_parts()
    whole = stacked_eigenvalues(mass, damping, stiffness)
    split = stacked_eigenvalues(mass, damping, stiffness, directions=directions)
    for values, v in zip(whole, split):
        assert len(v) == len(values)
        v = matched(v, values)  # paired by value, not by position
        assert np.max(np.abs(v - values)) <= 1e-13 * np.max(np.abs(values))
    lag = np.flatnonzero(directions == "lag")[0]
    flap = np.flatnonzero(directions == "flap")[0]
    # One point's coupling not known: the whole stack's eigvals, which refuse it (the
    # blocks alone would leave the NaN out and give finite roots).
    stiffness[1, lag, flap] = np.nan
    with pytest.raises(np.linalg.LinAlgError):
        stacked_eigenvalues(mass, damping, stiffness, directions=directions)


def test_the_scan_splits_its_theta_zero_analyses_only(monkeypatch):
    """In lockstep the map search's eigenvalues-only steps at θ = 0, and only those (with
    the Lock-number steps), take the split; with the dynamic inflow none does; the outcomes
    of a small map the same as with the whole matrices' eigvals (θ_crit within 1e-10 rad,
    names and labels equal)."""
    from hingeless.analyses import lockstep, stacked_eigen

    calls = []
    block_eigvals = stacked_eigen.block_eigvals
    monkeypatch.setattr(stacked_eigen, "block_eigvals",
                        lambda m, b: calls.append(len(m)) or block_eigvals(m, b))
    cases = [resolve_case("seed-eq15", modes=4, lambda_lag=lag, kappa=0.002)
             for lag in (0.03, 0.08, 0.15)]
    split = lockstep.critical_points([build_equations(c) for c in cases], 0.0, 0.6)
    assert calls == [3]  # the first round, every point at θ = 0
    monkeypatch.setattr(lockstep.LockstepPath, "_steps", _without_split(
        lockstep.LockstepPath._steps))
    whole = lockstep.critical_points([build_equations(c) for c in cases], 0.0, 0.6)
    assert calls == [3]
    for a, b in zip(split, whole):
        assert a.theta_crit == pytest.approx(b.theta_crit, abs=1e-10)
        assert (a.label, a.name) == (b.label, b.name)
    calls.clear()
    dynamic = [c.replace(inflow_dynamics="dynamic") for c in cases[:2]]
    lockstep.critical_points([build_equations(c) for c in dynamic], 0.0, 0.3)
    assert calls == []


def _without_split(steps):
    """LockstepPath._steps with the eigenvalues-only split off (the whole matrices)."""
    from hingeless.analyses import stacked_eigen

    def whole(self, points, thetas, starts, kind):
        original = stacked_eigen.uncoupled_lag
        stacked_eigen.uncoupled_lag = lambda *args: None
        try:
            return steps(self, points, thetas, starts, kind)
        finally:
            stacked_eigen.uncoupled_lag = original
    return whole
