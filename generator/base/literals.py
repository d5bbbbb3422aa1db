"""Number literals of the generated languages, written once: shortest round-tripping decimal
(`repr`), always with a decimal point or exponent so that C++ and YAML read a double."""

from __future__ import annotations

import math
import re


def yaml_double(x: float) -> str:
    """A YAML (and Python) float literal: `1` would be an int, which rclcpp rejects."""
    text = repr(float(x))
    # repr writes a point or an exponent, or inf/nan; three tests, not a generator per call
    return text if "." in text or "e" in text or "n" in text else text + ".0"


def cpp_double(x: float) -> str:
    """A C++ double literal; infinities as std::numeric_limits."""
    if math.isinf(x):
        return ("-" if x < 0 else "") + "std::numeric_limits<double>::infinity()"
    return yaml_double(x)


def human(x: float) -> str:
    """A number for people (docs, the kinematics report): 6 significant digits, no float
    noise (19.999999999999996 is 20) and no negative zero."""
    text = f"{x:.6g}"
    return "0" if text == "-0" else text


# `$$x`, `$$` at the end: xacro cannot read them (checked in descriptions, escaped in output)
XACRO_UNSAFE = re.compile(r"\$\$+(?![$({])")
