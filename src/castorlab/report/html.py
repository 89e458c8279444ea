"""The report's HTML page: one self-contained file that opens with the designer's answer.

The page opens with the answer in one sentence (:func:`castorlab.report.words.tilt_sentence`),
then the designed chair's shimmy answer (:func:`shimmy_section`: its margin on the tire, the
verdict there and every unstable mode, the sentences ``castorlab design`` and the app print), then
the summary table in three parts: what the designed cant does on this chair beside the same
chair with a vertical axis, what the measured data show, and the checks of the model (the
paper's numbers first). A glossary defines every symbol. The figures follow, each as inline SVG
(so the page is one file that can be e-mailed) with a caption that says what to read from it and
links, relative to the page, to its SVG and CSV files (and its PNG, when written). Every number is
shown in the designer's units (angles in deg and rad, small lengths in mm) and kept at full
precision, in SI units, in ``data-value`` (and ``data-vertical``), so that scripts can read the page
as well as ``summary.csv``.
"""

from __future__ import annotations

import html
import math
import re

from ..study.words import ANGLE_NOISE
from .data import PARTS, ReportContext
from .words import GLOSSARY, NO_UNIT, angle_text, number_text

__all__ = ["html_page", "value_text", "inline_svg", "answer_sentence", "shimmy_section", "PART_TITLES"]

#: part of the summary -> its heading in the page
PART_TITLES = {
    "design": "What the designed cant does on this chair",
    "data": "What the measured data show",
    "check": "Checks of the model (the paper's numbers first)",
}


def value_text(value: float, unit: str, floor: float = 0.0) -> str:
    """A summary value in the designer's units: angles in deg and rad, lengths below 1 m in mm.

    Parameters
    ----------
    value : float
        The value in SI units (``unit``).
    unit : str
        Its unit, as in :class:`~castorlab.report.data.SummaryRow`.
    floor : float, optional
        In ``unit``: a nonzero magnitude below it shows as ``"< floor"`` (the row's
        :attr:`~castorlab.report.data.SummaryRow.floor`; default 0, none).

    Returns
    -------
    str
        E.g. ``"5.14 deg (0.0898 rad)"``, ``"9.98 mm"``, ``"4.56 N"``, ``"n/a"`` for NaN,
        ``"< 1e-06 N m"`` below a floor of 1e-6; a magnitude below 1e-9 (numerical noise far below
        the model's precision) shows as 0.
    """
    value = float(value)
    if not math.isfinite(value):
        return "n/a"
    if unit != NO_UNIT and abs(value) < ANGLE_NOISE:
        value = 0.0
    if 0.0 < abs(value) < floor:
        return f"< {value_text(floor, unit)}"
    if unit == "rad":
        return angle_text(value)
    if unit == "m" and abs(value) < 1.0:
        return f"{number_text(1000 * value, 3)} mm"
    if unit == NO_UNIT:
        return number_text(value, 4)
    return f"{number_text(value, 4)} {unit}"


def answer_sentence(context: ReportContext) -> str:
    """The designer's answer for the report's chair, in one sentence.

    Parameters
    ----------
    context : ReportContext
        The chair, its castor and handle (the designed cant is computed on first use).

    Returns
    -------
    str
        E.g. ``"Tilt the top of the swivel axis 5.14 deg (0.0898 rad) to the right, toward the
        caregiver at the right side bar, to cancel the twist of the push."``
    """
    return context.chair.answer.sentence  # the study's answer, as the command line and the app say it


def shimmy_section(context: ReportContext) -> str:
    """The designed chair's shimmy answer as a section of the page: margin, verdict, modes, tire.

    Parameters
    ----------
    context : ReportContext
        The chair; its shimmy answer is ``context.shimmy`` (the study's, as ``castorlab design``
        and the app say it).

    Returns
    -------
    str
        A ``<section id="shimmy">``: the margin (``#shimmy-margin``), the verdict on the tire
        (``#shimmy-verdict``), every unstable mode (``#unstable-modes``, one item each) and the tire,
        swivel inertia and damping with where the tire's numbers come from (``#shimmy-conditions``).
    """
    answer = context.shimmy
    modes = "".join(f"<li>{html.escape(text)}</li>" for text in answer.mode_sentences)
    return (
        f"<section id='shimmy'><h2>Shimmy and the other unstable modes</h2>\n"
        f"<p class='margin' id='shimmy-margin'>{html.escape(answer.margin_sentence)}</p>\n"
        f"<p id='shimmy-verdict'>{html.escape(answer.verdict)}</p>\n"
        f"<ul id='unstable-modes'>{modes}</ul>\n"
        f"<p class='context' id='shimmy-conditions'>{html.escape(answer.conditions)} Where the tire's numbers come "
        f"from: {html.escape(answer.tire_basis.rstrip('.'))}.</p></section>"
    )


