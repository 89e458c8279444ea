"""The castor as a body in the steady balance: its weight and inertia, checked by hand.

A castor with mass is a body of its own on its swivel joint (spec section 10): its weight hangs on
the fork, and in a turn its mass is carried round the curve (centripetal inertia at its own center
of mass), so about a tilted swivel axis both have a moment that the ground's lateral force balances
too (frictionless swivel bearing). What the castor passes to the vehicle at D is the ground's wrench
plus its weight and d'Alembert inertia; the vehicle's mass, center of mass and yaw inertia are the
whole chair's, so the chassis is the rest. Checked here from sides that share no code with the balance:

- the castor assembled by hand (``tests/reference.py``'s ten equations at the ground's normal force
  on the castor turned with the chassis' pitch, the fork's and wheel's centers of mass placed by hand
  in the fork frame, their weight, centripetal inertia and gyroscopic moment written out): the force
  and moment at D the balance reports are those, and the bearing passes no moment about the swivel
  axis;
- the six equations of the whole vehicle summed by hand with those castor wrenches and the chassis
  (the vehicle less its castors at swivel 0), on slopes and in turns, three and four wheels;
- a steady turn in which the castor's centripetal inertia is measurable: leaving it out unbalances
  the equations (the term MuJoCo's model of the chair needs);
- mirror symmetry; the massless limit; a push perpendicular to the heading (refused) next to one
  just short of it (the hand balance still holds).
"""

import dataclasses

import numpy as np
import pytest
from reference import point_geometry, point_loads, tilt, turned_point

from castorlab.castor.design import PRESET_MASSES
from castorlab.castor.mass import CastorMass
from castorlab.errors import ParameterError
from castorlab.vehicle.maneuver import Maneuver, gravity_vector
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.steady import solve_steady, steady_state

POC = Vehicle.preset("proof-of-concept-3-wheel")
FOUR = Vehicle.preset("conventional-4-wheel")
NAMES = ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
#: a heavy castor with its fork's center of mass well off the swivel axis, so that its weight matters
HEAVY = CastorMass(
    fork_mass=0.6, fork_com_behind=0.03, fork_com_below=0.09, fork_inertia=3e-4, wheel_mass=1.2, wheel_inertia=4e-3
)

MANEUVERS = [
    Maneuver(),
    Maneuver(grade=0.06, cross_slope=-0.05),
    Maneuver(grade=-0.05, cross_slope=0.07),
    Maneuver(turn_radius=2.5, speed=1.1),
    Maneuver(turn_radius=-3.0, direction="backward", cross_slope=0.04),
]


def _chairs():
    three = POC.with_castor(0, cant=0.12, rake=0.05, bank=0.03, mass=HEAVY)
    four = FOUR.with_castor(0, cant=0.1, rake=-0.04, bank=0.02, mass=HEAVY).with_castor(
        1, cant=-0.06, rake=0.03, mass=CastorMass(**PRESET_MASSES["reference-treadmill"][0])
    )
    return {"three wheels": three, "four wheels": four.replace(center_of_mass=(0.2, 0.03, 0.45))}


CHAIRS = _chairs()


def _float(value):
    return float(np.asarray(value).reshape(-1)[0])


def _design(mount):
    return [_float(getattr(mount.castor, n)) for n in NAMES]


def _speed_rate(maneuver):
    v = (1.0 if maneuver.direction == "forward" else -1.0) * float(maneuver.speed)
    return v, v / float(maneuver.turn_radius)


def _parts(mount, g):
    """The castor's two parts: (mass, point from D, inertia dyadic about the part's center), by hand."""
    mass = mount.castor.mass
    fork = -_float(mass.fork_com_behind) * g["f1"] - _float(mass.fork_com_below) * g["w"]
    i_p = _float(mass.wheel_inertia)
    wheel = i_p / 2 * np.eye(3) + (i_p - i_p / 2) * np.outer(g["s"], g["s"])
    rotor = _float(mass.fork_inertia) * np.outer(g["w"], g["w"])
    return [(_float(mass.fork_mass), fork, rotor), (_float(mass.wheel_mass), g["r_a"], wheel)]


def _attitude(chair, state):
    """The chassis' pitch and roll from the castors' rises, by hand: the stiffness-weighted plane."""
    half = float(chair.rear_axle.track_width) / 2
    rows, rise, weight = (
        [[1.0, 0.0, half], [1.0, 0.0, -half]],
        [0.0, 0.0],
        [float(chair.rear_axle.vertical_stiffness)] * 2,
    )
    for k, mount in enumerate(chair.castors):
        at = point_geometry(*_design(mount), _float(state.swivels[k]))["r_c"]
        rows.append([1.0, float(mount.x) + at[0], float(mount.y) + at[1]])
        rise.append(-at[2] + point_geometry(*_design(mount), 0.0)["r_c"][2])
        weight.append(float(mount.vertical_stiffness))
    root = np.sqrt(np.array(weight))
    fit = np.linalg.lstsq(np.array(rows) * root[:, None], -np.array(rise) * root, rcond=None)[0]
    return fit[1], -fit[2]


