"""Connected components of an undirected graph, vectorized.

Blender bundles numpy but not scipy, so the core carries its own union-find:
hook every root onto the smallest root it touches, then compress paths by
pointer jumping. Each round is a handful of whole-array operations and the
number of rounds stays small (logarithmic in practice)."""

import numpy as np
from numpy.typing import ArrayLike


def components(n: int, a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Label ``n`` nodes joined by edges ``a[i] -- b[i]``.

    Returns an int64 array where each node carries the smallest node index of
    its component."""
    parent = np.arange(n, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    while a.size:
        ra, rb = parent[a], parent[b]
        live = ra != rb
        a, b, ra, rb = a[live], b[live], ra[live], rb[live]
        if not a.size:
            break
        lo, hi = np.minimum(ra, rb), np.maximum(ra, rb)
        # Conflicting writes to one root keep any one value: pointers still only
        # decrease, and the edges that lost are merged in a later round.
        parent[hi] = lo
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand
    return parent


def relabel(labels: ArrayLike) -> tuple[np.ndarray, int]:
    """Map arbitrary labels to 0..k-1 in increasing label order; returns
    (dense labels, k)."""
    uniq, dense = np.unique(labels, return_inverse=True)
    return dense.astype(np.int64), len(uniq)
