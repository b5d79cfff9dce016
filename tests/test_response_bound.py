"""The amplitude bound of the time response: which tip deviation reaches it.

The README's example (θ = 0.4, R̄ = 0, ``--bound 0.00105``, ``tip_lag = 0.001``) stops at
ψ = 0.589 rad with the default ``coupling_model = "axes"``: not an integrator fault nor a
check of the disturbance against the bound, but the tip twist, which the lag disturbance
drives to 1.05e-3 rad within a tenth of a revolution; with ``"compliance"`` (R̄ = 0: no
structural coupling) the unstable lag mode grows to the bound after 12 revolutions. The
reference is the linearized response (matrix exponential), an independent code path, which
crosses the bound at the same azimuth at these small amplitudes.
"""

from __future__ import annotations

import math

import pytest

from hingeless.analyses.response import simulate

TWO_PI = 2.0 * math.pi


@pytest.mark.parametrize("coupling_model, direction, earliest, latest", [
    ("axes", "twist", 0.0, 0.2), ("compliance", "lag", 10.0, 20.0)])
def test_the_message_names_the_deviation_that_reached_the_bound(coupling_model, direction,
                                                                 earliest, latest):
    runs = [simulate("seed-eq15", 0.4, {"tip_lag": 1e-3}, duration=40,
                     amplitude_bound=0.00105, coupling=0.0, coupling_model=coupling_model,
                     modes=2, linearized=linearized) for linearized in (False, True)]
    for r in runs:
        assert r.reached_bound and r.success
        assert f"the tip {direction} deviation reached the amplitude bound" in r.message
        assert earliest * TWO_PI < r.end < latest * TWO_PI
        size = {"twist": abs(r.tip_deviation()["phi"][-1]),
                "lag": abs(r.tip_deviation()["v"][-1])}[direction]
        assert size == pytest.approx(0.00105, rel=1e-6)
    nonlinear, linear = runs
    assert nonlinear.end == pytest.approx(linear.end, rel=1e-3)
