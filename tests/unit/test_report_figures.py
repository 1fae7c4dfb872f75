"""Figures of the report: each renders, its PNG decodes, and it draws the data it is given.

Time responses here are synthetic Datasets on the time-response schema (damped sinusoids of
known amplitude), so each test knows exactly what every line must hold; the layout and mode
figures use the real default design.
"""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
from matplotlib.image import imread
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle

from podsim.analysis.modal import ModalResult, modes
from podsim.core.constants import G0
from podsim.design import Design
from podsim.equilibrium import Equilibrium, solve
from podsim.models.views import build
from podsim.report import figures as F

DOFS = ["body_surge", "body_heave", "body_pitch", "front_surge", "front_heave", "rear_surge",
        "rear_heave"]
UNITS = ["m", "m", "rad", "m", "m", "m", "m"]
GAPS = ["c01", "c02", "c03", "front-left", "rear-left"]
GAP_KINDS = ["cushion", "cushion", "cushion", "eds", "eds"]
N = 301


def synthetic_run(profile: str, direction: str, amplitude: float, cushion_gap: float = 1e-3,
                  duration: float = 10.0) -> xr.Dataset:
    """A run on the schema of ``podsim.analysis.timeresponse.simulate``: each DOF i moves as
    ``sign * amplitude * (i + 1) * exp(-t/2) sin(8 pi t)``, gaps follow body heave."""
    t = np.linspace(0.0, 15.0, N)
    sign = 1.0 if direction == "accelerating" else -1.0
    shape = np.exp(-t / 2.0) * np.sin(8 * np.pi * t)
    q = sign * amplitude * shape[:, None] * np.arange(1.0, 8.0)[None, :]
    mean = 0.0 if profile == "cruise" else sign * 0.5 * G0
    on = t < duration
    accel = {"cruise": np.zeros_like(t), "constant": np.where(on, mean, 0.0),
             "linear": np.where(on, 2 * mean * (1 - t / duration), 0.0)}[profile]
    speed = np.concatenate([[0.0], np.cumsum(0.5 * (accel[1:] + accel[:-1]) * np.diff(t))])
    static = np.array([cushion_gap, 1.1 * cushion_gap, 1.2 * cushion_gap, 0.025, 0.0251])
    gap = static[None, :] + q[:, [1]] * np.array([1.0, 1.0, 1.0, 0.5, 0.5])[None, :]
    return xr.Dataset(
        {"displacement": (("time", "dof"), q),
         "velocity": (("time", "dof"), np.gradient(q, t, axis=0)),
         "acceleration": (("time", "dof"), np.zeros_like(q)),
         "quasi_static": (("time", "dof"), np.zeros_like(q)), "dynamic": (("time", "dof"), q),
         "gap": (("time", "gap_element"), gap),
         "force": (("time", "element"), 1e6 * q[:, [1, 1]]),
         "profile_accel": (("time",), accel), "profile_speed": (("time",), speed)},
        coords={"time": t, "dof": DOFS, "dof_unit": ("dof", UNITS),
                "element": ["c01", "front-link-vertical"],
                "element_kind": ("element", ["cushion", "link-vertical"]),
                "gap_element": GAPS, "gap_kind": ("gap_element", GAP_KINDS)},
        attrs={"podsim_version": "test", "design": "synthetic", "design_sha256": "0" * 64,
               "model": "7dof", "profile": profile, "direction": direction,
               "mean_accel_m_s2": mean, "duration_s": duration, "solver": "synthetic"})


@pytest.fixture(scope="module")
def runs() -> dict[str, xr.Dataset]:
    amp = {"cruise": 0.0, "constant": 1e-4, "linear": 2e-4}
    return {f"{d}-{p}": synthetic_run(p, d, a) for d in ("accelerating", "braking")
            for p, a in amp.items()}


@pytest.fixture(scope="module")
def equilibrium(design: Design) -> Equilibrium:
    return solve(design)


