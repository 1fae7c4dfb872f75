"""StudySettings: every bad value is an ArgumentError naming the field, the value and the rule;
good values are normalised (sequences to tuples, numbers to floats)."""

from __future__ import annotations

import math
from typing import Any

import pytest

from podsim.analysis.maneuvers import DEFAULT
from podsim.core.errors import ArgumentError
from podsim.study import StudySettings


def test_defaults_are_the_default_maneuver() -> None:
    s = StudySettings()
    assert (s.mean_accel, s.duration, s.t_end, s.jerk) == (
        DEFAULT.mean_accel, DEFAULT.duration, DEFAULT.t_end, DEFAULT.jerk)
    assert s.profiles == ("cruise", "constant", "linear", "scurve")
    assert s.directions == ("accelerating", "braking")
    assert s.skip == frozenset() and s.keep == "summary"


def test_default_jobs_are_two_processes_or_one_on_one_core(monkeypatch: pytest.MonkeyPatch
                                                            ) -> None:
    import podsim.study as study

    for cores, jobs in ((None, 1), (1, 1), (2, 2), (16, 2)):
        monkeypatch.setattr(study.os, "cpu_count", lambda cores=cores: cores)
        assert study.default_jobs() == jobs and StudySettings().jobs == jobs


def test_sequences_and_numbers_are_normalised() -> None:
    s = StudySettings(mean_accel=2, profiles=["constant"], directions=["braking"],  # type: ignore[arg-type]
                      skip={"figures"})  # type: ignore[arg-type]
    assert s.mean_accel == 2.0 and isinstance(s.mean_accel, float)
    assert s.profiles == ("constant",) and s.directions == ("braking",)
    assert s.skip == frozenset({"figures"})
    assert hash(s) == hash(StudySettings(mean_accel=2.0, profiles=("constant",),
                                         directions=("braking",), skip=frozenset({"figures"})))


@pytest.mark.parametrize(("changes", "field", "rule"), [
    ({"mean_accel": -1.0}, "mean_accel", ">= 0"),
    ({"mean_accel": math.nan}, "mean_accel", "finite"),
    ({"mean_accel": True}, "mean_accel", "finite"),
    ({"duration": 0.0}, "duration", "> 0"),
    ({"t_end": math.inf}, "t_end", "finite"),
    ({"jerk": "fast"}, "jerk", "finite"),
    ({"jerk": 1.0}, "jerk", "4 mean_accel / duration"),
    ({"profiles": "constant"}, "profiles", "sequence of names"),
    ({"profiles": ()}, "profiles", "non-empty"),
    ({"profiles": ("zigzag",)}, "profiles", "at most once"),
    ({"profiles": ("linear", "linear")}, "profiles", "at most once"),
    ({"directions": ("sideways",)}, "directions", "at most once"),
    ({"skip": frozenset({"sizing"})}, "skip", "nonlinear, verification, figures"),
    ({"skip": "figures"}, "skip", "set of names"),
    ({"jobs": 0}, "jobs", ">= 1"),
    ({"jobs": 1.5}, "jobs", "whole number"),
    ({"keep": "everything"}, "keep", "summary, signals, full"),
])
def test_bad_values_name_the_field(changes: dict[str, Any], field: str, rule: str) -> None:
    with pytest.raises(ArgumentError) as info:
        StudySettings(**changes)
    problem = info.value.problems[0]
    assert problem.field == field and rule in problem.rule
    assert str(changes[field]) in str(info.value) or field in str(info.value)


def test_every_bad_field_is_named_at_once() -> None:
    with pytest.raises(ArgumentError) as info:
        StudySettings(duration=-1.0, jobs=0, keep="x")
    assert [p.field for p in info.value.problems] == ["duration", "jobs", "keep"]


def test_a_low_jerk_is_fine_without_the_s_curve() -> None:
    assert StudySettings(jerk=1.0, profiles=("constant",)).jerk == 1.0


def test_settings_export_with_units() -> None:
    data = StudySettings(skip=frozenset({"verification", "figures"})).to_dict()
    assert data["skip"] == ["figures", "verification"]
    assert data["units"] == {"mean_accel": "m/s^2", "duration": "s", "t_end": "s",
                             "jerk": "m/s^3"}
