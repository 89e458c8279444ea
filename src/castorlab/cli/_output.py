"""Streaming writers for table, CSV and JSON output of named columns."""

from __future__ import annotations

import json
import math
import sys
from contextlib import contextmanager
from dataclasses import dataclass

__all__ = ["open_output", "Writer", "write_rows", "Quantity", "TABLE_WIDTH"]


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


#: widest table line before the table wraps into blocks of columns
TABLE_WIDTH = 100


@dataclass(frozen=True)
class Quantity:
    """A number (or list of numbers) with its unit, for the header of a table or JSON ``meta``.

    Parameters
    ----------
    value : float or list of float
        The value, in ``unit``.
    unit : str
        Its unit symbol (``'1'`` or empty: none).
    text : str, optional
        How the table shows it (default: the value to 6 digits and the unit).
    """

    value: object
    unit: str
    text: str | None = None

    def __str__(self) -> str:
        if self.text is not None:
            return self.text
        values = self.value if isinstance(self.value, list) else [self.value]
        shown = ", ".join(_cell(v, 6) for v in values)
        return shown if self.unit in ("", "1") else f"{shown} {self.unit}"


def _cell(value, digits: int | None) -> str:
    """Format one cell; ``digits=None`` gives the shortest text that reads back exactly."""
    if isinstance(value, (bool,)) or type(value).__name__ == "bool_":
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"' if digits is None and ("," in value or '"' in value) else value
    value = float(value)
    if math.isnan(value):
        return "nan"
    if value == 0.0:
        return "0" if digits is not None else "0.0"
    return repr(value) if digits is None else f"{value:.{digits}g}"


def _json_number(value):
    """A number for strict JSON: NaN (undefined) is null, an infinity the string ``"inf"``/``"-inf"``."""
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, list):
        return [_json_number(v) for v in value]
    return value


def _json_meta(meta: dict) -> tuple[dict, dict]:
    """``meta`` for JSON: numbers stay numbers (NaN null, infinities strings), quantities become their
    value plus a unit."""
    values, units = {}, {}
    for key, value in meta.items():
        if isinstance(value, Quantity):
            values[key] = _json_number(value.value)
            if value.unit not in ("", "1"):
                units[key] = value.unit
        elif isinstance(value, (int, float, str, bool, list, type(None))):
            values[key] = _json_number(value)
        else:
            values[key] = str(value)
    return values, units


