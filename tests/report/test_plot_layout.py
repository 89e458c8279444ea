"""Pictures whose text stays inside them: the trajectory legend, the design chart's side."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")


def _inside(figure, artist) -> bool:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    box, frame = artist.get_window_extent(canvas.get_renderer()), figure.bbox
    return (
        box.x0 >= frame.x0 - 0.5 and box.x1 <= frame.x1 + 0.5 and box.y0 >= frame.y0 - 0.5 and box.y1 <= frame.y1 + 0.5
    )


def test_the_trajectory_legend_is_not_cut_off():
    """castorlab simulate --plot put the legend beside the path panel, past the figure's right edge."""
    from castorlab.report.plots import plot_trajectories
    from castorlab.vehicle.model import Vehicle
    from castorlab.vehicle.simulate import simulate

    chair = Vehicle.preset("conventional-4-wheel")
    runs = {
        "vertical axis": simulate(
            chair, handle="side-bar", duration=10.0, initial_speed=0.83, initial_swivel=[0.0, 0.0]
        ),
        "cant 0.0453 rad (designed)": simulate(
            chair.with_castor(0, cant=0.0453).with_castor(1, cant=0.0453),
            handle="side-bar",
            duration=10.0,
            initial_speed=0.83,
            initial_swivel=[0.0, 0.0],
        ),
    }
    figure = plot_trajectories(runs)
    legends = figure.legends + [ax.get_legend() for ax in figure.get_axes() if ax.get_legend() is not None]
    assert len(legends) == 1 and [t.get_text() for t in legends[0].get_texts()] == list(runs)
    assert _inside(figure, legends[0])
    titles = [ax.get_title() for ax in figure.get_axes()]
    assert "caregiver's free moment (zero: no run corrects the heading)" in titles  # not "the 2 other runs"


def test_the_design_chart_names_the_caregivers_side():
    from castorlab.report.plots import plot_design_chart
    from castorlab.vehicle.cant_design import DesignChart

    chart = DesignChart(
        offset=np.array([0.1, 0.2]),
        load_fraction=np.array([0.2]),
        cant=np.array([[-0.02, -0.04]]),
        undefined=np.zeros((1, 2), dtype=bool),
        castor_index=(0, 1),
    )
    assert "to the left of" in plot_design_chart(chart, side="left").get_axes()[0].get_xlabel()
    assert "to the right of" in plot_design_chart(chart).get_axes()[0].get_xlabel()
