"""Connectivity-derived arrays, kept between builds of the same faces.

A live rebuild moves vertices, not faces. Everything that depends only on
which vertices the faces use — the half-edges, each subdivision level's
children, the solid's faces and triangles, its shells, the patches of the
self-intersection test, manifold3d's verdict on finite positions — is
computed once and reused while the faces stay the same, as Blender's
Subdivision Surface keeps its OpenSubdiv topology between evaluations.

Two pieces: ``Recent`` finds the entry of a control mesh by the content of
its face arrays (the root), and ``cached`` hangs derived results on an
object of that entry, keyed by the identity of the inputs (which are
themselves cached, so identity stands for content). Cached arrays are made
read-only: a consumer that wrote into one would corrupt every later build,
so it fails at once instead.

A ``Recent`` is a build plan's store and belongs to whoever rebuilds: each
sculpture in Blender has its own, a one-off build none, so several live
sculptures never evict each other and nothing outlives its owner."""

from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


class Recent:
    """The last ``size`` values stored under keys that are tuples of arrays
    (compared by content) and plain values; with ``max_bytes``, the oldest
    are dropped while everything kept (derived arrays included) is larger."""

    def __init__(self, size: int = 2, max_bytes: int | None = None):
        self.size = size
        self.max_bytes = max_bytes
        self.entries = []

    def get(self, key: tuple) -> Any:
        for i, (k, value) in enumerate(self.entries):
            if _same_key(k, key):
                self.entries.insert(0, self.entries.pop(i))
                return value
        return None

    def put(self, key: tuple, value: Any) -> None:
        key = tuple(frozen(np.array(k)) if isinstance(k, np.ndarray) else k for k in key)
        self.entries = [(key, value)] + [e for e in self.entries if not _same_key(e[0], key)]
        del self.entries[self.size:]

    def trim(self) -> None:
        """Keep within ``max_bytes``; called after a build, when the derived
        arrays hang on the entries (an entry larger than the bound is dropped
        too: the next build is then a cold one)."""
        while self.max_bytes is not None and self.entries and self.nbytes() > self.max_bytes:
            self.entries.pop()

    def nbytes(self) -> int:
        seen = set()
        return sum(nbytes(k, seen) + nbytes(v, seen) for k, v in self.entries)

    def clear(self) -> None:
        self.entries = []


def _same_key(a, b):
    return len(a) == len(b) and all(
        (isinstance(x, np.ndarray) and isinstance(y, np.ndarray) and x.dtype == y.dtype
         and np.array_equal(x, y)) or (not isinstance(x, np.ndarray) and x == y)
        for x, y in zip(a, b))


def cached(owner: object, name: str, inputs: Sequence[object], compute: Callable[[], T]) -> T:
    """``compute()`` once per ``owner`` (an object with a ``_memo`` slot) and
    ``name`` while the same ``inputs`` objects are passed; the result's
    arrays are frozen."""
    store = getattr(owner, "_memo", None)
    if store is None:
        store = owner._memo = {}
    hit = store.get(name)
    if hit is not None and len(hit[0]) == len(inputs) \
            and all(a is b for a, b in zip(hit[0], inputs)):
        return hit[1]
    result = frozen(compute())
    # the inputs are held, so their ids cannot be reused by new objects
    store[name] = (tuple(inputs), result)
    return result


def nbytes(value: object, seen: set) -> int:
    """Bytes of the arrays in ``value`` (as ``frozen`` walks it, plus what
    ``cached`` hung on it), each array counted once across ``seen``."""
    if id(value) in seen:
        return 0
    seen.add(id(value))
    if isinstance(value, np.ndarray):
        return value.nbytes
    # list() copies at once: a check on a worker thread may add to a plan's
    # derived arrays (``cached``) while this walks them
    if isinstance(value, dict):
        return sum(nbytes(v, seen) for v in list(value.values()))
    if isinstance(value, (tuple, list)):
        return sum(nbytes(v, seen) for v in value)
    names = list(getattr(value, "__dict__", {})) + list(getattr(type(value), "__slots__", ()))
    return sum(nbytes(getattr(value, n), seen) for n in names if hasattr(value, n))


def frozen(value: T) -> T:
    """``value`` with every array in it (also inside tuples, lists and
    objects' attributes) made read-only."""
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, (tuple, list)):
        for v in value:
            frozen(v)
    elif hasattr(value, "__dict__") or hasattr(value, "__slots__"):
        names = list(getattr(value, "__dict__", {})) + list(getattr(type(value), "__slots__", ()))
        for n in names:
            if n != "_memo" and hasattr(value, n):
                frozen(getattr(value, n))
    return value
