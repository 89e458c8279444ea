"""Streaming writers for table, CSV and JSON output of named columns."""

from __future__ import annotations

import json
import math
import sys
from contextlib import contextmanager

__all__ = ["open_output", "Writer", "write_rows"]


@contextmanager
def open_output(path, option: str = "--out"):
    """Standard output, or a file written atomically (nothing is left behind on error).

    Parameters
    ----------
    path : str or None
        The file; None: standard output (an empty name is refused, see
        :func:`~castorlab.cli._files.check_file_target`).
    option : str, optional
        The option that named ``path`` (default ``'--out'``), for messages.

    Yields
    ------
    io.TextIOBase
        The stream to write to; a file replaces ``path`` only when the block ends without error.
    """
    if path is None:
        yield sys.stdout
        return
    from ._files import atomic_file

    with atomic_file(path, option) as stream:
        yield stream


def _cell(value, digits: int | None) -> str:
    """Format one cell; ``digits=None`` gives the shortest text that reads back exactly."""
    if isinstance(value, (bool,)) or type(value).__name__ == "bool_":
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"' if digits is None and ("," in value or '"' in value) else value
    value = float(value)
    if math.isnan(value):
        return "nan"
    return repr(value) if digits is None else f"{value:.{digits}g}"


class Writer:
    """Write rows of named columns as ``table``, ``csv`` or ``json``, chunk by chunk.

    Parameters
    ----------
    stream : io.TextIOBase
        Where to write.
    fmt : {'table', 'csv', 'json'}
        The format.
    columns : list of str
        The columns, in order.
    units : dict of str to str
        Column -> unit shown in the header (``'1'`` or missing: none).
    meta : dict, optional
        Header lines of the table, or the ``meta`` object of the JSON document.

    Attributes
    ----------
    rows_written : int
        Number of rows written so far.
    widths : list of int
        Width of each table column.
    """

    def __init__(self, stream, fmt: str, columns: list[str], units: dict[str, str], meta: dict | None = None):
        self.stream, self.fmt, self.columns, self.units = stream, fmt, columns, units
        self.meta = meta or {}
        self.rows_written = 0
        self.widths = [max(12, len(self._header(c))) for c in columns]

    def fit(self, data: dict) -> None:
        """Widen text columns of the table to their longest entry in ``data``.

        Parameters
        ----------
        data : dict of str to array_like
            Column -> values, in the columns' units (text columns are widened).
        """
        for i, column in enumerate(self.columns):
            values = data.get(column)
            if values is not None and len(values) and isinstance(values[0], str):
                self.widths[i] = max(self.widths[i], max(len(v) for v in values))

    def _header(self, column: str) -> str:
        unit = self.units.get(column, "")
        return f"{column} [{unit}]" if unit and unit != "1" else column

    def begin(self, first: dict | None = None) -> None:
        """Write the header; ``first`` (the first chunk) lets the table size its text columns.

        Parameters
        ----------
        first : dict of str to array_like, optional
            The first chunk of rows, column -> values in the columns' units.
        """
        if first is not None:
            self.fit(first)
        if self.fmt == "table":
            for key, value in self.meta.items():
                self.stream.write(f"# {key}: {value}\n")
            self.stream.write("  ".join(self._header(c).rjust(w) for c, w in zip(self.columns, self.widths)) + "\n")
        elif self.fmt == "csv":
            self.stream.write(",".join(self.columns) + "\n")
        else:
            head = {"meta": self.meta, "units": {c: self.units.get(c, "1") for c in self.columns}}
            self.stream.write(json.dumps(head, allow_nan=False, default=str)[:-1] + ', "states": [')

    def write(self, data: dict) -> None:
        """Write the rows of ``data``.

        Parameters
        ----------
        data : dict of str to ndarray
            Column name -> 1-D array, all of one length, in the columns' units.
        """
        arrays = [data[c].tolist() for c in self.columns]
        lines = []
        for row in zip(*arrays):
            if self.fmt == "table":
                lines.append("  ".join(_cell(v, 6).rjust(w) if not isinstance(v, str) else v.ljust(w)
                                       for v, w in zip(row, self.widths)))
            elif self.fmt == "csv":
                lines.append(",".join(_cell(v, None) for v in row))
            else:
                record = {c: (None if isinstance(v, float) and math.isnan(v) else v)
                          for c, v in zip(self.columns, row)}
                try:
                    text = json.dumps(record, allow_nan=False)
                except ValueError:
                    from castorlab.errors import ParameterError

                    column = next(c for c, v in record.items() if isinstance(v, float) and math.isinf(v))
                    raise ParameterError(f"column {column!r} holds an infinite value, which JSON cannot hold "
                                         "(use --format csv)") from None
                lines.append(("" if self.rows_written == 0 and not lines else ", ") + text)
        self.rows_written += len(lines)
        self.stream.write(("\n".join(lines) + "\n") if self.fmt != "json" else "".join(lines))

    def end(self) -> None:
        """Close the JSON document (nothing to do for table and CSV)."""
        if self.fmt == "json":
            self.stream.write("]}\n")


def write_rows(path, fmt: str, rows: dict, units: dict, meta: dict | None = None, option: str = "--out") -> None:
    """Write a small table of rows to ``path`` or standard output.

    Parameters
    ----------
    path : str or None
        The file (written atomically); None: standard output.
    fmt : {'table', 'csv', 'json'}
        The format.
    rows : dict of str to list or ndarray
        Column -> numbers (in ``units``) or strings, all of one length.
    units : dict of str to str
        Column -> unit for the header.
    meta : dict, optional
        Header lines (table) or the JSON ``meta`` object.
    option : str, optional
        The option that named ``path`` (default ``'--out'``), for messages.
    """
    import numpy as np

    data = {k: np.array(v, dtype=object if v and isinstance(v[0], str) else float) if isinstance(v, list)
            else np.asarray(v) for k, v in rows.items()}
    with open_output(path, option) as stream:
        writer = Writer(stream, fmt, list(data), units, meta)
        writer.begin(data)
        writer.write(data)
        writer.end()
