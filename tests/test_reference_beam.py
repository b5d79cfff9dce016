"""The finite-element oracle (tests/reference_beam.py): verified, then used on the package.

Part 1 checks the oracle against numbers it does not share anything with:

* the nonrotating uniform cantilever, ω = β_j² √(EI/(m R⁴)) with β_j the roots of
  cos β cosh β = −1, and the clamped–free torsion ω = γ_j √(GJ/(m k_m²))/R, γ_j = π(j − ½);
* Wright, Smith, Thresher & Wang (1982), "Vibration modes of centrifugally stiffened beams",
  J. Appl. Mech. 49, Table 1 (also Hodges & Rutkowski 1981): the rotating uniform
  cantilever, ω̄ = ω√(mR⁴/EI) at ν = Ω√(mR⁴/EI) = 2…12, three modes, five decimals
  (``tests/reference.py`` holds the table as the project has it; its digits agree with the
  project's own Rayleigh–Ritz solution, also used below);
* torsion with the propeller moment: ω² = κγ_j²/μ² + p cos 2θ exactly when k_A = 0, and the
  finite-volume solution of ``tests/reference.py`` with the tension–torsion term;
* a tapered, pretwisted blade with a root cutout: a global Rayleigh–Ritz solution in
  polynomials of the flap–lag problem written here from its strong form;
* the centre-of-mass offset: the exact frequency equation of the nonrotating uniform
  cantilever with an offset (a sixth-order ODE solved by the matrix exponential), and the
  offset's centrifugal terms written out by hand.

Part 2 compares the package with the oracle, with the tolerance that the package's own
convergence in the number of modes N measures.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial.legendre import Legendre, leggauss
from scipy.linalg import eigh, expm
from scipy.optimize import brentq

import reference_beam as rb
from reference import WRIGHT_FLAP, rotating_beam_frequencies, torsion_frequencies_fd

import hingeless
from hingeless import Blade, BladeEquations, Options
from hingeless.analyses.stability import state_matrix
from hingeless.errors import ParameterError

BETA = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])
GAMMA = np.pi * np.array([0.5, 1.5, 2.5])
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


# ------------------------------------------------------------------ part 1: the oracle


def test_nonrotating_uniform_cantilever():
    """Ω = 0: the cantilever frequencies, three of each direction, to the mesh's 3·10⁻⁷."""
    lam_flap, lam_lag, kappa, mu = 0.0105, 0.1, 0.003, 0.025
    result = rb.vibration(rb.uniform_blade(lam_flap, lam_lag, kappa, gyration_radius=mu),
                          rotor_speed=0.0, elements=60, count=12)
    np.testing.assert_allclose(result.of("flap"), BETA**2 * math.sqrt(lam_flap), rtol=3e-7)
    np.testing.assert_allclose(result.of("lag"), BETA**2 * math.sqrt(lam_lag), rtol=3e-7)
    np.testing.assert_allclose(result.of("torsion"), GAMMA * math.sqrt(kappa) / mu, rtol=3e-7)


@pytest.mark.parametrize("nu", [2, 4, 8, 12])
def test_rotating_uniform_beam_against_wright(nu):
    """Wright et al. (1982) Table 1 to its five decimals (±5·10⁻⁶ plus the mesh's 10⁻⁵ on
    the third mode); lag with the same stiffness: ω̄_lag² = ω̄_flap² − ν² (inextensional)."""
    lam = 1.0 / nu**2
    result = rb.vibration(rb.uniform_blade(lam, lam, 1.0), elements=60, count=8)
    flap = result.of("flap") * nu
    np.testing.assert_allclose(flap, WRIGHT_FLAP[nu], atol=1.5e-5)
    np.testing.assert_allclose(result.of("lag") * nu, np.sqrt(np.square(WRIGHT_FLAP[nu])
                                                               - nu**2), atol=2e-5)
    # and the Rayleigh–Ritz solution of tests/reference.py (spectral), to the mesh's error
    # (third mode: 10⁻⁶ with 40 elements, (40/60)⁴ of it with 60)
    ritz = rotating_beam_frequencies(lam, count=3, terms=20)
    np.testing.assert_allclose(result.of("flap"), ritz, rtol=4e-7)


