"""Command-line command of parameter sweeps and stability maps (``sweep``); registered on
:data:`hingeless.interfaces.cli.app`.

``hingeless sweep`` takes the common options (``--case``, ``--set``, ``--model``,
``--vacuum``, ``--json``), a θ axis (``--theta``), the grid (``--grid``, repeatable, or the
case file's ``[sweep]`` table), ``--critical``, ``--out``, ``--resume``, ``--workers`` and
``--scheduler``; see :mod:`hingeless.studies.sweeps` and ``docs/sweeps.md``. A bad specification is
one line on stderr and exit status 2, with any existing results left untouched.
"""

from __future__ import annotations

import math
import sys
import time
import warnings
from typing import Annotated

import numpy as np
import typer

from hingeless.interfaces.cli_options import (
    BandOption,
    CaseOption,
    DEFAULT_CASE,
    JsonOption,
    MinGrowthOption,
    ModelOption,
    parse_theta,
    parse_theta_range,
    SetOption,
    VacuumOption,
    _RANGE_FORMS,
    _case,
    _filters,
)
from hingeless.interfaces.cli_output import (
    StderrLine,
    _err,
    _g,
    _header,
    _out,
    _print_json,
    _reported_errors,
    _table,
)
from hingeless.interfaces.cli_resume import Given, different_sweep
from hingeless.errors import (DifferentSweepError, HingelessWarning, ParameterError,
                              StoreError, WorkerLostError)
from hingeless.model.parameters import BUILTIN_CASES, load_case_file, parse_settings
from hingeless.validation import capped_workers, check_netcdf_file

__all__ = ["sweep_command", "ProgressBar"]

MAX_ROWS = 40
"""Rows of the text summary; the rest is in the file."""


class ProgressBar(StderrLine):
    """A one-line progress bar on stderr with the rate and the time left.

    Parameters
    ----------
    enabled : bool
        Draw nothing when False (not a terminal, or ``--json``).
    unit : str
        What is counted.
    """

    def __init__(self, enabled: bool, unit: str = "points", width: int = 28):
        self.enabled = enabled
        self.unit = unit
        self.width = width
        self.start = time.monotonic()
        self.first = None
        self.last_draw = 0.0
        self.drawn = False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if self.first is None:  # points already done (resume) do not count in the rate
            self.first = (done, now)
        if not self.enabled or (now - self.last_draw < 0.1 and done < total):
            return
        self.last_draw = now
        fraction = done / total if total else 1.0
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "-" * (self.width - filled)
        base_done, base_time = self.first
        elapsed = now - base_time
        rate = (done - base_done) / elapsed if elapsed > 0 and done > base_done else 0.0
        left = (total - done) / rate if rate > 0 else math.nan
        self._draw(f"[{bar}] {done}/{total} {self.unit}  {rate:.3g} {self.unit}/s  "
                   f"ETA {_clock(left)}", 78)


def _clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def _interactive() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


ThetaSweepOption = Annotated[str | None, typer.Option(
    "--theta", metavar="VALUE|START:STOP:COUNT",
    help="Collective pitch axis [rad], solved by continuation from 0 (default 0, or the "
         "[sweep] table's theta). With --critical: the search range START:STOP "
         "(default the [sweep] table's theta, else 0:0.6).")]
GridOption = Annotated[list[str] | None, typer.Option(
    "--grid", metavar="NAME=START:STOP:COUNT|NAME=V1,V2,...",
    help="A grid axis over any parameter or option, e.g. lambda_lag=0.02:0.2:10 or "
         "aero=greenberg,quasi-steady (repeatable; replaces the case file's [sweep] axes).")]
CriticalOption = Annotated[bool, typer.Option(
    "--critical", help="The critical pitch theta_crit at every grid point instead of the "
                       "eigenvalues at every theta.")]
OutOption = Annotated[str | None, typer.Option(
    "--out", metavar="FILE.nc",
    help="NetCDF file to write, its name ending in .nc (chunks are kept in FILE.nc.parts "
         "until the sweep is done).")]
ResumeOption = Annotated[bool, typer.Option(
    "--resume", help="Continue the sweep stored at --out; nothing already done is computed "
                     "again.")]
