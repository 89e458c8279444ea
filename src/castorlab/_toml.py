"""Minimal TOML reading and writing for castorlab's flat parameter tables.

Reading uses the standard library's :mod:`tomllib`. Writing covers what
castorlab writes (tables of numbers, strings, booleans and 1-D number arrays),
so that no extra runtime dependency is needed.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np

from .errors import ParameterError

__all__ = ["read_toml", "dumps_table"]


def read_toml(path) -> dict:
    """Read a TOML file; errors name the file.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    dict
        The parsed tables (values as TOML gives them: numbers, strings, lists, tables).
    """
    path = Path(path)
    try:
        with path.open("rb") as stream:
            return tomllib.load(stream)
    except FileNotFoundError:
        raise ParameterError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: not valid TOML: {error}") from None


def _value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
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
        Name of the table.
    table : dict
        Key -> number, string, boolean or 1-D array of numbers (NaN and infinities allowed).
    comments : dict of str to str, optional
        Key -> comment written after its value (e.g. the unit).

    Returns
    -------
    str
        The table as TOML text, ending with a newline.
    """
    comments = comments or {}
    lines = [f"[{name}]"]
    for key, value in table.items():
        line = f"{key} = {_value(value)}"
        if key in comments:
            line += f"  # {comments[key]}"
        lines.append(line)
    return "\n".join(lines) + "\n"
