"""The flapwise centre of mass and the tension-centre offsets (issue 23 item 1; docs/theory.md
§16.8): the columns ``cg_offset_flap`` (z_I), ``tension_offset`` (x_T) and
``tension_offset_flap`` (z_T).

References, independent of the package's residual:

* the finite-element oracle (tests/reference_beam.py), which gets the flapwise centre of mass
  from its kinetic energy of the section's mass points and the tension centre from the
  stretch of its own lag-then-flap frame (the fibre at the tension centre does not stretch),
  both by Taylor arithmetic; compared about the undeformed state, and about the equilibrium
  where that equilibrium is the undeformed state (the closed form below);
* closed forms by adaptive quadrature of the textbook cantilever and sine shapes: the
  tension acting x_T ahead of the elastic axis loads the lag bending by −x_T∫T₀ψ″ and
  couples flap and torsion by −x_T∫T₀ψ″ϑ (T₀ = (1 − x²)/2); a centre of mass and a tension
  centre at the same constant offset carry the centrifugal force on one line, so the
  bending moments cancel exactly (in vacuo, θ = 0, no precone): the flapwise pair leaves
  the undeformed blade an equilibrium;
* symmetries: e₃ at the pitch ϑ is e₂ at ϑ + π/2, so offsets along e₃ at θ are offsets along
  e₂ at θ + π/2 on the section turned a quarter (flap and lag stiffnesses and mass radii
  exchanged); an offset +z of a blade without precone and pretwist at θ = 0 is the mirror
  image of −z;
* the potential and gyroscopic structure in vacuo; zero columns are today bit for bit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate

import reference_beam as rb
from hingeless.analyses.equilibrium import equilibrium_path
from hingeless.analyses.stability import state_matrix
from hingeless.errors import ParameterError
from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options
from hingeless.model.sections import Sections
from roots import assert_roots_close

from test_nonuniform import tapered_sections, uniform_sections
from test_offsets import BETA1, GAMMA1, NORM, bending, torsion

NEW = ("cg_offset_flap", "tension_offset", "tension_offset_flap")


def quad(f):
    return scipy.integrate.quad(f, 0.0, 1.0, epsabs=1e-14, epsrel=1e-13, limit=200)[0]


def bending_curvature(x, beta=BETA1):
    alpha = (math.sinh(beta) - math.sin(beta)) / (math.cosh(beta) + math.cos(beta))
    return beta**2 * (math.cosh(beta * x) + math.cos(beta * x)
                      - alpha * (math.sinh(beta * x) + math.sin(beta * x)))


def with_columns(base, **columns):
    n = len(base.r)
    return dataclasses.replace(base, **{name: tuple(np.broadcast_to(value, n))
                                        for name, value in columns.items()})


def roots_at(blade, theta, q=None, modes=12):
    eqs = BladeEquations(blade, Options(modes=modes))
    q = np.zeros(eqs.size) if q is None else q
    mass, damping, stiffness = eqs.linearize(q, theta, 0.0)
    roots = np.linalg.eigvals(state_matrix(mass, damping, stiffness))
    return np.sort(roots.imag[roots.imag > 1e-9])


def oracle(blade, theta, count):
    t = blade.sections
    mu = blade.gyration_radius
    columns = {"r": np.array(t.r), "mass": np.array(t.mass),
               "flap_stiffness": blade.lambda_flap * np.array(t.flap_stiffness),
               "lag_stiffness": blade.lambda_lag * np.array(t.lag_stiffness),
               "torsion_stiffness": blade.kappa * np.array(t.torsion_stiffness),
               "mass_radius_flap": mu * np.array(t.mass_radius_flap),
               "mass_radius_lag": mu * np.array(t.mass_radius_lag),
               "tension_radius": mu * math.sqrt(blade.trapeze_ratio)
               * np.array(t.tension_radius),
               "twist": np.array(t.twist), "cg_offset": np.array(t.cg_offset)}
    columns.update({name: np.array(getattr(t, name)) for name in NEW})
    beam = rb.sections_blade(columns, precone=blade.precone)
    return np.sort(rb.extrapolated(beam, theta=theta, count=count).frequency)


def tapered(**columns):
    """The tapered blade of docs/theory.md §16.3 from its clamp at 0.1 (the oracle's mesh
    starts at the first station), pretwisted 0.15 → −0.1 rad, with the given columns."""
    return with_columns(tapered_sections(), twist=np.array([0.15, -0.1]), **columns)


# --------------------------------------------------------------------------- today

def test_zero_columns_are_today():
    base = Blade(precone=0.05, sections=tapered_sections(), root_cutout=0.1)
    zeros = dataclasses.replace(base, sections=with_columns(base.sections, **{n: 0.0 for n in NEW}))
    a, b = BladeEquations(base, Options(modes=3)), BladeEquations(zeros, Options(modes=3))
    q = 0.02 * np.random.default_rng(3).normal(size=a.size)
    la, lb = a.linearization(q[None], 0.2, 0.05), b.linearization(q[None], 0.2, 0.05)
    for name in ("residual", "stiffness", "damping", "mass"):
        np.testing.assert_array_equal(getattr(lb, name), getattr(la, name), err_msg=name)
    assert set(NEW).isdisjoint(base.sections.to_dict())  # a table without them writes as before
    assert "tension_offset" in with_columns(base.sections, tension_offset=0.001).to_dict()


# --------------------------------------------------------------------------- the FE oracle

ORACLE_CASES = {
    # name: (columns, θ, precone); offsets in R, the mass radii k_m1 ≥ 0.1·μ ≥ |z_I|
    "flapwise c.g., pitch and precone": (dict(cg_offset_flap=np.array([0.0025, 0.002])),
                                         0.3, 0.05),
    "tension centre ahead and above": (dict(tension_offset=np.array([0.008, 0.004]),
                                            tension_offset_flap=np.array([-0.004, 0.003])),
                                       0.3, 0.05),
    "all four offsets, flat pitch": (dict(cg_offset=np.array([0.004, -0.002]),
                                          cg_offset_flap=np.array([-0.002, 0.002]),
                                          tension_offset=np.array([-0.006, 0.006]),
                                          tension_offset_flap=np.array([0.006, 0.002])),
                                     0.0, 0.0),
}


@pytest.mark.parametrize("name", list(ORACLE_CASES))
def test_against_the_finite_element_oracle(name):
    """The six lowest in-vacuo roots about the undeformed state, N = 16. Tolerance 5e-6
    relative: the package's own convergence in N on this blade (without these offsets
    2.0e-6 at N = 12 and 0.9e-6 at N = 16; a tension centre ahead slows it, the "all four"
    case is 7.1e-6 off at N = 12, 2.9e-6 at 16, coming down with N) plus the oracle's
    (Richardson, < 1e-7). Measured: 0.75e-6, 1.5e-6, 2.9e-6 (the flapwise case was 1.8e-5 on
    the two torsion roots while z_I's precone share of the axial force was missing from the
    tension–torsion, docs/theory.md §16.8); the offsets move the roots by
    up to 1.8e-3, 4.3e-3 and 2.8e-3 of a root, 360 to 860 times the tolerance."""
    columns, theta, precone = ORACLE_CASES[name]
    blade = Blade(lock_number=0.0, precone=precone, sections=tapered(**columns),
                  root_cutout=0.1)
    without = dataclasses.replace(blade, sections=tapered())
    ours, theirs = roots_at(blade, theta, modes=16)[:6], oracle(blade, theta, 6)
    np.testing.assert_allclose(ours, theirs, rtol=5e-6)
    change = np.max(np.abs(ours - roots_at(without, theta, modes=16)[:6]) / ours)
    assert change > 1e-3


def test_flapwise_pair_about_its_equilibrium_against_the_oracle():
    """c.g. and tension centre at the same constant z above the elastic axis, θ = 0, no
    precone, no pretwist, in vacuo (the tapered blade): the centrifugal force acts on one
    line, so the undeformed blade is
    the equilibrium (the Newton solve stays at q = 0 to rounding) and its roots about it are
    the oracle's, to the tolerance above."""
    z = 0.002
    table = with_columns(tapered_sections(), cg_offset_flap=z, tension_offset_flap=z)
    blade = Blade(lock_number=0.0, sections=table, root_cutout=0.1)
    eqs = BladeEquations(blade, Options(modes=16))
    residual = eqs.linearization(np.zeros((1, eqs.size)), 0.0, 0.0).residual
    assert np.max(np.abs(residual)) < 1e-15
    start = equilibrium_path(eqs, [0.0]).records[0]
    assert np.max(np.abs(start.coordinates)) < 1e-12
    np.testing.assert_allclose(roots_at(blade, 0.0, start.coordinates, modes=16)[:6],
                               oracle(blade, 0.0, 6), rtol=5e-6)
    # one of the two alone is not an equilibrium at q = 0: the moment T₀ z or m z x
    alone = dataclasses.replace(blade, sections=with_columns(tapered_sections(),
                                                             tension_offset_flap=z))
    eqs_alone = BladeEquations(alone, Options(modes=16))
    assert np.max(np.abs(eqs_alone.linearization(np.zeros((1, eqs.size)), 0.0, 0.0)
                         .residual)) > 1e-4