class Writer:
    """Write rows of named columns as ``table``, ``csv`` or ``json``, chunk by chunk.

    Every header names the unit (``lateral_force [N]``; none for dimensionless columns). A table
    wider than :data:`TABLE_WIDTH` is written in blocks of columns that each fit, the first
    ``keys`` columns repeated in every block (each chunk of a streamed table is one set of blocks).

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
        Header lines of the table, or the ``meta`` object of the JSON document (values may be
        :class:`Quantity`; numbers stay numbers in JSON).
    lead : list of str, optional
        Lines a table starts with, before its header lines (the answer in words); JSON has
        them as ``meta['answer']``; CSV leaves them out.
    keys : int, optional
        Leading columns repeated in each block of a wrapped table (default 1).

    Attributes
    ----------
    rows_written : int
        Number of rows written so far.
    widths : list of int
        Width of each table column.
    """

    def __init__(
        self,
        stream,
        fmt: str,
        columns: list[str],
        units: dict[str, str],
        meta: dict | None = None,
        lead: list[str] | None = None,
        keys: int = 1,
    ):
        self.stream, self.fmt, self.columns, self.units = stream, fmt, columns, units
        self.meta = dict(meta or {})
        self.lead = list(lead or [])
        if self.lead and fmt == "json":
            self.meta = {"answer": " ".join(self.lead), **self.meta}
        self.keys = max(0, min(int(keys), len(columns) - 1))
        self.rows_written = 0
        self.widths = [max(12, len(self._header(c))) for c in columns]
        self.blocks: list[list[int]] = [list(range(len(columns)))]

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

    def _plan_blocks(self) -> None:
        """Split the columns into blocks no wider than TABLE_WIDTH, the key columns in each."""
        keys = list(range(self.keys))
        key_width = sum(self.widths[i] + 2 for i in keys)
        blocks: list[list[int]] = []
        current: list[int] = []
        width = key_width
        for i in range(self.keys, len(self.columns)):
            if current and width + self.widths[i] > TABLE_WIDTH:
                blocks.append(keys + current)
                current, width = [], key_width
            current.append(i)
            width += self.widths[i] + 2
        if current or not blocks:
            blocks.append(keys + current)
        self.blocks = blocks

    def _table_header(self, block: list[int]) -> str:
        return "  ".join(self._header(self.columns[i]).rjust(self.widths[i]) for i in block).rstrip() + "\n"

    def begin(self, first: dict | None = None) -> None:
        """Write the header; ``first`` (the first chunk) lets the table size its text columns.

        Parameters
        ----------
        first : dict of str to array_like, optional
            The first chunk of rows, column -> values in the columns' units.
        """
        from ._units import flush_warnings

        flush_warnings()
        if first is not None:
            self.fit(first)
        if self.fmt == "table":
            import textwrap

            for line in self.lead:
                self.stream.write(textwrap.fill(line, TABLE_WIDTH, break_on_hyphens=False) + "\n")
            for key, value in self.meta.items():
                value = _cell(value, 6) if isinstance(value, float) else value
                self.stream.write(
                    textwrap.fill(f"# {key}: {value}", TABLE_WIDTH, subsequent_indent="#   ", break_on_hyphens=False)
                    + "\n"
                )
            self._plan_blocks()
            if len(self.blocks) == 1:
                self.stream.write(self._table_header(self.blocks[0]))
        elif self.fmt == "csv":
            self.stream.write(",".join(_cell(self._header(c), None) for c in self.columns) + "\n")
        else:
            meta, meta_units = _json_meta(self.meta)
            head = {
                "meta": meta,
                **({"meta_units": meta_units} if meta_units else {}),
                "units": {c: self.units.get(c, "1") for c in self.columns},
            }
            self.stream.write(json.dumps(head, allow_nan=False, default=str)[:-1] + ', "states": [')

    def begin_table(self, data: dict) -> None:
        """Write a whole small table: header lines, then the rows; one row too wide for
        :data:`TABLE_WIDTH` is written as a column of ``name [unit]  value`` lines instead of blocks.

        Parameters
        ----------
        data : dict of str to ndarray
            Column name -> 1-D array, all of one length, in the columns' units.
        """
        self.begin(data)
        if len(self.blocks) > 1 and all(len(data[c]) == 1 for c in self.columns):
            width = max(len(self._header(c)) for c in self.columns)
            for column in self.columns:
                value = data[column].tolist()[0]
                self.stream.write(
                    f"{self._header(column).rjust(width)}  {value if isinstance(value, str) else _cell(value, 6)}\n"
                )
            self.rows_written = 1
            return
        self.write(data)

    def _table_rows(self, arrays, block) -> list[str]:
        lines = []
        for row in zip(*(arrays[i] for i in block)):
            lines.append(
                "  ".join(
                    _cell(v, 6).rjust(self.widths[i]) if not isinstance(v, str) else v.ljust(self.widths[i])
                    for v, i in zip(row, block)
                ).rstrip()
            )
        return lines

    def write(self, data: dict) -> None:
        """Write the rows of ``data``.

        Parameters
        ----------
        data : dict of str to ndarray
            Column name -> 1-D array, all of one length, in the columns' units.
        """
        arrays = [data[c].tolist() for c in self.columns]
        lines = []
        if self.fmt == "table":
            if len(self.blocks) == 1:
                lines = self._table_rows(arrays, self.blocks[0])
            else:
                for number, block in enumerate(self.blocks):
                    if number or self.rows_written:
                        lines.append("")
                    lines.append(self._table_header(block).rstrip("\n"))
                    lines.extend(self._table_rows(arrays, block))
            self.rows_written += len(arrays[0]) if arrays else 0
            self.stream.write("\n".join(lines) + "\n" if lines else "")
            return
        for row in zip(*arrays):
            if self.fmt == "csv":
                lines.append(",".join(_cell(v, None) for v in row))
            else:
                record = {c: (None if isinstance(v, float) and math.isnan(v) else v) for c, v in zip(self.columns, row)}
                try:
                    text = json.dumps(record, allow_nan=False)
                except ValueError:
                    from castorlab.errors import ParameterError

                    column = next(c for c, v in record.items() if isinstance(v, float) and math.isinf(v))
                    raise ParameterError(
                        f"column {column!r} holds an infinite value, which JSON cannot hold (use --format csv)"
                    ) from None
                lines.append(("" if self.rows_written == 0 and not lines else ", ") + text)
        self.rows_written += len(lines)
        self.stream.write(("\n".join(lines) + "\n") if self.fmt != "json" else "".join(lines))

    def end(self) -> None:
        """Close the JSON document (nothing to do for table and CSV)."""
        if self.fmt == "json":
            self.stream.write("]}\n")


def write_rows(
    path,
    fmt: str,
    rows: dict,
    units: dict,
    meta: dict | None = None,
    option: str = "--out",
    lead: list[str] | None = None,
    keys: int = 1,
) -> None:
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
    lead : list of str, optional
        Lines a table starts with (see :class:`Writer`).
    keys : int, optional
        Leading columns repeated in each block of a wrapped table (default 1).
    """
    import numpy as np

    data = {
        k: np.array(v, dtype=object if v and isinstance(v[0], str) else float) if isinstance(v, list) else np.asarray(v)
        for k, v in rows.items()
    }
    with open_output(path, option) as stream:
        writer = Writer(stream, fmt, list(data), units, meta, lead=lead, keys=keys)
        if fmt == "table":
            writer.begin_table(data)
        else:
            writer.begin(data)
            writer.write(data)
        writer.end()
