"""Where a result comes from: podsim's version and the source revision it ran from.

Every result that podsim writes carries these (with the design's hash and the settings), so a
number can be traced to the code that computed it.
"""

from __future__ import annotations

import subprocess
import tomllib
from functools import cache
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version
from pathlib import Path

_SOURCE = Path(__file__).resolve().parents[1]  # src/podsim


@cache
def podsim_version() -> str:
    """The installed version, or the source tree's ``pyproject.toml`` version when podsim
    runs uninstalled, or ``"0.0.0+unknown"``."""
    try:
        return _dist_version("podsim")
    except PackageNotFoundError:
        try:
            text = (_SOURCE.parents[1] / "pyproject.toml").read_text("utf-8")
            return str(tomllib.loads(text)["project"]["version"])
        except (OSError, KeyError, ValueError):
            return "0.0.0+unknown"


def git_revision(short: bool = False, mark_dirty: bool = False) -> str:
    """The commit of the source checkout podsim runs from (``"unknown"`` outside one).

    Parameters
    ----------
    short : bool
        The abbreviated hash instead of the full one.
    mark_dirty : bool
        Append ``-dirty`` when podsim's own sources have uncommitted changes.

    Returns
    -------
    str
        For example ``"908cd93-dirty"``.
    """
    cmd = ["git", "-C", str(_SOURCE), "rev-parse", *(["--short"] if short else []), "HEAD"]
    try:
        rev = subprocess.run(cmd, capture_output=True, text=True, timeout=10, check=True).stdout
        dirty = ""
        if mark_dirty:
            dirty = subprocess.run(["git", "-C", str(_SOURCE), "status", "--porcelain", "--",
                                    "."], capture_output=True, text=True, timeout=10,
                                   check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (rev.strip() or "unknown") + ("-dirty" if dirty.strip() else "")
