"""What both verification engines read: a :class:`PodDescription` of one view of a design,
built by :func:`describe` straight from the design and its static equilibrium, without
podsim's assembly (:mod:`podsim.models`); see :mod:`podsim.verify`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.assembly.massprops import body_inertia
from podsim.core.constants import G0
from podsim.core.errors import DesignError, Problem
from podsim.core.kinds import ElementKind
from podsim.design.io import design_hash
from podsim.design.schema import Design
from podsim.equilibrium import Equilibrium

#: Why a design with mounted pads is not verified (the MuJoCo and sympy models carry rigid
#: pads only; a pad's own freedom, its mount and its mass split are not built there).
MOUNTED = ("the verification engines (MuJoCo, sympy) model rigid pads only; a pad on a mount "
           "is not verified (the first reference pod, industrial-pod-v1, has rigid pads)")
#: The views the engines rebuild.
VIEWS = ("3dof", "7dof")
#: The body every view has; module bodies are named after the design's modules.
BODY = "body"

_X = np.array([1.0, 0.0, 0.0])
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class BodySpec:
    """A rigid body: mass [kg], CG in the design frame [m], inertia about the CG in the design
    axes [kg m^2]. ``carrier`` is None for a body with its own freedoms, else the body it is
    rigidly fixed to (the 3-DOF pod carries its magnet modules)."""

    name: str
    mass: float
    cg: np.ndarray
    inertia: np.ndarray
    carrier: str | None = None


@dataclass(frozen=True)
class DofSpec:
    """A generalised coordinate: ``freedom`` ("x", "z" translation; "ry" pitch, "rx" roll) of
    ``body``, measured at the body's coordinate origin (:attr:`PodDescription.origins`)."""

    label: str
    body: str
    freedom: str


@dataclass(frozen=True)
class ElementSpec:
    """A linear spring-damper along ``direction`` between ``point_a`` of ``body_a`` and
    ``point_b`` of ``body_b`` (None: the guideway). Points in the design frame [m]; stiffness
    [N/m], damping [N s/m], preload: the static force on body A along ``direction`` [N]."""

    name: str
    kind: ElementKind
    body_a: str
    point_a: np.ndarray
    direction: np.ndarray
    stiffness: float
    damping: float
    preload: float
    body_b: str | None = None
    point_b: np.ndarray | None = None


@dataclass(frozen=True)
class LoadSpec:
    """A maneuver load at ``point`` of ``body`` along ``direction``: ``force`` [N] per unit
    reference acceleration a(t) [m/s^2] (the inertial load ``-m_i`` at each CG, the drive
    ``s_i m_tot`` at each module's array-track interface and its moment path; MODEL.md §7,
    §12)."""

    body: str
    point: np.ndarray
    direction: np.ndarray
    force: float


@dataclass(frozen=True)
class PodDescription:
    """One view of a design as the independent engines see it.

    ``origins`` are the design-frame points where each freedom-carrying body's coordinates are
    measured (the whole-pod CG for the 3-DOF pod, each body's CG for the 7-DOF view).
    The static equilibrium is the rigid motion of the whole pod about its CG ``pivot``:
    translation ``heave`` along z and rotation (``roll``, ``pitch``) [m, rad].
    """

    view: str
    design_name: str
    design_sha256: str
    speed: float
    bodies: tuple[BodySpec, ...]
    dofs: tuple[DofSpec, ...]
    origins: dict[str, np.ndarray]
    elements: tuple[ElementSpec, ...]
    loads: tuple[LoadSpec, ...]
    pivot: np.ndarray
    heave: float
    pitch: float
    roll: float
    rigid_modes: int
    notes: dict[str, str] = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        return [d.label for d in self.dofs]

    @property
    def total_mass(self) -> float:
        return float(sum(b.mass for b in self.bodies))

    def body(self, name: str) -> BodySpec:
        return next(b for b in self.bodies if b.name == name)


def series_chain(k_m: float, c_m: float, k_l: float, c_l: float) -> tuple[float, float]:
    """A link (k_l, c_l) in series with an EDS spring (k_m, c_m), massless node between them.

    ``k_s = k_m k_l / (k_m + k_l)``; the chain's dynamic stiffness
    ``1 / (1/(k_l + i w c_l) + 1/(k_m + i w c_m))`` expanded to first order in ``w c / k``
    gives the damping ``c_s = k_s^2 (c_l / k_l^2 + c_m / k_m^2)`` (MODEL.md §7 read with the
    magnets on their links, docs/model-notes.md).
    """
    k_s = k_m * k_l / (k_m + k_l)
    return k_s, k_s**2 * (c_l / k_l**2 + c_m / k_m**2)


