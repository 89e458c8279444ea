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


if __name__ == "__main__":
    main()
