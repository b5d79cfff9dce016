"""Where the cost of one analysis in lockstep goes (issue 22, targets 1 and 2).

1. The 12 x 12 θ_crit map of ``benchmarks/speed.py`` (``seed-eq15`` over lambda_lag x kappa,
   N = 6, one chunk of 144 points carried at once (``CRITICAL_WINDOW`` = 256), the map search
   with its names, ``lockstep.critical_points``): its CPU time per point and per analysis,
   split into the parts of a lockstep round (the batched Newton: its residuals, its
   exact-Jacobian passes and the rest; the jet pass of the linearization; the stacked
   ``eigvals`` and ``eig``; the starts and the packaging; the request generators' own
   Python, what is left outside the engine), each per point as a ratio to one bare
   36 x 36 ``numpy.linalg.eig`` timed in the same process (CPU time of the thread, best of
   ``--repeat`` runs, each part its own best); the batch sizes of the rounds (requests of
   each kind, points per jet pass and per ``eigvals``), exact counts.
2. The parts of one round against the batch size P: the jet pass, the static-Jacobian
   pass, the static residual, the stacked ``eigvals`` and the subset selection, per call
   in eigs: a fixed part (P = 1) and a part per point.
3. The page faults of a jet pass repeated, with and without the allocator setting of
   :func:`hingeless.heap.keep_freed_memory` (each in a fresh process; exact counts from the
   kernel, and the pass's time).

Run: ``.venv/bin/python benchmarks/analysis_cost.py [--json] [--repeat R] [--rounds]``
(``--rounds``: also print the requests of every round). BLAS on one thread and the allocator's
setting (:func:`hingeless.heap.keep_freed_memory`), as the command line runs them.
"""

from __future__ import annotations

import collections
import json
import os
import subprocess
import sys
import time

import numpy as np

import hingeless as h
from hingeless.blas_threads import limit_blas_threads
from hingeless.heap import keep_freed_memory

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import speed  # noqa: E402
from timing import eig_seconds  # noqa: E402

CLOCK = time.thread_time


def reference_matrix():
    return speed.reference_matrix(h.build_equations("seed-eq15"))


def eig_cpu(matrix, repeat=7):
    return min(eig_seconds(matrix, 40, CLOCK) for _ in range(repeat))


def map_equations(size=12):
    from hingeless.studies.points import map_seeds

    spec = speed.map_spec(size, chunk_points=size * size)
    equations = [h.build_equations(spec.point_case(f)) for f in range(spec.size)]
    return equations, map_seeds(list(range(spec.size)), spec.shape)


PARTS = (  # (owner, attribute, label, points of a call)
    ("LockstepEngine", "answer", "the engine's rounds (all below)", lambda a: len(a[1])),
    ("LockstepPath", "solve", "  batched Newton", lambda a: len(a[1])),
    ("LockstepPath", "static_residual", "    its static residuals", lambda a: a[2].shape[0]),
    ("LockstepPath", "jacobians", "    its exact-Jacobian passes", lambda a: a[2].shape[0]),
    ("LockstepPath", "linear", "  linearization and eigen-analysis", lambda a: len(a[1])),
    ("LockstepPath", "linearize", "    the jet pass", None),
    ("stacked_eigenvalues", None, "    stacked eigvals (eigenvalues only)",
     lambda a: a[0].shape[0]),
    ("stacked_eigen_analysis", None, "    stacked eig (full analyses)",
     lambda a: a[0].shape[0]),
    ("LockstepPath", "_start", "  Newton's starts (predictors)", None),
    ("LockstepPath", "package", "  the equilibria packaged", None),
)


