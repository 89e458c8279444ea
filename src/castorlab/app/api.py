"""What the app shows, computed by castorlab's core: JSON-ready dicts from a query of text values.

The page, the CSV downloads and the tests speak one language: a query (the page's URL query, the
API's query) maps parameter names to text values, SI numbers or numbers with units (``"5.7deg"``,
``"95mm"``), read with :func:`castorlab.units.parse_quantity`. Each view function turns a query into
a dict of plain lists and numbers (NaN and infinities become ``None``), so that what the page draws is
exactly what the core computed. Bad values raise :class:`~castorlab.errors.ParameterError` naming the
parameter; the server shows its one-line message in the page.
"""

from __future__ import annotations

import base64
import binascii
import functools
import math
import re
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..castor.design import PRESETS, Castor
from ..constants import (MAX_APP_POPULATION_SAMPLES, MAX_UPLOAD_BYTES, MAX_VEHICLE_MASS, MAX_VEHICLE_SIZE,
                         MEASURED_LIMITS)
from ..errors import CastorlabError, ParameterError
from ..units import parse_quantity

__all__ = ["CASTOR_INPUTS", "CHAIR_INPUTS", "SHIMMY_INPUTS", "POPULATION_INPUTS", "QUERY_KEYS", "MANEUVERS", "SWIVEL_SAMPLES", "COSINE_SAMPLES", "inputs_spec",
           "castor_from_query", "castor_view", "vehicle_from_query", "chair_from_query", "chair_view", "chair_chart",
           "shimmy_view", "population_from_query", "population_view", "read_design_file", "encode_file", "plot_csv", "one_line"]

#: name -> (unit kind, default in SI, slider low, slider high, label); the castor view's inputs
CASTOR_INPUTS = {
    "cant": ("angle", 0.1, -0.5, 0.5, "cant"),
    "rake": ("angle", 0.0, -0.5, 0.5, "rake"),
    "bank": ("angle", 0.0, -0.3, 0.3, "bank"),
    "wheel_radius": ("length", 0.095, 0.02, 0.3, "wheel radius"),
    "stem_length": ("length", 0.175, 0.0, 0.4, "stem length"),
    "trail": ("length", 0.05, 0.0, 0.15, "trail"),
    "lateral_trail": ("length", 0.0, -0.05, 0.05, "lateral trail"),
    "rolling_resistance": ("dimensionless", 0.025, 0.0, 0.2, "rolling resistance"),
    "normal_force": ("force", 60.0, 0.0, 600.0, "load"),
    "swivel": ("angle", 0.0, -math.pi, math.pi, "swivel (3D view)"),
}
#: name -> (unit kind, slider low, slider high, label); the chair view's inputs (defaults: the vehicle's)
CHAIR_INPUTS = {
    "handle_offset": ("length", 0.0, 0.8, "handle offset"),
    "handle_height": ("length", 0.3, 1.4, "handle height"),
    "castor_x": ("length", 0.1, 1.0, "castor x"),
    "castor_y": ("length", -0.4, 0.4, "castor y"),
    "mass": ("mass", 20.0, 200.0, "mass"),
    "com_x": ("length", -0.2, 0.6, "center of mass x"),
    "com_y": ("length", -0.3, 0.3, "center of mass y"),
    "com_z": ("length", 0.0, 1.2, "center of mass z"),
}
#: name -> (unit kind, default in SI, slider low, slider high, label); the shimmy view's inputs
SHIMMY_INPUTS = {
    "swivel_inertia": ("inertia", 0.0025, 0.0002, 0.02, "swivel inertia"),
    "swivel_damping": ("damping", 0.0, 0.0, 0.5, "swivel damping"),
    "max_speed": ("speed", 5.0, 0.5, 10.0, "highest speed"),
}
#: name -> (unit kind, default in SI, slider low, slider high, label); the population view's inputs
#: (``count``: a whole number, read as a dimensionless value)
POPULATION_INPUTS = {
    "mass_std": ("mass", 9.0, 0.0, 30.0, "occupant mass spread (std)"),
    "handle_height_std": ("length", 0.05, 0.0, 0.2, "handle height spread (std)"),
    "floor_rr_low": ("dimensionless", 0.004, 0.0, 0.1, "floor rolling resistance, low"),
    "floor_rr_high": ("dimensionless", 0.02, 0.0, 0.1, "floor rolling resistance, high"),
    "samples": ("count", 5000, 100, MAX_APP_POPULATION_SAMPLES, "samples"),
    "seed": ("count", 1, 0, 1000, "seed"),
    "threshold": ("moment", 1.0, 0.05, 5.0, "free-moment threshold"),
}
#: label -> keyword arguments of :class:`castorlab.vehicle.steady.Maneuver`: the free-moment table
MANEUVERS = {
    "straight": {},
    "turn left, R = 3 m": {"turn_radius": 3.0},
    "turn right, R = 3 m": {"turn_radius": -3.0},
    "uphill 2 deg": {"grade": math.radians(2.0)},
    "downhill 2 deg": {"grade": -math.radians(2.0)},
    "cross slope 2 deg, left side up": {"cross_slope": math.radians(2.0)},
    "cross slope 2 deg, right side up": {"cross_slope": -math.radians(2.0)},
}
#: count of swivel angles over the full turn in the castor view's curves
SWIVEL_SAMPLES = 181
#: count of swivel angles of the cosine comparison (0.5 deg apart: the largest difference to 1e-5 of itself)
COSINE_SAMPLES = 720
_DESIGN = ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
_FILE_NAME = re.compile(r"[^A-Za-z0-9._-]")


