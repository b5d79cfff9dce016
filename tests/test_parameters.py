"""Tests of the input layer: Blade, Options, Case, built-in cases, case files, --set."""

from __future__ import annotations

import dataclasses
import math
import re
from fractions import Fraction

import numpy as np
import pytest

from hingeless.errors import CaseFileError, HingelessError, ParameterError
from hingeless.model.parameters import (
    AERODYNAMIC_MODELS,
    BLADE_FIELDS,
    BLADE_MODELS,
    BUILTIN_CASES,
    INFLOW_MODELS,
    OPTIONS_FIELDS,
    TORSION_MODELS,
    Blade,
    Case,
    Options,
    apply_settings,
    builtin_case,
    load_case,
    load_case_file,
    parse_settings,
)

# Seed note, Table 2 and Eq. 15 (Λ1 = 0.0105 as in Eq. 15; cd0/a = 0.001592 with a = 2π).
SEED_TABLE_2 = {
    "lambda_flap": 0.0105,
    "lambda_lag": 0.1,
    "kappa": 0.001,
    "precone": 0.0,
    "coupling": 1.0,
    "lock_number": 5.0,
    "solidity": 0.1,
    "chord": 0.07854,
    "lift_slope": 2 * math.pi,
    "drag_coefficient": 0.01,
    "gyration_radius": 0.025,
    "trapeze_ratio": 1.5,
    "gyration_ratio": 0.0,
    "flap_frequency": None,
    "lag_frequency": None,
    "damping_flap": 0.0,
    "damping_lag": 0.0,
    "damping_torsion": 0.0,
    "root_cutout": 0.0,
    "sections": None,
}


def assert_one_line(message: str) -> None:
    assert message
    assert "\n" not in message and "\r" not in message


# --------------------------------------------------------------------------- defaults


def test_blade_defaults_are_seed_table_2():
    blade = Blade()
    assert dataclasses.asdict(blade) == SEED_TABLE_2
    assert BLADE_FIELDS == tuple(SEED_TABLE_2)


def test_drag_over_lift_slope_matches_table_2():
    blade = Blade()
    assert blade.drag_coefficient / blade.lift_slope == pytest.approx(0.001592, abs=5e-7)


def test_options_defaults():
    options = Options()
    assert dataclasses.asdict(options) == {
        "modes": 6,
        "aero": "greenberg",
        "inflow": "momentum",
        "torsion": "elastic",
        "model": "elastic",
        "coupling_model": None,
        "inflow_dynamics": "frozen",
        "rotary_inertia": False,
        "basis": "cantilever",
    }
    assert options.resolved_coupling_model == "axes"
    assert Options(model="rigid").resolved_coupling_model == "compliance"
    assert OPTIONS_FIELDS == ("modes", "aero", "inflow", "torsion", "model", "coupling_model",
                             "inflow_dynamics", "rotary_inertia", "basis")


def test_blade_and_options_field_names_are_disjoint():
    assert not set(BLADE_FIELDS) & set(OPTIONS_FIELDS)
    assert "name" not in BLADE_FIELDS + OPTIONS_FIELDS


# --------------------------------------------------------------------------- validation

INVALID_BLADE_VALUES = [
    ("lambda_flap", 0.0),
    ("lambda_flap", -0.01),
    ("lambda_lag", 0),
    ("lambda_lag", -1.0),
    ("kappa", 0.0),
    ("kappa", -0.001),
    ("precone", 0.5000001),
    ("precone", -0.6),
    ("coupling", -0.1),
    ("coupling", 1.01),
    ("lock_number", -1.0),
    ("solidity", 0.0),
    ("solidity", 1.5),
    ("chord", 0.0),
    ("chord", 1.0),
    ("lift_slope", 0.0),
    ("lift_slope", -6.28),
    ("drag_coefficient", -0.001),
    ("gyration_radius", 0.0),
    ("gyration_radius", 1.0),
    ("trapeze_ratio", -0.5),
    ("gyration_ratio", -0.1),
    ("flap_frequency", 0.0),
    ("flap_frequency", -1.1),
    ("lag_frequency", 0.0),
    ("lag_frequency", -0.7),
]

