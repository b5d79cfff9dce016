"""Large section tables (issue 18 item 4): cost and memory linear in the stations.

References: the dense running-integral matrices of ``modes.composite_quadrature`` (the
operator applied panel by panel is the same matrix, to rounding); the scalar blade (a table
of ones at 2000 stations is the uniform blade); the same piecewise-linear blade given at few
stations (a linear taper at 11 stations, the example soft-in-plane blade at its own 7), whose
rule is the dense one. Memory and time per station count are measured by
``benchmarks/stations.py``, not here.
"""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import numpy as np
import pytest

import hingeless as h
from hingeless.model.equations import BladeEquations
from hingeless.model.modes import (DENSE_NODES, PanelIntegral, composite_quadrature,
                                   elastic_basis)
from hingeless.model.parameters import Blade, Options, load_case
from hingeless.model.sections import Sections

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def ones_table(r):
    ones = (1.0,) * len(r)
    return Sections(r=tuple(r), mass=ones, flap_stiffness=ones, lag_stiffness=ones,
                    torsion_stiffness=ones, chord=ones, mass_radius=ones,
                    mass_radius_flap=(0.0,) * len(r), mass_radius_lag=ones,
                    tension_radius=ones)


def tapered_table(r):
    """A linear taper from the clamp at 0.1 to the tip: the same blade at any stations."""
    r = np.asarray(r, dtype=float)
    s = (r - 0.1) / 0.9

    def line(root, tip):
        return tuple(root + (tip - root) * s)

    k1, k2 = np.array(line(0.3, 0.1)), np.array(line(1.25, 0.79))
    return Sections(r=tuple(r), mass=line(1.7, 0.5), flap_stiffness=line(3.0, 0.4),
                    lag_stiffness=line(2.5, 0.5), torsion_stiffness=line(2.0, 0.7),
                    chord=line(1.2, 0.8), mass_radius=tuple(np.sqrt(k1**2 + k2**2)),
                    mass_radius_flap=tuple(k1), mass_radius_lag=tuple(k2),
                    tension_radius=line(1.2, 0.9), twist=line(0.1, -0.1),
                    cg_offset=line(-0.002, -0.001))


