"""Figures and numbers of the example nonuniform blade (examples/hingeless-soft-inplane.toml).

    PYTHONPATH=src .venv/bin/python scripts/example_blade_figures.py [--variant NAME]

writes into docs/figures/

* ``campbell-soft-inplane.png``: its Campbell diagram in vacuo (s = Ω/Ω₀ = 0 to 1.2);
* ``campbell-soft-inplane-air.png``: the same in air at θ = 0.2 rad;
* ``stability-soft-inplane.png``: frequencies and real parts against θ = 0 to 0.4 rad at the
  nominal speed (Greenberg, momentum inflow, N = 10);

and prints, in Markdown, the in-vacuo frequencies at the nominal speed (package, N = 10 and
20, and the finite-element oracle of tests/reference_beam.py about the undeformed state),
the critical pitch in 0–0.6 rad and the reference scales. ``--variant full`` (the default)
is the example as shipped; ``--variant no-offset`` drops its ``cg_offset`` column,
``--variant untwisted`` also its ``twist``, for a package that does not take them yet (the
figures then get the variant in their names). The numbers of docs/campbell.md, "An example
nonuniform blade", come from this script.
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hingeless as h  # noqa: E402
from hingeless.analyses.stability import state_matrix  # noqa: E402
from hingeless.plots import plot_campbell, plot_frequency_damping  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "hingeless-soft-inplane.toml"
TABLE = ROOT / "examples" / "hingeless-soft-inplane-sections.csv"
FIGURES = ROOT / "docs" / "figures"
DROPS = {"full": (), "no-offset": ("cg_offset",), "untwisted": ("cg_offset", "twist")}
sys.path.insert(0, str(ROOT / "tests"))


def _case(variant: str, folder: Path):
    """The example case (or a variant without some columns) and its section table."""
    rows = [row for row in csv.reader(TABLE.open()) if row and not row[0].startswith("#")]
    keep = [k for k, name in enumerate(rows[0]) if name not in DROPS[variant]]
    rows = [[row[k] for k in keep] for row in rows]
    table = {name: np.array([float(row[k]) for row in rows[1:]])
             for k, name in enumerate(rows[0])}
    if not DROPS[variant]:
        return h.load_case(str(EXAMPLE)), table
    with (folder / "sections.csv").open("w", newline="") as handle:
        csv.writer(handle).writerows(rows)
    text = EXAMPLE.read_text().replace(f'sections = "{TABLE.name}"', 'sections = "sections.csv"')
    (folder / "case.toml").write_text(text)
    return h.load_case(str(folder / "case.toml")), table


def _undeformed(case, modes: int) -> np.ndarray:
    """In-vacuo frequencies of the package's linearization about q = 0 at θ = 0 [per rev]."""
    eqs = h.build_equations(case, vacuum=True, modes=modes)
    roots = np.linalg.eigvals(state_matrix(*eqs.linearize(np.zeros(eqs.size), 0.0, 0.0)))
    return np.sort(roots.imag[roots.imag > 0])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", choices=sorted(DROPS), default="full")
    args = parser.parse_args(argv)
    suffix = "" if args.variant == "full" else f"-{args.variant}"
    with tempfile.TemporaryDirectory() as folder:
        case, table = _case(args.variant, Path(folder))
        case = case.replace(modes=10)

        vacuum = h.campbell(case, np.linspace(0.0, 1.2, 25))
        drawn = plot_campbell(vacuum)
        drawn["branches"][0].axes.set_title(f"{case.name}: in vacuo")
        drawn["branches"][0].figure.savefig(FIGURES / f"campbell-soft-inplane{suffix}.png",
                                            dpi=110, bbox_inches="tight")
        plt.close("all")
        air = h.campbell(case, np.linspace(0.0, 1.2, 25), theta=0.2)
        drawn = plot_campbell(air)
        drawn["branches"][0].axes.set_title(f"{case.name}: in air, θ = 0.2 rad")
        drawn["branches"][0].figure.savefig(FIGURES / f"campbell-soft-inplane{suffix}-air.png",
                                            dpi=110, bbox_inches="tight")
        plt.close("all")

        thetas = np.linspace(0.0, 0.4, 41)
        results = h.stability_sweep(case, thetas)
        drawn = plot_frequency_damping(results, max_frequency=7.0)
        drawn["frequency"][0].axes.set_title(f"{case.name}: stability against θ")
        drawn["frequency"][0].figure.savefig(FIGURES / f"stability-soft-inplane{suffix}.png",
                                             dpi=110, bbox_inches="tight")
        plt.close("all")
        critical = h.critical_pitch(case, 0.0, 0.6)

        import reference_beam as rb

        rotor = case.rotor
        blade = rb.sections_blade(table, precone=case.blade.precone)
        oracle = rb.extrapolated(blade, rotor_speed=rotor.rotor_speed, count=8)
        undeformed = {n: _undeformed(case, n)[:8] for n in (10, 20)}
        equilibrium = sorted(r.frequency for r in h.frequencies(case, 0.0, vacuum=True,
                                                                modes=20))[:8]

    print(f"## {case.name} ({args.variant})\n")
    print("reference scales: " + ", ".join(f"{k} = {v:.6g}" for k, v in rotor.to_dict().items()))
    print(f"Λ1 = {case.blade.lambda_flap:.5g}, Λ2 = {case.blade.lambda_lag:.5g}, "
          f"κ = {case.blade.kappa:.5g}, γ = {case.blade.lock_number:.4g}, "
          f"σ = {case.blade.solidity:.4g}\n")
    print("In vacuo at θ = 0, nominal speed [per rev]: about the undeformed blade (oracle;"
          " package N = 10, 20) and about the package's equilibrium (N = 20; the precone"
          " bends it)\n")
    print("| mode | oracle | N = 10 | N = 20 | equilibrium, N = 20 |\n|---|---|---|---|---|")
    for label, f, a, b, c in zip(oracle.label, oracle.frequency, undeformed[10],
                                 undeformed[20], equilibrium):
        print(f"| {label} | {f:.6f} | {a:.6f} | {b:.6f} | {c:.6f} |")
    print(f"\nθ_crit in 0–0.6 rad: {critical.theta_crit} ({critical.label}, "
          f"{critical.frequency} /rev)" if critical.theta_crit is not None
          else "\nno critical pitch in 0–0.6 rad")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