def test_torsion_with_propeller_and_tension_torsion():
    """Uncoupled torsion: k_A = 0 in closed form at θ = 0 and 0.4; with (k_A/k_m)² = 1.5 the
    finite-volume solution (Richardson-extrapolated, 10⁻⁸)."""
    kappa, mu = 0.003, 0.025
    for ratio, theta in ((0.0, 0.0), (0.3, 0.4)):  # k_m1/k_m2 and θ
        p = (1 - ratio**2) / (1 + ratio**2)
        blade = rb.uniform_blade(0.0105, 0.1, kappa, gyration_radius=mu, trapeze_ratio=0.0,
                                 gyration_ratio=ratio)
        result = rb.vibration(blade, theta=theta, elements=60, count=12)
        exact = np.sqrt(kappa * GAMMA**2 / mu**2 + p * math.cos(2 * theta))
        np.testing.assert_allclose(result.of("torsion"), exact, rtol=3e-7)
    blade = rb.uniform_blade(0.0105, 0.1, kappa, gyration_radius=mu, trapeze_ratio=1.5)
    result = rb.vibration(blade, elements=60, count=12)
    fd = torsion_frequencies_fd(kappa, mu**2, 1.5, mu**2)
    np.testing.assert_allclose(result.of("torsion"), fd, rtol=3e-7)


def _ritz_flap_lag(blade: rb.BeamBlade, theta: float, terms: int = 14, points: int = 80):
    """Flap–lag frequencies of a blade without offsets, precone or torsion coupling, by
    Rayleigh–Ritz in polynomials (x − x₀)² P_k on [x₀, 1], from the strong form

        (D(ϑ) [w'', v''])'' − (T [w', v'])' − [0, m v] = ω² m [w, v],
        T(x) = ∫ₓ¹ m ξ dξ,  D(ϑ) = Qᵀ diag(EI_flap, EI_lag) Q,  ϑ = θ + twist(x).
    """
    x0 = blade.root
    nodes, weights = leggauss(points)
    x = x0 + (1 - x0) * 0.5 * (nodes + 1)
    weights = 0.5 * (1 - x0) * weights
    props = blade.at(x)
    # T(x) by a second Gauss rule on [x, 1] at every point
    sub, sub_weights = leggauss(40)
    ends = x[:, None] + (1 - x[:, None]) * 0.5 * (sub + 1)
    tension = (np.interp(ends, blade.r, blade.mass) * ends * sub_weights).sum(axis=1) \
        * 0.5 * (1 - x)
    basis = [Legendre.basis(k, domain=[x0, 1.0]) for k in range(terms)]
    p0, p1, p2 = (np.array([b.deriv(k)(x) if k else b(x) for b in basis]) for k in range(3))
    s = x - x0
    value = s**2 * p0
    slope = 2 * s * p0 + s**2 * p1
    curvature = 2 * p0 + 4 * s * p1 + s**2 * p2
    angle = theta + props["twist"]
    c, sn = np.cos(angle), np.sin(angle)
    l1, l2, m = props["flap_stiffness"], props["lag_stiffness"], props["mass"]
    dww, dvv, dwv = l1 * c**2 + l2 * sn**2, l1 * sn**2 + l2 * c**2, (l2 - l1) * sn * c

    def form(a, coefficient, b):
        return (a * coefficient * weights) @ b.T

    kww = form(curvature, dww, curvature) + form(slope, tension, slope)
    kvv = form(curvature, dvv, curvature) + form(slope, tension, slope) - form(value, m, value)
    kwv = form(curvature, dwv, curvature)
    mm = form(value, m, value)
    stiffness = np.block([[kww, kwv], [kwv.T, kvv]])
    mass = np.block([[mm, np.zeros_like(mm)], [np.zeros_like(mm), mm]])
    return np.sqrt(eigh(stiffness, mass, eigvals_only=True))


