"""How hard can the pod brake before its nose cushions touch down, and what helps?

For each height of the magnet-module links (the drive and brake force acts there, so its
offset below the CG sets the pitch moment m a h) and each braking profile, prints the largest
mean deceleration over 10 s that keeps every gap open. The model is linear, so one run per
case gives the limit exactly (``touchdown_free_mean_accel_m_s2``). Public API only.

These are limits of the linear model, and upper bounds: the plenum cushion softens as its gap
closes, so with the force law kept (``podsim simulate --nonlinear``) the nose comes down
sooner; see docs/maneuvers.md.
"""

from __future__ import annotations

import podsim
from podsim.analysis.simulation import entry

G = 9.80665


def main() -> None:
    design = podsim.size(podsim.load("industrial-pod"))
    cg_z = design.body.cg.z
    kinds = ("constant", "linear", "scurve")
    print(f"CG height {cg_z:.3f} m; touchdown-free mean deceleration [g] over 10 s")
    print(f"{'link z [m]':>10} {'h [m]':>7} " + " ".join(f"{k:>9}" for k in kinds))
    for z in (0.3, 0.6, 0.9):
        variant = design.replace({"modules[0].z": z, "modules[1].z": z})
        model = podsim.linear_model(variant, "7dof")
        limits = []
        for kind in kinds:
            profile = podsim.maneuvers.standard(kind, 0.5 * G, 10.0, braking=True)
            found = entry(podsim.simulate(model, profile, t_end=15.0), profile)
            safe = found.touchdown_free_mean_accel
            limits.append(f"{safe / G:9.3f}" if safe is not None else f"{'none':>9}")
        print(f"{z:10.2f} {cg_z - z:7.3f} " + " ".join(limits))


if __name__ == "__main__":
    main()
