"""The linear vibration model: M q'' + C q' + K q = b a(t) about the static equilibrium.

Its elements are spring-dampers (:class:`~podsim.models.kinematics.SpringDamper`), not the
design's force elements (:mod:`podsim.assembly.elements`) they were linearised from.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.models.kinematics import (
    X_AXIS,
    Dof,
    RigidBody,
    SpringDamper,
    geometric_stiffness,
    point_jacobian,
    selection,
    spring_row,
)


@dataclass(frozen=True)
class LinearModel:
    """Matrices, labels and provenance of one view of a design.

    Attributes
    ----------
    view : the view's name ("3dof", "7dof", ...).
    dofs : the generalised coordinates, in order, with labels and units.
    M, C, K : mass [kg, kg m^2], damping and stiffness matrices, symmetric.
    b : maneuver input vector: the generalised force per unit reference acceleration a(t)
        [N per m/s^2], i.e. the inertial loads -m_i a on the longitudinal freedoms plus the
        drive force where the drive is force-driven (MODEL.md §7).
    elements : every spring-damper with its kinematic row ``rows[i]`` (delta_i = rows[i] q).
    rigid_modes : how many zero-frequency modes the view has by construction.
    operating_point : what the matrices were linearised about (design name, hash, speed,
        equilibrium heave/pitch/roll) and the settings that built them.
    """

    view: str
    dofs: list[Dof]
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    b: np.ndarray
    elements: list[SpringDamper]
    rows: np.ndarray
    bodies: dict[str, RigidBody]
    rigid_modes: int
    operating_point: dict[str, Any] = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        return [d.label for d in self.dofs]

    @property
    def units(self) -> list[str]:
        return [d.unit for d in self.dofs]

    @property
    def size(self) -> int:
        return len(self.dofs)

    def index(self, label: str) -> int:
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(f"{self.view} has no DOF '{label}' (it has {self.labels})") from None

    def part(self, kinds: set[str]) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping contributed by the elements of the given kinds (without
        geometric stiffness)."""
        k = np.zeros((self.size, self.size))
        c = np.zeros((self.size, self.size))
        for el, row in zip(self.elements, self.rows, strict=True):
            if el.kind in kinds:
                k += el.stiffness * np.outer(row, row)
                c += el.damping * np.outer(row, row)
        return k, c

    @property
    def total_mass(self) -> float:
        return float(sum(b.mass for b in self.bodies.values()))

    @property
    def cg(self) -> np.ndarray:
        m = self.total_mass
        return np.asarray(sum(b.mass * b.cg for b in self.bodies.values()) / m, dtype=float)

    def gap_elements(self) -> list[int]:
        """Indices of the spring-dampers that are gaps to the guideway (cushions, EDS arrays)."""
        return [i for i, el in enumerate(self.elements) if el.gap is not None]


def assemble(view: str, bodies: list[RigidBody], dofs: list[Dof], elements: list[SpringDamper],
             loads: list[tuple[str, np.ndarray, np.ndarray, float]], rigid_modes: int,
             operating_point: dict[str, Any], geometric: bool = True) -> LinearModel:
    """Assemble ``K = sum k J^T J (+ geometric)``, ``C = sum c J^T J``, ``M = sum S^T M_b S``.

    ``loads`` are the maneuver inputs per unit reference acceleration: (body, point, direction,
    force) tuples, each a force [N per m/s^2] on a body point; their generalised force is
    ``J^T force``. The inertial load ``-m_b a`` at each body's CG is added here for every body.
    """
    by_name = {b.name: b for b in bodies}
    n = len(dofs)
    m_mat = np.zeros((n, n))
    b_vec = np.zeros(n)
    for body in bodies:
        s = selection(dofs, body.name)
        m_mat += s.T @ body.mass_matrix() @ s
        b_vec += -body.mass * (X_AXIS @ point_jacobian(body, body.cg) @ s)
    for body_name, point, direction, force in loads:
        j = np.asarray(direction) @ point_jacobian(by_name[body_name], point)
        b_vec += force * (j @ selection(dofs, body_name))
    rows = np.array([spring_row(el, by_name, dofs) for el in elements]).reshape(-1, n)
    k_mat = np.zeros((n, n))
    c_mat = np.zeros((n, n))
    for el, row in zip(elements, rows, strict=True):
        k_mat += el.stiffness * np.outer(row, row)
        c_mat += el.damping * np.outer(row, row)
        if geometric and el.preload != 0.0:
            k_mat += geometric_stiffness(el, by_name, dofs)
    op = dict(operating_point)
    op["geometric_stiffness"] = geometric
    return LinearModel(view, list(dofs), _sym(m_mat), _sym(c_mat), _sym(k_mat), b_vec,
                       list(elements), rows, by_name, rigid_modes, op)


def _sym(a: np.ndarray) -> np.ndarray:
    """Remove the round-off asymmetry of a sum of symmetric terms."""
    return 0.5 * (a + a.T)
