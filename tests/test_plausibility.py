"""Plausibility warnings by the blade's class (helicopter or wind turbine, from the tip speed).

References: the unit factors themselves (N·mm² = 1e-6 N·m², g = 1e-3 kg, 1 rpm = 2π/60
rad/s) and the closed forms of the groups, Λ = EI/(m Ω² R⁴), γ = 3 ρ a c R/m, tip speed Ω R:
every number quoted in a warning below is computed by hand from the file's data. The real
blades are the NREL 5-MW blade (NREL/TP-500-38060, the example converted from pyBModes' deck)
and pyBModes' reference wind turbines (a test extra).
"""

from __future__ import annotations

import csv
import json
import math
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hingeless.analyses.plausibility import (REAL_TIP_SPEEDS, WIND_TURBINE_TIP_SPEED,
                                             blade_class, plausibility_warnings)
from hingeless.interfaces.cli import app
from hingeless.model.parameters import load_case

ROOT = Path(__file__).resolve().parents[1]
SEED_SI = ROOT / "examples" / "seed-eq15-si.toml"  # Λ1 0.0105, Λ2 0.1, κ 0.001, γ 5, 200 m/s
NREL = ROOT / "examples" / "nrel5mw" / "nrel5mw-blade.toml"  # R 63 m, 12.1 rpm
STIFFNESSES = ("flap_stiffness", "lag_stiffness", "torsion_stiffness")
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)  # 9.549


def _scaled(text, scales):
    """The case file's ``text`` with each column of its inline table named in ``scales``
    multiplied by its factor."""
    for column, factor in scales.items():
        text, count = re.subn(rf"^({column}\s*=\s*)\[([^\]]*)\]",
                              lambda m: m.group(1) + "[" + ", ".join(
                                  repr(float(v) * factor) for v in m.group(2).split(",")
                                  if v.strip()) + "]", text, flags=re.M)
        assert count == 1, column
    return text


def _seed_si(tmp_path, columns=(), factor=1.0, speed_line=None, name="seed.toml"):
    """examples/seed-eq15-si.toml with ``columns`` of its inline table × ``factor`` and its
    ``rotor_speed`` line replaced by ``speed_line``."""
    text = _scaled(SEED_SI.read_text(encoding="utf-8"), dict.fromkeys(columns, factor))
    if speed_line is not None:
        text, count = re.subn(r"^rotor_speed = .*$", speed_line, text, flags=re.M)
        assert count == 1
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_case(path)


