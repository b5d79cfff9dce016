"""Results are never lost: chunks written atomically as they arrive, a sweep killed at any
moment resumes without recomputing what is done and ends identical to an uninterrupted
run; a store of another sweep is refused and left untouched.
"""

import io
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from hingeless import resolve_case
from hingeless.studies import store as store_module
from hingeless.errors import HingelessWarning
from hingeless.studies import sweeps
from hingeless.interfaces.cli import app
from hingeless.studies.store import StoreError, SweepStore, atomic_write

from cli_run import interrupted_sweep, resume_refusal, stop_after

runner = CliRunner()

# The rigid blade: cheap points, so that a sweep has many chunks and takes a few seconds.
ARGS = ["--model", "rigid", "--set", "flap_frequency=1.15", "--grid",
        "lag_frequency=0.6:1.5:24", "--theta", "0:0.3:13", "--chunk-size", "1"]
LIBRARY = dict(case="seed-eq15", grid={"lag_frequency": np.linspace(0.6, 1.5, 24)},
               theta=np.linspace(0.0, 0.3, 13), model="rigid", flap_frequency=1.15,
               chunk_points=1)


def command():
    script = Path(sys.executable).with_name("hingeless")
    return [str(script)] if script.exists() else [sys.executable, "-m", "hingeless.interfaces.cli"]


def snapshot(directory: Path) -> dict:
    return {p.relative_to(directory).as_posix(): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference") / "ref.nc"
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    return xr.load_dataset(out)


class Counter:
    def __init__(self):
        self.chunks = []
        self.original = sweeps.run_chunk

    def __call__(self, spec, index):
        self.chunks.append(index)
        return self.original(spec, index)


def test_killed_sweep_resumes_to_the_same_result(tmp_path, reference, monkeypatch):
    out = tmp_path / "killed.nc"
    parts = tmp_path / "killed.nc.parts"
    process = subprocess.Popen(command() + ["sweep", *ARGS, "--out", str(out)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if parts.is_dir() and len(list(parts.glob("chunk-*.npz"))) >= 4:
                break
            if process.poll() is not None:
                break
            time.sleep(0.01)
        process.send_signal(signal.SIGKILL)
    finally:
        process.wait(timeout=60)
    assert process.returncode == -signal.SIGKILL, "the sweep ended before it was killed"
    assert not out.exists()
    done = {int(p.stem.split("-")[1]) for p in parts.glob("chunk-*.npz")}
    assert 4 <= len(done) < 24
    counter = Counter()
    monkeypatch.setattr(sweeps, "run_chunk", counter)
    # --workers 1: in this process, where the counter sees the chunks computed
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out), "--resume",
                                 "--workers", "1"])
    assert result.exit_code == 0, result.stderr
    assert sorted(counter.chunks) == sorted(set(range(24)) - done)  # nothing done twice
    resumed = xr.load_dataset(out)
    xr.testing.assert_identical(resumed, reference)
    for name in resumed.data_vars:  # bit for bit, NaNs in the same places
        assert np.array_equal(resumed[name].values, reference[name].values,
                              equal_nan=resumed[name].dtype.kind == "f"), name
    assert not parts.exists()


def test_interrupted_in_process_then_resumed(tmp_path, reference, monkeypatch):
    out = tmp_path / "s.nc"

    def stop_after_five(done, total):
        if done >= 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after_five)
    store = SweepStore(out)
    assert store.completed() == {0, 1, 2, 3, 4}
    counter = Counter()
    monkeypatch.setattr(sweeps, "run_chunk", counter)
    seen = []
    ds = sweeps.sweep(**LIBRARY, out=out, resume=True,
                      progress=lambda done, total: seen.append(done))
    assert seen[0] == 5 and seen[-1] == 24
    assert sorted(counter.chunks) == list(range(5, 24))
    xr.testing.assert_identical(ds, reference)


