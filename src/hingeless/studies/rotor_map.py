"""Stability maps of a rotor on its support over the support's and the blade's parameters
(ground resonance; the classical map: lag damping against landing-gear damping).

:func:`rotor_map` takes a :class:`~hingeless.model.rotor.RotorCase`, one or more grid
axes (:class:`RotorAxis`: ``support_<field>``, ``support_damping``/``support_stiffness``/
``support_mass`` for x and y together, ``blade_<field>``, or ``rpm``) and a range of rotor
speeds, and at every grid point finds the rotor's least stable behaviour over the range
(:func:`map_point`): the largest real part of any root [1/s], where it is, its branch's
name and the unstable bands. The real part is maximized between the sweep's speeds, not
only sampled at them: inside a band by the band search of
:func:`~hingeless.analyses.rotor_sweep.rotor_sweep` (Brent's method on the edges, a
bounded maximization of the peak), and on a stable point by a bounded maximization of the
largest real part around the sweep's highest samples, so that the map's zero contour is
the stability boundary to the tolerance of those searches; a band narrower than the
speeds' spacing that this search finds is given its edges by Brent's method too.

The grid points run on the studies' one process pool (:mod:`hingeless.studies.execution`)
or any executor, with a progress callback; the result is an xarray Dataset (dims = the
axes, units in the attributes) that :func:`hingeless.studies.store.write_netcdf` writes.
docs/ground-resonance.md, "Stability maps"; docs/theory.md §18.7 for the check against the
closed-form boundary of the isotropic rotor.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import scipy.optimize

from .._version import __version__
from ..analyses.ground_resonance import rotor_stability
from ..analyses.rotor_sweep import (UnstableBand, growth_threshold, growth_threshold_ratio,
                                    grows_slowly, largest_branch_at, rotor_sweep)
from ..errors import ConvergenceError, ParameterError
from ..jsonable import plain_json
from ..model.rotor import (NONDIMENSIONAL_ROTOR_SPEED, ElasticBlade, RotorCase,
                           check_blade_theta, check_rotor_speeds)
from ..validation import capped_workers
from .execution import (SerialExecutor, check_workers, pool_lifetime, process_pool,
                        run_tasks)
from .grid import check_chunk_points

__all__ = ["RotorAxis", "MapPoint", "rotor_axes", "parse_rotor_grid", "map_point",
           "rotor_map", "map_units", "MAX_AXIS_VALUES", "MAX_MAP_POINTS", "MAP_VARIABLES"]

#: Values one axis may have, and grid points a map may have.
MAX_AXIS_VALUES = 1000
MAX_MAP_POINTS = 100_000

#: The x and y fields that one axis sets together (an isotropic support stays isotropic).
BOTH_AXES = {"support_mass": ("support_mass_x", "support_mass_y"),
             "support_stiffness": ("support_stiffness_x", "support_stiffness_y"),
             "support_damping": ("support_damping_x", "support_damping_y")}

_UNITS = {"mass": "kg", "first_moment": "kg m", "inertia": "kg m^2", "hinge_offset": "m",
          "lag_damping": "N m s/rad", "lag_stiffness": "N m/rad", "mass_x": "kg",
          "mass_y": "kg", "stiffness_x": "N/m", "stiffness_y": "N/m", "damping_x": "N s/m",
          "damping_y": "N s/m"}

#: The Dataset's variables: (units, description).
MAP_VARIABLES = {
    "max_real": ("1/s", "largest real part of any root over the rpm range (> 0: unstable)"),
    "peak_rpm": ("rpm", "rotor speed of the largest real part"),
    "name": ("", "name of the tracked branch with the largest real part (at peak_rpm, "
                 "between the sweep's speeds too)"),
    "unstable": ("", "whether a root grows somewhere in the range (max_real above the "
                     "growth threshold)"),
    "slow_growth": ("", "whether max_real is above the method's round-off floor but not above"
                        " the growth threshold, which an elastic blade's model floor raises"
                        " (counted neutral; docs/theory.md §18.6)"),
    "band_count": ("", "number of unstable bands over the range"),
    "start_rpm": ("rpm", "lower edge of the worst unstable band (NaN: none)"),
    "stop_rpm": ("rpm", "upper edge of the worst unstable band (NaN: none)"),
    "method": ("", "multiblade or floquet"),
    "failed": ("", "whether the point failed (see message)"),
    "message": ("", "why the point failed; empty if it did not"),
}


@dataclasses.dataclass(frozen=True)
class RotorAxis:
    """One axis of a rotor map.

    Attributes
    ----------
    name : str
        A name of :func:`rotor_axes`.
    values : tuple of float
        Its values, in order [the parameter's unit].
    """

    name: str
    values: tuple

    def __len__(self) -> int:
        return len(self.values)


def _numeric(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


#: The elastic blade's structural damping ratios, axes of every hingeless rotor (SI or not).
DAMPING_AXES = ("damping_lag", "damping_flap", "damping_torsion")


def blade_case_axes(case: RotorCase) -> tuple[str, ...]:
    """The parameters of a hingeless blade's own case a rotor map can sweep (as
    ``blade_<name>``): the structural damping ratios :data:`DAMPING_AXES` always (the
    classical hingeless map: lag damping against the gear's damping); for a nondimensional
    case without a section table also each of its numeric blade parameters (lambda_lag,
    lock_number, ...). An SI case's other parameters come from its section table and
    rotor, so they are not axes. None for a rigid lag blade."""
    if not isinstance(case.blade, ElasticBlade):
        return ()
    blade = case.blade.case.blade
    if case.blade.case.rotor is not None or blade.sections is not None:
        return DAMPING_AXES
    return tuple(field.name for field in dataclasses.fields(blade)
                 if _numeric(getattr(blade, field.name)))


def rotor_axes(case: RotorCase) -> dict[str, str]:
    """The names a rotor map of ``case`` can sweep, with their units.

    ``rpm``; ``support_<field>`` for each field of the support and ``support_mass``,
    ``support_stiffness``, ``support_damping`` (x and y together); ``blade_<field>`` for
    each numeric field of the blade model and, for a hingeless blade, of its own case
    (:func:`blade_case_axes`, nondimensional).
    """
    axes = {"rpm": "rpm"}
    for name in BOTH_AXES:
        axes[name] = _UNITS[name.split("_", 1)[1] + "_x"]
    for prefix, part in (("support_", case.support), ("blade_", case.blade)):
        for field in dataclasses.fields(part):
            if _numeric(getattr(part, field.name)):
                axes[prefix + field.name] = _UNITS.get(field.name, "")
    for name in blade_case_axes(case):
        axes.setdefault("blade_" + name, "1")
    if isinstance(case.blade, ElasticBlade):
        axes["blade_theta"] = "rad"
    return axes


def _unknown(name: str, case: RotorCase) -> ParameterError:
    if isinstance(case.blade, ElasticBlade) and name[6:] in (
            field.name for field in dataclasses.fields(case.blade.case.blade)):
        return ParameterError(
            f"--grid {name}: the hingeless blade's case is in SI units or has a section "
            f"table, so its {name[6:]} follows from them; its blade axes are "
            f"{', '.join(n for n in rotor_axes(case) if n.startswith('blade_'))}")
    return ParameterError(f"--grid {name}: not an axis of a rotor case; axes are "
                          f"{', '.join(rotor_axes(case))}")


def parse_rotor_grid(spec: str, case: RotorCase) -> RotorAxis:
    """Parse ``--grid NAME=START:STOP:COUNT`` or ``--grid NAME=V1,V2,...`` of a rotor map.

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is malformed, NAME is not an axis of :func:`rotor_axes` (the message
        lists them), a value is not a finite number, or COUNT is not an integer from 1 to
        :data:`MAX_AXIS_VALUES`.
    """
    forms = "NAME=START:STOP:COUNT or NAME=V1,V2,..."
    name, equals, text = spec.partition("=")
    name, text = name.strip(), text.strip()
    if not equals or not name or not text:
        raise ParameterError(f"--grid must be {forms}, got {spec!r}")
    if name not in rotor_axes(case):
        raise _unknown(name, case)

    def number(item: str) -> float:
        try:
            value = float(item)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise ParameterError(f"--grid {name}: {item.strip()!r} is not a finite number "
                                 f"(in {spec!r}; {forms})")
        return value

    parts = text.split(":")
    if len(parts) == 3 and "," not in text:
        start, stop = number(parts[0]), number(parts[1])
        try:
            count = int(parts[2])
        except ValueError:
            count = 0
        if not 1 <= count <= MAX_AXIS_VALUES or (count == 1 and start != stop):
            raise ParameterError(f"--grid {name}: COUNT must be an integer from 2 to "
                                 f"{MAX_AXIS_VALUES} (1 only with START = STOP), got "
                                 f"{parts[2].strip()!r} (in {spec!r})")
        values = [float(v) for v in np.linspace(start, stop, count)]
    elif len(parts) == 1:
        values = [number(item) for item in text.split(",")]
    else:
        raise ParameterError(f"--grid must be {forms}, got {spec!r}")
    if len(set(values)) != len(values):
        raise ParameterError(f"--grid {name}: a value is repeated (in {spec!r})")
    if name == "blade_theta":  # named as typed, not as the blade's field theta
        values = [check_blade_theta(value, "--grid blade_theta") for value in values]
    return RotorAxis(name, tuple(values))


def _settings(axes: Sequence[RotorAxis], index: tuple) -> dict[str, float]:
    """The axes' values at one grid index."""
    return {axis.name: axis.values[i] for axis, i in zip(axes, index)}


def _point_case(case: RotorCase, settings: dict[str, float]) -> RotorCase:
    """The case at one grid point (the ``rpm`` axis is the speed, not the case's)."""
    changes, own = {}, {}
    inner = blade_case_axes(case)
    for name, value in settings.items():
        if name == "rpm":
            continue
        if name.startswith("blade_") and name[6:] in inner:
            own[name[6:]] = value  # a parameter of the hingeless blade's own case
            continue
        for field in BOTH_AXES.get(name, (name,)):
            changes[field] = value
    try:
        case = case.replace(**changes)
        if own:
            case = dataclasses.replace(case, blade=dataclasses.replace(
                case.blade, case=case.blade.case.replace(**own)))
        return case
    except ParameterError as exc:
        shown = ", ".join(f"{k}={v:g}" for k, v in settings.items())
        raise ParameterError(f"--grid at {shown}: {exc}") from None


@dataclasses.dataclass(frozen=True)
class MapPoint:
    """The rotor's least stable behaviour over a range of speeds at one grid point.

    Attributes
    ----------
    max_real : float
        The largest real part of any root over the range [1/s] (NaN if failed).
    peak_rpm : float
        Where [rpm].
    name : str
        The name of the tracked branch that has it.
    unstable : bool
        Whether ``max_real`` exceeds the growth threshold τ
        (:func:`~hingeless.analyses.rotor_sweep.growth_threshold`, that of ``hingeless
        rotor``).
    bands : tuple of UnstableBand
        The unstable bands, in rpm order.
    method : str
    message : str
        Why the point failed; empty if it did not.
    slow_growth : bool
        Whether ``max_real`` is above the method's round-off floor
        (:data:`~hingeless.analyses.rotor_sweep.GROWTH_THRESHOLD` times Ω) but not above
        τ: a growth that only an elastic blade's model floor counts as neutral.
    """

    max_real: float
    peak_rpm: float
    name: str
    unstable: bool
    bands: tuple
    method: str
    message: str = ""
    slow_growth: bool = False

    @property
    def worst(self) -> UnstableBand | None:
        """The band with the largest growth rate (None: stable)."""
        return max(self.bands, key=lambda b: b.peak_real, default=None)

    def to_dict(self) -> dict[str, Any]:
        return {"max_real": self.max_real, "peak_rpm": self.peak_rpm, "name": self.name,
                "unstable": self.unstable, "bands": [b.to_dict() for b in self.bands],
                "method": self.method, "failed": bool(self.message),
                "message": self.message, "slow_growth": self.slow_growth}


def _largest_real(case: RotorCase, method: str) -> Callable[[float], float]:
    return lambda rpm: rotor_stability(case, rpm, method=method).max_real


def map_point(case: RotorCase, rpms: Sequence[float], *,
              method: str | None = None) -> MapPoint:
    """The largest real part of the rotor's roots over a range of speeds, and its bands.

    Parameters
    ----------
    case : RotorCase
    rpms : sequence of float
        Rotor speeds [rpm], > 0, increasing; one speed: its roots only.
    method : str, optional
        ``"multiblade"`` or ``"floquet"``; default as
        :func:`~hingeless.analyses.ground_resonance.rotor_stability` chooses.

    Notes
    -----
    The roots are tracked over the speeds (:func:`~hingeless.analyses.rotor_sweep.
    rotor_sweep`). Each band's peak is the band search's. Where there is none, the largest
    real part f(Ω) = max_j Re λ_j (continuous in Ω) is maximized by a bounded scalar search
    between the neighbours of the sweep's two highest local maxima, and a peak found between
    the speeds is named after the tracked branch whose root has it there
    (:func:`~hingeless.analyses.rotor_sweep.largest_branch_at`), not after the nearest
    sample's least damped root; should that find f > τ (a band narrower than the
    spacing), the band's edges are found by Brent's method between the peak and the
    neighbours.
    """
    chosen = method or ("multiblade" if case.time_invariant else "floquet")
    rpms = [float(r) for r in rpms]
    sweep = rotor_sweep(case, rpms, method=chosen)
    samples = np.array([point.max_real for point in sweep.points])
    names = [point.roots[0].name for point in sweep.points]  # least damped first
    bands = list(sweep.bands)
    if bands:
        worst = max(bands, key=lambda b: b.peak_real)
        return MapPoint(max_real=worst.peak_real, peak_rpm=worst.peak_rpm, name=worst.name,
                        unstable=True, bands=tuple(bands), method=chosen)
    best = int(np.argmax(samples))
    peak = (float(samples[best]), rpms[best], names[best])
    between = False  # whether the peak lies between the sweep's speeds
    if len(rpms) > 1:
        real = _largest_real(case, chosen)
        interior = [j for j in range(len(rpms))
                    if (j == 0 or samples[j] >= samples[j - 1])
                    and (j == len(rpms) - 1 or samples[j] >= samples[j + 1])]
        for j in sorted(interior, key=lambda j: -samples[j])[:2]:
            low, high = rpms[max(j - 1, 0)], rpms[min(j + 1, len(rpms) - 1)]
            found = scipy.optimize.minimize_scalar(
                lambda rpm: -real(rpm), bounds=(low, high), method="bounded",
                options={"xatol": 1e-7 * high})
            if -found.fun > peak[0]:
                peak, between = (float(-found.fun), float(found.x), names[j]), True
    if between:  # named after the branch that carries it there, not the nearest sample's
        branch, _ = largest_branch_at(sweep, peak[1])
        peak = (peak[0], peak[1], sweep.names[branch])
    threshold = growth_threshold(case, chosen, peak[1])
    if peak[0] > threshold and len(rpms) > 1:  # a band between two speeds
        band = _narrow_band(case, chosen, rpms, peak)
        if band is not None:
            bands.append(band)
    return MapPoint(max_real=peak[0], peak_rpm=peak[1], name=peak[2],
                    unstable=peak[0] > threshold, bands=tuple(bands), method=chosen,
                    slow_growth=grows_slowly(case, chosen, peak[0], peak[1]))


def _narrow_band(case: RotorCase, method: str, rpms: list, peak: tuple):
    """The edges of a band found between two sweep speeds, by Brent's method on the
    largest real part less τ (both neighbours of the peak are below τ)."""
    real = _largest_real(case, method)

    def excess(rpm: float) -> float:
        return real(rpm) - growth_threshold(case, method, rpm)

    value, at, name = peak
    k = int(np.searchsorted(rpms, at))
    low, high = rpms[max(k - 1, 0)], rpms[min(k, len(rpms) - 1)]
    edges = []
    for a, b in ((low, at), (at, high)):
        if excess(a) * excess(b) < 0:
            edges.append(float(scipy.optimize.brentq(excess, a, b, xtol=1e-11, rtol=1e-15,
                                                     maxiter=200)))
        else:  # the band reaches the end of the range
            edges.append(float(a if b == at else b))
    return UnstableBand(start_rpm=edges[0], stop_rpm=edges[1], name=name, peak_real=value,
                        peak_rpm=at)


def _single_speed(case: RotorCase, rpm: float, method: str | None) -> MapPoint:
    """The rotor at one speed (an ``rpm`` axis): its least damped root."""
    point = rotor_stability(case, rpm, method=method)
    root = point.roots[0]
    threshold = growth_threshold(case, point.method, rpm)
    return MapPoint(max_real=root.real, peak_rpm=float(rpm), name=root.name,
                    unstable=root.real > threshold, bands=(), method=point.method,
                    slow_growth=grows_slowly(case, point.method, root.real, rpm))


def _chunk(cases: list, rpms: list | None, method: str | None) -> list[MapPoint]:
    """A task: the map points of a list of (case, rpm or None)."""
    out = []
    for case, rpm in cases:
        try:
            if rpm is not None:
                out.append(_single_speed(case, rpm, method))
            else:
                out.append(map_point(case, rpms, method=method))
        except ConvergenceError as exc:
            out.append(MapPoint(max_real=math.nan, peak_rpm=math.nan, name="",
                                unstable=False, bands=(),
                                method=method or "floquet", message=str(exc)))
    return out


def rotor_map(case: RotorCase, axes: Sequence[RotorAxis], rpms: Sequence[float] | None = None,
              *, method: str | None = None, workers: int | None = None,
              executor=None, progress: Callable[[int, int], Any] | None = None,
              chunk_points: int | None = None):
    """A stability map of a rotor over a grid of its support's and blade's parameters.

    Parameters
    ----------
    case : RotorCase
        The base case; each grid point is ``case.replace(...)`` with the axes' values.
    axes : sequence of RotorAxis
        One or more axes (:func:`parse_rotor_grid`), each name once; ``support_damping``
        excludes ``support_damping_x`` and ``_y`` (and so for mass and stiffness).
    rpms : sequence of float, optional
        The rotor speeds [rpm] over which each point's largest real part is found
        (:func:`map_point`); default the case's rpm. Not with an ``rpm`` axis, whose
        points are each at their speed.
    method : str, optional
        ``"multiblade"`` or ``"floquet"``; default per point as
        :func:`~hingeless.analyses.ground_resonance.rotor_stability` chooses.
    workers : int, optional
        Run on this many local processes (:func:`~hingeless.studies.execution.
        process_pool`), at most one per task; default in this process.
    executor : concurrent.futures.Executor, optional
        Run on this executor instead (e.g. a dask client's).
    progress : callable, optional
        ``progress(done, total)`` [grid points] after each finished task.
    chunk_points : int, optional
        Grid points per task; default about a quarter of the grid per worker.

    Returns
    -------
    xarray.Dataset
        Dims the axes (coordinates with units); the variables of :data:`MAP_VARIABLES`;
        attrs ``kind`` = ``"rotor_map"``, ``case`` (JSON), ``grid``, ``rpm_range``,
        ``growth_threshold``, ``hingeless_version``.

    Raises
    ------
    hingeless.errors.ParameterError
        For no axis, an axis given twice or with its x/y part, an ``rpm`` axis together
        with ``rpms``, too many points, a grid value the case refuses (the message names
        the point), or ``workers`` or ``chunk_points`` not an integer >= 1.
    """
    import xarray as xr

    check_workers(workers)
    if chunk_points is not None:
        chunk_points = check_chunk_points(chunk_points)
    axes = list(axes)
    if not axes:
        raise ParameterError("a rotor map needs at least one --grid axis")
    names = [axis.name for axis in axes]
    allowed = rotor_axes(case)
    for axis in axes:
        if axis.name not in allowed:
            raise _unknown(axis.name, case)
        if not axis.values:
            raise ParameterError(f"--grid {axis.name}: no values")
    if len(set(names)) != len(names):
        raise ParameterError(f"--grid: an axis is given twice ({', '.join(names)})")
    for both, parts in BOTH_AXES.items():
        if both in names and set(parts) & set(names):
            raise ParameterError(f"--grid {both} sets {' and '.join(parts)}; give either "
                                 "it or them")
    on_axis = "rpm" in names
    if on_axis and rpms is not None:
        raise ParameterError("--grid rpm gives each point its speed; give it or --rpm, "
                             "not both")
    if on_axis and any(v <= 0 for v in axes[names.index("rpm")].values):
        raise ParameterError("--grid rpm: the speeds must be > 0 [rpm]")
    if on_axis:
        check_rotor_speeds(case, axes[names.index("rpm")].values, "--grid rpm")
    speeds = None if on_axis else [float(r) for r in (rpms if rpms is not None
                                                      else [case.rpm])]
    if speeds is not None and (not speeds or not all(math.isfinite(r) and r > 0 for r in speeds)
                               or any(b <= a for a, b in zip(speeds, speeds[1:]))):
        raise ParameterError(f"the rpm range must be rotor speeds > 0 [rpm], increasing; got "
                             f"{speeds!r}")
    if speeds is not None:
        check_rotor_speeds(case, speeds, "the rpm range")
    shape = tuple(len(axis) for axis in axes)
    size = int(np.prod(shape))
    if size > MAX_MAP_POINTS:
        raise ParameterError(f"--grid: {size} grid points; at most {MAX_MAP_POINTS}")
    indices = list(np.ndindex(*shape))
    points = []
    for index in indices:  # every point's case is checked before anything runs
        settings = _settings(axes, index)
        points.append((_point_case(case, settings), settings.get("rpm")))
    parallel = (workers or 1) if executor is None else 4
    chunk = chunk_points or max(1, math.ceil(size / (4 * parallel)))
    tasks = [(start, _chunk, (points[start:start + chunk], speeds, method))
             for start in range(0, size, chunk)]
    used = capped_workers(workers, len(tasks)) if workers else 1  # no idle process
    pool = process_pool(used) if executor is None and used > 1 else None
    runner = executor or pool or SerialExecutor()
    results: list = [None] * size
    done = [0]

    def collect(start, chunk_result):
        results[start:start + len(chunk_result)] = chunk_result
        done[0] += len(chunk_result)
        if progress is not None:
            progress(done[0], size)

    if progress is not None:
        progress(0, size)
    with pool_lifetime(pool):
        run_tasks(runner, tasks, collect, window=4 * parallel)
    return _dataset(case, axes, speeds, results, shape, xr)


def map_units(case: RotorCase) -> tuple[str, str]:
    """The units of a map's real parts and rotor speeds, as the text, the plot and the
    Dataset's attributes ``real_units`` and ``speed_units`` give them: ``("1/s", "rpm")``,
    or for a nondimensional case ``("per rev", "Ω/Ω₀")`` (its "rpm" are speed ratios and
    its real parts are given per rev of Ω₀, as ``hingeless rotor`` prints them)."""
    return ("per rev", "Ω/Ω₀") if case.nondimensional else ("1/s", "rpm")


def _dataset(case, axes, speeds, results, shape, xr):
    """The map's Dataset from the points in grid (C) order (a nondimensional case's real
    parts per rev of Ω₀, its speeds and support fields nondimensional)."""
    dims = tuple(axis.name for axis in axes)
    nondimensional = case.nondimensional
    real_scale = 1.0 / NONDIMENSIONAL_ROTOR_SPEED if nondimensional else 1.0
    real_units, speed_units = map_units(case)

    def grid(values, dtype):
        return np.array(values, dtype=dtype).reshape(shape)

    worst = [p.worst for p in results]
    data = {
        "max_real": grid([p.max_real * real_scale for p in results], float),
        "peak_rpm": grid([p.peak_rpm for p in results], float),
        "name": grid([p.name for p in results], object),
        "unstable": grid([p.unstable for p in results], bool),
        "slow_growth": grid([p.slow_growth for p in results], bool),
        "band_count": grid([len(p.bands) for p in results], np.int64),
        "start_rpm": grid([w.start_rpm if w else math.nan for w in worst], float),
        "stop_rpm": grid([w.stop_rpm if w else math.nan for w in worst], float),
        "method": grid([p.method for p in results], object),
        "failed": grid([bool(p.message) for p in results], bool),
        "message": grid([p.message for p in results], object),
    }
    variables = {}
    for name, values in data.items():
        unit, description = MAP_VARIABLES[name]
        if nondimensional and unit:  # "1/s" -> per rev of Ω₀, "rpm" -> Ω/Ω₀
            description += " [per rev of Ω₀]" if unit == "1/s" else " [Ω/Ω₀]"
            unit = "1"
        attrs = {"long_name": description}
        if unit:
            attrs["units"] = unit
        if values.dtype == object:
            values = values.astype(str)
        variables[name] = (dims, values, attrs)
    units = rotor_axes(case)
    if nondimensional:  # the support's and the rpm axis's values are in m₀, R and Ω₀
        units = {name: ("1" if name == "rpm" or name.startswith("support_") else unit)
                 for name, unit in units.items()}
    coords = {axis.name: ((axis.name,), np.array(axis.values, dtype=float),
                          {"units": units[axis.name], "long_name": axis.name})
              for axis in axes}
    methods = sorted({p.method for p in results})
    attrs = {
        "title": f"hingeless rotor stability map of case {case.name}",
        "hingeless_version": __version__,
        "kind": "rotor_map",
        "case": json.dumps(plain_json(_case_record(case, axes)), sort_keys=True,
                           default=lambda value: (value.tolist() if hasattr(value, "tolist")
                                                  else str(value))),
        "grid": json.dumps([[a.name, list(a.values)] for a in axes]),
        "rpm_range": json.dumps(speeds),
        "growth_threshold": json.dumps({m: growth_threshold_ratio(case, m) for m in methods}),
        "real_units": real_units,
        "speed_units": speed_units,
        "conventions_note": ("nondimensional case: speeds Ω/Ω₀, the support in m₀, R and Ω₀,"
                             " max_real per rev of Ω₀; " if nondimensional else "SI units; ")
                            + ("max_real is the largest real part of any root over"
                               " rpm_range (each point at its own speed with an rpm axis), "
                               "maximized between the sweep's speeds; unstable where it "
                               "exceeds growth_threshold times the rotor speed"
                               + ("" if nondimensional else " [rad/s]")
                               + "; see docs/ground-resonance.md"),
    }
    return xr.Dataset(variables, coords=coords, attrs=attrs)


#: The value a map's case record holds for a field that is a grid axis: the base case's
#: value does not hold at the points (``grid`` has theirs).
AXIS_IN_RECORD = "grid axis {name}"


def _case_record(case: RotorCase, axes: Sequence[RotorAxis] = ()) -> dict:
    """The case as plain data (its blade, support and rotor fields), each field that an
    axis sets holding :data:`AXIS_IN_RECORD` (e.g. the blade's ``theta`` of a
    ``blade_theta`` axis: ``"grid axis blade_theta"``) instead of the base case's value."""
    record = dataclasses.asdict(case)
    record["inoperative_dampers"] = list(case.inoperative_dampers)
    record["blade_model"] = type(case.blade).__name__
    inner = blade_case_axes(case)
    for axis in axes:
        marker = AXIS_IN_RECORD.format(name=axis.name)
        if axis.name == "rpm":
            record["rpm"] = marker
        elif axis.name.startswith("blade_") and axis.name[6:] in inner:
            record["blade"]["case"]["blade"][axis.name[6:]] = marker
        elif axis.name.startswith("blade_"):
            record["blade"][axis.name[6:]] = marker
        else:
            for field in BOTH_AXES.get(axis.name, (axis.name,)):
                record["support"][field[8:]] = marker
    return record
