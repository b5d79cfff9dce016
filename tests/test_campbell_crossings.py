"""Crossings of the Campbell diagram's branches with the per-rev lines nP.

Closed form: the rigid blade hinged at the axis with a root spring, in vacuo and without
precone, has ω_β² = Ω² + K_β/I_b and ω_ζ² = K_ζ/I_b, so in units of the nominal speed
(frequency ν0 at s = 1) ω_β(s) = √(s² + ν_β0² − 1) and ω_ζ(s) = ν_ζ0. The flap branch
crosses nP (ω = n s) at s* = √((ν_β0² − 1)/(n² − 1)), the lag branch at s* = ν_ζ0/n.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app

FLAP, LAG = 1.15, 0.7  # rotating frequencies at the nominal speed [per rev]
RIGID = dict(model="rigid", flap_frequency=FLAP, lag_frequency=LAG, precone=0.0)


def _rigid(speeds):
    return hingeless.campbell(None, speeds=speeds, **RIGID)


def _found(result, branch, n):
    return [c for c in result.crossings() if c["name"] == branch and c["per_rev"] == n]


def _flap_error_bound(n, h):
    """Largest error of the secant root of g(s) = √(s² + a) − n s on a step h around s*:
    h²/8 · max|g''| / min|g'| over [s* − h, s* + h] (g'' = a/(s² + a)^{3/2} > 0,
    g' = s/√(s² + a) − n < 0)."""
    a = FLAP**2 - 1.0
    root = math.sqrt(a / (n * n - 1))
    s = np.linspace(max(root - h, 0.0), root + h, 201)
    g2 = a / (s**2 + a) ** 1.5
    g1 = np.abs(s / np.sqrt(s**2 + a) - n)
    return h * h / 8.0 * g2.max() / g1.min()


def test_rigid_blade_crossings_against_the_closed_form():
    h = 0.01
    result = _rigid(np.linspace(0.0, 1.2, 121))
    assert _found(result, "flap 1", 1) == []  # ω_β > s at every speed: never on 1P
    for n in range(2, 7):
        (record,) = _found(result, "flap 1", n)
        exact = math.sqrt((FLAP**2 - 1.0) / (n * n - 1))
        bound = _flap_error_bound(n, h)
        assert bound < 2e-4  # the test is sharp on this grid
        assert abs(record["speed"] - exact) <= bound, (n, record["speed"], exact, bound)
        assert record["frequency"] == pytest.approx(n * record["speed"], rel=1e-14)
        assert record["dominant"] == "flap" and record["rpm"] is None
    for n in range(1, 7):  # ω_ζ constant: g linear, so the interpolation is exact
        (record,) = _found(result, "lag 1", n)
        assert record["speed"] == pytest.approx(LAG / n, rel=1e-12)
        assert record["frequency_hz"] is None


def test_interpolation_error_within_the_secant_bound_on_coarser_grids():
    """The secant's error ∝ (s* − s_k)(s_k+1 − s*), so it falls as h² only on average;
    on every grid it stays within h²/8 · max|g''|/min|g'|, and is not zero."""
    exact = math.sqrt((FLAP**2 - 1.0) / 3.0)  # flap with 2P, s* ≈ 0.3274
    errors = []
    for count, h in ((13, 0.1), (25, 0.05), (49, 0.025)):
        (record,) = _found(_rigid(np.linspace(0.0, 1.2, count)), "flap 1", 2)
        errors.append(abs(record["speed"] - exact))
        assert errors[-1] <= _flap_error_bound(2, h), (h, errors)
    assert errors[0] > 1e-4 and errors[-1] < errors[0] / 10  # measurably off, then closer


def test_elastic_crossing_lies_on_the_line():
    """The interpolated crossing of the seed blade's flap 2 with nP, checked by solving the
    blade at that speed: its flap-2 frequency there is n s* to within the secant's miss,
    h²/8 · |ω''| (ω'' from the second differences of the branch around the crossing,
    doubled for its variation)."""
    speeds = np.linspace(0.6, 1.2, 13)
    result = hingeless.campbell("seed-eq15", speeds=speeds, modes=4)
    crossings = [c for c in result.crossings() if c["name"] == "flap 2"]
    assert crossings, result.crossings()
    record = crossings[0]
    n, at = record["per_rev"], record["speed"]
    omega = result.frequency[:, result.branch("flap 2")]
    k = int(np.searchsorted(speeds, at))
    second = np.abs(np.diff(omega, 2))[max(k - 2, 0):k + 1].max()  # = h² |ω''|
    tolerance = 2.0 * second / 8.0
    assert 1e-5 < tolerance < 2e-3
    check = hingeless.campbell("seed-eq15", speeds=[at], modes=4)
    flap = sorted(check.frequency[0, j] for j in range(check.branches)
                  if check.labels[0, j] == "flap")
    assert flap[1] == pytest.approx(n * at, abs=tolerance)


def test_per_rev_must_be_a_positive_integer():
    result = _rigid([0.0, 0.5, 1.0])
    assert len(result.crossings(per_rev=1)) == len([c for c in result.crossings()
                                                    if c["per_rev"] == 1])
    for bad in (0, 2.5, True):
        with pytest.raises(ParameterError, match="per_rev"):
            result.crossings(per_rev=bad)


def test_cli_json_and_text_report_the_crossings():
    runner = CliRunner()
    args = ["campbell", "--model", "rigid", "--set", f"flap_frequency={FLAP}",
            "--set", f"lag_frequency={LAG}", "--set", "precone=0", "--speed", "0:1.2:121"]
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    lag = [c for c in data["crossings"] if c["name"] == "lag 1" and c["per_rev"] == 2]
    assert lag[0]["speed"] == pytest.approx(LAG / 2, rel=1e-12)
    text = runner.invoke(app, args)
    assert text.exit_code == 0, text.stderr
    line = next(l for l in text.stdout.splitlines() if l.split()[:4] == ["lag", "1", "lag",
                                                                          "2P"])
    assert line.split()[4] == "0.3500"
