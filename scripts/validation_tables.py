"""Print the tables of docs/validation.md §3 (the seed's verification case), in Markdown.

    .venv/bin/python scripts/validation_tables.py > /tmp/tables.md
    .venv/bin/python scripts/validation_tables.py --inflow   # the inflow_dynamics tables only

Every number of those tables comes from this script; tests/test_validation_numbers.py pins
the ones the document quotes in its text.
"""

from concurrent.futures import ProcessPoolExecutor
import itertools

import hingeless as h

AERO = ("greenberg", "quasi-steady", "steady")
COUPLING_MODELS = ("axes", "compliance")


BAND = (0.0, 10.0)
"""Frequency band [per rev] of the extra column: leaves out the steady model's 11-25/rev
torsion roots that are unstable at θ = 0."""


def _critical(settings):
    cp = h.critical_pitch("seed-eq15", **settings)
    start = getattr(cp, "unstable_at_start", None) or []
    banded = h.critical_pitch("seed-eq15", **settings, band=BAND) if start else None
    return settings, cp.theta_crit, cp.label, cp.frequency, len(start), banded


def _row(result):
    settings, theta, label, frequency, unstable, banded = result
    text = "none up to 0.6" if theta is None else f"{theta:.4f}"
    mode = "—" if theta is None else label
    freq = "—" if theta is None else f"{frequency:.3f}"
    note = f"{unstable} roots unstable at θ = 0" if unstable else ""
    if banded is None:
        band = ""
    elif banded.theta_crit is None:
        band = "none up to 0.6"
    else:
        band = f"{banded.theta_crit:.4f} ({banded.label}, {banded.frequency:.3f}/rev)"
    return text, mode, freq, note, band


def main():
    grid = []
    for aero, model, coupling, torsion in itertools.product(
            AERO, COUPLING_MODELS, (1.0, 0.5, 0.0), ("elastic", "rigid")):
        if coupling == 1.0 and model == "compliance":
            continue  # identical to "axes" at R̄ = 1
        grid.append(dict(aero=aero, coupling_model=model, coupling=coupling, torsion=torsion))
    convergence = []
    for aero, model, coupling in (("greenberg", "axes", 0.0), ("quasi-steady", "axes", 0.0),
                                  ("greenberg", "compliance", 0.0),
                                  ("quasi-steady", "compliance", 0.0),
                                  ("greenberg", "axes", 0.5), ("quasi-steady", "axes", 0.5)):
        for n in (1, 2, 3, 4, 5, 6, 8, 10):
            convergence.append(dict(aero=aero, coupling_model=model, coupling=coupling, modes=n))
    with ProcessPoolExecutor(2) as pool:
        results = list(pool.map(_critical, grid + convergence))
    table, conv = results[:len(grid)], results[len(grid):]
    print("| aero | coupling_model | R̄ | torsion | θ_crit [rad] | unstable mode | frequency [/rev] | note | θ_crit with --band 0:10 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for result in table:
        s = result[0]
        model = "either" if s["coupling"] == 1.0 else s["coupling_model"]
        print(f"| {s['aero']} | {model} | {s['coupling']:g} | {s['torsion']} | "
              + " | ".join(_row(result)) + " |")
    print()
    print("| model | " + " | ".join(str(n) for n in (1, 2, 3, 4, 5, 6, 8, 10)) + " |")
    print("|---|" + "---|" * 8)
    for k in range(0, len(conv), 8):
        s = conv[k][0]
        name = f"{s['aero']}, {s['coupling_model']}, R̄ = {s['coupling']:g}"
        cells = ["none" if r[1] is None else f"{r[1]:.5f}" for r in conv[k:k + 8]]
        print(f"| {name} | " + " | ".join(cells) + " |")


INFLOW_OPTIONS = ("frozen", "quasi-static", "dynamic")
INFLOW_ROWS = (("seed-eq15", "R̄ = 1", {}), ("seed-eq15", "R̄ = 0, axes", {"coupling": 0.0}),
               ("seed-eq15", "R̄ = 0, compliance",
                {"coupling": 0.0, "coupling_model": "compliance"}),
               ("seed-fig2", "R̄ = 1", {}))
INFLOW_AERO = ("greenberg", "quasi-steady")
RIGID = dict(model="rigid", aero="steady", precone=0.0, drag_coefficient=0.0,
             flap_frequency=1.15, lag_frequency=3.0)
"""The rigid blade of the closed-form collective flap damping (docs/theory.md §8.4)."""


def _inflow_critical(job):
    case, settings, option = job
    cp = h.critical_pitch(case, inflow_dynamics=option, **settings)
    if cp.theta_crit is None:
        return "none up to 0.6"
    return f"{cp.theta_crit:.5f} ({cp.name}, {cp.frequency:.3f}/rev)"


def _rigid_row(theta):
    out = {}
    for option in INFLOW_OPTIONS:
        st = h.stability_at("seed-eq15", theta, inflow_dynamics=option, **RIGID)
        flap = next(r for r in st.roots if r.label == "flap")
        inflow = next((r for r in st.roots if r.label == "inflow"), None)
        out[option] = (flap.real, None if inflow is None else inflow.real, st.equilibrium.inflow)
    return theta, out


def inflow_tables():
    """The two tables of docs/validation.md "Inflow that responds"."""
    jobs = [(case, {"aero": aero, **settings}, option) for aero in INFLOW_AERO
            for case, _, settings in INFLOW_ROWS for option in INFLOW_OPTIONS]
    with ProcessPoolExecutor(2) as pool:
        cells = list(pool.map(_inflow_critical, jobs))
        rigid = list(pool.map(_rigid_row, (0.0, 0.1, 0.2, 0.3)))
    print("| aero | case | coupling | frozen | quasi-static | dynamic |")
    print("|---|---|---|---|---|---|")
    k = 0
    for aero in INFLOW_AERO:
        for case, coupling, _ in INFLOW_ROWS:
            print(f"| {aero} | {case} | {coupling} | " + " | ".join(cells[k:k + 3]) + " |")
            k += 3
    print()
    blade = h.build_equations("seed-eq15", **RIGID).blade
    sa = blade.solidity * blade.lift_slope
    print("| θ [rad] | λ₀ | σ frozen | σ quasi-static | ratio | (u + 1/9)/(u + 1) | "
          "σ dynamic | inflow root |")
    print("|---|---|---|---|---|---|---|---|")
    for theta, out in rigid:
        lam = out["frozen"][2]
        u = 16.0 * lam / sa
        frozen, quasi, dynamic = (out[o][0] for o in INFLOW_OPTIONS)
        print(f"| {theta:g} | {lam:.5f} | {frozen:.5f} | {quasi:.5f} | {quasi / frozen:.5f} | "
              f"{(u + 1 / 9) / (u + 1):.5f} | {dynamic:.5f} | {out['dynamic'][1]:.5f} |")


if __name__ == "__main__":
    import sys

    if "--inflow" in sys.argv[1:]:
        inflow_tables()
    else:
        main()
