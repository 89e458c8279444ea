"""Solid models at the edge: the wedge adapter as STEP, STL and 3MF (build123d, optional).

- :mod:`~castorlab.cad.patterns`: bolt patterns (``"4x M8 on 80x60mm"``), pure Python.
- :mod:`~castorlab.cad.layout`: where the holes go and how large the part must be, pure Python.
- :mod:`~castorlab.cad.solid`: the wedge's solid (:func:`wedge_model`) and its export.
- :mod:`~castorlab.cad.mesh`: its mesh read from OpenCascade, and the STL and 3MF files.
- :mod:`~castorlab.cad.measure`: measuring a solid (faces, hole axes), for read-back checks.
- :mod:`~castorlab.cad.kernel`: the parts of build123d the wedge uses, loaded without the rest.
- :mod:`~castorlab.cad.picture`: a Matplotlib picture of the part.

The geometry (wedge angle, thick side, turning one wedge) is in the numeric
core, :mod:`castorlab.castor.wedge`, which never imports this package.
build123d is imported when a solid is built: ``pip install "castorlab[cad]"``;
without it :class:`~castorlab.MissingDependencyError` names the extra.
"""

from .patterns import BoltPattern, parse_pattern

__all__ = ["BoltPattern", "parse_pattern", "WedgeModel", "wedge_model"]


def __getattr__(name):
    if name in ("WedgeModel", "wedge_model"):
        from . import solid

        return getattr(solid, name)
    raise AttributeError(f"module 'castorlab.cad' has no attribute {name!r}")
