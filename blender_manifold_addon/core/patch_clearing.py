"""The patch shortcut of the self-intersection test: what is left to test once certified
regions (``patch_certificate``) and pairs of patches a plane separates (``patch_separation``)
are cleared. Pairs left are cut into quarters and tried again, a few times; what then remains
is the triangles to put through the broad and narrow phases, and which of their pairs.

Apart from ``intersect``, which tests triangles with or without this: the shortcut only
narrows what is tested, for the boundary of a closed, consistently oriented solid.
"""

from collections.abc import Callable

import numpy as np

from .broad_phase import box_pairs
from .chunks import run_batches
from .patch_certificate import certified_regions
from .patch_layout import Patches, ranks, region_table
from .patch_separation import run_extents, separated
from .vectors import NOISE, Corners, corner_coordinates, dot, triangle_normals

#: which of the pairs ``(i, j)`` of rows are left to test
PairTest = Callable[[np.ndarray, np.ndarray], np.ndarray]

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
    for r0, r1, rows, q, offsets in run_batches(p, start, count):
        for k in range(3):
            x = q[0][k], q[1][k], q[2][k]
            lo[k, r0:r1] = np.minimum.reduceat(np.minimum(np.minimum(x[0], x[1]), x[2]), offsets)
            hi[k, r0:r1] = np.maximum.reduceat(np.maximum(np.maximum(x[0], x[1]), x[2]), offsets)
        c = cross[:, rows]
        n = np.add.reduceat(c, offsets, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            n /= np.sqrt(dot(n, n))
        normal[:, r0:r1] = n
        along = [np.repeat(x, count[r0:r1]) for x in n]
        extent[:, r0:r1] = np.concatenate(run_extents(q, [along], offsets))
        if area2 is not None:
            with np.errstate(invalid="ignore", divide="ignore"):
                cone[r0:r1] = np.minimum.reduceat(dot(c, along) / area2[rows], offsets)
    return lo, hi, normal, extent, cone


def _split(p, cross, i, j, runs, split, eps):
    """One refinement of the run pairs ``(i, j)`` that ``separated`` left:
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
        keep = ~separated(p, (sub_start, sub_count), normal, extent, (lo, hi), si, sj, eps)
        si, sj = si[keep], sj[keep]
    return si, sj, (sub_start, sub_count, lo, hi), split[used][owner]


def unresolved(vertices: np.ndarray, tri: np.ndarray, patches: Patches, rel_tol: float,
               corners: Corners | None = None,
               normals: tuple[np.ndarray, np.ndarray] | None = None
               ) -> tuple[np.ndarray, Callable[[np.ndarray], PairTest], float]:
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
    eps = max(rel_tol, NOISE) * size
    lo -= eps
    hi += eps
    certified = certified_regions([np.ascontiguousarray(vertices[:, k]) for k in range(3)],
                                  patches, normal, cone)
    table = region_table(patches.region, patches.member, n_p, keep=certified)
    i, j = box_pairs(lo, hi, size)
    shared = ((table[i][:, :, None] == table[j][:, None, :]) & (table[i] >= 0)[:, :, None])
    keep = np.flatnonzero(~shared.any(axis=(1, 2)))
    i, j = i[keep], j[keep]
    if len(i):
        keep = np.flatnonzero(~separated(p, (starts, count), normal, extent, (lo, hi), i, j,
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
    for r0, r1, _, q, offsets in run_batches(p, start[used], n_used):
        t = slice(base[r0], base[r0] + int(n_used[r0:r1].sum()))
        for k in range(3):
            x = q[0][k], q[1][k], q[2][k]
            np.minimum(np.minimum(x[0], x[1]), x[2], out=tri_box[0, k, t])
            np.maximum(np.maximum(x[0], x[1]), x[2], out=tri_box[1, k, t])
    tri_row = np.repeat(start[used] - base, n_used) + np.arange(tri_box.shape[2])
    reaching = [np.empty(0, dtype=np.int64)]
    for r0, r1, boxes, b, _ in run_batches(tri_box, base[inv], run_count[own]):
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
