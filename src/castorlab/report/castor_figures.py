"""The report's figures of the castor alone (0 to 4): its picture, its lateral force, the height of D, the bending moment.

Figure 0 draws the castor at the designed cant with the report's symbols; figures 1 to 4 sweep the
cant over :data:`~castorlab.report.data.REPORT_CANTS` on the castor of the chair: the lateral force
per newton of load against swivel (with the cosine approximation and the paper's check) and against
the load, the height of the mount point D over a turn of the fork, and the swivel-bearing bending
moment. With rig data, figures 1 and 2 show the measured points.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..castor.cosine import cosine_difference, cosine_lateral_force
from ..castor.design import Castor
from . import plots
from .data import (
    DEFAULT_ROLLING_RESISTANCE,
    REFERENCE_CASTOR,
    SWIVEL_DEGREES,
    FigureData,
    MeasuredPoints,
    ReportContext,
    SummaryRow,
)
from .spec import FigureSpec
from .words import PER_LOAD

__all__ = [
    "COLORS",
    "PUBLISHED_DIFFERENCE",
    "CosineComparison",
    "CantCurves",
    "HeightCurves",
    "CastorPicture",
    "CASTOR_PICTURE",
    "LATERAL_FORCE_VS_SWIVEL",
    "LATERAL_FORCE_VS_LOAD",
    "HEIGHT_VS_SWIVEL",
    "BENDING_MOMENT",
]

#: line colors of the report's cants, in order (gray: the vertical axis)
COLORS = ("tab:gray", "tab:blue", "tab:green", "tab:orange", "tab:red")
#: the published check of spec section 4: cant (rad) -> max |F_t/F_n full - cosine| as printed
PUBLISHED_DIFFERENCE = ((0.1, "0.0045"), (0.2, "0.0089"))


@dataclass(frozen=True, eq=False, kw_only=True)
class CosineComparison(FigureData):
    """Figure 1's data: full model and cosine approximation over the swivel circle.

    Parameters
    ----------
    cants : tuple of float, rad
        The cants of the curves.
    max_difference, rms_difference : ndarray
        Per cant: largest absolute and RMS difference of F_t/F_n (dimensionless).
    rolling_resistance : float
        f_r of the full model (dimensionless).
    measured : MeasuredPoints or None
        Measured F_t/F_n against swivel (deg) at cant 0.1 rad and 60.3 N, if the rig data has them.
    """

    cants: tuple
    max_difference: np.ndarray
    rms_difference: np.ndarray
    rolling_resistance: float
    measured: MeasuredPoints | None = None


@dataclass(frozen=True, eq=False, kw_only=True)
class CantCurves(FigureData):
    """Data of a figure with one curve per cant.

    Parameters
    ----------
    cants : tuple of float, rad
        The cants of the curves, in the table's column order.
    measured : mapping of float to MeasuredPoints, optional
        Cant (rad) -> measured points, when the rig data has them.
    """

    cants: tuple
    measured: Mapping[float, MeasuredPoints] = field(default_factory=dict)


def _column(prefix: str, cant: float) -> str:
    return f"{prefix}_cant_{cant:g}"


def _cant_styles(cants) -> dict:
    return {f"cant {c:g}": dict(color=color) for c, color in zip(cants, COLORS)}


def _rig_points(context: ReportContext, pick, x) -> MeasuredPoints | None:
    """Measured F_t/F_n of the rig trials where ``pick(trials)`` holds, against ``x(trials)``; None if none."""
    if context.rig is None:
        return None
    trials = context.rig.trials
    chosen = pick(trials)
    if not chosen.any():
        return None
    return MeasuredPoints(
        x=x(trials)[chosen],
        y=trials["normalized_lateral_force"][chosen],
        spread=trials["normalized_lateral_force_std"][chosen],
    )


# ---------------------------------------------------------------------- figure 0: the castor and its symbols
@dataclass(frozen=True, eq=False, kw_only=True)
class CastorPicture(FigureData):
    """Figure 0's data: the castor on the chair at the designed cant, drawn at one swivel angle.

    Parameters
    ----------
    castor : Castor
        The castor at the designed cant.
    swivel : float, rad
        The swivel angle drawn.
    normal_force : float, N
        The castor's load pushed straight (the contact-force arrow).
    rolling_resistance : float
        The castor's f_r (N per newton of load).
    """

    castor: Castor
    swivel: float
    normal_force: float
    rolling_resistance: float


def _castor_picture(context: ReportContext) -> CastorPicture:
    chair = context.chair
    castor = context.castor.replace(cant=chair.designed_cant)
    swivel = np.radians(30.0)
    index = context.designed[0]
    normal = chair.answer.wheel_loads[2 + index]
    fr = float(context.vehicle.castors[index].rolling_resistance)
    kin = castor.kinematics(swivel)
    force = castor.loads(swivel, normal, fr).contact_force
    names = ("D", "A", "C", "w", "s", "l", "t", "n", "F_C")
    values = np.array([kin.D, kin.A, kin.C, kin.w, kin.s, kin.l, kin.t, kin.n, force])
    table = {"symbol": np.array(names, dtype=object), "x": values[:, 0], "y": values[:, 1], "z": values[:, 2]}
    return CastorPicture(table=table, castor=castor, swivel=float(swivel), normal_force=normal, rolling_resistance=fr)


#: figure 0: the castor at the designed cant, with the symbols of the report
CASTOR_PICTURE = FigureSpec(
    name="fig0_castor_symbols",
    title="the castor at the designed cant, and what its symbols mean",
    caption=lambda data: (
        f"The castor of this chair at the designed cant, turned to a swivel of {np.degrees(data.swivel):.0f} deg, "
        f"loaded with its {data.normal_force:.3g} N of the straight push; the legend defines every symbol of the "
        "report (see also the glossary). Read off which way the swivel axis w leans, where the mount point D sits "
        "above the contact point C, and that the ground force F_C pushes the wheel sideways along t."
    ),
    compute=_castor_picture,
    draw=lambda data: plots.draw_castor(
        data.castor, data.swivel, normal_force=data.normal_force, rolling_resistance=data.rolling_resistance
    ),
    cost=0.8,
    draw_cost=0.32,
)


# ---------------------------------------------------------------------- figure 1
def _lateral_force_vs_swivel(context: ReportContext) -> CosineComparison:
    castor, fr = context.castor, context.rolling_resistance
    cants = np.array(context.cants)
    swivel = np.radians(SWIVEL_DEGREES)
    full = castor.replace(cant=cants[:, None]).loads(swivel, 1.0, fr).lateral_force
    cosine = cosine_lateral_force(cants[:, None], swivel, 1.0, rake=castor.rake)
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[_column("full", cant)] = full[i]
        table[_column("cosine", cant)] = cosine[i]
    rows = []
    # the paper's check is made on the paper's castor, whatever castor the chair has
    reference = Castor.preset(REFERENCE_CASTOR)
    published = cosine_difference(
        reference.replace(cant=np.array([c for c, _ in PUBLISHED_DIFFERENCE])), DEFAULT_ROLLING_RESISTANCE
    )
    for (cant, printed), peak in zip(PUBLISHED_DIFFERENCE, published.max_difference):
        rows.append(
            SummaryRow(
                f"paper check: max |F_t/F_n full - cosine|, {REFERENCE_CASTOR} castor, cant {cant:g} "
                f"rad, f_r {DEFAULT_ROLLING_RESISTANCE:g}",
                peak,
                PER_LOAD,
                f"cosine_difference (published: {printed})",
            )
        )
    difference = cosine_difference(castor.replace(cant=cants), fr)
    source = "from the data" if context.rig is not None else "default"
    for cant, peak, rms in zip(cants, difference.max_difference, difference.rms_difference):
        if cant > 0:
            rows.append(
                SummaryRow(
                    f"max |F_t/F_n full - cosine|, cant {cant:g} rad",
                    peak,
                    PER_LOAD,
                    f"cosine_difference, f_r = {fr:.4g} ({source})",
                )
            )
            rows.append(
                SummaryRow(f"RMS (F_t/F_n full - cosine), cant {cant:g} rad", rms, PER_LOAD, "cosine_difference")
            )
    measured = _rig_points(
        context,
        lambda trials: np.isclose(trials["cant"], 0.1) & np.isclose(trials["nominal_normal_force"], 60.3),
        lambda trials: np.degrees(trials["swivel"]),
    )
    return CosineComparison(
        table=table,
        rows=tuple(rows),
        cants=tuple(cants),
        max_difference=difference.max_difference,
        rms_difference=difference.rms_difference,
        rolling_resistance=fr,
        measured=measured,
    )


def _draw_lateral_force_vs_swivel(data: CosineComparison):
    # one legend entry per cant (its color); the title says solid is the full model, dashed the cosine
    curves: dict[str, np.ndarray] = {}
    styles: dict[str, dict[str, object]] = {}
    for cant, color in zip(data.cants, COLORS):
        curves[f"{cant:g}"] = data.table[_column("full", cant)]
        curves[f"_cosine, cant {cant:g}"] = data.table[_column("cosine", cant)]
        styles[f"{cant:g}"] = dict(color=color)
        styles[f"_cosine, cant {cant:g}"] = dict(color=color, linestyle="--", linewidth=1)
    lines = [
        f"{f'cant {cant:g} rad':>15}  {peak:.4f}  {rms:.4f}"
        for cant, peak, rms in zip(data.cants, data.max_difference, data.rms_difference)
        if cant > 0
    ]
    note = "full - cosine:   max     RMS\n" + "\n".join(lines)
    points = None
    if data.measured is not None:
        label = "measured, cant 0.1, 60.3 N"
        points = {label: (data.measured.x, data.measured.y, data.measured.spread)}
        styles[label] = dict(color="black")
    return plots.plot_curves(
        np.degrees(data.table["swivel"]),
        curves,
        styles=styles,
        points=points,
        note=note,
        xlabel="swivel angle [deg]",
        ylabel="F_t / F_n [N per newton of load]",
        legend_title="cant [rad]",
        title=f"Lateral force per newton of load, full model (solid) and cosine approximation (dashed), "
        f"f_r = {data.rolling_resistance:.4f}",
    )


#: figure 1: F_t/F_n against swivel, full model and cosine approximation, the published check
LATERAL_FORCE_VS_SWIVEL = FigureSpec(
    name="fig1_lateral_force_vs_swivel",
    title="lateral force against swivel angle, full model and cosine approximation",
    caption=lambda data: (
        "Lateral force per newton of load F_t/F_n against the swivel angle, for cants 0 to 0.2 rad: the full model "
        "(solid) and the cosine approximation cant cos(swivel) (dashed)"
        + (", with the measured means and spread at cant 0.1 rad and 60.3 N" if data.measured is not None else "")
        + ". Read off the side force a cant gives at each orientation of the fork (largest when the wheel trails "
        "straight, swivel 0) and, in the box, how far the simple formula is off."
    ),
    compute=_lateral_force_vs_swivel,
    draw=_draw_lateral_force_vs_swivel,
    cost=0.35,
    draw_cost=0.19,
)


# ---------------------------------------------------------------------- figure 2
def _lateral_force_vs_load(context: ReportContext) -> CantCurves:
    castor, fr, rig = context.castor, context.rolling_resistance, context.rig
    normal_force = np.linspace(10.0, 100.0, 91)
    table = {"normal_force": normal_force}
    measured = {}
    for cant in np.array(context.cants):
        model = np.full(normal_force.shape, float(castor.replace(cant=cant).loads(0.0, 1.0, fr).lateral_force))
        table[_column("model", cant)] = model
        if rig is not None and np.isfinite(rig.castor_weight):
            # the sensor misses the castor's weight W: F_t/F_n,measured = k (F_n + W) / F_n
            table[_column("model_with_castor_weight", cant)] = model * (normal_force + rig.castor_weight) / normal_force
        points = _rig_points(
            context,
            lambda trials, cant=cant: np.isclose(trials["cant"], cant) & np.isclose(trials["swivel"], 0.0),
            lambda trials: trials["normal_force"],
        )
        if points is not None:
            measured[float(cant)] = points
    return CantCurves(table=table, cants=tuple(context.cants), measured=measured)


def _draw_lateral_force_vs_load(data: CantCurves):
    curves, styles, points = {}, {}, {}
    for cant, color in zip(data.cants, COLORS):
        curves[f"model, cant {cant:g}"] = data.table[_column("model", cant)]
        styles[f"model, cant {cant:g}"] = dict(color=color)
        weighted = _column("model_with_castor_weight", cant)
        if weighted in data.table:
            curves[f"with castor weight, cant {cant:g}"] = data.table[weighted]
            styles[f"with castor weight, cant {cant:g}"] = dict(color=color, linestyle=":")
        if cant in data.measured:
            measured = data.measured[cant]
            points[f"measured, cant {cant:g}"] = (measured.x, measured.y, measured.spread)
            styles[f"measured, cant {cant:g}"] = dict(color=color)
    any_measured = bool(data.measured)
    return plots.plot_curves(
        data.table["normal_force"],
        curves,
        styles=styles,
        points=points or None,
        xlabel="normal force F_n" + (" (as measured)" if any_measured else "") + " [N]",
        ylabel="F_t / F_n at swivel 0 [N per newton of load]",
        legend_title="cant [rad]",
        title="Lateral force per newton of load against load"
        + ("" if any_measured else " (model only: no measured data given)"),
    )


def _lateral_force_vs_load_caption(data: CantCurves) -> str:
    if data.measured:
        return (
            "Lateral force per newton of load at swivel 0 against the normal force: the massless model (flat "
            "lines), the model with the castor weight the sensor above it misses (dotted), and the measured "
            "means and spread. Read off from which load on the massless model fits: below it, the castor's own "
            "weight makes the measured values rise."
        )
    return (
        "Lateral force per newton of load at swivel 0 against the normal force, from the model (no measured data "
        "were given: add them with --data). Read off that the side force is proportional to the load, so the "
        "cant that balances a push does not depend on the occupant's weight."
    )


#: figure 2: F_t/F_n at swivel 0 against normal force, with the castor weight when measured
LATERAL_FORCE_VS_LOAD = FigureSpec(
    name="fig2_lateral_force_vs_load",
    title="lateral force at swivel 0 against normal force",
    caption=_lateral_force_vs_load_caption,
    compute=_lateral_force_vs_load,
    draw=_draw_lateral_force_vs_load,
    cost=0.3,
    draw_cost=0.155,
)


# ---------------------------------------------------------------------- figure 3
@dataclass(frozen=True, eq=False, kw_only=True)
class HeightCurves(CantCurves):
    """Figure 3's data: the height of D per cant, and at the designed cant.

    Parameters
    ----------
    designed_cant : float, rad
        The designed cant (its curve is the ``height_designed`` column).
    """

    designed_cant: float


def _height_vs_swivel(context: ReportContext) -> HeightCurves:
    castor = context.castor
    cants = np.array(context.cants)
    swivel = np.radians(SWIVEL_DEGREES)
    heights = castor.replace(cant=cants[:, None]).kinematics(swivel).height
    ranges = castor.replace(cant=cants).height_range()
    designed = context.chair.designed_cant
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[_column("height", cant)] = heights[i]
    table["height_designed"] = castor.replace(cant=designed).kinematics(swivel).height
    neutral = {
        "cant": cants,
        "neutral_swivel": ranges.neutral_swivel,
        "min_height": ranges.min_height,
        "peak_to_peak": ranges.peak_to_peak,
    }
    reference = int(np.argmin(np.abs(cants - 0.1)))
    published = context.published_castor and np.isclose(cants[reference], 0.1)
    rows = (
        SummaryRow(
            ("paper check: " if published else "") + f"height change of D over a turn, cant {cants[reference]:g} rad",
            ranges.peak_to_peak[reference],
            "m",
            "height_range" + (" (published: about 10 mm)" if published else ""),
        ),
        SummaryRow(
            f"neutral (lowest-D) swivel angle, cant {cants[reference]:g} rad",
            ranges.neutral_swivel[reference],
            "rad",
            "height_range",
        ),
    )
    return HeightCurves(
        table=table, rows=rows, extra_tables={"neutral": neutral}, cants=tuple(cants), designed_cant=designed
    )


def _draw_height_vs_swivel(data: HeightCurves):
    curves = {f"cant {c:g}": 1000 * data.table[_column("height", c)] for c in data.cants}
    styles = _cant_styles(data.cants)
    label = f"designed, {np.degrees(data.designed_cant):.2f} deg"
    curves[label] = 1000 * data.table["height_designed"]
    styles[label] = dict(color="black", linewidth=2.2)
    return plots.plot_curves(
        np.degrees(data.table["swivel"]),
        curves,
        styles=styles,
        xlabel="swivel angle [deg]",
        ylabel="height of D above the ground [mm]",
        legend_title="cant [rad]",
        title="Height of the mount point D over a turn of the fork",
    )


#: figure 3: height of D over a turn of the fork
HEIGHT_VS_SWIVEL = FigureSpec(
    name="fig3_height_vs_swivel",
    title="height of the mount point D against swivel angle",
    caption="Height above the ground of the mount point D (where the swivel axis meets the chair, at the top of the "
    "castor stem) over a full turn of the fork, for cants 0 to 0.2 rad and the designed cant (black). Read off "
    "how far the front of the chair rises and falls when the castor turns round: a vertical axis keeps it "
    "level, a tilted one lifts it most with the wheel on the side the top of the axis leans to.",
    compute=_height_vs_swivel,
    draw=_draw_height_vs_swivel,
    cost=0.3,
    draw_cost=0.17,
)


# ---------------------------------------------------------------------- figure 4
def _bending_moment(context: ReportContext) -> CantCurves:
    cants = np.array(context.cants)
    swivel = np.radians(SWIVEL_DEGREES)
    bending = context.castor.replace(cant=cants[:, None]).loads(swivel, 1.0, context.rolling_resistance)
    bending = bending.swivel_bending_moment
    table = {"swivel": swivel}
    rows = []
    for i, cant in enumerate(cants):
        table[_column("bending_per_newton", cant)] = bending[i]
        rows.append(
            SummaryRow(
                f"max swivel-bearing bending moment per newton of load, cant {cant:g} rad",
                bending[i].max(),
                "N m per newton of load",
                "Loads.swivel_bending_moment / F_n over the swivel circle",
            )
        )
    return CantCurves(table=table, rows=tuple(rows), cants=tuple(cants))


def _draw_bending_moment(data: CantCurves):
    return plots.plot_curves(
        np.degrees(data.table["swivel"]),
        {f"cant {c:g}": data.table[_column("bending_per_newton", c)] for c in data.cants},
        styles=_cant_styles(data.cants),
        xlabel="swivel angle [deg]",
        ylabel="swivel-bearing bending moment [N m per newton of load]",
        legend_title="cant [rad]",
        title="Swivel-bearing bending moment per newton of load",
    )


#: figure 4: swivel-bearing bending moment per newton against swivel
BENDING_MOMENT = FigureSpec(
    name="fig4_bending_moment",
    title="swivel-bearing bending moment against swivel angle",
    caption="Bending moment in the swivel bearing per newton of load on the castor, against the swivel angle, for "
    "cants 0 to 0.2 rad (the same unit as the summary). Multiply by the castor's load (summary) for the "
    "moment the bearing must carry. Read off how much more a tilted axis asks of it than a vertical one.",
    compute=_bending_moment,
    draw=_draw_bending_moment,
    cost=0.3,
    draw_cost=0.18,
)
