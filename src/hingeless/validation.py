"""Checks of a user's input that come before a computation, and of a result's validity.

* Arguments of the Python API (:func:`check_theta`, :func:`check_thetas`,
  :func:`check_theta_range`, :func:`check_segments`, :func:`check_disturbance`): a bad one raises
  :class:`hingeless.errors.ParameterError` naming the argument, as the command line does.
* Output paths (:func:`check_output_file`, :func:`check_output_directory`,
  :func:`check_netcdf_file`, :func:`check_plot_file`, :func:`check_suffix`): checked before
  a long computation, so a result is never computed only to be lost.
* Local workers (:func:`capped_workers`): never more processes than tasks.
* The model's range of validity (:data:`VALIDITY_LIMITS`, :func:`validity_problems`): the
  moderate-deflection equations hold for small slopes and twists; an equilibrium beyond
  these tip deflections is flagged (it is still returned: the limits are not sharp).
* The model choice (:func:`check_model_settings`, :func:`check_given_settings`,
  :func:`check_vacuum`): rigid-blade-only parameters with the elastic blade, parameters
  given explicitly that the rigid blade ignores, a Lock number given with ``vacuum``.
(The plausibility of a case, which needs an analysis, is
:func:`hingeless.analyses.plausibility.plausibility_warnings`.)

Nothing here prints.
"""

from __future__ import annotations

import math
import numbers
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hingeless.errors import ParameterError

__all__ = [
    "VALIDITY_LIMITS",
    "check_theta",
    "check_thetas",
    "check_theta_range",
    "check_segments",
    "check_disturbance",
    "check_output_file",
    "ends_in_separator",
    "NETCDF_SUFFIX",
    "PLOT_SUFFIXES",
    "check_suffix",
    "check_plot_file",
    "check_netcdf_file",
    "check_output_directory",
    "capped_workers",
    "validity_problems",
    "outside_validity",
    "check_model_settings",
    "check_given_settings",
    "check_vacuum",
]

#: Largest tip deflections of an equilibrium inside the model's range of validity:
#: |w| and |v| at the tip [R] and |φ| at the tip [rad]. The moderate-deflection equations
#: keep terms to second order in the slopes and the twist (docs/theory.md); beyond about
#: 0.2 R of tip bending (slopes near 0.3) and 0.3 rad of twist the neglected terms are no
#: longer small.
VALIDITY_LIMITS: dict[str, float] = {"w": 0.2, "v": 0.2, "phi": 0.3}

_UNITS = {"w": "R", "v": "R", "phi": "rad"}
_MAX_THETAS = 10_000


def _is_real(value: Any) -> bool:
    return (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and type(value).__name__ not in ("bool_", "bool"))


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def check_theta(value: Any, name: str = "theta") -> float:
    """A collective pitch [rad]: a finite real number (not a string, a list or a bool).

    Raises
    ------
    ParameterError
        Naming ``name``.
    """
    if _is_real(value):
        try:
            number = float(value)
        except (OverflowError, TypeError, ValueError):
            number = math.nan
        if math.isfinite(number):
            return number
    raise ParameterError(f"{name} must be a finite number (the collective pitch in rad), "
                         f"got {_show(value)}")


def check_thetas(values: Any, name: str = "thetas") -> list[float]:
    """Pitch angles [rad]: one finite number or a non-empty 1-D sequence of them."""
    if _is_real(values):
        return [check_theta(values, name)]
    shape = getattr(values, "shape", None)
    if isinstance(values, (str, bytes, Mapping)) or not (
            isinstance(values, Sequence) or shape is not None):
        raise ParameterError(f"{name} must be a number or a sequence of finite numbers "
                             f"(collective pitch in rad), got {_show(values)}")
    if shape is not None and len(shape) != 1:
        if len(shape) == 0:
            return [check_theta(values[()], name)]
        raise ParameterError(f"{name} must be one-dimensional, got an array of shape "
                             f"{tuple(shape)}")
    items = list(values)
    if not items:
        raise ParameterError(f"{name} must hold at least one pitch angle, got an empty "
                             "sequence")
    if len(items) > _MAX_THETAS:
        raise ParameterError(f"{name} may hold at most {_MAX_THETAS} pitch angles, got "
                             f"{len(items)}")
    out = []
    for index, item in enumerate(items):
        if not _is_real(item) or not math.isfinite(float(item)):
            raise ParameterError(f"{name}[{index}] must be a finite number (rad), got "
                                 f"{_show(item)}")
        out.append(float(item))
    return out


