"""The report's words and numbers: formatting, the notes on sweeps that stopped, the
limits section, tables and the Markdown document's head."""

from __future__ import annotations

import datetime
import math

import numpy as np

from .settings import AERO_NAMES, LOW_FREQUENCY, ReportSettings


def number_text(value, digits: int = 4) -> str:
    """A number in the report, with a fixed count of significant digits; ``—`` for None."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    value = float(value)
    if abs(value) < 1e-12:  # zero to rounding
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    decimals = max(digits - 1 - magnitude, 0)
    if abs(value) < 1e-3 or abs(value) >= 1e5:
        return f"{value:.{digits - 1}e}"
    return f"{value:.{decimals}f}"


def theta_crit_text(result) -> str:
    if result.theta_crit is None:
        stop = getattr(result, "stop", None)
        if stop is not None:
            return (f"none up to {number_text(result.search_range[1], 3)} (no equilibrium beyond)"
                    if stop.get("divergence") else
                    f"none up to {number_text(result.search_range[1], 3)} (Newton failed beyond)")
        return f"none up to {number_text(result.search_range[1], 2)}"
    return f"{result.theta_crit:.4f}"


_QUIET = ("modes", "aero", "coupling", "coupling_model", "torsion")


def _where_text(stop: dict) -> str:
    """`case`, aerodynamics, R̄ and the coupling model of a stop note, in words."""
    extra = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                      for k, v in stop.get("settings", {}).items() if k not in _QUIET)
    return (f"`{stop.get('case', '?')}`, {AERO_NAMES.get(stop.get('aero'), stop.get('aero'))}, "
            f"R̄ = {stop.get('coupling', float('nan')):g}, {stop.get('coupling_model')} "
            "coupling model" + (", rigid torsion" if stop.get("torsion") == "rigid" else "")
            + (f", {extra}" if extra else ""))


def stop_text(stop: dict) -> str:
    """Where and why a θ sweep (or a critical-pitch scan) stopped, in words."""
    where = _where_text(stop)
    last = stop.get("last_theta")
    failed = stop.get("failed_theta")
    if last is None:
        return (f"{where}: no equilibrium was found at all (the Newton solve failed at "
                f"θ = {number_text(failed, 3)} rad: {stop.get('message', '')}).")
    if stop.get("divergence"):
        shares = stop["null_vector_shares"]
        bending = shares["flap"] + shares["lag"]
        kind = ("bending–torsion" if bending >= 0.05 and shares["torsion"] >= 0.05 else
                "torsion" if shares["torsion"] >= 0.05 else "bending")
        phi0, phi1 = stop["tip_twist_first"], stop["tip_twist_last"]
        turn = ("" if phi1 <= 0 else
                f"; the tip twist has turned nose-up ({number_text(phi1, 3)} rad)" if phi0 <= 0 else
                f"; the tip twist is nose-up ({number_text(phi1, 3)} rad)")
        slope = ""
        if stop.get("dw_dtheta_first") is not None:
            slope = (f" and the tip flap runs away (dw/dθ = {number_text(stop['dw_dtheta_last'], 3)} "
                     f"R/rad at the end against {number_text(stop['dw_dtheta_first'], 3)} at the "
                     f"start; w = {number_text(stop['tip_flap_last'], 3)} R)")
        return (f"{where}: **no equilibrium beyond θ ≈ {number_text(stop['fold_theta'], 3)} rad** — "
                f"static {kind} divergence (a fold of the equilibrium); the sweep keeps its "
                f"points up to θ = {number_text(last, 3)}. The smallest singular value "
                f"of the static Jacobian falls from {number_text(stop['smin_first'], 3)} at the start to "
                f"{number_text(stop['smin_last'], 3)} at θ = {number_text(last, 3)} and extrapolates to zero at "
                f"θ ≈ {number_text(stop['fold_theta'], 3)}; its null vector is "
                f"{100 * shares['flap']:.0f} % flap, {100 * shares['lag']:.0f} % lag and "
                f"{100 * shares['torsion']:.0f} % torsion (coordinate amplitudes){turn}{slope}. "
                f"Newton fails at θ = {number_text(failed, 4)}.")
    reason = ""
    if stop.get("fold_theta") is not None:
        reason = (f" (the static Jacobian's smallest singular value is "
                  f"{number_text(stop['smin_last'], 3)} there against {number_text(stop['smin_first'], 3)} at "
                  "the start: no divergence established)")
    return (f"{where}: the sweep stops at θ = {number_text(last, 3)} rad — the Newton solve failed at "
            f"θ = {number_text(failed, 4)}{reason}.")


def _stops(results: dict) -> list:
    """Every distinct stop note of the results, as (text, record)."""
    seen, out = set(), []
    for value in results.values():
        stop = getattr(value, "stop", None)
        if stop is None:
            continue
        text = stop_text(stop)
        if text not in seen:
            seen.add(text)
            out.append((text, stop))
    return out


def section_limits(s, results) -> tuple:
    """Where the equilibrium ends (built in the caller's process from every result)."""
    stops = _stops(results)
    lines = ["## Where the equilibrium ends", ""]
    if not stops:
        lines += [f"Every θ sweep and critical-pitch scan of this report found an equilibrium "
                  f"at every pitch up to its end ({s.theta_stop} / {s.search[1]:g} rad).", ""]
    else:
        lines += ["Some sweeps cannot be continued to the end of their range; each keeps what "
                  "it computed up to there, and the sections that use it say so. A divergence "
                  "is established when the smallest singular value of the static Jacobian "
                  "(in the coordinates and the inflow) has fallen below half its value at the "
                  "start and extrapolates to zero by the pitch where Newton failed; otherwise "
                  "the note says only that the Newton solve failed.", ""]
        lines += [f"* {text}" for text, _ in stops] + [""]
    return lines, {"equilibrium_limits": [{"text": text, **stop} for text, stop in stops]}


def sweep_note(sweep) -> str:
    stop = getattr(sweep, "stop", None)
    return "" if stop is None else " " + stop_text(stop)


def critical_summary(result) -> dict:
    return {"theta_crit": result.theta_crit, "label": result.label,
            "frequency": result.frequency,
            "unstable_at_start": [{"label": r.label, "frequency": r.frequency,
                                   "real": r.real} for r in result.unstable_at_start]}


def low_branches(results):
    from ...plots import follow_roots

    return follow_roots(results, LOW_FREQUENCY)


def first_of(branches, direction):
    return next((b for b in branches if b.direction == direction), None)


def nearest_index(thetas, theta) -> int:
    return int(np.argmin(np.abs(np.asarray(thetas) - theta)))


def relative_difference(a, b) -> float:
    return float(abs(a - b) / abs(b)) if b else float("inf")


def settings_text(settings: dict) -> str:
    return ", ".join(f"{k} = {v}" for k, v in settings.items()) or "as defined"


def fitted_history(response, stability):
    """Dominant oscillation of the tip-lag history beside the nearest eigenvalue."""
    from ...analyses.response import fit_damped_sinusoids

    time_axis = response.time
    lag = response.tip_deviation()["v"]
    if response.reached_bound or not response.success:
        time_axis, lag = time_axis[:-1], lag[:-1]
    fit = fit_damped_sinusoids(time_axis, lag, threshold=1e-6)
    dominant = fit.dominant(0.3)
    values = np.asarray(stability.eigenvalues)
    nearest = complex(values[int(np.argmin(np.abs(values - dominant)))])
    return {
        "fitted_real": dominant.real, "fitted_frequency": dominant.imag,
        "eigen_real": nearest.real, "eigen_frequency": nearest.imag,
        "real_difference": relative_difference(dominant.real, nearest.real),
        "frequency_difference": relative_difference(dominant.imag, nearest.imag),
        "fit_residual": fit.residual,
    }


def markdown_table(headers, rows) -> list:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def disturbance_text(disturbance: dict) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in disturbance.items())