def one_line(error) -> str:
    """An error's message on one line, as the command line prints it after ``error:``.

    Parameters
    ----------
    error : BaseException or str
        The error.

    Returns
    -------
    str
        Its text with every run of white space made one space.
    """
    return _API_ADVICE.sub("", " ".join(str(error).split()))


#: the Python API's advice on undefined states (``pass on_undefined='nan' ...``), which a page cannot follow
_API_ADVICE = re.compile(r";?\s*pass on_undefined='nan'(?: for [^;]*?)?(?=;|$)")


def _json(values):
    """A list (nested for arrays) of floats, with ``None`` for NaN and infinities."""
    array = np.asarray(values, dtype=float)
    if array.ndim == 0:
        value = float(array)
        return value if math.isfinite(value) else None
    return [_json(v) for v in array] if array.ndim > 1 else [v if math.isfinite(v) else None for v in array.tolist()]


def _value(query: dict, name: str, kind: str, default=None):
    text = query.get(name)
    if text is None or (isinstance(text, str) and not text.strip()):
        if default is None:
            raise ParameterError(f"{name}: missing; give a value")
        return float(default)
    text = text.strip() if isinstance(text, str) else text
    if kind == "count":
        value = parse_quantity(text, "dimensionless", name)
        if not value.is_integer():
            raise ParameterError(f"{name} = {text!r} is not allowed; use a whole number")
        return value
    return parse_quantity(text, kind, name)


#: every key a request's query may hold: the views' inputs and the few that name files, handles,
#: views and downloads (the page puts the whole design in every query, so the set is one for all routes)
QUERY_KEYS = frozenset({*CASTOR_INPUTS, *CHAIR_INPUTS, *SHIMMY_INPUTS, *POPULATION_INPUTS, "vehicle",
                        "vehicle_toml", "vehicle_file", "handle", "handle_side", "tire", "name", "view",
                        "angles", "plot", "kind"})


def inputs_spec() -> dict:
    """Every input of the page: unit kind, default, slider range and label, and the presets.

    Returns
    -------
    dict
        ``castor``, ``chair``, ``shimmy`` and ``population``: name -> {kind, default (SI, None: the vehicle's),
        low, high (SI), label}; ``castor_presets``, ``vehicle_presets`` and ``tire_presets``:
        lists of names; ``maneuvers``: the labels of the free-moment table.
    """
    from ..castor.tire import TIRE_PRESETS
    from ..vehicle.model import VEHICLE_PRESETS

    def spec(table, with_default=True):
        out = {}
        for name, entry in table.items():
            if with_default:
                kind, default, low, high, label = entry
            else:
                (kind, low, high, label), default = entry, None
            out[name] = {"kind": kind, "default": default, "low": low, "high": high, "label": label}
        return out

    return {"castor": spec(CASTOR_INPUTS), "chair": spec(CHAIR_INPUTS, with_default=False),
            "shimmy": spec(SHIMMY_INPUTS), "population": spec(POPULATION_INPUTS), "castor_presets": list(PRESETS), "vehicle_presets": list(VEHICLE_PRESETS),
            "tire_presets": list(TIRE_PRESETS), "maneuvers": list(MANEUVERS),
            "max_upload_bytes": MAX_UPLOAD_BYTES}


