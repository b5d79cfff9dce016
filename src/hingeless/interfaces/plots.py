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

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

__all__ = [
    "Branch",
    "track_branches",
    "plot_equilibrium",
    "plot_frequency_damping",
    "plot_root_locus",
    "plot_time_history",
    "plot_convergence",
    "plot_critical_pitch",
    "plot_campbell",
    "plot_campbell_damping",
    "plot_mode_shape",
]

DEFAULT_MAX_FREQUENCY = 4.0
"""Branches whose frequency at the first pitch is at most this are drawn [per rev]."""

NAME_FRACTION = 0.05
"""A branch is named by the directions holding at least this share of its kinetic energy
at the first pitch, largest first (e.g. ``"flap–torsion 2.45/rev"``) [-]."""

_QUANTITIES = {  # output name (README "Outputs") -> Equilibrium attribute, axis text
    "tip_flap": ("tip_flap", "tip flap w [R]"),
    "tip_lag": ("tip_lag", "tip lag v [R]"),
    "tip_twist": ("tip_twist", "tip twist φ [rad]"),
    "induced_inflow": ("inflow", "inflow λ [ΩR]"),
}


def _new_axes(rows: int = 1, figsize=None):
    from matplotlib.figure import Figure

    figure = Figure(figsize=figsize or (6.4, 2.4 + 2.0 * rows), layout="constrained")
    axes = figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    return list(axes)


def outside_legend(ax, **options):
    """A legend beside the axes (right, top-aligned), so that it never hides the data;
    constrained layout (the default of the figures made here) makes room for it."""
    settings = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0,
                "fontsize": "x-small"}
    settings.update(options)
    return ax.legend(**settings)


def _prefixed(label: str | None, text: str) -> str:
    return f"{label}: {text}" if label else text


def _equilibrium_of(result):
    return getattr(result, "equilibrium", result)


# --------------------------------------------------------------------------- branches


@dataclass(frozen=True)
class Branch:
    """One eigenvalue followed along a sequence of pitch angles.

    Attributes
    ----------
    name : str
        The directions holding at least :data:`NAME_FRACTION` of its kinetic energy and its
        frequency, at the first pitch, e.g. ``"lag 1.19/rev"``, ``"flap–torsion 2.45/rev"``.
    direction : str
        ``"lag"``, ``"flap"`` or ``"torsion"`` (kinetic-energy label at the first pitch).
    theta : ndarray, shape (k,)
        Pitch angles [rad].
    eigenvalues : ndarray of complex, shape (k,)
        s = σ + iω along the branch [per rev].
    fractions : ndarray, shape (k, 3)
        Kinetic-energy fractions in (lag, flap, torsion) along the branch [-].
    """

    name: str
    direction: str
    theta: np.ndarray
    eigenvalues: np.ndarray
    fractions: np.ndarray

    @property
    def real(self) -> np.ndarray:
        """σ along the branch [per rev]."""
        return self.eigenvalues.real

    @property
    def frequency(self) -> np.ndarray:
        """ω along the branch [per rev]."""
        return self.eigenvalues.imag

    def at(self, theta: float) -> complex:
        """The eigenvalue at the listed pitch nearest ``theta``."""
        return complex(self.eigenvalues[int(np.argmin(np.abs(self.theta - theta)))])


def track_branches(results: Sequence, max_frequency: float | None = DEFAULT_MAX_FREQUENCY,
                   ) -> list[Branch]:
    """Follow the roots of a pitch sweep from point to point.

    Consecutive points are matched by the optimal assignment on the distance in the complex
    plane (:func:`hingeless.analyses.stability.match_roots`); the sweep should be fine enough that
    roots move less than their spacing between points.

    Parameters
    ----------
    results : sequence of Stability
        In order of pitch.
    max_frequency : float or None
        Keep the branches whose frequency at the first point is at most this [per rev];
        None keeps all.

    Returns
    -------
    list of Branch
        In ascending frequency at the first point.
    """
    from ..model.equations import DIRECTIONS
    from ..analyses.stability import match_roots

    if not results:
        return []
    first = results[0]
    values = [np.asarray(first.eigenvalues)]
    fractions = [np.asarray(first.fractions)]
    current = values[0]
    for result in results[1:]:
        index = match_roots(current, np.asarray(result.eigenvalues))
        current = np.asarray(result.eigenvalues)[index]
        values.append(current)
        fractions.append(np.asarray(result.fractions)[index])
    values = np.array(values)
    fractions = np.array(fractions)
    theta = np.array([r.theta for r in results])
    branches = []
    for k in np.argsort(values[0].imag, kind="stable"):
        frequency = values[0, k].imag
        if frequency <= 0 or (max_frequency is not None and frequency > max_frequency):
            continue
        share = fractions[0, k]
        root = first.roots[k] if getattr(first, "roots", None) else None
        if root is not None and getattr(root, "name", None):
            # Named by the in-vacuo mode it continues from (hingeless.analyses.stability.label_roots).
            direction, title = root.label, root.name
        else:
            direction = DIRECTIONS[int(np.argmax(share))]
            title = "–".join(DIRECTIONS[j] for j in np.argsort(-share)
                             if share[j] >= NAME_FRACTION)
        branches.append(Branch(
            name=f"{title} {frequency:.2f}/rev", direction=direction, theta=theta,
            eigenvalues=values[:, k].copy(), fractions=fractions[:, k].copy(),
        ))
    return branches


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
    branches = track_branches(results, max_frequency)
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
    branches = track_branches(results, max_frequency)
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


# --------------------------------------------------------------------------- Campbell

_DIRECTION_COLORS = {"flap": "C0", "lag": "C3", "torsion": "C2"}
_NUMBER_STYLES = ("-", "--", ":", "-.")


def _campbell_default_max(result, per_rev: int) -> float:
    top = float(np.max(result.speed)) if len(result.speed) else 0.0
    return per_rev * top if top > 0 else 10.0


def _campbell_branches(result, max_frequency: float):
    """Branches with an oscillating root at or below ``max_frequency`` somewhere."""
    frequency = np.where(np.isnan(result.real), np.nan, result.frequency)
    chosen = []
    for j in range(result.branches):
        f = frequency[:, j]
        if np.any(f > 0) and np.nanmin(np.where(f > 0, f, np.inf)) <= max_frequency:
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
        Top of the frequency axis; branches with a root below it are drawn [per rev of Ω₀].
        Default ``per_rev`` × the largest speed.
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