BAD_NUMBERS = [
    float("nan"),
    float("inf"),
    -float("inf"),
    True,
    False,
    "0.1",
    [0.1],
    1 + 2j,
    10**400,
]


@pytest.mark.parametrize(("name", "value"), INVALID_BLADE_VALUES)
def test_blade_rejects_out_of_range(name, value):
    with pytest.raises(ParameterError) as info:
        Blade(**{name: value})
    message = str(info.value)
    assert_one_line(message)
    assert message.startswith(f"{name} must be ")
    assert message.endswith(f"got {value!r}") or message.endswith(f"got {float(value)!r}")


NUMBER_FIELDS = tuple(name for name in BLADE_FIELDS if name != "sections")


@pytest.mark.parametrize("name", NUMBER_FIELDS)
@pytest.mark.parametrize("value", BAD_NUMBERS, ids=repr)
def test_blade_rejects_non_numbers_and_non_finite(name, value):
    with pytest.raises(ParameterError, match=rf"^{name} must be .*finite number") as info:
        Blade(**{name: value})
    assert_one_line(str(info.value))


@pytest.mark.parametrize("name", ["lambda_flap", "precone", "flap_frequency"])
def test_blade_rejects_numpy_bool(name):
    with pytest.raises(ParameterError, match=name):
        Blade(**{name: np.bool_(True)})


def test_error_message_examples():
    with pytest.raises(ParameterError) as info:
        Blade(lambda_flap=-0.01)
    assert str(info.value) == "lambda_flap must be a finite number > 0 and <= 1e+06, got -0.01"
    with pytest.raises(ParameterError) as info:
        Options(aero="foo")
    assert str(info.value) == "aero must be one of 'greenberg', 'quasi-steady', 'steady', got 'foo'"
    with pytest.raises(ParameterError) as info:
        Blade(solidity=2)
    assert str(info.value) == "solidity must be a finite number > 0 and <= 1, got 2"


def test_parameter_error_is_value_error_and_hingeless_error():
    with pytest.raises(ValueError):
        Blade(kappa=-1)
    with pytest.raises(HingelessError):
        Blade(kappa=-1)


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("precone", 0.5),
        ("precone", -0.5),
        ("coupling", 0.0),
        ("coupling", 1.0),
        ("lock_number", 0.0),
        ("solidity", 1.0),
        ("drag_coefficient", 0.0),
        ("trapeze_ratio", 0.0),
        ("gyration_ratio", 1.0),
        ("flap_frequency", 1.15),
        ("lag_frequency", 0.7),
    ],
)
def test_blade_accepts_boundary_values(name, value):
    assert getattr(Blade(**{name: value}), name) == value


@pytest.mark.parametrize("value", [1, np.float64(0.002), np.int32(3), Fraction(1, 4)], ids=repr)
def test_blade_converts_numbers_to_float(value):
    blade = Blade(kappa=value)
    assert type(blade.kappa) is float
    assert blade.kappa == float(value)


def test_blade_accepts_int_for_every_float_field():
    # chord and gyration_radius lie strictly between 0 and 1: no integer is valid there
    ints = {name: 1 for name in NUMBER_FIELDS if name not in ("chord", "gyration_radius")}
    ints["precone"] = 0
    ints["root_cutout"] = 0
    for name in ("damping_flap", "damping_lag", "damping_torsion"):  # 0 <= ζ < 1
        ints[name] = 0
    blade = Blade(**ints)
    for name in NUMBER_FIELDS:
        assert type(getattr(blade, name)) is float, name


@pytest.mark.parametrize("value", [0, 41, -3, 6.0, 6.5, "6", "Auto", True, None, np.float64(6)],
                         ids=repr)
def test_options_rejects_bad_modes(value):
    with pytest.raises(
        ParameterError, match=r"^modes must be an integer >= 1 and <= 40 or 'auto', got "
    ) as info:
        Options(modes=value)
    assert_one_line(str(info.value))


@pytest.mark.parametrize("value", [1, 20, np.int64(8)], ids=repr)
def test_options_accepts_modes(value):
    options = Options(modes=value)
    assert options.modes == int(value) and type(options.modes) is int