WorkersOption = Annotated[int | None, typer.Option(
    "--workers", metavar="N", help="Run on N local processes; 1: in this process (default: "
                                   "one per CPU, at most one per chunk, as many as fit in "
                                   "memory).")]
SchedulerOption = Annotated[str | None, typer.Option(
    "--scheduler", metavar="ADDRESS",
    help="Run on the dask.distributed cluster whose scheduler is at ADDRESS, e.g. "
         "tcp://10.0.0.5:8786.")]
ConnectTimeoutOption = Annotated[float, typer.Option(
    "--connect-timeout", metavar="SECONDS",
    help="How long to wait for the --scheduler to answer before giving up.")]
ChunkOption = Annotated[int | None, typer.Option(
    "--chunk-size", metavar="N", help="Grid points per task and per stored chunk, carried "
                                      "in lockstep (default: up to 32, 256 with --critical, "
                                      "at least ~4 chunks, but an eigenvalue sweep's of "
                                      "16 or more points where the grid has them, at most "
                                      "~1 GiB of memory).")]

ScanStrideOption = Annotated[int | None, typer.Option(
    "--scan-stride", metavar="K",
    help="With --critical: most grid steps of 0.01 rad in one step of each point's theta "
         "scan, 1 to 15 (default 15, the map search, which also looks at its neighbours' "
         "crossings; 1 visits every grid point: slowest, the reference).")]


