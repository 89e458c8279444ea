"""The energy balance of a chair with heavy castors on a slope that falls sideways as well as ahead.

Kinetic energy (chassis and castor bodies) = the push's, the free moment's and gravity's work - the
rolling loss - the lift work - the swivel loss. With vertical swivel axes no castor rises and the
chassis stays level, so the balance closes to integration error. Gravity works on each castor's
center of mass as it moves with the chair and swings about its axis: on a cross slope that work
has a lateral part, which a level or straight-ahead slope never exercises.
"""

import numpy as np
import pytest

import castorlab
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.simulate import Caregiver, simulate
from castorlab.vehicle.steady import Maneuver

MASS = castorlab.Castor.preset("reference-treadmill", with_mass=True).mass


@pytest.mark.parametrize(
    "preset, grade, cross_slope", [("proof-of-concept-3-wheel", 0.02, 0.04), ("conventional-4-wheel", -0.01, -0.05)]
)
def test_heavy_castors_on_a_cross_slope_close_the_energy_balance(preset, grade, cross_slope):
    vehicle = Vehicle.preset(preset)
    for k in range(len(vehicle.castors)):
        vehicle = vehicle.with_castor(k, cant=0.0, rake=0.0, mass=MASS)
    run = simulate(
        vehicle,
        Maneuver(grade=grade, cross_slope=cross_slope),
        caregiver=Caregiver(heading_gain=20.0, heading_damping=10.0),
        duration=8.0,
        sample_rate=100.0,
        initial_swivel=[-1.2] * len(vehicle.castors),
        swivel_damping=0.01,
    )
    energy = run.energy
    assert np.max(np.abs(energy.lift_work)) == 0.0
    # the castors swing through large angles, and gravity's work is not small beside the rolling loss
    assert np.ptp(run.swivel) > 1.0
    assert abs(energy.gravity_work[-1]) > 0.1 * energy.rolling_loss[-1]
    assert np.max(np.abs(energy.residual)) < 1e-6 * energy.rolling_loss[-1]
