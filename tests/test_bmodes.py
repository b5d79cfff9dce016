"""BModes decks read into hingeless cases (issue 23 item 3): ``hingeless convert bmodes``.

References: decks of the tests' own making (tests/bmodes_decks.py) written from
examples/hingeless-nonuniform.toml's blade, which must convert back into the same case; and
pyBModes (an independent finite-element code; a test extra) on the same decks and on the
NREL 5-MW blade deck it ships, in vacuo, turning and at rest, which must agree with
hingeless to the convergence of both (hingeless at N = 20, docs/theory.md §16.3; pyBModes
refined to 401 nodes, whose own change from 201 nodes is up to 2e-4).
"""

from __future__ import annotations

import math
import re
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hingeless as h
from bmodes_decks import deck_rows, write_deck
from hingeless.errors import CaseFileError, ParameterError
from hingeless.interfaces.cli import app
from hingeless.analyses.at_rest import frequencies_at_rest
from hingeless.model.bmodes import CONVENTIONS, convert_bmodes, read_bmodes
from hingeless.model.parameters import load_case

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "hingeless-nonuniform.toml"
runner = CliRunner()


def _example():
    data = tomllib.loads(EXAMPLE.read_text())
    return data["rotor"], data["sections"]


def _own_deck(folder, name="own", rpm=None, **main):
    rotor, sections = _example()
    speed = rotor["rotor_speed"] * 60.0 / (2.0 * math.pi) if rpm is None else rpm
    return write_deck(folder, sections, radius=rotor["radius"], rpm=speed,
                      hub=rotor["root_cutout"], name=name, **main)


def _in_vacuo_example(folder) -> Path:
    """The example's blade as a case file of what a deck carries: in vacuo, no chord, no
    tension radius, mass_radius derived."""
    rotor, sections = _example()
    keep = {k: v for k, v in sections.items()
            if k not in ("chord", "tension_radius", "mass_radius")}
    text = "[rotor]\n" + "".join(f"{k} = {v!r}\n" for k, v in {
        **rotor, "air_density": 0.0}.items())
    text += "\n[sections]\n" + "".join(f"{k} = {v!r}\n" for k, v in keep.items())
    path = folder / "expected.toml"
    path.write_text(text)
    return path


def test_a_deck_of_the_example_blade_converts_back_into_the_same_case(tmp_path):
    case_file, csv_file = convert_bmodes(_own_deck(tmp_path), tmp_path / "own.toml")
    assert csv_file == tmp_path / "own-sections.csv"
    got, expected = load_case(case_file), load_case(_in_vacuo_example(tmp_path))
    assert got.rotor.rotor_speed == pytest.approx(expected.rotor.rotor_speed, rel=1e-14)
    assert got.rotor.mass == pytest.approx(expected.rotor.mass, rel=1e-14)
    for field in ("lambda_flap", "lambda_lag", "kappa", "precone", "lock_number",
                  "gyration_radius", "trapeze_ratio", "gyration_ratio", "root_cutout",
                  "chord", "solidity"):
        assert getattr(got.blade, field) == pytest.approx(getattr(expected.blade, field),
                                                          rel=1e-12, abs=1e-15), field
    a, b = got.blade.sections.to_dict(), expected.blade.sections.to_dict()
    assert a.keys() == b.keys()
    for column in a:
        np.testing.assert_allclose(a[column], b[column], rtol=1e-12, atol=1e-15,
                                   err_msg=column)
    assert got.blade.trapeze_ratio == 0.0 and got.blade.lock_number == 0.0
    # the conventions are stated in the case file itself
    text = case_file.read_text()
    assert all(line in text for line in CONVENTIONS)


def test_a_converted_uniform_deck_is_the_scalar_blade(tmp_path):
    columns = {"r": [0.0, 10.0], "mass": [100.0] * 2, "flap_stiffness": [1e8] * 2,
               "lag_stiffness": [1e9] * 2, "torsion_stiffness": [1e7] * 2,
               "mass_radius_flap": [0.05] * 2, "mass_radius_lag": [0.2] * 2}
    deck = write_deck(tmp_path, columns, radius=10.0, rpm=60.0)
    case = load_case(convert_bmodes(deck, tmp_path / "u.toml")[0])
    assert case.blade.sections is None
    omega = 2.0 * math.pi
    assert case.blade.lambda_flap == pytest.approx(1e8 / (100.0 * omega**2 * 1e4), rel=1e-14)
    assert case.blade.gyration_ratio == pytest.approx(0.25, rel=1e-14)


