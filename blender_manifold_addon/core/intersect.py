"""Self-intersection test for triangle meshes, vectorized with numpy.

manifold3d trusts its input to be free of self-intersections, so the build
checks that here, in two phases: a grid pairs the triangles whose boxes
overlap (``broad_phase``), and an exact test keeps the pairs that really
meet (``narrow_phase``, which also states the tolerance and what counts at
shared vertices and edges). Given the ``patches`` of the boundary of a
closed, consistently oriented solid, whole groups of pairs are cleared first
(``patch_clearing``). This module is the entry: it checks the input and runs
the three in turn.
"""

import numpy as np
from numpy.typing import ArrayLike

from .broad_phase import candidate_pairs
from .errors import BadFaceIndexError, NonFiniteVertexError
from .narrow_phase import Triangles, intersecting
from .patch_clearing import unresolved
from .patch_layout import Patches

#: distances below this times the largest bounding-box side count as zero
REL_TOL = 1e-9


def self_intersections(vertices: ArrayLike, triangles: ArrayLike, *, max_pairs: int | None = None,
                       rel_tol: float = REL_TOL, patches: "Patches | None" = None,
                       corners: list[list[np.ndarray]] | None = None,
                       normals: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Pairs of triangles that intersect.

    ``vertices`` (V, 3) float, ``triangles`` (T, 3) int. Returns a sorted
    ``(K, 2)`` int64 array of unique pairs ``(i, j)``, ``i < j``. With
    ``max_pairs`` the search stops once that many are found and returns at
    most ``max_pairs`` of them (not necessarily the smallest).

    Pairs of triangles that share an edge are never reported unless they
    overlap in area (coplanar and folded onto each other). Pairs sharing
    exactly one vertex are reported only if they intersect somewhere other
    than that shared vertex. Triangles that touch without sharing vertices
    are reported; ``rel_tol`` (times the largest side of the bounding box)
    is how close counts as touching.

    ``patches`` (a ``Patches``, for the boundary of a closed, consistently
    oriented solid) lets whole groups of pairs be cleared at once; see
    ``Patches`` for what is then not tested. ``corners`` and ``normals``,
    where at hand, are ``vectors.corner_coordinates(vertices, triangles)``
    and ``vectors.triangle_normals`` of it (only read)."""
    vertices, triangles = _validated(vertices, triangles)
    allowed = size = rows = None
    if patches is not None and len(triangles):
        rows, allowed, size = unresolved(vertices, triangles, patches, rel_tol, corners,
                                         normals)
    geo = Triangles(vertices, triangles, rel_tol, rows=rows, size=size)
    if allowed is not None:
        # each row's run looked up once, not once per candidate pair
        allowed = allowed(geo.ids)
    found = []
    n_found = 0
    for i, j in candidate_pairs(geo):
        if allowed is not None:
            keep = np.flatnonzero(allowed(i, j))
            i, j = i[keep], j[keep]
        i, j = intersecting(geo, i, j)
        if i.size:
            i, j = geo.ids[i], geo.ids[j]
            found.append(np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1))
            n_found += i.size
            if max_pairs is not None and n_found >= max_pairs:
                break
    if not found:
        return np.empty((0, 2), dtype=np.int64)
    pairs = np.concatenate(found)
    n = np.int64(len(triangles))
    keys = np.unique(pairs[:, 0] * n + pairs[:, 1])
    pairs = np.stack([keys // n, keys % n], axis=1)
    return pairs if max_pairs is None else pairs[:max_pairs]


def has_self_intersections(vertices: ArrayLike, triangles: ArrayLike, *,
                           rel_tol: float = REL_TOL) -> bool:
    """True if any pair of triangles intersects (see ``self_intersections``);
    stops at the first chunk of candidates with a hit."""
    return len(self_intersections(vertices, triangles, max_pairs=1, rel_tol=rel_tol)) > 0


def _validated(vertices, triangles):
    """(V, 3) float64 vertices and (T, 3) int64 triangles; raises on indices
    out of range and on non-finite vertices that a triangle uses."""
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    tri = np.asarray(triangles).reshape(-1, 3)
    if tri.dtype not in (np.int32, np.int64):
        tri = tri.astype(np.int64)
    if len(tri) and (tri.min() < 0 or tri.max() >= len(vertices)):
        bad = ((tri < 0) | (tri >= len(vertices))).any(axis=1)
        raise BadFaceIndexError(np.flatnonzero(bad), len(vertices))
    if not np.isfinite(vertices).all():
        bad = ~np.isfinite(vertices).all(axis=1)
        used = np.unique(tri)
        if bad[used].any():
            raise NonFiniteVertexError(used[bad[used]])
    return vertices, tri
