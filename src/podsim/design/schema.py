"""The explicit design: every dimension of one pod (MODEL.md §2).

Frame of every position in a design file (the *design frame*): x forward, y left, z up
(ISO 8855), origin at the centre of the body outline in top view, on the plane of the cushion
faces (z = 0). Analyses move the origin to the computed centre of gravity themselves.

All values are SI floats once loaded; in a file each may be an SI number or a unit string.
Cross-field rules (references, outline, overlaps, levitation) live in :mod:`podsim.design.checks`.
"""

from __future__ import annotations

from typing import Annotated, Literal, TypeVar

from annotated_types import Ge, Gt, Le
from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictInt, model_validator

from podsim.core.errors import DesignError, Problem
from podsim.design.quantities import (
    Coefficient,
    Fraction,
    Length,
    NonNegDamping,
    NonNegInductance,
    NonNegLength,
    NonNegNumber,
    NonNegStiffness,
    Number,
    PosArea,
    PosDensity,
    PosFluxDensity,
    PosInductance,
    PosInertia,
    PosLength,
    PosMass,
    PosPressure,
    PosResistance,
    PosResistivity,
    PosStiffness,
    PosTemperature,
    Speed,
)
from podsim.design.tree import set_path, to_dict
from podsim.design.validation import validate_model

Name = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.\-]+$")]


