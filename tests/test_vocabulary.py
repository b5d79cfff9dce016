"""One vocabulary across the outputs: every JSON key of every command, every variable and
coordinate of the sweep, Campbell and time-response Datasets and every CSV column is a name
of the one table README.md "Output vocabulary" lists (parsed from the README, so a new
output name that the table does not list fails here), and every name of the table is used.
A sweep of a case in SI units keeps the rotor's reference scales, so that its frequencies
convert to Hz: checked against the case file's own numbers."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from hingeless.analyses.response import simulate
from hingeless.interfaces.cli import app
from hingeless.studies.sweeps import OUTPUT_NAMES, load, sweep

ROOT = Path(__file__).resolve().parents[1]
SI_CASE = str(ROOT / "examples" / "seed-eq15-si.toml")
FEW = ["--set", "modes=2"]
DIRECTIONS = {"lag", "flap", "torsion"}

# Values that are records keyed by something else than output names: the case's inputs
# ("model", README "Parameters"), the grid axes and dimensions of a sweep (named after the
# swept parameters), the kinetic-energy shares (keyed by direction, checked below).
NOT_NAMES = {"model", "grid", "dims", "fractions"}

# Names of the table that these runs do not produce (a continuation stopped part-way).
RARE = {"stopped"}

runner = CliRunner()


def vocabulary() -> set:
    """The names of the README's "Output vocabulary" table (first column, in backquotes)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    headings = [m.start() for m in re.finditer(r"^### Output vocabulary$", text, re.M)]
    assert len(headings) == 1, "the vocabulary table must be listed once"
    names, started = set(), False
    for line in text[headings[0]:].splitlines()[1:]:
        if line.startswith("|"):
            started = True
            first = line.split("|")[1]
            names.update(re.findall(r"`([A-Za-z_][A-Za-z0-9_]*)`", first))
        elif started:
            break
    assert len(names) > 40
    return names


def json_names(data, top=True, found=None) -> set:
    """Every key of a JSON document, not looking into the records of NOT_NAMES."""
    found = set() if found is None else found
    if isinstance(data, dict):
        for key, value in data.items():
            found.add(key)
            if key == "fractions" and isinstance(value, dict):
                assert set(value) == DIRECTIONS
            if key not in NOT_NAMES:
                json_names(value, False, found)
    elif isinstance(data, list):
        for value in data:
            json_names(value, False, found)
    return found


def run_json(*args) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


