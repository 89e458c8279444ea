"""Measuring a solid wedge: its faces and hole axes, for the checks and round trips of the part."""

from __future__ import annotations

import math
import os

import numpy as np

from ..castor.wedge import Wedge, wedge
from ..errors import ParameterError
from .kernel import load

__all__ = ["read_solid", "measure_faces", "hole_axes"]


def read_solid(path):
    """Read a STEP file back as a build123d shape (for checks and round trips).

    Parameters
    ----------
    path : str or os.PathLike
        A ``.step`` or ``.stp`` file.

    Returns
    -------
    build123d.Shape
        The shape, in mm.
    """
    return load("reading a STEP file").import_step(os.fspath(path))


def measure_faces(shape) -> Wedge:
    """The wedge a solid describes: its largest planar faces pointing up and down.

    Parameters
    ----------
    shape : build123d.Shape
        A wedge as built by :func:`wedge_model` or read by :func:`read_solid`.

    Returns
    -------
    Wedge
        From the bottom face's inward normal ``w`` (rad); raises
        :class:`~castorlab.ParameterError` when the top face is not normal to b3.
    """
    bd = load("measuring a solid")
    planes = [f for f in shape.faces() if f.geom_type == bd.GeomType.PLANE]
    up = [f for f in planes if f.normal_at().Z > 0]
    down = [f for f in planes if f.normal_at().Z < 0]
    if not up or not down:
        raise ParameterError("measure_faces: the shape has no planar faces facing up and down")
    top = max(up, key=lambda f: f.area)
    bottom = max(down, key=lambda f: f.area)
    top_normal = np.array(tuple(top.normal_at()))
    if np.abs(top_normal - [0, 0, 1]).max() > 1e-9:
        raise ParameterError(f"measure_faces: the top face's normal {top_normal} is not b3")
    w = -np.array(tuple(bottom.normal_at()))
    return _wedge_of_axis(w)


def _wedge_of_axis(w) -> Wedge:
    w = np.asarray(w, dtype=float) / np.linalg.norm(w)
    cant = math.atan2(-w[1], w[2])
    rake = math.atan2(w[0], math.hypot(w[1], w[2]))
    result = wedge(cant, rake)
    return Wedge(
        cant=result.cant, rake=result.rake, wedge_angle=result.wedge_angle, thick_side=result.thick_side, axis=w
    )


def hole_axes(shape, radius: float):
    """Axes of the cylindrical faces of a given radius: ``(points, directions)``.

    Parameters
    ----------
    shape : build123d.Shape
        The part (mm).
    radius : float, m
        Radius of the holes to find.

    Returns
    -------
    tuple of ndarray
        Points on the axes (m) and unit directions (pointing up), one row per
        distinct axis.
    """
    bd = load("measuring a solid")
    from OCP.BRepAdaptor import BRepAdaptor_Surface

    points: list[np.ndarray] = []
    directions: list[np.ndarray] = []
    for face in shape.faces():
        if face.geom_type != bd.GeomType.CYLINDER:
            continue
        cylinder = BRepAdaptor_Surface(face.wrapped).Cylinder()
        if abs(cylinder.Radius() * 1e-3 - radius) > 1e-9:
            continue
        axis = cylinder.Axis()
        p = np.array([axis.Location().X(), axis.Location().Y(), axis.Location().Z()]) * 1e-3
        d = np.array([axis.Direction().X(), axis.Direction().Y(), axis.Direction().Z()])
        d = d if d[2] > 0 else -d
        p = p - (p[2] / d[2]) * d  # the point at z = 0: one per axis
        if not any(np.abs(p - q).max() < 1e-9 and np.abs(d - e).max() < 1e-12 for q, e in zip(points, directions)):
            points.append(p)
            directions.append(d)
    return np.array(points).reshape(-1, 3), np.array(directions).reshape(-1, 3)
