"""The equations at another Lock number without building them again.

The naming's continuation from vacuum (:mod:`hingeless.analyses.naming`) needs the blade's
equations at each Lock-number step, γ = 0 … γ_blade. The Lock number enters only the
section-load constants (γ/6, chord-scaled with a section table), the thrust's reference γ/6
and the switch "in vacuo" (:func:`hingeless.model.constants.aero_constants`), so
:meth:`~hingeless.model.equations.BladeEquations.with_lock_number` keeps everything else.
The reference is the equations built from scratch for the blade with that Lock number: every
constant must be the same bit for bit, and so must the residual and its jet linearization
at an arbitrary state (an equal constant cannot give another number).
"""

import dataclasses

import numpy as np
import pytest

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
