"""What the figures share: new axes on a pyplot-free Figure, the legend beside the axes,
the label prefix of overlaid curves."""

from __future__ import annotations

__all__ = ["outside_legend"]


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

