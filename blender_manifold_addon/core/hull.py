"""Convex hulls for the pose and stability checks, without scipy (Blender
bundles numpy, and the add-on bundles manifold3d, but not scipy).

- ``hull_2d``: the corners of a planar point set, counter-clockwise, by
  Andrew's monotone chain (points on an edge are not corners);
- ``hull_3d``: the facets of a spatial point set as outward triangles on the
  input points, from manifold3d's quickhull, which keeps the input's
  coordinates (float64) so its corners are found among the points exactly."""

from dataclasses import dataclass

import numpy as np


#: sine of the smallest turn that makes a corner
_COLLINEAR = 1e-12


def _chain(points: np.ndarray, order: np.ndarray) -> list[int]:
    """One half of the monotone chain: the lower hull of ``order`` (indices
    sorted by x, then y), turning left only."""
    chain: list[int] = []
    for i in order:
        while len(chain) >= 2:
            o, a = points[chain[-2]], points[chain[-1]]
            b = points[i]
            u, v = a - o, b - o
            # a left turn by more than rounding: points on an edge, to the last
            # bits, are not corners (as Qhull has it)
            if u[0] * v[1] - u[1] * v[0] > _COLLINEAR * np.hypot(*u) * np.hypot(*v):
                break
            chain.pop()
        chain.append(int(i))
    return chain


def hull_2d(points: np.ndarray) -> np.ndarray:
    """Indices of the convex hull's corners of ``points`` (k, 2),
    counter-clockwise, starting at the lowest x (then y). Fewer than three
    for points without area."""
    points = np.asarray(points, float)
    order = np.lexsort((points[:, 1], points[:, 0]))
    if len(order) < 3:
        return order
    lower = _chain(points, order)
    upper = _chain(points, order[::-1])
    return np.array(lower[:-1] + upper[:-1], dtype=np.int64)


@dataclass
class Hull3:
    #: indices of the points at the hull's corners, ascending
    vertices: np.ndarray
    #: outward facets (k, 3), indices into the points
    triangles: np.ndarray
    #: unit outward normals of the facets (k, 3)
    normals: np.ndarray
    #: the facets' areas (k,)
    areas: np.ndarray


def hull_3d(points: np.ndarray) -> Hull3:
    """The convex hull of ``points`` (n, 3); ValueError if they span no volume."""
    import manifold3d

    points = np.ascontiguousarray(points, dtype=np.float64)
    mesh = manifold3d.Manifold.hull_points(points).to_mesh64()
    corners = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    facets = np.asarray(mesh.tri_verts, dtype=np.int64).reshape(-1, 3)
    if not len(facets):
        raise ValueError(f"the {len(points)} points span no volume: no convex hull")
    # each corner is one of the points, bit for bit: find it by sorting both together
    rows = np.concatenate([corners, points])
    order = np.lexsort(rows.T[::-1])
    same = np.r_[True, (rows[order][1:] != rows[order][:-1]).any(axis=1)]
    group = np.cumsum(same) - 1
    first_point = np.full(group[-1] + 1, -1)
    is_point = order >= len(corners)
    first_point[group[is_point][::-1]] = order[is_point][::-1] - len(corners)
    index = np.empty(len(corners), dtype=np.int64)
    index[order[~is_point]] = first_point[group[~is_point]]
    if (index < 0).any():
        raise ValueError("manifold3d's hull moved a point: its corners are not among the input")
    triangles = index[facets]
    p = points[triangles]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    double = np.linalg.norm(cross, axis=1)
    keep = double > 0
    return Hull3(np.unique(triangles), triangles[keep], cross[keep] / double[keep, None],
                 0.5 * double[keep])
