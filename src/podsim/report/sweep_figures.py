"""Figures of a design sweep: parallel coordinates, response surfaces, the feasible region,
the Pareto front, Sobol indices and an optimiser's convergence.

As :mod:`podsim.report.figures`: one function per figure, matplotlib imported lazily through
:func:`~podsim.report.figures.new_figure` (object API, no pyplot), types only under
TYPE_CHECKING. Every function returns PNG bytes (:func:`~podsim.report.figures.png`, no
timestamp: the same input gives the same bytes), drawn on a fixed layout (no layout engine:
it is slow on figures of many panels or thousands of lines) 12 inches wide at most, so 1,200
pixels at the default 100 dpi.

The sweep comes as the store's ``xarray.Dataset``: dimension ``point``, one float variable
per parameter and per measure (attributes ``units``, SI, and ``description``), ``status``
(0 pending, 1 done, 2 failed; all done when absent). A column is a variable with one value per
point; select one slice of a variable with more dimensions first (``ds.isel(mode=0)``).
Feasibility is the caller's boolean array over the points. Values are SI inside and shown in
the units of :data:`DISPLAY_UNITS` (mm, kPa, kW, ...).

* :func:`parallel_coordinates` (and :func:`parallel_lines`, which points it draws, with the
  counts for a caption), :func:`response_surface`, :func:`feasible_region` read the Dataset;
* :func:`pareto_figure`, :func:`sensitivity_figure`, :func:`convergence_figure` take the
  optimiser's and the Sobol analysis' results as plain arrays, a small Dataset and a mapping.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import ArgumentError, Problem
from podsim.report.figures import new_figure, png

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.axes import Axes

#: ``status`` of a point in the store.
PENDING, DONE, FAILED = 0, 1, 2

#: SI unit -> (factor, unit as shown) in the sweep's figures and tables, for the units the
#: verdict does not show its own way: :func:`display_unit` reads the verdict's table first
#: (``podsim.fitness.verdict.SHOWN_UNITS``: ratios bare, lengths in mm, powers in kW), then
#: this one; a unit in neither is shown as it is.
DISPLAY_UNITS: dict[str, tuple[float, str]] = {
    "Pa": (1e-3, "kPa"),
    "N": (1e-3, "kN"),
    "N/m": (1e-6, "MN/m"),
    "N s/m": (1e-3, "kN s/m"),
    "kg": (1e-3, "t"),
    "kg m^2": (1.0, "kg m²"),
    "m/s^2": (1.0, "m/s²"),
    "m/s^3": (1.0, "m/s³"),
    "rad": (1e3, "mrad"),
}

#: Most lines a parallel-coordinates figure draws before it thins the infeasible ones.
MAX_LINES = 2500

FEASIBLE_COLOUR = "#1f77b4"
INFEASIBLE_COLOUR = "#b8b8b8"
FAILED_COLOUR = "#d62728"
FRONT_COLOUR = "#ff7f0e"
#: Colours of highlighted points (best designs, the reference), none of them in viridis.
HIGHLIGHT_COLOURS = ("#d62728", "#000000", "#ff7f0e", "#e377c2", "#8c564b", "#7f7f7f")


def display_unit(unit: str | None) -> tuple[float, str]:
    """(factor, unit as shown) of an SI unit: the verdict's, then :data:`DISPLAY_UNITS`, else
    the unit itself; (1, '') for none."""
    # imported here: the fitness package pulls in the models (seconds), a dict does not need it
    from podsim.fitness.verdict import SHOWN_UNITS

    if not unit:
        return 1.0, ""
    return SHOWN_UNITS.get(unit) or DISPLAY_UNITS.get(unit, (1.0, unit))


def _label(name: str, unit: str | None) -> str:
    shown = display_unit(unit)[1]
    return f"{name} [{shown}]" if shown else name


def _column(ds: xr.Dataset, name: str, argument: str) -> tuple[np.ndarray, str]:
    """A column's values in display units and its label."""
    if name not in ds.data_vars:
        raise ArgumentError(Problem(argument, name, "not a variable of the sweep (have: "
                                    + ", ".join(map(str, ds.data_vars)) + ")"))
    da = ds[name]
    if da.dims != ("point",):
        raise ArgumentError(Problem(argument, name, f"has dimensions {da.dims}: a column is "
                                    "one value per point; select one slice first (e.g. "
                                    "ds.isel(mode=0))"))
    unit = da.attrs.get("units")
    return np.asarray(da.values, dtype=float) * display_unit(unit)[0], _label(name, unit)


def _status(ds: xr.Dataset) -> np.ndarray:
    n = ds.sizes.get("point", 0)
    if "status" not in ds:
        return np.full(n, DONE, dtype=int)
    return np.asarray(ds["status"].values, dtype=int)


