"""Benchmark of the main job, ``castorlab report`` (default castor and chair), against the NumPy floor.

Each run is a fresh ``python -m castorlab report`` process (its worker processes included), beside a
``python -c "import numpy"`` process in the same run (the floor, ``_floor.py``); the CPU ratio is the
median of the pairs. Also timed: the report in one process (``CASTORLAB_WORKERS=1``: what the
workers bring to the wall time, and cost in CPU), the report with ``--png`` (each figure's PNG
too), and, with ``--baseline REV``, the report of an older commit extracted with ``git archive`` and
run the same way.

Run: ``python benchmarks/bench_report.py [--repeat N] [--baseline REV] [--check]``. With ``--check``
it exits 1 when a target is missed: the report's CPU at most 18 times the floor's, and at most 3 s
of wall time (a target for two idle cores: the load average is printed beside it).
"""

import os

# the commands run as a user runs them: not pinned to one thread, as _timing pins this process
USER_ENVIRONMENT = dict(os.environ)

import argparse
import sys
import tempfile
from pathlib import Path

from _floor import against_floor, extract_revision
from _timing import print_rows

ROOT = Path(__file__).resolve().parents[1]
#: budgets: CPU of the report / CPU of the floor, and wall seconds
CPU_RATIO, WALL = 18.0, 3.0


def _report(source: Path, out: Path, *extra, workers=None) -> tuple:
    """The command line and environment of one report run of the package in ``source``."""
    env = dict(USER_ENVIRONMENT, PYTHONPATH=str(source), MPLBACKEND="Agg")
    if workers is not None:
        env["CASTORLAB_WORKERS"] = str(workers)
    return [sys.executable, "-m", "castorlab", "report", "--out", str(out), "--force", *extra], env


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="pairs of runs; the medians count (default 5)")
    parser.add_argument("--baseline", metavar="REV", help="also time the report of this git revision")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        src = ROOT / "src"
        commands = {
            "report": _report(src, scratch / "new"),
            "report, one process": _report(src, scratch / "one", workers=1),
            "report --png": _report(src, scratch / "png", "--png"),
        }
        if args.baseline:
            old = extract_revision(args.baseline, scratch / "old")
            commands[f"report of {args.baseline}"] = _report(old, scratch / "old-out")
        times = against_floor(commands, args.repeat, env=USER_ENVIRONMENT, cwd=scratch)
    floor = times["floor"]
    rows = [("floor: python -c 'import numpy'", f"{floor['cpu']:.3f} s CPU", f"{floor['wall']:.3f} s wall")]
    for label in commands:
        t = times[label]
        rows.append((label, f"{t['cpu']:.2f} s CPU ({t['ratio']:.1f}x floor)", f"{t['wall']:.2f} s wall"))
    rows.append(("load average (1 min) during the runs", f"{times['load']:.1f}", f"on {os.cpu_count()} cores"))
    report = times["report"]
    targets = [
        (report["ratio"] <= CPU_RATIO, f"report CPU <= {CPU_RATIO:g}x the floor"),
        (report["wall"] <= WALL, f"report wall <= {WALL:g} s"),
    ]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