# ---------------------------------------------------------------------- castor view
def castor_from_query(query: dict) -> tuple:
    """The castor design and the state of the castor view from a query.

    Parameters
    ----------
    query : dict of str to str
        Parameter -> text (SI number or number with a unit); missing ones take the defaults of
        :data:`CASTOR_INPUTS` (the reference-treadmill castor, 60 N, rolling resistance 0.025).

    Returns
    -------
    castor : Castor
        The design (checked by :class:`~castorlab.castor.design.Castor`).
    state : dict of str to float
        ``normal_force`` (N), ``rolling_resistance`` (dimensionless) and ``swivel`` (rad).
    """
    values = {name: _value(query, name, kind, default) for name, (kind, default, *_rest) in CASTOR_INPUTS.items()}
    castor = Castor(**{name: values[name] for name in _DESIGN}, name=str(query.get("name", "") or ""))
    from ..validation import check_array, check_at_most

    # the limit castorlab draw --normal-force has (the 3D view draws the same picture); beyond it the
    # force arrow's norm overflows, and no castor carries a thousand tonnes
    state = {"normal_force": float(check_at_most("normal_force", values["normal_force"], MEASURED_LIMITS["force"],
                                                 "force")),
             "rolling_resistance": float(check_array("rolling_resistance", values["rolling_resistance"], "fraction")),
             "swivel": float(check_array("swivel", values["swivel"], "finite", "angle"))}
    return castor, state


def _picture(castor: Castor, swivel: float, normal_force: float, rolling_resistance: float) -> dict:
    """Points and vectors of the 3D castor at one swivel angle (the lines castorlab draw draws)."""
    kin = castor.kinematics(swivel)
    loads = castor.loads(swivel, normal_force, rolling_resistance)
    w, f1, s = kin.w, kin.f1, kin.s
    D, A, C = kin.D, kin.A, kin.C
    elbow = D - castor.stem_length * w
    radial = (C - A) / castor.wheel_radius
    across = np.cross(s, radial)
    theta = np.linspace(0.0, 2.0 * np.pi, 49)
    rim = A + castor.wheel_radius * (np.cos(theta)[:, None] * radial + np.sin(theta)[:, None] * across)
    size = float(castor.wheel_radius + castor.stem_length + castor.trail)
    return {"D": _json(D), "A": _json(A), "C": _json(C), "elbow": _json(elbow),
            "fork": _json(np.array([D, elbow, elbow - castor.trail * f1, A])),
            "axis": _json(np.array([D + 0.35 * size * w, D - 1.15 * (castor.stem_length + castor.wheel_radius) * w])),
            "rim": _json(rim), "w": _json(w), "s": _json(s), "l": _json(kin.l), "t": _json(kin.t),
            "contact_force": _json(loads.contact_force), "size": size,
            "lateral_force": float(loads.lateral_force), "camber": float(kin.camber), "height": float(kin.height)}


def castor_view(query: dict) -> dict:
    """Everything the castor view draws, for the design and state of ``query``.

    Parameters
    ----------
    query : dict of str to str
        See :func:`castor_from_query`.

    Returns
    -------
    dict
        ``inputs`` (SI values used), ``swivel`` (rad, the curves' abscissa), ``lateral`` (normalized
        lateral force F_t/F_n of the full model and of the cosine approximation, dimensionless),
        ``bearing`` (swivel-bearing bending moment in N m, wheel-bearing axial and radial loads in N,
        at the view's load), ``height`` (height of D, m), ``summary`` (the numbers the page prints),
        ``picture`` (the 3D castor) and ``toml`` (the design as the CLI's design file).
    """
    from ..castor.cosine import cosine_difference, cosine_lateral_force

    castor, state = castor_from_query(query)
    normal_force, fr, swivel_now = state["normal_force"], state["rolling_resistance"], state["swivel"]
    swivel = np.linspace(-math.pi, math.pi, SWIVEL_SAMPLES)
    unit = castor.loads(swivel, 1.0, fr, on_undefined="nan")
    full = unit.lateral_force
    cosine = cosine_lateral_force(castor.cant, swivel, 1.0, castor.rake)
    bearing = castor.loads(swivel, normal_force, fr, on_undefined="nan")
    height = castor.kinematics(swivel).height
    span = castor.height_range()
    difference = cosine_difference(castor, fr, samples=COSINE_SAMPLES)
    picture = _picture(castor, swivel_now, normal_force, fr)
    at_zero = castor.loads(0.0, 1.0, fr)
    summary = {
        "normalized_lateral_force_at_0": float(at_zero.lateral_force),
        "cosine_max_difference": float(difference.max_difference),
        "cosine_swivel_of_max": float(difference.swivel_of_max),
        "lateral_force": picture["lateral_force"],
        "camber": picture["camber"],
        "height": picture["height"],
        "height_peak_to_peak": float(span.peak_to_peak),
        "max_swivel_bending_moment": float(np.nanmax(bearing.swivel_bending_moment)),
        "max_wheel_bearing_axial_load": float(np.nanmax(np.abs(bearing.wheel_bearing_axial_load))),
    }
    inputs = {**castor.as_dict(), **state}
    return {"inputs": {k: float(v) for k, v in inputs.items()}, "swivel": _json(swivel),
            "lateral": {"full": _json(full), "cosine": _json(cosine)},
            "bearing": {"swivel_bending_moment": _json(bearing.swivel_bending_moment),
                        "wheel_bearing_axial_load": _json(bearing.wheel_bearing_axial_load),
                        "wheel_bearing_radial_load": _json(bearing.wheel_bearing_radial_load)},
            "height": _json(height), "summary": summary, "picture": picture, "toml": castor.to_toml()}


