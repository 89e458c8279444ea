"""The towed castor's shimmy margin: closed forms written here, and the eigenvalues either side of it."""

import math

import numpy as np
import pytest

from castorlab import Castor
from castorlab.castor.shimmy import towed_castor_stability
from castorlab.castor.shimmy_margin import (
    ShimmyCoefficients,
    damping_limit,
    relaxation_length_limit,
    shimmy_coefficients,
    towed_shimmy_margin,
)
from castorlab.castor.tire import Tire
from castorlab.errors import ParameterError

VERTICAL = Castor.preset("reference-treadmill-vertical")
INERTIA = 0.0025
LOAD = 60.0


def _vertical_closed_forms(trail, tire, damping, top_speed, load=LOAD, inertia=INERTIA):
    """The vertical axis's margins from I s x^3 + (c s + I V) x^2 + (c V + k e) x + k V, derived by hand.

    Hurwitz: I c V^2 + (c^2 s - I k (s - e)) V + c s k e > 0. Linear in s: s < g(V) = I V (c V + k e) /
    (V (I k - c^2) - c k e), least at V* = k e / (sqrt(I k) - c), where g = e / (1 - c / sqrt(I k))^2.
    Quadratic in c: its positive root c(V) rises to sqrt(I k) (1 - sqrt(e / s)) at V = sqrt(s k e / I).
    """
    e, s = trail, tire.relaxation_length
    k = (e + tire.pneumatic_trail) * tire.cornering_coefficient * load
    q = math.sqrt(inertia * k)
    if damping == 0:
        longest = e
    elif damping >= q:
        longest = math.inf
    else:
        v = min(top_speed, k * e / (q - damping))
        denominator = v * (inertia * k - damping**2) - damping * k * e
        longest = math.inf if denominator <= 0 else inertia * v * (damping * v + k * e) / denominator
    if s <= e:
        needed = 0.0
    else:
        v = min(top_speed, math.sqrt(s * k * e / inertia))
        b = inertia * v * v + s * k * e
        needed = (-b + math.sqrt(b * b + 4 * s * v * v * inertia * k * (s - e))) / (2 * s * v)
    return longest, needed


@pytest.mark.parametrize("top_speed", [math.inf, 0.6, 1.5, 4.0])
@pytest.mark.parametrize("damping", [0.0, 0.004, 0.02, 0.05])
@pytest.mark.parametrize(
    "trail, pneumatic_trail, relaxation_length", [(0.05, 0.0, 0.08), (0.03, 0.004, 0.12), (0.06, 0.002, 0.04)]
)
def test_vertical_axis_margin_equals_the_closed_forms(top_speed, damping, trail, pneumatic_trail, relaxation_length):
    tire = Tire(relaxation_length=relaxation_length, pneumatic_trail=pneumatic_trail)
    margin = towed_shimmy_margin(
        VERTICAL.replace(trail=trail),
        normal_force=LOAD,
        tire=tire,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
        top_speed=top_speed,
    )
    longest, needed = _vertical_closed_forms(trail, tire, damping, top_speed)
    assert float(margin.max_relaxation_length) == pytest.approx(longest, rel=1e-9)
    assert float(margin.undamped_relaxation_length) == pytest.approx(trail, rel=1e-9)
    assert float(margin.required_damping) == pytest.approx(needed, rel=1e-9, abs=1e-15)
    assert bool(margin.stable) == (relaxation_length < longest)


def test_any_speed_damping_is_the_vertical_axis_limits_formula():
    tire = Tire(relaxation_length=0.08)
    margin = towed_shimmy_margin(VERTICAL, normal_force=LOAD, tire=tire, swivel_inertia=INERTIA)
    k = 0.05 * 6.0 * LOAD
    assert float(margin.required_damping) == pytest.approx(
        math.sqrt(INERTIA * k) * (1 - math.sqrt(0.05 / 0.08)), rel=1e-9
    )
    assert margin.sentence() == (
        "Shimmy-free at any speed while the tire's relaxation length is under 50 mm; "
        "with 80 mm it needs 0.0444 N m s/rad of swivel damping."
    )


def _max_real(castor, speeds, tire, damping, **kw):
    return towed_castor_stability(
        castor,
        speeds,
        normal_force=LOAD,
        tire=tire,
        swivel_inertia=kw.get("inertia", INERTIA),
        swivel_damping=damping,
        rolling_resistance=0.025,
    ).max_real


TILTED = [
    dict(cant=0.1),
    dict(cant=0.2),
    dict(rake=0.1),
    dict(rake=-0.1),
    dict(cant=0.15, rake=-0.1),
    dict(cant=0.1, rake=-0.15, bank=0.05),
]


