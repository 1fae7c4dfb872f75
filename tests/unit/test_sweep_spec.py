"""The sweep specification: reading, checking and sampling."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from podsim.core.errors import ArgumentError
from podsim.sweep.spec import load_spec, sample, sweep_spec


def spec(**extra: Any) -> dict[str, Any]:
    base: dict[str, Any] = {
        "design": "industrial-pod-v1",
        "sample": {"method": "lhs", "points": 16, "seed": 4},
        "parameter": [
            {"path": "cushions.pad.inlet_diameter", "low": "80 mm", "high": "120 mm"},
            {"path": "magnets.links.vertical_stiffness", "low": "1 MN/m", "high": "4 MN/m",
             "scale": "log"},
        ],
    }
    base.update(extra)
    return base


def test_units_come_from_the_design_schema() -> None:
    s = sweep_spec(spec())
    inlet, link = s.parameters
    assert (inlet.name, inlet.unit, inlet.low, inlet.high) == ("inlet_diameter", "m", 0.08, 0.12)
    assert link.unit == "N/m" and (link.low, link.high) == (1e6, 4e6)
    assert inlet.base == pytest.approx(0.12)  # the preset's own inlet


def test_a_length_in_kilopascals_is_refused_naming_the_entry() -> None:
    bad = spec()
    bad["parameter"][0]["low"] = "40 kPa"
    with pytest.raises(ArgumentError, match=r"parameter\[0\]\.low"):
        sweep_spec(bad)


@pytest.mark.parametrize(("change", "where"), [
    ({"sample": {"method": "grid"}}, "sample.method"),
    ({"sample": {"method": "sobol", "points": 100}}, "sample.points"),
    ({"constraints": ["gap"]}, "constraints"),
    ({"measures": ["speed"]}, "measures"),
    ({"objective": [{"measure": "cost"}]}, "objective.measure"),
    ({"bogus": 1}, "bogus"),
    ({"design": "no-such-pod"}, "design"),
    ({"maneuver": {"profile": "zigzag"}}, "maneuver.profile"),
    ({"maneuver": {"duration": 20, "t_end": 15}}, "maneuver.t_end"),
])
def test_bad_entries_are_named(change: dict[str, Any], where: str) -> None:
    with pytest.raises(ArgumentError) as info:
        sweep_spec(spec(**change))
    assert where in str(info.value)


@pytest.mark.parametrize(("parameter", "where"), [
    ({"path": "cushions.pad.no_such", "low": 1, "high": 2}, "parameter[0].path"),
    ({"path": "cushions.pad.inlet_diameter", "low": "0.1 m", "high": "0.05 m"},
     "parameter[0].high"),
    ({"path": "cushions.pad.inlet_diameter", "low": "0.1 m"}, "parameter[0]"),
    ({"path": "cushions.pad.inlet_diameter", "values": []}, "parameter[0].values"),
    ({"path": "cushions.pad.type", "values": ["plenum"]}, "parameter[0].path"),
    ({"path": "maneuver.speed", "low": 1, "high": 2}, "parameter[0].path"),
    ({"path": "cushions.count", "seeds": 3}, "parameter[0].seeds"),
])
def test_bad_parameters_are_named(parameter: dict[str, Any], where: str) -> None:
    with pytest.raises(ArgumentError) as info:
        sweep_spec(spec(parameter=[parameter]))
    assert where in str(info.value)


def test_latin_hypercube_is_seeded_stratified_and_in_range() -> None:
    s = sweep_spec(spec())
    x = sample(s)
    assert x.shape == (16, 2)
    assert np.array_equal(x, sample(sweep_spec(spec())))  # same seed, same points
    other = spec()
    other["sample"] = {"method": "lhs", "points": 16, "seed": 5}
    assert not np.array_equal(x, sample(sweep_spec(other)))
    # one point in each of the 16 strata of each parameter (the log one in log space)
    u0 = (x[:, 0] - 0.08) / 0.04
    u1 = np.log(x[:, 1] / 1e6) / np.log(4.0)
    for u in (u0, u1):
        assert sorted(np.floor(u * 16).astype(int)) == list(range(16))


def test_factorial_list_and_seeds() -> None:
    fact = spec(sample={"method": "factorial"}, parameter=[
        {"path": "cushions.pad.inlet_diameter", "low": "80 mm", "high": "120 mm", "levels": 3},
        {"path": "maneuver.profile", "values": ["constant", "scurve"]},
        {"path": "guideway.seed", "seeds": 2},
    ])
    s = sweep_spec(fact)
    x = sample(s)
    assert s.points == 6 and x.shape == (12, 3)
    # first parameter slowest, seeds fastest (each point under every seed)
    assert np.allclose(x[:, 0], np.repeat([0.08, 0.10, 0.12], 4))
    assert list(x[:4, 1]) == [0, 0, 1, 1] and list(x[:4, 2]) == [0, 1, 0, 1]
    assert s.parameters[1].decode(1.0) == "scurve"
    rows = spec(sample={"method": "list"}, parameter=[
        {"path": "cushions.pad.inlet_diameter", "values": ["90 mm", "100 mm"]},
        {"path": "maneuver.mean_accel", "values": ["0.3 g", "0.4 g"]},
    ])
    x = sample(sweep_spec(rows))
    assert np.allclose(x, [[0.09, 0.3 * 9.80665], [0.10, 0.4 * 9.80665]])


def test_integer_fields_sample_whole_values() -> None:
    s = sweep_spec(spec(parameter=[{"path": "cushions.count", "low": 16, "high": 24}],
                        sample={"method": "random", "points": 200, "seed": 1}))
    x = sample(s)[:, 0]
    assert s.parameters[0].integer
    assert np.array_equal(x, np.round(x)) and set(x) == set(range(16, 25))
    assert isinstance(s.parameters[0].decode(x[0]), int)


def test_sobol_needs_a_power_of_two_and_is_balanced() -> None:
    s = sweep_spec(spec(sample={"method": "sobol", "points": 64, "seed": 2}))
    x = sample(s)
    assert x.shape == (64, 2)
    u0 = (x[:, 0] - 0.08) / 0.04
    assert abs(u0.mean() - 0.5) < 0.02  # a balanced (0, m, s)-net: the mean is near 1/2


def test_spec_file_design_relative_to_the_file(tmp_path: Any) -> None:
    import podsim

    podsim.save(podsim.load("industrial-pod-v1"), tmp_path / "pod.toml")
    (tmp_path / "s.toml").write_text(
        'design = "pod.toml"\n[sample]\nmethod = "lhs"\npoints = 4\n'
        '[[parameter]]\npath = "cushions.nominal_gap"\nlow = "0.7 mm"\nhigh = "0.9 mm"\n')
    s = load_spec(tmp_path / "s.toml")
    assert s.design.name == "industrial-pod-v1"
    assert math.isclose(s.parameters[0].low, 7e-4)
    assert len(s.digest()) == 64
    with pytest.raises(ArgumentError, match="SPEC"):
        load_spec(tmp_path / "missing.toml")


def test_the_example_specs_are_valid() -> None:
    from pathlib import Path

    folder = Path(__file__).parents[2] / "examples" / "sweeps"
    specs = sorted(folder.glob("*.toml"))
    assert specs
    for path in specs:
        s = load_spec(path)
        assert sample(s).shape[0] >= s.points, path.name