def variant_key(variant: str):
    return {"R=1": 1.0, "R=0": 0.0}.get(variant, variant)


def same_value(a, b) -> bool:
    return (a is None and b is None) or (a is not None and b is not None
                                         and abs(a - b) <= 1e-6)


def theta_crit_value_text(value, s) -> str:
    """θ_crit in a table cell [rad]."""
    return f"none up to {s.search[1]:g}" if value is None else f"{value:.4f}"


def crit_short(value, s) -> str:
    """θ_crit in a sentence, with its unit: ``0.2980 rad`` or ``no instability up to 0.6 rad``."""
    return f"no instability up to {s.search[1]:g} rad" if value is None else f"{value:.4f} rad"


def crit_level(value, s) -> str:
    """θ_crit as a level that rises or falls: a value, or above the range searched."""
    return (f"above the range searched (no instability up to {s.search[1]:g} rad)"
            if value is None else f"{value:.4f} rad")


def markdown_document(s: ReportSettings, sections: list, elapsed: float, workers: int) -> str:
    from ..._version import __version__

    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = [
        "# The seed note's study, reproduced by hingeless",
        "",
        f"hingeless {__version__}, {stamp}; built in {elapsed:.1f} s with {workers} worker "
        f"process{'es' if workers > 1 else ''}"
        + (" — **quick version** (for CI): N = 3 modes, coarse grids, short time responses; "
           "its numbers are not converged." if s.quick else "."),
        "",
        f"Settings: N = {s.modes} modes, θ grid 0 to {s.theta_stop} rad in steps of "
        f"{s.theta_step}, time responses of {number_text(s.duration, 3)} revolutions at rtol = "
        f"{s.rtol:g}, critical pitch searched in {s.search[0]:g}–{s.search[1]:g} rad; "
        f"aerodynamic models: {', '.join(AERO_NAMES[a] for a in s.aero)}. Conventions "
        "(docs/theory.md §1): nondimensional, lengths by R, time ψ = Ωt, frequencies and "
        "real parts σ of the eigenvalues s = σ + iω per rev, σ > 0 unstable; damping ratio "
        "ζ = −σ/|s|. Branches are named at θ = 0 by the in-vacuo mode they continue from "
        "(the roots followed from Lock number 0 to the blade's). Every number below is computed by this build (numbers.json holds "
        "them all).",
        "",
        "Verdicts: *holds* when every measured part of the seed's statement holds, *holds "
        "partly* when some part does, *does not hold* when none does; the numbers follow "
        "each. Structural coupling: the elastic blade's default is the seed's approximate "
        "coupling parameter (*axes*: bending principal axes at R̄θ + φ); *compliance* is the "
        "series hub/blade compliance; they coincide at R̄ = 1.",
        "",
    ]
    body = [line for section in sections for line in section]
    return "\n".join(head + body) + "\n"
