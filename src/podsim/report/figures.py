"""Figures of a study: the design's layout, mode shapes, maneuver responses, gaps, profiles.

matplotlib is imported inside the functions (the ``report`` extra) and only its object API is
used: every function builds a :class:`matplotlib.figure.Figure` of its own, no pyplot, no
global state, so figures can be made from threads and tests without leaking windows. Turn one
into PNG bytes with :func:`png` (Agg canvas). Units at the edge: displacements and gaps in mm,
angles in mrad, as each axis label says; pitch is positive nose down (MODEL.md §1).

Time responses are the ``xarray.Dataset`` of :func:`podsim.analysis.timeresponse.simulate`:
``displacement(time, dof)``, ``gap(time, gap_element)`` with ``gap_kind``, ``profile_accel``,
``profile_speed`` and the attributes ``profile``, ``direction``, ``mean_accel_m_s2``,
``duration_s``. A *runs* argument maps a run's name to its Dataset.
"""

from __future__ import annotations

import io
import math
import textwrap
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.constants import G0
from podsim.core.kinds import ElementKind

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from podsim.analysis.modal import ModalResult, Mode
    from podsim.design.schema import Design
    from podsim.equilibrium import Equilibrium

#: Colour and line style of each profile: distinguishable in colour and in grey print.
PROFILE_STYLE = {"cruise": ("#555555", ":"), "constant": ("#1f77b4", "-"),
                 "linear": ("#d62728", "--"), "scurve": ("#2ca02c", "-."),
                 "table": ("#9467bd", (0, (5, 1, 1, 1)))}
PROFILE_WORDS = {"cruise": "cruise", "constant": "constant", "linear": "linear",
                 "scurve": "S-curve", "table": "table"}
DIRECTIONS = ("accelerating", "braking")
_MODE_COLUMNS = 4
_DOF_COLOURS = {"body": "#1f77b4", "front": "#ff7f0e", "rear": "#2ca02c"}

CAPTIONS = {
    "layout": "The design itself (the paper's Figure 1 in spirit): top, side and front view "
              "with the body outline, cushions, magnet arrays, links and the centre of gravity.",
    "modes": "Mode shapes of the 3-DOF rigid pod and the 7-DOF half vehicle, each normalised "
             "so its largest component is +1 (components mix m and rad).",
    "maneuver": "Body pitch, heave and surge while {direction} (the paper's Figure 7): "
                "every profile at the same mean acceleration overlaid.",
    "magnets": "Front and rear magnet modules, vertical and longitudinal motion while "
               "{direction} (the paper's Figure 8).",
    "gaps": "Smallest cushion gap and smallest magnet gap over time, every run, with the "
            "touchdown line (zero gap) or, where it is far off scale, the margin to it.",
    "profiles": "The maneuver profiles: reference acceleration a(t) and the speed change "
                "v(t) from the start of every run.",
    "transmissibility": "Transmissibility at cruise (linear 7-DOF view): |H(f)| from the "
                        "guideway elevation (every element's delay and footprint) and from "
                        "the maneuver acceleration to the gaps and the cabin points.",
    "guideway": "Output PSDs |H|² S at cruise over the low- and high-disturbance guideways.",
    "campbell": "Campbell diagram: every structural mode's frequency against speed from "
                "lift-off to 1.2 x cruise, coloured by its damping ratio (hybrid and EDS-only).",
    "root": "Root locus: the eigenvalues of the 7-DOF view against speed, lift-off to 1.2 x "
            "cruise (hybrid and EDS-only).",
}


def caption(name: str) -> str:
    """The caption of a figure named as :func:`study_figures` names them
    (``layout``, ``modes``, ``maneuver-braking``, ``magnets-accelerating``, ...)."""
    base, _, direction = name.partition("-")
    text = CAPTIONS.get(base)
    if text is None:
        return name
    return text.format(direction=direction or "maneuvering")


