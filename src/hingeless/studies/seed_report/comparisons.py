"""The sections that compare models: torsional flexibility, the inflow options, and
Greenberg's aerodynamics against the quasi-steady model."""

from __future__ import annotations

import numpy as np

from .settings import (
    AERO_NAMES, AERO_STYLE, INFLOW_OPTIONS, INFLOW_VARIANTS, SOFT_INPLANE, TIP_NAMES,
    TORSION_VARIANTS, VARIANTS, VARIANT_NAMES
)
from .text import (
    low_branches, number_text, first_of, nearest_index, relative_difference, sweep_note, markdown_table, theta_crit_text,
    theta_crit_value_text, variant_key,
)


def _torsion_compare(flexible, rigid, at: float) -> dict:
    """Lag and flap decay of the flexible against the torsionally rigid blade, over the θ > 0
    that both sweeps reached."""
    lag_f, flap_f = first_of(low_branches(flexible), "lag"), first_of(low_branches(flexible), "flap")
    lag_r, flap_r = first_of(low_branches(rigid), "lag"), first_of(low_branches(rigid), "flap")
    count = min(len(lag_f.theta), len(lag_r.theta))
    theta = np.asarray(lag_f.theta[:count])
    positive = theta > 0
    lag_up = lag_f.real[:count] < lag_r.real[:count]  # more lag damping (σ more negative)
    flap_down = flap_f.real[:count] > flap_r.real[:count]  # less flap damping
    k = nearest_index(theta, at)
    beyond = None  # the θ from which the flap damping stays below the rigid blade's
    if flap_down[-1]:
        start = count - 1
        while start > 0 and flap_down[start - 1]:
            start -= 1
        beyond = float(theta[start])
    return {
        "lag_damping_increased_fraction": float(np.mean(lag_up[positive])),
        "flap_damping_reduced_fraction": float(np.mean(flap_down[positive])),
        "flap_reduced_from_theta": beyond, "theta_end": float(theta[-1]), "at": float(theta[k]),
        "lag_real": float(lag_f.real[k]), "lag_real_rigid": float(lag_r.real[k]),
        "flap_real": float(flap_f.real[k]), "flap_real_rigid": float(flap_r.real[k]),
        "lag_real_end": float(lag_f.real[count - 1]),
        "lag_real_rigid_end": float(lag_r.real[count - 1]),
        "flap_real_end": float(flap_f.real[count - 1]),
        "flap_real_rigid_end": float(flap_r.real[count - 1]),
        "lag_frequency": float(lag_f.frequency[0]), "flap_frequency": float(flap_f.frequency[0]),
    }