def test_multipliers_and_rpm_mult_are_applied(tmp_path):
    plain = read_bmodes(_own_deck(tmp_path, name="plain"))
    scaled = read_bmodes(_own_deck(tmp_path, name="scaled", rpm_mult=2.0, mass_mult=1.5))
    assert scaled.rpm == 2.0 * plain.rpm
    assert scaled.columns["mass_den"] == [1.5 * v for v in plain.columns["mass_den"]]


@pytest.mark.parametrize("rpm", [-5.0, math.nan, math.inf])
def test_a_speed_given_that_is_not_one_is_named_as_given(tmp_path, rpm):
    # rpm= is the caller's, not the deck's rot_rpm * rpm_mult; nothing is written.
    deck = _own_deck(tmp_path)
    with pytest.raises(ParameterError) as error:
        convert_bmodes(deck, tmp_path / "case.toml", rpm=rpm)
    assert str(error.value) == (f"rpm must be a finite number >= 0 [rev/min] (0: the blade "
                                f"at rest), got {rpm:g}")
    assert not (tmp_path / "case.toml").exists()


def _pybmodes_frequencies(deck: Path, nodes: int = 401) -> np.ndarray:
    models = pytest.importorskip("pybmodes.models")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # its notes on steps in the table
        blade = models.RotatingBlade(str(deck)).refine_mesh(nodes)
        return np.asarray(blade.run(n_modes=8).frequencies)


def _hingeless_hz(case, modes=20):
    """Frequencies [Hz] at rest and at the nominal speed, ascending (Campbell s = 0, 1)."""
    result = h.campbell(case.replace(modes=modes), [0.0, 1.0])
    return np.sort(result.frequency_hz[0]), np.sort(result.frequency_hz[1])


def test_own_deck_against_pybmodes_turning_and_at_rest(tmp_path):
    # Flap 1, lag 1, flap 2, torsion 1, flap 3, lag 2 of the example blade (pretwist, a root
    # cutout, c.g. offsets): measured agreement 5e-6 to 2.8e-4 turning, 2e-5 to 9e-5 at rest.
    case = load_case(convert_bmodes(_own_deck(tmp_path), tmp_path / "own.toml")[0])
    rest, turning = _hingeless_hz(case)
    np.testing.assert_allclose(turning[:6], _pybmodes_frequencies(_own_deck(tmp_path))[:6],
                               rtol=5e-4)
    at_rest = _pybmodes_frequencies(_own_deck(tmp_path, name="rest", rpm=0.0))
    np.testing.assert_allclose(rest[:6], at_rest[:6], rtol=2e-4)


def test_tension_centre_offset_against_pybmodes(tmp_path):
    """A deck of the example blade with tc_offst = ±0.02 m and axial_stff = 1e9 N: hingeless
    takes tension_offset = −tc_offst and the edgewise stiffness about the tension centre,
    edge_stff − axial_stff tc_offst² (its parallel-axis share, 15 % of lag 1 here), which is
    what pyBModes' extensible beam gives once its axial coupling is condensed out. pyBModes
    has no tension acting at the offset (docs/theory.md §16.8: the terms odd in the offset),
    so the mean of the ± decks is compared: to 5e-4, the agreement without the offset."""
    def deck(tc):
        def change(rows):
            for row in rows:
                row[9], row[12] = 1e9, tc
        return _rows(tmp_path / f"tc{tc}", change)

    (tmp_path / "tc0.02").mkdir()
    (tmp_path / "tc-0.02").mkdir()
    case = load_case(convert_bmodes(deck(0.02), tmp_path / "tc0.02" / "c.toml")[0])
    assert case.blade.sections.tension_offset[0] == pytest.approx(-0.02 / 5.0, rel=1e-12)
    mirrored = load_case(convert_bmodes(deck(-0.02), tmp_path / "tc-0.02" / "c.toml")[0])
    turning = 0.5 * (_hingeless_hz(case)[1][:6] + _hingeless_hz(mirrored)[1][:6])
    theirs = _pybmodes_frequencies(deck(0.02))[:6]
    np.testing.assert_allclose(turning, theirs, rtol=5e-4)
    plain = load_case(convert_bmodes(_own_deck(tmp_path), tmp_path / "own.toml")[0])
    assert _hingeless_hz(plain)[1][1] > 1.1 * turning[1]  # lag 1 drops by 15 %


