"""The cost of one lockstep round in the model layer, in bare eigs (issue 22).

Every figure is seconds divided by one bare ``numpy.linalg.eig`` of the 36 x 36 state matrix
of ``seed-eq15`` (N = 6) timed in the same process, interleaved with it, best of repeats:

* ``residual_31``: one plain static residual of 31 stacked points (a Newton trial), per point;
* ``newton_31``: the batched Newton of 31 points from their predicted start at θ = 0.2
  (``LockstepPath.newton``, the predictor's Jacobian), per point;
* ``jet_pass_31``, ``jet_pass_1``: one jet linearization (R, K, ∂R/∂λ, ∂R/∂θ, C, M) of 31
  stacked points, per point, and of one point;
* ``jacobian_64``: the static Jacobians' jet pass of 64 points, per point (a θ_crit round);
* ``light_31``: 31 eigenvalues-only steps at once from three solved steps each (Newton +
  jet pass + stacked eigvals: the θ_crit scan's round, ``LockstepEngine.answer`` of their
  ``EigenvaluesStep`` requests), per point;
* ``full_31``: 31 full analyses at their equilibria (jet pass, stacked eig, energy fractions,
  records, ``LockstepPath.analyses``), per point;
* ``eigen_sweep``: ``eigen_points`` of 31 points x the 40-point θ path 0–0.39, one lockstep
  chunk, per operating point;
* ``critical_map``: ``lockstep.critical_points`` of a 12 x 12 map over lambda_lag x kappa,
  per point (the in-vacuo names and frequencies cached, as in a repeat);
* ``theta_sweep``: one case's 61-point θ sweep (``stability.sweep``), per point.

Each process runs single-threaded (``OPENBLAS_NUM_THREADS=1``) and the times are its CPU
time (``time.process_time``), so that the other sessions on the shared cores do not enter
the figures (wall time on a loaded 2-core machine is mostly their noise).

``--before DIR``: the same measures of another copy of the package (``DIR/src``, e.g. a
``git archive`` of main) in a second process, the two processes taking turns (``--turns``
each), so that both see the same load; the report gives both and their ratio.

``--blas-threads``: this version twice, with OpenBLAS's default threads (one per core) and
with one (``OPENBLAS_NUM_THREADS=1``), in wall time (each against an eig with the same
threads): on a shared machine the threads mostly wait for each other (the numbers are the
same: ``round_identity.py`` finds them identical with 1 and 2 threads).

Run: ``.venv/bin/python benchmarks/round.py [--before DIR | --blas-threads] [--turns 3]
[--json]``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from timing import clock  # noqa: E402

MEASURES = ("residual_31", "newton_31", "jet_pass_31", "jet_pass_1", "jacobian_64",
            "light_31", "full_31", "eigen_sweep", "critical_map", "theta_sweep")


def _setup():
    import hingeless as h
    from hingeless.analyses import lockstep
    from hingeless.analyses.requests import EigenvaluesStep
    from hingeless.analyses.stability import state_matrix
    from hingeless.analyses.stability import sweep as theta_sweep
    from hingeless.model.stacking import stack_equations
    from hingeless.studies import sweeps

    case = h.resolve_case("seed-eq15", modes=6)
    eqs = h.build_equations(case)
    last = theta_sweep(eqs, np.linspace(0.0, 0.2, 21))[-1]
    matrix = state_matrix(last.mass, last.damping, last.stiffness)
    lags = np.linspace(0.02, 0.2, 31)
    single = [h.build_equations(case.replace(lambda_lag=lag)) for lag in lags]
    histories = [theta_sweep(e, [0.0, 0.1, 0.15, 0.18]) for e in single]
    path = lockstep.LockstepPath(single)
    stacked = stack_equations(single)
    n = stacked.size
    z_hist = np.stack([np.append(st[-1].equilibrium.coordinates, st[-1].equilibrium.inflow)
                       for st in histories])
    q, lam = z_hist[:, :n], z_hist[:, n]
    theta = np.full(31, 0.18)
    many = [h.build_equations(case.replace(lambda_lag=lag, kappa=kap))
            for lag in np.linspace(0.02, 0.2, 8) for kap in np.linspace(0.001, 0.006, 8)]
    stack64 = stack_equations(many)
    z64 = np.zeros((64, n + 1))
    z64[:, n] = 0.04
    grid = [case.replace(lambda_lag=lag, kappa=kap) for lag in np.linspace(0.02, 0.2, 12)
            for kap in np.linspace(0.001, 0.006, 12)]
    grid_equations = [h.build_equations(c) for c in grid]
    points = [(i, case.replace(lambda_lag=lag)) for i, lag in enumerate(lags)]
    thetas = list(np.linspace(0.0, 0.39, 40))
    sweep_thetas = np.linspace(0.0, 0.3, 61)
    equilibria = [st[-1].equilibrium for st in histories]
    index = np.arange(31)
    engine = lockstep.LockstepEngine(single)
    light = [EigenvaluesStep(e, 0.2, tuple(st[-3:])) for e, st in zip(single, histories)]

    def newton():
        starts = [path._start(p, 0.2, histories[p], 1) for p in range(31)]
        z = np.stack([s[0] for s in starts])
        jac = np.stack([s[1] for s in starts])
        path.newton(index, z, np.full(31, 0.2), jac)

    funcs = {
        "residual_31": (lambda: path.static_residual(stacked, z_hist, theta), 31),
        "newton_31": (newton, 31),
        "jet_pass_31": (lambda: stacked.linearization(q, theta, lam, with_theta=True), 31),
        "jet_pass_1": (lambda: eqs.linearization(q[0], 0.18, lam[0], with_theta=True), 1),
        "jacobian_64": (lambda: path.jacobians(stack64, z64, np.full(64, 0.2)), 64),
        "light_31": (lambda: engine.answer(light), 31),
        "full_31": (lambda: path.analyses(range(31), equilibria), 31),
        "eigen_sweep": (lambda: sweeps.eigen_points(points, thetas), 31 * 40),
        "critical_map": (lambda: lockstep.critical_points(grid_equations, 0.0, 0.6), 144),
        "theta_sweep": (lambda: theta_sweep(eqs, sweep_thetas), 61),
    }
    for func, _ in funcs.values():  # warm (and fill the per-case caches)
        func()
    return funcs, matrix


def measure(repeat=3, timer=time.process_time):
    """Best per-point seconds of each measure over eig's, interleaved; and the eig."""
    funcs, matrix = _setup()
    out = {}
    eig_best = np.inf
    for name in MEASURES:
        func, count = funcs[name]
        number = max(1, int(round(0.1 / max(clock(func, timer), 1e-6))))
        best, eig = np.inf, np.inf
        for _ in range(repeat):
            best = min(best, clock(lambda: [func() for _ in range(number)], timer)
                       / number / count)
            eig = min(eig, clock(lambda: [np.linalg.eig(matrix) for _ in range(100)], timer)
                      / 100)
        out[name] = best / eig
        eig_best = min(eig_best, eig)
    out["eig_seconds"] = eig_best
    return out


