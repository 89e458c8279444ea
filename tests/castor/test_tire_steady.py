"""A castor rolling steadily on its compliant tire (castorlab.castor.tire_steady): against the
quasi-static model, limits and signs."""

import math

import numpy as np
import pytest
from castor_frames import geometry
from hypothesis import given, settings
from hypothesis import strategies as st

from castorlab import Castor
from castorlab.castor.tire import Tire, swivel_moment
from castorlab.castor.tire_steady import tire_steady_state
from castorlab.errors import ParameterError, UndefinedStateError

REFERENCE = Castor.preset("reference-treadmill")


def test_a_stiff_tire_recovers_the_no_slip_model():
    # the quasi-static model is the limit of infinite cornering stiffness
    exact = REFERENCE.loads(0.0, 60.0, 0.025).lateral_force
    for stiffness, tolerance in ((1e3, 2e-3), (1e5, 2e-5), (1e7, 2e-7)):
        steady = tire_steady_state(REFERENCE, Tire(cornering_coefficient=stiffness), 60.0, 0.025)
        assert abs(steady.swivel) < 10 * tolerance
        assert steady.lateral_force == pytest.approx(exact, rel=tolerance)


def test_the_tire_force_is_in_equilibrium_and_made_by_slip_and_camber():
    tire = Tire(cornering_coefficient=5.0, camber_coefficient=0.8, pneumatic_trail=0.004)
    castor = REFERENCE.replace(cant=np.array([0.05, 0.1, 0.2]), rake=0.03)
    steady = tire_steady_state(castor, tire, 60.0, 0.02)
    g = geometry(castor, steady.swivel)
    # no moment about the swivel axis (frictionless bearing, massless castor)
    moment = swivel_moment(castor, g, steady.lateral_force, 60.0, 0.02, 0.004)
    assert np.max(np.abs(moment)) < 1e-10
    # the force is the tire law at the slip and camber found: linear, saturating at the friction limit
    slip = np.tan(steady.slip_angle)
    limit = 60 * np.sqrt(0.8**2 - 0.02**2)
    linear = 5.0 * 60 * slip + 0.8 * 60 * steady.camber
    assert steady.lateral_force == pytest.approx(limit * np.tanh(linear / limit), rel=1e-12)
    assert np.all(np.abs(steady.lateral_force) < np.abs(linear))
    # the slip angle is the angle from l to the contact point's velocity b1, about n
    heading = np.arctan2(g.l[1], g.l[0])
    assert steady.slip_angle == pytest.approx(-heading, abs=1e-12)


def test_camber_thrust_shares_the_load_and_pushes_to_the_leaning_side():
    # positive cant at swivel 0: the wheel leans to the right (t) and the ground pushes along +t
    no_camber = tire_steady_state(REFERENCE, Tire(camber_coefficient=0.0), 60.0)
    with_camber = tire_steady_state(REFERENCE, Tire(camber_coefficient=0.6), 60.0)
    assert with_camber.camber > 0 and with_camber.camber_thrust > 0
    assert with_camber.camber_thrust == pytest.approx(0.6 * 60 * with_camber.camber)
    # the camber thrust does part of the work, so the tire slips less
    assert abs(with_camber.slip_angle) < abs(no_camber.slip_angle)
    assert with_camber.camber_share == pytest.approx(with_camber.camber_thrust / with_camber.lateral_force)
    assert 0.3 < with_camber.camber_share < 1
    assert no_camber.camber_share == 0


def test_results_per_newton_do_not_depend_on_the_load():
    steady = tire_steady_state(REFERENCE, Tire(), np.array([20.0, 60.0, 200.0]), 0.025)
    assert np.ptp(steady.swivel) < 1e-13
    assert np.ptp(steady.lateral_force / np.array([20.0, 60.0, 200.0])) < 1e-13


def test_induced_drag_and_friction_margin():
    steady = tire_steady_state(REFERENCE, Tire(cornering_coefficient=3.0, friction_coefficient=0.5), 60.0, 0.025)
    g = geometry(REFERENCE, steady.swivel)
    assert steady.induced_drag == pytest.approx(-steady.lateral_force * g.t[0])
    assert steady.induced_drag > 0  # slipping costs push force
    used = math.hypot(float(steady.lateral_force), 0.025 * 60) / (0.5 * 60)
    assert steady.friction_margin == pytest.approx(1 - used)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.3, 0.3), st.floats(-0.2, 0.2), st.floats(0.5, 20.0))
def test_mirrored_cant_mirrors_the_steady_state(cant, rake, stiffness):
    tire = Tire(cornering_coefficient=stiffness)
    right = tire_steady_state(REFERENCE.replace(cant=cant, rake=rake), tire, 60.0)
    left = tire_steady_state(REFERENCE.replace(cant=-cant, rake=rake), tire, 60.0)
    assert left.swivel == pytest.approx(-right.swivel, abs=1e-10)
    assert left.lateral_force == pytest.approx(-right.lateral_force, abs=1e-9)


def test_a_castor_that_does_not_trail_has_no_steady_state_with_a_tire_either():
    # half a millimeter of trail on a canted axis: the moment arm changes sign over the
    # turn, so not even the no-slip castor trails (castorlab.castor.swivel)
    short = REFERENCE.replace(trail=np.array([0.0005, 0.05]))
    with pytest.raises(UndefinedStateError, match="steady swivel undefined at 1 of 2 states") as info:
        tire_steady_state(short, Tire(), 60.0)
    assert info.value.mask.tolist() == [True, False]
    steady = tire_steady_state(short, Tire(), 60.0, on_undefined="nan")
    assert steady.undefined.tolist() == [True, False]
    assert np.isnan(steady.swivel[0]) and np.isnan(steady.lateral_force[0]) and np.isfinite(steady.swivel[1])


def test_a_slippery_floor_cannot_hold_the_canted_castor_trailing():
    # the castor needs 6 N of lateral force; friction 0.05 allows 3 N: it slides, no steady state
    floors = np.array([0.05, 0.8])
    with pytest.raises(UndefinedStateError, match="no steady straight rolling at 1 of 2 states"):
        tire_steady_state(REFERENCE, Tire(friction_coefficient=floors), 60.0)
    steady = tire_steady_state(REFERENCE, Tire(friction_coefficient=floors), 60.0, on_undefined="nan")
    assert steady.undefined.tolist() == [True, False]


def test_a_floor_whose_friction_is_below_the_rolling_resistance_is_named():
    with pytest.raises(
        ParameterError, match="rolling_resistance = 0.025 must be below the tire's friction_coefficient"
    ):
        tire_steady_state(REFERENCE, Tire(friction_coefficient=0.01), 60.0, 0.025)
