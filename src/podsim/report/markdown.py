"""The study report as Markdown (``report.md``): the same tables as the HTML report, with the
figures linked as ``figures/NAME.png`` beside it."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from podsim.report import tables
from podsim.report.tables import Table


def render_markdown(summary: Mapping[str, Any], sizing_rows: Sequence[Any] | None = None,
                    figures: Iterable[str] = ()) -> str:
    """The study report in Markdown.

    Parameters
    ----------
    summary : the study's summary (see :func:`podsim.report.html.render_html`); absent
        sections are left out.
    sizing_rows : the sizing report's labelled rows (``label``, ``value``, ``unit``); without
        them the sizing table is built from ``summary["sizing"]``.
    figures : names of the figures written as ``figures/NAME.png`` next to the report.

    Returns
    -------
    str
        The Markdown text, ending in a newline.
    """
    from podsim.report.figures import caption

    design = summary.get("design", {})
    lines = [f"# podsim study: {design.get('name', 'design')}", "",
             f"podsim {summary.get('podsim_version', 'unknown')}, design sha256 "
             f"`{design.get('sha256', 'unknown')}`.", ""]
    if "sizing" in summary or sizing_rows is not None:
        lines += ["## Sizing", "", *_table(tables.sizing_table(summary, sizing_rows)), ""]
    if "equilibrium" in summary:
        e = summary["equilibrium"]
        lines += ["## Static equilibrium", "",
                  f"Heave {e['heave_m']:.6g} m, pitch {e['pitch_rad']:.6g} rad (+ nose down), "
                  f"roll {e['roll_rad']:.6g} rad; force residual "
                  f"{e['residual']['force_over_weight']:.2e} of the weight.", "",
                  *_table(tables.element_table(summary)), "",
                  "## Stiffness and damping per element kind", "",
                  *_table(tables.stiffness_table(summary)), ""]
    for view, t in tables.modes_tables(summary).items():
        lines += [f"## Modes: {view}", "", *_table(t), ""]
    maneuvers = tables.maneuver_tables(summary)
    checked = tables.nonlinear_table(summary)
    maneuvers += [checked] if checked is not None else []
    settings = tables.settings_table(summary)
    if maneuvers or settings is not None:
        lines += ["## Maneuvers", ""]
        for t in ([settings] if settings is not None else []) + maneuvers:
            lines += [f"**{t.caption}**", "", *_table(t), ""]
    claims = tables.claims_table(summary)
    lines += ["## The paper's claims 4–6", ""]
    lines += ([*_table(claims), ""] if claims is not None
              else ["No claims were judged in this study.", ""])
    checks = tables.verification_tables(summary)
    skipped = (summary.get("verification") or {}).get("skipped")
    if checks or skipped:
        lines += ["## Verification against MuJoCo and sympy", ""]
        for t in checks:
            lines += [f"**{t.caption}**", "", *_table(t), ""]
        if not checks:
            lines += [f"Not run: {_cell(str(skipped))}", ""]
    found = tables.warnings(summary)
    if found:
        lines += ["## Warnings", "", *(f"- {_cell(w)}" for w in found), ""]
    names = list(figures)
    if names:
        lines += ["## Figures", ""]
        for name in names:
            alt = _cell(caption(name)).replace("[", "\\[").replace("]", "\\]")
            lines += [f"![{alt}](figures/{name}.png)", "",
                      f"*{name}*: {_cell(caption(name))}", ""]
    while lines and not lines[-1]:
        lines.pop()
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    """Text for a table cell or line: pipes escaped, no line breaks, no raw HTML tags."""
    return (str(text).replace("|", "\\|").replace("\r", " ").replace("\n", " ")
            .replace("<", "&lt;").replace(">", "&gt;"))


def _table(t: Table) -> list[str]:
    out = ["| " + " | ".join(_cell(h) for h in t.headers) + " |",
           "|---" * len(t.headers) + "|"]
    out += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in t.rows]
    return out
