"""The θ_crit refinement: Newton with the root's exact slope against Brent's method, on a map.

The map search of a K x K θ_crit map of ``seed-eq15`` over lambda_lag x kappa (N = 6, the
chunks of ``run_sweep``, ``critical_map.map_outcomes`` without the names, which are the same
for both), once with each refinement (``critical_steps(refinement=...)``), interleaved with
a bare ``numpy.linalg.eig`` of the 36 x 36 state matrix: CPU time per point in eigs (best of
repeats), and exact counts per crossing point: the refinement's eigenvalues-only analyses
and its root slopes, the largest θ_crit difference and whether the crossings are the same.
Then the cost of the slopes themselves (``slopes.stacked_slopes``, docs/theory.md §20.3-20.4):
CPU time per point in eigs of the least damped root's slope and of every root's, at P = 1,
16 and 64 of the map's points stacked at θ = 0.2 (best of repeats).

Run: ``.venv/bin/python benchmarks/refinement.py [--map K] [--repeat R] [--json]``.
"""

from __future__ import annotations

import functools
import json
import os
import sys
import time

import numpy as np

import hingeless as h
from hingeless.analyses import critical_map

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed import map_search, map_spec  # noqa: E402
from timing import clock, eig_seconds  # noqa: E402


def searches(size):
    """A function running the map search of the K x K map with a refinement: returns the
    outcomes in grid order."""
    spec = map_spec(size)
    equations = [h.build_equations(spec.point_case(flat)) for flat in range(spec.size)]
    original = critical_map.critical_steps

    def search(refinement, stats=None):
        critical_map.critical_steps = functools.partial(original, refinement=refinement)
        try:
            return [o for _, _, outcomes in map_search(spec, equations, stats)
                    for o in outcomes]
        finally:
            critical_map.critical_steps = original

    return search, spec.size


def slope_costs(matrix, sizes=(1, 16, 64), repeat=5, number=5):
    """CPU seconds per point, as eigs, of ``stacked_slopes`` at P points of the map stacked
    (θ = 0.2): of the least damped root and of all roots of each point."""
    from hingeless.analyses.slopes import stacked_slopes
    from hingeless.model.stacking import stack_equations

    spec = map_spec(12)
    out = {}
    for P in sizes:
        cases = [spec.point_case(int(f)) for f in np.linspace(0, spec.size - 1, P)]
        equations = [h.build_equations(c) for c in cases]
        analyses = [h.analyze(e, h.equilibrium_at(c, 0.2)) for e, c in zip(equations, cases)]
        stack = stack_equations(equations)
        states = np.array([np.append(a.equilibrium.coordinates, a.equilibrium.inflow)
                           for a in analyses])
        thetas = np.array([a.theta for a in analyses])
        tangents = np.array([a.tangent for a in analyses])
        every = np.array([a.eigenvalues for a in analyses])
        least = every[np.arange(P), np.argmax(every.real, axis=1)][:, None]
        row = {}
        for name, values in (("least damped root", least), ("all roots", every)):
            def call():
                return [stacked_slopes(stack, states, thetas, tangents, values)
                        for _ in range(number)]
            call()
            seconds = min(clock(call, time.thread_time) for _ in range(repeat)) / number
            eig = min(eig_seconds(matrix, timer=time.thread_time) for _ in range(3))
            row[name] = seconds / P / eig
        out[P] = row
    return out


def main(argv):
    size = int(argv[argv.index("--map") + 1]) if "--map" in argv else 12
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    search, count = searches(size)
    eqs = h.build_equations("seed-eq15")
    matrix = h.analyze(eqs, h.equilibrium_at("seed-eq15", 0.2)).state_matrix()
    load = os.getloadavg()[0]
    search("newton"), search("brent")  # warm
    best = {"newton": np.inf, "brent": np.inf}
    ratios = {"newton": [], "brent": []}
    for _ in range(repeat):
        for method in ("newton", "brent"):
            eig = eig_seconds(matrix, timer=time.thread_time)
            seconds = clock(lambda: search(method), time.thread_time) / count
            eig = min(eig, eig_seconds(matrix, timer=time.thread_time))
            ratios[method].append(seconds / eig)
            best[method] = min(best[method], seconds / eig)
    result = {"grid": f"{size} x {size}", "points": count, "repeat": repeat,
              "cpu_eigs_per_point_best": best, "cpu_eigs_per_point_runs": ratios}
    outcomes = {}
    for method in ("newton", "brent"):
        stats = {}
        outs = search(method, stats)
        outcomes[method] = outs
        crossing = [o for o in outs if o.crossing is not None and not o.scan.at_start.size]
        result[method] = {
            "crossing_points": len(crossing),
            "refinement_light_per_crossing": float(np.mean(
                [o.evaluations - o.scan.evaluations for o in crossing])),
            "refinement_slopes_per_crossing": float(np.mean(
                [o.slopes for o in crossing])),
            "slope_requests": sum(v for k, v in stats.items() if k.endswith("_slope")),
            "light_per_point": sum(v for k, v in stats.items() if k.endswith("_light"))
            / count}

    def theta(o):
        return np.nan if o.crossing is None else o.crossing[0]

    a = np.array([theta(o) for o in outcomes["newton"]])
    b = np.array([theta(o) for o in outcomes["brent"]])
    result["same_crossings"] = bool(np.array_equal(np.isnan(a), np.isnan(b)))
    result["max_theta_crit_difference"] = float(np.nanmax(np.abs(a - b), initial=0.0))
    result["slope_cpu_eigs_per_point"] = {str(k): v for k, v in slope_costs(matrix).items()}
    result["load_average_1min"] = [load, os.getloadavg()[0]]
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    print(f"theta_crit map search {result['grid']} ({result['newton']['crossing_points']}"
          " points cross), CPU time per point in bare eigs, best of"
          f" {repeat}: Newton {best['newton']:.2f}, Brent {best['brent']:.2f}"
          f" (runs: Newton {', '.join(f'{r:.2f}' for r in ratios['newton'])};"
          f" Brent {', '.join(f'{r:.2f}' for r in ratios['brent'])})")
    for method in ("newton", "brent"):
        m = result[method]
        print(f"  {method}: {m['refinement_light_per_crossing']:.2f} eigenvalues-only analyses"
              f" and {m['refinement_slopes_per_crossing']:.2f} root slopes"
              f" ({m['slope_requests']} requests) per crossing point;"
              f" {m['light_per_point']:.2f} light analyses per point")
    print(f"  same crossings: {result['same_crossings']}, theta_crit within"
          f" {result['max_theta_crit_difference']:.1e} rad")
    print("  the slopes (stacked_slopes at theta = 0.2), CPU x eig per point: " + "; ".join(
        f"P = {k}: " + ", ".join(f"{n} {v:.2f}" for n, v in row.items())
        for k, row in result["slope_cpu_eigs_per_point"].items()))
    print(f"(load average {result['load_average_1min'][0]:.2f} before,"
          f" {result['load_average_1min'][1]:.2f} after)")


if __name__ == "__main__":
    # As the command line and run_sweep do (hingeless.blas_threads): one BLAS thread.
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)
    main(sys.argv[1:])
