"""The sections that test the seed's six conclusions, each a measured statement with a
figure and a verdict (holds, holds partly, does not hold) computed from the numbers."""

from __future__ import annotations

import numpy as np

from .settings import AERO_NAMES, AERO_STYLE, FIG3, FIG4, SEED_THETA_CRIT, VARIANT_NAMES
from .text import (
    low_branches, crit_level, crit_short, critical_summary, number_text, first_of, nearest_index,
    sweep_note, markdown_table, theta_crit_text, theta_crit_value_text,
)


def section_conclusion4(s, r, figures, numbers) -> list:
    from ...plots import plot_frequency_damping

    figure, axes = figures.new(2, 1, size=(6.4, 6.4))
    rows, record = [], {}
    for a in s.aero:
        sweep = r[("sweep", "eq15", a, 1.0)]
        plot_frequency_damping(sweep, axes=list(axes[:, 0]), label=AERO_NAMES[a],
                               **AERO_STYLE[a])
        branches = low_branches(sweep)
        flap, lag = first_of(branches, "flap"), first_of(branches, "lag")
        nodrag = low_branches(r[("sweep", "nodrag", a)])
        lag_nodrag = first_of(nodrag, "lag")
        low = [k for k, t in enumerate(s.thetas) if t <= 0.1 + 1e-12]
        lag_max_low = {}
        for key in ("fig3", "fig4"):
            other = first_of(low_branches(r[("sweep", key, a)]), "lag")
            lag_max_low[key] = float(np.max(other.real[low])) if other is not None else None
        lag_max_low["eq15"] = float(np.max(lag.real[low]))
        plain = first_of(low_branches(r[("sweep", "noprecone", a)]), "lag")
        lag_max_low["fig3 without precone"] = float(np.max(plain.real))
        lag_max_low["fig3 flap share at 0"] = float(
            first_of(low_branches(r[("sweep", "fig3", a)]), "lag").fractions[0, 1])
        flap_s, lag_s = flap.eigenvalues[0], lag.eigenvalues[0]
        flap_zeta = -flap_s.real / abs(flap_s)
        lag_zeta = -lag_s.real / abs(lag_s)
        record[a] = {
            "flap_real": flap_s.real, "flap_frequency": flap_s.imag, "flap_damping_ratio":
            flap_zeta, "lag_real": lag_s.real, "lag_frequency": lag_s.imag,
            "lag_damping_ratio": lag_zeta, "ratio": flap_zeta / lag_zeta,
            "lag_real_without_drag": lag_nodrag.eigenvalues[0].real if lag_nodrag else None,
            "lag_max_real_to_0.1": lag_max_low,
        }
        rows.append([AERO_NAMES[a], number_text(flap_s.real), number_text(flap_zeta), number_text(lag_s.real),
                     number_text(lag_zeta), number_text(record[a]["lag_real_without_drag"])])
    link = figures.save(figure, "c4_frequency_damping",
                        "Frequency and real part of the branches, seed-eq15 (R̄ = 1)")
    numbers["conclusion4"] = record
    first = record[s.aero[0]]
    heavily = first["ratio"] > 10 and first["lag_real"] < 0
    by_drag = (first["lag_real_without_drag"] is not None
               and abs(first["lag_real_without_drag"]) < 0.5 * abs(first["lag_real"]))
    unstable_low = {k: v for k, v in first["lag_max_real_to_0.1"].items()
                    if k in _CASE_NAMES and v is not None and v > 0}
    verdict = ("Holds" if heavily and by_drag and not unstable_low else
               "Holds partly" if heavily else "Does not hold")
    text = (f"**{verdict}.** At θ = 0 ({AERO_NAMES[s.aero[0]]}) the flap mode has damping "
            f"ratio {number_text(first['flap_damping_ratio'], 3)} and the lag mode "
            f"{number_text(first['lag_damping_ratio'], 3)}, {number_text(first['ratio'], 3)} times less. "
            f"Without profile drag the lag real part at θ = 0 is "
            f"{number_text(first['lag_real_without_drag'])}/rev instead of {number_text(first['lag_real'])}/rev: "
            + ("the lag damping is the drag's." if by_drag else
               "the lag damping is not mainly the drag's."))
    if unstable_low:
        cases = ", ".join(f"`{_CASE_NAMES[k]}` (largest σ = {number_text(v)}/rev)"
                          for k, v in unstable_low.items())
        text += (f" But the lag mode is not always stable at low pitch: it is unstable "
                 f"somewhere in θ ≤ 0.1 rad for {cases}.")
        if "fig3" in unstable_low:
            plain = first["lag_max_real_to_0.1"]["fig3 without precone"]
            share = first["lag_max_real_to_0.1"]["fig3 flap share at 0"]
            text += (f" That blade is preconed (β_pc = 0.05): its lag branch holds "
                     f"{100 * share:.0f} % flap kinetic energy already at θ = 0, and without "
                     f"the precone its largest lag σ for θ ≤ 0.1 is {number_text(plain)}/rev"
                     + (" — the precone is the cause (see conclusion 3)." if plain <= 0 else
                        "."))
    return [
        "## Conclusion 4: flap heavily, lag lightly damped at low pitch",
        "",
        "> For low-pitch angles, the flap mode is highly damped because of external forces, "
        "such as aerodynamic forces. Meanwhile, the lead-lag damping is very small, but it is "
        "always stable because of small aerodynamic drag forces associated with a lead-lag "
        "velocity. (seed)",
        "",
        f"![frequency and damping]({link})",
        "",
        *markdown_table(["aero", "flap σ [/rev]", "flap ζ", "lag σ [/rev]", "lag ζ",
                 "lag σ without drag [/rev]"], rows),
        "",
        text,
        "",
    ]


