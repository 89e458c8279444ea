"""``castorlab forces``: loads for one state or a sweep over any inputs.

Every option may be a range ``start:stop:step`` (stop included) or a comma
list; the sweep is the outer product of all of them, computed in chunks of
65536 states so that memory stays bounded, with a progress bar on standard
error when it takes more than a second.
"""

from __future__ import annotations

from ._options import DESIGN_OPTIONS, UNIT_HINT, add_design_arguments, add_format_argument, build_castor

__all__ = ["add_arguments", "run", "compute_chunk"]

#: what an undefined state's error advises (instead of the Python API's ``on_undefined='nan'``)
UNDEFINED_ADVICE = "--on-undefined nan writes nan there, with an undefined column, and goes on"

CHUNK = 65536
STATE_OPTIONS = {
    "swivel": ("angle", "swivel angle of the fork", "0"),
    "normal_force": ("force", "normal force of the ground on the wheel", "60"),
    "rolling_resistance": ("dimensionless", "rolling-resistance coefficient", "0.025"),
}
UNITS = {"angle": "rad", "length": "m", "force": "N", "dimensionless": "1"}
#: output column -> unit kind
OUTPUTS = {
    "lateral_force": "force",
    "normalized_lateral_force": "dimensionless",
    "longitudinal_force": "force",
    "rolling_resistance_moment": "moment",
    "camber": "angle",
    "swivel_bending_moment": "moment",
    "wheel_bearing_axial_load": "force",
    "wheel_bearing_radial_load": "force",
    "force_on_vehicle_x": "force",
    "force_on_vehicle_y": "force",
    "force_on_vehicle_z": "force",
    "moment_on_vehicle_x": "moment",
    "moment_on_vehicle_y": "moment",
    "moment_on_vehicle_z": "moment",
}
TABLE_OUTPUTS = [
    "lateral_force",
    "normalized_lateral_force",
    "longitudinal_force",
    "camber",
    "swivel_bending_moment",
    "wheel_bearing_axial_load",
    "wheel_bearing_radial_load",
]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab forces`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.epilog = (
        "Example: castorlab forces --preset reference-treadmill --swivel=-180:180:45deg "
        "--format csv. Write negative values as --swivel=-90deg."
    )
    add_design_arguments(parser, sweep=True)
    group = parser.add_argument_group("state")
    for name, (kind, text, default) in STATE_OPTIONS.items():
        group.add_argument(
            "--" + name.replace("_", "-"),
            dest=name,
            metavar="X",
            default=default,
            help=f"{text} (value or start:stop:step; {UNIT_HINT[kind]}; default {default})",
        )
    add_format_argument(parser)
    parser.add_argument(
        "--columns",
        metavar="A,B,...",
        help="columns to write (default: all for csv/json, the varying inputs and main loads for table)",
    )
    parser.add_argument(
        "--on-undefined",
        choices=("raise", "nan"),
        default="raise",
        help="undefined equilibrium: stop with an error (default) or write nan and an 'undefined' column",
    )


def _inputs(args, units):
    import numpy as np

    castor = build_castor(args, sweep=True, units=units)
    values = {}
    for name, (kind, _text) in DESIGN_OPTIONS.items():
        value = np.asarray(getattr(castor, name), dtype=float)
        if value.ndim > 1:
            from castorlab.errors import ParameterError

            raise ParameterError(f"{name}: the design file holds a {value.ndim}-D array; the CLI sweeps 1-D lists")
        values[name] = (np.atleast_1d(value), kind)
    for name, (kind, _text, default) in STATE_OPTIONS.items():
        value = units.read(getattr(args, name), kind, "--" + name.replace("_", "-"), sweep=True, default=default)
        values[name] = (np.atleast_1d(np.asarray(value, dtype=float)), kind)
    return castor, values


def _columns(args, values) -> list[str]:
    from castorlab.errors import ParameterError

    available = list(values) + list(OUTPUTS) + (["undefined"] if args.on_undefined == "nan" else [])
    if args.columns is not None:
        chosen = [c.strip() for c in args.columns.split(",") if c.strip()]
        if not chosen:
            raise ParameterError(f"--columns {args.columns!r}: no column names; available: {', '.join(available)}")
        repeated = [c for i, c in enumerate(chosen) if c in chosen[:i]]
        if repeated:
            raise ParameterError(f"--columns: column {repeated[0]!r} is named twice")
        unknown = [c for c in chosen if c not in available]
        if unknown:
            raise ParameterError(f"--columns: unknown column {unknown[0]!r}; available: {', '.join(available)}")
        return chosen
    if args.format != "table":
        return available
    varying = [name for name, (array, _unit) in values.items() if array.size > 1] or ["swivel", "normal_force"]
    return varying + TABLE_OUTPUTS + (["undefined"] if args.on_undefined == "nan" else [])


#: rough bytes per written cell, by format (for the size estimate)
_CELL_BYTES = {"csv": 13, "table": 14, "json": 20}


def _check_sweep(sizes, values, columns, fmt) -> int:
    """The number of states; refuse a sweep above MAX_SWEEP_STATES, warn before writing more than a few GB."""
    import math
    import sys

    from castorlab.constants import MAX_SWEEP_STATES, WARN_OUTPUT_BYTES
    from castorlab.errors import ParameterError

    total = math.prod(sizes)
    per_row = sum(_CELL_BYTES[fmt] + (len(c) + 4 if fmt == "json" else 0) for c in columns)
    size = total * per_row
    if total > MAX_SWEEP_STATES:
        shown = " x ".join(f"{n:,} {name}" for (name, _v), n in zip(values.items(), sizes) if n > 1)
        raise ParameterError(
            f"the sweep has {total:.3g} states ({shown}), about {size / 1e9:.3g} GB of {fmt}; at "
            f"most {MAX_SWEEP_STATES:,} states are swept in one run (use larger steps or split it)"
        )
    if size > WARN_OUTPUT_BYTES:
        sys.stderr.write(
            f"castorlab forces: warning: this sweep writes about {size / 1e9:.3g} GB ({total:,} rows of "
            f"{len(columns)} columns); --columns writes fewer\n"
        )
    return total


def compute_chunk(values: dict, index, on_undefined: str) -> dict:
    """Loads for some states of the sweep's grid.

    Parameters
    ----------
    values : dict of str to (ndarray, str)
        Input name -> (its 1-D values in SI units, unit), design variables first, then
        ``swivel``, ``normal_force`` and ``rolling_resistance``.
    index : tuple of ndarray of int
        One index array per input (as :func:`numpy.unravel_index` gives them).
    on_undefined : {'raise', 'nan'}
        As for :func:`castorlab.castor.loads.loads`.

    Returns
    -------
    dict of str to ndarray
        The inputs and every column of the loads (SI units), plus ``normalized_lateral_force``
        (dimensionless, NaN where F_n = 0).
    """
    import numpy as np

    from castorlab.castor.design import Castor

    state = {name: array[i] for (name, (array, _unit)), i in zip(values.items(), index)}
    castor = Castor(**{name: state[name] for name in DESIGN_OPTIONS})
    loads = castor.loads(state["swivel"], state["normal_force"], state["rolling_resistance"], on_undefined=on_undefined)
    out = dict(state)
    out.update(loads.columns())
    with np.errstate(invalid="ignore", divide="ignore"):
        fn = loads.normal_force
        out["normalized_lateral_force"] = np.where(fn > 0, loads.lateral_force / np.where(fn > 0, fn, 1), np.nan)
    return out


def run(args) -> int:
    """Run ``castorlab forces``.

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
    import numpy as np

    from ._files import check_file_target
    from ._output import Writer, open_output
    from ._progress import Progress

    if args.out is not None:
        check_file_target(args.out, "--out")
    from ._units import Units

    units = Units("forces", si=args.units == "si")
    castor, values = _inputs(args, units)
    columns = _columns(args, values)
    sizes = [array.size for array, _unit in values.values()]
    total = _check_sweep(sizes, values, columns, args.format)
    kinds = {name: kind for name, (_array, kind) in values.items()} | OUTPUTS | {"undefined": ""}
    meta = {"castor": castor.name or "custom"}
    fixed = {name: units.quantity(array[0], kind, name) for name, (array, kind) in values.items() if array.size == 1}
    if args.format == "json":
        meta.update(fixed)
    else:
        meta["fixed"] = ", ".join(f"{k}={v}" for k, v in fixed.items())
    keys = 0  # the leading columns that are swept inputs repeat in each block of a wrapped table
    while keys < len(columns) and columns[keys] in values and values[columns[keys]][0].size > 1:
        keys += 1
    progress = Progress(total, "castorlab forces")
    first = compute_chunk(values, np.unravel_index(np.arange(min(CHUNK, total)), sizes), args.on_undefined)
    with open_output(args.out, "--out") as stream:
        writer = None
        for start in range(0, total, CHUNK):
            stop = min(start + CHUNK, total)
            data = (
                first
                if start == 0
                else compute_chunk(values, np.unravel_index(np.arange(start, stop), sizes), args.on_undefined)
            )
            data, shown = units.show({c: np.asarray(data[c]).reshape(-1) for c in columns}, kinds)
            if writer is None:
                writer = Writer(stream, args.format, columns, shown, meta, keys=keys)
                writer.begin()
            writer.write(data)
            progress.update(stop - start)
        assert writer is not None, "the first chunk makes the writer"
        writer.end()
    progress.close()
    return 0
