"""Every name docs/validation.md §3a ("Which check guards which term") cites exists: a
test file (``test_structure`` or ``test_structure.py``), a test in it
(``test_structure::test_x``, or ``::test_y`` for another test of the file named last), a
file (``tests/reference_air.py``), a function of the package (``hingeless.x.y``) or a
Blade/Options field (``coupling_model``). A renamed or removed test would otherwise leave
the table guarding a term with nothing."""

from __future__ import annotations

import ast
import dataclasses
import importlib
import re
from pathlib import Path

import pytest

from hingeless.model.parameters import Blade, Options

ROOT = Path(__file__).resolve().parents[1]
HEADING = "## 3a. Which check guards which term"


def _section() -> str:
    text = (ROOT / "docs" / "validation.md").read_text(encoding="utf-8")
    assert HEADING in text, f"docs/validation.md has no heading {HEADING!r}"
    return text.split(HEADING, 1)[1].split("\n## ", 1)[0]


def _citations() -> list[str]:
    """The cited names in the order they appear, ``::test_y`` completed with its file."""
    names, current = [], None
    for token in re.findall(r"`([^`]+)`", _section()):
        if token.startswith("::"):
            assert current is not None, f"{token!r} follows no test file"
            token = current + token
        elif token.startswith("test_"):
            current = token.split("::")[0].removesuffix(".py")
        names.append(token)
    return names


def _test_functions(module: str) -> set[str]:
    tree = ast.parse((ROOT / "tests" / f"{module}.py").read_text(encoding="utf-8"))
    return {node.name for node in ast.walk(tree)
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}


FIELDS = ({f.name for f in dataclasses.fields(Blade)}
          | {f.name for f in dataclasses.fields(Options)})


def _missing(name: str) -> str | None:
    """Why ``name`` does not exist, or None if it does."""
    if name.startswith("test_"):
        module, _, test = name.partition("::")
        module = module.removesuffix(".py")
        if not (ROOT / "tests" / f"{module}.py").is_file():
            return f"no file tests/{module}.py"
        if test and test not in _test_functions(module):
            return f"no test {test} in tests/{module}.py"
        return None
    if "/" in name:
        return None if (ROOT / name).exists() else f"no file {name}"
    if name.startswith("hingeless."):
        module, _, attribute = name.rpartition(".")
        try:
            return None if hasattr(importlib.import_module(module), attribute) else (
                f"{module} has no {attribute}")
        except ImportError:
            return f"no module {module}"
    if name in FIELDS:
        return None
    return "not a test, a file, a function of hingeless or a Blade/Options field"


def test_the_section_cites_names():
    assert len(_citations()) > 50


@pytest.mark.parametrize("name", sorted(set(_citations())))
def test_every_cited_name_exists(name):
    assert _missing(name) is None, f"docs/validation.md §3a cites {name!r}: {_missing(name)}"
