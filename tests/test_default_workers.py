"""The command line's default worker processes (``hingeless sweep`` and ``rotor --grid``
without ``--workers``; the report's): one per CPU this process may run on, at most one per
task, no more than their chunks fit in memory; the library runs in its process unless asked.

The default changes where the chunks run, never a number: the files are compared with
``identical`` against ``--workers 1`` (in this process) and the Python API's.
"""

from __future__ import annotations

import concurrent.futures as cf
import os

import pytest
import xarray as xr

import hingeless.resources as resources
import hingeless.studies.execution as execution

from cli_run import run  # noqa: E402

# Three chunks of one point each: a default of two or more workers makes a pool.
SWEEP = ["sweep", "--set", "modes=1", "--grid", "kappa=0.001,0.002,0.003", "--critical",
         "--theta", "0:0.05", "--chunk-size", "1"]


@pytest.fixture
def pools(monkeypatch):
    """The package's process pools made (their worker counts), the real ones."""
    asked = []
    real = execution.process_pool

    def pool(workers):
        asked.append(workers)
        return real(workers)

    monkeypatch.setattr(execution, "process_pool", pool)
    import hingeless.studies.rotor_map as rotor_map

    monkeypatch.setattr(rotor_map, "process_pool", pool)  # imported by name there
    return asked


CPU_QUOTA = resources.cpu_quota  # the real one, before any test patches it


def _cpus(monkeypatch, count: int) -> None:
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(count)),
                        raising=False)


@pytest.fixture(autouse=True)
def _no_quota(monkeypatch):
    """The counts below are of the patched affinity and cpu_count, not of a quota the
    machine running the tests may have (a CI container's)."""
    monkeypatch.setattr(resources, "cpu_quota", lambda paths=None: None)


@pytest.mark.parametrize("files, expected", [
    ({"cpu.max": "200000 100000\n"}, 2),            # cgroup v2: 2 CPUs
    ({"cpu.max": "150000 100000\n"}, 2),            # 1.5 CPUs: rounded up
    ({"cpu.max": "50000 100000\n"}, 1),             # half a CPU: one process
    ({"cpu.max": "max 100000\n"}, None),            # no quota
    ({"quota": "300000\n", "period": "100000\n"}, 3),  # cgroup v1
    ({"quota": "-1\n", "period": "100000\n"}, None),   # v1 without a quota
    ({"cpu.max": "400000 100000\n", "quota": "200000\n", "period": "100000\n"},
     2),                                            # the least quota of the folders
    ({"cpu.max": "garbled\n"}, None),
    ({}, None),                                       # no cgroup files (not Linux)
])
def test_a_containers_cpu_quota_caps_the_cpus(tmp_path, monkeypatch, files, expected):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    paths = ((str(tmp_path / "cpu.max"), None),
             (str(tmp_path / "quota"), str(tmp_path / "period")))
    assert CPU_QUOTA(paths) == expected
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(64)), raising=False)
    monkeypatch.setattr(resources, "CGROUP_QUOTAS", paths)
    monkeypatch.setattr(resources, "cpu_quota", CPU_QUOTA)
    assert execution.available_cpus() == (64 if expected is None else expected)


# --------------------------------------------------------------------------- the count


def test_the_default_is_the_cpus_this_process_may_run_on_at_most_one_per_task(monkeypatch):
    _cpus(monkeypatch, 8)
    monkeypatch.setattr(os, "cpu_count", lambda: 64)  # the machine's; the affinity wins
    assert execution.available_cpus() == 8
    assert execution.default_workers(100) == 8  # no cap of its own
    assert execution.default_workers(3) == 3
    assert execution.default_workers(1) == 1  # one task: in this process
    assert execution.default_workers(0) == 1
    assert execution.default_workers(100, most=4) == 4
    _cpus(monkeypatch, 1)
    assert execution.default_workers(100) == 1  # one CPU: in this process


def test_without_an_affinity_the_cpu_count_and_without_one_a_single_process(monkeypatch):
    monkeypatch.delattr(os, "sched_getaffinity", raising=False)  # macOS, Windows
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    assert execution.available_cpus() == 6
    assert execution.default_workers(40) == 6
    monkeypatch.setattr(os, "cpu_count", lambda: None)  # unknown
    assert execution.available_cpus() == 1
    assert execution.default_workers(40) == 1


