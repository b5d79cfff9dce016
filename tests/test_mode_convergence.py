"""modes = "auto": the number of modes chosen, and whether its error estimate is honest.

The estimate (hingeless.analyses.convergence, docs/theory.md §16.9) is checked against the
independent finite-element oracle (tests/reference_beam.py, Richardson-extrapolated over
120 and 240 elements: its own change to 240/480 is below 1e-5 on these roots) on the two
tables the issue names: the NREL 5-MW blade (49 stations with steps; "N = 6-10 look
converged yet are 0.42 % off") and the illustrative five-station example. At every N of
the sequence the true largest error of the checked frequencies must be within the
estimate, turning and at rest; the plain change between consecutive N is shown not to be.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
import reference_beam as rb
from hingeless.analyses.convergence import (AUTO_SEQUENCE, AUTO_TOLERANCE, checked_frequencies,
                                            mode_convergence, resolve_modes)
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.dimensional import read_section_csv
from hingeless.model.parameters import load_case

ROOT = Path(__file__).resolve().parents[1]
NREL = ROOT / "examples" / "nrel5mw" / "nrel5mw-blade.toml"
NONUNIFORM = ROOT / "examples" / "hingeless-nonuniform.toml"
runner = CliRunner()


def _oracle_columns(path: Path) -> dict:
    import tomllib

    data = tomllib.loads(path.read_text())
    table = data["sections"]
    columns = read_section_csv(path.parent / table) if isinstance(table, str) else table
    columns = {name: np.asarray(values, float) for name, values in columns.items()}
    zeros = np.zeros(len(columns["r"]))
    columns.setdefault("tension_radius", zeros)
    columns.setdefault("mass_radius", np.hypot(columns["mass_radius_flap"],
                                               columns["mass_radius_lag"]))
    return columns


def _case_and_oracle(path: Path, at_rest: bool, precone=None):
    """The case (auto) and the oracle's lowest six frequencies in the case's units."""
    # The cantilever basis, whose convergence these tests measure (a table without modes
    # has the blade's own modes: tests/test_blade_basis.py).
    case = load_case(path).replace(modes="auto", basis="cantilever")
    if precone is not None:
        case = case.replace(precone=precone)
    case = dataclasses.replace(case, rotor=dataclasses.replace(case.rotor, at_rest=at_rest))
    beam = rb.sections_blade(_oracle_columns(path), precone=case.blade.precone)
    omega = case.rotor.rotor_speed
    rotary = "full" if case.options.rotary_inertia else "twist"  # the examples' choice
    oracle = rb.extrapolated(beam, elements=(120, 240), rotor_speed=0.0 if at_rest else omega,
                             count=6, rotary=rotary).frequency
    return case, oracle / omega if at_rest else oracle


@pytest.mark.parametrize("at_rest", [False, True], ids=["turning", "at rest"])
@pytest.mark.parametrize("path, precone", [(NREL, 0.0), (NONUNIFORM, None)],
                         ids=["NREL 5-MW", "five stations"])
def test_the_estimate_bounds_the_true_error_at_every_n(path, precone, at_rest):
    case, oracle = _case_and_oracle(path, at_rest, precone)
    record = mode_convergence(case)
    assert record.tried == AUTO_SEQUENCE[:len(record.tried)]
    for count, estimate, change in zip(record.tried[1:], record.errors[1:],
                                       record.changes[1:]):
        options = dataclasses.replace(case.options, modes=count)
        ours = checked_frequencies(case.blade, options, at_rest)[:6]
        true = np.max(np.abs(ours / oracle - 1.0))
        assert true <= estimate, (count, true, estimate)
    # The NREL blade: not within 1e-4 by N = 40 (measured estimate 1.4e-4, true 8.4e-5);
    # the five-station table at N = 24 (estimate 5.8e-5, true 1.5e-5).
    if path == NREL:
        assert record.count == 40 and not record.converged
        assert true < record.estimated_error < 2e-4
    else:
        assert record.count == 24 and record.converged and true < 3e-5


def test_two_neighbouring_n_agreeing_is_no_evidence():
    # The finding, with cantilever modes: lag 1 of the NREL blade changes by less
    # than 1e-4 from N = 8 to 9 to 10 (measured 1e-5, 6e-5), yet is 4.2e-3 off at all
    # three; the estimate pools the roots and steps N by 1.3-1.5, and is 7e-3 at N = 12
    # (true 3.2e-3) and 2.8e-1 at N = 8.
    case, oracle = _case_and_oracle(NREL, False, 0.0)
    lag = {n: checked_frequencies(case.blade, dataclasses.replace(case.options, modes=n))[1]
           for n in (8, 9, 10)}
    assert abs(lag[9] / lag[8] - 1) < 1e-4 and abs(lag[10] / lag[9] - 1) < 1e-4
    assert all(lag[n] / oracle[1] - 1 > 4e-3 for n in lag)
    record = mode_convergence(case)
    assert record.errors[record.tried.index(8)] > 4.2e-3
    assert record.errors[record.tried.index(12)] > 4.2e-3


def test_a_uniform_table_keeps_six_modes_and_a_given_n_is_kept(tmp_path):
    uniform = ROOT / "examples" / "seed-eq15-si.toml"
    case = load_case(uniform)
    assert case.blade.sections is None and case.options.modes == 6
    assert h.build_equations(case).nb == 6 and case.mode_convergence is None
    # The two teaching examples give modes = 6, and get it.
    assert load_case(NONUNIFORM).options.modes == 6
    # A table without modes gets "auto" with the blade's own modes (theory.md §16.11), N = 16
    # on this one; --set modes=N is N with no record.
    table = load_case(NREL)
    assert table.options.modes == "auto" and table.options.basis == "blade"
    resolved = h.resolve_case(table)
    assert resolved.options.modes == resolved.mode_convergence.count == 16
    assert resolved.mode_convergence.basis == "blade"
    cantilever = h.resolve_case(table.replace(basis="cantilever"))
    assert cantilever.options.modes == cantilever.mode_convergence.count == 40
    given = h.resolve_case(table, modes=12)
    assert given.options.modes == 12 and given.mode_convergence is None
    assert given.options.basis == "blade"
    # A file that gives N keeps the cantilever modes (its documented numbers).
    assert load_case(NONUNIFORM).options.basis == "cantilever"


def test_auto_from_python_and_the_rigid_blade():
    case = h.resolve_case(load_case(NONUNIFORM), modes="auto")
    assert case.options.modes == 24 and case.mode_convergence.converged
    assert resolve_modes(case) is case
    with pytest.raises(ParameterError, match="rigid blade has none"):
        mode_convergence(h.resolve_case("seed-eq15").replace(model="rigid"))
    with pytest.raises(ParameterError, match="take a number of modes"):
        h.BladeEquations(case.blade, case.replace(modes="auto").options)


def test_the_text_and_json_carry_the_estimate():
    args = ["frequencies", "--case", str(NONUNIFORM), "--set", "modes=auto", "--vacuum"]
    text = runner.invoke(app, args)
    assert text.exit_code == 0, text.stderr
    assert "modes: auto, N = 24 (estimated error 5.8e-05 <= tolerance 1e-04" in text.stdout
    data = json.loads(runner.invoke(app, [*args, "--json"]).stdout)
    record = data["mode_convergence"]
    assert record["modes"] == data["model"]["modes"] == 24
    assert record["tolerance"] == AUTO_TOLERANCE and record["converged"] is True
    assert record["modes_tried"] == [6, 8, 12, 16, 24]
    assert 1e-5 < record["estimated_error"] < AUTO_TOLERANCE
    # A given N has no record.
    plain = json.loads(runner.invoke(app, ["frequencies", "--case", str(NONUNIFORM),
                                           "--vacuum", "--json"]).stdout)
    assert "mode_convergence" not in plain