def sweep_command(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: ThetaSweepOption = None,
    grid: GridOption = None,
    critical: CriticalOption = False,
    out: OutOption = None,
    resume: ResumeOption = False,
    workers: WorkersOption = None,
    scheduler: SchedulerOption = None,
    chunk_size: ChunkOption = None,
    connect_timeout: ConnectTimeoutOption = 10.0,
    vacuum: VacuumOption = False,
    band: BandOption = None,
    min_growth: MinGrowthOption = None,
    scan_stride: ScanStrideOption = None,
    json_output: JsonOption = False,
) -> None:
    """Sweep a grid of parameters: tracked eigenvalues at every theta, or theta_crit.

    The grid is the product of the --grid axes (or of the case file's [sweep] table); the
    theta axis is solved by continuation at every grid point. Results go to --out as
    NetCDF, written chunk by chunk, so an interrupted sweep continues with --resume.
    """
    from hingeless.studies import sweeps
    from hingeless.studies.execution import check_workers, default_workers, workers_in_memory
    from hingeless.studies.grid import check_chunk_points, chunk_bytes

    with _reported_errors():
        if chunk_size is not None:
            check_chunk_points(chunk_size, "--chunk-size")
        filters = _filters(band, min_growth)
        if scan_stride is not None:
            filters["scan_stride"] = scan_stride
        # The options of where and how it runs first: the spec builds the base case's
        # equations (its memory a point), a while for a large section table.
        check_workers(workers, "--workers")
        if workers is not None and scheduler is not None:
            raise ParameterError("give --workers or --scheduler, not both")
        if not (math.isfinite(connect_timeout) and connect_timeout > 0):
            raise ParameterError(f"--connect-timeout must be a number of seconds > 0, got "
                                 f"{connect_timeout:g}")
        if resume and out is None:
            raise ParameterError("--resume needs --out (the file of the sweep to continue)")
        if out is not None:  # writable before anything is computed (the store checks the rest)
            out = check_netcdf_file(out, "--out")  # the text as typed: "adir.nc/" refused
        spec, made_with = _spec(case, settings, model, theta, grid, critical, chunk_size,
                                vacuum, filters)
        given = Given(case, case not in BUILTIN_CASES, set(parse_settings(list(settings or ()))),
                      model is not None, vacuum, made_with["grid"], made_with["theta"])
        capped_note = None  # said once the store is checked (its errors come alone)
        typed_workers = workers  # --workers as typed
        if workers is not None and workers > spec.chunks:
            capped = capped_workers(workers, spec.chunks)
            more = ("" if chunk_size is not None or spec.chunk_points == 1 else
                    f" of {spec.chunk_points} points; a smaller --chunk-size makes more")
            capped_note = (f"hingeless: --workers {workers} capped at {capped}: the sweep has"
                           f" {spec.chunks} chunk{'s' if spec.chunks != 1 else ''} (tasks)"
                           f"{more}")
            workers = capped
        by_default = workers is None and scheduler is None
        given_workers = workers  # at most the sweep's chunks

        def workers_for(left: int) -> int:
            """The local workers for ``left`` chunks to compute: the default (one per CPU
            and chunk left, silently; 1: in this process) or --workers, at most one per
            chunk left (a resumed sweep's cap said once, in the command line's terms), their
            memory checked with the count that will run."""
            nonlocal capped_note
            count = default_workers(left) if by_default else given_workers
            running = capped_workers(count, left)
            fit = workers_in_memory(running, chunk_bytes(spec)) if running > 1 else running
            if fit < running:
                if not by_default:
                    raise _workers_refused(spec, typed_workers, running, fit)
                capped_note = _fewer_workers_note(spec, running, fit)
                return fit
            if left and running < count:  # a resumed sweep's --workers: the chunks left
                capped_note = (f"hingeless: --workers {typed_workers} capped at {running}: "
                               f"the sweep has {left} chunk{'s' if left != 1 else ''} left "
                               "to compute")
            return running

        local = scheduler is None
        if local and not resume:  # every chunk is left: refused before anything is made
            workers = workers_for(spec.chunks)
        bar = ProgressBar(_interactive() and not json_output)
        client = None
        first = []

        def progress(done, total):
            if not first:  # the store (if any) is open: nothing is refused any more
                first.append(done)
                if capped_note is not None and done < total:  # only if workers will run
                    _err(capped_note)
                if resume:
                    _err(f"hingeless: resuming {out}: {done} of {total} grid points are done "
                         "and reused" + ("" if done == total else "; computing the rest"))
            bar(done, total)

        def show(message, category, *args, **kwargs):
            if issubclass(category, HingelessWarning):
                bar.close()
                _err(f"hingeless: {message}")
            else:
                previous(message, category, *args, **kwargs)

        try:
            executor = None
            if scheduler is not None:
                client = sweeps.connect(scheduler, timeout=connect_timeout)
                executor = client.get_executor(pure=False)  # a task per submission
            with warnings.catch_warnings():
                warnings.simplefilter("always", HingelessWarning)
                previous = warnings.showwarning
                warnings.showwarning = show
                # A resumed sweep's chunks left are known once its store is read.
                dataset = sweeps.run_sweep_plain(spec, out=out, resume=resume,
                                                 workers=workers, executor=executor,
                                                 progress=progress,
                                                 workers_for=(workers_for if local and resume
                                                              else None),
                                                 made_with=made_with)
        except DifferentSweepError as exc:  # named by the options and files typed
            raise StoreError(different_sweep(exc, given)) from None
        except WorkerLostError as exc:
            bar.close()
            kept = ("nothing was kept (give --out to keep a sweep's chunks)" if out is None
                    else _kept(spec, out))
            raise WorkerLostError(f"{exc}: {kept} (fewer --workers or a smaller --chunk-size take "
                             "less memory)") from None
        except KeyboardInterrupt:
            bar.close()
            _err(_interrupted(spec, out))
            raise
        except OSError as exc:  # the disk (full, gone, read-only), not the input: one line
            bar.close()
            if out is None:  # nothing is written without --out: the system refused a resource
                raise StoreError(f"the sweep stopped: {exc.strerror or exc}") from None
            raise StoreError(f"cannot write {out}: {exc.strerror or exc}; "
                             f"{_kept(spec, out)}") from None
        finally:
            bar.close()
            if client is not None:
                client.close()
        _report(spec, dataset, out, json_output)


def _memory_text(spec, workers: int) -> str:
    """What ``workers`` chunks of ``spec`` at once need, and what may be used of the
    memory available (:data:`hingeless.resources.SAFE_FRACTION`)."""
    from hingeless.resources import SAFE_FRACTION, available_memory, describe_bytes
    from hingeless.studies.grid import chunk_bytes

    points = min(spec.chunk_points, spec.size)
    available = available_memory()
    free = ("" if available is None else f" and {describe_bytes(available)} is available "
            f"({SAFE_FRACTION * 100:g} % of it may be used)")
    return (f"{workers} chunks of {points} point{'s' if points != 1 else ''} in lockstep at "
            f"once need about {describe_bytes(workers * chunk_bytes(spec))} of memory{free}")


