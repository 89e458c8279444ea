"""Designing a castor against shimmy (castorlab.castor.shimmy_design): the vertical axis's closed
forms against the eigenvalues, the chart, the required damping."""

import numpy as np
import pytest

from castorlab import Castor
from castorlab.castor.shimmy import towed_castor_stability
from castorlab.castor.shimmy_design import required_damping, shimmy_chart, vertical_axis_limits
from castorlab.castor.tire import Tire

VERTICAL = Castor.preset("reference-treadmill-vertical")
SOFT = Tire(relaxation_length=0.08, pneumatic_trail=0.005)  # longer than the 0.05 m trail: can shimmy
INERTIA = 0.002
LOAD = 60.0


def test_vertical_axis_critical_speeds_and_required_damping():
    damping = 0.02
    limits = vertical_axis_limits(0.05, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=damping)
    low, high = float(limits.lower_critical_speed), float(limits.upper_critical_speed)
    assert 0 < low < high
    # at the critical speeds a pair of eigenvalues sits on the imaginary axis
    for speed in (low, high):
        result = towed_castor_stability(
            VERTICAL, speed, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=damping
        )
        assert abs(result.max_real) < 1e-9 * np.abs(result.eigenvalues).max()
    inside = towed_castor_stability(
        VERTICAL, np.sqrt(low * high), normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=damping
    )
    outside = towed_castor_stability(
        VERTICAL,
        np.array([low / 2, 2 * high]),
        normal_force=LOAD,
        tire=SOFT,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
    )
    assert not inside.stable and inside.frequency > 0 and np.all(outside.stable)
    # the closed-form damping, and the bisection over speeds that only uses eigenvalues, agree
    needed = float(limits.required_damping)
    k = 0.055 * SOFT.cornering_coefficient * LOAD
    assert needed == pytest.approx(np.sqrt(INERTIA * k) * (1 - np.sqrt(0.05 / 0.08)), rel=1e-12)
    found = required_damping(
        VERTICAL,
        normal_force=LOAD,
        tire=SOFT,
        swivel_inertia=INERTIA,
        speeds=np.geomspace(0.01, 100, 600),
        tolerance=1e-9,
    )
    assert found == pytest.approx(needed, rel=1e-3)  # the speed grid only brackets the worst speed
    just_enough = vertical_axis_limits(
        0.05, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=needed * 1.001
    )
    assert np.isnan(just_enough.lower_critical_speed)


def test_without_damping_a_trail_longer_than_the_relaxation_length_is_stable_at_every_speed():
    speeds = np.geomspace(0.05, 50, 30)
    for trail, stable in ((0.07, False), (0.09, True)):
        result = towed_castor_stability(
            VERTICAL.replace(trail=trail), speeds, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA
        )
        assert np.all(result.stable == stable)
    assert (
        float(vertical_axis_limits(0.09, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA).required_damping) == 0.0
    )


def test_cant_and_rake_move_the_boundary():
    # explained in docs/shimmy.md: positive rake shortens the ground trail, negative rake lengthens it
    base = dict(normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA)
    needed = {rake: float(required_damping(VERTICAL.replace(rake=rake), **base)) for rake in (-0.1, 0.0, 0.1)}
    assert needed[-0.1] < needed[0.0] < needed[0.1]
    canted = float(required_damping(VERTICAL.replace(cant=0.2), **base))
    assert canted > needed[0.0]
    mirrored = towed_castor_stability(VERTICAL.replace(cant=np.array([0.15, -0.15])), 1.0, **base)
    assert mirrored.max_real[0] == pytest.approx(mirrored.max_real[1], rel=1e-9)


def test_chart_is_one_batched_call_equal_to_pointwise_calls():
    trails, speeds = np.array([0.03, 0.06, 0.1]), np.array([0.5, 2.0])
    chart = shimmy_chart(
        VERTICAL, trails, speeds, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=0.01
    )
    assert chart.max_real.shape == (3, 2)
    for i, trail in enumerate(trails):
        for j, speed in enumerate(speeds):
            point = towed_castor_stability(
                VERTICAL.replace(trail=trail),
                speed,
                normal_force=LOAD,
                tire=SOFT,
                swivel_inertia=INERTIA,
                swivel_damping=0.01,
            )
            assert chart.max_real[i, j] == pytest.approx(point.max_real, rel=1e-12)


def test_required_damping_is_relative_and_takes_tire_arrays():
    # a light castor on a light load needs little damping: the bisection is relative, not absolute
    tiny = required_damping(
        VERTICAL, normal_force=0.01, tire=SOFT, swivel_inertia=1e-6, tolerance=1e-6, speeds=np.geomspace(0.01, 100, 400)
    )
    exact = float(vertical_axis_limits(0.05, normal_force=0.01, tire=SOFT, swivel_inertia=1e-6).required_damping)
    assert exact < 1e-4
    assert tiny == pytest.approx(exact, rel=2e-3)
    both = required_damping(
        VERTICAL, normal_force=LOAD, tire=SOFT.replace(relaxation_length=[0.04, 0.08]), swivel_inertia=INERTIA
    )
    assert both.shape == (2,) and both[0] == 0.0 and both[1] > 0
