"""The study report opens with the verdict: the answer in words (and, in HTML, in colour), the
failing criteria with why, the cushion-model note, then the checks and the criteria."""

from __future__ import annotations

import re

import pytest

from podsim.design import Design, Intent, design_hash
from podsim.equilibrium import solve
from podsim.fitness.criteria import defaults
from podsim.fitness.measure import Measured
from podsim.fitness.verdict import Verdict, judge
from podsim.report.html import render_html
from podsim.report.markdown import render_markdown
from podsim.sizing import report
from podsim.study import DesignInfo, StudySettings, StudySummary


def _verdict(other: bool) -> Verdict:
    crit = defaults()
    mine = [Measured("cushion_gap", "braking-constant", 0.011, "cushion c01, touchdown"),
            Measured("load_reserve", "pod", 1.03, "cushion c01"),
            Measured("tube_clearance", "pod", 0.08, "body in the tube")]
    twin = [Measured("cushion_gap", "braking-constant", 0.41, "")] if other else None
    return judge(mine, {n: crit[n] for n in ("cushion_gap", "load_reserve", "tube_clearance")},
                 design="industrial-pod-v1", other=twin,
                 other_name="industrial-pod-v1-cfd" if other else None)


@pytest.fixture(scope="module")
def summary(design: Design, intent: Intent) -> StudySummary:
    return StudySummary(
        design=DesignInfo(design.name, design_hash(design), None), podsim_version="test",
        settings=StudySettings(), sizing=report(design, intent), equilibrium=solve(design),
        stiffness=[], modes={}, maneuvers=[], claims=[], warnings=[], verification=None,
        verification_skipped=None, verdict=_verdict(other=True))


def test_the_html_report_opens_with_the_verdict_in_colour(summary: StudySummary) -> None:
    page = render_html(summary, {})
    sections = re.findall(r'<section id="([a-z]+)">', page)
    assert sections[0] == "verdict"
    first = page.split('<section id="verdict">', 1)[1].split("</section>", 1)[0]
    assert re.search(r'<p class="answer fails" id="answer">FAIL: the pod is not fit to run '
                     r"\(2 of 3 required checks fail", first)
    assert "cushion load reserve (largest lift / load): 1.03 is below the limit 1.3" in first
    assert '<td class="verdict fails">FAIL</td>' in first
    assert '<td class="verdict holds">pass</td>' in first
    assert "industrial-pod-v1-cfd" in first and "other law" in first
    assert ("These checks change their result under the other law: smallest cushion gap / "
            "trim gap (nonlinear maneuver), braking-constant.") in first
    assert "MODEL.md §12" in first  # the criteria's sources


def test_the_markdown_report_opens_with_the_verdict(summary: StudySummary) -> None:
    text = render_markdown(summary)
    heads = [line for line in text.splitlines() if line.startswith("## ")]
    assert heads[0] == "## Verdict: is the pod fit to run?"
    assert "**FAIL: the pod is not fit to run (2 of 3 required checks fail" in text
    assert "- smallest cushion gap / trim gap (nonlinear maneuver), braking-constant: 0.011 " \
           "is below the limit 0.4" in text


def test_without_a_twin_the_report_says_the_uncertainty_was_not_assessed(
        summary: StudySummary) -> None:
    import dataclasses

    alone = dataclasses.replace(summary, verdict=_verdict(other=False))
    assert "Cushion-model uncertainty not assessed" in render_markdown(alone)
    assert "other law" not in render_html(alone, {}).split("</section>", 1)[0]
    assert "## Verdict" not in render_markdown(dataclasses.replace(summary, verdict=None))
