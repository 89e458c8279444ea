"""No-slip swivel kinematics (spec section 5), against closed forms and an independent track.

- Rigid-body motion: a vehicle turning about ``O = (center_x, R)`` moves each point with
  velocity ``omega b3 x (p - O)``; with the center on the rear axle line (the default) the
  rear-axle midpoint moves straight ahead at unit speed.
- Vertical swivel axis, the classic castor: C lies one trail ``L`` behind D, the lateral
  direction is ``t = -f2`` and the fork turns at ``omega + d(swivel)/dt`` in the ground, so the
  no-slip condition ``v_C . t = 0`` gives
  ``d(swivel)/dt = (v_D . f2) / L - omega``; straight ahead, ``-(V / L) sin(swivel)``.
- Vertical axis in a steady turn: the wheel plane must be perpendicular to ``O -> C``, so with
  ``rho = D - O``: ``rho . f1 = L``, i.e. ``cos(swivel - phi) = L / |rho|`` with
  ``phi = atan2(rho)``; the trailing root is ``phi + sign(R) dir acos(L / |rho|)``.
- Tilted axis: the contact point is the lowest point of the rim, so it moves with the fork
  and along the rim, which is along l. With the returned swivel rate, the track of C (the
  vehicle's motion plus ``rate dC/dswivel`` by finite differences of the independent
  formulation) must have no lateral component: the wheel rolls, it does not scrub.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from reference import point_geometry
from strategies import designs

from castorlab import Castor, swivel_rate
from castorlab.castor.swivel import unit_velocity


@given(
    x=st.floats(-1, 1),
    y=st.floats(-1, 1),
    radius=st.floats(0.5, 20) | st.floats(-20, -0.5),
    center_x=st.floats(-0.5, 0.5),
    backward=st.booleans(),
)
def test_unit_velocity_is_a_rigid_rotation_about_the_center(x, y, radius, center_x, backward):
    sign = -1.0 if backward else 1.0
    vx, vy = unit_velocity(x, y, 1.0 / radius, sign, center_x)
    rx, ry = x - center_x, y - radius  # from the center to the point
    assume(np.hypot(rx, ry) > 1e-3)
    assert vx * rx + vy * ry == pytest.approx(0.0, abs=1e-12 * (1 + abs(radius)))
    assert np.hypot(vx, vy) == pytest.approx(np.hypot(rx, ry) / abs(radius), rel=1e-12)
    # counter-clockwise (seen from above) for a left turn driven forward
    assert np.sign(rx * vy - ry * vx) == sign * np.sign(radius)


@pytest.mark.parametrize("curvature", [0.0, 0.5, -2.0])
def test_rear_axle_midpoint_moves_straight_ahead_by_default(curvature):
    """A vehicle on a rear axle turns about a point on the axle line: the origin's velocity is b1."""
    assert unit_velocity(0.0, 0.0, curvature, 1.0) == pytest.approx((1.0, 0.0), abs=1e-15)
    assert unit_velocity(0.0, 0.0, curvature, -1.0) == pytest.approx((-1.0, 0.0), abs=1e-15)


def test_vertical_axis_castor_equation():
    trail = 0.05
    castor = Castor(trail=trail, wheel_radius=0.1, stem_length=0.12)
    swivel = np.linspace(-np.pi, np.pi, 25)[:, None]
    speed = np.array([1.0, -0.5, 3.0])
    rate = swivel_rate(castor, swivel, 0.45, -0.1, speed, 0.0, 0.0)
    assert rate == pytest.approx(-(speed / trail) * np.sin(swivel), abs=1e-12)


@given(
    swivel=st.floats(-3.2, 3.2),
    x=st.floats(-0.5, 1.0),
    y=st.floats(-0.5, 0.5),
    vx=st.floats(-2, 2),
    vy=st.floats(-1, 1),
    yaw_rate=st.floats(-3, 3),
    trail=st.floats(0.01, 0.2),
)
def test_vertical_axis_castor_equation_with_yaw(swivel, x, y, vx, vy, yaw_rate, trail):
    castor = Castor(trail=trail)
    f2 = np.array([-np.sin(swivel), np.cos(swivel)])
    velocity_of_d = np.array([vx - yaw_rate * y, vy + yaw_rate * x])
    expected = velocity_of_d @ f2 / trail - yaw_rate
    assert swivel_rate(castor, swivel, x, y, vx, vy, yaw_rate) == pytest.approx(
        expected, abs=1e-12 * (1 + abs(expected))
    )


