"""Structured multi-block blockMeshDict for an axisymmetric wedge (internal helper of axisym).

The meridian plane (x = radius r, y = height above the guideway) is cut by radial breaks
``r[0] < ... < r[nc]`` and height breaks ``y[0] < ... < y[nr]`` into a grid of blocks; a
set of (column, row) blocks is fluid, the rest is solid. Every fluid block is one hex; a block
face whose neighbour is solid or outside is a boundary face, named by a ``patch_of(col, row,
side)`` callback. The wedge is the 5-degree (default) slice between the planes
``z = -x tan(a/2)`` and ``z = +x tan(a/2)`` about the y axis (patches ``back``/``front``,
type ``wedge``): with x = r exactly, every face and volume of the wedge is the full
revolution's divided by :func:`revolution_factor` ``= pi / tan(a/2)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

Side = str  # "left" (r min), "right" (r max), "bottom" (y min), "top" (y max)
PatchOf = Callable[[int, int, Side], str]


def revolution_factor(angle_deg: float) -> float:
    """Full-revolution / wedge ratio of every area and volume, pi / tan(angle/2) [-]."""
    return math.pi / math.tan(math.radians(angle_deg) / 2.0)


@dataclass(frozen=True)
class BlockGrid:
    """Radial/height breaks, cells and simpleGrading per column/row, the fluid blocks."""

    r: tuple[float, ...]
    y: tuple[float, ...]
    nr: tuple[int, ...]
    ny: tuple[int, ...]
    fluid: frozenset[tuple[int, int]]
    gr: tuple[float, ...] = ()
    gy: tuple[float, ...] = ()
    angle: float = 5.0

    def __post_init__(self) -> None:
        if len(self.r) != len(self.nr) + 1 or len(self.y) != len(self.ny) + 1:
            raise ValueError("need one cell count per column/row")
        if any(b <= a for a, b in zip(self.r, self.r[1:], strict=False)) or any(
            b <= a for a, b in zip(self.y, self.y[1:], strict=False)
        ):
            raise ValueError(f"breaks must increase: r={self.r}, y={self.y}")
        if self.r[0] <= 0.0:
            raise ValueError("the wedge needs r[0] > 0 (no collapsed axis cells)")
        if min((*self.nr, *self.ny)) < 1:
            raise ValueError("every column/row needs >= 1 cell")

    @property
    def n_cells(self) -> int:
        return sum(self.nr[c] * self.ny[w] for c, w in self.fluid)

    def _grading(self, seq: tuple[float, ...], k: int) -> float:
        return seq[k] if seq else 1.0

    def _v(self, i: int, j: int, front: bool) -> int:
        return 2 * (j * len(self.r) + i) + int(front)

    def block_mesh_dict(self, patch_of: PatchOf, patch_types: Mapping[str, str]) -> str:
        """blockMeshDict text; ``patch_types`` maps every patch name to patch/wall/...."""
        t = math.tan(math.radians(self.angle) / 2.0)
        verts = [
            f"    ({x:.12g} {yy:.12g} {z * x * t:.12g})"
            for yy in self.y
            for x in self.r
            for z in (-1.0, 1.0)
        ]
        blocks: list[str] = []
        faces: dict[str, list[str]] = {}
        wedge: dict[str, list[str]] = {"back": [], "front": []}
        for c, w in sorted(self.fluid, key=lambda cw: (cw[1], cw[0])):
            v = [
                self._v(c, w, False),
                self._v(c + 1, w, False),
                self._v(c + 1, w + 1, False),
                self._v(c, w + 1, False),
            ]
            v += [k + 1 for k in v]
            gx, gy = self._grading(self.gr, c), self._grading(self.gy, w)
            blocks.append(
                f"    hex ({' '.join(map(str, v))}) ({self.nr[c]} {self.ny[w]} 1) "
                f"simpleGrading ({gx:g} {gy:g} 1)"
            )
            wedge["back"].append(f"({v[0]} {v[3]} {v[2]} {v[1]})")
            wedge["front"].append(f"({v[4]} {v[5]} {v[6]} {v[7]})")
            sides = {
                "left": ((c - 1, w), (v[0], v[4], v[7], v[3])),
                "right": ((c + 1, w), (v[1], v[2], v[6], v[5])),
                "bottom": ((c, w - 1), (v[0], v[1], v[5], v[4])),
                "top": ((c, w + 1), (v[3], v[7], v[6], v[2])),
            }
            for side, (nb, quad) in sides.items():
                if nb in self.fluid:
                    continue
                name = patch_of(c, w, side)
                faces.setdefault(name, []).append(f"({' '.join(map(str, quad))})")
        patches = []
        for name, quads in {**faces, **wedge}.items():
            kind = "wedge" if name in wedge else patch_types[name]
            patches.append(
                f"    {name}\n    {{\n        type {kind};\n        faces\n        (\n"
                + "\n".join(f"            {q}" for q in quads)
                + "\n        );\n    }"
            )
        return (
            "scale 1;\n\nvertices\n(\n" + "\n".join(verts) + "\n);\n\n"
            "blocks\n(\n" + "\n".join(blocks) + "\n);\n\nedges\n(\n);\n\n"
            "boundary\n(\n" + "\n".join(patches) + "\n);\n\nmergePatchPairs\n(\n);\n"
        )

    def patch_names(self, patch_of: PatchOf) -> list[str]:
        """Every boundary patch name that :meth:`block_mesh_dict` will write (plus wedges)."""
        names: list[str] = []
        for c, w in self.fluid:
            for side, nb in (
                ("left", (c - 1, w)),
                ("right", (c + 1, w)),
                ("bottom", (c, w - 1)),
                ("top", (c, w + 1)),
            ):
                if nb not in self.fluid:
                    name = patch_of(c, w, side)
                    if name not in names:
                        names.append(name)
        return [*names, "back", "front"]


def scaled(counts: Sequence[int], level: int) -> tuple[int, ...]:
    """Cell counts refined by 2**(level - 1) (level 1 = the base mesh)."""
    if level < 1:
        raise ValueError(f"mesh level must be >= 1, got {level}")
    return tuple(n * 2 ** (level - 1) for n in counts)
