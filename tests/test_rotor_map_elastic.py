"""Rotor maps of hingeless blades over their own case's parameters (``blade_damping_lag``
etc., studies/rotor_map.py ``blade_case_axes``): a grid point is the case file with those
values written into it, and the axes an SI case cannot take get one line."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.rotor import load_rotor_case
from hingeless.studies.rotor_map import (blade_case_axes, map_point, parse_rotor_grid,
                                         rotor_axes, rotor_map)

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ground-resonance-hingeless.toml"
SPEEDS = np.linspace(340.0, 420.0, 5)


@pytest.fixture(scope="module")
def case():
    return load_rotor_case(EXAMPLE)


def _edited(tmp_path, lag: float, gear: float):
    """The example file with its structural lag damping and gear dampers rewritten."""
    text = EXAMPLE.read_text()
    for key, value in (("lag = 0.01 ", f"lag = {lag!r} "),
                       ("damping_x = 1100.0", f"damping_x = {gear!r}"),
                       ("damping_y = 1100.0", f"damping_y = {gear!r}")):
        assert key in text
        text = text.replace(key, value)
    shutil.copy(EXAMPLE.with_name("hingeless-soft-inplane-sections.csv"), tmp_path)
    path = tmp_path / "edited.toml"
    path.write_text(text)
    return load_rotor_case(path)


def test_an_si_blade_offers_its_damping_ratios_and_pitch(case):
    axes = rotor_axes(case)
    assert blade_case_axes(case) == ("damping_lag", "damping_flap", "damping_torsion")
    assert axes["blade_damping_lag"] == "1" and axes["blade_theta"] == "rad"
    assert "blade_case" not in axes and "blade_hub_air" not in axes
    with pytest.raises(ParameterError, match=r"^--grid blade_lambda_lag: the hingeless "
                       r"blade's case is in SI units .* its blade axes are blade_theta, "
                       r"blade_damping_lag, blade_damping_flap, blade_damping_torsion$"):
        parse_rotor_grid("blade_lambda_lag=0.01,0.02", case)


def test_a_grid_point_is_the_case_file_with_its_values(case, tmp_path):
    """The map at (gear 2200 N s/m, lag damping 2 %) is the map point of the case file with
    those numbers in it, to rounding; and more structural lag damping is more stable."""
    axes = [parse_rotor_grid("support_damping=2200", case),
            parse_rotor_grid("blade_damping_lag=0.005,0.02", case)]
    ds = rotor_map(case, axes, SPEEDS)
    reference = map_point(_edited(tmp_path, 0.02, 2200.0), SPEEDS)
    assert float(ds["max_real"][0, 1]) == pytest.approx(reference.max_real, rel=1e-9)
    assert str(ds["name"].values[0, 1]) == reference.name
    assert float(ds["max_real"][0, 0]) > float(ds["max_real"][0, 1])


def test_a_nondimensional_blade_offers_its_parameters():
    """Without SI scales or sections the blade's nondimensional parameters are axes too,
    and a grid point is the rotor built with them."""
    from hingeless.model.parameters import Blade, Case, Options
    from hingeless.model.rotor import ElasticBlade, RotorCase, Support
    from hingeless.studies.rotor_map import _point_case

    def rotor(**blade):
        case = Case(blade=Blade(precone=0.03, **blade), options=Options(modes=2))
        return RotorCase(blade=ElasticBlade(case, theta=0.1),
                         support=Support(mass_x=2.0, mass_y=2.0, stiffness_x=1.0,
                                         stiffness_y=1.0), blades=4, rpm=1.0)

    base = rotor(lambda_lag=0.05)
    axes = rotor_axes(base)
    for name in ("blade_lambda_lag", "blade_lock_number", "blade_damping_lag", "blade_theta"):
        assert name in axes
    assert _point_case(base, {"blade_lambda_lag": 0.06, "blade_lock_number": 4.0}) == rotor(
        lambda_lag=0.06, lock_number=4.0)


def test_the_cli_names_the_point_that_a_value_fails(case):
    result = CliRunner().invoke(app, ["rotor", "--case", str(EXAMPLE), "--rpm", "340:420:5",
                                      "--grid", "blade_damping_lag=-0.1,0.01"])
    assert result.exit_code == 2
    assert "--grid at blade_damping_lag=-0.1: damping_lag must be" in result.output
    assert "Traceback" not in result.output


def test_a_pitch_axis_is_named_as_such_not_the_base_pitch(case, tmp_path):
    """With ``blade_theta`` an axis the base case's θ holds at no point: the text header says
    the pitch is the axis's, the Dataset's case record holds "grid axis blade_theta" in place
    of θ (and so for every field an axis sets), ``--theta`` beside it is refused; each point
    is still the rotor at its own θ."""
    import json

    from hingeless.studies.rotor_map import map_point as point_of

    pitched = case.replace(blade_theta=0.1)  # a base θ that no grid point has
    axes = [parse_rotor_grid("blade_theta=0,0.2", pitched),
            parse_rotor_grid("support_damping=1100", pitched)]
    ds = rotor_map(pitched, axes, [381.0])
    record = json.loads(ds.attrs["case"])
    assert record["blade"]["theta"] == "grid axis blade_theta"
    assert record["support"]["damping_x"] == record["support"]["damping_y"] == (
        "grid axis support_damping")
    assert record["support"]["stiffness_x"] == case.support.stiffness_x  # not an axis
    assert record["blade"]["hub_air"] is True and record["rpm"] == case.rpm
    for j, theta in enumerate((0.0, 0.2)):
        alone = point_of(case.replace(blade_theta=theta), [381.0])
        assert float(ds["max_real"][j, 0]) == pytest.approx(alone.max_real, rel=1e-12)
    # without a pitch axis the record keeps the case's θ, and the header prints it
    other = rotor_map(pitched, [parse_rotor_grid("blade_damping_lag=0.01", pitched)], [381.0])
    assert json.loads(other.attrs["case"])["blade"]["theta"] == 0.1

    runner = CliRunner()
    over_theta = runner.invoke(app, ["rotor", "--case", str(EXAMPLE), "--rpm", "381",
                                     "--grid", "blade_theta=0,0.2", "--out",
                                     str(tmp_path / "theta.nc")])
    assert over_theta.exit_code == 0, over_theta.output
    header = over_theta.stdout.splitlines()[0]
    assert header.endswith("; hingeless blades at each point's theta (the blade_theta axis), "
                           "in air")
    assert "at theta 0 rad" not in over_theta.stdout
    import xarray as xr

    with xr.open_dataset(tmp_path / "theta.nc") as stored:
        assert json.loads(stored.attrs["case"])["blade"]["theta"] == "grid axis blade_theta"
    over_damping = runner.invoke(app, ["rotor", "--case", str(EXAMPLE), "--rpm", "381",
                                       "--theta", "0.1", "--grid", "blade_damping_lag=0.01"])
    assert over_damping.exit_code == 0, over_damping.output
    assert over_damping.stdout.splitlines()[0].endswith(
        "; hingeless blades at theta 0.1 rad, in air")
    both = runner.invoke(app, ["rotor", "--case", str(EXAMPLE), "--rpm", "381", "--theta",
                               "0.1", "--grid", "blade_theta=0,0.2"])
    assert both.exit_code == 2
    assert both.output.strip() == ("hingeless: error: --grid blade_theta gives each point its "
                                   "pitch; give it or --theta, not both")


def test_a_nondimensional_map_is_per_rev_of_the_nominal_speed():
    """A nondimensional case's map gives its real parts per rev of Ω₀ and its speeds as
    Ω/Ω₀, as ``hingeless rotor`` prints them: max_real is the point's largest real part in
    the package's units (Ω₀ = NONDIMENSIONAL_ROTOR_SPEED) divided by Ω₀, and the text,
    the plot and the attributes say per rev and Ω/Ω₀, never 1/s or rpm."""
    import io
    from contextlib import redirect_stdout

    from hingeless.interfaces.cli_rotor_map import _print_text, _records
    from hingeless.model.parameters import Blade, Case, Options
    from hingeless.model.rotor import NONDIMENSIONAL_ROTOR_SPEED, ElasticBlade, RotorCase, \
        Support
    from hingeless.plots.rotor_map import plot_rotor_map
    from hingeless.studies.rotor_map import RotorAxis, rotor_map

    case = Case(blade=Blade(precone=0.03, lambda_lag=0.05), options=Options(modes=2))
    base = RotorCase(blade=ElasticBlade(case, theta=0.1),
                     support=Support(mass_x=2.0, mass_y=2.0, stiffness_x=1.0,
                                     stiffness_y=1.0), blades=4, rpm=1.0)
    speeds = [0.8, 1.0, 1.2]
    axes = [RotorAxis("support_damping", (0.0, 0.05))]
    ds = rotor_map(base, axes, speeds)
    for k, damping in enumerate(axes[0].values):
        point = map_point(base.replace(support_damping_x=damping,
                                       support_damping_y=damping), speeds)
        assert float(ds["max_real"][k]) == pytest.approx(
            point.max_real / NONDIMENSIONAL_ROTOR_SPEED, rel=1e-12)
        assert float(ds["peak_rpm"][k]) == pytest.approx(point.peak_rpm, rel=1e-12)
    assert (ds.attrs["real_units"], ds.attrs["speed_units"]) == ("per rev", "Ω/Ω₀")
    assert ds["max_real"].attrs["units"] == "1" and ds["support_damping"].attrs["units"] == "1"
    note = ds.attrs["conventions_note"]
    assert note.startswith("nondimensional case") and "SI units" not in note
    assert "rad/s" not in note
    text = io.StringIO()
    with redirect_stdout(text):
        _print_text(base, ds, axes, speeds, _records(ds, axes), None, None)
    # (_out writes Ω/Ω₀ as Omega/Omega0 where the stream cannot encode it)
    assert "max real [per rev]" in text.getvalue()
    assert "peak [Ω/Ω₀]" in text.getvalue() or "peak [Omega/Omega" in text.getvalue()
    assert " = 0.8 to 1.2 (3 speeds)" in text.getvalue()
    assert "rpm" not in text.getvalue() and "1/s" not in text.getvalue()
    drawn = plot_rotor_map(ds)
    assert drawn["ax"].get_ylabel() == "largest real part [per rev]"
    assert "rpm" not in drawn["ax"].get_title()


def test_a_peak_between_the_speeds_is_named_after_the_branch_that_carries_it(tmp_path):
    """The example in vacuo with 2.2 % lag damping and the flap and torsion modes lightly
    damped (0.2 %, 1 %): over 360, 390, 420 rpm the least damped root at every speed is a
    first flap root (~7-8 Hz, real part -0.09 to -0.105 1/s), but between 360 and 390 rpm
    the gear's forward whirl, coalescing with the regressing lag near 378 rpm (1.3 Hz),
    rises to about -0.055 1/s. The map's peak is there and must be named after the branch
    that carries it: the branch whose frequency at the sweep's speeds is that of the
    root with the largest real part at the peak (solved on its own at that speed), not the
    flap root least damped at the nearest sample (the name it had)."""
    from hingeless.analyses.ground_resonance import rotor_stability
    from hingeless.analyses.rotor_sweep import rotor_sweep

    text = EXAMPLE.read_text()
    for key, value in (("air_density = 1.225", "air_density = 0.0"),
                       ("lag = 0.01 ", "lag = 0.022\nflap = 0.002\ntorsion = 0.01\n")):
        assert key in text
        text = text.replace(key, value)
    shutil.copy(EXAMPLE.with_name("hingeless-soft-inplane-sections.csv"), tmp_path)
    (tmp_path / "vacuo.toml").write_text(text)
    case = load_rotor_case(tmp_path / "vacuo.toml")
    speeds = [360.0, 390.0, 420.0]
    point = map_point(case, speeds)
    assert point.bands == () and not point.unstable
    assert 360.0 < point.peak_rpm < 390.0
    peak = rotor_stability(case, point.peak_rpm).roots[0]  # the largest real part there
    assert peak.real == pytest.approx(point.max_real, rel=1e-12)
    sweep = rotor_sweep(case, speeds)
    least = {sweep.points[s].roots[0].frequency_hz for s in range(len(speeds))}
    assert min(least) > 4 * peak.frequency_hz  # the samples' least damped: another root
    (branch,) = [b for b, name in enumerate(sweep.names) if name == point.name]
    frequencies = [sweep.points[s].roots[sweep.branches.index[s, branch]].frequency_hz
                   for s in range(len(speeds)) if sweep.branches.index[s, branch] >= 0]
    assert len(frequencies) == len(speeds)
    assert max(abs(f - peak.frequency_hz) for f in frequencies) < 0.1 * peak.frequency_hz
