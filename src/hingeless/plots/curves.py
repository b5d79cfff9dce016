"""Figures of equilibria, eigenvalues, time responses and critical pitches (matplotlib).

Every function takes the axes to draw on (``ax=`` or ``axes=``; new ones on a new
:class:`matplotlib.figure.Figure` when omitted) and returns what it drew, so figures can
be composed and restyled. The functions never use :mod:`matplotlib.pyplot` (no global
state, no display): save a figure with ``line.figure.savefig(path)``. Keyword arguments
such as ``linestyle`` or ``color`` go to the drawn lines, and ``label`` prefixes the
legend entries, so the same function can overlay two aerodynamic models on one axes.

Conventions (docs/theory.md §1): θ in rad, eigenvalue s = σ + iω per rev, σ > 0 unstable,
tip w up and v toward the leading edge [R], φ nose up [rad].
"""

from __future__ import annotations

from typing import Iterable, Mapping, Sequence

import numpy as np

from .branches import DEFAULT_MAX_FREQUENCY, follow_roots
from .common import _equilibrium_of, _new_axes, _prefixed, outside_legend

__all__ = ["plot_equilibrium", "plot_frequency_damping", "plot_root_locus",
           "plot_time_history", "plot_convergence", "plot_critical_pitch"]

_QUANTITIES = {  # output name (README "Outputs") -> Equilibrium attribute, axis text
    "tip_flap": ("tip_flap", "tip flap w [R]"),
    "tip_lag": ("tip_lag", "tip lag v [R]"),
    "tip_twist": ("tip_twist", "tip twist φ [rad]"),
    "induced_inflow": ("inflow", "inflow λ [ΩR]"),
}


# --------------------------------------------------------------------------- figures


def plot_equilibrium(results: Sequence, ax=None, *,
                     quantities: Iterable[str] = ("tip_flap", "tip_lag", "tip_twist",
                                                  "induced_inflow"),
                     label: str | None = None, **style) -> list:
    """Steady tip deflections and inflow against the collective pitch.

    Parameters
    ----------
    results : sequence of Equilibrium or Stability
        In order of pitch.
    ax : matplotlib Axes, optional
    quantities : iterable of {'tip_flap', 'tip_lag', 'tip_twist', 'induced_inflow'}
        Tip flap w, tip lag v [R], tip twist φ [rad] and inflow λ [ΩR].
    label : str, optional
        Prefix of the legend entries (e.g. the aerodynamic model).
    **style
        Passed to :meth:`Axes.plot`.

    Returns
    -------
    list of Line2D
        One per quantity, in the order given.
    """
    if ax is None:
        ax = _new_axes()[0]
    states = [_equilibrium_of(r) for r in results]
    theta = np.array([s.theta for s in states])
    lines = []
    for key in quantities:
        if key not in _QUANTITIES:
            raise ValueError(f"quantity must be one of {', '.join(_QUANTITIES)}, got {key!r}")
        attribute, text = _QUANTITIES[key]
        values = np.array([getattr(s, attribute) for s in states])
        (line,) = ax.plot(theta, values, label=_prefixed(label, text), **style)
        lines.append(line)
    ax.axhline(0.0, color="0.7", linewidth=0.6, zorder=0)
    ax.set_xlabel("collective pitch θ [rad]")
    ax.set_ylabel("tip deflection, inflow [R, rad, ΩR]")
    ax.legend(fontsize="small")
    return lines


