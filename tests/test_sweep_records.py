"""What the workers of an eigenvalue sweep hand back: branches tracked along θ with the
lockstep stack, the names of the branches that start in their chunk, and a Dataset built
from the records alone (issue 22, target 1; docs/speed-history.md, "Target 1")."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import hingeless as h
from hingeless.analyses.lockstep import LockstepPath
from hingeless.analyses.tracking import track_branches, track_branches_stacked
from hingeless.studies import dataset, plain_dataset, points, sweeps
from hingeless.studies.store import write_netcdf

THETAS = [0.0, 0.05, 0.1, 0.15, 0.2]


def _stack(values):
    path, start, _ = points.theta_path(THETAS)
    case = h.resolve_case("seed-eq15", modes=3)
    equations = [h.build_equations(case.replace(lambda_lag=v)) for v in values]
    solved, errors = LockstepPath(equations).run(
        path, points._Solved, lambda p, t, history: points._continue(equations[p], t, history),
        points.POINT_FAILURES)
    assert errors == [None] * len(values)
    return equations, [s[start:] for s in solved]


def test_stacked_tracking_is_track_branches_bit_for_bit():
    """The stacked tracker makes track_branches' pairings with its order of operations:
    the same branch indices and the same confidences, to the bit."""
    equations, solved = _stack([0.05, 0.1, 0.15])
    stacked = points._tracked_in_lockstep(equations, solved)
    for eqs, path, together in zip(equations, solved, stacked):
        alone = track_branches([st.eigenvalues for st in path], [st.modes for st in path],
                               [st.theta for st in path], weights=eqs.structural_mass)
        assert together is not None
        np.testing.assert_array_equal(together.index, alone.index)
        np.testing.assert_array_equal(together.confidence, alone.confidence)


def test_stacked_tracking_follows_crossing_branches_by_their_vectors():
    """Two uncoupled roots whose frequencies cross (closed form: ω1 = 1 + t, ω2 = 2 − t,
    vectors e1 and e2 throughout): each branch keeps its vector through the crossing in
    every point of the stack, whatever the stack's order of roots at each step."""
    steps = np.linspace(0.0, 1.0, 11)
    values, vectors = [], []
    for shift in (0.0, 0.01):
        one = 1j * (1.0 + steps + shift)
        two = 1j * (2.0 - steps)
        swap = one.imag > two.imag  # the eigen-analysis lists them by frequency
        values.append(np.where(swap[:, None], np.stack([two, one], 1), np.stack([one, two], 1)))
        eye = np.eye(2, dtype=complex)
        vectors.append(np.array([eye[:, ::-1] if s else eye for s in swap]))
    tracked = track_branches_stacked(np.array(values), np.array(vectors), steps,
                                     weights=np.ones((2, 2)))
    for p, branches in enumerate(tracked):
        # branch 0 is the lower root at the start, e1 (ω = 1 + t) all the way
        chosen = np.array(vectors[p])[np.arange(len(steps)), :, branches.index[:, 0]]
        np.testing.assert_array_equal(chosen, np.tile([1.0, 0.0], (len(steps), 1)))
        got = np.array(values[p])[np.arange(len(steps)), branches.index[:, 0]]
        np.testing.assert_allclose(got.imag, 1.0 + steps + 0.01 * p, rtol=0, atol=1e-15)


def test_stacked_tracking_leaves_ragged_stacks_to_each_point():
    """Points that do not all have the whole path (one failed on the way) are tracked one
    by one (None for each)."""
    equations, solved = _stack([0.05, 0.1])
    assert points._tracked_in_lockstep(equations, [solved[0], solved[1][:-1]]) == [None, None]
    assert track_branches_stacked(np.zeros((2, 0, 3), complex), np.zeros((2, 0, 3, 3)),
                                  [], weights=np.ones((2, 3))) is None


GRID = {"modes": [2, 3], "lambda_lag": [0.05, 0.1, 0.15]}


def _same_names(a, b):
    for key in ("name", "vacuum_frequency", "label"):
        np.testing.assert_array_equal(a[key].values, b[key].values)


