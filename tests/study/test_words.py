"""The answer in words (castorlab.study.words): the sign convention put into a sentence, checked against the physics."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import castorlab
from castorlab.errors import ParameterError, ParameterTypeError
from castorlab.study.words import angle_text, side_of, tilt_sentence


def test_angle_text_gives_degrees_then_radians():
    assert angle_text(0.1067) == "6.11 deg (0.107 rad)"
    assert angle_text(-0.1067, digits=2) == "-6.1 deg (-0.11 rad)"
    assert angle_text(3e-16) == "0 deg (0 rad)"


@pytest.mark.parametrize("y, side", [(-0.4, "right"), (0.22, "left"), (0.0, "middle"), (5e-4, "middle")])
def test_side_of(y, side):
    assert side_of(y) == side


@given(st.floats(-0.5, 0.5).filter(lambda c: abs(c) > 1e-6), st.floats(-1.0, 1.0).filter(lambda y: abs(y) > 2e-3))
def test_sentence_direction_follows_the_signs(cant, handle_y):
    text = tilt_sentence(cant, handle_y=handle_y, handle_name="side-bar")
    direction = "right" if cant > 0 else "left"
    side = "left" if handle_y > 0 else "right"
    assert f"to the {direction}" in text
    assert ("toward" if direction == side else "away from") in text
    assert f"at the {side} side bar" in text
    assert f"{math.degrees(abs(cant)):.3g} deg" in text


def test_vertical_and_rake_sentences():
    assert "vertical" in tilt_sentence(0.0)
    assert "vertical" in tilt_sentence(1e-12, 0.0)
    assert tilt_sentence(0.0, 0.05).endswith("2.86 deg (0.05 rad) forward, to cancel the twist of the push.")
    assert "backward" in tilt_sentence(0.1, -0.05)


@pytest.mark.parametrize("handle", ["side-bar", "rear-left", "rear-right"])
def test_designed_cant_tilts_toward_the_caregiver(handle):
    # spec section 8: the off-centre push twists the chair away from the pushing side and a cant
    # whose top leans toward the caregiver cancels it; the sentence must say so on either side.
    vehicle = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
    design = castorlab.zero_moment_cant(vehicle, handle=handle)
    y = next(h.y for h in vehicle.handles if h.name == handle)
    text = tilt_sentence(float(np.squeeze(design.cant)), handle_y=y, handle_name=handle)
    assert "toward the caregiver" in text, text


@pytest.mark.parametrize(
    "bad, error", [("x", ParameterTypeError), (math.nan, ParameterError), (None, ParameterTypeError)]
)
def test_bad_angles_are_named(bad, error):
    with pytest.raises(error, match="cant"):
        tilt_sentence(bad)
    with pytest.raises(error, match="angle"):
        angle_text(bad)


def test_sentence_for_several_castors():
    assert tilt_sentence(0.0453, handle_y=-0.4, handle_name="side-bar", castors=2).startswith(
        "Tilt the tops of both castors' swivel axes 2.6 deg (0.0453 rad) to the right, toward the caregiver"
    )
    assert "all 3 castors' swivel axes" in tilt_sentence(0.1, castors=3)
    assert (
        tilt_sentence(0.0, castors=2) == "Keep both castors' swivel axes vertical: the push does not twist the vehicle."
    )
    for bad in (0, True, 1.5):
        with pytest.raises(ParameterError, match="castors"):
            tilt_sentence(0.1, castors=bad)


def test_large_angles_and_values_are_written_out_not_in_exponent_notation():
    # a chair that circles turns 38.2 rad: "2.19e+03 deg" before, which a designer reads poorly
    from castorlab.study.words import number_text

    assert angle_text(38.2) == "2190 deg (38.2 rad)"
    assert angle_text(-38.2) == "-2190 deg (-38.2 rad)"
    assert number_text(5.1437) == "5.14" and number_text(999.4) == "999" and number_text(999.6) == "1000"
    assert number_text(2.5e7) == "2.5e+07" and number_text(0.0) == "0"


def test_a_handle_named_after_its_side_is_not_said_twice():
    sentence = tilt_sentence(0.05, handle_y=0.25, handle_name="rear-left")
    assert "the left rear handle" in sentence and "left rear left" not in sentence
    assert "the left handle" in tilt_sentence(-0.05, handle_y=0.25, handle_name="left")
    assert "the right side bar" in tilt_sentence(0.05, handle_y=-0.4, handle_name="side-bar")
