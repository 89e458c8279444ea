"""zero_moment_cant on every path: other maneuvers and handles, no root in the bounds, tipping.

Each design is checked independently: the designed cant is put on the vehicle and the public
steady state (with its lift-off check) must give zero free moment in that same maneuver, at
that same handle. These paths were never taken by the suite before (mutation testing showed
the maneuver, the handle and the "not found" branch could be dropped unnoticed).
"""

import numpy as np
import pytest

import castorlab
from castorlab.errors import UndefinedStateError
from castorlab.vehicle.maneuver import STRAIGHT, Maneuver

VEHICLE = castorlab.Vehicle.preset("proof-of-concept-3-wheel")


def _free_moment_with(cant, maneuver, handle, vehicle=VEHICLE, index=0):
    designed = vehicle.with_castor(index, cant=float(cant))
    return float(np.squeeze(castorlab.steady_state(designed, maneuver, handle=handle).free_moment))


@pytest.mark.parametrize(
    "maneuver",
    [
        Maneuver(turn_radius=2.0),
        Maneuver(turn_radius=-3.0),
        Maneuver(grade=0.05),
        Maneuver(cross_slope=-0.04),
        Maneuver(direction="backward", speed=0.5),
    ],
)
def test_the_design_zeroes_the_free_moment_of_its_own_maneuver(maneuver):
    design = castorlab.zero_moment_cant(VEHICLE, maneuver)
    assert bool(design.found) and not bool(design.undefined)
    assert abs(_free_moment_with(design.cant, maneuver, "side-bar")) < 1e-9
    assert float(design.free_moment) == pytest.approx(_free_moment_with(design.cant, maneuver, "side-bar"), abs=1e-12)
    straight = castorlab.zero_moment_cant(VEHICLE)
    assert abs(float(design.cant) - float(straight.cant)) > 1e-4  # the maneuver matters


@pytest.mark.parametrize("handle", ["rear-left", "rear-right", castorlab.Handle("mine", x=0.1, y=-0.3, z=0.8)])
def test_the_design_is_for_the_handle_it_was_given(handle):
    design = castorlab.zero_moment_cant(VEHICLE, handle=handle)
    assert abs(_free_moment_with(design.cant, STRAIGHT, handle)) < 1e-9
    state = castorlab.steady_state(VEHICLE.with_castor(0, cant=float(design.cant)), handle=handle)
    assert float(design.push_force) == pytest.approx(float(np.squeeze(state.push_force)), rel=1e-12)


def test_bounds_without_a_root_give_not_found_not_undefined():
    design = castorlab.zero_moment_cant(VEHICLE, bounds=(0.3, 0.5))  # the root is at 0.0898
    assert not bool(design.found) and not bool(design.undefined)
    for field in ("cant", "free_moment", "push_force"):
        assert np.isnan(getattr(design, field))
    assert design.castor_index == (0,)


def test_a_batch_mixes_found_and_not_found_element_by_element():
    y = np.array([-0.4, 0.4, -0.6])
    handle = castorlab.Handle("bar", x=0.0, y=y, z=1.0)
    design = castorlab.zero_moment_cant(VEHICLE, handle=handle, bounds=(0.0, 0.5))
    # a caregiver at the left needs a negative cant: outside these bounds
    assert design.found.tolist() == [True, False, True]
    assert np.isnan(design.cant[1]) and np.isnan(design.push_force[1]) and np.isnan(design.free_moment[1])
    for i in (0, 2):
        single = castorlab.zero_moment_cant(VEHICLE, handle=castorlab.Handle("bar", x=0.0, y=y[i], z=1.0))
        assert design.cant[i] == pytest.approx(float(single.cant), abs=1e-11)
        assert design.push_force[i] == pytest.approx(float(single.push_force), rel=1e-10)
    assert not np.any(design.undefined)


