"""Design files uploaded to the app, read with the project's own readers, and carried by links.

A castor file is what ``--design`` reads, a vehicle file what ``--vehicle`` reads; the messages are
the command line's, naming the file as the user named it. A link carries an uploaded vehicle as
URL-safe base64 (:func:`encode_file`).
"""

from __future__ import annotations

import base64
import binascii
import functools
import re
import tempfile
from pathlib import Path

from ..castor.design import Castor
from ..constants import MAX_UPLOAD_BYTES
from ..errors import CastorlabError, ParameterError
from ..study.request import check_single_values

__all__ = ["encode_file", "decode_file", "read_design_file", "safe_name"]

_FILE_NAME = re.compile(r"[^A-Za-z0-9._-]")


def encode_file(text: str) -> str:
    """A file's text as URL-safe base64 without padding (how a link carries an uploaded vehicle).

    Parameters
    ----------
    text : str
        The file's text.

    Returns
    -------
    str
        The encoded text.
    """
    return base64.urlsafe_b64encode(text.encode("utf-8")).decode("ascii").rstrip("=")


def decode_file(encoded: str, name: str) -> bytes:
    """The bytes of a file a link carries (:func:`encode_file`'s text).

    Parameters
    ----------
    encoded : str
        URL-safe base64, with or without padding.
    name : str
        The file's name, for the message.

    Returns
    -------
    bytes
        The file's content.
    """
    try:
        raw = base64.urlsafe_b64decode(encoded + "=" * (-len(encoded) % 4))
    except (binascii.Error, ValueError):
        raise ParameterError(f"{name}: the link's vehicle_toml is not base64 text; upload the file again") from None
    return raw


def safe_name(name, default: str) -> str:
    """The last part of an uploaded file's name, with only letters, digits, ``.``, ``_`` and ``-``.

    Parameters
    ----------
    name : str or None
        The name as uploaded.
    default : str
        The name when nothing is left of it.

    Returns
    -------
    str
        At most 80 characters, never starting with a dot.
    """
    base = Path(str(name or "")).name
    base = _FILE_NAME.sub("_", base)[:80].lstrip(".")
    return base or default


def read_design_file(kind: str, name, raw: bytes):
    """Read an uploaded design file with the project's own readers, as the command line would.

    Parameters
    ----------
    kind : {'castor', 'vehicle'}
        A castor design file (``[castor]`` table, what ``--design`` reads) or a vehicle file (what
        ``--vehicle`` reads).
    name : str
        The file's name as uploaded (only its last part is used; it names the file in messages).
    raw : bytes
        The file's content, at most :data:`~castorlab.constants.MAX_UPLOAD_BYTES`.

    Returns
    -------
    Castor or Vehicle
        What :meth:`Castor.from_toml` or :meth:`Vehicle.from_toml` reads from it.
    """
    if kind not in ("castor", "vehicle"):
        raise ParameterError(f"kind = {kind!r}: upload a 'castor' or a 'vehicle' file")
    name = safe_name(name, f"{kind}.toml")
    if not isinstance(raw, (bytes, bytearray)):
        raise ParameterError(f"{name}: expected the file's bytes")
    if len(raw) > MAX_UPLOAD_BYTES:
        raise ParameterError(
            f"{name}: {len(raw)} bytes; the app reads design files up to {MAX_UPLOAD_BYTES} bytes "
            "(a castor or vehicle file is a few hundred)"
        )
    return _read_cached(kind, name, bytes(raw))


@functools.lru_cache(maxsize=32)
def _read_cached(kind: str, name: str, raw: bytes):
    from ..vehicle.model import Vehicle

    with tempfile.TemporaryDirectory(prefix="castorlab-upload-") as folder:
        path = Path(folder) / name
        path.write_bytes(raw)
        try:
            if kind == "castor":
                castor = Castor.from_toml(path)
                if castor.shape != ():
                    raise ParameterError(
                        f"{name}: the castor has arrays of values (shape {castor.shape}); the app "
                        "takes one value per field (sweep designs with castorlab forces or the API)"
                    )
                return castor
            vehicle = Vehicle.from_toml(path)
        except CastorlabError as error:
            # the message names the file as the user named it, as `castorlab ... FILE` prints it
            text = str(error).replace(str(path), name).replace(folder + "/", "")
            raise type(error)(text) from None
    return check_single_values(vehicle, name)  # the one refusal of every front end
