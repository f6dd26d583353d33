"""The narrow phase of the self-intersection test: which candidate pairs of triangles
really intersect, within a tolerance.

Most candidates are mesh neighbours lying on one side of each other's plane, which signed
corner distances reject first. For the rest, each triangle is cut with the other's plane and
the two cuts, intervals on the planes' common line, are compared (Möller's interval test);
coplanar pairs are tested in their plane (separating axes; wedges at a shared vertex).

Tolerance: distances within ``rel_tol`` times the model's largest bounding-box side count as
zero, so touching counts as intersecting — except at shared vertices and edges, which the
mesh itself joins:

* a pair sharing an edge is reported only if the two are coplanar and lie on the same side
  of that edge (folded onto each other);
* a pair sharing one vertex is reported only if the two meet somewhere else as well, by more
  than the tolerance;
* triangles with the same three vertices are always reported.

A pair is coplanar when all corners of one lie within the tolerance of the other's plane.
Zero-area triangles (height within the tolerance) have no plane and are skipped; validation
rejects them on input (``ZeroAreaFaceError``).

Apart from the broad phase (``broad_phase``), which only pairs boxes: this is the geometry of
two triangles, and the arrays it needs (``Triangles``).
"""

import numpy as np
from numpy.typing import ArrayLike

from .broad_phase import Grid
from .vectors import NOISE, corner_coordinates, cross, dot, gather, triangle_normals


class Triangles(Grid):
    """Arrays for the triangles that have a plane, on the grid of their
    boxes (see ``Grid``); ``rows``, where given, picks the triangles to
    keep, and ``size`` then sets the tolerance (the whole model's size).

    Arrays are (component, row): the pair tests gather columns and then work
    on contiguous rows, several times faster than on the strided columns of
    (row, component) arrays."""

    def __init__(self, vertices: ArrayLike, triangles: ArrayLike, rel_tol: float,
                 rows: np.ndarray | None = None, size: float | None = None) -> None:
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        tri = np.asarray(triangles).reshape(-1, 3)
        tri = (tri if rows is None else tri[rows]).astype(np.int64, copy=False)
        self.ids = np.arange(0)
        if not len(tri):
            return
        p = corner_coordinates(vertices, tri)
        tri = [np.ascontiguousarray(tri[:, c]) for c in range(3)]
        lo = [np.minimum(np.minimum(p[0][k], p[1][k]), p[2][k]) for k in range(3)]
        hi = [np.maximum(np.maximum(p[0][k], p[1][k]), p[2][k]) for k in range(3)]
        # Centring halves the coordinates' magnitude and so their rounding error.
        span = 0.0
        for k in range(3):
            low, high = lo[k].min(), hi[k].max()
            span = max(span, float(high - low))
            for x in (p[0][k], p[1][k], p[2][k], lo[k], hi[k]):
                x -= (low + high) / 2
        size = span if size is None else size
        self.eps = max(rel_tol, NOISE) * size
        self.noise = NOISE * size
        n, area2, longest = _normals(p)
        # Only triangles with a well-defined plane: height above the tolerance.
        keep = np.flatnonzero(area2 > self.eps * longest)
        del longest
        if not keep.size:
            return
        super().__init__(gather(lo, keep), gather(hi, keep),
                         keep if rows is None else rows[keep], size)
        del lo, hi
        rows = keep[self.order]
        # Gathers go straight into the final arrays: no stacked copies. Vertex
        # indices are only compared, so int32 does when it can hold them.
        self.tri = gather(tri, rows, np.int32 if len(vertices) < 2 ** 31 else np.int64)
        self.corners = gather([p[c][k] for c in range(3) for k in range(3)], rows)
        # unit normal and offset, so a signed distance is one dot product
        # (row 3 holds twice the area until it becomes the offset)
        self.plane = gather([n[0], n[1], n[2], area2], rows)
        self.plane[:3] /= self.plane[3]
        self.plane[3] = dot(self.plane, self.corners[:3])


def _normals(p):
    """``triangle_normals`` and the longest edges of the triangles."""
    length2 = [dot(d, d) for d in ([p[b][k] - p[a][k] for k in range(3)]
                                    for a, b in ((0, 1), (0, 2), (1, 2)))]
    return (*triangle_normals(p), np.sqrt(np.maximum(np.maximum(length2[0], length2[1]),
                                                     length2[2])))


