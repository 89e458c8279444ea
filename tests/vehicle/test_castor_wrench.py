"""The castor's own wrench in the whole-body balance, with the castor's mass, checked by hand.

A castor with mass hangs its weight on the fork: about a tilted swivel axis the weight has a
moment that the ground's lateral force balances too (frictionless swivel bearing). The weight
itself is part of the vehicle's mass at its center of mass, so what the castor passes to the
vehicle at D is the ground's contact force and its moment about D. Checked here from sides that
share no code with the balance:

- the castor in equilibrium, assembled by hand (``tests/reference.py``'s ten equations at the
  ground's normal force, the fork's and wheel's centers of mass placed by hand in the fork
  frame): the force and moment at D the balance reports are those of the ground's contact force,
  and the bearing transmits no moment about the swivel axis once the weight's own moment is added;
- the six equations of the whole vehicle summed by hand with those castor wrenches, on slopes and
  in turns, three and four wheels (the weight's moment about a canted axis changes with the slope);
- mirror symmetry of a chair with massive castors;
- the limit of a massless castor, and a push perpendicular to the heading (refused: no push along
  the chair holds the speed) next to one just short of it (the hand balance still holds).
"""

import dataclasses

import numpy as np
import pytest

from castorlab.castor.design import PRESET_MASSES
from castorlab.castor.mass import CastorMass
from castorlab.errors import ParameterError
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.steady import Maneuver, gravity_vector, solve_steady, steady_state

from reference import point_geometry, point_loads

POC = Vehicle.preset("proof-of-concept-3-wheel")
FOUR = Vehicle.preset("conventional-4-wheel")
NAMES = ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
#: a heavy castor with its fork's center of mass well off the swivel axis, so that its weight matters
HEAVY = CastorMass(fork_mass=0.6, fork_com_behind=0.03, fork_com_below=0.09, wheel_mass=1.2)

MANEUVERS = [Maneuver(), Maneuver(grade=0.06, cross_slope=-0.05), Maneuver(grade=-0.05, cross_slope=0.07),
             Maneuver(turn_radius=2.5, speed=1.1), Maneuver(turn_radius=-3.0, direction="backward", cross_slope=0.04)]


def _chairs():
    three = POC.with_castor(0, cant=0.12, rake=0.05, bank=0.03, mass=HEAVY)
    four = FOUR.with_castor(0, cant=0.1, rake=-0.04, bank=0.02, mass=HEAVY).with_castor(
        1, cant=-0.06, rake=0.03, mass=CastorMass(**PRESET_MASSES["reference-treadmill"][0]))
    return {"three wheels": three, "four wheels": four.replace(center_of_mass=(0.2, 0.03, 0.45))}


CHAIRS = _chairs()


def _float(value):
    return float(np.asarray(value).reshape(-1)[0])


def hand_castor_wrench(mount, swivel, normal, rolling, gravity):
    """Force and moment (about D) the castor passes to the vehicle, and the weight's moment about D.

    ``normal`` is the ground's normal force on the wheel, ``rolling`` the rolling-resistance
    coefficient with its sign, ``gravity`` per unit mass in the vehicle frame.
    """
    design = [_float(getattr(mount.castor, n)) for n in NAMES]
    g = point_geometry(*design, swivel)
    massless = point_loads(*design, swivel, normal, rolling)
    mass = mount.castor.mass
    fork, wheel = _float(mass.fork_mass), _float(mass.wheel_mass)
    fork_com = -_float(mass.fork_com_behind) * g["f1"] - _float(mass.fork_com_below) * g["w"]
    com = (fork * fork_com + wheel * g["r_a"]) / (fork + wheel) if fork + wheel else np.zeros(3)
    weight = (fork + wheel) * np.asarray(gravity, dtype=float)
    weight_moment = np.cross(com, weight)
    # the extra lateral force along t at C that cancels the weight's moment about w
    extra = -(weight_moment @ g["w"]) / (np.cross(g["r_c"], g["t"]) @ g["w"])
    force = massless["force_on_vehicle"] + extra * g["t"]
    moment = massless["moment_on_vehicle"] + np.cross(g["r_c"], extra * g["t"])
    return force, moment, weight_moment, g["w"]


def _speed_rate(maneuver):
    v = (1.0 if maneuver.direction == "forward" else -1.0) * float(maneuver.speed)
    return v, v / float(maneuver.turn_radius)


def _castor_wrenches(chair, maneuver, state):
    """Each castor's hand-assembled wrench at the balance's swivel and normal force."""
    gravity = [float(c) for c in gravity_vector(maneuver.grade, maneuver.cross_slope)]
    v, omega = _speed_rate(maneuver)
    out = []
    for k, mount in enumerate(chair.castors):
        swivel = _float(state.swivels[k])
        g = point_geometry(*[_float(getattr(mount.castor, n)) for n in NAMES], swivel)
        cx, cy = float(mount.x) + g["r_c"][0], float(mount.y) + g["r_c"][1]
        rolling = float(mount.rolling_resistance) * np.sign((v - omega * cy) * g["l"][0] + omega * cx * g["l"][1])
        out.append(hand_castor_wrench(mount, swivel, _float(state.normal[2 + k]), rolling, gravity))
    return out


