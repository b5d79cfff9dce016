"""Real section tables as they come (issue 23 item 1): either order of the principal mass
radii, bounds relative to the blade's own scales, ``--set rpm`` for a case in SI units,
``chord`` optional in vacuo and ``tension_radius`` optional (k_A = 0, as BModes).

References: the propeller coefficient p = (k_m2² − k_m1²)/k_m² of the scalar blade,
(1 − r²)/(1 + r²) with r = k_m1/k_m2 (docs/theory.md §2), against the same blade as a table
of principal radii (§16.1), which forms p at the nodes without any order; and the
nondimensionalization Λ = EI/(m Ω² R⁴) of docs/theory.md §1 at the new speed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from hingeless.errors import ParameterError
from hingeless.interfaces.cli import app
from hingeless.model.dimensional import DEFAULT_TENSION_RADIUS
from hingeless.model.parameters import Blade, Case, apply_settings, at_rotor_speed, load_case

runner = CliRunner()
R, OMEGA, MASS = 5.0, 40.0, 9.5


def _file(tmp_path, rotor=None, sections=None, name="blade.toml", drop=()):
    rotor = {"radius": R, "rotor_speed": OMEGA, "blades": 4, "air_density": 1.225,
             "root_cutout": 0.5, **(rotor or {})}
    ref = MASS * OMEGA**2 * R**4
    columns = {"r": [0.5, 2.5, R], "mass": [MASS, 9.0, 8.5],
               "flap_stiffness": [0.012 * ref, 0.01 * ref, 0.009 * ref],
               "lag_stiffness": [0.2 * ref] * 3, "torsion_stiffness": [0.002 * ref] * 3,
               "chord": [0.4] * 3, "mass_radius_flap": [0.09, 0.06, 0.05],
               "mass_radius_lag": [0.08] * 3, "tension_radius": [0.12] * 3}
    columns.update(sections or {})
    for key in drop:
        columns.pop(key)
    text = "[rotor]\n" + "".join(f"{k} = {v!r}\n" for k, v in rotor.items() if v is not None)
    text += "\n[sections]\n" + "".join(f"{k} = {v!r}\n" for k, v in columns.items())
    path = tmp_path / name
    path.write_text(text)
    return path


def test_flap_mass_radius_above_the_lag_one_loads(tmp_path):
    # station 1 has k_m1 = 0.09 m > k_m2 = 0.08 m (a near-circular root section)
    case = load_case(_file(tmp_path))
    table = case.blade.sections
    assert table.mass_radius_flap[0] > table.mass_radius_lag[0]
    assert table.mass_radius[0] == pytest.approx(math.hypot(0.09, 0.08) / (
        case.blade.gyration_radius * R), rel=1e-12)
    uniform = load_case(_file(tmp_path, name="u.toml", rotor={"root_cutout": None},
                              sections={"r": [0.0, 2.5, R], "mass": [MASS] * 3,
                                        "flap_stiffness": [1e5] * 3,
                                        "mass_radius_flap": [0.09] * 3}))
    assert uniform.blade.sections is None
    assert uniform.blade.gyration_ratio == pytest.approx(0.09 / 0.08, rel=1e-14)


@pytest.mark.parametrize("ratio", [0.5, 2.0])
def test_either_order_is_the_same_physics_as_a_table(ratio):
    # The scalar blade's propeller coefficient (1 − r²)/(1 + r²) and the table's
    # m(k_m2² − k_m1²) at the nodes are the same number for either order of the radii: the
    # roots at θ = 0.3 (where the propeller moment acts) agree to rounding.
    scalar = Case(blade=Blade(gyration_ratio=ratio, root_cutout=0.05))
    k_lag = 1.0 / math.sqrt(1.0 + ratio * ratio)
    ones = [1.0, 1.0]
    table = {"r": [0.05, 1.0], "mass": ones, "flap_stiffness": ones, "lag_stiffness": ones,
             "torsion_stiffness": ones, "chord": ones, "mass_radius_flap": [ratio * k_lag] * 2,
             "mass_radius_lag": [k_lag] * 2, "tension_radius": ones}
    tabled = Case(blade=Blade(sections=table, root_cutout=0.05))
    a = h.frequencies(scalar.replace(lock_number=0.0), 0.3)
    b = h.frequencies(tabled.replace(lock_number=0.0), 0.3)
    np.testing.assert_allclose([r.imag for r in a], [r.imag for r in b], rtol=1e-10)


def test_bounds_are_relative_to_the_blade(tmp_path):
    # a 63 m blade's GJ of 1.8e12 N m² (NREL 5-MW root) loads; what cannot be physical
    # relative to the blade is refused, naming the file, the column and the station
    big = load_case(_file(
        tmp_path, rotor={"radius": 63.0, "rotor_speed": 1.267, "root_cutout": 1.5},
        sections={"r": [1.5, 30.0, 63.0], "chord": [3.5, 3.0, 1.5],
                  "torsion_stiffness": [1.8e12, 1e10, 1e8],
                  "flap_stiffness": [1.8e10, 1e9, 1e7], "lag_stiffness": [1.8e10, 3e9, 5e7],
                  "mass": [679.0, 300.0, 10.0], "mass_radius_flap": [1.0, 0.3, 0.1],
                  "mass_radius_lag": [1.0, 0.8, 0.3], "tension_radius": [1.0, 0.8, 0.3]}))
    assert big.rotor.radius == 63.0
    for sections, message in [
        ({"tension_radius": [0.12, 0.5, 0.12]}, "at station 2 (r = 2.5 m) tension_radius "
                                                "0.5 m exceeds the chord 0.4 m"),
        ({"chord": [0.4, 6.0, 0.4]}, "chord 6 m must be smaller than the radius 5 m"),
        ({"aero_offset": [0.0, 0.0, -0.5]}, "|aero_offset| = 0.5 m exceeds the chord"),
        ({"torsion_stiffness": [1.0, 0.0, 1.0]}, "torsion_stiffness at station 2 must be > 0"),
    ]:
        with pytest.raises(ParameterError, match="blade.toml: .*" + message.replace(
                "|", r"\|").replace("(", r"\(").replace(")", r"\)")):
            load_case(_file(tmp_path, sections=sections))


def test_set_rpm_re_derives_the_stiffnesses(tmp_path):
    case = load_case(_file(tmp_path))
    at_300 = apply_settings(case, ["rpm=300"])
    written = load_case(_file(tmp_path, name="300.toml", rotor={"rotor_speed": None,
                                                                 "rpm": 300.0}))
    assert at_300.rotor.rpm == pytest.approx(300.0, rel=1e-15)
    assert at_300.rotor == written.rotor
    for field in ("lambda_flap", "lambda_lag", "kappa"):
        assert getattr(at_300.blade, field) == pytest.approx(getattr(written.blade, field),
                                                             rel=1e-14)
    for field in ("lock_number", "chord", "gyration_radius", "trapeze_ratio", "sections"):
        assert getattr(at_300.blade, field) == getattr(written.blade, field)
    by_speed = apply_settings(case, ["rotor_speed=31.41592653589793"])
    assert by_speed.blade.kappa == pytest.approx(at_300.blade.kappa, rel=1e-14)
    assert apply_settings(case, [f"rotor_speed={OMEGA!r}"]).blade == case.blade


def test_set_rpm_errors(tmp_path):
    case = load_case(_file(tmp_path))
    assert apply_settings(case, ["rpm=0"]).rotor.at_rest  # the blade at rest, not an error
    with pytest.raises(ParameterError, match="exactly one of rpm"):
        apply_settings(case, ["rpm=300", "rotor_speed=30"])
    with pytest.raises(ParameterError, match="rpm must be >= 0 rev/min"):
        apply_settings(case, ["rpm=-5"])
    with pytest.raises(ParameterError, match="rpm is a key of a case in SI units"):
        apply_settings(h.builtin_case("seed-eq15"), ["rpm=300"])
    with pytest.raises(ParameterError, match="rpm is a key of a case in SI units"):
        at_rotor_speed(h.builtin_case("seed-eq15"), rpm=300.0)


def test_cli_set_rpm(tmp_path):
    path = _file(tmp_path)
    result = runner.invoke(app, ["frequencies", "--case", str(path), "--vacuum", "--set",
                                 "rpm=300", "--set", "modes=2"])
    assert result.exit_code == 0, result.stderr
    assert "(300 rpm, 1/rev = 5 Hz)" in result.stdout
    result = runner.invoke(app, ["frequencies", "--set", "rpm=300"])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and "rpm is a key of a case in SI" in result.stderr


def test_chord_optional_in_vacuo(tmp_path):
    vacuo = load_case(_file(tmp_path, rotor={"air_density": 0.0}, drop=("chord",),
                            name="vacuo.toml"))
    assert vacuo.blade.lock_number == 0.0
    assert vacuo.blade.chord == Blade().chord and vacuo.blade.solidity == Blade().solidity
    assert vacuo.blade.sections.chord == (1.0, 1.0, 1.0)
    with pytest.raises(ParameterError, match="missing column 'chord' \\(it may be left out "
                                             "only in vacuo"):
        load_case(_file(tmp_path, drop=("chord",)))
    # its c/R is a default no aerodynamic analysis may use: a Lock number > 0 is refused
    assert not vacuo.rotor.has_chord and load_case(_file(tmp_path, name="c.toml")).rotor.has_chord
    with pytest.raises(ParameterError, match="lock_number = 5: .* no chord column"):
        apply_settings(vacuo, ["lock_number=5"])
    result = runner.invoke(app, ["frequencies", "--case", str(tmp_path / "vacuo.toml"),
                                 "--set", "lock_number=5", "--set", "modes=2"])
    assert result.exit_code == 2 and "in vacuo only" in result.stderr


def test_a_uniform_blade_without_lag_radius_but_with_a_flap_one_is_refused(tmp_path):
    with pytest.raises(ParameterError, match="mass_radius_lag = 0 with mass_radius_flap = "
                                             "0.06 m > 0 cannot be a scalar blade's"):
        load_case(_file(tmp_path, rotor={"root_cutout": None},
                        sections={"r": [0.0, 2.5, R], "mass": [MASS] * 3,
                                  "flap_stiffness": [1e5] * 3, "mass_radius_flap": [0.06] * 3,
                                  "mass_radius_lag": [0.0] * 3}))


def test_tension_radius_optional_defaults_to_no_trapeze_term(tmp_path):
    assert DEFAULT_TENSION_RADIUS == 0.0
    case = load_case(_file(tmp_path, drop=("tension_radius",)))
    assert case.blade.trapeze_ratio == 0.0
    uniform = load_case(_file(tmp_path, name="u.toml", drop=("tension_radius",),
                              sections={"r": [0.0, 2.5, R], "mass": [MASS] * 3,
                                        "flap_stiffness": [1e5] * 3,
                                        "mass_radius_flap": [0.06] * 3}))
    assert uniform.blade.sections is None and uniform.blade.trapeze_ratio == 0.0


def test_rpm_zero_in_a_case_file_is_the_blade_at_rest(tmp_path):
    # tests/test_at_rest.py checks its frequencies; here: it loads, at rest, Λ1 = 1.
    for key in ("rpm", "rotor_speed"):
        case = load_case(_file(tmp_path, rotor={"rotor_speed": None, key: 0}))
        assert case.rotor.at_rest and case.rotor.rpm == 0.0
        assert case.blade.lambda_flap == pytest.approx(1.0, rel=1e-14)
