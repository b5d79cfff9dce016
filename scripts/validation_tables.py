"""Print the tables of docs/validation.md §3 (the seed's verification case), in Markdown.

    .venv/bin/python scripts/validation_tables.py > /tmp/tables.md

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


if __name__ == "__main__":
    main()
