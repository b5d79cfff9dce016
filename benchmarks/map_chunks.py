"""The CPU cost of chunks of the 100 x 100 θ_crit map by request kind (issue 22, target 2).

The map of docs/sweeps.md "Speed" (``hingeless sweep --critical --grid
lambda_lag=0.02:0.2:100 --grid kappa=0.001:0.006:100``, ``seed-eq15``, 40 chunks of 256
points): the chunks given (default 20 and 21, few crossings; 2 and 3 have 321 crossing
points of 512) are computed in this process as a worker computes them
(``hingeless.studies.points.run_chunk``, BLAS on one thread, the allocator's setting), and
their CPU time (``time.process_time``) is split by the kinds of requests of each lockstep
round (``hingeless.analyses.lockstep.answer_steps``: the scan's eigenvalues-only steps,
the refinement's slopes, the names' Lock-number steps, trackings and full analyses), each
per point as a ratio to one bare 36 x 36 ``numpy.linalg.eig`` timed in the same process
(CPU time, best of three). One run: compare versions by alternating runs.

Run: ``.venv/bin/python benchmarks/map_chunks.py [CHUNK ...] [--json]``.
"""

from __future__ import annotations

import collections
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import eig_seconds  # noqa: E402

GRID = ("lambda_lag=0.02:0.2:100", "kappa=0.001:0.006:100")


def measure(chunks=(20, 21)):
    """CPU eig per point of the chunks ``chunks``, in all and by request kind."""
    import hingeless as h
    from hingeless.analyses import lockstep, requests
    from hingeless.blas_threads import limit_blas_threads
    from hingeless.heap import keep_freed_memory
    from hingeless.studies import points
    from hingeless.studies.grid import make_spec, parse_grids

    limit_blas_threads()
    keep_freed_memory()
    spec = make_spec(h.resolve_case("seed-eq15"), parse_grids(list(GRID)), critical=True)
    kinds = collections.defaultdict(lambda: [0, 0, 0.0])  # rounds, requests, seconds
    slopes = [0, 0.0]  # analyses, seconds
    answer_steps, together = lockstep.answer_steps, requests.EigenvalueSlopes.together

    def timed_answer(batch, runner_of, key_of=lockstep.structure_key):
        start = time.process_time()
        out = answer_steps(batch, runner_of, key_of)
        kind = "+".join(sorted({type(r).__name__ for r in batch}))
        entry = kinds[kind]
        entry[0] += 1
        entry[1] += len(batch)
        entry[2] += time.process_time() - start
        return out

    def timed_slopes(equations, batch):
        start = time.process_time()
        out = together(equations, batch)
        slopes[0] += sum(len(r.analyses) for r in batch)
        slopes[1] += time.process_time() - start
        return out

    matrix = np.random.default_rng(0).standard_normal((36, 36))
    lockstep.answer_steps, requests.EigenvalueSlopes.together = (timed_answer,
                                                                 staticmethod(timed_slopes))
    try:
        start = time.process_time()
        count = sum(len(points.run_chunk(spec, int(c))) for c in chunks)
        total = time.process_time() - start
    finally:
        lockstep.answer_steps, requests.EigenvalueSlopes.together = (
            answer_steps, staticmethod(together))
    eig = min(eig_seconds(matrix, 200, time.process_time) for _ in range(3))
    per = count * eig
    return {
        "chunks": list(chunks), "points": count, "eig_seconds": eig,
        "cpu_eigs_per_point": total / per,
        "kinds": {k: {"rounds": r, "requests": n, "eigs_per_point": s / per}
                  for k, (r, n, s) in sorted(kinds.items(), key=lambda kv: -kv[1][2])},
        "slopes": {"analyses": slopes[0], "eigs_per_point": slopes[1] / per},
        "load_average_1min": os.getloadavg()[0],
    }


def main(argv):
    chunks = [int(a) for a in argv if not a.startswith("--")] or [20, 21]
    out = measure(chunks)
    if "--json" in argv:
        print(json.dumps(out, indent=1))
        return
    print(f"chunks {out['chunks']} ({out['points']} points): {out['cpu_eigs_per_point']:.2f} x "
          f"eig per point of CPU (eig {out['eig_seconds'] * 1e3:.3f} ms, load "
          f"{out['load_average_1min']:.2f})")
    for kind, row in out["kinds"].items():
        print(f"  {kind:40s} rounds {row['rounds']:4d}  requests {row['requests']:6d}  "
              f"{row['eigs_per_point']:.2f} x")
    print(f"  of which the root slopes ({out['slopes']['analyses']} analyses) "
          f"{out['slopes']['eigs_per_point']:.2f} x")


if __name__ == "__main__":
    main(sys.argv[1:])
