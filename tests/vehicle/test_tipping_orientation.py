"""Tipping at rest with the castors pointing anywhere: a support triangle written here, and the balance.

For three wheels the chair tips where the line through its center of mass along gravity leaves the
triangle of the contact points; a vertical-axis castor's contact point trails its mount by the trail,
``D - e (cos s, sin s)``. That is written out here without castorlab's geometry or balance.
"""

import math

import numpy as np
import pytest

from castorlab.constants import GRAVITY
from castorlab.vehicle.chair import Chair
from castorlab.vehicle.equations import Motion, solve_balance
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.tipping import resting_limits, tipping_limits


def _three_wheeler():
    return Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, cant=0.0)


def _triangle_limits(chair, swivel):
    """Grade and cross-slope intervals (rad) at castor swivels ``swivel`` (array), by the support triangle."""
    half = float(chair.rear_axle.track_width) / 2
    xc, yc, zc = (float(v) for v in chair.center_of_mass)
    mount = chair.castors[0]
    trail = float(mount.castor.trail)
    cx, cy = float(mount.x) - trail * np.cos(swivel), float(mount.y) - trail * np.sin(swivel)
    vertices = [(0.0 * cx, half + 0 * cx), (0.0 * cx, -half + 0 * cx), (cx, cy)]

    def interval(along, across, level):
        # the triangle's extent along ``along`` on the line where ``across`` equals ``level``
        lo, hi = np.full(np.shape(cx), np.inf), np.full(np.shape(cx), -np.inf)
        for i in range(3):
            (a0, b0), (a1, b1) = (
                (vertices[i][along], vertices[i][across]),
                (vertices[(i + 1) % 3][along], vertices[(i + 1) % 3][across]),
            )
            with np.errstate(invalid="ignore", divide="ignore"):
                t = (level - b0) / (b1 - b0)
            point = a0 + t * (a1 - a0)
            hit = (t >= 0) & (t <= 1)
            lo, hi = np.where(hit, np.minimum(lo, point), lo), np.where(hit, np.maximum(hi, point), hi)
        return lo, hi

    x_lo, x_hi = interval(0, 1, yc)
    y_lo, y_hi = interval(1, 0, xc)
    # gravity along -(sin g, sin c, ...): the center of mass projects to (xc - zc tan g, yc - zc tan c)
    grade = np.stack([np.arctan((xc - x_hi) / zc), np.arctan((xc - x_lo) / zc)], axis=-1)
    cross = np.stack([np.arctan((yc - y_hi) / zc), np.arctan((yc - y_lo) / zc)], axis=-1)
    return grade, cross


def test_three_wheeler_trailing_and_worst_against_the_support_triangle():
    chair = _three_wheeler()
    result = resting_limits(chair)
    grade, cross = _triangle_limits(chair, np.array(0.0))
    np.testing.assert_allclose(result.grade_trailing, grade, rtol=1e-9)
    np.testing.assert_allclose(result.cross_slope_trailing, cross, rtol=1e-9)
    from scipy.optimize import minimize_scalar

    swivels = np.linspace(-math.pi, math.pi, 3601)

    def worst(pick, end, sign):
        # the least margin over the circle: a grid, then a bounded scalar search about its best point
        def margin(s):
            return sign * pick(_triangle_limits(chair, np.array(s)))[end]

        values = sign * pick(_triangle_limits(chair, swivels))[:, end]
        best = swivels[int(np.argmin(values))]
        found = minimize_scalar(
            margin, bounds=(best - 0.002, best + 0.002), method="bounded", options=dict(xatol=1e-13)
        )
        return sign * min(found.fun, values.min())

    def grade_of(x):
        return x[0]

    def cross_of(x):
        return x[1]

    np.testing.assert_allclose(result.grade, [worst(grade_of, 0, -1), worst(grade_of, 1, 1)], atol=1e-9)
    np.testing.assert_allclose(result.cross_slope, [worst(cross_of, 0, -1), worst(cross_of, 1, 1)], atol=1e-9)
    # a castor turned is worse than trailing for the forward tip and for both sideways tips
    assert result.grade[0] > result.grade_trailing[0]
    assert (
        result.cross_slope[0] > result.cross_slope_trailing[0]
        and result.cross_slope[1] < result.cross_slope_trailing[1]
    )
    # at each end's least stable swivel the triangle gives that very limit
    for end, _field in ((0, "grade"), (1, "grade")):
        at = _triangle_limits(chair, np.array(result.grade_swivel[end, 0]))[0][end]
        assert at == pytest.approx(result.grade[end], abs=1e-9)


def _normal(chair, swivel, gravity):
    body = Chair.of(chair, ndim=np.ndim(swivel) - 1)
    motion = Motion(
        speed=0.0,
        yaw_rate=0.0,
        gravity=gravity,
        handle=(0.0, 0.0, 0.0),
        push_direction=0.0,
        push_vertical=0.0,
        swivel=tuple(swivel),
        swivel_rate=None,
        slip=None,
        rolling_sign=np.sign,
    )
    result = solve_balance(body, motion, forward_acceleration=0.0, yaw_acceleration=0.0)
    return np.array([np.broadcast_to(n, np.shape(swivel)[1:]) for n in result.normal])


def _gravity(angle, field):
    s = math.sin(angle)
    along, across = (s, 0.0) if field == "grade" else (0.0, s)
    return (-GRAVITY * along, -GRAVITY * across, -GRAVITY * math.sqrt(1 - s * s))


@pytest.mark.parametrize("field", ["grade", "cross_slope"])
def test_four_wheeler_worst_orientation_by_the_balance(field):
    """At each worst limit the named wheel carries nothing; just inside it no sampled orientation lifts a wheel."""
    chair = Vehicle.preset("conventional-4-wheel")
    result = resting_limits(chair)
    limits, wheels, swivels = (
        getattr(result, field),
        getattr(result, f"{field}_wheel"),
        getattr(result, f"{field}_swivel"),
    )
    rng = np.random.default_rng(4)
    sample = rng.uniform(-math.pi, math.pi, size=(2, 400))
    weight = float(chair.mass) * GRAVITY
    for end in (0, 1):
        limit = float(limits[end])
        at = _normal(chair, swivels[end][:, None], _gravity(limit, field))[:, 0]
        assert abs(at[wheels[end]]) < 1e-6 * weight and np.all(at > -1e-6 * weight)
        inside = _normal(chair, sample, _gravity(0.999 * limit, field))
        assert np.all(inside > 0)
        trailing = float(getattr(result, f"{field}_trailing")[end])
        assert abs(limit) <= abs(trailing) + 1e-12


def test_tipping_limits_gives_the_resting_limits_when_asked():
    chair = _three_wheeler()
    assert tipping_limits(chair).resting is None
    both = tipping_limits(chair, resting=True)
    np.testing.assert_allclose(both.resting.grade, resting_limits(chair).grade, rtol=1e-12)
