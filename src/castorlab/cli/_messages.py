"""Error messages in the words of the command line.

The numeric core names its parameters as the Python API does (``n = 0 is not allowed``,
``handle y = 1e+09 m is beyond the limit``, ``pass on_undefined='nan'``). A command-line user typed
options (``--samples 0``, ``--handle-offset 1e9``), so :func:`rephrase` turns a core message about a
value the user typed into one about the option, with the text as typed and what is allowed; a
message about a value the user did not type (a default, a design file's) is left as it is, since
its API name is then also the key of the file.
"""

from __future__ import annotations

import re

__all__ = ["ALIASES", "typed_options", "rephrase", "undefined_advice"]

#: the core's name of a value -> the options it may come from, besides ``--`` + the name
#: (``wheel_radius`` -> ``--wheel-radius``, ``handle y`` -> ``--handle-y``)
ALIASES = {
    "handle y": ("--handle-y", "--handle-offset"),
    "n": ("--samples",),
    "samples": ("--samples",),
    "speed": ("--speed", "--speeds"),
    "cant": ("--cant", "--cants"),
    "bounds": ("--bounds",),
}

#: ``name = value is not allowed; what is allowed`` or ``name = value is beyond the limit of ...``; the value
#: holds no second ``other = ...`` (``--plate = '4x M8...': counterbore_depth = -0.001 is not allowed`` is
#: about the counterbore depth, not the plate, and is left as the core says it)
_VALUE = re.compile(
    r"^(?P<name>[A-Za-z_][\w. ]*?|--[\w-]+) = (?P<value>(?:(?! = ).)+?)"
    r"(?P<entries> \(at \d+ of \d+ entries\))? "
    r"(?P<verb>is not allowed|is beyond the limit of|is below the lower bound of)(?P<rest>.*)$",
    re.S,
)
#: ``tire.relaxation_length must be > 0 m ...``
_MUST = re.compile(r"^(?:[a-z]+\.)?(?P<name>[a-z_]+) (?P<rest>must .*)$", re.S)


def typed_options(parser, args) -> dict:
    """The options of the command the user gave a value other than the default, with the text typed.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``castorlab`` parser (:func:`castorlab.cli.build_parser`).
    args : argparse.Namespace
        What it parsed.

    Returns
    -------
    dict of str to str
        Long option (``'--samples'``) -> the text given (``'0'``).
    """
    import argparse

    typed = {}
    for action in parser._actions:
        if not isinstance(action, argparse._SubParsersAction):
            continue
        command = getattr(args, "command", None)
        sub = action.choices.get(command) if command is not None else None
        for option in sub._actions if sub is not None else ():
            strings = [s for s in option.option_strings if s.startswith("--")]
            if not strings or option.nargs == 0 or not isinstance(getattr(args, option.dest, None), str):
                continue
            value = getattr(args, option.dest)
            if value != option.default:
                typed[strings[0]] = value
    return typed


def _shown(option: str, text: str) -> str:
    """``--handle-offset 1e9``, or ``--swivel=-1`` for a value with a leading minus (as it must be typed)."""
    return f"{option}={text}" if text.startswith("-") else f"{option} {text}"


def _option_for(name: str, typed: dict):
    name = name.strip()
    if name.startswith("--"):
        return name if name in typed else None
    candidates = ("--" + re.sub(r"[ _]+", "-", name),) + ALIASES.get(name, ())
    return next((option for option in candidates if option in typed), None)


def rephrase(message: str, typed: dict) -> str:
    """``message`` about a value the user typed, in the words of the command line.

    Parameters
    ----------
    message : str
        The core's message (one line).
    typed : dict of str to str
        Option -> the text the user gave it (:func:`typed_options`).

    Returns
    -------
    str
        ``'--samples 0 is not allowed; use an integer from 1 to 1,000,000'`` for the core's
        ``'n = 0 is not allowed; use an integer from 1 to 1,000,000'`` when ``--samples 0`` was
        typed; ``message`` unchanged when it is about no typed option.
    """
    match = _VALUE.match(message)
    if match is not None:
        option = _option_for(match["name"], typed)
        if option is None:
            return message
        name, rest = match["name"].strip(), match["rest"]
        # "wheel_radius must be ..." / "it must be ..." -> "must be ..."
        rest = re.sub(rf"^; (?:{re.escape(name)}|it) must ", "; must ", rest)
        rest = rest.replace("(castorlab.constants, docs/limits.md)", "(see docs/limits.md)")
        head = _shown(option, typed[option])
        entries = match["entries"] or ""
        if entries and not re.search(r"\(at 1 of 1 entries\)", entries):
            return f"{head}: {match['value']}{entries} {match['verb']}{rest}"
        if match["verb"] != "is not allowed" and match["value"] != typed[option]:
            head += f" ({match['value']})"
        return f"{head} {match['verb']}{rest}"
    match = _MUST.match(message)
    if match is not None:
        option = _option_for(match["name"], typed)
        if option is not None:
            return f"{_shown(option, typed[option])}: {match['rest']}"
    return message


#: the Python API's advice on undefined states, which a command-line user cannot follow
_API_ADVICE = re.compile(r";?\s*pass on_undefined='nan'(?: for [^;]*?)?(?=;|$)")


def undefined_advice(message: str, advice: str | None) -> str:
    """``message`` with the API's ``pass on_undefined='nan'`` advice replaced by ``advice`` (or dropped).

    Parameters
    ----------
    message : str
        The message of an :class:`~castorlab.errors.UndefinedStateError`.
    advice : str or None
        What the command offers instead (``forces``: ``--on-undefined nan``), or None.

    Returns
    -------
    str
        The message a command-line user can act on.
    """
    replacement = f"; {advice}" if advice else ""
    out, count = _API_ADVICE.subn(replacement, message, count=1)
    return out if count or not advice else f"{message}{replacement}"