def _tapered_blade(cg_offset=0.0, precone=0.0, kink=True):
    """Nondimensional: root cutout 0.1, mass 1.4 → 0.7, EI and GJ tapered by 3 (with a slope
    break at x = 0.5 if ``kink``, else linear), pretwist 0 → −0.25 rad, k_m1/k_m2 = 0.3 (the
    offset's share inside k_m2)."""
    r = np.array([0.1, 0.5, 1.0])
    columns = dict(mass=[1.4, 1.1, 0.7], flap_stiffness=[0.02, 0.012, 0.0067],
                   lag_stiffness=[0.15, 0.1, 0.05], torsion_stiffness=[0.006, 0.004, 0.002],
                   k2=[0.03, 0.026, 0.022], twist=[0.0, -0.125, -0.25])
    if not kink:
        r = r[[0, 2]]
        columns = {name: np.asarray(v)[[0, 2]] for name, v in columns.items()}
    k2 = np.sqrt(np.asarray(columns.pop("k2")) ** 2 + np.asarray(cg_offset, float) ** 2)
    return rb.BeamBlade(r=r, **columns, mass_radius_flap=0.3 * k2, mass_radius_lag=k2,
                        tension_radius=1.2 * np.sqrt(1.09) * k2, cg_offset=cg_offset,
                        precone=precone)


@pytest.mark.parametrize("theta", [0.0, 0.35])
def test_tapered_twisted_blade_with_cutout_against_ritz(theta):
    """Linear taper, linear pretwist, root cutout: the six lowest bending frequencies against
    the polynomial Rayleigh–Ritz solution, to 2·10⁻⁸ relative (the oracle extrapolated from
    30 and 60 elements; the Ritz solution's own error, 14 against 18 terms, is < 10⁻⁹; a
    slope break in the properties would make it converge only algebraically, so the Ritz
    blade has none)."""
    blade = _tapered_blade(kink=False)
    result = rb.extrapolated(blade, theta=theta, elements=(30, 60), count=12)
    bending = result.frequency[result.label != "torsion"][:6]
    ritz = _ritz_flap_lag(blade, theta)
    np.testing.assert_allclose(_ritz_flap_lag(blade, theta, terms=18)[:6], ritz[:6], rtol=1e-9)
    np.testing.assert_allclose(bending, ritz[:6], rtol=2e-8)


def _offset_exact(lam, kappa, k2, e, count):
    """Nonrotating uniform cantilever, chord in the disk plane, centre of mass e ahead of the
    elastic axis: Λ w'''' = ω²(w + eφ), κ φ'' + ω²(k_m² φ + e w) = 0 (m = 1), clamped at 0,
    free at 1. Roots of the 3×3 boundary determinant of exp(A(ω)) (y = w…w''', φ, φ')."""

    def determinant(omega):
        a = np.zeros((6, 6))
        a[0, 1] = a[1, 2] = a[2, 3] = a[4, 5] = 1.0
        a[3, 0], a[3, 4] = omega**2 / lam, omega**2 * e / lam
        a[5, 4], a[5, 0] = -omega**2 * k2 / kappa, -omega**2 * e / kappa
        y = expm(a)
        return np.linalg.det(y[np.ix_([2, 3, 5], [2, 3, 5])])

    grid = np.linspace(0.05, 4.0, 800)
    values = np.array([determinant(w) for w in grid])
    roots = [brentq(determinant, grid[i], grid[i + 1], xtol=1e-14)
             for i in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))]
    return np.array(roots[:count])


def test_offset_coupling_nonrotating_exact():
    """Flap–torsion coupling of a cg offset e = 0.2 k_m (k_m = 0.1; flap 0.36, 2.27/rev,
    torsion 0.70, 2.11/rev): the five lowest flap/torsion roots against the exact solution,
    to the mesh's 5·10⁻⁷."""
    lam, kappa, mu, e = 0.0105, 0.002, 0.1, 0.02
    k2 = mu**2
    blade = rb.BeamBlade(r=[0.0, 1.0], mass=1.0, flap_stiffness=lam, lag_stiffness=1e3,
                         torsion_stiffness=kappa, mass_radius_flap=0.0, mass_radius_lag=mu,
                         tension_radius=0.0, twist=0.0, cg_offset=e)
    result = rb.vibration(blade, rotor_speed=0.0, elements=60, count=6)
    exact = _offset_exact(lam, kappa, k2, e, 5)
    uncoupled = np.sort(np.concatenate([BETA**2 * math.sqrt(lam),
                                        GAMMA * math.sqrt(kappa) / mu]))[:5]
    assert np.max(np.abs(exact / uncoupled - 1)) > 1e-3  # the coupling matters
    np.testing.assert_allclose(result.frequency[:5], exact, rtol=5e-7)


