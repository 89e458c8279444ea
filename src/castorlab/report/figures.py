"""The report as a list of sections: one object per figure, and the summary rows without a figure.

Each :class:`FigureSpec` holds a figure's name (the stem of its PNG, SVG and CSV files), a title
(what it shows, in progress messages), its caption, ``compute(context) -> FigureData`` (the numbers
behind it and its summary rows, from the public API only) and ``draw(data) -> matplotlib Figure``.
A :class:`SummarySpec` gives summary rows that have no figure of their own (the rig analysis).
:data:`SECTIONS` lists them in the order of the summary table; :data:`FIGURES` are its figures.
The report (:mod:`castorlab.report.document`) is a loop over them.

Every figure can be computed and drawn on its own::

    context = report_context(Castor.preset("reference-treadmill"), Vehicle.preset("proof-of-concept-3-wheel"))
    data = HEIGHT_VS_SWIVEL.compute(context)
    HEIGHT_VS_SWIVEL.draw(data).savefig("fig3.png")

Computing needs only NumPy and SciPy; Matplotlib is imported when a figure is drawn.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from ..castor.cosine import cosine_difference, cosine_lateral_force
from . import plots
from .data import DEFAULT_ROLLING_RESISTANCE, SWIVEL_DEGREES, FigureData, MeasuredPoints, ReportContext, SummaryRow
from .vehicle_api import (DURATION, SPEED, design_chart_for, largest_eigenvalue_real_part, push_height_effect,
                          rms_free_moment, side_push_runs, steady, tipping)

__all__ = ["FigureSpec", "SummarySpec", "CosineComparison", "CantCurves", "ChartData", "RunsData",
           "ConditionsData", "LATERAL_FORCE_VS_SWIVEL", "LATERAL_FORCE_VS_LOAD", "HEIGHT_VS_SWIVEL",
           "BENDING_MOMENT", "DESIGN_CHART", "FREE_MOMENT_VS_TURN_RADIUS", "TRAJECTORIES", "RIG_ANALYSIS",
           "WHEELCHAIR_PULL_FORCE", "ShimmyData", "SHIMMY_CASE", "SHIMMY", "WEDGE", "PUSH_HEIGHT", "TIPPING", "SECTIONS", "FIGURES"]

#: line colors of the report's cants, in order (gray: the vertical axis)
COLORS = ("tab:gray", "tab:blue", "tab:green", "tab:orange", "tab:red")
#: the published check of spec section 4: cant (rad) -> max |F_t/F_n full - cosine| as printed
PUBLISHED_DIFFERENCE = ((0.1, "0.0045"), (0.2, "0.0089"))


def _always(context: ReportContext) -> bool:
    return True


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Parameters
    ----------
    name : str
        Stem of the figure's files (``<name>.png``, ``.svg``, ``.csv``); it starts with the
        figure's number, e.g. ``'fig3_height_vs_swivel'``.
    title : str
        What the figure shows, in one line (progress messages).
    caption : str
        Caption under the figure in the HTML page.
    compute : callable
        ``compute(context: ReportContext) -> FigureData``: the numbers behind the figure and its
        summary rows, from the public API.
    draw : callable
        ``draw(data: FigureData) -> matplotlib.figure.Figure``.
    applies : callable, optional
        ``applies(context) -> bool``: whether the report has this figure (default: always).

    Attributes
    ----------
    number : str
        The part of ``name`` before the first underscore (``'fig3'``).
    """

    name: str
    title: str
    caption: str
    compute: Callable[[ReportContext], FigureData]
    draw: Callable
    applies: Callable[[ReportContext], bool] = _always

    @property
    def number(self) -> str:
        """The figure's number, the part of its name before the first underscore."""
        return self.name.partition("_")[0]

    def csv_tables(self, data: FigureData) -> dict:
        """The CSV tables of the figure: file stem -> columns.

        Parameters
        ----------
        data : FigureData
            What :attr:`compute` returned.

        Returns
        -------
        dict of str to mapping of str to ndarray
            ``name`` -> the main table, ``<number>_<key>`` -> each extra table (SI units).
        """
        return {self.name: data.table, **{f"{self.number}_{key}": table for key, table in data.extra_tables.items()}}


