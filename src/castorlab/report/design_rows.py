"""The designer's rows of the report's summary: the study's answer, each number beside a vertical axis.

The rows render :class:`castorlab.study.answer.DesignAnswer` (the cant, the push, the twist and every
wheel's load, as the command line and the app show them) and its table of maneuvers
(:data:`castorlab.study.maneuvers.TABLE`: 2 m turns and 2 % slopes, as the app lists them), then
what the design does to the castor's bearings, the height of D and the castor at rest.
"""

from __future__ import annotations

import numpy as np

from ..study.answer import maneuver_table
from ..study.maneuvers import TABLE
from .data import ReportContext, SummaryRow
from .vehicle_api import SPEED, castor_loads
from .words import side_of

__all__ = ["design_rows", "castors_text"]


def castors_text(context: ReportContext) -> str:
    """The designed castors in words: ``"castor front"`` or ``"castors left and right"``.

    Parameters
    ----------
    context : ReportContext
        The report's chair.

    Returns
    -------
    str
        The castors' names (their indices where unnamed).
    """
    names = [context.vehicle.castors[i].name or str(i) for i in context.designed]
    return f"castor {names[0]}" if len(names) == 1 else "castors " + " and ".join(names)


def design_rows(context: ReportContext) -> tuple:
    """The designer's rows: the cant, then what it does to the push, every wheel's load, the bearings,
    the height of D, the castor at rest, turns and slopes, each beside the same with a vertical axis.

    Parameters
    ----------
    context : ReportContext
        The report's chair; its design is ``context.chair.answer``.

    Returns
    -------
    tuple of SummaryRow
        The rows, in the order of the page (part ``'design'``).
    """
    answer = context.chair.answer
    chair, handle, castor = context.chair, context.handle, context.castor
    assert handle is not None, "ReportContext chooses the handle when none is given"
    cant = answer.cant

    def row(quantity, value, unit, how, against=np.nan):
        return SummaryRow(quantity, value, unit, how, against, "design")

    rows = [
        row(
            f"cant for zero free moment ({castors_text(context)}), pushed at the {handle.replace('-', ' ')}",
            cant,
            "rad",
            f"zero_moment_cant, straight at {SPEED:g} m/s (+: top of the axis to the right)",
            0.0,
        ),
        row(
            f"push force, straight at {SPEED:g} m/s", answer.push_force, "N", "steady_state", answer.push_force_vertical
        ),
        row(
            "free moment the caregiver adds, straight",
            answer.twist,
            "N m",
            "steady_state (+ counter-clockwise seen from above)",
            answer.twist_vertical,
        ),
    ]
    for name, load, upright in zip(answer.wheels, answer.wheel_loads, answer.wheel_loads_vertical):
        rows.append(
            row(
                f"load F_n on the {name}, pushed straight",
                load,
                "N",
                "steady_state normal force (whole-body balance)",
                upright,
            )
        )
    loads = castor_loads(chair.canted, handle, context.designed)
    upright = castor_loads(chair.vertical, handle, context.designed)
    which = answer.wheels[2 + context.designed[0]]
    for key, label, unit in (
        ("lateral_force", f"lateral force F_t on the {which}, straight", "N"),
        ("swivel_bending_moment", "swivel-bearing bending moment, straight", "N m"),
        (
            "max_swivel_bending_moment",
            "largest swivel-bearing bending moment over a turn of the fork, same load",
            "N m",
        ),
        ("wheel_bearing_axial_load", "wheel-bearing axial load, straight", "N"),
    ):
        rows.append(row(label, loads[key], unit, "steady_state castor loads (whole-body balance)", upright[key]))
    ranges = castor.replace(cant=cant).height_range()
    flat = castor.replace(cant=0.0, rake=0.0).height_range()
    rows.append(
        row(
            "height change of D over a turn of the fork",
            ranges.peak_to_peak,
            "m",
            "height_range: the chair rises and falls this much as the castor turns round",
            flat.peak_to_peak,
        )
    )
    neutral = float(ranges.neutral_swivel)
    at_rest = castor.replace(cant=cant).kinematics(neutral)
    side = side_of(float(at_rest.A[1] - at_rest.D[1]))
    rows.append(
        row(
            "neutral orientation: swivel angle the castor turns to at rest",
            neutral,
            "rad",
            f"height_range (lowest D): the wheel then sits to the {side} of the swivel axis; a vertical axis has none",
        )
    )
    table = maneuver_table(answer, TABLE[1:])
    how = {
        "grade": "steady_state: the push changes, the castor's force hardly does",
        "cross": "steady_state: gravity pulls the chair to the low side",
    }
    for label, moment, vertical in zip(table.maneuver, table.free_moment, table.free_moment_vertical):
        note = how["grade"] if "grade" in label else how["cross"] if "cross" in label else "steady_state"
        rows.append(row(f"free moment, {label}", moment, "N m", note, vertical))
    return tuple(rows)
