"""The nomenclature table of docs/theory.md §1 names what exists: every ``Class.field`` of
its field column is an attribute of that class (a bare ``field`` after one belongs to the
same class), and every key of a Blade or Options field is that field's name (but the
section table, whose columns are the keys)."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

import hingeless
from hingeless.model.sections import Sections

ROOT = Path(__file__).resolve().parents[1]
CLASSES = {"Blade": hingeless.Blade, "Options": hingeless.Options, "Root": hingeless.Root,
           "Equilibrium": hingeless.Equilibrium, "CriticalPitch": hingeless.CriticalPitch,
           "Campbell": hingeless.Campbell, "Response": hingeless.Response,
           "Sections": Sections}


def _rows() -> list[list[str]]:
    text = (ROOT / "docs" / "theory.md").read_text(encoding="utf-8")
    table = text.split("**Nomenclature.**", 1)[1].split("\n\n", 2)[1]
    rows = [[cell.strip() for cell in line.strip("|").split("|")]
            for line in table.splitlines()[2:]]
    assert len(rows) > 20 and all(len(row) == 4 for row in rows)
    return rows


def _attributes(cls) -> set[str]:
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    return fields | set(dir(cls))


def _fields(row) -> list[tuple[str, str]]:
    """The (class, attribute) pairs of a row's field column."""
    pairs, current = [], None
    for name in re.findall(r"`([^`]+)`", row[1]):
        if "." in name:
            current, name = name.split(".", 1)
        if current is not None:
            pairs.append((current, name))
    return pairs


@pytest.mark.parametrize("row", _rows(), ids=lambda row: row[0])
def test_each_field_exists(row):
    for cls, attribute in _fields(row):
        assert cls in CLASSES, f"unknown class {cls} in {row[1]}"
        assert attribute in _attributes(CLASSES[cls]), f"{cls} has no {attribute}"
        if cls in ("Blade", "Options") and attribute != "sections":  # a table, not a key
            assert f"`{attribute}`" in row[2], f"the key of {cls}.{attribute} is its name"
