"""Ctrl-C keeps what was computed: ``simulate`` (library and command) returns or writes the
samples up to the interrupt and says so (status 130); ``report`` stops its worker processes
at once and says what it wrote.

The reference of the kept samples is the same run left to finish: the interrupted one must
be its exact prefix (the integrator is deterministic).
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from hingeless.analyses.response import SimulationInterrupted, simulate
from hingeless.interfaces import cli_response
from hingeless.interfaces.cli import app

TWO_PI = 2.0 * math.pi
SETTINGS = dict(modes=2)


def _interrupt_after(revolutions):
    def progress(done, total):
        if done >= revolutions:
            raise KeyboardInterrupt
    return progress


@pytest.mark.parametrize("linearized", [False, True])
def test_interrupted_simulation_keeps_the_samples(linearized):
    full = simulate("seed-eq15", 0.2, duration=2, linearized=linearized, **SETTINGS)
    with pytest.raises(SimulationInterrupted) as caught:
        simulate("seed-eq15", 0.2, duration=2, linearized=linearized,
                 progress=_interrupt_after(0.5), **SETTINGS)
    assert isinstance(caught.value, KeyboardInterrupt)
    part = caught.value.response
    assert part.interrupted and not part.success and not part.reached_bound
    assert "interrupted at psi" in part.message
    k = part.time.size
    assert 0.5 * TWO_PI - 2 * TWO_PI / 36 < part.end < 2 * TWO_PI and 1 < k < full.time.size
    assert np.array_equal(part.time, full.time[:k])
    assert np.array_equal(part.tip_lag, full.tip_lag[:k])
    assert np.array_equal(part.coordinates, full.coordinates[:k])


def test_cli_simulate_interrupted_writes_and_says_so(tmp_path, monkeypatch):
    """A KeyboardInterrupt raised in the progress callback, as Ctrl-C would arrive there."""
    def interrupt(self, done, total):
        if done >= 1.0:
            raise KeyboardInterrupt

    monkeypatch.setattr(cli_response._RevolutionProgress, "__call__", interrupt)
    csv, png = tmp_path / "a.csv", tmp_path / "a.png"
    result = CliRunner().invoke(app, ["simulate", "--theta", "0.2", "--set", "modes=2",
                                      "--duration", "5", "--output", str(csv),
                                      "--plot", str(png)])
    assert result.exit_code == 130
    assert "interrupted at psi" in result.stdout and "(FAILED)" not in result.stdout
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: interrupted at psi = ")
    assert "of 5 rev" in lines[0] and str(csv) in lines[0] and str(png) in lines[0]
    table = pd.read_csv(csv, index_col=0)
    full = simulate("seed-eq15", 0.2, duration=5, **SETTINGS)
    k = len(table)
    assert f"kept the {k} samples" in lines[0]
    assert TWO_PI - 2 * TWO_PI / 36 < table.index[-1] < 5 * TWO_PI
    assert np.allclose(table["tip_lag"].to_numpy(), full.tip_lag[:k], rtol=1e-11, atol=0)
    assert png.stat().st_size > 1000


def test_cli_simulate_json_when_interrupted(monkeypatch):
    def interrupt(self, done, total):
        if done >= 0.5:
            raise KeyboardInterrupt

    monkeypatch.setattr(cli_response._RevolutionProgress, "__call__", interrupt)
    result = CliRunner().invoke(app, ["simulate", "--set", "modes=2", "--duration", "3",
                                      "--json"])
    assert result.exit_code == 130
    import json

    data = json.loads(result.stdout)
    assert data["success"] is False and data["message"].startswith("interrupted at psi")
    assert len(data["time"]) == len(data["tip_lag"]) > 1


def _command(*args):
    """The CLI as a child process that takes SIGINT (a shell's background job ignores it)."""
    return subprocess.Popen(
        [sys.executable, "-m", "hingeless", *args], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def test_report_stops_promptly_on_sigint(tmp_path):
    """Ctrl-C while the worker processes compute: the command ends within a few seconds
    (it waited 10–16 s for the running tasks before) and says what it wrote."""
    out = tmp_path / "report"
    child = _command("report", "--quick", "--workers", "2", "--format", "png",
                     "--output", str(out))
    try:
        for line in child.stderr:  # wait until the pool has done some tasks
            if "report [" in line and int(line.split("]")[1].split("/")[0]) >= 3:
                break
        else:
            pytest.fail("no progress line: " + child.stdout.read())
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=30)
        reaction = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 130
    assert "hingeless: report interrupted after" in err and "report.md" in err
    assert reaction < 5.0
    assert not (out / "report.md").exists()


def _alive(pid: int) -> bool:
    """Whether process ``pid`` still runs (a zombie, ended and not yet reaped, does not)."""
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


POINTS = 240
"""The SIGTERM test's sweep: chunks of one point, about 4 s of work in all, so that the
signal sent once the first chunk is on disk arrives with most of them still to do even on
a starved machine (with 60 it finished 0.7–1 s after the first chunk)."""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("workers", [1, 2])  # 1: in the command's own process
def test_sweep_ended_by_sigterm_says_what_it_kept(tmp_path, workers):
    """SIGTERM (a batch system's, or kill's) stops a sweep as Ctrl-C does: the line of the
    chunks kept and how to resume, the workers ended, exit status 143 (128 + 15); the kept
    chunks resume. The signal is sent once the first chunk is on disk (no timing)."""
    out = tmp_path / "t.nc"
    parts = tmp_path / "t.nc.parts"
    args = ["sweep", "--model", "rigid", "--set", "flap_frequency=1.15", "--grid",
            f"lag_frequency=0.6:1.5:{POINTS}", "--theta", "0:0.3:13", "--chunk-size", "1",
            "--out", str(out), "--workers", str(workers)]
    child = _command(*args)
    try:
        while not list(parts.glob("chunk-*.npz")) and child.poll() is None:
            time.sleep(0.005)
        children = open(f"/proc/{child.pid}/task/{child.pid}/children").read().split()
        child.send_signal(signal.SIGTERM)
        _, err = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 143, err
    kept = len(list(parts.glob("chunk-*.npz")))
    lines = err.strip().splitlines()
    assert lines == [f"hingeless: interrupted: {kept} of {POINTS} chunks ({kept} of {POINTS}"
                     " grid points)"
                     f" are kept in {parts}; run the same command with --resume to continue"]
    assert 1 <= kept < POINTS and not out.exists()
    assert len(children) == (0 if workers == 1 else workers)
    assert not any(_alive(int(pid)) for pid in children)
    resumed = CliRunner().invoke(app, args + ["--resume"])
    assert resumed.exit_code == 0, resumed.stderr
    assert (f"resuming {out}: {kept} of {POINTS} grid points are done and reused"
            in resumed.stderr)
    assert out.exists() and not parts.exists()


def test_a_second_sigterm_ends_the_command_at_once():
    """The command's SIGTERM handler (docs/sweeps.md: "a second SIGTERM ends it at once"):
    the first signal is noted and raised as a KeyboardInterrupt, and leaves SIGTERM's
    default action (the process ends) for a second one; a handler the caller installed
    is left alone. Called in this process: no timing of two signals."""
    from hingeless.interfaces.cli import _stop_on_sigterm

    original = signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        terminated = []
        assert _stop_on_sigterm(terminated) is signal.SIG_DFL  # what to restore
        handler = signal.getsignal(signal.SIGTERM)
        assert callable(handler)
        with pytest.raises(KeyboardInterrupt):
            handler(signal.SIGTERM, None)
        assert terminated == [signal.SIGTERM]
        assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
        signal.signal(signal.SIGTERM, signal.SIG_IGN)  # the caller's choice: kept
        assert _stop_on_sigterm([]) is None
        assert signal.getsignal(signal.SIGTERM) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGTERM, original)


def test_cli_rotor_map_interrupted_says_so(tmp_path, monkeypatch):
    """Ctrl-C (or SIGTERM, the same KeyboardInterrupt) in a rotor map: one line on stderr,
    exit 130, no file."""
    from hingeless.studies import rotor_map

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(rotor_map, "rotor_map", interrupt)
    out = tmp_path / "map.nc"
    result = CliRunner().invoke(app, [
        "rotor", "--case", str(Path(__file__).resolve().parents[1] / "examples"
                               / "ground-resonance-articulated.toml"), "--rpm", "180:280:3",
        "--grid", "support_damping_x=1000:5000:2", "--out", str(out), "--workers", "1"])
    assert result.exit_code == 130
    assert result.stderr == ("hingeless: interrupted; nothing was written (a map is written "
                             "once all its grid points are done)\n")
    assert not out.exists()
