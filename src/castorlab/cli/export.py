"""``castorlab export``: the vehicle as a MuJoCo model (MJCF) or a ROS/Gazebo robot (URDF).

``--mjcf FILE`` and ``--urdf FILE`` write either or both; ``--out FILE`` (or standard output)
writes the one ``--format`` names (default: by the file's suffix, else MJCF). ``--cant`` sets
the cant of the castors ``--castor`` picks, a value or ``designed`` (the zero-moment cant at
``--handle``, as ``castorlab design`` finds it). Names in the files and what to add for a
simulator: ``docs/export.md``.
"""

from __future__ import annotations

from ._options import CANT_SIGN, add_vehicle_arguments

__all__ = ["add_arguments", "run"]

#: file suffix -> format of --out
SUFFIXES = {".xml": "mjcf", ".mjcf": "mjcf", ".urdf": "urdf"}


def add_arguments(parser) -> None:
    """Add the options of ``castorlab export`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.description = (parser.description or "") + (
        " The chassis stands level when pushed straight at --handle; push the MuJoCo model at the site "
        f"handle-<name> (docs/export.md); {CANT_SIGN}."
    )
    add_vehicle_arguments(parser)
    group = parser.add_argument_group("the model")
    group.add_argument(
        "--cant",
        metavar="X|designed",
        help="cant of the castors --castor picks: a value (rad or e.g. 5deg) or 'designed', the cant "
        "that zeroes the free moment at --handle (default: the vehicle's own)",
    )
    group.add_argument(
        "--speed",
        default="0.83",
        metavar="X",
        help="speed of the push the chassis stands level in (m/s or e.g. 3km/h; default 0.83)",
    )
    group.add_argument(
        "--no-gazebo",
        dest="gazebo",
        action="store_false",
        help="URDF: leave out Gazebo's extensions (suspension springs, wheel friction and contact stiffness)",
    )
    output = parser.add_argument_group("output")
    output.add_argument("--mjcf", metavar="FILE.xml", help="write the MuJoCo model (MJCF) to FILE")
    output.add_argument("--urdf", metavar="FILE.urdf", help="write the URDF robot to FILE")
    output.add_argument(
        "--out",
        "-o",
        metavar="FILE",
        help="write the model --format names to FILE instead of standard output (written whole, "
        "never through a symbolic link)",
    )
    output.add_argument(
        "--format",
        choices=("mjcf", "urdf"),
        help="format of --out or standard output (default: by the suffix of --out, .xml or .urdf; else mjcf)",
    )


def _format(args) -> str:
    from pathlib import Path

    from castorlab.errors import ParameterError

    if args.format is not None:
        return args.format
    if args.out is None:
        return "mjcf"
    suffix = Path(args.out).suffix.lower()
    if suffix not in SUFFIXES:
        raise ParameterError(f"--out {args.out}: give --format mjcf or urdf, or a file ending in {', '.join(SUFFIXES)}")
    return SUFFIXES[suffix]


def _designed(args, vehicle, handle, chosen, units):
    """The vehicle with --cant applied to the chosen castors, and a words for what was done."""
    from castorlab.vehicle.cant_design import castor_indices, zero_moment_cant

    from ._units import TILT

    if args.cant is None:
        return vehicle, ""
    indices = castor_indices(vehicle, chosen)
    if args.cant.strip() == "designed":
        design = zero_moment_cant(vehicle, handle=handle, castor_index=chosen)
        cant, how = float(design.cant), f"designed at handle {handle.name}"
    else:
        cant, how = float(units.read(args.cant, "angle", "--cant", plausible=TILT)), "--cant"
    for index in indices:
        vehicle = vehicle.with_castor(index, cant=cant)
    names = ", ".join(vehicle.castors[i].name or str(i) for i in indices)
    return vehicle, f"; cant {cant:.6g} rad ({how}) at castor {names}"


def run(args) -> int:
    """Run ``castorlab export``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        Exit status, 0 on success (a user's error raises :class:`~castorlab.errors.CastorlabError`,
        which :func:`castorlab.cli.main` turns into one line and status 2).
    """
    import sys

    from castorlab.errors import ParameterError
    from castorlab.export.mjcf import export_mjcf
    from castorlab.export.urdf import export_urdf

    from ._files import atomic_file, check_file_target
    from ._options import build_chair
    from ._output import open_output
    from ._units import Units, flush_warnings

    targets = [
        (path, kind, option)
        for path, kind, option in ((args.mjcf, "mjcf", "--mjcf"), (args.urdf, "urdf", "--urdf"))
        if path is not None
    ]
    if args.out is not None or not targets:
        if args.out is not None:
            check_file_target(args.out, "--out")
        targets.append((args.out, _format(args), "--out"))
    elif args.format is not None:
        raise ParameterError("--format picks the format of --out (or standard output); --mjcf and --urdf name theirs")
    for path, _kind, option in targets:
        if path is not None:
            check_file_target(path, option)
    paths = [str(p) for p, _k, _o in targets if p is not None]
    if len(set(paths)) != len(paths):
        raise ParameterError(f"--mjcf, --urdf and --out name the same file {paths[0]}; give each its own")
    units = Units("export")
    chair = build_chair(args, units)  # the study's chair (castorlab.study.request)
    vehicle, handle, chosen = chair.vehicle, chair.handle, chair.castor_index
    vehicle, cant_words = _designed(args, vehicle, handle, chosen, units)
    speed = float(units.read(args.speed, "speed", "--speed", default="0.83"))
    if speed <= 0:
        raise ParameterError(f"--speed {args.speed}: the chassis stands level in a push at a speed > 0 m/s")
    common = {"level_handle": handle, "speed": speed}
    texts = {}
    for _path, kind, _option in targets:
        if kind not in texts:
            texts[kind] = (
                export_mjcf(vehicle, **common) if kind == "mjcf" else export_urdf(vehicle, gazebo=args.gazebo, **common)
            )
    flush_warnings()
    to_stdout = any(path is None for path, _kind, _option in targets)
    for path, kind, option in targets:
        if path is None:
            with open_output(None) as stream:
                stream.write(texts[kind])
            continue
        with atomic_file(path, option) as stream:
            stream.write(texts[kind])
        what = "MuJoCo model (MJCF)" if kind == "mjcf" else "URDF robot"
        print(
            f"wrote {path}: {what} of {vehicle.name or 'the vehicle'}{cant_words}; chassis level when pushed at "
            f"handle {handle.name} at {speed:g} m/s; push it at site handle-{handle.name}"
            + ("; rolling resistance: castorlab.export.runtime.RollingResistance each step" if kind == "mjcf" else ""),
            file=sys.stderr if to_stdout else sys.stdout,
        )
    return 0
