"""The Dataset of a sweep, assembled once from its per-point records.

The records (:mod:`hingeless.studies.points`, in any order, from any executor or a resumed
store) become the variables of ``docs/sweeps.md``: the eigenvalue sweeps' branches tracked
across the grid and named by the in-vacuo mode they continue from, or the critical sweeps'
θ_crit; units in every variable's attributes and the resolved case, the grid, the package
version and the digest of the specification in the global attributes. They are assembled
once, as plain arrays (:func:`assemble_plain`, a
:class:`~hingeless.studies.plain_dataset.PlainDataset`), which the command line writes to
NetCDF and prints from without xarray, and which :func:`assemble` makes the
:class:`xarray.Dataset` of.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..analyses.stability import MIXED_THRESHOLD, UNSTABLE_TOLERANCE
from ..analyses.tracking import LOW_CONFIDENCE, track_grid
from ..errors import SweepError
from ..model.dimensional import reference_attrs
from ..model.equations import DIRECTIONS
from ..model.summary import section_summary
from ..validation import VALIDITY_LIMITS, outside_validity
from .grid import PARAMETER_UNITS, SPEED_AXIS, SWITCH_OPTIONS, SweepSpec
from .points import (POINT_FAILURES, LABELS, categorical_axes, first_theta_keys,
                     first_theta_names, one_line)
from .plain_dataset import PlainDataset
from .store import flat_items, netcdf_engine

__all__ = ["OUTPUT_NAMES", "assemble", "assemble_plain", "load", "import_for_dataset",
           "import_for_file"]

OUTPUT_NAMES = 2
"""Version of the output names of the sweep Datasets (attribute ``output_names``): 2 since
the one vocabulary of README "Outputs" (``real``, ``name``, ``fractions``, the reference
scales); a finished file without it (``decay_rate``, ``mode_name``, ``fraction``) is not
resumed."""



def _grid_coords(spec: SweepSpec) -> dict:
    coords = {}
    for axis in spec.axes:
        unit, description = PARAMETER_UNITS.get(axis.name, ("", axis.name))
        attrs = {"long_name": description}
        if unit:
            attrs["units"] = unit
        values = np.array(axis.values)
        if axis.name in SWITCH_OPTIONS:  # NetCDF has no booleans: 1 true, 0 false (CF flags)
            values = values.astype(np.int8)
            attrs.update(flag_values=np.array([0, 1], dtype=np.int8),
                         flag_meanings="false true")
        coords[axis.name] = ((axis.name,), values, attrs)
    return coords


def _attrs(spec: SweepSpec, kind: str) -> dict:
    swept = {axis.name for axis in spec.axes}
    # The R̄ model in force, unless it varies over the grid (then the coordinate says it).
    coupling_model = ("per grid point" if swept & {"coupling_model", "model"}
                      else spec.case.options.resolved_coupling_model)
    attrs = {
        "title": f"hingeless {kind} sweep of case {spec.case.name}",
        "hingeless_version": __version__,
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
    """The Dataset of a sweep from its per-point records (any order): the
    :class:`xarray.Dataset` of :func:`assemble_plain`."""
    return assemble_plain(spec, records).to_xarray()


def assemble_plain(spec: SweepSpec, records: Sequence[dict]) -> PlainDataset:
    """The variables and attributes of a sweep's Dataset from its per-point records (any
    order), as plain arrays (:class:`~hingeless.studies.plain_dataset.PlainDataset`:
    written to NetCDF and read without xarray)."""
    records = sorted(records, key=lambda r: r["point"])
    if len(records) != spec.size or any(r["point"] != i for i, r in enumerate(records)):
        raise SweepError("internal: the sweep's records do not cover the grid")
    if spec.critical:
        return _assemble_critical(spec, records)
    return _assemble_eigen(spec, records)


def _assemble_critical(spec, records):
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
    attrs["scan_stride"] = int(spec.scan_stride)
    return PlainDataset(data, _grid_coords(spec), attrs)


def _field_or(records, name, default, dtype, shape):
    """A per-point field as an array of the grid's shape (``default`` where a record has
    none, e.g. a chunk stored by an older version)."""
    return np.array([r.get(name, default) for r in records], dtype=dtype).reshape(shape)


def _cross_grid(spec, records):
    """Global branches of every point, tracked across the grid axes at the first θ
    (:func:`hingeless.analyses.tracking.track_grid`) in the common coordinate layout."""
    points = first_theta_keys(records)
    categorical = categorical_axes(spec)
    try:
        tracked = track_grid(spec.shape, points, categorical=categorical)
        problem = ""
    except Exception as exc:  # noqa: BLE001 - computed chunks must still become a result
        tracked = _untracked_grid(points)
        problem = (f"tracking across the grid failed ({type(exc).__name__}: {one_line(exc)});"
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
    are named at its first θ (:func:`hingeless.studies.points.first_theta_names`: from
    vacuum at θ = 0 by raising the Lock number, then along the continuation in θ), and
    each branch keeps that name along θ and across the grid, where the tracker carries it.
    The names come with the records: the worker that computed a chunk named the branches
    that may start in it (:func:`hingeless.studies.points.name_chunk_origins`); a point
    where a branch starts without names in its record (a start the worker could not see,
    or a chunk stored by an earlier version) is named here, the same way. So the result
    does not depend on the executor, the chunking or a resume.

    Returns
    -------
    names : list of str
    codes : ndarray of int8
        Index into ``DIRECTIONS`` of each branch's in-vacuo direction.
    vacuum : ndarray
        The in-vacuo frequency of each branch's mode [per rev].
    failure : str
        Empty, or the type and message of what made the naming fail (the worker's).
    """
    by_point = {r["point"]: r for r in records}
    names = [""] * len(origin)
    codes = np.full(len(origin), -1, dtype=np.int8)
    vacuum = np.full(len(origin), np.nan)
    for flat in sorted({f for f, _ in origin}):
        record = by_point[flat]
        if "branch_names" in record:
            if str(record["naming_error"]):  # as if it had raised here
                return [], None, None, str(record["naming_error"])
            local = (record["branch_names"], record["branch_codes"], record["branch_vacuum"])
        else:
            try:
                local = first_theta_names(spec.point_case(flat), spec.thetas[0], record,
                                          spec.point_speed(flat))
            except POINT_FAILURES:  # its branches keep their largest-share names
                continue
        for g, (where, j) in enumerate(origin):
            if where != flat or not str(local[0][j]):
                continue
            names[g] = str(local[0][j])
            codes[g] = int(local[1][j])
            vacuum[g] = float(local[2][j])
    seen: dict = {}
    for g, name in enumerate(names):  # a branch that starts elsewhere with a used name
        if not name:
            continue
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            names[g] = f"{name} ({seen[name]})"
    return names, codes, vacuum, ""