def _shipped(*parts) -> Path:
    pybmodes = pytest.importorskip("pybmodes")
    path = Path(pybmodes.__file__).parent.joinpath("_examples", "sample_inputs", *parts)
    if not path.exists():
        pytest.skip(f"pybmodes {pybmodes.__version__} does not ship {path.name}")
    return path


NREL5MW = ("reference_turbines", "01_nrel5mw_land", "01_nrel5mw_land_blade.bmi")


def test_nrel_5mw_deck_against_pybmodes(tmp_path):
    # The published blade as pyBModes ships it: 49 stations, R = 63 m, hub 1.5 m, 12.1 rpm,
    # GJ up to 1.8e12 N m². pyBModes does not use the precone (-2.5 deg), so it is set to
    # 0 here. Measured (flap 1, lag 1, flap 2, lag 2): 8e-5, 3e-4, 1.2e-4, 2.5e-4 turning;
    # 9e-5, 3e-4, 1.5e-4, 2.5e-4 at rest.
    deck = _shipped(*NREL5MW)
    case = load_case(convert_bmodes(deck, tmp_path / "nrel5mw.toml")[0]).replace(precone=0.0)
    rest, turning = _hingeless_hz(case)
    np.testing.assert_allclose(turning[:4], _pybmodes_frequencies(deck)[:4], rtol=5e-4)
    still = tmp_path / "rest.bmi"
    still.write_text(deck.read_text(encoding="latin-1").replace(
        "12.1       rot_rpm", "0.0       rot_rpm"), encoding="latin-1")
    (tmp_path / deck.name.replace(".bmi", "_sec_props.dat")).write_bytes(
        deck.with_name(deck.name.replace(".bmi", "_sec_props.dat")).read_bytes())
    np.testing.assert_allclose(rest[:4], _pybmodes_frequencies(still)[:4], rtol=5e-4)


def test_uniform_sample_deck_at_rest_is_the_closed_form(tmp_path):
    # pyBModes' uniform cantilever (EI/(m L⁴) = 1 s⁻², no rotation): f_k = (β_k L)²/(2π) Hz,
    # β₁L = 1.8751040687, β₂L = 4.6940911330 (Euler-Bernoulli). The deck is at rest, so it
    # is converted at --rpm 10 and solved at the Campbell diagram's speed ratio 0; and
    # converted as it is (rpm = 0), the case at rest gives the same in Hz.
    deck = _shipped("01_uniform_blade", "uniform_blade.bmi")
    at_rest = load_case(convert_bmodes(deck, tmp_path / "rest.toml")[0])
    assert at_rest.rotor.at_rest and at_rest.rotor.rpm == 0.0
    still = [root.frequency_hz for root in frequencies_at_rest(at_rest.replace(modes=6)).roots]
    case = load_case(convert_bmodes(deck, tmp_path / "u.toml", rpm=10.0)[0])
    rest, _ = _hingeless_hz(case, modes=6)
    scale = math.sqrt(1e8 / (100.0 * 31.623**4))  # EI/(m L⁴) of the deck, 1 to 5 digits
    flap = [b * b * scale / (2 * math.pi) for b in (1.8751040687, 4.6940911330)]
    assert rest[0] == pytest.approx(flap[0], rel=1e-9)
    assert rest[2] == pytest.approx(flap[1], rel=1e-6)
    np.testing.assert_allclose(still, rest, rtol=1e-12)


