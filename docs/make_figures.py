"""Regenerate the pictures in docs/ with castorlab itself: ``python docs/make_figures.py``."""

from pathlib import Path

import numpy as np

from castorlab import Castor
from castorlab.castor.shimmy import simulate_towed_castor
from castorlab.castor.shimmy_design import shimmy_chart
from castorlab.castor.tire import Tire
from castorlab.report.plots import draw_castor, plot_shimmy_chart, plot_towed_run

HERE = Path(__file__).resolve().parent


def main():
    # exaggerated cant and rake so the tilts are visible; the conventions do not depend on them
    castor = Castor.preset("reference-treadmill").replace(cant=0.3, rake=0.1, name="conventions")
    draw_castor(castor, np.radians(40.0)).savefig(HERE / "conventions.png", dpi=110)
    print(f"wrote {HERE / 'conventions.png'}")
    # shimmy: the vertical-axis reference castor on a tire with a long relaxation length, lightly damped
    vertical, tire = Castor.preset("reference-treadmill-vertical"), Tire(relaxation_length=0.08)
    case = dict(normal_force=60.0, tire=tire, swivel_inertia=0.0025, swivel_damping=0.02, rolling_resistance=0.025)
    chart = shimmy_chart(vertical, np.linspace(0.005, 0.1, 77), np.linspace(0.1, 6.0, 119), **case)
    plot_shimmy_chart(chart, design_trail=0.05).savefig(HERE / "shimmy_chart.png", dpi=100)
    run = simulate_towed_castor(vertical, 2.0, kick=0.2, duration=2.0, sample_rate=500.0, **case)
    plot_towed_run(run, speed=2.0).savefig(HERE / "shimmy_run.png", dpi=100)
    print(f"wrote {HERE / 'shimmy_chart.png'} and {HERE / 'shimmy_run.png'}")
    wedge_figure()
    startup_figures()


def startup_figures():
    """docs/startup.md: the start-up comparison and the neutral-orientation map (about 10 s)."""
    from castorlab.report.data import ReportContext
    from castorlab.report.startup_figure import NEUTRAL_MAP, STARTUP_COMPARISON
    from castorlab.vehicle.model import Vehicle

    context = ReportContext(
        castor=Castor.preset("reference-treadmill"), vehicle=Vehicle.preset("proof-of-concept-3-wheel")
    )
    for spec, name in ((STARTUP_COMPARISON, "startup.png"), (NEUTRAL_MAP, "startup_map.png")):
        spec.draw(spec.compute(context)).savefig(HERE / name, dpi=90)
        print(f"wrote {HERE / name}")


def wedge_figure():
    """docs/wedge.png: the wedge adapter (needs build123d: pip install -e ".[cad]")."""
    from castorlab.cad.picture import draw_wedge
    from castorlab.cad.solid import wedge_model

    model = wedge_model(0.1, 0.05, plate="4x M8 on 80x60mm")
    draw_wedge(model).savefig(HERE / "wedge.png", dpi=110)
    print(f"wrote {HERE / 'wedge.png'}")


if __name__ == "__main__":
    main()
