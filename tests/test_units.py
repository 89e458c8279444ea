"""Parsing of values with units at the edges."""

import numpy as np
import pytest

from castorlab.errors import ParameterError
from castorlab.units import parse_quantity, parse_values


@pytest.mark.parametrize("text, kind, expected", [
    ("5.7deg", "angle", np.radians(5.7)), ("0.1", "angle", 0.1), ("100mrad", "angle", 0.1),
    ("95mm", "length", 0.095), ("9.5cm", "length", 0.095), ("60N", "force", 60.0),
    ("1.2kN", "force", 1200.0), ("3km/h", "speed", 3 / 3.6), ("2.5%", "dimensionless", 0.025),
    ("-1e-3", "length", -1e-3), (0.5, "angle", 0.5),
])
def test_single_values(text, kind, expected):
    assert parse_quantity(text, kind, "x") == pytest.approx(expected)


def test_ranges_include_stop_and_share_the_unit():
    assert np.allclose(parse_values("-180:180:45deg", "angle", "swivel"), np.radians(np.arange(-180, 181, 45)))
    assert np.allclose(parse_values("-180deg:180deg:45deg", "angle", "swivel"),
                       parse_values("-180:180:45deg", "angle", "swivel"))
    assert np.allclose(parse_values("0:0.2:0.05", "angle", "cant"), [0, 0.05, 0.1, 0.15, 0.2])
    assert np.allclose(parse_values("0,50,95mm", "length", "r"), [0, 0.05, 0.095])


@pytest.mark.parametrize("text, match", [
    ("5kg", "cant: unknown or wrong unit 'kg' in '5kg'; cant is an angle, allowed units: 'rad'"),
    ("abc", "cant: cannot read 'abc' as an angle"),
    ("0:1", "a range is start:stop:step"),
    ("0:1:0", "step must be > 0"),
    ("1:0:0.1", "stop must be >= start"),
])
def test_errors_name_the_parameter(text, match):
    with pytest.raises(ParameterError, match=match):
        parse_values(text, "angle", "cant")


@pytest.mark.parametrize("text, expected", [
    ("-20:20deg", ("-20:20", "deg")), ("95mm", ("95", "mm")), ("0.1", ("0.1", "")),
    ("0,50,95mm", ("0,50,95", "mm")), ("-inf", ("-inf", "")), ("3km/h", ("3", "km/h")),
])
def test_split_unit(text, expected):
    from castorlab.units import split_unit

    assert split_unit(text) == expected
