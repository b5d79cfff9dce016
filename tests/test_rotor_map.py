"""Stability maps of a rotor on its support (issue 20, "sweeps and maps take rotor cases
and the support's parameters as axes"): studies/rotor_map.py, plots/rotor_map.py and
``hingeless rotor --grid``.

The independent reference is the closed-form stability boundary of the damped isotropic
rotor with rigid lag blades (docs/theory.md §18.7): on the imaginary axis s = iω the
characteristic equation of the four coupled cyclic/hub equations is linear in the hub's
damping c, which eliminates c and leaves a real polynomial of degree six in ω; the map's
boundary is the largest c so found over the rpm range. The map's zero contour is checked
against it to 1e-8 (both are converged root searches, to ~1e-11).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.optimize
import xarray as xr
from typer.testing import CliRunner

from hingeless.analyses.ground_resonance import rotor_stability
from hingeless.analyses.rotor_sweep import rotor_sweep
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.rotor import load_rotor_case
from hingeless.studies.rotor_map import (RotorAxis, map_point, parse_rotor_grid,
                                         rotor_axes, rotor_map)
from hingeless.studies.store import write_netcdf

ROOT = Path(__file__).resolve().parents[1]
ISOTROPIC = ROOT / "examples" / "ground-resonance-isotropic.toml"
ARTICULATED = ROOT / "examples" / "ground-resonance-articulated.toml"
RPMS = np.linspace(150.0, 300.0, 16)
runner = CliRunner()


@pytest.fixture(scope="module")
def case():
    return load_rotor_case(ISOTROPIC)


def _damped(case, hub, lag):
    return case.replace(support_damping_x=hub, support_damping_y=hub, blade_lag_damping=lag)


# ------------------------------------------------------------ the closed-form reference


def crossing_dampings(case, lag_damping, rpm):
    """The hub dampings c > 0 [N s/m] at which a root of the isotropic rotor is on the
    imaginary axis at the speed ``rpm`` (docs/theory.md §18.7): with a = k − M ω²,
    d = ω − Ω, b = K' − I d², the real polynomial a (b² + C² d²) − (N/2) S² ω⁴ b = 0 in
    the whirl frequency ω, and c = −a C d / (ω b) at each real root."""
    omega = rpm * math.pi / 30.0
    blade, N = case.blade, case.blades
    M = case.support.mass_x + N * blade.mass
    k = case.support.stiffness_x
    I, S = blade.inertia, blade.first_moment
    K_lag = blade.lag_stiffness + S * blade.hinge_offset * omega**2
    P = np.polynomial.Polynomial
    a, d = P([k, 0.0, -M]), P([-omega, 1.0])
    b = K_lag - I * d * d
    sextic = a * (b * b + lag_damping**2 * d * d) - (N / 2) * S**2 * P([0, 0, 0, 0, 1]) * b
    out = []
    for w in sextic.roots():
        if abs(w.imag) > 1e-9 * abs(w) or abs(w.real) < 1e-12:
            continue
        w = w.real
        c = -a(w) * lag_damping * d(w) / (w * b(w))
        if c > 0.0:
            out.append(float(c))
    return out


def critical_hub_damping(case, lag_damping, low=150.0, high=300.0):
    """The least hub damping [N s/m] with which the rotor is stable at every speed of
    low..high [rpm]: the largest crossing damping over the speeds (scanned every 0.1 rpm,
    then maximized by a bounded search between the scan's neighbours)."""
    speeds = np.linspace(low, high, int(round((high - low) * 10)) + 1)

    def largest(rpm):
        return max(crossing_dampings(case, lag_damping, rpm), default=0.0)

    values = [largest(r) for r in speeds]
    j = int(np.argmax(values))
    found = scipy.optimize.minimize_scalar(
        lambda r: -largest(r), bounds=(speeds[max(j - 1, 0)], speeds[min(j + 1, len(speeds) - 1)]),
        method="bounded", options={"xatol": 1e-9})
    return max(-found.fun, values[j])


def test_the_reference_polynomial_is_the_eigen_solution_at_its_crossing(case):
    """The reference's own check, against the multiblade eigen-solve: at a crossing damping
    the rotor has a root of real part 0 (to 1e-9 of its frequency)."""
    for c in crossing_dampings(case, 5000.0, 220.0):
        roots = rotor_stability(_damped(case, c, 5000.0), 220.0).roots
        nearest = min(roots, key=lambda r: abs(r.real))
        assert abs(nearest.real) < 1e-9 * nearest.frequency_hz * 2 * math.pi


@pytest.mark.parametrize("lag_damping", [2500.0, 5000.0, 10000.0, 20000.0])
def test_the_map_boundary_is_the_closed_form_critical_hub_damping(case, lag_damping):
    """The hub damping at which the map's largest real part over 150..300 rpm (16 speeds)
    is zero equals the closed-form boundary to 1e-8: the peak is found between the speeds,
    where the band is narrower than their spacing."""
    reference = critical_hub_damping(case, lag_damping)
    found = scipy.optimize.brentq(
        lambda c: map_point(_damped(case, c, lag_damping), RPMS).max_real,
        0.5 * reference, 2.0 * reference, xtol=1e-9 * reference)
    assert found == pytest.approx(reference, rel=1e-8)


def test_the_map_is_unstable_exactly_below_the_boundary(case):
    """Over a grid of hub and lag dampings (lag damping > 0), a point is unstable if and
    only if its hub damping is below the closed-form boundary of its lag damping."""
    hub = RotorAxis("support_damping", tuple(np.linspace(5000.0, 40000.0, 8)))
    lag = RotorAxis("blade_lag_damping", (2500.0, 5000.0, 10000.0, 20000.0))
    ds = rotor_map(case, [hub, lag], RPMS)
    assert ds["max_real"].dims == ("support_damping", "blade_lag_damping")
    for j, C in enumerate(lag.values):
        boundary = critical_hub_damping(case, C)
        for i, c in enumerate(hub.values):
            assert abs(c / boundary - 1) > 1e-3  # no point on the boundary itself
            unstable = bool(ds["unstable"].values[i, j])
            assert unstable == (c < boundary), (c, C, boundary)
            assert (ds["max_real"].values[i, j] > 0) == unstable
            assert (ds["band_count"].values[i, j] > 0) == unstable


# ------------------------------------------------------------ the search between speeds


def test_a_band_between_two_speeds_is_found_with_its_edges(case):
    """Just below the boundary the band is ~1 rpm wide, between two of 4 speeds: the
    peak, the band and its edges are found (the edges' largest real part is the growth
    threshold τ = 1e-10 Ω, the peak the same as a dense scan's)."""
    C = 5000.0
    point_case = _damped(case, 0.999 * critical_hub_damping(case, C), C)
    coarse = [150.0, 200.0, 250.0, 300.0]
    assert all(rotor_stability(point_case, r).max_real < 0 for r in coarse)
    point = map_point(point_case, coarse)
    assert point.unstable and len(point.bands) == 1
    band = point.bands[0]
    assert 200.0 < band.start_rpm < point.peak_rpm < band.stop_rpm < 250.0
    for edge in (band.start_rpm, band.stop_rpm):
        tau = 1e-10 * edge * math.pi / 30.0
        assert rotor_stability(point_case, edge).max_real == pytest.approx(tau, abs=1e-9)
    dense = np.linspace(band.start_rpm, band.stop_rpm, 2001)
    scanned = max(rotor_stability(point_case, r).max_real for r in dense)
    assert scanned <= point.max_real * (1 + 1e-9) and point.max_real == pytest.approx(
        scanned, rel=1e-4)


def test_a_stable_point_has_its_largest_real_part_between_the_speeds(case):
    point_case = _damped(case, 30000.0, 5000.0)
    coarse = map_point(point_case, [150.0, 200.0, 250.0, 300.0])
    dense = max(rotor_stability(point_case, r).max_real for r in np.linspace(150, 300, 3001))
    assert not coarse.unstable and coarse.max_real < 0
    assert coarse.max_real == pytest.approx(dense, rel=1e-5)
    assert coarse.max_real >= dense - 1e-12


def test_the_floquet_example_gives_the_sweeps_band():
    """The anisotropic example with a damper inoperative: a one-point map over 150..300 rpm
    has the band of ``hingeless rotor`` (regression: docs/ground-resonance.md)."""
    case = load_rotor_case(ARTICULATED)
    rpms = np.linspace(150.0, 300.0, 16)
    sweep = rotor_sweep(case, rpms)
    ds = rotor_map(case, [RotorAxis("blade_lag_damping", (12000.0,))], rpms)
    assert ds["method"].values[0] == "floquet"
    (band,) = sweep.bands
    assert ds["max_real"].values[0] == band.peak_real
    assert ds["start_rpm"].values[0] == band.start_rpm
    assert ds["stop_rpm"].values[0] == band.stop_rpm
    assert ds["name"].values[0] == band.name == "regressing lag"


def test_the_floquet_map_of_the_isotropic_rotor_is_the_multiblade_map(case):
    """The same map by Floquet over one revolution and by multiblade coordinates (an
    isotropic case: docs/validation.md, Floquet equals multiblade): the largest real parts
    agree to 1e-9 1/s (they do to ~1e-14; the Floquet roots are tested to 1e-8), the names,
    the stability and the band count exactly."""
    axes = [parse_rotor_grid("support_damping=10000,30000", case),
            parse_rotor_grid("blade_lag_damping=5000", case)]
    rpms = [180.0, 230.0, 280.0]
    multiblade = rotor_map(case, axes, rpms, method="multiblade")
    floquet = rotor_map(case, axes, rpms, method="floquet")
    assert set(floquet["method"].values.ravel()) == {"floquet"}
    np.testing.assert_allclose(floquet["max_real"].values, multiblade["max_real"].values,
                               atol=1e-9, rtol=0)
    assert list(floquet["name"].values.ravel()) == list(multiblade["name"].values.ravel())
    np.testing.assert_array_equal(floquet["unstable"].values, multiblade["unstable"].values)
    np.testing.assert_array_equal(floquet["band_count"].values,
                                  multiblade["band_count"].values)


def test_an_rpm_axis_gives_each_point_its_speed(case):
    ds = rotor_map(case, [parse_rotor_grid("rpm=180,230", case),
                          parse_rotor_grid("support_damping=5000,30000", case)])
    for i, rpm in enumerate((180.0, 230.0)):
        for j, c in enumerate((5000.0, 30000.0)):
            root = rotor_stability(case.replace(support_damping_x=c, support_damping_y=c),
                                   rpm).roots[0]
            assert ds["max_real"].values[i, j] == root.real
            assert ds["peak_rpm"].values[i, j] == rpm
            assert ds["name"].values[i, j] == root.name


def test_one_axis_of_x_only_makes_the_support_anisotropic(case):
    ds = rotor_map(case, [parse_rotor_grid("support_damping_x=10000,30000", case)],
                   [200.0, 250.0])
    assert list(ds["method"].values) == ["floquet", "floquet"]


# ------------------------------------------------------------ pool, file, plot


def test_the_pool_gives_the_serial_map_and_the_file_keeps_it(case, tmp_path):
    axes = [parse_rotor_grid("support_damping=10000:30000:3", case),
            parse_rotor_grid("blade_lag_damping=5000,15000", case)]
    seen = []
    serial = rotor_map(case, axes, [180.0, 230.0, 280.0],
                       progress=lambda d, t: seen.append((d, t)))
    pooled = rotor_map(case, axes, [180.0, 230.0, 280.0], workers=2, chunk_points=2)
    assert seen[0] == (0, 6) and seen[-1] == (6, 6)
    xr.testing.assert_identical(serial.drop_attrs(), pooled.drop_attrs())
    out = tmp_path / "map.nc"
    write_netcdf(serial, out)
    with xr.open_dataset(out) as stored:
        stored.load()
    assert stored.attrs["kind"] == "rotor_map"
    assert stored["max_real"].attrs["units"] == "1/s"
    assert stored["support_damping"].attrs["units"] == "N s/m"
    assert stored["blade_lag_damping"].attrs["units"] == "N m s/rad"
    assert json.loads(stored.attrs["rpm_range"]) == [180.0, 230.0, 280.0]
    np.testing.assert_array_equal(stored["max_real"].values, serial["max_real"].values)
    assert list(stored["name"].values.ravel()) == list(serial["name"].values.ravel())


def test_the_plot_draws_the_zero_contour(case):
    from hingeless.plots.rotor_map import plot_rotor_map

    ds = rotor_map(case, [parse_rotor_grid("support_damping=5000:40000:4", case),
                          parse_rotor_grid("blade_lag_damping=2500:20000:3", case)], RPMS)
    drawn = plot_rotor_map(ds)
    assert drawn["boundary"] is not None and drawn["unstable"] == int(ds["unstable"].sum())
    assert drawn["ax"].get_xlabel() == "blade_lag_damping [N m s/rad]"
    line = plot_rotor_map(ds.isel(blade_lag_damping=0))
    assert line["boundary"] is None
    with pytest.raises(ParameterError, match="needs a rotor map"):
        plot_rotor_map(xr.Dataset(attrs={"kind": "critical"}))


# ------------------------------------------------------------ bad input


@pytest.mark.parametrize("spec, message", [
    ("lag_damping=0:1:3", "not an axis of a rotor case; axes are rpm, support_mass"),
    ("support_damping", "must be NAME=START:STOP:COUNT or NAME=V1,V2,..."),
    ("support_damping=0:1:0", "COUNT must be an integer from 2 to 1000"),
    ("support_damping=0:x:3", "'x' is not a finite number"),
    ("support_damping=1,1", "a value is repeated"),
])
def test_a_bad_grid_is_one_line(case, spec, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(".", r"\.")):
        parse_rotor_grid(spec, case)


def test_axes_that_clash_or_values_the_case_refuses(case):
    both = [parse_rotor_grid("support_damping=0,1", case),
            parse_rotor_grid("support_damping_x=0,1", case)]
    with pytest.raises(ParameterError, match="give either it or them"):
        rotor_map(case, both, RPMS)
    with pytest.raises(ParameterError, match="give it or --rpm, not both"):
        rotor_map(case, [parse_rotor_grid("rpm=200,250", case)], RPMS)
    with pytest.raises(ParameterError,
                       match=r"--grid at support_damping=-1: \[support\] damping_x must"):
        rotor_map(case, [parse_rotor_grid("support_damping=-1,0", case)], RPMS)
    with pytest.raises(ParameterError, match="the rpm range must be rotor speeds > 0"):
        rotor_map(case, [parse_rotor_grid("support_damping=0,1", case)], [250.0, 200.0])
    assert {"blade_lag_damping", "support_damping", "rpm"} <= set(rotor_axes(case))


@pytest.mark.parametrize("settings, message", [
    ({"chunk_points": -1}, "chunk_points must be an integer >= 1"),
    ({"chunk_points": 0}, "chunk_points must be an integer >= 1"),
    ({"chunk_points": 2.5}, "chunk_points must be an integer >= 1"),
    ({"workers": 0}, "workers must be an integer >= 1"),
    ({"workers": -1}, "workers must be an integer >= 1"),
    ({"workers": 2.0}, "workers must be an integer >= 1"),
])
def test_a_bad_worker_or_chunk_count_is_one_line(case, settings, message):
    with pytest.raises(ParameterError, match=message):
        rotor_map(case, [parse_rotor_grid("support_damping=0,1", case)], RPMS, **settings)


def test_the_command_line_map(case, tmp_path):
    args = ["rotor", "--case", str(ISOTROPIC), "--rpm", "180:280:3",
            "--grid", "support_damping=10000,30000", "--grid", "blade_lag_damping=5000"]
    result = runner.invoke(app, [*args, "--json", "--out", str(tmp_path / "m.nc"),
                                 "--plot", str(tmp_path / "m.png")])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["kind"] == "rotor_map" and data["points"] == 2 and data["failed"] == 0
    assert data["dims"] == {"support_damping": 2, "blade_lag_damping": 1}
    assert data["rpm"] == [180.0, 230.0, 280.0]
    expected = map_point(_damped(case, 10000.0, 5000.0), [180.0, 230.0, 280.0])
    first = data["results"][0]
    assert first["grid"] == {"support_damping": 10000.0, "blade_lag_damping": 5000.0}
    assert first["max_real"] == expected.max_real and first["unstable"] is True
    assert set(first) == {"grid", "max_real", "peak_rpm", "name", "unstable", "slow_growth",
                          "band_count", "start_rpm", "stop_rpm", "method", "failed",
                          "message"}
    assert (tmp_path / "m.png").stat().st_size > 10_000
    with xr.open_dataset(tmp_path / "m.nc") as stored:
        assert stored["max_real"].values[0, 0] == expected.max_real
    text = runner.invoke(app, args)
    assert text.exit_code == 0 and "1 of 2 grid points unstable" in text.stdout


@pytest.mark.parametrize("extra, message", [
    (["--grid", "hub_damping=0,1"], "--grid hub_damping: not an axis of a rotor case"),
    (["--out", "x.nc"], "--out and --workers are for a stability map: give --grid"),
    (["--grid", "support_damping=0,1", "--out", "x.txt"], "--out must end in .nc"),
    (["--grid", "support_damping=0,1", "--workers", "0"], "--workers must be an integer"),
])
def test_the_command_line_refuses_bad_map_options_in_one_line(extra, message, tmp_path):
    result = runner.invoke(app, ["rotor", "--case", str(ISOTROPIC), "--rpm", "200:250:2",
                                 *extra])
    assert result.exit_code == 2
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_a_one_axis_map_shades_an_unstable_point_alone_over_its_own_stretch():
    """One unstable point between stable ones is shaded half way to each neighbour (a
    zero-width span showed nothing while the legend said 'unstable')."""
    import xarray as xr
    from matplotlib.figure import Figure

    from hingeless.plots.rotor_map import plot_rotor_map

    x = np.array([0.0, 1.0, 2.0, 4.0])
    ds = xr.Dataset({"max_real": (("support_damping",), np.array([-1.0, 0.5, -1.0, -2.0])),
                     "unstable": (("support_damping",), np.array([False, True, False, False]))},
                    coords={"support_damping": x}, attrs={"kind": "rotor_map"})
    ax = Figure().subplots()
    plot_rotor_map(ds, ax)
    spans = [p for p in ax.patches if p.get_label() == "unstable"]
    assert len(spans) == 1
    assert (spans[0].get_x(), spans[0].get_x() + spans[0].get_width()) == (0.5, 1.5)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["unstable"]


def test_the_speeds_in_words_are_the_texts_and_the_plots():
    """One phrase for a map's speeds, shared by the text and the plot's title: one speed or
    the first and last, in rpm or as Ω/Ω₀ for a nondimensional case."""
    from hingeless.plots.rotor_map import speed_span

    assert speed_span([380.0]) == "at 380 rpm"
    assert speed_span([300.0, 350.0, 400.0]) == "over 300 to 400 rpm"
    assert speed_span([1.0], "Ω/Ω₀") == "at Ω/Ω₀ = 1"
    assert speed_span([0.8, 1.0, 1.2], "Ω/Ω₀") == "over Ω/Ω₀ = 0.8 to 1.2"
