"""Blades in SI units: reading, nondimensionalization, and refusal of bad tables (issue 8).

Reference: the nondimensionalization of docs/theory.md §1 done by hand here — Λ = EI/(mΩ²R⁴),
γ = 3ρacR/m (I_b = mR³/3), σ = n c/(πR) — on the seed-eq15 blade written at a 5 m scale.
"""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hingeless as h
from hingeless.errors import ParameterError
from hingeless.model.parameters import load_case

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "seed-eq15-si.toml"

R, OMEGA, RHO, BLADES, MASS, CHORD = 5.0, 40.0, 1.225, 4, 9.5, 0.4


def _file(tmp_path, rotor=None, sections=None, top="", name="blade.toml"):
    rotor = {"radius": R, "rotor_speed": OMEGA, "blades": BLADES, "air_density": RHO,
             **(rotor or {})}
    ref = MASS * OMEGA**2 * R**4
    columns = {"r": [0.0, 2.5, R], "mass": [MASS] * 3, "flap_stiffness": [0.01 * ref] * 3,
               "lag_stiffness": [0.2 * ref] * 3, "torsion_stiffness": [0.002 * ref] * 3,
               "chord": [CHORD] * 3, "mass_radius": [0.1] * 3, "mass_radius_flap": [0.06] * 3,
               "mass_radius_lag": [0.08] * 3, "tension_radius": [0.12] * 3}
    columns.update(sections or {})
    text = top + "\n[rotor]\n" + "".join(f"{k} = {v!r}\n" for k, v in rotor.items())
    text += "\n[sections]\n" + "".join(f"{k} = {v!r}\n" for k, v in columns.items()
                                       if v is not None)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_nondimensionalization_by_hand(tmp_path):
    case = load_case(_file(tmp_path, top="lift_slope = 5.7"))
    b = case.blade
    assert b.lambda_flap == pytest.approx(0.01, rel=1e-14)
    assert b.lambda_lag == pytest.approx(0.2, rel=1e-14)
    assert b.kappa == pytest.approx(0.002, rel=1e-14)
    assert b.lock_number == pytest.approx(3 * RHO * 5.7 * CHORD * R / MASS, rel=1e-14)
    assert b.solidity == pytest.approx(BLADES * CHORD / (math.pi * R), rel=1e-14)
    assert b.chord == pytest.approx(CHORD / R, rel=1e-14)
    assert b.gyration_radius == pytest.approx(0.1 / R, rel=1e-14)
    assert b.trapeze_ratio == pytest.approx((0.12 / 0.1) ** 2, rel=1e-14)
    assert b.gyration_ratio == pytest.approx(0.06 / 0.08, rel=1e-14)
    assert case.rotor.rpm == pytest.approx(OMEGA * 60 / (2 * math.pi), rel=1e-14)
    assert case.rotor.reference_stiffness == pytest.approx(MASS * OMEGA**2 * R**4, rel=1e-14)


def test_rpm_equals_rotor_speed(tmp_path):
    by_speed = load_case(_file(tmp_path))
    path = tmp_path / "rpm.toml"
    path.write_text(_file(tmp_path).read_text().replace(
        f"rotor_speed = {OMEGA!r}", f"rpm = {OMEGA * 60 / (2 * math.pi)!r}"))
    by_rpm = load_case(path)
    assert by_rpm.rotor.rotor_speed == pytest.approx(OMEGA, rel=1e-14)
    for field in ("lambda_flap", "lambda_lag", "kappa"):
        assert getattr(by_rpm.blade, field) == pytest.approx(getattr(by_speed.blade, field),
                                                             rel=1e-13)


