"""Speed of the jet linearization and the lockstep sweeps, as ratios measured in one run.

Every cost is per operating point (one equilibrium by continuation + linearization +
eigen-analysis [+ tracking]) divided by one bare ``numpy.linalg.eig`` of the same state
matrix (2N x 3 states) timed in the same process, interleaved with it, best of repeats (the
machine is shared: ratios, not seconds, are the figures to compare).

1. A 1,240-point eigenvalue sweep: 31 grid points (lambda_lag x kappa) x a 40-point θ path
   (θ = 0 to 0.39), one chunk of 31 points in lockstep, through ``run_sweep`` (tracking
   and assembly included), and the same points through ``eigen_points`` without the
   Dataset, and one point at a time (``lockstep=False``).
2. One case on its own: the 61-point θ sweep of ``seed-eq15`` (``stability.sweep``), with
   Newton iterations per point.
3. A θ_crit map at N = 6 (K x K over lambda_lag x kappa, default 6 x 6): points per
   second on one process and analyses (equilibrium + eigen-analyses) per point.
4. Lockstep cost per operating point against N = 4, 6, 10, 16, 20 (16 grid points x an
   11-point θ path).

Run: ``make bench`` or ``.venv/bin/python benchmarks/speed.py [--json] [--map K] [--quick]``.
"""

from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

import hingeless as h
from hingeless.studies import sweeps
from hingeless.analyses.stability import state_matrix
from hingeless.analyses.stability import sweep as theta_sweep


def clock(func):
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


def reference_matrix(eqs, theta=0.2):
    st = theta_sweep(eqs, np.linspace(0.0, theta, 21))[-1]
    return state_matrix(st.mass, st.damping, st.stiffness)


def eig_seconds(matrix, number=40):
    return clock(lambda: [np.linalg.eig(matrix) for _ in range(number)]) / number


def interleaved(func, matrix, operating_points, repeat=3):
    """Best seconds per operating point of ``func`` and of eig, interleaved."""
    best, eig = np.inf, np.inf
    for _ in range(repeat):
        best = min(best, clock(func) / operating_points)
        eig = min(eig, eig_seconds(matrix))
    return best, eig


def grid_points(count, modes=6):
    case = h.resolve_case("seed-eq15", modes=modes)
    side = int(np.ceil(np.sqrt(count)))
    values = [(lag, kap) for lag in np.linspace(0.02, 0.2, side)
              for kap in np.linspace(0.001, 0.006, side)][:count]
    return case, [(i, case.replace(lambda_lag=lag, kappa=kap))
                  for i, (lag, kap) in enumerate(values)]


def eigen_sweep(repeat=3):
    thetas = list(np.linspace(0.0, 0.39, 40))
    case, points = grid_points(31)
    path = len(sweeps._theta_path(thetas)[0])
    ops = len(points) * path
    matrix = reference_matrix(h.build_equations(case))
    spec = sweeps.make_spec(case, [sweeps.Axis("lambda_lag", tuple(
        float(v) for v in np.linspace(0.02, 0.2, 31)))], thetas, chunk_points=31)
    sweeps.eigen_points(points[:2], thetas[:3])  # warm
    run, eig = interleaved(lambda: sweeps.run_sweep(spec), matrix, ops, repeat)
    bare, eig2 = interleaved(lambda: sweeps.eigen_points(points, thetas), matrix, ops,
                             repeat)
    alone, eig3 = interleaved(lambda: sweeps.eigen_points(points[:4], thetas,
                                                          lockstep=False), matrix,
                              4 * path, 1)
    return {"operating_points": ops, "grid_points": len(points), "path_points": path,
            "run_sweep_over_eig": run / eig, "eigen_points_over_eig": bare / eig2,
            "one_at_a_time_over_eig": alone / eig3, "eig_seconds": min(eig, eig2, eig3),
            "run_sweep_per_point_seconds": run}


def single_case(repeat=5):
    eqs = h.build_equations("seed-eq15")
    thetas = np.linspace(0.0, 0.3, 61)
    theta_sweep(eqs, thetas)
    matrix = reference_matrix(eqs)
    point, eig = interleaved(lambda: theta_sweep(eqs, thetas), matrix, len(thetas), repeat)
    iterations = np.mean([st.equilibrium.iterations for st in theta_sweep(eqs, thetas)])
    return {"per_point_over_eig": point / eig, "per_point_seconds": point,
            "eig_seconds": eig, "newton_iterations_per_point": float(iterations)}


