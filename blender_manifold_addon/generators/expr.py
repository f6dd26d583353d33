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

import numpy as np


class MathBase:
    pi = np.pi

    def mix(self, a, b, t):
        return a + (b - a) * t

    def clamp(self, x, lo, hi):
        return self.min(self.max(x, lo), hi)

    def smoothstep(self, t):
        t = self.clamp(t, 0.0, 1.0)
        return t * t * (3.0 - 2.0 * t)

    def mod(self, a, b):
        """Floored modulo: the result has the sign of b."""
        return a - self.floor(a / b) * b

    def select(self, cond, a, b):
        """``a`` where ``cond`` (a 0/1 value) is 1, else ``b``."""
        return b + (a - b) * cond


class NumpyMath(MathBase):
    """Primitives on numpy arrays (float64)."""

    sin, cos, tan = staticmethod(np.sin), staticmethod(np.cos), staticmethod(np.tan)
    sqrt, abs, floor = staticmethod(np.sqrt), staticmethod(np.abs), staticmethod(np.floor)
    exp, atan2 = staticmethod(np.exp), staticmethod(np.arctan2)
    min, max = staticmethod(np.minimum), staticmethod(np.maximum)

    @staticmethod
    def less(a, b):
        """1.0 where a < b, else 0.0."""
        return (np.asarray(a) < b).astype(np.float64)

    # fields along a path (arrays of its samples): a sample's value at another
    # index, and running sums (Geometry Nodes' Evaluate at Index, Accumulate Field)
    @staticmethod
    def at(field, index):
        return np.asarray(field)[np.asarray(index).astype(np.int64)] if np.ndim(field) else field

    @staticmethod
    def accumulate(field):
        return np.cumsum(field)

    @staticmethod
    def total(field):
        return np.sum(field)
