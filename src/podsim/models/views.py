"""Views of one design: which bodies and freedoms a vibration model keeps (MODEL.md §7).

Every view is assembled by :func:`podsim.models.linear.assemble` from the same equilibrium:
the element stiffnesses and damping are those of the nonlinear force laws linearised at the
operating point. A view is a function registered under a name; adding one (a 6-DOF body with
magnets, say) means writing one more such function and nothing else.

Positions are in the design frame (x forward, y left, z up; cushion faces at z = 0), moved
with the pod to its equilibrium attitude (heave, pitch, roll as a small rigid motion about the
whole-pod CG), so lever arms are those of the equilibrium configuration. The generalised
coordinates are displacements from the equilibrium, each body's at its own CG.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from podsim.assembly.elements import CushionElement
from podsim.assembly.massprops import point_inertia
from podsim.core.constants import G0
from podsim.core.errors import ArgumentError, DesignError, Problem
from podsim.core.kinds import ElementKind
from podsim.design.schema import Design
from podsim.equilibrium import CushionResult, Equilibrium
from podsim.equilibrium import solve as solve_equilibrium
from podsim.forces.cushion_map import CushionMap
from podsim.forces.cushion_state import PadDynamics, spring_damper_dynamics
from podsim.forces.inductrack import circuit_dynamics
from podsim.forces.plenum import PlenumCushion
from podsim.models.kinematics import X_AXIS, Z_AXIS, Dof, RigidBody, SpringDamper
from podsim.models.linear import CUSHION_OPTIONS, PAD_HEAVE, LinearModel, assemble

Load = tuple[str, np.ndarray, np.ndarray, float]


#: A view's builder: (equilibrium, geometric stiffness, cushion option, EDS option) -> model.
Builder = Callable[..., LinearModel]  # (eq, geometric, cushions[, eds])

#: How the EDS arrays enter a linear model: quasi-statically (K(0), dK/ds(0), the default) or
#: with the circuit model's internal states (:func:`podsim.forces.inductrack.circuit_dynamics`).
EDS_OPTIONS = ("quasi-static", "circuit")


@dataclass(frozen=True)
class ViewSpec:
    name: str
    description: str
    builder: Builder


VIEWS: dict[str, ViewSpec] = {}


def register(name: str, description: str) -> Callable[[Builder], Builder]:
    def wrap(fn: Builder) -> Builder:
        VIEWS[name] = ViewSpec(name, description, fn)
        return fn
    return wrap


def build(source: Design | Equilibrium, view: str = "3dof", *,
          geometric: bool = True, cushions: str = "dynamic",
          eds: str = "quasi-static") -> LinearModel:
    """The linear model ``view`` of a design (solving its equilibrium) or of an equilibrium.

    Parameters
    ----------
    source : Design or Equilibrium
    view : a key of :data:`VIEWS`.
    geometric : add the stiffness of the static element forces turning with the body
        (see :func:`podsim.models.kinematics.geometric_stiffness`); MODEL.md §7 leaves it out.
    cushions : {"dynamic", "quasi-static"}
        "dynamic": every cushion whose law has volume states (the plenum) carries them
        (:class:`~podsim.models.linear.DynamicElement`), so its damping is its K(i omega) at
        every frequency (MODEL.md §12); "quasi-static": each cushion is the spring-damper
        K(0), dK/ds(0). A mounted pad is a heave freedom of its own in both.
    eds : {"quasi-static", "circuit"}
        "quasi-static" (default): every EDS array is the spring-damper of its time-averaged
        law, K(0) = 2 k F and dK/ds(0) (MODEL.md §4), valid for modal frequencies far below
        its circuit poles ``-R/L +/- j k v``; "circuit": every array also carries the two
        circuit states of :func:`~podsim.forces.inductrack.circuit_dynamics`, so its force is
        the circuit model's K(s) at every frequency (in the 3-DOF view the array's share of
        the link in series, see :func:`three_dof`).

    Returns
    -------
    LinearModel

    Raises
    ------
    ArgumentError
        For an unknown view, cushion option or EDS option.
    """
    if view not in VIEWS:
        raise ArgumentError(Problem("model", view, f"must be one of {sorted(VIEWS)}"))
    if cushions not in CUSHION_OPTIONS:
        raise ArgumentError(Problem("cushions", cushions,
                                    f"must be one of {', '.join(CUSHION_OPTIONS)}"))
    if eds not in EDS_OPTIONS:
        raise ArgumentError(Problem("eds", eds, f"must be one of {', '.join(EDS_OPTIONS)}"))
    eq = source if isinstance(source, Equilibrium) else solve_equilibrium(source)
    # A builder registered before the EDS option takes three arguments; it is called as it
    # was for the default.
    if eds == "quasi-static":
        return VIEWS[view].builder(eq, geometric, cushions)
    return VIEWS[view].builder(eq, geometric, cushions, eds)


def _operating_point(eq: Equilibrium, eds: str = "quasi-static") -> dict[str, object]:
    from podsim.design.io import design_hash

    op: dict[str, object] = {
        "design": eq.design.name, "design_sha256": design_hash(eq.design),
        "speed_m_s": eq.parts.speed, "heave_m": eq.heave, "pitch_rad": eq.pitch,
        "roll_rad": eq.roll, "drive": eq.design.drive.mode if eq.design.drive else None,
        "time_constants_s": _time_constants(eq)}
    if eds != "quasi-static":  # the default's operating point stays as it was
        op["eds"] = eds
    return op


def _array_dynamics(eq: Equilibrium, i: int) -> PadDynamics:
    """The circuit states of array ``i`` at its equilibrium gap and the operating speed."""
    el, res = eq.parts.magnets[i], eq.magnets[i]
    return circuit_dynamics(el.array, el.circuit, el.length, res.gap, eq.parts.speed)


def chain_dynamics(magnet: PadDynamics, link_stiffness: float,
                   link_damping: float) -> PadDynamics:
    """An array's circuit realisation in series with its share of the link, the array
    massless between them (the 3-DOF view's link-and-magnet chain).

    With delta the attachment's displacement, u the array's and ``f_m = C y + D u`` the EDS
    force change, the massless array balances ``k_l (delta - u) + c_l (delta' - u') = f_m``.
    With ``c_l > 0`` the link deflection ``w = u - delta`` is a state::

        c_l w' = -(k_l + D) w - C y - D delta,   y' = A y + B (w + delta),
        force = -(D delta + D w + C y)

    (its own pole ``-(k_l + D) / c_l`` is the link damper relaxing against the two springs);
    with ``c_l = 0`` the balance is algebraic, ``u = (k_l delta - C y) / (k_l + D)``, and the
    chain keeps the array's two states. Either way ``K_chain(s) = K_l(s) K_m(s) / (K_l(s) +
    K_m(s))``, ``K_l = k_l + c_l s``.

    Parameters
    ----------
    magnet : PadDynamics
        The array's realisation (no direct damping: ``magnet.c == 0``).
    link_stiffness, link_damping : float
        The array's share of the link, k_l > 0 [N/m] and c_l >= 0 [N s/m].

    Returns
    -------
    PadDynamics
        Three states (``link_deflection`` [m] and the array's) with ``c_l > 0``, else two.
    """
    a, b, c, d = magnet.A, magnet.B, magnet.C, magnet.D
    kl, cl = float(link_stiffness), float(link_damping)
    if cl > 0.0:
        big = np.zeros((a.shape[0] + 1, a.shape[0] + 1))
        big[0, 0] = -(kl + d) / cl
        big[0, 1:] = -c / cl
        big[1:, 0] = b
        big[1:, 1:] = a
        return PadDynamics(big, np.concatenate([[-d / cl], b]), np.concatenate([[d], c]), d,
                           0.0, ("link_deflection", *magnet.labels))
    g = 1.0 / (kl + d)
    return PadDynamics(a - g * np.outer(b, c), b * kl * g, c * kl * g, kl * d * g, 0.0,
                       magnet.labels)


def _time_constants(eq: Equilibrium) -> dict[str, float]:
    """The slowest internal lag each element kind's quasi-static law neglects, keyed by element
    kind: the cushion pressure time constant and the EDS circuit's L/R = 1/(k v_t) (MODEL.md §4)
    for both the bare EDS element and the link-and-magnet chain."""
    out: dict[str, float] = {}
    taus = [t for c in eq.cushions if (t := c.indicators.get("pressure_time_constant")) is not None]
    taus = [t for t in taus if t is not None]
    if taus:
        out[ElementKind.CUSHION] = float(max(taus))
    lrs = [el.array.wavelength / (2 * np.pi * r.transition_speed)
           for el, r in zip(eq.parts.magnets, eq.magnets, strict=True)]
    if lrs:
        out[ElementKind.EDS] = out[ElementKind.MAGNET] = float(max(lrs))
    return out


def placed(eq: Equilibrium, point: np.ndarray) -> np.ndarray:
    """A design-frame point of the pod moved to the equilibrium: p + u + omega x (p - cg)."""
    cg = eq.parts.mass.cg
    omega = np.array([eq.roll, eq.pitch, 0.0])
    p = np.asarray(point, dtype=float)
    return p + np.array([0.0, 0.0, eq.heave]) + np.cross(omega, p - cg)


@dataclass
class _CushionParts:
    """What the cushions add to a view: spring-dampers, their states, the mounted pads."""

    elements: list[SpringDamper]
    dynamics: dict[str, PadDynamics]
    pads: list[RigidBody]
    dofs: list[Dof]
    attached: list[tuple[str, str]]


def _cushions(eq: Equilibrium, body: str, cushions: str) -> _CushionParts:
    """Every cushion as a spring-damper to the guideway (K(0), dK/ds(0)) and, with
    ``cushions="dynamic"``, its law's state-space realisation
    (:meth:`~podsim.forces.plenum.PlenumCushion.state_space`; a design damping override
    makes it ``k + c s`` with that damping, the design's word).

    A mounted pad (``CushionElement.mount``) becomes a point mass m_p at the cushion's point
    with its own heave freedom ``<cushion>_pad_heave`` (its horizontal motion is the body
    point's): the mount is a spring-damper (k_s, c_s) from the body point to the pad, with
    the static force ``F_c - m_p g`` on the body (the levelled mount at the pad's balance),
    and the cushion acts between the pad and the guideway, so its gap is
    ``gap0 + z_p``. The pad's mass is taken out of ``body`` (see :func:`_without`).
    """
    cg = eq.parts.mass.cg
    out = _CushionParts([], {}, [], [], [])
    realised = _plenum_dynamics(eq) if cushions == "dynamic" else {}
    for el, c in zip(eq.parts.cushions, eq.cushions, strict=True):
        point = placed(eq, np.array([c.x + cg[0], c.y + cg[1], 0.0]))
        on = body
        if el.mount is not None:
            mt = el.mount
            on = f"{c.name}-pad"
            out.pads.append(RigidBody(on, mt.mass, point))
            out.dofs.append(Dof(f"{c.name}{PAD_HEAVE}", on, "z"))
            out.attached.append((on, body))
            mount_force = getattr(c, "mount_force", None)
            preload = c.force - mt.mass * G0 if mount_force is None else float(mount_force)
            out.elements.append(SpringDamper(f"{c.name}-mount", ElementKind.MOUNT, body, point,
                                             Z_AXIS, mt.stiffness, mt.damping, on, point,
                                             preload=preload))
        out.elements.append(SpringDamper(c.name, ElementKind.CUSHION, on, point, Z_AXIS,
                                         c.stiffness, c.damping, preload=c.force, gap=c.gap))
        if cushions == "dynamic":
            out.dynamics[c.name] = realised.get(c.name) or _pad_dynamics(eq, el, c)
    return out


def _plenum_dynamics(eq: Equilibrium) -> dict[str, PadDynamics]:
    """The realisations of the plenum cushions without a damping override, one vectorised
    solve per law (the same as :func:`_pad_dynamics` of each, to round-off)."""
    groups: dict[PlenumCushion, list[tuple[CushionElement, CushionResult]]] = {}
    for el, c in zip(eq.parts.cushions, eq.cushions, strict=True):
        if el.damping_override is None and isinstance(el.model, PlenumCushion):
            try:
                groups.setdefault(el.model, []).append((el, c))
            except TypeError:  # an unhashable law (array coefficients): realised on its own
                continue
    found: dict[str, PadDynamics] = {}
    for law, members in groups.items():
        dyn = law.state_spaces([el.supply_pressure for el, _ in members],
                               [c.gap for _, c in members], eq.parts.ambient)
        found.update({c.name: d for (_, c), d in zip(members, dyn, strict=True)})
    return found


def _pad_dynamics(eq: Equilibrium, el: CushionElement, c: CushionResult) -> PadDynamics:
    """The realisation of one cushion's K(s) at its equilibrium gap."""
    if el.damping_override is not None:
        return spring_damper_dynamics(c.stiffness, el.damping_override)
    amb = eq.parts.ambient
    if isinstance(el.model, CushionMap):
        return el.model.state_space(el.supply_pressure, c.gap, amb, damping=c.damping)
    return el.model.state_space(el.supply_pressure, c.gap, amb)


def _without(body: RigidBody, pads: list[RigidBody]) -> RigidBody:
    """``body`` with the point masses ``pads`` taken out: mass, CG and inertia about the new CG
    (parallel axes), so that body plus pads is the body given."""
    if not pads:
        return body
    m = body.mass - sum(p.mass for p in pads)
    cg = (body.mass * body.cg - sum(p.mass * p.cg for p in pads)) / m
    inertia = body.inertia + point_inertia(body.mass, body.cg - cg)
    for p in pads:
        inertia = inertia - point_inertia(p.mass, p.cg - cg)
    return RigidBody(body.name, m, cg, inertia)


def _module_points(eq: Equilibrium) -> dict[str, np.ndarray]:
    """Each module's reference point (its link attachment, where its mass is lumped), at the
    equilibrium."""
    from podsim.assembly.massprops import module_y

    return {m.name: placed(eq, np.array([m.x, module_y(eq.design, m.name), m.z]))
            for m in eq.design.modules}


def _interface_points(eq: Equilibrium) -> dict[str, np.ndarray]:
    """Each module's array-track interface point (x, its arrays' mean y, ``interface_z``), at
    the equilibrium: where the drive/brake force is produced (MODEL.md §12)."""
    from podsim.assembly.massprops import module_y

    return {m.name: placed(eq, np.array([m.x, module_y(eq.design, m.name), m.interface_z]))
            for m in eq.design.modules}


def _array_point(eq: Equilibrium, i: int) -> np.ndarray:
    el = eq.parts.magnets[i]
    mod = next(m for m in eq.design.modules if m.name == el.module)
    return placed(eq, np.array([mod.x, el.y + eq.parts.mass.cg[1], mod.z]))


def _drive_loads(eq: Equilibrium, body_of: dict[str, str], body: str) -> list[Load]:
    """Force-driven propulsion/braking, per unit reference acceleration: ``s_i m_tot`` along x
    on module i at its array-track interface (MODEL.md §12), and its moment path.

    ``body_of`` names the model body that carries each module, ``body`` the pod body. Where a
    module is the pod body itself (3-DOF: modules fixed to the rigid pod) the force acts at
    the interface point of the pod, so its pitch moment about the CG is
    ``s_i m_tot (z_interface - z_cg)`` per unit acceleration. Where a module is its own point
    mass (7-DOF; the 4-DOF view has no longitudinal freedoms and takes no maneuver load),
    the force at the interface is the same force at the module's reference point (the link
    attachment) plus the couple ``s_i m_tot (z_interface - z_attachment)``.
    A point mass cannot take a couple: with links that hold the module's pitch to the body's
    (the design states no link pitch compliance) the couple goes through the links to the
    body, here as the pair ``+F`` at the interface point and ``-F`` at the attachment of the
    body. Module pitch freedoms (module pitch inertia, the arrays' own pitch stiffness, a link
    pitch stiffness) are not modelled. The arrays' pitch stiffness about their centre: a slice
    ds at s from the centre carries k_m ds / l_a, a module pitch psi moves it by s psi, so the
    moment is the integral of (k_m / l_a) s^2 psi over [-l_a/2, l_a/2], ``k_m l_a^2 / 12 psi``.
    It shows why the links must hold the module's pitch: on the industrial pod (k_m = 1.63e6
    N/m, l_a = 1.44 m, two arrays) the EDS alone gives 5.6e5 N m/rad per module, so the 0.5 g
    couple of 1.9e4 N m (6.4e4 N over 0.3 m) would pitch a module free of the links by 34 mrad
    and close its array ends by 24 mm of their 25 mm gap.

    "M, C, K do not change while accelerating" (MODEL.md §7) holds to first order only: the
    load is taken at the equilibrium configuration. A drive force that turns with the pitched
    body gains a vertical part ``-m_tot a theta`` (a heave force, an unsymmetric term
    ``m_tot a`` in K's heave-pitch entry); one that stays along the track while its point
    moves with the body changes its moment by ``-m_tot a theta sum_i s_i x_i`` (a term
    ``m_tot a sum_i s_i x_i`` on the pitch diagonal, x_i from the CG). Sizes for the
    industrial pod at 0.5 g (3-DOF: m_tot a = 1.28e5 N, quasi-static pitch 1.3e-4 rad,
    K_zz = 2.2e7 N/m, K_z,theta = 1.6e7 N, K_theta,theta = 9.1e8 N m, sum_i s_i x_i = -0.1 m):
    the first is a heave force of 16 N, moving the pod by 0.7 um (7e-4 of the 1 mm cushion
    gap), though its 1.3e5 N is 0.8 % of the weak heave-pitch coupling; the second is 1.4e-5 of
    the pitch stiffness. Both grow with a and shrink with the pitch stiffness: they matter for
    a pod with hardly any pitch stiffness (no cushions, soft EDS) or accelerations of several g.
    """
    design = eq.design
    if design.drive is None or not design.modules:
        return []
    m_tot = eq.parts.mass.mass
    return _interface_loads(eq, body_of, body,
                            {name: share * m_tot for name, share in _shares(eq).items()})


def _interface_loads(eq: Equilibrium, body_of: dict[str, str], body: str,
                     forces: dict[str, float]) -> list[Load]:
    """Forces along x at the modules' array-track interfaces as model loads: on the pod at
    the interface point where the module is fixed to the pod, else on the module at its
    point plus the couple about the attachment on the body (see :func:`_drive_loads`)."""
    faces = _interface_points(eq)
    attach = _module_points(eq)
    loads: list[Load] = []
    for name, force in forces.items():
        if body_of[name] == body:
            loads.append((body, faces[name], X_AXIS, force))
            continue
        loads += [(body_of[name], attach[name], X_AXIS, force),
                  (body, faces[name], X_AXIS, force), (body, attach[name], X_AXIS, -force)]
    return loads


def interface_rows(eq: Equilibrium, model: LinearModel) -> dict[str, np.ndarray]:
    """Generalised force of ``model`` per newton along x at each module's array-track
    interface, with the moment path of :func:`_drive_loads`.

    The drive force, the magnetic drag and a drive's take-up of the drag all act there; a
    force ``f_i(t)`` at module i enters the equations of motion as ``f_i rows[i]``.

    Parameters
    ----------
    eq : the equilibrium the model was built from.
    model : a view of it (:func:`build`).

    Returns
    -------
    dict
        Module name -> row [N per N along the model's DOFs, or N m per N for rotations].
    """
    from podsim.models.kinematics import point_jacobian, selection

    body = "pod" if "pod" in model.bodies else "body"
    body_of = {m.name: m.name if m.name in model.bodies else body for m in eq.design.modules}
    out = {}
    for m in eq.design.modules:
        row = np.zeros(model.size)
        for name, point, direction, force in _interface_loads(eq, body_of, body, {m.name: 1.0}):
            jac = direction @ point_jacobian(model.bodies[name], point)
            row += force * (jac @ selection(model.dofs, name))
        out[m.name] = row
    return out


def _shares(eq: Equilibrium) -> dict[str, float]:
    """Drive share per module: front_share to the front module, the rest to the rear."""
    front, rear = _front_rear(eq)
    assert eq.design.drive is not None
    s = eq.design.drive.front_share
    return {front: s, rear: 1.0 - s}


def _front_rear(eq: Equilibrium) -> tuple[str, str]:
    mods = sorted(eq.design.modules, key=lambda m: m.x, reverse=True)
    if len(mods) != 2:
        raise DesignError(Problem("modules", [m.name for m in mods],
                                  "a half-vehicle view needs exactly two magnet modules "
                                  "(front and rear)"))
    return mods[0].name, mods[1].name


@register("3dof", "rigid pod: heave, pitch, roll (MODEL.md §7)")
def three_dof(eq: Equilibrium, geometric: bool, cushions: str = "dynamic",
              eds: str = "quasi-static") -> LinearModel:
    """Rigid pod, magnet modules fixed to it; every cushion and magnet array a vertical
    spring-damper to the guideway at its (x, y).

    An array reaches the guideway through its share of the module's vertical link: the chain
    has the series stiffness ``k_s = k_m k_l / (k_m + k_l)`` and, for ``omega c << k``, the
    damping ``c_s = k_s^2 (c_l / k_l^2 + c_m / k_m^2)`` (expand ``1/(k + i omega c)`` to first
    order in omega). Stiff links give ``k_s -> k_m``, the 7-DOF view's limit. The longitudinal
    direction is quasi-static: the drive force at the array-track interface is a pitch moment
    (:func:`_drive_loads`). Mounted pads add their heave freedoms (and the pod's freedoms are
    then those of the pod without the pads' masses, at its own CG).

    With ``eds="circuit"`` each chain carries the array's circuit states with the link in
    series (:func:`chain_dynamics`); its quasi-static ``k_s``, ``c_s`` above are the chain's
    K(0) and dK/ds(0). Its gap output stays the quasi-static ``gap_gain`` share of the
    deformation (the gap itself lags through the link damper in the circuit form).
    """
    mp = eq.parts.mass
    parts = _cushions(eq, "pod", cushions)
    pod = _without(RigidBody("pod", mp.mass, placed(eq, mp.cg), mp.tensor), parts.pads)
    dofs = [Dof("heave", "pod", "z"), Dof("pitch", "pod", "ry"), Dof("roll", "pod", "rx"),
            *parts.dofs]
    elements = parts.elements
    for i, (el, res) in enumerate(zip(eq.parts.magnets, eq.magnets, strict=True)):
        km, cm, kl, cl = res.stiffness, res.damping, el.link_stiffness, el.link_damping
        ks = km * kl / (km + kl)
        cs = ks**2 * (cl / kl**2 + cm / km**2)
        elements.append(SpringDamper(el.name, ElementKind.MAGNET, "pod", _array_point(eq, i),
                                     Z_AXIS, ks, cs, preload=res.force, gap=res.gap,
                                     gap_gain=kl / (km + kl)))
        if eds == "circuit":
            parts.dynamics[el.name] = chain_dynamics(_array_dynamics(eq, i), kl, cl)
    loads = _drive_loads(eq, {m.name: "pod" for m in eq.design.modules}, "pod")
    return assemble("3dof", [pod, *parts.pads], dofs, elements, loads, 0,
                    _operating_point(eq, eds), geometric, dynamics=parts.dynamics,
                    attached=parts.attached, cushions=cushions)


def _half_vehicle(eq: Equilibrium, geometric: bool, longitudinal: bool, cushions: str | None,
                  name: str, eds: str = "quasi-static") -> LinearModel:
    mp = eq.parts.mass
    front, rear = _front_rear(eq)
    pts = _module_points(eq)
    mods = {m.name: m for m in eq.design.modules}
    parts = _cushions(eq, "body", cushions) if cushions is not None \
        else _CushionParts([], {}, [], [], [])
    body = _without(RigidBody("body", mp.body_mass, placed(eq, mp.body_cg),
                              np.diag(mp.body_inertia)), parts.pads)
    bodies = [body] + [RigidBody(n, mods[n].mass, pts[n], point_inertia(0.0, np.zeros(3)))
                       for n in (front, rear)] + parts.pads
    dofs = [Dof("body_heave", "body", "z"), Dof("body_pitch", "body", "ry"),
            Dof("front_heave", front, "z"), Dof("rear_heave", rear, "z")]
    if longitudinal:
        dofs = [Dof("body_surge", "body", "x"), dofs[0], dofs[1], Dof("front_surge", front, "x"),
                dofs[2], Dof("rear_surge", rear, "x"), dofs[3]]
    dofs += parts.dofs
    elements = parts.elements
    for i, (el, res) in enumerate(zip(eq.parts.magnets, eq.magnets, strict=True)):
        elements.append(SpringDamper(el.name, ElementKind.EDS, el.module, _array_point(eq, i),
                                     Z_AXIS, res.stiffness, res.damping, preload=res.force,
                                     gap=res.gap))
        if eds == "circuit":  # the array is the module's own spring: no chain to fold in
            parts.dynamics[el.name] = _array_dynamics(eq, i)
    for n in (front, rear):
        lk = mods[n].links
        link_force = sum(r.force for e, r in zip(eq.parts.magnets, eq.magnets, strict=True)
                         if e.module == n) - mods[n].mass * G0
        elements.append(SpringDamper(f"{n}-link-vertical", ElementKind.LINK_VERTICAL, "body",
                                     pts[n], Z_AXIS, lk.vertical_stiffness, lk.vertical_damping, n,
                                     pts[n], preload=link_force))
        if longitudinal:
            elements.append(SpringDamper(f"{n}-link-longitudinal", ElementKind.LINK_LONGITUDINAL,
                                         "body",
                                         pts[n], X_AXIS, lk.longitudinal_stiffness,
                                         lk.longitudinal_damping, n, pts[n]))
    drive = eq.design.drive
    loads: list[Load] = []
    rigid = 0
    if longitudinal and drive is not None and drive.mode == "coupled":
        assert drive.stiffness is not None and drive.damping is not None
        for n, s in _shares(eq).items():
            elements.append(SpringDamper(f"{n}-drive", ElementKind.DRIVE, n, pts[n], X_AXIS,
                                         s * drive.stiffness, s * drive.damping))
    elif longitudinal:
        loads = _drive_loads(eq, {front: front, rear: rear}, "body")
        rigid = 1
    return assemble(name, bodies, dofs, elements, loads, rigid, _operating_point(eq, eds),
                    geometric, dynamics=parts.dynamics, attached=parts.attached,
                    cushions=cushions or "quasi-static")


@register("7dof", "half vehicle: body surge/heave/pitch, front and rear module surge/heave")
def seven_dof(eq: Equilibrium, geometric: bool, cushions: str = "dynamic",
              eds: str = "quasi-static") -> LinearModel:
    """Body (mass without the modules, pitch inertia about its own CG) and the two magnet
    modules as point masses on vertical and longitudinal links (MODEL.md §7). Force-driven
    drive (default): the drive force acts on the modules at their array-track interface, its
    couple about the attachment reaching the body through the links (:func:`_drive_loads`),
    and the surge is a rigid mode;
    coupled: a spring-damper from each module to the guideway, ``front_share`` of the
    design's drive stiffness and damping to the front module and the rest to the rear, acting
    at the module's reference point (its couple about the attachment, were it at the
    interface height, would need the body's pitch in the spring's deformation: not modelled).
    Mounted pads add their heave freedoms after the seven (see :func:`_cushions`)."""
    return _half_vehicle(eq, geometric, longitudinal=True, cushions=cushions, name="7dof",
                         eds=eds)


@register("4dof", "OrcaPod form: body heave/pitch, front and rear module heave")
def four_dof(eq: Equilibrium, geometric: bool, cushions: str = "dynamic",
             eds: str = "quasi-static") -> LinearModel:
    """The 7-DOF view without its longitudinal freedoms (and the elements acting along them)
    and without the cushions: an EDS-only pod (MODEL.md §7, paper claim 7)."""
    return _half_vehicle(eq, geometric, longitudinal=False, cushions=None, name="4dof",
                         eds=eds)