@pytest.fixture(scope="module")
def modal(equilibrium: Equilibrium) -> dict[str, ModalResult]:
    return {view: modes(build(equilibrium, view)) for view in ("3dof", "7dof")}


def decode(data: bytes) -> np.ndarray:
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    return imread(io.BytesIO(data), format="png")


def data_lines(ax: object) -> list[Line2D]:
    """The lines of an axes that carry a time series (not the zero or end-of-maneuver lines)."""
    return [ln for ln in ax.get_lines() if len(ln.get_xdata()) == N]  # type: ignore[attr-defined]


def test_png_decodes_at_the_figure_size() -> None:
    fig = F.new_figure(3.0, 2.0)
    fig.add_subplot().plot([0, 1], [0, 1])
    image = decode(F.png(fig, dpi=50))
    assert image.shape[:2] == (100, 150)
    assert F.png(fig, dpi=50) == F.png(fig, dpi=50)  # no timestamp: reproducible bytes


def test_layout_draws_every_cushion_array_and_the_cg(design: Design,
                                                     equilibrium: Equilibrium) -> None:
    fig = F.layout_figure(design, equilibrium)
    top, side, _front = fig.axes
    assert "top view" in top.get_title() and "side view" in side.get_title()
    assert all("[m]" in ax.get_xlabel() and "[m]" in ax.get_ylabel() for ax in fig.axes)
    circles = [p for p in top.patches if isinstance(p, Circle) and p.get_fill()]
    centres = sorted((round(c.center[0], 9), round(c.center[1], 9)) for c in circles)
    assert centres == sorted((round(c.x, 9), round(c.y, 9)) for c in design.cushions)
    radius = {design.pads[c.pad].footprint_radius for c in design.cushions}
    assert {c.radius for c in circles} == radius
    arrays = [p for p in top.patches if isinstance(p, Rectangle) and p.get_fill()]
    assert len(arrays) == len(design.magnets)
    lengths = sorted(round(p.get_width(), 9) for p in arrays)
    assert lengths == sorted(round(m.length, 9) for m in design.magnets)
    outline = [p for p in top.patches if isinstance(p, Rectangle) and not p.get_fill()]
    assert outline and outline[0].get_width() == pytest.approx(design.body.envelope.length)
    cg = [ln for ln in top.get_lines() if str(ln.get_label()).startswith("CG")]
    assert cg and cg[0].get_xdata()[0] == pytest.approx(equilibrium.parts.mass.cg[0])
    assert decode(F.png(fig, dpi=40)).shape[0] > 100


def test_layout_of_the_asymmetric_pod_shows_its_off_centre_cg() -> None:
    from podsim.api import explicit as load_explicit

    explicit, _ = load_explicit("asymmetric-pod")
    eq = solve(explicit)
    top = F.layout_figure(explicit, eq).axes[0]
    labels = [str(ln.get_label()) for ln in top.get_lines()]
    cg_x = eq.parts.mass.cg[0]
    assert f"CG (x = {cg_x:+.3f} m)" in labels
    assert any(lb.startswith("cushion centroid") and f"{cg_x:+.3f}" not in lb for lb in labels)


def test_mode_shapes_one_panel_per_mode_with_its_shape(modal: dict[str, ModalResult]) -> None:
    fig = F.mode_shape_figure(modal)
    panels = [ax for ax in fig.axes if ax.axison]
    every = [m for r in modal.values() for m in r.modes]
    assert len(panels) == len(every) == 10
    for ax, mode in zip(panels, every, strict=True):
        widths = [bar.get_width() for bar in ax.patches]
        assert widths == pytest.approx(list(mode.shape.values()))
        assert max(abs(w) for w in widths) == pytest.approx(1.0)
        assert f"{mode.frequency_hz:.3g} Hz" in ax.get_title(loc="left")
        assert ("(rigid)" in ax.get_title(loc="left")) == mode.rigid
    assert any(m.rigid for m in every)  # the 7-DOF surge mode: the marking is exercised
    labels = [t.get_text() for t in panels[0].get_yticklabels()]
    first = next(iter(modal.values()))
    assert labels == [f"{d} [{first.dof_units[d]}]" for d in first.dofs]
    decode(F.png(fig, dpi=40))