def section_torsion(s, r, figures, numbers) -> list:
    """The seed's Results (Fig. 4): torsional flexibility raises the soft in-plane lag
    damping and lowers the flap damping."""
    labels = [f"κ = {k:g}" for k in s.kappas] + ["rigid torsion"]
    rigid = len(labels) - 1
    at = 0.3 if s.theta_stop >= 0.3 else s.theta_stop
    studies = [(SOFT_INPLANE, v) for v in TORSION_VARIANTS] + [(0.1, "R=1")]
    figure, axes = figures.new(2, len(TORSION_VARIANTS), size=(11.0, 6.0))
    record, rows, notes = {}, [], []
    for a in s.aero:
        for lag_stiffness, variant in studies:
            sweeps = [r[("sweep", "torsion", a, lag_stiffness, variant, k)]
                      for k in range(len(labels))]
            notes += [sweep_note(sw).strip() for sw in sweeps if sw.stop is not None]
            entry = {}
            for k, label in enumerate(labels[:-1]):
                entry[label] = _torsion_compare(sweeps[k], sweeps[rigid], at)
                e = entry[label]
                rows.append([AERO_NAMES[a], f"{lag_stiffness:g}", VARIANT_NAMES[variant], label,
                             f"{100 * e['lag_damping_increased_fraction']:.0f} %",
                             f"{100 * e['flap_damping_reduced_fraction']:.0f} %",
                             f"{number_text(e['lag_real'])} / {number_text(e['lag_real_rigid'])}",
                             f"{number_text(e['flap_real'])} / {number_text(e['flap_real_rigid'])}",
                             f"{number_text(e['lag_real_end'])} / {number_text(e['lag_real_rigid_end'])}",
                             f"{number_text(e['flap_real_end'])} / {number_text(e['flap_real_rigid_end'])}"])
            record[f"{a}, lambda_lag={lag_stiffness:g}, {variant}"] = entry
            if lag_stiffness == SOFT_INPLANE:
                column = TORSION_VARIANTS.index(variant)
                for k, label in enumerate(labels):
                    lag = first_of(low_branches(sweeps[k]), "lag")
                    flap = first_of(low_branches(sweeps[k]), "flap")
                    style = {**AERO_STYLE[a], "color": f"C{k}"}
                    tag = f"{label} ({AERO_NAMES[a]})"
                    axes[0, column].plot(lag.theta, lag.real, label=tag, **style)
                    axes[1, column].plot(flap.theta, flap.real, label=tag, **style)
                axes[0, column].set_title(f"Λ2 = {SOFT_INPLANE:g}, {VARIANT_NAMES[variant]}",
                                          fontsize="small")
    for column in range(len(TORSION_VARIANTS)):
        axes[0, column].set_ylabel("lag branch σ [/rev]")
        axes[1, column].set_ylabel("flap branch σ [/rev]")
        axes[1, column].set_xlabel("collective pitch θ [rad]")
    axes[0, 0].legend(fontsize="xx-small")
    link = figures.save(figure, "c1_torsion_damping",
                        "Torsional flexibility: lag and flap decay, soft in-plane seed-eq15")
    numbers["torsion_damping"] = record

    def parts(entries):
        lag = [e["lag_damping_increased_fraction"] > 0.5 for e in entries]
        flap = [e["flap_damping_reduced_fraction"] > 0.5 for e in entries]
        return all(lag), any(lag), all(flap), any(flap)

    def verdict_of(entries):
        lag_all, lag_any, flap_all, flap_any = parts(entries)
        return ("Holds" if lag_all and flap_all else
                "Holds partly" if lag_any or flap_any else "Does not hold")

    def described(entry, label):
        e = entry[label]
        text = (f"{label}: lag damping higher than with rigid torsion at "
                f"{100 * e['lag_damping_increased_fraction']:.0f} % of the θ > 0 "
                f"(σ = {number_text(e['lag_real'])} against {number_text(e['lag_real_rigid'])}/rev at "
                f"θ = {number_text(e['at'], 2)}, {number_text(e['lag_real_end'])} against "
                f"{number_text(e['lag_real_rigid_end'])} at θ = {number_text(e['theta_end'], 2)}), flap damping "
                f"lower at {100 * e['flap_damping_reduced_fraction']:.0f} % (σ = "
                f"{number_text(e['flap_real'])} against {number_text(e['flap_real_rigid'])}/rev at "
                f"θ = {number_text(e['at'], 2)}")
        if e["flap_reduced_from_theta"] is not None:
            text += f"; lower from θ = {number_text(e['flap_reduced_from_theta'], 2)} on"
        return text + ")"

    first = s.aero[0]
    seed_keys = [f"{first}, lambda_lag={SOFT_INPLANE:g}, {v}" for v in ("R=1", "R=0")]
    seed_entries = [record[key][label] for key in seed_keys for label in labels[:-1]]
    verdict = verdict_of(seed_entries)
    verdicts = {"axes": verdict}
    text = [f"**{verdict}** (the seed's coupling model, axes, {AERO_NAMES[first]}, soft "
            f"in-plane blade Λ2 = {SOFT_INPLANE}, θ = 0 to {s.theta_stop} rad)."]
    for key, variant in zip(seed_keys, ("R=1", "R=0")):
        text.append(f"{VARIANT_NAMES[variant]}: "
                    + "; ".join(described(record[key], label) for label in labels[:-1]) + ".")
    lag_all, _, flap_all, flap_any = parts(seed_entries)
    if lag_all and not flap_all:
        starts = [e["flap_reduced_from_theta"] for e in seed_entries]
        text.append("The lag half holds at every pitch; the flap half only in part"
                    + (f": the flap damping is lower with torsional flexibility only from "
                       f"θ = {number_text(min(x for x in starts if x is not None), 2)}–"
                       f"{number_text(max(x for x in starts if x is not None), 2)} rad on, and higher "
                       "below." if all(x is not None for x in starts) else "."))
    compliance_key = f"{first}, lambda_lag={SOFT_INPLANE:g}, R=0 compliance"
    compliance = [record[compliance_key][label] for label in labels[:-1]]
    verdicts["compliance"] = verdict_of(compliance)
    text.append(f"Beside it, the compliance model at R̄ = 0 (where the elastic twist does not "
                f"turn the bending axes): **{verdicts['compliance'].lower()}** — "
                + "; ".join(described(record[compliance_key], label) for label in labels[:-1])
                + ".")
    if parts(seed_entries)[1] and not parts(compliance)[1]:
        text.append("So the added lag damping comes with the bending–torsion structural "
                    "coupling of the axes model (a lag bending moment twists the blade, the "
                    "seed's equivalent pitch–lag coupling), not with the torsional freedom "
                    "alone.")
    stiff = record[f"{first}, lambda_lag=0.1, R=1"]
    text.append(f"The seed's stiff in-plane blade (Λ2 = 0.1, R̄ = 1), for comparison: "
                + "; ".join(described(stiff, label) for label in labels[:-1]) + ".")
    numbers["torsion_damping_verdict"] = verdicts
    return [
        "## The Results' torsional-flexibility claim (Fig. 4): lag and flap damping",
        "",
        "> The soft in-plane lead-lag mode damping is generally increased by torsional "
        "flexibility, while the flap mode damping is reduced. As torsional flexibility "
        "increases, the increase in lead-lag damping would be due to the equivalent kinematic "
        "pitch-lag coupling produced by bending-torsion structural coupling. (seed, Results)",
        "",
        f"![torsion damping]({link})",
        "",
        *markdown_table(["aero", "Λ2", "structural coupling", "torsion", "lag σ lower (θ > 0)",
                 "flap σ higher (θ > 0)", f"lag σ at {at}: flexible / rigid",
                 f"flap σ at {at}: flexible / rigid", "lag σ at the end", "flap σ at the end"],
               rows),
        "",
        "(σ in /rev; the rigid-torsion reference has the same structural coupling.)",
        "",
        " ".join(text) + ("" if not notes else " " + " ".join(dict.fromkeys(notes))),
        "",
    ]


