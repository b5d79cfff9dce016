"""Reliability: bad output paths, bad schedulers, too many workers, results outside the
model's validity, the Python API's argument checks, and the small consistency fixes
(issue 7, items 3-7 and 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hingeless as h
from hingeless.errors import ParameterError


# --------------------------------------------------------------------------- item 7: API


def test_documented_module_functions_are_not_shadowed():
    import hingeless.analyses.equilibrium
    import hingeless.analyses.stability

    assert h.stability is hingeless.analyses.stability
    assert h.equilibrium is hingeless.analyses.equilibrium
    assert callable(h.stability.sweep)  # named in docs/sweeps.md
    assert callable(h.stability.search_critical_pitch)
    assert callable(h.equilibrium.solve_equilibrium)
    state = h.equilibrium_at("seed-eq15", 0.1, modes=2)
    roots = h.stability_at("seed-eq15", 0.1, modes=2)
    assert state.theta == 0.1 and roots.theta == 0.1


@pytest.mark.parametrize("function, arguments, name", [
    ("equilibrium_at", {"theta": math.nan}, "theta"),
    ("equilibrium_at", {"theta": math.inf}, "theta"),
    ("equilibrium_at", {"theta": [0.1, 0.2]}, "theta"),
    ("equilibrium_at", {"theta": "0.1"}, "theta"),
    ("stability_at", {"theta": math.nan}, "theta"),
    ("stability_sweep", {"thetas": [0.1, math.nan]}, "thetas[1]"),
    ("stability_sweep", {"thetas": "0:0.1:2"}, "thetas"),
    ("frequencies", {"theta": -math.inf}, "theta"),
    ("critical_pitch", {"start": math.nan}, "start"),
    ("simulate", {"theta": math.nan}, "theta"),
    ("simulate", {"theta": [0.1]}, "theta"),
    ("simulate", {"theta": 0.1, "disturbance": "tip_lag=0.001"}, "disturbance"),
    ("simulate", {"theta": 0.1, "disturbance": [("tip_lag", 0.001)]}, "disturbance"),
    ("simulate", {"theta": 0.1, "disturbance": {"tip_lag": "big"}}, "disturbance tip_lag"),
    ("simulate", {"theta": 0.1, "rtol": "tight"}, "rtol"),
    ("sweep", {"grid": {"kappa": [0.001, 0.002]}, "theta": "a"}, "theta"),
    ("sweep", {"grid": {"kappa": [0.001, 0.002]}, "theta": [0.1, "x"]}, "theta[1]"),
])
def test_python_api_arguments_are_parameter_errors(function, arguments, name):
    with pytest.raises(ParameterError, match=r"^" + name.replace("[", r"\[").replace("]", r"\]")):
        getattr(h, function)("seed-eq15", modes=1, **arguments)


def test_python_api_accepts_numpy_pitch_values():
    states = h.equilibria(h.build_equations("seed-eq15", modes=1), np.array([0.0, 0.1]))
    assert [s.theta for s in states] == [0.0, 0.1]
    assert h.equilibrium_at("seed-eq15", np.float64(0.1), modes=1).theta == 0.1


# --------------------------------------------------------------------------- CLI helpers

from hingeless.interfaces.cli import app  # noqa: E402

from cli_run import run, runner  # noqa: E402


def assert_error(result, *words: str) -> None:
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hingeless: error: "), lines[0]
    for word in words:
        assert word in lines[0], lines[0]


@pytest.fixture
def no_computing(monkeypatch):
    """Fail the test if a simulation, a sweep or a report starts computing."""
    import hingeless.studies.seed_report
    import hingeless.analyses.response
    import hingeless.studies.sweeps

    def forbidden(*args, **kwargs):
        raise AssertionError("computed before the output path was checked")

    monkeypatch.setattr(hingeless.analyses.response, "simulate_equations", forbidden)
    monkeypatch.setattr(hingeless.studies.sweeps, "run_sweep", forbidden)
    monkeypatch.setattr(hingeless.studies.sweeps, "run_sweep_plain", forbidden)
    monkeypatch.setattr(hingeless.studies.seed_report, "build_report", forbidden)


# --------------------------------------------------------------------------- item 3: outputs


def _bad_paths(tmp_path, name):
    regular = tmp_path / "a-file"
    regular.write_text("x")
    paths = [(str(tmp_path / "missing" / name), "does not exist"),
             (str(regular / name), "not a directory")]
    if Path("/proc").is_dir():  # not writable, even for root
        paths.append((f"/proc/{name}", "not writable"))
    return paths


from pathlib import Path  # noqa: E402


@pytest.mark.parametrize("option, name", [("--output", "x.nc"), ("--output", "x.csv"),
                                          ("--plot", "x.png")])
def test_simulate_checks_output_paths_before_computing(tmp_path, no_computing, option, name):
    for path, words in _bad_paths(tmp_path, name):
        assert_error(run("simulate", "--set", "modes=1", option, path), option, words)
    folder = tmp_path / ("folder" + name[1:])
    folder.mkdir()
    assert_error(run("simulate", "--set", "modes=1", option, str(folder)), option,
                 "is a directory")


def test_sweep_checks_out_before_computing(tmp_path, no_computing):
    for path, words in _bad_paths(tmp_path, "map.nc"):
        assert_error(run("sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002",
                         "--out", path), "--out", words)


ISOTROPIC_ROTOR = str(Path(__file__).parents[1] / "examples" / "ground-resonance-isotropic.toml")


@pytest.mark.parametrize("command", [
    ("sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002"),
    ("rotor", "--case", ISOTROPIC_ROTOR, "--rpm", "200:250:2", "--grid", "support_damping=0,1"),
    ("campbell", "--set", "modes=1", "--speed", "0:1:2"),
])
@pytest.mark.parametrize("name", ["map.csv", "map", "map.nc4", "map.nc.txt", ".nc"])
def test_every_netcdf_out_must_end_in_nc(tmp_path, monkeypatch, no_computing, command, name):
    """One rule for every --out that writes NetCDF (sweep, rotor --grid, campbell): the name
    ends in .nc (any case), else one line naming --out and .nc, status 2, before anything is
    computed or written."""
    import hingeless.interfaces.cli_campbell
    import hingeless.studies.rotor_map

    def forbidden(*args, **kwargs):
        raise AssertionError("computed before --out was checked")
    monkeypatch.setattr(hingeless.studies.rotor_map, "rotor_map", forbidden)
    monkeypatch.setattr(hingeless.interfaces.cli_campbell, "campbell", forbidden)
    path = tmp_path / name
    assert_error(run(*command, "--out", str(path)), "--out must end in .nc", repr(str(path)))
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(AssertionError, match="computed before"):  # .NC passes the check
        runner.invoke(app, [*command, "--out", str(tmp_path / "MAP.NC")],
                      catch_exceptions=False)


def test_report_checks_its_folder_before_computing(tmp_path, no_computing):
    regular = tmp_path / "report.md"
    regular.write_text("x")
    assert_error(run("report", "--quick", "--output", str(regular)), "--output",
                 "not a folder")
    assert_error(run("report", "--quick", "--output", str(regular / "sub")), "--output")
    full = tmp_path / "full"
    full.mkdir()
    (full / "report.md").write_text("old")
    assert_error(run("report", "--quick", "--output", str(full)), "--overwrite")
    assert (full / "report.md").read_text() == "old"


def test_report_overwrite_is_allowed_when_asked(tmp_path, monkeypatch):
    import hingeless.studies.seed_report

    calls = []

    class Done:
        markdown = tmp_path / "report.md"
        figures = ()
        elapsed = 0.0

    monkeypatch.setattr(hingeless.studies.seed_report, "build_report",
                        lambda output, **kw: calls.append(output) or Done())
    (tmp_path / "report.md").write_text("old")
    result = run("report", "--quick", "--output", str(tmp_path), "--overwrite")
    assert result.exit_code == 0, result.stderr
    assert calls == [tmp_path]
    result = run("report", "--quick", "--output", str(tmp_path / "new" / "deeper"))
    assert result.exit_code == 0, result.stderr


def test_output_checks_of_the_library(tmp_path):
    from hingeless.validation import check_output_directory, check_output_file

    assert check_output_file(tmp_path / "x.nc", "out") == tmp_path / "x.nc"
    (tmp_path / "x.nc").write_text("")
    with pytest.raises(ParameterError, match="exists"):
        check_output_file(tmp_path / "x.nc", "out", overwrite=False)
    with pytest.raises(ParameterError, match="not a folder"):
        check_output_directory(tmp_path / "x.nc", "out")
    assert check_output_directory(tmp_path / "a" / "b", "out") == tmp_path / "a" / "b"
    assert not (tmp_path / "a").exists()  # checking creates nothing
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.nc"]  # no probe left behind


# --------------------------------------------------------------------------- item 4: scheduler


@pytest.fixture
def http_server():
    import http.server
    import threading

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.mark.parametrize("scheme", ["tcp://", ""])
def test_scheduler_that_is_a_web_server_fails_fast_in_one_line(http_server, tmp_path, scheme):
    import time

    pytest.importorskip("distributed")
    address = f"{scheme}{http_server}"
    started = time.monotonic()
    result = run("sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002",
                 "--scheduler", address, "--connect-timeout", "1",
                 "--out", str(tmp_path / "x.nc"))
    assert time.monotonic() - started < 15
    assert_error(result, "dask scheduler", address)
    assert not (tmp_path / "x.nc.parts").exists()


def test_scheduler_check_accepts_only_a_scheduler():
    distributed = pytest.importorskip("distributed")
    from hingeless.studies.scheduler import scheduler_problem

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None,  # and no fixed port (8787):
                                  scheduler_kwargs={"dashboard_address": ":0"}) as cluster:
        assert scheduler_problem(cluster.scheduler_address, 5) is None
        worker = next(iter(cluster.workers.values())).address
        assert "not a dask scheduler" in scheduler_problem(worker, 5)
    assert "not a valid address" in scheduler_problem("http://127.0.0.1:1", 1)


# --------------------------------------------------------------------------- item 5: workers


@pytest.fixture
def recorded_pools(monkeypatch):
    """Replace the local process pool by threads, recording how many workers were asked."""
    import concurrent.futures as cf

    import hingeless.studies.execution

    asked = []

    def pool(workers):
        asked.append(workers)
        return cf.ThreadPoolExecutor(max_workers=workers)

    monkeypatch.setattr(hingeless.studies.execution, "process_pool", pool)
    return asked


def test_library_caps_workers_at_the_chunks_and_warns(recorded_pools):
    from hingeless.errors import HingelessWarning
    from hingeless.studies.sweeps import sweep

    with pytest.warns(HingelessWarning, match="workers=1000 capped at 3"):
        ds = sweep("seed-eq15", {"kappa": [0.001, 0.002, 0.003]}, critical=True,
                   theta_range=(0.0, 0.05), modes=1, chunk_points=1, workers=1000)
    assert recorded_pools == [3]
    assert ds.sizes["kappa"] == 3


def test_cli_caps_workers_and_says_so(recorded_pools):
    result = run("sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002,0.003",
                 "--critical", "--theta", "0:0.05", "--chunk-size", "1", "--workers", "1000")
    assert result.exit_code == 0, result.stderr
    assert recorded_pools == [3]
    assert "--workers 1000 capped at 3" in result.stderr
    assert "--chunk-size" not in result.stderr  # it was given


def test_cli_capping_the_default_chunks_says_how_to_get_more(recorded_pools):
    result = run("sweep", "--set", "modes=1", "--grid", "kappa=0.001:0.003:12",
                 "--theta", "0:0.05:2", "--workers", "2")
    assert result.exit_code == 0, result.stderr
    assert recorded_pools == []  # one chunk: run in this process
    assert ("--workers 2 capped at 1: the sweep has 1 chunk (tasks) of 12 points; a smaller"
            " --chunk-size makes more") in result.stderr


def test_a_store_that_cannot_be_opened_is_the_error_alone_without_the_capped_note(
        recorded_pools, tmp_path):
    # The store is checked before the --workers note is said: a refused --out or --resume
    # is one line, and a finished file resumed computes nothing, so it caps nothing.
    out = str(tmp_path / "s.nc")
    sweep = ["sweep", "--set", "modes=1", "--grid", "kappa=0.001:0.003:3", "--critical",
             "--theta", "0:0.05", "--chunk-size", "1", "--workers", "1000"]
    result = run(*sweep, "--out", out, "--resume")
    assert result.exit_code == 2
    assert result.stderr == (f"hingeless: error: --resume: nothing to resume at {out} (no "
                             f"chunks in {out}.parts and no finished file); run without "
                             "--resume to start\n")
    assert run(*sweep, "--out", out).exit_code == 0
    assert recorded_pools == [3]
    for other, said in (([], "exists: add --resume"),
                        (["--resume", "--set", "lambda_lag=0.12"], "a different sweep")):
        result = run(*sweep, *other, "--out", out)
        assert result.exit_code == 2
        lines = result.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("hingeless: error: "), lines
        assert said in lines[0]
    result = run(*sweep, "--out", out, "--resume")
    assert result.exit_code == 0, result.stderr
    assert result.stderr == (f"hingeless: resuming {out}: 3 of 3 grid points are done and "
                             "reused\n")
    assert recorded_pools == [3]  # nothing computed again


# --------------------------------------------------------------------------- item 6: validity


def test_equilibrium_outside_validity_is_flagged_in_text_and_json():
    import json

    result = run("equilibrium", "--theta", "1.5", "--set", "modes=2")
    assert result.exit_code == 0
    warning = [line for line in result.stderr.splitlines() if "warning" in line]
    assert len(warning) == 1 and "range of validity" in warning[0] and "|tip v|" in warning[0]
    result = run("equilibrium", "--theta", "0:1.5:4", "--set", "modes=2", "--json")
    assert json.loads(result.stdout)["outside_validity"] == [False, False, True, True]
    assert "2 pitch angles" in result.stderr
    quiet = run("stability", "--theta", "0.2", "--set", "modes=2", "--json")
    assert quiet.stderr == "" and json.loads(quiet.stdout)["outside_validity"] == [False]
    flagged = run("frequencies", "--theta", "1.5", "--set", "modes=2", "--json")
    assert json.loads(flagged.stdout)["outside_validity"] is True
    assert "range of validity" in flagged.stderr


def test_sweep_dataset_and_response_flag_validity():
    from hingeless.studies.sweeps import sweep

    ds = sweep("seed-eq15", {"kappa": [0.001, 0.002]}, theta=[0.0, 1.5], modes=2)
    assert ds.outside_validity.dims == ("kappa", "theta")
    assert ds.outside_validity.values.tolist() == [[False, True], [False, True]]
    response = h.simulate("seed-eq15", 1.5, {"tip_lag": 1e-3}, duration=0.2, modes=1)
    assert response.outside_validity and response.to_dict()["outside_validity"] is True
    assert response.to_dataset().attrs["outside_validity"] == 1


@pytest.mark.parametrize("setting, words", [
    ("lock_number=50", ["lock_number", "<= 30"]),
    ("kappa=1e300", ["kappa", "<= 1e+06"]),
    ("lambda_flap=1e30", ["lambda_flap", "<= 1e+06"]),
    ("lambda_lag=2e6", ["lambda_lag", "<= 1e+06"]),
])
def test_unphysical_parameters_are_rejected_with_the_range(setting, words):
    assert_error(run("stability", "--set", setting), *words)


def test_disturbance_above_the_bound_is_an_error():
    assert_error(run("simulate", "--set", "modes=1", "--disturb", "tip_lag=10"), "bound")


def test_library_disturbance_above_the_bound_is_an_error():
    with pytest.raises(ParameterError, match="amplitude bound 0.01"):
        h.simulate("seed-eq15", 0.1, {"tip_flap": 0.02}, amplitude_bound=0.01, modes=1)


# --------------------------------------------------------------------------- item 9


@pytest.mark.parametrize("args, words", [
    (["stability", "--model", "flexible"], ["--model", "'flexible'", "'elastic', 'rigid'"]),
    (["frequencies", "--bogus"], ["No such option: --bogus"]),
    (["nonsense"], ["No such command 'nonsense'"]),
    (["simulate", "--duration"], ["--duration", "requires an argument"]),
    (["simulate", "--samples", "many"], ["--samples"]),
])
def test_option_parser_errors_are_one_line(args, words):
    result = run(*args)
    assert_error(result, *words)
    assert "Usage:" not in result.stderr and "Value error" not in result.stderr


def test_option_parser_errors_in_a_subprocess():
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "hingeless", "stability", "--model", "wood"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith("hingeless: error: Invalid value for '--model'")
    assert len(done.stderr.strip().splitlines()) == 1


def test_repeated_set_key_is_an_error():
    assert_error(run("stability", "--set", "kappa=0.002", "--set", "kappa=0.003"),
                 "--set kappa", "twice")
    assert_error(run("sweep", "--set", "modes=1", "--set", "modes=2", "--grid",
                     "kappa=0.001,0.002"), "--set modes", "twice")


def test_case_file_with_a_byte_order_mark(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbfmodes = 2\nkappa = 0.002\n")
    case = h.load_case(str(path))
    assert case.options.modes == 2 and case.blade.kappa == 0.002
    result = run("equilibrium", "--case", str(path))
    assert result.exit_code == 0 and result.stdout.startswith("case bom:")


def test_rigid_blade_frequencies_with_the_elastic_model_are_an_error():
    assert_error(run("stability", "--set", "flap_frequency=1.1"), "flap_frequency",
                 "rigid")
    assert_error(run("stability", "--case", "seed-eq15", "--set", "lag_frequency=0.7",
                     "--model", "elastic"), "lag_frequency")
    with pytest.raises(ParameterError, match="^flap_frequency is a parameter of the rigid"):
        h.stability_at("seed-eq15", 0.0, flap_frequency=1.1, modes=1)
    rigid = run("stability", "--set", "flap_frequency=1.1", "--model", "rigid")
    assert rigid.exit_code == 0 and "ω_β=1.1" in rigid.stdout


def test_simulation_reports_progress_in_revolutions():
    calls = []
    response = h.simulate("seed-eq15", 0.1, {"tip_lag": 1e-3}, duration=1.5, modes=1,
                          progress=lambda done, total: calls.append((done, total)))
    assert response.success and len(calls) > 3
    assert all(total == 1.5 for _, total in calls)
    done = [d for d, _ in calls]
    assert done == sorted(done) and done[-1] == 1.5 and 0 < done[0] < 1.5
    linear = []
    h.simulate("seed-eq15", 0.1, duration=1, modes=1, linearized=True,
               progress=lambda d, t: linear.append(d))
    assert linear[-1] == 1 and len(linear) > 10


def test_cli_simulate_draws_progress_on_a_terminal(monkeypatch):
    import hingeless.interfaces.cli_response

    monkeypatch.setattr(hingeless.interfaces.cli_response, "_interactive", lambda: True)
    result = run("simulate", "--set", "modes=1", "--duration", "1")
    assert result.exit_code == 0
    assert "integrating" in result.stderr and "1.00/1 rev" in result.stderr


@pytest.mark.parametrize("args, words", [
    (["--samples", "100000000"], ["--samples must be an integer", "3600"]),
    (["--samples", "3600", "--duration", "1000"], ["at most 2,000,000"]),
])
def test_cli_simulate_rejects_absurd_samples(args, words):
    assert_error(run("simulate", "--set", "modes=1", *args), *words)


def test_interrupted_sweep_says_what_is_kept_and_resume_says_what_it_reused(tmp_path,
                                                                            monkeypatch):
    import hingeless.interfaces.cli_sweep

    out = tmp_path / "s.nc"
    args = ["sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002,0.003,0.004",
            "--critical", "--theta", "0:0.05", "--chunk-size", "1", "--out", str(out)]
    real = hingeless.interfaces.cli_sweep.ProgressBar.__call__

    def stop_after_two(self, done, total):
        real(self, done, total)
        if done >= 2:
            raise KeyboardInterrupt

    monkeypatch.setattr(hingeless.interfaces.cli_sweep.ProgressBar, "__call__", stop_after_two)
    result = run(*args)
    assert result.exit_code == 130
    assert ("interrupted: 2 of 4 chunks (2 of 4 grid points) are kept in "
            f"{out}.parts") in result.stderr and "--resume" in result.stderr
    monkeypatch.setattr(hingeless.interfaces.cli_sweep.ProgressBar, "__call__", real)
    # Damage one kept chunk: the resume names it and computes it again.
    chunk = sorted((tmp_path / "s.nc.parts").glob("chunk-*.npz"))[0]
    chunk.write_bytes(b"not a chunk")
    result = run(*args, "--resume")
    assert result.exit_code == 0, result.stderr
    assert f"1 damaged chunk in {out}.parts ({chunk.name}) will be computed again" in \
        result.stderr
    assert "1 of 4 grid points are done and reused" in result.stderr
    assert out.exists()


def test_grid_and_theta_ranges_hold_the_decimal_values_typed():
    from hingeless.interfaces.cli import parse_theta
    from hingeless.studies.sweeps import parse_grid, sweep

    axis = parse_grid("lambda_lag=0.02:0.2:19")
    assert axis.values[1] == 0.03 and axis.values[2] == 0.04 and axis.values[-1] == 0.2
    # Values that are not short decimals stay numpy.linspace's.
    assert list(parse_grid("lag_frequency=0.6:1.5:24").values) == list(
        np.linspace(0.6, 1.5, 24))
    # The θ axis is numpy.linspace's, the same from --theta, a [sweep] table or Python.
    assert parse_theta("0:0.3:13")[0] == list(np.linspace(0.0, 0.3, 13))
    ds = sweep("seed-eq15", {"lag_frequency": "0.7:1.0:4"}, theta=0.0,
               critical=False, model="rigid", flap_frequency=1.15, modes=1)
    assert float(ds.sel(lag_frequency=0.8).lag_frequency) == 0.8


def test_branch_plot_limits_frequencies_and_keeps_the_legend_off_the_data():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hingeless.plots import maps
    from hingeless.studies.sweeps import sweep

    ds = sweep("seed-eq15", {"kappa": [0.001, 0.002]}, theta=[0.0, 0.1], modes=3)
    point = ds.sel(kappa=0.002)
    lines = maps.branch_plot(point)
    ax = lines[0].axes
    drawn = [line for line in lines if line.get_linestyle() == "-"]
    lowest = point.frequency.min("theta").values
    assert len(drawn) == int((lowest <= 4.0).sum()) < ds.sizes["mode"]
    assert ax.get_ylim() == (0.0, 4.0)
    everything = maps.branch_plot(point, max_frequency=None)
    assert len([line for line in everything if line.get_linestyle() == "-"]) == \
        ds.sizes["mode"]
    legend = ax.get_legend()
    assert legend.get_bbox_to_anchor().x0 >= ax.get_window_extent().x1  # beside the axes
    assert ax.get_xlabel() == "collective pitch θ [rad]"
    assert maps._axis_label(ds, "kappa").startswith("κ, ")
    assert maps._axis_label(ds, "lambda_lag") == "Λ2"
    plt.close("all")


def test_report_wording_of_no_instability():
    from hingeless.studies.seed_report import ReportSettings
    from hingeless.studies.seed_report.text import crit_level, crit_short

    s = ReportSettings.quick_preset()
    assert crit_short(None, s) == f"no instability up to {s.search[1]:g} rad"
    assert crit_short(0.29801, s) == "0.2980 rad"
    assert crit_level(None, s).startswith("above the range searched")
    assert "none" not in crit_level(None, s) + crit_short(None, s)


def test_cli_sweep_counts_equilibria_outside_validity():
    import json

    result = run("sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002", "--theta",
                 "0:1.5:2", "--json")
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["outside_validity"] == 2
    assert "2 of 4 equilibria" in result.stderr


def test_a_sweep_whose_file_cannot_be_written_says_so_in_one_line_and_keeps_its_chunks(
        tmp_path, monkeypatch):
    """The disk failing at the end (full, here) is not the user's input, but it gets one
    line and exit 2 too, not a traceback, and the computed chunks stay on disk: the same
    command with --resume then writes the file without computing again."""
    from hingeless.studies import plain_dataset

    out = tmp_path / "s.nc"
    args = ["sweep", "--grid", "lambda_lag=0.05,0.1", "--theta", "0:0.1:3",
            "--chunk-size", "1", "--out", str(out)]

    def full(self, path, *a, **k):
        raise OSError(28, "No space left on device")

    with monkeypatch.context() as patch:
        patch.setattr(plain_dataset.PlainDataset, "write_netcdf4", full)
        result = runner.invoke(app, args)
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert lines == [f"hingeless: error: cannot write {out}: No space left on device; 2 of 2"
                     f" chunks (2 of 2 grid points) are kept in {out}.parts; run the same"
                     " command with --resume to continue"]
    assert not out.exists()
    again = runner.invoke(app, args + ["--resume"])
    assert again.exit_code == 0, again.output
    assert "2 of 2 grid points are done and reused" in again.stderr and out.exists()


def test_a_sweep_without_out_that_the_system_stops_says_so_not_a_file(monkeypatch):
    """Without --out nothing is written: an OSError there (here the workers cannot be
    started) is one line and exit 2 that names no file or chunks."""
    from hingeless.studies import execution

    def no_processes(workers):
        raise OSError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(execution, "process_pool", no_processes)
    result = runner.invoke(app, ["sweep", "--grid", "lambda_lag=0.05,0.1", "--chunk-size",
                                 "1", "--workers", "2"])
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [
        "hingeless: error: the sweep stopped: Resource temporarily unavailable"]