def test_seed_blade_in_si_units_gives_the_seed_numbers():
    # The seed's own data are consistent only to 2.3e-6: 4 blades of c/R = 0.07854 give
    # σ = 4·0.07854/π = 0.10000023, not 0.1. A dimensional file derives σ = n c/(πR), so it
    # equals seed-eq15 with that σ to rounding, and seed-eq15 itself to the seed's 6 digits.
    si = load_case(EXAMPLE)
    seed = h.builtin_case("seed-eq15").replace(solidity=4 * 0.07854 / math.pi)
    assert si.blade.solidity == pytest.approx(0.1, rel=3e-6)
    for field in ("lambda_flap", "lambda_lag", "kappa", "lock_number", "solidity", "chord",
                  "gyration_radius", "trapeze_ratio", "gyration_ratio", "precone",
                  "lift_slope", "drag_coefficient"):
        assert getattr(si.blade, field) == pytest.approx(getattr(seed.blade, field),
                                                         rel=1e-12, abs=1e-15), field
    a = h.stability_at(si, 0.2)
    b = h.stability_at(seed, 0.2)
    np.testing.assert_allclose(a.eigenvalues, b.eigenvalues, rtol=1e-9)
    np.testing.assert_allclose(a.equilibrium.coordinates, b.equilibrium.coordinates,
                               rtol=1e-9, atol=1e-13)
    assert h.critical_pitch(si, coupling=0.0).theta_crit == pytest.approx(
        h.critical_pitch(seed, coupling=0.0).theta_crit, abs=1e-8)
    exact_seed = h.critical_pitch("seed-eq15", coupling=0.0).theta_crit
    assert h.critical_pitch(si, coupling=0.0).theta_crit == pytest.approx(exact_seed, rel=1e-5)


def test_csv_sections_equal_the_table(tmp_path):
    table = load_case(_file(tmp_path))
    ref = MASS * OMEGA**2 * R**4
    rows = ["r,mass,flap_stiffness,lag_stiffness,torsion_stiffness,chord,mass_radius,"
            "mass_radius_flap,mass_radius_lag,tension_radius"]
    for r in (0.0, 2.5, R):
        rows.append(f"{r},{MASS},{0.01 * ref!r},{0.2 * ref!r},{0.002 * ref!r},{CHORD},0.1,0.06,"
                    "0.08,0.12")
    (tmp_path / "sections.csv").write_text("\n".join(rows) + "\n")
    text = "\n[rotor]\n" + "".join(f"{k} = {v!r}\n" for k, v in (
        ("radius", R), ("rotor_speed", OMEGA), ("blades", BLADES), ("air_density", RHO)))
    path = tmp_path / "csv.toml"
    path.write_text('sections = "sections.csv"\n' + text)
    assert load_case(path).blade == table.blade


BAD = [
    ({"sections": {"r": [0.0, 3.0, 2.0]}}, "r must increase"),
    ({"sections": {"flap_stiffness": [-1.0, -1.0, -1.0]}}, "flap_stiffness at station 1"),
    ({"sections": {"torsion_stiffness": None}}, "missing column 'torsion_stiffness'"),
    ({"sections": {"mass": [0.0, 0.0, 0.0]}}, "mass at station 1 must be > 0 kg/m"),
    ({"sections": {"mass": [9.5, -9.0, 8.5]}}, "mass at station 2 must be > 0 kg/m"),
    ({"sections": {"twist": [0.1, 1.5, 0.0]}}, "twist at station 2 must be within ±1 rad"),
    ({"sections": {"cg_offset": [0.01, 0.09, 0.01]}},
     "at station 2 (r = 2.5 m) |cg_offset| = 0.09 m exceeds"),
    ({"sections": {"mass_radius": [0.2, 0.2, 0.2]}}, "mass_radius = 0.2 m differs from"),
    ({"sections": {"r": [0.0, 2.5, 4.0]}}, "must cover the span"),
    ({"sections": {"sweep_angle": [0, 0, 0]}}, "unknown column 'sweep_angle'"),
    ({"rotor": {"root_cutout": 3.0}}, "root_cutout = 3 m must be at most half the radius"),
    ({"rotor": {"root_cutout": 0.3}, "sections": {"r": [0.5, 2.5, R]}},
     "must cover the span from the root cutout"),
    ({"rotor": {"rpm": 300.0}}, "exactly one of 'rotor_speed'"),
    ({"rotor": {"blades": 2.5}}, "blades must be an integer"),
    ({"rotor": {"radius": -3.0}}, "[rotor] radius must be > 0 m"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m for _, m in BAD])
