"""Parameter sweeps and stability maps: a grid over named parameters, θ by continuation.

A sweep is a grid over any named :class:`~hingeless.model.parameters.Blade` or
:class:`~hingeless.model.parameters.Options` parameters (the *grid axes*), and at each grid point
either

* the eigenvalues at every collective pitch of a θ axis, solved by continuation in θ from
  θ = 0 (:func:`hingeless.analyses.stability.sweep`'s method) with every branch tracked
  (:mod:`hingeless.analyses.tracking`), or
* the critical pitch θ_crit (``critical=True``), by :func:`hingeless.analyses.stability.critical_pitch`'s
  search, the points of a chunk in lockstep (:func:`hingeless.analyses.lockstep.critical_points`).

The result is an :class:`xarray.Dataset` with the grid axes (and ``theta``, ``mode``) as
dimensions, units in the attributes of every variable, and the resolved case, the grid, the
package version and the digest of the specification in the global attributes; see
``docs/sweeps.md`` for the variables.

Work is split into *chunks* of grid points (the same chunks whoever computes them). A
chunk is a task for a :class:`concurrent.futures.Executor`: the serial loop, a
:class:`~concurrent.futures.ProcessPoolExecutor` (``workers=N``) and a dask.distributed
``Client.get_executor()`` run the same function on the same chunks, and each grid point is
computed on its own from θ = 0, so the results are identical whatever the executor and the
order. Workers return plain arrays; only the caller writes (:mod:`hingeless.studies.store`).
The functions here never print; progress goes to an optional ``progress(done, total)``
callback, counted in grid points.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import math
import multiprocessing
import sys
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..analyses.analysis import build_equations, equivalent_rigid_frequencies, resolve_case
from ..validation import (VALIDITY_LIMITS, capped_workers, check_thetas, decimal_range,
                         outside_validity)
from ..model.dimensional import reference_attrs
from ..model.equations import DIRECTIONS
from ..model.summary import section_summary

OUTPUT_NAMES = 2
"""Version of the output names of the sweep Datasets (attribute ``output_names``): 2 since
the one vocabulary of README "Outputs" (``real``, ``name``, ``fractions``, the reference
scales); a finished file without it (``decay_rate``, ``mode_name``, ``fraction``) is not
resumed."""

LABELS = DIRECTIONS + ("inflow",)
"""Root labels of the datasets, indexed by the integer label codes (−1: none); ``"inflow"``
is the inflow root of ``inflow_dynamics="dynamic"``."""
from ..analyses.equilibrium import CONTINUATION_STEP, continuation_path
from .. import resources
from ..errors import ConvergenceError, HingelessError, HingelessWarning, ParameterError
from ..model.parameters import BLADE_FIELDS, OPTIONS_FIELDS, Case, parse_settings
from ..analyses.continuation import continue_equilibrium
from ..analyses.critical import _check_filters, search_critical_pitch
from ..analyses.linear import MIXED_THRESHOLD, UNSTABLE_TOLERANCE, linear_analysis
from .store import StoreError, SweepStore, flat_items
from ..analyses.tracking import LOW_CONFIDENCE, embed_modes, track_branches, track_grid

__all__ = [
    "Axis",
    "SweepSpec",
    "SweepError",
    "sweep",
    "run_sweep",
    "make_spec",
    "parse_grid",
    "grid_from_table",
    "run_chunk",
    "DEFAULT_THETA_RANGE",
    "CONTINUATION_STEP",
]

DEFAULT_THETA_RANGE = (0.0, 0.6)
"""Default search range of the critical pitch [rad]."""

GRID_FORMS = "NAME=START:STOP:COUNT or NAME=V1,V2,..."
_MAX_COUNT = 1_000_000
_STRING_OPTIONS = tuple(name for name in OPTIONS_FIELDS if name != "modes")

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
}


def _version() -> str:
    from .. import __version__

    return __version__


class SweepError(HingelessError, ValueError):
    """A sweep cannot run as asked (no executor, scheduler unreachable, ...)."""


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


def _axis_values(name: str, values: Sequence, where: str) -> tuple:
    """Check and normalize the values of one axis."""
    if name == SPEED_AXIS:
        return _speed_values(values, where)
    if name == "name":
        raise ParameterError(f"{where}: the case name cannot be swept")
    if name == "theta":
        raise ParameterError(f"{where}: sweep theta with --theta (or 'theta' in [sweep]),"
                             " not as a grid axis")
    if name not in BLADE_FIELDS + OPTIONS_FIELDS:
        # The same message as Case.replace, with the closest name.
        try:
            Case().replace(**{name: None})
        except ParameterError as exc:
            raise ParameterError(f"{where}: {exc}") from None
    if len(values) == 0:
        raise ParameterError(f"{where}: {name} has no values (an empty sweep)")
    out = []
    for value in values:
        if name in _STRING_OPTIONS:
            if not isinstance(value, str):
                raise ParameterError(f"{where}: {name} values must be names, got {value!r}")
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
    try:
        start, stop = float(start_text), float(stop_text)
    except ValueError:
        raise _grid_error("START and STOP must be numbers", spec) from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise _grid_error("START and STOP must be finite numbers", spec)
    try:
        count = int(str(count_text).strip())
    except ValueError:
        count = 0
    if not 1 <= count <= _MAX_COUNT:
        raise _grid_error(f"COUNT must be an integer from 1 to {_MAX_COUNT}", spec)
    if name in _STRING_OPTIONS:
        raise ParameterError(f"{where}: {name} takes names, not a range")
    if count > 1 and start == stop:
        raise _grid_error("START equals STOP with COUNT > 1 (repeated values)", spec)
    if name == "theta":  # the θ axis is numpy.linspace's, as for --theta
        return [float(v) for v in np.linspace(start, stop, count)]
    return decimal_range(start, stop, count)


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
        values = _range_values(name, *parts, spec=spec, where=where)
    elif len(parts) == 1:
        items = [item.strip() for item in text.split(",")]
        if any(not item for item in items):
            raise _grid_error("an empty value in the list", spec)
        values = [parse_settings([f"{name}={item}"])[name] for item in items]
    else:
        raise _grid_error("a range needs exactly START:STOP:COUNT", spec)
    return Axis(name, _axis_values(name, values, where))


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
    axes, theta = [], None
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
            values = _range_values(name, *parts, spec=value, where=where)
        elif isinstance(value, (list, tuple)):
            values = list(value)
        else:
            raise ParameterError(f"{where}: must be a list of values or 'START:STOP:COUNT',"
                                 f" got {value!r} (put a single value at the top level of"
                                 " the case file)")
        axes.append(Axis(name, _axis_values(name, values, where)))
    return axes, theta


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
    """

    case: Case
    axes: tuple
    thetas: tuple
    critical: bool
    theta_range: tuple
    chunk_points: int
    band: tuple | None = None
    min_growth: float = 0.0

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
            "hingeless_version": _version(),
        }
        if self.critical:
            out["theta_range"] = list(self.theta_range)
            # Only when set, so the digest of a sweep without filters is unchanged.
            if self.band is not None:
                out["band"] = list(self.band)
            if self.min_growth:
                out["min_growth"] = self.min_growth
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
:data:`hingeless.analyses.lockstep.CRITICAL_WINDOW` (64) at a time, a point that finishes
(a search stable over the whole range ends after its scan; one that crosses goes on to
Brent and the names) making room for the next, so that the rounds stay full; only the
last rounds of a chunk hold fewer. A chunk of 256 is about 8 s of work on one process
(what a killed run can lose)."""


def _auto_chunk(critical: bool, size: int, point_bytes: int | None = None) -> int:
    """Grid points per chunk: up to :data:`LOCKSTEP_CHUNK` (:data:`CRITICAL_CHUNK` for a
    critical sweep) points in lockstep (:mod:`hingeless.analyses.lockstep`) and at least
    ~4 chunks; with ``point_bytes`` (one point's jet pass), no more points in lockstep than
    :data:`hingeless.resources.BATCH_BUDGET` holds (a large section table), at least one."""
    chunk = max(1, min(CRITICAL_CHUNK if critical else LOCKSTEP_CHUNK, -(-size // 4)))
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


def make_spec(case: Case, axes: Sequence[Axis], thetas=None, *, critical: bool = False,
              theta_range=None, chunk_points: int | None = None, band=None,
              min_growth: float = 0.0) -> SweepSpec:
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
        The critical-pitch filters (:func:`hingeless.analyses.stability.critical_pitch`).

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
        band, min_growth = None, 0.0
    spec = SweepSpec(case=case, axes=axes, thetas=theta_values, critical=critical,
                     theta_range=theta_range, chunk_points=1)
    point_bytes, equations = _point_bytes(case)
    if chunk_points is None:
        chunk_points = _auto_chunk(critical, spec.size, point_bytes)
    if isinstance(chunk_points, bool) or not isinstance(chunk_points, (int, np.integer)) \
            or chunk_points < 1:
        raise ParameterError(f"chunk size must be an integer >= 1, got {chunk_points!r}")
    _check_chunk_memory(int(chunk_points), point_bytes, equations)
    if SPEED_AXIS in names:
        # Before any point is solved: the slowest points have the largest stiffnesses (1/s²),
        # so if their cases are valid every point's is.
        slowest = min(axes[names.index(SPEED_AXIS)].values)
        for flat in range(spec.size):
            if spec.point_speed(flat) == slowest:
                spec.point_case(flat)
    return SweepSpec(case=case, axes=axes, thetas=theta_values, critical=critical,
                     theta_range=theta_range, chunk_points=int(chunk_points), band=band,
                     min_growth=min_growth)


# --------------------------------------------------------------------------- one point


def _theta_path(thetas):
    """Continuation path from θ = 0 through the ascending targets
    (:func:`hingeless.analyses.equilibrium.continuation_path`).

    Returns the path, the index in it where the tracked part starts (the first target) and
    the path index of each target.
    """
    path, targets = continuation_path(thetas, CONTINUATION_STEP)
    return path, targets[0], targets


def _message(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


@dataclass(frozen=True)
class _Solved:
    """What a sweep keeps of one :class:`hingeless.analyses.stability.Stability` (no Root records)."""

    theta: float
    equilibrium: Any
    eigenvalues: np.ndarray
    modes: np.ndarray
    fractions: np.ndarray
    static_jacobian: np.ndarray
    tangent: np.ndarray | None = None


def _analyze(equations, equilibrium) -> _Solved:
    """:func:`hingeless.analyses.stability.analyze` without its Root records: the same calls in the
    same order, so the same numbers bit for bit."""
    linear = linear_analysis(equations, equilibrium, tangent=True)
    return _Solved(float(equilibrium.theta), equilibrium, linear.eigenvalues, linear.modes,
                   linear.fractions, linear.static_jacobian, linear.tangent)


def _continue(equations, theta, history):
    """One continuation step, as :func:`hingeless.analyses.stability.sweep` makes it point
    after point (``segments=1``)."""
    return _analyze(equations, continue_equilibrium(equations, theta, history))


_FAILURES = (ConvergenceError, np.linalg.LinAlgError, FloatingPointError, ParameterError)


def eigen_point(case: Case, thetas) -> dict:
    """Equilibrium and tracked eigenvalues of one case at the ascending ``thetas``.

    The equilibria are continued from θ = 0 exactly as
    :func:`hingeless.analyses.stability.sweep` does point after point (``segments=1``)
    along :func:`_theta_path`; the roots are tracked along the whole path
    (:func:`hingeless.analyses.tracking.track_branches`, first θ in ascending frequency). A failed
    continuation step ends the point: the θ values reached keep their results.

    Parameters
    ----------
    case : Case
        The grid point's case.
    thetas : sequence of float
        Ascending pitch angles [rad].

    Returns
    -------
    dict
        Plain arrays (the chunk files' names, not the Dataset's): ``frequency``,
        ``decay_rate`` (−Re s), ``damping_ratio``, ``label`` (index
        into ``("lag", "flap", "torsion")``, −1 for none), ``mixed``, ``confidence`` of
        shape (T, branches); ``fractions`` (T, branches, 3); ``tip_flap``, ``tip_lag``,
        ``tip_twist``, ``inflow``, ``residual``, ``iterations``, ``converged`` of shape
        (T,); ``modes`` (n, branches) at the first θ and ``layout`` (bending, torsion
        coordinates per direction); ``message`` (empty when every θ converged).
    """
    thetas = [float(t) for t in thetas]
    message = ""
    solved = []  # Stability along the tracked part of the path
    try:
        equations = build_equations(case)
        path, start, targets = _theta_path(thetas)
        history = []
        for step, theta in enumerate(path):
            try:
                result = _continue(equations, theta, history)
            except _FAILURES as exc:
                message = _message(exc)
                break
            history = (history + [result])[-3:]
            if step >= start:
                solved.append(result)
    except ParameterError as exc:  # e.g. a rigid blade whose flap frequency is <= 1
        message = _message(exc)
        equations, start, targets = None, 0, []
    return _eigen_record(equations, thetas, solved, message, start, targets)


def _eigen_record(equations, thetas, solved, message, start, targets) -> dict:
    """The record of :func:`eigen_point` from the solved tracked part of the path."""
    count = len(thetas)
    record = {
        "tip_flap": np.full(count, np.nan), "tip_lag": np.full(count, np.nan),
        "tip_twist": np.full(count, np.nan), "inflow": np.full(count, np.nan),
        "residual": np.full(count, np.nan), "iterations": np.full(count, -1, dtype=np.int64),
        "converged": np.zeros(count, dtype=bool), "message": "",
    }
    record["message"] = message
    reached = [t for t, index in enumerate(targets) if index - start < len(solved)]
    if not reached:
        empty = np.zeros((count, 0))
        record.update(
            frequency=empty, decay_rate=empty, damping_ratio=empty,
            label=np.zeros((count, 0), dtype=np.int8), mixed=np.zeros((count, 0), dtype=bool),
            confidence=empty, fractions=np.zeros((count, 0, 3)),
            modes=np.zeros((0 if equations is None else equations.size, 0), dtype=complex),
            layout=np.array([0, 0] if equations is None else [equations.nb, equations.nt]),
            weights=np.zeros(0) if equations is None else equations.structural_mass.copy(),
        )
        return record
    tracked = track_branches(
        [st.eigenvalues for st in solved], [st.modes for st in solved],
        [st.theta for st in solved], weights=equations.structural_mass,
    )
    branches = tracked.branches
    shape = (count, branches)
    values = np.full(shape, np.nan + 1j * np.nan)
    fractions = np.full(shape + (3,), np.nan)
    confidence = np.full(shape, np.nan)
    previous_step = 0
    for t in reached:
        step = targets[t] - start
        st = solved[step]
        index = tracked.index[step]
        have = index >= 0
        values[t, have] = st.eigenvalues[index[have]]
        fractions[t, have] = st.fractions[index[have]]
        # Confidence of reaching θ_t: the weakest step since the previous target.
        window = tracked.confidence[previous_step + 1:step + 1] if step > 0 else \
            tracked.confidence[:1]
        confidence[t] = window.min(axis=0) if len(window) else 1.0
        confidence[t, ~have] = np.nan
        previous_step = step
        eq = st.equilibrium
        record["tip_flap"][t], record["tip_lag"][t] = eq.tip_flap, eq.tip_lag
        record["tip_twist"][t], record["inflow"][t] = eq.tip_twist, eq.inflow
        record["residual"][t], record["iterations"][t] = eq.residual, eq.iterations
        record["converged"][t] = True
    real, imag = values.real, np.maximum(values.imag, 0.0)
    modulus = np.hypot(real, imag)
    with np.errstate(invalid="ignore", divide="ignore"):
        damping = np.where(modulus > 0, -real / modulus, 0.0)
    damping[np.isnan(real)] = np.nan
    top = np.argmax(np.nan_to_num(fractions, nan=-1.0), axis=2)
    present = ~np.isnan(real)
    label = np.where(present, top, -1).astype(np.int8)
    mixed = present & (np.max(np.nan_to_num(fractions, nan=0.0), axis=2) < MIXED_THRESHOLD)
    first = solved[0]
    modes = np.zeros((equations.size, branches), dtype=complex)
    index0 = tracked.index[0]
    # The branch of the inflow root (the last root of each analysis with the inflow state).
    inflow_branch = -1
    if equations.options.inflow_dynamics == "dynamic":
        found = np.flatnonzero(index0 == len(first.eigenvalues) - 1)
        inflow_branch = int(found[0]) if found.size else -1
    modes[:, index0 >= 0] = first.modes[:, index0[index0 >= 0]]
    record.update(
        frequency=imag, decay_rate=-real, damping_ratio=damping, label=label, mixed=mixed,
        confidence=confidence, fractions=fractions, modes=modes,
        layout=np.array([equations.nb, equations.nt]),
        weights=equations.structural_mass.copy(), inflow_branch=inflow_branch,
    )
    return record


def critical_point(case: Case, theta_range, band=None, min_growth: float = 0.0) -> dict:
    """θ_crit of one case by :func:`hingeless.analyses.stability.critical_pitch`, as plain values.

    Parameters
    ----------
    case : Case
        The grid point's case.
    theta_range : (float, float)
        Search range (start, stop) [rad].
    band, min_growth : optional
        The filters of :func:`hingeless.analyses.stability.critical_pitch`.

    Returns
    -------
    dict
        ``theta_crit`` [rad] (NaN when no root crosses in the range), ``label`` (index into
        ``("lag", "flap", "torsion")``, −1 for none), ``frequency`` at the crossing
        [per rev], ``unstable_at_start`` (counted roots already unstable at the start;
        θ_crit is then the start), ``excluded`` (unstable roots the filters left out),
        ``name`` (the unstable root's in-vacuo mode, e.g. ``"torsion 1"``),
        ``evaluations``, ``lag_frequency`` and ``flap_frequency`` (rotating, in vacuo,
        θ = 0 [per rev]) and ``message`` (empty unless the point failed).
    """
    record = _critical_blank()
    try:
        equations = _critical_start(case, record)
        result = search_critical_pitch(equations, *theta_range, band=band,
                                       min_growth=min_growth)
    except _FAILURES as exc:
        record["message"] = _message(exc)
        return record
    return _critical_record(record, result)


def _critical_blank() -> dict:
    """:func:`critical_point`'s record of a point without results."""
    return {"theta_crit": np.nan, "label": np.int8(-1), "frequency": np.nan,
            "unstable_at_start": np.int64(0), "evaluations": np.int64(0),
            "lag_frequency": np.nan, "flap_frequency": np.nan, "message": "",
            "excluded": np.int64(0), "name": ""}


def _critical_start(case: Case, record: dict):
    """The case's equations, with the rotating frequencies of :func:`critical_point` set
    in ``record``."""
    equations = build_equations(case)
    if case.options.model == "rigid":
        flap, lag = equations.rigid_frequencies
    else:
        flap, lag = equivalent_rigid_frequencies(case.blade, case.options.modes)
    record["flap_frequency"], record["lag_frequency"] = float(flap), float(lag)
    return equations


def _critical_record(record, result):
    """:func:`critical_point`'s record filled from a CriticalPitch."""
    record["unstable_at_start"] = np.int64(len(result.unstable_at_start))
    record["excluded"] = np.int64(len(result.excluded))
    record["evaluations"] = np.int64(result.evaluations)
    if result.theta_crit is not None:
        record["theta_crit"] = float(result.theta_crit)
        record["label"] = np.int8(LABELS.index(result.label))
        record["frequency"] = float(result.frequency)
        record["name"] = str(result.name or "")
    return record


def run_chunk(spec: SweepSpec, index: int) -> list:
    """Compute the grid points of chunk ``index`` (the task a worker runs).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    index : int
        Chunk number, 0 to ``spec.chunks - 1``.

    Returns
    -------
    list of dict
        One record per grid point (``eigen_point`` or ``critical_point``) with its flat
        index under ``"point"``.
    """
    if not spec.critical:
        out = eigen_points([(flat, spec.point_case(flat)) for flat in spec.chunk_range(index)],
                           spec.thetas)
    else:
        out = critical_points([(flat, spec.point_case(flat)) for flat in spec.chunk_range(index)],
                              spec.theta_range, spec.band, spec.min_growth)
    for record in out:
        _per_nominal_rev(record, spec.point_speed(record["point"]))
    return out


def critical_points(points, theta_range, band=None, min_growth: float = 0.0, *,
                    lockstep: bool = True) -> list:
    """:func:`critical_point` of several cases, their θ_crit scans in lockstep.

    Points whose equations share a structure (:func:`hingeless.analyses.lockstep.structure_key`,
    the inflow perturbation ``inflow_dynamics`` included) scan θ and refine their brackets
    together (:func:`hingeless.analyses.lockstep.critical_points`); a point alone in its
    structure, or one that cannot be built, goes through
    :func:`critical_point`. θ_crit equals :func:`critical_point`'s to the refinement
    tolerance, 1e-8 rad (measured ~1e-13); the labels, names, counts and ``evaluations``
    are the same.

    Parameters
    ----------
    points : sequence of (int, Case)
        Flat index and case of each grid point.
    theta_range : (float, float)
        Search range (start, stop) [rad].
    band, min_growth : optional
        The filters of :func:`hingeless.analyses.stability.critical_pitch`.
    lockstep : bool
        False: every point by :func:`critical_point` on its own.

    Returns
    -------
    list of dict
        The records, in the order of ``points``, with ``"point"`` set.
    """
    from ..analyses import lockstep as _lockstep

    records = {}
    groups: dict = {}
    for flat, case in points:
        if not lockstep:
            records[flat] = critical_point(case, theta_range, band, min_growth)
            continue
        record = _critical_blank()
        try:
            equations = build_equations(case)
        except _FAILURES as exc:
            record["message"] = _message(exc)
            records[flat] = record
            continue
        groups.setdefault(_lockstep.structure_key(equations), []).append(
            (flat, case, equations, record))
    for members in groups.values():
        if len(members) == 1:
            flat, case, _, _ = members[0]
            records[flat] = critical_point(case, theta_range, band, min_growth)
            continue
        if members[0][1].options.model == "rigid":
            frequencies = [m[2].rigid_frequencies for m in members]
        else:  # equivalent_rigid_frequencies of every member, in one batch
            frequencies = _lockstep.rotating_frequencies([m[1].blade for m in members],
                                                         members[0][1].options.modes)
        for (_, _, _, record), (flap, lag) in zip(members, frequencies):
            record["flap_frequency"], record["lag_frequency"] = float(flap), float(lag)
        results = _lockstep.critical_points(
            [m[2] for m in members], *theta_range, band=band, min_growth=min_growth,
            failures=_FAILURES)
        for (flat, _, _, record), result in zip(members, results):
            if isinstance(result, BaseException):
                record["message"] = _message(result)
                records[flat] = record
            else:
                records[flat] = _critical_record(record, result)
    out = []
    for flat, _ in points:
        record = records[flat]
        record["point"] = flat
        out.append(record)
    return out


_RATES = ("frequency", "decay_rate", "lag_frequency", "flap_frequency")


def _per_nominal_rev(record: dict, speed: float) -> None:
    """Frequencies and decay rates of a point at Ω = s Ω₀, computed per rev of Ω, made per
    rev of Ω₀ (times s, :func:`hingeless.analyses.campbell_diagram.at_speed`); damping ratios
    and θ_crit do not change."""
    if speed == 1.0:
        return
    for key in _RATES:
        if key in record:
            record[key] = record[key] * speed


def eigen_points(points, thetas, *, lockstep: bool = True) -> list:
    """:func:`eigen_point` of several cases, carried along the θ path in lockstep.

    Points whose equations share a structure (:func:`hingeless.analyses.lockstep.structure_key`)
    are continued together (:class:`hingeless.analyses.lockstep.LockstepPath`); a point alone in
    its structure, or one that cannot be built, goes through :func:`eigen_point`. The
    results equal :func:`eigen_point`'s to rounding (batched matrix products round
    differently; eigenvalues within 1e-10 relative).

    Parameters
    ----------
    points : sequence of (int, Case)
        Flat index and case of each grid point.
    thetas : sequence of float
        Ascending pitch angles [rad].
    lockstep : bool
        False: every point by :func:`eigen_point` on its own.

    Returns
    -------
    list of dict
        The records, in the order of ``points``, with ``"point"`` set.
    """
    from ..analyses.lockstep import LockstepPath, structure_key

    thetas = [float(t) for t in thetas]
    records = {}
    groups: dict = {}
    for flat, case in points:
        try:
            equations = build_equations(case) if lockstep else None
        except ParameterError:
            equations = None
        if equations is None:
            records[flat] = eigen_point(case, thetas)
            continue
        groups.setdefault(structure_key(equations), []).append((flat, case, equations))
    path, start, targets = _theta_path(thetas)
    for members in groups.values():
        if len(members) == 1:
            flat, case, _ = members[0]
            records[flat] = eigen_point(case, thetas)
            continue
        equations = [m[2] for m in members]
        runner = LockstepPath(equations)

        def fallback(p, theta, history):
            return _continue(equations[p], theta, history)

        solved, errors = runner.run(path, _Solved, fallback, _FAILURES)
        for (flat, _, eqs), points_solved, error in zip(members, solved, errors):
            message = "" if error is None else _message(error)
            records[flat] = _eigen_record(eqs, thetas, points_solved[start:], message, start,
                                          targets)
    out = []
    for flat, _ in points:
        record = records[flat]
        record["point"] = flat
        out.append(record)
    return out


# --------------------------------------------------------------------------- execution


class _Serial(cf.Executor):
    """Runs each task when it is submitted, in the calling thread."""

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller via the future
            future.set_exception(exc)
        return future


def _process_pool(workers: int) -> cf.Executor:
    """Local worker processes: forked on Linux (a script needs no ``__main__`` guard and the
    workers start at once), spawned elsewhere."""
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    return cf.ProcessPoolExecutor(max_workers=workers,
                                  mp_context=multiprocessing.get_context(method))


def connect(address: str, timeout: str = "10s"):
    """A dask.distributed Client connected to the scheduler at ``address``.

    Parameters
    ----------
    address : str
        The scheduler's address, e.g. ``"tcp://10.0.0.5:8786"``.
    timeout : str
        How long to try (a dask time string).

    Raises
    ------
    SweepError
        If the scheduler cannot be reached within ``timeout``, or what answers there is
        not a dask scheduler (checked first, see :mod:`hingeless.studies.scheduler`).
    """
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - a dependency
        raise SweepError("--scheduler needs dask.distributed (pip install 'dask[distributed]')")
    from .scheduler import scheduler_problem

    problem = scheduler_problem(address, timeout)
    if problem is not None:
        raise SweepError(f"cannot connect to the dask scheduler at {address!r}: {problem}")
    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError(f"cannot connect to the dask scheduler at {address!r}: "
                         f"{_message(exc)}") from None


def _execute(spec: SweepSpec, todo: Sequence[int], executor: cf.Executor, on_result,
             window: int) -> None:
    """Run the chunks ``todo`` on ``executor``; ``on_result(index, records)`` as they end.

    At most ``window`` tasks are in flight, so a million-point sweep does not queue a
    million futures. An exception in a task cancels the rest and is raised.
    """
    pending: dict = {}
    queue = iter(todo)
    retries: dict = {}

    def refill():
        for index in queue:
            pending[executor.submit(run_chunk, spec, index)] = index
            if len(pending) >= window:
                break

    refill()
    try:
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: pending[f]):
                index = pending.pop(future)
                try:
                    records = future.result()
                except cf.CancelledError:
                    # Cancelled by someone else (e.g. dask cancelling the same task of an
                    # earlier, interrupted run): submit it again, a few times at most.
                    retries[index] = retries.get(index, 0) + 1
                    if retries[index] > 3:
                        raise
                    pending[executor.submit(run_chunk, spec, index)] = index
                    continue
                on_result(index, records)
            refill()
    finally:
        for future in pending:
            future.cancel()


def run_sweep(spec: SweepSpec, *, out=None, resume: bool = False, workers: int | None = None,
              executor: cf.Executor | None = None,
              progress: Callable[[int, int], Any] | None = None):
    """Run a checked sweep and return its Dataset (see :func:`sweep`)."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ParameterError(f"workers must be an integer >= 1, got {workers!r}")
    if workers is not None and executor is not None:
        raise ParameterError("give workers or an executor, not both")
    if resume and out is None:
        raise ParameterError("--resume needs --out (the file of the sweep to continue)")
    total = spec.size
    store = None
    done_points = 0
    results: dict[int, list] = {}
    if out is not None:
        store = SweepStore(out)
        status = store.open(spec.to_dict(), spec.digest(), resume=resume)
        if status == "complete":
            import xarray as xr

            finished = xr.load_dataset(store.out, engine=_engine())
            if finished.attrs.get("output_names") != OUTPUT_NAMES:
                raise StoreError(
                    f"cannot resume: {store.out} was written by an earlier hingeless with"
                    " other output names (decay_rate, mode_name, fraction); run the sweep"
                    " again with another --out (or remove the file)")
            if progress is not None:
                progress(total, total)
            return finished
        damaged = []
        for index in sorted(store.completed()):
            records = store.read_chunk(index)
            if records is not None and [r["point"] for r in records] == list(
                    spec.chunk_range(index)):
                results[index] = records
            else:
                damaged.append(store.chunk_path(index).name)
        if damaged:
            shown = ", ".join(damaged[:5]) + (", ..." if len(damaged) > 5 else "")
            warnings.warn(f"{len(damaged)} damaged chunk{'s' if len(damaged) != 1 else ''} in "
                          f"{store.parts} ({shown}) will be computed again",
                          HingelessWarning, stacklevel=2)
    done_points = sum(len(r) for r in results.values())
    todo = [i for i in range(spec.chunks) if i not in results]
    if progress is not None:
        progress(done_points, total)

    def on_result(index, records):
        nonlocal done_points
        if store is not None:
            store.write_chunk(index, records)
        results[index] = records
        done_points += len(records)
        if progress is not None:
            progress(done_points, total)

    owned = None
    if executor is None:
        if workers is None or workers == 1:
            executor, window = _Serial(), 1
        else:
            used = capped_workers(workers, len(todo))
            if used < workers:
                warnings.warn(f"workers={workers} capped at {used}: the sweep has only "
                              f"{len(todo)} chunk{'s' if len(todo) != 1 else ''} to compute",
                              HingelessWarning, stacklevel=2)
            executor = owned = _process_pool(used)
            window = 2 * used
    else:
        window = 64
    try:
        _execute(spec, todo, executor, on_result, window)
    finally:
        if owned is not None:
            owned.shutdown(wait=True, cancel_futures=True)
    records = [r for index in sorted(results) for r in results[index]]
    dataset = assemble(spec, records)
    if store is not None:
        store.finish(dataset)
    return dataset


def _engine():
    from .store import netcdf_engine

    return netcdf_engine()


def sweep(case: Case | str | None = None, grid=None, theta=None, *, critical: bool = False,
          theta_range=None, out=None, resume: bool = False, workers: int | None = None,
          executor: cf.Executor | None = None, progress: Callable | None = None,
          chunk_points: int | None = None, vacuum: bool = False, band=None,
          min_growth: float = 0.0, **settings):
    """Sweep a grid of parameters: eigenvalues at every θ, or θ_crit at every grid point.

    Parameters
    ----------
    case : Case or str, optional
        The base case (a Case, a built-in name or a case-file path); default
        ``"seed-eq15"``.
    grid : mapping or sequence, optional
        The grid axes: ``{"lambda_lag": [0.02, 0.05, 0.1], "kappa": [...]}`` or a sequence
        of :class:`Axis` or of ``(name, values)`` pairs, outermost axis first. Any Blade or
        Options field; values are validated before anything runs.
    theta : float or sequence of float, optional
        The θ axis of an eigenvalue sweep, solved by continuation from θ = 0; default 0
        [rad]. Not with ``critical`` (give ``theta_range``).
    critical : bool
        Find θ_crit (:func:`hingeless.analyses.stability.critical_pitch`) at every grid point
        instead.
    theta_range : (float, float), optional
        Search range of θ_crit; default (0, 0.6) [rad].
    out : str or os.PathLike, optional
        NetCDF file to write; the work in progress is kept in ``<out>.parts`` chunk by
        chunk (:mod:`hingeless.studies.store`).
    resume : bool
        Continue the sweep stored at ``out`` (only the missing chunks are computed).
    workers : int, optional
        Run on this many local processes (a ProcessPoolExecutor).
    executor : concurrent.futures.Executor, optional
        Run the chunks on this executor, e.g.
        ``distributed.Client(...).get_executor(pure=False)`` (``pure=False``: every
        submission is a task of its own, so a resumed sweep never meets the cancelled
        tasks of the run it resumes).
    progress : callable, optional
        Called as ``progress(done, total)`` (grid points) when the sweep starts and after
        every chunk.
    chunk_points : int, optional
        Grid points per chunk, carried in lockstep; default up to
        :data:`LOCKSTEP_CHUNK` (:data:`CRITICAL_CHUNK` for a critical sweep), and at least
        about 4 chunks.
    vacuum : bool
        No aerodynamic loads (Lock number 0).
    band : (float, float), optional
        Critical sweeps: count only roots with frequencies in (low, high) [per rev]
        (default all; see :func:`hingeless.analyses.stability.critical_pitch`).
    min_growth : float
        Critical sweeps: count a root as unstable only when Re s > min_growth [per rev].
    **settings
        Changes to the base case (any Blade or Options field) that are not swept.

    Returns
    -------
    xarray.Dataset
        See ``docs/sweeps.md``.

    Raises
    ------
    hingeless.errors.ParameterError
        For an empty or inconsistent specification or an unknown parameter.
    hingeless.studies.store.StoreError
        If ``out`` exists (without ``resume``) or belongs to a different sweep.

    Examples
    --------
    >>> ds = sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, critical=True,
    ...            modes=2)  # doctest: +SKIP
    >>> ds.theta_crit.sel(lambda_lag=0.1)  # doctest: +SKIP
    """
    swept = _axes_of(grid)
    overlap = sorted({axis.name for axis in swept} & set(settings))
    if overlap:
        raise ParameterError(f"{overlap[0]} is both set and swept; give it once")
    if critical and theta is not None:
        raise ParameterError("a critical sweep searches theta_range=(start, stop); it takes"
                             " no theta axis")
    if not critical and theta_range is not None:
        raise ParameterError("theta_range is the search range of a critical sweep; give"
                             " theta for the theta axis of an eigenvalue sweep")
    base = resolve_case(case, vacuum=vacuum, **settings)
    thetas = None
    if not critical:
        thetas = check_thetas(0.0 if theta is None else theta, "theta")
    spec = make_spec(base, swept, thetas, critical=critical, theta_range=theta_range,
                     chunk_points=chunk_points, band=band, min_growth=min_growth)
    return run_sweep(spec, out=out, resume=resume, workers=workers, executor=executor,
                     progress=progress)


def _axes_of(grid) -> list:
    if grid is None:
        return []
    if isinstance(grid, Mapping):
        items = list(grid.items())
    else:
        items = list(grid)
    axes = []
    for item in items:
        if isinstance(item, Axis):
            axes.append(Axis(item.name, _axis_values(item.name, list(item.values),
                                                     "grid")))
            continue
        name, values = item
        if isinstance(values, str) and ":" in values:
            axes.append(parse_grid(f"{name}={values}"))
            continue
        if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
            values = [values]
        axes.append(Axis(name, _axis_values(name, list(values), "grid")))
    return axes


# --------------------------------------------------------------------------- assembly


def _grid_coords(spec: SweepSpec) -> dict:
    coords = {}
    for axis in spec.axes:
        unit, description = PARAMETER_UNITS.get(axis.name, ("", axis.name))
        attrs = {"long_name": description}
        if unit:
            attrs["units"] = unit
        coords[axis.name] = ((axis.name,), np.array(axis.values), attrs)
    return coords


def _attrs(spec: SweepSpec, kind: str) -> dict:
    swept = {axis.name for axis in spec.axes}
    # The R̄ model in force, unless it varies over the grid (then the coordinate says it).
    coupling_model = ("per grid point" if swept & {"coupling_model", "model"}
                      else spec.case.options.resolved_coupling_model)
    attrs = {
        "title": f"hingeless {kind} sweep of case {spec.case.name}",
        "hingeless_version": _version(),
        "kind": kind,
        "case": json.dumps(spec.case.to_dict(), sort_keys=True),
        "case_toml": spec.case.to_toml(),
        "coupling_model": coupling_model,
        "grid": json.dumps([[a.name, list(a.values)] for a in spec.axes]),
        "spec_hash": spec.digest(),
        "spec": json.dumps(spec.to_dict(), sort_keys=True),
        "output_names": OUTPUT_NAMES,
        "conventions_note": ("nondimensional: lengths / R, time / (1/Omega) (frequencies and"
                             " real parts per rev), angles in rad; see docs/sweeps.md"
                             + ("; with the rotor_speed axis, per rev of the case's nominal"
                                " speed Omega_0" if SPEED_AXIS in swept else "")),
    }
    if spec.case.rotor is not None:  # an SI case: its reference scales, for Hz and SI units
        attrs.update(reference_attrs(spec.case.rotor))
    sections = _section_attrs(spec)
    if sections is not None:  # the section table's description (docs/sweeps.md)
        attrs["sections"] = json.dumps(sections, sort_keys=True)
    return attrs


def _section_attrs(spec: SweepSpec) -> dict | None:
    """The base case's section-table description (:func:`section_summary`) and, as
    ``per_grid_point``, the entries of it that the grid changes (found at both ends of each
    axis, the others at their first value): those hold the base case's value only."""
    base = section_summary(spec.case.blade, spec.case.rotor)
    if base is None:
        return None
    shape = tuple(len(axis.values) for axis in spec.axes)
    mine = flat_items(base)
    varying = set()
    for k in range(len(shape)):
        for end in {0, shape[k] - 1}:
            index = [0] * len(shape)
            index[k] = end
            case = spec.point_case(int(np.ravel_multi_index(index, shape)))
            other = flat_items(section_summary(case.blade, case.rotor) or {})
            varying |= {key for key in mine.keys() | other.keys()
                        if mine.get(key) != other.get(key)}
    if varying:
        base["per_grid_point"] = sorted(varying)
    return base


