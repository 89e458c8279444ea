"""What the app shows, computed by castorlab's core: JSON-ready dicts from a query of text values.

The page, the CSV downloads and the tests speak one language: a query (the page's URL query, the
API's query) maps parameter names to text values, SI numbers or numbers with units (``"5.7deg"``,
``"95mm"``), read with :func:`castorlab.units.parse_quantity`. Each view function turns a query into
a dict of plain lists and numbers (NaN and infinities become ``None``), so that what the page draws is
exactly what the core computed. Bad values raise :class:`~castorlab.errors.ParameterError` naming the
parameter; the server shows its one-line message in the page.

The views live by concept, and this module gathers them for the server:

- :mod:`~castorlab.app.query`: the inputs, how a query is read, the chair it describes (built by
  the study's request layer, :mod:`castorlab.study.request`);
- :mod:`~castorlab.app.uploads`: design files uploaded or carried by a link;
- :mod:`~castorlab.app.castor_views`: the castor view and the shimmy view;
- :mod:`~castorlab.app.chair_views`: the chair view (the study's design answer), its design chart,
  its shimmy answer (the study's margin, verdict and unstable modes) and the population view;
- here: :func:`plot_csv`, the data of each plot as CSV.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .castor_views import castor_from_query, castor_view, shimmy_view
from .chair_views import answer_view, chair_chart, chair_view, margin_view, population_from_query, population_view
from .query import (
    _json,
    chair_from_query,
    chair_request,
    inputs_spec,
    one_line,
    vehicle_from_query,
)
from .uploads import encode_file, read_design_file
from .uploads import safe_name as _safe_name

# (the inputs' tables, QUERY_KEYS, SWIVEL_SAMPLES and COSINE_SAMPLES are documented where they are defined,
# in castorlab.app.query and castorlab.app.castor_views; they are imported here for the server)
__all__ = [
    "ParameterError",
    "inputs_spec",
    "castor_from_query",
    "castor_view",
    "vehicle_from_query",
    "chair_request",
    "chair_from_query",
    "answer_view",
    "chair_view",
    "chair_chart",
    "margin_view",
    "shimmy_view",
    "population_from_query",
    "population_view",
    "read_design_file",
    "encode_file",
    "plot_csv",
    "one_line",
    "_json",
    "_safe_name",
]


def _csv(columns: dict) -> str:
    names = list(columns)
    lines = [",".join(names)]
    arrays = [np.asarray(columns[n], dtype=object) for n in names]
    for row in zip(*arrays):
        lines.append(
            ",".join("" if v is None else (repr(float(v)) if not isinstance(v, str) else f'"{v}"') for v in row)
        )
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
            return _csv(
                {
                    "swivel [rad]": swivel,
                    "normalized_lateral_force [1]": view["lateral"]["full"],
                    "cosine_approximation [1]": view["lateral"]["cosine"],
                }
            )
        if plot == "bearing":
            b = view["bearing"]
            return _csv(
                {
                    "swivel [rad]": swivel,
                    "swivel_bending_moment [N m]": b["swivel_bending_moment"],
                    "wheel_bearing_axial_load [N]": b["wheel_bearing_axial_load"],
                    "wheel_bearing_radial_load [N]": b["wheel_bearing_radial_load"],
                }
            )
        if plot == "height":
            return _csv({"swivel [rad]": swivel, "height_of_D [m]": view["height"]})
        p = view["picture"]
        rows: dict[str, list] = {"point": [], "x [m]": [], "y [m]": [], "z [m]": []}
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
            return _csv(
                {
                    "maneuver": [r["maneuver"] for r in table],
                    "free_moment_vertical_axis [N m]": [r["vertical"] for r in table],
                    "free_moment_design [N m]": [r["design"] for r in table],
                    "push_force_vertical_axis [N]": [r["push_force_vertical"] for r in table],
                    "push_force_design [N]": [r["push_force_design"] for r in table],
                }
            )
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
        return _csv(
            {
                "free_moment [N m]": h["free_moment"],
                "density_robust [1/(N m)]": h["robust"],
                "density_nominal [1/(N m)]": h["nominal"],
                "density_vertical [1/(N m)]": h["vertical"],
            }
        )
    raise ParameterError(
        f"plot = {plot!r}: use one of lateral, bearing, height, castor3d, free_moments, chart, shimmy, population"
    )
