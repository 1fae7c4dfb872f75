"""Plain-mapping views of designs and dotted field paths (``body.cg.x``, ``cushions[3].gap``).

No podsim imports: the schemas, the checks and the file layer all use these.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel


def to_dict(obj: BaseModel) -> dict[str, Any]:
    """Plain SI mapping of a design or intent, ``None`` entries dropped (TOML has no null)."""
    out: dict[str, Any] = drop_none(obj.model_dump(mode="python"))
    return out


def drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [drop_none(v) for v in value]
    return value


def parse_path(path: str) -> list[str | int]:
    """``"cushions[3].gap"`` -> ``["cushions", 3, "gap"]``."""
    parts: list[str | int] = []
    for token in path.replace("]", "").split("."):
        head, *indices = token.split("[")
        if head:
            parts.append(head)
        parts.extend(int(i) for i in indices if i.lstrip("-").isdigit())
    return parts


def has_path(data: Any, path: str) -> bool:
    """Whether the dotted ``path`` names an existing entry of ``data``."""
    node = data
    for part in parse_path(path):
        if isinstance(part, int):
            if not isinstance(node, list) or not 0 <= part < len(node):
                return False
        elif not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def set_path(data: Any, path: str, value: object) -> None:
    """Set the entry ``path`` of ``data`` in place.

    Raises
    ------
    KeyError, IndexError, TypeError
        When a parent on the path does not exist.
    """
    parts = parse_path(path)
    if not parts:
        raise KeyError(path)
    node = data
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value  # a new key is judged by validation (unknown keys are errors)