def check_segments(value: Any, name: str = "segments") -> int | None:
    """The number of segments of a θ sweep: None (the default rule) or an integer >= 1."""
    if value is None:
        return None
    if isinstance(value, numbers.Integral) and not _is_bool_like(value) and int(value) >= 1:
        return int(value)
    raise ParameterError(f"{name} must be None (about one segment per six points) or an "
                         f"integer >= 1 (1: point after point), got {_show(value)}")


def _is_bool_like(value: Any) -> bool:
    return isinstance(value, bool) or type(value).__name__ in ("bool_", "bool")


def check_theta_range(start: Any, stop: Any) -> tuple[float, float]:
    """A search range of the pitch: finite ``start < stop`` [rad]."""
    start = check_theta(start, "start")
    stop = check_theta(stop, "stop")
    if not start < stop:
        raise ParameterError(f"the pitch range must have start < stop, got start {start:g} "
                             f">= stop {stop:g}")
    return start, stop


def check_disturbance(disturbance: Any) -> dict | None:
    """A disturbance: None or a mapping of names (str) to finite numbers.

    The names themselves are checked against the equations by
    :func:`hingeless.analyses.response.disturbance_state`.
    """
    if disturbance is None:
        return None
    if not isinstance(disturbance, Mapping):
        raise ParameterError(
            "disturbance must be a mapping of names to numbers, e.g. {'tip_lag': 0.001}, "
            f"got {_show(disturbance)}")
    out = {}
    for name, value in disturbance.items():
        if not isinstance(name, str):
            raise ParameterError(f"disturbance names must be strings, got {_show(name)}")
        if not _is_real(value) or not math.isfinite(float(value)):
            raise ParameterError(f"disturbance {name} must be a finite number, got "
                                 f"{_show(value)}")
        out[name] = float(value)
    return out


# --------------------------------------------------------------------------- output paths


def _probe_directory(directory: Path, option: str, target: Path) -> None:
    """Create and remove a file in ``directory``: the only check that is right as root."""
    try:
        handle, name = tempfile.mkstemp(prefix=".hingeless-probe-", dir=directory)
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ParameterError(f"{option}: cannot write {target}: directory {directory} is not "
                             f"writable ({reason})") from None
    os.close(handle)
    try:
        os.unlink(name)
    except OSError:  # pragma: no cover - we just made it
        pass


def ends_in_separator(path: Any) -> bool:
    """Whether the text of a path ends in a path separator (``/``, or ``\\`` on Windows),
    which names a folder: ``Path`` drops it (``Path("adir.nc/")`` is ``Path("adir.nc")``),
    so only the text as given (a ``str``) can tell."""
    separators = tuple(sep for sep in (os.sep, os.altsep) if sep)
    return isinstance(path, str) and path.endswith(separators)


def check_output_file(path: Any, option: str = "output", *, overwrite: bool = True) -> Path:
    """Check that a file can be written at ``path`` before anything is computed.

    Parameters
    ----------
    path : str or os.PathLike
        The path; the command line passes the text as typed (a ``str``), so that a
        trailing separator is seen (:func:`ends_in_separator`).
    option : str
        The option or argument named in the message (e.g. ``"--output"``).
    overwrite : bool
        Whether an existing file may be replaced.

    Returns
    -------
    Path

    Raises
    ------
    ParameterError
        If the path is empty, ends in a path separator or in ``.`` or ``..`` (of a folder),
        or names a directory, its parent does not exist or is not a directory, the
        directory is not writable (checked with a probe file), or the file exists and
        ``overwrite`` is False.
    """
    target = Path(path)
    # The text's last part too: Path("adir.nc/.") is Path("adir.nc"), which would be written.
    if str(path) == "" or target.name in ("", ".", "..") \
            or os.path.basename(os.fspath(path)) in (".", ".."):
        raise ParameterError(f"{option} must be the path of a file, got {str(path)!r}")
    if ends_in_separator(path):  # Path("adir.nc/") is Path("adir.nc"): check the text
        raise ParameterError(f"{option} must be the path of a file, got {str(path)!r}, which "
                             "ends in a path separator (the name of a folder)")
    if target.is_dir():
        raise ParameterError(f"{option}: {target} is a directory; give the path of a file")
    parent = target.parent
    if not parent.exists():
        raise ParameterError(f"{option}: cannot write {target}: directory {parent} does not "
                             "exist")
    if not parent.is_dir():
        raise ParameterError(f"{option}: cannot write {target}: {parent} is not a directory")
    if target.exists():
        if not overwrite:
            raise ParameterError(f"{option}: {target} exists; remove it or choose another path")
        if not os.access(target, os.W_OK):
            raise ParameterError(f"{option}: cannot write {target}: the file is read-only")
    _probe_directory(parent, option, target)
    return target


