"""Where and how far the cosine approximation is off (spec section 4), checked independently.

``cosine_difference`` reports the largest ``|F_t/F_n (full) - (cant cos + rake sin)(swivel)|``
over the swivel circle, the swivel angle where it occurs and the RMS over the circle. Here:

- the full model at the reported angle comes from the independent ten-unknown solve of
  :mod:`reference`, so the reported angle must reproduce the reported maximum, and no state
  on an independent grid may exceed it;
- the RMS is the integral ``sqrt(1/(2 pi) int diff^2 dswivel)``; the difference is smooth and
  periodic, so the trapezoidal rule on an independent 180-point grid is spectrally accurate;
- symmetry: mirroring a cant-only castor across the b2-b3 plane (x -> -x) keeps the swivel
  axis and maps the fork at ``swivel`` to ``pi - swivel``; t flips, so ``F_t`` and the cosine
  term both change sign and ``|difference|`` is the same at ``swivel`` and ``pi - swivel``
  (rolling resistance included): the maximum is attained at both;
- limits: without rolling resistance the error is third order in a small cant or rake, so a
  milliradian tilt leaves a difference below 1e-8 (the rake term of the approximation is
  needed for that); the cosine law itself is the small-cant limit of the full model.
"""

import numpy as np
import pytest
from reference import point_loads

from castorlab import Castor, cosine_difference, cosine_lateral_force

FR = 0.025  # spec section 4: the published comparison


def reference_difference(castor: Castor, swivel: float, rolling_resistance: float) -> float:
    """Full model (independent solve) minus cosine approximation, normalized by F_n."""
    design = castor.as_dict()
    full = point_loads(**design, swivel=swivel, normal_force=1.0, rolling_resistance=rolling_resistance)[
        "lateral_force"
    ]
    return full - (design["cant"] * np.cos(swivel) + design["rake"] * np.sin(swivel))


#: designs whose F_t is defined over the whole circle; the last two break every symmetry
DESIGNS = [
    dict(cant=0.05),
    dict(cant=0.1),
    dict(cant=0.15),
    dict(cant=0.2),
    dict(cant=-0.1),
    dict(cant=0.1, rake=0.05),
    dict(cant=0.08, rake=-0.04, bank=0.03, lateral_trail=0.01),
]


@pytest.mark.parametrize("changes", DESIGNS, ids=str)
def test_reported_angle_reproduces_the_reported_maximum(changes):
    castor = Castor.preset("reference-treadmill").replace(**changes)
    result = cosine_difference(castor, FR)
    at_max = reference_difference(castor, float(result.swivel_of_max), FR)
    assert abs(at_max) == pytest.approx(float(result.max_difference), rel=1e-9)
    # nothing on an independent grid (not the 0.1 deg one of cosine_difference) is larger
    grid = np.linspace(-np.pi, np.pi, 180, endpoint=False) + 0.37 * np.pi / 180
    others = np.abs([reference_difference(castor, x, FR) for x in grid])
    assert others.max() <= float(result.max_difference) * (1 + 1e-5)


@pytest.mark.parametrize("cant", [0.1, 0.2])
def test_the_maximum_sits_at_a_mirror_pair_and_not_at_minus_the_angle(cant):
    """Cant alone: |difference| is symmetric under swivel -> pi - swivel, not under -swivel."""
    castor = Castor.preset("reference-treadmill").replace(cant=cant)
    result = cosine_difference(castor, FR)
    angle, largest = float(result.swivel_of_max), float(result.max_difference)
    assert abs(reference_difference(castor, np.pi - angle, FR)) == pytest.approx(largest, rel=1e-9)
    # the published figures (0.0045, 0.0089) are not reached at -angle: that point is
    # a different orientation of the wheel, at least 5 % below the maximum
    assert abs(reference_difference(castor, -angle, FR)) < 0.95 * largest


@pytest.mark.parametrize("changes", DESIGNS, ids=str)
def test_rms_is_the_root_mean_square_over_the_circle(changes):
    castor = Castor.preset("reference-treadmill").replace(**changes)
    result = cosine_difference(castor, FR)
    grid = np.linspace(-np.pi, np.pi, 180, endpoint=False) + 0.21
    rms = np.sqrt(np.mean(np.square([reference_difference(castor, x, FR) for x in grid])))
    assert float(result.rms_difference) == pytest.approx(rms, rel=1e-9)


def test_design_and_rolling_resistance_sweeps_are_per_design():
    """A broadcast sweep equals one design at a time (max, rms and angle per entry)."""
    cants = np.array([0.05, 0.1, 0.2])
    rolling = np.array([[0.0], [FR]])
    sweep = cosine_difference(Castor.preset("reference-treadmill").replace(cant=cants), rolling)
    assert sweep.max_difference.shape == sweep.rms_difference.shape == sweep.swivel_of_max.shape == (2, 3)
    for i, fr in enumerate(rolling[:, 0]):
        for j, cant in enumerate(cants):
            one = cosine_difference(Castor.preset("reference-treadmill").replace(cant=cant), fr)
            assert sweep.max_difference[i, j] == pytest.approx(float(one.max_difference), rel=1e-12)
            assert sweep.rms_difference[i, j] == pytest.approx(float(one.rms_difference), rel=1e-12)
            castor = Castor.preset("reference-treadmill").replace(cant=cant)
            at_max = reference_difference(castor, float(sweep.swivel_of_max[i, j]), fr)
            assert abs(at_max) == pytest.approx(float(one.max_difference), rel=1e-9)


@pytest.mark.parametrize("angle", ["cant", "rake"])
def test_frictionless_milliradian_tilt_is_third_order_small(angle):
    """Default rolling resistance is none; the cosine law (with its rake term) is then exact
    to O(tilt^3): about 1e-9 for a milliradian, against a force of 1e-3."""
    castor = Castor.preset("reference-treadmill").replace(**{"cant": 0.0, angle: 1e-3})
    result = cosine_difference(castor)
    assert float(result.max_difference) < 1e-8
    assert float(result.rms_difference) < 1e-8


def test_cosine_law_is_the_small_cant_limit_of_the_full_model():
    """No rake given: F_t ~ cant F_n cos(swivel), also at +-90 deg where it vanishes."""
    swivel = np.linspace(-np.pi, np.pi, 73)
    cant, fn = 1e-3, 60.0
    full = np.array([point_loads(cant, 0.0, 0.0, 0.095, 0.175, 0.05, 0.0, x, fn, 0.0)["lateral_force"] for x in swivel])
    approx = cosine_lateral_force(cant, swivel, fn)
    assert np.max(np.abs(approx - full)) < 1e-6 * cant * fn
    # rake acts like a cant turned by 90 deg of swivel
    assert cosine_lateral_force(0.0, swivel + np.pi / 2, fn, rake=cant) == pytest.approx(approx, abs=1e-15)
