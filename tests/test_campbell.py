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
from hingeless.plots import plot_campbell, plot_campbell_damping  # noqa: E402

from roots import assert_roots_close  # noqa: E402

BETA = (1.875104068711961, 4.694091132974175, 7.854757438237613)
runner = CliRunner()


def _by_label(result: Campbell, step: int, label: str) -> np.ndarray:
    """Frequencies of the roots labelled ``label`` at one step, ascending."""
    return np.sort([r["frequency"] for r in result.roots(step) if r["dominant"] == label])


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


# --------------------------------------------------------------------------- names


def _named(result: Campbell, speed: float) -> dict:
    """Branch name → root at the computed speed nearest ``speed``."""
    step = int(np.argmin(np.abs(result.speed - speed)))
    return {name: result.eigenvalues[step, j] for j, name in enumerate(result.names)
            if not np.isnan(result.eigenvalues[step, j].real)}


def _frequencies_names(case, theta=None, **settings) -> dict:
    """Name → root of ``frequencies`` at the nominal speed (in vacuo without ``theta``)."""
    if theta is None:
        roots = hingeless.frequencies(case, vacuum=True, **settings)
    else:
        roots = hingeless.frequencies(case, theta, **settings)
    return {r.name: complex(r.real, r.imag) for r in roots}


def _assert_same_roots(got: dict, expected: dict, tol: float):
    assert set(got) == set(expected)
    for name, value in expected.items():
        assert abs(got[name] - value) < tol, (name, got[name], value)


@pytest.mark.parametrize("speeds", [[0.5, 0.75, 1.0], np.linspace(0.0, 1.0, 5),
                                    np.linspace(0.0, 1.2, 25), [0.9, 1.1]])
def test_names_at_the_nominal_speed_are_those_of_frequencies(speeds):
    """Issue 18: in air (θ = 0) the 2.45/rev root, 94 % flap by energy, was "flap 2" with
    --speed 0.5:1:3 and "torsion 1" with 0:1:5 (the branches were named at the first
    speed). Named at s = 1 by the package's rule, every root has the name ``frequencies``
    gives it, whatever the range (s = 1 inside it, or only bracketed by it)."""
    expected = _frequencies_names("seed-eq15", 0.0)
    assert abs(expected["torsion 1"] - (-0.332926 + 2.450568j)) < 1e-5
    result = hingeless.campbell("seed-eq15", speeds, aero=True)
    if np.any(np.abs(result.speed - 1.0) < 1e-12):
        _assert_same_roots(_named(result, 1.0), expected, 1e-10)
    else:  # 0.9 and 1.1: the names bracket the nominal speed's, within its neighbours
        full = hingeless.campbell("seed-eq15", np.linspace(0.8, 1.2, 9), aero=True)
        for speed in (0.9, 1.1):
            _assert_same_roots(_named(result, speed), _named(full, speed), 1e-10)


@pytest.mark.parametrize("speeds, at", [([0.0, 0.3, 0.6], 0.6), ([1.5, 2.0], 1.5),
                                        ([0.25], 0.25)])
def test_names_do_not_depend_on_the_range(speeds, at):
    """A range without s = 1 is named at s = 1 too (the names carried over steps of at most
    0.05 to the range): the same names, on the same roots, as a range through s = 1."""
    full = hingeless.campbell("seed-eq15", np.linspace(0.0, 2.0, 41), theta=0.1, modes=4)
    part = hingeless.campbell("seed-eq15", speeds, theta=0.1, modes=4)
    assert part.speed.tolist() == list(speeds)  # the extra speeds are not shown
    _assert_same_roots(_named(part, at), _named(full, at), 1e-10)
    assert set(part.names) == set(full.names)


