"""Self-intersection test for triangle meshes, vectorized with numpy.

manifold3d trusts its input to be free of self-intersections, so the build
checks that here.

Broad phase: a uniform grid. Every triangle's bounding box is entered in each
cell it overlaps; a pair of triangles sharing a cell is a candidate, and is
kept only in the one cell that holds the low corner of the two boxes'
intersection, so no sort is needed to remove duplicates. A few large triangles
must not force a coarse grid on everyone, so each triangle lives on the
finest of a hierarchy of grids (cell size doubling) where it spans at most
``_MAX_CELLS`` cells, unless all such large triangles together span fewer
cells than there are triangles; on a coarser level, finer triangles join in
only where that level's own triangles are.

Narrow phase: most candidates are mesh neighbours lying on one side of each
other's plane, which signed corner distances reject first. For the rest, each
triangle is cut with the other's plane and the two cuts, intervals on the
planes' common line, are compared (Möller's interval test); coplanar pairs
are tested in their plane (separating axes; wedges at a shared vertex).

Tolerance: distances within ``rel_tol`` times the model's largest bounding-box
side count as zero, so touching counts as intersecting — except at shared
vertices and edges, which the mesh itself joins:

* a pair sharing an edge is reported only if the two are coplanar and lie on
  the same side of that edge (folded onto each other);
* a pair sharing one vertex is reported only if the two meet somewhere else
  as well, by more than the tolerance;
* triangles with the same three vertices are always reported.

A pair is coplanar when all corners of one lie within the tolerance of the
other's plane. Zero-area triangles (height within the tolerance) have no
plane and are skipped; validation rejects them on input (``ZeroAreaFaceError``).
"""

import numpy as np
from numpy.typing import ArrayLike

from .errors import BadFaceIndexError, NonFiniteVertexError
from .patch_layout import Patches, ranks, region_boundaries, region_table

#: distances below this times the largest bounding-box side count as zero
REL_TOL = 1e-9