def _labels(codes) -> np.ndarray:
    names = np.array(list(LABELS) + [""])
    codes = np.asarray(codes, dtype=int)
    return names[np.where(codes < 0, len(LABELS), codes)]


def assemble(spec: SweepSpec, records: Sequence[dict]):
    """The Dataset of a sweep from its per-point records (any order)."""
    records = sorted(records, key=lambda r: r["point"])
    if len(records) != spec.size or any(r["point"] != i for i, r in enumerate(records)):
        raise SweepError("internal: the sweep's records do not cover the grid")
    if spec.critical:
        return _assemble_critical(spec, records)
    return _assemble_eigen(spec, records)


def _assemble_critical(spec, records):
    import xarray as xr

    shape = spec.shape
    dims = tuple(axis.name for axis in spec.axes)

    def field(name, dtype=float):
        return np.array([r[name] for r in records], dtype=dtype).reshape(shape)

    messages = np.array([str(r["message"]) for r in records], dtype=str).reshape(shape)
    data = {
        "theta_crit": (dims, field("theta_crit"), {
            "units": "rad", "long_name": "critical collective pitch: the start of the search"
            " range where a root is already unstable there (unstable_at_start > 0), else the"
            " first crossing of Re s = 0 (min_growth with a filter); NaN when none"}),
        "label": (dims, _labels(field("label", int)), {
            "long_name": "direction of the root that becomes unstable (lag, flap, torsion;"
            " empty when none)"}),
        "frequency": (dims, field("frequency"), {
            "units": "per rev", "long_name": "frequency of the root at the crossing"}),
        "unstable_at_start": (dims, field("unstable_at_start", np.int64), {
            "units": "1", "long_name": "roots already unstable at the start of the range"
            " (theta_crit is then the start)"}),
        "starts_unstable": (dims, field("unstable_at_start", np.int64) > 0, {
            "long_name": "the blade is unstable at the start of the range (theta_crit ="
            " start)"}),
        "excluded": (dims, _field_or(records, "excluded", 0, np.int64, shape), {
            "units": "1", "long_name": "unstable roots left out by the band and min_growth"
            " filters"}),
        "name": (dims, _field_or(records, "name", "", str, shape), {
            "long_name": "in-vacuo mode the unstable root continues from (e.g. torsion 1;"
            " empty when none)"}),
        "rotating_lag_frequency": (dims, field("lag_frequency"), {
            "units": "per rev", "long_name": "rotating lag frequency (in vacuo, theta = 0,"
            " no precone, torsion rigid)"}),
        "rotating_flap_frequency": (dims, field("flap_frequency"), {
            "units": "per rev", "long_name": "rotating flap frequency (in vacuo, theta = 0,"
            " no precone, torsion rigid)"}),
        "evaluations": (dims, field("evaluations", np.int64), {
            "units": "1", "long_name": "equilibrium and eigen-analyses performed"}),
        "failed": (dims, messages != "", {"long_name": "the point did not converge"}),
        "message": (dims, messages, {"long_name": "error message of a failed point"}),
    }
    attrs = _attrs(spec, "critical")
    attrs["theta_range"] = list(spec.theta_range)
    attrs["theta_range_units"] = "rad"
    attrs["band"] = "all" if spec.band is None else f"{spec.band[0]:g}:{spec.band[1]:g}"
    attrs["min_growth"] = float(spec.min_growth)
    return xr.Dataset(data, coords=_grid_coords(spec), attrs=attrs)