def plot_frequency_damping(results: Sequence, axes=None, *,
                           max_frequency: float | None = DEFAULT_MAX_FREQUENCY,
                           label: str | None = None, **style) -> dict:
    """Frequency and real part of each eigenvalue branch against the collective pitch.

    Parameters
    ----------
    results : sequence of Stability
        In order of pitch (fine enough to follow the branches).
    axes : pair of matplotlib Axes, optional
        Frequency on the first, real part σ on the second.
    max_frequency : float or None
        Draw the branches that start at or below this frequency [per rev].
    label : str, optional
        Prefix of the legend entries.
    **style
        Passed to :meth:`Axes.plot` (a ``color`` overrides the per-branch colours).

    Returns
    -------
    dict
        ``"frequency"`` and ``"damping"``: lists of Line2D, one per branch;
        ``"branches"``: the :class:`Branch` objects drawn.
    """
    if axes is None:
        axes = _new_axes(2)
    top, bottom = axes[0], axes[1]
    branches = follow_roots(results, max_frequency)
    freq_lines, damp_lines = [], []
    for k, branch in enumerate(branches):
        line_style = {"color": f"C{k % 10}", **style}
        text = _prefixed(label, branch.name)
        (f_line,) = top.plot(branch.theta, branch.frequency, label=text, **line_style)
        (d_line,) = bottom.plot(branch.theta, branch.real, label=text, **line_style)
        freq_lines.append(f_line)
        damp_lines.append(d_line)
    top.set_ylabel("frequency ω [/rev]")
    bottom.axhline(0.0, color="0.4", linewidth=0.8, zorder=0)
    bottom.set_ylabel("real part σ [/rev]\n(> 0 unstable)")
    bottom.set_xlabel("collective pitch θ [rad]")
    outside_legend(top)
    return {"frequency": freq_lines, "damping": damp_lines, "branches": branches}


def plot_root_locus(results: Sequence, ax=None, *,
                    max_frequency: float | None = DEFAULT_MAX_FREQUENCY,
                    label: str | None = None, **style) -> list:
    """Eigenvalue branches in the complex plane as the collective pitch varies.

    Each branch starts with a circle (first pitch) and ends with a triangle (last pitch).

    Parameters
    ----------
    results : sequence of Stability
        In order of pitch.
    ax : matplotlib Axes, optional
    max_frequency : float or None
        Draw the branches that start at or below this frequency [per rev].
    label : str, optional
        Prefix of the legend entries.
    **style
        Passed to :meth:`Axes.plot`.

    Returns
    -------
    list of Line2D
        One per branch (the markers are extra artists on the same axes).
    """
    if ax is None:
        ax = _new_axes(1, figsize=(6.4, 4.8))[0]
    branches = follow_roots(results, max_frequency)
    lines = []
    for k, branch in enumerate(branches):
        line_style = {"color": f"C{k % 10}", **style}
        (line,) = ax.plot(branch.real, branch.frequency, label=_prefixed(label, branch.name),
                          **line_style)
        color = line.get_color()
        ax.plot(branch.real[:1], branch.frequency[:1], "o", color=color, markersize=4,
                fillstyle="none")
        ax.plot(branch.real[-1:], branch.frequency[-1:], "^", color=color, markersize=5)
        lines.append(line)
    ax.axvline(0.0, color="0.4", linewidth=0.8, zorder=0)
    if results:
        first, last = results[0].theta, results[-1].theta
        ax.set_title(f"root locus, θ = {first:g} (○) to {last:g} rad (△)", fontsize="medium")
    ax.set_xlabel("real part σ [/rev] (> 0 unstable)")
    ax.set_ylabel("frequency ω [/rev]")
    outside_legend(ax)
    return lines


