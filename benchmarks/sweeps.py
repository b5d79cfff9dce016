"""Speed of sweeps, reported as ratios measured in one run.

1. Cost per operating point of an eigenvalue sweep (equilibrium by continuation,
   linearization, eigen-analysis and mode tracking; N = 6, 36 states), as a ratio to one
   bare ``numpy.linalg.eig`` of the same 36 x 36 state matrix timed in the same process,
   with the parts of that cost as ratios too, and the cost of one residual row against
   the number of rows in a batch (why batching more points per residual call does not
   help here).
2. A θ_crit map at N = 6 (``--map`` K gives a K x K grid over lambda_lag x kappa; default
   10 x 10): grid points per second on one and on two local worker processes, and the
   speed-up; the time of the full 100 x 100 map is extrapolated from it. For comparison,
   the CPUs the workers actually got and the machine's own speed-up of two processes of
   bare eig loops (the ceiling for any 2-worker speed-up here).
3. How the cost per operating point grows with N (N = 4, 6, 10, 16, 20), as a ratio to
   the eig at the same N and to the cost at N = 6.
4. End to end (``--end-to-end`` runs only this): the 1,240-operating-point eigenvalue
   sweep of ``benchmarks/speed.py`` (31 ``lambda_lag`` values x the 40-point θ axis 0 to
   0.39, N = 6) as ``hingeless sweep ... --out FILE`` runs it, in a fresh process each
   time: from the CLI entry (``hingeless.interfaces.cli.app`` called, ``import hingeless``
   done: start-up is its own target) to the NetCDF file written, every import the command
   makes on the way included (h5netcdf with h5py, and typer's pydantic; no longer xarray,
   pandas, scipy.optimize nor dask.array); per operating point as a ratio to one bare
   36 x 36 ``numpy.linalg.eig`` timed right after the command in the same process (wall
   time; and CPU time, the command's with its workers' over the eig's). On 1 and 2
   workers with the default chunks (2 of 16 and 15 points), on 1 worker in one chunk of
   31, and on 1 and 2 workers in the previous default chunks (4 of 8, ``--chunk-size
   8``); with the whole command's wall time (interpreter start-up included) for
   information.

   ``--stages`` (alone or with ``--end-to-end``): the CPU time of each stage of that
   command in one chunk of 31 on one process (the case and specification, the chunk, the
   Dataset's arrays (``assemble_plain``: no xarray), the NetCDF file (h5netcdf, with the
   wait for the last chunk file), the rest), per operating point over one eig's CPU time
   in the same process.

Timings interleave the thing measured with its reference and keep the best of several
repeats, so that both see the same machine load. Run:
``.venv/bin/python benchmarks/sweeps.py [--json] [--map K] [--quick] [--end-to-end]
[--stages]``.
"""

from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

import hingeless as h

from hingeless.studies import execution, sweeps
from hingeless.model.equations import COMPLEX_STEP
from hingeless.analyses.stability import eigen_analysis, state_matrix
from hingeless.analyses.stability import sweep as theta_sweep
from hingeless.analyses.tracking import track_branches

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import relative_to_n6  # noqa: E402

THETAS = tuple(np.linspace(0.0, 0.4, 41))


def best(func, repeat=5, number=1):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            func()
        times.append((time.perf_counter() - start) / number)
    return min(times)


def eig_seconds(matrix, number=50):
    return best(lambda: np.linalg.eig(matrix), repeat=3, number=number)


def reference_matrix(eqs, theta=0.2):
    st = theta_sweep(eqs, np.linspace(0.0, theta, int(round(theta / 0.01)) + 1))[-1]
    return st, state_matrix(st.mass, st.damping, st.stiffness)


