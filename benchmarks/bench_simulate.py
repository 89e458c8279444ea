"""Benchmark of the simulation: the chair's rates per call, one 60 s run, 1,000 60 s runs in a batch.

One formulation of the chair's rates (:mod:`castorlab.vehicle.dynamics`) serves every path: compiled
to straight-line floats for a single run (:mod:`castorlab.trace`), evaluated on NumPy arrays for a
batch and the linearization. The rows, all ratios taken in the same run:

- the rates of one state: compiled, the formulation evaluated on floats, and on arrays of one state;
- one 60 s run with LSODA: on the compiled rates against the same run on the evaluated ones;
- with ``--baseline REV``: the 60 s run of another commit (``git archive``; for example the last one
  whose single run had a hand-written plain-float rate function) against this tree's, each in a fresh
  process, in turn;
- 1,000 start-ups of 60 s in one batch against the same runs one by one.

Run: ``python benchmarks/bench_simulate.py [--check] [--runs N] [--baseline REV]``. With ``--check`` it
exits 1 when a target is missed: one 60 s run within 2x the baseline's CPU (when a baseline is given),
1,000 runs under 10 s. Times are CPU seconds (the machine may be shared); wall seconds beside them.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _floor import extract_revision
from _timing import print_rows  # first: pins one core before NumPy loads

from castorlab.numbers import ARRAYS, FLOATS
from castorlab.vehicle import simulate as sim
from castorlab.vehicle.dynamics import rates
from castorlab.vehicle.model import Handle, Vehicle

#: what a fresh process runs to time one 60 s run of a source tree: CPU seconds per run on stdout
ONE_RUN = """
import time
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.simulate import simulate
chair = Vehicle.preset("proof-of-concept-3-wheel")
simulate(chair, duration=1.0)
best = float("inf")
for _ in range(3):
    start = time.process_time()
    simulate(chair, duration=60.0)
    best = min(best, time.process_time() - start)
print(best)
"""


def best_cpu(function, repeat=3):
    """The fastest of ``repeat`` runs of ``function()``: (CPU seconds, wall seconds of that run)."""
    best = (np.inf, np.inf)
    for _ in range(repeat):
        cpu, wall = time.process_time(), time.perf_counter()
        function()
        best = min(best, (time.process_time() - cpu, time.perf_counter() - wall))
    return best


def population(poc: Vehicle, runs: int, seed: int = 12):
    """``runs`` start-ups: occupants, cants, caregivers' speed gains and handle heights drawn at random."""
    rng = np.random.default_rng(seed)
    chair = poc.with_castor(0, cant=rng.uniform(0.0, 0.12, runs)).replace(mass=rng.uniform(45.0, 75.0, runs))
    handle = Handle("bar", 0.0, -0.40, z=rng.uniform(0.8, 1.2, runs))
    caregiver = sim.Caregiver(speed_gain=rng.uniform(30.0, 90.0, runs), ramp_time=rng.uniform(2.0, 8.0, runs))
    return chair, handle, caregiver


def one_run_of(source: Path) -> float:
    """CPU seconds of one 60 s run of the package in ``source``, in a fresh process."""
    env = dict(os.environ, PYTHONPATH=str(source))
    result = subprocess.run([sys.executable, "-c", ONE_RUN], env=env, capture_output=True, text=True)
    if result.returncode:
        raise SystemExit(f"the run of {source} failed:\n{result.stderr[-2000:]}")
    return float(result.stdout.split()[-1])


