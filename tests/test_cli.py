"""The command line: JSON contracts, a verification value, and one-line errors with status 2."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from hingeless.analyses.analysis import stability_sweep
from hingeless.interfaces.cli import app, parse_theta, parse_theta_range
from hingeless.errors import ParameterError

runner = CliRunner()

FEW_MODES = ["--set", "modes=2"]  # keeps the contract tests fast


def run(*args: str):
    result = runner.invoke(app, list(args))
    assert "Traceback" not in result.stdout + result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception
    )
    return result


def run_json(*args: str):
    result = run(*args, "--json")
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""
    return json.loads(result.stdout)


def assert_error(result, *words: str) -> None:
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hingeless: error: ")
    for word in words:
        assert word in lines[0], lines[0]


def is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def check_root(root: dict) -> None:
    for key in ("real", "frequency", "damping_ratio"):
        assert is_number(root[key]), key
    assert root["label"] in ("flap", "lag", "torsion")
    assert root["frequency"] >= 0.0
    assert "imag" not in root  # one name per quantity: Im s is "frequency"


# --------------------------------------------------------------------------- --theta


@pytest.mark.parametrize(
    ("text", "expected", "is_range"),
    [
        ("0.195", [0.195], False),
        ("-0.1", [-0.1], False),
        ("0:0.2:3", [0.0, 0.1, 0.2], True),
        ("0.1:0.1:1", [0.1], True),
        (" 0 : 0.2 : 2 ", [0.0, 0.2], True),
    ],
)
def test_parse_theta(text, expected, is_range):
    thetas, ranged = parse_theta(text)
    assert thetas == pytest.approx(expected)
    assert ranged is is_range


def test_theta_count_one_with_another_stop_is_refused():
    # START:STOP:1 gave [START] and silently ignored STOP (issue 18, as --speed)
    with pytest.raises(ParameterError,
                       match=r"START:STOP:1 is START alone and would ignore STOP 0\.3"):
        parse_theta("0.1:0.3:1")
    result = runner.invoke(app, ["stability", "--theta", "0.1:0.3:1"])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        "hingeless: error: --theta START:STOP:1 is START alone and would ignore STOP 0.3: give "
        "--theta VALUE for one pitch, or COUNT >= 2 (in '0.1:0.3:1')"]


@pytest.mark.parametrize(
    "text", ["abc", "", "nan", "inf", "0:1", "0:1:0", "0:1:-2", "0:1:2.5", "0:1:x", "a:1:3",
             "0:1:2:3", "0:nan:3"]
)
def test_parse_theta_rejects(text):
    with pytest.raises(ParameterError, match="--theta"):
        parse_theta(text)


def test_parse_theta_range():
    assert parse_theta_range("0:0.6") == (0.0, 0.6)
    assert parse_theta_range("0.1:0.4:41") == (0.1, 0.4)
    for text in ("0.3", "0.3:0.1", "0:0", "x:1", "0:1:2:3"):
        with pytest.raises(ParameterError, match="--theta"):
            parse_theta_range(text)


# --------------------------------------------------------------------------- contracts


def test_frequencies_json_single_theta():
    data = run_json("frequencies", *FEW_MODES)
    assert set(data) >= {"theta", "roots"}
    assert data["theta"] == 0.0
    assert len(data["roots"]) >= 3 * 2
    for root in data["roots"]:
        check_root(root)
    frequencies = [root["frequency"] for root in data["roots"]]
    assert frequencies == sorted(frequencies)


def test_frequencies_json_several_thetas():
    data = run_json("frequencies", *FEW_MODES, "--theta", "0:0.2:3")
    assert data["theta"] == pytest.approx([0.0, 0.1, 0.2])
    assert len(data["roots"]) == 3
    for roots in data["roots"]:
        frequencies = [root["frequency"] for root in roots]
        assert frequencies == sorted(frequencies)
        for root in roots:
            check_root(root)


def test_frequencies_in_vacuo_match_wright_1982():
    # Wright et al. (1982): first rotating flap frequency 11.20233 / nu at nu = 10, i.e.
    # 1.120233/rev for Λ = 0.01; the lag frequency of the same uniform blade is
    # sqrt(ω_flap² - 1). Galerkin with cantilever modes converges from above; 6 modes are
    # 1.3e-4 high, 12 modes 6e-6, so the check uses 12.
    data = run_json("frequencies", "--vacuum", "--theta", "0", "--set", "lambda_flap=0.01",
                    "--set", "lambda_lag=0.01", "--set", "modes=12")
    roots = data["roots"]
    flap = next(r for r in roots if r["label"] == "flap")
    lag = next(r for r in roots if r["label"] == "lag")
    assert flap["frequency"] == pytest.approx(1.120233, abs=1e-4)
    assert lag["frequency"] == pytest.approx(math.sqrt(1.120233**2 - 1.0), abs=1e-4)
    for root in roots:
        assert abs(root["real"]) < 1e-9  # no damping in vacuo


def test_stability_json():
    data = run_json("stability", *FEW_MODES, "--theta", "0:0.2:2")
    assert data["theta"] == pytest.approx([0.0, 0.2])
    assert len(data["roots"]) == 2
    for roots in data["roots"]:
        assert len(roots) >= 3 * 2
        for root in roots:
            check_root(root)
        reals = [root["real"] for root in roots]
        assert reals == sorted(reals, reverse=True)  # least damped first


def test_stability_json_single_theta_is_still_a_list():
    data = run_json("stability", *FEW_MODES, "--theta", "0.195")
    assert data["theta"] == [0.195]
    assert len(data["roots"]) == 1


def test_equilibrium_json():
    data = run_json("equilibrium", *FEW_MODES, "--theta", "0:0.2:3")
    tips = ("tip_flap", "tip_lag", "tip_twist")
    assert set(data) >= {"theta", *tips, "induced_inflow", "residual", "iterations"}
    n = 3
    assert data["theta"] == pytest.approx([0.0, 0.1, 0.2])
    for key in (*tips, "induced_inflow", "residual", "iterations"):
        assert len(data[key]) == n, key
    for key in tips:
        assert all(is_number(value) for value in data[key])
    assert all(isinstance(i, int) for i in data["iterations"])
    assert all(r < 1e-8 for r in data["residual"])
    assert data["tip_flap"][2] > data["tip_flap"][1] > 0.0  # pitch up, blade flaps up
    assert data["induced_inflow"][2] > data["induced_inflow"][1] > 0.0


def test_equilibrium_rigid_model():
    data = run_json("equilibrium", "--model", "rigid", "--theta", "0.2")
    assert data["tip_twist"][0] == 0.0
    assert data["tip_flap"][0] > 0.0


def test_flutter_json_default_case():
    # docs/validation.md §3: seed-eq15 with the defaults (Greenberg, R̄ = 1, N = 6) has no
    # crossing in 0-0.6 rad and no root unstable at θ = 0.
    data = run_json("flutter")
    data.pop("model")
    assert data == {"theta_crit": None, "label": None, "frequency": None, "range": [0.0, 0.6],
                    "name": None, "excluded": [], "filters": {"band": None, "min_growth": 0.0}}
    # The same, not through critical_pitch's root tracking: a direct sweep of the library
    # is stable at every point (least stable: a lag root, σ between -6.7e-4 and -8.5e-3).
    sweep = stability_sweep("seed-eq15", np.linspace(0.0, 0.6, 13))
    assert max(st.least_stable.real for st in sweep) < -5e-4


def test_flutter_json_finds_a_crossing():
    # Precone destabilizes the coupled flap-lag motion at small pitch.
    data = run_json("flutter", *FEW_MODES, "--set", "precone=0.1", "--theta", "0:0.3")
    assert 0.0 < data["theta_crit"] < 0.3
    assert data["label"] in ("flap", "lag", "torsion")
    assert data["frequency"] > 0.0
    assert "range" not in data


# --------------------------------------------------------------------------- text output


def test_text_output_has_header_and_table():
    result = run("stability", *FEW_MODES, "--theta", "0.195")
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[0].startswith("case seed-eq15:")
    for symbol in ("Λ1=0.0105", "Λ2=0.1", "κ=0.001", "β_pc=0", "R̄=1", "γ=5", "N=2",
                   "aero=greenberg", "model=elastic"):
        assert symbol in lines[0]
    assert any("damping_ratio" in line for line in lines)
    assert "\x1b[" not in result.stdout  # no colour codes


def test_text_equilibrium_and_flutter():
    result = run("equilibrium", *FEW_MODES, "--theta", "0.195")
    assert result.exit_code == 0 and "tip_flap [R]" in result.stdout
    result = run("flutter", *FEW_MODES, "--theta", "0:0.2")
    assert result.exit_code == 0
    last = result.stdout.splitlines()[1]
    assert last.startswith("theta_crit = ") or last == "no instability in 0 to 0.2 rad"


def test_text_flutter_reports_a_blade_unstable_at_the_start_first():
    # Greenberg, precone 0.05, lambda_lag 0.05: the fundamental lag mode (0.885/rev) is
    # unstable from theta = 0. That is the critical pitch: the start of the range.
    result = run("flutter", "--set", "precone=0.05", "--set", "lambda_lag=0.05")
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[1].startswith("unstable at the start of the range: theta_crit = 0 rad")
    assert lines[2].lstrip().startswith("lag 1 at 0.8849/rev, real part +")
    assert not any("no instability" in line for line in lines)
    data = run_json("flutter", "--set", "precone=0.05", "--set", "lambda_lag=0.05")
    assert data["theta_crit"] == 0.0 and "range" not in data
    assert data["label"] == "lag" and data["name"] == "lag 1"
    assert [r["name"] for r in data["unstable_at_start"]] == ["lag 1"]
    assert data["unstable_at_start"][0]["real"] > 0
    assert data["filters"] == {"band": None, "min_growth": 0.0} and data["excluded"] == []


def test_flutter_band_and_min_growth_filters_report_what_they_exclude():
    args = ["flutter", "--set", "precone=0.05", "--set", "lambda_lag=0.05"]
    data = run_json(*args, "--band", "2:10")
    assert data["theta_crit"] is None and data["range"] == [0.0, 0.6]
    assert data["filters"]["band"] == [2.0, 10.0]
    assert [(r["name"], r["theta"]) for r in data["excluded"]] == [("lag 1", 0.0)]
    text = run(*args, "--band", "2:10").stdout
    assert "excluded by the filters: 1 unstable root" in text
    grown = run_json(*args, "--min-growth", "1e-3")
    assert grown["theta_crit"] > 0.0 and grown["name"] == "lag 1"
    assert grown["excluded"][0]["theta"] == 0.0  # the weak start is still reported
    bad = run(*args, "--band", "5:1")
    assert bad.exit_code == 2 and "--band" in bad.stderr


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("command", ["frequencies", "equilibrium", "stability", "flutter"])
def test_negative_stiffness_is_one_line_error(command):
    assert_error(run(command, "--set", "lambda_flap=-1"), "lambda_flap")


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--set", "modes=41"], ["modes"]),
        (["--set", "modes=0"], ["modes"]),
        (["--set", "lambda_flap=nan"], ["lambda_flap"]),
        (["--set", "no_such_key=1"], ["no_such_key"]),
        (["--set", "lamda_flap=1"], ["lambda_flap"]),  # suggests the right name
        (["--set", "kappa"], ["--set"]),
        (["--set", "aero=potential"], ["aero"]),
        (["--theta", "abc"], ["--theta", "START:STOP:COUNT"]),
        (["--theta", "0:1"], ["--theta"]),
        (["--theta", "0:1:0"], ["--theta", "COUNT"]),
        (["--case", "no-such-case"], ["no-such-case"]),
    ],
)
def test_bad_input_is_one_line_error(args, words):
    assert_error(run("frequencies", *args), *words)


def test_bad_flutter_range():
    assert_error(run("flutter", "--theta", "0.3"), "--theta")
    assert_error(run("flutter", "--theta", "0.3:0.1"), "--theta")


@pytest.mark.parametrize("theta, shown, steps", [
    ("-1e308:1e308", "-1e+308:1e+308", "inf"), ("0:1e9", "0:1e+09", "1e+11"),
    ("0:200", "0:200", "2e+04")])
def test_too_wide_a_flutter_range_is_one_line(theta, shown, steps):
    """A search range too wide for the scan grid (-1e308:1e308 overflowed into a traceback,
    0:1e9 ran out of memory) is refused before the scan, naming the range and the limit."""
    assert_error(run("flutter", *FEW_MODES, "--theta", theta), f"theta range {shown} rad",
                 "too wide", f"{steps} scan steps", "at most 10000", "100 rad")


def test_malformed_case_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("kappa = [\n")
    assert_error(run("stability", "--case", str(path)), "broken.toml", "TOML")
    path.write_text("kappa = 0.002\nwingspan = 3\n")
    assert_error(run("stability", "--case", str(path)), "wingspan")
    assert_error(run("stability", "--case", str(tmp_path / "missing.toml")), "missing.toml")


def test_case_file(tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text('name = "soft blade"\nbase = "seed-fig2"\nmodes = 2\n')
    result = run("frequencies", "--case", str(path))
    assert result.exit_code == 0
    assert result.stdout.startswith("case soft blade:")
    assert "κ=0.0018" in result.stdout and "β_pc=0.05" in result.stdout


def test_usage_errors_exit_2():
    for args in (["frequencies", "--bogus"], ["stability", "--model", "wood"], ["nonsense"]):
        result = run(*args)
        assert result.exit_code == 2


def test_console_entry_point_in_a_subprocess():
    command = [sys.executable, "-m", "hingeless.interfaces.cli"]
    done = subprocess.run(command + ["equilibrium", "--set", "kappa=-1", "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stdout == ""
    assert done.stderr.startswith("hingeless: error: kappa") and done.stderr.count("\n") == 1
    done = subprocess.run(command + ["equilibrium", "--set", "modes=1", "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["theta"] == [0.0]


@pytest.mark.parametrize("command", ["frequencies", "equilibrium", "stability", "flutter"])
def test_json_records_the_model_choices(command):
    data = run_json(command, "--set", "modes=2", "--set", "coupling=0.5",
                    "--set", "aero=quasi-steady")
    assert data["model"]["coupling_model"] == "axes"
    assert data["model"]["aero"] == "quasi-steady"
    assert data["model"]["coupling"] == 0.5
    rigid = run_json(command, "--model", "rigid", "--set", "modes=2")
    assert rigid["model"]["coupling_model"] == "compliance"


@pytest.mark.parametrize("command, theta", [
    (["stability"], "1e308"), (["equilibrium"], "-1e9"), (["frequencies"], "0:1e308:3"),
    (["campbell", "--speed", "1"], "1e9"), (["flutter"], "1000000000:1000000001"),
    (["simulate"], "1e9")])
def test_too_far_a_pitch_is_one_line(command, theta):
    """A pitch the continuation from θ = 0 cannot reach in 10 000 steps (1e308 overflowed
    into a traceback, 1e9 ran out of memory building the path): one line naming θ."""
    assert_error(run(*command, *FEW_MODES, "--theta", theta), "is too far for the"
                 " continuation from theta = 0", "more than 10000 steps", "500 rad")


def test_continuation_path_refuses_too_far_a_pitch():
    from hingeless.analyses.equilibrium import MAX_CONTINUATION_STEPS, continuation_path
    from hingeless.errors import ParameterError

    path, indices = continuation_path([MAX_CONTINUATION_STEPS * 0.05])
    assert len(path) == MAX_CONTINUATION_STEPS + 1 and indices == [MAX_CONTINUATION_STEPS]
    for targets in ([1e308], [float("nan")], [300.0, -300.0]):
        with pytest.raises(ParameterError, match="too far for the continuation"):
            continuation_path(targets)


# A sweep over θ that ends part-way (seed-eq15 without structural coupling has no
# equilibrium beyond θ ≈ 0.488, validation.md): what it reached is printed, then the error.
FOLD = ["--theta", "0:0.6:13", "--set", "coupling=0", "--set", "coupling_model=axes",
        "--set", "modes=4"]


@pytest.mark.parametrize("command", ["stability", "frequencies", "equilibrium"])
def test_a_sweep_that_stops_prints_what_it_reached_then_the_error(command):
    result = run(command, *FOLD)
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith("hingeless: error: equilibrium did not converge at theta = 0.48")
    for theta in ("0.45", "0.4"):  # the last pitches reached are in the tables
        assert theta in result.stdout
    data = run(command, *FOLD, "--json")
    assert data.exit_code == 2
    record = json.loads(data.stdout)
    assert record["theta"] == pytest.approx(np.linspace(0.0, 0.45, 10))
    assert record["stopped"]["theta"] == pytest.approx(0.488, abs=1e-3)
    assert "did not converge" in record["stopped"]["message"]


def test_the_reached_records_are_the_sweeps_own():
    """The library's error carries the results at the requested pitches reached, named,
    equal to a sweep that stops short of the failure."""
    thetas = np.linspace(0.0, 0.6, 13)
    settings = dict(modes=4, coupling=0.0, coupling_model="axes")
    with pytest.raises(h.ConvergenceError) as info:
        stability_sweep("seed-eq15", thetas, **settings)
    reached = info.value.reached
    assert len(reached) == 13 and reached[9] is not None and reached[10] is None
    short = stability_sweep("seed-eq15", thetas[:10], **settings)
    for a, b in zip(reached[:10], short):
        assert a.theta == b.theta
        assert np.allclose(a.eigenvalues, b.eigenvalues, rtol=1e-9, atol=0.0)
        assert [r.name for r in a.roots] == [r.name for r in b.roots]


# --------------------------------------------------------------------------- issue 18


def test_vacuum_with_a_lock_number_is_refused():
    # --vacuum beat --set lock_number=8 silently: the result was in vacuo.
    assert_error(run("frequencies", *FEW_MODES, "--vacuum", "--set", "lock_number=8"),
                 "--vacuum (no aerodynamics, Lock number 0) conflicts with",
                 "--set lock_number=8")
    with pytest.raises(ParameterError, match="vacuum=True .* conflicts with lock_number=8"):
        h.resolve_case("seed-eq15", vacuum=True, lock_number=8.0)
    # Lock number 0 agrees with --vacuum; a case file's Lock number is what --vacuum removes.
    both = run_json("frequencies", *FEW_MODES, "--vacuum", "--set", "lock_number=0")
    alone = run_json("frequencies", *FEW_MODES, "--vacuum")
    assert both == alone
    assert h.resolve_case("seed-eq15", vacuum=True).blade.lock_number == 0.0
    with pytest.raises(ParameterError, match="vacuum must be True or False, got 'no'"):
        h.resolve_case("seed-eq15", vacuum="no")  # a truthy string meant in vacuo


@pytest.mark.parametrize("settings, words", [
    (["lag_frequency=0.7", "lambda_lag=0.3"],
     ["--set lambda_lag has no effect with model = 'rigid' and lag_frequency = 0.7",
      "lag_frequency=none"]),
    (["flap_frequency=1.1", "lambda_flap=0.05"],
     ["--set lambda_flap has no effect", "flap_frequency = 1.1"]),
    (["kappa=0.01"], ["--set kappa has no effect with model = 'rigid'", "no torsion"]),
])
def test_rigid_model_refuses_the_stiffness_it_ignores(settings, words):
    args = [item for setting in settings for item in ("--set", setting)]
    assert_error(run("frequencies", "--model", "rigid", *args), *words)
    with pytest.raises(ParameterError, match=words[0].removeprefix("--set ")):
        h.frequencies("seed-eq15", model="rigid", **{
            k: float(v) for k, v in (s.split("=") for s in settings)})


def test_rigid_model_takes_lambda_lag_when_it_derives_the_lag_frequency():
    # Without lag_frequency the rigid blade's lag frequency is the elastic blade's first
    # rotating lag frequency in vacuo at θ = 0 (the definition of the equivalent blade), so
    # lambda_lag is used: the two models' lag 1 agree there.
    rigid = run_json("frequencies", "--model", "rigid", "--vacuum", "--set", "lambda_lag=0.3")
    elastic = run_json("frequencies", "--vacuum", "--set", "lambda_lag=0.3",
                       "--set", "torsion=rigid")

    def lag(data):
        return next(r["frequency"] for r in data["roots"] if r["name"] == "lag 1")

    assert lag(rigid) == pytest.approx(lag(elastic), rel=1e-9)
    assert lag(rigid) > 1.9  # Λ2 = 0.3: far from the default's 1.19/rev


def test_flutter_headline_says_unstable_roots_were_excluded():
    # seed-fig2's lag 1 is unstable from θ ≈ 0.009 rad (1.18/rev); a band above it finds
    # no counted instability, and the headline must not read as a stable blade.
    args = ["flutter", "--case", "seed-fig2", *FEW_MODES]
    text = run(*args, "--band", "2:10").stdout.splitlines()
    assert text[1] == ("no instability among the counted roots in 0 to 0.6 rad, but 1 "
                       "unstable root was excluded by the filters (listed below)")
    assert text[3] == "excluded by the filters: 1 unstable root:"
    assert text[4].startswith("  lag 1 at 1.18")
    # with a critical pitch found, the headline also says what the filter left out
    grown = run(*args, "--min-growth", "1e-3").stdout.splitlines()[1]
    assert grown.startswith("theta_crit = ") and grown.endswith(
        "; 1 unstable root excluded by the filters (listed below)")
    # unfiltered, nothing is excluded and the headline is as before
    assert "excluded" not in run(*args).stdout


def test_implausible_stiffness_warns_and_names_the_unit_mistake():
    # Λ1 = 10500 is the seed's 0.0105 × 1e6 (EI in N·mm²): flap 1 at ≈ 360/rev. The rotating
    # cantilever's flap 1 at so stiff a blade is √(β₁⁴ Λ1 + K) with β₁ = 1.8751 (the
    # centrifugal K ≈ 1.19 is negligible beside 1.3e5): 360.28/rev.
    result = run("frequencies", *FEW_MODES, "--set", "lambda_flap=10500", "--json")
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 2 and all(line.startswith("hingeless: warning: ") for line in lines)
    assert data["warnings"] == [line.removeprefix("hingeless: warning: ") for line in lines]
    assert data["warnings"][0] == (
        "lambda_flap (Λ1) = 10500 is 2.1e5 times the largest of real blades (0.005–0.05): is "
        "it a dimensional stiffness [N·m²] instead of EI/(m Ω² R⁴)?")
    shown = float(data["warnings"][1].split(" is ")[1].split("/rev")[0])
    assert shown == pytest.approx(math.sqrt(1.8751040687**4 * 10500 + 1.19), rel=2e-4)
    # it is the in-vacuo, torsionally rigid blade's flap 1 at θ = 0, to the text's 4 digits
    bare = run("frequencies", *FEW_MODES, "--set", "lambda_flap=10500", "--vacuum", "--set",
               "torsion=rigid", "--json")
    flap = next(r["frequency"] for r in json.loads(bare.stdout)["roots"] if r["name"] == "flap 1")
    assert shown == pytest.approx(flap, rel=2e-4)
    # a plausible blade has neither the lines nor the key
    plain = run("frequencies", *FEW_MODES, "--json")
    assert plain.stderr == "" and "warnings" not in json.loads(plain.stdout)


@pytest.mark.parametrize("args", [
    ["sweep", "--grid", "foo=1,2"], ["sweep", "--grid", "lambda_lag=0.1,0.2", "--workers", "0"],
    ["frequencies", "--mode-shape", "lag 9", "--plot-shape", "s.png"],
    ["simulate", "--disturb", "foo=1"]])
def test_a_bad_option_after_the_case_is_its_error_alone(args):
    # The case's plausibility warnings are said once every option is checked: an option
    # checked after the case is resolved is one line, without them before it.
    result = run(*args, "--set", "lambda_flap=10500")
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: "), lines


def test_the_warnings_come_before_a_solve_that_fails_and_before_the_output(monkeypatch):
    # A solve that fails is told with the warnings that may explain it.
    import hingeless.interfaces.cli_stability as cli_stability
    from hingeless.errors import ConvergenceError

    ran = run("frequencies", *FEW_MODES, "--set", "lambda_flap=10500")
    assert ran.exit_code == 0 and ran.stderr.count("hingeless: warning: ") == 2

    def fails(*args, **kwargs):
        raise ConvergenceError("equilibrium did not converge (a stand-in)")

    monkeypatch.setattr(cli_stability, "stability_sweep", fails)
    failed = run("stability", "--set", "lambda_lag=1e6")
    assert failed.exit_code == 2
    lines = failed.stderr.splitlines()
    assert [line.split(":")[1] for line in lines] == [" warning", " error"]
    assert lines[0].startswith("hingeless: warning: lambda_lag (Λ2) = 1e+06")
    assert lines[1] == "hingeless: error: equilibrium did not converge (a stand-in)"


@pytest.mark.parametrize("settings, words", [
    (["kappa=5e-6"], ["kappa (κ) = 5e-06 is 1/200 of the smallest of real blades (0.001–0.05)"]),
    (["lock_number=0.01"], ["lock_number (γ) = 0.01 is 1/300 of the smallest"]),
    (["lambda_flap=1"], ["the first rotating flap frequency is 3.6", "above the 3/rev"]),
    (["model=rigid", "flap_frequency=4"], ["the first rotating flap frequency is 4/rev"]),
])
def test_implausible_groups_warn(settings, words):
    args = [item for setting in settings for item in ("--set", setting)]
    result = run("frequencies", *FEW_MODES, *args)
    assert result.exit_code == 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: warning: ")
    for word in words:
        assert word in lines[0], lines[0]


EXAMPLES = str(Path(__file__).resolve().parents[1] / "examples")
ROTOR_CASE = str(Path(__file__).resolve().parents[1] / "examples"
                 / "ground-resonance-hingeless.toml")


@pytest.mark.parametrize(("args", "message"), [
    (["sweep", "--grid", "kappa=0.001,0.002", "--chunk-size", "0"],
     "--chunk-size must be an integer >= 1 (grid points per chunk), got 0"),
    (["rotor", "--case", ROTOR_CASE, "--rpm", "380", "--theta", "5"],
     "--theta must be a number from -0.5 to 0.5 [rad], got 5.0"),
    (["rotor", "--case", ROTOR_CASE, "--rpm", "380", "--theta", "nan"],
     "--theta must be a number from -0.5 to 0.5 [rad], got nan"),
    (["rotor", "--case", ROTOR_CASE, "--rpm", "380", "--grid", "blade_theta=0,5"],
     "--grid blade_theta must be a number from -0.5 to 0.5 [rad], got 5.0"),
    (["simulate", "--duration", "0"],
     "--duration must be a finite number > 0 (revolutions), got 0.0"),
    (["simulate", "--samples", "10"], "--samples must be an integer from 20 to 3600, got 10"),
    (["simulate", "--duration", "1e6", "--samples", "3600"],
     "--duration x --samples must be at most 2,000,000 output samples, got 1e+06 x 3600"),
    (["simulate", "--bound", "-1"], "--bound must be a finite number > 0 (R or rad), got -1.0"),
    (["simulate", "--rtol", "1"], "--rtol must be a number from 2.3e-14 (about "
                                  "100 times the machine epsilon) to below 1, got 1.0"),
    (["simulate", "--rtol", "1e-20"], "--rtol must be a number from 2.3e-14"),
    # Checked before the deck is read (deck.bmi is not there), not as the written case's
    # [rotor] keys or the deck's rot_rpm.
    (["convert", "bmodes", "deck.bmi", "--blades", "0"],
     "--blades must be an integer from 1 to 20, got 0"),
    (["convert", "bmodes", "deck.bmi", "--rpm", "nan"],
     "--rpm must be a finite number >= 0 [rev/min] (0: the blade at rest), got nan"),
    (["convert", "bmodes", "deck.bmi", "--out", EXAMPLES],  # a folder: named so, not by suffix
     f"--out: {EXAMPLES} is a directory; give the path of a file"),
    (["simulate", "--output", EXAMPLES], f"--output: {EXAMPLES} is a directory; give the path"),
    (["report", "--format", "png,gif"],
     "--format must list png, svg, pdf (comma-separated), got 'gif'"),
    (["report", "--aero", "foo"],
     "--aero must be one of greenberg, quasi-steady, steady, got 'foo'"),
    (["report", "--output", ""], "--output must be the path of a folder, got ''"),
    (["rotor", "--case", ""], "cannot read rotor case '': give the path of a .toml file"),
    (["frequencies", "--set", "sections=blade.csv"],
     '--set sections: a section table is given in a case file (--case FILE.toml with '
     'sections = "FILE.csv" or a [sections] table), not with --set'),
    # 10^10 points laid out chunk by chunk never ended; the cap is said before that.
    (["sweep", "--grid", "kappa=0.001:0.003:1001", "--grid", "lambda_lag=0.02:0.2:1000"],
     "--grid: 1001000 grid points (1001 x 1000); at most 1000000"),
    # One file written twice (the second write over the first): refused as typed.
    (["simulate", "--output", "r.nc", "--output", "./r.nc"],
     "--output names the same file twice ('r.nc' and './r.nc'); give each --output its own "
     "file"),
    (["simulate", "--output", "r.csv", "--output", "r.nc", "--output", str(Path.cwd() / "r.csv")],
     f"--output names the same file twice ('r.csv' and '{Path.cwd() / 'r.csv'}')"),
    # Where and how a sweep runs, before its spec builds the base case's equations.
    (["sweep", "--grid", "kappa=0.001,0.002", "--workers", "0"],
     "--workers must be an integer >= 1, got 0"),
    (["sweep", "--grid", "kappa=0.001,0.002", "--connect-timeout", "nan"],
     "--connect-timeout must be a number of seconds > 0, got nan"),
    (["sweep", "--grid", "kappa=0.001,0.002", "--out", "map.csv"],
     "--out must end in .nc (a NetCDF file), got 'map.csv'"),
    (["sweep", "--grid", "sections=a,b"], "--grid sections=a,b: the section table cannot be "
     "swept (it is a table of a case file: sweep one case file per table)"),
    # inf was within 1e-9 x inf of every speed: the first one's shape was drawn.
    (["campbell", "--speed", "1", "--mode-shape", "lag 1", "--plot-shape", "s.png",
      "--shape-speed", "inf"], "--shape-speed must be one of the --speed values (1), got inf"),
])
def test_messages_name_the_option_typed(args, message, monkeypatch):
    """A bad value is named by the option the user typed (not the library's field:
    chunk_points, theta, samples_per_revolution, amplitude_bound), with what is allowed,
    in one line, exit 2, before anything is computed (the equations are never built)."""
    import importlib
    import pkgutil
    import sys

    import hingeless
    from hingeless.analyses import analysis, rotor_sweep
    from hingeless.studies import sweeps

    # Every module of the package imported before anything is patched: a module first
    # imported by a command below takes the stand-in by name (``from .analysis import
    # build_equations``) and would keep it for the rest of the session (the elastic hub's,
    # first imported by rotor, failed the Coleman and rotor-map tests run after this one).
    for info in pkgutil.walk_packages(hingeless.__path__, "hingeless."):
        if not info.name.endswith("__main__"):  # that one runs the command line
            importlib.import_module(info.name)

    def computed(*args, **kwargs):
        raise AssertionError("computed before the options were checked")

    # Each patched in every module that holds it by name, so that none computes unseen.
    for owner, name in ((analysis, "build_equations"), (sweeps, "run_chunk"),
                        (rotor_sweep, "rotor_sweep")):
        real = getattr(owner, name)
        for module in list(sys.modules.values()):
            if (getattr(module, "__name__", "").startswith("hingeless")
                    and getattr(module, name, None) is real):
                monkeypatch.setattr(module, name, computed)
    result = run(*args)
    assert_error(result, message)
    for field in ("chunk size", "chunk_points", "samples_per_revolution", "amplitude_bound",
                  "rotor's collective pitch"):
        assert field not in result.stderr


ARTICULATED = str(Path(__file__).resolve().parents[1] / "examples"
                  / "ground-resonance-articulated.toml")
_TRAILING = [
    (["sweep", "--grid", "kappa=0.001,0.002", "--out"], "--out", "a.nc"),
    (["rotor", "--case", ARTICULATED, "--rpm", "200", "--plot"], "--plot", "a.png"),
    (["rotor", "--case", ARTICULATED, "--rpm", "200:300:3", "--grid", "support_damping=0,1",
      "--out"], "--out", "a.nc"),
    (["campbell", "--plot"], "--plot", "a.png"),
    (["campbell", "--csv"], "--csv", "a.csv"),
    (["campbell", "--out"], "--out", "a.nc"),
    (["campbell", "--mode-shape", "lag 1", "--plot-shape"], "--plot-shape", "s.png"),
    (["stability", "--mode-shape", "lag 1", "--plot-shape"], "--plot-shape", "s.png"),
    (["frequencies", "--mode-shape", "lag 1", "--plot-shape"], "--plot-shape", "s.png"),
    (["simulate", "--output", "r.csv", "--output"], "--output", "r.nc"),
    (["simulate", "--plot"], "--plot", "p.png"),
    (["convert", "bmodes", "deck.bmi", "--out"], "--out", "case.toml"),
]


@pytest.mark.parametrize(("args", "option", "name"), _TRAILING,
                         ids=[" ".join(a[:1] + [o]) for a, o, _ in _TRAILING])
@pytest.mark.parametrize("separator", sorted({os.sep, os.altsep} - {None}))
def test_a_file_option_ending_in_a_separator_is_refused(args, option, name, separator,
                                                        tmp_path, monkeypatch):
    """`--out adir.nc/` names a folder: the option's text as typed is checked
    (validation.check_output_file, under check_netcdf_file and check_plot_file), one line,
    exit 2, before anything is computed, and nothing is written (typer's Path would have
    dropped the separator and written adir.nc)."""
    monkeypatch.chdir(tmp_path)
    typed = name + separator
    result = run(*args, typed)
    assert_error(result, f"{option} must be the path of a file, got {typed!r}, which ends "
                         "in a path separator (the name of a folder)")
    assert list(tmp_path.iterdir()) == []


def test_the_separator_rule_is_the_validation_checks(tmp_path):
    from hingeless.validation import check_netcdf_file, check_plot_file, ends_in_separator

    folder = str(tmp_path / "adir.nc") + os.sep
    with pytest.raises(ParameterError, match="ends in a path separator"):
        check_netcdf_file(folder, "--out")
    with pytest.raises(ParameterError, match="--plot must be the path of a file"):
        check_plot_file(str(tmp_path / "f.png") + os.sep)
    assert check_netcdf_file(str(tmp_path / "adir.nc")) == tmp_path / "adir.nc"
    assert not ends_in_separator(tmp_path / "adir.nc") and ends_in_separator("a/")
    for dots in (".", ".."):  # Path drops a last "." (adir.nc/. would be written as adir.nc)
        typed = str(tmp_path / "adir.nc") + os.sep + dots
        with pytest.raises(ParameterError, match=f"got {typed!r}$"):
            check_netcdf_file(typed, "--out")
    assert list(tmp_path.iterdir()) == []
