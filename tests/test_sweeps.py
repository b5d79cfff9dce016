"""Sweeps: the grid specification, real numbers against the single-point solvers, failed
points, the Dataset's contents and units, the ``sweep`` command and the plots.

Every grid point of an eigenvalue sweep is the continuation of
:func:`hingeless.analyses.stability.sweep` along the same θ path: a chunk of one point is bit
for bit the single-point pipeline made point after point (``segments=1``; and
:func:`hingeless.analyses.stability.analyze` at that equilibrium); the points of a larger
chunk go along θ in lockstep (:mod:`hingeless.analyses.lockstep`), equal to it to rounding
(1e-10 relative asked, ~1e-12 measured) with the same Newton iterations; θ_crit at a grid
point is :func:`hingeless.analyses.critical.search_critical_pitch` of that point's case, exactly.
"""

import json

import matplotlib
import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

import hingeless
from hingeless.studies import sweeps
from hingeless.analyses.analysis import build_equations, resolve_case
from hingeless.interfaces.cli import app
from hingeless.errors import ParameterError
from hingeless.model.parameters import Case
from hingeless.analyses.stability import analyze, label_roots, search_critical_pitch
from hingeless.analyses.stability import sweep as theta_sweep

from roots import assert_roots_close

matplotlib.use("Agg")

runner = CliRunner()
SMALL = ["--set", "modes=2"]


def run(*args):
    result = runner.invoke(app, ["sweep", *args])
    assert "Traceback" not in result.stdout + result.stderr, result.stderr
    return result


def assert_error(result, *words):
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hingeless: error: ")
    for word in words:
        assert word in lines[0], lines[0]


# --------------------------------------------------------------------------- the grid


@pytest.mark.parametrize("text, name, values", [
    ("lambda_lag=0.02:0.1:5", "lambda_lag", (0.02, 0.04, 0.06, 0.08, 0.1)),
    ("kappa=0.001,0.0018, 0.0058", "kappa", (0.001, 0.0018, 0.0058)),
    ("precone=0.1:0:3", "precone", (0.1, 0.05, 0.0)),
    ("aero=greenberg,quasi-steady", "aero", ("greenberg", "quasi-steady")),
    ("modes=2:6:3", "modes", (2, 4, 6)),
    ("coupling=1", "coupling", (1.0,)),
])
def test_parse_grid(text, name, values):
    axis = sweeps.parse_grid(text)
    assert axis.name == name
    assert axis.values == pytest.approx(values) if name != "aero" else axis.values == values
    if name == "modes":
        assert all(isinstance(v, int) for v in axis.values)


@pytest.mark.parametrize("text, words", [
    ("kapa=0.001,0.002", ["unknown parameter 'kapa'", "did you mean 'kappa'"]),
    ("kappa=", ["no values", "empty"]),
    ("kappa", ["--grid must be", "no '='"]),
    ("kappa=1:2", ["START:STOP:COUNT"]),
    ("kappa=0.001:0.002:0", ["COUNT"]),
    ("kappa=0.001:0.002:x", ["COUNT"]),
    ("kappa=a:0.002:3", ["START and STOP"]),
    ("kappa=0.001,,0.002", ["empty value"]),
    ("kappa=0.001,0.001", ["twice"]),
    ("kappa=0.001:0.001:3", ["repeated"]),
    ("kappa=-1,0.001", ["kappa must be"]),
    ("theta=0,0.1", ["--theta"]),
    ("name=a,b", ["cannot be swept"]),
    ("aero=greenberg,qs", ["aero must be one of"]),
    ("aero=0:1:3", ["names, not a range"]),
    ("modes=2.5,3", ["integers"]),
])
def test_parse_grid_rejects(text, words):
    with pytest.raises(ParameterError) as info:
        sweeps.parse_grid(text)
    for word in words:
        assert word in str(info.value)


def test_grid_from_table():
    axes, theta = sweeps.grid_from_table(
        {"kappa": [0.001, 0.0058], "lambda_lag": "0.02:0.1:3", "theta": "0:0.2:3"})
    assert [a.name for a in axes] == ["kappa", "lambda_lag"]
    assert axes[1].values == pytest.approx((0.02, 0.06, 0.1))
    assert theta == pytest.approx([0.0, 0.1, 0.2])
    with pytest.raises(ParameterError, match="list of values"):
        sweeps.grid_from_table({"kappa": 0.001})
    with pytest.raises(ParameterError, match="no values"):
        sweeps.grid_from_table({"kappa": []})


