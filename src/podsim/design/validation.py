"""Turn a plain mapping into a validated design or intent, every broken rule a :class:`Problem`.

Single-field rules come from the pydantic schemas; cross-field rules from
:mod:`podsim.design.checks`. Whether the pod can levitate is not a file rule: it needs the force
laws and is judged by :mod:`podsim.assembly.feasibility`.
"""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from podsim.core.errors import DesignError, Problem
from podsim.design.checks import check

M = TypeVar("M", bound=BaseModel)

_TAGS = {"plenum", "thin-film", "map"}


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


def validate_model(cls: type[M], data: Any, source: str | None = None) -> M:
    """``cls`` validated from ``data``, then checked across fields.

    Raises
    ------
    DesignError
        Naming every broken rule with its field path and value; nothing else escapes.
    """
    try:
        obj = cls.model_validate(data)
    except ValidationError as exc:
        raise DesignError(problems_from_validation(exc), source) from None
    except (ValueError, TypeError, RecursionError) as exc:  # defensive: odd input types
        raise DesignError(Problem("", "<input>", f"unreadable design: {exc}"), source) from None
    problems = check(obj)  # type: ignore[arg-type]  # a Design or an Intent
    if problems:
        raise DesignError(problems, source)
    return obj
