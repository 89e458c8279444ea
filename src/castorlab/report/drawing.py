"""A report figure drawn once: laid out and rendered as SVG by one renderer, and as PNG on request.

:func:`drawn_svg` draws a figure (a spec's ``draw``), lays it out and renders it as SVG with one
renderer (:func:`figure_svg`); :func:`figure_png` renders the same laid-out figure as PNG. The
report's page inlines the SVG, so a PNG is work that only a reader who wants a picture to paste
elsewhere needs (``castorlab report --png``).

Why one renderer: Matplotlib's ``savefig`` lays a figure out with a throwaway renderer and then draws
it with another, so every text is measured twice (text layout is the costliest part of drawing); the
constrained layout here measures with the renderer that draws, whose caches then hold every text.
The layout is made in the SVG's units (points), as ``savefig(format="svg")`` makes it.

The SVG's text is ``<text>`` (``svg.fonttype`` none), not glyph outlines; its identifiers are salted
with the figure's name (``svg.hashsalt``), so that several figures inlined in one page never share
one and the files are the same from run to run. The titles of 2-D axes sit at the top of their axes
without a search for what may stand above them, unless the laid-out figure has tick labels, a label
or an offset text there (it is then drawn again with Matplotlib's placement).
"""

from __future__ import annotations

import io
from contextlib import contextmanager
from functools import cache
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

__all__ = ["drawn_svg", "figure_svg", "figure_png", "prepare_drawing", "PNG_DPI", "PNG_COMPRESSION"]

#: dots per inch of the PNG files
PNG_DPI = 100
#: zlib level of the PNG files: 3 makes them 3 % larger than the default 6 in a third less time
PNG_COMPRESSION = 3

# 2-D axes made under these settings put their titles at their top (plus the usual pad) instead of
# searching, at every layout pass and draw, for tick labels or an offset text above the axes (a tenth
# of the drawing time); where the laid-out figure has any such thing, it is drawn again without them
_TITLES_AT_THE_TOP: dict[RcKeyType, Any] = {"axes.titley": 1.0}
#: what the SVG files leave out, so that they are the same from run to run
_SVG_METADATA = {"Date": None, "Creator": None}


def drawn_svg(draw, salt: str):
    """Draw a report figure with ``draw()``, lay it out and render it as SVG; return the figure and the text.

    Parameters
    ----------
    draw : callable
        ``draw() -> matplotlib.figure.Figure``; called again, with Matplotlib's placement of the
        titles, if the laid-out figure has something above an axes where its title would stand.
    salt : str
        Salt of the SVG's identifiers (the figure's name): figures inlined in one page never share
        one, and the text is the same from run to run.

    Returns
    -------
    (matplotlib.figure.Figure, str)
        The laid-out figure (save a PNG of it with :func:`figure_png`) and the SVG file's text.
    """
    import matplotlib

    with matplotlib.rc_context({"svg.hashsalt": salt, "svg.fonttype": "none"}):
        with matplotlib.rc_context(_TITLES_AT_THE_TOP):
            figure = draw()
        text = figure_svg(figure, redraw_if=_above_an_axes)
        if text is None:  # something stands where a title is: let Matplotlib place the titles
            figure = draw()
            text = figure_svg(figure)
    assert text is not None, "without redraw_if the SVG is always drawn"
    # Matplotlib names only the font of a math text (the 10^n of a log axis): give it the fallback too
    return figure, text.replace("font-family: 'DejaVu Sans'\"", "font-family: 'DejaVu Sans', sans-serif\"")


