"""The exported MuJoCo models reproduce castorlab's steady states (the point of the export).

Each vehicle is exported, loaded in MuJoCo and pushed at its handle at 0.83 m/s by a caregiver who
holds the speed with the push and the heading with a free moment (castorlab.export.runtime.push).
Averaged once the caregiver has settled, MuJoCo's push force, free moment and wheel loads are
compared with :func:`castorlab.vehicle.steady.steady_state`, an independent formulation (a closed
form of the castor's loads in a linear whole-body balance; MuJoCo integrates a free multibody
model with contacts). Scales of the tolerance:

- push force: castorlab's push force P;
- free moment: P times the handle's distance from the centre line, or half the track when the
  push is on it (the moment a push at a rear wheel would make);
- normal force: that wheel's castorlab normal force;
- lateral force: that castor's castorlab normal force (the spec's normalised F_t / F_n); the rear
  axle's lateral force: the rear wheels' normal forces together.

The vehicles: the proof-of-concept chair and the four-wheel chair at cant 0 and at the designed
cant (castorlab's zero-moment cant), the differential-drive robot at cant 0 (its designed cant:
it is driven on its centre line) and at cant 0.1. Then the designed chairs let go of the torque:
they keep their heading (under 0.01 rad over 4 m), the cant-0 chairs turn.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from castorlab import steady_state, zero_moment_cant
from castorlab.castor.weight import weight_loads

from .conftest import DURATION, HANDLES, SETTLED, pushed, vehicle

pytestmark = pytest.mark.slow

#: the agreement asked of the export, relative to the scales above
TOLERANCE = 5e-3
CASES = [
    ("proof-of-concept-3-wheel", 0.0),
    ("proof-of-concept-3-wheel", "designed"),
    ("conventional-4-wheel", 0.0),
    ("conventional-4-wheel", "designed"),
    ("differential-drive-robot", 0.0),
    ("differential-drive-robot", 0.1),
]
DOCS = Path(__file__).resolve().parents[2] / "docs" / "export.md"


def comparison(name: str, cant, with_mass: bool = False) -> list[tuple[str, float, float, float, float]]:
    """(quantity, castorlab, MuJoCo, scale, relative difference) of one vehicle."""
    chair, run = pushed(name, cant, with_mass)
    handle = chair.handle(HANDLES[name])
    state = steady_state(chair, handle=handle)
    push = float(state.push_force)
    lever = abs(float(handle.y)) or float(chair.rear_axle.track_width) / 2
    rows = [
        ("push force [N]", push, float(run.mean("push_force", SETTLED)), push),
        ("free moment [N m]", float(state.free_moment), float(run.mean("free_moment", SETTLED)), push * lever),
    ]
    normal = run.mean("normal_force", SETTLED)
    lateral = run.mean("lateral_force", SETTLED)
    # the ground's force along b2 on the rear axle; a rear wheel's t (to the right of rolling) is -b2
    rows.append(
        (
            "lateral force rear axle [N]",
            float(state.rear_lateral_force),
            float(-lateral[0] - lateral[1]),
            float(state.normal_force[0] + state.normal_force[1]),
        )
    )
    for k, wheel in enumerate(run.wheels):
        reference = float(state.normal_force[k])
        rows.append((f"normal force {wheel} [N]", reference, float(normal[k]), reference))
    for k, mount in enumerate(chair.castors):
        n = float(state.normal_force[2 + k])
        # with its mass the castor's weight about the tilted axis asks for more lateral force: the
        # ground's F_t is weight_loads' (steady_state's castor_loads are the massless part at F_n)
        lateral_ref = float(
            weight_loads(mount.castor, float(state.swivel[k]), n, float(mount.rolling_resistance)).lateral_force
        )
        rows.append((f"lateral force {run.wheels[2 + k]} [N]", lateral_ref, float(lateral[2 + k]), n))
    return [(q, ref, got, scale, (got - ref) / scale) for q, ref, got, scale in rows]


@pytest.mark.parametrize("name, cant", CASES, ids=[f"{n}-cant-{c}" for n, c in CASES])
def test_the_exported_model_pushed_at_its_handle_has_castorlabs_steady_loads(name, cant):
    rows = comparison(name, cant)
    bad = [row for row in rows if not abs(row[4]) <= TOLERANCE]
    assert not bad, "\n".join(
        f"{q}: castorlab {ref:.6g}, MuJoCo {got:.6g}, {diff:+.2e} of {scale:.4g}" for q, ref, got, scale, diff in bad
    )


@pytest.mark.parametrize("name", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
def test_castors_with_mass_agree_as_well_in_straight_steady_motion(name):
    # in straight steady motion a castor's mass acts by its weight alone (no swivel motion, a
    # constant spin): castorlab's balance holds it exactly, so the same tolerance applies
    rows = comparison(name, "designed", with_mass=True)
    bad = [row for row in rows if not abs(row[4]) <= TOLERANCE]
    assert not bad, bad


@pytest.mark.parametrize(
    "name, cant, stiffer, tolerance",
    [
        ("proof-of-concept-3-wheel", "designed", 1.0, 0.05),
        ("conventional-4-wheel", "designed", 1.0, 0.05),
        ("conventional-4-wheel", 0.0, 10.0, 0.005),
    ],
)
def test_the_push_moves_load_as_castorlab_says_up_to_the_chassis_pitch(name, cant, stiffer, tolerance):
    # Levelled at rest instead, the springs hold the loads at rest, and the load the push moves
    # between the wheels is MuJoCo's own: the push at the handle's height pitches the chair, the
    # springs share it out (on four wheels by their stiffnesses). castorlab's vehicle frame stays
    # level; MuJoCo's chassis pitches on its springs, which moves the centre of mass forward and
    # a few per cent more load onto the castors; ten times stiffer springs, a tenth of that (at cant
    # 0: that stiff, the designed castor's rise as it trails would lift the other front wheel).
    from castorlab import Maneuver
    from castorlab.export.mjcf import export_mjcf
    from castorlab.export.runtime import load_model, push
    from castorlab.vehicle.model import Handle

    chair = vehicle(name, cant)
    chair = chair.replace(
        rear_axle=replace(chair.rear_axle, vertical_stiffness=stiffer * 50e3),
        castors=tuple(replace(m, vertical_stiffness=stiffer * 50e3) for m in chair.castors),
    )
    run = push(load_model(export_mjcf(chair, level_handle=None)), handle="side-bar", duration=DURATION)
    rest = steady_state(chair, Maneuver(speed=0.0), handle=Handle("rest", 0.0, 0.0, 0.0)).normal_force
    moved = steady_state(chair, handle="side-bar").normal_force - rest
    np.testing.assert_allclose(run.mean("normal_force", SETTLED) - rest, moved, rtol=tolerance)


def test_the_robots_designed_cant_is_zero():
    # driven on its centre line, the robot needs no cant: its cant-0 case is its designed case
    robot = vehicle("differential-drive-robot", 0.0)
    assert abs(float(zero_moment_cant(robot, handle="drive").cant)) < 1e-9


def _let_go(name: str, cant):
    """Heading change (rad) over 4 m after the caregiver lets go of the free moment (push held)."""
    hold = 2.5
    _chair, run = pushed(name, cant, hold_heading=hold, duration=hold + 4.0 / 0.83 + 0.3)
    start = int(np.searchsorted(run.time, hold))
    path = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(run.position[start:], axis=0), axis=1))])
    end = start + int(np.searchsorted(path, 4.0))
    assert path[-1] >= 4.0
    return float(run.heading[end] - run.heading[start])


@pytest.mark.parametrize(
    "name, cant",
    [
        ("proof-of-concept-3-wheel", "designed"),
        ("conventional-4-wheel", "designed"),
        ("differential-drive-robot", "designed"),
    ],
)
def test_the_designed_vehicle_runs_straight_without_the_torque(name, cant):
    assert abs(_let_go(name, cant)) < 0.01


@pytest.mark.parametrize("name", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
def test_the_vertical_castor_chair_turns_without_the_torque(name):
    # the control: pushed at the right side bar with vertical castors, the chair turns left
    assert _let_go(name, 0.0) > 0.05


def test_the_free_axle_form_lowers_the_push_by_the_castors_camber_drag():
    # applied to the wheel, the law's moment is balanced by the floor's friction through the free
    # bearing: the castor's drag becomes f N cos(camber) (spec section 10), the push about
    # f N (1 - cos camber) less; docs/export.md states it for the designed chair
    from castorlab import kinematics
    from castorlab.export.mjcf import export_mjcf
    from castorlab.export.runtime import RollingResistance, load_model, push

    chair, run = pushed("proof-of-concept-3-wheel", "designed")
    model = load_model(export_mjcf(chair))
    free = push(model, handle="side-bar", duration=run.time[-1], rolling=RollingResistance(model, free_axle=True))
    mount = chair.castors[0]
    normal = float(steady_state(chair, handle="side-bar").normal_force[2])
    camber = float(kinematics(mount.castor, 0.0).camber)
    expected = float(mount.rolling_resistance) * normal * (1 - math.cos(camber))
    drop = float(run.mean("push_force", SETTLED) - free.mean("push_force", SETTLED))
    assert drop == pytest.approx(expected, rel=0.1)
    assert f"{drop:.3f} N of {float(run.mean('push_force', SETTLED)):.2f} N" in DOCS.read_text()


def _shown(value: float) -> str:
    """Four significant digits; below 1e-9 (rounding noise of the closed forms and solvers) 0."""
    return "0" if abs(value) < 1e-9 else f"{value:.4g}"


def _rows() -> list[tuple[str, str, str, float, float, float]]:
    """(vehicle, cant, quantity, castorlab, MuJoCo, difference / scale) of every case."""
    rows = []
    for name, cant in CASES:
        chair, _run = pushed(name, cant)
        shown = f"{float(chair.castors[0].castor.cant):.4f}" + (" (designed)" if cant == "designed" else "")
        rows += [(name, shown, quantity, ref, got, diff) for quantity, ref, got, _scale, diff in comparison(name, cant)]
    return rows


def _table(rows) -> str:
    lines = [
        "| vehicle | cant [rad] | quantity | castorlab | MuJoCo | difference / scale |",
        "|---|---|---|---|---|---|",
    ]
    lines += [f"| {n} | {c} | {q} | {_shown(ref)} | {_shown(got)} | {diff:+.0e} |" for n, c, q, ref, got, diff in rows]
    return "\n".join(lines)


def _agrees(printed: str, value: float, digits_of: float) -> bool:
    """``printed`` is ``value`` to its printed digits (``digits_of``: the magnitude they round at)."""
    if printed == "0":
        return abs(value) < 1e-9
    return abs(float(printed) - value) <= 0.5 * digits_of + 1e-9


def test_the_docs_table_is_the_measured_one():
    # docs/export.md shows the table; each of its numbers is the measured one to its printed digits
    # (the table is regenerated in the message when it is not)
    text = DOCS.read_text()
    found = re.search(r"<!-- comparison table: tests/export/test_steady_check.py -->\n(.*?)\n\n", text, flags=re.S)
    assert found, "docs/export.md has no comparison table"
    rows = _rows()
    printed = [[cell.strip() for cell in line.strip("|").split("|")] for line in found.group(1).splitlines()[2:]]
    message = "docs/export.md's table differs from the measured one:\n" + _table(rows)
    assert len(printed) == len(rows), message
    for cells, (name, cant, quantity, ref, got, diff) in zip(printed, rows):
        assert cells[:3] == [name, cant, quantity], message
        for cell, value in ((cells[3], ref), (cells[4], got)):
            magnitude = 10.0 ** (math.floor(math.log10(abs(float(cell)))) - 3) if cell != "0" else 0.0
            assert _agrees(cell, value, magnitude), message
        exponent = 10.0 ** math.floor(math.log10(abs(float(cells[5])))) if float(cells[5]) else 0.0
        assert _agrees(cells[5], diff, exponent) or (abs(diff) < 1e-9 and abs(float(cells[5])) < 1e-9), message
