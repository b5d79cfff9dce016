"""The θ_crit map's cost outside its points' searches (issue 22, target 2), per part.

The map is the command line's ``hingeless sweep --critical --grid lambda_lag=0.02:0.2:K
--grid kappa=0.001:0.006:K --out F`` (K = 100 by default: 40 chunks of 256 points). Every
figure is a ratio to one bare ``numpy.linalg.eig`` of the 36 × 36 state matrix timed in the same
process, interleaved, best of ``--repeat`` (CPU time of the thread: the machine is shared):

* ``--parts`` (default): per grid point of one chunk, what the worker does besides
  ``lockstep.critical_points`` (the point's case, its equations, the in-vacuo rotating
  frequencies of the chunk in one stack); per chunk, what the caller does (writing and
  reading the chunk's file); once, the Dataset and its NetCDF file;
* ``--shell``: the whole command in a fresh process with each chunk's computing replaced
  by one chunk's stored records, on 2 and on 1 worker: the wall and CPU time of all that is
  not the points' computing (start, workers, collection, chunk files, Dataset, file, table);
* ``--whole``: the whole command as a user runs it (target 2's figure), on 2 and on 1
  worker and without ``--workers`` (the default: one per CPU), ``--repeat`` times each,
  alternated, the default's first file checked ``identical`` to 2's and 1's: its wall and
  CPU time (the workers' included) per grid point over one bare eig (wall time, BLAS on
  one thread as the command runs it)
  timed just before and just after each run, the faster of the two (the larger ratio: the
  shared machine's speed drifts over a minute).

Run: ``.venv/bin/python benchmarks/map_command.py [--shell | --whole] [--size K] [--repeat N]``.
"""

from __future__ import annotations

import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import clock, eig_seconds  # noqa: E402


def _state_matrix() -> np.ndarray:
    """The seed-eq15 blade's 36 × 36 state matrix at θ = 0.2 rad: the unit's eig."""
    from hingeless import build_equations, solve_equilibrium

    equations = build_equations("seed-eq15")
    point = solve_equilibrium(equations, 0.2)
    mass, damping, stiffness = equations.linearize(point.coordinates, point.theta,
                                                   point.inflow)
    n = equations.size
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)]])


def _grid(size: int) -> list:
    return [f"lambda_lag=0.02:0.2:{size}", f"kappa=0.001:0.006:{size}"]


def _spec(size: int):
    from hingeless.interfaces.cli_sweep import _spec as command_spec

    return command_spec("seed-eq15", None, None, None, _grid(size), True, None, False)[0]


