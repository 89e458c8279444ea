"""What a part of the report is: :class:`FigureSpec` (a figure) and :class:`SummarySpec` (rows only).

They live apart from :mod:`castorlab.report.figures` so that a module of figures of its own
(:mod:`~castorlab.report.startup_figure`, :mod:`~castorlab.report.population_figure`) can define
specifications that :mod:`~castorlab.report.figures` then lists, without an import cycle.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .data import FigureData, ReportContext

__all__ = ["FigureSpec", "SummarySpec"]


def _always(context: ReportContext) -> bool:
    return True


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Parameters
    ----------
    name : str
        Stem of the figure's files (``<name>.png``, ``.svg``, ``.csv``); it starts with the
        figure's number, e.g. ``'fig3_height_vs_swivel'``.
    title : str
        What the figure shows, in one line: the heading of the figure in the page (after its
        number) and the progress messages.
    caption : str or callable
        Caption under the figure in the HTML page: what it shows and what to read from it; a
        callable ``caption(data) -> str`` when it depends on the data (measured points or not).
    compute : callable
        ``compute(context: ReportContext) -> FigureData``: the numbers behind the figure and its
        summary rows, from the public API.
    draw : callable
        ``draw(data: FigureData) -> matplotlib.figure.Figure``.
    applies : callable, optional
        ``applies(context) -> bool``: whether the report has this figure (default: always).
    cost : float, s, optional
        Rough time to compute it, to start the slow ones first when they are made in parallel
        (default 0.3).
    draw_cost : float, s, optional
        Rough time to draw it and save its files, for the same in the drawing step (default: ``cost``);
        the drawing workers end together only if the slow figures go first.
    jobs : callable, optional
        ``jobs(context) -> dict of key -> callable()``: independent parts of ``compute`` (e.g. one
        simulation each) that the report may run in parallel before it; their results reach
        ``compute`` as ``context.prepared[name][key]``. None (default): no parts.

    Attributes
    ----------
    number : str
        The part of ``name`` before the first underscore (``'fig3'``).
    heading : str
        The figure's heading in the page, e.g. ``'Figure 3: Height of the mount point D ...'``.
    """

    name: str
    title: str
    caption: str | Callable[[Any], str]  # each figure's caption reads its own FigureData subclass
    compute: Callable[[ReportContext], FigureData]
    draw: Callable
    applies: Callable[[ReportContext], bool] = _always
    cost: float = 0.3
    jobs: Callable | None = None
    draw_cost: float | None = None

    @property
    def number(self) -> str:
        """The figure's number, the part of its name before the first underscore."""
        return self.name.partition("_")[0]

    @property
    def heading(self) -> str:
        """The heading of the figure in the page: its number and title."""
        return f"Figure {self.number[3:]}: {self.title[:1].upper()}{self.title[1:]}"

    def caption_for(self, data: FigureData) -> str:
        """The caption under the figure.

        Parameters
        ----------
        data : FigureData
            What :attr:`compute` returned.

        Returns
        -------
        str
            The caption: what the figure shows and what to read from it.
        """
        return self.caption(data) if callable(self.caption) else self.caption

    def csv_tables(self, data: FigureData) -> dict:
        """The CSV tables of the figure: file stem -> columns.

        Parameters
        ----------
        data : FigureData
            What :attr:`compute` returned.

        Returns
        -------
        dict of str to mapping of str to ndarray
            ``name`` -> the main table, ``<number>_<key>`` -> each extra table (SI units).
        """
        return {self.name: data.table, **{f"{self.number}_{key}": table for key, table in data.extra_tables.items()}}


@dataclass(frozen=True)
class SummarySpec:
    """Summary rows that have no figure of their own.

    Parameters
    ----------
    name : str
        What the rows are about (progress messages).
    title : str
        One line on what they show.
    compute : callable
        ``compute(context: ReportContext) -> tuple of SummaryRow``.
    applies : callable, optional
        ``applies(context) -> bool`` (default: always).
    cost : float, s, optional
        Rough time to compute (default 0.05).
    """

    name: str
    title: str
    compute: Callable[[ReportContext], tuple]
    applies: Callable[[ReportContext], bool] = _always
    cost: float = 0.05
