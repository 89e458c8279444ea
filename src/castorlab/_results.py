"""Shared behavior of castorlab's result objects (frozen dataclasses of arrays)."""

from __future__ import annotations

from dataclasses import fields
from typing import Any, ClassVar

import numpy as np

__all__ = ["ResultMixin"]


class ResultMixin:
    """Named fields, a short repr and conversion to a flat dict of columns.

    Mixed into castorlab's frozen result dataclasses; a class lists its vector-valued fields
    (trailing axis of length 3) in ``_VECTORS``.

    Attributes
    ----------
    _VECTORS : tuple of str
        Names of the fields that hold vectors (optional; default none).
    """

    # set by @dataclass on the classes that mix this in; declared so that fields(self) type-checks
    __dataclass_fields__: ClassVar[dict[str, Any]]

    def as_dict(self) -> dict[str, np.ndarray]:
        """The fields as a dict (vectors keep their trailing axis of length 3).

        Returns
        -------
        dict of str to ndarray
            Field name -> value, in the units of the field.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns: vector fields split into ``name_x``, ``name_y``, ``name_z``.

        Returns
        -------
        dict of str to ndarray
            Column name -> values, in the units of the field.
        """
        out = {}
        for name, value in self.as_dict().items():
            value = np.asarray(value)
            if name in getattr(self, "_VECTORS", ()):
                for axis, label in enumerate("xyz"):
                    out[f"{name}_{label}"] = value[..., axis]
            else:
                out[name] = value
        return out

    def __repr__(self) -> str:
        parts = []
        for name, value in self.as_dict().items():
            value = np.asarray(value)
            if value.size <= 3:
                shown = np.array2string(value, precision=6, separator=", ")
            else:
                shown = f"<{value.dtype} array {value.shape}>"
            parts.append(f"    {name}={shown}")
        return f"{type(self).__name__}(\n" + ",\n".join(parts) + ",\n)"
