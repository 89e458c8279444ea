"""The units a command speaks: it reads values with units and answers in the units the user typed.

Bare numbers are SI (radians, meters, newtons); a bare number that is implausible in SI gets a
one-line warning on standard error naming the unit the user likely meant (``--wheel-radius 95``
is 95 m: did you mean 95mm?). Results are shown in the unit the user typed for that option, and
results of the same kind (angles, lengths, ...) in the unit the user typed for that kind, when
the typed units agree; ``--units si`` shows everything in SI. Values below :data:`NOISE` (SI) are
rounding noise of the closed forms and solvers and are shown as 0.
"""

from __future__ import annotations

import math
import sys

__all__ = [
    "NOISE",
    "PLAUSIBLE",
    "TILT",
    "CASTOR_SIZE",
    "TOWING_SPEED",
    "Units",
    "add_units_argument",
    "flush_warnings",
    "take_warnings",
]

#: warnings not yet written: they go out before the first output (:func:`flush_warnings`), or join
#: the one line of an error that comes first (:func:`take_warnings`)
_PENDING: list[str] = []


def flush_warnings(stream=None) -> None:
    """Write the pending warnings, one line each, on standard error (or ``stream``).

    Parameters
    ----------
    stream : io.TextIOBase, optional
        Where to write (default standard error).
    """
    stream = stream if stream is not None else sys.stderr
    while _PENDING:
        stream.write(_PENDING.pop(0) + "\n")
    stream.flush()


def take_warnings() -> list[str]:
    """The pending warnings, removed (for the one line of an error).

    Returns
    -------
    list of str
        The warnings, without the command's prefix.
    """
    taken = [line.split(": warning: ", 1)[-1] for line in _PENDING]
    _PENDING.clear()
    return taken


#: SI magnitude below which a result is rounding noise, shown as 0: a nanometer, a nanonewton, a
#: nanoradian. The closed-form loads are exact to about 1e-15 of their size (about 60 N) and the
#: designs to the solver's 1e-12; the simulations are good to about 1e-5 of the distance travelled
#: (docs/vehicle.md), so no figure castorlab prints means anything below it.
NOISE = 1e-9

#: kind -> largest plausible bare SI magnitude (beyond it a warning names the likely unit)
PLAUSIBLE = {"angle": 2 * math.pi, "length": 5.0, "speed": 2.5}
#: largest plausible towing speed of a castor, m/s (shimmy): a trolley running fast
TOWING_SPEED = 15.0
#: largest plausible tilt (cant, rake, bank, slope), rad: 45 degrees
TILT = math.pi / 4
#: largest plausible castor dimension (wheel radius, stem length, trails), m
CASTOR_SIZE = 0.5
#: kind -> units to suggest for an implausible bare number, in the order they are tried
_SUGGEST = {"angle": ("deg",), "length": ("mm", "cm"), "speed": ("km/h",)}


def add_units_argument(parser) -> None:
    """Add ``--units typed|si``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's subparser.
    """
    parser.add_argument(
        "--units",
        choices=("typed", "si"),
        default="typed",
        help="units of the output: those you typed (default; e.g. --swivel=-180:180:45deg "
        "shows angles in degrees) or si (rad, m, N, m/s)",
    )


