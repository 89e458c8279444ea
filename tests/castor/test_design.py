"""The Castor design object: validation, broadcasting, presets, TOML."""

import numpy as np
import pytest

from castorlab import Castor, presets
from castorlab.errors import CastorlabError, ParameterError, ParameterTypeError


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("wheel_radius", 0.0, r"wheel_radius = 0.0 is not allowed; wheel_radius must be a finite length > 0 m"),
        ("wheel_radius", -0.1, "wheel_radius = -0.1"),
        ("stem_length", -1e-3, "stem_length = -0.001"),
        ("trail", -0.01, "trail = -0.01"),
        ("cant", np.pi / 2, r"cant = 1.57\d* is not allowed; cant must be a finite angle with \|value\| < pi/2"),
        ("rake", -2.0, "rake = -2.0"),
        ("bank", np.nan, "bank = nan"),
        ("lateral_trail", np.inf, "lateral_trail = inf"),
    ],
)
def test_invalid_fields_name_parameter_value_and_range(field, value, match):
    with pytest.raises(ParameterError, match=match):
        Castor(**{field: value})


@pytest.mark.parametrize(
    "value, match",
    [
        ("abc", "cant: expected a number or array of numbers, got the string 'abc'"),
        ("0.1", "got the string '0.1'"),
        (True, "cant: expected a number, got the boolean True"),
        (np.array([True, False]), "got a boolean array"),
        (0.1 + 0.2j, "cant: expected a real number, got the complex value"),
        ([0.1, None], "cant: expected a number or array of numbers"),
        (object(), "cant: expected a number"),
    ],
)
def test_wrong_types_are_type_errors_naming_the_parameter(value, match):
    with pytest.raises(ParameterTypeError, match=match) as info:
        Castor(cant=value)
    assert isinstance(info.value, TypeError) and isinstance(info.value, CastorlabError)


def test_a_number_too_large_for_a_float_is_a_parameter_error():
    with pytest.raises(ParameterError, match=r"cant = 10000000000000000000\.\.\.00000000 is too large for a float"):
        Castor(cant=10**400)


def test_array_error_says_how_many_entries():
    with pytest.raises(ParameterError, match=r"trail = -1.0 \(at 1 of 3 entries\)"):
        Castor(trail=[0.05, -1.0, 0.02])


def test_a_bad_value_can_be_caught_as_a_value_error():
    with pytest.raises(ValueError, match="trail = -1.0"):
        Castor(trail=-1.0)
    with pytest.raises(ValueError, match="unknown castor preset"):
        Castor.preset("nope")


def test_fields_broadcast_and_are_read_only():
    castor = Castor(cant=np.array([0.0, 0.1]), trail=np.array([[0.03], [0.05], [0.07]]))
    assert castor.shape == (3, 2)
    with pytest.raises(ValueError):
        castor.cant[0] = 1.0
    with pytest.raises(AttributeError):
        castor.cant = 0.2
    with pytest.raises(ParameterError, match="do not broadcast"):
        Castor(cant=np.zeros(2), trail=np.full(3, 0.05))


def test_replace_and_unknown_keys():
    castor = Castor.preset("reference-treadmill")
    assert castor.replace(cant=0.2).cant == 0.2
    assert castor.cant == 0.1
    with pytest.raises(ParameterError, match="unknown key 'cnat'"):
        castor.replace(cnat=0.2)


def test_presets_listed_with_sources():
    listing = presets()
    assert "reference-treadmill" in listing and "inferred" in listing["reference-treadmill"]
    reference = Castor.preset("reference-treadmill")
    assert (reference.wheel_radius, reference.trail, reference.stem_length) == (0.095, 0.05, 0.175)
    assert (reference.lateral_trail, reference.bank) == (0.0, 0.0)
    with pytest.raises(ParameterError, match="unknown castor preset 'nope'; available: reference-treadmill"):
        Castor.preset("nope")


def test_repr_shows_units():
    text = repr(Castor.preset("reference-treadmill"))
    assert "cant=0.1 rad (5.73 deg)" in text and "wheel_radius=0.095 m" in text
    assert "array(shape=(3,)" in repr(Castor(cant=[0.0, 0.1, 0.2]))


def test_toml_round_trip(tmp_path):
    castor = Castor(cant=np.array([0.0, 0.05, 0.1]), trail=0.04, name="sweep")
    path = tmp_path / "c.toml"
    castor.to_toml(path)
    assert Castor.from_toml(path) == castor


def test_toml_with_units_and_errors(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[castor]\ncant = "5.7deg"\nwheel_radius = "95mm"\n')
    castor = Castor.from_toml(path)
    assert castor.cant == pytest.approx(np.radians(5.7)) and castor.wheel_radius == pytest.approx(0.095)
    path.write_text("[castor]\ncant = 0.1\ncamber = 0.2\n")
    with pytest.raises(ParameterError, match=r"c.toml: \[castor\]: unknown key 'camber'"):
        Castor.from_toml(path)
    path.write_text('[castor]\ncant = "5kg"\n')
    with pytest.raises(ParameterError, match="c.toml: \\[castor\\]: cant: unknown or wrong unit 'kg'"):
        Castor.from_toml(path)
    path.write_text("[castr]\ncant = 0.1\n")
    with pytest.raises(ParameterError, match="unknown key 'castr'"):
        Castor.from_toml(path)
    path.write_text("[castor\n")
    with pytest.raises(ParameterError, match="not valid TOML"):
        Castor.from_toml(path)
    with pytest.raises(ParameterError, match="file not found"):
        Castor.from_toml(tmp_path / "missing.toml")


# ---------------------------------------------------------------- design files with wrong types
@pytest.mark.parametrize(
    "text, message",
    [
        ("castor = 5\n", r"d.toml: castor must be a table, got an integer 5"),
        ('castor = "reference"\n', r"d.toml: castor must be a table, got a string"),
        ("[castor]\ncant = []\n", r"d.toml: \[castor\]: cant = \[\] is an empty list"),
        (
            "[castor]\ncant = {a = 1}\n",
            r"d.toml: \[castor\]: cant: expected a number or a string with a unit, got dict",
        ),
        ("[castor]\ncant = true\n", r"d.toml: \[castor\]: cant: expected a number, got the boolean True"),
        (
            "[castor]\ncant = [[0.1]]\n",
            r"d.toml: \[castor\]: cant: expected a number or a string with a unit, got list",
        ),
        (
            "[castor]\ncant = 1979-05-27\n",
            r"d.toml: \[castor\]: cant: expected a number or a string with a unit, got date",
        ),
        ("[castor]\nname = 5\n", r"d.toml: \[castor\]: name must be a string, got an integer 5"),
        ("[castor]\ntrail = 1e400\n", r"trail = inf is not allowed"),
    ],
)
def test_design_file_with_wrong_types_is_one_error_naming_file_table_and_key(tmp_path, text, message):
    path = tmp_path / "d.toml"
    path.write_text(text)
    with pytest.raises(CastorlabError, match=message):
        Castor.from_toml(path)