@dataclass(frozen=True)
class SummarySpec:
    """Summary rows that have no figure of their own.

    Parameters
    ----------
    name : str
        What the rows are about (progress messages).
    title : str
        One line on what they show.
    compute : callable
        ``compute(context: ReportContext) -> tuple of SummaryRow``.
    applies : callable, optional
        ``applies(context) -> bool`` (default: always).
    """

    name: str
    title: str
    compute: Callable[[ReportContext], tuple]
    applies: Callable[[ReportContext], bool] = _always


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


@dataclass(frozen=True, eq=False, kw_only=True)
class ChartData(FigureData):
    """Figure 5a's data.

    Parameters
    ----------
    chart : castorlab.vehicle.cant_design.DesignChart
        Cant for zero free moment (rad) against push-bar offset (m) and castor load fraction.
    """

    chart: object


@dataclass(frozen=True, eq=False, kw_only=True)
class RunsData(FigureData):
    """Figure 6's data.

    Parameters
    ----------
    runs : mapping of str to castorlab.vehicle.simulate.Trajectory
        Label -> simulated run.
    """

    runs: Mapping[str, object]


@dataclass(frozen=True, eq=False, kw_only=True)
class ConditionsData(FigureData):
    """Figure 8's data: a per-trial value of two conditions and their t-test.

    Parameters
    ----------
    values : mapping of str to ndarray
        Condition -> per-trial pull force along the direction of travel, N.
    t : float
        t statistic of the two conditions' window means.
    p : float
        Its two-sided p-value.
    """

    values: Mapping[str, np.ndarray]
    t: float
    p: float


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
    return MeasuredPoints(x=x(trials)[chosen], y=trials["normalized_lateral_force"][chosen],
                          spread=trials["normalized_lateral_force_std"][chosen])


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
    published = cosine_difference(castor.replace(cant=np.array([c for c, _ in PUBLISHED_DIFFERENCE])),
                                  DEFAULT_ROLLING_RESISTANCE)
    for (cant, printed), peak in zip(PUBLISHED_DIFFERENCE, published.max_difference):
        rows.append(SummaryRow(f"published check: max |F_t/F_n full - cosine|, cant {cant:g} rad, "
                               f"f_r {DEFAULT_ROLLING_RESISTANCE:g}", peak, "1",
                               f"cosine_difference (published: {printed})"))
    difference = cosine_difference(castor.replace(cant=cants), fr)
    source = "from the data" if context.rig is not None else "default"
    for cant, peak, rms in zip(cants, difference.max_difference, difference.rms_difference):
        if cant > 0:
            rows.append(SummaryRow(f"max |F_t/F_n full - cosine|, cant {cant:g} rad", peak, "1",
                                   f"cosine_difference, f_r = {fr:.4g} ({source})"))
            rows.append(SummaryRow(f"RMS (F_t/F_n full - cosine), cant {cant:g} rad", rms, "1", "cosine_difference"))
    measured = _rig_points(context, lambda trials: np.isclose(trials["cant"], 0.1)
                           & np.isclose(trials["nominal_normal_force"], 60.3),
                           lambda trials: np.degrees(trials["swivel"]))
    return CosineComparison(table=table, rows=tuple(rows), cants=tuple(cants), max_difference=difference.max_difference,
                            rms_difference=difference.rms_difference, rolling_resistance=fr, measured=measured)


def _draw_lateral_force_vs_swivel(data: CosineComparison):
    curves, styles = {}, {}
    for cant, color in zip(data.cants, COLORS):
        curves[f"full, cant {cant:g}"] = data.table[_column("full", cant)]
        curves[f"cosine, cant {cant:g}"] = data.table[_column("cosine", cant)]
        styles[f"full, cant {cant:g}"] = dict(color=color)
        styles[f"cosine, cant {cant:g}"] = dict(color=color, linestyle="--", linewidth=1)
    lines = [f"{f'cant {cant:g} rad':>15}  {peak:.4f}  {rms:.4f}"
             for cant, peak, rms in zip(data.cants, data.max_difference, data.rms_difference) if cant > 0]
    note = "full - cosine:   max     RMS\n" + "\n".join(lines)
    points = None
    if data.measured is not None:
        label = "measured, cant 0.1, 60.3 N"
        points = {label: (data.measured.x, data.measured.y, data.measured.spread)}
        styles[label] = dict(color="black")
    return plots.plot_curves(
        np.degrees(data.table["swivel"]), curves, styles=styles, points=points, note=note,
        xlabel="swivel angle [deg]", ylabel="F_t / F_n",
        title=f"Normalized lateral force, full model (solid) and cosine approximation (dashed), "
              f"f_r = {data.rolling_resistance:.4f}")


