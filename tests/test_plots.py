"""Plots draw the numbers they are given, on the axes they are given, and return them.

Rendering uses matplotlib's Agg canvas (the functions never touch pyplot). The reference of
each check is the result object plotted: the drawn data must equal it exactly.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.image import imread  # noqa: E402

from hingeless.analyses.analysis import stability_sweep  # noqa: E402
from hingeless.plots import (  # noqa: E402
    plot_convergence,
    plot_critical_pitch,
    plot_equilibrium,
    plot_frequency_damping,
    plot_root_locus,
    plot_time_history,
    follow_roots,
)
from hingeless.analyses.response import simulate  # noqa: E402

THETAS = np.linspace(0.0, 0.4, 21)


@pytest.fixture(scope="module")
def sweep():
    return stability_sweep("seed-fig2", THETAS, modes=2)


@pytest.fixture(scope="module")
def response():
    return simulate("seed-eq15", 0.2, {"tip_lag": 1e-3}, duration=1, modes=2)


def test_branches_follow_the_eigenvalues(sweep):
    branches = follow_roots(sweep, max_frequency=None)
    assert len(branches) == len(sweep[0].eigenvalues)
    for branch in branches:
        np.testing.assert_array_equal(branch.theta, THETAS)
        for value, result in zip(branch.eigenvalues, sweep):
            assert np.min(np.abs(result.eigenvalues - value)) == 0.0  # one of its roots
        # continuous: steps small against the root spacing at θ = 0
        assert np.max(np.abs(np.diff(branch.eigenvalues))) < 0.1
    # every root at every pitch is on exactly one branch
    for k, result in enumerate(sweep):
        drawn = sorted(b.eigenvalues[k] for b in branches)
        assert np.allclose(sorted(result.eigenvalues), drawn, atol=0)
    low = follow_roots(sweep)
    assert [b.frequency[0] for b in low] == sorted(b.frequency[0] for b in low)
    assert all(b.frequency[0] <= 4.0 for b in low)
    lag = next(b for b in low if b.direction == "lag")
    # Named by the in-vacuo mode it continues from (the coned blade's lag root is
    # lag-flap coupled; its energy shares are in ``fractions``).
    assert lag.name.startswith("lag 1 ") and lag.name.endswith("/rev")
    assert lag.fractions[0, 1] > 0.05
    assert lag.at(0.0) == sweep[0].eigenvalues[np.argmin(np.abs(sweep[0].eigenvalues
                                                                 - lag.eigenvalues[0]))]


def test_plot_equilibrium_draws_the_tip_deflections_and_inflow(sweep):
    figure = Figure()
    ax = figure.subplots()
    lines = plot_equilibrium(sweep, ax=ax, label="Greenberg")
    assert len(lines) == 4 and all(line.axes is ax for line in lines)
    expected = {
        0: [st.equilibrium.tip_flap for st in sweep], 1: [st.equilibrium.tip_lag for st in sweep],
        2: [st.equilibrium.tip_twist for st in sweep], 3: [st.equilibrium.inflow for st in sweep],
    }
    for k, line in enumerate(lines):
        np.testing.assert_array_equal(line.get_xdata(), THETAS)
        np.testing.assert_array_equal(line.get_ydata(), expected[k])
    assert lines[0].get_label() == "Greenberg: tip flap w [R]"
    assert "θ" in ax.get_xlabel()
    only = plot_equilibrium([st.equilibrium for st in sweep], quantities=("tip_twist",),
                            linestyle="--")
    assert len(only) == 1 and only[0].get_linestyle() == "--"
    np.testing.assert_array_equal(only[0].get_ydata(), expected[2])
    with pytest.raises(ValueError, match="quantity"):
        plot_equilibrium(sweep, quantities=("x",))


def test_plot_frequency_damping_draws_each_branch(sweep):
    drawn = plot_frequency_damping(sweep, label="G")
    branches = drawn["branches"]
    assert len(drawn["frequency"]) == len(drawn["damping"]) == len(branches) >= 3
    for branch, f_line, d_line in zip(branches, drawn["frequency"], drawn["damping"]):
        np.testing.assert_array_equal(f_line.get_ydata(), branch.frequency)
        np.testing.assert_array_equal(d_line.get_ydata(), branch.real)
        assert f_line.get_label() == f"G: {branch.name}"
        assert f_line.get_color() == d_line.get_color()
    assert drawn["frequency"][0].axes is not drawn["damping"][0].axes
    legend = drawn["frequency"][0].axes.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [f"G: {b.name}" for b in branches]


def test_plot_root_locus_draws_real_against_imaginary(sweep):
    figure = Figure()
    ax = figure.subplots()
    lines = plot_root_locus(sweep, ax=ax)
    branches = follow_roots(sweep)
    assert len(lines) == len(branches)
    for line, branch in zip(lines, branches):
        np.testing.assert_array_equal(line.get_xdata(), branch.real)
        np.testing.assert_array_equal(line.get_ydata(), branch.frequency)
    assert "0.4" in ax.get_title()


def test_plot_time_history(response):
    lines = plot_time_history(response, label="nonlinear")
    assert len(lines) == 3
    for line, key in zip(lines, ("w", "v", "phi")):
        np.testing.assert_array_equal(line.get_xdata(), response.time / (2 * np.pi))
        np.testing.assert_array_equal(line.get_ydata(), response.tip()[key])
    deviation = plot_time_history(response, deviation=True)
    assert deviation[1].get_ydata()[0] == pytest.approx(1e-3)
    assert deviation[0].axes.get_ylabel().startswith("Δ")


def test_plot_critical_pitch_marks_no_instability():
    values = {1: 0.338, 2: 0.299, 3: None, 4: 0.2955}
    line = plot_convergence(values, reference=0.195, label="R̄ = 0")
    ydata = np.asarray(line.get_ydata(), dtype=float)
    np.testing.assert_array_equal(line.get_xdata(), [1, 2, 3, 4])
    assert np.isnan(ydata[2]) and ydata[3] == 0.2955
    labels = [t.get_text() for t in line.axes.get_legend().get_texts()]
    assert "seed: 0.195 rad" in labels and "R̄ = 0: no instability in range" in labels
    line = plot_critical_pitch([(0.02, 0.4), (0.0, 0.03)], xlabel="cd0")
    np.testing.assert_array_equal(line.get_xdata(), [0.0, 0.02])  # sorted
    assert line.axes.get_xlabel() == "cd0"


def test_figures_render_to_png_and_svg(sweep, response, tmp_path):
    lines = plot_time_history(response)
    drawn = plot_frequency_damping(sweep)
    for name, figure in (("history", lines[0].figure),
                         ("branches", drawn["frequency"][0].figure)):
        png, svg = tmp_path / f"{name}.png", tmp_path / f"{name}.svg"
        figure.savefig(png, dpi=80)
        figure.savefig(svg)
        image = imread(png)
        assert image.shape[0] > 200 and image.shape[1] > 200
        assert image[..., :3].std() > 0.05  # not blank
        assert svg.read_text().lstrip().startswith("<?xml")
