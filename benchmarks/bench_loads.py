"""Benchmark of the castor core: full loads per second, memory per state, and the
ratio against the per-point ten-unknown linear solve (the baseline), all in one run.

Run: ``python benchmarks/bench_loads.py [--check]``. With ``--check`` it exits 1
when a target of the core issue is missed (>= 5e6 solutions/s on one core,
>= 300x the per-point solve, < 1 KB peak memory per state in chunks).
"""

from _timing import best_time, print_rows  # first: pins one core before NumPy loads

import argparse
import math
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference import point_loads  # noqa: E402  (the independent baseline)

from castorlab import Castor  # noqa: E402

CHUNK = 65536


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--states", type=int, default=1_000_000)
    args = parser.parse_args(argv)
    castor = Castor.preset("reference-treadmill")
    n = args.states
    swivel = np.linspace(-math.pi, math.pi, n)
    castor.loads(swivel[:1000], 60.0, 0.025)  # warm-up

    one = best_time(lambda: castor.loads(swivel, 60.0, 0.025))
    rate_one = n / one

    grid = Castor.preset("reference-treadmill").replace(
        cant=np.linspace(0.0, 0.2, 50)[:, None, None], trail=np.linspace(0.03, 0.07, 20)[None, :, None])
    grid_swivel = np.linspace(-math.pi, math.pi, n // 1000)
    grid_states = 50 * 20 * grid_swivel.size
    t_grid = best_time(lambda: grid.loads(grid_swivel, 60.0, 0.025), repeat=3)
    rate_grid = grid_states / t_grid

    def chunked():
        for start in range(0, n, CHUNK):
            castor.loads(swivel[start:start + CHUNK], 60.0, 0.025)
    t_chunked = best_time(chunked, repeat=3)

    tracemalloc.start()
    castor.loads(swivel[:CHUNK], 60.0, 0.025)
    _, peak_chunk = tracemalloc.get_traced_memory()
    tracemalloc.reset_peak()
    chunked()
    _, peak_stream = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    design = castor.as_dict()
    points = 3000
    start = time.perf_counter()
    for d in swivel[:: max(n // points, 1)][:points]:
        point_loads(**design, swivel=d, normal_force=60.0, rolling_resistance=0.025)
    rate_point = points / (time.perf_counter() - start)

    rows = [
        ("full loads, 1 design x %d swivel states" % n, f"{rate_one:,.0f} solutions/s", f"{one * 1e3:.1f} ms"),
        (f"broadcast grid 50 cant x 20 trail x {grid_swivel.size} swivel", f"{rate_grid:,.0f} solutions/s",
         f"{t_grid * 1e3:.1f} ms"),
        (f"chunked ({CHUNK} states a chunk), {n} states", f"{n / t_chunked:,.0f} solutions/s",
         f"{t_chunked * 1e3:.1f} ms"),
        ("baseline: per-point 10x10 numpy.linalg.solve", f"{rate_point:,.0f} solutions/s", ""),
        ("ratio, vectorized / per-point", f"{rate_one / rate_point:,.0f}x", ""),
        (f"peak memory per state, one chunk of {CHUNK}", f"{peak_chunk / CHUNK:,.0f} B/state", ""),
        (f"peak memory per state, {n} states in chunks", f"{peak_stream / n:,.1f} B/state", ""),
    ]
    targets = [(rate_one >= 5e6, "solutions/s >= 5e6"), (rate_one / rate_point >= 300, "ratio >= 300"),
               (peak_chunk / CHUNK < 1024, "peak memory < 1 KB/state")]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
