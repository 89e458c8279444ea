"""Maneuvers and use profiles (castorlab.vehicle.maneuver): their checks and their file."""

import pytest

from castorlab.errors import ParameterError
from castorlab.vehicle.maneuver import Maneuver


def test_maneuver_errors():
    with pytest.raises(ParameterError, match="direction = 'sideways'"):
        Maneuver(direction="sideways")
    with pytest.raises(ParameterError, match="turn_radius = 0"):
        Maneuver(turn_radius=0)
    with pytest.raises(ParameterError, match="past vertical"):
        Maneuver(grade=1.2, cross_slope=1.2)


@pytest.mark.parametrize(
    "text, message",
    [
        ("maneuver = [1, 2]\n", r"p.toml: maneuver must be an array of tables"),
        ('[[maneuver]]\nname = ["a"]\n', r"p.toml: \[\[maneuver\]\] #1 name must be a string, got an array"),
        ("[[maneuver]]\ndirection = 5\n", r"\[\[maneuver\]\] #1 direction must be a string"),
    ],
)
def test_profile_file_with_wrong_types(tmp_path, text, message):
    """Wrong TOML types in a use profile are one error naming file, table and key."""
    from castorlab.errors import CastorlabError
    from castorlab.vehicle.maneuver import read_profile

    (tmp_path / "p.toml").write_text(text)
    with pytest.raises(CastorlabError, match=message):
        read_profile(tmp_path / "p.toml")
