"""Self-intersection test for triangle meshes, vectorized with numpy.

manifold3d trusts its input to be free of self-intersections, so the build
checks that here.

Broad phase: a uniform grid. Every triangle's bounding box is entered in each
cell it overlaps; a pair of triangles sharing a cell is a candidate, and is
kept only in the one cell that holds the low corner of the two boxes'
intersection, so no sort is needed to remove duplicates. A few large triangles
must not force a coarse grid on everyone, so each triangle lives on the
finest of a hierarchy of grids (cell size doubling) where it spans at most
``_MAX_CELLS`` cells; on a coarser level, finer triangles join in only where
that level's own triangles are.

Narrow phase: each triangle is cut with the other's plane (signed vertex
distances) and the two cuts, intervals on the planes' common line, are
compared (Möller's interval test). Coplanar pairs are tested in their plane
with the separating-axis test. Distances within ``rel_tol`` times the model
size count as zero, so touching counts as intersecting — except at shared
vertices and edges, which the mesh itself joins:

* a pair sharing an edge is reported only if the two are coplanar and lie on
  the same side of that edge (folded onto each other);
* a pair sharing one vertex is reported only if the two meet somewhere else
  as well, by more than the tolerance;
* triangles with the same three vertices are always reported.

Zero-area triangles (height within the tolerance) have no plane and are
skipped; validation rejects them on input (``ZeroAreaFaceError``).
"""

import numpy as np

from .errors import NonFiniteVertexError

#: distances below this times the largest bounding-box side count as zero
REL_TOL = 1e-9

# A triangle spanning more grid cells than this moves to a coarser level.
_MAX_CELLS = 64
# Candidate pairs handled at once: bounds memory to a few hundred MB.
_CHUNK = 1 << 20
# Cell coordinates fit in 20 bits per axis, so a cell key fits in an int64.
_AXIS_CELLS = 1 << 20

# For the coplanar separating-axis test on the six corners of a pair: each
# edge (start, end, opposite corner) and the other triangle's corners.
_EDGE_P = np.array([0, 1, 2, 3, 4, 5])
_EDGE_Q = np.array([1, 2, 0, 4, 5, 3])
_EDGE_R = np.array([2, 0, 1, 5, 3, 4])
_OTHER = np.array([[3, 4, 5]] * 3 + [[0, 1, 2]] * 3)


