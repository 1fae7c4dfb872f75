"""Pad planforms of equal area for the cushion shape study (cushion.md A4).

Every shape is centred on its centroid (the feed point) at the origin, long axis along x. SI
units (m, m^2). Each shape gives its area, perimeter, inner radius (distance from the centroid to
the nearest edge = radius of the largest inscribed circle about the feed), an exact signed
distance ``phi(x, y)`` (negative inside, zero on the edge, Euclidean distance outside and inside)
and a closed polygon outline.

The paper's ten shapes (circle, equilateral triangle, ellipse, rectangle, square,
circle-rectangle and circle-square ovals, hexagon, filleted squares with two radii) are named in
the paper only; their proportions are not published (cushion.md: UNCONFIRMED). podsim's choices,
stated once here and in :data:`SHAPES`:

* ellipse and rectangle 2:1 (as cushion.md A4);
* circle-square oval: a square of side 2r with semicircles on two opposite sides (stadium,
  straight part 2r, overall 2:1);
* circle-rectangle oval: a 2:1 rectangle (4r x 2r) with semicircular ends (stadium, 3:1);
* filleted squares: corner radius 25 % and 50 % of the half side.

References: Polya & Szego, *Isoperimetric Inequalities in Mathematical Physics* (1951) for
perimeter and inner/conformal radius of the disc being extremal at equal area; cushion.md A4.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import ellipe

from podsim.core import checks

FloatArray = NDArray[np.float64]

__all__ = [
    "SHAPES",
    "Shape",
    "cell_area_fraction",
    "make_shape",
    "segment_crossing",
    "shape_names",
]


def _xy(x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    xa, ya = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
    return xa, ya


def _segment_distance(
    x: FloatArray, y: FloatArray, a: tuple[float, float], b: tuple[float, float]
) -> FloatArray:
    """Euclidean distance from points to the segment a-b."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = np.clip(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.asarray(np.hypot(x - ax - t * dx, y - ay - t * dy), dtype=np.float64)


