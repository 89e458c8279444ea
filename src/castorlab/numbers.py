"""The two kinds of numbers castorlab's physics is evaluated with: plain floats and NumPy arrays.

The physics is written once, as functions whose first argument ``xp`` is one of the namespaces
below (:mod:`castorlab.castor.frames`, :mod:`castorlab.castor.wrench`,
:mod:`castorlab.castor.body`, :mod:`castorlab.vehicle.equations`). With :data:`FLOATS` a
function works on Python floats through the :mod:`math` module, which is what one state costs
least in (an integrator asks for one state at a time); with :data:`ARRAYS` it works on NumPy
arrays that broadcast (sweeps, batches, grids of designs). The arithmetic operators are the
numbers' own; only the functions differ. Vectors are tuples of three components of either kind.

A third kind, :class:`Dual` (a value and its derivative along one direction, forward-mode
automatic differentiation over either kind), gives the exact derivative of any of those
functions by evaluating them once more (:func:`dual_namespace`): the swivel-rate derivatives of
the no-slip castor come from the castor's frames that way, not from a derivative written by hand.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

__all__ = ["FLOATS", "ARRAYS", "namespace_of", "Dual", "dual_namespace"]


def _where_float(condition, if_true, if_false):
    return if_true if condition else if_false


def _clip_float(value, low, high):
    return min(max(value, low), high)


#: the operations the physics uses, on Python floats (:mod:`math`); ``where`` picks by a bool
FLOATS = SimpleNamespace(
    name="floats",
    cos=math.cos,
    sin=math.sin,
    sqrt=math.sqrt,
    tanh=math.tanh,
    hypot=math.hypot,
    copysign=math.copysign,
    abs=abs,
    asin=math.asin,
    atan2=math.atan2,
    maximum=max,
    minimum=min,
    where=_where_float,
    clip=_clip_float,
    any=bool,
    logical_or=lambda a, b: a or b,
    logical_not=lambda a: not a,
    sign=lambda x: math.copysign(1.0, x) if x else 0.0,
)

#: the same operations on NumPy arrays, elementwise with broadcasting
ARRAYS = SimpleNamespace(
    name="arrays",
    cos=np.cos,
    sin=np.sin,
    sqrt=np.sqrt,
    tanh=np.tanh,
    hypot=np.hypot,
    copysign=np.copysign,
    abs=np.abs,
    asin=np.arcsin,
    atan2=np.arctan2,
    maximum=np.maximum,
    minimum=np.minimum,
    where=np.where,
    clip=np.clip,
    any=np.any,
    logical_or=np.logical_or,
    logical_not=np.logical_not,
    sign=np.sign,
)


def namespace_of(*values) -> SimpleNamespace:
    """:data:`FLOATS` if every value is a Python float (or int), else :data:`ARRAYS`.

    Parameters
    ----------
    *values : float or ndarray
        The inputs of a computation (any units).

    Returns
    -------
    types.SimpleNamespace
        The namespace to evaluate the computation with.
    """
    for value in values:
        if type(value) not in (float, int):
            return ARRAYS
    return FLOATS


class Dual:
    """A number ``value + derivative * eps`` with ``eps^2 = 0``: forward-mode differentiation.

    Parameters
    ----------
    value : float or ndarray
        The number (any unit).
    derivative : float or ndarray
        Its derivative along the seeded direction (unit of ``value`` per unit of the seed).
    """

    __slots__ = ("derivative", "value")
    __array_priority__ = 1000  # NumPy arrays defer to Dual's reflected operators

    def __init__(self, value, derivative=0.0):
        self.value, self.derivative = value, derivative

    def __add__(self, other):
        if isinstance(other, Dual):
            return Dual(self.value + other.value, self.derivative + other.derivative)
        return Dual(self.value + other, self.derivative)

    __radd__ = __add__

    def __sub__(self, other):
        if isinstance(other, Dual):
            return Dual(self.value - other.value, self.derivative - other.derivative)
        return Dual(self.value - other, self.derivative)

    def __rsub__(self, other):
        return Dual(other - self.value, -self.derivative)

    def __mul__(self, other):
        if isinstance(other, Dual):
            return Dual(self.value * other.value, self.derivative * other.value + self.value * other.derivative)
        return Dual(self.value * other, self.derivative * other)

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, Dual):
            return Dual(
                self.value / other.value,
                (self.derivative * other.value - self.value * other.derivative) / (other.value * other.value),
            )
        return Dual(self.value / other, self.derivative / other)

    def __rtruediv__(self, other):
        return Dual(other / self.value, -other * self.derivative / (self.value * self.value))

    def __neg__(self):
        return Dual(-self.value, -self.derivative)

    def __pow__(self, exponent):
        return Dual(self.value**exponent, exponent * self.value ** (exponent - 1) * self.derivative)

    def __lt__(self, other):
        return self.value < _value(other)

    def __le__(self, other):
        return self.value <= _value(other)

    def __gt__(self, other):
        return self.value > _value(other)

    def __ge__(self, other):
        return self.value >= _value(other)


def _value(x):
    return x.value if isinstance(x, Dual) else x


def _derivative(x):
    return x.derivative if isinstance(x, Dual) else 0.0


def dual_namespace(base: SimpleNamespace) -> SimpleNamespace:
    """The operations of :data:`FLOATS` or :data:`ARRAYS` on :class:`Dual` numbers (and plain ones).

    Piecewise-constant functions (``copysign``'s sign, comparisons) have derivative 0; ``maximum``,
    ``minimum``, ``abs`` and ``where`` take the derivative of the branch they pick.

    Parameters
    ----------
    base : types.SimpleNamespace
        :data:`FLOATS` or :data:`ARRAYS`: the kind of the values and derivatives.

    Returns
    -------
    types.SimpleNamespace
        A namespace with the same functions.
    """

    def lift(f, df):
        def g(x):
            if not isinstance(x, Dual):
                return f(x)
            return Dual(f(x.value), df(x.value) * x.derivative)

        return g

    def where(condition, a, b):
        return Dual(base.where(condition, _value(a), _value(b)), base.where(condition, _derivative(a), _derivative(b)))

    def maximum(a, b):
        return where(_value(a) >= _value(b), a, b)

    def minimum(a, b):
        return where(_value(a) <= _value(b), a, b)

    def hypot(a, b):
        return sqrt(a * a + b * b)

    def sqrt(x):
        if not isinstance(x, Dual):
            return base.sqrt(x)
        root = base.sqrt(x.value)
        return Dual(root, 0.5 * x.derivative / root)

    def copysign(a, b):
        return Dual(
            base.copysign(_value(a), _value(b)),
            base.copysign(1.0, _value(a)) * base.copysign(1.0, _value(b)) * _derivative(a),
        )

    def atan2(y, x):
        yv, xv = _value(y), _value(x)
        return Dual(base.atan2(yv, xv), (xv * _derivative(y) - yv * _derivative(x)) / (xv * xv + yv * yv))

    return SimpleNamespace(
        name=f"duals of {base.name}",
        cos=lift(base.cos, lambda v: -base.sin(v)),
        sin=lift(base.sin, base.cos),
        sqrt=sqrt,
        tanh=lift(base.tanh, lambda v: 1.0 - base.tanh(v) ** 2),
        hypot=hypot,
        copysign=copysign,
        abs=lambda x: where(_value(x) >= 0, x, -x) if isinstance(x, Dual) else base.abs(x),
        asin=lift(base.asin, lambda v: 1.0 / base.sqrt(1.0 - v * v)),
        atan2=atan2,
        maximum=maximum,
        minimum=minimum,
        where=where,
        clip=lambda x, low, high: minimum(maximum(x, low), high),
        any=lambda x: base.any(_value(x)),
        logical_or=base.logical_or,
        logical_not=base.logical_not,
        sign=lambda x: base.sign(_value(x)),
        base=base,
    )
