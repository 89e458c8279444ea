"""Benchmark of the start-up-aware design: an optimization over simulated start-ups.

Run: ``python benchmarks/bench_startup.py [--check]``. Target, on one core: the
start-up design of the proof-of-concept chair in under 10 s. Baselines in the same run: one
simulated start-up (the unit the design is made of) and the cheap screen of the candidates
(steady states, height ranges and bearing loads of the 25 x 25 grid, no simulation), so that the
design's time reads as ``screen + simulations x one start-up``. Times are CPU seconds of this
process (best of a few runs).
"""

import argparse
import math
import sys
import time

import numpy as np
from _timing import print_rows  # first: pins one core before NumPy loads

from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.startup import StartUp, run_startups
from castorlab.vehicle.startup_design import startup_design
from castorlab.vehicle.startup_profile import DEFAULT_STARTUP_PROFILE


def best_time(function, repeat=5):
    """The fastest of ``repeat`` runs of ``function()`` in CPU seconds of this process (the machines are
    shared: wall time counts the other jobs too)."""
    times = []
    for _ in range(repeat):
        start = time.process_time()
        function()
        times.append(time.process_time() - start)
    return min(times)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--repeat", type=int, default=2, help="runs of the design (best of; default 2)")
    args = parser.parse_args(argv)
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    canted = chair.with_castor(0, cant=float(zero_moment_cant(chair).cant))
    run_startups(canted)  # warm-up (imports)
    t_one = best_time(lambda: run_startups(canted), 3)

    from castorlab.vehicle.startup_search import _Problem  # the design's screen, timed on its own

    problem = _Problem(chair, DEFAULT_STARTUP_PROFILE, chair.handle("side-bar"), 0, ("rake", "bank"), None, (-0.5, 0.5))
    axes = [np.linspace(-0.3, 0.3, 25)] * 2
    grid = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=-1)
    t_screen = best_time(lambda: problem.screen(grid), 3)
    designs = []
    t_design = best_time(lambda: designs.append(startup_design(chair)), args.repeat)
    design = designs[-1]
    vertical = run_startups(chair.with_castor(0, cant=0.0))[0].metrics
    held = run_startups([chair.with_castor(0, cant=0.0), canted, design.designed], StartUp(caregiver="holds-heading"))

    def swing(value):
        return f"{math.degrees(value):.0f} deg"

    rows = [
        ("one start-up simulated (8 m from rest)", f"{t_one:.3f} s"),
        ("screen of 625 candidates (no simulation)", f"{t_screen:.3f} s"),
        ("start-up design, proof-of-concept chair", f"{t_design:.2f} s ({design.simulations} start-ups)"),
        ("  ratio, design / one start-up", f"{t_design / t_one:.1f}x"),
        ("swing from rest, vertical axis", swing(vertical.heading_excursion)),
        ("swing from rest, cant only", swing(design.cant_only["metrics"][0].heading_excursion)),
        ("swing from rest, start-up-aware", swing(design.metrics[0].heading_excursion)),
        ("design cant / rake / bank", f"{design.cant:.4f} / {design.rake:.4f} / {design.bank:.4f} rad"),
        (
            "rest orientation, cant only -> design",
            f"{math.degrees(design.cant_only['neutral_swivel']):.0f} -> {math.degrees(design.neutral_swivel):.0f} deg",
        ),
        (
            "height change of D, cant only -> design",
            f"{1000 * design.cant_only['height_change']:.1f} -> {1000 * design.height_change:.1f} mm",
        ),
        (
            "peak free moment holding the heading",
            " / ".join(f"{h.metrics.peak_free_moment:.2f}" for h in held) + " N m (vertical / cant only / design)",
        ),
    ]
    targets = [(t_design < 10.0, "start-up design < 10 s")]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
