"""The verdict: the measured values judged against the criteria.

:func:`judge` needs no solver: it compares :class:`~podsim.fitness.measure.Measured` values
with the :class:`~podsim.fitness.criteria.Criterion` limits, so the same measurements can be
judged against any criteria file. A pod is fit to run (PASS) when every criterion that is on
and not advisory was measured and passes; it FAILS when one of them fails; otherwise (a
criterion on but not measured, e.g. maneuvers left out of a study) the verdict is
INCOMPLETE.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from podsim.core.results import Result, note
from podsim.fitness.criteria import Criteria, Criterion
from podsim.fitness.measure import Measured, SpeedSweep

PASS, FAIL, INCOMPLETE = "PASS", "FAIL", "INCOMPLETE"


@dataclass(frozen=True)
class Check(Result):
    """One criterion judged on one subject."""

    criterion: str = field(metadata=note("the criterion's key"))
    title: str = field(metadata=note("what it measures"))
    subject: str = field(metadata=note("'pod', or the maneuver"))
    value: float | None = field(metadata=note("measured, in the unit of 'unit' (None: not "
                                              "measured)"))
    limit: float = field(metadata=note("the limit, in the unit of 'unit'"))
    unit: str = field(metadata=note("SI unit of value, limit and margin ('1' a ratio)"))
    sense: str = field(metadata=note("'min': value >= limit passes; 'max': value <= limit"))
    margin: float | None = field(metadata=note("value - limit ('min') or limit - value "
                                               "('max'): negative when it fails"))
    relative_margin: float | None = field(metadata=note("margin / |limit| (None for a zero "
                                                        "limit)"))
    passed: bool | None = field(metadata=note("None: not measured"))
    advisory: bool = field(metadata=note("shown, but it does not fail the verdict"))
    detail: str = field(metadata=note("where it was found, or why it was not measured"))
    reason: str = field(metadata=note("the limit's source or reason"))
    other_law: float | None = field(
        default=None, metadata=note("the same value under the other cushion law (None: not "
                                    "assessed or not cushion-dependent)"))
    other_law_passed: bool | None = field(
        default=None, metadata=note("whether the other cushion law's value passes"))


@dataclass(frozen=True)
class Verdict(Result):
    """Is the pod fit to run? Every check, the outcome and its reasons."""

    design: str = field(metadata=note("the design's name"))
    outcome: str = field(metadata=note("'PASS', 'FAIL' or 'INCOMPLETE'"))
    reasons: list[str] = field(metadata=note("the failing (or unmeasured) required checks, "
                                             "in words"))
    advisories: list[str] = field(metadata=note("the failing advisory checks, in words"))
    checks: list[Check] = field(metadata=note("every check, in the criteria's order"))
    criteria: list[Criterion] = field(metadata=note("the criteria as judged (off ones too)"))
    maneuvers: list[str] = field(metadata=note("the nonlinear maneuvers the gaps were "
                                               "measured in"))
    sweep: SpeedSweep | None = field(metadata=note("the damping sweep over speed"))
    other_law: str | None = field(
        metadata=note("the design with the other cushion law the cushion-dependent values "
                      "were also measured on (None: not assessed)"))
    law_changes: list[str] = field(
        metadata=note("checks whose pass/fail differs under the other cushion law"))

    @property
    def passed(self) -> bool:
        """True only for PASS."""
        return self.outcome == PASS

    @property
    def smallest_margin(self) -> float | None:
        """The smallest relative margin over the required checks (advisory ones left out):
        how far the design is from failing; negative when one fails, None when a required
        check was not measured (or none is on)."""
        required = [c for c in self.checks if not c.advisory]
        if not required or any(c.value is None for c in required):
            return None
        return min(c.relative_margin if c.relative_margin is not None else c.margin or 0.0
                   for c in required)


#: SI unit -> (factor, unit as shown) for values in words and tables.
SHOWN_UNITS = {"1": (1.0, ""), "m": (1e3, "mm"), "W": (1e-3, "kW")}


def shown_unit(unit: str) -> tuple[float, str]:
    """(factor, shown unit) of an SI unit: ratios bare, lengths in mm, powers in kW."""
    return SHOWN_UNITS.get(unit, (1.0, unit))


def _words(c: Check) -> str:
    if c.value is None:
        return f"{c.title}: not measured: {c.detail}"
    factor, unit = shown_unit(c.unit)
    unit = f" {unit}" if unit else ""
    where = "" if c.subject == "pod" else f", {c.subject}"
    word = "below" if c.sense == "min" else "above"
    return (f"{c.title}{where}: {c.value * factor:.3g}{unit} is {word} the limit "
            f"{c.limit * factor:.3g}{unit} ({c.detail})")


def _check(crit: Criterion, m: Measured, other: Measured | None) -> Check:
    value = m.value
    margin = None if value is None else crit.margin(value)
    rel = None if margin is None or crit.limit == 0 else margin / abs(crit.limit)
    other_value = other.value if other is not None else None
    return Check(crit.name, crit.title, m.subject, value, crit.limit, crit.unit, crit.sense,
                 margin, rel, None if value is None else crit.passes(value), crit.advisory,
                 m.detail, crit.reason, other_value,
                 None if other_value is None else crit.passes(other_value))


def judge(measured: Sequence[Measured], criteria: Criteria, *, design: str = "",
          maneuvers: Sequence[str] = (), sweep: SpeedSweep | None = None,
          other: Sequence[Measured] | None = None, other_name: str | None = None) -> Verdict:
    """The verdict of ``measured`` against ``criteria``.

    Parameters
    ----------
    measured : sequence of Measured
        The values (:mod:`podsim.fitness.measure`); a criterion that is on but has no value
        is reported as not measured.
    criteria : dict of str to Criterion
        From :func:`podsim.fitness.criteria.load_criteria`.
    design : str
        The design's name.
    maneuvers : sequence of str
        The maneuvers the gaps were measured in.
    sweep : SpeedSweep, optional
        The damping sweep, kept in the verdict.
    other, other_name : optional
        The same values measured on the design with the other cushion law, and its name.

    Returns
    -------
    Verdict
    """
    by: dict[str, list[Measured]] = {}
    for m in measured:
        by.setdefault(m.criterion, []).append(m)
    others: Mapping[tuple[str, str], Measured] = {
        (m.criterion, m.subject): m for m in (other or [])}
    checks: list[Check] = []
    for name, crit in criteria.items():
        if not crit.on:
            continue
        found = by.get(name) or [Measured(name, "pod", None, "what measures it was not run "
                                          "(e.g. the nonlinear maneuvers left out)")]
        for m in found:
            checks.append(_check(crit, m, others.get((name, m.subject))))
    reasons = [_words(c) for c in checks
               if not c.advisory and c.passed is not True]
    advisories = [_words(c) for c in checks
                  if c.advisory and c.passed is False]
    failed = any(c.passed is False and not c.advisory for c in checks)
    missing = any(c.passed is None and not c.advisory for c in checks)
    outcome = FAIL if failed else INCOMPLETE if missing else PASS
    changes = [f"{c.title}" + ("" if c.subject == "pod" else f", {c.subject}")
               for c in checks if c.other_law_passed is not None
               and c.passed is not None and c.other_law_passed != c.passed]
    return Verdict(design, outcome, reasons, advisories, checks, list(criteria.values()),
                   list(maneuvers), sweep, other_name if other is not None else None, changes)