# --------------------------------------------------------------------------- closed forms

def test_tension_ahead_one_mode_closed_form():
    """Uniform blade, N = 1, in vacuo, θ = 0, no precone, x_T = e: the lag load vector at
    q = 0 is −e∫T₀ψ₁″ and the flap–torsion stiffness K_wφ = K_φw = −e∫T₀ψ₁″ϑ₁, the other
    entries as without the offset; to 1e-10 (quadrature of the textbook shapes)."""
    e = 0.01
    blade = Blade(lock_number=0.0, sections=with_columns(uniform_sections(), tension_offset=e))
    plain = dataclasses.replace(blade, sections=uniform_sections())
    eqs, ref = BladeEquations(blade, Options(modes=1)), BladeEquations(plain, Options(modes=1))
    q = np.zeros((1, eqs.size))
    lin, lin0 = eqs.linearization(q, 0.0, 0.0), ref.linearization(q, 0.0, 0.0)
    tension = lambda x: 0.5 * (1.0 - x * x)  # noqa: E731
    load = -e * quad(lambda x: tension(x) * bending_curvature(x)) / NORM
    coupling = -e * quad(lambda x: tension(x) * bending_curvature(x) * torsion(x)) / NORM
    assert lin.residual[0, 0] == pytest.approx(load, rel=1e-10)
    lag, flap, twist = 0, 1, 2
    dK = lin.stiffness[0] - lin0.stiffness[0]
    assert dK[flap, twist] == pytest.approx(coupling, rel=1e-10)
    assert dK[twist, flap] == pytest.approx(coupling, rel=1e-10)
    dK[flap, twist] = dK[twist, flap] = 0.0
    assert np.max(np.abs(dK)) < 1e-15
    assert abs(coupling) > 1e-3