def _records(spec, path: Path) -> list:
    """One chunk's records (the middle chunk's), computed once and kept in ``path``."""
    if path.exists():
        return pickle.loads(path.read_bytes())
    from hingeless.studies.points import run_chunk

    records = run_chunk(spec, spec.chunks // 2)
    path.write_bytes(pickle.dumps(records))
    return records


def _fill(spec, records, index) -> list:
    """``records`` as chunk ``index``'s (each point's flat index set)."""
    return [dict(records[j], point=flat) for j, flat in enumerate(spec.chunk_range(index))]


def parts(size: int, repeat: int, store: Path) -> dict:
    from hingeless.analyses import lockstep
    from hingeless.analyses.analysis import _equations, build_equations
    from hingeless.studies.dataset import assemble_plain
    from hingeless.studies.store import SweepStore

    spec = _spec(size)
    records = _records(spec, store / "chunk.pkl")
    flats = spec.chunk_range(spec.chunks // 2)
    cases = [spec.point_case(f) for f in flats]
    blades = [c.blade for c in cases]
    everything = [r for i in range(spec.chunks) for r in _fill(spec, records, i)]
    chunks = SweepStore(store / "map.nc")
    chunks.parts.mkdir(exist_ok=True)

    def equations():
        _equations.cache_clear()
        return [build_equations(c) for c in cases]

    per_point = {"point_case": lambda: [spec.point_case(f) for f in flats],
                 "build_equations": equations,
                 "rotating_frequencies": lambda: lockstep.rotating_frequencies(blades, 6)}
    per_chunk = {"write_chunk": lambda: chunks.write_chunk(0, records),
                 "read_chunk": lambda: chunks.read_chunk(0)}
    dataset = assemble_plain(spec, everything)
    once = {"assemble_plain": lambda: assemble_plain(spec, everything),
            "write_netcdf4": lambda: dataset.write_netcdf4(store / "map-file.nc")}
    matrix = _state_matrix()
    eig = float("inf")
    best = {name: float("inf") for name in {**per_point, **per_chunk, **once}}
    for _ in range(repeat):
        eig = min(eig, eig_seconds(matrix, timer=time.thread_time))
        for name, func in {**per_point, **per_chunk, **once}.items():
            best[name] = min(best[name], clock(func, time.thread_time))
    out = {"eig_ms": eig * 1e3, "points_per_chunk": len(flats), "grid_points": spec.size}
    out.update({f"{k}_eigs_per_point": best[k] / len(flats) / eig for k in per_point})
    out.update({f"{k}_ms_per_chunk": best[k] * 1e3 for k in per_chunk})
    out.update({f"{k}_eigs_per_grid_point": best[k] / spec.size / eig for k in once})
    return out


def _child(size: int, workers: int, store: Path) -> None:
    """The command with the chunks' computing replaced by stored records (this process)."""
    import hingeless.studies.sweeps as sweeps

    spec = _spec(size)
    records = _records(spec, store / "chunk.pkl")
    real = sweeps.execution.run_tasks

    def stored_tasks(executor, tasks, on_result, window=None, **options):
        tasks = [(key, _fill, (spec, records, key)) for key, _, _ in tasks]
        return real(executor, tasks, on_result, window, **options)

    sweeps.execution.run_tasks = stored_tasks
    from hingeless.interfaces.cli import main

    out = store / f"shell-{workers}.nc"
    if out.exists():
        out.unlink()
    try:
        main(["sweep", "--critical", *sum((["--grid", g] for g in _grid(size)), []),
              "--out", str(out), "--workers", str(workers)])
    except SystemExit:
        pass


def shell(size: int, repeat: int, store: Path) -> dict:
    _records(_spec(size), store / "chunk.pkl")  # computed once, outside the timings
    matrix = _state_matrix()
    eig = min(eig_seconds(matrix, timer=time.thread_time) for _ in range(repeat))
    out = {"eig_ms": eig * 1e3}
    for workers in (2, 1):
        wall, cpu = [], []
        for _ in range(repeat):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            subprocess.run([sys.executable, __file__, "--child", str(size), str(workers),
                            str(store)], check=True, stdout=subprocess.DEVNULL)
            wall.append(time.perf_counter() - start)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        out[f"workers_{workers}"] = {"wall_s": min(wall), "cpu_s": min(cpu),
                                     "wall_eigs_per_point": min(wall) / size**2 / eig,
                                     "cpu_eigs_per_point": min(cpu) / size**2 / eig}
    return out


def whole(size: int, repeat: int, store: Path) -> dict:
    import shutil

    matrix = _state_matrix()
    # This Python's own command first: another on PATH (an activated venv, another
    # worktree's) would time another version, silently.
    beside = Path(sys.executable).with_name("hingeless")
    command = [str(beside) if beside.exists() else shutil.which("hingeless"), "sweep",
               "--critical", "--grid", f"lambda_lag=0.02:0.2:{size}", "--grid",
               f"kappa=0.001:0.006:{size}"]
    runs: dict = {2: [], 1: [], "default": []}
    for index in range(repeat):
        for workers in (2, 1, "default"):
            out = store / f"map{index}_{workers}.nc"
            before_eig = eig_seconds(matrix)
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            asked = [] if workers == "default" else ["--workers", str(workers)]
            subprocess.run(command + ["--out", str(out), *asked],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            eig = min(before_eig, eig_seconds(matrix))
            cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
            runs[workers].append((wall / size**2 / eig, cpu / size**2 / eig, wall, cpu,
                                  eig))
            if index:  # the first round's files are compared below
                out.unlink()
    import xarray as xr

    from hingeless.studies.execution import available_cpus

    files = [xr.load_dataset(store / f"map0_{workers}.nc") for workers in ("default", 2, 1)]
    result = {"default_identical_to_2_and_1": all(files[0].identical(f) for f in files[1:]),
              "cpus": available_cpus(),  # what the default takes (the quota included)
              "load_average_1min": os.getloadavg()[0]}
    for workers, rows in runs.items():
        rows.sort()
        result[f"workers_{workers}"] = {
            "wall_eigs_per_point": [round(r[0], 2) for r in rows],
            "cpu_eigs_per_point": [round(r[1], 2) for r in rows],
            "wall_s": [round(r[2], 2) for r in rows], "cpu_s": [round(r[3], 2) for r in rows],
            "eig_ms": [round(r[4] * 1e3, 4) for r in rows]}
    return result


def main(argv) -> None:
    if argv[:1] == ["--child"]:
        _child(int(argv[1]), int(argv[2]), Path(argv[3]))
        return
    size = int(argv[argv.index("--size") + 1]) if "--size" in argv else 100
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 5
    run = shell if "--shell" in argv else whole if "--whole" in argv else parts
    if run is whole:
        from hingeless.blas_threads import limit_blas_threads

        limit_blas_threads(1)  # the eig's BLAS as the command runs its own
    with tempfile.TemporaryDirectory() as folder:
        result = run(size, repeat, Path(folder))
    print(f"load average {os.getloadavg()[0]:.2f}")
    for key, value in result.items():
        # a float to 4 digits; a dict, a count and the files' identity (True, not 1) as they are
        print(f"  {key:40s} {value:.4g}" if isinstance(value, float) else f"  {key:40s} {value}")


if __name__ == "__main__":
    main(sys.argv[1:])
