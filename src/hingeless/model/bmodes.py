"""BModes and pyBModes blade decks read into a hingeless case in SI units.

A BModes deck is a main file (``.bmi``: values before their labels, one a line, in a fixed
order) and a section-property file (a title, ``n_secs``, a header of 13 column names, a
units row, then one row per station). :func:`read_bmodes` reads both;
:func:`bmodes_case_files` turns the deck into the text of a case file (``[rotor]`` and
``sections = "FILE.csv"``, :mod:`hingeless.model.dimensional`) and of its section table;
:func:`convert_bmodes` writes the two files (``hingeless convert bmodes``).

The conventions applied (:data:`CONVENTIONS`, also written into the case file):

* stations: ``sec_loc`` is the fraction of the flexible length from the hub, so
  r = hub_rad + sec_loc (radius − hub_rad); ``hub_rad`` is the root cutout (the clamp);
* rotor speed: rpm = ``rot_rpm`` × ``rpm_mult``;
* the property multipliers (``sec_mass_mult``, ``flp_iner_mult``, ...) are applied;
* mass radii: ``flp_iner`` and ``edge_iner`` are the mass moments of inertia per length
  about the reference axis, m k_m1² about the chord and m k_m2² about its normal, so
  mass_radius_flap = √(flp_iner/mass_den) and mass_radius_lag = √(edge_iner/mass_den)
  (either order is a real section);
* twist and offsets: the deck is in the wind-turbine convention (twist positive toward
  feather, offsets positive toward the trailing edge); hingeless's pretwist is nose up and
  its offsets are ahead of the elastic axis, so twist = −``str_tw`` (in rad),
  cg_offset = −``cg_offst`` and tension_offset = −``tc_offst`` (the tension centre,
  docs/theory.md §16.8; written only when not zero), as pyBModes negates them for a blade;
* precone: ``precone`` in rad, positive toward the thrust; pyBModes's solver does not use
  it (nor ``bl_thp``, the pitch setting, which hingeless takes as the analysis's collective
  θ, not as a case key);
* in vacuo: a deck has no chord nor air, so the case has ``air_density = 0`` and no chord
  column; no tension radius either: k_A = 0, no tension–torsion term, as BModes;
* the tension centre: BModes's stiffnesses are about the reference axis, hingeless's about
  the tension centre (docs/theory.md §16.8), so with ``tc_offst`` ≠ 0 the edgewise one loses
  the parallel-axis share, lag_stiffness = ``edge_stff`` − ``axial_stff`` ``tc_offst``²;
  otherwise ``axial_stff`` is not used (hingeless's blade is axially rigid), nor ever the
  finite-element mesh (``nselt``, ``el_loc``).

Refused, with a one-line error naming the file, the column and the station: a tower
(``beam_type`` 2), a root other than a cantilever (``hub_conn`` 1), a tip mass, an inertia
twist ``tw_iner`` other than the structural one (hingeless has one principal-axis angle),
a nonzero shear-centre offset (``sc_offst``: the reference axis is hingeless's elastic
axis, a shear centre off it is not representable), stations that do not run from 0 to 1. A
deck at rest (``rot_rpm`` 0) is a case at rest (``rpm = 0``): its frequencies in Hz,
nothing per rev.

A case file may also name a deck itself, ``bmodes = "FILE.bmi"`` (relative to the case
file; :func:`bmodes_case_tables`): the blade is read from it with these conventions, and an
optional ``[rotor]`` table may change its ``rpm`` (or ``rotor_speed``), ``blades`` and
``precone`` (pyBModes uses no precone).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hingeless.errors import CaseFileError, ParameterError

__all__ = ["BModesDeck", "CONVENTIONS", "SECTION_FILE_COLUMNS", "read_bmodes", "check_rpm",
           "bmodes_case_tables", "bmodes_case_files", "convert_bmodes"]

#: The 13 columns of a BModes section-property file, in order.
SECTION_FILE_COLUMNS: tuple[str, ...] = (
    "sec_loc", "str_tw", "tw_iner", "mass_den", "flp_iner", "edge_iner", "flp_stff",
    "edge_stff", "tor_stff", "axial_stff", "cg_offst", "sc_offst", "tc_offst")

#: The main file's values after the title, in order: (label, kind).
_MAIN_FIELDS: tuple[tuple[str, str], ...] = (
    ("echo", "bool"), ("beam_type", "int"), ("rot_rpm", "float"), ("rpm_mult", "float"),
    ("radius", "float"), ("hub_rad", "float"), ("precone", "float"), ("bl_thp", "float"),
    ("hub_conn", "int"), ("modepr", "int"), ("tabdelim", "bool"), ("mid_node_tw", "bool"),
    ("tip_mass", "float"), ("cm_loc", "float"), ("cm_axial", "float"), ("ixx_tip", "float"),
    ("iyy_tip", "float"), ("izz_tip", "float"), ("ixy_tip", "float"), ("izx_tip", "float"),
    ("iyz_tip", "float"), ("id_mat", "int"), ("sec_props_file", "str"),
    ("sec_mass_mult", "float"), ("flp_iner_mult", "float"), ("lag_iner_mult", "float"),
    ("flp_stff_mult", "float"), ("edge_stff_mult", "float"), ("tor_stff_mult", "float"),
    ("axial_stff_mult", "float"), ("cg_offst_mult", "float"), ("sc_offst_mult", "float"),
    ("tc_offst_mult", "float"), ("nselt", "int"))

#: The multiplier of each section column that has one.
_MULTIPLIERS = {"mass_den": "sec_mass_mult", "flp_iner": "flp_iner_mult",
                "edge_iner": "lag_iner_mult", "flp_stff": "flp_stff_mult",
                "edge_stff": "edge_stff_mult", "tor_stff": "tor_stff_mult",
                "axial_stff": "axial_stff_mult", "cg_offst": "cg_offst_mult",
                "sc_offst": "sc_offst_mult", "tc_offst": "tc_offst_mult"}

#: The conventions :func:`bmodes_case_files` applies, one line each (written into the case).
CONVENTIONS: tuple[str, ...] = (
    "r = hub_rad + sec_loc (radius - hub_rad) [m]; hub_rad is the root cutout (the clamp)",
    "rpm = rot_rpm * rpm_mult; the property multipliers are applied",
    "mass_radius_flap = sqrt(flp_iner/mass_den) (about the chord), mass_radius_lag = "
    "sqrt(edge_iner/mass_den) (about its normal), both about the reference axis",
    "twist = -str_tw [rad], cg_offset = -cg_offst [m], tension_offset = -tc_offst [m] "
    "(when not zero): the deck's wind-turbine convention "
    "(toward feather, toward the trailing edge) turned into hingeless's (nose up, ahead of "
    "the elastic axis)",
    "precone [rad] positive toward the thrust; bl_thp is not a case key (it is the "
    "analysis's collective theta); pyBModes uses neither",
    "in vacuo: air_density = 0 and no chord column (a deck has neither); tension_radius left "
    "out (k_A = 0, no tension-torsion term, as BModes)",
    "axial_stff is used only with tc_offst: lag_stiffness = edge_stff - axial_stff tc_offst^2 "
    "(about the tension centre); the finite-element mesh (nselt, el_loc) is not used",
)

_LABELS = {label for label, _ in _MAIN_FIELDS} | {"rot_rpm", "hub_rad"}


@dataclass(frozen=True)
class BModesDeck:
    """A BModes blade deck as read, the multipliers applied.

    Attributes
    ----------
    main_file, sections_file : pathlib.Path
        The main file and the section-property file it names.
    title : str
        The main file's title line.
    rpm : float
        Rotor speed, ``rot_rpm`` × ``rpm_mult`` [rev/min].
    radius, hub_radius : float
        Tip radius and hub radius (the root cutout), from the rotation axis [m].
    precone, pitch : float
        ``precone`` and ``bl_thp`` [deg].
    columns : dict
        The section file's 13 columns (:data:`SECTION_FILE_COLUMNS`) → values per station,
        in the file's units (``sec_loc`` [-], twists [deg], SI otherwise), multiplied by
        the main file's multipliers.
    """

    main_file: Path
    sections_file: Path
    title: str
    rpm: float
    radius: float
    hub_radius: float
    precone: float
    pitch: float
    columns: dict


def _lines(path: Path) -> list[str]:
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise CaseFileError(f"cannot read BModes file '{path}': {exc.strerror}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")  # BModes decks are often Latin-1 (their ° and µ)
    return text.splitlines()


def _without_comment(line: str) -> str:
    """The line up to a ``!`` comment that is not inside quotes."""
    quote = None
    for index, char in enumerate(line):
        if char in "'\"":
            quote = None if quote == char else (char if quote is None else quote)
        elif char == "!" and quote is None:
            return line[:index]
    return line


def _float(token: str) -> float:
    """A Fortran number (``1.0D+3`` too); a ValueError (CaseFileError) if it is not a finite
    one."""
    value = float(token.replace("D", "E").replace("d", "e"))
    if not math.isfinite(value):
        raise CaseFileError(token)  # caught below, reported with the file and line
    return value


def _value(token: str, kind: str):
    if kind == "bool":
        word = token.strip("'\"").lower()
        if word not in ("t", "true", "f", "false"):
            raise CaseFileError(token)  # caught below, reported with the file and line
        return word.startswith("t")
    if kind == "int":
        return int(token)
    if kind == "str":
        if len(token) < 2 or token[0] not in "'\"" or token[-1] != token[0]:
            raise CaseFileError(token)  # caught below, reported with the file and line
        return token[1:-1].replace("\\", "/")
    return _float(token)


def _read_main(path: Path) -> tuple[str, dict]:
    """The title and the values by label of a main file (up to ``nselt``: the mesh after
    it is not used).

    Each value is the first token of its line; header lines (a dashed banner, a line of
    dots, "Distance of element boundary nodes ...") sit between them and are skipped, a
    line whose second token is another field's label is an error (a value left out).
    """
    lines = [_without_comment(line) for line in _lines(path)]
    if len(lines) < 2:
        raise CaseFileError(f"{path}: not a BModes main file (no title line)")
    title = lines[1].strip()
    values: dict = {}
    index = 2
    for label, kind in _MAIN_FIELDS:
        while True:
            if index >= len(lines):
                raise CaseFileError(f"{path}: the file ends before {label!r}")
            tokens = lines[index].split()
            index += 1
            if not tokens:
                continue
            text = lines[index - 1].strip()
            if kind == "str" and text[:1] in "'\"" and text.find(text[0], 1) > 0:
                end = text.find(text[0], 1)  # a quoted name may hold blanks
                tokens = [text[:end + 1]] + text[end + 1:].split()
            try:
                value = _value(tokens[0], kind)
            except ValueError:
                if _is_value_line(tokens):
                    raise CaseFileError(
                        f"{path}: line {index}: {label} must be {_KIND_TEXT[kind]}, got "
                        f"{tokens[0]!r}") from None
                continue  # a header line
            named = tokens[1].rstrip(":").lower() if len(tokens) > 1 else label
            if named in _LABELS and named != label:
                raise CaseFileError(f"{path}: line {index}: expected {label!r}, found "
                                    f"{named!r} (a value left out above?)")
            values[label] = value
            break
    return title, values


def _is_value_line(tokens: list[str]) -> bool:
    """A line that looks like ``VALUE label ...`` (its second token a known label)."""
    return len(tokens) > 1 and tokens[1].rstrip(":").lower() in _LABELS


_KIND_TEXT = {"bool": "true or false", "int": "an integer", "float": "a number",
              "str": "a quoted file name"}


def _read_sections(path: Path) -> dict[str, list[float]]:
    """The 13 columns of a section-property file by name, one value per station."""
    lines = [line for line in (_without_comment(raw) for raw in _lines(path)) if line.strip()]
    if len(lines) < 2:
        raise CaseFileError(f"{path}: not a BModes section-property file (no n_secs line)")
    try:
        count = int(lines[1].split()[0])
    except ValueError:
        raise CaseFileError(f"{path}: line 2: n_secs must be an integer, got "
                            f"{lines[1].split()[0]!r}") from None
    rows: list[list[float]] = []
    for line in lines[2:]:
        tokens = line.split()
        try:
            numbers = [_float(token) for token in tokens]
        except ValueError:
            if rows:
                break  # notes after the table
            header = [token.lower() for token in tokens]
            if len(header) >= len(SECTION_FILE_COLUMNS) and header[0] in ("sec_loc",
                                                                          "span_loc"):
                for k, (got, name) in enumerate(zip(header[1:], SECTION_FILE_COLUMNS[1:])):
                    if got != name:
                        raise CaseFileError(
                            f"{path}: column {k + 2} is {got!r}, expected {name!r} (the "
                            "columns are " + " ".join(SECTION_FILE_COLUMNS) + ")") from None
            continue
        if len(rows) == count:
            break
        if len(numbers) != len(SECTION_FILE_COLUMNS):
            raise CaseFileError(f"{path}: station {len(rows) + 1} has {len(numbers)} values, "
                                f"expected {len(SECTION_FILE_COLUMNS)}")
        rows.append(numbers)
    if len(rows) != count:
        raise CaseFileError(f"{path}: n_secs = {count} but {len(rows)} stations follow")
    if count < 2:
        raise CaseFileError(f"{path}: at least 2 stations are needed, got {count}")
    return {name: [row[k] for row in rows] for k, name in enumerate(SECTION_FILE_COLUMNS)}


def read_bmodes(path) -> BModesDeck:
    """Read a BModes/pyBModes main file and the section-property file it names.

    Parameters
    ----------
    path : str or os.PathLike
        The main file (``.bmi``); the section file's name in it is relative to its folder.

    Returns
    -------
    BModesDeck

    Raises
    ------
    hingeless.errors.CaseFileError
        A file that cannot be read or is not a deck; the message names the file and line.
    hingeless.errors.ParameterError
        What a hingeless case cannot represent (module docstring); the message names the
        file, the column and the station.
    """
    path = Path(path)
    title, main = _read_main(path)
    if main["beam_type"] != 1:
        raise ParameterError(f"{path}: beam_type = {main['beam_type']}: only a blade "
                             "(beam_type 1) can be converted, not a tower")
    if main["hub_conn"] != 1:
        raise ParameterError(f"{path}: hub_conn = {main['hub_conn']}: only a cantilevered "
                             "root (hub_conn 1) is a hingeless blade")
    if main["id_mat"] != 1:
        raise ParameterError(f"{path}: id_mat = {main['id_mat']}: only isotropic section "
                             "properties (id_mat 1) can be read")
    for name in ("tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip",
                 "ixy_tip", "izx_tip", "iyz_tip"):
        if main[name] != 0.0:
            raise ParameterError(f"{path}: {name} = {main[name]:g}: hingeless has no "
                                 "concentrated tip mass (give the tip mass and its inertias "
                                 "as 0, or smear it into the last stations' mass_den)")
    sections_file = path.parent / main["sec_props_file"]
    columns = _read_sections(sections_file)
    for name, multiplier in _MULTIPLIERS.items():
        factor = main[multiplier]
        columns[name] = [value * factor for value in columns[name]]
    return BModesDeck(main_file=path, sections_file=sections_file, title=title,
                      rpm=main["rot_rpm"] * main["rpm_mult"], radius=main["radius"],
                      hub_radius=main["hub_rad"], precone=main["precone"],
                      pitch=main["bl_thp"], columns=columns)


def _hingeless_columns(deck: BModesDeck) -> dict[str, list[float]]:
    """The deck's stations as hingeless SI columns (the conventions of the module)."""
    where = str(deck.sections_file)
    c = deck.columns
    loc = c["sec_loc"]
    if abs(loc[0]) > 1e-9 or abs(loc[-1] - 1.0) > 1e-9:
        raise ParameterError(f"{where}: sec_loc must run from 0 (the hub) to 1 (the tip), got "
                             f"{loc[0]:g} to {loc[-1]:g}")
    for k, (structural, inertial) in enumerate(zip(c["str_tw"], c["tw_iner"])):
        if abs(structural - inertial) > 1e-9 * max(1.0, abs(structural)):
            raise ParameterError(
                f"{where}: tw_iner at station {k + 1} is {inertial:g} deg, str_tw "
                f"{structural:g} deg: hingeless has one principal-axis angle for the "
                "stiffness and the inertia (give tw_iner = str_tw)")
    for k, value in enumerate(c["sc_offst"]):
        if value != 0.0:
            raise ParameterError(
                f"{where}: sc_offst at station {k + 1} is {value:g} m: a shear-centre offset "
                "from the reference axis cannot be represented (the reference axis is "
                "hingeless's elastic axis)")
    for k, value in enumerate(c["mass_den"]):
        if not value > 0.0:
            raise ParameterError(f"{where}: mass_den at station {k + 1} must be > 0 kg/m, "
                                 f"got {value:g}")
    for name in ("flp_iner", "edge_iner"):
        for k, value in enumerate(c[name]):
            if value < 0.0:
                raise ParameterError(f"{where}: {name} at station {k + 1} must be >= 0 kg m, "
                                     f"got {value:g}")
    span = deck.radius - deck.hub_radius
    columns = {
        "r": [deck.hub_radius + s * span for s in loc[:-1]] + [deck.radius],
        "mass": list(c["mass_den"]),
        "flap_stiffness": list(c["flp_stff"]),
        "lag_stiffness": list(c["edge_stff"]),
        "torsion_stiffness": list(c["tor_stff"]),
        "mass_radius_flap": [math.sqrt(i / m) for i, m in zip(c["flp_iner"], c["mass_den"])],
        "mass_radius_lag": [math.sqrt(i / m) for i, m in zip(c["edge_iner"], c["mass_den"])],
        "twist": [-math.radians(value) for value in c["str_tw"]],
        "cg_offset": [-value for value in c["cg_offst"]],
    }
    if any(value != 0.0 for value in c["tc_offst"]):  # docs/theory.md §16.8
        columns["tension_offset"] = [-value for value in c["tc_offst"]]
        # the edgewise stiffness about the tension centre: the parallel-axis share
        columns["lag_stiffness"] = [ei - ea * e * e for ei, ea, e in
                                    zip(c["edge_stff"], c["axial_stff"], c["tc_offst"])]
        for k, value in enumerate(columns["lag_stiffness"]):
            if not value > 0.0:
                raise ParameterError(
                    f"{where}: edge_stff - axial_stff tc_offst^2 at station {k + 1} is "
                    f"{value:g} N m^2: the edgewise stiffness about the tension centre must "
                    "be > 0")
    return columns