def test_resumed_with_every_chunk_on_disk_starts_no_workers(tmp_path, reference, monkeypatch):
    """Every chunk stored, the file not yet written (stopped at the last chunk): a resume
    with workers=4 computes nothing, starts no pool and warns of no cap (0 chunks left)."""
    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(24))
    assert SweepStore(out).completed() == set(range(24)) and not out.exists()

    def no_pool(*args, **kwargs):
        raise AssertionError("a pool was started with no chunk to compute")

    monkeypatch.setattr(sweeps.execution, "process_pool", no_pool)
    with warnings.catch_warnings():
        warnings.simplefilter("error", HingelessWarning)
        ds = sweeps.sweep(**LIBRARY, out=out, resume=True, workers=4)
    xr.testing.assert_identical(ds, reference)


def test_a_critical_map_resumed_from_chunks_of_many_points_is_the_same(tmp_path):
    """A θ_crit map's chunks of several points (one array per key) read back into the same
    Dataset as the map run at once."""
    grid = {"lambda_lag": [0.02, 0.08, 0.14, 0.2], "kappa": [0.001, 0.003, 0.006]}
    settings = dict(critical=True, theta_range=(0.0, 0.3), chunk_points=4, modes=2)
    whole = sweeps.sweep("seed-eq15", grid, **settings)
    out = tmp_path / "map.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep("seed-eq15", grid, **settings, out=out, progress=stop_after(8))
    assert SweepStore(out).completed() == {0, 1}
    resumed = sweeps.sweep("seed-eq15", grid, **settings, out=out, resume=True)
    assert np.isfinite(whole.theta_crit.values).any()
    xr.testing.assert_identical(resumed, whole)
    xr.testing.assert_identical(xr.load_dataset(out), whole)


def test_resume_of_another_sweep_is_refused_and_touches_nothing(tmp_path):
    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(3))
    before = snapshot(tmp_path)
    other = dict(LIBRARY, flap_frequency=1.2)
    with pytest.raises(StoreError, match="different sweep.*flap_frequency"):
        sweeps.sweep(**other, out=out, resume=True)
    result = runner.invoke(app, ["sweep", *ARGS, "--set", "coupling=0.5", "--out", str(out),
                                 "--resume"])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and "different sweep" in result.stderr
    assert result.stderr.endswith("(--set coupling 1.0 there, 0.5 here); to resume it give "
                                  "--set coupling=1.0, or choose another --out\n")
    with pytest.raises(StoreError, match="partial sweep"):
        sweeps.sweep(**LIBRARY, out=out)  # without --resume
    assert snapshot(tmp_path) == before


def test_unreadable_manifest_is_an_error(tmp_path):
    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(1))
    (tmp_path / "s.nc.parts" / "manifest.json").write_text("{not json")
    with pytest.raises(StoreError, match="missing or unreadable"):
        sweeps.sweep(**LIBRARY, out=out, resume=True)


def test_leftover_temporaries_and_a_damaged_chunk_are_recomputed(tmp_path, reference,
                                                                 monkeypatch):
    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(3))
    parts = tmp_path / "s.nc.parts"
    (parts / ".chunk-000003.npz.tmp-1-abc").write_bytes(b"half a chunk")
    (parts / "chunk-000002.npz").write_bytes(b"not an npz")  # damaged by hand
    counter = Counter()
    monkeypatch.setattr(sweeps, "run_chunk", counter)
    with pytest.warns(HingelessWarning, match="1 damaged chunk .* will be computed again"):
        ds = sweeps.sweep(**LIBRARY, out=out, resume=True)
    assert sorted(counter.chunks) == list(range(2, 24))
    xr.testing.assert_identical(ds, reference)


