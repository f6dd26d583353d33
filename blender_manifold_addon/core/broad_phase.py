"""The broad phase of the self-intersection test: the pairs of boxes that overlap, found
on uniform grids.

Every box is entered in each cell it overlaps; a pair of boxes sharing a cell is a
candidate, and is kept only in the one cell that holds the low corner of the two boxes'
intersection. A few large boxes must not force a coarse grid on everyone, so each box lives
on the finest of a hierarchy of grids (cell size doubling) where it spans at most
``_MAX_CELLS`` cells, unless all such large boxes together span fewer cells than there are
boxes; on a coarser level, finer boxes join in only where that level's own boxes are.

Apart from the exact test of the pairs (``narrow_phase``): this part knows boxes only, and
also pairs the patches of the patch shortcut (``box_pairs``).
"""

from collections.abc import Iterator

import numpy as np

from . import chunks
from .patch_layout import ranks

# Boxes spanning more grid cells than this move to a coarser level (if there
# are enough of them to be worth it).
_MAX_CELLS = 64
# Cell coordinates fit in 20 bits per axis, so a cell key fits in an int64.
_AXIS_CELLS = 1 << 20


class Grid:
    """Boxes (3, M) ``lo`` to ``hi`` on a uniform grid, in the order of the
    cell of their low corner: neighbours in space are then neighbours in
    memory, which makes later gathers cache-friendly. Row ``r`` is box
    ``ids[r]``; ``order`` is the permutation that sorted the input."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, ids: np.ndarray, size: float) -> None:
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

    def cell_range(self, lo: np.ndarray, hi: np.ndarray, h: float
                   ) -> tuple[np.ndarray, np.ndarray]:
        """Integer coordinates (3, M) of the cells of size h holding lo and hi."""
        return (np.floor((lo - self.origin) / h).astype(np.int64),
                np.floor((hi - self.origin) / h).astype(np.int64))

    def coarse_cell_range(self, rows: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
        """Cell ranges (3, M) of ``rows`` on a coarser grid, from the boxes:
        any box containing the original one will do."""
        boxes = np.take(self.boxes, rows, axis=1)
        return self.cell_range(boxes[:3], boxes[3:], h)

    def n_axis(self, h: float) -> np.int64:
        """Cells per axis on the grid of size h."""
        return np.int64(self.span / h) + 2

    def keys(self, cells: np.ndarray, h: float) -> np.ndarray:
        """Row-major keys of integer cell coordinates on the grid of size h."""
        n = self.n_axis(h)
        return (cells[0] * n + cells[1]) * n + cells[2]


def box_pairs(lo: np.ndarray, hi: np.ndarray, size: float) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, of boxes (3, M) whose closed boxes overlap
    (or miss by no more than the float32 rounding of their corners)."""
    if lo.shape[1] < 2:
        return np.empty((2, 0), dtype=np.int64)
    grid = Grid(lo, hi, np.arange(lo.shape[1]), size)
    pairs = [grid.ids[np.stack(c)] for c in candidate_pairs(grid)]
    pairs = np.concatenate(pairs, axis=1) if pairs else np.empty((2, 0), dtype=np.int64)
    return np.sort(pairs, axis=0)


def candidate_pairs(geo: Grid) -> Iterator[tuple[np.ndarray, np.ndarray]]:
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
    step = chunks.CHUNK
    cuts = np.searchsorted(cum, np.arange(step, int(cum[-1]) + step, step))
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