def per_point(modes=6, repeat=5):
    """Seconds per operating point of an eigenvalue sweep, and its parts, against eig."""
    case = h.resolve_case("seed-eq15", modes=modes)
    eqs = h.build_equations(case)
    st, matrix = reference_matrix(eqs)
    path_points = len(sweeps.theta_path(THETAS)[0])
    sweeps.eigen_point(case, THETAS)  # warm caches
    point, eig = np.inf, np.inf
    for _ in range(repeat):  # interleaved
        point = min(point, best(lambda: sweeps.eigen_point(case, THETAS), repeat=1)
                    / path_points)
        eig = min(eig, eig_seconds(matrix))
    out = {"modes": modes, "states": matrix.shape[0], "points": path_points,
           "per_point_seconds": point, "eig_seconds": eig, "per_point_over_eig": point / eig}
    if modes != 6:
        return out
    # The parts, each as a ratio to the same eig.
    eq = st.equilibrium
    q, theta, lam = eq.coordinates, eq.theta, eq.inflow
    lin = best(lambda: eqs.linearize(q, theta, lam, with_inflow=True), number=20)
    mass, damping, stiffness = st.mass, st.damping, st.stiffness
    eigen = best(lambda: eigen_analysis(mass, damping, stiffness, eqs.structural_mass,
                                        eqs.directions), number=20)
    residual = best(lambda: eqs.static_residual(q, theta, lam), number=50)
    solved = theta_sweep(eqs, np.linspace(0.0, 0.4, 41))
    values = [s.eigenvalues for s in solved]
    vectors = [s.modes for s in solved]
    thetas = [s.theta for s in solved]
    tracking = best(lambda: track_branches(values, vectors, thetas,
                                           weights=eqs.structural_mass), repeat=3) / 41
    old = best(lambda: theta_sweep(eqs, np.linspace(0.0, 0.4, 41)), repeat=3) / 41
    out["parts_over_eig"] = {
        "linearization (M, C, K, dR/dlambda)": lin / eig,
        "eigen-analysis (state matrix, eig, energy fractions)": eigen / eig,
        "one static residual (a Newton iteration)": residual / eig,
        "mode tracking (MAC + assignment)": tracking / eig,
    }
    out["stability_sweep_per_point_over_eig"] = old / eig
    out["newton_iterations_per_point"] = float(np.mean(
        [s.equilibrium.iterations for s in solved[1:]]))
    out["residual_row_microseconds"] = residual_rows(eqs, q, theta, lam)
    return out


def residual_rows(eqs, q, theta, lam):
    """Cost of one complex-step residual row against the rows per call."""
    out = {}
    for rows in (1, 19, 38, 76, 152):
        batch = np.tile(q, (rows, 1)) + 1j * COMPLEX_STEP
        thetas, inflows = np.full(rows, theta), np.full(rows, lam) + 0j
        seconds = best(lambda: eqs.residual(batch, theta=thetas, inflow=inflows), number=10)
        out[rows] = seconds / rows * 1e6
    return out


def _pool(workers):
    pool = execution.process_pool(workers)  # the pool of --workers N
    # Start the workers and import hingeless there before timing.
    list(pool.map(_warm, range(2 * workers)))
    return pool


def _worker_cpu_seconds(pool):
    """CPU time used so far by the pool's worker processes (psutil)."""
    import psutil

    total = 0.0
    for process in list(getattr(pool, "_processes", {}).values()):
        try:
            times = psutil.Process(process.pid).cpu_times()
        except (psutil.Error, ValueError):
            continue
        total += times.user + times.system
    return total


def _warm(_):
    import hingeless.studies.sweeps  # noqa: F401
    return 0


def _eig_loop(seed):
    matrix = np.random.default_rng(seed).normal(size=(36, 36))
    start = time.perf_counter()
    for _ in range(2000):
        np.linalg.eig(matrix)
    return time.perf_counter() - start


def machine_scaling():
    """Speed-up of two processes running bare eig loops against one: the ceiling that the
    machine itself sets for any 2-worker speed-up (shared caches, other load)."""
    best_one, best_two = np.inf, np.inf
    for _ in range(2):
        pool = _pool(1)
        try:
            best_one = min(best_one, list(pool.map(_eig_loop, [0]))[0])
        finally:
            pool.shutdown()
        pool = _pool(2)
        try:
            start = time.perf_counter()
            list(pool.map(_eig_loop, [0, 1]))
            best_two = min(best_two, time.perf_counter() - start)
        finally:
            pool.shutdown()
    return 2 * best_one / best_two


def critical_map(size=10):
    """Points per second of a size x size θ_crit map on 1 and 2 local processes."""
    grid = {"lambda_lag": np.linspace(0.02, 0.2, size),
            "kappa": np.linspace(0.001, 0.006, size)}
    spec = sweeps.make_spec(h.resolve_case("seed-eq15"), sweeps.axes_of(grid),
                            critical=True)
    out = {"grid": f"{size} x {size}", "points": spec.size, "chunk_points": spec.chunk_points}
    results = {}
    for repeat in range(2):  # alternate 1 and 2 workers; keep the best of each
        for workers in (1, 2):
            pool = _pool(workers)
            try:
                cpu = -_worker_cpu_seconds(pool)
                start = time.perf_counter()
                results[workers] = sweeps.run_sweep(spec, executor=pool)
                seconds = time.perf_counter() - start
                cpu += _worker_cpu_seconds(pool)
            finally:
                pool.shutdown()
            key = f"workers_{workers}_seconds"
            if seconds < out.get(key, np.inf):
                out[key] = seconds
                out[f"workers_{workers}_points_per_second"] = spec.size / seconds
                # CPUs the workers actually got on average (at most `workers`).
                out[f"workers_{workers}_cpus_used"] = cpu / seconds
    out["speedup_2_over_1"] = out["workers_1_seconds"] / out["workers_2_seconds"]
    out["machine_speedup_2_over_1_bare_eig"] = machine_scaling()
    out["identical"] = bool(results[1].identical(results[2]))
    rate = out["workers_2_points_per_second"]
    out["extrapolated_100x100_hours_2_workers"] = 1e4 / rate / 3600
    out["extrapolated_100x100_hours_1_worker"] = 1e4 / out["workers_1_points_per_second"] / 3600
    out["evaluations_per_point"] = float(results[1].evaluations.mean())
    return out


