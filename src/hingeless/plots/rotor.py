"""The fixed-frame Coleman diagram of a rotor on its support (ground resonance).

:func:`plot_coleman` draws a :class:`~hingeless.analyses.rotor_sweep.RotorSweep`: each
root's fixed-frame frequency [Hz] against the rotor speed [rpm] on one axes and its real
part [1/s] on the other, coloured by its name, the 1P line and the unstable bands shaded.
"""

from __future__ import annotations

__all__ = ["plot_coleman"]


def plot_coleman(sweep, ax_frequency=None, ax_real=None) -> dict:
    """Draw the Coleman diagram of a rotor sweep.

    Parameters
    ----------
    sweep : hingeless.analyses.rotor_sweep.RotorSweep
    ax_frequency, ax_real : matplotlib.axes.Axes, optional
        The axes of the frequencies [Hz] and of the real parts [1/s]; new ones (one figure,
        two rows) if both are None; either may be None alone to skip it.

    Returns
    -------
    dict
        ``"frequency"`` and ``"real"``: the axes drawn on; ``"names"``: the root names in
        their colours' order; ``"bands"``: the (start_rpm, stop_rpm) shaded.
    """
    if ax_frequency is None and ax_real is None:
        from matplotlib.figure import Figure

        figure = Figure(figsize=(8.0, 7.0), layout="constrained")
        ax_frequency, ax_real = figure.subplots(2, 1, sharex=True)
    names = sorted({root.name for point in sweep.points for root in point.roots})
    colours = {name: f"C{j % 10}" for j, name in enumerate(names)}
    for name in names:
        rpm, frequency, real = [], [], []
        for point in sweep.points:
            for root in point.roots:
                if root.name == name:
                    rpm.append(point.rpm)
                    frequency.append(root.frequency_hz)
                    real.append(root.real)
        for ax, values in ((ax_frequency, frequency), (ax_real, real)):
            if ax is not None:
                ax.plot(rpm, values, "o", ms=3, color=colours[name], label=name)
    bands = [(band.start_rpm, band.stop_rpm) for band in sweep.bands]
    rpms = sweep.rpm
    for ax in (ax_frequency, ax_real):
        if ax is None:
            continue
        for start, stop in bands:
            ax.axvspan(start, stop, color="tab:red", alpha=0.15, lw=0)
        ax.grid(True, alpha=0.3)
    if ax_frequency is not None:
        ax_frequency.plot(rpms, rpms / 60.0, "k--", lw=0.8, label="1P")
        ax_frequency.set_ylabel("frequency in the fixed frame [Hz]")
        ax_frequency.legend(fontsize="small", loc="upper left")
        ax_frequency.set_title(f"{sweep.case.name}: Coleman diagram ({sweep.method})")
    if ax_real is not None:
        ax_real.axhline(0.0, color="k", lw=0.8)
        ax_real.set_ylabel("real part [1/s]")
        ax_real.set_xlabel("rotor speed [rpm]")
    return {"frequency": ax_frequency, "real": ax_real, "names": names, "bands": bands}
