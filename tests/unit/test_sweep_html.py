"""The sweep report's HTML and Markdown: self-contained, answer first, every text escaped, the
same page giving the same bytes, and the page's content checked when it is built."""

from __future__ import annotations

import base64
import re
from html.parser import HTMLParser

import pytest
from htmlpage import assert_self_contained

from podsim.core.errors import ArgumentError
from podsim.report.figures import new_figure, png
from podsim.report.html import png_size
from podsim.report.sweep_html import (
    Answer,
    Section,
    SweepFigure,
    SweepPage,
    render_sweep_html,
    render_sweep_markdown,
)
from podsim.report.tables import Table

EVIL = '<script>alert("x")</script>'


def tiny_png(width: float, height: float) -> bytes:
    fig = new_figure(width, height, layout=False)
    fig.add_axes((0.1, 0.1, 0.8, 0.8)).plot([0, 1], [0, 1])
    return png(fig, dpi=20)


@pytest.fixture(scope="module")
def pngs() -> list[bytes]:
    return [tiny_png(3.0, 2.0), tiny_png(4.0, 3.0)]


def build(pngs: list[bytes], kind: str = "fails") -> SweepPage:
    table = Table(["design", "power [kW]", "feasible"],
                  [["a", "512.3", "yes"], ["b " + EVIL, "498", "no"]], [False, True, False],
                  caption="Best designs " + EVIL)
    return SweepPage(
        title="Sweep of the cushion gap " + EVIL,
        answer=Answer("No design passes " + EVIL, kind,
                      ["the gap closes below 0.6 mm", "reason " + EVIL]),
        provenance={"podsim": "9.8.7", "sample": "Latin hypercube, 400 points, seed 7",
                    "key " + EVIL: "value " + EVIL},
        sections=[
            Section("Feasible designs", ["Most points fail the load reserve.", "p " + EVIL],
                    [table], [SweepFigure("parallel", pngs[0], "All points " + EVIL)]),
            Section("Feasible designs", [], [], [SweepFigure("surface.power", pngs[1], "z")]),
            Section("Heading " + EVIL),
        ])


@pytest.fixture(scope="module")
def page(pngs: list[bytes]) -> str:
    return render_sweep_html(build(pngs))


class _Collect(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.text: list[tuple[str, str]] = []  # (innermost open tag, data)
        self._open: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))
        if tag not in ("meta", "img", "br"):
            self._open.append(tag)

    def handle_endtag(self, tag: str) -> None:
        while self._open and self._open.pop() != tag:
            pass

    def handle_data(self, data: str) -> None:
        self.text.append((self._open[-1] if self._open else "", data))


def parse(text: str) -> _Collect:
    p = _Collect()
    p.feed(text)
    return p


def test_self_contained_no_outside_reference(page: str) -> None:
    assert_self_contained(page, parse(page).tags)  # two sections with one heading get two ids


def test_answer_comes_first_then_contents_and_evidence(page: str) -> None:
    tags = parse(page).tags
    order = [a.get("id") or t for t, a in tags if t in ("section", "nav")]
    assert order == ["answer", "nav", "provenance", "s-feasible-designs",
                     "s-feasible-designs-2", "s-heading-script-alert-x-script"]
    box = next(a for t, a in tags if a.get("id") == "answer-text")
    assert box["class"] == "answer fails"
    assert page.index("No design passes") < page.index("<nav>") < page.index("Provenance</h2>")
    assert '<li class="fails">the gap closes below 0.6 mm</li>' in page
    contents = [d for t, d in parse(page).text if t == "a"]
    assert contents == ["Provenance", "Feasible designs", "Feasible designs", "Heading " + EVIL]


@pytest.mark.parametrize("kind", ["holds", "unjudged"])
def test_the_answer_box_takes_the_kind(pngs: list[bytes], kind: str) -> None:
    assert f'class="answer {kind}"' in render_sweep_html(build(pngs, kind))


