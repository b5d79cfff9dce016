"""The documentation runs: every command and snippet shown in README.md, docs/*.md and
docs/design/*.md is executed, and the output it shows is what the code prints.

What is checked (the conventions are those of tests/docs_harness.py's docstring):

* every ``$ hingeless ...`` command of a session block is run in-process (typer's CliRunner
  on ``hingeless.interfaces.cli.app``), in a temporary folder that mirrors a checkout's root
  (``examples/`` copied, ``tests/`` linked, the document's named ``# NAME.toml`` blocks
  written), and its output (stdout and stderr) must reproduce the lines shown: text equal
  modulo whitespace, numbers equal to the printed number rounded to the digits shown, ``...``
  for omitted lines; the exit status must be 0, or 2 when the output shown is an error;
* every ``hingeless ...`` line of a block without output is run the same way (status 0, no
  traceback), unless it is listed in ``NOT_RUN`` below with the reason, in which case its
  options are still parsed by the command line's parser (click), so that a renamed or
  removed option fails;
* every ``python`` block is run as a script in a fresh namespace in such a folder (any
  exception fails), and an expression ending in ``# -> TEXT`` must show TEXT;
* every ``toml`` block is valid TOML, and a case file (one with case keys) is read by
  ``load_case`` unless ``NOT_RUN`` says why not;
* every JSON form a document shows (README's JSON table and paragraphs, campbell.md's block;
  ``JSON_FORMS``) has, at every level, the keys the command prints in the runs listed: no
  key printed and not shown, no key shown that no run prints;
* every ``hingeless ...`` code span of the prose is a command the parser accepts;
* the numbers of ``PROSE_CLAIMS`` (measured results quoted in the text) are recomputed;
* every relative Markdown link (and image) points to an existing file, and its ``#anchor``
  to a heading of that file; every path written as ``docs/...``, ``tests/...``,
  ``examples/...``, ``src/...``, ``benchmarks/...``, ``scripts/...`` exists.

Nothing is skipped silently: ``NOT_RUN`` holds every command and block that is not run, each
with its reason, and a test checks that each entry still names something in the documents.
``KNOWN_STALE`` lists the blocks known not to reproduce on the current code, with the owner of
the fix; they are strict xfails, so a block that starts to reproduce fails until its entry is
removed.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import tomllib
from pathlib import Path

import pytest

from docs_harness import (
    LINK,
    PATH_MENTION,
    ROOT,
    Block,
    anchors,
    blocks,
    documents,
    line_matches,
    ObjectForm,
    form_problems,
    inline_commands,
    mismatch,
    number_matches,
    parse_form,
    prose,
    slug,
    unseen_keys,
)

os.environ.setdefault("MPLBACKEND", "Agg")

# A usage synopsis is not run; its command names and --options must exist.
SYNOPSIS = "a synopsis, not a command (its commands and options are checked to exist)"

# (document, the command's or block's first words) -> why it is not run. A command listed
# here is still parsed; a python or other block listed here is not run at all.
NOT_RUN = {
    ("README.md", "make demo"): "a Makefile target (sets up .venv); its commands are the "
    "seed's verification case, run by tests/test_cli.py and tests/test_golden.py",
    ("README.md", "make test"): "a Makefile target: the whole test suite",
    ("README.md", "hingeless frequencies|equilibrium|"): SYNOPSIS,
    ("README.md", "hingeless simulate [--case"): SYNOPSIS,
    ("README.md", "hingeless report [--output"): SYNOPSIS,
    ("docs/campbell.md", "hingeless campbell [--case"): SYNOPSIS,
    ("docs/real-blades.md", "hingeless convert bmodes path/to/"): "the deck is inside "
    "pybmodes' package folder; the python block after it converts the same deck",
    ("docs/real-blades.md", "name = \"NREL 5-MW blade, no precone\""): "names the deck "
    "inside pybmodes' package folder; tests/test_bmodes.py loads this case beside a copy",
    ("README.md", "dask "): "starts a dask cluster",
    ("docs/sweeps.md", "dask "): "starts a dask cluster",
    ("README.md", "hingeless sweep --critical --grid lambda_lag=0.02:0.2:100"):
        "needs a dask scheduler at tcp://HOST:8786 (10,000 points)",
    ("docs/sweeps.md", "hingeless sweep --critical --grid lambda_lag=0.02:0.2:100"):
        "needs a dask scheduler at tcp://HOST:8786 (10,000 points)",
    ("docs/speed-history.md", "hingeless sweep --critical --case seed-eq15 --grid"):
        "the 100 x 100 map: 3 minutes on two cores",
    ("docs/response.md", "hingeless report --output report"): "the full report: ~50 s",
    ("docs/ground-resonance.md", "hingeless rotor --case examples/ground-resonance-isotropic"
     ".toml --rpm 150:300:16 --grid support_damping=0:40000:21"):
        "the figure's 441 points (~10 s); the 3 x 3 map above and tests/test_rotor_map.py "
        "run the same path, --plot included",
    ("docs/response.md", "hingeless report --quick"):
        "~10 s; tests/test_report.py runs the same command (report --quick --output DIR)",
    ("README.md", "# tapered.toml"): "a fragment naming a tapered.csv that is not shown",
    ("README.md", "hingeless: warning: lambda_flap"): "the warnings of a case file that is not "
    "shown (the SI example with EI and GJ in N·mm²); test_plausibility_warnings_as_shown "
    "recomputes these lines",
    ("docs/campbell.md", "speed,rpm,name,label"): "a CSV header; test_campbell_csv_header_"
    "as_shown compares it with what Campbell.to_csv writes",
}

# The JSON forms the documents show (docs_harness's shorthand) and the runs whose --json output
# they describe: (document, where the text starts, where it ends (None: a block's end),
# the runs, the top-level keys shown elsewhere ("also"), the keys the text shows as extra
# top-level keys outside the main {...} ("record.key": inside that record), whether the
# text shows only some top-level keys ("partial"), the record it describes ("select")).
# Keys printed but not shown fail, and keys shown that no run prints.
FEW = ["--set", "modes=2"]
MODEL_ALSO = frozenset({"model"})
JSON_FORMS = {
    "README frequencies": dict(
        doc="README.md", start="| `frequencies` | `{", end="| `stability` | `{",
        runs=[["frequencies", *FEW, "--json"]], also=MODEL_ALSO, extra={"outside_validity"}),
    "README stability": dict(
        doc="README.md", start="| `stability` | `{", end="| `equilibrium` | `{",
        runs=[["stability", *FEW, "--theta", "0.1", "--json"]], also=MODEL_ALSO,
        extra={"outside_validity"}),
    "README equilibrium": dict(
        doc="README.md", start="| `equilibrium` | `{", end="| `flutter` | `{",
        runs=[["equilibrium", *FEW, "--theta", "0.1", "--json"]], also=MODEL_ALSO),
    "README flutter": dict(
        doc="README.md", start="| `flutter` | `{", end="Every JSON object also has",
        runs=[["flutter", *FEW, "--json"],                       # no crossing: "range"
              ["flutter", *FEW, "--set", "precone=0.05", "--set", "lambda_lag=0.05",
               "--json"],                                        # unstable at the start
              ["flutter", *FEW, "--set", "precone=0.05", "--set", "lambda_lag=0.05",
               "--band", "2:100", "--json"]],                    # the root excluded
        also=MODEL_ALSO, extra={"range", "unstable_at_start"}),
    "README model record": dict(
        doc="README.md", start="Every JSON object also has `", end="and so on)",
        runs=[["frequencies", *FEW, "--set", "damping_lag=0.01", "--json"]],
        extra=("model", "model.structural_damping"), partial=True),
    "README sections record": dict(
        doc="README.md", start="A blade with a section table adds `", end="and the text",
        runs=[["frequencies", "--case", str(ROOT / "examples" / "hingeless-soft-inplane.toml"),
               *FEW, "--json"]],
        select="model", extra=("sections",), partial=True),
    "README campbell": dict(
        doc="README.md", start='`--json` gives `{"speed"', end="From Python:",
        runs=[["campbell", "--speed", "0:1.2:4", "--json"]], partial=True),
    "README simulate": dict(
        doc="README.md", start='`--json` prints `{"time"', end="A response that grows",
        runs=[["simulate", *FEW, "--theta", "0.1", "--duration", "0.1", "--json"],
              ["simulate", *FEW, "--theta", "0.1", "--duration", "0.1", "--set",
               "inflow_dynamics=dynamic", "--json"]],
        also=MODEL_ALSO, extra={"induced_inflow", "inflow_dynamics"}),
    "ground-resonance.md rotor map": dict(
        doc="docs/ground-resonance.md", start='`--json` prints `{"kind"', end="one record per",
        runs=[["rotor", "--case", str(ROOT / "examples" / "ground-resonance-isotropic.toml"),
               "--rpm", "200:250:2", "--grid", "support_damping=10000,30000", "--json"]]),
    "campbell.md block": dict(
        doc="docs/campbell.md", start='{"speed": [...]', end=None,
        runs=[["campbell", "--speed", "0:1.2:4", "--json"]]),
}

# Block id prefix (document:first words) -> the owner of the fix, for blocks known not to
# reproduce on the current code. Strict xfail.
KNOWN_STALE: dict[tuple[str, str], str] = {}


def _not_run(doc: str, text: str) -> str | None:
    for (where, prefix), reason in NOT_RUN.items():
        if where == doc and text.strip().startswith(prefix):
            return reason
    return None


def _stale(doc: str, text: str) -> str | None:
    for (where, prefix), owner in KNOWN_STALE.items():
        if where == doc and text.strip().startswith(prefix):
            return owner
    return None


COMMAND_WORDS = ("hingeless", "make", "dask", "#", "$")
ALL_BLOCKS = [block for doc in documents() for block in blocks(doc)]


def _params():
    out = []
    for block in ALL_BLOCKS:
        marks = []
        owner = _stale(block.doc, block.first)
        if owner:
            marks.append(pytest.mark.xfail(strict=True, reason=owner))
        out.append(pytest.param(block, id=f"{block.id} {block.first[:50]}", marks=marks))
    return out


# ------------------------------------------------------------------------------ running


@pytest.fixture
def checkout(tmp_path, monkeypatch):
    """A temporary folder laid out as a checkout's root, the current directory."""
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    (tmp_path / "tests").symlink_to(ROOT / "tests", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _write_named_files(block: Block, folder: Path) -> None:
    for other in blocks(block.doc):
        name = other.named_file()
        if other.kind == "toml" and name:
            (folder / name).write_text(other.source, encoding="utf-8")


def _parse_only(words: list[str]) -> None:
    """Parse a command's options with the command line's parser, without running it."""
    import click
    import typer

    from hingeless.interfaces.cli import app

    group = typer.main.get_command(app)
    name = words[1]
    command = group.commands.get(name)
    assert command is not None, f"unknown command {name!r}"
    try:
        command.make_context(name, list(words[2:])).close()
    except click.UsageError as error:
        raise AssertionError(f"the command line refuses it: {error.format_message()}")


def _check_synopsis(text: str) -> None:
    """Every command named (a|b|c) exists, and every --option is one of theirs."""
    import re

    import typer

    from hingeless.interfaces.cli import app

    group = typer.main.get_command(app)
    names = text.split()[1].split("|")
    options = set()
    for name in names:
        assert name in group.commands, f"unknown command {name!r}"
        for param in group.commands[name].params:
            options.update(param.opts + param.secondary_opts)
    for option in re.findall(r"(?<![\w-])--[a-z][\w-]*", text):
        assert option in options, f"{'|'.join(names)} has no option {option}"


def _run_command(block: Block, command) -> None:
    from typer.testing import CliRunner

    from hingeless.interfaces.cli import app

    where = f"{block.doc}:{command.line}: {command.text}"
    words, target = command.argv()
    reason = _not_run(block.doc, command.text)
    if words[0] != "hingeless" or reason:
        assert reason, f"{where}: not a hingeless command, and not in NOT_RUN with a reason"
        if reason == SYNOPSIS:
            _check_synopsis(command.text)
        elif words[0] == "hingeless":
            _parse_only(words)
        return
    result = CliRunner().invoke(app, words[1:])
    output = result.output
    assert "Traceback" not in output, f"{where}\n{output}"
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"{where}: {result.exception!r}") from result.exception
    shows_error = command.shown is not None and any(
        line.startswith("hingeless: error:") for line in command.shown)
    assert result.exit_code == (2 if shows_error else 0), f"{where}\n{output}"
    if target is not None:
        Path(target).write_text(result.stdout, encoding="utf-8")
        output = result.stderr
    if command.shown is not None:
        problem = mismatch(command.shown, output)
        assert problem is None, f"{where}\n{problem}"


