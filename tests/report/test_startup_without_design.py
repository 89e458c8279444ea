"""A vehicle without a start-up-aware design still gets its report: the start-up section says why."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from castorlab.errors import CastorlabError
from castorlab.report.data import ReportContext
from castorlab.report.startup_figure import (
    NEUTRAL_MAP,
    STARTUP_COMPARISON,
    startup_cases,
)
from castorlab.vehicle.model import Vehicle

pytest.importorskip("matplotlib")

#: the presets for which no design keeps the default limits, or a wheel lifts off
WITHOUT_DESIGN = ("conventional-4-wheel", "shopping-trolley", "rollator")


def _handle(vehicle: Vehicle) -> str:
    return (
        "side-bar"
        if any(h.name == "side-bar" for h in vehicle.handles)
        else max(vehicle.handles, key=lambda h: abs(float(h.y))).name
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", WITHOUT_DESIGN)
def test_the_start_up_figures_say_why_there_is_no_design(name):
    vehicle = Vehicle.preset(name)
    context = ReportContext(castor=None, vehicle=vehicle, handle=_handle(vehicle), startup=True)
    with pytest.raises(CastorlabError) as caught:  # the design itself fails for these vehicles
        startup_cases(context)
    why = " ".join(str(caught.value).split())
    for spec in (STARTUP_COMPARISON, NEUTRAL_MAP):
        data = spec.compute(context)
        assert data.design is None and data.reason == why
        caption = spec.caption_for(data)
        assert caption.startswith("This vehicle has no start-up-aware design") and why.rstrip(".") in caption
        assert list(data.table) == ["reason"] and why in str(data.table["reason"][0])
        svg = io.StringIO()
        spec.draw(data).savefig(svg, format="svg")
        assert "No start-up-aware design for this vehicle" in svg.getvalue()


@pytest.mark.slow
def test_report_startup_writes_the_report_for_a_vehicle_without_a_design(cli):
    status, out, err = cli("report", "--vehicle", "conventional-4-wheel", "--startup", "--out", "rep")
    assert status == 0, err
    page = Path("rep/report.html").read_text()
    assert page.count("This vehicle has no start-up-aware design") == 2
    assert "no design within the bounds keeps the limits" in page
    notes = [line for line in err.splitlines() if "note:" in line]
    assert len(notes) == 1 and notes[0].startswith("castorlab report: note: no start-up-aware design")
    assert Path(out.strip()).name == "report.html"
