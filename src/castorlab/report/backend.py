"""Matplotlib, imported only when a figure is drawn, with a clear error where it is missing."""

from __future__ import annotations

from ..errors import MissingDependencyError

__all__ = ["require_matplotlib"]


def require_matplotlib():
    """Import Matplotlib's Figure class, or raise a clear error naming the install step.

    Matplotlib is set to its non-interactive Agg backend unless one is chosen already.

    Returns
    -------
    type
        :class:`matplotlib.figure.Figure`.
    """
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib.figure import Figure
    except ImportError:
        raise MissingDependencyError("matplotlib", None, "drawing figures") from None
    return Figure