def new_figure(width: float, height: float, layout: bool = True) -> Figure:
    """A fresh figure on an Agg canvas (no pyplot), its size in inches; ``layout`` False for
    a figure that places its axes itself (no layout engine).

    Raises
    ------
    MissingDependency
        Saying how to install matplotlib (the ``report`` extra) when it is missing.
    """
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        from podsim.core.errors import MissingDependency

        raise MissingDependency("podsim's figures need matplotlib: pip install "
                                f"'podsim[report]' ({exc})") from exc

    fig = Figure(figsize=(width, height), layout="constrained" if layout else None)
    FigureCanvasAgg(fig)
    return fig


def png(fig: Figure, dpi: int = 100) -> bytes:
    """The figure as PNG bytes (deterministic: no timestamp in the metadata)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


# ---------------------------------------------------------------- layout (Figure 1)


def layout_figure(design: Design, equilibrium: Equilibrium) -> Figure:
    """Top, side and front view of ``design`` in its design frame [m] (x forward, y left,
    z up, origin at the outline's centre on the cushion-face plane).

    The side view is drawn with its vertical scale tripled (said in its title); cushion pad
    thickness is schematic. Gaps at the equilibrium are written in the side view's title.
    """
    fig = new_figure(14.0, 6.8)
    grid = fig.add_gridspec(2, 2, width_ratios=[4.0, 1.0], height_ratios=[1.0, 1.25])
    top, side = fig.add_subplot(grid[0, :]), fig.add_subplot(grid[1, 0])
    front = fig.add_subplot(grid[1, 1])
    _top_view(top, design, equilibrium)
    _side_view(side, design, equilibrium)
    _front_view(front, design)
    handles: dict[str, Any] = {}
    for ax in (top, side, front):
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, h)
    fig.legend(list(handles.values()), list(handles), loc="outside lower center", ncols=5,
               fontsize=8, frameon=False)
    mp = equilibrium.parts.mass
    fig.suptitle(f"{design.name}: {mp.mass / 1e3:.4g} t, {len(design.cushions)} cushions, "
                 f"{len(design.magnets)} magnet arrays on {len(design.modules)} modules",
                 fontweight="bold")
    return fig


def _cushion_centroid(design: Design) -> tuple[float, float]:
    areas = np.array([design.pads[c.pad].footprint_radius ** 2 for c in design.cushions])
    xs = np.array([c.x for c in design.cushions])
    ys = np.array([c.y for c in design.cushions])
    return float(areas @ xs / areas.sum()), float(areas @ ys / areas.sum())


def _inner_radius(pad: Any) -> float | None:
    for attr in ("plate_radius", "recess_radius"):
        if hasattr(pad, attr):
            return float(getattr(pad, attr))
    return None


def _top_view(ax: Axes, design: Design, eq: Equilibrium) -> None:
    from matplotlib.patches import Circle, Rectangle

    env = design.body.envelope
    ax.add_patch(Rectangle((-env.length / 2, -env.width / 2), env.length, env.width,
                           fill=False, lw=1.5, ec="k", label="body outline"))
    for i, c in enumerate(design.cushions):
        pad = design.pads[c.pad]
        ax.add_patch(Circle((c.x, c.y), pad.footprint_radius, fc="#cfe3f5", ec="#1f77b4",
                            lw=1.0, label="cushion" if i == 0 else None))
        inner = _inner_radius(pad)
        if inner is not None and inner < pad.footprint_radius:
            ax.add_patch(Circle((c.x, c.y), inner, fill=False, ec="#1f77b4", lw=0.6, ls="--"))
        ax.text(c.x, c.y, c.name, ha="center", va="center", fontsize=6.5)
    modules = {m.name: m for m in design.modules}
    for i, g in enumerate(design.magnets):
        mod, width = modules[g.module], design.arrays[g.array].width
        ax.add_patch(Rectangle((mod.x - g.length / 2, g.y - width / 2), g.length, width,
                               fc="#f4b183", ec="#c55a11", lw=1.0,
                               label="magnet array" if i == 0 else None))
        ax.text(mod.x, g.y, g.name, ha="center", va="center", fontsize=5.5)
    _cg_markers(ax, design, eq, vertical=1)
    ax.set_xlabel("x [m] (forward →)")
    ax.set_ylabel("y [m] (left)")
    ax.set_title("top view")
    ax.set_aspect("equal")
    ax.set_xlim(-env.length / 2 - 1.0, env.length / 2 + 1.0)
    ax.set_ylim(-env.width / 2 - 0.3, env.width / 2 + 0.3)


def _cg_markers(ax: Axes, design: Design, eq: Equilibrium, vertical: int) -> None:
    """Whole-pod CG (filled) and, in top view, the cushion centroid (cross)."""
    cg = eq.parts.mass.cg
    ax.plot(cg[0], cg[vertical], marker="o", ms=9, mfc="k", mec="k", ls="none",
            label=f"CG (x = {cg[0]:+.3f} m)")
    ax.plot(cg[0], cg[vertical], marker="+", ms=14, mew=1.5, color="w", ls="none")
    if vertical == 1:
        cx, cy = _cushion_centroid(design)
        ax.plot(cx, cy, marker="x", ms=9, mew=2, color="#7030a0", ls="none",
                label=f"cushion centroid (x = {cx:+.3f} m)")


def _zigzag(p0: tuple[float, float], p1: tuple[float, float], amplitude: float,
            turns: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """A spring symbol from p0 to p1: straight ends, ``turns`` zigzags in the middle."""
    a, b = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    d = b - a
    n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-12)
    s = np.concatenate([[0.0, 0.2], np.linspace(0.2, 0.8, 2 * turns + 1)[1:-1], [0.8, 1.0]])
    off = np.zeros_like(s)
    off[2:-2] = amplitude * np.where(np.arange(s.size - 4) % 2 == 0, 1.0, -1.0)
    pts = a[None, :] + s[:, None] * d[None, :] + off[:, None] * n[None, :]
    return pts[:, 0], pts[:, 1]


def _side_view(ax: Axes, design: Design, eq: Equilibrium) -> None:
    from matplotlib.patches import Rectangle

    env = design.body.envelope
    ax.add_patch(Rectangle((-env.length / 2, 0.0), env.length, env.height, fill=False, lw=1.5,
                           ec="k", label="body outline"))
    stations = sorted({(c.x, design.pads[c.pad].footprint_radius) for c in design.cushions})
    for i, (x, r) in enumerate(stations):
        ax.add_patch(Rectangle((x - r, 0.0), 2 * r, 0.06, fc="#cfe3f5", ec="#1f77b4", lw=0.8,
                               label="cushion station (thickness schematic)" if i == 0 else None))
    cushion_gaps = np.array([c.gap for c in eq.cushions])
    guide = -float(cushion_gaps.mean()) if cushion_gaps.size else 0.0
    ax.axhline(guide, color="0.3", lw=2.0, label="guideway")
    modules = {m.name: m for m in design.modules}
    seen: set[str] = set()
    for res, g in zip(eq.magnets, design.magnets, strict=True):
        if g.module in seen:
            continue
        seen.add(g.module)
        mod, thick = modules[g.module], design.arrays[g.array].thickness
        bottom = guide + res.gap
        ax.add_patch(Rectangle((mod.x - g.length / 2, bottom), g.length, thick, fc="#f4b183",
                               ec="#c55a11", lw=1.0,
                               label="magnet module (arrays lumped)" if len(seen) == 1 else None))
        xs, zs = _zigzag((mod.x, mod.z), (mod.x, bottom + thick), amplitude=0.12)
        ax.plot(xs, zs, color="#7f6000", lw=1.0,
                label="links (vertical, longitudinal)" if len(seen) == 1 else None)
        inboard = -math.copysign(1.0, mod.x) if mod.x else 1.0
        xs, zs = _zigzag((mod.x, mod.z), (mod.x + inboard * 1.2, mod.z), amplitude=0.06)
        ax.plot(xs, zs, color="#7f6000", lw=1.0)
        ax.plot(mod.x, mod.z, marker="s", ms=5, color="#7f6000", ls="none")
        ax.text(mod.x + inboard * 0.3, mod.z + 0.25,
                f"{g.module} links: vertical {mod.links.vertical_stiffness / 1e6:.3g} MN/m, "
                f"{mod.links.vertical_damping / 1e3:.3g} kN s/m\nlongitudinal "
                f"{mod.links.longitudinal_stiffness / 1e6:.3g} MN/m, "
                f"{mod.links.longitudinal_damping / 1e3:.3g} kN s/m",
                ha="left" if inboard > 0 else "right", va="bottom", fontsize=7)
    _cg_markers(ax, design, eq, vertical=2)
    mag = ", ".join(f"{m.name} {m.gap * 1e3:.3g}" for m in eq.magnets)
    ax.set_title(f"side view (vertical scale ×3): cushion gaps {cushion_gaps.min() * 1e3:.3g}"
                 f"–{cushion_gaps.max() * 1e3:.3g} mm; magnet gaps [mm] {mag}", fontsize=9)
    ax.set_xlabel("x [m] (forward →)")
    ax.set_ylabel("z [m] (up)")
    ax.set_aspect(3.0)
    ax.set_xlim(-env.length / 2 - 1.0, env.length / 2 + 1.0)
    ax.set_ylim(guide - 0.15, env.height + 0.15)


def _front_view(ax: Axes, design: Design) -> None:
    from matplotlib.patches import Circle, Rectangle

    env, tube = design.body.envelope, design.tube
    ax.add_patch(Circle((0.0, env.height / 2), tube.diameter / 2, fill=False, ec="0.4", lw=1.0,
                        ls="--", label=f"tube (D = {tube.diameter:.3g} m)"))
    ax.add_patch(Rectangle((-env.width / 2, 0.0), env.width, env.height, fill=False, lw=1.5,
                           ec="k", label="body section"))
    for y, r in sorted({(c.y, design.pads[c.pad].footprint_radius) for c in design.cushions}):
        ax.add_patch(Rectangle((y - r, 0.0), 2 * r, 0.06, fc="#cfe3f5", ec="#1f77b4", lw=0.8))
    for g in design.magnets:
        spec = design.arrays[g.array]
        ax.add_patch(Rectangle((g.y - spec.width / 2, 0.03), spec.width, spec.thickness,
                               fc="#f4b183", ec="#c55a11", lw=0.8))
    ax.axhline(0.0, color="0.3", lw=2.0)
    ax.set_title("front view (from ahead, looking aft)", fontsize=9)
    ax.set_xlabel("y [m] (pod's left →)")
    ax.set_ylabel("z [m] (up)")
    ax.set_aspect("equal")
    half = tube.diameter / 2 + 0.1
    ax.set_xlim(-half, half)  # seen from ahead of the nose, the pod's left (+y) is on the right
    ax.set_ylim(env.height / 2 - half, env.height / 2 + half)


# ---------------------------------------------------------------- mode shapes


def mode_shape_figure(modal_results: Mapping[str, ModalResult]) -> Figure:
    """Bar charts of every mode shape per view (largest component +1), titled with the
    undamped frequency, damping ratio and description; rigid modes drawn grey and hatched.

    ``modal_results`` maps a view name to its :class:`~podsim.analysis.modal.ModalResult`.

    The layout is fixed (margins in inches, one band of rows per view) rather than solved:
    with tens of panels of tens of bars the layout engine took most of the drawing time.
    """
    if not modal_results:
        raise ValueError("mode_shape_figure needs at least one view's modal result")
    rows = [max(1, math.ceil(len(r.modes) / _MODE_COLUMNS)) for r in modal_results.values()]
    labels = max(len(f"{d} [{r.dof_units[d]}]") for r in modal_results.values()
                 for d in r.dofs)
    # inches: a view's title band, each row (a two-line panel title, the bars, the x label)
    band, row_h, width = 0.45, 2.9, 14.0
    height = 0.15 + sum(band + row_h * n for n in rows)
    fig = new_figure(width, height, layout=False)
    left = min(0.3, (0.25 + 0.062 * labels) / width)  # the y tick labels, 8 pt
    top = height - 0.1
    for (view, result), nrow in zip(modal_results.items(), rows, strict=True):
        fig.text(0.5, (top - 0.12) / height, f"{view}: {len(result.modes)} modes",
                 ha="center", va="top", fontweight="bold", fontsize=12)
        upper, lower = top - band, top - band - row_h * nrow
        grid = fig.add_gridspec(nrow, _MODE_COLUMNS, left=left, right=1.0 - 0.15 / width,
                                top=(upper - 0.55) / height, bottom=(lower + 0.45) / height,
                                hspace=1.0 / (row_h - 1.0), wspace=0.08)
        dofs = list(result.dofs)
        units = result.dof_units
        ticks = [f"{x} [{units[x]}]" for x in dofs]
        for k, mode in enumerate(result.modes):
            ax = fig.add_subplot(grid[k // _MODE_COLUMNS, k % _MODE_COLUMNS])
            _mode_bars(ax, mode, dofs)
            if k % _MODE_COLUMNS == 0:
                ax.set_yticks(range(len(dofs)), ticks)
            else:
                ax.set_yticks([])
        top = lower
    return fig


def _mode_bars(ax: Axes, mode: Mode, dofs: list[str]) -> None:
    values = [float(mode.shape[d]) for d in dofs]
    rigid = mode.rigid
    colours = ["0.6" if rigid else _DOF_COLOURS.get(d.split("_")[0], "#1f77b4") for d in dofs]
    ax.barh(range(len(dofs)), values, color=colours, hatch="//" if rigid else None,
            edgecolor="0.3", lw=0.5)
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_xlim(-1.15, 1.15)
    ax.set_xlabel("shape component", fontsize=8)
    ax.set_ylim(len(dofs) - 0.5, -0.5)  # first DOF on top
    zeta = mode.damping_ratio
    head = f"mode {mode.number}: {mode.frequency_hz:.3g} Hz"
    head += " (rigid)" if rigid else (f", ζ {zeta:.3f}" if zeta is not None else "")
    wrapped = textwrap.fill(mode.description, 44)
    ax.set_title(f"{head}\n{wrapped}", fontsize=8.5, loc="left")
    ax.grid(axis="x", lw=0.4, alpha=0.5)
    ax.tick_params(labelsize=8)


# ---------------------------------------------------------------- time responses


def _select(runs: Mapping[str, xr.Dataset], direction: str | None) -> dict[str, xr.Dataset]:
    chosen = {n: ds for n, ds in runs.items()
              if direction is None or ds.attrs.get("direction") == direction}
    if not chosen:
        have = sorted({str(ds.attrs.get("direction")) for ds in runs.values()})
        raise ValueError(f"no run with direction '{direction}' (runs have {have})")
    return chosen


#: Time series longer than this are drawn thinned (:func:`thin`): a figure is at most
#: about 1400 pixels wide, so two points per pixel column show everything a line can.
MAX_POINTS = 4000


def thin(t: np.ndarray, y: np.ndarray, most: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """A time series cut to about ``most`` points for drawing: the smallest and the largest
    sample of each of at most ``most / 2`` equal runs of samples and the two ends, in time
    order (at most ``most`` + 2 points). Every extreme of the line is kept, so the drawn peaks
    and minima are the data's own; a series of ``most`` points or fewer is returned as it is.

    Parameters
    ----------
    t, y : ndarray
        Times and values, of one length.
    most : int
        About how many points to keep (>= 2).

    Returns
    -------
    (ndarray, ndarray)
        The kept times and values.
    """
    n = len(t)
    if n <= most:
        return t, y
    size = math.ceil(n / (most // 2))
    runs = math.ceil(n / size)
    padded = np.full(runs * size, np.nan)
    padded[:n] = y
    blocks = padded.reshape(runs, size)
    start = np.arange(runs) * size
    # NaN (a padded end, samples after a touchdown) is never an extreme; an all-NaN run
    # keeps its first sample, so a gap in the line stays a gap.
    low = np.argmin(np.where(np.isnan(blocks), np.inf, blocks), axis=1)
    high = np.argmax(np.where(np.isnan(blocks), -np.inf, blocks), axis=1)
    chosen = np.unique(np.concatenate([[0, n - 1], start + low, start + high]))
    chosen = chosen[chosen < n]
    return t[chosen], y[chosen]


def _profile(ds: xr.Dataset) -> str:
    return str(ds.attrs.get("profile", ""))


def _style(ds: xr.Dataset) -> dict[str, Any]:
    colour, ls = PROFILE_STYLE.get(_profile(ds), ("#17becf", "-"))
    return {"color": colour, "ls": ls, "lw": 1.4}


def _labels(runs: Mapping[str, xr.Dataset]) -> dict[str, str]:
    """Legend entries: the profile and mean, prefixed with the run name where two runs of the
    figure share a profile."""
    profiles = [_profile(ds) for ds in runs.values()]
    out = {}
    for name, ds in runs.items():
        profile = _profile(ds)
        text = PROFILE_WORDS.get(profile, profile or name)
        if profile != "cruise":
            text += f", mean {abs(float(ds.attrs.get('mean_accel_m_s2', 0.0))) / G0:.2g} g"
        out[name] = text if profiles.count(profile) == 1 else f"{name} ({text})"
    return out


def _dof_series(ds: xr.Dataset, dof: str) -> tuple[np.ndarray, str]:
    """A DOF's displacement in display units (mm, mrad) and the unit's name."""
    unit = str(ds["dof_unit"].sel(dof=dof).item()) if "dof_unit" in ds.coords else "m"
    scale, shown = {"m": (1e3, "mm"), "rad": (1e3, "mrad")}.get(unit, (1.0, unit))
    return np.asarray(ds["displacement"].sel(dof=dof).values) * scale, shown


def _end_line(ax: Axes, runs: Mapping[str, xr.Dataset], label: bool) -> None:
    ends = {float(ds.attrs["duration_s"]) for ds in runs.values()
            if ds.attrs.get("profile") != "cruise" and "duration_s" in ds.attrs}
    for t in sorted(ends):
        ax.axvline(t, color="0.55", lw=0.8, ls=":",
                   label="end of maneuver" if label and t == min(ends) else None)


def _response_axes(fig: Figure, runs: Mapping[str, xr.Dataset],
                   panels: list[tuple[str, str, str]], ncols: int) -> None:
    """One panel per (dof, axis label, sign note), every run overlaid."""
    labels = _labels(runs)
    nrows = math.ceil(len(panels) / ncols)
    axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False)
    for k, (ax, (dof, what, note)) in enumerate(zip(axes.flat, panels, strict=True)):
        for name, ds in runs.items():
            values, unit = _dof_series(ds, dof)
            ax.plot(*thin(ds["time"].values, values), label=labels[name] if k == 0 else None,
                    **_style(ds))
        ax.set_ylabel(f"{what} [{unit}]" + (f"\n({note})" if note else ""))
        ax.axhline(0.0, color="k", lw=0.5)
        _end_line(ax, runs, label=k == 0)
        ax.grid(lw=0.4, alpha=0.5)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.legend(loc="outside lower center", ncols=5, fontsize=8, frameon=False)


def maneuver_figure(runs: Mapping[str, xr.Dataset], direction: str) -> Figure:
    """Body pitch, heave and surge vs time for the runs of one ``direction`` (the paper's
    Figure 7), every profile overlaid.

    One figure per direction: braking mirrors accelerating in the linear model, so overlaying
    both would double the lines on identical scales without showing anything new, and the
    paper draws them apart too.
    """
    chosen = _select(runs, direction)
    fig = new_figure(10.0, 8.0)
    _response_axes(fig, chosen, [("body_pitch", "body pitch", "+ nose down"),
                                 ("body_heave", "body heave", "+ up"),
                                 ("body_surge", "body surge", "+ forward of the reference")], 1)
    fig.suptitle(f"Body motion while {direction}", fontweight="bold")
    return fig


def magnet_figure(runs: Mapping[str, xr.Dataset], direction: str) -> Figure:
    """Front and rear magnet module vertical (top row) and longitudinal (bottom row) motion
    vs time for the runs of one ``direction`` (the paper's Figure 8); rows share their scale so
    front and rear compare directly."""
    chosen = _select(runs, direction)
    fig = new_figure(12.0, 7.0)
    _response_axes(fig, chosen, [("front_heave", "front magnet heave", "+ up"),
                                 ("rear_heave", "rear magnet heave", "+ up"),
                                 ("front_surge", "front magnet surge", "+ forward"),
                                 ("rear_surge", "rear magnet surge", "+ forward")], 2)
    axes = fig.axes
    for row in (axes[0:2], axes[2:4]):
        lo = min(a.get_ylim()[0] for a in row)
        hi = max(a.get_ylim()[1] for a in row)
        for a in row:
            a.set_ylim(lo, hi)
    fig.suptitle(f"Magnet modules while {direction}", fontweight="bold")
    return fig


def _min_gap(ds: xr.Dataset, magnets: bool) -> np.ndarray | None:
    """The smallest magnet-array gap (``magnets``) or cushion gap at each time."""
    kinds = [ElementKind(str(k)) for k in ds["gap_kind"].values]
    mask = np.array([k.is_magnet if magnets else k is ElementKind.CUSHION for k in kinds],
                    dtype=bool)
    if not mask.any():
        return None
    return np.asarray(ds["gap"].values)[:, mask].min(axis=1)


def _directions(runs: Mapping[str, xr.Dataset]) -> list[str]:
    found = list(dict.fromkeys(str(ds.attrs.get("direction", "")) for ds in runs.values()))
    return sorted(found, key=lambda d: DIRECTIONS.index(d) if d in DIRECTIONS else 99)


def _touchdown(row: list[Axes], smallest: list[float]) -> None:
    """The zero-gap line on a row of axes sharing their scale, in view when the gaps come
    within half their largest value of it; otherwise each panel states its margin."""
    lo, hi = row[0].get_ylim()
    if lo < 0.5 * hi:
        for ax in row:
            ax.axhline(0.0, color="#c00000", lw=1.5, label="touchdown (zero gap)")
        row[0].set_ylim(min(lo, 0.0) - 0.03 * (hi - min(lo, 0.0)), hi)
        return
    for ax, margin in zip(row, smallest, strict=True):
        ax.text(0.01, 0.02, f"touchdown (zero gap) off scale: margin {margin:.4g} mm",
                transform=ax.transAxes, fontsize=7, color="#c00000")


def gap_figure(runs: Mapping[str, xr.Dataset]) -> Figure:
    """Smallest cushion gap (top) and smallest magnet gap (bottom) [mm] vs time, one column per
    direction, with the touchdown line at zero gap where the gaps come near it; each legend
    entry gives the run's minimum."""
    if not runs:
        raise ValueError("gap_figure needs at least one run")
    dirs = _directions(runs)
    fig = new_figure(6.0 * len(dirs), 7.0)
    axes = fig.subplots(2, len(dirs), sharex=True, sharey="row", squeeze=False)
    for row, (magnets, what) in enumerate(((False, "smallest cushion gap"),
                                           (True, "smallest magnet gap"))):
        smallest = []
        for col, direction in enumerate(dirs):
            chosen = _select(runs, direction)
            labels = _labels(chosen)
            ax = axes[row, col]
            low = math.inf
            for name, ds in chosen.items():
                gap = _min_gap(ds, magnets)
                if gap is not None:
                    low = min(low, float(gap.min()) * 1e3)
                    ax.plot(*thin(ds["time"].values, gap * 1e3), **_style(ds),
                            label=f"{labels[name]}: min {gap.min() * 1e3:.4g} mm")
            smallest.append(low)
            ax.set_ylabel(f"{what} [mm]")
            ax.set_title(f"{what}, {direction}", fontsize=9)
            ax.grid(lw=0.4, alpha=0.5)
        _touchdown(list(axes[row]), smallest)
        for ax in axes[row]:
            ax.legend(fontsize=7, loc="lower right")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return fig


def profile_figure(runs: Mapping[str, xr.Dataset]) -> Figure:
    """Reference acceleration a(t) [m/s², g on the right] and speed change
    v(t) = int_0^t a [m/s, km/h on the right] of every run, one column per direction."""
    if not runs:
        raise ValueError("profile_figure needs at least one run")
    dirs = _directions(runs)
    fig = new_figure(6.0 * len(dirs), 6.0)
    axes = fig.subplots(2, len(dirs), sharex=True, squeeze=False)
    for col, direction in enumerate(dirs):
        chosen = _select(runs, direction)
        labels = _labels(chosen)
        top, bottom = axes[0, col], axes[1, col]
        for name, ds in chosen.items():
            t = ds["time"].values
            top.plot(*thin(t, ds["profile_accel"].values), label=labels[name], **_style(ds))
            bottom.plot(*thin(t, ds["profile_speed"].values), **_style(ds))
        top.set_ylabel("a(t) [m/s²]")
        top.secondary_yaxis("right", functions=(lambda a: a / G0, lambda g: g * G0)
                            ).set_ylabel("[g]")
        bottom.set_ylabel("speed change v(t) [m/s]")
        bottom.secondary_yaxis("right", functions=(lambda v: v * 3.6, lambda k: k / 3.6)
                               ).set_ylabel("[km/h]")
        bottom.set_xlabel("time [s]")
        top.set_title(direction, fontsize=9)
        top.legend(fontsize=7)
        for ax in (top, bottom):
            ax.grid(lw=0.4, alpha=0.5)
    return fig


# ---------------------------------------------------------------- all of a study

#: What each run-based figure reads of a run (the rest is dropped before it is sent to a
#: worker process): data variables, and whether it shows one direction only.
_READS = {"maneuver": (("displacement",), True), "magnets": (("displacement",), True),
          "gaps": (("gap",), False), "profiles": (("profile_accel", "profile_speed"), False)}


def study_figure_names(runs: Mapping[str, xr.Dataset] | None = None) -> list[str]:
    """The names of a study's figures, in the report's order: ``layout``, ``modes`` and, with
    runs, ``maneuver-<direction>``, ``magnets-<direction>``, ``gaps`` and ``profiles``."""
    names = ["layout", "modes"]
    if runs:
        dirs = _directions(runs)
        names += [f"maneuver-{d}" for d in dirs] + [f"magnets-{d}" for d in dirs]
        names += ["gaps", "profiles"]
    return names


def figure_runs(name: str, runs: Mapping[str, xr.Dataset] | None
                ) -> dict[str, xr.Dataset] | None:
    """The part of ``runs`` that figure ``name`` draws: its direction's runs and the variables
    it plots, with their coordinates and attributes (None for the figures without runs).
    Drawing from it gives the same figure as drawing from ``runs``."""
    base, _, direction = name.partition("-")
    if base not in _READS or not runs:
        return None
    variables, one_direction = _READS[base]
    chosen = _select(runs, direction) if one_direction else dict(runs)
    return {n: ds[list(variables)] for n, ds in chosen.items()}


def study_figure(name: str, design: Design, equilibrium: Equilibrium,
                 modal_results: Mapping[str, ModalResult],
                 runs: Mapping[str, xr.Dataset] | None = None, dpi: int = 100) -> bytes:
    """One figure of :func:`study_figure_names` as PNG bytes.

    Parameters
    ----------
    name : str
        ``layout``, ``modes``, ``maneuver-<direction>``, ``magnets-<direction>``, ``gaps`` or
        ``profiles``.
    design, equilibrium, modal_results
        The design, its trim and the modes of each view.
    runs : mapping of str to xarray.Dataset, optional
        The runs (all of them, or :func:`figure_runs` of this figure).
    dpi : int
        Resolution of the PNG.

    Returns
    -------
    bytes

    Raises
    ------
    ValueError
        For an unknown name, or a run-based figure without runs.
    """
    base, _, direction = name.partition("-")
    if name == "layout":
        return png(layout_figure(design, equilibrium), dpi)
    if name == "modes":
        return png(mode_shape_figure(modal_results), dpi)
    if base not in _READS:
        raise ValueError(f"no study figure named {name!r}")
    if not runs:
        raise ValueError(f"figure {name!r} needs runs")
    if base == "maneuver":
        return png(maneuver_figure(runs, direction), dpi)
    if base == "magnets":
        return png(magnet_figure(runs, direction), dpi)
    return png(gap_figure(runs) if base == "gaps" else profile_figure(runs), dpi)


def study_figures(design: Design, equilibrium: Equilibrium,
                  modal_results: Mapping[str, ModalResult],
                  runs: Mapping[str, xr.Dataset] | None = None, dpi: int = 100
                  ) -> dict[str, bytes]:
    """Every figure of a study as PNG bytes, keyed by name (:func:`study_figure_names`, see
    :func:`caption`)."""
    return {name: study_figure(name, design, equilibrium, modal_results, runs, dpi)
            for name in study_figure_names(runs)}
