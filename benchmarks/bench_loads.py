"""Benchmark of the castor loads against the NumPy floor and the per-point ten-unknown linear solve, in
one run.

The *floor* is what any NumPy implementation must do: cos and sin of the swivel angles and
writing result arrays of the size of :class:`~castorlab.castor.loads.Loads` (eight scalar
fields, three (..., 3) vectors, a mask). The loads evaluate the one formulation of the castor
(:mod:`castorlab.castor.frames`, :mod:`castorlab.castor.wrench`): in plain floats for one state, on
NumPy arrays block by block otherwise.

Times are process CPU time (the machine may be shared), the median of interleaved repeats.

Run: ``python benchmarks/bench_loads.py [--check] [--states N]``. With ``--check`` it exits 1
when a target is missed: loads within 2x of the floor at 1e6 states and 3x at 1e3, a single state
under 30 us, (1, N) and (2, N/2) shapes within 1.2x of (N,), and < 1 KB peak memory per state.
"""

import argparse
import math
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from _timing import print_rows  # first: pins one core before NumPy loads

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference import point_loads

from castorlab import Castor

CHUNK = 65536


def cpu_times(functions: dict, repeat: int, number: int = 1) -> dict:
    """Median process CPU time of each function (s per call), repeats interleaved."""
    samples = {name: [] for name in functions}
    for _ in range(repeat):
        for name, function in functions.items():
            start = time.process_time()
            for _ in range(number):
                function()
            samples[name].append((time.process_time() - start) / number)
    return {name: statistics.median(values) for name, values in samples.items()}


def floor(swivel):
    """cos and sin of the states and result arrays of the size of Loads, written once."""
    shape = np.shape(swivel)
    cd, sd = np.cos(swivel), np.sin(swivel)
    scalars = [np.empty(shape) for _ in range(8)]
    vectors = [np.empty((*shape, 3)) for _ in range(3)]
    for i, out in enumerate(scalars):
        out[...] = cd if i % 2 else sd
    for out in vectors:
        out[..., 0], out[..., 1], out[..., 2] = cd, sd, cd
    mask = np.zeros(shape, dtype=bool)
    return scalars, vectors, mask


def peak_bytes(function) -> int:
    tracemalloc.start()
    tracemalloc.reset_peak()
    function()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--states", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args(argv)
    castor = Castor.preset("reference-treadmill")
    n = args.states
    swivel = np.linspace(-math.pi, math.pi, n)
    small = swivel[:: n // 1000][:1000].copy()
    castor.loads(small, 60.0, 0.025)  # warm-up

    big = cpu_times({"loads": lambda: castor.loads(swivel, 60.0, 0.025), "floor": lambda: floor(swivel)}, args.repeat)
    tiny = cpu_times(
        {"loads": lambda: castor.loads(small, 60.0, 0.025), "floor": lambda: floor(small)}, args.repeat, 200
    )
    one = cpu_times({"loads": lambda: castor.loads(0.3, 60.0, 0.025)}, args.repeat, 2000)
    half = n // 2 * 2
    shapes = cpu_times(
        {
            "(N,)": lambda: castor.loads(swivel[:half], 60.0, 0.025),
            "(1, N)": lambda: castor.loads(swivel[None, :half], 60.0, 0.025),
            "(2, N/2)": lambda: castor.loads(swivel[:half].reshape(2, -1), 60.0, 0.025),
        },
        max(3, args.repeat // 2),
    )

    grid = castor.replace(
        cant=np.linspace(0.0, 0.2, 50)[:, None, None], trail=np.linspace(0.03, 0.07, 20)[None, :, None]
    )
    grid_swivel = np.linspace(-math.pi, math.pi, max(n // 1000, 1))
    grid_states = 50 * 20 * grid_swivel.size
    t_grid = cpu_times({"grid": lambda: grid.loads(grid_swivel, 60.0, 0.025)}, 3)["grid"]

    peak_chunk = peak_bytes(lambda: castor.loads(swivel[:CHUNK], 60.0, 0.025))
    peak_row = peak_bytes(lambda: castor.loads(swivel[None, :half], 60.0, 0.025))
    peak_two = peak_bytes(lambda: castor.loads(swivel[:half].reshape(2, -1), 60.0, 0.025))

    design = castor.as_dict()
    points = 2000
    start = time.process_time()
    for d in small[:points]:
        point_loads(**design, swivel=d, normal_force=60.0, rolling_resistance=0.025)
    rate_point = min(points, small.size) / (time.process_time() - start)

    ratio_big, ratio_small = big["loads"] / big["floor"], tiny["loads"] / tiny["floor"]
    row, two = shapes["(1, N)"] / shapes["(N,)"], shapes["(2, N/2)"] / shapes["(N,)"]
    rows = [
        (f"loads, {n} states", f"{n / big['loads']:,.0f} states/s", f"{big['loads'] * 1e3:.1f} ms"),
        (
            f"floor, {n} states (cos, sin, write the outputs)",
            f"{n / big['floor']:,.0f} states/s",
            f"{big['floor'] * 1e3:.1f} ms",
        ),
        (f"ratio loads / floor at {n}", f"{ratio_big:.2f}x", "target <= 2"),
        ("loads, 1000 states", f"{tiny['loads'] * 1e6:.1f} us", f"floor {tiny['floor'] * 1e6:.1f} us"),
        ("ratio loads / floor at 1000", f"{ratio_small:.2f}x", "target <= 3"),
        ("one state (fixed cost of a call)", f"{one['loads'] * 1e6:.1f} us", "target < 30"),
        (f"shape (1, N) / (N,), N = {half}", f"{row:.2f}x", "target <= 1.2"),
        ("shape (2, N/2) / (N,)", f"{two:.2f}x", "target <= 1.2"),
        (
            f"broadcast grid 50 cant x 20 trail x {grid_swivel.size} swivel",
            f"{grid_states / t_grid:,.0f} states/s",
            f"{t_grid * 1e3:.1f} ms",
        ),
        (
            "baseline: per-point 10x10 numpy.linalg.solve",
            f"{rate_point:,.0f} states/s",
            f"loads {n / big['loads'] / rate_point:,.0f}x faster",
        ),
        (f"peak memory per state, one chunk of {CHUNK}", f"{peak_chunk / CHUNK:,.0f} B/state", "target < 1024"),
        (f"peak memory per state, shape (1, {half})", f"{peak_row / half:,.0f} B/state", ""),
        (f"peak memory per state, shape (2, {half // 2})", f"{peak_two / half:,.0f} B/state", ""),
    ]
    targets = [
        (ratio_big <= 2.0, "loads/floor <= 2 at 1e6"),
        (ratio_small <= 3.0, "loads/floor <= 3 at 1e3"),
        (one["loads"] < 30e-6, "one state < 30 us"),
        (row <= 1.2 and two <= 1.2, "any shape blocks"),
        (max(peak_chunk / CHUNK, peak_row / half, peak_two / half) < 1024, "peak memory < 1 KB/state"),
    ]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
