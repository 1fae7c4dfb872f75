"""Figures of a sweep: each renders a PNG of a sane size from a synthetic store Dataset (seeded,
with failed, pending and NaN points and a measure over an extra dimension), draws what it is
given where it should, and refuses bad arguments with a message naming them.

The synthetic sweep is a cushion-like toy: two gap/pressure parameters and a diameter, a power
(W), a margin (ratio) that decides feasibility and mode frequencies over ("point", "mode").
"""

from __future__ import annotations

import io
import subprocess
import sys
from collections.abc import Callable

import numpy as np
import pytest
import xarray as xr
from matplotlib.image import imread

from podsim.core.errors import ArgumentError
from podsim.fitness.verdict import SHOWN_UNITS
from podsim.report import sweep_figures as F
from podsim.report.html import png_size

COLUMNS = ["cushion_gap", "supply_pressure", "pad_diameter", "power", "gap_margin"]


def sweep(n: int = 200, seed: int = 1, grid: bool = False) -> tuple[xr.Dataset, np.ndarray]:
    """A store-shaped Dataset: every 17th point failed, the last three pending, point 4's
    margin NaN although done."""
    rng = np.random.default_rng(seed)
    if grid:
        g, p = np.meshgrid(np.linspace(0.5e-3, 2.0e-3, 8), np.linspace(8e3, 20e3, 6))
        gap, pressure = g.ravel(), p.ravel()
        n = gap.size
    else:
        gap, pressure = rng.uniform(0.5e-3, 2.0e-3, n), rng.uniform(8e3, 20e3, n)
    diameter = rng.uniform(0.3, 0.6, n)
    power = 1e3 * (50 + 400 * gap * 1e3 * pressure / 2e4 + 30 * diameter)
    margin = 1.0 - 600 * gap + 0.2 * (pressure - 8e3) / 1e4
    freq = np.column_stack([1.0 + 1e3 * gap, 3.0 + diameter, np.full(n, 7.0)])
    status = np.ones(n, dtype=np.int8)
    status[::17] = F.FAILED
    status[-3:] = F.PENDING
    empty = status != F.DONE
    power[empty], margin[empty], freq[empty] = np.nan, np.nan, np.nan
    margin[4] = np.nan

    def par(v: np.ndarray, unit: str) -> tuple[tuple[str], np.ndarray, dict[str, str]]:
        return ("point",), v, {"role": "parameter", "units": unit, "description": "a field",
                               "path": "a.b"}

    def mea(v: np.ndarray, unit: str) -> tuple[tuple[str], np.ndarray, dict[str, str]]:
        return ("point",), v, {"role": "measure", "units": unit, "description": "a measure"}

    ds = xr.Dataset({
        "cushion_gap": par(gap, "m"), "supply_pressure": par(pressure, "Pa"),
        "pad_diameter": par(diameter, "m"), "power": mea(power, "W"),
        "gap_margin": mea(margin, "1"),
        "frequency": (("point", "mode"), freq, {"role": "measure", "units": "Hz"}),
        "status": (("point",), status),
        "error": (("point",), np.where(status == F.FAILED, "solver failed", ""))})
    feasible = (status == F.DONE) & (np.nan_to_num(margin) > 0.4)
    return ds, feasible


@pytest.fixture(scope="module")
def small() -> tuple[xr.Dataset, np.ndarray]:
    return sweep()


def image(data: bytes) -> np.ndarray:
    """RGB in [0, 1], rows from the top."""
    return imread(io.BytesIO(data), format="png")[:, :, :3]


def sane(data: bytes) -> None:
    width, height = png_size(data)
    assert 600 <= width <= 1200 and 300 <= height <= 1200, (width, height)
    assert image(data).shape[:2] == (height, width)


