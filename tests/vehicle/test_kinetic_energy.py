"""The chair's kinetic energy against rigid bodies summed by hand: the chassis and each castor's fork and wheel.

``kinetic_energy`` (what the simulation's energy balance reads) is checked at chosen states with a
heavy, canted and raked castor turning about its axis: each part's velocity ``v b1 + r b3 x p +
omega w x r_P`` by ``np.cross``, its angular velocity ``r b3 + omega w`` and its inertia tensor
(the fork's ``I_F w w^T``, the wheel's ``I_d (1 - s s^T) + I_p s s^T``). The castor's frames and
mounts are the solved balance's (the chassis turned by the castors' rise); the energy is not.
"""

import numpy as np
import pytest

import castorlab
from castorlab.numbers import FLOATS
from castorlab.vehicle.chair import Chair
from castorlab.vehicle.dynamics import kinetic_energy
from castorlab.vehicle.equations import Motion, solve_balance
from castorlab.vehicle.model import Vehicle

# a heavy fork and wheel, so that their spin is not lost beside the chassis' energy
MASS = castorlab.CastorMass(
    fork_mass=0.6, fork_com_behind=0.03, fork_com_below=0.1, fork_inertia=4e-3, wheel_mass=1.2, wheel_inertia=8e-3
)
VEHICLE = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, cant=0.15, rake=0.08, mass=MASS)


def _by_hand(chair, balance, v, r, omega):
    b3 = np.array([0.0, 0.0, 1.0])

    def translation(m, p, relative):
        velocity = np.array([v, 0.0, 0.0]) + np.cross(r * b3, np.array([p[0], p[1], 0.0])) + relative
        return 0.5 * m * velocity @ velocity

    energy = translation(chair.mass, balance.chassis_com, 0.0) + 0.5 * chair.yaw_inertia * r * r
    for part, g, mount, rate in zip(chair.castors, balance.frames, balance.mounts, omega):
        mass = part.mass
        w, s, f1, r_a = (np.array(x, dtype=float) for x in (g.w, g.s, g.f1, g.r_a))
        fork = -mass.fork_com_behind * f1 - mass.fork_com_below * w
        for m, point in ((mass.fork_mass, fork), (mass.wheel_mass, r_a)):
            energy += translation(m, np.array(mount) + point, rate * np.cross(w, point))
        spin = r * b3 + rate * w
        tensor = (
            mass.fork_inertia * np.outer(w, w)
            + 0.5 * mass.wheel_inertia * (np.eye(3) - np.outer(s, s))
            + mass.wheel_inertia * np.outer(s, s)
        )
        energy += 0.5 * spin @ tensor @ spin
    return energy


@pytest.mark.parametrize("v, r, swivel, omega", [(0.8, 0.4, 0.3, 2.0), (-0.5, -1.1, 2.5, -6.0), (0.0, 0.7, -1.0, 9.0)])
def test_the_kinetic_energy_is_the_rigid_bodies_summed_by_hand(v, r, swivel, omega):
    chair = Chair.of(VEHICLE, floats=True)
    motion = Motion(
        speed=v,
        yaw_rate=r,
        gravity=(0.0, 0.0, -9.81),
        handle=(0.0, -0.4, 1.0),
        push_direction=0.0,
        push_vertical=0.0,
        swivel=(swivel,),
        swivel_rate=None,
        slip=None,
        rolling_sign=np.sign,
    )
    balance = solve_balance(chair, motion, push=0.0, free_moment=0.0)
    assert abs(balance.pitch) > 1e-4  # the castor's rise turns the chassis: tilted frames
    energy = kinetic_energy(FLOATS, chair, balance, v, r, [omega])
    assert energy == pytest.approx(_by_hand(chair, balance, v, r, [omega]), rel=1e-12)
    # the castor's own spin is a visible part of it
    assert abs(energy - kinetic_energy(FLOATS, chair, balance, v, r, [0.0])) > 1e-3
