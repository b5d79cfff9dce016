"""Blade parameters, analysis options and named cases.

This module is the input layer of hingeless. It holds

* :class:`Blade`: the nondimensional properties of a uniform hingeless blade in hover,
* :class:`Options`: the choices of the analysis (number of modes, aerodynamic and inflow
  models, elastic or rigid torsion, elastic or rigid blade), both defined in
  :mod:`hingeless.model.blade` and exported here,
* :class:`Case`: a named pair of the two, with :meth:`Case.replace`,
  :meth:`Case.to_dict`, :meth:`Case.from_mapping` and :meth:`Case.to_toml`,
* the built-in cases of the seed note (:data:`BUILTIN_CASES`, :func:`builtin_case`),
* the readers of case files and of the command line's ``--set key=value``
  (:func:`load_case`, :func:`load_case_file`, :func:`parse_settings`,
  :func:`apply_settings`).

Every object is frozen and validated once, when it is made. A bad value raises
:class:`hingeless.errors.ParameterError` whose one-line message names the parameter, says
what is allowed and quotes the value, for example
``lambda_flap must be a finite number > 0 and <= 1e+06, got -0.01``. A case file that
cannot be read, is not valid TOML or has an unknown key raises :class:`hingeless.errors.CaseFileError`.

Nondimensionalization: lengths are divided by the rotor radius R, time by 1/Ω (so
frequencies are per rev), and stiffnesses by m Ω² R⁴, with m the mass per unit length and
Ω the rotor speed.
"""

from __future__ import annotations

import dataclasses
import os
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hingeless.model.dimensional import (
    Rotor,
    read_dimensional_blade,
    read_section_csv,
    section_csv_path,
    speed_change,
)
from hingeless.model.blade import (  # noqa: F401 (the case's inputs, exported here too)
    AERODYNAMIC_MODELS,
    BLADE_FIELDS,
    BLADE_MODELS,
    COUPLING_MODELS,
    INFLOW_DYNAMICS,
    INFLOW_MODELS,
    MAX_LOCK_NUMBER,
    MAX_MODES,
    AUTO_MODES,
    MAX_STIFFNESS,
    OPTIONS_FIELDS,
    TORSION_MODELS,
    Blade,
    Options,
    _show,
    _suggestion,
)
from hingeless.errors import CaseFileError, ParameterError
from hingeless.model.modes import ModeConvergence

__all__ = [
    "AERODYNAMIC_MODELS",
    "COUPLING_MODELS",
    "INFLOW_MODELS",
    "INFLOW_DYNAMICS",
    "TORSION_MODELS",
    "BLADE_MODELS",
    "MAX_MODES",
    "Blade",
    "Options",
    "Case",
    "BLADE_FIELDS",
    "OPTIONS_FIELDS",
    "BUILTIN_CASES",
    "builtin_case",
    "load_case",
    "load_case_file",
    "case_from_file_data",
    "parse_settings",
    "apply_settings",
    "at_rotor_speed",
]

_CASE_KEYS: tuple[str, ...] = ("name",) + BLADE_FIELDS + OPTIONS_FIELDS


# --------------------------------------------------------------------------- Case


