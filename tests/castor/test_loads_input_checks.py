"""The loads' state arguments are checked on every path (floats, float arrays, one state in a shaped request).

``loads`` takes fast paths for floats and float arrays before the full check: each must refuse what
the full check refuses (a rolling-resistance coefficient of 1 or more, a negative normal force
among finite ones), and one state asked for in a shaped request gives that shape's answer.
"""

import numpy as np
import pytest

import castorlab
from castorlab.errors import ParameterError

CASTOR = castorlab.Castor.preset("reference-treadmill")


@pytest.mark.parametrize("rolling", [1.0, np.array([0.02, 1.0])])
def test_a_rolling_resistance_of_one_is_refused(rolling):
    with pytest.raises(ParameterError, match="rolling_resistance"):
        CASTOR.loads(0.3, 50.0, rolling)


@pytest.mark.parametrize("normal", [-1.0, np.array([50.0, -1.0, 20.0])])
def test_a_negative_normal_force_is_refused(normal):
    with pytest.raises(ParameterError, match="normal_force"):
        CASTOR.loads(np.array([0.1, 0.2, 0.3]), normal)


def test_one_state_in_a_shaped_request_is_that_state_everywhere():
    one = CASTOR.loads(0.3, 50.0, 0.02)
    shaped = CASTOR.loads(np.full((1, 1), 0.3), 50.0, 0.02)
    assert shaped.force_on_vehicle.shape == (1, 1, 3) and shaped.lateral_force.shape == (1, 1)
    assert np.array_equal(shaped.force_on_vehicle[0, 0], one.force_on_vehicle)
    assert np.array_equal(shaped.moment_on_vehicle[0, 0], one.moment_on_vehicle)
    assert shaped.lateral_force[0, 0] == one.lateral_force
