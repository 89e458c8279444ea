"""A state's answer does not depend on what else is asked with it.

Designers sweep: a design grid, a dense swivel circle (the command line takes steps down to
0.0001 deg), both at once. castorlab broadcasts every field and argument, and solves large
requests block by block; whatever the request's shape, each entry must equal the same state
asked alone to rounding (the kernels' matrix products may add in another order, and a grid of
designs takes the general kernel where one design takes the polynomial one), and the independent
formulation of :mod:`reference` at sampled entries.
"""

import numpy as np
import pytest
from reference import point_geometry, point_loads

from castorlab import Castor

FIELDS = (
    "lateral_force",
    "longitudinal_force",
    "rolling_resistance_moment",
    "contact_force",
    "moment_on_vehicle",
    "wheel_bearing_axial_load",
    "camber",
)


def same_to_rounding(a, b, scale, name):
    """Equal to a few units in the last place of the load scale (the kernels agree to rounding)."""
    assert np.allclose(a, b, rtol=1e-13, atol=1e-13 * scale), name


def check_against_reference(castor_fields: dict, swivel, result, index, fn, fr):
    design = {
        name: float(np.broadcast_to(value, result.lateral_force.shape)[index]) for name, value in castor_fields.items()
    }
    ref = point_loads(
        **design,
        swivel=float(np.broadcast_to(swivel, result.lateral_force.shape)[index]),
        normal_force=fn,
        rolling_resistance=fr,
    )
    for name in FIELDS:
        assert np.allclose(getattr(result, name)[index], ref[name], rtol=1e-9, atol=1e-9 * fn), name


def test_a_dense_swivel_circle_in_one_request():
    """40 000 swivel angles in one 1-D request (larger than one block)."""
    castor = Castor.preset("reference-treadmill")
    swivel = np.linspace(-np.pi, np.pi, 40_000, endpoint=False)
    whole = castor.loads(swivel, 60.0, 0.025)
    assert whole.lateral_force.shape == (40_000,)
    for start in (0, 16_000, 39_000):  # the same states, asked in small pieces
        piece = castor.loads(swivel[start : start + 1000], 60.0, 0.025)
        for name in FIELDS:
            same_to_rounding(getattr(whole, name)[start : start + 1000], getattr(piece, name), 60.0, name)
    for index in (0, 12_345, 39_999):
        check_against_reference(castor.as_dict(), swivel, whole, (index,), 60.0, 0.025)


@pytest.mark.parametrize("leading", [1, 2])
def test_a_design_sweep_times_a_dense_circle(leading):
    """Designs along a short leading axis, 20 000 swivels along the other (several blocks)."""
    cant = np.array([0.05, 0.2])[:leading, None]
    castor = Castor.preset("reference-treadmill").replace(cant=cant, trail=np.full((leading, 1), 0.05))
    swivel = np.linspace(-np.pi, np.pi, 20_000, endpoint=False)[None, :]  # leading length 1
    whole = castor.loads(swivel, 50.0, 0.02)
    assert whole.lateral_force.shape == (leading, 20_000)
    for row in range(leading):
        alone = castor.replace(cant=float(cant[row, 0]), trail=0.05).loads(swivel[0], 50.0, 0.02)
        for name in FIELDS:
            same_to_rounding(getattr(whole, name)[row], getattr(alone, name), 50.0, name)
        check_against_reference(castor.as_dict(), swivel, whole, (row, 7_777), 50.0, 0.02)


def test_kinematics_of_a_trail_sweep_at_one_swivel_angle():
    """Only the trail varies (not the axis): the shape still comes from the design."""
    trail = np.array([0.02, 0.05, 0.1])
    kin = Castor(cant=0.1, trail=trail).kinematics(0.8)
    assert kin.height.shape == (3,) and kin.C.shape == (3, 3)
    assert np.array_equal(kin.swivel, np.full(3, 0.8))
    for i, value in enumerate(trail):
        ref = point_geometry(0.1, 0.0, 0.0, 0.095, 0.175, value, 0.0, 0.8)
        assert kin.height[i] == pytest.approx(-ref["r_c"][2], abs=1e-15)
        assert np.allclose(kin.C[i] - kin.D[i], ref["r_c"], atol=1e-15)


def test_kinematics_reports_the_swivel_it_was_asked_for():
    swivel = np.linspace(-3.0, 3.0, 5)
    kin = Castor(cant=np.array([0.0, 0.1])[:, None]).kinematics(swivel)
    assert np.array_equal(kin.swivel, np.broadcast_to(swivel, (2, 5)))


def test_height_range_of_a_sweep_mixing_vertical_and_tilted_axes():
    """A vertical axis (constant height, reported at swivel 0) beside tilted ones: each design
    keeps its own extremes; the cant-only ones at -+90 deg (spec section 8)."""
    castor = Castor(cant=np.array([0.0, 0.1, -0.2]))
    sweep = castor.height_range()
    assert sweep.neutral_swivel[0] == 0.0 and sweep.max_swivel[0] == 0.0
    assert sweep.peak_to_peak[0] == pytest.approx(0.0, abs=1e-15)
    assert sweep.neutral_swivel[1:] == pytest.approx([-np.pi / 2, np.pi / 2], abs=1e-9)
    assert sweep.max_swivel[1:] == pytest.approx([np.pi / 2, -np.pi / 2], abs=1e-9)
    assert sweep.peak_to_peak[1:] == pytest.approx(2 * 0.05 * np.sin([0.1, 0.2]), abs=1e-15)