def inline_svg(svg: str, title: str, prefix: str = "") -> str:
    """Matplotlib's SVG file made into an element of the page.

    The XML declaration, document type and metadata go; the size becomes responsive (as wide as
    the page allows, never wider than drawn) and the picture gets an accessible name. Every
    ``id`` and every reference to one gets ``prefix``, so that figures inlined in one page never
    share an identifier (matplotlib names its glyphs and groups alike in every file).

    Parameters
    ----------
    svg : str
        The SVG file's text.
    title : str
        What the figure shows (the accessible name).
    prefix : str, optional
        Prefix of the identifiers (e.g. ``"fig3-"``).

    Returns
    -------
    str
        An ``<svg>`` element.
    """
    start = svg.index("<svg")
    body = re.sub(r"<metadata>.*?</metadata>", "", svg[start:], count=1, flags=re.S)
    if prefix:
        body = re.sub(r'(\sid=")', r"\g<1>" + prefix, body)
        body = re.sub(r'(href="#|url\(#)', r"\g<1>" + prefix, body)
    head_end = body.index(">")
    head = body[:head_end]
    width = re.search(r'\swidth="([\d.]+)pt"', head)
    head = re.sub(r'\s(width|height)="[^"]*"', "", head)
    style = f"max-width:{float(width.group(1)):.0f}pt;width:100%;height:auto" if width else "width:100%;height:auto"
    head += f' style="{style}" role="img" aria-label="{html.escape(title, quote=True)}"'
    return head + body[head_end:]


def _castor_text(castor) -> str:
    """The castor's geometry in the designer's units (its own cant is what the report designs)."""
    return (
        f"{castor.name or 'castor'}, wheel radius {1000 * float(castor.wheel_radius):.4g} mm, stem length "
        f"{1000 * float(castor.stem_length):.4g} mm, trail {1000 * float(castor.trail):.4g} mm, lateral trail "
        f"{1000 * float(castor.lateral_trail):.4g} mm, rake {angle_text(float(castor.rake))}, bank "
        f"{angle_text(float(castor.bank))}"
    )


def _row(row) -> str:
    vertical = (
        f"<td class='num vertical' data-vertical='{row.vertical!r}'>{html.escape(value_text(row.vertical, row.unit, row.floor))}</td>"
        if math.isfinite(row.vertical)
        else "<td class='num vertical'></td>"
    )
    return (
        f"<tr><td>{html.escape(row.quantity)}</td><td class='num' data-value='{row.value!r}' "
        f"data-unit='{html.escape(row.unit, quote=True)}'>{html.escape(value_text(row.value, row.unit, row.floor))}</td>"
        f"{vertical}<td class='how'>{html.escape(row.how)}</td></tr>"
    )


def _figure(spec, caption: str, svg: str, png: bool) -> str:
    """A figure of the page: its heading, the inline SVG, the caption and the links to its files."""
    files = (
        f"<a href='{spec.name}.png'>PNG</a> · " if png else ""
    ) + f"<a href='{spec.name}.svg'>SVG</a> · <a href='{spec.name}.csv'>data (CSV)</a>"
    return (
        f"<figure id='{spec.name}'><h3>{html.escape(spec.heading)}</h3>\n"
        f"{inline_svg(svg, spec.title, spec.number + '-')}\n"
        f"<figcaption>{html.escape(caption)} Files: {files}</figcaption></figure>"
    )