def _run_python(block: Block) -> None:
    import matplotlib.pyplot as plt

    tree = ast.parse(block.source, filename=block.doc)
    ast.increment_lineno(tree, block.line)
    lines = block.lines
    namespace: dict = {"__name__": "__docs__"}
    try:
        for node in tree.body:
            text = lines[node.end_lineno - block.line - 1]
            expected = text.split("# -> ", 1)[1].strip() if "# -> " in text else None
            if expected is not None and isinstance(node, ast.Expr):
                code = compile(ast.Expression(node.value), block.doc, "eval")
                value = eval(code, namespace)  # noqa: S307 - the documentation's own code
                assert line_matches(expected, str(value)), (
                    f"{block.doc}:{node.lineno}: shows {expected}, the value is {value}")
            else:
                assert expected is None, f"{block.doc}:{node.lineno}: '# -> ' after a statement"
                exec(compile(ast.Module([node], []), block.doc, "exec"), namespace)  # noqa: S102
    finally:
        plt.close("all")


def _json_form_block(block: Block) -> str | None:
    for name, entry in JSON_FORMS.items():
        if entry["end"] is None and entry["doc"] == block.doc \
                and block.first.startswith(entry["start"]):
            return name
    return None


def _form_text(entry) -> str:
    if entry["end"] is None:
        block = next(b for b in ALL_BLOCKS if b.doc == entry["doc"]
                     and b.first.startswith(entry["start"]))
        return " ".join(block.lines)
    text = " ".join(line for _, line in prose(entry["doc"]))
    start = text.find(entry["start"])
    assert start >= 0, f"{entry['doc']}: no text {entry['start']!r}: update JSON_FORMS"
    end = text.find(entry["end"], start + len(entry["start"]))
    assert end >= 0, f"{entry['doc']}: no text {entry['end']!r}: update JSON_FORMS"
    return text[start:end]


