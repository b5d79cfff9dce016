"""The seed-study report, quick version, built by the command line into a temporary folder.

It must write every figure it links, say something measured for each of the seed's figures
and conclusions, and its numbers must be the library's: the checks recompute some of them
independently (critical pitch, equilibrium, eigenvalues) and compare.
"""

from __future__ import annotations

import json
import re
import time

import numpy as np
import pytest
from typer.testing import CliRunner

from hingeless.analyses.analysis import build_equations, equilibria, stability, stability_sweep
from hingeless.studies.seed_report import SEED_THETA_CRIT, ReportSettings

# In parallel runs (make test: pytest-xdist, --dist loadgroup) the file goes to one worker,
# so that the module's quick report (the suite's longest fixture) is built once.
pytestmark = pytest.mark.xdist_group("report")

runner = CliRunner()
QUICK = ReportSettings.quick_preset()


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from hingeless.interfaces.cli import app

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
        assert re.search(r"\*\*(Holds|Holds partly|Does not hold|Not measurable)", section), \
            section
    assert "quick version" in text
    assert str(SEED_THETA_CRIT) in text


def crossing_is_confirmed(theta, frequency, step=1e-3, **settings):
    """A root at ``frequency`` is stable at θ − step and unstable at θ + step.

    Two direct stability analyses (equilibrium by Newton, eigenvalues of the state matrix),
    not critical_pitch's tracking and Brent refinement; the root is the one nearest in
    frequency. step = 1e-3 rad: near the crossings of seed-eq15 the real part changes by
    more than 1e-5/rev per 1e-3 rad, far above the 1e-9 stability tolerance.
    """
    real = []
    for t in (theta - step, theta + step):
        roots = stability("seed-eq15", t, **settings).eigenvalues
        real.append(roots[np.argmin(abs(roots.imag - frequency))].real)
    return real[0] < 0 < real[1]


def no_crossing_in(start, stop, unstable_at_start, **settings):
    """Every root on a 0.05-rad grid of [start, stop] is stable, except roots at the
    frequencies of those reported unstable at the start (within 0.5/rev)."""
    frequencies = [r["frequency"] for r in unstable_at_start]
    for st in stability_sweep("seed-eq15", np.arange(start, stop + 1e-9, 0.05), **settings):
        for root in st.eigenvalues:
            if root.real > 1e-9 and not any(abs(root.imag - f) < 0.5 for f in frequencies):
                return False
    return True


def momentum_inflow(theta_75, sigma=0.1, a=2 * np.pi):
    """theory.md §8: 2λ² + (σa/4)λ − (σa/6)θ75 = 0, the root of θ75's sign."""
    root = (-sigma * a / 4 + np.sqrt((sigma * a / 4) ** 2 + 8 * sigma * a / 6 * abs(theta_75))) / 4
    return np.sign(theta_75) * root


VERIFICATION = {
    "R=1": {"coupling": 1.0},
    "R=1 compliance": {"coupling": 1.0, "coupling_model": "compliance"},
    "R=0": {"coupling": 0.0, "coupling_model": "axes"},
    "R=0 compliance": {"coupling": 0.0, "coupling_model": "compliance"},
    "R=0 rigid torsion": {"coupling": 0.0, "torsion": "rigid"},
}


