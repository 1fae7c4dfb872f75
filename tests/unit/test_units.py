import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from podsim.core.units import (
    DIMENSIONS,
    PREFIXES,
    UNITS,
    _registry,
    from_table,
    parse_acceleration,
    parse_quantity,
)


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


# The built-in table against pint, the independent reader it stands in for.

TABLE_NAMES = [*UNITS, *(p + n for n, (_f, _d, prefixed) in UNITS.items() if prefixed
                         for p in PREFIXES)]


def _pint(text: str) -> tuple[float, dict[str, float]]:
    q = _registry().Quantity(text).to_base_units()
    return float(q.magnitude), {str(k): float(v) for k, v in q.dimensionality.items() if v}


@pytest.mark.parametrize("name", TABLE_NAMES)
def test_every_table_unit_is_pints(name: str) -> None:
    # Same name, same meaning, same float: both multiply exact decimal factors once.
    assert from_table(f"1 {name}") == _pint(f"1 {name}")


def test_every_kind_has_its_si_unit_in_the_table() -> None:
    for kind, (_dim, example, si) in DIMENSIONS.items():
        assert from_table(f"1 {si}") is not None and from_table(f"1 {si}")[0] == 1.0, kind
        assert parse_quantity(example, kind) == pytest.approx(_pint(example)[0], rel=1e-15)


@settings(max_examples=300, deadline=None)
@given(number=st.floats(min_value=-1e6, max_value=1e6, allow_nan=False),
       terms=st.lists(st.tuples(st.sampled_from(TABLE_NAMES),
                                st.sampled_from(["", "^2", "^-1", "**3", " ^ -2"]),
                                st.sampled_from([" ", "*", "/", " / ", " * "])),
                      min_size=1, max_size=4))
def test_expressions_read_as_pint_reads_them(number: float,
                                             terms: list[tuple[str, str, str]]) -> None:
    text = repr(number) + " " + "".join(u + p + sep for u, p, sep in terms)[:-len(terms[-1][2])]
    mine = from_table(text)
    assert mine is not None, text
    value, dims = _pint(text)
    assert mine[1] == dims, text
    # Up to four units of up to three factors each: a few roundings of 2^-53 apart at most.
    assert mine[0] == pytest.approx(value, rel=1e-13, abs=1e-300), text


@pytest.mark.parametrize(("text", "kind", "si"), [
    ("1 ft", "length", 0.3048),
    ("2 psi", "pressure", 2 * 6894.757293168361),
    ("3 (kN/m)", "stiffness", 3000.0),
    ("1 lb", "mass", 0.45359237),
])
def test_other_units_go_to_pint(text: str, kind: str, si: float) -> None:
    assert from_table(text) is None
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize("text", ["3 kg", "3 lb"])
def test_both_readers_word_a_wrong_dimension_alike(text: str) -> None:
    with pytest.raises(ValueError, match=r"is not a length: it has dimension \[mass\], "
                                         r"expected \[length\]"):
        parse_quantity(text, "length")


def test_si_designs_load_without_pint() -> None:
    code = ("import sys, podsim\n"
            "podsim.load('industrial-pod')\n"
            "from podsim.core.units import parse_quantity\n"
            "parse_quantity('20 kN*s/m', 'damping')\n"
            "assert 'pint' not in sys.modules, 'pint was imported'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=False)
    assert res.returncode == 0, res.stderr
