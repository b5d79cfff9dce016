"""The sections of the report that redraw the seed's figures (Figs. 2 to 4) and the
verification of θ_crit, and :class:`Figures`, which creates and saves a section's figures.

A section is a function ``(settings, results, figures, numbers) -> lines``: it draws on
``figures``, records its numbers in ``numbers`` and returns its Markdown lines."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from .settings import (
    AERO_NAMES, AERO_STYLE, FIG3, FIG4, LOW_FREQUENCY, SEED_THETA_CRIT, TIP_NAMES,
    VARIANTS, VARIANT_NAMES, VERIFICATION_AERO
)
from .text import (
    critical_summary, disturbance_text, number_text, fitted_history, nearest_index, relative_difference, same_value,
    stop_text, markdown_table, theta_crit_text, theta_crit_value_text, variant_key,
)


class Figures:
    """Creates, saves and lists the figures."""

    def __init__(self, directory: Path, formats: Sequence[str]):
        self.directory = directory / "figures"
        self.directory.mkdir(parents=True, exist_ok=True)
        self.formats = tuple(formats)
        self.files: list[Path] = []

    @staticmethod
    def new(rows=1, cols=1, size=(6.4, 4.4), sharex=True):
        from matplotlib.figure import Figure

        figure = Figure(figsize=size, layout="constrained")
        axes = figure.subplots(rows, cols, sharex=sharex, squeeze=False)
        return figure, axes

    def save(self, figure, name: str, title: str | None = None) -> str:
        if title:
            figure.suptitle(title, fontsize="medium")
        for extension in self.formats:
            path = self.directory / f"{name}.{extension}"
            figure.savefig(path, dpi=110)
            self.files.append(path)
        first = self.formats[0] if self.formats else "png"
        return f"figures/{name}.{first}"


def section_fig2(s, r, figures, numbers) -> list:
    from ...plots import plot_equilibrium

    figure, axes = figures.new()
    table_thetas = [t for t in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5) if t <= s.theta_stop + 1e-12]
    rows, record = [], {}
    for a in s.aero:
        sweep = r[("sweep", "fig3", a)]
        plot_equilibrium(sweep, ax=axes[0, 0], label=AERO_NAMES[a], **AERO_STYLE[a])
        record[a] = []
        for theta in table_thetas:
            eq = sweep[nearest_index([st.theta for st in sweep], theta)].equilibrium
            record[a].append({"theta": eq.theta, "tip_flap": eq.tip_flap,
                              "tip_lag": eq.tip_lag, "tip_twist": eq.tip_twist,
                              "induced_inflow": eq.inflow})
            rows.append([AERO_NAMES[a], number_text(eq.theta, 2), number_text(eq.tip_flap), number_text(eq.tip_lag),
                         number_text(eq.tip_twist), number_text(eq.inflow)])
    link = figures.save(figure, "fig2_equilibrium",
                        "Fig. 2: steady tip deflections and inflow, seed-fig2")
    numbers["fig2"] = record
    lines = [
        "## Fig. 2: steady tip deflections and inflow against θ (`seed-fig2`)",
        "",
        "Λ1 = 0.0105, Λ2 = 0.1, κ = 0.0018, β_pc = 0.05. Tip flap w (up) and lag v (toward the "
        "leading edge) in R, elastic twist φ (nose up) in rad, inflow λ (down) in ΩR; "
        "Newton equilibria by continuation in θ.",
        "",
        f"![Fig. 2]({link})",
        "",
        *markdown_table(["aero", "θ [rad]", "tip w [R]", "tip v [R]", "tip φ [rad]", "λ [ΩR]"], rows),
        "",
    ]
    first = record[s.aero[0]]
    sweep = r[("sweep", "fig3", s.aero[0])]
    w = np.array([st.equilibrium.tip_flap for st in sweep])
    crossing = np.flatnonzero(np.diff(np.sign(w)) != 0)
    text = (f"{AERO_NAMES[s.aero[0]]}: at θ = 0 the precone alone deflects the tip by "
            f"w = {number_text(first[0]['tip_flap'])} R "
            f"({'down' if first[0]['tip_flap'] < 0 else 'up'}: the "
            "centrifugal force has a component normal to the preconed blade, toward the "
            "plane of rotation).")
    if crossing.size:
        k = int(crossing[0])
        theta0 = s.thetas[k] - w[k] * (s.thetas[k + 1] - s.thetas[k]) / (w[k + 1] - w[k])
        text += (f" The lift raises it back through the preconed line (w = 0) near "
                 f"θ = {number_text(theta0, 3)} rad.")
    last = first[-1]
    text += (f" At θ = {number_text(last['theta'], 2)} rad: w = {number_text(last['tip_flap'])} R, v = "
             f"{number_text(last['tip_lag'])} R ({'aft' if last['tip_lag'] < 0 else 'forward'}, the "
             f"induced and profile drag), φ = {number_text(last['tip_twist'])} rad "
             f"({'nose down' if last['tip_twist'] < 0 else 'nose up'}), "
             f"λ = {number_text(last['induced_inflow'])}.")
    lines += [text, ""]
    return lines


def _section_vibration(s, r, figures, numbers, key, where, title) -> list:
    from ...plots import plot_root_locus, plot_time_history

    case, theta = where
    figure, axes = figures.new(3, 1, size=(6.4, 6.6))
    locus_figure, locus_axes = figures.new(size=(6.4, 4.8))
    rows, record = [], {}
    lines = [f"## {title}: vibration of `{case}` at θ = {theta} rad", ""]
    for a in s.aero:
        response, stability = r[("simulate", key, a)]
        plot_time_history(response, axes=list(axes[:, 0]), label=AERO_NAMES[a],
                          **AERO_STYLE[a])
        lines_drawn = plot_root_locus(r[("sweep", key, a)], ax=locus_axes[0, 0],
                                      label=AERO_NAMES[a], **AERO_STYLE[a])
        fit = fitted_history(response, stability)
        low = [v for v in stability.eigenvalues if 0 < v.imag <= LOW_FREQUENCY]
        locus_axes[0, 0].plot([v.real for v in low], [v.imag for v in low], "kx",
                              markersize=6, label=f"roots at θ = {theta}"
                              if a == s.aero[0] else None)
        locus_axes[0, 0].plot([fit["fitted_real"]], [fit["fitted_frequency"]], "*",
                              color="crimson", markersize=9, fillstyle="none",
                              label="fitted from the simulated lag history"
                              if a == s.aero[0] else None)
        deviation = response.tip_deviation()
        least = stability.least_stable
        record[a] = {
            **fit, "success": response.success, "message": response.message,
            "steps": response.steps, "end_revolutions": response.end / (2 * math.pi),
            "max_deviation": {TIP_NAMES[k]: float(np.max(np.abs(v)))
                              for k, v in deviation.items()},
            "final_deviation": {TIP_NAMES[k]: float(np.max(np.abs(v[-int(len(v) / s.duration):])))
                                for k, v in deviation.items()},
            "least_stable": {"real": least.real, "frequency": least.frequency,
                             "label": least.label},
            "stable": stability.stable,
        }
        rows.append([AERO_NAMES[a], number_text(fit["fitted_real"]), number_text(fit["eigen_real"]),
                     f"{100 * fit['real_difference']:.2g} %", number_text(fit["fitted_frequency"]),
                     number_text(fit["eigen_frequency"]), f"{100 * fit['frequency_difference']:.2g} %"])
        del lines_drawn
    locus_axes[0, 0].legend(fontsize="x-small")
    locus_axes[0, 0].set_title("")
    history_link = figures.save(figure, f"{key}_time_history",
                                f"{title}: tip response of {case} at θ = {theta} rad "
                                f"to {disturbance_text(s.disturbance)}")
    locus_link = figures.save(locus_figure, f"{key}_root_locus",
                              f"{title}: root loci of {case}, θ = 0 (○) to {s.theta_stop} rad "
                              "(△)")
    numbers[key] = record
    first = record[s.aero[0]]
    lines += [
        f"Released from the Newton equilibrium with {disturbance_text(s.disturbance)}; the "
        f"full nonlinear equations integrated for {number_text(s.duration, 3)} revolutions (Radau, "
        f"rtol = {s.rtol:g}, inflow held at its equilibrium value).",
        "",
        f"![{title} time history]({history_link})",
        "",
        f"![{title} root locus]({locus_link})",
        "",
        "The dominant oscillation of the tip-lag history, fitted by the matrix-pencil "
        "method (σ real part, ω frequency, per rev), beside the nearest eigenvalue of the "
        "linearization:",
        "",
        *markdown_table(["aero", "fitted σ", "eigenvalue σ", "difference", "fitted ω", "eigenvalue ω",
                 "difference"], rows),
        "",
        f"The lag history is dominated by the root at ω = {number_text(first['eigen_frequency'])}/rev, "
        f"σ = {number_text(first['eigen_real'])}/rev ({AERO_NAMES[s.aero[0]]}); its tip-lag deviation "
        f"falls from {number_text(first['max_deviation']['tip_lag'])} R to "
        f"{number_text(first['final_deviation']['tip_lag'])} R in the last revolution. The least stable "
        f"root at this pitch is {first['least_stable']['label']} at "
        f"{number_text(first['least_stable']['frequency'])}/rev with σ = "
        f"{number_text(first['least_stable']['real'])}/rev: the blade is "
        f"{'stable' if first['stable'] else 'unstable'} here.",
        "",
    ]
    return lines


def section_vibration_fig3(s, r, figures, numbers) -> list:
    return _section_vibration(s, r, figures, numbers, "fig3", FIG3, "Fig. 3")


def section_vibration_fig4(s, r, figures, numbers) -> list:
    return _section_vibration(s, r, figures, numbers, "fig4", FIG4, "Fig. 4")


def section_verification(s, r, figures, numbers) -> list:
    rows, record = [], {}
    models = tuple(dict.fromkeys(tuple(s.aero) + VERIFICATION_AERO))
    for a in models:
        for variant in VARIANTS:
            result = r[("critical", "eq15", a, variant_key(variant))]
            record[f"{a}, {variant}"] = {**critical_summary(result), "stop": result.stop,
                                         "search_stop": result.search_range[1]}
            difference = ("—" if result.theta_crit is None else
                          f"{100 * (result.theta_crit - SEED_THETA_CRIT) / SEED_THETA_CRIT:+.1f} %")
            rows.append([AERO_NAMES[a], VARIANT_NAMES[variant], theta_crit_text(result),
                         result.label or "—", number_text(result.frequency), difference,
                         len(result.unstable_at_start)])
    numbers["verification"] = record
    lines = [
        "## Verification: θ_crit of `seed-eq15` beside the seed's 0.195 rad",
        "",
        "Λ1 = 0.0105, Λ2 = 0.1, κ = 0.001, β_pc = 0 (the seed's Eq. 15), searched in "
        f"θ = {s.search[0]:g} to {s.search[1]:g} rad with N = {s.modes}. The seed reports "
        f"flutter at {SEED_THETA_CRIT} rad with Greenberg's aerodynamics and R̄ = 1 (its "
        "Table 2). Structural coupling: *axes* is the seed's approximate coupling parameter "
        "(bending principal axes at R̄θ + φ, the elastic blade's default), *compliance* the "
        "series hub/blade compliance; the two coincide at R̄ = 1. *Steady* is strip theory "
        "without the pitch-rate lift and the quarter-chord pitch damping; quasi-steady has "
        "them (thin-airfoil theory with C(k) = 1).",
        "",
        *markdown_table(["aero", "structural coupling", "θ_crit [rad]", "unstable mode",
                 "frequency [/rev]", "vs 0.195", "roots unstable at θ = 0"], rows),
        "",
    ]

    def get(a, variant):
        return record.get(f"{a}, {variant}")

    def crit(entry):
        return theta_crit_value_text(entry["theta_crit"], s)

    def mode(entry):
        return (f"{entry['label']} root at {number_text(entry['frequency'])}/rev"
                if entry["theta_crit"] is not None else "")

    statements = []
    seed = get("greenberg", "R=1")
    same = get("greenberg", "R=1 compliance")
    coincide = all(same_value(get(a, "R=1")["theta_crit"], get(a, "R=1 compliance")["theta_crit"])
                   for a in models)
    if seed["theta_crit"] is None:
        unstable = seed["unstable_at_start"]
        statements.append(
            f"**The seed's model does not reproduce 0.195 rad.** With Greenberg's "
            f"aerodynamics and R̄ = 1 (the seed's Table 2) no root crosses into instability "
            f"up to {number_text(seed['search_stop'], 3)} rad"
            + (" and none is unstable at θ = 0" if not unstable else
               f" ({len(unstable)} root(s) already unstable at θ = 0)")
            + f"; the compliance model gives the same ({crit(same)})"
            + (", as it must at R̄ = 1" if coincide else "") + ".")
    else:
        statements.append(
            f"With Greenberg's aerodynamics and R̄ = 1 (the seed's model) θ_crit = "
            f"{seed['theta_crit']:.4f} rad ({mode(seed)}), "
            f"{100 * relative_difference(seed['theta_crit'], SEED_THETA_CRIT):.1f} % from the seed.")
    rigid = get("greenberg", "R=1 rigid torsion")
    statements.append(f"With rigid torsion (Greenberg, R̄ = 1): {crit(rigid)} rad"
                      + (f" ({mode(rigid)})" if rigid["theta_crit"] is not None else "") + ".")
    quasi = get("quasi-steady", "R=1")
    steady = get("steady", "R=1")
    text = (f"Quasi-steady, R̄ = 1: {crit(quasi)} rad"
            + (f" ({mode(quasi)})" if quasi["theta_crit"] is not None else "") + ".")
    if steady is not None:
        text += (f" Steady strip theory, R̄ = 1: {crit(steady)} rad"
                 + (f" ({mode(steady)})" if steady["theta_crit"] is not None else ""))
        if steady["unstable_at_start"]:
            freqs = [x["frequency"] for x in steady["unstable_at_start"]]
            text += (f", with {len(freqs)} root(s) at {number_text(min(freqs), 3)}–{number_text(max(freqs), 3)}"
                     f"/rev (largest σ = "
                     f"{number_text(max(x['real'] for x in steady['unstable_at_start']))}/rev) "
                     "unstable already at θ = 0")
        text += "."
        if steady["theta_crit"] is not None and quasi["theta_crit"] is None:
            what = ("instability from the start of the range" if steady["unstable_at_start"]
                    else "crossing")
            text += (" The two differ only by the pitch-rate lift and the quarter-chord pitch "
                     f"damping, so the steady model's {what} is an artefact of the missing "
                     "pitch damping, not the seed's instability.")
    statements.append(text)
    found = []
    for variant in ("R=0", "R=0 compliance", "R=0 rigid torsion"):
        parts = []
        for a in models:
            entry = get(a, variant)
            parts.append(f"{AERO_NAMES[a]} {crit(entry)}"
                         + (f" ({mode(entry)})" if entry["theta_crit"] is not None else ""))
        statements.append(f"{VARIANT_NAMES[variant]}: " + "; ".join(parts) + ".")
    stops = [(key, v["stop"]) for key, v in record.items() if v["stop"] is not None]
    for key, stop in stops:
        statements.append(f"({key}: " + stop_text(stop) + ")")
    for key, entry in record.items():
        if entry["theta_crit"] is not None:
            found.append((abs(entry["theta_crit"] - SEED_THETA_CRIT), key, entry))
    numbers["verification_nearest"] = None
    if found:
        distance, key, entry = min(found, key=lambda x: x[0])
        numbers["verification_nearest"] = {"key": key, "theta_crit": entry["theta_crit"],
                                           "relative": distance / SEED_THETA_CRIT}
        a, variant = key.split(", ", 1)
        if distance / SEED_THETA_CRIT > 0.02:
            statements.append(
                f"**Nothing computed here reproduces 0.195 rad**: the nearest θ_crit is "
                f"{entry['theta_crit']:.4f} rad ({AERO_NAMES[a]}, {VARIANT_NAMES[variant]}, "
                f"{mode(entry)}), {100 * distance / SEED_THETA_CRIT:.1f} % away, and it is not "
                "the seed's model.")
        else:
            statements.append(
                f"The nearest θ_crit is {entry['theta_crit']:.4f} rad ({AERO_NAMES[a]}, "
                f"{VARIANT_NAMES[variant]}), within {100 * distance / SEED_THETA_CRIT:.1f} % "
                "of 0.195.")
    damped = [get(a, v) for a in ("greenberg", "quasi-steady") if get(a, "R=1") is not None
              for v in ("R=1", "R=1 compliance", "R=1 rigid torsion")]
    if damped and all(e["theta_crit"] is None for e in damped):
        statements.append(
            "What is left of the gap: with pitch damping (Greenberg or quasi-steady) and the "
            "seed's R̄ = 1 the blade does not flutter in the range, with elastic or rigid "
            "torsion; the instabilities found need R̄ < 1 or the steady model's missing pitch "
            "damping, and none of them is at 0.195 rad.")
    statements.append(
        "We do not tune anything to 0.195 rad; docs/validation.md discusses what in the seed's "
        "equations cannot be reconstructed (its garbled inflow factor, torsion moment and "
        "precone load).")
    if s.quick:
        statements.append(f"(Quick report: N = {s.modes}; the numbers are not converged.)")
    return lines + ["\n\n".join(statements), ""]
