"""The θ_crit refinement: Newton with the root's exact slope against Brent's method, on a map.

The map search of a K x K θ_crit map of ``seed-eq15`` over lambda_lag x kappa (N = 6, the
chunks of ``run_sweep``, ``critical_map.map_outcomes`` without the names, which are the same
for both), once with each refinement (``critical_steps(refinement=...)``), interleaved with
a bare ``numpy.linalg.eig`` of the 36 x 36 state matrix: CPU time per point in eigs (best of
repeats), and exact counts per crossing point: the refinement's eigenvalues-only analyses
and its root slopes, the largest θ_crit difference and whether the crossings are the same.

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
from hingeless.analyses import critical, critical_map, lockstep, scan
from hingeless.studies import sweeps
from hingeless.studies.points import map_seeds

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import clock, eig_seconds  # noqa: E402


def searches(size):
    """A function running the map search of the K x K map with a refinement: returns the
    outcomes in grid order."""
    grid = {"lambda_lag": np.linspace(0.02, 0.2, size),
            "kappa": np.linspace(0.001, 0.006, size)}
    case = h.resolve_case("seed-eq15")
    spec = sweeps.make_spec(case, sweeps.axes_of(grid), critical=True,
                            chunk_points=min(sweeps.CRITICAL_CHUNK, size * size))
    points = [spec.point_case(flat) for flat in range(spec.size)]
    equations = [h.build_equations(p) for p in points]
    band, min_growth = critical.check_critical(0.0, 0.6, None, 0.0, scan.MAP_STRIDE)
    original = critical_map.critical_steps

    def search(refinement, stats=None):
        critical_map.critical_steps = functools.partial(original, refinement=refinement)
        try:
            out = []
            for start in range(0, len(points), spec.chunk_points):
                flats = list(range(start, min(start + spec.chunk_points, len(points))))
                engine = lockstep.LockstepEngine([equations[f] for f in flats])
                out += critical_map.map_outcomes(
                    engine, map_seeds(flats, spec.shape), 0.0, 0.6, step=0.01,
                    tolerance=1e-8, band=band, min_growth=min_growth,
                    map_stride=scan.MAP_STRIDE, stats=stats)
            return out
        finally:
            critical_map.critical_steps = original

    return search, len(points)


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
                [getattr(o, "slopes", 0) for o in crossing])),
            "slope_requests": sum(v for k, v in stats.items() if k.endswith("_slope")),
            "light_per_point": sum(v for k, v in stats.items() if k.endswith("_light"))
            / count}

    def theta(o):
        return np.nan if o.crossing is None else o.crossing[0]

    a = np.array([theta(o) for o in outcomes["newton"]])
    b = np.array([theta(o) for o in outcomes["brent"]])
    result["same_crossings"] = bool(np.array_equal(np.isnan(a), np.isnan(b)))
    result["max_theta_crit_difference"] = float(np.nanmax(np.abs(a - b), initial=0.0))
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
    print(f"(load average {result['load_average_1min'][0]:.2f} before,"
          f" {result['load_average_1min'][1]:.2f} after)")


if __name__ == "__main__":
    # As the command line and run_sweep do (hingeless.blas_threads): one BLAS thread.
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)
    main(sys.argv[1:])
