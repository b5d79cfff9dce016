"""Plots of sweeps: stability maps, boundary curves and tracked branches (matplotlib).

Every function takes the Dataset of :func:`hingeless.studies.sweeps.sweep` and an optional
``ax=`` (a new figure otherwise), draws on it and returns what it drew, so the caller can
restyle it or save the figure as PNG, SVG or PDF.

* :func:`critical_map`: θ_crit over a plane of two grid axes, coloured, with the regions
  of each unstable mode outlined and named;
* :func:`boundary_curves`: θ_crit against one grid axis, one curve per value of another
  (e.g. ``lambda_lag`` for several R̄ or precone values), marked by the unstable mode;
* :func:`classical_plot`: θ_crit against the rotating lag frequency, the classical
  presentation of flap-lag stability boundaries;
* :func:`stability_map`: the least-stable decay rate of an eigenvalue sweep over a grid
  axis and θ, with the boundary Re s = 0;
* :func:`branch_plot`: tracked branches (frequency, decay rate or damping ratio) against
  θ or a grid axis, with the low-confidence tracking steps marked.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from .common import outside_legend

__all__ = ["critical_map", "boundary_curves", "classical_plot", "stability_map",
           "branch_plot", "blank_cells_note", "MODE_MARKERS", "START_MARKER"]

MODE_MARKERS = {"flap": "o", "lag": "s", "torsion": "^"}
"""Marker of each unstable-mode label."""

START_MARKER = "v"
"""Marker of a grid point that is already unstable at the start of the search range."""


def _starts_unstable(ds):
    """Boolean array: the point is unstable at the start of the range (θ_crit = start)."""
    if "starts_unstable" in ds:
        return ds.starts_unstable.values.astype(bool)
    return ds.unstable_at_start.values > 0 if "unstable_at_start" in ds else \
        np.zeros(ds.theta_crit.shape, dtype=bool)


_MODE_COLORS = {"flap": "tab:blue", "lag": "tab:red", "torsion": "tab:green"}


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(layout="constrained")  # room for a legend beside the axes
    return ax


def _need(ds, kind):
    if ds.attrs.get("kind") != kind:
        raise ParameterError(f"this plot needs a {kind!r} sweep (hingeless sweep"
                             f"{' --critical' if kind == 'critical' else ''}), got"
                             f" {ds.attrs.get('kind')!r}")


def _grid_dims(ds):
    return [d for d in ds.theta_crit.dims] if "theta_crit" in ds else \
        [d for d in ds.frequency.dims if d not in ("theta", "mode")]


_SYMBOLS = {
    "lambda_flap": "Λ1", "lambda_lag": "Λ2", "kappa": "κ", "precone": "β_pc",
    "coupling": "R̄", "lock_number": "γ", "solidity": "σ", "chord": "c/R",
    "lift_slope": "a", "drag_coefficient": "c_d0", "gyration_radius": "k_m/R",
    "trapeze_ratio": "(k_A/k_m)²", "gyration_ratio": "k_m1/k_m2",
    "flap_frequency": "ω_β", "lag_frequency": "ω_ζ", "modes": "N",
}
"""The symbols of the parameters (as in the README), for axis labels."""


def _axis_label(ds, name):
    if name == "theta":
        return "collective pitch θ [rad]"
    if name in ds.coords:
        attrs = ds[name].attrs
        unit = attrs.get("units", "")
        text = attrs.get("long_name", name)
        symbol = _SYMBOLS.get(name)
        head = f"{symbol}, {text}" if symbol else text
        return head + (f" [{unit}]" if unit and unit != "1" else "")
    return _SYMBOLS.get(name, name)


def _theta_crit(ds, degrees):
    values = ds.theta_crit
    return (np.degrees(values), "θ_crit [deg]") if degrees else (values, "θ_crit [rad]")


def critical_map(ds, x=None, y=None, *, ax=None, degrees=False, cmap="viridis",
                 markers=None):
    """θ_crit over a plane of two grid axes, with the unstable mode named.

    Parameters
    ----------
    ds : xarray.Dataset
        A critical sweep with (at least) two grid axes; other axes must have one value.
    x, y : str, optional
        Grid axes on the horizontal and vertical axes; default the first two.
    ax : matplotlib.axes.Axes, optional
    degrees : bool
        θ_crit in degrees instead of rad.
    cmap : str
        Colormap of θ_crit.
    markers : bool, optional
        Mark every grid point with the marker of its unstable mode (:data:`MODE_MARKERS`;
        ``x`` where no root crosses in the range); points already unstable at the start
        of the range (θ_crit = start) get a red :data:`START_MARKER` on top. Default: when
        the grid has at most 900 points; otherwise the regions of each mode are outlined
        and named, and the points unstable at the start are still marked. Failed points
        get a red ``X`` either way.

    Returns
    -------
    dict
        ``"mesh"`` (QuadMesh), ``"colorbar"``, ``"markers"`` (a Line2D per mode, and for
        the points without a crossing), ``"boundaries"`` (ContourSet between mode regions,
        or None), ``"labels"`` (the region names drawn, Text) and ``"note"`` (the caption
        under the x label, :func:`blank_cells_note`: a blank cell is stable over the whole
        θ range searched; a failed point is blank too, with a red ``X``).
    """
    _need(ds, "critical")
    dims = _grid_dims(ds)
    if len(dims) < 2 and (x is None or y is None):
        raise ParameterError("critical_map needs two grid axes; use boundary_curves for one")
    x = x or dims[0]
    y = y or next(d for d in dims if d != x)
    sub = _squeeze_to(ds, [y, x])
    ax = _axes(ax)
    values, label = _theta_crit(sub, degrees)
    xv, yv = sub[x].values, sub[y].values
    grid = values.transpose(y, x).values
    mesh = ax.pcolormesh(xv, yv, grid, shading="nearest", cmap=cmap)
    colorbar = ax.figure.colorbar(mesh, ax=ax, label=label)
    names = sub.label.transpose(y, x).values
    failed = sub.failed.transpose(y, x).values
    at_start = _starts_unstable(sub.transpose(y, x))
    present = [m for m in ("lag", "flap", "torsion") if (names == m).any()]
    if markers is None:
        markers = names.size <= 900
    drawn, boundaries, texts = [], None, []
    gx, gy = np.meshgrid(xv, yv)
    if markers:
        for mode in present:
            pick = names == mode
            (line,) = ax.plot(gx[pick], gy[pick], MODE_MARKERS[mode], linestyle="none",
                              markerfacecolor="white", markeredgecolor="black",
                              label=f"{mode} unstable")
            drawn.append(line)
        none = ~np.isfinite(grid) & ~failed
        if none.any():
            (line,) = ax.plot(gx[none], gy[none], "x", color="0.4", linestyle="none",
                              label="no crossing in the range")
            drawn.append(line)
        if drawn:
            ax.legend(fontsize=7, loc="best", framealpha=0.6)
    else:
        codes = np.full(names.shape, np.nan)
        for k, mode in enumerate(present):
            codes[names == mode] = k
        if len(present) > 1 and len(xv) > 1 and len(yv) > 1:
            boundaries = ax.contour(xv, yv, codes, levels=np.arange(len(present) - 1) + 0.5,
                                    colors="white", linewidths=1.5)
        for k, mode in enumerate(present):
            rows, cols = np.nonzero(codes == k)
            texts.append(ax.text(np.median(xv[cols]), np.median(yv[rows]), f"{mode} unstable",
                                 ha="center", va="center", color="white", fontsize=9,
                                 bbox={"facecolor": "black", "alpha": 0.35, "linewidth": 0}))
    if failed.any():  # marked in both styles: a failed point is blank too, but not stable
        (line,) = ax.plot(gx[failed], gy[failed], "X", color="red", linestyle="none",
                          label="failed")
        drawn.append(line)
    if at_start.any():
        (line,) = ax.plot(gx[at_start], gy[at_start], START_MARKER, color="red",
                          linestyle="none", markersize=5,
                          label="unstable at the start of the range")
        drawn.append(line)
    if failed.any() or at_start.any():
        ax.legend(fontsize=7, loc="best", framealpha=0.6)
    ax.set_xlabel(_axis_label(sub, x))
    ax.set_ylabel(_axis_label(sub, y))
    ax.set_title("critical pitch θ_crit and the mode that becomes unstable", fontsize=9)
    # The caption, under the x label (off the data): what a blank cell means.
    caption = blank_cells_note(sub)
    note = None if not caption else ax.annotate(
        caption, xy=(0.5, 0.0), xycoords=ax.xaxis.label, xytext=(0.0, -4.0),
        textcoords="offset points", ha="center", va="top", fontsize=7, color="0.25")
    return {"mesh": mesh, "colorbar": colorbar, "markers": drawn, "boundaries": boundaries,
            "labels": texts, "note": note}


def blank_cells_note(ds) -> str:
    """The caption of :func:`critical_map`: what its blank cells (and red X) mean.

    Parameters
    ----------
    ds : xarray.Dataset
        A critical sweep (its ``theta_range``, ``band`` and ``min_growth`` attributes).

    Returns
    -------
    str
        E.g. ``"blank: stable over the whole range searched, θ = 0–0.6 rad (no crossing up
        to 0.6 rad)"``, with a second line ``"red X: failed (did not converge; blank, but
        not known to be stable)"`` when a point failed; ``""`` when no cell is blank.
    """
    failed = ds.failed.values.astype(bool) if "failed" in ds else np.zeros(
        ds.theta_crit.shape, dtype=bool)
    stable = ~np.isfinite(ds.theta_crit.values) & ~failed
    parts = []
    if stable.any():
        start, stop = (float(v) for v in ds.attrs.get("theta_range", (math.nan, math.nan)))
        band = ds.attrs.get("band", "all")
        growth = float(ds.attrs.get("min_growth", 0.0))
        counted = []
        if band not in ("all", None, ""):
            counted.append(f"frequency band {band} per rev")
        if growth > 0:
            counted.append(f"Re s > {growth:g} per rev")
        what = "stable" if not counted else (
            f"stable in the roots counted ({', '.join(counted)})")
        parts.append(f"blank: {what} over the whole range searched, θ = {start:g}–{stop:g}"
                     f" rad (no crossing up to {stop:g} rad)")
    if failed.any():
        parts.append("red X: failed (did not converge; blank, but not known to be stable)")
    return "\n".join(parts)


def _squeeze_to(ds, keep):
    """The dataset with every grid axis but ``keep`` reduced to its single value."""
    for dim in _grid_dims(ds):
        if dim in keep:
            continue
        if ds.sizes[dim] != 1:
            raise ParameterError(f"{dim} has {ds.sizes[dim]} values: select one first, e.g."
                                 f" ds.sel({dim}=...)")
        ds = ds.isel({dim: 0})
    return ds


def boundary_curves(ds, x=None, by=None, *, ax=None, degrees=False, against=None):
    """θ_crit against one grid axis, one curve for each value of another.

    Parameters
    ----------
    ds : xarray.Dataset
        A critical sweep.
    x : str, optional
        The grid axis on the horizontal axis; default the first.
    by : str, optional
        A grid axis with one curve per value; default the other grid axis, if any.
    ax : matplotlib.axes.Axes, optional
    degrees : bool
        θ_crit in degrees.
    against : str, optional
        A variable of ``ds`` to plot against instead of the grid axis ``x`` (e.g.
        ``"rotating_lag_frequency"``); the curves still run along ``x``.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per curve, then one marker series per (curve, unstable mode), and per
        curve with points already unstable at the start of the range (θ_crit = start), a
        red :data:`START_MARKER` series labelled so.
    """
    _need(ds, "critical")
    dims = _grid_dims(ds)
    x = x or dims[0]
    if by is None:
        others = [d for d in dims if d != x]
        by = others[0] if others else None
    sub = _squeeze_to(ds, [x] + ([by] if by else []))
    ax = _axes(ax)
    drawn = []
    groups = [(None, sub)] if by is None else [(v, sub.sel({by: v})) for v in sub[by].values]
    seen = set()
    for value, part in groups:
        theta, label = _theta_crit(part, degrees)
        abscissa = part[against].values if against else part[x].values
        name = None if by is None else f"{by} = {_fmt(value)}"
        (line,) = ax.plot(abscissa, theta.values, "-", label=name)
        drawn.append(line)
        for mode, marker in MODE_MARKERS.items():
            pick = part.label.values == mode
            if not pick.any():
                continue
            (points,) = ax.plot(abscissa[pick], theta.values[pick], marker, linestyle="none",
                                color=line.get_color(), markerfacecolor="none",
                                label=f"{mode} unstable" if mode not in seen else None)
            seen.add(mode)
            drawn.append(points)
        start = _starts_unstable(part)
        if start.any():
            (points,) = ax.plot(abscissa[start], theta.values[start], START_MARKER,
                                linestyle="none", color="red",
                                label="unstable at start" if "start" not in seen else None)
            seen.add("start")
            drawn.append(points)
    ax.set_xlabel(_axis_label(sub, against) if against else _axis_label(sub, x))
    ax.set_ylabel(label)
    ax.set_title("stability boundary (unstable above each curve)", fontsize=9)
    outside_legend(ax, fontsize=8)
    return drawn


def classical_plot(ds, by=None, *, ax=None, degrees=False):
    """θ_crit against the rotating lag frequency, one curve per value of ``by``.

    The lag frequency is that of the blade in vacuo at θ = 0 (the
    ``rotating_lag_frequency`` variable of a critical sweep), so a sweep over
    ``lambda_lag`` (or the rigid blade's ``lag_frequency``) gives the classical flap-lag
    boundary plot.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    _need(ds, "critical")
    dims = _grid_dims(ds)
    along = next((d for d in ("lambda_lag", "lag_frequency") if d in dims), dims[0])
    if by is None:
        others = [d for d in dims if d != along]
        by = others[0] if others else None
    drawn = boundary_curves(ds, along, by, ax=ax, degrees=degrees,
                            against="rotating_lag_frequency")
    ax = drawn[0].axes
    ax.set_xlabel("rotating lag frequency ω_ζ [per rev] (in vacuo, θ = 0)")
    return drawn


def stability_map(ds, x=None, *, ax=None, cmap="RdBu_r"):
    """The least-stable root's real part over a grid axis and θ, with the boundary Re s = 0.

    Parameters
    ----------
    ds : xarray.Dataset
        An eigenvalue sweep with one grid axis of several values (others of one value).
    x : str, optional
        The grid axis; default the first.
    ax : matplotlib.axes.Axes, optional
    cmap : str
        Diverging colormap, centred on 0.

    Returns
    -------
    dict
        ``"mesh"``, ``"colorbar"`` and ``"boundary"`` (ContourSet at Re s = 0, or None).
    """
    _need(ds, "eigenvalues")
    dims = _grid_dims(ds)
    if not dims:
        raise ParameterError("stability_map needs a grid axis; use branch_plot for θ alone")
    x = x or dims[0]
    sub = _squeeze_to(ds, [x])
    real = sub["real"].where(np.isfinite(sub["real"]))
    least = real.fillna(-np.inf).max("mode").where(sub.converged)
    ax = _axes(ax)
    values = least.transpose("theta", x).values
    limit = np.nanmax(np.abs(values)) if np.isfinite(values).any() else 1.0
    mesh = ax.pcolormesh(sub[x].values, sub.theta.values, values, shading="nearest",
                         cmap=cmap, vmin=-limit, vmax=limit)
    colorbar = ax.figure.colorbar(mesh, ax=ax, label="largest real part Re s [per rev]")
    boundary = None
    if sub.sizes[x] > 1 and sub.sizes["theta"] > 1 and np.nanmin(values) < 0 < np.nanmax(values):
        boundary = ax.contour(sub[x].values, sub.theta.values, values, levels=[0.0],
                              colors="black", linewidths=1.5)
    ax.set_xlabel(_axis_label(sub, x))
    ax.set_ylabel(_axis_label(sub, "theta"))
    ax.set_title("least-stable root (positive: unstable)", fontsize=9)
    return {"mesh": mesh, "colorbar": colorbar, "boundary": boundary}


def branch_plot(ds, x="theta", quantity="frequency", *, modes=None, ax=None,
                flag_low=True, max_frequency=4.0):
    """Tracked branches of an eigenvalue sweep against θ or a grid axis.

    Parameters
    ----------
    ds : xarray.Dataset
        An eigenvalue sweep; every dimension but ``x`` and ``mode`` must have one value
        (select it first).
    x : str
        ``"theta"`` or a grid axis.
    quantity : {"frequency", "real", "damping_ratio"}
    modes : sequence of int or str, optional
        Branches to draw (indices or ``name`` values); default those that come at or
        below ``max_frequency``.
    ax : matplotlib.axes.Axes, optional
    flag_low : bool
        Mark the low-confidence tracking steps with a black cross.
    max_frequency : float or None
        Without ``modes``, draw the branches whose frequency is at or below this somewhere
        [per rev], and limit a frequency plot to it; None draws every branch (at N = 6 the
        lag branches reach ~95/rev and would flatten the interesting ones).

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per branch (named by ``name``), then the markers of low-confidence
        steps if any.
    """
    _need(ds, "eigenvalues")
    if quantity not in ("frequency", "real", "damping_ratio"):
        raise ParameterError(f"quantity must be 'frequency', 'real' or"
                             f" 'damping_ratio', got {quantity!r}")
    sub = ds
    for dim in [d for d in ds.frequency.dims if d not in (x, "mode")]:
        if ds.sizes[dim] != 1:
            raise ParameterError(f"{dim} has {ds.sizes[dim]} values: select one first, e.g."
                                 f" ds.sel({dim}=...)")
        sub = sub.isel({dim: 0})
    names = list(sub["name"].values)
    if modes is None:
        lowest = sub.frequency.min(dim=x, skipna=True).values
        chosen = [j for j in range(sub.sizes["mode"])
                  if max_frequency is None or (np.isfinite(lowest[j])
                                               and lowest[j] <= max_frequency)]
    else:
        chosen = [names.index(m) if isinstance(m, str) else int(m) for m in modes]
    ax = _axes(ax)
    drawn = []
    abscissa = sub[x].values
    for j in chosen:
        series = sub[quantity].isel(mode=j).transpose(x).values
        (line,) = ax.plot(abscissa, series, "-", label=str(names[j]))
        drawn.append(line)
    if flag_low:
        low = sub.low_confidence.isel(mode=chosen).transpose(x, "mode").values
        if low.any():
            values = sub[quantity].isel(mode=chosen).transpose(x, "mode").values
            xs = np.broadcast_to(abscissa[:, None], low.shape)
            (marks,) = ax.plot(xs[low], values[low], "x", color="black",
                               label="low tracking confidence")
            drawn.append(marks)
    units = {"frequency": "[per rev]", "real": "[per rev]", "damping_ratio": "[-]"}
    ax.set_xlabel(_axis_label(sub, x))
    words = {"frequency": "frequency ω", "real": "real part σ",
             "damping_ratio": "damping ratio ζ"}
    ax.set_ylabel(f"{words[quantity]} {units[quantity]}")
    if quantity == "frequency" and max_frequency is not None and modes is None:
        ax.set_ylim(0.0, max_frequency)
    outside_legend(ax, fontsize=7)
    return drawn


def _fmt(value):
    if isinstance(value, (float, np.floating)):
        return f"{float(value):g}" if math.isfinite(value) else str(value)
    return str(value)
