"""The ``castorlab`` command line.

Only argparse is imported at start-up so that ``castorlab --help`` answers at
once; each command imports the numeric core (and Matplotlib) when it runs.
Every error a user can cause prints one line and exits with status 2.

One module per command, each with its ``add_arguments`` and ``run``:
:mod:`~castorlab.cli.forces` (loads for a state or a sweep), :mod:`~castorlab.cli.draw` (a castor's
picture), :mod:`~castorlab.cli.presets` (castor and vehicle presets), :mod:`~castorlab.cli.design`
(the cant that lets the vehicle be pushed from a handle, with :mod:`~castorlab.cli.population` for
``--population`` and :mod:`~castorlab.cli.startup` for ``--startup``), :mod:`~castorlab.cli.simulate`
(pushing over time), :mod:`~castorlab.cli.stability` (straight running's eigenvalues),
:mod:`~castorlab.cli.shimmy` (up to what speed a castor runs without shimmy),
:mod:`~castorlab.cli.wedge` (the wedge adapter as a solid), :mod:`~castorlab.cli.export` (MJCF and
URDF), :mod:`~castorlab.cli.report` (the report), :mod:`~castorlab.cli.analyze` (a dataset) and
:mod:`~castorlab.cli.app` (the browser app). The private modules are what they share: options and
units, the output writers, progress, messages, and the safe files and folders every output goes
through (``_files``, ``_folder``).
"""

from __future__ import annotations

import argparse
import re
import sys

__all__ = ["main", "build_parser"]

