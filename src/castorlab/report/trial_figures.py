"""The report's sections of the measured data: the rig analysis (rows only) and figure 8 (wheelchair trials).

Both apply only when the report is given datasets (``--data``): :data:`RIG_ANALYSIS` a castor-rig
dataset, :data:`WHEELCHAIR_PULL_FORCE` a wheelchair dataset.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from . import plots
from .data import FigureData, ReportContext, SummaryRow
from .spec import FigureSpec, SummarySpec
from .words import NO_UNIT, PER_LOAD

__all__ = ["RIG_ANALYSIS", "ConditionsData", "WHEELCHAIR_PULL_FORCE"]


# ---------------------------------------------------------------------- the rig analysis (no figure)
def _rig_rows(context: ReportContext) -> tuple:
    rig = context.rig
    assert rig is not None, "the rows are made only with a rig dataset"
    worst = int(np.argmax(rig.rmse_by_condition["rmse"]))
    return (
        SummaryRow("castor weight missed by the sensor (estimate)", rig.castor_weight, "N", "analyze_rig", part="data"),
        SummaryRow(
            "rolling-resistance coefficient f_r used for the model",
            context.rolling_resistance,
            PER_LOAD,
            "weight-corrected mean at the largest load",
            part="data",
        ),
        SummaryRow(
            "regression of f_r on cant: slope",
            rig.regression["slope"],
            "N per newton of load per rad",
            "scipy.stats.linregress",
            part="data",
        ),
        SummaryRow(
            "regression of f_r on cant: p-value",
            rig.regression["pvalue"],
            NO_UNIT,
            "scipy.stats.linregress",
            part="data",
        ),
        SummaryRow(
            f"largest RMSE of F_t/F_n against the model (cant {rig.rmse_by_condition['cant'][worst]:g}, "
            f"{rig.rmse_by_condition['nominal_normal_force'][worst]:g} N)",
            rig.rmse_by_condition["rmse"][worst],
            PER_LOAD,
            "analyze_rig",
            part="data",
        ),
    )


#: rows of the rig analysis (castor weight, f_r and its regression, worst RMSE)
RIG_ANALYSIS = SummarySpec(
    name="rig analysis",
    title="castor weight, rolling resistance and model error of the rig trials",
    compute=_rig_rows,
    applies=lambda context: context.rig is not None,
)


# ---------------------------------------------------------------------- figure 8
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


def _wheelchair_pull_force(context: ReportContext) -> ConditionsData:
    analysis = context.wheelchair
    assert analysis is not None, "the figure is made only with a wheelchair dataset"
    test, normal = analysis.pull_force_test, analysis.castor_normal_force_test
    a, b = analysis.conditions
    rows = (
        SummaryRow(f"pull force, {a}", test["mean_0"], "N", "analyze_wheelchair (projected on travel)", part="data"),
        SummaryRow(f"pull force, {b}", test["mean_1"], "N", "analyze_wheelchair", part="data"),
        SummaryRow(
            f"t-test of the pull force, {a} vs {b}: t",
            test["t"],
            NO_UNIT,
            "scipy.stats.ttest_ind, 1-s windows",
            part="data",
        ),
        SummaryRow(
            f"t-test of the pull force, {a} vs {b}: p", test["p"], NO_UNIT, "scipy.stats.ttest_ind", part="data"
        ),
        SummaryRow("t-test of the castor normal force: p", normal["p"], NO_UNIT, "scipy.stats.ttest_ind", part="data"),
    )
    trials = analysis.trials
    values = {c: trials["pull_force"][trials["condition"] == c] for c in analysis.conditions}
    return ConditionsData(
        table={k: np.asarray(v) for k, v in trials.items()}, rows=rows, values=values, t=test["t"], p=test["p"]
    )


def _draw_wheelchair_pull_force(data: ConditionsData):
    return plots.plot_conditions(
        data.values,
        ylabel="pull force along the direction of travel [N]",
        title="Wheelchair trials: pull force per trial",
        note=f"t = {data.t:.3g}, p = {data.p:.3g} (1-s windows)",
    )


#: figure 8: wheelchair trials, pull force per trial and the t-tests
WHEELCHAIR_PULL_FORCE = FigureSpec(
    name="fig8_wheelchair_pull_force",
    title="wheelchair trials: pull force per trial and the t-test",
    caption="Wheelchair trials: pull force along the direction of travel, per trial (dots) and per condition (bars). "
    "Read off whether pulling at the side bar with the cant costs more than pulling at the rear handles with "
    "a vertical axis (the t-test above the plot).",
    compute=_wheelchair_pull_force,
    draw=_draw_wheelchair_pull_force,
    applies=lambda context: context.wheelchair is not None,
)
