"""The robust-design figure: how the profile free moment is distributed over a population.

One :class:`~castorlab.report.figures.FigureSpec`, :data:`POPULATION_FIGURE`, for the report
when a population is given (the report's context then has a ``population``, a
:class:`~castorlab.vehicle.population.Population`): histograms of each sample's profile free
moment (:mod:`castorlab.vehicle.population`) at the robust cant, at the nominal cant and with a
vertical axis, with the threshold and the share of the population above it.
:func:`population_data` turns a :class:`~castorlab.vehicle.robust_design.RobustDesign` into the
figure's data (the CLI uses it for ``castorlab design --population FILE --chart``);
:func:`draw_population` draws it. Not registered in :data:`~castorlab.report.figures.SECTIONS`
here: the report adds it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .data import FigureData, SummaryRow
from .spec import FigureSpec

if TYPE_CHECKING:  # the population model is imported only when a report has a population
    from ..vehicle.robust_design import RobustDesign

__all__ = ["population_data", "draw_population", "POPULATION_FIGURE", "BINS"]

#: histogram bins between 0 and the largest 99.5th percentile of the three designs
BINS = 60
_LABELS = ("robust cant", "nominal cant", "vertical axis")


def population_data(design: RobustDesign) -> FigureData:
    """The figure's data: histogram densities of the profile free moment at the three cants.

    Parameters
    ----------
    design : RobustDesign
        From :func:`~castorlab.vehicle.robust_design.robust_design`.

    Returns
    -------
    FigureData
        ``table``: bin centers ``free_moment`` (N m) and, per design, ``density_robust``,
        ``density_nominal``, ``density_vertical`` (1/(N m)); ``extra_tables['designs']``: the cant
        (rad), the statistic and the share above the threshold per design; the summary rows.
    """
    r = design.profile_free_moment
    finite = r[:, np.all(np.isfinite(r), axis=0)]
    top = float(np.max(np.percentile(finite, 99.5, axis=1))) if finite.size else 1.0
    top = max(top, 1.2 * design.threshold)
    edges = np.linspace(0.0, top, BINS + 1)
    table = {"free_moment": 0.5 * (edges[:-1] + edges[1:])}
    for key, values in zip(("robust", "nominal", "vertical"), finite):
        table[f"density_{key}"] = np.histogram(np.minimum(values, top), bins=edges, density=True)[0]
    unit = "(N m)^2" if design.statistic == "mean_square" else "N m"
    what = "mean square" if design.statistic == "mean_square" else f"{100 * design.quantile:g}th percentile"
    rows = (
        SummaryRow(
            f"robust cant over the population ({what} of the profile free moment)",
            design.cant,
            "rad",
            "vehicle.robust_design.robust_design",
        ),
        SummaryRow(
            f"{what} of the profile free moment at the robust cant",
            design.value,
            unit,
            "vehicle.robust_design.robust_design",
        ),
        SummaryRow(
            f"share of the population above {design.threshold:g} N m at the robust cant",
            design.share_above,
            "no unit",
            "vehicle.robust_design.robust_design",
        ),
        SummaryRow(
            f"share above {design.threshold:g} N m at the nominal cant {design.nominal_cant:.4g} rad",
            design.nominal_share_above,
            "no unit",
            "vehicle.robust_design.robust_design",
        ),
        SummaryRow(
            f"share above {design.threshold:g} N m with a vertical axis",
            design.vertical_share_above,
            "no unit",
            "vehicle.robust_design.robust_design",
        ),
    )
    designs = {**design.columns(), "threshold": np.full(3, design.threshold)}
    return FigureData(table=table, rows=rows, extra_tables={"designs": designs})


def draw_population(data: FigureData):
    """Draw the histograms, the threshold and the shares above it.

    Parameters
    ----------
    data : FigureData
        From :func:`population_data`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .backend import require_matplotlib

    Figure = require_matplotlib()
    figure = Figure(figsize=(7.0, 4.2))
    ax = figure.add_subplot()
    x = data.table["free_moment"]
    designs = data.extra_tables["designs"]
    width = x[1] - x[0] if x.size > 1 else 1.0
    for key, label, color, cant, share in zip(
        ("robust", "nominal", "vertical"),
        _LABELS,
        ("tab:blue", "tab:orange", "tab:gray"),
        designs["cant"],
        designs["share_above"],
    ):
        ax.step(
            x + width / 2,
            data.table[f"density_{key}"],
            where="pre",
            color=color,
            label=f"{label} ({float(cant):.4g} rad): {100 * float(share):.1f} % above",
        )
    threshold = float(designs["threshold"][0])
    ax.axvline(threshold, color="black", linestyle="--", linewidth=1)
    ax.text(threshold, ax.get_ylim()[1] * 0.95, f" {threshold:g} N m", va="top")
    ax.set_xlabel("profile free moment (weighted RMS over the use profile) [N m]")
    ax.set_ylabel("density [1/(N m)]")
    ax.set_title("Free moment over the population")
    ax.legend(fontsize=8)
    figure.tight_layout()
    return figure


def _compute(context) -> FigureData:
    from ..vehicle.robust_design import robust_design

    return population_data(
        robust_design(
            context.vehicle, context.population, handle=context.handle, **getattr(context, "population_options", {})
        )
    )


def _applies(context) -> bool:
    return getattr(context, "population", None) is not None


#: the population figure (for a report whose context has a ``population``)
POPULATION_FIGURE = FigureSpec(
    name="fig9_population_free_moment",
    title="distribution of the free moment over a population",
    caption="Each sampled occupant, caregiver and floor's free moment (weighted RMS over the use profile) for the "
    "robust cant, the nominal cant and a vertical axis; the dashed line is the threshold.",
    compute=_compute,
    draw=draw_population,
    applies=_applies,
)