# Triangles spanning more grid cells than this move to a coarser level (if
# there are enough of them to be worth it).
_MAX_CELLS = 64
# Raw grid pairs (and triangles or edges of the patch tests) handled at once:
# each chunk's arrays (a few MB) stay in cache, and memory is bounded by the
# per-triangle arrays whatever the mesh.
_CHUNK = 1 << 16
# Relative size of rounding noise in the distances: no tolerance goes below.
_NOISE = 64 * np.finfo(float).eps
# Cell coordinates fit in 20 bits per axis, so a cell key fits in an int64.
_AXIS_CELLS = 1 << 20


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
    where at hand, are ``corner_coordinates(vertices, triangles)`` and
    ``triangle_normals`` of it (only read)."""
    vertices, triangles = _validated(vertices, triangles)
    allowed = size = rows = None
    if patches is not None and len(triangles):
        rows, allowed, size = _unresolved(vertices, triangles, patches, rel_tol, corners,
                                          normals)
    geo = _Geometry(vertices, triangles, rel_tol, rows=rows, size=size)
    if allowed is not None:
        # each row's run looked up once, not once per candidate pair
        allowed = allowed(geo.ids)
    found = []
    n_found = 0
    for i, j in _candidate_pairs(geo):
        if allowed is not None:
            keep = np.flatnonzero(allowed(i, j))
            i, j = i[keep], j[keep]
        i, j = _narrow_phase(geo, i, j)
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


def corner_coordinates(vertices: np.ndarray, triangles: np.ndarray,
                       columns: list[np.ndarray] | None = None) -> list[list[np.ndarray]]:
    """The triangles' corners as contiguous arrays ``p[corner][axis]`` (T,):
    per-coordinate work on them is several times faster than on (T, 3, 3).
    ``columns``: the vertices' coordinates as three arrays, where the caller
    has them."""
    xyz = columns or [np.ascontiguousarray(vertices[:, k]) for k in range(3)]
    return [[np.take(xyz[k], triangles[:, c]) for k in range(3)] for c in range(3)]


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


class _Grid:
    """Boxes (3, M) ``lo`` to ``hi`` on a uniform grid, in the order of the
    cell of their low corner: neighbours in space are then neighbours in
    memory, which makes later gathers cache-friendly. Row ``r`` is box
    ``ids[r]``; ``order`` is the permutation that sorted the input."""

    def __init__(self, lo, hi, ids, size):
        # The grid's extent, with a margin for the rounding of float32 boxes.
        margin = size * 2.0 ** -20
        self.origin = lo.min(axis=1)[:, None] - margin
        self.span = float(np.max(hi.max(axis=1) - self.origin[:, 0])) + margin
        # Cells a little larger than a typical box, so most boxes span at
        # most two cells per axis (the fast case of _cell_entries) and a cell
        # holds a few boxes; the median ignores the few large ones, which
        # move to coarser levels. Never so small that a key overflows.
        extent = hi - lo
        typical = np.median(np.maximum(np.maximum(extent[0], extent[1]), extent[2]))
        del extent
        self.cell = max(1.25 * float(typical), self.span / (_AXIS_CELLS - 2),
                        np.finfo(float).tiny)
        cells_lo, cells_hi = self.cell_range(lo, hi, self.cell)
        self.order = order = np.argsort(self.keys(cells_lo, self.cell), kind="stable")
        self.ids = ids[order]
        self.cells_lo = np.take(cells_lo, order, axis=1)
        self.cells_hi = np.take(cells_hi, order, axis=1)
        # Conservative float32 boxes: half the memory traffic in the box filter.
        self.boxes = np.concatenate(
            [np.nextafter(np.take(lo, order, axis=1).astype(np.float32), np.float32(-np.inf)),
             np.nextafter(np.take(hi, order, axis=1).astype(np.float32), np.float32(np.inf))])

    def cell_range(self, lo, hi, h):
        """Integer coordinates (3, M) of the cells of size h holding lo and hi."""
        return (np.floor((lo - self.origin) / h).astype(np.int64),
                np.floor((hi - self.origin) / h).astype(np.int64))

    def coarse_cell_range(self, rows, h):
        """Cell ranges (3, M) of ``rows`` on a coarser grid, from the boxes:
        any box containing the original one will do."""
        boxes = np.take(self.boxes, rows, axis=1)
        return self.cell_range(boxes[:3], boxes[3:], h)

    def n_axis(self, h):
        return np.int64(self.span / h) + 2

    def keys(self, cells, h):
        """Row-major keys of integer cell coordinates on the grid of size h."""
        n = self.n_axis(h)
        return (cells[0] * n + cells[1]) * n + cells[2]


def box_pairs(lo: np.ndarray, hi: np.ndarray, size: float) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, of boxes (3, M) whose closed boxes overlap
    (or miss by no more than the float32 rounding of their corners)."""
    if lo.shape[1] < 2:
        return np.empty((2, 0), dtype=np.int64)
    grid = _Grid(lo, hi, np.arange(lo.shape[1]), size)
    pairs = [grid.ids[np.stack(c)] for c in _candidate_pairs(grid)]
    pairs = np.concatenate(pairs, axis=1) if pairs else np.empty((2, 0), dtype=np.int64)
    return np.sort(pairs, axis=0)


class _Geometry(_Grid):
    """Arrays for the triangles that have a plane, on the grid of their
    boxes (see ``_Grid``); ``rows``, where given, picks the triangles to
    keep, and ``size`` then sets the tolerance (the whole model's size).

    Arrays are (component, row): the pair tests gather columns and then work
    on contiguous rows, several times faster than on the strided columns of
    (row, component) arrays."""

    def __init__(self, vertices, triangles, rel_tol, rows=None, size=None):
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
        self.eps = max(rel_tol, _NOISE) * size
        self.noise = _NOISE * size
        n, area2, longest = _normals(p)
        # Only triangles with a well-defined plane: height above the tolerance.
        keep = np.flatnonzero(area2 > self.eps * longest)
        del longest
        if not keep.size:
            return
        super().__init__(_gather(lo, keep), _gather(hi, keep),
                         keep if rows is None else rows[keep], size)
        del lo, hi
        rows = keep[self.order]
        # Gathers go straight into the final arrays: no stacked copies. Vertex
        # indices are only compared, so int32 does when it can hold them.
        self.tri = _gather(tri, rows, np.int32 if len(vertices) < 2 ** 31 else np.int64)
        self.corners = _gather([p[c][k] for c in range(3) for k in range(3)], rows)
        # unit normal and offset, so a signed distance is one dot product
        # (row 3 holds twice the area until it becomes the offset)
        self.plane = _gather([n[0], n[1], n[2], area2], rows)
        self.plane[:3] /= self.plane[3]
        self.plane[3] = _dot(self.plane, self.corners[:3])


