"""Benchmark of the shimmy model: a 100 x 100 stability chart of the towed castor.

Run: ``python benchmarks/bench_shimmy.py [--check]``. Target of the castor-dynamics
issue, on one core: the chart (10,000 linearizations and their eigenvalues) in
under 0.5 s, vectorized with batched eigenvalues. Baseline in the same run: the
same computation one point at a time (extrapolated from 100 points).
"""

from _timing import best_time, print_rows  # first: pins one core before NumPy loads

import argparse
import sys

import numpy as np

from castorlab.castor.design import Castor
from castorlab.castor.shimmy import shimmy_chart, towed_castor_stability
from castorlab.castor.tire import Tire


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    castor, tire = Castor.preset("reference-treadmill"), Tire(relaxation_length=0.08)
    trails, speeds = np.linspace(0.005, 0.1, 100), np.linspace(0.1, 5.0, 100)
    options = dict(normal_force=60.0, tire=tire, swivel_inertia=0.0025, swivel_damping=0.02)
    shimmy_chart(castor, trails[:2], speeds[:2], **options)  # warm-up (imports)
    t_chart = best_time(lambda: shimmy_chart(castor, trails, speeds, **options), 5)
    sample = [(e, v) for e in trails[::10] for v in speeds[::10]]
    t_point = best_time(lambda: [towed_castor_stability(castor.replace(trail=e), v, on_undefined="nan", **options)
                                 for e, v in sample], 1) / len(sample)
    rows = [
        ("100 x 100 shimmy chart (batched eigenvalues)", f"{t_chart:.3f} s"),
        ("  baseline: 10,000 single-point calls (from 100)", f"{1e4 * t_point:.1f} s"),
        ("  ratio, batched / per-point loop", f"{1e4 * t_point / t_chart:.0f}x"),
    ]
    return print_rows(rows, [(t_chart < 0.5, "chart < 0.5 s")], args.check)


if __name__ == "__main__":
    sys.exit(main())