class Units:
    """Reads a command's values and converts its results to the units the user typed.

    Parameters
    ----------
    command : str
        The command's name, for warnings (``'forces'``).
    si : bool, optional
        Show every result in SI (``--units si``); default False.
    Attributes
    ----------
    typed : dict of str to list of str
        Kind -> the units typed for it, in order.
    columns : dict of str to str
        Column -> the unit typed for the option of that name.
    """

    def __init__(self, command: str, si: bool = False):
        self.command, self.si = command, bool(si)
        self.typed: dict[str, list[str]] = {}
        self.columns: dict[str, str] = {}

    # ------------------------------------------------------------------ reading
    def read(
        self,
        text,
        kind: str,
        option: str,
        *,
        sweep: bool = False,
        default=None,
        plausible=None,
        column: str | None = None,
        parse=None,
    ):
        """Parse one option's value (SI), remember its unit and warn if a bare number is implausible.

        Parameters
        ----------
        text : str or float
            What the user wrote (or the option's default), in the units it names (bare numbers: SI).
        kind : str
            Unit kind (``'angle'``, ``'length'``, ...; see :data:`castorlab.units.KINDS`).
        option : str
            The option, e.g. ``'--swivel'``, for messages.
        sweep : bool, optional
            Allow lists and ranges (default False: one value).
        default : str, optional
            The option's default: a value equal to it was not typed, so neither its unit nor its
            plausibility is the user's.
        plausible : float, optional
            Largest plausible bare SI magnitude (default :data:`PLAUSIBLE` of the kind; none for
            other kinds).
        column : str, optional
            The result column that echoes this option (default: the option's name).
        parse : callable, optional
            ``parse(text, kind, option)`` -> SI value(s), for a syntax of the option's own
            (default :func:`~castorlab.units.parse_values` or :func:`~castorlab.units.parse_quantity`).

        Returns
        -------
        float or numpy.ndarray
            The value(s) in SI units.
        """
        import numpy as np

        from castorlab.units import KINDS, parse_quantity, parse_values, si_unit, typed_unit

        value = (parse or (parse_values if sweep else parse_quantity))(text, kind, option)
        if sweep and isinstance(text, str) and ":" in text and np.size(value):
            unit = typed_unit(text, kind)
            value = _clean_range(value, KINDS.get(kind, {}).get(unit, 1.0) if unit is not None else 1.0)
        if text is None or (default is not None and str(text) == str(default)):
            return value
        unit = typed_unit(text, kind)
        if unit is None and isinstance(text, str) and kind in KINDS:
            self.columns[column or option.lstrip("-").replace("-", "_")] = si_unit(kind)  # typed bare: SI
        if unit is not None:
            self.typed.setdefault(kind, []).append(unit)
            self.columns[column or option.lstrip("-").replace("-", "_")] = unit
            return value
        limit = PLAUSIBLE.get(kind) if plausible is None else plausible
        largest = float(np.max(np.abs(value))) if np.size(value) else 0.0
        if limit is not None and kind in _SUGGEST and math.isfinite(largest) and largest > limit:
            self.warn(self._suggestion(str(text).strip(), kind, option, largest, limit))
        return value

    def _suggestion(self, text: str, kind: str, option: str, largest: float, limit: float) -> str:
        from castorlab.units import KINDS, si_unit

        shown = f"{text} {si_unit(kind)}" if not any(c in text for c in ":,") else f"{text} ({si_unit(kind)})"
        fitting = [unit for unit in _SUGGEST[kind] if largest * KINDS[kind][unit] <= limit]
        units = fitting or list(_SUGGEST[kind][:1])
        means = " or ".join(f"{option}={text}{unit}" if text.startswith("-") else f"{text}{unit}" for unit in units)
        return f"{option} {text}: {shown}; did you mean {means}? (a bare number is SI)"

    def warn(self, message: str) -> None:
        """Queue one warning line: written before the first output, or joined to an error's line.

        Parameters
        ----------
        message : str
            The warning, without the command's prefix.
        """
        _PENDING.append(f"castorlab {self.command}: warning: {message}")

    # ------------------------------------------------------------------ showing
    def unit(self, kind: str, column: str | None = None) -> str:
        """The unit a result of ``kind`` is shown in.

        Parameters
        ----------
        kind : str
            Unit kind, or ``'1'``-like kinds that are never converted (``'dimensionless'``).
        column : str, optional
            The result column; an option of that name keeps the unit typed for it.

        Returns
        -------
        str
            The unit symbol (SI when nothing of the kind was typed, typed units disagree, or
            ``--units si``).
        """
        from castorlab.units import KINDS, si_unit

        if kind not in KINDS:
            return kind
        if not self.si and kind != "dimensionless":
            if (
                column is not None
                and column in self.columns
                and (self.columns[column] in KINDS[kind] or self.columns[column] == si_unit(kind))
            ):
                return self.columns[column]
            typed = set(self.typed.get(kind, ()))
            if len(typed) == 1:
                return typed.pop()
        return si_unit(kind)

    def show(self, data: dict, kinds: dict) -> tuple[dict, dict]:
        """Results ready to write: noise set to 0, then converted to the shown units.

        Parameters
        ----------
        data : dict of str to array_like
            Column -> values in SI units (text columns pass through).
        kinds : dict of str to str
            Column -> unit kind (``'angle'``, ``'force'``, ...) or a fixed unit symbol that is
            shown as it is (``'1/s'``, ``'Hz'``); columns missing here are shown as they are.

        Returns
        -------
        data : dict of str to ndarray
            The values in the shown units.
        units : dict of str to str
            Column -> shown unit symbol.
        """
        import numpy as np

        from castorlab.units import KINDS, from_si

        out, units = {}, {}
        for column, values in data.items():
            array = np.asarray(values)
            kind = kinds.get(column)
            if array.dtype.kind in "fiu":
                array = np.asarray(array, dtype=float)
                array = np.where(np.abs(array) < NOISE, 0.0, array)
                if kind in KINDS:
                    array = from_si(array, self.unit(kind, column), kind)
            out[column] = array
            if kind is not None:
                units[column] = self.unit(kind, column) if kind in KINDS else kind
        return out, units

    def quantity(self, value, kind: str, column: str | None = None):
        """One SI value (or a list) as a :class:`~castorlab.cli._output.Quantity` in the shown unit.

        Parameters
        ----------
        value : float or array_like
            The value in SI units.
        kind : str
            Its unit kind.
        column : str, optional
            As for :meth:`unit`.

        Returns
        -------
        castorlab.cli._output.Quantity
            Noise set to 0, in the shown unit.
        """
        import numpy as np

        from castorlab.units import KINDS, from_si

        from ._output import Quantity

        unit = self.unit(kind, column)
        array = np.asarray(value, dtype=float)
        array = np.where(np.abs(array) < NOISE, 0.0, array)
        shown = from_si(array, unit, kind) if kind in KINDS else array
        return Quantity(shown.tolist() if np.ndim(shown) else float(shown), unit)


def _clean_range(values, factor: float = 1.0):
    """A range's values (SI) rounded at 12 significant digits of its largest, in the typed unit (SI per
    typed unit ``factor``): ``start + i * step`` accumulates binary rounding (0.05 * 3 is
    0.15000000000000002), which the CSV's exact numbers would show."""
    import numpy as np

    typed = np.asarray(values, dtype=float) / factor
    largest = float(np.max(np.abs(typed)))
    if largest == 0.0 or not math.isfinite(largest):
        return np.asarray(values, dtype=float)
    rounded = np.round(typed, 12 - math.floor(math.log10(largest)))
    return rounded if factor == 1.0 else rounded * factor