def test_bad_tables_are_one_line_errors(tmp_path, change, message):
    path = _file(tmp_path, **change)
    with pytest.raises(ParameterError) as info:
        load_case(path)
    assert message in str(info.value)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_derived_key_beside_the_tables_is_refused(tmp_path):
    with pytest.raises(h.errors.CaseFileError, match="'kappa' is derived from"):
        load_case(_file(tmp_path, top="kappa = 0.001"))


def test_cli_bad_table_exit_2_and_reference_in_outputs(tmp_path):
    bad = _file(tmp_path, sections={"mass": [0.0, 0.0, 0.0]})
    run = [sys.executable, "-m", "hingeless", "frequencies", "--case"]
    result = subprocess.run(run + [str(bad)], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "hingeless: error:" in result.stderr
    good = subprocess.run(run + [str(EXAMPLE), "--json", "--set", "modes=2"],
                          capture_output=True, text=True)
    assert good.returncode == 0, good.stderr
    import json
    reference = json.loads(good.stdout)["model"]["reference"]
    assert reference["reference_stiffness"] == pytest.approx(9.0677202477e6, rel=1e-9)
    assert reference["rpm"] == pytest.approx(40 * 60 / (2 * math.pi), rel=1e-12)


# --------------------------------------------------------------------------- issue 18, item 6


def _csv_case(tmp_path, header, rows, encoding="utf-8"):
    (tmp_path / "sections.csv").write_bytes(
        ("\n".join([header] + rows) + "\n").encode(encoding))
    text = "\n[rotor]\n" + "".join(f"{k} = {v!r}\n" for k, v in (
        ("radius", R), ("rotor_speed", OMEGA), ("blades", BLADES), ("air_density", RHO)))
    path = tmp_path / "csv.toml"
    path.write_text('sections = "sections.csv"\n' + text)
    return path


_HEADER = ("r,mass,flap_stiffness,lag_stiffness,torsion_stiffness,chord,mass_radius,"
           "mass_radius_flap,mass_radius_lag,tension_radius")


def _rows(extra=""):
    ref = MASS * OMEGA**2 * R**4
    return [f"{r},{MASS},{0.01 * ref!r},{0.2 * ref!r},{0.002 * ref!r},{CHORD},0.1,0.06,0.08,"
            f"0.12{extra}" for r in (0.0, 2.5, R)]


def test_a_csv_that_is_not_utf8_is_a_one_line_error(tmp_path):
    # A spreadsheet's Latin-1 export: the "é" of a comment row is byte 0xE9. The TOML
    # reader's message is the model ("not UTF-8 text"), the CSV reader gave a traceback.
    path = _csv_case(tmp_path, "# blade relevé\n" + _HEADER, _rows(), encoding="latin-1")
    with pytest.raises(h.errors.CaseFileError) as info:
        load_case(path)
    message = str(info.value)
    assert "sections.csv: not UTF-8 text (bad byte at offset 13)" in message
    assert "\n" not in message
    done = subprocess.run([sys.executable, "-m", "hingeless", "frequencies", "--case",
                           str(path)], capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.startswith("hingeless: error: ") and "not UTF-8" in done.stderr


def test_a_duplicated_csv_column_is_named(tmp_path):
    path = _csv_case(tmp_path, _HEADER + ",mass", _rows(f",{MASS}"))
    with pytest.raises(h.errors.CaseFileError) as info:
        load_case(path)
    assert ("column 'mass' appears twice in the header row (as columns 2 and 11)"
            in str(info.value))
    assert "stations" not in str(info.value)


def test_mass_radii_written_to_six_digits_pass(tmp_path):
    # k_m = 0.0104 m and k_m1 = 0.00624 m, k_m2 = 0.00831987 m (6 digits) give
    # √(k_m1² + k_m2²) = 0.0103999: 1.0e-5 apart, within the tolerance of 1e-4 (the squares
    # are 2e-5 apart, which the earlier 1e-6 on the squares refused).
    sections = {"mass_radius": [0.0104] * 3, "mass_radius_flap": [0.00624] * 3,
                "mass_radius_lag": [0.00831987] * 3}
    case = load_case(_file(tmp_path, sections=sections))
    assert case.blade.gyration_radius == pytest.approx(0.0104 / R, rel=1e-14)
    assert case.blade.gyration_ratio == pytest.approx(0.00624 / 0.00831987, rel=1e-14)
    # 1e-3 apart is still a mistake; the message states the tolerance.
    sections["mass_radius"] = [0.01041] * 3
    with pytest.raises(ParameterError) as info:
        load_case(_file(tmp_path, sections=sections))
    message = str(info.value)
    assert "mass_radius = 0.01041 m differs from √(mass_radius_flap² + mass_radius_lag²)" \
        " = 0.0103999 m by 0.00097 relative, more than the 0.0001 allowed" in message
    assert "leave the mass_radius column out to derive it" in message


def test_mass_radius_left_out_is_derived(tmp_path):
    given = load_case(_file(tmp_path))  # k_m = 0.1 m = √(0.06² + 0.08²)
    derived = load_case(_file(tmp_path, sections={"mass_radius": None}, name="derived.toml"))
    assert derived.blade == given.blade
    assert derived.blade.gyration_radius == pytest.approx(0.1 / R, rel=1e-15)
    # ... also in a nonuniform table, where it sets the reference k_m (its r²-mean)
    taper = {"mass_radius_flap": [0.06, 0.045, 0.03], "mass_radius_lag": [0.08, 0.06, 0.04]}
    with_km = load_case(_file(tmp_path, sections={**taper, "mass_radius": [0.1, 0.075, 0.05]},
                              name="with.toml"))
    without = load_case(_file(tmp_path, sections={**taper, "mass_radius": None},
                              name="without.toml"))
    assert without.blade.gyration_radius == pytest.approx(with_km.blade.gyration_radius,
                                                          rel=1e-15)
    np.testing.assert_allclose(without.blade.sections.mass_radius,
                               with_km.blade.sections.mass_radius, rtol=1e-15)


def test_stiffnesses_in_newton_square_millimetres_warn(tmp_path):
    # Issue 18 item 5: the seed-like table with EI and GJ in N·mm² (× 1e6) passed without a
    # word: Λ1 = 0.01 × 1e6, Λ2 = 0.1 × 1e6, κ = 0.002 × 1e6, flap 1 far above 3/rev.
    from hingeless.analyses.plausibility import plausibility_warnings

    ref = MASS * OMEGA**2 * R**4
    mm = {"flap_stiffness": [0.01 * ref * 1e6] * 3, "lag_stiffness": [0.1 * ref * 1e6] * 3,
          "torsion_stiffness": [0.002 * ref * 1e6] * 3}
    case = load_case(_file(tmp_path, sections=mm))
    assert case.blade.lambda_flap == pytest.approx(1e4, rel=1e-12)
    warnings = plausibility_warnings(case)
    assert len(warnings) == 4
    for warning, column in zip(warnings, ("flap_stiffness", "lag_stiffness",
                                          "torsion_stiffness")):
        assert warning.endswith(f"is {column} in N·mm² instead of N·m² (a factor 1e6)?")
    assert warnings[0].startswith("lambda_flap (Λ1) = 10000 is 2e5 times the largest")
    assert warnings[3].startswith("the first rotating flap frequency is ")
    assert "are the stiffnesses in N·mm² instead of N·m²" in warnings[3]
    # the mass in g/m (× 1000) makes γ 1000 times too small (and every Λ too)
    grams = load_case(_file(tmp_path, sections={"mass": [MASS * 1e3] * 3}, name="g.toml"))
    assert any(w.startswith("lock_number (γ) = ") and w.endswith(
        "is the mass per length in g/m instead of kg/m (a factor 1000)?")
        for w in plausibility_warnings(grams))
    # the real-scale examples and the file as written are plausible
    assert plausibility_warnings(load_case(_file(tmp_path, name="plain.toml"))) == []
    for example in sorted((ROOT / "examples").glob("*.toml")):
        if "[support]" in example.read_text():  # a rotor case (tests/test_cli_rotor.py)
            continue
        assert plausibility_warnings(load_case(example)) == [], example