def _mask(values: Any, n: int, argument: str) -> np.ndarray:
    mask = np.asarray(values)
    if mask.shape != (n,) or mask.dtype != bool:
        raise ArgumentError(Problem(argument, f"{mask.dtype} array of shape {mask.shape}",
                                    f"must be a boolean array with one value per point ({n})"))
    return mask


def _index(i: Any, n: int, argument: str) -> int:
    if isinstance(i, bool) or not isinstance(i, int | np.integer) or not 0 <= int(i) < n:
        raise ArgumentError(Problem(argument, i, f"must be a point index in [0, {n})"))
    return int(i)


def _highlights(highlight: Mapping[str, int] | Sequence[int], n: int) -> list[tuple[str, int]]:
    items = (list(highlight.items()) if isinstance(highlight, Mapping)
             else [(f"point {i}", i) for i in highlight])
    return [(str(label), _index(i, n, f"highlight[{label!r}]")) for label, i in items]


def _num(v: float) -> str:
    return f"{v:.4g}"


def _count(n: int, word: str) -> str:
    return f"{n:,} {word}"


def _legend_line(colour: str, label: str, lw: float = 2.0, alpha: float = 1.0) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], color=colour, lw=lw, alpha=alpha, label=label)


def _note(fig: Any, text: str) -> None:
    fig.text(0.01, 0.01, textwrap.fill(text, 190), ha="left", va="bottom", fontsize=8,
             color="0.25")


# ---------------------------------------------------------------- parallel coordinates


@dataclass(frozen=True, eq=False)
class Lines:
    """Which points a parallel-coordinates figure draws, and why the others are not drawn
    (the counts a caption can quote)."""

    feasible: np.ndarray  # every feasible point with a value in each column
    infeasible: np.ndarray  # the infeasible ones drawn (thinned evenly above the limit)
    infeasible_total: int  # infeasible points with a value in each column
    highlighted: tuple[tuple[str, int], ...]  # (label, point) drawn bold
    highlighted_missing: tuple[str, ...]  # highlights without a value: not drawn
    failed: int
    pending: int
    missing: int  # done points without a value in some column

    def summary(self) -> str:
        """The counts in one sentence, as the figure's note gives them."""
        thin = (f"{self.infeasible.size:,} of {self.infeasible_total:,} infeasible (thinned "
                "evenly through the sample)" if self.infeasible.size < self.infeasible_total
                else f"all {self.infeasible_total:,} infeasible")
        text = (f"Drawn: all {self.feasible.size:,} feasible, {thin}, "
                f"{len(self.highlighted)} highlighted. Not drawn: "
                f"{_count(self.failed, 'failed')}, {_count(self.pending, 'pending')}, "
                f"{_count(self.missing, 'with a missing value')}.")
        if self.highlighted_missing:
            text += (" Highlighted but without values: " + ", ".join(self.highlighted_missing)
                     + ".")
        return text


def parallel_lines(ds: xr.Dataset, columns: Sequence[str], feasible: Any, *,
                   highlight: Mapping[str, int] | Sequence[int] = (),
                   max_lines: int = MAX_LINES) -> Lines:
    """The points :func:`parallel_coordinates` draws (same arguments).

    Every feasible and every highlighted point with a value in each column is drawn; the
    infeasible ones fill what is left of ``max_lines`` (at least a quarter of it), picked
    evenly through the sample order, so the choice is deterministic.

    Returns
    -------
    Lines

    Raises
    ------
    ArgumentError
        As :func:`parallel_coordinates`.
    """
    data, status, ok, marks, _ = _parallel_data(ds, columns, feasible, highlight, max_lines)
    return _lines(data, status, ok, marks, max_lines)


def _parallel_data(ds: xr.Dataset, columns: Sequence[str], feasible: Any,
                   highlight: Mapping[str, int] | Sequence[int], max_lines: int
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[str, int]],
                              list[str]]:
    cols = list(columns)
    if len(cols) < 2:
        raise ArgumentError(Problem("columns", cols, "needs at least two columns"))
    if max_lines < 1:
        raise ArgumentError(Problem("max_lines", max_lines, "must be at least 1"))
    n = ds.sizes.get("point", 0)
    ok = _mask(feasible, n, "feasible")
    marks = _highlights(highlight, n)
    pairs = [_column(ds, c, "columns") for c in cols]
    data = np.column_stack([v for v, _ in pairs]) if n else np.zeros((0, len(cols)))
    return data, _status(ds), ok, marks, [label for _, label in pairs]