def test_chunk_round_trip(tmp_path):
    store = SweepStore(tmp_path / "x.nc")
    store.parts.mkdir()
    records = [{"point": 7, "a": np.arange(3.0), "b": np.array([[1 + 2j]]), "message": "",
                "flag": np.array([True, False])},
               {"point": 8, "a": np.full(3, np.nan), "b": np.zeros((1, 1), complex),
                "message": "did not converge at θ = 0.5", "flag": np.zeros(2, bool)}]
    store.write_chunk(0, records)
    back = store.read_chunk(0)
    assert [r["point"] for r in back] == [7, 8]
    assert back[1]["message"] == "did not converge at θ = 0.5"
    assert back[0]["b"][0, 0] == 1 + 2j and back[0]["flag"].tolist() == [True, False]
    assert store.completed() == {0}
    assert list(store.parts.glob(".*")) == []


def _same_record(a, b) -> bool:
    """Same keys, and each value of the same type, dtype, shape and value (NaN = NaN)."""
    if a.keys() != b.keys():
        return False
    for key, x in a.items():
        y = b[key]
        if type(x) is not type(y):
            return False
        if isinstance(x, (np.ndarray, np.generic)):
            if x.dtype != y.dtype or np.shape(x) != np.shape(y) or not np.array_equal(
                    x, y, equal_nan=x.dtype.kind in "fc"):
                return False
        elif x != y:
            return False
    return True


def test_chunk_columns_read_back_as_the_per_point_layout(tmp_path):
    """A key of one shape and dtype at every point is one array of the chunk; the records
    read back are those of the one-array-per-point layout of the versions before (which is
    still read), to the type: numpy scalars, single strings of other lengths; arrays whose
    shape or dtype differs between the points and keys some points lack stay one array per
    point."""
    store = SweepStore(tmp_path / "x.nc")
    store.parts.mkdir()
    records = [{"point": 3 + j, "theta_crit": float(j) / 7 if j != 1 else np.nan,
                "label": np.int8(j - 1), "evaluations": np.int64(11 * j),
                "name": ["", "lag 2", "torsion 1"][j], "message": ["", "no", ""][j],
                "eigenvalues": np.arange(4.0) * (1 + 1j) * j,
                "modes": np.full(j + 1, "flap 1"), "flag": np.array([j > 0, True]),
                "labels": np.array(["lag", "flap" if j else "torsion"])}
               for j in range(3)]
    records[2]["extra"] = np.float64(2.5)
    store.write_chunk(0, records)
    with np.load(store.chunk_path(0)) as data:
        names = set(data.files)
    assert {"points", "c.theta_crit", "c.label", "c.evaluations", "c.name", "c.message",
            "c.eigenvalues", "c.flag"} <= names
    # labels: of one shape, but U7 at the first point and U4 at the others
    assert {"0.modes", "1.modes", "2.modes", "2.extra", "0.labels"} <= names
    assert len(names) == 15
    arrays = {"points": np.array([r["point"] for r in records])}  # the layout before
    for j, record in enumerate(records):
        arrays.update({f"{j}.{k}": np.asarray(v) for k, v in record.items() if k != "point"})
    with open(store.chunk_path(1), "wb") as handle:
        np.savez(handle, **arrays)
    new, old = store.read_chunk(0), store.read_chunk(1)
    assert [r["point"] for r in new] == [3, 4, 5]
    assert all(_same_record(a, b) for a, b in zip(new, old))
    assert new[1]["message"] == "no" and type(new[1]["message"]) is str
    assert new[2]["name"] == "torsion 1" and np.isnan(new[1]["theta_crit"])


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    path = tmp_path / "f.txt"
    path.write_text("old")

    def broken(temporary):
        temporary.write_text("new, half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        atomic_write(path, broken)
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["f.txt"]


def test_netcdf3_fallback_reads_back_the_same(tmp_path, monkeypatch):
    ds = sweeps.sweep("seed-eq15", {"kappa": [0.001, 0.002]}, theta=[0.0, 0.1], modes=1)
    monkeypatch.setattr(store_module, "netcdf_engine", lambda: "scipy")
    path = tmp_path / "three.nc"
    store_module.write_netcdf(ds, path)
    back = xr.load_dataset(path, engine="scipy")
    for name in ds.variables:
        assert np.array_equal(np.asarray(back[name].values, dtype=ds[name].dtype),
                              ds[name].values, equal_nan=ds[name].dtype.kind == "f"), name
    assert back.attrs["spec_hash"] == ds.attrs["spec_hash"]


def test_resume_with_another_chunk_size_names_the_one_to_give(tmp_path):
    # A store made with other chunks (an earlier default, or --chunk-size): the message
    # says which --chunk-size resumes it, and that one does.
    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(3))
    result = runner.invoke(app, ["sweep", *ARGS[:-2], "--chunk-size", "2", "--out", str(out),
                                 "--resume"])
    assert result.exit_code == 2 and result.stderr.count("\n") == 1
    assert "(--chunk-size 1 there, 2 here)" in result.stderr
    assert "add --chunk-size 1 to resume it" in result.stderr
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out), "--resume"])
    assert result.exit_code == 0, result.stderr


