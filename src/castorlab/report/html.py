"""The report's HTML page: one self-contained file that opens with the summary table.

The figures are embedded as PNG (base64), each with its caption and links to its SVG and CSV; the
summary table shows every number to four digits and keeps the full value in ``data-value``, so
scripts can read the page as well as ``summary.csv``.
"""

from __future__ import annotations

import html
import math

from .data import ReportContext

__all__ = ["html_page"]


def _format(value: float) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return "n/a"
    return f"{value:.4g}"


def html_page(context: ReportContext, rows, figures) -> str:
    """The HTML page of the report.

    Parameters
    ----------
    context : ReportContext
        What the report is about (castor, vehicle, dataset notes).
    rows : sequence of SummaryRow
        The summary table, in order.
    figures : sequence of (FigureSpec, str)
        Each figure's spec and its PNG as base64 text, in order.

    Returns
    -------
    str
        The page (UTF-8 text).
    """
    from .. import __version__

    castor, vehicle = context.castor, context.vehicle
    table = "\n".join(f"<tr><td>{html.escape(r.quantity)}</td><td class='num' data-value='{r.value!r}'>"
                      f"{_format(r.value)}</td><td>{html.escape(r.unit)}</td>"
                      f"<td class='how'>{html.escape(r.how)}</td></tr>" for r in rows)
    shown = "\n".join(
        f"<figure id='{spec.name}'><img alt='{spec.name}' src='data:image/png;base64,{png}'/>"
        f"<figcaption><b>{spec.name}</b>: {html.escape(spec.caption)} "
        f"<a href='{spec.name}.svg'>SVG</a> · <a href='{spec.name}.csv'>data (CSV)</a></figcaption></figure>"
        for spec, png in figures)
    notes = ""
    for analysis in (context.rig, context.wheelchair):
        if analysis is not None and analysis.notes:
            notes += "".join(f"<li>{html.escape(n)}</li>" for n in analysis.notes)
    notes = f"<h2>Notes from the data</h2><ul>{notes}</ul>" if notes else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>castorlab report</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; }}
td, th {{ border-bottom: 1px solid #ddd; padding: 4px 8px; text-align: left; }}
td.num {{ text-align: right; font-family: monospace; }} td.how {{ color: #666; font-size: 0.85em; }}
figure {{ margin: 2em 0; }} img {{ max-width: 100%; }} figcaption {{ font-size: 0.9em; color: #444; }}
</style></head><body>
<h1>castorlab report</h1>
<p>castor: <code>{html.escape(repr(castor))}</code><br>vehicle: <code>{html.escape(vehicle.name or 'custom')}</code>
· castorlab {__version__} · SI units, angles in rad. Model: the quasi-static slanted-castor model of the spec
(massless castor, no lateral slip, frictionless swivel).</p>
<h2>Summary</h2>
<table id="summary"><tr><th>quantity</th><th>value</th><th>unit</th><th>how</th></tr>
{table}
</table>
{notes}
<h2>Figures</h2>
{shown}
</body></html>
"""
