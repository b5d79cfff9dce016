"""The mode-shape options of ``frequencies``, ``stability`` and ``campbell``:
``--mode-shape NAME`` (a root's name, e.g. ``"lag 1"``) with ``--plot-shape FILE`` draws
the flap w, lag v and torsion φ of that root along the span
(:func:`hingeless.analyses.mode_shapes.mode_shape`,
:func:`hingeless.plots.plot_mode_shape`). The name and the file are checked
before anything is computed.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated

import typer

from hingeless.errors import ParameterError
from hingeless.validation import check_plot_file

__all__ = ["ModeShapeOption", "PlotShapeOption", "check_shape_options",
           "write_shape"]


ModeShapeOption = Annotated[str | None, typer.Option(
    "--mode-shape", metavar="NAME",
    help='Draw the mode shape of the root of this name (e.g. "lag 1", "torsion 1", '
         '"inflow") to --plot-shape: flap w, lag v and torsion φ along the span.')]
PlotShapeOption = Annotated[str | None, typer.Option(
    "--plot-shape", metavar="FILE.png|.svg|.pdf",
    help="The figure of --mode-shape.")]

_NAME = re.compile(r"^(?:(flap|lag|torsion) (\d+)(?: \(2nd real\))?|(?:flap|lag|torsion) "
                   r"\(new root\)|inflow)(?: \(\d+\))?$")


def check_shape_options(name: str | None, path: str | Path | None, case, *,
                        file_checked: bool = False) -> None:
    """Check ``--mode-shape``/``--plot-shape`` before anything is computed.

    ``file_checked``: the command has checked ``--plot-shape``'s file already (with its
    other outputs, :func:`~hingeless.validation.check_plot_file`), so it is not probed
    again.

    Raises
    ------
    hingeless.errors.ParameterError
        If one is given without the other, the file cannot be written, has another suffix
        or ends in a path separator (``path`` is the text as typed), or the name cannot be
        one of the case's roots (a direction and a number from 1 to the modes of that
        direction, ``"inflow"`` with the dynamic inflow).
    """
    if name is None and path is None:
        return
    if name is None or path is None:
        given, missing = ("--mode-shape", "--plot-shape") if path is None else (
            "--plot-shape", "--mode-shape")
        raise ParameterError(f"{given} needs {missing} (the root to draw and the file to "
                             "draw it in go together)")
    if not file_checked:
        check_plot_file(path, "--plot-shape")
    options = case.options
    rigid = options.model == "rigid"
    counts = {"flap": 1 if rigid else options.modes, "lag": 1 if rigid else options.modes,
              "torsion": 0 if rigid or options.torsion != "elastic" else options.modes}
    allowed = ", ".join(f'"{d} 1".."{d} {n}"' if n > 1 else f'"{d} 1"'
                        for d, n in counts.items() if n)
    if options.inflow_dynamics == "dynamic":
        allowed += ', "inflow"'
    match = _NAME.match(name.strip())
    if match is None:
        raise ParameterError(f"--mode-shape must be the name of a root ({allowed}), got "
                             f"{name!r}")
    direction, number = match.group(1), match.group(2)
    if direction is not None and not 1 <= int(number) <= counts[direction]:
        raise ParameterError(f"--mode-shape {name!r}: this case has no such root; the names "
                             f"are {allowed}")
    if name.strip() == "inflow" and options.inflow_dynamics != "dynamic":
        raise ParameterError("--mode-shape 'inflow': the inflow root exists only with "
                             "inflow_dynamics=dynamic")


def write_shape(shape, path: str | Path) -> None:
    """Draw ``shape`` (a ModeShape) and save the figure to ``path``."""
    from matplotlib.figure import Figure

    from hingeless.plots import plot_mode_shape

    figure = Figure(figsize=(8.4, 4.6), layout="constrained")
    plot_mode_shape(shape, figure.subplots())
    figure.savefig(path, dpi=130)