def _lines(data: np.ndarray, status: np.ndarray, ok: np.ndarray,
           marks: list[tuple[str, int]], max_lines: int) -> Lines:
    valid = (status == DONE) & np.isfinite(data).all(axis=1)
    good = np.flatnonzero(valid & ok)
    bad = np.flatnonzero(valid & ~ok)
    budget = max(max_lines - good.size - len(marks), max_lines // 4)
    kept = bad
    if bad.size > budget:
        kept = bad[np.unique(np.linspace(0, bad.size - 1, budget).round().astype(int))]
    return Lines(good, kept, int(bad.size),
                 tuple((label, i) for label, i in marks if valid[i]),
                 tuple(label for label, i in marks if not valid[i]),
                 int((status == FAILED).sum()), int((status == PENDING).sum()),
                 int((status == DONE).sum() - valid.sum()))


def _alpha(lines: int, most: float) -> float:
    """Opacity of a bundle of lines: fainter the more there are, so thousands of lines show
    where they crowd instead of one solid band."""
    return min(most, 6.0 / max(lines, 1) ** 0.5)


def parallel_coordinates(ds: xr.Dataset, columns: Sequence[str], feasible: Any, *,
                         highlight: Mapping[str, int] | Sequence[int] = (),
                         colour_by: str | None = None, max_lines: int = MAX_LINES) -> bytes:
    """One vertical axis per column, one line per point across them.

    Each axis is scaled to its column's own range over the points with a value in every
    column, its minimum and maximum written at its ends in display units. Feasible points are
    drawn in one colour (or coloured by ``colour_by`` with a colour bar), infeasible ones
    faint grey, highlighted ones bold on top. Failed and pending points and points with a
    missing value in a column are not drawn; above ``max_lines`` points the infeasible lines
    are thinned (:func:`parallel_lines`); the note at the bottom counts all of them.

    Parameters
    ----------
    ds : xarray.Dataset
        The sweep (module docstring).
    columns : sequence of str
        The variables to draw, left to right (parameters and measures), at least two.
    feasible : array of bool, shape (point,)
        Which points are feasible.
    highlight : mapping of label to point index, or sequence of point indices
        Points drawn bold and named in the legend (best designs, the reference).
    colour_by : str, optional
        A variable to colour the feasible lines by, instead of one colour.
    max_lines : int
        Lines drawn before the infeasible ones are thinned.

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        For fewer than two columns, a column that is not a variable with one value per point,
        a ``feasible`` mask of the wrong shape or type, a highlight that is not a point, or
        ``max_lines`` below 1.
    """
    from matplotlib import colormaps
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize, to_hex

    data, status, ok, marks, labels = _parallel_data(ds, columns, feasible, highlight,
                                                     max_lines)
    drawn = _lines(data, status, ok, marks, max_lines)
    k = len(labels)
    valid = (status == DONE) & np.isfinite(data).all(axis=1)
    scaled = np.full_like(data, 0.5)
    lo, hi = np.zeros(k), np.zeros(k)
    if valid.any():
        lo, hi = data[valid].min(axis=0), data[valid].max(axis=0)
        scaled = np.where(hi > lo, (data - lo) / np.where(hi > lo, hi - lo, 1.0), 0.5)

    fig = new_figure(12.0, 6.4, layout=False)
    ax = fig.add_axes((0.05, 0.17, 0.80 if colour_by else 0.90, 0.66))
    xs = np.arange(k, dtype=float)

    def segments(idx: np.ndarray) -> Any:  # (lines, columns, 2) vertices
        return np.stack([np.broadcast_to(xs, (idx.size, k)), scaled[idx]], axis=-1)

    ax.add_collection(LineCollection(segments(drawn.infeasible), colors=INFEASIBLE_COLOUR,
                                     linewidths=0.5, alpha=_alpha(drawn.infeasible.size, 0.5),
                                     zorder=1))
    good = drawn.feasible
    alpha = _alpha(good.size, 0.6)
    handles = [_legend_line(INFEASIBLE_COLOUR, f"infeasible ({drawn.infeasible_total:,})"),
               _legend_line(FEASIBLE_COLOUR, f"feasible ({good.size:,})")]
    if colour_by is None:
        ax.add_collection(LineCollection(segments(good), colors=FEASIBLE_COLOUR,
                                         linewidths=0.7, alpha=alpha, zorder=2))
    else:
        values, label = _column(ds, colour_by, "colour_by")
        finite = values[good][np.isfinite(values[good])]
        vlo, vhi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        cmap = colormaps["viridis"].with_extremes(bad="0.35")
        lines = LineCollection(segments(good), cmap=cmap,
                               norm=Normalize(vlo, vhi if vhi > vlo else vlo + 1.0),
                               linewidths=0.8, alpha=min(1.0, 1.25 * alpha), zorder=2)
        lines.set_array(values[good])
        ax.add_collection(lines)
        bar = fig.colorbar(lines, cax=fig.add_axes((0.89, 0.17, 0.015, 0.66)))
        bar.set_label(f"feasible points coloured by {label}")
        handles[1] = _legend_line(to_hex(cmap(0.6)),
                                  f"feasible ({good.size:,}, colour by {colour_by})")
    for j, (label, i) in enumerate(drawn.highlighted):
        parts = ([] if label == f"point {i}" else [f"point {i}"]) + ([] if ok[i]
                                                                    else ["infeasible"])
        line, = ax.plot(xs, scaled[i], color=HIGHLIGHT_COLOURS[j % len(HIGHLIGHT_COLOURS)],
                        lw=2.8, zorder=5,
                        label=label + (f" ({', '.join(parts)})" if parts else ""))
        handles.append(line)

    for j in range(k):
        ax.axvline(j, color="k", lw=0.8, zorder=3)
        if valid.any():
            ax.text(j, 1.015, _num(hi[j]), ha="center", va="bottom", fontsize=8)
            ax.text(j, -0.015, _num(lo[j]), ha="center", va="top", fontsize=8)
        ax.text(j, -0.075, textwrap.fill(labels[j], 16), ha="center", va="top", fontsize=8.5)
    ax.set_xlim(-0.35, k - 0.65)
    ax.set_ylim(0.0, 1.0)
    ax.set_axis_off()
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.955),
               ncols=min(len(handles), 5), fontsize=8.5, frameon=False)
    fig.suptitle(f"Parallel coordinates of {status.size:,} points: each axis spans its "
                 "column's range over the points with values", fontsize=11, y=0.99)
    _note(fig, drawn.summary())
    return png(fig)


