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
    parser.add_argument("action", nargs="?", choices=("list", "show"), default="list",
                        help="list the presets (default) or show one")
    parser.add_argument("name", nargs="?", help="preset to show (with 'show')")
    parser.add_argument("--vehicles", action="store_true", help="vehicle presets instead of castor presets")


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
    from castorlab.castor.design import Castor, presets
    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import Vehicle, vehicle_presets

    listing = vehicle_presets() if args.vehicles else presets()
    kind = "vehicle" if args.vehicles else "castor"
    if args.action == "list":
        width = max(len(name) for name in listing)
        for name, source in listing.items():
            print(f"{name:<{width}}  {source}")
        return 0
    if not args.name:
        raise ParameterError(f"presets show: name a {kind} preset, e.g. 'castorlab presets show {next(iter(listing))}'"
                             + (" --vehicles" if args.vehicles else ""))
    text = (Vehicle if args.vehicles else Castor).preset(args.name).to_toml()
    print(f"# {kind} preset {args.name!r}: {listing[args.name]}")
    print(text, end="")
    return 0