END_TO_END = ["sweep", "--grid", "lambda_lag=0.02:0.2:31", "--theta", "0:0.39:40"]
"""The 1,240-operating-point sweep of section 4 (31 grid points x 40 θ)."""

_TIMED_COMMAND = """
import contextlib, io, resource, sys, time
def children():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime
start = time.perf_counter()
from hingeless.interfaces.cli import app
entry, cpu = time.perf_counter(), time.process_time() + children()
with contextlib.redirect_stdout(io.StringIO()):
    try:
        app(sys.argv[1:], standalone_mode=False)
    except SystemExit:
        pass
done, cpu = time.perf_counter(), time.process_time() + children() - cpu
import numpy as np
from hingeless.analyses.stability import state_matrix, sweep
st = sweep(__import__("hingeless").build_equations("seed-eq15"), np.linspace(0, 0.2, 21))[-1]
matrix = state_matrix(st.mass, st.damping, st.stiffness)
eig = eig_cpu = float("inf")
for _ in range(5):
    a, b = time.perf_counter(), time.thread_time()
    for _ in range(40):
        np.linalg.eig(matrix)
    eig = min(eig, (time.perf_counter() - a) / 40)
    eig_cpu = min(eig_cpu, (time.thread_time() - b) / 40)
print(entry - start, done - entry, cpu, eig, eig_cpu)
"""


def _command_seconds(args, folder, tag):
    """(seconds of the command from its entry to the file, wall seconds of the whole
    process) of one fresh run of ``hingeless`` with ``args`` writing to a new file."""
    import subprocess
    import tempfile

    out = tempfile.mktemp(suffix=f"-{tag}.nc", dir=folder)
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", _TIMED_COMMAND, *args, "--out", out],
                            capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    if not os.path.exists(out):
        raise RuntimeError(f"no file written: {result.stderr}")
    os.remove(out)
    _, command, cpu, eig, eig_cpu = (float(v) for v in result.stdout.split())
    return command, wall, cpu, eig, eig_cpu


def end_to_end(repeat=3):
    """Section 4: the sweep from the command line to the NetCDF file, per operating point
    over one bare eig timed in the same process right after it (wall time; and the CPU
    time of the command and its worker processes over the eig's: the figure the shared
    machine's load disturbs least), best of ``repeat`` fresh runs of each variant, the
    variants interleaved. The figure is the least time of the command over the least time
    of the eig in the same runs: the smallest ratio of one run would take a run whose eig
    the load slowed (it gave 2.0 x wall for a process whose CPU time alone was 3.5 x)."""
    import tempfile

    operating_points = 31 * 40
    # --workers 1 where one worker is meant: the command's default is one per CPU.
    variants = {"1 worker, default chunks (2 of 16, 15 points)": ["--workers", "1"],
                "2 workers, default chunks": ["--workers", "2"],
                "1 worker, one chunk of 31 (--chunk-size 31)": ["--workers", "1",
                                                                "--chunk-size", "31"],
                "1 worker, 4 chunks of 8 (--chunk-size 8)": ["--workers", "1",
                                                             "--chunk-size", "8"],
                "2 workers, 4 chunks of 8 (--chunk-size 8)": ["--workers", "2",
                                                              "--chunk-size", "8"]}
    rows = {name: {"ratios": [], "cpu_ratios": [], "process_ratios": []} for name in variants}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(repeat):
            for tag, (name, extra) in enumerate(variants.items()):
                command, wall, cpu, eig, eig_cpu = _command_seconds(END_TO_END + extra,
                                                                    folder, tag)
                row = rows[name]
                for key, value in (("commands", command), ("processes", wall), ("cpus", cpu),
                                   ("eigs", eig), ("eig_cpus", eig_cpu)):
                    row.setdefault(key, []).append(value)
                row["ratios"].append(command / operating_points / eig)
                row["process_ratios"].append(wall / operating_points / eig)
                # CPU time of the command and of its worker processes (ended with it)
                row["cpu_ratios"].append(cpu / operating_points / eig_cpu)
    for row in rows.values():
        eig, eig_cpu = min(row["eigs"]), min(row["eig_cpus"])
        row["eig_seconds"] = eig
        row["command_over_eig_per_point"] = min(row["commands"]) / operating_points / eig
        row["process_over_eig_per_point"] = min(row["processes"]) / operating_points / eig
        row["cpu_over_eig_per_point"] = min(row["cpus"]) / operating_points / eig_cpu
    return {"operating_points": operating_points, "variants": rows,
            "command": "hingeless " + " ".join(END_TO_END) + " --out FILE"}


