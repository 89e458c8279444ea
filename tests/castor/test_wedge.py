"""The wedge adapter's geometry (castorlab.castor.wedge), checked from several sides."""

import math
import subprocess
import sys

import numpy as np
import pytest
from castor_frames import geometry
from hypothesis import given
from hypothesis import strategies as st

from castorlab import Castor, Wedge, wedge, wedge_from_angle, wedge_rotation
from castorlab.errors import ParameterError, ParameterTypeError

angles = st.floats(-1.5, 1.5)


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def normal_from(wedge_angle, thick_side):
    """The bottom face's normal rebuilt from the two numbers: b3 tilted by the wedge angle
    toward the thick side (a rotation about the horizontal axis b3 x thick-side direction)."""
    toward = np.array([math.cos(thick_side), math.sin(thick_side), 0.0])
    hinge = np.cross([0.0, 0.0, 1.0], toward)  # right-hand rotation about it tips b3 toward `toward`
    k = np.array([[0, -hinge[2], hinge[1]], [hinge[2], 0, -hinge[0]], [-hinge[1], hinge[0], 0]])
    rotation = np.eye(3) + math.sin(wedge_angle) * k + (1 - math.cos(wedge_angle)) * k @ k
    return rotation @ np.array([0.0, 0.0, 1.0])


@given(cant=angles, rake=angles)
def test_bottom_normal_rebuilt_from_angle_and_direction_is_the_swivel_axis(cant, rake):
    w_spec = rx(cant) @ ry(rake) @ np.array([0.0, 0.0, 1.0])  # spec: w = Rx(cant) Ry(rake) b3
    result = wedge(cant, rake)
    assert np.abs(normal_from(result.wedge_angle, result.thick_side) - w_spec).max() < 1e-12
    assert np.abs(result.axis - w_spec).max() < 1e-15
    # the project's one frame kernel agrees
    g = geometry(Castor(cant=cant, rake=rake), 0.0)
    assert np.abs(np.array(g.w, dtype=float) - result.axis).max() < 1e-15


@given(cant=angles, rake=angles)
def test_angle_between_faces_and_round_trip(cant, rake):
    result = wedge(cant, rake)
    assert 0.0 <= result.wedge_angle < math.pi / 2
    assert math.cos(result.wedge_angle) == pytest.approx(math.cos(cant) * math.cos(rake), abs=1e-15)
    assert -math.pi < result.thick_side <= math.pi
    back = wedge_from_angle(result.wedge_angle, result.thick_side)
    assert back.cant == pytest.approx(cant, abs=1e-12)
    assert back.rake == pytest.approx(rake, abs=1e-12)
    turned = wedge_rotation(result.wedge_angle, cant, rake, tolerance=1e-12)
    assert turned.thick_side == pytest.approx(result.thick_side, abs=1e-12)
    assert turned.cant == pytest.approx(cant, abs=1e-12) and turned.rake == pytest.approx(rake, abs=1e-12)


@given(cant=st.floats(-0.5, 0.5), rake=st.floats(-0.5, 0.5))
def test_thick_side_is_where_a_disc_is_thickest(cant, rake):
    """From the solid's side: a disc cut by the plane normal to w is thickest at thick_side,
    and thicker there than at the thin side by diameter * tan(wedge_angle)."""
    result = wedge(cant, rake)
    w = result.axis
    phi = np.linspace(-np.pi, np.pi, 200001)
    radius, center_thickness = 0.05, 0.01
    # bottom plane through (0, 0, -center_thickness), normal w: w . (p - p0) = 0
    thickness = center_thickness + radius * (w[0] * np.cos(phi) + w[1] * np.sin(phi)) / w[2]
    if result.wedge_angle > 1e-3:
        assert abs(math.remainder(phi[np.argmax(thickness)] - result.thick_side, 2 * math.pi)) < 1e-4
    rise = thickness.max() - thickness.min()
    assert rise == pytest.approx(float(result.thickness_rise(2 * radius)), rel=1e-8, abs=1e-15)


def test_published_wedges_and_signs():
    # positive cant tilts the top of the axis to the right (-b2): thick side on the right
    assert wedge(0.1).wedge_angle == pytest.approx(0.1, abs=1e-15)
    assert wedge(0.1).thick_side == pytest.approx(-math.pi / 2, abs=1e-15)
    assert wedge(-0.1).thick_side == pytest.approx(math.pi / 2, abs=1e-15)
    # positive rake tilts it forward: thick side at the front
    assert wedge(0.0, 0.1).thick_side == 0.0 and wedge(0.0, -0.1).thick_side == pytest.approx(math.pi)
    assert wedge(0.0, -0.0).thick_side == 0.0 and wedge(-0.0, -0.0).thick_side == 0.0
    flat = wedge(0.0, 0.0)
    assert flat.wedge_angle == 0.0 and flat.thick_side == 0.0 and math.copysign(1, flat.thick_side) == 1
    assert list(flat.axis) == [0.0, 0.0, 1.0]


@given(cant=angles, rake=angles)
def test_mirror_symmetries(cant, rake):
    base = wedge(cant, rake)
    mirror_lr = wedge(-cant, rake)  # mirror in the b1-b3 plane
    mirror_fb = wedge(cant, -rake)  # mirror in the b2-b3 plane
    assert mirror_lr.wedge_angle == base.wedge_angle == mirror_fb.wedge_angle
    if base.wedge_angle > 1e-9:
        assert math.remainder(mirror_lr.thick_side + base.thick_side, 2 * math.pi) == pytest.approx(0, abs=1e-12)
        assert math.remainder(mirror_fb.thick_side - (math.pi - base.thick_side), 2 * math.pi) == pytest.approx(
            0, abs=1e-12
        )


