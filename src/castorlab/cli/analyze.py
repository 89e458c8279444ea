"""``castorlab analyze DIR``: analyze a castor-rig or wheelchair dataset (a folder with manifest.toml).

Prints the per-trial table (or CSV/JSON) and the dataset-level results; with
``--out DIR`` also writes them as CSV files into a folder (written whole; a
folder holding other files needs ``--force``, and the dataset's own files are
never replaced).
"""

from __future__ import annotations

from ._options import add_format_argument

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Add the options of ``castorlab analyze`` to its subparser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.add_argument("directory", metavar="DIR", help="dataset folder (holds manifest.toml)")
    add_format_argument(parser, out=False)
    parser.add_argument("--out", "-o", metavar="DIR", help="also write trials.csv and results.csv into the folder DIR")
    parser.add_argument("--force", action="store_true",
                        help="write into --out even if it holds other files (they are kept)")


def _results(result) -> dict:
    from castorlab.trials.analysis import RigAnalysis

    if isinstance(result, RigAnalysis):
        out = {"castor_weight [N]": result.castor_weight,
               "model_rolling_resistance": result.model_rolling_resistance}
        for key, value in result.regression.items():
            out[f"regression_of_rolling_resistance_on_cant_{key}"] = value
        by = result.rolling_resistance_by_cant
        for i, cant in enumerate(by["cant"]):
            out[f"rolling_resistance_at_cant_{cant:g}"] = f"{by['mean'][i]:.4f} +- {by['std'][i]:.4f} " \
                                                          f"(weight-corrected {by['corrected_mean'][i]:.4f})"
        return out
    out = {"conditions": " vs ".join(result.conditions)}
    for name, test in (("pull_force", result.pull_force_test), ("castor_normal_force", result.castor_normal_force_test)):
        out[f"{name}_means [N]"] = f"{test['mean_0']:.4g} vs {test['mean_1']:.4g}"
        out[f"{name}_t"], out[f"{name}_p"] = test["t"], test["p"]
    return out


def run(args) -> int:
    """Run ``castorlab analyze``.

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
    import sys
    from pathlib import Path

    import numpy as np

    from castorlab.trials.io import read_dataset
    from castorlab.trials.analysis import analyze

    from ._files import OutputFolder
    from ._output import Writer, write_rows

    dataset = read_dataset(args.directory)
    folder = None
    if args.out is not None:
        protect = [dataset.directory / "manifest.toml", *(t.path for t in dataset.trials)]
        folder = OutputFolder(args.out, "--out", force=args.force, protect=protect)
    result = analyze(dataset)
    table = result.trials
    units = {"cant": "rad", "swivel": "rad", "nominal_normal_force": "N", "normal_force": "N",
             "normal_force_std": "N", "lateral_force": "N", "lateral_force_std": "N", "dropped": "s",
             "pull_force": "N", "pull_force_std": "N", "castor_normal_force": "N", "castor_normal_force_std": "N"}
    data = {k: np.asarray(v, dtype=object if np.asarray(v).dtype.kind in "UO" else float) for k, v in table.items()}
    results = _results(result)
    meta = {"dataset": f"{dataset.name} ({dataset.kind}, {len(dataset.trials)} trials)", **{
        k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in results.items()}}
    for i, note in enumerate(dataset.notes):
        meta[f"note {i + 1}"] = note
    write_rows(None, args.format, data, units, meta)
    if folder is not None:
        with folder as out:
            with (out / "trials.csv").open("w", newline="") as stream:
                writer = Writer(stream, "csv", list(data), units)
                writer.begin()
                writer.write(data)
            with (out / "results.csv").open("w", newline="") as stream:
                stream.write("quantity,value\n")
                for key, value in results.items():
                    stream.write(f'"{key}","{value}"\n')
        final = Path(args.out)
        sys.stderr.write(f"wrote {final / 'trials.csv'} and {final / 'results.csv'}\n")
    for note in dataset.notes:
        sys.stderr.write(f"note: {note}\n")
    return 0
