"""Parsing of values with units at the edges."""

import numpy as np
import pytest

from castorlab.errors import ParameterError
from castorlab.units import parse_quantity, parse_values


@pytest.mark.parametrize("text, kind, expected", [
    ("5.7deg", "angle", np.radians(5.7)), ("0.1", "angle", 0.1), ("100mrad", "angle", 0.1),
    ("95mm", "length", 0.095), ("9.5cm", "length", 0.095), ("60N", "force", 60.0),
    ("1.2kN", "force", 1200.0), ("3km/h", "speed", 3 / 3.6), ("2.5%", "dimensionless", 0.025),
    ("-1e-3", "length", -1e-3), (0.5, "angle", 0.5), ("2.5 N m", "moment", 2.5), ("2.5N m", "moment", 2.5),
    ("3 km/h", "speed", 3 / 3.6),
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
    ("0:2:0.5 N m", ("0:2:0.5", "N m")), ("1.5", ("1.5", "")),
])
def test_split_unit(text, expected):
    from castorlab.units import split_unit

    assert split_unit(text) == expected


#: every unit symbol castorlab accepts -> its value in SI, written out independently of KINDS
SI_VALUE = {
    "rad": 1.0, "mrad": 1e-3, "deg": 0.017453292519943295, "°": 0.017453292519943295,
    "m": 1.0, "cm": 0.01, "mm": 0.001, "km": 1000.0, "in": 0.0254,
    "N": 1.0, "kN": 1000.0, "mN": 0.001, "kg": 1.0, "g": 0.001,
    "m/s": 1.0, "km/h": 1000.0 / 3600.0, "s": 1.0, "ms": 0.001, "min": 60.0, "Hz": 1.0, "kHz": 1000.0,
    "Nm": 1.0, "N*m": 1.0, "N.m": 1.0, "N m": 1.0, "kg*m^2": 1.0, "kgm2": 1.0, "": 1.0, "%": 0.01,
    "N*m*s/rad": 1.0, "Nms/rad": 1.0, "Nms": 1.0, "N/m": 1.0, "kN/m": 1000.0, "N/mm": 1000.0,
}


def test_every_unit_converts_to_si():
    from castorlab.units import KINDS, format_quantity

    for kind, units in KINDS.items():
        format_quantity(1.0, kind)   # every kind has an SI symbol to show
        for unit in units:
            assert unit in SI_VALUE, f"{unit!r} ({kind}) has no test value"
            assert parse_quantity(f"2.5{unit}", kind, "x") == pytest.approx(2.5 * SI_VALUE[unit], rel=1e-15), unit