@pytest.mark.parametrize("name", list(CHAIRS))
@pytest.mark.parametrize("maneuver", MANEUVERS, ids=lambda m: m.label)
def test_the_castor_passes_its_contact_wrench_and_no_moment_about_its_swivel_axis(name, maneuver):
    chair = CHAIRS[name]
    state = solve_steady(chair, maneuver, push_vertical=-20.0)
    result = state.result
    for k, (force, moment, weight_moment, w) in enumerate(_castor_wrenches(chair, maneuver, state)):
        reported_force = np.array([_float(c[k]) for c in result.castor_force])
        reported_moment = np.array([_float(c[k]) for c in result.castor_moment])
        assert reported_force == pytest.approx(force, rel=1e-10, abs=1e-10)
        assert reported_moment == pytest.approx(moment, rel=1e-10, abs=1e-10)
        # its yaw moment about the origin O, as the steady state reports it (castors off the centerline)
        mount = chair.castors[k]
        height = -point_geometry(*[_float(getattr(mount.castor, n)) for n in NAMES], _float(state.swivels[k]))["r_c"][2]
        yaw = (np.cross(np.array([float(mount.x), float(mount.y), height]), force) + moment)[2]
        assert _float(result.castor_yaw[k]) == pytest.approx(yaw, rel=1e-10, abs=1e-10)
        # the frictionless bearing: the moment about w of everything on the castor but the mount is zero
        assert (reported_moment + weight_moment) @ w == pytest.approx(0.0, abs=1e-10)
        # and the weight's moment is not negligible here: without it the bearing would carry it
        assert abs(weight_moment @ w) > 1e-3


def _residual(chair, maneuver, state, wrenches, handle, push_vertical):
    """The six equations of the whole vehicle (forces N, moments about O N m) summed by hand."""
    v, omega = _speed_rate(maneuver)
    m, (xc, yc, zc) = float(chair.mass), (float(c) for c in chair.center_of_mass)
    half = float(chair.rear_axle.track_width) / 2
    f, radius = float(chair.rear_axle.rolling_resistance), float(chair.rear_axle.wheel_radius)
    h = np.array([float(handle.x), float(handle.y), float(handle.z)])
    total = np.zeros(6)

    def add(force, point, moment=None):
        total[:3] += force
        total[3:] += np.cross(point, force) + (0.0 if moment is None else moment)

    add(np.array([_float(state.result.push), 0.0, push_vertical]), h)
    total[5] += _float(state.result.free_moment)
    total[1] += _float(state.result.rear_lateral)
    for k, y in enumerate((half, -half)):
        normal, sign = _float(state.normal[k]), np.sign(v - omega * y)
        add(np.array([-f * normal * sign, 0.0, normal]), np.array([0.0, y, 0.0]),
            np.array([0.0, -f * normal * radius * sign, 0.0]))
    for mount, (force, moment, _wm, _w), swivel in zip(chair.castors, wrenches, state.swivels):
        height = -point_geometry(*[_float(getattr(mount.castor, n)) for n in NAMES], _float(swivel))["r_c"][2]
        add(force, np.array([float(mount.x), float(mount.y), height]), moment)
    gravity = np.array([float(c) for c in gravity_vector(maneuver.grade, maneuver.cross_slope)])
    add(m * (gravity - np.array([-omega ** 2 * xc, v * omega - omega ** 2 * yc, 0.0])), np.array([xc, yc, zc]))
    return total


@pytest.mark.parametrize("name", list(CHAIRS))
@pytest.mark.parametrize("maneuver", MANEUVERS, ids=lambda m: m.label)
def test_the_six_equations_hold_with_the_castor_weight_by_hand(name, maneuver):
    chair = CHAIRS[name]
    handle = chair.handle("side-bar")
    state = solve_steady(chair, maneuver, push_vertical=-20.0)
    total = _residual(chair, maneuver, state, _castor_wrenches(chair, maneuver, state), handle, -20.0)
    assert np.all(np.abs(total) < 1e-9), total
    # the massless castor's wrench would not balance it: the weight's share is measurable
    massless = [hand_castor_wrench(dataclasses.replace(mount, castor=mount.castor.replace(mass=CastorMass())),
                                   _float(state.swivels[k]), _float(state.normal[2 + k]),
                                   float(mount.rolling_resistance), (0.0, 0.0, 0.0))
                for k, mount in enumerate(chair.castors)]
    assert np.max(np.abs(_residual(chair, maneuver, state, massless, handle, -20.0))) > 1e-3