def _shown_form(entry) -> ObjectForm:
    """The main {...} of the text, with the extra top-level keys it shows elsewhere."""
    import re

    text = _form_text(entry)
    if entry["end"] is None:
        return parse_form(text)
    spans = re.findall(r"`([^`]*)`", text)
    main = next((parse_form(span) for span in spans if span.lstrip().startswith("{")), None)
    form = main if isinstance(main, ObjectForm) else ObjectForm({})
    for extra in entry.get("extra", ()):  # "key" at the top, "record.key" inside record
        *where, name = extra.split(".")
        target = form
        for part in where:
            target = target.keys[part]
        for span in spans:
            match = re.match(r'\s*"(\w+)"\s*(:?)', span)
            if match and match.group(1) == name:
                if match.group(2):
                    target.keys.update(parse_form("{" + span + "}").keys)
                else:
                    target.keys.setdefault(name, None)
    return form


def _check_toml(block: Block, folder: Path) -> None:
    from hingeless.model.parameters import load_case

    data = tomllib.loads(block.source)
    if _not_run(block.doc, block.first):
        return
    path = folder / (block.named_file() or f"block-{block.line}.toml")
    path.write_text(block.source, encoding="utf-8")
    assert data, f"{block.id}: an empty TOML block"
    load_case(path)


