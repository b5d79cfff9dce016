"""Cost of the responding inflow (``inflow_dynamics``), as ratios to ``"frozen"`` measured in
one run, interleaved, best of repeats (the machine is shared: ratios, not seconds).

1. Linear analysis, one case on its own: the θ sweep of ``seed-eq15`` (N = 6, 31 points,
   θ = 0 to 0.3, ``stability.sweep``): seconds per operating point of each option over the
   frozen one's, and over one bare ``numpy.linalg.eig`` of the frozen state matrix
   (``"dynamic"`` has one more state, 2N·3 + 1).
2. Eigenvalue sweep records (``sweeps.eigen_points``, 4 grid points x the 0.01 rad path to
   θ = 0.2): each option in lockstep (the default: the 4 points of one option stack) and
   one point at a time (``lockstep=False``); ms per operating point, over frozen one by
   one and over frozen in lockstep.
3. θ_crit map records (``sweeps.critical_points``, 8 grid points over ``lambda_lag`` x
   ``kappa``, N = 6, range 0 to 0.4): each option in lockstep and one by one; seconds per
   grid point over frozen in lockstep (the options' searches differ: their analyses per
   point are reported).
4. Time response: 2 revolutions of ``seed-eq15`` at θ = 0.2 (N = 2, R̄ = 0, compliance,
   Greenberg; a 10⁻³ R tip-lag disturbance): seconds, right-hand-side residual passes and
   steps of each option over the frozen run's.

Run: ``.venv/bin/python benchmarks/inflow.py [--json] [--quick]``.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

import hingeless as h
from hingeless.analyses.response import simulate_equations
from hingeless.analyses.stability import state_matrix
from hingeless.analyses.stability import sweep as theta_sweep
from hingeless.studies import sweeps

OPTIONS = ("frozen", "quasi-static", "dynamic")


def clock(func):
    start = time.perf_counter()
    out = func()
    return time.perf_counter() - start, out


def best(funcs, repeat):
    """Best seconds of each function, the functions interleaved in every repeat."""
    times = {key: np.inf for key in funcs}
    outputs = {}
    for _ in range(repeat):
        for key, func in funcs.items():
            seconds, outputs[key] = clock(func)
            times[key] = min(times[key], seconds)
    return times, outputs


def linear(repeat, points):
    thetas = np.linspace(0.0, 0.3, points)
    equations = {o: h.build_equations("seed-eq15", modes=6, inflow_dynamics=o) for o in OPTIONS}
    last = theta_sweep(equations["frozen"], thetas[:3])[-1]
    matrix = state_matrix(last.mass, last.damping, last.stiffness)
    funcs = {o: (lambda e=equations[o]: theta_sweep(e, thetas)) for o in OPTIONS}
    funcs["eig x 40"] = lambda: [np.linalg.eig(matrix) for _ in range(40)]
    times, _ = best(funcs, repeat)
    eig = times.pop("eig x 40") / 40
    per_point = {o: times[o] / points for o in OPTIONS}
    return {
        "points": int(points),
        "states": {o: 2 * equations[o].size + (o == "dynamic") for o in OPTIONS},
        "per_point_over_eig": {o: per_point[o] / eig for o in OPTIONS},
        "over_frozen": {o: per_point[o] / per_point["frozen"] for o in OPTIONS},
    }


def records(repeat, count):
    thetas = list(np.linspace(0.0, 0.2, 21))
    base = h.resolve_case("seed-eq15", modes=6)
    lags = np.linspace(0.05, 0.2, count)

    def points(option):
        return [(k, base.replace(lambda_lag=float(lag), inflow_dynamics=option))
                for k, lag in enumerate(lags)]

    funcs = {}
    for o in OPTIONS:
        funcs[o + " (lockstep)"] = lambda o=o: sweeps.eigen_points(points(o), thetas)
        funcs[o + " (one by one)"] = (
            lambda o=o: sweeps.eigen_points(points(o), thetas, lockstep=False))
    times, _ = best(funcs, repeat)
    operating = count * len(sweeps.theta_path(thetas)[0])
    reference = times["frozen (one by one)"]
    lockstep = times["frozen (lockstep)"]
    return {"operating_points": int(operating),
            "ms_per_point": {k: 1e3 * v / operating for k, v in times.items()},
            "over_frozen_one_by_one": {k: v / reference for k, v in times.items()},
            "over_frozen_lockstep": {k: v / lockstep for k, v in times.items()}}


def critical_map(repeat, count):
    base = h.resolve_case("seed-eq15", modes=6)
    grid = [(float(lag), float(kappa)) for lag in np.linspace(0.05, 0.2, count // 2)
            for kappa in (0.001, 0.004)]

    def points(option):
        return [(k, base.replace(lambda_lag=lag, kappa=kappa, inflow_dynamics=option))
                for k, (lag, kappa) in enumerate(grid)]

    funcs = {}
    for o in OPTIONS:
        funcs[o + " (lockstep)"] = lambda o=o: sweeps.critical_points(points(o), (0.0, 0.4))
        funcs[o + " (one by one)"] = (
            lambda o=o: sweeps.critical_points(points(o), (0.0, 0.4), lockstep=False))
    times, outputs = best(funcs, repeat)
    lockstep = times["frozen (lockstep)"]
    return {"grid_points": len(grid),
            "ms_per_point": {k: 1e3 * v / len(grid) for k, v in times.items()},
            "over_frozen_lockstep": {k: v / lockstep for k, v in times.items()},
            "analyses_per_point": {o: float(np.mean([r["evaluations"] for r in
                                                     outputs[o + " (lockstep)"]]))
                                   for o in OPTIONS},
            "crossing": {o: int(np.isfinite([r["theta_crit"] for r in
                                             outputs[o + " (lockstep)"]]).sum())
                         for o in OPTIONS}}


def response(repeat, duration):
    runs = {}
    for o in OPTIONS:
        equations = h.build_equations("seed-eq15", modes=2, coupling=0.0,
                                      coupling_model="compliance", inflow_dynamics=o)
        state = h.equilibria(equations, [0.2])[0]
        runs[o] = (lambda e=equations, s=state: simulate_equations(
            e, s, {"tip_lag": 1e-3}, duration=duration))
    times, outputs = best(runs, repeat)
    return {
        "revolutions": duration,
        "over_frozen": {o: times[o] / times["frozen"] for o in OPTIONS},
        "evaluations": {o: int(outputs[o].evaluations) for o in OPTIONS},
        "steps": {o: int(outputs[o].steps) for o in OPTIONS},
        "evaluations_per_step": {o: outputs[o].evaluations / outputs[o].steps
                                 for o in OPTIONS},
    }


def main(argv):
    quick = "--quick" in argv
    repeat = 1 if quick else 3
    out = {
        "linear_analysis": linear(repeat, 11 if quick else 31),
        "sweep_records": records(repeat, 2 if quick else 4),
        "critical_map": critical_map(repeat, 4 if quick else 8),
        "time_response": response(1 if quick else 2, 1.0 if quick else 2.0),
    }
    if "--json" in argv:
        print(json.dumps(out, indent=1))
        return
    la = out["linear_analysis"]
    print(f"linear analysis, seed-eq15 N = 6, {la['points']}-point θ sweep (states "
          + ", ".join(f"{o} {la['states'][o]}" for o in OPTIONS) + "):")
    for o in OPTIONS:
        print(f"  {o:13s} {la['per_point_over_eig'][o]:6.2f} x eig per point, "
              f"{la['over_frozen'][o]:5.2f} x frozen")
    sr = out["sweep_records"]
    print(f"sweep records, {sr['operating_points']} operating points:")
    for k, v in sr["ms_per_point"].items():
        print(f"  {k:26s} {v:7.2f} ms per point, {sr['over_frozen_one_by_one'][k]:5.2f} x "
              f"frozen one by one, {sr['over_frozen_lockstep'][k]:5.2f} x frozen in lockstep")
    cm = out["critical_map"]
    print(f"θ_crit map records, {cm['grid_points']} grid points, N = 6 (analyses per point "
          + ", ".join(f"{o} {cm['analyses_per_point'][o]:.1f}" for o in OPTIONS)
          + "; crossing " + ", ".join(f"{o} {cm['crossing'][o]}" for o in OPTIONS) + "):")
    for k, v in cm["ms_per_point"].items():
        print(f"  {k:26s} {v:7.1f} ms per point, {cm['over_frozen_lockstep'][k]:5.2f} x "
              "frozen in lockstep")
    tr = out["time_response"]
    print(f"time response, {tr['revolutions']:g} rev, N = 2:")
    for o in OPTIONS:
        print(f"  {o:13s} {tr['over_frozen'][o]:5.2f} x frozen, {tr['evaluations'][o]} "
              f"residual passes, {tr['steps'][o]} steps "
              f"({tr['evaluations_per_step'][o]:.1f} per step)")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main(sys.argv[1:])