def test_inconsistent_specifications():
    case = resolve_case("seed-eq15")
    axis = sweeps.parse_grid("kappa=0.001,0.002")
    with pytest.raises(ParameterError, match="twice"):
        sweeps.make_spec(case, [axis, axis])
    with pytest.raises(ParameterError, match="empty sweep"):
        sweeps.make_spec(case, [])
    with pytest.raises(ParameterError, match="empty sweep"):
        sweeps.make_spec(case, [], critical=True)
    with pytest.raises(ParameterError, match="START < STOP"):
        sweeps.make_spec(case, [axis], critical=True, theta_range=(0.3, 0.1))
    with pytest.raises(ParameterError, match="repeated"):
        sweeps.make_spec(case, [axis], [0.1, 0.1])
    with pytest.raises(ParameterError, match="both set and swept"):
        sweeps.sweep("seed-eq15", {"kappa": [0.001]}, kappa=0.002)
    with pytest.raises(ParameterError, match="no theta axis"):
        sweeps.sweep("seed-eq15", {"kappa": [0.001]}, theta=[0.1], critical=True)
    with pytest.raises(ParameterError, match="search range of a critical sweep"):
        sweeps.sweep("seed-eq15", {"kappa": [0.001]}, theta_range=(0, 0.3))


def test_a_chunk_size_above_the_grid_is_checked_for_the_points_the_chunk_holds(monkeypatch):
    """--chunk-size 1000000 on 4 points is one chunk of 4 points (about 2 MB in lockstep),
    not refused as if it held a million (474 GB); a chunk that does not fit still is."""
    from hingeless import resources
    from hingeless.errors import ResourceError

    monkeypatch.setattr(resources, "available_memory", lambda: 1_000_000_000)
    case = resolve_case("seed-eq15")
    small = sweeps.parse_grid("kappa=0.001:0.004:4")
    spec = sweeps.make_spec(case, [small], chunk_points=10**6)
    assert spec.chunk_points == 10**6 and spec.chunks == 1
    large = sweeps.parse_grid("kappa=0.001:0.004:1000")
    monkeypatch.setattr(resources, "available_memory", lambda: 100_000_000)
    with pytest.raises(ResourceError, match="a sweep chunk of 1000 points in lockstep"):
        sweeps.make_spec(case, [large], chunk_points=10**6)


def test_spec_digest_changes_with_the_case_and_the_grid():
    case = resolve_case("seed-eq15", modes=2)
    axis = sweeps.parse_grid("kappa=0.001,0.002")
    base = sweeps.make_spec(case, [axis], [0.0, 0.1])
    assert base.digest() == sweeps.make_spec(case, [axis], [0.1, 0.0]).digest()  # sorted θ
    assert base.digest() != sweeps.make_spec(case.replace(precone=0.05), [axis],
                                             [0.0, 0.1]).digest()
    assert base.digest() != sweeps.make_spec(case, [sweeps.parse_grid("kappa=0.001")],
                                             [0.0, 0.1]).digest()


# --------------------------------------------------------------------------- real numbers


def test_every_grid_point_is_the_single_point_continuation_bit_for_bit():
    case = resolve_case("seed-eq15", modes=3)
    thetas = [0.0, 0.08, 0.2]
    ds = sweeps.sweep(case, {"kappa": [0.001, 0.0018]}, theta=thetas, chunk_points=1)
    path, start, targets = sweeps.theta_path(tuple(thetas))
    for kappa in (0.001, 0.0018):
        eqs = build_equations(case.replace(kappa=kappa))
        solved = theta_sweep(eqs, path, segments=1)  # point after point
        point = ds.sel(kappa=kappa)
        for t, index in enumerate(targets):
            st = solved[index]
            eq = st.equilibrium
            assert point.tip_flap.values[t] == eq.tip_flap
            assert point.tip_lag.values[t] == eq.tip_lag
            assert point.tip_twist.values[t] == eq.tip_twist
            assert point.induced_inflow.values[t] == eq.inflow
            assert point.iterations.values[t] == eq.iterations
            got = point["real"].values[t] + 1j * point.frequency.values[t]
            expected = st.eigenvalues.real + 1j * np.maximum(st.eigenvalues.imag, 0.0)
            assert_roots_close(got, expected, rtol=0, atol=0)  # bit for bit, in any order
            again = analyze(eqs, eq)  # the same linearization and eigen-analysis
            assert np.array_equal(again.eigenvalues, st.eigenvalues)
            # Labels and fractions are those of the Stability records; the names those of
            # the same roots named from vacuum (label_roots).
            named = label_roots(eqs, again)
            for root, name in zip(again.roots, named.roots):
                j = int(np.flatnonzero((point.frequency.values[t] == root.imag)
                                       & (point["real"].values[t] == root.real))[0])
                assert point.dominant.values[t, j] == root.label
                assert point.label.values[t, j] == name.label
                assert str(point["name"].values[j]) == name.name
                assert point.mixed.values[t, j] == root.mixed
                assert point.fractions.values[t, j].tolist() == list(root.fractions.values())