def intersecting(geo: Triangles, i: np.ndarray, j: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The pairs among ``(i, j)`` that intersect.

    Nearly all candidates are mesh neighbours that a plane test rejects, so
    that test runs first; the survivors are classified in full. Per-pair
    arrays here are (component, pair)."""
    eps = geo.eps
    ta, tb = np.take(geo.tri, i, axis=1), np.take(geo.tri, j, axis=1)
    eq = [[ta[r] == tb[s] for s in range(3)] for r in range(3)]
    shared_a = np.array([eq[r][0] | eq[r][1] | eq[r][2] for r in range(3)])
    shared_b = np.array([eq[0][s] | eq[1][s] | eq[2][s] for s in range(3)])
    dup = shared_a[0] & shared_a[1] & shared_a[2]
    apart = _one_sided(np.take(geo.corners, i, axis=1), np.take(geo.plane, j, axis=1),
                       shared_a, eps)
    live = np.flatnonzero(~(apart | dup))
    i1, j1 = i[live], j[live]
    shared_a, shared_b = shared_a[:, live], shared_b[:, live]
    apart = _one_sided(np.take(geo.corners, j1, axis=1), np.take(geo.plane, i1, axis=1),
                       shared_b, eps)
    live = np.flatnonzero(~apart)
    hit = live[_classify(geo, i1[live], j1[live], shared_a[:, live], shared_b[:, live])]
    return np.concatenate([i[dup], i1[hit]]), np.concatenate([j[dup], j1[hit]])


def _one_sided(corners, plane, shared, eps):
    """Does every corner that is not shared lie beyond the tolerance on one
    side of the other triangle's plane? Then the two meet at most in what
    they share."""
    above = below = True
    for r in range(3):
        d = _distance(corners, r, plane)
        above = above & (shared[r] | (d > eps))
        below = below & (shared[r] | (d < -eps))
    return above | below


def _distance(corners, r, plane):
    """Signed distance of corner ``r`` of ``corners`` (9, M) from ``plane`` (4, M)."""
    return (corners[3 * r] * plane[0] + corners[3 * r + 1] * plane[1]
            + corners[3 * r + 2] * plane[2] - plane[3])


def _classify(geo, i, j, shared_a, shared_b):
    """Full test of pairs (no duplicates) that the plane test left: the
    indices of those that intersect."""
    eps = geo.eps
    k = shared_a[0].astype(np.int8) + shared_a[1] + shared_a[2]
    a, b = np.take(geo.corners, i, axis=1), np.take(geo.corners, j, axis=1)
    pa, pb = np.take(geo.plane, i, axis=1), np.take(geo.plane, j, axis=1)
    da, db = _distances(a, pb, shared_a), _distances(b, pa, shared_b)
    near_a, near_b = np.abs(da) <= eps, np.abs(db) <= eps
    in_b = near_a[0] & near_a[1] & near_a[2]
    coplanar = in_b | (near_b[0] & near_b[1] & near_b[2])
    hit = np.zeros(len(i), dtype=bool)
    # (Pairs sharing an edge get here only if coplanar.)
    sel = np.flatnonzero(~coplanar)
    hit[sel] = _interval_test(a[:, sel], b[:, sel], pa[:3, sel], pb[:3, sel], da[:, sel],
                              db[:, sel], k[sel] == 1, eps, geo.noise)
    # the plane both lie in: the one the other triangle lies in within tolerance
    normal = np.where(in_b, pb[:3], pa[:3])
    for kind, test in ((0, _coplanar_disjoint), (1, _coplanar_vertex), (2, _coplanar_edge)):
        sel = np.flatnonzero(coplanar & (k == kind))
        if sel.size:
            hit[sel] = test(a[:, sel], b[:, sel], normal[:, sel], shared_a[:, sel],
                            shared_b[:, sel], eps)
    return np.flatnonzero(hit)


def _distances(corners, plane, shared):
    """Signed distances (3, M) of the corners from a plane, exactly zero for
    shared corners."""
    d = np.empty((3, corners.shape[1]))
    for r in range(3):
        d[r] = np.where(shared[r], 0.0, _distance(corners, r, plane))
    return d


def _interval_test(a, b, na, nb, da, db, strict, eps, noise):
    """Non-coplanar pairs: do the triangles' cuts along the planes' common
    line overlap? Touching counts, except for pairs sharing a vertex
    (``strict``), whose cuts both start at that vertex and must overlap by
    more than the tolerance."""
    line = cross(na, nb)
    sin = np.sqrt(dot(line, line))
    line /= sin
    # A corner at distance d from the other plane is d / sin from the common
    # line: it counts as on the plane (and so on the line) only if that is
    # within the tolerance. Snapping by d alone would, at grazing angles, put
    # corners far from the line onto it. Distances within rounding noise are
    # zero regardless: such a corner is on both planes, so on the line.
    snap = np.maximum(eps * sin, noise)
    da = np.where(np.abs(da) <= snap, 0.0, da)
    db = np.where(np.abs(db) <= snap, 0.0, db)
    lo_a, hi_a = _cut(a, line, da)
    lo_b, hi_b = _cut(b, line, db)
    overlap = np.minimum(hi_a, hi_b) - np.maximum(lo_a, lo_b)
    return np.where(strict, overlap > eps, overlap >= -eps)


def _cut(corners, line, d):
    """Interval of parameters along ``line`` where a triangle, whose corners
    have signed distances ``d`` from the other plane, meets that plane."""
    t = [corners[3 * r] * line[0] + corners[3 * r + 1] * line[1] + corners[3 * r + 2] * line[2]
         for r in range(3)]
    lo = np.full(len(t[0]), np.inf)
    hi = np.full(len(t[0]), -np.inf)
    for r in range(3):
        on = d[r] == 0
        lo = np.where(on, np.minimum(lo, t[r]), lo)
        hi = np.where(on, np.maximum(hi, t[r]), hi)
    for u, v in ((0, 1), (1, 2), (2, 0)):
        crossing = d[u] * d[v] < 0
        tc = t[u] + (t[v] - t[u]) * (d[u] / np.where(crossing, d[u] - d[v], 1.0))
        lo = np.where(crossing, np.minimum(lo, tc), lo)
        hi = np.where(crossing, np.maximum(hi, tc), hi)
    return lo, hi


def _coplanar_disjoint(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing no vertex: intersecting unless one of the six
    edges' in-plane normals separates them by more than the tolerance."""
    pts = [a[3 * c:3 * c + 3] for c in range(3)] + [b[3 * c:3 * c + 3] for c in range(3)]
    separated = np.zeros(a.shape[1], dtype=bool)
    for own in ((0, 1, 2), (3, 4, 5)):
        others = (3, 4, 5) if own[0] == 0 else (0, 1, 2)
        for e in range(3):
            p, q, r = own[e], own[(e + 1) % 3], own[(e + 2) % 3]
            axis = cross(normal, pts[q] - pts[p])
            axis /= np.sqrt(dot(axis, axis))
            # the edge itself projects to 0, the triangle to [min(0, far), max(0, far)]
            far = dot(axis, pts[r] - pts[p])
            proj = [dot(axis, pts[o] - pts[p]) for o in others]
            low = np.minimum(np.minimum(proj[0], proj[1]), proj[2])
            high = np.maximum(np.maximum(proj[0], proj[1]), proj[2])
            separated |= (low > np.maximum(far, 0) + eps) | (high < np.minimum(far, 0) - eps)
    return ~separated


def _coplanar_vertex(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing one vertex: near it each triangle is a wedge;
    they meet elsewhere iff an edge ray of one lies in the other's wedge."""
    ua = _rays(a, np.argmax(shared_a, axis=0))
    ub = _rays(b, np.argmax(shared_b, axis=0))
    return _rays_in_wedge(ua, ub, normal, eps) | _rays_in_wedge(ub, ua, normal, eps)


def _corner(corners, c):
    """Corner ``c[m]`` of every triangle ``m``, as (3, M)."""
    return corners.reshape(3, 3, -1)[c, :, np.arange(len(c))].T


def _rays(corners, apex):
    """The two edges leaving corner ``apex``, as vectors (3, M)."""
    p = _corner(corners, apex)
    return _corner(corners, (apex + 1) % 3) - p, _corner(corners, (apex + 2) % 3) - p


def _rays_in_wedge(rays, wedge, normal, eps):
    """Does either of ``rays`` lie in the wedge (within ``eps`` of it at its
    far end)?"""
    w0, w1 = wedge
    turn = np.sign(dot(cross(w0, w1), normal))
    w0 = w0 / np.sqrt(dot(w0, w0))
    w1 = w1 / np.sqrt(dot(w1, w1))
    inside = np.zeros(len(turn), dtype=bool)
    for r in rays:
        # distances of the ray's far end from the wedge's two edge lines,
        # positive on the wedge's side
        left = turn * dot(cross(w0, r), normal)
        right = turn * dot(cross(r, w1), normal)
        # The tolerance widens both half-planes, which near the apex would also
        # admit rays pointing away from the wedge; the wedge (under 180°) lies
        # ahead of its bisector.
        ahead = dot(r, w0 + w1) > 0
        inside |= (left >= -eps) & (right >= -eps) & ahead
    return inside


def _coplanar_edge(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing an edge overlap iff their third corners lie on
    the same side of it."""
    third_a = np.argmin(shared_a, axis=0)
    p, q = _corner(a, (third_a + 1) % 3), _corner(a, (third_a + 2) % 3)
    side_a = cross(q - p, _corner(a, third_a) - p)
    side_b = cross(q - p, _corner(b, np.argmin(shared_b, axis=0)) - p)
    return dot(side_a, side_b) > 0
