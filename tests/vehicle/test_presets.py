"""The vehicle presets (castorlab.vehicle.presets): listed with their sources; the trolley,
rollator and robot with layouts sound, and the physics the gallery tells about them (side-push
cants, the castor flip of a reversing robot) holds.

Their TOML round trip is checked with every preset in ``test_model.py``.
"""

import math

import numpy as np
import pytest

import castorlab
from castorlab.constants import GRAVITY
from castorlab.errors import ParameterError
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.presets import vehicle_presets
from castorlab.vehicle.steady import steady_state

NEW = ("shopping-trolley", "rollator", "differential-drive-robot")
SIDE = {"shopping-trolley": "side", "rollator": "rear-right"}
AT_REST = Maneuver(speed=0.0)


def test_presets_are_listed_with_sources():
    listing = vehicle_presets()
    assert set(listing) >= {"proof-of-concept-3-wheel", "conventional-4-wheel"}
    assert "not published" in listing["proof-of-concept-3-wheel"]
    assert "calibrated" in listing["proof-of-concept-3-wheel"]
    with pytest.raises(ParameterError, match="unknown vehicle preset 'x'; available: proof-of-concept"):
        Vehicle.preset("x")


@pytest.mark.parametrize("name", NEW)
def test_sources_say_what_is_assumed(name):
    source = vehicle_presets()[name]
    assert "not measured" in source and "plausible" in source
    vehicle = Vehicle.preset(name)
    assert vehicle.name == name
    # every castor of a preset starts vertical: the cant is what a designer finds
    assert all(float(m.castor.cant) == 0.0 and float(m.castor.rake) == 0.0 for m in vehicle.castors)


@pytest.mark.parametrize("name", NEW)
def test_layout_is_sound(name):
    vehicle = Vehicle.preset(name)
    ys = np.array([float(m.y) for m in vehicle.castors])
    assert np.allclose(np.sort(ys), np.sort(-ys)), "castors mirror about the centerline"
    x_com = float(vehicle.center_of_mass[0])
    contacts = [float(m.x - m.castor.trail) for m in vehicle.castors]
    assert 0.0 < x_com < min(contacts), "the center of mass lies between the axle and the castors' contacts"
    assert float(vehicle.center_of_mass[1]) == 0.0


@pytest.mark.parametrize("name", NEW)
def test_castor_load_at_rest_is_the_moment_balance_about_the_rear_axle(name):
    """At rest with vertical trailing castors: castors carry W x_com / x_contact, whatever the springs."""
    vehicle = Vehicle.preset(name)
    state = steady_state(vehicle, AT_REST, handle=vehicle.handles[0].name)
    castor_load = state.normal_force[2:].sum()
    contact_x = float(vehicle.castors[0].x - vehicle.castors[0].castor.trail)
    assert castor_load == pytest.approx(vehicle.weight * float(vehicle.center_of_mass[0]) / contact_x, rel=1e-9)
    assert state.normal_force.sum() == pytest.approx(vehicle.weight, rel=1e-12)
    assert np.allclose(state.normal_force[2:], state.normal_force[2], rtol=1e-9)  # shared equally


def test_the_rollator_lumps_the_hand_load_on_its_handles():
    rollator = Vehicle.preset("rollator")
    frame, hands = 7.5, 5.0
    assert float(rollator.mass) == frame + hands
    handle = rollator.handle("rear-center")
    # the hands press where the handles are: the lumped center of mass lies on the line to them
    x, _y, z = (float(c) for c in rollator.center_of_mass)
    assert (frame * x - frame * 0.22) == pytest.approx(hands * (float(handle.x) - x), abs=1e-12)
    assert (frame * z - frame * 0.45) == pytest.approx(hands * (float(handle.z) - z), abs=1e-12)


def test_the_robot_drive_pushes_on_the_ground_and_balances_the_rolling_resistance():
    robot = Vehicle.preset("differential-drive-robot")
    drive = robot.handle("drive")
    assert (float(drive.x), float(drive.y), float(drive.z)) == (0.0, 0.0, 0.0)
    state = steady_state(robot, handle="drive")
    rolling = (
        float(robot.rear_axle.rolling_resistance) * state.normal_force[:2].sum()
        + float(robot.castors[0].rolling_resistance) * state.normal_force[2]
    )
    assert float(state.push_force) == pytest.approx(rolling, rel=1e-9)
    assert float(state.free_moment) == pytest.approx(0.0, abs=1e-12)
    # a push on the ground does not pitch the robot; only the wheels' rolling-resistance moments
    # (f N r about -b2 on each wheel rolling forward) move load off the castor: moments about the axle
    n_rear, n_castor = state.normal_force[:2].sum(), state.normal_force[2]
    rolling_moments = (
        float(robot.rear_axle.rolling_resistance * robot.rear_axle.wheel_radius) * n_rear
        + float(robot.castors[0].rolling_resistance * robot.castors[0].castor.wheel_radius) * n_castor
    )
    contact_x = float(robot.castors[0].x - robot.castors[0].castor.trail)
    assert n_castor * contact_x + rolling_moments == pytest.approx(
        robot.weight * float(robot.center_of_mass[0]), rel=1e-9
    )
    assert steady_state(robot, AT_REST, handle="drive").normal_force[2] > n_castor