@pytest.mark.parametrize(
    ("name", "allowed"),
    [
        ("aero", AERODYNAMIC_MODELS),
        ("inflow", INFLOW_MODELS),
        ("torsion", TORSION_MODELS),
        ("model", BLADE_MODELS),
    ],
)
@pytest.mark.parametrize("bad", ["foo", "Greenberg", "", 1, None], ids=repr)
def test_options_rejects_unknown_names(name, allowed, bad):
    if bad in allowed:
        pytest.skip("value is allowed")
    with pytest.raises(ParameterError) as info:
        Options(**{name: bad})
    message = str(info.value)
    assert_one_line(message)
    listed = ", ".join(repr(a) for a in allowed)
    assert message == f"{name} must be one of {listed}, got {bad!r}"


@pytest.mark.parametrize(
    ("name", "value"),
    [("aero", "quasi-steady"), ("inflow", "seed"), ("torsion", "rigid"), ("model", "rigid")],
)
def test_options_accepts_each_alternative(name, value):
    assert getattr(Options(**{name: value}), name) == value


# --------------------------------------------------------------------------- frozen


def test_blade_is_frozen():
    blade = Blade()
    with pytest.raises(dataclasses.FrozenInstanceError):
        blade.kappa = 0.002  # type: ignore[misc]
    assert blade.kappa == 0.001


def test_options_and_case_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        Options().modes = 3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        Case().name = "other"  # type: ignore[misc]


def test_objects_are_hashable_and_compare_by_value():
    assert Blade(kappa=0.002) == Blade(kappa=0.002)
    assert hash(Case()) == hash(Case())
    assert len({Case(), Case(), Case(name="other")}) == 2


def test_dataclasses_replace_revalidates():
    with pytest.raises(ParameterError, match="^kappa"):
        dataclasses.replace(Blade(), kappa=-1.0)


# --------------------------------------------------------------------------- Case


def test_case_validates_its_parts():
    with pytest.raises(ParameterError, match="^name must be a non-empty string"):
        Case(name="")
    with pytest.raises(ParameterError, match="^name must be a non-empty string, got 3"):
        Case(name=3)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="^blade must be a Blade"):
        Case(blade={"kappa": 1})  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="^options must be an Options"):
        Case(options=None)  # type: ignore[arg-type]


def test_replace_routes_keys_to_blade_and_options():
    case = builtin_case("seed-eq15")
    new = case.replace(kappa=0.0018, precone=0.05, modes=4, aero="quasi-steady", name="x")
    assert new.name == "x"
    assert new.blade == Blade(kappa=0.0018, precone=0.05)
    assert new.options == Options(modes=4, aero="quasi-steady")
    assert case == BUILTIN_CASES["seed-eq15"]  # unchanged
    assert case.replace() == case


def test_replace_keeps_untouched_objects():
    case = Case()
    assert case.replace(kappa=0.002).options is case.options
    assert case.replace(modes=3).blade is case.blade


def test_replace_validates_values():
    with pytest.raises(ParameterError, match=r"^lambda_lag must be a finite number > 0 and <= 1e\+06, got -0.1$"):
        Case().replace(lambda_lag=-0.1)
    with pytest.raises(ParameterError, match="^modes must be"):
        Case().replace(modes=41)


def test_replace_unknown_key_suggests():
    with pytest.raises(ParameterError) as info:
        Case().replace(lamda_flap=0.01)
    assert str(info.value) == "unknown parameter 'lamda_flap'; did you mean 'lambda_flap'?"
    with pytest.raises(ParameterError) as info:
        Case().replace(modse=3)
    assert str(info.value) == "unknown parameter 'modse'; did you mean 'modes'?"


def test_replace_unknown_key_without_suggestion():
    with pytest.raises(ParameterError) as info:
        Case().replace(xyzzy=1)
    message = str(info.value)
    assert_one_line(message)
    assert message.startswith("unknown parameter 'xyzzy'")
    assert "did you mean" not in message
    assert len(message) < 120


