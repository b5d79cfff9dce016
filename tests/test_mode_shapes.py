"""Mode shapes along the span (hingeless.analyses.mode_shapes, plot_mode_shape and the
--mode-shape/--plot-shape options of frequencies, stability and campbell).

References: the rotating uniform cantilever by Rayleigh–Ritz in polynomials
(tests/reference.py, rotating_beam_modes: not the package's cantilever basis), the
nonrotating cantilever's textbook shape cosh βx − cos βx − α(sinh βx − sin βx), and the
uniform blade's torsion mode sin(πx/2) without tension-torsion (the constant propeller
stiffness does not change the shape).
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from typer.testing import CliRunner  # noqa: E402

import hingeless  # noqa: E402
from hingeless.analyses.mode_shapes import mode_shape  # noqa: E402
from hingeless.errors import ParameterError  # noqa: E402
from hingeless.interfaces.cli import app  # noqa: E402
from hingeless.plots import plot_mode_shape  # noqa: E402
from reference import rotating_beam_modes  # noqa: E402

X = np.linspace(0.0, 1.0, 41)
runner = CliRunner()


def _vacuum(**settings):
    case = hingeless.resolve_case(hingeless.load_case("seed-eq15").replace(**settings),
                                  vacuum=True)
    return case, hingeless.stability_at(case, 0.0)


@pytest.fixture(scope="module")
def vacuum10():
    return _vacuum(modes=10)


def test_first_flap_mode_is_the_rotating_cantilever(vacuum10):
    """seed-eq15 in vacuo at θ = 0 (Λ1 = 0.0105, no precone: uncoupled): flap 1 against
    the Rayleigh–Ritz shape of Λ w'''' − ((1 − x²)/2 w')' = ω² w. The package's N = 10
    cantilever basis is off by 6·10⁻⁵ (1·10⁻⁵ at N = 15, 4·10⁻⁶ at N = 20: converging to
    the reference, itself converged to 10⁻¹⁰)."""
    case, analysis = vacuum10
    shape = mode_shape(analysis, "flap 1", X, case=case)
    frequency, reference = rotating_beam_modes(0.0105, X, count=1)
    assert shape.frequency == pytest.approx(frequency[0], rel=2e-5)
    assert np.max(np.abs(shape.flap - reference[0])) < 2e-4
    assert shape.reference == "flap" and shape.flap[-1] == pytest.approx(1.0, abs=1e-12)
    assert np.max(np.abs(shape.lag)) < 1e-12 and np.max(np.abs(shape.twist)) < 1e-12
    assert shape.complexity < 1e-12 and shape.phase["lag"] is None


def test_first_lag_mode_is_the_rotating_cantilever_in_plane(vacuum10):
    case, analysis = vacuum10
    shape = mode_shape(analysis, "lag 1", X, case=case)
    _, reference = rotating_beam_modes(0.1, X, count=1, in_plane=True)
    assert shape.reference == "lag"
    assert np.max(np.abs(shape.lag - reference[0])) < 2e-5  # measured 4·10⁻⁶
    assert np.max(np.abs(shape.flap)) < 1e-12


def test_torsion_mode_without_tension_torsion_is_a_quarter_sine():
    case, analysis = _vacuum(modes=4, trapeze_ratio=0.0)
    shape = mode_shape(analysis, "torsion 1", X, case=case)
    assert shape.reference == "torsion"
    np.testing.assert_allclose(shape.twist.real, np.sin(np.pi * X / 2), atol=1e-12)
    assert np.max(np.abs(shape.flap)) < 1e-12 and np.max(np.abs(shape.twist.imag)) < 1e-12


def test_nonrotating_shape_from_the_campbell_diagram_is_the_textbook_cantilever():
    """At s = 0 the modes are the nonrotating cantilever's, which the basis holds exactly:
    flap 2 against cosh βx − cos βx − α(sinh βx − sin βx), β = 4.694091132974175."""
    result = hingeless.campbell("seed-eq15", [0.0, 1.0], modes=4)
    shape = mode_shape(result, "flap 2", X, speed=0.0)
    beta = 4.694091132974175
    alpha = (math.cosh(beta) + math.cos(beta)) / (math.sinh(beta) + math.sin(beta))
    psi = np.cosh(beta * X) - np.cos(beta * X) - alpha * (np.sinh(beta * X) - np.sin(beta * X))
    psi = psi / psi[np.argmax(np.abs(psi))]
    np.testing.assert_allclose(shape.flap.real, psi, atol=1e-9)
    assert shape.speed == 0.0 and shape.name == "flap 2"
    nominal = mode_shape(result, "flap 2", X)  # default: the nominal speed
    assert nominal.speed == 1.0 and nominal.frequency == pytest.approx(
        result.frequency[1, result.branch("flap 2")], rel=1e-15)


@pytest.fixture(scope="module")
def in_air():
    case = hingeless.load_case("seed-eq15").replace(modes=4)
    return case, hingeless.stability_at(case, 0.2)


def test_complex_mode_normalization(in_air):
    """In air the mode is complex: the reference component (the largest kinetic-energy
    share) is 1 + 0i at its largest; the shape does not depend on the eigenvector's scale
    and phase, nor on the stations asked for."""
    import dataclasses

    case, analysis = in_air
    shape = mode_shape(analysis, "lag 1", case=case)
    j = [r.name for r in analysis.roots].index("lag 1")
    reference = {"flap": shape.flap, "lag": shape.lag, "torsion": shape.twist}[shape.reference]
    assert shape.reference == ("lag", "flap", "torsion")[int(np.argmax(analysis.fractions[j]))]
    peak = reference[np.argmax(np.abs(reference))]
    assert abs(peak - 1.0) < 1e-3  # on the default grid; exactly 1 on the fine one
    assert shape.complexity > 0.05 and shape.phase[shape.reference] == pytest.approx(0, abs=2e-3)
    turned = dataclasses.replace(analysis, modes=analysis.modes * (0.3 - 2.1j))
    again = mode_shape(turned, "lag 1", case=case)
    np.testing.assert_allclose(again.flap, shape.flap, atol=1e-12)
    np.testing.assert_allclose(again.twist, shape.twist, atol=1e-11)
    coarse = mode_shape(analysis, j, shape.x[::10], case=case)
    np.testing.assert_allclose(coarse.lag, shape.lag[::10], atol=1e-14)


def test_rigid_blade_shape_is_straight():
    case = hingeless.resolve_case(hingeless.load_case("seed-eq15").replace(
        model="rigid", flap_frequency=1.15, lag_frequency=0.7), vacuum=True)
    shape = mode_shape(hingeless.stability_at(case, 0.0), "flap 1", X, case=case)
    np.testing.assert_allclose(shape.flap.real, X, atol=1e-14)
    assert np.all(shape.twist == 0)


def test_bad_arguments():
    case, analysis = _vacuum(modes=2)
    for kwargs, words in [({"root": "flap 9"}, "no root named 'flap 9'"),
                          ({"root": 99}, "index from 0 to"),
                          ({"root": "flap 1", "x": [0.5, 1.5]}, "from 0 to 1")]:
        with pytest.raises(ParameterError, match=words):
            mode_shape(analysis, case=case, **kwargs)
    with pytest.raises(ParameterError, match="case="):
        mode_shape(analysis, "flap 1")
    result = hingeless.campbell("seed-eq15", [0.5, 1.0], modes=2)
    with pytest.raises(ParameterError, match="not one of the Campbell"):
        mode_shape(result, "flap 1", speed=0.7)


def test_plot_draws_the_real_parts(in_air):
    case, analysis = in_air
    shape = mode_shape(analysis, "flap 1", case=case)
    ax = Figure().subplots()
    drawn = plot_mode_shape(shape, ax)
    np.testing.assert_array_equal(drawn["flap"].get_ydata(), shape.flap.real)
    np.testing.assert_array_equal(drawn["lag"].get_xdata(), shape.x)
    np.testing.assert_array_equal(drawn["torsion"].get_ydata(), shape.twist.real)
    assert drawn["twist_axis"] is not ax  # φ [rad] on its own scale
    assert "phase" in drawn["lag"].get_label() and "complex mode" in ax.get_title()
    vacuum_case, vacuum_analysis = _vacuum(modes=2)
    flat = plot_mode_shape(mode_shape(vacuum_analysis, "flap 1", case=vacuum_case),
                           Figure().subplots())
    assert flat["twist_axis"] is flat["flap"].axes  # no twist beyond rounding: one scale
    assert "phase" not in flat["lag"].get_label()


# --------------------------------------------------------------------------- CLI


def _run(*args):
    result = runner.invoke(app, list(args))
    assert "Traceback" not in result.stdout + result.stderr
    return result


@pytest.mark.parametrize("command", [
    ["frequencies", "--theta", "0.1"], ["stability", "--vacuum"],
    ["campbell", "--speed", "0:1:3", "--shape-speed", "0.5"]])
def test_cli_draws_the_mode_shape(tmp_path, command):
    path = tmp_path / "shape.png"
    result = _run(*command, "--set", "modes=2", "--mode-shape", "lag 1", "--plot-shape",
                  str(path))
    assert result.exit_code == 0, result.stderr
    assert result.stdout.rstrip().endswith(f"wrote {path}")
    assert path.stat().st_size > 10_000


@pytest.mark.parametrize("args, words", [
    (["frequencies", "--mode-shape", "flap 3"], ["--mode-shape", "--plot-shape"]),
    (["frequencies", "--mode-shape", "flap 3", "--plot-shape", "{tmp}/s.png"],
     ["no such root", '"flap 1".."flap 2"']),
    (["stability", "--mode-shape", "inflow", "--plot-shape", "{tmp}/s.png"],
     ["inflow_dynamics=dynamic"]),
    (["stability", "--mode-shape", "lag 1", "--plot-shape", "{tmp}/s.gif"], [".png"]),
    (["stability", "--mode-shape", "lag 1", "--plot-shape", "{tmp}/no/s.png"],
     ["--plot-shape", "does not exist"]),
    (["frequencies", "--theta", "0:0.1:2", "--mode-shape", "lag 1", "--plot-shape",
      "{tmp}/s.png"], ["one --theta VALUE"]),
    (["campbell", "--speed", "0:1:3", "--shape-speed", "0.7", "--mode-shape", "lag 1",
      "--plot-shape", "{tmp}/s.png"], ["--shape-speed", "0.5"]),
    (["campbell", "--mode-shape", "lag 1", "--plot-shape", "{tmp}/s.gif"], [".png"]),
    (["campbell", "--mode-shape", "lag 1", "--plot-shape", "{tmp}/"],
     ["--plot-shape", "path separator"]),
])
def test_cli_shape_options_are_checked_before_computing(tmp_path, monkeypatch, args, words):
    import hingeless.interfaces.cli_campbell as cli_campbell
    import hingeless.interfaces.cli_stability as cli_stability

    def refuse(*a, **k):
        raise AssertionError("computed before checking the options")

    monkeypatch.setattr(cli_stability, "stability_sweep", refuse)
    monkeypatch.setattr(cli_campbell, "campbell", refuse)
    result = _run(*[a.format(tmp=tmp_path) for a in args], "--set", "modes=2")
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error:")
    for word in words:
        assert word in lines[0]


def test_campbell_probes_each_output_file_once(tmp_path, monkeypatch):
    """Each output's folder is probed once (a file made and removed), --plot-shape's too."""
    import hingeless.validation as validation

    probed = []
    probe = validation._probe_directory
    monkeypatch.setattr(validation, "_probe_directory",
                        lambda directory, option, target: probed.append(option)
                        or probe(directory, option, target))
    result = _run("campbell", "--speed", "0:1:3", "--set", "modes=2", "--mode-shape", "lag 1",
                  "--plot-shape", str(tmp_path / "s.png"), "--csv", str(tmp_path / "c.csv"))
    assert result.exit_code == 0, result.stderr
    assert sorted(probed) == ["--csv", "--plot-shape"]
    assert (tmp_path / "s.png").stat().st_size > 10_000
