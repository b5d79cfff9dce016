"""A sweep's result as plain arrays and its NetCDF-4 file written with h5netcdf alone
(hingeless.studies.plain_dataset; issue 22, target 1; docs/speed-history.md, "Target 1").

The reference is xarray itself: the file ``Dataset.to_netcdf(engine="h5netcdf")`` writes of
the same variables, compared byte for byte (HDF5 writes no time stamps or random ids, so
the same calls make the same bytes: two runs of either writer give one file)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import hingeless as h
from hingeless.errors import SweepError
from hingeless.interfaces.cli_options import parse_theta
from hingeless.studies import dataset, points, sweeps
from hingeless.studies.plain_dataset import Field, PlainDataset
from hingeless.studies.store import write_netcdf

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _xarray_bytes(ds: xr.Dataset, path: Path) -> bytes:
    ds.to_netcdf(path, engine="h5netcdf")
    return path.read_bytes()


def _plain(case, grid, thetas=None, **options):
    spec = sweeps.make_spec(case, sweeps.axes_of(grid), thetas, **options)
    records = [r for i in range(spec.chunks) for r in points.run_chunk(spec, i)]
    return dataset.assemble_plain(spec, records)


SWEEPS = {
    "eigenvalues over a float axis": lambda: _plain(
        h.resolve_case("seed-eq15", modes=2), {"lambda_lag": [0.05, 0.1]}, [0.0, 0.1]),
    "a categorical, a switch and an integer axis": lambda: _plain(
        h.resolve_case("seed-eq15", modes=2),
        {"aero": ["quasi-steady", "greenberg"], "rotary_inertia": [False, True],
         "modes": [1, 2]}, [0.0, 0.1]),
    "no grid axis (scalar variables)": lambda: _plain(
        h.resolve_case("seed-eq15", modes=2), {}, [0.0, 0.1]),
    "critical over lambda_lag x kappa": lambda: _plain(  # two of four points cross
        h.resolve_case("seed-eq15", modes=3),
        {"lambda_lag": [0.02, 0.2], "kappa": [0.001, 0.0035]}, critical=True),
    "an SI case with sections on a rotor_speed axis": lambda: _plain(
        h.resolve_case(str(EXAMPLES / "hingeless-soft-inplane.toml"), modes=2),
        {"rotor_speed": [0.8, 1.0]}, [0.0, 0.1]),
}


@pytest.mark.parametrize("name", list(SWEEPS))
def test_the_plain_file_is_xarrays_byte_for_byte(tmp_path, name):
    """write_netcdf of a sweep's PlainDataset (h5netcdf alone) writes the bytes xarray's
    to_netcdf writes of its to_xarray(); the Dataset's variables, their order and its
    sizes are the plain ones, and the file reads back as that Dataset."""
    plain = SWEEPS[name]()
    ds = plain.to_xarray()
    write_netcdf(plain, tmp_path / "plain.nc")
    assert (tmp_path / "plain.nc").read_bytes() == _xarray_bytes(ds, tmp_path / "xarray.nc")
    assert list(ds.variables) == list(plain.variables)
    assert list(ds.sizes.items()) == list(plain.sizes.items())
    assert list(ds.data_vars) == list(plain.data_vars)
    assert xr.load_dataset(tmp_path / "plain.nc", engine="h5netcdf").identical(ds)


def test_every_kind_of_value_and_attribute_is_written_as_xarray_writes_it(tmp_path):
    """The dtypes the writer takes (floats of 32 and 64 bits with NaN, signed and unsigned
    integers, booleans, unicode with non-ASCII characters and empty strings), 0-d
    variables, an empty dimension, a non-dimension coordinate no variable holds (the
    global ``coordinates`` attribute), one that some hold (their ``coordinates``), and
    attributes of every Python and numpy kind: the bytes of xarray's file."""
    plain = PlainDataset(
        data_vars={
            "real": (("x", "y"), np.array([[1.5, np.nan, -2.0], [0.0, 3.25, np.inf]]),
                     {"units": "per rev", "long_name": "Re s", "scale": np.float32(0.5)}),
            "single": (("x",), np.array([1.0, np.nan], dtype=np.float32)),
            "count": (("x", "y"), np.arange(6, dtype=np.int32).reshape(2, 3),
                      {"values": [1, 2, 3], "pair": (0.5, 1.5), "flags": np.array([0, 1],
                                                                                  np.int8)}),
            "small": (("y",), np.array([1, 2, 300], dtype=np.uint16)),
            "flag": (("x", "y"), np.array([[True, False, True], [False, False, True]]),
                     {"long_name": "a flag"}),
            "text": (("x",), np.array(["θ_crit Λ₂", ""]), {"long_name": "Ω/Ω₀ — ünïcode"}),
            "scalar": ((), np.array(2.5), {"units": "rad"}),
            "scalar_text": ((), np.array("one")),
            "nothing": (("empty",), np.zeros(0)),
        },
        coords={
            "x": (("x",), np.array([0.1, 0.2]), {"units": "1"}),
            "y": (("y",), np.array(["a", "bb", "ccc"])),
            "y_label": (("y",), np.array([10, 20, 30], dtype=np.int64)),
            "z_label": (("z",), np.array([0.5, 1.5, 2.5])),
            "empty": (("empty",), np.zeros(0, dtype=np.int64)),
        },
        attrs={"title": "a test", "number": 2, "ratio": 0.25, "numpy": np.float64(1e-9),
               "sequence": [0.0, 0.6], "integers": (1, 2), "array": np.arange(3),
               "text": "Λ2 ≤ 0.2"},
    )
    ds = plain.to_xarray()
    assert "z_label" in ds.coords and "z" not in ds.data_vars
    write_netcdf(plain, tmp_path / "plain.nc")
    assert (tmp_path / "plain.nc").read_bytes() == _xarray_bytes(ds, tmp_path / "xarray.nc")
    with xr.open_dataset(tmp_path / "plain.nc", engine="h5netcdf",
                         decode_coords=False) as back:
        assert back.attrs["coordinates"] == "z_label"
        assert back["real"].attrs["coordinates"] == "y_label"
        assert back["flag"].dtype == bool and back["text"].values.tolist() == ["θ_crit Λ₂",
                                                                              ""]


