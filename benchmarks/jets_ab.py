"""The jet pass of two versions of ``hingeless/model/jets.py`` in one process, alternated.

The CPU time of a jet pass (``LockstepPath.linearize``: the N = 6 linearization with ∂/∂θ
of the 12 x 12 θ_crit map's stacked points, ``benchmarks/analysis_cost.py``'s part 2) at
each batch size P, with this checkout's jets module and with another checkout's (``--base
DIR``, e.g. a worktree of main), swapped in every module of the package that names them,
run in turns (ABBA, ``--rounds`` of each, ``time.process_time``); the two passes' M, C, K
are checked equal bit for bit first. In one process both versions meet the same load, which
back-to-back runs on a shared host do not. Prints the medians and minima and their ratio.

Run: ``.venv/bin/python benchmarks/jets_ab.py --base /tmp/base/src [--sizes 1,16,36,64,144]
[--rounds 8]``. BLAS on one thread and the allocator's setting, as the command line runs them.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

NAMES = ("Jet", "ZERO", "sin_cos", "times", "integrals", "zeros_like")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True,
                        help="the other checkout's src directory (holding hingeless/)")
    parser.add_argument("--sizes", default="1,16,36,64,144")
    parser.add_argument("--rounds", type=int, default=8)
    args = parser.parse_args(argv)

    from hingeless.blas_threads import limit_blas_threads
    from hingeless.heap import keep_freed_memory

    limit_blas_threads()
    keep_freed_memory()
    import hingeless.model.jets as this
    from hingeless.analyses import lockstep

    import analysis_cost

    path = os.path.join(args.base, "hingeless", "model", "jets.py")
    spec = importlib.util.spec_from_file_location("hingeless.model._base_jets", path)
    base = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(base)
    modules = [m for name, m in sys.modules.items()
               if name.startswith("hingeless.") and m is not None and m not in (this, base)]

    def use(jets):
        for module in modules:
            for name in NAMES:
                current = getattr(module, name, None)
                if current is not None and (current is getattr(this, name)
                                            or current is getattr(base, name)):
                    setattr(module, name, getattr(jets, name))

    equations, _ = analysis_cost.map_equations()
    stack = lockstep.LockstepPath(equations)
    n = stack.size
    versions = (("base", base), ("this", this))
    print(f"load {os.getloadavg()[0]:.2f}")
    for P in (int(s) for s in args.sizes.split(",")):
        points = stack.points(np.arange(P))
        z = np.random.default_rng(P).normal(size=(P, n + 1)) * 1e-2
        theta = np.full(P, 0.1)
        matrices = {}
        for tag, jets in versions:
            use(jets)
            matrices[tag] = stack.linearize(points, z, theta)[1:4]
        assert all(np.array_equal(a, b) for a, b in zip(*matrices.values())), "not bit for bit"
        seconds = {"base": [], "this": []}
        number = max(2, 400 // P)
        for r in range(args.rounds):
            for tag, jets in versions if r % 2 == 0 else versions[::-1]:
                use(jets)
                start = time.process_time()
                for _ in range(number):
                    stack.linearize(points, z, theta)
                seconds[tag].append((time.process_time() - start) / number)
        old, new = np.array(seconds["base"]), np.array(seconds["this"])
        print(f"P = {P:4d}: base {np.median(old) * 1e3:.3f} ms (min {old.min() * 1e3:.3f}), "
              f"this {np.median(new) * 1e3:.3f} ms (min {new.min() * 1e3:.3f}); this/base "
              f"median {np.median(new) / np.median(old):.3f}, min {new.min() / old.min():.3f}")
    use(this)


if __name__ == "__main__":
    main()