@pytest.mark.parametrize("aero", ["greenberg", "quasi-steady", "steady"])
def test_verification_numbers_are_the_libraries(built, aero):
    """θ_crit of seed-eq15 (N = 3) as reported, for both coupling models at R̄ = 0 and 1 and
    for rigid torsion: each crossing confirmed by direct analyses on both sides of it, each
    'none' by a direct sweep of the search range (not through critical_pitch)."""
    _, _, text, numbers = built
    start, stop = QUICK.search
    for variant, settings in VERIFICATION.items():
        settings = {"modes": QUICK.modes, "aero": aero, **settings}
        reported = numbers["verification"][f"{aero}, {variant}"]
        if reported["theta_crit"] is None:
            assert no_crossing_in(start, stop, reported["unstable_at_start"], **settings), \
                variant
        elif reported["unstable_at_start"]:
            # unstable at the start of the range: θ_crit is the start, and a direct analysis
            # there has a root growing at each reported frequency
            assert reported["theta_crit"] == start
            roots = stability("seed-eq15", start, **settings).eigenvalues
            for root in reported["unstable_at_start"]:
                nearest = roots[np.argmin(abs(roots.imag - root["frequency"]))]
                assert nearest.real > 0, variant
        else:
            assert start < reported["theta_crit"] < stop
            assert crossing_is_confirmed(reported["theta_crit"], reported["frequency"],
                                         **settings), variant
            assert f"{reported['theta_crit']:.4f}" in text


def test_verification_statements(built):
    """With pitch damping and R̄ = 1 nothing flutters; the steady model does (and that is
    called an artefact of its missing pitch damping); nothing is claimed to give 0.195."""
    _, _, text, numbers = built
    v = numbers["verification"]
    for aero in ("greenberg", "quasi-steady"):
        assert v[f"{aero}, R=1"]["theta_crit"] is None
    assert v["steady, R=1"]["theta_crit"] is not None
    section = text.split("## Verification")[1].split("\n## ")[0]
    assert "artefact of the missing pitch damping" in section
    assert "Nothing computed here reproduces 0.195 rad" in section
    assert "flap–torsion instability near the torsion frequency" not in text
    nearest = numbers["verification_nearest"]
    assert nearest["relative"] == pytest.approx(
        min(abs(e["theta_crit"] - SEED_THETA_CRIT) for e in v.values()
            if e["theta_crit"] is not None) / SEED_THETA_CRIT)


def test_divergence_is_reported_not_hidden(built):
    """The axes model at R̄ = 0 has no equilibrium beyond about 0.49 rad (N = 3): the sweep
    keeps the points before it, the report says where and why, and a direct continuation
    fails there too while a direct stability analysis just below agrees with the report."""
    from hingeless import ConvergenceError

    _, _, text, numbers = built
    limits = [x for x in numbers["equilibrium_limits"]
              if x["case"] == "seed-eq15" and x["coupling"] == 0.0
              and x["coupling_model"] == "axes" and x["settings"] == {
                  "modes": QUICK.modes, "aero": "greenberg", "coupling": 0.0}]
    assert len(limits) == 1
    limit = limits[0]
    assert limit["divergence"]
    assert 0.45 <= limit["fold_theta"] <= 0.52
    assert limit["tip_twist_last"] > 0 > limit["tip_twist_first"] or limit["tip_twist_last"] > 0
    assert "## Where the equilibrium ends" in text
    assert "no equilibrium beyond θ ≈" in text and "static bending–torsion divergence" in text
    with pytest.raises(ConvergenceError):
        stability("seed-eq15", 0.5, modes=QUICK.modes, coupling=0.0, coupling_model="axes")
    # the conclusion-5 sweep stops where the continuation does, and its points are right
    c5 = numbers["conclusion5"]["greenberg, R=0"]
    assert c5["stop"]["last_theta"] == pytest.approx(limit["last_theta"])
    last = stability("seed-eq15", c5["theta"][-1], modes=QUICK.modes, coupling=0.0,
                     coupling_model="axes")
    assert min(abs(x.real - c5["lag_branch_real"][-1]) for x in last.roots) < 1e-9


def _lag_flap(st):
    """Lag and flap σ of the lowest lag and flap roots (below 4/rev)."""
    roots = [x for x in st.roots if 0 < x.frequency <= 4.0]
    lag = min((x for x in roots if x.label == "lag"), key=lambda x: x.frequency)
    flap = min((x for x in roots if x.label == "flap"), key=lambda x: x.frequency)
    return lag.real, flap.real


