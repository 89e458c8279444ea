"""Start-up metrics from rest, the neutral orientation and the mirror."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from strategies import DESIGN

from castorlab.castor.design import Castor
from castorlab.errors import ParameterError, ParameterTypeError
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.startup import (
    START_ORIENTATIONS,
    TRAILING_TOLERANCE,
    StartUp,
    mirror_vehicle,
    neutral_map,
    run_startups,
    startup_metrics,
)
from castorlab.vehicle.steady import steady_state

CHAIR = Vehicle.preset("proof-of-concept-3-wheel")
REFERENCE = Castor.preset("reference-treadmill")


def _canted(rake=0.0, bank=0.0, vehicle=CHAIR):
    """The chair with the castor's rake and bank set and the cant re-zeroed for straight pushing."""
    base = vehicle.with_castor(0, rake=rake, bank=bank)
    return base.with_castor(0, cant=float(zero_moment_cant(base).cant))


# ---------------------------------------------------------------------- the neutral orientation
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.fixed_dictionaries(DESIGN))
def test_neutral_orientation_is_the_independently_minimized_height_of_D(design):
    """height_range's neutral orientation against a brute-force minimization of D's height."""
    from scipy.optimize import minimize_scalar

    castor = Castor(**design)
    grid = np.linspace(-math.pi, math.pi, 3601)
    heights = castor.kinematics(grid).height
    assume(np.all(np.isfinite(heights)))
    assume(np.ptp(heights) > 1e-9)  # a castor of constant height has no neutral orientation
    k = int(np.argmin(heights))
    step = grid[1] - grid[0]
    best = minimize_scalar(
        lambda a: float(castor.kinematics(a).height),
        bounds=(grid[k] - step, grid[k] + step),
        method="bounded",
        options=dict(xatol=1e-12),
    )
    independent = min(float(best.fun), float(heights[k]))
    found = castor.height_range()
    at_neutral = float(castor.kinematics(found.neutral_swivel).height)
    assert at_neutral == pytest.approx(float(found.min_height), abs=1e-12)
    assert at_neutral <= independent + 1e-12
    assert at_neutral == pytest.approx(independent, abs=1e-10)
    apart = abs(math.remainder(float(found.neutral_swivel) - float(best.x), 2 * math.pi))
    if apart > 1e-4:  # two separate minima: only a tie may put them apart
        assert float(castor.kinematics(best.x).height) == pytest.approx(at_neutral, abs=1e-9)


@pytest.mark.parametrize(
    "cant, rake, bank",
    [
        (0.05, 0.0, 0.0),
        (0.05, 0.05, 0.0),
        (0.03, 0.04, 0.08),
        (0.04, 0.02, -0.1),
        (-0.05, 0.03, 0.05),
        (0.02, -0.04, 0.1),
    ],
)
def test_neutral_orientation_follows_the_first_harmonic_of_the_height(cant, rake, bank):
    """An independent formulation for small tilts: D's height is ``A sin(swivel) - B cos(swivel)`` with
    ``A = trail cant - r_w bank rake`` (the trail's tilt and the bank's camber) and
    ``B = trail rake + r_w bank cant``, lowest at ``atan2(-A, B)``, peak to peak ``2 hypot(A, B)``."""
    castor = REFERENCE.replace(cant=cant, rake=rake, bank=bank)
    trail, radius = float(castor.trail), float(castor.wheel_radius)
    a = trail * cant - radius * bank * rake
    b = trail * rake + radius * bank * cant
    found = neutral_map(castor, [rake], [bank])
    assert math.degrees(abs(math.remainder(float(found.neutral_swivel[0, 0]) - math.atan2(-a, b), 2 * math.pi))) < 3
    assert float(found.height_change[0, 0]) == pytest.approx(2 * math.hypot(a, b), rel=0.03)


def test_rake_equal_to_the_cant_turns_the_rest_position_to_minus_45_degrees():
    """The observation: cant alone rests at -90 deg; a rake equal to the cant at about -45 deg,
    with a larger height change of D."""
    found = neutral_map(REFERENCE, [0.0, 0.1], [0.0])
    assert math.degrees(float(found.neutral_swivel[0, 0])) == pytest.approx(-90.0, abs=1e-6)
    assert math.degrees(float(found.neutral_swivel[1, 0])) == pytest.approx(-45.0, abs=1.0)
    assert found.height_change[1, 0] > 1.3 * found.height_change[0, 0]
    # the straight-line lateral force hardly changes (about 1 %)
    forces = REFERENCE.replace(rake=np.array([0.0, 0.1])).loads(0.0, 60.0, 0.025).lateral_force
    assert forces[1] == pytest.approx(forces[0], rel=0.02)