def self_intersections(vertices, triangles, *, max_pairs=None, rel_tol=REL_TOL):
    """Pairs of triangles that intersect.

    ``vertices`` (V, 3) float, ``triangles`` (T, 3) int. Returns a sorted
    ``(K, 2)`` int64 array of unique pairs ``(i, j)``, ``i < j``. With
    ``max_pairs`` the search stops once that many are found and returns at
    most ``max_pairs`` of them (not necessarily the smallest).

    Pairs of triangles that share an edge are never reported unless they
    overlap in area (coplanar and folded onto each other). Pairs sharing
    exactly one vertex are reported only if they intersect somewhere other
    than that shared vertex."""
    geo = _Geometry(vertices, triangles, rel_tol)
    found = []
    n_found = 0
    for i, j in _candidate_pairs(geo):
        i, j = _narrow_phase(geo, i, j)
        if i.size:
            found.append(np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1))
            n_found += i.size
            if max_pairs is not None and n_found >= max_pairs:
                break
    if not found:
        return np.empty((0, 2), dtype=np.int64)
    pairs = np.concatenate(found)
    n = np.int64(max(geo.n_tri, 1))
    keys = np.unique(pairs[:, 0] * n + pairs[:, 1])
    pairs = np.stack([keys // n, keys % n], axis=1)
    return pairs if max_pairs is None else pairs[:max_pairs]


def has_self_intersections(vertices, triangles, *, rel_tol=REL_TOL):
    """True if any pair of triangles intersects (see ``self_intersections``);
    stops at the first chunk of candidates with a hit."""
    return len(self_intersections(vertices, triangles, max_pairs=1, rel_tol=rel_tol)) > 0


class _Geometry:
    """Per-triangle arrays, gathered row-wise by the pair tests."""

    def __init__(self, vertices, triangles, rel_tol):
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
        tri = np.ascontiguousarray(triangles, dtype=np.int64).reshape(-1, 3)
        self.n_tri = len(tri)
        self.tri = tri
        used = np.unique(tri)
        bad = used[~np.isfinite(vertices[used]).all(axis=1)]
        if bad.size:
            raise NonFiniteVertexError(bad)
        if used.size:
            lo, hi = vertices[used].min(axis=0), vertices[used].max(axis=0)
        else:
            lo = hi = np.zeros(3)
        # Centring halves the coordinates' magnitude and so their rounding error.
        v = vertices - (lo + hi) / 2
        self.eps = rel_tol * float(np.max(hi - lo, initial=0.0))
        p = np.take(v, tri, axis=0)                        # (T, 3 corners, 3)
        e01, e02, e12 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 2] - p[:, 1]
        n = _cross(e01, e02)
        area2 = np.sqrt(np.einsum("ij,ij->i", n, n))
        longest = np.sqrt(np.max([np.einsum("ij,ij->i", e, e) for e in (e01, e02, e12)],
                                 axis=0))
        #: triangles with a well-defined plane: height above the tolerance
        self.valid = area2 > self.eps * longest
        n = n / np.where(self.valid, area2, 1.0)[:, None]
        self.corners = p.reshape(-1, 9)
        # unit normal and offset, so a signed distance is one dot product
        self.plane = np.concatenate([n, np.einsum("ij,ij->i", n, p[:, 0])[:, None]], axis=1)
        self.lo = p.min(axis=1)
        self.hi = p.max(axis=1)


def _cross(a, b):
    """Row-wise cross product (np.cross is several times slower)."""
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


# ---------------------------------------------------------------- broad phase

def _candidate_pairs(geo):
    """Yield chunks ``(i, j)`` of triangle pairs whose bounding boxes overlap,
    each pair exactly once."""
    ids = np.flatnonzero(geo.valid)
    if ids.size < 2:
        return
    lo, hi = geo.lo[ids], geo.hi[ids]
    origin = lo.min(axis=0)
    span = float(np.max(hi.max(axis=0) - origin))
    # Cells about as big as a typical triangle: a few cells per triangle and a
    # few triangles per cell. Never so small that a key would overflow.
    size = float(np.median(np.max(hi - lo, axis=1)))
    size = max(size, span / (_AXIS_CELLS - 2), np.finfo(float).tiny)
    level = np.zeros(ids.size, dtype=np.int64)
    todo = np.arange(ids.size)
    h = size
    while todo.size:
        lo_c, hi_c = _cell_range(lo[todo], hi[todo], origin, h)
        too_big = np.prod(hi_c - lo_c + 1, axis=1) > _MAX_CELLS
        todo = todo[too_big]
        level[todo] += 1
        h *= 2
    # Conservative float32 boxes: half the memory traffic in the box filter.
    box_lo = np.nextafter(geo.lo.astype(np.float32), np.float32(-np.inf))
    box_hi = np.nextafter(geo.hi.astype(np.float32), np.float32(np.inf))
    boxes = np.concatenate([box_lo, box_hi], axis=1)
    for lev in np.unique(level):
        h = size * 2.0 ** lev
        own = level == lev
        finer = level < lev
        yield from _level_pairs(ids, lo, hi, own, finer, origin, h, span, boxes)


def _cell_range(lo, hi, origin, h):
    return (np.floor((lo - origin) / h).astype(np.int64),
            np.floor((hi - origin) / h).astype(np.int64))


def _cell_entries(lo_c, hi_c):
    """(owner row, cell x, y, z, low-corner bits) for every cell each box
    overlaps. Bit ``a`` is set where the cell is the box's lowest along axis a."""
    ext = hi_c - lo_c + 1
    count = np.prod(ext, axis=1)
    owner = np.repeat(np.arange(len(ext)), count)
    local = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    ey, ez = ext[owner, 1], ext[owner, 2]
    dz = local % ez
    local //= ez
    dy = local % ey
    dx = local // ey
    bits = ((dx == 0).astype(np.uint8) | ((dy == 0).astype(np.uint8) << 1)
            | ((dz == 0).astype(np.uint8) << 2))
    cell = lo_c[owner] + np.stack([dx, dy, dz], axis=1)
    return owner, cell, bits


def _level_pairs(ids, lo, hi, own, finer, origin, h, span, boxes):
    n_axis = np.int64(span / h) + 2
    lo_c, hi_c = _cell_range(lo, hi, origin, h)
    owner, cell, bits = _cell_entries(lo_c[own], hi_c[own])
    tri = ids[own][owner]
    key = (cell[:, 0] * n_axis + cell[:, 1]) * n_axis + cell[:, 2]
    active = np.ones(len(key), dtype=bool)
    if finer.any():
        # Finer triangles matter only in cells this level's triangles occupy.
        f_owner, f_cell, f_bits = _cell_entries(lo_c[finer], hi_c[finer])
        f_key = (f_cell[:, 0] * n_axis + f_cell[:, 1]) * n_axis + f_cell[:, 2]
        keep = np.isin(f_key, key)
        tri = np.concatenate([tri, ids[finer][f_owner[keep]]])
        key = np.concatenate([key, f_key[keep]])
        bits = np.concatenate([bits, f_bits[keep]])
        active = np.concatenate([active, np.zeros(int(keep.sum()), dtype=bool)])
    # Sort by cell, this level's triangles first: pairing each active entry
    # with every later entry of its cell covers active–active and
    # active–finer pairs once each, and no finer–finer pair.
    order = np.lexsort((~active, key))
    key, tri, bits, active = key[order], tri[order], bits[order], active[order]
    n = len(key)
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    ends = np.r_[starts[1:], n]
    end = np.repeat(ends, ends - starts)
    count = np.where(active, end - 1 - np.arange(n), 0)
    cum = np.cumsum(count)
    cuts = np.searchsorted(cum, np.arange(_CHUNK, int(cum[-1]) + _CHUNK, _CHUNK))
    e0 = 0
    for e1 in np.unique(np.r_[cuts + 1, n].clip(max=n)):
        c = count[e0:e1]
        total = int(c.sum())
        if total:
            p = np.repeat(np.arange(e0, e1), c)
            q = p + 1 + np.arange(total) - np.repeat(np.cumsum(c) - c, c)
            # keep the pair only in the cell at the low corner of the boxes' overlap
            first = (bits[p] | bits[q]) == 7
            i, j = tri[p[first]], tri[q[first]]
            bi, bj = np.take(boxes, i, axis=0), np.take(boxes, j, axis=0)
            overlap = np.all((bi[:, :3] <= bj[:, 3:]) & (bj[:, :3] <= bi[:, 3:]), axis=1)
            yield i[overlap], j[overlap]
        e0 = e1


# --------------------------------------------------------------- narrow phase

def _narrow_phase(geo, i, j):
    """The pairs among ``(i, j)`` that intersect."""
    eps = geo.eps
    ta, tb = np.take(geo.tri, i, axis=0), np.take(geo.tri, j, axis=0)
    same = ta[:, :, None] == tb[:, None, :]
    shared_a, shared_b = same.any(axis=2), same.any(axis=1)
    k = shared_a.sum(axis=1)
    dup = k == 3
    hits = [(i[dup], j[dup])]

    a = np.take(geo.corners, i, axis=0).reshape(-1, 3, 3)
    pb = np.take(geo.plane, j, axis=0)
    da = _distances(a, pb, shared_a, eps)
    free = 3 - k
    # Reject when every corner not shared lies strictly on one side of the
    # other plane: then the triangles meet at most in what they share.
    apart = (np.sum(da > 0, axis=1) == free) | (np.sum(da < 0, axis=1) == free)
    live = np.flatnonzero(~apart & ~dup)
    i, j, a, pb, da, k = i[live], j[live], a[live], pb[live], da[live], k[live]
    shared_a, shared_b, free = shared_a[live], shared_b[live], free[live]

    b = np.take(geo.corners, j, axis=0).reshape(-1, 3, 3)
    pa = np.take(geo.plane, i, axis=0)
    db = _distances(b, pa, shared_b, eps)
    apart = (np.sum(db > 0, axis=1) == free) | (np.sum(db < 0, axis=1) == free)
    live = np.flatnonzero(~apart)
    i, j, a, b, pa, pb, da, db, k = (x[live] for x in (i, j, a, b, pa, pb, da, db, k))
    shared_a, shared_b = shared_a[live], shared_b[live]

    in_b = ~np.any(da, axis=1)
    coplanar = in_b | ~np.any(db, axis=1)
    # the plane both lie in: the one the other triangle lies in within tolerance
    normal = np.where(in_b[:, None], pb[:, :3], pa[:, :3])

    sel = np.flatnonzero(~coplanar)
    hit = _interval_test(a[sel], b[sel], pa[sel, :3], pb[sel, :3], da[sel], db[sel],
                         k[sel] == 1, eps)
    hits.append((i[sel[hit]], j[sel[hit]]))

    for kind, test in ((0, _coplanar_disjoint), (1, _coplanar_vertex), (2, _coplanar_edge)):
        sel = np.flatnonzero(coplanar & (k == kind))
        if sel.size:
            hit = test(a[sel], b[sel], normal[sel], shared_a[sel], shared_b[sel], eps)
            hits.append((i[sel[hit]], j[sel[hit]]))
    return np.concatenate([h[0] for h in hits]), np.concatenate([h[1] for h in hits])


def _distances(corners, plane, shared, eps):
    """Signed distances of a triangle's corners from a plane; those within the
    tolerance, and shared corners, are exactly zero."""
    d = np.einsum("mkc,mc->mk", corners, plane[:, :3]) - plane[:, 3:]
    d[(np.abs(d) <= eps) | shared] = 0.0
    return d


def _interval_test(a, b, na, nb, da, db, strict, eps):
    """Non-coplanar pairs: do the triangles' cuts along the planes' common
    line overlap? Touching counts, except for pairs sharing a vertex
    (``strict``), whose cuts both start at that vertex and must overlap by
    more than the tolerance."""
    line = _cross(na, nb)
    line /= np.sqrt(np.einsum("ij,ij->i", line, line))[:, None]
    lo_a, hi_a = _cut(np.einsum("mkc,mc->mk", a, line), da)
    lo_b, hi_b = _cut(np.einsum("mkc,mc->mk", b, line), db)
    overlap = np.minimum(hi_a, hi_b) - np.maximum(lo_a, lo_b)
    return np.where(strict, overlap > eps, overlap >= -eps)


def _cut(t, d):
    """Interval of line parameters where a triangle, with corner parameters
    ``t`` and signed distances ``d``, meets the other plane."""
    on = d == 0
    lo = np.where(on, t, np.inf).min(axis=1)
    hi = np.where(on, t, -np.inf).max(axis=1)
    for u, v in ((0, 1), (1, 2), (2, 0)):
        crossing = d[:, u] * d[:, v] < 0
        frac = d[:, u] / np.where(crossing, d[:, u] - d[:, v], 1.0)
        tc = t[:, u] + (t[:, v] - t[:, u]) * frac
        lo = np.where(crossing, np.minimum(lo, tc), lo)
        hi = np.where(crossing, np.maximum(hi, tc), hi)
    return lo, hi


def _coplanar_disjoint(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing no vertex: intersecting unless one of the six
    edges' in-plane normals separates them by more than the tolerance."""
    x = np.concatenate([a, b], axis=1)                      # (M, 6, 3)
    edge = x[:, _EDGE_Q] - x[:, _EDGE_P]
    axis = _cross(np.broadcast_to(normal[:, None], edge.shape), edge)
    axis /= np.sqrt(np.einsum("mec,mec->me", axis, axis))[..., None]
    proj = (np.einsum("mec,mpc->mep", axis, x)
            - np.einsum("mec,mec->me", axis, x[:, _EDGE_P])[..., None])  # (M, 6, 6)
    rows = np.arange(6)
    own = proj[:, rows, _EDGE_R]                            # third corner; the edge is at 0
    other = np.take_along_axis(proj, np.broadcast_to(_OTHER, proj.shape[:1] + _OTHER.shape),
                               axis=2)
    separated = ((other.min(axis=2) > np.maximum(own, 0) + eps)
                 | (other.max(axis=2) < np.minimum(own, 0) - eps))
    return ~separated.any(axis=1)


def _coplanar_vertex(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing one vertex: near it each triangle is a wedge;
    they meet elsewhere iff an edge ray of one lies in the other's wedge."""
    ua = _rays(a, np.argmax(shared_a, axis=1))
    ub = _rays(b, np.argmax(shared_b, axis=1))
    return _rays_in_wedge(ua, ub, normal, eps) | _rays_in_wedge(ub, ua, normal, eps)


def _rays(corners, apex):
    """The two edges leaving corner ``apex``, as vectors ``(M, 2, 3)``."""
    rows = np.arange(len(corners))
    p = corners[rows, apex]
    return np.stack([corners[rows, (apex + 1) % 3] - p, corners[rows, (apex + 2) % 3] - p],
                    axis=1)


def _rays_in_wedge(rays, wedge, normal, eps):
    """Does either of ``rays`` lie in the wedge (within ``eps`` of it at its
    far end)?"""
    w0, w1 = wedge[:, 0], wedge[:, 1]
    turn = np.sign(np.einsum("mc,mc->m", _cross(w0, w1), normal))
    w0 = w0 / np.sqrt(np.einsum("mc,mc->m", w0, w0))[:, None]
    w1 = w1 / np.sqrt(np.einsum("mc,mc->m", w1, w1))[:, None]
    inside = np.zeros(len(rays), dtype=bool)
    for r in (rays[:, 0], rays[:, 1]):
        # distances of the ray's far end from the wedge's two edge lines,
        # positive on the wedge's side
        left = turn * np.einsum("mc,mc->m", _cross(w0, r), normal)
        right = turn * np.einsum("mc,mc->m", _cross(r, w1), normal)
        # The tolerance widens both half-planes, which near the apex would also
        # admit rays pointing away from the wedge; the wedge (under 180°) lies
        # ahead of its bisector.
        ahead = np.einsum("mc,mc->m", r, w0 + w1) > 0
        inside |= (left >= -eps) & (right >= -eps) & ahead
    return inside


def _coplanar_edge(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing an edge overlap iff their third corners lie on
    the same side of it."""
    rows = np.arange(len(a))
    third_a = np.argmin(shared_a, axis=1)
    p, q = a[rows, (third_a + 1) % 3], a[rows, (third_a + 2) % 3]
    side_a = _cross(q - p, a[rows, third_a] - p)
    side_b = _cross(q - p, b[rows, np.argmin(shared_b, axis=1)] - p)
    return np.einsum("mc,mc->m", side_a, side_b) > 0