# ---------------------------------------------------------------------- design files
def encode_file(text: str) -> str:
    """A file's text as URL-safe base64 without padding (how a link carries an uploaded vehicle).

    Parameters
    ----------
    text : str
        The file's text.

    Returns
    -------
    str
        The encoded text.
    """
    return base64.urlsafe_b64encode(text.encode("utf-8")).decode("ascii").rstrip("=")


def _decode_file(encoded: str, name: str) -> bytes:
    try:
        raw = base64.urlsafe_b64decode(encoded + "=" * (-len(encoded) % 4))
    except (binascii.Error, ValueError):
        raise ParameterError(f"{name}: the link's vehicle_toml is not base64 text; upload the file again") from None
    return raw


def _safe_name(name, default: str) -> str:
    base = Path(str(name or "")).name
    base = _FILE_NAME.sub("_", base)[:80].lstrip(".")
    return base or default


def read_design_file(kind: str, name, raw: bytes):
    """Read an uploaded design file with the project's own readers, as the command line would.

    Parameters
    ----------
    kind : {'castor', 'vehicle'}
        A castor design file (``[castor]`` table, what ``--design`` reads) or a vehicle file (what
        ``--vehicle`` reads).
    name : str
        The file's name as uploaded (only its last part is used; it names the file in messages).
    raw : bytes
        The file's content, at most :data:`~castorlab.constants.MAX_UPLOAD_BYTES`.

    Returns
    -------
    Castor or Vehicle
        What :meth:`Castor.from_toml` or :meth:`Vehicle.from_toml` reads from it.
    """
    if kind not in ("castor", "vehicle"):
        raise ParameterError(f"kind = {kind!r}: upload a 'castor' or a 'vehicle' file")
    name = _safe_name(name, f"{kind}.toml")
    if not isinstance(raw, (bytes, bytearray)):
        raise ParameterError(f"{name}: expected the file's bytes")
    if len(raw) > MAX_UPLOAD_BYTES:
        raise ParameterError(f"{name}: {len(raw)} bytes; the app reads design files up to {MAX_UPLOAD_BYTES} bytes "
                             "(a castor or vehicle file is a few hundred)")
    return _read_cached(kind, name, bytes(raw))


@functools.lru_cache(maxsize=32)
def _read_cached(kind: str, name: str, raw: bytes):
    from ..vehicle.model import Vehicle

    with tempfile.TemporaryDirectory(prefix="castorlab-upload-") as folder:
        path = Path(folder) / name
        path.write_bytes(raw)
        try:
            if kind == "castor":
                castor = Castor.from_toml(path)
                if castor.shape != ():
                    raise ParameterError(f"{name}: the castor has arrays of values (shape {castor.shape}); the app "
                                         "takes one value per field (sweep designs with castorlab forces or the API)")
                return castor
            vehicle = Vehicle.from_toml(path)
        except CastorlabError as error:
            # the message names the file as the user named it, as `castorlab ... FILE` prints it
            text = str(error).replace(str(path), name).replace(folder + "/", "")
            raise type(error)(text) from None
    for index, mount in enumerate(vehicle.castors):
        for field, value in mount.castor.as_dict().items():
            if np.ndim(value):
                raise ParameterError(f"{name}: castor {index} ({mount.name or 'unnamed'}) has {np.size(value)} "
                                     f"values of {field}; the app takes one value per field (sweep designs with "
                                     "castorlab forces or the Python API)")
    return vehicle


# ---------------------------------------------------------------------- chair view
def vehicle_from_query(query: dict):
    """The vehicle of a query before the chair view's changes: a preset or an uploaded file.

    Parameters
    ----------
    query : dict of str to str
        ``vehicle`` (a preset name, default ``proof-of-concept-3-wheel``), or ``vehicle_toml``
        (the file's text, :func:`encode_file`) with ``vehicle_file`` (its name).

    Returns
    -------
    Vehicle
        The vehicle.
    """
    from ..vehicle.model import Vehicle

    encoded = query.get("vehicle_toml")
    if encoded:
        name = _safe_name(query.get("vehicle_file"), "vehicle.toml")
        return read_design_file("vehicle", name, _decode_file(str(encoded), name))
    return Vehicle.preset(str(query.get("vehicle") or "proof-of-concept-3-wheel"))


