"""Structural damping (issue 8, item 3): modal viscous damping ratios by direction.

Reference: docs/theory.md §9.1. C_s = M₀ Φ diag(2 ζ_k ω_k) Φᵀ M₀ of the in-vacuo modes at
θ = 0 (ΦᵀM₀Φ = I) is proportional damping for that blade, so in vacuo at θ = 0 (no precone:
the equilibrium is q = 0 and there is no gyroscopic coupling) every root's damping ratio is
exactly its direction's ζ, and its undamped frequency is ω_k.
"""

import json
from pathlib import Path

import numpy as np
import pytest

import hingeless as h
from hingeless.model.equations import BladeEquations
from hingeless.errors import ParameterError
from hingeless.analyses.lockstep import stack_equations
from hingeless.model.parameters import Blade, Options, apply_settings, builtin_case, load_case

from roots import match

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "seed-eq15-si.toml"
RATIOS = dict(damping_lag=0.01, damping_flap=0.02, damping_torsion=0.03)
RIGID = dict(flap_frequency=1.15, lag_frequency=0.7)


def _equations(model="elastic", **settings):
    extra = RIGID if model == "rigid" else {}
    return BladeEquations(Blade(**{**extra, **settings}), Options(model=model, modes=4))


def _matrices(eqs, q, theta, inflow):
    lin = eqs.linearization(np.asarray(q, dtype=float), theta, inflow)
    return lin.mass[0], lin.damping[0], lin.stiffness[0]


@pytest.mark.parametrize("model", ["elastic", "rigid"])
def test_in_vacuo_roots_have_the_ratio_of_their_direction(model):
    eqs = _equations(model, lock_number=0.0, **RATIOS)
    mass, damping, stiffness = _matrices(eqs, np.zeros(eqs.size), 0.0, 0.0)
    values, _, _ = h.stability.eigen_analysis(mass, damping, stiffness, eqs.structural_mass,
                                              eqs.directions)
    assert values.size == eqs.size  # every mode underdamped: one root per pair
    modulus = np.abs(values)
    ratio = -values.real / modulus
    order = match(modulus, eqs.modal_frequencies)  # each root paired with its mode
    expected = np.array([RATIOS[f"damping_{d}"] for d in eqs.modal_directions])
    np.testing.assert_allclose(modulus[order], eqs.modal_frequencies, rtol=1e-10)
    np.testing.assert_allclose(ratio[order], expected, atol=1e-10)
    assert set(eqs.modal_directions) == ({"lag", "flap"} if model == "rigid"
                                         else {"lag", "flap", "torsion"})


@pytest.mark.parametrize("model", ["elastic", "rigid"])
def test_only_the_damping_matrix_changes(model):
    # precone and pitch: a deformed state with gyroscopic and aerodynamic damping
    plain = _equations(model, precone=0.05)
    damped = _equations(model, precone=0.05, **RATIOS)
    assert plain.structural_damping is None
    rng = np.random.default_rng(1)
    q = 1e-2 * rng.standard_normal(plain.size)
    m0, c0, k0 = _matrices(plain, q, 0.2, 0.04)
    m1, c1, k1 = _matrices(damped, q, 0.2, 0.04)
    np.testing.assert_array_equal(m1, m0)
    np.testing.assert_array_equal(k1, k0)
    np.testing.assert_allclose(c1, c0 + damped.structural_damping, rtol=0, atol=1e-15)
    c_s = damped.structural_damping
    np.testing.assert_allclose(c_s, c_s.T, atol=1e-13)  # symmetric, positive definite
    assert np.linalg.eigvalsh(c_s).min() > 0


@pytest.mark.parametrize("model", ["elastic", "rigid"])
def test_residual_rate_derivative_is_the_linearization_damping(model):
    eqs = _equations(model, precone=0.05, **RATIOS)
    rng = np.random.default_rng(2)
    q = 1e-2 * rng.standard_normal(eqs.size)
    theta, inflow, step = 0.2, 0.04, 1e-6
    _, damping, _ = _matrices(eqs, q, theta, inflow)
    numeric = np.empty_like(damping)
    for j in range(eqs.size):
        d = np.zeros(eqs.size)
        d[j] = step
        numeric[:, j] = (eqs.residual(q, d, theta=theta, inflow=inflow)
                         - eqs.residual(q, -d, theta=theta, inflow=inflow)) / (2 * step)
    # central difference: the error is O(step²) times the residual's third q̇-derivative
    np.testing.assert_allclose(numeric, damping, rtol=0, atol=1e-7 * np.abs(damping).max())
    # the time integration's force (jets, with q̇ as a value) carries C_s q̇ too
    qd = 1e-2 * rng.standard_normal(eqs.size)
    _, force = eqs.mass_and_force(q, qd, theta=theta, inflow=inflow)
    np.testing.assert_allclose(force, eqs.residual(q, qd, theta=theta, inflow=inflow),
                               rtol=1e-12, atol=1e-14)


