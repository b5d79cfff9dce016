"""``scan_stride`` / ``--scan-stride`` of a θ_crit sweep: the cap of every point's scan stride,
1 visiting every grid point (the reference the map search's long strides are checked
against)."""

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from hingeless.analyses.scan import MAP_STRIDE
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.studies import sweeps

GRID = {"lambda_lag": [0.14, 0.2], "kappa": [0.001, 0.004]}
RANGE = (0.0, 0.4)


def test_every_grid_point_with_a_stride_of_one():
    """With 1 the scan visits every 0.01 rad grid point up to the crossing (or the range's
    end), and finds what the map search finds."""
    reference = h.sweep("seed-eq15", GRID, critical=True, theta_range=RANGE, scan_stride=1)
    default = h.sweep("seed-eq15", GRID, critical=True, theta_range=RANGE)
    assert reference.attrs["scan_stride"] == 1 and default.attrs["scan_stride"] == MAP_STRIDE
    crit_ref, crit = reference.theta_crit.values, default.theta_crit.values
    assert np.array_equal(np.isfinite(crit_ref), np.isfinite(crit))
    assert np.isfinite(crit).any() and not np.isfinite(crit).all()
    assert np.nanmax(np.abs(crit_ref - crit)) < 1e-8  # the refinement tolerance [rad]
    assert (reference.name.values == default.name.values).all()
    grid_points = np.where(np.isfinite(crit_ref),
                           np.floor(np.nan_to_num(crit_ref) / 0.01 + 1e-9) + 2, 41)
    assert (reference.evaluations.values >= grid_points).all()
    assert (default.evaluations.values < reference.evaluations.values).all()


def test_the_default_leaves_the_digest_alone():
    case = h.resolve_case("seed-eq15")
    axes = sweeps.axes_of(GRID)
    default = sweeps.make_spec(case, axes, critical=True)
    assert "scan_stride" not in default.to_dict()
    assert sweeps.make_spec(case, axes, critical=True, scan_stride=MAP_STRIDE).digest() \
        == default.digest()
    assert sweeps.make_spec(case, axes, critical=True, scan_stride=5).to_dict()[
        "scan_stride"] == 5


@pytest.mark.parametrize("value", [0, 16, 2.5, True, -1])
def test_out_of_range_is_refused(value):
    case = h.resolve_case("seed-eq15")
    with pytest.raises(ParameterError, match="--scan-stride must be an integer from 1"):
        sweeps.make_spec(case, sweeps.axes_of(GRID), critical=True, scan_stride=value)


def test_the_command_line():
    runner = CliRunner()
    bad = runner.invoke(app, ["sweep", "--critical", "--grid", "kappa=0.001,0.002",
                              "--scan-stride", "0"])
    assert bad.exit_code == 2
    assert "--scan-stride must be an integer from 1" in bad.output
    alone = runner.invoke(app, ["sweep", "--grid", "kappa=0.001,0.002", "--scan-stride", "3"])
    assert alone.exit_code == 2 and "needs --critical" in alone.output
