"""The description of a blade's section table in every command's output.

The reference values a section table's ratios refer to are checked against the r²-weighted
means of the CSV's own columns, computed here independently by a fine trapezoid rule on
the linear interpolant (the stations' spacing is >= 0.35 m, the grid's 2.5e-6 m: the rule's
error ~ h² f'' is below 1e-9 relative); the counts and flags against the CSV's rows read
with the csv module.
"""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from hingeless.interfaces.cli import app
from hingeless.model.parameters import load_case
from hingeless.model.summary import section_summary
from hingeless.studies.sweeps import load

ROOT = Path(__file__).resolve().parents[1]
SOFT = ROOT / "examples" / "hingeless-soft-inplane.toml"
NONUNIFORM = ROOT / "examples" / "hingeless-nonuniform.toml"
SEED_SI = ROOT / "examples" / "seed-eq15-si.toml"
CSV = ROOT / "examples" / "hingeless-soft-inplane-sections.csv"
RADIUS, CUTOUT = 5.5, 0.55  # [m], from examples/hingeless-soft-inplane.toml

runner = CliRunner()


def _csv_columns():
    with CSV.open() as handle:
        rows = [row for row in csv.reader(handle) if row and not row[0].startswith("#")]
    return {name: np.array([float(row[k]) for row in rows[1:]])
            for k, name in enumerate(rows[0])}


def _r2_mean(r, values):
    x = np.linspace(r[0], r[-1], 2_000_001)
    weight = x**2
    return np.trapezoid(np.interp(x, r, values) * weight, x) / np.trapezoid(weight, x)


def test_summary_of_the_csv_example_against_its_columns():
    columns = _csv_columns()
    case = load_case(SOFT)
    summary = section_summary(case.blade, case.rotor)
    assert summary["stations"] == len(columns["r"]) == 7
    assert summary["span"] == [pytest.approx(CUTOUT / RADIUS, rel=1e-12), 1.0]
    assert summary["root_cutout"] == pytest.approx(CUTOUT / RADIUS, rel=1e-12)
    assert summary["nonzero"] == ["twist", "cg_offset"]  # no aero_offset column
    assert summary["file"] == "hingeless-soft-inplane-sections.csv"
    si = summary["reference"]["si"]
    r = columns["r"]
    for name in ("mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness", "chord",
                 "mass_radius", "tension_radius"):
        assert si[name] == pytest.approx(_r2_mean(r, columns[name]), rel=1e-9), name
    ref = summary["reference"]
    stiffness = si["mass"] * 40.0**2 * RADIUS**4  # m_ref Ω² R⁴
    assert ref["lambda_flap"] == pytest.approx(_r2_mean(r, columns["flap_stiffness"])
                                               / stiffness, rel=1e-9)
    assert ref["chord"] == pytest.approx(_r2_mean(r, columns["chord"]) / RADIUS, rel=1e-9)


def test_inline_table_has_no_file_and_uniform_blades_gain_nothing():
    case = load_case(NONUNIFORM)
    summary = section_summary(case.blade, case.rotor)
    assert summary["file"] is None and summary["stations"] == 5
    assert section_summary(load_case(SEED_SI).blade, load_case(SEED_SI).rotor) is None
    assert section_summary(h.Blade()) is None
    cutout = section_summary(h.Blade(root_cutout=0.1))
    assert cutout == {"stations": 0, "root_cutout": 0.1}


def _json(*args):
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


COMMANDS = [
    ("equilibrium", "--theta", "0.1"),
    ("stability", "--theta", "0.1"),
    ("flutter", "--theta", "0:0.2:3"),
    ("campbell", "--speed", "0.5:1:2"),
]


@pytest.mark.parametrize("command", COMMANDS, ids=[c[0] for c in COMMANDS])
def test_every_command_states_the_section_table(command):
    case = load_case(SOFT)
    expected = json.loads(json.dumps(section_summary(case.blade, case.rotor)))
    record = _json(*command, "--case", str(SOFT), "--set", "modes=2")["model"]
    assert record["sections"] == expected
    text = runner.invoke(app, [*command, "--case", str(SOFT), "--set", "modes=2"])
    assert text.exit_code == 0, text.stderr
    assert ("sections: 7 stations, r = 0.1 to 1 R, root cutout e = 0.1 R, nonzero: twist, "
            "cg_offset, file hingeless-soft-inplane-sections.csv") in text.stdout
    # a uniform case: no key, no line
    plain = _json(*command, "--set", "modes=2")["model"]
    assert "sections" not in plain
    text = runner.invoke(app, [*command, "--set", "modes=2"])
    assert "sections:" not in text.stdout


def test_sweep_dataset_states_the_section_table(tmp_path):
    out = tmp_path / "s.nc"
    result = runner.invoke(app, ["sweep", "--case", str(NONUNIFORM), "--set", "modes=2",
                                 "--grid", "precone=0,0.04", "--theta", "0:0.1:2",
                                 "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    ds = load(out)
    case = load_case(NONUNIFORM)
    assert json.loads(ds.attrs["sections"]) == json.loads(
        json.dumps(section_summary(case.blade, case.rotor)))
    plain = tmp_path / "p.nc"
    result = runner.invoke(app, ["sweep", "--set", "modes=2", "--grid", "precone=0,0.04",
                                 "--theta", "0:0.1:2", "--out", str(plain)])
    assert result.exit_code == 0, result.stderr
    assert "sections" not in load(plain).attrs


def test_campbell_dataset_states_the_section_table():
    case = load_case(NONUNIFORM)
    ds = h.campbell(case, speeds=[0.5, 1.0], modes=2).to_dataset()
    assert json.loads(ds.attrs["sections"]) == json.loads(
        json.dumps(section_summary(case.blade, case.rotor)))
    assert "sections" not in h.campbell(speeds=[0.5, 1.0], modes=2).to_dataset().attrs


def test_sweep_dataset_names_the_section_entries_the_grid_changes():
    """A grid axis that moves the table's reference values (here the lag stiffness) leaves
    the base case's values in the description, and names them as per grid point."""
    from hingeless.studies import dataset, sweeps

    case = load_case(NONUNIFORM)
    lag = case.blade.lambda_lag
    spec = sweeps.make_spec(case, [sweeps.Axis("lambda_lag", (0.5 * lag, 2.0 * lag))],
                            [0.0, 0.1])
    record = json.loads(dataset._attrs(spec, "eigenvalues")["sections"])
    assert "reference.lambda_lag" in record["per_grid_point"]
    assert "reference.si.lag_stiffness" in record["per_grid_point"]
    assert "reference.kappa" not in record["per_grid_point"]
    assert record["reference"]["lambda_lag"] == pytest.approx(
        section_summary(case.blade, case.rotor)["reference"]["lambda_lag"])
    unmoved = sweeps.make_spec(case, [sweeps.Axis("precone", (0.0, 0.04))], [0.0, 0.1])
    assert "per_grid_point" not in json.loads(dataset._attrs(unmoved, "eigenvalues")["sections"])