# ---------------------------------------------------------------- response surface


def response_surface(ds: xr.Dataset, x: str, y: str, z: str, feasible: Any, *,
                     levels: int = 12) -> bytes:
    """``z`` over the parameters ``x`` and ``y``, the infeasible region hatched.

    A full grid over (x, y) (every combination of their values once) is drawn cell by cell
    (pcolormesh); scattered samples (Latin hypercube, Sobol) are filled contours on their
    Delaunay triangulation, so between samples the values are linear interpolations. The
    infeasible region is hatched where the feasibility indicator (1 feasible, 0 not,
    interpolated the same way) is below one half, its edge drawn as the feasibility boundary.
    Every evaluated sample is marked: feasible, infeasible, or failed (no value of ``z``).

    Parameters
    ----------
    ds : xarray.Dataset
        The sweep (module docstring).
    x, y : str
        Two parameters (or any columns).
    z : str
        The column shown in colour.
    feasible : array of bool, shape (point,)
    levels : int
        Colour levels of the filled contours (scattered samples).

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        For a column that is not a variable with one value per point, a bad ``feasible``
        mask, (x, y) pairs that repeat (the sweep varies more than x and y: select one
        slice), fewer than three points with a value, or samples on one line.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator

    n = ds.sizes.get("point", 0)
    ok = _mask(feasible, n, "feasible")
    (X, xl), (Y, yl), (Z, zl) = (_column(ds, x, "x"), _column(ds, y, "y"), _column(ds, z, "z"))
    status = _status(ds)
    located = np.isfinite(X) & np.isfinite(Y)
    done = located & (status == DONE) & np.isfinite(Z)
    failed = located & (status != PENDING) & ~done
    pending = int((located & (status == PENDING)).sum())
    pairs = np.column_stack([X[located], Y[located]])
    if np.unique(pairs, axis=0).shape[0] < pairs.shape[0]:
        raise ArgumentError(Problem("x, y", (x, y), "points repeat (x, y) pairs: the sweep "
                                    "varies other columns too; select one slice of it"))
    if done.sum() < 3:
        raise ArgumentError(Problem("z", z, f"needs at least three points with a value "
                                    f"(have {int(done.sum())})"))
    ux, uy = np.unique(X[located]), np.unique(Y[located])
    if ux.size < 2 or uy.size < 2:
        raise ArgumentError(Problem("x, y", (x, y), "the samples lie on one line"))
    fig = new_figure(10.0, 7.0, layout=False)
    ax = fig.add_axes((0.09, 0.09, 0.70, 0.77))
    cax = fig.add_axes((0.82, 0.09, 0.025, 0.77))
    zlo, zhi = float(Z[done].min()), float(Z[done].max())
    if zhi <= zlo:
        zlo, zhi = zlo - 0.5 * max(abs(zlo), 1.0), zhi + 0.5 * max(abs(zhi), 1.0)
    indicator = ok.astype(float)
    mappable: Any
    mixed = bool(ok[done].any() and (~ok[done]).any())
    if ux.size * uy.size == pairs.shape[0]:
        kind = "grid"
        grid = np.full((uy.size, ux.size), np.nan)
        flag = np.full((uy.size, ux.size), np.nan)
        ix, iy = np.searchsorted(ux, X[done]), np.searchsorted(uy, Y[done])
        grid[iy, ix], flag[iy, ix] = Z[done], indicator[done]
        mappable = ax.pcolormesh(ux, uy, np.ma.masked_invalid(grid), shading="nearest",
                                 cmap="viridis", vmin=zlo, vmax=zhi, zorder=1)
        if mixed:
            cells = np.ma.masked_invalid(flag)
            ax.contourf(ux, uy, cells, levels=[-0.5, 0.5], colors="none", hatches=["///"],
                        zorder=2)
            ax.contour(ux, uy, cells, levels=[0.5], colors="k", linewidths=1.6, zorder=3)
    else:
        from matplotlib.tri import Triangulation

        kind = "scattered samples"
        try:
            tri = Triangulation(X[done], Y[done])
        except (ValueError, RuntimeError) as exc:
            raise ArgumentError(Problem("x, y", (x, y), f"no triangulation of the samples: "
                                        f"{exc}")) from None
        steps = MaxNLocator(levels + 1).tick_values(zlo, zhi)
        mappable = ax.tricontourf(tri, Z[done], levels=steps, cmap="viridis", zorder=1)
        if mixed:
            ax.tricontourf(tri, indicator[done], levels=[-0.5, 0.5], colors="none",
                           hatches=["///"], zorder=2)
            ax.tricontour(tri, indicator[done], levels=[0.5], colors="k", linewidths=1.6,
                          zorder=3)
    size = 14.0 if n <= 400 else 4.0
    ax.scatter(X[done & ok], Y[done & ok], s=size, facecolor="white", edgecolor="k",
               linewidths=0.5, zorder=4)
    ax.scatter(X[done & ~ok], Y[done & ~ok], s=size, marker="x", color="0.15",
               linewidths=0.7, zorder=4)
    ax.scatter(X[failed], Y[failed], s=size * 2, marker="X", color=FAILED_COLOUR, zorder=5)
    bar = fig.colorbar(mappable, cax=cax)
    bar.set_label(zl)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_xlim(ux[0] - 0.02 * (ux[-1] - ux[0]), ux[-1] + 0.02 * (ux[-1] - ux[0]))
    ax.set_ylim(uy[0] - 0.02 * (uy[-1] - uy[0]), uy[-1] + 0.02 * (uy[-1] - uy[0]))
    handles = [
        Line2D([], [], ls="none", marker="o", mfc="white", mec="k", label="feasible sample"),
        Line2D([], [], ls="none", marker="x", color="0.15", label="infeasible sample"),
        Line2D([], [], ls="none", marker="X", color=FAILED_COLOUR,
               label=f"failed or no value ({int(failed.sum())})"),
        Patch(facecolor="none", edgecolor="k", hatch="///",
              label="infeasible region (interpolated)"),
        Line2D([], [], color="k", lw=1.6, label="feasibility boundary"),
    ]
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.47, 0.95), ncols=5,
               fontsize=8.5, frameon=False)
    waiting = f", {pending:,} pending not shown" if pending else ""
    fig.suptitle(f"{zl} over {x} and {y} ({kind}, {int(done.sum()):,} points with a "
                 f"value{waiting})", fontsize=11, y=0.985)
    return png(fig)


# ---------------------------------------------------------------- feasible region


def _bins(values: np.ndarray) -> np.ndarray:
    """Bin edges: one bin per level for a column of few levels (a grid), else 12 equal."""
    levels = np.unique(values)
    if levels.size == 1:
        return np.array([levels[0] - 0.5, levels[0] + 0.5])
    if levels.size <= 12:
        mid = 0.5 * (levels[1:] + levels[:-1])
        return np.concatenate([[2 * levels[0] - mid[0]], mid, [2 * levels[-1] - mid[-1]]])
    return np.linspace(levels[0], levels[-1], 13)


def feasible_region(ds: xr.Dataset, parameters: Sequence[str], feasible: Any) -> bytes:
    """A scatter matrix of the parameters: every pair in the lower triangle, feasible,
    infeasible and failed points apart; on the diagonal the share of each parameter's
    finished points in a bin that is feasible.

    Parameters
    ----------
    ds : xarray.Dataset
        The sweep (module docstring).
    parameters : sequence of str
        The columns, at least one.
    feasible : array of bool, shape (point,)

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        For no parameters, a column that is not a variable with one value per point, or a bad
        ``feasible`` mask.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    names = list(parameters)
    if not names:
        raise ArgumentError(Problem("parameters", names, "needs at least one parameter"))
    n = ds.sizes.get("point", 0)
    ok = _mask(feasible, n, "feasible")
    cols = [_column(ds, p, "parameters") for p in names]
    status = _status(ds)
    located = np.ones(n, dtype=bool)
    for v, _ in cols:
        located &= np.isfinite(v)
    done, failed = located & (status == DONE), located & (status == FAILED)
    k = len(names)
    side = min(12.0, max(6.0, 2.6 * k))
    fig = new_figure(side, side, layout=False)
    left, bottom = 0.9 / side, 0.9 / side
    grid = fig.add_gridspec(k, k, left=left, right=1 - 0.55 / side, bottom=bottom,
                            top=1 - 1.2 / side, wspace=0.08, hspace=0.08)
    size = 10.0 if n <= 500 else 2.0
    for i in range(k):
        vi, li = cols[i]
        for j in range(i + 1):
            vj, lj = cols[j]
            ax = fig.add_subplot(grid[i, j])
            if i == j:
                _share(ax, vi, done, ok)
            else:
                ax.scatter(vj[done & ~ok], vi[done & ~ok], s=size, color=INFEASIBLE_COLOUR,
                           linewidths=0, zorder=1)
                ax.scatter(vj[done & ok], vi[done & ok], s=size, color=FEASIBLE_COLOUR,
                           linewidths=0, zorder=2)
                ax.scatter(vj[failed], vi[failed], s=size * 2, marker="x",
                           color=FAILED_COLOUR, linewidths=0.8, zorder=3)
                _limits(ax, vi[located], "y")
                if j == 0:
                    ax.set_ylabel(li, fontsize=8)
                else:
                    ax.set_yticklabels([])
            _limits(ax, vj[located], "x")
            ax.tick_params(labelsize=7)
            if i == k - 1:
                ax.set_xlabel(lj, fontsize=8)
            else:
                ax.set_xticklabels([])
    handles = [Line2D([], [], ls="none", marker="o", color=FEASIBLE_COLOUR,
                      label=f"feasible ({int((done & ok).sum()):,})"),
               Line2D([], [], ls="none", marker="o", color=INFEASIBLE_COLOUR,
                      label=f"infeasible ({int((done & ~ok).sum()):,})"),
               Line2D([], [], ls="none", marker="x", color=FAILED_COLOUR,
                      label=f"failed ({int(failed.sum()):,})"),
               Patch(color=FEASIBLE_COLOUR, alpha=0.6,
                     label="diagonal: feasible share of the finished points per bin [%]")]
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 1 - 0.45 / side),
               ncols=2, fontsize=8.5, frameon=False)
    fig.suptitle(f"Feasible region: {int(done.sum()):,} finished points over {k} "
                 + ("parameter" if k == 1 else "parameters"), fontsize=11, y=1 - 0.12 / side)
    return png(fig)


