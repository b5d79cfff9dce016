"""Campbell diagram: the rotor-speed scaling, its exact nonrotating limit, tracking through a
crossing, the outputs (JSON, Dataset, plot) and the command line.

References: the nonrotating uniform cantilever (ω = β_j² √(EI/m R⁴) in bending, β_j the
roots of cos β cosh β = −1; ω = γ_j √(GJ/(m k_m²)) / R in torsion, γ_j = π(j − ½)), and
Wright, Smith, Thresher and Wang (1982), "Vibration modes of centrifugally stiffened beams",
J. Appl. Mech. 49, Table 1: the rotating uniform cantilever without hub radius, ν =
Ω √(m R⁴/EI), first mode ω̄ = ω √(m R⁴/EI) = 5.58500 at ν = 4 and 9.25684 at ν = 8.
"""

from __future__ import annotations

import json
import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from typer.testing import CliRunner  # noqa: E402

import hingeless  # noqa: E402
from hingeless.analyses.campbell_diagram import Campbell, scaled_case  # noqa: E402
from hingeless.interfaces.cli import app  # noqa: E402
from hingeless.errors import ParameterError  # noqa: E402
from hingeless.model.parameters import load_case  # noqa: E402
from hingeless.interfaces.plots import plot_campbell, plot_campbell_damping  # noqa: E402

from roots import assert_roots_close  # noqa: E402

BETA = (1.875104068711961, 4.694091132974175, 7.854757438237613)
runner = CliRunner()


def _by_label(result: Campbell, step: int, label: str) -> np.ndarray:
    """Frequencies of the roots labelled ``label`` at one step, ascending."""
    return np.sort([r["frequency"] for r in result.roots(step) if r["label"] == label])


# --------------------------------------------------------------------------- s = 0


@pytest.mark.parametrize("settings", [
    {},
    {"precone": 0.1, "trapeze_ratio": 3.0, "gyration_ratio": 0.5},  # no effect at rest
    {"lambda_flap": 0.03, "lambda_lag": 0.02, "kappa": 0.004, "gyration_radius": 0.04},
])
def test_nonrotating_blade_is_the_cantilever(settings):
    case = load_case("seed-eq15").replace(**settings)
    b = case.blade
    result = hingeless.campbell(case, [0.0])
    flap, lag = _by_label(result, 0, "flap"), _by_label(result, 0, "lag")
    torsion = _by_label(result, 0, "torsion")
    for j, beta in enumerate(BETA):
        assert flap[j] == pytest.approx(beta**2 * math.sqrt(b.lambda_flap), rel=1e-9)
        assert lag[j] == pytest.approx(beta**2 * math.sqrt(b.lambda_lag), rel=1e-9)
        gamma = math.pi * (j + 0.5)
        assert torsion[j] == pytest.approx(
            gamma * math.sqrt(b.kappa / b.gyration_radius**2), rel=1e-9)
    assert np.all(np.abs(result.real[0]) < 1e-12)  # no damping at rest


@pytest.mark.parametrize("theta", [None, 0.15])
def test_zero_speed_is_the_limit_of_small_speeds(theta):
    """s = 0 (the scaled equations) continues the rotating solutions as s → 0."""
    result = hingeless.campbell("seed-eq15", [0.0, 1e-3, 2e-3], theta=theta, modes=4)
    at_zero, small, smaller = result.eigenvalues[0], result.eigenvalues[2], result.eigenvalues[1]
    # the frequencies are even in s, the real parts odd: extrapolate both to s = 0
    assert np.max(np.abs(at_zero.imag - (4 * smaller.imag - small.imag) / 3)) < 1e-8
    assert np.max(np.abs(at_zero.imag - smaller.imag)) < 1e-5
    assert np.max(np.abs(2 * smaller.real - small.real)) < 1e-8


def test_rigid_blade_at_rest_has_its_root_springs():
    case = load_case("seed-eq15").replace(model="rigid", flap_frequency=1.15,
                                          lag_frequency=0.7)
    result = hingeless.campbell(case, [0.0, 1.0])
    assert _by_label(result, 0, "flap")[0] == pytest.approx(math.sqrt(1.15**2 - 1), rel=1e-12)
    assert _by_label(result, 0, "lag")[0] == pytest.approx(0.7, rel=1e-12)
    assert _by_label(result, 1, "flap")[0] == pytest.approx(1.15, rel=1e-12)
    assert _by_label(result, 1, "lag")[0] == pytest.approx(0.7, rel=1e-12)


# --------------------------------------------------------------------------- s > 0


