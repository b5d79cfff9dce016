"""The package's public names: ``hingeless.__all__`` is exactly the table README.md "The
package's names" lists, each name is importable, and each function and class has a numpydoc
docstring (a summary line; a function's Parameters and Returns, a class's Parameters or
Attributes)."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

import hingeless

ROOT = Path(__file__).resolve().parents[1]

#: Names whose docstrings are not yet numpydoc: the case-level functions of
#: hingeless.analyses.analysis (issue 19: their module is being redesigned). A name that
#: becomes numpydoc fails the test until it leaves this set.
DOCSTRINGS_OWED: set = set()


def _documented() -> list[str]:
    """The names of the README table "The package's names" (first column, in backquotes)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("### The package's names", 1)[1].split("\n#", 1)[0]
    names = []
    for line in section.splitlines():
        if line.startswith("| `"):
            names += re.findall(r"`([^`]+)`", line.split("|")[1])
    return names


def test_all_is_exactly_the_documented_list():
    documented = _documented()
    assert len(documented) == len(set(documented)), "a name is listed twice in the README"
    assert len(hingeless.__all__) == len(set(hingeless.__all__))
    assert sorted(hingeless.__all__) == sorted(documented)


@pytest.mark.parametrize("name", hingeless.__all__)
def test_each_name_is_importable(name):
    namespace: dict = {}
    exec(f"from hingeless import {name}", namespace)
    assert namespace[name] is getattr(hingeless, name)


def _numpydoc_problems(name: str, obj) -> list[str]:
    doc = inspect.getdoc(obj) or ""
    lines = doc.splitlines()
    if not lines or not lines[0].strip():
        return ["no summary line"]
    sections = set(re.findall(r"^(\w[\w ]*)\n-{3,}$", doc, re.M))
    if inspect.isclass(obj):
        if issubclass(obj, (BaseException, Warning)):
            return []  # an exception says what it means in its summary
        if not sections & {"Parameters", "Attributes"}:
            return ["a class without a Parameters or Attributes section"]
        return []
    problems = []
    parameters = [p for p in inspect.signature(obj).parameters.values()
                  if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    if parameters and "Parameters" not in sections:
        problems.append("no Parameters section")
    if "Returns" not in sections:
        problems.append("no Returns section")
    return problems


CALLABLES = [name for name in hingeless.__all__ if callable(getattr(hingeless, name))]


@pytest.mark.parametrize("name", CALLABLES)
def test_each_name_has_a_numpydoc_docstring(name):
    problems = _numpydoc_problems(name, getattr(hingeless, name))
    if name in DOCSTRINGS_OWED:
        assert problems, f"{name}'s docstring is numpydoc now: remove it from DOCSTRINGS_OWED"
        pytest.xfail(f"owed: {', '.join(problems)}")
    assert not problems, f"hingeless.{name}: {', '.join(problems)}"


def test_the_non_callables_are_what_the_table_says():
    assert isinstance(hingeless.BUILTIN_CASES, dict) and "seed-eq15" in hingeless.BUILTIN_CASES
    assert re.fullmatch(r"\d+\.\d+\.\d+", hingeless.__version__)
    from hingeless._version import __version__

    assert hingeless.__version__ is __version__
