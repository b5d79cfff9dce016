"""A one-case θ sweep cut into segments carried in lockstep (``stability.sweep``'s default)
against the same sweep made point after point (``segments=1``).

The segmented sweep solves each segment's first equilibrium from the undeformed blade
instead of continuing it from the point before, so the two sweeps' equilibria are two
Newton solutions, each with a residual below ``RESIDUAL_TOLERANCE``: they may differ by up
to 2 RESIDUAL_TOLERANCE ‖J⁻¹‖∞ (J the static Jacobian; ≈ 5e-10 on seed-eq15, where
‖J⁻¹‖∞ ≈ 250), which is the tolerance on the coordinates and, relative, on the
eigenvalues. Measured: |Δq| ≤ 2.5e-12, |Δλ| ≤ 7e-12, eigenvalues ≤ 6e-12 in air (Newton
ends well below its tolerance there); |Δq| ≤ 3e-10, eigenvalues ≤ 5e-11 in vacuo.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hingeless as h
from hingeless.analyses.equilibrium import RESIDUAL_TOLERANCE
from hingeless.analyses.stability import sweep
from hingeless.analyses import lockstep, segments as segmented
from test_lockstep_tables import FULL, tapered

THETAS = np.linspace(0.0, 0.3, 61)


@pytest.fixture(scope="module")
def equations():
    return h.build_equations("seed-eq15")


@pytest.fixture(scope="module")
def sequential(equations):
    return sweep(equations, THETAS, segments=1)


def assert_same(records, reference):
    assert len(records) == len(reference)
    for a, b in zip(records, reference):
        inverse = np.linalg.norm(np.linalg.inv(b.static_jacobian), np.inf)
        tol = 2 * RESIDUAL_TOLERANCE * inverse
        assert a.theta == b.theta
        assert len(a.eigenvalues) == len(b.eigenvalues)
        assert np.max(np.abs(a.eigenvalues - b.eigenvalues) / np.abs(b.eigenvalues)) < tol
        assert np.max(np.abs(a.equilibrium.coordinates - b.equilibrium.coordinates)) < tol
        assert abs(a.equilibrium.inflow - b.equilibrium.inflow) < tol
        for name in ("mass", "damping", "stiffness"):
            x, y = getattr(a, name), getattr(b, name)
            assert np.max(np.abs(x - y)) <= tol * np.max(np.abs(y))
        assert np.max(np.abs(a.tangent - b.tangent)) <= inverse * tol * np.max(np.abs(b.tangent))
        assert [r.label for r in a.roots] == [r.label for r in b.roots]


def test_default_sweep_is_segmented(equations):
    assert segmented.segment_count(equations, len(THETAS)) == 10
    assert segmented.segment_count(equations, 5) == 1


@pytest.mark.parametrize("segments", [None, 2, 7, 16])
def test_segmented_equals_sequential(equations, sequential, segments):
    assert_same(sweep(equations, THETAS, segments=segments), sequential)


def test_order_and_history(equations, sequential):
    """A descending sweep, and one continued from given neighbours."""
    down = sweep(equations, THETAS[::-1], segments=1)
    assert_same(sweep(equations, THETAS[::-1], segments=6), down)
    assert_same(sweep(equations, THETAS[30:], history=sequential[27:30], segments=5),
                sweep(equations, THETAS[30:], history=sequential[27:30], segments=1))


def test_every_seam_redone_when_no_branch_matches(equations, sequential, monkeypatch):
    """With no tolerance every seam counts as a branch change: each segment after the first
    is recomputed by the sequential continuation from the end of the one before."""
    calls = []
    monkeypatch.setattr(segmented, "SAME_BRANCH", -1.0)
    original = segmented.sequential_path

    def counting(*args, **kwargs):
        calls.append(args[1])
        return original(*args, **kwargs)

    monkeypatch.setattr(segmented, "sequential_path", counting)
    assert_same(segmented.segment_sweep(equations, THETAS, (), 6), sequential)
    assert len(calls) == 5


def test_another_branch_at_a_seam_is_caught(equations, sequential, monkeypatch):
    """A segment whose first equilibrium is not the continuation of the segment before
    (here: moved by 1e-6, ten times the tolerance, the segment carrying on from it) is
    recomputed; a segment start the batch could not solve is recomputed too."""
    real = lockstep.LockstepPath._steps
    state = {"call": 0}

    def steps(self, points, thetas, starts, kind):
        out = real(self, points, thetas, starts, kind)
        if state["call"] == 0:  # the segments' first points
            eq = out[2].equilibrium
            moved = dataclasses.replace(eq, coordinates=eq.coordinates + 1e-6)
            out[2] = dataclasses.replace(out[2], equilibrium=moved)
            out[4] = None
        state["call"] += 1
        return out

    monkeypatch.setattr(lockstep.LockstepPath, "_steps", steps)
    assert_same(segmented.segment_sweep(equations, THETAS, (), 6), sequential)


def test_a_failing_sweep_fails_where_the_sequential_one_does():
    """seed-eq15 without structural coupling has no equilibrium beyond θ ≈ 0.488 (the
    static divergence of validation.md): both sweeps raise there, with the same message."""
    eqs = h.build_equations("seed-eq15", modes=4, coupling=0.0, coupling_model="axes")
    thetas = np.linspace(0.0, 0.6, 61)
    messages = []
    for segments in (1, None, 12):
        with pytest.raises(h.ConvergenceError) as info:
            sweep(eqs, thetas, segments=segments)
        messages.append((info.value.theta, str(info.value)))
    assert messages[0][0] == pytest.approx(0.48796, abs=1e-5)
    assert messages[1] == messages[0] and messages[2] == messages[0]


@pytest.mark.parametrize("settings", [
    dict(model="rigid"), dict(torsion="rigid"), dict(aero="quasi-steady"),
    dict(aero="steady"), dict(coupling_model="compliance", coupling=0.5),
    dict(lock_number=0.0), dict(inflow_dynamics="quasi-static"),
    dict(inflow_dynamics="dynamic"),
    dict(modes=3, sections=tapered(**FULL), root_cutout=0.1),
], ids=["rigid blade", "rigid torsion", "quasi-steady", "steady", "compliance", "in vacuo",
        "quasi-static inflow", "dynamic inflow", "section table"])
def test_every_model_option(settings):
    """Every structure the lockstep stacks: the segmented sweep is the sequential one."""
    eqs = h.build_equations("seed-eq15", **settings)
    thetas = np.linspace(0.0, 0.25, 26)
    assert_same(sweep(eqs, thetas, segments=4), sweep(eqs, thetas, segments=1))


def test_case_level_sweep_takes_segments(sequential):
    # Issue 18 item 6: the README's `segments=1` for stability_sweep was refused as an
    # unknown parameter of the case. Point after point, it is the sequential sweep itself
    # (the same equations, the same path); the default is the segmented one.
    # (stability_sweep names the roots by the in-vacuo modes; sweep labels them by energy.)
    one = h.stability_sweep("seed-eq15", THETAS, segments=1)
    assert [a.theta for a in one] == [b.theta for b in sequential]
    for a, b in zip(one, sequential):
        np.testing.assert_array_equal(np.sort_complex(a.eigenvalues),
                                      np.sort_complex(b.eigenvalues))
        np.testing.assert_array_equal(a.equilibrium.coordinates, b.equilibrium.coordinates)
    assert [r.name for r in one[-1].roots] == [r.name for r in
                                               h.stability_sweep("seed-eq15", THETAS)[-1].roots]
    for bad in (0, 1.5, True, "1"):
        with pytest.raises(h.errors.ParameterError, match="segments must be None"):
            h.stability_sweep("seed-eq15", [0.1], segments=bad)
        with pytest.raises(h.errors.ParameterError, match="segments must be None"):
            sweep(h.build_equations("seed-eq15"), [0.1], segments=bad)