SMALL = ["sweep", "--set", "modes=1", "--grid", "kappa=0.001:0.003:3", "--critical",
         "--theta", "0:0.05"]  # the default chunks: 3 of one point


def test_the_same_command_resumes_its_default_chunks(tmp_path, monkeypatch):
    # Without --chunk-size the chunks are the default's, recomputed the same from the same
    # options (the grid's size, the kind, the base case's jet bytes against a fixed 1 GiB),
    # so the same command with --resume is never refused; it ends identical to one run.
    whole = tmp_path / "whole.nc"
    assert runner.invoke(app, [*SMALL, "--out", str(whole)]).exit_code == 0
    out = tmp_path / "s.nc"
    original, calls = sweeps.run_chunk, []

    def stop_at_the_second(spec, index):
        calls.append(index)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return original(spec, index)

    monkeypatch.setattr(sweeps, "run_chunk", stop_at_the_second)
    result = runner.invoke(app, [*SMALL, "--out", str(out), "--workers", "1"])  # stopped here
    assert "interrupted: 1 of 3 chunks (1 of 3 grid points) are kept" in result.stderr
    monkeypatch.setattr(sweeps, "run_chunk", original)
    result = runner.invoke(app, [*SMALL, "--out", str(out), "--resume"])
    assert result.exit_code == 0, result.stderr
    assert "1 of 3 grid points are done and reused" in result.stderr
    xr.testing.assert_identical(xr.load_dataset(out), xr.load_dataset(whole))


def test_a_store_of_another_version_says_which_made_it(tmp_path):
    # The one refusal of the same command: chunks another hingeless made are not mixed
    # with this one's; the message says so rather than to change the options.
    import hashlib
    import json

    out = tmp_path / "s.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**LIBRARY, out=out, progress=stop_after(3))
    manifest = tmp_path / "s.nc.parts" / "manifest.json"
    data = json.loads(manifest.read_text())
    this = data["spec"]["hingeless_version"]
    data["spec"]["hingeless_version"] = "0.1.0"
    data["digest"] = hashlib.sha256(json.dumps(data["spec"], sort_keys=True, separators=(
        ",", ":")).encode()).hexdigest()
    manifest.write_text(json.dumps(data))
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out), "--resume"])
    assert result.exit_code == 2 and result.stderr.count("\n") == 1
    assert result.stderr.endswith(
        f'(hingeless_version "0.1.0" there, "{this}" here); it was made by hingeless 0.1.0 '
        f"and this is {this}: finish it with that version, or choose another --out\n")


def test_resume_of_a_finished_file_with_another_chunk_size_names_the_one_to_give(tmp_path):
    # The finished file of the same sweep in other chunks: the same advice as for a store.
    out = tmp_path / "s.nc"
    assert runner.invoke(app, ["sweep", *ARGS, "--out", str(out)]).exit_code == 0
    result = runner.invoke(app, ["sweep", *ARGS[:-2], "--chunk-size", "2", "--out", str(out),
                                 "--resume"])
    assert result.exit_code == 2 and result.stderr.count("\n") == 1
    assert "(--chunk-size 1 there, 2 here)" in result.stderr
    assert "add --chunk-size 1 to resume it" in result.stderr


