"""Shape geometry, input errors and the shape-study plumbing (podsim.film.shapes, issue 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.cfd.studies.shapestudy import StudyPoint, plenum_lift, richardson, run_study
from podsim.cli.cfd_shapes import shapes
from podsim.core.errors import ArgumentError, DesignError
from podsim.film.reynolds import FilmGrid, Orifice, solve_fed, solve_film
from podsim.film.shapes import make_shape, shape_names
from podsim.forces.gas import Ambient

AREA = math.pi * 0.4**2
NAMES = shape_names()


def _shoelace(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]))


def _dense(poly: np.ndarray, n: int = 400) -> np.ndarray:
    """Points along every edge of the outline (polygons have only their vertices)."""
    t = np.linspace(0.0, 1.0, n, endpoint=False)[None, :, None]
    a, b = poly[:-1, None, :], poly[1:, None, :]
    return np.asarray((a + t * (b - a)).reshape(-1, 2))


def test_ten_shapes_circle_first() -> None:
    assert len(NAMES) == 10 and NAMES[0] == "circle"


@pytest.mark.parametrize("name", NAMES)
def test_area_perimeter_outline(name: str) -> None:
    """Closed-form area/perimeter against the outline polygon (4000 points: chord error of the
    arcs ~ (2 pi/4000)^2/6 ~ 4e-7 relative)."""
    s = make_shape(name, AREA)
    assert s.area == pytest.approx(AREA, rel=1e-12)
    poly = s.outline(4000)
    assert np.allclose(poly[0], poly[-1])
    assert _shoelace(poly) == pytest.approx(AREA, rel=1e-5)  # counter-clockwise
    length = float(np.hypot(*np.diff(poly, axis=0).T).sum())
    assert length == pytest.approx(s.perimeter, rel=1e-5)


@pytest.mark.parametrize("name", NAMES)
def test_signed_distance(name: str) -> None:
    """phi = 0 on the outline, < 0 at the centre (= -inner radius), |grad phi| = 1, and the
    inner radius is the nearest outline point's distance."""
    s = make_shape(name, AREA)
    outline = s.outline(2000)
    poly = _dense(outline, 2000 if len(outline) < 10 else 2)
    # On the outline (chords of the arcs bulge inwards by ~ r (2 pi/2000)^2/8 ~ 1e-6 r).
    assert np.abs(s.signed_distance(poly[:, 0], poly[:, 1])).max() < 2e-5 * s.inner_radius
    r = np.hypot(poly[:, 0], poly[:, 1])
    assert s.inner_radius == pytest.approx(r.min(), rel=2e-5)
    rng = np.random.default_rng(6)
    half_x, half_y = s.half_extent
    x = rng.uniform(-1.3 * half_x, 1.3 * half_x, 3000)
    y = rng.uniform(-1.3 * half_y, 1.3 * half_y, 3000)
    e = 1e-7
    gx = (s.signed_distance(x + e, y) - s.signed_distance(x - e, y)) / (2 * e)
    gy = (s.signed_distance(x, y + e) - s.signed_distance(x, y - e)) / (2 * e)
    grad = np.hypot(gx, gy)
    # Points on the medial axis (kinks of phi) may give |grad| < 1 by the central difference.
    assert np.mean(np.abs(grad - 1.0) < 1e-5) > 0.98
    assert np.all(s.contains(x, y) == (s.signed_distance(x, y) < 0.0))
    # Distance outside never exceeds the distance to any outline point.
    out = ~s.contains(x, y)
    near = np.min(np.hypot(x[out, None] - poly[None, :, 0], y[out, None] - poly[None, :, 1]),
                  axis=1)
    assert np.all(s.signed_distance(x[out], y[out]) <= near + 1e-12)


def test_isoperimetric_extremes() -> None:
    """At equal area the disc has the least perimeter and the largest inner radius."""
    shapes_ = [make_shape(n, AREA) for n in NAMES]
    circle = shapes_[0]
    assert all(s.perimeter > circle.perimeter for s in shapes_[1:])
    assert all(s.inner_radius < circle.inner_radius for s in shapes_[1:])
    assert circle.perimeter == pytest.approx(2 * math.sqrt(math.pi * AREA))


