"""The written-out physical constants against scipy's CODATA tables."""

from __future__ import annotations

import pytest
from scipy import constants as sc

from podsim.core.constants import G0, MU0


def test_standard_gravity_is_exact() -> None:
    assert G0 == sc.g == 9.80665  # defined exactly (CGPM 1901)


def test_vacuum_permeability_is_codata() -> None:
    # CODATA 2018 and 2022 differ by 7e-10 relative (mu0 is measured since the 2019 SI);
    # either table is within 1e-9.
    assert pytest.approx(sc.mu_0, rel=1e-9) == MU0
