import pytest

from podsim.core.units import parse_acceleration, parse_quantity


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [
        ("0.8 mm", "length", 0.8e-3),
        ("26 t", "mass", 26000.0),
        ("11.2 kPa", "pressure", 11200.0),
        ("1220 km/h", "speed", 1220 / 3.6),
        ("20 degC", "temperature", 293.15),
        ("1.72e-8 ohm*m", "resistivity", 1.72e-8),
        ("4 uH", "inductance", 4e-6),
        ("5 MN/m", "stiffness", 5e6),
        ("20 kN*s/m", "damping", 2e4),
        ("1.3 T", "flux_density", 1.3),
        ("20 mm^2", "area", 20e-6),
    ],
)
def test_unit_strings_become_si(text: str, kind: str, si: float) -> None:
    # pint's conversion factors are exact decimals: only float rounding separates them.
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-12)


def test_numbers_are_taken_as_si() -> None:
    assert parse_quantity(0.001, "length") == 0.001
    assert parse_quantity(3, "mass") == 3.0


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        ("3 kg", "is not a length"),
        ("abc", "cannot read"),
        ("", "cannot read"),
        ("nan mm", "finite"),
        (True, "expected a length"),
        ([1], "expected a length"),
    ],
)
def test_bad_values_name_the_rule(value: object, fragment: str) -> None:
    with pytest.raises(ValueError, match=fragment):
        parse_quantity(value, "length")


def test_acceleration_in_g() -> None:
    assert parse_acceleration("0.5g") == pytest.approx(0.5 * 9.80665, rel=1e-15)
    assert parse_acceleration("4.9 m/s^2") == pytest.approx(4.9)
    with pytest.raises(ValueError, match="not an acceleration"):
        parse_acceleration("3 kg")