def test_dynamic_inflow_root_is_the_inflow_branch():
    """Issue 18: with inflow_dynamics=dynamic the inflow root (a real root, −0.206/rev at
    θ = 0) was named "flap 1", or "flap 7" of a 6-mode blade, shifting the flap modes. It
    is the ``inflow`` branch now, as in ``stability``, and flap 1..6 are the flap modes
    ``frequencies`` names (flap 1 at 1.0364/rev; both with the inflow rate in Greenberg's
    apparent mass, theory.md §8.4, which moved them from −0.204975 and 1.038527)."""
    settings = {"inflow_dynamics": "dynamic"}
    expected = _frequencies_names("seed-eq15", 0.0, **settings)
    assert abs(expected["inflow"] - (-0.205962)) < 1e-5
    assert abs(expected["flap 1"].imag - 1.036353) < 1e-5
    for speeds in ([0.5, 0.75, 1.0], np.linspace(0.0, 1.0, 5)):
        result = hingeless.campbell("seed-eq15", speeds, aero=True, **settings)
        assert sorted(n for n in result.names if n.startswith("flap")) == [
            f"flap {j}" for j in range(1, 7)]
        _assert_same_roots(_named(result, 1.0), expected, 1e-10)
        inflow = result.branch("inflow")
        rotating = result.speed > 0
        assert np.all(result.frequency[rotating, inflow] == 0.0)  # a real root
        assert np.all(result.real[rotating, inflow] < 0)
        assert np.all(np.isnan(result.real[~rotating, inflow]))  # no inflow at rest
        assert set(result.labels[rotating, inflow]) == {"inflow"}
        assert np.all(result.frequency[:, result.branch("flap 1")] > 0.3)


def test_bad_speeds_are_errors():
    for speeds in ([-0.1, 1.0], [1.0, 0.5], [0.0, math.nan], [], [11.0]):
        with pytest.raises(ParameterError):
            hingeless.campbell("seed-eq15", speeds, modes=2)


@pytest.mark.parametrize("arguments, words", [
    # Issue 18 item 6: these raised a bare TypeError or ValueError.
    ({"speeds": "fast"}, "speeds must be a number or a sequence of rotor speed ratios"),
    ({"speeds": [[0.0, 1.0], [1.1]]}, "speeds must be a number or a sequence"),
    ({"speeds": [0.5, None]}, "speeds must be a number or a sequence"),
    ({"speeds": [1.0, 0.5]}, "strictly increasing), got 1, 0.5"),
    ({"theta": "0.1"}, "theta must be a finite number (the collective pitch in rad), got '0.1'"),
    ({"theta": [0.1]}, "theta must be a finite number"),
    ({"theta": math.inf}, "theta must be a finite number"),
    ({"aero": "yes"}, "aero must be True, False or None, got 'yes'"),
    ({"lock_number": 8.0}, "lock_number=8.0 has no effect in vacuo"),
])
def test_bad_api_arguments_are_parameter_errors(arguments, words):
    with pytest.raises(ParameterError) as info:
        hingeless.campbell("seed-eq15", **{"modes": 2, **arguments})
    assert words in str(info.value) and "\n" not in str(info.value)


def test_one_speed_alone_is_start_equal_stop():
    # --speed 1:1:1 is the one speed 1 (START = STOP: nothing is ignored), as --speed 1.
    one = _run("--set", "modes=2", "--speed", "1:1:1", "--json")
    alone = _run("--set", "modes=2", "--speed", "1", "--json")
    assert one.exit_code == 0 and json.loads(one.stdout) == json.loads(alone.stdout)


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
    assert list(back["dominant"].values[2]) == list(in_air.labels[2])