@pytest.mark.parametrize("direction", ["chordwise", "flapwise"])
def test_centre_of_mass_on_the_tension_line_cancels_the_moments(direction):
    """x_I = x_T = e (or z_I = z_T), constant, θ = 0, no precone, in vacuo: the bending
    moments of the offset mass's centrifugal force and of the tension cancel, so the static
    load at q = 0 is only the in-plane centrifugal force of the offset mass, −e∫ψ on the lag
    (chordwise), nothing (flapwise); to 1e-12 (the integration by parts of the quadrature)."""
    e = 0.01
    names = ("cg_offset", "tension_offset") if direction == "chordwise" else (
        "cg_offset_flap", "tension_offset_flap")
    blade = Blade(lock_number=0.0, sections=with_columns(uniform_sections(),
                                                         **{n: e for n in names}))
    eqs = BladeEquations(blade, Options(modes=4))
    residual = eqs.linearization(np.zeros((1, eqs.size)), 0.0, 0.0).residual[0]
    expected = np.zeros(eqs.size)
    if direction == "chordwise":
        expected[:eqs.nb] = -e * (eqs.basis.shape @ eqs.basis.weights)
        assert expected[0] == pytest.approx(-e * quad(bending) / NORM, rel=1e-10)
    np.testing.assert_allclose(residual, expected, atol=1e-12 * e)
    # each alone has a moment of order e
    alone = Blade(lock_number=0.0, sections=with_columns(uniform_sections(), **{names[1]: e}))
    one = BladeEquations(alone, Options(modes=4))
    assert np.max(np.abs(one.linearization(np.zeros((1, one.size)), 0.0, 0.0).residual)) > 0.1 * e