def test_the_file_takes_its_name_only_when_every_chunk_is_on_disk(tmp_path, monkeypatch):
    """The Dataset is assembled and written while the last chunks are flushed (a slow
    chunk write here), but the file is renamed into place only after all of them are on
    disk; a chunk write that fails leaves no file, the chunks written before kept."""
    spec = sweeps.make_spec(resolve_case("seed-eq15", modes=1),
                            sweeps.axes_of({"kappa": [0.001, 0.002, 0.003]}), [0.0, 0.1],
                            chunk_points=1)
    original = SweepStore.write_chunk

    def slow(self, index, records):
        if index == spec.chunks - 1:
            time.sleep(0.3)
        original(self, index, records)

    out = tmp_path / "s.nc"
    replaced = []
    real_replace = os.replace

    def replace(source, target):
        if Path(target) == out:
            replaced.append(sorted(SweepStore(out).completed()))
        real_replace(source, target)

    monkeypatch.setattr(SweepStore, "write_chunk", slow)
    monkeypatch.setattr(os, "replace", replace)
    sweeps.run_sweep(spec, out=out)
    assert replaced == [list(range(spec.chunks))] and out.exists()

    def failing(self, index, records):
        if index == spec.chunks - 1:
            time.sleep(0.1)
            raise OSError("disk full")
        original(self, index, records)

    monkeypatch.setattr(SweepStore, "write_chunk", failing)
    other = tmp_path / "t.nc"
    with pytest.raises(OSError, match="disk full"):
        sweeps.run_sweep(spec, out=other)
    assert not other.exists()
    assert sorted(SweepStore(other).completed()) == list(range(spec.chunks - 1))
    assert not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]


def test_a_difference_in_an_entry_one_specification_leaves_out_says_not_given():
    """A default left out of the stored specification (e.g. scan_stride) is 'not given'
    there, not JSON's 'null'."""
    from hingeless.studies.store import describe_difference

    assert describe_difference({"kind": "critical"}, {"kind": "critical", "scan_stride": 3}) \
        == "scan_stride not given there, 3 here"


def test_two_long_values_that_begin_alike_are_shown_where_they_differ():
    """Two grids whose long JSON begins alike (an axis added, a count changed) are shown
    from the element where they first differ, not as the same 37 first characters."""
    from hingeless.studies.store import describe_difference

    axis = ["lambda_lag", [0.02 + 0.01 * k for k in range(12)]]
    added = describe_difference({"axes": [axis]}, {"axes": [axis, ["modes", [4, 5]]]})
    assert added == 'axes ...0.13]]] there, ...0.13]], ["modes", [4, 5]]] here'
    changed = describe_difference({"axes": [["kappa", [0.001, 0.002, 0.003, 0.004, 0.005]]]},
                                  {"axes": [["kappa", [0.001, 0.002, 0.003, 0.0045]]]})
    assert changed == "axes ...0.004, 0.005]]] there, ...0.0045]]] here"
    short = describe_difference({"kind": "critical"}, {"kind": "eigenvalues"})
    assert short == 'kind "critical" there, "eigenvalues" here'


def test_the_library_refuses_an_out_ending_in_a_separator(tmp_path):
    """sweep(out="adir.nc/") names a folder, as the command line's --out does: refused,
    nothing written (Path would drop the separator and write adir.nc)."""
    typed = str(tmp_path / "adir.nc") + os.sep
    with pytest.raises(StoreError, match="ends in a path separator"):
        sweeps.sweep(**LIBRARY, out=typed)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("content", [b"hello\n", b""])