@pytest.mark.parametrize("tilt", [1e-2, 1e-3, 1e-4])
def test_small_angle_limit(tilt):
    """For small tilts the wedge angle is the length of (cant, rake), to third order."""
    cant, rake = 0.6 * tilt, -0.8 * tilt
    result = wedge(cant, rake)
    assert abs(result.wedge_angle - tilt) < 0.5 * tilt**3
    assert result.thick_side == pytest.approx(math.atan2(-cant, rake), abs=2 * tilt**2)
    turned = wedge_from_angle(tilt, np.radians(np.arange(-180, 180, 15)))
    alpha = turned.thick_side + math.pi / 2  # turn from the pure-cant orientation
    assert np.abs(turned.cant - tilt * np.cos(alpha)).max() < tilt**3
    assert np.abs(turned.rake - tilt * np.sin(alpha)).max() < tilt**3


def test_one_wedge_turned_the_papers_trick():
    theta = 0.1
    alpha = np.radians(np.arange(-180, 181, 5.0))
    turned = wedge(theta).rotated(alpha)
    np.testing.assert_allclose(np.tan(turned.cant), math.tan(theta) * np.cos(alpha), atol=1e-15)
    np.testing.assert_allclose(np.sin(turned.rake), math.sin(theta) * np.sin(alpha), atol=1e-15)
    np.testing.assert_allclose(turned.wedge_angle, theta, atol=1e-15)
    quarter = wedge(theta).rotated(math.pi / 2)
    assert (quarter.cant, quarter.rake) == (pytest.approx(0, abs=1e-16), pytest.approx(theta, abs=1e-15))
    half = wedge(theta).rotated(math.pi)
    assert half.cant == pytest.approx(-theta, abs=1e-15) and half.thick_side == pytest.approx(math.pi / 2)
    # and back: which turn of that wedge gives cant 0.05 with the right rake
    target = wedge_from_angle(theta, -math.pi / 3)
    turn = wedge(theta).rotation_to(target.cant, target.rake)
    assert turn == pytest.approx(math.pi / 6, abs=1e-12)


def test_unreachable_pair_is_a_clear_error():
    with pytest.raises(ParameterError) as info:
        wedge_rotation(0.1, cant=0.2, rake=0.05)
    text = str(info.value)
    assert "cant = 0.2, rake = 0.05 need a wedge angle of 0.206" in text
    assert "wedge_angle = 0.1 (5.73 deg)" in text and "cos(cant) cos(rake) = cos(wedge_angle)" in text
    with pytest.raises(ParameterError, match=r"at 1 of 3 entries"):
        wedge_rotation(0.1, cant=np.array([0.1, 0.0, 0.3]), rake=np.array([0.0, 0.1, 0.0]))
    # inside the tolerance it turns the wedge and reports what it gives
    near = wedge_rotation(0.1, cant=0.1 + 5e-4, rake=0.0)
    assert near.cant == pytest.approx(0.1, abs=1e-15)
    with pytest.raises(ParameterError, match="need a wedge angle"):
        wedge_rotation(0.1, cant=0.1 + 5e-4, rake=0.0, tolerance=1e-4)


def test_broadcasting_and_validation():
    result = wedge(np.array([0.0, 0.1, 0.2])[:, None], np.array([0.0, 0.05]))
    assert result.wedge_angle.shape == (3, 2) and result.axis.shape == (3, 2, 3) and result.shape == (3, 2)
    assert result.cant.shape == (3, 2)
    assert set(result.columns()) >= {"axis_x", "axis_y", "axis_z", "wedge_angle", "thick_side"}
    assert isinstance(wedge(0.1), Wedge) and isinstance(wedge(0.1).wedge_angle, float)
    with pytest.raises(ParameterError, match=r"cant = 1.6 is not allowed; cant must be a finite angle"):
        wedge(1.6)
    with pytest.raises(ParameterError, match=r"wedge_angle = -0.1 is not allowed.*0 <= value < pi/2"):
        wedge_from_angle(-0.1, 0.0)
    with pytest.raises(ParameterTypeError):
        wedge("0.1")
    with pytest.raises(ParameterError, match=r"cant \(3,\) and rake \(2,\) do not broadcast"):
        wedge(np.zeros(3), np.zeros(2))
    with pytest.raises(ParameterError, match="diameter"):
        wedge(0.1).thickness_rise(0.0)


def test_summary_rows():
    rows = wedge(0.1, 0.05).summary_rows()
    assert all(
        isinstance(label, str) and isinstance(value, float) and unit in ("rad", "deg") for label, value, unit in rows
    )
    table = {(label, unit): value for label, value, unit in rows}
    assert table[("wedge: wedge angle", "rad")] == pytest.approx(math.acos(math.cos(0.1) * math.cos(0.05)))
    assert table[("wedge: cant", "deg")] == pytest.approx(math.degrees(0.1))
    with pytest.raises(ParameterError, match="needs one wedge"):
        wedge(np.array([0.1, 0.2])).summary_rows()


def test_core_wedge_needs_no_cad_or_plotting():
    code = (
        "import sys\n"
        "for name in ('build123d', 'OCP', 'matplotlib'):\n    sys.modules[name] = None\n"
        "import castorlab\nprint(round(float(castorlab.wedge(0.1, 0.1).wedge_angle), 6))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "0.141303"
