"""Turn design specs into force-law objects (the only place that knows both layers)."""

from __future__ import annotations

import numpy as np

from podsim.design.schema import (
    Design,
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


def pad_model(pad: PlenumGeometry | ThinFilmGeometry | MapGeometry, tube: Tube) -> PadModel:
    """The force law of a pad spec (supply pressure is an argument of its evaluation)."""
    if isinstance(pad, PlenumGeometry):
        return PlenumCushion(
            body_radius=pad.body_radius,
            plate_radius=pad.plate_radius,
            lateral_gap=pad.lateral_gap,
            inlet_diameter=pad.inlet_diameter,
            inlet_discharge=pad.inlet_discharge,
            lateral_discharge=pad.lateral_discharge,
            edge_discharge=pad.edge_discharge,
            body_depth=pad.body_depth,
            cavity_depth=pad.cavity_depth,
        )
    if isinstance(pad, ThinFilmGeometry):
        return ThinFilmPad(
            radius=pad.radius,
            recess_radius=pad.recess_radius,
            restrictor=pad.restrictor,
            restrictor_diameter=pad.restrictor_diameter,
            restrictor_length=pad.restrictor_length,
            discharge=pad.discharge,
            slip=pad.slip,
        )
    table = np.asarray(pad.points, dtype=float)
    return CushionMap.fit(
        table[:, 0], table[:, 1], table[:, 2], ambient_pressure=tube.pressure, degree=pad.degree
    )


def halbach(spec: HalbachArraySpec) -> HalbachArray:
    return HalbachArray(
        remanence=spec.remanence,
        thickness=spec.thickness,
        segments=spec.segments,
        wavelength=spec.wavelength,
        width=spec.width,
    )


def circuit(track: Track, spec: HalbachArraySpec) -> Circuit:
    """The ladder circuit seen by an array: from geometry, or R and L as given."""
    if track.resistance is not None and track.inductance is not None:
        return Circuit(resistance=track.resistance, inductance=track.inductance, pitch=track.pitch)
    assert track.conductor_area is not None and track.resistivity is not None
    ladder = LadderTrack(
        pitch=track.pitch,
        conductor_area=track.conductor_area,
        resistivity=track.resistivity,
        added_inductance=track.added_inductance,
        inductance_convention=track.inductance_convention,
    )
    return ladder.circuit(halbach(spec))


def pad_damping_override(design: Design, pad_name: str) -> float | None:
    return design.pads[pad_name].damping