def test_the_dataset_names_come_from_the_workers(monkeypatch):
    """No continuation or naming runs in the caller when the workers named the branch
    starts (here the first point and the first point of the larger mode count, in chunks
    of two); the Dataset equals that of the same records without names (the caller naming
    them, as for a chunk stored by an earlier version), and its names those of one
    chunk."""
    theta = [0.1, 0.2]
    one_chunk = sweeps.sweep("seed-eq15", GRID, theta=theta, chunk_points=6)

    def refuse(*args):
        raise AssertionError("the caller solved a point")

    monkeypatch.setattr(dataset, "first_theta_names", refuse)
    chunked = sweeps.sweep("seed-eq15", GRID, theta=theta, chunk_points=2)
    monkeypatch.undo()
    _same_names(chunked, one_chunk)
    spec = sweeps.make_spec(h.resolve_case("seed-eq15"), sweeps.axes_of(GRID), theta,
                            chunk_points=2)
    records = [r for i in range(spec.chunks) for r in points.run_chunk(spec, i)]
    assert sum("branch_names" in r for r in records) == 2  # (2, 0.05) and (3, 0.05)
    names = {"branch_names", "branch_codes", "branch_vacuum", "naming_error"}
    bare = [{k: v for k, v in r.items() if k not in names} for r in records]
    assert dataset.assemble(spec, bare).identical(chunked)
    assert dataset.assemble(spec, records).identical(chunked)
    assert list(one_chunk["name"].values[:3]) == ["lag 1", "flap 1", "torsion 1"]


def test_a_naming_error_in_the_worker_is_reported_as_before(monkeypatch):
    """An unexpected error while naming leaves the branches their largest-share names and
    says so in mode_naming, as when the caller named them."""
    def boom(*args):
        raise RuntimeError("boom")

    monkeypatch.setattr(points, "first_theta_names", boom)
    ds = sweeps.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, theta=[0.0], modes=2)
    assert ds.attrs["mode_naming"].startswith("naming from vacuum failed (RuntimeError: boom)")
    # numbered by direction where first seen (largest share), as in the caller before
    shares = [str(name).split()[0] for name in ds["name"].values]
    assert shares == list(ds["dominant"].values[0, 0])


def test_the_written_file_reads_back_as_the_dataset(tmp_path):
    ds = sweeps.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, theta=[0.0, 0.1], modes=2)
    write_netcdf(ds, tmp_path / "ours.nc")
    ds.to_netcdf(tmp_path / "xarray.nc", engine="h5netcdf")
    ours = xr.load_dataset(tmp_path / "ours.nc", engine="h5netcdf")
    assert ours.identical(xr.load_dataset(tmp_path / "xarray.nc", engine="h5netcdf"))
    assert ours.identical(ds)


def test_writing_the_file_does_not_import_dask_distributed(tmp_path):
    """xarray's to_netcdf imports dask.distributed to choose a write lock (0.2-0.3 s);
    the sweep's file is written without it."""
    code = ("import sys; from hingeless.studies import sweeps;"
            f" sweeps.sweep('seed-eq15', {{'lambda_lag': [0.05, 0.1]}}, modes=2,"
            f" out={str(tmp_path / 'x.nc')!r});"
            " print('distributed' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("workers", [1, 2])
def test_workers_and_chunks_give_the_same_file(tmp_path, workers):
    """The same sweep on 1 and 2 local processes: the same file; with other chunks, the
    same names."""
    grid = {"lambda_lag": [0.05, 0.1, 0.15, 0.2]}
    ds = sweeps.sweep("seed-eq15", grid, theta=THETAS, modes=2, workers=workers,
                      chunk_points=2, out=tmp_path / "a.nc")
    serial = sweeps.sweep("seed-eq15", grid, theta=THETAS, modes=2, chunk_points=2)
    assert ds.identical(serial)
    assert sweeps.load(tmp_path / "a.nc").identical(serial)
    _same_names(ds, sweeps.sweep("seed-eq15", grid, theta=THETAS, modes=2, chunk_points=4))


def test_a_chunk_that_cannot_be_written_fails_the_sweep(tmp_path, monkeypatch):
    """Chunk files are written by a thread of their own; a write that fails (a full disk)
    still ends the sweep with its error, and the chunks written before it are kept."""
    from hingeless.studies.store import SweepStore

    written = SweepStore.write_chunk

    def full_disk(self, index, records):
        if index == 1:
            raise OSError(28, "No space left on device")
        written(self, index, records)

    monkeypatch.setattr(SweepStore, "write_chunk", full_disk)
    with pytest.raises(OSError, match="No space left"):
        sweeps.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1, 0.15]}, theta=[0.0], modes=2,
                     chunk_points=1, out=tmp_path / "x.nc")
    assert not (tmp_path / "x.nc").exists()
    assert (tmp_path / "x.nc.parts" / "chunk-000000.npz").exists()


