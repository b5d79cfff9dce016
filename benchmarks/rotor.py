"""Speed of ground resonance (``hingeless rotor``), as ratios and seconds measured in one run.

1. Multiblade: one rotor speed of an isotropic four-blade rotor (assembly of the
   multiblade M, C, K, one eigen-solve of the 12 x 12 state matrix, naming), divided by
   one bare ``numpy.linalg.eig`` of that state matrix, timed in the same process, best of
   repeats (the machine is shared: the ratio is the figure to compare).
2. Floquet: the built-in example ``examples/ground-resonance-articulated.toml`` (anisotropic
   support, one damper inoperative) over a 36-point rpm sweep from 120 to 340 rpm with
   its unstable band's edges and peak: seconds, and the ms per Floquet point.
3. The hingeless rotor ``examples/ground-resonance-hingeless.toml`` (four sectioned blades of
   3 modes, in air): one multiblade rotor speed of a sweep (the blade's equilibrium and
   matrices, its own modes' names carried from the anchor speed, the coupled eigen-solve)
   and one speed alone (its anchor's names from vacuum too), against their parts: the
   isolated blade's equilibrium and linearization, the naming from vacuum
   (``stability_at``), one bare eigen-solve of the coupled state matrix; the ratio of a
   sweep's speed to one linearization + one eigen-solve. Floquet of the example made
   anisotropic (``stiffness_y = 2.0e5``): one speed by the cyclic symmetry and by DOP853
   over the whole revolution.

Run: ``.venv/bin/python benchmarks/rotor.py [--json]``.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from hingeless.analyses.ground_resonance import (_state_matrix, floquet_modes,
                                                 floquet_stability, multiblade_matrices,
                                                 multiblade_stability)
from hingeless.analyses.rotor_sweep import rotor_sweep
from hingeless.model.rotor import load_rotor_case

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import clock  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ground-resonance-articulated.toml"
HINGELESS = EXAMPLE.with_name("ground-resonance-hingeless.toml")


def _hingeless() -> dict:
    """Item 3: ms of one speed of the hingeless rotor and of its parts (best of repeats,
    each at a new speed so that nothing is cached but the names at the anchor speeds)."""
    from hingeless.analyses import elastic_hub
    from hingeless.analyses.analysis import build_equations, equilibrium_at, stability_at
    from hingeless.analyses.campbell_diagram import at_speed
    from hingeless.model.hub import hub_coupling

    rotor = load_rotor_case(HINGELESS)
    blade = rotor.blade
    speeds = iter(np.linspace(0.9, 1.1, 997))

    def linearization():
        case = at_speed(blade.case, next(speeds))
        state = equilibrium_at(case, blade.theta)
        hub_coupling(build_equations(case), state.coordinates, blade.theta, state.inflow)

    def naming():
        stability_at(at_speed(blade.case, next(speeds)), blade.theta)

    def point():  # a speed of a sweep: the anchors' names known
        elastic_hub.elastic_hub_matrices.cache_clear()
        multiblade_stability(rotor, next(speeds) * rotor.rpm)

    def cold():  # one speed alone: its anchor named too
        elastic_hub.elastic_hub_matrices.cache_clear()
        elastic_hub._anchor_stability.cache_clear()
        multiblade_stability(rotor, next(speeds) * rotor.rpm)

    point()
    A = _state_matrix(*multiblade_matrices(rotor, rotor.rpm)[:3])
    best = {name: min(clock(f) for _ in range(5)) * 1e3
            for name, f in (("hingeless_point_ms", point), ("hingeless_cold_point_ms", cold),
                            ("hingeless_linearization_ms", linearization),
                            ("hingeless_naming_ms", naming))}
    best["hingeless_eig_ms"] = clock(lambda: [np.linalg.eig(A) for _ in range(20)]) / 20 * 1e3
    best["hingeless_state_size"] = A.shape[0]
    best["hingeless_point_per_linearization_and_eig"] = best["hingeless_point_ms"] / (
        best["hingeless_linearization_ms"] + best["hingeless_eig_ms"])
    anisotropic = rotor.replace(support_stiffness_y=2.0e5)
    floquet_stability(anisotropic, rotor.rpm)  # the blade's matrices cached: Floquet alone
    for integrator in ("cyclic", "dop853"):
        best[f"hingeless_floquet_{integrator}_ms"] = clock(
            lambda: floquet_modes(anisotropic, rotor.rpm, integrator=integrator)) * 1e3
    return best


def main(argv=None) -> dict:
    argv = sys.argv[1:] if argv is None else argv
    case = load_rotor_case(EXAMPLE)
    isotropic = case.replace(support_mass_y=case.support.mass_x,
                             support_stiffness_y=case.support.stiffness_x,
                             support_damping_y=case.support.damping_x,
                             inoperative_dampers=())
    A = _state_matrix(*multiblade_matrices(isotropic, 230.0)[:3])
    number = 200
    eig = clock(lambda: [np.linalg.eig(A) for _ in range(number)]) / number
    point = clock(lambda: [multiblade_stability(isotropic, 230.0) for _ in range(number)]
                  ) / number
    floquet_point = clock(lambda: floquet_stability(case, 230.0))
    start = time.perf_counter()
    sweep = rotor_sweep(case, np.linspace(120.0, 340.0, 36))
    seconds = time.perf_counter() - start
    figures = {"multiblade_point_ms": point * 1e3, "eig_ms": eig * 1e3,
               "multiblade_eigs_per_point": point / eig,
               "floquet_point_ms": floquet_point * 1e3,
               "floquet_sweep_36_seconds": seconds,
               "bands": [b.to_dict() for b in sweep.bands]}
    figures.update(_hingeless())
    if "--json" in argv:
        print(json.dumps(figures, indent=2))
    else:
        print(f"multiblade: {point * 1e3:.3f} ms a speed = {point / eig:.1f} eigs of the "
              f"{A.shape[0]} x {A.shape[0]} state matrix ({eig * 1e3:.3f} ms)")
        print(f"floquet: {floquet_point * 1e3:.1f} ms a speed; 36-point sweep with its band "
              f"{seconds:.2f} s")
        print(f"hingeless parts: blade equilibrium and linearization "
              f"{figures['hingeless_linearization_ms']:.1f} ms, naming from vacuum "
              f"{figures['hingeless_naming_ms']:.0f} ms, eig of the "
              f"{figures['hingeless_state_size']} x {figures['hingeless_state_size']} state "
              f"matrix {figures['hingeless_eig_ms']:.1f} ms")
        print(f"hingeless in a sweep: {figures['hingeless_point_ms']:.1f} ms a speed = "
              f"{figures['hingeless_point_per_linearization_and_eig']:.2f} x (one blade "
              f"linearization {figures['hingeless_linearization_ms']:.1f} ms + one eig); "
              f"alone (its anchor named too) {figures['hingeless_cold_point_ms']:.0f} ms")
        print(f"hingeless Floquet (stiffness_y = 2.0e5): "
              f"{figures['hingeless_floquet_cyclic_ms']:.0f} ms a speed by one quarter "
              f"revolution and the cyclic symmetry, "
              f"{figures['hingeless_floquet_dop853_ms']:.0f} ms over the whole revolution")
    return figures


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main()