@pytest.mark.parametrize("counts", [(8, 8, 8, 8), (8, 13, 9, 8, 11)])
def test_panel_integral_is_the_dense_matrix(counts):
    # One count (the contiguous path) and several (gathered by count), complex operands.
    rng = np.random.default_rng(7)
    breaks = (0.0,) + tuple(np.sort(rng.uniform(0.05, 0.95, len(counts) - 1))) + (1.0,)
    x, weights, from_root = composite_quadrature(breaks, counts)
    to_tip = weights[None, :] - from_root
    lengths = np.diff(breaks)
    f = rng.normal(size=(2, 3, x.size)) + 1j * rng.normal(size=(2, 3, x.size))
    for operator, dense in ((PanelIntegral(counts, lengths), from_root),
                            (PanelIntegral(counts, lengths, tip=True), to_tip)):
        assert operator.shape == dense.shape
        np.testing.assert_allclose(operator.toarray(), dense, rtol=0, atol=1e-16)
        np.testing.assert_allclose(operator.T.toarray(), dense.T, rtol=0, atol=1e-16)
        for got, want in ((f @ operator.T, f @ dense.T), (f @ operator, f @ dense),
                          (operator @ f[0, 0], dense @ f[0, 0]),
                          (operator @ f[0].T, dense @ f[0].T)):
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    # ∫ from the root of 1 is x; to the tip, 1 - x.
    np.testing.assert_allclose(PanelIntegral(counts, lengths) @ np.ones(x.size), x,
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(PanelIntegral(counts, lengths, tip=True) @ np.ones(x.size),
                               1.0 - x, rtol=0, atol=1e-15)


def test_a_large_table_holds_nothing_quadratic_in_the_stations():
    # Before: dense (G, G) integration matrices (2 GB each at 2000 stations).
    r = np.linspace(0.1, 1.0, 2000)
    basis = elastic_basis(6, root=0.1, stations=r)
    G = basis.x.size
    assert G == 8 * 1999
    assert isinstance(basis.from_root, PanelIntegral)
    assert isinstance(basis.to_tip, PanelIntegral)
    eqs = BladeEquations(Blade(root_cutout=0.1, sections=tapered_table(r)), Options())
    sizes = [np.size(v) for v in vars(eqs).values() if isinstance(v, np.ndarray)]
    sizes += [np.size(v) for v in vars(basis).values() if isinstance(v, np.ndarray)]
    assert max(sizes) <= 3 * G * eqs.nb
    # A small table keeps the dense matrices (bit for bit the rule of before).
    small = elastic_basis(6, root=0.1, stations=np.linspace(0.1, 1.0, 11))
    assert isinstance(small.from_root, np.ndarray) and small.x.size <= DENSE_NODES


def test_a_2000_station_table_of_ones_is_the_scalar_blade():
    # The residual and its exact linearization off equilibrium, with precone and rates,
    # against the scalar blade on one Gauss rule of 64 nodes (the default 40 leave a
    # truncation of 1.2e-12 of the largest term with N = 6; 60 and more, 3e-15): the 8 nodes
    # on each of the 1999 panels integrate every term to rounding (measured 9e-15).
    scalar = Blade(precone=0.05, gyration_ratio=0.0)
    table = dataclasses.replace(scalar, sections=ones_table(np.linspace(0.0, 1.0, 2000)))
    options = Options(modes=6)
    a, b = BladeEquations(scalar, options, nodes=64), BladeEquations(table, options)
    assert b.basis.x.size == 8 * 1999
    rng = np.random.default_rng(11)
    q, qd, qdd = (0.02 * rng.normal(size=a.size) for _ in range(3))
    ra = a.residual(q, qd, qdd, theta=0.2, inflow=0.05)
    rb = b.residual(q, qd, qdd, theta=0.2, inflow=0.05)
    np.testing.assert_allclose(rb, ra, rtol=0, atol=1e-13 * np.max(np.abs(ra)))
    la, lb = a.linearization(q[None], 0.2, 0.05), b.linearization(q[None], 0.2, 0.05)
    for name in ("residual", "stiffness", "damping", "mass", "inflow_column"):
        x, y = getattr(la, name), getattr(lb, name)
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-13 * max(np.max(np.abs(x)), 1.0),
                                   err_msg=name)
    seed = h.builtin_case("seed-eq15")
    one = h.stability_at(seed, 0.25).eigenvalues
    many = h.stability_at(seed.replace(sections=table.sections), 0.25).eigenvalues
    np.testing.assert_allclose(many, one, rtol=1e-12)  # measured 1.0e-14


def test_a_taper_at_2000_stations_is_the_taper_at_11():
    # The same piecewise-linear (here linear) blade: the 11-station table's dense rule and
    # the 2000-station table's panel-by-panel one integrate it to rounding (measured 5e-15
    # with air at θ = 0.2, 9e-16 of the largest root in vacuo).
    seed = h.builtin_case("seed-eq15").replace(root_cutout=0.1)
    few = seed.replace(sections=tapered_table(np.linspace(0.1, 1.0, 11)))
    many = seed.replace(sections=tapered_table(np.linspace(0.1, 1.0, 2000)))
    np.testing.assert_allclose(h.stability_at(many, 0.2).eigenvalues,
                               h.stability_at(few, 0.2).eigenvalues, rtol=1e-12)
    vacuum_few = h.stability_at(few, 0.0, vacuum=True).eigenvalues
    vacuum_many = h.stability_at(many, 0.0, vacuum=True).eigenvalues
    np.testing.assert_allclose(vacuum_many, vacuum_few, rtol=0,
                               atol=1e-12 * np.max(np.abs(vacuum_few)))