@given(
    design=designs,
    swivel=st.floats(-3.1, 3.1),
    x=st.floats(-0.2, 0.8),
    y=st.floats(-0.4, 0.4),
    vx=st.floats(-2, 2),
    vy=st.floats(-0.5, 0.5),
    yaw_rate=st.floats(-2, 2),
)
def test_contact_point_track_has_no_lateral_component(design, swivel, x, y, vx, vy, yaw_rate):
    h = 1e-6
    here = point_geometry(**design, swivel=swivel)
    ahead = point_geometry(**design, swivel=swivel + h)["r_c"]
    behind = point_geometry(**design, swivel=swivel - h)["r_c"]
    dcontact = (ahead - behind) / (2 * h)  # geometric motion of C per unit swivel
    lateral_travel = dcontact @ here["t"]
    assume(abs(lateral_travel) > 2e-3)
    cx, cy = x + here["r_c"][0], y + here["r_c"][1]
    carried = np.array([vx - yaw_rate * cy, vy + yaw_rate * cx, 0.0])  # vehicle point at C
    rate = swivel_rate(Castor(**design), swivel, x, y, vx, vy, yaw_rate)
    track = carried + rate * dcontact
    assert track @ here["t"] == pytest.approx(0.0, abs=1e-7 * (1 + np.linalg.norm(carried)))


def vertical_axis_turn(x, y, radius, direction, center_x, trail):
    rho_x, rho_y = x - center_x, y - radius
    phi = np.arctan2(rho_y, rho_x)
    swivel = phi + np.sign(radius) * direction * np.arccos(trail / np.hypot(rho_x, rho_y))
    return np.angle(np.exp(1j * swivel))


def test_vertical_axis_turns_closed_form_broadcast_over_every_argument():
    """Mount x, mount y, radius, direction and center x each vary along their own axis."""
    castor = Castor(trail=np.array([0.03, 0.06]))  # axis -1
    x = np.array([0.3, 0.6])[:, None]  # axis -2
    y = np.array([-0.2, 0.15])[:, None, None]  # axis -3
    radius = np.array([1.0, -1.5, 4.0])[:, None, None, None]  # axis -4
    direction = np.array([1.0, -1.0])[:, None, None, None, None]  # axis -5
    center_x = np.array([0.0, -0.3])[:, None, None, None, None, None]  # axis -6
    swivel = castor.steady_swivel(x, y, radius, direction, center_x=center_x)
    assert swivel.shape == (2, 2, 3, 2, 2, 2)
    expected = vertical_axis_turn(x, y, radius, direction, center_x, castor.trail)
    assert np.abs(np.angle(np.exp(1j * (swivel - expected)))).max() < 1e-10


def test_turn_about_a_center_off_the_axle_line():
    castor = Castor(trail=0.05)
    for center_x in (-0.4, 0.25):
        for direction in ("forward", "backward"):
            got = castor.steady_swivel(0.45, 0.1, 1.2, direction, center_x=center_x)
            sign = 1.0 if direction == "forward" else -1.0
            assert got == pytest.approx(vertical_axis_turn(0.45, 0.1, 1.2, sign, center_x, 0.05), abs=1e-11)


def test_trailing_root_is_chosen_when_a_leading_orientation_is_also_stable():
    """A steeply raked, large-wheeled castor has two orientations that the no-slip swivel
    dynamics holds: one trailing (wheel rolls along l, l.b1 > 0 going forward) and one
    leading (rolling against l). The spec's physical solution is the trailing one."""
    castor = Castor(
        cant=-0.271, rake=-0.591, bank=0.146, wheel_radius=0.222, stem_length=0.251, trail=0.0636, lateral_trail=-0.0285
    )
    x, y = 0.584, 0.244
    from scipy.optimize import brentq

    def rate(swivel):
        return float(swivel_rate(castor, swivel, x, y, 1.0, 0.0, 0.0))

    leading = brentq(rate, -3.1, -2.95)  # a stable zero of the swivel rate ...
    assert rate(leading - 1e-3) > 0 > rate(leading + 1e-3)
    assert castor.kinematics(leading).l[0] < 0  # ... with the wheel rolling backwards
    for radius in (np.inf, 1.0, -1.0, 5.0, -5.0):
        swivel = castor.steady_swivel(x, y, radius)
        kin = castor.kinematics(swivel)
        curvature = 0.0 if np.isinf(radius) else 1.0 / radius
        vx, vy = unit_velocity(x + kin.C[0], y + kin.C[1], curvature, 1.0)
        assert vx * kin.l[0] + vy * kin.l[1] > 0.5  # rolls forward along l: trailing
