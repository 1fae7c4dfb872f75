"""The HTML and Markdown reports: self-contained, escaped, every figure and every number there.

The summary holds the default design's real sizing, equilibrium, stiffness and modes, plus
maneuver summaries, claims and a verification with chosen values, so each test can look for
exact numbers; all of it as the typed objects the study hands the report.
"""

from __future__ import annotations

import base64
import dataclasses
import re
from html.parser import HTMLParser

import pytest
from htmlpage import assert_self_contained

from podsim.analysis.claims import Claim
from podsim.analysis.modal import modes
from podsim.analysis.simulation import RunSummary
from podsim.design import Design, Intent, design_hash
from podsim.equilibrium import solve
from podsim.models.views import build
from podsim.report import tables
from podsim.report.figures import new_figure, png
from podsim.report.html import png_size, render_html
from podsim.report.markdown import render_markdown
from podsim.sizing import report
from podsim.study import DesignInfo, StudySettings, StudySummary
from podsim.verify.compare import Check, ModeRow, Verification

EVIL = '<script>alert("x")</script> & <b> &amp;'
DOFS = ("body_surge", "body_heave", "body_pitch", "front_surge", "front_heave", "rear_surge",
        "rear_heave")
UNITS = dict(zip(DOFS, ("m", "m", "rad", "m", "m", "m", "m"), strict=True))


def _per_dof(scale: float) -> dict[str, float]:
    return {d: scale * (i + 1) for i, d in enumerate(DOFS)}


def _run(name: str, mean: float, peak: float, dynamic: float, settling: float | None,
         cushion: float, magnet: float, cut_off: tuple[str, ...] = ()) -> RunSummary:
    direction, profile = name.split("-")
    return RunSummary(
        dof_units=dict(UNITS), peak=_per_dof(peak), dynamic_peak=_per_dof(dynamic),
        peak_time=_per_dof(0.1),
        settling_time={d: None if d in cut_off or settling is None else settling
                       for d in DOFS},
        settling_cut_off={d: d in cut_off for d in DOFS}, settling_fraction=0.05,
        min_cushion_gap=cushion, min_magnet_gap=magnet, touchdown=cushion <= 0.0,
        touchdown_time=None, touchdown_element=None, settling_limit=15.0,
        min_gap_ratio=cushion / 7.4e-4, min_gap_ratio_element="c01", near_contact_fraction=0.2,
        near_contact=0.0 < cushion < 0.2 * 7.4e-4,
        clearance="touchdown" if cushion <= 0.0 else "clear", passengers=[], comfort=[],
        stable=True,
        growing_modes=[], name=name, direction=direction,
        profile=profile, mean_accel=mean, duration=10.0, peak_accel=2 * mean,
        max_jerk=float("inf"), breakpoints=[0.0, 10.0], profile_settings={},
        design="industrial-pod-v1", design_sha256="0" * 64, model="7dof", nonlinear=False,
        solver="exact", t_end=15.0, touchdown_free_mean_accel=None, limiting_element=None)


def _verification() -> Verification:
    row = ModeRow(1, False, "pure roll", 3.28006, 3.28007, 3.28006, 3.0e-6, 0.0, 0.9999991,
                  1.0, 1, 1)
    check = Check("frequency, ours vs MuJoCo (relative)", 3.0e-6, 0.005, True)
    return Verification("industrial-pod-v1", "0" * 64, "3dof", ["heave", "pitch", "roll"], [row],
                        {}, {"shift": {}}, None, [check], {"mujoco": "test"})


@pytest.fixture(scope="module")
def summary(design: Design, intent: Intent) -> StudySummary:
    eq = solve(design)
    models = {v: build(eq, v) for v in ("3dof", "7dof")}
    runs = [_run("accelerating-linear", 4.903325, 1.2346e-4, 6.789e-5, 1.5, 6.4321e-4,
                 0.0234567, cut_off=("body_surge",)),
            _run("braking-cruise", 0.0, 0.0, 0.0, 0.0, 7.4076e-4, 0.0248848)]
    return StudySummary(
        design=DesignInfo(design.name, design_hash(design), "industrial-pod-v1"),
        podsim_version="9.8.7", settings=StudySettings(), sizing=report(design, intent),
        equilibrium=eq, stiffness=tables.stiffness_rows(models["7dof"]),
        modes={v: modes(m) for v, m in models.items()}, maneuvers=runs,
        claims=[Claim("4. cruise gives zero vibration", True, "peak 0 m", {}),
                Claim("5. constant beats linear", False, EVIL, {}),
                Claim("6. magnets peak within 1 s", None, "not run", {})],
        warnings=[EVIL], verification={"3dof": _verification()}, verification_skipped=None)