def test_mode_shapes_need_a_view() -> None:
    with pytest.raises(ValueError, match="at least one view"):
        F.mode_shape_figure({})


def test_maneuver_figure_overlays_the_runs_of_one_direction_in_mm_and_mrad(
        runs: dict[str, xr.Dataset]) -> None:
    fig = F.maneuver_figure(runs, "braking")
    assert len(fig.axes) == 3
    for ax, dof, unit in zip(fig.axes, ("body_pitch", "body_heave", "body_surge"),
                             ("[mrad]", "[mm]", "[mm]"), strict=True):
        assert unit in ax.get_ylabel()
        lines = data_lines(ax)
        assert len(lines) == 3  # cruise, constant, linear of braking only
        expected = [runs[f"braking-{p}"]["displacement"].sel(dof=dof).values * 1e3
                    for p in ("cruise", "constant", "linear")]
        for line, values in zip(lines, expected, strict=True):
            np.testing.assert_allclose(line.get_ydata(), values)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[:3] == ["cruise", "constant, mean 0.5 g", "linear, mean 0.5 g"]
    assert "end of maneuver" in labels
    decode(F.png(fig, dpi=40))


def test_maneuver_figure_unknown_direction_says_what_there_is(
        runs: dict[str, xr.Dataset]) -> None:
    with pytest.raises(ValueError, match=r"no run with direction 'coasting'.*accelerating"):
        F.maneuver_figure(runs, "coasting")


def test_magnet_figure_front_and_rear_share_a_scale_per_row(runs: dict[str, xr.Dataset]) -> None:
    fig = F.magnet_figure(runs, "accelerating")
    assert len(fig.axes) == 4
    heave_f, heave_r, surge_f, surge_r = fig.axes
    assert heave_f.get_ylim() == heave_r.get_ylim()
    assert surge_f.get_ylim() == surge_r.get_ylim()
    linear = runs["accelerating-linear"]["displacement"]
    for ax, dof in zip(fig.axes, ("front_heave", "rear_heave", "front_surge", "rear_surge"),
                       strict=True):
        np.testing.assert_allclose(data_lines(ax)[-1].get_ydata(),
                                   linear.sel(dof=dof).values * 1e3)
    decode(F.png(fig, dpi=40))


def test_gap_figure_minimum_gaps_and_touchdown_line(runs: dict[str, xr.Dataset]) -> None:
    near = dict(runs)
    near["braking-linear"] = synthetic_run("linear", "braking", 2e-4, cushion_gap=2e-4)
    fig = F.gap_figure(near)
    cushion_acc, cushion_brk, _magnet_acc, magnet_brk = fig.axes
    for ax in (cushion_acc, cushion_brk):
        zero = [ln for ln in ax.get_lines() if ln.get_label() == "touchdown (zero gap)"]
        assert zero and list(zero[0].get_ydata()) == [0.0, 0.0]
        assert ax.get_ylim()[0] < 0.0
    ds = near["braking-linear"]
    smallest = ds["gap"].values[:, :3].min(axis=1) * 1e3
    np.testing.assert_allclose(data_lines(cushion_brk)[-1].get_ydata(), smallest)
    assert smallest.min() < 0.0  # this run touches down; the figure must show it below zero
    # magnet gaps stay near 25 mm: zero is off scale and the margin is written instead
    texts = [t.get_text() for t in magnet_brk.texts]
    margin = min(r["gap"].values[:, 3:].min() for r in near.values()
                 if r.attrs["direction"] == "braking") * 1e3
    assert texts == [f"touchdown (zero gap) off scale: margin {margin:.4g} mm"]
    legend = [t.get_text() for t in cushion_brk.get_legend().get_texts()]
    assert f"linear, mean 0.5 g: min {smallest.min():.4g} mm" in legend
    decode(F.png(fig, dpi=40))


