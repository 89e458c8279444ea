"""Kinematics: frames, the height of D, neutral orientation, virtual work."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from strategies import designs

from castorlab import Castor, UndefinedStateError


@given(design=designs, swivel=st.floats(-3.15, 3.15))
def test_unit_vectors_are_orthonormal_where_the_spec_says(design, swivel):
    kin = Castor(**design).kinematics(swivel)
    for name in ("w", "s", "l", "t", "f1", "f2"):
        assert np.linalg.norm(getattr(kin, name)) == pytest.approx(1.0, abs=1e-12)
    assert kin.l @ kin.f1 > 0  # the wheel trails
    assert kin.l @ kin.s == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(kin.t, np.cross(kin.l, kin.n), atol=1e-12)
    # C is the lowest point of the rim (the circle of radius r_w about A, normal to s), and it
    # touches the ground: every rim point lies at or above it
    assert np.linalg.norm(kin.C - kin.A) == pytest.approx(design["wheel_radius"], rel=1e-12)
    assert (kin.C - kin.A) @ kin.s == pytest.approx(0.0, abs=1e-12)
    radial = (kin.C - kin.A) / design["wheel_radius"]
    theta = np.linspace(0, 2 * np.pi, 361)[:, None]
    rim = kin.A + design["wheel_radius"] * (np.cos(theta) * radial + np.sin(theta) * np.cross(kin.s, radial))
    assert rim[:, 2].min() >= kin.C[2] - 1e-12 and kin.C[2] == pytest.approx(0.0, abs=1e-12)
    # camber: the wheel plane leans from the normal by the angle between n and the spoke C -> A,
    # toward the side s points up to
    spoke = (kin.A - kin.C) / design["wheel_radius"]
    assert np.arccos(np.clip(spoke @ kin.n, -1, 1)) == pytest.approx(abs(kin.camber), abs=1e-7)
    assert np.sign(kin.camber) == np.sign(kin.s @ kin.n) or abs(kin.camber) < 1e-12


def test_swivel_axis_sign_convention():
    kin = Castor(cant=0.2).kinematics(0.0)
    assert kin.w[1] < 0  # positive cant tilts the top of the axis toward the right (-b2)
    kin = Castor(rake=0.2).kinematics(0.0)
    assert kin.w[0] > 0  # positive rake tilts it forward


def test_height_peak_to_peak_of_reference_castor_is_about_10_mm():
    assert round(Castor.preset("reference-treadmill").height_range().peak_to_peak * 1000) == 10


@given(design=designs)
def test_neutral_swivel_is_the_lowest_point(design):
    castor = Castor(**design)
    rng = castor.height_range()
    grid = castor.kinematics(np.linspace(-np.pi, np.pi, 2001)).height
    assert rng.min_height <= grid.min() + 1e-12
    assert rng.max_height >= grid.max() - 1e-12
    assert castor.kinematics(rng.neutral_swivel).height == pytest.approx(rng.min_height, abs=1e-15)
    assert castor.kinematics(rng.max_swivel).height == pytest.approx(rng.max_height, abs=1e-15)


def test_height_range_broadcasts_over_designs():
    castor = Castor(cant=np.array([0.0, 0.1, 0.2]), trail=np.array([[0.03], [0.05]]))
    rng = castor.height_range()
    assert rng.peak_to_peak.shape == (2, 3)
    assert rng.peak_to_peak[:, 0] == pytest.approx([0, 0], abs=1e-15)  # vertical axis: constant
    # small cant: peak to peak about 2 * trail * sin(cant)
    assert rng.peak_to_peak[1, 1] == pytest.approx(2 * 0.05 * np.sin(0.1), rel=0.02)


@given(design=designs, swivel=st.floats(-3.1, 3.1), fn=st.floats(1.0, 1000.0))
def test_virtual_work_from_kinematics_alone(design, swivel, fn):
    """With f_r = 0, F_t (t . dC/ds) = F_n dh/ds: the lateral force from the energy."""
    castor = Castor(**design)
    loads = castor.loads(swivel, fn, 0.0, on_undefined="nan")
    assume(not loads.undefined)
    h = 1e-6
    ahead, behind = castor.kinematics(swivel + h), castor.kinematics(swivel - h)
    dheight = (ahead.height - behind.height) / (2 * h)
    dcontact = ((ahead.C - ahead.D) - (behind.C - behind.D)) / (2 * h)
    lateral_travel = castor.kinematics(swivel).t @ dcontact
    assume(abs(lateral_travel) > 2e-3)
    assert loads.lateral_force == pytest.approx(fn * dheight / lateral_travel, rel=1e-5, abs=1e-6 * fn)


def test_flat_wheel_is_flagged_not_returned():
    # at swivel 0 and no rake, s = (0, cos(cant + bank), sin(cant + bank)): flat at pi/2
    castor = Castor(cant=0.8, bank=np.pi / 2 - 0.8)
    kin = castor.kinematics(np.array([0.0, 1.0]))
    assert kin.undefined.tolist() == [True, False]
    assert np.isnan(kin.height[0]) and np.isfinite(kin.height[1])
    with pytest.raises(UndefinedStateError, match="wheel plane is parallel to the ground"):
        castor.loads(0.0, 10.0)
