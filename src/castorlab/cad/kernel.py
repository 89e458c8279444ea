"""The parts of build123d (OpenCascade) the wedge uses, loaded without the rest of build123d.

``import build123d`` runs the package's ``__init__``, which imports every part of build123d: the
detection of primitives in meshes (scikit-learn, through ``build123d.brep_from_stl``), DXF and SVG
import (ezdxf, svgpathtools), exporters for the web (requests, and IPython through
threejs_materials) and more; about a third of the seconds ``castorlab wedge`` spends importing.
Asking for a submodule (``import build123d.topology``) does not avoid it by itself: Python runs a
package's ``__init__`` before any of its submodules. :func:`load` therefore registers the package
without running its ``__init__`` when build123d is not imported yet, imports the submodules the
wedge needs (topology, geometry, enums, the sketch objects, extrusion), and leaves the package to
complete itself: the first time any code asks it for a name it does not hold yet
(``build123d.Box``, ``from build123d import *``), it runs its own ``__init__``, so the rest of the
process still finds all of build123d. The STEP exporter and importer load when a STEP file is
written or read.
"""

from __future__ import annotations

import importlib.util
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING, Any

from ..errors import MissingDependencyError

if TYPE_CHECKING:  # build123d's enums, for their members; imported for real only by _kernel
    from build123d import build_enums as _enums

__all__ = ["Kernel", "load"]

_LOCK = threading.RLock()


@dataclass(frozen=True)
class Kernel:
    """The names of build123d the wedge uses (build123d's own spelling).

    Attributes
    ----------
    Solid, Plane, Pos, Polygon, Text : type
        build123d's classes (``build123d.topology``, ``.geometry``, ``.objects_sketch``).
    Keep, GeomType, Unit : enum
        build123d's enums (``build123d.build_enums``).
    extrude : callable
        ``build123d.operations_part.extrude``.
    """

    Solid: type
    Plane: type
    Pos: type
    Polygon: type
    Text: type
    Keep: type[_enums.Keep]
    GeomType: type[_enums.GeomType]
    Unit: type[_enums.Unit]
    extrude: Callable[..., Any]

    def export_step(self, shape, path: str) -> bool:
        """Write ``shape`` (mm) as a STEP file with build123d's exporter.

        Parameters
        ----------
        shape : build123d.Shape
            The part, in mm.
        path : str
            The file.

        Returns
        -------
        bool
            Whether build123d wrote it.
        """
        from build123d.exporters3d import export_step

        return export_step(shape, path, unit=self.Unit.MM)

    def import_step(self, path: str):
        """Read a STEP file with build123d's importer.

        Parameters
        ----------
        path : str
            The file.

        Returns
        -------
        build123d.Shape
            The shape, in mm.
        """
        from build123d.importers import import_step

        return import_step(path)


@cache
def _kernel() -> Kernel:
    _package()
    from build123d.build_enums import GeomType, Keep, Unit
    from build123d.geometry import Plane, Pos
    from build123d.objects_sketch import Polygon, Text
    from build123d.operations_part import extrude
    from build123d.topology import Solid

    return Kernel(
        Solid=Solid,
        Plane=Plane,
        Pos=Pos,
        Polygon=Polygon,
        Text=Text,
        Keep=Keep,
        GeomType=GeomType,
        Unit=Unit,
        extrude=extrude,
    )


def load(needed_for: str = "the wedge's solid model") -> Kernel:
    """The parts of build123d the wedge uses (imported once; build123d itself completes on first use).

    Parameters
    ----------
    needed_for : str, optional
        What needs them, for the error when build123d is missing.

    Returns
    -------
    Kernel
        build123d's classes, enums and operations the wedge uses.
    """
    try:
        return _kernel()
    except ImportError:
        raise MissingDependencyError("build123d", "cad", needed_for) from None


def _package():
    """build123d's package module: the one imported, or one registered without running its ``__init__``."""
    with _LOCK:
        if "build123d" in sys.modules:
            module = sys.modules["build123d"]
            if module is None:  # as an import does: None in sys.modules blocks the package
                raise ImportError("import of build123d halted; None in sys.modules")
            return module
        spec = importlib.util.find_spec("build123d")
        if spec is None or spec.loader is None or spec.submodule_search_locations is None:
            raise ImportError("No module named 'build123d'")
        module = importlib.util.module_from_spec(spec)

        def __getattr__(name):  # PEP 562: a name the package does not hold yet completes it
            return _complete(module, spec, name)

        module.__getattr__ = __getattr__
        sys.modules["build123d"] = module
        return module


def _complete(module, spec, name: str):
    """Run build123d's ``__init__`` in its registered package (once), then look ``name`` up there."""
    with _LOCK:
        if "__getattr__" in module.__dict__:
            del module.__dict__["__getattr__"]
            spec.loader.exec_module(module)
    try:
        return module.__dict__[name]
    except KeyError:
        raise AttributeError(f"module 'build123d' has no attribute {name!r}") from None