def _workers_refused(spec, workers: int, running: int, fit: int):
    """The one-line error of an explicit ``--workers`` whose ``running`` chunks at once (at
    most one per chunk left) do not fit in memory."""
    from hingeless.errors import ResourceError

    smaller = ", or a smaller --chunk-size" if min(spec.chunk_points, spec.size) > 1 else ""
    fewer = " or fewer" if fit > 1 else ""  # never fewer than 1
    return ResourceError(f"--workers {workers}: {_memory_text(spec, running)}: give "
                         f"--workers {fit}{fewer}{smaller}")


def _fewer_workers_note(spec, workers: int, fit: int) -> str:
    """The note of a default worker count cut to the chunks that fit in memory."""
    return (f"hingeless: note: {fit} chunk{'s' if fit != 1 else ''} at a time instead of "
            f"{workers} (one per CPU): {_memory_text(spec, workers)}; --workers N sets the "
            "count")


def _interrupted(spec, out) -> str:
    """What an interrupted sweep leaves behind, and how to go on."""
    if out is None:
        return "hingeless: interrupted; nothing was kept (give --out to keep a sweep's chunks)"
    return f"hingeless: interrupted: {_kept(spec, out)}"


def _kept(spec, out) -> str:
    """The chunks of the sweep to ``out`` on disk, and how to go on from them."""
    from hingeless.studies.store import SweepStore

    store = SweepStore(out)
    try:
        kept = sorted(store.completed()) if store.parts.is_dir() else []
    except OSError:
        kept = []
    points = sum(len(spec.chunk_range(i)) for i in kept if i < spec.chunks)
    return (f"{len(kept)} of {spec.chunks} chunks ({points} of {spec.size} grid points) are"
            f" kept in {store.parts}; run the same command with --resume to continue")


def _table_theta_range(value, source: str) -> tuple[float, float]:
    """The search range of a critical sweep from its case file's ``[sweep]`` ``theta``, read
    as ``--theta`` is with ``--critical``: ``"START:STOP"`` or ``"START:STOP:COUNT"`` (COUNT
    ignored); a list of values is refused, not read as a range (one line naming the table)."""
    if isinstance(value, str):
        try:
            return parse_theta_range(value, "sweep --critical")
        except ParameterError:
            pass
    raise ParameterError(
        f"{source} theta for sweep --critical is the search range: it must be "
        f"{_RANGE_FORMS}, in rad; got {value!r} (or give --theta START:STOP, which wins)")


def _spec(case, settings, model, theta, grid, critical, chunk_size, vacuum, filters=None):
    """The sweep's specification, and where its grid and θ axis were given (``{"grid":
    "--grid" | "[sweep]" | "none", "theta": "--theta" | "[sweep]" | "default"}``, recorded in
    its store to word a refused ``--resume``)."""
    from hingeless.studies import sweeps
    from hingeless.studies.grid import check_table_names, parse_grids

    resolved = _case(case, settings, model, vacuum)
    table = {}
    if case not in BUILTIN_CASES:
        table = load_case_file(case)[1]
    source = f"{case} [sweep]"
    if grid:  # --grid replaces the table's axes: only its theta is read, their names checked
        check_table_names(table, source)
        table = {key: value for key, value in table.items() if key == "theta"}
    # A critical sweep's table theta is its search range (_table_theta_range), not a θ axis.
    axes_table = {key: value for key, value in table.items()
                  if not (critical and key == "theta")}
    table_axes, table_theta = (sweeps.grid_from_table(axes_table, source) if axes_table
                               else ([], None))
    axes = parse_grids(grid) if grid else table_axes
    fixed = set(parse_settings(list(settings or ())))
    if model is not None:
        fixed.add("model")
    if vacuum:
        fixed.add("lock_number")
    for axis in axes:
        if axis.name in fixed:
            how = {"model": "--model", "lock_number": "--vacuum"}.get(axis.name, "--set")
            raise ParameterError(f"{axis.name} is both fixed with {how} and swept with --grid;"
                                 " give it once")
    made_with = {"grid": "--grid" if grid else "[sweep]" if axes else "none",
                 "theta": "--theta" if theta is not None else "default"}
    if critical:
        theta_range = None
        if theta is not None:
            theta_range = parse_theta_range(theta, "sweep --critical")
        elif "theta" in table:
            theta_range = _table_theta_range(table["theta"], source)
            made_with["theta"] = "[sweep]"
        return sweeps.make_spec(resolved, axes, critical=True, theta_range=theta_range,
                                chunk_points=chunk_size, **(filters or {})), made_with
    if theta is not None:
        thetas = parse_theta(theta)[0]
    else:
        thetas = table_theta if table_theta is not None else [0.0]
        if table_theta is not None:
            made_with["theta"] = "[sweep]"
    return sweeps.make_spec(resolved, axes, thetas, chunk_points=chunk_size,
                            **(filters or {})), made_with


