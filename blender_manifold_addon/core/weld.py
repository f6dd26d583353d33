"""Welding coinciding vertices, as Blender's Merge by Distance does."""

import numpy as np

from .graph import components


def merge_targets(points: np.ndarray, selected: np.ndarray, tol: float) -> np.ndarray:
    """For every point, the lowest-indexed point of its cluster: the selected
    points joined by steps of at most ``tol`` (itself if it has none). A chain
    of points each within ``tol`` of the next is one cluster, so every point
    of it lands on the same vertex."""
    target = np.arange(len(points))
    sel = np.flatnonzero(selected)
    if not len(sel):
        return target
    # project on a unit direction: points within tol are within tol there too,
    # and a skew direction keeps grid-aligned rows from sharing one key
    key = points[sel] @ np.array([0.5724, 0.6015, 0.5573])
    order = sel[np.argsort(key)]
    ks = np.sort(key)
    links = []
    for shift in range(1, len(order)):
        close = ks[shift:] - ks[:-shift] <= tol
        if not close.any():
            break
        a, b = order[:-shift][close], order[shift:][close]
        hit = np.linalg.norm(points[a] - points[b], axis=1) <= tol
        links.append((a[hit], b[hit]))
    if not links:
        return target
    a, b = (np.concatenate(ends) for ends in zip(*links))
    return components(len(points), a, b)