def critical_map(size=6):
    grid = {"lambda_lag": np.linspace(0.02, 0.2, size),
            "kappa": np.linspace(0.001, 0.006, size)}
    spec = sweeps.make_spec(h.resolve_case("seed-eq15"), sweeps._axes_of(grid),
                            critical=True)
    start = time.perf_counter()
    ds = sweeps.run_sweep(spec)
    seconds = time.perf_counter() - start
    evaluations = float(ds.evaluations.mean())
    rate = spec.size / seconds
    matrix = reference_matrix(h.build_equations("seed-eq15"))
    eig = min(eig_seconds(matrix) for _ in range(3))
    return {"grid": f"{size} x {size}", "points": spec.size, "seconds": seconds,
            "points_per_second": rate, "analyses_per_point": evaluations,
            "seconds_per_point_over_eig": seconds / spec.size / eig,
            "extrapolated_100x100_minutes_1_worker": 1e4 / rate / 60}


def growth(modes_list=(4, 6, 10, 16, 20)):
    rows = []
    thetas = list(np.linspace(0.0, 0.1, 11))
    for modes in modes_list:
        case, points = grid_points(16, modes)
        path = len(sweeps._theta_path(thetas)[0])
        matrix = reference_matrix(h.build_equations(case))
        point, eig = interleaved(lambda: sweeps.eigen_points(points, thetas), matrix,
                                 len(points) * path, 2)
        rows.append({"modes": modes, "states": matrix.shape[0], "per_point_seconds": point,
                     "per_point_over_eig": point / eig})
    base = next(r for r in rows if r["modes"] == 6)["per_point_seconds"]
    for r in rows:
        r["per_point_over_n6"] = r["per_point_seconds"] / base
    return rows


def main(argv):
    quick = "--quick" in argv
    size = 3 if quick else 6
    if "--map" in argv:
        size = int(argv[argv.index("--map") + 1])
    load = os.getloadavg()[0]
    result = {"eigen_sweep": eigen_sweep(1 if quick else 3), "single_case": single_case(),
              "critical_map": critical_map(size),
              "growth_with_n": growth((4, 6) if quick else (4, 6, 10, 16, 20)),
              "load_average_1min": [load, os.getloadavg()[0]], "cpus": os.cpu_count()}
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    e = result["eigen_sweep"]
    print(f"1. eigenvalue sweep, {e['operating_points']} operating points ({e['grid_points']}"
          f" grid points in lockstep x {e['path_points']} theta), N = 6, 36 states")
    print(f"   run_sweep (tracking, Dataset)   {e['run_sweep_over_eig']:6.2f} x eig  (target <= 3)")
    print(f"   eigen_points (records)          {e['eigen_points_over_eig']:6.2f} x eig")
    print(f"   one point at a time             {e['one_at_a_time_over_eig']:6.2f} x eig")
    print(f"   (eig {e['eig_seconds'] * 1e3:.3f} ms)")
    s = result["single_case"]
    print(f"2. one case, 61-point theta sweep of seed-eq15: {s['per_point_over_eig']:.2f} x eig"
          f" (target <= 5), {s['newton_iterations_per_point']:.2f} Newton iterations/point")
    m = result["critical_map"]
    print(f"3. theta_crit map {m['grid']}, N = 6: {m['points_per_second']:.2f} points/s on 1"
          f" process, {m['analyses_per_point']:.1f} analyses/point, "
          f"{m['seconds_per_point_over_eig']:.0f} x eig per point; 100 x 100 extrapolated "
          f"{m['extrapolated_100x100_minutes_1_worker']:.0f} min on 1 worker")
    print("4. lockstep cost per operating point against N")
    for r in result["growth_with_n"]:
        print(f"   N = {r['modes']:2d} ({r['states']:3d} states): {r['per_point_seconds'] * 1e3:7.2f}"
              f" ms = {r['per_point_over_eig']:5.2f} x eig, {r['per_point_over_n6']:5.2f} x N = 6")
    before, after = result["load_average_1min"]
    print(f"({result['cpus']} CPUs; 1-minute load average {before:.2f} before, {after:.2f} after)")


if __name__ == "__main__":
    main(sys.argv[1:])