@pytest.mark.parametrize("block", _params())
def test_block_reproduces(block: Block, checkout):
    kind = block.kind
    if kind in ("python", "other") or (kind == "toml" and not block.named_file()):
        reason = _not_run(block.doc, block.first)
    else:
        reason = None
    form = _json_form_block(block)
    if form:
        pytest.skip(f"a JSON form: checked by test_json_form[{form}]")
    if kind == "other" or reason:
        assert reason, f"{block.id}: a block of language {block.language!r} that is neither " \
            "run nor listed in NOT_RUN"
        pytest.skip(reason)
    _write_named_files(block, checkout)
    if kind == "python":
        _run_python(block)
    elif kind == "toml":
        _check_toml(block, checkout)
    elif kind == "commands" and _not_run(block.doc, block.first) == SYNOPSIS:
        synopses: list[str] = []
        for line in block.lines:  # a line starting "hingeless " starts the next synopsis
            if line.startswith("hingeless ") or not synopses:
                synopses.append(line)
            else:
                synopses[-1] += " " + line.rstrip("\\")
        for synopsis in synopses:
            _check_synopsis(synopsis.replace("\\", " "))
    elif kind == "commands" and block.first.split()[0] not in COMMAND_WORDS:
        reason = _not_run(block.doc, block.first)
        assert reason, f"{block.id}: a block that shows no command, and not in NOT_RUN"
        pytest.skip(reason)
    else:
        commands = block.commands()
        assert commands, f"{block.id}: a block without a command"
        for command in commands:
            _run_command(block, command)