def _assemble_eigen(spec, records):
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
        identity, identity_codes, vacuum_frequency, failure = _identity_names(spec, records,
                                                                              origin)
    except Exception as exc:  # noqa: BLE001 - computed chunks must still become a result
        failure = f"{type(exc).__name__}: {one_line(exc)}"
    if failure:
        identity, vacuum_frequency = [], np.full(branches, np.nan)
        naming = (f"naming from vacuum failed ({failure}); branches"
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
    return PlainDataset(data, coords, attrs)



def import_for_dataset() -> None:
    """Import what assembling and writing a sweep's :class:`xarray.Dataset` needs: xarray
    and the NetCDF engine, 0.2–0.3 s in all (dask.array is not needed:
    :func:`hingeless.studies.plain_dataset._variables`,
    :func:`hingeless.studies.store.write_netcdf`), and make a first, one-element Dataset:
    the first one a process makes costs ~0.05 s more than the next (xarray's first check
    for dask collections imports dask's core, which the file's writing needs too).
    :func:`hingeless.studies.sweeps.run_sweep` calls it while its workers compute, so the
    caller's imports overlap their work."""
    import importlib

    engine = "h5netcdf" if netcdf_engine() == "h5netcdf" else "scipy.io"
    for module in ("xarray", engine):
        try:
            importlib.import_module(module)
        except ImportError:  # an optional one; xarray itself then fails where it is used
            pass
    try:
        import xarray  # noqa: F401
    except ImportError:
        return
    PlainDataset({"first": (("first",), np.zeros(1))}, {}, {}).to_xarray()


def import_for_file() -> None:
    """Import what writing a sweep's :class:`PlainDataset` to NetCDF-4 needs (h5netcdf and
    h5py, ~0.04 s; not xarray): :func:`hingeless.studies.sweeps.run_sweep_plain` calls it
    while its workers compute. Without h5netcdf, what the NetCDF-3 fallback needs
    (:func:`import_for_dataset`)."""
    if netcdf_engine() != "h5netcdf":
        import_for_dataset()
        return
    import h5netcdf  # noqa: F401
    import h5py  # noqa: F401


def load(path) -> "Any":
    """Read a sweep's NetCDF file into memory (an :class:`xarray.Dataset`)."""
    import xarray as xr

    return xr.load_dataset(Path(path), engine=netcdf_engine())
