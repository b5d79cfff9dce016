"""A refused ``--resume`` names where the stored sweep's grid and θ axis were given (``--grid``
or the case file's ``[sweep]`` table; ``--theta``, the table or the default), as its store
recorded it, and what resumes it; a store without the record (an older one) or a finished
file is worded without guessing; every option is spelled as the store's one table spells it.
"""

import json

import pytest
from typer.testing import CliRunner

from hingeless.errors import DifferentSweepError
from hingeless.interfaces import cli_resume, cli_sweep
from hingeless.interfaces.cli import app
from hingeless.studies import sweeps
from hingeless.studies.store import MADE_WITH, OPTIONS_OF, _resume_advice, options_of

from cli_run import interrupted_sweep, resume_refusal

runner = CliRunner()

RIGID = 'base = "seed-eq15"\nmodel = "rigid"\nflap_frequency = 1.15\n'
TABLE = '[sweep]\nlag_frequency = "0.6:1.5:24"\n'


def _resumes(command):
    result = runner.invoke(app, command + ["--resume"])
    assert result.exit_code == 0, result.stderr
    assert "3 of 24 grid points are done and reused" in result.stderr


GRID = ["--grid", "lag_frequency=0.6:1.5:24"]
OTHER = "lag_frequency (24 values, 0.6 to 1.5)"


def test_the_store_records_where_the_grid_and_theta_were_given(tmp_path):
    case, _ = interrupted_sweep(tmp_path, RIGID + TABLE, ["--theta", "0:0.3:3"])
    manifest = json.loads((tmp_path / "s.nc.parts" / "manifest.json").read_text())
    assert manifest["made_with"] == {"grid": "[sweep]", "theta": "--theta"}
    assert "made_with" not in manifest["spec"]  # not in the digest: the same sweep


def test_made_with_grid_resumed_with_the_table_names_the_grid(tmp_path):
    """Made with --grid, resumed with the case file's (other) [sweep] axes: the --grid is
    what resumes it, not "the table as it was" (it never gave this grid)."""
    table = RIGID + '[sweep]\nlag_frequency = "0.6:1.5:12"\n'
    case, command = interrupted_sweep(tmp_path, table, [*GRID, "--theta", "0:0.3:3"])
    assert resume_refusal(command + ["--theta", "0:0.3:3"]) == (
        f"(--grid there ({OTHER}), {case} [sweep] here (lag_frequency (12 values, 0.6 to "
        "1.5))); to resume it give the same --grid, or choose another --out")
    _resumes(command + GRID + ["--theta", "0:0.3:3"])


def test_made_with_the_table_resumed_with_a_grid_after_an_edit(tmp_path):
    """Made with the [sweep] table, which was edited since, resumed with --grid: no --grid
    and the table as it was resume it."""
    case, command = interrupted_sweep(tmp_path, RIGID + TABLE, ["--theta", "0:0.3:3"])
    case.write_text(RIGID + TABLE.replace(":24", ":25"))
    given = command + ["--grid", "lag_frequency=0.6:1.5:23", "--theta", "0:0.3:3"]
    assert resume_refusal(given) == (
        f"({case} [sweep] there ({OTHER}), --grid here (lag_frequency (23 values, 0.6 to "
        f"1.5))); to resume it give no --grid and {case} [sweep] as it was, or choose another"
        " --out")
    case.write_text(RIGID + TABLE)
    _resumes(command + ["--theta", "0:0.3:3"])


def test_resumed_with_another_case_file_does_not_name_it_for_the_stored_table(tmp_path):
    """Made with c.toml's [sweep] table, resumed with u.toml (another case, another table):
    the stored table is the case file's, as it was, not u.toml's, and the same --case."""
    case, command = interrupted_sweep(tmp_path, RIGID + TABLE)
    other = tmp_path / "u.toml"
    other.write_text(RIGID + TABLE.replace("1.5:24", "1.4:24"))
    command = [str(other) if part == str(case) else part for part in command]
    assert resume_refusal(command) == (
        f"(the case file's [sweep]: {OTHER} there, lag_frequency (24 values, 0.6 to 1.4) here;"
        " --case: the case c there, u here); to resume it give the case file's [sweep] as it"
        " was and the same --case, or choose another --out")


def test_theta_given_there_and_the_default_here(tmp_path):
    """Made with --theta, resumed without it from a case file whose table has no theta:
    the --theta, not "the table as it was"."""
    case, command = interrupted_sweep(tmp_path, RIGID, [*GRID, "--theta", "0:0.3:13"])
    assert resume_refusal(command + GRID) == (
        "(--theta there (theta (13 values, 0.0 to 0.3)), the default theta here (theta=0.0));"
        " to resume it give the same --theta, or choose another --out")
    _resumes(command + GRID + ["--theta", "0:0.3:13"])


def test_the_default_theta_there_and_a_theta_here(tmp_path):
    case, command = interrupted_sweep(tmp_path, RIGID, GRID)
    assert resume_refusal(command + GRID + ["--theta", "0:0.3:13"]) == (
        "(the default theta there (theta=0.0), --theta here (theta (13 values, 0.0 to 0.3)));"
        " to resume it give no --theta, or choose another --out")
    _resumes(command + GRID)


def test_a_store_without_the_record_is_worded_without_guessing(tmp_path):
    """A store made before the record (no made_with in its manifest) still resumes, and a
    refusal with the table here names both ways its grid may have been given."""
    table = RIGID + '[sweep]\nlag_frequency = "0.6:1.5:12"\n'
    case, command = interrupted_sweep(tmp_path, table, [*GRID, "--theta", "0:0.3:3"])
    path = tmp_path / "s.nc.parts" / "manifest.json"
    manifest = json.loads(path.read_text())
    del manifest["made_with"]
    path.write_text(json.dumps(manifest))
    assert resume_refusal(command + ["--theta", "0:0.3:3"]) == (
        f"({case} [sweep]: {OTHER} there, lag_frequency (12 values, 0.6 to 1.5) here); to "
        f"resume it give {case} [sweep] as it was (or the --grid it was made with), or "
        "choose another --out")
    _resumes(command + GRID + ["--theta", "0:0.3:3"])