def test_neutral_map_is_height_range_on_a_grid():
    rakes, banks = np.array([-0.1, 0.0, 0.2]), np.array([0.0, 0.15])
    found = neutral_map(REFERENCE, rakes, banks)
    assert found.neutral_swivel.shape == found.height_change.shape == (3, 2)
    for i, rake in enumerate(rakes):
        for j, bank in enumerate(banks):
            single = REFERENCE.replace(rake=rake, bank=bank).height_range()
            assert found.neutral_swivel[i, j] == pytest.approx(float(single.neutral_swivel), abs=1e-12)
            assert found.height_change[i, j] == pytest.approx(float(single.peak_to_peak), abs=1e-15)
    with pytest.raises(ParameterError, match="single castor"):
        neutral_map(REFERENCE.replace(cant=np.array([0.1, 0.2])), rakes, banks)
    with pytest.raises(ParameterError, match="rakes"):
        neutral_map(REFERENCE, [2.0], banks)


# ---------------------------------------------------------------------- the metrics on a made-up run
def _run(swivel, heading=None, free_moment=None, speed=None, y=None, time=None):
    time = np.linspace(0.0, 10.0, 101) if time is None else time
    n = time.size
    return SimpleNamespace(
        time=time,
        speed=np.full(n, 1.0) if speed is None else speed,
        heading=np.zeros(n) if heading is None else heading,
        free_moment=np.zeros(n) if free_moment is None else free_moment,
        y=np.zeros(n) if y is None else y,
        swivel=np.asarray(swivel, dtype=float).reshape(n, 1),
        energy=SimpleNamespace(push_work=np.linspace(0.0, 50.0, n), free_moment_work=np.zeros(n)),
    )


def test_metrics_of_a_known_run():
    """Window, excursion, impulse, trailing and work on a run whose answers are known by hand."""
    vehicle = CHAIR.with_castor(0, cant=0.0)
    time = np.linspace(0.0, 10.0, 101)
    swivel = np.where(time < 3.0, 0.5, 0.0)  # trails from t = 3 s on
    swivel[time == 5.0] = 2 * TRAILING_TOLERANCE  # ... but not for good until after 5 s
    heading = np.sin(time)
    moment = np.where(time <= 4.0, 2.0, 0.0)
    run = _run(swivel, heading=heading, free_moment=moment, y=-0.1 * time)
    metrics = startup_metrics(run, vehicle, StartUp(distance=8.0))
    # speed 1 m/s: the window of 8 m ends at t = 8 s
    assert metrics.complete and metrics.distance == pytest.approx(8.0) and metrics.time == pytest.approx(8.0)
    assert metrics.heading_excursion == pytest.approx(1.0, abs=1e-3)  # max |sin| within 8 s
    assert metrics.heading_change == pytest.approx(math.sin(8.0))
    assert metrics.lateral_offset == pytest.approx(0.8)
    assert metrics.peak_free_moment == 2.0
    assert metrics.free_moment_impulse == pytest.approx(2.0 * 4.0 + 0.5 * 2.0 * 0.1)  # the ramp between samples
    assert metrics.trailing_time == pytest.approx(5.1) and metrics.trailing_distance == pytest.approx(5.1)
    steady = steady_state(vehicle, StartUp().maneuver())
    assert metrics.extra_work == pytest.approx(40.0 - float(steady.push_force) * 8.0 - 0.5 * float(vehicle.mass))
    # never trailing at the window's end: infinite distance and time, a capped cost
    never = startup_metrics(_run(np.full(101, 0.5)), vehicle, StartUp(distance=8.0))
    assert math.isinf(never.trailing_distance) and math.isinf(never.trailing_time)
    assert never.cost(StartUp(metric="trailing_distance")) == pytest.approx(16.0)
    # a run shorter than the window
    short = startup_metrics(run, vehicle, StartUp(distance=20.0))
    assert not short.complete and short.distance == pytest.approx(10.0)


