"""What the report computes with, and what each of its parts hands back, as typed objects.

- :class:`ReportContext`: the castor, the vehicle, the handle and the analyzed datasets, shared by
  every figure (:func:`report_context` builds it, reading the datasets given with ``--data``).
- :class:`SummaryRow`: one line of the summary table (quantity, value, unit, how it was obtained).
- :class:`FigureData`: what a figure's ``compute`` returns, its CSV tables and summary rows;
  figures that draw more than their table extend it (see :mod:`castorlab.report.figures`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Mapping

import numpy as np

from ..castor.design import Castor
from ..errors import DataError
from ..vehicle.model import Vehicle

__all__ = ["REPORT_CANTS", "DEFAULT_ROLLING_RESISTANCE", "SWIVEL_DEGREES", "SummaryRow", "ReportContext",
           "FigureData", "MeasuredPoints", "report_context", "find_datasets"]

#: rad: the cants of the published experiments, swept in the castor figures
REPORT_CANTS = (0.0, 0.05, 0.1, 0.15, 0.2)
#: the published mean rolling-resistance coefficient (spec section 7), used without rig data
DEFAULT_ROLLING_RESISTANCE = 0.025
#: deg: swivel angles of the castor figures, a full turn in 1-degree steps
SWIVEL_DEGREES = np.linspace(-180, 180, 361)


@dataclass(frozen=True)
class SummaryRow:
    """One row of the summary table.

    Parameters
    ----------
    quantity : str
        What the number is, with the conditions it holds for.
    value : float
        The number, in ``unit`` (stored as a Python float, NaN when unavailable).
    unit : str
        SI unit (``'1'`` for dimensionless).
    how : str
        How it was obtained: the API function and, where there is one, the published value.
    """

    quantity: str
    value: float
    unit: str
    how: str

    def __post_init__(self):
        object.__setattr__(self, "value", float(self.value))


@dataclass(frozen=True)
class MeasuredPoints:
    """Measured means with their spread, drawn over a model curve.

    Parameters
    ----------
    x : ndarray
        Abscissa (the unit of the figure's x axis).
    y : ndarray
        Measured means, in the unit of the figure's y axis.
    spread : ndarray
        Standard deviation of each mean's samples (drawn as error bars), in the unit of ``y``.
    """

    x: np.ndarray
    y: np.ndarray
    spread: np.ndarray


@dataclass(frozen=True, eq=False)
class FigureData:
    """What a figure's ``compute`` returns.

    Parameters
    ----------
    table : mapping of str to ndarray
        The columns behind the figure (SI units), written as ``<figure name>.csv``.
    rows : tuple of SummaryRow, optional
        The figure's lines of the summary table, in order.
    extra_tables : mapping of str to mapping of str to ndarray, optional
        Further CSV tables, key -> columns (SI units), written as ``<figure number>_<key>.csv``
        (e.g. ``fig3_neutral.csv``).
    """

    table: Mapping[str, np.ndarray]
    rows: tuple = ()
    extra_tables: Mapping[str, Mapping[str, np.ndarray]] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class ReportContext:
    """Everything the figures are computed from.

    Parameters
    ----------
    castor : Castor
        A single castor design; its cant is swept over ``cants``.
    vehicle : Vehicle
        The vehicle of the design chart, the turns and the simulated runs.
    handle : str, optional
        The side push handle (default ``"side-bar"``).
    rig : castorlab.trials.analysis.RigAnalysis, optional
        Analysis of a castor-rig dataset: measured points and the rolling-resistance coefficient.
    wheelchair : castorlab.trials.analysis.WheelchairAnalysis, optional
        Analysis of a wheelchair dataset (figure 7).
    cants : tuple of float, rad, optional
        Cants swept in the castor figures (default :data:`REPORT_CANTS`).

    Attributes
    ----------
    rolling_resistance : float
        f_r of the model curves: the rig's weight-corrected coefficient, else
        :data:`DEFAULT_ROLLING_RESISTANCE`.
    chair : castorlab.report.vehicle_api.ChairCases
        The vehicle with a vertical axis and with the designed cant (computed on first use, once).
    """

    castor: Castor
    vehicle: Vehicle
    handle: str = "side-bar"
    rig: object = None
    wheelchair: object = None
    cants: tuple = REPORT_CANTS

    def __post_init__(self):
        if self.castor.shape != ():
            raise DataError("the report takes one castor design (no arrays)")

    @property
    def rolling_resistance(self) -> float:
        """f_r of the model curves (dimensionless)."""
        return self.rig.model_rolling_resistance if self.rig is not None else DEFAULT_ROLLING_RESISTANCE

    @cached_property
    def chair(self):
        """The vertical and the canted chair (:class:`~castorlab.report.vehicle_api.ChairCases`)."""
        from .vehicle_api import chair_cases

        return chair_cases(self.vehicle, self.handle)


def find_datasets(directory) -> list[Path]:
    """Dataset folders in ``directory``: itself if it has a manifest, else its subfolders that do.

    Parameters
    ----------
    directory : path-like
        A dataset folder, or a folder of dataset folders.

    Returns
    -------
    list of pathlib.Path
        The dataset folders, sorted by name.
    """
    directory = Path(directory)
    if (directory / "manifest.toml").exists():
        return [directory]
    if not directory.is_dir():
        raise DataError(f"{directory}: not a folder")
    found = sorted(p for p in directory.iterdir() if (p / "manifest.toml").exists())
    if not found:
        raise DataError(f"{directory}: no manifest.toml here or in its subfolders")
    return found


def report_context(castor: Castor, vehicle: Vehicle, data=None, *, handle: str = "side-bar",
                   say=None) -> ReportContext:
    """Read and analyze the datasets, if any, and gather what the figures need.

    Parameters
    ----------
    castor : Castor
        A single castor design.
    vehicle : Vehicle
        The vehicle.
    data : path-like, optional
        A dataset folder, or a folder of dataset folders (castor-rig and/or wheelchair).
    handle : str, optional
        The side push handle (default ``"side-bar"``).
    say : callable, optional
        Called with a short message before each dataset is read (progress).

    Returns
    -------
    ReportContext
        The context, with the rig and wheelchair analyses when the data has them.
    """
    from ..trials.analysis import analyze
    from ..trials.io import read_dataset

    say = say or (lambda message: None)
    rig = wheelchair = None
    if data is not None:
        for folder in find_datasets(data):
            say(f"reading and analyzing {folder}")
            dataset = read_dataset(folder)
            if dataset.kind == "castor-rig":
                rig = analyze(dataset)
            else:
                wheelchair = analyze(dataset)
    return ReportContext(castor=castor, vehicle=vehicle, handle=handle, rig=rig, wheelchair=wheelchair)