#: figure 1: F_t/F_n against swivel, full model and cosine approximation, the published check
LATERAL_FORCE_VS_SWIVEL = FigureSpec(
    name="fig1_lateral_force_vs_swivel",
    title="lateral force against swivel angle, full model and cosine approximation",
    caption="Normalized lateral force F_t/F_n against swivel angle for cant 0 to 0.2 rad: the full model (solid) "
            "and the cosine approximation (dashed).",
    compute=_lateral_force_vs_swivel, draw=_draw_lateral_force_vs_swivel)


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
        points = _rig_points(context, lambda trials: np.isclose(trials["cant"], cant)
                             & np.isclose(trials["swivel"], 0.0), lambda trials: trials["normal_force"])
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
    return plots.plot_curves(data.table["normal_force"], curves, styles=styles, points=points or None,
                             xlabel="normal force (as measured) [N]", ylabel="F_t / F_n at swivel 0",
                             title="Normalized lateral force against load")


#: figure 2: F_t/F_n at swivel 0 against normal force, with the castor weight when measured
LATERAL_FORCE_VS_LOAD = FigureSpec(
    name="fig2_lateral_force_vs_load",
    title="lateral force at swivel 0 against normal force",
    caption="Normalized lateral force at swivel 0 against normal force. The massless model is flat; the castor's "
            "own weight (missed by a sensor above it) makes measured values rise at small loads.",
    compute=_lateral_force_vs_load, draw=_draw_lateral_force_vs_load)


# ---------------------------------------------------------------------- figure 3
def _height_vs_swivel(context: ReportContext) -> CantCurves:
    castor = context.castor
    cants = np.array(context.cants)
    swivel = np.radians(SWIVEL_DEGREES)
    heights = castor.replace(cant=cants[:, None]).kinematics(swivel).height
    ranges = castor.replace(cant=cants).height_range()
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[_column("height", cant)] = heights[i]
    neutral = {"cant": cants, "neutral_swivel": ranges.neutral_swivel, "min_height": ranges.min_height,
               "peak_to_peak": ranges.peak_to_peak}
    reference = int(np.argmin(np.abs(cants - 0.1)))
    rows = (SummaryRow("height change of D over a turn, cant 0.1 rad", ranges.peak_to_peak[reference], "m",
                       "height_range (published: about 10 mm)"),
            SummaryRow("neutral (lowest-D) swivel angle, cant 0.1 rad", ranges.neutral_swivel[reference], "rad",
                       "height_range"))
    return CantCurves(table=table, rows=rows, extra_tables={"neutral": neutral}, cants=tuple(cants))


def _draw_height_vs_swivel(data: CantCurves):
    neutral = data.extra_tables["neutral"]
    curves = {f"cant {c:g}": 1000 * data.table[_column("height", c)] for c in data.cants}
    styles = _cant_styles(data.cants)
    points = {"neutral (lowest D)": (np.degrees(neutral["neutral_swivel"]), 1000 * neutral["min_height"],
                                     np.zeros(len(data.cants)))}
    styles["neutral (lowest D)"] = dict(color="black")
    return plots.plot_curves(np.degrees(data.table["swivel"]), curves, styles=styles, points=points,
                             xlabel="swivel angle [deg]", ylabel="height of D [mm]",
                             title="Height of the mount point over a turn of the fork")


#: figure 3: height of D over a turn of the fork, the neutral orientation
HEIGHT_VS_SWIVEL = FigureSpec(
    name="fig3_height_vs_swivel",
    title="height of the mount point against swivel angle",
    caption="Height of the mount point D over a full turn of the fork; dots mark the neutral (lowest-D) "
            "orientation the castor takes at rest.",
    compute=_height_vs_swivel, draw=_draw_height_vs_swivel)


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
        rows.append(SummaryRow(f"max swivel bending moment per N, cant {cant:g} rad", bending[i].max(), "m",
                               "Loads.swivel_bending_moment / F_n over the swivel circle"))
    return CantCurves(table=table, rows=tuple(rows), cants=tuple(cants))


