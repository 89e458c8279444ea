"""Benchmark of the vehicle layer: cant design, design chart, 60 s of simulation.

Run: ``python benchmarks/bench_vehicle.py [--check]``. Targets, on one
core: straight-line cant design < 50 ms, 50 x 50 design chart
< 2 s, 60 s of simulated pushing < 0.5 s. Baselines in the same run: the
chart against 50 scalar designs (extrapolated to 2500), and the simulation
against real time.
"""

import argparse
import sys

import numpy as np
from _timing import best_time, print_rows  # first: pins one core before NumPy loads

from castorlab.vehicle.cant_design import design_chart, zero_moment_cant
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.simulate import simulate


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    poc, four = Vehicle.preset("proof-of-concept-3-wheel"), Vehicle.preset("conventional-4-wheel")
    zero_moment_cant(poc)  # warm-up (imports)
    t_design = best_time(lambda: zero_moment_cant(poc), 10)
    offsets, fractions = np.linspace(0.05, 0.6, 50), np.linspace(0.05, 0.5, 50)
    t_chart = best_time(lambda: design_chart(poc, offsets, fractions), 3)
    t_scalar = best_time(lambda: [zero_moment_cant(poc, handle=Handle("bar", 0.0, -o)) for o in offsets], 1) / 50
    simulate(poc, duration=1.0)
    t_sim3 = best_time(lambda: simulate(poc, duration=60.0), 3)
    t_sim4 = best_time(lambda: simulate(four, handle="rear-left", duration=60.0), 3)
    rows = [
        ("straight-line cant design (3-wheel chair)", f"{t_design * 1e3:.1f} ms"),
        ("design chart 50 offsets x 50 load fractions", f"{t_chart:.3f} s"),
        ("  baseline: 2500 scalar designs (from 50)", f"{2500 * t_scalar:.1f} s"),
        ("  ratio, vectorized chart / scalar loop", f"{2500 * t_scalar / t_chart:.0f}x"),
        ("60 s simulated, 3-wheel chair, side push", f"{t_sim3:.3f} s ({60 / t_sim3:.0f}x real time)"),
        ("60 s simulated, 4-wheel chair, two castors", f"{t_sim4:.3f} s ({60 / t_sim4:.0f}x real time)"),
    ]
    targets = [(t_design < 0.05, "design < 50 ms"), (t_chart < 2.0, "chart < 2 s"), (t_sim3 < 0.5, "60 s sim < 0.5 s")]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
