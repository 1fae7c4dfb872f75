"""The report of a design sweep as one self-contained HTML file, and its Markdown twin.

Rendering only: the caller composes a :class:`SweepPage` (the answer, the provenance and the
sections of evidence with their paragraphs, tables and figures, all plain text and PNG bytes)
and these functions lay it out. As the study report (:mod:`podsim.report.html`, whose styles,
table and figure markup are reused): inline CSS, the figures as ``data:image/png;base64``
URIs with their pixel size, no script, no font, no link outside the page, every piece of text
escaped, no date, so the same page gives the same bytes. The answer comes first, in a box
coloured by its kind, then a table of contents and the evidence.

The Markdown twin has the same content with the figures referenced as ``DIR/NAME.png``; the
caller writes the PNG files there.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from podsim.core.errors import ArgumentError, Problem
from podsim.report.html import _CSS, _e, _figure, _table, png_size
from podsim.report.markdown import _cell
from podsim.report.markdown import _table as _md_table
from podsim.report.tables import Table

#: The kinds of answer, each a colour of the answer box (the study report's classes).
KINDS = ("holds", "fails", "unjudged")
#: A figure's name: it becomes an element id and a file name.
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
#: A paragraph's start that Markdown would read as a heading, list item or rule.
_BLOCK = re.compile(r"^(\s*)([#+=-]|\d+(?=[.)]))")
#: A Markdown figure folder: a relative path of plain names.
_FOLDER = re.compile(r"([A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*)?")


def _texts(value: Any, argument: str) -> tuple[str, ...]:
    if isinstance(value, str | bytes):
        raise ArgumentError(Problem(argument, value, "must be a sequence of texts, not one "
                                    "text"))
    return tuple(str(v) for v in value)


@dataclass(frozen=True)
class Answer:
    """The answer the sweep gives: a headline, its kind ('holds', 'fails' or 'unjudged': the
    colour of its box) and the reasons, one line each."""

    headline: str
    kind: str
    reasons: Sequence[str] = ()

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ArgumentError(Problem("answer.kind", self.kind,
                                        "must be one of " + ", ".join(KINDS)))
        object.__setattr__(self, "reasons", _texts(self.reasons, "answer.reasons"))


@dataclass(frozen=True)
class SweepFigure:
    """A figure: its name (letters, digits, '_', '.', '-'; an id and a file name), its PNG
    bytes and its caption."""

    name: str
    png: bytes = field(repr=False)
    caption: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            raise ArgumentError(Problem("figure.name", self.name, "must start with a letter or "
                                        "digit and hold only letters, digits, '_', '.', '-'"))
        try:
            png_size(self.png)
        except (ValueError, TypeError):
            shown = self.png[:16] if isinstance(self.png, bytes) else type(self.png).__name__
            raise ArgumentError(Problem(f"figure {self.name!r}.png", shown,
                                        "must be PNG data")) from None


@dataclass(frozen=True)
class Section:
    """A section of evidence: its heading, then its paragraphs, tables and figures in that
    order."""

    heading: str
    paragraphs: Sequence[str] = ()
    tables: Sequence[Table] = ()
    figures: Sequence[SweepFigure] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "paragraphs", _texts(self.paragraphs,
                                                      f"section {self.heading!r}.paragraphs"))
        object.__setattr__(self, "tables", tuple(self.tables))
        object.__setattr__(self, "figures", tuple(self.figures))
        for t in self.tables:
            where = f"section {self.heading!r}, table {t.caption!r}"
            if t.numeric and len(t.numeric) != len(t.headers):
                raise ArgumentError(Problem(where + ".numeric", t.numeric,
                                            f"needs one flag per column ({len(t.headers)})"))
            for k, row in enumerate(t.rows):
                if len(row) != len(t.headers):
                    raise ArgumentError(Problem(f"{where}.rows[{k}]", row, "needs one cell "
                                                f"per column ({len(t.headers)})"))


@dataclass(frozen=True)
class SweepPage:
    """A sweep report: its title, the answer, the provenance (label -> value, in order) and
    the sections of evidence. Figure names are unique across the page."""

    title: str
    answer: Answer
    provenance: Mapping[str, Any] = field(default_factory=dict)
    sections: Sequence[Section] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "sections", tuple(self.sections))
        seen: set[str] = set()
        for s in self.sections:
            for f in s.figures:
                if f.name in seen:
                    raise ArgumentError(Problem("figure.name", f.name, "is used twice; "
                                                "figure names are ids and file names"))
                seen.add(f.name)


def _ids(page: SweepPage) -> list[str]:
    """An id per section from its heading, unique and apart from the page's own ids."""
    taken = {"answer", "provenance"}
    out = []
    for s in page.sections:
        base = "s-" + (re.sub(r"[^a-z0-9]+", "-", s.heading.lower()).strip("-") or "section")
        sid, k = base, 2
        while sid in taken:
            sid, k = f"{base}-{k}", k + 1
        taken.add(sid)
        out.append(sid)
    return out