def _field_or(records, name, default, dtype, shape):
    """A per-point field as an array of the grid's shape (``default`` where a record has
    none, e.g. a chunk stored by an older version)."""
    return np.array([r.get(name, default) for r in records], dtype=dtype).reshape(shape)


def _embedded(record, layout_max):
    """First-θ modes and structural mass of a record in the common layout."""
    bending, torsion = (int(v) for v in record["layout"])
    return embed_modes(record["modes"], bending, torsion, size_bending=layout_max[0],
                       size_torsion=layout_max[1], weights=record["weights"])


def _cross_grid(spec, records):
    """Global branches of every point, tracked across the grid axes at the first θ
    (:func:`hingeless.analyses.tracking.track_grid`) in the common coordinate layout."""
    layout_max = (max(int(r["layout"][0]) for r in records),
                  max(int(r["layout"][1]) for r in records))
    points = {}
    for record in records:
        first = _first_values(record)
        if record["frequency"].shape[1] == 0 or first is None:
            continue
        modes, weights = _embedded(record, layout_max)
        points[record["point"]] = (first, modes, weights)
    categorical = {k for k, axis in enumerate(spec.axes) if axis.name in _STRING_OPTIONS}
    try:
        tracked = track_grid(spec.shape, points, categorical=categorical)
        problem = ""
    except Exception as exc:  # noqa: BLE001 - computed chunks must still become a result
        tracked = _untracked_grid(points)
        problem = (f"tracking across the grid failed ({type(exc).__name__}: {_message(exc)});"
                   " branches are numbered per point in ascending frequency, not tracked"
                   " across the grid")
    maps = {r["point"]: tracked.maps.get(r["point"], np.zeros(0, dtype=int)) for r in records}
    confidence = {r["point"]: tracked.confidence.get(r["point"], np.zeros(0))
                  for r in records}
    # The inflow root (one per point, labelled by its state) starting a branch where its
    # neighbour has none (a frozen or quasi-static point) is no uncertain step.
    by_point = {r["point"]: r for r in records}
    for flat, j in tracked.origin:
        if int(by_point[flat].get("inflow_branch", -1)) == j and flat in confidence:
            confidence[flat] = np.array(confidence[flat], dtype=float)
            confidence[flat][j] = 1.0
    return maps, confidence, len(tracked.origin), tracked.origin, problem