NETCDF_SUFFIX = ".nc"
"""The suffix of every NetCDF file a command writes (``--out``; any case of its letters)."""

PLOT_SUFFIXES = (".png", ".svg", ".pdf")
"""The suffixes of a figure a command draws (``--plot``, ``--plot-shape``; any case)."""


def check_suffix(path: Any, allowed, option: str) -> str:
    """The suffix of ``path`` in lower case, if it is one of ``allowed``; else a one-line
    ParameterError naming ``option`` and what is allowed (the rule of every option whose
    file's kind its suffix says)."""
    suffix = Path(path).suffix.lower()
    if suffix not in allowed:
        raise ParameterError(f"{option} must end in {', '.join(allowed)}, got {str(path)!r}")
    return suffix


def check_plot_file(path: Any, option: str = "--plot") -> Path:
    """Check that ``path`` names a figure (:data:`PLOT_SUFFIXES`) that can be written
    (:func:`check_output_file`, checked first, as :func:`check_netcdf_file` does: a folder
    is named as such, not by its suffix), before anything is computed."""
    target = check_output_file(path, option)
    check_suffix(path, PLOT_SUFFIXES, option)
    return target


def check_netcdf_file(path: Any, option: str = "--out") -> Path:
    """Check that ``path`` names a NetCDF file (``.nc``) that can be written, before anything
    is computed: the one rule of every ``--out`` that writes NetCDF (``sweep``, ``rotor
    --grid``, ``campbell``), so that ``--out map.csv`` is not a NetCDF file under another
    name.

    Parameters
    ----------
    path : str or os.PathLike
    option : str
        The option named in the message [-].

    Returns
    -------
    Path

    Raises
    ------
    ParameterError
        As :func:`check_output_file` (checked first), or if the name does not end in
        ``.nc``.
    """
    target = check_output_file(path, option)  # a folder is named as such, not by its suffix
    if target.suffix.lower() != NETCDF_SUFFIX:  # '.nc' alone is a name without a suffix
        bare = " after a name, e.g. sweep.nc" if target.name.lower() == NETCDF_SUFFIX else ""
        raise ParameterError(f"{option} must end in {NETCDF_SUFFIX} (a NetCDF file){bare}, got"
                             f" {str(path)!r}")
    return target


def check_output_directory(path: Any, option: str = "output", *,
                           overwrite: bool = False) -> Path:
    """Check that a folder can be created (or written) at ``path``.

    An existing empty folder is fine; an existing folder with files in it only with
    ``overwrite``; a file at ``path`` never.

    Raises
    ------
    ParameterError
    """
    target = Path(path)
    if str(path) == "":
        raise ParameterError(f"{option} must be the path of a folder, got ''")
    if target.exists():
        if not target.is_dir():
            raise ParameterError(f"{option}: {target} exists and is not a folder; give the "
                                 "path of a folder")
        if not overwrite and any(target.iterdir()):
            raise ParameterError(f"{option}: folder {target} exists and is not empty; add "
                                 "--overwrite to replace its files, or choose another folder")
        _probe_directory(target, option, target)
        return target
    ancestor = target.parent
    while not ancestor.exists():
        if ancestor.parent == ancestor:
            break
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ParameterError(f"{option}: cannot create {target}: {ancestor} is not a "
                             "directory")
    _probe_directory(ancestor, option, target)
    return target


# --------------------------------------------------------------------------- workers


def capped_workers(workers: int, tasks: int) -> int:
    """Local worker processes for ``tasks`` tasks: at most one per task, at least one."""
    return max(1, min(int(workers), int(tasks)))


# --------------------------------------------------------------------------- validity


def validity_problems(tip_flap: float, tip_lag: float, tip_twist: float) -> list[str]:
    """What lies outside :data:`VALIDITY_LIMITS` for one equilibrium's tip deflections.

    Returns
    -------
    list of str
        E.g. ``["|tip v| = 0.38 R > 0.2 R"]``; empty inside the range.
    """
    problems = []
    for key, value in (("w", tip_flap), ("v", tip_lag), ("phi", tip_twist)):
        limit = VALIDITY_LIMITS[key]
        value = float(value)
        if not math.isfinite(value) or abs(value) > limit:
            unit = _UNITS[key]
            problems.append(f"|tip {key}| = {abs(value):.3g} {unit} > {limit:g} {unit}")
    return problems


def outside_validity(tip_flap, tip_lag, tip_twist):
    """Elementwise flag: any tip deflection beyond :data:`VALIDITY_LIMITS` (NaN is not
    flagged: a point not solved is not a deflection)."""
    import numpy as np

    w, v, phi = (np.abs(np.asarray(a, dtype=float)) for a in (tip_flap, tip_lag, tip_twist))
    with np.errstate(invalid="ignore"):
        return (w > VALIDITY_LIMITS["w"]) | (v > VALIDITY_LIMITS["v"]) | \
            (phi > VALIDITY_LIMITS["phi"])