def describe(eq: Equilibrium, view: str) -> PodDescription:
    """One view of the design of ``eq`` as the independent engines see it.

    Parameters
    ----------
    eq : the static equilibrium (:func:`podsim.equilibrium.solve`) of an explicit design; its
        per-element stiffness [N/m], damping [N s/m] and force [N] are the elements' values.
    view : "3dof" (rigid pod: heave, pitch, roll at the whole-pod CG; magnets as link-EDS
        chains, :func:`series_chain`; drive as forces at the modules' array-track interface)
        or "7dof" (body surge, heave, pitch at its CG; front and rear modules surge and
        heave; cushions, EDS springs, vertical and longitudinal links, coupled drive springs;
        the force drive on the modules with its couple on the body; MODEL.md §7, §12).

    Returns
    -------
    PodDescription
        Bodies and points in the design frame, elements with their static forces, maneuver
        loads per unit acceleration, the trim as a rigid motion about the pod CG.

    Raises
    ------
    DesignError
        For an unknown view, a module named "body", a half vehicle without exactly two
        modules, or a pad on a mount (the engines' models have rigid pads).
    """
    if view not in VIEWS:
        raise DesignError(Problem("model", view, f"must be one of {', '.join(VIEWS)}"))
    design = eq.design
    for name, pad in design.pads.items():
        if getattr(pad, "mount", None) is not None:
            raise DesignError(Problem(f"pads.{name}.mount", "set", MOUNTED), design.name)
    for m in design.modules:
        if m.name == BODY:
            raise DesignError(Problem("modules", m.name, f"'{BODY}' is the pod body's name in "
                                      "podsim.verify; rename the module"))
    b = design.body
    bodies = [BodySpec(BODY, b.mass, np.array([b.cg.x, b.cg.y, b.cg.z]),
                       np.diag(body_inertia(design)))]
    mod_points = {}
    for m in design.modules:
        ys = [g.y for g in design.magnets if g.module == m.name]
        mod_points[m.name] = np.array([m.x, float(np.mean(ys)) if ys else 0.0, m.z])
        bodies.append(BodySpec(m.name, m.mass, mod_points[m.name], np.zeros((3, 3)),
                               BODY if view == "3dof" else None))
    total = sum(x.mass for x in bodies)
    pivot = sum(x.mass * x.cg for x in bodies) / total
    cushions = _cushion_elements(eq)
    magnets = _magnet_rows(eq)
    inertial = [LoadSpec(x.name, x.cg, _X, -x.mass) for x in bodies]
    shares = _drive_shares(eq, mod_points)
    faces = {m.name: np.array([m.x, mod_points[m.name][1], m.interface_z])
             for m in design.modules}
    drive = _drive(view, shares, total, mod_points, faces)
    common: dict[str, Any] = {
        "design_name": design.name, "design_sha256": design_hash(design),
        "speed": float(eq.parts.speed), "pivot": np.asarray(pivot, dtype=float),
        "heave": float(eq.heave), "pitch": float(eq.pitch), "roll": float(eq.roll)}
    if view == "3dof":
        elements = cushions + [_chain(row, design) for row in magnets]
        dofs = (DofSpec("heave", BODY, "z"), DofSpec("pitch", BODY, "ry"),
                DofSpec("roll", BODY, "rx"))
        return PodDescription("3dof", bodies=tuple(bodies), dofs=dofs,
                              origins={BODY: common["pivot"]}, elements=tuple(elements),
                              loads=tuple(inertial + drive), rigid_modes=0,
                              notes={"magnets": "link and EDS spring in series (series_chain)",
                                     "drive": "force at the array-track interface of each "
                                              "module (welded to the pod): a pitch moment"},
                              **common)
    return _half_vehicle(eq, bodies, cushions, magnets, mod_points, (inertial, drive), shares,
                         common)


def _half_vehicle(eq: Equilibrium, bodies: list[BodySpec], cushions: list[ElementSpec],
                  magnets: list[tuple[str, str, np.ndarray, float, float, float]],
                  mod_points: dict[str, np.ndarray],
                  loads: tuple[list[LoadSpec], list[LoadSpec]], shares: dict[str, float],
                  common: dict[str, Any]) -> PodDescription:
    """Body (surge, heave, pitch at its own CG) and the two modules (surge, heave) on their
    links; force-driven drive: the drive loads and a rigid surge mode; coupled: a
    spring-damper from each module to the guideway instead (MODEL.md §7)."""
    design = eq.design
    inertial, drive_loads = loads
    front, rear = _front_rear(eq)
    elements = list(cushions)
    for name, module, point, force, k_m, c_m in magnets:
        elements.append(ElementSpec(name, ElementKind.EDS, module, point, _Z, k_m, c_m, force))
    for m in (next(x for x in design.modules if x.name == n) for n in (front, rear)):
        p = mod_points[m.name]
        eds = sum(force for _, module, _, force, _, _ in magnets if module == m.name)
        lk = m.links
        elements.append(ElementSpec(f"{m.name}-link-vertical", ElementKind.LINK_VERTICAL, BODY, p,
                                    _Z, lk.vertical_stiffness, lk.vertical_damping,
                                    eds - m.mass * G0, m.name, p))
        elements.append(ElementSpec(f"{m.name}-link-longitudinal", ElementKind.LINK_LONGITUDINAL,
                                    BODY,
                                    p, _X, lk.longitudinal_stiffness,
                                    lk.longitudinal_damping, 0.0, m.name, p))
    drive = design.drive
    rigid, applied = 1, inertial + drive_loads
    if drive is not None and drive.mode == "coupled":
        assert drive.stiffness is not None and drive.damping is not None
        for name, share in shares.items():
            elements.append(ElementSpec(f"{name}-drive", ElementKind.DRIVE, name, mod_points[name],
                                        _X, share * drive.stiffness, share * drive.damping, 0.0))
        rigid, applied = 0, inertial
    dofs = [DofSpec("body_surge", BODY, "x"), DofSpec("body_heave", BODY, "z"),
            DofSpec("body_pitch", BODY, "ry")]
    for role, name in (("front", front), ("rear", rear)):
        dofs += [DofSpec(f"{role}_surge", name, "x"), DofSpec(f"{role}_heave", name, "z")]
    origins = {x.name: x.cg for x in bodies}
    return PodDescription("7dof", bodies=tuple(bodies), dofs=tuple(dofs), origins=origins,
                          elements=tuple(elements), loads=tuple(applied), rigid_modes=rigid,
                          notes={"modules": "point masses on vertical and longitudinal links",
                                 "drive": "force on each module; its couple about the link "
                                          "attachment (interface below it) on the body: "
                                          "links hold the module's pitch to the body's"},
                          **common)