@dataclass(frozen=True)
class Shape:
    """A convex pad planform centred on its centroid.

    Attributes
    ----------
    name : str
        Registry name (see :data:`SHAPES`).
    kind : str
        Geometric family: "circle", "polygon", "ellipse", "stadium" or "rounded-box".
    params : tuple of float
        Family parameters [m]: circle (R,); polygon (circumradius, n_sides) with a vertex
        pointing along -x for the triangle, flat sides top/bottom for the hexagon;
        ellipse (a, b); stadium (r, half straight length); rounded-box (half length, half
        width, corner radius).
    """

    name: str
    kind: str
    params: tuple[float, ...]

    # geometry -----------------------------------------------------------------------------
    def _vertices(self) -> FloatArray:
        rc, n = self.params[0], int(self.params[1])
        start = math.pi if n == 3 else 0.0
        ang = start + 2.0 * math.pi * np.arange(n) / n
        return np.stack([rc * np.cos(ang), rc * np.sin(ang)], axis=1)

    @property
    def area(self) -> float:
        """Planform area [m^2]."""
        p = self.params
        if self.kind == "circle":
            return math.pi * p[0] ** 2
        if self.kind == "polygon":
            n = int(p[1])
            return 0.5 * n * p[0] ** 2 * math.sin(2.0 * math.pi / n)
        if self.kind == "ellipse":
            return math.pi * p[0] * p[1]
        if self.kind == "stadium":
            return math.pi * p[0] ** 2 + 4.0 * p[0] * p[1]
        return 4.0 * p[0] * p[1] - (4.0 - math.pi) * p[2] ** 2

    @property
    def perimeter(self) -> float:
        """Edge length L [m]; the ellipse uses the complete elliptic integral 4 a E(1 - b^2/a^2)."""
        p = self.params
        if self.kind == "circle":
            return 2.0 * math.pi * p[0]
        if self.kind == "polygon":
            n = int(p[1])
            return 2.0 * n * p[0] * math.sin(math.pi / n)
        if self.kind == "ellipse":
            return 4.0 * p[0] * float(ellipe(1.0 - (p[1] / p[0]) ** 2))
        if self.kind == "stadium":
            return 2.0 * math.pi * p[0] + 4.0 * p[1]
        return 4.0 * (p[0] + p[1]) - (8.0 - 2.0 * math.pi) * p[2]

    @property
    def inner_radius(self) -> float:
        """Distance from the centroid (feed) to the nearest edge [m]."""
        return float(-self.signed_distance(0.0, 0.0))

    @property
    def half_extent(self) -> tuple[float, float]:
        """Half widths (X, Y) of the bounding box [m]."""
        p = self.params
        if self.kind == "circle":
            return p[0], p[0]
        if self.kind == "polygon":
            v = self._vertices()
            return float(np.abs(v[:, 0]).max()), float(np.abs(v[:, 1]).max())
        if self.kind == "ellipse":
            return p[0], p[1]
        if self.kind == "stadium":
            return p[0] + p[1], p[0]
        return p[0], p[1]

    def signed_distance(self, x: ArrayLike, y: ArrayLike) -> FloatArray:
        """Exact signed Euclidean distance to the edge [m]: < 0 inside, > 0 outside."""
        xa, ya = _xy(x, y)
        p = self.params
        if self.kind == "circle":
            return np.asarray(np.hypot(xa, ya) - p[0], dtype=np.float64)
        if self.kind == "polygon":
            return self._polygon_distance(xa, ya)
        if self.kind == "ellipse":
            return _ellipse_distance(xa, ya, p[0], p[1])
        if self.kind == "stadium":
            d = _segment_distance(xa, ya, (-p[1], 0.0), (p[1], 0.0))
            return np.asarray(d - p[0], dtype=np.float64)
        # rounded box (Quilez): q = |p| - (half sizes - r)
        qx = np.abs(xa) - (p[0] - p[2])
        qy = np.abs(ya) - (p[1] - p[2])
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        inside = np.minimum(np.maximum(qx, qy), 0.0)
        return np.asarray(outside + inside - p[2], dtype=np.float64)

    def _polygon_distance(self, x: FloatArray, y: FloatArray) -> FloatArray:
        v = self._vertices()
        n = len(v)
        line = np.full(x.shape, -np.inf)
        seg = np.full(x.shape, np.inf)
        for i in range(n):
            a, b = v[i], v[(i + 1) % n]
            ex, ey = b - a
            length = math.hypot(ex, ey)
            nx, ny = ey / length, -ex / length  # outward for counter-clockwise vertices
            line = np.maximum(line, (x - a[0]) * nx + (y - a[1]) * ny)
            seg = np.minimum(seg, _segment_distance(x, y, (a[0], a[1]), (b[0], b[1])))
        return np.asarray(np.where(line <= 0.0, line, seg), dtype=np.float64)

    def contains(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.bool_]:
        """True where (x, y) lies inside the planform (boundary excluded)."""
        return np.asarray(self.signed_distance(x, y) < 0.0)

    def outline(self, n: int = 256) -> FloatArray:
        """Closed polygon (n + 1, 2) [m] along the edge, counter-clockwise, last = first.

        Polygons return their vertices; curved shapes ``n`` points (arcs sampled by angle).
        """
        p = self.params
        if self.kind == "polygon":
            v = self._vertices()
            return np.vstack([v, v[:1]])
        if self.kind == "rounded-box" and p[2] == 0.0:
            a, b = p[0], p[1]
            v = np.array([[a, b], [-a, b], [-a, -b], [a, -b], [a, b]])
            return np.asarray(v, dtype=np.float64)
        t = 2.0 * math.pi * np.arange(n) / n
        if self.kind == "circle":
            pts = np.stack([p[0] * np.cos(t), p[0] * np.sin(t)], axis=1)
        elif self.kind == "ellipse":
            pts = np.stack([p[0] * np.cos(t), p[1] * np.sin(t)], axis=1)
        else:
            # Arc centres: stadium (+-l, 0); rounded box (+-(a - r), +-(b - r)).
            if self.kind == "stadium":
                r, cx, cy = p[0], p[1], 0.0
            else:
                r, cx, cy = p[2], p[0] - p[2], p[1] - p[2]
            c, s = np.cos(t), np.sin(t)
            pts = np.stack([r * c + np.sign(c) * cx, r * s + np.sign(s) * cy], axis=1)
        return np.vstack([pts, pts[:1]])


def _ellipse_distance(x: FloatArray, y: FloatArray, a: float, b: float) -> FloatArray:
    """Signed distance to the ellipse (x/a)^2 + (y/b)^2 = 1, a >= b (Eberly's bisection).

    The nearest point (a cos t, b sin t) of a point (u, v) in the first quadrant satisfies
    ``(a^2 - b^2) cos t sin t = a u sin t - b v cos t``; bisection on t in [0, pi/2] (60 steps,
    machine precision) - vectorised over points.
    """
    u, v = np.abs(x), np.abs(y)
    lo = np.zeros_like(u)
    hi = np.full_like(u, 0.5 * math.pi)
    c2 = a * a - b * b
    for _ in range(60):
        t = 0.5 * (lo + hi)
        g = c2 * np.cos(t) * np.sin(t) - a * u * np.sin(t) + b * v * np.cos(t)
        pos = g > 0.0  # g decreases from b v >= 0 at t = 0 to -a u <= 0 at pi/2
        lo = np.where(pos, t, lo)
        hi = np.where(pos, hi, t)
    t = 0.5 * (lo + hi)
    d = np.hypot(u - a * np.cos(t), v - b * np.sin(t))
    inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
    return np.asarray(np.where(inside, -d, d), dtype=np.float64)


