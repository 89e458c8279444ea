"""The main job, ``castorlab report``: compute every section, then draw and write the files.

:func:`report_data` gathers the context (:func:`~castorlab.report.data.report_context`) and runs
each section's ``compute`` (:data:`~castorlab.report.figures.SECTIONS`); :func:`write_report` draws
each figure, saves it as PNG and SVG with its CSV tables, and writes ``summary.csv`` and one HTML
file with the figures embedded and the summary table first. The summary is also in ``summary.csv``
so that scripts (and the end-to-end test) can check it against the API.
"""

from __future__ import annotations

import base64
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..castor.design import Castor
from ..vehicle.model import Vehicle
from .data import ReportContext, report_context
from .figures import SECTIONS, FigureSpec
from .html import html_page

__all__ = ["ReportData", "report_data", "compute_report", "write_report", "write_csv", "write_summary"]


@dataclass(frozen=True, eq=False)
class ReportData:
    """Everything the report shows, computed.

    Parameters
    ----------
    context : ReportContext
        What the report is about.
    figures : tuple of (FigureSpec, FigureData)
        Each figure that applies, with what its ``compute`` returned, in order.
    rows : tuple of SummaryRow
        The summary table: the rows of every section, in order.
    """

    context: ReportContext
    figures: tuple
    rows: tuple


def compute_report(context: ReportContext, *, sections=SECTIONS, say=None) -> ReportData:
    """Run the ``compute`` of every section that applies to ``context``.

    Parameters
    ----------
    context : ReportContext
        Castor, vehicle, handle and analyzed datasets.
    sections : sequence of FigureSpec or SummarySpec, optional
        The sections, in the order of the summary (default: the report's
        :data:`~castorlab.report.figures.SECTIONS`).
    say : callable, optional
        Called with a short message before each section (progress).

    Returns
    -------
    ReportData
        The figures' data and the summary rows.
    """
    say = say or (lambda message: None)
    figures, rows = [], []
    for section in sections:
        if not section.applies(context):
            continue
        say(f"{section.name}: {section.title}")
        result = section.compute(context)
        if isinstance(section, FigureSpec):
            figures.append((section, result))
            rows.extend(result.rows)
        else:
            rows.extend(result)
    return ReportData(context=context, figures=tuple(figures), rows=tuple(rows))


def report_data(castor: Castor, vehicle: Vehicle, data=None, *, handle: str = "side-bar", say=None) -> ReportData:
    """Compute the report's figures' data and summary from the API.

    Parameters
    ----------
    castor : Castor
        A single castor design (its cant is swept over :data:`~castorlab.report.data.REPORT_CANTS`).
    vehicle : Vehicle
        The vehicle for figures 5 and 6.
    data : path-like, optional
        A dataset folder, or a folder of dataset folders (castor-rig and/or wheelchair).
    handle : str, optional
        The side push handle (default ``"side-bar"``).
    say : callable, optional
        Called with a short message before each step (progress).

    Returns
    -------
    ReportData
        The figures' data and the summary rows.
    """
    context = report_context(castor, vehicle, data, handle=handle, say=say)
    return compute_report(context, say=say)


def write_csv(path, table) -> None:
    """Write named columns as CSV: numbers at full precision, text in double quotes.

    Parameters
    ----------
    path : path-like
        The file.
    table : mapping of str to array_like
        Column name -> equal-length values (SI units).
    """
    names = list(table)
    columns = [np.asarray(table[n]) for n in names]
    with Path(path).open("w") as stream:
        stream.write(",".join(names) + "\n")
        for row in zip(*columns):
            stream.write(",".join(repr(float(v)) if not isinstance(v, str) else f'"{v}"' for v in
                                  (x.item() if hasattr(x, "item") else x for x in row)) + "\n")


def write_summary(path, rows) -> None:
    """Write the summary table as CSV with the columns quantity, value, unit, how.

    Parameters
    ----------
    path : path-like
        The file.
    rows : sequence of SummaryRow
        The rows, in order; values are written at full precision.
    """
    with Path(path).open("w") as stream:
        stream.write("quantity,value,unit,how\n")
        for row in rows:
            stream.write(f'"{row.quantity}",{row.value!r},"{row.unit}","{row.how}"\n')


def write_report(report: ReportData, out, *, say=None) -> Path:
    """Draw the figures and write ``report.html``, the PNG/SVG figures and their CSVs into ``out``.

    Parameters
    ----------
    report : ReportData
        From :func:`report_data`.
    out : path-like
        Output folder (created).
    say : callable, optional
        Progress messages.

    Returns
    -------
    pathlib.Path
        The HTML file.
    """
    say = say or (lambda message: None)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    embedded = []
    for spec, data in report.figures:
        say(f"drawing {spec.name} (PNG, SVG, CSV)")
        figure = spec.draw(data)
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=110)
        (out / f"{spec.name}.png").write_bytes(buffer.getvalue())
        figure.savefig(out / f"{spec.name}.svg")
        embedded.append((spec, base64.b64encode(buffer.getvalue()).decode("ascii")))
        for stem, table in spec.csv_tables(data).items():
            write_csv(out / f"{stem}.csv", table)
    write_summary(out / "summary.csv", report.rows)
    path = out / "report.html"
    path.write_text(html_page(report.context, report.rows, embedded))
    return path
