"""Whether two points of a surface are close along it: the test that tells
walls facing each other across air from the two sides of a concave crease.

Two points ``p`` (on triangle ``fa``) and ``q`` (on ``fb``) are *close
along the surface* when a path on the mesh from ``p`` to ``q`` no longer than
a limit exists. Paths run from ``p`` straight to a corner of ``fa``, along
the links of ``EdgeGraph`` (edges, and straight lines across two triangles
unfolded), and from a corner of ``fb`` straight to ``q``: never shorter than
the true shortest path on the surface, longer by the links' zigzag (a few
per cent) and the legs through corners (up to a triangle's size). Without
the legs (corner to corner) a path is at most two triangles' sizes shorter
than the true one: the measure that never makes a crease look longer.

The search is vectorized over many pairs at once: per pair an A* front on
the links, expanded a band of lengths at a time, pruned where the length so
far plus the straight distance still to go exceeds the limit (so each pair
explores only an ellipse around its two points), and dropped as soon as it
reaches ``fb``. Blender has no scipy, so no ``csgraph``."""

from functools import cached_property

import numpy as np

from .findings import edge_neighbours
from .neighbours import run_starts, stable_order
from .vectors import column_bounds, row_norms

#: pairs searched at once (each holds the front of its ellipse)
CHUNK = 1 << 10