# ----------------------------------------------------------------------------- bad decks


def _rows(tmp_path, change):
    rotor, sections = _example()
    rows = deck_rows(sections, rotor["radius"], rotor["root_cutout"])
    change(rows)
    return _own_deck(tmp_path, rows=rows)


BAD = [
    (dict(beam_type=2), "beam_type = 2: only a blade"),
    (dict(hub_conn=2), "hub_conn = 2: only a cantilevered root"),
    (dict(tip_mass=50.0), "tip_mass = 50: hingeless has no concentrated tip mass"),
    (dict(rows=lambda rows: rows[2].__setitem__(12, 0.3)),
     "edge_stff - axial_stff tc_offst^2 at station 3 is"),
    (dict(rows=lambda rows: rows[1].__setitem__(11, -0.02)),
     "sc_offst at station 2 is -0.02 m"),
    (dict(rows=lambda rows: rows[3].__setitem__(2, 1.0)),
     "tw_iner at station 4 is 1 deg"),
    (dict(rows=lambda rows: rows[4].__setitem__(0, 0.9)),
     "sec_loc must run from 0 (the hub) to 1 (the tip)"),
    (dict(rows=lambda rows: rows[1].__setitem__(3, 0.0)),
     "mass_den at station 2 must be > 0 kg/m"),
    (dict(rows=lambda rows: rows[1].__setitem__(6, -1.0)),
     "flap_stiffness at station 2 must be > 0"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m for _, m in BAD])
def test_bad_decks_are_one_line_errors_exit_2(tmp_path, change, message):
    change = dict(change)
    rows = change.pop("rows", None)
    deck = _rows(tmp_path, rows) if rows else _own_deck(tmp_path, **change)
    result = runner.invoke(app, ["convert", "bmodes", str(deck), "--out",
                                 str(tmp_path / "out.toml")])
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: "), result.stderr
    assert message in lines[0], lines[0]
    assert not (tmp_path / "out.toml").exists()  # nothing left behind


def test_malformed_decks_name_the_file_and_line(tmp_path):
    deck = _own_deck(tmp_path)
    text = deck.read_text(encoding="latin-1")
    deck.write_text(text.replace("t         TabDelim", ""), encoding="latin-1")
    with pytest.raises(CaseFileError, match=r"own\.bmi: line \d+: expected 'tabdelim'"):
        read_bmodes(deck)
    deck.write_text(text.replace("5.0      radius:", "five      radius:"), encoding="latin-1")
    with pytest.raises(CaseFileError, match="radius must be a number, got 'five'"):
        read_bmodes(deck)
    deck.write_text(text)
    sections = tmp_path / "own_sec_props.dat"
    lines = sections.read_text().splitlines()
    sections.write_text("\n".join(lines[:-1]) + "\n")
    with pytest.raises(CaseFileError, match="n_secs = 5 but 4 stations follow"):
        read_bmodes(deck)
    sections.write_text("\n".join(lines).replace("flp_stff", "flap_EI") + "\n")
    with pytest.raises(CaseFileError, match="column 7 is 'flap_ei', expected 'flp_stff'"):
        read_bmodes(deck)
    with pytest.raises(CaseFileError, match="cannot read BModes file"):
        read_bmodes(tmp_path / "missing.bmi")


def test_cli_convert_writes_loads_and_states_the_conventions(tmp_path):
    out = tmp_path / "case.toml"
    result = runner.invoke(app, ["convert", "bmodes", str(_own_deck(tmp_path)), "--out",
                                 str(out), "--blades", "4"])
    assert result.exit_code == 0, result.stderr
    assert f"wrote {out} and {tmp_path / 'case-sections.csv'} (5 stations" in result.stdout
    assert all(line in result.stdout for line in CONVENTIONS)
    assert load_case(out).rotor.blades == 4
    result = runner.invoke(app, ["convert", "bmodes", str(_own_deck(tmp_path)), "--out",
                                 str(tmp_path / "case.txt")])
    assert result.exit_code == 2 and "must end in .toml" in result.stderr


# ------------------------------------------------------------------ the bmodes = case key


