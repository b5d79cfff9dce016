"""How many threads the BLAS library (OpenBLAS, MKL, BLIS) may use in this process.

hingeless's linear algebra is many small products and 36 × 36 eigen-solves: a BLAS thread
pool adds its synchronization to each call and gains nothing, and on a shared or busy
machine its threads spin against the other processes' (measured 2026-12-24 on 2 cores at
load 4: a 12 × 12 θ_crit map 6 times slower in wall time with OpenBLAS's default threads
than with one; docs/sweeps.md, "BLAS threads"). The command line and the package's worker
processes therefore run BLAS on one thread, as dask.distributed's workers do, unless the
user has chosen a number in the environment (:data:`USER_VARIABLES`); a sweep or map run
from Python does the same for its own duration (:func:`one_blas_thread` on
:func:`hingeless.studies.sweeps.run_sweep`) and gives the setting back. Results do not
depend on it (the products are the same, bit for bit; tested).
"""

from __future__ import annotations

import contextlib
import functools
import os

__all__ = ["USER_VARIABLES", "limit_blas_threads", "blas_threads", "one_blas_thread"]

USER_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                  "BLIS_NUM_THREADS")
"""Environment variables by which a user chooses the BLAS threads; any of them set leaves
the library's own setting alone."""


def _chosen_in_environment() -> bool:
    """Whether one of :data:`USER_VARIABLES` is set (not empty)."""
    return any(os.environ.get(name) for name in USER_VARIABLES)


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
        True if the limit was applied, False if the environment chose already.
    """
    if _chosen_in_environment():
        return False
    from threadpoolctl import threadpool_limits  # here: only the CLI and workers need it

    threadpool_limits(limits=int(threads), user_api="blas")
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
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=int(threads), user_api="blas"):
        yield


def one_blas_thread(function):
    """Decorate ``function`` to run with BLAS on one thread (:func:`blas_threads`)."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with blas_threads(1):
            return function(*args, **kwargs)

    return wrapper
