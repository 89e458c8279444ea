"""The report's design of the chair: the designer's rows, the design chart (5a), turns (5b), the push
height (5c), the tipping limits and the wedge.

:data:`DESIGN` gives the answer first: the cant for zero free moment and what it changes on this chair
against a vertical axis (push, bearings, height of D, turns and slopes). The figures show the design
over other push-bar positions and load shares, in steady turns and against the height of the push.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import plots
from .data import FigureData, ReportContext, SummaryRow
from .design_rows import design_rows
from .spec import FigureSpec, SummarySpec
from .vehicle_api import design_chart_for, push_height_effect, steady, tipping

__all__ = [
    "DESIGN",
    "ChartData",
    "DESIGN_CHART",
    "TurnData",
    "FREE_MOMENT_VS_TURN_RADIUS",
    "PUSH_HEIGHT",
    "TIPPING",
    "WEDGE",
]

# ---------------------------------------------------------------------- the design (summary rows first)
#: the designer's rows of the summary: the designed cant and what it changes against a vertical axis
DESIGN = SummarySpec(
    name="design", title="the designed cant and what it changes against a vertical axis", compute=design_rows
)


# ---------------------------------------------------------------------- figure 5a
@dataclass(frozen=True, eq=False, kw_only=True)
class ChartData(FigureData):
    """Figure 5a's data.

    Parameters
    ----------
    chart : castorlab.vehicle.cant_design.DesignChart
        Cant for zero free moment (rad) against push-bar offset (m) and castor load fraction.
    point : dict
        This chair on the chart: ``offset`` (m, to the right of the centerline), ``load_fraction``,
        ``cant`` (rad, the designed cant) and ``line`` (cant against offset at this load fraction).
    """

    chart: object
    point: dict


def _design_chart(context: ReportContext) -> ChartData:
    answer = design_chart_for(context.chair)  # the study's chart: its curve passes through the design
    chart = answer.chart
    table = {"offset": chart.offset}
    for fraction, cant in zip(chart.load_fraction, chart.cant):
        table[f"cant_load_fraction_{fraction:.2f}"] = cant
    table["cant_this_chair"] = answer.line
    return ChartData(table=table, chart=chart, point=answer.point())


#: figure 5a: cant for zero free moment against push-bar offset; this chair's design
DESIGN_CHART = FigureSpec(
    name="fig5a_design_chart",
    title="design chart: cant for zero free moment against push-bar offset",
    caption=lambda data: (
        "Design chart: the cant that zeroes the caregiver's free moment in straight pushing, against how far the push "
        f"bar sits to the {data.point['side']} of the centerline, for castors that carry "
        "5 % to 50 % of the load at rest (color). The star is this chair's design, on the dashed line of its own "
        f"load share ({100 * data.point['load_fraction']:.0f} %). Read off the cant for another push-bar position or "
        "seat position: more offset or less load on the castors needs more cant."
    ),
    compute=_design_chart,
    draw=lambda data: plots.plot_design_chart(data.chart, point=data.point, side=data.point["side"]),
    cost=0.45,
    draw_cost=0.33,
)


# ---------------------------------------------------------------------- figure 5b
@dataclass(frozen=True, eq=False, kw_only=True)
class TurnData(FigureData):
    """Figure 5b's data.

    Parameters
    ----------
    handle : str
        The handle pushed at (for the title).
    """

    handle: str


def _free_moment_vs_turn_radius(context: ReportContext) -> TurnData:
    chair, handle = context.chair, context.handle
    assert handle is not None, "ReportContext chooses the handle when none is given"
    radii = np.geomspace(1.0, 50.0, 40)
    table = {"turn_radius": radii}
    for label, vehicle in (("vertical", chair.vertical), ("designed", chair.canted)):
        table[f"{label}_left"] = steady(vehicle, handle, turn_radius=radii).free_moment
        table[f"{label}_right"] = steady(vehicle, handle, turn_radius=-radii).free_moment
    return TurnData(table=table, handle=handle)


def _draw_free_moment_vs_turn_radius(data: TurnData):
    table = data.table
    return plots.plot_free_moment_vs_radius(
        table["turn_radius"],
        {
            "vertical axis": (table["vertical_left"], table["vertical_right"]),
            "designed cant": (table["designed_left"], table["designed_right"]),
        },
        handle=data.handle.replace("-", " "),
    )


#: figure 5b: free moment in steady turns, vertical axis and designed cant
FREE_MOMENT_VS_TURN_RADIUS = FigureSpec(
    name="fig5b_free_moment_vs_turn_radius",
    title="free moment in steady turns, vertical axis against the designed cant",
    caption="Free moment the caregiver must add in steady turns, against the turn radius (logarithmic axis), with a "
    "vertical axis (gray) and the designed cant (red); left turns solid, right turns dashed. Read off how "
    "tight a turn stays easy: on long radii the designed cant needs almost no twist, in tight turns both "
    "need some.",
    compute=_free_moment_vs_turn_radius,
    draw=_draw_free_moment_vs_turn_radius,
    cost=0.35,
    draw_cost=0.22,
)


# ---------------------------------------------------------------------- figure 5c
def _push_height(context: ReportContext) -> FigureData:
    assert context.handle is not None, "ReportContext chooses the handle when none is given"
    effect = push_height_effect(context.chair.canted, context.handle, castor_index=context.designed)
    heights = effect["handle_height"]
    middle = int(np.argmin(np.abs(heights - float(context.vehicle.handle(context.handle).z))))
    castors = "castor" if len(context.designed) == 1 else f"{len(context.designed)} castors together"
    rows = [
        SummaryRow(
            f"load on the {castors} at rest",
            effect["castor_load_at_rest"][0],
            "N",
            "steady_state at 0 m/s (what a scale shows)",
            part="design",
        ),
        SummaryRow(
            f"load on the {castors} pushed at the {context.handle.replace('-', ' ')} ({heights[middle]:g} m up)",
            effect["castor_load_pushed"][middle],
            "N",
            "steady_state, whole-body balance",
            part="design",
        ),
    ]
    for i in (0, -1):
        rows.append(
            SummaryRow(
                f"cant for zero free moment, push {heights[i]:g} m up",
                effect["zero_moment_cant"][i],
                "rad",
                "zero_moment_cant (push-height table)",
                part="design",
            )
        )
    return FigureData(table=effect, rows=tuple(rows))


def _draw_push_height(data: FigureData):
    table = data.table
    cants = "\n".join(
        f"{h:g} m: {np.degrees(c):.2f} deg ({c:.4f} rad)"
        for h, c in zip(table["handle_height"], table["zero_moment_cant"])
    )
    return plots.plot_curves(
        table["handle_height"],
        {"castors' load pushed": table["castor_load_pushed"], "castors' load at rest": table["castor_load_at_rest"]},
        xlabel="handle height [m]",
        ylabel="castors' normal force F_n [N]",
        title="The push loads the castor: whole-body balance",
        note="cant for zero free moment\n" + cants,
    )


#: figure 5c: the castor's load and the design against the height of the push
PUSH_HEIGHT = FigureSpec(
    name="fig5c_push_height",
    title="push height: the castor's load at rest and pushed, and the design",
    caption="The castors' normal force at rest (what a kitchen scale shows) and pushed at the handle, against the "
    "handle's height (whole-body balance: a push high on the chair pitches it onto its castors). Read off "
    "in the box the cant that zeroes the free moment at each height: the higher the push, the more load on "
    "the castor and the less cant it needs.",
    compute=_push_height,
    draw=_draw_push_height,
    cost=0.3,
    draw_cost=0.16,
)


def _tipping_rows(context: ReportContext) -> tuple:
    assert context.handle is not None, "ReportContext chooses the handle when none is given"
    limits = tipping(context.chair.canted, context.handle)
    rows = []
    for label, name, unit in (("grade", "grade", "rad"), ("push force", "push_force", "N")):
        for side, end in ((0, "lowest"), (1, "highest")):
            wheel = int(getattr(limits, f"{name}_wheel")[side])
            rows.append(
                SummaryRow(
                    f"tipping: {end} {label} before a wheel lifts off, designed cant"
                    f" ({limits.wheels[wheel] if wheel >= 0 else 'none'})",
                    getattr(limits, name)[side],
                    unit,
                    "tipping_limits (straight, at the handle)",
                    part="design",
                )
            )
    return tuple(rows)


#: rows of the tipping limits of the designed chair
TIPPING = SummarySpec(
    name="tipping limits", title="grades and push forces at which a wheel lifts off", compute=_tipping_rows
)


# ---------------------------------------------------------------------- the wedge adapter
def _wedge_rows(context: ReportContext) -> tuple:
    from ..castor.wedge import wedge

    cant = context.chair.designed_cant
    if not np.isfinite(cant):
        return ()
    part = wedge(cant, float(np.asarray(context.castor.rake).ravel()[0]))
    return tuple(
        SummaryRow(label, value, unit, "castorlab.wedge; print it with castorlab wedge --plate ...", part="design")
        for label, value, unit in part.summary_rows()
        if unit == "rad"
    )


#: rows of the wedge that sets the designed cant (and the castor's rake) on a vertical mount
WEDGE = SummarySpec(
    name="wedge adapter", title="the wedge that tilts a vertical mount to the designed cant", compute=_wedge_rows
)
