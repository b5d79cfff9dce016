"""Campbell diagrams (frequency and damping against rotor speed) and mode shapes
(matplotlib), as :mod:`hingeless.plots.curves` draws: on given or new axes, returning what
was drawn."""

from __future__ import annotations

import numpy as np

from ..analyses.linear import UNSTABLE_TOLERANCE
from .common import _new_axes, _prefixed

__all__ = ["plot_campbell", "plot_campbell_damping", "plot_mode_shape"]

# --------------------------------------------------------------------------- Campbell

_DIRECTION_COLORS = {"flap": "C0", "lag": "C3", "torsion": "C2"}
_NUMBER_STYLES = ("-", "--", ":", "-.")


def _campbell_default_max(result, per_rev: int) -> float:
    top = float(np.max(result.speed)) if len(result.speed) else 0.0
    return per_rev * top if top > 0 else 10.0


def _campbell_branches(result, max_frequency: float):
    """Branches with an oscillating root at or below ``max_frequency`` somewhere, and every
    branch with an unstable root somewhere (Re s above
    :data:`~hingeless.analyses.linear.UNSTABLE_TOLERANCE`, a real root included), whatever
    its frequency: an instability is never left out."""
    frequency = np.where(np.isnan(result.real), np.nan, result.frequency)
    real = np.nan_to_num(np.asarray(result.real, dtype=float), nan=-np.inf)
    unstable = real > UNSTABLE_TOLERANCE
    chosen = []
    for j in range(result.branches):
        f = frequency[:, j]
        low = np.any(f > 0) and np.nanmin(np.where(f > 0, f, np.inf)) <= max_frequency
        if low or unstable[:, j].any():
            chosen.append(j)
    return chosen


def _campbell_style(name: str, **style) -> dict:
    direction, _, number = name.partition(" ")
    try:
        dash = _NUMBER_STYLES[(int(number) - 1) % len(_NUMBER_STYLES)]
    except ValueError:
        dash = "-"
    return {"color": _DIRECTION_COLORS.get(direction, "0.3"), "linestyle": dash,
            "linewidth": 1.6, **style}


