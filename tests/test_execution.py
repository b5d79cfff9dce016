"""The studies' executor (hingeless.studies.execution) and the layering of the studies and
the plots: one process pool for sweeps and the report, no import up a layer."""

from __future__ import annotations

import ast
import concurrent.futures as cf
import sys
from pathlib import Path

import pytest

from hingeless.studies import execution

SRC = Path(__file__).resolve().parents[1] / "src" / "hingeless"


def _square(x):
    return x * x


def _fail(x):
    raise ValueError(f"task {x} failed")


def test_run_tasks_hands_every_result_in_order_on_the_serial_executor():
    seen = []
    tasks = [(k, _square, (k,)) for k in range(7)]
    execution.run_tasks(execution.SerialExecutor(), tasks, lambda k, v: seen.append((k, v)),
                        window=1)
    assert seen == [(k, k * k) for k in range(7)]


@pytest.mark.parametrize("window", [1, 3, None])
def test_run_tasks_keeps_at_most_window_tasks_in_flight(window):
    class Counting(cf.ThreadPoolExecutor):
        submitted = 0

        def submit(self, fn, /, *args, **kwargs):
            Counting.submitted += 1
            return super().submit(fn, *args, **kwargs)

    seen = {}
    in_flight = []

    def on_result(key, value):
        in_flight.append(Counting.submitted - len(seen))
        seen[key] = value

    with Counting(2) as pool:
        execution.run_tasks(pool, [(k, _square, (k,)) for k in range(10)], on_result, window)
    assert seen == {k: k * k for k in range(10)}
    assert max(in_flight) <= (10 if window is None else window)


def test_run_tasks_raises_a_task_error_and_cancels_the_rest():
    with cf.ThreadPoolExecutor(1) as pool:
        with pytest.raises(ValueError, match="task 0 failed"):
            execution.run_tasks(pool, [(0, _fail, (0,))] + [(k, _square, (k,))
                                                            for k in range(1, 5)],
                                lambda k, v: None, window=2)


def test_run_tasks_resubmits_a_task_someone_else_cancelled():
    class CancelsFirst(execution.SerialExecutor):
        calls = 0

        def submit(self, fn, /, *args, **kwargs):
            CancelsFirst.calls += 1
            if CancelsFirst.calls == 1:
                future = cf.Future()
                future.cancel()
                future.set_running_or_notify_cancel()  # as an executor's cancelled task
                return future
            return super().submit(fn, *args, **kwargs)

    seen = []
    execution.run_tasks(CancelsFirst(), [("a", _square, (3,))], lambda k, v: seen.append(v))
    assert seen == [9] and CancelsFirst.calls == 2


def test_the_process_pool_runs_tasks_and_stops_at_once():
    pool = execution.process_pool(2)
    seen = {}
    execution.run_tasks(pool, [(k, _square, (k,)) for k in range(4)],
                        lambda k, v: seen.update({k: v}))
    execution.stop_pool(pool)
    assert seen == {0: 0, 1: 1, 2: 4, 3: 9}


def test_a_pool_shut_down_soon_leaves_no_worker_nor_thread_once_waited_for():
    """shutdown_soon returns at once and its workers exit on their own; once its waiter
    has run no worker process and no thread of the pool is left, and the pool's
    lifetime ends without waiting (a sweep on 2 workers does this: tested here too)."""
    import multiprocessing
    import threading

    from hingeless.studies import sweeps

    threads = set(threading.enumerate())
    pool = execution.process_pool(2)
    seen = {}
    with execution.pool_lifetime(pool):
        execution.run_tasks(pool, [(k, _square, (k,)) for k in range(4)],
                            lambda k, v: seen.update({k: v}))
        gone = execution.shutdown_soon(pool)
    gone()
    assert seen == {0: 0, 1: 1, 2: 4, 3: 9}
    assert not multiprocessing.active_children()
    assert set(threading.enumerate()) <= threads
    sweeps.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, theta=[0.0, 0.1], modes=1,
                 workers=2, chunk_points=1)
    assert not multiprocessing.active_children()
    assert set(threading.enumerate()) <= threads
    execution.shutdown_soon(None)()  # no pool: nothing to wait for


def _imports(path: Path) -> set[str]:
    """The hingeless modules a file imports (absolute names)."""
    package = ".".join(("hingeless",) + path.relative_to(SRC).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            out.add(name)
        elif isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
    return {name for name in out if name.startswith("hingeless")}


@pytest.mark.parametrize("layer, above", [
    ("plots", ("hingeless.studies", "hingeless.interfaces")),
    ("studies", ("hingeless.interfaces",)),
])
def test_no_import_up_a_layer(layer, above):
    for path in sorted((SRC / layer).rglob("*.py")):
        for name in _imports(path):
            assert not name.startswith(above), f"{path.relative_to(SRC)} imports {name}"


def test_one_process_pool_in_the_package():
    """Only hingeless.studies.execution makes a ProcessPoolExecutor."""
    makers = [path.relative_to(SRC).as_posix() for path in sorted(SRC.rglob("*.py"))
              if "ProcessPoolExecutor(" in path.read_text(encoding="utf-8")]
    assert makers == ["studies/execution.py"]


def test_report_sections_come_from_the_registry():
    from hingeless.studies.seed_report import build

    assert all(isinstance(section, build.Section) and callable(section.draw)
               for section in build._SECTIONS)
    assert "globals()" not in (SRC / "studies" / "seed_report" / "build.py").read_text(
        encoding="utf-8")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl(PR_SET_PDEATHSIG)")
@pytest.mark.parametrize("how", ["SIGKILL", "SIGTERM"])
def test_the_workers_of_a_killed_caller_end_with_it(how, tmp_path):
    """A sweep killed (SIGKILL) or ended by SIGTERM runs no Python code to stop its pool:
    its workers must end on their own, not wait on their task queue for ever."""
    import os
    import signal
    import subprocess
    import time

    script = (
        "import os, signal, sys, time\n"
        "from hingeless.studies import execution\n"
        "pool = execution.process_pool(2)\n"
        "futures = [pool.submit(time.sleep, 60) for _ in range(2)]\n"
        "time.sleep(0.5)\n"
        "print(' '.join(str(p) for p in pool._processes), flush=True)\n"
        f"os.kill(os.getpid(), signal.{how})\n"
        "time.sleep(60)\n")
    out = tmp_path / "workers.txt"  # not a pipe: workers left behind would hold it open
    with open(out, "w") as stdout:
        run = subprocess.run([sys.executable, "-c", script], stdout=stdout, timeout=60)
    assert run.returncode == -getattr(signal, how)
    workers = [int(p) for p in out.read_text().split()]
    assert len(workers) == 2

    def alive(pid):  # a zombie (ended, not yet reaped by init) is not
        try:
            with open(f"/proc/{pid}/stat") as stat:
                return stat.read().rpartition(")")[2].split()[0] != "Z"
        except FileNotFoundError:
            return False

    deadline = time.monotonic() + 10.0
    while any(alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = [p for p in workers if alive(p)]
    for pid in left:  # never leave them behind, even when the test fails
        os.kill(pid, signal.SIGKILL)
    assert not left
