"""``castorlab design``: the cant (and rake) that lets the vehicle be pushed from a handle.

Straight motion by default; ``--profile`` designs for a use profile (a TOML
file of maneuvers, or ``default`` for a built-in everyday profile) by
minimizing the weighted RMS free moment. ``--chart`` adds the design chart.

The command is a pipeline, one function a step, so that a new way of designing
(a new option) adds a step or a branch of :func:`_design` without touching the rest:

1. :func:`add_arguments`: the options, in groups (vehicle and chair, what to design for, output);
2. :func:`_check`: refuse option combinations before any work;
3. :func:`~castorlab.cli._options.build_chair`: the vehicle with the chair options applied;
4. :func:`_design`: the design (:class:`_Design`: castors, cants, rakes, maneuvers, notes);
5. :func:`_answer`: the answer in words (the first lines of the table);
6. :func:`_rows`: the steady states of the designed and the vertical-axis chair, one row a maneuver;
7. write the rows (units as typed), then the chart (:func:`_write_chart`).

``--startup`` designs rake and bank for starting from rest (:mod:`castorlab.cli.startup`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ._options import CANT_SIGN, add_format_argument, add_vehicle_arguments

__all__ = ["add_arguments", "run"]

#: the default of --bounds, rad
_DEFAULT_BOUNDS = "-0.5:0.5"


def add_arguments(parser) -> None:
    """Add the options of ``castorlab design`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.description = (parser.description or "") + (
        f" It opens with the answer in words; {CANT_SIGN}.")
    add_vehicle_arguments(parser)
    group = parser.add_argument_group("what to design for")
    group.add_argument("--profile", metavar="FILE.toml|default",
                       help="design for a use profile of maneuvers (default: straight motion only; with "
                            "--population the built-in everyday profile, 'default')")
    group.add_argument("--rake", action="store_true", help="design cant and rake together (with --profile)")
    group.add_argument("--any-castor", action="store_true",
                       help="with --profile: try every castor and keep the best")
    group.add_argument("--bounds", default=_DEFAULT_BOUNDS, metavar="LOW:HIGH",
                       help="bounds of the designed angles (rad or e.g. -20:20deg, which also shows the angles "
                            "in degrees; default -0.5:0.5); negative cants tilt the top of the axis to the left")
    add_format_argument(parser)
    parser.add_argument("--chart", metavar="FILE.png|svg",
                        help="also write the design chart (cant against push-bar offset) and its CSV")
    from . import population
    population.add_arguments(parser)
    from . import startup

    startup.add_arguments(parser)


@dataclass
class _Design:
    """What was designed: the castors, their cants and rakes, and the maneuvers it was designed for."""

    indices: tuple
    cants: object          # ndarray (n_castors,), rad
    rakes: object          # ndarray (n_castors,), rad
    labels: tuple
    profile: tuple
    designed_rake: bool = False
    meta: dict = field(default_factory=dict)     # extra header lines / JSON meta
    notes: list = field(default_factory=list)    # extra lines of the answer


def _bounds(text, units):
    import numpy as np

    from castorlab.errors import ParameterError
    from castorlab.units import parse_elements

    if text.count(":") != 1:
        raise ParameterError(f"--bounds: expected LOW:HIGH, got {text!r}")
    low, high = (float(v) for v in units.read(text, "angle", "--bounds", default=_DEFAULT_BOUNDS, plausible=1.6,
                                              column="cant",
                                              parse=lambda t, kind, name: parse_elements(t, ":", kind, name)))
    if not -np.pi / 2 < low < high < np.pi / 2:
        shown = f"--bounds={text}" if text.startswith("-") else f"--bounds {text}"
        raise ParameterError(f"{shown}: use LOW:HIGH with -pi/2 < LOW < HIGH < pi/2 rad (-90 to 90 deg, "
                             "e.g. -20:20deg)")
    return low, high


def _check(args) -> None:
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
    _check_modes(args)


def _check_modes(args) -> None:
    """Refuse an option of --population or --startup given without it (it would be ignored)."""
    from castorlab.errors import ParameterError

    if args.population and args.startup:
        raise ParameterError("--population and --startup are two designs: give one of them")
    for mode, flags in (("--population FILE", ("statistic", "quantile", "threshold", "samples", "seed")),
                        ("--startup", ("variables", "max_height_change"))):
        if not getattr(args, mode[2:].split()[0]):
            for flag in flags:
                if getattr(args, flag) is not None:
                    raise ParameterError(f"--{flag.replace('_', '-')} goes with {mode}; without it the option "
                                         "would be ignored")


def _design(args, vehicle, handle, chosen, bounds, units) -> _Design:
    import numpy as np

    from castorlab.errors import CastorlabError
    from castorlab.vehicle.cant_design import design_for_profile, zero_moment_cant
    from castorlab.vehicle.steady import DEFAULT_PROFILE, STRAIGHT, read_profile

    if args.profile:
        profile = DEFAULT_PROFILE if args.profile == "default" else read_profile(args.profile)
        variables = ("cant", "rake") if args.rake else ("cant",)
        result = design_for_profile(vehicle, profile, handle=handle, variables=variables,
                                    castor_index=None if args.any_castor else chosen, bounds=bounds,
                                    rake_bounds=bounds)
        design = _Design(result.castor_index, np.asarray(result.cant, dtype=float),
                         np.asarray(result.rake, dtype=float), tuple(result.maneuvers), tuple(profile),
                         designed_rake=bool(args.rake))
        design.meta["profile"] = args.profile
        design.meta["rms_free_moment"] = units.quantity(result.rms_free_moment, "moment")
        if not result.success:   # the optimizer's words only when they matter
            design.meta["optimizer"] = f"did not converge: {result.message}"
            units.warn(f"the optimizer did not converge ({result.message}); the design is its last iterate")
        return design
    result = zero_moment_cant(vehicle, STRAIGHT, handle=handle, castor_index=chosen, bounds=bounds)
    if not result.found:
        raise CastorlabError(f"no cant within --bounds {args.bounds} makes the free moment zero; widen the bounds")
    indices = tuple(result.castor_index)
    return _Design(indices, np.full(len(indices), float(result.cant)),
                   np.array([float(np.asarray(vehicle.castors[i].castor.rake)) for i in indices]),
                   (STRAIGHT.label,), (STRAIGHT,))


def _chairs(vehicle, design):
    """The designed chair and the same chair with vertical swivel axes on the designed castors."""
    designed, vertical = vehicle, vehicle
    for index, cant, rake in zip(design.indices, design.cants, design.rakes):
        designed = designed.with_castor(index, cant=float(cant), rake=float(rake))
        vertical = vertical.with_castor(index, cant=0.0, rake=0.0)
    return designed, vertical


def _rows(vehicle, handle, design):
    """One row a maneuver (SI) and the unit kind of each column."""
    from castorlab.vehicle.steady import steady_state

    designed, vertical = _chairs(vehicle, design)
    indices = design.indices
    rows = {"maneuver": [], "weight": [], "push_force": [], "free_moment": [], "free_moment_vertical_axis": [],
            **{f"cant_{i}": [] for i in indices}, **({f"rake_{i}": [] for i in indices} if design.designed_rake
                                                       else {}),
            **{f"swivel_{i}": [] for i in indices}, **{f"normal_force_{i}": [] for i in indices}}
    for label, maneuver in zip(design.labels, design.profile):
        state = steady_state(designed, maneuver, handle=handle)
        straight_up = steady_state(vertical, maneuver, handle=handle)
        rows["maneuver"].append(label)
        rows["weight"].append(float(maneuver.weight))
        rows["push_force"].append(float(state.push_force))
        rows["free_moment"].append(float(state.free_moment))
        rows["free_moment_vertical_axis"].append(float(straight_up.free_moment))
        for k, i in enumerate(indices):
            rows[f"cant_{i}"].append(float(design.cants[k]))
            if design.designed_rake:
                rows[f"rake_{i}"].append(float(design.rakes[k]))
            rows[f"swivel_{i}"].append(float(state.swivel[..., i]))
            rows[f"normal_force_{i}"].append(float(state.normal_force[..., 2 + i]))
    kinds = {"maneuver": "", "weight": "dimensionless", "push_force": "force", "free_moment": "moment",
             "free_moment_vertical_axis": "moment", **{f"cant_{i}": "angle" for i in indices},
             **{f"rake_{i}": "angle" for i in indices}, **{f"swivel_{i}": "angle" for i in indices},
             **{f"normal_force_{i}": "force" for i in indices}}
    return rows, kinds


def _figure(value, unit="") -> str:
    """A figure to 3 significant digits, rounding noise shown as 0."""
    from ._units import NOISE

    from castorlab.report.words import number_text

    value = 0.0 if abs(value) < NOISE else float(value)
    return f"{number_text(value, 3)}{' ' + unit if unit else ''}"


def _answer(vehicle, handle, design, rows) -> list[str]:
    """The answer in words: which way and how far to tilt, then what it does for the caregiver."""
    import numpy as np

    from castorlab.report.words import tilt_sentence

    sentences = []
    same = np.ptp(design.cants) == 0 and np.ptp(design.rakes) == 0
    groups = [(design.indices, 0)] if same else [((i,), k) for k, i in enumerate(design.indices)]
    for indices, k in groups:
        sentence = tilt_sentence(float(design.cants[k]), float(design.rakes[k]) if design.designed_rake else 0.0,
                                 handle_y=float(np.asarray(handle.y)), handle_name=handle.name)
        if len(vehicle.castors) > 1:
            which = " and ".join(f"{i} ({vehicle.castors[i].name})" if vehicle.castors[i].name else str(i)
                                 for i in indices)
            sentence = f"Castor{'s' if len(indices) > 1 else ''} {which}: {sentence[0].lower()}{sentence[1:]}"
        sentences.append(sentence)
    if design.profile and len(design.profile) == 1:
        push, twist = rows["push_force"][0], rows["free_moment_vertical_axis"][0]
        where = handle.name.replace("-", " ")
        sentences.append(f"With it the caregiver at the {where} pushes {_figure(push, 'N')} ({design.labels[0]}) and "
                         f"holds a twist of {_figure(abs(rows['free_moment'][0]), 'N m')}; with a vertical swivel "
                         f"axis the twist is {_figure(abs(twist), 'N m')}.")
    else:
        weights = np.asarray(rows["weight"], dtype=float)
        rms = [float(np.sqrt(np.sum(weights * np.square(rows[key])) / np.sum(weights)))
               for key in ("free_moment", "free_moment_vertical_axis")]
        sentences.append(f"Over the use profile ({len(design.profile)} maneuvers, weighted) the RMS twist of the "
                         f"push is {_figure(rms[0], 'N m')}, against {_figure(rms[1], 'N m')} with a vertical "
                         "swivel axis; the rows show each maneuver.")
    return sentences + list(design.notes)


def _meta(args, vehicle, handle, design, units) -> dict:
    import numpy as np

    from castorlab.report.words import number_text

    from ._output import Quantity

    def angle(values, column):
        values = np.asarray(values, dtype=float)
        shown = units.quantity(values[0] if np.ptp(values) == 0 else values, "angle", column)
        if isinstance(shown.value, float):
            other = np.degrees(values[0]) if shown.unit == "rad" else float(values[0])
            other_unit = "deg" if shown.unit == "rad" else "rad"
            text = (f"{shown.value:.6g} {shown.unit} ({number_text(other, 3)} {other_unit})" if shown.value
                    else f"0 {shown.unit}")
            return Quantity(shown.value, shown.unit, text)
        return shown

    meta = {"vehicle": vehicle.name or args.vehicle, "handle": handle.name,
            "handle_position": units.quantity([float(np.asarray(handle.x)), float(np.asarray(handle.y)),
                                               float(np.asarray(handle.z))], "length"),
            "castor": list(design.indices) if len(design.indices) > 1 else design.indices[0],
            "cant": angle(design.cants, f"cant_{design.indices[0]}")}
    if design.designed_rake or args.profile:
        meta["rake"] = angle(design.rakes, f"rake_{design.indices[0]}")
    meta.update(design.meta)
    return meta


def run(args) -> int:
    """Run ``castorlab design``.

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
    _check_modes(args)
    if args.startup:
        from .startup import run as run_startup

        return run_startup(args)
    from castorlab.vehicle.cant_design import castor_indices, design_chart

    from ._options import build_chair
    from ._output import write_rows
    from ._units import Units

    _check(args)
    units = Units("design", si=args.units == "si")
    vehicle, handle, chosen = build_chair(args, units)
    bounds = _bounds(args.bounds, units)
    if args.population:
        from . import population
        return population.run(args, vehicle, handle, chosen, bounds)
    design = _design(args, vehicle, handle, chosen, bounds, units)
    rows, kinds = _rows(vehicle, handle, design)
    lead = _answer(vehicle, handle, design, rows)
    meta = _meta(args, vehicle, handle, design, units)
    data, shown = units.show(rows, kinds)
    write_rows(args.out, args.format, data, shown, meta, lead=lead)
    if args.chart is not None:
        _write_chart(args, vehicle, handle, castor_indices(vehicle, chosen), bounds, design_chart)
    return 0


def _write_chart(args, vehicle, handle, indices, bounds, design_chart) -> None:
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
    chart = design_chart(vehicle, np.linspace(0.05, 0.6, 50), np.linspace(0.05, 0.5, 10), handle=handle,
                         castor_index=indices, bounds=bounds, on_undefined="nan")
    write_bytes(path, figure_bytes(plot_design_chart(chart), path, "--chart", 130), "--chart")
    with atomic_file(table, "--chart (its CSV)") as stream:
        stream.write("load_fraction," + ",".join(f"offset_{o:.4f}m" for o in chart.offset) + "\n")
        for fraction, row in zip(chart.load_fraction, chart.cant):
            stream.write(f"{float(fraction)!r}," + ",".join(repr(float(c)) for c in row) + "\n")
    sys.stderr.write(f"wrote {path} and {table}\n")
