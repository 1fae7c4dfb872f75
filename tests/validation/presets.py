"""The built-in presets' equilibria, solved once per test session, and the design x view
cases the verification tests run over."""

from __future__ import annotations

from functools import cache

from podsim.api import explicit as load_explicit
from podsim.equilibrium import Equilibrium, solve

CASES = [(d, v) for d in ("industrial-pod-v1", "asymmetric-pod") for v in ("3dof", "7dof")]


@cache
def equilibrium(name: str) -> Equilibrium:
    return solve(load_explicit(name)[0])
