"""Bit-for-bit check of the model layer's round (issue 22): save the outputs of a set of
calls with one version of the code, compare them with another's.

The calls: the jet passes (R, K, C, M, ∂R/∂λ, ∂R/∂θ, the thrust's derivatives, the hub's
input columns, the static Jacobian, M(q, q̇) and the force) and plain and complex-step
residuals of ``seed-eq15`` (uniform), of the example table blade with offsets, pretwist
and structural damping, with quasi-static and dynamic inflow, at N = 4, 6 and 12; the same
on a stack of 31 points (``stack_equations``); equilibria, iteration counts and
eigenvalues from the lockstep eigen sweep (``eigen_points``, 31 points x 12 θ), one case's
θ sweep (``stability.sweep``, segments and point after point) and a small θ_crit map in
lockstep. Every leaf (arrays, floats, ints, strings) is saved, with each array's memory
layout (strides: a BLAS product of the same numbers in another layout may round
differently); the comparison is ``np.array_equal`` (NaN equal to NaN) on every one, and
reports the largest difference of any that is not.

Run: ``python benchmarks/round_identity.py --save FILE`` with the code before a change,
``python benchmarks/round_identity.py --compare FILE`` after (with ``PYTHONPATH`` set to a
copy's ``src`` to run another version).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pickle
import sys

import numpy as np

import hingeless as h
from hingeless.model.stacking import stack_equations

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "examples")


def leaves(obj, prefix, out, depth=0):
    """Flatten ``obj`` into ``out``: path -> array, float, int or string."""
    if depth > 12:
        return
    if obj is None or isinstance(obj, (bool, int, float, complex, str, np.generic)):
        out[prefix] = obj
    elif isinstance(obj, np.ndarray):
        out[prefix] = np.array(obj)
        out[prefix + ".layout"] = (  # later products may round by it (axes of length 1
            # have no layout)
            tuple(st for st, size in zip(obj.strides, obj.shape) if size > 1),
            obj.flags["C_CONTIGUOUS"], obj.flags["F_CONTIGUOUS"])
    elif isinstance(obj, dict):
        for key in sorted(obj, key=str):
            leaves(obj[key], f"{prefix}.{key}", out, depth + 1)
    elif isinstance(obj, (list, tuple)):
        fields = getattr(obj, "_fields", None)
        for k, item in enumerate(obj):
            leaves(item, f"{prefix}.{fields[k] if fields else k}", out, depth + 1)
    elif dataclasses.is_dataclass(obj):
        for field in dataclasses.fields(obj):
            if field.name in ("case", "blade", "options"):
                continue
            leaves(getattr(obj, field.name), f"{prefix}.{field.name}", out, depth + 1)
    elif hasattr(obj, "__dict__"):
        for key, value in sorted(vars(obj).items()):
            if not key.startswith("_"):
                leaves(value, f"{prefix}.{key}", out, depth + 1)
    elif type(obj).__name__ == "Jet":  # its value and blocks, however they are kept
        leaves(obj.value, f"{prefix}.value", out, depth + 1)
        leaves(dict(obj.blocks), f"{prefix}.blocks", out, depth + 1)
    elif hasattr(obj, "__slots__"):
        for key in obj.__slots__:
            leaves(getattr(obj, key, None), f"{prefix}.{key}", out, depth + 1)
    else:
        out[prefix] = repr(obj)


def cases():
    """(name, case) of the blades checked."""
    table = h.load_case(os.path.join(EXAMPLES, "hingeless-nonuniform.toml"))
    soft = h.load_case(os.path.join(EXAMPLES, "hingeless-soft-inplane.toml"))
    out = [("seed-eq15-N6", h.resolve_case("seed-eq15", modes=6)),
           ("seed-eq15-N4", h.resolve_case("seed-eq15", modes=4)),
           ("seed-eq15-N12", h.resolve_case("seed-eq15", modes=12)),
           ("seed-eq15-quasi", h.resolve_case("seed-eq15", modes=6,
                                              inflow_dynamics="quasi-static")),
           ("seed-eq15-dynamic-greenberg", h.resolve_case(
               "seed-eq15", modes=6, inflow_dynamics="dynamic", aero="greenberg")),
           ("seed-eq15-damped-precone", h.resolve_case(
               "seed-eq15", modes=6, damping_flap=0.01, damping_lag=0.02,
               damping_torsion=0.01, precone=0.05)),
           ("table", h.resolve_case(table, modes=6)),
           ("table-damped-dynamic", h.resolve_case(
               table, modes=6, damping_lag=0.01, inflow_dynamics="dynamic")),
           ("soft-table", h.resolve_case(soft, modes=4)),
           ("rigid", h.resolve_case("seed-eq15", model="rigid"))]
    return out


def jet_calls(name, eqs, out):
    n = eqs.size
    rng = np.random.default_rng(7)
    q = 1e-3 * rng.standard_normal(n)
    qd = 1e-2 * rng.standard_normal(n)
    theta, lam = 0.21, 0.04
    record = {}
    record["lin"] = eqs.linearization(q, theta, lam, with_theta=True)
    record["thrust_lin"] = eqs.thrust_linearization(q, theta, lam, with_theta=True)
    record["hub"] = eqs._linearization(q, theta, lam, True, True, hub=np.array([0.01, -0.02]),
                                       with_hub=True, with_hub_velocity=True)
    record["static_jacobian"] = eqs.static_jacobian(q, theta, lam)
    record["mass_force"] = eqs.mass_and_force(q, qd, theta=theta, inflow=lam)
    record["mass_force_thrust"] = eqs.mass_force_and_thrust(q, qd, theta=theta, inflow=lam,
                                                            with_inflow_rate=True)
    record["residual"] = eqs.residual(q, qd, 0.1 * qd, theta=theta, inflow=lam)
    record["residual_hub"] = eqs.residual(q, qd, 0.1 * qd, theta=theta, inflow=lam,
                                          hub=np.array([0.01, 0.02]), inflow_rate=0.003,
                                          hub_velocity=np.array([0.001, -0.002]))
    record["static_residual"] = eqs.static_residual(q, theta, lam)
    record["complex_step"] = eqs.residual(q + 1e-30j * np.eye(n)[0], theta=theta, inflow=lam)
    record["thrust"] = eqs.residual_and_thrust(q, qd, theta=theta, inflow=lam)
    record["shear"] = eqs.jet_rows(q[None], theta, lam, blocks={"qv", "qw", "lam", "th"},
                                   shear=True)[1]
    leaves(record, name, out)


def stacked_calls(name, case, out, points=31):
    equations = [h.build_equations(case.replace(lambda_lag=lag, kappa=kap))
                 for lag, kap in zip(np.linspace(0.02, 0.2, points),
                                     np.linspace(0.001, 0.006, points))]
    stacked = stack_equations(equations)
    n = stacked.size
    rng = np.random.default_rng(11)
    q = 1e-3 * rng.standard_normal((points, n))
    theta = np.linspace(0.0, 0.3, points)
    lam = np.linspace(0.01, 0.05, points)
    record = {"lin": stacked.linearization(q, theta, lam, with_theta=True),
              "thrust": stacked.thrust_linearization(q, theta, lam, with_theta=True),
              "residual": stacked.residual(q, theta=theta, inflow=lam),
              "inflow_row": stacked._inflow_row(q, theta, lam)}
    leaves(record, name, out)


def sweep_calls(out):
    from hingeless.analyses import lockstep
    from hingeless.analyses.stability import sweep as theta_sweep
    from hingeless.studies import sweeps

    case = h.resolve_case("seed-eq15", modes=6)
    points = [(i, case.replace(lambda_lag=lag, kappa=kap)) for i, (lag, kap) in enumerate(
        zip(np.linspace(0.02, 0.2, 31), np.tile(np.linspace(0.001, 0.006, 4), 8)[:31]))]
    leaves(sweeps.eigen_points(points, list(np.linspace(0.0, 0.39, 12))), "eigen_points", out)
    dyn = [(i, c.replace(inflow_dynamics="dynamic")) for i, c in points[:6]]
    leaves(sweeps.eigen_points(dyn, list(np.linspace(0.0, 0.3, 7))), "eigen_points_dyn", out)
    eqs = h.build_equations(case)
    thetas = np.linspace(0.0, 0.3, 31)
    leaves(theta_sweep(eqs, thetas), "theta_sweep", out)
    leaves(theta_sweep(eqs, thetas, segments=1), "theta_sweep_1", out)
    table = h.resolve_case(h.load_case(os.path.join(EXAMPLES, "hingeless-nonuniform.toml")),
                           modes=6)
    leaves(theta_sweep(h.build_equations(table), np.linspace(0.0, 0.2, 11)), "table_sweep",
           out)
    grid = [case.replace(lambda_lag=lag, kappa=kap) for lag in np.linspace(0.02, 0.2, 4)
            for kap in np.linspace(0.001, 0.006, 4)]
    stats = {}
    result = lockstep.critical_points([h.build_equations(c) for c in grid], 0.0, 0.6,
                                      stats=stats)
    leaves(result, "critical_map", out)
    leaves(stats, "critical_stats", out)


def collect():
    out = {}
    for name, case in cases():
        eqs = h.build_equations(case)
        jet_calls(name, eqs, out)
    for name, case in cases():
        if name in ("seed-eq15-N6", "seed-eq15-quasi", "table-damped-dynamic",
                    "seed-eq15-damped-precone", "rigid"):
            stacked_calls("stack-" + name, case, out)
    sweep_calls(out)
    return out


def compare(before, after):
    bad = []
    for key in sorted(set(before) | set(after)):
        if key not in before or key not in after:
            bad.append((key, "missing on one side", None))
            continue
        a, b = before[key], after[key]
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            a, b = np.asarray(a), np.asarray(b)
            same = a.shape == b.shape and a.dtype == b.dtype and np.array_equal(
                a, b, equal_nan=a.dtype.kind in "fc")
            if not same:
                diff = (float(np.max(np.abs(a - b))) if a.shape == b.shape
                        and a.dtype.kind in "fc" else None)
                bad.append((key, "differs", diff))
        elif isinstance(a, float) and isinstance(b, float):
            if not (a == b or (np.isnan(a) and np.isnan(b))):
                bad.append((key, "differs", abs(a - b)))
        elif a != b and not (type(a) is type(b) and repr(a) == repr(b)):
            bad.append((key, f"{a!r} != {b!r}"[:120], None))
    return bad


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("--save")
    parser.add_argument("--compare")
    args = parser.parse_args(argv)
    out = collect()
    arrays = sum(isinstance(v, np.ndarray) for v in out.values())
    print(f"{len(out)} leaves ({arrays} arrays) from {h.__file__}")
    if args.save:
        with open(args.save, "wb") as f:
            pickle.dump(out, f)
    if args.compare:
        with open(args.compare, "rb") as f:
            before = pickle.load(f)
        bad = compare(before, out)
        for key, what, diff in bad[:40]:
            print(f"  {key}: {what}" + ("" if diff is None else f" (max |diff| {diff:.3g})"))
        print("IDENTICAL" if not bad else f"{len(bad)} leaves differ")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