def _nrel(tmp_path, columns=(), factor=1.0, speed_line=None, name="nrel"):
    """The NREL 5-MW example with ``columns`` of its CSV table × ``factor`` and its ``rpm``
    line replaced by ``speed_line``."""
    source = NREL.parent
    with open(source / "nrel5mw-blade-sections.csv", newline="", encoding="utf-8") as file:
        rows = list(csv.DictReader(file))
    for row in rows:
        for column in columns:
            row[column] = repr(float(row[column]) * factor)
    with open(tmp_path / f"{name}.csv", "w", newline="", encoding="utf-8") as file:
        writer = csv.DictWriter(file, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    text = NREL.read_text(encoding="utf-8").replace('"nrel5mw-blade-sections.csv"',
                                                    f'"{name}.csv"')
    if speed_line is not None:
        text, count = re.subn(r"^rpm = .*$", speed_line, text, flags=re.M)
        assert count == 1
    (tmp_path / f"{name}.toml").write_text(text, encoding="utf-8")
    return load_case(tmp_path / f"{name}.toml")


def test_the_nrel_blade_is_a_wind_turbine_blade_without_warnings(tmp_path):
    # The closing notes' misfire: "κ 657 times the largest of real blades" and "flap > 3/rev"
    # on a 63 m blade at 12.1 rpm (tip speed 79.8 m/s), both physical for a wind turbine.
    case = load_case(NREL)
    assert case.rotor.speed * case.rotor.radius == pytest.approx(12.1 * 63.0 / RPM_PER_RAD_S,
                                                                 rel=1e-12)
    assert blade_class(case) == "wind turbine"
    assert plausibility_warnings(case) == []
    # ... nor at its cut-in rotor speed, 6.9 rpm (NREL/TP-500-38060, Table 1-1: 45.5 m/s)
    assert plausibility_warnings(_nrel(tmp_path, speed_line="rpm = 6.9")) == []
    # and the command line prints nothing on stderr, its JSON has no "warnings"
    result = CliRunner().invoke(app, ["frequencies", "--case", str(NREL), "--set", "modes=6",
                                      "--json"])
    assert result.exit_code == 0 and result.stderr == ""
    assert "warnings" not in json.loads(result.stdout)


def test_every_reference_wind_turbine_blade_is_plausible(tmp_path):
    # pyBModes' reference turbines at their decks' speeds: tip speeds 34–97 m/s.
    pytest.importorskip("pybmodes")
    from importlib.resources import files

    from hingeless.model.bmodes import convert_bmodes

    decks = sorted(Path(str(files("pybmodes").joinpath(
        "_examples/sample_inputs/reference_turbines"))).glob("*/*_blade.bmi"))
    assert len(decks) >= 6
    for deck in decks:
        case_file, _ = convert_bmodes(deck, tmp_path / f"{deck.stem}.toml")
        case = load_case(case_file)
        assert blade_class(case) == "wind turbine", deck.name
        assert plausibility_warnings(case) == [], deck.name


def test_a_helicopter_table_in_newton_square_millimetres_warns_as_before(tmp_path):
    # Every stiffness × 1e6: Λ1 = 0.0105e6, Λ2 = 0.1e6, κ = 0.001e6 against the helicopter
    # ranges (0.005–0.05, 0.02–1, 0.001–0.05): 2.1e5, 1e5 and 2e4 times the largest; flap 1
    # ≈ √(β₁⁴ Λ1) = 1.8751² √10500 = 360.3/rev. The tip speed, 40 rad/s × 5 m = 200 m/s,
    # makes it a helicopter blade whatever the stiffness unit.
    case = _seed_si(tmp_path, STIFFNESSES, 1e6)
    assert blade_class(case) == "helicopter"
    assert 1.8751040687**2 * math.sqrt(10500) == pytest.approx(360.3, abs=0.05)
    assert plausibility_warnings(case) == [
        "lambda_flap (Λ1) = 10500 is 2.1e5 times the largest of real blades (0.005–0.05): "
        "is flap_stiffness in N·mm² instead of N·m² (a factor 1e6)?",
        "lambda_lag (Λ2) = 100000 is 1e5 times the largest of real blades (0.02–1): is "
        "lag_stiffness in N·mm² instead of N·m² (a factor 1e6)?",
        "kappa (κ) = 1000 is 2e4 times the largest of real blades (0.001–0.05): is "
        "torsion_stiffness in N·mm² instead of N·m² (a factor 1e6)?",
        "the first rotating flap frequency is 360.3/rev, above the 3/rev of any real "
        "hingeless blade (they have 1.0–1.3/rev): are the stiffnesses in N·mm² instead of "
        "N·m² (a factor 1e6, 1000 in the frequency)?",
    ]


def test_a_helicopter_table_in_grams_per_metre_warns_as_before(tmp_path):
    # The mass × 1000: Λ1 = 1.05e-5 (0.005/1.05e-5 = 476), Λ2 = 1e-4 (1/200), κ = 1e-6
    # (1/1000), γ = 5e-3 (3/0.005 = 600); the tip speed is still 200 m/s.
    case = _seed_si(tmp_path, ("mass",), 1e3)
    assert blade_class(case) == "helicopter"
    mistake = "or the mass per length in g/m instead of kg/m?"
    assert plausibility_warnings(case) == [
        "lambda_flap (Λ1) = 1.05e-05 is 1/476 of the smallest of real blades (0.005–0.05): "
        f"is flap_stiffness in kN·m² instead of N·m² (a factor 1000), {mistake}",
        "lambda_lag (Λ2) = 0.0001 is 1/200 of the smallest of real blades (0.02–1): is "
        f"lag_stiffness in kN·m² instead of N·m² (a factor 1000), {mistake}",
        "kappa (κ) = 1e-06 is 1/1000 of the smallest of real blades (0.001–0.05): is "
        f"torsion_stiffness in kN·m² instead of N·m² (a factor 1000), {mistake}",
        "lock_number (γ) = 0.005 is 1/600 of the smallest of real blades (3–15): is the mass "
        "per length in g/m instead of kg/m (a factor 1000)?",
    ]


def test_a_wind_turbine_table_in_the_wrong_units_still_warns(tmp_path):
    # The NREL blade's flap and lag stiffness × 1e6 (its torsion placeholder GJ = 100 EI_lag
    # × 1e6 is refused outright: κ > 1e6): Λ1 = 0.0878309e6 against the wind turbines'
    # 0.08–0.6, flap 1 ≈ √(β₁⁴ Λ1) ≈ 1.8751² √87831 ≈ 1042/rev at least.
    stiff = plausibility_warnings(_nrel(tmp_path, STIFFNESSES[:2], 1e6, name="mm"))
    assert [w.split(" = ")[0] for w in stiff] == [
        "lambda_flap (Λ1)", "lambda_lag (Λ2)", "the first rotating flap frequency is 3497/rev, "
        "above the 20/rev of any real wind-turbine blade (they have 3.7–9.6/rev at 3–12 rpm): "
        "are the stiffnesses in N·mm² instead of N·m² (a factor 1e6, 1000 in the frequency), "
        "or rpm in rad/s instead of rev/min (a factor 9.55, as much in the frequency)?"]
    assert stiff[0].startswith("lambda_flap (Λ1) = 87830.9 is 1.5e5 times the largest of "
                               "real wind-turbine blades (0.08–0.6): is flap_stiffness in "
                               "N·mm² instead of N·m²")
    assert float(stiff[2].split(" is ")[1].split("/rev")[0]) > 1.8751**2 * math.sqrt(87831)
    # the mass in g/m: Λ1 = 8.78e-5, 1/911 of the smallest (0.08), and Λ2 3.28e-4 (1/609)
    grams = plausibility_warnings(_nrel(tmp_path, ("mass",), 1e3, name="g"))
    assert len(grams) == 2
    assert grams[0].startswith("lambda_flap (Λ1) = 8.78309e-05 is 1/911 of the smallest of "
                               "real wind-turbine blades (0.08–0.6)")
    assert grams[1].startswith("lambda_lag (Λ2) = 0.000328313 is 1/609 of the smallest")
    assert all(w.endswith("or the mass per length in g/m instead of kg/m?") for w in grams)


@pytest.mark.parametrize("blade", ["helicopter", "wind turbine"])
def test_a_rotor_speed_in_the_wrong_unit_warns(tmp_path, blade):
    # rotor_speed given the rpm (× 9.55) or rpm given the rad/s (÷ 9.55): the tip speed,
    # Ω R, leaves the 25–300 m/s of real rotors (200 m/s → 1910 or 20.9; 79.8 → 762 or 8.36).
    if blade == "helicopter":
        fast = _seed_si(tmp_path, speed_line=f"rotor_speed = {40.0 * RPM_PER_RAD_S!r}",
                        name="fast.toml")
        slow = _seed_si(tmp_path, speed_line="rpm = 40.0", name="slow.toml")
        tips = (40.0 * RPM_PER_RAD_S * 5.0, 40.0 / RPM_PER_RAD_S * 5.0)
    else:
        fast = _nrel(tmp_path, speed_line="rotor_speed = 12.1", name="fast")
        slow = _nrel(tmp_path, speed_line=f"rpm = {12.1 / RPM_PER_RAD_S!r}", name="slow")
        tips = (12.1 * 63.0, 12.1 / RPM_PER_RAD_S**2 * 63.0)
    assert tips[0] > REAL_TIP_SPEEDS[1] and tips[1] < REAL_TIP_SPEEDS[0]
    fast_warnings, slow_warnings = plausibility_warnings(fast), plausibility_warnings(slow)
    assert fast_warnings[0] == (
        f"the tip speed Ω R = {tips[0]:.4g} m/s is above the 300 m/s of any real rotor "
        "(helicopters 190–240 m/s, wind turbines 34–97 m/s): is rotor_speed in rpm instead "
        "of rad/s (a factor 9.55)?")
    assert slow_warnings[0] == (
        f"the tip speed Ω R = {tips[1]:.4g} m/s is below the 25 m/s of any real rotor at its "
        "operating speed (helicopters 190–240 m/s, wind turbines 34–97 m/s): is rpm in rad/s "
        "instead of rev/min (a factor 9.55)?")
    assert len(fast_warnings) == 1  # the groups ÷ 91 stay within 100 of the ranges


def test_the_class_follows_the_tip_speed_and_a_slow_model_rotor_is_plausible(tmp_path):
    # The helicopter's groups (Λ1 = 0.0105, Λ2 = 0.1, κ = 0.001, γ = 5) at a Froude-scaled
    # model rotor's tip speed (R = 0.81 m at 720 rpm: 61 m/s) are judged as a wind turbine's,
    # and are within 100 of its ranges: no warning. The mass scale m ∝ R² keeps γ and the
    # stiffness EI = Λ m Ω² R⁴ keeps every Λ.
    text = SEED_SI.read_text(encoding="utf-8")
    radius, speed = 0.81, 720.0 / RPM_PER_RAD_S
    scale_mass = (radius / 5.0) ** 2
    scale_stiffness = scale_mass * (speed / 40.0) ** 2 * (radius / 5.0) ** 4
    lengths = ("chord", "mass_radius", "mass_radius_flap", "mass_radius_lag", "tension_radius")
    scales = {"mass": scale_mass, "r": radius / 5.0, **{c: radius / 5.0 for c in lengths},
              **{c: scale_stiffness for c in STIFFNESSES}}
    text = _scaled(text, scales)
    text = re.sub(r"^radius = .*$", f"radius = {radius!r}", text, flags=re.M)
    text = re.sub(r"^rotor_speed = .*$", f"rotor_speed = {speed!r}", text, flags=re.M)
    (tmp_path / "model.toml").write_text(text, encoding="utf-8")
    model, full = load_case(tmp_path / "model.toml"), load_case(SEED_SI)
    for group in ("lambda_flap", "lambda_lag", "kappa", "lock_number"):
        assert getattr(model.blade, group) == pytest.approx(getattr(full.blade, group),
                                                            rel=1e-6), group
    assert model.rotor.speed * model.rotor.radius < WIND_TURBINE_TIP_SPEED
    assert blade_class(model) == "wind turbine" and blade_class(full) == "helicopter"
    assert plausibility_warnings(model) == []
    # the boundary: the seed's blade just below 150 m/s is judged as a wind turbine's
    below = _seed_si(tmp_path, speed_line="rotor_speed = 29.9", name="below.toml")
    assert blade_class(below) == "wind turbine"
    assert blade_class(_seed_si(tmp_path, speed_line="rotor_speed = 30.0",
                                name="at.toml")) == "helicopter"


def test_a_nondimensional_case_is_judged_as_a_helicopter_blade():
    # No tip speed: the helicopter ranges, as before (the NREL blade's κ = 32.8 would warn).
    case = load_case("seed-eq15")
    assert case.rotor is None and blade_class(case) == "helicopter"
    assert plausibility_warnings(case) == []
    stiff = case.replace(kappa=32.8)
    assert plausibility_warnings(stiff)[0].startswith(
        "kappa (κ) = 32.8 is 656 times the largest of real blades (0.001–0.05)")


def test_a_blade_at_rest_has_no_per_rev_warnings(tmp_path):
    # At rest the groups are those of the speed of the units (Λ1 = 1), not of a rotor speed.
    case = _nrel(tmp_path, speed_line="rpm = 0", name="rest")
    assert case.rotor.at_rest
    assert plausibility_warnings(case) == []