def test_an_affinity_the_system_refuses_falls_back_to_the_cpu_count(monkeypatch):
    def refused(pid):
        raise OSError("not permitted")

    monkeypatch.setattr(os, "sched_getaffinity", refused, raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 3)
    assert execution.available_cpus() == 3


def test_workers_are_as_many_as_their_tasks_fit_in_memory_together(monkeypatch):
    from hingeless import resources

    def unread():
        raise AssertionError("small tasks read no /proc/meminfo")

    monkeypatch.setattr(resources, "available_memory", unread)
    assert execution.workers_in_memory(64, None) == 64  # no estimate: no limit
    assert execution.workers_in_memory(2, 100 << 20) == 2  # 200 MiB <= CHECKED_ABOVE
    gb = 10**9
    # 80 % of 10 GB holds two tasks of 3 GB (6 GB), not three (9 GB).
    assert execution.workers_in_memory(4, 3 * gb, available=10 * gb) == 2
    assert execution.workers_in_memory(2, 3 * gb, available=10 * gb) == 2
    assert execution.workers_in_memory(4, 9 * gb, available=10 * gb) == 1  # at least one
    monkeypatch.setattr(resources, "available_memory", lambda: 10 * gb)
    assert execution.workers_in_memory(8, 2 * gb) == 4  # 8 GB of the 10
    monkeypatch.setattr(resources, "available_memory", lambda: None)  # unknown: no limit
    assert execution.workers_in_memory(8, 2 * gb) == 8


# --------------------------------------------------------------------------- hingeless sweep


def test_the_command_without_workers_runs_one_per_cpu_and_writes_the_same_file(
        monkeypatch, pools, tmp_path):
    from hingeless.studies.sweeps import sweep

    _cpus(monkeypatch, 2)
    default, serial, api = (tmp_path / f"{name}.nc" for name in ("default", "one", "api"))
    result = run(*SWEEP, "--out", str(default))
    assert result.exit_code == 0, result.stderr
    assert pools == [2]  # two worker processes for three chunks
    assert result.stderr == ""  # the default is silent
    result = run(*SWEEP, "--out", str(serial), "--workers", "1")
    assert result.exit_code == 0, result.stderr
    assert pools == [2]  # --workers 1: in this process, as before
    ds = sweep("seed-eq15", {"kappa": [0.001, 0.002, 0.003]}, critical=True,
               theta_range=(0.0, 0.05), modes=1, chunk_points=1, out=api)
    assert pools == [2]  # the library: in its process unless given workers
    with xr.open_dataset(default) as a, xr.open_dataset(serial) as b, \
            xr.open_dataset(api) as c:
        a.load(), b.load(), c.load()
    assert a.identical(b) and a.identical(c)
    assert ds.identical(c)
    assert int(a["failed"].sum()) == 0 and a.sizes["kappa"] == 3


def test_the_default_is_capped_at_the_chunks_silently_and_one_chunk_makes_no_pool(
        monkeypatch, pools):
    _cpus(monkeypatch, 8)
    result = run(*SWEEP)
    assert result.exit_code == 0, result.stderr
    assert pools == [3] and result.stderr == ""  # three chunks: three workers, no note
    one_chunk = ["sweep", "--set", "modes=1", "--grid", "kappa=0.001:0.003:12",
                 "--theta", "0:0.05:2"]
    result = run(*one_chunk)
    assert result.exit_code == 0, result.stderr
    assert pools == [3] and result.stderr == ""  # one chunk: in this process
    result = run(*SWEEP, "--workers", "8")  # the note is for an explicit count only
    assert result.exit_code == 0, result.stderr
    assert pools == [3, 3]
    assert result.stderr == ("hingeless: --workers 8 capped at 3: the sweep has 3 chunks "
                             "(tasks)\n")


def test_one_cpu_runs_in_this_process(monkeypatch, pools):
    _cpus(monkeypatch, 1)
    result = run(*SWEEP)
    assert result.exit_code == 0, result.stderr
    assert pools == [] and result.stderr == ""


