"""The allocator's thresholds (hingeless.heap): set by the command line, left to a user who
sets the allocator in the environment, and changing no result."""

import subprocess
import sys

import pytest

from hingeless import heap

glibc = pytest.mark.skipif(heap._glibc_mallopt() is None, reason="not glibc")


def test_the_environment_wins(monkeypatch):
    monkeypatch.setattr(heap, "_done", False)
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "131072")
    assert heap.keep_freed_memory() is False
    assert heap._done is False


CHILD = """
import os, resource, sys
for name in {variables!r}:
    os.environ.pop(name, None)
import numpy as np
import hingeless as h
from hingeless import heap
from hingeless.model.stacking import stack_equations
if sys.argv[1] == "set":
    assert heap.keep_freed_memory() is True
case = h.resolve_case("seed-eq15")
stack = stack_equations([h.build_equations(case.replace(kappa=k))
                         for k in np.linspace(0.001, 0.006, 64)])
q = np.full((64, stack.size), 1e-3)
stack.linearization(q, 0.1, 0.01)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
lin = stack.linearization(q, 0.1, 0.01)
faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
sys.stdout.buffer.write(repr(faults).encode() + b"\\n" + lin.stiffness.tobytes()
                        + lin.damping.tobytes() + lin.mass.tobytes())
"""


@glibc
def test_the_pages_stay_and_the_numbers_do_not_change():
    """A 64-point jet pass repeated: with the thresholds set, (nearly) no page is new to
    the process (without, thousands are: the count is the kernel's, exact, not a time);
    the matrices equal bit for bit."""
    out = {}
    for mode in ("set", "default"):
        run = subprocess.run([sys.executable, "-c", CHILD.format(
            variables=heap.USER_VARIABLES), mode], capture_output=True, timeout=120)
        assert run.returncode == 0, run.stderr.decode()
        faults, matrices = run.stdout.split(b"\n", 1)
        out[mode] = int(faults), matrices
    assert out["set"][1] == out["default"][1]
    # With the thresholds set the pass takes (nearly) no new page. Without them this machine
    # takes thousands (5,788 measured), but another C library version may adapt its own
    # thresholds sooner, so the default's count is reported, not asserted.
    assert out["set"][0] < 50, (out["set"][0], out["default"][0])


@glibc
def test_a_command_sets_it():
    code = ("import os, sys\n"
            f"for name in {heap.USER_VARIABLES!r}:\n    os.environ.pop(name, None)\n"
            "from hingeless import heap\nfrom hingeless.interfaces.cli import main\n"
            "try:\n    main(['frequencies', '--set', 'modes=2'])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('DONE' + repr(heap._done))\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert run.stderr.rsplit("DONE", 1)[1] == "True"