_CASE_NAMES = {"fig3": FIG3[0], "fig4": FIG4[0], "eq15": "seed-eq15"}


def section_conclusion5(s, r, figures, numbers) -> list:
    figure, axes = figures.new(2, 1, size=(6.4, 5.6))
    record, rows = {}, []
    marks = [t for t in (0.0, 0.1, 0.2, 0.3, 0.4) if t <= s.theta_stop + 1e-12]
    for a in s.aero:
        for coupling, color in ((1.0, "C0"), (0.0, "C3"), ("R=0 compliance", "C2")):
            sweep = r[("sweep", "eq15", a, coupling)]
            name = coupling if isinstance(coupling, str) else f"R={coupling:g}"
            lag = first_of(low_branches(sweep), "lag")
            flap_share = lag.fractions[:, 1] + lag.fractions[:, 2]
            label = f"{AERO_NAMES[a]}, {VARIANT_NAMES[name]}"
            axes[0, 0].plot(lag.theta, flap_share, color=color, label=label, **AERO_STYLE[a])
            axes[1, 0].plot(lag.theta, lag.real, color=color, label=label, **AERO_STYLE[a])
            crit = r[("critical", "eq15", a, coupling)]
            picks = [nearest_index(lag.theta, t) for t in marks]
            record[f"{a}, {name}"] = {
                "stop": sweep.stop,
                "theta": [float(lag.theta[k]) for k in picks],
                "lag_branch_other_share": [float(flap_share[k]) for k in picks],
                "lag_branch_real": [float(lag.real[k]) for k in picks],
                "theta_crit": crit.theta_crit, "label": crit.label,
            }
            rows.append([label] + [f"{100 * flap_share[k]:.1f} %" for k in picks]
                        + [theta_crit_text(crit)])
    axes[0, 0].set_ylabel("flap + torsion share of the\nlag branch's kinetic energy")
    axes[1, 0].set_ylabel("lag branch σ [/rev]")
    axes[1, 0].axhline(0.0, color="0.4", linewidth=0.8)
    axes[1, 0].set_xlabel("collective pitch θ [rad]")
    axes[0, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c5_coupling", "Coupling of the lag branch with pitch, seed-eq15")
    numbers["conclusion5"] = record
    first_full = record.get(f"{s.aero[0]}, R=1")
    first_none = record.get(f"{s.aero[0]}, R=0")
    first_compliance = record.get(f"{s.aero[0]}, R=0 compliance")
    grows = all(np.diff(first_full["lag_branch_other_share"]) > 0)
    lag_unstable_full = first_full["theta_crit"] is not None and first_full["label"] == "lag"
    verdict = "Holds" if grows and lag_unstable_full else "Holds partly" if grows else \
        "Does not hold"
    text = (f"**{verdict}.** The flap–lag coupling grows with pitch: the share of flap and "
            f"torsion in the lag branch's kinetic energy rises from "
            f"{100 * first_full['lag_branch_other_share'][0]:.1f} % at θ = 0 to "
            f"{100 * first_full['lag_branch_other_share'][-1]:.1f} % at θ = {marks[-1]} rad "
            f"(R̄ = 1, {AERO_NAMES[s.aero[0]]}).")
    if not lag_unstable_full:
        text += (f" With full structural coupling (R̄ = 1) that coupling *damps* the lag "
                 f"branch (σ from {number_text(first_full['lag_branch_real'][0])} to "
                 f"{number_text(first_full['lag_branch_real'][-1])}/rev): the lag mode borrows the "
                 "flap mode's aerodynamic damping.")
    for entry, words in ((first_none, "With R̄ = 0 in the axes model (the collective does "
                          "not turn the bending axes, the elastic twist still does)"),
                         (first_compliance, "With R̄ = 0 in the compliance model (no "
                          "structural flap–lag coupling)")):
        if entry["theta_crit"] is not None:
            text += (f" {words} the lag branch's flap + torsion share is "
                     f"{100 * entry['lag_branch_other_share'][-1]:.1f} % at θ = "
                     f"{number_text(entry['theta'][-1], 2)} and a {entry['label']} root goes unstable "
                     f"at θ = {entry['theta_crit']:.4f} rad: pitch does cause an instability "
                     "there.")
        else:
            text += f" {words} no root crosses in the search range."
    notes = [sweep_note(r[("sweep", "eq15", a, c)]).strip() for a in s.aero
             for c in (1.0, 0.0, "R=0 compliance")]
    text += "".join(f" {n}" for n in dict.fromkeys(notes) if n)
    return [
        "## Conclusion 5: coupling and instability grow with pitch",
        "",
        "> By increasing the blade pitch angle, the coupling between the flap and lead-lag "
        "increases; this event may cause instability. (seed)",
        "",
        f"![coupling]({link})",
        "",
        *markdown_table(["model"] + [f"θ = {t}" for t in marks] + ["θ_crit [rad]"], rows),
        "",
        "(flap + torsion share of the kinetic energy of the branch that is the lag mode at "
        "θ = 0)",
        "",
        text,
        "",
    ]


def section_conclusion1(s, r, figures, numbers) -> list:
    from ...plots import plot_critical_pitch

    labels = [f"κ = {k:g}" for k in s.kappas] + ["rigid torsion"]
    record = {"theta_crit": {}}
    # θ_crit against the torsion frequency
    frequencies = [r[("frequency", k)] for k in range(len(s.kappas))]
    crit_figure, crit_axes = figures.new()
    crit_rows = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            values = {}
            for k, label in enumerate(labels):
                result = r[("critical", "kappa", a, coupling, k)]
                record["theta_crit"].setdefault(f"{a}, R={coupling:g}", {})[label] = \
                    critical_summary(result)
                if k < len(frequencies) and frequencies[k] is not None:
                    values[frequencies[k]] = result.theta_crit
            plot_critical_pitch(values, ax=crit_axes[0, 0], xlabel="first torsion frequency "
                                "in vacuo [/rev]", label=f"{AERO_NAMES[a]}, R̄ = {coupling:g}",
                                none_value=s.search[1], **AERO_STYLE[a])
            crit_rows.append([AERO_NAMES[a], f"{coupling:g}"] + [
                theta_crit_text(r[("critical", "kappa", a, coupling, k)])
                for k in range(len(labels))])
    crit_link = figures.save(crit_figure, "c1_theta_crit_torsion",
                             "Critical pitch against the torsion frequency, seed-eq15")
    record["torsion_frequencies"] = dict(zip(labels, frequencies))
    numbers["conclusion1"] = record

    # Direction of θ_crit with torsion stiffness (flexible → rigid), per series
    trends = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            series = record["theta_crit"][f"{a}, R={coupling:g}"]
            found = [series[label]["theta_crit"] for label in labels]
            high = [s.search[1] + 1.0 if v is None else v for v in found]
            if all(v is None for v in found):
                trend = "no instability for any torsion stiffness"
            elif all(np.diff(high) >= 0):
                trend = "stiffer torsion raises θ_crit (stabilizes)"
            elif all(np.diff(high) <= 0):
                trend = "stiffer torsion lowers θ_crit (destabilizes)"
            else:
                trend = "θ_crit is not monotonic in the torsion stiffness"
            trends.append(f"{AERO_NAMES[a]}, R̄ = {coupling:g}: {trend} ("
                          + ", ".join(f"{crit_short(v, s)} with {label}"
                                      for v, label in zip(found, labels)) + ")")
    crit_text = ("The seed's conclusion 1 (\"for low values of rotating speed, the stability "
                 "will occur by increasing a torsion frequency\") is garbled; we read it as a "
                 "statement on how θ_crit depends on the torsion frequency. Measured: "
                 + "; ".join(trends) + ".")
    kinds = {trend.split(": ", 1)[1].split(" (")[0] for trend in trends}
    verdict = ("Holds" if kinds == {"stiffer torsion raises θ_crit (stabilizes)"} else
               "Holds partly" if "stiffer torsion raises θ_crit (stabilizes)" in kinds else
               "Does not hold")
    crit_text = f"**{verdict}.** " + crit_text + (
        " The direction depends on the coupling and the aerodynamic model." if len(kinds) > 1
        else "")
    notes = "".join(sweep_note(r[("critical", "kappa", a, c, k)]) for a in s.aero
                    for c in (1.0, 0.0) for k in range(len(labels)))
    return [
        "## Conclusion 1: the torsion frequency and the critical pitch",
        "",
        "> For low values of rotating speed, the stability will occur by increasing a torsion "
        "frequency. However, for higher torsion, frequency will make the system stable. (seed, "
        "conclusion 1)",
        "",
        f"![θ_crit against torsion frequency]({crit_link})",
        "",
        *markdown_table(["aero", "R̄ (axes)"] + labels, crit_rows),
        "",
        "In-vacuo first torsion frequency: " + ", ".join(
            f"{label}: {number_text(f)}/rev" for label, f in zip(labels, frequencies)) + ".",
        "",
        crit_text + notes,
        "",
    ]


def section_conclusion2(s, r, figures, numbers) -> list:
    from ...plots import plot_convergence

    figure, axes = figures.new()
    record, rows = {}, []
    statements = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            values = {m: r[("critical", "modes", a, coupling, m)].theta_crit
                      for m in s.convergence_modes}
            key = f"{a}, R={coupling:g}"
            record[key] = values
            rows.append([AERO_NAMES[a], f"{coupling:g}"] + [
                theta_crit_value_text(values[m], s) for m in s.convergence_modes])
            if any(v is not None for v in values.values()):
                plot_convergence(values, ax=axes[0, 0], label=f"{AERO_NAMES[a]}, R̄ = "
                                 f"{coupling:g}", **AERO_STYLE[a])
            last = values[s.convergence_modes[-1]]
            if last is None:
                statements.append(f"{AERO_NAMES[a]}, R̄ = {coupling:g}: no instability for "
                                  f"any N" if all(v is None for v in values.values()) else
                                  f"{AERO_NAMES[a]}, R̄ = {coupling:g}: the instability "
                                  "depends on N")
                continue
            # θ_crit = 0 (unstable from the start of the range): the error is absolute.
            errors = {m: (None if v is None else abs(v - last) / last if last else
                          abs(v - last)) for m, v in values.items()}
            needed = next((m for m in s.convergence_modes
                           if all(errors[k] is not None and errors[k] <= 0.005
                                  for k in s.convergence_modes if k >= m)), None)
            record[key + " needed"] = needed
            record[key + " error N=1"] = errors[s.convergence_modes[0]]
            statements.append(
                f"{AERO_NAMES[a]}, R̄ = {coupling:g}: within 0.5 % of N = "
                f"{s.convergence_modes[-1]} from N = {needed}; N = 1 is off by "
                f"{number_text(100 * errors[s.convergence_modes[0]], 2) if errors[s.convergence_modes[0]] is not None else '—'} %")
    axes[0, 0].axhline(SEED_THETA_CRIT, color="0.3", linewidth=0.8, linestyle=":",
                       label="seed: 0.195 rad")
    axes[0, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c2_convergence", "Critical pitch against the number of modes, "
                        "seed-eq15")
    numbers["conclusion2"] = record
    needs = [v for k, v in record.items() if k.endswith("needed") and v is not None]
    six = all(n <= 6 for n in needs) if needs else False
    verdict = ("Holds" if six else "Does not hold") if needs else "Not measurable"
    return [
        "## Conclusion 2: the number of modes",
        "",
        "> The order of accuracy is a function of the number of mode shapes … selection of "
        "six mode shapes seems to be enough, but for less mode shapes, it may obtain "
        "incorrect results. (seed)",
        "",
        f"![θ_crit against N]({link})",
        "",
        *markdown_table(["aero", "R̄"] + [f"N = {m}" for m in s.convergence_modes], rows),
        "",
        f"**{verdict}.** " + "; ".join(statements) + ".",
        "",
    ]


def section_conclusion3(s, r, figures, numbers) -> list:
    from ...plots import plot_critical_pitch

    figure, axes = figures.new(2, 1, size=(6.4, 6.0))
    record, rows = {}, []
    for a in s.aero:
        values = {p: r[("critical", "precone", a, p)].theta_crit for p in s.precones}
        plot_critical_pitch(values, ax=axes[0, 0], xlabel="precone β_pc [rad]",
                            label=AERO_NAMES[a], none_value=s.search[1], **AERO_STYLE[a])
        tips = {p: r[("equilibria", "precone", a, p)] for p in s.precones}
        axes[1, 0].plot(s.precones, [tips[p][1].tip_flap for p in s.precones], marker="o",
                        label=f"tip w at θ = 0.2 ({AERO_NAMES[a]})", **AERO_STYLE[a])
        base = r[("equilibria", "precone", a)]
        record[a] = {
            "theta_crit": values,
            "labels": {p: r[("critical", "precone", a, p)].label for p in s.precones},
            "frequencies": {p: r[("critical", "precone", a, p)].frequency for p in s.precones},
            "tip_flap_theta_0.2": {p: tips[p][1].tip_flap for p in s.precones},
            "dw_dprecone": (tips[s.precones[-1]][1].tip_flap - tips[s.precones[0]][1].tip_flap)
            / (s.precones[-1] - s.precones[0]),
            "dw_dtheta": (base[2].tip_flap - base[1].tip_flap) / 0.05,
        }
        rows.append([AERO_NAMES[a]] + [theta_crit_text(r[("critical", "precone", a, p)])
                                        for p in s.precones])
    axes[1, 0].set_xlabel("precone β_pc [rad]")
    axes[1, 0].set_ylabel("tip flap w [R]")
    axes[1, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c3_precone", "Precone: critical pitch and tip deflection, "
                        "seed-eq15")
    numbers["conclusion3"] = record
    first = record[s.aero[0]]
    found = {p: v for p, v in first["theta_crit"].items() if v is not None}
    base_crit = first["theta_crit"][s.precones[0]]
    strongest = max(s.precones)
    lowered = (first["theta_crit"][strongest] is not None
               and (base_crit is None or first["theta_crit"][strongest] < base_crit))
    large = abs(first["dw_dprecone"]) > abs(first["dw_dtheta"])
    verdict = "Holds" if lowered and large else "Holds partly" if lowered or large else \
        "Does not hold"
    text = (f"**{verdict}.** ({AERO_NAMES[s.aero[0]]}, R̄ = 1) ")
    if lowered:
        reference = crit_level(base_crit, s)
        text += (f"θ_crit falls from {reference} at β_pc = {s.precones[0]:g} to "
                 f"{first['theta_crit'][strongest]:.4f} rad at β_pc = {strongest:g} "
                 f"({first['labels'][strongest]} root at {number_text(first['frequencies'][strongest])}"
                 "/rev)" + (": a few hundredths of a radian of precone do what no collective "
                            "pitch in the range does. " if base_crit is None else
                            f": {strongest:g} rad of precone lower θ_crit by "
                            f"{base_crit - first['theta_crit'][strongest]:.4f} rad. "))
    elif found:
        text += "Precone does not lower the critical pitch in the range studied. "
    text += (f"At θ = 0.2 rad the tip flap deflection changes by "
             f"{number_text(first['dw_dprecone'])} R per rad of precone against "
             f"{number_text(first['dw_dtheta'])} R per rad of collective: "
             + ("precone moves the tip more." if large else "collective moves the tip more."))
    return [
        "## Conclusion 3: precone against collective pitch",
        "",
        "> Increasing the Pricon angle is more effective than raising the collective pitching "
        "angle in instability appearances. Involving a small amount of the Pricon angle may "
        "cause large displacements in a rotating blade. (seed)",
        "",
        f"![precone]({link})",
        "",
        *markdown_table(["aero"] + [f"β_pc = {p:g}" for p in s.precones], rows),
        "",
        "(θ_crit [rad] of seed-eq15 with the precone changed)",
        "",
        text,
        "",
    ]


def section_conclusion6(s, r, figures, numbers) -> list:
    from ...plots import plot_critical_pitch

    figure, axes = figures.new()
    record, rows = {}, []
    statements = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            results = {d: r[("critical", "drag", a, coupling, d)] for d in s.drags}
            values = {d: res.theta_crit for d, res in results.items()}
            key = f"{a}, R={coupling:g}"
            record[key] = {"theta_crit": values,
                           "labels": {d: res.label for d, res in results.items()}}
            rows.append([AERO_NAMES[a], f"{coupling:g}"] + [theta_crit_text(results[d])
                                                            for d in s.drags])
            if any(v is not None for v in values.values()):
                plot_critical_pitch(values, ax=axes[0, 0], xlabel="profile drag "
                                    "coefficient cd0", label=f"{AERO_NAMES[a]}, R̄ = "
                                    f"{coupling:g}", none_value=s.search[1], **AERO_STYLE[a])
            found = [values[d] for d in s.drags]
            if any(v is not None for v in found):
                # "No instability in the range" ranks above every θ_crit found.
                high = [s.search[1] + 1.0 if v is None else v for v in found]
                rising = bool(all(np.diff(high) >= 0) and high[-1] > high[0])
                record[key]["rising"] = rising
                label = ", ".join(f"{results[d].label or 'none'} at cd0 = {d:g}"
                                  for d in s.drags)
                statements.append(
                    f"{AERO_NAMES[a]}, R̄ = {coupling:g} (unstable mode: {label}): θ_crit "
                    f"{'rises' if rising else 'does not rise steadily'} from "
                    f"{crit_level(found[0], s)} to "
                    f"{crit_level(found[-1], s)} as cd0 goes from "
                    f"{s.drags[0]:g} to {s.drags[-1]:g}")
    link = figures.save(figure, "c6_drag", "Critical pitch against profile drag, seed-eq15")
    numbers["conclusion6"] = record
    rising = [v["rising"] for v in record.values() if "rising" in v]
    verdict = ("Holds" if all(rising) else "Holds partly" if any(rising) else "Does not hold") \
        if rising else "Not measurable"
    reason = ""
    if rising and not all(rising):
        reason = (" Profile drag damps lag motion (a lag force −(γ/6)(cd0/a)·2U_T·v̇, "
                  "docs/theory.md §7.4); where θ_crit does not rise, the unstable mode is not "
                  "a lag mode, or the drag's steady lag deflection changes the coupling.")
    elif rising and all(rising):
        reason = (" Profile drag adds the lag damping force −(γ/6)(cd0/a)·2U_T·v̇ "
                  "(docs/theory.md §7.4), the seed's mechanism; every instability found here "
                  "is delayed by it.")
    if any(v["theta_crit"].get(s.drags[0]) == s.search[0] for v in record.values()):
        reason += (f" A θ_crit of exactly {s.search[0]:g} means a root that is neutral at "
                   f"θ = {s.search[0]:g} without drag and unstable as soon as θ grows.")
    return [
        "## Conclusion 6: drag stabilizing",
        "",
        "> The increasing of drag forces will cause the stability of the rotating blade "
        "because of the increase in the drag forces in the damping matrices. (seed)",
        "",
        f"![drag]({link})",
        "",
        *markdown_table(["aero", "R̄"] + [f"cd0 = {d:g}" for d in s.drags], rows),
        "",
        f"**{verdict}.** " + "; ".join(statements) + "." + reason,
        "",
    ]