def _chunks_left(monkeypatch, tmp_path, left: int = 1):
    """A store of SWEEP with its last ``left`` chunks (of 3) left to compute, and the whole
    sweep's file computed in one go; their paths."""
    import hingeless.studies.sweeps as sweeps

    whole_file, out = tmp_path / "whole.nc", tmp_path / "s.nc"
    assert run(*SWEEP, "--out", str(whole_file), "--workers", "1").exit_code == 0
    real = sweeps.run_chunk

    def interrupted_at_the_last(spec, index):
        if index == 3 - left:
            raise KeyboardInterrupt
        return real(spec, index)

    monkeypatch.setattr(sweeps, "run_chunk", interrupted_at_the_last)
    assert run(*SWEEP, "--out", str(out), "--workers", "1").exit_code == 130
    monkeypatch.setattr(sweeps, "run_chunk", real)
    return whole_file, out


def test_a_resumed_sweep_caps_the_default_at_the_chunks_left_silently(
        monkeypatch, pools, tmp_path):
    _cpus(monkeypatch, 2)
    whole_file, out = _chunks_left(monkeypatch, tmp_path)
    result = run(*SWEEP, "--out", str(out), "--resume")
    assert result.exit_code == 0, result.stderr
    assert pools == []  # one chunk left: in this process, without a note of capping
    assert result.stderr == (f"hingeless: resuming {out}: 2 of 3 grid points are done and "
                             "reused; computing the rest\n")
    with xr.open_dataset(out) as resumed, xr.open_dataset(whole_file) as whole:
        resumed.load(), whole.load()
    assert resumed.identical(whole)


@pytest.mark.parametrize("given, note", [
    ([], ""),  # the default: no note of memory, one chunk at a time is what runs anyway
    (["--workers", "2"],  # the count given is capped at the chunk left, as with room for two
     "hingeless: --workers 2 capped at 1: the sweep has 1 chunk left to compute\n"),
    (["--workers", "8"],  # more than the sweep's 3 chunks: one line, of the chunk left
     "hingeless: --workers 8 capped at 1: the sweep has 1 chunk left to compute\n"),
])
def test_a_resumed_sweep_checks_the_memory_of_the_workers_that_will_run(
        monkeypatch, pools, tmp_path, given, note):
    """One chunk left: one worker runs it, so the memory of one chunk is what is checked,
    not that of the two the CPUs (or --workers 2) would take for the whole sweep."""
    from hingeless.studies import grid

    _cpus(monkeypatch, 2)
    whole_file, out = _chunks_left(monkeypatch, tmp_path)
    mb = 10**6
    # A chunk of 200 MB and 300 MB available: 80 % of it (240 MB) holds one chunk, not two.
    monkeypatch.setattr(grid, "chunk_bytes", lambda spec: 200 * mb)
    monkeypatch.setattr(resources, "available_memory", lambda: 300 * mb)
    result = run(*SWEEP, "--out", str(out), "--resume", *given)
    assert result.exit_code == 0, result.stderr
    assert pools == []  # one chunk: in this process, as a new sweep of one chunk runs it
    assert result.stderr == note + (f"hingeless: resuming {out}: 2 of 3 grid points are done "
                                    "and reused; computing the rest\n")
    with xr.open_dataset(out) as resumed, xr.open_dataset(whole_file) as whole:
        resumed.load(), whole.load()
    assert resumed.identical(whole)