def _draw_bending_moment(data: CantCurves):
    return plots.plot_curves(
        np.degrees(data.table["swivel"]),
        {f"cant {c:g}": 1000 * data.table[_column("bending_per_newton", c)] for c in data.cants},
        styles=_cant_styles(data.cants), xlabel="swivel angle [deg]", ylabel="swivel bending moment per newton [mm]",
        title="Swivel-bearing bending moment per N of normal force")


#: figure 4: swivel-bearing bending moment per newton against swivel
BENDING_MOMENT = FigureSpec(
    name="fig4_bending_moment",
    title="swivel-bearing bending moment against swivel angle",
    caption="Swivel-bearing bending moment per newton of normal force against swivel angle.",
    compute=_bending_moment, draw=_draw_bending_moment)


# ---------------------------------------------------------------------- figure 5a
def _design_chart(context: ReportContext) -> ChartData:
    chair, handle = context.chair, context.handle
    chart = design_chart_for(context.vehicle, handle)
    table = {"offset": chart.offset}
    for fraction, cant in zip(chart.load_fraction, chart.cant):
        table[f"cant_load_fraction_{fraction:.2f}"] = cant
    rows = [SummaryRow(f"cant for zero free moment, {context.vehicle.name or 'vehicle'} at {handle}",
                       chair.designed_cant, "rad", f"zero_moment_cant (straight, {SPEED:g} m/s)"),
            SummaryRow("push force in straight motion", chair.designed_push_force, "N", "steady_state"),
            SummaryRow("free moment needed with a vertical axis", steady(chair.vertical, handle).free_moment, "N m",
                       "steady_state (+ counter-clockwise)")]
    for grade in (0.02, -0.02):
        rows.append(SummaryRow(f"free moment with the designed cant on a {100 * grade:+.0f} % grade",
                               steady(chair.canted, handle, grade=grade).free_moment, "N m",
                               "steady_state: slopes break the balance"))
    return ChartData(table=table, rows=tuple(rows), chart=chart)


#: figure 5a: cant for zero free moment against push-bar offset; the designed cant
DESIGN_CHART = FigureSpec(
    name="fig5a_design_chart",
    title="design chart: cant for zero free moment against push-bar offset",
    caption="Design chart: the cant that zeroes the caregiver's free moment in straight motion, against push-bar "
            "offset, for several castor load fractions.",
    compute=_design_chart, draw=lambda data: plots.plot_design_chart(data.chart))


# ---------------------------------------------------------------------- figure 5b
def _free_moment_vs_turn_radius(context: ReportContext) -> FigureData:
    chair, handle = context.chair, context.handle
    radii = np.geomspace(1.0, 50.0, 40)
    table = {"turn_radius": radii}
    for label, vehicle in (("vertical", chair.vertical), ("designed", chair.canted)):
        table[f"{label}_left"] = steady(vehicle, handle, turn_radius=radii).free_moment
        table[f"{label}_right"] = steady(vehicle, handle, turn_radius=-radii).free_moment
    return FigureData(table=table)


def _draw_free_moment_vs_turn_radius(data: FigureData):
    table = data.table
    return plots.plot_free_moment_vs_radius(
        table["turn_radius"], {"vertical axis": (table["vertical_left"], table["vertical_right"]),
                               "designed cant": (table["designed_left"], table["designed_right"])})


#: figure 5b: free moment in steady turns, vertical axis and designed cant
FREE_MOMENT_VS_TURN_RADIUS = FigureSpec(
    name="fig5b_free_moment_vs_turn_radius",
    title="free moment in steady turns, vertical axis against the designed cant",
    caption="Free moment the caregiver must add in steady turns, vertical axis against the designed cant (left "
            "turns solid, right turns dashed).",
    compute=_free_moment_vs_turn_radius, draw=_draw_free_moment_vs_turn_radius)