def test_startup_validation():
    with pytest.raises(ParameterError, match="caregiver = 'lazy'"):
        StartUp(caregiver="lazy")
    with pytest.raises(ParameterError, match="metric = 'swing'"):
        StartUp(metric="swing")
    with pytest.raises(ParameterError, match="start = 'sideways'"):
        StartUp(start="sideways")
    with pytest.raises(ParameterTypeError, match="start"):
        StartUp(start=True)
    with pytest.raises(ParameterError, match="distance"):
        StartUp(distance=0.0)
    with pytest.raises(ParameterError, match="speed"):
        StartUp(speed=0.0)
    assert StartUp(start=0.5).start == 0.5 and "30 deg" in StartUp(start=math.radians(30)).label
    with pytest.raises(ParameterTypeError, match="vehicles"):
        run_startups([CHAIR, "chair"])


# ---------------------------------------------------------------------- simulated start-ups
@pytest.fixture(scope="module")
def three_chairs():
    chairs = (CHAIR.with_castor(0, cant=0.0), _canted(), _canted(rake=0.125, bank=-0.02))
    return chairs, run_startups(chairs), run_startups(chairs, StartUp(caregiver="holds-heading"))


def test_startups_of_the_proof_of_concept_chair(three_chairs):
    """The cant-only chair swings round (about 400 deg, the chassis pitching with the castor's rise) before it trails; the vertical axis never stops
    turning; rake moves the rest position toward trailing and halves the swing; a heading-holding
    caregiver keeps the heading within a few degrees at the price of a free moment."""
    _chairs, free, held = three_chairs
    vertical, cant_only, raked = (run.metrics for run in free)
    assert math.degrees(cant_only.heading_excursion) == pytest.approx(400, abs=10)
    assert math.degrees(float(cant_only.start_swivel[0])) == pytest.approx(-90.0, abs=1e-6)
    assert math.isinf(vertical.trailing_distance) and vertical.heading_excursion > 2 * math.pi
    assert cant_only.trailing_distance < 8.0 and cant_only.complete
    assert raked.heading_excursion < 0.6 * cant_only.heading_excursion
    assert raked.extra_work < cant_only.extra_work
    for run in free:
        assert run.metrics.peak_free_moment == 0.0
    for run in held:
        assert run.metrics.heading_excursion < math.radians(20)
        assert run.metrics.peak_free_moment > 1.0
    # the vertical axis needs the most twist at start-up (and the steady 1.82 N m after it)
    assert held[0].metrics.free_moment_impulse > max(h.metrics.free_moment_impulse for h in held[1:])


def test_starting_trailing_hardly_helps_the_cant_only_chair():
    """What the simulation shows beyond the first reading: the swing is not the castor turning round from
    its start angle. Started trailing, the cant-only chair still swings nearly as far, because at low speed
    D's height draws the castor (and the chair's front) toward its neutral orientation."""
    canted = _canted()
    neutral, trailing = run_startups([canted, canted], StartUp(start=0.0))[0], run_startups(canted)[0]
    assert float(neutral.metrics.start_swivel[0]) == 0.0
    assert neutral.metrics.heading_excursion > 0.9 * trailing.metrics.heading_excursion


def test_swing_falls_monotonically_as_the_neutral_orientation_approaches_trailing():
    """On a sweep of rake (cant re-zeroed for straight pushing each time) the neutral orientation
    turns from -90 deg toward trailing and the swing from rest falls at every step."""
    chairs = [_canted(rake=rake) for rake in (0.0, 0.05, 0.1, 0.15, 0.2, 0.3)]
    offsets = [abs(float(c.castors[0].castor.height_range().neutral_swivel)) for c in chairs]
    swings = [run.metrics.heading_excursion for run in run_startups(chairs)]
    assert np.all(np.diff(offsets) < 0), offsets
    assert np.all(np.diff(swings) < 0), swings
    for chair in chairs:
        assert abs(float(steady_state(chair).free_moment)) < 1e-9