def plot_campbell(result, ax=None, *, max_frequency: float | None = None, per_rev: int = 6,
                  label: str | None = None, mark_low_confidence: bool = True,
                  legend: bool = True, **style) -> dict:
    """Campbell diagram: the tracked frequencies against the rotor speed, with 1P–nP lines.

    Frequencies are per rev of the nominal speed Ω₀ against s = Ω/Ω₀, so the per-rev
    excitation nP is the line ω = n s. When the case is dimensional the rotor speed in
    rev/min is added on the top axis and the frequency of 1/rev in Hz to the frequency label.

    Parameters
    ----------
    result : hingeless.campbell.Campbell
    ax : matplotlib Axes, optional
    max_frequency : float, optional
        Top of the frequency axis; branches with a root below it are drawn [per rev of Ω₀],
        and every branch with an unstable root, whatever its frequency. Default
        ``per_rev`` × the largest speed.
    per_rev : int
        Draw the lines 1P to ``per_rev``P (0 for none).
    label : str, optional
        Prefix of the legend entries.
    mark_low_confidence : bool
        Circle the roots reached by a tracking step of low confidence.
    legend : bool
        Draw the legend (outside the axes, on the right).
    **style
        Passed to :meth:`Axes.plot` for the branches.

    Returns
    -------
    dict
        ``"branches"``: Line2D per branch drawn; ``"names"``: their branch names;
        ``"per_rev"``: the nP Line2D; ``"per_rev_labels"``: their Text labels;
        ``"low_confidence"``: the Line2D of circled roots, or None.
    """
    if ax is None:
        ax = _new_axes(1, figsize=(7.6, 5.0))[0]
    top = _campbell_default_max(result, per_rev) if max_frequency is None else max_frequency
    speed = np.asarray(result.speed, dtype=float)
    frequency = np.where(np.isnan(result.real), np.nan, result.frequency)
    smax = float(speed.max()) if speed.size else 1.0
    smax = smax if smax > 0 else 1.0
    per_rev_lines, per_rev_labels = [], []
    grid = np.array([0.0, smax])
    for n in range(1, per_rev + 1):
        (line,) = ax.plot(grid, n * grid, color="0.55", linewidth=0.8, linestyle="-",
                          zorder=1)
        per_rev_lines.append(line)
        # Label where the line leaves the plot: outside the right edge, or under the top.
        if n * smax <= top:
            text = ax.text(smax, n * smax, f" {n}P", color="0.3", fontsize="small",
                           ha="left", va="center", clip_on=False, zorder=1)
        else:
            text = ax.text(top / n, top, f" {n}P", color="0.3", fontsize="small",
                           ha="left", va="top", zorder=1)
        per_rev_labels.append(text)
    lines, names = [], []
    for j in _campbell_branches(result, top):
        name = result.names[j]
        (line,) = ax.plot(speed, frequency[:, j], label=_prefixed(label, name),
                          **_campbell_style(name, **style), zorder=3)
        lines.append(line)
        names.append(name)
    marked = None
    if mark_low_confidence and lines:
        drawn = [result.names.index(n) for n in names]
        low = result.low_confidence[:, drawn]
        if low.any():
            rows, cols = np.nonzero(low)
            (marked,) = ax.plot(speed[rows], frequency[rows, np.array(drawn)[cols]], "o",
                                color="k", fillstyle="none", markersize=7, linestyle="none",
                                label="low tracking confidence", zorder=4)
    ax.set_xlim(0.0 if speed.min() >= 0 else speed.min(), smax)
    ax.set_ylim(0.0, top)
    ax.set_xlabel("rotor speed Ω/Ω₀")
    ax.set_ylabel("frequency ω/Ω₀ [per rev of the nominal speed]")
    where = "in vacuo" if not result.aero else f"in air, θ = {result.theta:g} rad"
    ax.set_title(f"Campbell diagram: {result.case.name}, {where}", fontsize="medium")
    ax.grid(True, color="0.92", linewidth=0.6, zorder=0)
    if speed.min() <= 1.0 <= smax:
        ax.axvline(1.0, color="0.25", linewidth=0.9, linestyle="--", zorder=2)
        ax.text(1.0, 0.0, " nominal speed", rotation=90, ha="right", va="bottom",
                fontsize="x-small", color="0.3", zorder=1)
    if result.rpm is not None:
        rpm = float(result.rpm)
        secondary = ax.secondary_xaxis("top", functions=(lambda s: s * rpm, lambda r: r / rpm))
        secondary.set_xlabel("rotor speed [rev/min]")
        hz = float(result.rotor_speed) / (2.0 * np.pi)
        ax.set_ylabel(f"frequency ω/Ω₀ [per rev of the nominal speed]\n"
                      f"(1/rev = {hz:.4g} Hz at {rpm:.4g} rev/min)")
    if legend and lines:
        ax.legend(loc="upper left", bbox_to_anchor=(1.07, 1.0),
                  fontsize="small", borderaxespad=0.0, title="branch", title_fontsize="small")
    return {"branches": lines, "names": names, "per_rev": per_rev_lines,
            "per_rev_labels": per_rev_labels, "low_confidence": marked}


def plot_campbell_damping(result, ax=None, *, max_frequency: float | None = None,
                          per_rev: int = 6, label: str | None = None, **style) -> list:
    """Damping ratio of the Campbell branches against the rotor speed.

    Draws the same branches, in the same styles, as :func:`plot_campbell` with the same
    ``max_frequency`` and ``per_rev``.

    Returns
    -------
    list of Line2D
        One per branch drawn.
    """
    if ax is None:
        ax = _new_axes(1, figsize=(7.6, 3.2))[0]
    top = _campbell_default_max(result, per_rev) if max_frequency is None else max_frequency
    speed = np.asarray(result.speed, dtype=float)
    damping = result.damping_ratio
    lines = []
    for j in _campbell_branches(result, top):
        name = result.names[j]
        (line,) = ax.plot(speed, damping[:, j], label=_prefixed(label, name),
                          **_campbell_style(name, **style))
        lines.append(line)
    ax.axhline(0.0, color="0.4", linewidth=0.8, zorder=0)
    ax.set_xlabel("rotor speed Ω/Ω₀")
    ax.set_ylabel("damping ratio ζ\n(< 0 unstable)")
    ax.grid(True, color="0.92", linewidth=0.6, zorder=0)
    return lines


# --------------------------------------------------------------------------- mode shapes