@pytest.fixture(scope="module")
def figures() -> dict[str, bytes]:
    out = {}
    for name, size in (("layout", (2.0, 1.0)), ("modes", (1.0, 1.5))):
        fig = new_figure(*size)
        fig.add_subplot().plot([0, 1], [1, 0])
        out[name] = png(fig, dpi=20)
    return out


@pytest.fixture(scope="module")
def page(summary: StudySummary, figures: dict[str, bytes]) -> str:
    return render_html(summary, figures, captions={"modes": "caption with <angle> & ampersand"})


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
    assert_self_contained(page, parse(page).tags)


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


def test_text_from_the_results_is_escaped(page: str) -> None:
    assert EVIL not in page
    assert ("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &lt;b&gt; &amp;amp;"
            in page)
    assert page.count("&lt;script&gt;") == 2  # claim evidence and warning


def test_provenance_has_no_date_and_the_output_is_reproducible(
        summary: StudySummary, figures: dict[str, bytes], page: str) -> None:
    text = section_text(page, "provenance")
    assert "9.8.7" in text and summary.design.sha256 in text and "industrial-pod-v1" in text
    assert "3dof, 7dof" in text and "exact" in text  # models and time solver
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", page)
    assert render_html(summary, figures,
                       captions={"modes": "caption with <angle> & ampersand"}) == page


def test_tables_hold_the_result_numbers(summary: StudySummary, page: str) -> None:
    sizing = section_text(page, "sizing")
    for row in summary.sizing.rows:
        assert str(row.label).strip() in sizing
    eq = section_text(page, "equilibrium")
    assert f"{summary.equilibrium.pitch * 1e3:.5g}" in eq and "mrad (+ nose down)" in eq
    assert f"{summary.equilibrium.mass:.6g}" in eq and "kg" in eq
    for el in summary.equilibrium.elements:
        assert el.name in eq and f"{el.gap * 1e3:.4f}" in eq
    stiff = section_text(page, "stiffness")
    for r in summary.stiffness:
        assert str(r.kind) in stiff and f"{r.stiffness:.4g}" in stiff
    assert {"cushion", "eds", "link-vertical", "link-longitudinal"} <= {
        str(r.kind) for r in summary.stiffness}
    modes_text = section_text(page, "modes")
    for result in summary.modes.values():
        for m in result.modes:
            assert f"{m.frequency_hz:.4g}" in modes_text and m.description in modes_text
    assert "f_d never exceeds f_n damped" in modes_text
    man = section_text(page, "maneuvers")
    assert "0.6432" in man and "23.457" in man  # min cushion gap, min magnet gap [mm]
    assert "0.1235" in man and "0.8642" in man  # peak body surge, rear heave (x 7) [mm]
    assert "0.2037" in man  # dynamic peak of the third DOF, body pitch (x 3) [mrad]
    assert "body pitch [mrad]" in man and "rear heave [mm]" in man
    assert "not settled" in man  # the accelerating run's body surge is cut off
    assert "m/s²" in man and "4.903" in man  # the settings table with its units
    ver = section_text(page, "verification")
    assert "MuJoCo" in ver and "3.28007" in ver and "0.999999" in ver and "pass" in ver


def test_claims_verdicts(page: str) -> None:
    claims = section_text(page, "claims")
    assert "4. cruise gives zero vibration" in claims
    assert ['holds', 'does not hold', 'not judged'] == re.findall(
        r'class="verdict (?:holds|fails|unjudged)">([^<]+)<', page)