@pytest.mark.parametrize("top_speed", [math.inf, 1.2])
@pytest.mark.parametrize("damping", [0.0, 0.015])
@pytest.mark.parametrize("design", TILTED)
def test_tilted_axis_margin_against_the_eigenvalues(design, damping, top_speed):
    """Just inside the margin every speed up to the top one is stable; just outside, the named speed shimmies."""
    castor = Castor.preset("reference-treadmill").replace(**design)
    tire = Tire(relaxation_length=0.08, pneumatic_trail=0.004)
    margin = towed_shimmy_margin(
        castor,
        normal_force=LOAD,
        tire=tire,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
        rolling_resistance=0.025,
        top_speed=top_speed,
    )
    speeds = np.geomspace(1e-3, min(top_speed, 100.0), 400)
    longest, at = float(margin.max_relaxation_length), float(margin.max_relaxation_length_speed)
    assert 0.01 < longest < 1.0
    assert np.all(_max_real(castor, speeds, tire.replace(relaxation_length=longest * (1 - 1e-6)), damping) < 0)
    probe = speeds if math.isnan(at) else np.array([at])  # undamped: every speed at once
    assert np.all(_max_real(castor, probe, tire.replace(relaxation_length=longest * (1 + 1e-6)), damping) > 0)
    needed, at = float(margin.required_damping), float(margin.required_damping_speed)
    assert 0 < needed < 1
    assert np.all(_max_real(castor, speeds, tire, needed * (1 + 1e-6)) < 0)
    assert np.all(_max_real(castor, np.array([at]), tire, needed * (1 - 1e-6)) > 0)
    assert bool(margin.stable) == bool(np.all(_max_real(castor, speeds, tire, damping) < 0))


def test_castor_with_mass_and_arrays_broadcast():
    heavy = Castor.preset("reference-treadmill", with_mass=True).replace(cant=np.array([0.0, 0.1, 0.2]))
    tire = Tire(relaxation_length=np.array([[0.03], [0.09]]))
    margin = towed_shimmy_margin(heavy, normal_force=LOAD, tire=tire, swivel_inertia=None, top_speed=3.0)
    assert margin.required_damping.shape == (2, 3)
    assert np.all(margin.required_damping[0] == 0) and np.all(margin.required_damping[1] > 0)
    for j, cant in enumerate((0.0, 0.1, 0.2)):
        one = towed_shimmy_margin(
            heavy.replace(cant=cant),
            normal_force=LOAD,
            tire=Tire(relaxation_length=0.09),
            swivel_inertia=None,
            top_speed=3.0,
        )
        assert float(one.required_damping) == pytest.approx(margin.required_damping[1, j], rel=1e-12)
    assert margin.sentence((1, 2)).startswith("Shimmy-free at every speed up to 3 m/s while")


def test_coefficients_do_not_depend_on_the_relaxation_length():
    castor = Castor.preset("reference-treadmill").replace(cant=0.15, rake=-0.1)
    a, b = (
        shimmy_coefficients(castor, normal_force=LOAD, tire=Tire(relaxation_length=s), swivel_inertia=INERTIA)
        for s in (0.01, 0.2)
    )
    for name in ("swivel_stiffness", "slip_stiffness", "p", "q", "a"):
        assert float(getattr(a, name)) == pytest.approx(float(getattr(b, name)), rel=1e-9)


def test_a_diverging_castor_has_no_margin():
    # K_a p < K_d a: the moment turns the castor away faster than the tire can bring it back
    k = ShimmyCoefficients(
        inertia=np.array(INERTIA),
        swivel_stiffness=np.array(30.0),
        slip_stiffness=np.array(20.0),
        rate_stiffness=np.array(0.0),
        p=np.array(1.0),
        q=np.array(0.05),
        a=np.array(1.0),
    )
    assert float(relaxation_length_limit(k, 0.01, math.inf)[0]) == 0.0
    assert float(damping_limit(k, 0.08, math.inf)[0]) == math.inf


def test_top_speed_is_checked():
    with pytest.raises(ParameterError, match="top_speed"):
        towed_shimmy_margin(
            VERTICAL, normal_force=LOAD, tire=Tire(relaxation_length=0.08), swivel_inertia=INERTIA, top_speed=0.0
        )


def test_a_castor_that_gravity_turns_away_is_limited_at_a_crawl():
    # negative rake: K_d > 0; with heavy damping the tire's spring K_a q / s must beat K_d at a crawl
    castor = Castor.preset("reference-treadmill").replace(rake=-0.3)
    tire = Tire(relaxation_length=0.08)
    margin = towed_shimmy_margin(castor, normal_force=LOAD, tire=tire, swivel_inertia=INERTIA, swivel_damping=0.3)
    k = shimmy_coefficients(castor, normal_force=LOAD, tire=tire, swivel_inertia=INERTIA)
    longest = float(margin.max_relaxation_length)
    assert longest == pytest.approx(float(k.slip_stiffness * k.q / k.swivel_stiffness), rel=1e-12)
    assert float(margin.max_relaxation_length_speed) == 0.0
    speeds = np.geomspace(1e-3, 100, 400)
    inside = towed_castor_stability(
        castor,
        speeds,
        normal_force=LOAD,
        tire=tire.replace(relaxation_length=0.99 * longest),
        swivel_inertia=INERTIA,
        swivel_damping=0.3,
    )
    outside = towed_castor_stability(
        castor,
        1e-3,
        normal_force=LOAD,
        tire=tire.replace(relaxation_length=1.01 * longest),
        swivel_inertia=INERTIA,
        swivel_damping=0.3,
    )
    assert np.all(inside.stable) and not outside.stable
    # and with a tire that lags more than that, no damping is enough
    lagging = towed_shimmy_margin(
        castor, normal_force=LOAD, tire=tire.replace(relaxation_length=1.01 * longest), swivel_inertia=INERTIA
    )
    assert float(lagging.required_damping) == math.inf
    assert "no swivel damping is enough" in lagging.sentence()
