"""How many threads the BLAS library (OpenBLAS, MKL, BLIS) may use in this process.

hingeless's linear algebra is many small products and 36 × 36 eigen-solves: a BLAS thread
pool adds its synchronization to each call and gains nothing, and on a shared or busy
machine its threads spin against the other processes' (measured 2026-12-24 on 2 cores at
load 4: a 12 × 12 θ_crit map 6 times slower in wall time with OpenBLAS's default threads
than with one; docs/sweeps.md, "BLAS threads"). The command line and the package's worker
processes therefore run BLAS on one thread, as dask.distributed's workers do, unless the
user has chosen a number in the environment (:data:`USER_VARIABLES`); a sweep or map run
from Python does the same for its own duration (:func:`one_blas_thread` on
:func:`hingeless.studies.sweeps.run_sweep`) and gives the setting back. A library that
runs the number asked for already is not told it again (:func:`_blas_to_change`: in a
forked worker that would start OpenBLAS's thread pool anew). A lockstep's results do not
depend on it (its products the same, bit for bit; tested); an LU of 100 rows or more
(numpy's, a one-point equilibrium at N ≥ 33) and scipy's LU of a time response do, in their
last digits, which is why scipy's BLAS gets the limit too.

A BLAS library loaded after the limit was set is not limited by it: scipy's (its own
OpenBLAS), which the package imports only where it is used (about 0.15 s of every start
otherwise: issue 22, start-up), is imported through :func:`scipy_linalg`, which gives it the
count in force, so that the results stay those of one thread.
"""

from __future__ import annotations

import contextlib
import functools
import os
import threading

__all__ = ["USER_VARIABLES", "limit_blas_threads", "blas_threads", "one_blas_thread",
           "limit_loaded_since", "scipy_linalg"]

USER_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                  "BLIS_NUM_THREADS")
"""Environment variables by which a user chooses the BLAS threads; any of them set leaves
the library's own setting alone."""

_process_threads: int | None = None
"""The count :func:`limit_blas_threads` set for the rest of the process (None: not set)."""

_blocks: list = []
"""The open :func:`blas_threads` blocks, innermost last: each [its count, the threadpoolctl
limiters of the libraries first loaded in it, given back at its end]."""


def _chosen_in_environment() -> bool:
    """Whether one of :data:`USER_VARIABLES` is set (not empty)."""
    return any(os.environ.get(name) for name in USER_VARIABLES)


def _blas_to_change(threads: int):
    """threadpoolctl's controller of this process's BLAS libraries if one of them runs
    another number of threads than ``threads``, else None.

    A library already at that number is left alone: setting it again is no change, but
    OpenBLAS, told its thread count in a forked child, first starts the thread pool that
    the fork left behind, and the new threads spin for 50–100 ms of CPU each before they
    sleep (measured 2026-12-24: two such threads, one per OpenBLAS of numpy and scipy, in
    every worker of a sweep and again in the caller after it, ~0.1–0.2 s of CPU a process
    on 2 cores shared with the chunks' computing)."""
    from threadpoolctl import ThreadpoolController

    blas = ThreadpoolController().select(user_api="blas")
    if all(library.num_threads == threads for library in blas.lib_controllers):
        return None
    return blas


def limit_blas_threads(threads: int = 1) -> bool:
    """Limit this process's BLAS library to ``threads`` threads, unless one of
    :data:`USER_VARIABLES` is set.

    Parameters
    ----------
    threads : int
        Threads the BLAS library may use [-], >= 1.

    Returns
    -------
    bool
        True if the limit was applied (or already held), False if the environment chose
        already.
    """
    global _process_threads
    if _chosen_in_environment():
        return False
    blas = _blas_to_change(int(threads))  # here: only the CLI and workers need it
    if blas is not None:
        blas.limit(limits=int(threads), user_api="blas")
    _process_threads = int(threads)
    return True


@contextlib.contextmanager
def blas_threads(threads: int = 1):
    """Within the block, BLAS on ``threads`` threads (then as before), unless one of
    :data:`USER_VARIABLES` is set (then the block runs as it is).

    Parameters
    ----------
    threads : int
        Threads the BLAS library may use in the block [-], >= 1.
    """
    if _chosen_in_environment():
        yield
        return
    blas = _blas_to_change(int(threads))  # None: every library runs that number already
    limiter = None if blas is None else blas.limit(limits=int(threads), user_api="blas")
    block = [int(threads), []]
    _blocks.append(block)
    try:
        yield
    finally:
        # By identity: two open blocks of one count are equal lists (list.remove took the
        # outer one, and then could not find the other).
        del _blocks[next(k for k, open_block in enumerate(_blocks) if open_block is block)]
        for late in reversed(block[1]):  # the libraries first loaded in the block, first
            late.restore_original_limits()
        if limiter is not None:
            limiter.restore_original_limits()


def one_blas_thread(function):
    """Decorate ``function`` to run with BLAS on one thread (:func:`blas_threads`)."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with blas_threads(1):
            return function(*args, **kwargs)

    return wrapper


def limit_loaded_since() -> None:
    """Give a BLAS library loaded since :func:`limit_blas_threads` (scipy's own OpenBLAS,
    which ``import scipy.optimize`` or ``scipy.integrate`` loads too) the process's count,
    unless the environment chose or no limit was set. Called before a pool of workers is
    forked (:func:`hingeless.studies.execution.process_pool`): a worker that had to limit
    an inherited library itself would start its thread pool anew (:func:`_blas_to_change`)."""
    if _process_threads is None or _chosen_in_environment():
        return
    blas = _blas_to_change(_process_threads)
    if blas is not None:
        blas.limit(limits=_process_threads, user_api="blas")


_scipy_linalg = None

_scipy_linalg_lock = threading.Lock()
"""Held by the first call of :func:`scipy_linalg` while it imports and limits: a second
thread's first call waits for it, and neither limits the library twice at once."""


def scipy_linalg():
    """The module ``scipy.linalg``, imported at the first call, its BLAS library (scipy's
    own OpenBLAS, which a limit set before it was loaded does not reach) then given the
    counts in force: :func:`limit_blas_threads`'s for the rest of the process, then each
    open :func:`blas_threads` block's, outermost first, given back at the block's end.

    The package imports scipy.linalg only through this, where it is used: about 0.15 s of
    ``import hingeless`` and of every command's start otherwise (issue 22, start-up). On
    more than one thread scipy's LU rounds otherwise (a time response's last digits).
    Thread-safe: the first calls of several threads import and limit once (a lock), and
    every later call reads the module without it.
    """
    global _scipy_linalg
    if _scipy_linalg is None:
        with _scipy_linalg_lock:
            if _scipy_linalg is None:  # not set by the thread that held the lock before
                import scipy.linalg

                if not _chosen_in_environment():
                    limit_loaded_since()
                    for block in _blocks:
                        blas = _blas_to_change(block[0])
                        if blas is not None:
                            block[1].append(blas.limit(limits=block[0], user_api="blas"))
                _scipy_linalg = scipy.linalg
    return _scipy_linalg