# ---------------------------------------------------------------------- figure 6
def _trajectories(context: ReportContext) -> RunsData:
    chair, handle = context.chair, context.handle
    rows = [SummaryRow(f"largest eigenvalue real part of straight running at {SPEED:g} m/s, {label}",
                       largest_eigenvalue_real_part(vehicle, handle), "1/s", "linearize (negative: stable)")
            for label, vehicle in (("vertical axis", chair.vertical), ("designed cant", chair.canted))]
    runs = side_push_runs(chair)
    (_, vertical_free), (vertical_held_label, vertical_held), (_, canted_free), (canted_held_label, canted_held) = \
        runs.items()
    started = "simulate, started at speed with the castor trailing"
    rows += [SummaryRow(f"heading change in {DURATION:g} s, vertical axis, constant side push",
                        vertical_free.heading[-1], "rad", started),
             SummaryRow(f"heading change in {DURATION:g} s, designed cant, constant side push",
                        canted_free.heading[-1], "rad", started)]
    for label, run in ((vertical_held_label, vertical_held), (canted_held_label, canted_held)):
        rows.append(SummaryRow(f"RMS free moment after 20 s, {label}", rms_free_moment(run, 20.0), "N m",
                               "simulate from rest, PD heading hold"))
    table = {"time": vertical_free.time}
    for index, run in enumerate(runs.values()):
        for key in ("x", "y", "heading", "free_moment"):
            table[f"run{index + 1}_{key}"] = getattr(run, key)
    labels = {"run": np.array([f"run{i + 1}" for i in range(len(runs))], dtype=object),
              "label": np.array(list(runs), dtype=object)}
    return RunsData(table=table, rows=tuple(rows), extra_tables={"runs": labels}, runs=runs)


#: figure 6: simulated side pushing; the eigenvalues of straight running
TRAJECTORIES = FigureSpec(
    name="fig6_trajectories",
    title=f"simulated pushing from the side (4 runs of {DURATION:g} s)",
    caption="Simulated pushing from the side bar: without correction the vertical axis veers into circles and the "
            "designed cant runs straight; a heading-holding caregiver needs a constant twist with the vertical "
            "axis and almost none with the cant (after the start).",
    compute=_trajectories, draw=lambda data: plots.plot_trajectories(data.runs))


# ---------------------------------------------------------------------- the rig analysis (no figure)
def _rig_rows(context: ReportContext) -> tuple:
    rig = context.rig
    worst = int(np.argmax(rig.rmse_by_condition["rmse"]))
    return (
        SummaryRow("castor weight missed by the sensor (estimate)", rig.castor_weight, "N", "analyze_rig"),
        SummaryRow("rolling-resistance coefficient used for the model", context.rolling_resistance, "1",
                   "weight-corrected mean at the largest load"),
        SummaryRow("regression of f_r on cant: slope", rig.regression["slope"], "1/rad", "scipy.stats.linregress"),
        SummaryRow("regression of f_r on cant: p-value", rig.regression["pvalue"], "1", "scipy.stats.linregress"),
        SummaryRow(f"largest RMSE of F_t/F_n against the model (cant {rig.rmse_by_condition['cant'][worst]:g}, "
                   f"{rig.rmse_by_condition['nominal_normal_force'][worst]:g} N)",
                   rig.rmse_by_condition["rmse"][worst], "1", "analyze_rig"),
    )


#: rows of the rig analysis (castor weight, f_r and its regression, worst RMSE)
RIG_ANALYSIS = SummarySpec(
    name="rig analysis", title="castor weight, rolling resistance and model error of the rig trials",
    compute=_rig_rows, applies=lambda context: context.rig is not None)


# ---------------------------------------------------------------------- figure 8
def _wheelchair_pull_force(context: ReportContext) -> ConditionsData:
    analysis = context.wheelchair
    test, normal = analysis.pull_force_test, analysis.castor_normal_force_test
    a, b = analysis.conditions
    rows = (SummaryRow(f"pull force, {a}", test["mean_0"], "N", "analyze_wheelchair (projected on travel)"),
            SummaryRow(f"pull force, {b}", test["mean_1"], "N", "analyze_wheelchair"),
            SummaryRow(f"t-test of the pull force, {a} vs {b}: t", test["t"], "1",
                       "scipy.stats.ttest_ind, 1-s windows"),
            SummaryRow(f"t-test of the pull force, {a} vs {b}: p", test["p"], "1", "scipy.stats.ttest_ind"),
            SummaryRow("t-test of the castor normal force: p", normal["p"], "1", "scipy.stats.ttest_ind"))
    trials = analysis.trials
    values = {c: trials["pull_force"][trials["condition"] == c] for c in analysis.conditions}
    return ConditionsData(table={k: np.asarray(v) for k, v in trials.items()}, rows=rows, values=values,
                          t=test["t"], p=test["p"])