def test_the_caller_waits_once_after_the_first_submissions():
    """``run_tasks(while_waiting=...)``: called once, after the first tasks are submitted
    and before any result is handed over (the caller's imports while the workers
    compute)."""
    from hingeless.studies import execution

    calls = []

    def task(x):
        calls.append(("task", x))
        return x

    execution.run_tasks(execution.SerialExecutor(), [(i, task, (i,)) for i in range(3)],
                        lambda key, result: calls.append(("result", key)), window=1,
                        while_waiting=lambda: calls.append("waiting"))
    assert calls[:3] == [("task", 0), "waiting", ("result", 0)]
    assert calls.count("waiting") == 1 and len(calls) == 7


@pytest.mark.parametrize("critical", [False, True])
def test_the_variables_made_on_xarrays_fast_path_give_the_same_dataset(monkeypatch, critical):
    """PlainDataset.to_xarray hands numpy arrays to xarray as they are
    (plain_dataset._variables); xarray's own conversion of the (dims, data, attrs) tuples
    gives the same Dataset, dtypes included, with a float, a categorical (strings), a
    switch (int8) and an integer axis."""
    grid = {"lambda_lag": [0.05, 0.1], "aero": ["quasi-steady", "greenberg"],
            "rotary_inertia": [False, True], "modes": [1, 2]}
    if critical:
        spec = sweeps.make_spec(h.resolve_case("seed-eq15", modes=2), sweeps.axes_of(grid),
                                critical=True, theta_range=(0.0, 0.3))
    else:
        spec = sweeps.make_spec(h.resolve_case("seed-eq15", modes=2), sweeps.axes_of(grid),
                                [0.0, 0.1])
    records = [r for i in range(spec.chunks) for r in points.run_chunk(spec, i)]
    fast = dataset.assemble(spec, records)
    monkeypatch.setattr(plain_dataset, "_variables", lambda mapping: dict(mapping))
    plain = dataset.assemble(spec, records)
    assert fast.identical(plain)
    for name, variable in plain.variables.items():
        assert fast[name].dtype == variable.dtype and fast[name].dims == variable.dims, name
        assert type(fast.variables[name]) is type(variable), name
    assert isinstance(fast.variables["lambda_lag"], xr.IndexVariable)
    assert [fast[a].dtype.kind for a in grid] == ["f", "U", "i", "i"]


def test_the_file_is_to_netcdfs_byte_for_byte_and_each_variable_encoded_as_xarray_does(
        tmp_path):
    """The store of write_netcdf takes xarray's string coders' step directly for numbers
    and unicode: every variable of a sweep encoded both ways is the same, encoding
    included, and the file is the one to_netcdf writes, byte for byte."""
    from xarray.backends.netCDF4_ import _encode_nc4_variable
    from xarray.conventions import cf_encoder

    from hingeless.studies.store import _netcdf4_store

    ds = sweeps.sweep("seed-eq15", {"lambda_lag": [0.05, 0.1]}, theta=[0.0, 0.1], modes=2)
    write_netcdf(ds, tmp_path / "ours.nc")
    ds.to_netcdf(tmp_path / "xarray.nc", engine="h5netcdf")
    assert (tmp_path / "ours.nc").read_bytes() == (tmp_path / "xarray.nc").read_bytes()
    variables, _ = cf_encoder(dict(ds.variables), ds.attrs)
    assert {v.dtype.kind for v in variables.values()} >= {"f", "i", "U"}
    store = _netcdf4_store().open(tmp_path / "probe.nc", mode="w")
    try:
        for name, variable in variables.items():
            ours = store.encode_variable(variable.copy(deep=False), name=name)
            theirs = _encode_nc4_variable(variable.copy(deep=False), name=name)
            assert ours.identical(theirs) and ours.encoding == theirs.encoding, name
            assert type(ours.data) is type(theirs.data) and ours.dtype == theirs.dtype, name
        # a bytes variable is left to xarray's coders (to characters)
        text = xr.Variable(("x",), np.array([b"ab", b"c"]))
        assert store.encode_variable(text).dims == ("x", "string2")
    finally:
        store.close()
