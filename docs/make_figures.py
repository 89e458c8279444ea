"""Regenerate the pictures in docs/ with castorlab itself: ``python docs/make_figures.py``."""

from pathlib import Path

import numpy as np

from castorlab import Castor
from castorlab.report.plots import draw_castor

HERE = Path(__file__).resolve().parent


def main():
    # exaggerated cant and rake so the tilts are visible; the conventions do not depend on them
    castor = Castor.preset("reference-treadmill").replace(cant=0.3, rake=0.1, name="conventions")
    draw_castor(castor, np.radians(40.0)).savefig(HERE / "conventions.png", dpi=110)
    print(f"wrote {HERE / 'conventions.png'}")
    wedge_figure()


def wedge_figure():
    """docs/wedge.png: the wedge adapter (needs build123d: pip install -e ".[cad]")."""
    from castorlab.cad.picture import draw_wedge
    from castorlab.cad.solid import wedge_model

    model = wedge_model(0.1, 0.05, plate="4x M8 on 80x60mm")
    draw_wedge(model).savefig(HERE / "wedge.png", dpi=110)
    print(f"wrote {HERE / 'wedge.png'}")


if __name__ == "__main__":
    main()