@dataclass(frozen=True)
class Case:
    """A named analysis case: a blade and the options to analyse it with.

    Parameters
    ----------
    name : str, default 'custom'
        Name of the case, a non-empty string [-].
    blade : Blade, default Blade()
        Blade properties [-].
    options : Options, default Options()
        Analysis options [-].
    rotor : Rotor or None, default None
        Reference scales (radius, rotor speed, reference mass, air density, blades) of a
        case given in SI units (:mod:`hingeless.model.dimensional`); None for a nondimensional
        case. Outputs state them; the analysis uses the nondimensional ``blade`` only.
    mode_convergence : ModeConvergence or None, default None
        How ``modes = "auto"`` chose N (set by
        :func:`hingeless.analyses.convergence.resolve_modes`, for the outputs); None for a
        case whose N is given. Not compared: two cases that differ only in it are equal.

    Raises
    ------
    hingeless.errors.ParameterError
        If ``name`` is not a non-empty string or ``blade``/``options`` have the wrong type.

    Examples
    --------
    >>> case = builtin_case("seed-eq15").replace(kappa=0.0018, modes=4)
    >>> case.blade.kappa, case.options.modes
    (0.0018, 4)
    """

    name: str = "custom"
    blade: Blade = field(default_factory=Blade)
    options: Options = field(default_factory=Options)
    rotor: Rotor | None = None
    mode_convergence: ModeConvergence | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ParameterError(f"name must be a non-empty string, got {_show(self.name)}")
        if not isinstance(self.blade, Blade):
            raise ParameterError(f"blade must be a Blade, got {type(self.blade).__name__}")
        if not isinstance(self.options, Options):
            raise ParameterError(f"options must be an Options, got {type(self.options).__name__}")
        if self.rotor is not None and not isinstance(self.rotor, Rotor):
            raise ParameterError(f"rotor must be a Rotor or None, got {type(self.rotor).__name__}")
        if self.rotor is not None and not self.rotor.has_chord and self.blade.lock_number > 0:
            raise ParameterError(
                f"lock_number = {self.blade.lock_number:g}: this blade's section table has no "
                "chord column, so it is in vacuo only; add a chord column and air_density "
                "to analyse it in air")

    @property
    def at_rest(self) -> bool:
        """True for a case in SI units whose rotor does not turn (``rpm = 0``:
        :attr:`hingeless.model.dimensional.Rotor.at_rest`); a nondimensional case, per rev
        of its speed, always turns [-]."""
        return self.rotor is not None and bool(self.rotor.at_rest)

    def replace(self, **settings: Any) -> Case:
        """Return a copy with some parameters changed.

        Parameters
        ----------
        **settings
            ``name`` or any :class:`Blade` or :class:`Options` field name, with its new
            value; each goes to the object that owns it and is validated there [-].

        Returns
        -------
        Case
            The new case; ``self`` is unchanged.

        Raises
        ------
        hingeless.errors.ParameterError
            If a key is not a parameter name (the message suggests the closest name) or a
            value is invalid.
        """
        for key in settings:
            if key not in _CASE_KEYS:
                hint = _suggestion(key, _CASE_KEYS) or (
                    "; parameters are 'name' and the Blade and Options field names"
                )
                raise ParameterError(f"unknown parameter {key!r}{hint}")
        blade_changes = {k: v for k, v in settings.items() if k in BLADE_FIELDS}
        options_changes = {k: v for k, v in settings.items() if k in OPTIONS_FIELDS}
        blade = self.blade.with_values(**blade_changes) if blade_changes else self.blade
        options = (
            dataclasses.replace(self.options, **options_changes)
            if options_changes
            else self.options
        )
        # A given N replaces the one "auto" chose, and its record.
        convergence = None if "modes" in settings else self.mode_convergence
        return Case(name=settings.get("name", self.name), blade=blade, options=options,
                    rotor=self.rotor, mode_convergence=convergence)

    def to_dict(self) -> dict[str, Any]:
        """Return every parameter as one flat dict.

        Returns
        -------
        dict
            ``{"name": ..., <Blade fields>..., <Options fields>...}`` in field order;
            :meth:`from_mapping` turns it back into an equal case [-].
        """
        result: dict[str, Any] = {"name": self.name}
        result.update(dataclasses.asdict(self.blade))
        result.update(dataclasses.asdict(self.options))
        return result

    @classmethod
    def from_mapping(
        cls,
        mapping: Mapping[str, Any],
        *,
        name: str = "custom",
        base: Case | str | None = None,
    ) -> Case:
        """Build a case from a flat mapping of parameter names to values.

        Parameters
        ----------
        mapping : Mapping[str, Any]
            Parameter names (``name`` and the Blade and Options field names) and values;
            the keys it leaves out keep the value of ``base`` [-].
        name : str, default 'custom'
            Name of the case when ``mapping`` has no ``"name"`` key [-].
        base : Case or str or None, default None
            The case to start from, or the name of a built-in case; None starts from the
            defaults (``seed-eq15``) [-].

        Returns
        -------
        Case

        Raises
        ------
        hingeless.errors.ParameterError
            If a key is unknown, a value is invalid, or ``base`` is not a built-in name.
        """
        if base is None:
            start = cls(name=name)
        elif isinstance(base, Case):
            start = base
        elif isinstance(base, str):
            start = builtin_case(base)
        else:
            raise ParameterError(
                f"base must be a Case, a built-in case name or None, got {_show(base)}"
            )
        settings = dict(mapping)
        settings.setdefault("name", name)
        return start.replace(**settings)

    def to_toml(self) -> str:
        """Return the case as the text of a case file that :func:`load_case` reads back.

        Parameters that are None (the rigid-blade frequencies left to the solver) are
        left out, since TOML has no null; they default to None when read.

        Returns
        -------
        str
            TOML text with one top-level key per parameter [-].
        """
        lines, table = [], None
        for key, value in self.to_dict().items():
            if value is None:
                continue
            if key == "sections":
                table = value
                continue
            if isinstance(value, str):
                text = _toml_string(value)
            elif isinstance(value, bool):
                text = "true" if value else "false"
            elif isinstance(value, float):
                text = repr(value)
            else:
                text = str(value)
            lines.append(f"{key} = {text}")
        if table is not None:
            lines.append("")
            lines.append("[sections]")
            for key, column in table.items():
                lines.append(f"{key} = [" + ", ".join(repr(float(v)) for v in column) + "]")
        return "\n".join(lines) + "\n"


