"""Parameter sweeps and stability maps: a grid over named parameters, θ by continuation.

A sweep is a grid over any named :class:`~hingeless.model.parameters.Blade` or
:class:`~hingeless.model.parameters.Options` parameters (the *grid axes*), and at each grid point
either

* the eigenvalues at every collective pitch of a θ axis, solved by continuation in θ from
  θ = 0 (:func:`hingeless.analyses.stability.sweep`'s method) with every branch tracked
  (:mod:`hingeless.analyses.tracking`), or
* the critical pitch θ_crit (``critical=True``), by the map search: the points of a chunk
  in lockstep (:func:`hingeless.analyses.lockstep.critical_points`), each odd point of a
  checkerboard after its solved neighbours (:mod:`hingeless.analyses.critical_map`), with
  the θ_crit of :func:`hingeless.analyses.critical.search_critical_pitch` to its tolerance
  wherever the map's scan steps over nothing the one-point scan sees.

The result is an :class:`xarray.Dataset` (:func:`run_sweep`; :func:`run_sweep_plain` gives
the same variables as plain arrays, without importing xarray) with the grid axes (and
``theta``, ``mode``) as dimensions, units in the attributes of every variable, and the
resolved case, the grid, the package version and the digest of the specification in the
global attributes; see
``docs/sweeps.md`` for the variables.

The rooms: :mod:`~hingeless.studies.grid` (the axes and the :class:`SweepSpec`),
:mod:`~hingeless.studies.points` (what a point or a chunk computes),
:mod:`~hingeless.studies.execution` (where the chunks run) and
:mod:`~hingeless.studies.dataset` (the Dataset from the records); this module runs a sweep
(:func:`sweep`, :func:`run_sweep`) and keeps the names of all four importable.

Work is split into *chunks* of grid points (the same chunks whoever computes them). A
chunk is a task for a :class:`concurrent.futures.Executor`: the serial loop, a
:class:`~concurrent.futures.ProcessPoolExecutor` (``workers=N``) and a dask.distributed
``Client.get_executor()`` run the same function on the same chunks, and each grid point is
computed on its own from θ = 0, so the results are identical whatever the executor and the
order. Workers return plain arrays; only the caller writes (:mod:`hingeless.studies.store`).
The functions here never print; progress goes to an optional ``progress(done, total)``
callback, counted in grid points.
"""

from __future__ import annotations

import concurrent.futures as cf
import warnings
from collections.abc import Callable
from typing import Any

from ..analyses.analysis import refuse_at_rest, resolve_case
from ..analyses.equilibrium import CONTINUATION_STEP
from ..errors import HingelessWarning, ParameterError, StoreError, SweepError
from ..blas_threads import one_blas_thread
from ..model.parameters import Case
from ..validation import capped_workers, check_thetas
from . import execution
from .dataset import (OUTPUT_NAMES, assemble, assemble_plain, import_for_dataset,
                      import_for_file, load)
from .execution import connect
from .grid import (CRITICAL_CHUNK, DEFAULT_THETA_RANGE, LOCKSTEP_CHUNK, PARAMETER_UNITS,
                   SPEED_AXIS, Axis, SweepSpec, axes_of, grid_from_table, make_spec,
                   parse_grid)
from .plain_dataset import PlainDataset
from .points import (LABELS, theta_path, critical_point, critical_points, eigen_point,
                     eigen_points, run_chunk)
from .store import SweepStore, netcdf_engine

__all__ = [
    "Axis",
    "SweepSpec",
    "SweepError",
    "sweep",
    "run_sweep",
    "run_sweep_plain",
    "PlainDataset",
    "make_spec",
    "parse_grid",
    "grid_from_table",
    "run_chunk",
    "DEFAULT_THETA_RANGE",
    "CONTINUATION_STEP",
    "load", "connect", "eigen_point", "eigen_points", "critical_point", "critical_points",
    "assemble", "PARAMETER_UNITS", "LOCKSTEP_CHUNK", "CRITICAL_CHUNK", "SPEED_AXIS",
    "OUTPUT_NAMES", "LABELS",
]