# --------------------------------------------------------------------------- symmetries

def _quarter_turned(blade):
    """The same physical blade described with the chord along the old e₃: stiffnesses and
    mass radii exchanged, offsets (x, z) → (z, −x)."""
    t = blade.sections
    table = dataclasses.replace(
        t, flap_stiffness=t.lag_stiffness, lag_stiffness=t.flap_stiffness,
        mass_radius_flap=t.mass_radius_lag, mass_radius_lag=t.mass_radius_flap,
        cg_offset=t.cg_offset_flap, cg_offset_flap=tuple(-v for v in t.cg_offset),
        tension_offset=t.tension_offset_flap,
        tension_offset_flap=tuple(-v for v in t.tension_offset))
    return dataclasses.replace(blade, lambda_flap=blade.lambda_lag,
                               lambda_lag=blade.lambda_flap, sections=table)


def test_quarter_turn_of_the_section():
    """e₃(ϑ) = e₂(ϑ + π/2): the blade with offsets along e₃ at θ is the quarter-turned blade
    with them along e₂ at θ + π/2, residual and M, C, K at a deflected state, to rounding."""
    base = Blade(lock_number=0.0, precone=0.04, root_cutout=0.1,
                 sections=tapered(cg_offset=0.002, cg_offset_flap=np.array([0.003, -0.001]),
                                  tension_offset=0.004,
                                  tension_offset_flap=np.array([-0.005, 0.002])))
    turned = _quarter_turned(base)
    a, b = BladeEquations(base, Options(modes=3)), BladeEquations(turned, Options(modes=3))
    q = 0.01 * np.random.default_rng(7).normal(size=(2, a.size))
    qd = 0.05 * np.random.default_rng(8).normal(size=(2, a.size))
    qdd = 0.05 * np.random.default_rng(9).normal(size=(2, a.size))
    ra = a.residual(q, qd, qdd, theta=0.25, inflow=0.0)
    rb_ = b.residual(q, qd, qdd, theta=0.25 + math.pi / 2, inflow=0.0)
    np.testing.assert_allclose(rb_, ra, atol=1e-13 * np.max(np.abs(ra)))
    la, lb = a.linearization(q, 0.25, 0.0), b.linearization(q, 0.25 + math.pi / 2, 0.0)
    for name in ("stiffness", "damping", "mass"):
        x, y = getattr(la, name), getattr(lb, name)
        np.testing.assert_allclose(y, x, atol=1e-12 * np.max(np.abs(x)), err_msg=name)


@pytest.mark.parametrize("name", ["cg_offset_flap", "tension_offset_flap"])
def test_an_offset_above_mirrors_one_below(name):
    """No precone, no pretwist, θ = 0: reflecting the blade in its plane maps +z to −z; the
    roots about each one's equilibrium are equal (paired, not sorted), and differ from the
    blade without the offset."""
    sections = {}
    for sign in (1.0, -1.0, 0.0):
        blade = Blade(lock_number=0.0, root_cutout=0.1,
                      sections=with_columns(tapered_sections(), **{name: sign * 0.003}))
        eqs = BladeEquations(blade, Options(modes=6))
        q = equilibrium_path(eqs, [0.0]).records[0].coordinates
        mass, damping, stiffness = eqs.linearize(q, 0.0, 0.0)
        sections[sign] = np.linalg.eigvals(state_matrix(mass, damping, stiffness))
    assert_roots_close(sections[-1.0], sections[1.0], rtol=1e-9, atol=1e-11)
    assert np.max(np.abs(np.sort(sections[1.0].imag) - np.sort(sections[0.0].imag))) > 1e-5


