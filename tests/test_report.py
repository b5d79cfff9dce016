"""The seed-study report, quick version, built by the command line into a temporary folder.

It must write every figure it links, say something measured for each of the seed's figures
and conclusions, and its numbers must be the library's: the checks recompute some of them
independently (critical pitch, equilibrium, eigenvalues) and compare.
"""

from __future__ import annotations

import json
import re
import time

import pytest
from typer.testing import CliRunner

from hingeless.analysis import critical_pitch, equilibria, build_equations, stability
from hingeless.report import SEED_THETA_CRIT, ReportSettings

runner = CliRunner()
QUICK = ReportSettings.quick_preset()


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from hingeless.cli import app

    folder = tmp_path_factory.mktemp("report")
    result = runner.invoke(app, ["report", "--quick", "--output", str(folder)])
    assert result.exit_code == 0, result.stderr
    text = (folder / "report.md").read_text(encoding="utf-8")
    numbers = json.loads((folder / "numbers.json").read_text(encoding="utf-8"))
    return folder, result, text, numbers


def test_quick_report_shows_progress(built):
    # Its speed is not asserted here (shared, noisy machines); the report records its runtime.
    folder, result, _, numbers = built
    lines = result.stderr.strip().splitlines()
    assert len(lines) > 20 and all(line.startswith("hingeless: report [") for line in lines)
    counts = [tuple(map(int, re.search(r"\] (\d+)/(\d+) ", line).groups())) for line in lines]
    assert [c[0] for c in counts] == list(range(1, len(lines) + 1))
    assert counts[-1][0] == counts[-1][1]
    assert result.stdout.startswith(f"wrote {folder / 'report.md'}")
    assert numbers["runtime_seconds"] > 0


def test_every_linked_figure_exists_in_both_formats(built):
    folder, _, text, _ = built
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert len(links) >= 12
    for link in links:
        png = folder / link
        assert png.suffix == ".png" and png.stat().st_size > 5000
        assert png.with_suffix(".svg").stat().st_size > 5000


def test_every_study_of_the_issue_is_reported(built):
    _, _, text, _ = built
    for heading in ("## Fig. 2", "## Fig. 3", "## Fig. 4", "## Verification",
                    "## Conclusion 1", "## Conclusion 2", "## Conclusion 3", "## Conclusion 4",
                    "## Conclusion 5", "## Conclusion 6", "## Greenberg against quasi-steady"):
        assert heading in text
    sections = text.split("\n## ")[1:]
    conclusions = [s for s in sections if s.startswith("Conclusion")]
    assert len(conclusions) == 6
    for section in conclusions:
        assert re.search(r"\*\*(Agrees|Partly agrees|Disagrees|Not measurable)", section), section
    assert "quick version" in text
    assert str(SEED_THETA_CRIT) in text


def test_verification_numbers_are_the_libraries(built):
    """θ_crit of seed-eq15 (N = 3) recomputed here equals the report's."""
    _, _, text, numbers = built
    for aero in ("greenberg", "quasi-steady"):
        for coupling in (1.0, 0.0):
            expected = critical_pitch("seed-eq15", *QUICK.search, modes=QUICK.modes,
                                      aero=aero, coupling=coupling).theta_crit
            reported = numbers["verification"][f"{aero}, R={coupling:g}"]["theta_crit"]
            if expected is None:
                assert reported is None
            else:
                assert reported == pytest.approx(expected, abs=1e-9)
                assert f"{expected:.4f}" in text
    assert numbers["verification"]["greenberg, R=1"]["theta_crit"] is None


def test_fig2_numbers_are_the_libraries(built):
    _, _, _, numbers = built
    equations = build_equations("seed-fig2", modes=QUICK.modes)
    state = equilibria(equations, [0.3])[0]
    row = next(r for r in numbers["fig2"]["greenberg"] if r["theta"] == pytest.approx(0.3))
    assert row["w"] == pytest.approx(state.tip_flap, rel=1e-9)
    assert row["phi"] == pytest.approx(state.tip_twist, rel=1e-9)
    assert row["inflow"] == pytest.approx(state.inflow, rel=1e-9)


def test_simulated_histories_agree_with_the_eigenvalues(built):
    """Figs. 3 and 4: the decay fitted from the simulated lag history is the eigenvalue's
    (2 %), and that eigenvalue is a root of the linearization at the simulated pitch."""
    _, _, _, numbers = built
    for key, (case, theta) in (("fig3", ("seed-fig2", 0.21)), ("fig4", ("seed-fig4", 0.2))):
        for aero in ("greenberg", "quasi-steady"):
            record = numbers[key][aero]
            assert record["success"]
            assert record["real_difference"] < 0.02
            assert record["frequency_difference"] < 0.02
            roots = stability(case, theta, modes=QUICK.modes, aero=aero).eigenvalues
            eigen = complex(record["eigen_real"], record["eigen_frequency"])
            assert min(abs(roots - eigen)) < 1e-9


def test_conclusion_numbers(built):
    """Spot checks of the conclusions against direct computations."""
    _, _, _, numbers = built
    c4 = numbers["conclusion4"]["greenberg"]
    assert c4["flap_damping_ratio"] > 10 * c4["lag_damping_ratio"] > 0
    assert abs(c4["lag_real_without_drag"]) < 1e-12  # no drag: the lag mode is neutral
    modes = numbers["conclusion2"]["greenberg, R=0"]
    for n, value in modes.items():
        expected = critical_pitch("seed-eq15", *QUICK.search, modes=int(n), coupling=0.0)
        assert value == pytest.approx(expected.theta_crit, abs=1e-9)
    drag = numbers["conclusion6"]["greenberg, R=0"]["theta_crit"]
    assert drag["0.0"] < drag["0.01"] < drag["0.02"]


@pytest.mark.parametrize("args, word", [
    (["--aero", "theodorsen"], "aero"), (["--format", "bmp"], "format"),
    (["--workers", "0"], "--workers")])
def test_report_bad_options(args, word, tmp_path):
    from hingeless.cli import app

    result = runner.invoke(app, ["report", "--quick", "--output", str(tmp_path), *args])
    assert result.exit_code == 2
    assert result.stderr.strip().startswith("hingeless: error: ")
    assert word in result.stderr