def _inline_params():
    return [pytest.param(str(doc), number, text, id=f"{doc}:{number} {text[:50]}")
            for doc in documents() for number, text in inline_commands(doc)]


@pytest.mark.parametrize(("doc", "number", "text"), _inline_params())
def test_inline_command_parses(doc, number, text):
    """A command quoted in the prose (`hingeless campbell --theta 0.2 ...`) is one the
    command line accepts (parsed, not run)."""
    import typer

    from hingeless.interfaces.cli import app

    words = text.split()
    assert words[1] in typer.main.get_command(app).commands, f"{doc}:{number}: {text}"
    if len(words) > 2:
        try:
            _parse_only(words)
        except AssertionError as error:
            raise AssertionError(f"{doc}:{number}: {text}: {error}") from None


def test_every_option_is_documented():
    """Every option of every command is named in README.md or docs/ (as --name)."""
    import re

    import typer

    from hingeless.interfaces.cli import app

    text = "\n".join((ROOT / doc).read_text(encoding="utf-8") for doc in documents())
    missing = []
    for name, command in typer.main.get_command(app).commands.items():
        for param in command.params:
            for option in param.opts + param.secondary_opts:
                if option.startswith("--") and option != "--help" and not re.search(
                        re.escape(option) + r"(?![\w-])", text):
                    missing.append(f"{name} {option}")
    assert not missing, f"options the documents never name: {missing}"


def test_every_not_run_entry_names_something_shown():
    texts = {(b.doc, c.text) for b in ALL_BLOCKS if b.kind in ("session", "commands")
             for c in b.commands()}
    texts |= {(b.doc, b.first) for b in ALL_BLOCKS}
    for entries in (NOT_RUN, KNOWN_STALE):
        for doc, prefix in entries:
            assert any(d == doc and t.startswith(prefix) for d, t in texts), (doc, prefix)


# ------------------------------------------------------------------------------ prose


def test_response_integrator_table_counts():
    """docs/response.md's default-Radau row: its steps and residual passes are what the run
    takes, to 1 % (an adaptive step control accepts or rejects a step on an error estimate
    whose last bits the arithmetic decides, so a count is not reproducible to the unit
    everywhere; the times are measured by benchmarks/response.py, never here)."""
    import re

    from hingeless.analyses.response import simulate

    row = next(line for _, line in prose("docs/response.md")
               if line.startswith("| Radau (default) | exact, at the current state |"))
    shown_steps, shown_passes = (int(v) for v in re.findall(r"\| (\d+) ", row)[:2])
    run = simulate("seed-eq15", 0.2, {"tip_lag": 1e-3}, duration=10, coupling=0.0)
    assert run.steps == pytest.approx(shown_steps, rel=0.01)
    assert run.evaluations == pytest.approx(shown_passes, rel=0.01)


def _torsion_in_air() -> str:
    import hingeless

    root = next(r for r in hingeless.frequencies("seed-eq15", 0.0) if r.name == "torsion 1")
    return (f"first torsion mode ({root.vacuum_frequency:.3f}/rev in vacuo) is `{root.name}` "
            f"at {root.frequency:.3f}/rev in air with {100 * root.fractions['flap']:.0f} % of "
            "its kinetic energy in flap")


def _validity_edge() -> str:
    import hingeless

    tip = hingeless.equilibrium_at("seed-eq15", 0.6).tip_flap
    return f"leaves the range near θ = 0.6 rad (tip w = {tip:.3f} R)"


def _crossing_fine_grid() -> str:
    import numpy as np

    import hingeless

    fine = hingeless.campbell("seed-eq15", speeds=list(np.linspace(0.6, 1.2, 13)))
    speed = next(c["speed"] for c in fine.crossings()
                 if c["name"] == "flap 2" and c["per_rev"] == 4)
    return f"on 13 speeds from 0.6 to 1.2 (h = 0.05) at {speed:.4f}."


