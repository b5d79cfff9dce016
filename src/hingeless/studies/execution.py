"""Where the studies' tasks run: in this process, on the package's one process pool, or on
a dask.distributed scheduler.

A study (a sweep's chunks, the seed report's computations and figures) is a list of
independent tasks, each a picklable function and its arguments that returns plain results.
:func:`run_tasks` runs them on any :class:`concurrent.futures.Executor`: the
:class:`SerialExecutor` (each task when it is submitted, here), the local
:func:`process_pool` or a dask ``Client.get_executor()`` (:func:`connect`), and hands each
result to the caller as it ends; only the caller writes.

The process pool's workers ignore Ctrl-C (SIGINT): the parent handles it, and
:func:`stop_pool` ends the workers at once instead of waiting for their running tasks. On
Linux a worker also ends when its parent does (killed, or ended by SIGTERM, where no Python
code of the parent runs): without that, the idle workers of a killed sweep waited on their
task queue for ever.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from .. import resources
from ..errors import ParameterError, SweepError, WorkerLostError
from ..blas_threads import limit_blas_threads, limit_loaded_since
from ..heap import keep_freed_memory

__all__ = ["SerialExecutor", "check_workers", "available_cpus", "default_workers",
           "workers_in_memory", "process_pool", "stop_pool", "shutdown_soon", "run_tasks",
           "connect"]


class SerialExecutor(cf.Executor):
    """Runs each task when it is submitted, in the calling thread."""

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller via the future
            future.set_exception(exc)
        return future


_PR_SET_PDEATHSIG = 1  # prctl(2): the signal a process gets when its parent ends


def _end_with_parent(parent: int) -> None:
    """Ask Linux to end this worker (SIGTERM) when its parent process ``parent`` ends, and
    end at once if it has ended already; elsewhere, or without prctl, nothing."""
    if not sys.platform.startswith("linux"):
        return
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return
    if prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) == 0 and os.getppid() != parent:
        os._exit(1)  # the parent ended before the request was made


def _ignore_interrupts(parent: int | None = None) -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (it stops the workers), SIGTERM
    ends the worker, and
    BLAS runs on one thread (:func:`hingeless.blas_threads.limit_blas_threads`: two workers
    with a BLAS pool each would spin against each other on the cores they share). A worker
    forked from a caller that runs one thread already is left as it is: setting the count
    again would start OpenBLAS's thread pools anew in it, threads that spin ~0.1 s of CPU
    each (tests/test_blas_threads.py). The allocator keeps the memory numpy frees
    (:func:`hingeless.heap.keep_freed_memory`; a forked worker has its caller's setting
    already). On Linux the worker ends with its ``parent`` process (:func:`_end_with_parent`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # SIGTERM ends a worker (stop_pool's, or its parent's end), whatever handler the
    # parent had when it forked it (the command line's raises KeyboardInterrupt, which a
    # worker would hand back as its task's result and wait for the next).
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if parent is not None:
        _end_with_parent(parent)
    limit_blas_threads(1)
    keep_freed_memory()


def check_workers(workers, name: str = "workers") -> int | None:
    """Local worker processes asked of a study: None (run in this process) or an integer
    >= 1 [-].

    Raises
    ------
    hingeless.errors.ParameterError
        Naming ``name`` (``--workers`` from the command line), if it is not.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ParameterError(f"{name} must be an integer >= 1, got {workers!r}")
    return workers


def available_cpus() -> int:
    """The CPUs this process may run on: its affinity mask where the system has one
    (``os.sched_getaffinity``, Linux: what ``taskset`` or a batch scheduler's cgroup
    cpuset gave it), else ``os.cpu_count()``, else 1; at most what a container's CPU quota
    allows (:func:`hingeless.resources.cpu_quota`: a container limited to 2 CPUs of a 64-core host sees 64 in
    its affinity) [-]."""
    try:
        count = max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # no affinity on this system (macOS, Windows)
        count = max(1, os.cpu_count() or 1)
    quota = resources.cpu_quota()
    return count if quota is None else min(count, quota)