def bmodes_case_files(deck: BModesDeck, csv_name: str, *, blades: int = 3,
                      rpm: float | None = None, name: str | None = None) -> tuple[str, str]:
    """The texts of a case file and its section table for a BModes deck.

    Parameters
    ----------
    deck : BModesDeck
    csv_name : str
        The section table's file name as the case file names it (``sections = "..."``).
    blades : int, default 3
        Number of blades (a deck has none; in vacuo it changes nothing) [-].
    rpm : float or None, default None
        Rotor speed to write instead of the deck's [rev/min]; 0 (or a deck at rest) is
        the blade at rest.
    name : str or None, default None
        The case's name; the deck's title by default.

    Returns
    -------
    toml_text, csv_text : str

    Raises
    ------
    hingeless.errors.ParameterError
        What a hingeless case cannot represent; the message names the file, the column and
        the station.
    """
    rotor, columns = bmodes_case_tables(deck, blades=blades, rpm=rpm)
    speed = rotor["rpm"]
    header = list(columns)
    rows = [",".join(header)]
    for k in range(len(columns["r"])):
        rows.append(",".join(repr(float(columns[column][k])) for column in header))
    title = name or deck.title or deck.main_file.stem
    lines = [f"# Converted from the BModes deck {deck.main_file.name} "
             f"(sections {deck.sections_file.name}) by hingeless convert bmodes.",
             "# Conventions applied:"]
    lines += [f"#   {text}" for text in CONVENTIONS]
    if deck.pitch != 0.0:
        lines.append(f"# The deck's bl_thp = {deck.pitch!r} deg is not written: give the pitch "
                     "as the analysis's theta.")
    lines += [f"name = {_quoted(title)}", f"sections = {_quoted(csv_name)}", "", "[rotor]",
              f"radius = {deck.radius!r}", f"rpm = {speed!r}", f"blades = {blades}",
              "air_density = 0.0", f"precone = {math.radians(deck.precone)!r}",
              f"root_cutout = {deck.hub_radius!r}"]
    return "\n".join(lines) + "\n", "\n".join(rows) + "\n"


