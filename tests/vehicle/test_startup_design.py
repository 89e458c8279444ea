"""The start-up-aware design of cant, rake and bank."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from castorlab.errors import ParameterError
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.maneuver import DEFAULT_PROFILE
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.startup import mirror_vehicle, run_startups
from castorlab.vehicle.startup_design import startup_design
from castorlab.vehicle.startup_profile import DEFAULT_STARTUP_PROFILE, StartupLimits, StartupProfile
from castorlab.vehicle.steady import steady_state

CHAIR = Vehicle.preset("proof-of-concept-3-wheel")


@pytest.fixture(scope="module")
def design():
    return startup_design(CHAIR)


@pytest.mark.slow
def test_the_design_zeroes_the_straight_line_free_moment(design):
    """The start-up design's straight-line free moment is zero to 1e-9 N m (by the design's own
    number and by an independent steady solve of the designed vehicle)."""
    assert abs(design.straight_free_moment) < 1e-9
    assert abs(float(steady_state(design.designed, handle="side-bar").free_moment)) < 1e-9
    castor = design.designed.castors[0].castor
    assert (float(castor.cant), float(castor.rake), float(castor.bank)) == (design.cant, design.rake, design.bank)


@pytest.mark.slow
def test_the_design_turns_the_rest_position_and_halves_the_swing_within_the_limits(design):
    """The proof-of-concept chair: rake (and a little bank) move the rest position from -90 deg toward trailing
    and the uncorrected start-up swing falls from about 400 deg to under 200 deg, with D's height change at
    its 15 mm limit (what holds it back) and every other limit kept."""
    base = design.cant_only
    assert math.degrees(base["neutral_swivel"]) == pytest.approx(-90.0, abs=1e-6)
    assert base["cant"] == pytest.approx(float(zero_moment_cant(CHAIR).cant), abs=1e-10)
    assert -60 < math.degrees(design.neutral_swivel) < -20
    assert math.degrees(base["metrics"][0].heading_excursion) == pytest.approx(400, abs=10)
    assert math.degrees(design.metrics[0].heading_excursion) < 200
    assert design.objective < base["objective"]
    limits = design.limits
    assert design.height_change <= limits.max_height_change + 1e-12
    assert "max_height_change" in design.binding
    for name in ("max_turn_free_moment", "max_slope_free_moment", "max_bending_moment", "max_axial_load"):
        assert design.limit_values[name] <= getattr(limits, name)
    # the limits recomputed independently of the design's screen
    castor = design.designed.castors[0].castor
    assert float(castor.height_range().peak_to_peak) == pytest.approx(design.height_change, abs=1e-12)
    turns = [
        abs(float(steady_state(design.designed, m).free_moment))
        for m in DEFAULT_PROFILE
        if np.isfinite(float(m.turn_radius))
    ]
    assert max(turns) == pytest.approx(design.limit_values["max_turn_free_moment"], rel=1e-9)
    assert design.simulations <= 16
    text = design.explanation
    for part in (
        "move the rest position from -90 deg to",
        "the start-up swing",
        "falls from 40",
        "D now rises and falls 15.0 mm",
        "limit on the height change of D (15 mm)",
    ):
        assert part in text, text


@pytest.mark.slow
def test_the_design_reports_what_independent_computations_give(design):
    """Free moments per maneuver and the start-up metrics of design and cant-only chair, recomputed."""
    for maneuver, moment in zip(DEFAULT_PROFILE, design.free_moment):
        assert float(steady_state(design.designed, maneuver).free_moment) == pytest.approx(moment, abs=1e-9)
    cant_only = CHAIR.with_castor(0, cant=design.cant_only["cant"])
    for maneuver, moment in zip(DEFAULT_PROFILE, design.cant_only["free_moment"]):
        assert float(steady_state(cant_only, maneuver).free_moment) == pytest.approx(moment, abs=1e-9)
    again = run_startups([design.designed, cant_only])
    assert again[0].metrics.heading_excursion == pytest.approx(design.metrics[0].heading_excursion, rel=1e-9)
    assert again[1].metrics.heading_excursion == pytest.approx(
        design.cant_only["metrics"][0].heading_excursion, rel=1e-9
    )
    assert abs(float(steady_state(cant_only).free_moment)) < 1e-9
    # the objective: sqrt of the weighted mean of squared free moments and squared start-up terms
    weights = [float(m.weight) for m in DEFAULT_PROFILE] + [s.weight for s in design.startups]
    terms = list(design.free_moment) + [m.cost(s) for m, s in zip(design.metrics, design.startups)]
    assert design.objective == pytest.approx(math.sqrt(np.dot(weights, np.square(terms)) / sum(weights)), rel=1e-12)


@pytest.mark.slow
def test_relaxing_the_height_limit_buys_a_smaller_swing(design):
    """The trade-off: allowed more height change of D, the design turns the rest position further toward
    trailing and the chair swings less."""
    relaxed = startup_design(CHAIR, replace(DEFAULT_STARTUP_PROFILE, limits=StartupLimits(max_height_change=0.025)))
    assert relaxed.height_change > design.height_change
    assert abs(relaxed.neutral_swivel) < abs(design.neutral_swivel)
    assert relaxed.metrics[0].heading_excursion < design.metrics[0].heading_excursion


@pytest.mark.slow
def test_a_left_side_push_mirrors_the_design(design):
    """The same chair pushed from the left gets the mirrored design: cant and bank change sign,
    rake does not, and the start-up costs the same."""
    left = startup_design(mirror_vehicle(CHAIR))
    assert left.cant == pytest.approx(-design.cant, abs=1e-6)
    assert left.rake == pytest.approx(design.rake, abs=1e-6)
    assert left.bank == pytest.approx(-design.bank, abs=1e-6)
    assert left.neutral_swivel == pytest.approx(-design.neutral_swivel, abs=1e-6)
    assert left.metrics[0].heading_excursion == pytest.approx(design.metrics[0].heading_excursion, rel=1e-4)


def test_limits_nothing_can_keep_are_an_error_naming_them():
    profile = replace(DEFAULT_STARTUP_PROFILE, limits=StartupLimits(max_height_change=0.004))
    with pytest.raises(ParameterError, match=r"no design within the bounds keeps the limits.*height change of D"):
        startup_design(CHAIR, profile)


def test_design_arguments_are_checked():
    with pytest.raises(ParameterError, match="variables"):
        startup_design(CHAIR, variables=("cant",))
    with pytest.raises(ParameterError, match="variables"):
        startup_design(CHAIR, variables=("rake", "rake"))
    with pytest.raises(ParameterError, match="unknown key 'bank'"):
        startup_design(CHAIR, variables=("rake",), bounds={"bank": (0, 1)})
    with pytest.raises(ParameterError, match=r"bounds\['rake'\]"):
        startup_design(CHAIR, bounds={"rake": (0.3, -0.3)})
    with pytest.raises(ParameterError, match="castor_index"):
        startup_design(CHAIR, castor_index=3)
    with pytest.raises(ParameterError, match="at least one StartUp"):
        StartupProfile(startups=())
    with pytest.raises(ParameterError, match="max_height_change"):
        StartupLimits(max_height_change=-1.0)


def test_the_screen_sets_aside_candidates_that_do_not_trail():
    """A short trail with much rake and bank has no trailing orientation at all in straight motion (the
    steady state cannot even be masked); the screen marks such candidates infeasible instead of failing."""
    from castorlab.vehicle.startup_search import _Problem

    problem = _Problem(
        CHAIR, DEFAULT_STARTUP_PROFILE, CHAIR.handle("side-bar"), 0, ("rake", "bank", "trail"), None, (-0.5, 0.5)
    )
    found = problem.screen(np.array([[0.3, -0.3, 0.025], [0.0, 0.0, 0.05], [0.1, 0.0, 0.05]]))
    assert list(found["feasible"]) == [False, True, True]
    assert np.isnan(found["cant"][0]) and abs(found["straight"][1]) < 1e-9


@pytest.mark.slow
def test_designing_the_trail_too():
    """With the trail a variable the design shortens it (the height change scales with the trail) and
    turns the rest position much further toward trailing; straight pushing stays balanced."""
    design = startup_design(CHAIR, variables=("rake", "bank", "trail"))
    assert design.trail < 0.05 and design.height_change <= 0.015 + 1e-12
    assert abs(math.degrees(design.neutral_swivel)) < 30
    assert abs(float(steady_state(design.designed).free_moment)) < 1e-9
    assert "(was 50 mm)" in design.explanation