def _untracked_grid(points):
    """The fallback when :func:`track_grid` fails: each point's branch j is global branch
    j (its order along θ, ascending frequency at the first θ), confidence 0."""
    from ..analyses.tracking import GridTracking

    maps, confidence, origin = {}, {}, []
    for flat in sorted(points):
        local = len(points[flat][0])
        while len(origin) < local:
            origin.append((flat, len(origin)))
        maps[flat] = np.arange(local)
        confidence[flat] = np.zeros(local)
    return GridTracking(maps=maps, confidence=confidence, origin=origin)


def _first_values(record):
    """Eigenvalues of a record's branches at its first θ, or None if it failed there."""
    if not record["converged"][0]:
        return None
    return -record["decay_rate"][0] + 1j * record["frequency"][0]


def _branch_names(records, origin):
    by_point = {r["point"]: r for r in records}
    counts = {d: 0 for d in DIRECTIONS}
    # Number each direction's branches by frequency where they first appear.
    keyed = []
    for g, (flat, j) in enumerate(origin):
        codes = by_point[flat]["label"][:, j]
        seen = codes[codes >= 0]  # its label where it first has a root
        keyed.append((g, LABELS[int(seen[0])] if seen.size else "branch"))
    names = [""] * len(origin)
    for g, label in keyed:
        counts.setdefault(label, 0)
        counts[label] += 1
        names[g] = f"{label} {counts[label]}"
    return names


