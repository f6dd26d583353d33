"""Fixed-radius neighbours in numpy, without scipy: points binned into a
uniform grid of cubic cells, sorted by cell key, so that every point within
``radius`` (at most a cell) of a query lies in the query's cell or the 26
cells around it. Candidate pairs are gathered a bounded batch at a time,
however many points crowd one cell (a tiny piece of many triangles).

The queries of one cell look up its neighbours together, and only those the
box of their queries comes within ``radius`` of. With normals on both sides,
a cell is skipped when no normal in it can point against a query's (each
cell knows the mean of its normals and their spread): on a smooth wall,
the cells of the wall a query starts from. Then, query by query, a cell is
skipped when no normal in it points against that query's own, or when the
box of its points lies beyond the radius. ``CellGrid.within`` gathers the
candidate pairs a chunk of queries at a time and keeps those within the
radius, so memory stays bounded by the batch."""

from collections.abc import Iterator
from itertools import product

import numpy as np

from .vectors import column_bounds, row_norms

#: queries whose cells are looked up at once
CHUNK = 1 << 15
#: candidate pairs gathered at once, at most (about 60 bytes each at the peak)
MAX_PAIRS = 1 << 18
#: grids of at most this many cells (empty ones too) look cells up in a dense table
DENSE_CELLS = 1 << 24
_OFFSETS = np.array(list(product((-1, 0, 1), repeat=3)), dtype=np.int64)


def stable_order(keys: np.ndarray) -> np.ndarray:
    """``np.argsort(keys, kind="stable")`` of non-negative integer keys, sorting
    the values ``key·n + position`` instead where they fit in 63 bits (several
    times faster than an indirect stable sort)."""
    n = len(keys)
    if not n or int(keys.max()) >= (1 << 62) // n:
        return np.argsort(keys, kind="stable")
    return np.sort(keys * n + np.arange(n)) % n


def run_starts(sorted_keys: np.ndarray) -> np.ndarray:
    """Where each run of equal values starts in ``sorted_keys``, and its end (k + 1,)."""
    n = len(sorted_keys)
    if not n:
        return np.zeros(1, np.int64)
    return np.r_[0, np.flatnonzero(sorted_keys[1:] != sorted_keys[:-1]) + 1, n].astype(np.int64)