def plot_mode_shape(shape, ax=None, *, label: str | None = None, twist_axis: bool = True,
                    legend: bool = True, **style) -> dict:
    """Flap w, lag v and torsion φ of one mode along the span.

    Draws the real parts of the normalized shape of
    :func:`hingeless.analyses.mode_shapes.mode_shape` (the reference direction, the one
    with the largest kinetic-energy share, is 1 where it is largest). A complex mode (in
    air) is drawn at the phase that makes the reference component real; the legend gives
    each direction's phase relative to it and the title the largest |Im| left out.

    Parameters
    ----------
    shape : hingeless.analyses.mode_shapes.ModeShape
    ax : matplotlib Axes, optional
    label : str, optional
        Prefix of the legend entries.
    twist_axis : bool
        Draw φ [rad] on a second y-axis on the right (its scale differs from w, v [R]);
        False: on ``ax``.
    legend : bool
        Draw the legend (outside the axes, on the right).
    **style
        Passed to :meth:`Axes.plot` for the three lines.

    Returns
    -------
    dict
        ``"flap"``, ``"lag"``, ``"torsion"``: the Line2D of each (``"torsion"`` None for a
        blade without torsion); ``"twist_axis"``: the Axes of φ (``ax`` itself when
        ``twist_axis`` is False).
    """
    if ax is None:
        ax = _new_axes(1, figsize=(7.6, 4.2))[0]
    x = np.asarray(shape.x, dtype=float)
    phase = shape.phase
    complex_mode = shape.complexity > 1e-6

    def entry(direction, text):
        angle = phase.get(direction)
        if complex_mode and angle is not None:
            text += f", phase {int(round(np.degrees(angle))):+d}°"
        return _prefixed(label, text)

    settings = {"linewidth": 1.6, **style}
    (flap,) = ax.plot(x, shape.flap.real, color=_DIRECTION_COLORS["flap"], linestyle="-",
                      label=entry("flap", "flap w [R]"), **settings)
    (lag,) = ax.plot(x, shape.lag.real, color=_DIRECTION_COLORS["lag"], linestyle="--",
                     label=entry("lag", "lag v [R]"), **settings)
    # φ on its own scale, unless it is nothing but rounding (then on ax, flat at 0)
    twist_axis = twist_axis and phase.get("torsion") is not None
    twist_ax = ax.twinx() if twist_axis else ax
    twist = None
    if shape.twist.size and (np.any(shape.twist != 0) or phase.get("torsion") is not None):
        (twist,) = twist_ax.plot(x, shape.twist.real, color=_DIRECTION_COLORS["torsion"],
                                 linestyle="-.", label=entry("torsion", "torsion φ [rad]"),
                                 **settings)
    ax.axhline(0.0, color="0.6", linewidth=0.7, zorder=0)
    ax.set_xlim(float(x.min()), float(x.max()))
    ax.set_xlabel("radius x [R]")
    ax.set_ylabel("w, v [R] (normalized)")
    if twist_axis:
        twist_ax.set_ylabel("φ [rad]", color=_DIRECTION_COLORS["torsion"])
        # zero on both axes at the same height
        for axis in (ax, twist_ax):
            low, high = axis.get_ylim()
            top = max(abs(low), abs(high)) * 1.05 or 1.0
            axis.set_ylim(-top, top)
    ax.grid(True, color="0.92", linewidth=0.6, zorder=0)
    name = shape.name or "root"
    where = "" if shape.speed is None else f" at Ω/Ω₀ = {shape.speed:g}"
    zeta = shape.damping_ratio if abs(shape.damping_ratio) > 1e-12 else 0.0
    unit = "/rev" if shape.speed is None else "/rev of Ω₀"
    title = (f"mode shape: {name}{where}, {shape.frequency:.4g}{unit}, "
             f"damping ratio {zeta:.3g}; {shape.reference} = 1 at its largest")
    if complex_mode:
        title += (f"\nreal part at the reference's phase (complex mode: |Im| up to "
                  f"{shape.complexity:.0%} of a component's largest value)")
    ax.set_title(title, fontsize="small")
    if legend:
        handles = [h for h in (flap, lag, twist) if h is not None]
        ax.legend(handles, [h.get_label() for h in handles], loc="upper left",
                  bbox_to_anchor=(1.12 if twist_axis else 1.02, 1.0), fontsize="x-small",
                  borderaxespad=0.0)
    return {"flap": flap, "lag": lag, "torsion": twist, "twist_axis": twist_ax}
