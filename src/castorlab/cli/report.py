"""``castorlab report``: the main job, one self-contained HTML report with figures, CSVs and a summary.

With no arguments it reports on the built-in reference castor and the
proof-of-concept chair. ``--data`` adds measured points and the analysis of
castor-rig and wheelchair datasets (a dataset folder, or a folder of them,
e.g. ``examples/data``).
"""

from __future__ import annotations

from ._options import load_vehicle

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab report`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.add_argument("--castor", default="reference-treadmill", metavar="PRESET|FILE.toml",
                        help="castor preset or design file (default reference-treadmill)")
    parser.add_argument("--vehicle", default="proof-of-concept-3-wheel", metavar="PRESET|FILE.toml",
                        help="vehicle preset or file (default proof-of-concept-3-wheel)")
    parser.add_argument("--handle", default="side-bar", metavar="NAME", help="side push handle (default side-bar)")
    parser.add_argument("--data", metavar="DIR", help="dataset folder, or a folder of dataset folders")
    parser.add_argument("--out", default="castorlab-report", metavar="DIR",
                        help="output folder (default ./castorlab-report)")


def run(args) -> int:
    """Run ``castorlab report``.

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
    import os
    import sys
    import time

    from castorlab.castor.design import PRESETS, Castor
    from castorlab.report.document import report_data, write_report

    started = time.perf_counter()

    def say(message):
        sys.stderr.write(f"[{time.perf_counter() - started:5.1f} s] {message}\n")
        sys.stderr.flush()

    castor = Castor.preset(args.castor) if args.castor in PRESETS or not (
        args.castor.endswith(".toml") or os.path.exists(args.castor)) else Castor.from_toml(args.castor)
    vehicle = load_vehicle(args)
    data = report_data(castor, vehicle, args.data, handle=args.handle, say=say)
    path = write_report(data, args.out, say=say)
    say(f"wrote {path} ({len(data.rows)} summary rows)")
    print(path)
    return 0
