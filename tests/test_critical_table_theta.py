"""A critical sweep's search range from its case file's ``[sweep]`` ``theta``: read as
``--theta`` is with ``--critical`` (``START:STOP[:COUNT]``), ``--theta`` winning; a list of
values refused in one line, never silently replaced by the default 0:0.6."""

import numpy as np
import pytest
import xarray as xr

from cli_run import run


def _case(tmp_path, theta):
    path = tmp_path / "t.toml"
    path.write_text(f'base = "seed-eq15"\n[sweep]\nlambda_lag = [0.05, 0.1]\ntheta = {theta}\n')
    return str(path)


def _range(path):
    with xr.open_dataset(path) as ds:
        return np.asarray(ds.attrs["theta_range"], dtype=float)


@pytest.mark.parametrize("theta", ['"0:0.3:4"', '"0:0.3"'])
def test_table_theta_is_the_search_range(tmp_path, theta):
    """"START:STOP:COUNT" (COUNT ignored) or "START:STOP", as --theta takes it with
    --critical ("START:STOP" was refused as a θ axis, which needs a COUNT, before the
    search range was read)."""
    case = _case(tmp_path, theta)
    out = str(tmp_path / "c.nc")
    result = run("sweep", "--case", case, "--critical", "--out", out, "--workers", "1")
    assert result.exit_code == 0, result.stderr
    assert np.array_equal(_range(out), [0.0, 0.3])


def test_theta_option_wins_over_the_table(tmp_path):
    case = _case(tmp_path, "[0.0, 0.1]")  # a list: the table's range would be refused
    out = str(tmp_path / "c.nc")
    result = run("sweep", "--case", case, "--critical", "--theta", "0:0.5", "--out", out,
                 "--workers", "1")
    assert result.exit_code == 0, result.stderr
    assert np.array_equal(_range(out), [0.0, 0.5])


def test_table_theta_list_refused_in_one_line(tmp_path):
    case = _case(tmp_path, "[0.0, 0.1]")
    out = tmp_path / "c.nc"
    result = run("sweep", "--case", case, "--critical", "--out", str(out), "--workers", "1")
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: ")
    assert "[sweep] theta for sweep --critical is the search range" in lines[0]
    assert not out.exists()


def test_table_theta_reversed_range_is_refused_as_a_search_range(tmp_path):
    case = _case(tmp_path, '"0.3:0.1"')
    result = run("sweep", "--case", case, "--critical", "--workers", "1")
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "[sweep] theta for sweep --critical is the search range" \
        in lines[0] and "'0.3:0.1'" in lines[0]


def test_the_theta_help_names_the_table_as_the_critical_default():
    """--theta's help says a --critical sweep's default range is the table's theta first
    (it said 0:0.6 alone once the table's theta was read as the range)."""
    from typing import get_args

    from hingeless.interfaces.cli_sweep import ThetaSweepOption

    help_text = get_args(ThetaSweepOption)[1].help
    critical = help_text.split("With --critical:", 1)[1]
    assert "[sweep] table's theta, else 0:0.6" in critical
    from pathlib import Path

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    row = next(line for line in readme.splitlines()
               if line.startswith("| `--theta") and "with `--critical`" in line)
    assert "the `[sweep]` table's `theta`, else `0:0.6`" in row
