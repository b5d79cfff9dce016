"""The fixed-frame Coleman diagram of a rotor on its support (ground resonance).

:func:`plot_coleman` draws a :class:`~hingeless.analyses.rotor_sweep.RotorSweep`: each
tracked branch's fixed-frame frequency [Hz] against the rotor speed [rpm] on one axes and
its real part [1/s] on the other, one line per branch coloured by its name, steps of low
tracking confidence marked, the 1P line and the unstable bands shaded.
"""

from __future__ import annotations

import math
import textwrap

__all__ = ["plot_coleman"]

#: Most entries in one column of the legend beside the frequency axes.
LEGEND_ROWS = 16

#: The frequency axis' room below 0 when it ends at ``max_frequency``, a fraction of it [-].
FREQUENCY_MARGIN = 0.02

#: The line of each run of 20 names (the tab20 palette's colours), so that no two branches
#: of a diagram share both colour and line.
_LINE_STYLES = ("-", "--", ":", "-.")


def plot_coleman(sweep, ax_frequency=None, ax_real=None, *, max_frequency=None,
                 real_limits=None) -> dict:
    """Draw the Coleman diagram of a rotor sweep.

    Parameters
    ----------
    sweep : hingeless.analyses.rotor_sweep.RotorSweep
    ax_frequency, ax_real : matplotlib.axes.Axes, optional
        The axes of the frequencies [Hz] and of the real parts [1/s]; new ones (one figure,
        two rows) if both are None; either may be None alone to skip it.
    max_frequency : float, optional
        Leave out the branches whose frequency is above this at every speed, and end the
        frequency axis there [per rev of the sweep's highest speed] (an elastic blade's
        higher modes; default: every branch); the axis starts just below 0
        (:data:`FREQUENCY_MARGIN`). A branch that grows in one of the sweep's unstable
        bands is drawn whatever its frequency (its real part crosses zero on the lower
        axes), never left out.
    real_limits : (float, float), optional
        The real-part axis' limits [1/s; per rev of Ω₀ for a nondimensional case] (to
        zoom on a band; default: all of it).

    Returns
    -------
    dict
        ``"frequency"`` and ``"real"``: the axes drawn on; ``"names"``: the branch names in
        their colours' order (a cross marks a step of low tracking confidence);
        ``"bands"``: the (start_rpm, stop_rpm) shaded; ``"left_out"``: the names of the
        branches above ``max_frequency`` at every speed and in no unstable band, not drawn
        (the legend's title counts them).
    """
    if ax_frequency is None and ax_real is None:
        from matplotlib.figure import Figure

        figure = Figure(figsize=(10.0, 7.0), layout="constrained")
        ax_frequency, ax_real = figure.subplots(2, 1, sharex=True)
    from hingeless.analyses.tracking import LOW_CONFIDENCE

    nondimensional = sweep.case.nondimensional  # speeds Ω/Ω₀, per rev of Ω₀ (1 "rpm")
    hz, per_second = (60.0, 30.0 / math.pi) if nondimensional else (1.0, 1.0)
    top = None if max_frequency is None else max_frequency * float(max(sweep.rpm)) / 60.0 * hz
    series, left_out = [], set()
    growing = {band.name for band in sweep.bands}  # drawn at any frequency: never hidden
    for b, name in enumerate(sweep.names):
        rpm, frequency, real, low = [], [], [], []
        for s, point in enumerate(sweep.points):
            j = sweep.branches.index[s, b]
            if j >= 0:
                root = point.roots[j]
                rpm.append(point.rpm)
                frequency.append(root.frequency_hz * hz)
                real.append(root.real * per_second)
                low.append(root.confidence < LOW_CONFIDENCE)
        if top is None or name in growing or min(frequency, default=0.0) <= top:
            series.append((name, rpm, frequency, real, low))
        else:
            left_out.add(name)
    names = sorted({name for name, *_ in series})
    left_out -= set(names)
    if len(names) <= 10:
        colours = {name: f"C{j}" for j, name in enumerate(names)}
    else:
        from matplotlib import colormaps

        palette = colormaps["tab20"]
        colours = {name: palette(j % 20) for j, name in enumerate(names)}
    # Past the palette's 20 colours a name repeats a colour, never with the same line.
    dashes = {name: _LINE_STYLES[(j // 20) % len(_LINE_STYLES)] for j, name in enumerate(names)}
    labelled = set()
    for name, rpm, frequency, real, low in series:
        label = None if name in labelled else name
        labelled.add(name)
        for ax, values in ((ax_frequency, frequency), (ax_real, real)):
            if ax is None:
                continue
            ax.plot(rpm, values, linestyle=dashes[name], lw=1.4, marker="o", ms=2.5,
                    color=colours[name], label=label)
            flagged = [(r, v) for r, v, f in zip(rpm, values, low) if f]
            if flagged:
                ax.plot(*zip(*flagged), "x", ms=6, color=colours[name])
    bands = [(band.start_rpm, band.stop_rpm) for band in sweep.bands]
    rpms = sweep.rpm
    for ax in (ax_frequency, ax_real):
        if ax is None:
            continue
        for start, stop in bands:
            ax.axvspan(start, stop, color="tab:red", alpha=0.15, lw=0)
        ax.grid(True, alpha=0.3)
    if ax_frequency is not None:
        ax_frequency.plot(rpms, rpms * hz / 60.0, "k--", lw=0.8, label="1P")
        ax_frequency.set_ylabel("frequency in the fixed frame "
                                + ("[per rev of Ω₀]" if nondimensional else "[Hz]"))
        if top is not None:  # a little below 0, so that a root at 0 Hz shows whole
            ax_frequency.set_ylim(-FREQUENCY_MARGIN * top, top)
        # Beside the axes, where it hides no branch, in columns of at most LEGEND_ROWS
        # entries (an elastic blade's every branch in one column is taller than the figure,
        # and the layout collapses the axes); a long case name wraps.
        entries = len(ax_frequency.get_legend_handles_labels()[1])
        unit = "per rev of Ω₀" if nondimensional else "Hz"
        hidden = (f"{len(left_out)} branch{'es' if len(left_out) != 1 else ''} above "
                  f"{top:.3g} {unit} not drawn" if left_out else None)
        ax_frequency.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0),
                            ncols=max(1, math.ceil(entries / LEGEND_ROWS)), title=hidden,
                            title_fontsize="small")
        ax_frequency.set_title(textwrap.fill(f"{sweep.case.name}: Coleman diagram "
                                             f"({sweep.method})", 70), fontsize="medium")
    if ax_real is not None:
        ax_real.axhline(0.0, color="k", lw=0.8)
        if real_limits is not None:
            ax_real.set_ylim(*real_limits)
        ax_real.set_ylabel("real part " + ("[per rev of Ω₀]" if nondimensional else "[1/s]"))
        ax_real.set_xlabel("rotor speed " + ("Ω/Ω₀" if nondimensional else "[rpm]"))
    return {"frequency": ax_frequency, "real": ax_real, "names": names, "bands": bands,
            "left_out": sorted(left_out)}