def _child(src, threads="1", wall=False):
    """The measures of the package in ``src`` in a new process: BLAS on ``threads`` threads
    (None: OpenBLAS's default, one per core), in CPU time or with ``wall`` in wall time (the
    CPU time of a process counts every thread's, their waiting too)."""
    env = dict(os.environ, PYTHONPATH=src)
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        env.pop(name, None)
        if threads is not None:
            env[name] = threads
    command = [sys.executable, os.path.abspath(__file__), "--child"]
    if wall:
        command.append("--wall")
    done = subprocess.run(command, env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv):
    if "--child" in argv:
        print(json.dumps(measure(timer=time.perf_counter if "--wall" in argv
                                 else time.process_time)))
        return 0
    before = argv[argv.index("--before") + 1] if "--before" in argv else None
    turns = int(argv[argv.index("--turns") + 1]) if "--turns" in argv else 3
    here_src = os.path.abspath(os.path.join(HERE, "..", "src"))
    threads = "--blas-threads" in argv  # this version, BLAS on 1 thread against its default
    runs = {"after": [], "before": []}
    load = [os.getloadavg()[0]]
    for _ in range(turns):
        if threads:
            runs["after"].append(_child(here_src, None, wall=True))
            runs["before"].append(_child(here_src, "1", wall=True))
        else:
            runs["after"].append(_child(here_src))
            if before:
                runs["before"].append(_child(os.path.join(os.path.abspath(before), "src")))
        load.append(os.getloadavg()[0])
    best = {side: {k: min(r[k] for r in rs) for k in MEASURES + ("eig_seconds",)}
            for side, rs in runs.items() if rs}
    result = {"best": best, "load_average": [min(load), max(load)], "turns": turns,
              "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    if "--json" in argv:
        print(json.dumps(result, indent=1))
        return 0
    print(f"{result['date']}, load average {min(load):.1f}-{max(load):.1f}, best of {turns} "
          f"turns; eig {best['after']['eig_seconds'] * 1e3:.3f} ms")
    if threads:
        print("wall time; 'after': OpenBLAS's default threads, 'before': OPENBLAS_NUM_THREADS=1")
    print(f"{'measure (bare eigs per point)':32s} {'after':>8s}" + (
        f" {'before':>8s} {'after/before':>13s}" if (before or threads) else ""))
    for name in MEASURES:
        line = f"{name:32s} {best['after'][name]:8.3f}"
        if before or threads:
            line += f" {best['before'][name]:8.3f} {best['after'][name] / best['before'][name]:13.3f}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
