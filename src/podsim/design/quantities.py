"""Annotated float types for design files: SI number or unit string in, SI float out."""

from __future__ import annotations

from typing import Annotated, Any

from annotated_types import Ge, Gt, Le, Lt
from pydantic import BeforeValidator

from podsim.core.units import parse_quantity


def _kind(kind: str) -> BeforeValidator:
    def parse(value: Any) -> float:
        return parse_quantity(value, kind)

    return BeforeValidator(parse)


def _number(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"expected a plain number, got {type(value).__name__}")
    return float(value)


Number = Annotated[float, BeforeValidator(_number)]
Fraction = Annotated[float, BeforeValidator(_number), Ge(0.0), Le(1.0)]
Coefficient = Annotated[float, BeforeValidator(_number), Gt(0.0), Le(1.0)]
NonNegNumber = Annotated[float, BeforeValidator(_number), Ge(0.0)]

Length = Annotated[float, _kind("length")]
PosLength = Annotated[float, _kind("length"), Gt(0.0)]
NonNegLength = Annotated[float, _kind("length"), Ge(0.0)]
PosArea = Annotated[float, _kind("area"), Gt(0.0)]
PosMass = Annotated[float, _kind("mass"), Gt(0.0)]
PosPressure = Annotated[float, _kind("pressure"), Gt(0.0)]
PosTemperature = Annotated[float, _kind("temperature"), Gt(0.0)]
Speed = Annotated[float, _kind("speed"), Ge(0.0)]
PosStiffness = Annotated[float, _kind("stiffness"), Gt(0.0)]
NonNegStiffness = Annotated[float, _kind("stiffness"), Ge(0.0)]
Damping = Annotated[float, _kind("damping")]
NonNegDamping = Annotated[float, _kind("damping"), Ge(0.0)]
PosInertia = Annotated[float, _kind("inertia"), Gt(0.0)]
PosFluxDensity = Annotated[float, _kind("flux_density"), Gt(0.0), Lt(3.0)]
PosResistance = Annotated[float, _kind("resistance"), Gt(0.0)]
PosInductance = Annotated[float, _kind("inductance"), Gt(0.0)]
NonNegInductance = Annotated[float, _kind("inductance"), Ge(0.0)]
PosResistivity = Annotated[float, _kind("resistivity"), Gt(0.0)]
PosDensity = Annotated[float, _kind("density"), Gt(0.0)]
PosMassFlow = Annotated[float, _kind("mass_flow"), Gt(0.0)]