def _limits(ax: Axes, values: np.ndarray, axis: str) -> None:
    if not values.size:
        return
    lo, hi = float(values.min()), float(values.max())
    pad = 0.05 * (hi - lo) if hi > lo else 0.5 * max(abs(lo), 1.0)
    (ax.set_xlim if axis == "x" else ax.set_ylim)(lo - pad, hi + pad)


def _share(ax: Axes, values: np.ndarray, done: np.ndarray, ok: np.ndarray) -> None:
    """Bars of the feasible share per bin of one column, its scale (0-100 %) on the right."""
    if done.any():
        edges = _bins(values[done])
        total, _ = np.histogram(values[done], edges)
        good, _ = np.histogram(values[done & ok], edges)
        share = np.where(total > 0, 100.0 * good / np.maximum(total, 1), 0.0)
        ax.bar(edges[:-1], share, width=np.diff(edges), align="edge", color=FEASIBLE_COLOUR,
               alpha=0.6, edgecolor="white", linewidth=0.5)
    ax.set_ylim(0.0, 105.0)
    ax.set_yticks([0, 50, 100], ["0", "50", "100 %"])
    ax.yaxis.tick_right()


# ---------------------------------------------------------------- Pareto front


def pareto_figure(f1: Any, f2: Any, front: Sequence[int], feasible: Any, *,
                  labels: tuple[str, str] = ("objective 1", "objective 2"),
                  units: tuple[str, str] = ("1", "1"), best: int | None = None,
                  reference: tuple[float, float] | None = None) -> bytes:
    """Two objectives of every evaluated point, the Pareto front joined in the order of the
    first objective, the chosen design and the reference pod marked.

    Parameters
    ----------
    f1, f2 : array of float, shape (point,)
        The objectives in SI units (NaN: not evaluated or failed, not drawn; counted in the
        title).
    front : sequence of int
        The points on the front.
    feasible : array of bool, shape (point,)
    labels : (str, str)
        The objectives' names.
    units : (str, str)
        Their SI units.
    best : int, optional
        The chosen design (a point index).
    reference : (float, float), optional
        The reference pod's two objectives in SI units.

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        For objectives of different lengths, a bad ``feasible`` mask, or an index that is not
        a point.
    """
    a, b = np.asarray(f1, dtype=float), np.asarray(f2, dtype=float)
    if a.ndim != 1 or a.shape != b.shape:
        raise ArgumentError(Problem("f1, f2", (a.shape, b.shape), "must be two 1-D arrays of "
                                    "one length"))
    n = a.size
    ok = _mask(feasible, n, "feasible")
    idx = np.array([_index(i, n, "front") for i in front], dtype=int)
    s1, s2 = display_unit(units[0])[0], display_unit(units[1])[0]
    a, b = a * s1, b * s2
    have = np.isfinite(a) & np.isfinite(b)
    fig = new_figure(10.0, 7.0, layout=False)
    ax = fig.add_axes((0.10, 0.09, 0.86, 0.77))
    size = 16.0 if n <= 500 else 5.0
    ax.scatter(a[have & ~ok], b[have & ~ok], s=size, color=INFEASIBLE_COLOUR, linewidths=0,
               label=f"infeasible ({int((have & ~ok).sum()):,})", zorder=1)
    ax.scatter(a[have & ok], b[have & ok], s=size, color=FEASIBLE_COLOUR, linewidths=0,
               label=f"feasible ({int((have & ok).sum()):,})", zorder=2)
    idx = idx[have[idx]]
    order = idx[np.argsort(a[idx], kind="stable")]
    ax.plot(a[order], b[order], "-o", color=FRONT_COLOUR, ms=5, lw=1.6,
            label=f"Pareto front ({order.size})", zorder=3)
    if best is not None:
        i = _index(best, n, "best")
        ax.plot(a[i], b[i], "*", ms=18, mfc=FAILED_COLOUR, mec="k", ls="none",
                label=f"chosen design (point {i})", zorder=5)
    if reference is not None:
        ax.plot(reference[0] * s1, reference[1] * s2, "D", ms=10, mfc="k", mec="w",
                ls="none", label="reference pod", zorder=4)
    ax.set_xlabel(_label(labels[0], units[0]))
    ax.set_ylabel(_label(labels[1], units[1]))
    ax.grid(True, alpha=0.3)
    fig.legend(loc="upper center", bbox_to_anchor=(0.53, 0.95), ncols=5, fontsize=8.5,
               frameon=False)
    missing = n - int(have.sum())
    fig.suptitle(f"{labels[1]} against {labels[0]}: {int(have.sum()):,} evaluated points"
                 + (f" ({missing:,} without a value not drawn)" if missing else ""),
                 fontsize=11, y=0.985)
    return png(fig)


