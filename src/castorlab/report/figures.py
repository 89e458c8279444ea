"""The report as a list of sections: one object per figure, and the summary rows without a figure.

Each :class:`FigureSpec` holds a figure's name (the stem of its SVG, CSV and, on request, PNG files),
a title (what it shows, in progress messages), its caption, ``compute(context) -> FigureData`` (the
numbers behind it and its summary rows, from the public API only) and ``draw(data) -> matplotlib
Figure``. A :class:`SummarySpec` gives summary rows that have no figure of their own (the rig
analysis). :data:`SECTIONS` lists them in the order of the summary table; :data:`FIGURES` are its
figures. The report (:mod:`castorlab.report.document`) is a loop over them.

The sections live in modules named by what they show: :mod:`~castorlab.report.castor_figures`
(figures 0 to 4, the castor alone), :mod:`~castorlab.report.chair_figures` (the designer's rows,
figures 5a to 5c, the tipping limits, the wedge), :mod:`~castorlab.report.trajectory_figure` (6),
:mod:`~castorlab.report.startup_figure` (6b, 6c), :mod:`~castorlab.report.shimmy_figure` (7),
:mod:`~castorlab.report.trial_figures` (the rig analysis, 8) and
:mod:`~castorlab.report.population_figure` (9); this module lists them, and each
section (and its data type) can be imported from here as well.

Every figure can be computed and drawn on its own::

    context = report_context(Castor.preset("reference-treadmill"), Vehicle.preset("proof-of-concept-3-wheel"))
    data = HEIGHT_VS_SWIVEL.compute(context)
    HEIGHT_VS_SWIVEL.draw(data).savefig("fig3.png")

Computing needs only NumPy and SciPy; Matplotlib is imported when a figure is drawn.
"""

from __future__ import annotations

# every section and its data type is importable from here too (documented in its own module)
# ruff: noqa: F401
from .castor_figures import (
    BENDING_MOMENT,
    CASTOR_PICTURE,
    HEIGHT_VS_SWIVEL,
    LATERAL_FORCE_VS_LOAD,
    LATERAL_FORCE_VS_SWIVEL,
    CantCurves,
    CastorPicture,
    CosineComparison,
    HeightCurves,
)
from .chair_figures import (
    DESIGN,
    DESIGN_CHART,
    FREE_MOMENT_VS_TURN_RADIUS,
    PUSH_HEIGHT,
    TIPPING,
    WEDGE,
    ChartData,
    TurnData,
)
from .population_figure import POPULATION_FIGURE
from .shimmy_figure import SHIMMY, SHIMMY_CASE, SHIMMY_MARGIN, SHIMMY_SPEEDS, ShimmyData
from .spec import FigureSpec, SummarySpec
from .startup_figure import NEUTRAL_MAP, STARTUP_COMPARISON
from .trajectory_figure import TRAJECTORIES, RunsData
from .trial_figures import RIG_ANALYSIS, WHEELCHAIR_PULL_FORCE, ConditionsData

__all__ = ["FigureSpec", "SummarySpec", "SECTIONS", "FIGURES"]

#: the report's sections, in the order of the summary table (each part of the summary keeps this order)
SECTIONS = (
    DESIGN,
    CASTOR_PICTURE,
    LATERAL_FORCE_VS_SWIVEL,
    LATERAL_FORCE_VS_LOAD,
    HEIGHT_VS_SWIVEL,
    BENDING_MOMENT,
    DESIGN_CHART,
    FREE_MOMENT_VS_TURN_RADIUS,
    PUSH_HEIGHT,
    TIPPING,
    TRAJECTORIES,
    STARTUP_COMPARISON,
    NEUTRAL_MAP,
    WEDGE,
    SHIMMY_MARGIN,
    SHIMMY,
    POPULATION_FIGURE,
    RIG_ANALYSIS,
    WHEELCHAIR_PULL_FORCE,
)
#: the report's figures, in order
FIGURES = tuple(section for section in SECTIONS if isinstance(section, FigureSpec))
