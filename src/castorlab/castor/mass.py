"""Mass properties of the castor: its fork (with stem) and its wheel (spec section 8).

The quasi-static model of spec section 3 treats the castor as massless (:data:`MASSLESS`, the
default of every :class:`~castorlab.castor.design.Castor`). A real castor's fork and wheel weigh a
few hundred grams: :class:`CastorMass` holds where that mass sits and how it turns. What the
weight does in statics is :mod:`castorlab.castor.weight`; the castor as a moving body,
:mod:`castorlab.castor.body`.

The fork's center of mass is given in the fork frame (``behind`` along -f1, ``below`` along -w
from D), the wheel's at the wheel center A (frames and signs of spec section 2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bounds import check_bounded
from ..errors import ParameterError
from ..validation import check_array, reject_unknown

__all__ = ["CastorMass", "MASS_NAMES", "MASS_KINDS", "MASSLESS"]

#: mass fields -> unit kind (keys of castorlab.units.KINDS), in order
MASS_KINDS = {
    "fork_mass": "mass",
    "fork_com_behind": "length",
    "fork_com_below": "length",
    "fork_inertia": "inertia",
    "wheel_mass": "mass",
    "wheel_inertia": "inertia",
}
#: names of the mass fields (TOML keys of a ``[castor]`` table, keyword arguments of :class:`CastorMass`)
MASS_NAMES = tuple(MASS_KINDS)


@dataclass(frozen=True, repr=False, eq=False)
class CastorMass:
    """Mass properties of a castor: its fork (with stem) and its wheel.

    All fields default to 0: the massless castor of spec section 3. They broadcast like NumPy.

    Parameters
    ----------
    fork_mass : float or array_like, kg
        Mass of everything that swivels except the wheel (fork, stem, axle bolt), >= 0.
    fork_com_behind : float or array_like, m
        Distance of the fork's center of mass behind the swivel axis, along -f1 (either sign;
        about half the trail for a plain fork).
    fork_com_below : float or array_like, m
        Distance of the fork's center of mass below the mount point D, along -w (either sign).
    fork_inertia : float or array_like, kg m^2
        The fork's moment of inertia about the axis parallel to w through its center of mass, >= 0.
    wheel_mass : float or array_like, kg
        Mass of the wheel (tire, hub, bearings), centered at the wheel center A, >= 0.
    wheel_inertia : float or array_like, kg m^2
        The wheel's polar moment of inertia about its spin axis, >= 0; its diametral moment is
        taken as half of it (a thin disc or ring).

    Examples
    --------
    >>> m = CastorMass(fork_mass=0.25, fork_com_behind=0.025, fork_com_below=0.1, wheel_mass=0.45)
    >>> round(float(m.total_mass), 2)
    0.7
    """

    fork_mass: np.ndarray | float = 0.0
    fork_com_behind: np.ndarray | float = 0.0
    fork_com_below: np.ndarray | float = 0.0
    fork_inertia: np.ndarray | float = 0.0
    wheel_mass: np.ndarray | float = 0.0
    wheel_inertia: np.ndarray | float = 0.0

    def __post_init__(self):
        for name, kind in MASS_KINDS.items():
            value = getattr(self, name)
            object.__setattr__(
                self,
                name,
                check_array(name, value, "finite", kind)
                if name.startswith("fork_com")
                else check_bounded(name, value, f"castor_{kind}"),
            )
        try:
            np.broadcast_shapes(*(np.shape(getattr(self, n)) for n in MASS_NAMES))
        except ValueError:
            raise ParameterError(
                "CastorMass fields do not broadcast together: "
                + ", ".join(f"{n}{np.shape(getattr(self, n))}" for n in MASS_NAMES if np.ndim(getattr(self, n)))
            ) from None

    @property
    def total_mass(self):
        """Fork and wheel together, kg."""
        return self.fork_mass + self.wheel_mass

    @property
    def massless(self) -> bool:
        """True when fork and wheel weigh nothing and have no inertia (the quasi-static model)."""
        return not (np.any(self.total_mass) or np.any(self.fork_inertia) or np.any(self.wheel_inertia))

    def as_dict(self) -> dict:
        """The mass fields as a dict of SI values.

        Returns
        -------
        dict of str to float or ndarray
            Field -> value (kg, m, kg m^2), in :data:`MASS_NAMES` order.
        """
        return {name: getattr(self, name) for name in MASS_NAMES}

    def replace(self, **changes) -> CastorMass:
        """A copy with some fields changed; unknown names raise :class:`~castorlab.errors.ParameterError`.

        Parameters
        ----------
        **changes
            New values of fields of :class:`CastorMass` (SI units).

        Returns
        -------
        CastorMass
        """
        reject_unknown(changes, MASS_NAMES, "CastorMass.replace")
        return CastorMass(**{**self.as_dict(), **changes})

    def __eq__(self, other) -> bool:
        if not isinstance(other, CastorMass):
            return NotImplemented
        return all(np.array_equal(getattr(self, n), getattr(other, n)) for n in MASS_NAMES)

    # unhashable, as a value that overrides == must be; typeshed types object.__hash__ as a method
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        body = ", ".join(f"{n}={np.array2string(np.asarray(v), precision=4)}" for n, v in self.as_dict().items())
        return f"CastorMass({body})"


#: the massless castor (every field 0)
MASSLESS = CastorMass()