def test_torsional_flexibility_numbers(built):
    """The soft in-plane blade, Greenberg, at θ = 0.3: the report's lag and flap σ (elastic
    κ and rigid torsion, axes R̄ = 0 and 1, compliance R̄ = 0) are direct stability
    results, and the verdict follows from them."""
    _, _, text, numbers = built
    record = numbers["torsion_damping"]
    for variant, settings in (("R=1", {"coupling": 1.0}),
                              ("R=0", {"coupling": 0.0, "coupling_model": "axes"}),
                              ("R=0 compliance", {"coupling": 0.0,
                                                  "coupling_model": "compliance"})):
        entry = record[f"greenberg, lambda_lag=0.024, {variant}"]
        common = {"modes": QUICK.modes, "lambda_lag": 0.024, **settings}
        rigid = _lag_flap(stability("seed-eq15", 0.3, torsion="rigid", **common))
        for kappa in QUICK.kappas:
            e = entry[f"κ = {kappa:g}"]
            assert e["at"] == pytest.approx(0.3)
            flexible = _lag_flap(stability("seed-eq15", 0.3, kappa=kappa, **common))
            assert e["lag_real"] == pytest.approx(flexible[0], abs=1e-9)
            assert e["flap_real"] == pytest.approx(flexible[1], abs=1e-9)
            assert e["lag_real_rigid"] == pytest.approx(rigid[0], abs=1e-9)
            assert e["flap_real_rigid"] == pytest.approx(rigid[1], abs=1e-9)
    # axes: flexible torsion adds lag damping at every pitch; compliance R̄ = 0 removes it
    for variant in ("R=1", "R=0"):
        for kappa in QUICK.kappas:
            e = record[f"greenberg, lambda_lag=0.024, {variant}"][f"κ = {kappa:g}"]
            assert e["lag_damping_increased_fraction"] == 1.0
    for kappa in QUICK.kappas:
        e = record["greenberg, lambda_lag=0.024, R=0 compliance"][f"κ = {kappa:g}"]
        assert e["lag_damping_increased_fraction"] == 0.0
    verdicts = numbers["torsion_damping_verdict"]
    assert verdicts == {"axes": "Holds partly", "compliance": "Does not hold"}
    section = text.split("## The Results' torsional-flexibility claim")[1].split("\n## ")[0]
    assert section.lstrip().count("**Holds partly**") == 1


def test_fig2_numbers_are_the_libraries(built):
    """The report's Fig. 2 equilibria (from its stability sweep) against an equilibrium
    solved directly at each pitch, and its inflow against momentum theory at θ + φ(0.75)
    with φ(0.75) from that equilibrium's coordinates and the modes √2 sin(γ_j x)."""
    _, _, _, numbers = built
    equations = build_equations("seed-fig2", modes=QUICK.modes)
    rows = numbers["fig2"]["greenberg"]
    assert len(rows) > 5
    for row in rows[::3]:
        state = equilibria(equations, [row["theta"]])[0]
        assert row["tip_flap"] == pytest.approx(state.tip_flap, rel=1e-9, abs=1e-13)
        assert row["tip_twist"] == pytest.approx(state.tip_twist, rel=1e-9, abs=1e-13)
        phi = state.coordinates[2 * equations.nb:]
        gammas = np.pi * (np.arange(1, phi.size + 1) - 0.5)
        twist_75 = phi @ (np.sqrt(2) * np.sin(0.75 * gammas))
        assert row["induced_inflow"] == pytest.approx(momentum_inflow(row["theta"] + twist_75),
                                                      rel=1e-9)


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
            # The reported eigenvalue s makes M s² + C s + K singular (a check of the root
            # itself, not a comparison with another eigenvalue list); 1e-6 away it is not.
            st = stability(case, theta, modes=QUICK.modes, aero=aero)
            eigen = complex(record["eigen_real"], record["eigen_frequency"])
            singular = lambda s: np.linalg.svd(st.mass * s * s + st.damping * s + st.stiffness,
                                               compute_uv=False)
            values = singular(eigen)
            assert values[-1] < 1e-15 * values[0]  # measured 5e-20 to 3e-19
            values = singular(eigen + 1e-6)
            assert values[-1] > 1e-12 * values[0]  # measured 3e-11 to 1.3e-10