def test_resume_onto_a_file_that_is_no_sweep_says_so_and_touches_it_not(tmp_path, content,
                                                                        monkeypatch):
    """--resume with --out a file hingeless did not write (text, empty): one line that says
    what it is, exit status 2 before any point is computed, and the file left as it was."""
    counter = Counter()
    monkeypatch.setattr(sweeps, "run_chunk", counter)
    out = tmp_path / "other.nc"
    out.write_bytes(content)
    # --workers 1: in this process, where the counter would see a chunk computed
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out), "--resume",
                                 "--workers", "1"])
    assert result.exit_code == 2
    assert result.stderr == (f"hingeless: error: cannot resume: {out} is not a hingeless "
                             "sweep file; choose another --out\n")
    assert counter.chunks == [] and out.read_bytes() == content
    assert os.listdir(tmp_path) == ["other.nc"]


def test_resume_with_nothing_to_resume_is_refused_before_computing(tmp_path, monkeypatch):
    """--resume means "continue what I started": with neither FILE.nc nor its chunk store
    (a mistyped --out, a store removed) it is one line and exit status 2 before any point
    is computed, and nothing is created; the library refuses the same."""
    counter = Counter()
    monkeypatch.setattr(sweeps, "run_chunk", counter)
    out = tmp_path / "typo.nc"
    result = runner.invoke(app, ["sweep", *ARGS, "--out", str(out), "--resume",
                                 "--workers", "1"])  # in this process: the counter sees it
    assert result.exit_code == 2
    assert result.stderr == (f"hingeless: error: --resume: nothing to resume at {out} (no "
                             f"chunks in {out}.parts and no finished file); run without "
                             "--resume to start\n")
    assert result.stdout == ""
    with pytest.raises(StoreError, match="nothing to resume"):
        sweeps.sweep(**LIBRARY, out=out, resume=True)
    assert counter.chunks == [] and os.listdir(tmp_path) == []


def test_the_advice_names_the_options_that_give_what_differs():
    from hingeless.studies.store import _resume_advice

    def advice(stored, current):
        return _resume_advice({"hingeless_version": "1", **stored},
                              {"hingeless_version": "1", **current})

    assert advice({"case": {"sections": {"r": [0, 1]}}}, {"case": {"sections": {"r": [0, 2]}}}
                  ) == "give the same --case to resume it, or choose another --out"
    assert advice({"case": {"lock_number": 5.0}, "axes": [["kappa", [1]]]},
                  {"case": {"lock_number": 0.0}, "axes": [["kappa", [2]]]}) == (
        "give the same --grid and --vacuum or --set lock_number to resume it, or choose "
        "another --out")
    assert advice({"chunk_points": 4, "theta": [0.0]}, {"chunk_points": 5, "theta": [0.1]}
                  ) == "give the same --theta to resume it, or choose another --out"
    assert advice({"chunk_points": 4}, {"chunk_points": 5}) == "add --chunk-size 4 to resume it"
    assert advice({}, {}) == "choose another --out"  # the digests alone differ
    assert _resume_advice({}, {"kind": "critical"}) == "choose another --out"  # not a sweep


def _npz_bytes(**arrays) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


@pytest.mark.parametrize("damage", ["truncated", "0-d points", "2-d points", "0-d column",
                                    "one array, not an archive", "points alone"])
