"""Nonuniform blades and the root cutout (issue 8 item 2; docs/theory.md §16).

References: the scalar (uniform) blade of the same residual, to rounding; an independent
Rayleigh–Ritz solution (tests/reference_nonuniform.py: Legendre-polynomial basis, exact
per-interval quadrature); the nonrotating uniform cantilever of length L = 1 − e,
ω_j = β_j² √Λ / L²; the potential and gyroscopic structure of the in-vacuo equations; the
blade-element thrust of the undeformed blade in closed form.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

import hingeless as h
from hingeless.errors import CaseFileError, ParameterError
from hingeless.model.equations import BladeEquations
from hingeless.model.parameters import Blade, Options, load_case
from hingeless.model.sections import Sections, weighted_mean

import reference_nonuniform as reference

BETA = (1.875104068711961, 4.694091132974175, 7.854757438237613)


def uniform_sections(r=(0.0, 1.0)):
    ones = (1.0,) * len(r)
    return Sections(r=r, mass=ones, flap_stiffness=ones, lag_stiffness=ones,
                    torsion_stiffness=ones, chord=ones, mass_radius=ones,
                    mass_radius_flap=(0.0,) * len(r), mass_radius_lag=ones,
                    tension_radius=ones)


def tapered_sections():
    """A linearly tapered blade (the properties are smooth on the span: no kinks)."""
    k1, km = np.array([0.3, 0.1]), np.array([1.3, 0.8])
    return Sections(r=(0.1, 1.0), mass=(1.7, 0.5), flap_stiffness=(3.0, 0.4),
                    lag_stiffness=(2.5, 0.5), torsion_stiffness=(2.0, 0.7), chord=(1.2, 0.8),
                    mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                    mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)), tension_radius=(1.2, 0.9))


def vacuum_frequencies(equations, count=3, elastic_only=False):
    """Lowest frequencies by direction of the undeformed blade in vacuo at θ = 0; with
    ``elastic_only`` the nonrotating blade (K(2Λ) − K(Λ), exact by homogeneity)."""
    q = np.zeros(equations.size)
    mass, _, stiffness = equations.linearize(q, 0.0, 0.0)
    if elastic_only:
        b = equations.blade
        doubled = BladeEquations(dataclasses.replace(b, lambda_flap=2 * b.lambda_flap,
                                                     lambda_lag=2 * b.lambda_lag,
                                                     kappa=2 * b.kappa), equations.options,
                                nodes=equations.basis.x.size)
        stiffness = doubled.linearize(q, 0.0, 0.0)[2] - stiffness
    out = {}
    for d in ("lag", "flap", "torsion"):
        sel = equations.directions == d
        values = scipy.linalg.eigh(stiffness[np.ix_(sel, sel)], mass[np.ix_(sel, sel)],
                                   eigvals_only=True)
        out[d] = np.sqrt(values[:count])
    return out


# --------------------------------------------------------------------------- uniform limit


@pytest.mark.parametrize("aero", ["greenberg", "quasi-steady"])
def test_a_table_of_ones_is_the_scalar_blade(aero):
    # Every field of the residual and of its exact linearization, off equilibrium, with
    # precone and rates: equal to rounding. The interior station splits the table's
    # quadrature into two panels (a composite rule); with 40 nodes both rules integrate
    # every term to rounding (measured 1e-14; with the default 32 the composite rule's
    # truncation is 7e-12).
    scalar = Blade(precone=0.05, gyration_ratio=0.0)
    table = dataclasses.replace(scalar, sections=uniform_sections((0.0, 0.4, 1.0)))
    options = Options(modes=4, aero=aero)
    a, b = BladeEquations(scalar, options, nodes=40), BladeEquations(table, options, nodes=40)
    rng = np.random.default_rng(3)
    q, qd, qdd = (0.02 * rng.normal(size=a.size) for _ in range(3))
    ra = a.residual(q, qd, qdd, theta=0.2, inflow=0.05)
    rb = b.residual(q, qd, qdd, theta=0.2, inflow=0.05)
    np.testing.assert_allclose(rb, ra, rtol=0, atol=1e-13 * np.max(np.abs(ra)))
    la, lb = a.linearization(q[None], 0.2, 0.05), b.linearization(q[None], 0.2, 0.05)
    for name in la._fields:
        x, y = getattr(la, name), getattr(lb, name)
        if x is not None:
            np.testing.assert_allclose(y, x, rtol=0, atol=1e-13 * max(np.max(np.abs(x)), 1.0),
                                       err_msg=name)
    assert b.initial_inflow(0.2) == pytest.approx(a.initial_inflow(0.2), rel=1e-14)
    np.testing.assert_allclose(b.structural_mass, a.structural_mass, rtol=1e-14)


def test_uniform_table_gives_the_seed_results():
    seed = h.builtin_case("seed-eq15").replace(modes=4)
    table = seed.replace(sections=uniform_sections())
    a, b = h.stability_at(seed, 0.25), h.stability_at(table, 0.25)
    np.testing.assert_allclose(b.eigenvalues, a.eigenvalues, rtol=1e-11)
    np.testing.assert_allclose(b.equilibrium.coordinates, a.equilibrium.coordinates,
                               rtol=1e-10, atol=1e-14)


# --------------------------------------------------------------------------- references


def test_tapered_blade_with_cutout_against_rayleigh_ritz():
    # In vacuo at θ = 0, rotating: the Galerkin frequencies are Ritz upper bounds of the
    # independent polynomial solution (exact quadrature both sides) and converge to it.
    blade = Blade(lock_number=0.0, root_cutout=0.15, sections=tapered_sections())
    ours = vacuum_frequencies(BladeEquations(blade, Options(modes=12)))
    for d in ("lag", "flap", "torsion"):
        theirs = reference.frequencies(blade, d, count=3, order=16)
        assert np.all(ours[d] >= theirs * (1 - 1e-10)), d
        # N = 12 (measured, §16.3): bending modes 1–2 within 2e-7, torsion (slower) within
        # 2e-6 and 4e-6, the third modes within 2e-5.
        tolerance = (2e-6, 4e-6) if d == "torsion" else (2e-7, 2e-7)
        for k in range(2):
            assert ours[d][k] == pytest.approx(theirs[k], rel=tolerance[k]), (d, k)
        assert ours[d][2] == pytest.approx(theirs[2], rel=2e-5), d


def test_uniform_cutout_nonrotating_is_the_short_cantilever():
    e = 0.2
    blade = Blade(lock_number=0.0, root_cutout=e, lambda_flap=0.01, lambda_lag=0.05,
                  kappa=0.002)
    ours = vacuum_frequencies(BladeEquations(blade, Options(modes=6)), elastic_only=True)
    length = 1.0 - e
    beta2 = np.square(BETA)
    np.testing.assert_allclose(ours["flap"], beta2 * math.sqrt(0.01) / length**2, rtol=1e-10)
    np.testing.assert_allclose(ours["lag"], beta2 * math.sqrt(0.05) / length**2, rtol=1e-10)
    gamma = math.pi * (np.arange(1, 4) - 0.5)
    np.testing.assert_allclose(ours["torsion"],
                               gamma * math.sqrt(0.002) / blade.gyration_radius / length,
                               rtol=1e-10)


def test_uniform_cutout_rotating_against_rayleigh_ritz():
    # The centrifugal tension of the whole outboard mass at the radius from the axis:
    # the hub-radius effect raises the rotating flap frequency (Southwell).
    e = 0.2
    scalar = Blade(lock_number=0.0, root_cutout=e, lambda_flap=0.01, lambda_lag=0.05,
                   kappa=0.002, gyration_ratio=0.5)
    ours = vacuum_frequencies(BladeEquations(scalar, Options(modes=14)))
    ones = (1.0, 1.0)
    r = 1.0 / math.sqrt(1.25)
    table = dataclasses.replace(scalar, gyration_ratio=0.0, sections=Sections(
        r=(0.0, 1.0), mass=ones, flap_stiffness=ones, lag_stiffness=ones,
        torsion_stiffness=ones, chord=ones, mass_radius=ones,
        mass_radius_flap=(0.5 * r,) * 2, mass_radius_lag=(r,) * 2, tension_radius=ones))
    for d in ("lag", "flap", "torsion"):
        theirs = reference.frequencies(table, d, count=3, order=14)
        np.testing.assert_allclose(ours[d][:2], theirs[:2], rtol=2e-6, err_msg=d)
    without = vacuum_frequencies(BladeEquations(dataclasses.replace(scalar, root_cutout=0.0),
                                                Options(modes=10)))
    assert ours["flap"][0] > without["flap"][0]


def test_mass_step_nonrotating_against_independent_quadrature():
    # A step in mass at midspan (two stations 1e-6 apart): the quadrature is split at the
    # stations (a composite rule, §16.3), so each panel's integrand is smooth. Measured with
    # the default 56 nodes: 9e-9 (mode 1) and 5.5e-7 (mode 2) relative, the same with 400
    # nodes, so what is left is the N = 10 basis's truncation (one global Gauss rule was
    # 7e-5 off with 56 nodes, 1.6e-6 with 400).
    r = (0.0, 0.5, 0.5 + 1e-6, 1.0)
    step = dataclasses.replace(uniform_sections(r), mass=(1.5, 1.5, 0.6, 0.6))
    blade = Blade(lock_number=0.0, sections=step)
    ours = vacuum_frequencies(BladeEquations(blade, Options(modes=10)), elastic_only=True)
    for d in ("flap", "lag"):
        theirs = reference.frequencies(blade, d, count=3, order=18, rotating=False)
        np.testing.assert_allclose(ours[d][:2], theirs[:2], rtol=1e-6, err_msg=d)
        assert abs(ours[d][0] / theirs[0] - 1) < 5e-8, d


# --------------------------------------------------------------------------- structure


def test_in_vacuo_structure_is_potential_and_gyroscopic():
    # With m(x) in the inertial forces and in the tension alike, the in-vacuo stiffness is
    # symmetric at a deflected equilibrium (precone loads it) and the Coriolis matrix is skew.
    blade = Blade(lock_number=0.0, precone=0.08, root_cutout=0.1, sections=tapered_sections())
    eqs = BladeEquations(blade, Options(modes=5))
    eq = h.equilibrium_at(h.builtin_case("seed-eq15").replace(
        lock_number=0.0, precone=0.08, root_cutout=0.1, sections=tapered_sections(), modes=5),
        0.3)
    mass, damping, stiffness = eqs.linearize(eq.coordinates, 0.3, 0.0)
    assert np.max(np.abs(eq.coordinates)) > 1e-3
    assert np.max(np.abs(stiffness - stiffness.T)) < 1e-12 * np.max(np.abs(stiffness))
    assert np.max(np.abs(damping + damping.T)) < 1e-13 * np.max(np.abs(damping))
    assert np.max(np.abs(damping)) > 1e-3
    np.testing.assert_allclose(mass, mass.T, atol=1e-15)
    np.testing.assert_allclose(mass, eqs.structural_mass_matrix, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(mass) > 0)


def test_thrust_of_undeformed_blade_with_cutout_and_taper():
    # Steady strip theory without drag, undeformed: C_T = (σa/2)(kθ − k_λλ) with
    # k = ∫_e^1 c̄ x², k_λ = ∫_e^1 c̄ x for c̄ = 1.2 − 0.4(x − 0.1)/0.9; the inflow
    # balance uses the same two integrals.
    e = 0.15
    blade = Blade(root_cutout=e, drag_coefficient=0.0, sections=tapered_sections())
    eqs = BladeEquations(blade, Options(modes=4, aero="steady"))

    def chord(x):
        return 1.2 - 0.4 * (x - 0.1) / 0.9

    import scipy.integrate
    k = scipy.integrate.quad(lambda x: chord(x) * x * x, e, 1)[0]
    k_lam = scipy.integrate.quad(lambda x: chord(x) * x, e, 1)[0]
    theta, lam = 0.2, 0.06
    expected = 0.5 * blade.solidity * blade.lift_slope * (k * theta - k_lam * lam)
    value = eqs.thrust_coefficient(np.zeros(eqs.size), theta=theta, inflow=lam)
    assert value == pytest.approx(expected, rel=1e-13)
    assert eqs.thrust_factor == pytest.approx(3 * k / 3, rel=1e-13)
    assert eqs.inflow_factor == pytest.approx(k_lam, rel=1e-13)
    lam0 = eqs.initial_inflow(theta)
    assert 2 * lam0 * abs(lam0) == pytest.approx(
        0.5 * blade.solidity * blade.lift_slope * (k * theta - k_lam * lam0), rel=1e-12)


# --------------------------------------------------------------------------- tables


def test_weighted_mean_by_hand():
    # ∫_0^1 (1 + x) x² dx / (1/3) = 3 (1/3 + 1/4) = 7/4
    assert weighted_mean((0.0, 1.0), (1.0, 2.0), 0.0) == pytest.approx(1.75, rel=1e-15)
    # on [0.5, 1] of a constant: the constant
    assert weighted_mean((0.0, 0.3, 1.0), (2.0, 2.0, 2.0), 0.5) == pytest.approx(2.0,
                                                                                  rel=1e-15)


def _dimensional(tmp_path, cutout, mass, stiffness_root=1.0):
    R, omega = 5.0, 40.0
    ref = 9.0 * omega**2 * R**4
    text = f"""