def test_writing_twice_gives_the_same_bytes(tmp_path):
    """HDF5 puts nothing of the moment in the file: the premise of comparing bytes."""
    plain = SWEEPS["eigenvalues over a float axis"]()
    write_netcdf(plain, tmp_path / "a.nc")
    write_netcdf(plain, tmp_path / "b.nc")
    assert (tmp_path / "a.nc").read_bytes() == (tmp_path / "b.nc").read_bytes()


def test_a_plain_dataset_reads_like_an_xarray_one():
    """``plain[name].values``, ``.size``, ``in``, ``sizes`` and ``attrs`` as a Dataset's,
    which the command's report reads either way."""
    plain = SWEEPS["critical over lambda_lag x kappa"]()
    ds = plain.to_xarray()
    for name in ds.variables:
        assert name in plain
        np.testing.assert_array_equal(plain[name].values, ds[name].values)
        assert plain[name].dims == ds[name].dims and plain[name].size == ds[name].size
        assert plain[name].attrs == ds[name].attrs
    assert "mode" not in plain and plain.attrs == ds.attrs
    with pytest.raises(KeyError):
        plain["mode"]


def test_what_the_writer_does_not_take_is_refused():
    """A dtype outside booleans, integers, floats and unicode (here complex numbers and
    times), a dimension of two lengths and a name given twice are internal errors, never
    a wrong file."""
    with pytest.raises(SweepError, match="'when' of dtype datetime64"):
        PlainDataset({"when": (("x",), np.array(["2026-12-24"], dtype="datetime64[D]"))},
                     {}, {}).write_netcdf4("never-written.nc")
    with pytest.raises(SweepError, match="'s' of dtype complex128"):
        PlainDataset({"s": (("x",), np.array([1j]))}, {}, {}).write_netcdf4("never.nc")
    with pytest.raises(SweepError, match="dimension 'x' has length 3 in 'b' and 2"):
        PlainDataset({"a": (("x",), np.zeros(2)), "b": (("x",), np.zeros(3))}, {}, {})
    with pytest.raises(SweepError, match="'a' is both"):
        PlainDataset({"a": (("x",), np.zeros(2))}, {"a": (("x",), np.zeros(2))}, {})
    with pytest.raises(SweepError, match="2 axes for the dimensions"):
        PlainDataset({"a": (("x",), np.zeros((2, 2)))}, {}, {})
    assert not Path("never-written.nc").exists() and not Path("never.nc").exists()
    assert isinstance(PlainDataset({"a": Field(("x",), np.zeros(2), {})}, {}, {})["a"],
                      Field)


