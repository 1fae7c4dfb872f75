"""Shipped cushion lift tables: CFD results that a design can name (``type = "map"``,
``table = NAME``).

The JSON files in ``forces/data/`` are written by :mod:`podsim.cfd.studies.liftmap` (each
records the command that regenerates it) and read here; reading one needs no CFD code.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

from podsim.core import checks
from podsim.forces.cushion_map import CushionMap

#: Name a design uses -> file in ``podsim/forces/data``.
SHIPPED = {"cfd-circle": "circle_map.json", "cfd-circle-60": "circle60_map.json",
           "cfd-circle-50": "circle50_map.json", "cfd-film": "film_map.json"}


def data_file(name: str) -> Any:
    """The resource path of shipped table ``name`` (where the CFD study writes it)."""
    return resources.files("podsim.forces").joinpath("data", SHIPPED[name])


def shipped_document(name: str = "cfd-circle") -> dict[str, Any]:
    """The shipped JSON document ``name`` (a key of :data:`SHIPPED`).

    Raises
    ------
    ArgumentError
        For a name that is not shipped.
    """
    checks.one_of("shipped map", name, sorted(SHIPPED))
    doc: dict[str, Any] = json.loads(data_file(name).read_text())
    return doc


def shipped_table(name: str = "cfd-circle") -> dict[str, Any]:
    """The converged points of a shipped map as a :meth:`CushionMap.to_dict` table
    (``kind``, ``ambient_pressure``, ``degree`` as shipped, ``p_supply``, ``gap``, ``lift``,
    ``mass_flow``)."""
    doc = shipped_document(name)
    checks.require(bool(doc.get("fit")), "shipped map", name,
                   "has no fit (too few converged points)")
    table: dict[str, Any] = doc["fit"]["table"]
    return table


def shipped_map(name: str = "cfd-circle", degree: int | None = None) -> CushionMap:
    """The fitted model of a shipped map (refitted from its table, deterministic)."""
    table = shipped_table(name)
    return CushionMap.from_dict({**table, "degree": degree or table["degree"]})
