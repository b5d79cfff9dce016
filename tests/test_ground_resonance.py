"""Ground resonance (issue 20): the rotor of N rigid lag blades on a moving hub.

Against independent values: the Coleman–Feingold band edges from the closed-form
characteristic polynomial; Floquet against multiblade on a time-invariant case; a very
stiff support against the isolated blade's roots; a conservative system's zero real parts;
the coupled system's time response against the Floquet exponent. docs/validation.md, §2
"Ground resonance".
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

from hingeless.analyses.ground_resonance import (floquet_stability, multiblade_matrices,
                                                 multiblade_stability, rotating_matrices,
                                                 rotor_stability)
from hingeless.analyses.rotor_sweep import largest_branch_at, rotor_sweep
from hingeless.errors import CaseFileError, ConvergenceError, ParameterError
from hingeless.model.rotor import (LagBlade, RotorCase, Support, load_rotor_case,
                                   rotor_case_from_mapping)

BLADE = dict(mass=60.0, first_moment=110.0, inertia=300.0, hinge_offset=0.3)


def _case(*, lag_damping=0.0, support_damping=0.0, kx=3e5, ky=None, blades=4, dampers=(),
          lag_stiffness=0.0, mass_x=2000.0, mass_y=None):
    return RotorCase(
        blade=LagBlade(**BLADE, lag_damping=lag_damping, lag_stiffness=lag_stiffness),
        support=Support(mass_x=mass_x, mass_y=mass_x if mass_y is None else mass_y,
                        stiffness_x=kx, stiffness_y=kx if ky is None else ky,
                        damping_x=support_damping, damping_y=support_damping),
        blades=blades, rpm=250.0, inoperative_dampers=dampers)


def _quartic_discriminant(a, b, c, d, e):
    return (256 * a**3 * e**3 - 192 * a**2 * b * d * e**2 - 128 * a**2 * c**2 * e**2
            + 144 * a**2 * c * d**2 * e - 27 * a**2 * d**4 + 144 * a * b**2 * c * e**2
            - 6 * a * b**2 * d**2 * e - 80 * a * b * c**2 * d * e + 18 * a * b * c * d**3
            + 16 * a * c**4 * e - 4 * a * c**3 * d**2 - 27 * b**4 * e**2
            + 18 * b**3 * c * d * e - 4 * b**3 * d**3 - 4 * b**2 * c**3 * e
            + b**2 * c**2 * d**2)


def _coleman_feingold_discriminant(case, rpm):
    """The discriminant in ω of the closed-form characteristic polynomial (docs/theory.md):
    (K - M ω²)(K' - I (ω - Ω)²) - (N S² / 2) ω⁴, ω the signed whirl frequency."""
    omega = rpm * math.pi / 30.0
    blade, support, N = case.blade, case.support, case.blades
    M = support.mass_x + N * blade.mass
    K = support.stiffness_x
    I, S = blade.inertia, blade.first_moment
    Kp = blade.lag_stiffness + S * blade.hinge_offset * omega**2
    hub = np.polynomial.Polynomial([K, 0.0, -M])
    lag = np.polynomial.Polynomial([Kp - I * omega**2, 2 * I * omega, -I])
    p = hub * lag - np.polynomial.Polynomial([0, 0, 0, 0, N * S**2 / 2])
    e, d, c, b, a = p.coef
    return _quartic_discriminant(a, b, c, d, e)


def test_coleman_feingold_band_edges_from_the_closed_form_polynomial():
    case = _case()
    sweep = rotor_sweep(case, np.linspace(100.0, 400.0, 31))
    assert sweep.method == "multiblade"
    assert len(sweep.bands) == 1
    band = sweep.bands[0]
    edges = []
    for edge in (band.start_rpm, band.stop_rpm):
        edges.append(scipy.optimize.brentq(
            lambda r: _coleman_feingold_discriminant(case, r), edge - 3.0, edge + 3.0,
            xtol=1e-12, rtol=1e-15))
    assert band.start_rpm == pytest.approx(edges[0], rel=1e-8)
    assert band.stop_rpm == pytest.approx(edges[1], rel=1e-8)
    assert band.name == "regressing lag"
    assert band.start_rpm < band.peak_rpm < band.stop_rpm
    assert band.peak_real > 0.5


def test_floquet_of_an_isotropic_case_equals_the_multiblade_eigenvalues():
    case = _case(lag_damping=2000.0, support_damping=5000.0)
    for rpm in (150.0, 230.0, 320.0):
        a = multiblade_stability(case, rpm)
        b = floquet_stability(case, rpm)
        omega = rpm * math.pi / 30
        assert len(a.roots) == len(b.roots) == 6
        for x, y in zip(a.roots, b.roots):
            assert y.real == pytest.approx(x.real, abs=1e-8)
            turns = (2 * math.pi * (y.frequency_hz - x.frequency_hz)) / omega
            assert abs(turns - round(turns)) < 1e-8  # frequencies modulo Ω
            assert y.frequency_hz == pytest.approx(x.frequency_hz, abs=1e-8)  # resolved
        # collective and differential lag of identical rigid blades are one double root,
        # whose Floquet eigenvectors are any two of its plane: one class of names here
        def names(roots):
            return sorted(r.name.replace("differential", "collective") for r in roots)
        assert names(a.roots) == names(b.roots)


def test_multiblade_system_is_the_rotating_system_transformed():
    """The multiblade M, C, K are time-invariant: Floquet of N = 3 and N = 5 agrees too."""
    for blades in (3, 5):
        case = _case(lag_damping=1500.0, support_damping=3000.0, blades=blades)
        a = multiblade_stability(case, 270.0)
        b = floquet_stability(case, 270.0)
        np.testing.assert_allclose([r.real for r in b.roots], [r.real for r in a.roots],
                                   atol=1e-8)
    M, C, K, labels = multiblade_matrices(_case(blades=5), 200.0)
    assert labels[:4] == ["x", "y", "collective[0]", "cyclic1c[0]"]
    np.testing.assert_allclose(M, M.T)


def test_a_very_stiff_support_recovers_the_isolated_blade_roots():
    c, k = 3000.0, 2.0e4
    case = _case(lag_damping=c, lag_stiffness=k, kx=1e13)
    rpm = 260.0
    omega = rpm * math.pi / 30
    blade = case.blade
    stiffness = k + blade.first_moment * blade.hinge_offset * omega**2
    real = -c / (2 * blade.inertia)
    damped = math.sqrt(stiffness / blade.inertia - real**2)
    roots = multiblade_stability(case, rpm).roots
    by_name = {}
    for r in roots:
        by_name.setdefault(r.name, []).append(r)
    for name, frequency in (("collective lag", damped), ("differential lag", damped),
                            ("advancing lag", damped + omega),
                            ("regressing lag", abs(omega - damped))):
        (root,) = by_name[name]
        assert root.real == pytest.approx(real, rel=1e-6)
        assert 2 * math.pi * root.frequency_hz == pytest.approx(frequency, rel=1e-6)


@pytest.mark.parametrize("rpm", [120.0, 380.0])
def test_a_conservative_system_outside_resonance_has_zero_real_parts(rpm):
    case = _case()
    for method in (multiblade_stability, floquet_stability):
        assert max(abs(r.real) for r in method(case, rpm).roots) < 1e-9
    anisotropic = _case(ky=1.5e5, mass_y=1500.0)
    assert max(abs(r.real) for r in floquet_stability(anisotropic, 80.0).roots) < 1e-8


def test_the_time_response_grows_at_the_floquet_exponent_inside_a_band():
    case = _case(lag_damping=800.0, support_damping=1000.0, ky=2.2e5, dampers=(1,))
    rpm = 165.0
    floquet = floquet_stability(case, rpm)
    growth = floquet.max_real
    assert growth > 0.05
    omega = rpm * math.pi / 30
    n = rotating_matrices(case, rpm, 0.0)[0].shape[0]

    def rhs(t, z):
        M, C, K = rotating_matrices(case, rpm, omega * t)
        return np.concatenate([z[n:], np.linalg.solve(M, -K @ z[:n] - C @ z[n:])])

    period = 2 * math.pi / omega
    window, windows, per_rev = 5, 12, 24  # the envelope: the hub's largest excursion in
    times = np.arange(window * windows * per_rev + 1) * period / per_rev  # 5-rev windows
    z0 = np.zeros(2 * n)
    z0[0] = 1e-3
    z0[3] = 1e-3
    solution = scipy.integrate.solve_ivp(rhs, (0, times[-1]), z0, method="DOP853",
                                         t_eval=times, rtol=1e-11, atol=1e-16)
    hub = np.hypot(solution.y[0], solution.y[1])[:-1].reshape(windows, window * per_rev)
    envelope = np.log(hub.max(axis=1))
    late = (envelope[-1] - envelope[3]) / ((windows - 4) * window * period)
    assert late == pytest.approx(growth, rel=1e-2)


def test_method_choice():
    assert rotor_stability(_case(), 200.0).method == "multiblade"
    assert rotor_stability(_case(ky=2e5), 200.0).method == "floquet"
    assert rotor_stability(_case(lag_damping=10.0, dampers=(2,)), 200.0).method == "floquet"
    assert rotor_stability(_case(blades=2), 200.0).method == "floquet"
    with pytest.raises(ParameterError, match="multiblade"):
        rotor_stability(_case(blades=2), 200.0, method="multiblade")


def test_two_blades_are_periodic_even_on_an_isotropic_support():
    roots = floquet_stability(_case(blades=2, lag_damping=500.0), 200.0).roots
    assert len(roots) == 4
    assert {r.name for r in roots} <= {"collective lag", "regressing lag", "advancing lag",
                                       "hub forward whirl", "hub backward whirl"}


GOOD = {"rotor": {"blades": 4, "rpm": 230.0},
        "blade": {"mass": 90.0, "first_moment": 250.0, "inertia": 1000.0},
        "support": {"mass_x": 3000.0, "mass_y": 2500.0, "stiffness_x": 1e6,
                    "stiffness_y": 6e5}}


def _with(table, **values):
    data = {k: dict(v) for k, v in GOOD.items()}
    data[table].update(values)
    return data


@pytest.mark.parametrize("data, message", [
    (_with("blade", mass=0.0), r"\[blade\] mass must be a finite number > 0"),
    (_with("blade", inertia=-1.0), r"\[blade\] inertia must be a finite number > 0"),
    (_with("support", mass_x=-5.0), r"\[support\] mass_x must be a finite number > 0"),
    (_with("support", stiffness_y=-5.0), r"\[support\] stiffness_y must be .* >= 0"),
    (_with("rotor", blades=1), r"\[rotor\] blades must be an integer from 2"),
    (_with("rotor", inoperative_dampers=[5]), r"blade 5 is not a blade of this rotor"),
    (_with("rotor", inoperative_dampers=[0]), r"numbered from 1 to 4"),
    (_with("blade", first_moment=1000.0), r"S\^2 <= m I"),
])
def test_bad_input_is_one_line_naming_the_key(data, message):
    with pytest.raises(ParameterError, match=message) as caught:
        rotor_case_from_mapping(data, "case.toml")
    assert "\n" not in str(caught.value)


def test_a_support_without_an_axis_and_unknown_keys():
    data = {k: dict(v) for k, v in GOOD.items()}
    del data["support"]["mass_y"], data["support"]["stiffness_y"]
    with pytest.raises(ParameterError, match=r"needs the y axis: mass_y, stiffness_y"):
        rotor_case_from_mapping(data)
    with pytest.raises(CaseFileError, match="unknown key 'masses'"):
        rotor_case_from_mapping(_with("blade", masses=1.0))


def test_the_sweep_json_has_the_issue_field_names():
    sweep = rotor_sweep(_case(), [200.0, 250.0])
    data = sweep.to_dict()
    assert set(data) == {"rpm", "roots", "bands", "method"}
    assert set(data["roots"][0][0]) == {"real", "frequency_hz", "frequency",
                                        "damping_ratio", "name", "confidence"}
    assert set(data["bands"][0]) == {"start_rpm", "stop_rpm", "name", "peak_real",
                                     "peak_rpm"}


# ------------------------------------------------------------------ tracking across rpm

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ground-resonance-articulated.toml"


def _shared(first, second):
    """(rpm, root of first, root of second) for each root of ``first`` at an rpm both
    sweeps have, paired by eigenvalue."""
    for point in first.points:
        other = [p for p in second.points if abs(p.rpm - point.rpm) < 1e-9]
        if not other:
            continue
        for root in point.roots:
            twin = min(other[0].roots, key=lambda r: abs(r.eigenvalue - root.eigenvalue))
            assert abs(twin.eigenvalue - root.eigenvalue) < 1e-6 * max(abs(root.eigenvalue), 1)
            yield point.rpm, root, twin


def test_names_do_not_depend_on_where_the_rpm_range_starts():
    """The example (Floquet, anisotropic, one damper inoperative): --rpm 150:300:16 and
    120:340:45 give every root the same name, frequency and band. Blades 2 and 4 (the
    working pair opposite each other) lagging in phase, blades 1 and 3 still, is exactly
    half collective, half differential: a tie, named by both (docs/theory.md §18.5)."""
    case = load_rotor_case(EXAMPLE)
    first = rotor_sweep(case, np.linspace(150.0, 300.0, 16))
    second = rotor_sweep(case, np.linspace(120.0, 340.0, 45))
    checked, names = 0, set()
    for rpm, root, twin in _shared(first, second):
        assert twin.name == root.name, (rpm, root.name, twin.name)
        names.add(root.name)
        checked += 1
    assert checked >= 16 * 6  # six roots a speed, more where a pair is over-damped
    assert "collective/differential lag" in names
    for sweep in (first, second):
        for point in sweep.points:
            for root in point.roots:
                if root.name == "collective/differential lag":
                    assert root.fractions["collective"] == pytest.approx(0.5, abs=1e-9)
                    assert root.fractions["differential"] == pytest.approx(0.5, abs=1e-9)
    for sweep in (first, second):
        assert len(sweep.bands) == 1
        band = sweep.bands[0]
        assert band.name == "regressing lag"
        assert band.start_rpm == pytest.approx(186.9551, abs=1e-4)
        assert band.stop_rpm == pytest.approx(271.2127, abs=1e-4)
        assert band.peak_real == pytest.approx(0.284540, abs=1e-6)
        assert band.peak_rpm == pytest.approx(232.226, abs=1e-3)


def test_a_double_multiplier_is_split_into_the_collective_and_differential_lag():
    """Identical blades on the example's anisotropic support (Floquet): the collective
    (all four blades in phase) and the differential (alternate blades in antiphase) lag do
    not move the hub and both have the isolated blade's exponent, a double multiplier
    whose eigen-solver vectors are any mix. Split by the coordinate groups, each root is
    one pure group (energy fraction 1 to 1e-9) with the isolated blade's root
    I s² + c s + S e Ω² = 0, and both ranges name them alike. (The over-damped cyclic
    lag's two real rotating roots both sit at Ω in the fixed frame, neither below nor above
    it, so regressing/advancing is not asked of them here.)"""
    case = load_rotor_case(EXAMPLE).replace(inoperative_dampers=())
    assert not case.time_invariant
    first = rotor_sweep(case, np.linspace(150.0, 300.0, 16))
    second = rotor_sweep(case, np.linspace(120.0, 340.0, 45))
    blade = case.blade
    for rpm, root, twin in _shared(first, second):
        if root.name in ("collective lag", "differential lag"):
            assert twin.name == root.name, (rpm, root.name, twin.name)
            group = root.name.split()[0]
            assert root.fractions[group] == pytest.approx(1.0, abs=1e-9), rpm
            omega = rpm * math.pi / 30.0
            isolated = np.roots([blade.inertia, blade.lag_damping,
                                 blade.first_moment * blade.hinge_offset * omega**2])
            assert min(abs(isolated - root.eigenvalue)) < 1e-7 * abs(root.eigenvalue), rpm
    counts = [sum(r.name == name for r in first.points[0].roots)
              for name in ("collective lag", "differential lag")]
    assert counts == [2, 2]  # two real roots each at 150 rpm (over-damped lag)


def test_a_double_multiblade_root_is_split_into_the_collective_and_differential_lag():
    """The same in multiblade coordinates (isotropic support, identical blades): at 150 rpm
    the over-damped collective and differential lag have the same two real roots; each
    root found is one pure group, two of each name."""
    case = load_rotor_case(EXAMPLE).replace(
        inoperative_dampers=(), support_mass_y=3000.0, support_stiffness_y=1e6,
        support_damping_y=15000.0)
    point = multiblade_stability(case, 150.0)
    lag = [r for r in point.roots if r.name in ("collective lag", "differential lag")]
    assert sorted(r.name for r in lag) == ["collective lag"] * 2 + ["differential lag"] * 2
    for root in lag:
        assert root.fractions[root.name.split()[0]] == pytest.approx(1.0, abs=1e-9)


def test_an_isotropic_multiblade_sweep_has_continuous_named_branches():
    """No branch's frequency jumps more than a rotor speed step allows (the fastest root,
    the advancing lag, moves at (1 + ν) per rev: < 1.5 Δrpm / 60 Hz a step), each
    branch has one name, and the names do not depend on the range's start."""
    case = _case(lag_damping=1000.0, support_damping=2e4)  # every root oscillates
    rpms = np.linspace(100.0, 400.0, 31)
    sweep = rotor_sweep(case, rpms)
    assert sweep.method == "multiblade"
    step = rpms[1] - rpms[0]
    for b, name in enumerate(sweep.names):
        frequency = [sweep.points[s].roots[j].frequency_hz
                     for s, j in enumerate(sweep.branches.index[:, b]) if j >= 0]
        assert np.all(np.abs(np.diff(frequency)) < 1.5 * step / 60.0), name
        assert {sweep.points[s].roots[j].name for s, j in enumerate(sweep.branches.index[:, b])
                if j >= 0} == {name}
    later = rotor_sweep(case, np.linspace(160.0, 400.0, 25))
    for rpm, root, twin in _shared(later, sweep):
        assert twin.name == root.name, rpm


def test_a_speed_whose_roots_pair_with_no_named_branch_is_one_line_not_max_of_nothing():
    """Between two speeds, the branch of the largest root is the multiblade root with the
    largest real part there (every multiblade branch is named); a sweep none of whose
    branches is named (which no sweep makes: the guard of largest_branch_at) is one
    message naming the speed, not max() of an empty sequence."""
    case = _case(lag_damping=1000.0, support_damping=2e4)
    sweep = rotor_sweep(case, [200.0, 250.0])
    branch, real = largest_branch_at(sweep, 225.0)
    assert real == multiblade_stability(case, 225.0).max_real
    steps, tracked, _ = sweep.tracking
    unnamed = dataclasses.replace(sweep, names=(), tracking=(steps, tracked, ()))
    with pytest.raises(ConvergenceError) as error:
        largest_branch_at(unnamed, 225.0)
    assert str(error.value) == ("the roots at 225 rpm pair with none of the sweep's named "
                                "branches; the peak there cannot be named")


def test_a_band_search_gathers_its_branch_once():
    """The function a band's Brent search calls reads the branch's samples once, when it
    is made, and then one sample's vector a call; the real part it gives is that of a
    root at that speed."""
    from hingeless.analyses.rotor_sweep import _real_between

    class Reads(list):
        count = 0

        def __getitem__(self, index):
            Reads.count += 1
            return super().__getitem__(index)

    case = _case(lag_damping=1000.0, support_damping=2e4)
    sweep = rotor_sweep(case, np.linspace(200.0, 250.0, 6))
    steps, tracked, keys = sweep.tracking
    real = _real_between(case, "multiblade", Reads(steps), tracked, keys[0])
    made = Reads.count
    assert made == 2 * 6  # each sample's speed and value
    for rpm in (201.0, 215.0, 233.0, 249.0):
        assert real(rpm) in [r.real for r in multiblade_stability(case, rpm).roots]
    assert Reads.count - made == 4  # one vector a call