def _drive(view: str, shares: dict[str, float], total: float,
           mod_points: dict[str, np.ndarray], faces: dict[str, np.ndarray]) -> list[LoadSpec]:
    """The force drive per unit acceleration, ``s_i m_tot`` along x at module i's array-track
    interface (MODEL.md §12). 3-DOF: on the module, which is welded to the pod, at the
    interface point. 7-DOF: the module is a point mass without pitch, so the force goes on it
    at its point and the couple ``s_i m_tot (z_interface - z_attachment)`` on the body, as
    two opposite forces at the interface and attachment heights (pitch-rigid links)."""
    out = []
    for name, share in shares.items():
        force = share * total
        if view == "3dof":
            out.append(LoadSpec(name, faces[name], _X, force))
            continue
        out += [LoadSpec(name, mod_points[name], _X, force),
                LoadSpec(BODY, faces[name], _X, force),
                LoadSpec(BODY, mod_points[name], _X, -force)]
    return out


def _cushion_elements(eq: Equilibrium) -> list[ElementSpec]:
    by_name = {c.name: c for c in eq.design.cushions}
    out = []
    for res in eq.cushions:
        c = by_name[res.name]
        out.append(ElementSpec(f"cushion-{c.name}", ElementKind.CUSHION, BODY,
                               np.array([c.x, c.y, 0.0]), _Z, res.stiffness, res.damping,
                               res.force))
    return out


def _magnet_rows(eq: Equilibrium) -> list[tuple[str, str, np.ndarray, float, float, float]]:
    """(name, module, design point, EDS force, k_m, c_m) of every array at the equilibrium."""
    by_name = {g.name: g for g in eq.design.magnets}
    mods = {m.name: m for m in eq.design.modules}
    out = []
    for res in eq.magnets:
        g = by_name[res.name]
        mod = mods[g.module]
        out.append((f"magnet-{g.name}", g.module, np.array([mod.x, g.y, mod.z]), res.force,
                    res.stiffness, res.damping))
    return out


def _chain(row: tuple[str, str, np.ndarray, float, float, float], design: Design) -> ElementSpec:
    """The 3-DOF element of an array: its share of the module's vertical link in series with
    its EDS spring, acting on the pod (which carries the module) at the array's point."""
    name, module, point, force, k_m, c_m = row
    mod = next(m for m in design.modules if m.name == module)
    n = sum(1 for g in design.magnets if g.module == module)
    k_s, c_s = series_chain(k_m, c_m, mod.links.vertical_stiffness / n,
                            mod.links.vertical_damping / n)
    return ElementSpec(name, ElementKind.MAGNET, module, point, _Z, k_s, c_s, force)


def _front_rear(eq: Equilibrium) -> tuple[str, str]:
    mods = sorted(eq.design.modules, key=lambda m: m.x, reverse=True)
    if len(mods) != 2:
        raise DesignError(Problem("modules", [m.name for m in mods],
                                  "the 7-DOF half vehicle needs exactly two magnet modules"))
    return mods[0].name, mods[1].name


def _drive_shares(eq: Equilibrium, mod_points: dict[str, np.ndarray]) -> dict[str, float]:
    """Drive share per module (front_share to the module furthest forward); none without
    modules. The 3-DOF view applies them as forces whatever the drive mode."""
    drive = eq.design.drive
    if drive is None or not mod_points:
        return {}
    if len(mod_points) != 2:
        raise DesignError(Problem("modules", sorted(mod_points),
                                  "the drive shares need exactly two magnet modules"))
    front, rear = _front_rear(eq)
    return {front: drive.front_share, rear: 1.0 - drive.front_share}


__all__ = ["BODY", "VIEWS", "BodySpec", "DofSpec", "ElementSpec", "LoadSpec", "PodDescription",
           "describe", "series_chain"]