def _nrel_mode_convergence() -> str:
    from hingeless.analyses.analysis import resolve_case
    from hingeless.model.parameters import apply_settings, load_case

    case = load_case(ROOT / "examples" / "nrel5mw" / "nrel5mw-blade.toml")
    record = resolve_case(apply_settings(case, ["rpm=0"])).mode_convergence.to_dict()
    shown = json.dumps(record).replace(f"{record['estimated_error']!r}",
                                       f"{record['estimated_error']:.6f}...")
    return f'"mode_convergence": {shown}'


def _hub_air_damping() -> str:
    from hingeless.analyses.ground_resonance import multiblade_matrices
    from hingeless.model.rotor import load_rotor_case

    rotor = load_rotor_case(ROOT / "examples" / "ground-resonance-hingeless.toml")
    on = multiblade_matrices(rotor, 380.0)[1][:2, :2]
    off = multiblade_matrices(rotor.replace(blade_hub_air=False), 380.0)[1][:2, :2]
    added = on - off
    return (f"at 380 rpm the air adds {added[0, 0]:.1f} N s/m to the gear's "
            f"{rotor.support.damping_x:.0f} N s/m in x and y (and a skew "
            f"{abs(added[0, 1]):.2f} N s/m")


# Numbers measured by running the code that a document states in its text rather than as a
# block's output: (document, the text as it stands, how to compute it). The text must still
# be in the document (else update the claim), and the computed text must match it. Times
# are not claims: they are measured by benchmarks/, never by a test.
PROSE_CLAIMS = [
    pytest.param(
        "README.md", "first torsion mode (2.557/rev in vacuo) is `torsion 1` at 2.451/rev in "
        "air with 94 % of its kinetic energy in flap", _torsion_in_air,
        id="README mode names: torsion 1 in air"),
    pytest.param(
        "README.md", "leaves the range near θ = 0.6 rad (tip w = 0.205 R)", _validity_edge,
        id="README range of validity: tip w at 0.6 rad"),
    pytest.param(
        "docs/campbell.md", "on 13 speeds from 0.6 to 1.2 (h = 0.05) at 0.7318.",
        _crossing_fine_grid, id="campbell.md crossing flap 2 / 4P on the finer grid"),
    pytest.param(
        "docs/real-blades.md", '"mode_convergence": {"modes": 16, "estimated_error": '
        '0.000028..., "tolerance": 0.0001, "converged": true, "modes_tried": [6, 8, 12, 16], '
        '"basis": "blade"}', _nrel_mode_convergence, id="real-blades.md the NREL mode convergence"),
    pytest.param(
        "docs/ground-resonance.md", "at 380 rpm the air adds 5.6 N s/m to the gear's 1100 N "
        "s/m in x and y (and a skew 0.89 N s/m", _hub_air_damping,
        id="ground-resonance.md the air's damping of the hub"),
]


@pytest.mark.parametrize(("doc", "text", "compute"), PROSE_CLAIMS)
def test_prose_claim(doc, text, compute):
    whole = " ".join(" ".join(line for _, line in prose(doc)).split())
    assert text in whole, f"{doc}: the text {text!r} is no longer there: update PROSE_CLAIMS"
    actual = compute()
    assert line_matches(text, actual), f"{doc}: shows {text}, the code gives {actual}"


# ------------------------------------------------------------------------------ links


def _relative_targets():
    for doc in documents():
        for number, line in prose(doc):
            for match in LINK.finditer(line):
                target = match.group(1)
                if "://" in target or target.startswith("mailto:"):
                    continue
                yield pytest.param(str(doc), number, target, id=f"{doc}:{number} {target}")


@pytest.mark.parametrize(("doc", "number", "target"), list(_relative_targets()))
def test_relative_link_exists(doc, number, target):
    path_part, _, anchor = target.partition("#")
    base = ROOT / doc
    path = (base.parent / path_part).resolve() if path_part else base
    assert path.exists(), f"{doc}:{number}: {target}: no file {path_part}"
    if anchor and path.suffix == ".md":
        assert anchor in anchors(path), f"{doc}:{number}: {target}: no heading #{anchor}"


def test_paths_mentioned_exist():
    missing = []
    for doc in documents():
        for number, line in prose(doc):
            for match in PATH_MENTION.finditer(line):
                mention = match.group(1).rstrip(".")
                if not (ROOT / mention).exists():
                    missing.append(f"{doc}:{number}: {mention}")
    assert not missing, "\n".join(missing)


