"""``castorlab simulate``: push the vehicle over time and report the caregiver's effort.

With ``--compare`` it runs the vertical axis against the cant designed for
straight motion at the handle (or ``--cant``), the figure people want: the
chair veers with the vertical axis and runs straight with the cant.
"""

from __future__ import annotations

from ._options import add_format_argument, add_vehicle_arguments, load_vehicle

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab simulate`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    add_vehicle_arguments(parser)
    parser.add_argument("--cant", metavar="X", help="cant of the chosen castor (rad or e.g. 6deg; default: as in the "
                                                    "vehicle)")
    parser.add_argument("--compare", action="store_true",
                        help="run a vertical axis and the cant designed for straight motion (or --cant) side by side")
    parser.add_argument("--duration", default="60s", metavar="T", help="simulated time (default 60s)")
    parser.add_argument("--push", choices=("speed", "constant"), default="speed",
                        help="hold a speed (default) or push with a constant force")
    parser.add_argument("--speed", default="3km/h", metavar="V", help="target speed (default 3km/h)")
    parser.add_argument("--force", default=None, metavar="F",
                        help="constant push force (default: the steady push at --speed)")
    parser.add_argument("--heading-gain", default="0", metavar="K",
                        help="heading-holding free moment, N m per rad (default 0: none)")
    parser.add_argument("--heading-damping", default="0", metavar="D",
                        help="its damping, N m s per rad (default 0)")
    parser.add_argument("--start", choices=("rest", "moving"), default="rest",
                        help="start from rest with the castor neutral (default) or at speed with it trailing")
    parser.add_argument("--grade", default="0", metavar="A", help="grade (rad or e.g. 2deg)")
    parser.add_argument("--cross-slope", dest="cross_slope", default="0", metavar="A", help="cross slope")
    add_format_argument(parser)
    parser.add_argument("--trajectory", metavar="FILE.csv", help="write the sampled trajectories as CSV")
    parser.add_argument("--plot", metavar="FILE.png|svg", help="write paths, headings and free moments")


def run(args) -> int:
    """Run ``castorlab simulate``.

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
    import time

    import numpy as np

    from castorlab.errors import ParameterError
    from castorlab.units import parse_quantity
    from castorlab.vehicle.cant_design import castor_indices, zero_moment_cant
    from castorlab.vehicle.simulate import Caregiver, simulate
    from castorlab.vehicle.steady import Maneuver, steady_state

    from ._options import castor_index
    from ._output import write_rows

    from ._files import check_file_target

    for option, value in (("--out", args.out), ("--trajectory", args.trajectory), ("--plot", args.plot)):
        if value is not None:
            check_file_target(value, option)
    vehicle = load_vehicle(args)
    chosen = castor_index(args, vehicle)
    indices = castor_indices(vehicle, chosen)
    if args.plot and not args.plot.lower().endswith((".png", ".svg")):
        raise ParameterError(f"--plot = {args.plot!r}: the plot is written as .png or .svg")
    from castorlab.constants import MAX_CAREGIVER_GAIN, MAX_DURATION, MAX_SPEED
    from castorlab.validation import check_at_most

    speed = check_at_most("--speed", parse_quantity(args.speed, "speed", "--speed"), MAX_SPEED, "speed")
    duration = check_at_most("--duration", parse_quantity(args.duration, "time", "--duration"), MAX_DURATION,
                             "time", "positive")
    gains = {name: check_at_most(flag_, parse_quantity(text, "dimensionless", flag_), MAX_CAREGIVER_GAIN, unit=unit)
             for name, flag_, text, unit in (("heading_gain", "--heading-gain", args.heading_gain, "N m/rad"),
                                             ("heading_damping", "--heading-damping", args.heading_damping,
                                              "N m s/rad"))}
    maneuver = Maneuver(speed=speed, grade=parse_quantity(args.grade, "angle", "--grade"),
                        cross_slope=parse_quantity(args.cross_slope, "angle", "--cross-slope"))

    def with_cant(cant, rake=None):
        chair = vehicle
        for index in indices:
            chair = chair.with_castor(index, cant=cant) if rake is None else chair.with_castor(index, cant=cant,
                                                                                                  rake=rake)
        return chair

    runs = {}
    if args.compare:
        runs["vertical axis"] = with_cant(0.0, 0.0)
        if args.cant is not None:   # compare the vertical axis with the cant asked for
            cant = parse_quantity(args.cant, "angle", "--cant")
            runs[f"cant {cant:.4f} rad"] = with_cant(cant)
        else:
            designed = float(zero_moment_cant(vehicle, handle=args.handle, castor_index=chosen).cant)
            if not np.isfinite(designed):
                raise ParameterError("--compare: no cant within (-0.5, 0.5) rad zeroes the free moment at this "
                                     "handle; give one with --cant")
            runs[f"cant {designed:.4f} rad (designed)"] = with_cant(designed)
    else:
        chosen_vehicle = vehicle if args.cant is None else with_cant(parse_quantity(args.cant, "angle", "--cant"))
        runs[f"cant {float(np.asarray(chosen_vehicle.castors[indices[0]].castor.cant)):.4f} rad"] = chosen_vehicle
    summary = {k: [] for k in ("run", "cant", "mean_push_force", "rms_free_moment", "peak_free_moment",
                               "heading_change", "lateral_offset", "final_speed")}
    trajectories = {}
    for label, chair in runs.items():
        force = args.force
        if args.push == "constant" and force is None:
            force = float(steady_state(chair, maneuver, handle=args.handle).push_force)
        caregiver = Caregiver(push=args.push,
                              force=parse_quantity(force, "force", "--force") if force is not None else 5.0,
                              **gains)
        moving = args.start == "moving"
        started = time.perf_counter()
        sys.stderr.write(f"castorlab simulate: {label}, {duration:g} s ... ")
        sys.stderr.flush()
        run_ = simulate(chair, maneuver, handle=args.handle, caregiver=caregiver, duration=duration,
                        initial_speed=float(maneuver.speed) if moving else 0.0,
                        initial_swivel=[0.0] * len(chair.castors) if moving else None)
        sys.stderr.write(f"done in {time.perf_counter() - started:.2f} s\n")
        trajectories[label] = run_
        effort = run_.effort()
        summary["run"].append(label)
        summary["cant"].append(float(np.asarray(chair.castors[indices[0]].castor.cant)))
        for key in ("mean_push_force", "rms_free_moment", "peak_free_moment", "heading_change", "lateral_offset"):
            summary[key].append(getattr(effort, key))
        summary["final_speed"].append(float(run_.speed[-1]))
    units = {"cant": "rad", "mean_push_force": "N", "rms_free_moment": "N m", "peak_free_moment": "N m",
             "heading_change": "rad", "lateral_offset": "m", "final_speed": "m/s"}
    meta = {"vehicle": vehicle.name or args.vehicle, "handle": args.handle, "push": args.push,
            "start": args.start, "duration": f"{duration:g} s"}
    write_rows(args.out, args.format, summary, units, meta)
    if args.trajectory:
        _write_trajectories(args.trajectory, trajectories)
    if args.plot:
        from castorlab.report.plots import plot_trajectories

        from ._files import write_bytes
        from ._options import figure_bytes

        write_bytes(args.plot, figure_bytes(plot_trajectories(trajectories), args.plot, "--plot", 130), "--plot")
        sys.stderr.write(f"wrote {args.plot}\n")
    return 0


def _write_trajectories(path, trajectories) -> None:
    import sys

    import numpy as np

    from ._output import Writer, open_output

    first = next(iter(trajectories.values()))
    columns = ["run", *first.columns()]
    units = {"time": "s", "x": "m", "y": "m", "heading": "rad", "speed": "m/s", "yaw_rate": "rad/s",
             "push_force": "N", "free_moment": "N m", "rear_lateral_force": "N",
             **{name: "N" for name in first.columns() if name.startswith("normal_force_")}}
    with open_output(path, "--trajectory") as stream:
        writer = Writer(stream, "csv", columns, units)
        writer.begin()
        for label, run in trajectories.items():
            data = run.columns()
            data["run"] = np.full(run.time.shape, label, dtype=object)
            writer.write(data)
    sys.stderr.write(f"wrote {path}\n")
