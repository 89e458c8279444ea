"""Shared helpers of the benchmark scripts: one core, best-of-n timing."""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # one core, set before NumPy loads

import time


def best_time(function, repeat=5):
    """The fastest of ``repeat`` runs of ``function()``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def print_rows(rows, targets, check: bool) -> int:
    """Print aligned result rows and the targets; return the exit status for ``--check``."""
    width = max(len(r[0]) for r in rows)
    for label, *values in rows:
        print(f"{label:<{width}}  " + "  ".join(f"{v:>24}" if i == 0 else v for i, v in enumerate(values)))
    missed = [label for ok, label in targets if not ok]
    print("targets: " + ("all met" if not missed else "missed: " + ", ".join(missed)))
    return 1 if (check and missed) else 0