_STAGED_COMMAND = """
import contextlib, io, json, sys, time
clock, spent = time.process_time, {}
def timed(owner, name, label):
    function = getattr(owner, name)
    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return function(*args, **kwargs)
        finally:
            spent[label] = spent.get(label, 0.0) + clock() - start
    setattr(owner, name, wrapper)
from hingeless.interfaces.cli import app
from hingeless.interfaces import cli_sweep
from hingeless.studies import store, sweeps
timed(cli_sweep, "_spec", "the case and the sweep's specification")
timed(sweeps, "run_chunk", "the chunks")
timed(sweeps, "assemble_plain", "the Dataset's arrays (no xarray)")
timed(store.SweepStore, "finish", "the NetCDF file")
start = clock()
with contextlib.redirect_stdout(io.StringIO()):
    try:
        app(sys.argv[1:], standalone_mode=False)
    except SystemExit:
        pass
spent["in all"] = clock() - start
spent["the rest (typer's parsing, the store, the report)"] = 2 * spent["in all"] - sum(
    spent.values())
import numpy as np
from hingeless.analyses.stability import state_matrix, sweep
st = sweep(__import__("hingeless").build_equations("seed-eq15"), np.linspace(0, 0.2, 21))[-1]
matrix = state_matrix(st.mass, st.damping, st.stiffness)
eig = float("inf")
for _ in range(5):
    a = time.thread_time()
    for _ in range(40):
        np.linalg.eig(matrix)
    eig = min(eig, (time.thread_time() - a) / 40)
print(json.dumps({"eig_cpu_seconds": eig, "stages": spent}))
"""


def end_to_end_stages(repeat=3):
    """CPU time of each stage of the command in one chunk of 31 on one process
    (``--stages``), per operating point over one eig's CPU time in the same process; the
    smallest of ``repeat`` fresh runs of each stage."""
    import subprocess
    import tempfile

    runs = []
    with tempfile.TemporaryDirectory() as folder:
        for tag in range(repeat):
            out = os.path.join(folder, f"stages-{tag}.nc")
            result = subprocess.run([sys.executable, "-c", _STAGED_COMMAND, *END_TO_END,
                                     "--chunk-size", "31", "--out", out],
                                    capture_output=True, text=True, check=True)
            runs.append(json.loads(result.stdout))
    stages = {}
    for name in runs[0]["stages"]:
        ratios = [r["stages"][name] / (31 * 40) / r["eig_cpu_seconds"] for r in runs]
        seconds = min(r["stages"][name] for r in runs)
        stages[name] = {"seconds": seconds, "each_run": ratios, "over_eig_per_point":
                        seconds / (31 * 40) / min(r["eig_cpu_seconds"] for r in runs)}
    return {"eig_cpu_seconds": min(r["eig_cpu_seconds"] for r in runs), "stages": stages}


def _print_stages(result):
    print("   CPU time per stage, one chunk of 31 on one process (x one eig per operating"
          f" point; eig {result['eig_cpu_seconds'] * 1e3:.3f} ms of CPU):")
    for name, row in result["stages"].items():
        print(f"     {name:<52s} {row['seconds']:6.3f} s  {row['over_eig_per_point']:5.2f} x"
              "  (each run: " + ", ".join(f"{r:.2f}" for r in row["each_run"]) + ")")


def _print_end_to_end(e):
    print(f"4. End to end, {e['command']} ({e['operating_points']} operating points),"
          " x one bare eig per operating point: the least time over the least eig of the"
          " runs")
    for name, row in e["variants"].items():
        cpu = f"; CPU {row['cpu_over_eig_per_point']:5.2f} x"
        print(f"   {name:<46s} entry to file {row['command_over_eig_per_point']:5.2f} x"
              f" ({min(row['commands']):5.2f} s, eig {row['eig_seconds'] * 1e3:.3f} ms;"
              f" target <= 2){cpu}; whole process {row['process_over_eig_per_point']:5.2f}"
              " x")
        print("      each run: " + ", ".join(f"{r:.2f}" for r in row["ratios"]))