def hand_castor_wrench(chair, mount, swivel, normal, rolling, gravity, maneuver, pitch, roll, inertia=True):
    """Force and moment (about D) the castor passes to the vehicle, D, and the bearing's moment about w."""
    design = _design(mount)
    turn = tilt(pitch, roll)
    g = point_geometry(*design, swivel, turn)
    radius = float(chair.rear_axle.wheel_radius)
    d = turned_point([float(mount.x), float(mount.y), -point_geometry(*design, 0.0)["r_c"][2]], pitch, radius, roll)
    d[2] = -g["r_c"][2]  # the contact on the ground
    ground = point_loads(*design, swivel, normal, rolling, turn)
    v, r = _speed_rate(maneuver)
    force, moment = np.zeros(3), np.zeros(3)
    for m, point, dyadic in _parts(mount, g):
        p = d + point
        accel = np.array([-r * r * p[0], v * r - r * r * p[1], 0.0]) if inertia else np.zeros(3)
        f = m * (np.asarray(gravity, dtype=float) - accel)
        force, moment = force + f, moment + np.cross(point, f)
        if inertia:  # Omega = r b3, steady: -Omega x J Omega
            omega = np.array([0.0, 0.0, r])
            moment -= np.cross(omega, dyadic @ omega)
    # the extra lateral force along t at C that cancels the body's moment about w
    extra = -(moment @ g["w"]) / (np.cross(g["r_c"], g["t"]) @ g["w"])
    total_force = ground["force_on_vehicle"] + extra * g["t"] + force
    total_moment = ground["moment_on_vehicle"] + np.cross(g["r_c"], extra * g["t"]) + moment
    return total_force, total_moment, d, g["w"]


def _castor_wrenches(chair, maneuver, state, inertia=True):
    """Each castor's hand-assembled wrench at the balance's swivel and normal force."""
    gravity = [float(c) for c in gravity_vector(maneuver.grade, maneuver.cross_slope)]
    v, omega = _speed_rate(maneuver)
    pitch, roll = _attitude(chair, state)
    out = []
    for k, mount in enumerate(chair.castors):
        swivel = _float(state.swivels[k])
        g = point_geometry(*_design(mount), swivel, tilt(pitch, roll))
        cx, cy = float(mount.x) + g["r_c"][0], float(mount.y) + g["r_c"][1]
        rolling = float(mount.rolling_resistance) * np.sign((v - omega * cy) * g["l"][0] + omega * cx * g["l"][1])
        out.append(
            hand_castor_wrench(
                chair, mount, swivel, _float(state.normal[2 + k]), rolling, gravity, maneuver, pitch, roll, inertia
            )
        )
    return out


def _chassis(chair):
    """The vehicle less its castors (at swivel 0, level): mass, center of mass, yaw inertia, by hand."""
    m, com, inertia = float(chair.mass), np.array([float(c) for c in chair.center_of_mass]), float(chair.yaw_inertia)
    bodies = []
    for mount in chair.castors:
        g = point_geometry(*_design(mount), 0.0)
        d = np.array([float(mount.x), float(mount.y), -g["r_c"][2]])
        for mass, point, dyadic in _parts(mount, g):
            bodies.append((mass, d + point, dyadic[2, 2]))
    rest = m - sum(b[0] for b in bodies)
    point = (m * com - sum(b[0] * b[1] for b in bodies)) / rest
    spread = sum(b[0] * np.sum((b[1][:2] - com[:2]) ** 2) + b[2] for b in bodies)
    own = inertia - spread - rest * np.sum((point[:2] - com[:2]) ** 2)
    return rest, point, own


def _residual(chair, maneuver, state, wrenches, handle, push_vertical, direction=0.0):
    """The six equations of the whole vehicle (forces N, moments about O N m) summed by hand."""
    v, omega = _speed_rate(maneuver)
    pitch, roll = _attitude(chair, state)
    radius = float(chair.rear_axle.wheel_radius)
    half = float(chair.rear_axle.track_width) / 2
    f = float(chair.rear_axle.rolling_resistance)
    total = np.zeros(6)

    def add(force, point, moment=None):
        total[:3] += force
        total[3:] += np.cross(point, force) + (0.0 if moment is None else moment)

    push = _float(state.balance.push)
    h = turned_point([float(handle.x), float(handle.y), float(handle.z)], pitch, radius, roll)
    add(np.array([push * np.cos(direction), push * np.sin(direction), push_vertical]), h)
    total[5] += _float(state.balance.free_moment)
    total[1] += _float(state.balance.rear_lateral)
    for k, y in enumerate((half, -half)):
        normal, sign = _float(state.normal[k]), np.sign(v - omega * y)
        add(
            np.array([-f * normal * sign, 0.0, normal]),
            np.array([0.0, y, 0.0]),
            np.array([0.0, -f * normal * radius * sign, 0.0]),
        )
    for force, moment, d, _w in wrenches:
        add(force, d, moment)
    mass, com, _own = _chassis(chair)
    g = turned_point(com, pitch, radius, roll)
    gravity = np.array([float(c) for c in gravity_vector(maneuver.grade, maneuver.cross_slope)])
    add(mass * (gravity - np.array([-(omega**2) * g[0], v * omega - omega**2 * g[1], 0.0])), g)
    return total