@pytest.mark.parametrize("theta", [None, 0.2])
def test_nominal_speed_reproduces_frequencies(theta):
    case = load_case("seed-eq15").replace(modes=4, precone=0.05)
    result = hingeless.campbell(case, [0.5, 1.0], theta=theta)
    if theta is None:
        roots = hingeless.frequencies(case, vacuum=True)
    else:
        roots = hingeless.frequencies(case, theta)
    expected = [complex(r.real, r.imag) for r in roots]
    got = [complex(r["real"], r["frequency"]) for r in result.roots(1)]
    assert_roots_close(got, expected, rtol=0, atol=1e-12)  # paired by nearest


@pytest.mark.parametrize("speed, omega_bar", [(0.5, 5.58500), (1.0, 9.25684)])
def test_rotating_flap_frequency_follows_wright(speed, omega_bar):
    """Λ1 = 1/64 is ν = 8 at the nominal speed, so s = 0.5 is ν = 4; per rev of Ω₀ the
    frequency is s ω̄/ν = ω̄ √Λ1 = ω̄/8 at both."""
    result = hingeless.campbell("seed-eq15", [speed], lambda_flap=1 / 64, modes=10)
    frequency = result.frequency[0, result.branch("flap 1")]
    assert frequency == pytest.approx(omega_bar / 8, rel=1e-5)
    nu = speed * 8
    assert frequency / speed == pytest.approx(omega_bar / nu, rel=1e-5)  # per rev of Ω


def test_scaled_case_scales_the_stiffnesses_only():
    case = load_case("seed-fig2")
    scaled = scaled_case(case, 4.0)
    assert scaled.blade.lambda_flap == 4 * case.blade.lambda_flap
    assert scaled.blade.lambda_lag == 4 * case.blade.lambda_lag
    assert scaled.blade.kappa == 4 * case.blade.kappa
    assert scaled.replace(lambda_flap=case.blade.lambda_flap, lambda_lag=case.blade.lambda_lag,
                          kappa=case.blade.kappa) == case
    with pytest.raises(ParameterError):
        scaled_case(case, 0.0)


def test_tracking_keeps_labels_through_the_flap_lag_crossing():
    """seed-eq15 in vacuo: the first flap frequency rises through the first lag frequency
    near s = 1.07 (flap and lag uncoupled at θ = 0, no precone): sorting by frequency would
    swap them, the tracked branches keep their direction."""
    result = hingeless.campbell("seed-eq15")
    flap, lag = result.branch("flap 1"), result.branch("lag 1")
    f_flap, f_lag = result.frequency[:, flap], result.frequency[:, lag]
    assert f_flap[0] < f_lag[0] and f_flap[-1] > f_lag[-1]  # they do cross
    assert np.all(np.diff(f_flap) > 0)
    assert set(result.labels[:, flap]) == {"flap"} and set(result.labels[:, lag]) == {"lag"}
    assert result.confidence[:, [flap, lag]].min() > 0.9
    assert not result.low_confidence.any()
    # the nonrotating values start each branch
    assert f_flap[0] == pytest.approx(BETA[0]**2 * math.sqrt(0.0105), rel=1e-9)
    assert f_lag[0] == pytest.approx(BETA[0]**2 * math.sqrt(0.1), rel=1e-9)


def test_tracking_through_a_lag_torsion_crossing():
    """A soft torsion blade (κ = 0.0004, Λ2 = 0.2): torsion 1 starts below lag 1 at rest
    (1.2566 < 1.5724 per rev) and rises above it near s = 0.6 with the propeller and
    tension-torsion stiffening; each branch keeps its label and its nonrotating value."""
    result = hingeless.campbell("seed-eq15", np.linspace(0, 1.2, 25), kappa=0.0004,
                                lambda_lag=0.2, modes=4)
    lag, torsion = result.branch("lag 1"), result.branch("torsion 1")
    diff = result.frequency[:, torsion] - result.frequency[:, lag]
    assert diff[0] < 0 < diff[-1]
    assert set(result.labels[:, lag]) == {"lag"}
    assert set(result.labels[:, torsion]) == {"torsion"}
    assert result.confidence[:, [lag, torsion]].min() > 0.9
    assert result.frequency[0, torsion] == pytest.approx(
        math.pi / 2 * math.sqrt(0.0004) / 0.025, rel=1e-9)
    assert result.frequency[0, lag] == pytest.approx(BETA[0]**2 * math.sqrt(0.2), rel=1e-9)


def test_bad_speeds_are_errors():
    for speeds in ([-0.1, 1.0], [1.0, 0.5], [0.0, math.nan], [], [11.0]):
        with pytest.raises(ParameterError):
            hingeless.campbell("seed-eq15", speeds, modes=2)


# --------------------------------------------------------------------------- outputs


