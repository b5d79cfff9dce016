"""Plain JSON values, written once for every JSON the package writes (the command line's
``--json``, the report's ``numbers.json``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["plain_json"]


def plain_json(value: Any) -> Any:
    """``value`` with numpy scalars as Python numbers and non-finite floats as None (JSON
    null), dict keys as strings, tuples as lists; other values unchanged."""
    if isinstance(value, dict):
        return {str(k): plain_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain_json(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        return number if math.isfinite(number) else None
    return value
