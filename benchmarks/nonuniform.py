"""Cost per point of a nonuniform blade against the uniform one, as a ratio measured in one run.

Cases: ``examples/seed-eq15-si.toml`` (the seed's uniform blade in SI units) and
``examples/hingeless-nonuniform.toml`` (the illustrative nonuniform blade: taper, stiff root,
root cutout, pretwist, cg offset). While the package refuses pretwist and offsets, the
nonuniform case is that blade's table without the ``twist`` and ``cg_offset`` columns (it is
still tapered, with a root cutout). Both with N = 6 modes and the same options (Greenberg,
momentum inflow). A point is one continuation step of a 61-point collective sweep, θ = 0 to
0.3 rad: the equilibrium (Newton), the linearization and the eigen-analysis. The two sweeps
are timed interleaved, best of 7, so that both see the same machine load; so is one exact
linearization (the jet pass), and the Newton iterations of the sweeps are counted (a blade
that deforms differently may take a few more).

Target (issue 8): a nonuniform blade costs no more per point than the uniform one (ratio ≤
1.1, the run-to-run scatter of this measurement on a shared machine).
Run: ``.venv/bin/python benchmarks/nonuniform.py`` (prints one JSON object).
"""

from __future__ import annotations

import csv
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import hingeless as h
from hingeless.analyses.stability import sweep
from hingeless.errors import ParameterError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _nonuniform_case(folder: Path):
    """The example blade, or its table without pretwist and offset while those are refused."""
    path = EXAMPLES / "hingeless-nonuniform.toml"
    try:
        return h.load_case(str(path)), "full table"
    except ParameterError as exc:
        if "not supported yet" not in str(exc):
            raise
    rows = [row for row in csv.reader((EXAMPLES / "hingeless-nonuniform-sections.csv").open())
            if row and not row[0].startswith("#")]
    keep = [k for k, name in enumerate(rows[0]) if name not in ("twist", "cg_offset")]
    with (folder / "sections.csv").open("w", newline="") as handle:
        csv.writer(handle).writerows([[row[k] for k in keep] for row in rows])
    text = path.read_text().replace('sections = "hingeless-nonuniform-sections.csv"',
                                    'sections = "sections.csv"')
    (folder / "case.toml").write_text(text)
    return h.load_case(str(folder / "case.toml")), "without twist and cg_offset (refused)"


def main():
    thetas = np.linspace(0.0, 0.3, 61)
    with tempfile.TemporaryDirectory() as folder:
        nonuniform, variant = _nonuniform_case(Path(folder))
        cases = {"uniform": h.load_case(str(EXAMPLES / "seed-eq15-si.toml")),
                 "nonuniform": nonuniform}
        equations = {name: h.build_equations(case, modes=6) for name, case in cases.items()}
        for eqs in equations.values():
            sweep(eqs, thetas)  # warm the caches (mode tables, quadrature)
        best = {name: np.inf for name in equations}
        for _ in range(7):
            for name, eqs in equations.items():
                start = time.perf_counter()
                sweep(eqs, thetas)
                best[name] = min(best[name], time.perf_counter() - start)
        # one exact linearization (the jet pass that dominates a point), interleaved too
        linearization = {name: np.inf for name in equations}
        for _ in range(7):
            for name, eqs in equations.items():
                q = np.zeros(eqs.size)
                start = time.perf_counter()
                for _ in range(20):
                    eqs.linearize(q, 0.2, 0.05)
                linearization[name] = min(linearization[name],
                                          (time.perf_counter() - start) / 20)
        iterations = {name: int(sum(st.equilibrium.iterations for st in sweep(eqs, thetas)))
                      for name, eqs in equations.items()}
    per_point = {name: seconds / len(thetas) for name, seconds in best.items()}
    result = {
        "points": len(thetas),
        "modes": 6,
        "nonuniform_variant": variant,
        "per_point_seconds": per_point,
        "nonuniform_over_uniform": per_point["nonuniform"] / per_point["uniform"],
        "linearization_seconds": linearization,
        "linearization_ratio": linearization["nonuniform"] / linearization["uniform"],
        "newton_iterations": iterations,
        "target": {"nonuniform_over_uniform": 1.1},
    }
    json.dump(result, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0 if result["nonuniform_over_uniform"] <= 1.1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
