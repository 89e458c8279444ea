"""The domain's rules: which handle is pushed, and which side the caregiver is on."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from castorlab.errors import ParameterError
from castorlab.study.rules import caregiver_side, push_handle, toward_caregiver
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.presets import VEHICLE_PRESETS


@pytest.mark.parametrize(
    "preset, expected",
    [
        ("proof-of-concept-3-wheel", "side-bar"),
        ("conventional-4-wheel", "side-bar"),
        ("shopping-trolley", "side"),
        ("rollator", "rear-left"),
        ("differential-drive-robot", "drive"),
    ],
)
def test_the_side_bar_else_the_side_most_handle(preset, expected):
    vehicle = Vehicle.preset(preset)
    assert push_handle(vehicle) == expected
    if expected != "side-bar":  # the side-most: no handle lies farther from the center line
        assert all(abs(h.y) <= abs(vehicle.handle(expected).y) for h in vehicle.handles)


def test_a_named_handle_wins_and_a_wrong_one_is_named():
    vehicle = Vehicle.preset("proof-of-concept-3-wheel")
    assert push_handle(vehicle, "rear-left") == "rear-left"
    with pytest.raises(ParameterError, match="unknown handle 'tow-bar'; this vehicle has: rear-left"):
        push_handle(vehicle, "tow-bar")
    with pytest.raises(ParameterError, match="no \\[\\[handle\\]\\] to push it from"):
        push_handle(vehicle.replace(handles=()))


@given(st.floats(-2.0, 2.0, allow_nan=False))
def test_toward_the_caregiver_is_the_sign_of_y_on_the_handles_side(y):
    side = caregiver_side(y)
    assert side == ("left" if y > 0 else "right")
    assert toward_caregiver(y) * abs(y) == pytest.approx(y if y != 0 else -0.0)
    assert caregiver_side(Handle("h", 0.0, y)) == side


def test_every_preset_has_a_handle_to_push():
    for name in VEHICLE_PRESETS:
        assert push_handle(Vehicle.preset(name)) in [h.name for h in Vehicle.preset(name).handles]
