"""Blades given in SI units: the rotor's reference scales and the section tables.

A case file may describe a blade dimensionally, as an engineer has it from a cross-section
analysis: a ``[rotor]`` table (radius, rotor speed, blades, air density, precone, root
cutout), a ``[sections]`` table of spanwise arrays (or ``sections = "FILE.csv"``) and an
optional ``[damping]`` table of structural damping ratios (``flap``, ``lag``, ``torsion``). This
module reads and checks them and nondimensionalizes them once into the
:class:`hingeless.model.parameters.Blade` the model uses, keeping the reference scales in a
:class:`Rotor` so that outputs can state them and convert back (docs/theory.md §1: lengths by
R, time by 1/Ω, stiffnesses by m Ω² R⁴).

A uniform table clamped at the axis becomes the scalar Blade of today (bit for bit); a
table whose properties vary along the span, or a root cutout, becomes reference values (the
r²-weighted means over the blade, so that the reference mass gives the flap inertia about the
axis) and a :class:`hingeless.model.sections.Sections` table of ratios to them
(docs/theory.md §16.1); chordwise offsets and pretwist go into the table too (§16.4–16.6).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hingeless.errors import CaseFileError, ParameterError

from .sections import GYRATION_TOLERANCE, check_mass_radii, derived_mass_radius

__all__ = ["Rotor", "SECTION_COLUMNS", "DAMPING_KEYS", "DEFAULT_TENSION_RADIUS",
           "read_dimensional_blade", "read_section_csv", "section_csv_path", "speed_change",
           "reference_attrs", "MAX_CASE_BLADES"]

#: The most blades of a case's ``[rotor]`` table [-].
MAX_CASE_BLADES = 20

#: Columns of a section table: name → (unit, required, lowest value, whether the lowest is
#: excluded). Only what cannot be physical is refused here (a mass or stiffness <= 0, a
#: negative radius); the upper bounds are relative to the blade's own scales and checked
#: per station by :func:`read_dimensional_blade` (radii and offsets against the chord or
#: the radius, the table's ratios to their reference values by
#: :class:`hingeless.model.sections.Sections`).
SECTION_COLUMNS: dict[str, tuple[str, bool, float, bool]] = {
    "r": ("m", True, 0.0, False),
    "mass": ("kg/m", True, 0.0, True),
    "flap_stiffness": ("N m²", True, 0.0, True),
    "lag_stiffness": ("N m²", True, 0.0, True),
    "torsion_stiffness": ("N m²", True, 0.0, True),
    "chord": ("m", False, 0.0, True),
    "mass_radius": ("m", True, 0.0, True),
    "mass_radius_flap": ("m", True, 0.0, False),
    "mass_radius_lag": ("m", True, 0.0, False),
    "tension_radius": ("m", False, 0.0, False),
    "twist": ("rad", False, -math.inf, False),
    "cg_offset": ("m", False, -math.inf, False),
    "aero_offset": ("m", False, -math.inf, False),
    "cg_offset_flap": ("m", False, -math.inf, False),
    "tension_offset": ("m", False, -math.inf, False),
    "tension_offset_flap": ("m", False, -math.inf, False),
}

#: The offset columns of a table (docs/theory.md §16.4, §16.5, §16.8), absolute lengths.
_OFFSET_COLUMNS = ("cg_offset", "aero_offset", "cg_offset_flap", "tension_offset",
                   "tension_offset_flap")

#: The tension radius k_A of a table that leaves the column out [m]: 0, no tension–torsion
#: (trapeze) stiffening, as BModes and pyBModes assume (their torsion stiffness is GJ and
#: the propeller moment only), so that a table converted from a BModes deck gives its
#: frequencies. It errs low: the trapeze term stiffens torsion (docs/theory.md §16.1).
DEFAULT_TENSION_RADIUS = 0.0

_ROTOR_RULES: dict[str, tuple[str, float, bool, float]] = {
    # key: (unit, lowest, lowest excluded, highest)
    "radius": ("m", 0.0, True, math.inf),
    "rotor_speed": ("rad/s", 0.0, False, math.inf),  # 0: the blade at rest
    "rpm": ("rev/min", 0.0, False, math.inf),
    "air_density": ("kg/m³", 0.0, False, math.inf),
    "precone": ("rad", -0.5, False, 0.5),
    "root_cutout": ("m", 0.0, False, math.inf),
}

_UNIFORM_TOLERANCE = 1e-9  # relative spread along the span that counts as uniform


@dataclass(frozen=True)
class Rotor:
    """Reference scales of a blade given in SI units.

    Parameters
    ----------
    radius : float
        Rotor radius R, from the rotation axis to the tip [m].
    rotor_speed : float
        Nominal rotor speed Ω [rad/s].
    blades : int
        Number of blades [-].
    air_density : float
        Air density ρ [kg/m³].
    mass : float
        Reference mass per unit length m_ref: the blade's mass per unit length if uniform,
        else its r²-weighted mean over the span [kg/m].
    lift_slope : float
        Lift-curve slope a, used with ρ, c, R and m for the Lock number [1/rad].
    sections_file : str or None, default None
        The CSV file of the section table as the case file names it (``sections =
        "FILE.csv"``), for outputs; None when the table is inline.
    has_chord : bool, default True
        False when the table has no ``chord`` column (allowed in vacuo only): the case's
        c/R is then a default that no aerodynamic analysis may use, so a Lock number > 0
        is refused (:class:`hingeless.model.parameters.Case`).
    at_rest : bool, default False
        The blade does not turn (``rpm = 0`` or ``rotor_speed = 0``): ``rotor_speed`` is
        then the speed of the units only, Ω_u = √(EI_flap/(m R⁴)) of the reference values
        (so that Λ1 = 1), and the blade's only analysis is its frequencies at rest, in Hz
        (the Campbell diagram's speed ratio 0: no rotation, no airflow).

    Notes
    -----
    The nondimensional stiffnesses are EI/(m Ω² R⁴) (:attr:`reference_stiffness`), the Lock
    number γ = ρ a c R⁴/I_b with I_b = m R³/3, so γ = 3 ρ a c R/m.
    """

    radius: float
    rotor_speed: float
    blades: int
    air_density: float
    mass: float
    lift_slope: float
    sections_file: str | None = None
    has_chord: bool = True
    at_rest: bool = False

    @property
    def rpm(self) -> float:
        """Nominal rotor speed [rev/min] (0 at rest)."""
        return 0.0 if self.at_rest else self.rotor_speed * 60.0 / (2.0 * math.pi)

    @property
    def speed(self) -> float:
        """The rotor's speed Ω [rad/s]: ``rotor_speed``, or 0 at rest."""
        return 0.0 if self.at_rest else self.rotor_speed

    @property
    def reference_stiffness(self) -> float:
        """m Ω² R⁴, the stiffness that Λ1, Λ2 and κ are divided by [N m²]."""
        return self.mass * self.rotor_speed**2 * self.radius**4

    def to_dict(self) -> dict[str, float]:
        """Reference scales for outputs (SI units); at rest ``rotor_speed`` and ``rpm`` are 0
        and ``unit_speed`` is the speed of the units Ω_u [rad/s]."""
        if self.at_rest:
            return {"radius": self.radius, "rotor_speed": 0.0, "rpm": 0.0,
                    "unit_speed": self.rotor_speed, "blades": self.blades,
                    "air_density": self.air_density, "reference_mass": self.mass,
                    "reference_stiffness": self.reference_stiffness}
        return {"radius": self.radius, "rotor_speed": self.rotor_speed, "rpm": self.rpm,
                "blades": self.blades, "air_density": self.air_density,
                "reference_mass": self.mass,
                "reference_stiffness": self.reference_stiffness}


def speed_change(rotor: Rotor | None, *, rpm: Any = None, rotor_speed: Any = None,
                 lambda_flap: float = 1.0) -> tuple[float, Rotor]:
    """The factor on Λ1, Λ2 and κ, and the reference scales, of a blade given in SI units
    turning at another speed (``--set rpm=...`` or ``--set rotor_speed=...``).

    The nondimensional stiffnesses are EI/(m Ω² R⁴) (docs/theory.md §1): re-derived at the
    new Ω from the same EI they are multiplied by (Ω_old/Ω_new)²; nothing else of the blade
    depends on Ω (γ, c/R, the mass radii, the table's ratios, the damping ratios). A case
    so changed agrees with its file written at the new speed to a few units in the last
    place.

    Parameters
    ----------
    rotor : Rotor or None
        The case's reference scales; None (a nondimensional case) is an error.
    rpm, rotor_speed : float, optional
        The new speed, exactly one of them [rev/min] or [rad/s]; >= 0 (0: the blade at
        rest, nondimensionalized at the speed of units Ω_u = Ω √Λ1, so that Λ1 = 1).
    lambda_flap : float, default 1
        The case's Λ1 at the speed of ``rotor``, for the units at rest [-].

    Returns
    -------
    factor : float
        (Ω_old/Ω_new)² [-].
    rotor : Rotor
        ``rotor`` with the new ``rotor_speed``.

    Raises
    ------
    hingeless.errors.ParameterError
        If ``rotor`` is None, both or neither speed is given, or the speed is not a finite
        number >= 0.
    """
    given = {key: value for key, value in (("rpm", rpm), ("rotor_speed", rotor_speed))
             if value is not None}
    if rotor is None:
        raise ParameterError(f"{', '.join(given) or 'rpm'} is a key of a case in SI units "
                             "(a [rotor] table); a nondimensional case is per rev of its "
                             "speed: scale the stiffnesses, or use the rotor_speed sweep axis "
                             "or the Campbell diagram")
    if len(given) != 1:
        raise ParameterError("give exactly one of rpm [rev/min] and rotor_speed [rad/s]")
    key, value = next(iter(given.items()))
    if _is_zero(value):  # at rest: the units of the blade's flap stiffness (Λ1 = 1)
        if rotor.at_rest:
            return 1.0, rotor
        speed = rotor.rotor_speed * math.sqrt(lambda_flap)
        return (rotor.rotor_speed / speed) ** 2, dataclasses.replace(rotor, rotor_speed=speed,
                                                                     at_rest=True)
    unit, low, low_open, high = _ROTOR_RULES[key]
    value = _number(key, value, unit, low, low_open, high)
    speed = value * 2.0 * math.pi / 60.0 if key == "rpm" else value
    return (rotor.rotor_speed / speed) ** 2, dataclasses.replace(rotor, rotor_speed=speed,
                                                                 at_rest=False)


def reference_attrs(rotor: Rotor) -> dict[str, float]:
    """The reference scales of :meth:`Rotor.to_dict` as flat NetCDF attributes.

    Each key ``k`` of the JSON ``"reference"`` record is the attribute ``reference_k``
    (``reference_mass`` and ``reference_stiffness`` keep their names): ``reference_radius``
    [m], ``reference_rotor_speed`` [rad/s], ``reference_rpm`` [rev/min],
    ``reference_blades`` [-], ``reference_air_density`` [kg/m³], ``reference_mass`` [kg/m]
    and ``reference_stiffness`` [N m²]. A frequency per rev of the nominal speed is
    ``frequency * reference_rotor_speed / (2 pi)`` in Hz.
    """
    return {key if key.startswith("reference_") else f"reference_{key}": value
            for key, value in rotor.to_dict().items()}


def _number(where: str, value: Any, unit: str, low: float = -math.inf,
            low_open: bool = False, high: float = math.inf) -> float:
    """A finite number >= ``low`` (> with ``low_open``) and <= ``high``, or a one-line
    ParameterError naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(
            float(value)):
        raise ParameterError(f"{where} must be a finite number in {unit}, got {value!r}")
    value = float(value)
    if value < low or (low_open and value == low) or value > high:
        if math.isfinite(high):
            allowed = f"between {low:g} and {high:g} {unit}"
        else:
            allowed = f"{'>' if low_open else '>='} {low:g} {unit}"
        raise ParameterError(f"{where} must be {allowed} (a value outside cannot be "
                             f"physical), got {value:g}")
    return value


def _column_number(where: str, name: str, value: Any) -> float:
    unit, _, low, low_open = SECTION_COLUMNS[name]
    return _number(where, value, unit, low, low_open)


def section_csv_path(name: str, case_file: Path) -> Path:
    """The path of a section table's CSV file, ``name`` as a case file gives it
    (``sections = "FILE.csv"``): relative names are relative to the case file's folder."""
    csv_path = Path(name)
    return csv_path if csv_path.is_absolute() else case_file.parent / csv_path


def read_section_csv(path: Path) -> dict[str, list[float]]:
    """The columns of a section table's CSV file, by the names of its header row.

    The file has a header row of column names, then one row of numbers per station; blank
    rows and rows whose first cell starts with ``#`` are skipped. The columns are those of
    the inline ``[sections]`` table (in SI units for a dimensional case file, as ratios for a
    nondimensional one); they are checked by the caller, as an inline table's are.

    Parameters
    ----------
    path : pathlib.Path
        The CSV file.

    Returns
    -------
    dict
        Column name → list of values, one per station.

    Raises
    ------
    hingeless.errors.CaseFileError
        If the file cannot be read or is not UTF-8 text, has fewer than 2 stations, a column
        named twice in the header, a row of the wrong length or a cell that is not a number;
        the message names the file, the row and the column.
    """
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise CaseFileError(f"cannot read section table '{path}': {exc.strerror}") from None
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark (spreadsheets write one) is fine
    except UnicodeDecodeError as exc:
        raise CaseFileError(f"{path}: not UTF-8 text (bad byte at offset {exc.start}); save "
                            "the section table as UTF-8 CSV") from None
    rows = list(csv.reader(io.StringIO(text, newline="")))
    rows = [row for row in rows if row and not row[0].lstrip().startswith("#")]
    if len(rows) < 2:
        raise CaseFileError(f"{path}: a section table needs a header row and at least 2 stations")
    header = [name.strip() for name in rows[0]]
    for index, name in enumerate(header):
        if name in header[:index]:
            raise CaseFileError(f"{path}: column {name!r} appears twice in the header row (as "
                                f"columns {header.index(name) + 1} and {index + 1}); give "
                                "each column once")
    columns: dict[str, list] = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise CaseFileError(f"{path}: row {line} has {len(row)} values, the header "
                                f"{len(header)}")
        for name, text in zip(header, row):
            try:
                columns[name].append(float(text))
            except ValueError:
                raise CaseFileError(f"{path}: row {line}, column {name!r}: not a number: "
                                    f"{text.strip()!r}") from None
    return columns


def _columns(table: dict, source: str) -> dict[str, list[float]]:
    unknown = [name for name in table if name not in SECTION_COLUMNS]
    if unknown:
        allowed = ", ".join(SECTION_COLUMNS)
        raise ParameterError(f"{source}: unknown column {unknown[0]!r}; columns are {allowed}")
    missing = [name for name, (_, required, *_) in SECTION_COLUMNS.items()
               if required and name not in table and name != "mass_radius"]
    if missing:
        raise ParameterError(f"{source}: missing column {missing[0]!r}")
    stations = None
    out: dict[str, list[float]] = {}
    for name, values in table.items():
        if not isinstance(values, list) or not values:
            raise ParameterError(f"{source}: column {name!r} must be a list of numbers, one "
                                 f"per station, got {values!r}")
        if stations is None:
            stations = len(values)
        if len(values) != stations:
            raise ParameterError(f"{source}: column {name!r} has {len(values)} stations, "
                                 f"column {next(iter(table))!r} has {stations}")
        out[name] = [_column_number(f"{source}: {name} at station {k + 1}", name, v)
                     for k, v in enumerate(values)]
    if stations < 2:
        raise ParameterError(f"{source}: at least 2 stations are needed, got {stations}")
    if "tension_radius" not in out:
        out["tension_radius"] = [DEFAULT_TENSION_RADIUS] * stations
    if "mass_radius" not in out:  # derived from the principal radii
        out["mass_radius"] = [
            _column_number(f"{source}: mass_radius (derived from mass_radius_flap and "
                           f"mass_radius_lag) at station {k + 1}", "mass_radius",
                           derived_mass_radius(k1, k2))
            for k, (k1, k2) in enumerate(zip(out["mass_radius_flap"], out["mass_radius_lag"]))]
    r = out["r"]
    for k in range(1, stations):
        if not r[k] > r[k - 1]:
            raise ParameterError(f"{source}: r must increase from station to station, got "
                                 f"{r[k - 1]:g} m then {r[k]:g} m at station {k + 1}")
    return out


def _uniform(columns: dict[str, list[float]], name: str) -> float:
    """The value of a column that is uniform along the span (checked by the caller)."""
    return columns[name][0]


def read_dimensional_blade(data: dict, path: Path) -> tuple[dict[str, Any], Rotor]:
    """Nondimensional Blade settings and reference scales from ``[rotor]`` and ``[sections]``.

    Parameters
    ----------
    data : dict
        The case file's top-level mapping; its ``rotor`` table and ``sections`` table (or
        CSV file name) are removed from it, ``lift_slope`` is read (default 2π).
    path : pathlib.Path
        The case file, for messages and to resolve a CSV name relative to it.

    Returns
    -------
    settings : dict
        Blade field values (``lambda_flap``, ``lambda_lag``, ``kappa``, ``precone``,
        ``lock_number``, ``solidity``, ``chord``, ``gyration_radius``, ``trapeze_ratio``,
        ``gyration_ratio``) [-].
    rotor : Rotor
        The reference scales.

    Raises
    ------
    hingeless.errors.ParameterError
        A value out of range, a missing or unknown column or key, stations that do not
        increase or cover the span, mass radii with k_m² ≠ k_m1² + k_m2², or what the model
        does not support yet (nonuniform properties, pretwist, offsets, root cutout). The
        message names the file, the column and the station.
    """
    source = str(path)
    damping = _damping(data.pop("damping", None), data, source)
    rotor_table = data.pop("rotor", None)
    sections = data.pop("sections", None)
    if not isinstance(rotor_table, dict):
        raise ParameterError(f"{source}: a [sections] table needs a [rotor] table "
                             "(radius, rotor_speed or rpm, blades, air_density)")
    if sections is None:
        raise ParameterError(f"{source}: a [rotor] table needs a [sections] table or "
                             "sections = \"FILE.csv\"")
    known = set(_ROTOR_RULES) | {"blades"}
    for key in rotor_table:
        if key not in known:
            raise ParameterError(f"{source}: [rotor] has unknown key {key!r}; keys are "
                                 + ", ".join(sorted(known)))
    values = {}
    for key, value in rotor_table.items():
        if key in ("rpm", "rotor_speed") and _is_zero(value):
            values[key] = 0.0  # at rest: nondimensionalized at the speed of units (Rotor)
            continue
        if key in _ROTOR_RULES:
            unit, low, low_open, high = _ROTOR_RULES[key]
            values[key] = _number(f"{source}: [rotor] {key}", value, unit, low, low_open, high)
    for key in ("radius", "air_density"):
        if key not in values:
            raise ParameterError(f"{source}: [rotor] needs {key!r}")
    if ("rotor_speed" in values) == ("rpm" in values):
        raise ParameterError(f"{source}: [rotor] needs exactly one of 'rotor_speed' [rad/s] "
                             "and 'rpm'")
    speed = values.get("rotor_speed", values.get("rpm", 0.0) * 2.0 * math.pi / 60.0)
    blades = rotor_table.get("blades")
    if isinstance(blades, bool) or not isinstance(blades, int) \
            or not 1 <= blades <= MAX_CASE_BLADES:
        raise ParameterError(f"{source}: [rotor] blades must be an integer from 1 to "
                             f"{MAX_CASE_BLADES}, "
                             f"got {blades!r}")
    radius = values["radius"]
    cutout = values.get("root_cutout", 0.0)
    if cutout > 0.5 * radius:
        raise ParameterError(f"{source}: [rotor] root_cutout = {cutout:g} m must be at most "
                             f"half the radius ({0.5 * radius:g} m)")

    csv_name = sections if isinstance(sections, str) else None
    if isinstance(sections, str):
        csv_path = section_csv_path(sections, path)
        table, where = read_section_csv(csv_path), str(csv_path)
    elif isinstance(sections, dict):
        table, where = sections, f"{source}: [sections]"
    else:
        raise ParameterError(f"{source}: sections must be a table or a CSV file name, got "
                             f"{sections!r}")
    columns = _columns(table, where)
    r = columns["r"]
    span = 1e-6 * radius
    if r[0] > cutout + span or abs(r[-1] - radius) > span:
        raise ParameterError(f"{where}: the stations must cover the span from the root cutout "
                             f"({cutout:g} m) to the radius ({radius:g} m), got r = {r[0]:g} to "
                             f"{r[-1]:g} m")
    if "chord" not in columns and values["air_density"] > 0.0:
        raise ParameterError(f"{where}: missing column 'chord' (it may be left out only in "
                             "vacuo, with [rotor] air_density = 0)")
    _check_scales(columns, where, radius)
    offsets = any(v != 0.0 for name in _OFFSET_COLUMNS + ("twist",)
                  for v in columns.get(name, ()))
    if not all(_is_uniform(columns[name]) for name in SECTION_COLUMNS
               if name in columns and name != "r") or cutout > 0.0 or offsets:
        settings, rotor = _sectioned(data, columns, where, values, radius, speed, blades,
                                     cutout, damping)
        return settings, dataclasses.replace(rotor, sections_file=csv_name,
                                             has_chord="chord" in columns)
    uniform = {name: _uniform(columns, name)
               for name in SECTION_COLUMNS if name in columns and name != "r"}
    mass = uniform["mass"]
    lift_slope = data.get("lift_slope", 2.0 * math.pi)
    rotor = Rotor(radius=radius, rotor_speed=speed, blades=blades,
                  air_density=values["air_density"], mass=mass,
                  lift_slope=float(lift_slope) if isinstance(lift_slope, numbers.Real)
                  else 2.0 * math.pi)
    rotor = _at_rest(rotor, uniform["flap_stiffness"])
    reference = rotor.reference_stiffness
    k_m = uniform["mass_radius"]
    settings = {
        "lambda_flap": uniform["flap_stiffness"] / reference,
        "lambda_lag": uniform["lag_stiffness"] / reference,
        "kappa": uniform["torsion_stiffness"] / reference,
        "precone": values.get("precone", 0.0),
        "lock_number": 0.0,
        "gyration_radius": k_m / radius,
        "trapeze_ratio": (uniform["tension_radius"] / k_m) ** 2,
        "gyration_ratio": _gyration_ratio(uniform["mass_radius_flap"],
                                          uniform["mass_radius_lag"], where),
    }
    if "chord" in uniform:  # else in vacuo (checked): c/R and σ keep their defaults, unused
        chord = uniform["chord"]
        settings.update(
            lock_number=3.0 * rotor.air_density * rotor.lift_slope * chord * radius / mass,
            solidity=blades * chord / (math.pi * radius), chord=chord / radius)
    settings.update(damping)
    return settings, dataclasses.replace(rotor, sections_file=csv_name,
                                         has_chord="chord" in columns)


def _at_rest(rotor: Rotor, flap_stiffness: float) -> Rotor:
    """A rotor of speed 0 at rest, nondimensionalized at the speed of units
    Ω_u = √(EI_flap/(m R⁴)) (Λ1 = 1); a turning rotor as it is."""
    if rotor.rotor_speed > 0.0:
        return rotor
    unit = math.sqrt(flap_stiffness / (rotor.mass * rotor.radius**4))
    return dataclasses.replace(rotor, rotor_speed=unit, at_rest=True)


def _is_zero(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and value == 0


def _check_scales(columns: dict[str, list[float]], where: str, radius: float) -> None:
    """Refuse, station by station, what cannot be physical relative to the blade's own
    scales: mass radii that do not make k_m² = k_m1² + k_m2², a chord not smaller than the
    radius, a mass or tension radius larger than the chord (than the radius without a
    chord column), a centre of mass farther from the elastic axis than k_m2, an
    aerodynamic centre farther than a chord. Either order of k_m1 and k_m2 is a real
    section (a near-circular root has k_m1 ≈ k_m2)."""
    r = columns["r"]
    chord = columns.get("chord")
    for k in range(len(r)):
        at = f"{where}: at station {k + 1} (r = {r[k]:g} m)"
        k_m, k1, k2 = (columns[name][k] for name in ("mass_radius", "mass_radius_flap",
                                                     "mass_radius_lag"))
        check_mass_radii(k_m, k1, k2, at, " m")
        if chord is not None and not chord[k] < radius:
            raise ParameterError(f"{at} chord {chord[k]:g} m must be smaller than the radius "
                                 f"{radius:g} m")
        scale, scale_name = ((chord[k], f"the chord {chord[k]:g} m") if chord is not None
                             else (radius, f"the radius {radius:g} m"))
        for name in ("mass_radius", "tension_radius"):
            if columns[name][k] > scale:
                raise ParameterError(f"{at} {name} {columns[name][k]:g} m exceeds "
                                     f"{scale_name}")
        offset = columns.get("cg_offset", [0.0] * len(r))[k]
        if abs(offset) > k2 * (1.0 + GYRATION_TOLERANCE):
            raise ParameterError(
                f"{at} |cg_offset| = {abs(offset):g} m exceeds mass_radius_lag = {k2:g} m "
                "(the radius about the elastic axis contains the offset's share: k_m2² >= "
                "cg_offset²)")
        normal = columns.get("cg_offset_flap", [0.0] * len(r))[k]
        if abs(normal) > k1 * (1.0 + GYRATION_TOLERANCE):
            raise ParameterError(
                f"{at} |cg_offset_flap| = {abs(normal):g} m exceeds mass_radius_flap = "
                f"{k1:g} m (the radius about the elastic axis contains the offset's share: "
                "k_m1² >= cg_offset_flap²)")
        for name in ("aero_offset", "tension_offset", "tension_offset_flap"):
            value = columns.get(name, [0.0] * len(r))[k]
            if abs(value) > scale:
                raise ParameterError(f"{at} |{name}| = {abs(value):g} m exceeds {scale_name}")


def _gyration_ratio(k_flap: float, k_lag: float, where: str) -> float:
    """k_m1/k_m2 of a uniform blade (any order; 0 when both are 0)."""
    if k_lag > 0.0:
        return k_flap / k_lag
    if k_flap > 0.0:
        raise ParameterError(f"{where}: mass_radius_lag = 0 with mass_radius_flap = "
                             f"{k_flap:g} m > 0 cannot be a scalar blade's gyration ratio "
                             "k_m1/k_m2; give mass_radius_lag > 0")
    return 0.0


def _is_uniform(values: list[float]) -> bool:
    first = values[0]
    return all(abs(v - first) <= _UNIFORM_TOLERANCE * max(abs(first), abs(v), 1e-300)
               for v in values)


def _lift_slope(data: dict) -> float:
    value = data.get("lift_slope", 2.0 * math.pi)
    return float(value) if isinstance(value, numbers.Real) else 2.0 * math.pi


def _sectioned(data, columns, where, values, radius, speed, blades, cutout, damping):
    """Reference values and a Sections table of a nonuniform blade or one with a cutout.

    The reference of each column is its r²-weighted mean over [cutout, R] (exact for the
    piecewise-linear interpolant): m_ref gives the flap inertia I_b = m_ref (R³ − e³)/3,
    c_ref is the thrust-weighted chord. Every column is divided by its reference; the mass
    radii by the reference k_m, the tension radius by the reference k_A.
    """
    offsets = any(v != 0.0 for name in _OFFSET_COLUMNS + ("twist",)
                  for v in columns.get(name, ()))
    from .sections import Sections, weighted_mean

    r = [value / radius for value in columns["r"]]
    r[-1] = 1.0  # within 1e-6 R of the radius (checked)
    e = cutout / radius

    def mean(name):
        return weighted_mean(r, columns[name], e)

    reference = {name: mean(name) for name in ("mass", "flap_stiffness", "lag_stiffness",
                                               "torsion_stiffness", "chord", "mass_radius",
                                               "tension_radius") if name in columns}
    mass = reference["mass"]
    lift_slope = _lift_slope(data)
    rotor = Rotor(radius=radius, rotor_speed=speed, blades=blades,
                  air_density=values["air_density"], mass=mass, lift_slope=lift_slope)
    rotor = _at_rest(rotor, reference["flap_stiffness"])
    stiffness = rotor.reference_stiffness
    chord, k_m, k_a = (reference.get("chord"), reference["mass_radius"],
                       reference["tension_radius"])

    def ratio(name, scale):
        return tuple(v / scale for v in columns[name])

    table = {
        "r": tuple(r),
        "mass": ratio("mass", mass),
        "flap_stiffness": ratio("flap_stiffness", reference["flap_stiffness"]),
        "lag_stiffness": ratio("lag_stiffness", reference["lag_stiffness"]),
        "torsion_stiffness": ratio("torsion_stiffness", reference["torsion_stiffness"]),
        # No chord column (in vacuo, checked): ones, the reference c/R keeps its default.
        "chord": ratio("chord", chord) if chord is not None else (1.0,) * len(r),
        "mass_radius": ratio("mass_radius", k_m),
        "mass_radius_flap": ratio("mass_radius_flap", k_m),
        "mass_radius_lag": ratio("mass_radius_lag", k_m),
        "tension_radius": ratio("tension_radius", k_a) if k_a > 0 else (0.0,) * len(r),
    }
    for name in ("twist",) + _OFFSET_COLUMNS:
        if name in columns:
            table[name] = tuple(columns[name]) if name == "twist" else ratio(name, radius)
    try:
        sections = Sections(**table)
    except ParameterError as exc:
        raise ParameterError(f"{where}: {str(exc).removeprefix('sections: ')}") from None
    settings = {
        "lambda_flap": reference["flap_stiffness"] / stiffness,
        "lambda_lag": reference["lag_stiffness"] / stiffness,
        "kappa": reference["torsion_stiffness"] / stiffness,
        "precone": values.get("precone", 0.0),
        "lock_number": 0.0,
        "gyration_radius": k_m / radius,
        "trapeze_ratio": (k_a / k_m) ** 2,
        "gyration_ratio": 0.0,
        "root_cutout": e,
    }
    if chord is not None:
        settings.update(lock_number=3.0 * rotor.air_density * lift_slope * chord * radius / mass,
                        solidity=blades * chord / (math.pi * radius), chord=chord / radius)
    if offsets or not all(_is_uniform(columns[name]) for name in SECTION_COLUMNS
                          if name in columns and name != "r"):
        settings["sections"] = sections
    else:  # a uniform blade with a root cutout: the scalar blade, clamped at e
        k1, k2 = columns["mass_radius_flap"][0], columns["mass_radius_lag"][0]
        settings["gyration_ratio"] = _gyration_ratio(k1, k2, where)
    settings.update(damping)
    return settings, rotor


#: Keys of the ``[damping]`` table: viscous damping ratios of the in-vacuo modes by direction.
DAMPING_KEYS: tuple[str, ...] = ("flap", "lag", "torsion")


def _damping(table: Any, data: dict, source: str) -> dict[str, Any]:
    """Blade settings ``damping_<key>`` of a ``[damping]`` table (ratios, checked by Blade)."""
    if table is None:
        return {}
    if not isinstance(table, dict):
        raise ParameterError(f"{source}: 'damping' must be a table [damping] with keys "
                             + ", ".join(DAMPING_KEYS))
    out = {}
    for key, value in table.items():
        if key not in DAMPING_KEYS:
            raise ParameterError(f"{source}: [damping] has unknown key {key!r}; keys are "
                                 + ", ".join(DAMPING_KEYS) + " (damping ratios ζ)")
        if f"damping_{key}" in data:
            raise ParameterError(f"{source}: damping_{key} is given twice, at the top level "
                                 "and in [damping]; give it once")
        out[f"damping_{key}"] = value
    return out
