"""``hingeless rotor`` (issue 20): the text table, the JSON fields the issue names, the
Coleman diagram plot, and the one-line errors with exit status 2."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hingeless.interfaces.cli import app
from hingeless.interfaces.cli_rotor import parse_rpm

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "ground-resonance-articulated.toml"
runner = CliRunner()

ISOTROPIC = """name = "iso"
[rotor]
blades = 4
rpm = 250.0
[blade]
mass = 60.0
first_moment = 110.0
inertia = 300.0
hinge_offset = 0.3
[support]
mass_x = 2000.0
mass_y = 2000.0
stiffness_x = 3.0e5
stiffness_y = 3.0e5
"""


def _run(*args):
    return runner.invoke(app, ["rotor", *args])


def _file(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_json_has_the_issue_fields_and_the_band(tmp_path):
    result = _run("--case", str(_file(tmp_path, ISOTROPIC)), "--rpm", "100:400:16", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) == {"rpm", "roots", "bands", "method"}
    assert data["method"] == "multiblade"
    assert len(data["rpm"]) == len(data["roots"]) == 16
    assert set(data["roots"][0][0]) == {"real", "frequency_hz", "frequency",
                                        "damping_ratio", "name", "confidence"}
    reals = [root["real"] for root in data["roots"][5]]
    assert reals == sorted(reals, reverse=True)  # least damped first
    (band,) = data["bands"]
    assert band["name"] == "regressing lag"
    assert band["start_rpm"] < band["peak_rpm"] < band["stop_rpm"]


def test_the_example_text_and_plot(tmp_path):
    plot = tmp_path / "coleman.png"
    result = _run("--case", str(EXAMPLE), "--rpm", "150:300:6", "--plot", str(plot))
    assert result.exit_code == 0, result.output
    assert "method floquet" in result.stdout
    assert "unstable bands" in result.stdout
    assert "regressing lag" in result.stdout
    assert plot.stat().st_size > 1000


@pytest.mark.parametrize("edit, message", [
    (("mass = 60.0", "mass = 0.0"), "[blade] mass must be a finite number > 0"),
    (("mass_x = 2000.0", "mass_x = -1.0"), "[support] mass_x must be a finite number > 0"),
    (("mass_y = 2000.0\n", ""), "[support] needs the y axis: mass_y missing"),
    (("blades = 4", "blades = 1"), "[rotor] blades must be an integer from 2"),
    (("rpm = 250.0", "rpm = 250.0\ninoperative_dampers = [5]"),
     "blade 5 is not a blade of this rotor; blades are numbered from 1 to 4"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, edit, message):
    path = _file(tmp_path, ISOTROPIC.replace(*edit))
    result = _run("--case", str(path), "--rpm", "200")
    assert result.exit_code == 2
    assert result.stderr.startswith("hingeless: error: ")
    assert message in result.stderr
    assert result.stderr.count("\n") == 1


def test_the_plot_path_is_checked_before_computing(tmp_path):
    result = _run("--case", str(EXAMPLE), "--plot", str(tmp_path / "no" / "x.png"))
    assert result.exit_code == 2
    assert "does not exist" in result.stderr
    result = _run("--case", str(EXAMPLE), "--plot", str(tmp_path / "x.txt"))
    assert result.exit_code == 2 and "--plot must end in" in result.stderr


def test_not_a_rotor_case(tmp_path):
    result = _run("--case", str(_file(tmp_path, 'name = "x"\n')))
    assert result.exit_code == 2 and "not a rotor case" in result.stderr


def test_a_case_file_that_is_not_text_or_not_given_is_one_line(tmp_path):
    binary = tmp_path / "case.toml"
    binary.write_bytes(b"[support]\nmass_x = \xff\xfe\n")
    for case, message in ((str(binary), f"{binary}: not UTF-8 text (bad byte at offset 19)"),
                          ("", "cannot read rotor case '': give the path of a .toml file")):
        result = _run("--case", case)
        assert result.exit_code == 2
        assert result.stderr == f"hingeless: error: {message}\n"
    marked = tmp_path / "bom.toml"  # a byte-order mark, as some editors write: read
    marked.write_bytes(b"\xef\xbb\xbf" + ISOTROPIC.encode())
    result = _run("--case", str(marked), "--rpm", "200")
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize("args, message", [
    (["--rpm", "1e300"], "--rpm: 1e+300 rpm is outside 0.23 to 1e+06 rpm, the speeds this "
                         "case is solved at (no rotor runs near 1e+06 rpm, and far above it "
                         "the hub's terms overflow)\n"),  # was OverflowError
    (["--rpm", "1e-300"], "--rpm: 1e-300 rpm is outside 0.23 to 1e+06 rpm, the speeds this "
                          "case is solved at (from 0.001 times its rpm 230: a slower "
                          "revolution takes the Floquet method minutes)\n"),  # ran for hours
    (["--rpm", "0.2:300:3"], "--rpm: 0.2 rpm is outside 0.23 to 1e+06 rpm"),
    (["--grid", "rpm=100,2e6"], "--grid rpm: 2e+06 rpm is outside 0.23 to 1e+06 rpm"),
    (["--rpm", "100:2e6:2", "--grid", "support_damping=0,1"],
     "--rpm: 2e+06 rpm is outside 0.23 to 1e+06 rpm"),
])
def test_a_speed_no_case_is_solved_at_is_one_line_before_computing(monkeypatch, args,
                                                                    message):
    import hingeless.analyses.rotor_sweep as rotor_sweep
    import hingeless.studies.rotor_map as rotor_map

    def computed(*a, **k):
        raise AssertionError("computed before the speeds were checked")

    monkeypatch.setattr(rotor_sweep, "rotor_sweep", computed)
    monkeypatch.setattr(rotor_map, "rotor_sweep", computed)
    monkeypatch.setattr(rotor_map, "rotor_stability", computed)
    result = _run("--case", str(EXAMPLE), *args)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"hingeless: error: {message}")
    assert result.stderr.count("\n") == 1


def test_a_case_faster_than_any_rotor_is_refused(tmp_path):
    path = _file(tmp_path, ISOTROPIC.replace("rpm = 250.0", "rpm = 1e300"))
    result = _run("--case", str(path))
    assert result.exit_code == 2
    assert result.stderr == (f"hingeless: error: {path}: [rotor] rpm must be at most 1e+06 "
                             "[rpm], got 1e+300\n")


def test_parse_rpm():
    assert parse_rpm("100:200:3") == [100.0, 150.0, 200.0]
    assert parse_rpm("230") == [230.0]
    for bad in ("0", "200:100:3", "100:200:1", "a:b:c", "1:2"):
        with pytest.raises(ValueError, match="--rpm must be"):
            parse_rpm(bad)


def test_plot_coleman_draws_on_the_given_axes(tmp_path):
    from matplotlib.figure import Figure

    from hingeless.analyses.rotor_sweep import rotor_sweep
    from hingeless.model.rotor import load_rotor_case
    from hingeless.plots.rotor import plot_coleman

    sweep = rotor_sweep(load_rotor_case(_file(tmp_path, ISOTROPIC)), [150.0, 200.0, 300.0])
    top, bottom = Figure().subplots(2, 1)
    drawn = plot_coleman(sweep, top, bottom)
    assert drawn["frequency"] is top and drawn["real"] is bottom
    assert "regressing lag" in drawn["names"]
    assert len(drawn["bands"]) == 1
    only = plot_coleman(sweep, Figure().subplots())
    assert only["real"] is None


def test_the_blade_commands_send_a_rotor_case_to_rotor():
    result = runner.invoke(app, ["frequencies", "--case", str(EXAMPLE)])
    assert result.exit_code == 2
    assert "is a rotor case: run it with 'hingeless rotor --case FILE'" in result.stderr


HINGELESS = ROOT / "examples" / "ground-resonance-hingeless.toml"


def _drawn(monkeypatch, *args):
    """Run ``hingeless rotor ... --plot`` and return (stdout, the figure it saved)."""
    from matplotlib.figure import Figure

    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda figure, *a, **k: saved.append(figure))
    result = _run(*args)
    assert result.exit_code == 0, result.stderr
    (figure,) = saved
    return result.stdout, figure


def _below(roots_by_speed, top_hz):
    """The branch names with a root at or below ``top_hz`` at some speed (from --json)."""
    return {root["name"] for roots in roots_by_speed for root in roots
            if root["frequency_hz"] <= top_hz}


@pytest.mark.parametrize("extra, top_hz", [
    ((), 2 * 420.0 / 60.0),  # the default: 2 per rev of the top speed
    (("--max-frequency", "1.5"), 1.5 * 40.0 / (2 * math.pi)),  # 1.5 per rev of 40 rad/s
])
def test_the_hingeless_coleman_plot_ends_at_max_frequency(tmp_path, monkeypatch, extra,
                                                          top_hz):
    """The frequency axis ends at --max-frequency [per rev of the nominal speed, the
    case's 40 rad/s], by default at 2 per rev of the top speed; the branches drawn are
    exactly those the JSON has at or below it somewhere (the 38 branches of three modes
    per direction reach 25 per rev), the others counted in the legend's title; the text
    is that of the run without a plot but for the line naming the file."""
    args = ("--case", str(HINGELESS), "--rpm", "340:420:3")
    plot = tmp_path / "coleman.png"
    text, figure = _drawn(monkeypatch, *args, "--plot", str(plot), *extra)
    frequency_axes = figure.axes[0]
    assert frequency_axes.get_ylim() == pytest.approx((-0.02 * top_hz, top_hz), rel=1e-12)
    data = json.loads(_run(*args, "--json").stdout)
    expected = _below(data["roots"], top_hz)
    everything = {root["name"] for roots in data["roots"] for root in roots}
    legend = frequency_axes.get_legend()
    labels = {t.get_text() for t in legend.get_texts()} - {"1P"}
    assert labels == expected and 5 < len(expected) < len(everything) == 38
    assert legend.get_title().get_text() == (
        f"{len(everything) - len(expected)} branches above {top_hz:.3g} Hz not drawn")
    plain = _run(*args).stdout
    assert text == plain + f"wrote {plot}\n"


def test_no_two_branches_share_colour_and_line():
    """Every branch of the hingeless rotor drawn (38 names, more than the palette's 20
    colours): no two names with the same colour and line style."""
    from matplotlib.figure import Figure

    from hingeless.analyses.rotor_sweep import rotor_sweep
    from hingeless.model.rotor import load_rotor_case
    from hingeless.plots.rotor import plot_coleman

    sweep = rotor_sweep(load_rotor_case(HINGELESS), [380.0, 400.0])
    axes = Figure().subplots()
    drawn = plot_coleman(sweep, axes)
    styles = {line.get_label(): (tuple(line.get_color()) if not isinstance(
        line.get_color(), str) else line.get_color(), line.get_linestyle())
        for line in axes.get_lines() if not line.get_label().startswith("_")
        and line.get_label() != "1P"}
    assert len(styles) == len(drawn["names"]) == 38 and drawn["left_out"] == []
    assert len(set(styles.values())) == 38


def test_a_growing_branch_above_max_frequency_is_drawn_all_the_same():
    """The articulated example's regressing lag grows from about 187 to 271 rpm at 2.2 to
    3.4 Hz: with the frequency axis ending at 2 Hz it is drawn all the same (a figure
    must not hide the instability it shades), while the hub modes and the advancing lag,
    above 2 Hz at every speed and damped, are left out and counted."""
    from matplotlib.figure import Figure

    from hingeless.analyses.rotor_sweep import rotor_sweep
    from hingeless.model.rotor import load_rotor_case
    from hingeless.plots.rotor import plot_coleman

    sweep = rotor_sweep(load_rotor_case(EXAMPLE), [180.0, 220.0, 260.0, 300.0])
    assert [band.name for band in sweep.bands] == ["regressing lag"]
    top_axes, bottom_axes = Figure().subplots(2, 1)
    drawn = plot_coleman(sweep, top_axes, bottom_axes, max_frequency=2.0 / (300.0 / 60.0))
    assert drawn["names"] == ["collective/differential lag", "regressing lag"]
    assert drawn["left_out"] == ["advancing lag", "hub x", "hub y"]
    assert top_axes.get_legend().get_title().get_text() == "3 branches above 2 Hz not drawn"
    growing = [line for line in bottom_axes.get_lines() if line.get_label() == "regressing lag"]
    assert len(growing) == 1 and max(growing[0].get_ydata()) > 0


@pytest.mark.parametrize("extra, message", [
    (("--max-frequency", "0"), "--max-frequency must be a finite number > 0, got 0"),
    (("--max-frequency", "-2"), "--max-frequency must be a finite number > 0, got -2"),
    (("--max-frequency", "nan"), "--max-frequency must be a finite number > 0, got nan"),
    (("--max-frequency", "2"), "--max-frequency is the top of the Coleman diagram's "
                               "frequency axis: give --plot (without --grid)"),
    (("--max-frequency", "2", "--plot", "m.png", "--grid", "support_damping=0,100"),
     "--max-frequency is the top of the Coleman diagram's frequency axis"),
])
def test_max_frequency_is_checked_as_campbell_checks_it(extra, message):
    result = _run("--case", str(EXAMPLE), "--rpm", "200:300:3", *extra)
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.startswith(f"hingeless: error: {message}")
    assert result.stderr.count("\n") == 1
    if "nan" in extra or "0" in extra:  # campbell's own message, word for word
        same = runner.invoke(app, ["campbell", *extra])
        assert same.stderr == result.stderr
