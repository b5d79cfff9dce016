"""The grid of a sweep: its axes (parsed from ``--grid`` or a ``[sweep]`` table, checked)
and the :class:`SweepSpec` that defines the sweep's result (the base case, the axes, the θ
axis or the θ_crit search, the chunks of grid points).

Everything here is checked before any point is solved; the grid points' cases come from
:meth:`SweepSpec.point_case`.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .. import resources
from .._version import __version__
from ..analyses.analysis import build_equations
from ..analyses.equilibrium import CONTINUATION_STEP, continuation_path
from ..analyses.critical import _check_filters
from ..analyses.scan import MAP_STRIDE
from ..errors import HingelessError, ParameterError
from ..model.parameters import BLADE_FIELDS, OPTIONS_FIELDS, Case, Options, parse_settings
from ..validation import decimal_range

__all__ = ["Axis", "SweepSpec", "parse_grid", "parse_grids", "grid_from_table", "make_spec",
           "check_chunk_points", "DEFAULT_THETA_RANGE", "PARAMETER_UNITS", "SPEED_AXIS",
           "LOCKSTEP_CHUNK", "CRITICAL_CHUNK", "SWITCH_OPTIONS", "MAX_SWEEP_POINTS",
           "chunk_bytes", "check_table_names"]

DEFAULT_THETA_RANGE = (0.0, 0.6)
"""Default search range of the critical pitch [rad]."""

GRID_FORMS = "NAME=START:STOP:COUNT or NAME=V1,V2,..."
_MAX_COUNT = 1_000_000
MAX_SWEEP_POINTS = 1_000_000
"""Grid points a sweep may have (a 1000 x 1000 map; the 100 x 100 θ_crit map took 27 s on 2
workers): a larger grid is refused before anything is laid out (two axes of 100,000 values
were 10^10 points, whose list of chunks alone never ended)."""
SWITCH_OPTIONS = tuple(f.name for f in fields(Options) if isinstance(f.default, bool))
"""The Options fields that are switches, true or false (``rotary_inertia``): an axis of
them is categorical, and a Dataset stores it as an int8 coordinate 1 (true) and 0 (false)
with CF ``flag_values`` / ``flag_meanings`` (NetCDF has no boolean type)."""
NAMED_OPTIONS = tuple(name for name in OPTIONS_FIELDS
                      if name != "modes" and name not in SWITCH_OPTIONS)
"""The Options fields whose values are names (an axis of them is categorical)."""

#: Unit and description of every parameter that can be a grid axis.
PARAMETER_UNITS: dict[str, tuple[str, str]] = {
    "lambda_flap": ("1", "flapwise bending stiffness EI_flap/(m Omega^2 R^4)"),
    "lambda_lag": ("1", "lead-lag bending stiffness EI_lag/(m Omega^2 R^4)"),
    "kappa": ("1", "torsional stiffness GJ/(m Omega^2 R^4)"),
    "precone": ("rad", "precone angle"),
    "coupling": ("1", "flap-lag structural coupling parameter Rbar"),
    "lock_number": ("1", "Lock number"),
    "solidity": ("1", "rotor solidity"),
    "chord": ("R", "chord c/R"),
    "lift_slope": ("1/rad", "lift-curve slope"),
    "drag_coefficient": ("1", "profile drag coefficient"),
    "gyration_radius": ("R", "mass radius of gyration k_m/R"),
    "trapeze_ratio": ("1", "tension-torsion coefficient (k_A/k_m)^2"),
    "gyration_ratio": ("1", "ratio k_m1/k_m2 of the principal mass radii of gyration"),
    "flap_frequency": ("per rev", "rotating flap frequency of the rigid-blade model"),
    "lag_frequency": ("per rev", "rotating lag frequency of the rigid-blade model"),
    "modes": ("1", "Galerkin modes in each of flap, lag and torsion"),
    "rotor_speed": ("1", "rotor speed Omega/Omega_0 as a fraction of the case's nominal speed"
                    " (frequencies and decay rates per rev of Omega_0)"),
    "aero": ("", "aerodynamic model"),
    "inflow": ("", "inflow model"),
    "torsion": ("", "torsion model"),
    "model": ("", "blade model"),
    "rotary_inertia": ("", "the sections' bending rotary inertia (1 true, 0 false)"),
}



# --------------------------------------------------------------------------- the grid


@dataclass(frozen=True)
class Axis:
    """One grid axis: a parameter name and its values.

    Attributes
    ----------
    name : str
        A :class:`~hingeless.model.parameters.Blade` or :class:`~hingeless.model.parameters.Options`
        field name.
    values : tuple
        Distinct values (floats; ints for ``modes``; names for the other options).
    """

    name: str
    values: tuple

    def __len__(self) -> int:
        return len(self.values)


def _grid_error(text: str, spec: str | None = None) -> ParameterError:
    where = f" (in {spec!r})" if spec else ""
    return ParameterError(f"--grid must be {GRID_FORMS}: {text}{where}")


#: The axis that is not a case field: the rotor speed as a fraction s = Ω/Ω₀ of the case's
#: nominal speed (:func:`hingeless.analyses.campbell_diagram.at_speed`).
SPEED_AXIS = "rotor_speed"


def _speed_values(values: Sequence, where: str) -> tuple:
    from ..analyses.campbell_diagram import MAX_SPEED

    if len(values) == 0:
        raise ParameterError(f"{where}: {SPEED_AXIS} has no values (an empty sweep)")
    out = []
    for value in values:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer,
                                                             np.floating)) \
                or not math.isfinite(float(value)) or not 0.0 < float(value) <= MAX_SPEED:
            raise ParameterError(
                f"{where}: {SPEED_AXIS} values are fractions Omega/Omega_0 of the case's "
                f"nominal rotor speed, > 0 and <= {MAX_SPEED:g}, got {value!r} (the blade at "
                "rest, 0, is in 'hingeless campbell')")
        out.append(float(value))
    if len(set(out)) != len(out):
        raise ParameterError(f"{where}: {SPEED_AXIS} has a value twice")
    return tuple(out)


def _check_axis_name(name: str, where: str) -> None:
    """Refuse a name that cannot be a grid axis (without looking at any value)."""
    if name == SPEED_AXIS:
        return
    if name == "name":
        raise ParameterError(f"{where}: the case name cannot be swept")
    if name == "sections":
        raise ParameterError(f"{where}: the section table cannot be swept (it is a table of "
                             "a case file: sweep one case file per table)")
    if name == "theta":
        raise ParameterError(f"{where}: sweep theta with --theta (or 'theta' in [sweep]),"
                             " not as a grid axis")
    if name not in BLADE_FIELDS + OPTIONS_FIELDS:
        # The same message as Case.replace, with the closest name.
        try:
            Case().replace(**{name: None})
        except ParameterError as exc:
            raise ParameterError(f"{where}: {exc}") from None


def _axis_values(name: str, values: Sequence, where: str) -> tuple:
    """Check and normalize the values of one axis."""
    _check_axis_name(name, where)
    if name == SPEED_AXIS:
        return _speed_values(values, where)
    if len(values) == 0:
        raise ParameterError(f"{where}: {name} has no values (an empty sweep)")
    out = []
    for value in values:
        if name in NAMED_OPTIONS:
            if not isinstance(value, str):
                raise ParameterError(f"{where}: {name} values must be names, got {value!r}")
        elif name in SWITCH_OPTIONS:
            if not isinstance(value, (bool, np.bool_)):
                raise ParameterError(f"{where}: {name} values must be true or false, got "
                                     f"{value!r}")
            value = bool(value)
        elif name == "modes":
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer,
                                                                 np.floating)) \
                    or not float(value).is_integer():
                raise ParameterError(f"{where}: modes values must be integers, got {value!r}")
            value = int(value)
        else:
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer,
                                                                 np.floating)):
                raise ParameterError(f"{where}: {name} values must be numbers, got {value!r}")
            value = float(value)
        try:
            Case().replace(**{name: value})
        except ParameterError as exc:
            raise ParameterError(f"{where}: {exc}") from None
        out.append(value)
    if len(set(out)) != len(out):
        seen, repeated = set(), None
        for v in out:
            if v in seen:
                repeated = v
                break
            seen.add(v)
        raise ParameterError(f"{where}: {name} has the value {repeated!r} twice")
    return tuple(out)


def _range_values(name, start_text, stop_text, count_text, spec, where):
    return _range_layout(name, *_range_count(name, start_text, stop_text, count_text, spec,
                                             where))


def _range_count(name, start_text, stop_text, count_text, spec, where):
    """(START, STOP, COUNT) of a range, checked as text (no value is laid out)."""

    def error(text):  # named by the --grid option, or by the [sweep] table's entry
        if where.startswith("--grid"):
            return _grid_error(text, spec)
        return ParameterError(f"{where}: must be 'START:STOP:COUNT' or a list of values: "
                              f"{text} (in {spec!r})")

    try:
        start, stop = float(start_text), float(stop_text)
    except ValueError:
        raise error("START and STOP must be numbers") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise error("START and STOP must be finite numbers")
    try:
        count = int(str(count_text).strip())
    except ValueError:
        count = 0
    if not 1 <= count <= _MAX_COUNT:
        raise error(f"COUNT must be an integer from 1 to {_MAX_COUNT}")
    if name in NAMED_OPTIONS:
        raise ParameterError(f"{where}: {name} takes names, not a range")
    if name in SWITCH_OPTIONS:
        raise ParameterError(f"{where}: {name} takes true,false, not a range")
    if count > 1 and start == stop:
        raise error("START equals STOP with COUNT > 1 (repeated values)")
    return start, stop, count


def _range_layout(name, start, stop, count):
    if name == "theta":  # the θ axis is numpy.linspace's, as for --theta
        return [float(v) for v in np.linspace(start, stop, count)]
    return decimal_range(start, stop, count)


@dataclass(frozen=True)
class _AxisText:
    """An axis read as text, its values not laid out or checked yet: what a grid's size
    is known from (100,000 values took ~4 s to check, one Case a value)."""

    name: str
    where: str
    count: int
    values: Any  # () -> list: the values, laid out

    def axis(self) -> Axis:
        return Axis(self.name, _axis_values(self.name, self.values(), self.where))


def _read_grid(spec: str) -> _AxisText:
    """``--grid`` text checked as text: its form, COUNT, the name of a range."""
    if "=" not in spec:
        raise _grid_error("no '='", spec)
    name, _, text = spec.partition("=")
    name, text = name.strip(), text.strip()
    if not name:
        raise _grid_error("empty NAME", spec)
    where = f"--grid {spec}"
    if not text:
        _axis_values(name, [], where)  # the name first, then "no values"
    parts = text.split(":")
    if len(parts) == 3 and "," not in text:
        layout = _range_count(name, *parts, spec=spec, where=where)
        return _AxisText(name, where, layout[2], lambda: _range_layout(name, *layout))
    if len(parts) == 1:
        items = [item.strip() for item in text.split(",")]
        if any(not item for item in items):
            raise _grid_error("an empty value in the list", spec)
        return _AxisText(name, where, len(items), lambda: [
            parse_settings([f"{name}={item}"])[name] for item in items])
    raise _grid_error("a range needs exactly START:STOP:COUNT", spec)


def _refuse_large(counts: Sequence[int], where: str) -> None:
    """Refuse a grid of axes of ``counts`` values of more than :data:`MAX_SWEEP_POINTS`
    points, the message naming ``where``."""
    size = math.prod(counts)
    if size > MAX_SWEEP_POINTS:
        raise ParameterError(f"{where}: {size} grid points "
                             f"({' x '.join(str(count) for count in counts)}); at most "
                             f"{MAX_SWEEP_POINTS}")


def _check_grid_size(axes: Sequence[_AxisText], where: str) -> None:
    """Refuse a grid of more than :data:`MAX_SWEEP_POINTS` points before any of its values
    is laid out or checked (an unknown name among its axes is said first)."""
    if math.prod(axis.count for axis in axes) > MAX_SWEEP_POINTS:
        for axis in axes:
            _check_axis_name(axis.name, axis.where)
        _refuse_large([axis.count for axis in axes], where)


def parse_grid(spec: str) -> Axis:
    """Parse ``--grid NAME=START:STOP:COUNT`` or ``--grid NAME=V1,V2,...``.

    Parameters
    ----------
    spec : str
        The option's text. START:STOP:COUNT gives COUNT evenly spaced values from START to
        STOP inclusive (as :func:`numpy.linspace`, but a value within rounding of a short
        decimal is that decimal, so ``0.02:0.2:19`` holds 0.03 as typed); a list gives the
        values in order.

    Returns
    -------
    Axis

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is malformed, the name is not a parameter, a value is invalid or
        repeated, or there are no values.
    """
    return _read_grid(spec).axis()


def parse_grids(specs: Sequence[str]) -> list:
    """Parse the texts of several ``--grid`` options (:func:`parse_grid`), refusing a grid
    of more than :data:`MAX_SWEEP_POINTS` points before any value is laid out or checked.

    Parameters
    ----------
    specs : sequence of str
        The options' texts, outermost axis first.

    Returns
    -------
    list of Axis

    Raises
    ------
    hingeless.errors.ParameterError
        As :func:`parse_grid`, and for a grid of too many points.
    """
    read = [_read_grid(spec) for spec in specs]
    _check_grid_size(read, "--grid")
    return [axis.axis() for axis in read]


def check_table_names(table: Mapping[str, Any], source: str = "[sweep]") -> None:
    """Refuse a ``[sweep]`` table's axis that cannot be one, without reading any value: the
    check of a table whose axes ``--grid`` replaces (a misspelt name is still said)."""
    for name in table:
        if name != "theta":
            _check_axis_name(name, f"{source} {name}")


def grid_from_table(table: Mapping[str, Any], source: str = "[sweep]"):
    """Read the ``[sweep]`` table of a case file.

    Parameters
    ----------
    table : Mapping
        ``NAME = [V1, V2, ...]`` or ``NAME = "START:STOP:COUNT"`` for each grid axis (in
        the order of the file), and optionally ``theta = "START:STOP:COUNT"`` (or a list,
        or one number) for the θ axis [rad].
    source : str
        Name of the table for messages (e.g. ``"soft.toml [sweep]"``).

    Returns
    -------
    axes : list of Axis
    theta : list of float or None
        The θ values of the table, None when it has none [rad].

    Raises
    ------
    hingeless.errors.ParameterError
        On an unknown name, a bad value or an empty list.
    """
    read, theta = [], None
    for name, value in table.items():
        where = f"{source} {name}"
        if name == "theta":
            theta = _theta_values(value, where)
            continue
        if isinstance(value, str):
            parts = value.split(":")
            if len(parts) != 3:
                raise ParameterError(f"{where}: must be a list of values or"
                                     f" 'START:STOP:COUNT', got {value!r}")
            layout = _range_count(name, *parts, spec=value, where=where)
            read.append(_AxisText(name, where, layout[2],
                                  lambda name=name, layout=layout: _range_layout(name,
                                                                                 *layout)))
        elif isinstance(value, (list, tuple)):
            read.append(_AxisText(name, where, len(value), lambda value=value: list(value)))
        else:
            raise ParameterError(f"{where}: must be a list of values or 'START:STOP:COUNT',"
                                 f" got {value!r} (put a single value at the top level of"
                                 " the case file)")
    _check_grid_size(read, source)
    return [axis.axis() for axis in read], theta


def _theta_values(value, where):
    if isinstance(value, str):
        parts = value.split(":")
        if len(parts) != 3:
            raise ParameterError(f"{where}: must be 'START:STOP:COUNT', a list or a number")
        return _range_values("theta", *parts, spec=value, where=where)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)]
    if isinstance(value, (list, tuple)) and value and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return [float(v) for v in value]
    raise ParameterError(f"{where}: must be 'START:STOP:COUNT', a list of numbers or a number")


# --------------------------------------------------------------------------- the spec


@dataclass(frozen=True)
class SweepSpec:
    """Everything that defines a sweep's result.

    Attributes
    ----------
    case : Case
        The resolved base case (``--case``, ``--set``, ``--model``, ``--vacuum``); each grid
        point replaces the swept parameters of it.
    axes : tuple of Axis
        The grid axes, in order (outermost first).
    thetas : tuple of float
        The θ axis, ascending (eigenvalue sweeps) [rad].
    critical : bool
        θ_crit at every grid point instead of the eigenvalues at every θ.
    theta_range : tuple of float
        (start, stop) of the θ_crit search (critical sweeps) [rad].
    chunk_points : int
        Grid points per chunk (task) [-].
    band : tuple of float or None
        (low, high): the θ_crit search counts only roots with frequencies in this band
        [per rev]; None: all roots.
    min_growth : float
        The θ_crit search counts a root as unstable only when Re s > min_growth [per rev].
    scan_stride : int
        Most grid steps (of 0.01 rad) in one step of a point's θ_crit scan
        (:data:`hingeless.analyses.scan.MAP_STRIDE` by default; 1: every grid point)
        [-].
    """

    case: Case
    axes: tuple
    thetas: tuple
    critical: bool
    theta_range: tuple
    chunk_points: int
    band: tuple | None = None
    min_growth: float = 0.0
    scan_stride: int = MAP_STRIDE

    @property
    def shape(self) -> tuple:
        """Shape of the grid."""
        return tuple(len(axis) for axis in self.axes)

    @property
    def size(self) -> int:
        """Number of grid points."""
        return int(np.prod(self.shape, dtype=np.int64)) if self.axes else 1

    @property
    def chunks(self) -> int:
        """Number of chunks."""
        return -(-self.size // self.chunk_points)

    def chunk_range(self, index: int) -> range:
        """Flat indices of the grid points of chunk ``index``."""
        start = index * self.chunk_points
        return range(start, min(start + self.chunk_points, self.size))

    def point_settings(self, flat: int) -> dict:
        """The swept parameters of grid point ``flat`` (C order)."""
        if not self.axes:
            return {}
        index = np.unravel_index(flat, self.shape)
        return {axis.name: axis.values[i] for axis, i in zip(self.axes, index)}

    def point_case(self, flat: int) -> Case:
        """The case of grid point ``flat`` (at the point's rotor speed, if it is swept)."""
        settings = self.point_settings(flat)
        speed = settings.pop(SPEED_AXIS, None)
        case = self.case.replace(**settings) if settings else self.case
        if speed is None:
            return case
        from ..analyses.campbell_diagram import at_speed

        return at_speed(case, speed)

    def point_speed(self, flat: int) -> float:
        """Rotor speed ratio Ω/Ω₀ of grid point ``flat`` (1 unless swept) [-]."""
        return float(self.point_settings(flat).get(SPEED_AXIS, 1.0))

    def to_dict(self) -> dict:
        """JSON-ready specification (with the package version)."""
        out = {
            "kind": "critical" if self.critical else "eigenvalues",
            "case": self.case.to_dict(),
            "axes": [[axis.name, list(axis.values)] for axis in self.axes],
            "chunk_points": self.chunk_points,
            "hingeless_version": __version__,
        }
        if self.critical:
            out["theta_range"] = list(self.theta_range)
            # Only when set, so the digest of a sweep without filters is unchanged.
            if self.band is not None:
                out["band"] = list(self.band)
            if self.min_growth:
                out["min_growth"] = self.min_growth
            if self.scan_stride != MAP_STRIDE:
                out["scan_stride"] = self.scan_stride
        else:
            out["theta"] = list(self.thetas)
        return out

    def digest(self) -> str:
        """SHA-256 of :meth:`to_dict` (canonical JSON)."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


LOCKSTEP_CHUNK = 32
"""Grid points per chunk of a large eigenvalue sweep, carried along θ in lockstep
(:mod:`hingeless.analyses.lockstep`); above ~32 the batched arrays fall out of cache."""

CRITICAL_CHUNK = 256
"""Grid points per chunk of a large critical sweep. Its θ_crit searches are carried
together (:data:`hingeless.analyses.lockstep.CRITICAL_WINDOW`, 256: the whole chunk), a
point that finishes (a search stable over the whole range ends after its scan; one that
crosses goes on to the refinement and the names) leaving the batch; only the last rounds of a
chunk hold few points. A chunk of 256 is about 1–2 s of work on one process (what a
killed run can lose)."""


MIN_LOCKSTEP_CHUNK = 16
"""Fewest grid points per chunk of a small eigenvalue sweep, where the grid has them: a
lockstep stack has a fixed cost (the jet pass's Python, one stacked call per step) that
a stack of 8 pays twice as often per point as one of 16; measured 2026-12-24 on the
1,240-point sweep of docs/sweeps.md "Speed" (31 grid points), 4 chunks of 8 cost ~1 × eig
per operating point more than one of 31, 2 chunks of 16 ~0.25 × more."""


def _auto_chunk(critical: bool, size: int, point_bytes: int | None = None) -> int:
    """Grid points per chunk: up to :data:`LOCKSTEP_CHUNK` (:data:`CRITICAL_CHUNK` for a
    critical sweep) points in lockstep (:mod:`hingeless.analyses.lockstep`) and at least
    ~4 chunks, but for an eigenvalue sweep no more chunks than chunks of at least
    :data:`MIN_LOCKSTEP_CHUNK` points make (1 to 4 chunks of equal size below 64 grid
    points; from 49 points on, as ~4 chunks); with ``point_bytes`` (one point's jet
    pass), no more points in lockstep than :data:`hingeless.resources.BATCH_BUDGET` holds
    (a large section table), at least one."""
    if critical:
        chunk = max(1, min(CRITICAL_CHUNK, -(-size // 4)))
    else:
        chunks = max(1, min(4, -(-size // MIN_LOCKSTEP_CHUNK)))
        chunk = max(1, min(LOCKSTEP_CHUNK, -(-size // chunks)))
    if point_bytes:
        chunk = min(chunk, max(1, resources.BATCH_BUDGET // point_bytes))
    return chunk


def _point_bytes(case: Case):
    """(Peak bytes of one point's jet pass, its equations) for the base case, or
    (None, None) if it has no equations of its own (the grid makes them)."""
    try:
        equations = build_equations(case)
    except HingelessError:
        return None, None
    return equations.jet_bytes(1), equations


def _check_chunk_memory(chunk: int, point_bytes, equations) -> None:
    """Stop a sweep whose chunks would not fit in memory, before it starts (a chunk's
    points are linearized together at least once, also in a θ_crit sweep: the names)."""
    if not point_bytes or chunk * point_bytes <= resources.CHECKED_ABOVE:
        return
    available = resources.available_memory()
    if available is None:
        return
    fit = max(1, int(resources.SAFE_FRACTION * available // point_bytes))
    sections = getattr(equations.blade, "sections", None)
    table = "" if sections is None else f", a {len(sections.r)}-station section table"
    resources.check_memory(
        chunk * point_bytes,
        f"a sweep chunk of {chunk} points in lockstep on {equations.basis.x.size} "
        f"quadrature nodes (N = {equations.nb}{table})",
        f"give --chunk-size {fit} or less (about {resources.describe_bytes(point_bytes)} "
        "a point; each worker holds its own chunk)", available=available)


def chunk_bytes(spec: SweepSpec) -> int | None:
    """Estimated peak bytes of one chunk of ``spec``: its points in lockstep in one jet
    pass, as :func:`make_spec` checks it (the base case's equations, cached); None if the
    base case has none of its own (the grid makes them) [bytes]. A worker process holds
    one chunk at a time (:func:`hingeless.studies.execution.workers_in_memory`)."""
    point_bytes, _ = _point_bytes(spec.case)
    return min(spec.chunk_points, spec.size) * point_bytes if point_bytes else None


def check_chunk_points(chunk_points, name: str = "chunk_points") -> int:
    """Grid points per chunk: an integer >= 1 [-].

    Raises
    ------
    hingeless.errors.ParameterError
        Naming ``name`` (the command line's ``--chunk-size``), if it is not.
    """
    if isinstance(chunk_points, bool) or not isinstance(chunk_points, (int, np.integer)) \
            or chunk_points < 1:
        raise ParameterError(f"{name} must be an integer >= 1 (grid points per chunk), got "
                             f"{chunk_points!r}")
    return int(chunk_points)


def make_spec(case: Case, axes: Sequence[Axis], thetas=None, *, critical: bool = False,
              theta_range=None, chunk_points: int | None = None, band=None,
              min_growth: float = 0.0, scan_stride: int | None = None) -> SweepSpec:
    """Check a sweep's specification and return it.

    Parameters
    ----------
    case : Case
        The base case.
    axes : sequence of Axis
        Grid axes; names must be distinct.
    thetas : sequence of float, optional
        θ axis of an eigenvalue sweep; default ``[0]`` [rad].
    critical : bool
        θ_crit sweep.
    theta_range : (float, float), optional
        Search range of θ_crit; default :data:`DEFAULT_THETA_RANGE` [rad].
    chunk_points : int, optional
        Grid points per chunk; default chosen from the sweep's size.
    band, min_growth : optional
        The critical-pitch filters (:func:`hingeless.analyses.critical.search_critical_pitch`).
    scan_stride : int, optional
        θ_crit sweeps: most grid steps in one step of a point's scan, 1 to
        :data:`~hingeless.analyses.scan.MAP_STRIDE` (the default); 1 visits every grid
        point of 0.01 rad (the slowest, the reference the longer strides are checked against).

    Raises
    ------
    hingeless.errors.ParameterError
        For an empty or inconsistent specification, or a ``rotor_speed`` value so small
        that a point's stiffnesses (scaled by 1/s²) leave their range.
    hingeless.errors.ResourceError
        When a chunk's points in lockstep would not fit in the available memory (a large
        section table; :mod:`hingeless.resources`).
    """
    axes = tuple(axes)
    names = [axis.name for axis in axes]
    for name in names:
        if names.count(name) > 1:
            raise ParameterError(f"--grid: {name} is given twice")
    for axis in axes:
        if not isinstance(axis, Axis):
            raise ParameterError(f"grid axes must be Axis objects, got {axis!r}")
    _refuse_large([len(axis) for axis in axes], "--grid")
    if critical:
        start, stop = DEFAULT_THETA_RANGE if theta_range is None else theta_range
        start, stop = float(start), float(stop)
        if not (math.isfinite(start) and math.isfinite(stop) and start < stop):
            raise ParameterError(f"--theta for --critical is the search range START:STOP"
                                 f" with START < STOP, got {start:g}:{stop:g}")
        from ..analyses.critical import check_scan_range

        check_scan_range(start, stop)  # the default scan step of critical_pitch
        continuation_path([start], CONTINUATION_STEP)  # reachable from θ = 0
        if not axes:
            raise ParameterError("empty sweep: --critical needs at least one --grid axis"
                                 " (use 'hingeless flutter' for one case)")
        theta_values: tuple = ()
        theta_range = (start, stop)
        band, min_growth = _check_filters(band, min_growth)
        scan_stride = _check_scan_stride(scan_stride)
        if (band is not None or min_growth) and SPEED_AXIS in names:
            raise ParameterError(f"--band and --min-growth are per rev of each point's own "
                                 f"speed, which a {SPEED_AXIS} axis changes: give them "
                                 f"without a {SPEED_AXIS} axis")
    else:
        theta_values = tuple(sorted(float(t) for t in (thetas if thetas is not None
                                                        else [0.0])))
        if not theta_values:
            raise ParameterError("empty sweep: the theta axis has no values")
        if any(not math.isfinite(t) for t in theta_values):
            raise ParameterError("--theta values must be finite numbers")
        if len(set(theta_values)) != len(theta_values):
            raise ParameterError("--theta has a repeated value")
        continuation_path(theta_values, CONTINUATION_STEP)  # reachable from θ = 0
        if not axes and len(theta_values) < 2:
            raise ParameterError("empty sweep: give --grid NAME=... (or a [sweep] table in"
                                 " the case file), or a --theta START:STOP:COUNT range")
        theta_range = ()
        if band is not None or min_growth:
            raise ParameterError("--band and --min-growth filter the critical pitch: they"
                                 " need --critical")
        if scan_stride is not None:
            raise ParameterError("--scan-stride is the θ_crit scan's: it needs --critical")
        band, min_growth, scan_stride = None, 0.0, MAP_STRIDE
    spec = SweepSpec(case=case, axes=axes, thetas=theta_values, critical=critical,
                     theta_range=theta_range, chunk_points=1)
    point_bytes, equations = _point_bytes(case)
    if chunk_points is None:
        chunk_points = _auto_chunk(critical, spec.size, point_bytes)
    check_chunk_points(chunk_points)
    # The points a chunk holds: a --chunk-size above the grid's is one chunk of the grid.
    _check_chunk_memory(min(int(chunk_points), spec.size), point_bytes, equations)
    if SPEED_AXIS in names:
        # Before any point is solved: the slowest points have the largest stiffnesses (1/s²),
        # so if their cases are valid every point's is.
        slowest = min(axes[names.index(SPEED_AXIS)].values)
        for flat in range(spec.size):
            if spec.point_speed(flat) == slowest:
                spec.point_case(flat)
    return SweepSpec(case=case, axes=axes, thetas=theta_values, critical=critical,
                     theta_range=theta_range, chunk_points=int(chunk_points), band=band,
                     min_growth=min_growth, scan_stride=scan_stride)


def _check_scan_stride(scan_stride) -> int:
    """The θ_crit scan's most grid steps in one step: an integer 1 to MAP_STRIDE."""
    if scan_stride is None:
        return MAP_STRIDE
    if isinstance(scan_stride, bool) or not isinstance(scan_stride, (int, np.integer)) \
            or not 1 <= scan_stride <= MAP_STRIDE:
        raise ParameterError(f"--scan-stride must be an integer from 1 (every grid point) to"
                             f" {MAP_STRIDE} (the default), got {scan_stride!r}")
    return int(scan_stride)



def axes_of(grid) -> list:
    """The checked axes of a library call's ``grid`` (a mapping or pairs of name and
    values, ``"START:STOP:COUNT"`` text or :class:`Axis` objects); a grid of more than
    :data:`MAX_SWEEP_POINTS` points is refused before any value is checked."""
    if grid is None:
        return []
    if isinstance(grid, Mapping):
        items = list(grid.items())
    else:
        items = list(grid)
    read = []
    for item in items:
        if isinstance(item, Axis):
            read.append(_AxisText(item.name, "grid", len(item.values),
                                  lambda item=item: list(item.values)))
            continue
        name, values = item
        if isinstance(values, str) and ":" in values:
            read.append(_read_grid(f"{name}={values}"))
            continue
        if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)) \
                or np.ndim(values) == 0:
            values = [values]
        read.append(_AxisText(name, "grid", len(values), lambda values=values: list(values)))
    _check_grid_size(read, "grid")
    return [axis.axis() for axis in read]
