"""Minimal TOML reading and writing for castorlab's flat parameter tables.

Reading uses the standard library's :mod:`tomllib`. Writing covers what
castorlab writes (tables of numbers, strings, booleans and 1-D number arrays),
so that no extra runtime dependency is needed.
"""

from __future__ import annotations

import codecs
import math
import tomllib
from pathlib import Path

import numpy as np

from .errors import ParameterError

__all__ = ["read_toml", "read_bytes", "decode_text", "expect_table", "expect_tables", "expect_string", "dumps_table"]


def decode_text(raw: bytes, path, error=ParameterError) -> str:
    """``raw`` as UTF-8 text (a UTF-8 byte-order mark is dropped), or ``error`` naming the file.

    Parameters
    ----------
    raw : bytes
        The file's content.
    path : path-like
        For the message.
    error : type, optional
        The exception raised (a :class:`~castorlab.errors.CastorlabError`).

    Returns
    -------
    str
        The text.
    """
    if raw.startswith(codecs.BOM_UTF8):
        raw = raw[len(codecs.BOM_UTF8) :]
    elif raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE, codecs.BOM_UTF32_LE, codecs.BOM_UTF32_BE)):
        raise error(f"{path}: the file is UTF-16 or UTF-32 text; save it as UTF-8")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as problem:
        line = raw[: problem.start].count(b"\n") + 1
        raise error(
            f"{path}: not UTF-8 text (byte 0x{raw[problem.start]:02x} on line {line}); save the file as "
            "UTF-8 (a Latin-1 degree sign is a common cause)"
        ) from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise error(f"{path}: a NUL character on line {line}: not a text file")
    return text


def read_bytes(path, error=ParameterError, what: str = "file", limit: int | None = None) -> bytes:
    """The content of ``path``, read whole up to a size cap; every problem is ``error`` naming the file.

    Every file castorlab reads comes through here. Refused at once, before a byte is read: a
    missing file, a folder, a device (``/dev/zero``, a terminal), a named pipe or a socket; then a
    file larger than ``limit`` (read no further than that, so ``/dev/zero`` swapped in late, or a
    file still growing, stops there too), and an unreadable one.

    Parameters
    ----------
    path : path-like
        The file.
    error : type, optional
        The exception raised (default :class:`~castorlab.errors.ParameterError`).
    what : str, optional
        What the file is, for the message (default ``'file'``, e.g. ``'manifest'``).
    limit : int, optional
        Largest size in bytes (default :data:`~castorlab.constants.MAX_INPUT_FILE_BYTES`; trial
        tables: :data:`~castorlab.constants.MAX_TABLE_FILE_BYTES`).

    Returns
    -------
    bytes
        The file's content.
    """
    import os

    from .constants import MAX_INPUT_FILE_BYTES

    limit = MAX_INPUT_FILE_BYTES if limit is None else limit
    if "\x00" in str(path):
        raise error(f"{str(path)!r}: a file name cannot hold a NUL character")
    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except OSError as problem:
        raise error(f"{path}: cannot read the {what}: {problem.strerror or problem}") from None
    _regular(path, info.st_mode, error, what)
    try:
        # O_NONBLOCK: a file swapped for a named pipe after the check does not hang the open
        handle = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    except OSError as problem:
        raise error(f"{path}: cannot read the {what}: {problem.strerror or problem}") from None
    with os.fdopen(handle, "rb") as stream:
        _regular(path, os.fstat(stream.fileno()).st_mode, error, what)
        try:
            data = stream.read(limit + 1)
        except OSError as problem:
            raise error(f"{path}: cannot read the {what}: {problem.strerror or problem}") from None
    if len(data) > limit:
        raise error(
            f"{path}: the {what} is larger than {limit:,} bytes, the most castorlab reads "
            "(docs/limits.md); is it the right file?"
        )
    return data


def _regular(path, mode: int, error, what: str) -> None:
    """Refuse anything but a regular file, by what it is."""
    import stat

    if stat.S_ISREG(mode):
        return
    kind = (
        "a folder"
        if stat.S_ISDIR(mode)
        else "a named pipe (FIFO)"
        if stat.S_ISFIFO(mode)
        else "a device"
        if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
        else "a socket"
        if stat.S_ISSOCK(mode)
        else "not a regular file"
    )
    raise error(f"{path}: is {kind}, not a {what}; give a regular file")