# ---------------------------------------------------------------- Sobol indices


def sensitivity_figure(table: xr.Dataset) -> bytes:
    """Sobol indices, one panel per measure: per parameter a bar of the first-order index
    S1 and one of the total index ST, with their confidence intervals as whiskers when given.

    Parameters
    ----------
    table : xarray.Dataset
        Variables ``S1`` and ``ST`` over the dimensions ``(measure, parameter)`` (or
        ``parameter`` alone: one measure, named by the attribute ``measure`` if present);
        optional ``S1_conf`` and ``ST_conf`` of the same shape, the half-widths of the
        confidence intervals. NaN indices are written "n/a".

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        If ``S1`` or ``ST`` is missing or not over ``(measure, parameter)``.
    """
    for name in ("S1", "ST"):
        if name not in table.data_vars:
            raise ArgumentError(Problem("table", sorted(map(str, table.data_vars)),
                                        f"needs the variable {name!r}"))
    if "measure" not in table.dims:
        table = table.expand_dims(measure=[str(table.attrs.get("measure", "measure"))])
    want = ("measure", "parameter")
    keys = [k for k in ("S1", "ST", "S1_conf", "ST_conf") if k in table.data_vars]
    for key in keys:
        if set(table[key].dims) != set(want):
            raise ArgumentError(Problem(f"table.{key}", table[key].dims,
                                        "must be over the dimensions (measure, parameter)"))
    table = table.transpose(*want)
    measures = [str(m) for m in table["measure"].values]
    params = [str(p) for p in table["parameter"].values]
    m, p = len(measures), len(params)
    if not m or not p:
        raise ArgumentError(Problem("table", dict(table.sizes), "needs at least one measure "
                                    "and one parameter"))
    cols = min(m, 3)
    rows = -(-m // cols)
    label_w = 0.3 + 0.065 * max(len(s) for s in params)
    width = 12.0 if m > 1 else 7.5
    panel_h = 0.45 + 0.42 * p
    height = 1.0 + rows * (panel_h + 0.55)
    fig = new_figure(width, height, layout=False)
    grid = fig.add_gridspec(rows, cols, left=label_w / width, right=1 - 0.2 / width,
                            bottom=0.5 / height, top=1 - 0.75 / height, wspace=0.08,
                            hspace=0.55 / panel_h)
    ypos = np.arange(p)[::-1].astype(float)
    values = {k: np.asarray(table[k].values, dtype=float) for k in ("S1", "ST")}
    confs = {k: (np.nan_to_num(np.asarray(table[f"{k}_conf"].values, dtype=float))
                 if f"{k}_conf" in table else None) for k in ("S1", "ST")}
    ends = [values[k] + sign * (0.0 if (c := confs[k]) is None else c)
            for k in values for sign in (1.0, -1.0)]
    ends = [e[np.isfinite(e)] for e in ends]
    hi = max([1.0, *(float(e.max()) for e in ends if e.size)])
    lo = min([0.0, *(float(e.min()) for e in ends if e.size)])
    styles = {"S1": (FEASIBLE_COLOUR, 0.2, "first order S1"),
              "ST": (FRONT_COLOUR, -0.2, "total ST")}
    for q, measure in enumerate(measures):
        ax = fig.add_subplot(grid[q // cols, q % cols])
        for key, (colour, shift, label) in styles.items():
            v = values[key][q]
            c = confs[key]
            err = None if c is None else np.where(np.isfinite(v), c[q], 0.0)
            ax.barh(ypos + shift, np.nan_to_num(v), height=0.38, color=colour, xerr=err,
                    capsize=2.5, error_kw={"elinewidth": 0.8}, label=label if q == 0 else None)
            for y, s in zip(ypos + shift, v, strict=True):
                if not np.isfinite(s):
                    ax.text(0.01, y, "n/a", va="center", fontsize=7)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_xlim(lo - 0.02, hi + 0.02)
        ax.set_ylim(-0.6, p - 0.4)
        ax.set_title(measure, fontsize=9)
        ax.grid(True, axis="x", alpha=0.3)
        ax.tick_params(labelsize=8)
        if q % cols == 0:
            ax.set_yticks(ypos, params)
        else:
            ax.set_yticks(ypos, [])
        if q // cols == rows - 1 or q + cols >= m:
            ax.set_xlabel("Sobol index (share of the variance)", fontsize=8)
    fig.legend(loc="upper center", bbox_to_anchor=(0.5, 1 - 0.05 / height), ncols=2,
               fontsize=8.5, frameon=False,
               title="whiskers: confidence intervals where given; ST − S1: interactions",
               title_fontsize=8)
    return png(fig)


# ---------------------------------------------------------------- convergence


def convergence_figure(history: Mapping[str, Sequence[float]],
                       units: Mapping[str, str] | None = None) -> bytes:
    """The best value of each objective per generation of an optimiser, one panel per series
    over a common generation axis.

    Parameters
    ----------
    history : mapping of str to sequence of float
        Series name -> its best value after each generation, SI (NaN: no feasible point yet,
        left as a gap).
    units : mapping of str to str, optional
        Series name -> SI unit (default '1').

    Returns
    -------
    bytes
        The figure as PNG.

    Raises
    ------
    ArgumentError
        For no series or an empty one.
    """
    if not history:
        raise ArgumentError(Problem("history", {}, "needs at least one series"))
    from matplotlib.ticker import MaxNLocator

    units = units or {}
    k = len(history)
    panel = 2.4
    height = 0.9 + k * panel
    fig = new_figure(10.0, height, layout=False)
    axes = fig.subplots(k, 1, sharex=True, squeeze=False,
                        gridspec_kw={"left": 0.11, "right": 0.97, "bottom": 0.6 / height,
                                     "top": 1 - 0.5 / height, "hspace": 0.25})[:, 0]
    for ax, (name, series) in zip(axes, history.items(), strict=True):
        v = np.asarray(series, dtype=float)
        if v.ndim != 1 or not v.size:
            raise ArgumentError(Problem(f"history[{name!r}]", list(v.shape),
                                        "must be a non-empty sequence of numbers"))
        unit = units.get(name, "1")
        gen = np.arange(1, v.size + 1)
        ax.plot(gen, v * display_unit(unit)[0], "-o", ms=3, lw=1.4, color=FEASIBLE_COLOUR)
        ax.set_ylabel(textwrap.fill(_label(name, unit), 22), fontsize=8.5)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=8)
    axes[-1].set_xlabel("generation")
    axes[-1].xaxis.set_major_locator(MaxNLocator(integer=True))
    fig.suptitle("Best value per generation (gaps: no feasible point yet)", fontsize=11,
                 y=1 - 0.1 / height)
    return png(fig)