def growth(modes_list=(4, 6, 10, 16, 20)):
    return relative_to_n6([per_point(modes, repeat=3) for modes in modes_list])


def main(argv):
    quick = "--quick" in argv
    if "--end-to-end" in argv or "--stages" in argv:
        load_before = os.getloadavg()[0]
        result = ({"end_to_end": end_to_end(2 if quick else 3)} if "--end-to-end" in argv
                  else {})
        if "--stages" in argv:
            result["stages"] = end_to_end_stages(2 if quick else 4)
        result["load_average_1min"] = [load_before, os.getloadavg()[0]]
        if "--json" in argv:
            print(json.dumps(result, indent=2))
        else:
            if "end_to_end" in result:
                _print_end_to_end(result["end_to_end"])
            if "stages" in result:
                _print_stages(result["stages"])
            print(f"(1-minute load average {load_before:.2f} before,"
                  f" {result['load_average_1min'][1]:.2f} after)")
        return
    size = 4 if quick else 10
    if "--map" in argv:
        size = int(argv[argv.index("--map") + 1])
    load_before = os.getloadavg()[0]
    result = {"per_point": per_point(),
              "critical_map": critical_map(size),
              "growth_with_n": growth((4, 6) if quick else (4, 6, 10, 16, 20)),
              "end_to_end": end_to_end(2 if quick else 3)}
    result["load_average_1min"] = [load_before, os.getloadavg()[0]]
    result["cpus"] = os.cpu_count()
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    p = result["per_point"]
    print(f"1. Eigenvalue sweep, seed-eq15, N = 6 ({p['states']} states), 41 theta 0 to 0.4")
    print(f"   per operating point / numpy.linalg.eig   {p['per_point_over_eig']:6.2f}"
          f"   (target <= 3; {p['per_point_seconds'] * 1e3:.2f} ms / "
          f"{p['eig_seconds'] * 1e3:.3f} ms)")
    old = p["stability_sweep_per_point_over_eig"]
    print(f"   hingeless.analyses.stability.sweep, same points   {old:6.2f}")
    for name, ratio in p["parts_over_eig"].items():
        print(f"     {name:<52s} {ratio:6.2f} x eig")
    print(f"     Newton iterations per point: {p['newton_iterations_per_point']:.1f}")
    print("   one complex-step residual row [us] against rows per call: " + ", ".join(
        f"{k}: {v:.1f}" for k, v in p["residual_row_microseconds"].items()))
    m = result["critical_map"]
    print(f"2. theta_crit map, N = 6, {m['grid']} over lambda_lag x kappa "
          f"({m['evaluations_per_point']:.0f} evaluations per point, "
          f"{m['chunk_points']} points per task)")
    print(f"   1 worker : {m['workers_1_points_per_second']:6.2f} points/s")
    print(f"   2 workers: {m['workers_2_points_per_second']:6.2f} points/s   speed-up "
          f"{m['speedup_2_over_1']:.2f} (target >= 1.7); identical: {m['identical']}")
    print(f"   CPUs the workers got on average: {m['workers_1_cpus_used']:.2f} (1 worker),"
          f" {m['workers_2_cpus_used']:.2f} (2 workers); the machine's own 2-process speed-up"
          f" on bare eig loops: {m['machine_speedup_2_over_1_bare_eig']:.2f}")
    print(f"   100 x 100 extrapolated: {m['extrapolated_100x100_hours_1_worker']:.2f} h on 1,"
          f" {m['extrapolated_100x100_hours_2_workers']:.2f} h on 2 workers")
    print("3. cost per operating point against N")
    for r in result["growth_with_n"]:
        print(f"   N = {r['modes']:2d} ({r['states']:3d} states): "
              f"{r['per_point_seconds'] * 1e3:7.2f} ms = {r['per_point_over_eig']:6.2f} x eig,"
              f" {r['per_point_over_n6']:5.2f} x N = 6")
    _print_end_to_end(result["end_to_end"])
    before, after = result["load_average_1min"]
    print(f"({result['cpus']} CPUs; 1-minute load average {before:.2f} before, {after:.2f}"
          " after: other work on the machine lowers the parallel speed-up)")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads
    from hingeless.heap import keep_freed_memory

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    keep_freed_memory()  # as the command line and its workers (hingeless.heap)
    main(sys.argv[1:])