def test_a_resumed_sweep_with_two_chunks_left_checks_two_workers(monkeypatch, pools,
                                                                 tmp_path):
    """Two chunks left and memory for one: the default is cut to one, with its note, and
    --workers 2 is refused, as for a new sweep of two chunks, once the store is checked."""
    from hingeless.studies import grid

    _cpus(monkeypatch, 2)
    whole_file, out = _chunks_left(monkeypatch, tmp_path, left=2)
    mb = 10**6
    monkeypatch.setattr(grid, "chunk_bytes", lambda spec: 200 * mb)
    monkeypatch.setattr(resources, "available_memory", lambda: 300 * mb)
    need = ("2 chunks of 1 point in lockstep at once need about 400 MB of memory and 300 MB "
            "is available (80 % of it may be used)")
    result = run(*SWEEP, "--out", str(out), "--resume", "--workers", "2")
    assert result.exit_code == 2
    assert result.stderr == f"hingeless: error: --workers 2: {need}: give --workers 1\n"
    # --workers as typed in the refusal, not the count it was capped at (the sweep's 3
    # chunks, then the 2 left).
    result = run(*SWEEP, "--out", str(out), "--resume", "--workers", "5")
    assert result.exit_code == 2
    assert result.stderr == f"hingeless: error: --workers 5: {need}: give --workers 1\n"
    result = run(*SWEEP, "--out", str(out), "--resume")
    assert result.exit_code == 0, result.stderr
    assert pools == []  # one at a time: in this process
    assert result.stderr == (
        f"hingeless: note: 1 chunk at a time instead of 2 (one per CPU): {need}; --workers N "
        f"sets the count\nhingeless: resuming {out}: 1 of 3 grid points are done and reused;"
        " computing the rest\n")
    with xr.open_dataset(out) as resumed, xr.open_dataset(whole_file) as whole:
        resumed.load(), whole.load()
    assert resumed.identical(whole)


def test_the_default_takes_no_more_workers_than_their_chunks_fit_in_memory(
        monkeypatch, pools, tmp_path):
    from hingeless import resources
    from hingeless.studies import grid

    _cpus(monkeypatch, 2)
    mb = 10**6
    # A chunk of 200 MB and 300 MB available: 80 % of it (240 MB) holds one chunk, not two.
    monkeypatch.setattr(grid, "chunk_bytes", lambda spec: 200 * mb)
    monkeypatch.setattr(resources, "available_memory", lambda: 300 * mb)
    default, serial = tmp_path / "default.nc", tmp_path / "one.nc"
    result = run(*SWEEP, "--out", str(default))
    assert result.exit_code == 0, result.stderr
    assert pools == []  # one at a time: in this process
    assert result.stderr == (
        "hingeless: note: 1 chunk at a time instead of 2 (one per CPU): 2 chunks of 1 point "
        "in lockstep at once need about 400 MB of memory and 300 MB is available (80 % of "
        "it may be used); --workers N sets the count\n")
    # An explicit count that does not fit is refused before anything runs.
    result = run(*SWEEP, "--out", str(serial), "--workers", "2")
    assert result.exit_code == 2
    assert result.stderr == (
        "hingeless: error: --workers 2: 2 chunks of 1 point in lockstep at once need about "
        "400 MB of memory and 300 MB is available (80 % of it may be used): give --workers 1\n")
    assert not serial.exists() and not (tmp_path / "one.nc.parts").exists()
    assert pools == []
    # Room for both: the default takes both CPUs again.
    monkeypatch.setattr(resources, "available_memory", lambda: 600 * mb)
    result = run(*SWEEP, "--out", str(serial), "--workers", "2")
    assert result.exit_code == 0, result.stderr
    assert pools == [2] and result.stderr == ""
    with xr.open_dataset(default) as a, xr.open_dataset(serial) as b:
        a.load(), b.load()
    assert a.identical(b)


def test_a_scheduler_gets_no_default_workers(monkeypatch):
    _cpus(monkeypatch, 2)
    seen = {}

    def no_connection(address, timeout):
        seen["address"] = address
        raise execution.SweepError("refused here")

    import hingeless.studies.sweeps as sweeps

    monkeypatch.setattr(sweeps, "connect", no_connection)
    result = run(*SWEEP, "--scheduler", "tcp://127.0.0.1:1")
    assert result.exit_code == 2 and "refused here" in result.stderr
    assert seen == {"address": "tcp://127.0.0.1:1"}  # no "--workers or --scheduler" error


# --------------------------------------------------------------------------- rotor --grid