def instrumented_map(equations, seeds, repeat):
    """CPU seconds of the map and of each part (each its best of ``repeat`` runs), calls and
    points per part, the analyses by kind and the requests of each round."""
    from hingeless.analyses import analysis, lockstep, naming

    spent, calls, points = (collections.defaultdict(float) for _ in range(3))
    originals = []

    def wrap(owner, name, label, size):
        target = getattr(lockstep, owner)
        holder, attribute = (target, name) if name else (lockstep, owner)
        function = getattr(holder, attribute)
        originals.append((holder, attribute, function))

        def wrapper(*args, **kwargs):
            start = CLOCK()
            try:
                return function(*args, **kwargs)
            finally:
                spent[label] += CLOCK() - start
                calls[label] += 1
                if size is not None:
                    points[label] += size(args)
        setattr(holder, attribute, wrapper)

    for part in PARTS:
        wrap(*part)
    rounds = []
    answer = lockstep.answer_steps

    def logged(requests, *args, **kwargs):
        rounds.append(dict(collections.Counter(r.kind for r in requests)))
        return answer(requests, *args, **kwargs)
    lockstep.answer_steps = logged
    best, best_parts = np.inf, {}
    try:
        for _ in range(repeat):
            analysis._equations.cache_clear()
            analysis.equivalent_rigid_frequencies.cache_clear()
            naming._ZERO_NAMES.clear()
            spent.clear(), calls.clear(), points.clear(), rounds.clear()
            stats = {}
            start = CLOCK()
            lockstep.critical_points(equations, 0.0, 0.6, seeds=seeds, stats=stats)
            best = min(best, CLOCK() - start)
            for label, seconds in spent.items():
                best_parts[label] = min(best_parts.get(label, np.inf), seconds)
    finally:
        lockstep.answer_steps = answer
        for holder, attribute, function in originals:
            setattr(holder, attribute, function)
    return best, best_parts, dict(calls), dict(points), stats, list(rounds)


def per_batch_size(sizes=(1, 8, 22, 64, 144), repeat=5, number=20):
    """Per call of each part of a round at P points, in seconds (best of ``repeat``)."""
    from hingeless.analyses import lockstep

    equations, _ = map_equations()
    path = lockstep.LockstepPath(equations)
    n = path.size
    out = {}
    for P in sizes:
        index = np.arange(P)
        subset = path.points(index)
        z = np.random.default_rng(P).normal(size=(P, n + 1)) * 1e-2
        theta = np.full(P, 0.1)
        lin, mass, damping, stiffness, _ = path.linearize(subset, z, theta)
        parts = {"jet pass": lambda: path.linearize(subset, z, theta),
                 "static-Jacobian pass": lambda: path.jacobians(subset, z, theta),
                 "static residual": lambda: path.static_residual(subset, z, theta),
                 "stacked eigvals": lambda: lockstep.stacked_eigenvalues(mass, damping,
                                                                        stiffness),
                 "subset selection": lambda: lockstep._subset(path.stacked, index)}
        out[P] = {name: min(_timed(f, number) for _ in range(repeat))
                  for name, f in parts.items()}
    return out


def _timed(function, number):
    start = CLOCK()
    for _ in range(number):
        function()
    return (CLOCK() - start) / number


_FAULTS = """
import resource, sys, time
import numpy as np
import hingeless as h
from hingeless.heap import keep_freed_memory
from hingeless.model.stacking import stack_equations
if sys.argv[1] == "set":
    keep_freed_memory()
case = h.resolve_case("seed-eq15")
P = int(sys.argv[2])
stack = stack_equations([h.build_equations(case.replace(kappa=k))
                         for k in np.linspace(0.001, 0.006, P)])
q = np.full((P, stack.size), 1e-3)
stack.linearization(q, 0.1, 0.01, with_theta=True)
before, start = resource.getrusage(resource.RUSAGE_SELF).ru_minflt, time.thread_time()
for _ in range(20):
    stack.linearization(q, 0.1, 0.01, with_theta=True)
print((resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / 20,
      (time.thread_time() - start) / 20)
"""


def page_faults(sizes=(22, 64, 144)):
    """Page faults and CPU seconds per jet pass, repeated in a fresh process, with the
    allocator's defaults and with :func:`hingeless.heap.keep_freed_memory`."""
    from hingeless.heap import USER_VARIABLES

    environment = {k: v for k, v in os.environ.items() if k not in USER_VARIABLES}
    environment["OPENBLAS_NUM_THREADS"] = "1"
    out = {}
    for P in sizes:
        for mode in ("default", "set"):
            run = subprocess.run([sys.executable, "-c", _FAULTS, mode, str(P)],
                                 capture_output=True, text=True, check=True,
                                 env=environment)
            faults, seconds = (float(v) for v in run.stdout.split())
            out.setdefault(P, {})[mode] = {"faults": faults, "seconds": seconds}
    return out