# ------------------------------------------------------------------------------ the harness


@pytest.mark.parametrize(("shown", "actual", "expected"), [
    ("0.00456", "0.00456", True),
    ("0.0046", "0.00456", True),      # shown to fewer digits: the printed number rounded
    ("0.0045", "0.00456", False),
    ("0.00456", "0.0046", False),     # the document may not show digits not printed
    ("0.00457", "0.00456", False),
    ("76.66", "76.6552", True),
    ("76.65", "76.6552", False),
    ("+0.000133", "+0.000133", True),
    ("-0.000133", "+0.000133", False),
    ("1.3e-4", "1.33e-4", True),
    ("1.3e-4", "1.36e-4", False),
    ("4229", "523", False),
])
def test_number_rule(shown, actual, expected):
    assert number_matches(shown, actual) is expected


@pytest.mark.parametrize(("shown", "actual", "expected"), [
    ("theta_crit = 0.00456 rad (0.26 deg)", "theta_crit  =  0.004561 rad (0.26 deg)", True),
    ("theta_crit = 0.00456 rad (0.26 deg)", "theta_crit = 0.00456 rad (0.27 deg)", False),
    ("unstable mode: flap 1", "unstable mode: lag 1", False),
    ("case seed-eq15: N=6", "case seed-eq16: N=6", False),
    ("Λ1=0.0105", "Λ2=0.0105", False),
    ("a 1 b", "a 1 b 2", False),
])
def test_line_rule(shown, actual, expected):
    assert line_matches(shown, actual) is expected


def test_omitted_lines():
    out = "head\nline 1\nline 2\n\nstopped at psi = 76.6552 rad\n"
    assert mismatch(["...", "stopped at psi = 76.66 rad"], out) is None
    assert mismatch(["head", "...", "stopped at psi = 76.66 rad"], out) is None
    assert mismatch(["head", "..."], out) is None
    assert mismatch(["line 1", "..."], out) is not None          # not the first line
    assert mismatch(["head", "line 2", "..."], out) is not None   # not consecutive
    assert mismatch(["...", "stopped at psi = 0.589 rad"], out) is not None
    assert mismatch(["head", "line 1"], out) is not None          # lines left over
    assert mismatch(["head", "line 1", "line 2", "stopped at psi = 76.66 rad"], out) is None
    assert mismatch([], out) is not None


def test_blocks_and_commands_are_read():
    block = Block("README.md", 10, "", (
        "$ hingeless flutter --set precone=0.1 \\",
        "    --json > out.json",
        "...",
        "$ hingeless frequencies",
        "case x",
    ))
    assert block.kind == "session"
    first, second = block.commands()
    assert first.text == "hingeless flutter --set precone=0.1 --json > out.json"
    assert first.line == 11 and first.shown == ("...",)
    assert first.argv() == (["hingeless", "flutter", "--set", "precone=0.1", "--json"],
                            "out.json")
    assert second.line == 14 and second.shown == ("case x",)
    plain = Block("README.md", 1, "", ("hingeless campbell --plot c.png   # in vacuo",))
    assert plain.kind == "commands"
    assert plain.commands()[0].argv() == (["hingeless", "campbell", "--plot", "c.png"], None)
    assert Block("d.md", 1, "toml", ("# soft-inplane.toml", "a = 1")).named_file() \
        == "soft-inplane.toml"


def test_every_document_is_read():
    kinds = {block.kind for block in ALL_BLOCKS}
    assert {"session", "commands", "python", "toml"} <= kinds
    assert {str(doc) for doc in documents()} >= {"README.md", "docs/campbell.md",
                                                 "docs/design/inflow-dynamics.md"}


def test_heading_anchors():
    seen: dict[str, int] = {}
    assert slug("Time response and the seed-study report", seen) \
        == "time-response-and-the-seed-study-report"
    assert slug("6. The seed's study: `hingeless report`", seen) \
        == "6-the-seeds-study-hingeless-report"
    assert slug("Blade (`hingeless.model.parameters.Blade`)", seen) \
        == "blade-hingelessmodelparametersblade"
    assert [slug("Python", seen), slug("Python", seen)] == ["python", "python-1"]
    assert "command-line" in anchors(ROOT / "README.md")
    assert "no-such-heading" not in anchors(ROOT / "README.md")