def cones(normals: np.ndarray, starts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per run ``normals[starts[g]:starts[g + 1]]`` of unit normals (no run
    empty) the mean direction (k, 3) and the largest angle a member makes
    with it (k,)."""
    first = starts[:-1]
    total = np.add.reduceat(normals, first, axis=0)
    length = row_norms(total)
    mean = total / np.maximum(length, 1e-300)[:, None]
    size = np.diff(starts)
    dots = np.einsum("ij,ij->i", normals, np.repeat(mean, size, axis=0))
    least = np.minimum.reduceat(dots, first)
    spread = np.where(length > 1e-9, np.arccos(np.clip(least, -1, 1)), np.pi)
    return mean, spread


def may_face(mean_a: np.ndarray, spread_a: np.ndarray, mean_b: np.ndarray,
             spread_b: np.ndarray) -> np.ndarray:
    """Whether some direction within ``spread_a`` of ``mean_a`` and some within
    ``spread_b`` of ``mean_b`` point against each other (dot product < 0)."""
    spread = spread_a + spread_b
    return (np.einsum("ij,ij->i", mean_a, mean_b) < np.sin(np.minimum(spread, np.pi / 2))) \
        | (spread >= np.pi / 2)


def runs(first: np.ndarray, count: np.ndarray) -> np.ndarray:
    """first[0], first[0] + 1, ..., first[0] + count[0] - 1, first[1], ..."""
    total = int(count.sum())
    return np.repeat(first - (np.cumsum(count) - count), count) + np.arange(total)


def _box_gaps(box_lo: np.ndarray, box_hi: np.ndarray) -> list[list[np.ndarray]]:
    """Per axis ``a`` and offset ``o`` (-1, 0, 1, indexed ``o + 1``) along it, the
    squared gap from each box (m, 3) of ``[box_lo, box_hi]`` to the cell
    spanning ``[o, o + 1]`` on that axis (0 where they overlap): computed once
    per axis, not once per offset of the 27 around."""
    return [[np.square(np.maximum(0, np.maximum(o - box_hi[:, a], box_lo[:, a] - (o + 1))))
             for o in (-1.0, 0.0, 1.0)] for a in range(3)]


class CellGrid:
    """``points`` (n, 3) binned into cubic cells of side ``cell``; with their
    unit ``normals``, queries may ask only for points facing them."""

    def __init__(self, points: np.ndarray, cell: float, normals: np.ndarray | None = None):
        self.points = np.ascontiguousarray(points, dtype=np.float64)
        if not cell > 0:
            raise ValueError(f"the cell size must be positive, not {cell}")
        self.cell = float(cell)
        lo, hi = column_bounds(self.points) if len(self.points) else (np.zeros(3),) * 2
        # two empty cells of border all round: a query clipped into the inner
        # one is farther than a cell from every point, and its neighbours exist
        self.origin = lo - 2 * self.cell
        self.dims = np.floor((hi - self.origin) / self.cell).astype(np.int64) + 3
        keys = self.keys(self.points)
        self.order = stable_order(keys)
        keys = keys[self.order]
        self.starts = run_starts(keys)
        self.cells = keys[self.starts[:-1]]
        # a dense table from cell key to occupied cell (-1: empty) where it is small
        self.table = None
        if self.n_cells <= DENSE_CELLS:
            self.table = np.full(self.n_cells, -1, dtype=np.int32)
            self.table[self.cells] = np.arange(len(self.cells))
        # per occupied cell, the box of its points and (with normals) their cone, a run
        # of cells at a time, so that the points and normals are not copied whole
        parts = np.searchsorted(self.starts, np.arange(0, len(keys), CHUNK * 8))
        bounds = np.r_[np.unique(parts), len(self.cells)] if len(self.cells) else [0]
        runs_of = [(self.order[self.starts[a]:self.starts[b]], self.starts[a:b + 1] - self.starts[a])
                   for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
        boxes = [(np.minimum.reduceat(self.points[at], first[:-1]),
                  np.maximum.reduceat(self.points[at], first[:-1])) for at, first in runs_of]
        self.box_lo, self.box_hi = (np.concatenate(x) for x in zip(*boxes)) if boxes else \
            (np.zeros((0, 3)), np.zeros((0, 3)))
        self.cones = None
        if normals is not None and len(self.cells):
            normals = np.asarray(normals, float)
            pieces = [cones(normals[at], first) for at, first in runs_of]
            self.cones = tuple(np.concatenate(x) for x in zip(*pieces))

    @property
    def n_cells(self) -> int:
        """Cells in the grid's box, empty ones too."""
        return int(np.prod(self.dims))

    def index(self, x: np.ndarray) -> np.ndarray:
        """Integer cell coordinates (m, 3) of ``x``; those outside the grid
        are clipped to the inner cells of its empty border."""
        f = x - self.origin
        f /= self.cell
        np.floor(f, out=f)
        np.maximum(f, 1, out=f)
        np.minimum(f, self.dims - 2, out=f)  # (not np.clip: several times slower)
        return f.astype(np.int64)

    def occupied(self, key: np.ndarray) -> np.ndarray:
        """The occupied cell (an index into ``cells``) of each key, -1 if empty."""
        if self.table is not None:
            return self.table[key]
        at = np.minimum(np.searchsorted(self.cells, key), len(self.cells) - 1)
        return np.where(self.cells[at] == key, at, -1)

    def keys(self, x: np.ndarray) -> np.ndarray:
        """``key(index(x))``, a chunk at a time (the cell coordinates of all at
        once would take three times the bytes of the keys)."""
        return np.concatenate([np.zeros(0, np.int64)] + [
            self.key(self.index(x[lo:lo + CHUNK * 8])) for lo in range(0, len(x), CHUNK * 8)])

    def key(self, ijk: np.ndarray) -> np.ndarray:
        return (ijk[:, 0] * self.dims[1] + ijk[:, 1]) * self.dims[2] + ijk[:, 2]

    def _links(self, x: np.ndarray, qkey: np.ndarray, radius: float,
               normals: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per link (the queries ``x`` of one cell, given in the order of their
        cell keys ``qkey``, with the points of one cell their ball reaches,
        and, with ``normals``, that may face them): where its queries start,
        how many, the cell."""
        # the queries of one cell look up its neighbours together
        gstarts = run_starts(qkey)
        gfirst, gsize = gstarts[:-1], np.diff(gstarts)
        group = np.repeat(np.arange(len(gfirst)), gsize)
        gkey = qkey[gfirst]
        gijk = np.stack([gkey // (self.dims[1] * self.dims[2]),
                         gkey // self.dims[2] % self.dims[1], gkey % self.dims[2]], axis=1)
        # the box of each group's queries, in cell units from the group's cell
        local = (x - self.origin) / self.cell - gijk[group]
        box_lo = np.minimum.reduceat(local, gfirst)
        box_hi = np.maximum.reduceat(local, gfirst)
        reach2 = (radius / self.cell) ** 2
        gap2 = _box_gaps(box_lo, box_hi)
        if normals is not None:
            gmean, gspread = cones(np.asarray(normals, float), gstarts)
        groups, cells = [], []
        for off in _OFFSETS:
            # skip the cell at ``off`` if the box is farther (the squares summed in
            # the order einsum("ij,ij->i") sums them: the same links, to the last bit)
            a0, a1, a2 = off + 1
            g = np.flatnonzero(gap2[0][a0] + gap2[2][a2] + gap2[1][a1] <= reach2)
            # (a key is linear in the cell's coordinates: the neighbour's is the
            # group's plus the offset's)
            at = self.occupied(gkey[g] + self.key(off[None])[0])
            g, at = g[at >= 0], at[at >= 0]
            if normals is not None and self.cones is not None:
                keep = may_face(gmean[g], gspread[g], self.cones[0][at], self.cones[1][at])
                g, at = g[keep], at[keep]
            groups.append(g)
            cells.append(at)
        g, c = np.concatenate(groups), np.concatenate(cells)
        return gfirst[g], gsize[g], c

    def batches(self, x: np.ndarray, radius: float, normals: np.ndarray | None = None
                ) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Every (query index, point index, distance) with distance <= ``radius``
        (at most the cell size), yielded in batches. With the queries' unit
        ``normals`` (and the grid's), cells whose points all look the query's
        way are skipped: the pairs returned include every facing pair.
        Candidate pairs are gathered at most ``MAX_PAIRS`` at a time (or one
        query's at a time, where a cell holds more points than that), so the
        memory stays linear in the points however they crowd."""
        if radius > self.cell * (1 + 1e-12):
            raise ValueError(f"radius {radius} is larger than the cells ({self.cell})")
        x = np.asarray(x, dtype=np.float64)
        if not len(self.cells) or not len(x):
            return
        # queries taken a chunk at a time in the order of their cells, so that those
        # of one cell look their neighbours up together (each query's pairs come in
        # the same order whatever the chunks)
        keys = self.keys(x)
        by_cell = stable_order(keys)
        keys = keys[by_cell]
        for lo in range(0, len(x), CHUNK):
            qorder = by_cell[lo:lo + CHUNK]
            first, size, c = self._links(x[qorder], keys[lo:lo + CHUNK], radius,
                                         None if normals is None else normals[qorder])
            per_query = self.starts[c + 1] - self.starts[c]
            # a link with more pairs than the budget, split into runs of fewer queries
            most = np.maximum(1, MAX_PAIRS // np.maximum(per_query, 1))
            pieces = -(-size // most)
            link = np.repeat(np.arange(len(c)), pieces)
            k = np.arange(len(link)) - np.repeat(np.cumsum(pieces) - pieces, pieces)
            first = first[link] + k * most[link]
            size = np.minimum(most[link], size[link] - k * most[link])
            c, per_query = c[link], per_query[link]
            # links in batches of about MAX_PAIRS pairs (or one link)
            batch = np.cumsum(size * per_query) // MAX_PAIRS
            bounds = np.r_[0, np.flatnonzero(np.diff(batch)) + 1, len(c)]
            for b0, b1 in zip(bounds[:-1], bounds[1:]):
                s = slice(b0, b1)
                query = qorder[runs(first[s], size[s])]
                cc = np.repeat(c[s], size[s])
                count = np.repeat(per_query[s], size[s])
                if normals is not None and self.cones is not None:
                    # and query by query: a cell none of whose normals points against
                    # the query's own yields it nothing
                    keep = may_face(normals[query], np.zeros(len(query)), self.cones[0][cc],
                                    self.cones[1][cc])
                    query, cc, count = query[keep], cc[keep], count[keep]
                # and a cell whose points' box lies beyond the radius (a hair more, for
                # the rounding) yields nothing
                xq = x[query]
                gap = [np.maximum(0, np.maximum(self.box_lo[cc, a] - xq[:, a],
                                                xq[:, a] - self.box_hi[cc, a])) for a in range(3)]
                keep = gap[0] ** 2 + gap[1] ** 2 + gap[2] ** 2 <= radius * radius * (1 + 1e-9)
                query, cc, count = query[keep], cc[keep], count[keep]
                q, p = np.repeat(query, count), self.order[runs(self.starts[cc], count)]
                step = self.points[p] - x[q]
                d2 = np.einsum("ij,ij->i", step, step)
                keep = d2 <= radius * radius  # squared, as a k-d tree compares
                yield q[keep], p[keep], np.sqrt(d2[keep])

    def within(self, x: np.ndarray, radius: float, normals: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """All of ``batches`` at once (as many as they are: for points that
        do not crowd)."""
        out = [(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))]
        out += list(self.batches(x, radius, normals))
        return tuple(np.concatenate(a) for a in zip(*out))


def pairs_within(points: np.ndarray, radius: float) -> np.ndarray:
    """Every pair (i, j), i < j, of ``points`` at most ``radius`` apart (k, 2), sorted."""
    grid = CellGrid(points, radius)
    q, p, _ = grid.within(grid.points, radius)
    keep = q < p
    pairs = np.stack([q[keep], p[keep]], axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
