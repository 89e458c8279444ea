"""Whole-process timing against the floor of any Python tool here: ``python -c "import numpy"``.

A command and the floor run in turn (A B A B ...), each in a fresh process; its CPU time is the
operating system's count for the finished child and its children (user + system), its wall time
a monotonic clock around it. The ratio is taken pair by pair and its median reported, so that a
machine whose speed drifts during the run (other work on it) moves both alike.
"""

import io
import os
import resource
import statistics
import subprocess
import sys
import tarfile
import time
from pathlib import Path

#: the floor: a fresh interpreter that imports NumPy and exits
FLOOR = (sys.executable, "-c", "import numpy")


def run_once(command, env=None, cwd=None) -> tuple[float, float]:
    """Wall and CPU seconds (user + system, with its children) of one run of ``command``; it must succeed."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run(command, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, command))} failed ({result.returncode}):\n{result.stderr[-2000:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def against_floor(commands: dict, repeat: int, env=None, cwd=None) -> dict:
    """Median wall and CPU of each command and of the floor, and each command's median CPU ratio to it.

    ``commands`` maps a label to an argument list, or to (argument list, environment) for a command
    that needs its own (``env`` is the floor's and the default); one warm-up run of each is not counted. Returns
    ``{label: {"wall", "cpu", "ratio"}}`` with the floor under ``"floor"``, and the median load
    average (1 min) under ``"load"``.
    """
    commands = {label: c if isinstance(c, tuple) else (c, env) for label, c in commands.items()}
    runs = {label: [] for label in commands}
    floor, loads = [], []
    for command, own in commands.values():
        run_once(command, own, cwd)
    run_once(FLOOR, env, cwd)
    for _ in range(repeat):
        loads.append(os.getloadavg()[0])
        for label, (command, own) in commands.items():
            runs[label].append(run_once(command, own, cwd))
            floor.append(run_once(FLOOR, env, cwd))  # a floor run beside each run: a pair
    out = {
        "floor": {
            "wall": statistics.median(w for w, _ in floor),
            "cpu": statistics.median(c for _, c in floor),
            "ratio": 1.0,
        }
    }
    for label, samples in runs.items():
        partners = floor[list(commands).index(label) :: len(commands)]
        out[label] = {
            "wall": statistics.median(w for w, _ in samples),
            "cpu": statistics.median(c for _, c in samples),
            "ratio": statistics.median(c / f for (_, c), (_, f) in zip(samples, partners)),
        }
    out["load"] = statistics.median(loads)
    return out


def extract_revision(revision: str, where: Path) -> Path:
    """The ``src`` tree of git ``revision`` of this repository, extracted into ``where``; returns its path."""
    root = Path(__file__).resolve().parents[1]
    archive = subprocess.run(["git", "-C", str(root), "archive", revision, "src"], capture_output=True, check=True)
    with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
        tar.extractall(where, filter="data")
    return where / "src"