# ------------------------------------------------------------------------------------------
# Cut-cell geometry helpers (podsim.film.reynolds)
# ------------------------------------------------------------------------------------------
def segment_crossing(
    phi: Callable[[FloatArray, FloatArray], FloatArray],
    xa: FloatArray, ya: FloatArray, xb: FloatArray, yb: FloatArray,
) -> FloatArray:
    """Fraction t in (0, 1] along a->b where phi changes sign (phi(a) < 0 <= phi(b)).

    Vectorised bisection, 48 halvings (t to 4e-15); used to place cut-cell boundaries.
    """
    lo = np.zeros_like(xa)
    hi = np.ones_like(xa)
    for _ in range(48):
        t = 0.5 * (lo + hi)
        inside = phi(xa + t * (xb - xa), ya + t * (yb - ya)) < 0.0
        lo = np.where(inside, t, lo)
        hi = np.where(inside, hi, t)
    return 0.5 * (lo + hi)


def cell_area_fraction(phi: FloatArray, nx: FloatArray, ny: FloatArray, d: float) -> FloatArray:
    """Area fraction of a d x d cell with {phi < 0}, the boundary taken as a straight line.

    ``A = [R(s + (a+b)/2) - R(s + (a-b)/2) - R(s - (a-b)/2) + R(s - (a+b)/2)] / (2 a b)``,
    R(t) = max(t, 0)^2, s = -phi/d, (a, b) = |normal| components (a b -> 0: linear limit).
    """
    s = -phi / d
    a = np.maximum(np.abs(nx), np.abs(ny))
    b = np.minimum(np.abs(nx), np.abs(ny))
    b = np.maximum(b, 1e-6)

    def r2(t: FloatArray) -> FloatArray:
        return np.asarray(np.maximum(t, 0.0) ** 2, dtype=np.float64)

    frac = (r2(s + 0.5 * (a + b)) - r2(s + 0.5 * (a - b)) - r2(s - 0.5 * (a - b)))
    frac = (frac + r2(s - 0.5 * (a + b))) / (2.0 * a * b)
    return np.asarray(np.clip(frac, 0.0, 1.0), dtype=np.float64)


# ------------------------------------------------------------------------------------------
# The ten shapes, each scaled to a given area
# ------------------------------------------------------------------------------------------
def _circle(area: float) -> Shape:
    return Shape("circle", "circle", (math.sqrt(area / math.pi),))


def _polygon(name: str, n: int) -> Callable[[float], Shape]:
    def make(area: float) -> Shape:
        rc = math.sqrt(2.0 * area / (n * math.sin(2.0 * math.pi / n)))
        return Shape(name, "polygon", (rc, float(n)))

    return make


def _ellipse(area: float) -> Shape:
    a = math.sqrt(2.0 * area / math.pi)
    return Shape("ellipse", "ellipse", (a, 0.5 * a))


def _box(name: str, aspect: float, fillet: float) -> Callable[[float], Shape]:
    """Rounded box, half sizes (aspect w, w), corner radius ``fillet`` x w."""

    def make(area: float) -> Shape:
        w = math.sqrt(area / (4.0 * aspect - (4.0 - math.pi) * fillet**2))
        return Shape(name, "rounded-box", (aspect * w, w, fillet * w))

    return make


def _stadium(name: str, straight_over_r: float) -> Callable[[float], Shape]:
    """Stadium of end radius r and straight part ``straight_over_r`` x r."""

    def make(area: float) -> Shape:
        r = math.sqrt(area / (math.pi + 2.0 * straight_over_r))
        return Shape(name, "stadium", (r, 0.5 * straight_over_r * r))

    return make


#: name -> (factory(area) -> Shape, description)
SHAPES: dict[str, tuple[Callable[[float], Shape], str]] = {
    "circle": (_circle, "disc"),
    "triangle": (_polygon("triangle", 3), "equilateral triangle"),
    "ellipse": (_ellipse, "ellipse, axes 2:1"),
    "rectangle": (_box("rectangle", 2.0, 0.0), "rectangle 2:1"),
    "square": (_box("square", 1.0, 0.0), "square"),
    "circle-rectangle-oval": (
        _stadium("circle-rectangle-oval", 4.0),
        "2:1 rectangle with semicircular ends (stadium 3:1)",
    ),
    "circle-square-oval": (
        _stadium("circle-square-oval", 2.0),
        "square with semicircles on two opposite sides (stadium 2:1)",
    ),
    "hexagon": (_polygon("hexagon", 6), "regular hexagon"),
    "filleted-square-25": (
        _box("filleted-square-25", 1.0, 0.25),
        "square, corner radius 25 % of the half side",
    ),
    "filleted-square-50": (
        _box("filleted-square-50", 1.0, 0.5),
        "square, corner radius 50 % of the half side",
    ),
}


def shape_names() -> list[str]:
    """The ten registry names, circle first."""
    return list(SHAPES)


def make_shape(name: str, area: float, *, field: str = "shape") -> Shape:
    """Shape ``name`` scaled to planform ``area`` [m^2].

    Raises
    ------
    ArgumentError
        Unknown name, or an area that is not a finite positive number; the problem names
        ``field`` (``area`` for the area), the value and the rule.
    """
    checks.one_of(field, name, SHAPES)
    return SHAPES[name][0](checks.number("area", area, "m^2", above=0.0))