def triangle_normals(p: list[list[np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Normals (3, T), twice the area long, and twice the areas (T,) of
    triangles with corners ``p[corner][axis]``."""
    n = _cross([p[1][k] - p[0][k] for k in range(3)], [p[2][k] - p[0][k] for k in range(3)])
    return n, np.sqrt(_dot(n, n))


def _normals(p):
    """``triangle_normals`` and the longest edges of the triangles."""
    length2 = [_dot(d, d) for d in ([p[b][k] - p[a][k] for k in range(3)]
                                    for a, b in ((0, 1), (0, 2), (1, 2)))]
    return (*triangle_normals(p), np.sqrt(np.maximum(np.maximum(length2[0], length2[1]),
                                                     length2[2])))


def _gather(arrays, index, dtype=np.float64):
    """(len(arrays), len(index)) array of ``arrays[k][index]``."""
    out = np.empty((len(arrays), len(index)), dtype=dtype)
    for k, a in enumerate(arrays):
        np.take(a, index, out=out[k])
    return out


def _dot(a, b):
    # in place: two temporaries fewer, the same sums
    out = a[0] * b[0]
    out += a[1] * b[1]
    out += a[2] * b[2]
    return out


def _cross(a, b):
    """Cross product of (3, ...) arrays (or lists of three)."""
    out = np.empty((3,) + np.broadcast(a[0], b[0]).shape)
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        np.multiply(a[i], b[j], out=out[k])
        out[k] -= a[j] * b[i]
    return out


# ---------------------------------------------------------------- broad phase

def _candidate_pairs(geo):
    """Yield chunks ``(i, j)`` of row pairs whose bounding boxes overlap, each
    pair exactly once."""
    if len(geo.ids) < 2:
        return
    level = np.zeros(len(geo.ids), dtype=np.int64)
    todo = np.arange(len(geo.ids))
    lo_c, hi_c, h = geo.cells_lo, geo.cells_hi, geo.cell
    while True:
        cells = _n_cells(lo_c, hi_c)
        big = cells > _MAX_CELLS
        # A coarser level costs a pass over all finer triangles: worth it only
        # when the big boxes would make more grid entries than that.
        if cells[big].sum() <= len(geo.ids):
            break
        todo = todo[big]
        level[todo] += 1
        h *= 2
        lo_c, hi_c = geo.coarse_cell_range(todo, h)
    for lev in np.unique(level):
        yield from _level_pairs(geo, level, lev)


def _n_cells(lo_c, hi_c):
    ext = hi_c - lo_c + 1
    return ext[0] * ext[1] * ext[2]


def _cell_entries(geo, rows, h):
    """(row, cell key, low-corner bits) for every cell each row's box
    overlaps. Bit ``a`` is set where the cell is the box's lowest along axis a."""
    if h == geo.cell:
        lo_c, hi_c = np.take(geo.cells_lo, rows, axis=1), np.take(geo.cells_hi, rows, axis=1)
    else:
        lo_c, hi_c = geo.coarse_cell_range(rows, h)
    n = geo.n_axis(h)
    base = geo.keys(lo_c, h)
    ext = hi_c - lo_c
    # Most boxes span one or two cells per axis: one masked copy per corner
    # offset, each already in key order when the rows are.
    small = (ext[0] <= 1) & (ext[1] <= 1) & (ext[2] <= 1)
    shape = ext[0] | ext[1] << 1 | ext[2] << 2
    parts = []
    for dx, dy, dz in np.ndindex(2, 2, 2):
        offset = dx | dy << 1 | dz << 2
        r = np.flatnonzero(small & ((shape & offset) == offset))
        bits = (1 - dx) | (1 - dy) << 1 | (1 - dz) << 2
        parts.append((rows[r], base[r] + (dx * n + dy) * n + dz,
                      np.full(r.size, bits, dtype=np.uint8)))
    big = np.flatnonzero(~small)
    if big.size:
        ex, ey, ez = np.take(ext, big, axis=1) + 1
        count = ex * ey * ez
        local = ranks(count)
        ey, ez = np.repeat(ey, count), np.repeat(ez, count)
        dz = local % ez
        local //= ez
        dy = local % ey
        dx = local // ey
        bits = ((dx == 0).astype(np.uint8) | ((dy == 0).astype(np.uint8) << 1)
                | ((dz == 0).astype(np.uint8) << 2))
        parts.append((np.repeat(rows[big], count),
                      np.repeat(base[big], count) + (dx * n + dy) * n + dz, bits))
    return tuple(np.concatenate(x) for x in zip(*parts))


def _level_pairs(geo, level, lev):
    """Candidate pairs of the triangles on grid level ``lev`` with each other
    and with finer ones, on that level's grid."""
    h = geo.cell * 2.0 ** lev
    tri, key, bits = _cell_entries(geo, np.flatnonzero(level == lev), h)
    finer = np.flatnonzero(level < lev)
    if finer.size:
        # Finer triangles matter only in cells this level's triangles occupy.
        # Sorting on key*2 + passive puts this level's entries first in each
        # cell: pairing each active entry with every later entry of its cell
        # covers active–active and active–finer pairs once each, and no
        # finer–finer pair (those belong to a finer level).
        f_tri, f_key, f_bits = _cell_entries(geo, finer, h)
        keep = np.isin(f_key, key)
        n_active = len(key)
        tri = np.concatenate([tri, f_tri[keep]])
        bits = np.concatenate([bits, f_bits[keep]])
        key = np.concatenate([key, f_key[keep]]) * 2
        key[n_active:] += 1
        order = np.argsort(key, kind="stable")
        key, tri, bits = key[order] >> 1, tri[order], bits[order]
        active = order < n_active
    else:
        order = np.argsort(key, kind="stable")
        key, tri, bits = key[order], tri[order], bits[order]
        active = True
    n = len(key)
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    ends = np.r_[starts[1:], n]
    count = np.repeat(ends, ends - starts) - 1 - np.arange(n)
    count = np.where(active, count, 0)
    cum = np.cumsum(count)
    cuts = np.searchsorted(cum, np.arange(_CHUNK, int(cum[-1]) + _CHUNK, _CHUNK))
    # row and bits in one word: one gather per side of each pair
    code = tri << 3 | bits
    boxes = geo.boxes
    e0 = 0
    for e1 in np.unique(np.r_[cuts + 1, n].clip(max=n)):
        c = count[e0:e1]
        total = int(c.sum())
        if total:
            # every active entry with each later entry of its cell
            first = np.repeat(code[e0:e1], c)
            later = np.take(code, np.arange(total) + np.repeat(
                np.arange(e0 + 1, e1 + 1) - (np.cumsum(c) - c), c))
            # keep the pair only in the cell at the low corner of the boxes' overlap
            keep = np.flatnonzero(((first | later) & 7) == 7)
            i, j = first[keep] >> 3, later[keep] >> 3
            bi, bj = np.take(boxes, i, axis=1), np.take(boxes, j, axis=1)
            overlap = ((bi[0] <= bj[3]) & (bj[0] <= bi[3]) & (bi[1] <= bj[4])
                       & (bj[1] <= bi[4]) & (bi[2] <= bj[5]) & (bj[2] <= bi[5]))
            overlap = np.flatnonzero(overlap)
            yield i[overlap], j[overlap]
        e0 = e1


# --------------------------------------------------------------- narrow phase

def _narrow_phase(geo, i, j):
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
    line = _cross(na, nb)
    sin = np.sqrt(_dot(line, line))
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
            axis = _cross(normal, pts[q] - pts[p])
            axis /= np.sqrt(_dot(axis, axis))
            # the edge itself projects to 0, the triangle to [min(0, far), max(0, far)]
            far = _dot(axis, pts[r] - pts[p])
            proj = [_dot(axis, pts[o] - pts[p]) for o in others]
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
    turn = np.sign(_dot(_cross(w0, w1), normal))
    w0 = w0 / np.sqrt(_dot(w0, w0))
    w1 = w1 / np.sqrt(_dot(w1, w1))
    inside = np.zeros(len(turn), dtype=bool)
    for r in rays:
        # distances of the ray's far end from the wedge's two edge lines,
        # positive on the wedge's side
        left = turn * _dot(_cross(w0, r), normal)
        right = turn * _dot(_cross(r, w1), normal)
        # The tolerance widens both half-planes, which near the apex would also
        # admit rays pointing away from the wedge; the wedge (under 180°) lies
        # ahead of its bisector.
        ahead = _dot(r, w0 + w1) > 0
        inside |= (left >= -eps) & (right >= -eps) & ahead
    return inside


def _coplanar_edge(a, b, normal, shared_a, shared_b, eps):
    """Coplanar pairs sharing an edge overlap iff their third corners lie on
    the same side of it."""
    third_a = np.argmin(shared_a, axis=0)
    p, q = _corner(a, (third_a + 1) % 3), _corner(a, (third_a + 2) % 3)
    side_a = _cross(q - p, _corner(a, third_a) - p)
    side_b = _cross(q - p, _corner(b, np.argmin(shared_b, axis=0)) - p)
    return _dot(side_a, side_b) > 0


# -------------------------------------------------------------------- patches

# A region is certified only if every member triangle's unit normal has more
# than this component along its axis ...
_CONE_MARGIN = 0.01
# ... and each boundary edge turns around its centre by more than this times
# the lengths of its ends' projections (both far above rounding noise).
_TURN_MARGIN = 1e-6
# Patch pairs left unseparated are cut into quarters this many times at most,
# down to runs of this many triangles.
_SPLITS = 3
_MIN_SPLIT = 8


def _contains(sorted_keys, keys):
    """Which ``keys`` occur in ``sorted_keys``."""
    if not len(sorted_keys):
        return np.zeros(len(keys), dtype=bool)
    pos = np.searchsorted(sorted_keys, keys).clip(max=len(sorted_keys) - 1)
    return sorted_keys[pos] == keys


def _certified(xyz, patches, normal, cone):
    """Which regions pass the test in ``Patches``, given the vertices'
    coordinates ``xyz[axis]``, each patch's mean unit normal and the least
    component of its triangles' unit normals along it."""
    reg, mem = patches.region, patches.member
    n_r = len(patches.axis)
    axis = [np.ascontiguousarray(patches.axis[:, k]) for k in range(3)]
    center = [np.ascontiguousarray(patches.center[:, k]) for k in range(3)]
    # (1) each member's cone of normals within the half-space of the axis
    c = _dot([np.take(x, reg) for x in axis], np.take(normal, mem, axis=1))
    m = cone[mem]
    cos = c * m - np.sqrt(np.clip(1 - c * c, 0, 1)) * np.sqrt(np.clip(1 - m * m, 0, 1))
    good = (c > 0) & (m > 0) & (cos > _CONE_MARGIN)
    ok = np.bincount(reg, weights=~good, minlength=n_r) == 0
    # (2) the boundary, a batch of whole regions at a time (the temporaries
    # stay small, and each region's sums are added up as in one go)
    count, start, end = patches.boundary or region_boundaries(patches, normal.shape[1])
    first = np.concatenate([[0], np.cumsum(count)])
    total = np.empty(len(count))
    for r0, r1 in _batches(first):
        e0, e1, n = first[r0], first[r1], count[r0:r1]
        r = np.repeat(np.arange(r1 - r0), n)
        u = [np.repeat(x[r0:r1], n) for x in axis]
        a, b = ([np.take(xyz[k], ends[e0:e1]) - np.repeat(center[k][r0:r1], n)
                 for k in range(3)] for ends in (start, end))
        au, bu = _dot(a, u), _dot(b, u)
        turn = (u[0] * (a[1] * b[2] - a[2] * b[1]) + u[1] * (a[2] * b[0] - a[0] * b[2])
                + u[2] * (a[0] * b[1] - a[1] * b[0]))
        along = _dot(a, b) - au * bu
        positive = turn > _TURN_MARGIN * np.sqrt((_dot(a, a) - au * au) * (_dot(b, b) - bu * bu))
        total[r0:r1] = np.bincount(r, weights=np.arctan2(turn, along), minlength=r1 - r0)
        ok[r0:r1] &= np.bincount(r, weights=~positive, minlength=r1 - r0) == 0
    return ok & (np.abs(total - 2 * np.pi) < np.pi) & (count > 0)


def _batches(first):
    """Consecutive ranges ``(r0, r1)`` of the runs of items ``first[r]`` to
    ``first[r + 1]``, of about ``_CHUNK`` items each (at least one run)."""
    # the run holding every _CHUNK-th item starts a batch
    held = np.searchsorted(first, np.arange(first[0], first[-1], _CHUNK), side="right") - 1
    bounds = np.unique(np.concatenate([[0], held, [len(first) - 1]])).tolist()
    return list(zip(bounds[:-1], bounds[1:]))


def _frames(normal, along):
    """Orthonormal frames (3 axes, 3 components, M): the first axis is
    ``normal`` (3, M; unit, or zero for a patch of no area), the second
    ``along`` (3, M) made perpendicular to it, or where ``along`` has no part
    across the normal (an edge along it, or of no length), the coordinate
    axis farthest from the normal, made so."""
    along = np.array(along, dtype=np.float64)
    # in units of its largest component: a tiny edge's squares would underflow into
    # subnormals and its direction come out askew (the frame is normalised anyway)
    scale = np.abs(along).max(axis=0)
    along /= np.where(scale > 0, scale, 1.0)
    edge = np.sqrt(_dot(along, along))
    along -= _dot(along, normal) * normal
    length = np.sqrt(_dot(along, along))
    parallel = np.flatnonzero(length <= 1e-9 * edge)
    if parallel.size:
        n = normal[:, parallel]
        axis = np.zeros_like(n)
        axis[np.argmin(np.abs(n), axis=0), np.arange(parallel.size)] = 1.0
        axis -= _dot(axis, n) * n
        along[:, parallel] = axis
        length[parallel] = np.sqrt(_dot(axis, axis))
    along /= length
    return np.stack([normal, along, _cross(normal, along)])


def _separated(p, runs, normal, extent, box, i, j, eps):
    """Which patch pairs (i, j) a plane separates by more than ``eps``, from
    boxes in each patch's own frame (its mean normal, then its first edge):
    planes across either's mean normal, across the first one's frame or
    across the line between their centres. ``p[corner][axis]`` are the
    triangles' corners, ``runs`` (start, count) each patch's triangles among
    them, ``extent`` (lo, hi) each patch's corners' projections onto its
    normal.

    A first pass bounds each box across the normal by the patch's ordinary
    bounding box ``box`` (lo, hi); only the pairs it leaves get the exact
    extents from the corners (the normal's is exact from the start)."""
    start, count = runs
    frame = _frames(normal, [p[1][k][start] - p[0][k][start] for k in range(3)])
    # the box across the normal contains the bounding box's projection
    centre, half = (box[0] + box[1]) / 2, (box[1] - box[0]) / 2
    mid = np.einsum("akp,kp->ap", frame, centre)
    reach = np.einsum("akp,kp->ap", np.abs(frame), half)
    lo, hi = mid - reach, mid + reach
    lo[0], hi[0] = extent
    apart = _apart(frame, lo, hi, i, j, eps)
    rest = np.flatnonzero(~apart)
    if rest.size:
        used = np.unique(np.concatenate([i[rest], j[rest]]))
        for r0, r1, _, q, offsets in _run_batches(p, start[used], count[used]):
            u = used[r0:r1]
            axes = [[np.repeat(frame[a, k, u], count[u]) for k in range(3)] for a in (1, 2)]
            lo[1:, u], hi[1:, u] = _extent(q, axes, offsets)
        apart[rest] = _apart(frame, lo, hi, i[rest], j[rest], eps)
    return apart


def _extent(p, axes, starts):
    """Least and greatest projections (len(axes), runs) of the triangles'
    corners ``p[corner][axis]`` onto each of ``axes`` (per-triangle
    directions, (3, T) each), over the runs of triangles from ``starts``."""
    lo, hi = np.empty((2, len(axes), len(starts)))
    for a, u in enumerate(axes):
        proj = [_dot(p[c], u) for c in range(3)]
        lo[a] = np.minimum.reduceat(np.minimum(np.minimum(proj[0], proj[1]), proj[2]), starts)
        hi[a] = np.maximum.reduceat(np.maximum(np.maximum(proj[0], proj[1]), proj[2]), starts)
    return lo, hi


def _apart(frame, lo, hi, i, j, eps):
    """The test of ``_separated`` on boxes ``lo`` to ``hi`` (3, patches) in
    the patches' ``frame``s."""
    centre = np.einsum("ap,akp->kp", (lo + hi) / 2, frame)
    half = (hi - lo) / 2
    # each side's frame and half box gathered once, for all five planes
    sides = [(frame[:, :, x], half[:, x]) for x in (i, j)]
    fi = sides[0][0]
    # the two mean normals, and the line between the centres as seen along
    # the first (it parts neighbours on one sheet)
    gap_vector = centre[:, j] - centre[:, i]
    n0 = fi[0]
    line = gap_vector - _dot(gap_vector, n0) * n0
    with np.errstate(invalid="ignore", divide="ignore"):
        line /= np.sqrt(_dot(line, line))
    apart = np.zeros(len(i), dtype=bool)
    for u in (n0, sides[1][0][0], line, fi[1], fi[2]):
        reach = [_dot(np.abs(np.einsum("kp,akp->ap", u, f)), h) for f, h in sides]
        # the sign of the centres' difference does not matter here
        gap = np.abs(_dot(u, gap_vector))
        apart |= gap - reach[0] - reach[1] > eps
    return apart


def _run_batches(p, start, count):
    """Per-triangle arrays ``p[c][k]`` (such as corners) of runs of
    triangles, a batch of whole runs at a time: yields ``(r0, r1, rows, q,
    offsets)`` for runs ``r0:r1`` (triangles ``start[r]`` on, ``count[r]`` of
    them; never none), where ``rows`` (a slice where they follow each other)
    are their triangles one run after another, ``q[c][k]`` those triangles'
    entries and ``offsets`` where each run starts among them."""
    first = np.concatenate([[0], np.cumsum(count)])
    for r0, r1 in _batches(first):
        n, offsets = count[r0:r1], first[r0:r1] - first[r0]
        s = start[r0:r1]
        if (s[1:] == s[:-1] + n[:-1]).all():
            rows = slice(s[0], s[0] + first[r1] - first[r0])
            q = [[x[rows] for x in c] for c in p]
        else:
            rows = np.repeat(s - offsets, n) + np.arange(first[r1] - first[r0])
            q = [[np.take(x, rows) for x in c] for c in p]
        yield r0, r1, rows, q, offsets


def _measured(p, cross, runs, area2=None):
    """Per run of triangles (``runs``: start, count), with corners
    ``p[corner][axis]`` and normals ``cross`` (3, T): the bounding box (lo,
    hi) (3, runs); the unit mean normal (3, runs) (a run without one gets
    none: nothing is cleared with it); the least and greatest projections
    (2, runs) of the corners onto it; and, given twice the areas ``area2``,
    the least component along it of the triangles' unit normals (else None)."""
    start, count = runs
    lo, hi, normal = np.empty((3, 3, len(start)))
    extent = np.empty((2, len(start)))
    cone = None if area2 is None else np.empty(len(start))
    for r0, r1, rows, q, offsets in _run_batches(p, start, count):
        for k in range(3):
            x = q[0][k], q[1][k], q[2][k]
            lo[k, r0:r1] = np.minimum.reduceat(np.minimum(np.minimum(x[0], x[1]), x[2]), offsets)
            hi[k, r0:r1] = np.maximum.reduceat(np.maximum(np.maximum(x[0], x[1]), x[2]), offsets)
        c = cross[:, rows]
        n = np.add.reduceat(c, offsets, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            n /= np.sqrt(_dot(n, n))
        normal[:, r0:r1] = n
        along = [np.repeat(x, count[r0:r1]) for x in n]
        extent[:, r0:r1] = np.concatenate(_extent(q, [along], offsets))
        if area2 is not None:
            with np.errstate(invalid="ignore", divide="ignore"):
                cone[r0:r1] = np.minimum.reduceat(_dot(c, along) / area2[rows], offsets)
    return lo, hi, normal, extent, cone


def _split(p, cross, i, j, runs, split, eps):
    """One refinement of the run pairs ``(i, j)`` that ``_separated`` left:
    every run that may ``split`` is cut into quarters (a block of subdivided
    faces is numbered so that its quarters are the blocks of its children),
    and of the pairs of parts only those are kept whose boxes meet and that
    no plane separates. ``runs`` is (start, count, ...) per run; returns the
    kept pairs, the parts as (start, count, lo, hi) and which of them may
    split."""
    start, count = runs[:2]
    used, inv = np.unique(np.concatenate([i, j]), return_inverse=True)
    parts = np.where(split[used] & (count[used] >= _MIN_SPLIT), 4, 1)
    owner = np.repeat(np.arange(len(used)), parts)
    k, n = ranks(parts), parts[owner]
    s0, c0 = start[used][owner], count[used][owner]
    sub_start = s0 + c0 * k // n
    sub_count = s0 + c0 * (k + 1) // n - sub_start
    # every part of one run against every part of the other
    a, b = inv[:len(i)], inv[len(i):]
    m = parts[a] * parts[b]
    pair = np.repeat(np.arange(len(a)), m)
    r, across = ranks(m), parts[b][pair]
    base = np.cumsum(parts) - parts
    si, sj = base[a][pair] + r // across, base[b][pair] + r % across
    lo, hi, normal, extent, _ = _measured(p, cross, (sub_start, sub_count))
    lo -= eps
    hi += eps
    meet = np.ones(len(si), dtype=bool)
    for x in range(3):
        meet &= (lo[x, si] <= hi[x, sj]) & (lo[x, sj] <= hi[x, si])
    si, sj = si[meet], sj[meet]
    if len(si):
        keep = ~_separated(p, (sub_start, sub_count), normal, extent, (lo, hi), si, sj, eps)
        si, sj = si[keep], sj[keep]
    return si, sj, (sub_start, sub_count, lo, hi), split[used][owner]


def _unresolved(vertices, tri, patches, rel_tol, corners=None, normals=None):
    """What is left to test once certified regions and separated patch pairs
    are cleared: (triangle rows, test of which of their pairs given the ids of
    the rows kept, model size)."""
    first = patches.first
    n_p = len(first) - 1
    count = np.diff(first)
    starts = first[:-1]
    p = corner_coordinates(vertices, tri) if corners is None else corners
    cross, area2 = triangle_normals(p) if normals is None else normals
    lo, hi, normal, extent, cone = _measured(p, cross, (starts, count), area2)
    size = float(np.max(hi.max(axis=1) - lo.min(axis=1)))
    eps = max(rel_tol, _NOISE) * size
    lo -= eps
    hi += eps
    certified = _certified([np.ascontiguousarray(vertices[:, k]) for k in range(3)], patches,
                           normal, cone)
    table = region_table(patches.region, patches.member, n_p, keep=certified)
    i, j = box_pairs(lo, hi, size)
    shared = ((table[i][:, :, None] == table[j][:, None, :]) & (table[i] >= 0)[:, :, None])
    keep = np.flatnonzero(~shared.any(axis=(1, 2)))
    i, j = i[keep], j[keep]
    if len(i):
        keep = np.flatnonzero(~_separated(p, (starts, count), normal, extent, (lo, hi), i, j,
                                          eps))
        i, j = i[keep], j[keep]
    # a patch in no certified region keeps all pairs within itself: it stays whole
    alone = np.flatnonzero(table[:, 0] < 0)
    runs, split = (starts, count, lo, hi), table[:, 0] >= 0
    for _ in range(_SPLITS):
        if not len(i):
            break
        i, j, runs, split = _split(p, cross, i, j, runs, split, eps)
    # runs: the pairs' parts, then the lone patches
    part_start, part_count, part_lo, part_hi = runs
    start = np.concatenate([part_start, starts[alone]])
    run_count = np.concatenate([part_count, count[alone]])
    lo = np.concatenate([part_lo, lo[:, alone]], axis=1)
    hi = np.concatenate([part_hi, hi[:, alone]], axis=1)
    lone = len(part_start) + np.arange(len(alone))
    # the triangles of each pair's runs that reach into the other's box
    own, other = np.concatenate([i, j, lone]), np.concatenate([j, i, lone])
    # each triangle's box once (a run pairs with several), in the order of
    # the runs used, and which triangle it is
    used, inv = np.unique(own, return_inverse=True)
    n_used = run_count[used]
    base = np.cumsum(n_used) - n_used
    tri_box = np.empty((2, 3, int(n_used.sum())))
    for r0, r1, _, q, offsets in _run_batches(p, start[used], n_used):
        t = slice(base[r0], base[r0] + int(n_used[r0:r1].sum()))
        for k in range(3):
            x = q[0][k], q[1][k], q[2][k]
            np.minimum(np.minimum(x[0], x[1]), x[2], out=tri_box[0, k, t])
            np.maximum(np.maximum(x[0], x[1]), x[2], out=tri_box[1, k, t])
    tri_row = np.repeat(start[used] - base, n_used) + np.arange(tri_box.shape[2])
    reaching = [np.empty(0, dtype=np.int64)]
    for r0, r1, boxes, b, _ in _run_batches(tri_box, base[inv], run_count[own]):
        o = np.repeat(other[r0:r1], run_count[own[r0:r1]])
        reach = np.ones(len(o), dtype=bool)
        for k in range(3):
            reach &= (b[0][k] <= hi[k, o]) & (b[1][k] >= lo[k, o])
        reaching.append(tri_row[boxes][reach])
    rows = np.unique(np.concatenate(reaching))
    # runs are disjoint, so a triangle's run is the last one starting at or before it
    n_t = np.int64(len(tri))
    a, b = start[own], start[other]
    keys = np.unique(np.minimum(a, b) * n_t + np.maximum(a, b))
    run_starts = np.unique(a)

    def allowed(ids):
        """The test of which pairs ``(i, j)`` of the triangles ``ids`` are left."""
        run = run_starts[np.searchsorted(run_starts, ids, side="right") - 1]

        def test(i, j):
            a, b = run[i], run[j]
            return _contains(keys, np.minimum(a, b) * n_t + np.maximum(a, b))
        return test

    return rows, allowed, size