#: command -> (module with ``add_arguments(parser)`` and ``run(args)``, one-line summary)
COMMANDS = {
    "forces": ("castorlab.cli.forces", "loads on the castor and the vehicle, for one state or a sweep"),
    "presets": ("castorlab.cli.presets", "list the built-in castor presets or show one as TOML"),
    "draw": ("castorlab.cli.draw", "3D picture of a castor design at a swivel angle (PNG/SVG)"),
    "design": ("castorlab.cli.design", "cant (and rake) that lets a vehicle be pushed from a handle"),
    "simulate": ("castorlab.cli.simulate", "push a vehicle over time: path, heading, caregiver effort"),
    "stability": ("castorlab.cli.stability", "eigenvalues of straight running against speed and cant"),
    "shimmy": ("castorlab.cli.shimmy", "up to what speed a castor runs without shimmy, and the damping it needs"),
    "wedge": ("castorlab.cli.wedge", "the wedge adapter that sets cant and rake, as STEP, STL or 3MF"),
    "export": ("castorlab.cli.export", "the vehicle as a MuJoCo model (MJCF) or a ROS/Gazebo robot (URDF)"),
    "analyze": ("castorlab.cli.analyze", "analyze a castor-rig or wheelchair dataset (manifest + CSV/Parquet)"),
    "report": ("castorlab.cli.report", "the main job: one HTML report with figures, CSVs and a summary"),
    "app": ("castorlab.cli.app", "the designer in the browser: sliders, plots, chair answer, downloads (local)"),
}


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2; options are never abbreviated."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):
        if "--output" in message:
            message += " (the output option is spelled --out, or -o)"
        if "expected one argument" in message:
            option = message.split("argument ", 1)[-1].split(":", 1)[0].split("/")[0].strip()
            message += f" (a negative value goes after an equals sign: {option}=-90deg)"
        message = " ".join(message.split())
        sys.stderr.write(f"{self.prog}: error: {message} (see {self.prog} --help)\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``castorlab`` command with one subparser per entry of :data:`COMMANDS`.

    Returns
    -------
    argparse.ArgumentParser
        Errors print one line and exit with status 2.
    """
    import importlib

    parser = _Parser(
        prog="castorlab",
        description=(
            "Compute, design and check castor wheels with slanted swivel axes. SI units and radians; "
            "values may carry units (5.7deg, 95mm, 60N) and sweeps are start:stop:step "
            "(e.g. --swivel=-180:180:45deg)."
        ),
    )
    from castorlab import __version__

    parser.add_argument("--version", action="version", version=f"castorlab {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (module, summary) in COMMANDS.items():
        command = sub.add_parser(name, help=summary, description=summary[0].upper() + summary[1:] + ".")
        importlib.import_module(module).add_arguments(command)
        command.set_defaults(_module=module)
    return parser


#: a value that starts with a minus sign and a digit: a negative number, list or range (``-90deg``)
_NEGATIVE = re.compile(r"^-\.?\d")


def _join_negative_values(parser, argv: list[str]) -> list[str]:
    """``--swivel -90deg`` -> ``--swivel=-90deg``: argparse reads ``-90deg`` as an unknown option otherwise.

    Only an option of the command that takes a value is joined with a following token that reads as
    a negative number (a minus sign, then a digit).
    """
    if not argv:
        return argv
    command = next((token for token in argv if not token.startswith("-")), None)
    sub = None
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            sub = action.choices.get(command) if command is not None else None
    if sub is None:
        return argv
    options = {string: action for action in sub._actions for string in action.option_strings}
    out, i = [], 0
    while i < len(argv):
        token = argv[i]
        action = options.get(token)
        if (
            action is not None
            and action.nargs is None
            and i + 1 < len(argv)
            and _NEGATIVE.match(argv[i + 1])
            and token.startswith("--")
        ):
            out.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


def _one_line(text) -> str:
    return " ".join(str(text).split())


def _cli_words(parser, args, error) -> str:
    """The one line of a core error in the words of the command line: options, not API names."""
    import importlib

    from castorlab.errors import UndefinedStateError

    from ._messages import rephrase, typed_options, undefined_advice

    message = rephrase(_one_line(error), typed_options(parser, args))
    if isinstance(error, UndefinedStateError):
        advice = getattr(importlib.import_module(args._module), "UNDEFINED_ADVICE", None)
        message = undefined_advice(message, advice)
    return message


def _quiet_stdout() -> None:
    """After a broken pipe: point standard output at /dev/null so that the final flush stays quiet."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # not a real file (e.g. captured in tests)
        pass


#: options that explain an empty value themselves (an empty path, no column names)
_OWN_EMPTY_MESSAGE = frozenset({"out", "trajectory", "chart", "columns"})


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 2 for a user's error (one line on standard error) or no
        command, 130 on Ctrl-C and 143 on SIGTERM (both after removing temporary files),
        141 when standard output is a closed pipe (``castorlab design | head``, quietly).
    """
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(parser, sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    # (the output paths and --columns say more about their own empty values)
    empty = sorted(
        name
        for name, value in vars(args).items()
        if isinstance(value, str) and not value.strip() and name not in _OWN_EMPTY_MESSAGE
    )
    if empty:  # an option given as "" would otherwise take its default without a word
        sys.stderr.write(
            f"castorlab {args.command}: error: --{empty[0].replace('_', '-')} is empty; give a value "
            "or leave the option out\n"
        )
        return 2
    import importlib
    import signal
    import threading

    from ._files import Terminated, check_outputs
    from ._units import flush_warnings, take_warnings

    # while an error is being reported (out of memory, say), a further Ctrl-C or SIGTERM only sets the
    # exit status: it must not interrupt the one line with a traceback
    late: list[int | None] = []

    def signalled(signum, frame):
        if late:
            late.append(signum)
            return
        raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

    previous = {}
    if threading.current_thread() is threading.main_thread():
        previous = {s: signal.signal(s, signalled) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        check_outputs(args)  # every output a command names, before it imports or computes anything
        status = importlib.import_module(args._module).run(args) or 0
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        flush_warnings()
        return status
    except BaseException as error:  # report it once; signals from here on are only counted
        late.append(None)
        status = _report(parser, args, error)
        signals = [s for s in late if s is not None]
        return status if not signals else 143 if signal.SIGTERM in signals else 130
    finally:
        late.append(None)
        take_warnings()
        for number, handler in previous.items():
            signal.signal(number, handler)


def _report(parser, args, error) -> int:
    """Say ``error`` in one line on standard error and give the exit status (re-raise what is not the user's)."""
    from castorlab.errors import CastorlabError

    from ._files import Terminated
    from ._units import take_warnings

    try:
        raise error
    except CastorlabError as problem:
        hints = take_warnings()  # an implausible bare number is likely the cause: one line says both
        hint = "".join(f"; warning: {h}" for h in hints)
        sys.stderr.write(f"castorlab {args.command}: error: {_cli_words(parser, args, problem)}{hint}\n")
        return 2
    except ValueError as problem:  # numpy.linalg.LinAlgError: a singular balance the core did not catch
        if type(problem).__name__ != "LinAlgError":
            raise
        hint = "".join(f"; warning: {h}" for h in take_warnings())
        sys.stderr.write(
            f"castorlab {args.command}: error: the balance of the vehicle cannot be solved for these "
            f"values ({_one_line(problem).lower()}): a value is far outside any chair or castor{hint}\n"
        )
        return 2
    except BrokenPipeError:
        _quiet_stdout()
        return 141
    except MemoryError:
        sys.stderr.write(f"castorlab {args.command}: error: out of memory; ask for a smaller sweep or run\n")
        return 2
    except OSError as problem:
        sys.stderr.write(
            f"castorlab {args.command}: error: {_one_line(problem.strerror or problem)}: "
            f"{getattr(problem, 'filename', '') or ''}\n"
        )
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"castorlab {args.command}: interrupted\n")
        return 130
    except Terminated:
        sys.stderr.write(f"castorlab {args.command}: terminated\n")
        return 143


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
