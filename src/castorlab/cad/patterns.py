"""Bolt patterns of a castor's top plate and of its mount: ``"4x M8 on 80x60mm"``.

Pure Python and NumPy (no CAD kernel), so that the command line checks its
text before it loads build123d. Lengths are SI (m) in the API, like the rest
of castorlab; the text form needs an explicit unit (``mm``, ``cm``, ``m``,
``in``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from ..constants import MAX_BOLT_HOLES, MAX_WEDGE_SIZE
from ..errors import ParameterError, ParameterTypeError
from ..units import KINDS, parse_quantity
from ..validation import check_scalar

__all__ = ["BoltPattern", "parse_pattern", "METRIC_BOLTS", "PATTERN_FORMS"]

#: metric bolt -> (clearance hole ISO 273 medium, counterbore diameter DIN 974-1 for ISO 4762
#: socket head cap screws, head height ISO 4762), all in m
METRIC_BOLTS: dict[str, tuple[float, float, float]] = {
    "M3": (3.4e-3, 6.5e-3, 3e-3),
    "M4": (4.5e-3, 8e-3, 4e-3),
    "M5": (5.5e-3, 10e-3, 5e-3),
    "M6": (6.6e-3, 11e-3, 6e-3),
    "M8": (9.0e-3, 15e-3, 8e-3),
    "M10": (11.0e-3, 18e-3, 10e-3),
    "M12": (13.5e-3, 20e-3, 12e-3),
    "M16": (17.5e-3, 26e-3, 16e-3),
}
#: m: counterbore depth beyond the head height, so that the head sits below the face
HEAD_CLEARANCE = 0.5e-3

#: the text forms :func:`parse_pattern` reads, as shown in its errors
PATTERN_FORMS = (
    "'4x M8 on 80x60mm' (4 holes at the corners of a rectangle, first size along forward)",
    "'4x M6 on 70mm circle' (N >= 2 holes evenly on a bolt circle of that diameter, the first one forward)",
)

_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_UNIT = r"[a-zA-Z]+"
_HEAD = re.compile(r"^\s*(\d+)\s*[x×]\s*(M\d+)\s+on\s+(.+?)\s*$", re.IGNORECASE)
_RECT = re.compile(rf"^({_NUMBER})\s*({_UNIT})?\s*[x×]\s*({_NUMBER})\s*({_UNIT})?$")
_CIRCLE = re.compile(rf"^({_NUMBER})\s*({_UNIT})?\s+(?:bolt\s+)?circle$", re.IGNORECASE)


@dataclass(frozen=True)
class BoltPattern:
    """Holes for ``count`` bolts of one size, on a rectangle or a bolt circle.

    Parameters
    ----------
    count : int
        Number of bolts: 4 for a rectangle, >= 2 for a circle.
    bolt : str
        Metric bolt size, one of :data:`METRIC_BOLTS` (``'M3'`` ... ``'M16'``).
    layout : {'rectangle', 'circle'}
        Holes at the corners of a rectangle, or evenly on a bolt circle.
    size : tuple of float, m
        ``(length, width)`` of the rectangle (length along the face's forward
        direction) or ``(diameter,)`` of the bolt circle.
    rotation : float, rad, optional
        Turn of the pattern about the face normal, counter-clockwise seen from
        above; default 0.
    clearance : float, m, optional
        Diameter of the through holes; default ISO 273 medium for the bolt.
    counterbore_diameter : float, m, optional
        Default DIN 974-1 for ISO 4762 socket head cap screws.
    counterbore_depth : float, m, optional
        Depth along the hole axis from the face; 0 for none; default the head
        height plus 0.5 mm.
    """

    count: int
    bolt: str
    layout: str
    size: tuple
    rotation: float = 0.0
    clearance: float | None = None
    counterbore_diameter: float | None = None
    counterbore_depth: float | None = None

    def __post_init__(self):
        if not isinstance(self.count, int) or isinstance(self.count, bool):
            raise ParameterTypeError(f"count: expected an integer, got {self.count!r}")
        if self.bolt not in METRIC_BOLTS:
            raise ParameterError(f"bolt = {self.bolt!r} is not allowed; bolt must be one of {', '.join(METRIC_BOLTS)}")
        if self.layout not in ("rectangle", "circle"):
            raise ParameterError(f"layout = {self.layout!r} is not allowed; layout must be 'rectangle' or 'circle'")
        size = tuple(check_scalar("size", s, "positive") for s in np.atleast_1d(self.size))
        needed = 2 if self.layout == "rectangle" else 1
        if len(size) != needed:
            raise ParameterError(f"size = {self.size!r}: a {self.layout} needs {needed} size(s) in m")
        if self.layout == "rectangle" and self.count != 4:
            raise ParameterError(f"count = {self.count} is not allowed for a rectangle; a rectangle has 4 holes")
        if self.layout == "circle" and self.count < 2:
            raise ParameterError(f"count = {self.count} is not allowed on a circle; use 2 or more holes")
        if self.count > MAX_BOLT_HOLES:
            raise ParameterError(
                f"count = {self.count} is not allowed; a bolt pattern has at most {MAX_BOLT_HOLES} holes"
            )
        if any(s > MAX_WEDGE_SIZE for s in size):
            raise ParameterError(f"size = {self.size!r} is not allowed; a bolt pattern is at most {MAX_WEDGE_SIZE} m")
        object.__setattr__(self, "size", size)
        rotation = check_scalar("rotation", self.rotation)
        if abs(rotation) > 2 * math.pi:  # 1e300 deg is no turn anyone means, and its sine is noise
            raise ParameterError(
                f"rotation = {rotation:g} rad is not allowed; turn a pattern by at most one turn "
                "(|rotation| <= 2 pi rad, 360 deg)"
            )
        object.__setattr__(self, "rotation", rotation)
        clearance, counterbore, head = METRIC_BOLTS[self.bolt]
        defaults = {
            "clearance": clearance,
            "counterbore_diameter": counterbore,
            "counterbore_depth": head + HEAD_CLEARANCE,
        }
        for name, default in defaults.items():
            value = getattr(self, name)
            value = default if value is None else check_scalar(name, value, "nonnegative")
            if value > MAX_WEDGE_SIZE:
                raise ParameterError(f"{name} = {value!r} m is not allowed; at most {MAX_WEDGE_SIZE} m")
            object.__setattr__(self, name, value)
        if self.clearance <= 0:
            raise ParameterError(f"clearance = {self.clearance!r} is not allowed; clearance must be > 0 m")
        if self.counterbore_depth > 0 and self.counterbore_diameter <= self.clearance:
            raise ParameterError(
                f"counterbore_diameter = {self.counterbore_diameter!r} is not allowed; it must be "
                f"larger than the clearance hole ({self.clearance!r} m)"
            )

    @property
    def has_counterbore(self) -> bool:
        """True when the holes are counterbored."""
        assert self.counterbore_depth is not None, "__post_init__ sets the bolt's default"
        return self.counterbore_depth > 0

    def positions(self) -> np.ndarray:
        """Hole centers in the face's frame (forward, left).

        Returns
        -------
        ndarray (count, 2), m
        """
        if self.layout == "rectangle":
            a, b = self.size[0] / 2, self.size[1] / 2
            points = np.array([[a, b], [-a, b], [-a, -b], [a, -b]])
        else:
            angle = 2 * np.pi * np.arange(self.count) / self.count
            points = self.size[0] / 2 * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        return points @ np.array([[c, s], [-s, c]])

    def turned(self, rotation: float) -> BoltPattern:
        """The same pattern turned further.

        Parameters
        ----------
        rotation : float, rad
            Extra turn about the face normal.

        Returns
        -------
        BoltPattern
        """
        return replace(self, rotation=math.remainder(self.rotation + float(rotation), 2 * math.pi))

    @property
    def text(self) -> str:
        """The pattern in the text form :func:`parse_pattern` reads (sizes in mm)."""
        if self.layout == "rectangle":
            where = f"{self.size[0] * 1e3:g}x{self.size[1] * 1e3:g}mm"
        else:
            where = f"{self.size[0] * 1e3:g}mm circle"
        turn = f" turned {math.degrees(self.rotation):g}deg" if self.rotation else ""
        return f"{self.count}x {self.bolt} on {where}{turn}"


def _length(number: str, unit: str | None, name: str, text: str) -> float:
    if not unit:
        raise ParameterError(
            f"{name} = {text!r}: write the unit of the sizes (e.g. 80x60mm); "
            f"allowed units: {', '.join(u for u in KINDS['length'])}"
        )
    try:
        return parse_quantity(number + unit, "length", name)
    except ParameterError as error:
        detail = str(error).split(": ", 1)[-1]
        raise ParameterError(f"{name} = {text!r}: {detail}") from None


def parse_pattern(text: str, name: str = "pattern", **options) -> BoltPattern:
    """Read a bolt pattern such as ``'4x M8 on 80x60mm'`` or ``'4x M6 on 70mm circle'``.

    Parameters
    ----------
    text : str
        The pattern: ``'<N>x M<d> on <L>x<W><unit>'`` (rectangle, N = 4) or
        ``'<N>x M<d> on <D><unit> circle'``; units mm, cm, m or in.
    name : str, optional
        The parameter name for error messages (the CLI passes ``'--plate'``).
    **options
        ``rotation``, ``clearance``, ``counterbore_diameter`` and
        ``counterbore_depth`` of :class:`BoltPattern` (SI units).

    Returns
    -------
    BoltPattern
        With sizes in m.

    Examples
    --------
    >>> parse_pattern("4x M8 on 80x60mm").positions()[0]
    array([0.04, 0.03])
    >>> parse_pattern("3x M6 on 70mm circle").text
    '3x M6 on 70mm circle'
    """
    if not isinstance(text, str):
        raise ParameterTypeError(f"{name}: expected text such as '4x M8 on 80x60mm', got {text!r}")
    forms = "; allowed forms: " + " or ".join(PATTERN_FORMS)
    head = _HEAD.match(text)
    if not head:
        raise ParameterError(f"{name} = {text!r}: cannot read this bolt pattern{forms}")
    count, bolt, where = int(head.group(1)), head.group(2).upper(), head.group(3)
    if bolt not in METRIC_BOLTS:
        raise ParameterError(f"{name} = {text!r}: unknown bolt size {bolt!r}; allowed: {', '.join(METRIC_BOLTS)}")
    rect, circle = _RECT.match(where), _CIRCLE.match(where)
    size: tuple[float, ...]
    if rect:
        first_unit, second_unit = rect.group(2), rect.group(4)
        size = (
            _length(rect.group(1), first_unit or second_unit, name, text),
            _length(rect.group(3), second_unit or first_unit, name, text),
        )
        layout = "rectangle"
        if count != 4:
            raise ParameterError(f"{name} = {text!r}: a rectangle has 4 holes, not {count}{forms}")
    elif circle:
        size = (_length(circle.group(1), circle.group(2), name, text),)
        layout = "circle"
        if count < 2:
            raise ParameterError(f"{name} = {text!r}: a bolt circle needs 2 or more holes{forms}")
    else:
        raise ParameterError(f"{name} = {text!r}: cannot read the layout {where!r}{forms}")
    try:
        return BoltPattern(count, bolt, layout, size, **options)
    except ParameterError as error:
        raise ParameterError(f"{name} = {text!r}: {error}") from None
