"""The compliant tire (castorlab.castor.tire): its law, its checks; its steady state is test_tire_steady.py."""

import numpy as np
import pytest

from castorlab import Castor
from castorlab.castor.tire import Tire
from castorlab.castor.tire_steady import tire_steady_state
from castorlab.errors import ParameterError

REFERENCE = Castor.preset("reference-treadmill")


@pytest.mark.parametrize(
    "changes, match",
    [
        (dict(cornering_coefficient=0.0), "cornering_coefficient = 0.0 is not allowed"),
        (dict(cornering_coefficient=-1.0), "must be > 0 per rad"),
        (dict(relaxation_length=-0.01), "relaxation_length = -0.01"),
        (dict(friction_coefficient=0.0), "friction_coefficient = 0.0"),
        (dict(camber_coefficient=np.nan), "camber_coefficient = nan"),
    ],
)
def test_bad_tires_are_named(changes, match):
    with pytest.raises(ParameterError, match=match):
        Tire(**changes)


def test_tire_law_is_linear_for_small_slip_and_bounded_by_friction():
    tire = Tire(cornering_coefficient=6.0, camber_coefficient=0.5, friction_coefficient=0.7)
    small = tire.lateral_force(1e-6, 0.0, 50.0)
    assert small == pytest.approx(6.0 * 50.0 * 1e-6, rel=1e-9)
    assert tire.lateral_force(0.0, 1e-6, 50.0) == pytest.approx(0.5 * 50.0 * 1e-6, rel=1e-9)
    huge = tire.lateral_force(np.array([-10.0, 10.0]), 0.0, 50.0, 0.03)
    assert huge == pytest.approx([-tire.friction_limit(50.0, 0.03), tire.friction_limit(50.0, 0.03)], rel=1e-9)
    assert tire.friction_limit(50.0, 0.03) == pytest.approx(np.sqrt((0.7 * 50) ** 2 - (0.03 * 50) ** 2))


def test_unknown_tire_fields_and_presets_are_errors():
    with pytest.raises(ParameterError, match="unknown key 'stiffness'"):
        Tire().replace(stiffness=1.0)
    with pytest.raises(
        ParameterError,
        match="unknown tire preset 'x'; available: solid-castor, solid-polyurethane, soft-roll, pneumatic, rigid",
    ):
        Tire.preset("x")
    with pytest.raises(ParameterError, match="tire: expected a castorlab Tire"):
        tire_steady_state(REFERENCE, "soft", 60.0)
