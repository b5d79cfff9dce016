"""The section's bending rotary inertia (``rotary_inertia = true``, docs/theory.md §6.1),
checked against values the package does not produce:

* the nonrotating uniform cantilever (the Rayleigh beam): the first-order correction
  ω² = ω₀²(1 − (k/R)² ∫φ′²/∫φ²) with φ the closed-form cantilever mode (cosh − cos −
  σ(sinh − sin)), integrated here by quadrature;
* the finite-element oracle (tests/reference_beam.py) with ``rotary="full"`` (the whole
  section rotational energy) against ``rotary="twist"`` (what the package keeps by default):
  the change of each root, uniform at θ = 0 and θ = 0.3 with precone, and the tapered,
  twisted blade with a c.g. offset and a wide chord;
* lockstep: a stack of points gives the single points' residuals.

And that the option carries through the residual, the equilibrium, the time response, the
sweep and the Campbell diagram; off, it changes nothing.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.polynomial.legendre import leggauss
from scipy.linalg import eigh

import reference_beam as rb
from test_nonuniform import tapered_sections
from test_nonuniform_oracle import _columns

import hingeless
from hingeless import Blade, BladeEquations, Options
from hingeless.analyses.stability import state_matrix
from hingeless.errors import ParameterError
from hingeless.model.parameters import parse_settings

BETA = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])


def _roots(blade, theta, rotary, modes=16, q=None, inflow=0.0):
    eqs = BladeEquations(blade, Options(modes=modes, rotary_inertia=rotary))
    q = np.zeros(eqs.size) if q is None else q
    roots = np.linalg.eigvals(state_matrix(*eqs.linearize(q, theta, inflow)))
    return np.sort(roots.imag[roots.imag > 1e-9])


def _slope_ratio(beta):
    """∫φ′²/∫φ² of the clamped–free cantilever mode with root β (Gauss–Legendre, 60 points)."""
    sigma = (np.cosh(beta) + np.cos(beta)) / (np.sinh(beta) + np.sin(beta))
    t, w = leggauss(60)
    x, w = 0.5 * (t + 1.0), 0.5 * w
    b = beta * x
    phi = np.cosh(b) - np.cos(b) - sigma * (np.sinh(b) - np.sin(b))
    slope = beta * (np.sinh(b) + np.sin(b) - sigma * (np.cosh(b) - np.cos(b)))
    return (w @ slope**2) / (w @ phi**2)


def test_option_validated_and_parsed():
    assert Options().rotary_inertia is False
    assert Options(rotary_inertia=True).rotary_inertia is True
    with pytest.raises(ParameterError, match="rotary_inertia must be true or false"):
        Options(rotary_inertia="yes")
    assert parse_settings(["rotary_inertia=true"]) == {"rotary_inertia": True}
    case = hingeless.resolve_case("seed-eq15").replace(rotary_inertia=True)
    assert case.options.rotary_inertia is True
    text = case.to_toml()
    assert "rotary_inertia = true" in text


def test_nonrotating_cantilever_rayleigh_correction():
    """K(2Λ) − K(Λ) is the nonrotating stiffness exactly (the stiffness is linear in Λ, the
    centrifugal and rotary-inertia centrifugal parts cancel); with the rotary inertia in the
    mass, ω²/ω₀² = 1/(1 + (k/R)² ∫φ′²/∫φ²), the Rayleigh quotient of the Euler–Bernoulli
    mode φ, exact to first order in (k/R)²: three modes of lag (k_m2) and flap (k_m1), to
    2·10⁻³ of the correction (the mode's own change is second order)."""
    mu, n = 0.01, 8
    blade = Blade(lambda_flap=0.0105, lambda_lag=0.1, kappa=0.003, lock_number=0.0,
                  gyration_radius=mu, gyration_ratio=1.0)  # k_m1² = k_m2² = μ²/2
    doubled = dataclasses.replace(blade, lambda_flap=0.021, lambda_lag=0.2)
    options = Options(modes=n, torsion="rigid", rotary_inertia=True)
    q = np.zeros(2 * n)
    mass, _, stiffness = BladeEquations(blade, options).linearize(q, 0.0, 0.0)
    plain = BladeEquations(blade, dataclasses.replace(options, rotary_inertia=False))
    mass0 = plain.linearize(q, 0.0, 0.0)[0]
    elastic = BladeEquations(doubled, options).linearize(q, 0.0, 0.0)[2] - stiffness
    correction = 0.5 * mu**2 * np.array([_slope_ratio(b) for b in BETA])
    expected = 1.0 / (1.0 + correction) - 1.0  # the Rayleigh quotient of the mode φ
    for block in (slice(0, n), slice(n, 2 * n)):  # lag, flap (uncoupled at θ = 0)
        k = elastic[block, block]
        with_rotary = eigh(0.5 * (k + k.T), mass[block, block], eigvals_only=True)[:3]
        without = eigh(0.5 * (k + k.T), mass0[block, block], eigvals_only=True)[:3]
        np.testing.assert_allclose(with_rotary / without - 1.0, expected, rtol=2e-3)
    # the closed form's own numbers: β₁ = 1.875, ∫φ′²/∫φ² = 4.65
    assert _slope_ratio(BETA[0]) == pytest.approx(4.6477, abs=1e-3)


@pytest.mark.parametrize("theta, precone", [(0.0, 0.0), (0.3, 0.0), (0.3, 0.05)])
def test_uniform_blade_against_the_oracle(theta, precone):
    """A wide chord (k_m/R = 0.1, k_m1/k_m2 = 0.3): the change of the nine lowest roots from
    the rotary inertia, the package's (N = 16) against the oracle's (40 elements),
    ``rotary="full"`` minus ``"twist"``; measured agreement 1.3·10⁻⁶ on the first five and
    0.2 % of the change on the others, of changes from 1.3·10⁻⁴ to 0.5 per rev (theory.md §6.1)."""
    kwargs = dict(gyration_radius=0.1, gyration_ratio=0.3, precone=precone)
    blade = Blade(lambda_flap=0.0105, lambda_lag=0.1, kappa=0.003, lock_number=0.0, **kwargs)
    beam = rb.uniform_blade(0.0105, 0.1, 0.003, **kwargs)
    full = rb.vibration(beam, theta=theta, elements=40, count=9, rotary="full").frequency
    twist = rb.vibration(beam, theta=theta, elements=40, count=9, rotary="twist").frequency
    change = _roots(blade, theta, True)[:9] - _roots(blade, theta, False)[:9]
    oracle = full - twist
    assert np.max(np.abs(oracle)) > 0.4 and np.min(np.abs(oracle)) > 1e-4
    np.testing.assert_allclose(change[:5], oracle[:5], rtol=3e-3, atol=1e-6)
    np.testing.assert_allclose(change, oracle, rtol=1e-2, atol=1e-5)


@pytest.mark.parametrize("theta, precone", [(0.0, 0.0), (0.3, 0.05)])
def test_tapered_offset_twisted_blade_against_the_oracle(theta, precone):
    """The tapered, pretwisted blade with a c.g. offset and a root cutout, with a wide chord
    (k_m/R = 0.06 at the root): the six lowest roots with the rotary inertia, package
    (N = 12) against the oracle's ``rotary="full"`` (Richardson-extrapolated), to the
    package's own convergence, and the change agrees (to 1 % of it or 3·10⁻⁵ of the root)."""
    table = dataclasses.replace(tapered_sections(), twist=(0.15, -0.1),
                                cg_offset=(0.004, 0.004))
    blade = Blade(lock_number=0.0, precone=precone, root_cutout=0.1, sections=table,
                  gyration_radius=0.05)
    beam = rb.sections_blade(_columns(blade), precone=precone)
    full = np.sort(rb.extrapolated(beam, theta=theta, count=6, rotary="full").frequency)
    twist = np.sort(rb.extrapolated(beam, theta=theta, count=6, rotary="twist").frequency)
    ours, plain = _roots(blade, theta, True, modes=12)[:6], _roots(blade, theta, False, 12)[:6]
    # Measured: 3.5e-6 (as without the rotary inertia) and, with precone and the offset
    # together, 9.0e-6 (2.2e-5 before the package kept the offset's precone share
    # −c_ps_p∫m x_I sin ϑ of the axial force in the tension–torsion, theory.md §16.4, as
    # the oracle does). Issue 21's acceptance asks 2e-4 of this independent exact model.
    np.testing.assert_allclose(ours, full, rtol=1.5e-5)
    assert np.max(np.abs(full - twist) / full) > 5e-3  # the term matters here
    assert np.all(np.abs((ours - plain) - (full - twist)) <= 1e-2 * np.abs(full - twist)
                  + 3e-5 * full)


def test_lockstep_stack_matches_single_points():
    """A stack of two points (different precone) of the rotary-inertia blade: each row of
    the stacked residual is the single point's (to rounding: the batched products)."""
    from hingeless.model.stacking import stack_equations
    blades = [Blade(gyration_radius=0.08, gyration_ratio=0.3, precone=p) for p in (0.0, 0.05)]
    options = Options(modes=4, rotary_inertia=True)
    single = [BladeEquations(b, options) for b in blades]
    stack = stack_equations(single)
    rng = np.random.default_rng(3)
    q, qd, qdd = (0.01 * rng.normal(size=(2, single[0].size)) for _ in range(3))
    stacked = stack.residual(q, qd, qdd, theta=np.array([[0.2], [0.3]]),
                             inflow=np.array([[0.03], [0.04]]))
    for p, eqs in enumerate(single):
        alone = eqs.residual(q[p], qd[p], qdd[p], theta=0.2 + 0.1 * p, inflow=0.03 + 0.01 * p)
        np.testing.assert_allclose(stacked[p], alone, rtol=1e-13, atol=1e-15)


# ------------------------------------------------------------------ carried through


def _wide_chord(**settings):
    return hingeless.resolve_case("seed-eq15").replace(gyration_radius=0.08, **settings)


def test_residual_changes_only_with_the_option():
    case = _wide_chord()
    rng = np.random.default_rng(5)
    off = BladeEquations(case.blade, case.options)
    on = BladeEquations(case.blade, dataclasses.replace(case.options, rotary_inertia=True))
    q, qd, qdd = (0.01 * rng.normal(size=off.size) for _ in range(3))
    r0 = off.residual(q, qd, qdd, theta=0.2, inflow=0.03)
    r1 = on.residual(q, qd, qdd, theta=0.2, inflow=0.03)
    assert np.max(np.abs(r1 - r0)) > 1e-6
    # the mass matrix's lag–lag block gains ∫I_vv ψ′ψ′: positive definite
    m0 = off.linearize(q, 0.2, 0.03)[0]
    m1 = on.linearize(q, 0.2, 0.03)[0]
    n = off.nb
    assert np.all(np.linalg.eigvalsh(0.5 * ((m1 - m0)[:n, :n] + (m1 - m0)[:n, :n].T)) > 0)


def test_equilibrium_stability_response_sweep_campbell_carry_it():
    on = _wide_chord(rotary_inertia=True)
    off = _wide_chord()
    e0, e1 = hingeless.equilibrium_at(off, 0.25), hingeless.equilibrium_at(on, 0.25)
    assert abs(e1.tip_flap - e0.tip_flap) > 1e-7
    s0, s1 = hingeless.stability_at(off, 0.25), hingeless.stability_at(on, 0.25)
    assert not np.allclose(s0.eigenvalues, s1.eigenvalues, rtol=1e-6)
    r0 = hingeless.simulate(off, 0.25, {"V1": 0.01}, duration=2.0)
    r1 = hingeless.simulate(on, 0.25, {"V1": 0.01}, duration=2.0)
    assert np.max(np.abs(np.asarray(r1.coordinates) - np.asarray(r0.coordinates))) > 1e-7
    d0 = hingeless.sweep(off, theta=[0.1, 0.25])
    d1 = hingeless.sweep(on, theta=[0.1, 0.25])
    name = next(v for v in d0.data_vars if np.issubdtype(d0[v].dtype, np.floating))
    assert not np.allclose(d0[name].values, d1[name].values, rtol=1e-9, equal_nan=True)
    c0 = hingeless.campbell(off, [0.5, 1.0], theta=0.0)
    c1 = hingeless.campbell(on, [0.5, 1.0], theta=0.0)
    assert not np.allclose(np.asarray(c0.frequency), np.asarray(c1.frequency), rtol=1e-6,
                           equal_nan=True)


def test_the_option_as_a_sweep_axis(tmp_path):
    """``--grid rotary_inertia=true,false``: each value's roots are the single-point
    analysis' roots by name (to 1e-9); the coordinate is int8 1/0 with CF flag attributes
    (NetCDF has no booleans) and survives a NetCDF round trip; a range or another word is one
    line of error."""
    import xarray as xr

    from hingeless.studies import sweeps
    from hingeless.studies.grid import parse_grid

    case = _wide_chord()
    thetas = [0.0, 0.2]
    ds = sweeps.sweep(case, {"rotary_inertia": [True, False]}, theta=thetas, modes=3)
    coordinate = ds["rotary_inertia"]
    assert coordinate.dtype == np.int8 and list(coordinate.values) == [1, 0]
    assert list(coordinate.attrs["flag_values"]) == [0, 1]
    assert coordinate.attrs["flag_meanings"] == "false true"
    names = [str(n) for n in ds["name"].values]
    for flag, on in ((1, True), (0, False)):
        sub = ds.sel(rotary_inertia=flag)
        for k, theta in enumerate(thetas):
            st = hingeless.stability_at(case.replace(rotary_inertia=on), theta, modes=3)
            for root in st.roots:
                j = names.index(root.name)
                assert sub["real"].values[k, j] == pytest.approx(root.real, abs=1e-9)
                assert sub["frequency"].values[k, j] == pytest.approx(root.imag, abs=1e-9)
    on, off = (ds.sel(rotary_inertia=f)["frequency"].values for f in (1, 0))
    assert np.nanmax(np.abs(on - off)) > 1e-4  # the two values differ
    path = tmp_path / "sweep.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        assert list(back["rotary_inertia"].values) == [1, 0]
        np.testing.assert_array_equal(back["frequency"].values, ds["frequency"].values)
    assert parse_grid("rotary_inertia=false,true").values == (False, True)
    for text, words in (("rotary_inertia=0:1:2", "not a range"),
                        ("rotary_inertia=yes", "true or false")):
        with pytest.raises(ParameterError, match=words):
            parse_grid(text)