# --------------------------------------------------------------------------- output


def _grid_text(spec) -> str:
    parts = [f"{axis.name} ({len(axis)})" for axis in spec.axes]
    if not spec.critical:
        thetas = spec.thetas
        if len(thetas) == 1:
            parts.append(f"θ = {_g(thetas[0])}")
        else:
            parts.append(f"θ ({len(thetas)}: {_g(thetas[0])} to {_g(thetas[-1])} rad)")
    return " × ".join(parts)


def _point_values(spec, flat):
    settings = spec.point_settings(flat)
    return [settings[axis.name] for axis in spec.axes]


def _cell(value) -> str:
    return value if isinstance(value, str) else _g(value)


def _critical_rows(spec, ds, shown):
    """Headers, table rows and JSON records of the first ``shown`` grid points."""
    rows, records = [], []
    theta_crit = ds["theta_crit"].values.reshape(spec.size)
    labels = ds["label"].values.reshape(spec.size)
    freq = ds["frequency"].values.reshape(spec.size)
    at_start = ds["unstable_at_start"].values.reshape(spec.size)
    names = (ds["name"].values.reshape(spec.size) if "name" in ds
             else np.full(spec.size, ""))
    excluded = (ds["excluded"].values.reshape(spec.size) if "excluded" in ds
                else np.zeros(spec.size, dtype=int))
    messages = ds["message"].values.reshape(spec.size)
    for flat in range(shown):
        values = _point_values(spec, flat)
        crit = float(theta_crit[flat])
        note = ""
        if messages[flat]:
            note = "failed: " + str(messages[flat])[:60]
        elif at_start[flat]:
            note = f"UNSTABLE AT START ({at_start[flat]} root{'s' if at_start[flat] > 1 else ''})"
        if excluded[flat] and not messages[flat]:
            note = (note + "; " if note else "") + f"{excluded[flat]} excluded"
        if math.isfinite(crit):
            cells = [f"{crit:.5f}", f"{math.degrees(crit):.2f}",
                     str(names[flat]) or str(labels[flat]), f"{freq[flat]:.4g}"]
        else:
            cells = ["none", "", "", ""]
        rows.append([_cell(v) for v in values] + cells + [note])
        records.append({
            "grid": dict(zip([a.name for a in spec.axes], values)),
            "theta_crit": crit if math.isfinite(crit) else None,
            "label": str(labels[flat]) or None,
            "frequency": float(freq[flat]) if math.isfinite(crit) else None,
            "unstable_at_start": int(at_start[flat]),
            "starts_unstable": bool(at_start[flat]),
            "name": str(names[flat]) or None,
            "excluded": int(excluded[flat]),
            "failed": bool(messages[flat]), "message": str(messages[flat]),
        })
    headers = [a.name for a in spec.axes] + ["θ_crit [rad]", "[deg]", "unstable mode",
                                             "frequency [/rev]", ""]
    return headers, rows, records


