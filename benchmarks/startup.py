"""Start-up time of the package and its command line (issue 22: ≤ 0.4 s).

Each command runs in a fresh interpreter, best of ``--repeat`` (default 7) wall times and,
separately, CPU times (user + system of the child: on a shared machine the wall time
includes the waits for a core), interleaved with the same interpreter's ``import numpy`` so
the ratio is measured in one run on this (shared, noisy) machine:

* ``python -c "import hingeless"``;
* ``hingeless --help`` (the typer app built, every command's options);
* ``python -c "import numpy"``, the floor any numerical package pays.

tests/test_startup.py checks what makes it fast (no scipy.linalg, scipy.optimize,
scipy.integrate, matplotlib, xarray, dask or pandas loaded at import); this script measures
it.

Run: ``.venv/bin/python benchmarks/startup.py [--json] [--repeat N]``.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time

COMMANDS = {
    "import hingeless": [sys.executable, "-c", "import hingeless"],
    "hingeless --help": [sys.executable, "-m", "hingeless", "--help"],
    "import numpy": [sys.executable, "-c", "import numpy"],
}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _seconds(command) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of ``command``."""
    cpu, start = _children_cpu(), time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start, _children_cpu() - cpu


def main(argv) -> None:
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 7
    best = {name: float("inf") for name in COMMANDS}
    best_cpu = dict(best)
    for _ in range(repeat):
        for name, command in COMMANDS.items():  # interleaved: the same load for each
            wall, cpu = _seconds(command)
            best[name], best_cpu[name] = min(best[name], wall), min(best_cpu[name], cpu)
    result = {name: {"seconds": s, "over_import_numpy": s / best["import numpy"],
                     "cpu_seconds": best_cpu[name]}
              for name, s in best.items()}
    if "--json" in argv:
        print(json.dumps(result, indent=2))
        return
    print(f"start-up, best of {repeat} fresh interpreters (target: 0.4 s)")
    for name, r in result.items():
        print(f"  {name:18s} {r['seconds']:6.3f} s = {r['over_import_numpy']:5.2f} x import numpy"
              f" (CPU {r['cpu_seconds']:.3f} s)")


if __name__ == "__main__":
    main(sys.argv[1:])