def html_page(context: ReportContext, rows, figures, *, png: bool = False) -> str:
    """The HTML page of the report.

    Parameters
    ----------
    context : ReportContext
        What the report is about (castor, vehicle, handle, dataset notes).
    rows : sequence of SummaryRow
        The summary table (shown by part, each part in the given order).
    figures : sequence of (FigureSpec, str, str)
        Each figure's spec, its caption and its SVG text, in order.
    png : bool, optional
        Whether each figure's PNG file was written beside the page (a link to it; default False).

    Returns
    -------
    str
        The page (UTF-8 text).
    """
    from .. import __version__

    castor, vehicle = context.castor, context.vehicle
    parts = []
    for part in PARTS:
        chosen = [r for r in rows if r.part == part]
        if not chosen:
            continue
        columns = ("designed cant", "with a vertical axis") if part == "design" else ("value", "")
        parts.append(
            f"<tr class='part'><th colspan='4'>{html.escape(PART_TITLES[part])}</th></tr>\n"
            f"<tr class='columns'><th>quantity</th><th class='num'>{columns[0]}</th>"
            f"<th class='num'>{columns[1]}</th><th>how</th></tr>\n" + "\n".join(_row(r) for r in chosen)
        )
    table = "\n".join(parts)
    shown = "\n".join(_figure(spec, caption, svg, png) for spec, caption, svg in figures)
    notes = ""
    for analysis in (context.rig, context.wheelchair):
        if analysis is not None and analysis.notes:
            notes += "".join(f"<li>{html.escape(n)}</li>" for n in analysis.notes)
    notes = f"<h2>Notes from the data</h2><ul>{notes}</ul>" if notes else ""
    glossary = "\n".join(
        f"<dt>{html.escape(term)}</dt><dd>{html.escape(meaning)}</dd>" for term, meaning in GLOSSARY.items()
    )
    assert context.handle is not None, "ReportContext chooses the handle when none is given"
    handle = vehicle.handle(context.handle)
    castors = ", ".join(
        f"{m.name or i} at x = {float(m.x):.3g} m, y = {float(m.y):.3g} m" for i, m in enumerate(vehicle.castors)
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>castorlab report: {html.escape(vehicle.name or "custom chair")}</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 1.5em auto; padding: 0 1em; color: #222; }}
h1 {{ font-size: 1.5em; margin-bottom: 0.3em; }}
p.answer {{ font-size: 1.35em; font-weight: 600; background: #eef6ee; border-left: 6px solid #2a7a2a;
           padding: 0.6em 0.9em; margin: 0.6em 0; }}
p.context {{ color: #555; font-size: 0.9em; }}
p.margin {{ font-size: 1.1em; font-weight: 600; background: #f4f1e8; border-left: 6px solid #a8741a;
           padding: 0.5em 0.9em; margin: 0.6em 0; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; }}
td, th {{ border-bottom: 1px solid #ddd; padding: 4px 8px; text-align: left; vertical-align: top; }}
tr.part th {{ background: #f3f3f3; border-top: 2px solid #bbb; font-size: 1.1em; }}
tr.columns th {{ color: #555; font-weight: normal; font-size: 0.85em; }} th.num {{ text-align: right; }}
td.num {{ text-align: right; font-family: monospace; white-space: nowrap; }} td.vertical {{ color: #666; }}
td.how {{ color: #666; font-size: 0.85em; }}
dl {{ display: grid; grid-template-columns: max-content 1fr; gap: 2px 1em; font-size: 0.9em; }}
dt {{ font-weight: 600; font-family: monospace; }} dd {{ margin: 0; }}
figure {{ margin: 2em 0; }} figcaption {{ font-size: 0.9em; color: #444; max-width: 900px; }}
</style></head><body>
<h1>castorlab report: {html.escape(vehicle.name or "custom chair")}, pushed at the {html.escape(context.handle.replace("-", " "))}</h1>
<p class="answer" id="answer">{html.escape(answer_sentence(context))}</p>
<p class="context">Castor on the chair: {html.escape(_castor_text(castor))}; {html.escape(castors)}.
Handle {html.escape(context.handle)} at x = {float(handle.x):.3g} m, y = {float(handle.y):.3g} m
({"left" if float(handle.y) > 0 else "right"} of the centerline), {float(handle.z):.3g} m up.
castorlab {__version__}; the quasi-static slanted-castor model (massless castor, no lateral slip, frictionless
swivel). The numbers at full precision, in SI units: <a href="summary.csv">summary.csv</a>.</p>
{shimmy_section(context)}
<table id="summary">
{table}
</table>
{notes}
<h2>Glossary</h2>
<dl id="glossary">
{glossary}
</dl>
<h2>Figures</h2>
{shown}
</body></html>
"""