def test_figures_embedded_in_order_with_their_pixel_size(page: str, pngs: list[bytes]) -> None:
    imgs = [a for tag, a in parse(page).tags if tag == "img"]
    assert len(imgs) == 2
    for attrs, data, name in zip(imgs, pngs, ["parallel", "surface.power"], strict=True):
        assert base64.b64decode(str(attrs["src"]).split(",", 1)[1]) == data
        w, h = png_size(data)
        assert (attrs["width"], attrs["height"]) == (str(w), str(h))
        assert f'id="fig-{name}"' in page
    assert png_size(pngs[0]) != png_size(pngs[1])  # so the sizes are read, not assumed


def test_every_text_is_escaped(page: str) -> None:
    assert EVIL not in page
    escaped = "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;"
    # title (twice: <title> and <h1>), headline, reason, provenance key and value, paragraph,
    # table caption and cell, figure caption (twice: alt and caption), a heading (twice:
    # contents and h2)
    assert page.count(escaped) == 13
    assert all(t != "script" for t, _ in parse(page).tags)


def test_the_same_page_gives_the_same_bytes_and_no_date(pngs: list[bytes], page: str) -> None:
    assert render_sweep_html(build(pngs)) == page
    assert render_sweep_markdown(build(pngs)) == render_sweep_markdown(build(pngs))
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", page)


def test_tables_keep_their_cells_and_numeric_columns(page: str) -> None:
    assert '<td class="num">512.3</td>' in page and "<td>yes</td>" in page
    assert '<p class="tcap">Best designs' in page
    text = " ".join(d for _, d in parse(page).text)
    for word in ("9.8.7", "Latin hypercube, 400 points, seed 7", "Most points fail"):
        assert word in text


def test_bad_content_is_refused_when_the_page_is_built(pngs: list[bytes]) -> None:
    with pytest.raises(ArgumentError, match=r"answer\.kind = 'pass'"):
        Answer("x", "pass")
    with pytest.raises(ArgumentError, match="not one text"):
        Answer("x", "holds", "one reason")
    with pytest.raises(ArgumentError, match="must be PNG data"):
        SweepFigure("a", b"GIF89a", "c")
    with pytest.raises(ArgumentError, match=r"figure\.name = 'a b'"):
        SweepFigure("a b", pngs[0], "c")
    with pytest.raises(ArgumentError, match=r"rows\[0\]"):
        Section("s", tables=[Table(["a", "b"], [["1"]])])
    with pytest.raises(ArgumentError, match="numeric"):
        Section("s", tables=[Table(["a", "b"], [["1", "2"]], [True])])
    with pytest.raises(ArgumentError, match="used twice"):
        fig = SweepFigure("a", pngs[0], "c")
        SweepPage("t", Answer("x", "holds"), sections=[Section("s", figures=[fig, fig])])


def test_markdown_twin(pngs: list[bytes]) -> None:
    text = render_sweep_markdown(build(pngs))
    assert text.startswith("# Sweep of the cushion gap") and text.endswith("\n")
    assert text.index("## Answer") < text.index("## Provenance") < text.index(
        "## Feasible designs")
    assert "](figures/parallel.png)" in text and "](figures/surface.power.png)" in text
    assert "| b \\<script\\>" in text and "| 512.3 |" in text
    assert not re.search(r"(?<!\\)<[A-Za-z/!]", text)  # no HTML tag (escaped ones are text)
    assert not re.search(r"&(#?\w+);", text.replace("\\&", ""))  # no entity
    assert "](plots/a/parallel.png)" in render_sweep_markdown(build(pngs), "plots/a/")
    assert "](parallel.png)" in render_sweep_markdown(build(pngs), "")
    for bad in ("../up", "/abs", "with space"):
        with pytest.raises(ArgumentError, match="figure_dir"):
            render_sweep_markdown(build(pngs), bad)


def test_markdown_paragraphs_stay_paragraphs(pngs: list[bytes]) -> None:
    page = SweepPage("t", Answer("x", "unjudged"), sections=[
        Section("s", ["- not a list", "# not a heading", "2. not a list", "plain 2. text"])])
    text = render_sweep_markdown(page)
    for line in ("\\- not a list", "\\# not a heading", "2\\. not a list", "plain 2. text"):
        assert f"\n{line}\n" in text
