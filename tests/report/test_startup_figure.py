"""The start-up figures: computed from the public API, drawn, and their tables."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from castorlab.castor.design import Castor
from castorlab.report.data import ReportContext
from castorlab.report.figures import FigureSpec
from castorlab.report.startup_figure import MAP_POINTS, NEUTRAL_MAP, STARTUP_COMPARISON, startup_cases
from castorlab.vehicle.model import Vehicle

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def context():
    return ReportContext(
        castor=Castor.preset("reference-treadmill"), vehicle=Vehicle.preset("proof-of-concept-3-wheel")
    )


@pytest.mark.slow
def test_startup_comparison_computes_and_draws(context):
    assert isinstance(STARTUP_COMPARISON, FigureSpec) and STARTUP_COMPARISON.number == "fig6b"
    data = STARTUP_COMPARISON.compute(context)
    lengths = {len(column) for column in data.table.values()}
    assert len(lengths) == 1
    for key in ("vertical_axis", "cant_only", "startup_aware"):
        for column in ("x", "y", "heading", "swivel", "held_free_moment", "held_heading"):
            assert f"{key}_{column}" in data.table
    swings = {row.quantity: row.value for row in data.rows if "swing" in row.quantity}
    vertical, cant_only, aware = swings.values()
    assert vertical > cant_only > aware  # the figure's message
    assert math.degrees(cant_only) == pytest.approx(400, abs=10)
    design = startup_cases(context)
    assert data.design is design and startup_cases(context) is design  # one design for both figures
    assert data.uncorrected["startup_aware"].metrics.heading_excursion == pytest.approx(aware)
    figure = STARTUP_COMPARISON.draw(data)
    assert len(figure.axes) == 3
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=60)
    assert buffer.getvalue()[:4] == b"\x89PNG"
    assert set(STARTUP_COMPARISON.csv_tables(data)) == {"fig6b_startup"}


@pytest.mark.slow
def test_neutral_map_computes_and_draws(context):
    data = NEUTRAL_MAP.compute(context)
    design = data.design
    assert data.map.cant == pytest.approx(design.cant)
    assert len(data.table["rake"]) == MAP_POINTS**2
    # the design's own neutral orientation and height change are on the map (nearest grid point)
    distance = np.hypot(data.table["rake"] - design.rake, data.table["bank"] - design.bank)
    nearest = int(np.argmin(distance))
    assert distance[nearest] < 0.01
    assert data.table["height_change"][nearest] == pytest.approx(design.height_change, rel=0.1)
    # rake and bank 0 at this cant: the castor rests across the chair
    assert math.degrees(data.rows[0].value) == pytest.approx(-90.0, abs=1e-6)
    figure = NEUTRAL_MAP.draw(data)
    assert len(figure.axes) == 4  # two maps and their color bars
    buffer = io.BytesIO()
    figure.savefig(buffer, format="svg")
    assert b"<svg" in buffer.getvalue()[:500]