def sobol_table() -> xr.Dataset:
    dims = ("measure", "parameter")
    return xr.Dataset(
        {"S1": (dims, [[0.5, 0.2, 0.01], [0.1, np.nan, 0.3]]),
         "ST": (dims, [[0.6, 0.3, 0.05], [0.2, 0.5, 0.4]]),
         "S1_conf": (dims, np.full((2, 3), 0.05)), "ST_conf": (dims, np.full((2, 3), 0.04))},
        coords={"measure": ["power", "gap_margin"],
                "parameter": ["cushion_gap", "supply_pressure", "pad_diameter"]})


def _front(ok: np.ndarray) -> list[int]:
    return [int(i) for i in np.flatnonzero(ok)[:5]]


def _grid_surface() -> bytes:
    ds, ok = sweep(grid=True)
    return F.response_surface(ds, "cushion_gap", "supply_pressure", "power", ok)


FIGURES: dict[str, Callable[[xr.Dataset, np.ndarray], bytes]] = {
    "parallel": lambda ds, ok: F.parallel_coordinates(
        ds, COLUMNS, ok, highlight={"best": _front(ok)[0], "reference": 4}),
    "parallel-coloured": lambda ds, ok: F.parallel_coordinates(
        ds, COLUMNS, ok, highlight=[_front(ok)[1]], colour_by="power"),
    "surface-scattered": lambda ds, ok: F.response_surface(
        ds, "cushion_gap", "supply_pressure", "power", ok),
    "surface-grid": lambda ds, ok: _grid_surface(),
    "region": lambda ds, ok: F.feasible_region(
        ds, ["cushion_gap", "supply_pressure", "pad_diameter"], ok),
    "region-one": lambda ds, ok: F.feasible_region(ds, ["pad_diameter"], ok),
    "pareto": lambda ds, ok: F.pareto_figure(
        ds["power"].values, -ds["gap_margin"].values, _front(ok), ok,
        labels=("power", "minus margin"), units=("W", "1"), best=_front(ok)[0],
        reference=(150e3, -0.5)),
    "sobol": lambda ds, ok: F.sensitivity_figure(sobol_table()),
    "sobol-one": lambda ds, ok: F.sensitivity_figure(sobol_table().isel(measure=0, drop=True)),
    "convergence": lambda ds, ok: F.convergence_figure(
        {"power": [3e5, 2e5, np.nan, 1.4e5], "margin": [0.1, 0.3, 0.4, 0.4]},
        units={"power": "W"}),
}


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_is_a_png_of_sane_size(small: tuple[xr.Dataset, np.ndarray],
                                            name: str) -> None:
    sane(FIGURES[name](*small))


def test_the_same_input_gives_the_same_bytes(small: tuple[xr.Dataset, np.ndarray]) -> None:
    ds, ok = small
    assert (F.parallel_coordinates(ds, COLUMNS, ok, highlight=[2])
            == F.parallel_coordinates(ds, COLUMNS, ok, highlight=[2]))
    assert (F.response_surface(ds, "cushion_gap", "supply_pressure", "power", ok)
            == F.response_surface(ds, "cushion_gap", "supply_pressure", "power", ok))


def test_a_measure_over_an_extra_dimension_is_refused_until_sliced(
        small: tuple[xr.Dataset, np.ndarray]) -> None:
    ds, ok = small
    with pytest.raises(ArgumentError, match=r"columns = 'frequency'.*select one slice"):
        F.parallel_coordinates(ds, ["cushion_gap", "frequency"], ok)
    sane(F.parallel_coordinates(ds.isel(mode=1), ["cushion_gap", "frequency"], ok))
    with pytest.raises(ArgumentError, match="not a variable of the sweep"):
        F.feasible_region(ds, ["cushion_gap", "nozzle"], ok)


