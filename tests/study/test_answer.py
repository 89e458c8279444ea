"""The one design answer: what every front end renders, checked against the core and its symmetries."""

from __future__ import annotations

import math

import numpy as np
import pytest

from castorlab.study.answer import (
    NoDesignError,
    answer_for,
    design_answer,
    design_chart_answer,
    design_sentence,
    maneuver_table,
    wheel_names,
)
from castorlab.study.maneuvers import SLOPE, TABLE
from castorlab.study.request import Chair, build_chair
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.steady import steady_state

FOUR = "conventional-4-wheel"


def _canted(vehicle, cant, indices):
    for i in indices:
        vehicle = vehicle.with_castor(i, cant=cant)
    return vehicle


def test_the_answer_of_the_proof_of_concept_chair():
    answer = design_answer(build_chair())
    assert f"{answer.cant:.4f}" == "0.0898"  # the README's figure, to its printed digits
    assert answer.sentence == (
        "Tilt the top of the swivel axis 5.14 deg (0.0898 rad) to the right, toward the "
        "caregiver at the right side bar, to cancel the twist of the push."
    )
    assert answer.effect == (
        "With it the caregiver at the side bar pushes 4.56 N (straight, forward) and holds a "
        "twist of 0 N m; with a vertical swivel axis the twist is 1.82 N m."
    )
    assert answer.wheels == ("rear left wheel", "rear right wheel", "front castor")
    assert abs(answer.twist) < 1e-9 and answer.twist_vertical == pytest.approx(-1.82, abs=0.005)


@pytest.mark.parametrize("source", ["proof-of-concept-3-wheel", FOUR, "rollator"])
def test_the_answer_is_the_core_at_the_designed_cant(source):
    chair = build_chair(source)
    answer = design_answer(chair)
    vehicle, handle = chair.vehicle, chair.handle
    designed = steady_state(_canted(vehicle, answer.cant, chair.castor_index), handle=handle)
    vertical = vehicle
    for i in chair.castor_index:
        vertical = vertical.with_castor(i, cant=0.0, rake=0.0)
    upright = steady_state(vertical, handle=handle)
    assert answer.cants == (answer.cant,) * len(chair.castor_index)
    assert answer.push_force == float(designed.push_force) and answer.twist == float(designed.free_moment)
    assert answer.twist_vertical == float(upright.free_moment)
    np.testing.assert_array_equal(answer.wheel_loads, designed.normal_force)
    np.testing.assert_array_equal(answer.wheel_loads_vertical, upright.normal_force)
    np.testing.assert_array_equal(answer.swivel, designed.swivel)
    # the loads carry the weight, and the chosen castors' share at rest is what a scale shows
    assert sum(answer.wheel_loads) == pytest.approx(float(vehicle.mass) * 9.81, rel=5e-3)
    rest = steady_state(vehicle, Maneuver(speed=0.0), handle=handle).normal_force
    assert answer.load_fraction == pytest.approx(float(np.sum(rest[2:]) / np.sum(rest)), rel=1e-12)
    assert len(answer.wheels) == len(answer.wheel_loads) == 2 + len(vehicle.castors)


def test_a_push_from_the_other_side_mirrors_the_answer():
    right = design_answer(build_chair(FOUR))
    left = design_answer(build_chair(FOUR, push_side="left"))
    assert left.cant == pytest.approx(-right.cant, rel=1e-9)
    assert left.push_force == pytest.approx(right.push_force, rel=1e-9)
    # rear left <-> rear right and castor left <-> castor right swap places
    np.testing.assert_allclose(left.wheel_loads, np.array(right.wheel_loads)[[1, 0, 3, 2]], rtol=1e-9)
    assert "to the left, toward the caregiver at the left side bar" in left.sentence