def _eigen_rows(spec, ds, shown):
    """Headers, table rows and JSON records of the first ``shown`` grid points."""
    rows, records = [], []
    count, modes = len(spec.thetas), ds.sizes["mode"]
    unstable = ds["unstable"].values.reshape(spec.size, count)
    real = ds["real"].values.reshape(spec.size, count, modes)
    labels = ds["label"].values.reshape(spec.size, count, modes)
    names = ds["name"].values
    freq = ds["frequency"].values.reshape(spec.size, count, modes)
    low = ds["low_confidence"].values.reshape(spec.size, count, modes)
    messages = ds["message"].values.reshape(spec.size)
    for flat in range(shown):
        values = _point_values(spec, flat)
        first = np.flatnonzero(unstable[flat])
        record = {"grid": dict(zip([a.name for a in spec.axes], values)),
                  "first_unstable_theta": None, "label": None, "name": None,
                  "frequency": None,
                  "low_confidence_steps": int(low[flat].sum()),
                  "failed": bool(messages[flat]), "message": str(messages[flat])}
        if first.size:
            t = int(first[0])
            j = int(np.nanargmax(np.where(np.isnan(real[flat, t]), -np.inf, real[flat, t])))
            record.update(first_unstable_theta=float(spec.thetas[t]),
                          label=str(labels[flat, t, j]), name=str(names[j]),
                          frequency=float(freq[flat, t, j]))
            cells = [_g(spec.thetas[t]), record["label"], f"{record['frequency']:.4g}"]
        else:
            cells = ["none", "", ""]
        note = "failed: " + record["message"][:60] if record["failed"] else ""
        rows.append([_cell(v) for v in values] + cells + [str(record["low_confidence_steps"]),
                                                          note])
        records.append(record)
    headers = [a.name for a in spec.axes] + ["first unstable θ [rad]", "mode",
                                             "frequency [/rev]", "low-confidence steps", ""]
    return headers, rows, records


def _report(spec, ds, out, json_output) -> None:
    """Print the sweep's summary from ``ds``: a PlainDataset (the sweep just run) or an
    xarray Dataset (a finished file resumed), read alike (``ds[name].values``)."""
    # The table shows the first MAX_ROWS points; the JSON summary has every point.
    shown = spec.size if json_output else min(spec.size, MAX_ROWS)
    if spec.critical:
        headers, rows, records = _critical_rows(spec, ds, shown)
    else:
        headers, rows, records = _eigen_rows(spec, ds, shown)
    failed = int(np.count_nonzero(ds["failed"].values))
    summary = {
        "kind": "critical" if spec.critical else "eigenvalues",
        "out": None if out is None else str(out),
        "dims": {str(k): int(v) for k, v in ds.sizes.items()},
        "grid": {a.name: list(a.values) for a in spec.axes},
        "points": spec.size, "failed": failed,
    }
    outside = 0
    if not spec.critical:
        summary["theta"] = list(spec.thetas)
        summary["low_confidence_steps"] = int(np.count_nonzero(
            ds["low_confidence"].values))
        summary["grid_tracking"] = str(ds.attrs.get("grid_tracking", "ok"))
        outside = int(np.count_nonzero(ds["outside_validity"].values))
        summary["outside_validity"] = outside
    if outside:
        _err(f"hingeless: warning: {outside} of {ds['outside_validity'].size} equilibria"
             " (grid point and theta) are outside the model's range of validity (|tip w|, |tip v| "
             "<= 0.2 R, |tip phi| <= 0.3 rad); see the 'outside_validity' variable")
    if json_output:
        summary["results"] = records
        _print_json(summary, spec.case)
        return
    _out(_header(spec.case))
    plural = "s" if spec.size != 1 else ""
    _out(f"sweep over {_grid_text(spec)}: {spec.size} grid point{plural}, {failed} failed")
    if out is not None:
        _out(f"wrote {out}")
    _out()
    align = "r" * (len(headers) - 1) + "l"
    if not spec.critical:
        align = "r" * len(spec.axes) + "rlrrl"
    for line in _table(headers, rows, align):
        _out(line)
    if spec.size > MAX_ROWS:
        where = f" (all in {out})" if out is not None else ""
        _out(f"... {spec.size - MAX_ROWS} more grid points{where}")
    if failed:
        _err(f"hingeless: {failed} grid point{'s' if failed != 1 else ''} failed to converge;"
             " see the 'message' variable")
    problem = ds.attrs.get("grid_tracking", "ok")
    if not spec.critical and problem != "ok":
        _err(f"hingeless: warning: {problem}")