def read_toml(path, error=ParameterError) -> dict:
    """Read a UTF-8 TOML file (a byte-order mark is accepted); every problem is ``error`` naming the file.

    Parameters
    ----------
    path : path-like
        The file.
    error : type, optional
        The exception raised (default :class:`~castorlab.errors.ParameterError`).

    Returns
    -------
    dict
        The parsed document.
    """
    text = decode_text(read_bytes(path, error, "file"), path, error)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as problem:
        raise error(f"{path}: not valid TOML: {problem}") from None
    except RecursionError:
        raise error(f"{path}: not valid TOML: arrays or tables nested too deeply") from None


def _type_name(value) -> str:
    return {
        dict: "a table",
        list: "an array",
        str: "a string",
        bool: "a boolean",
        int: "an integer",
        float: "a float",
    }.get(type(value), type(value).__name__)


def expect_table(value, where: str, error=ParameterError) -> dict:
    """``value`` if it is a TOML table, else ``error`` naming where it is and what it is.

    Parameters
    ----------
    value : object
        A parsed TOML value.
    where : str
        The file and key, for the message (e.g. ``'v.toml: rear_axle'``).
    error : type, optional
        The exception raised (default :class:`~castorlab.errors.ParameterError`).

    Returns
    -------
    dict
        ``value``.
    """
    if not isinstance(value, dict):
        raise error(f"{where} must be a table, got {_type_name(value)} {_short(value)}")
    return value


def expect_tables(value, where: str, error=ParameterError) -> list:
    """``value`` as a list of TOML tables (one table is accepted as a list of one).

    Parameters
    ----------
    value : object
        A parsed TOML value: an array of tables (``[[name]]``) or one table.
    where : str
        The file and key, for the message.
    error : type, optional
        The exception raised (default :class:`~castorlab.errors.ParameterError`).

    Returns
    -------
    list of dict
        The tables, in order.
    """
    if isinstance(value, dict):
        return [value]
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise error(f"{where} must be an array of tables ([[...]]), got {_type_name(value)} {_short(value)}")
    return value


def expect_string(value, where: str, error=ParameterError) -> str:
    """``value`` if it is a string, else ``error`` naming where it is.

    Parameters
    ----------
    value : object
        A parsed TOML value.
    where : str
        The file and key, for the message.
    error : type, optional
        The exception raised (default :class:`~castorlab.errors.ParameterError`).

    Returns
    -------
    str
        ``value``.
    """
    if not isinstance(value, str):
        raise error(f"{where} must be a string, got {_type_name(value)} {_short(value)}")
    return value


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


#: TOML's short escapes (its other control characters are written as \uXXXX)
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def _string(value: str) -> str:
    """``value`` as a TOML basic string that reads back as itself (control characters escaped)."""
    return (
        '"'
        + "".join(_ESCAPES.get(c, f"\\u{ord(c):04X}" if ord(c) < 0x20 or ord(c) == 0x7F else c) for c in value)
        + '"'
    )


def _value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _string(value)
    array = np.asarray(value)
    if array.ndim == 0:
        number = float(array)
        if math.isnan(number):
            return "nan"
        if math.isinf(number):
            return "inf" if number > 0 else "-inf"
        return repr(number)
    if array.ndim == 1:
        return "[" + ", ".join(_value(v) for v in array.tolist()) + "]"
    raise ParameterError(f"cannot write an array of shape {array.shape} to TOML (1-D only)")


def dumps_table(name: str, table: dict, comments: dict | None = None) -> str:
    """Format ``table`` as the TOML table ``[name]`` with optional trailing comments.

    Parameters
    ----------
    name : str
        The table's name; ``'[castor]'`` gives an array-of-tables entry ``[[castor]]``.
    table : dict
        Key -> value: numbers (SI units, written as they are), strings, booleans or 1-D
        number arrays.
    comments : dict of str to str, optional
        Key -> comment written after its value (e.g. the unit).

    Returns
    -------
    str
        The TOML text, ending in a newline.
    """
    comments = comments or {}
    lines = [f"[{name}]"]
    for key, value in table.items():
        line = f"{key} = {_value(value)}"
        if key in comments:
            line += f"  # {comments[key]}"
        lines.append(line)
    return "\n".join(lines) + "\n"
