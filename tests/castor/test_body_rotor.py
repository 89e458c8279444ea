"""The castor's rotors (fork and wheel) against Euler's equations with inertia tensors.

With no mass at the fork's and wheel's centers, the castor's d'Alembert wrench about D is the
rotors' alone: ``-(J alpha + Omega x J Omega)`` with ``Omega = r b3 + omega w``, ``alpha = dr/dt b3
+ d(omega)/dt w + omega r (b3 x w)`` (w turns with the chassis), ``J = I_F w w^T + I_d (1 - s s^T) +
I_p s s^T``. The axes come from ``tests/reference.py``'s rotation matrices; the tensors and cross
products here are NumPy's, not castorlab's expanded components.
"""

import numpy as np
import pytest
from reference import point_geometry

import castorlab
from castorlab.castor.body import inertial_wrench
from castorlab.castor.frames import castor_frames
from castorlab.errors import ParameterError
from castorlab.numbers import FLOATS

FIELDS = ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
ROTORS = castorlab.CastorMass(fork_inertia=3e-3, wheel_inertia=7e-3)


@pytest.mark.parametrize(
    "cant, rake, bank, swivel, yaw_rate, omega",
    [(0.12, 0.05, 0.0, 0.7, 0.6, 3.0), (-0.1, -0.08, 0.06, 2.4, -1.3, -5.0), (0.0, 0.15, -0.04, -1.9, 0.9, 7.0)],
)
def test_the_rotors_wrench_is_eulers(cant, rake, bank, swivel, yaw_rate, omega):
    castor = castorlab.Castor.preset("reference-treadmill").replace(cant=cant, rake=rake, bank=bank)
    frames = castor_frames(FLOATS, castor, swivel)
    body = inertial_wrench(FLOATS, ROTORS, castor, frames, (0.4, 0.1, 0.3), 0.8, yaw_rate, omega, (0.0, 0.0, -9.81))
    g = point_geometry(*(getattr(castor, name) for name in FIELDS), swivel)
    w, s, b3 = g["w"], g["s"], np.array([0.0, 0.0, 1.0])
    i_p = ROTORS.wheel_inertia
    tensor = ROTORS.fork_inertia * np.outer(w, w) + 0.5 * i_p * (np.eye(3) - np.outer(s, s)) + i_p * np.outer(s, s)
    spin = yaw_rate * b3 + omega * w
    known = -(tensor @ (omega * yaw_rate * np.cross(b3, w)) + np.cross(spin, tensor @ spin))
    # no mass: no force, and every moment is the rotors'
    for force, _ in (body.known, body.forward, body.yaw, body.swivel):
        assert np.allclose(force, 0.0, atol=1e-15)
    assert np.allclose(body.known[1], known, rtol=1e-12, atol=1e-15)
    assert np.allclose(body.yaw[1], -tensor @ b3, rtol=1e-12, atol=1e-15)  # per unit dr/dt
    assert np.allclose(body.swivel[1], -tensor @ w, rtol=1e-12, atol=1e-15)  # per unit d(omega)/dt
    assert np.allclose(body.forward[1], 0.0, atol=1e-15)
    # the gyroscopic part is not negligible beside the rest
    assert np.linalg.norm(np.cross(spin, tensor @ spin)) > 1e-3 * np.linalg.norm(tensor @ spin)


def test_a_swivel_inertia_below_the_castors_own_is_refused():
    """A rotor about w adds inertia; asking for less than the fork and wheel already have is an error."""
    from castorlab.castor.body import rotor_of, swivel_inertia_of

    castor = castorlab.Castor.preset("reference-treadmill", with_mass=True)
    own = float(swivel_inertia_of(FLOATS, castor.mass, castor))
    assert own > 0
    assert rotor_of(FLOATS, castor.mass, castor, own) is not None  # exactly its own: fine
    with pytest.raises(ParameterError, match="swivel_inertia"):
        rotor_of(FLOATS, castor.mass, castor, 0.9 * own)
