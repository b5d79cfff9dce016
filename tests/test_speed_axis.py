"""The ``rotor_speed`` sweep axis: a fraction s = Ω/Ω₀ of the case's nominal speed.

A point of the axis is the Campbell diagram's blade at that speed (stiffnesses Λ/s², κ/s²,
:func:`hingeless.analyses.campbell_diagram.at_speed`), its roots per rev of the nominal speed.
Reference: Wright, Smith, Thresher & Wang (1982), Table 1 (tests/reference.py): the rotating
uniform cantilever at ν = Ω√(mR⁴/EI) = 4 and 8 has ω̄ = ω√(mR⁴/EI) = 5.58500 and 9.25684.
"""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.studies.sweeps import sweep
from reference import WRIGHT_FLAP
from roots import match

runner = CliRunner()


def _sorted(values):
    values = np.asarray(values, dtype=float)
    return np.sort(values[~np.isnan(values)])


def test_speed_points_equal_the_campbell_diagram():
    """In air at θ = 0.1 (Greenberg, the default): every root of a rotor_speed point equals
    the Campbell diagram's at that speed (frequency and decay rate per rev of the nominal
    speed), to the equilibrium's convergence; damping ratios do not change with the unit."""
    speeds = [0.7, 1.15]
    ds = sweep("seed-eq15", {"rotor_speed": speeds}, theta=[0.0, 0.1])
    diagram = hingeless.campbell("seed-eq15", speeds, theta=0.1)
    for step, s in enumerate(speeds):
        point = ds.sel(rotor_speed=s, theta=0.1)
        np.testing.assert_allclose(_sorted(point.frequency), np.sort(diagram.frequency[step]),
                                   rtol=1e-9, atol=1e-11)
        # each root paired with the diagram's nearest (not by a sort on the frequency,
        # whose ties and near-ties rounding would order)
        ours = point["real"].values + 1j * point.frequency.values
        theirs = diagram.real[step] + 1j * diagram.frequency[step]
        a, b = ~np.isnan(ours), ~np.isnan(theirs)  # the store's padding, if any
        index = match(ours[a], theirs[b])
        np.testing.assert_allclose(ours[a].real[index], theirs[b].real, rtol=1e-7, atol=1e-11)
        np.testing.assert_allclose(point.damping_ratio.values[a][index],
                                   diagram.damping_ratio[step][b], rtol=1e-7, atol=1e-11)
    assert "nominal" in ds.attrs["conventions_note"]
    assert ds.rotor_speed.attrs["units"] == "1"


def test_speed_axis_against_wright():
    """In vacuo, Λ1 = 1/64 (ν = 8 at the nominal speed): the first flap frequency per rev of
    the nominal speed is s·ω̄(ν = 8s)/(8s) = ω̄/8 at s = 0.5 and 1 (Wright's 5.58500 and
    9.25684), N = 10 (the Galerkin error measured there: < 10⁻⁵)."""
    ds = sweep("seed-eq15", {"rotor_speed": [0.5, 1.0]}, theta=[0.0], vacuum=True,
               lambda_flap=1 / 64, modes=10)
    for s, nu in ((0.5, 4), (1.0, 8)):
        point = ds.sel(rotor_speed=s, theta=0.0)
        flap = point.frequency.values[point.label.values == "flap"]
        assert np.min(flap) == pytest.approx(WRIGHT_FLAP[nu][0] / 8, abs=1e-5)


def test_critical_sweep_over_speed():
    """θ_crit does not depend on the unit, the frequency at the crossing is per rev of the
    nominal speed: equal to the direct critical pitch of the blade at that speed, times s."""
    ds = sweep("seed-eq15", {"rotor_speed": [0.9]}, critical=True, theta_range=(0.0, 0.3),
               aero="steady")
    from hingeless.analyses.campbell_diagram import at_speed
    from hingeless.model.parameters import builtin_case

    direct = hingeless.critical_pitch(at_speed(builtin_case("seed-eq15"), 0.9), 0.0, 0.3,
                                      aero="steady")
    assert direct.theta_crit is not None
    assert float(ds.theta_crit.sel(rotor_speed=0.9)) == pytest.approx(direct.theta_crit,
                                                                      abs=1e-8)
    assert float(ds.frequency.sel(rotor_speed=0.9)) == pytest.approx(0.9 * direct.frequency,
                                                                     rel=1e-8)


@pytest.mark.parametrize("values", [[0.0, 1.0], [-0.5], [11.0], [1.0, 1.0]])
def test_bad_speed_values(values):
    with pytest.raises(ParameterError, match="rotor_speed"):
        sweep("seed-eq15", {"rotor_speed": values}, theta=[0.0])


def test_speed_axis_refuses_per_rev_filters():
    with pytest.raises(ParameterError, match="rotor_speed"):
        sweep("seed-eq15", {"rotor_speed": [0.9, 1.0]}, critical=True, band=(0.5, 2.0))


def test_command_line_speed_axis(tmp_path):
    out = tmp_path / "speed.nc"
    result = runner.invoke(app, ["sweep", "--grid", "rotor_speed=0.8:1.0:2", "--vacuum",
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    result = runner.invoke(app, ["sweep", "--grid", "rotor_speed=0,1", "--vacuum",
                                 "--out", str(tmp_path / "bad.nc")])
    assert result.exit_code == 2
    assert "rotor_speed" in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("critical", [False, True])
@pytest.mark.parametrize("speed, words", [
    ("1e-200", ["rotor speed ratio 1e-200 is too small", "overflows"]),
    ("1e-05", ["rotor speed ratio 1e-05 is too small for this blade", "lambda_flap"]),
])
def test_command_line_too_slow_a_speed_is_one_line(tmp_path, critical, speed, words):
    """A speed so small that 1/s² overflows (it was a ZeroDivisionError traceback in
    ``sweep --critical``) or scales a stiffness out of range: one line naming the speed,
    exit 2, refused before any point is solved (no partial sweep left behind)."""
    out = tmp_path / "slow.nc"
    result = runner.invoke(app, ["sweep", *(["--critical"] if critical else []),
                                 "--grid", f"rotor_speed={speed},1", "--grid",
                                 "lambda_lag=0.1,0.2", "--set", "modes=2", "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert result.stdout == "" and "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: rotor speed ratio")
    for word in words:
        assert word in lines[0]
    assert list(tmp_path.iterdir()) == []
