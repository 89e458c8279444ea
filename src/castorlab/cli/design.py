"""``castorlab design``: the cant (and rake) that lets the vehicle be pushed from a handle.

Straight motion by default; ``--profile`` designs for a use profile (a TOML
file of maneuvers, or ``default`` for a built-in everyday profile) by
minimizing the weighted RMS free moment. ``--chart`` adds the design chart.
"""

from __future__ import annotations

from ._options import add_format_argument, add_vehicle_arguments, load_vehicle


def add_arguments(parser) -> None:
    add_vehicle_arguments(parser)
    parser.add_argument("--profile", metavar="FILE.toml|default",
                        help="design for a use profile of maneuvers (default: straight motion only)")
    parser.add_argument("--rake", action="store_true", help="design cant and rake together (with --profile)")
    parser.add_argument("--any-castor", action="store_true",
                        help="with --profile: try every castor and keep the best")
    parser.add_argument("--bounds", default="-0.5:0.5", metavar="LOW:HIGH",
                        help="bounds of the designed angles (rad or e.g. -20:20deg; default -0.5:0.5)")
    add_format_argument(parser)
    parser.add_argument("--chart", metavar="FILE.png|svg",
                        help="also write the design chart (cant against push-bar offset) and its CSV")


def _bounds(text):
    from castorlab.errors import ParameterError
    from castorlab.units import parse_elements

    if ":" not in text:
        raise ParameterError(f"--bounds: expected LOW:HIGH, got {text!r}")
    parts = parse_elements(text, ":", "angle", "--bounds")
    if len(parts) != 2:
        raise ParameterError(f"--bounds: expected LOW:HIGH, got {text!r}")
    return tuple(parts)


def run(args) -> int:
    import numpy as np

    from castorlab.vehicle.steady import DEFAULT_PROFILE, STRAIGHT, read_profile, steady_state
    from castorlab.vehicle.cant_design import design_chart, design_for_profile, zero_moment_cant

    from ._output import write_rows

    from castorlab.errors import ParameterError

    from ._files import check_file_target

    for flag_, given in (("--rake", args.rake), ("--any-castor", args.any_castor)):
        if given and not args.profile:
            raise ParameterError(f"{flag_} designs for a use profile: give --profile default or --profile FILE.toml "
                                 "(straight motion alone designs the cant of one castor)")
    if args.out is not None:
        check_file_target(args.out, "--out")
    if args.chart is not None:
        check_file_target(args.chart, "--chart")
    vehicle = load_vehicle(args)
    handle = vehicle.handle(args.handle)
    bounds = _bounds(args.bounds)
    if args.profile:
        profile = DEFAULT_PROFILE if args.profile == "default" else read_profile(args.profile)
        variables = ("cant", "rake") if args.rake else ("cant",)
        design = design_for_profile(vehicle, profile, handle, variables=variables,
                                    castor=None if args.any_castor else args.castor, bounds=bounds, rake_bounds=bounds)
        castor, cant, rake = design.castor, design.cant, design.rake
        labels = design.maneuvers
        meta = {"vehicle": vehicle.name or args.vehicle, "handle": handle.name, "castor": castor,
                "cant": f"{cant:.6g} rad ({np.degrees(cant):.3g} deg)",
                "rake": f"{rake:.6g} rad ({np.degrees(rake):.3g} deg)",
                "rms_free_moment": f"{design.rms_free_moment:.4g} N m", "optimizer": design.message}
    else:
        profile = (STRAIGHT,)
        result = zero_moment_cant(vehicle, handle, castor=args.castor, bounds=bounds)
        if not result.found:
            from castorlab.errors import CastorlabError
            raise CastorlabError(f"no cant within --bounds {args.bounds} makes the free moment zero; widen the bounds")
        castor, cant = result.castor, float(result.cant)
        rake = float(np.asarray(vehicle.castors[castor].castor.rake))
        labels = (STRAIGHT.label,)
        meta = {"vehicle": vehicle.name or args.vehicle, "handle": handle.name, "castor": castor,
                "cant": f"{cant:.6g} rad ({np.degrees(cant):.3g} deg)"}
    designed = vehicle.with_castor(castor, cant=cant, rake=rake)
    original = vehicle.with_castor(castor, cant=0.0, rake=0.0)
    rows = {"maneuver": [], "weight": [], "push_force": [], "free_moment": [], "free_moment_vertical_axis": [],
            "swivel": []}
    for label, maneuver in zip(labels, profile):
        state, vertical = steady_state(designed, maneuver, handle), steady_state(original, maneuver, handle)
        rows["maneuver"].append(label)
        rows["weight"].append(float(maneuver.weight))
        rows["push_force"].append(float(state.push_force))
        rows["free_moment"].append(float(state.free_moment))
        rows["free_moment_vertical_axis"].append(float(vertical.free_moment))
        rows["swivel"].append(float(state.swivel[..., castor]))
    units = {"weight": "1", "push_force": "N", "free_moment": "N m", "free_moment_vertical_axis": "N m",
             "swivel": "rad"}
    write_rows(args.out, args.format, rows, units, meta)
    if args.chart is not None:
        _write_chart(args, vehicle, handle, castor, bounds, design_chart)
    return 0


def _write_chart(args, vehicle, handle, castor, bounds, design_chart) -> None:
    import sys

    import numpy as np

    from castorlab.errors import ParameterError
    from castorlab.report.plots import plot_design_chart

    from ._files import atomic_file, check_file_target, write_bytes
    from ._options import figure_bytes

    path = check_file_target(args.chart, "--chart")
    if path.suffix.lower() not in (".png", ".svg"):
        raise ParameterError(f"--chart = {args.chart!r}: the chart is written as .png or .svg")
    table = check_file_target(path.with_suffix(".csv"), "--chart (its CSV)")
    chart = design_chart(vehicle, np.linspace(0.05, 0.6, 50), np.linspace(0.05, 0.5, 10), handle,
                         castor=castor, bounds=bounds)
    write_bytes(path, figure_bytes(plot_design_chart(chart), path, "--chart", 130), "--chart")
    with atomic_file(table, "--chart (its CSV)") as stream:
        stream.write("load_fraction," + ",".join(f"offset_{o:.4f}m" for o in chart.offset) + "\n")
        for fraction, row in zip(chart.load_fraction, chart.cant):
            stream.write(f"{fraction!r}," + ",".join(repr(float(c)) for c in row) + "\n")
    sys.stderr.write(f"wrote {path} and {table}\n")