COMMANDS = {
    "eigen-serial": ["--grid", "lambda_lag=0.05:0.1:3", "--theta", "0:0.1:3"],
    "eigen-2-workers": ["--grid", "lambda_lag=0.05:0.1:3", "--theta", "0:0.1:3",
                        "--workers", "2"],
    "critical-serial": ["--critical", "--grid", "lambda_lag=0.02,0.2", "--grid",
                        "kappa=0.001,0.0035"],
    "critical-2-workers": ["--critical", "--grid", "lambda_lag=0.02,0.2", "--grid",
                           "kappa=0.001,0.0035", "--workers", "2"],
}


def test_the_command_writes_its_sweeps_without_xarray_pandas_or_dask(tmp_path):
    """``hingeless sweep ... --out F.nc`` (eigenvalues and --critical, serial and on 2
    workers), in one fresh process: neither xarray, pandas, dask (nor dask.array,
    distributed) nor scipy.optimize is imported; each file, read with xarray, is
    ``identical`` to run_sweep's Dataset of the same sweep, and is the bytes
    write_netcdf writes of that Dataset through xarray."""
    runs = "\n".join(
        f"    app(['sweep', '--set', 'modes=3', '--chunk-size', '2', *{args!r},"
        f" '--out', {str(tmp_path / (tag + '.nc'))!r}], standalone_mode=False)"
        for tag, args in COMMANDS.items())
    code = ("import contextlib, io, sys\n"
            "from hingeless.interfaces.cli import app\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n" + runs + "\n"
            "print(sorted(m for m in ('xarray', 'pandas', 'dask', 'dask.array',"
            " 'distributed', 'scipy.optimize') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip().splitlines()[-1] == "[]", result.stdout
    case = h.resolve_case("seed-eq15", modes=3)
    for tag, args in COMMANDS.items():
        if tag.startswith("eigen"):
            spec = sweeps.make_spec(case, [sweeps.parse_grid(args[1])],
                                    parse_theta(args[3])[0], chunk_points=2)
        else:
            spec = sweeps.make_spec(case, [sweeps.parse_grid(args[2]),
                                           sweeps.parse_grid(args[4])],
                                    critical=True, chunk_points=2)
        reference = sweeps.run_sweep(spec)
        written = tmp_path / f"{tag}.nc"
        assert sweeps.load(written).identical(reference), tag
        write_netcdf(reference, tmp_path / f"{tag}-xarray.nc")
        assert written.read_bytes() == (tmp_path / f"{tag}-xarray.nc").read_bytes(), tag


def test_without_h5netcdf_a_plain_dataset_is_written_through_xarray(tmp_path, monkeypatch):
    """The NetCDF-3 fallback (no h5netcdf: xarray's scipy engine) writes a PlainDataset as
    it writes its to_xarray(), byte for byte."""
    from hingeless.studies import store

    plain = SWEEPS["eigenvalues over a float axis"]()
    monkeypatch.setattr(store, "netcdf_engine", lambda: "scipy")
    write_netcdf(plain, tmp_path / "plain.nc")
    write_netcdf(plain.to_xarray(), tmp_path / "xarray.nc")
    assert (tmp_path / "plain.nc").read_bytes()[:4] == b"CDF\x02"  # NetCDF-3, 64-bit offsets
    assert (tmp_path / "plain.nc").read_bytes() == (tmp_path / "xarray.nc").read_bytes()


def test_an_h5netcdf_before_1_7_is_not_given_the_format(tmp_path, monkeypatch):
    """h5netcdf up to 1.6.4 (the package asks for >= 1.3) takes no ``format`` and hands it
    on to h5py, which refuses it (a sweep's whole computation lost at its file, measured
    with h5netcdf 1.6.4): the writer gives it, as xarray does, only to later versions, and
    writes xarray's bytes either way."""
    import h5netcdf

    plain = SWEEPS["eigenvalues over a float axis"]()

    class OldFile(h5netcdf.File):
        def __init__(self, *args, **kwargs):
            if "format" in kwargs:
                raise TypeError("'format' is an invalid keyword argument for this function")
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(h5netcdf, "__version__", "1.6.4")
    monkeypatch.setattr(h5netcdf, "File", OldFile)
    write_netcdf(plain, tmp_path / "plain.nc")
    assert (tmp_path / "plain.nc").read_bytes() == _xarray_bytes(plain.to_xarray(),
                                                                 tmp_path / "xarray.nc")