def test_a_massless_castor_passes_exactly_its_loads():
    chair = POC.with_castor(0, cant=0.1, rake=0.04)
    maneuver = Maneuver(grade=0.05, turn_radius=4.0)
    state = solve_steady(chair, maneuver)
    steady = steady_state(chair, maneuver)
    loads = steady.castor_loads[0]
    assert np.array([_float(c) for c in state.result.castor_force]) == pytest.approx(
        np.asarray(loads.force_on_vehicle), rel=1e-10, abs=1e-12)
    assert np.array([_float(c) for c in state.result.castor_moment]) == pytest.approx(
        np.asarray(loads.moment_on_vehicle), rel=1e-10, abs=1e-12)


def _mirrored(vehicle):
    mounts = tuple(dataclasses.replace(m, y=-m.y, castor=m.castor.replace(
        cant=-m.castor.cant, bank=-m.castor.bank, lateral_trail=-m.castor.lateral_trail)) for m in vehicle.castors)
    x, y, z = vehicle.center_of_mass
    return dataclasses.replace(vehicle, castors=mounts, center_of_mass=(x, -y, z),
                               handles=tuple(dataclasses.replace(h, y=-h.y) for h in vehicle.handles))


@pytest.mark.parametrize("maneuver", [Maneuver(grade=0.05, cross_slope=0.04), Maneuver(turn_radius=3.0)],
                         ids=lambda m: m.label)
def test_a_chair_with_massive_castors_mirrors(maneuver):
    chair = CHAIRS["three wheels"]
    mirrored = dataclasses.replace(maneuver, turn_radius=-maneuver.turn_radius, cross_slope=-maneuver.cross_slope)
    a = solve_steady(chair, maneuver).result
    b = solve_steady(_mirrored(chair), mirrored).result
    flip = np.array([1.0, -1.0, 1.0])        # a polar vector's y flips, an axial vector's x and z do
    force_a, force_b = (np.array([_float(c) for c in r.castor_force]) for r in (a, b))
    moment_a, moment_b = (np.array([_float(c) for c in r.castor_moment]) for r in (a, b))
    assert force_b == pytest.approx(flip * force_a, rel=1e-10, abs=1e-10)
    assert moment_b == pytest.approx(-flip * moment_a, rel=1e-10, abs=1e-10)
    assert _float(b.free_moment) == pytest.approx(-_float(a.free_moment), rel=1e-10, abs=1e-12)
    assert _float(b.push) == pytest.approx(_float(a.push), rel=1e-12)


# ---------------------------------------------------------------------- a push across the heading
@pytest.mark.parametrize("direction", [np.pi / 2, -np.pi / 2, 3 * np.pi / 2, np.array([0.0, 0.2, np.pi / 2])])
def test_a_push_perpendicular_to_the_heading_is_refused(direction):
    for function in (steady_state, solve_steady):
        with pytest.raises(ParameterError, match=r"push_direction = .*: a push across the chair cannot hold its "
                                                 r"speed"):
            function(POC, handle="side-bar", push_direction=direction)


@pytest.mark.parametrize("offset", [1e-3, -1e-3, 1e-6])
def test_a_push_just_short_of_perpendicular_still_balances(offset):
    """Close to the perpendicular the push grows as 1/cos(a); its component along the chair is the one
    that holds the speed, and all six equations still hold by hand."""
    chair = CHAIRS["three wheels"]
    handle = Handle("low", 0.05, -0.35, 0.9)
    direction = np.pi / 2 - offset
    state = solve_steady(chair, Maneuver(), handle=handle, push_direction=direction)
    push = _float(state.result.push)
    assert abs(push) > 10.0 / abs(offset) * 1e-2
    total = _residual_angled(chair, state, handle, direction)
    scale = abs(push)
    assert np.all(np.abs(total) < 1e-9 * max(scale, 1.0)), total


def _residual_angled(chair, state, handle, direction):
    maneuver = Maneuver()
    wrenches = _castor_wrenches(chair, maneuver, state)
    total = _residual(chair, maneuver, state, wrenches, handle, 0.0)
    # _residual pushes along b1 with the whole push: replace that by the angled one
    push = _float(state.result.push)
    h = np.array([float(handle.x), float(handle.y), float(handle.z)])
    along, angled = np.array([push, 0.0, 0.0]), push * np.array([np.cos(direction), np.sin(direction), 0.0])
    total[:3] += angled - along
    total[3:] += np.cross(h, angled - along)
    return total


@pytest.mark.xfail(strict=True, reason="SteadyState.castor_loads are the massless loads() at the ground's normal "
                                       "force: a castor's weight (its lateral force about a tilted axis) is left out "
                                       "of them, though the balance and castor_yaw_moment include it (steady.py)")
def test_the_reported_castor_loads_of_a_castor_with_mass_are_those_of_the_balance():
    chair = CHAIRS["three wheels"]
    maneuver = Maneuver(grade=0.05)
    reported = steady_state(chair, maneuver).castor_loads[0]
    balance = solve_steady(chair, maneuver).result
    assert np.asarray(reported.force_on_vehicle) == pytest.approx(
        np.array([_float(c[0]) for c in balance.castor_force]), rel=1e-9)