COMMANDS = {
    "frequencies": ["frequencies", *FEW, "--theta", "0:0.1:2"],
    "stability": ["stability", *FEW, "--set", "inflow_dynamics=dynamic"],
    "equilibrium": ["equilibrium", *FEW, "--theta", "0.2"],
    "flutter": ["flutter", *FEW],
    "flutter unstable at the start": ["flutter", *FEW, "--set", "precone=0.05", "--set",
                                      "lambda_lag=0.05", "--band", "0:1"],
    "campbell": ["campbell", *FEW, "--case", SI_CASE, "--speed", "0.2:1.2:6", "--aero"],
    "frequencies at rest": ["frequencies", *FEW, "--case", SI_CASE, "--set", "rpm=0"],
    "frequencies of a table, modes auto": [
        "frequencies", "--case", str(ROOT / "examples" / "hingeless-nonuniform.toml"),
        "--set", "modes=auto", "--vacuum"],
    "simulate": ["simulate", *FEW, "--set", "inflow_dynamics=dynamic", "--theta", "0.1",
                 "--duration", "0.2"],
    "sweep": ["sweep", *FEW, "--grid", "precone=0,0.05", "--set", "lambda_lag=0.05",
              "--theta", "0:0.1:2"],
    "sweep --critical": ["sweep", *FEW, "--critical", "--grid", "precone=0,0.05", "--set",
                         "lambda_lag=0.05", "--band", "0:1"],
}


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """The names of every output, by where they come from."""
    folder = tmp_path_factory.mktemp("vocabulary")
    found = {}
    for title, args in COMMANDS.items():
        data = run_json(*args)
        assert "model" in data, title  # every command's JSON carries the model record
        found[f"{title} --json"] = json_names(data)
    rotor = run_json("rotor", "--case", str(ROOT / "examples" /
                                             "ground-resonance-articulated.toml"),
                     "--rpm", "150:300:4")  # a rotor case carries no blade model record
    found["rotor --json"] = json_names(rotor)
    nondimensional = folder / "rotor.toml"  # a hingeless rotor case without SI scales
    nondimensional.write_text("blades = 3\nlambda_lag = 0.04\nlock_number = 0.0\nmodes = 1\n"
                              "[support]\nmass_x = 2.0\nmass_y = 2.0\nstiffness_x = 0.06\n"
                              "stiffness_y = 0.06\n")
    found["rotor --json, nondimensional"] = json_names(run_json(
        "rotor", "--case", str(nondimensional), "--rpm", "0.9:1.1:2"))
    isotropic = str(ROOT / "examples" / "ground-resonance-isotropic.toml")
    rotor_map_json = run_json("rotor", "--case", isotropic, "--rpm", "200:260:3", "--grid",
                              "support_damping=10000,30000", "--grid",
                              "blade_lag_damping=5000")
    found["rotor --grid --json"] = json_names(rotor_map_json)
    from hingeless.model.rotor import load_rotor_case
    from hingeless.studies.rotor_map import parse_rotor_grid, rotor_map

    rotor_case = load_rotor_case(isotropic)
    rotor_map_ds = rotor_map(rotor_case, [parse_rotor_grid("support_damping=1e4,3e4",
                                                           rotor_case)], [200.0, 260.0])
    eigen = sweep(SI_CASE, {"precone": [0.0, 0.05]}, theta=[0.0, 0.1], modes=2)
    critical = sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, critical=True, modes=2,
                     precone=0.05)
    diagram = h.campbell(SI_CASE, [0.8, 1.0], theta=0.1, modes=2)
    response = simulate("seed-eq15", 0.1, {"tip_lag": 1e-3}, duration=0.2, modes=2,
                        inflow_dynamics="dynamic")
    for title, ds in (("sweep Dataset", eigen), ("critical Dataset", critical),
                      ("Campbell Dataset", diagram.to_dataset()),
                      ("simulate Dataset", response.to_dataset()),
                      ("rotor map Dataset", rotor_map_ds)):
        axes = {name for name, _ in json.loads(ds.attrs.get("grid", "[]"))}
        found[title] = set(ds.data_vars) | (set(ds.coords) - axes)
    csv = folder / "r.csv"
    response.to_csv(csv)
    header = csv.read_text().splitlines()[0].split(",")
    found["simulate CSV"] = set(header) - set(response.coordinate_names)
    return found


def test_every_output_name_is_in_the_vocabulary(outputs):
    names = vocabulary()
    missing = {where: sorted(found - names) for where, found in outputs.items()
               if found - names}
    assert not missing, f"output names not in README 'Output vocabulary': {missing}"


def test_every_name_of_the_vocabulary_is_an_output(outputs):
    used = set().union(*outputs.values())
    unused = vocabulary() - used - RARE
    # The reference scales are attributes (the next test), not variables or JSON keys.
    unused = {n for n in unused if not n.startswith("reference_")}
    assert not unused, f"README 'Output vocabulary' lists names no output has: {unused}"


def test_old_names_are_gone(outputs):
    used = set().union(*outputs.values())
    for old in ("decay_rate", "mode_name", "fraction", "branch", "branches", "imag", "tip",
                "w", "v", "phi", "equilibrium_inflow"):
        assert old not in used, old


