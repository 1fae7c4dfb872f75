"""Every pad law's dynamic stiffness and state-space realisation: one interface, its limits,
its argument checks; the cushion option of the linear models and the façade."""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.core.errors import ArgumentError
from podsim.forces.cushion import PlenumCushion, ThinFilmPad
from podsim.forces.cushion_map import CushionMap
from podsim.forces.cushion_state import PadDynamics, spring_damper_dynamics
from podsim.forces.gas import Ambient

AMB = Ambient()
PLENUM = PlenumCushion(body_radius=0.6, plate_radius=0.55, lateral_gap=0.003,
                       inlet_diameter=0.06, body_depth=0.01, cavity_depth=0.001)
FILM = ThinFilmPad(0.4, 0.02, "orifice", restrictor_diameter=2e-3)
S = np.array([0.0, 1j, 30j, -2.0 + 100j, 1e4j])


def _map() -> CushionMap:
    ps, hh = np.meshgrid(np.linspace(10e3, 20e3, 5), np.linspace(0.5e-3, 1.3e-3, 6),
                         indexing="ij")
    return CushionMap.fit(ps, hh, PLENUM.evaluate(ps, hh, AMB).lift, ambient_pressure=100.0,
                          degree=2)


def test_thin_film_is_its_stiffness_plus_its_squeeze_damping() -> None:
    """No volume states: K(s) = k + c s exactly, with evaluate's k and squeeze-film c."""
    st = FILM.evaluate(10e3, 1e-3, AMB)
    k = FILM.dynamic_stiffness(10e3, 1e-3, AMB, S)
    np.testing.assert_array_equal(k, st.stiffness + st.damping * S)
    dyn = FILM.state_space(10e3, 1e-3, AMB)
    assert dyn.size == 0 and dyn.D == float(st.stiffness) and dyn.c == float(st.damping)
    np.testing.assert_allclose(dyn.stiffness(S), k, rtol=1e-15)


def test_map_uses_the_damping_it_is_given() -> None:
    m = _map()
    k0 = float(m.stiffness(15e3, 1e-3))
    k = m.dynamic_stiffness(15e3, 1e-3, AMB, S, damping=500.0)
    np.testing.assert_allclose(k, k0 + 500.0 * S, rtol=1e-15)
    assert np.all(np.isnan(m.dynamic_stiffness(15e3, 1e-3, AMB, 1j)))  # no damping model
    dyn = m.state_space(15e3, 1e-3, AMB, damping=500.0)
    assert dyn.size == 0 and dyn.D == pytest.approx(k0, rel=1e-15) and dyn.c == 500.0


def test_plenum_realisation_limits() -> None:
    """K(0) is the static stiffness; K(s) - D -> 0 as s -> infinity (strictly proper part),
    and the states are stable (the network's poles are real and negative)."""
    dyn = PLENUM.state_space(13e3, 1e-3, AMB)
    st = PLENUM.evaluate(13e3, 1e-3, AMB)
    assert dyn.labels == ("body_pressure", "cavity_pressure") and dyn.c == 0.0
    assert dyn.stiffness(0.0).real == pytest.approx(float(st.stiffness), rel=1e-12)
    big = 1e9j
    assert abs(dyn.stiffness(big) - dyn.D) <= 1e-5 * abs(dyn.D)
    poles = np.linalg.eigvals(dyn.A)
    assert np.all(poles.real < 0) and np.all(poles.imag == 0)
    assert -1 / poles.real.max() == pytest.approx(float(st.indicators["pressure_time_constant"]),
                                                  rel=1e-10)


@pytest.mark.parametrize("law", ["plenum", "film", "map"])
def test_non_finite_s_is_refused_naming_s(law: str) -> None:
    with pytest.raises(ArgumentError, match=r"\bs\b.*must be finite"):
        if law == "plenum":
            PLENUM.dynamic_stiffness(13e3, 1e-3, AMB, [1j, math.inf])
        elif law == "film":
            FILM.dynamic_stiffness(10e3, 1e-3, AMB, complex(math.nan, 1.0))
        else:
            _map().dynamic_stiffness(15e3, 1e-3, AMB, math.inf, damping=1.0)


def test_state_space_wants_one_operating_point() -> None:
    with pytest.raises(ArgumentError, match="scalars"):
        PLENUM.state_space(np.array([12e3, 13e3]), 1e-3, AMB)  # type: ignore[arg-type]


def test_spring_damper_dynamics_is_k_plus_cs() -> None:
    dyn: PadDynamics = spring_damper_dynamics(2e6, 4e4)
    np.testing.assert_array_equal(dyn.stiffness(S), 2e6 + 4e4 * S)


def test_cushion_option_is_checked() -> None:
    from podsim import api
    from podsim.models.views import build

    eq = api.solve_equilibrium("industrial-pod-v1")
    with pytest.raises(ArgumentError, match="cushions"):
        build(eq, "3dof", cushions="static")
    with pytest.raises(ArgumentError, match="cushions"):
        api.modes(eq, cushions="slow")
    with pytest.raises(ArgumentError, match="fixed by the model"):
        api.modes(build(eq, "3dof"), cushions="quasi-static")
    both = api.modes(eq, "3dof", cushions="both")
    assert both.cushions == "dynamic" and both.quasi_static is not None
    assert both.quasi_static.cushions == "quasi-static"
    rows = both.comparison()
    assert [r["number"] for r in rows] == [1, 2, 3]
    assert "quasi-static_damping_ratio" in rows[0] and "internal_modes" in both.to_dict()
