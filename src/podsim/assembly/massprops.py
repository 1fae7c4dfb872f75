"""Mass properties of the whole pod: body plus magnet modules (parallel-axis theorem)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from podsim.design.schema import Design, Envelope


@dataclass(frozen=True)
class MassProperties:
    """Whole-pod mass [kg], CG in the design frame [m], principal inertia about the CG [kg m^2]."""

    mass: float
    cg: np.ndarray
    inertia: np.ndarray  # (Ixx, Iyy, Izz): the diagonal of ``tensor``
    body_mass: float
    body_cg: np.ndarray
    body_inertia: np.ndarray
    #: Full inertia tensor about the CG; off-diagonal terms come from modules off the CG.
    tensor: np.ndarray


def box_inertia(mass: float, envelope: Envelope) -> np.ndarray:
    """Uniform solid box about its centre: I_xx = m (W^2 + H^2)/12, etc.

    A stated estimate for a body whose inertia is not given: a real pod shell with its mass
    near the skin has somewhat larger moments; give ``body.inertia`` when it is known.
    """
    length, width, height = envelope.length, envelope.width, envelope.height
    return mass / 12.0 * np.array(
        [width**2 + height**2, length**2 + height**2, length**2 + width**2]
    )


def body_inertia(design: Design) -> np.ndarray:
    b = design.body
    if b.inertia is not None:
        return np.array([b.inertia.xx, b.inertia.yy, b.inertia.zz])
    return box_inertia(b.mass, b.envelope)


def module_y(design: Design, module: str) -> float:
    """Lateral position of a module's mass: the mean y of its arrays."""
    ys = [g.y for g in design.magnets if g.module == module]
    return float(np.mean(ys)) if ys else 0.0


def mass_properties(design: Design) -> MassProperties:
    """Combine the body with the modules, each a point mass at its link attachment
    (x, mean y of its arrays, z)."""
    b = design.body
    body_cg = np.array([b.cg.x, b.cg.y, b.cg.z])
    masses = [b.mass] + [m.mass for m in design.modules]
    points = [body_cg] + [np.array([m.x, module_y(design, m.name), m.z]) for m in design.modules]
    total = float(sum(masses))
    cg = sum(mi * pi for mi, pi in zip(masses, points, strict=True)) / total
    own = [body_inertia(design)] + [np.zeros(3) for _ in design.modules]
    tensor = np.zeros((3, 3))
    for mi, pi, ii in zip(masses, points, own, strict=True):
        tensor += np.diag(ii) + point_inertia(mi, pi - cg)
    return MassProperties(total, np.asarray(cg, dtype=float), np.diag(tensor).copy(), b.mass,
                          body_cg, own[0], tensor)


def point_inertia(mass: float, offset: np.ndarray) -> np.ndarray:
    """Inertia tensor of a point mass at ``offset`` from the reference: m (|d|^2 I - d d^T)."""
    d = np.asarray(offset, dtype=float)
    return mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