def test_offset_centrifugal_terms_by_hand():
    """The offset's quadratic terms at one section, Ω = 1 about ẑ (no precone), pitch θ:
    from ½ m|Ω×(r + e e₂)|² and ½ m|ṙ + e ω×e₂|² with e₂ = (−v'c − w's, c, s) + O(ε²),
    the potential gets m e [x φ (w' cos θ − v' sin θ) + v φ sin θ] and the kinetic energy
    m e φ̇ (ẇ cos θ − v̇ sin θ): the oracle's Hessian has exactly these entries."""
    theta, e, x = 0.3, 0.013, np.array([0.4, 0.8])
    props = {"mass": np.array([1.2, 0.9]), "cg_offset": np.full(2, e),
             "mass_radius_flap": np.zeros(2), "mass_radius_lag": np.full(2, 0.03),
             "twist": np.zeros(2)}
    with_offset = rb._kinetic(x, props, theta, 1.0, 0.0, "twist").h
    props["cg_offset"] = np.zeros(2)
    without = rb._kinetic(x, props, theta, 1.0, 0.0, "twist").h
    diff = with_offset - without
    me = props["mass"] * e
    c, s = math.cos(theta), math.sin(theta)
    np.testing.assert_allclose(-diff[:, rb._WP, rb._PH], me * x * c, rtol=1e-12)
    np.testing.assert_allclose(-diff[:, rb._VP, rb._PH], -me * x * s, rtol=1e-12)
    np.testing.assert_allclose(-diff[:, rb._V, rb._PH], me * s, rtol=1e-12)
    np.testing.assert_allclose(diff[:, rb._WD, rb._PHD], me * c, rtol=1e-12)
    np.testing.assert_allclose(diff[:, rb._VD, rb._PHD], -me * s, rtol=1e-12)


def test_mesh_convergence_is_fourth_order():
    """Hermite-cubic and quadratic elements: frequency errors fall as h⁴ (the differences
    between 20, 40 and 80 elements shrink 16-fold, ±40 %, on modes 3–6 of the tapered blade
    with its slope break; modes 1–2 are converged to the rounding level, 3·10⁻⁸, at 40
    elements (in double precision the eigenvalues carry an error ∝ eps·λ_max ∝ h⁻⁴, so
    refining beyond about 100 elements makes them worse, not better)."""
    blade = _tapered_blade()
    f = [rb.vibration(blade, theta=0.2, elements=n, count=6).frequency for n in (20, 40, 80)]
    ratio = (f[0] - f[1]) / (f[1] - f[2])
    assert np.all((ratio[2:] > 16 / 1.4) & (ratio[2:] < 16 * 1.4)), ratio
    assert np.max(np.abs(f[1] - f[2])[:2] / f[2][:2]) < 3e-8
    assert np.max(np.abs(f[1] - f[2]) / f[2]) < 1e-6


# ------------------------------------------------------------------ part 2: the package



def _undeformed_roots(eqs, theta: float) -> np.ndarray:
    """Frequencies of ``eqs`` linearized about q = 0, λ = 0 at pitch θ [per rev], ascending."""
    roots = np.linalg.eigvals(state_matrix(*eqs.linearize(np.zeros(eqs.size), theta, 0.0)))
    return np.sort(roots.imag[roots.imag > 0])

def _package_roots(blade: Blade, theta: float, modes: int) -> np.ndarray:
    """Frequencies of the package's linearization about q = 0 in vacuo, ascending."""
    eqs = BladeEquations(blade, Options(modes=modes))
    return _undeformed_roots(eqs, theta)


@pytest.mark.parametrize("theta, precone, coupling, ratio", [
    (0.0, 0.0, 1.0, 0.0), (0.3, 0.05, 1.0, 0.3), (0.5, 0.1, 0.5, 0.3)])