def _resampled_example(tmp_path, stations):
    """examples/hingeless-soft-inplane.toml with its CSV table resampled onto its own stations
    plus a uniform grid of ``stations`` points: the same piecewise-linear blade."""
    lines = (EXAMPLES / "hingeless-soft-inplane-sections.csv").read_text().splitlines()
    rows = [line for line in lines if not line.startswith("#")]
    header = rows[0]
    data = np.array([[float(v) for v in row.split(",")] for row in rows[1:]])
    r = np.union1d(data[:, 0], np.linspace(data[0, 0], data[-1, 0], stations))
    columns = [r] + [np.interp(r, data[:, 0], data[:, k]) for k in range(1, data.shape[1])]
    names = header.split(",")
    k1, k2 = columns[names.index("mass_radius_flap")], columns[names.index("mass_radius_lag")]
    # k_m from the interpolated principal radii (so that k_m² = k_m1² + k_m2² holds).
    columns[names.index("mass_radius")] = np.sqrt(k1**2 + k2**2)
    table = tmp_path / "sections.csv"
    table.write_text(header + "\n" + "\n".join(
        ",".join(repr(float(c[k])) for c in columns) for k in range(r.size)) + "\n")
    text = (EXAMPLES / "hingeless-soft-inplane.toml").read_text()
    case_file = tmp_path / "case.toml"
    case_file.write_text(text.replace("hingeless-soft-inplane-sections.csv", table.name))
    return load_case(case_file), r.size


def test_the_example_blade_at_2000_stations_is_the_example(tmp_path):
    example = load_case(EXAMPLES / "hingeless-soft-inplane.toml")
    case, count = _resampled_example(tmp_path, 1995)
    assert count == 2000 and len(case.blade.sections.r) == 2000
    # The reference values (r²-weighted means, exact per interval) are the example's.
    for name in ("lambda_flap", "lambda_lag", "kappa", "lock_number"):
        assert getattr(case.blade, name) == pytest.approx(getattr(example.blade, name),
                                                          rel=1e-12), name
    # Against the example on 600 nodes (its own 48, 8 per panel, leave a truncation of 9e-11
    # in the roots; 300 and more agree to 4e-15): the 2000-station table's rule is converged
    # (measured 6e-15).
    def roots(case, nodes=None):
        eqs = BladeEquations(case.blade, case.options, nodes=nodes)
        return h.analyze(eqs, h.equilibria(eqs, [0.2])[0]).eigenvalues

    np.testing.assert_allclose(roots(case), roots(example, 600), rtol=1e-13)


def test_points_of_a_large_table_stack_in_lockstep():
    # The panel-by-panel operators are the basis's, shared by every point of it: the points
    # stack (one structure), and row p of the stacked linearization is point p's alone.
    from hingeless.analyses import lockstep
    from hingeless.analyses.analysis import build_equations, resolve_case

    table = tapered_table(np.linspace(0.1, 1.0, 300))
    case = resolve_case("seed-eq15", modes=4, sections=table, root_cutout=0.1)
    single = [build_equations(case.replace(lambda_lag=lag, kappa=kappa))
              for lag, kappa in ((0.08, 0.002), (0.15, 0.003), (0.1, 0.0025))]
    assert single[0].basis.x.size > DENSE_NODES
    assert len({lockstep.structure_key(e) for e in single}) == 1
    stacked = lockstep.stack_equations(single)
    rng = np.random.default_rng(5)
    q = 0.02 * rng.standard_normal((3, stacked.size))
    theta, inflow = np.array([0.05, 0.2, 0.3]), np.array([0.02, 0.05, 0.06])
    lin = stacked.linearization(q, theta, inflow, with_theta=True)
    for p, eqs in enumerate(single):
        one = eqs.linearization(q[p][None], theta[p], inflow[p], with_theta=True)
        for name in ("residual", "stiffness", "theta_column", "damping", "mass"):
            b = getattr(one, name)[0]
            np.testing.assert_allclose(getattr(lin, name)[p], b, rtol=0,
                                       atol=1e-13 * np.abs(b).max(), err_msg=name)