def test_lines_drawn_keep_every_feasible_and_highlighted_point() -> None:
    ds, ok = sweep(10_000, seed=2)
    valid = (ds["status"].values == F.DONE) & np.isfinite(ds["gap_margin"].values)
    infeasible = np.flatnonzero(~ok & valid)
    mark = int(infeasible[7])
    lines = F.parallel_lines(ds, COLUMNS, ok, highlight={"best": mark, "failed": 0},
                             max_lines=1000)
    assert np.array_equal(lines.feasible, np.flatnonzero(valid & ok))
    assert lines.feasible.size > 1000  # so the infeasible get the floor of a quarter
    assert lines.infeasible.size == 250 and set(lines.infeasible) <= set(infeasible)
    assert lines.infeasible_total == infeasible.size
    assert lines.highlighted == (("best", mark),) and lines.highlighted_missing == ("failed",)
    assert lines.failed == int((ds["status"].values == F.FAILED).sum()) and lines.pending == 3
    assert lines.missing == 1 and "250 of" in lines.summary()  # point 4's margin is NaN
    again = F.parallel_lines(ds, COLUMNS, ok, highlight={"best": mark}, max_lines=1000)
    assert np.array_equal(again.infeasible, lines.infeasible)  # deterministic
    ds, ok = sweep()
    few = F.parallel_lines(ds, COLUMNS, ok)  # 200 points: nothing thinned
    assert few.missing == 1 and few.infeasible.size == few.infeasible_total


def reds(img: np.ndarray) -> np.ndarray:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 0.7) & (g < 0.3) & (b < 0.3)


