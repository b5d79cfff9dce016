"""Results of a sweep that are never lost: a directory of chunks, then one NetCDF file.

A sweep that writes to ``OUT`` (a NetCDF file) keeps its work in progress in the directory
``OUT.parts``:

* ``manifest.json``: the sweep's specification (resolved case, grid, θ axis or range, chunk
  layout, package version) and its SHA-256 digest;
* ``chunk-NNNNNN.npz``: the results of one completed chunk of grid points, as plain arrays.

Every file is written under a temporary name in the same directory, flushed to disk and
then renamed over its final name (:func:`os.replace` is atomic on POSIX and Windows), so a
process killed at any moment leaves each chunk either complete or absent, never half
written. A resumed sweep checks the digest (a store made from a different case, grid or
θ axis is refused before anything is touched), skips the chunks that are there and
computes the rest; the final Dataset is assembled from the chunks in grid order, written
to ``OUT`` atomically, and only then is ``OUT.parts`` removed. The assembled result does
not depend on the order in which chunks were completed, nor on how many runs it took.

Only the calling process writes files; workers return data.
"""

from __future__ import annotations

import functools
import importlib.util
import json
import os
import re
import shutil
import uuid
import zipfile
from pathlib import Path

import numpy as np

from ..errors import DifferentSweepError, StoreError
from ..validation import ends_in_separator
from .plain_dataset import PlainDataset

__all__ = ["StoreError", "SweepStore", "atomic_write", "netcdf_engine", "MANIFEST_NAME",
           "POINT_KEYS"]

MANIFEST_NAME = "manifest.json"
STORE_FORMAT = 1
_CHUNK = re.compile(r"^chunk-(\d{6,})\.npz$")

#: The keys of every point's record, by the sweep's kind (``SweepSpec.to_dict()["kind"]``):
#: those the Dataset is assembled from (:mod:`hingeless.studies.dataset`). A chunk with a
#: point without one of them is foreign or damaged, and computed again (tested: a record
#: without any other key still assembles). A θ_crit point's are single values.
POINT_KEYS = {
    "critical": ("message", "theta_crit", "label", "frequency", "unstable_at_start",
                 "evaluations", "lag_frequency", "flap_frequency"),
    "eigenvalues": ("message", "tip_flap", "tip_lag", "tip_twist", "inflow", "residual",
                    "iterations", "converged", "frequency", "decay_rate", "damping_ratio",
                    "label", "mixed", "confidence", "fractions", "modes", "layout",
                    "weights"),
}


def netcdf_engine() -> str:
    """The xarray engine used for NetCDF files: ``"h5netcdf"`` (NetCDF-4) when h5py is
    installed, else ``"scipy"`` (NetCDF-3, which xarray reads back the same way)."""
    if importlib.util.find_spec("h5netcdf") and importlib.util.find_spec("h5py"):
        return "h5netcdf"
    return "scipy"


