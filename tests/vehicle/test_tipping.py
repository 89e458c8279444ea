"""Tipping limits: at each limit a wheel's normal force is zero, just beyond it the wheel lifts off."""

from dataclasses import replace

import numpy as np
import pytest

from castorlab.errors import ParameterError, UndefinedStateError
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.steady import steady_state
from castorlab.vehicle.tipping import describe, tipping_limits

POC = Vehicle.preset("proof-of-concept-3-wheel")
FOUR = Vehicle.preset("conventional-4-wheel").with_castor(0, cant=0.05)


def _state(vehicle, maneuver, **kw):
    return steady_state(vehicle, maneuver, on_undefined="nan", **kw)


@pytest.mark.parametrize("vehicle", [POC, FOUR], ids=["3-wheel", "4-wheel"])
@pytest.mark.parametrize("maneuver", [Maneuver(), Maneuver(turn_radius=3.0, grade=0.01), Maneuver(cross_slope=-0.02)])
def test_at_each_slope_limit_a_wheel_just_touches(vehicle, maneuver):
    limits = tipping_limits(vehicle, maneuver)
    weight = float(vehicle.weight)
    for field in ("grade", "cross_slope"):
        for side in (0, 1):
            value = float(getattr(limits, field)[side])
            wheel = int(getattr(limits, f"{field}_wheel")[side])
            if not np.isfinite(value):
                continue
            outward = np.sign(value - getattr(maneuver, field))
            inside = _state(vehicle, replace(maneuver, **{field: value - 1e-7 * outward}))
            assert np.nanmin(inside.normal_force) >= 0.0 and not inside.undefined
            assert float(inside.normal_force[wheel]) == pytest.approx(0.0, abs=1e-4 * weight)
            beyond = replace(maneuver, **{field: value + 1e-4 * outward})
            # (where two wheels lift together, a symmetric chair's castors, rounding picks the one named)
            twins = [w for w in range(len(limits.wheels)) if abs(float(inside.normal_force[w])) < 1e-4 * weight]
            names = "|".join(limits.wheels[w] for w in twins)
            with pytest.raises(UndefinedStateError, match=f"wheel ({names}) lifts off"):
                steady_state(vehicle, beyond)


def test_the_rear_heavy_chair_tips_back_downhill_and_forward_when_braked_hard():
    limits = tipping_limits(POC)
    assert limits.wheels == ("rear-left", "rear-right", "castor front")
    # held back downhill at the 1 m high side bar, the castor lifts at about 4 degrees
    assert np.degrees(limits.grade[0]) == pytest.approx(-4.03, abs=0.01)
    assert limits.wheels[limits.grade_wheel[0]] == "castor front"
    # braking with about 34 N at the side bar lifts the castor; pushing forward lifts a rear wheel
    # only at some 280 N
    assert limits.push_force[0] == pytest.approx(-33.8, abs=0.1)
    assert limits.wheels[limits.push_force_wheel[0]] == "castor front"
    assert limits.push_force[1] > 250.0
    assert "grade -4.03 to" in describe(limits)
    # a lower handle brakes without lifting the castor so easily
    low = tipping_limits(POC, handle=Handle("low", 0.0, -0.4, 0.6))
    assert low.push_force[0] < limits.push_force[0] and low.grade[0] < limits.grade[0]


def test_push_limits_by_the_simulation():
    """The push limit is the braking force at which the simulated chair lifts its castor."""
    from castorlab.vehicle.caregiver import Caregiver
    from castorlab.vehicle.simulate import simulate

    limit = float(tipping_limits(POC).push_force[0])
    simulate(
        POC,
        caregiver=Caregiver(push="constant", force=0.97 * limit),
        duration=0.3,
        initial_speed=0.83,
        initial_swivel=[0.0],
        sample_rate=200.0,
    )
    with pytest.raises(UndefinedStateError, match="castor front lifts off"):
        simulate(
            POC,
            caregiver=Caregiver(push="constant", force=1.03 * limit),
            duration=0.3,
            initial_speed=0.83,
            initial_swivel=[0.0],
            sample_rate=200.0,
        )


def test_vertical_force_limits_are_where_a_wheel_unloads():
    limits = tipping_limits(FOUR)
    for side in (0, 1):
        value, wheel = float(limits.push_vertical[side]), int(limits.push_vertical_wheel[side])
        state = _state(FOUR, Maneuver(), push_vertical=value)
        assert float(state.normal_force[wheel]) == pytest.approx(0.0, abs=1e-6)
    assert limits.push_vertical[0] < 0 < limits.push_vertical[1]


def test_arrays_broadcast_and_a_tipped_maneuver_has_no_interval():
    grades = np.array([0.0, 0.02, -0.09])
    limits = tipping_limits(POC, Maneuver(grade=grades))
    assert limits.grade.shape == (3, 2) and limits.push_force.shape == (3, 2)
    single = tipping_limits(POC, Maneuver(grade=0.02))
    assert limits.push_force[1] == pytest.approx(single.push_force, rel=1e-12)
    assert np.all(np.isnan(limits.grade[2])) and np.all(limits.grade_wheel[2] == -1)
    with pytest.raises(ParameterError, match="maneuver: expected a Maneuver"):
        tipping_limits(POC, "straight")
