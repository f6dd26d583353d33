"""Each vertex's corners as rows of a table, once per connectivity.

Summing something over the faces around every vertex is a scatter over the
corners (``np.bincount``); gathering along rows of a table of each vertex's
corners and summing the rows is several times faster. After one subdivision
nearly every vertex has at most four corners, so those share one table of
width four; the others go in tables by width, each padded to at most twice
its rows' corners (one vertex of a thousand corners among ones of six would
otherwise pad every row to a thousand)."""

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from .mesh import HalfEdges


@dataclass
class Star:
    """The corners around some vertices, one row each: ``vertices`` (their
    indices, or a slice for all) and ``corner`` (n, width), padded with -1."""
    vertices: np.ndarray | slice
    corner: np.ndarray

    def of(self, values: np.ndarray, fill: float) -> np.ndarray:
        """``values`` (one per corner) along the rows; ``fill`` in the padding."""
        return np.where(self.corner >= 0, np.take(values, self.corner), fill)


def stars(he: HalfEdges) -> list[Star]:
    """The ``Star`` tables of every vertex of ``he``. Not cached: callers
    keep what they derive from them (faces, neighbours) in the build plan."""
    order = np.argsort(he.vert, kind="stable")
    count = np.bincount(he.vert, minlength=he.n_vertices)
    rank = np.arange(len(order)) - np.repeat(np.cumsum(count) - count, count)
    # a row's table: width 4 up to four corners, else the next power of two
    width = np.maximum(4, 1 << np.ceil(np.log2(np.maximum(count, 1))).astype(np.int64))
    out = []
    for w in np.unique(width):
        chosen = width == w
        vertices = np.flatnonzero(chosen)
        row = np.full(he.n_vertices, -1)
        row[vertices] = np.arange(len(vertices))
        mine = chosen[he.vert[order]]
        corner = np.full((len(vertices), max(int(count[vertices].max()), 1)), -1)
        corner[row[he.vert[order[mine]]], rank[mine]] = order[mine]
        out.append(Star(slice(None) if len(vertices) == he.n_vertices else vertices, corner))
    return out


#: rows of star tables worked on at a time: the temporaries of a block stay in
#: the cache and in memory already mapped (thickening whole tables of a level-3
#: surface took about twice as long, most of it faulting in fresh pages)
BLOCK = 16384


def row_blocks(vertices: np.ndarray | slice, *tables: np.ndarray, size: int | None = None
               ) -> Iterator[tuple[np.ndarray | slice, ...]]:
    """(their vertices, their rows of each table) for blocks of ``size`` rows
    (default ``BLOCK``) of a star's ``tables`` (``Star.vertices`` says whose
    rows they are)."""
    size = size or BLOCK
    for lo in range(0, len(tables[0]), size):
        part = slice(lo, lo + size)
        yield (part if isinstance(vertices, slice) else vertices[part],
               *(table[part] for table in tables))


def row_sums(table: np.ndarray) -> np.ndarray:
    """The sums of the rows of a (n, width) float table, column by column from
    the left: several times as fast as ``sum(axis=1)`` or ``einsum`` on these
    narrow tables, and, unlike a product with ones (BLAS), single-threaded and
    summed in one order on every machine (BLAS's threads lost most of a build's
    time to a busy host's other work)."""
    total = table[:, 0].copy()
    for k in range(1, table.shape[1]):
        total += table[:, k]
    return total