def chair_from_query(query: dict) -> tuple:
    """The chair of the chair view: the query's vehicle with its handle, castor, mass and center of mass.

    Parameters
    ----------
    query : dict of str to str
        :func:`vehicle_from_query`'s keys, ``handle`` (the handle's name; default as the report picks:
        the side bar, else the side-most handle), ``handle_side`` (``left`` or ``right``), and the values of
        :data:`CHAIR_INPUTS` (m, kg), each defaulting to the vehicle's.

    Returns
    -------
    vehicle : Vehicle
        The changed vehicle (castor 0 moved, the handle moved in place under its name).
    handle : Handle
        The push handle.
    inputs : dict
        The values used (SI), with ``handle`` and ``handle_side``.
    """
    from ..vehicle.model import Handle

    vehicle = vehicle_from_query(query)
    names = [h.name for h in vehicle.handles]
    if not names:
        raise ParameterError("the vehicle has no [[handle]]; add one to push it from")
    from ..report.data import push_handle

    base = vehicle.handle(str(query.get("handle") or push_handle(vehicle, None)))   # the CLI's and the report's rule
    side = str(query.get("handle_side") or ("left" if float(base.y) > 0 else "right"))
    if side not in ("left", "right"):
        raise ParameterError(f"handle_side = {side!r}: use 'left' or 'right'")
    mount = vehicle.castors[0]
    cx, cy, cz = (float(c) for c in vehicle.center_of_mass)
    values = {"handle_offset": abs(float(base.y)), "handle_height": float(base.z), "castor_x": float(mount.x),
              "castor_y": float(mount.y), "mass": float(vehicle.mass), "com_x": cx, "com_y": cy, "com_z": cz}
    from ..validation import check_at_most

    for name, (kind, *_rest) in CHAIR_INPUTS.items():
        values[name] = _value(query, name, kind, values[name])
        # the vehicle's limits, named by the query's key (the vehicle would say "handle y" for handle_offset)
        limit = MAX_VEHICLE_MASS if kind == "mass" else MAX_VEHICLE_SIZE
        values[name] = float(check_at_most(name, values[name], limit, kind, "finite"))
    if values["handle_offset"] < 0:
        raise ParameterError(f"handle_offset = {values['handle_offset']!r} m: give the distance from the centerline "
                             "(>= 0) and pick the side with handle_side")
    y = values["handle_offset"] if side == "left" else -values["handle_offset"]
    handle = Handle(base.name, float(base.x), y, values["handle_height"])
    handles = tuple(handle if h.name == base.name else h for h in vehicle.handles)
    mounts = (replace(mount, x=values["castor_x"], y=values["castor_y"]), *vehicle.castors[1:])
    chair = vehicle.replace(handles=handles, castors=mounts, mass=values["mass"],
                            center_of_mass=(values["com_x"], values["com_y"], values["com_z"]))
    return chair, handle, {**values, "handle": base.name, "handle_side": side}


def _chart(vehicle, handle, side: str, fraction: float):
    from ..vehicle.cant_design import design_chart

    sign = 1.0 if side == "right" else -1.0
    offset = abs(float(handle.y))
    offsets = np.unique(np.concatenate([np.linspace(0.05, 0.6, 12), [offset]] if offset > 0 else
                                       [np.linspace(0.05, 0.6, 12)]))
    fractions = np.unique(np.concatenate([[0.1, 0.2, 0.3, 0.4, 0.5], [fraction]]))
    chart = design_chart(vehicle, sign * offsets, fractions, handle=handle, castor_index="all", on_undefined="nan")
    return chart, offsets, fractions