# --------------------------------------------------------------------------- structure

@pytest.mark.parametrize("precone", [0.0, 0.05])
def test_in_vacuo_potential_and_gyroscopic(precone):
    """In vacuo the tension-centre and flapwise offset terms are the variation of a
    potential and a gyroscopic form: K symmetric and C skew about the undeformed state (with
    precone: the stretch ∫ε_T in u pairs with the precone share of T) and, without precone,
    at a deflected state; the tension centre's Coriolis terms are there. (With precone and
    a c.g. offset too, the products of the two offsets the ordering drops leave 7e-10.)"""
    flap_cg = 0.002 if precone == 0.0 else 0.0
    blade = Blade(lock_number=0.0, root_cutout=0.1, precone=precone,
                  sections=tapered(cg_offset_flap=flap_cg, tension_offset=0.006,
                                   tension_offset_flap=-0.004))
    plain = dataclasses.replace(blade, sections=tapered(cg_offset_flap=flap_cg))
    eqs = BladeEquations(blade, Options(modes=4))
    states = [np.zeros(eqs.size)]
    if precone == 0.0:
        states.append(0.01 * np.random.default_rng(4).normal(size=eqs.size))
    for q in states:
        mass, damping, stiffness = eqs.linearize(q, 0.3, 0.0)
        assert np.max(np.abs(stiffness - stiffness.T)) < 1e-13 * np.max(np.abs(stiffness))
        assert np.max(np.abs(damping + damping.T)) < 1e-13 * np.max(np.abs(damping))
        np.testing.assert_allclose(mass, mass.T, atol=1e-16)
    damping0 = BladeEquations(plain, Options(modes=4)).linearize(np.zeros(eqs.size), 0.3, 0.0)[1]
    assert np.max(np.abs(eqs.linearize(np.zeros(eqs.size), 0.3, 0.0)[1] - damping0)) > 1e-4


# --------------------------------------------------------------------------- input

def test_bounds_of_the_new_columns():
    with pytest.raises(ParameterError, match="tension_offset at station 2 must be within"):
        with_columns(uniform_sections(), tension_offset=np.array([0.0, 0.3]))
    table = with_columns(uniform_sections(), cg_offset_flap=-0.01)
    assert isinstance(table, Sections) and table.has_offsets


# --------------------------------------------------------------------------- carried through

def test_lockstep_stack_matches_single_points():
    """A stack of two points (different precone) of a blade with the new offsets: each row of
    the stacked residual is the single point's (to rounding: the batched products)."""
    from hingeless.model.stacking import stack_equations
    table = tapered(cg_offset_flap=0.002, tension_offset=0.004, tension_offset_flap=-0.003)
    blades = [Blade(precone=p, sections=table, root_cutout=0.1) for p in (0.0, 0.05)]
    single = [BladeEquations(b, Options(modes=4)) for b in blades]
    stack = stack_equations(single)
    rng = np.random.default_rng(3)
    q, qd, qdd = (0.01 * rng.normal(size=(2, single[0].size)) for _ in range(3))
    stacked = stack.residual(q, qd, qdd, theta=np.array([[0.2], [0.3]]),
                             inflow=np.array([[0.03], [0.04]]))
    for p, eqs in enumerate(single):
        alone = eqs.residual(q[p], qd[p], qdd[p], theta=0.2 + 0.1 * p, inflow=0.03 + 0.01 * p)
        np.testing.assert_allclose(stacked[p], alone, rtol=1e-13, atol=1e-15)