@pytest.mark.parametrize("settings", [dict(), dict(aero="steady", coupling_model="compliance"),
                                      dict(model="rigid", flap_frequency=1.15,
                                           lag_frequency=0.7)])
def test_lockstep_points_equal_the_single_point_pipeline(settings):
    """A chunk in lockstep against each point alone: 1e-10 relative, same iterations."""
    case = resolve_case("seed-eq15", modes=3, **settings)
    thetas = [0.0, 0.1, 0.25]
    grid = {"lambda_lag": [0.05, 0.12], "precone": [0.0, 0.05]}
    if settings.get("model") == "rigid":
        grid = {"lag_frequency": [0.6, 0.8], "coupling": [0.0, 0.5]}
    ds = sweeps.sweep(case, grid, theta=thetas, chunk_points=4)
    single = sweeps.sweep(case, grid, theta=thetas, chunk_points=1)
    for name in ("frequency", "real", "fractions", "tip_flap", "tip_lag", "tip_twist",
                 "induced_inflow"):
        a, b = ds[name].values, single[name].values
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        scale = np.nanmax(np.abs(b))
        assert np.nanmax(np.abs(a - b)) <= 1e-10 * scale, name
    assert np.array_equal(ds.iterations.values, single.iterations.values)
    assert np.array_equal(ds.label.values, single.label.values)


def test_a_point_failing_in_lockstep_goes_on_alone_and_fails_as_on_its_own():
    """R̄ = 0 (N = 3, Greenberg) does not converge near θ = 0.49: in a lockstep chunk that
    point leaves the batch, tries the single-point path (step halving) and fails there as
    it does alone; its partner is unaffected."""
    case = resolve_case("seed-eq15", modes=3)
    thetas = [0.0, 0.25, 0.45, 0.5]
    grid = {"coupling": [0.0, 1.0]}
    ds = sweeps.sweep(case, grid, theta=thetas, chunk_points=2)
    single = sweeps.sweep(case, grid, theta=thetas, chunk_points=1)
    assert ds.failed.values.tolist() == single.failed.values.tolist() == [True, False]
    assert np.array_equal(ds.converged.values, single.converged.values)
    a, b = ds.frequency.values, single.frequency.values
    assert np.array_equal(np.isnan(a), np.isnan(b))
    assert np.nanmax(np.abs(a - b)) <= 1e-10 * np.nanmax(np.abs(b))


def test_critical_grid_equals_critical_pitch_per_point():
    grid = {"lambda_lag": [0.1, 0.15], "precone": [0.05, 0.1]}
    ds = sweeps.sweep("seed-eq15", grid, critical=True, theta_range=(0.0, 0.3), modes=2)
    for lam in grid["lambda_lag"]:
        for pc in grid["precone"]:
            case = resolve_case("seed-eq15", modes=2, lambda_lag=lam, precone=pc)
            expected = search_critical_pitch(build_equations(case), 0.0, 0.3)
            point = ds.sel(lambda_lag=lam, precone=pc)
            assert expected.theta_crit is not None
            # A critical sweep point is critical_pitch itself: the same numbers.
            assert point.theta_crit.item() == expected.theta_crit
            assert point.label.item() == expected.label
            assert point.frequency.item() == expected.frequency
            assert point.evaluations.item() == expected.evaluations
            assert point.unstable_at_start.item() == len(expected.unstable_at_start)
    assert ds.theta_crit.attrs["units"] == "rad"


def test_failed_points_are_recorded_and_the_sweep_goes_on():
    ds = sweeps.sweep("seed-eq15", {"lambda_lag": [1e-4, 0.1]}, theta=np.linspace(0, 0.6, 7),
                      modes=2, lock_number=30.0)
    bad, good = ds.sel(lambda_lag=1e-4), ds.sel(lambda_lag=0.1)
    assert bool(bad.failed) and "did not converge" in str(bad.message.values)
    assert bad.converged.values[:4].all() and not bad.converged.values[-1]
    assert np.isnan(bad.frequency.values[-1]).all() and np.isnan(bad.tip_flap.values[-1])
    assert not bool(good.failed) and good.converged.all() and str(good.message.values) == ""
    # γ = 30 overdamps flap modes: some pairs are two real roots, so a θ may have more
    # roots than 3 N; every θ has at least 3 N.
    assert (np.isfinite(good.frequency.values).sum(axis=-1) >= 6).all()
    assert (good.frequency.values == 0.0).any()