def _same_blade(got, expected):
    for field in ("lambda_flap", "lambda_lag", "kappa", "precone", "gyration_radius",
                  "trapeze_ratio", "root_cutout"):
        assert getattr(got.blade, field) == pytest.approx(getattr(expected.blade, field),
                                                          rel=1e-14, abs=1e-15), field
    a, b = got.blade.sections.to_dict(), expected.blade.sections.to_dict()
    assert a.keys() == b.keys()
    for column in a:
        np.testing.assert_allclose(a[column], b[column], rtol=1e-14, err_msg=column)


def test_a_case_naming_the_deck_is_the_converted_case(tmp_path):
    # docs/real-blades.md's case file, beside a copy of the NREL 5-MW deck.
    deck = _shipped(*NREL5MW)
    for source in (deck, deck.with_name(deck.name.replace(".bmi", "_sec_props.dat"))):
        (tmp_path / source.name).write_bytes(source.read_bytes())
    text = ('name = "NREL 5-MW blade, no precone"\nbmodes = "01_nrel5mw_land_blade.bmi"\n\n'
            "[rotor]\nprecone = 0.0   # pyBModes does not use the deck's -2.5 deg\n")
    (tmp_path / "named.toml").write_text(text)
    named = load_case(tmp_path / "named.toml")
    converted = load_case(convert_bmodes(deck, tmp_path / "c.toml")[0]).replace(precone=0.0)
    assert named.name == "NREL 5-MW blade, no precone" and named.options.modes == "auto"
    assert named.rotor.rpm == pytest.approx(12.1, rel=1e-14) and named.rotor.blades == 3
    _same_blade(named, converted)
    # [rotor] changes what the deck leaves open: the speed (0: at rest) and the blades.
    (tmp_path / "rest.toml").write_text('bmodes = "01_nrel5mw_land_blade.bmi"\n[rotor]\n'
                                        "rpm = 0\nblades = 2\n")
    rest = load_case(tmp_path / "rest.toml")
    assert rest.rotor.at_rest and rest.rotor.blades == 2 and rest.blade.lambda_flap == 1.0


def test_the_bmodes_key_of_the_example_deck_against_its_table(tmp_path):
    deck = _own_deck(tmp_path)
    (tmp_path / "key.toml").write_text(f'bmodes = "{deck.name}"\nmodes = 12\n')
    case = load_case(tmp_path / "key.toml")
    assert case.options.modes == 12
    _same_blade(case, load_case(_in_vacuo_example(tmp_path)))


KEY_ERRORS = [
    ('bmodes = "missing.bmi"\n', CaseFileError,
     "key.toml: bmodes = 'missing.bmi': cannot read BModes file"),
    ('bmodes = 3\n', CaseFileError, "bmodes must be the name of a BModes main file"),
    ('bmodes = "own.bmi"\nsections = "x.csv"\n', CaseFileError, "give the blade once"),
    ('bmodes = "own.bmi"\n[rotor]\nradius = 4.0\n', CaseFileError,
     "[rotor] 'radius' is fixed by the BModes deck 'own.bmi'"),
    ('bmodes = "bad.bmi"\n', ParameterError,
     "key.toml: bmodes = 'bad.bmi': .*sc_offst at station 3 is 0.01 m"),
]


@pytest.mark.parametrize("text, error, message", KEY_ERRORS, ids=[m for *_, m in KEY_ERRORS])
def test_bmodes_key_errors_are_one_line(tmp_path, text, error, message):
    _own_deck(tmp_path)
    rotor, sections = _example()
    rows = deck_rows(sections, rotor["radius"], rotor["root_cutout"])
    rows[2][11] = 0.01  # a shear centre off the reference axis: refused
    _own_deck(tmp_path, name="bad", rows=rows)
    (tmp_path / "key.toml").write_text(text)
    with pytest.raises(error, match=message if ".*" in message else re.escape(message)):
        load_case(tmp_path / "key.toml")
    result = runner.invoke(app, ["frequencies", "--case", str(tmp_path / "key.toml")])
    assert result.exit_code == 2 and len(result.stderr.strip().splitlines()) == 1
