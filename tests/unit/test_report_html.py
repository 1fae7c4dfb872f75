"""The HTML and Markdown reports: self-contained, escaped, every figure and every number there.

The summary is the study's real one for the default design (sizing, equilibrium, modes) plus
maneuver measures, claims and a verification block with chosen values, so each test can look
for exact numbers.
"""

from __future__ import annotations

import base64
import copy
import re
from html.parser import HTMLParser
from typing import Any

import pytest

from podsim.analysis.modal import modes
from podsim.design import Design, Intent, design_hash
from podsim.equilibrium import solve
from podsim.models.views import build
from podsim.report import tables
from podsim.report.figures import new_figure, png
from podsim.report.html import png_size, render_html
from podsim.report.markdown import render_markdown
from podsim.sizing import report

EVIL = '<script>alert("x")</script> & <b>'
DOF_KEYS = tables.DOF_KEYS


def _measures(scale: float) -> dict[str, float]:
    return {k: scale * (i + 1) for i, k in enumerate(DOF_KEYS)}


@pytest.fixture(scope="module")
def built(design: Design, intent: Intent) -> tuple[dict[str, Any], list[Any]]:
    rep = report(design, intent)
    eq = solve(design)
    modal = {v: modes(build(eq, v)).to_dict() for v in ("3dof", "7dof")}
    summary: dict[str, Any] = {
        "podsim_version": "9.8.7", "design": {"name": design.name, "sha256": design_hash(design),
                                              "source": "industrial-pod"},
        "sizing": rep.to_dict(), "equilibrium": eq.to_dict(),
        "modes": {v: d["modes"] for v, d in modal.items()}, "modal_analysis": modal,
        "stiffness": tables.stiffness_rows(build(eq, "7dof")),
        "maneuvers": [
            {"name": "accelerating-linear", "direction": "accelerating", "profile": "linear",
             "mean_accel_m_s2": 4.903325, "duration_s": 10.0, "peak": _measures(1.2346e-4),
             "dynamic_peak": _measures(6.789e-5),
             "settling_time_s": {**_measures(1.5), "body_surge_m": None},
             "min_cushion_gap_m": 6.4321e-4, "min_magnet_gap_m": 0.0234567},
            {"name": "braking-cruise", "direction": "braking", "profile": "cruise",
             "mean_accel_m_s2": 0.0, "duration_s": 10.0, "peak": _measures(0.0),
             "dynamic_peak": _measures(0.0), "settling_time_s": dict.fromkeys(DOF_KEYS),
             "min_cushion_gap_m": 7.4076e-4, "min_magnet_gap_m": 0.0248848}],
        "claims": [
            {"claim": "4. cruise gives zero vibration", "holds": True, "evidence": "peak 0 m"},
            {"claim": "5. constant beats linear", "holds": False, "evidence": EVIL},
            {"claim": "6. magnets peak within 1 s", "holds": None, "evidence": "not run"}],
        "verification": {"views": {"3dof": {
            "modes": [{"mode": 1, "rigid": False, "description": "pure roll",
                       "f_ours_hz": 3.28006, "f_mujoco_hz": 3.28007, "f_symbolic_hz": 3.28006,
                       "rel_error_mujoco": 3.0e-6, "rel_error_symbolic": 0.0,
                       "mac_mujoco": 0.9999991, "mac_symbolic": 1.0}],
            "checks": [{"name": "frequency, ours vs MuJoCo (relative)", "value": 3.0e-6,
                        "limit": 0.005, "passed": True}]}}},
        "warnings": [EVIL],
    }
    return summary, rep.rows


@pytest.fixture(scope="module")
def figures() -> dict[str, bytes]:
    out = {}
    for name, size in (("layout", (2.0, 1.0)), ("modes", (1.0, 1.5))):
        fig = new_figure(*size)
        fig.add_subplot().plot([0, 1], [1, 0])
        out[name] = png(fig, dpi=20)
    return out


@pytest.fixture(scope="module")
def page(built: tuple[dict[str, Any], list[Any]], figures: dict[str, bytes]) -> str:
    summary, rows = built
    return render_html(summary, figures, sizing_rows=rows,
                       captions={"modes": "caption with <angle> & ampersand"})