def test_to_dict_is_flat_and_complete():
    case = Case(name="c", blade=Blade(kappa=0.002), options=Options(modes=3))
    data = case.to_dict()
    assert list(data) == ["name", *BLADE_FIELDS, *OPTIONS_FIELDS]
    assert data["name"] == "c" and data["kappa"] == 0.002 and data["modes"] == 3
    assert all(not isinstance(v, (dict, list)) for v in data.values())


def test_from_mapping_round_trips_to_dict():
    case = Case(
        name="c", blade=Blade(kappa=0.002, flap_frequency=1.15), options=Options(torsion="rigid")
    )
    assert Case.from_mapping(case.to_dict()) == case


def test_from_mapping_defaults_name_and_base():
    case = Case.from_mapping({"kappa": 0.0058})
    assert case.name == "custom"
    assert case.blade == Blade(kappa=0.0058)
    case = Case.from_mapping({"lambda_lag": 0.024}, name="soft", base="seed-fig2")
    assert case.name == "soft"
    assert case.blade == Blade(kappa=0.0018, precone=0.05, lambda_lag=0.024)
    base = Case(options=Options(modes=2))
    assert Case.from_mapping({}, base=base).options.modes == 2


def test_from_mapping_errors():
    with pytest.raises(ParameterError, match="did you mean 'kappa'"):
        Case.from_mapping({"kapa": 0.001})
    with pytest.raises(ParameterError, match="^unknown case 'nope'"):
        Case.from_mapping({}, base="nope")
    with pytest.raises(ParameterError, match="^base must be"):
        Case.from_mapping({}, base=3)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- built-ins


def test_builtin_cases():
    assert set(BUILTIN_CASES) == {"seed-eq15", "seed-fig2", "seed-fig4"}
    eq15 = builtin_case("seed-eq15")
    assert eq15.name == "seed-eq15"
    assert eq15.blade == Blade() and eq15.options == Options()
    fig2 = builtin_case("seed-fig2")
    assert fig2.blade == Blade(kappa=0.0018, precone=0.05)
    fig4 = builtin_case("seed-fig4")
    assert fig4.blade.kappa == 0.001 and fig4.blade.precone == 0.0
    for name, case in BUILTIN_CASES.items():
        assert case.name == name
        assert load_case(name) is case


def test_builtin_seed_eq15_matches_seed_eq15():
    blade = builtin_case("seed-eq15").blade
    assert (blade.lambda_flap, blade.lambda_lag, blade.kappa, blade.precone) == (
        0.0105,
        0.1,
        0.001,
        0.0,
    )


def test_unknown_builtin_lists_names():
    with pytest.raises(ParameterError) as info:
        builtin_case("seed-fig3")
    message = str(info.value)
    assert_one_line(message)
    for name in BUILTIN_CASES:
        assert repr(name) in message


def test_load_case_unknown_name_lists_names(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ParameterError) as info:
        load_case("seed-eq16")
    message = str(info.value)
    assert_one_line(message)
    assert "'seed-eq16'" in message and "'seed-fig2'" in message
    assert "did you mean 'seed-eq15'?" in message


# --------------------------------------------------------------------------- case files


