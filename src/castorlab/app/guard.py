"""Who may ask the app: loopback addresses, the request's ``Host``, its site and its origin.

The app's server (:mod:`castorlab.app.server`) is reachable from every web page the user's browser
opens. Bound to a loopback address, it answers only requests whose ``Host`` names this computer
(:func:`host_is_loopback`: a page of another site that renames itself, DNS rebinding, is refused),
and its API answers only the app's own page (:func:`same_origin`). These are the tests, as
functions of the request's header values.
"""

from __future__ import annotations

import ipaddress

__all__ = ["is_loopback", "host_is_loopback", "same_origin"]

#: what a request for the API may say about where it comes from (absent: not a browser's fetch)
_SAME_SITE = frozenset({"same-origin", "none"})


def is_loopback(address: str) -> bool:
    """Whether ``address`` (an IP address as text, or ``localhost``) is this computer only.

    Parameters
    ----------
    address : str
        An address as a socket reports it (``127.0.0.1``, ``::1``, ``::ffff:127.0.0.1``) or a host
        name from a request's ``Host`` header (only ``localhost`` counts as a name).

    Returns
    -------
    bool
        True for ``localhost`` (any case) and for every loopback address (127.0.0.0/8, ::1,
        IPv4-mapped 127.x); False for names, other addresses and text that is neither.
    """
    text = address.strip().strip("[]").split("%", 1)[0]
    if text.lower() == "localhost":
        return True
    try:
        ip = ipaddress.ip_address(text)
    except ValueError:
        return False
    mapped = getattr(ip, "ipv4_mapped", None)
    return (mapped or ip).is_loopback


def _host_name(header: str) -> str:
    """The name of a ``Host`` header without its port: ``[::1]:8050`` -> ``::1``, ``a:80`` -> ``a``."""
    header = header.strip()
    if header.startswith("["):
        return header[1:].split("]", 1)[0]
    return header.rsplit(":", 1)[0] if header.count(":") == 1 else header


def host_is_loopback(header: str) -> bool:
    """Whether a request's ``Host`` header names this computer only.

    Parameters
    ----------
    header : str
        The header's value (``127.0.0.1:8050``, ``[::1]:8050``, ``localhost``); empty if absent.

    Returns
    -------
    bool
        :func:`is_loopback` of the name without its port.
    """
    return is_loopback(_host_name(header))


def same_origin(site: str | None, origin: str | None, host: str | None) -> bool:
    """Whether a request for the API comes from the app's own page (or from no page at all).

    A browser marks what another site's page asks for (an ``<img>``, a form, a fetch) with
    ``Sec-Fetch-Site: cross-site`` or ``same-site`` and, for fetches and POSTs, its ``Origin``.

    Parameters
    ----------
    site : str or None
        The request's ``Sec-Fetch-Site`` header (None if absent).
    origin : str or None
        Its ``Origin`` header (None if absent).
    host : str or None
        Its ``Host`` header (None if absent).

    Returns
    -------
    bool
        False when the site is another's or the origin is not ``http://`` + the host.
    """
    if site is not None and site.strip().lower() not in _SAME_SITE:
        return False
    if origin is None:
        return True
    host = (host or "").strip().lower()
    return bool(host) and origin.strip().lower() == f"http://{host}"
