"""A compact, stable description of a blade's section table for outputs.

Every command states the case it analysed (the CLI's text header and ``"model"`` JSON
record, a sweep dataset's attributes); :func:`section_summary` is the one description of a
spanwise section table (:class:`hingeless.model.sections.Sections`) they all use, so that
a nonuniform blade is never reported as if it were its reference values alone.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["section_summary", "section_summary_text", "OPTIONAL_COLUMNS"]

#: Optional columns of a section table, listed in a summary when nonzero somewhere.
OPTIONAL_COLUMNS: tuple[str, ...] = ("twist", "cg_offset", "aero_offset", "cg_offset_flap",
                                     "tension_offset", "tension_offset_flap")


def section_summary(blade, rotor=None) -> dict[str, Any] | None:
    """Describe the blade's section table, or its root cutout when it has no table.

    Parameters
    ----------
    blade : hingeless.model.parameters.Blade
        The blade analysed.
    rotor : hingeless.model.dimensional.Rotor or None, optional
        Reference scales of a dimensional case: add the reference values in SI units and
        the section table's file, when it came from a CSV.

    Returns
    -------
    dict or None
        None for a uniform blade clamped at the axis (nothing to add). Otherwise
        ``stations`` (count), ``span`` ([first station, 1], in R), ``root_cutout`` [R],
        ``nonzero`` (the optional columns twist / cg_offset / aero_offset / cg_offset_flap /
        tension_offset / tension_offset_flap that are nonzero somewhere, in that order),
        ``file`` (the CSV as the case file names it, or None),
        and ``reference``: the values the table's ratios refer to, nondimensional
        (``lambda_flap``, ``lambda_lag``, ``kappa``, ``chord`` [R], ``gyration_radius``
        [R], ``trapeze_ratio``) and, for a dimensional case, ``si`` (``mass`` [kg/m],
        ``flap_stiffness``, ``lag_stiffness``, ``torsion_stiffness`` [N m²], ``chord``,
        ``mass_radius``, ``tension_radius`` [m]). A uniform blade with a root cutout gives
        ``{"stations": 0, "root_cutout": e}`` alone.
    """
    table = blade.sections
    cutout = float(blade.root_cutout)
    if table is None:
        return None if cutout == 0.0 else {"stations": 0, "root_cutout": cutout}
    reference = {"lambda_flap": blade.lambda_flap, "lambda_lag": blade.lambda_lag,
                 "kappa": blade.kappa, "chord": blade.chord,
                 "gyration_radius": blade.gyration_radius,
                 "trapeze_ratio": blade.trapeze_ratio}
    if rotor is not None:
        stiffness, radius = rotor.reference_stiffness, rotor.radius
        k_m = blade.gyration_radius * radius
        reference["si"] = {
            "mass": rotor.mass,
            "flap_stiffness": blade.lambda_flap * stiffness,
            "lag_stiffness": blade.lambda_lag * stiffness,
            "torsion_stiffness": blade.kappa * stiffness,
            "chord": blade.chord * radius,
            "mass_radius": k_m,
            "tension_radius": k_m * math.sqrt(blade.trapeze_ratio),
        }
    return {
        "stations": len(table.r),
        "span": [float(table.r[0]), float(table.r[-1])],
        "root_cutout": cutout,
        "nonzero": [name for name in OPTIONAL_COLUMNS
                    if any(value != 0.0 for value in getattr(table, name))],
        "file": getattr(rotor, "sections_file", None),
        "reference": reference,
    }


def section_summary_text(summary: dict[str, Any] | None) -> str | None:
    """One line of text for :func:`section_summary` (None when it is None)."""
    if summary is None:
        return None
    if summary["stations"] == 0:
        return f"uniform blade, root cutout e = {summary['root_cutout']:g} R"
    ref = summary["reference"]
    first, last = summary["span"]
    nonzero = ", ".join(summary["nonzero"]) or "none"
    line = (f"sections: {summary['stations']} stations, r = {first:g} to {last:g} R, root "
            f"cutout e = {summary['root_cutout']:g} R, nonzero: {nonzero}"
            + (f", file {summary['file']}" if summary["file"] else "")
            + f"\n  ratios to Λ1={ref['lambda_flap']:g} Λ2={ref['lambda_lag']:g} "
            f"κ={ref['kappa']:g} c/R={ref['chord']:g} k_m/R={ref['gyration_radius']:g} "
            f"(k_A/k_m)²={ref['trapeze_ratio']:g}")
    si = ref.get("si")
    if si is not None:
        line += (f"\n  = m {si['mass']:g} kg/m, EI_flap {si['flap_stiffness']:g}, EI_lag "
                 f"{si['lag_stiffness']:g}, GJ {si['torsion_stiffness']:g} N m², c "
                 f"{si['chord']:g} m, k_m {si['mass_radius']:g} m, k_A "
                 f"{si['tension_radius']:g} m")
    return line
