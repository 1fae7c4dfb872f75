"""Load, validate, save and hash designs and intents (TOML at the edge, SI objects inside)."""

from __future__ import annotations

import hashlib
import json
import os
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import BaseModel

from podsim.core.errors import DesignError, Problem
from podsim.core.files import write_file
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


#: Deepest nesting of tables and arrays a design file may have. The schema needs 4 levels
#: (``[[pads.main.table]]`` rows, say); 32 leaves room and keeps every later step (the
#: validation and its error messages) far from Python's recursion limit.
MAX_DEPTH = 32


def _depth_problem(data: Any, source: str | None) -> Problem | None:
    """The first value nested deeper than :data:`MAX_DEPTH`, found without recursion."""
    stack: list[tuple[Any, str, int]] = [(data, "", 0)]
    while stack:
        node, path, depth = stack.pop()
        if depth > MAX_DEPTH:
            shown = path if len(path) <= 60 else path[:57] + "..."
            return Problem(shown, source or "<text>", f"is nested more than {MAX_DEPTH} levels "
                           "deep; a design file has only a few levels of tables and arrays")
        if isinstance(node, dict):
            stack.extend((v, f"{path}.{k}" if path else str(k), depth + 1)
                         for k, v in node.items())
        elif isinstance(node, list):
            stack.extend((v, f"{path}[{i}]", depth + 1) for i, v in enumerate(node))
    return None


def loads(text: str, source: str | None = None) -> Design | Intent:
    """Validate TOML text into a design or an intent.

    Parameters
    ----------
    text : str
        The file's content.
    source : str, optional
        Where it came from, for the error message.

    Returns
    -------
    Design or Intent

    Raises
    ------
    DesignError
        For text that is not TOML, is nested deeper than :data:`MAX_DEPTH`, or breaks a rule
        of the schema.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        problem = Problem("", source or "<text>", f"not valid TOML: {exc}")
        raise DesignError(problem, source) from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        problem = Problem("", source or "<text>", "not a usable design file: arrays or inline "
                          f"tables nested too deeply (a design has at most {MAX_DEPTH} levels)")
        raise DesignError(problem, source) from None
    deep = _depth_problem(data, source)
    if deep is not None:
        raise DesignError(deep, source)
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
    """The TOML text of a design or intent (SI numbers, a comment header); :func:`loads` reads
    it back to an equal object with the same :func:`design_hash`."""
    header = (
        f"# podsim {obj.kind} '{obj.name}'. All numbers are SI (m, kg, s, Pa, N, T, ohm, H);\n"
        "# unit strings such as \"0.8 mm\" are accepted on input.\n"
    )
    return header + tomli_w.dumps(to_dict(obj))


def save(obj: Design | Intent, path: str | os.PathLike[str], option: str = "path") -> Path:
    """Write the TOML of ``obj`` to ``path`` atomically (:func:`podsim.core.files.write_file`):
    a failed write leaves no partial file behind. The file's permissions follow the umask.

    Parameters
    ----------
    obj : Design or Intent
    path : str or path
        The file; its folder must exist.
    option : str
        The argument's name in the error.

    Returns
    -------
    Path

        The file written.

    Raises
    ------
    ArgumentError
        When the file cannot be written.

    Examples
    --------
    >>> import podsim
    >>> path = podsim.save(podsim.size("industrial-pod"), "pod.toml")
    >>> podsim.load(path).kind
    'design'
    """
    return write_file(path, dumps(obj), option)


def design_hash(obj: Design | Intent) -> str:
    """SHA-256 of the canonical SI content (independent of file formatting and units)."""
    canon = json.dumps(to_dict(obj), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(canon.encode()).hexdigest()