def run_sweep(spec: SweepSpec, *, out=None, resume: bool = False, workers: int | None = None,
              executor: cf.Executor | None = None,
              progress: Callable[[int, int], Any] | None = None):
    """Run a checked sweep and return its :class:`xarray.Dataset` (see :func:`sweep`);
    without ``workers`` or ``executor``, in this process."""
    result = _run(spec, out=out, resume=resume, workers=workers, executor=executor,
                  progress=progress, while_waiting=import_for_dataset)
    return result.to_xarray() if isinstance(result, PlainDataset) else result


def run_sweep_plain(spec: SweepSpec, *, out=None, resume: bool = False,
                    workers: int | None = None, executor: cf.Executor | None = None,
                    progress: Callable[[int, int], Any] | None = None,
                    workers_for: Callable[[int], int | None] | None = None,
                    made_with: dict | None = None):
    """Run a checked sweep as :func:`run_sweep` does, without xarray: the result as plain
    arrays, written to ``out`` with h5netcdf alone (the same file, byte for byte).

    ``workers_for``: called with the number of chunks left to compute once the store is
    checked and read, before any is computed, it gives the local workers to compute them
    on in place of ``workers`` (the command line's: its default
    (:func:`hingeless.studies.execution.default_workers`) for the chunks left, or its
    ``--workers``, checked against the memory with the count that will run); an error it
    raises stops the sweep with nothing computed.
    ``made_with``: where the command line took the grid and θ axis from, recorded in a new
    store (:meth:`hingeless.studies.store.SweepStore.open`).

    Returns
    -------
    PlainDataset or xarray.Dataset
        The :class:`~hingeless.studies.plain_dataset.PlainDataset` of the sweep (its
        ``to_xarray()`` is :func:`run_sweep`'s Dataset); or, when ``out`` already holds
        this sweep's result and ``resume`` is given, the :class:`xarray.Dataset` read from
        it. Both are read the same way (``result["name"].values``, ``result.sizes``,
        ``result.attrs``).
    """
    return _run(spec, out=out, resume=resume, workers=workers, executor=executor,
                progress=progress, while_waiting=import_for_file,
                workers_for=workers_for, made_with=made_with)


