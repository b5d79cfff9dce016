"""Which Galerkin basis converges faster on a real table: cantilever modes or the blade's own.

On the NREL 5-MW blade (examples/nrel5mw, 49 stations, 12.1 rpm, in vacuo, no precone), the
six lowest rotating frequencies with N modes per direction of

* the package's uniform-cantilever basis (``checked_frequencies`` of
  ``hingeless.analyses.convergence``), against the finite-element oracle on the table
  (tests/reference_beam.py, 120 and 240 elements extrapolated): the error of the basis and
  the quadrature together;
* the blade's own non-rotating modes, the N lowest per direction of the oracle's own
  (K, M) at rotor speed 0 on 240 elements, used as a Ritz basis of the rotating (K, M) in
  the same finite-element space and compared with that space's full rotating solution:
  the error of the truncation to N modes alone.

Measured (docs/theory.md §16.9): cantilever N = 12, 24, 40: 3.2e-3, 2.3e-4, 8.4e-5; own
modes N = 4, 6, 8: 1.2e-5, 1.3e-5, 1.3e-5, flat: the floor of the dense eigen-solutions of
the stiff finite-element matrices (GJ = 100 EI_lag on 240 elements), not of the basis,
whose subspaces are nested.

The package's own blade basis (``basis = "blade"``, docs/theory.md §16.11: the blade's
non-rotating modes expanded in 120 cantilever functions, flap and lag interleaved into the N
bending shapes) is then timed against the cantilever basis on the same frequencies, with the
peak of the memory it allocates (tracemalloc), each from a cold cache. Run:
``.venv/bin/python benchmarks/basis.py``.
"""

from __future__ import annotations

import dataclasses
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from scipy.linalg import eigh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import reference_beam as rb  # noqa: E402
from test_mode_convergence import NREL, _oracle_columns  # noqa: E402

from hingeless.analyses.convergence import checked_frequencies  # noqa: E402
from hingeless.model import blade_modes  # noqa: E402
from hingeless.model import modes as mode_tables  # noqa: E402
from hingeless.model.parameters import load_case  # noqa: E402


def _directions(vectors, mass, direction):
    shares = [[v[direction == d] @ mass[np.ix_(direction == d, direction == d)] @ v[direction == d]
               for d in ("lag", "flap", "torsion")] for v in vectors.T]
    return np.argmax(np.array(shares), axis=1)


def main() -> None:
    case = load_case(NREL).replace(precone=0.0)
    omega = case.rotor.rotor_speed
    beam = rb.sections_blade(_oracle_columns(NREL))
    oracle = rb.extrapolated(beam, elements=(120, 240), rotor_speed=omega, count=6).frequency
    print("cantilever modes (the package), against the FE oracle:")
    for count in (6, 12, 24, 40):
        ours = checked_frequencies(case.blade, dataclasses.replace(case.options, modes=count))
        print(f"  N = {count:2d}: largest relative error {np.max(np.abs(ours[:6] / oracle - 1)):.1e}")
    m0, _, k0, direction, _ = rb.matrices(beam, rotor_speed=0.0, elements=240)
    m1, _, k1, _, _ = rb.matrices(beam, rotor_speed=omega, elements=240)
    # Jacobi scaling, as the oracle does (slopes and twists differ by orders of magnitude).
    scale = 1.0 / np.sqrt(np.diag(m0))
    m0, k0, m1, k1 = (scale[:, None] * x * scale[None, :] for x in (m0, k0, m1, k1))
    _, modes = eigh(k0, m0, subset_by_index=(0, 199))
    labels = _directions(modes, m0, direction)
    full = np.sqrt(eigh(k1, m1, eigvals_only=True, subset_by_index=(0, 5)))
    print("the blade's own non-rotating modes, against the full FE space:")
    for count in (4, 6, 8):
        pick = np.concatenate([np.flatnonzero(labels == j)[:count] for j in range(3)])
        basis = modes[:, pick]
        roots = np.sqrt(eigh(basis.T @ k1 @ basis, basis.T @ m1 @ basis, eigvals_only=True)[:6])
        print(f"  N = {count:2d}: largest relative error {np.max(np.abs(roots / full - 1)):.1e}")
    print("the package, cold cache: error against the FE oracle, time, peak memory:")
    for basis, counts in (("cantilever", (24, 40)), ("blade", (8, 12, 16))):
        for count in counts:
            for cache in (checked_frequencies, blade_modes.blade_coefficients,
                          blade_modes._blade_basis, mode_tables._elastic_basis):
                cache.cache_clear()
            tracemalloc.start()
            start = time.perf_counter()
            ours = checked_frequencies(case.blade, dataclasses.replace(
                case.options, modes=count, basis=basis))
            elapsed = time.perf_counter() - start
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            error = np.max(np.abs(ours[:6] / oracle - 1))
            print(f"  {basis:10s} N = {count:2d}: {error:.1e}, {elapsed:5.2f} s, "
                  f"{peak / 1e6:6.1f} MB")


if __name__ == "__main__":
    from hingeless.blas_threads import limit_blas_threads

    limit_blas_threads(1)  # as the command line and run_sweep (hingeless.blas_threads)
    main()