class _Collect(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.sections: dict[str, list[str]] = {}
        self._section: str | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        self.tags.append((tag, a))
        if tag == "section":
            self._section = a.get("id")
            self.sections[str(self._section)] = []

    def handle_data(self, data: str) -> None:
        if self._section is not None:
            self.sections[self._section].append(data)


def parse(text: str) -> _Collect:
    p = _Collect()
    p.feed(text)
    return p


def section_text(text: str, sid: str) -> str:
    return " ".join(parse(text).sections[sid])


def test_self_contained_no_outside_reference(page: str) -> None:
    assert "http://" not in page and "https://" not in page
    assert "<script" not in page.lower() and "<link" not in page.lower()
    assert "@import" not in page and "url(" not in page
    tags = parse(page).tags
    for tag, attrs in tags:
        if "src" in attrs:
            assert tag == "img" and str(attrs["src"]).startswith("data:image/png;base64,")
        if "href" in attrs:
            assert str(attrs["href"]).startswith("#"), attrs["href"]
    ids = {a["id"] for _, a in tags if a.get("id")}
    assert {str(a["href"])[1:] for _, a in tags if a.get("href")} <= ids  # anchors resolve


def test_every_figure_embedded_in_order_with_size_and_caption(page: str,
                                                              figures: dict[str, bytes]) -> None:
    imgs = [a for tag, a in parse(page).tags if tag == "img"]
    assert len(imgs) == len(figures)
    for attrs, (name, data) in zip(imgs, figures.items(), strict=True):
        src = str(attrs["src"])
        assert base64.b64decode(src.split(",", 1)[1]) == data
        w, h = png_size(data)
        assert (attrs["width"], attrs["height"]) == (str(w), str(h))
        assert f'id="fig-{name}"' in page
    assert "caption with &lt;angle&gt; &amp; ampersand" in page
    assert "The design itself" in page  # the default caption of "layout"


def test_text_from_the_summary_is_escaped(page: str) -> None:
    assert EVIL not in page
    assert "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &lt;b&gt;" in page
    assert page.count("&lt;script&gt;") == 2  # claim evidence and warning


def test_provenance_has_no_date_and_the_output_is_reproducible(
        built: tuple[dict[str, Any], list[Any]], figures: dict[str, bytes], page: str) -> None:
    summary, rows = built
    text = section_text(page, "provenance")
    assert "9.8.7" in text and summary["design"]["sha256"] in text and "industrial-pod" in text
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", page)
    assert render_html(summary, figures, sizing_rows=rows,
                       captions={"modes": "caption with <angle> & ampersand"}) == page


def test_tables_hold_the_summary_numbers(built: tuple[dict[str, Any], list[Any]],
                                         page: str) -> None:
    summary, rows = built
    sizing = section_text(page, "sizing")
    for row in rows:
        assert str(row.label).strip() in sizing
    assert f"{summary['sizing']['air_mass_flow_kg_s']:.6g}" in sizing
    eq = section_text(page, "equilibrium")
    assert f"{summary['equilibrium']['pitch_rad'] * 1e3:.5g}" in eq
    for el in summary["equilibrium"]["elements"]:
        assert el["name"] in eq and f"{el['gap_m'] * 1e3:.4f}" in eq
    stiff = section_text(page, "stiffness")
    for r in summary["stiffness"]:
        assert r["kind"] in stiff and f"{r['stiffness_N_per_m']:.4g}" in stiff
    assert {"cushion", "eds", "link-vertical", "link-longitudinal"} <= {
        r["kind"] for r in summary["stiffness"]}
    modes_text = section_text(page, "modes")
    for data in summary["modal_analysis"].values():
        for m in data["modes"]:
            assert f"{m['frequency_hz']:.4g}" in modes_text and m["description"] in modes_text
    man = section_text(page, "maneuvers")
    assert "0.6432" in man and "23.457" in man  # min cushion gap, min magnet gap [mm]
    assert "0.1235" in man and "0.8642" in man  # peak body surge, rear heave (x 7) [mm]
    assert "0.2037" in man  # dynamic peak of the third DOF, body pitch (x 3) [mrad]
    assert "body pitch [mrad]" in man and "rear heave [mm]" in man
    ver = section_text(page, "verification")
    assert "MuJoCo" in ver and "3.28007" in ver and "0.999999" in ver and "pass" in ver


def test_claims_verdicts(page: str) -> None:
    claims = section_text(page, "claims")
    assert "4. cruise gives zero vibration" in claims
    assert ['holds', 'does not hold', 'not judged'] == re.findall(
        r'class="verdict (?:holds|fails|unjudged)">([^<]+)<', page)


def test_absent_sections_are_left_out(built: tuple[dict[str, Any], list[Any]]) -> None:
    summary = {k: v for k, v in built[0].items()
               if k not in ("maneuvers", "claims", "verification", "stiffness", "warnings")}
    summary["sizing"] = {**summary["sizing"], "warnings": []}
    summary["modal_analysis"] = {v: {**d, "warnings": []}
                                 for v, d in summary["modal_analysis"].items()}
    text = render_html(summary, {})
    ids = {a.get("id") for _, a in parse(text).tags if a.get("id")}
    assert "maneuvers" not in ids and "verification" not in ids and "figures" not in ids
    assert "warnings" not in ids
    assert "No claims were judged in this study." in text
    # without "stiffness" the table comes from the equilibrium's own cushions and arrays
    stiff = section_text(text, "stiffness")
    total = sum(e["stiffness_N_per_m"] for e in summary["equilibrium"]["elements"]
                if e["kind"] == "cushion")
    assert f"{total:.4g}" in stiff
    # without the labelled rows the sizing table reads units off the keys
    sizing = section_text(text, "sizing")
    assert "transition speed" in sizing and "m/s" in sizing and "kg/s" in sizing
    bare = render_html({"podsim_version": "1", "design": {"name": "x", "sha256": "y"}}, {})
    assert "podsim study: x" in bare


def test_a_figure_that_is_not_png_is_refused(built: tuple[dict[str, Any], list[Any]]) -> None:
    with pytest.raises(ValueError, match=r"figure 'broken'.*not PNG"):
        render_html(built[0], {"broken": b"GIF89a not a png at all"})


def test_split_unit_reads_suffixes() -> None:
    assert tables.split_unit("transition_speed_m_s") == ("transition speed", "m/s")
    assert tables.split_unit("air_mass_flow_kg_s") == ("air mass flow", "kg/s")
    assert tables.split_unit("supply_pressure_Pa.main") == ("supply pressure (main)", "Pa")
    assert tables.split_unit("cushion_count") == ("cushion count", "")
    assert tables.dof_heading("body_pitch_rad") == ("body pitch", 1e3, "mrad")


def test_markdown_report(built: tuple[dict[str, Any], list[Any]]) -> None:
    summary, rows = built
    md = render_markdown(summary, rows, figures=["layout", "maneuver-braking"])
    assert md.startswith(f"# podsim study: {summary['design']['name']}\n")
    for heading in ("## Sizing", "## Static equilibrium", "## Stiffness and damping",
                    "## Modes: 3dof", "## Modes: 7dof", "## Maneuvers", "## The paper's claims",
                    "## Verification", "## Warnings", "## Figures"):
        assert f"\n{heading}" in md, heading
    assert ("| element | kind | x [m] | y [m] | gap [mm] | force [N] | k [N/m] | c [N s/m] |"
            in md)
    first = summary["modal_analysis"]["7dof"]["modes"][1]
    assert f"| {first['number']} | {first['frequency_hz']:.4g} |" in md
    assert "](figures/layout.png)" in md and "](figures/maneuver-braking.png)" in md
    assert "| accelerating-linear | accelerating | linear |" in md
    assert "<script>" not in md and "&lt;script&gt;" in md  # no raw HTML from the summary
    assert "| 5. constant beats linear | does not hold |" in md
    blocks: list[list[str]] = [[]]
    for ln in md.splitlines():  # contiguous table lines form one table
        if ln.startswith("|"):
            blocks[-1].append(ln)
        elif blocks[-1]:
            blocks.append([])
    assert len([b for b in blocks if b]) >= 10
    for block in blocks:  # pipes inside cells are escaped, so every row has the header's cells
        counts = {len(re.split(r"(?<!\\)\|", ln)) for ln in block}
        assert len(counts) <= 1, block[:3]
    evil = copy.deepcopy(summary)
    evil["claims"][0]["evidence"] = "a | b"
    assert "a \\| b" in render_markdown(evil, rows)
    assert render_markdown(summary, None).count("| transition speed | ") == 1