@one_blas_thread
def _run(spec: SweepSpec, *, out, resume: bool, workers: int | None,
         executor: cf.Executor | None, progress: Callable[[int, int], Any] | None,
         while_waiting: Callable[[], Any],
         workers_for: Callable[[int], int | None] | None = None,
         made_with: dict | None = None):
    """The sweep of :func:`run_sweep` and :func:`run_sweep_plain`; ``while_waiting`` is
    called while workers compute (the imports the caller will need)."""
    execution.check_workers(workers)
    if workers is not None and executor is not None:
        raise ParameterError("give workers or an executor, not both")
    if resume and out is None:
        raise ParameterError("--resume needs --out (the file of the sweep to continue)")
    total = spec.size
    store = None
    done_points = 0
    results: dict[int, list] = {}
    if out is not None:
        store = SweepStore(out)
        status = store.open(spec.to_dict(), spec.digest(), resume=resume,
                            made_with=made_with)
        if status == "complete":
            import xarray as xr

            finished = xr.load_dataset(store.out, engine=netcdf_engine())
            if finished.attrs.get("output_names") != OUTPUT_NAMES:
                raise StoreError(
                    f"cannot resume: {store.out} was written by an earlier hingeless with"
                    " other output names (decay_rate, mode_name, fraction); run the sweep"
                    " again with another --out (or remove the file)")
            if progress is not None:
                progress(total, total)
            return finished
        damaged = []
        for index in sorted(store.completed()):
            records = store.read_chunk(index)
            if records is not None and [r["point"] for r in records] == list(
                    spec.chunk_range(index)):
                results[index] = records
            else:
                damaged.append(store.chunk_path(index).name)
        if damaged:
            shown = ", ".join(damaged[:5]) + (", ..." if len(damaged) > 5 else "")
            warnings.warn(f"{len(damaged)} damaged chunk{'s' if len(damaged) != 1 else ''} in "
                          f"{store.parts} ({shown}) will be computed again",
                          HingelessWarning, stacklevel=2)
    done_points = sum(len(r) for r in results.values())
    todo = [i for i in range(spec.chunks) if i not in results]
    if workers_for is not None:
        workers = execution.check_workers(workers_for(len(todo)))
    if progress is not None:
        progress(done_points, total)

    # Chunk files are written by one thread of their own, in order, so that computing goes
    # on while a file is flushed to disk (fsync: ~10-20 ms a chunk, the time of ~50-80
    # eigs), and the Dataset is assembled and its file written while the last ones are;
    # every write is waited for before the file takes its name and before the sweep ends,
    # is interrupted or fails, and a write that failed raises as it did in line.
    writer = (cf.ThreadPoolExecutor(max_workers=1, thread_name_prefix="hingeless-chunks")
              if store is not None else None)
    writes: list = []

    def on_result(index, records):
        nonlocal done_points
        if store is not None:
            for done in [w for w in writes if w.done()]:
                done.result()
            writes.append(writer.submit(store.write_chunk, index, records))
        results[index] = records
        done_points += len(records)
        if progress is not None:
            progress(done_points, total)

    owned = None
    waiting = while_waiting  # while the workers compute (not with the serial loop)
    if executor is None:
        if workers is None or workers == 1 or not todo:  # nothing left: no pool
            executor, window, waiting = execution.SerialExecutor(), 1, None
        else:
            used = capped_workers(workers, len(todo))
            if used < workers:
                warnings.warn(f"workers={workers} capped at {used}: the sweep has only "
                              f"{len(todo)} chunk{'s' if len(todo) != 1 else ''} to compute",
                              HingelessWarning, stacklevel=2)
            executor = owned = execution.process_pool(used)
            window = 2 * used
    else:
        window = 64
    tasks = [(index, run_chunk, (spec, index)) for index in todo]

    def chunks_on_disk():
        writer.shutdown(wait=True)
        for write in writes:  # a write that failed raises here as it did in line
            write.result()

    workers_gone = execution.shutdown_soon(None)
    try:
        with execution.pool_lifetime(owned):  # Ctrl-C or an error: stopped, not waited for
            execution.run_tasks(executor, tasks, on_result, window, while_waiting=waiting)
            workers_gone = execution.shutdown_soon(owned)  # they exit while we assemble
        records = [r for index in sorted(results) for r in results[index]]
        dataset = assemble_plain(spec, records)
        if store is not None:  # assembled and written while the last chunks are flushed;
            # the file replaces nothing before every chunk computed is on disk
            store.finish(dataset, before_replace=chunks_on_disk)
    finally:
        if writer is not None:  # the chunks computed are on disk whatever happens
            writer.shutdown(wait=True)
        workers_gone()
    return dataset


