"""Stacking is derived from the constants' declarations (issue 19, "batching made explicit").

Every constant of the residual (:class:`hingeless.model.constants.BladeConstants`, and the
section-load constants nested in it) declares how it stacks across the operating points of a
lockstep batch; :func:`hingeless.model.stacking.stack_equations` reads only those
declarations. A new constant (here a test-only subclass with the hub's in-plane acceleration
of the ground-resonance issue, a new operating-point input beside θ and λ) stacks without any
edit to the stacking code, and a constant declared shared that differs between the points is
refused.
"""

import dataclasses

import numpy as np
import pytest

from hingeless.analyses import lockstep
from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.model import stacking
from hingeless.model.aerodynamics import SectionCoefficients
from hingeless.model.constants import BladeConstants
from hingeless.model.stacking import (BY_FIELDS, PER_POINT, PER_POINT_VECTOR, SHARED,
                                      select_points, stack_equations, stacks)


@dataclasses.dataclass(frozen=True)
class HubConstants(BladeConstants):
    """Test-only: BladeConstants and three new ones, declared, nothing else."""

    hub_acceleration: object = stacks(PER_POINT, default=0.0)
    """The hub's in-plane acceleration at each point [ΩR²]: a (P, 1) column."""
    hub_mass_ratio: object = stacks(PER_POINT_VECTOR, default=0.0)
    """A per-point scalar of an extra row: a (P,) vector."""
    hub_model: str = stacks(SHARED, default="rigid support")
    """A switch all points of a stack share."""


def _with(case, **extra):
    """The equations of ``case`` with constants HubConstants with ``extra``."""
    out = build_equations(case)
    out.constants = HubConstants(**{f.name: getattr(out.constants, f.name)
                                    for f in dataclasses.fields(BladeConstants)}, **extra)
    return out


CASES = [resolve_case("seed-eq15", modes=3, lambda_lag=lag, coupling=coupling)
         for lag, coupling in ((0.08, 0.0), (0.15, 0.6), (0.1, 0.3))]


def test_every_constant_declares_how_it_stacks():
    for cls in (BladeConstants, SectionCoefficients):
        for field in dataclasses.fields(cls):
            assert stacking.stack_rule(field) in stacking._RULES, field.name
    assert stacking.stack_rule(next(f for f in dataclasses.fields(BladeConstants)
                                    if f.name == "aero")) == BY_FIELDS


def test_lockstep_stacks_with_the_models_stacking():
    assert lockstep.stack_equations is stack_equations
    assert lockstep.structure_key is stacking.structure_key


def test_a_new_declared_constant_stacks_without_an_edit_to_the_stacking():
    accelerations, ratios = (0.01, -0.02, 0.03), (0.1, 0.2, 0.3)
    single = [_with(case, hub_acceleration=a, hub_mass_ratio=r)
              for case, a, r in zip(CASES, accelerations, ratios)]
    stacked = stack_equations(single)
    k = stacked.constants
    assert isinstance(k, HubConstants)
    np.testing.assert_array_equal(k.hub_acceleration, np.array(accelerations)[:, None])
    np.testing.assert_array_equal(k.hub_mass_ratio, ratios)
    assert k.hub_model == "rigid support"
    # the old constants stack as before, the residual is each point's
    np.testing.assert_array_equal(k.coupling[:, 0], [0.0, 0.6, 0.3])
    rng = np.random.default_rng(2)
    q = 0.02 * rng.standard_normal((3, stacked.size))
    theta, inflow = np.array([0.1, 0.2, 0.3]), np.array([0.03, 0.05, 0.06])
    rows = stacked.residual(q, theta=theta, inflow=inflow)
    for p, eqs in enumerate(single):
        alone = eqs.residual(q[p], theta=theta[p], inflow=inflow[p])
        np.testing.assert_allclose(rows[p], alone, rtol=0, atol=1e-13 * np.abs(alone).max())
    # and selecting points of the stack is derived from the same declarations
    two = select_points(stacked, np.array([2, 0]))
    np.testing.assert_array_equal(two.constants.hub_acceleration[:, 0], [0.03, 0.01])
    np.testing.assert_array_equal(two.constants.hub_mass_ratio, [0.3, 0.1])
    np.testing.assert_array_equal(two.constants.aero.lift_factor,
                                  stacked.constants.aero.lift_factor[[2, 0]])


