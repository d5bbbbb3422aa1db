"""Number literals of the generated languages (generator/base/literals.py)."""

from __future__ import annotations

import math

import pytest

from generator.base.literals import cpp_double, human, yaml_double


@pytest.mark.parametrize(("value", "text"), [
    (1, "1.0"), (0, "0.0"), (-0.0, "-0.0"), (1.5, "1.5"), (1e16, "1e+16"), (1e-07, "1e-07"),
    (123456789012345678, "1.2345678901234568e+17"), (math.inf, "inf"), (-math.inf, "-inf"),
])
def test_yaml_double_always_reads_as_a_float(value: float, text: str) -> None:
    assert yaml_double(value) == text
    # not an integer to strtol (rcl's YAML parser tries it first), and the same double back
    assert not text.lstrip("-").isdigit()
    assert float(text) == float(value)


def test_cpp_double_writes_infinities_as_numeric_limits() -> None:
    assert cpp_double(math.inf) == "std::numeric_limits<double>::infinity()"
    assert cpp_double(-math.inf) == "-std::numeric_limits<double>::infinity()"
    assert cpp_double(0.1) == "0.1"


@pytest.mark.parametrize(("value", "text"), [(19.999999999999996, "20"), (-0.0, "0"),
                                             (0.123456789, "0.123457")])
def test_human_rounds_float_noise(value: float, text: str) -> None:
    assert human(value) == text