def _identity_names(spec, records, origin):
    """Name every global branch by the in-vacuo mode it continues from.

    The roots of each point where global branches start (usually the first point only)
    are named at its first θ as :func:`hingeless.analyses.stability.label_roots` names them (from
    vacuum at θ = 0 by raising the Lock number, then along the continuation in θ), and
    each branch keeps that name along θ and across the grid, where the tracker carries it. Runs in the caller, after the
    chunks are in, so the result does not depend on the executor or on a resume.

    Returns
    -------
    names : list of str
    codes : ndarray of int8
        Index into ``DIRECTIONS`` of each branch's in-vacuo direction.
    vacuum : ndarray
        The in-vacuo frequency of each branch's mode [per rev].
    """
    from scipy.optimize import linear_sum_assignment

    from ..analyses.stability import carry_names
    from ..analyses.stability import sweep as stability_sweep

    by_point = {r["point"]: r for r in records}
    names = [""] * len(origin)
    codes = np.full(len(origin), -1, dtype=np.int8)
    vacuum = np.full(len(origin), np.nan)
    for flat in sorted({f for f, _ in origin}):
        record = by_point[flat]
        try:
            equations = build_equations(spec.point_case(flat))
            path = continuation_path([spec.thetas[0]])[0]
            first = carry_names(equations, stability_sweep(equations, path))[-1]
        except _FAILURES:  # its branches keep their largest-share names
            continue
        found = [r.name for r in first.roots]
        labels = [r.label for r in first.roots]
        frequencies = [np.nan if r.vacuum_frequency is None else r.vacuum_frequency
                       for r in first.roots]
        # The record's branches at the first θ are these roots (the same continuation).
        values = -record["decay_rate"][0] + 1j * record["frequency"][0]
        have = np.flatnonzero(np.isfinite(values))
        roots = first.eigenvalues.real + 1j * np.maximum(first.eigenvalues.imag, 0.0)
        cost = np.abs(values[have][:, None] - roots[None, :])
        rows, cols = linear_sum_assignment(cost)
        local = {int(have[r]): int(c) for r, c in zip(rows, cols)}
        for g, (where, j) in enumerate(origin):
            if where != flat or j not in local:
                continue
            k = local[j]
            names[g] = found[k]
            codes[g] = LABELS.index(labels[k])
            vacuum[g] = frequencies[k]
    seen: dict = {}
    for g, name in enumerate(names):  # a branch that starts elsewhere with a used name
        if not name:
            continue
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            names[g] = f"{name} ({seen[name]})"
    return names, codes, vacuum


