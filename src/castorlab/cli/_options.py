"""Options shared by several commands: the castor design and output format."""

from __future__ import annotations

import argparse

__all__ = ["DESIGN_OPTIONS", "UNIT_HINT", "CANT_SIGN", "flag", "castor_index", "add_design_arguments", "build_castor",
           "add_format_argument", "figure_bytes", "add_vehicle_arguments", "add_chair_arguments", "load_vehicle",
           "apply_chair", "build_chair"]

#: API name -> unit kind, in the spec's order (kept here so --help needs no NumPy)
DESIGN_OPTIONS = {
    "cant": ("angle", "tilt of the swivel axis in the frontal plane: positive tilts its top to the right, negative "
                      "to the left"),
    "rake": ("angle", "tilt of the swivel axis in the sagittal plane, top forward"),
    "bank": ("angle", "tilt of the spin axis away from perpendicular to the swivel axis"),
    "wheel_radius": ("length", "wheel radius"),
    "stem_length": ("length", "distance along the swivel axis from the mount point to the fork arm"),
    "trail": ("length", "distance between swivel axis and wheel spin axis"),
    "lateral_trail": ("length", "offset of the wheel center along the spin axis"),
}
#: which way the cant tilts, for --help and descriptions (spec section 2: y is to the left)
CANT_SIGN = ("a positive cant tilts the top of the swivel axis to the right (toward -y; y is to the left), a "
             "negative cant to the left")
#: unit kind -> how to write a value of it, for --help
UNIT_HINT = {"angle": "rad or e.g. 5.7deg", "length": "m or e.g. 95mm", "force": "N or e.g. 1.2kN",
             "dimensionless": "e.g. 0.025 or 2.5%%"}


def flag(name: str) -> str:
    """The option for an API name, ``'wheel_radius'`` -> ``'--wheel-radius'``.

    Parameters
    ----------
    name : str
        The API name.

    Returns
    -------
    str
        The command-line flag.
    """
    return "--" + name.replace("_", "-")


def add_design_arguments(parser: argparse.ArgumentParser, sweep: bool) -> None:
    """Add ``--preset``, ``--design`` and one option per design variable.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    sweep : bool
        Whether the options take ranges ``start:stop:step`` (a sweep) or one value.
    """
    group = parser.add_argument_group("castor design (defaults: the preset or design file, else reference-treadmill)")
    group.add_argument("--preset", metavar="NAME", help="start from a named preset (see 'castorlab presets')")
    group.add_argument("--design", metavar="FILE.toml", help="start from a design file with a [castor] table")
    what = "value or start:stop:step" if sweep else "value"
    for name, (kind, text) in DESIGN_OPTIONS.items():
        group.add_argument(flag(name), dest=name, metavar="X", help=f"{text} ({what}; {UNIT_HINT[kind]})")


def build_castor(args, sweep: bool, units=None):
    """The Castor the options describe; ranges become 1-D arrays when ``sweep``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`add_design_arguments`.
    sweep : bool
        Whether ranges and lists are allowed.
    units : castorlab.cli._units.Units, optional
        Reads the values, remembers the units typed and warns about implausible bare numbers.

    Returns
    -------
    castorlab.castor.design.Castor
        The preset or design file, with the options' values (SI) replacing its fields.
    """
    from castorlab.castor.design import Castor
    from castorlab.errors import ParameterError
    from ._units import CASTOR_SIZE, TILT, Units

    units = units if units is not None else Units("castor")
    if args.preset and args.design:
        raise ParameterError("--preset and --design: give one of them, not both")
    if args.design:
        castor = Castor.from_toml(args.design)
    else:
        castor = Castor.preset(args.preset or "reference-treadmill")
    changes = {}
    for name, (kind, _text) in DESIGN_OPTIONS.items():
        text = getattr(args, name)
        if text is None:
            continue
        changes[name] = units.read(text, kind, flag(name), sweep=sweep,
                                   plausible=TILT if kind == "angle" else CASTOR_SIZE)
    return castor.replace(**changes) if changes else castor


def add_format_argument(parser, default="table", out: bool = True) -> None:
    """Add ``--format`` (table, csv, json), ``--units`` (typed, si) and ``--out`` (``-o``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    default : str, optional
        The default format (``'table'``).
    out : bool, optional
        Also add ``--out`` (default True; a command with its own output options passes False).
    """
    parser.add_argument("--format", choices=("table", "csv", "json"), default=default,
                        help=f"output format (default: {default})")
    from ._units import add_units_argument

    add_units_argument(parser)
    if out:
        parser.add_argument("--out", "-o", metavar="FILE", help="write to FILE instead of standard output (written "
                                                                "whole, never through a symbolic link)")


