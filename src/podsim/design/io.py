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
from pydantic import BaseModel, ValidationError

from podsim.design.intent import Intent
from podsim.design.schema import Design
from podsim.errors import DesignError, Problem

_TAGS = {"plenum", "thin-film", "map"}
_KINDS: dict[str, type[BaseModel]] = {"design": Design, "intent": Intent}


def preset_names() -> list[str]:
    """Names of the built-in presets."""
    folder = resources.files("podsim.design") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _preset_text(name: str) -> str:
    return (resources.files("podsim.design") / "presets" / f"{name}.toml").read_text("utf-8")


def _path(loc: tuple[Any, ...]) -> str:
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in _TAGS and ((i == 2 and loc[0] == "pads") or (i > 0 and loc[i - 1] == "pad")):
            continue  # pydantic adds the discriminator value after the union's own key
        elif isinstance(part, str) and part.startswith("function-"):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out


def _rule(err: Any) -> str:
    kind = err["type"]
    if kind == "missing":
        return "required value is missing"
    if kind == "extra_forbidden":
        return "unknown key"
    msg = str(err["msg"])
    return msg.removeprefix("Value error, ")


def problems_from_validation(exc: ValidationError) -> list[Problem]:
    return [
        Problem(_path(tuple(e["loc"])), _MISSING if e["type"] == "missing" else e.get("input"),
                _rule(e))
        for e in exc.errors(include_url=False)
    ]


class _Missing:
    def __repr__(self) -> str:
        return "<missing>"


_MISSING = _Missing()


def from_dict(data: Any, source: str | None = None) -> Design | Intent:
    """Validate a plain mapping (as read from TOML) into a design or an intent.

    Raises
    ------
    DesignError
        Naming every broken rule with its field path and value; nothing else escapes.
    """
    from podsim.design.checks import check

    if not isinstance(data, dict):
        raise DesignError(Problem("", data, "a design file must be a table of keys"), source)
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in _KINDS:
        raise DesignError(Problem("kind", kind, "must be 'design' or 'intent'"), source)
    try:
        obj = _KINDS[kind].model_validate(data)
    except ValidationError as exc:
        raise DesignError(problems_from_validation(exc), source) from None
    except (ValueError, TypeError, RecursionError) as exc:  # defensive: odd input types
        raise DesignError(Problem("", "<input>", f"unreadable design: {exc}"), source) from None
    assert isinstance(obj, Design | Intent)
    problems = check(obj)
    if problems:
        raise DesignError(problems, source)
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


def to_dict(obj: Design | Intent) -> dict[str, Any]:
    """Plain SI mapping, ``None`` entries dropped (TOML has no null)."""
    return _drop_none(obj.model_dump(mode="python"))


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value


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


def replace_fields(obj: Design | Intent, changes: dict[str, object]) -> Design | Intent:
    """Apply dotted-path changes (``{"body.cg.x": 0.5, "cushions[3].gap": "1 mm"}``)."""
    data = to_dict(obj)
    for path, value in changes.items():
        try:
            _set_path(data, path, value)
        except (KeyError, IndexError, TypeError, ValueError):
            kind = "design" if isinstance(obj, Design) else "intent"
            raise DesignError(Problem(path, value, f"is not a field of the {kind}"),
                              obj.name) from None
    return from_dict(data, f"{obj.name} (modified)")


def _set_path(data: Any, path: str, value: object) -> None:
    parts: list[str | int] = []
    for token in path.replace("]", "").split("."):
        head, *indices = token.split("[")
        if head:
            parts.append(head)
        parts.extend(int(i) for i in indices)
    node = data
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value  # a new key is judged by validation (unknown keys are errors)