def chair_view(query: dict) -> dict:
    """Everything the chair view shows: the designed cant in words, free moments and the design chart.

    The cant of castor 0 that zeroes the caregiver's free moment in straight pushing at the handle
    (:func:`~castorlab.vehicle.cant_design.zero_moment_cant`, as ``castorlab design`` and the report),
    said with :func:`castorlab.report.words.tilt_sentence`.

    Parameters
    ----------
    query : dict of str to str
        See :func:`chair_from_query`.

    Returns
    -------
    dict
        ``inputs`` (SI values used), ``vehicle`` (name, handle names, castor count), ``answer``
        (``cant`` in rad, ``degrees``, ``sentence``, ``push_force`` in N), ``free_moments`` (one row
        per maneuver of :data:`MANEUVERS`: free moment in N m with a vertical axis and with the
        design, NaN as None where undefined) and ``toml`` (the changed vehicle as the CLI's vehicle
        file); the design chart is :func:`chair_chart`.
    """
    from ..report.words import tilt_sentence
    from ..vehicle.cant_design import zero_moment_cant
    from ..vehicle.steady import Maneuver, steady_state

    chair, handle, inputs = chair_from_query(query)
    design = zero_moment_cant(chair, handle=handle, castor_index="all")
    if not bool(design.found):
        raise ParameterError(f"no cant within (-0.5, 0.5) rad makes the free moment zero at handle {handle.name} "
                             f"(y = {float(handle.y):.3g} m); move the handle or the center of mass")
    cant = float(design.cant)
    vertical = chair.with_castor(0, cant=0.0, rake=0.0)
    canted = chair.with_castor(0, cant=cant)
    # every maneuver of the table in one vectorized call per chair
    table = list(MANEUVERS.values())
    maneuvers = Maneuver(**{key: np.array([fields.get(key, default) for fields in table])
                            for key, default in (("turn_radius", math.inf), ("grade", 0.0), ("cross_slope", 0.0))})
    before = steady_state(vertical, maneuvers, handle=handle, on_undefined="nan")
    after = steady_state(canted, maneuvers, handle=handle, on_undefined="nan")
    rows = [{"maneuver": label, "vertical": _json(before.free_moment[i]), "design": _json(after.free_moment[i]),
             "push_force_vertical": _json(before.push_force[i]), "push_force_design": _json(after.push_force[i])}
            for i, label in enumerate(MANEUVERS)]
    fraction = _load_fraction(chair, handle)
    return {
        "inputs": inputs,
        "vehicle": {"name": chair.name, "handles": [h.name for h in chair.handles], "castors": len(chair.castors)},
        "answer": {"cant": cant, "degrees": math.degrees(cant), "push_force": float(design.push_force),
                   "sentence": tilt_sentence(cant, handle_y=float(handle.y), handle_name=handle.name,
                                             castors=len(chair.castors)),
                   "castor_load_fraction": fraction},
        "free_moments": rows,
        "toml": chair.to_toml(),
    }


def _load_fraction(chair, handle) -> float:
    from ..vehicle.steady import Maneuver, steady_state

    rest = steady_state(chair, Maneuver(speed=0.0), handle=handle).normal_force
    return float(rest[..., 2] / np.sum(rest))


def chair_chart(query: dict) -> dict:
    """The design chart of the chair view with this chair marked (asked after the answer, as it takes longer).

    Parameters
    ----------
    query : dict of str to str
        See :func:`chair_from_query`.

    Returns
    -------
    dict
        ``offset`` (m, push-bar offsets to the handle's side), ``load_fraction`` (castor 0's shares of
        the load at rest, this chair's among them), ``cant`` (rad, one row per load fraction, None where
        no cant within the bounds works), ``side`` and ``chair`` (its offset in m, load fraction and
        designed cant in rad: a point on its own curve).
    """
    from ..vehicle.cant_design import zero_moment_cant

    chair, handle, inputs = chair_from_query(query)
    cant = float(zero_moment_cant(chair, handle=handle, castor_index="all", on_undefined="nan").cant)
    fraction = _load_fraction(chair, handle)
    chart, offsets, fractions = _chart(chair, handle, inputs["handle_side"], fraction)
    return {"offset": _json(offsets), "load_fraction": _json(fractions), "cant": _json(chart.cant),
            "side": inputs["handle_side"],
            "chair": {"offset": abs(float(handle.y)), "load_fraction": fraction, "cant": _json(cant)}}


# ---------------------------------------------------------------------- shimmy view
def shimmy_view(query: dict) -> dict:
    """The towed castor's stability over trail and speed (:func:`castorlab.castor.shimmy.shimmy_chart`).

    Parameters
    ----------
    query : dict of str to str
        The castor view's keys (design, load, rolling resistance), ``tire`` (a tire preset, default
        ``solid-castor``) and the values of :data:`SHIMMY_INPUTS`.

    Returns
    -------
    dict
        ``trail`` (m), ``speed`` (m/s), ``max_real`` (1/s, negative: stable; None where the tire cannot
        hold the castor trailing), ``critical_speed`` (m/s, per trail: the slowest unstable speed,
        None if stable at every speed shown) and ``design_trail`` (m).
    """
    from ..castor.shimmy import shimmy_chart
    from ..castor.tire import Tire

    castor, state = castor_from_query(query)
    tire = Tire.preset(str(query.get("tire") or "solid-castor"))
    values = {name: _value(query, name, kind, default) for name, (kind, default, *_rest) in SHIMMY_INPUTS.items()}
    if not 0 < values["max_speed"] <= 20:
        raise ParameterError(f"max_speed = {values['max_speed']!r} m/s: use a speed in (0, 20] m/s")
    trails = np.linspace(0.005, 0.1, 39)
    speeds = np.linspace(0.1, values["max_speed"], 40)
    chart = shimmy_chart(castor, trails, speeds, normal_force=state["normal_force"], tire=tire,
                         swivel_inertia=values["swivel_inertia"], swivel_damping=values["swivel_damping"],
                         rolling_resistance=state["rolling_resistance"])
    unstable = chart.max_real > 0
    first = np.argmax(unstable, axis=1)
    critical = np.where(unstable.any(axis=1), speeds[first], np.nan)
    return {"inputs": {**{k: float(v) for k, v in values.items()}, "tire": tire.name if hasattr(tire, "name") else ""},
            "trail": _json(trails), "speed": _json(speeds), "max_real": _json(chart.max_real),
            "critical_speed": _json(critical), "design_trail": float(castor.trail)}


