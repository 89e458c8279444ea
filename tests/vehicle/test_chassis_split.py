"""The chassis the equations use plus its castor bodies is the whole vehicle (spec section 10).

A vehicle's ``mass``, ``center_of_mass`` and ``yaw_inertia`` are the whole chair's, castors included,
with every castor at swivel 0. The equations take the castors out (``Chair.of``); put back here from
the castors' geometry by rotation matrices (``tests/reference.py``) and their inertia tensors
(the fork's ``I_F w w^T``, the wheel's ``I_d (1 - s s^T) + I_p s s^T``), the whole vehicle must
come back: its mass, its center of mass and its yaw inertia about that center.
"""

from dataclasses import replace

import numpy as np
import pytest
from reference import point_geometry

import castorlab
from castorlab.vehicle.chair import Chair
from castorlab.vehicle.model import Vehicle

MASS = castorlab.Castor.preset("reference-treadmill", with_mass=True).mass
FIELDS = ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")


def _heavy(preset, designs):
    vehicle = Vehicle.preset(preset)
    for k, design in enumerate(designs):
        vehicle = vehicle.with_castor(k, mass=MASS, **design)
    return vehicle


CASES = {
    "3 wheels, canted and raked": _heavy("proof-of-concept-3-wheel", [{"cant": 0.12, "rake": 0.07}]),
    "4 wheels, cant either way": _heavy("conventional-4-wheel", [{"cant": 0.1, "rake": -0.05}, {"cant": -0.08}]),
    "4 wheels, center of mass off the centerline": replace(
        _heavy("conventional-4-wheel", [{"cant": 0.1}, {"cant": 0.1}]), center_of_mass=(0.15, 0.04, 0.5)
    ),
}


def _bodies(mount):
    """A castor's parts at swivel 0: (mass, point from O, inertia tensor about its own center)."""
    castor, m = mount.castor, mount.castor.mass
    g = point_geometry(*(getattr(castor, name) for name in FIELDS), 0.0)
    d = np.array([mount.x, mount.y, -g["r_c"][2]])
    w, s = g["w"], g["s"]
    fork = d - m.fork_com_behind * g["f1"] - m.fork_com_below * w
    wheel = d + g["r_a"]
    diametral = 0.5 * m.wheel_inertia
    return [
        (m.fork_mass, fork, m.fork_inertia * np.outer(w, w)),
        (m.wheel_mass, wheel, diametral * (np.eye(3) - np.outer(s, s)) + m.wheel_inertia * np.outer(s, s)),
    ]


@pytest.mark.parametrize("name", list(CASES))
def test_the_chassis_and_its_castors_are_the_whole_vehicle(name):
    vehicle = CASES[name]
    chair = Chair.of(vehicle, floats=True)
    parts = [(chair.mass, np.array(chair.com, dtype=float), np.diag([0.0, 0.0, chair.yaw_inertia]))]
    for mount in vehicle.castors:
        parts += _bodies(mount)
    total = sum(m for m, _, _ in parts)
    com = sum(m * p for m, p, _ in parts) / total
    # the yaw inertia about the whole chair's center: each body's own tensor plus its mass off that axis
    yaw = sum(inertia[2, 2] + m * ((p[0] - com[0]) ** 2 + (p[1] - com[1]) ** 2) for m, p, inertia in parts)
    assert total == pytest.approx(vehicle.mass, rel=1e-12)
    assert com == pytest.approx(np.array(vehicle.center_of_mass, dtype=float), abs=1e-12)
    assert yaw == pytest.approx(vehicle.yaw_inertia, rel=1e-12)
    # the castors are heavy enough here that leaving any part of them out would show
    assert chair.mass < vehicle.mass - 0.5 * len(vehicle.castors)
    assert abs(chair.yaw_inertia - vehicle.yaw_inertia) > 1e-3 * vehicle.yaw_inertia