@pytest.mark.parametrize("name", SIDE)
def test_side_push_is_cancelled_by_a_small_positive_cant_of_both_castors(name):
    vehicle = Vehicle.preset(name)
    handle = SIDE[name]
    assert float(vehicle.handle(handle).y) < 0  # pushed from the right
    vertical = steady_state(vehicle, handle=handle)
    assert float(vertical.free_moment) < 0  # ... it turns left, the user twists back
    design = zero_moment_cant(vehicle, handle=handle, castor_index="all")
    cant = float(design.cant)
    assert 0.0 < cant < 0.1
    canted = vehicle
    for i in range(len(vehicle.castors)):
        canted = canted.with_castor(i, cant=cant)
    assert float(steady_state(canted, handle=handle).free_moment) == pytest.approx(0.0, abs=1e-9)
    # first-order estimate: the push's moment over the castors' lateral force arm (theory page), within 15 %
    contact_x = float(vehicle.castors[0].x - vehicle.castors[0].castor.trail)
    castor_load = float(vertical.normal_force[2:].sum())
    estimate = float(vertical.push_force) * abs(float(vehicle.handle(handle).y)) / (castor_load * contact_x)
    assert cant == pytest.approx(estimate, rel=0.15)
    # mirror: pushed from the left, the same cant the other way
    h = vehicle.handle(handle)
    mirrored = vehicle.replace(handles=(Handle("left", h.x, -h.y, h.z),))
    assert float(zero_moment_cant(mirrored, handle="left", castor_index="all").cant) == pytest.approx(-cant, abs=1e-9)


@pytest.mark.parametrize("name", SIDE)
def test_the_cant_shifts_the_turns_toward_the_pushing_side(name):
    vehicle, handle = Vehicle.preset(name), SIDE[name]
    cant = float(zero_moment_cant(vehicle, handle=handle, castor_index="all").cant)
    canted = vehicle
    for i in range(len(vehicle.castors)):
        canted = canted.with_castor(i, cant=cant)
    turns = Maneuver(turn_radius=np.array([-2.0, 2.0]))
    before = steady_state(vehicle, turns, handle=handle).free_moment
    after = steady_state(canted, turns, handle=handle).free_moment
    assert np.all(after > before)  # the whole curve moves up
    assert abs(after[0]) < abs(before[0]) and abs(after[1]) > abs(before[1])


def test_a_reversing_robot_flips_its_castor_and_a_slanted_castor_pushes_the_same_way_both_ways():
    robot = Vehicle.preset("differential-drive-robot")
    mount = robot.castors[0]
    slanted = robot.with_castor(0, cant=0.1)
    forward = steady_state(slanted, handle="drive")
    backward = steady_state(slanted, Maneuver(direction="backward"), handle="drive")
    assert float(forward.swivel[0]) == pytest.approx(0.0, abs=1e-9)
    assert abs(float(backward.swivel[0])) == pytest.approx(math.pi, abs=1e-9)
    # the cant's lateral force keeps its side: the drive's trim keeps its sign and nearly its size
    assert float(forward.free_moment) * float(backward.free_moment) > 0
    assert float(backward.free_moment) == pytest.approx(float(forward.free_moment), rel=0.1)
    # and a vertical castor needs no trim either way
    for maneuver in (Maneuver(), Maneuver(direction="backward")):
        assert float(steady_state(robot, maneuver, handle="drive").free_moment) == pytest.approx(0.0, abs=1e-12)
    # reversing, the forward-trailing orientation is unstable and the backward-trailing one stable
    castor = mount.castor.replace(cant=0.1)
    for c in (mount.castor, castor):
        rate = castorlab.swivel_rate(
            c, np.array([0.01, -0.01, math.pi - 0.01, -math.pi + 0.01]), mount.x, mount.y, -0.3, 0.0, 0.0
        )
        assert rate[0] > 0 and rate[1] < 0  # pushed away from swivel 0
        assert rate[2] > 0 and rate[3] < 0  # pulled toward swivel pi
    # half way through the flip the slanted castor's sideways force is gone (wheel sideways)
    loads = castor.loads(np.array([0.0, math.pi / 2, math.pi]), 40.0)
    side = loads.force_on_vehicle[:, 1]
    assert side[0] == pytest.approx(side[2], rel=0.05) and abs(side[1]) < 0.05 * abs(side[0])


def test_mass_scales_the_robot_loads_and_not_its_design():
    robot = Vehicle.preset("differential-drive-robot")
    offset = robot.replace(handles=(Handle("drive", 0.0, -0.05, 0.0),))
    light = zero_moment_cant(offset, handle="drive")
    heavy = zero_moment_cant(offset.replace(mass=2 * float(robot.mass)), handle="drive")
    assert float(heavy.cant) == pytest.approx(float(light.cant), abs=1e-9)
    assert float(heavy.push_force) == pytest.approx(2 * float(light.push_force), rel=1e-9)
    assert GRAVITY > 0
