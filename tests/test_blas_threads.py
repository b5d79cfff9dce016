"""BLAS on one thread (hingeless.blas_threads): what the CLI and the workers set, that the
user's environment wins, and that results do not depend on the thread count."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import hingeless as h
from hingeless.blas_threads import USER_VARIABLES, limit_blas_threads
from hingeless.studies.points import eigen_points


def _blas_threads():
    return [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]


def test_the_environment_wins(monkeypatch):
    for name in USER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    assert limit_blas_threads(1) is False


def test_the_limit_is_applied(monkeypatch):
    for name in USER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    with threadpool_limits(limits=None):  # restore whatever it was afterwards
        assert limit_blas_threads(1) is True
        assert _blas_threads() and set(_blas_threads()) == {1}


CHILD = """
import os, sys, pickle
for name in {variables!r}:
    os.environ.pop(name, None)
from threadpoolctl import threadpool_info
from hingeless.interfaces.cli import main
try:
    main(["frequencies", "--set", "modes=2"])
except SystemExit:
    pass
threads = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
sys.stderr.write("THREADS" + repr(threads))
"""


def test_a_command_runs_blas_on_one_thread():
    out = subprocess.run([sys.executable, "-c", CHILD.format(variables=USER_VARIABLES)],
                         capture_output=True, text=True, timeout=120)
    threads = eval(out.stderr.rsplit("THREADS", 1)[1])
    assert threads and set(threads) == {1}


@pytest.mark.parametrize("threads", [2, 4])
def test_results_do_not_depend_on_the_threads(threads):
    """A lockstep stack of 24 points (the products large enough for OpenBLAS to split):
    every record's arrays equal bit for bit on 1 and on more threads."""
    with threadpool_limits(limits=1, user_api="blas"):
        one = eigen_points_arrays()
    with threadpool_limits(limits=threads, user_api="blas"):
        more = eigen_points_arrays()
    assert one.keys() == more.keys()
    for key in one:
        assert np.array_equal(one[key], more[key], equal_nan=True), key


def eigen_points_arrays():
    case = h.resolve_case("seed-eq15")
    points = [(k, case.replace(lambda_lag=float(v)))
              for k, v in enumerate(np.linspace(0.02, 0.2, 24))]
    out = {}
    for record in eigen_points(points, [0.0, 0.1, 0.2]):
        for name, value in record.items():
            array = np.asarray(value) if not isinstance(value, (str, bytes)) else None
            if array is not None and array.dtype.kind in "fciub":
                out[(record["point"], name)] = array
    return out


def test_a_sweep_gives_the_setting_back(monkeypatch):
    """run_sweep runs on one BLAS thread and restores the process's setting after."""
    from hingeless.blas_threads import blas_threads
    from hingeless.studies import sweeps

    for name in USER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    seen = []
    original = sweeps.execution.run_tasks

    def spy(*args, **kwargs):
        seen.append(_blas_threads())
        return original(*args, **kwargs)

    monkeypatch.setattr(sweeps.execution, "run_tasks", spy)
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        h.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, theta=[0.0, 0.1])
        assert _blas_threads() == before
        with blas_threads(1):
            assert set(_blas_threads()) == {1}
        assert _blas_threads() == before
    assert seen and all(set(threads) == {1} for threads in seen)


