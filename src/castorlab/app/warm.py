"""Warming the app's views at server start, so that the page's first request is as fast as the next.

A view's first call in a process imports what it needs (SciPy's optimizers, the vehicle model, the
shimmy and population modules) and fills the caches of castorlab and NumPy: half a second or more,
against tens of milliseconds for the next call. :func:`warm_up` makes the first call of each quick
view, on the page's defaults, in the order the page asks for them (the castor view first), and
imports what the population view needs (a second of work each time, which a warming call would
only compete with); the server runs it in a background thread once its socket listens, so that it
answers at once and the page, a second or two later, finds the views warm.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from . import api

__all__ = ["warm_up", "WARM_QUERIES", "WARM_IMPORTS"]

#: view of :mod:`castorlab.app.api` -> the query of its warming call (the page's defaults), in the page's order
WARM_QUERIES: dict[str, dict[str, str]] = {
    "castor_view": {},
    "chair_view": {},
    "margin_view": {},
    "chair_chart": {},
    "shimmy_view": {},
}
#: what the population view imports (its call is not made: it takes a second, and the page shows it last)
WARM_IMPORTS = ("castorlab.vehicle.population", "castorlab.report.population_figure")
# the calls, bound when this module loads (before a server starts it): a view of api replaced later, in
# a test, is never called by the warm-up
_CALLS: tuple[tuple[Callable[..., object], dict[str, str] | None], ...] = ((api.inputs_spec, None),) + tuple(
    (getattr(api, view), query) for view, query in WARM_QUERIES.items()
)

_DONE = threading.Event()
_LOCK = threading.Lock()


def warm_up() -> bool:
    """Call the quick views of :mod:`castorlab.app.api` once (:data:`WARM_QUERIES`) and import
    :data:`WARM_IMPORTS`, once per process.

    A failure is not this function's to report (the page's own request will show it): it is
    ignored, and the other views are still warmed.

    Returns
    -------
    bool
        True when this call warmed the views, False when they were warm already (or another thread
        is warming them).
    """
    if _DONE.is_set() or not _LOCK.acquire(blocking=False):
        return False
    try:
        import importlib

        for view, query in _CALLS:
            try:
                view() if query is None else view(dict(query))
            except Exception:
                pass
        for name in WARM_IMPORTS:
            importlib.import_module(name)
        _DONE.set()
        return True
    finally:
        _LOCK.release()
