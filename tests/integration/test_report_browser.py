"""The HTML report in a real headless Chromium: it loads, every figure is there and decodes,
and a screenshot is kept.

The report is built from the default design's real results: sizing, equilibrium, 3-DOF and
7-DOF modes, and two real 7-DOF maneuver runs (constant and linear, accelerating), with the
layout, mode-shape, maneuver and gap figures, and the verdict it opens with (its gap criteria
switched off, so that no nonlinear maneuver runs here). The screenshot and the page go to
``$PODSIM_ARTIFACTS`` when set, else to pytest's temporary folder; the path is printed.
"""

from __future__ import annotations

import base64
import io
import os
import re
from pathlib import Path
from typing import Any

import browser
import numpy as np
import pytest
from matplotlib.image import imread

from podsim.design import Design, Intent
from podsim.report.html import png_size, render_html

_IMG = re.compile(r'<img\b[^>]*\bsrc="data:image/png;base64,([A-Za-z0-9+/=]+)"')


@pytest.fixture(scope="module")
def chromium() -> str:
    found = browser.find_chromium()  # a PODSIM_CHROMIUM that names nothing is an error
    if found is None:
        pytest.skip("no Chromium binary (chromium, chromium-browser, google-chrome or "
                    "PODSIM_CHROMIUM); `make system-deps` installs Debian's chromium as root")
    return found


@pytest.fixture(scope="module")
def artifacts(tmp_path_factory: pytest.TempPathFactory) -> Path:
    given = os.environ.get("PODSIM_ARTIFACTS")
    path = Path(given) if given else tmp_path_factory.mktemp("artifacts")
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="module")
def page(design: Design, intent: Intent, artifacts: Path) -> tuple[Path, dict[str, bytes]]:
    from podsim.analysis import maneuvers
    from podsim.analysis.claims import check
    from podsim.analysis.modal import modes
    from podsim.analysis.simulation import run, warnings
    from podsim.design import design_hash
    from podsim.equilibrium import solve
    from podsim.fitness.criteria import load_criteria
    from podsim.fitness.run import check_design
    from podsim.models.views import build
    from podsim.report import figures as F
    from podsim.report.tables import stiffness_rows
    from podsim.sizing import report
    from podsim.study import DesignInfo, StudySettings, StudySummary

    rep = report(design, intent)
    eq = solve(design)
    models = {view: build(eq, view) for view in ("3dof", "7dof")}
    modal = {view: modes(m) for view, m in models.items()}
    runs: dict[str, Any] = {}
    entries = []
    for kind in ("constant", "linear"):
        profile = maneuvers.standard(kind, 0.5 * 9.80665, 10.0, False)
        runs[profile.name], entry = run(models["7dof"], profile, t_end=15.0)
        entries.append(entry)
    summary = StudySummary(
        design=DesignInfo(design.name, design_hash(design), None), podsim_version="test",
        settings=StudySettings(profiles=("constant", "linear"), directions=("accelerating",)),
        sizing=rep, equilibrium=eq, stiffness=stiffness_rows(models["7dof"]), modes=modal,
        maneuvers=entries, claims=check(runs), warnings=warnings(entries), verification=None,
        verification_skipped="not run in this test",
        verdict=check_design(design, load_criteria({"cushion_gap": {"on": False},
                                                    "magnet_gap": {"on": False}}),
                             equilibrium=eq))
    figures = {"layout": F.png(F.layout_figure(design, eq), 80),
               "modes": F.png(F.mode_shape_figure(modal), 80),
               "maneuver-accelerating": F.png(F.maneuver_figure(runs, "accelerating"), 80),
               "gaps": F.png(F.gap_figure(runs), 80)}
    path = artifacts / "report.html"
    path.write_text(render_html(summary, figures), encoding="utf-8")
    return path, figures


@pytest.fixture(scope="module")
def probed(chromium: str, page: tuple[Path, dict[str, bytes]]) -> browser.Probe:
    return browser.probe(page[0], binary=chromium)


