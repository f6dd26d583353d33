"""Welding coinciding vertices, as Blender's Merge by Distance does."""

import numpy as np


def merge_targets(points, selected, tol):
    """For every point, the lowest-indexed selected point within ``tol``
    (itself if none)."""
    target = np.arange(len(points))
    sel = np.flatnonzero(selected)
    if not len(sel):
        return target
    # project on a unit direction: points within tol are within tol there too,
    # and a skew direction keeps grid-aligned rows from sharing one key
    key = points[sel] @ np.array([0.5724, 0.6015, 0.5573])
    order = sel[np.argsort(key)]
    ks = np.sort(key)
    for shift in range(1, len(order)):
        close = ks[shift:] - ks[:-shift] <= tol
        if not close.any():
            break
        a, b = order[:-shift][close], order[shift:][close]
        hit = np.linalg.norm(points[a] - points[b], axis=1) <= tol
        lo, hi = np.minimum(a[hit], b[hit]), np.maximum(a[hit], b[hit])
        np.minimum.at(target, hi, lo)
    return target[target]