def figure_bytes(figure, path, option: str, dpi: int) -> bytes:
    """``figure`` rendered as the format of ``path``'s suffix (.png or .svg), for an atomic write.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure to render.
    path : path-like
        The file it is for; its suffix picks the format (another suffix is a
        :class:`~castorlab.errors.ParameterError`).
    option : str
        The option that named ``path``, for the message.
    dpi : int
        Resolution of a PNG, dots per inch.

    Returns
    -------
    bytes
        The rendered picture.
    """
    import io

    from castorlab.errors import ParameterError

    suffix = str(path).lower().rsplit(".", 1)[-1] if "." in str(path) else ""
    if suffix not in ("png", "svg"):
        raise ParameterError(f"{option} = {str(path)!r}: the picture is written as .png or .svg")
    buffer = io.BytesIO()
    figure.savefig(buffer, format=suffix, dpi=dpi)
    return buffer.getvalue()


#: --help of --handle, the same rule for every command (castorlab.report.data.push_handle)
HANDLE_HELP = ("push handle of the vehicle (default: side-bar, else the vehicle's handle farthest from the "
               "center line, as castorlab report picks; 'castorlab presets show NAME' lists a preset's handles)")


def add_vehicle_arguments(parser) -> None:
    """Add ``--vehicle``, ``--handle`` and ``--castor`` (the castor's index).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    group = parser.add_argument_group("vehicle")
    group.add_argument("--vehicle", default="proof-of-concept-3-wheel", metavar="PRESET|FILE.toml",
                       help="vehicle preset or TOML file (default: proof-of-concept-3-wheel; "
                            "see 'castorlab presets --vehicles')")
    group.add_argument("--handle", metavar="NAME",
                       help=HANDLE_HELP)
    group.add_argument("--castor", default="all", metavar="N|all|I,J",
                       help="castor(s) to design or override: an index, a list I,J or 'all' (default: all, every "
                            "castor at one cant, as the report does)")
    add_chair_arguments(parser, castor="the chosen castor (--castor)")


#: chair option -> (dest, unit kind, help); lengths in the vehicle frame (x forward, y left, z up)
CHAIR_OPTIONS = {
    "--handle-x": ("handle_x", "handle's x: forward of the rear axle (m or e.g. 0mm)"),
    "--handle-y": ("handle_y", "handle's y: to the left of the center line; a caregiver at the right pushes at "
                               "negative y (write --handle-y=-0.4 or --handle-y=-400mm)"),
    "--handle-z": ("handle_z", "handle's height above the ground (m or e.g. 1000mm)"),
    "--handle-offset": ("handle_offset", "distance of the handle from the center line, on the side "
                                         "--push-side names (default: the handle's own)"),
}


def add_chair_arguments(parser, castor: str = "every castor") -> None:
    """Add the options of the chair a designer has: handle position, push side, castor position, wheel radius.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    castor : str, optional
        Which castor the castor options change, for --help.
    """
    group = parser.add_argument_group(
        "your chair (changes the vehicle without editing TOML; x forward of the rear axle, y to the left, z up)")
    for option, (dest, text) in CHAIR_OPTIONS.items():
        group.add_argument(option, dest=dest, metavar="X", help=text)
    group.add_argument("--push-side", dest="push_side", choices=("left", "right"),
                       help="side of the chair the caregiver pushes from (puts the handle at that side)")
    group.add_argument("--castor-x", dest="castor_x", metavar="X",
                       help=f"mount point of {castor}: forward of the rear axle (m or e.g. 420mm)")
    group.add_argument("--castor-y", dest="castor_y", metavar="X",
                       help=f"mount point of {castor}: to the left of the center line (m; write --castor-y=-0.2)")
    group.add_argument("--wheel-radius", dest="wheel_radius", metavar="X",
                       help=f"wheel radius of {castor} (m or e.g. 95mm)")


def castor_index(args, vehicle):
    """The castors --castor picks: an int, a tuple of ints or 'all', checked against ``vehicle``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (``args.castor``).
    vehicle : Vehicle
        The vehicle whose castors are counted.

    Returns
    -------
    int or tuple of int or str
        What :func:`castorlab.vehicle.cant_design.zero_moment_cant` takes as ``castor_index``.
    """
    from castorlab.errors import ParameterError
    from castorlab.vehicle.cant_design import castor_indices

    text = str(args.castor).strip()
    try:
        value = text if text == "all" else tuple(int(part) for part in text.split(","))
    except ValueError:
        raise ParameterError(f"--castor {text}: use an index, a list I,J or 'all'") from None
    if isinstance(value, tuple) and len(value) == 1:
        value = value[0]
    try:
        castor_indices(vehicle, value)
    except ParameterError:
        raise ParameterError(f"--castor {text}: this vehicle has castors 0 to {len(vehicle.castors) - 1}; "
                             "use an index, a list I,J or 'all'") from None
    return value


def load_vehicle(args):
    """The vehicle named by --vehicle: a preset name, or a TOML file.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options with ``vehicle``.

    Returns
    -------
    castorlab.vehicle.model.Vehicle
        The vehicle.
    """
    import os

    import numpy as np

    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import VEHICLE_PRESETS, Vehicle

    name = args.vehicle
    if name in VEHICLE_PRESETS:
        return Vehicle.preset(name)
    if not (name.endswith(".toml") or os.path.exists(name)):
        return Vehicle.preset(name)  # raises naming the presets
    vehicle = Vehicle.from_toml(name)
    for index, mount in enumerate(vehicle.castors):
        for field, value in mount.castor.as_dict().items():
            if np.ndim(value):
                raise ParameterError(f"--vehicle {name}: castor {index} ({mount.name or 'unnamed'}) has {np.size(value)} "
                                     f"values of {field}; the command takes one value per field (sweep designs with "
                                     "castorlab forces or the Python API)")
    return vehicle


def apply_chair(args, vehicle, indices, units=None):
    """``vehicle`` with the chair options applied: the handle ``args.handle``, and the castors ``indices``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`add_chair_arguments` (and ``handle``, the handle's name).
    vehicle : castorlab.vehicle.model.Vehicle
        The vehicle the options change.
    indices : tuple of int
        The castors ``--castor-x``, ``--castor-y`` and ``--wheel-radius`` change.
    units : castorlab.cli._units.Units, optional
        Reads the values (and warns about implausible bare numbers).

    Returns
    -------
    castorlab.vehicle.model.Vehicle
        The changed vehicle; a handle named ``args.handle`` that the vehicle lacks is added when
        ``--handle-x`` and ``--handle-y`` (or ``--push-side`` and ``--handle-offset``) place it.
    """
    from dataclasses import replace

    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import Handle

    from ._units import CASTOR_SIZE, Units

    units = units if units is not None else Units("chair")

    def read(option, kind="length", **options):
        text = getattr(args, CHAIR_OPTIONS[option][0] if option in CHAIR_OPTIONS else
                       option.lstrip("-").replace("-", "_"), None)
        return None if text is None else units.read(text, kind, option, **options)

    x, y, z, offset = (read(o) for o in ("--handle-x", "--handle-y", "--handle-z", "--handle-offset"))
    side = getattr(args, "push_side", None)
    if y is not None and (side is not None or offset is not None):
        raise ParameterError("--handle-y places the handle at one y; give it, or --push-side with --handle-offset, "
                             "not both")
    if offset is not None and offset < 0:
        raise ParameterError(f"--handle-offset {args.handle_offset}: a distance from the center line, >= 0 "
                             "(the side is --push-side)")
    if any(v is not None for v in (x, y, z, offset, side)):
        name = args.handle
        known = {h.name: h for h in vehicle.handles}
        if name in known:
            handle = known[name]
        elif x is not None and (y is not None or (side is not None and offset is not None)):
            handle = Handle(name, x, 0.0)
        else:
            vehicle.handle(name)   # raises naming the handles
        if side is not None or offset is not None:
            distance = abs(float(handle.y)) if offset is None else offset
            if side is None:
                side = "left" if float(handle.y) > 0 else "right"
            y = distance if side == "left" else -distance
        changes = {k: v for k, v in (("x", x), ("y", y), ("z", z)) if v is not None}
        handle = replace(handle, **changes)
        handles = tuple(handle if h.name == name else h for h in vehicle.handles)
        vehicle = vehicle.replace(handles=handles if name in known else (*vehicle.handles, handle))
    castor_x, castor_y = read("--castor-x"), read("--castor-y")
    radius = read("--wheel-radius", plausible=CASTOR_SIZE)
    if castor_y is not None and len(indices) != 1:
        raise ParameterError(f"--castor-y places one castor; this command changes castors "
                             f"{', '.join(str(i) for i in indices)}: pick one with --castor N")
    if castor_x is not None or castor_y is not None or radius is not None:
        mounts = list(vehicle.castors)
        for i in indices:
            mount = mounts[i]
            changes = {k: v for k, v in (("x", castor_x), ("y", castor_y)) if v is not None}
            if radius is not None:
                changes["castor"] = mount.castor.replace(wheel_radius=radius)
            mounts[i] = replace(mount, **changes)
        vehicle = vehicle.replace(castors=tuple(mounts))
    return vehicle


def build_chair(args, units=None):
    """The vehicle, its handle and the chosen castors, as the vehicle options describe them.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`add_vehicle_arguments`.
    units : castorlab.cli._units.Units, optional
        Reads the values (and warns about implausible bare numbers).

    Returns
    -------
    vehicle : castorlab.vehicle.model.Vehicle
        The vehicle with the chair options applied.
    handle : castorlab.vehicle.model.Handle
        The handle ``--handle`` names, where the options put it.
    chosen : int or tuple of int or str
        What ``--castor`` picks (see :func:`castor_index`).
    """
    from castorlab.vehicle.cant_design import castor_indices

    from castorlab.report.data import push_handle

    vehicle = load_vehicle(args)
    chosen = castor_index(args, vehicle)
    if args.handle is None:   # before the chair options, which move the handle picked
        args.handle = push_handle(vehicle)
    vehicle = apply_chair(args, vehicle, castor_indices(vehicle, chosen), units)
    return vehicle, vehicle.handle(args.handle), chosen
