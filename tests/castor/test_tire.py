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


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"relaxation_length": 1e6},
            r"relaxation_length = 1000000.0 m is not allowed; give 0 \(no lag\) or 1e-09 to 1000 m",
        ),
        ({"relaxation_length": 5e-324}, r"relaxation_length = 5e-324 m is not allowed"),
        ({"cornering_coefficient": 1e300}, r"cornering_coefficient = 1e\+300 is not allowed; give at most 1e\+09"),
        ({"name": "x\x1b[2J"}, r"name 'x\\x1b\[2J': holds the control or format character"),
    ],
)
def test_a_tire_outside_its_bounds_is_refused(changes, message):
    from castorlab.errors import ParameterError

    with pytest.raises(ParameterError, match=message):
        Tire.preset("solid-castor").replace(**changes)


def test_a_negative_zero_relaxation_length_is_no_lag():
    assert str(Tire.preset("solid-castor").replace(relaxation_length=-0.0).relaxation_length) == "0.0"


def test_the_towed_margin_holds_to_the_speed_limit():
    from castorlab import Castor
    from castorlab.castor.shimmy_margin import towed_shimmy_margin
    from castorlab.errors import ParameterError

    with pytest.raises(ParameterError, match=r"top_speed = 1e\+300 m/s is not allowed; give at most 100 m/s"):
        towed_shimmy_margin(
            Castor.preset("reference-treadmill"),
            normal_force=60.0,
            tire=Tire.preset("solid-castor"),
            swivel_inertia=0.0025,
            top_speed=1e300,
        )