# ---------------------------------------------------------------------- population view
def population_from_query(query: dict) -> tuple:
    """The chair, its handle and the population of the population view from a query.

    The occupant's mass varies normally around the chair's (standard deviation ``mass_std``, kept
    within half and one and a half times the chair's mass), the handle's height normally around the
    handle's (``handle_height_std``, kept >= 0) and the rear wheels' rolling resistance (the floor)
    uniformly between ``floor_rr_low`` and ``floor_rr_high``; everything else stays at the chair's.

    Parameters
    ----------
    query : dict of str to str
        :func:`chair_from_query`'s keys and the values of :data:`POPULATION_INPUTS` (kg, m,
        dimensionless, counts, N m).

    Returns
    -------
    chair : Vehicle
        The chair of :func:`chair_from_query`.
    handle : Handle
        Its push handle.
    population : Population
        The distributions, with ``samples`` and ``seed``.
    values : dict of str to float
        The values of :data:`POPULATION_INPUTS` used (SI; samples and seed as counts).
    """
    from ..vehicle.population import Distribution, Population

    chair, handle, _inputs = chair_from_query(query)
    values = {name: _value(query, name, kind, default) for name, (kind, default, *_rest) in POPULATION_INPUTS.items()}
    for name in ("mass_std", "handle_height_std"):
        if not 0 <= values[name] < math.inf:
            raise ParameterError(f"{name} = {values[name]!r}: a standard deviation is a finite value >= 0")
    low, high = values["floor_rr_low"], values["floor_rr_high"]
    if not 0 <= low <= high < 1:
        raise ParameterError(f"floor_rr_low = {low!r}, floor_rr_high = {high!r}: use 0 <= low <= high < 1")
    if not 1 <= values["samples"] <= MAX_APP_POPULATION_SAMPLES:
        raise ParameterError(f"samples = {values['samples']:g} is not allowed; the app draws 1 to "
                             f"{MAX_APP_POPULATION_SAMPLES:,} vehicles (more with castorlab design --population)")
    if not 0 <= values["seed"] < 2 ** 63:
        raise ParameterError(f"seed = {values['seed']:g} is not allowed; use a whole number >= 0")
    if not 0 < values["threshold"] < math.inf:
        raise ParameterError(f"threshold = {values['threshold']!r} N m is not allowed; use a finite moment > 0 N m")
    mass = float(chair.mass)
    population = Population(
        distributions={"mass": Distribution("normal", std=values["mass_std"], low=0.5 * mass, high=1.5 * mass),
                       "handle_z": Distribution("normal", std=values["handle_height_std"], low=0.0),
                       "rear_rolling_resistance": Distribution("uniform", low=low, high=high)},
        samples=int(values["samples"]), seed=int(values["seed"]))
    return chair, handle, population, {**values, "samples": int(values["samples"]), "seed": int(values["seed"])}


def population_view(query: dict) -> dict:
    """The robust cant over a population of occupants, caregivers and floors (:func:`robust_design`).

    The one cant of the chair's castors that minimizes the population's mean square of the profile
    free moment (:func:`castorlab.vehicle.population.robust_design`, default use profile), against the
    nominal chair's profile design and the vertical axis.

    Parameters
    ----------
    query : dict of str to str
        See :func:`population_from_query`.

    Returns
    -------
    dict
        ``inputs`` (SI values used), ``answer`` (``cant`` and ``nominal_cant`` in rad, ``degrees``,
        ``sentence``), ``shares`` (share of the population above the threshold at the robust cant, the
        nominal cant and with a vertical axis, dimensionless, 0 to 1), ``values`` (the mean square at
        the three, (N m)^2), ``samples``, ``undefined`` (counts), ``threshold`` (N m) and ``histogram``
        (``free_moment``: bin centers in N m; ``robust``, ``nominal``, ``vertical``: densities in 1/(N m)).
    """
    from ..report.population_figure import population_data
    from ..report.words import tilt_sentence
    from ..vehicle.population import robust_design

    chair, handle, population, values = population_from_query(query)
    design = robust_design(chair, population, handle=handle.name, castor_index="all", threshold=values["threshold"])
    table = population_data(design).table
    cant = float(design.cant)
    return {
        "inputs": values,
        "answer": {"cant": cant, "degrees": math.degrees(cant), "nominal_cant": float(design.nominal_cant),
                   "sentence": tilt_sentence(cant, handle_y=float(handle.y), handle_name=handle.name,
                                             castors=len(design.castor_index))},
        "shares": {"robust": _json(design.share_above), "nominal": _json(design.nominal_share_above),
                   "vertical": _json(design.vertical_share_above)},
        "values": {"robust": _json(design.value), "nominal": _json(design.nominal_value),
                   "vertical": _json(design.vertical_value)},
        "threshold": float(design.threshold), "samples": int(design.samples), "undefined": int(design.undefined),
        "histogram": {"free_moment": _json(table["free_moment"]), "robust": _json(table["density_robust"]),
                      "nominal": _json(table["density_nominal"]), "vertical": _json(table["density_vertical"])},
    }