@pytest.fixture(scope="module")
def in_air():
    return hingeless.campbell("seed-eq15", np.linspace(0, 1.2, 7), theta=0.2, modes=2)


def test_dataset_writes_to_netcdf(in_air, tmp_path):
    import xarray as xr

    path = tmp_path / "campbell.nc"
    in_air.to_dataset().to_netcdf(path, engine="h5netcdf")
    back = xr.load_dataset(path, engine="h5netcdf")
    np.testing.assert_array_equal(back["frequency"].values, in_air.frequency)
    assert list(back["label"].values[2]) == list(in_air.labels[2])


def test_dataset_and_dict(in_air):
    ds = in_air.to_dataset()
    assert ds.sizes["speed"] == 7 and ds.sizes["mode"] == in_air.branches
    np.testing.assert_array_equal(ds["frequency"].values, in_air.frequency)
    np.testing.assert_array_equal(ds["damping_ratio"].values, in_air.damping_ratio)
    assert list(ds["mode_name"].values) == list(in_air.names)
    assert "rpm" not in ds.coords and "frequency_hz" not in ds
    assert ds.attrs["aero"] == 1 and ds.attrs["theta"] == 0.2
    record = json.loads(json.dumps(in_air.to_dict()))
    assert record["rpm"] is None and record["aero"] is True and record["theta"] == 0.2
    root = record["roots"][3][0]
    assert {"frequency", "frequency_hz", "label", "real", "damping_ratio", "branch",
            "confidence"} <= set(root)
    assert root["frequency_hz"] is None
    assert in_air.damping_ratio[1:, in_air.branch("flap 1")].min() > 0.05  # air damps flap


def test_plot_draws_the_result(in_air):
    ax = Figure().subplots()
    drawn = plot_campbell(in_air, ax)
    assert len(drawn["per_rev"]) == 6
    assert [t.get_text().strip() for t in drawn["per_rev_labels"]] == [
        f"{n}P" for n in range(1, 7)]
    for line, name in zip(drawn["branches"], drawn["names"]):
        j = in_air.branch(name)
        np.testing.assert_array_equal(line.get_ydata(), in_air.frequency[:, j])
        np.testing.assert_array_equal(line.get_xdata(), in_air.speed)
    np.testing.assert_array_equal(drawn["per_rev"][2].get_ydata(), [0.0, 3 * 1.2])
    assert ax.get_ylim() == (0.0, 6 * 1.2)
    lines = plot_campbell_damping(in_air, Figure().subplots())
    assert len(lines) == len(drawn["branches"])
    np.testing.assert_array_equal(lines[0].get_ydata(),
                                  in_air.damping_ratio[:, in_air.branch(drawn["names"][0])])


# --------------------------------------------------------------------------- CLI


def _run(*args):
    result = runner.invoke(app, ["campbell", *args])
    assert "Traceback" not in result.stdout + result.stderr
    return result


def test_cli_json_contract():
    result = _run("--set", "modes=2", "--speed", "0:1:3", "--json")
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["speed"] == [0.0, 0.5, 1.0] and data["rpm"] is None
    assert data["aero"] is False and data["model"]["case"] == "seed-eq15"
    assert len(data["roots"]) == 3
    for roots in data["roots"]:
        assert {r["branch"] for r in roots} <= set(data["branches"])
        for r in roots:
            assert r["label"] in ("flap", "lag", "torsion") and r["frequency_hz"] is None
    expected = hingeless.frequencies("seed-eq15", vacuum=True, modes=2)
    assert sorted(r["frequency"] for r in data["roots"][2]) == pytest.approx(
        sorted(r.frequency for r in expected), abs=1e-12)


def test_cli_theta_means_air_and_plot(tmp_path):
    path = tmp_path / "campbell.png"
    result = _run("--set", "modes=2", "--speed", "0:1.2:4", "--theta", "0.1",
                  "--plot", str(path))
    assert result.exit_code == 0, result.stderr
    assert "in air at θ = 0.1 rad" in result.stdout and "damping ratio" in result.stdout
    assert path.stat().st_size > 10_000
    result = _run("--set", "modes=2", "--speed", "1", "--aero", "--json")
    assert json.loads(result.stdout)["aero"] is True


@pytest.mark.parametrize("args, words", [
    (["--speed", "1:0:3"], ["--speed", "START"]),
    (["--speed", "0:1"], ["--speed"]),
    (["--speed", "-1"], ["--speed"]),
    (["--speed", "0:1:0"], ["COUNT"]),
    (["--theta", "0:0.2:3"], ["--theta", "one VALUE"]),
    (["--plot", "x.gif"], ["--plot", ".png"]),
    (["--max-frequency", "0"], ["--max-frequency"]),
    (["--set", "kappa=-1"], ["kappa"]),
])
def test_cli_errors(args, words):
    result = _run(*args)
    assert result.exit_code == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error:")
    for word in words:
        assert word in lines[0]