def test_package_uniform_blade(theta, precone, coupling, ratio):
    """The uniform blade (Λ1 = 0.0105, Λ2 = 0.1, κ = 0.003): nine lowest roots of the
    package about the undeformed state, in vacuo. The package's Galerkin error falls like
    N⁻⁴ (measured: 3·10⁻⁵, 4·10⁻⁶, 1.2·10⁻⁶, 5·10⁻⁷ on flap 1 for N = 8, 12, 16, 20), so
    with N = 20 it is bounded by twice the change from N = 16 (exact for an error ∝ N⁻ᵖ,
    p ≥ 2.3); the oracle's own error is bounded by the change from 20 to 40 elements (16
    times it)."""
    blade = Blade(lambda_flap=0.0105, lambda_lag=0.1, kappa=0.003, lock_number=0.0,
                  precone=precone, coupling=coupling, gyration_ratio=ratio)
    oracle_blade = rb.uniform_blade(0.0105, 0.1, 0.003, gyration_ratio=ratio, precone=precone)
    fine = rb.vibration(oracle_blade, theta=theta, coupling=coupling, elements=40, count=9)
    coarse = rb.vibration(oracle_blade, theta=theta, coupling=coupling, elements=20, count=9)
    assert list(fine.label) == list(coarse.label)
    n16, n20 = _package_roots(blade, theta, 16)[:9], _package_roots(blade, theta, 20)[:9]
    tolerance = 2 * np.abs(n16 - n20) + np.abs(coarse.frequency - fine.frequency) + 1e-9
    assert np.all(np.abs(n20 - fine.frequency) <= tolerance), (n20 - fine.frequency, tolerance)
    assert np.max(np.abs(n20 - fine.frequency)[:6] / fine.frequency[:6]) < 1e-6


def test_package_public_frequencies_and_si_example():
    """``hingeless.frequencies`` (the equilibrium at θ = 0 in vacuo is the undeformed blade)
    of the seed's blade written in SI units (examples/seed-eq15-si.toml), against the oracle
    run on the SI section table with Ω in rad/s (frequencies in rad/s, divided by Ω)."""
    import tomllib

    path = EXAMPLES / "seed-eq15-si.toml"
    data = tomllib.loads(path.read_text())
    oracle = rb.vibration(rb.sections_blade({k: np.array(v, float)
                                             for k, v in data["sections"].items()}),
                          rotor_speed=data["rotor"]["rotor_speed"], elements=60, count=8)
    roots = hingeless.frequencies(str(path), 0.0, vacuum=True, modes=20)
    package = np.sort([r.frequency for r in roots])[:8]
    # tolerance: the N = 20 truncation measured above (< 10⁻⁶ relative on these modes)
    np.testing.assert_allclose(package, oracle.frequency, rtol=1e-6)


def test_campbell_against_the_oracle_at_half_speed():
    """``hingeless.campbell`` of examples/seed-eq15-si.toml at s = 0.5 (in vacuo, N = 20),
    per rev of the nominal 40 rad/s, against the oracle turning at 20 rad/s (its roots per
    rev of 20 rad/s, times 0.5): the speed scaling Λ/s² against a rotor that really turns
    slower, to the N = 20 truncation (10⁻⁶ relative)."""
    import tomllib

    path = EXAMPLES / "seed-eq15-si.toml"
    data = tomllib.loads(path.read_text())
    blade = rb.sections_blade({k: np.array(v, float) for k, v in data["sections"].items()})
    oracle = rb.vibration(blade, rotor_speed=0.5 * data["rotor"]["rotor_speed"], elements=60,
                          count=8)
    diagram = hingeless.campbell(str(path), [0.5], modes=20)
    np.testing.assert_allclose(np.sort(diagram.frequency[0])[:8], 0.5 * oracle.frequency,
                               rtol=1e-6)


# --------------------------------------------------- part 3: the nonuniform package blade

NONUNIFORM = EXAMPLES / "hingeless-soft-inplane.toml"


def _nonuniform_case():
    """The example case; skips while the package refuses it (twist or offsets)."""
    if not NONUNIFORM.exists():
        pytest.skip("no nonuniform example blade")
    try:
        return hingeless.load_case(str(NONUNIFORM))
    except ParameterError as exc:
        if "not supported yet" in str(exc):
            pytest.skip(f"the package refuses nonuniform blades: {exc}")
        raise


def _read_table(path: Path) -> dict:
    import csv

    rows = [row for row in csv.reader(path.open()) if row and not row[0].startswith("#")]
    return {name: np.array([float(row[k]) for row in rows[1:]])
            for k, name in enumerate(rows[0])}