def test_a_point_whose_case_cannot_be_built_fails_alone():
    ds = sweeps.sweep("seed-eq15", {"flap_frequency": [0.9, 1.15]}, critical=True,
                      model="rigid", lag_frequency=0.7)
    assert ds.failed.values.tolist() == [True, False]
    assert "flap_frequency must be > 1" in str(ds.message.values[0])
    eig = sweeps.sweep("seed-eq15", {"flap_frequency": [0.9, 1.15]}, theta=[0.0, 0.1],
                       model="rigid", lag_frequency=0.7)
    assert eig.failed.values.tolist() == [True, False]
    assert not eig.converged.values[0].any() and eig.converged.values[1].all()


def test_option_and_mode_count_axes():
    ds = sweeps.sweep("seed-eq15", {"aero": ["greenberg", "quasi-steady"], "modes": [2, 3]},
                      theta=[0.0, 0.1])
    assert ds.aero.values.tolist() == ["greenberg", "quasi-steady"]
    assert ds.sizes["mode"] == 9  # 3 N roots for the largest N
    small = ds.sel(modes=2)
    assert np.isfinite(small.frequency.values).sum(axis=-1).tolist() == [[6, 6], [6, 6]]
    # The first flap branch is the same branch for N = 2 and N = 3 (tracked across N).
    flap = list(ds["name"].values).index("flap 1")
    f = ds.frequency.isel(mode=flap, theta=0).values
    assert np.allclose(f[:, 0], f[:, 1], rtol=1e-2)


# --------------------------------------------------------------------------- the Dataset


def test_dataset_contents_units_and_provenance(tmp_path):
    seen = []
    out = tmp_path / "map.nc"
    ds = sweeps.sweep("seed-fig2", {"lambda_lag": [0.05, 0.1]}, theta=[0.0, 0.1], modes=2,
                      out=out, progress=lambda done, total: seen.append((done, total)))
    assert seen[0] == (0, 2) and seen[-1] == (2, 2)
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:]))
    assert ds.frequency.dims == ("lambda_lag", "theta", "mode")
    assert ds.fractions.dims == ("lambda_lag", "theta", "mode", "direction")
    for name, unit in [("frequency", "per rev"), ("real", "per rev"),
                       ("damping_ratio", "1"), ("tip_flap", "R"), ("tip_lag", "R"),
                       ("tip_twist", "rad"), ("induced_inflow", "Omega R")]:
        assert ds[name].attrs["units"] == unit
    assert ds.theta.attrs["units"] == "rad"
    assert ds.attrs["hingeless_version"] == hingeless.__version__
    case = Case.from_mapping(json.loads(ds.attrs["case"]))
    assert case == resolve_case("seed-fig2", modes=2)
    assert np.allclose(ds.fractions.sum("direction"), 1.0)
    assert (ds.damping_ratio == -ds["real"] / np.hypot(ds["real"], ds.frequency)).all()
    assert set(np.unique(ds.label.values)) <= {"lag", "flap", "torsion"}
    assert ds.converged.all() and not ds.failed.any()
    on_disk = xr.load_dataset(out)
    xr.testing.assert_identical(on_disk, ds)
    assert not (tmp_path / "map.nc.parts").exists()


def test_the_library_never_prints(capsys):
    sweeps.sweep("seed-eq15", {"kappa": [0.001, 0.002]}, theta=[0.0], modes=1)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


# --------------------------------------------------------------------------- the command


def test_command_json_and_file(tmp_path):
    out = tmp_path / "crit.nc"
    result = run(*SMALL, "--set", "precone=0.1", "--grid", "lambda_lag=0.1,0.15",
                 "--critical", "--theta", "0:0.3", "--out", str(out), "--json")
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""  # no progress bar off a terminal
    data = json.loads(result.stdout)
    assert data["kind"] == "critical" and data["points"] == 2 and data["failed"] == 0
    ds = xr.load_dataset(out)
    for record, value in zip(data["results"], ds.theta_crit.values):
        assert record["theta_crit"] == value
        assert record["label"] in ("lag", "flap", "torsion")


def test_command_text_summary():
    result = run(*SMALL, "--grid", "kappa=0.001,0.002", "--theta", "0:0.2:3")
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("case seed-eq15:")
    assert "2 grid points, 0 failed" in lines[1]
    assert "first unstable θ [rad]" in result.stdout