def test_profile_figure_draws_a_and_v_of_every_run(runs: dict[str, xr.Dataset]) -> None:
    fig = F.profile_figure(runs)
    main = [ax for ax in fig.axes if "a(t)" in ax.get_ylabel() or "v(t)" in ax.get_ylabel()]
    assert len(main) == 4
    acc_a = main[0]
    lines = data_lines(acc_a)
    assert len(lines) == 3
    np.testing.assert_allclose(lines[-1].get_ydata(),
                               runs["accelerating-linear"]["profile_accel"].values)
    assert lines[-1].get_ydata()[0] == pytest.approx(2 * 0.5 * G0)
    secondary = {child.get_ylabel() for ax in main for child in ax.child_axes}
    assert secondary == {"[g]", "[km/h]"}  # the same quantity in the other unit, on the right
    decode(F.png(fig, dpi=40))


def test_study_figures_names_captions_and_png(design: Design, equilibrium: Equilibrium,
                                              modal: dict[str, ModalResult],
                                              runs: dict[str, xr.Dataset]) -> None:
    both = {n: r for n, r in runs.items() if n.endswith("linear")}
    figs = F.study_figures(design, equilibrium, modal, both, dpi=30)
    assert list(figs) == ["layout", "modes", "maneuver-accelerating", "maneuver-braking",
                          "magnets-accelerating", "magnets-braking", "gaps", "profiles"]
    for name, data in figs.items():
        assert decode(data).ndim == 3
        assert F.caption(name) != name
    assert "braking" in F.caption("magnets-braking")
    assert list(F.study_figures(design, equilibrium, modal, dpi=30)) == ["layout", "modes"]


def test_no_matplotlib_at_import_and_no_pyplot_ever() -> None:
    code = ("import sys, podsim.report.figures as F\n"
            "assert 'matplotlib' not in sys.modules, 'imported at import time'\n"
            "fig = F.new_figure(1, 1); fig.add_subplot().plot([0, 1]); F.png(fig, 20)\n"
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot was used'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=False)
    assert res.returncode == 0, res.stderr


def test_thin_keeps_every_extreme_in_time_order() -> None:
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 15.0, 30001)  # a study run: 15 s at 0.5 ms
    y = np.cumsum(rng.standard_normal(t.size))
    y[25000:] = np.nan  # after a touchdown
    tt, yy = F.thin(t, y, most=1000)
    assert len(tt) <= 1002 and np.all(np.diff(tt) > 0)
    assert np.nanmax(yy) == np.nanmax(y) and np.nanmin(yy) == np.nanmin(y)
    assert tt[0] == t[0] and tt[-1] == t[-1]
    assert np.array_equal(yy[~np.isnan(yy)], y[np.searchsorted(t, tt)][~np.isnan(yy)])
    assert np.isnan(yy[tt > 16.7]).all() and np.isnan(yy).any()  # the gap stays a gap
    # every run of samples (ceil(30001 / 500) = 61 each) keeps its own extremes: the drawn
    # band is the data's band
    for a in range(0, 25000 - 61, 61):
        inside = (t[a] <= tt) & (tt <= t[a + 60])
        assert yy[inside].max() == y[a:a + 61].max() and yy[inside].min() == y[a:a + 61].min()
    short = np.linspace(0.0, 1.0, 500)
    assert F.thin(short, short, most=1000)[0] is short  # nothing to thin


def test_a_long_run_is_drawn_thinned_with_its_peaks(runs: dict[str, xr.Dataset]) -> None:
    t = np.linspace(0.0, 15.0, 30001)
    fine = runs["braking-linear"].interp(time=t)
    fig = F.maneuver_figure({"braking-linear": fine}, "braking")
    line = max(fig.axes[1].get_lines(), key=lambda ln: len(ln.get_xdata()))
    heave = fine["displacement"].sel(dof="body_heave").values * 1e3
    assert len(line.get_xdata()) <= F.MAX_POINTS + 2
    assert max(line.get_ydata()) == heave.max() and min(line.get_ydata()) == heave.min()