def _fsync_directory(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write(path, write, before_replace=None) -> None:
    """Write a file by ``write(temporary_path)`` and rename it over ``path`` atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Final file name.
    write : callable
        Called with the temporary path (in the same directory); it must create the file.
    before_replace : callable, optional
        Called after the temporary file is written and flushed, before it is renamed: what
        must be done before the file may take its name (an exception there leaves ``path``
        as it was).
    """
    path = Path(path)
    temporary = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    try:
        write(temporary)
        with open(temporary, "rb+") as handle:
            os.fsync(handle.fileno())
        if before_replace is not None:
            before_replace()
        os.replace(temporary, path)
    except BaseException:
        try:
            temporary.unlink()
        except OSError:
            pass
        raise
    _fsync_directory(path.parent)


def _one_column(values: list) -> bool:
    """Whether the values of one key at the points of a chunk (None where a point has
    none) stack into one array that gives each back unchanged: all there, of one shape and
    of one dtype (single strings or bytes: of one kind, their lengths may differ, each
    reads back as the same ``numpy.str_`` or ``numpy.bytes_``)."""
    if not values or any(v is None for v in values):
        return False
    first = values[0]
    for value in values[1:]:
        if value.shape != first.shape:
            return False
        if value.dtype != first.dtype and not (value.dtype.kind == first.dtype.kind
                                               and first.dtype.kind in "US"
                                               and first.ndim == 0):
            return False
    return first.dtype.kind != "O"


def _json_bytes(data) -> bytes:
    return (json.dumps(data, indent=1, sort_keys=True) + "\n").encode("utf-8")


def flat_items(record: dict, prefix: str = "") -> dict:
    """A nested JSON record as {"a.b": value}, lists as tuples (hashable, comparable)."""
    out = {}
    for key, value in record.items():
        name = prefix + str(key)
        if isinstance(value, dict):
            out.update(flat_items(value, name + "."))
        else:
            out[name] = tuple(value) if isinstance(value, list) else value
    return out


def differences(stored: dict, current: dict) -> list:
    """The entries (``"a.b"``, stored value, current value) in which two sweep
    specifications differ, sorted by name (None where one has no such entry)."""
    a, b = flat_items(stored), flat_items(current)
    return [(key, a.get(key), b.get(key)) for key in sorted(a.keys() | b.keys())
            if a.get(key) != b.get(key)]


def describe_difference(stored: dict, current: dict, limit: int = 3) -> str:
    """A short text of how two sweep specifications differ (``key: stored vs current``)."""
    found = differences(stored, current)

    def text(value):
        return json.dumps(list(value) if isinstance(value, tuple) else value)

    def show(value, start):
        if value is None:  # an entry one specification has not (e.g. a default left out)
            return "not given"
        whole = text(value)
        if len(whole) <= 40:
            return whole
        return ("..." if start else "") + whole[start:start + 37] + (
            "..." if len(whole) > start + 37 else "")

    def shown(a, b):
        """Both values, long ones cut from the element where they first differ (two grids
        of 12 and 13 values of one axis begin alike)."""
        if a is None or b is None:
            return show(a, 0), show(b, 0)
        first, second = text(a), text(b)
        same = next((k for k, (x, y) in enumerate(zip(first, second)) if x != y),
                    min(len(first), len(second)))
        start = 0
        if same > 30:  # from the element they first differ in (the prefix is common)
            cut = first.rfind(", ", 0, same)
            start = cut + 2 if cut > 0 else same - 12
        return show(a, start), show(b, start)

    parts = [f"{key} {{}} there, {{}} here".format(*shown(a, b)) for key, a, b in found[:limit]]
    if len(found) > limit:
        parts.append(f"and {len(found) - limit} more")
    return "; ".join(parts)


#: The command-line options of the entries of a sweep's specification that have options of
#: their own, the option that gives any value first: the one table of their spellings, for
#: the library's refusals and the command line's (:func:`options_of`).
OPTIONS_OF = {"kind": ("--critical",), "axes": ("--grid",), "theta": ("--theta",),
              "theta_range": ("--theta",), "chunk_points": ("--chunk-size",),
              "band": ("--band",), "min_growth": ("--min-growth",),
              "scan_stride": ("--scan-stride",), "case.name": ("--case",),
              "case.model": ("--model", "--set model"),
              "case.lock_number": ("--vacuum", "--set lock_number")}

#: The entries of a case that only a case file gives (tables).
CASE_FILE_ONLY = ("sections", "rotor")


def options_of(key: str) -> tuple:
    """The command-line options that give the entry ``key`` of a sweep's specification.

    Parameters
    ----------
    key : str
        The entry, as :func:`differences` names it (``"chunk_points"``, ``"case.kappa"``).

    Returns
    -------
    tuple of str
        ``("--chunk-size",)`` for ``chunk_points``; for a field of the case, ``--set`` last:
        ``("--set kappa",)`` (``case.kappa``), ``("--vacuum", "--set lock_number")``
        (``case.lock_number``); ``("--case",)`` for a table only a case file gives
        (``case.sections``); ``(key,)`` for an entry no option gives.
    """
    if key in OPTIONS_OF:
        return OPTIONS_OF[key]
    if not key.startswith("case."):
        return (key,)
    field = key.split(".")[1]
    return ("--case",) if field in CASE_FILE_ONLY else (f"--set {field}",)


def _options_of(keys) -> list:
    """The command-line options that give the entries ``keys`` of a specification (``--vacuum
    or --set lock_number`` where two can), each once, in the order of ``keys``."""
    options = []
    for key in keys:
        option = " or ".join(options_of(key))
        if option not in options:
            options.append(option)
    return options


def _resume_advice(stored: dict, current: dict) -> str:
    """What to do when ``--resume`` finds another sweep's store or file: the
    ``--chunk-size`` it was made with if that is the only difference (e.g. an earlier
    default); the version that made it if that differs (chunks of two versions are not
    mixed); else the options that differ (``--chunk-size`` only alone: with others it is
    the default that follows the grid), given as they were, or another ``--out``."""
    if not stored:  # not a hingeless sweep file
        return "choose another --out"
    keys = [key for key, _, _ in differences(stored, current)]
    if keys == ["chunk_points"]:
        return f"add --chunk-size {stored['chunk_points']} to resume it"
    made_by, this = stored.get("hingeless_version"), current.get("hingeless_version")
    if "hingeless_version" in keys:
        return (f"it was made by hingeless {made_by or '(unknown version)'} and this is "
                f"{this}: finish it with that version, or choose another --out")
    # With others, chunk_points is the default that follows the grid, not an option given.
    options = _options_of([key for key in keys if key != "chunk_points"])
    if not options:  # the digests differ, the specifications do not: a manifest edited
        return "choose another --out"
    shown = ", ".join(options[:-1]) + " and " + options[-1] if len(options) > 1 else options[0]
    case = any(option.startswith("--set ") for option in options)
    return (f"give the same {shown}{' (or case file)' if case else ''} to resume it, or "
            "choose another --out")


#: The places a store's ``made_with`` may name for the grid and the θ axis (the option, the
#: case file's table, or neither).
MADE_WITH = {"grid": ("--grid", "[sweep]", "none"), "theta": ("--theta", "[sweep]", "default")}


def _made_with(manifest: dict) -> dict:
    """The manifest's record of where its sweep's specification was taken from, the
    entries of :data:`MADE_WITH` only (an edited manifest's others are not recorded); {}
    for a store made before it was recorded, or by the library (nothing said)."""
    made_with = manifest.get("made_with")
    if not isinstance(made_with, dict):
        return {}
    return {key: value for key, value in made_with.items()
            if isinstance(value, str) and value in MADE_WITH.get(key, ())}


class SweepStore:
    """The chunk directory of one sweep written to ``out``.

    Parameters
    ----------
    out : str or os.PathLike
        The NetCDF file the sweep ends in; the chunks live in ``<out>.parts``.

    Raises
    ------
    StoreError
        If ``out`` is text ending in a path separator (a folder's name).
    """

    def __init__(self, out):
        if ends_in_separator(out):  # Path("adir.nc/") is Path("adir.nc"): check the text
            raise StoreError(f"cannot write {out}: it ends in a path separator (the name of a"
                             " folder); give the path of a .nc file")
        self.out = Path(out)
        self.parts = self.out.with_name(self.out.name + ".parts")
        self.manifest_path = self.parts / MANIFEST_NAME
        self.kind = None  # the sweep's kind, once opened: what its chunks' points hold

    # ---------------------------------------------------------------- opening
    def open(self, spec: dict, digest: str, *, resume: bool,
             made_with: dict | None = None) -> str:
        """Check the output against this sweep and prepare it; nothing is touched on error.

        Parameters
        ----------
        spec : dict
            The sweep's specification (JSON-ready).
        digest : str
            Its SHA-256 digest.
        resume : bool
            Continue a store (or accept a finished file) of the same sweep; one of them
            must be there.
        made_with : dict, optional
            Where the caller took the specification from (the command line: ``{"grid":
            "--grid", "theta": "--theta"}``, ``"[sweep]"`` for the case file's table,
            ``"none"`` or ``"default"`` for neither), recorded in a new store's manifest
            (not in the digest: the same sweep however given) and given back by
            :class:`~hingeless.errors.DifferentSweepError` when another sweep resumes it.

        Returns
        -------
        str
            ``"new"`` (an empty store was made), ``"resume"`` (chunks may be there) or
            ``"complete"`` (``out`` already holds this sweep's result).

        Raises
        ------
        StoreError
            If ``out`` or its store exists and ``resume`` is False, if they belong to a
            different sweep, if ``resume`` is True and neither exists (nothing to
            continue: a sweep is started without it), or if the directory of ``out`` does
            not exist.
        """
        out, parts = self.out, self.parts
        self.kind = spec.get("kind")
        if not out.parent.is_dir():
            raise StoreError(f"cannot write {out}: directory {out.parent} does not exist")
        if out.is_dir():
            raise StoreError(f"--out {out} is a directory; give the path of a .nc file")
        if not resume:
            if parts.exists():
                raise StoreError(
                    f"{parts} holds a partial sweep: add --resume to continue it, or remove it"
                )
            if out.exists():
                raise StoreError(f"{out} exists: add --resume to keep it, or choose another --out")
        elif parts.exists():
            stored = self.read_manifest()
            if stored.get("digest") != digest:
                made = stored.get("spec", {})
                difference = describe_difference(made, spec)
                raise DifferentSweepError(
                    f"cannot resume: {parts} was made by a different sweep"
                    f"{' (' + difference + ')' if difference else ''}; "
                    f"{_resume_advice(made, spec)}", found=f"{parts} was made by",
                    stored=made, current=spec, made_with=_made_with(stored)
                )
            self._clean_temporaries()
            return "resume"
        elif out.exists():
            attrs = self._finished_attrs()
            if attrs.get("spec_hash") != digest:
                try:
                    made = json.loads(attrs["spec"])
                    difference = describe_difference(made, spec)
                except (KeyError, TypeError, ValueError):
                    raise StoreError(f"cannot resume: {out} is not a hingeless sweep file; "
                                     "choose another --out") from None
                raise DifferentSweepError(
                    f"cannot resume: {out} holds the result of a different sweep"
                    f"{' (' + difference + ')' if difference else ''}; "
                    f"{_resume_advice(made, spec)}", found=f"{out} holds the result of",
                    stored=made, current=spec
                )
            return "complete"
        else:  # resume asked for, and nothing there: a mistyped --out would start afresh
            raise StoreError(f"--resume: nothing to resume at {out} (no chunks in {parts} and"
                             " no finished file); run without --resume to start")
        parts.mkdir()
        manifest = {"format": STORE_FORMAT, "digest": digest, "spec": spec}
        if made_with:
            manifest["made_with"] = made_with
        atomic_write(self.manifest_path, lambda p: p.write_bytes(_json_bytes(manifest)))
        return "new"

    def read_manifest(self) -> dict:
        """The manifest of the store (raises StoreError if unreadable)."""
        try:
            data = json.loads(self.manifest_path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise StoreError(f"cannot resume: {self.manifest_path} is missing or unreadable"
                             f" ({type(exc).__name__})") from None
        if not isinstance(data, dict) or data.get("format") != STORE_FORMAT:
            raise StoreError(f"cannot resume: {self.manifest_path} is not a hingeless sweep"
                             " manifest of this version")
        return data

    def _finished_attrs(self) -> dict:
        import xarray as xr

        try:
            with xr.open_dataset(self.out, engine=netcdf_engine()) as ds:
                return dict(ds.attrs)
        except Exception:  # noqa: BLE001 - any unreadable file is "not this sweep"
            return {}

    def _clean_temporaries(self) -> None:
        for path in self.parts.glob(".*.tmp-*"):
            try:
                path.unlink()
            except OSError:
                pass

    # ---------------------------------------------------------------- chunks
    def chunk_path(self, index: int) -> Path:
        """File of chunk ``index``."""
        return self.parts / f"chunk-{index:06d}.npz"

    def completed(self) -> set:
        """Indices of the chunks on disk."""
        done = set()
        for path in self.parts.iterdir():
            match = _CHUNK.match(path.name)
            if match:
                done.add(int(match.group(1)))
        return done

    def write_chunk(self, index: int, points: list) -> None:
        """Write the results of one chunk (a list of per-point dicts of arrays).

        A key that every point has, with values of one shape and one dtype (strings: of one
        kind), is one array ``"c.KEY"`` with the points along its first axis; any other as
        one array per point, ``"J.KEY"`` (J the point's place in the chunk).
        :meth:`read_chunk` reads both, and chunks of the one-array-per-point layout alone
        (written before 2026-12-24). A chunk of 256 θ_crit points is 11 arrays instead of
        2,561, written in a few ms instead of ~60 (the caller's CPU while its workers
        compute; measured in docs/speed-history.md, *Outside the searches*).
        """
        arrays = {"points": np.array([p["point"] for p in points], dtype=np.int64)}
        keys = [key for key in points[0] if key != "point"] if points else []
        separate = set()
        for key in keys:
            values = [np.asarray(p[key]) if key in p else None for p in points]
            if _one_column(values):
                arrays[f"c.{key}"] = np.stack(values)
            else:
                separate.add(key)
        for j, record in enumerate(points):
            for key, value in record.items():
                if key != "point" and (key in separate or key not in keys):
                    arrays[f"{j}.{key}"] = np.asarray(value)

        def write(path):
            with open(path, "wb") as handle:
                np.savez(handle, **arrays)

        atomic_write(self.chunk_path(index), write)

    def read_chunk(self, index: int) -> list | None:
        """The per-point records of chunk ``index``, or None if the file is unreadable or
        not a chunk of this sweep's kind (a point without its ``message``, or, once the
        store is opened, without a key of :data:`POINT_KEYS`)."""
        try:
            with np.load(self.chunk_path(index), allow_pickle=False) as data:
                points = data["points"]
                records = [{"point": int(p)} for p in points]
                for key in data.files:
                    if key == "points":
                        continue
                    j, _, name = key.partition(".")
                    value = data[key]
                    if j == "c":
                        if len(value) != len(records):
                            return None
                        for record, row in zip(records, value):
                            record[name] = row
                    else:
                        records[int(j)][name] = value[()] if value.ndim == 0 else value
        except (OSError, ValueError, KeyError, EOFError, IndexError, TypeError,
                zipfile.BadZipFile):  # a damaged or foreign file: computed again
            return None
        keys = POINT_KEYS.get(self.kind, ("message",))
        for record in records:
            # Every point's record has a message (empty: no failure) and its kind's keys.
            if any(key not in record for key in keys):
                return None
            if self.kind == "critical" and any(np.ndim(record[key]) for key in keys):
                return None
            record["message"] = str(record["message"])
        return records

    # ---------------------------------------------------------------- the end
    def finish(self, dataset, before_replace=None) -> None:
        """Write the assembled Dataset (an :class:`xarray.Dataset` or a
        :class:`~hingeless.studies.plain_dataset.PlainDataset`) to ``out`` atomically
        (:func:`write_netcdf`; ``before_replace`` as in :func:`atomic_write`), then remove
        the chunks."""
        write_netcdf(dataset, self.out, before_replace)
        shutil.rmtree(self.parts, ignore_errors=True)


def write_netcdf(dataset, path, before_replace=None) -> None:
    """Write a Dataset to a NetCDF file atomically (temporary name, then rename).

    Parameters
    ----------
    dataset : xarray.Dataset or PlainDataset
        What to write. A :class:`~hingeless.studies.plain_dataset.PlainDataset` is written
        with h5netcdf alone (its ``write_netcdf4``: the file xarray writes of its Dataset,
        byte for byte, without importing xarray); without h5netcdf, through xarray
        (NetCDF-3, the scipy engine).
    path : str or os.PathLike
        The file.
    before_replace : callable, optional
        See :func:`atomic_write`.
    """
    engine = netcdf_engine()
    if isinstance(dataset, PlainDataset):
        if engine == "h5netcdf":
            atomic_write(path, dataset.write_netcdf4, before_replace)
            return
        dataset = dataset.to_xarray()
    atomic_write(path, lambda p: _to_netcdf(dataset, p, engine), before_replace)


def _to_netcdf(dataset, path, engine: str) -> None:
    """``dataset.to_netcdf(path, engine=engine)``, the h5netcdf file written through
    xarray's own store with the HDF5 lock given: ``to_netcdf`` asks dask which scheduler
    is active to choose its write lock, which imports dask.distributed (0.2–0.3 s, a fifth
    of a 1,240-point sweep from the command line) for a file this process alone writes.
    The file read back is the same Dataset (``identical``, tested); the store is
    :func:`_netcdf4_store`'s, which does not import dask.array."""
    if engine != "h5netcdf":
        dataset.to_netcdf(path, engine=engine)
        return
    from xarray.backends.locks import HDF5_LOCK

    store = _netcdf4_store().open(path, mode="w", lock=HDF5_LOCK)
    try:
        dataset.dump_to_store(store)
    finally:
        store.close()


@functools.lru_cache(maxsize=1)
def _netcdf4_store():
    """xarray's :class:`~xarray.backends.H5NetCDFStore` with one step taken directly.

    Before a variable is written, xarray's NetCDF-4 stores run it through two string
    coders (unicode to bytes where asked, bytes to characters); for a numpy array of
    numbers or of unicode strings (``dtype.kind`` in ``"biufU"``) without the ``"S1"``
    encoding, neither changes anything but makes a new Variable of the same dims, data,
    attributes and encoding, and that new Variable asks whether its data is a dask array,
    which imports dask.array (0.1–0.3 s) for a file with no dask array in it. This store
    makes that Variable directly (``fastpath``) and leaves every other variable to
    xarray's coders; the file is bit for bit the one ``to_netcdf`` writes (tested: each
    variable of a sweep encoded both ways is ``identical``, encoding included).
    """
    from xarray import Variable
    from xarray.backends import H5NetCDFStore

    class NetCDF4Store(H5NetCDFStore):
        def encode_variable(self, variable, name=None):
            if (self.format != "NETCDF4_CLASSIC" and type(variable.data) is np.ndarray
                    and variable.dtype.kind in "biufU"
                    and variable.encoding.get("dtype") != "S1"):
                return Variable(variable.dims, variable.data, variable.attrs.copy(),
                                variable.encoding.copy(), fastpath=True)
            return super().encode_variable(variable, name=name)

    return NetCDF4Store
