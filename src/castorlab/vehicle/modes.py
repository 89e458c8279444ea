"""Every mode of a linearization, by kind, and the speed ranges in which each kind grows.

A chair's straight running can fail in more ways than shimmy. Each eigenvalue of a linearization
(:func:`castorlab.vehicle.shimmy.chair_shimmy`, :func:`castorlab.vehicle.stability.linearize`) is
given a kind from its eigenvector:

- ``"shimmy"``: oscillating, the castors' swivel angles carry most of its amplitude (a share above
  :data:`SHIMMY_SHARE`, against the chair's heading and relative speed);
- ``"weave"``: oscillating, mostly the chair's heading (the castors follow it): slow weaving;
- ``"divergence"``: real and growing (the chair turns away from straight running, or a castor
  swings round, without oscillating);
- ``"decay"``: real and not growing.

The swivel share is ``|swivel|^2 / (|swivel|^2 + |heading|^2 + |speed / V|^2)`` over the
eigenvector, with the heading's amplitude the heading state's where there is one, else the yaw
rate's over the eigenvalue.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin

__all__ = [
    "SHIMMY_SHARE",
    "MODE_KINDS",
    "UnstableMode",
    "swivel_share",
    "mode_kinds",
    "unstable_modes",
    "describe_mode",
    "describe_modes",
]

#: an oscillatory eigenvector whose swivel angles carry more than this share of its amplitude is shimmy
SHIMMY_SHARE = 0.9
#: the kinds of :func:`mode_kinds`
MODE_KINDS = ("shimmy", "weave", "divergence", "decay")
#: below this |imag| / |eigenvalue| a mode counts as real
_REAL = 1e-9


@dataclass(frozen=True, repr=False)
class UnstableMode(ResultMixin):
    """A kind of mode that grows over a range of speeds.

    Attributes
    ----------
    kind : str
        ``"shimmy"``, ``"weave"`` or ``"divergence"``.
    low, high : float, m/s
        The speed range in which it grows (ends between two examined speeds interpolated where the
        growth rate changes sign).
    from_lowest, to_highest : bool
        The range reaches the lowest (highest) speed examined: it may go on beyond it.
    growth : float, 1/s
        Largest real part in the range.
    frequency : float, Hz
        Frequency at that largest growth (0 for a divergence).
    swivel_share : float
        Dimensionless :func:`swivel_share` of the mode at that largest growth: near 1, the castors
        swing; near 0, the chair turns.
    """

    kind: str
    low: float
    high: float
    from_lowest: bool
    to_highest: bool
    growth: float
    frequency: float
    swivel_share: float


def swivel_share(eigenvalues, vectors, states, speed) -> np.ndarray:
    """Share of each eigenvector's amplitude in the castors' swivel angles.

    Parameters
    ----------
    eigenvalues : array_like (..., n), complex, 1/s
    vectors : array_like (..., n, n), complex
        Dimensionless (any scale): eigenvectors in the columns (as :func:`numpy.linalg.eig` gives them).
    states : sequence of str
        State names: ``swivel_<i>`` for the swivel angles, and ``heading``, ``yaw_rate``, ``speed``.
    speed : array_like (...), m/s
        Forward speed of each linearization (scales the speed component).

    Returns
    -------
    ndarray (..., n)
        Dimensionless share in [0, 1].
    """
    values, vectors = np.asarray(eigenvalues), np.asarray(vectors)
    index = {name: i for i, name in enumerate(states)}
    swivel = sum(
        np.abs(vectors[..., i, :]) ** 2
        for name, i in index.items()
        if name.startswith("swivel_") and not name.startswith("swivel_rate")
    )
    if "heading" in index:
        heading = np.abs(vectors[..., index["heading"], :]) ** 2
    else:
        lam = np.where(np.abs(values) > 0, np.abs(values), 1.0)
        heading = np.abs(vectors[..., index["yaw_rate"], :]) ** 2 / lam**2
    scale = np.asarray(speed, dtype=float)[..., None]
    moving = np.abs(vectors[..., index["speed"], :]) ** 2 / scale**2 if "speed" in index else 0.0
    total = swivel + heading + moving
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, swivel / np.where(total > 0, total, 1.0), 0.0)


def mode_kinds(eigenvalues, share) -> np.ndarray:
    """The kind of each mode (see the module's text).

    Parameters
    ----------
    eigenvalues : array_like (..., n), complex, 1/s
    share : array_like (..., n)
        Dimensionless :func:`swivel_share` of each mode.

    Returns
    -------
    ndarray of str (..., n)
        ``"shimmy"``, ``"weave"``, ``"divergence"`` or ``"decay"``.
    """
    values = np.asarray(eigenvalues)
    oscillating = np.abs(values.imag) > _REAL * np.abs(values)
    swivel = np.asarray(share) > SHIMMY_SHARE
    return np.where(
        oscillating, np.where(swivel, "shimmy", "weave"), np.where(values.real > 0, "divergence", "decay")
    ).astype("<U10")


def unstable_modes(speeds, eigenvalues, kinds, share) -> tuple:
    """The speed ranges in which each kind of mode grows.

    Parameters
    ----------
    speeds : array_like (k,), m/s
        Increasing speeds of the linearizations.
    eigenvalues : array_like (k, n), complex, 1/s
    kinds : sequence (k, n) of str
        From :func:`mode_kinds`.
    share : array_like (k, n)
        Dimensionless, from :func:`swivel_share`.

    Returns
    -------
    tuple of UnstableMode
        By kind (shimmy, weave, divergence), then by speed.
    """
    speeds = np.asarray(speeds, dtype=float)
    values, kinds, share = np.asarray(eigenvalues), np.asarray(kinds), np.asarray(share, dtype=float)
    found = []
    for kind in MODE_KINDS[:3]:
        # a real mode's growth rate is followed through zero (its kind turns from decay to divergence)
        family = (kinds == "divergence") | (kinds == "decay") if kind == "divergence" else kinds == kind
        real = np.where(family, values.real, -np.inf)
        growth = real.max(axis=-1)
        pick = real.argmax(axis=-1)
        chosen = np.take_along_axis(values, pick[:, None], axis=-1)[:, 0]
        shares = np.take_along_axis(share, pick[:, None], axis=-1)[:, 0]
        grows = growth > 0
        edges = np.flatnonzero(np.diff(np.concatenate([[0], grows.astype(int), [0]])))
        for start, stop in zip(edges[::2], edges[1::2]):
            low = _crossing(speeds, growth, start - 1, start) if start > 0 else float(speeds[0])
            high = _crossing(speeds, growth, stop - 1, stop) if stop < speeds.size else float(speeds[-1])
            best = start + int(np.argmax(growth[start:stop]))
            found.append(
                UnstableMode(
                    kind=kind,
                    low=low,
                    high=high,
                    from_lowest=bool(start == 0),
                    to_highest=bool(stop == speeds.size),
                    growth=float(growth[best]),
                    frequency=float(abs(chosen[best].imag) / (2 * math.pi)),
                    swivel_share=float(shares[best]),
                )
            )
    return tuple(found)


def _crossing(speeds, growth, i, j) -> float:
    """Where the growth rate changes sign between speeds i and j (linear; the grown side if one is -inf)."""
    a, b = growth[i], growth[j]
    if not (np.isfinite(a) and np.isfinite(b)):  # the kind appears or vanishes between them
        return float(speeds[j] if b > 0 else speeds[i])
    return float(speeds[i] - a * (speeds[j] - speeds[i]) / (b - a))


def describe_mode(mode: UnstableMode) -> str:
    """One mode's range in words, e.g. ``"the castors swing away from trailing below 0.53 m/s (a divergence, ...)"``.

    Parameters
    ----------
    mode : UnstableMode

    Returns
    -------
    str
    """
    if mode.from_lowest and mode.to_highest:
        where = f"at every speed from {mode.low:.3g} to {mode.high:.3g} m/s"
    elif mode.from_lowest:
        where = f"below {mode.high:.3g} m/s"
    elif mode.to_highest:
        where = f"from {mode.low:.3g} m/s"
    else:
        where = f"between {mode.low:.3g} and {mode.high:.3g} m/s"
    growing = f"growing at up to {mode.growth:.2g} 1/s"
    if mode.kind == "shimmy":
        return f"the castors shimmy {where} ({mode.frequency:.3g} Hz, {growing})"
    if mode.kind == "weave":
        return f"the chair weaves slowly {where} ({mode.frequency:.3g} Hz, {growing})"
    who = (
        "the castors swing away from trailing"
        if mode.swivel_share > 0.5
        else "the chair turns away from straight running"
    )
    return f"{who} {where} (a divergence, {growing})"


def describe_modes(modes) -> str:
    """Every unstable mode in words, or that there is none.

    Parameters
    ----------
    modes : sequence of UnstableMode

    Returns
    -------
    str
        The :func:`describe_mode` sentences joined by semicolons; ``"no unstable mode at these speeds"``.
    """
    if not modes:
        return "no unstable mode at these speeds"
    return "; ".join(describe_mode(m) for m in modes)