def validity_note(thetas: Sequence[float], states) -> str | None:
    """One line about the equilibria outside the range of validity, or None."""
    bad = [(theta, validity_problems(s.tip_flap, s.tip_lag, s.tip_twist))
           for theta, s in zip(thetas, states)]
    bad = [(theta, p) for theta, p in bad if p]
    if not bad:
        return None
    theta, problems = bad[0]
    where = (f"the equilibrium at theta = {theta:g} rad is" if len(bad) == 1 else
             f"the equilibria at {len(bad)} pitch angles (the first at theta = {theta:g} "
             "rad) are")
    limits = ", ".join(f"|{k}| <= {v:g} {_UNITS[k]}" for k, v in VALIDITY_LIMITS.items())
    return (f"{where} outside the model's range of validity "
            f"({'; '.join(problems)}; the moderate-deflection equations hold for tip "
            f"{limits}): treat the result with caution")


def check_model_settings(case) -> None:
    """Reject parameters that the case's blade model does not use.

    ``flap_frequency`` and ``lag_frequency`` belong to the rigid blade (``model="rigid"``);
    with the elastic blade they would be ignored silently.
    """
    if case.options.model == "elastic":
        given = [name for name in ("flap_frequency", "lag_frequency")
                 if getattr(case.blade, name) is not None]
        if given:
            raise ParameterError(
                f"{given[0]} is a parameter of the rigid-blade model; with model = "
                f"'elastic' the frequencies follow from lambda_flap, lambda_lag and kappa "
                f"(set model=rigid, or remove {given[0]})")


def check_given_settings(case, given, *, cli: bool = False) -> None:
    """Reject a parameter given explicitly that the case's blade model would ignore.

    ``given`` names the parameters set explicitly (the command line's ``--set`` keys, the
    keyword settings of the Python API); a case file's values do not count (a file written
    by :meth:`~hingeless.model.parameters.Case.to_toml` holds every parameter). The rigid
    flap-lag blade (``model="rigid"``) has no torsion, so it ignores ``kappa``; its springs
    are set by ``flap_frequency`` and ``lag_frequency``, derived from ``lambda_flap`` and
    ``lambda_lag`` only when they are None, so a stiffness beside its frequency is ignored.
    ``cli`` spells the parameter as the command line gives it (``--set kappa``).
    """
    if case.options.model != "rigid":
        return
    given = set(given)
    name = "--set {}".format if cli else "{}".format
    if "kappa" in given:
        raise ParameterError(
            f"{name('kappa')} has no effect with model = 'rigid' (the rigid flap-lag blade has "
            "no torsion); remove it, or use model=elastic")
    for stiffness, frequency in (("lambda_flap", "flap_frequency"),
                                 ("lambda_lag", "lag_frequency")):
        value = getattr(case.blade, frequency)
        if stiffness in given and value is not None:
            raise ParameterError(
                f"{name(stiffness)} has no effect with model = 'rigid' and {frequency} = "
                f"{value:g}: the rigid blade's spring is set by {frequency} (remove "
                f"{stiffness}, or set {frequency}=none to derive it from {stiffness})")


def check_vacuum(case, given, *, cli: bool = False) -> None:
    """Reject ``vacuum`` (Lock number 0) together with a Lock number > 0 given explicitly
    (``given`` as for :func:`check_given_settings`; ``case`` before the vacuum applies)."""
    if "lock_number" in given and case.blade.lock_number != 0.0:
        vacuum, lock = ("--vacuum", "--set lock_number") if cli else ("vacuum=True",
                                                                      "lock_number")
        raise ParameterError(
            f"{vacuum} (no aerodynamics, Lock number 0) conflicts with {lock}="
            f"{case.blade.lock_number:g}; give one of them")


def decimal_range(start: float, stop: float, count: int) -> list[float]:
    """COUNT evenly spaced values from START to STOP inclusive, as :func:`numpy.linspace`,
    except that a value within a few units in the last place of a short decimal (12
    significant digits) is that decimal: ``decimal_range(0.02, 0.2, 19)[1]`` is 0.03, not
    0.030000000000000002, so a coordinate can be selected by the value a person types
    (``ds.sel(lambda_lag=0.03)``); 0.6391304347826087 stays as it is."""
    import numpy as np

    out = []
    for value in np.linspace(start, stop, count):
        short = float(f"{value:.12g}")
        out.append(short if abs(short - value) <= 4 * np.spacing(abs(value)) else float(value))
    return out