def test_sweep_of_an_si_case_keeps_the_reference_and_converts_to_hz(tmp_path):
    """The attributes are the case file's [rotor] numbers (R = 5 m, Ω₀ = 40 rad/s, 4
    blades, ρ = 1.225) and m Ω₀² R⁴ from its section mass; the sweep's frequency times
    Ω₀/2π is the Campbell diagram's frequency_hz (computed from the Rotor of its own case)
    of the same root at s = 1 and the same pitch."""
    out = tmp_path / "si.nc"
    result = runner.invoke(app, ["sweep", *FEW, "--case", SI_CASE, "--grid",
                                 "kappa=0.001,0.002", "--theta", "0.1", "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    ds = load(out)
    a = ds.attrs
    assert a["output_names"] == OUTPUT_NAMES
    assert a["reference_radius"] == 5.0 and a["reference_rotor_speed"] == 40.0
    assert a["reference_blades"] == 4 and a["reference_air_density"] == 1.225
    assert a["reference_rpm"] == pytest.approx(40.0 * 60.0 / (2.0 * math.pi), rel=1e-15)
    mass = 9.067720247725632  # kg/m, the file's uniform section mass
    assert a["reference_mass"] == pytest.approx(mass, rel=1e-15)
    assert a["reference_stiffness"] == pytest.approx(mass * 40.0**2 * 5.0**4, rel=1e-14)
    diagram = h.campbell(SI_CASE, [1.0], theta=0.1, modes=2)
    same = {k: v for k, v in diagram.to_dataset().attrs.items() if k.startswith("reference_")}
    assert same == {k: v for k, v in a.items() if k.startswith("reference_")}
    point = ds.sel(kappa=0.001).isel(theta=0)
    hz = point["frequency"].values * a["reference_rotor_speed"] / (2.0 * math.pi)
    for j, name in enumerate(diagram.names):
        k = int(np.nanargmin(np.abs(point["frequency"].values - diagram.frequency[0, j])))
        # Two eigen-analyses of the same blade (the sweep's continuation in θ, the
        # diagram's in speed) agree to ~1e-12 per rev: the Hz to the same relative 1e-9.
        assert abs(point["frequency"].values[k] - diagram.frequency[0, j]) < 1e-9, name
        assert hz[k] == pytest.approx(diagram.frequency_hz[0, j], rel=1e-9), name
    # A nondimensional case has no reference to keep.
    plain = sweep("seed-eq15", {"kappa": [0.001]}, theta=[0.0], modes=2)
    assert not any(key.startswith("reference_") for key in plain.attrs)


def test_a_finished_file_with_the_earlier_names_is_not_resumed(tmp_path):
    """A sweep file written before the one vocabulary (no ``output_names`` attribute, the
    variable ``decay_rate``) is refused by --resume with one line naming it, status 2, and
    left as it is; the same file with the current names is resumed (returned as it is)."""
    out = tmp_path / "old.nc"
    args = ["sweep", *FEW, "--grid", "kappa=0.001,0.002", "--out", str(out)]
    assert runner.invoke(app, args).exit_code == 0
    current = load(out)
    old = current.rename({"real": "decay_rate"})
    old["decay_rate"] = -old["decay_rate"]
    del old.attrs["output_names"]
    out.unlink()
    old.to_netcdf(out)
    before = out.read_bytes()
    result = runner.invoke(app, [*args, "--resume"])
    assert result.exit_code == 2
    assert result.stderr.startswith("hingeless: error: cannot resume:")
    assert "earlier hingeless" in result.stderr and len(result.stderr.splitlines()) == 1
    assert out.read_bytes() == before
    out.unlink()
    current.to_netcdf(out)
    result = runner.invoke(app, [*args, "--resume", "--json"])
    assert result.exit_code == 0, result.stderr


def test_the_inflow_model_axis_and_the_induced_inflow_are_two_names():
    """``inflow`` is a case input (the inflow model) and so a possible grid axis; the
    inflow λ is ``induced_inflow`` in every output, so the two never collide: a sweep over
    the inflow model has both: λ is 0 at θ = 0 (no thrust) and positive, and different
    for the two models, at θ = 0.1."""
    ds = sweep("seed-eq15", {"inflow": ["momentum", "seed"]}, theta=[0.0, 0.1], modes=2)
    assert list(ds["inflow"].values) == ["momentum", "seed"]
    lam = ds["induced_inflow"].values
    assert lam[:, 0].tolist() == [0.0, 0.0]
    assert lam[0, 1] > 0.0 and lam[1, 1] > 0.0 and lam[0, 1] != lam[1, 1]