def figure_svg(figure, *, redraw_if=None) -> str | None:
    """Lay ``figure`` out and draw it as SVG, with one renderer for both.

    The figure keeps the layout (its layout engine is then ``"none"``), so that a PNG saved after
    it shows the same figure.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure, drawn but not yet laid out.
    redraw_if : callable, optional
        ``redraw_if(figure) -> bool``, asked once the figure is laid out; True: it is not drawn and
        None is returned (the caller draws the figure again another way).

    Returns
    -------
    str or None
        The SVG file's text (None as ``redraw_if`` asked).
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    with _one_renderer(figure) as (renderer, stream):
        engine = figure.get_layout_engine()
        laid_out = engine is not None and not isinstance(engine, PlaceHolderLayoutEngine)
        if laid_out:
            engine.execute(figure)  # the layout's texts are measured by the renderer that draws them
            figure.set_layout_engine("none")
            if redraw_if is not None and redraw_if(figure):  # the layout has placed the ticks
                return None
        figure.draw(renderer)
        if not laid_out and redraw_if is not None and redraw_if(figure):  # the drawing has
            return None
        renderer.finalize()
        return stream.getvalue()


@cache
def _canvas_class():
    from matplotlib.backends.backend_svg import FigureCanvasSVG

    class OneRendererCanvas(FigureCanvasSVG):
        """An SVG canvas whose renderer is the one that draws: the layout engine asks it for one."""

        renderer = None

        def get_renderer(self):
            return self.renderer

    return OneRendererCanvas


@contextmanager
def _one_renderer(figure):
    """The SVG renderer of ``figure``, set as its canvas's renderer, as ``savefig(format="svg")`` makes it
    (72 units per inch, images at the figure's dpi); the figure's dpi and canvas are restored after."""
    from matplotlib.backends.backend_mixed import MixedModeRenderer
    from matplotlib.backends.backend_svg import RendererSVG

    dpi, canvas = figure.dpi, figure.canvas
    stream = io.StringIO()
    width, height = figure.get_size_inches()
    try:
        figure.dpi = 72
        renderer = MixedModeRenderer(
            figure,
            width,
            height,
            dpi,
            RendererSVG(72 * width, 72 * height, stream, image_dpi=dpi, metadata=_SVG_METADATA),
        )
        drawing = _canvas_class()(figure)
        drawing.renderer = renderer
        drawing._is_saving = True  # what savefig says while it draws (animated artists are drawn too)
        yield renderer, stream
    finally:
        figure.dpi = dpi
        figure.set_canvas(canvas)


def figure_png(figure) -> bytes:
    """A laid-out figure (from :func:`drawn_svg` or :func:`figure_svg`) as PNG, at :data:`PNG_DPI`.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    bytes
        The PNG file.
    """
    png = io.BytesIO()
    figure.savefig(
        png, format="png", dpi=PNG_DPI, metadata={"Software": None}, pil_kwargs={"compress_level": PNG_COMPRESSION}
    )
    return png.getvalue()


def _above_an_axes(figure) -> bool:
    """Whether a laid-out figure has, on some 2-D axes, tick labels, a label or an offset text at the top."""
    every = list(figure.axes)
    every += [child for ax in figure.axes for child in ax.child_axes]
    for ax in every:
        if ax.name == "3d":
            continue
        offset = ax.yaxis.get_offset_text()
        if (
            ax.xaxis.get_ticks_position() in ("top", "unknown")
            or ax.xaxis.get_label_position() == "top"
            or (offset.get_visible() and offset.get_text())
        ):
            return True
    return False


_WARM: list[bool] = []


def prepare_drawing() -> None:
    """Import what drawing needs and load its fonts, once per process.

    The report calls it in the parent process while the computing workers run, so that the drawing
    workers it forks later find it done.
    """
    if _WARM:
        return
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.backends.backend_agg
    import mpl_toolkits.mplot3d  # noqa: F401
    from matplotlib.figure import Figure

    # one tiny drawing loads the fonts and fills the caches that every worker would otherwise fill again
    small = Figure(figsize=(1, 1), layout="constrained")
    small.add_subplot().set_title("F_t 0.1 deg", fontsize=10)
    small.text(0.5, 0.2, "w", fontsize=11, fontweight="bold")
    figure_svg(small)
    _WARM.append(True)
