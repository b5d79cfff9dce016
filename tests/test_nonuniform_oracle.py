"""The package's nonuniform blade with offsets, pretwist and a root cutout against the
independent finite-element oracle (tests/reference_beam.py; docs/theory.md §16).

The oracle linearizes its own Lagrangian (lag-then-flap Euler angles, Hermite elements,
Taylor arithmetic) about the undeformed blade at a collective θ, in vacuo, with the rotary
inertia the package keeps (``rotary="twist"``); the package is linearized at the same state
(q = 0, which is not an equilibrium with offsets or a propeller moment: both are the
quadratic Lagrangian there). Roots compared per rev, both sorted; the tolerance is the
package's own convergence in N at N = 12 (docs/theory.md §16.3: a few 1e-6 for the first
modes of a tapered blade) plus the oracle's (h⁴, Richardson).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import reference_beam as rb
from hingeless.analyses.stability import state_matrix
from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options

from test_nonuniform import tapered_sections


def _columns(blade):
    """The package blade as the oracle's absolute nondimensional columns (m_ref = 1)."""
    t = blade.sections
    mu = blade.gyration_radius
    k_a = mu * np.sqrt(blade.trapeze_ratio)
    return {"r": np.array(t.r), "mass": np.array(t.mass),
            "flap_stiffness": blade.lambda_flap * np.array(t.flap_stiffness),
            "lag_stiffness": blade.lambda_lag * np.array(t.lag_stiffness),
            "torsion_stiffness": blade.kappa * np.array(t.torsion_stiffness),
            "mass_radius_flap": mu * np.array(t.mass_radius_flap),
            "mass_radius_lag": mu * np.array(t.mass_radius_lag),
            "tension_radius": k_a * np.array(t.tension_radius),
            "twist": np.array(t.twist), "cg_offset": np.array(t.cg_offset)}


def _package(blade, theta, modes=12):
    eqs = BladeEquations(blade, Options(modes=modes))
    mass, damping, stiffness = eqs.linearize(np.zeros(eqs.size), theta, 0.0)
    roots = np.linalg.eigvals(state_matrix(mass, damping, stiffness))
    return np.sort(roots.imag[roots.imag > 1e-9])


def _oracle(blade, theta, count):
    columns = _columns(blade)
    cut = blade.root_cutout
    if columns["r"][0] < cut:  # the oracle's mesh starts at its first station: the clamp
        for name, values in columns.items():
            if name != "r":
                columns[name] = np.concatenate([[np.interp(cut, columns["r"], values)],
                                                values[columns["r"] > cut]])
        columns["r"] = np.concatenate([[cut], columns["r"][columns["r"] > cut]])
    beam = rb.sections_blade(columns, precone=blade.precone)
    return np.sort(rb.extrapolated(beam, theta=theta, count=count).frequency)


@pytest.mark.parametrize("theta, precone, cg", [(0.0, 0.0, 0.0), (0.3, 0.0, 0.004),
                                                (0.3, 0.05, -0.003)])
def test_tapered_twisted_blade_with_offset_against_the_oracle(theta, precone, cg):
    base = tapered_sections()
    table = dataclasses.replace(base, twist=(0.15, -0.1), cg_offset=(cg, cg))
    blade = Blade(lock_number=0.0, precone=precone, root_cutout=0.15, sections=table)
    ours = _package(blade, theta)[:6]
    theirs = _oracle(blade, theta, 6)
    # Measured: at most 4.5e-6 (N = 12), the package's convergence (theory.md §16.3).
    np.testing.assert_allclose(ours, theirs, rtol=1e-5)


def test_example_blade_in_si_units_against_the_oracle():
    # examples/hingeless-nonuniform.toml (illustrative): the SI table straight to the oracle
    # (rad/s at 40 rad/s, divided by Ω), the package through the dimensional loader's
    # reference values and ratios (per rev).
    import tomllib
    from pathlib import Path

    from hingeless.model.parameters import load_case

    path = Path(__file__).resolve().parent.parent / "examples" / "hingeless-nonuniform.toml"
    case = load_case(path)
    data = tomllib.loads(path.read_text())
    columns = {name: np.array(values, float) for name, values in data["sections"].items()}
    beam = rb.sections_blade(columns, precone=data["rotor"]["precone"])
    omega = data["rotor"]["rotor_speed"]
    theirs = np.sort(rb.extrapolated(beam, theta=0.0, rotor_speed=omega, count=6).frequency)
    blade = dataclasses.replace(case.blade, lock_number=0.0)
    # Five stations: the properties have kinks, the exact modes discontinuous higher
    # derivatives, and the cantilever basis converges slowly (theory.md §16.3): measured
    # with the composite quadrature (split at the stations) 1.6e-4 with N = 12, 4.3e-5 with
    # 16, 2.4e-5 with 20 (the lag mode), monotone; one Gauss rule over the span gave 1.6e-4,
    # 8.1e-5, 3.8e-6, the last a chance cancellation of its quadrature error.
    assert np.max(np.abs(_package(blade, 0.0, 12)[:6] / theirs - 1)) < 2e-4
    np.testing.assert_allclose(_package(blade, 0.0, 20)[:6], theirs, rtol=3e-5)
