"""Speed of the core pipeline, reported as ratios measured in one run.

Case: the built-in ``seed-eq15`` (N = 6, 36 states). A 61-point collective sweep,
θ = 0 to 0.3 rad, each point an equilibrium (Newton, continuation from the previous
point) plus the linearization and the eigen-analysis, by ``stability.sweep`` as a user's
θ sweep of one case runs: cut into segments carried in lockstep (the default), and point
after point (``segments=1``). The reference is one bare ``numpy.linalg.eig`` of the same
36 x 36 state matrix, timed in the same process, interleaved.

Targets: the sweep under 1 s; cost per point under 10 x the eig (issue 2), under 5 x
(issue 12).
Run: ``make bench`` (or ``.venv/bin/python benchmarks/run.py``).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

import hingeless as h
from hingeless.analyses.stability import analyze, sweep


def best_of(func, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def sweep_61(case="seed-eq15"):
    eqs = h.build_equations(case)
    thetas = np.linspace(0.0, 0.3, 61)

    def run():
        sweep(eqs, thetas)

    def sequential():
        sweep(eqs, thetas, segments=1)

    run()  # warm caches (mode tables, quadrature)
    state = analyze(eqs, h.solve_equilibrium(eqs, 0.2)).state_matrix()
    # Interleave the timings so that all see the same machine load; keep the best.
    seconds, alone, eig = np.inf, np.inf, np.inf
    for _ in range(7):
        seconds = min(seconds, best_of(run, 1))
        alone = min(alone, best_of(sequential, 1))
        eig = min(eig, best_of(lambda: [np.linalg.eig(state) for _ in range(50)], 1) / 50)
    return {
        "case": case,
        "points": len(thetas),
        "states": state.shape[0],
        "sweep_seconds": seconds,
        "per_point_seconds": seconds / len(thetas),
        "eig_seconds": eig,
        "per_point_over_eig": seconds / len(thetas) / eig,
        "point_after_point_over_eig": alone / len(thetas) / eig,
        "targets": {"sweep_seconds": 1.0, "per_point_over_eig": 5.0},
    }


def main():
    result = sweep_61()
    if "--json" in sys.argv:
        print(json.dumps(result, indent=2))
        return
    print(f"61-point theta sweep, {result['case']}, N = 6 ({result['states']} states)")
    print(f"  sweep                 {result['sweep_seconds'] * 1e3:8.1f} ms   (target < 1000 ms)")
    print(f"  per point             {result['per_point_seconds'] * 1e3:8.3f} ms")
    print(f"  numpy.linalg.eig      {result['eig_seconds'] * 1e3:8.3f} ms")
    print(f"  per point / eig       {result['per_point_over_eig']:8.2f}      (target < 5)")
    print(f"  point after point     {result['point_after_point_over_eig']:8.2f}      "
          "(segments=1, the same sweep unsegmented)")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main()
