"""The start-up profile: its file, its checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from castorlab.errors import ParameterError
from castorlab.vehicle.maneuver import DEFAULT_PROFILE, Maneuver, read_profile
from castorlab.vehicle.startup import StartUp
from castorlab.vehicle.startup_profile import DEFAULT_STARTUP_PROFILE, StartupProfile, read_startup_profile


def test_profile_file(tmp_path):
    path = tmp_path / "profile.toml"
    path.write_text(
        '[[maneuver]]\nname = "straight"\nweight = 4\n'
        '[[maneuver]]\nturn_radius = "3m"\n'
        '[[startup]]\nname = "from rest"\ncaregiver = "holds-heading"\nmetric = "peak_free_moment"\n'
        'scale = "0.5Nm"\nweight = 3\ndistance = "6m"\nstart = "worst"\n'
        '[[startup]]\nstart = "90deg"\ngrade = "2%"\n'
        '[limits]\nmax_height_change = "20mm"\nmax_axial_load = "none"\nmax_turn_free_moment = 3\n'
    )
    profile = read_startup_profile(path)
    assert [m.label for m in profile.maneuvers] == ["straight", "turn R=+3 m, forward"]
    first, second = profile.startups
    assert (first.caregiver, first.metric, first.scale, first.weight, first.distance, first.start) == (
        "holds-heading",
        "peak_free_moment",
        0.5,
        3.0,
        6.0,
        "worst",
    )
    assert second.start == pytest.approx(math.pi / 2) and second.grade == pytest.approx(math.atan(0.02))
    assert profile.limits.max_height_change == pytest.approx(0.02)
    assert profile.limits.max_axial_load is None and profile.limits.max_turn_free_moment == 3.0
    # no [[maneuver]] or [[startup]] tables: the defaults
    only = tmp_path / "limits.toml"
    only.write_text("[limits]\nmax_height_change = 0.02\n")
    defaults = read_startup_profile(only)
    assert defaults.maneuvers == DEFAULT_PROFILE and defaults.startups == DEFAULT_STARTUP_PROFILE.startups
    # a start-up profile is not a plain profile
    with pytest.raises(ParameterError, match="belong to a start-up profile"):
        read_profile(path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("[[startup]]\nswing = 1\n", "unknown key 'swing'"),
        ('[[startup]]\nmetric = "swing"\n', "metric = 'swing'"),
        ('[[startup]]\ndistance = "8s"\n', "distance"),
        ("[limits]\nmax_height = 0.02\n", "unknown key 'max_height'"),
        ('[limits]\nmax_height_change = "-1mm"\n', "max_height_change"),
        ("[trips]\nn = 1\n", "unknown key 'trips'"),
        ("[[maneuver]]\nradius = 3\n", "unknown key 'radius'"),
    ],
)
def test_bad_profile_files_name_the_problem(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=message):
        read_startup_profile(path)


def test_profile_maneuvers_must_be_single_values():
    with pytest.raises(ParameterError, match="single values"):
        StartupProfile(maneuvers=(Maneuver(turn_radius=np.array([2.0, 3.0])),))
    with pytest.raises(ParameterError, match="sum to zero"):
        StartupProfile(maneuvers=(Maneuver(weight=0.0),), startups=(StartUp(weight=0.0),))