def write(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_toml_round_trip(tmp_path):
    case = Case(
        name='odd "name" \\ here',
        blade=Blade(kappa=0.0058, precone=-0.05, lock_number=0, lag_frequency=0.7, lift_slope=5.7),
        options=Options(
            modes=4, aero="quasi-steady", inflow="seed", torsion="rigid", model="rigid"
        ),
    )
    path = write(tmp_path, case.to_toml())
    assert load_case(path) == case
    assert load_case(str(path)) == case
    loaded, sweep = load_case_file(path)
    assert loaded == case and sweep == {}


@pytest.mark.parametrize("name", list(BUILTIN_CASES))
def test_toml_round_trip_of_builtins(tmp_path, name):
    case = builtin_case(name)
    assert load_case(write(tmp_path, case.to_toml())) == case


def test_case_file_with_base_name_and_sweep(tmp_path):
    path = write(
        tmp_path,
        """
name = "fig2-soft"
base = "seed-fig2"
lambda_lag = 0.024
modes = 4

[sweep]
theta = "0:0.4:41"
kappa = [0.001, 0.0058]
""",
    )
    case, sweep = load_case_file(path)
    assert case.name == "fig2-soft"
    assert case.blade == Blade(kappa=0.0018, precone=0.05, lambda_lag=0.024)
    assert case.options == Options(modes=4)
    assert sweep == {"theta": "0:0.4:41", "kappa": [0.001, 0.0058]}
    assert load_case(path) == case


def test_case_file_name_defaults_to_stem(tmp_path):
    case = load_case(write(tmp_path, "kappa = 0.002\n", name="my-blade.toml"))
    assert case.name == "my-blade"
    assert case.blade == Blade(kappa=0.002)


def test_empty_case_file_is_the_defaults(tmp_path):
    case = load_case(write(tmp_path, ""))
    assert case.blade == Blade() and case.options == Options()


def test_case_file_unknown_key(tmp_path):
    path = write(tmp_path, "lamda_flap = 0.01\n")
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    message = str(info.value)
    assert_one_line(message)
    assert str(path) in message
    assert "'lamda_flap'" in message and "did you mean 'lambda_flap'?" in message


@pytest.mark.parametrize(
    "text",
    [
        "[blade]\nkappa = 0.001\n",
        "blade.kappa = 0.001\n",
        "[kappa]\nx = 1\n",
        "[[sweep]]\nx = 1\n",
    ],
)
def test_case_file_other_tables_rejected(tmp_path, text):
    path = write(tmp_path, text)
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    assert_one_line(str(info.value))
    assert str(path) in str(info.value)


def test_case_file_bad_base(tmp_path):
    path = write(tmp_path, 'base = "seed-fig9"\n')
    with pytest.raises(CaseFileError, match="base must be one of 'seed-eq15'") as info:
        load_case(path)
    assert str(path) in str(info.value)


def test_case_file_bad_value_names_file_and_parameter(tmp_path):
    path = write(tmp_path, 'kappa = "stiff"\n')
    with pytest.raises(ParameterError) as info:
        load_case(path)
    message = str(info.value)
    assert_one_line(message)
    assert message == f"{path}: kappa must be a finite number > 0 and <= 1e+06, got 'stiff'"


def test_case_file_toml_nan_rejected(tmp_path):
    path = write(tmp_path, "precone = nan\n")
    with pytest.raises(ParameterError, match="precone must be a finite number"):
        load_case(path)


def test_malformed_toml_reports_file_and_line(tmp_path):
    path = write(tmp_path, "kappa = 0.001\nlambda_lag = = 0.1\n")
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    message = str(info.value)
    assert_one_line(message)
    assert message.startswith(f"{path}: invalid TOML at line 2")
    assert "Invalid value" in message


def test_malformed_toml_at_end_of_document(tmp_path):
    path = write(tmp_path, 'kappa = 0.001\nname = "open\n')
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    message = str(info.value)
    assert_one_line(message)
    assert str(path) in message and "line" in message


def test_missing_case_file(tmp_path):
    path = tmp_path / "absent.toml"
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    assert_one_line(str(info.value))
    assert str(path) in str(info.value)
    with pytest.raises(CaseFileError):
        load_case(str(path))


def test_case_file_not_utf8(tmp_path):
    path = tmp_path / "bin.toml"
    path.write_bytes(b'name = "\xff"\n')
    with pytest.raises(CaseFileError, match="UTF-8"):
        load_case(path)


def test_load_case_rejects_other_types():
    with pytest.raises(ParameterError):
        load_case(42)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- --set


def test_parse_settings_scalars():
    settings = parse_settings(
        [
            "modes=4",
            "kappa=0.0018",
            "lambda_flap = 1e-2 ",
            "precone=-5e-2",
            "aero=quasi-steady",
            'inflow="seed"',
            "torsion='rigid'",
            "flag=true",
            "other=False",
            "flap_frequency=none",
            "name=my case",
        ]
    )
    assert settings == {
        "modes": 4,
        "kappa": 0.0018,
        "lambda_flap": 0.01,
        "precone": -0.05,
        "aero": "quasi-steady",
        "inflow": "seed",
        "torsion": "rigid",
        "flag": True,
        "other": False,
        "flap_frequency": None,
        "name": "my case",
    }
    assert type(settings["modes"]) is int


def test_parse_settings_splits_on_first_equals():
    assert parse_settings(["name=a=b"]) == {"name": "a=b"}


def test_parse_settings_last_wins_and_empty():
    assert parse_settings(["kappa=1", "kappa=2"]) == {"kappa": 2}
    assert parse_settings([]) == {}


def test_parse_settings_keeps_non_numbers_for_validation():
    settings = parse_settings(["lift_slope=pi", "kappa=nan", "chord=inf"])
    assert settings["lift_slope"] == "pi"
    assert math.isnan(settings["kappa"])
    assert settings["chord"] == math.inf
    for item in ["lift_slope=pi", "kappa=nan", "chord=inf"]:
        key = item.split("=")[0]
        with pytest.raises(ParameterError, match=f"^{key} must be a finite number"):
            apply_settings(Case(), [item])


@pytest.mark.parametrize("item", ["foo", "", "=3", " =3"])
def test_parse_settings_malformed(item):
    with pytest.raises(ParameterError) as info:
        parse_settings([item])
    assert str(info.value) == f"--set expects key=value, got {item!r}"


def test_apply_settings():
    case = apply_settings(
        builtin_case("seed-fig2"), ["lambda_lag=0.166", "modes=8", "model=rigid"]
    )
    assert case.blade == Blade(kappa=0.0018, precone=0.05, lambda_lag=0.166)
    assert case.options == Options(modes=8, model="rigid")
    assert apply_settings(case, []) is case


def test_apply_settings_resets_frequency_to_none():
    case = Case().replace(flap_frequency=1.15)
    assert apply_settings(case, ["flap_frequency=none"]).blade.flap_frequency is None


def test_apply_settings_errors():
    with pytest.raises(ParameterError, match="did you mean 'lock_number'"):
        apply_settings(Case(), ["lok_number=3"])
    with pytest.raises(
        ParameterError, match=r"^modes must be an integer >= 1 and <= 40 or 'auto', got 6.5$"
    ):
        apply_settings(Case(), ["modes=6.5"])
    with pytest.raises(
        ParameterError, match=r"^lock_number must be a finite number >= 0 and <= 30, got True$"
    ):
        apply_settings(Case(), ["lock_number=true"])


@pytest.mark.parametrize("values", [
    dict(lock_number=0.0, precone=0.0),
    dict(kappa=np.float64(0.003), lambda_lag=np.float32(0.05)),
    dict(kappa=1, coupling=Fraction(1, 2)),
    dict(lag_frequency=None, flap_frequency=1.1),
    dict(root_cutout=0.1),
    dict(gyration_radius=0.03, gyration_ratio=0.5),
])
def test_with_values_is_dataclasses_replace_field_for_field(values):
    # Blade.with_values checks only the new values (the map's point cases, its blades in
    # vacuo): the same fields, values, types and order as dataclasses.replace; the fields
    # another field's check reads go through replace itself.
    blade = Blade(lambda_lag=0.1, kappa=0.002, lock_number=5.0, precone=0.02)
    made, want = blade.with_values(**values), dataclasses.replace(blade, **values)
    assert made == want and list(vars(made)) == list(vars(want))
    assert [type(v) for v in vars(made).values()] == [type(v) for v in vars(want).values()]


@pytest.mark.parametrize("values", [
    dict(kappa=-1.0, lambda_lag=-2.0), dict(lambda_lag=-2.0, kappa=-1.0),
    dict(kappa="stiff"), dict(precone=True), dict(lock_number=math.nan),
    dict(flap_frequency=0.0),
])
def test_with_values_refuses_what_replace_refuses_with_its_message(values):
    blade = Blade()
    with pytest.raises(ParameterError) as replaced:
        dataclasses.replace(blade, **values)
    with pytest.raises(ParameterError, match=re.escape(str(replaced.value))):
        blade.with_values(**values)