def test_the_error_carries_the_record_and_an_empty_one_where_none_was_kept(tmp_path):
    case, command = interrupted_sweep(tmp_path, RIGID, [*GRID, "--theta", "0:0.3:3"])
    spec = cli_sweep._spec(str(case), None, None, "0:0.3:4", GRID[1:], False, 1, False)[0]
    with pytest.raises(DifferentSweepError) as raised:
        sweeps.run_sweep(spec, out=tmp_path / "s.nc", resume=True)
    assert raised.value.made_with == {"grid": "--grid", "theta": "--theta"}
    with pytest.raises(DifferentSweepError) as raised:
        raise DifferentSweepError("x", found="f", stored={}, current={})
    assert raised.value.made_with == {}


def test_an_edited_record_keeps_only_the_places_it_may_name(tmp_path):
    """A manifest's ``made_with`` edited by hand (a number, an unknown place, an unknown
    key) is read as not recorded there; the command line records only the places of
    MADE_WITH."""
    case, command = interrupted_sweep(tmp_path, RIGID, [*GRID, "--theta", "0:0.3:3"])
    path = tmp_path / "s.nc.parts" / "manifest.json"
    manifest = json.loads(path.read_text())
    assert all(manifest["made_with"][key] in places for key, places in MADE_WITH.items())
    manifest["made_with"] = {"grid": 5, "theta": "weird", "band": "--band"}
    path.write_text(json.dumps(manifest))
    spec = cli_sweep._spec(str(case), None, None, "0:0.3:4", GRID[1:], False, 1, False)[0]
    with pytest.raises(DifferentSweepError) as raised:
        sweeps.run_sweep(spec, out=tmp_path / "s.nc", resume=True)
    assert raised.value.made_with == {}
    assert "weird" not in resume_refusal(command + ["--theta", "0:0.3:4"])


@pytest.mark.parametrize("key", sorted(OPTIONS_OF))
def test_the_command_line_spells_each_option_as_the_table(key):
    """The command line's refusal names the option of each entry as the store's table
    spells it (its first: the one of its own where it has one)."""
    given = cli_resume.Given("c.toml", True, {"lock_number", "model"}, True, True, "--grid",
                             "--theta")
    stored, current = {"kind": ("critical", "eigenvalues"), "axes": ([["kappa", [1.0]]],
                                                                      [["kappa", [2.0]]]),
                       "theta": ([0.0], [0.1]), "theta_range": ([0.0, 0.6], [0.0, 0.5]),
                       "band": ([0.0, 1.0], [0.0, 2.0]), "case.name": ("a", "b"),
                       "case.model": ("rigid", "elastic")}.get(key, (1.0, 2.0))
    what, _ = cli_resume._difference(key, stored, current, given)
    assert options_of(key)[0] in what


def test_the_library_names_every_option_that_gives_an_entry():
    """The library, which does not know what was typed, names each way (the table's)."""
    def advice(key):
        field = key.split(".")[-1]
        stored, current = ({"case": {field: 1}}, {"case": {field: 2}}) if key.startswith(
            "case.") else ({key: 1}, {key: 2})
        return _resume_advice({"hingeless_version": "1", **stored},
                              {"hingeless_version": "1", **current})

    assert advice("case.model") == ("give the same --model or --set model to resume it, or "
                                    "choose another --out")
    assert advice("case.kappa") == ("give the same --set kappa (or case file) to resume it,"
                                    " or choose another --out")
    assert advice("band") == "give the same --band to resume it, or choose another --out"


def test_a_critical_file_made_with_the_table_and_its_range_names_the_table(tmp_path):
    """A finished --critical file (no record) of a table whose theta is a search range
    ("0:0.3", not a θ axis), resumed with another --grid: the table gave the stored grid,
    so no --grid resumes it (the range did not hide the table's axes)."""
    case = tmp_path / "c.toml"
    case.write_text(RIGID + '[sweep]\nlag_frequency = [0.8, 1.2]\ntheta = "0:0.3"\n')
    command = ["sweep", "--case", str(case), "--critical", "--out", str(tmp_path / "s.nc")]
    result = runner.invoke(app, command)
    assert result.exit_code == 0, result.stderr
    assert resume_refusal(command + ["--grid", "lag_frequency=0.8,1.3"]) == (
        f"({case} [sweep] there (lag_frequency=0.8,1.2), --grid here (lag_frequency=0.8,1.3));"
        " to resume it give no --grid, or choose another --out")


def test_a_critical_store_of_the_default_range_resumed_with_a_table_theta(tmp_path):
    """Made with --critical and the default search range, resumed once the case file's
    table has a theta: no --theta is already what is typed; the --theta of the default
    (which wins over the table) resumes it, and each range is named where it came from."""
    case, command = interrupted_sweep(tmp_path, RIGID + TABLE, ["--critical"])
    case.write_text(RIGID + TABLE + 'theta = "0:0.5"\n')
    assert resume_refusal(command + ["--critical"]) == (
        f"(the default 0.0:0.6 there, {case} [sweep] theta 0.0:0.5 here); to resume it give "
        "--theta 0.0:0.6, or choose another --out")
    result = runner.invoke(app, command + ["--critical", "--theta", "0.0:0.6", "--resume"])
    assert result.exit_code == 0, result.stderr
    assert "3 of 24 grid points are done and reused" in result.stderr