# --------------------------------------------------------------------------- resources


def test_check_memory_says_what_it_needs_and_what_is_available():
    from hingeless import resources
    from hingeless.errors import HingelessError, ResourceError

    with pytest.raises(ResourceError) as error:
        resources.check_memory(12_000_000_000, "the thing", "do less", available=4_000_000_000)
    message = str(error.value)
    assert "\n" not in message
    assert message == ("the thing needs about 12 GB of memory and 4.0 GB is available: "
                       "do less")
    assert isinstance(error.value, HingelessError) and isinstance(error.value, MemoryError)
    # Within the safe fraction (80 %), or below the unchecked size: no error.
    resources.check_memory(3_000_000_000, "the thing", "do less", available=4_000_000_000)
    resources.check_memory(resources.CHECKED_ABOVE, "the thing", "do less", available=1)
    assert resources.available_memory() is None or resources.available_memory() > 0


@pytest.mark.parametrize("files, expected", [
    # cgroup v2: 2 GB limit, 1.5 GB used of which 0.3 GB reclaimable page cache
    ({"max": "2000000000\n", "current": "1500000000\n",
      "stat": "anon 1200000000\ninactive_file 300000000\n"}, 800_000_000),
    ({"max": "max\n", "current": "1500000000\n"}, None),  # v2 without a limit
    ({"max": "max\n", "v1limit": "4000000000\n", "v1usage": "1000000000\n"},
     3_000_000_000),  # the first folder without a limit, the next with one: that one
    ({"max": "2000000000\n", "current": "2500000000\n"}, 0),  # over it: nothing left
    ({"max": "5000000000\n", "current": "1000000000\n", "v1limit": "2000000000\n",
      "v1usage": "500000000\n"}, 1_500_000_000),  # a looser own limit: the parent's counts
    ({"v1limit": "9223372036854771712\n", "v1usage": "5\n"}, None),  # v1 "no limit"
    ({"v1limit": "4000000000\n", "v1usage": "1000000000\n",
      "v1stat": "cache 5\ntotal_inactive_file 200000000\n"}, 3_200_000_000),
    ({}, None),  # no cgroup files (not Linux, or no memory controller)
])
def test_a_containers_memory_limit_caps_the_available_memory(tmp_path, monkeypatch, files,
                                                            expected):
    """In a memory-limited container /proc/meminfo shows the host's memory: the limit less
    the usage (the reclaimable page cache counted free) is what a pass may take."""
    from hingeless import resources

    for name, text in files.items():
        (tmp_path / name).write_text(text)
    paths = tuple(tuple(str(tmp_path / n) for n in names) + (key,) for names, key in (
        (("max", "current", "stat"), "inactive_file"),
        (("v1limit", "v1usage", "v1stat"), "total_inactive_file")))
    assert resources.container_memory(paths) == expected
    # The host's /proc/meminfo written here: two live reads of it differ on a busy machine.
    host = 3_100_000 * 1024  # below one limit (3.2 GB), above the others
    real_open = open

    def meminfo(path, *args, **kwargs):
        if path == "/proc/meminfo":
            return io.StringIO("MemTotal: 9000000 kB\nMemAvailable: 3100000 kB\n")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(resources, "open", meminfo, raising=False)
    monkeypatch.setattr(resources, "CGROUP_MEMORY", ())  # the host's figure alone
    assert resources.available_memory() == host
    monkeypatch.setattr(resources, "CGROUP_MEMORY", paths)
    assert resources.available_memory() == (host if expected is None else min(host, expected))