def test_the_rotor_map_without_workers_runs_one_per_cpu_and_writes_the_same_file(
        monkeypatch, pools, tmp_path):
    from pathlib import Path

    from hingeless.model.rotor import load_rotor_case
    from hingeless.studies.rotor_map import parse_rotor_grid, rotor_map

    _cpus(monkeypatch, 2)
    case_file = Path(__file__).resolve().parents[1] / "examples" / \
        "ground-resonance-isotropic.toml"
    args = ["rotor", "--case", str(case_file), "--rpm", "180:280:3",
            "--grid", "support_damping=10000,30000", "--grid", "blade_lag_damping=5000"]
    default, serial = tmp_path / "default.nc", tmp_path / "one.nc"
    result = run(*args, "--out", str(default))
    assert result.exit_code == 0, result.stderr
    assert pools == [2] and result.stderr == ""
    result = run(*args, "--out", str(serial), "--workers", "1")
    assert result.exit_code == 0, result.stderr
    assert pools == [2]
    case = load_rotor_case(case_file)
    axes = [parse_rotor_grid("support_damping=10000,30000", case),
            parse_rotor_grid("blade_lag_damping=5000", case)]
    api = rotor_map(case, axes, [180.0, 230.0, 280.0])
    assert pools == [2]  # the library: in its process
    with xr.open_dataset(default) as a, xr.open_dataset(serial) as b:
        a.load(), b.load()
    assert a.identical(b)
    assert (a["max_real"].values == api["max_real"].values).all()
    _cpus(monkeypatch, 8)
    one_point = ["rotor", "--case", str(case_file), "--rpm", "180:280:3",
                 "--grid", "support_damping=10000"]
    assert run(*one_point).exit_code == 0
    assert pools == [2]  # one grid point: in this process
    result = run(*args, "--workers", "5")  # an explicit count above the points: the note
    assert result.exit_code == 0, result.stderr
    assert pools == [2, 2]
    assert result.stderr == "hingeless: --workers 5 capped at 2: the map has 2 grid points\n"


# --------------------------------------------------------------------------- the report


def test_the_report_takes_one_worker_per_cpu_at_most_four(monkeypatch, tmp_path):
    """The report's default: one worker per CPU, at most 4, one CPU in this process; an
    explicit count is capped at its tasks."""
    from hingeless.studies.seed_report import ReportSettings, build, tasks

    asked = []
    monkeypatch.setattr(execution, "process_pool",
                        lambda w: asked.append(w) or cf.ThreadPoolExecutor(1))
    monkeypatch.setattr(build, "_run", lambda tasks, pool, *a, **k: (_ for _ in ()).throw(
        KeyboardInterrupt))
    for cpus, expected in ((8, 4), (3, 3)):
        _cpus(monkeypatch, cpus)
        with pytest.raises(KeyboardInterrupt):
            build.build_report(tmp_path / "r", quick=True)
        assert asked[-1] == expected
    _cpus(monkeypatch, 1)
    with pytest.raises(KeyboardInterrupt):
        build.build_report(tmp_path / "r", quick=True)
    assert asked == [4, 3]  # one CPU: in this process
    with pytest.raises(KeyboardInterrupt):
        build.build_report(tmp_path / "r", quick=True, workers=100000)
    assert asked[2] <= len(tasks.report_tasks(ReportSettings.quick_preset()))


def _die(spec, index):  # a worker killed (the system's OOM killer, a kill -9)
    os._exit(1)


def test_a_worker_killed_is_one_line_saying_what_is_kept(monkeypatch, pools, tmp_path):
    import hingeless.studies.sweeps as sweeps

    _cpus(monkeypatch, 2)
    monkeypatch.setattr(sweeps, "run_chunk", _die)  # forked: the workers run it
    out = tmp_path / "map.nc"
    result = run(*SWEEP, "--out", str(out))
    assert pools == [2] and result.exit_code == 2
    assert result.stderr == (
        "hingeless: error: a worker process ended abruptly (killed from outside, or by the "
        f"system when memory ran out): 0 of 3 chunks (0 of 3 grid points) are kept in {out}"
        ".parts; run the same command with --resume to continue (fewer --workers or a "
        "smaller --chunk-size take less memory)\n")


def test_a_worker_killed_is_its_own_error_in_the_library():
    """run_tasks turns a pool broken by a worker's death into WorkerLostError (a
    SweepError), the class the command line tells it by, not its message."""
    from hingeless.errors import SweepError, WorkerLostError

    pool = execution.process_pool(1)
    try:
        with pytest.raises(WorkerLostError, match="ended abruptly") as raised:
            execution.run_tasks(pool, [(0, _die, (None, 0))], lambda key, result: None)
    finally:
        execution.stop_pool(pool)
    assert isinstance(raised.value, SweepError)
