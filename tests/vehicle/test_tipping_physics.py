"""Tipping limits checked by their definition: at a limit the named wheel's normal force is zero.

The limits come from affine coefficients and a bracketing scan (``vehicle/tipping.py``); here
each finite limit is put back into the whole-body balance as an ordinary maneuver (or push), so
the check does not share the extrapolation: just inside it every wheel presses on the ground,
at it the named wheel carries nothing, just beyond it that wheel would have to pull.
"""

import dataclasses

import numpy as np
import pytest

import castorlab
from castorlab.vehicle.equations import Motion, solve_balance
from castorlab.vehicle.maneuver import STRAIGHT, maneuver_motion
from castorlab.vehicle.steady import solve_steady
from castorlab.vehicle.tipping import tipping_limits

CASES = [(0.0, 0.0), (-40.0, 0.3), (25.0, -0.2)]  # (push_vertical N, push_direction rad)


def _weight(vehicle):
    return float(vehicle.mass) * castorlab.constants.GRAVITY


def _normal(vehicle, maneuver, push_vertical, push_direction):
    state = solve_steady(
        vehicle, maneuver, handle="side-bar", push_vertical=push_vertical, push_direction=push_direction
    )
    return np.asarray(state.normal, dtype=float).reshape(-1)


@pytest.mark.parametrize("preset", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
@pytest.mark.parametrize("push_vertical, push_direction", CASES)
@pytest.mark.parametrize("field", ["grade", "cross_slope"])
def test_slope_limits_put_the_named_wheel_at_zero_load(preset, push_vertical, push_direction, field):
    vehicle = castorlab.Vehicle.preset(preset)
    limits = tipping_limits(vehicle, handle="side-bar", push_vertical=push_vertical, push_direction=push_direction)
    weight = _weight(vehicle)
    for end in (0, 1):
        limit = float(getattr(limits, field)[end])
        wheel = int(getattr(limits, f"{field}_wheel")[end])
        assert np.isfinite(limit) and wheel >= 0
        at = _normal(vehicle, dataclasses.replace(STRAIGHT, **{field: limit}), push_vertical, push_direction)
        assert abs(at[wheel]) < 1e-8 * weight
        assert np.all(at > -1e-8 * weight)  # the first wheel to lift, not a later one
        inside = _normal(vehicle, dataclasses.replace(STRAIGHT, **{field: 0.99 * limit}), push_vertical, push_direction)
        assert np.all(inside > 0)
        beyond = _normal(vehicle, dataclasses.replace(STRAIGHT, **{field: 1.01 * limit}), push_vertical, push_direction)
        assert beyond[wheel] < 0


@pytest.mark.parametrize("preset", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
@pytest.mark.parametrize("push_vertical, push_direction", CASES)
def test_vertical_force_limits_put_the_named_wheel_at_zero_load(preset, push_vertical, push_direction):
    vehicle = castorlab.Vehicle.preset(preset)
    limits = tipping_limits(vehicle, handle="side-bar", push_vertical=push_vertical, push_direction=push_direction)
    for end in (0, 1):
        limit, wheel = float(limits.push_vertical[end]), int(limits.push_vertical_wheel[end])
        at = _normal(vehicle, STRAIGHT, limit, push_direction)
        assert abs(at[wheel]) < 1e-8 * _weight(vehicle)
        assert np.all(at > -1e-8 * _weight(vehicle))
        span = limit - push_vertical
        assert np.all(_normal(vehicle, STRAIGHT, push_vertical + 0.99 * span, push_direction) > 0)
        assert _normal(vehicle, STRAIGHT, push_vertical + 1.01 * span, push_direction)[wheel] < 0


@pytest.mark.parametrize("preset", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
@pytest.mark.parametrize("push_vertical, push_direction", CASES)
def test_push_limits_put_the_named_wheel_at_zero_load_while_the_chair_accelerates(
    preset, push_vertical, push_direction
):
    # the push limit is a transient: the chair accelerates or brakes under the push while the
    # caregiver's free moment holds the heading (no yaw acceleration)
    vehicle = castorlab.Vehicle.preset(preset)
    limits = tipping_limits(vehicle, handle="side-bar", push_vertical=push_vertical, push_direction=push_direction)
    steady = solve_steady(
        vehicle, STRAIGHT, handle="side-bar", push_vertical=push_vertical, push_direction=push_direction
    )
    speed, yaw_rate, gravity = maneuver_motion(STRAIGHT)
    h = vehicle.handle("side-bar")

    def normal(push):
        motion = Motion(
            speed=speed,
            yaw_rate=yaw_rate,
            gravity=tuple(gravity),
            handle=(h.x, h.y, h.z),
            push_direction=push_direction,
            push_vertical=push_vertical,
            swivel=steady.swivels,
            swivel_rate=None,
            slip=None,
            rolling_sign=np.sign,
        )
        result = solve_balance(steady.chair, motion, push=push, yaw_acceleration=0.0)
        return np.asarray(result.normal, dtype=float).reshape(-1)

    push0 = float(np.squeeze(steady.balance.push))
    for end in (0, 1):
        limit, wheel = float(limits.push_force[end]), int(limits.push_force_wheel[end])
        assert abs(normal(limit)[wheel]) < 1e-8 * _weight(vehicle)
        assert np.all(normal(limit) > -1e-8 * _weight(vehicle))
        assert np.all(normal(push0 + 0.99 * (limit - push0)) > 0)
        assert normal(push0 + 1.01 * (limit - push0))[wheel] < 0


def test_a_maneuver_that_already_tips_has_no_limits():
    vehicle = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
    tipped = dataclasses.replace(STRAIGHT, grade=-0.2)  # the castor already lifts (limit -0.07)
    limits = tipping_limits(vehicle, tipped, handle="side-bar")
    for field in ("grade", "cross_slope", "push_force", "push_vertical"):
        assert np.all(np.isnan(getattr(limits, field)))
        assert np.all(getattr(limits, f"{field}_wheel") == -1)


def test_a_side_that_never_tips_is_infinite_with_no_wheel():
    # pressing down on a handle inside the support polygon never lifts a wheel: that end is
    # -inf, and its wheel index must say "none" (-1), while the lifting end names a wheel
    vehicle = castorlab.Vehicle.preset("conventional-4-wheel")
    x_castor = float(vehicle.castors[0].x)
    middle = castorlab.Handle("middle", x=0.5 * x_castor, y=0.0, z=0.5)
    limits = tipping_limits(vehicle, handle=middle)
    assert limits.push_vertical[0] == -np.inf and limits.push_vertical_wheel[0] == -1
    assert np.isfinite(limits.push_vertical[1]) and limits.push_vertical_wheel[1] >= 0
