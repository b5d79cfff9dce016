"""One labelling everywhere (issue 7.8): every root is named by the in-vacuo mode it
continues from (roots followed from Lock number 0 to the blade's at the same θ), with its
kinetic-energy shares beside the name.

The seed blade's first torsion mode (2.557/rev in vacuo) carries 94 % of its kinetic energy
in flap in air: the largest-share label called it "flap 2.450" in ``frequencies``,
"flap–torsion" in the report and numbered the branches of a sweep ``flap 1`` ... ``flap 7``
with N = 6.
"""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from hingeless.studies import sweeps
from hingeless.analyses.analysis import build_equations, frequencies, stability
from hingeless.interfaces.cli import app
from hingeless.plots import follow_roots
from hingeless.analyses.stability import analyze, label_roots, vacuum_names

runner = CliRunner()


def _torsion_1(roots):
    return next(r for r in roots if abs(r.frequency - 2.4506) < 1e-3)


def test_the_first_torsion_mode_is_named_torsion_in_air():
    root = _torsion_1(frequencies("seed-eq15"))
    assert root.name == "torsion 1" and root.label == "torsion"
    assert root.dominant == "flap" and root.fractions["flap"] == pytest.approx(0.94, abs=0.01)
    assert root.vacuum_frequency == pytest.approx(2.557, abs=1e-3)


def test_names_are_those_of_the_in_vacuo_modes_each_once():
    st = stability("seed-eq15", 0.2)
    names = [r.name for r in st.roots]
    assert len(set(names)) == len(names) == 18
    for direction in ("flap", "lag", "torsion"):
        assert sorted(n for n in names if n.startswith(direction)) == sorted(
            f"{direction} {k}" for k in range(1, 7))
    # In vacuo at θ = 0 every root is its own mode: the name is the dominant direction,
    # and the in-vacuo frequency beside each name in air is that mode's.
    vac = stability("seed-eq15", 0.0, vacuum=True)
    assert all(r.label == r.dominant for r in vac.roots)
    in_air = {r.name: r for r in st.roots}
    for root in vac.roots:
        assert in_air[root.name].vacuum_frequency == pytest.approx(root.frequency, rel=1e-8)


def test_a_list_of_pitch_angles_names_each_root_as_a_single_pitch_does():
    # One naming: the roots at θ = 0 named from vacuum, carried along θ; the same whether
    # θ is asked alone or in a list (a coned blade whose lowest flap and lag branches veer).
    from hingeless.analyses.analysis import stability_sweep

    thetas = [0.0, 0.3, 0.6]
    for theta, listed in zip(thetas, stability_sweep("seed-eq15", thetas, precone=0.05)):
        alone = {(round(r.real, 8), round(r.imag, 8)): r.name
                 for r in stability("seed-eq15", theta, precone=0.05).roots}
        assert [alone[(round(r.real, 8), round(r.imag, 8))] for r in listed.roots] == [
            r.name for r in listed.roots]


def test_a_single_pitch_names_the_roots_as_a_list_does_with_the_dynamic_inflow_root():
    # label_roots names only the last step of its path (the names come from θ = 0 and the
    # tracking); a sweep names every step: the same names, the inflow root's included.
    from hingeless.analyses.analysis import stability_sweep

    thetas = [0.0, 0.15, 0.3]
    options = dict(modes=2, inflow_dynamics="dynamic")
    for theta, listed in zip(thetas, stability_sweep("seed-eq15", thetas, **options)):
        alone = stability("seed-eq15", theta, **options)
        assert [r.name for r in alone.roots] == [r.name for r in listed.roots]
        assert alone.roots[-1].name == "inflow"


def test_frequencies_cli_text_and_json_name_the_root_torsion():
    text = runner.invoke(app, ["frequencies"]).stdout
    row = next(line for line in text.splitlines() if "2.450568" in line)
    assert row.split()[1:3] == ["torsion", "1"] and "0/94/6" in row
    data = json.loads(runner.invoke(app, ["frequencies", "--json"]).stdout)
    root = next(r for r in data["roots"] if abs(r["frequency"] - 2.4506) < 1e-3)
    assert (root["label"], root["name"], root["dominant"]) == ("torsion", "torsion 1", "flap")


def test_a_sweep_names_its_branches_as_the_other_outputs_do():
    ds = sweeps.sweep("seed-eq15", None, theta=[0.0, 0.1])
    names = list(ds["name"].values)
    assert "flap 7" not in names
    assert sorted(names) == sorted(f"{d} {k}" for d in ("flap", "lag", "torsion")
                                   for k in range(1, 7))
    branch = ds.isel(mode=names.index("torsion 1"), theta=0)
    assert float(branch.frequency) == pytest.approx(2.4506, abs=1e-3)
    assert str(branch.label.values) == "torsion" and str(branch.dominant.values) == "flap"
    assert float(branch.fractions.sel(direction="flap")) == pytest.approx(0.94, abs=0.01)
    # Each branch has the name the root has in ``frequencies``.
    for root in frequencies("seed-eq15"):
        j = int(np.nanargmin(np.abs(ds.frequency.isel(theta=0).values - root.frequency)
                             + np.abs(ds["real"].isel(theta=0).values - root.real)))
        assert names[j] == root.name


def test_the_report_branches_use_the_same_names():
    from hingeless.analyses.analysis import stability_sweep

    branches = follow_roots(stability_sweep("seed-eq15", [0.0, 0.05]))
    assert any(b.name.startswith("torsion 1 2.45") for b in branches)
    assert not any("–" in b.name for b in branches)


def test_a_pair_split_into_two_real_roots_is_named_after_its_mode():
    equations = build_equations("seed-eq15", lock_number=30.0, modes=2)
    st = label_roots(equations, analyze(equations, stability("seed-eq15", 0.0,
                                                             lock_number=30.0,
                                                             modes=2).equilibrium))
    real = [r for r in st.roots if r.imag == 0.0]
    assert len(real) == 2
    assert sorted(r.name for r in real) == ["flap 1", "flap 1 (2nd real)"]
    assert {r.label for r in real} == {"flap"}


def test_naming_does_not_depend_on_the_lock_number_step(monkeypatch):
    import sys

    module = sys.modules["hingeless.analyses.naming"]
    st = stability("seed-eq15", 0.6, precone=0.05)
    equations = build_equations("seed-eq15", precone=0.05)
    args = (equations, st.equilibrium, st.eigenvalues, st.modes, st.fractions)
    default = vacuum_names(*args)[0]
    monkeypatch.setattr(module, "LOCK_STEP", 0.25)
    assert vacuum_names(*args)[0] == default


def test_a_sweep_and_a_single_pitch_name_the_same_root_alike_through_a_veering():
    # Coned blade: its lowest flap and lag branches veer above θ ≈ 0.3. The sweep carries
    # its branch names along θ; a single pitch names its roots the same way.
    thetas = [0.0, 0.3, 0.6]
    ds = sweeps.sweep("seed-eq15", None, theta=thetas, precone=0.05)
    names = list(ds["name"].values)
    for t, theta in enumerate(thetas):
        for root in stability("seed-eq15", theta, precone=0.05).roots:
            distance = np.abs(ds.frequency.values[t] - root.imag) + np.abs(
                ds["real"].values[t] - root.real)
            j = int(np.nanargmin(distance))
            assert distance[j] < 1e-7
            assert names[j] == root.name, (theta, root.frequency)
