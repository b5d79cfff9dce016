"""The blade's own modes as the Galerkin basis (``basis = "blade"``, docs/theory.md §16.11).

Independent references: the uniform blade, whose own modes are the cantilever modes (the two
bases must agree to rounding); the project's finite-element oracle (tests/reference_beam.py,
120 and 240 elements extrapolated) on the NREL 5-MW table and on the five-station example,
turning and at rest, for the error that ``modes = "auto"`` estimates; mass-orthonormality of
the shapes on the residual's own quadrature, a property of the construction.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from test_mode_convergence import NONUNIFORM, NREL, _case_and_oracle
from typer.testing import CliRunner

import hingeless as h
from hingeless.analyses.convergence import checked_frequencies, mode_convergence
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.blade import Options
from hingeless.model.blade_modes import blade_basis, expansion_error
from hingeless.model.modes import elastic_basis
from hingeless.model.parameters import load_case

runner = CliRunner()


@pytest.mark.parametrize("cutout", [0.0, 0.1])
def test_the_uniform_blades_own_modes_are_the_cantilever_modes(cutout):
    blade = dataclasses.replace(h.resolve_case("seed-eq15").blade, root_cutout=cutout)
    for count in (1, 6, 12):
        own = blade_basis(blade, count)
        cantilever = elastic_basis(count, nodes=own.x.size, root=cutout)
        np.testing.assert_allclose(own.x, cantilever.x, rtol=0, atol=1e-15)
        for name in ("shape", "slope", "curvature", "twist", "twist_slope", "tip_bending",
                     "tip_twist", "twist_75"):
            ours, theirs = getattr(own, name), getattr(cantilever, name)
            scale = np.max(np.abs(theirs))
            np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-10 * scale, err_msg=name)
    for at_rest in (False, True):
        plain = checked_frequencies(blade, Options(modes=6), at_rest)
        own = checked_frequencies(blade, Options(modes=6, basis="blade"), at_rest)
        np.testing.assert_allclose(own, plain, rtol=1e-10)


def test_the_bending_shapes_are_mass_orthonormal_on_the_residuals_rule():
    case = load_case(NREL)
    basis = blade_basis(case.blade, 12)
    from hingeless.model.sections import node_properties

    mass = node_properties(case.blade, basis.x).mass
    gram = (basis.shape * (mass * basis.weights)) @ basis.shape.T
    np.testing.assert_allclose(gram, np.eye(12), atol=1e-9)
    # Flap 1 and lag 1 of this table differ (EI_lag/EI_flap varies along the span): the
    # second shape is the part of lag 1 not in flap 1, not a copy of it.
    assert np.max(np.abs(basis.shape[1])) > 0.1


# The measured true errors (docs/theory.md §16.11, benchmarks/basis.py): NREL N = 8, 12, 16:
# 3.9e-4, 6.6e-6, 3.5e-6 turning; five stations N = 6, 8, 12: 9.6e-5, 2.6e-5, 5.3e-6
# turning, 5.9e-6, 2.6e-6 at rest.
@pytest.mark.parametrize("at_rest", [False, True], ids=["turning", "at rest"])
@pytest.mark.parametrize("path, precone, chosen", [(NREL, 0.0, 16), (NONUNIFORM, None, None)],
                         ids=["NREL 5-MW", "five stations"])
def test_auto_with_the_blades_modes_converges_and_the_estimate_bounds_the_error(
        path, precone, chosen, at_rest):
    case, oracle = _case_and_oracle(path, at_rest, precone)
    case = case.replace(basis="blade")
    record = mode_convergence(case)
    assert record.basis == "blade" and record.converged
    for count, estimate in zip(record.tried[1:], record.errors[1:]):
        ours = checked_frequencies(case.blade, dataclasses.replace(case.options, modes=count),
                                   at_rest)[:6]
        true = np.max(np.abs(ours / oracle - 1.0))
        assert true <= estimate, (count, true, estimate)
    assert true < 1e-5  # converged well within the tolerance, against the oracle
    # Far fewer modes than the cantilever basis on NREL (N = 40, not converged). On the
    # five-station table turning, the static tip twist, checked too, asks for N = 32
    # (test_auto_with_the_blades_modes_converges_the_static_tip).
    if chosen:
        assert record.count == chosen, record
    else:
        assert record.count == (8 if at_rest else 32), record


def test_the_expansion_error_is_estimated_and_bounds_its_part():
    # 80 of the 120 expansion functions against 120: the estimate (p = 1) must exceed the
    # part of the oracle error that the N-change cannot see; measured 1.4e-5 on NREL, where
    # the true error at N = 16 is 3.5e-6 (less than the estimate), and 5.6e-7 on the five
    # stations.
    nrel = load_case(NREL).blade
    assert 3.5e-6 < expansion_error(nrel, True) < 1e-4
    assert expansion_error(h.resolve_case("seed-eq15").blade, True) < 1e-12
    assert expansion_error(load_case(NONUNIFORM).blade, True) < 1e-5


def test_auto_with_the_blades_modes_converges_the_static_tip():
    # The five-station example in air at θ = CHECKED_PITCH = 0.2: the blade's own torsion modes
    # converge the static tip twist slowly (against N = 40 cantilever modes, an independent
    # basis of the same residual, itself within 3e-6 of N = 32: 1.4e-3, 3.8e-4, 1.3e-4,
    # 4.4e-5 at N = 8, 12, 16, 24, where the frequencies are within 1e-5 at N = 12;
    # docs/theory.md §16.11). modes = "auto" checks the equilibrium tip too: at the N it
    # picks flap, lag and twist are within 1e-4 of the reference, and the estimate is above
    # their true error at every N tried.
    from hingeless.analyses.convergence import CHECKED_PITCH, checked_tip

    case = load_case(NONUNIFORM).replace(modes="auto", basis="blade")
    record = mode_convergence(case)
    assert record.converged and record.tip_pitch == CHECKED_PITCH
    assert "and the equilibrium tip at θ = 0.2 rad" in record.text()
    at_rest = dataclasses.replace(case, rotor=dataclasses.replace(case.rotor, at_rest=True))
    assert mode_convergence(at_rest).tip_pitch is None  # no equilibrium at rest
    reference = h.equilibrium_at(case.replace(modes=40, basis="cantilever"),
                                 theta=CHECKED_PITCH)
    reference = np.array([reference.tip_flap, reference.tip_lag, reference.tip_twist])
    for count, estimate in zip(record.tried[1:], record.errors[1:]):
        tip, _ = checked_tip(case.blade, dataclasses.replace(case.options, modes=count))
        true = np.max(np.abs(tip / reference - 1.0))
        assert true <= estimate, (count, true, estimate)
    assert true < 1e-4
    # The guard matters: at N = 12, where the frequencies alone stop, the twist is 3.8e-4 off.
    tip12, _ = checked_tip(case.blade, dataclasses.replace(case.options, modes=12))
    assert abs(tip12[2] / reference[2] - 1.0) > 2e-4


def test_a_tip_equilibrium_not_found_is_never_converged(monkeypatch):
    # Where the continuation to θ = 0.2 fails at an N, the tip's change there is unknown:
    # that N and the next cannot be taken as converged, and the text says why (not a silent
    # skip). Failing from N = 32 on (the N this table converges at) leaves it unconverged.
    from hingeless.analyses import convergence

    real = convergence.checked_tip

    def failing(blade, options, theta=convergence.CHECKED_PITCH):
        return None if options.modes >= 32 else real(blade, options, theta)

    monkeypatch.setattr(convergence, "checked_tip", failing)
    convergence._convergence.cache_clear()
    try:
        case = load_case(NONUNIFORM).replace(modes="auto", basis="blade")
        record = mode_convergence(case)
    finally:
        convergence._convergence.cache_clear()
    assert not record.converged and record.count == 40
    assert record.errors[-2:] == (float("inf"), float("inf"))
    assert "estimated error unknown: the equilibrium at θ = 0.2 rad not found" in record.text()
    assert "not converged within N <= 40" in record.text()
    assert json.loads(json.dumps(h.jsonable.plain_json(record.to_dict())))["converged"] is False


def test_the_cli_reports_the_basis_and_refuses_what_it_cannot_do():
    args = ["frequencies", "--case", str(NONUNIFORM), "--set", "modes=auto", "--set",
            "basis=blade", "--vacuum"]
    text = runner.invoke(app, args)
    assert text.exit_code == 0, text.stderr
    assert "basis=blade" in text.stdout.splitlines()[0]
    assert "modes: auto, basis blade, N = " in text.stdout
    data = json.loads(runner.invoke(app, [*args, "--json"]).stdout)
    assert data["model"]["basis"] == "blade" and data["mode_convergence"]["basis"] == "blade"
    plain = json.loads(runner.invoke(app, [*args[:5], "--vacuum", "--json"]).stdout)
    assert "basis" not in plain["model"] and plain["mode_convergence"]["basis"] == "cantilever"
    bad = runner.invoke(app, [*args[:3], "--set", "basis=fe", "--vacuum"])
    assert bad.exit_code == 2 and "basis must be one of 'cantilever', 'blade'" in bad.stderr
    rigid = runner.invoke(app, ["frequencies", "--case", "seed-eq15", "--set", "model=rigid",
                                "--set", "basis=blade"])
    assert rigid.exit_code == 2 and "rigid blade has none" in rigid.stderr
    with pytest.raises(ParameterError, match="basis must be one of"):
        Options(basis="Blade")


def test_a_torsionally_rigid_blade_and_a_sweep_share_one_basis():
    case = load_case(NREL).replace(modes=8, basis="blade", torsion="rigid")
    equations = h.build_equations(case)
    assert equations.nt == 0 and equations.size == 16
    stiffer = h.build_equations(case.replace(lambda_flap=2 * case.blade.lambda_flap))
    assert stiffer.basis is equations.basis  # the modes do not depend on the scales


def test_in_air_the_roots_about_the_equilibrium_converge_in_fewer_modes():
    # The five-station example at θ = 0.2 in air: the roots about the equilibrium with N = 12
    # of the blade's modes against N = 40 cantilever modes (an independent basis of the same
    # residual, itself converged to about 1e-5: N = 24 differs from it by up to 1.4e-5 in
    # frequency, 8e-5 in the real part). Measured: the blade basis at N = 12 within 5e-6 in
    # frequency and 1.4e-5 in the real part; the cantilever basis at N = 12 is 2e-4 and 1e-3
    # off. The static tip twist is the exception (docs/theory.md §16.11): 4e-4 at N = 12.
    from scipy.optimize import linear_sum_assignment

    def lowest(stability, count=None):
        values = np.array([complex(r.real, r.imag) for r in stability.roots if r.imag > 0])
        return values[np.argsort(values.imag)[:count]] if count else values

    def worst(actual, reference):
        # Each reference root paired with one of the actual roots by an optimal assignment
        # on their distances (as tests/roots.py does), not by order.
        rows, columns = linear_sum_assignment(np.abs(reference[:, None] - actual[None, :]))
        pairs = actual[columns[np.argsort(rows)]]
        return (np.max(np.abs(pairs.imag / reference.imag - 1)),
                np.max(np.abs(pairs.real / reference.real - 1)))

    case = load_case(NONUNIFORM)
    # The seven lowest roots: flap 1-3, lag 1-2, torsion 1-2, well apart.
    reference = lowest(h.stability_at(case.replace(modes=40), theta=0.2), 7)
    own = worst(lowest(h.stability_at(case.replace(modes=12, basis="blade"), theta=0.2)),
                reference)
    plain = worst(lowest(h.stability_at(case.replace(modes=12), theta=0.2)), reference)
    assert own[0] < 1e-5 and own[1] < 3e-5, own
    assert plain[0] > 1e-4 and plain[1] > 5e-4, plain  # the comparison: N = 12 cantilever
