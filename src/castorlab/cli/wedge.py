"""``castorlab wedge``: the wedge adapter that sets the design's cant and rake, as STEP, STL or 3MF."""

from __future__ import annotations

__all__ = ["add_arguments", "run"]

from ._options import add_design_arguments, build_castor

#: s, measured on a shared 2-core machine (the whole command takes 5 to 15 s): loading the CAD kernel and
#: building the solid, then exporting it (a mesh at the default tolerance takes about as long as STEP)
EXPECTED_BUILD, EXPECTED_EXPORT = 4.0, 2.0


def add_arguments(parser) -> None:
    """Add the options of ``castorlab wedge`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    add_design_arguments(parser, sweep=False)
    group = parser.add_argument_group("the part")
    group.add_argument(
        "--plate",
        required=True,
        metavar="PATTERN",
        help="the castor top plate's bolt pattern, e.g. '4x M8 on 80x60mm' (rectangle, first size "
        "forward) or '4x M6 on 70mm circle'; its holes run along the swivel axis",
    )
    group.add_argument(
        "--mount",
        metavar="PATTERN",
        help="the mount's bolt pattern (vertical holes); default: the plate's pattern turned by --mount-rotation",
    )
    group.add_argument(
        "--mount-rotation",
        dest="mount_rotation",
        default="45deg",
        metavar="X",
        help="turn of the default mount pattern against the plate's (default 45deg)",
    )
    group.add_argument("--diameter", metavar="X", help="disc diameter (m or e.g. 130mm; default: the least that fits)")
    group.add_argument(
        "--min-thickness",
        dest="min_thickness",
        metavar="X",
        help="thickness at the thin side (m or e.g. 10mm; default: the least the counterbores allow)",
    )
    group.add_argument(
        "--counterbore-depth",
        dest="counterbore_depth",
        metavar="X",
        help="depth of all counterbores (default: bolt head height + 0.5 mm; 0 for none)",
    )
    group.add_argument(
        "--no-engrave", dest="engrave", action="store_false", help="leave out the engraved forward arrow and angles"
    )
    group.add_argument(
        "--tolerance",
        default="0.01mm",
        metavar="X",
        help="largest distance of the STL/3MF mesh from the exact surface (default 0.01mm)",
    )
    parser.add_argument(
        "--out",
        "-o",
        default="wedge.step",
        metavar="FILE",
        help="output file: .step/.stp (CAD), .stl or .3mf (printing); default wedge.step",
    )


def run(args) -> int:
    """Run ``castorlab wedge``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        Exit status (0).
    """
    import math
    from pathlib import Path

    from castorlab.cad.patterns import parse_pattern
    from castorlab.cad.solid import export_format, mesh_tolerance, plan_wedge
    from castorlab.constants import MAX_WEDGE_SIZE
    from castorlab.units import parse_quantity
    from castorlab.validation import check_at_most

    from ._files import atomic_path
    from ._progress import Activity
    from ._units import Units

    # every option is checked before the CAD kernel loads (castorlab.cli.main has checked --out already)
    export_format(args.out)
    castor = build_castor(args, sweep=False, units=Units("wedge"))
    options = {}
    if args.counterbore_depth is not None:  # both patterns' counterbores: named by its own option
        depth = parse_quantity(args.counterbore_depth, "length", "--counterbore-depth")
        options["counterbore_depth"] = float(check_at_most("counterbore_depth", depth, MAX_WEDGE_SIZE, "length"))
    plate = parse_pattern(args.plate, "--plate", **options)
    mount = parse_pattern(args.mount, "--mount", **options) if args.mount else None
    lengths = {
        name: parse_quantity(getattr(args, name), "length", "--" + name.replace("_", "-"))
        for name in ("diameter", "min_thickness")
        if getattr(args, name) is not None
    }
    tolerance = mesh_tolerance(parse_quantity(args.tolerance, "length", "--tolerance"))
    rotation = parse_quantity(args.mount_rotation, "angle", "--mount-rotation")
    design = dict(plate=plate, mount=mount, mount_rotation=rotation, engrave=args.engrave, **lengths)
    plan_wedge(castor.cant, castor.rake, **design)  # sizes, overlaps, the 1 m limit: no kernel needed
    with Activity("castorlab wedge: building the solid", expected=EXPECTED_BUILD):
        from castorlab.cad.solid import wedge_model  # loads the CAD kernel (seconds)

        model = wedge_model(castor.cant, castor.rake, **design)
    with atomic_path(args.out, "--out") as temporary:  # the one output guard: whole, in place, never through a link
        with Activity(f"castorlab wedge: writing {Path(args.out).name}", expected=EXPECTED_EXPORT):
            model.export(temporary, tolerance=tolerance)
    w = model.wedge
    print(
        f"wrote {args.out}: wedge {math.degrees(w.wedge_angle):.2f} deg, thick side "
        f"{math.degrees(w.thick_side):.1f} deg from forward (counter-clockwise from above), "
        f"{model.diameter * 1e3:g} mm across, {model.min_thickness * 1e3:.3g} to {model.max_thickness * 1e3:.3g} mm "
        f"thick, plate {model.plate.text}, mount {model.mount.text}"
    )
    return 0