def _draw_wheelchair_pull_force(data: ConditionsData):
    return plots.plot_conditions(data.values, ylabel="pull force along the direction of travel [N]",
                                 title="Wheelchair trials: pull force per trial",
                                 note=f"t = {data.t:.3g}, p = {data.p:.3g} (1-s windows)")


#: figure 8: wheelchair trials, pull force per trial and the t-tests
WHEELCHAIR_PULL_FORCE = FigureSpec(
    name="fig8_wheelchair_pull_force",
    title="wheelchair trials: pull force per trial and the t-test",
    caption="Wheelchair trials: pull force along the direction of travel, per trial.",
    compute=_wheelchair_pull_force, draw=_draw_wheelchair_pull_force,
    applies=lambda context: context.wheelchair is not None)


# ---------------------------------------------------------------------- figure 5c
def _push_height(context: ReportContext) -> FigureData:
    effect = push_height_effect(context.vehicle, context.handle)
    heights = effect["handle_height"]
    middle = int(np.argmin(np.abs(heights - float(context.vehicle.handle(context.handle).z))))
    rows = [SummaryRow("castor load at rest", effect["castor_load_at_rest"][0], "N",
                       "steady_state at 0 m/s (what a scale shows)"),
            SummaryRow(f"castor load pushed at {context.handle} ({heights[middle]:g} m up)",
                       effect["castor_load_pushed"][middle], "N", "steady_state, whole-body balance")]
    for i in (0, -1):
        rows.append(SummaryRow(f"cant for zero free moment, push {heights[i]:g} m up", effect["zero_moment_cant"][i],
                               "rad", "zero_moment_cant (push-height table)"))
    return FigureData(table=effect, rows=tuple(rows))


def _draw_push_height(data: FigureData):
    table = data.table
    cants = ", ".join(f"{h:g} m: {c:.4f} rad" for h, c in zip(table["handle_height"], table["zero_moment_cant"]))
    return plots.plot_curves(table["handle_height"], {"castor load pushed": table["castor_load_pushed"],
                                                      "castor load at rest": table["castor_load_at_rest"]},
                             xlabel="handle height [m]", ylabel="castor normal force [N]",
                             title="The push loads the castor: whole-body balance",
                             note="cant for zero free moment\n" + cants.replace(", ", "\n"))


#: figure 5c: the castor's load and the design against the height of the push
PUSH_HEIGHT = FigureSpec(
    name="fig5c_push_height",
    title="push height: the castor's load at rest and pushed, and the design",
    caption="The castor's normal force at rest (a kitchen scale) and pushed at the handle, against the handle's "
            "height (whole-body balance: a push high on the chair pitches it onto its castor). The note lists the "
            "cant that zeroes the free moment at each height: the higher the push, the less cant.",
    compute=_push_height, draw=_draw_push_height)


def _tipping_rows(context: ReportContext) -> tuple:
    limits = tipping(context.chair.canted, context.handle)
    rows = []
    for label, name, unit in (("grade", "grade", "rad"), ("push force", "push_force", "N")):
        for side, end in ((0, "lowest"), (1, "highest")):
            wheel = int(getattr(limits, f"{name}_wheel")[side])
            rows.append(SummaryRow(f"tipping: {end} {label} before a wheel lifts off, designed cant"
                                   f" ({limits.wheels[wheel] if wheel >= 0 else 'none'})",
                                   getattr(limits, name)[side], unit, "tipping_limits (straight, at the handle)"))
    return tuple(rows)


#: rows of the tipping limits of the designed chair
TIPPING = SummarySpec(name="tipping limits", title="grades and push forces at which a wheel lifts off",
                      compute=_tipping_rows)


