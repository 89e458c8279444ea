"""Benchmark of ``castorlab wedge -o x.stl`` against the NumPy floor, and of reading its mesh from OpenCascade.

Whole process: each run is a fresh ``python -m castorlab wedge --cant 0.1 --rake 0.05 --plate '4x M8
on 80x60mm' -o x.stl`` beside a ``python -c "import numpy"`` process in the same run (the floor,
``_floor.py``); the CPU ratio is the median of the pairs. With ``--baseline REV`` the command of an
older commit (``git archive``) is timed the same way.

In one process, on the same solid: meshing it with OpenCascade (``BRepMesh_IncrementalMesh`` at the
default 0.01 mm, the floor of any export), reading that mesh into arrays
(:func:`castorlab.cad.mesh.read_triangulation`), and reading it through build123d's ``tessellate`` (a
``Vector`` per point, the previous path), the medians of interleaved repeats.

Run: ``python benchmarks/bench_wedge.py [--repeat N] [--baseline REV] [--check]``. With ``--check``
it exits 1 when a target is missed: the command's CPU at most 30 times the floor's, and reading the
mesh at most half the time OpenCascade takes to make it.
"""

import os

# the commands run as a user runs them: not pinned to one thread, as _timing pins this process
USER_ENVIRONMENT = dict(os.environ)

import argparse
import io
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from _floor import against_floor
from _timing import print_rows

ROOT = Path(__file__).resolve().parents[1]
#: budgets: CPU of the command / CPU of the floor; reading the mesh / making it
CPU_RATIO, READ_RATIO = 30.0, 0.5
ARGUMENTS = ("wedge", "--cant", "0.1", "--rake", "0.05", "--plate", "4x M8 on 80x60mm")


def _extract(revision: str, where: Path) -> Path:
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "src"], capture_output=True, check=True)
    with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
        tar.extractall(where, filter="data")
    return where / "src"


def _command(source: Path, out: Path) -> tuple:
    env = dict(USER_ENVIRONMENT, PYTHONPATH=str(source))
    return [sys.executable, "-m", "castorlab", *ARGUMENTS, "-o", str(out)], env


def _reading(repeat: int) -> dict:
    """Median CPU seconds of meshing the wedge, reading the mesh into arrays, and build123d's tessellate."""
    sys.path.insert(0, str(ROOT / "src"))
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.BRepTools import BRepTools

    from castorlab.cad.mesh import read_triangulation
    from castorlab.cad.solid import MESH_TOLERANCE, wedge_model

    model = wedge_model(0.1, 0.05, plate="4x M8 on 80x60mm")
    shape, tolerance = model.solid.wrapped, MESH_TOLERANCE * 1e3
    samples = {"mesh": [], "read": [], "tessellate": []}
    for _ in range(repeat):
        start = time.process_time()
        BRepTools.Clean_s(shape)
        BRepMesh_IncrementalMesh(shape, tolerance, False, 0.1, True)
        samples["mesh"].append(time.process_time() - start)
        start = time.process_time()
        vertices, triangles = read_triangulation(shape)
        samples["read"].append(time.process_time() - start)
        start = time.process_time()
        model.solid.tessellate(tolerance, 0.1)  # reuses the mesh
        samples["tessellate"].append(time.process_time() - start)
    out = {key: statistics.median(values) for key, values in samples.items()}
    out["points"], out["triangles"] = len(vertices), len(triangles)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="pairs of runs; the medians count (default 5)")
    parser.add_argument("--baseline", metavar="REV", help="also time the command of this git revision")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        commands = {"castorlab wedge -o x.stl": _command(ROOT / "src", scratch / "x.stl")}
        if args.baseline:
            commands[f"the same, {args.baseline}"] = _command(
                _extract(args.baseline, scratch / "old"), scratch / "old.stl"
            )
        times = against_floor(commands, args.repeat, env=USER_ENVIRONMENT, cwd=scratch)
    reading = _reading(args.repeat)
    floor = times["floor"]
    rows = [("floor: python -c 'import numpy'", f"{floor['cpu']:.3f} s CPU", f"{floor['wall']:.3f} s wall")]
    for label in commands:
        t = times[label]
        rows.append((label, f"{t['cpu']:.2f} s CPU ({t['ratio']:.1f}x floor)", f"{t['wall']:.2f} s wall"))
    read_ratio = reading["read"] / reading["mesh"]
    rows += [
        (
            f"OpenCascade meshes the wedge ({reading['points']} points, {reading['triangles']} triangles)",
            f"{reading['mesh'] * 1e3:.0f} ms",
            "",
        ),
        (
            "reading the mesh into arrays (castorlab.cad.mesh.read_triangulation)",
            f"{reading['read'] * 1e3:.0f} ms",
            f"{read_ratio:.2f}x the meshing",
        ),
        (
            "reading it through build123d's tessellate (previous path)",
            f"{reading['tessellate'] * 1e3:.0f} ms",
            f"{reading['tessellate'] / reading['read']:.1f}x the arrays",
        ),
        ("load average (1 min) during the runs", f"{times['load']:.1f}", f"on {os.cpu_count()} cores"),
    ]
    command = times["castorlab wedge -o x.stl"]
    targets = [
        (command["ratio"] <= CPU_RATIO, f"wedge CPU <= {CPU_RATIO:g}x the floor"),
        (read_ratio <= READ_RATIO, f"reading the mesh <= {READ_RATIO:g}x making it"),
    ]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
