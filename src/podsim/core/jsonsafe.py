"""JSON-safe copies of results: one place for how podsim writes numbers to JSON."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """A copy with plain Python types: arrays become lists, numpy scalars Python numbers,
    non-finite floats None (JSON has no NaN or infinity), and an object with a ``to_dict()``
    method (a typed result) its dict."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    to_dict = getattr(value, "to_dict", None)
    if callable(to_dict) and not isinstance(value, type):
        return plain(to_dict())
    return value


def dumps(value: Any, indent: int = 2) -> str:
    return json.dumps(plain(value), indent=indent) + "\n"


def write_atomic(path: Path, value: Any, indent: int = 1) -> Path:
    """Write ``value`` as JSON with :func:`podsim.core.files.write_file` (atomic; missing
    folders above ``path`` are created).

    Raises
    ------
    ArgumentError
        When the file cannot be written.
    """
    from podsim.core.files import write_file

    return write_file(path, dumps(value, indent), parents=True)