# ---------------------------------------------------------------------- the wedge adapter
def _wedge_rows(context: ReportContext) -> tuple:
    import math

    from ..castor.wedge import wedge

    cant = context.chair.designed_cant
    if not np.isfinite(cant):
        return ()
    part = wedge(cant, float(np.asarray(context.castor.rake).ravel()[0]))
    return tuple(SummaryRow(label, value, unit, f"castorlab.wedge ({math.degrees(value):.2f} deg); "
                            "print it with castorlab wedge --plate ...")
                 for label, value, unit in part.summary_rows() if unit == "rad")


#: rows of the wedge that sets the designed cant (and the castor's rake) on a vertical mount
WEDGE = SummarySpec(name="wedge adapter", title="the wedge that tilts a vertical mount to the designed cant",
                    compute=_wedge_rows)


# ---------------------------------------------------------------------- figure 7 (shimmy)
@dataclass(frozen=True, eq=False, kw_only=True)
class ShimmyData(FigureData):
    """Figure 7's data (shimmy).

    Parameters
    ----------
    chart : castorlab.castor.shimmy.ShimmyChart
        Largest real part of the towed castor's eigenvalues (1/s) over trail (m) and speed (m/s).
    trail : float, m
        The castor's own trail.
    """

    chart: object
    trail: float


#: the tire, bearing and load of figure 7 (plausible values, see castorlab.castor.tire.TIRE_PRESETS)
SHIMMY_CASE = dict(normal_force=60.0, swivel_inertia=0.0025, rolling_resistance=DEFAULT_ROLLING_RESISTANCE)


def _shimmy(context: ReportContext) -> ShimmyData:
    from ..castor.shimmy import required_damping, shimmy_chart, towed_castor_stability
    from ..castor.tire import Tire
    from ..errors import CastorlabError

    castor, tire = context.castor, Tire.preset("solid-castor")
    trails, speeds = np.linspace(0.004, 0.08, 39), np.linspace(0.1, 3.0, 59)
    chart = shimmy_chart(castor, trails, speeds, tire=tire, **SHIMMY_CASE)
    table = {"trail": chart.trail}
    for j, speed in enumerate(chart.speed):
        table[f"max_real_part_speed_{speed:.2f}"] = chart.max_real[:, j]
    at_walking = towed_castor_stability(castor, SPEED, tire=tire, on_undefined="nan", **SHIMMY_CASE)
    try:
        needed = required_damping(castor, tire=tire, **SHIMMY_CASE)
    except CastorlabError:   # a castor with no steady straight rolling: the chart shows it, the row says NaN
        needed = np.nan
    rows = (SummaryRow(f"largest real part of the swivel eigenvalues, towed at {SPEED:g} m/s", at_walking.max_real,
                       "1/s", "towed_castor_stability (solid-castor tire; < 0: no shimmy)"),
            SummaryRow("swivel damping needed for no shimmy from 0.05 to 10 m/s", needed, "N m s/rad",
                       "required_damping (0: stable undamped; tire relaxation length "
                       f"{tire.relaxation_length:g} m)"))
    return ShimmyData(table=table, rows=rows, chart=chart, trail=float(castor.trail))


#: figure 7: shimmy stability of the towed castor over trail and speed
SHIMMY = FigureSpec(
    name="fig7_shimmy_chart",
    title="shimmy: stability of the towed castor over trail and speed",
    caption="Shimmy chart: largest real part of the towed castor's swivel eigenvalues (red: it shimmies) against "
            "speed and trail, for this castor's cant and rake on a solid castor tire (relaxation length 15 mm), "
            "60 N and no swivel damping. Read off how much trail keeps it out of the red; the dashed line is "
            "this castor's trail.",
    compute=_shimmy, draw=lambda data: plots.plot_shimmy_chart(data.chart, design_trail=data.trail))


#: the report's sections, in the order of the summary table
SECTIONS = (LATERAL_FORCE_VS_SWIVEL, LATERAL_FORCE_VS_LOAD, HEIGHT_VS_SWIVEL, BENDING_MOMENT, DESIGN_CHART,
            FREE_MOMENT_VS_TURN_RADIUS, PUSH_HEIGHT, TIPPING, TRAJECTORIES, WEDGE, SHIMMY, RIG_ANALYSIS,
            WHEELCHAIR_PULL_FORCE)
#: the report's figures, in order
FIGURES = tuple(section for section in SECTIONS if isinstance(section, FigureSpec))
