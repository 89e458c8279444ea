"""A whole-body balance without a unique solution is reported as an undefined state, not a LinAlgError."""

import numpy as np
import pytest

from castorlab import Vehicle
from castorlab.errors import UndefinedStateError
from castorlab.vehicle.cant_design import zero_moment_cant


def test_a_singular_balance_is_an_undefined_state_naming_how_many():
    huge = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, wheel_radius=1e9)  # far outside any vehicle
    with pytest.raises(UndefinedStateError, match=r"no unique solution at \d+ of \d+ states") as info:
        zero_moment_cant(huge, handle="side-bar")
    assert info.value.mask is not None and info.value.mask.any() and not info.value.mask.all()
    assert not isinstance(info.value, np.linalg.LinAlgError)
