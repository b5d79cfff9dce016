"""The wording of a refused ``hingeless sweep --resume``: a store or file made by a different
sweep (:class:`hingeless.errors.DifferentSweepError`), told by the options and files that
differ (``--set kappa``, ``soft.toml [sweep]``) and what resumes it, not by the keys of the
stored specification (``case.kappa``).

The one table of which option gives which entry is the store's
(:data:`hingeless.studies.store.OPTIONS_OF`); where the stored sweep's grid and θ axis were
given is the store's record (:attr:`hingeless.errors.DifferentSweepError.made_with`); where
this command line's were given is :class:`Given`, made by ``hingeless sweep``
(:mod:`hingeless.interfaces.cli_sweep`).
"""

from __future__ import annotations

import json
from typing import NamedTuple

from hingeless.errors import DifferentSweepError
from hingeless.model.parameters import load_case_file

__all__ = ["Given", "different_sweep"]


class Given(NamedTuple):
    """Where the sweep's specification came from on this command line."""

    case: str  # --case as typed
    case_file: bool  # --case is a file (else a built-in case)
    settings: set  # the fields given with --set
    model: bool  # --model given
    vacuum: bool  # --vacuum given
    grid: str  # "--grid", "[sweep]" (the case file's table) or "none" (no axis)
    theta: str  # "--theta", "[sweep]" (the table's theta) or "default"


