"""How far forward can the CG move before the nose cushions touch down?

Moves the CG of the built-in industrial pod forward in steps and prints the static trim and
the smallest cushion gap at each step, using only the public API.
"""

from __future__ import annotations

import podsim
from podsim.core.errors import SolverError


def main() -> None:
    design = podsim.size(podsim.load("industrial-pod"))
    x0 = design.body.cg.x
    print(f"{'CG shift [m]':>12} {'pitch [urad]':>13} {'min gap [mm]':>13} {'EDS share':>10}")
    for shift in (0.0, 0.05, 0.10, 0.15, 0.20, 0.25):
        variant = design.replace({"body.cg.x": x0 + shift})
        try:
            eq = podsim.solve_equilibrium(variant)
        except SolverError as exc:
            print(f"{shift:12.2f}  no equilibrium: {exc}")
            break
        gap = min(c.gap for c in eq.cushions)
        print(f"{shift:12.2f} {eq.pitch * 1e6:13.2f} {gap * 1e3:13.4f} "
              f"{eq.eds_load_share:10.4f}")


if __name__ == "__main__":
    main()