def test_dimensional_case_gives_rpm_and_hz():
    from pathlib import Path

    path = Path(__file__).parents[1] / "examples" / "seed-eq15-si.toml"
    case = load_case(str(path)).replace(modes=2)
    rotor = case.rotor
    result = hingeless.campbell(case, [0.0, 0.5, 1.0])
    record = result.to_dict()
    assert record["rpm"] == pytest.approx([0.0, 0.5 * rotor.rpm, rotor.rpm], rel=1e-15)
    assert rotor.rpm == pytest.approx(40.0 * 60 / (2 * math.pi))
    for roots in record["roots"]:
        for r in roots:
            assert r["frequency_hz"] == pytest.approx(r["frequency"] * 40.0 / (2 * math.pi),
                                                      rel=1e-14)
    ds = result.to_dataset()
    assert "frequency_hz" in ds and "rpm" in ds.coords
    # identical numbers to the nondimensional seed-eq15 case
    plain = hingeless.campbell("seed-eq15", [0.0, 0.5, 1.0], modes=2)
    np.testing.assert_allclose(result.frequency, plain.frequency, rtol=1e-5)
    cli = _run("--case", str(path), "--set", "modes=2", "--speed", "1", "--json")
    assert cli.exit_code == 0, cli.stderr
    data = json.loads(cli.stdout)
    assert data["rpm"] == pytest.approx([rotor.rpm])
    assert data["roots"][0][0]["frequency_hz"] == pytest.approx(
        data["roots"][0][0]["frequency"] * rotor.rotor_speed / (2 * math.pi))


def test_cli_plot_path_is_checked_before_computing(tmp_path, monkeypatch):
    """A --plot in a folder that does not exist is a one-line error, exit 2, before any
    rotor speed is solved."""
    from typer.testing import CliRunner

    import hingeless.interfaces.cli_campbell as cli_campbell
    from hingeless.interfaces.cli import app

    def refuse(*args, **kwargs):
        raise AssertionError("computed before checking the output path")

    monkeypatch.setattr(cli_campbell, "campbell", refuse)
    result = CliRunner().invoke(app, ["campbell", "--plot", str(tmp_path / "no" / "c.png")])
    assert result.exit_code == 2
    assert result.stderr.strip().startswith("hingeless: error: --plot")
    assert result.stderr.count("\n") == 1


FOOTNOTE = "? reached by a tracking step of confidence below"


def test_cli_footnote_only_when_a_value_is_marked(monkeypatch):
    """The footnote explaining ``?`` is printed when, and only when, some shown value (or
    crossing) carries the mark."""
    import dataclasses

    import hingeless.interfaces.cli_campbell as cli_campbell

    plain = _run("--set", "modes=2", "--speed", "0:1:3")
    assert plain.exit_code == 0, plain.stderr
    assert "?" not in plain.stdout and FOOTNOTE not in plain.stdout

    computed = cli_campbell.campbell

    def one_low_step(*args, **kwargs):
        result = computed(*args, **kwargs)
        confidence = result.confidence.copy()
        confidence[1, 0] = 0.1  # the first branch at the second speed
        return dataclasses.replace(result, confidence=confidence)

    monkeypatch.setattr(cli_campbell, "campbell", one_low_step)
    marked = _run("--set", "modes=2", "--speed", "0:1:3")
    assert marked.exit_code == 0, marked.stderr
    rows = [line for line in marked.stdout.splitlines() if line.strip().startswith("0.5000")]
    assert len(rows) == 1 and rows[0].split()[1].endswith("?")
    assert marked.stdout.count(FOOTNOTE) == 1


@pytest.mark.parametrize("speed, words", [
    ("1e-200", ["rotor speed ratio 1e-200 is too small", "overflows"]),
    ("0:1e-200:3", ["rotor speed ratio 5e-201 is too small"]),
    ("1e-05", ["rotor speed ratio 1e-05 is too small for this blade", "lambda_flap"]),
])
def test_cli_too_slow_a_speed_is_one_line(speed, words):
    """A speed whose 1/s² overflows printed a numpy RuntimeWarning and "stiffness factor
    must be ..."; one that scales Λ1 out of range named lambda_flap only. Both name the
    speed ratio now, on one line, exit 2."""
    result = _run("--set", "modes=2", "--speed", speed)
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: rotor speed ratio")
    for word in words:
        assert word in lines[0]