class Links:
    """Links between the vertices as adjacency lists (CSR), made from
    ``triangles``: the links leaving vertex ``i`` reach ``next[start[i]:start[i
    + 1]]``, ``length`` long. Along every edge, and across every edge a link
    between the two corners opposite it, as long as the straight line between
    them with the two triangles unfolded flat, where that line crosses the
    edge: paths then run in twice as many directions, and zigzag far less than
    along edges alone (on a mesh of long, thin triangles, edges alone give
    half as much again as the true distance)."""

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray):
        v, tri = vertices, triangles
        a, b = tri.ravel(), tri[:, [1, 2, 0]].ravel()
        c, d, across = unfolded(v, tri)
        length = row_norms(v[a] - v[b])
        a, b = np.r_[a, b, c, d], np.r_[b, a, d, c]
        length = np.r_[length, length, across, across]
        n = len(v)
        # one link per (a, b), the shortest
        order = stable_order(a * n + b)
        key = (a * n + b)[order]
        starts = run_starts(key)[:-1]
        key = key[starts]
        self.length = np.minimum.reduceat(length[order], starts) if len(key) else length
        self.start, self.next = np.searchsorted(key // n, np.arange(n + 1)), key % n

    @cached_property
    def band(self) -> float:
        """The lengths of the links a search expands per round: the median link."""
        return float(np.median(self.length)) if len(self.length) else 1.0


class EdgeGraph:
    """The links of a mesh (``Links``): all of them (``links``, built on first
    use, since most pieces have no pair to search), or those around a few
    places (``around``)."""

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray):
        self.vertices = np.asarray(vertices, float)
        self.triangles = np.asarray(triangles, np.int64)
        #: triangles the local links (``around``) have been made of so far
        self.taken = 0
        self._cells = None  # the grid ``_near`` marks, set on its first use

    @cached_property
    def links(self) -> Links:
        return Links(self.vertices, self.triangles)

    def around(self, centre: np.ndarray, radius: np.ndarray) -> Links:
        """Links as ``links`` has them for every vertex within ``radius[k]`` of
        some ``centre[k]`` (others may lack some): made of the triangles at
        those vertices and those across their edges, which hold every link
        they have. Once such local links have been made of half as many
        triangles as the mesh has, all of them instead (and from then on)."""
        if "links" in self.__dict__:
            return self.links
        tri = self.triangles
        near = self._near(centre, radius)
        at = near[tri[:, 0]] | near[tri[:, 1]] | near[tri[:, 2]]
        # and the triangles across their edges: those at any of their corners
        ring = np.zeros(len(self.vertices), bool)
        ring[tri[at]] = True
        sub = tri[ring[tri[:, 0]] | ring[tri[:, 1]] | ring[tri[:, 2]]]
        self.taken += len(sub)
        if 2 * self.taken >= len(tri):
            return self.links
        return Links(self.vertices, sub)

    def _near(self, centre: np.ndarray, radius: np.ndarray) -> np.ndarray:
        """Per vertex: whether it lies in a cell of a grid over the mesh's box
        that the box of a ball (``centre``, ``radius``) reaches (every vertex
        in the balls, and some more). The cells are as wide as the first
        call's median radius, halved (at most 256 to a side), each vertex's cell kept."""
        v = self.vertices
        if self._cells is None:
            lo, hi = column_bounds(v)
            cell = max(float(np.median(radius)) / 2, float((hi - lo).max()) / 256, 1e-300)
            dims = np.floor((hi - lo) / cell).astype(np.int64) + 1
            ijk = np.minimum(np.floor((v - lo) / cell).astype(np.int64), dims - 1)
            self._cells = lo, cell, dims, (ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]
        lo, cell, dims, key = self._cells
        first, last = (np.clip(np.floor((centre + sign * radius[:, None] - lo) / cell), 0, dims - 1
                               ).astype(np.int64) for sign in (-1, 1))
        size = last - first + 1
        count = size.prod(axis=1)
        ball = np.repeat(np.arange(len(centre)), count)
        r = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        ijk = first[ball] + np.stack([r // (size[ball, 1] * size[ball, 2]),
                                      r // size[ball, 2] % size[ball, 1], r % size[ball, 2]], 1)
        marked = np.zeros(int(np.prod(dims)), bool)
        marked[(ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]] = True
        return marked[key]


def unfolded(v: np.ndarray, triangles: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The corners (c, d) opposite each edge shared by two triangles whose
    straight line, the two unfolded flat, crosses it, and its length."""
    fa, fb = edge_neighbours(triangles)
    ta, tb = triangles[fa], triangles[fb]
    # each triangle's third corner (the one not in the other), and the shared edge's ends
    rows = np.arange(len(fa))

    def third(t, other):
        alone = [~((t[:, i] == other[:, 0]) | (t[:, i] == other[:, 1]) | (t[:, i] == other[:, 2]))
                 for i in range(3)]
        return np.where(alone[0], 0, np.where(alone[1], 1, 2))

    k = third(ta, tb)
    c, d = ta[rows, k], tb[rows, third(tb, ta)]
    e_a, e_b = ta[rows, (k + 1) % 3], ta[rows, (k + 2) % 3]
    ends = np.stack([np.minimum(e_a, e_b), np.maximum(e_a, e_b)], axis=1)
    e0, e1 = v[ends[:, 0]], v[ends[:, 1]]
    axis = e1 - e0
    span = row_norms(axis)
    axis = axis / np.maximum(span, 1e-300)[:, None]
    # each third corner in the plane: along the edge, and its distance off it
    along_c, along_d = [np.einsum("ij,ij->i", v[x] - e0, axis) for x in (c, d)]
    off_c = row_norms(v[c] - e0 - along_c[:, None] * axis)
    off_d = row_norms(v[d] - e0 - along_d[:, None] * axis)
    # the unfolded line crosses the edge's line where it meets x = along at y = 0
    cross = along_c + (along_d - along_c) * off_c / np.maximum(off_c + off_d, 1e-300)
    ok = (cross > 0) & (cross < span) & (off_c + off_d > 0)
    return c[ok], d[ok], np.hypot(along_d - along_c, off_c + off_d)[ok]


def close_along(graph: EdgeGraph, p: np.ndarray, fa: np.ndarray, q: np.ndarray,
                fb: np.ndarray, limit: np.ndarray, legs: bool = True) -> np.ndarray:
    """Per pair ``k``: whether a path on the surface from ``p[k]`` (on triangle
    ``fa[k]``) to ``q[k]`` (on ``fb[k]``) is at most ``limit[k]`` long.
    Without ``legs`` the straight legs between the points and the corners of
    their triangles count nothing: the path runs from a corner of ``fa`` to
    one of ``fb``, at most two triangles' sizes shorter than the true one.
    Only the links around the pairs are made (``EdgeGraph.around``): a search
    admits only vertices x with |c - x| + |x - q| within its limit and slack
    (c a corner of ``fa``), within half of that of the midpoint of c and q."""
    out = np.zeros(len(p), bool)
    if not len(p):
        return out
    v, tri = graph.vertices, graph.triangles
    start_leg = np.linalg.norm(v[tri[fa]] - p[:, None], axis=2).max(axis=1)
    slack = 0.0 if legs else np.linalg.norm(v[tri[fb]] - q[:, None], axis=2).max(axis=1)
    reach = (limit + slack + start_leg) / 2
    links = graph.around((p + q) / 2, reach + 1e-6 * (1 + reach))  # (and a hair for rounding)
    for lo in range(0, len(p), CHUNK):
        s = slice(lo, lo + CHUNK)
        out[s] = _close_along(graph, links, p[s], fa[s], q[s], fb[s], limit[s], legs)
    return out


def _close_along(graph, links, p, fa, q, fb, limit, legs):
    v, tri = graph.vertices, graph.triangles
    n_v, m = len(v), len(p)
    # the corners of fb, the leg from each to q, and the least still to go
    # from x: |x - q| less the longest leg not counted
    ends = tri[fb]
    end_leg = np.linalg.norm(v[ends] - q[:, None], axis=2)
    slack = np.zeros(m) if legs else end_leg.max(axis=1)
    end_leg = end_leg if legs else np.zeros_like(end_leg)
    found = np.zeros(m, bool)

    def admit(pair, at, g):
        """The entries (pair, vertex, length so far) still worth expanding, with
        that length plus the least still to go; the pairs they arrive for found."""
        f = g + row_norms(v[at] - q[pair]) - slack[pair]
        live = (f <= limit[pair]) & ~found[pair]
        pair, at, g, f = pair[live], at[live], g[live], f[live]
        # arrived: at a corner of fb, within the limit with its leg
        corner = ends[pair] == at[:, None]
        arrived = corner.any(axis=1)
        arrived[arrived] = g[arrived] + (end_leg[pair[arrived]] * corner[arrived]).sum(1) \
            <= limit[pair[arrived]]
        found[pair[arrived]] = True
        keep = ~found[pair]
        return pair[keep], at[keep], g[keep], f[keep]

    at = tri[fa].ravel()
    start = np.repeat(np.arange(m), 3)
    pair, at, g, f = admit(start, at, row_norms(v[at] - p[start]) if legs
                           else np.zeros(3 * m))
    # the best length known per (pair, vertex), sorted by key
    seen_key, seen_g = np.zeros(0, np.int64), np.zeros(0)
    # entries expanded per round: those within a band of the least estimate of their
    # pair (A* by bands), so that few are reached first by a longer path
    band = links.band
    while len(pair):
        # one entry per (pair, vertex), the shortest, and only where it beats what is known
        key = pair * n_v + at
        order = stable_order(key)
        key = key[order]
        runs = run_starts(key)[:-1]
        key = key[runs]
        g, f = np.minimum.reduceat(g[order], runs), np.minimum.reduceat(f[order], runs)
        pair, at = key // n_v, key % n_v
        where = np.minimum(np.searchsorted(seen_key, key), max(len(seen_key) - 1, 0))
        known = seen_key[where] == key if len(seen_key) else np.zeros(len(key), bool)
        better = ~known
        better[known] = g[known] <= seen_g[where[known]]
        seen_g[where[known & better]] = g[known & better]
        at_new = np.searchsorted(seen_key, key[~known])
        seen_key = np.insert(seen_key, at_new, key[~known])
        seen_g = np.insert(seen_g, at_new, g[~known])
        pair, at, g, f = pair[better], at[better], g[better], f[better]
        if not len(pair):
            break
        # expand the band; the rest waits (unless its pair is found meanwhile)
        least = np.full(m, np.inf)
        np.minimum.at(least, pair, f)
        now = f <= least[pair] + band
        wait = ~now
        pair_w, at_w, g_w, f_w = pair[wait], at[wait], g[wait], f[wait]
        pair, at, g = pair[now], at[now], g[now]
        count = links.start[at + 1] - links.start[at]
        edge = np.repeat(links.start[at] - np.cumsum(count) + count, count) + np.arange(count.sum())
        pair, at, g, f = admit(np.repeat(pair, count), links.next[edge],
                               np.repeat(g, count) + links.length[edge])
        wait = ~found[pair_w]
        pair, at = np.r_[pair_w[wait], pair], np.r_[at_w[wait], at]
        g, f = np.r_[g_w[wait], g], np.r_[f_w[wait], f]
    return found
