"""How the loads scale with the normal force, and the frictionless default (spec sections 3, 6).

- Every equation of spec section 3 is linear and homogeneous in (F_n, F_t, F_l, M_t, F_D, M_D)
  for a given geometry, so every force and moment is proportional to the normal force: the
  normalized lateral force is the same at the published loads 19.8, 39.3, 57.5 and 75.5 N, and
  so the cant that cancels a push moment does not depend on the occupant's weight (spec
  section 6).
- Without a rolling-resistance coefficient the model is frictionless: no longitudinal force,
  no rolling moment, and the lateral force is the one of virtual work, ``F_t (t . dC/dswivel)
  = F_n dh/dswivel``, with both derivatives taken by finite differences of the independent
  formulation of :mod:`reference`.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from reference import point_geometry
from strategies import designs, rolling

from castorlab import Castor
from castorlab.castor.loads import loads

PUBLISHED_LOADS = np.array([19.8, 39.3, 57.5, 75.5])  # N, spec section 7
PER_NEWTON = (
    "lateral_force",
    "longitudinal_force",
    "rolling_resistance_moment",
    "contact_force",
    "force_on_vehicle",
    "moment_on_vehicle",
    "swivel_bending_moment",
    "wheel_bearing_axial_load",
    "wheel_bearing_radial_load",
)


@given(design=designs, swivel=st.floats(-3.15, 3.15), fr=rolling)
def test_every_load_is_proportional_to_the_normal_force(design, swivel, fr):
    castor = Castor(**design)
    many = castor.loads(swivel, PUBLISHED_LOADS, fr, on_undefined="nan")  # scalar swivel, array load
    assume(not many.undefined.any())
    one = castor.loads(swivel, 1.0, fr)
    assert many.lateral_force.shape == PUBLISHED_LOADS.shape
    assert many.contact_force.shape == (*PUBLISHED_LOADS.shape, 3)
    for name in PER_NEWTON:
        value, unit = getattr(many, name), getattr(one, name)
        scale = PUBLISHED_LOADS if np.ndim(value) == 1 else PUBLISHED_LOADS[:, None]
        assert np.allclose(value, scale * unit, rtol=1e-12, atol=1e-12 * PUBLISHED_LOADS.max()), name
    assert np.array_equal(many.normal_force, PUBLISHED_LOADS)
    assert np.ptp(many.camber) == 0.0  # geometry does not depend on the load
    assert many.camber[0] == pytest.approx(float(one.camber), abs=1e-15)  # one state vs a block: to rounding


def test_normalized_lateral_force_at_the_published_loads_is_one_number():
    castor = Castor.preset("reference-treadmill")
    swivel = np.radians(np.arange(-180, 180, 45))[:, None]  # the published 45 deg steps
    result = castor.loads(swivel, PUBLISHED_LOADS, 0.025)
    normalized = result.lateral_force / PUBLISHED_LOADS
    assert normalized.shape == (8, 4)
    assert np.ptp(normalized, axis=1) == pytest.approx(np.zeros(8), abs=1e-15)


@given(design=designs, swivel=st.floats(-3.1, 3.1), fn=st.floats(1.0, 1000.0))
def test_default_is_frictionless_and_lateral_force_is_the_virtual_work_value(design, swivel, fn):
    castor = Castor(**design)
    result = castor.loads(swivel, fn, on_undefined="nan")  # no rolling resistance given
    assume(not result.undefined)
    assert result.longitudinal_force == 0.0
    assert result.rolling_resistance_moment == 0.0
    function = loads(castor, swivel, fn)  # the function's own default
    assert function.longitudinal_force == 0.0 and function.lateral_force == result.lateral_force
    h = 1e-6
    ahead = point_geometry(**design, swivel=swivel + h)
    behind = point_geometry(**design, swivel=swivel - h)
    t = point_geometry(**design, swivel=swivel)["t"]
    dheight = (-ahead["r_c"][2] + behind["r_c"][2]) / (2 * h)  # D above C on the ground
    lateral_travel = t @ (ahead["r_c"] - behind["r_c"]) / (2 * h)
    assume(abs(lateral_travel) > 2e-3)
    assert result.lateral_force == pytest.approx(fn * dheight / lateral_travel, rel=1e-5, abs=1e-6 * fn)