def _traced_peaks(eqs) -> list:
    """The traced peak bytes (tracemalloc counts numpy's buffers) of the linearization and
    of the linearization with the thrust, with ∂/∂θ, of three points at θ = 0.2."""
    import tracemalloc

    q = 0.01 * np.ones((3, eqs.size))
    theta, inflow = np.full(3, 0.2), np.full(3, 0.05)
    peaks = []
    for method in (eqs.linearization, eqs.thrust_linearization):
        method(q, theta, inflow, with_theta=True)  # warm (caches)
        tracemalloc.start()
        try:
            method(q, theta, inflow, with_theta=True)
            peaks.append(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
    return peaks


def test_the_estimate_bounds_the_measured_peak_of_a_pass():
    # The check is conservative: the estimate is at least the traced peak of the largest
    # pass (the linearization with the thrust; measured 24.3 live arrays) and within 50 % of
    # the plain linearization's (19.5); tracemalloc counts numpy's buffers.
    table = tapered_table(np.linspace(0.1, 1.0, 300))
    eqs = BladeEquations(Blade(root_cutout=0.1, sections=table), Options(modes=6))
    peaks = _traced_peaks(eqs)
    estimate = eqs.jet_bytes(3)
    assert max(peaks) <= estimate <= 1.5 * min(peaks), (peaks, estimate)


def test_the_estimate_bounds_the_peak_of_the_soft_in_plane_example():
    # The largest peak measured (28.9 live arrays of the 30 estimated: its linearization
    # with the thrust; offsets and a section table carry more fields than the tapered
    # blade above).
    eqs = h.build_equations(h.resolve_case(str(EXAMPLES / "hingeless-soft-inplane.toml")))
    peaks = _traced_peaks(eqs)
    estimate = eqs.jet_bytes(3)
    assert max(peaks) <= estimate <= 1.5 * min(peaks), (peaks, estimate)


def test_a_pass_that_does_not_fit_stops_before_it_starts(monkeypatch):
    from hingeless import resources
    from hingeless.errors import ResourceError

    monkeypatch.setattr(resources, "available_memory", lambda: 1_000_000_000)
    table = tapered_table(np.linspace(0.1, 1.0, 2000))
    eqs = BladeEquations(Blade(root_cutout=0.1, sections=table), Options(modes=6))
    with pytest.raises(ResourceError, match=r"at 10 operating points at once on 15992 "
                       r"quadrature nodes \(N = 6, a 2000-station section table\) needs "
                       r"about 2\.1 GB of memory and 1\.0 GB is available"):
        eqs.linearization(np.zeros((10, eqs.size)), 0.1, 0.05)
    eqs.linearization(np.zeros((1, eqs.size)), 0.1, 0.05)  # 219 MB: fits


def test_mode_tables_that_do_not_fit_stop_before_they_are_built(monkeypatch):
    from hingeless import resources
    from hingeless.errors import ResourceError

    monkeypatch.setattr(resources, "available_memory", lambda: 300_000_000)
    blade = Blade(root_cutout=0.1, sections=tapered_table(np.linspace(0.1, 1.0, 10_000)))
    # 79,992 nodes × 61 × 8 arrays of 8 bytes = 312 MB, above 80 % of 300 MB.
    with pytest.raises(ResourceError, match=r"^the mode tables of a 10000-station section "
                       r"table \(79992 quadrature nodes, N = 20\) needs about 312 MB of "
                       r"memory and 300 MB is available: use fewer stations or fewer modes$"):
        BladeEquations(blade, Options(modes=20))


def test_a_sweep_of_a_large_table_chunks_to_fit(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from hingeless import resources
    from hingeless.interfaces.cli import app
    from hingeless.studies import sweeps

    case = h.builtin_case("seed-eq15").replace(
        root_cutout=0.1, sections=tapered_table(np.linspace(0.1, 1.0, 2000)))
    per_point = h.build_equations(case).jet_bytes(1)
    assert 150e6 < per_point < 250e6
    # The default chunk: at most BATCH_BUDGET (1 GiB) in lockstep, the same on every machine.
    fit = resources.BATCH_BUDGET // per_point
    axis = sweeps.Axis("kappa", tuple(np.linspace(0.001, 0.003, 200)))
    assert sweeps.make_spec(case, [axis]).chunk_points == fit
    assert sweeps.make_spec(case.replace(sections=None), [axis]).chunk_points == 32
    # A chunk that does not fit: one line, status 2, before anything is written.
    monkeypatch.setattr(resources, "available_memory", lambda: 4_000_000_000)
    path = tmp_path / "case.toml"
    path.write_text(case.to_toml())
    out = tmp_path / "sweep.nc"
    result = CliRunner().invoke(app, ["sweep", "--case", str(path), "--grid",
                                      "kappa=0.001:0.003:200", "--chunk-size", "100",
                                      "--out", str(out)])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: a sweep chunk of 100 "
                                                   "points in lockstep on 15992 quadrature")
    assert f"give --chunk-size {int(0.8 * 4e9 // per_point)} or less" in lines[0]
    assert not out.exists() and not (tmp_path / "sweep.nc.parts").exists()


def test_a_large_table_gets_a_note_of_its_memory(monkeypatch):
    from hingeless.interfaces import cli_options

    notes = []
    monkeypatch.setattr(cli_options, "_progress", lambda note, json_output: notes.append(note))
    case = h.builtin_case("seed-eq15").replace(
        root_cutout=0.1, sections=tapered_table(np.linspace(0.1, 1.0, 2000)))
    cli_options._large_table_note(case)
    cli_options._large_table_note(
        case.replace(sections=tapered_table(np.linspace(0.1, 1.0, 99))))
    assert len(notes) == 1
    assert notes[0].startswith("note: 2000 stations, 15992 quadrature nodes, N = 6: about "
                               "219 MB of memory per operating point in a linearization")


def test_blades_of_one_basis_share_its_tables():
    # A sweep's points of one large table hold only their own node properties (about 3 MB
    # each at 2000 stations, N = 6), not a copy of the basis's stacked tables (7.7 MB more).
    table = tapered_table(np.linspace(0.1, 1.0, 300))
    a, b = (BladeEquations(Blade(root_cutout=0.1, sections=table, kappa=kappa), Options())
            for kappa in (0.002, 0.003))
    assert a.basis is b.basis
    assert a._tables is b._tables
    for name in a._tables._fields:  # every table, not a copy of it
        assert getattr(a._tables, name) is getattr(b._tables, name), name
    assert not a._tables.projection.flags.writeable


def test_the_cgroup_folders_are_the_processs_own_then_the_roots(tmp_path):
    """/proc/self/cgroup names the process's cgroup (a batch job's, a service's), whose
    ancestors' limits hold for it too; a container's namespace shows "/", its own root."""
    from hingeless import resources

    membership = tmp_path / "cgroup"
    membership.write_text("12:memory:/slurm/job_7\n4:cpu,cpuacct:/slurm/job_7\n"
                          "0::/user.slice/job.scope\n")
    root = str(tmp_path)
    assert resources.cgroup_folders("memory", root, str(membership)) == (
        [f"{root}/user.slice/job.scope", f"{root}/user.slice", root],
        [f"{root}/memory/slurm/job_7", f"{root}/memory/slurm", f"{root}/memory"])
    assert resources.cgroup_folders("cpu", root, str(membership))[1] == [
        f"{root}/cpu/slurm/job_7", f"{root}/cpu/slurm", f"{root}/cpu"]
    membership.write_text("0::/../outside\n")  # outside the namespace's root: the root
    assert resources.cgroup_folders("memory", root, str(membership))[0] == [root]
    membership.write_text("0::/\n")  # a container's own namespace
    assert resources.cgroup_folders("memory", root, str(membership)) == (
        [root], [f"{root}/memory"])
    assert resources.cgroup_folders("memory", root, str(tmp_path / "none")) == (
        [root], [f"{root}/memory"])