def section_models(s, r, figures, numbers) -> list:
    g, q = "greenberg", "quasi-steady"
    record = {}
    sweep_g, sweep_q = r[("sweep", "fig3", g)], r[("sweep", "fig3", q)]
    steady = (("tip_flap", "tip_flap"), ("tip_lag", "tip_lag"), ("tip_twist", "tip_twist"),
              ("induced_inflow", "inflow"))
    diffs = {k: max(abs(getattr(a.equilibrium, attr) - getattr(b.equilibrium, attr))
                    for a, b in zip(sweep_g, sweep_q))
             for k, attr in steady}
    sizes = {k: max(abs(getattr(a.equilibrium, attr)) for a in sweep_g)
             for k, attr in steady}
    record["max_equilibrium_difference"] = diffs
    record["largest_equilibrium_value"] = sizes
    share_eq = {k: (diffs[k] / sizes[k] if sizes[k] else 0.0) for k in diffs}
    branches_g = low_branches(r[("sweep", "eq15", g, 1.0)])
    branches_q = low_branches(r[("sweep", "eq15", q, 1.0)])
    branch_rows = []
    at = nearest_index(branches_g[0].theta, 0.2)
    for bg, bq in zip(branches_g, branches_q):
        branch_rows.append([bg.name, number_text(bg.real[at]), number_text(bq.real[at]),
                            number_text(bg.frequency[at]), number_text(bq.frequency[at])])
    record["branches_at_0.2"] = [{"name": bg.name, "greenberg": [bg.real[at], bg.frequency[at]],
                                  "quasi_steady": [bq.real[at], bq.frequency[at]]}
                                 for bg, bq in zip(branches_g, branches_q)]
    crit = {key: (r[("critical", "eq15", g, c)].theta_crit,
                  r[("critical", "eq15", q, c)].theta_crit) for key, c in
            (("R=1", 1.0), ("R=0", 0.0))}
    record["theta_crit"] = crit
    histories = {}
    for key in ("fig3", "fig4"):
        rg, rq = r[("simulate", key, g)][0], r[("simulate", key, q)][0]
        count = min(rg.time.size, rq.time.size)
        histories[key] = {TIP_NAMES[k]: float(np.max(np.abs(rg.tip()[k][:count]
                                                            - rq.tip()[k][:count])))
                          for k in ("w", "v", "phi")}
    record["max_history_difference"] = histories
    numbers["models"] = record
    # Relative differences: branches over the whole sweep, θ_crit of every variant, histories
    for entry, bg, bq in zip(record["branches_at_0.2"], branches_g, branches_q):
        count = min(len(bg.real), len(bq.real))
        relative = np.abs(bg.real[:count] - bq.real[:count]) / np.abs(bg.real[:count])
        entry["relative_at_0.2"] = relative_difference(entry["quasi_steady"][0], entry["greenberg"][0])
        entry["largest_relative"] = float(np.max(relative))
        entry["largest_relative_theta"] = float(bg.theta[int(np.argmax(relative))])
    crit_relative = {}
    for variant in VARIANTS:
        cg = r[("critical", "eq15", g, variant_key(variant))].theta_crit
        cq = r[("critical", "eq15", q, variant_key(variant))].theta_crit
        crit_relative[variant] = {"greenberg": cg, "quasi_steady": cq,
                                  "relative": None if cg is None or cq is None
                                  else relative_difference(cq, cg)}
    record["theta_crit_variants"] = crit_relative
    history_size = {}
    for key in ("fig3", "fig4"):
        rg = r[("simulate", key, g)][0]
        history_size[key] = {TIP_NAMES[k]: float(np.max(np.abs(rg.tip_deviation()[k])))
                             for k in ("w", "v", "phi")}
    record["history_deviation_size"] = history_size
    numbers["models"] = record
    worst = max(record["branches_at_0.2"], key=lambda b: b["largest_relative"])
    crit_parts = []
    for variant, c in crit_relative.items():
        if c["relative"] is not None:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: {c['greenberg']:.4f} against "
                              f"{c['quasi_steady']:.4f} rad ({100 * c['relative']:.1f} %)")
        elif c["greenberg"] is None and c["quasi_steady"] is None:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: none in either")
        else:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: "
                              f"{theta_crit_value_text(c['greenberg'], s)} against "
                              f"{theta_crit_value_text(c['quasi_steady'], s)}")
    found = [c["relative"] for c in crit_relative.values() if c["relative"] is not None]
    agree = all((c["greenberg"] is None) == (c["quasi_steady"] is None)
                for c in crit_relative.values())

    def share(k, key):
        size = history_size[key][k]
        return 100 * histories[key][k] / size if size else 0.0

    return [
        "## Greenberg against quasi-steady: where the difference matters",
        "",
        "Every figure above draws both models (Greenberg solid, quasi-steady dashed). "
        "Quasi-steady is Greenberg's C(k) = 1 loads without the rates of the section "
        "velocities (no apparent mass); both have the pitch-rate lift and the quarter-chord "
        "pitch damping.",
        "",
        f"* **Steady deflections** (`seed-fig2`, θ = 0 to {s.theta_stop}): the largest "
        f"differences are {number_text(diffs['tip_flap'])} R in tip w, {number_text(diffs['tip_lag'])} R in "
        f"tip v, {number_text(diffs['tip_twist'])} rad in tip φ and {number_text(diffs['induced_inflow'])} in "
        f"λ, i.e. {100 * share_eq['tip_flap']:.2g} %, {100 * share_eq['tip_lag']:.2g} %, "
        f"{100 * share_eq['tip_twist']:.2g} % and {100 * share_eq['induced_inflow']:.2g} % "
        "of their largest "
        "values" + (" — the same equilibria (the two differ only in rate terms, which vanish "
                    "in a steady state)." if max(share_eq.values()) < 1e-9 else "."),
        f"* **Damping at θ = {number_text(float(branches_g[0].theta[at]), 2)}** (`seed-eq15`, R̄ = 1), "
        "σ [/rev], and the largest relative difference of σ along the sweep:",
        "",
        *markdown_table(["branch (at θ = 0)", "σ Greenberg", "σ quasi-steady", "difference",
                 "ω Greenberg", "ω quasi-steady", "largest σ difference (at θ)"],
                [row[:3] + [f"{100 * e['relative_at_0.2']:.1f} %"] + row[3:]
                 + [f"{100 * e['largest_relative']:.1f} % ({number_text(e['largest_relative_theta'], 2)})"]
                 for row, e in zip(branch_rows, record["branches_at_0.2"])]),
        "",
        f"  The largest relative difference is on the {worst['name']} branch: "
        f"{100 * worst['largest_relative']:.1f} % at θ = "
        f"{number_text(worst['largest_relative_theta'], 2)}.",
        f"* **Critical pitch** (`seed-eq15`): " + "; ".join(crit_parts) + ". "
        + ("The two models find an instability in the same settings"
           + (f", with θ_crit within {100 * max(found):.1f} %." if found else ".")
           if agree else "The models disagree on whether some settings flutter."),
        f"* **Time responses**: the tip histories of Figs. 3 and 4 differ by at most "
        f"{number_text(histories['fig3']['tip_twist'])} / {number_text(histories['fig4']['tip_twist'])} rad "
        f"in φ ({share('tip_twist', 'fig3'):.2g} / {share('tip_twist', 'fig4'):.2g} % of the "
        f"Greenberg deviation) and {number_text(histories['fig3']['tip_lag'])} / "
        f"{number_text(histories['fig4']['tip_lag'])} R in v ({share('tip_lag', 'fig3'):.2g} / "
        f"{share('tip_lag', 'fig4'):.2g} %).",
        "",
    ]


