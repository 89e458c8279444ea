"""Reading trial datasets: a TOML manifest that lists trials, each a CSV (or Parquet) table.

Format (see ``docs/data-format.md``): a dataset is a folder with
``manifest.toml``::

    [dataset]
    name = "my-rig"
    kind = "castor-rig"          # or "wheelchair", "kick-test"
    [castor]                     # castor-rig: the castor's design (cant, rake per trial)
    preset = "reference-treadmill"
    [sensor]                     # castor-rig: sensor-to-vehicle transform for every trial
    rotation = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]   # columns: sensor axes in the vehicle frame
    offset = [0, 0, "20mm"]                         # sensor origin relative to D
    [[trial]]
    id = "c010-n60"
    file = "trials/c010-n60.csv"
    cant = "0.1"
    swivel = "0deg"
    normal_force = "60.3N"
    belt_speed = "3km/h"
    sample_rate = "50Hz"

Every table has a header row whose columns carry units in brackets,
``time [s], Fx [N], ..., Mz [N m]``; values are converted to SI. Problems
raise :class:`~castorlab.errors.DataError` naming the file, the column and
the row: missing columns, units of the wrong kind, NaN runs, time that does
not increase, a sample rate that disagrees with the time column, trials
missing on disk. Extra columns and files not listed in the manifest are kept
in the dataset's ``notes``, never silently dropped.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._toml import decode_text, expect_string, expect_table, expect_tables, read_bytes, read_toml
from ..castor.design import Castor
from ..constants import MAX_TABLE_FILE_BYTES, MEASURED_LIMITS
from ..errors import CastorlabError, DataError, MissingDependencyError
from ..units import KINDS, parse_quantity
from ..validation import check_array, reject_unknown

__all__ = [
    "Dataset",
    "Trial",
    "read_dataset",
    "read_table",
    "write_table",
    "RIG_SCHEMA",
    "WHEELCHAIR_SCHEMA",
    "KICK_SCHEMA",
]

#: castor-rig trial columns -> unit kind: time and the six sensor channels (sensor frame)
RIG_SCHEMA = {
    "time": "time",
    "Fx": "force",
    "Fy": "force",
    "Fz": "force",
    "Mx": "moment",
    "My": "moment",
    "Mz": "moment",
}
#: wheelchair trial columns -> unit kind: rope force, castor normal force and marker positions
WHEELCHAIR_SCHEMA = {
    "time": "time",
    "rope_force": "force",
    "castor_normal_force": "force",
    **{f"{m}_{a}": "length" for m in ("rope_a", "rope_b", "handle_left", "handle_right") for a in "xyz"},
}
#: kick-test trial columns -> unit kind: the swivel angle after a kick (any zero)
KICK_SCHEMA = {"time": "time", "swivel": "angle"}
_SCHEMAS = {"castor-rig": RIG_SCHEMA, "wheelchair": WHEELCHAIR_SCHEMA, "kick-test": KICK_SCHEMA}
_TRIAL_KEYS = {
    "castor-rig": {
        "id": None,
        "file": None,
        "cant": "angle",
        "rake": "angle",
        "swivel": "angle",
        "normal_force": "force",
        "belt_speed": "speed",
        "sample_rate": "frequency",
        "steady_start": "time",
        "rotation": None,
        "offset": None,
    },
    "wheelchair": {
        "id": None,
        "file": None,
        "condition": None,
        "cant": "angle",
        "handle": None,
        "belt_speed": "speed",
        "sample_rate": "frequency",
        "load": "mass",
        "steady_start": "time",
    },
    "kick-test": {
        "id": None,
        "file": None,
        "speed": "speed",
        "normal_force": "force",
        "swivel_inertia": "inertia",
        "sample_rate": "frequency",
    },
}
#: allowed range of each manifest quantity (the check of :func:`castorlab.validation.check_array`)
_TRIAL_CHECKS = {
    "cant": "angle",
    "rake": "angle",
    "swivel": "finite",
    "normal_force": "positive",
    "belt_speed": "nonnegative",
    "sample_rate": "positive",
    "steady_start": "nonnegative",
    "load": "positive",
    "speed": "positive",
    "swivel_inertia": "positive",
}
#: manifest values that are text
_TEXT_KEYS = ("file", "condition", "handle")
#: measured columns that cannot be negative: a rope only pulls, a wheel only presses on the ground
_NONNEGATIVE_COLUMNS = ("rope_force", "castor_normal_force")
_REQUIRED = {
    "castor-rig": ("id", "file", "cant", "swivel", "normal_force", "sample_rate"),
    "wheelchair": ("id", "file", "condition", "sample_rate"),
    "kick-test": ("id", "file", "speed", "normal_force", "swivel_inertia", "sample_rate"),
}
_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[(.*)\])?\s*$")


@dataclass(frozen=True)
class Trial:
    """One trial of a dataset.

    Attributes
    ----------
    id : str
        Trial identifier from the manifest.
    path : pathlib.Path
        The data file.
    meta : dict
        Manifest values in SI units (cant, swivel, normal_force, belt_speed,
        sample_rate, condition, ...).
    data : dict of str to ndarray
        Columns in SI units.
    """

    id: str
    path: Path
    meta: dict
    data: dict


@dataclass(frozen=True)
class Dataset:
    """A dataset read from a folder with a manifest.

    Attributes
    ----------
    name : str
        From the manifest.
    kind : str
        ``'castor-rig'``, ``'wheelchair'`` or ``'kick-test'``.
    directory : pathlib.Path
        The folder.
    trials : tuple of Trial
        In manifest order.
    castor : Castor or None
        The castor's design (castor-rig and kick-test datasets). The sensor-to-vehicle transform of
        each trial (the ``[sensor]`` table unless the trial gives its own) is in its ``meta``
        as ``rotation`` (3 x 3, dimensionless) and ``offset`` (m).
    notes : tuple of str
        Things kept but not used: extra columns, files not in the manifest.
    """

    name: str
    kind: str
    directory: Path
    trials: tuple
    castor: Castor | None = None
    notes: tuple = field(default_factory=tuple)


def _unit_factor(path, column: str, unit: str, kind: str) -> float:
    units = KINDS[kind]
    if unit in units:
        return units[unit]
    allowed = ", ".join(u for u in units if u)
    raise DataError(f"{path}: column {column!r}: unit [{unit}] is not a {kind} unit; use one of: {allowed}")


def read_table(path, schema: dict) -> tuple[dict, list[str]]:
    """Read a CSV or Parquet table with units in its header, checked against ``schema``.

    Every value of a required column must be finite and within the plausible
    magnitude of its kind (:data:`castorlab.constants.MEASURED_LIMITS`); rope and
    castor normal forces cannot be negative; a column name may appear only once;
    CSV files are UTF-8 (a byte-order mark is accepted).

    Parameters
    ----------
    path : path-like
        ``.csv`` or ``.parquet`` file.
    schema : dict of str to str
        Required column name -> unit kind (see :data:`castorlab.units.KINDS`).

    Returns
    -------
    (dict of str to ndarray, list of str)
        Required columns in SI units, and the names of extra columns (kept out).
    """
    path = Path(path)
    if not path.exists():
        raise DataError(f"{path}: file not found")
    # a folder, a device or a named pipe is refused by the reader, which says which it is
    header, values = _read_parquet(path) if path.suffix.lower() == ".parquet" else _read_csv(path)
    if len(values) < 2:
        raise DataError(
            f"{path}: {len(values)} data row{'s' if len(values) != 1 else ''}; a trial needs at least 2 "
            "(a time step), and its analysis 10 after the start-up"
        )
    parsed: dict[str, tuple[int, str]] = {}
    for position, text in enumerate(header):
        match = _HEADER.match(text)
        if not match:
            raise DataError(f"{path}: header column {position + 1} {_quote(text)} is not 'name [unit]'")
        if match.group(1) in parsed:
            raise DataError(
                f"{path}: header column {position + 1} {_quote(text)} repeats column "
                f"{parsed[match.group(1)][0] + 1} {match.group(1)!r}; every column name must be unique"
            )
        parsed[match.group(1)] = (position, (match.group(2) or "").strip())
    missing = [c for c in schema if c not in parsed]
    if missing:
        raise DataError(f"{path}: missing column {missing[0]!r} (required: {', '.join(schema)})")
    data = {}
    for column, kind in schema.items():
        position, unit = parsed[column]
        if not unit:
            raise DataError(f"{path}: column {column!r} has no unit; write e.g. '{column} [{_si(kind)}]'")
        with np.errstate(over="ignore", invalid="ignore"):
            array = values[:, position] * _unit_factor(path, column, unit, kind)
        bad = np.isnan(array)
        if bad.any():
            first = int(np.argmax(bad))
            last = first + int(np.argmax(~bad[first:])) - 1 if (~bad[first:]).any() else len(array) - 1
            raise DataError(
                f"{path}: column {column!r}: NaN in data rows {first + 1} to {last + 1} "
                f"(file lines {first + 2} to {last + 2}); fill or cut them, nothing is dropped silently"
            )
        limit = MEASURED_LIMITS[kind]
        far = ~(np.abs(array) <= limit)
        if far.any():
            row = int(np.argmax(far))
            raise DataError(
                f"{path}: column {column!r}, data row {row + 1} (file line {row + 2}): "
                f"{float(values[row, position])!r} [{unit}] is beyond the plausible range of a {kind}, "
                f"|value| <= {limit:g} {_si(kind)} (a sensor glitch or a wrong unit?)"
            )
        if column in _NONNEGATIVE_COLUMNS and np.any(array < 0):
            row = int(np.argmax(array < 0))
            raise DataError(
                f"{path}: column {column!r}, data row {row + 1} (file line {row + 2}): "
                f"{float(values[row, position])!r} is negative; a {column.replace('_', ' ')} cannot be"
            )
        data[column] = array
    step = np.diff(data["time"])
    if np.any(step <= 0):
        row = int(np.argmax(step <= 0)) + 2
        raise DataError(f"{path}: column 'time': time does not increase at data row {row} (file line {row + 1})")
    extra = [c for c in parsed if c not in schema]
    return data, extra


def _si(kind: str) -> str:
    return {"time": "s", "force": "N", "moment": "N m", "length": "m"}.get(kind, "")


def _quote(text: str) -> str:
    """``text`` quoted for a message, cut to 40 characters (messages never echo whole lines of a file)."""
    return repr(text) if len(text) <= 40 else repr(text[:37] + "...")


def _read_csv(path: Path):
    text = decode_text(read_bytes(path, DataError, "trial file", MAX_TABLE_FILE_BYTES), path, DataError)
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as problem:
        raise DataError(f"{path}: not a readable CSV table: {problem}") from None
    if not rows:
        raise DataError(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    if not body:
        raise DataError(f"{path}: no data rows")
    values = np.empty((len(body), len(header)))
    for i, row in enumerate(body):
        if len(row) != len(header):
            raise DataError(
                f"{path}: data row {i + 1} (file line {i + 2}) has {len(row)} fields, the header has {len(header)}"
            )
        for j, cell in enumerate(row):
            try:
                values[i, j] = float(cell) if cell.strip() else math.nan
            except ValueError:
                raise DataError(
                    f"{path}: column {_quote(header[j])}, data row {i + 1} (file line {i + 2}): "
                    f"cannot read {_quote(cell)} as a number"
                ) from None
    return header, values


def _read_parquet(path: Path):
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise MissingDependencyError("pyarrow", "parquet", f"{path}: reading Parquet") from None
    raw = read_bytes(path, DataError, "trial file", MAX_TABLE_FILE_BYTES)  # the one reader: capped, no devices
    try:
        table = pq.read_table(pa.BufferReader(raw))
    except (pa.ArrowException, OSError, ValueError) as problem:
        raise DataError(
            f"{path}: not a readable Parquet file ({type(problem).__name__}: "
            f"{str(problem).splitlines()[0][:120] if str(problem) else 'no detail'})"
        ) from None
    header = [str(name) for name in table.column_names]
    for name, column in zip(header, table.columns):
        kind = column.type
        if not (pa.types.is_integer(kind) or pa.types.is_floating(kind)):
            raise DataError(f"{path}: column {_quote(name)} holds {kind}, not numbers")
    if table.num_rows == 0:
        raise DataError(f"{path}: no data rows")
    values = np.column_stack([column.to_numpy(zero_copy_only=False).astype(float) for column in table.columns])
    return header, values


def _trial_meta(table: dict, kind: str, where: str) -> dict:
    allowed = _TRIAL_KEYS[kind]
    reject_unknown(table, allowed, where, DataError)
    missing = [k for k in _REQUIRED[kind] if k not in table]
    if missing:
        raise DataError(f"{where}: missing key {missing[0]!r} (required: {', '.join(_REQUIRED[kind])})")
    meta: dict[str, Any] = {}
    for key, value in table.items():
        unit_kind = allowed[key]
        if key == "id":
            if isinstance(value, bool) or not isinstance(value, (str, int)):
                raise DataError(f"{where} id must be a string or an integer, got {_type(value)} {value!r}"[:200])
            meta[key] = value
        elif key in _TEXT_KEYS:
            meta[key] = expect_string(value, f"{where} {key}", DataError)
        elif unit_kind is None:
            meta[key] = value  # rotation and offset: checked by _transform
        else:
            try:
                number = parse_quantity(value, unit_kind, f"{where} {key}")
                meta[key] = check_array(f"{where} {key}", number, _TRIAL_CHECKS[key], unit_kind)
            except CastorlabError as error:
                raise DataError(str(error)) from None
    return meta


def _type(value) -> str:
    return {list: "an array", dict: "a table", float: "a float", bool: "a boolean"}.get(
        type(value), type(value).__name__
    )


def _transform(table: dict, where: str):
    reject_unknown(table, ("rotation", "offset"), where, DataError)
    given = table.get("rotation", np.eye(3).tolist())
    proper = (
        isinstance(given, list)
        and len(given) == 3
        and all(isinstance(row, list) and len(row) == 3 for row in given)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for row in given for v in row)
    )
    rotation = np.array(given, dtype=float) if proper else None
    if (
        rotation is None
        or not np.all(np.isfinite(rotation))
        or not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6)
        or np.linalg.det(rotation) < 0
    ):
        raise DataError(
            f"{where}: rotation must be a proper 3 x 3 rotation matrix of numbers (columns: sensor "
            f"axes), got {_quote(repr(given))}"
        )
    offset = table.get("offset", [0.0, 0.0, 0.0])
    if not isinstance(offset, list) or len(offset) != 3:
        raise DataError(f"{where}: offset must be [x, y, z], got {_quote(repr(offset))}")
    try:
        offset = np.array(
            [
                check_array(f"{where} offset", parse_quantity(o, "length", f"{where} offset"), kind="length")
                for o in offset
            ]
        )
    except CastorlabError as error:
        raise DataError(str(error)) from None
    return rotation, offset


def _trial_path(directory: Path, file: str, where: str) -> Path:
    """The trial file ``file`` inside ``directory``, or a DataError naming the entry: no absolute
    paths, no ``..`` out of the folder, no symbolic link that leads out of it."""
    if not file.strip():
        raise DataError(f"{where}: file is empty; give the trial file's path relative to the dataset folder")
    control = next((c for c in file if ord(c) < 0x20 or ord(c) == 0x7F), None)
    if control is not None:  # a NUL no file name can hold; a newline would split every message about the file
        what = (
            "a NUL character, which no file name can hold"
            if control == "\x00"
            else f"the control character U+{ord(control):04X}; rename the file"
        )
        raise DataError(f"{where}: file {_quote(file)} holds {what}")
    if Path(file).is_absolute():
        raise DataError(
            f"{where}: file {_quote(file)} is an absolute path; trial files are given relative to the "
            "dataset folder and must lie inside it"
        )
    root = directory.resolve()
    path = directory / file
    try:
        inside = path.resolve().is_relative_to(root)
    except (OSError, RuntimeError):  # a symbolic-link loop
        inside = False
    if not inside:
        raise DataError(
            f"{where}: file {_quote(file)} leads outside the dataset folder (through '..' or a "
            "symbolic link); trial files must lie inside it"
        )
    return path


def read_dataset(directory) -> Dataset:
    """Read a dataset folder (``manifest.toml`` and the trial files it lists).

    Parameters
    ----------
    directory : path-like
        Folder holding ``manifest.toml``.

    Returns
    -------
    Dataset
        All trials, validated, in SI units.
    """
    directory = Path(directory)
    manifest = directory / "manifest.toml"
    if not directory.is_dir():
        raise DataError(f"{directory}: not a folder (a dataset is a folder with manifest.toml)")
    if not manifest.is_file():
        raise DataError(f"{directory}: no manifest.toml (a dataset folder lists its trials there)")
    data = read_toml(manifest, DataError)
    unknown = [k for k in data if k not in ("dataset", "castor", "sensor", "trial")]
    if unknown:
        raise DataError(f"{manifest}: unknown table {unknown[0]!r}; allowed: dataset, castor, sensor, trial")
    head = expect_table(data.get("dataset", {}), f"{manifest}: dataset", DataError)
    kind = head.get("kind")
    if not isinstance(kind, str) or kind not in _TRIAL_KEYS:
        raise DataError(f"{manifest}: [dataset] kind = {kind!r}; use 'castor-rig', 'wheelchair' or 'kick-test'")
    extra_head = [k for k in head if k not in ("name", "kind", "description")]
    if extra_head:
        raise DataError(f"{manifest}: [dataset]: unknown key {extra_head[0]!r}; allowed: name, kind, description")
    name = expect_string(head.get("name", directory.name), f"{manifest}: [dataset] name", DataError)
    expect_string(head.get("description", ""), f"{manifest}: [dataset] description", DataError)
    trials_table = data.get("trial")
    if not trials_table:
        raise DataError(f"{manifest}: no [[trial]] tables")
    trials_table = expect_tables(trials_table, f"{manifest}: trial", DataError)
    castor = rotation = offset = None
    if kind in ("castor-rig", "kick-test"):
        table = dict(expect_table(data.get("castor", {}), f"{manifest}: castor", DataError))
        preset = table.pop("preset", None)
        try:
            if preset is not None:
                expect_string(preset, f"{manifest}: [castor] preset")
            base = Castor.preset(preset) if preset else Castor()
            castor = Castor.from_dict({**base.as_dict(), **table}, f"{manifest}: [castor]")
        except CastorlabError as error:
            raise DataError(str(error)) from None
    if kind == "castor-rig":
        rotation, offset = _transform(
            expect_table(data.get("sensor", {}), f"{manifest}: sensor", DataError), f"{manifest}: [sensor]"
        )
    else:
        for section in ("castor", "sensor") if kind == "wheelchair" else ("sensor",):
            if section in data:
                raise DataError(f"{manifest}: a [{section}] table belongs to castor-rig datasets; this one is {kind!r}")
    schema = _SCHEMAS[kind]
    trials: list[Trial] = []
    notes: list[str] = []
    seen: dict[str, int] = {}
    files: dict[Path, int] = {}
    for i, table in enumerate(trials_table):
        where = f"{manifest}: [[trial]] #{i + 1}"
        meta = _trial_meta(table, kind, where)
        key = str(meta["id"])
        if key in seen:
            raise DataError(
                f"{where}: duplicate trial id {meta['id']!r} (trial #{seen[key] + 1} has id "
                f"{trials_table[seen[key]]['id']!r}); ids are compared as text"
            )
        seen[key] = i
        path = _trial_path(directory, meta["file"], where)
        if not path.exists():
            raise DataError(f"{where}: trial file {meta['file']!r} is not on disk ({path})")
        same = files.get(path.resolve())
        if same is not None:
            raise DataError(
                f"{where}: trial file {meta['file']!r} is also trial #{same + 1}'s; every trial needs its own file"
            )
        files[path.resolve()] = i
        if kind == "castor-rig":
            assert rotation is not None and offset is not None, "a castor-rig dataset has its sensor transform"
            meta["rotation"], meta["offset"] = _transform(
                {"rotation": meta.get("rotation", rotation.tolist()), "offset": meta.get("offset", offset.tolist())},
                where,
            )
        columns, extra = read_table(path, schema)
        if extra:
            notes.append(f"{path.name}: extra columns kept out of the analysis: {', '.join(extra)}")
        interval = float(np.median(np.diff(columns["time"])))
        if abs(interval * meta["sample_rate"] - 1.0) > 0.01:
            raise DataError(
                f"{path}: the time column steps by {interval:.6g} s, but the manifest says "
                f"sample_rate = {meta['sample_rate']:g} Hz ({where})"
            )
        duration = float(columns["time"][-1] - columns["time"][0])
        if meta.get("steady_start", 0.0) >= duration:
            raise DataError(
                f"{where}: steady_start = {meta['steady_start']:g} s is past the end of the record "
                f"({duration:g} s long)"
            )
        trials.append(Trial(id=key, path=path, meta=meta, data=columns))
    listed = set(files)
    unlisted = sorted(
        str(p.relative_to(directory))
        for p in directory.rglob("*")
        if p.suffix.lower() in (".csv", ".parquet") and p.resolve() not in listed
    )
    if unlisted:
        notes.append(f"files not in the manifest (not analyzed): {', '.join(unlisted)}")
    return Dataset(name=name, kind=kind, directory=directory, trials=tuple(trials), castor=castor, notes=tuple(notes))


def write_table(path, columns: dict, units: dict) -> None:
    """Write columns (SI) as a CSV table with units in the header (the format :func:`read_table` reads).

    Parameters
    ----------
    path : path-like
        Output file (``.csv``).
    columns : dict of str to ndarray
        Equal-length columns, SI units.
    units : dict of str to str
        Unit written in the header for each column.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    matrix = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with path.open("w", newline="") as stream:
        stream.write(",".join(f"{n} [{units[n]}]" for n in names) + "\n")
        np.savetxt(stream, matrix, delimiter=",", fmt="%.6g")
