"""A masked array's mask is not silently dropped: its masked values would be computed as if given."""

import numpy as np
import pytest

from castorlab import Castor
from castorlab.errors import ParameterTypeError


def test_a_masked_swivel_is_refused_naming_the_parameter_and_the_count():
    castor = Castor.preset("reference-treadmill")
    masked = np.ma.masked_array([0.1, 0.2, 0.3], mask=[False, True, False])
    with pytest.raises(ParameterTypeError, match=r"swivel: a masked array with 1 masked entries"):
        castor.loads(masked, 60.0)
    with pytest.raises(ParameterTypeError, match=r"cant: a masked array"):
        Castor(cant=np.ma.masked_array([0.1, 0.2], mask=[True, False]))


def test_a_masked_array_without_masked_entries_is_an_ordinary_array():
    castor = Castor.preset("reference-treadmill")
    plain = castor.loads(np.array([0.1, 0.2]), 60.0).lateral_force
    assert np.array_equal(castor.loads(np.ma.masked_array([0.1, 0.2]), 60.0).lateral_force, plain)
