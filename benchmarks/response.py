"""Speed of the time response (``simulate``), as ratios measured in one run.

The cost of an integrator step is divided by one bare ``numpy.linalg.eig`` of the
36 x 36 state matrix of the same blade (N = 6), timed in the same process and interleaved
with the runs, best of repeats (5 of the default Radau, 2 of the others; the machine is
shared: ratios, not seconds, are the figures to compare). Target: at most 3 eigs per step
(about 0.6 ms on an idle core).

Runs, each from the equilibrium plus ``tip_lag = 0.001``, rtol = 1e-6:

1. seed-eq15, R̄ = 0, θ = 0.2 (the docs/response.md case), 5 revolutions: the implicit
   Radau (``method="Radau"``, the default) and scipy's Radau on the explicit right-hand
   side (``"scipy-Radau"``, what ``simulate`` used before): steps, ms per step, eigs per
   step, batched residual passes and Jacobians per step, and the largest difference of
   the tip histories between the two.
2. The same with ``inflow_dynamics = "dynamic"`` (the inflow one more state) and
   ``"quasi-static"`` (an algebraic state; scipy's Radau solves it in every evaluation).
3. seed-eq15 as ``hingeless simulate`` runs it by default (R̄ = 1, θ = 0, 10 revolutions).

Each ratio is given twice: wall time (``time.perf_counter``) and the thread's CPU time
(``time.thread_time``, which leaves out the time the process waits for a core on a shared
machine), the eig timed the same way.

Run: ``make bench`` or ``.venv/bin/python benchmarks/response.py [--json] [--quick]``.
"""

from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

from hingeless.analyses.analysis import build_equations, equilibria
from hingeless.analyses.response import simulate_equations
from hingeless.analyses.stability import analyze

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import eig_seconds  # noqa: E402


def measure(settings, theta, duration, methods, repeat):
    equations = build_equations("seed-eq15", **settings)
    state = equilibria(equations, [theta])[0]
    matrix = analyze(build_equations("seed-eq15", **{**settings, "inflow_dynamics": "frozen"}),
                     state).state_matrix()
    disturbance = {"tip_lag": 1e-3}
    rows, responses = {}, {}
    eig = eig_cpu = np.inf
    for method in methods:
        best = best_cpu = np.inf
        # The default (the target's) best of more runs: they are short, and on a shared
        # machine the best of two often has no quiet stretch where the eigs had one.
        for _ in range(2 * repeat + 1 if method == "Radau" else repeat):
            eig = min(eig, eig_seconds(matrix))
            eig_cpu = min(eig_cpu, eig_seconds(matrix, timer=time.thread_time))
            start, start_cpu = time.perf_counter(), time.thread_time()
            response = simulate_equations(equations, state, disturbance, duration=duration,
                                          method=method)
            best = min(best, time.perf_counter() - start)
            best_cpu = min(best_cpu, time.thread_time() - start_cpu)
        eig = min(eig, eig_seconds(matrix))
        eig_cpu = min(eig_cpu, eig_seconds(matrix, timer=time.thread_time))
        responses[method] = response
        rows[method] = {"steps": response.steps, "seconds": best, "cpu_seconds": best_cpu,
                        "ms_per_step": 1e3 * best / response.steps,
                        "cpu_ms_per_step": 1e3 * best_cpu / response.steps,
                        "evaluations_per_step": response.evaluations / response.steps}
    for row in rows.values():
        row["eigs_per_step"] = row["ms_per_step"] / (1e3 * eig)
        row["cpu_eigs_per_step"] = row["cpu_ms_per_step"] / (1e3 * eig_cpu)
    out = {"settings": settings, "theta": theta, "revolutions": duration,
           "eig_ms": 1e3 * eig, "eig_cpu_ms": 1e3 * eig_cpu, "methods": rows}
    if len(responses) == 2:
        a, b = responses.values()
        size = max(np.max(np.abs(d)) for d in b.tip_deviation().values())
        out["max_difference_over_motion"] = max(
            float(np.max(np.abs(getattr(a, k) - getattr(b, k))))
            for k in ("tip_flap", "tip_lag", "tip_twist")) / size
    return out


def main(argv):
    quick = "--quick" in argv
    repeat = 1 if quick else 2
    load = os.getloadavg()[0]
    both = ("Radau", "scipy-Radau")
    result = {
        "docs_case": measure({"coupling": 0.0}, 0.2, 2 if quick else 5, both, repeat),
        "dynamic_inflow": measure({"coupling": 0.0, "inflow_dynamics": "dynamic"}, 0.2,
                                  1 if quick else 2, both, repeat),
        "quasi_static_inflow": measure({"coupling": 0.0, "inflow_dynamics": "quasi-static"},
                                       0.2, 1 if quick else 2, both, repeat),
        "default_command": measure({}, 0.0, 2 if quick else 10, ("Radau",), repeat),
        "load_average_1min": [load, os.getloadavg()[0]], "cpus": os.cpu_count(),
    }
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    titles = {"docs_case": "seed-eq15, R̄ = 0, θ = 0.2",
              "dynamic_inflow": "seed-eq15, R̄ = 0, θ = 0.2, dynamic inflow",
              "quasi_static_inflow": "seed-eq15, R̄ = 0, θ = 0.2, quasi-static inflow",
              "default_command": "seed-eq15 (R̄ = 1), θ = 0: `hingeless simulate`'s default"}
    print("time response, N = 6 (36 states), tip_lag = 0.001, rtol = 1e-6; per integrator step")
    for key, title in titles.items():
        r = result[key]
        print(f"{title}, {r['revolutions']:g} rev (eig {r['eig_ms']:.3f} ms, CPU"
              f" {r['eig_cpu_ms']:.3f} ms):")
        for method, row in r["methods"].items():
            print(f"   {method:12s} {row['steps']:6d} steps {row['seconds']:7.2f} s"
                  f" {row['ms_per_step']:7.3f} ms/step = {row['eigs_per_step']:6.2f} x eig"
                  f" per step (CPU {row['cpu_eigs_per_step']:.2f}; target <= 3),"
                  f" {row['evaluations_per_step']:.2f} residual passes/step")
        if "max_difference_over_motion" in r:
            print(f"   largest difference of the tip histories: "
                  f"{r['max_difference_over_motion']:.1e} of the motion (rtol 1e-6)")
    before, after = result["load_average_1min"]
    print(f"({result['cpus']} CPUs; 1-minute load average {before:.2f} before, {after:.2f}"
          " after)")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main(sys.argv[1:])
