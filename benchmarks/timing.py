"""Timing helpers shared by the benchmark scripts (run them from any folder: each script
puts its own folder on ``sys.path``)."""

from __future__ import annotations

import time


def clock(func, timer=time.perf_counter):
    """Seconds of one call of ``func`` (wall time; ``timer=time.thread_time``: the calling
    thread's CPU time, which leaves out the time the process waits for a core on a shared
    machine)."""
    start = timer()
    func()
    return timer() - start


def eig_seconds(matrix, number=40, timer=time.perf_counter):
    """Seconds of one bare ``numpy.linalg.eig`` of ``matrix``, the mean of ``number`` in a
    row (``timer`` as in :func:`clock`): the unit of the benchmarks' ratios."""
    import numpy as np

    return clock(lambda: [np.linalg.eig(matrix) for _ in range(number)], timer) / number


def relative_to_n6(rows, key="per_point_seconds"):
    """Add ``per_point_over_n6`` (``key`` over that of the N = 6 row) to each row of a
    growth-with-N table; returns the rows."""
    base = next(r for r in rows if r["modes"] == 6)[key]
    for r in rows:
        r["per_point_over_n6"] = r[key] / base
    return rows