def test_no_root_downhill_is_not_found_in_either_policy():
    # downhill at 0.2 rad the push that holds the speed lifts the castor at every cant (limit
    # -0.070 rad) and no cant in the bounds zeroes the free moment: nothing is found, and a
    # fallback evaluation must not be reported as the design's failure
    downhill = Maneuver(grade=-0.2)
    for policy in ("raise", "nan"):
        design = castorlab.zero_moment_cant(VEHICLE, downhill, on_undefined=policy)
        assert not bool(design.found) and not bool(design.undefined)


def test_a_designed_cant_that_tips_is_reported_not_returned():
    # pulled back downhill from a 3 m high handle: the cant that zeroes the free moment
    # (0.351 rad) exists on the balance's smooth continuation, but there a wheel lifts off
    high = castorlab.Handle("high", x=0.0, y=-0.4, z=3.0)
    downhill = Maneuver(grade=-0.03)
    with pytest.raises(UndefinedStateError, match=r"cant 0\.351\d* rad .* lifts off"):
        castorlab.zero_moment_cant(VEHICLE, downhill, handle=high)
    design = castorlab.zero_moment_cant(VEHICLE, downhill, handle=high, on_undefined="nan")
    assert bool(design.undefined) and not bool(design.found)
    assert np.isnan(design.cant) and np.isnan(design.free_moment) and np.isnan(design.push_force)
    # independently: at that cant the maneuver itself lifts a wheel (its tipping limits are NaN)
    assert np.all(np.isnan(castorlab.tipping_limits(VEHICLE.with_castor(0, cant=0.35127), downhill, handle=high).grade))


def test_a_castor_without_trail_is_undefined_at_every_cant():
    # no trail: the castor has no trailing orientation at any cant, so nothing can be designed;
    # 'nan' must report it (it used to raise from inside the scan even with 'nan')
    no_trail = VEHICLE.with_castor(0, trail=0.0)
    with pytest.raises(UndefinedStateError, match="steady swivel undefined"):
        castorlab.zero_moment_cant(no_trail)
    design = castorlab.zero_moment_cant(no_trail, on_undefined="nan")
    assert bool(design.undefined) and not bool(design.found) and np.isnan(design.cant)
    state = castorlab.steady_state(no_trail, on_undefined="nan")
    assert bool(np.all(state.undefined)) and np.isnan(state.free_moment)


@pytest.mark.parametrize("preset", ["shopping-trolley", "rollator"])
def test_a_push_at_the_middle_of_a_symmetric_vehicle_needs_no_cant(preset):
    # the free moment is zero to rounding at every cant: the answer is the vertical axis, not a
    # root finder's complaint about a bracket whose ends have the same sign
    vehicle = castorlab.Vehicle.preset(preset)
    design = castorlab.zero_moment_cant(vehicle, handle="rear-center", castor_index="all")
    assert bool(design.found) and float(design.cant) == 0.0
    assert abs(float(design.free_moment)) < 1e-9


def test_a_batch_in_which_one_designed_cant_tips_names_it_and_counts_it():
    # the same pull back downhill, from a 1 m and a 3 m high handle: only the high one's design tips
    handle = castorlab.Handle("bar", x=0.0, y=-0.4, z=np.array([1.0, 3.0]))
    downhill = Maneuver(grade=-0.03)
    with pytest.raises(
        UndefinedStateError,
        match=r"the cant 0\.351\d* rad .* undefined in the maneuver "
        r"\(at 1 of 2 states\): a wheel lifts off",
    ):
        castorlab.zero_moment_cant(VEHICLE, downhill, handle=handle)
    design = castorlab.zero_moment_cant(VEHICLE, downhill, handle=handle, on_undefined="nan")
    assert design.found.tolist() == [True, False] and design.undefined.tolist() == [False, True]
    low = castorlab.zero_moment_cant(VEHICLE, downhill, handle=castorlab.Handle("bar", x=0.0, y=-0.4, z=1.0))
    assert design.cant[0] == pytest.approx(float(low.cant), abs=1e-11) and np.isnan(design.cant[1])