def test_a_shared_constant_that_differs_is_refused():
    one, two = _with(CASES[0]), _with(CASES[1], hub_model="on springs")
    with pytest.raises(ValueError, match="shared constant 'hub_model' differs"):
        stack_equations([one, two])
    stack_equations([one, _with(CASES[1])])  # equal at every point: fine


def test_a_constant_without_a_declaration_is_refused():
    @dataclasses.dataclass(frozen=True)
    class Undeclared(BladeConstants):
        hub_acceleration: float = 0.0

    one, two = (build_equations(case) for case in CASES[:2])
    for eqs in (one, two):
        eqs.constants = Undeclared(**{f.name: getattr(eqs.constants, f.name)
                                      for f in dataclasses.fields(BladeConstants)})
    with pytest.raises(ValueError, match="'hub_acceleration' declares no stacking rule"):
        stack_equations([one, two])
    with pytest.raises(ValueError, match="unknown stacking rule"):
        stacks("per point")


def test_a_constant_set_at_some_points_only_is_another_structure():
    # Which constants are set (not None) is part of the structure: such points never stack.
    one, two = _with(CASES[0], hub_acceleration=0.01), _with(CASES[1], hub_acceleration=None)
    assert stacking.structure_key(one) != stacking.structure_key(two)
    with pytest.raises(ValueError, match="only equations of one structure stack"):
        stack_equations([one, two])


def _uncompacted(monkeypatch):
    """The residual reading the stacked constants as they are (no compact form)."""
    from hingeless.model import equations

    monkeypatch.setattr(equations, "compact_constants", lambda constants: constants)


def test_the_compact_constants_give_the_residual_and_its_derivatives_bit_for_bit(
        monkeypatch):
    # A stack over lambda_lag and coupling: the precone, the aerodynamic constants, the
    # flap compliance are equal at every point and read as one row; the lag compliance and
    # the coupling are not. Both forms are the same numbers, operation by operation.
    points = [resolve_case("seed-eq15", modes=4, lambda_lag=lag, coupling=coupling,
                           aero="greenberg")
              for lag, coupling in ((0.08, 0.0), (0.15, 0.6), (0.1, 0.6), (0.12, 0.3))]
    stacked = stack_equations([build_equations(c) for c in points])
    compact = stacking.compact_constants(stacked.constants)
    assert compact.cos_precone.shape == (1, 1) and compact.aero.lift_factor.shape == (1, 1)
    assert compact.inverse_lag.shape == (4, 1) and compact.coupling.shape == (4, 1)
    assert stacked.constants.cos_precone.shape == (4, 1)  # the stack itself keeps P rows
    rng = np.random.default_rng(5)
    q = 0.02 * rng.standard_normal((4, stacked.size))
    theta, inflow = np.array([0.1, 0.2, 0.3, 0.25]), np.array([0.03, 0.05, 0.06, 0.04])
    subset = select_points(stacked, np.array([3, 1]))

    def outputs():
        lin, thrust = stacked.thrust_linearization(q, theta, inflow, with_theta=True)
        part = subset.linearization(q[[3, 1]], theta[[3, 1]], inflow[[3, 1]])
        return [a for a in (*lin, *thrust, *part) if a is not None] + [
            stacked.residual(q, 0.1 * q, 0.01 * q, theta=theta, inflow=inflow)]

    with_compact = outputs()
    _uncompacted(monkeypatch)
    for a, b in zip(with_compact, outputs(), strict=True):
        assert np.array_equal(a, b)


def test_rows_that_differ_in_the_sign_of_a_zero_are_not_one_row():
    assert stacking._rows_identical(np.array([[0.5], [0.5]]))
    assert not stacking._rows_identical(np.array([[0.0], [-0.0]]))


def test_the_kept_structure_key_follows_new_constants():
    from hingeless.model.equations import BladeEquations

    case = CASES[0]
    one = BladeEquations(case.blade, case.options)  # not the cached equations of the case
    key = stacking.structure_key(one)
    assert stacking.structure_key(one) is key  # kept
    one.constants = HubConstants(**{f.name: getattr(one.constants, f.name)
                                    for f in dataclasses.fields(BladeConstants)},
                                 hub_acceleration=None)
    assert stacking.structure_key(one) != key  # new constants (one more, unset): made again
