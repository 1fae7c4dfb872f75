"""Turn design specs into force-law objects (the only place that knows both layers)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from podsim.core.errors import ArgumentError, Problem
from podsim.design.schema import (
    HalbachArraySpec,
    MapGeometry,
    PlenumGeometry,
    ThinFilmGeometry,
    Track,
    Tube,
)
from podsim.forces.cushion import PlenumCushion, ThinFilmPad
from podsim.forces.cushion_map import CushionMap
from podsim.forces.gas import Ambient
from podsim.forces.inductrack import Circuit, HalbachArray, LadderTrack

PadModel = PlenumCushion | ThinFilmPad | CushionMap


def ambient(tube: Tube) -> Ambient:
    return Ambient(pressure=tube.pressure, temperature=tube.temperature)


def _kwargs(spec: Any, law: type) -> dict[str, Any]:
    """The spec's values for the force law's own fields (same names in both layers)."""
    names = {f.name for f in dataclasses.fields(law)}
    return {k: v for k, v in spec.model_dump().items() if k in names}


def pad_model(pad: PlenumGeometry | ThinFilmGeometry | MapGeometry, tube: Tube) -> PadModel:
    """The force law of a pad spec (supply pressure is an argument of its evaluation)."""
    if isinstance(pad, PlenumGeometry):
        return PlenumCushion(**_kwargs(pad, PlenumCushion))
    if isinstance(pad, ThinFilmGeometry):
        return ThinFilmPad(**_kwargs(pad, ThinFilmPad))
    if pad.table is not None:
        # A shipped CFD map, refitted at the pad's degree; valid only at its own tube pressure.
        from podsim.forces.tables import shipped_table

        shipped = shipped_table(pad.table)
        if not math.isclose(shipped["ambient_pressure"], tube.pressure, rel_tol=1e-9):
            raise ValueError(
                f"table {pad.table!r} was computed at a tube pressure of "
                f"{shipped['ambient_pressure']:g} Pa, the design's tube is at {tube.pressure:g} Pa"
            )
        return CushionMap.from_dict({**shipped, "degree": pad.degree})
    assert pad.points is not None  # the schema requires points or table
    table = np.asarray(pad.points, dtype=float)
    return CushionMap.fit(
        table[:, 0], table[:, 1], table[:, 2], ambient_pressure=tube.pressure, degree=pad.degree
    )


def pad_problem(name: str, pad: PlenumGeometry | ThinFilmGeometry | MapGeometry,
                exc: Exception) -> Problem:
    """The rule a pad breaks when its force law cannot be built (``exc`` says why)."""
    why = "; ".join(map(str, exc.problems)) if isinstance(exc, ArgumentError) else str(exc)
    if isinstance(pad, MapGeometry):
        if pad.table is not None:
            return Problem(f"pads.{name}.table", pad.table, why)
        return Problem(f"pads.{name}.points", "<table>", why)
    return Problem(f"pads.{name}", getattr(pad, "type", "<pad>"), why)


def halbach(spec: HalbachArraySpec) -> HalbachArray:
    return HalbachArray(**_kwargs(spec, HalbachArray))


def circuit(track: Track, spec: HalbachArraySpec) -> Circuit:
    """The ladder circuit seen by an array: from geometry, or R and L as given."""
    if track.resistance is not None and track.inductance is not None:
        return Circuit(resistance=track.resistance, inductance=track.inductance, pitch=track.pitch)
    assert track.conductor_area is not None and track.resistivity is not None
    return LadderTrack(**_kwargs(track, LadderTrack)).circuit(halbach(spec))

