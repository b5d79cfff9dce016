"""The package's nonuniform blade with offsets, pretwist and a root cutout against the
independent finite-element oracle (tests/reference_beam.py; docs/theory.md §16).

The oracle linearizes its own Lagrangian (lag-then-flap Euler angles, Hermite elements,
Taylor arithmetic) about the undeformed blade at a collective θ, in vacuo, with the rotary
inertia the package keeps (``rotary="twist"``); the package is linearized at the same state
(q = 0, which is not an equilibrium with offsets or a propeller moment: both are the
quadratic Lagrangian there). Roots compared per rev, both sorted; the tolerance is the
package's own convergence in N at N = 12 (docs/theory.md §16.3: about 2e-6 for the first
bending and torsion modes of a tapered blade) plus the oracle's (h⁴, Richardson).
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
    np.testing.assert_allclose(ours, theirs, rtol=2e-5)
