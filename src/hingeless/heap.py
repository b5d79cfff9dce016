"""How the C library's allocator (glibc's malloc) keeps the memory that numpy frees.

A jet pass (:mod:`hingeless.model.jets`) makes and drops a thousand arrays of tens to
hundreds of kB each. With glibc's defaults an array above its mmap threshold (128 kB at
start, then raised to the largest one freed) is mapped anew each time, and the heap's free
top above the trim threshold (twice that) is given back to the system at each free; either
way the next array's pages are new to the process, and the kernel zeroes each 4 kB page at
its first touch. Measured 2026-12-24 (this 2-core machine, load 5, N = 6, the stacked
linearization of :meth:`~hingeless.model.equations.BladeEquations.linearization` repeated
in a fresh process, ``benchmarks/analysis_cost.py``): 1,759 page faults and 4.9 ms per pass
of 22 points, 5,788 and 13.5 ms per pass of 64; with the settings below none, 2.1 ms and
4.4 ms. In a whole command the arrays' sizes vary and the allocator's own adaptation
catches part of it: the 1,240-point eigen sweep's chunk 2.21 → 2.00 × eig per point of CPU
time (docs/sweeps.md, "The heap"; every measurement: docs/speed-history.md).

:func:`keep_freed_memory` raises the two thresholds (:data:`MMAP_THRESHOLD`,
:data:`TRIM_THRESHOLD`), so the freed arrays' pages stay with the process for the next
ones: at most :data:`TRIM_THRESHOLD` of free heap is kept, and an array above
:data:`MMAP_THRESHOLD` is still mapped on its own. The command line and the package's
worker processes set it, for the rest of the process (glibc cannot be asked for its
setting, so it cannot be given back); a library call run in the caller's own process
(:func:`hingeless.studies.sweeps.run_sweep` without workers) does not, since it could not
undo it: a Python user who wants it calls :func:`keep_freed_memory` once. Nothing is done
where the user has set the allocator in the environment (:data:`USER_VARIABLES`), nor
elsewhere (another C library, another system).
Results do not depend on it: where an array's memory comes from changes no arithmetic.
"""

from __future__ import annotations

import os
import sys

__all__ = ["USER_VARIABLES", "MMAP_THRESHOLD", "TRIM_THRESHOLD", "keep_freed_memory"]

USER_VARIABLES = ("GLIBC_TUNABLES", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_",
                  "MALLOC_TOP_PAD_", "MALLOC_MMAP_MAX_", "MALLOC_ARENA_MAX")
"""Environment variables by which a user sets glibc's allocator; any of them set leaves it
alone."""

MMAP_THRESHOLD = 16 * 2**20
"""Arrays up to this size come from the heap, not a mapping of their own [bytes]."""

TRIM_THRESHOLD = 64 * 2**20
"""The heap's free top is given back to the system only above this [bytes]."""

_M_TRIM_THRESHOLD = -1  # glibc's mallopt parameters (malloc.h)
_M_MMAP_THRESHOLD = -3

_done = False


def keep_freed_memory() -> bool:
    """Set glibc's mmap and trim thresholds to :data:`MMAP_THRESHOLD` and
    :data:`TRIM_THRESHOLD` for the rest of the process (once; see the module's notes).

    Returns
    -------
    bool
        True if they are set (now or before), False where nothing was done: the
        environment sets the allocator (:data:`USER_VARIABLES`), or the C library is not
        glibc.
    """
    global _done
    if _done:
        return True
    if any(os.environ.get(name) for name in USER_VARIABLES):
        return False
    mallopt = _glibc_mallopt()
    if mallopt is None:
        return False
    # The mmap threshold first: setting either ends glibc's own adaptation of both.
    _done = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(
        mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _done


def _glibc_mallopt():
    """glibc's ``mallopt`` (int mallopt(int, int)), or None on another C library."""
    if not sys.platform.startswith("linux"):
        return None
    import ctypes

    try:
        libc = ctypes.CDLL(None)  # the process's own symbols: its C library's
        libc.gnu_get_libc_version  # glibc only (musl has a mallopt that does nothing)
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return None
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    return mallopt