def sweep(case: Case | str | None = None, grid=None, theta=None, *, critical: bool = False,
          theta_range=None, out=None, resume: bool = False, workers: int | None = None,
          executor: cf.Executor | None = None, progress: Callable | None = None,
          chunk_points: int | None = None, vacuum: bool = False, band=None,
          min_growth: float = 0.0, scan_stride: int | None = None, **settings):
    """Sweep a grid of parameters: eigenvalues at every θ, or θ_crit at every grid point.

    Parameters
    ----------
    case : Case or str, optional
        The base case (a Case, a built-in name or a case-file path); default
        ``"seed-eq15"``.
    grid : mapping or sequence, optional
        The grid axes: ``{"lambda_lag": [0.02, 0.05, 0.1], "kappa": [...]}`` or a sequence
        of :class:`Axis` or of ``(name, values)`` pairs, outermost axis first. Any Blade or
        Options field; values are validated before anything runs.
    theta : float or sequence of float, optional
        The θ axis of an eigenvalue sweep, solved by continuation from θ = 0; default 0
        [rad]. Not with ``critical`` (give ``theta_range``).
    critical : bool
        Find θ_crit (:func:`hingeless.analyses.critical.search_critical_pitch`) at every
        grid point instead.
    theta_range : (float, float), optional
        Search range of θ_crit; default (0, 0.6) [rad].
    out : str or os.PathLike, optional
        NetCDF file to write; the work in progress is kept in ``<out>.parts`` chunk by
        chunk (:mod:`hingeless.studies.store`).
    resume : bool
        Continue the sweep stored at ``out`` (only the missing chunks are computed); its
        chunks (``<out>.parts``) or its finished file must be there, else StoreError
        (nothing to resume: a mistyped ``out`` does not start a new sweep).
    workers : int, optional
        Run on this many local processes (a ProcessPoolExecutor), at most one per chunk
        to compute (more warns with :class:`hingeless.errors.HingelessWarning`); 1 runs in
        this process. Default: in this process, for a library starts no processes
        unasked (only the command line, ``hingeless sweep`` without ``--workers``, takes
        the CPUs: :func:`hingeless.studies.execution.default_workers`).
    executor : concurrent.futures.Executor, optional
        Run the chunks on this executor, e.g.
        ``distributed.Client(...).get_executor(pure=False)`` (``pure=False``: every
        submission is a task of its own, so a resumed sweep never meets the cancelled
        tasks of the run it resumes).
    progress : callable, optional
        Called as ``progress(done, total)`` (grid points) when the sweep starts and after
        every chunk.
    chunk_points : int, optional
        Grid points per chunk, carried in lockstep; default up to
        :data:`LOCKSTEP_CHUNK` (:data:`CRITICAL_CHUNK` for a critical sweep), and at least
        about 4 chunks.
    vacuum : bool
        No aerodynamic loads (Lock number 0).
    band : (float, float), optional
        Critical sweeps: count only roots with frequencies in (low, high) [per rev]
        (default all; see :func:`hingeless.analyses.critical.search_critical_pitch`).
    min_growth : float
        Critical sweeps: count a root as unstable only when Re s > min_growth [per rev].
    scan_stride : int, optional
        Critical sweeps: most grid steps (of 0.01 rad) in one step of a point's θ scan, 1
        to :data:`hingeless.analyses.scan.MAP_STRIDE` (the default); 1 visits every
        grid point (docs/sweeps.md, "The map search").
    **settings
        Changes to the base case (any Blade or Options field) that are not swept.

    Returns
    -------
    xarray.Dataset
        See ``docs/sweeps.md``.

    Raises
    ------
    hingeless.errors.ParameterError
        For an empty or inconsistent specification or an unknown parameter.
    hingeless.errors.StoreError
        If ``out`` exists (without ``resume``) or belongs to a different sweep, or if
        ``resume`` is given and there is nothing at ``out`` to resume.

    Notes
    -----
    The sweep runs BLAS on one thread (the caller's setting is restored after it). Its
    worker processes, like the command line, raise glibc's mmap and trim thresholds
    (:func:`hingeless.heap.keep_freed_memory`); the calling process's allocator is left
    as it is, since glibc's setting cannot be read back and restored: call
    ``hingeless.heap.keep_freed_memory()`` once for the ~10 % it saves a serial sweep's
    chunks (docs/sweeps.md, "The heap"). No result depends on either.

    Examples
    --------
    >>> ds = sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, critical=True,
    ...            modes=2)  # doctest: +SKIP
    >>> ds.theta_crit.sel(lambda_lag=0.1)  # doctest: +SKIP
    """
    swept = axes_of(grid)
    overlap = sorted({axis.name for axis in swept} & set(settings))
    if overlap:
        raise ParameterError(f"{overlap[0]} is both set and swept; give it once")
    if critical and theta is not None:
        raise ParameterError("a critical sweep searches theta_range=(start, stop); it takes"
                             " no theta axis")
    if not critical and theta_range is not None:
        raise ParameterError("theta_range is the search range of a critical sweep; give"
                             " theta for the theta axis of an eigenvalue sweep")
    base = resolve_case(case, vacuum=vacuum, **settings)
    refuse_at_rest(base)  # a case at rest has no per-rev roots to sweep
    thetas = None
    if not critical:
        thetas = check_thetas(0.0 if theta is None else theta, "theta")
    spec = make_spec(base, swept, thetas, critical=critical, theta_range=theta_range,
                     chunk_points=chunk_points, band=band, min_growth=min_growth,
                     scan_stride=scan_stride)
    return run_sweep(spec, out=out, resume=resume, workers=workers, executor=executor,
                     progress=progress)
