"""The castor's weight in statics (castorlab.castor.weight)."""

import math

import numpy as np
import pytest
from castor_frames import geometry
from hypothesis import given, settings
from hypothesis import strategies as st

from castorlab.castor.design import Castor
from castorlab.castor.mass import MASSLESS, CastorMass
from castorlab.castor.weight import mass_properties, neutral_swivel, swivel_inertia, weight_loads, weight_swivel_moment
from castorlab.constants import GRAVITY

HEAVY = Castor.preset("reference-treadmill", with_mass=True)


def test_massless_castor_gives_the_massless_loads_exactly():
    swivel = np.linspace(-math.pi, math.pi, 13)
    plain = HEAVY.replace(mass=MASSLESS)
    a, b = plain.loads(swivel, 50.0, 0.025), weight_loads(plain, swivel, 50.0, 0.025)
    np.testing.assert_array_equal(a.lateral_force, b.lateral_force)
    np.testing.assert_array_equal(a.force_on_vehicle, b.force_on_vehicle)
    np.testing.assert_array_equal(a.moment_on_vehicle, b.moment_on_vehicle)


def test_weight_loads_tend_to_massless_as_the_mass_vanishes():
    swivel = np.linspace(-3, 3, 7)
    base = HEAVY.replace(mass=MASSLESS).loads(swivel, 50.0, 0.025).lateral_force
    errors = [
        np.max(
            np.abs(
                weight_loads(HEAVY.replace(fork_mass=0.25 * s, wheel_mass=0.45 * s), swivel, 50.0, 0.025).lateral_force
                - base
            )
        )
        for s in (1e-2, 1e-4)
    ]
    assert errors[1] == pytest.approx(errors[0] * 1e-2, rel=1e-6)  # linear in the mass


@settings(deadline=None, max_examples=40)
@given(
    cant=st.floats(-0.3, 0.3),
    rake=st.floats(-0.3, 0.3),
    bank=st.floats(-0.2, 0.2),
    swivel=st.floats(-3.1, 3.1),
    behind=st.floats(-0.02, 0.05),
    below=st.floats(0.0, 0.2),
)
def test_weight_loads_balance_the_castor(cant, rake, bank, swivel, behind, below):
    """Force and moment balance of the castor with its weight, and no moment about the swivel axis."""
    castor = Castor(
        cant=cant,
        rake=rake,
        bank=bank,
        lateral_trail=0.01,
        mass=CastorMass(fork_mass=0.3, fork_com_behind=behind, fork_com_below=below, wheel_mass=0.5),
    )
    result = weight_loads(castor, swivel, 40.0, 0.02)
    kin = castor.kinematics(swivel)
    # the ground's force on the castor, from the result, and the castor's weight at G
    ft, fn = float(result.lateral_force), 40.0
    fc = ft * kin.t + (-0.02 * fn) * kin.l + fn * kin.n
    weight = np.array([0, 0, -float(result.weight)])
    # the vehicle's force on the castor is -force_on_vehicle: sum of forces on the castor is zero
    np.testing.assert_allclose(fc + weight - result.force_on_vehicle, 0.0, atol=1e-12)
    mt = 0.02 * fn * castor.wheel_radius * kin.t
    moment = np.cross(kin.C - kin.D, fc) + mt + np.cross(result.center_of_mass, weight)
    np.testing.assert_allclose(moment - result.moment_on_vehicle, 0.0, atol=1e-11)
    assert abs(float(np.dot(result.moment_on_vehicle, kin.w))) < 1e-11


def test_the_wheels_weight_at_swivel_zero_cancels_its_own_lateral_force():
    """A wheel's weight stands straight above the contact point: the lateral force follows the mount load."""
    castor = HEAVY.replace(cant=0.2, mass=CastorMass(wheel_mass=0.5))
    weight = 0.5 * GRAVITY
    result = weight_loads(castor, 0.0, 30.0 + weight, 0.0)
    assert float(result.lateral_force) == pytest.approx(float(castor.loads(0.0, 30.0).lateral_force), rel=1e-12)
    # the same weight on the swivel axis has no moment: the lateral force follows the ground's normal force
    on_axis = weight_loads(castor.replace(mass=CastorMass(fork_mass=0.5, fork_com_below=0.1)), 0.0, 30.0 + weight)
    assert float(on_axis.weight_lateral_force) == pytest.approx(0.0, abs=1e-14)


def test_vertical_axis_weight_has_no_swivel_moment():
    castor = HEAVY.replace(cant=0.0)
    g = geometry(castor, np.linspace(-3, 3, 9))
    np.testing.assert_allclose(weight_swivel_moment(castor, g), 0.0, atol=1e-15)


def test_weight_moment_is_minus_the_slope_of_its_potential():
    castor = HEAVY.replace(rake=0.07, bank=0.05)
    swivel, h = np.linspace(-3, 3, 11), 1e-6
    z = lambda s: mass_properties(castor, s).center_of_mass[..., 2] * mass_properties(castor, s).weight  # noqa: E731
    slope = (z(swivel + h) - z(swivel - h)) / (2 * h)
    np.testing.assert_allclose(weight_swivel_moment(castor, geometry(castor, swivel)), -slope, atol=1e-8)


def test_swivel_inertia_parallel_axis():
    m = CastorMass(fork_mass=0.2, fork_com_behind=0.03, fork_inertia=1e-4, wheel_mass=0.4, wheel_inertia=2e-3)
    castor = Castor(trail=0.05, mass=m)
    assert swivel_inertia(castor) == pytest.approx(1e-4 + 0.2 * 0.03**2 + 1e-3 + 0.4 * 0.05**2, rel=1e-14)
    # a banked wheel turns partly about its spin axis
    banked = castor.replace(bank=0.3)
    assert swivel_inertia(banked) == pytest.approx(
        1e-4 + 0.2 * 0.03**2 + 2e-3 * (math.sin(0.3) ** 2 + 0.5 * math.cos(0.3) ** 2) + 0.4 * 0.05**2, rel=1e-14
    )
    assert swivel_inertia(Castor()) == 0.0


def test_neutral_swivel_moves_with_the_weight_only_for_an_asymmetric_fork():
    # cant and rake alone: every term is a function of the swivel from the tilt direction
    castor = HEAVY.replace(rake=0.05)
    assert neutral_swivel(castor, 20.0) == pytest.approx(float(castor.height_range().neutral_swivel), abs=1e-9)
    # with bank the weight moves it, and a large load brings it back to the lowest-D orientation
    banked = HEAVY.replace(bank=0.1)
    lowest = float(banked.height_range().neutral_swivel)
    assert abs(neutral_swivel(banked, 20.0) - lowest) > 0.05
    assert neutral_swivel(banked, 1e6) == pytest.approx(lowest, abs=1e-5)
    assert neutral_swivel(HEAVY.replace(cant=0.0), 20.0) == 0.0
