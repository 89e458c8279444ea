"""``castorlab design --startup``: rake and bank (and optionally trail) for starting from rest.

The cant still zeroes the free moment in straight pushing; rake and bank move the castor's rest
(neutral, lowest-D) orientation toward trailing so that a chair pushed from rest swings less, within
limits on the height change of D, the free moment in turns and on slopes and the bearing loads
(:func:`castorlab.vehicle.startup_design.startup_design`). ``--profile`` reads a start-up profile
(``[[maneuver]]``, ``[[startup]]`` and ``[limits]`` tables); the output lists each maneuver's free
moment and each start-up's metric, designed against cant only, and says the trade-off in words.
"""

from __future__ import annotations

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the start-up options to the subparser of ``castorlab design``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``design`` subparser.
    """
    group = parser.add_argument_group("start-up design (--startup)")
    group.add_argument(
        "--startup",
        action="store_true",
        help="design rake and bank for starting from rest (the cant keeps straight pushing balanced); "
        "--profile then reads a start-up profile with [[maneuver]], [[startup]] and [limits]",
    )
    group.add_argument(
        "--variables",
        default=None,
        metavar="rake,bank[,trail]",
        help="with --startup: what to design besides the cant (default rake,bank)",
    )
    group.add_argument(
        "--max-height-change",
        metavar="LENGTH",
        help="with --startup: limit on how far D rises and falls over a turn (e.g. 15mm; "
        "'none': no limit; default: the profile's, 15 mm)",
    )


def _profile(args):
    from dataclasses import replace

    from castorlab.units import parse_quantity
    from castorlab.vehicle.startup_profile import DEFAULT_STARTUP_PROFILE, read_startup_profile

    profile = DEFAULT_STARTUP_PROFILE if args.profile in (None, "default") else read_startup_profile(args.profile)
    if args.max_height_change is not None:
        text = args.max_height_change.strip()
        value = None if text == "none" else parse_quantity(text, "length", "--max-height-change")
        profile = replace(profile, limits=replace(profile.limits, max_height_change=value))
    return profile


def run(args) -> int:
    """Run ``castorlab design --startup``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``castorlab design``.

    Returns
    -------
    int
        Exit status, 0 on success (a user's error raises :class:`~castorlab.errors.CastorlabError`).
    """
    import math

    from castorlab.errors import ParameterError
    from castorlab.study.answer import design_sentence
    from castorlab.vehicle.startup import METRICS
    from castorlab.vehicle.startup_design import startup_design

    from ._options import cant_bounds, chair_meta, start_chair_command
    from ._output import write_rows
    from ._progress import Activity

    for flag, given in (("--rake", args.rake), ("--any-castor", args.any_castor), ("--chart", args.chart)):
        if given:
            raise ParameterError(
                f"{flag} does not go with --startup (the start-up design always designs rake; "
                "give --variables to choose what it designs)"
            )
    units, chair = start_chair_command(args, "design")
    vehicle, handle = chair.vehicle, chair.handle
    if len(chair.castor_index) != 1:
        raise ParameterError(
            f"--castor {args.castor}: the start-up design designs one castor; give its index "
            f"(--castor 0 to {len(vehicle.castors) - 1})"
        )
    index = chair.castor_index[0]
    items = [v.strip() for v in (args.variables or "rake,bank").split(",")]
    if not all(items):
        raise ParameterError(f"--variables {args.variables!r}: an empty item; give e.g. rake,bank or rake,bank,trail")
    variables = tuple(items)
    profile = _profile(args)
    # about 12 simulated start-ups; measured 3-4 s on an idle core (benchmarks/bench_startup.py)
    with Activity("castorlab design --startup: simulating start-ups", expected=4.0) as activity:
        design = startup_design(
            vehicle,
            profile,
            handle=handle,
            castor_index=index,
            variables=variables,
            cant_bounds=cant_bounds(args.bounds, units),
        )
    elapsed = activity.elapsed
    base = design.cant_only
    rows: dict[str, list] = {"case": [], "weight": [], "quantity": [], "unit": [], "designed": [], "cant_only": []}

    def add(case, weight, quantity, unit, designed, cant_only):
        # rounding noise below the model's precision shows as 0, as in design and simulate
        finite = [_noiseless(v) if math.isfinite(v) else math.nan for v in (designed, cant_only)]
        for key, value in zip(rows, (case, weight, quantity, unit, *finite)):
            rows[key].append(value)

    for label, maneuver, moment, moment0 in zip(
        design.maneuvers, profile.maneuvers, design.free_moment, base["free_moment"]
    ):
        add(label, float(maneuver.weight), "free_moment", "N m", float(moment), float(moment0))
    for startup, metrics, metrics0 in zip(design.startups, design.metrics, base["metrics"]):
        add(
            startup.label,
            startup.weight,
            startup.metric,
            METRICS[startup.metric][0],
            float(getattr(metrics, startup.metric)),
            float(getattr(metrics0, startup.metric)),
        )
    meta = {
        **chair_meta(args, chair),
        "castor": str(index),
        "cant": f"{design.cant:.6g} rad (cant only: {base['cant']:.6g} rad)",
        "rake": f"{design.rake:.6g} rad",
        "bank": f"{design.bank:.6g} rad",
        "trail": f"{design.trail:.6g} m",
        "straight_free_moment": f"{_noiseless(design.straight_free_moment):.3g} N m",
        "neutral_swivel": f"{design.neutral_swivel:.4g} rad ({math.degrees(design.neutral_swivel):.1f} deg; "
        f"cant only: {math.degrees(base['neutral_swivel']):.1f} deg)",
        "height_change": f"{design.height_change:.4g} m (cant only: {base['height_change']:.4g} m)",
        "objective": f"{design.objective:.4g} (cant only: {base['objective']:.4g})",
        "binding": ", ".join(design.binding) or "none",
        "design_time": f"{elapsed:.2f} s, {design.simulations} simulated start-ups",
    }
    lead = [design_sentence(chair, design.cant, design.rake), design.explanation]
    write_rows(args.out, args.format, rows, {"weight": "1", "designed": "SI", "cant_only": "SI"}, meta, lead=lead)
    return 0


def _noiseless(value: float) -> float:
    """``value`` with rounding noise below the model's precision (:data:`~castorlab.cli._units.NOISE`) as 0."""
    from ._units import NOISE

    return 0.0 if abs(value) < NOISE else float(value)