def test_a_left_side_push_mirrors_cant_bank_and_the_start_up():
    """Pushed from the left (the chair mirrored in its b1-b3 plane), the design mirrors as it should:
    cant and bank change sign, rake does not; the start-up mirrors (heading and lateral offset change sign,
    their magnitudes do not)."""
    chair = _canted(rake=0.125, bank=-0.02)
    left = mirror_vehicle(chair)
    assert left.handle("side-bar").y == pytest.approx(0.40)
    designed = zero_moment_cant(mirror_vehicle(chair.with_castor(0, cant=0.0)))
    castor = chair.castors[0].castor
    assert float(designed.cant) == pytest.approx(-float(castor.cant), abs=1e-10)
    mirrored = left.castors[0].castor
    assert (float(mirrored.cant), float(mirrored.rake), float(mirrored.bank)) == (
        -castor.cant,
        castor.rake,
        -castor.bank,
    )
    assert float(steady_state(left).free_moment) == pytest.approx(-float(steady_state(chair).free_moment), abs=1e-12)
    right_run, left_run = run_startups([chair, left])
    a, b = right_run.metrics, left_run.metrics
    assert b.heading_excursion == pytest.approx(a.heading_excursion, rel=1e-5)
    assert b.heading_change == pytest.approx(-a.heading_change, rel=1e-5)
    assert b.lateral_offset == pytest.approx(a.lateral_offset, rel=1e-5)
    assert float(b.start_swivel[0]) == pytest.approx(-float(a.start_swivel[0]), abs=1e-9)
    assert np.allclose(left_run.trajectory.y, -right_run.trajectory.y, atol=1e-6)
    assert mirror_vehicle(left).castors[0].castor == castor


@pytest.mark.slow
def test_worst_start_is_no_better_than_the_neutral_start():
    """``start='worst'`` tries every 30 deg and the neutral orientation and keeps the largest swing."""
    canted = _canted(rake=0.1)
    worst = run_startups(canted, StartUp(start="worst"))[0].metrics
    neutral = run_startups(canted)[0].metrics
    assert worst.heading_excursion >= neutral.heading_excursion
    start = float(worst.start_swivel[0])
    assert (
        start == pytest.approx(float(neutral.start_swivel[0]))
        or np.isclose(np.abs(np.array(START_ORIENTATIONS) - start), 0).any()
    )


# ---------------------------------------------------------------------- the loop of start-ups and the batch
METRIC_FIELDS = (
    "heading_excursion",
    "heading_change",
    "lateral_offset",
    "peak_free_moment",
    "free_moment_impulse",
    "trailing_distance",
    "trailing_time",
    "extra_work",
    "distance",
    "time",
)


def _largest_difference(a, b):
    worst = 0.0
    for name in METRIC_FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert np.isfinite(x) == np.isfinite(y), name
        if np.isfinite(x):
            worst = max(worst, abs(x - y))
    return worst


def test_a_batch_of_start_ups_measures_as_the_same_runs_alone_with_the_same_steps():
    """Why run_startups keeps its loop: the batched simulation (RK45 steps, each run its own) measures
    like runs alone with ``method='RK45'`` to 1e-9, but the loop integrates with LSODA (the faster
    method for one run), and the two agree only to the integration tolerance."""
    from castorlab.vehicle.simulate import simulate

    startup = StartUp(distance=3.0, caregiver="holds-heading")
    points = [(0.0, 0.0), (0.1, -0.05), (-0.15, 0.1)]
    vehicles = [_canted(rake, bank) for rake, bank in points]
    cants = np.array([float(v.castors[0].castor.cant) for v in vehicles])
    batch_vehicle = CHAIR.with_castor(
        0, cant=cants, rake=np.array([p[0] for p in points]), bank=np.array([p[1] for p in points])
    )
    options = dict(caregiver=startup.caregiver_model(), duration=startup.duration)
    batch = simulate(batch_vehicle, startup.maneuver(), **options)
    looped = run_startups(vehicles, startup)
    for k, vehicle in enumerate(vehicles):
        member = startup_metrics(batch.member(k), vehicle, startup)
        alone = startup_metrics(simulate(vehicle, startup.maneuver(), method="RK45", **options), vehicle, startup)
        assert _largest_difference(member, alone) < 1e-9
        assert np.array_equal(member.start_swivel, alone.start_swivel)
        difference = _largest_difference(member, looped[k].metrics)
        assert difference < 1e-3 * max(1.0, abs(looped[k].metrics.extra_work))
