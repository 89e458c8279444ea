"""``castorlab presets``: list the castor (or vehicle) presets, or show one as a TOML file."""

from __future__ import annotations

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab presets`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.add_argument(
        "action", nargs="?", choices=("list", "show"), default="list", help="list the presets (default) or show one"
    )
    parser.add_argument("name", nargs="?", help="preset to show (with 'show'): a castor or a vehicle preset")
    parser.add_argument("--vehicles", action="store_true", help="list only the vehicle presets")
    parser.add_argument("--castors", action="store_true", help="list only the castor presets")


def run(args) -> int:
    """Run ``castorlab presets``.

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
    import textwrap

    from castorlab.castor.design import Castor, presets
    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import Vehicle
    from castorlab.vehicle.presets import vehicle_presets

    from ._output import TABLE_WIDTH

    castors, vehicles = presets(), vehicle_presets()
    if args.action == "list":
        sections = [("castor", castors, "--design FILE or --preset NAME"), ("vehicle", vehicles, "--vehicle NAME")]
        if args.vehicles != args.castors:
            sections = sections[1:] if args.vehicles else sections[:1]
        width = max(len(name) for _kind, listing, _use in sections for name in listing)
        for number, (kind, listing, use) in enumerate(sections):
            if len(sections) > 1:
                print(("\n" if number else "") + f"# {kind} presets ({use}; 'castorlab presets show NAME' prints one)")
            for name, source in listing.items():
                print(
                    textwrap.fill(
                        f"{name:<{width}}  {source}",
                        TABLE_WIDTH,
                        subsequent_indent=" " * (width + 2),
                        break_on_hyphens=False,
                    )
                )
        return 0
    if not args.name:
        kind = "vehicle" if args.vehicles else "castor"
        example = next(iter(vehicles if args.vehicles else castors))
        raise ParameterError(f"presets show: name a {kind} preset, e.g. 'castorlab presets show {example}'")
    only = None if args.vehicles == args.castors else "vehicle" if args.vehicles else "castor"
    if args.name in castors and only != "vehicle":
        kind, listing, text = "castor", castors, Castor.preset(args.name).to_toml()
    elif args.name in vehicles and only != "castor":
        kind, listing, text = "vehicle", vehicles, Vehicle.preset(args.name).to_toml()
    elif only is not None:  # the name may be a preset of the other kind: say so, and list the kind asked for
        listing, other = (vehicles, castors) if only == "vehicle" else (castors, vehicles)
        flag, other_kind = ("--vehicles", "castor") if only == "vehicle" else ("--castors", "vehicle")
        known = (
            f"{args.name!r} is a {other_kind} preset, not a {only} one ({flag} asks for {only} presets)"
            if args.name in other
            else f"unknown {only} preset {args.name!r}"
        )
        raise ParameterError(f"{known}; {only} presets: {', '.join(listing)}")
    else:
        raise ParameterError(
            f"unknown castor or vehicle preset {args.name!r}; castor presets: {', '.join(castors)}; "
            f"vehicle presets: {', '.join(vehicles)}"
        )
    print(f"# {kind} preset {args.name!r}: {listing[args.name]}")
    print(text, end="")
    return 0
