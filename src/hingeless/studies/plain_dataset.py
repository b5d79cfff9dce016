"""A Dataset held as plain numpy arrays, and its NetCDF-4 file written without xarray.

A sweep's result is assembled once (:mod:`hingeless.studies.dataset`) as a
:class:`PlainDataset`: its data variables and coordinates, each a :class:`Field` (dims,
values, attributes), and its global attributes. From it,

* :meth:`PlainDataset.to_xarray` makes the :class:`xarray.Dataset` that
  :func:`hingeless.studies.sweeps.run_sweep` returns, and
* :meth:`PlainDataset.write_netcdf4` writes the NetCDF-4 file with h5netcdf alone, byte for
  byte the file xarray writes of that Dataset (``to_netcdf(engine="h5netcdf")``, tested),
  so the command line writes a sweep without importing xarray or pandas (~0.2 s of a
  1,240-point sweep's 0.5–1 s).

The writer reproduces what xarray does with such a Dataset, step for step (xarray 2026.9,
``conventions.encode_dataset_coordinates``, ``conventions.cf_encoder`` and
``backends.H5NetCDFStore``), for the dtypes a sweep holds (floats, signed and unsigned
integers, booleans, unicode strings; anything else is refused, see :func:`encodable`):

1. the global attributes, in order;
2. the dimensions, in the order they first appear over the variables (data variables,
   then coordinates);
3. each variable in that order: created with its dtype (unicode strings as variable-length
   UTF-8 strings, booleans as ``int8``) and, for floats, ``_FillValue`` NaN (which
   h5netcdf writes as the first attribute); then its attributes in order, then
   ``coordinates`` (the names of the non-dimension coordinates whose dimensions it holds,
   sorted, for a variable that is not one of them), then ``dtype = "bool"`` for booleans;
   then its values;
4. a global ``coordinates`` attribute for non-dimension coordinates no variable names.

h5netcdf itself makes the dimension scales and their ``_Netcdf4Dimid`` and
``_Netcdf4Coordinates`` attributes, as it does for xarray.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from ..errors import SweepError

__all__ = ["Field", "PlainDataset", "encodable"]

#: ``dtype.kind`` of the values the NetCDF-4 writer takes: booleans, signed and unsigned
#: integers, floats, unicode strings.
ENCODABLE_KINDS = "biufU"


class Field(NamedTuple):
    """One variable of a :class:`PlainDataset`.

    Attributes
    ----------
    dims : tuple of str
        The names of its dimensions, one per axis of ``values``.
    values : numpy.ndarray
        Its values.
    attrs : dict
        Its attributes (units, long name, ...), in the order they are written.
    """

    dims: tuple
    values: np.ndarray
    attrs: dict

    @property
    def size(self) -> int:
        """Number of values [-]."""
        return int(self.values.size)


def _field(name: str, entry) -> Field:
    """A :class:`Field` from a Field or a ``(dims, values[, attrs])`` tuple."""
    dims, values, *rest = entry
    if len(rest) > 1:
        raise SweepError(f"internal: variable {name!r} is (dims, values[, attrs]), got"
                         f" {len(entry)} items")
    dims = tuple(dims)
    values = np.asarray(values)
    if values.ndim != len(dims):
        raise SweepError(f"internal: variable {name!r} has {values.ndim} axes for the"
                         f" dimensions {dims}")
    return Field(dims, values, dict(rest[0]) if rest and rest[0] is not None else {})


@dataclasses.dataclass(frozen=True)
class PlainDataset:
    """Data variables and coordinates as plain arrays, and global attributes.

    The variables read like an :class:`xarray.Dataset`'s (``plain["real"].values``,
    ``"name" in plain``, ``plain.sizes``, ``plain.attrs``), so code that only reads
    values takes either.

    Parameters
    ----------
    data_vars : dict
        Name → :class:`Field` or ``(dims, values[, attrs])``, in order.
    coords : dict
        Name → :class:`Field` or ``(dims, values[, attrs])``, in order: a coordinate named
        after its dimension is a dimension coordinate (an index in xarray), the others
        label the positions of their dimensions.
    attrs : dict
        Global attributes, in order.

    Raises
    ------
    hingeless.errors.SweepError
        If a name is both a data variable and a coordinate, or a dimension has two
        lengths (internal: the assembly makes them).
    """

    data_vars: dict
    coords: dict
    attrs: dict

    def __post_init__(self):
        data = {name: _field(name, entry) for name, entry in self.data_vars.items()}
        coords = {name: _field(name, entry) for name, entry in self.coords.items()}
        both = sorted(data.keys() & coords.keys())
        if both:
            raise SweepError(f"internal: {both[0]!r} is both a data variable and a"
                             " coordinate")
        object.__setattr__(self, "data_vars", data)
        object.__setattr__(self, "coords", coords)
        object.__setattr__(self, "attrs", dict(self.attrs))
        sizes: dict = {}
        for name, field in self.variables.items():
            for dim, length in zip(field.dims, field.values.shape):
                if sizes.setdefault(dim, length) != length:
                    raise SweepError(f"internal: dimension {dim!r} has length {length} in"
                                     f" {name!r} and {sizes[dim]} before")
        object.__setattr__(self, "_sizes", sizes)

    @property
    def variables(self) -> dict:
        """All variables, data variables first, then coordinates (xarray's order)."""
        return {**self.data_vars, **self.coords}

    @property
    def sizes(self) -> dict:
        """Dimension name → length, in the order the dimensions first appear over
        :attr:`variables` (as :attr:`xarray.Dataset.sizes`)."""
        return dict(self._sizes)

    def __getitem__(self, name: str) -> Field:
        try:
            return self.data_vars[name] if name in self.data_vars else self.coords[name]
        except KeyError:
            raise KeyError(name) from None

    def __contains__(self, name) -> bool:
        return name in self.data_vars or name in self.coords

    # ------------------------------------------------------------------ xarray
    def to_xarray(self):
        """The :class:`xarray.Dataset` of these variables and attributes.

        A numpy array that is not of object, datetime or timedelta dtype is handed to
        xarray as it is (``fastpath``): that is what xarray would make of it anyway,
        without asking whether it is a dask array, a question that imports dask.array
        (0.1–0.3 s) when no dask array is in play. The Dataset is the same (``identical``,
        tested).
        """
        import xarray as xr

        return xr.Dataset(_variables(self.data_vars), coords=_variables(self.coords),
                          attrs=dict(self.attrs))

    # ------------------------------------------------------------------ NetCDF-4
    def write_netcdf4(self, path) -> None:
        """Write the NetCDF-4 file of this dataset to ``path`` with h5netcdf, byte for
        byte the one xarray writes of :meth:`to_xarray` (module docstring); not atomic
        (:func:`hingeless.studies.store.write_netcdf` is).

        Parameters
        ----------
        path : str or os.PathLike
            The file to create (overwritten if it exists).

        Raises
        ------
        hingeless.errors.SweepError
            If a variable's dtype is not one the writer takes (:func:`encodable`).
        """
        import h5netcdf
        import h5py

        unencodable = [name for name, field in self.variables.items()
                       if not encodable(field.values)]
        if unencodable:
            raise SweepError(f"internal: variable {unencodable[0]!r} of dtype"
                             f" {self[unencodable[0]].values.dtype} is not written without"
                             " xarray")
        referenced, global_coordinates = _coordinates(self)
        with h5netcdf.File(path, mode="w", invalid_netcdf=None, decode_vlen_strings=True,
                           driver=None, **_format_option(h5netcdf.__version__)) as file:
            attrs = dict(self.attrs)
            if global_coordinates and "coordinates" not in attrs:
                attrs["coordinates"] = " ".join(sorted(global_coordinates))
            for key, value in attrs.items():
                file.attrs[key] = value
            for dim, length in self.sizes.items():
                file.dimensions[dim] = length
            for name, field in self.variables.items():
                values, attrs = field.values, dict(field.attrs)
                if name in referenced and "coordinates" not in attrs:
                    attrs["coordinates"] = " ".join(sorted(referenced[name]))
                fillvalue = None
                if values.dtype.kind == "f":
                    fillvalue = values.dtype.type(np.nan)
                if values.dtype.kind == "b":
                    attrs["dtype"] = "bool"
                    values = values.astype("i1")
                dtype = (h5py.special_dtype(vlen=str) if values.dtype.kind == "U"
                         else values.dtype)
                chunking = {"chunks": None} if values.shape else {}
                variable = file.create_variable(name, dimensions=field.dims, dtype=dtype,
                                                fillvalue=fillvalue, **chunking)
                for key, value in attrs.items():
                    variable.attrs[key] = value
                variable[...] = values


def _format_option(version: str) -> dict:
    """The ``format`` argument xarray gives :class:`h5netcdf.File` of this ``version``:
    ``format="NETCDF4"`` from h5netcdf 1.7 (xarray: above 1.6.4), nothing before, whose
    ``File`` hands an unknown keyword on to :class:`h5py.File`, which refuses it."""
    from packaging.version import Version  # a dependency of h5netcdf (and of xarray)

    return {"format": "NETCDF4"} if Version(version) > Version("1.6.4") else {}


def encodable(values: np.ndarray) -> bool:
    """Whether :meth:`PlainDataset.write_netcdf4` takes an array of these values: a numpy
    array of booleans, integers, floats or unicode strings in native byte order."""
    return (type(values) is np.ndarray and values.dtype.kind in ENCODABLE_KINDS
            and values.dtype.isnative)


def _coordinates(dataset: PlainDataset) -> tuple[dict, set]:
    """The ``coordinates`` attribute xarray gives each variable (name → set of the
    non-dimension coordinates whose dimensions it holds, for a variable that is not one of
    them and not named after one of its own dimensions), and the non-dimension coordinates
    no variable names (xarray's ``conventions._encode_coordinates``)."""
    variables = dataset.variables
    non_dimension = {name for name in dataset.coords if name not in dataset.sizes}
    referenced: dict = {}
    for coordinate in non_dimension:
        target = set(variables[coordinate].dims)
        for name, field in variables.items():
            if (name not in non_dimension and name not in field.dims
                    and target <= set(field.dims)):
                referenced.setdefault(name, set()).add(coordinate)
    written = set()
    for name, field in variables.items():
        if "coordinates" in field.attrs:
            written.update(str(field.attrs["coordinates"]).split())
        elif name in referenced:
            written.update(referenced[name])
    return referenced, non_dimension - written


def _variables(mapping: dict) -> dict:
    """The fields of ``mapping`` as :class:`xarray.Variable` objects, made on xarray's
    fast path where the values are a numpy array of a final dtype (not object, datetime
    or timedelta), else as the ``(dims, values, attrs)`` xarray converts itself."""
    import xarray as xr

    out = {}
    for name, (dims, data, attrs) in mapping.items():
        if type(data) is np.ndarray and data.dtype.kind not in "OMm":
            out[name] = xr.Variable(dims, data, dict(attrs), fastpath=True)
        else:
            out[name] = (dims, data, dict(attrs))
    return out
