"""The Python API's defaults are the command line's: every castor, offsets toward the caregiver."""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

from castorlab.vehicle.cant_design import design_chart, zero_moment_cant
from castorlab.vehicle.model import Handle, Vehicle

FOUR = Vehicle.preset("conventional-4-wheel")
CHAIRS = Path(__file__).resolve().parents[1] / "chairs"


def test_zero_moment_cant_designs_every_castor_by_default():
    default = zero_moment_cant(FOUR)
    assert default.castor_index == (0, 1)
    assert float(default.cant) == float(zero_moment_cant(FOUR, castor_index="all").cant)
    assert float(default.cant) != pytest.approx(float(zero_moment_cant(FOUR, castor_index=0).cant), rel=0.1)
    for function in (zero_moment_cant, design_chart):
        assert inspect.signature(function).parameters["castor_index"].default == "all"
        assert "Default ``'all'``" in function.__doc__


def test_design_chart_offsets_are_toward_the_caregiver_on_either_side():
    offsets, fractions = [0.2, 0.4], [0.2, 0.3]
    right = design_chart(FOUR, offsets, fractions, handle=Handle("bar", 0.0, -0.4, 1.0))
    left = design_chart(FOUR, offsets, fractions, handle=Handle("bar", 0.0, 0.4, 1.0))
    assert right.castor_index == (0, 1)
    # the same distances from the center line, mirrored: the cant changes sign, never the offsets
    np.testing.assert_allclose(left.cant, -right.cant, rtol=1e-9)
    assert np.all(right.cant > 0) and np.all(np.diff(right.cant, axis=1) > 0)  # more offset, more cant
    # a point of the chart is the design of that chair: the handle at y = -0.4 and its own load share
    rest_share = 0.32  # both castors of the preset carry 32 % at rest
    point = design_chart(FOUR, [0.4], [rest_share], handle="side-bar")
    assert float(point.cant[0, 0]) == pytest.approx(float(zero_moment_cant(FOUR).cant), abs=1e-9)


def test_a_chair_whose_castor_lifts_with_the_seat_over_the_axle_gets_its_chart():
    """The load share is found at two seat positions; one of them (over the rear axle) lifts a castor of a chair
    whose occupant sits to the right, which made the chart raise before."""
    chair = Vehicle.from_toml(CHAIRS / "two-castors-left-push.toml")
    chart = design_chart(chair, [0.2, 0.38], [0.2, 0.3, 0.4], on_undefined="nan")
    assert np.all(np.isfinite(chart.cant)) and np.all(chart.cant < 0)  # a push from the left: tilt to the left
