"""Benchmark of the shimmy model: a 100 x 100 stability chart, and the ``castorlab shimmy`` table.

Run: ``python benchmarks/bench_shimmy.py [--baseline REV] [--repeat N] [--check]``.

- The chart (10,000 linearizations and their eigenvalues) in under 0.5 s on one core, vectorized
  with batched eigenvalues. Baseline in the same run: the same computation one point at a time
  (extrapolated from 100 points).
- ``castorlab shimmy`` (the default table: its speeds, the damping needed from 0.05 to 10 m/s
  and the margin) within 4 times the CPU of ``python -c "import numpy"``. Baselines in the same
  run, alternating: that NumPy import, the same command at the commit ``REV`` (default b2140c4,
  before the damping search was batched), and ``python -c "import numpy, scipy.optimize"``: the
  floor while the no-slip steady swivel (``castor/swivel.py``) still imports SciPy's root finders.
  CPU is user + system time of each child process, the best of ``N`` runs.
"""

import argparse
import io
import os
import resource
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import numpy as np
from _timing import best_time, print_rows  # first: pins one core before NumPy loads

from castorlab.castor.design import Castor
from castorlab.castor.shimmy import towed_castor_stability
from castorlab.castor.shimmy_design import shimmy_chart
from castorlab.castor.tire import Tire

ROOT = Path(__file__).resolve().parents[1]


def _cpu(command, source) -> float:
    """User + system CPU seconds of one child process."""
    env = dict(os.environ, PYTHONPATH=str(source))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, env=env, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _extract(revision: str, where: Path) -> Path:
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "src"], capture_output=True, check=True)
    with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
        tar.extractall(where, filter="data")
    return where / "src"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--baseline", default="b2140c4", help="git revision of the old table (default b2140c4)")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each command, the best counts (default 5)")
    args = parser.parse_args(argv)
    castor, tire = Castor.preset("reference-treadmill"), Tire(relaxation_length=0.08)
    trails, speeds = np.linspace(0.005, 0.1, 100), np.linspace(0.1, 5.0, 100)
    options = dict(normal_force=60.0, tire=tire, swivel_inertia=0.0025, swivel_damping=0.02)
    shimmy_chart(castor, trails[:2], speeds[:2], **options)  # warm-up (imports)
    t_chart = best_time(lambda: shimmy_chart(castor, trails, speeds, **options), 5)
    sample = [(e, v) for e in trails[::10] for v in speeds[::10]]
    t_point = best_time(
        lambda: [towed_castor_stability(castor.replace(trail=e), v, on_undefined="nan", **options) for e, v in sample],
        1,
    ) / len(sample)

    table = [sys.executable, "-m", "castorlab", "shimmy"]
    commands = {
        "numpy": [sys.executable, "-c", "import numpy"],
        "scipy.optimize": [sys.executable, "-c", "import numpy, scipy.optimize"],
    }
    with tempfile.TemporaryDirectory() as scratch:
        old = _extract(args.baseline, Path(scratch))
        times = {"numpy": [], "table": [], "old table": [], "scipy.optimize": []}
        loads = []
        for _ in range(args.repeat):
            loads.append(os.getloadavg()[0])
            times["numpy"].append(_cpu(commands["numpy"], ROOT / "src"))
            times["table"].append(_cpu(table, ROOT / "src"))
            times["old table"].append(_cpu(table, old))
            times["scipy.optimize"].append(_cpu(commands["scipy.optimize"], ROOT / "src"))
    cpu = {k: min(v) for k, v in times.items()}
    ratio = cpu["table"] / cpu["numpy"]
    rows = [
        ("100 x 100 shimmy chart (batched eigenvalues)", f"{t_chart:.3f} s"),
        ("  baseline: 10,000 single-point calls (from 100)", f"{1e4 * t_point:.1f} s"),
        ("  ratio, batched / per-point loop", f"{1e4 * t_point / t_chart:.0f}x"),
        ("python -c 'import numpy' (CPU)", f"{cpu['numpy']:.3f} s"),
        ("castorlab shimmy, this tree (CPU)", f"{cpu['table']:.3f} s", f"{ratio:.1f}x numpy"),
        (
            f"castorlab shimmy at {args.baseline} (CPU)",
            f"{cpu['old table']:.3f} s",
            f"{cpu['old table'] / cpu['numpy']:.1f}x numpy",
        ),
        (
            "python -c 'import numpy, scipy.optimize' (CPU)",
            f"{cpu['scipy.optimize']:.3f} s",
            f"{cpu['scipy.optimize'] / cpu['numpy']:.1f}x numpy",
        ),
        (
            "  the table without the scipy.optimize import",
            f"{cpu['table'] - cpu['scipy.optimize'] + cpu['numpy']:.3f} s",
            f"{(cpu['table'] - cpu['scipy.optimize']) / cpu['numpy'] + 1:.1f}x numpy",
        ),
        ("load average (1 min) during the runs", f"{np.median(loads):.1f}", f"on {os.cpu_count()} cores"),
    ]
    return print_rows(rows, [(t_chart < 0.5, "chart < 0.5 s"), (ratio <= 4.0, "shimmy table <= 4x numpy")], args.check)


if __name__ == "__main__":
    sys.exit(main())