def test_empty_sections_are_left_out(summary: StudySummary) -> None:
    bare = dataclasses.replace(summary, maneuvers=[], claims=[], verification=None,
                               verification_skipped=None, warnings=[], stiffness=[])
    text = render_html(bare, {})
    ids = {a.get("id") for _, a in parse(text).tags if a.get("id")}
    assert {"maneuvers", "verification", "figures", "warnings", "stiffness"}.isdisjoint(ids)
    assert "No claims were judged in this study." in text
    skipped = dataclasses.replace(bare, verification_skipped="MuJoCo is <missing>")
    assert "Not run: MuJoCo is &lt;missing&gt;" in render_html(skipped, {})
    assert "Not run: MuJoCo is \\<missing\\>" in render_markdown(skipped)


def test_a_figure_that_is_not_png_is_refused(summary: StudySummary) -> None:
    with pytest.raises(ValueError, match=r"figure 'broken'.*not PNG"):
        render_html(summary, {"broken": b"GIF89a not a png at all"})


def test_units_are_shown_at_the_edge() -> None:
    assert tables.shown("m") == (1e3, "mm")
    assert tables.shown("rad") == (1e3, "mrad")
    assert tables.shown("m/s^2") == (1.0, "m/s²")
    assert tables.shown("1") == (1.0, "")
    assert tables.shown(None) == (1.0, "")


def _markdown_blocks(md: str) -> list[list[str]]:
    blocks: list[list[str]] = [[]]
    for ln in md.splitlines():  # contiguous table lines form one table
        if ln.startswith("|"):
            blocks[-1].append(ln)
        elif blocks[-1]:
            blocks.append([])
    return [b for b in blocks if b]


def test_markdown_report(summary: StudySummary) -> None:
    md = render_markdown(summary, figures=["layout", "maneuver-braking"])
    assert md.startswith(f"# podsim study: {summary.design.name}\n")
    for heading in ("## Sizing", "## Static equilibrium", "## Stiffness and damping",
                    "## Modes: 3dof", "## Modes: 7dof", "## Maneuvers", "## The paper's claims",
                    "## Verification", "## Warnings", "## Figures"):
        assert f"\n{heading}" in md, heading
    assert ("| element | kind | x [m] | y [m] | gap [mm] | force [N] | k [N/m] | c [N s/m] |"
            in md)
    second = summary.modes["7dof"].modes[1]
    assert f"| {second.number} | {second.frequency_hz:.4g} |" in md
    assert "](figures/layout.png)" in md and "](figures/maneuver-braking.png)" in md
    assert "| accelerating-linear | accelerating | linear |" in md
    assert "| 5. constant beats linear | does not hold |" in md
    blocks = _markdown_blocks(md)
    assert len(blocks) >= 10
    for block in blocks:  # pipes inside cells are escaped, so every row has the header's cells
        counts = {len(re.split(r"(?<!\\)\|", ln)) for ln in block}
        assert len(counts) <= 1, block[:3]
    piped = dataclasses.replace(summary, claims=[Claim("a | b", True, "c", {})])
    assert "a \\| b" in render_markdown(piped)


def test_markdown_has_no_html_tags_or_entities(summary: StudySummary) -> None:
    """Regression: the Markdown report used to turn '<' into '&lt;', which a Markdown reader
    shows as it is in the source and which is HTML all the same."""
    md = render_markdown(summary, figures=["layout"])
    # no entity reference (an escaped '\&' is the literal character)
    assert not re.search(r"(?<!\\)&(#\d+|#x[0-9a-fA-F]+|[A-Za-z]\w*);", md)
    assert not re.search(r"(?<!\\)<", md)  # every '<' from the results is escaped
    # the evil text is there, escaped for Markdown, not as HTML
    assert '\\<script\\>alert("x")\\</script\\> & \\<b\\> \\&amp;' in md


def test_report_text_names_no_internal_tracking(summary: StudySummary, page: str) -> None:
    md = render_markdown(summary)
    for text in (md, page):
        assert not re.search(r"\bissue\b", text, re.IGNORECASE)


def _visible(md: str) -> str:
    return re.sub(r"\\(.)", r"\1", md)


def test_markdown_escapes_round_trip_to_the_text(summary: StudySummary) -> None:
    md = render_markdown(summary)
    assert EVIL in _visible(md)  # what a Markdown reader shows is the text itself
