"""Steady straight motion, turns and slopes of a whole vehicle."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from reference import point_geometry, tilt, turned_point

from castorlab.errors import ParameterError, UndefinedStateError
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.steady import steady_state

POC = Vehicle.preset("proof-of-concept-3-wheel")


def mirrored(vehicle: Vehicle) -> Vehicle:
    mounts = tuple(
        replace(
            m,
            y=-m.y,
            castor=m.castor.replace(cant=-m.castor.cant, bank=-m.castor.bank, lateral_trail=-m.castor.lateral_trail),
        )
        for m in vehicle.castors
    )
    x, y, z = vehicle.center_of_mass
    return replace(
        vehicle,
        castors=mounts,
        center_of_mass=(x, -y, z),
        handles=tuple(Handle(h.name, h.x, -h.y, h.z) for h in vehicle.handles),
    )


def test_published_pull_force_and_castor_load_calibration():
    """The preset is calibrated to these two published numbers: the castor load at rest (a kitchen
    scale) and the pull of the control condition (vertical axis, pulled at the rear handles)."""
    rest = steady_state(POC.with_castor(0, cant=0.0), Maneuver(speed=0.0), handle="rear-center")
    assert f"{float(rest.normal_force[2]):.1f}" == "48.9"
    assert float(rest.push_force) == 0.0
    control = steady_state(POC.with_castor(0, cant=0.0), handle="rear-center")
    assert f"{float(control.push_force):.2f}" == "4.55"
    # pulled 0.95 m up, the chair pitches forward: the castor carries 18 % more than at rest
    assert 57.0 < float(control.normal_force[2]) < 58.5


def test_published_cant_makes_side_push_nearly_free():
    """Published: cant 0.1 rad with the side bar ran straight, pulled with 4.56 N. Here the free moment
    at cant 0.1 is a ninth of the vertical axis' (the designed cant is 0.090 with the push loading the
    castor), and the pull is the published 4.56 N, a prediction (the calibration used the control)."""
    vertical = steady_state(POC.with_castor(0, cant=0.0), handle="side-bar")
    canted = steady_state(POC, handle="side-bar")
    assert abs(float(canted.free_moment)) < 0.15 * abs(float(vertical.free_moment))
    assert f"{float(canted.push_force):.2f}" == "4.56"
    # a caregiver on the right: the push turns the chair left, the needed free moment is clockwise
    assert vertical.free_moment < 0


def test_symmetric_vehicle_pushed_at_center_needs_no_free_moment():
    state = steady_state(Vehicle.preset("conventional-4-wheel"), handle="rear-center")
    assert float(state.free_moment) == pytest.approx(0.0, abs=1e-12)
    assert float(state.rear_lateral_force) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
@pytest.mark.parametrize("handle", ["rear-left", "side-bar"])
def test_power_balance_in_straight_motion(name, handle):
    vehicle = Vehicle.preset(name).with_castor(0, cant=0.08, bank=0.05)
    state = steady_state(vehicle, Maneuver(speed=1.2), handle=handle)
    assert float(state.push_power) == pytest.approx(float(state.rolling_loss), rel=1e-12)


@given(
    radius=st.one_of(st.just(np.inf), st.floats(1.5, 30.0), st.floats(-30.0, -1.5)),
    speed=st.floats(0.1, 1.5),
    backward=st.booleans(),
    four=st.booleans(),
    handle=st.sampled_from(["rear-left", "rear-right", "side-bar"]),
    cant=st.floats(-0.2, 0.2),
)
def test_power_balance_in_turns(radius, speed, backward, four, handle, cant):
    """On level ground the push and the free moment supply what rolling resistance takes: every wheel
    f N times its rolling speed, the speeds assembled here by hand from the contact points."""
    vehicle = POC.with_castor(0, cant=cant)
    if four:  # both castors canted (one alone twists the chair onto three wheels at large cants)
        vehicle = Vehicle.preset("conventional-4-wheel").with_castor(0, cant=cant).with_castor(1, cant=0.7 * cant)
    maneuver = Maneuver(turn_radius=radius, speed=speed, direction="backward" if backward else "forward")
    state = steady_state(vehicle, maneuver, handle=handle)
    v = speed * (-1.0 if backward else 1.0)
    r = v / radius
    half = vehicle.rear_axle.track_width / 2
    loss = sum(
        vehicle.rear_axle.rolling_resistance * state.normal_force[i] * abs(v - r * y)
        for i, y in enumerate((half, -half))
    )
    pitch, roll, radius = float(state.pitch), float(state.roll), float(vehicle.rear_axle.wheel_radius)
    for k, mount in enumerate(vehicle.castors):
        # the contact point of the castor turned with the chassis (its rise pitches it, spec section 10)
        design = [
            float(getattr(mount.castor, n))
            for n in ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
        ]
        d = turned_point([mount.x, mount.y, -point_geometry(*design, 0.0)["r_c"][2]], pitch, radius, roll)
        c = d + point_geometry(*design, float(state.swivel[k]), tilt(pitch, roll))["r_c"]
        loss += mount.rolling_resistance * state.normal_force[2 + k] * np.hypot(v - r * c[1], r * c[0])
    assert float(state.rolling_loss) == pytest.approx(float(loss), rel=1e-10)
    supplied = float(state.push_power) + float(state.free_moment) * r
    assert supplied == pytest.approx(float(loss), rel=1e-9, abs=1e-12)


@given(
    radius=st.one_of(st.just(np.inf), st.floats(1.5, 30.0), st.floats(-30.0, -1.5)),
    grade=st.floats(-0.04, 0.04),
    cross=st.floats(-0.06, 0.06),
    backward=st.booleans(),
)
def test_mirror_symmetry(radius, grade, cross, backward):
    direction = "backward" if backward else "forward"
    a = steady_state(POC, Maneuver(turn_radius=radius, grade=grade, cross_slope=cross, direction=direction))
    b = steady_state(mirrored(POC), Maneuver(turn_radius=-radius, grade=grade, cross_slope=-cross, direction=direction))
    assert float(b.push_force) == pytest.approx(float(a.push_force), rel=1e-9, abs=1e-9)
    assert float(b.free_moment) == pytest.approx(-float(a.free_moment), rel=1e-9, abs=1e-9)
    assert float(b.rear_lateral_force) == pytest.approx(-float(a.rear_lateral_force), rel=1e-9, abs=1e-9)


def test_three_and_four_wheel_models_agree_for_a_split_castor():
    """Two identical castors at one point carry half the load each: loads are linear in F_n."""
    mount = POC.castors[0]
    split = replace(POC, castors=(mount, replace(mount, name="twin")))
    for maneuver in (Maneuver(), Maneuver(turn_radius=3.0), Maneuver(grade=0.04, cross_slope=-0.03)):
        a, b = steady_state(POC, maneuver), steady_state(split, maneuver)
        assert float(b.normal_force[2]) == pytest.approx(float(a.normal_force[2]) / 2)
        for name in ("push_force", "free_moment", "rear_lateral_force"):
            assert float(getattr(b, name)) == pytest.approx(float(getattr(a, name)), rel=1e-10, abs=1e-12), name


def test_zero_moment_cant_does_not_depend_on_mass_at_fixed_distribution():
    masses = np.array([40.0, 54.0, 120.0, 200.0])
    design = zero_moment_cant(replace(POC, mass=masses, yaw_inertia=4.0))
    assert np.all(design.found)
    assert np.ptp(design.cant) < 1e-12
    # the push force and the moments all scale with the mass
    assert design.push_force / masses == pytest.approx(np.full(4, design.push_force[0] / masses[0]))


def test_uphill_and_downhill_break_the_balance():
    design = zero_moment_cant(POC)
    chair = POC.with_castor(0, cant=float(design.cant))
    level = steady_state(chair)
    up, down = steady_state(chair, Maneuver(grade=0.05)), steady_state(chair, Maneuver(grade=-0.05))
    assert abs(float(level.free_moment)) < 1e-12
    assert float(up.push_force) > float(level.push_force) > float(down.push_force)
    assert float(up.free_moment) < -1.0 and float(down.free_moment) > 1.0


def test_cross_slope_adds_a_sideways_gravity_component():
    chair = POC.with_castor(0, cant=float(zero_moment_cant(POC).cant))
    right_low = steady_state(chair, Maneuver(cross_slope=0.05))  # left side higher
    assert float(right_low.rear_lateral_force) > 20.0  # the axle holds the chair from sliding right
    assert abs(float(right_low.free_moment)) > 0.1


def test_turn_swivels_and_centripetal_force():
    left = steady_state(POC, Maneuver(turn_radius=2.0, speed=1.5))
    assert float(left.swivel[0]) > 0.1
    slow = steady_state(POC, Maneuver(turn_radius=2.0, speed=0.1))
    # centripetal force points to the center (left): the rear axle pushes left
    assert float(left.rear_lateral_force) > float(slow.rear_lateral_force)


def test_errors():
    with pytest.raises(UndefinedStateError, match="lifts off"):
        steady_state(replace(POC, center_of_mass=(0.6, 0.0, 0.4)))
    # a rear-heavy chair (center of mass 3.4 cm ahead of the axle, 45 cm up) held back downhill at the
    # 1 m high side bar tips back (uphill the push loads the castor)
    message = r"wheel castor front lifts off in straight, forward, grade -4.58 deg: its normal force would be -\d"
    with pytest.raises(UndefinedStateError, match=message):
        steady_state(POC, Maneuver(grade=-0.08))
    with pytest.raises(ParameterError, match="unknown handle"):
        steady_state(POC, handle="front")
