"""Time and peak memory against the number of stations of a section table (issue 18 item 4).

The example blade of ``examples/hingeless-soft-inplane.toml`` (SI table, root cutout,
pretwist, cg offset; N = 6, Greenberg) resampled onto S equally spaced stations, for
S = 10, 30, 100, 200, 300, 700, 2000: ``hingeless frequencies`` (the equilibrium and the
named roots at θ = 0, ``hingeless.frequencies``) and ``hingeless flutter`` (the critical
pitch search over 0–0.6 rad, ``hingeless.critical_pitch``). Each station count runs in a
fresh process (one BLAS thread): the CPU time of each command from the case file to its
result (the equations built inside it), then, caches cleared, the peak traced by
``tracemalloc`` over both commands (numpy's buffers: what the computation holds) and the
process's maximum resident set (with the interpreter and libraries, ~110 MB).

A composite rule of 8 Gauss points per interval between stations (docs/theory.md §16.3)
gives G = 8(S − 1) nodes above ~6 stations; cost and memory must grow like G, not G²: the
summary gives t(2000)/t(200) and peak(2000)/peak(200) against G(2000)/G(200) = 10.0.

Run: ``.venv/bin/python benchmarks/stations.py [--json] [S ...]``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

STATIONS = (10, 30, 100, 200, 300, 700, 2000)
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "hingeless-soft-inplane.toml"


def write_case(stations: int, folder: Path) -> Path:
    """The example's case file with its table resampled onto ``stations`` stations."""
    import numpy as np

    lines = EXAMPLE.with_name("hingeless-soft-inplane-sections.csv").read_text().splitlines()
    rows = [line for line in lines if not line.startswith("#")]
    names = rows[0].split(",")
    data = np.array([[float(v) for v in row.split(",")] for row in rows[1:]])
    r = np.linspace(data[0, 0], data[-1, 0], stations)
    columns = [r] + [np.interp(r, data[:, 0], data[:, k]) for k in range(1, len(names))]
    k1, k2 = columns[names.index("mass_radius_flap")], columns[names.index("mass_radius_lag")]
    columns[names.index("mass_radius")] = np.sqrt(k1**2 + k2**2)  # k_m² = k_m1² + k_m2²
    table = folder / f"sections-{stations}.csv"
    table.write_text(rows[0] + "\n" + "\n".join(
        ",".join(repr(float(c[k])) for c in columns) for k in range(stations)) + "\n")
    case = folder / f"case-{stations}.toml"
    case.write_text(EXAMPLE.read_text().replace("hingeless-soft-inplane-sections.csv",
                                                table.name))
    return case


def measure(path: str) -> dict:
    """One station count, in this process: CPU seconds per command, traced peak, max RSS."""
    import resource
    import time
    import tracemalloc

    import hingeless as h
    from hingeless.analyses import analysis
    from hingeless.model import modes

    def run():
        case = h.load_case(path)
        start = time.process_time()
        h.frequencies(case, 0.0)
        middle = time.process_time()
        h.critical_pitch(case, 0.0, 0.6)
        return case, middle - start, time.process_time() - middle

    h.frequencies("seed-eq15", 0.0)  # imports and first-call costs outside the timing
    case, frequencies, flutter = run()
    for cached in (analysis._equations, modes._elastic_basis, modes.composite_quadrature):
        cached.cache_clear()
    tracemalloc.start()
    run()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    equations = h.build_equations(case)
    return {"stations": len(case.blade.sections.r), "nodes": int(equations.basis.x.size),
            "frequencies_seconds": frequencies, "flutter_seconds": flutter,
            "traced_peak_bytes": peak, "estimated_point_bytes": equations.jet_bytes(1),
            "max_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}


def main(argv):
    if argv[:1] == ["--one"]:
        print(json.dumps(measure(argv[1])))
        return
    counts = [int(a) for a in argv if not a.startswith("--")] or list(STATIONS)
    environment = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    results = []
    with tempfile.TemporaryDirectory() as folder:
        for stations in counts:
            case = write_case(stations, Path(folder))
            done = subprocess.run([sys.executable, __file__, "--one", str(case)],
                                  capture_output=True, text=True, env=environment,
                                  check=True)
            results.append(json.loads(done.stdout))
    summary = {}
    by_count = {r["stations"]: r for r in results}
    if 200 in by_count and 2000 in by_count:
        a, b = by_count[200], by_count[2000]
        summary = {"nodes_ratio": b["nodes"] / a["nodes"],
                   "frequencies_ratio": b["frequencies_seconds"] / a["frequencies_seconds"],
                   "flutter_ratio": b["flutter_seconds"] / a["flutter_seconds"],
                   "traced_peak_ratio": b["traced_peak_bytes"] / a["traced_peak_bytes"]}
    if "--json" in argv:
        print(json.dumps({"results": results, "2000_over_200": summary}, indent=2))
        return
    print("section tables of S stations (the soft-in-plane example resampled), N = 6, "
          "CPU time per command, one BLAS thread")
    print(f"{'S':>6} {'nodes':>7} {'frequencies':>12} {'flutter':>9} {'traced peak':>12} "
          f"{'max RSS':>9} {'per point':>10}")
    for r in results:
        print(f"{r['stations']:>6} {r['nodes']:>7} {r['frequencies_seconds']:>10.2f} s "
              f"{r['flutter_seconds']:>7.2f} s {r['traced_peak_bytes'] / 1e6:>9.0f} MB "
              f"{r['max_rss_bytes'] / 1e6:>6.0f} MB {r['estimated_point_bytes'] / 1e6:>7.0f} MB")
    if summary:
        print(f"2000 against 200 stations: nodes x {summary['nodes_ratio']:.2f}, frequencies "
              f"x {summary['frequencies_ratio']:.2f}, flutter x {summary['flutter_ratio']:.2f}, "
              f"traced peak x {summary['traced_peak_ratio']:.2f} (linear: ~10; quadratic: "
              "~100)")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main(sys.argv[1:])
