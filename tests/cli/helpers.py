"""Reading what the commands write: CSV headers carry units (``lateral_force [N]``)."""

import csv
import io
import re

_HEADER = re.compile(r"^(?P<name>[^\[]+?)(?: \[(?P<unit>[^\]]*)\])?$")


def csv_units(text: str) -> dict:
    """Column name -> unit ('' for dimensionless) from the header line of a CSV text."""
    header = next(csv.reader(io.StringIO(text)))
    return {m["name"]: m["unit"] or "" for m in map(_HEADER.match, header)}


def csv_rows(text: str) -> list[dict]:
    """Rows of a CSV text as dicts keyed by the bare column names (the units stripped)."""
    reader = csv.reader(io.StringIO(text))
    names = [_HEADER.match(h)["name"] for h in next(reader)]
    return [dict(zip(names, row)) for row in reader]


def to_si(value, unit: str) -> float:
    """A CSV cell in ``unit`` back in SI (an independent table of factors, not castorlab.units)."""
    factors = {
        "": 1.0,
        "rad": 1.0,
        "deg": 0.017453292519943295,
        "m": 1.0,
        "mm": 1e-3,
        "cm": 1e-2,
        "N": 1.0,
        "kN": 1e3,
        "N m": 1.0,
        "m/s": 1.0,
        "km/h": 1 / 3.6,
        "s": 1.0,
        "1/s": 1.0,
        "Hz": 1.0,
        "J": 1.0,
    }
    return float(value) * factors[unit]


def si_rows(text: str) -> list[dict]:
    """Rows of a CSV text keyed by bare names, every number in SI."""
    units = csv_units(text)
    out = []
    for row in csv_rows(text):
        converted = {}
        for name, value in row.items():
            try:
                converted[name] = to_si(value, units[name])
            except ValueError:
                converted[name] = value
        out.append(converted)
    return out
