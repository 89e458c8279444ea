"""``castorlab app``: the castor and wheelchair designer in the browser.

A small standard-library web server (:mod:`castorlab.app.server`) serves one page whose script asks
a JSON API for what castorlab's core computes (:mod:`castorlab.app.api`); simulations and the report
run as jobs that show progress and can be cancelled (:mod:`castorlab.app.jobs`). The page loads
nothing from outside the app: plotly.js is vendored in ``castorlab/app/static``. The core never
imports this package.

- :mod:`~castorlab.app.guard`: who may ask the app (loopback addresses, the request's host, site and origin).
- :mod:`~castorlab.app.query`: the page's inputs, how their text is read, and the chair it describes.
- :mod:`~castorlab.app.castor_views`: one castor's loads over the swivel circle, its shimmy chart and margin.
- :mod:`~castorlab.app.chair_views`: the design answer, its design chart and the robust design.
- :mod:`~castorlab.app.uploads`: design files uploaded to the app, read with the project's readers.
- :mod:`~castorlab.app.warm`: the views warmed at server start, so the first request is as fast as the next.
"""

from __future__ import annotations

__all__ = ["make_server", "serve"]


def __getattr__(name):
    if name in __all__:
        from . import server

        return getattr(server, name)
    raise AttributeError(f"module 'castorlab.app' has no attribute {name!r}")