def test_dataset_and_dict(in_air):
    ds = in_air.to_dataset()
    assert ds.sizes["speed"] == 7 and ds.sizes["mode"] == in_air.branches
    np.testing.assert_array_equal(ds["frequency"].values, in_air.frequency)
    np.testing.assert_array_equal(ds["damping_ratio"].values, in_air.damping_ratio)
    assert list(ds["name"].values) == list(in_air.names)
    assert "rpm" not in ds.coords and "frequency_hz" not in ds
    assert ds.attrs["aero"] == 1 and ds.attrs["theta"] == 0.2
    record = json.loads(json.dumps(in_air.to_dict()))
    assert record["rpm"] is None and record["aero"] is True and record["theta"] == 0.2
    root = record["roots"][3][0]
    assert {"frequency", "frequency_hz", "dominant", "real", "damping_ratio", "name",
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
        assert {r["name"] for r in roots} <= set(data["names"])
        for r in roots:
            assert r["dominant"] in ("flap", "lag", "torsion") and r["frequency_hz"] is None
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
    # issue 18 item 6: COUNT 1 was START alone, STOP ignored silently
    (["--speed", "0:1.2:1"], ["--speed START:STOP:1", "ignore STOP 1.2", "--speed VALUE"]),
    # in vacuo (no --aero, no --theta) a Lock number has no effect
    (["--set", "lock_number=8"], ["--set lock_number has no effect in vacuo", "--aero"]),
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


# --------------------------------------------------------------------------- exports

SI_CASE = __import__("pathlib").Path(__file__).parents[1] / "examples" / "seed-eq15-si.toml"


def test_cli_hz_table_and_exports(tmp_path):
    """An SI case (40 rad/s, 381.972 rpm) gets a table in Hz (frequency × 40/2π) beside
    the per-rev one, and --csv/--out write every root: the CSV rows and the NetCDF file
    carry the numbers of the Python result."""
    import csv as csvlib

    import xarray as xr

    csv_path, nc_path = tmp_path / "c.csv", tmp_path / "c.nc"
    result = _run("--case", str(SI_CASE), "--set", "modes=2", "--speed", "0:1:3",
                  "--csv", str(csv_path), "--out", str(nc_path))
    assert result.exit_code == 0, result.stderr
    text = result.stdout
    assert "frequency [Hz] (1/rev of Ω0 = 6.3662 Hz)" in text
    assert f"wrote {csv_path}" in text and f"wrote {nc_path}" in text
    expected = hingeless.campbell(load_case(str(SI_CASE)), [0.0, 0.5, 1.0], modes=2)
    lines = text.splitlines()
    hz_table = lines[lines.index("frequency [Hz] (1/rev of Ω0 = 6.3662 Hz)") + 1:]
    header = hz_table[0].split()
    nominal = next(line for line in hz_table if line.strip().startswith("1.0000")).split()
    lag = expected.branch("lag 1")
    # column of lag 1 (the header is Ω/Ω0, rpm, then the names of two words each)
    names = [" ".join(header[2 + 2 * i: 4 + 2 * i]) for i in range((len(header) - 2) // 2)]
    hz = float(nominal[2 + names.index("lag 1")])
    assert hz == pytest.approx(expected.frequency[2, lag] * 40.0 / (2 * math.pi), abs=5e-4)
    assert float(nominal[1]) == pytest.approx(381.972, abs=0.05)

    with csv_path.open(newline="") as handle:
        rows = list(csvlib.DictReader(handle))
    assert list(rows[0]) == list(Campbell.CSV_COLUMNS)
    assert len(rows) == int(np.sum(~np.isnan(expected.real)))
    for row in rows:
        k = [0.0, 0.5, 1.0].index(float(row["speed"]))
        j = expected.branch(row["name"])
        assert float(row["frequency"]) == pytest.approx(expected.frequency[k, j], rel=1e-11)
        assert float(row["frequency_hz"]) == pytest.approx(
            float(row["frequency"]) * 40.0 / (2 * math.pi), rel=1e-11)
        assert float(row["rpm"]) == pytest.approx(float(row["speed"]) * 381.9718634, rel=1e-9)
        assert row["label"] == row["name"].split()[0]
        assert row["dominant"] == expected.labels[k, j]
        shares = [float(row[f"fractions_{d}"]) for d in ("lag", "flap", "torsion")]
        assert sum(shares) == pytest.approx(1.0, abs=1e-12)

    back = xr.load_dataset(nc_path)
    np.testing.assert_allclose(back["frequency_hz"].values, expected.frequency_hz, rtol=1e-12)
    assert list(back["name"].values) == list(expected.names)


def test_csv_without_rotor_has_no_dimensional_columns(tmp_path):
    path = tmp_path / "c.csv"
    hingeless.campbell("seed-eq15", [0.0, 1.0], modes=2).to_csv(path)
    header = path.read_text().splitlines()[0].split(",")
    assert "rpm" not in header and "frequency_hz" not in header
    assert header[:3] == ["speed", "name", "label"]


@pytest.mark.parametrize("args, words", [
    (["--csv", "{tmp}/no/c.csv"], ["--csv", "does not exist"]),
    (["--out", "{tmp}/no/c.nc"], ["--out", "does not exist"]),
    (["--out", "{tmp}"], ["--out", "is a directory"]),
    (["--csv", "{tmp}/a.csv", "--out", "{tmp}/a.csv"], ["--out", "--csv", "same file"]),
])
def test_cli_export_paths_are_checked_before_computing(tmp_path, monkeypatch, args, words):
    import hingeless.interfaces.cli_campbell as cli_campbell

    def refuse(*args, **kwargs):
        raise AssertionError("computed before checking the output paths")

    monkeypatch.setattr(cli_campbell, "campbell", refuse)
    result = _run(*[a.format(tmp=tmp_path) for a in args])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error:")
    for word in words:
        assert word in lines[0]


def test_branches_born_on_both_sides_of_the_nominal_speed():
    """A root born below s = 1 and one born above it under the same name ("flap 1 (2nd
    real)") are one branch when they never share a speed, and numbered apart when they
    do; a new real root is named after the nearest real root of a named branch."""
    from hingeless.analyses.campbell_diagram import _born_name, _unique

    index = np.array([[0, 1, -1], [0, -1, -1], [0, -1, 2]])  # speeds × branches
    groups = _unique(["flap 1", "flap 1 (2nd real)", "flap 1 (2nd real)"], index)
    assert groups == [("flap 1", [0]), ("flap 1 (2nd real)", [1, 2])]
    index[0, 2] = 2  # both at the first speed
    assert [name for name, _ in _unique(["a", "b", "b"], index)] == ["a", "b", "b (2)"]
    values = np.array([-0.5 + 0j, 0.2 + 1.1j, -0.9 + 0j])
    fractions = np.array([[0, 1, 0], [1, 0, 0], [0.1, 0.8, 0.1]])
    assert _born_name(values, 2, fractions, [0, 1], ["flap 1", "lag 1"]) == \
        "flap 1 (2nd real)"
    assert _born_name(values, 2, fractions, [-1, 1], ["flap 1", "lag 1"]) == \
        "flap (new root)"


def test_an_unstable_branch_is_tabled_and_drawn_whatever_its_frequency():
    # The --max-frequency filter leaves out high branches, never an instability: a branch
    # above the axis that grows, and a real root that grows (a divergence), are kept; the
    # same stable ones are left out.
    from types import SimpleNamespace

    from hingeless.plots.campbell import _campbell_branches

    frequency = np.array([[0.5, 9.0, 9.5, 0.0, 0.0],
                          [0.6, 9.1, 9.6, 0.0, 0.0]])
    real = np.array([[-0.1, -0.2, -0.2, -0.3, -0.3],
                     [-0.1, 0.01, -0.2, 0.02, -0.3]])
    result = SimpleNamespace(real=real, frequency=frequency, branches=5)
    assert _campbell_branches(result, 6.0) == [0, 1, 3]
    assert _campbell_branches(result, 10.0) == [0, 1, 2, 3]
    stable = SimpleNamespace(real=np.minimum(real, -0.05), frequency=frequency, branches=5)
    assert _campbell_branches(stable, 6.0) == [0]
