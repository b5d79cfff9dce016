"""The stability map of a rotor on its support (ground resonance): the classical boundary
map, e.g. lag damping against landing-gear damping.

:func:`plot_rotor_map` draws the Dataset of :func:`hingeless.studies.rotor_map.rotor_map`:
over two axes the filled contour of the largest real part over the rpm range [1/s], on a
diverging scale centred at zero (stable blue, unstable red), with the zero contour, the
stability boundary, drawn; over one axis the largest real part against it, the unstable
stretches shaded.
"""

from __future__ import annotations

import json
import textwrap

import numpy as np

from ..errors import ParameterError

__all__ = ["plot_rotor_map", "speed_span"]


def speed_span(speeds, speed: str = "rpm") -> str:
    """The speeds of a map in words: ``"at 380 rpm"``, ``"over 300 to 400 rpm"``, or for a
    nondimensional case (``speed`` its ``speed_units``, Ω/Ω₀) ``"at Ω/Ω₀ = 1"``,
    ``"over Ω/Ω₀ = 0.8 to 1.2"`` (the first and the last of ``speeds``, one or more)."""
    if len(speeds) == 1:
        return f"at {speeds[0]:g} rpm" if speed == "rpm" else f"at {speed} = {speeds[0]:g}"
    span = f"{speeds[0]:g} to {speeds[-1]:g}"
    return f"over {span} rpm" if speed == "rpm" else f"over {speed} = {span}"


def _label(ds, name: str) -> str:
    unit = ds[name].attrs.get("units", "")
    return f"{name} [{unit}]" if unit else name


def _shade(ax, x, flagged, *, label: str, **style) -> None:
    """Shade each flagged point of a one-axis map over its own stretch of the axis (half
    way to its neighbours; a run of flagged points as one span), so that a point alone is
    shaded too; one legend entry."""
    flagged = np.asarray(flagged, dtype=bool)
    if not flagged.any():
        return
    x = np.asarray(x, dtype=float)
    middles = (x[1:] + x[:-1]) / 2.0
    low = np.concatenate(([x[0]], middles))
    high = np.concatenate((middles, [x[-1]]))
    runs = np.flatnonzero(np.diff(np.concatenate(([0], flagged.astype(int), [0]))))
    for start, stop in zip(runs[::2], runs[1::2]):
        ax.axvspan(low[start], high[stop - 1], lw=0, label=label, **style)
        label = None


def plot_rotor_map(ds, ax=None, *, levels: int = 21) -> dict:
    """Draw a rotor stability map.

    Parameters
    ----------
    ds : xarray.Dataset
        A rotor map (``kind`` ``"rotor_map"``) of one or two axes (of more than one value;
        an axis of one value is that value).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure otherwise.
    levels : int
        Filled-contour levels (two axes) [-].

    Returns
    -------
    dict
        ``"ax"``; ``"boundary"``: the zero contour's matplotlib object (two axes, None if
        the map does not cross zero); ``"filled"``: the filled contour (two axes);
        ``"colorbar"``; ``"unstable"``: how many grid points are unstable;
        ``"slow_growth"``: how many grow more slowly than τ (counted neutral; shaded over
        one axis).

    Raises
    ------
    hingeless.errors.ParameterError
        If ``ds`` is not a rotor map of one or two axes.
    """
    if ds.attrs.get("kind") != "rotor_map":
        raise ParameterError("plot_rotor_map needs a rotor map (hingeless rotor --grid), got"
                             f" kind {ds.attrs.get('kind')!r}")
    dims = [d for d in ds["max_real"].dims if ds.sizes[d] > 1] or list(ds["max_real"].dims[:1])
    ds = ds.isel({d: 0 for d in ds["max_real"].dims if d not in dims})  # single values
    if len(dims) not in (1, 2):
        raise ParameterError(f"plot_rotor_map draws one or two axes; this map has "
                             f"{len(dims)} ({', '.join(dims)})")
    if ax is None:
        from matplotlib.figure import Figure

        ax = Figure(figsize=(7.5, 5.5), layout="constrained").subplots()
    from matplotlib.colors import TwoSlopeNorm

    real = np.asarray(ds["max_real"].values, dtype=float)
    finite = real[np.isfinite(real)]
    span = float(np.max(np.abs(finite))) if finite.size else 1.0
    span = span or 1.0
    low = float(finite.min()) if finite.size else -span
    high = float(finite.max()) if finite.size else span
    norm = TwoSlopeNorm(vcenter=0.0, vmin=min(low, -1e-3 * span), vmax=max(high, 1e-3 * span))
    speeds = json.loads(ds.attrs.get("rpm_range", "null"))
    speed = ds.attrs.get("speed_units", "rpm")  # a nondimensional case: Ω/Ω₀
    real_label = f"largest real part [{ds.attrs.get('real_units', '1/s')}]"
    where = speed_span(speeds, speed) if speeds else f"at each {speed}"
    title = ds.attrs.get("title", "rotor map").replace("hingeless rotor stability map of "
                                                       "case ", "")
    out = {"ax": ax, "boundary": None, "filled": None, "colorbar": None,
           "unstable": int(np.count_nonzero(ds["unstable"].values)),
           "slow_growth": int(np.count_nonzero(ds["slow_growth"].values))
           if "slow_growth" in ds else 0}
    if len(dims) == 2:
        y_name, x_name = dims
        x = ds[x_name].values
        y = ds[y_name].values
        half = max(levels // 2, 2)  # zero is a level: the colours change at the boundary
        edges = np.concatenate([np.linspace(norm.vmin, 0.0, half),
                                np.linspace(0.0, norm.vmax, half)[1:]])
        filled = ax.contourf(x, y, real, levels=edges, cmap="RdBu_r", norm=norm)
        out["filled"] = filled
        out["colorbar"] = ax.figure.colorbar(filled, ax=ax,
                                             label=real_label)
        if finite.size and low < 0.0 < high:
            out["boundary"] = ax.contour(x, y, real, levels=[0.0], colors="k",
                                         linewidths=2.0)
            ax.plot([], [], "k-", lw=2.0, label="stability boundary (real part 0)")
            ax.legend(loc="upper right", fontsize="small")
        slow = ds.get("slow_growth")  # growing below τ, counted neutral (an older file: none)
        if slow is not None and bool(slow.values.any()):
            ax.contourf(x, y, np.asarray(slow.values, dtype=float), levels=[0.5, 1.5],
                        colors="none", hatches=["..."])
            ax.fill_between([], [], [], facecolor="none", hatch="...",
                            label="grows below τ (counted neutral)")
            ax.legend(loc="upper right", fontsize="small")
        ax.set_xlabel(_label(ds, x_name))
        ax.set_ylabel(_label(ds, y_name))
    else:
        (x_name,) = dims
        x = ds[x_name].values
        ax.plot(x, real, "-o", ms=3, color="k", lw=1.4)
        ax.axhline(0.0, color="k", lw=0.8)
        _shade(ax, x, ds["unstable"].values, color="tab:red", alpha=0.15, label="unstable")
        slow = ds.get("slow_growth")  # growing below τ, counted neutral (an older file: none)
        if slow is not None:
            _shade(ax, x, slow.values, color="tab:orange", alpha=0.12,
                   label="grows below τ (counted neutral)")
        if ax.get_legend_handles_labels()[1]:  # what the shading means, where there is some
            ax.legend(loc="best", fontsize="small")
        ax.set_xlabel(_label(ds, x_name))
        ax.set_ylabel(real_label)
        ax.grid(True, alpha=0.3)
    ax.set_title("\n".join(textwrap.wrap(f"{title}: largest real part {where}", 72)))
    return out