def test_the_sentence_names_the_castors_when_not_all_are_tilted():
    four = build_chair(FOUR)
    assert design_answer(four).sentence.startswith("Tilt the tops of both castors' swivel axes")
    one = build_chair(FOUR, castor=1)
    assert design_answer(one).sentence.startswith("Castor 1 (right): tilt the top of the swivel axis")
    two = answer_for(four, (0.05, 0.03))
    assert two.sentence.startswith("Castor 0 (left): tilt") and " Castor 1 (right): tilt" in two.sentence
    assert design_sentence(four, 0.0) == "Keep both castors' swivel axes vertical: the push does not twist the vehicle."
    raked = answer_for(build_chair(), 0.05, 0.02)
    assert "forward" in raked.sentence and raked.rakes == (0.02,)
    assert "forward" not in answer_for(build_chair(), 0.05).sentence  # the castor's own rake is not said


def test_no_cant_within_the_bounds_is_said_so():
    with pytest.raises(
        NoDesignError,
        match=r"no cant within \(0, 0.01\) rad makes the free moment zero at handle "
        r"side-bar \(y = -0.4 m\)",
    ):
        design_answer(build_chair(), bounds=(0.0, 0.01))


def test_the_maneuver_table_is_each_maneuvers_steady_state():
    answer = design_answer(build_chair(FOUR))
    table = maneuver_table(answer)
    assert table.maneuver == tuple(m.label for m in TABLE) and table.maneuver[3] == "uphill, 2 % grade"
    assert math.atan(0.02) == SLOPE
    for k, maneuver in enumerate(TABLE):  # one maneuver at a time: the vectorized table must agree
        state = steady_state(answer.designed, maneuver, handle=answer.chair.handle, on_undefined="nan")
        upright = steady_state(answer.vertical, maneuver, handle=answer.chair.handle, on_undefined="nan")
        assert table.free_moment[k] == pytest.approx(float(state.free_moment), abs=1e-12)
        assert table.free_moment_vertical[k] == pytest.approx(float(upright.free_moment), abs=1e-12)
        np.testing.assert_allclose(table.normal_force[k], state.normal_force, atol=1e-9)
    assert table.free_moment[0] == pytest.approx(answer.twist, abs=1e-12)
    # a profile with a backward maneuver is solved one maneuver at a time
    mixed = maneuver_table(answer, (Maneuver(), Maneuver(direction="backward", speed=0.5)))
    assert mixed.maneuver == ("straight, forward", "straight, backward") and np.all(np.isfinite(mixed.push_force))


@pytest.mark.parametrize("source, side", [(FOUR, "right"), ("proof-of-concept-3-wheel", "right")])
def test_the_chart_passes_through_its_star_on_either_side(source, side):
    right = design_chart_answer(design_answer(build_chair(source)), [0.1, 0.3, 0.6], [0.1, 0.3])
    left = design_chart_answer(design_answer(build_chair(source, push_side="left")), [0.1, 0.3, 0.6], [0.1, 0.3])
    assert right.side == side and left.side == "left"
    at = list(right.chart.offset).index(right.offset)
    assert right.line[at] == pytest.approx(right.cant, abs=1e-9)
    # offsets are distances toward the caregiver: the same numbers on both sides, the cant mirrored
    np.testing.assert_array_equal(left.chart.offset, right.chart.offset)
    np.testing.assert_allclose(left.chart.cant, -right.chart.cant, rtol=1e-9, atol=1e-12)
    assert right.chart.cant.shape == (2, 4) and np.all(right.chart.offset > 0)
    assert right.point()["side"] == side


def test_wheel_names():
    assert wheel_names(Vehicle.preset(FOUR)) == ("rear left wheel", "rear right wheel", "left castor", "right castor")
    assert wheel_names(Vehicle.preset("differential-drive-robot"))[2] == "castor"
    chair = build_chair(FOUR)
    unnamed = chair.vehicle.replace(castors=tuple(m.__class__(m.castor, m.x, m.y) for m in chair.vehicle.castors))
    assert wheel_names(unnamed)[2:] == ("castor 0", "castor 1")
    assert Chair(unnamed, unnamed.handle("side-bar"), "all").castor_index == (0, 1)