@pytest.mark.parametrize("name", list(CHAIRS))
@pytest.mark.parametrize("maneuver", MANEUVERS, ids=lambda m: m.label)
def test_the_castor_passes_its_ground_wrench_weight_and_inertia(name, maneuver):
    chair = CHAIRS[name]
    state = solve_steady(chair, maneuver, push_vertical=-20.0)
    result = state.balance
    for k, (force, moment, d, w) in enumerate(_castor_wrenches(chair, maneuver, state)):
        reported_force = np.array([_float(c) for c in result.castor_force[k]])
        reported_moment = np.array([_float(c) for c in result.castor_moment[k]])
        assert reported_force == pytest.approx(force, rel=1e-10, abs=1e-10)
        assert reported_moment == pytest.approx(moment, rel=1e-10, abs=1e-10)
        # its yaw moment about the origin O, as the steady state reports it
        assert _float(result.castor_yaw[k]) == pytest.approx((np.cross(d, force) + moment)[2], rel=1e-10, abs=1e-10)
        # the frictionless bearing passes no moment about w
        assert reported_moment @ w == pytest.approx(0.0, abs=1e-10)


@pytest.mark.parametrize("name", list(CHAIRS))
@pytest.mark.parametrize("maneuver", MANEUVERS, ids=lambda m: m.label)
def test_the_six_equations_hold_with_the_castor_bodies_by_hand(name, maneuver):
    chair = CHAIRS[name]
    handle = chair.handle("side-bar")
    state = solve_steady(chair, maneuver, push_vertical=-20.0)
    total = _residual(chair, maneuver, state, _castor_wrenches(chair, maneuver, state), handle, -20.0)
    assert np.all(np.abs(total) < 1e-9), total
    # the massless castors' wrenches would not balance it: the castors' mass is measurable
    massless = dataclasses.replace(
        chair, castors=tuple(dataclasses.replace(m, castor=m.castor.replace(mass=CastorMass())) for m in chair.castors)
    )
    wrong = _castor_wrenches(massless, maneuver, state)
    assert np.max(np.abs(_residual(massless, maneuver, state, wrong, handle, -20.0))) > 1e-3


@pytest.mark.parametrize("name", list(CHAIRS))
def test_a_castor_carried_round_a_turn_needs_its_centripetal_inertia(name):
    """In a 2 m turn at walking speed the castors' centripetal inertia moves the lateral forces they need:
    leaving it out of the hand assembly leaves the equations unbalanced by far more than rounding."""
    chair = CHAIRS[name]
    maneuver = Maneuver(turn_radius=2.0, speed=0.83)
    handle = chair.handle("side-bar")
    state = solve_steady(chair, maneuver)
    full = _residual(chair, maneuver, state, _castor_wrenches(chair, maneuver, state), handle, 0.0)
    without = _residual(chair, maneuver, state, _castor_wrenches(chair, maneuver, state, inertia=False), handle, 0.0)
    assert np.max(np.abs(full)) < 1e-9
    assert np.max(np.abs(without)) > 1e-2


def test_the_reported_castor_loads_are_those_of_the_balance():
    """SteadyState.castor_loads: what the castor puts on the vehicle, its weight included."""
    chair = CHAIRS["three wheels"]
    maneuver = Maneuver(grade=0.05)
    reported = steady_state(chair, maneuver).castor_loads[0]
    balance = solve_steady(chair, maneuver).balance
    assert np.asarray(reported.force_on_vehicle) == pytest.approx(
        np.array([_float(c) for c in balance.castor_force[0]]), rel=1e-12
    )
    assert np.asarray(reported.moment_on_vehicle) == pytest.approx(
        np.array([_float(c) for c in balance.castor_moment[0]]), rel=1e-12
    )
    # the weight is in it: the vertical force on the vehicle is the mount's load, the ground's less the weight
    weight = float(chair.castors[0].castor.mass.total_mass) * 9.81
    assert float(reported.force_on_vehicle[2]) == pytest.approx(float(reported.normal_force) - weight, rel=1e-3)