[rotor]
radius = {R}
rotor_speed = {omega}
blades = 4
air_density = 1.225
root_cutout = {cutout}

[sections]
r = [0.0, 2.5, 5.0]
mass = {list(mass)}
flap_stiffness = {[0.01 * ref * stiffness_root, 0.01 * ref, 0.01 * ref]}
lag_stiffness = {[0.2 * ref] * 3}
torsion_stiffness = {[0.002 * ref] * 3}
chord = [0.4, 0.4, 0.4]
mass_radius = [0.1, 0.1, 0.1]
mass_radius_flap = [0.06, 0.06, 0.06]
mass_radius_lag = [0.08, 0.08, 0.08]
tension_radius = [0.12, 0.12, 0.12]
"""
    path = tmp_path / "blade.toml"
    path.write_text(text)
    return load_case(path)


def test_dimensional_nonuniform_table_by_hand(tmp_path):
    case = _dimensional(tmp_path, 0.5, (12.0, 9.0, 6.0), stiffness_root=2.0)
    b, sec = case.blade, case.blade.sections
    e = 0.1
    # m_ref = ∫ m x² / ∫ x² over [0.1, 1], m = 12 − 6x/0.5 for x < 0.5, 9 − 6(x − 0.5) after.
    import scipy.integrate
    m = lambda x: np.interp(x, [0.0, 0.5, 1.0], [12.0, 9.0, 6.0])  # noqa: E731
    m_ref = (scipy.integrate.quad(lambda x: m(x) * x * x, e, 0.5)[0]
             + scipy.integrate.quad(lambda x: m(x) * x * x, 0.5, 1)[0]) / ((1 - e**3) / 3)
    assert case.rotor.mass == pytest.approx(m_ref, rel=1e-13)
    np.testing.assert_allclose(sec.mass, np.array([12.0, 9.0, 6.0]) / m_ref, rtol=1e-14)
    assert b.root_cutout == pytest.approx(0.1, rel=1e-15)
    assert b.lock_number == pytest.approx(3 * 1.225 * 2 * math.pi * 0.4 * 5.0 / m_ref,
                                          rel=1e-13)
    assert b.gyration_ratio == 0.0
    np.testing.assert_allclose(sec.mass_radius_flap, [0.6] * 3, rtol=1e-14)
    assert b.trapeze_ratio == pytest.approx(1.44, rel=1e-13)
    # The local flap stiffness at the nodes is EI(x)/(m_ref Ω² R⁴).
    eqs = BladeEquations(b, Options(modes=3))
    x = eqs.basis.x
    ei = np.interp(x, [0, 0.5, 1], [2.0, 1.0, 1.0]) * 0.01 * 9.0 / m_ref
    np.testing.assert_allclose(eqs.properties.flap_stiffness, ei, rtol=1e-13)


def test_dimensional_uniform_with_cutout_is_the_scalar_blade(tmp_path):
    case = _dimensional(tmp_path, 1.0, (9.0, 9.0, 9.0))
    assert case.blade.sections is None
    assert case.blade.root_cutout == pytest.approx(0.2)
    assert case.blade.lambda_flap == pytest.approx(0.01, rel=1e-14)
    assert case.blade.gyration_ratio == pytest.approx(0.75, rel=1e-14)


def test_case_with_sections_round_trips_through_toml(tmp_path):
    case = h.builtin_case("seed-eq15").replace(root_cutout=0.1, sections=tapered_sections())
    path = tmp_path / "round.toml"
    path.write_text(case.to_toml())
    again = load_case(path)
    assert again.blade == case.blade
    assert again.options == case.options


@pytest.mark.parametrize("change, message", [
    ({"mass": (1.0, -1.0)}, "mass at station 2 must be > 0"),
    ({"r": (0.0, 0.9)}, "from the root (r >= 0) to the tip (r = 1)"),
    ({"r": (0.3, 1.0)}, "cover the span from the root cutout"),
    ({"mass_radius": (1.0, 2.0)}, "at station 2 mass_radius = 2 differs"),
])
def test_bad_nondimensional_tables_are_one_line_errors(change, message):
    with pytest.raises(ParameterError) as info:
        h.builtin_case("seed-eq15").replace(
            root_cutout=0.1, sections=dataclasses.replace(uniform_sections(), **change))
    assert message in str(info.value) and "\n" not in str(info.value)


def test_gyration_ratio_with_a_table_is_refused():
    with pytest.raises(ParameterError, match="gyration_ratio must be 0 with a section table"):
        Blade(gyration_ratio=0.5, sections=uniform_sections())


def test_rigid_model_refuses_a_table():
    case = h.builtin_case("seed-eq15").replace(sections=uniform_sections(), model="rigid",
                                               flap_frequency=1.1, lag_frequency=0.7)
    with pytest.raises(ParameterError, match="model='rigid' takes the uniform blade"):
        BladeEquations(case.blade, case.options)


def test_sweep_points_with_tables_stack_by_basis():
    # Points with a table of one kind and one cutout stack (their node arrays per point);
    # another cutout is another basis and goes alone, with eigen_point's records
    # (tests/test_lockstep_tables.py: the batches against each point alone).
    from hingeless.studies.sweeps import eigen_point, eigen_points
    base = h.builtin_case("seed-eq15").replace(sections=tapered_sections(), root_cutout=0.1,
                                               modes=3)
    points = [(0, base), (1, base.replace(lambda_flap=0.02)), (2, base.replace(root_cutout=0.12))]
    records = eigen_points(points, [0.0, 0.1])
    alone = eigen_point(points[2][1], [0.0, 0.1])
    np.testing.assert_allclose(np.asarray(records[2]["tip_flap"]), np.asarray(alone["tip_flap"]),
                               rtol=1e-12)
    stacked = eigen_point(points[1][1], [0.0, 0.1])
    np.testing.assert_allclose(np.asarray(records[1]["tip_flap"]),
                               np.asarray(stacked["tip_flap"]), rtol=1e-10)


def test_critical_sweep_points_with_tables_stack_by_basis():
    from hingeless.analyses.lockstep import structure_key
    from hingeless.studies.sweeps import critical_point, critical_points
    base = h.builtin_case("seed-eq15").replace(sections=tapered_sections(), root_cutout=0.1,
                                               modes=3)
    other = base.replace(lambda_flap=0.02)
    assert structure_key(h.build_equations(base)) == structure_key(h.build_equations(other))
    assert structure_key(h.build_equations(base)) != structure_key(
        h.build_equations(base.replace(root_cutout=0.12)))
    records = critical_points([(0, base), (1, other)], (0.0, 0.3))
    alone = critical_point(other, (0.0, 0.3))
    if np.isnan(alone["theta_crit"]):
        assert np.isnan(records[1]["theta_crit"])
    else:
        assert records[1]["theta_crit"] == pytest.approx(alone["theta_crit"], abs=1e-8)
    assert records[1]["name"] == alone["name"]


def test_energy_fractions_use_the_full_structural_mass():
    # A blade whose mass falls 4:1 along the span, at θ = 0.3 in air: coupled flap–lag
    # roots. Each root's kinetic-energy shares must be those of the physical motion,
    # ∫m|v|², ∫m|w|², ∫I_p|φ|² (m from the table by linear interpolation, here, not from
    # the package's node arrays), not of the diagonal of ∫m ψ_i ψ_j.
    ones = (1.0, 1.0)
    sections = Sections(r=(0.0, 1.0), mass=(1.6, 0.4), flap_stiffness=(2.0, 0.5),
                        lag_stiffness=(2.0, 0.5), torsion_stiffness=ones, chord=ones,
                        mass_radius=ones, mass_radius_flap=(0.0, 0.0),
                        mass_radius_lag=ones, tension_radius=ones)
    case = h.builtin_case("seed-eq15").replace(sections=sections, modes=4)
    eqs = h.build_equations(case)
    result = h.stability_at(case, 0.3)
    b = eqs.basis
    mass = np.interp(b.x, sections.r, sections.mass)
    polar = np.interp(b.x, sections.r, np.full(2, case.blade.gyration_radius**2)) * mass
    nb = eqs.nb
    off_diagonal = eqs.structural_mass_matrix - np.diag(eqs.structural_mass)
    assert np.max(np.abs(off_diagonal)) > 0.05  # the diagonal alone would be wrong
    for k in range(result.modes.shape[1]):
        x = result.modes[:, k]
        v, w = x[:nb] @ b.shape, x[nb:2 * nb] @ b.shape
        phi = x[2 * nb:] @ b.twist
        shares = np.array([b.weights @ (mass * np.abs(v) ** 2),
                           b.weights @ (mass * np.abs(w) ** 2),
                           b.weights @ (polar * np.abs(phi) ** 2)])
        np.testing.assert_allclose(result.fractions[k], shares / shares.sum(), atol=1e-10)


# ------------------------------------------------- a nondimensional table as a CSV file


def _offset_sections():
    """A three-station table with every optional column nonzero somewhere."""
    km = np.array([1.3, 1.0, 0.8])
    k1 = np.array([0.3, 0.2, 0.1])
    return Sections(r=(0.1, 0.55, 1.0), mass=(1.7, 1.1, 0.5),
                    flap_stiffness=(3.0, 1.3, 0.4), lag_stiffness=(2.5, 1.2, 0.5),
                    torsion_stiffness=(2.0, 1.1, 0.7), chord=(1.2, 1.0, 0.8),
                    mass_radius=tuple(km), mass_radius_flap=tuple(k1),
                    mass_radius_lag=tuple(np.sqrt(km**2 - k1**2)),
                    tension_radius=(1.2, 1.0, 0.9), twist=(0.05, 0.0, -0.08),
                    cg_offset=(0.0, 0.001, 0.002), aero_offset=(0.0, -0.001, 0.0))


_HEAD = 'name = "tabled"\nbase = "seed-eq15"\nroot_cutout = 0.1\nmodes = 3\n'


def _write_csv(path, columns):
    names = list(columns)
    rows = [",".join(names)] + [",".join(repr(float(columns[n][k])) for n in names)
                                for k in range(len(columns["r"]))]
    path.write_text("# a nondimensional section table\n" + "\n".join(rows) + "\n")


def test_nondimensional_csv_table_is_the_inline_table(tmp_path):
    """A nondimensional case file's ``sections = "FILE.csv"`` (relative to the case file's
    folder) gives the same blade as the inline ``[sections]`` table, hence the same M, C, K."""
    table = _offset_sections().to_dict()
    inline = tmp_path / "inline.toml"
    inline.write_text(_HEAD + "\n[sections]\n" + "".join(
        f"{k} = {[float(v) for v in values]!r}\n" for k, values in table.items()))
    folder = tmp_path / "cases"
    (folder / "tables").mkdir(parents=True)
    _write_csv(folder / "tables" / "blade.csv", table)
    tabled = folder / "tabled.toml"
    tabled.write_text(_HEAD + 'sections = "tables/blade.csv"\n')
    a, b = load_case(inline), load_case(tabled)
    assert b.blade.sections is not None
    assert a.blade == b.blade and a.options == b.options
    q = np.full(BladeEquations(a.blade, a.options).size, 1e-3)
    for left, right in zip(BladeEquations(a.blade, a.options).linearize(q, 0.2, 0.05),
                           BladeEquations(b.blade, b.options).linearize(q, 0.2, 0.05)):
        np.testing.assert_allclose(right, left, rtol=0, atol=1e-13 * np.abs(left).max())


@pytest.mark.parametrize("edit, error, words", [
    (lambda t: t.replace("mass_radius_lag", "mass_radius_lagg", 1), ParameterError,
     ["unknown column 'mass_radius_lagg'", "columns are"]),
    (lambda t: t.replace(",0.5,", ",abc,", 1), CaseFileError,
     ["row 4, column 'mass': not a number: 'abc'"]),
    (lambda t: t.replace(",0.5,", ",-0.5,", 1), ParameterError,
     ["mass at station 3 must be > 0"]),
    (lambda t: t + "1.5,2\n", CaseFileError, ["row 5 has 2 values, the header 13"]),
])
def test_malformed_nondimensional_csv_is_a_one_line_error(tmp_path, edit, error, words):
    table = _offset_sections().to_dict()
    csv_path = tmp_path / "blade.csv"
    _write_csv(csv_path, table)
    csv_path.write_text(edit(csv_path.read_text()))
    case_path = tmp_path / "tabled.toml"
    case_path.write_text(_HEAD + 'sections = "blade.csv"\n')
    with pytest.raises(error) as info:
        load_case(case_path)
    message = str(info.value)
    assert message.startswith(str(csv_path)) and "\n" not in message
    for word in words:
        assert word in message


def test_mass_radius_left_out_of_a_nondimensional_table_is_derived():
    # Issue 18 item 6: k_m = √(k_m1² + k_m2²) when the table leaves mass_radius out; by
    # hand for the taper's two stations.
    full = tapered_sections()
    derived = dataclasses.replace(full, mass_radius=None)
    np.testing.assert_allclose(derived.mass_radius, (1.3, 0.8), rtol=1e-15)
    columns = {k: v for k, v in full.to_dict().items() if k != "mass_radius"}
    blade = Blade(root_cutout=0.1, sections=columns)
    np.testing.assert_allclose(blade.sections.mass_radius, (1.3, 0.8), rtol=1e-15)
