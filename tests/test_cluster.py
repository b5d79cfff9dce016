"""Scale-out: local processes and a real in-process dask.distributed cluster give results
identical to the serial run, through the same concurrent.futures code path."""

import concurrent.futures as cf

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from hingeless.studies import sweeps
from hingeless.interfaces.cli import app

distributed = pytest.importorskip("distributed")

# One worker runs the file in its order (make test: pytest-xdist, --dist loadgroup): the
# local processes fork before the in-process cluster's threads start.
pytestmark = pytest.mark.xdist_group("cluster")

EIGEN = dict(case="seed-eq15", grid={"lambda_lag": [0.05, 0.1, 0.15], "kappa": [0.001, 0.002]},
             theta=np.linspace(0.0, 0.3, 4), modes=2, chunk_points=3)  # in lockstep
CRITICAL = dict(case="seed-eq15", grid={"lambda_lag": [0.1, 0.15], "precone": [0.05, 0.1]},
                critical=True, theta_range=(0.0, 0.2), modes=2, chunk_points=1)


def identical(a, b):
    xr.testing.assert_identical(a, b)
    for name in a.variables:
        equal_nan = a[name].dtype.kind in "fc"
        assert np.array_equal(a[name].values, b[name].values, equal_nan=equal_nan), name


@pytest.fixture(scope="module")
def serial():
    return {"eigen": sweeps.sweep(**EIGEN), "critical": sweeps.sweep(**CRITICAL)}


def test_local_processes_match_serial(serial):
    # First in the file: the worker processes are forked before any dask thread runs.
    identical(sweeps.sweep(**EIGEN, workers=2), serial["eigen"])
    identical(sweeps.sweep(**CRITICAL, workers=2), serial["critical"])


@pytest.fixture(scope="module")
def cluster():
    # No fixed port: the scheduler's HTTP server would try 8787, which a parallel run
    # or another cluster on the machine may hold.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None,
                                  scheduler_kwargs={"dashboard_address": ":0"}) as cluster:
        with distributed.Client(cluster) as client:
            yield cluster, client


def test_dask_cluster_matches_serial(serial, cluster):
    _, client = cluster
    executor = client.get_executor(pure=False)
    identical(sweeps.sweep(**EIGEN, executor=executor), serial["eigen"])
    identical(sweeps.sweep(**CRITICAL, executor=executor), serial["critical"])
    # Both workers took part.
    assert len(client.scheduler_info()["workers"]) == 2


def test_dask_cluster_writes_and_resumes_a_store(serial, cluster, tmp_path):
    _, client = cluster
    out = tmp_path / "c.nc"

    def stop(done, total):
        if done >= 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**EIGEN, out=out, executor=client.get_executor(pure=False),
                     progress=stop)
    ds = sweeps.sweep(**EIGEN, out=out, resume=True,
                      executor=client.get_executor(pure=False))
    identical(ds, serial["eigen"])
    identical(xr.load_dataset(out), serial["eigen"])


def test_scheduler_option_of_the_command(cluster, tmp_path):
    local, _ = cluster
    args = ["sweep", "--set", "modes=2", "--grid", "kappa=0.001,0.002", "--theta", "0:0.2:3"]
    out_dask, out_serial = tmp_path / "dask.nc", tmp_path / "serial.nc"
    runner = CliRunner()
    result = runner.invoke(app, args + ["--scheduler", local.scheduler_address,
                                        "--out", str(out_dask)])
    assert result.exit_code == 0, result.stderr
    assert runner.invoke(app, args + ["--out", str(out_serial)]).exit_code == 0
    identical(xr.load_dataset(out_dask), xr.load_dataset(out_serial))


def test_unreachable_scheduler_is_a_clear_error():
    with pytest.raises(sweeps.SweepError, match="cannot connect to the dask scheduler"):
        sweeps.connect("tcp://127.0.0.1:9", timeout="1s")


class CancelsOnce(cf.ThreadPoolExecutor):
    """An executor whose first future of each chunk comes back cancelled (as dask does
    when a pure task of the same key was cancelled by an earlier run)."""

    def __init__(self):
        super().__init__(max_workers=2)
        self.seen = set()

    def submit(self, fn, *args, **kwargs):
        index = args[1]
        if index not in self.seen:
            self.seen.add(index)
            future = cf.Future()
            future.cancel()
            future.set_running_or_notify_cancel()
            return future
        return super().submit(fn, *args, **kwargs)


def test_a_task_cancelled_by_someone_else_is_submitted_again(serial):
    with CancelsOnce() as executor:
        identical(sweeps.sweep(**EIGEN, executor=executor), serial["eigen"])