def main(argv):
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    limit_blas_threads(1)  # as the command line, its workers and run_sweep run
    keep_freed_memory()
    load = os.getloadavg()[0]
    matrix = reference_matrix()
    equations, seeds = map_equations()
    lockstep_map = instrumented_map(equations, seeds, repeat)
    eig = eig_cpu(matrix)
    batch = per_batch_size()
    faults = page_faults()
    eig = min(eig, eig_cpu(matrix))
    seconds, parts, calls, points, stats, rounds = lockstep_map
    P = len(equations)
    analyses = sum(v for k, v in stats.items() if k.startswith(("batched_", "single_"))
                   and not k.endswith("tracking"))
    result = {
        "eig_cpu_seconds": eig, "points": P, "analyses_per_point": analyses / P,
        "map_cpu_eigs_per_point": seconds / P / eig,
        "map_cpu_eigs_per_analysis": seconds / analyses / eig,
        "parts_eigs_per_point": {label: parts[label] / P / eig for _, _, label, _ in PARTS
                                 if label in parts},
        "outside_the_engine_eigs_per_point":
            (seconds - parts["the engine's rounds (all below)"]) / P / eig,
        "calls": {k: int(v) for k, v in calls.items()},
        "points_per_call": {k: points[k] / calls[k] for k in points},
        "rounds": len(rounds),
        "rounds_of_one_kind": sum(1 for r in rounds if len(r) == 1),
        "rounds_with_at_most_10_requests": sum(1 for r in rounds if sum(r.values()) <= 10),
        "requests_per_round": [sum(r.values()) for r in rounds],
        "batch_parts_eigs_per_call": {str(k): {n: s / eig for n, s in v.items()}
                                      for k, v in batch.items()},
        "jet_pass_page_faults": {str(k): v for k, v in faults.items()},
        "load_average_1min": [load, os.getloadavg()[0]],
    }
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    print(f"1. the 12 x 12 map (map search with names, one chunk of {P}, all at once):"
          f" {result['map_cpu_eigs_per_point']:.2f} x eig per point of CPU time,"
          f" {result['analyses_per_point']:.2f} analyses per point,"
          f" {result['map_cpu_eigs_per_analysis']:.2f} x eig per analysis")
    for label, value in result["parts_eigs_per_point"].items():
        count = result["calls"][label]
        each = result["points_per_call"].get(label)
        extra = f"{count} calls" + ("" if each is None else f", {each:.1f} points each")
        print(f"   {label:<44s} {value:6.2f} x eig per point  ({extra})")
    print(f"   {'the request generators (outside the engine)':<44s}"
          f" {result['outside_the_engine_eigs_per_point']:6.2f} x eig per point")
    print(f"   rounds {result['rounds']}, each of one kind: {result['rounds_of_one_kind']};"
          f" with at most 10 requests: {result['rounds_with_at_most_10_requests']}")
    if "--rounds" in argv:
        for k, r in enumerate(rounds):
            print(f"     round {k}: {r}")
    print("2. one call of each part against the batch size P (x eig per call):")
    for size, row in result["batch_parts_eigs_per_call"].items():
        print(f"   P = {size:>3s}: " + ", ".join(f"{n} {v:.2f}" for n, v in row.items()))
    print("3. a jet pass repeated in a fresh process: page faults and ms per pass, the"
          " allocator's defaults -> hingeless.heap.keep_freed_memory:")
    for size, row in result["jet_pass_page_faults"].items():
        d, s = row["default"], row["set"]
        print(f"   P = {size:>3s}: {d['faults']:8.0f} -> {s['faults']:4.0f} faults,"
              f" {d['seconds'] * 1e3:6.2f} -> {s['seconds'] * 1e3:6.2f} ms")
    print(f"   (eig {eig * 1e3:.3f} ms of CPU; 1-minute load average"
          f" {result['load_average_1min'][0]:.2f} before, {result['load_average_1min'][1]:.2f}"
          " after)")


if __name__ == "__main__":
    main(sys.argv[1:])