def section_inflow(s, r, figures, numbers) -> list:
    """θ_crit under the three inflow options and the rigid blade's collective flap damping
    against the closed form of docs/theory.md §8.4 (no figure)."""
    record: dict = {"theta_crit": {}, "rigid": {}}
    rows = []
    for a in s.aero:
        for variant in INFLOW_VARIANTS:
            entries = {"frozen": r[("critical", "eq15", a, variant_key(variant))]}
            entries.update({o: r[("critical", "inflow", a, variant, o)]
                            for o in INFLOW_OPTIONS[1:]})
            record["theta_crit"][f"{a}, {variant}"] = {
                o: {"theta_crit": e.theta_crit, "label": e.label, "frequency": e.frequency}
                for o, e in entries.items()}
            rows.append([AERO_NAMES[a], VARIANT_NAMES[variant]]
                        + [theta_crit_text(entries[o]) for o in INFLOW_OPTIONS])
    rigid = r[("inflow", "rigid")]
    gamma, sa = rigid["lock_number"], rigid["solidity_lift_slope"]
    rigid_rows, errors = [], []
    for frozen, quasi, dynamic in zip(*(rigid[o] for o in INFLOW_OPTIONS)):
        u = 16.0 * frozen["inflow"] / sa
        closed = (u + 1.0 / 9.0) / (u + 1.0)
        ratio = quasi["flap"][0] / frozen["flap"][0]
        errors.append(abs(ratio / closed - 1.0))
        record["rigid"][f"{frozen['theta']:g}"] = {
            "induced_inflow": frozen["inflow"], "frozen": frozen["flap"],
            "quasi_static": quasi["flap"],
            "dynamic": dynamic["flap"], "inflow_root": dynamic["inflow_root"],
            "ratio": ratio, "closed_form": closed}
        rigid_rows.append([number_text(frozen["theta"], 2), number_text(frozen["inflow"]), number_text(frozen["flap"][0]),
                           number_text(quasi["flap"][0]), number_text(ratio), number_text(closed),
                           number_text(dynamic["flap"][0]), number_text(dynamic["inflow_root"][0])])
    record["rigid_largest_relative_error"] = max(errors)
    between = all(min(f["flap"][0], q["flap"][0]) <= d["flap"][0] <= max(f["flap"][0],
                                                                         q["flap"][0])
                  for f, q, d in zip(*(rigid[o] for o in INFLOW_OPTIONS)))
    record["rigid_dynamic_between"] = between
    record["rigid_theta_0_exact"] = {"quasi_static": rigid["quasi-static"][0]["flap"][0],
                                     "closed_form": -gamma / 16.0 / 9.0}
    numbers["inflow_dynamics"] = record
    changed = [f"{AERO_NAMES[a]}, {VARIANT_NAMES[v]}" for a in s.aero for v in INFLOW_VARIANTS
               if len({(None if e["theta_crit"] is None else round(e["theta_crit"], 4))
                       for e in record["theta_crit"][f"{a}, {v}"].values()}) > 1]
    return [
        "## Inflow that responds: frozen, quasi-static and dynamic (docs/theory.md §8.4)",
        "",
        "The seed holds the induced inflow at its equilibrium value in the perturbation "
        "(`frozen`, the default). With `quasi-static` the momentum balance follows the thrust "
        "of the blade's motion at once; with `dynamic` the inflow is the Pitt–Peters state "
        "with the apparent mass 8/(3π). The isolated blade is the rotor's collective mode "
        "(all blades in phase). θ_crit [rad] of `seed-eq15` (the Fig. 4 case `seed-fig4` has "
        "its parameters):",
        "",
        *markdown_table(["aero", "coupling"] + [f"`{o}`" for o in INFLOW_OPTIONS], rows),
        "",
        ("The option moves θ_crit in: " + "; ".join(changed) + "."
         if changed else "The option does not move θ_crit in these settings."),
        "",
        f"Collective flap damping of the rigid blade (steady strip theory, no precone, no drag, "
        f"γ = {number_text(gamma, 3)}): σ [/rev] of the flap root, the quasi-static over the frozen one, "
        "and the closed form (u + 1/9)/(u + 1), u = 16λ₀/(σa), of the effective Lock number "
        "(docs/theory.md §8.4); the dynamic flap root and the inflow root beside them:",
        "",
        *markdown_table(["θ [rad]", "λ₀", "σ frozen", "σ quasi-static", "ratio", "closed form",
                 "σ dynamic", "inflow root"], rigid_rows),
        "",
        f"The ratio matches the closed form within {100 * max(errors):.2g} % (exact at θ = 0: "
        f"σ = −γ/144 = {number_text(-gamma / 144.0)}, computed {number_text(rigid['quasi-static'][0]['flap'][0])}; "
        "at θ > 0 the coning and the flap–lag coupling change both roots alike). "
        + ("The dynamic flap damping lies between the two at every θ: the inflow root is "
           "real and slower than the flap mode, so the inflow follows the flap motion only "
           "in part." if between else "The dynamic flap damping is not between the two at "
           "every θ."),
        "",
    ]