def _variant(tmp_path: Path, drop=(), stations=None, offset=None) -> tuple[Path, dict]:
    """The example blade's case file and table, without the columns ``drop``, if
    ``stations`` is given with only those rows of the table, and if ``offset`` is given
    with that cg offset [m] (the mass radii rebuilt as the example's: k_m2² = (0.24 c)² + e²,
    k_m² = k_m1² + k_m2², k_A² = 1.5 k_m²)."""
    import tomllib

    data = tomllib.loads(NONUNIFORM.read_text())
    table = _read_table(NONUNIFORM.parent / data["sections"])
    for name in drop:
        table.pop(name)
    if stations is not None:
        table = {name: values[list(stations)] for name, values in table.items()}
    if offset is not None:
        table["cg_offset"] = np.full(len(table["r"]), float(offset))
        table["mass_radius_lag"] = np.sqrt((0.24 * table["chord"]) ** 2 + offset**2)
        table["mass_radius"] = np.hypot(table["mass_radius_flap"], table["mass_radius_lag"])
        table["tension_radius"] = math.sqrt(1.5) * table["mass_radius"]
    csv_path = tmp_path / "sections.csv"
    names = list(table)
    lines = [",".join(names)] + [",".join(repr(float(table[n][k])) for n in names)
                                 for k in range(len(table["r"]))]
    csv_path.write_text("\n".join(lines) + "\n")
    text = NONUNIFORM.read_text().replace(f'sections = "{data["sections"]}"',
                                          f'sections = "{csv_path.name}"')
    case_path = tmp_path / "case.toml"
    case_path.write_text(text)
    return case_path, {"table": table, "rotor": data["rotor"]}


def _package_case_roots(case, theta: float, modes: int) -> np.ndarray:
    eqs = hingeless.build_equations(case, vacuum=True, modes=modes)
    return _undeformed_roots(eqs, theta)


def _package_and_oracle(case_path: Path, data: dict, theta: float, modes, count: int = 8):
    """The package's roots for each N of ``modes`` and the oracle's (Richardson from 20 and
    40 elements, and its error estimate against 40 elements), on the SI table at Ω in rad/s."""
    try:
        case = hingeless.load_case(str(case_path))
    except ParameterError as exc:
        if "not supported yet" in str(exc):
            pytest.skip(f"the package refuses: {exc}")
        raise
    rotor = data["rotor"]
    blade = rb.sections_blade(data["table"], precone=rotor.get("precone", 0.0))
    speed = rotor["rotor_speed"]
    # The example sets rotary_inertia = true: the oracle then keeps the whole rotational
    # energy (rotary="full"), else what the package keeps by default.
    rotary = "full" if case.options.rotary_inertia else "twist"
    fine = rb.vibration(blade, theta=theta, rotor_speed=speed, elements=40, count=count,
                        rotary=rotary)
    oracle = rb.extrapolated(blade, theta=theta, rotor_speed=speed, elements=(20, 40),
                             count=count, rotary=rotary)
    package = {n: _package_case_roots(case, theta, n)[:count] for n in modes}
    return package, oracle, np.abs(oracle.frequency - fine.frequency)


@pytest.mark.parametrize("drop", [("twist", "cg_offset"), ("cg_offset",), ()],
                         ids=["taper", "taper+twist", "taper+twist+offset"])
@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_package_linear_taper_root_cutout_precone(tmp_path, theta, drop):
    """The example blade between its root and tip stations only (every property linear
    between them, the 0.1 R root cutout, precone 0.04), without pretwist and offset: eight
    lowest in-vacuo roots about the undeformed state. Smooth properties: the package
    converges monotonically, about as N⁻⁴ (relative errors up to 3.8·10⁻⁵, 7.9·10⁻⁶,
    1.4·10⁻⁶ for N = 10, 14, 20 at θ = 0.3), so its N = 20 error is bounded by twice the
    change from N = 16, plus the oracle's."""
    case_path, data = _variant(tmp_path, drop=drop, stations=(0, -1))
    package, oracle, oracle_error = _package_and_oracle(case_path, data, theta, (16, 20))
    tolerance = 2 * np.abs(package[16] - package[20]) + oracle_error + 1e-9
    difference = package[20] - oracle.frequency
    assert np.all(np.abs(difference) <= tolerance), (difference, tolerance, oracle.label)
    assert np.max(np.abs(difference) / oracle.frequency) < 3e-6


