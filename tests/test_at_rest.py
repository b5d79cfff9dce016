"""A blade at rest (rpm = 0 in a case in SI units): its natural frequencies in Hz.

Checked against the closed forms of the uniform cantilever (Euler-Bernoulli bending,
f = (β_n L)² √(EI/(m L⁴))/2π with β₁L = 1.8751040687, β₂L = 4.6940911330,
β₃L = 7.8547574382; torsion f = (2n−1)(π/2) √(GJ/(m k_m² L²))/2π), with and without a
root cutout; against the finite-element oracle at rotor speed 0 on a table; and for the
refusals: every per-rev analysis of a case at rest is one line, exit status 2.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

import reference_beam as rb
from hingeless.analyses.at_rest import frequencies_at_rest
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.parameters import apply_settings, load_case

runner = CliRunner()
BETA_L = (1.8751040687, 4.6940911330, 7.8547574382)

CASE = """name = "uniform at rest"
[rotor]
radius = 10.0
{speed}
blades = 3
air_density = 0.0
root_cutout = {cutout}
[sections]
r = [{cutout}, 10.0]
mass = [100.0, 100.0]
flap_stiffness = [1e8, 1e8]
lag_stiffness = [1e9, 1e9]
torsion_stiffness = [1e7, 1e7]
mass_radius = [0.3, 0.3]
mass_radius_flap = [0.1, 0.1]
mass_radius_lag = [0.28284271247461906, 0.28284271247461906]
"""


def _write(tmp_path, speed="rpm = 0", cutout=0.0, name="rest.toml"):
    path = tmp_path / name
    path.write_text(CASE.format(speed=speed, cutout=cutout))
    return path


def _by_name(result):
    return {root.name: root.frequency_hz for root in result.roots}


@pytest.mark.parametrize("speed", ["rpm = 0", "rotor_speed = 0.0"])
@pytest.mark.parametrize("cutout", [0.0, 1.5])
def test_uniform_cantilever_at_rest_is_the_closed_form(tmp_path, speed, cutout):
    case = load_case(_write(tmp_path, speed, cutout))
    assert case.rotor.at_rest and case.rotor.rpm == 0.0 and case.options.modes == 6
    got = _by_name(frequencies_at_rest(case))
    length = 10.0 - cutout
    for n, beta in enumerate(BETA_L, 1):
        for direction, stiffness in (("flap", 1e8), ("lag", 1e9)):
            exact = beta**2 * math.sqrt(stiffness / (100.0 * length**4)) / (2 * math.pi)
            # The basis is the uniform cantilever's own modes: exact to rounding.
            assert got[f"{direction} {n}"] == pytest.approx(exact, rel=1e-9), (direction, n)
    for n in (1, 2, 3):
        exact = (2 * n - 1) * math.pi / 2 * math.sqrt(1e7 / (100.0 * 0.09 * length**2))
        assert got[f"torsion {n}"] == pytest.approx(exact / (2 * math.pi), rel=1e-12)


def test_the_case_says_whether_it_is_at_rest(tmp_path):
    """Case.at_rest, the one question every command asks: a nondimensional case (no rotor)
    and a turning rotor are not at rest; rpm = 0 in the file or by --set is."""
    turning = load_case(_write(tmp_path, "rpm = 300.0", name="turning.toml"))
    assert not load_case("seed-eq15").at_rest and not turning.at_rest
    assert load_case(_write(tmp_path)).at_rest and apply_settings(turning, ["rpm=0"]).at_rest
    assert not apply_settings(turning, ["rpm=0", "rpm=300"]).at_rest


def test_set_rpm_zero_is_the_file_at_rest(tmp_path):
    at_rest = load_case(_write(tmp_path))
    turning = load_case(_write(tmp_path, "rpm = 300.0", name="turning.toml"))
    changed = apply_settings(turning, ["rpm=0"])
    assert changed.rotor.at_rest and changed.blade.lambda_flap == pytest.approx(1.0, rel=1e-14)
    np.testing.assert_allclose([r.frequency_hz for r in frequencies_at_rest(changed).roots],
                               [r.frequency_hz for r in frequencies_at_rest(at_rest).roots],
                               rtol=1e-12)
    # ... and back to a speed: the turning case's stiffnesses.
    back = apply_settings(changed, ["rpm=300"])
    assert not back.rotor.at_rest
    assert back.blade.lambda_lag == pytest.approx(turning.blade.lambda_lag, rel=1e-13)


def test_a_table_at_rest_against_the_oracle(tmp_path):
    # The five-station example at rest, N = 24 (what "auto" chooses for it): measured
    # 1.8e-5 from the oracle at rotor speed 0 (its rad/s over 2π); within its estimate.
    from pathlib import Path

    import tomllib

    example = Path(__file__).resolve().parents[1] / "examples" / "hingeless-nonuniform.toml"
    data = tomllib.loads(example.read_text())
    columns = {name: np.array(values, float) for name, values in data["sections"].items()}
    case = apply_settings(load_case(example), ["rpm=0", "modes=24"])
    rotary = "full" if case.options.rotary_inertia else "twist"  # the example's choice
    oracle = rb.extrapolated(rb.sections_blade(columns), rotor_speed=0.0, count=6,
                             rotary=rotary).frequency
    ours = np.sort([r.frequency_hz for r in frequencies_at_rest(case).roots])[:6]
    np.testing.assert_allclose(ours, oracle / (2 * math.pi), rtol=3e-5)


def test_frequencies_command_at_rest_prints_hz(tmp_path):
    path = str(_write(tmp_path))
    text = runner.invoke(app, ["frequencies", "--case", path])
    assert text.exit_code == 0, text.stderr
    assert "at rest (rpm 0), in vacuo" in text.stdout and "frequency [Hz]" in text.stdout
    assert "[/rev]" not in text.stdout and text.stderr == ""  # no per-rev plausibility
    data = json.loads(runner.invoke(app, ["frequencies", "--case", path, "--json"]).stdout)
    assert data["at_rest"] is True and data["model"]["reference"]["rpm"] == 0.0
    flap = next(root for root in data["roots"] if root["name"] == "flap 1")
    # √(EI/(m L⁴)) = √(1e8/(100 · 10⁴)) = 10 rad/s
    assert flap["frequency_hz"] == pytest.approx(10 * BETA_L[0]**2 / (2 * math.pi), rel=1e-9)


@pytest.mark.parametrize("command", [["stability"], ["flutter"], ["equilibrium"], ["campbell"],
                                     ["simulate", "--theta", "0.1", "--duration", "0.1"],
                                     ["sweep", "--grid", "precone=0,0.01"]])
def test_per_rev_analyses_refuse_a_case_at_rest(tmp_path, command):
    result = runner.invoke(app, [*command, "--case", str(_write(tmp_path))])
    assert result.exit_code == 2
    assert result.stderr.startswith("hingeless: error: case 'uniform at rest' is at rest")
    assert "no rotation, no airflow in hover" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_frequencies_at_rest_takes_a_case_at_rest(tmp_path):
    with pytest.raises(ParameterError, match="takes a case at rest"):
        frequencies_at_rest(load_case(_write(tmp_path, "rpm = 300.0")))
