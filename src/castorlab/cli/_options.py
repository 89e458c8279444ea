"""Options shared by several commands: the castor design and output format."""

from __future__ import annotations

import argparse

__all__ = ["DESIGN_OPTIONS", "UNIT_HINT", "flag", "castor_index", "add_design_arguments", "build_castor", "add_format_argument",
           "figure_bytes", "add_vehicle_arguments", "load_vehicle"]

#: API name -> unit kind, in the spec's order (kept here so --help needs no NumPy)
DESIGN_OPTIONS = {
    "cant": ("angle", "tilt of the swivel axis in the frontal plane, top toward the right"),
    "rake": ("angle", "tilt of the swivel axis in the sagittal plane, top forward"),
    "bank": ("angle", "tilt of the spin axis away from perpendicular to the swivel axis"),
    "wheel_radius": ("length", "wheel radius"),
    "stem_length": ("length", "distance along the swivel axis from the mount point to the fork arm"),
    "trail": ("length", "distance between swivel axis and wheel spin axis"),
    "lateral_trail": ("length", "offset of the wheel center along the spin axis"),
}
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


def build_castor(args, sweep: bool):
    """The Castor the options describe; ranges become 1-D arrays when ``sweep``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of :func:`add_design_arguments`.
    sweep : bool
        Whether ranges and lists are allowed.

    Returns
    -------
    castorlab.castor.design.Castor
        The preset or design file, with the options' values (SI) replacing its fields.
    """
    from castorlab.castor.design import Castor
    from castorlab.errors import ParameterError
    from castorlab.units import parse_quantity, parse_values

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
        parse = parse_values if sweep else parse_quantity
        changes[name] = parse(text, kind, flag(name))
    return castor.replace(**changes) if changes else castor


def add_format_argument(parser, default="table", out: bool = True) -> None:
    """Add ``--format`` (table, csv, json) and ``--out`` (``-o``).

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
    group.add_argument("--handle", default="side-bar", metavar="NAME",
                       help="push handle of the vehicle (default: side-bar)")
    group.add_argument("--castor", default="0", metavar="N|all|I,J",
                       help="index of the castor to design or override (default 0); 'all' or a list I,J "
                            "designs several at one cant")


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