def test_conclusion_numbers(built):
    """Spot checks of the conclusions against direct computations."""
    _, _, _, numbers = built
    c4 = numbers["conclusion4"]["greenberg"]
    assert c4["flap_damping_ratio"] > 10 * c4["lag_damping_ratio"] > 0
    assert abs(c4["lag_real_without_drag"]) < 1e-12  # no drag: the lag mode is neutral
    # θ_crit against N, each confirmed by direct analyses on both sides (the crossing root
    # is the first lag mode, 1.19/rev, for every N).
    modes = numbers["conclusion2"]["greenberg, R=0"]
    assert sorted(modes) == ["1", "2", "3", "4"]
    for n, value in modes.items():
        assert crossing_is_confirmed(value, 1.19, modes=int(n), coupling=0.0,
                                     coupling_model="axes"), n
    drag = numbers["conclusion6"]["greenberg, R=0"]["theta_crit"]
    assert drag["0.0"] < drag["0.01"] < drag["0.02"]


@pytest.mark.parametrize("args, word", [
    (["--aero", "theodorsen"], "aero"), (["--format", "bmp"], "format"),
    (["--workers", "0"], "--workers")])
def test_report_bad_options(args, word, tmp_path):
    from hingeless.interfaces.cli import app

    result = runner.invoke(app, ["report", "--quick", "--output", str(tmp_path), *args])
    assert result.exit_code == 2
    assert result.stderr.strip().startswith("hingeless: error: ")
    assert word in result.stderr


def test_branch_names_are_the_in_vacuo_modes(built):
    """One naming everywhere (issue 7, item 8): the report's branch tables name the 2.45/rev
    root of seed-eq15 by the in-vacuo mode it continues from, 'torsion 1', as `frequencies`
    does, not by its kinetic-energy shares ('flap–torsion')."""
    _, _, text, _ = built
    section = text.split("## Greenberg against quasi-steady")[1].split("\n## ")[0]
    assert "torsion 1 2.4" in section
    assert "flap–torsion" not in section
    named = {r.name for r in stability("seed-eq15", 0.0, modes=QUICK.modes).roots
             if 2.3 < r.frequency < 2.6}
    assert named == {"torsion 1"}


def test_inflow_options_section(built):
    """The three inflow options side by side: θ_crit recomputed by the library, the rigid
    blade's quasi-static collective flap damping against the closed form (γ/8)(u + 1/9)/(u + 1)
    of docs/theory.md §8.4 (exact at θ = 0; within 0.3 % at θ ≤ 0.3 for the nearly pure flap
    root of a 3/rev lag blade, measured 0.19 %)."""
    import hingeless as h

    _, _, text, numbers = built
    assert "## Inflow that responds: frozen, quasi-static and dynamic" in text
    record = numbers["inflow_dynamics"]
    for variant, settings in (("R=0", {"coupling": 0.0}),
                              ("R=0 compliance", {"coupling": 0.0,
                                                  "coupling_model": "compliance"})):
        entries = record["theta_crit"][f"greenberg, {variant}"]
        for option in ("quasi-static", "dynamic"):
            result = h.critical_pitch("seed-eq15", modes=QUICK.modes, inflow_dynamics=option,
                                      **settings)
            expected = entries[option]["theta_crit"]
            if expected is None:
                assert result.theta_crit is None
            else:
                assert result.theta_crit == pytest.approx(expected, abs=1e-8)
    exact = record["rigid_theta_0_exact"]
    assert exact["quasi_static"] == pytest.approx(exact["closed_form"], rel=1e-10)
    assert record["rigid_largest_relative_error"] < 3e-3
    ratio = record["rigid"]["0.2"]
    assert ratio["ratio"] == pytest.approx(ratio["closed_form"], rel=3e-3)
    assert record["rigid_dynamic_between"] is True