def test_a_highlighted_line_is_drawn_bold_over_ten_thousand() -> None:
    """Point 1 is moved to the minimum of the first column and the maximum of the second, so
    its line crosses the centre of the axes, which is the centre of the image."""
    ds, ok = sweep(10_000, seed=3)
    gap, pressure = ds["cushion_gap"].values.copy(), ds["supply_pressure"].values.copy()
    gap[1], pressure[1] = 0.4e-3, 21e3
    ds = ds.assign(cushion_gap=ds["cushion_gap"].copy(data=gap),
                   supply_pressure=ds["supply_pressure"].copy(data=pressure))
    img = image(F.parallel_coordinates(ds, ["cushion_gap", "supply_pressure"], ok,
                                       highlight={"best": 1}))
    h, w = img.shape[:2]
    centre = reds(img[h // 2 - 3:h // 2 + 4, w // 2 - 3:w // 2 + 4])
    assert centre.sum() >= 10
    plain = image(F.parallel_coordinates(ds, ["cushion_gap", "supply_pressure"], ok))
    assert not reds(plain).any()  # negative control: no red anywhere without a highlight


def test_feasible_colour_is_where_the_feasible_lines_are() -> None:
    """Feasible points high on both axes, infeasible ones low: feasible blue in the upper
    half of the axes and none in the lower half (only grey there)."""
    n = 60
    rng = np.random.default_rng(5)
    ok = np.arange(n) < n // 2
    a = np.where(ok, rng.uniform(0.7, 1.0, n), rng.uniform(0.0, 0.3, n))
    b = np.where(ok, rng.uniform(0.7, 1.0, n), rng.uniform(0.0, 0.3, n))
    ds = xr.Dataset({"a": ("point", a, {"units": "m"}), "b": ("point", b),
                     "status": ("point", np.ones(n, dtype=np.int8))})
    img = image(F.parallel_coordinates(ds, ["a", "b"], ok))
    h, w = img.shape[:2]
    blue = (img[..., 2] - img[..., 0]) > 0.25
    axes_top, axes_bottom = int(h * (1 - 0.83)), int(h * (1 - 0.17))
    middle = (axes_top + axes_bottom) // 2
    band = slice(int(w * 0.3), int(w * 0.7))
    assert blue[axes_top:middle, band].sum() > 200
    assert blue[middle + 5:axes_bottom, band].sum() == 0
    grey = (np.abs(img[..., 0] - img[..., 2]) < 0.03) & (img[..., 0] < 0.9)
    assert grey[middle + 5:axes_bottom, band].sum() > 200


def test_response_surface_refuses_repeated_pairs_and_too_few_points(
        small: tuple[xr.Dataset, np.ndarray]) -> None:
    ds, ok = small
    doubled = xr.concat([ds, ds], dim="point")
    with pytest.raises(ArgumentError, match="repeat"):
        F.response_surface(doubled, "cushion_gap", "supply_pressure", "power",
                           np.concatenate([ok, ok]))
    few = ds.isel(point=[1, 2, 17])  # point 17 failed: two with a value
    with pytest.raises(ArgumentError, match="at least three"):
        F.response_surface(few, "cushion_gap", "supply_pressure", "power", ok[[1, 2, 17]])
    with pytest.raises(ArgumentError, match="feasible"):
        F.response_surface(ds, "cushion_gap", "supply_pressure", "power", ok[:-1])


def test_pareto_and_sensitivity_arguments_are_checked(
        small: tuple[xr.Dataset, np.ndarray]) -> None:
    ds, ok = small
    f = ds["power"].values
    with pytest.raises(ArgumentError, match=r"front = 1000"):
        F.pareto_figure(f, f, [1000], ok)
    with pytest.raises(ArgumentError, match="best"):
        F.pareto_figure(f, f, [1], ok, best=-1)
    with pytest.raises(ArgumentError, match="one length"):
        F.pareto_figure(f, f[:-1], [1], ok)
    with pytest.raises(ArgumentError, match="'ST'"):
        F.sensitivity_figure(sobol_table().drop_vars("ST"))
    with pytest.raises(ArgumentError, match="at least one series"):
        F.convergence_figure({})
    with pytest.raises(ArgumentError, match=r"highlight\['x'\]"):
        F.parallel_coordinates(ds, COLUMNS, ok, highlight={"x": len(ok)})


def test_display_units_extend_the_verdicts() -> None:
    for unit, shown in SHOWN_UNITS.items():
        assert F.display_unit(unit) == shown
    assert not set(F.DISPLAY_UNITS) & set(SHOWN_UNITS)  # each unit's choice made once
    assert F.display_unit("m") == (1e3, "mm") and F.display_unit("Pa") == (1e-3, "kPa")
    assert F.display_unit("W") == (1e-3, "kW") and F.display_unit("m/s^2") == (1.0, "m/s²")
    assert F.display_unit("Hz") == (1.0, "Hz") and F.display_unit(None) == (1.0, "")


def test_the_infeasible_region_is_hatched_on_a_grid() -> None:
    """Feasible left of the middle gap, infeasible right of it: the hatching (dark lines)
    fills the right quarter of the axes and not the left; the sample markers alone (same in
    both) darken a few pixels."""
    ds, _ = sweep(grid=True)
    gap = ds["cushion_gap"].values
    ok = (ds["status"].values == F.DONE) & (gap < 1.2e-3)
    img = image(F.response_surface(ds, "cushion_gap", "supply_pressure", "power", ok))
    h, w = img.shape[:2]
    dark = (img < 0.2).all(axis=2)
    rows = slice(int(h * (1 - 0.86)), int(h * (1 - 0.09)))
    left = dark[rows, int(w * 0.09):int(w * (0.09 + 0.70 / 4))].mean()
    right = dark[rows, int(w * (0.09 + 0.70 * 3 / 4)):int(w * 0.79)].mean()
    assert right > 0.05 and left < 0.2 * right, (left, right)
    every = image(F.response_surface(ds, "cushion_gap", "supply_pressure", "power",
                                     ds["status"].values == F.DONE))
    unhatched = (every < 0.2).all(axis=2)[rows, int(w * (0.09 + 0.70 * 3 / 4)):int(w * 0.79)]
    assert unhatched.mean() < 0.2 * right  # negative control: all feasible, no hatching


def test_importing_the_sweep_report_stays_light() -> None:
    """matplotlib and the fitness package (which pulls in the models) load on first use."""
    code = ("import sys, podsim.report.sweep_figures, podsim.report.sweep_html; "
            "print(sorted(m for m in ('matplotlib', 'podsim.fitness', 'podsim.sweep') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120)
    assert out.stdout.strip() == "[]"