def test_a_damaged_or_foreign_chunk_reads_as_none(tmp_path, damage):
    """A chunk file cut short, or an archive not of a chunk's layout, is unreadable (None:
    the sweep warns in one line and computes it again), never a traceback."""
    store = SweepStore(tmp_path / "x.nc")
    store.parts.mkdir()
    store.write_chunk(0, [{"point": j, "theta_crit": 0.1 * j, "message": ""} for j in range(3)])
    whole = store.chunk_path(0).read_bytes()
    one = io.BytesIO()
    np.save(one, np.arange(3))
    content = {"truncated": whole[: len(whole) // 2],
               "0-d points": _npz_bytes(points=np.array(3)),
               "2-d points": _npz_bytes(points=np.zeros((2, 2), dtype=np.int64)),
               "0-d column": _npz_bytes(points=np.arange(3), **{"c.theta_crit": np.array(1.0)}),
               "one array, not an archive": one.getvalue(),
               "points alone": _npz_bytes(points=np.arange(3))}[damage]
    store.chunk_path(0).write_bytes(content)
    assert store.read_chunk(0) is None


def _stopped_store(tmp_path, case_text, *args):
    """The command ``sweep --case c.toml ARGS --chunk-size 1 --out s.nc`` (and its case
    file), interrupted after 3 chunks: a store to resume."""
    case, command = interrupted_sweep(tmp_path, case_text, args)
    return case, command + list(args)


RIGID = 'base = "seed-eq15"\nmodel = "rigid"\nflap_frequency = 1.15\n'
RANGE = ["--grid", "lag_frequency=0.6:1.5:24", "--theta", "0:0.3:13"]


def test_resume_after_the_case_file_changed_names_the_file(tmp_path):
    """--resume once the case file is edited: the refusal names the file and the value it
    gave, and what resumes (the file as it was, or --set), not the stored key
    (case.flap_frequency) as an option to give again; the --set resumes (the file as it
    was: below, for the [sweep] table)."""
    case, command = _stopped_store(tmp_path, RIGID, *RANGE)
    case.write_text(RIGID.replace("1.15", "1.2"))
    assert resume_refusal(command) == (
        f"({case}: flap_frequency 1.15 there, 1.2 here); to resume it give {case} as it was"
        " (or --set flap_frequency=1.15), or choose another --out")
    result = runner.invoke(app, command + ["--set", "flap_frequency=1.15", "--resume"])
    assert result.exit_code == 0, result.stderr
    assert "3 of 24 grid points are done and reused" in result.stderr


def test_resume_with_an_option_changed_names_the_option(tmp_path):
    """An option typed differently: named as typed (--set, --vacuum, --grid, --critical),
    with the value that resumes."""
    case, command = _stopped_store(tmp_path, RIGID, *RANGE)
    assert resume_refusal(command + ["--set", "lock_number=6"]) == (
        "(--set lock_number 5.0 there, 6.0 here); to resume it give --set lock_number=5.0, "
        "or choose another --out")
    assert resume_refusal(command + ["--vacuum"]) == (
        "(--vacuum: lock_number 5.0 there, 0.0 here); to resume it give no --vacuum, or "
        "choose another --out")
    grid = command.index("lag_frequency=0.6:1.5:24")
    assert resume_refusal(command[:grid] + ["lag_frequency=0.6:1.5:25"] + command[grid + 1:]) == (
        "(--grid: lag_frequency (24 values, 0.6 to 1.5) there, lag_frequency (25 values, 0.6"
        " to 1.5) here); to resume it give the same --grid, or choose another --out")
    assert resume_refusal(command + ["--set", "lock_number=6", "--set", "coupling=0.5"]) == (
        "(--set coupling 1.0 there, 0.5 here; --set lock_number 5.0 there, 6.0 here); to "
        "resume it give --set coupling=1.0 and --set lock_number=5.0, or choose another --out")


def test_resume_after_the_sweep_table_changed_names_the_table(tmp_path):
    """The grid or θ axis of the case file's [sweep] table edited: the table is named, and
    the file as it was resumes."""
    table = RIGID + '[sweep]\nlag_frequency = "0.6:1.5:24"\ntheta = "0:0.3:13"\n'
    case, command = _stopped_store(tmp_path, table)
    case.write_text(table.replace("0:0.3:13", "0:0.3:12"))
    assert resume_refusal(command) == (
        f"({case} [sweep]: theta (13 values, 0.0 to 0.3) there, theta (12 values, 0.0 to "
        f"0.3) here); to resume it give {case} [sweep] as it was, or choose another --out")
    case.write_text(table)
    # The table's grid there, a --grid here: no --grid resumes it.
    assert resume_refusal(command + ["--grid", "lag_frequency=0.6:1.5:25"]) == (
        f"({case} [sweep] there (lag_frequency (24 values, 0.6 to 1.5)), --grid here "
        "(lag_frequency (25 values, 0.6 to 1.5))); to resume it give no --grid, or choose "
        "another --out")
    result = runner.invoke(app, command + ["--resume"])
    assert result.exit_code == 0, result.stderr


CRITICAL = dict(case="seed-eq15", grid={"kappa": [0.001, 0.002, 0.003]}, critical=True,
                theta_range=(0.0, 0.05), modes=1, chunk_points=1)


def test_a_foreign_chunk_with_a_message_but_no_theta_crit_is_computed_again(tmp_path):
    """A chunk file of the right name and points whose records have a message but not the
    θ_crit fields (another program's, or another kind of sweep's): damaged, said in one
    warning and computed again (it was a KeyError at assembly); the result is the
    uninterrupted sweep's."""
    whole = sweeps.sweep(**CRITICAL)
    out = tmp_path / "c.nc"
    with pytest.raises(KeyboardInterrupt):
        sweeps.sweep(**CRITICAL, out=out, progress=stop_after(2))
    foreign = tmp_path / "c.nc.parts" / "chunk-000001.npz"
    np.savez(foreign, points=np.array([1]), **{"c.message": np.array([""])})
    with pytest.warns(HingelessWarning, match=r"1 damaged chunk in .* \(chunk-000001.npz\) "
                                              "will be computed again"):
        resumed = sweeps.sweep(**CRITICAL, out=out, resume=True)
    xr.testing.assert_identical(resumed, whole)
    # A θ_crit given as an array is not a θ_crit point's either.
    store = SweepStore(tmp_path / "d.nc")
    store.kind = "critical"
    store.parts.mkdir()
    good = sweeps.run_chunk(sweeps.make_spec(resolve_case("seed-eq15", modes=1),
                                             sweeps.axes_of(CRITICAL["grid"]), critical=True,
                                             theta_range=(0.0, 0.05), chunk_points=1), 0)
    store.write_chunk(0, good)
    assert np.array_equal(store.read_chunk(0)[0]["theta_crit"], good[0]["theta_crit"],
                          equal_nan=True)
    store.write_chunk(1, [dict(good[0], point=1, theta_crit=np.zeros(2))])
    assert store.read_chunk(1) is None


@pytest.mark.parametrize("critical", [True, False])
def test_the_point_keys_are_every_key_the_assembly_needs(critical):
    """POINT_KEYS is complete: a chunk whose points lack any other key of a real record
    still assembles (an older chunk without 'excluded' or 'name', say), and one that lacks
    a key of POINT_KEYS is refused by read_chunk, so no foreign chunk reaches a KeyError."""
    from hingeless.studies.dataset import assemble_plain
    from hingeless.studies.store import POINT_KEYS

    case = resolve_case("seed-eq15", modes=1)
    axes = sweeps.axes_of({"kappa": [0.001, 0.002]})
    spec = (sweeps.make_spec(case, axes, critical=True, theta_range=(0.0, 0.05),
                             chunk_points=2) if critical
            else sweeps.make_spec(case, axes, [0.0, 0.05], chunk_points=2))
    records = sweeps.run_chunk(spec, 0)
    keys = POINT_KEYS["critical" if critical else "eigenvalues"]
    assert set(keys) <= set(records[0])
    for key in set(records[0]) - {"point"} - set(keys):
        assemble_plain(spec, [{k: v for k, v in r.items() if k != key} for r in records])


def test_resume_without_the_options_it_was_made_with_names_them(tmp_path):
    """Made with --vacuum and --model, resumed without them: the options to add again,
    not the case file (unchanged) as it was."""
    case, command = _stopped_store(tmp_path, 'base = "seed-eq15"\nmodes = 1\n', "--grid",
                                   "lambda_lag=0.05:0.2:24", "--theta", "0:0.1:3",
                                   "--vacuum", "--model", "rigid")
    bare = [item for item in command if item not in ("--vacuum", "--model", "rigid")]
    said = resume_refusal(bare)
    assert said.endswith("to resume it give --vacuum and --model rigid, or choose another "
                         "--out"), said
    assert f"{case}: lock_number 0.0 there, 5.0 here" in said
