"""Sphinx directives that write the CLI and API references from the code itself.

``castorlab-modules PACKAGE`` documents every public module of a subpackage (walked with pkgutil,
so a module added later appears without editing a page); ``castorlab-cli`` writes the CLI
reference from the argparse parser.

The CLI reference:

``castorlab.cli.build_parser()`` is the one source of truth: each command becomes a section with
its description, its usage line and every option with its help text and default, so the page
cannot drift from ``castorlab COMMAND --help``.

Usage in a MyST page::

    ```{castorlab-cli}
    ```
"""

from __future__ import annotations

import argparse

from docutils import nodes
from docutils.parsers.rst import Directive


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps no public list of subparsers
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _help_text(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    formatter = parser._get_formatter()
    text = formatter._expand_help(action) if action.help else ""
    if (
        action.default not in (None, argparse.SUPPRESS, False, True)
        and "default" not in text.lower()
        and action.option_strings
    ):
        text = f"{text} (default: {action.default})".strip()
    return " ".join(text.split())


def _invocation(action: argparse.Action) -> str:
    if not action.option_strings:
        return action.metavar or action.dest
    metavar = ""
    if action.nargs != 0:
        metavar = action.metavar or action.dest.upper()
        if isinstance(metavar, tuple):
            metavar = " ".join(metavar)
        if action.choices and not action.metavar:
            metavar = "{" + ",".join(map(str, action.choices)) + "}"
        metavar = f" {metavar}"
    return ", ".join(f"{option}{metavar}" for option in action.option_strings)


def _options(parser: argparse.ArgumentParser) -> nodes.definition_list:
    listing = nodes.definition_list()
    for action in parser._actions:
        if action.help == argparse.SUPPRESS or isinstance(action, argparse._SubParsersAction):
            continue
        item = nodes.definition_list_item()
        item += nodes.term("", "", nodes.literal(text=_invocation(action)))
        item += nodes.definition("", nodes.paragraph(text=_help_text(parser, action) or "(no help text)"))
        listing += item
    return listing


def _section(document, title: str, name: str) -> nodes.section:
    section = nodes.section(ids=[nodes.make_id(name)], names=[nodes.fully_normalize_name(name)])
    section += nodes.title(text=title)
    document.note_implicit_target(section)
    return section


class CastorlabCli(Directive):
    """Render ``castorlab --help`` and every ``castorlab COMMAND --help`` as sections."""

    has_content = False

    def run(self):
        from castorlab.cli import build_parser

        document = self.state.document
        parser = build_parser()
        out = []
        top = _section(document, "castorlab", "cli-castorlab")
        top += nodes.paragraph(text=parser.description)
        top += nodes.literal_block(text=parser.format_usage().strip(), language="text")
        top += _options(parser)
        out.append(top)
        for name, command in _subcommands(parser).items():
            section = _section(document, f"castorlab {name}", f"cli-{name}")
            if command.description:
                section += nodes.paragraph(text=command.description)
            section += nodes.literal_block(text=command.format_usage().strip(), language="text")
            section += _options(command)
            if command.epilog:
                section += nodes.paragraph(text=" ".join(command.epilog.split()))
            out.append(section)
        return out


def public_modules(package: str, recursive: bool = True) -> list[str]:
    """Public modules under ``package`` (no ``_private`` part in their names), in sorted order.

    ``recursive=False``: only the package's own plain modules, not its subpackages.
    """
    import importlib
    import pkgutil

    root = importlib.import_module(package)
    walk = (
        pkgutil.walk_packages(root.__path__, f"{package}.")
        if recursive
        else (m for m in pkgutil.iter_modules(root.__path__, f"{package}.") if not m.ispkg)
    )
    return sorted(m.name for m in walk if not any(part.startswith("_") for part in m.name.split(".")))


class CastorlabModules(Directive):
    """``automodule`` for each public module of a package, one section each."""

    required_arguments = 1
    option_spec = {"flat": lambda value: True}  # noqa: RUF012 - docutils reads it from the class

    def run(self):
        from docutils.statemachine import StringList
        from sphinx.util.nodes import nested_parse_with_titles

        package = self.arguments[0]
        names = public_modules(package, recursive="flat" not in self.options)
        lines = []
        for name in names:
            title = f"``{name}``"
            lines += [title, "-" * len(title), "", f".. automodule:: {name}", ""]
        container = nodes.section()
        container.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source=f"castorlab-modules {package}"), container)
        return container.children


def setup(app):
    app.add_directive("castorlab-cli", CastorlabCli)
    app.add_directive("castorlab-modules", CastorlabModules)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