def test_stacked_equations_carry_each_points_damping():
    cases = [_equations(precone=0.05, damping_lag=z) for z in (0.01, 0.05)]
    stacked = stack_equations(cases)
    rng = np.random.default_rng(3)
    q = 1e-2 * rng.standard_normal((2, cases[0].size))
    lin = stacked.linearization(q, [0.1, 0.2], [0.03, 0.04])
    for p, eqs in enumerate(cases):
        _, damping, _ = _matrices(eqs, q[p], [0.1, 0.2][p], [0.03, 0.04][p])
        np.testing.assert_allclose(lin.damping[p], damping, rtol=1e-13, atol=1e-15)


def test_si_damping_table_equals_set(tmp_path):
    path = tmp_path / "damped.toml"
    path.write_text(EXAMPLE.read_text() + "\n[damping]\nlag = 0.01\nflap = 0.002\n")
    from_file = load_case(path)
    from_set = apply_settings(load_case(EXAMPLE), ["damping_lag=0.01", "damping_flap=0.002"])
    assert from_file.blade == from_set.blade
    assert from_file.blade.damping_torsion == 0.0
    a = h.stability_at(from_file, 0.1)
    b = h.stability_at(from_set, 0.1)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)


@pytest.mark.parametrize("table, message", [
    ("[damping]\nlead = 0.01\n", "[damping] has unknown key 'lead'"),
    ("[damping]\nlag = 1.0\n", "damping_lag must be a finite number >= 0 and < 1, got 1.0"),
    ("[damping]\ntorsion = -0.1\n", "damping_torsion must be a finite number >= 0 and < 1"),
    ("damping = 0.01\n", "'damping' must be a table [damping]"),
])
def test_bad_damping_table_is_a_one_line_error(tmp_path, table, message):
    path = tmp_path / "bad.toml"
    text = EXAMPLE.read_text()
    path.write_text(table + text if not table.startswith("[") else text + "\n" + table)
    with pytest.raises(ParameterError) as info:
        load_case(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("setting", ["damping_lag=1", "damping_flap=-0.01",
                                     "damping_torsion=nan", "damping_lag=true"])
def test_bad_ratio_is_a_one_line_error(setting):
    with pytest.raises(ParameterError) as info:
        apply_settings(builtin_case("seed-eq15"), [setting])
    text = str(info.value)
    assert text.startswith(setting.split("=")[0] + " must be a finite number >= 0 and < 1")
    assert "\n" not in text


def test_nondimensional_case_file_and_default(tmp_path):
    assert Blade().damping_lag == Blade().damping_flap == Blade().damping_torsion == 0.0
    path = tmp_path / "nd.toml"
    path.write_text('base = "seed-eq15"\ndamping_lag = 0.01\n')
    case = load_case(path)
    assert case.blade.damping_lag == 0.01
    assert load_case_roundtrip(case, tmp_path).blade == case.blade


def load_case_roundtrip(case, tmp_path):
    path = tmp_path / "again.toml"
    path.write_text(case.to_toml())
    return load_case(path)


def test_lag_decay_rate_in_air_increases_by_zeta_omega():
    """seed-eq15 at θ = 0: the lag-1 decay rate grows by ζ_lag ω_lag1.

    First-order perturbation: an added damping C_s raises a root's decay rate by
    φᴴC_sφ / (2 φᴴMφ) for its mode φ, which is ζ ω exactly for the in-vacuo mode. At θ = 0
    the equilibrium is barely deformed (profile drag only) and the aerodynamic lag damping
    is small (decay rate ~0.001 per rev), so the air mode is the vacuum mode to a few
    parts in 10⁴ and the error is second order in that difference: 1e-3 relative is ample
    (measured: ~2e-8). At higher pitch flap-lag coupling mixes the lag mode with flap,
    which has no lag damping: the increase is smaller there (about half at θ = 0.2).
    """
    base = builtin_case("seed-eq15")
    damped = base.replace(damping_lag=0.01)
    eqs = h.build_equations(damped)
    omega_lag = eqs.modal_frequencies[list(eqs.modal_directions).index("lag")]
    r0 = next(r for r in h.stability_at(base, 0.0).roots if r.name == "lag 1")
    r1 = next(r for r in h.stability_at(damped, 0.0).roots if r.name == "lag 1")
    assert r1.decay_rate - r0.decay_rate == pytest.approx(0.01 * omega_lag, rel=1e-3)
    assert r1.frequency == pytest.approx(r0.frequency, rel=1e-3)


def test_cli_states_the_damping_and_rejects_bad_ratios():
    from typer.testing import CliRunner

    from hingeless.interfaces.cli import app

    runner = CliRunner()
    done = runner.invoke(app, ["stability", "--set", "modes=2", "--set", "damping_lag=0.01"])
    assert done.exit_code == 0
    assert "ζ_lag=0.01" in done.stdout.splitlines()[0]
    plain = runner.invoke(app, ["stability", "--set", "modes=2"])
    assert "ζ_" not in plain.stdout
    data = json.loads(runner.invoke(app, ["equilibrium", "--set", "modes=2", "--set",
                                          "damping_torsion=0.02", "--json"]).stdout)
    assert data["model"]["structural_damping"] == {"lag": 0.0, "flap": 0.0, "torsion": 0.02}
    bad = runner.invoke(app, ["stability", "--set", "damping_lag=2"])
    assert bad.exit_code == 2 and bad.stdout == ""
    assert bad.stderr.strip() == ("hingeless: error: damping_lag must be a finite number "
                                  ">= 0 and < 1, got 2")


def test_sweep_over_a_damping_ratio_matches_single_cases():
    ds = h.sweep("seed-eq15", {"damping_lag": [0.0, 0.02]}, theta=[0.0, 0.1], modes=2,
                 workers=1)
    k = list(ds["name"].values).index("lag 1")
    for i, zeta in enumerate((0.0, 0.02)):
        path = h.stability_sweep(h.resolve_case("seed-eq15", modes=2, damping_lag=zeta),
                                 [0.0, 0.1])
        expected = [next(r.real for r in st.roots if r.name == "lag 1") for st in path]
        np.testing.assert_allclose(ds["real"].values[i, :, k], expected, rtol=1e-9)


@pytest.mark.parametrize("lift_slope", [2 * np.pi, 5.7])
def test_rigid_blade_in_air_adds_the_in_vacuo_structural_damping(lift_slope):
    """Rigid blade, Greenberg, θ = 0, no drag, β_pc = 0, with ζ_β = 0.02, ζ_ζ = 0.01.

    In vacuo the rigid blade's modes at θ = 0 are β and ζ alone, with M₀ = I_b = 1/3 and
    ω_β, ω_ζ, so C_s = diag(2ζ_βω_β, 2ζ_ζω_ζ)/3 (theory.md §9.1: mass-normalized shapes
    √3). In air the flap equation (theory.md §12, Greenberg terms) gains it:
    (1/3 + (γ/6)(2π/a)b/6)s² + (γ/24 − (γ/6)(2π/a)b²/8 + 2ζ_βω_β/3)s + ω_β²/3 − γb/18 = 0,
    and the lag root stays decoupled and aerodynamically undamped at θ = 0:
    s = −ζ_ζω_ζ ± iω_ζ√(1 − ζ_ζ²). Both to 1e-12. The damping is the vacuum modes': built
    from the modes in air (M₀, K₀ with the apparent mass and the spin lift) it would be
    2ζ_βω′M₀′, 0.44 % less, which moves the flap root by 9e-5 (a = 2π)."""
    gamma, chord, flap, lag = 5.0, 0.07854, 1.15, 0.7
    zeta_flap, zeta_lag = 0.02, 0.01
    blade = Blade(drag_coefficient=0.0, lift_slope=lift_slope, flap_frequency=flap,
                  lag_frequency=lag, damping_flap=zeta_flap, damping_lag=zeta_lag)
    eqs = BladeEquations(blade, Options(model="rigid", aero="greenberg"))
    state = h.equilibrium_at(h.Case(blade=blade, options=eqs.options), 0.0)
    assert np.max(np.abs(state.coordinates)) == 0.0 and state.inflow == 0.0
    values = h.analyses.stability.analyze(eqs, state).eigenvalues
    b = chord / 2
    potential = gamma / 6 * 2 * np.pi / lift_slope
    flap_roots = np.roots([1 / 3 + potential * b / 6,
                           gamma / 24 - potential * b**2 / 8 + 2 * zeta_flap * flap / 3,
                           flap**2 / 3 - gamma * b / 18])
    expected = [flap_roots[flap_roots.imag > 0][0],
                complex(-zeta_lag * lag, lag * np.sqrt(1 - zeta_lag**2))]
    for target in expected:
        assert values[np.argmin(np.abs(values - target))] == pytest.approx(target, rel=1e-12)