def test_command_reports_points_that_all_failed():
    args = ["--model", "rigid", "--set", "lag_frequency=0.7", "--grid", "flap_frequency=0.8,0.9"]
    for extra in (["--theta", "0:0.1:3"], ["--critical"]):
        result = run(*args, *extra, "--json")
        assert result.exit_code == 0, result.stderr
        data = json.loads(result.stdout)
        assert data["failed"] == 2
        assert all("flap_frequency must be > 1" in r["message"] for r in data["results"])
        text = run(*args, *extra)
        assert text.exit_code == 0 and "failed: " in text.stdout
        assert "2 grid points failed" in text.stderr


def test_command_reads_the_case_files_sweep_table(tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text('base = "seed-fig2"\nmodes = 2\n[sweep]\nkappa = [0.001, 0.0058]\n'
                    'theta = "0:0.2:3"\n')
    data = json.loads(run("--case", str(path), "--json").stdout)
    assert data["dims"] == {"kappa": 2, "theta": 3, "mode": 6, "direction": 3}
    # --grid replaces the table's axes; the table's theta still applies.
    data = json.loads(run("--case", str(path), "--grid", "precone=0,0.1", "--json").stdout)
    assert data["grid"] == {"precone": [0.0, 0.1]} and data["theta"] == [0.0, 0.1, 0.2]
    # ... so a table too large to run is not refused when --grid replaces it (it was,
    # by the table's count), and is refused when it is the grid.
    path.write_text('base = "seed-fig2"\nmodes = 2\n[sweep]\nkappa = "0.001:0.006:2000"\n'
                    'precone = "0:0.1:2000"\ntheta = "0:0.2:3"\n')
    data = json.loads(run("--case", str(path), "--grid", "precone=0,0.1", "--json").stdout)
    assert data["grid"] == {"precone": [0.0, 0.1]} and data["theta"] == [0.0, 0.1, 0.2]
    assert_error(run("--case", str(path), "--json"), "4000000 grid points", "at most 1000000")
    # ... but a name that cannot be an axis is still said.
    path.write_text('base = "seed-fig2"\nmodes = 2\n[sweep]\nkapa = [0.001, 0.002]\n')
    assert_error(run("--case", str(path), "--grid", "precone=0,0.1", "--json"),
                 "soft.toml [sweep] kapa", "did you mean 'kappa'")


@pytest.mark.parametrize("args, words", [
    (["--grid", "kapa=1"], ["did you mean 'kappa'"]),
    (["--grid", "kappa="], ["empty"]),
    ([], ["empty sweep"]),
    (["--critical"], ["empty sweep"]),
    (["--set", "kappa=0.002", "--grid", "kappa=0.001,0.003"], ["both fixed with --set"]),
    (["--model", "rigid", "--grid", "model=elastic,rigid"], ["--model"]),
    (["--vacuum", "--grid", "lock_number=0,5"], ["--vacuum"]),
    (["--grid", "kappa=1", "--grid", "kappa=2"], ["twice"]),
    (["--grid", "kappa=0.001,0.002", "--resume"], ["--resume needs --out"]),
    (["--grid", "kappa=0.001,0.002", "--workers", "0"], ["--workers"]),
    (["--grid", "kappa=0.001", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
     ["not both"]),
    (["--grid", "kappa=0.001", "--theta", "0:0.1:x"], ["--theta"]),
    (["--grid", "kappa=0.001", "--critical", "--theta", "0.3:0.1"], ["START"]),
    (["--grid", "kappa=0.001", "--chunk-size", "0"], ["--chunk-size must be an integer >= 1"]),
])
def test_command_bad_input_is_one_line_with_status_2(args, words):
    assert_error(run(*SMALL, *args), *words)


def test_command_refuses_to_overwrite_or_resume_another_sweep(tmp_path):
    out = tmp_path / "s.nc"
    base = [*SMALL, "--grid", "kappa=0.001,0.002", "--out", str(out)]
    assert run(*base).exit_code == 0
    before = out.read_bytes()
    assert_error(run(*base), "exists", "--resume")
    assert_error(run(*base, "--set", "precone=0.05", "--resume"), "different sweep",
                 "precone")
    assert out.read_bytes() == before
    # The same sweep resumed: nothing to do, the file is kept as it is.
    assert run(*base, "--resume").exit_code == 0
    assert out.read_bytes() == before
    assert_error(run(*SMALL, "--grid", "kappa=0.001", "--out", str(tmp_path / "no" / "x.nc")),
                 "does not exist")


# --------------------------------------------------------------------------- the plots


@pytest.fixture(scope="module")
def rigid_map():
    return sweeps.sweep("seed-eq15", {"lag_frequency": [0.8, 1.2, 1.4, 1.5],
                                      "coupling": [0.0, 0.2]},
                        critical=True, model="rigid", flap_frequency=1.15)


def test_critical_map_and_boundary_curves(rigid_map, tmp_path):
    import matplotlib.pyplot as plt

    from hingeless.plots import maps

    drawn = maps.critical_map(rigid_map)
    assert drawn["mesh"].get_array().size == rigid_map.theta_crit.size
    labels = [line.get_label() for line in drawn["markers"]]
    assert labels == ["lag unstable", "no crossing in the range"]
    crossing = np.isfinite(rigid_map.theta_crit.values).sum()
    assert len(drawn["markers"][0].get_xdata()) == crossing
    outlined = maps.critical_map(rigid_map, markers=False)
    assert [t.get_text() for t in outlined["labels"]] == ["lag unstable"]
    lines = maps.boundary_curves(rigid_map, "lag_frequency", "coupling")
    assert [line.get_label() for line in lines[:1]] == ["coupling = 0"]
    lines = maps.classical_plot(rigid_map)
    assert np.allclose(lines[0].get_xdata(), rigid_map.rotating_lag_frequency.isel(coupling=0))
    assert "lag frequency" in lines[0].axes.get_xlabel()
    lines[0].figure.savefig(tmp_path / "classical.png")
    assert (tmp_path / "classical.png").stat().st_size > 0
    plt.close("all")
    with pytest.raises(ParameterError, match="critical"):
        maps.branch_plot(rigid_map)


def test_critical_map_notes_what_blank_cells_mean(rigid_map):
    """The caption under the map says a blank cell is stable over the θ range searched
    (naming it), and, only when a point failed, that the red X is a failed point."""
    import matplotlib.pyplot as plt

    from hingeless.plots import maps

    start, stop = rigid_map.attrs["theta_range"]
    assert (start, stop) == (0.0, 0.6)
    for markers in (True, False):
        drawn = maps.critical_map(rigid_map, markers=markers)
        texts = [t.get_text() for t in drawn["note"].axes.texts]
        assert drawn["note"].get_text() in texts
        assert drawn["note"].get_text() == (
            "blank: stable over the whole range searched, θ = 0–0.6 rad"
            " (no crossing up to 0.6 rad)")
        assert not any("failed" in t for t in texts)
        plt.close("all")
    broken = rigid_map.copy(deep=True)
    first = {"lag_frequency": 0, "coupling": 0}
    broken["failed"][first] = True
    broken["theta_crit"][first] = np.nan
    drawn = maps.critical_map(broken, markers=False)
    lines = drawn["note"].get_text().splitlines()
    assert lines[0].startswith("blank: stable over the whole range searched, θ = 0–0.6 rad")
    assert lines[1].startswith("red X: failed")
    assert [m.get_label() for m in drawn["markers"]] == ["failed"]
    assert len(drawn["markers"][0].get_xdata()) == 1
    # Every point crosses: no blank cell, no caption.
    crossing = rigid_map.sel(lag_frequency=[1.4, 1.5])
    assert np.isfinite(crossing.theta_crit).all()
    assert maps.blank_cells_note(crossing) == ""
    assert maps.critical_map(crossing)["note"] is None
    filtered = rigid_map.assign_attrs(band="2:10", min_growth=1e-3)
    assert "stable in the roots counted (frequency band 2:10 per rev, Re s > 0.001 per rev)" \
        in maps.blank_cells_note(filtered)
    plt.close("all")


def test_stability_map_and_branch_plot():
    import matplotlib.pyplot as plt

    from hingeless.plots import maps

    ds = sweeps.sweep("seed-eq15", {"lag_frequency": [1.1, 1.2, 1.3]},
                      theta=np.linspace(0.0, 0.4, 5), model="rigid", flap_frequency=1.15)
    drawn = maps.stability_map(ds)
    assert drawn["mesh"].get_array().shape == (5, 3)
    lines = maps.branch_plot(ds.sel(lag_frequency=1.2), quantity="real")
    assert [line.get_label() for line in lines[:2]] == list(ds["name"].values)
    with pytest.raises(ParameterError, match="select one"):
        maps.branch_plot(ds)
    plt.close("all")


def test_progress_bar_shows_rate_and_time_left(monkeypatch, capsys):
    import itertools
    import types

    from hingeless.interfaces import cli_sweep
    from hingeless.interfaces.cli_sweep import ProgressBar

    clock = itertools.chain([0.0, 0.0, 2.0], itertools.repeat(10.0))
    monkeypatch.setattr(cli_sweep, "time", types.SimpleNamespace(monotonic=lambda: next(clock)))
    bar = ProgressBar(True)
    bar(0, 10)
    bar(5, 10)
    bar.close()
    err = capsys.readouterr().err
    assert "5/10 points" in err and "2.5 points/s" in err and "ETA 0:02" in err
    assert err.endswith("\n")
    quiet = ProgressBar(False)
    quiet(1, 10)
    quiet.close()
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("theta, words", [
    ("0.6:0.1", ["--theta for sweep --critical is the search range", "START 0.6 >= STOP 0.1"]),
    ("0.1", ["--theta for sweep --critical is the search range", "'0.1'"]),
])
def test_critical_search_range_errors_name_the_sweep(tmp_path, theta, words):
    """The search range of ``sweep --critical`` is refused in its own name (it read
    "--theta for flutter")."""
    result = run("--critical", *SMALL, "--grid", "lambda_lag=0.1", "--theta", theta,
                 "--out", str(tmp_path / "x.nc"))
    assert_error(result, *words)
    assert "flutter" not in result.stderr


def test_critical_sweep_refuses_too_wide_a_range_before_solving(tmp_path):
    """A search range too wide for the scan grid: one line, exit 2, before any point is
    solved (it was an OverflowError traceback, with a partial sweep left behind)."""
    result = run("--critical", *SMALL, "--grid", "lambda_lag=0.1", "--theta",
                 "-1e308:1e308", "--out", str(tmp_path / "x.nc"))
    assert_error(result, "theta range", "too wide", "at most 10000")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("critical, theta", [(False, "0:1e308:3"),
                                              (True, "1000000000:1000000001")])
def test_sweep_refuses_too_far_a_pitch_before_solving(tmp_path, critical, theta):
    """θ (or the start of the search range) beyond the continuation's reach: one line,
    exit 2, no partial sweep (an OverflowError traceback; with --critical, every point
    "failed")."""
    result = run(*(["--critical"] if critical else []), *SMALL, "--grid", "lambda_lag=0.1",
                 "--theta", theta, "--out", str(tmp_path / "x.nc"))
    assert_error(result, "too far for the continuation from theta = 0")
    assert list(tmp_path.iterdir()) == []


def test_default_chunks_eigen_32_critical_256_and_at_least_four():
    """Eigenvalue sweeps chunk by LOCKSTEP_CHUNK (the batched arrays' cache size), critical
    sweeps by CRITICAL_CHUNK (carried CRITICAL_WINDOW at a time, a finished point making
    room for the next), both into at least about four chunks for the workers."""
    case = resolve_case("seed-eq15", modes=2)
    big = [sweeps.parse_grid("lambda_lag=0.02:0.2:40"), sweeps.parse_grid("kappa=0.001:0.006:40")]
    assert sweeps.make_spec(case, big, [0.0, 0.1]).chunk_points == sweeps.LOCKSTEP_CHUNK == 32
    assert sweeps.make_spec(case, big, critical=True).chunk_points == sweeps.CRITICAL_CHUNK == 256
    from hingeless.analyses.lockstep import CRITICAL_WINDOW
    assert CRITICAL_WINDOW == sweeps.CRITICAL_CHUNK  # a chunk's searches carried whole
    small = [sweeps.parse_grid("lambda_lag=0.02:0.2:6"), sweeps.parse_grid("kappa=0.001:0.006:6")]
    assert sweeps.make_spec(case, small, critical=True).chunk_points == 9
    # A small eigenvalue sweep: chunks of at least MIN_LOCKSTEP_CHUNK (16) points where the
    # grid has them, in equal parts (its lockstep stacks' fixed cost spread over more points).
    assert sweeps.make_spec(case, small, [0.0, 0.1]).chunk_points == 12  # 36 points: 3 of 12
    for size, chunk in [(1, 1), (10, 10), (16, 16), (17, 9), (31, 16), (48, 16), (49, 13),
                        (64, 16), (100, 25), (200, 32)]:
        axis = [sweeps.parse_grid(f"lambda_lag=0.02:0.2:{size}")]
        assert sweeps.make_spec(case, axis, [0.0]).chunk_points == chunk, size


class _ValueChecks:
    """Counts the grid values laid out and checked (one Case each: ~0.04 ms, so 10^5
    values of two axes were ~8 s before a grid of 10^10 points was refused)."""

    def __init__(self, monkeypatch):
        from hingeless.studies import grid

        self.checked = 0
        original = grid._axis_values

        def counted(name, values, where):
            self.checked += len(values)
            return original(name, values, where)

        monkeypatch.setattr(grid, "_axis_values", counted)


@pytest.mark.parametrize("source", ["cli", "table", "library"])
def test_too_large_a_grid_is_refused_before_any_value_is_checked(tmp_path, monkeypatch,
                                                                 source):
    """The count is checked first: --grid, a case file's [sweep] table and the library's
    grid= are refused with the grid's size and the limit, no value laid out or checked."""
    from hingeless.studies import grid

    laid_out = []
    layout = grid._range_layout
    monkeypatch.setattr(grid, "_range_layout", lambda *a: laid_out.append(a) or layout(*a))
    checks = _ValueChecks(monkeypatch)
    expected = "10000000000 grid points (100000 x 100000); at most 1000000"
    if source == "cli":
        assert_error(run("--critical", "--grid", "lambda_lag=0.02:0.2:100000", "--grid",
                         "kappa=0.001:0.006:100000", "--out", str(tmp_path / "F.nc")),
                     "--grid: " + expected)
        assert list(tmp_path.iterdir()) == []
    elif source == "table":
        with pytest.raises(ParameterError) as caught:
            sweeps.grid_from_table({"lambda_lag": "0.02:0.2:100000",
                                    "kappa": "0.001:0.006:100000"}, "big.toml [sweep]")
        assert str(caught.value) == "big.toml [sweep]: " + expected
    else:
        with pytest.raises(ParameterError) as caught:
            hingeless.sweep("seed-eq15", {"lambda_lag": np.linspace(0.02, 0.2, 100000),
                                          "kappa": "0.001:0.006:100000"}, critical=True)
        assert str(caught.value) == "grid: " + expected
    assert checks.checked == 0 and laid_out == []
    # An unknown name among the axes is said first (the fix the user needs before any).
    with pytest.raises(ParameterError, match="unknown parameter 'lamda_lag'; did you mean"):
        grid.parse_grids(["lamda_lag=0.02:0.2:100000", "kappa=0.001:0.006:100000"])
    assert checks.checked == 0


def test_a_large_allowed_grid_still_checks_every_value(monkeypatch):
    """At the limit (1000 x 1000) every value is laid out and checked, as one axis alone:
    the values are parse_grid's, a bad one anywhere is refused."""
    from hingeless.studies import grid
    from hingeless.validation import decimal_range

    checks = _ValueChecks(monkeypatch)
    axes = grid.parse_grids(["lambda_lag=0.02:0.2:1000", "kappa=0.001:0.006:1000"])
    assert checks.checked == 2000
    assert axes[0].values == tuple(decimal_range(0.02, 0.2, 1000))
    assert axes == [grid.parse_grid("lambda_lag=0.02:0.2:1000"),
                    grid.parse_grid("kappa=0.001:0.006:1000")]
    spec = sweeps.make_spec(resolve_case("seed-eq15", modes=2), axes, critical=True)
    assert spec.size == grid.MAX_SWEEP_POINTS
    with pytest.raises(ParameterError, match="kappa"):  # the last value of 1000 < 0
        grid.parse_grids(["lambda_lag=0.02:0.2:1000", "kappa=0.006:-0.000006:1000"])
    values = ",".join(["0.1"] + [f"{0.02 + 1e-4 * k:.4f}" for k in range(998)] + ["-1"])
    with pytest.raises(ParameterError, match="lambda_lag"):  # the last of a 1000-value list
        grid.parse_grids([f"lambda_lag={values}", "kappa=0.001:0.006:1000"])
    axes, _ = sweeps.grid_from_table({"lambda_lag": "0.02:0.2:1000",
                                      "kappa": list(axes[1].values)}, "f.toml [sweep]")
    assert [len(axis) for axis in axes] == [1000, 1000]


@pytest.mark.parametrize("entry, said", [
    ('theta = "a:b:c"', "[sweep] theta: must be 'START:STOP:COUNT' or a list of values: START "
                        "and STOP must be numbers (in 'a:b:c')"),
    ('kappa = "0.001:0.002:0"', "[sweep] kappa: must be 'START:STOP:COUNT' or a list of "
                                "values: COUNT must be an integer from 1 to 1000000 (in "
                                "'0.001:0.002:0')"),
])
def test_a_bad_range_in_the_sweep_table_names_the_table(tmp_path, entry, said):
    """A malformed range of a case file's [sweep] table is named by the file and its
    entry, not as a --grid option the user did not give."""
    case = tmp_path / "t.toml"
    case.write_text(f'modes = 1\n[sweep]\nlambda_lag = [0.1]\n{entry}\n')
    assert_error(run("--case", str(case)), f"hingeless: error: {case} {said}")
    assert "--grid" not in run("--case", str(case)).stderr