def default_workers(tasks: int, *, most: int | None = None) -> int:
    """The local worker processes a command runs on when ``--workers`` is not given: one
    per CPU this process may run on (:func:`available_cpus`), at most one per task and at
    most ``most``, at least 1 [-].

    1 means: run in this process, as with ``--workers 1`` (no pool for one task or one
    CPU). No cap of its own: a serious tool takes the cores it is given, and
    ``--workers N`` asks for fewer. The library's studies (:func:`hingeless.sweep`,
    :func:`~hingeless.studies.rotor_map.rotor_map`) do not call it: without ``workers``
    they run in the calling process (a library starts no processes unasked).

    Parameters
    ----------
    tasks : int
        The study's tasks (a sweep's chunks to compute) [-].
    most : int, optional
        A cap of the caller's own (the report's 4) [-].
    """
    count = min(available_cpus(), int(tasks))
    if most is not None:
        count = min(count, int(most))
    return max(1, count)


def workers_in_memory(workers: int, task_bytes: int | None,
                      available: int | None = None) -> int:
    """The most of ``workers`` processes whose tasks fit in memory together: each holds
    one task of ``task_bytes`` at once, and together they may take
    :data:`hingeless.resources.SAFE_FRACTION` of the available memory, as one pass may
    (:func:`hingeless.resources.check_memory`); at least 1 (one task's own fit is checked
    where the task is made) [-].

    Parameters
    ----------
    workers : int
        Processes asked for [-].
    task_bytes : int or None
        Estimated peak bytes of one task (a sweep chunk's points in lockstep); None:
        unknown, no limit [bytes].
    available : int, optional
        Bytes available (default :func:`hingeless.resources.available_memory`, read only
        when the tasks together exceed :data:`hingeless.resources.CHECKED_ABOVE`; unknown:
        no limit) [bytes].
    """
    workers = int(workers)
    if not task_bytes or workers * task_bytes <= resources.CHECKED_ABOVE:
        return workers
    available = resources.available_memory() if available is None else available
    if available is None:
        return workers
    return max(1, min(workers, int(resources.SAFE_FRACTION * available // task_bytes)))


def process_pool(workers: int) -> cf.ProcessPoolExecutor:
    """The package's local worker processes.

    Forked on Linux (a script needs no ``__main__`` guard and the workers start at once),
    spawned elsewhere; the workers ignore SIGINT (:func:`stop_pool` ends them), end with
    this process on Linux (a killed sweep leaves none behind) and run BLAS on one thread
    unless the environment sets its threads
    (:func:`hingeless.blas_threads.limit_blas_threads`).

    Parameters
    ----------
    workers : int
        Number of worker processes [-].
    """
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    limit_loaded_since()  # scipy's BLAS, loaded after the limit: limited before the fork
    return cf.ProcessPoolExecutor(max_workers=workers,
                                  mp_context=multiprocessing.get_context(method),
                                  initializer=_ignore_interrupts,
                                  initargs=(os.getpid(),))


def stop_pool(pool: cf.Executor) -> None:
    """Shut a pool down at once: cancel the queued tasks and end the running ones (instead
    of waiting for them, which took 10–16 s after a Ctrl-C)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # before shutdown
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=1.0)


@contextlib.contextmanager
def pool_lifetime(pool: cf.Executor | None):
    """The lifetime of a pool the caller made (None: nothing to manage): on a normal end
    the pool is shut down after its tasks; on Ctrl-C or an error it is stopped at once
    (:func:`stop_pool`), never waited for."""
    if pool is None:
        yield None
        return
    try:
        yield pool
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True, cancel_futures=True)


def shutdown_soon(pool: cf.Executor | None) -> Callable[[], None]:
    """Ask a pool whose tasks have all ended to shut down, without waiting: its idle
    workers exit while the caller goes on (joining two workers took 8–20 ms on the 2
    cores, on the way from a sweep's last chunk to its file). The pool's own thread joins
    them; :func:`pool_lifetime`'s end then has nothing left to wait for.

    Returns
    -------
    callable
        Waits until the workers have exited (call it before returning, so that no thread of
        the pool outlives the study: a later fork must not meet one).
    """
    if pool is None:
        return lambda: None
    manager = getattr(pool, "_executor_manager_thread", None)  # joins the workers
    pool.shutdown(wait=False, cancel_futures=True)
    # Without that thread (another Python's pool), the plain shutdown that waits.
    return manager.join if manager is not None else (lambda: pool.shutdown(wait=True))


WORKER_LOST = ("a worker process ended abruptly (killed from outside, or by the system when "
               "memory ran out)")
"""The message of a study whose local worker process died (:func:`run_tasks`)."""


def run_tasks(executor: cf.Executor, tasks: Sequence[tuple[Any, Callable, tuple]],
              on_result: Callable[[Any, Any], Any], window: int | None = None,
              retries: int = 3, while_waiting: Callable[[], Any] | None = None) -> None:
    """Run ``tasks`` on ``executor``, calling ``on_result(key, result)`` as they end.

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Where the tasks run.
    tasks : sequence of (key, function, args)
        Submitted in this order; ``function(*args)`` must be picklable for a process pool.
    on_result : callable
        Called in the caller's thread with each task's key and result; the tasks that end
        together are handed over in the order of ``tasks``.
    window : int, optional
        At most this many tasks in flight (so a million-point sweep does not queue a
        million futures); default all.
    retries : int
        A task cancelled by someone else (e.g. dask cancelling the same task of an earlier,
        interrupted run) is submitted again, this many times at most.
    while_waiting : callable, optional
        Called once in the caller's thread after the first tasks are submitted, while
        they run elsewhere (e.g. the imports the caller will need for the results).

    Raises
    ------
    BaseException
        The first exception of a task (the tasks not yet ended are cancelled).
    hingeless.errors.WorkerLostError
        If a worker process of a process pool ended abruptly (:data:`WORKER_LOST`).
    """
    window = len(tasks) if window is None else window
    pending: dict = {}
    queue = iter(enumerate(tasks))
    cancelled: dict = {}

    def submit(position):
        _, function, args = tasks[position]
        pending[executor.submit(function, *args)] = position

    def refill():
        for position, _ in queue:
            submit(position)
            if len(pending) >= window:
                break

    refill()
    try:
        if while_waiting is not None:
            while_waiting()
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: pending[f]):
                position = pending.pop(future)
                try:
                    result = future.result()
                except cf.CancelledError:
                    cancelled[position] = cancelled.get(position, 0) + 1
                    if cancelled[position] > retries:
                        raise
                    submit(position)
                    continue
                except BrokenProcessPool as exc:  # a worker killed: one line, not a traceback
                    raise WorkerLostError(WORKER_LOST) from exc
                on_result(tasks[position][0], result)
            refill()
    finally:
        for future in pending:
            future.cancel()


def connect(address: str, timeout: str = "10s"):
    """A dask.distributed Client connected to the scheduler at ``address``.

    Parameters
    ----------
    address : str
        The scheduler's address, e.g. ``"tcp://10.0.0.5:8786"``.
    timeout : str
        How long to try (a dask time string).

    Raises
    ------
    hingeless.errors.SweepError
        If the scheduler cannot be reached within ``timeout``, or what answers there is
        not a dask scheduler (checked first, see :mod:`hingeless.studies.scheduler`).
    """
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - a dependency
        raise SweepError("--scheduler needs dask.distributed (pip install 'dask[distributed]')")
    from .scheduler import scheduler_problem

    problem = scheduler_problem(address, timeout)
    if problem is not None:
        raise SweepError(f"cannot connect to the dask scheduler at {address!r}: {problem}")
    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise SweepError(f"cannot connect to the dask scheduler at {address!r}: "
                         f"{text}") from None