def _toml_string(value: str) -> str:
    escaped = []
    for char in value:
        if char == "\\":
            escaped.append("\\\\")
        elif char == '"':
            escaped.append('\\"')
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            escaped.append(f"\\u{ord(char):04x}")
        else:
            escaped.append(char)
    return '"' + "".join(escaped) + '"'


# --------------------------------------------------------------------------- built-ins

#: The seed note's cases, by name: ``seed-eq15`` (Eq. 15, the verification case: the
#: defaults), ``seed-fig2`` (Figs. 2-3: κ = 0.0018, β_pc = 0.05) and ``seed-fig4``
#: (Fig. 4: κ = 0.001, β_pc = 0).
BUILTIN_CASES: dict[str, Case] = {
    "seed-eq15": Case(name="seed-eq15"),
    "seed-fig2": Case(name="seed-fig2", blade=Blade(kappa=0.0018, precone=0.05)),
    "seed-fig4": Case(name="seed-fig4", blade=Blade(kappa=0.001, precone=0.0)),
}


def _builtin_names() -> str:
    return ", ".join(repr(n) for n in BUILTIN_CASES)


def builtin_case(name: str) -> Case:
    """Return the built-in case called ``name``.

    Parameters
    ----------
    name : str
        One of the keys of :data:`BUILTIN_CASES` [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If there is no built-in case of that name; the message lists the names.
    """
    if isinstance(name, str) and name in BUILTIN_CASES:
        return BUILTIN_CASES[name]
    hint = _suggestion(name, tuple(BUILTIN_CASES)) if isinstance(name, str) else ""
    raise ParameterError(
        f"unknown case {_show(name)}: built-in cases are {_builtin_names()}{hint}"
    )


# --------------------------------------------------------------------------- case files

_TOML_POSITION = re.compile(r"\s*\(at (line \d+, column \d+|end of document)\)\s*$")


