"""The start-up figures of the report: starting from rest, and where the castor rests.

- :data:`STARTUP_COMPARISON`: the vertical axis, the cant-only design and the start-up-aware
  design (:func:`castorlab.vehicle.startup_design.startup_design`) pushed from rest at the side handle,
  side by side: the paths and headings with an uncorrected caregiver, and the free moment a
  caregiver needs to hold the heading.
- :data:`NEUTRAL_MAP`: the neutral (lowest-D) orientation and the height change of D over rake and
  bank at the designed cant, with the design and its height limit marked.

Both are :class:`~castorlab.report.figures.FigureSpec` objects, computed from the public vehicle API
and drawn with Matplotlib (imported when drawing). They share one start-up design per report
context (the design simulates about a dozen start-ups, a few seconds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .data import FigureData, ReportContext, SummaryRow
from .spec import FigureSpec

if TYPE_CHECKING:  # the start-up model is imported only when a report has the start-up figures
    from ..vehicle.startup import NeutralMap
    from ..vehicle.startup_design import StartupDesign

__all__ = ["StartupFigureData", "NeutralMapData", "startup_cases", "STARTUP_COMPARISON", "NEUTRAL_MAP", "MAP_POINTS"]

#: grid points per axis of the neutral-orientation map (rake and bank over the design's bounds)
MAP_POINTS = 61
#: the chairs of the comparison, in order: key, label, color
_CHAIRS = (
    ("vertical_axis", "vertical axis", "tab:gray"),
    ("cant_only", "cant only", "tab:blue"),
    ("startup_aware", "start-up-aware", "tab:green"),
)

_last_design: list[
    tuple[Any, Any, StartupDesign]
] = []  # [(vehicle, handle, design)]: the one design the two figures share


def startup_cases(context: ReportContext):
    """The start-up-aware design for the report's vehicle and handle (computed once per context).

    Parameters
    ----------
    context : ReportContext
        The report's vehicle and handle.

    Returns
    -------
    castorlab.vehicle.startup_design.StartupDesign
        The design of castor 0 for the default start-up profile.
    """
    from ..vehicle.startup_design import startup_design

    for vehicle, handle, design in _last_design:
        if vehicle is context.vehicle and handle == context.handle:
            return design
    design = startup_design(context.vehicle, handle=context.handle)
    _last_design[:] = [(context.vehicle, context.handle, design)]
    return design


def _asked(context) -> bool:
    # a start-up design simulates about 12 start-ups (seconds): only when the report is asked for it
    return context.startup


def _design_or_reason(context: ReportContext):
    """``(design, "")``, or ``(None, why)`` where the vehicle has no start-up-aware design (no design keeps
    the limits, a wheel lifts off): the report is written all the same, the section saying why."""
    from ..errors import CastorlabError

    try:
        return startup_cases(context), ""
    except CastorlabError as error:
        return None, " ".join(str(error).split())


def _no_design_figure(title: str, reason: str):
    """A figure that says, in words, why the section has no design."""
    import textwrap

    from .backend import require_matplotlib

    Figure = require_matplotlib()
    figure = Figure(figsize=(10, 2.5), layout="constrained")
    ax = figure.subplots()
    ax.set_axis_off()
    ax.text(
        0.5,
        0.5,
        f"{title}\n\n" + textwrap.fill(f"No start-up-aware design for this vehicle: {reason}", 110),
        ha="center",
        va="center",
        fontsize=10,
        wrap=True,
    )
    return figure


def _no_design_table(reason: str) -> dict:
    return {"reason": np.array([f"no start-up-aware design: {reason}"])}


@dataclass(frozen=True, eq=False, kw_only=True)
class StartupFigureData(FigureData):
    """The start-up comparison's data.

    Parameters
    ----------
    uncorrected : dict of str to castorlab.vehicle.startup.StartupRun
        Chair key -> start-up with a caregiver who only holds the speed.
    holding : dict of str to castorlab.vehicle.startup.StartupRun
        Chair key -> start-up with a caregiver who also holds the heading.
    design : castorlab.vehicle.startup_design.StartupDesign or None
        The start-up-aware design; None where the vehicle has none.
    reason : str, optional
        Why there is no design (the design's error, on one line), else empty.
    """

    uncorrected: dict
    holding: dict
    design: StartupDesign | None
    reason: str = ""


@dataclass(frozen=True, eq=False, kw_only=True)
class NeutralMapData(FigureData):
    """The neutral-orientation map's data.

    Parameters
    ----------
    map : castorlab.vehicle.startup.NeutralMap
        Neutral orientation (rad) and height change of D (m) over rake and bank (rad).
    design : castorlab.vehicle.startup_design.StartupDesign or None
        The design marked on the map.
    reason : str, optional
        Why there is no design (``design`` and ``map`` None), else empty.
    """

    map: NeutralMap | None
    design: StartupDesign | None
    reason: str = ""


def _chairs(context: ReportContext, design) -> dict:
    vehicle = context.vehicle
    return {
        "vertical_axis": vehicle.with_castor(0, cant=0.0, rake=0.0, bank=0.0),
        "cant_only": vehicle.with_castor(0, cant=design.cant_only["cant"], rake=0.0, bank=0.0),
        "startup_aware": design.designed,
    }


def _startup_comparison(context: ReportContext) -> StartupFigureData:
    from ..vehicle.startup import StartUp, run_startups

    design, reason = _design_or_reason(context)
    if design is None:
        return StartupFigureData(table=_no_design_table(reason), uncorrected={}, holding={}, design=None, reason=reason)
    chairs = _chairs(context, design)
    free, held = StartUp(), StartUp(caregiver="holds-heading")
    uncorrected = dict(zip(chairs, run_startups(list(chairs.values()), free, handle=context.handle)))
    holding = dict(zip(chairs, run_startups(list(chairs.values()), held, handle=context.handle)))
    table = {"time": uncorrected["vertical_axis"].trajectory.time}
    rows = []
    for key, label, _color in _CHAIRS:
        run, hold = uncorrected[key].trajectory, holding[key].trajectory
        table.update(
            {
                f"{key}_x": run.x,
                f"{key}_y": run.y,
                f"{key}_heading": run.heading,
                f"{key}_swivel": run.swivel[:, 0],
                f"{key}_held_free_moment": hold.free_moment,
                f"{key}_held_heading": hold.heading,
            }
        )
        rows.append(
            SummaryRow(
                f"start-up swing from rest over {free.distance:g} m, {label}, uncorrected caregiver",
                uncorrected[key].metrics.heading_excursion,
                "rad",
                "run_startups (castor starts in its neutral orientation)",
            )
        )
    for key, label, _color in _CHAIRS:
        rows.append(
            SummaryRow(
                f"peak free moment holding the heading at start-up, {label}",
                holding[key].metrics.peak_free_moment,
                "N m",
                "run_startups (PD 20 N m/rad, 10 N m s/rad)",
            )
        )
    rows += [
        SummaryRow("start-up-aware design: cant", design.cant, "rad", "startup_design (straight free moment zero)"),
        SummaryRow("start-up-aware design: rake", design.rake, "rad", "startup_design"),
        SummaryRow("start-up-aware design: bank", design.bank, "rad", "startup_design"),
        SummaryRow("start-up-aware design: neutral (rest) orientation", design.neutral_swivel, "rad", "height_range"),
        SummaryRow("start-up-aware design: height change of D over a turn", design.height_change, "m", "height_range"),
    ]
    return StartupFigureData(table=table, rows=tuple(rows), uncorrected=uncorrected, holding=holding, design=design)


def _distance(trajectory) -> np.ndarray:
    speed = np.abs(trajectory.speed)
    return np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(trajectory.time))])


def _draw_startup_comparison(data: StartupFigureData):
    from .backend import require_matplotlib

    if data.design is None:
        return _no_design_figure("Start-up from rest at the side handle", data.reason)
    Figure = require_matplotlib()
    figure = Figure(figsize=(15, 5), layout="constrained")
    paths, headings, moments = figure.subplots(1, 3)
    for key, label, color in _CHAIRS:
        run, hold = data.uncorrected[key], data.holding[key]
        window = run.metrics.distance
        distance = _distance(run.trajectory)
        keep = distance <= window + 1e-9
        swing = math.degrees(run.metrics.heading_excursion)
        paths.plot(run.trajectory.x[keep], run.trajectory.y[keep], color=color, label=f"{label}: swing {swing:.0f} deg")
        headings.plot(distance[keep], np.degrees(run.trajectory.heading[keep]), color=color, label=label)
        held = _distance(hold.trajectory)
        inside = held <= hold.metrics.distance + 1e-9
        moments.plot(
            held[inside],
            hold.trajectory.free_moment[inside],
            color=color,
            label=f"{label}: peak {hold.metrics.peak_free_moment:.2f} N m",
        )
    paths.set_aspect("equal", adjustable="datalim")
    paths.set(xlabel="x [m]", ylabel="y [m]", title="Path from rest, caregiver holds the speed only")
    headings.set(xlabel="distance [m]", ylabel="heading [deg]", title="Heading: the start-up swing")
    moments.set(
        xlabel="distance [m]", ylabel="free moment [N m]", title="Free moment of a caregiver holding the heading"
    )
    for ax in (paths, headings, moments):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    design = data.design
    figure.suptitle(
        f"Start-up from rest at the side handle: start-up-aware design cant {design.cant:.4f} rad, "
        f"rake {design.rake:.4f} rad, bank {design.bank:.4f} rad (rests at "
        f"{math.degrees(design.neutral_swivel):.0f} deg, D rises and falls "
        f"{1000 * design.height_change:.1f} mm)",
        fontsize=10,
    )
    return figure


_COMPARISON_CAPTION = (
    "Pushing from rest at the side handle, the castor starting in its neutral (lowest-D) orientation. "
    "Left and middle: a caregiver who holds the speed and lets the chair turn; the cant-only chair swings "
    "round before it runs straight, the start-up-aware design (rake and bank move the neutral orientation "
    "toward trailing) swings less; the vertical axis never stops turning. Right: the free moment a caregiver "
    "needs to hold the heading instead."
)
#: the caption of either start-up figure where the vehicle has no start-up-aware design
_NO_DESIGN_CAPTION = (
    "This vehicle has no start-up-aware design, so this part shows none: {reason}. The rest of the "
    "report does not depend on it."
)


def _caption(text: str):
    return lambda data: _NO_DESIGN_CAPTION.format(reason=data.reason.rstrip(".")) if data.design is None else text


#: the start-up comparison: vertical axis, cant-only and start-up-aware design pushed from rest
STARTUP_COMPARISON = FigureSpec(
    applies=_asked,
    name="fig6b_startup",
    title="start-up from rest: vertical axis, cant only and the start-up-aware design",
    caption=_caption(_COMPARISON_CAPTION),
    compute=_startup_comparison,
    draw=_draw_startup_comparison,
)


def _neutral_map(context: ReportContext) -> NeutralMapData:
    from ..vehicle.startup import neutral_map
    from ..vehicle.startup_design import DEFAULT_VARIABLE_BOUNDS

    design, reason = _design_or_reason(context)
    if design is None:
        return NeutralMapData(table=_no_design_table(reason), map=None, design=None, reason=reason)
    castor = design.designed.castors[design.castor_index].castor
    rakes = np.linspace(*DEFAULT_VARIABLE_BOUNDS["rake"], MAP_POINTS)
    banks = np.linspace(*DEFAULT_VARIABLE_BOUNDS["bank"], MAP_POINTS)
    found = neutral_map(castor, rakes, banks)
    rake, bank = np.meshgrid(rakes, banks, indexing="ij")
    table = {
        "rake": rake.ravel(),
        "bank": bank.ravel(),
        "neutral_swivel": found.neutral_swivel.ravel(),
        "height_change": found.height_change.ravel(),
    }
    plain = neutral_map(castor, [0.0], [0.0])
    rows = (
        SummaryRow(
            f"neutral orientation at cant {found.cant:.4f} rad with rake and bank 0",
            plain.neutral_swivel[0, 0],
            "rad",
            "neutral_map",
        ),
    )
    return NeutralMapData(table=table, rows=rows, map=found, design=design)


def _draw_neutral_map(data: NeutralMapData):
    from .backend import require_matplotlib

    if data.design is None:
        return _no_design_figure("Neutral orientation and height change of D over rake and bank", data.reason)
    Figure = require_matplotlib()
    figure = Figure(figsize=(12, 5), layout="constrained")
    left, right = figure.subplots(1, 2)
    found, design = data.map, data.design
    assert found is not None and design is not None  # the no-design case returned above
    extent = np.degrees([found.bank[0], found.bank[-1], found.rake[0], found.rake[-1]])
    neutral = np.degrees(found.neutral_swivel)
    image = left.imshow(
        neutral, origin="lower", extent=extent, aspect="auto", cmap="twilight_shifted", vmin=-180, vmax=180
    )
    # no contour lines across the wrap at +-180 deg, where the angle jumps
    away = np.ma.masked_where(np.abs(neutral) > 160, neutral)
    lines = left.contour(
        np.degrees(found.bank),
        np.degrees(found.rake),
        away,
        levels=[-135, -90, -60, -45, -30, -15, 0, 15, 30, 45, 60, 90, 135],
        colors="k",
        linewidths=0.7,
    )
    left.clabel(lines, fmt="%g deg", fontsize=7)
    figure.colorbar(image, ax=left, label="neutral (rest) orientation [deg]")
    height = 1000 * found.height_change
    shade = right.imshow(height, origin="lower", extent=extent, aspect="auto", cmap="viridis")
    figure.colorbar(shade, ax=right, label="height change of D [mm]")
    limit = design.limits.max_height_change
    if limit is not None:
        right.contour(
            np.degrees(found.bank),
            np.degrees(found.rake),
            height,
            levels=[1000 * limit],
            colors="w",
            linewidths=1.5,
            linestyles="--",
        )
    for ax in (left, right):
        ax.plot(
            math.degrees(design.bank), math.degrees(design.rake), "r*", markersize=14, label="start-up-aware design"
        )
        ax.plot(0.0, 0.0, "wo", markeredgecolor="k", label="rake and bank 0")
        ax.set(xlabel="bank [deg]", ylabel="rake [deg]")
        ax.legend(fontsize=8, loc="lower left")
    left.set_title(f"Where the castor rests (0: trailing), cant {found.cant:.4f} rad")
    right.set_title(
        "How far D rises and falls over a turn"
        + (f" (dashed: the {1000 * limit:g} mm limit)" if limit is not None else "")
    )
    return figure


#: the neutral orientation and the height change of D over rake and bank at the designed cant
NEUTRAL_MAP = FigureSpec(
    applies=_asked,
    name="fig6c_neutral_map",
    title="neutral orientation and height change of D over rake and bank",
    caption=_caption(
        "Where the castor rests (its neutral, lowest-D orientation; 0 deg is trailing) and how far its "
        "mount point D rises and falls over a turn of the fork, over rake and bank at the start-up-aware "
        "design's cant. Turning the rest position toward trailing costs height change: the star is the "
        "design, the dashed line the height limit it keeps."
    ),
    compute=_neutral_map,
    draw=_draw_neutral_map,
)