def test_a_massless_castor_passes_exactly_its_loads():
    chair = POC.with_castor(0, cant=0.1, rake=0.04)
    maneuver = Maneuver(grade=0.05, turn_radius=4.0)
    state = solve_steady(chair, maneuver)
    loads = steady_state(chair, maneuver).castor_loads[0]
    mount = chair.castors[0]
    pitch, roll = _attitude(chair, state)
    v, omega = _speed_rate(maneuver)
    g = point_geometry(*_design(mount), _float(state.swivels[0]), tilt(pitch, roll))
    cx, cy = float(mount.x) + g["r_c"][0], float(mount.y) + g["r_c"][1]
    rolling = float(mount.rolling_resistance) * np.sign((v - omega * cy) * g["l"][0] + omega * cx * g["l"][1])
    ref = point_loads(*_design(mount), _float(state.swivels[0]), _float(state.normal[2]), rolling, tilt(pitch, roll))
    for name in ("force_on_vehicle", "moment_on_vehicle", "contact_force"):
        assert np.asarray(getattr(loads, name)) == pytest.approx(ref[name], rel=1e-10, abs=1e-12), name
    for name in ("lateral_force", "swivel_bending_moment", "wheel_bearing_axial_load", "wheel_bearing_radial_load"):
        assert float(getattr(loads, name)) == pytest.approx(float(ref[name]), rel=1e-10, abs=1e-12), name


def _mirrored(vehicle):
    mounts = tuple(
        dataclasses.replace(
            m,
            y=-m.y,
            castor=m.castor.replace(cant=-m.castor.cant, bank=-m.castor.bank, lateral_trail=-m.castor.lateral_trail),
        )
        for m in vehicle.castors
    )
    x, y, z = vehicle.center_of_mass
    return dataclasses.replace(
        vehicle,
        castors=mounts,
        center_of_mass=(x, -y, z),
        handles=tuple(dataclasses.replace(h, y=-h.y) for h in vehicle.handles),
    )


@pytest.mark.parametrize(
    "maneuver", [Maneuver(grade=0.05, cross_slope=0.04), Maneuver(turn_radius=3.0)], ids=lambda m: m.label
)
def test_a_chair_with_massive_castors_mirrors(maneuver):
    chair = CHAIRS["three wheels"]
    mirrored = dataclasses.replace(maneuver, turn_radius=-maneuver.turn_radius, cross_slope=-maneuver.cross_slope)
    a = solve_steady(chair, maneuver).balance
    b = solve_steady(_mirrored(chair), mirrored).balance
    flip = np.array([1.0, -1.0, 1.0])  # a polar vector's y flips, an axial vector's x and z do
    force_a, force_b = (np.array([_float(c) for c in r.castor_force[0]]) for r in (a, b))
    moment_a, moment_b = (np.array([_float(c) for c in r.castor_moment[0]]) for r in (a, b))
    assert force_b == pytest.approx(flip * force_a, rel=1e-10, abs=1e-10)
    assert moment_b == pytest.approx(-flip * moment_a, rel=1e-10, abs=1e-10)
    assert _float(b.free_moment) == pytest.approx(-_float(a.free_moment), rel=1e-10, abs=1e-12)
    assert _float(b.push) == pytest.approx(_float(a.push), rel=1e-12)


# ---------------------------------------------------------------------- a push across the heading
@pytest.mark.parametrize("direction", [np.pi / 2, -np.pi / 2, 3 * np.pi / 2, np.array([0.0, 0.2, np.pi / 2])])
def test_a_push_perpendicular_to_the_heading_is_refused(direction):
    for function in (steady_state, solve_steady):
        with pytest.raises(
            ParameterError,
            match=r"push_direction = .*: a push across the chair cannot hold its "
            r"speed",
        ):
            function(POC, handle="side-bar", push_direction=direction)


@pytest.mark.parametrize("offset", [1e-3, -1e-3, 1e-6])
def test_a_push_just_short_of_perpendicular_still_balances(offset):
    """Close to the perpendicular the push grows as 1/cos(a); its component along the chair is the one
    that holds the speed, and all six equations still hold by hand."""
    chair = CHAIRS["three wheels"]
    handle = Handle("low", 0.05, -0.35, 0.9)
    direction = np.pi / 2 - offset
    maneuver = Maneuver()
    state = solve_steady(chair, maneuver, handle=handle, push_direction=direction)
    push = _float(state.balance.push)
    assert abs(push) > 10.0 / abs(offset) * 1e-2
    total = _residual(chair, maneuver, state, _castor_wrenches(chair, maneuver, state), handle, 0.0, direction)
    assert np.all(np.abs(total) < 1e-9 * max(abs(push), 1.0)), total
