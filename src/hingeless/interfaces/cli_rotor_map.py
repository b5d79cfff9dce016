"""``hingeless rotor --grid``: the stability map of a rotor on its support over the
support's and the blade's parameters (:mod:`hingeless.studies.rotor_map`).

``hingeless rotor --case FILE --rpm START:STOP:COUNT --grid NAME=START:STOP:COUNT
[--grid ...] [--out FILE.nc] [--workers N] [--plot FILE] [--json]``: at every grid point the
largest real part of the rotor's roots over the rpm range, where it is, its branch's name
and the unstable bands; a table (the first :data:`MAX_ROWS` points), ``--json`` the summary
and a record per point, ``--out`` the Dataset as NetCDF, ``--plot`` the boundary map.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from hingeless.interfaces.cli_output import _err, _g, _out, _print_json, _table
from hingeless.interfaces.cli_sweep import ProgressBar, _interactive
from hingeless.plots.rotor_map import speed_span
from hingeless.validation import check_netcdf_file

__all__ = ["run_rotor_map", "MAX_ROWS", "blade_loads", "on_support"]

#: Rows of the text table; the rest is in the file.
MAX_ROWS = 40


def run_rotor_map(rotor, speeds, grid: list[str], *, out: str | Path | None,
                  workers: int | None,
                  plot: Path | None, json_output: bool) -> None:
    """Compute and report a rotor map (inside the command's error reporting).

    Parameters
    ----------
    rotor : hingeless.model.rotor.RotorCase
    speeds : list of float or None
        ``--rpm`` [rpm]; None: the case's rpm (or the ``rpm`` axis).
    grid : list of str
        The ``--grid`` texts.
    workers : int or None
        ``--workers``; None: one per CPU, at most one per grid point
        (:func:`hingeless.studies.execution.default_workers`), 1 in this process.
    """
    from hingeless.studies.execution import check_workers, default_workers
    from hingeless.studies.rotor_map import parse_rotor_grid, rotor_map
    from hingeless.studies.store import write_netcdf

    check_workers(workers, "--workers")
    if out is not None:
        out = check_netcdf_file(out, "--out")  # the text as typed: "adir.nc/" refused
    axes = [parse_rotor_grid(text, rotor) for text in grid]
    size = math.prod(len(axis.values) for axis in axes)
    if workers is None:  # one per CPU, at most one per grid point; 1: in this process
        workers = default_workers(size)
    elif workers > size:  # as sweep says it: no idle process, and the user told so
        _err(f"hingeless: --workers {workers} capped at {size}: the map has {size} grid "
             f"point{'s' if size != 1 else ''}")
        workers = size
    bar = ProgressBar(_interactive() and not json_output)
    try:
        ds = rotor_map(rotor, axes, speeds, workers=workers, progress=bar)
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: said, as a sweep says what it kept
        bar.close()
        _err("hingeless: interrupted; nothing was written (a map is written once all its "
             "grid points are done)")
        raise
    finally:
        bar.close()
    if out is not None:
        write_netcdf(ds, out)
    if plot is not None:
        _draw(ds, plot)
    records = _records(ds, axes)
    failed = sum(r["failed"] for r in records)
    if json_output:
        _print_json({"kind": "rotor_map", "out": None if out is None else str(out),
                     "dims": {str(k): int(v) for k, v in ds.sizes.items()},
                     "grid": {a.name: list(a.values) for a in axes},
                     "rpm": speeds if speeds is not None else (
                         None if "rpm" in ds.dims else [rotor.rpm]),
                     "points": len(records), "failed": failed, "results": records})
        return
    _print_text(rotor, ds, axes, speeds, records, out, plot)
    if failed:
        _err(f"hingeless: {failed} grid point{'s' if failed != 1 else ''} failed; see the "
             "'message' variable")


def _records(ds, axes) -> list[dict]:
    """One record per grid point, in grid (C) order."""
    names = [a.name for a in axes]
    flat = {k: ds[k].values.ravel() for k in ("max_real", "peak_rpm", "name", "unstable",
                                              "slow_growth", "band_count", "start_rpm",
                                              "stop_rpm", "method", "failed", "message")}
    grids = [g.ravel() for g in
             np.meshgrid(*[ds[n].values for n in names], indexing="ij")]
    out = []
    for j in range(len(flat["max_real"])):
        real = float(flat["max_real"][j])
        start, stop = float(flat["start_rpm"][j]), float(flat["stop_rpm"][j])
        out.append({
            "grid": {n: float(g[j]) for n, g in zip(names, grids)},
            "max_real": real if math.isfinite(real) else None,
            "peak_rpm": float(flat["peak_rpm"][j]) if math.isfinite(real) else None,
            "name": str(flat["name"][j]) or None,
            "unstable": bool(flat["unstable"][j]),
            "slow_growth": bool(flat["slow_growth"][j]),
            "band_count": int(flat["band_count"][j]),
            "start_rpm": start if math.isfinite(start) else None,
            "stop_rpm": stop if math.isfinite(stop) else None,
            "method": str(flat["method"][j]),
            "failed": bool(flat["failed"][j]), "message": str(flat["message"][j])})
    return out


def _draw(ds, path: Path) -> None:
    from matplotlib.figure import Figure

    from hingeless.plots.rotor_map import plot_rotor_map

    figure = Figure(figsize=(7.5, 5.5), layout="constrained")
    plot_rotor_map(ds, figure.subplots())
    figure.savefig(path, dpi=130)


def blade_loads(rotor, theta_axis: bool = False) -> str:
    """The header's words for the blades' loads: in vacuo, or the hingeless blades' pitch and
    air; with ``theta_axis`` (a map over ``blade_theta``) the pitch is each grid point's."""
    from hingeless.model.rotor import ElasticBlade

    if not isinstance(rotor.blade, ElasticBlade):
        return "in vacuo"
    lock = rotor.blade.case.blade.lock_number
    pitch = ("at each point's theta (the blade_theta axis)" if theta_axis
             else f"at theta {rotor.blade.theta:g} rad")
    return (f"hingeless blades {pitch}, "
            + ("in vacuo" if lock == 0.0 else "in air" if rotor.blade.hub_air
               else "in air, the hub's velocity left out of the air loads (hub_air off)"))


def on_support(rotor) -> str:
    """The header's first words: the case's name, its blades and its support (isotropic or
    not, and the blades whose lag damper is inoperative)."""
    dampers = rotor.inoperative_dampers
    inoperative = (f", lag damper inoperative on blade{'s' if len(dampers) > 1 else ''} "
                   f"{', '.join(map(str, dampers))}" if dampers else "")
    return (f"{rotor.name}: {rotor.blades} blades on a support "
            f"({'isotropic' if rotor.support.isotropic else 'anisotropic'}{inoperative})")


def _print_text(rotor, ds, axes, speeds, records, out, plot) -> None:
    over = " × ".join(f"{a.name} ({len(a)})" for a in axes)
    real_units, speed = ds.attrs["real_units"], ds.attrs["speed_units"]
    if speeds is None:
        where = (f"each point at its {speed}" if "rpm" in ds.dims
                 else speed_span([rotor.rpm], speed))
    else:
        where = speed_span(speeds, speed) + (f" ({len(speeds)} speeds)"
                                             if len(speeds) > 1 else "")
    _out(f"{on_support(rotor)}; stability map over {over}, {where}; "
         f"{blade_loads(rotor, 'blade_theta' in ds.dims)}")
    if out is not None:
        _out(f"wrote {out}")
    _out()
    rows = []
    for record in records[:MAX_ROWS]:
        cells = [_g(v) for v in record["grid"].values()]
        if record["failed"]:
            rows.append(cells + ["", "", "", "failed: " + record["message"][:50]])
            continue
        band = ""
        if record["band_count"] and record["start_rpm"] == record["stop_rpm"]:
            band = f"at {record['start_rpm']:.2f}"
        elif record["band_count"]:
            band = f"{record['start_rpm']:.2f}-{record['stop_rpm']:.2f}"
            if record["band_count"] > 1:
                band += f" (+{record['band_count'] - 1})"
        rows.append(cells + [f"{record['max_real']:+.6f}", f"{record['peak_rpm']:.2f}",
                             record["name"] or "",
                             "unstable " + band if record["unstable"] else
                             "neutral (below τ)" if record["slow_growth"] else "stable"])
    headers = [a.name for a in axes] + [f"max real [{real_units}]", f"peak [{speed}]", "name",
                                        f"stability [band {speed}]"]
    for line in _table(headers, rows, "r" * (len(axes) + 2) + "ll", indent="  "):
        _out(line)
    if len(records) > MAX_ROWS:
        where_all = f" (all in {out})" if out is not None else ""
        _out(f"  ... {len(records) - MAX_ROWS} more grid points{where_all}")
    _out()
    unstable = sum(r["unstable"] for r in records)
    _out(f"{unstable} of {len(records)} grid points unstable")
    slow = sum(r["slow_growth"] for r in records)
    if slow:
        threshold = json.loads(ds.attrs["growth_threshold"])
        shown = ", ".join(f"{t:g} Ω ({m})" for m, t in sorted(threshold.items()))
        _out(f"{slow} grid point{'s' if slow != 1 else ''} grow more slowly than the growth"
             f" threshold τ = {shown}, the elastic blade's model floor: counted neutral,"
             " not stable (docs/theory.md §18.6)")
    if plot is not None:
        _out(f"wrote {plot}")