def test_equilibrium_stability_response_sweep_campbell_carry_them():
    import hingeless
    plain = hingeless.resolve_case("seed-eq15").replace(sections=tapered(), root_cutout=0.1)
    on = plain.replace(sections=tapered(cg_offset_flap=0.002, tension_offset=0.006,
                                        tension_offset_flap=0.004))
    e0, e1 = hingeless.equilibrium_at(plain, 0.25), hingeless.equilibrium_at(on, 0.25)
    assert abs(e1.tip_lag - e0.tip_lag) > 1e-6
    s0, s1 = hingeless.stability_at(plain, 0.25), hingeless.stability_at(on, 0.25)
    assert not np.allclose(s0.eigenvalues, s1.eigenvalues, rtol=1e-6)
    r0 = hingeless.simulate(plain, 0.25, {"V1": 0.01}, duration=2.0)
    r1 = hingeless.simulate(on, 0.25, {"V1": 0.01}, duration=2.0)
    a0, a1 = np.asarray(r0.coordinates), np.asarray(r1.coordinates)
    steps = min(len(a0), len(a1))  # adaptive steps: compare the common ones' final state
    assert np.max(np.abs(a1[-1] - a0[-1])) > 1e-7 and steps > 1
    d0 = hingeless.sweep(plain, theta=[0.1, 0.25])
    d1 = hingeless.sweep(on, theta=[0.1, 0.25])
    name = next(v for v in d0.data_vars if np.issubdtype(d0[v].dtype, np.floating))
    assert not np.allclose(d0[name].values, d1[name].values, rtol=1e-9, equal_nan=True)
    c0 = hingeless.campbell(plain, [0.5, 1.0], theta=0.0)
    c1 = hingeless.campbell(on, [0.5, 1.0], theta=0.0)
    assert not np.allclose(np.asarray(c0.frequency), np.asarray(c1.frequency), rtol=1e-6,
                           equal_nan=True)


def _si_case(tmp_path, **extra):
    R = 5.0
    ref = 9.0 * 40.0**2 * R**4
    lines = "".join(f"{name} = {values!r}\n" for name, values in extra.items())
    text = f"""
[rotor]
radius = {R}
rotor_speed = 40.0
blades = 4
air_density = 1.225

[sections]
r = [0.0, 5.0]
mass = [10.0, 8.0]
flap_stiffness = [{0.01 * ref}, {0.01 * ref}]
lag_stiffness = [{0.2 * ref}, {0.2 * ref}]
torsion_stiffness = [{0.002 * ref}, {0.002 * ref}]
chord = [0.4, 0.4]
mass_radius = [0.1, 0.1]
mass_radius_flap = [0.06, 0.06]
mass_radius_lag = [0.08, 0.08]
tension_radius = [0.12, 0.12]
{lines}"""
    path = tmp_path / "offsets.toml"
    path.write_text(text)
    return path


def test_the_columns_in_a_dimensional_table(tmp_path):
    from hingeless.model.parameters import load_case
    case = load_case(_si_case(tmp_path, cg_offset_flap=[0.01, -0.02],
                              tension_offset=[0.05, 0.0], tension_offset_flap=[0.0, -0.03]))
    t = case.blade.sections
    np.testing.assert_allclose(t.cg_offset_flap, [0.002, -0.004], rtol=1e-14)
    np.testing.assert_allclose(t.tension_offset, [0.01, 0.0], rtol=1e-14)
    np.testing.assert_allclose(t.tension_offset_flap, [0.0, -0.006], rtol=1e-14)
    eqs = BladeEquations(case.blade, dataclasses.replace(case.options, modes=6))  # not auto
    np.testing.assert_allclose(eqs.constants.offset_flap, eqs.properties.mass * np.interp(
        eqs.basis.x, [0, 1], [0.002, -0.004]), rtol=1e-13)
    with pytest.raises(ParameterError, match=r"\|cg_offset_flap\| = 0.07 m exceeds "
                                             "mass_radius_flap = 0.06 m"):
        load_case(_si_case(tmp_path, cg_offset_flap=[0.0, 0.07]))
    with pytest.raises(ParameterError, match=r"\|tension_offset\| = 0.5 m exceeds the chord"):
        load_case(_si_case(tmp_path, tension_offset=[0.5, 0.0]))
