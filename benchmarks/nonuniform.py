"""Cost per operating point of a nonuniform blade against the uniform one, in one run.

The 61-point θ sweep (0–0.3 rad, continuation + linearization + eigen-analysis per point,
``stability.sweep``) of ``seed-eq15`` (N = 6, Greenberg) and of the same reference values
with a section table: (a) a table of ones (the uniform blade through the node arrays),
(b) a tapered blade with a root cutout, (c) the same with a centre-of-mass and an
aerodynamic-centre offset and a linear pretwist, (d) a table with two interior stations (the
composite quadrature, the same 40 nodes in three panels); the exact jet linearization alone
(``BladeEquations.linearization`` at one point); and a lockstep grid sweep
(``sweeps.eigen_points``: a 4 × 4 grid over ``lambda_lag`` × ``coupling``, one chunk of 16
points stacked, each along the 16-point θ path 0–0.3 rad), per operating point. Interleaved,
best of repeats; the figures are ratios to the uniform blade's (issue 8: "a nonuniform blade
costs no more per point").

Run: ``.venv/bin/python benchmarks/nonuniform.py [--json]``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

import numpy as np

import hingeless as h
from hingeless.analyses.stability import sweep as theta_sweep
from hingeless.studies.sweeps import eigen_points
from hingeless.model.sections import Sections


def tables():
    ones = (1.0, 1.0)
    uniform = Sections(r=(0.0, 1.0), mass=ones, flap_stiffness=ones, lag_stiffness=ones,
                       torsion_stiffness=ones, chord=ones, mass_radius=ones,
                       mass_radius_flap=(0.0, 0.0), mass_radius_lag=ones,
                       tension_radius=ones)
    k1, km = np.array([0.3, 0.1]), np.array([1.3, 0.8])
    tapered = Sections(r=(0.1, 1.0), mass=(1.7, 0.5), flap_stiffness=(3.0, 0.4),
                       lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7),
                       chord=(1.2, 0.8), mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                       mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)),
                       tension_radius=(1.2, 0.9))
    full = dataclasses.replace(tapered, cg_offset=(0.001, -0.001), aero_offset=(0.001, 0.001),
                               twist=(0.1, -0.1))
    # Interior stations (kinks): the composite quadrature, 40 nodes shared by three panels.
    kinked = Sections(r=(0.1, 0.3, 0.6, 1.0), mass=(1.7, 1.0, 0.8, 0.5),
                      flap_stiffness=(3.0, 1.5, 1.0, 0.4), lag_stiffness=(2.5, 1.2, 0.9, 0.5),
                      torsion_stiffness=(2.0, 1.2, 1.0, 0.7), chord=(1.2, 1.1, 1.0, 0.8),
                      mass_radius=(1.3,) * 4, mass_radius_flap=(0.3,) * 4,
                      mass_radius_lag=(float(np.sqrt(1.3**2 - 0.3**2)),) * 4,
                      tension_radius=(1.2, 1.1, 1.0, 0.9))
    seed = h.builtin_case("seed-eq15")
    return {"uniform (scalar)": seed,
            "table of ones": seed.replace(sections=uniform),
            "tapered, cutout 0.1": seed.replace(sections=tapered, root_cutout=0.1),
            "+ offsets, pretwist": seed.replace(sections=full, root_cutout=0.1),
            "kinked (3 panels), cutout 0.1": seed.replace(sections=kinked, root_cutout=0.1)}


def best(func, repeat):
    out = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        out = min(out, time.perf_counter() - start)
    return out


GRID = [(lag, coupling) for lag in (0.06, 0.09, 0.12, 0.15) for coupling in (0.0, 0.3, 0.6, 1.0)]
GRID_THETAS = np.linspace(0.0, 0.3, 16)


def grid_points(case):
    """The 16 grid points of the lockstep sweep (one chunk, one structure)."""
    return [(k, case.replace(lambda_lag=lag, coupling=coupling))
            for k, (lag, coupling) in enumerate(GRID)]


def main(argv):
    cases = tables()
    thetas = np.linspace(0.0, 0.3, 61)
    equations = {name: h.build_equations(case) for name, case in cases.items()}
    grids = {name: grid_points(case) for name, case in cases.items()}
    for name, eqs in equations.items():
        theta_sweep(eqs, thetas[:5])  # warm
        eigen_points(grids[name], GRID_THETAS[:3])
    sweep_seconds = {name: np.inf for name in cases}
    jet_seconds = {name: np.inf for name in cases}
    grid_seconds = {name: np.inf for name in cases}
    operating_points = len(GRID) * len(GRID_THETAS)
    for _ in range(3):  # interleaved
        for name, eqs in equations.items():
            grid_seconds[name] = min(grid_seconds[name], best(
                lambda: eigen_points(grids[name], GRID_THETAS), 1) / operating_points)
            sweep_seconds[name] = min(sweep_seconds[name],
                                      best(lambda: theta_sweep(eqs, thetas), 1) / len(thetas))
            q = 0.01 * np.ones(eqs.size)
            jet_seconds[name] = min(jet_seconds[name],
                                    best(lambda: [eqs.linearization(q[None], 0.2, 0.05)
                                                  for _ in range(50)], 1) / 50)
    ref_sweep = sweep_seconds["uniform (scalar)"]
    ref_jet = jet_seconds["uniform (scalar)"]
    ref_grid = grid_seconds["uniform (scalar)"]
    result = {name: {"sweep_point_seconds": sweep_seconds[name],
                     "sweep_point_over_uniform": sweep_seconds[name] / ref_sweep,
                     "linearization_seconds": jet_seconds[name],
                     "linearization_over_uniform": jet_seconds[name] / ref_jet,
                     "lockstep_point_seconds": grid_seconds[name],
                     "lockstep_point_over_uniform": grid_seconds[name] / ref_grid}
              for name in cases}
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    print("cost per operating point, seed-eq15 reference values, N = 6, Greenberg")
    for name, r in result.items():
        print(f"  {name:22s} sweep point {r['sweep_point_seconds'] * 1e3:6.2f} ms "
              f"= {r['sweep_point_over_uniform']:4.2f} x uniform;  linearization "
              f"{r['linearization_seconds'] * 1e3:6.3f} ms = "
              f"{r['linearization_over_uniform']:4.2f} x uniform")
    print(f"lockstep grid sweep ({len(GRID)} points in one chunk x {len(GRID_THETAS)} theta), "
          "per operating point")
    for name, r in result.items():
        print(f"  {name:22s} {r['lockstep_point_seconds'] * 1e3:6.2f} ms "
              f"= {r['lockstep_point_over_uniform']:4.2f} x uniform in lockstep; "
              f"{r['lockstep_point_seconds'] / r['sweep_point_seconds']:4.2f} x its own "
              "one-case sweep point")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main(sys.argv[1:])
