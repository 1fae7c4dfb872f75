"""How the pod's modes change with speed, from standstill-like speeds to cruise.

The Inductrack lift grows with speed (Post: v^2 / (v^2 + v_t^2)) and its damping changes sign
at the transition speed v_t (positive below, negative above; MODEL.md §4). The cushions take
the load the magnets do not, which moves the body modes; the module modes keep the damping of
their links (about 20 % of critical), which dwarfs the EDS term. Uses only the public API.
"""

from __future__ import annotations

import podsim
from podsim.core.errors import DesignError, SolverError


def main() -> None:
    design = podsim.size(podsim.load("industrial-pod"))
    print(f"{'speed [m/s]':>11} {'EDS share':>9} {'c_EDS [N s/m]':>13} "
          f"{'heave-pitch [Hz]':>17} {'front module [Hz]':>18} {'zeta':>7}")
    for speed in (10.0, 20.0, 50.0, 100.0, 200.0, design.operating.speed):
        try:
            eq = podsim.solve_equilibrium(design.replace({"operating.speed": speed}))
        except (DesignError, SolverError) as exc:
            reason = exc.problems[0].rule if isinstance(exc, DesignError) else str(exc)
            print(f"{speed:11.1f}  no equilibrium: {reason}")
            continue
        result = podsim.modes(podsim.linear_model(eq, "7dof"))
        body = [m for m in result.modes if "heave–pitch" in m.description]
        front = max(result.modes, key=lambda m: m.energy["front_heave"])
        share = eq.eds_load_share
        print(f"{speed:11.1f} {share:9.3f} {eq.magnets[0].damping:13.4g} "
              f"{' / '.join(f'{m.frequency_hz:.3f}' for m in body):>17} "
              f"{front.frequency_hz:18.3f} {front.damping_ratio:7.4f}")


if __name__ == "__main__":
    main()
