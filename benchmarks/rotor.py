"""Speed of ground resonance (``hingeless rotor``), as ratios and seconds measured in one run.

1. Multiblade: one rotor speed of an isotropic four-blade rotor (assembly of the
   multiblade M, C, K, one eigen-solve of the 12 x 12 state matrix, naming), divided by
   one bare ``numpy.linalg.eig`` of that state matrix, timed in the same process, best of
   repeats (the machine is shared: the ratio is the figure to compare).
2. Floquet: the built-in example ``examples/ground-resonance-articulated.toml`` (anisotropic
   support, one damper inoperative) over a 36-point rpm sweep from 120 to 340 rpm with
   its unstable band's edges and peak: seconds, and the ms per Floquet point.
3. The hingeless rotor ``examples/ground-resonance-hingeless.toml`` (four sectioned blades of
   3 modes, in air): one multiblade rotor speed from scratch (the blade's equilibrium and
   matrices, the naming of its own modes, the coupled eigen-solve), against its parts: the
   isolated blade's equilibrium and linearization, the naming (``stability_at``, continued
   from vacuum as every output names its roots), one bare eigen-solve of the coupled state
   matrix.

Run: ``.venv/bin/python benchmarks/rotor.py [--json]``.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from hingeless.analyses.ground_resonance import (_state_matrix, floquet_stability,
                                                 multiblade_matrices, multiblade_stability)
from hingeless.analyses.rotor_sweep import rotor_sweep
from hingeless.model.rotor import load_rotor_case

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from timing import clock  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ground-resonance-articulated.toml"
HINGELESS = EXAMPLE.with_name("ground-resonance-hingeless.toml")


def _hingeless() -> dict:
    """Item 3: ms of one speed of the hingeless rotor and of its parts (best of repeats,
    each at a new speed so that nothing is cached)."""
    from hingeless.analyses.analysis import build_equations, equilibrium_at, stability_at
    from hingeless.analyses.campbell_diagram import at_speed
    from hingeless.analyses.elastic_hub import elastic_hub_matrices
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

    def point():
        elastic_hub_matrices.cache_clear()
        multiblade_stability(rotor, next(speeds) * rotor.rpm)

    A = _state_matrix(*multiblade_matrices(rotor, rotor.rpm)[:3])
    best = {name: min(clock(f) for _ in range(5)) * 1e3
            for name, f in (("hingeless_point_ms", point),
                            ("hingeless_linearization_ms", linearization),
                            ("hingeless_naming_ms", naming))}
    best["hingeless_eig_ms"] = clock(lambda: [np.linalg.eig(A) for _ in range(20)]) / 20 * 1e3
    best["hingeless_state_size"] = A.shape[0]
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
        print(f"hingeless: {figures['hingeless_point_ms']:.0f} ms a speed = blade "
              f"{figures['hingeless_linearization_ms']:.0f} ms + naming "
              f"{figures['hingeless_naming_ms']:.0f} ms + eig of the "
              f"{figures['hingeless_state_size']} x {figures['hingeless_state_size']} state "
              f"matrix {figures['hingeless_eig_ms']:.1f} ms")
    return figures


if __name__ == "__main__":
    main()