def test_json_form_rule():
    form = parse_form('{"theta": θ or null, "roots": [[{"real", "name"}, ...], ...], '
                      '"filters": {"band": [low, high] or null}, "model": {...}}')
    assert set(form.keys) == {"theta", "roots", "filters", "model"}
    assert set(form.keys["roots"].element.element.keys) == {"real", "name"}
    printed = {"theta": None, "roots": [[{"real": 1, "name": "a"}]],
               "filters": {"band": [1, 2]}, "model": {"case": "x"}}
    seen: dict = {}
    assert form_problems(form, printed, "", seen) == []
    assert unseen_keys(form, seen) == []
    renamed = {**printed, "roots": [[{"real": 1, "branch": "a"}]]}
    seen = {}
    assert form_problems(form, renamed, "", seen) == [
        "roots[][]: printed but not shown: ['branch']"]
    assert unseen_keys(form, seen) == ["roots[][]: shown but not printed: ['name']"]
    seen = {}
    form_problems(form, {**printed, "roots": []}, "", seen)
    assert unseen_keys(form, seen) == ["roots[][]: no run prints it (add a run that does)"]


@pytest.mark.parametrize("name", list(JSON_FORMS))
def test_json_form(name):
    """The JSON form a document shows has the keys the command prints, at every level."""
    import json

    from typer.testing import CliRunner

    from hingeless.interfaces.cli import app

    entry = JSON_FORMS[name]
    form = _shown_form(entry)
    assert isinstance(form, ObjectForm) and form.keys, f"{name}: no JSON form found"
    seen: dict = {}
    problems = []
    for args in entry["runs"]:
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 0, f"{args}: {result.output}"
        data = json.loads(result.stdout)
        if entry.get("select"):
            data = data[entry["select"]]
        if entry.get("partial"):
            data = {key: value for key, value in data.items() if key in form.keys}
        problems += form_problems(form, data, "", seen, also=entry.get("also", frozenset()))
    problems += unseen_keys(form, seen)
    assert not problems, f"{entry['doc']} ({name}):\n" + "\n".join(dict.fromkeys(problems))


def _block_starting(doc: str, prefix: str) -> Block:
    found = [b for b in blocks(doc) if b.first.startswith(prefix)]
    assert len(found) == 1, f"{doc}: {len(found)} blocks start with {prefix!r}"
    return found[0]


def test_plausibility_warnings_as_shown(tmp_path):
    """README's warning lines are those of examples/seed-eq15-si.toml with every stiffness
    of its table × 1e6 (N·mm² given as N·m²)."""
    import re

    from hingeless.model.parameters import load_case
    from hingeless.analyses.plausibility import plausibility_warnings

    block = _block_starting("README.md", "hingeless: warning: lambda_flap")
    source = ROOT / "examples" / "seed-eq15-si.toml"
    text = source.read_text(encoding="utf-8")
    for column in ("flap_stiffness", "lag_stiffness", "torsion_stiffness"):
        text, count = re.subn(rf"^({column}\s*=\s*)\[([^\]]*)\]",
                              lambda m: m.group(1) + "[" + ", ".join(
                                  repr(float(v) * 1e6) for v in m.group(2).split(",")
                                  if v.strip()) + "]",
                              text, flags=re.M)
        assert count == 1, column
    case_file = tmp_path / "mm.toml"
    case_file.write_text(text, encoding="utf-8")
    printed = [f"hingeless: warning: {w}" for w in plausibility_warnings(load_case(case_file))]
    shown = [line for line in block.lines if line.strip()]
    assert len(printed) == len(shown)
    for got, want in zip(printed, shown):
        assert line_matches(want, got), (want, got)


def test_campbell_csv_header_as_shown(tmp_path):
    """docs/campbell.md's CSV header is the header Campbell.to_csv writes for an SI case."""
    import hingeless

    block = _block_starting("docs/campbell.md", "speed,rpm,name,label")
    c = hingeless.campbell(str(ROOT / "examples" / "seed-eq15-si.toml"), speeds=[0.5, 1.0])
    c.to_csv(tmp_path / "c.csv")
    header = (tmp_path / "c.csv").read_text(encoding="utf-8").splitlines()[0]
    assert header == block.first