def load_case_file(path: str | os.PathLike[str]) -> tuple[Case, dict[str, Any]]:
    """Read a case file, returning the case and its raw ``[sweep]`` table.

    A case file is TOML with flat top-level keys named like the parameters (``name`` and
    the Blade and Options field names), an optional ``base = "<built-in case>"`` to start
    from (the defaults otherwise), and an optional ``[sweep]`` table that is returned as
    read, for the sweep feature to interpret. The case is named by ``name``, or else by
    the file's stem. A nonuniform blade is a ``[sections]`` table of ratios
    (:class:`~hingeless.model.sections.Sections`' columns) or ``sections = "FILE.csv"``
    with the same columns (relative to the file's folder), checked by the same rules; with
    a ``[rotor]`` table the sections are in SI units (:mod:`hingeless.model.dimensional`).

    Parameters
    ----------
    path : str or os.PathLike
        Path of the TOML file [-].

    Returns
    -------
    case : Case
        The case the file describes.
    sweep : dict
        The ``[sweep]`` table, empty if the file has none [-].

    Raises
    ------
    hingeless.errors.CaseFileError
        If the file cannot be read, is not valid TOML, has an unknown key or table, or
        ``base`` is not a built-in case name, or a section table's CSV file cannot be read
        or has a cell that is not a number. The message names the file.
    hingeless.errors.ParameterError
        If a value is invalid; the message starts with the file name (the CSV file's for a
        column of a nondimensional table read from one).
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise CaseFileError(f"cannot read case file '{path}': {reason}") from None
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark (some editors write one) is fine
    except UnicodeDecodeError as exc:
        raise CaseFileError(f"{path}: not UTF-8 text (bad byte at offset {exc.start})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc).splitlines()[0] if str(exc) else "parse error"
        match = _TOML_POSITION.search(message)
        if match is None:
            where = ""
        elif match.group(1) == "end of document":
            where = f" at line {max(len(text.splitlines()), 1)} (end of document)"
        else:
            where = f" at {match.group(1)}"
        message = _TOML_POSITION.sub("", message)
        raise CaseFileError(f"{path}: invalid TOML{where}: {message}") from None

    if "support" in data:  # a rotor on its support (issue 20): model/rotor.py reads it
        raise CaseFileError(f"{path}: a case with a [support] table is a rotor case: run it "
                            "with 'hingeless rotor --case FILE' (the blades on the support);"
                            " the blade's own analyses take a case without one")
    return case_from_file_data(data, path)


def case_from_file_data(data: dict[str, Any],
                        path: str | os.PathLike[str]) -> tuple[Case, dict[str, Any]]:
    """The case and ``[sweep]`` table of a case file's parsed TOML (:func:`load_case_file`
    after the parse; a rotor case's blade, :mod:`hingeless.model.rotor`, is read with it).

    Parameters
    ----------
    data : dict
        The file's top-level mapping (changed in place).
    path : str or os.PathLike
        The case file, for messages and to resolve a section CSV relative to it [-].

    Returns
    -------
    case : Case
    sweep : dict

    Raises
    ------
    hingeless.errors.CaseFileError, hingeless.errors.ParameterError
        As :func:`load_case_file`.
    """
    path = Path(path)
    known = ("name", "base", "sweep", "rotor", "sections") + BLADE_FIELDS + OPTIONS_FIELDS
    rotor = None
    if "bmodes" in data:  # the blade of a BModes deck: its [rotor] and sections tables
        _read_bmodes_key(data, path)
    if "rotor" in data:
        derived = [key for key in data if key in _DIMENSIONAL_BLADE_KEYS]
        if derived:
            raise CaseFileError(
                f"{path}: {derived[0]!r} is derived from [rotor] and [sections] in a "
                "dimensional case file; give it there, in SI units")
        if not isinstance(data.get("rotor", {}), dict):
            raise CaseFileError(f"{path}: 'rotor' must be a table [rotor]")
        derived_settings, rotor = read_dimensional_blade(data, path)
        data.update(derived_settings)
    for key, value in data.items():
        if key == "sweep":
            if not isinstance(value, dict):
                raise CaseFileError(f"{path}: 'sweep' must be a table [sweep], got {_show(value)}")
        elif key == "sections" and rotor is None:
            if not isinstance(value, (dict, str)):
                raise CaseFileError(
                    f"{path}: a nondimensional 'sections' must be a table [sections] of "
                    "ratios to the reference values or the name of a CSV file with the same"
                    f" columns (sections = \"FILE.csv\"), got {_show(value)}")
        elif isinstance(value, dict):
            raise CaseFileError(
                f"{path}: unknown table [{key}]; the tables allowed are [sweep], and "
                "[rotor] with [sections] (and [damping]) for a blade in SI units"
            )
        elif key not in known:
            raise CaseFileError(f"{path}: unknown key {key!r}{_suggestion(key, known)}")

    sweep = dict(data.pop("sweep", {}))
    base_name = data.pop("base", None)
    if base_name is not None and (
        not isinstance(base_name, str) or base_name not in BUILTIN_CASES
    ):
        raise CaseFileError(
            f"{path}: base must be one of {_builtin_names()}, got {_show(base_name)}"
        )
    csv_path = None
    if rotor is None and isinstance(data.get("sections"), str):
        # The CSV holds the inline table's columns; the Blade checks them as it checks those.
        csv_path = section_csv_path(data["sections"], path)
        data["sections"] = read_section_csv(csv_path)
    try:
        case = Case.from_mapping(data, name=path.stem or "custom", base=base_name)
    except ParameterError as exc:
        message = str(exc)
        if csv_path is not None and message.startswith("sections: "):
            raise ParameterError(f"{csv_path}: {message[len('sections: '):]}") from None
        raise ParameterError(f"{path}: {message}") from None
    if rotor is not None:
        case = dataclasses.replace(case, rotor=rotor)
    if case.blade.sections is not None and "modes" not in data:
        # A section table converges slowly in N: the analysis chooses it (docs/theory.md
        # §16.9); a uniform blade keeps N = 6. With the blade's own modes, unless the file
        # names a basis: N = 16 of them converge the NREL 5-MW table to 4e-6 where 40
        # cantilever modes leave 8e-5 (§16.11). A file that gives N keeps the basis it names
        # (the cantilever modes by default), as its documented numbers have it.
        case = case.replace(modes=AUTO_MODES)
        if "basis" not in data:
            case = case.replace(basis="blade")
    return case, sweep


#: Keys of a ``[rotor]`` table beside ``bmodes = "FILE.bmi"``: what the deck does not fix.
_BMODES_ROTOR_KEYS = ("rpm", "rotor_speed", "blades", "precone")


def _read_bmodes_key(data: dict, path: Path) -> None:
    """Replace ``bmodes = "FILE.bmi"`` by the deck's ``[rotor]`` and ``[sections]`` tables
    (:func:`hingeless.model.bmodes.bmodes_case_tables`, the conventions of
    docs/real-blades.md); a ``[rotor]`` table beside it may give ``rpm`` (or
    ``rotor_speed``), ``blades`` and ``precone``."""
    from hingeless.model.bmodes import bmodes_case_tables, read_bmodes

    name = data.pop("bmodes")
    if not isinstance(name, str) or not name.strip():
        raise CaseFileError(f"{path}: bmodes must be the name of a BModes main file "
                            f"(bmodes = \"FILE.bmi\"), got {_show(name)}")
    if "sections" in data:
        raise CaseFileError(f"{path}: give the blade once: bmodes = {name!r} or sections, "
                            "not both")
    changes = data.pop("rotor", {})
    if not isinstance(changes, dict):
        raise CaseFileError(f"{path}: 'rotor' must be a table [rotor]")
    for key in changes:
        if key not in _BMODES_ROTOR_KEYS:
            raise CaseFileError(f"{path}: [rotor] {key!r} is fixed by the BModes deck "
                                f"{name!r}; beside bmodes the [rotor] table takes "
                                + ", ".join(_BMODES_ROTOR_KEYS))
    deck_path = Path(name) if Path(name).is_absolute() else path.parent / name
    try:
        deck = read_bmodes(deck_path)
        rotor, columns = bmodes_case_tables(deck)
    except (CaseFileError, ParameterError) as exc:
        raise type(exc)(f"{path}: bmodes = {name!r}: {exc}") from None
    if "rotor_speed" in changes:
        rotor.pop("rpm")
    rotor.update(changes)
    data["rotor"], data["sections"] = rotor, columns
    data.setdefault("name", deck.title or deck_path.stem)


#: Blade fields that a dimensional case file derives from its [rotor] and [sections] tables.
_DIMENSIONAL_BLADE_KEYS = ("lambda_flap", "lambda_lag", "kappa", "precone", "lock_number",
                           "solidity", "chord", "gyration_radius", "trapeze_ratio",
                           "gyration_ratio", "root_cutout")


def load_case(spec: str | os.PathLike[str]) -> Case:
    """Return the case named by ``spec``: a built-in case name or a case file's path.

    A string that is a key of :data:`BUILTIN_CASES` is the built-in case (even if a file
    of that name exists); anything else is read as a case file with
    :func:`load_case_file`, whose ``[sweep]`` table is ignored here.

    Parameters
    ----------
    spec : str or os.PathLike
        Built-in case name or path of a TOML case file [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If ``spec`` looks like a name (no path separator, no ``.toml`` suffix), is not a
        built-in case and no such file exists; or if a value in the file is invalid.
    hingeless.errors.CaseFileError
        If the file cannot be read or is not a valid case file.
    """
    if isinstance(spec, str) and spec in BUILTIN_CASES:
        return BUILTIN_CASES[spec]
    if isinstance(spec, str):
        looks_like_path = (
            os.sep in spec
            or (os.altsep is not None and os.altsep in spec)
            or spec.lower().endswith(".toml")
        )
        if not looks_like_path and not os.path.exists(spec):
            raise ParameterError(
                f"unknown case {spec!r}: built-in cases are {_builtin_names()}, or give the"
                f" path of a .toml case file{_suggestion(spec, tuple(BUILTIN_CASES))}"
            )
    elif not isinstance(spec, os.PathLike):
        raise ParameterError(f"case must be a built-in case name or a path, got {_show(spec)}")
    case, _sweep = load_case_file(spec)
    return case


# --------------------------------------------------------------------------- --set


def _parse_value(text: str) -> Any:
    """Parse the value of ``--set key=value`` as a TOML-like scalar."""
    text = text.strip()
    lowered = text.lower()
    if lowered == "true":
        return True
    if lowered == "false":
        return False
    if lowered == "none":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)  # also 'nan' and 'inf': rejected later by validation
    except ValueError:
        pass
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            return text
        if isinstance(value, str):
            return value
    return text


def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """Parse the command line's ``--set key=value`` items into a dict.

    Each item is split on its first ``=``; key and value are stripped of surrounding
    blanks. The value is read as a scalar: an integer (``6``), a float (``0.0105``,
    ``1e-3``), ``true``/``false``, ``none`` (None, to reset a rigid-blade frequency), a
    quoted string (``"quasi-steady"`` or ``'quasi-steady'``), or else the bare text.
    ``nan``/``inf`` parse as floats and are rejected when the value is validated. A key
    given twice keeps its last value. The keys are checked by :meth:`Case.replace`.

    Parameters
    ----------
    items : Sequence[str]
        The ``key=value`` strings [-].

    Returns
    -------
    dict
        Keys and parsed values, in the order given [-].

    Raises
    ------
    hingeless.errors.ParameterError
        If an item has no ``=`` or an empty key.

    Examples
    --------
    >>> parse_settings(["kappa=0.0018", "modes=4", "aero=quasi-steady"])
    {'kappa': 0.0018, 'modes': 4, 'aero': 'quasi-steady'}
    """
    if isinstance(items, str):
        items = [items]
    settings: dict[str, Any] = {}
    for item in items:
        if not isinstance(item, str) or "=" not in item:
            raise ParameterError(f"--set expects key=value, got {_show(item)}")
        key, _, value = item.partition("=")
        key = key.strip()
        if not key:
            raise ParameterError(f"--set expects key=value, got {_show(item)}")
        settings.pop(key, None)
        settings[key] = _parse_value(value)
    return settings


def apply_settings(case: Case, items: Sequence[str]) -> Case:
    """Return ``case`` with the ``--set key=value`` items applied.

    Parameters
    ----------
    case : Case
        The case to start from [-].
    items : Sequence[str]
        The ``key=value`` strings, parsed by :func:`parse_settings` [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If an item is malformed, a key is unknown or a value is invalid.
    """
    settings = parse_settings(items)
    if not settings:
        return case
    speeds = {key: settings.pop(key) for key in ("rpm", "rotor_speed") if key in settings}
    if speeds:  # a case in SI units at another speed (at_rotor_speed)
        case = at_rotor_speed(case, **speeds)
    return case.replace(**settings) if settings else case


def at_rotor_speed(case: Case, *, rpm: Any = None, rotor_speed: Any = None) -> Case:
    """The case of a blade given in SI units turning at another speed.

    Parameters
    ----------
    case : Case
        A case with reference scales (``case.rotor``).
    rpm, rotor_speed : float, optional
        The new speed, exactly one of them [rev/min] or [rad/s]; 0 puts the blade at rest
        (its only analysis is then its frequencies at rest, in Hz).

    Returns
    -------
    Case
        Λ1, Λ2 and κ re-derived at the new Ω, ``rotor.rotor_speed`` the new speed
        (:func:`hingeless.model.dimensional.speed_change`; at rest the speed of units).

    Raises
    ------
    hingeless.errors.ParameterError
        For a nondimensional case, or a speed that is not one finite number > 0.
    """
    factor, rotor = speed_change(case.rotor, rpm=rpm, rotor_speed=rotor_speed,
                                 lambda_flap=case.blade.lambda_flap)
    blade = case.blade
    try:
        changed = case.replace(lambda_flap=blade.lambda_flap * factor,
                               lambda_lag=blade.lambda_lag * factor, kappa=blade.kappa * factor)
    except ParameterError as exc:
        raise ParameterError(f"rotor speed {rotor.rpm:g} rpm: {exc}") from None
    return dataclasses.replace(changed, rotor=rotor)