class Strict(BaseModel):
    """Frozen, no unknown keys, no NaN/inf."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Vec3(Strict):
    x: Length
    y: Length
    z: Length


class Envelope(Strict):
    """Body outline: a box ``length`` x ``width`` x ``height`` centred on the design origin."""

    length: PosLength
    width: PosLength
    height: PosLength


class Inertia(Strict):
    """Principal moments of inertia about the CG [kg m^2] (products of inertia neglected)."""

    xx: PosInertia
    yy: PosInertia
    zz: PosInertia


class Body(Strict):
    """The rigid body without the magnet modules."""

    mass: PosMass
    cg: Vec3
    envelope: Envelope
    #: About the body's own CG; absent -> uniform solid box of the envelope (documented choice).
    inertia: Inertia | None = None


class Tube(Strict):
    diameter: PosLength
    pressure: PosPressure
    temperature: PosTemperature


class Operating(Strict):
    speed: Speed


class PadMount(Strict):
    """A pad on a secondary suspension: the pad (mass) hangs from the body on a vertical
    spring-damper, and the cushion acts between the pad and the guideway.

    Without a mount the pad is rigid with the body (the paper's cushion). ``mass`` is the part
    of the pod's mass that moves with the pad [kg]; ``stiffness`` [N/m] and ``damping``
    [N s/m] are those of the mount, per pad.
    """

    mass: PosMass
    stiffness: PosStiffness
    damping: NonNegDamping


class PlenumGeometry(Strict):
    """The paper's cushion: inlet channel -> body -> lateral slot -> cavity -> edge leak."""

    type: Literal["plenum"]
    body_radius: PosLength
    plate_radius: PosLength
    lateral_gap: PosLength
    inlet_diameter: PosLength
    inlet_discharge: Coefficient
    lateral_discharge: Coefficient
    edge_discharge: Coefficient
    body_depth: PosLength
    cavity_depth: NonNegLength
    #: Overrides the model's damping estimate [N s/m] when given.
    damping: NonNegDamping | None = None
    #: Secondary suspension of each pad; None: the pad is rigid with the body.
    mount: PadMount | None = None

    @model_validator(mode="after")
    def _plate_inside_body(self) -> PlenumGeometry:
        if self.plate_radius > self.body_radius:
            raise ValueError(
                f"plate_radius ({self.plate_radius} m) must not exceed body_radius "
                f"({self.body_radius} m)"
            )
        return self

    @property
    def footprint_radius(self) -> float:
        return self.body_radius


class ThinFilmGeometry(Strict):
    """Aerostatic thin-film pad: restrictor -> recess -> radial film (Hyperloop Alpha skis)."""

    type: Literal["thin-film"]
    radius: PosLength
    recess_radius: PosLength
    restrictor: Literal["orifice", "inherent", "capillary", "none"]
    restrictor_diameter: NonNegLength
    restrictor_length: NonNegLength
    discharge: Coefficient
    slip: StrictBool
    damping: NonNegDamping | None = None
    mount: PadMount | None = None

    @model_validator(mode="after")
    def _consistent(self) -> ThinFilmGeometry:
        if self.recess_radius >= self.radius:
            raise ValueError(
                f"recess_radius ({self.recess_radius} m) must be smaller than radius "
                f"({self.radius} m)"
            )
        if self.restrictor != "none" and self.restrictor_diameter <= 0:
            raise ValueError(
                f"restrictor_diameter must be > 0 m for a {self.restrictor} restrictor"
            )
        if self.restrictor == "capillary" and self.restrictor_length <= 0:
            raise ValueError("restrictor_length must be > 0 m for a capillary restrictor")
        return self

    @property
    def footprint_radius(self) -> float:
        return self.radius


class MapGeometry(Strict):
    """A fitted lift map F(p_s, h) from tabulated points (MODEL.md §3b).

    The table is either given inline (``points``) or named (``table``): a map shipped with
    podsim from its own OpenFOAM runs (``"cfd-circle"``: the paper's circular plenum cushion
    with its 120 mm inlet, ``"cfd-circle-60"`` and ``"cfd-circle-50"``: the same cushion
    with a 60 mm and a 50 mm inlet (the latter the reference pod's),
    ``"cfd-film"``: the centrally fed thin film; :mod:`podsim.cfd.studies.liftmap`), fitted at
    ``degree`` and valid at the tube pressure it was computed for.
    """

    type: Literal["map"]
    radius: PosLength
    #: Rows of [supply pressure Pa (absolute), gap m, lift N].
    points: (
        list[Annotated[list[float], Field(min_length=3, max_length=3)]] | None
    ) = Field(default=None, min_length=6)
    table: Literal["cfd-circle", "cfd-circle-60", "cfd-circle-50", "cfd-film"] | None = None
    degree: Annotated[StrictInt, Ge(1), Le(4)]
    #: A map carries no volume information, so its damping must be stated [N s/m].
    damping: NonNegDamping
    mount: PadMount | None = None

    @model_validator(mode="after")
    def _one_table(self) -> MapGeometry:
        if (self.points is None) == (self.table is None):
            raise ValueError("give exactly one of points (inline rows) or table (a shipped map)")
        return self

    @property
    def footprint_radius(self) -> float:
        return self.radius


# A pad *spec* is what a design file says about a pad type (geometry and supply pressure); the
# force law built from it is :class:`podsim.forces.plenum.PlenumCushion`,
# :class:`podsim.forces.thinfilm.ThinFilmPad` or :class:`podsim.forces.cushion_map.CushionMap`
# (:func:`podsim.assembly.build.pad_model`).
class PlenumPadSpec(PlenumGeometry):
    """A plenum pad of a design: its geometry and supply pressure [Pa absolute]."""

    supply_pressure: PosPressure


class ThinFilmPadSpec(ThinFilmGeometry):
    """A thin-film pad of a design: its geometry and supply pressure [Pa absolute]."""

    supply_pressure: PosPressure


class MapPadSpec(MapGeometry):
    """A lift-map pad of a design: its map and supply pressure [Pa absolute]."""

    supply_pressure: PosPressure


PadGeometry = Annotated[
    PlenumGeometry | ThinFilmGeometry | MapGeometry, Field(discriminator="type")
]
PadSpec = Annotated[PlenumPadSpec | ThinFilmPadSpec | MapPadSpec, Field(discriminator="type")]


class Cushion(Strict):
    """One cushion: which pad type, where (design frame), reference gap at zero displacement."""

    name: Name
    pad: Name
    x: Length
    y: Length
    gap: PosLength


class Track(Strict):
    """Inductrack ladder: geometry (R, L computed) or the circuit's R and L given directly."""

    pitch: PosLength
    conductor_area: PosArea | None = None
    resistivity: PosResistivity | None = None
    added_inductance: NonNegInductance = 0.0
    inductance_convention: Literal["width", "perimeter"] = "width"
    resistance: PosResistance | None = None
    inductance: PosInductance | None = None

    @model_validator(mode="after")
    def _one_way(self) -> Track:
        geometric = self.conductor_area is not None or self.resistivity is not None
        direct = self.resistance is not None or self.inductance is not None
        if geometric == direct:
            raise ValueError(
                "give either conductor_area and resistivity (R, L from geometry) "
                "or resistance and inductance (measured circuit), not both or neither"
            )
        if geometric and (self.conductor_area is None or self.resistivity is None):
            raise ValueError("conductor_area and resistivity must be given together")
        if direct and (self.resistance is None or self.inductance is None):
            raise ValueError("resistance and inductance must be given together")
        return self


class HalbachArraySpec(Strict):
    remanence: PosFluxDensity
    thickness: PosLength
    segments: Annotated[StrictInt, Ge(2), Le(64)]
    wavelength: PosLength
    width: PosLength
    density: PosDensity
    #: Module structure mass as a fraction of the magnet mass [-].
    structure_factor: NonNegNumber


class Links(Strict):
    """Flexible links between a magnet module and the body (MODEL.md §7)."""

    vertical_stiffness: PosStiffness
    vertical_damping: NonNegDamping
    longitudinal_stiffness: PosStiffness
    longitudinal_damping: NonNegDamping


#: Height of the array-track interface when a design does not state it [m]: the cushion-face
#: plane. The arrays run over the guideway as the cushions do, and their gaps (~25 mm, ~1 mm)
#: are small against the CG height (~1 m), so this is the right lever arm to a few per cent.
DEFAULT_FACE_Z = 0.0


class Module(Strict):
    """A magnet module (its left/right arrays lumped) on links attached at (x, z).

    ``face_z`` is the height of its arrays' faces in the design frame [m]: the array-track
    interface, where the propulsion/brake force and the magnetic drag act (MODEL.md §12).
    Not given: :data:`DEFAULT_FACE_Z`, the cushion-face plane (see :attr:`interface_z`).
    The design does not fix the track's height, so the gap alone cannot place the faces.
    """

    name: Name
    mass: PosMass
    x: Length
    z: Length
    links: Links
    face_z: Length | None = None

    @property
    def interface_z(self) -> float:
        """Height of the array-track interface [m] (``face_z``, or the stated default)."""
        return DEFAULT_FACE_Z if self.face_z is None else self.face_z


class Magnet(Strict):
    """One Halbach array of a module, at lateral position y; gap at zero displacement with the
    link unloaded (sizing sets it so the loaded gap is the nominal one)."""

    name: Name
    module: Name
    array: Name
    y: Length
    length: PosLength
    gap: PosLength


class Drive(Strict):
    """Longitudinal drive: force-driven (default) or coupled to the guideway (MODEL.md §7).

    ``front_share`` of the drive force (force-driven) or of the drive's ``stiffness`` and
    ``damping`` (coupled: the whole pod's values, a spring-damper from each module to the
    guideway) goes to the front module, the rest to the rear.
    """

    mode: Literal["force", "coupled"]
    front_share: Fraction
    stiffness: NonNegStiffness | None = None
    damping: NonNegDamping | None = None

    @model_validator(mode="after")
    def _coupled_needs_values(self) -> Drive:
        if self.mode == "coupled" and (self.stiffness is None or self.damping is None):
            raise ValueError("a coupled drive needs stiffness and damping")
        return self


class SkidPoint(Strict):
    """One skid at (x, y) of the design frame; ``clearance`` is its gap to the guideway at
    the reference position (zero displacement, like a cushion's ``gap``) [m]."""

    x: Length
    y: Length
    clearance: PosLength


class Skids(Strict):
    """Skids (or landing wheels) under the pod: one-sided contacts with the guideway
    (:mod:`podsim.forces.contact`), inactive while the pod levitates.

    Where: either ``positions`` (each skid's point and clearance) or ``protrusion``: one skid
    under the centre of every cushion, its face ``protrusion`` below the cushion face, so its
    clearance is the cushion's gap minus the protrusion. The normal law is Hunt-Crossley,
    F = k d^n (1 + alpha d'), alpha = 3 (1 - e^2) / (4 v_ref) (Lankarani & Nikravesh 1990):
    ``stiffness`` k [N/m^n, SI], ``exponent`` n, ``restitution`` e at the reference impact
    speed ``impact_speed`` v_ref [m/s]. Friction: Coulomb, ``friction`` mu, regularised
    below ``slip_speed`` [m/s].
    """

    positions: list[SkidPoint] | None = None
    protrusion: NonNegLength | None = None
    stiffness: Annotated[Number, Gt(0.0)]
    exponent: Annotated[Number, Ge(1.0), Le(3.0)]
    restitution: Coefficient
    impact_speed: Annotated[Speed, Gt(0.0)]
    friction: NonNegNumber
    slip_speed: Annotated[Speed, Gt(0.0)]

    @model_validator(mode="after")
    def _one_layout(self) -> Skids:
        if (self.positions is None) == (self.protrusion is None):
            raise ValueError("give either positions (a list of skids) or protrusion (one skid "
                             "under each cushion), not both or neither")
        if self.positions is not None and not self.positions:
            raise ValueError("positions must list at least one skid")
        return self


class Design(Strict):
    """An explicit pod design. Immutable: use :meth:`replace` for variants."""

    kind: Literal["design"]
    name: Name
    description: str = ""
    #: Source or reason of values, keyed by dotted field path.
    notes: dict[str, str] = Field(default_factory=dict)
    body: Body
    tube: Tube
    operating: Operating
    pads: dict[Name, PadSpec] = Field(min_length=1)
    cushions: list[Cushion] = Field(min_length=1)
    track: Track | None = None
    arrays: dict[Name, HalbachArraySpec] = Field(default_factory=dict)
    modules: list[Module] = Field(default_factory=list)
    magnets: list[Magnet] = Field(default_factory=list)
    drive: Drive
    #: Skids under the pod; None: no contact law (a nonlinear run stops at a touchdown).
    skids: Skids | None = None

    def replace(self, changes: dict[str, object]) -> Design:
        """A new, fully re-validated design with dotted-path ``changes`` applied."""
        return replaced(self, changes)

    @property
    def total_mass(self) -> float:
        return self.body.mass + sum(m.mass for m in self.modules)


S = TypeVar("S", bound=BaseModel)


def replaced(obj: S, changes: dict[str, object]) -> S:
    """A re-validated copy of ``obj`` with dotted-path changes
    (``{"body.cg.x": 0.5, "cushions[3].gap": "1 mm"}``) applied.

    Raises
    ------
    DesignError
        Naming the path when it is not a field, or every rule the changed object breaks.
    """
    data = to_dict(obj)
    kind = getattr(obj, "kind", "design")
    for path, value in changes.items():
        try:
            set_path(data, path, value)
        except (KeyError, IndexError, TypeError, ValueError):
            raise DesignError(Problem(path, value, f"is not a field of the {kind}"),
                              getattr(obj, "name", None)) from None
    return validate_model(type(obj), data, f"{getattr(obj, 'name', kind)} (modified)")
