"""The lift work of a raked castor: the normal force times the rise of D, from the independent geometry.

The simulation accumulates ``N dh/dt`` with ``dh/dt = -(r_C/D x n).w omega`` (the contact point's
velocity about the tilted swivel axis). With rake 0 the axis has no forward component (``w_x = 0``)
and half of that product is never exercised; here the castor is raked, and the rise of D is taken
from ``tests/reference.py``'s rotation matrices, not from castorlab's kinematics.
"""

import numpy as np
import pytest
from reference import point_geometry

from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.simulate import Caregiver, simulate
from castorlab.vehicle.steady import Maneuver

POC = Vehicle.preset("proof-of-concept-3-wheel")


def _height(castor, swivel):
    """The height of D above the contact point, ``-r_C/D . n``, at each swivel angle (m)."""
    d = castor.as_dict()
    design = [d[k] for k in ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")]
    return np.array([-point_geometry(*design, float(s))["r_c"][2] for s in swivel])


@pytest.mark.parametrize("cant, rake", [(0.1, 0.08), (0.0, -0.06), (0.12, 0.05)])
def test_the_lift_work_of_a_raked_castor_is_its_normal_force_times_the_rise(cant, rake):
    chair = POC.with_castor(0, cant=cant, rake=rake)
    run = simulate(
        chair,
        Maneuver(grade=0.02),
        caregiver=Caregiver(heading_gain=20.0, heading_damping=10.0),
        duration=6.0,
        sample_rate=400.0,
        initial_swivel=[1.2],
    )
    height = _height(chair.castors[0].castor, run.swivel[:, 0])
    by_hand = np.concatenate(
        [[0.0], np.cumsum(0.5 * (run.normal_force[1:, 2] + run.normal_force[:-1, 2]) * np.diff(height))]
    )
    # D moves by millimetres as the castor swings from 1.2 rad to trailing: the work is not small
    assert np.ptp(height) > 1e-3
    assert abs(by_hand[-1]) > 0.05
    assert run.energy.lift_work == pytest.approx(by_hand, abs=5e-3 * float(np.max(np.abs(by_hand))))