WORKERS = """
import contextlib, io, os, sys
for name in {variables!r}:
    os.environ.pop(name, None)
from hingeless.interfaces.cli import app
from hingeless.studies import points, sweeps

def threads():
    return len(os.listdir("/proc/self/task"))

real = points.run_chunk

def run_chunk(spec, index):
    records = real(spec, index)
    sys.stderr.write(f"WORKER {{threads()}}\\n")
    return records

points.run_chunk = sweeps.run_chunk = run_chunk
before = threads()
with contextlib.redirect_stdout(io.StringIO()):
    app(["sweep", "--grid", "lambda_lag=0.05:0.1:3", "--theta", "0:0.1:3", "--set",
         "modes=2", "--chunk-size", "2", "--workers", "2"], standalone_mode=False)
sys.stderr.write(f"CALLER {{before}} {{threads()}}\\n")
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forked workers, /proc")
def test_forked_workers_start_no_blas_thread_pool():
    """A forked worker inherits the caller's one BLAS thread; told the count again,
    OpenBLAS would first start the thread pool the fork left behind (one thread per
    OpenBLAS, numpy's and scipy's), threads that spin ~0.1 s of CPU each. So a worker of
    ``hingeless sweep --workers 2`` runs its chunk on its one thread, and the caller has
    no more threads after the sweep than before (before this was fixed: 3 threads a
    worker, and the caller's pools started again when the sweep gave its setting back)."""
    out = subprocess.run([sys.executable, "-c", WORKERS.format(variables=USER_VARIABLES)],
                         capture_output=True, text=True, timeout=120, check=True)
    lines = out.stderr.splitlines()
    workers = [int(line.split()[1]) for line in lines if line.startswith("WORKER")]
    assert workers == [1, 1], out.stderr
    before, after = (int(v) for v in lines[-1].split()[1:])
    assert after <= before, out.stderr


LATE = """
import os, sys
for name in {variables!r}:
    os.environ.pop(name, None)
from threadpoolctl import threadpool_info
import hingeless.blas_threads as bt

NUMPYS = {{p["filepath"] for p in threadpool_info() if p["user_api"] == "blas"}}

def scipys():  # the BLAS libraries loaded since numpy's: scipy's own (a wheel's), else
    # the one BLAS numpy and scipy share (a distribution's or conda's build)
    blas = [p for p in threadpool_info() if p["user_api"] == "blas"]
    return ([p["num_threads"] for p in blas if p["filepath"] not in NUMPYS]
            or [p["num_threads"] for p in blas])

assert "scipy.linalg" not in sys.modules
{body}
"""


def _late(body):
    out = subprocess.run([sys.executable, "-c", LATE.format(variables=USER_VARIABLES,
                                                            body=body)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return eval(out.stdout.strip().splitlines()[-1])  # the last line: what the body printed


def test_scipy_loaded_after_the_process_limit_gets_it():
    """scipy.linalg is imported where it is used (issue 22, start-up), after the command
    line's limit: :func:`scipy_linalg` gives scipy's own OpenBLAS that limit too (on more
    threads its LU rounds otherwise: a time response's last digits changed)."""
    loaded = _late("bt.limit_blas_threads(1); bt.scipy_linalg(); print(scipys())")
    assert loaded == [1]


def test_scipy_loaded_in_a_block_gets_its_count_then_its_own_back():
    counts = _late("with bt.blas_threads(1):\n"
                   "    bt.scipy_linalg(); inside = scipys()\n"
                   "print([inside, scipys(), [p['num_threads'] for p in threadpool_info()"
                   " if p['filepath'] in NUMPYS]])")
    inside, after, numpy_after = counts
    assert inside == [1]
    assert after[0] >= 1 and after == numpy_after  # both back to the default


def test_scipy_loaded_after_a_nested_block_of_one_count_is_given_back_once():
    """Two open blocks of one count, scipy loaded in the outer after the inner ended: the
    outer block's end gives scipy's BLAS its own count back (the blocks were told apart by
    equality, and the outer's end raised ValueError)."""
    counts = _late("with bt.blas_threads(1):\n"
                   "    with bt.blas_threads(1):\n"
                   "        pass\n"
                   "    bt.scipy_linalg(); inside = scipys()\n"
                   "print([inside, scipys(), [p['num_threads'] for p in threadpool_info()"
                   " if p['filepath'] in NUMPYS]])")
    inside, after, numpy_after = counts
    assert inside == [1]
    assert after == numpy_after  # back to the default, as numpy's


def test_a_time_response_runs_scipy_on_one_thread():
    threads = _late("from hingeless.interfaces.cli import main\n"
                    "try:\n"
                    "    main(['simulate', '--set', 'modes=2', '--duration', '0.2'])\n"
                    "except SystemExit:\n"
                    "    pass\n"
                    "import sys\n"
                    "print(scipys() if 'scipy.linalg' in sys.modules else None)")
    assert threads == [1]


@pytest.mark.parametrize("case", ["ground-resonance-isotropic.toml",
                                  "ground-resonance-hingeless.toml"])
def test_a_ground_resonance_runs_scipy_on_one_thread(case):
    """`rotor` (its eigen-solves are scipy's, imported with the rotor analyses after the
    command line's limit, and scipy.optimize loads scipy's BLAS on its own): scipy's BLAS on
    the command's one thread too."""
    path = Path(__file__).resolve().parents[1] / "examples" / case
    threads = _late("from hingeless.interfaces.cli import main\n"
                    "try:\n"
                    f"    main(['rotor', '--case', {str(path)!r}, '--rpm', '200:300:3', "
                    "'--json'])\n"
                    "except SystemExit:\n"
                    "    pass\n"
                    "import sys\n"
                    "print(scipys() if 'scipy.linalg' in sys.modules else None)")
    assert threads == [1]


@pytest.mark.parametrize("method", ["scipy-Radau", "BDF"])
def test_scipys_integrators_run_its_lu_on_the_limit(method):
    """A time response by scipy.integrate's Radau or BDF (whose LU is scipy.linalg's):
    scipy.integrate, imported when the response runs, after the limit, loads scipy's BLAS
    with it; the LU must run on the limit's one thread, not on the default's (seen from
    inside scipy's lu_factor, not at the end)."""
    threads = _late("bt.limit_blas_threads(1)\n"
                    "from hingeless.analyses import response\n"
                    "seen = []\n"
                    "integrator = response._integrator\n"
                    "def spy(method):\n"
                    "    cls = integrator(method)\n"
                    "    import scipy.integrate._ivp.radau as r, scipy.integrate._ivp.bdf as b\n"
                    "    for mod in (r, b):\n"
                    "        def lu(*a, _lu=mod.lu_factor, **k):\n"
                    "            seen.append(tuple(scipys()))\n"
                    "            return _lu(*a, **k)\n"
                    "        mod.lu_factor = lu\n"
                    "    return cls\n"
                    "response._integrator = spy\n"
                    f"response.simulate('seed-eq15', 0.1, {{'tip_lag': 1e-3}}, duration=0.2, "
                    f"method={method!r}, modes=2)\n"
                    "print(sorted(set(seen)))")
    assert threads == [(1,)]


def test_a_pool_is_forked_after_a_late_blas_is_limited():
    """scipy.optimize, imported after the command line's limit (the rotor analyses'),
    loads scipy's BLAS on its default threads; a pool's workers forked from there would each
    limit it themselves, starting its thread pool anew: process_pool limits it first."""
    threads = _late("bt.limit_blas_threads(1); import scipy.optimize; late = scipys()\n"
                    "from hingeless.studies.execution import process_pool\n"
                    "pool = process_pool(1); pool.shutdown()\n"
                    "print([late, scipys()])")
    late, after = threads
    if late == [1]:
        pytest.skip("scipy's BLAS starts on one thread here (one CPU, or one shared BLAS)")
    assert after == [1]


def test_the_first_call_of_scipy_linalg_limits_once_from_many_threads(monkeypatch):
    """Eight threads released together on the first call of scipy_linalg(): the late
    library is limited once (one thread imports and limits, the others wait for it and get
    the same module), never twice at the same time. The limiting step gives the other
    threads the interpreter (sched_yield) many times, so that without the lock they would
    enter it too; no time is measured."""
    import os
    import threading

    import hingeless.blas_threads as bt

    threads, rounds = 8, 20
    for _ in range(rounds):
        monkeypatch.setattr(bt, "_scipy_linalg", None)
        calls = []

        def counted():
            calls.append(threading.get_ident())
            for _ in range(200):
                os.sched_yield()

        monkeypatch.setattr(bt, "limit_loaded_since", counted)
        monkeypatch.setattr(bt, "_chosen_in_environment", lambda: False)
        start = threading.Barrier(threads)
        got = []

        def call():
            start.wait()
            got.append(bt.scipy_linalg())

        workers = [threading.Thread(target=call) for _ in range(threads)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
        import scipy.linalg

        assert len(calls) == 1, calls
        assert len(got) == threads and all(module is scipy.linalg for module in got)
