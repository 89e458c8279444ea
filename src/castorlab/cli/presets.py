"""``castorlab presets``: list the castor presets, or show one as a TOML design file."""

from __future__ import annotations


def add_arguments(parser) -> None:
    parser.add_argument("action", nargs="?", choices=("list", "show"), default="list",
                        help="list the presets (default) or show one")
    parser.add_argument("name", nargs="?", help="preset to show (with 'show')")


def run(args) -> int:
    from castorlab.design import Castor, presets
    from castorlab.errors import ParameterError

    if args.action == "list":
        listing = presets()
        width = max(len(name) for name in listing)
        for name, source in listing.items():
            print(f"{name:<{width}}  {source}")
        return 0
    if not args.name:
        raise ParameterError("presets show: name a preset, e.g. 'castorlab presets show reference-treadmill'")
    print(f"# castor preset {args.name!r}: {presets().get(args.name, '')}".rstrip(": "))
    print(Castor.preset(args.name).to_toml(), end="")
    return 0