def check_rpm(rpm, name: str = "rpm") -> float:
    """A rotor speed given instead of the deck's: a finite number >= 0 [rev/min] (0: the
    blade at rest), else a ParameterError naming ``name`` (``--rpm`` from the command line,
    checked before the deck is read)."""
    speed = float(rpm)
    if not (math.isfinite(speed) and speed >= 0.0):
        raise ParameterError(f"{name} must be a finite number >= 0 [rev/min] (0: the blade "
                             f"at rest), got {speed:g}")
    return speed


def bmodes_case_tables(deck: BModesDeck, *, blades: int = 3, rpm: float | None = None
                       ) -> tuple[dict, dict]:
    """The ``[rotor]`` table and the section columns (SI) of a case for a BModes deck.

    Parameters
    ----------
    deck : BModesDeck
    blades : int, default 3
        Number of blades (a deck has none; in vacuo it changes nothing) [-].
    rpm : float or None, default None
        Rotor speed instead of the deck's [rev/min]; 0 (or a deck at rest, ``rot_rpm`` 0)
        is the blade at rest, whose frequencies are given in Hz.

    Returns
    -------
    rotor : dict
        ``radius``, ``rpm``, ``blades``, ``air_density`` (0), ``precone`` [rad],
        ``root_cutout`` (the hub radius) [SI].
    columns : dict
        The section table's columns (:data:`CONVENTIONS`) [SI].

    Raises
    ------
    hingeless.errors.ParameterError
        A negative speed (``rpm`` given: also not finite), or what a hingeless case
        cannot represent; the message names the file, the column and the station.
    """
    speed = deck.rpm if rpm is None else check_rpm(rpm)
    if not speed >= 0.0:
        raise ParameterError(
            f"{deck.main_file}: rot_rpm * rpm_mult = {speed:g}: the rotor speed must be >= 0 "
            "rev/min (0: the blade at rest)")
    rotor = {"radius": deck.radius, "rpm": speed, "blades": blades, "air_density": 0.0,
             "precone": math.radians(deck.precone), "root_cutout": deck.hub_radius}
    return rotor, _hingeless_columns(deck)


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def convert_bmodes(path, out=None, *, blades: int = 3, rpm: float | None = None
                   ) -> tuple[Path, Path]:
    """Write the case file and section table of a BModes deck; return their paths.

    Parameters
    ----------
    path : str or os.PathLike
        The deck's main file (``.bmi``).
    out : str or os.PathLike or None, default None
        The case file to write (``.toml``); by default the main file's name with ``.toml``
        in the current folder. The section table goes beside it, ``<stem>-sections.csv``.
    blades, rpm
        As :func:`bmodes_case_files`.

    Returns
    -------
    case_file, csv_file : pathlib.Path

    Raises
    ------
    hingeless.errors.CaseFileError
        A deck that cannot be read, or a file that cannot be written.
    hingeless.errors.ParameterError
        What a hingeless case cannot represent.
    """
    deck = read_bmodes(path)
    case_file = Path(out) if out is not None else Path(Path(path).stem + ".toml")
    csv_file = case_file.with_name(case_file.stem + "-sections.csv")
    toml_text, csv_text = bmodes_case_files(deck, csv_file.name, blades=blades, rpm=rpm)
    try:
        csv_file.write_text(csv_text, encoding="utf-8")
        case_file.write_text(toml_text, encoding="utf-8")
    except OSError as exc:
        raise CaseFileError(f"cannot write '{exc.filename}': {exc.strerror}") from None
    return case_file, csv_file
