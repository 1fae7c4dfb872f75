"""Reduced-order air-cushion force laws (MODEL.md §3a; cushion.md Part A).

Two pad types share one interface, ``evaluate(p_supply, gap, ambient) -> CushionState``:

* :class:`PlenumCushion` - the source paper's cushion: a series network of compressible
  restrictions (inlet channel -> body plenum -> lateral slot around the plate -> cavity under
  the plate -> edge leak through the air gap) feeding two lumped volumes (cushion.md A1').
* :class:`ThinFilmPad` - an aerostatic thin-film pad (Hyperloop Alpha's skis): restrictor into a
  recess, then an isothermal compressible viscous radial film with first-order slip and a choked
  exit closure (cushion.md A2).

Conventions (MODEL.md §1 with the sign fix noted below)
-------------------------------------------------------
* SI units; pressures absolute unless called gauge (= p - p_a).
* z is up (ISO 8855) and the cushion gap is ``h = h0 + dz``: the gap grows when the body rises.
  (MODEL.md §1 writes ``h0 - dz``, which contradicts its own "shrinks when the body moves
  down" with z up; podsim uses ``h0 + dz``.)
* The lift F is the net vertical force on the pad [N], positive up.
* Stiffness ``k = -dF/dh`` [N/m], positive for a stable cushion.
* Damping ``c`` [N s/m] is the coefficient of the force opposing the gap rate:
  ``dF = -k dh - c dh/dt``; ``c > 0`` is dissipative.
"""

from podsim.forces.cushion_state import GAP_RANGE, CushionState, ValidityRule
from podsim.forces.plenum import PlenumCushion
from podsim.forces.thinfilm import RestrictorKind, ThinFilmPad

__all__ = [
    "GAP_RANGE",
    "CushionState",
    "PlenumCushion",
    "RestrictorKind",
    "ThinFilmPad",
    "ValidityRule",
]