def _value(value) -> str:
    """A specification's value as it is typed on the command line."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _values(name, values) -> str:
    """A grid axis (or the θ axis) in a few words: its values, or their count and ends."""
    if values is None:
        return "not given"
    values = list(values)
    if len(values) <= 3:
        return f"{name}={','.join(_value(v) for v in values)}"
    return f"{name} ({len(values)} values, {_value(values[0])} to {_value(values[-1])})"


def _axes(axes) -> str:
    if axes is None:
        return "not given"
    return " × ".join(_values(name, values) for name, values in axes) or "no axis"


def _pair(stored, current, show=_value) -> tuple:
    return tuple("not given" if v is None else show(v) for v in (stored, current))


def _table_entries(case_file: str) -> dict:
    """The axes (``"axes"``) and θ axis (``"theta"``) of ``case_file``'s [sweep] table as a
    sweep's specification stores them (``[[name, values], ...]``, ``[θ, ...]``), those it
    has; {} where it has none or they cannot be read (read only to tell where a refused
    ``--resume``'s grid came from when its store did not record it)."""
    from hingeless.errors import HingelessError
    from hingeless.studies.grid import grid_from_table

    try:
        table = load_case_file(case_file)[1]
    except (HingelessError, OSError):
        return {}
    found = {}
    # Each apart: a critical sweep's theta is its search range ("0:0.5"), not a θ axis,
    # and does not hide the table's axes.
    for key, part in (("axes", {k: v for k, v in table.items() if k != "theta"}),
                      ("theta", {k: v for k, v in table.items() if k == "theta"})):
        try:
            axes, theta = grid_from_table(part, f"{case_file} [sweep]") if part else ([], None)
        except HingelessError:
            continue
        if axes:
            found["axes"] = [[axis.name, list(axis.values)] for axis in axes]
        if theta is not None:
            found["theta"] = list(theta)
    return found


def _source_difference(key, stored, current, there_from, given: Given,
                       other_case: bool = False):
    """(What differs, what resumes it) of the grid (``key`` ``"axes"``) or the θ axis
    (``"theta"``), by where each was given: the option (``--grid``, ``--theta``), the case
    file's [sweep] table, or neither (no axis, the default θ). ``there_from`` is where the
    stored sweep's was given, as its store recorded it, or None where it did not (a
    finished file, an older store): then the table is read to tell. ``other_case``: the
    stored sweep was made from another case than the one typed now, so its table is not
    that file's (it is named "the case file's [sweep]", and the file now is not read for
    it)."""
    from hingeless.studies.store import describe_difference, options_of

    option = options_of(key)[0]
    case_file = given.case if given.case_file else None
    table = ("the case file's [sweep]" if other_case
             else f"{case_file or 'the case file'} [sweep]")
    here_from = given.grid if key == "axes" else given.theta
    show = _axes if key == "axes" else (lambda v: _values("theta", v))
    there, here = _pair(stored, current, show)

    def table_unchanged():  # the table's entry as it is now, the stored sweep's
        return (bool(case_file) and not other_case and stored is not None
                and _table_entries(case_file).get(key) == list(stored))

    if there_from is None:  # not recorded: the table as it is now tells one case
        if here_from == option and table_unchanged():
            there_from = "[sweep]"
        elif here_from == option or not case_file:
            there_from = option
        else:  # the table here, and the option or the table there: both are named
            return (f"{table}: {there} there, {here} here",
                    f"{table} as it was (or the {option} it was made with)")
    name = {option: option, "[sweep]": table, "none": "no grid",
            "default": "the default theta"}
    if there_from == here_from:
        if there_from == "[sweep]":
            return f"{table}: {there} there, {here} here", f"{table} as it was"
        if there == here and key == "axes":  # alike in a few words: where they first differ
            return describe_difference({key: stored}, {key: current}).replace(
                key, option, 1), f"the same {option}"
        return f"{name.get(there_from, there_from)}: {there} there, {here} here", (
            f"the same {option}" if there_from == option else None)
    what = (f"{name.get(there_from, there_from)} there ({there}), "
            f"{name.get(here_from, here_from)} here ({here})")
    if there_from == option:
        return what, f"the same {option}"
    if there_from == "[sweep]":
        if here_from != option:  # the table here has lost the entry
            return what, f"{table} as it was"
        return what, f"no {option}" + ("" if table_unchanged() else f" and {table} as it was")
    if here_from == option:  # none or the default there
        return what, f"no {option}"
    return what, f"{table} without {'its axes' if key == 'axes' else 'theta'}"


def _difference(key, stored, current, given: Given, made_with=None, other_case=False):
    """(What differs, in the command line's terms; what to give to resume it, or None).
    ``made_with``: where the stored sweep's grid and θ axis were given, as its store
    recorded it (:attr:`hingeless.errors.DifferentSweepError.made_with`); ``other_case``:
    the stored sweep's case is another than the one typed now (:func:`_source_difference`)."""
    from hingeless.studies.store import options_of

    made_with = made_with or {}
    case_file = given.case if given.case_file else None
    option = options_of(key)[0]
    if key == "kind":
        if stored == "critical":
            return f"{option}: given there, not here", option
        return f"{option}: given here, not there", f"no {option}"
    if key in ("axes", "theta"):
        return _source_difference(key, stored, current,
                                  made_with.get("grid" if key == "axes" else "theta"), given,
                                  other_case)
    if key == "theta_range":  # the search range: --theta, the table's theta or the default
        there, here = _pair(stored, current, lambda v: ":".join(_value(x) for x in v))
        there_from, here_from = made_with.get("theta"), given.theta
        # "no --theta" resumes the default only where --theta gave this one (not a table's)
        remedy = (f"no {option}" if there_from == "default" and here_from == option
                  else f"{option} {there}")
        if there_from is None or there_from == here_from == option:
            return f"{option} {there} there, {here} here", remedy
        table = ("the case file's [sweep]" if other_case
                 else f"{case_file or 'the case file'} [sweep]")
        place = {option: option, "[sweep]": f"{table} theta", "default": "the default"}
        return f"{place[there_from]} {there} there, {place[here_from]} {here} here", remedy
    if key in ("chunk_points", "band", "min_growth", "scan_stride"):
        show = (lambda v: ":".join(_value(x) for x in v)) if key == "band" else _value
        there, here = _pair(stored, current, show)
        return (f"{option} {there} there, {here} here",
                f"no {option}" if stored is None else f"{option} {there}")
    if key == "case.name":
        return (f"{option}: the case {_value(stored)} there, {_value(current)} here",
                f"the same {option}")
    if key.startswith("case."):
        field = key.split(".")[1]
        there, here = _pair(stored, current)
        options = options_of(key)
        setting = options[-1]  # --set FIELD, or --case for a table
        if setting == "--case":  # tables: a case file alone gives them
            return (f"the {field} table of {case_file or given.case} differs",
                    f"{case_file or 'the case file'} as it was")
        if field == "model" and given.model:
            return f"{option} {there} there, {here} here", f"{option} {there}"
        if field == "lock_number" and given.vacuum:
            return f"{option}: lock_number {there} there, {here} here", f"no {option}"
        if field in given.settings:
            return f"{setting} {there} there, {here} here", f"{setting}={there}"
        source = case_file or f"the case {given.case}"
        remedy = f"{setting}={there}"
        if field == "model":  # the option that sets it, whichever gave it there
            remedy = f"{option} {there}"
        elif field == "lock_number" and stored == 0:
            remedy = option
        elif case_file:
            remedy = f"{case_file} as it was (or {remedy})"
        return f"{source}: {field} {there} there, {here} here", remedy
    there, here = _pair(stored, current)
    return f"{key} {there} there, {here} here", None


def different_sweep(error: DifferentSweepError, given: Given, limit: int = 3) -> str:
    """The refusal of ``--resume`` onto another sweep's store or file, naming the options
    and case file that differ (``--set kappa``, ``soft.toml``) and what resumes it, not the
    keys of the stored specification (``case.kappa``)."""
    from hingeless.studies.store import differences

    found = differences(error.stored, error.current)
    keys = [key for key, _, _ in found]
    if not found or "hingeless_version" in keys:  # the store's own advice says it all
        return str(error)
    if keys == ["chunk_points"]:
        what, _ = _difference("chunk_points", *found[0][1:], given, error.made_with)
        return (f"cannot resume: {error.found} a different sweep ({what}); add --chunk-size "
                f"{_value(found[0][1])} to resume it")
    # With others, chunk_points is the default that follows the grid, not an option given.
    found = [item for item in found if item[0] != "chunk_points"]
    if "kind" in keys:  # the θ axis and the search's options follow from --critical
        found = [item for item in found if item[0] not in ("theta", "theta_range")]
    other_case = "case.name" in keys  # its grid's table was another file's
    told = [_difference(key, stored, current, given, error.made_with, other_case)
            for key, stored, current in found]
    whats = [what for what, _ in told[:limit]]
    if len(told) > limit:
        whats.append(f"and {len(told) - limit} more")
    remedies = []
    for _, remedy in told:
        if remedy is not None and remedy not in remedies:
            remedies.append(remedy)
    if len(told) > limit or not remedies:
        advice = "the case and options it was made with"
    else:
        advice = ", ".join(remedies[:-1]) + " and " + remedies[-1] if len(remedies) > 1 \
            else remedies[0]
    return (f"cannot resume: {error.found} a different sweep ({'; '.join(whats)}); to resume "
            f"it give {advice}, or choose another --out")
