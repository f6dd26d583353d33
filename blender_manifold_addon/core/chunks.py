"""How much the self-intersection test handles at once.

``CHUNK`` items (grid pairs, triangles, edges) at a time, and runs of triangles (patches,
their parts, regions' boundaries) a batch of whole runs at a time.

A module of its own because the broad phase and the patch tests share the one size; each
reads it as ``chunks.CHUNK`` where it is used, so that a test can make it small.
"""

from collections.abc import Iterator, Sequence

import numpy as np

# Raw grid pairs (and triangles or edges of the patch tests) handled at once:
# each chunk's arrays (a few MB) stay in cache, and memory is bounded by the
# per-triangle arrays whatever the mesh.
CHUNK = 1 << 16


def batches(first: np.ndarray) -> list[tuple[int, int]]:
    """Consecutive ranges ``(r0, r1)`` of the runs of items ``first[r]`` to
    ``first[r + 1]``, of about ``CHUNK`` items each (at least one run)."""
    # the run holding every CHUNK-th item starts a batch
    held = np.searchsorted(first, np.arange(first[0], first[-1], CHUNK), side="right") - 1
    bounds = np.unique(np.concatenate([[0], held, [len(first) - 1]])).tolist()
    return list(zip(bounds[:-1], bounds[1:]))


def run_batches(p: Sequence[Sequence[np.ndarray]], start: np.ndarray, count: np.ndarray
                ) -> Iterator[tuple[int, int, slice | np.ndarray, list[list[np.ndarray]], np.ndarray]]:
    """Per-triangle arrays ``p[c][k]`` (such as corners) of runs of
    triangles, a batch of whole runs at a time: yields ``(r0, r1, rows, q,
    offsets)`` for runs ``r0:r1`` (triangles ``start[r]`` on, ``count[r]`` of
    them; never none), where ``rows`` (a slice where they follow each other)
    are their triangles one run after another, ``q[c][k]`` those triangles'
    entries and ``offsets`` where each run starts among them."""
    first = np.concatenate([[0], np.cumsum(count)])
    for r0, r1 in batches(first):
        n, offsets = count[r0:r1], first[r0:r1] - first[r0]
        s = start[r0:r1]
        if (s[1:] == s[:-1] + n[:-1]).all():
            rows = slice(s[0], s[0] + first[r1] - first[r0])
            q = [[x[rows] for x in c] for c in p]
        else:
            rows = np.repeat(s - offsets, n) + np.arange(first[r1] - first[r0])
            q = [[np.take(x, rows) for x in c] for c in p]
        yield r0, r1, rows, q, offsets
