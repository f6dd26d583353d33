"""One shape formula, two evaluators.

A feature's geometry is written once as plain arithmetic on a *math
namespace* ``m`` (``m.sin``, ``m.mix``, ``+``, ``*`` ...). ``NumpyMath``
evaluates it on arrays, which gives the reference mesh that tests compare
Blender against and that needs no Blender at all. ``NodeMath`` (in
``nodes.py``) evaluates the very same function by emitting Geometry Nodes
math nodes, which is what runs live in the viewport.

Backends provide the primitives; ``MathBase`` derives the rest from them, so
both evaluators share every derived formula. This module must not import bpy.
"""

from typing import TYPE_CHECKING, Union

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .node_math import Expr

#: what a formula computes on: a number, a numpy array (``NumpyMath``) or a
#: Geometry Nodes value (``node_math.Expr``)
Value = Union[float, np.ndarray, "Expr"]
#: a formula's (x, y, z)
Point = tuple[Value, Value, Value]


class MathBase:
    pi = np.pi

    def mix(self, a: Value, b: Value, t: Value) -> Value:
        return a + (b - a) * t

    def clamp(self, x: Value, lo: Value, hi: Value) -> Value:
        return self.min(self.max(x, lo), hi)

    def smoothstep(self, t: Value) -> Value:
        t = self.clamp(t, 0.0, 1.0)
        return t * t * (3.0 - 2.0 * t)

    def mod(self, a: Value, b: Value) -> Value:
        """Floored modulo: the result has the sign of b."""
        return a - self.floor(a / b) * b

    def select(self, cond: Value, a: Value, b: Value) -> Value:
        """``a`` where ``cond`` (a 0/1 value) is 1, else ``b``."""
        return b + (a - b) * cond


class NumpyMath(MathBase):
    """Primitives on numpy arrays (float64)."""

    sin, cos, tan = staticmethod(np.sin), staticmethod(np.cos), staticmethod(np.tan)
    sqrt, abs, floor = staticmethod(np.sqrt), staticmethod(np.abs), staticmethod(np.floor)
    exp, atan2 = staticmethod(np.exp), staticmethod(np.arctan2)
    min, max = staticmethod(np.minimum), staticmethod(np.maximum)

    @staticmethod
    def less(a: ArrayLike, b: ArrayLike) -> np.ndarray:
        """1.0 where a < b, else 0.0."""
        return (np.asarray(a) < b).astype(np.float64)

    # fields along a path (arrays of its samples): a sample's value at another
    # index, and running sums (Geometry Nodes' Evaluate at Index, Accumulate Field)
    @staticmethod
    def at(field: ArrayLike, index: ArrayLike) -> ArrayLike:
        return np.asarray(field)[np.asarray(index).astype(np.int64)] if np.ndim(field) else field

    @staticmethod
    def accumulate(field: ArrayLike) -> np.ndarray:
        return np.cumsum(field)

    @staticmethod
    def total(field: ArrayLike) -> np.floating:
        return np.sum(field)
