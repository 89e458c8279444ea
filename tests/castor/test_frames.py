"""A castor on a turned chassis (castorlab.castor.frames.tilted_castor) against rotation matrices.

The castor of a chassis pitched and rolled has the frames of the level castor turned by
``Rx(roll) Ry(pitch)`` (``tests/reference.py``, spec section 10); its loads are the ten-unknown
solve of that turned castor.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import point_geometry, point_loads, tilt

from castorlab import Castor
from castorlab.castor.frames import tilted_castor

DESIGN = Castor.preset("reference-treadmill").replace(cant=0.09, rake=0.07, bank=0.05, lateral_trail=0.003)


def test_a_level_chassis_keeps_the_castor():
    castor, offset = tilted_castor(DESIGN, 0.0, 0.0)
    assert castor is DESIGN and offset == 0.0


@settings(max_examples=60, deadline=None)
@given(pitch=st.floats(-0.2, 0.2), roll=st.floats(-0.2, 0.2), swivel=st.floats(-math.pi, math.pi))
def test_the_tilted_castor_is_the_turned_one(pitch, roll, swivel):
    castor, offset = tilted_castor(DESIGN, pitch, roll)
    assert castor.bank == DESIGN.bank and castor.trail == DESIGN.trail
    level = {**castor.as_dict(), "swivel": swivel + offset}
    turned = {**DESIGN.as_dict(), "swivel": swivel}
    mine, theirs = point_geometry(**level), point_geometry(**turned, turn=tilt(pitch, roll))
    for vector in ("f1", "f2", "w", "s", "r_a", "r_c"):
        np.testing.assert_allclose(mine[vector], theirs[vector], atol=1e-12, err_msg=vector)
    got = castor.loads(swivel + offset, 60.0, 0.025)
    ref = point_loads(**turned, normal_force=60.0, rolling_resistance=0.025, turn=tilt(pitch, roll))
    assert float(got.lateral_force) == pytest.approx(ref["lateral_force"], abs=1e-9)
