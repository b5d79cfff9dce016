"""``hingeless convert``: blade decks of other programs turned into hingeless case files.

``hingeless convert bmodes FILE.bmi [--out CASE.toml]`` reads a BModes/pyBModes main file
and the section-property file it names (:mod:`hingeless.model.bmodes`), writes a case file
in SI units and its section table beside it (``<stem>-sections.csv``), checks that the case
loads, and prints the files written and the conventions applied. What a hingeless case
cannot represent (a tip mass, a tower, shear- or tension-centre offsets, ...) is the usual
one-line error naming the file, the column and the station, with exit status 2.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from hingeless.interfaces.cli_output import _out, _reported_errors
from hingeless.errors import HingelessError, ParameterError
from hingeless.model.bmodes import CONVENTIONS, check_rpm, convert_bmodes
from hingeless.model.dimensional import MAX_CASE_BLADES
from hingeless.model.parameters import load_case
from hingeless.validation import check_output_file, check_suffix

__all__ = ["convert_app"]

convert_app = typer.Typer(
    help="Convert a blade deck of another program into a hingeless case file (SI units).",
    no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
    rich_markup_mode=None, context_settings={"help_option_names": ["-h", "--help"]})


@convert_app.command("bmodes")
def bmodes_command(
    deck: Annotated[Path, typer.Argument(
        metavar="FILE.bmi",
        help="The BModes/pyBModes main file (.bmi); its section-property file is read from "
             "the name it gives, relative to its folder.")],
    out: Annotated[str | None, typer.Option(
        "--out", metavar="CASE.toml",
        help="The case file to write (.toml); default: the deck's name with .toml in the "
             "current folder. The section table goes beside it, <stem>-sections.csv.")
    ] = None,
    blades: Annotated[int, typer.Option(
        "--blades", metavar="N",
        help="Number of blades, 1 to 20 (a deck has none; in vacuo it changes nothing).")
    ] = 3,
    rpm: Annotated[float | None, typer.Option(
        "--rpm", metavar="RPM",
        help="Rotor speed to write instead of the deck's [rev/min] (a deck at rest, "
             "rot_rpm = 0, converts to rpm = 0: the blade at rest, its frequencies in "
             "Hz).")] = None,
) -> None:
    """Convert a BModes blade deck into a hingeless case in SI units (in vacuo).

    Prints the files written and every convention applied (stations, mass radii, twist
    and offset signs, hub radius as the root cutout, what is not used)."""
    with _reported_errors():
        # The options typed, before the deck is read (not as the written case's keys).
        if not 1 <= blades <= MAX_CASE_BLADES:
            raise ParameterError(f"--blades must be an integer from 1 to {MAX_CASE_BLADES}, "
                                 f"got {blades}")
        if rpm is not None:
            check_rpm(rpm, "--rpm")
        if out is not None:  # as typed: "case.toml/" is refused; a folder before a suffix
            target = check_output_file(out, "--out")
            check_suffix(out, (".toml",), "--out")  # the case file
            out = target
        case_file, csv_file = convert_bmodes(deck, out, blades=blades, rpm=rpm)
        try:
            case = load_case(case_file)
        except HingelessError:
            case_file.unlink(missing_ok=True)
            csv_file.unlink(missing_ok=True)
            raise
        stations = len(case.blade.sections.r) if case.blade.sections is not None else 2
        _out(f"wrote {case_file} and {csv_file} ({stations} stations, R = "
             f"{case.rotor.radius:g} m, {case.rotor.rpm:g} rpm, in vacuo)")
        _out("conventions applied:")
        for line in CONVENTIONS:
            _out(f"  {line}")
