"""Load, validate, save and hash designs and intents (TOML at the edge, SI objects inside)."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import BaseModel

from podsim.core.errors import DesignError, Problem
from podsim.design.intent import Intent
from podsim.design.schema import Design
from podsim.design.tree import to_dict
from podsim.design.validation import validate_model


def preset_names() -> list[str]:
    """Names of the built-in presets."""
    folder = resources.files("podsim.design") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _preset_text(name: str) -> str:
    return (resources.files("podsim.design") / "presets" / f"{name}.toml").read_text("utf-8")


_KINDS: dict[str, type[BaseModel]] = {"design": Design, "intent": Intent}


def from_dict(data: Any, source: str | None = None) -> Design | Intent:
    """Validate a plain mapping (as read from TOML) into a design or an intent.

    Raises
    ------
    DesignError
        Naming every broken rule with its field path and value; nothing else escapes.
    """
    if not isinstance(data, dict):
        raise DesignError(Problem("", data, "a design file must be a table of keys"), source)
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in _KINDS:
        raise DesignError(Problem("kind", kind, "must be 'design' or 'intent'"), source)
    obj = validate_model(_KINDS[kind], data, source)
    assert isinstance(obj, Design | Intent)
    return obj


def loads(text: str, source: str | None = None) -> Design | Intent:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        problem = Problem("", source or "<text>", f"not valid TOML: {exc}")
        raise DesignError(problem, source) from None
    return from_dict(data, source)


def load(name_or_path: str | os.PathLike[str]) -> Design | Intent:
    """Load a built-in preset by name or a TOML file by path."""
    s = os.fspath(name_or_path)
    if s in preset_names():
        return loads(_preset_text(s), f"preset '{s}'")
    path = Path(s)
    if not path.is_file():
        known = ", ".join(preset_names())
        raise DesignError(
            Problem("design", s, f"is neither a readable file nor a preset ({known})")
        )
    try:
        text = path.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise DesignError(Problem("design", s, f"cannot be read: {exc}")) from None
    return loads(text, str(path))


def dumps(obj: Design | Intent) -> str:
    header = (
        f"# podsim {obj.kind} '{obj.name}'. All numbers are SI (m, kg, s, Pa, N, T, ohm, H);\n"
        "# unit strings such as \"0.8 mm\" are accepted on input.\n"
    )
    return header + tomli_w.dumps(to_dict(obj))


def save(obj: Design | Intent, path: str | os.PathLike[str]) -> None:
    """Write atomically: a failed write leaves no partial file behind."""
    target = Path(path)
    text = dumps(obj)
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, suffix=".tmp")
    except OSError as exc:
        raise DesignError(Problem("output", str(target), f"cannot be written: {exc}")) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise DesignError(Problem("output", str(target), f"cannot be written: {exc}")) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def design_hash(obj: Design | Intent) -> str:
    """SHA-256 of the canonical SI content (independent of file formatting and units)."""
    canon = json.dumps(to_dict(obj), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(canon.encode()).hexdigest()
