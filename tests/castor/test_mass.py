"""Castor mass properties (castorlab.castor.mass): presets, files, strict fields."""

import pytest

from castorlab.castor.design import PRESET_MASSES, Castor
from castorlab.castor.mass import MASSLESS, CastorMass
from castorlab.errors import ParameterError

HEAVY = Castor.preset("reference-treadmill", with_mass=True)


def test_presets_are_massless_by_default_and_carry_estimates_with_a_source():
    assert Castor.preset("reference-treadmill").mass == MASSLESS
    assert HEAVY.mass.total_mass == pytest.approx(0.70)
    for name, (values, source) in PRESET_MASSES.items():
        assert "estimated" in source and Castor.preset(name, with_mass=True).mass == CastorMass(**values)


def test_mass_fields_round_trip_and_are_strict(tmp_path):
    text = HEAVY.to_toml(tmp_path / "c.toml")
    assert "fork_mass = 0.25" in text
    assert Castor.from_toml(tmp_path / "c.toml") == HEAVY
    assert Castor.from_dict({"wheel_mass": "450g"}).mass.wheel_mass == pytest.approx(0.45)
    with pytest.raises(ParameterError, match="fork_mas"):
        Castor.from_dict({"fork_mas": 0.2})
    with pytest.raises(ParameterError, match="wheel_mass"):
        Castor.from_dict({"wheel_mass": -1.0})
    assert HEAVY.replace(fork_mass=0.3).mass.fork_mass == 0.3
    assert HEAVY.replace(cant=0.2).mass == HEAVY.mass
    assert "fork_mass" not in Castor.preset("reference-treadmill").to_toml()