def baseline_rows(revision: str, repeat: int = 3) -> tuple:
    """Rows of this tree's 60 s run against ``revision``'s, in turn, and the median ratio."""
    here = Path(__file__).resolve().parents[1] / "src"
    with tempfile.TemporaryDirectory() as scratch:
        old = extract_revision(revision, Path(scratch))
        pairs = [(one_run_of(here), one_run_of(old)) for _ in range(repeat)]
    ratio = statistics.median(new / base for new, base in pairs)
    rows = [
        ("60 s run, this tree (fresh process)", f"{statistics.median(p[0] for p in pairs):.3f} s cpu", ""),
        (f"60 s run, {revision} (fresh process)", f"{statistics.median(p[1] for p in pairs):.3f} s cpu", ""),
        (f"  ratio this tree / {revision}", f"{ratio:.2f}x", "target <= 2"),
    ]
    return rows, ratio


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--runs", type=int, default=1000, help="runs in the batch (default 1000)")
    parser.add_argument("--baseline", metavar="REV", help="also time a 60 s run of this git revision")
    args = parser.parse_args(argv)
    poc, four = Vehicle.preset("proof-of-concept-3-wheel"), Vehicle.preset("conventional-4-wheel")

    # ---- the rates of one state (what LSODA asks for)
    model = sim._Model(poc, sim.STRAIGHT, "side-bar", sim.Caregiver())
    state = np.concatenate([model.initial_state(0.0), np.zeros(6)])
    state[3], state[4], state[5] = 0.6, 0.05, -0.4
    model.rhs(1.0, state)
    listed = list(state)
    calls = 2000
    t_compiled, _ = best_cpu(lambda: [model.rhs(1.0, state) for _ in range(calls)])
    t_floats, _ = best_cpu(lambda: [rates(FLOATS, model.chair, model.params, 1.0, listed) for _ in range(calls // 10)])
    column = state[:, None]
    array_chair = sim._Model(poc, sim.STRAIGHT, "side-bar", sim.Caregiver(), batch=True)
    t_arrays, _ = best_cpu(
        lambda: [rates(ARRAYS, array_chair.chair, array_chair.params, 1.0, list(column)) for _ in range(calls // 10)]
    )
    per = {"compiled": t_compiled / calls, "floats": t_floats / (calls // 10), "arrays": t_arrays / (calls // 10)}

    # ---- one 60 s run from rest with LSODA: compiled rates against the evaluated ones
    sim.simulate(poc, duration=1.0)
    rows_run, ratios = [], []
    for label, chair, handle in (
        ("3-wheel chair, side push", poc, "side-bar"),
        ("4-wheel chair, two castors", four, "rear-left"),
    ):
        slow_cpu, slow_wall = best_cpu(
            lambda chair=chair, handle=handle: sim._simulate(chair, handle=handle, duration=60.0, compiled=False)
        )
        fast_cpu, fast_wall = best_cpu(
            lambda chair=chair, handle=handle: sim.simulate(chair, handle=handle, duration=60.0)
        )
        ratios.append(slow_cpu / fast_cpu)
        rows_run += [
            (f"60 s run, {label}: rates evaluated", f"{slow_cpu:.3f} s cpu", f"(wall {slow_wall:.3f} s)"),
            (f"60 s run, {label}: rates compiled", f"{fast_cpu:.3f} s cpu", f"(wall {fast_wall:.3f} s)"),
            (f"  ratio evaluated / compiled, {label}", f"{slow_cpu / fast_cpu:.1f}x", ""),
        ]
    targets = []
    if args.baseline:
        more, ratio = baseline_rows(args.baseline)
        rows_run += more
        targets.append((ratio <= 2.0, f"one 60 s run within 2x of {args.baseline}"))

    # ---- a batch of 60 s start-ups, against the same runs one by one
    chair, handle, caregiver = population(poc, args.runs)
    batch_cpu, batch_wall = best_cpu(
        lambda: sim.simulate(chair, handle=handle, caregiver=caregiver, duration=60.0), repeat=1
    )
    sample = min(10, args.runs)
    small = population(poc, sample)

    def loop():
        for i in range(sample):
            sim.simulate(
                small[0]
                .with_castor(0, cant=float(small[0].castors[0].castor.cant[i]))
                .replace(mass=float(small[0].mass[i])),
                handle=Handle("bar", 0.0, -0.40, z=float(small[1].z[i])),
                caregiver=sim.Caregiver(
                    speed_gain=float(small[2].speed_gain[i]), ramp_time=float(small[2].ramp_time[i])
                ),
                duration=60.0,
            )

    loop_cpu, _ = best_cpu(loop, repeat=1)
    per_single = loop_cpu / sample
    rows = [
        ("rates of one state: compiled", f"{per['compiled'] * 1e6:.1f} us", ""),
        (
            "rates of one state: evaluated on floats",
            f"{per['floats'] * 1e6:.1f} us",
            f"{per['floats'] / per['compiled']:.1f}x the compiled",
        ),
        (
            "rates of one state: evaluated on arrays",
            f"{per['arrays'] * 1e6:.1f} us",
            f"{per['arrays'] / per['compiled']:.1f}x the compiled",
        ),
        *rows_run,
        (f"{args.runs} runs of 60 s, one batch", f"{batch_cpu:.2f} s cpu", f"(wall {batch_wall:.2f} s)"),
        (f"  baseline: {args.runs} single runs (from {sample})", f"{args.runs * per_single:.1f} s cpu", ""),
        ("  ratio loop / batch", f"{args.runs * per_single / batch_cpu:.1f}x", ""),
    ]
    targets.append((batch_cpu * 1000 / args.runs < 10.0, "1,000 runs of 60 s < 10 s"))
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