@pytest.mark.parametrize("offset", [0.03, -0.03])
def test_package_large_offset(tmp_path, offset):
    """A cg offset of 0.03 m (7.5 % of the root chord) ahead and aft on the linear variant
    with pretwist, θ = 0.3: the offset moves torsion 1 by 7 %, flap 2 and 3 by 0.4 %, lag 1
    by −6·10⁻⁴ (ahead) and +2.5·10⁻⁴ (aft) (oracle with and without the offset's terms); the
    package agrees as in the test above. The offset makes the torsion mode converge slowly in
    N (about N⁻³: the mode's flap part has a tip shear m e Ω² φ(1) that no cantilever mode
    has), and this comparison is what found two conventions (docs/reference-beam.md): the
    twist inertia between stations (the package now takes the oracle's m(k_m1² + k_m2²)) and
    the tension–torsion with the whole axial force (its offset share under precone, which the
    package keeps since issue 21, theory.md §16.4; with the example's rotary_inertia = true
    the oracle's rotary="full")."""
    case_path, data = _variant(tmp_path, stations=(0, -1), offset=offset)
    package, oracle, oracle_error = _package_and_oracle(case_path, data, 0.3, (16, 20))
    tolerance = 2 * np.abs(package[16] - package[20]) + oracle_error + 1e-9
    difference = package[20] - oracle.frequency
    assert np.all(np.abs(difference) <= tolerance), (difference, tolerance, oracle.label)
    assert np.max(np.abs(difference) / oracle.frequency) < 3e-6


def _check_kinked(package, oracle, oracle_error):
    """The example's table has slope breaks (a root flexure, soft in lag, over 6 % of the
    span): the cantilever basis then converges slowly (the exact mode's third derivative
    jumps at a break). The quadrature is split at the stations (docs/theory.md §16.3), so the
    convergence is monotone. Measured at θ = 0.3 (relative errors, eight lowest roots): lag 1
    2.0·10⁻³, 6.5·10⁻⁴, 2.5·10⁻⁴ at N = 10, 14, 20, the others below 6.1·10⁻⁴ at N = 10 and
    6.2·10⁻⁵ at N = 20 (with one Gauss rule over the span: lag 1 1.8·10⁻³, 7.4·10⁻⁴,
    2.6·10⁻⁴, and not monotone in between). Asserted: the largest error falls from N = 10 to
    14 to 20, at least sixfold over all (measured 7.7–7.8 in the five cases), and every root
    is within 3·10⁻⁴ relative at N = 20 (measured, with the oracle's 10⁻⁵: 2.6·10⁻⁴ at
    θ = 0.3, 2.8·10⁻⁴ at θ = 0)."""
    error = {n: np.abs(package[n] - oracle.frequency) / oracle.frequency for n in (10, 14)}
    error[20] = (np.abs(package[20] - oracle.frequency) + oracle_error) / oracle.frequency
    largest = [float(np.max(error[n])) for n in (10, 14, 20)]
    assert largest[0] > largest[1] > largest[2], (largest, oracle.label)
    assert largest[2] < largest[0] / 6, (largest, oracle.label)
    assert largest[2] < 3e-4, (error[20], oracle.label)


def test_package_example_taper_root_cutout(tmp_path):
    """The example blade's full table (stiff root, breaks at the stations), without pretwist
    and offset, at θ = 0.3."""
    case_path, data = _variant(tmp_path, drop=("twist", "cg_offset"))
    _check_kinked(*_package_and_oracle(case_path, data, 0.3, (10, 14, 20)))


@pytest.mark.parametrize("drop", [("cg_offset",), ()], ids=["twist", "twist+offset"])
@pytest.mark.parametrize("theta", [0.0, 0.3])
def test_package_nonuniform_example_blade(tmp_path, theta, drop):
    """The example blade with its pretwist (and its centre-of-mass offset), once the package
    takes them; as above."""
    case_path, data = _variant(tmp_path, drop=drop)
    _check_kinked(*_package_and_oracle(case_path, data, theta, (10, 14, 20)))