def plot_time_history(response, axes=None, *, deviation: bool = False,
                      label: str | None = None, **style) -> list:
    """Tip flap, lag and twist of a time response (and the inflow λ when it responds)
    against the revolutions.

    Parameters
    ----------
    response : Response
    axes : three (or four) matplotlib Axes, optional
        For w, v and φ (and λ [ΩR]: a fourth panel by default when the response has
        ``inflow_history``).
    deviation : bool
        Plot the deviation from the equilibrium instead of the total deflection.
    label : str, optional
        Legend entry.
    **style
        Passed to :meth:`Axes.plot`.

    Returns
    -------
    list of Line2D
        w, v, φ (and λ).
    """
    inflow = getattr(response, "inflow_history", None)
    if axes is None:
        axes = _new_axes(3 if inflow is None else 4)
    histories = response.tip_deviation() if deviation else response.tip()
    prefix = "Δ" if deviation else ""
    names = (("w", f"{prefix}tip w [R]"), ("v", f"{prefix}tip v [R]"),
             ("phi", f"{prefix}tip φ [rad]"))
    equilibrium = dict(response.equilibrium.tip())
    if inflow is not None and len(axes) > 3:
        histories = dict(histories)
        histories["inflow"] = inflow - response.inflow if deviation else inflow
        equilibrium["inflow"] = response.inflow
        names = names + (("inflow", f"{prefix}inflow λ [ΩR]"),)
    lines = []
    for ax, (key, text) in zip(axes, names):
        (line,) = ax.plot(response.revolutions, histories[key], label=label, **style)
        lines.append(line)
        ax.set_ylabel(text)
        if not deviation:
            ax.axhline(equilibrium[key], color="0.6", linewidth=0.6,
                       linestyle=":", zorder=0)
        if response.reached_bound:
            ax.axvline(response.revolutions[-1], color="0.3", linewidth=0.8, linestyle="--")
    axes[-1].set_xlabel("revolutions ψ/2π")
    if label:
        axes[0].legend(fontsize="small")
    return lines


def plot_critical_pitch(values, ax=None, *, xlabel: str = "parameter",
                        label: str | None = None, reference: float | None = None,
                        none_value: float | None = None, **style):
    """Critical pitch against a parameter; points with no instability are marked apart.

    Parameters
    ----------
    values : mapping or sequence of pairs
        Parameter value → θ_crit [rad], or None when no root crossed in the search range.
    ax : matplotlib Axes, optional
    xlabel : str
        Name and unit of the parameter.
    label : str, optional
        Legend entry.
    reference : float, optional
        A horizontal reference line (e.g. the seed's 0.195 rad).
    none_value : float, optional
        Height at which "no instability" points are drawn (open triangles); default the top
        of the found values, or 0.6.
    **style
        Passed to :meth:`Axes.plot`.

    Returns
    -------
    Line2D
        The line through the points with an instability.
    """
    if ax is None:
        ax = _new_axes()[0]
    pairs = sorted((values.items() if isinstance(values, Mapping) else values),
                   key=lambda p: p[0])
    x = np.array([p[0] for p in pairs], dtype=float)
    y = np.array([np.nan if p[1] is None else p[1] for p in pairs], dtype=float)
    style = {"marker": "o", **style}
    (line,) = ax.plot(x, y, label=label, **style)
    missing = np.isnan(y)
    if missing.any():
        height = none_value if none_value is not None else (
            float(np.nanmax(y)) if not missing.all() else 0.6)
        ax.plot(x[missing], np.full(missing.sum(), height), "^", color=line.get_color(),
                fillstyle="none", linestyle="none",
                label=_prefixed(label, "no instability in range"))
    if reference is not None:
        ax.axhline(reference, color="0.3", linewidth=0.8, linestyle="--",
                   label=f"seed: {reference:g} rad")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("critical pitch θ_crit [rad]")
    if label or reference is not None or missing.any():
        ax.legend(fontsize="small")
    return line


def plot_convergence(values, ax=None, *, label: str | None = None,
                     reference: float | None = None, **style):
    """Critical pitch against the number of Galerkin modes N.

    Parameters
    ----------
    values : mapping or sequence of pairs
        N → θ_crit [rad] (None when there is no instability).
    ax : matplotlib Axes, optional
    label : str, optional
    reference : float, optional
        A horizontal reference line [rad].
    **style
        Passed to :meth:`Axes.plot`.

    Returns
    -------
    Line2D
    """
    line = plot_critical_pitch(values, ax, xlabel="number of modes N", label=label,
                               reference=reference, **style)
    line.axes.xaxis.get_major_locator().set_params(integer=True)
    return line