# ---------------------------------------------------------------------- CSV
def _csv(columns: dict) -> str:
    names = list(columns)
    lines = [",".join(names)]
    arrays = [np.asarray(columns[n], dtype=object) for n in names]
    for row in zip(*arrays):
        lines.append(",".join("" if v is None else (repr(float(v)) if not isinstance(v, str) else f'"{v}"')
                              for v in row))
    return "\n".join(lines) + "\n"


def plot_csv(plot: str, query: dict) -> str:
    """The data of one of the page's plots as CSV, the header naming each column with its unit.

    Parameters
    ----------
    plot : str
        ``lateral``, ``bearing``, ``height``, ``castor3d`` (castor view), ``free_moments``, ``chart``
        (chair view), ``shimmy`` or ``population``.
    query : dict of str to str
        The page's query (the design it shows).

    Returns
    -------
    str
        The CSV text (numbers at full precision, empty cells where undefined).
    """
    if plot in ("lateral", "bearing", "height", "castor3d"):
        view = castor_view(query)
        swivel = view["swivel"]
        if plot == "lateral":
            return _csv({"swivel [rad]": swivel, "normalized_lateral_force [1]": view["lateral"]["full"],
                         "cosine_approximation [1]": view["lateral"]["cosine"]})
        if plot == "bearing":
            b = view["bearing"]
            return _csv({"swivel [rad]": swivel, "swivel_bending_moment [N m]": b["swivel_bending_moment"],
                         "wheel_bearing_axial_load [N]": b["wheel_bearing_axial_load"],
                         "wheel_bearing_radial_load [N]": b["wheel_bearing_radial_load"]})
        if plot == "height":
            return _csv({"swivel [rad]": swivel, "height_of_D [m]": view["height"]})
        p = view["picture"]
        rows = {"point": [], "x [m]": [], "y [m]": [], "z [m]": []}
        for label in ("D", "elbow", "A", "C"):
            rows["point"].append(label)
            for axis, value in zip("xyz", p[label]):
                rows[f"{axis} [m]"].append(value)
        rows["point"].append("contact_force [N]")
        for axis, value in zip("xyz", p["contact_force"]):
            rows[f"{axis} [m]"].append(value)
        return _csv(rows)
    if plot in ("free_moments", "chart"):
        view = chair_view(query)
        if plot == "free_moments":
            table = view["free_moments"]
            return _csv({"maneuver": [r["maneuver"] for r in table],
                         "free_moment_vertical_axis [N m]": [r["vertical"] for r in table],
                         "free_moment_design [N m]": [r["design"] for r in table],
                         "push_force_vertical_axis [N]": [r["push_force_vertical"] for r in table],
                         "push_force_design [N]": [r["push_force_design"] for r in table]})
        chart = chair_chart(query)
        columns = {"offset [m]": chart["offset"]}
        for fraction, row in zip(chart["load_fraction"], chart["cant"]):
            columns[f"cant at load fraction {fraction:.4g} [rad]"] = row
        return _csv(columns)
    if plot == "shimmy":
        view = shimmy_view(query)
        columns = {"trail [m]": view["trail"], "critical_speed [m/s]": view["critical_speed"]}
        for speed, column in zip(view["speed"], np.asarray(view["max_real"], dtype=float).T):
            columns[f"max_real at {speed:.4g} m/s [1/s]"] = _json(column)
        return _csv(columns)
    if plot == "population":
        h = population_view(query)["histogram"]
        return _csv({"free_moment [N m]": h["free_moment"], "density_robust [1/(N m)]": h["robust"],
                     "density_nominal [1/(N m)]": h["nominal"], "density_vertical [1/(N m)]": h["vertical"]})
    raise ParameterError(f"plot = {plot!r}: use one of lateral, bearing, height, castor3d, free_moments, chart, shimmy, "
                         "population")