def test_grid_area_fractions_second_order() -> None:
    """Sum of cut-cell area fractions reproduces the area; staircase error is larger."""
    s = make_shape("triangle", AREA)
    cut = FilmGrid.build(s, 0.02, 100)
    stair = FilmGrid.build(s, 0.02, 100, boundary="staircase")
    a_cut = cut.fraction.sum() * cut.spacing**2
    a_stair = stair.fraction.sum() * stair.spacing**2
    assert abs(a_cut / AREA - 1) < 1e-3
    assert abs(a_cut / AREA - 1) < abs(a_stair / AREA - 1)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: make_shape("pentagon", AREA), "shape"),
        (lambda: make_shape("circle", -1.0), "area"),
        (lambda: FilmGrid.build(make_shape("circle", AREA), 0.5, 100), "recess_radius"),
        (lambda: FilmGrid.build(make_shape("circle", AREA), 0.02, 4), "cells"),
        (lambda: FilmGrid.build(make_shape("circle", AREA), 0.02, 50, boundary="x"), "boundary"),
    ],
)
def test_bad_geometry_is_argument_error(call: object, field: str) -> None:
    with pytest.raises(ArgumentError) as exc:
        call()  # type: ignore[operator]
    problem = exc.value.problems[0]
    assert problem.field == field
    assert problem.rule


@pytest.fixture(scope="module")
def grid() -> FilmGrid:
    return FilmGrid.build(make_shape("square", AREA), 0.02, 40)


@pytest.mark.parametrize(
    ("kwargs", "field", "value"),
    [
        ({"gap": 0.0, "recess_pressure": 3000.0}, "gap", 0.0),
        ({"gap": 5e-4, "recess_pressure": -3000.0}, "recess_pressure", -3000.0),
        ({"gap": 5e-4, "recess_pressure": 900.0}, "recess_pressure", 900.0),
    ],
)
def test_bad_film_input(grid: FilmGrid, kwargs: dict[str, float], field: str,
                        value: float) -> None:
    with pytest.raises(ArgumentError) as exc:
        solve_film(grid, ambient=Ambient(1000.0), **kwargs)
    assert exc.value.problems[0].field == field
    assert exc.value.problems[0].value == value
    assert "must" in exc.value.problems[0].rule


def test_bad_fed_input(grid: FilmGrid) -> None:
    with pytest.raises(ArgumentError, match="supply_pressure"):
        solve_fed(grid, gap=1e-3, supply_pressure=0.0, orifice=Orifice(0.01), ambient=Ambient())
    with pytest.raises(ArgumentError, match=r"orifice\.diameter"):
        Orifice(-0.01)
    with pytest.raises(ArgumentError, match=r"orifice\.discharge"):
        Orifice(0.01, 1.5)


def test_study_point_and_names() -> None:
    with pytest.raises(DesignError, match="pressure"):
        StudyPoint("x", AREA, -5.0, 1e-3, 100.0, 293.15, 0.02, "recess", False, True, 40)
    pt = StudyPoint("x", AREA, 3000.0, 5e-4, 1000.0, 293.15, 0.02, "recess", False, True, 40)
    with pytest.raises(ArgumentError, match="shape = 'blob': must be one of 'circle'"):
        run_study(pt, shapes=["circle", "blob"])


def test_cli_bad_pressure() -> None:
    with pytest.raises(ArgumentError) as exc:
        shapes(pressure="-5 kPa", point="design")
    assert exc.value.problems[0].field == "--pressure"
    with pytest.raises(ArgumentError, match="--gap"):
        shapes(gap="3 kg", point="design")
    with pytest.raises(ArgumentError, match="--point"):
        shapes(point="everything")


def test_plenum_equivalence() -> None:
    """Perimeter ratio 1 gives the circular cushion itself; a longer edge leaks more."""
    from podsim.forces.plenum import PlenumCushion

    params = {"body_radius": 0.6, "plate_radius": 0.55, "lateral_gap": 3e-3,
              "inlet_diameter": 0.12, "body_depth": 0.01, "cavity_depth": 1e-3}
    amb = Ambient()
    direct = PlenumCushion(**params).evaluate(9600.0, 1e-3, amb)  # type: ignore[arg-type]
    same = plenum_lift(params, 1.0, 9600.0, 1e-3, amb)
    assert same["lift"] == pytest.approx(float(direct.lift), rel=1e-12)
    longer = plenum_lift(params, 1.128, 9600.0, 1e-3, amb)
    assert longer["lift"] < same["lift"] and longer["mass_flow"] > same["mass_flow"] * 0.99


def test_richardson_recovers_known_order() -> None:
    h = [1.0, 2.0 / 3.0, 0.5]
    f = [3.0 + 0.7 * x**2 for x in h]
    est = richardson(f, h)
    assert est["order"] == pytest.approx(2.0, rel=1e-6)
    assert est["estimate"] == pytest.approx(3.0, rel=1e-10)
