"""What the names of a θ_crit map's results cost, by the kind of analysis they ask for.

The map of ``speed.py``'s ``critical_map`` (K × K over ``lambda_lag`` × ``kappa`` of
``seed-eq15``, N = 6, chunks of ``CRITICAL_CHUNK`` points, the map search) is searched once;
then the names of its results (``critical_result_steps`` of every point after its search,
in lockstep, as ``lockstep.critical_points`` runs them) are timed alone, in CPU time, against
a bare ``numpy.linalg.eig`` of the 36 × 36 state matrix interleaved with them (best of the
repeats). Reported:

* the names' CPU time per map point in eigs;
* the full analyses per crossing point by kind (``analyze``: the reported result's own
  and θ = 0's, at the scan's first point (``step`` before 2026-12-24 15:30 UTC: θ = 0
  solved again), ``lock``: the Lock-number steps from vacuum, ``track``: the θ steps of at
  most 0.05 rad between), and the count ``label_roots``' rule asks for: per crossing point
  1 + the Lock-number steps + (the steps of ``continuation_path([θ_crit])`` − 1), the last
  one being the result's own analysis;
* per kind its CPU time per request in eigs (the rounds timed as the lockstep engine
  answers them; a round that mixes kinds, e.g. ``track+tracking``, under their names
  joined, per request of any of them).

Run: ``.venv/bin/python benchmarks/names.py [--map K] [--repeat R] [--json]`` (one BLAS
thread and :func:`hingeless.heap.keep_freed_memory`, as the command line runs; before
2026-12-24 10:50 UTC this script ran on the allocator's defaults).
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections import Counter, defaultdict

import numpy as np

import hingeless as h

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed import map_names, map_search, map_spec, reference_matrix  # noqa: E402
from timing import eig_seconds  # noqa: E402


class TimedEngine:
    """A chunk's lockstep engine whose rounds are timed by the kinds they answer."""

    def __init__(self, engine, seconds, requests):
        self.engine, self.seconds, self.requests = engine, seconds, requests

    def answer(self, requests):
        start = time.thread_time()
        out = self.engine.answer(requests)
        kind = "+".join(sorted({r.kind for r in requests}))
        self.seconds[kind] += time.thread_time() - start
        self.requests[kind] += len(requests)
        return out


def names(chunks, stats=None, seconds=None, requests=None):
    """The names of every point's result, chunk by chunk (:func:`speed.map_names`; with
    ``seconds``, its rounds timed by kind); the results."""
    return map_names(chunks, stats, None if seconds is None
                     else lambda engine: TimedEngine(engine, seconds, requests))


def rule_count(equations, theta_crit: float) -> int:
    """Full analyses ``label_roots``' rule asks for to name a crossing at θ_crit: θ = 0,
    the Lock-number steps, the θ steps between, the result's own."""
    from hingeless.analyses.equilibrium import continuation_path
    from hingeless.analyses.naming import _lock_path

    lock_steps = len(_lock_path(float(equations.blade.lock_number))) - 1
    return 1 + lock_steps + len(continuation_path([theta_crit])[0]) - 1


def measure(size=12, repeat=3):
    load = os.getloadavg()[0]
    spec = map_spec(size)
    chunks = map_search(spec, [h.build_equations(spec.point_case(f)) for f in range(spec.size)])
    matrix = reference_matrix(h.build_equations(h.resolve_case("seed-eq15")))
    points = sum(len(c[1]) for c in chunks)
    names(chunks)  # warm
    best, eig = np.inf, np.inf
    for _ in range(repeat):
        start = time.thread_time()
        names(chunks)
        best = min(best, (time.thread_time() - start) / points)
        eig = min(eig, eig_seconds(matrix, timer=time.thread_time))
    stats, seconds, requests = {}, defaultdict(float), Counter()
    results = names(chunks, stats, seconds, requests)
    equations = [e for c in chunks for e in c[1]]
    crossing = [(e, r) for e, r in zip(equations, results)
                if r.theta_crit is not None and not r.at_start]
    kinds = Counter()
    for key, count in stats.items():
        if key.startswith(("batched_", "single_")) and not key.endswith("tracking"):
            kinds[key.split("_", 1)[1]] += count
    rule = sum(rule_count(e, r.theta_crit) for e, r in crossing)
    return {"grid": f"{size} x {size}", "points": points, "crossing_points": len(crossing),
            "names_cpu_eigs_per_point": best / eig,
            "full_analyses_per_crossing_point": sum(kinds.values()) / max(len(crossing), 1),
            "by_kind_per_crossing_point": {k: v / max(len(crossing), 1)
                                           for k, v in sorted(kinds.items())},
            "rule_analyses_per_crossing_point": rule / max(len(crossing), 1),
            "cpu_eigs_per_request": {k: seconds[k] / requests[k] / eig
                                     for k in sorted(requests)},
            "eig_seconds": eig, "load_average_1min": [load, os.getloadavg()[0]]}


def main(argv):
    size = int(argv[argv.index("--map") + 1]) if "--map" in argv else 12
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    result = measure(size, repeat)
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    print(f"names of the {result['grid']} theta_crit map ({result['crossing_points']} of"
          f" {result['points']} points cross): {result['names_cpu_eigs_per_point']:.2f} x eig"
          " per map point in CPU time")
    print(f"full analyses per crossing point {result['full_analyses_per_crossing_point']:.2f}"
          f" (label_roots' rule: {result['rule_analyses_per_crossing_point']:.2f}): " + ", ".join(
              f"{k} {v:.2f}" for k, v in result["by_kind_per_crossing_point"].items()))
    print("CPU x eig per request: " + ", ".join(
        f"{k} {v:.2f}" for k, v in result["cpu_eigs_per_request"].items()))
    print(f"(eig {result['eig_seconds'] * 1e3:.3f} ms, load {result['load_average_1min']})")


if __name__ == "__main__":
    # As the command line and its workers run (and speed.py measures): one BLAS thread
    # unless the environment sets the threads, the allocator keeping the memory numpy
    # frees (hingeless.heap: without it, the large rounds' arrays are mapped anew each time).
    from hingeless.blas_threads import limit_blas_threads
    from hingeless.heap import keep_freed_memory

    limit_blas_threads(1)
    keep_freed_memory()
    main(sys.argv[1:])
