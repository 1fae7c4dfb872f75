"""The terminal tables read the result objects and print what they hold, units included."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from podsim.analysis import maneuvers
from podsim.analysis.modal import modes
from podsim.analysis.simulation import run
from podsim.cli import show
from podsim.design import Design
from podsim.equilibrium import Equilibrium, solve
from podsim.models.views import build


@pytest.fixture(scope="module")
def eq(design: Design) -> Equilibrium:
    return solve(design)


@pytest.fixture
def screen(monkeypatch: pytest.MonkeyPatch) -> io.StringIO:
    text = io.StringIO()
    monkeypatch.setattr(show, "out", Console(file=text, width=220, color_system=None))
    return text


def test_equilibrium_table(eq: Equilibrium, screen: io.StringIO) -> None:
    show.print_equilibrium(eq)
    text = screen.getvalue()
    assert f"Static equilibrium of '{eq.design_name}'" in text
    assert f"{eq.pitch * 1e3:.5g}" in text and "mrad (+ nose down)" in text
    # units in brackets survive (rich would read "[m]" as markup)
    assert "x [m]" in text and "gap [mm]" in text
    for el in eq.elements:
        assert el.name in text and f"{el.gap * 1e3:.4f}" in text


def test_modes_table_shows_both_damped_frequencies(eq: Equilibrium, screen: io.StringIO) -> None:
    result = modes(build(eq, "4dof"))
    show.print_modes(result)
    text = screen.getvalue()
    assert "f_n damped [Hz]" in text and "f_d [Hz]" in text
    for m in result.modes:
        assert m.description in text
        assert f"{m.damped_natural_frequency_hz:.4g}" in text
        assert f"{m.damped_frequency_hz:.4g}" in text
    assert "body_pitch [rad]" in text  # the shape table's units
    assert "f_d never exceeds f_n damped" in text


def test_run_table(eq: Equilibrium, screen: io.StringIO) -> None:
    profile = maneuvers.constant(0.5 * 9.80665, 10.0, braking=True)
    _, found = run(build(eq, "7dof"), profile, t_end=15.0)
    show.print_run(found)
    text = screen.getvalue()
    assert "braking-constant on the 7dof model of 'industrial-pod-v1'" in text
    assert "settling [s]" in text and "peak at [s]" in text
    assert f"{found.peak['body_pitch'] * 1e3:.4g}" in text and "mrad" in text
    assert f"min cushion gap: {found.min_cushion_gap * 1e3:.4f} mm" in text  # type: ignore[operator]
    assert "warning: braking-constant: the gap of c01 closes" in text