def render_sweep_html(report: SweepPage) -> str:
    """The sweep report as one HTML document.

    Parameters
    ----------
    report : SweepPage

    Returns
    -------
    str
        The HTML text: the answer, a table of contents, the provenance and the sections;
        no reference to any outside resource, no script, no date.
    """
    answer = report.answer
    box = f'<p class="answer {answer.kind}" id="answer-text">{_e(answer.headline)}</p>'
    if answer.reasons:
        box += ('<ul class="reasons">' + "".join(f'<li class="{answer.kind}">{_e(r)}</li>'
                                                 for r in answer.reasons) + "</ul>")
    items = "".join(f"<dt>{_e(k)}</dt><dd>{_e(v)}</dd>" for k, v in report.provenance.items())
    blocks = [("provenance", "Provenance",
               (f'<dl class="prov">{items}</dl>' if items else "")
               + '<p class="note">Values are SI inside and shown in engineering units (mm, '
               "kPa, kW). This report carries no date: the same sweep results give the same "
               "file.</p>")]
    for sid, s in zip(_ids(report), report.sections, strict=True):
        body = "".join(f"<p>{_e(p)}</p>" for p in s.paragraphs)
        body += "".join(_table(t) for t in s.tables)
        body += "".join(_figure(f.name, f.png, f.caption) for f in s.figures)
        blocks.append((sid, s.heading, body))
    nav = "".join(f'<li><a href="#{sid}">{_e(head)}</a></li>' for sid, head, _ in blocks)
    content = "".join(f'<section id="{sid}"><h2>{_e(head)}</h2>{body}</section>'
                      for sid, head, body in blocks)
    title = _e(report.title)
    return ("<!DOCTYPE html>\n"
            '<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{title}</title><style>{_CSS}</style></head>"
            f"<body><main><h1>{title}</h1>"
            f'<section id="answer"><h2>Answer</h2>{box}</section>'
            f'<nav><h2>Contents</h2><ol>{nav}</ol></nav>{content}</main></body></html>\n')


def render_sweep_markdown(report: SweepPage, figure_dir: str = "figures") -> str:
    """The sweep report in Markdown, the same content as :func:`render_sweep_html`.

    Parameters
    ----------
    report : SweepPage
    figure_dir : str
        The folder, relative to the Markdown file, the figures are referenced in as
        ``figure_dir/NAME.png`` ('' for beside it).

    Returns
    -------
    str
        The Markdown text, ending in a newline, with no HTML (tags or entities).

    Raises
    ------
    ArgumentError
        If ``figure_dir`` is not a relative path of plain names (letters, digits, '_', '.',
        '-', separated by '/').
    """
    folder = figure_dir.rstrip("/")
    if not _FOLDER.fullmatch(folder) or ".." in folder.split("/"):
        raise ArgumentError(Problem("figure_dir", figure_dir, "must be a relative path of "
                                    "plain names (letters, digits, '_', '.', '-') without '..'"))
    prefix = f"{folder}/" if folder else ""
    answer = report.answer
    lines = [f"# {_cell(report.title)}", "", "## Answer", "", f"**{_cell(answer.headline)}**",
             ""]
    if answer.reasons:
        lines += [*(f"- {_cell(r)}" for r in answer.reasons), ""]
    lines += ["## Provenance", ""]
    if report.provenance:
        rows = [[str(k), str(v)] for k, v in report.provenance.items()]
        lines += [*_md_table(Table(["item", "value"], rows)), ""]
    lines += ["Values are SI inside and shown in engineering units (mm, kPa, kW). This report "
              "carries no date: the same sweep results give the same file.", ""]
    for s in report.sections:
        lines += [f"## {_cell(s.heading)}", ""]
        for p in s.paragraphs:
            lines += [_paragraph(p), ""]
        for t in s.tables:
            if t.caption:
                lines += [f"**{_cell(t.caption)}**", ""]
            lines += [*_md_table(t), ""]
        for f in s.figures:
            lines += [f"![{_cell(f.caption)}]({prefix}{f.name}.png)", "",
                      f"*{_cell(f.name)}*: {_cell(f.caption)}", ""]
    while lines and not lines[-1]:
        lines.pop()
    return "\n".join(lines) + "\n"


def _paragraph(text: str) -> str:
    """A paragraph shown as it is: as a cell, and a leading '#', '-', '+', '=' or list number
    escaped so it stays a paragraph."""
    flat = _cell(text)
    m = _BLOCK.match(flat)
    if m is None:
        return flat
    if m.group(2).isdigit():
        end = m.end()
        return flat[:end] + "\\" + flat[end:]
    return flat[:m.start(2)] + "\\" + flat[m.start(2):]
