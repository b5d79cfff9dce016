"""Speed of the jet linearization and the lockstep sweeps, as ratios measured in one run.

Every cost is per operating point (one equilibrium by continuation + linearization +
eigen-analysis [+ tracking]) divided by one bare ``numpy.linalg.eig`` of the same state
matrix (2N x 3 states) timed in the same process, interleaved with it, best of repeats (the
machine is shared: ratios, not seconds, are the figures to compare).

1. A 1,240-point eigenvalue sweep: 31 grid points (lambda_lag x kappa) x a 40-point θ path
   (θ = 0 to 0.39), one chunk of 31 points in lockstep, through ``run_sweep`` (tracking
   and assembly included), and the same points through ``eigen_points`` without the
   Dataset, and one point at a time (``lockstep=False``).
2. One case on its own: the 61-point θ sweep of ``seed-eq15`` (``stability.sweep``: cut
   into segments carried in lockstep, and point after point with ``segments=1``), with
   Newton iterations per point and the parts of a point after point step.
3. A θ_crit map at N = 6 (K x K over lambda_lag x kappa, default 12 x 12, chunks of
   ``CRITICAL_CHUNK`` = 256 points carried ``CRITICAL_WINDOW`` = 256 at a time, as a large
   map is cut; the map search): points per second and bare eigs per point on one process,
   analyses (equilibrium + eigen-analyses) per point: the scan's, the refinement's
   (Newton's) and the checks' eigenvalues-only ones and the naming's full ones, the
   searches' Newton iterations and Jacobian refreshes; the map search against the one-point
   scan in lockstep, interleaved (CPU time, outcomes compared); the same points one at a
   time.
4. Lockstep cost per operating point against N = 4, 6, 10, 16, 20 (16 grid points x an
   11-point θ path).

Run: ``make bench`` or ``.venv/bin/python benchmarks/speed.py [--json] [--map K] [--quick]
[--only eigen_sweep,single_case,critical_map,growth_with_n]``.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import clock, eig_seconds, relative_to_n6  # noqa: E402


def reference_matrix(eqs, theta=0.2):
    st = theta_sweep(eqs, np.linspace(0.0, theta, 21))[-1]
    return state_matrix(st.mass, st.damping, st.stiffness)


def interleaved(func, matrix, operating_points, repeat=3, timer=time.perf_counter):
    """Best seconds per operating point of ``func`` and of eig, interleaved (wall time, or
    the thread's CPU time with ``timer=time.thread_time``)."""
    best, eig = np.inf, np.inf
    for _ in range(repeat):
        best = min(best, clock(func, timer) / operating_points)
        eig = min(eig, eig_seconds(matrix, timer=timer))
    return best, eig


def map_spec(size=12, chunk_points=None):
    """The K x K θ_crit map of :func:`critical_map` (and of ``names.py``, ``refinement.py``,
    ``analysis_cost.py``): ``seed-eq15`` over lambda_lag = 0.02-0.2 x kappa = 0.001-0.006,
    N = 6, in chunks of up to ``CRITICAL_CHUNK`` points (or of ``chunk_points``)."""
    grid = {"lambda_lag": np.linspace(0.02, 0.2, size),
            "kappa": np.linspace(0.001, 0.006, size)}
    return sweeps.make_spec(h.resolve_case("seed-eq15"), sweeps.axes_of(grid), critical=True,
                            chunk_points=chunk_points or min(sweeps.CRITICAL_CHUNK,
                                                             size * size))


def map_search(spec, equations, stats=None):
    """The map search of the points of ``spec`` (``equations``: theirs, in grid order), chunk
    by chunk as ``run_sweep`` runs it, without the names (``critical_map.map_outcomes``):
    per chunk its lockstep engine, equations and outcomes."""
    from hingeless.analyses import lockstep
    from hingeless.analyses.critical import check_critical
    from hingeless.analyses.scan import MAP_STRIDE
    from hingeless.analyses.critical_map import map_outcomes
    from hingeless.studies.points import map_seeds

    band, min_growth = check_critical(0.0, 0.6, None, 0.0, MAP_STRIDE)
    out = []
    for start in range(0, spec.size, spec.chunk_points):
        flats = list(range(start, min(start + spec.chunk_points, spec.size)))
        chunk = [equations[f] for f in flats]
        engine = lockstep.LockstepEngine(chunk)
        out.append((engine, chunk, map_outcomes(
            engine, map_seeds(flats, spec.shape), 0.0, 0.6, step=0.01, tolerance=1e-8,
            band=band, min_growth=min_growth, map_stride=MAP_STRIDE, stats=stats)))
    return out


def map_names(chunks, stats=None, wrap=None):
    """The names of the results of :func:`map_search`'s outcomes (``critical_result_steps``
    of every point, in lockstep as ``lockstep.critical_points`` runs them), chunk by chunk
    (``wrap``: a function of a chunk's engine giving the engine the rounds go to); the
    results."""
    from hingeless.analyses import lockstep, naming
    from hingeless.analyses.critical import critical_result_steps
    from hingeless.analyses.requests import run

    naming._ZERO_NAMES.clear()  # a map names each point once
    out = []
    for engine, equations, outcomes in chunks:
        out += run([critical_result_steps(e, o, 0.0, 0.6) for e, o in zip(equations, outcomes)],
                   engine if wrap is None else wrap(engine), window=lockstep.CRITICAL_WINDOW,
                   stats=stats)
    return out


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
    path = len(sweeps.theta_path(thetas)[0])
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
    """The 61-point θ sweep of seed-eq15 on its own, and where its time goes: the parts of
    one point (at θ = 0.2), each timed interleaved with the eig."""
    from hingeless.analyses import continuation, linear

    eqs = h.build_equations("seed-eq15")
    thetas = np.linspace(0.0, 0.3, 61)
    solved = theta_sweep(eqs, thetas, segments=1)
    matrix = reference_matrix(eqs)
    point, eig = interleaved(lambda: theta_sweep(eqs, thetas), matrix, len(thetas), repeat)
    cpu, cpu_eig = interleaved(lambda: theta_sweep(eqs, thetas), matrix, len(thetas), repeat,
                               timer=time.thread_time)
    alone, alone_eig = interleaved(lambda: theta_sweep(eqs, thetas, segments=1), matrix,
                                   len(thetas), repeat)
    by_segments = {}
    for count in (2, 4, 6, 10, 16, 30):
        seconds, eig_k = interleaved(lambda: theta_sweep(eqs, thetas, segments=count), matrix,
                                     len(thetas), 3)
        by_segments[count] = seconds / eig_k
    iterations = np.mean([st.equilibrium.iterations for st in solved])
    k = 40
    eq = solved[k].equilibrium
    q, theta, lam = eq.coordinates, eq.theta, eq.inflow
    lin = eqs.linearization(q, theta, lam, with_theta=True)
    m, c, kk = lin.mass[0], lin.damping[0], lin.stiffness[0]
    parts = linear.linear_analysis(eqs, eq, tangent=True)
    number = 20
    pieces = {
        "continuation step (predictor, Newton)": lambda: continuation.continue_equilibrium(
            eqs, solved[k + 1].theta, solved[k - 2:k + 1]),
        "  one plain residual": lambda: eqs.static_residual(q, theta, lam),
        "jet pass (R, K, C, M, dR/dlambda, dR/dtheta)": lambda: eqs.linearization(
            q, theta, lam, with_theta=True),
        "eig of the state matrix": lambda: np.linalg.eig(matrix),
        "state matrix + eig + energy fractions": lambda: linear.eigen_analysis(
            m, c, kk, eqs.structural_mass, eqs.directions),
        "static Jacobian, tangent": lambda: linear.path_tangent(
            *[a[0] for a in eqs.static_jacobians(lin, lam)]),
        "Root records": lambda: linear.stability_record(eqs, eq, parts),
    }
    out = {}
    for name, func in pieces.items():
        seconds, eig2 = interleaved(lambda: [func() for _ in range(number)], matrix, number, 3)
        out[name] = seconds / eig2
    return {"per_point_over_eig": point / eig, "per_point_seconds": point,
            "cpu_per_point_over_eig": cpu / cpu_eig,
            "point_after_point_over_eig": alone / alone_eig,
            "segments_over_eig": by_segments,
            "eig_seconds": eig, "newton_iterations_per_point": float(iterations),
            "residuals_per_point": float(iterations) + 1.0, "parts_over_eig": out}


def critical_map(size=12, repeat=3, alone_points=6):
    """θ_crit map over lambda_lag x kappa (size x size), N = 6, on one process: chunks of
    up to ``CRITICAL_CHUNK`` points in lockstep through ``run_sweep`` (the Dataset
    included; the map search: each chunk's points in a checkerboard, the odd ones after
    their solved neighbours), against a bare eig timed interleaved; the same chunks by the
    one-point scan in lockstep (``lockstep.critical_points`` without seeds), interleaved
    too; the analyses per point by kind; the same points one at a time (``lockstep=False``)
    on a few of them."""
    from hingeless.analyses import lockstep
    from hingeless.studies.points import map_seeds

    case = h.resolve_case("seed-eq15")
    spec = map_spec(size)
    matrix = reference_matrix(h.build_equations(case))
    sweeps.critical_points([(0, case), (1, case.replace(kappa=0.002))], (0.0, 0.6))  # warm
    holder = {}

    def fresh():
        """Forget the per-case caches (equations, in-vacuo names and frequencies) that a
        repeat would reuse and a map computes once per point."""
        from hingeless.analyses import analysis, naming

        analysis._equations.cache_clear()
        analysis.equivalent_rigid_frequencies.cache_clear()
        naming._ZERO_NAMES.clear()

    def run():
        fresh()
        holder.update(ds=sweeps.run_sweep(spec))

    points = [spec.point_case(flat) for flat in range(spec.size)]
    chunk = spec.chunk_points

    def by_chunks(seeded, stats=None):
        fresh()
        out = []
        for start in range(0, len(points), chunk):
            flats = list(range(start, min(start + chunk, len(points))))
            out += lockstep.critical_points(
                [h.build_equations(points[f]) for f in flats], 0.0, 0.6, stats=stats,
                seeds=map_seeds(flats, spec.shape) if seeded else None)
        return out

    def names(chunks):
        fresh()
        map_names(chunks)

    seconds, eig = interleaved(run, matrix, spec.size, repeat)
    chunks = map_search(spec, [h.build_equations(p) for p in points])
    names_cpu, names_eig = interleaved(lambda: names(chunks), matrix, spec.size, repeat,
                                       timer=time.thread_time)
    cpu, cpu_eig = interleaved(run, matrix, spec.size, repeat, timer=time.thread_time)
    old_cpu, old_eig = interleaved(lambda: by_chunks(False), matrix, spec.size, repeat,
                                   timer=time.thread_time)
    new_cpu, new_eig = interleaved(lambda: by_chunks(True), matrix, spec.size, repeat,
                                   timer=time.thread_time)
    ds = holder["ds"]
    stats, old_stats = {}, {}
    new, old = by_chunks(True, stats), by_chunks(False, old_stats)

    def per_point(counts, light):  # analyses (the namings' trackings, the slopes are none)
        return sum(v for k, v in counts.items() if k.startswith(("batched_", "single_"))
                   and not k.endswith(("tracking", "slope"))
                   and k.endswith("light") == light) / spec.size

    def theta(result):
        return np.nan if result.theta_crit is None else result.theta_crit

    crossing = [theta(r) for r in new]
    same = (np.array_equal(np.isnan(crossing), np.isnan([theta(r) for r in old]))
            and all(a.name == b.name for a, b in zip(new, old)))
    scan = per_point(stats, True)
    naming = per_point(stats, False)
    single = sum(v for k, v in stats.items() if k.startswith("single_")
                 and not k.endswith("tracking")) / spec.size
    few = [(i, c) for i, c in enumerate(points[::max(1, len(points) // alone_points)])]
    alone, eig2 = interleaved(lambda: fresh() or sweeps.critical_points(
        few, (0.0, 0.6), lockstep=False), matrix, len(few), 1)
    return {"grid": f"{size} x {size}", "points": spec.size, "chunk_points": spec.chunk_points,
            "seconds_per_point": seconds, "points_per_second": 1.0 / seconds,
            "eigs_per_point": seconds / eig, "cpu_eigs_per_point": cpu / cpu_eig,
            "cpu_seconds_per_point": cpu, "one_at_a_time_eigs_per_point": alone / eig2,
            "map_search_cpu_eigs_per_point": new_cpu / new_eig,
            "one_point_scan_cpu_eigs_per_point": old_cpu / old_eig,
            "scan_analyses_per_point": float(ds.evaluations.mean()),
            "scan_analyses_per_point_lockstep": scan,
            "one_point_scan_analyses_per_point": per_point(old_stats, True),
            "naming_analyses_per_point": naming, "analyses_alone_per_point": single,
            "refinement_slopes_per_point": sum(v for k, v in stats.items()
                                               if k.endswith("_slope")) / spec.size,
            "naming_cpu_eigs_per_point": names_cpu / names_eig,
            "newton_iterations_per_search_analysis":
                stats.get("search_newton_iterations", 0) / max(per_point(stats, True)
                                                               * spec.size, 1),
            "jacobian_refreshes_per_point": stats.get("search_jacobian_refreshes", 0)
                / spec.size,
            "checked_points": stats.get("map_checked", 0),
            "searched_again_points": stats.get("map_searched_again", 0),
            "max_theta_crit_difference": float(np.nanmax(np.abs(
                np.array(crossing) - [theta(r) for r in old]), initial=0.0)),
            "same_crossings_and_names": bool(same),
            "crossing_points": int(np.isfinite(ds.theta_crit.values).sum()),
            "eig_seconds": min(eig, eig2),
            "extrapolated_100x100_minutes_1_worker": 1e4 * seconds / 60}


def growth(modes_list=(4, 6, 10, 16, 20)):
    rows = []
    thetas = list(np.linspace(0.0, 0.1, 11))
    for modes in modes_list:
        case, points = grid_points(16, modes)
        path = len(sweeps.theta_path(thetas)[0])
        matrix = reference_matrix(h.build_equations(case))
        point, eig = interleaved(lambda: sweeps.eigen_points(points, thetas), matrix,
                                 len(points) * path, 2)
        rows.append({"modes": modes, "states": matrix.shape[0], "per_point_seconds": point,
                     "per_point_over_eig": point / eig})
    return relative_to_n6(rows)


PARTS = ("eigen_sweep", "single_case", "critical_map", "growth_with_n")


def main(argv):
    quick = "--quick" in argv
    size = 4 if quick else 12
    if "--map" in argv:
        size = int(argv[argv.index("--map") + 1])
    parts = PARTS
    if "--only" in argv:
        parts = tuple(argv[argv.index("--only") + 1].split(","))
    load = os.getloadavg()[0]
    run = {"eigen_sweep": lambda: eigen_sweep(1 if quick else 3),
           "single_case": single_case, "critical_map": lambda: critical_map(size),
           "growth_with_n": lambda: growth((4, 6) if quick else (4, 6, 10, 16, 20))}
    result = {name: run[name]() for name in parts}
    result.update(load_average_1min=[load, os.getloadavg()[0]], cpus=os.cpu_count())
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    if "eigen_sweep" in result:
        e = result["eigen_sweep"]
        print(f"1. eigenvalue sweep, {e['operating_points']} operating points"
              f" ({e['grid_points']} grid points in lockstep x {e['path_points']} theta),"
              " N = 6, 36 states")
        print(f"   run_sweep (tracking, Dataset)   {e['run_sweep_over_eig']:6.2f} x eig"
              "  (target <= 3)")
        print(f"   eigen_points (records)          {e['eigen_points_over_eig']:6.2f} x eig")
        print(f"   one point at a time             {e['one_at_a_time_over_eig']:6.2f} x eig")
        print(f"   (eig {e['eig_seconds'] * 1e3:.3f} ms)")
    if "single_case" in result:
        s = result["single_case"]
        print(f"2. one case, 61-point theta sweep of seed-eq15: {s['per_point_over_eig']:.2f} x"
              f" eig in wall time, {s['cpu_per_point_over_eig']:.2f} x in CPU time (target <= 5),"
              " in segments carried in lockstep;")
        print("   against the number of segments: " + ", ".join(
            f"{k}: {v:.2f}" for k, v in s["segments_over_eig"].items()) + " x eig")
        print(f"   point after point (segments=1) {s['point_after_point_over_eig']:.2f} x eig,"
              f" {s['newton_iterations_per_point']:.2f} Newton iterations/point; the parts"
              " of one such point:")
        for name, ratio in s["parts_over_eig"].items():
            print(f"   {name:46s} {ratio:6.2f} x eig")
    if "critical_map" in result:
        m = result["critical_map"]
        print(f"3. theta_crit map {m['grid']} over lambda_lag x kappa, N = 6, chunks of"
              f" {m['chunk_points']} in lockstep, 1 process ({m['crossing_points']} points"
              " cross):")
        print(f"   {m['points_per_second']:.1f} points/s = {m['eigs_per_point']:.1f} x eig per"
              f" point in wall time, {m['cpu_eigs_per_point']:.1f} x in CPU time (target <= 40);"
              f" one point at a time {m['one_at_a_time_eigs_per_point']:.0f} x eig")
        print(f"   analyses per point: {m['scan_analyses_per_point']:.1f} of the scan, the"
              f" refinement and the checks (eigenvalues only; and"
              f" {m['refinement_slopes_per_point']:.2f} root slopes of the refinement's"
              f" Newton) + {m['naming_analyses_per_point']:.1f} full"
              f" ones for the names ({m['naming_cpu_eigs_per_point']:.1f} x eig per point"
              f" in CPU time); {m['analyses_alone_per_point']:.2f} of them one at a"
              f" time; {m['checked_points']} points checked at a neighbour's bracket,"
              f" {m['searched_again_points']} searched again; the batched Newton of the"
              f" searches {m['newton_iterations_per_search_analysis']:.2f} iterations per"
              f" analysis, {m['jacobian_refreshes_per_point']:.2f} exact-Jacobian"
              " refreshes (jet passes of some points) per point")
        print(f"   the map search {m['map_search_cpu_eigs_per_point']:.1f} x eig per point in"
              f" CPU time, the one-point scan in lockstep"
              f" {m['one_point_scan_cpu_eigs_per_point']:.1f} x"
              f" ({m['one_point_scan_analyses_per_point']:.1f} eigenvalues-only analyses per"
              f" point); the same crossings and names: {m['same_crossings_and_names']},"
              f" theta_crit within {m['max_theta_crit_difference']:.1e} rad")
        print(f"   100 x 100 at this rate: {m['extrapolated_100x100_minutes_1_worker']:.1f} min"
              " on 1 worker")
    if "growth_with_n" in result:
        print("4. lockstep cost per operating point against N")
        for r in result["growth_with_n"]:
            print(f"   N = {r['modes']:2d} ({r['states']:3d} states):"
                  f" {r['per_point_seconds'] * 1e3:7.2f} ms = {r['per_point_over_eig']:5.2f} x"
                  f" eig, {r['per_point_over_n6']:5.2f} x N = 6")
    before, after = result["load_average_1min"]
    print(f"({result['cpus']} CPUs; 1-minute load average {before:.2f} before, {after:.2f}"
          " after)")


if __name__ == "__main__":
    # As the command line and its workers do (hingeless.blas_threads, hingeless.heap):
    # every measure here, the bare eig included, on one BLAS thread unless the environment
    # sets the threads, and with the allocator keeping the memory numpy frees.
    from hingeless.blas_threads import limit_blas_threads
    from hingeless.heap import keep_freed_memory

    limit_blas_threads(1)
    keep_freed_memory()
    main(sys.argv[1:])