def _assemble_eigen(spec, records):
    import xarray as xr

    shape = spec.shape
    dims = tuple(axis.name for axis in spec.axes)
    count = len(spec.thetas)
    maps, grid_confidence, branches, origin, tracking_problem = _cross_grid(spec, records)
    full = shape + (count, branches)

    def blank(fill, dtype=float, extra=()):
        return np.full(full + extra, fill, dtype=dtype)

    frequency, decay, damping = blank(np.nan), blank(np.nan), blank(np.nan)
    label = blank(-1, np.int8)
    mixed = blank(False, bool)
    confidence = blank(np.nan)
    fractions = blank(np.nan, extra=(3,))
    per_theta = {name: np.full(shape + (count,), np.nan) for name in
                 ("tip_flap", "tip_lag", "tip_twist", "inflow", "residual")}
    iterations = np.full(shape + (count,), -1, dtype=np.int64)
    converged = np.zeros(shape + (count,), dtype=bool)
    messages = np.full(shape, "", dtype=object)
    for record in records:
        flat = record["point"]
        at = np.unravel_index(flat, shape) if spec.axes else ()
        mapping = maps[flat]
        if mapping.size:
            conf = np.array(record["confidence"], dtype=float)
            conf[0] = np.where(np.isnan(conf[0]), np.nan, grid_confidence[flat])
            frequency[at][:, mapping] = record["frequency"]
            decay[at][:, mapping] = record["decay_rate"]
            damping[at][:, mapping] = record["damping_ratio"]
            label[at][:, mapping] = record["label"]
            mixed[at][:, mapping] = record["mixed"]
            confidence[at][:, mapping] = conf
            fractions[at][:, mapping] = record["fractions"]
        for name in per_theta:
            per_theta[name][at] = record[name]
        iterations[at] = record["iterations"]
        converged[at] = record["converged"]
        messages[at] = str(record["message"])
    messages = messages.astype(str)
    names = _branch_names(records, origin)
    dominant = label.copy()
    naming = "in vacuo"
    try:
        identity, identity_codes, vacuum_frequency = _identity_names(spec, records, origin)
    except Exception as exc:  # noqa: BLE001 - computed chunks must still become a result
        identity, vacuum_frequency = [], np.full(branches, np.nan)
        naming = (f"naming from vacuum failed ({type(exc).__name__}: {_message(exc)}); branches"
                  " named by their largest kinetic-energy share where first seen")
    if identity:
        for g in range(branches):
            if identity[g]:
                names[g] = identity[g]
                present = dominant[..., g] >= 0
                label[..., g] = np.where(present, identity_codes[g], -1)
        if not all(identity):
            naming = ("in vacuo, except the branches starting where the continuation from"
                      " vacuum failed (named by their largest kinetic-energy share)")
    low = np.isfinite(confidence) & (confidence < LOW_CONFIDENCE)
    if branches:
        unstable = np.where(np.isnan(decay), np.inf, decay).min(axis=-1) < -UNSTABLE_TOLERANCE
    else:
        unstable = np.zeros(shape + (count,), dtype=bool)
    theta_dims = dims + ("theta",)
    mode_dims = theta_dims + ("mode",)
    data = {
        "frequency": (mode_dims, frequency, {
            "units": "per rev", "long_name": "damped frequency Im s (>= 0)"}),
        "real": (mode_dims, -decay, {
            "units": "per rev", "long_name": "real part Re s (positive when unstable)"}),
        "damping_ratio": (mode_dims, damping, {
            "units": "1", "long_name": "damping ratio -Re s / |s|"}),
        "label": (mode_dims, _labels(label), {
            "long_name": "direction of the in-vacuo mode the branch continues from (see"
            " name)"}),
        "dominant": (mode_dims, _labels(dominant), {
            "long_name": "direction holding the largest share of the root's kinetic energy"}),
        "mixed": (mode_dims, mixed, {
            "long_name": f"no direction holds {MIXED_THRESHOLD:.0%} of the kinetic energy"}),
        "fractions": (mode_dims + ("direction",), fractions, {
            "units": "1", "long_name": "kinetic-energy fraction in each direction"}),
        "confidence": (mode_dims, confidence, {
            "units": "1", "long_name": "tracking confidence of the step that reached this"
            " root: min(MAC, margin to the runner-up); at the first theta, from the"
            " neighbouring grid point"}),
        "low_confidence": (mode_dims, low, {
            "long_name": f"tracking confidence below {LOW_CONFIDENCE:g}: check the branch"
            " here"}),
        "unstable": (theta_dims, unstable, {
            "long_name": f"some root has Re s > {UNSTABLE_TOLERANCE:g} per rev"}),
        "tip_flap": (theta_dims, per_theta["tip_flap"], {
            "units": "R", "long_name": "equilibrium tip flap deflection w (up)"}),
        "tip_lag": (theta_dims, per_theta["tip_lag"], {
            "units": "R", "long_name": "equilibrium tip lag deflection v (toward the leading"
            " edge)"}),
        "tip_twist": (theta_dims, per_theta["tip_twist"], {
            "units": "rad", "long_name": "equilibrium tip elastic twist phi (nose up)"}),
        "induced_inflow": (theta_dims, per_theta["inflow"], {
            "units": "Omega R", "long_name": "uniform induced inflow lambda (positive down)"}),
        "residual": (theta_dims, per_theta["residual"], {
            "units": "m Omega^2 R^2", "long_name": "largest Newton residual at the solution"}),
        "iterations": (theta_dims, iterations, {
            "units": "1", "long_name": "Newton iterations (-1 where not solved)"}),
        "converged": (theta_dims, converged, {
            "long_name": "the equilibrium at this theta converged"}),
        "outside_validity": (theta_dims, outside_validity(
            per_theta["tip_flap"], per_theta["tip_lag"], per_theta["tip_twist"]), {
            "long_name": "equilibrium tip deflection beyond the model's range of validity",
            "limits": ", ".join(f"|tip {k}| <= {v:g}" for k, v in VALIDITY_LIMITS.items())}),
        "failed": (dims, messages != "", {
            "long_name": "some theta of this grid point did not converge"}),
        "message": (dims, messages, {"long_name": "error message of a failed point"}),
    }
    coords = _grid_coords(spec)
    coords["theta"] = (("theta",), np.array(spec.thetas), {
        "units": "rad", "long_name": "collective pitch at the root (nose up)"})
    coords["mode"] = (("mode",), np.arange(branches), {
        "long_name": "tracked branch"})
    coords["name"] = (("mode",), np.array(names, dtype=str), {
        "long_name": "branch name: the in-vacuo mode it continues from (its direction and"
        " number in ascending in-vacuo frequency)"})
    coords["vacuum_frequency"] = (("mode",), np.asarray(vacuum_frequency, dtype=float), {
        "units": "per rev", "long_name": "frequency of the branch's in-vacuo mode at theta ="
        " 0 (of the point where the branch starts)"})
    coords["direction"] = (("direction",), np.array(DIRECTIONS))
    attrs = _attrs(spec, "eigenvalues")
    attrs["low_confidence_threshold"] = LOW_CONFIDENCE
    attrs["grid_tracking"] = tracking_problem or "ok"
    attrs["mode_naming"] = naming
    attrs["unstable_tolerance"] = UNSTABLE_TOLERANCE
    return xr.Dataset(data, coords=coords, attrs=attrs)


def load(path) -> "Any":
    """Read a sweep's NetCDF file into memory (an :class:`xarray.Dataset`)."""
    import xarray as xr

    return xr.load_dataset(Path(path), engine=_engine())


__all__ += ["load", "connect", "eigen_point", "eigen_points", "critical_point", "critical_points",
            "assemble", "PARAMETER_UNITS"]