def test_report_loads_and_every_figure_is_in_the_dom(
        chromium: str, page: tuple[Path, dict[str, bytes]]) -> None:
    path, figures = page
    dom = browser.dump_dom(path, binary=chromium)
    assert "<h1>podsim study: industrial-pod-v1</h1>" in dom
    assert 'id="claims"' in dom and 'id="maneuvers"' in dom
    embedded = _IMG.findall(dom)
    assert len(embedded) == len(figures) == dom.count("<img")
    for data64, (name, data) in zip(embedded, figures.items(), strict=True):
        png = base64.b64decode(data64)
        assert png == data, name
        image = imread(io.BytesIO(png), format="png")  # decodes in full
        assert image.shape[1::-1] == png_size(png), name


def test_the_browser_decodes_every_figure_in_full(
        probed: browser.Probe, page: tuple[Path, dict[str, bytes]]) -> None:
    _, figures = page
    assert probed.done, "the page's load event never fired"
    assert len(probed.images) == len(figures)
    for img, (name, data) in zip(probed.images, figures.items(), strict=True):
        assert img.src_scheme == "data:image/png", name
        assert img.status == "decoded", (name, img)
        assert (img.natural_width, img.natural_height) == png_size(data), name
        assert (img.width_attr, img.height_attr) == tuple(map(str, png_size(data))), name
        assert img.opaque == 1.0, (name, img.opaque)  # every pixel drawn: none cut off
    assert probed.page_height > 2000


def test_screenshot_is_saved_as_an_artifact(chromium: str, page: tuple[Path, dict[str, bytes]],
                                            probed: browser.Probe, artifacts: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    shot = browser.screenshot(page[0], artifacts / "report-screenshot.png", binary=chromium)
    image = imread(shot, format="png")
    assert image.shape[1] == 1400
    assert image.shape[0] == min(probed.page_height, browser.MAX_SCREENSHOT_HEIGHT)
    assert float(np.std(image[..., :3])) > 0.05  # not a blank page
    with capsys.disabled():
        print(f"\nreport screenshot: {shot}\nreport page: {page[0]}")


def test_the_verdict_is_the_first_thing_a_reader_sees(
        chromium: str, page: tuple[Path, dict[str, bytes]], artifacts: Path) -> None:
    dom = browser.dump_dom(page[0], binary=chromium)
    assert dom.index('<section id="verdict">') < dom.index('<section id="provenance">')
    assert '<p class="answer fails" id="answer">FAIL: the pod is not fit to run' in dom
    shot = browser.screenshot(page[0], artifacts / "report-verdict.png", height=700,
                              binary=chromium)
    image = imread(shot, format="png")[..., :3]
    # The answer is drawn in its colours within the first screen: text #b42318 on #fdecea
    # (a PNG channel is a multiple of 1/255; 0.02 allows anti-aliasing next to the pixel).
    red = np.all(np.abs(image - np.array([0xB4, 0x23, 0x18]) / 255) < 0.02, axis=-1)
    pink = np.all(np.abs(image - np.array([0xFD, 0xEC, 0xEA]) / 255) < 0.02, axis=-1)
    assert red.sum() > 200 and pink.sum() > 5000
    assert np.flatnonzero(pink.any(axis=1))[0] < 300  # near the top, under the title


def test_browser_failures_say_what_happened(chromium: str, tmp_path: Path,
                                            page: tuple[Path, dict[str, bytes]]) -> None:
    with pytest.raises(browser.BrowserError, match="no such page"):
        browser.dump_dom(tmp_path / "missing.html", binary=chromium)
    with pytest.raises(browser.BrowserError, match=r"did not finish within 0\.01 s"):
        browser.dump_dom(page[0], binary=chromium, timeout=0.01)
    with pytest.raises(browser.BrowserError, match="PODSIM_CHROMIUM"):
        browser.find_chromium({"PODSIM_CHROMIUM": str(tmp_path / "no-such-browser")})
    assert browser.find_chromium({"PODSIM_CHROMIUM": chromium}) == chromium
